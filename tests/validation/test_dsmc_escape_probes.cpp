// Escape probes in free molecular flow, where the escape rate is known: a probe escapes exactly when its crossing
// molecule is unbound, so this tests the launches, the scoring and the batch bookkeeping. In a bound collisional
// atmosphere the probes must reproduce the real escape count of the same gas (more cases in paper.md, "Escape
// probes").
#include "kinescape/dsmc/simulation.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace kinescape;

namespace {

/// Runs c with `seed` and prints both estimates and their batch-by-batch difference.
dsmc::RunSummary run_with_probes(dsmc::RunConfig c, std::uint64_t seed) {
  c.seed = seed;
  dsmc::Simulation sim(c);
  const auto s = sim.run();
  REQUIRE(s.estimator == "probes");
  MESSAGE("seed ", seed, ": probes ", s.phi, " +- ", s.phi_err, ", real escapes ", s.phi_direct, " +- ",
          s.phi_direct_err, ", probes - real ", s.probe_difference, " +- ", s.probe_difference_err, "; escapes: probes ",
          s.probes.escapes, ", molecules (transient included) ", s.n_escaped);
  return s;
}

}  // namespace

TEST_CASE("in free molecular flow the probes' Phi/Phi00 is (1 + lambda0) exp(-lambda0) and the real count's") {
  dsmc::RunConfig c;
  c.lambda0 = 5;
  c.kn0 = 1;
  c.r1 = 4;
  c.collisions = false;
  c.particles_per_cell = 200;
  c.target_error = 1e-4;
  c.min_batches = c.max_batches = 100;
  c.escape_probes = 4;
  c.probe_depth = 1e-9;  // launched at the first cell's top: every molecule leaving the source layer
  c.threads = 2;
  const double expected = (1 + c.lambda0) * std::exp(-c.lambda0);
  MESSAGE("exact ", expected);
  for (std::uint64_t seed : {1, 2}) {
    const auto s = run_with_probes(c, seed);
    CHECK(std::abs(s.phi - expected) < 3 * s.phi_err);  // batch-mean errors, 100 batches
    // The batch-by-batch difference with its own error (the two estimates share the gas's fluctuations).
    CHECK(std::abs(s.probe_difference) < 3 * s.probe_difference_err);
    CHECK(s.probes.clamped == 0);
  }
}

TEST_CASE("in a bound collisional atmosphere the probes agree with the real escape count of the same gas") {
  // lambda0 = 8, Kn0 = 0.03: launched at l = H / 4, escape about 5e-3 Phi00. Two seeds combined resolve about 4%
  // (measured: -2.5 +- 3.6%), so a bias above ~11% fails; probes stepping finer than the gas read 7.8 +- 2.0% high
  // here (8 seeds, paper.md), which this test alone would not catch reliably.
  dsmc::RunConfig c;
  c.lambda0 = 8;
  c.kn0 = 0.03;
  c.r1 = 6;
  c.target_error = 1e-4;
  c.min_batches = c.max_batches = 200;
  c.escape_probes = 32;
  c.threads = 2;
  double difference = 0, variance = 0, real = 0;
  for (std::uint64_t seed : {1, 2}) {
    const auto s = run_with_probes(c, seed);
    CHECK(s.probes.escapes > 4 * s.n_escaped);  // the probes follow many more escapes than the gas makes
    difference += s.probe_difference / 2;
    variance += s.probe_difference_err * s.probe_difference_err / 4;
    real += s.phi_direct / 2;
  }
  MESSAGE("two seeds: probes - real = ", difference / real, " +- ", std::sqrt(variance) / real, " of the real count");
  CHECK(std::abs(difference) < 3 * std::sqrt(variance));  // batch-by-batch differences, 200 batches per seed
}
