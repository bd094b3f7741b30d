#pragma once
// The exit boundary R1 (the paper's rule): a molecule crossing R1 escapes if its speed exceeds
// v_esc(R1), i.e. its energy is positive; otherwise it comes back with (-v_par, v_perp). Below R0 a
// molecule is absorbed by the source surface.
#include <algorithm>
#include <cmath>

namespace kinescape::dsmc {

enum class Fate { stays, absorbed, escaped };

/// Applies the boundaries to a molecule just moved to r (already past the step). gm = GM.
/// For a bound molecule beyond R1 the reflection is mirrored into the domain with the energy kept.
inline Fate apply_boundaries(double& r, double& vr, double& vt, double r1, double gm) {
  if (r < 1.0) return Fate::absorbed;
  if (r < r1) return Fate::stays;
  const double energy2 = vr * vr + vt * vt - 2 * gm / r;
  if (energy2 > 0) return Fate::escaped;
  const double ang = r * vt;
  const double just_inside = std::nextafter(r1, 0.0);  // the domain is [1, r1)
  double r_in = std::min(2 * r1 - r, just_inside);
  if (r_in < 1.0) r_in = just_inside;
  double vr2 = energy2 + 2 * gm / r_in - (ang / r_in) * (ang / r_in);
  if (vr2 < 0) {  // cannot be at the mirrored radius with this energy: restart from R1 itself
    r_in = just_inside;
    vr2 = std::max(0.0, energy2 + 2 * gm / r_in - (ang / r_in) * (ang / r_in));
  }
  r = r_in;
  vt = ang / r_in;
  vr = -std::sqrt(vr2);
  return Fate::stays;
}

}  // namespace kinescape::dsmc
