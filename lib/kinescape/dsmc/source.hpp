#pragma once
// The source at R0: the one-way flux of a Maxwellian at rest at (n0, T0), i.e. Phi00 = 2 sqrt(pi)
// molecules per unit time through the unit sphere (n0 = R0 = C0 = 1). Emitted molecules have the
// flux-weighted radial speed C0 sqrt(-ln U) and normal tangential components of variance kT0/m = 1/2.
#include "kinescape/constants.hpp"
#include "kinescape/dsmc/random.hpp"

#include <cmath>

namespace kinescape::dsmc {

struct EmittedVelocity {
  double vr, vt1, vt2;
};

inline constexpr double source_rate = 2 * 1.7724538509055160273;  // Phi00 = 2 sqrt(pi) in R0^2 n0 C0

inline EmittedVelocity emit_velocity(Engine& rng) {
  const double vr = std::sqrt(-std::log(uniform_open(rng)));
  const double s = std::sqrt(0.5);
  const double vt1 = s * standard_normal(rng);
  const double vt2 = s * standard_normal(rng);
  return {vr, vt1, vt2};
}

}  // namespace kinescape::dsmc
