#include "kinescape/species.hpp"

#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace kinescape {

namespace {

using constants::atomic_mass_unit;

// Table A.1: VHS reference diameter, omega and viscosity at T_ref = 273 K; Table A.2: VSS diameter, alpha.
constexpr std::string_view bird_tables = "Bird 1994, Tables A.1 (VHS) and A.2 (VSS), T_ref = 273 K";
constexpr std::string_view no_table = "assumption, not in Bird 1994 Tables A.1/A.2";

// The paper gives the cross section, not the diameter.
constexpr double paper_n2_cross_section = 7.1e-19;  // m^2

// Molar masses are IUPAC standard atomic weights; Bird's tabulated masses agree to < 0.1%.
// Diameters are Bird's, given to three figures (so they reproduce his viscosities to < 1%).
const Species table[] = {
    {"N2-paper", 4.65e-26 / atomic_mass_unit, 4.65e-26, std::sqrt(paper_n2_cross_section / constants::pi),
     90.0, 0.5, std::nullopt, std::nullopt, "Volkov et al. 2011 (hard spheres)",
     "the paper's N2: m = 4.65e-26 kg, sigma = 7.1e-15 cm^2 = 'collision cross section at 90 K (Bird 1994)'; "
     "omega = 0.5 (hard spheres: sigma does not vary with T)"},
    {"N2", 28.014, 28.014 * atomic_mass_unit, 4.17e-10, 273.0, 0.74, 1.656e-5, VssParameters{4.11e-10, 1.36},
     bird_tables, ""},
    {"O2", 31.998, 31.998 * atomic_mass_unit, 4.07e-10, 273.0, 0.77, 1.919e-5, VssParameters{4.01e-10, 1.40},
     bird_tables, ""},
    {"CH4", 16.043, 16.043 * atomic_mass_unit, 4.83e-10, 273.0, 0.84, 1.024e-5, VssParameters{4.78e-10, 1.60},
     bird_tables, ""},
    {"CO2", 44.009, 44.009 * atomic_mass_unit, 5.62e-10, 273.0, 0.93, 1.380e-5, VssParameters{5.54e-10, 1.61},
     bird_tables, ""},
    {"H2", 2.016, 2.016 * atomic_mass_unit, 2.92e-10, 273.0, 0.67, 0.845e-5, VssParameters{2.88e-10, 1.35},
     bird_tables, ""},
    {"He", 4.002602, 4.002602 * atomic_mass_unit, 2.33e-10, 273.0, 0.66, 1.865e-5,
     VssParameters{2.30e-10, 1.26}, bird_tables, ""},
    {"Ar", 39.948, 39.948 * atomic_mass_unit, 4.17e-10, 273.0, 0.81, 2.117e-5, VssParameters{4.11e-10, 1.40},
     bird_tables, ""},
    {"O", 15.999, 15.999 * atomic_mass_unit, 3.0e-10, 273.0, 0.80, std::nullopt, std::nullopt, no_table,
     "assumption: d = 3.0e-10 m, omega = 0.80 at 273 K as in common DSMC air models (e.g. SPARTA "
     "data/air.vss); override with --sigma where a better value is known"},
    {"H", 1.008, 1.008 * atomic_mass_unit, 2.5e-10, 273.0, 0.5, std::nullopt, std::nullopt, no_table,
     "assumption: rough hard-sphere diameter 2.5e-10 m (below H2's 2.92e-10 m), omega = 0.5; override with "
     "--sigma where a better value is known"},
};

bool same_name(std::string_view a, std::string_view b) {
  return std::ranges::equal(a, b, [](char x, char y) {
    return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
  });
}

}  // namespace

double Species::cross_section() const { return constants::pi * diameter * diameter; }

std::span<const Species> all_species() { return table; }

std::string species_names() {
  std::string names;
  for (const auto& s : table) names += (names.empty() ? "" : ", ") + std::string(s.name);
  return names;
}

const Species& find_species(std::string_view name) {
  for (const auto& s : table)
    if (same_name(s.name, name)) return s;
  throw InputError("unknown species '" + std::string(name) + "' (accepted: " + species_names() + ")");
}

double vhs_cross_section(const Species& species, double t) {
  require_positive("T", t);
  return species.cross_section() * std::pow(species.t_ref / t, species.omega - 0.5);
}

}  // namespace kinescape
