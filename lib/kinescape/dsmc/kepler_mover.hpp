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
#include <cstddef>

namespace kinescape::dsmc {

struct KeplerMover {
  double gm = 0;           // GM in R0 C0^2
  double accuracy = 1e-2;  // sub-step h so that h * (orbital rate + speed / r) <= accuracy

  /// The squared rate that sets the sub-steps at r and speed^2 v2 (>= (omega + v/r)^2): a sub-step h keeps
  /// h^2 rate2 <= accuracy^2.
  [[gnu::always_inline]] static double step_rate2(double gm, double r, double v2) {
    return 2 * (gm / (r * r * r) + v2 / (r * r));
  }

  /// Advances a molecule at r with radial speed vr and tangential speed^2 vt2 by dt. Returns
  /// r_old / r_new: the factor that scales the tangential components (angular momentum conservation).
  [[gnu::always_inline]] double advance(double& r, double& vr, double vt2, double dt) const {
    if (gm == 0) return straight(r, vr, vt2, dt);
    const double r_old = r;
    const double energy2 = vr * vr + vt2 - 2 * gm / r;  // twice the specific energy
    const double ang2 = r * r * vt2;                     // squared specific angular momentum
    // In-plane coordinates: x along the initial radius, y = vt * Y along the initial v_t.
    double x = r, Y = 0, vx = vr, VY = 1;
    int substeps = 1;
    const double rate2 = step_rate2(gm, r, vr * vr + vt2);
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

  /// advance() of molecules k < m from (r, vr, vt1, vt2) into (r_out, vr_out) and their scale factors. Kept apart
  /// from the bookkeeping of the step so that, without gravity, the loop vectorises (square roots and divisions,
  /// the cost of a straight flight, two at a time); the results are those of advance() bit for bit.
  void advance_many(std::size_t m, double dt, const double* __restrict r, const double* __restrict vr,
                    const double* __restrict vt1, const double* __restrict vt2, double* __restrict r_out,
                    double* __restrict vr_out, double* __restrict scale) const {
    const auto each = [&](auto move_one) {
      for (std::size_t k = 0; k < m; ++k) {
        double rk = r[k], vk = vr[k];
        scale[k] = move_one(rk, vk, vt1[k] * vt1[k] + vt2[k] * vt2[k], dt);
        r_out[k] = rk;
        vr_out[k] = vk;
      }
    };
    if (gm == 0) {
      each(straight);
      return;
    }
    // With gravity: advance()'s arithmetic for one leapfrog sub-step, the case of the collisional gas, for every
    // molecule and without branches; scale NaN marks those that need more sub-steps or stop at a turning point,
    // which advance() then redoes from the start.
    const double acc2 = accuracy * accuracy, gm = this->gm;  // a local gm: the stores cannot alias it
    for (std::size_t k = 0; k < m; ++k) {
      const double r0 = r[k], v0 = vr[k], t2 = vt1[k] * vt1[k] + vt2[k] * vt2[k];
      const double energy2 = v0 * v0 + t2 - 2 * gm / r0;
      const double ang2 = r0 * r0 * t2;
      const double rate2 = step_rate2(gm, r0, v0 * v0 + t2);
      const double f0 = gm * (0.5 * dt) / (r0 * r0 * r0);  // the first half kick (Y = 0: VY stays 1)
      double vx = v0 - f0 * r0, VY = 1;
      const double x = r0 + dt * vx, Y = dt;
      const double r2 = x * x + t2 * Y * Y, rr = std::sqrt(r2);
      const double f1 = gm * (0.5 * dt) / (r2 * rr);  // the second
      vx -= f1 * x;
      VY -= f1 * Y;
      const double vr2 = energy2 + 2 * gm / rr - ang2 / r2;
      const double redo = (rate2 * dt * dt > acc2) | (vr2 < 0) ? NAN : 0.0;
      r_out[k] = rr;
      vr_out[k] = std::copysign(std::sqrt(vr2), x * vx + t2 * Y * VY);
      scale[k] = r0 / rr + redo;
    }
    for (std::size_t k = 0; k < m; ++k) {
      if (!std::isnan(scale[k])) continue;
      r_out[k] = r[k];
      vr_out[k] = vr[k];
      scale[k] = advance(r_out[k], vr_out[k], vt1[k] * vt1[k] + vt2[k] * vt2[k], dt);
    }
  }

  /// advance() where it takes at most 8 sub-steps, advance_exact() beyond: the cheaper of the two (measured on
  /// these machines, -O2: a leapfrog sub-step ~14 ns, an exact solve 100-190 ns).
  double advance_long(double& r, double& vr, double vt2, double dt) const {
    const double rate2 = step_rate2(gm, r, vr * vr + vt2);
    return rate2 * dt * dt > 64 * accuracy * accuracy ? advance_exact(r, vr, vt2, dt) : advance(r, vr, vt2, dt);
  }

  /// Straight flight (no gravity): exact as it stands.
  [[gnu::always_inline]] static double straight(double& r, double& vr, double vt2, double dt) {
    const double x = r + vr * dt;
    const double r2 = x * x + vt2 * dt * dt;
    const double inv = 1 / std::sqrt(r2);
    const double scale = r * inv;
    vr = (x * vr + vt2 * dt) * inv;
    r = r2 * inv;
    return scale;
  }

  /// The same move on the exact Kepler orbit, at a cost that does not grow with dt (for long flights through
  /// thin gas): the universal-variable Kepler equation solved by Laguerre's iteration (Conway 1986, robust
  /// from any start on every conic). Not for orbits through r = 0. Returns r_old / r_new, as advance().
  double advance_exact(double& r, double& vr, double vt2, double dt) const {
    if (gm == 0) return advance(r, vr, vt2, dt);
    const double r0 = r, mu = std::sqrt(gm);
    const double alpha = 2 / r0 - (vr * vr + vt2) / gm;  // 1/a (negative: unbound)
    const double sigma0 = r0 * vr / mu, beta = 1 - alpha * r0;
    // Stumpff functions C(z) and S(z), z = alpha chi^2.
    const auto stumpff = [](double z, double& c, double& s) {
      if (std::abs(z) < 0.1) {
        c = 0.5 - z * (1.0 / 24 - z * (1.0 / 720 - z * (1.0 / 40320 - z / 3628800)));
        s = 1.0 / 6 - z * (1.0 / 120 - z * (1.0 / 5040 - z * (1.0 / 362880 - z / 39916800)));
      } else if (z > 0) {
        const double q = std::sqrt(z);
        c = (1 - std::cos(q)) / z;
        s = (q - std::sin(q)) / (z * q);
      } else {
        const double q = std::sqrt(-z);
        c = (std::cosh(q) - 1) / -z;
        s = (std::sinh(q) - q) / (-z * q);
      }
    };
    // Starts (Vallado 2013, algorithm 8): chi grows like t on an ellipse, like log t on a hyperbola, where the
    // short-time start mu t / r0 would overflow cosh.
    double chi = mu * dt / r0, c = 0.5, s = 1.0 / 6, rr = r0;
    if (alpha > 0) {
      chi = std::min(chi, mu * dt * alpha + 1 / std::sqrt(alpha));
    } else if (alpha < 0) {
      const double a = 1 / alpha, den = r0 * vr + std::sqrt(-gm * a) * beta;
      const double arg = -2 * gm * alpha * dt / den;
      if (den > 0 && arg > 1) chi = std::min(chi, std::sqrt(-a) * std::log(arg));
      chi = std::min(chi, 50 / std::sqrt(-alpha));  // cosh(sqrt(-z)) finite from any start (inward orbits)
    }
    for (int it = 0; it < 50; ++it) {
      const double chi2 = chi * chi, z = alpha * chi2;
      stumpff(z, c, s);
      const double f = sigma0 * chi2 * c + beta * chi2 * chi * s + r0 * chi - mu * dt;
      rr = chi2 * c + sigma0 * chi * (1 - z * s) + r0 * (1 - z * c);  // f'
      const double f2 = sigma0 * (1 - z * c) + beta * chi * (1 - z * s);  // f''
      const double root = std::sqrt(std::abs(16 * rr * rr - 20 * f * f2));
      const double step = 5 * f / (rr + std::copysign(root, rr));
      chi -= step;
      if (std::abs(step) <= 1e-15 * std::abs(chi)) break;
    }
    const double chi2 = chi * chi, z = alpha * chi2;
    stumpff(z, c, s);
    rr = chi2 * c + sigma0 * chi * (1 - z * s) + r0 * (1 - z * c);
    const double sigma = sigma0 * (1 - z * c) + beta * chi * (1 - z * s);  // r vr / sqrt(GM)
    if (!(rr > 0 && std::isfinite(rr) && std::isfinite(sigma))) return advance(r, vr, vt2, dt);  // never, we hope
    r = rr;
    vr = sigma * mu / rr;
    return r0 / rr;
  }
};

}  // namespace kinescape::dsmc
