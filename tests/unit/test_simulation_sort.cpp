// The counting sort of the molecules by cell with the threads' shared prefix and the sort and collisions in one
// phase (simulation.cpp): no molecule lost or written twice, and the same bytes for a seed and thread count, also
// across a checkpoint.
#include "kinescape/dsmc/simulation.hpp"

#include <doctest/doctest.h>

#include <sstream>

using namespace kinescape;

namespace {

/// Zero gravity at Kn0 = 1e-3 to R1 = 3: about 2000 cells (8000 sort keys, above the threshold where the threads
/// share the prefix), a short transient that ends unsteady at max_transient.
dsmc::RunConfig many_keys_case(int threads) {
  dsmc::RunConfig c;
  c.lambda0 = 0;
  c.kn0 = 1e-3;
  c.r1 = 3;
  c.max_transient = 0.3;
  c.seed = 5;
  c.threads = threads;
  return c;
}

}  // namespace

TEST_CASE("every molecule emitted is escaped, absorbed or still in the domain, on 1 to 3 threads") {
  for (int threads = 1; threads <= 3; ++threads) {
    CAPTURE(threads);
    dsmc::Simulation sim(many_keys_case(threads));
    const dsmc::RunSummary s = sim.run();
    REQUIRE(s.cells * 4 >= 1024);
    REQUIRE(s.molecules_final > 10000);
    // Counts of single-weight simulated molecules: exact integers, so exact equality.
    CHECK(s.n_emitted - s.n_escaped - s.n_absorbed == static_cast<double>(s.molecules_final));
  }
}

TEST_CASE("the same seed and thread count give the same run on 3 threads") {
  dsmc::Simulation a(many_keys_case(3)), b(many_keys_case(3));
  const dsmc::RunSummary sa = a.run(), sb = b.run();
  CHECK(sa.molecules_final == sb.molecules_final);
  CHECK(sa.collisions == sb.collisions);
  CHECK(sa.n_escaped == sb.n_escaped);
  CHECK(sa.n_absorbed == sb.n_absorbed);
  CHECK(sa.particle_steps == sb.particle_steps);
}

TEST_CASE("a run on 2 threads interrupted and resumed from its checkpoint repeats the uninterrupted one") {
  // With the shared prefix the split of a step comes from the sort before it (sort_collide_and_sample), which a
  // checkpoint between steps must carry over.
  dsmc::Simulation whole(many_keys_case(2));
  const dsmc::RunSummary sw = whole.run();
  dsmc::Simulation first(many_keys_case(2));
  int boundaries = 0;
  dsmc::RunHooks hooks;
  hooks.interrupt = [&] { return ++boundaries == 3; };
  first.run(hooks);
  REQUIRE(first.interrupted());
  std::stringstream checkpoint;
  first.save(checkpoint);
  dsmc::Simulation resumed(many_keys_case(2));
  resumed.load(checkpoint);
  const dsmc::RunSummary sr = resumed.run();
  CHECK(sr.molecules_final == sw.molecules_final);
  CHECK(sr.collisions == sw.collisions);
  CHECK(sr.n_escaped == sw.n_escaped);
  CHECK(sr.n_absorbed == sw.n_absorbed);
  CHECK(sr.particle_steps == sw.particle_steps);
}
