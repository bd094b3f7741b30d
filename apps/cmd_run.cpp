// `kinescape run`: one DSMC case, written to DIR/{profile.dat, vdf_r*.dat, batches.dat, run.json}.
#include "cli.hpp"
#include "commands.hpp"
#include "run_options.hpp"
#include "kinescape/dsmc/simulation.hpp"
#include "kinescape/error.hpp"
#include "kinescape/io/run_output.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace kinescape::cli {

namespace {

enum class ProgressMode { never, automatic, always };

volatile std::sig_atomic_t stop_requested = 0;
extern "C" void request_stop(int) { stop_requested = 1; }

/// Atomic checkpoint: write beside, then rename over the previous one.
void write_checkpoint(const dsmc::Simulation& sim, const std::filesystem::path& path) {
  const auto tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    sim.save(out);
    if (!out) throw InputError("cannot write checkpoint '" + tmp + "'");
  }
  std::filesystem::rename(tmp, path);
}

ProgressMode parse_progress(const std::string& s) {
  if (s == "never") return ProgressMode::never;
  if (s == "auto") return ProgressMode::automatic;
  if (s == "always") return ProgressMode::always;
  throw InputError("--progress '" + s + "' is unknown (accepted: never, auto, always)");
}

/// Progress on stderr: redrawn in place on a terminal, otherwise a plain line about every 10%.
class ProgressPrinter {
 public:
  /// auto: only on a terminal (redrawn in place); always: also into logs, a plain line about every 10%.
  explicit ProgressPrinter(ProgressMode mode)
      : tty_(isatty(2) != 0), on_(mode == ProgressMode::always || (mode == ProgressMode::automatic && tty_)) {}
  void operator()(const dsmc::ProgressInfo& p) {
    if (!on_) return;
    char line[256];
    const bool sampling = p.phase == dsmc::Phase::sampling;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (sampling && !sampling_started_) {
      sampling_started_ = true;
      sampling_start_ = elapsed;
    }
    // ETA from the sampling phase's own pace: the error falls as 1/sqrt(time).
    std::string eta;
    if (sampling && p.fraction > 0 && p.fraction < 1)
      eta = ", ETA " + fmt((elapsed - sampling_start_) * (1 - p.fraction) / p.fraction) + " s";
    std::snprintf(line, sizeof line, "%s t = %.4g R0/C0, %zu molecules, %.0f escaped, Phi/Phi00 = %.5g%s%s%s",
                  sampling ? "sampling " : "transient", p.time, p.molecules, p.escaped, p.phi,
                  sampling ? (" +- " + fmt(p.phi_err)).c_str() : "",
                  p.fraction >= 0 ? ("  [" + fmt(100 * p.fraction) + "%]").c_str() : "", eta.c_str());
    if (tty_) {
      std::fprintf(stderr, "\r\033[K%s", line);
      return;
    }
    // A line per new decile, and one a minute at least: the fraction can fall back (the error estimate is
    // noisy, the first escape restarts it) or stay unknown, and a log must still show the run alive.
    const int decile = p.fraction >= 0 ? static_cast<int>(10 * p.fraction) : -1;
    if (p.phase != last_phase_ || decile > last_decile_ || elapsed - last_line_ >= heartbeat_seconds) {
      std::fprintf(stderr, "%s\n", line);
      last_decile_ = decile;
      last_phase_ = p.phase;
      last_line_ = elapsed;
    }
  }
  ~ProgressPrinter() {
    if (on_ && tty_) std::fputc('\n', stderr);
  }

 private:
  static std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2g", v);
    return b;
  }
  bool tty_, on_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  bool sampling_started_ = false;
  double sampling_start_ = 0;
  static constexpr double heartbeat_seconds = 60;
  int last_decile_ = -1;
  double last_line_ = 0;
  dsmc::Phase last_phase_ = dsmc::Phase::done;
};

}  // namespace

