// `kinescape scale`: physical set-up -> (lambda0, Kn0) and the SI units, or (lambda0, Kn0) -> body and n0.
#include "cli.hpp"
#include "commands.hpp"
#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"
#include "kinescape/species.hpp"
#include "kinescape/units.hpp"

#include <cmath>
#include <string>

namespace kinescape::cli {

namespace {

constexpr const char* usage =
    "Usage: kinescape scale --gm GM|--mass M --r0 R0 --t0 T0 --n0 N0 [gas]     (forward)\n"
    "       kinescape scale --lambda0 L --kn0 K [--t0 T0] [--r0 R0] [gas]       (reverse)\n"
    "  gas: --species NAME (default N2-paper), or --molecule-mass m with --sigma s or --diameter d;\n"
    "       --sigma/--diameter also override a species' cross section.\n"
    "  Quantities take unit suffixes: 1000km, 83K, 3.8e7cm-3, 1.3e22kg, 28amu, 7.1e-15cm2.\n"
    "  Species: ";

constexpr const char* default_species = "N2-paper";

/// The gas on the command line: molecular mass, hard-sphere cross section and where they came from.
struct Gas {
  std::string name, source, sigma_source, note;
  double m = 0.0, sigma = 0.0;
};

double positive_quantity(const po::variables_map& vm, const std::string& name, const char* dimension) {
  const double value = parse_quantity(required<std::string>(vm, name), dimension);
  require_positive(name, value);
  return value;
}

Gas choose_gas(const po::variables_map& vm, double t0) {
  if (vm.count("species") && vm.count("molecule-mass"))
    throw InputError(
        "--species and --molecule-mass cannot be combined (a custom gas takes --molecule-mass "
        "with --sigma or --diameter)");
  if (vm.count("sigma") && vm.count("diameter")) throw InputError("give --sigma or --diameter, not both");
  Gas gas;
  if (vm.count("molecule-mass")) {
    if (!vm.count("sigma") && !vm.count("diameter"))
      throw InputError("--molecule-mass needs --sigma or --diameter");
    gas.name = "custom";
    gas.source = "command line";
    gas.m = positive_quantity(vm, "molecule-mass", "mass");
  } else {
    const Species& species =
        find_species(vm.count("species") ? vm["species"].as<std::string>() : default_species);
    gas.name = species.name;
    gas.source = species.source;
    gas.note = species.note;
    gas.m = species.mass;
    gas.sigma = vhs_cross_section(species, t0);
    gas.sigma_source = species.omega == 0.5 ? "hard-sphere cross section of " + gas.name
                                            : "VHS cross section of " + gas.name + " at T0";
  }
  if (vm.count("sigma")) {
    gas.sigma = positive_quantity(vm, "sigma", "cross section");
    gas.sigma_source = "--sigma";
  } else if (vm.count("diameter")) {
    const double d = positive_quantity(vm, "diameter", "length");
    gas.sigma = constants::pi * d * d;
    gas.sigma_source = "pi d^2 of --diameter";
  }
  return gas;
}

void add_gas(io::Report& r, const Gas& gas) {
  r.add("species", gas.name, "species");
  r.add("species_source", gas.source, "source of the gas data");
  r.add("m", gas.m, "kg", "molecular mass m");
  r.add("sigma", gas.sigma, "m^2", "cross section sigma");
  r.add("sigma_source", gas.sigma_source, "source of sigma");
  if (!gas.note.empty()) r.note(gas.name + ": " + gas.note);
}

/// The SI units and derived lengths; lambda0 and Kn0 themselves only when asked (reverse prints its inputs).
void add_scaled(io::Report& r, const ScaledCase& s, bool with_numbers) {
  if (with_numbers) {
    r.add("lambda0", s.lambda0, "", "lambda0 = GMm/(kT0 R0)");
    r.add("kn0", s.kn0, "", "Kn0 = l0/R0");
  }
  r.add("kn_r0", s.kn_r0, "", "Kn(R0) = l0/H0 = lambda0 Kn0");
  r.add("l0", s.l0, "m", "mean free path at R0, l0");
  r.add("h0", s.h0, "m", "scale height at R0, H0");
  r.add("c0", s.c0, "m/s", "speed unit C0 = sqrt(2kT0/m)");
  r.add("v_esc0", s.v_esc0, "m/s", "escape speed at R0");
  r.add("phi00", s.phi00, "s^-1", "rate unit Phi00 = 4 pi R0^2 n0 sqrt(kT0/(2 pi m))");
  r.add("q0", s.q0, "W m^-2", "heat-flux unit q0 = n0 k T0 C0");
  r.add("t_ref", s.t_ref, "s", "time unit R0/C0");
}

int forward(const po::variables_map& vm) {
  if (vm.count("gm") && vm.count("mass")) throw InputError("give --gm or --mass, not both");
  if (!vm.count("gm") && !vm.count("mass")) throw InputError("missing required option --gm or --mass");
  double gm = 0.0;
  if (vm.count("gm")) {
    gm = vm["gm"].as<double>();
    require_positive("gm", gm);
  } else {
    gm = constants::gravitational * positive_quantity(vm, "mass", "mass");
  }
  const double r0 = positive_quantity(vm, "r0", "length");
  const double t0 = positive_quantity(vm, "t0", "temperature");
  const double n0 = positive_quantity(vm, "n0", "density");
  const Gas gas = choose_gas(vm, t0);
  const ScaledCase s = scale({gm, r0, t0, n0, gas.m, gas.sigma});

  io::Report r("kinescape scale (forward): lambda0 and Kn0 of a physical set-up");
  add_gas(r, gas);
  r.add("gm", gm, "m^3 s^-2", "GM of the body");
  r.add("mass", gm / constants::gravitational, "kg", "body mass M");
  r.add("r0", r0, "m", "source radius R0");
  r.add("t0", t0, "K", "source temperature T0");
  r.add("n0", n0, "m^-3", "source density n0");
  add_scaled(r, s, /*with_numbers=*/true);
  emit(r, vm);
  return exit_ok;
}

int reverse(const po::variables_map& vm) {
  const double lambda0 = required<double>(vm, "lambda0");
  const double kn0 = required<double>(vm, "kn0");
  require_at_least("lambda0", lambda0, 0.0);
  require_positive("kn0", kn0);
  const double t0 = vm.count("t0") ? positive_quantity(vm, "t0", "temperature") : 100.0;
  const double r0 = vm.count("r0") ? positive_quantity(vm, "r0", "length") : 1.0e6;
  const Gas gas = choose_gas(vm, t0);
  const BodyForScaled body = physical_for(lambda0, kn0, gas.m, gas.sigma, t0, r0);

  io::Report r("kinescape scale (reverse): body and n0 for lambda0 = " + format_number(lambda0) +
               ", Kn0 = " + format_number(kn0));
  add_gas(r, gas);
  r.add("t0", t0, "K", "source temperature T0");
  r.add("r0", r0, "m", "source radius R0");
  r.add("lambda0", lambda0, "", "lambda0 = GMm/(kT0 R0)");
  r.add("kn0", kn0, "", "Kn0 = l0/R0");
  r.add("mass", body.mass, "kg", "body mass M");
  r.add("gm", body.gm, "m^3 s^-2", "GM of the body");
  r.add("n0", body.n0, "m^-3", "source density n0");
  if (lambda0 > 0)
    add_scaled(r, scale({body.gm, r0, t0, body.n0, gas.m, gas.sigma}), /*with_numbers=*/false);
  else
    r.note("lambda0 = 0: no gravity, so no scale height or escape speed");
  emit(r, vm);
  return exit_ok;
}

}  // namespace

int run_scale(int argc, char** argv) {
  po::options_description opts("scale options");
  // One option per line reads as a table.
  // clang-format off
  opts.add_options()
      ("gm", po::value<double>(), "forward: G M of the body [m^3 s^-2]")
      ("mass", po::value<std::string>(), "forward: body mass (kg, g, M_earth)")
      ("n0", po::value<std::string>(), "forward: source density (m-3, cm-3)")
      ("lambda0", po::value<double>(), "reverse: Jeans parameter at R0 (>= 0)")
      ("kn0", po::value<double>(), "reverse: Knudsen number l0/R0 (> 0)")
      ("r0", po::value<std::string>(), "source radius (m, km, cm, R_earth); reverse default 1000km")
      ("t0", po::value<std::string>(), "source temperature (K); reverse default 100K")
      ("species", po::value<std::string>(), "gas by name (default N2-paper)")
      ("molecule-mass", po::value<std::string>(), "custom gas: molecular mass (kg, amu)")
      ("sigma", po::value<std::string>(), "hard-sphere cross section (m2, cm2)")
      ("diameter", po::value<std::string>(), "hard-sphere diameter (m, cm)");
  // clang-format on
  po::variables_map vm;
  if (!parse(argc, argv, usage + species_names(), opts, vm)) return exit_ok;
  const bool is_reverse = vm.count("lambda0") || vm.count("kn0");
  const bool is_forward = vm.count("gm") || vm.count("mass") || vm.count("n0");
  if (is_reverse && is_forward)
    throw InputError(
        "forward inputs (--gm/--mass, --n0) and reverse inputs (--lambda0, --kn0) cannot be mixed");
  if (!is_reverse && !is_forward)
    throw InputError(
        "missing inputs: give --gm or --mass with --r0, --t0, --n0 (forward) or --lambda0 with "
        "--kn0 (reverse)");
  return is_reverse ? reverse(vm) : forward(vm);
}

}  // namespace kinescape::cli
