#pragma once
// Collisionless (Kn0 -> infinity) atmosphere above a source that emits the one-way flux of a Maxwellian
// at rest (n0, T0) and absorbs every molecule that comes back. By Liouville's theorem
//   f(r, v) = pi^(-3/2) exp(-(v^2 + lambda0 (1 - 1/r)))
// on the part of velocity space whose trajectory reaches back to the source (and, for v_r < 0, is bound);
// f = 0 elsewhere. Reflecting bound molecules at an outer boundary R1 with (-v_r, v_t) gives the same f
// below R1, so the profile does not depend on R1. Units: R0, C0 = sqrt(2kT0/m), n0, T0, Phi00, q0.
#include <span>
#include <vector>

namespace kinescape::analytic {

/// (1 + lambda0) e^-lambda0: escaping fraction of the emitted flux (lambda0 >= 0).
double collisionless_escape_fraction(double lambda0);

/// Moments of the collisionless distribution at one radius.
struct CollisionlessState {
  double r;            ///< radius, R0
  double n;            ///< number density, n0
  double u;            ///< bulk radial velocity <v_r>, C0
  double flux;         ///< number flux 4 pi r^2 n u, Phi00 (= 2 sqrt(pi) r^2 n u)
  double T_par;        ///< m <(v_r - u)^2>/k, T0 (= 2 <(v_r - u)^2>)
  double T_perp;       ///< m <|v_t|^2>/(2k) with v_t the 2-D tangential velocity, T0 (= <|v_t|^2>)
  double T;            ///< (T_par + 2 T_perp)/3, T0
  double q;            ///< radial heat flux (m/2) n <(v_r - u) |v - u e_r|^2>, q0 = n0 k T0 C0
  double energy_flux;  ///< radial flux of total energy 4 pi r^2 n <v_r (m v^2/2 - GMm/r)>, Phi00 k T0
                       ///< (= 2 sqrt(pi) r^2 n <v_r (v^2 - lambda0/r)>); equals (2 + lambda0) e^-lambda0
};

/// Profile at radius r >= 1 for Jeans parameter 0 <= lambda0 <= 500, by quadrature over the accessible
/// velocity space (the tangential integral in closed form, the radial one by Gauss–Kronrod).
CollisionlessState collisionless_state(double lambda0, double r);

/// collisionless_state at every radius of r (each r >= 1).
std::vector<CollisionlessState> collisionless_profile(double lambda0, std::span<const double> r);

}  // namespace kinescape::analytic
