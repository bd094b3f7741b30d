#include "kinescape/analytic/isentropic.hpp"

#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"

#include <boost/math/tools/toms748_solve.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace kinescape::analytic {

namespace {

double sound_speed_squared(double T) { return 5.0 * T / 6.0; }

/// Solves (s - 1)^2 (s^2 + 2 s + 3) / (2 s) = excess for s = sqrt(Ma) >= 1, i.e. the supersonic root of
/// (3 + Ma^2) / (2 sqrt(Ma)) = 2 + excess, written around Ma = 1 so that no cancellation loses the
/// root when the two branches nearly meet just above r*. Returns x = s - 1.
double supersonic_root(double excess) {
  if (excess == 0.0) return 0.0;
  const double target = std::sqrt(excess);
  // x * sqrt(q(s)) with q = (s^2 + 2 s + 3) / (2 s) >= 1 + sqrt(3) rises monotonically, so [0, target] brackets.
  auto residual = [target](double x) {
    const double s = 1.0 + x;
    return x * std::sqrt((s * s + 2.0 * s + 3.0) / (2.0 * s)) - target;
  };
  std::uintmax_t max_iter = 200;
  const auto [lo, hi] = boost::math::tools::toms748_solve(
      residual, 0.0, target, -target, residual(target),
      boost::math::tools::eps_tolerance<double>(std::numeric_limits<double>::digits), max_iter);
  return 0.5 * (lo + hi);
}

}  // namespace

IsentropicOutflow::IsentropicOutflow(SonicState sonic, double lambda0) : sonic_(sonic), lambda0_(lambda0) {
  require_positive("r*", sonic.r);
  require_positive("n*", sonic.n);
  require_positive("T*", sonic.T);
  require_at_least("lambda0", lambda0, 0.0);
  u_star_ = std::sqrt(sound_speed_squared(sonic.T));
}

double IsentropicOutflow::bernoulli() const {
  return 1.25 * sonic_.T + 0.5 * u_star_ * u_star_ - lambda0_ / (2.0 * sonic_.r);
}

double IsentropicOutflow::bernoulli_over_kT0() const { return 2.0 * bernoulli(); }

double IsentropicOutflow::r_max() const {
  return bernoulli() >= 0.0 ? std::numeric_limits<double>::infinity() : sonic_.r;
}

FlowState IsentropicOutflow::at(double r) const {
  require_at_least("r", r, sonic_.r);
  const double excess = bernoulli() * (r / sonic_.r - 1.0) / (u_star_ * u_star_);
  if (excess < 0.0) {
    throw NoSupersonicSolution("isentropic outflow: no supersonic solution at r = " + format_number(r) +
                               ": Bernoulli constant per kT0 = " + format_number(bernoulli_over_kT0()) +
                               " < 0, so the flow cannot climb above r_max = r* = " + format_number(sonic_.r));
  }
  const double s = 1.0 + supersonic_root(excess);
  const double mach = s * s;
  // With T ~ (r^2 u)^(-2/3) the sound speed obeys c^2 = u*^2 (r*/r) / sqrt(Ma).
  const double c2 = u_star_ * u_star_ * (sonic_.r / r) / s;
  const double u = mach * std::sqrt(c2);
  const double n = sonic_.n * u_star_ * sonic_.r * sonic_.r / (r * r * u);
  return FlowState{r, n, u, 6.0 / 5.0 * c2, mach};  // T from c^2 = (5/6) T
}

double isentropic_lambda0_max(double Tstar_over_T0) {
  require_positive("T*/T0", Tstar_over_T0);
  return 10.0 / 3.0 * Tstar_over_T0;
}

double sonic_flux_over_emitted(double n_star, double T_star) {
  require_positive("n*", n_star);
  require_positive("T*", T_star);
  const double emitted = 1.0 / (2.0 * std::sqrt(constants::pi));  // n0 sqrt(kT0/(2 pi m)) in n0 C0
  return n_star * std::sqrt(sound_speed_squared(T_star)) / emitted;
}

}  // namespace kinescape::analytic
