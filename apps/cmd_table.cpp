// `kinescape table`: the escape-rate table. build runs a (lambda0, Kn0) grid of DSMC cases in-process
// (resumable: finished points are reused), add imports existing run directories, show prints it.
#include "cli.hpp"
#include "commands.hpp"
#include "resumable_run.hpp"
#include "run_options.hpp"
#include "kinescape/bodies/escape_table.hpp"
#include "kinescape/error.hpp"
#include "kinescape/version.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace kinescape::cli {

namespace {

namespace fs = std::filesystem;

constexpr const char* usage =
    "Usage: kinescape table build --lambda0 L1,L2,... --kn0 K1,K2,... --dir DIR [--target-error E] [--threads N]\n"
    "                             [--max-time-per-point S] [--profile LABEL] [run options: --r1, --particles-per-cell, ...]\n"
    "       kinescape table add RUN_DIR... --dir DIR [--skip-biased]\n"
    "       kinescape table show --dir DIR [--json]\n"
    "  build runs every grid point through the DSMC engine (as `kinescape run` does) into DIR/runs/l<L>_k<K>/,\n"
    "  reusing a point whose run.json has the same configuration (threads and max-time aside) and reached its\n"
    "  target, and rewrites DIR/table.dat after each point. add imports run directories (several runs of one\n"
    "  (lambda0, Kn0) are combined by inverse-variance weighting). Hard-sphere collisional runs only.";

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

/// "0,1,2.5" -> {0, 1, 2.5}; each value checked by check.
std::vector<double> parse_list(const std::string& text, const std::string& name) {
  std::vector<double> values;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    double v = 0;
    const auto [p, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc{} || p != item.data() + item.size())
      throw InputError("--" + name + " '" + text + "': '" + item + "' is not a number (accepted: comma-separated numbers)");
    values.push_back(v);
    start = end + 1;
  }
  return values;
}

std::string table_path(const std::string& dir) { return (fs::path(dir) / "table.dat").string(); }

bodies::EscapeTable load_or_new(const std::string& dir) {
  const std::string path = table_path(dir);
  return fs::exists(path) ? bodies::EscapeTable::read(path) : bodies::EscapeTable{};
}

std::string command_line(int argc, char** argv) {
  std::string s = "kinescape table";
  for (int i = 0; i < argc; ++i) s += std::string(" ") + argv[i];
  return s;
}

void add_provenance(bodies::EscapeTable& table, const std::string& line) {
  const std::string full = "kinescape " + std::string(version) + " (git " + git_revision + "): " + line;
  if (std::ranges::find(table.provenance, full) == table.provenance.end()) table.provenance.push_back(full);
}

void create_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("--dir '" + dir + "' cannot be created: " + ec.message());
}

