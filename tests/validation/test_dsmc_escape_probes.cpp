// Escape probes in free molecular flow, where the escape rate is known: a probe escapes exactly when its crossing
// molecule is unbound, so this tests the launches, the scoring and the batch bookkeeping (the collisional
// comparison against the real escape count is in paper.md, "Escape probes").
#include "kinescape/dsmc/simulation.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace kinescape;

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
  for (std::uint64_t seed : {1, 2}) {
    c.seed = seed;
    dsmc::Simulation sim(c);
    const auto s = sim.run();
    REQUIRE(s.estimator == "probes");
    MESSAGE("seed ", seed, ": probes ", s.phi, " +- ", s.phi_err, ", real escapes ", s.phi_direct, " +- ",
            s.phi_direct_err, ", probes - real ", s.probe_difference, " +- ", s.probe_difference_err, "; exact ",
            expected);
    CHECK(std::abs(s.phi - expected) < 3 * s.phi_err);  // batch-mean errors, 100 batches
    // The batch-by-batch difference with its own error (the two estimates share the gas's fluctuations).
    CHECK(std::abs(s.probe_difference) < 3 * s.probe_difference_err);
    CHECK(s.probes.clamped == 0);
  }
}
