#include "kinescape/species.hpp"

#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <string>

using kinescape::find_species;
using kinescape::InputError;
using kinescape::Species;
namespace constants = kinescape::constants;

namespace {

doctest::Approx rel(double value, double rtol) { return doctest::Approx(value).epsilon(rtol).scale(0); }

/// Viscosity of a VSS gas at T (Bird 1994, Ch. 4; alpha = 1 is the VHS model):
/// mu = 5 (alpha+1)(alpha+2) sqrt(m k T / pi) / (4 alpha (5 - 2 omega)(7 - 2 omega) d^2).
double bird_viscosity(double m, double t, double omega, double d, double alpha) {
  return 5.0 * (alpha + 1.0) * (alpha + 2.0) * std::sqrt(m * constants::boltzmann * t / constants::pi) /
         (4.0 * alpha * (5.0 - 2.0 * omega) * (7.0 - 2.0 * omega) * d * d);
}

}  // namespace

TEST_CASE("species lookup ignores case and rejects unknown names with the accepted list") {
  CHECK(find_species("n2").name == "N2");
  CHECK(find_species("N2-PAPER").name == "N2-paper");
  CHECK(find_species("ch4").name == "CH4");
  for (const char* name : {"N2", "O", "CH4", "H2", "H", "He", "Ar", "N2-paper"})
    CHECK_NOTHROW(find_species(name));
  // Names are unique: each species is found as itself.
  for (const Species& s : kinescape::all_species()) CHECK(&find_species(s.name) == &s);
  CHECK_THROWS_WITH_AS(find_species("Xe"), doctest::Contains("unknown species 'Xe' (accepted: N2-paper, N2,"),
                       InputError);
  CHECK_THROWS_AS(find_species(""), InputError);
}

TEST_CASE("the paper's N2 is m = 4.65e-26 kg with sigma = 7.1e-15 cm^2 at every temperature") {
  const Species& paper = find_species("N2-paper");
  CHECK(paper.mass == rel(4.65e-26, 1e-15));
  CHECK(paper.cross_section() == rel(7.1e-15 * 1e-4, 1e-14));
  CHECK(kinescape::vhs_cross_section(paper, 100.0) == rel(7.1e-19, 1e-14));
  CHECK(kinescape::vhs_cross_section(paper, 1000.0) == rel(7.1e-19, 1e-14));
  CHECK_FALSE(paper.vss.has_value());
  CHECK_FALSE(paper.note.empty());
}

TEST_CASE("Bird's N2 VHS data give the paper's 'cross section at 90 K'") {
  // Independent data point: the paper quotes 7.1e-15 cm^2 for N2 at 90 K from Bird 1994; Bird's
  // Table A.1 (d = 4.17e-10 m, omega = 0.74 at 273 K) must reproduce it to its 2-figure rounding.
  CHECK(kinescape::vhs_cross_section(find_species("N2"), 90.0) == rel(7.1e-19, 0.01));
  // At the reference temperature the VHS cross section is pi d^2 itself.
  const Species& n2 = find_species("N2");
  CHECK(kinescape::vhs_cross_section(n2, n2.t_ref) == rel(constants::pi * 4.17e-10 * 4.17e-10, 1e-14));
  CHECK_THROWS_AS(kinescape::vhs_cross_section(n2, 0.0), InputError);
}

TEST_CASE("molecular masses follow from molar masses and match Bird's Table A.1 masses") {
  for (const Species& s : kinescape::all_species())
    CHECK(s.mass == rel(s.molar_mass * constants::atomic_mass_unit, 1e-14));
  // Bird 1994 Table A.1, molecular mass in 1e-27 kg (three or four figures).
  const std::map<std::string, double> bird_mass = {{"N2", 46.5}, {"O2", 53.12}, {"CH4", 26.63}, {"CO2", 73.1},
                                                   {"H2", 3.34}, {"He", 6.65},  {"Ar", 66.3}};
  for (const auto& [name, mass] : bird_mass) {
    CAPTURE(name);
    CHECK(find_species(name).mass == rel(mass * 1e-27, 3e-3));
  }
  // Atomic O and H: half of O2 and H2 (standard atomic weights).
  CHECK(find_species("O").mass == rel(find_species("O2").mass / 2, 1e-4));
  CHECK(find_species("H").mass == rel(find_species("H2").mass / 2, 1e-3));
}

TEST_CASE("tabulated diameters reproduce Bird's tabulated viscosities (VHS and VSS)") {
  // Bird derives d from the measured viscosity at 273 K; the three-figure diameters give it back to
  // 0.7% (worst: H2), so 1% catches a transcription error in d, omega, alpha or the mass.
  int checked = 0;
  for (const Species& s : kinescape::all_species()) {
    CAPTURE(s.name);
    if (!s.viscosity_ref) {
      CHECK((s.note.find("assumption") != std::string_view::npos || s.name == "N2-paper"));
      continue;
    }
    CHECK(s.t_ref == 273.0);
    CHECK(s.note.empty());
    CHECK(bird_viscosity(s.mass, s.t_ref, s.omega, s.diameter, 1.0) == rel(*s.viscosity_ref, 1e-2));
    REQUIRE(s.vss.has_value());
    CHECK(bird_viscosity(s.mass, s.t_ref, s.omega, s.vss->diameter, s.vss->alpha) ==
          rel(*s.viscosity_ref, 1e-2));
    CHECK(s.vss->alpha > 1.0);  // every Bird gas scatters forward of isotropic
    ++checked;
  }
  CHECK(checked == 7);
}

TEST_CASE("the hard-sphere limit of Bird's viscosity is the Chapman-Enskog first approximation") {
  // omega = 1/2, alpha = 1: mu = (5/16) sqrt(m k T / pi) / d^2 (formulas.md), a second formula for the
  // function the previous test relies on.
  const double m = 4.65e-26, t = 273.0, d = 4.0e-10;
  const double chapman_enskog =
      5.0 / 16.0 * std::sqrt(m * constants::boltzmann * t / constants::pi) / (d * d);
  CHECK(bird_viscosity(m, t, 0.5, d, 1.0) == rel(chapman_enskog, 1e-14));
}
