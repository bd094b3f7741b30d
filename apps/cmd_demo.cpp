// `kinescape demo`: a short tour of what the toolkit computes, for a first look.
#include "cli.hpp"
#include "commands.hpp"
#include "kinescape/error.hpp"

#include <cmath>

namespace kinescape::cli {

int run_demo(int argc, char** argv) {
  po::options_description opts("demo options");
  opts.add_options()("lambda0", po::value<double>()->default_value(10.0), "Jeans parameter at R0")(
      "kn0", po::value<double>()->default_value(1e-3), "Knudsen number l0/R0 at R0");
  po::variables_map vm;
  if (!parse(argc, argv, "Usage: kinescape demo [--lambda0 L] [--kn0 K]", opts, vm)) return exit_ok;
  const double lambda0 = vm["lambda0"].as<double>();
  const double kn0 = vm["kn0"].as<double>();
  require_at_least("lambda0", lambda0, 0.0);
  require_positive("kn0", kn0);
  io::Report r("kinescape demo: lambda0 = " + format_number(lambda0) + ", Kn0 = " + format_number(kn0));
  r.add("lambda0", lambda0, "", "Jeans parameter at R0");
  r.add("kn0", kn0, "", "Knudsen number l0/R0");
  r.add("kn_r0", lambda0 * kn0, "", "local Knudsen number l0/H0");
  r.add("jeans_collisionless", (1 + lambda0) * std::exp(-lambda0), "Phi00", "collisionless escape");
  emit(r, vm);
  return exit_ok;
}

}  // namespace kinescape::cli
