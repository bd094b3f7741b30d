// Cell-local time steps (--step-levels) against one global step: the escape rate and the density profile
// agree within their errors where the gas flows out (lambda0 = 0), in the transition (3) and where it is
// bound (10). Each side is 3 independent runs (seeds 5, 6, 7; 6 at lambda0 = 3) combined by the replica rule (io/replicas):
// a single run's batch errors of n(r) miss slow fluctuations of the outer gas, which spans only a transit
// or two of sampling (measured: one local-steps run 4% high at r = 3.5 against a 0.8% batch error, its
// replicas within 0.6%). Bound: 3 combined errors; the profiles are compared at fixed radii, log-linearly
// interpolated (the re-adapted meshes of the runs differ).
// At lambda0 = 3 and 10 both sides wait 200 R0/C0 before sampling: with the default one-crossing minimum
// the one-step runs at lambda0 = 3 sampled a gas still filling (Phi/Phi00 = 0.162 +- 0.004 over seeds 5-7,
// against 0.177 +- 0.008 after 200 R0/C0), while the local steps, whose outer cells advance 2^k times
// farther a step, had settled (0.174 +- 0.003): a difference of transients, not of steady states.
#include "kinescape/dsmc/simulation.hpp"
#include "kinescape/io/replicas.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

using namespace kinescape;

namespace {

struct Result {
  dsmc::RunSummary summary;
  dsmc::Profile profile;
  std::vector<double> n_err;
};

Result run(double lambda0, double kn0, double r1, double target, int levels, std::uint64_t seed) {
  const bool bound = lambda0 > 1.5;
  dsmc::RunConfig c;
  c.lambda0 = lambda0;
  c.kn0 = kn0;
  c.r1 = r1;
  c.target_error = target;
  c.step_levels = levels;
  if (bound) c.min_transient = 200;
  c.seed = seed;
  c.threads = 2;
  dsmc::Simulation sim(c);
  Result r{sim.run(), sim.profile(), sim.density_error()};
  return r;
}

/// n and its error at radius x, interpolated log-linearly between the cell centres around it.
std::pair<double, double> density_at(const Result& r, double x) {
  const auto& p = r.profile;
  const auto k = static_cast<std::size_t>(std::upper_bound(p.r.begin(), p.r.end(), x) - p.r.begin());
  REQUIRE(k > 0);
  REQUIRE(k < p.size());
  const double f = (x - p.r[k - 1]) / (p.r[k] - p.r[k - 1]);
  const double n = std::exp((1 - f) * std::log(p.n[k - 1]) + f * std::log(p.n[k]));
  const double rel = std::max(r.n_err[k - 1] / p.n[k - 1], r.n_err[k] / p.n[k]);
  return {n, rel * n};
}

/// Phi/Phi00 and n at each radius, each the replica combination of three seeds.
struct Ensemble {
  io::ReplicaMean phi;
  std::vector<io::ReplicaMean> n;
  int levels_used = 1;
  double particle_steps = 0;
};

Ensemble ensemble(double lambda0, double kn0, double r1, double target, int levels, const std::vector<double>& radii,
                  const std::vector<std::uint64_t>& seeds) {
  std::vector<double> phi, phi_err;
  std::vector<std::vector<double>> n(radii.size()), n_err(radii.size());
  Ensemble e;
  for (std::uint64_t seed : seeds) {
    const Result r = run(lambda0, kn0, r1, target, levels, seed);
    REQUIRE(r.summary.steady);
    phi.push_back(r.summary.phi);
    phi_err.push_back(r.summary.phi_err);
    for (std::size_t k = 0; k < radii.size(); ++k) {
      const auto [value, err] = density_at(r, radii[k]);
      n[k].push_back(value);
      n_err[k].push_back(err);
    }
    e.levels_used = std::max(e.levels_used, r.summary.step_levels_used);
    e.particle_steps += r.summary.particle_steps;
  }
  e.phi = io::combine_replicas(phi, phi_err);
  for (std::size_t k = 0; k < radii.size(); ++k) e.n.push_back(io::combine_replicas(n[k], n_err[k]));
  return e;
}

void compare(double lambda0, double kn0, double r1, double target, const std::vector<double>& radii,
             const std::vector<std::uint64_t>& seeds = {5, 6, 7}) {
  const Ensemble one = ensemble(lambda0, kn0, r1, target, 1, radii, seeds),
                 local = ensemble(lambda0, kn0, r1, target, 8, radii, seeds);
  CHECK(local.levels_used > 1);  // the comparison must exercise the levels
  MESSAGE("lambda0 = ", lambda0, ": Phi/Phi00 one step ", one.phi.mean, " +- ", one.phi.err, ", ", local.levels_used,
          " levels ", local.phi.mean, " +- ", local.phi.err, " (", one.particle_steps / local.particle_steps,
          "x fewer particle-steps)");
  CHECK(std::abs(local.phi.mean - one.phi.mean) < 3 * std::hypot(local.phi.err, one.phi.err));
  for (std::size_t k = 0; k < radii.size(); ++k) {
    CAPTURE(radii[k]);
    CAPTURE(one.n[k].mean);
    CAPTURE(local.n[k].mean);
    CHECK(std::abs(local.n[k].mean - one.n[k].mean) < 3 * std::hypot(local.n[k].err, one.n[k].err));
  }
}

}  // namespace

TEST_CASE("local steps: lambda0 = 0, Kn0 = 0.01 (outflow)") { compare(0, 0.01, 5, 0.006, {1.2, 2, 3.5}); }
// Six seeds a side at lambda0 = 3: its runs scatter most (a local-steps run's n(4) by 3.8%, a one-step run's by 2%),
// and three seeds' scatter is too rough an error: after session 16's NTC change gave every run a new random
// history, seeds 5-7 differed by 3.45 combined errors at r = 4 (0.0390 against 0.0421), where 24 seeds a side show
// no difference (`kinescape run --lambda0 3 --kn0 0.03 --r1 6 --target-error 0.04 --step-levels L --min-transient
// 200 --threads 1 --seed S`, L = 1 and 8, S = 5..28: n(4) 0.03973 +- 0.00016 against 0.04002 +- 0.00031, Phi/Phi00
// 0.1734 +- 0.0011 against 0.1763 +- 0.0019).
TEST_CASE("local steps: lambda0 = 3, Kn0 = 0.03 (transition)") {
  compare(3, 0.03, 6, 0.04, {1.2, 2, 4}, {5, 6, 7, 8, 9, 10});
}
TEST_CASE("local steps: lambda0 = 10, Kn0 = 0.03 (bound)") { compare(10, 0.03, 6, 0.08, {1.05, 1.3, 2.5}); }
