#include "run_options.hpp"

#include "kinescape/error.hpp"

#include <string>

namespace kinescape::cli {

void add_numerics_options(po::options_description& options) {
  const dsmc::RunConfig d;
  // clang-format off
  options.add_options()
      ("seed", po::value<long long>()->default_value(1), "random seed (>= 0)")
      ("particles-per-cell", po::value<double>()->default_value(d.particles_per_cell), "molecules per cell at density n0")
      ("step-factor", po::value<double>()->default_value(d.step_factor), "time step / shortest collision time")
      ("cell-factor", po::value<double>()->default_value(d.cell_factor), "cell width / local mean free path")
      ("subcells", po::value<int>()->default_value(d.subcells), "sub-cells per cell for partner selection")
      ("step-levels", po::value<int>()->default_value(d.step_levels),
       "cell-local time steps dt * 2^k, k < N, where the collision time allows (1: one global step)")
      ("batch-time", po::value<double>()->default_value(0), "sampling batch length in R0/C0 (0: default)")
      ("min-batches", po::value<int>()->default_value(d.min_batches), "fewest sampling batches")
      ("max-batches", po::value<int>()->default_value(d.max_batches), "most sampling batches")
      ("max-transient", po::value<double>()->default_value(0), "simulated time allowed to reach steady state")
      ("min-transient", po::value<double>()->default_value(0),
       "simulated time (R0/C0) before steadiness may be declared (0: one crossing, 2 + R1 - 1)")
      ("min-fine-time", po::value<double>()->default_value(0),
       "simulated time (R0/C0) of full-resolution gas after a coarse warm-up before sampling (0: default, 300)")
      ("escape-probes", po::value<int>()->default_value(d.escape_probes),
       "escape probes per upward crossing of the launch radius (0: off; count real escapes only)")
      ("probe-depth", po::value<double>()->default_value(d.probe_depth),
       "launch radius of the escape probes: where l = this * scale height")
      ("probe-energy-split", po::value<double>()->default_value(d.probe_energy_split),
       "escape probes' energy window: K, probes of positive energy are split e^K times more than those K kT "
       "below (0: off; for rare escape, lambda0 >~ 15)")
      ("weight-zones", po::value<int>()->default_value(d.weight_zones),
       "rare escape (experimental): molecules B times lighter from where l = weight-zone-depth x H up, split on "
       "the way up and rouletted on the way down (B a power of 2; 1: one weight)")
      ("weight-zone-depth", po::value<double>()->default_value(d.weight_zone_depth),
       "weight zones: the lightest begins where l = this * scale height")
      ("initial", po::value<std::string>()->default_value("auto"), "start: auto | empty | barometric")
      ("warmup-split", po::value<int>()->default_value(0),
       "coarse warm-up: split each molecule into N once steady (0: auto, 1: none)");
  // clang-format on
}

void read_numerics_options(const po::variables_map& vm, dsmc::RunConfig& c) {
  const long long seed = vm["seed"].as<long long>();
  if (seed < 0) throw InputError("seed = " + std::to_string(seed) + " is out of range (accepted: seed >= 0)");
  c.seed = static_cast<std::uint64_t>(seed);
  c.particles_per_cell = vm["particles-per-cell"].as<double>();
  c.step_factor = vm["step-factor"].as<double>();
  c.cell_factor = vm["cell-factor"].as<double>();
  c.subcells = vm["subcells"].as<int>();
  c.step_levels = vm["step-levels"].as<int>();
  c.batch_time = vm["batch-time"].as<double>();
  c.min_batches = vm["min-batches"].as<int>();
  c.max_batches = vm["max-batches"].as<int>();
  c.max_transient = vm["max-transient"].as<double>();
  c.min_transient = vm["min-transient"].as<double>();
  c.min_fine_time = vm["min-fine-time"].as<double>();
  c.escape_probes = vm["escape-probes"].as<int>();
  c.probe_depth = vm["probe-depth"].as<double>();
  c.probe_energy_split = vm["probe-energy-split"].as<double>();
  c.initial_state = vm["initial"].as<std::string>();
  c.warmup_split = vm["warmup-split"].as<int>();
  c.weight_zones = vm["weight-zones"].as<int>();
  c.weight_zone_depth = vm["weight-zone-depth"].as<double>();
}

}  // namespace kinescape::cli
