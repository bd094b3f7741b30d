// The orbit integrator: exact invariants, and the orbit itself against Kepler's laws.
#include "kinescape/dsmc/kepler_mover.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <initializer_list>
#include <vector>

using doctest::Approx;
using kinescape::dsmc::KeplerMover;

namespace {
constexpr double pi = 3.141592653589793;
double energy(double gm, double r, double vr, double vt) { return 0.5 * (vr * vr + vt * vt) - gm / r; }
/// One step of the mover on (r, v_r, v_t), the tangential speed following the returned scale.
void advance(const KeplerMover& mover, double& r, double& vr, double& vt, double dt) {
  vt *= mover.advance(r, vr, vt * vt, dt);
}
}  // namespace

TEST_CASE("angular momentum and energy are conserved to round-off over many steps") {
  const double lambda0 = 10, gm = lambda0 / 2, dt = 3e-4;  // the default step at Kn0 = 1e-3
  KeplerMover mover{gm};
  struct Orbit {
    const char* name;
    double vr, vt;
  };
  // Bound eccentric, near-radial, near-tangential (almost circular) and escaping orbits from r = 1.
  const Orbit orbits[] = {{"eccentric", 1.2, 1.0}, {"near-radial", 2.5, 1e-7}, {"near-tangential", 1e-6, std::sqrt(gm)},
                          {"escaping", 2.0, 2.5}};
  for (const auto& o : orbits) {
    CAPTURE(o.name);
    double r = 1, vr = o.vr, vt = o.vt;
    const double e0 = energy(gm, r, vr, vt), l0 = r * vt;
    double max_de = 0, max_dl = 0;
    for (int s = 0; s < 100000 && r >= 1 && r < 100; ++s) {
      advance(mover, r, vr, vt, dt);
      max_de = std::max(max_de, std::abs(energy(gm, r, vr, vt) - e0) / std::abs(e0));
      max_dl = std::max(max_dl, std::abs(r * vt - l0) / l0);
    }
    CHECK(max_de < 1e-12);
    CHECK(max_dl < 1e-13);
  }
}

TEST_CASE("the bound orbit's apocentre and radial period follow Kepler") {
  const double gm = 5, dt = 1e-3;
  KeplerMover mover{gm};
  double r = 1, vr = 1.0, vt = 1.5;
  const double e = energy(gm, r, vr, vt), ang = r * vt;
  const double a = -gm / (2 * e);                             // semi-major axis
  const double ecc = std::sqrt(1 + 2 * e * ang * ang / (gm * gm));
  const double apocentre = a * (1 + ecc), period = 2 * pi * std::sqrt(a * a * a / gm);
  double r_max = 0, t = 0, t_back = -1;
  bool outward = true;
  for (int s = 0; s < 200000; ++s) {
    const double r_old = r;
    advance(mover, r, vr, vt, dt);
    t += dt;
    r_max = std::max(r_max, r);
    if (outward && r < r_old) outward = false;
    // Back through r = 1 moving outward again: one radial period after the start.
    if (!outward && r_old < 1 && r >= 1) {
      t_back = t - dt * (r - 1) / (r - r_old);
      break;
    }
  }
  CHECK(r_max == Approx(apocentre).epsilon(1e-6).scale(0));
  CHECK(t_back == Approx(period).epsilon(1e-5).scale(0));
}

TEST_CASE("without gravity molecules fly straight") {
  KeplerMover mover{0.0};
  double r = 1, vr = 0.3, vt = 0.8;
  const double t = 2.5;
  for (int s = 0; s < 10; ++s) advance(mover, r, vr, vt, t / 10);
  const double x = 1 + 0.3 * t, y = 0.8 * t;
  CHECK(r == Approx(std::hypot(x, y)).epsilon(1e-14).scale(0));
  CHECK(vt == Approx(0.8 / std::hypot(x, y)).epsilon(1e-14).scale(0));
  CHECK(vr == Approx((x * 0.3 + y * 0.8) / std::hypot(x, y)).epsilon(1e-14).scale(0));
}

TEST_CASE("large steps are sub-stepped, so the orbit stays accurate") {
  // One step of a whole quarter period must land where many small steps do.
  const double gm = 5;
  KeplerMover mover{gm};
  double r1 = 1, vr1 = 0.8, vt1 = 2.0, r2 = r1, vr2 = vr1, vt2 = vt1;
  advance(mover, r1, vr1, vt1, 0.3);
  for (int s = 0; s < 3000; ++s) advance(mover, r2, vr2, vt2, 1e-4);
  CHECK(r1 == Approx(r2).epsilon(1e-6).scale(0));
  CHECK(vr1 == Approx(vr2).epsilon(1e-5).scale(0));
}

