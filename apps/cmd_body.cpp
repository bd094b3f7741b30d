// `kinescape body`: the thermal escape rate of a catalogued body (data/bodies/catalogue.ini) or of one
// described on the command line, scaled to (lambda0, Kn0) and read from the escape table, from a fresh
// DSMC run (--run), or, only when asked, from the labelled Jeans extrapolation beyond the table.
#include "cli.hpp"
#include "commands.hpp"
#include "resumable_run.hpp"
#include "kinescape/analytic/isentropic.hpp"
#include "kinescape/bodies/catalogue.hpp"
#include "kinescape/bodies/escape_table.hpp"
#include "kinescape/bodies/regime.hpp"
#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"
#include "kinescape/species.hpp"
#include "kinescape/units.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace kinescape::cli {

namespace {

namespace fs = std::filesystem;

constexpr const char* usage =
    "Usage: kinescape body NAME [--table FILE] [--allow-extrapolation] [--run [--threads N] [--target-error E] [--r1 R] [--out DIR]]\n"
    "       kinescape body --gm GM|--mass M --radius R --r0 R0 --t0 T0 --n0 N0 --species NAME [same options]\n"
    "       kinescape body --list\n"
    "  lambda0, Kn0, the escape regime and the escape rate (molecules/s, amu/s, kg/s) with its uncertainty,\n"
    "  interpolated in the escape table (default: $KINESCAPE_DATA_DIR/escape_table/table.dat, else the\n"
    "  executable's ../../data/escape_table/table.dat); the catalogue is found the same way (bodies/catalogue.ini).\n"
    "  --run computes the case with a fresh DSMC run instead; --allow-extrapolation permits the labelled Jeans\n"
    "  extrapolation beyond the table's largest lambda0. SI by default; suffixes: 3600km, 83K, 3.8e7cm-3, 1.3e22kg.";

constexpr const char* body_options[] = {"gm", "mass", "radius", "r0", "t0", "n0", "species"};

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

/// A data file: $KINESCAPE_DATA_DIR/relative, else <executable's directory>/../../data/relative.
std::string data_file(const std::string& relative, const std::string& what, const std::string& option) {
  if (const char* env = std::getenv("KINESCAPE_DATA_DIR")) {
    const fs::path p = fs::path(env) / relative;
    if (fs::exists(p)) return p.string();
    throw InputError("no " + what + " at '" + p.string() + "' (from KINESCAPE_DATA_DIR); give --" + option + " FILE");
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path p = (exe.parent_path() / ".." / ".." / "data" / relative).lexically_normal();
  if (!ec && fs::exists(p)) return p.string();
  throw InputError("no " + what + " found: KINESCAPE_DATA_DIR is unset and '" + p.string() +
                   "' (the executable's ../../data) does not exist; give --" + option +
                   " FILE or set KINESCAPE_DATA_DIR");
}

double quantity(const po::variables_map& vm, const std::string& name, const char* dimension) {
  return parse_quantity(vm[name].as<std::string>(), dimension);
}

bodies::BodyCase described_body(const po::variables_map& vm) {
  if (vm.count("gm") && vm.count("mass")) throw InputError("give --gm or --mass, not both");
  std::string missing;
  if (!vm.count("gm") && !vm.count("mass")) missing = "--gm or --mass";
  for (const char* name : {"radius", "r0", "t0", "n0", "species"})
    if (!vm.count(name)) missing += (missing.empty() ? "--" : ", --") + std::string(name);
  if (!missing.empty())
    throw InputError("missing " + missing +
                     " (a described body needs --gm or --mass, --radius, --r0, --t0, --n0 and --species; or give a "
                     "catalogue NAME, see --list)");
  bodies::BodyCase b;
  b.name = "described on the command line";
  b.gm = vm.count("gm") ? vm["gm"].as<double>() : constants::gravitational * quantity(vm, "mass", "mass");
  b.radius = quantity(vm, "radius", "length");
  b.r0 = quantity(vm, "r0", "length");
  b.t0 = quantity(vm, "t0", "temperature");
  b.n0 = quantity(vm, "n0", "density");
  b.species = vm["species"].as<std::string>();
  for (const char* field : bodies::body_fields) b.sources[field] = "command line";
  bodies::validate(b);
  return b;
}

int list(const std::vector<bodies::BodyCase>& catalogue, const std::string& path, bool json) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  if (!json) std::printf("%s\n  %-20s %-9s %9s %8s %10s %9s %10s  %s\n", path.c_str(), "name", "species", "R0 [km]",
                         "T0 [K]", "n0 [cm-3]", "lambda0", "Kn0", "assumed (derived)");
  for (const auto& b : catalogue) {
    const ScaledCase s = scale(b.physical());
    // Assumed numbers, and those derived from them or from quoted dimensionless numbers.
    std::string assumed, derived;
    for (const char* field : bodies::body_fields) {
      const std::string& source = b.sources.at(field);
      std::string& into = bodies::is_assumption(source) ? assumed : derived;
      if (!bodies::is_assumption(source) && !source.starts_with("derived")) continue;
      if (!into.empty()) into += ',';
      into += field;
    }
    if (json)
      j.push_back({{"name", b.name}, {"species", b.species}, {"r0", b.r0}, {"t0", b.t0}, {"n0", b.n0},
                   {"lambda0", s.lambda0}, {"kn0", s.kn0}, {"assumed", assumed}, {"derived", derived},
                   {"note", b.note}});
    else
      std::printf("  %-20s %-9s %9.5g %8.5g %10.4g %9.4g %10.4g  %s%s\n", b.name.c_str(), b.species.c_str(), b.r0 / 1e3,
                  b.t0, b.n0 / 1e6, s.lambda0, s.kn0, assumed.empty() ? "-" : assumed.c_str(),
                  derived.empty() ? "" : (" (derived: " + derived + ")").c_str());
  }
  if (json) std::cout << j.dump(2) << '\n';
  return exit_ok;
}

/// The escape rate in Phi00 units and where it came from.
struct Rate {
  double phi = 0, err = 0, stat_err = 0;
  double interp_err_lambda0 = NAN, interp_err_kn0 = NAN;  // only from the table
  double phi_jeans = NAN;  // Jeans rate at the nominal exobase / Phi00
  bool steady = true;
  std::string source;
  std::vector<std::string> warnings;
};

Rate from_table(const bodies::EscapeTable& table, const std::string& path, const ScaledCase& s, bool allow) {
  const auto [smallest, edge] = table.lambda0_range();
  const std::string where = "(lambda0, Kn0) = (" + format("%.4g", s.lambda0) + ", " + format("%.3g", s.kn0) + ")";
  if (!table.points.empty() && s.lambda0 > edge * (1 + 1e-9)) {
    if (!allow)
      throw InputError("lambda0 = " + format("%.4g", s.lambda0) + " is beyond the escape table " + path +
                       " (accepted: " + format("%g", smallest) + " <= lambda0 <= " + format("%g", edge) + "); give --allow-extrapolation for the labelled Jeans "
                       "extrapolation, or --run for a fresh DSMC run at " + where);
    const auto x = bodies::jeans_extrapolation(table, s.lambda0, s.kn0);
    Rate r;
    r.phi = x.phi;
    r.err = r.stat_err = x.err;
    r.phi_jeans = x.phi;
    r.source = "jeans-extrapolation";
    r.warnings.push_back(x.warning);
    return r;
  }
  bodies::Interpolation v;
  try {
    v = table.interpolate(s.lambda0, s.kn0);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + "; give --run for a fresh DSMC run at " + where +
                     ", or extend the table (kinescape table build)" +
                     (allow ? " (--allow-extrapolation extrapolates only beyond the largest lambda0)" : ""));
  }
  Rate r;
  r.phi = v.phi;
  r.err = v.err;
  r.stat_err = v.stat_err;
  r.interp_err_lambda0 = v.interp_err_lambda0;
  r.interp_err_kn0 = v.interp_err_kn0;
  r.phi_jeans = v.phi_jeans;
  r.steady = v.steady;
  r.source = "table-interpolation";
  if (!v.steady) r.warnings.push_back("a table point used here was NOT steady (see table show)");
  if (v.exobase_beyond_r1)
    r.warnings.push_back("a table point used here (lambda0 above the isentropic limit " +
                         format("%.3g", analytic::isentropic_lambda0_max(bodies::RegimeCriteria{}.sonic_temperature)) +
                         ") has no exobase inside its run's R1: its rate may read low (Kn0 = 0.01 against R1 = 100: R1 = 12 "
                         "by 23% at lambda0 = 2.5 and 8% at 3, R1 = 40 by 5% and 2%; paper.md, R1 check), not in the "
                         "error; `--run --r1 100` gives a fresh run in a larger domain");
  for (const auto& [name, e] : {std::pair{"lambda0", v.interp_err_lambda0}, std::pair{"Kn0", v.interp_err_kn0}})
    if (std::isnan(e))
      r.warnings.push_back(std::string("the interpolation error along ") + name +
                           " cannot be estimated (the table has no third point on that axis): not included");
  return r;
}

