#pragma once
// Motion between collisions in the central field of the body (GM = lambda0/2 in R0, C0 units).
// The orbit lies in the plane of the radius and the velocity. We integrate it there with
// kick-drift-kick leapfrog, which keeps the angular momentum r v_t exact to round-off, and then
// restore the energy v^2/2 - GM/r exactly from its initial value (radial speed from the energy
// equation; past a turning point the molecule is put on it). So no energy error can accumulate,
// and escape (energy > 0) is decided exactly; the leapfrog's O(h^2) error stays in the phase.
//
// Speed: the in-plane coordinate along v_t is carried divided by v_t, so only v_t^2 is needed and a
// step costs two square roots and two divisions (one of each without gravity).
#include <cmath>

namespace kinescape::dsmc {

struct KeplerMover {
  double gm = 0;           // GM in R0 C0^2
  double accuracy = 1e-2;  // sub-step h so that h * (orbital rate + speed / r) <= accuracy

  /// Advances a molecule at r with radial speed vr and tangential speed^2 vt2 by dt. Returns
  /// r_old / r_new: the factor that scales the tangential components (angular momentum conservation).
  [[gnu::always_inline]] double advance(double& r, double& vr, double vt2, double dt) const {
    const double r_old = r;
    if (gm == 0) {  // straight line: exact as it stands
      const double x = r + vr * dt;
      const double r2 = x * x + vt2 * dt * dt;
      const double inv = 1 / std::sqrt(r2);
      vr = (x * vr + vt2 * dt) * inv;
      r = r2 * inv;
      return r_old * inv;
    }
    const double energy2 = vr * vr + vt2 - 2 * gm / r;  // twice the specific energy
    const double ang2 = r * r * vt2;                     // squared specific angular momentum
    // In-plane coordinates: x along the initial radius, y = vt * Y along the initial v_t.
    double x = r, Y = 0, vx = vr, VY = 1;
    int substeps = 1;
    const double rate2 = 2 * (gm / (r * r * r) + (vr * vr + vt2) / (r * r));  // >= (omega + v/r)^2
    if (rate2 * dt * dt > accuracy * accuracy) substeps = static_cast<int>(std::ceil(std::sqrt(rate2) * dt / accuracy));
    const double h = dt / substeps;
    double r2 = r * r, rr = r;
    auto kick = [&](double tau) {
      const double f = gm * tau / (r2 * rr);
      vx -= f * x;
      VY -= f * Y;
    };
    kick(0.5 * h);
    for (int s = 0; s < substeps; ++s) {
      x += h * vx;
      Y += h * VY;
      r2 = x * x + vt2 * Y * Y;
      rr = std::sqrt(r2);
      kick(s + 1 < substeps ? h : 0.5 * h);
    }
    const double vt2_new = ang2 / r2;
    const double vr2 = energy2 + 2 * gm / rr - vt2_new;
    if (vr2 >= 0) {
      r = rr;
      vr = std::copysign(std::sqrt(vr2), x * vx + vt2 * Y * VY);
      return r_old / rr;
    }
    // Overshot a turning point: put the molecule on it (1/r root of the energy equation nearest rr).
    vr = 0;
    if (ang2 == 0) {  // radial orbit: apocentre at -2GM / (2E)
      r = -2 * gm / energy2;
      return r_old / r;
    }
    const double disc = std::sqrt(std::max(gm * gm + energy2 * ang2, 0.0));
    const double s_out = (gm - disc) / ang2, s_in = (gm + disc) / ang2;
    const double r_out = s_out > 0 ? 1 / s_out : rr, r_in = 1 / s_in;
    r = std::abs(r_out - rr) < std::abs(r_in - rr) ? r_out : r_in;
    return r_old / r;
  }
};

}  // namespace kinescape::dsmc
