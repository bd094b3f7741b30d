// `kinescape jeans`: Jeans (and modified-Jeans) escape from a level of given n, T, r, or from lambda alone.
#include "cli.hpp"
#include "commands.hpp"
#include "kinescape/analytic/jeans.hpp"
#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"
#include "kinescape/species.hpp"
#include "kinescape/units.hpp"

#include <cmath>
#include <string>

namespace kinescape::cli {

namespace {

constexpr const char* usage =
    "Usage: kinescape jeans --n N --t T --r R --gm GM|--mass M [--species NAME|--molecule-mass m] [--u U]\n"
    "       kinescape jeans --lambda L [--S S]\n"
    "  The first form is SI: Jeans flux, rate and energy flux of the level (n, T, r) around a body;\n"
    "  --u (bulk radial speed) adds the modified-Jeans (drifting Maxwellian) values. The second form\n"
    "  gives the dimensionless (1+L)e^-L and, with S = u/sqrt(2kT/m), F_MJ/F_J.\n"
    "  Quantities take unit suffixes: 1000km, 100K, 3.8e7cm-3, 1.3e22kg, 28amu, 0.1km/s.\n"
    "  Species (default N2-paper): ";

constexpr const char* default_species = "N2-paper";

void require_finite(const std::string& name, double value) {
  if (!std::isfinite(value))
    throw InputError(name + " = " + format_number(value) + " is out of range (accepted: finite)");
}

double positive_quantity(const po::variables_map& vm, const std::string& name, const char* dimension) {
  const double value = parse_quantity(required<std::string>(vm, name), dimension);
  require_positive(name, value);
  return value;
}

int dimensionless(const po::variables_map& vm) {
  const double lambda = required<double>(vm, "lambda");
  require_at_least("lambda", lambda, 0.0);
  io::Report r("kinescape jeans: dimensionless Jeans factors");
  r.add("lambda", lambda, "", "Jeans parameter lambda = GMm/(kTr)");
  r.add("escape_factor", analytic::jeans_escape_factor(lambda), "", "(1+lambda)e^-lambda");
  r.add("energy_at_infinity_over_kT", analytic::jeans_energy_at_infinity_over_kT(lambda), "kT",
        "mean energy at infinity per escaping molecule");
  if (vm.count("S")) {
    const double s = vm["S"].as<double>();
    require_finite("S", s);
    r.add("S", s, "", "speed ratio S = u/sqrt(2kT/m)");
    r.add("modified_jeans_ratio", analytic::modified_jeans_ratio(lambda, s), "", "F_MJ / F_J");
  }
  emit(r, vm);
  return exit_ok;
}

int physical(const po::variables_map& vm) {
  if (vm.count("gm") && vm.count("mass")) throw InputError("give --gm or --mass, not both");
  if (!vm.count("gm") && !vm.count("mass")) throw InputError("missing required option --gm or --mass");
  if (vm.count("species") && vm.count("molecule-mass"))
    throw InputError("give --species or --molecule-mass, not both");
  double gm = 0.0;
  if (vm.count("gm")) {
    gm = vm["gm"].as<double>();
    require_positive("gm", gm);
  } else {
    gm = constants::gravitational * positive_quantity(vm, "mass", "mass");
  }
  const double n = positive_quantity(vm, "n", "density");
  const double t = positive_quantity(vm, "t", "temperature");
  const double radius = positive_quantity(vm, "r", "length");
  std::string gas_name = "custom";
  std::string gas_source = "--molecule-mass";
  double m = 0.0;
  if (vm.count("molecule-mass")) {
    m = positive_quantity(vm, "molecule-mass", "mass");
  } else {
    const Species& species =
        find_species(vm.count("species") ? vm["species"].as<std::string>() : default_species);
    gas_name = species.name;
    gas_source = species.source;
    m = species.mass;
  }

  const double kt = constants::boltzmann * t;
  const double lambda = gm * m / (kt * radius);
  const double flux = analytic::jeans_flux(n, t, m, lambda);
  const double rate = analytic::jeans_rate(n, t, m, lambda, radius);
  const double energy_at_infinity = analytic::jeans_energy_at_infinity_over_kT(lambda);

  io::Report r("kinescape jeans: Jeans escape from the level r");
  r.add("species", gas_name, "species");
  r.add("species_source", gas_source, "source of the molecular mass");
  r.add("m", m, "kg", "molecular mass m");
  r.add("n", n, "m^-3", "density n");
  r.add("t", t, "K", "temperature T");
  r.add("r", radius, "m", "radius r");
  r.add("gm", gm, "m^3 s^-2", "GM of the body");
  r.add("lambda", lambda, "", "Jeans parameter lambda = GMm/(kTr)");
  r.add("escape_factor", analytic::jeans_escape_factor(lambda), "", "(1+lambda)e^-lambda");
  r.add("jeans_flux", flux, "m^-2 s^-1", "Jeans flux F_J");
  r.add("jeans_rate", rate, "s^-1", "Jeans rate 4 pi r^2 F_J");
  r.add("jeans_mass_rate", rate * m, "kg/s", "Jeans mass-loss rate");
  r.add("jeans_mass_rate_amu", rate * m / constants::atomic_mass_unit, "amu/s", "Jeans mass-loss rate");
  r.add("jeans_energy_flux", analytic::jeans_energy_flux(n, t, m, lambda), "W m^-2",
        "kinetic-energy flux of the escaping molecules at r");
  r.add("energy_at_infinity_over_kT", energy_at_infinity, "kT",
        "mean energy at infinity per escaping molecule");
  r.add("jeans_energy_rate", rate * energy_at_infinity * kt, "W", "energy carried to infinity");
  if (vm.count("u")) {
    const double u = parse_quantity(vm["u"].as<std::string>(), "speed");
    require_finite("u", u);
    const double s = u / std::sqrt(2.0 * kt / m);
    const double ratio = analytic::modified_jeans_ratio(lambda, s);
    r.add("u", u, "m/s", "bulk radial speed u");
    r.add("S", s, "", "speed ratio S = u/sqrt(2kT/m)");
    r.add("modified_jeans_ratio", ratio, "", "F_MJ / F_J");
    r.add("modified_jeans_flux", ratio * flux, "m^-2 s^-1", "modified-Jeans flux F_MJ");
    r.add("modified_jeans_rate", ratio * rate, "s^-1", "modified-Jeans rate 4 pi r^2 F_MJ");
  }
  emit(r, vm);
  return exit_ok;
}

}  // namespace

int run_jeans(int argc, char** argv) {
  po::options_description opts("jeans options");
  // One option per line reads as a table.
  // clang-format off
  opts.add_options()
      ("n", po::value<std::string>(), "density at the level (m-3, cm-3)")
      ("t", po::value<std::string>(), "temperature at the level (K)")
      ("r", po::value<std::string>(), "radius of the level (m, km, cm, R_earth)")
      ("gm", po::value<double>(), "G M of the body [m^3 s^-2]")
      ("mass", po::value<std::string>(), "body mass (kg, g, M_earth)")
      ("species", po::value<std::string>(), "gas by name (default N2-paper)")
      ("molecule-mass", po::value<std::string>(), "molecular mass (kg, amu) instead of --species")
      ("u", po::value<std::string>(), "bulk radial speed for modified Jeans (m/s, km/s; < 0: downward)")
      ("lambda", po::value<double>(), "dimensionless: Jeans parameter (>= 0)")
      ("S", po::value<double>(), "dimensionless: speed ratio u/sqrt(2kT/m), with --lambda");
  // clang-format on
  po::variables_map vm;
  if (!parse(argc, argv, usage + species_names(), opts, vm)) return exit_ok;
  const bool is_dimensionless = vm.count("lambda") || vm.count("S");
  bool is_physical = false;
  for (const char* name : {"n", "t", "r", "gm", "mass", "species", "molecule-mass", "u"})
    is_physical = is_physical || vm.count(name);
  if (is_dimensionless && is_physical)
    throw InputError(
        "physical inputs (--n, --t, --r, --gm/--mass, gas, --u) and dimensionless inputs "
        "(--lambda, --S) cannot be mixed");
  if (!is_dimensionless && !is_physical)
    throw InputError(
        "missing inputs: give --n, --t, --r and --gm or --mass (physical) or --lambda (dimensionless)");
  return is_dimensionless ? dimensionless(vm) : physical(vm);
}

}  // namespace kinescape::cli
