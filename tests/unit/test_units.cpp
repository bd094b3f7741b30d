#include "kinescape/units.hpp"

#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"

#include <doctest/doctest.h>
#include <boost/math/quadrature/exp_sinh.hpp>

#include <cmath>
#include <limits>

using kinescape::InputError;
using kinescape::parse_quantity;
using kinescape::PhysicalCase;
using kinescape::ScaledCase;
namespace constants = kinescape::constants;

namespace {

doctest::Approx rel(double value, double rtol) { return doctest::Approx(value).epsilon(rtol).scale(0); }

constexpr double k = constants::boltzmann;

// The paper's set-up: N2 hard spheres, T0 = 100 K, R0 = 1000 km.
constexpr double paper_m = 4.65e-26, paper_sigma = 7.1e-19, paper_t0 = 100.0, paper_r0 = 1.0e6;

}  // namespace

TEST_CASE("the paper's N2 set-up at lambda0 = 10, Kn0 = 1e-3 needs M ~ 4.45e21 kg and n0 ~ 1e15 m^-3") {
  const auto body = kinescape::physical_for(10.0, 1e-3, paper_m, paper_sigma, paper_t0, paper_r0);
  // The definitions, inverted by hand: lambda0 = G M m/(k T0 R0), Kn0 = 1/(sqrt(2) n0 sigma R0).
  const double mass = 10.0 * k * paper_t0 * paper_r0 / (constants::gravitational * paper_m);
  const double n0 = 1.0 / (std::sqrt(2.0) * paper_sigma * 1e-3 * paper_r0);
  CHECK(body.mass == rel(mass, 1e-14));
  CHECK(body.gm == rel(constants::gravitational * mass, 1e-14));
  CHECK(body.n0 == rel(n0, 1e-14));
  // Orders of magnitude, worked out on paper: M = 1.3806e-14 / 3.1035e-36 kg, n0 = 1 / 1.0041e-15 m^-3.
  CHECK(body.mass == rel(4.4486e21, 1e-4));
  CHECK(body.n0 == rel(9.9593e14, 1e-4));
}

TEST_CASE("scale(physical_for(lambda0, Kn0)) returns lambda0 and Kn0") {
  for (double lambda0 : {0.01, 2.1, 10.0, 23.0})
    for (double kn0 : {3e-4, 1e-2, 5.0})
      for (double m : {paper_m, 1.67e-27, 7.3e-26}) {
        CAPTURE(lambda0);
        CAPTURE(kn0);
        CAPTURE(m);
        const double sigma = 3e-19, t0 = 83.0, r0 = 3.6e6;
        const auto body = kinescape::physical_for(lambda0, kn0, m, sigma, t0, r0);
        const ScaledCase s = kinescape::scale({body.gm, r0, t0, body.n0, m, sigma});
        CHECK(s.lambda0 == rel(lambda0, 1e-12));
        CHECK(s.kn0 == rel(kn0, 1e-12));
      }
}

TEST_CASE("scaled units satisfy the identities of DESIGN.md section 1") {
  const PhysicalCase p{8.696e11, 3.6e6, 83.0, 3.8e13, paper_m, paper_sigma};
  const ScaledCase s = kinescape::scale(p);
  CHECK(s.kn_r0 == rel(s.lambda0 * s.kn0, 1e-14));
  CHECK(s.kn_r0 == rel(s.l0 / s.h0, 1e-14));                                   // Kn(R0) = l0/H0
  CHECK(s.h0 == rel(k * p.t0 * p.r0 * p.r0 / (p.gm * p.m), 1e-14));            // H = kT r^2/(GMm)
  CHECK(s.v_esc0 * s.v_esc0 == rel(s.lambda0 * s.c0 * s.c0, 1e-14));           // v_esc^2 = lambda0 C0^2
  CHECK(p.gm == rel(s.lambda0 * s.c0 * s.c0 * p.r0 / 2.0, 1e-14));             // GM = lambda0 C0^2 R0/2
  CHECK(p.n0 * p.sigma * p.r0 == rel(1.0 / (std::sqrt(2.0) * s.kn0), 1e-14));  // sigma n0 R0
  CHECK(s.phi00 == rel(2.0 * std::sqrt(constants::pi) * p.r0 * p.r0 * p.n0 * s.c0, 1e-14));
  CHECK(s.q0 == rel(0.5 * p.m * p.n0 * s.c0 * s.c0 * s.c0, 1e-14));  // kT0 = m C0^2/2
  CHECK(s.t_ref * s.c0 == rel(p.r0, 1e-14));
}

TEST_CASE("Phi00 is the one-way Maxwellian flux through the sphere R0 (quadrature)") {
  const PhysicalCase p{8.696e11, 3.6e6, 83.0, 3.8e13, paper_m, paper_sigma};
  const double a = p.m / (2.0 * k * p.t0);
  // Upward flux per unit area: Int_0^inf v_r n0 sqrt(a/pi) exp(-a v_r^2) dv_r.
  const auto integrand = [&](double v) {
    return v * p.n0 * std::sqrt(a / constants::pi) * std::exp(-a * v * v);
  };
  const double flux = boost::math::quadrature::exp_sinh<double>().integrate(integrand);
  CHECK(kinescape::scale(p).phi00 == rel(4.0 * constants::pi * p.r0 * p.r0 * flux, 1e-10));
}