/// The rate of a fresh (or resumed) DSMC run; none when the run was interrupted (its checkpoint written).
std::optional<Rate> from_run(const ScaledCase& s, const po::variables_map& vm) {
  dsmc::RunConfig c;
  c.lambda0 = s.lambda0;
  c.kn0 = s.kn0;
  c.threads = vm["threads"].as<int>();
  c.target_error = vm["target-error"].as<double>();
  c.max_time = vm["max-time"].as<double>();
  c.r1 = vm["r1"].as<double>();
  dsmc::RunConfig(c).resolve();  // a bad option is one line before any output directory is made
  const std::string out = vm["out"].as<std::string>();
  std::cerr << "kinescape body: DSMC run at lambda0 = " << s.lambda0 << ", Kn0 = " << s.kn0 << " into " << out
            << " (threads " << c.threads << ", target error " << c.target_error << ")\n";
  const int status = run_from_config("kinescape body", c, out);
  if (status != exit_ok && status != exit_not_steady) return std::nullopt;
  const auto record = bodies::read_run_json(out);
  Rate r;
  r.phi = record.at("phi_over_phi00").get<double>();
  r.err = r.stat_err = record.at("phi_over_phi00_err").get<double>();
  const auto jeans = record.find("phi_jeans_over_phi00");
  if (jeans != record.end() && !jeans->is_null()) r.phi_jeans = jeans->get<double>();
  r.steady = record.at("steady").get<bool>();
  r.source = "dsmc-run";
  if (!r.steady) r.warnings.push_back("the run did NOT reach steady state: " + record.at("steady_reason").get<std::string>());
  if (const auto bias = record.value("known_bias", std::string()); !bias.empty()) r.warnings.push_back(bias);
  return r;
}

}  // namespace