int build(int argc, char** argv) {
  const dsmc::RunConfig d;
  po::options_description opts("table build options");
  // clang-format off
  opts.add_options()
      ("lambda0", po::value<std::string>(), "comma-separated lambda0 values (>= 0), required")
      ("kn0", po::value<std::string>(), "comma-separated Kn0 values (> 0), required")
      ("dir", po::value<std::string>(), "table directory (runs/ and table.dat), required")
      ("target-error", po::value<double>()->default_value(d.target_error), "per point: stop when sigma(Phi)/Phi <= E")
      ("threads", po::value<int>()->default_value(1), "threads per run")
      ("max-time-per-point", po::value<double>()->default_value(0), "wall-clock limit per point in seconds (0: none)")
      ("profile", po::value<std::string>()->default_value("custom"), "label recorded in the provenance (e.g. quick, standard, paper)")
      ("r1", po::value<double>()->default_value(0), "outer boundary R1/R0 (0: 40, or 6 for lambda0 >= 12)");
  // clang-format on
  add_numerics_options(opts);
  po::variables_map vm;
  if (!parse(argc, argv, usage, opts, vm)) return exit_ok;
  const auto lambdas = parse_list(required<std::string>(vm, "lambda0"), "lambda0");
  const auto kns = parse_list(required<std::string>(vm, "kn0"), "kn0");
  const std::string dir = required<std::string>(vm, "dir");

  // Every configuration is checked before the first run starts.
  std::vector<dsmc::RunConfig> configs;
  for (double l : lambdas)
    for (double k : kns) {
      dsmc::RunConfig c;
      c.lambda0 = l;
      c.kn0 = k;
      c.r1 = vm["r1"].as<double>();
      read_numerics_options(vm, c);
      c.threads = vm["threads"].as<int>();
      c.target_error = vm["target-error"].as<double>();
      c.max_time = vm["max-time-per-point"].as<double>();
      dsmc::RunConfig checked = c;
      checked.resolve();
      configs.push_back(c);
    }
  create_dir(dir);
  bodies::EscapeTable table = load_or_new(dir);
  add_provenance(table, "profile " + vm["profile"].as<std::string>() + ": " + command_line(argc, argv));

  std::size_t done = 0, unsteady = 0;
  for (const auto& c : configs) {
    ++done;
    const std::string point_dir = (fs::path(dir) / "runs" / ("l" + format("%.10g", c.lambda0) + "_k" + format("%.10g", c.kn0))).string();
    std::printf("[%zu/%zu] lambda0 = %g, Kn0 = %g: ", done, configs.size(), c.lambda0, c.kn0);
    std::fflush(stdout);
    const auto start = std::chrono::steady_clock::now();
    std::string how = "reused";
    if (!bodies::reusable_run(point_dir, c)) {
      const int status = run_from_config("kinescape table build", c, point_dir);
      if (status == exit_interrupted)
        std::printf("interrupted: %s keeps the %zu points before this one; build again to resume it\n",
                    table_path(dir).c_str(), done - 1);
      if (status != exit_ok && status != exit_not_steady) return status;
      how = "computed";
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::vector<std::string> dirs{point_dir};
    const auto lines = bodies::add_runs(table, dirs, dir);
    table.write(table_path(dir));
    const bodies::TablePoint* p = table.find(c.lambda0, c.kn0);
    unsteady += p->steady ? 0 : 1;
    const std::string& row = lines.front();
    std::printf("%s%s: %s\n", how.c_str(), how == "computed" ? (" in " + format("%.1f", seconds) + " s").c_str() : "",
                row.substr(row.find(": ") + 2).c_str());
  }
  std::printf("%s: %zu points%s\n", table_path(dir).c_str(), table.points.size(),
              unsteady ? (" (" + std::to_string(unsteady) + " NOT steady: see their run.json)").c_str() : "");
  return exit_ok;
}

int add(int argc, char** argv) {
  // Run directories are the bare words; the rest are options (--dir and --config take a value).
  std::vector<std::string> run_dirs;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (!a.starts_with("-")) {
      run_dirs.push_back(a);
      continue;
    }
    rest.push_back(argv[i]);
    if ((a == "--dir" || a == "--config") && i + 1 < argc) rest.push_back(argv[++i]);
  }
  po::options_description opts("table add options");
  opts.add_options()("dir", po::value<std::string>(), "table directory (table.dat), required")(
      "skip-biased", po::bool_switch(), "leave out, with a line saying why, runs with a known bias (else an error)");
  po::variables_map vm;
  if (!parse(static_cast<int>(rest.size()), rest.data(), usage, opts, vm)) return exit_ok;
  const std::string dir = required<std::string>(vm, "dir");
  if (run_dirs.empty()) throw InputError("missing run directories (usage: kinescape table add RUN_DIR... --dir DIR)");
  if (vm["skip-biased"].as<bool>()) {
    std::erase_if(run_dirs, [](const std::string& d) {
      const std::string bias = bodies::known_bias_of_run(bodies::read_run_json(d));
      if (!bias.empty()) std::printf("left out %s: known bias (%s)\n", d.c_str(), bias.c_str());
      return !bias.empty();
    });
    if (run_dirs.empty()) throw InputError("no run left to add: every one has a known bias (the lines above)");
  }
  bodies::EscapeTable table = load_or_new(dir);
  for (const auto& line : bodies::add_runs(table, run_dirs, dir)) std::printf("%s\n", line.c_str());
  add_provenance(table, command_line(argc, argv));
  create_dir(dir);
  table.write(table_path(dir));
  std::printf("%s: %zu points\n", table_path(dir).c_str(), table.points.size());
  return exit_ok;
}

