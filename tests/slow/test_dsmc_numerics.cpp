// Insensitivity to numerics (slow: minutes). Halving the cell size, halving the time step and
// doubling the molecules per cell must change Phi/Phi00 by less than the combined error bar plus 1%.
#include "kinescape/dsmc/simulation.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>

using namespace kinescape;

namespace {

dsmc::RunSummary run_case(double lambda0, double r1, double cell_factor, double step_factor, double ppc) {
  dsmc::RunConfig c;
  c.lambda0 = lambda0;
  c.kn0 = 1e-3;
  c.r1 = r1;
  c.cell_factor = cell_factor;
  c.step_factor = step_factor;
  c.particles_per_cell = ppc;
  c.target_error = lambda0 < 1 ? 0.004 : 0.03;
  c.threads = 2;
  c.seed = 11;
  dsmc::Simulation sim(c);
  return sim.run();
}

void check_numerics(double lambda0, double r1) {
  const dsmc::RunConfig defaults;
  const auto base = run_case(lambda0, r1, defaults.cell_factor, defaults.step_factor, defaults.particles_per_cell);
  REQUIRE(base.steady);
  MESSAGE("lambda0 = ", lambda0, " base: Phi/Phi00 = ", base.phi, " +- ", base.phi_err);
  struct Variant {
    const char* name;
    double cell, step, ppc;
  };
  const Variant variants[] = {{"cells / 2", defaults.cell_factor / 2, defaults.step_factor, defaults.particles_per_cell},
                              {"step / 2", defaults.cell_factor, defaults.step_factor / 2, defaults.particles_per_cell},
                              {"molecules x 2", defaults.cell_factor, defaults.step_factor, 2 * defaults.particles_per_cell}};
  for (const auto& v : variants) {
    const auto s = run_case(lambda0, r1, v.cell, v.step, v.ppc);
    MESSAGE("lambda0 = ", lambda0, " ", std::string(v.name), ": Phi/Phi00 = ", s.phi, " +- ", s.phi_err);
    CAPTURE(v.name);
    REQUIRE(s.steady);
    CHECK(std::abs(s.phi - base.phi) < std::hypot(s.phi_err, base.phi_err) + 0.01 * base.phi);
  }
}

}  // namespace

TEST_CASE("numerics insensitivity at lambda0 = 0, Kn0 = 1e-3") { check_numerics(0.0, 5.0); }
// R1 = 4 keeps the extended lambda0 = 3 atmosphere affordable; the comparison is at fixed physics.
TEST_CASE("numerics insensitivity at lambda0 = 3, Kn0 = 1e-3") { check_numerics(3.0, 4.0); }
