#include "kinescape/analytic/jeans.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>

#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"

namespace ka = kinescape::analytic;
using doctest::Approx;
using kinescape::InputError;
using kinescape::constants::boltzmann;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double nitrogen_mass = 4.65e-26;  // kg

/// Adaptive Gauss-Kronrod on [lo, hi], its error estimate (pessimistic: |K31 - G15|) below the 1e-10 the tests ask for.
template <class F>
double integrate(F f, double lo, double hi) {
  return boost::math::quadrature::gauss_kronrod<double, 31>::integrate(f, lo, hi, 15, 1e-12);
}

/// Upward flux of w(v) over the escaping molecules of a Maxwellian at rest, in spherical velocity
/// coordinates (speed v, polar angle theta from the vertical; the azimuth gives 2 pi): SI units.
template <class Weight>
double escaping_integral(double n, double T, double m, double lambda, Weight w) {
  const double c = std::sqrt(2.0 * boltzmann * T / m);
  const double v_esc = c * std::sqrt(lambda);
  const double norm = n / std::pow(std::sqrt(pi) * c, 3);
  const auto over_angle = [&](double v) {
    const auto flux_density = [&](double theta) {
      return v * std::cos(theta) * norm * std::exp(-v * v / (c * c)) * v * v * std::sin(theta) * 2.0 * pi;
    };
    return w(v) * integrate(flux_density, 0.0, pi / 2.0);
  };
  return integrate(over_angle, v_esc, v_esc + 12.0 * c);
}

/// F_MJ/F_J by a 2-D quadrature over the escape region of the drifting Maxwellian (speed units
/// sqrt(2kT/m), mu = cos of the angle to the drift): 2/sqrt(pi) Int_a^inf v^3 Int_0^1 mu e^-|v - S e_z|^2
/// over F_J = (1+lambda) e^-lambda / (2 sqrt(pi)). Both carry e^-lambda, taken out so large lambda stays in range.
double modified_jeans_ratio_by_quadrature(double lambda, double S) {
  const double a = std::sqrt(lambda);
  const auto over_mu = [&](double v) {
    const auto flux_density = [&](double mu) {
      return v * v * v * mu * std::exp(-(v - a) * (v + a) + 2.0 * v * S * mu - S * S);
    };
    return integrate(flux_density, 0.0, 1.0);
  };
  // Stop where the envelope e^-(v - max(S,0))^2 has fallen by e^-80 from its value at the start
  // (sooner than a fixed range at large lambda, so the integrand never goes subnormal).
  const double slope = 2.0 * std::max(a - std::max(S, 0.0), 0.0);
  const double tail = 0.5 * (std::sqrt(slope * slope + 4.0 * 80.0) - slope);
  return 4.0 * integrate(over_mu, a, std::max(a, S) + tail) / (1.0 + lambda);
}

/// Reference escape rate of the unit scaling: 4 pi R0^2 n0 sqrt(k T0 / (2 pi m)).
double phi00(double R0, double n0, double T0, double m) {
  return 4.0 * pi * R0 * R0 * n0 * std::sqrt(boltzmann * T0 / (2.0 * pi * m));
}

}  // namespace

TEST_CASE("Jeans flux equals the quadrature of the upward Maxwellian flux above escape speed") {
  const double n = 1e18;
  const double T = 100.0;
  for (const double lambda : {0.0, 0.5, 2.0, 10.0, 40.0}) {
    CAPTURE(lambda);
    const double quadrature = escaping_integral(n, T, nitrogen_mass, lambda, [](double) { return 1.0; });
    CHECK(ka::jeans_flux(n, T, nitrogen_mass, lambda) == Approx(quadrature).epsilon(1e-10).scale(0));
  }
}

TEST_CASE("Jeans energy flux and energy at infinity equal their quadratures") {
  const double n = 3e15;
  const double T = 700.0;
  const double m = nitrogen_mass;
  const double kT = boltzmann * T;
  for (const double lambda : {0.0, 0.5, 2.0, 10.0, 40.0}) {
    CAPTURE(lambda);
    const double v_esc2 = 2.0 * lambda * kT / m;
    const double number = escaping_integral(n, T, m, lambda, [](double) { return 1.0; });
    const double energy_at_level = escaping_integral(n, T, m, lambda, [&](double v) { return 0.5 * m * v * v; });
    const double energy_at_infinity =
        escaping_integral(n, T, m, lambda, [&](double v) { return 0.5 * m * (v * v - v_esc2); });
    CHECK(ka::jeans_energy_flux(n, T, m, lambda) == Approx(energy_at_level).epsilon(1e-10).scale(0));
    CHECK(ka::jeans_energy_at_infinity_over_kT(lambda) ==
          Approx(energy_at_infinity / (number * kT)).epsilon(1e-10).scale(0));
  }
}

