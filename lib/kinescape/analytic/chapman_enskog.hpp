#pragma once
// Chapman-Enskog transport coefficients of hard spheres, first approximation (higher approximations
// raise mu by ~1.6% and kappa by ~2.5%), and the Fourier heat flux of a sampled temperature profile.
#include <span>
#include <vector>

namespace kinescape::analytic {

/// Viscosity (5/16) sqrt(m k T / pi) / d^2 [Pa s] of hard spheres of mass m [kg], diameter d [m] at T [K].
double ce_viscosity(double m, double d, double T);
/// Thermal conductivity (15/4) (k/m) mu [W m^-1 K^-1] of hard spheres (SI, as ce_viscosity).
double ce_conductivity(double m, double d, double T);
/// Hard-sphere diameter sqrt(sigma / pi) [m] of the total cross section sigma [m^2].
double hard_sphere_diameter(double sigma);

/// Conductivity (75/64) sqrt(pi) Kn0 sqrt(T) in units of n0 k C0 R0 (so q/q0 = -kappa dT/dr in R0, T0 units).
double ce_conductivity_dimensionless(double T, double kn0);

/// Fourier heat flux -kappa(T) dT/dr in q0 units for a gas with Knudsen number kn0, given T (T0 units)
/// sampled at radii r (R0 units, strictly increasing, non-uniform allowed). Derivative: second-order
/// three-point non-uniform finite differences (one-sided second order at the ends).
std::vector<double> fourier_heat_flux_over_q0(std::span<const double> r, std::span<const double> T, double kn0);

}  // namespace kinescape::analytic
