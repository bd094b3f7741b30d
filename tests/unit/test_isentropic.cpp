#include "kinescape/analytic/isentropic.hpp"

#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"

#include <boost/math/quadrature/exp_sinh.hpp>
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

using kinescape::InputError;
using kinescape::analytic::FlowState;
using kinescape::analytic::IsentropicOutflow;
using kinescape::analytic::NoSupersonicSolution;
using kinescape::analytic::SonicState;

namespace {

// The three invariants of Eq. 1 written directly from the paper, in R0, n0, T0, C0 units.
double mass_flux(const FlowState& s) { return s.r * s.r * s.n * s.u; }
double adiabat(const FlowState& s) { return s.T * std::pow(s.n, -2.0 / 3.0); }
double energy(const FlowState& s, double lambda0) {
  return 1.25 * s.T + 0.5 * s.u * s.u - lambda0 / (2.0 * s.r);
}
doctest::Approx relative(double x, double rtol) { return doctest::Approx(x).epsilon(rtol).scale(0); }

}  // namespace

TEST_CASE("Eq. 1 invariants hold along the supersonic branch") {
  const std::array<SonicState, 2> sonic_states{SonicState{1.0, 0.31, 0.62}, SonicState{1.3, 0.4, 0.7}};
  for (const SonicState& sonic : sonic_states) {
    for (const double lambda0 : {0.0, 1.0, 2.0}) {
      CAPTURE(sonic.r);
      CAPTURE(lambda0);
      const IsentropicOutflow flow(sonic, lambda0);
      const double u_star = std::sqrt(5.0 * sonic.T / 6.0);
      const FlowState at_sonic{sonic.r, sonic.n, u_star, sonic.T, 1.0};
      for (const double r_over_rstar : {1.0 + 1e-9, 1.001, 1.5, 10.0, 100.0, 1e4}) {
        const double r = r_over_rstar * sonic.r;
        CAPTURE(r);
        const FlowState s = flow.at(r);
        CHECK(s.r == r);
        CHECK(mass_flux(s) == relative(mass_flux(at_sonic), 1e-10));
        CHECK(adiabat(s) == relative(adiabat(at_sonic), 1e-10));
        CHECK(energy(s, lambda0) == relative(energy(at_sonic, lambda0), 1e-10));
        CHECK(s.mach == relative(s.u / std::sqrt(5.0 * s.T / 6.0), 1e-12));
        CHECK(s.mach > 1.0);  // the supersonic root, not the subsonic one
      }
    }
  }
}

TEST_CASE("the flow is sonic at r* and accelerates monotonically above it") {
  const SonicState sonic{1.0, 0.31, 0.62};
  for (const double lambda0 : {0.0, 1.0, 2.0}) {
    CAPTURE(lambda0);
    const IsentropicOutflow flow(sonic, lambda0);
    const FlowState s = flow.at(sonic.r);
    CHECK(s.mach == 1.0);
    CHECK(s.n == relative(sonic.n, 1e-15));
    CHECK(s.T == relative(sonic.T, 1e-15));
    CHECK(s.u == relative(std::sqrt(5.0 * sonic.T / 6.0), 1e-15));
    double previous = s.mach;
    for (double r = 1.0 + 1e-8; r < 1e4; r *= 1.2) {
      const double mach = flow.at(r).mach;
      CAPTURE(r);
      CHECK(mach > previous);
      previous = mach;
    }
  }
}

TEST_CASE("without gravity the far field coasts at sqrt(2B) with n ~ r^-2 and T ~ r^-4/3") {
  const SonicState sonic{1.0, 0.31, 0.62};
  const IsentropicOutflow flow(sonic, 0.0);
  const double u_inf = std::sqrt(2.0 * flow.bernoulli());
  const double u_star = std::sqrt(5.0 * sonic.T / 6.0);
  const FlowState far = flow.at(1e8);
  CHECK(far.u == relative(u_inf, 1e-9));
  CHECK(far.n * far.r * far.r == relative(sonic.n * u_star * sonic.r * sonic.r / u_inf, 1e-9));
  CHECK(flow.at(2e8).T / far.T == relative(std::pow(2.0, -4.0 / 3.0), 1e-9));
  // The approach is from below: thermal energy is still being converted into bulk speed.
  CHECK(flow.at(1e2).u < flow.at(1e4).u);
  CHECK(flow.at(1e4).u < u_inf);
}

TEST_CASE("critical lambda0 of sonic outflow from R0 matches the formulas.md table") {
  const std::array<std::array<double, 2>, 4> table{{{0.60, 2.00}, {0.62, 2.07}, {0.6434, 2.14}, {0.67, 2.23}}};
  for (const auto& [t_star, lambda0_max] : table) {
    CAPTURE(t_star);
    CHECK(std::abs(kinescape::analytic::isentropic_lambda0_max(t_star) - lambda0_max) <= 0.005);
  }
}