TEST_CASE("modified Jeans ratio equals a 2-D velocity-space quadrature of the drifting Maxwellian") {
  // Upward drifts across the series/closed-form switch (2 sqrt(lambda) S = 1 at lambda = 1, S = 0.5).
  for (const double S : {0.0, 1e-6, 1e-3, 0.05, 0.3, 0.5, 0.50001, 1.0, 3.0}) {
    for (const double lambda : {0.0, 1.0, 3.0, 6.0, 15.0, 40.0, 900.0}) {
      CAPTURE(S);
      CAPTURE(lambda);
      CHECK(ka::modified_jeans_ratio(lambda, S) ==
            Approx(modified_jeans_ratio_by_quadrature(lambda, S)).epsilon(1e-10).scale(0));
    }
  }
  // Downward drifts, where the closed form's erfc term has the opposite sign; lambda = 900 reaches
  // sqrt(lambda) - S >= 25, where e^(x^2) erfc(x) switches to its asymptotic series.
  for (const double S : {-1e-3, -0.3, -1.0, -3.0, -10.0}) {
    for (const double lambda : {0.0, 3.0, 40.0, 900.0}) {
      CAPTURE(S);
      CAPTURE(lambda);
      CHECK(ka::modified_jeans_ratio(lambda, S) ==
            Approx(modified_jeans_ratio_by_quadrature(lambda, S)).epsilon(1e-10).scale(0));
    }
  }
}

TEST_CASE("Jeans factor reproduces the formulas.md table to its printed digits") {
  struct Row {
    double lambda, printed, half_unit;
  };
  const Row table[] = {{0, 1, 0.5},           {1, 0.7358, 5e-5},     {2, 0.4060, 5e-5},
                       {3, 0.1991, 5e-5},     {4, 0.09158, 5e-6},    {5, 0.04043, 5e-6},
                       {6, 0.01735, 5e-6},    {8, 3.019e-3, 5e-7},   {10, 4.994e-4, 5e-8},
                       {12, 7.987e-5, 5e-9},  {15, 4.894e-6, 5e-10}};
  for (const Row& row : table) {
    CAPTURE(row.lambda);
    CHECK(ka::jeans_escape_factor(row.lambda) == Approx(row.printed).epsilon(row.half_unit / row.printed).scale(0));
  }
  CHECK(ka::jeans_escape_factor(0.0) == 1.0);
}

TEST_CASE("modified Jeans ratio reproduces the formulas.md table to its printed digits") {
  struct Row {
    double S, lambda, printed;
  };
  const Row table[] = {{0.1, 3, 1.3072}, {0.1, 6, 1.4240}, {0.1, 15, 1.7185},
                       {0.3, 3, 2.1705}, {0.3, 6, 2.8468}, {0.3, 15, 5.2390}};
  for (const Row& row : table) {
    CAPTURE(row.S);
    CAPTURE(row.lambda);
    CHECK(ka::modified_jeans_ratio(row.lambda, row.S) == Approx(row.printed).epsilon(5e-5 / row.printed).scale(0));
  }
}

TEST_CASE("modified Jeans ratio at small S follows its Taylor series about the Jeans flux") {
  // Expanding exp(2 v S mu) in the drifting Maxwellian: ratio = 1 + c1 S + c2 S^2 + O(S^3) with
  // c1 = (4/3) Gamma(5/2, lambda) e^lambda / (1+lambda), c2 = (lambda^2 + lambda + 1)/(1 + lambda).
  for (const double lambda : {0.0, 1.0, 6.0, 40.0}) {
    CAPTURE(lambda);
    const double c1 = 4.0 / 3.0 * boost::math::tgamma(2.5, lambda) * std::exp(lambda) / (1.0 + lambda);
    const double c2 = (lambda * lambda + lambda + 1.0) / (1.0 + lambda);
    CHECK(ka::modified_jeans_ratio(lambda, 0.0) == Approx(1.0).epsilon(1e-15).scale(0));
    const double S = 1e-4;
    const double ratio = ka::modified_jeans_ratio(lambda, S);
    CHECK((ratio - 1.0) / S == Approx(c1).epsilon(1e-3).scale(0));
    CHECK((ratio - 1.0 - c1 * S) / (S * S) == Approx(c2).epsilon(1e-2).scale(0));
  }
}

TEST_CASE("modified Jeans flux tends to the bulk flux n u at large S") {
  // F_J = n sqrt(2kT/m) (1+lambda) e^-lambda / (2 sqrt(pi)), so n u / F_J = 2 sqrt(pi) S e^lambda / (1+lambda);
  // the missing slow molecules are a fraction of order exp(-(S - sqrt(lambda))^2).
  const double S = 10.0;
  for (const double lambda : {0.0, 1.0, 3.0, 6.0, 15.0}) {
    CAPTURE(lambda);
    const double bulk = 2.0 * std::sqrt(pi) * S * std::exp(lambda) / (1.0 + lambda);
    CHECK(ka::modified_jeans_ratio(lambda, S) == Approx(bulk).epsilon(1e-12).scale(0));
  }
}