int run_run(int argc, char** argv) {
  dsmc::RunConfig d;
  po::options_description opts("run options");
  opts.add_options()
      ("lambda0", po::value<double>(), "Jeans parameter at R0 (>= 0), required")
      ("kn0", po::value<double>(), "Knudsen number l0/R0 (> 0), required")
      ("r1", po::value<double>()->default_value(0), "outer boundary R1/R0 (0: 40, or 6 for lambda0 >= 12)")
      ("collisions", po::value<std::string>()->default_value("on"), "on | off (free molecular flow)")
      ("model", po::value<std::string>()->default_value("hs"), "collision model: hs | vhs | vss")
      ("omega", po::value<double>()->default_value(0.5), "VHS/VSS viscosity exponent [0.5, 1]")
      ("alpha", po::value<double>()->default_value(1.0), "VSS scattering exponent [1, 2]")
      ("threads", po::value<int>()->default_value(1), "threads (results reproducible per seed and thread count)")
      ("out", po::value<std::string>()->default_value("out"), "output directory")
      ("target-error", po::value<double>()->default_value(d.target_error), "stop when sigma(Phi)/Phi <= E")
      ("max-time", po::value<double>()->default_value(0), "wall-clock limit in seconds (0: none)")
      ("vdf-radius", po::value<std::vector<double>>()->composing(), "radius (R0) for a v_par histogram; repeatable")
      ("progress", po::value<std::string>()->default_value("auto"), "never | auto | always")
      ("checkpoint-minutes", po::value<double>()->default_value(10), "checkpoint every N wall minutes (and on SIGINT/SIGTERM)")
      ("resume", "continue from DIR/checkpoint.bin (same options as the interrupted run)")
      ("replay", po::value<std::string>(), "take the whole configuration from a previous run.json");
  add_numerics_options(opts);
  po::variables_map vm;
  if (!parse(argc, argv,
             "Usage: kinescape run --lambda0 L --kn0 K [--r1 R] [--collisions on|off] [--model hs|vhs|vss]\n"
             "       [--seed N] [--threads N] [--out DIR] [--target-error E] [--max-time S] ...",
             opts, vm))
    return exit_ok;
  dsmc::RunConfig c;
  if (vm.count("replay")) {
    for (const auto& [name, value] : vm)
      if (!value.defaulted() && name != "replay" && name != "out" && name != "progress" && name != "json" &&
          name != "checkpoint-minutes" && name != "resume" && name != "config")
        throw InputError("--" + name + " cannot be combined with --replay (the configuration comes from the file)");
    const auto path = vm["replay"].as<std::string>();
    std::ifstream in(path);
    if (!in) throw InputError("--replay file '" + path + "' cannot be read");
    try {
      c = dsmc::RunConfig::from_json(nlohmann::json::parse(in).at("config"));
    } catch (const nlohmann::json::exception& e) {
      throw InputError("--replay file '" + path + "' is not a kinescape run.json: " + e.what());
    }
  } else {
    c.lambda0 = required<double>(vm, "lambda0");
    c.kn0 = required<double>(vm, "kn0");
    c.r1 = vm["r1"].as<double>();
    const auto coll = vm["collisions"].as<std::string>();
    if (coll != "on" && coll != "off") throw InputError("--collisions '" + coll + "' is unknown (accepted: on, off)");
    c.collisions = coll == "on";
    c.model = dsmc::parse_collision_model(vm["model"].as<std::string>());
    c.omega = vm["omega"].as<double>();
    c.alpha = vm["alpha"].as<double>();
    read_numerics_options(vm, c);
    c.threads = vm["threads"].as<int>();
    c.target_error = vm["target-error"].as<double>();
    c.max_time = vm["max-time"].as<double>();
    if (vm.count("vdf-radius")) c.vdf_radii = vm["vdf-radius"].as<std::vector<double>>();
  }
  const double checkpoint_minutes = vm["checkpoint-minutes"].as<double>();
  require_positive("checkpoint-minutes", checkpoint_minutes);
  const ProgressMode mode = parse_progress(vm["progress"].as<std::string>());
  const std::string out = vm["out"].as<std::string>();

  dsmc::Simulation sim(c);
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError("--out '" + out + "' cannot be created: " + ec.message());
  const fs::path checkpoint = fs::path(out) / "checkpoint.bin";
  if (vm.count("resume")) {
    std::ifstream in(checkpoint, std::ios::binary);
    if (!in) throw InputError("--resume: no checkpoint at '" + checkpoint.string() + "'");
    sim.load(in);
    std::cerr << "kinescape run: resumed from " << checkpoint.string() << '\n';
  }
  const auto& rc = sim.config();
  std::cerr << "kinescape run: lambda0 = " << rc.lambda0 << ", Kn0 = " << rc.kn0 << ", R1 = " << rc.r1
            << ", model = " << dsmc::to_string(rc.model) << ", collisions = " << (rc.collisions ? "on" : "off")
            << ", seed = " << rc.seed << ", threads = " << rc.threads << ", cells = " << sim.mesh().cells() << '\n';
  if (const auto bias = rc.known_bias(); !bias.empty()) std::cerr << "kinescape run: warning: " << bias << '\n';
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  using clock = std::chrono::steady_clock;
  auto last_checkpoint = clock::now();
  dsmc::RunSummary s;
  {
    ProgressPrinter printer(mode);
    dsmc::RunHooks hooks;
    hooks.progress = [&](const dsmc::ProgressInfo& p) { printer(p); };
    hooks.interrupt = [&] {
      if (stop_requested) return true;
      if (clock::now() - last_checkpoint > std::chrono::duration<double>(60 * checkpoint_minutes)) {
        write_checkpoint(sim, checkpoint);
        last_checkpoint = clock::now();
      }
      return false;
    };
    s = sim.run(hooks);
  }
  if (sim.interrupted()) {
    write_checkpoint(sim, checkpoint);
    std::cerr << "kinescape run: interrupted; state saved to " << checkpoint.string()
              << " (continue with the same command and --resume)\n";
    return exit_interrupted;
  }
  io::write_run_outputs(out, sim, s);
  if (std::isfinite(s.dt_collision_time))
    std::fprintf(stderr, "kinescape run: dt = %.4g R0/C0 = %.3g of the shortest sampled collision time %.4g%s\n", s.dt,
                 s.dt / s.dt_collision_time, s.dt_collision_time,
                 s.dt < 0.999 * rc.step_factor * s.dt_collision_time ? " (limited by the first cell's crossing time)" : "");
  else
    std::fprintf(stderr, "kinescape run: dt = %.4g R0/C0 (collisionless: a thermal molecule crosses the first cell in "
                 "about 1/step-factor steps)\n", s.dt);
  if (s.step_levels_used > 1)
    std::fprintf(stderr, "kinescape run: cell-local steps: %d levels, up to %.4g R0/C0 (weight x %.0f) where the collision "
                 "time allows\n", s.step_levels_used, s.dt_max, s.dt_max / s.dt);
  if (s.weight_zones_used > 1)
    std::fprintf(stderr, "kinescape run: weight zones: molecules from r = %.4g R0 on weigh 1/%d (splitting on the way up, "
                 "roulette on the way down)\n", s.weight_zone_radius, s.weight_zones_used);
  else if (rc.weight_zones > 1)
    std::fprintf(stderr, "kinescape run: weight zones asked for, but no sampled cell below R1 had l >= %.3g H: one weight\n",
                 rc.weight_zone_depth);
  if (s.estimator == "probes")
    std::fprintf(stderr, "kinescape run: escape probes from r = %.4g R0 (l = %.3g H): %.0f crossings x %d probes, %.0f "
                 "probe escapes, %.3g probe steps; real escapes give Phi/Phi00 = %.6g +- %.2g (probes - real = %.3g +- %.2g)\n",
                 s.probe_radius, rc.probe_depth, s.probes.launches, rc.escape_probes, s.probes.escapes, s.probes.steps,
                 s.phi_direct, s.phi_direct_err, s.probe_difference, s.probe_difference_err);
  else if (!s.probe_note.empty())
    std::fprintf(stderr, "kinescape run: %s\n", s.probe_note.c_str());
  std::fprintf(stderr,
               "kinescape run: %zu cells; weight %.4g n0 R0^3 per simulated molecule (at the shortest step)\n"
               "kinescape run: %s\n"
               "kinescape run: Phi/Phi00 = %.6g +- %.2g (%.0f batches, lag-1 autocorrelation %.2f); wall %.1f s; "
               "%.3g particle-steps (%.1f ns each)\n",
               s.cells, s.weight, s.steady_reason.c_str(), s.phi, s.phi_err, s.batches, s.batch_autocorrelation,
               s.wall_seconds, s.particle_steps, 1e9 * s.wall_seconds / std::max(1.0, s.particle_steps));
  if (sim.team().timed()) {
    double phases = 0;
    for (const auto& [name, times] : sim.team().phase_times()) {
      std::fprintf(stderr, "kinescape run: phase %-28s %9llu runs, wall %8.3f s, busy per thread", name.c_str(),
                   static_cast<unsigned long long>(times.runs), times.wall);
      for (double b : times.busy) std::fprintf(stderr, " %.3f", b);
      std::fprintf(stderr, " s");
      if (*std::max_element(times.waited.begin(), times.waited.end()) > 0) {
        std::fprintf(stderr, ", at barriers");
        for (double w : times.waited) std::fprintf(stderr, " %.3f", w);
        std::fprintf(stderr, " s");
      }
      std::fprintf(stderr, "\n");
      phases += times.wall;
    }
    std::fprintf(stderr, "kinescape run: steps %.3f s, of which outside the phases (one thread) %.3f s\n",
                 sim.step_seconds(), sim.step_seconds() - phases);
  }
  fs::remove(checkpoint);
  if (vm.count("json"))
    std::cout << io::run_record(sim, s).dump(2) << '\n';
  else
    std::cout << out << "/run.json\n";
  return s.steady ? exit_ok : exit_not_steady;
}

}  // namespace kinescape::cli