TEST_CASE("the exact move lands where the leapfrog does with fine steps, on every conic, and keeps the invariants") {
  const double gm = 5;
  KeplerMover exact{gm}, fine{gm, 1e-4};
  struct Start {
    double r, vr, vt, t;
  };
  // Bound (outward, inward through the pericentre, past the apocentre), near-parabolic, unbound, near-radial,
  // near-tangential.
  for (const Start& s : {Start{1.0, 0.8, 2.0, 0.7}, Start{2.0, -1.5, 1.0, 0.9}, Start{1.2, 2.5, 0.5, 1.5},
                         Start{1.0, 3.0, 1.0, 0.8}, Start{1.0, 3.5, 1.2, 2.0}, Start{1.5, 4.0, 0.0, 3.0},
                         Start{1.0, 1e-3, 2.2, 2.5}, Start{1.3, 2.0, 1e-6, 0.4}}) {
    CAPTURE(s.r);
    CAPTURE(s.vr);
    CAPTURE(s.vt);
    double r1 = s.r, vr1 = s.vr, vt1 = s.vt, r2 = s.r, vr2 = s.vr, vt2 = s.vt;
    vt1 *= exact.advance_exact(r1, vr1, vt1 * vt1, s.t);
    const int steps = 20000;
    for (int k = 0; k < steps; ++k) advance(fine, r2, vr2, vt2, s.t / steps);
    // Relative to the orbit's own scales: speed, and the energy's terms (a parabola's energy is 0).
    const double speed = std::hypot(s.vr, s.vt), scale = 0.5 * speed * speed + gm / s.r;
    CHECK(r1 == Approx(r2).epsilon(1e-7).scale(0));
    CHECK(std::abs(vr1 - vr2) <= 1e-6 * speed);
    CHECK(std::abs(r1 * vt1 - s.r * s.vt) <= 1e-14 * s.r * speed);
    CHECK(std::abs(energy(gm, r1, vr1, vt1) - energy(gm, s.r, s.vr, s.vt)) <= 1e-12 * scale);
  }
}

TEST_CASE("the exact move flies an unbound orbit far out, its speed tending to the asymptotic one") {
  const double gm = 5, r0 = 1.2, vr0 = 4, vt0 = 0.5;
  for (double t : {1e2, 1e4, 1e6}) {
    double r = r0, vr = vr0, vt = vt0;
    vt *= KeplerMover{gm}.advance_exact(r, vr, vt * vt, t);
    const double v_inf = std::sqrt(2 * energy(gm, r0, vr0, vt0));
    CHECK(std::isfinite(r));
    CHECK(r * vt == Approx(r0 * vt0).epsilon(1e-13).scale(0));
    CHECK(energy(gm, r, vr, vt) == Approx(energy(gm, r0, vr0, vt0)).epsilon(1e-10).scale(0));
    CHECK(r > v_inf * t);  // decelerating from above v_inf, by less and less
    CHECK(r < std::hypot(vr0, vt0) * t + r0);
  }
}

TEST_CASE("the exact move returns a bound orbit to its start after one radial period") {
  const double gm = 5, r0 = 1.1, vr0 = 0.9, vt0 = 1.7;
  const double a = -gm / (2 * energy(gm, r0, vr0, vt0));
  double r = r0, vr = vr0, vt = vt0;
  vt *= KeplerMover{gm}.advance_exact(r, vr, vt * vt, 2 * pi * std::sqrt(a * a * a / gm));
  CHECK(r == Approx(r0).epsilon(1e-12).scale(0));
  CHECK(vr == Approx(vr0).epsilon(1e-10).scale(0));
}

TEST_CASE("the exact move follows an inward unbound orbit through its pericentre and far out") {
  // Falling on a hyperbola: the short-time start of the Kepler equation would overflow cosh for long times.
  const double gm = 10, r0 = 1.3, vr0 = -4.5, vt0 = 1.5;
  for (double t : {0.5, 50.0, 5e3}) {
    double r = r0, vr = vr0, vt = vt0;
    vt *= KeplerMover{gm}.advance_exact(r, vr, vt * vt, t);
    CHECK(std::isfinite(r));
    CHECK(r * vt == Approx(r0 * vt0).epsilon(1e-12).scale(0));
    CHECK(energy(gm, r, vr, vt) == Approx(energy(gm, r0, vr0, vt0)).epsilon(1e-9).scale(0));
  }
  double r1 = r0, vr1 = vr0, vt1 = vt0, r2 = r0, vr2 = vr0, vt2 = vt0;
  vt1 *= KeplerMover{gm}.advance_exact(r1, vr1, vt1 * vt1, 0.5);
  const KeplerMover fine{gm, 1e-4};
  for (int k = 0; k < 20000; ++k) advance(fine, r2, vr2, vt2, 0.5 / 20000);
  CHECK(r1 == Approx(r2).epsilon(1e-7).scale(0));
}

TEST_CASE("the block move gives advance()'s bits, one sub-step or many, at a turning point and without gravity") {
  // Molecules from r = 1 to 6: slow and fast, outward and inward, near-radial and near-tangential; the steps
  // give one sub-step near R0 and many far out or for the fastest, and some end past a turning point.
  std::vector<double> r, vr, vt1, vt2;
  for (int a = 0; a < 12; ++a)
    for (int b = 0; b < 9; ++b) {
      r.push_back(1 + 0.45 * a);
      vr.push_back((b % 2 == 0 ? 1 : -1) * 0.4 * b);
      vt1.push_back(b == 0 ? 1e-7 : 0.3 * (9 - b));
      vt2.push_back(0.1 * a);
    }
  const std::size_t m = r.size();
  for (const double gm : {0.0, 1.5, 5.0, 20.0})
    for (const double dt : {3e-4, 0.02, 0.3}) {
      const KeplerMover mover{gm};
      std::vector<double> r_out(m), vr_out(m), scale(m);
      mover.advance_many(m, dt, r.data(), vr.data(), vt1.data(), vt2.data(), r_out.data(), vr_out.data(), scale.data());
      int mismatches = 0;
      for (std::size_t k = 0; k < m; ++k) {
        double rk = r[k], vk = vr[k];
        const double s = mover.advance(rk, vk, vt1[k] * vt1[k] + vt2[k] * vt2[k], dt);
        mismatches += !(rk == r_out[k] && vk == vr_out[k] && s == scale[k]);
      }
      CAPTURE(gm);
      CAPTURE(dt);
      CHECK(mismatches == 0);
    }
}
