#include "kinescape/analytic/exobase.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "kinescape/error.hpp"

namespace kinescape::analytic {

namespace {

std::string indexed(const char* name, std::size_t i) { return std::string(name) + "[" + std::to_string(i) + "]"; }

void validate(std::span<const double> r, std::span<const double> n, std::span<const double> T, double lambda0,
              double kn0) {
  if (r.size() != n.size() || r.size() != T.size() || r.size() < 2)
    throw InputError("exobase profile sizes r = " + std::to_string(r.size()) + ", n = " + std::to_string(n.size()) +
                     ", T = " + std::to_string(T.size()) + " are out of range (accepted: equal sizes, at least 2)");
  require_at_least("lambda0", lambda0, 0.0);
  require_positive("kn0", kn0);
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (i == 0)
      require_positive(indexed("r", i), r[i]);
    else
      require_at_least(indexed("r", i), r[i], r[i - 1], true);  // strictly increasing
    require_positive(indexed("n", i), n[i]);
    require_positive(indexed("T", i), T[i]);
  }
}

/// log(l/L) at one sample, in logs so that a thin gas cannot overflow l = kn0/n.
double log_ratio(double r, double n, double T, double lambda0, double kn0, ExobaseCriterion criterion) {
  const double log_l = std::log(kn0) - std::log(n);
  const double log_H =
      lambda0 > 0.0 ? std::log(T) + 2.0 * std::log(r) - std::log(lambda0) : std::numeric_limits<double>::infinity();
  const double log_r = std::log(r);
  switch (criterion) {
    case ExobaseCriterion::scale_height: return log_l - log_H;
    case ExobaseCriterion::curvature: return log_l - log_r;
    case ExobaseCriterion::automatic: break;
  }
  return log_l - std::min(log_H, log_r);
}

const char* length_name(ExobaseCriterion criterion) {
  switch (criterion) {
    case ExobaseCriterion::scale_height: return "H";
    case ExobaseCriterion::curvature: return "r";
    case ExobaseCriterion::automatic: break;
  }
  return "min(H, r)";
}

}  // namespace

std::string Exobase::describe() const {
  char text[160];
  if (found)
    std::snprintf(text, sizeof text, "r_exo = %.3g R0 (l = %s, lambda = %.3g)", r, length_name(used), lambda);
  else
    std::snprintf(text, sizeof text, "no exobase inside the domain (max l/%s = %.3g at r = %.3g)", length_name(used),
                  max_ratio, max_ratio_r);
  return text;
}

Exobase find_exobase(std::span<const double> r, std::span<const double> n, std::span<const double> T,
                     double lambda0, double kn0, ExobaseCriterion criterion) {
  validate(r, n, T, lambda0, kn0);
  std::vector<double> y(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) y[i] = log_ratio(r[i], n[i], T[i], lambda0, kn0, criterion);

  Exobase exo{};
  std::size_t k = 0;
  while (k < y.size() && y[k] < 0.0) ++k;
  if (k == y.size()) {
    std::size_t peak = 0;
    for (std::size_t i = 1; i < y.size(); ++i)
      if (y[i] > y[peak]) peak = i;
    exo.found = false;
    exo.used = criterion;
    exo.max_ratio = std::exp(y[peak]);
    exo.max_ratio_r = r[peak];
    return exo;
  }
  // Crossing between samples k-1 and k (or at the first sample when the gas is already thin there).
  const double t = k == 0 ? 0.0 : -y[k - 1] / (y[k] - y[k - 1]);
  const std::size_t lo = k == 0 ? 0 : k - 1;
  exo.found = true;
  exo.r = r[lo] + t * (r[k] - r[lo]);
  exo.n = std::exp(std::log(n[lo]) + t * (std::log(n[k]) - std::log(n[lo])));
  exo.T = T[lo] + t * (T[k] - T[lo]);
  exo.lambda = lambda0 / (exo.r * exo.T);
  exo.used = criterion != ExobaseCriterion::automatic ? criterion
             : exo.lambda > 1.0                       ? ExobaseCriterion::scale_height
                                                      : ExobaseCriterion::curvature;
  return exo;
}

}  // namespace kinescape::analytic
