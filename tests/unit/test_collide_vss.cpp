// Collisions in a closed box at equilibrium: rates against kinetic theory, conservation, relaxation.
#include "kinescape/dsmc/collide_vss.hpp"

#include <boost/math/quadrature/exp_sinh.hpp>
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using doctest::Approx;
using namespace kinescape::dsmc;

namespace {
constexpr double pi = 3.141592653589793;

/// A box of n molecules, Maxwellian at temperature T (T0 units: each component variance T/2). The
/// sample is shifted to zero mean velocity and scaled to exactly T: collisions conserve the sample's
/// energy, so its own temperature (not the nominal one) sets the rate.
Particles maxwellian_box(std::size_t n, double T, Engine& rng) {
  Particles p;
  double mean[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    p.push_back(0.5 + 0.5 * (static_cast<double>(i) + 0.5) / static_cast<double>(n), standard_normal(rng),
                standard_normal(rng), standard_normal(rng));
    mean[0] += p.vr[i] / n;
    mean[1] += p.vt1[i] / n;
    mean[2] += p.vt2[i] / n;
  }
  double e = 0;
  for (std::size_t i = 0; i < n; ++i) {
    p.vr[i] -= mean[0];
    p.vt1[i] -= mean[1];
    p.vt2[i] -= mean[2];
    e += p.vr[i] * p.vr[i] + p.vt1[i] * p.vt1[i] + p.vt2[i] * p.vt2[i];
  }
  const double scale = std::sqrt(1.5 * T * n / e);  // <v^2> = 3 kT/m = 1.5 T C0^2
  for (std::size_t i = 0; i < n; ++i) {
    p.vr[i] *= scale;
    p.vt1[i] *= scale;
    p.vt2[i] *= scale;
  }
  return p;
}

/// <sigma g> over the relative-speed distribution of a Maxwellian gas at T, by quadrature:
/// g^2 exp(-g^2/a^2) with a^2 = 4kT/m = 2T C0^2.
double quadrature_mean_sigma_g(const CollideVss& model, double T) {
  const double a2 = 2 * T;
  boost::math::quadrature::exp_sinh<double> integrator;
  // Beyond 40 thermal speeds the weight underflows (and inf * 0 must not be formed).
  const double g_cut = 40 * std::sqrt(a2);
  const double num = integrator.integrate(
      [&](double g) { return g > g_cut ? 0.0 : model.sigma_g(g) * g * g * std::exp(-g * g / a2); });
  const double den = integrator.integrate([&](double g) { return g > g_cut ? 0.0 : g * g * std::exp(-g * g / a2); });
  return num / den;
}

struct BoxRun {
  double collisions = 0, expected = 0;
};

/// Collides a box of molecules for `steps` steps; expected = sum over steps of N(N-1)/2 W dt <sigma g> / V.
/// A positive `majorant_speed` restarts every step from the majorant sigma_g(majorant_speed) (a new cell's).
BoxRun run_box(const CollideVss& model, double T, std::size_t n, int steps, std::uint64_t seed,
               double majorant_speed = 0) {
  Engine rng = make_stream(seed, 1);
  Particles p = maxwellian_box(n, T, rng);
  const std::uint32_t offsets[2] = {0, static_cast<std::uint32_t>(n)};
  const CollisionCell cell{0, static_cast<std::uint32_t>(n), offsets, 1, 0.5, 1.0, 1.0};
  NtcState state{model.sigma_g(6.0 * std::sqrt(T))};
  const double weight_dt = 1e-3 / static_cast<double>(n);  // ~ N W dt <sigma g> / 2V ~ a few % collide per step
  BoxRun out;
  for (int s = 0; s < steps; ++s) {
    if (majorant_speed > 0) state = NtcState{model.sigma_g(majorant_speed)};
    out.collisions += static_cast<double>(collide_cell(model, p, cell, weight_dt, state, rng));
  }
  out.expected = steps * 0.5 * n * (n - 1.0) * weight_dt * quadrature_mean_sigma_g(model, T);
  return out;
}
}  // namespace

TEST_CASE("hard-sphere collision rate per volume equals kinetic theory within one percent") {
  // sigma_ref = 1/(sqrt(2) Kn0) with Kn0 = 1e-3; theory: (1/2) n^2 sqrt(2) sigma cbar.
  const CollideVss hs(1 / (std::sqrt(2.0) * 1e-3));
  const double T = 1;
  CHECK(quadrature_mean_sigma_g(hs, T) ==
        Approx(std::sqrt(2.0) * hs.sigma_ref() * 2 * std::sqrt(T / pi)).epsilon(1e-10).scale(0));
  const BoxRun box = run_box(hs, T, 2000, 400, 7);
  const double sigma = std::sqrt(box.expected) / box.expected;  // Poisson error of the count
  MESSAGE("HS box: ", box.collisions, " collisions, theory ", box.expected, " (stat. error ", 100 * sigma, "%)");
  CHECK(std::abs(box.collisions / box.expected - 1) < std::max(0.01, 4 * sigma));
  CHECK(sigma < 0.0025);  // the check above is then a real 1% test
}