TEST_CASE("Pluto at solar-medium heating scales to lambda0 ~ 10, Kn0 ~ 0.01 (published A.2)") {
  // R0 ~ 3600 km, n0 ~ 3.8e7 cm^-3, T0 ~ 83 K, N2; Pluto M = 1.303e22 kg.
  const PhysicalCase p{constants::gravitational * parse_quantity("1.303e22kg", "mass"),
                       parse_quantity("3600km", "length"),
                       parse_quantity("83K", "temperature"),
                       parse_quantity("3.8e7cm-3", "density"),
                       paper_m,
                       parse_quantity("7.1e-15cm2", "cross section")};
  const ScaledCase s = kinescape::scale(p);
  CHECK(s.lambda0 == rel(9.8, 0.01));  // "lambda0 ~ 10"
  CHECK(s.kn0 > 0.005);                // "Kn0 ~ 0.01": 7.3e-3 with the paper's sigma
  CHECK(s.kn0 < 0.02);
}

TEST_CASE("scale and physical_for reject non-positive and non-finite inputs") {
  const PhysicalCase good{1e11, 1e6, 100.0, 1e15, paper_m, paper_sigma};
  CHECK_NOTHROW(kinescape::scale(good));
  for (double bad :
       {0.0, -1.0, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    CAPTURE(bad);
    for (double PhysicalCase::*field : {&PhysicalCase::gm, &PhysicalCase::r0, &PhysicalCase::t0,
                                        &PhysicalCase::n0, &PhysicalCase::m, &PhysicalCase::sigma}) {
      PhysicalCase p = good;
      p.*field = bad;
      CHECK_THROWS_AS(kinescape::scale(p), InputError);
    }
  }
  CHECK_THROWS_WITH_AS(kinescape::scale({1e11, 1e6, -5.0, 1e15, paper_m, paper_sigma}),
                       "T0 = -5 is out of range (accepted: T0 > 0, finite)", InputError);
  CHECK_NOTHROW(kinescape::physical_for(0.0, 1e-3, paper_m, paper_sigma, 100.0, 1e6));  // no gravity
  CHECK_THROWS_AS(kinescape::physical_for(-1.0, 1e-3, paper_m, paper_sigma, 100.0, 1e6), InputError);
  CHECK_THROWS_AS(kinescape::physical_for(std::nan(""), 1e-3, paper_m, paper_sigma, 100.0, 1e6), InputError);
  CHECK_THROWS_AS(kinescape::physical_for(1.0, 0.0, paper_m, paper_sigma, 100.0, 1e6), InputError);
  CHECK_THROWS_AS(kinescape::physical_for(1.0, 1e-3, paper_m, paper_sigma, 0.0, 1e6), InputError);
}

TEST_CASE("parse_quantity reads SI numbers and unit suffixes") {
  CHECK(parse_quantity("3600km", "length") == rel(3.6e6, 1e-15));
  CHECK(parse_quantity("3.8e7cm-3", "density") == rel(3.8e13, 1e-15));
  CHECK(parse_quantity(" 3.8e7 cm^-3 ", "density") == rel(3.8e13, 1e-15));
  CHECK(parse_quantity("1e15", "density") == 1e15);
  CHECK(parse_quantity("1e15m-3", "density") == 1e15);
  CHECK(parse_quantity("250cm", "length") == rel(2.5, 1e-15));
  CHECK(parse_quantity("2R_earth", "length") == rel(1.2742e7, 1e-15));
  CHECK(parse_quantity("28amu", "mass") == rel(28 * 1.66053906660e-27, 1e-15));
  CHECK(parse_quantity("5g", "mass") == rel(5e-3, 1e-15));
  CHECK(parse_quantity("1.3e22kg", "mass") == 1.3e22);
  CHECK(parse_quantity("1M_earth", "mass") == rel(5.9722e24, 1e-15));
  CHECK(parse_quantity("100K", "temperature") == 100.0);
  CHECK(parse_quantity("+83", "temperature") == 83.0);
  CHECK(parse_quantity("7.1e-15cm2", "cross section") == rel(7.1e-19, 1e-15));
  CHECK(parse_quantity("7.1e-19m^2", "cross section") == rel(7.1e-19, 1e-15));
  CHECK(parse_quantity("0.5km/s", "speed") == rel(500.0, 1e-15));
  CHECK(parse_quantity("-120m/s", "speed") == -120.0);  // the sign is the caller's to check
}

TEST_CASE("parse_quantity rejects bad text naming it and the accepted suffixes") {
  CHECK_THROWS_WITH_AS(
      parse_quantity("3600 furlongs", "length"),
      "cannot read '3600 furlongs' as a length (accepted: a number, optionally followed by one of "
      "m, km, cm, R_earth)",
      InputError);
  CHECK_THROWS_WITH_AS(parse_quantity("3.8e7cm3", "density"), doctest::Contains("'3.8e7cm3' as a density"),
                       InputError);
  CHECK_THROWS_AS(parse_quantity("km", "length"), InputError);
  CHECK_THROWS_AS(parse_quantity("", "length"), InputError);
  CHECK_THROWS_AS(parse_quantity("5em", "length"), InputError);
  CHECK_THROWS_AS(parse_quantity("1e999", "length"), InputError);
  CHECK_THROWS_AS(parse_quantity("3.8e7cm-3", "length"), InputError);  // a density is not a length
  CHECK_THROWS_AS(parse_quantity("100C", "temperature"), InputError);
  // A dimension the function does not know is a programming error, not bad input.
  CHECK_THROWS_WITH(parse_quantity("1", "luminosity"), "parse_quantity: unknown dimension luminosity");
}
