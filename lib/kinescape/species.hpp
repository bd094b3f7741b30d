#pragma once
// Molecular data of the gases the toolkit knows by name: mass, collision diameter and the VHS/VSS
// parameters of Bird (1994), "Molecular Gas Dynamics and the Direct Simulation of Gas Flows",
// Appendix A (Table A.1: VHS; Table A.2: VSS; both at the reference temperature 273 K).
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace kinescape {

/// Variable-soft-sphere parameters (Bird 1994, Table A.2, T_ref = 273 K).
struct VssParameters {
  double diameter;  ///< VSS reference diameter [m]
  double alpha;     ///< scattering exponent (1 = isotropic, as VHS; > 1 = forward-peaked)
};

struct Species {
  std::string_view name;
  double molar_mass;                    ///< [amu]
  double mass;                          ///< molecular mass [kg] = molar_mass * amu
  double diameter;                      ///< reference collision diameter [m] at t_ref
  double t_ref;                         ///< reference temperature of diameter [K]
  double omega;                         ///< VHS viscosity-temperature exponent (0.5 = hard sphere)
  std::optional<double> viscosity_ref;  ///< viscosity at t_ref [Pa s] the diameter derives from
  std::optional<VssParameters> vss;     ///< absent where Bird tabulates no VSS data
  std::string_view source;              ///< where diameter, omega and alpha come from
  std::string_view note;                ///< assumptions; empty when every value is tabulated

  /// Reference cross section pi d^2 [m^2] at t_ref.
  double cross_section() const;
};

/// Every species in the table.
std::span<const Species> all_species();

/// The species called name (case-insensitive). Unknown name -> InputError listing the accepted names.
const Species& find_species(std::string_view name);

/// The accepted names, comma-separated.
std::string species_names();

/// VHS cross section [m^2] at temperature t [K]: sigma_ref (t_ref / t)^(omega - 1/2), the hard-sphere
/// cross section that gives the VHS gas its equilibrium mean free path at t (Bird 1994, Ch. 4).
double vhs_cross_section(const Species& species, double t);

}  // namespace kinescape