TEST_CASE("Bernoulli constant per kT0 vanishes at lambda0_max (SI closed form)") {
  // Independent route: the energy per molecule in SI for N2 at T0 = 100 K, R0 = 1000 km, with
  // u* = sqrt(5 k T*/(3 m)) and GM from lambda0 = GMm/(k T0 R0).
  const double k = kinescape::constants::boltzmann;
  const double m = 4.65e-26;
  const double T0 = 100.0;
  const double R0 = 1e6;
  auto bernoulli_si_over_kT0 = [&](SonicState sonic, double lambda0) {
    const double T_star = sonic.T * T0;
    const double u_star2 = 5.0 * k * T_star / (3.0 * m);
    const double GM = lambda0 * k * T0 * R0 / m;
    return (2.5 * k * T_star + 0.5 * m * u_star2 - GM * m / (sonic.r * R0)) / (k * T0);
  };
  for (const double t_star : {0.60, 0.62, 0.6434, 0.67}) {
    CAPTURE(t_star);
    const SonicState sonic{1.0, 0.31, t_star};
    const double lambda0_max = kinescape::analytic::isentropic_lambda0_max(t_star);
    const IsentropicOutflow critical(sonic, lambda0_max);
    CHECK(std::abs(critical.bernoulli_over_kT0()) <= 1e-14);
    CHECK(std::abs(bernoulli_si_over_kT0(sonic, lambda0_max)) <= 1e-14);
    for (const SonicState other : {SonicState{1.0, 0.31, t_star}, SonicState{1.7, 0.2, t_star}}) {
      const IsentropicOutflow flow(other, 1.0);
      CHECK(flow.bernoulli_over_kT0() == relative(bernoulli_si_over_kT0(other, 1.0), 1e-13));
      CHECK(flow.bernoulli() == relative(0.5 * flow.bernoulli_over_kT0(), 1e-15));
    }
  }
}

TEST_CASE("no supersonic solution above r* when the Bernoulli constant is negative") {
  const SonicState sonic{1.0, 0.31, 0.62};
  const IsentropicOutflow bound(sonic, 3.0);
  REQUIRE(bound.bernoulli() < 0.0);
  CHECK(bound.r_max() == sonic.r);
  CHECK(bound.at(sonic.r).mach == 1.0);
  for (const double r : {1.0 + 1e-9, 2.0, 1e4}) {
    CAPTURE(r);
    CHECK_THROWS_AS(bound.at(r), NoSupersonicSolution);
  }
  try {
    bound.at(2.0);
  } catch (const NoSupersonicSolution& e) {
    CHECK(std::string(e.what()).find("no supersonic solution at r = 2") != std::string::npos);
  }
  // Independent route: scan the energy equation at r = 1.5 with n and T eliminated through the other
  // two invariants; it has no root at any speed, sub- or supersonic.
  const double u_star = std::sqrt(5.0 * sonic.T / 6.0);
  const double r = 1.5;
  double lowest = std::numeric_limits<double>::infinity();
  for (double u = 1e-3; u < 10.0; u *= 1.001) {
    const double n = sonic.n * u_star * sonic.r * sonic.r / (r * r * u);
    const FlowState s{r, n, u, sonic.T * std::pow(n / sonic.n, 2.0 / 3.0), 0.0};
    lowest = std::min(lowest, energy(s, 3.0) - bound.bernoulli());
  }
  CHECK(lowest > 0.0);

  const IsentropicOutflow escaping(sonic, 2.0);
  CHECK(escaping.r_max() == std::numeric_limits<double>::infinity());
}

TEST_CASE("sonic flux over the emitted flux: zero-gravity strong evaporation") {
  using kinescape::analytic::sonic_flux_over_emitted;
  // Independent route: emitted flux by quadrature of the half-range source Maxwellian (v in C0,
  // f = exp(-v^2)/sqrt(pi) per n0), and the formulas.md form (n*/n0) Ma* sqrt(2 pi gamma T*/T0).
  const double pi = kinescape::constants::pi;
  boost::math::quadrature::exp_sinh<double> integrator;
  const double emitted = integrator.integrate([pi](double v) { return v * std::exp(-v * v) / std::sqrt(pi); });
  const double gamma = 5.0 / 3.0;
  for (const auto& [n_star, t_star, rounded] : {std::array{0.31, 0.67, 0.82}, std::array{0.3225, 0.6434, 0.84}}) {
    CAPTURE(n_star);
    const double ratio = sonic_flux_over_emitted(n_star, t_star);
    CHECK(ratio == relative(n_star * std::sqrt(gamma * t_star / 2.0) / emitted, 1e-12));
    CHECK(ratio == relative(n_star * 1.0 * std::sqrt(2.0 * pi * gamma * t_star), 1e-14));
    CHECK(std::abs(ratio - rounded) <= 0.005);
  }
}

TEST_CASE("bad input throws InputError") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(IsentropicOutflow(SonicState{0.0, 0.3, 0.6}, 1.0), InputError);
  CHECK_THROWS_AS(IsentropicOutflow(SonicState{1.0, -0.3, 0.6}, 1.0), InputError);
  CHECK_THROWS_AS(IsentropicOutflow(SonicState{1.0, 0.3, 0.0}, 1.0), InputError);
  CHECK_THROWS_AS(IsentropicOutflow(SonicState{1.0, 0.3, nan}, 1.0), InputError);
  CHECK_THROWS_AS(IsentropicOutflow(SonicState{1.0, 0.3, 0.6}, -0.1), InputError);
  const IsentropicOutflow flow(SonicState{1.0, 0.3, 0.6}, 1.0);
  CHECK_THROWS_WITH_AS(flow.at(0.5), "r = 0.5 is out of range (accepted: r >= 1, finite)", InputError);
  CHECK_THROWS_AS(flow.at(std::numeric_limits<double>::infinity()), InputError);
  CHECK_THROWS_AS(kinescape::analytic::isentropic_lambda0_max(0.0), InputError);
  CHECK_THROWS_AS(kinescape::analytic::sonic_flux_over_emitted(-0.3, 0.6), InputError);
  CHECK_THROWS_AS(kinescape::analytic::sonic_flux_over_emitted(0.3, 0.0), InputError);
}