TEST_CASE("dimensionless Jeans rates equal the SI rates divided by Phi00 (N2 case)") {
  const double m = nitrogen_mass;
  const double T0 = 100.0;
  const double R0 = 1e6;
  const double n0 = 1e18;
  const double C0 = std::sqrt(2.0 * boltzmann * T0 / m);
  const double Phi00 = phi00(R0, n0, T0, m);
  CHECK(Phi00 == Approx(2.0 * std::sqrt(pi) * R0 * R0 * n0 * C0).epsilon(1e-14).scale(0));

  const double r = 1.5, n = 0.01, T = 0.8, lambda0 = 10.0, u = 0.2;
  const double lambda = lambda0 / (r * T);
  // Phi_J = pi r^2 n cbar (1 + lambda) e^-lambda with cbar the mean speed, the second form in formulas.md.
  const double cbar = std::sqrt(8.0 * boltzmann * T * T0 / (pi * m));
  const double si_rate = pi * std::pow(r * R0, 2) * n * n0 * cbar * (1.0 + lambda) * std::exp(-lambda);
  CHECK(ka::jeans_rate(n * n0, T * T0, m, lambda, r * R0) == Approx(si_rate).epsilon(1e-13).scale(0));
  CHECK(ka::jeans_rate_over_phi00(r, n, T, lambda0) == Approx(si_rate / Phi00).epsilon(1e-13).scale(0));

  const double S = u * C0 / std::sqrt(2.0 * boltzmann * T * T0 / m);
  CHECK(ka::modified_jeans_rate_over_phi00(r, n, T, u, lambda0) ==
        Approx(si_rate * ka::modified_jeans_ratio(lambda, S) / Phi00).epsilon(1e-13).scale(0));
  // Fast drift: every molecule escapes, and 4 pi r^2 n u is 2 sqrt(pi) r^2 n u in Phi00.
  const double fast_u = 10.0 * std::sqrt(T);
  CHECK(ka::modified_jeans_rate_over_phi00(r, n, T, fast_u, lambda0) ==
        Approx(2.0 * std::sqrt(pi) * r * r * n * fast_u).epsilon(1e-12).scale(0));
}

TEST_CASE("Jeans functions reject bad input") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double m = nitrogen_mass;
  for (const double bad_lambda : {-1.0, nan, inf}) {
    CAPTURE(bad_lambda);
    CHECK_THROWS_AS(ka::jeans_escape_factor(bad_lambda), InputError);
    CHECK_THROWS_AS(ka::jeans_flux(1e18, 100.0, m, bad_lambda), InputError);
    CHECK_THROWS_AS(ka::jeans_energy_at_infinity_over_kT(bad_lambda), InputError);
    CHECK_THROWS_AS(ka::modified_jeans_ratio(bad_lambda, 0.1), InputError);
    CHECK_THROWS_AS(ka::jeans_rate_over_phi00(1.0, 1.0, 1.0, bad_lambda), InputError);
  }
  CHECK_THROWS_WITH_AS(ka::jeans_escape_factor(-1.0), "lambda = -1 is out of range (accepted: lambda >= 0, finite)",
                       InputError);
  CHECK_THROWS_AS(ka::jeans_flux(-1.0, 100.0, m, 1.0), InputError);
  CHECK_THROWS_AS(ka::jeans_flux(1e18, 0.0, m, 1.0), InputError);
  CHECK_THROWS_AS(ka::jeans_flux(1e18, 100.0, 0.0, 1.0), InputError);
  CHECK_THROWS_AS(ka::jeans_energy_flux(1e18, -5.0, m, 1.0), InputError);
  CHECK_THROWS_AS(ka::jeans_rate(1e18, 100.0, m, 1.0, 0.0), InputError);
  CHECK_THROWS_AS(ka::modified_jeans_ratio(1.0, nan), InputError);
  CHECK_THROWS_AS(ka::modified_jeans_ratio(1.0, inf), InputError);
  CHECK_THROWS_AS(ka::jeans_rate_over_phi00(0.0, 1.0, 1.0, 1.0), InputError);
  CHECK_THROWS_AS(ka::jeans_rate_over_phi00(1.0, -1.0, 1.0, 1.0), InputError);
  CHECK_THROWS_AS(ka::jeans_rate_over_phi00(1.0, 1.0, 0.0, 1.0), InputError);
  CHECK_THROWS_AS(ka::modified_jeans_rate_over_phi00(1.0, 1.0, 1.0, nan, 1.0), InputError);
  CHECK_THROWS_AS(ka::modified_jeans_rate_over_phi00(1.0, 1.0, -1.0, 0.1, 1.0), InputError);
}
