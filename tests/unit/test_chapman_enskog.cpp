#include "kinescape/analytic/chapman_enskog.hpp"

#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

using kinescape::InputError;
using kinescape::analytic::ce_conductivity;
using kinescape::analytic::ce_viscosity;
using kinescape::analytic::fourier_heat_flux_over_q0;
using kinescape::analytic::hard_sphere_diameter;

namespace {

constexpr double k = kinescape::constants::boltzmann;
constexpr double pi = kinescape::constants::pi;
// N2 as in the paper's simulations.
constexpr double m_n2 = 4.65e-26;
constexpr double sigma_n2 = 7.1e-19;

doctest::Approx relative(double x, double rtol) { return doctest::Approx(x).epsilon(rtol).scale(0); }

/// n + 1 points from a to b, each spacing a constant factor larger than the last: r_i = a (b/a)^(i/n).
std::vector<double> geometric_grid(double a, double b, std::size_t n) {
  std::vector<double> r(n + 1);
  for (std::size_t i = 0; i <= n; ++i) r[i] = a * std::pow(b / a, static_cast<double>(i) / static_cast<double>(n));
  return r;
}

double exact_flux_over_q0(double r, double kn0) {  // T = r^-0.7
  const double T = std::pow(r, -0.7);
  const double dT_dr = -0.7 * std::pow(r, -1.7);
  return -75.0 / 64.0 * std::sqrt(pi) * kn0 * std::sqrt(T) * dT_dr;
}

/// Largest relative error of the Fourier flux of T = r^-0.7 on a geometric grid over [1, 10].
double max_relative_error_power_law(std::size_t intervals, double kn0) {
  const std::vector<double> r = geometric_grid(1.0, 10.0, intervals);
  std::vector<double> T(r.size());
  std::transform(r.begin(), r.end(), T.begin(), [](double x) { return std::pow(x, -0.7); });
  const std::vector<double> q = fourier_heat_flux_over_q0(r, T, kn0);
  double worst = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double exact = exact_flux_over_q0(r[i], kn0);
    worst = std::max(worst, std::abs(q[i] - exact) / exact);
  }
  return worst;
}

}  // namespace

TEST_CASE("hard-sphere viscosity of N2 at 100 K equals the mean-free-path form") {
  const double d = hard_sphere_diameter(sigma_n2);
  CHECK(pi * d * d == relative(sigma_n2, 1e-15));
  const double T = 100.0;
  const double mu = ce_viscosity(m_n2, d, T);
  CHECK(mu == relative(6.2508e-6, 2e-5));  // by hand: 0.3125 * sqrt(6.4200e-47 / pi) / 2.2600e-19 Pa s
  // Second route: mu = (5 pi / 32) n m cbar l with cbar = sqrt(8kT/(pi m)), l = 1/(sqrt(2) n sigma);
  // the density cancels, so any n must give the same value.
  for (const double n : {1e15, 1e21}) {
    const double cbar = std::sqrt(8.0 * k * T / (pi * m_n2));
    const double l = 1.0 / (std::sqrt(2.0) * n * sigma_n2);
    CHECK(mu == relative(5.0 * pi / 32.0 * n * m_n2 * cbar * l, 1e-13));
  }
}

TEST_CASE("hard-sphere conductivity: Eucken ratio, sigma form, sqrt(T) scaling") {
  const double d = hard_sphere_diameter(sigma_n2);
  for (const double T : {50.0, 100.0, 1000.0}) {
    CAPTURE(T);
    const double kappa = ce_conductivity(m_n2, d, T);
    CHECK(kappa / ce_viscosity(m_n2, d, T) == relative(15.0 * k / (4.0 * m_n2), 1e-15));
    CHECK(kappa == relative(75.0 / 64.0 * (k / sigma_n2) * std::sqrt(pi * k * T / m_n2), 1e-13));
    CHECK(ce_conductivity(m_n2, d, 4.0 * T) == relative(2.0 * kappa, 1e-15));
  }
}