int run_body(int argc, char** argv) {
  // The catalogue name is the first argument when it is not an option.
  std::vector<char*> args(argv, argv + argc);
  std::optional<std::string> name;
  if (argc > 1 && argv[1][0] != '-') {
    name = argv[1];
    args.erase(args.begin() + 1);
  }
  const dsmc::RunConfig d;
  po::options_description opts("body options");
  // clang-format off
  opts.add_options()
      ("list", "list the catalogue")
      ("catalogue", po::value<std::string>(), "catalogue INI file (default: bodies/catalogue.ini in the data directory)")
      ("table", po::value<std::string>(), "escape table file (default: escape_table/table.dat in the data directory)")
      ("allow-extrapolation", "beyond the table's largest lambda0: the labelled Jeans extrapolation")
      ("run", "a fresh DSMC run at (lambda0, Kn0) instead of the table")
      ("threads", po::value<int>()->default_value(1), "with --run: threads")
      ("target-error", po::value<double>()->default_value(d.target_error), "with --run: stop when sigma(Phi)/Phi <= E")
      ("max-time", po::value<double>()->default_value(0), "with --run: wall-clock limit in seconds (0: none)")
      ("r1", po::value<double>()->default_value(0), "with --run: outer boundary in units of R0 (0: 40, or 6 for lambda0 >= 12)")
      ("out", po::value<std::string>()->default_value("body-run"), "with --run: output directory")
      ("gm", po::value<double>(), "described body: G M [m^3 s^-2]")
      ("mass", po::value<std::string>(), "described body: mass (kg, g, M_earth)")
      ("radius", po::value<std::string>(), "described body: radius (m, km, R_earth)")
      ("r0", po::value<std::string>(), "described body: source radius R0 (m, km, R_earth)")
      ("t0", po::value<std::string>(), "described body: temperature at R0 (K)")
      ("n0", po::value<std::string>(), "described body: density at R0 (m-3, cm-3)")
      ("species", po::value<std::string>(), "described body: gas by name");
  // clang-format on
  po::variables_map vm;
  if (!parse(static_cast<int>(args.size()), args.data(), usage + std::string("\n  Species: ") + species_names(), opts, vm))
    return exit_ok;

  bool described = false;
  for (const char* option : body_options) described = described || vm.count(option);
  const bool wants_catalogue = vm.count("list") || name;
  const std::string catalogue_path =
      vm.count("catalogue") ? vm["catalogue"].as<std::string>()
      : wants_catalogue     ? data_file("bodies/catalogue.ini", "bodies catalogue", "catalogue")
                            : "";
  if (vm.count("list")) {
    if (name || described) throw InputError("--list takes no body");
    return list(bodies::read_catalogue(catalogue_path), catalogue_path, vm.count("json") > 0);
  }
  if (name && described)
    throw InputError("a catalogue body (" + *name +
                     ") takes no --gm/--mass/--radius/--r0/--t0/--n0/--species; describe a body without NAME instead");
  if (!name && !described)
    throw InputError("missing body: give a catalogue NAME (see --list) or describe one with --gm or --mass, --radius, "
                     "--r0, --t0, --n0, --species");
  const bodies::BodyCase body = name ? bodies::find_body(bodies::read_catalogue(catalogue_path), *name) : described_body(vm);
  const Species& gas = find_species(body.species);
  const PhysicalCase physical = body.physical();
  const ScaledCase s = scale(physical);

  // The table gives the regime boundaries (and the rate unless --run); --run does without one if none is found.
  std::optional<bodies::EscapeTable> table;
  std::string table_path;
  if (vm.count("table")) {
    table_path = vm["table"].as<std::string>();
    table = bodies::EscapeTable::read(table_path);
  } else {
    try {
      table_path = data_file("escape_table/table.dat", "escape table", "table");
      table = bodies::EscapeTable::read(table_path);
    } catch (const InputError&) {
      if (!vm.count("run")) throw;
      table_path.clear();
    }
  }
  std::optional<Rate> computed;
  if (vm.count("run")) {
    computed = from_run(s, vm);
    if (!computed) {
      std::cerr << "kinescape body: the run was interrupted; the same command goes on from its checkpoint\n";
      return exit_interrupted;
    }
  }
  const Rate rate = computed ? *computed : from_table(*table, table_path, s, vm.count("allow-extrapolation") > 0);

  io::Report r("kinescape body " + body.name + ": thermal escape (" + rate.source + ")");
  // Long texts are JSON keys, but notes under the printed table (which aligns on its widest value).
  const bool json = vm.count("json") > 0;
  const auto text = [&](const std::string& key, const std::string& value, const std::string& label) {
    if (json)
      r.add(key, value, label);
    else
      r.note(label + ": " + value);
  };
  r.add("body", body.name, "body");
  r.add("species", std::string(gas.name), "species");
  r.add("gm", body.gm, "m^3 s^-2", "G M of the body");
  r.add("radius", body.radius, "m", "radius of the body");
  r.add("r0", body.r0, "m", "source radius R0");
  r.add("altitude0", body.r0 - body.radius, "m", "altitude of R0");
  r.add("t0", body.t0, "K", "temperature at R0");
  r.add("n0", body.n0, "m^-3", "density at R0");
  r.add("m", physical.m, "kg", "molecular mass m");
  r.add("sigma", physical.sigma, "m^2", "cross section sigma at T0");
  r.add("lambda0", s.lambda0, "", "lambda0 = GMm/(kT0 R0)");
  r.add("kn0", s.kn0, "", "Kn0 = l0/R0");
  r.add("kn_r0", s.kn_r0, "", "Kn(R0) = l0/H0 = lambda0 Kn0");
  r.add("phi00_per_s", s.phi00, "s^-1", "Phi00 = 4 pi R0^2 n0 sqrt(kT0/(2 pi m))");

  std::string regime;
  if (table) {
    const auto b = bodies::regime_boundaries(*table, s.kn0);
    regime = bodies::to_string(bodies::classify(s.lambda0, b));
    r.add("regime", regime, "regime");
    r.add("regime_kn0", b.kn0, "", "Kn0 the regime boundaries were read at");
    r.add("lambda0_outflow_end", b.outflow_end.value_or(NAN), "", "lambda0 where Phi/Phi00 leaves its plateau");
    r.add("lambda0_jeans_like", b.jeans_like_start.value_or(NAN), "", "lambda0 above which Phi/Phi_Jeans < 2");
    r.add("lambda0_isentropic_max", b.isentropic_lambda0_max, "", "isentropic limit lambda0_max (T* = 0.62 T0)");
    text("regime_basis", "table " + table_path + ", " + b.describe(), "regime boundaries");
  } else {
    // No table: the isentropic limit and this run's own distance from Jeans.
    const double lmax = analytic::isentropic_lambda0_max(bodies::RegimeCriteria{}.sonic_temperature);
    const double ratio = rate.phi / rate.phi_jeans;
    regime = bodies::to_string(s.lambda0 <= lmax ? bodies::Regime::hydrodynamic_outflow
                               : ratio < 2       ? bodies::Regime::jeans_like
                                                 : bodies::Regime::transition);
    r.add("regime", regime, "regime");
    r.add("lambda0_isentropic_max", lmax, "", "isentropic limit lambda0_max (T* = 0.62 T0)");
    text("regime_basis", "no escape table: lambda0 against the isentropic limit, then this run's Phi/Phi_Jeans < 2",
         "regime boundaries");
  }

  r.add("source", rate.source, "source of the rate");
  r.add("phi_over_phi00", rate.phi, "", "Phi/Phi00");
  r.add("phi_over_phi00_err", rate.err, "", "its uncertainty (1 sigma, all parts)");
  r.add("phi_over_phi00_stat_err", rate.stat_err, "", "statistical part");
  if (rate.source == "table-interpolation") {
    r.add("phi_over_phi00_interp_err_lambda0", rate.interp_err_lambda0, "", "interpolation part along lambda0");
    r.add("phi_over_phi00_interp_err_kn0", rate.interp_err_kn0, "", "interpolation part along Kn0");
  }
  const double phi = rate.phi * s.phi00, err = rate.err * s.phi00;
  r.add("phi_per_s", phi, "s^-1", "escape rate Phi");
  r.add("phi_per_s_err", err, "s^-1", "its uncertainty");
  r.add("mass_loss_amu_per_s", phi * gas.molar_mass, "amu/s", "mass-loss rate");
  r.add("mass_loss_amu_per_s_err", err * gas.molar_mass, "amu/s", "its uncertainty");
  r.add("mass_loss_kg_per_s", phi * gas.mass, "kg/s", "mass-loss rate");
  r.add("mass_loss_kg_per_s_err", err * gas.mass, "kg/s", "its uncertainty");
  r.add("phi_jeans_per_s", rate.phi_jeans * s.phi00, "s^-1", "Jeans rate at the nominal exobase");
  r.add("phi_over_phi_jeans", rate.phi / rate.phi_jeans, "", "Phi / Phi_Jeans");
  if (table) text("table", table_path, "escape table");
  // Measured, not modelled (paper.md "Radial weight zones", session 19), so said beside the rate, not folded into it.
  if (rate.source == "table-interpolation" && regime == bodies::to_string(bodies::Regime::jeans_like))
    text("particle_number_bias",
         "DSMC at the default 30 molecules per n0-cell (the committed table's) can read Jeans-like escape low: -4.2 "
         "+- 1.0% at lambda0 = 10, Kn0 = 0.01 against 480 per cell (none seen at 6 and 8); not in the uncertainty above",
         "known bias");
  for (const char* field : bodies::body_fields)
    text("source_" + std::string(field), body.sources.at(field), "source of " + std::string(field));
  if (!body.note.empty()) r.note(body.note);
  if (!gas.note.empty()) r.note(std::string(gas.name) + ": " + std::string(gas.note));
  for (const auto& w : rate.warnings) {
    r.note("WARNING: " + w);
    std::cerr << "kinescape body: warning: " << w << '\n';
  }
  emit(r, vm);
  return rate.source == "dsmc-run" && !rate.steady ? exit_not_steady : exit_ok;
}

}  // namespace kinescape::cli
