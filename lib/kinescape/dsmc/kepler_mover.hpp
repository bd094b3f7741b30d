#pragma once
// Motion between collisions in the central field of the body (GM = lambda0/2 in R0, C0 units).
// The orbit lies in the plane of the radius and the velocity. We integrate it there with
// kick-drift-kick leapfrog, which keeps the angular momentum r v_t exact to round-off, and then
// restore the energy v^2/2 - GM/r exactly from its initial value (radial speed from the energy
// equation; past a turning point the molecule is put on it). So no energy error can accumulate,
// and escape (energy > 0) is decided exactly; the leapfrog's O(h^2) error stays in the phase.
#include <cmath>

namespace kinescape::dsmc {

struct KeplerMover {
  double gm = 0;             // GM in R0 C0^2
  double accuracy = 1e-2;    // sub-step h so that h * (orbital rate) <= accuracy

  /// Advances (r, v_r, v_t) by dt. v_t is the tangential speed; the caller rescales the tangential
  /// components by r_old / r_new (angular momentum conservation).
  [[gnu::always_inline]] void advance(double& r, double& vr, double& vt, double dt) const {
    const double energy2 = vr * vr + vt * vt - 2 * gm / r;  // twice the specific energy
    const double ang = r * vt;                               // specific angular momentum
    double x = r, y = 0, vx = vr, vy = vt;
    if (gm == 0) {  // straight line: exact as it stands
      x += vx * dt;
      y += vy * dt;
      r = std::sqrt(x * x + y * y);
      vr = (x * vx + y * vy) / r;
      vt = ang / r;
      return;
    }
    {
      const double omega = std::sqrt(gm / (r * r * r));
      const double speed = std::sqrt(vr * vr + vt * vt);
      const double rate = omega + speed / r;
      const int substeps = rate * dt <= accuracy ? 1 : static_cast<int>(std::ceil(rate * dt / accuracy));
      const double h = dt / substeps;
      auto kick = [&](double tau) {
        const double r2 = x * x + y * y;
        const double f = gm * tau / (r2 * std::sqrt(r2));
        vx -= f * x;
        vy -= f * y;
      };
      kick(0.5 * h);
      for (int s = 0; s < substeps; ++s) {
        x += h * vx;
        y += h * vy;
        kick(s + 1 < substeps ? h : 0.5 * h);
      }
    }
    const double r_new = std::sqrt(x * x + y * y);
    const double radial = (x * vx + y * vy) / r_new;
    vt = ang / r_new;
    const double vr2 = energy2 + 2 * gm / r_new - vt * vt;
    if (vr2 >= 0) {
      r = r_new;
      vr = std::copysign(std::sqrt(vr2), radial);
    } else {
      // Overshot a turning point: put the molecule on it (1/r root of the energy equation nearest r_new).
      if (ang == 0) {  // radial orbit: apocentre at -2GM / (2E)
        r = -2 * gm / energy2;
        vr = 0;
        return;
      }
      const double disc = std::sqrt(std::max(gm * gm + energy2 * ang * ang, 0.0));
      const double s_out = (gm - disc) / (ang * ang), s_in = (gm + disc) / (ang * ang);
      const double r_out = s_out > 0 ? 1 / s_out : r_new, r_in = 1 / s_in;
      r = std::abs(r_out - r_new) < std::abs(r_in - r_new) ? r_out : r_in;
      vt = ang / r;
      vr = 0;
    }
  }
};

}  // namespace kinescape::dsmc