TEST_CASE("dimensionless Fourier flux equals the SI flux of N2 divided by q0") {
  // Independent route: SI conductivity and SI gradient for N2 at T0 = 100 K, R0 = 1000 km, n0 from Kn0.
  // T is quadratic in r, for which three-point differences are exact, so only the prefactor is tested.
  const double T0 = 100.0;
  const double R0 = 1e6;
  const double d = hard_sphere_diameter(sigma_n2);
  for (const double kn0 : {1e-3, 0.1}) {
    CAPTURE(kn0);
    const double n0 = 1.0 / (std::sqrt(2.0) * sigma_n2 * kn0 * R0);
    const double C0 = std::sqrt(2.0 * k * T0 / m_n2);
    const double q0 = n0 * k * T0 * C0;
    const std::vector<double> r = geometric_grid(1.0, 3.0, 6);
    std::vector<double> T(r.size());
    std::transform(r.begin(), r.end(), T.begin(),
                   [](double x) { return 1.0 + 0.3 * (x - 1.0) - 0.05 * (x - 1.0) * (x - 1.0); });
    const std::vector<double> q = fourier_heat_flux_over_q0(r, T, kn0);
    REQUIRE(q.size() == r.size());
    for (std::size_t i = 0; i < r.size(); ++i) {
      CAPTURE(r[i]);
      const double dT_dr_si = T0 / R0 * (0.3 - 0.1 * (r[i] - 1.0));
      const double q_si = -ce_conductivity(m_n2, d, T0 * T[i]) * dT_dr_si;
      CHECK(q[i] == relative(q_si / q0, 1e-10));
    }
  }
}

TEST_CASE("Fourier flux converges at second order on a non-uniform grid") {
  const double kn0 = 0.01;
  const double coarse = max_relative_error_power_law(40, kn0);
  const double fine = max_relative_error_power_law(80, kn0);  // every spacing halved (geometric midpoints)
  const double order = std::log2(coarse / fine);
  CAPTURE(coarse);
  CAPTURE(fine);
  CHECK(order >= 1.8);
  CHECK(order <= 2.2);
  CHECK(fine < 2e-3);
}

TEST_CASE("bad Fourier-flux input throws InputError") {
  const std::vector<double> r{1.0, 1.5, 2.0, 3.0};
  const std::vector<double> T{1.0, 0.9, 0.8, 0.7};
  CHECK_NOTHROW(fourier_heat_flux_over_q0(r, T, 0.01));
  CHECK_THROWS_AS(fourier_heat_flux_over_q0(std::vector<double>{1.0, 1.5, 1.5, 3.0}, T, 0.01), InputError);
  CHECK_THROWS_AS(fourier_heat_flux_over_q0(std::vector<double>{1.0, 2.0, 1.5, 3.0}, T, 0.01), InputError);
  CHECK_THROWS_AS(fourier_heat_flux_over_q0(r, std::vector<double>{1.0, 0.9, 0.8}, 0.01), InputError);
  CHECK_THROWS_AS(fourier_heat_flux_over_q0(std::vector<double>{1.0, 2.0}, std::vector<double>{1.0, 0.9}, 0.01),
                  InputError);
  CHECK_THROWS_AS(fourier_heat_flux_over_q0(r, std::vector<double>{1.0, 0.0, 0.8, 0.7}, 0.01), InputError);
  CHECK_THROWS_AS(fourier_heat_flux_over_q0(r, std::vector<double>{1.0, -0.9, 0.8, 0.7}, 0.01), InputError);
  CHECK_THROWS_AS(fourier_heat_flux_over_q0(r, T, 0.0), InputError);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(fourier_heat_flux_over_q0(std::vector<double>{1.0, nan, 2.0, 3.0}, T, 0.01), InputError);
  CHECK_THROWS_AS(ce_viscosity(m_n2, 0.0, 100.0), InputError);
  CHECK_THROWS_AS(ce_conductivity(m_n2, 1e-10, -1.0), InputError);
  CHECK_THROWS_AS(hard_sphere_diameter(0.0), InputError);
}
