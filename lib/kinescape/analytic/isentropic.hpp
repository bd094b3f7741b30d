#pragma once
// Isentropic outflow of a monatomic gas (gamma = 5/3) above its sonic point: the paper's Eq. 1.
// Dimensionless units: r in R0, n in n0, T in T0, u in C0 = sqrt(2 k T0 / m); so kT/m = T/2,
// GM/r = lambda0 / (2 r) and the sound speed is c^2 = (5/3) kT/m = (5/6) T.
// Invariants along the flow: r^2 n u, T n^(-2/3), and (5/4) T + u^2/2 - lambda0 / (2 r)
// (the latter is [(5/2) kT + m u^2/2 - GMm/r] / (m C0^2)).
//
// Eliminating n and T leaves, at fixed r, one equation for the Mach number Ma:
//   (3 + Ma^2) / (2 sqrt(Ma)) - 2 = B (r/r* - 1) / u*^2,   B = the Bernoulli constant.
// The left side is >= 0 with its minimum at Ma = 1, so
//   B > 0: a subsonic and a supersonic root for every r > r* (none below r*): the flow accelerates outward;
//   B = 0: only Ma = 1, on the sonic curve u^2 = u*^2 r*/r (the degenerate gamma = 5/3 Parker case);
//   B < 0: no root above r* (the sonic point r* is the highest point the flow reaches; it is below the
//          Parker critical radius GM/(2 u*^2)), so r_max = r*.
// The paper takes the sonic state as given (from the Knudsen layer), not from a critical-point condition.
#include <stdexcept>

namespace kinescape::analytic {

/// The supersonic branch does not reach the requested radius.
class NoSupersonicSolution : public std::domain_error {
 public:
  using std::domain_error::domain_error;
};

struct SonicState {
  double r;  ///< sonic radius r* (R0)
  double n;  ///< density n* (n0)
  double T;  ///< temperature T* (T0)
};

struct FlowState {
  double r;     ///< radius (R0)
  double n;     ///< density (n0)
  double u;     ///< bulk radial speed (C0)
  double T;     ///< temperature (T0)
  double mach;  ///< u / sqrt((5/6) T)
};

class IsentropicOutflow {
 public:
  /// Flow through the sonic state (Ma = 1 at r*) in the field of lambda0; needs r, n, T > 0, lambda0 >= 0.
  IsentropicOutflow(SonicState sonic, double lambda0);

  /// Supersonic-branch state at r >= r*; throws NoSupersonicSolution when r > r_max().
  FlowState at(double r) const;
  /// Bernoulli constant (5/4) T* + u*^2/2 - lambda0/(2 r*) in C0^2 (energy per molecule / (m C0^2) = per (2 k T0)).
  double bernoulli() const;
  /// Bernoulli constant per k T0: [(5/2) kT* + m u*^2/2 - GMm/r*] / (k T0) = 2 bernoulli().
  double bernoulli_over_kT0() const;
  /// Largest r on the supersonic branch: infinity when bernoulli() >= 0, else r*.
  double r_max() const;
  /// The sonic state the flow was built from.
  SonicState sonic() const { return sonic_; }
  /// Sonic speed u* = sqrt(5 T*/6) (C0).
  double sonic_speed() const { return u_star_; }

 private:
  SonicState sonic_;
  double lambda0_;
  double u_star_;
};

/// (10/3) T*/T0: largest lambda0 for which sonic outflow from r* = R0 reaches infinity (bernoulli >= 0).
double isentropic_lambda0_max(double Tstar_over_T0);

/// Net flux n* u* of a sonic state over the flux emitted by the source Maxwellian n0 sqrt(kT0/(2 pi m)).
double sonic_flux_over_emitted(double n_star, double T_star);

}  // namespace kinescape::analytic