TEST_CASE("NTC keeps the collision rate when pairs exceed the majorant") {
  // A majorant of sigma at half the mean relative speed (1.60 sqrt(T)), reset every step: most candidates
  // exceed it. Clamping their probability at 1 and raising the majorant mid-step for the candidates left (the
  // engine before this test) collided 78% too few here (98499 against 451126 at T = 1, same seed); each must
  // collide sigma g / majorant times in expectation.
  const CollideVss hs(1 / (std::sqrt(2.0) * 1e-3));
  for (double T : {1.0, 4.0}) {
    CAPTURE(T);
    const BoxRun box = run_box(hs, T, 2000, 400, 11, 0.8 * std::sqrt(T));
    const double sigma = std::sqrt(box.expected) / box.expected;
    MESSAGE("HS box, low majorant: ", box.collisions, " collisions, theory ", box.expected);
    CHECK(std::abs(box.collisions / box.expected - 1) < std::max(0.01, 4 * sigma));
    CHECK(sigma < 0.005);
  }
}

TEST_CASE("VHS and VSS collision rates follow <sigma g> ~ T^(1 - omega)") {
  for (double omega : {0.74, 1.0}) {
    for (double alpha : {1.0, 1.6}) {
      const CollideVss model(700.0, omega, alpha);
      CAPTURE(omega);
      CAPTURE(alpha);
      for (double T : {0.5, 1.0, 3.0}) {
        CAPTURE(T);
        // The closed form and quadrature of the model's own sigma(g) agree...
        CHECK(model.mean_sigma_g(T) == Approx(quadrature_mean_sigma_g(model, T)).epsilon(1e-9).scale(0));
        // ...and NTC reproduces it.
        const BoxRun box = run_box(model, T, 1500, 250, 11);
        const double sigma = 1 / std::sqrt(box.expected);
        CHECK(std::abs(box.collisions / box.expected - 1) < std::max(0.01, 4 * sigma));
      }
      // At T0 every model has the hard-sphere rate that defines Kn0.
      CHECK(model.mean_sigma_g(1.0) == Approx(CollideVss(700.0).mean_sigma_g(1.0)).epsilon(1e-12).scale(0));
    }
  }
}

TEST_CASE("collisions conserve momentum and energy and relax any start to a Maxwellian") {
  for (double alpha : {1.0, 1.5}) {
    CAPTURE(alpha);
    const CollideVss model(700.0, 0.5, alpha);
    Engine rng = make_stream(3, 1);
    // Non-Maxwellian start: every molecule moves radially at +-1 (T_par = 2, T_perp = 0).
    const std::size_t n = 4000;
    Particles p;
    for (std::size_t i = 0; i < n; ++i) p.push_back(0.5 + 0.5 * (i + 0.5) / n, i % 2 ? 1.0 : -1.0, 0, 0);
    auto sums = [&] {
      double m[4] = {0, 0, 0, 0};
      for (std::size_t i = 0; i < n; ++i) {
        m[0] += p.vr[i];
        m[1] += p.vt1[i];
        m[2] += p.vt2[i];
        m[3] += p.vr[i] * p.vr[i] + p.vt1[i] * p.vt1[i] + p.vt2[i] * p.vt2[i];
      }
      return std::vector<double>(m, m + 4);
    };
    const auto before = sums();
    const std::uint32_t offsets[2] = {0, static_cast<std::uint32_t>(n)};
    const CollisionCell cell{0, static_cast<std::uint32_t>(n), offsets, 1, 0.5, 1.0, 1.0};
    NtcState state{model.sigma_g(6.0)};
    double collisions = 0;
    while (collisions < 30.0 * n) collisions += static_cast<double>(collide_cell(model, p, cell, 2e-3 / n, state, rng));
    const auto after = sums();
    for (int k = 0; k < 3; ++k) CHECK(std::abs(after[k] - before[k]) < 1e-10);
    CHECK(after[3] == Approx(before[3]).epsilon(1e-12).scale(0));
    // Maxwellian: equal temperatures per component and <c^4>/<c^2>^2 = 5/3 (a delta start has 1).
    double s2[3] = {0, 0, 0}, c4 = 0, c2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double v[3] = {p.vr[i], p.vt1[i], p.vt2[i]};
      double sq = 0;
      for (int k = 0; k < 3; ++k) {
        s2[k] += v[k] * v[k];
        sq += v[k] * v[k];
      }
      c2 += sq;
      c4 += sq * sq;
    }
    const double mean2 = c2 / n;
    // Statistical tolerances for n = 4000: component variance ratio sd ~ sqrt(2/n) ~ 2%; kurtosis sd ~ 3%.
    for (int k = 0; k < 3; ++k) CHECK(s2[k] / n / (mean2 / 3) == Approx(1.0).epsilon(0.08).scale(0));
    CHECK((c4 / n) / (mean2 * mean2) == Approx(5.0 / 3.0).epsilon(0.1).scale(0));
  }
}

