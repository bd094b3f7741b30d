#include "kinescape/analytic/jeans.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <string_view>

#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"

namespace kinescape::analytic {

namespace {

void require_finite(std::string_view name, double value) {
  if (!std::isfinite(value))
    throw InputError(std::string(name) + " = " + format_number(value) + " is out of range (accepted: finite)");
}

/// One-way thermal flux speed sqrt(kT/(2 pi m)) [m/s].
double one_way_speed(double T, double m) {
  require_positive("T", T);
  require_positive("m", m);
  return std::sqrt(constants::boltzmann * T / (2.0 * constants::pi * m));
}

/// h(b) = (e^b (b - 1) + 1) / b^2 = Int_0^1 mu e^(b mu) dmu, positive for all b. The closed form
/// cancels to O(b^2) near b = 0, where the Taylor series sum_k (k+1) b^k/(k+2)! converges fast.
long double first_moment_of_exponential(long double b) {
  if (std::fabs(b) >= 1.0L) return (std::exp(b) * (b - 1.0L) + 1.0L) / (b * b);
  long double term = 0.5L;
  long double sum = term;
  for (int k = 1; k < 40 && std::fabs(term) > 1e-21L * sum; ++k) {
    term *= b * (k + 1) / (k * (k + 2.0L));
    sum += term;
  }
  return sum;
}

/// Scaled complementary error function e^(x^2) erfc(x) for x >= 0; the asymptotic series takes over
/// where erfc itself would underflow (it converges to long double precision there).
long double erfcx(long double x) {
  constexpr long double asymptotic_from = 25.0L;
  if (x < asymptotic_from) return std::exp(x * x) * std::erfc(x);
  const long double inv_two_x2 = 1.0L / (2.0L * x * x);
  long double term = 1.0L;
  long double sum = 1.0L;
  for (int k = 1; k <= 8; ++k) {
    term *= -(2 * k - 1) * inv_two_x2;
    sum += term;
  }
  return sum / (x * std::sqrt(std::numbers::pi_v<long double>));
}

}  // namespace

double jeans_escape_factor(double lambda) {
  require_at_least("lambda", lambda, 0.0);
  return (1.0 + lambda) * std::exp(-lambda);
}

double jeans_flux(double n, double T, double m, double lambda) {
  require_at_least("n", n, 0.0);
  return n * one_way_speed(T, m) * jeans_escape_factor(lambda);
}

double jeans_rate(double n, double T, double m, double lambda, double r) {
  require_positive("r", r);
  return 4.0 * constants::pi * r * r * jeans_flux(n, T, m, lambda);
}

double jeans_energy_flux(double n, double T, double m, double lambda) {
  const double flux = jeans_flux(n, T, m, lambda);
  return flux * constants::boltzmann * T * (lambda * lambda + 2.0 * lambda + 2.0) / (1.0 + lambda);
}

double jeans_energy_at_infinity_over_kT(double lambda) {
  require_at_least("lambda", lambda, 0.0);
  return (lambda + 2.0) / (lambda + 1.0);
}

double jeans_rate_over_phi00(double r, double n, double T, double lambda0) {
  require_positive("r", r);
  require_at_least("n", n, 0.0);
  require_positive("T", T);
  require_at_least("lambda0", lambda0, 0.0);
  return r * r * n * std::sqrt(T) * jeans_escape_factor(lambda0 / (r * T));
}

// Velocities in units of sqrt(2kT/m), a = sqrt(lambda) the escape speed. The escape region
// {v_z > 0, |v| > a} is split at v_z = a: below, only v_perp > sqrt(a^2 - v_z^2) escapes; above, all do.
// The Gaussian v_perp integral is exact, leaving
//   F_MJ/F_J = 2 e^lambda / (1+lambda) [ e^(-lambda-S^2) Int_0^a v e^(2vS) dv + Int_a^inf v e^(-(v-S)^2) dv ]
//            = 2 / (1+lambda) [ lambda e^(-S^2) h(2aS) + e^(2aS-S^2) (1 + sqrt(pi) S erfcx(a-S)) / 2 ],
// the formulas.md bracket regrouped into terms that stay positive for S >= 0 (no cancellation at small S).
// For S < 0 the factor 1 + sqrt(pi) S erfcx(a-S) loses at most ~2|S|(a-S) in relative accuracy,
// which long double absorbs.
double modified_jeans_ratio(double lambda, double S) {
  require_at_least("lambda", lambda, 0.0);
  require_finite("S", S);
  const long double l = lambda;
  const long double s = S;
  const long double a = std::sqrt(l);
  const long double x = a - s;
  const long double sqrt_pi = std::sqrt(std::numbers::pi_v<long double>);
  const long double drift_gain = std::exp(s * (2.0L * a - s));  // e^(lambda - x^2)
  const long double below = l * std::exp(-s * s) * first_moment_of_exponential(2.0L * a * s);
  // For x < 0 (S > a) erfcx would overflow at large S; there e^lambda erfc(x) is bounded by the result.
  const long double above = x >= 0.0L ? 0.5L * drift_gain * (1.0L + sqrt_pi * s * erfcx(x))
                                      : 0.5L * drift_gain + 0.5L * sqrt_pi * s * std::exp(l) * std::erfc(x);
  return static_cast<double>(2.0L * (below + above) / (1.0L + l));
}

double modified_jeans_rate_over_phi00(double r, double n, double T, double u, double lambda0) {
  require_finite("u", u);
  const double rate = jeans_rate_over_phi00(r, n, T, lambda0);
  return rate * modified_jeans_ratio(lambda0 / (r * T), u / std::sqrt(T));
}

}  // namespace kinescape::analytic
