// Free molecular flow (--collisions off) against the analytic collisionless solution.
#include "kinescape/analytic/collisionless.hpp"
#include "kinescape/dsmc/simulation.hpp"

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <doctest/doctest.h>

#include <cmath>

using namespace kinescape;

namespace {

/// Escape is decided by the sign of the energy, so a small domain serves the escape-rate check;
/// the profiles are checked out to r = 4.
dsmc::RunConfig collisionless_case(double lambda0, double target_error, double r1 = 4) {
  dsmc::RunConfig c;
  c.lambda0 = lambda0;
  c.kn0 = 1;  // only shapes the mesh here
  c.r1 = r1;
  c.collisions = false;
  c.particles_per_cell = 2000;
  c.target_error = target_error;
  c.batch_time = 2;
  c.seed = 17;
  c.threads = 2;
  return c;
}

/// Volume average of n(r) over the shell [a, b].
template <class F>
double shell_average(F n, double a, double b) {
  using boost::math::quadrature::gauss_kronrod;
  const double num = gauss_kronrod<double, 31>::integrate([&](double r) { return n(r) * r * r; }, a, b, 10, 1e-12);
  return num / ((b * b * b - a * a * a) / 3);
}

/// Fraction of sampled cells whose density lies within 3 standard errors of the analytic value,
/// and the worst deviation in standard errors.
template <class F>
std::pair<double, double> density_agreement(const dsmc::Simulation& sim, F analytic) {
  const auto& p = sim.profile();
  const auto& err = sim.density_error();
  int within = 0, total = 0;
  double worst = 0;
  for (std::size_t c = 0; c < p.size(); ++c) {
    if (!(err[c] > 0)) continue;
    const double expect = shell_average(analytic, sim.mesh().lo(c), sim.mesh().hi(c));
    const double z = std::abs(p.n[c] - expect) / err[c];
    worst = std::max(worst, z);
    within += z < 3;
    ++total;
  }
  return {static_cast<double>(within) / total, worst};
}

}  // namespace

TEST_CASE("collisionless escape rate is (1 + lambda0) exp(-lambda0) within 3 sigma") {
  // Statistical tolerance: 3 batch-mean standard errors (>= 10 batches of 2 R0/C0).
  for (double lambda0 : {0.0, 2.0, 5.0, 10.0}) {
    dsmc::Simulation sim(collisionless_case(lambda0, lambda0 < 6 ? 0.01 : 0.05, 1.5));
    const auto s = sim.run();
    const double expect = analytic::collisionless_escape_fraction(lambda0);
    MESSAGE("lambda0 = ", lambda0, ": Phi/Phi00 = ", s.phi, " +- ", s.phi_err, " (analytic ", expect, ")");
    CAPTURE(lambda0);
    REQUIRE(s.steady);
    CHECK(std::abs(s.phi - expect) < 3 * s.phi_err);
    CHECK(s.phi_err < 0.05 * expect);
    // Energy carried to infinity: (2 + lambda0) exp(-lambda0) Phi00 k T0.
    CHECK(std::abs(s.energy_escape - (2 + lambda0) * std::exp(-lambda0)) < 3 * s.energy_escape_err);
  }
}

TEST_CASE("collisionless density at lambda0 = 0 is n0 (1 - sqrt(1 - (R0/r)^2)) / 2") {
  dsmc::Simulation sim(collisionless_case(0.0, 0.005));
  REQUIRE(sim.run().steady);
  const auto [fraction, worst] =
      density_agreement(sim, [](double r) { return 0.5 * (1 - std::sqrt(1 - 1 / (r * r))); });
  MESSAGE("cells within 3 sigma: ", 100 * fraction, "%, worst ", worst, " sigma");
  CHECK(fraction >= 0.95);  // 99.7% expected for Gaussian errors; 0.95 allows for the batch-error scatter
  CHECK(worst < 5);
}

TEST_CASE("collisionless density at lambda0 = 5 follows the analytic collisionless module") {
  dsmc::Simulation sim(collisionless_case(5.0, 0.02));
  REQUIRE(sim.run().steady);
  const auto [fraction, worst] =
      density_agreement(sim, [](double r) { return analytic::collisionless_state(5.0, r).n; });
  MESSAGE("cells within 3 sigma: ", 100 * fraction, "%, worst ", worst, " sigma");
  CHECK(fraction >= 0.95);
  CHECK(worst < 5);
}

// Cell-local steps change the step at level boundaries; a molecule crossing one must reach the new level at a
// uniform sampling phase, or the cells beside the boundary are mis-sampled (before that fix: two cells 2% low,
// 6.2 sigma, at lambda0 = 5 with 3 levels).
TEST_CASE("collisionless density at lambda0 = 5 with cell-local steps follows the analytic module") {
  auto c = collisionless_case(5.0, 0.02);
  c.step_levels = 8;
  dsmc::Simulation sim(c);
  const auto s = sim.run();
  REQUIRE(s.steady);
  REQUIRE(s.step_levels_used > 1);
  const auto [fraction, worst] =
      density_agreement(sim, [](double r) { return analytic::collisionless_state(5.0, r).n; });
  MESSAGE("cells within 3 sigma: ", 100 * fraction, "%, worst ", worst, " sigma");
  CHECK(fraction >= 0.95);
  CHECK(worst < 5);
}

// Weight zones split molecules on the way up and roulette them on the way down; in free molecular flow the
// copies never part, so nothing is gained, but the escape rate and the density must stay exact (a weight
// wrong by a factor 2 in one zone is 100 sigma here).
TEST_CASE("collisionless escape rate and density at lambda0 = 5 with weight zones follow the analytic module") {
  auto c = collisionless_case(5.0, 0.02);
  c.kn0 = 0.05;  // shapes the mesh and, with weight_zone_depth = 1, puts the lightest zone at l = H, r ~ 1.6
  c.particles_per_cell = 500;
  c.weight_zones = 8;
  c.weight_zone_depth = 1;
  dsmc::Simulation sim(c);
  const auto s = sim.run();
  REQUIRE(s.steady);
  REQUIRE(s.weight_zones_used == 8);
  MESSAGE("lightest zone from r = ", s.weight_zone_radius);
  CHECK(s.weight_zone_radius > 1.05);
  const double expect = analytic::collisionless_escape_fraction(5.0);
  MESSAGE("Phi/Phi00 = ", s.phi, " +- ", s.phi_err, " (analytic ", expect, ")");
  CHECK(std::abs(s.phi - expect) < 3 * s.phi_err);
  CHECK(std::abs(s.energy_escape - 7 * std::exp(-5.0)) < 3 * s.energy_escape_err);
  const auto [fraction, worst] =
      density_agreement(sim, [](double r) { return analytic::collisionless_state(5.0, r).n; });
  MESSAGE("cells within 3 sigma: ", 100 * fraction, "%, worst ", worst, " sigma");
  CHECK(fraction >= 0.95);
  CHECK(worst < 5);
}
