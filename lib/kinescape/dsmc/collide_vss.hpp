#pragma once
// Binary collisions: the variable-soft-sphere family (Bird 1994, ch. 2 and 11), which contains
// hard spheres (omega = 1/2, alpha = 1) and variable hard spheres (alpha = 1) as special cases.
// Cross sections are referred to T_ref = T0: at the source temperature every model has the
// hard-sphere collision rate that defines Kn0 (total cross section sigma_ref = 1/(sqrt(2) Kn0) in
// R0^2 with n0 = 1), and the rate scales as (T/T0)^(1 - omega).
#include "kinescape/dsmc/particles.hpp"
#include "kinescape/dsmc/random.hpp"

#include <cmath>
#include <cstdint>
#include <string>

namespace kinescape::dsmc {

enum class CollisionModel { hard_sphere, vhs, vss };

/// Parses "hs", "vhs", "vss" (InputError otherwise).
CollisionModel parse_collision_model(const std::string& name);
std::string to_string(CollisionModel model);

class CollideVss {
 public:
  /// omega: viscosity-temperature exponent (1/2 for hard spheres); alpha: VSS scattering exponent
  /// (1 for isotropic scattering; alpha > 1 scatters forward).
  CollideVss(double sigma_ref, double omega = 0.5, double alpha = 1.0);

  double omega() const { return omega_; }
  double alpha() const { return alpha_; }
  double sigma_ref() const { return sigma_ref_; }

  /// sigma(g) * g for relative speed g (C0): sigma_ref (g_ref^2/g^2)^(omega - 1/2) / Gamma(5/2 - omega) * g,
  /// with g_ref^2 = 4 k T0 / m = 2 C0^2.
  double sigma_g(double g) const {
    return hard_sphere_ ? sigma_ref_ * g : prefactor_ * std::pow(g, 2 - 2 * omega_);
  }

  /// Equilibrium <sigma g> at temperature T (T0): sigma_ref * sqrt(2) * (2/sqrt(pi)) * T^(1 - omega).
  double mean_sigma_g(double T) const;

  /// Replaces the relative velocity g = (g_r, g_1, g_2) by its post-collision value (same |g|).
  void scatter(double& gr, double& g1, double& g2, Engine& rng) const;

 private:
  double sigma_ref_, omega_, alpha_;
  double prefactor_;
  bool hard_sphere_, isotropic_;
};

/// One collision cell: molecules [begin, end) of the sorted arrays, split into sub-cells whose starts
/// are sub_offsets[0..subcells] (sub_offsets[subcells] == end), between radii lo and hi.
struct CollisionCell {
  std::uint32_t begin, end;
  const std::uint32_t* sub_offsets;
  std::uint32_t subcells;
  double lo, hi, volume;
};

/// Per-cell NTC state carried from step to step.
struct NtcState {
  double sigma_g_max;  // running majorant of sigma g
  double carry = 0;    // fractional candidate pair carried over
};

/// How many times a candidate pair of `sigma_g` collides against the `majorant` that set the step's candidates:
/// sigma_g / majorant in expectation. Below the majorant an acceptance test (0 or 1); above it (rare once a
/// cell's running max has settled) floor plus a Bernoulli draw of the fraction: clamping at 1 would lose
/// collisions of exactly the fast pairs that feed the escaping tail.
inline int ntc_collisions(double sigma_g, double majorant, Engine& rng) {
  if (sigma_g <= majorant) return uniform_open(rng) * majorant >= sigma_g ? 0 : 1;
  const double expected = sigma_g / majorant;
  const int times = static_cast<int>(expected);
  return times + (uniform_open(rng) < expected - times ? 1 : 0);
}

/// Bird's no-time-counter scheme (1994, sec. 11.1) in one cell for a step: N (N-1) W (sigma g)_max dt / (2V)
/// candidate pairs, each colliding sigma g / (sigma g)_max times in expectation (accepted with that probability;
/// above the majorant, more than once), so the rate is exact whatever the majorant. The first molecule is
/// uniform in the cell, its partner uniform in its sub-cell (or a radial neighbour when alone there).
/// Returns the number of collisions; adds the partners' radial separations to *separation if given.
std::uint64_t collide_cell(const CollideVss& model, Particles& p, const CollisionCell& cell, double weight_dt,
                           NtcState& state, Engine& rng, double* separation = nullptr);

}  // namespace kinescape::dsmc
