#pragma once
// Jeans escape: the upward flux of molecules faster than escape speed in a Maxwellian at rest (Jeans)
// or drifting radially (modified Jeans). SI functions say so; the rest use the library's units
// (length R0, speed C0 = sqrt(2kT0/m), density n0, temperature T0, rate Phi00).

namespace kinescape::analytic {

/// (1 + lambda) exp(-lambda): collisionless escape fraction of a source Maxwellian / Jeans factor.
double jeans_escape_factor(double lambda);

/// SI Jeans flux per unit area [m^-2 s^-1]: n sqrt(kT/(2 pi m)) (1+lambda) e^-lambda. n [m^-3], T [K], m [kg].
double jeans_flux(double n, double T, double m, double lambda);

/// SI Jeans rate through a sphere of radius r [m]: 4 pi r^2 jeans_flux.  [s^-1]
double jeans_rate(double n, double T, double m, double lambda, double r);

/// SI upward kinetic-energy flux of the escaping molecules at the level [W m^-2]:
/// jeans_flux * kT (lambda^2 + 2 lambda + 2)/(1 + lambda).
double jeans_energy_flux(double n, double T, double m, double lambda);

/// Mean energy carried to infinity per escaping molecule, in kT: (lambda+2)/(lambda+1).
double jeans_energy_at_infinity_over_kT(double lambda);

/// Dimensionless Jeans rate Phi_J/Phi00 at radius r (R0 units) for local n (n0), T (T0), with
/// local lambda = lambda0/(r T):  r^2 n sqrt(T) (1+lambda) e^-lambda.
double jeans_rate_over_phi00(double r, double n, double T, double lambda0);

/// F_MJ / F_J for a Maxwellian drifting radially at speed ratio S = u/sqrt(2kT/m); any finite S
/// (S < 0: downward drift). Accurate to ~1e-15 relative for |S| <= 10, lambda <= 60.
double modified_jeans_ratio(double lambda, double S);

/// Dimensionless modified-Jeans rate at radius r: jeans_rate_over_phi00(...) * modified_jeans_ratio(lambda, S)
/// with u in C0 units, so S = u / sqrt(T).
double modified_jeans_rate_over_phi00(double r, double n, double T, double u, double lambda0);

}  // namespace kinescape::analytic