TEST_CASE("VSS scatters forward with <cos chi> = (alpha - 1)/(alpha + 1), hard spheres isotropically") {
  for (double alpha : {1.0, 1.4, 2.0}) {
    const CollideVss model(1.0, 0.5, alpha);
    Engine rng = make_stream(5, 1);
    const int n = 200000;
    double sum = 0, sum2 = 0, max_dg = 0;
    for (int k = 0; k < n; ++k) {
      double gr = 0.3, g1 = -0.4, g2 = 1.2;  // |g| = 1.3
      model.scatter(gr, g1, g2, rng);
      max_dg = std::max(max_dg, std::abs(std::sqrt(gr * gr + g1 * g1 + g2 * g2) - 1.3));
      const double c = (gr * 0.3 + g1 * -0.4 + g2 * 1.2) / (1.3 * 1.3);
      sum += c;
      sum2 += c * c;
    }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean) / std::sqrt(n);
    CAPTURE(alpha);
    CHECK(max_dg < 1e-12);
    CHECK(std::abs(mean - (alpha - 1) / (alpha + 1)) < 4 * sd);
  }
}

TEST_CASE("copies of one molecule meet the gas at its own rate when partners come from the whole cell") {
  // Weight zones split a molecule into k copies at one radius. In the real gas they are one molecule: each copy
  // should collide with the others at n_others sigma g, and a pair of copies (g = 0) never. Bird's NTC with the
  // partner uniform in the cell counts exactly that; a partner from the copies' sub-cell, where they crowd, does
  // not (the candidate count is the whole cell's). So the engine collides a zone's cells as one sub-cell.
  const CollideVss hs(1.0);
  Engine rng = make_stream(13, 1);
  const std::size_t others = 60, k = 24;
  Particles start;
  for (std::size_t c = 0; c < k; ++c) start.push_back(0.52, 2.0, 0.3, 0.0);  // one fast molecule, split
  for (std::size_t j = 0; j < others; ++j)  // the gas: uniform in [0.5, 1), sorted by radius
    start.push_back(0.5 + 0.5 * (static_cast<double>(j) + 0.5) / others, standard_normal(rng), standard_normal(rng),
                    standard_normal(rng));
  const auto n = static_cast<std::uint32_t>(start.size());
  double copy_gas_sigma_g = 0;  // sum over the gas of sigma g with one copy
  for (std::size_t j = k; j < n; ++j)
    copy_gas_sigma_g += hs.sigma_g(std::hypot(start.vr[0] - start.vr[j], start.vt1[0] - start.vt1[j], start.vt2[0] - start.vt2[j]));
  // Small steps, each from the same start, so a copy collides at most about once a step: the copies whose velocity
  // changed count their collisions (a copy collides with probability 0.004 a step; twice: -0.2% of the count).
  const double weight_dt = 2.5e-5, volume = 1.0;
  const int trials = 1600000;
  const double expected = trials * k * copy_gas_sigma_g * weight_dt / volume;
  const auto copy_collisions = [&](std::uint32_t subcells) {
    std::vector<std::uint32_t> sub(subcells + 1, n);  // sub-cells of width 0.5 / subcells
    sub[0] = 0;
    for (std::uint32_t s = 1; s < subcells; ++s) {
      const double edge = 0.5 + 0.5 * s / subcells;
      sub[s] = static_cast<std::uint32_t>(std::lower_bound(start.r.begin() + k, start.r.end(), edge) - start.r.begin());
    }
    const CollisionCell cell{0, n, sub.data(), subcells, 0.5, 1.0, volume};
    double changed = 0;
    NtcState state{hs.sigma_g(8.0)};  // kept across trials: its carry holds the fraction of a candidate
    for (int t = 0; t < trials; ++t) {
      Particles p = start;
      collide_cell(hs, p, cell, weight_dt, state, rng);
      for (std::size_t c = 0; c < k; ++c) changed += p.vr[c] != start.vr[0];
    }
    return changed;
  };
  const double whole = copy_collisions(1), sub4 = copy_collisions(4);
  const double sigma = 1 / std::sqrt(expected);  // Poisson
  MESSAGE("copies' collisions: whole cell ", whole, ", 4 sub-cells ", sub4, ", theory ", expected);
  CHECK(sigma < 0.01);
  CHECK(std::abs(whole / expected - 1) < 4 * sigma);
  // With sub-cells the copies are a third of their sub-cell's molecules but a tenth of the cell's partners' count:
  // (others + k - 1) / (others + 4 (k - 1)) = 0.54 of the rate.
  CHECK(sub4 / expected < 0.7);
}
