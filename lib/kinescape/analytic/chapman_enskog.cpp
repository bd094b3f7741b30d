#include "kinescape/analytic/chapman_enskog.hpp"

#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"

#include <cmath>
#include <cstddef>
#include <string>

namespace kinescape::analytic {

using constants::boltzmann;
using constants::pi;

double ce_viscosity(double m, double d, double T) {
  require_positive("m", m);
  require_positive("d", d);
  require_positive("T", T);
  return 5.0 / 16.0 * std::sqrt(m * boltzmann * T / pi) / (d * d);
}

double ce_conductivity(double m, double d, double T) { return 15.0 / 4.0 * boltzmann / m * ce_viscosity(m, d, T); }

double hard_sphere_diameter(double sigma) {
  require_positive("sigma", sigma);
  return std::sqrt(sigma / pi);
}

// kappa = (75/64) (k/sigma) sqrt(pi k T0 T / m) with k T0 / m = C0^2 / 2 and 1 / (sigma n0 R0) = sqrt(2) Kn0.
double ce_conductivity_dimensionless(double T, double kn0) {
  require_positive("T", T);
  require_positive("Kn0", kn0);
  return 75.0 / 64.0 * std::sqrt(pi) * kn0 * std::sqrt(T);
}

namespace {

/// Derivative at x of the parabola through (a, fa), (b, fb), (c, fc): exact for quadratics.
double parabola_slope(double x, double a, double b, double c, double fa, double fb, double fc) {
  return fa * (2.0 * x - b - c) / ((a - b) * (a - c)) + fb * (2.0 * x - a - c) / ((b - a) * (b - c)) +
         fc * (2.0 * x - a - b) / ((c - a) * (c - b));
}

void require_profile(std::span<const double> r, std::span<const double> T) {
  if (r.size() != T.size()) {
    throw InputError("Fourier flux: r and T differ in size (" + std::to_string(r.size()) + " vs " +
                     std::to_string(T.size()) + ")");
  }
  if (r.size() < 3) {
    throw InputError("Fourier flux: " + std::to_string(r.size()) + " points given (accepted: at least 3)");
  }
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!std::isfinite(r[i])) throw InputError("Fourier flux: r[" + std::to_string(i) + "] is not finite");
    if (i > 0 && !(r[i] > r[i - 1])) {
      throw InputError("Fourier flux: r must be strictly increasing (r[" + std::to_string(i) +
                       "] = " + format_number(r[i]) + " <= r[" + std::to_string(i - 1) + "] = " +
                       format_number(r[i - 1]) + ")");
    }
    require_positive("T[" + std::to_string(i) + "]", T[i]);
  }
}

}  // namespace

std::vector<double> fourier_heat_flux_over_q0(std::span<const double> r, std::span<const double> T, double kn0) {
  require_positive("Kn0", kn0);
  require_profile(r, T);
  const std::size_t size = r.size();
  std::vector<double> flux(size);
  for (std::size_t i = 0; i < size; ++i) {
    // Central stencil inside, the nearest three points (one-sided) at the ends.
    const std::size_t first = i == 0 ? 0 : (i == size - 1 ? size - 3 : i - 1);
    const double slope =
        parabola_slope(r[i], r[first], r[first + 1], r[first + 2], T[first], T[first + 1], T[first + 2]);
    flux[i] = -ce_conductivity_dimensionless(T[i], kn0) * slope;
  }
  return flux;
}

}  // namespace kinescape::analytic
