#pragma once
// Scaling between the physical set-up (body, source surface, gas) and the two numbers that fix the
// dimensionless hard-sphere solution, lambda0 and Kn0 (DESIGN.md section 1). SI throughout.
#include <string_view>

namespace kinescape {

/// A physical set-up: body, source surface R0 held at (n0, T0), and the gas.
struct PhysicalCase {
  double gm;     ///< G M of the body [m^3 s^-2]
  double r0;     ///< source radius [m]
  double t0;     ///< source temperature [K]
  double n0;     ///< source number density [m^-3]
  double m;      ///< molecular mass [kg]
  double sigma;  ///< hard-sphere cross section [m^2]
};

/// The dimensionless numbers of a PhysicalCase and the units that turn results back into SI.
struct ScaledCase {
  double lambda0;  ///< Jeans parameter G M m / (k T0 R0)
  double kn0;      ///< Knudsen number l0 / R0
  double kn_r0;    ///< local Knudsen number l0 / H0 = lambda0 Kn0
  double l0;       ///< mean free path at R0, 1 / (sqrt(2) n0 sigma) [m]
  double h0;       ///< scale height at R0, k T0 R0^2 / (G M m) [m]
  double c0;       ///< speed unit sqrt(2 k T0 / m) [m/s]
  double v_esc0;   ///< escape speed at R0, sqrt(2 G M / R0) [m/s]
  double phi00;    ///< rate unit 4 pi R0^2 n0 sqrt(k T0 / (2 pi m)) [s^-1]
  double q0;       ///< heat-flux unit n0 k T0 C0 [W m^-2]
  double t_ref;    ///< time unit R0 / C0 [s]
};

/// lambda0, Kn0 and the SI units of a physical set-up; every field must be positive and finite.
ScaledCase scale(const PhysicalCase& physical);

/// What a body and its source surface must be to give a chosen (lambda0, Kn0).
struct BodyForScaled {
  double mass;  ///< body mass M [kg]
  double gm;    ///< G M [m^3 s^-2]
  double n0;    ///< source number density [m^-3]
};

/// Body mass and n0 that give (lambda0, Kn0) for a gas (m [kg], sigma [m^2]) at T0 [K], R0 [m].
BodyForScaled physical_for(double lambda0, double kn0, double m, double sigma, double t0, double r0);

/// Parses a number with an optional unit suffix into SI. dimension is one of: length (m, km, cm,
/// R_earth), density (m-3, cm-3), mass (kg, g, amu, M_earth), temperature (K), cross section (m2,
/// cm2), speed (m/s, km/s). No suffix means SI. Bad text -> InputError naming it and the suffixes.
double parse_quantity(std::string_view text, std::string_view dimension);

}  // namespace kinescape
