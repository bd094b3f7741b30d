#include "kinescape/analytic/barometric.hpp"

#include <doctest/doctest.h>

#include <boost/math/quadrature/tanh_sinh.hpp>
#include <cmath>
#include <limits>

#include "kinescape/error.hpp"

namespace ka = kinescape::analytic;
using doctest::Approx;
using kinescape::InputError;

TEST_CASE("barometric density solves the hydrostatic equation dp/dr = -n GMm/r^2 (RK4 from the source)") {
  // p = n k T0 and GMm = lambda0 k T0 R0, so in R0, n0 units dn/dr = -lambda0 n / r^2 with n(1) = 1.
  for (const double lambda0 : {0.5, 6.0, 10.0, 15.0}) {
    CAPTURE(lambda0);
    const auto slope = [&](double r, double n) { return -lambda0 * n / (r * r); };
    const int steps = 200000;
    const double r_end = 40.0;
    const double h = (r_end - 1.0) / steps;
    double n = 1.0;
    for (int k = 0; k < steps; ++k) {
      const double r = 1.0 + k * h;
      const double k1 = slope(r, n);
      const double k2 = slope(r + h / 2, n + h / 2 * k1);
      const double k3 = slope(r + h / 2, n + h / 2 * k2);
      const double k4 = slope(r + h, n + h * k3);
      n += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      const int step = k + 1;
      if (step == steps / 39 || step == steps / 13 || step == steps) {
        const double radius = 1.0 + step * h;
        CAPTURE(radius);
        CHECK(ka::barometric_density(lambda0, radius) == Approx(n).epsilon(1e-10).scale(0));
      }
    }
  }
  CHECK(ka::barometric_density(7.0, 1.0) == 1.0);
  CHECK(ka::barometric_density(0.0, 12.0) == 1.0);
}

TEST_CASE("barometric column equals the quadrature of the density") {
  boost::math::quadrature::tanh_sinh<double> tanh_sinh;
  struct Span {
    double lo, hi;
  };
  for (const double lambda0 : {0.0, 2.0, 10.0, 40.0, 100.0}) {
    for (const Span s : {Span{1.0, 40.0}, Span{1.5, 3.0}, Span{0.8, 1.2}, Span{5.0, 1000.0}}) {
      CAPTURE(lambda0);
      CAPTURE(s.lo);
      CAPTURE(s.hi);
      const double quadrature = tanh_sinh.integrate(
          [&](double r) { return std::exp(lambda0 * (1.0 / r - 1.0)); }, s.lo, s.hi, 1e-14);
      // The closed form subtracts terms of size ~lambda0 times the result at large lambda0.
      CHECK(ka::barometric_column(lambda0, s.lo, s.hi) == Approx(quadrature).epsilon(1e-12 * (1.0 + lambda0)).scale(0));
    }
  }
  CHECK(ka::barometric_column(10.0, 2.0, 2.0) == 0.0);
}

TEST_CASE("barometric inputs out of range are rejected") {
  CHECK_THROWS_AS(ka::barometric_density(-1.0, 2.0), InputError);
  CHECK_THROWS_WITH_AS(ka::barometric_density(2.0, 0.0), "r = 0 is out of range (accepted: r > 0, finite)",
                       InputError);
  CHECK_THROWS_AS(ka::barometric_column(2.0, 3.0, 2.0), InputError);
  CHECK_THROWS_AS(ka::barometric_column(2.0, 0.0, 2.0), InputError);
  CHECK_THROWS_AS(ka::barometric_column(2.0, 1.0, std::numeric_limits<double>::infinity()), InputError);
  CHECK_THROWS_AS(ka::barometric_column(800.0, 1.0, 2.0), InputError);
}
