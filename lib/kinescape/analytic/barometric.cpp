#include "kinescape/analytic/barometric.hpp"

#include <boost/math/special_functions/expint.hpp>
#include <cmath>

#include "kinescape/error.hpp"

namespace kinescape::analytic {

double barometric_density(double lambda0, double r) {
  require_at_least("lambda0", lambda0, 0.0);
  require_positive("r", r);
  return std::exp(lambda0 * (1.0 / r - 1.0));
}

double barometric_column(double lambda0, double r_lo, double r_hi) {
  require_at_least("lambda0", lambda0, 0.0);
  require_positive("r_lo", r_lo);
  require_at_least("r_hi", r_hi, r_lo);
  require_between("lambda0/r_lo", lambda0 / r_lo, 0.0, 700.0);  // beyond, Ei(lambda0/r) overflows
  if (lambda0 == 0.0) return r_hi - r_lo;
  // With t = lambda0/r: Int e^(lambda0/r) dr = r e^(lambda0/r) - lambda0 Ei(lambda0/r).
  const auto antiderivative = [&](double r) {
    return r * barometric_density(lambda0, r) - lambda0 * std::exp(-lambda0) * boost::math::expint(lambda0 / r);
  };
  return antiderivative(r_hi) - antiderivative(r_lo);
}

}  // namespace kinescape::analytic