int show(int argc, char** argv) {
  po::options_description opts("table show options");
  opts.add_options()("dir", po::value<std::string>(), "table directory (table.dat), required");
  po::variables_map vm;
  if (!parse(argc, argv, usage, opts, vm)) return exit_ok;
  const std::string path = table_path(required<std::string>(vm, "dir"));
  const auto table = bodies::EscapeTable::read(path);
  const bodies::Grid grid = table.grid();
  const auto on_grid = [&](const bodies::TablePoint& p) {
    for (const auto& row : grid.index)
      for (std::size_t k : row)
        if (&table.points[k] == &p) return true;
    return false;
  };
  if (vm.count("json")) {
    nlohmann::ordered_json j;
    j["table"] = path;
    j["provenance"] = table.provenance;
    j["grid"] = {{"lambda0", grid.lambda0}, {"kn0", grid.kn0}};
    j["points"] = nlohmann::json::array();
    for (const auto& p : table.points)
      j["points"].push_back({{"lambda0", p.lambda0}, {"kn0", p.kn0}, {"phi_over_phi00", p.phi}, {"phi_err", p.phi_err},
                             {"energy_escape", p.energy}, {"energy_err", p.energy_err}, {"r_exo", p.r_exo},
                             {"phi_jeans_over_phi00", p.phi_jeans}, {"steady", p.steady}, {"runs", p.runs},
                             {"on_grid", on_grid(p)}, {"sources", p.sources}});
    std::cout << j.dump(2) << '\n';
    return exit_ok;
  }
  std::printf("%s: %zu points; interpolation grid %zu lambda0 x %zu Kn0", path.c_str(), table.points.size(),
              grid.lambda0.size(), grid.kn0.size());
  if (!grid.lambda0.empty())
    std::printf(" (%g <= lambda0 <= %g, %g <= Kn0 <= %g)", grid.lambda0.front(), grid.lambda0.back(), grid.kn0.front(),
                grid.kn0.back());
  std::printf("\n");
  for (const auto& line : table.provenance) std::printf("  provenance: %s\n", line.c_str());
  std::printf("  %8s %10s %12s %9s %12s %8s %12s %6s %4s %s\n", "lambda0", "Kn0", "Phi/Phi00", "rel.err", "Phi_J/Phi00",
              "r_exo", "Phi/Phi_J", "steady", "runs", "");
  for (const auto& p : table.points)
    std::printf("  %8g %10g %12.5g %9.2g %12.5g %8.4g %12.4g %6s %4d %s\n", p.lambda0, p.kn0, p.phi, p.phi_err / p.phi,
                p.phi_jeans, p.r_exo, p.phi / p.phi_jeans, p.steady ? "yes" : "NO", p.runs,
                on_grid(p) ? "" : "(off the rectangular grid: interpolated in complete cells only)");
  return exit_ok;
}

}  // namespace

int run_table(int argc, char** argv) {
  if (argc < 2) throw InputError("missing action (accepted: build, add, show)");
  const std::string action = argv[1];
  if (action == "--help" || action == "-h") {
    std::cout << usage << '\n';
    return exit_ok;
  }
  if (action == "build") return build(argc - 1, argv + 1);
  if (action == "add") return add(argc - 1, argv + 1);
  if (action == "show") return show(argc - 1, argv + 1);
  throw InputError("unknown table action '" + action + "' (accepted: build, add, show)");
}

}  // namespace kinescape::cli
