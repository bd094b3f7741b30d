// `kinescape sweep`: the cases of a figure profile (or the escape table's), and independent replicas of
// each, run in this process or split over MPI ranks, then merged: DIR/<case>[.k]/ as `kinescape run`
// writes them, and DIR/sweep.json + DIR/sweep.dat with each case's replicas and their combination.
//
// Under an MPI launcher (mpirun, srun) task i of the flattened (case, replica) list runs on rank
// i mod size; a task's result depends only on its options, seed and threads, so the merged output is the
// same bytes for any number of ranks (the run directories must be on a file system rank 0 can read).
// Interrupted sweeps continue where they stopped: finished replicas are reused, checkpointed ones resumed.
#include "cli.hpp"
#include "commands.hpp"
#include "resumable_run.hpp"
#include "kinescape/error.hpp"
#include "kinescape/io/replicas.hpp"
#include "kinescape/io/sweep_cases.hpp"
#include "kinescape/version.hpp"

#include <nlohmann/json.hpp>

#ifdef KINESCAPE_HAVE_MPI
#include <mpi.h>
#endif

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace kinescape::cli {

namespace {

namespace fs = std::filesystem;

struct Task {
  const io::SweepCase* sweep_case;
  int replica;       // 1-based
  std::string dir;   // run directory
  std::string args;  // complete `kinescape run` options (without --out / --progress / --resume)
};

/// MPI rank and size: (0, 1) unless this process was started by an MPI launcher.
class Ranks {
 public:
  Ranks() {
#ifdef KINESCAPE_HAVE_MPI
    // Only under a launcher: a singleton MPI_Init would refuse root and slow every plain invocation.
    if (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK")) {
      MPI_Init(nullptr, nullptr);
      MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
      MPI_Comm_size(MPI_COMM_WORLD, &size_);
      mpi_ = true;
    }
#endif
  }
  ~Ranks() {
#ifdef KINESCAPE_HAVE_MPI
    if (mpi_) MPI_Finalize();
#endif
  }
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Every rank's status; the worst (largest) wins, so all ranks agree on whether to merge.
  int agree(int status) const {
#ifdef KINESCAPE_HAVE_MPI
    if (mpi_) {
      int worst = status;
      MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
      return worst;
    }
#endif
    return status;
  }

 private:
  int rank_ = 0, size_ = 1;
  bool mpi_ = false;
};

/// Runs (or reuses, or resumes) one task; returns the `kinescape run` exit status.
int run_task(const Task& t) {
  std::vector<std::string> args;
  std::istringstream in(t.args);
  for (std::string w; in >> w;) args.push_back(w);
  return run_resumable("kinescape sweep", t.dir, args, t.args);
}

nlohmann::json merge(const std::vector<io::SweepCase>& cases, const std::vector<Task>& tasks, const std::string& profile) {
  nlohmann::json out;
  out["profile"] = profile;
  out["engine_digest"] = engine_digest;
  out["rule"] = "mean of the replicas; error the larger of their scatter/sqrt(N) and the mean single-run error/sqrt(N)";
  for (const auto& c : cases) {
    nlohmann::json entry{{"name", c.name}, {"replicas", nlohmann::json::array()}};
    std::vector<double> phi, phi_err, energy, energy_err;
    bool steady = true;
    for (const auto& t : tasks) {
      if (t.sweep_case != &c) continue;
      std::ifstream in(fs::path(t.dir) / "run.json");
      if (!in) throw InputError("sweep: " + t.dir + "/run.json is missing (the replica did not finish)");
      const auto run = nlohmann::json::parse(in);
      phi.push_back(run.at("phi_over_phi00"));
      phi_err.push_back(run.at("phi_over_phi00_err"));
      energy.push_back(run.at("energy_escape"));
      energy_err.push_back(run.at("energy_escape_err"));
      steady = steady && run.at("steady").get<bool>();
      entry["replicas"].push_back({{"dir", t.dir},
                                   {"seed", run.at("config").at("seed")},
                                   {"steady", run.at("steady")},
                                   {"phi_over_phi00", phi.back()},
                                   {"phi_over_phi00_err", phi_err.back()}});
    }
    const auto p = io::combine_replicas(phi, phi_err), e = io::combine_replicas(energy, energy_err);
    entry["args"] = c.args;
    entry["steady"] = steady;
    entry["phi_over_phi00"] = p.mean;
    entry["phi_over_phi00_err"] = p.err;
    entry["phi_scatter_err"] = p.scatter_err;
    entry["phi_single_err"] = p.single_err;
    entry["energy_escape"] = e.mean;
    entry["energy_escape_err"] = e.err;
    out["cases"].push_back(entry);
  }
  return out;
}

void write_table(const nlohmann::json& merged, const fs::path& path) {
  std::ofstream out(path);
  out << "# kinescape sweep of " << merged["profile"].get<std::string>() << " (engine " << engine_digest << ")\n"
      << "# " << merged["rule"].get<std::string>() << "\n"
      << "# case replicas phi_Phi00 phi_err scatter_err single_err energy_escape energy_err steady\n";
  for (const auto& c : merged["cases"]) {
    char line[512];
    std::snprintf(line, sizeof line, "%s %zu %.10g %.4g %.4g %.4g %.10g %.4g %d\n", c["name"].get<std::string>().c_str(),
                  c["replicas"].size(), c["phi_over_phi00"].get<double>(), c["phi_over_phi00_err"].get<double>(),
                  c["phi_scatter_err"].get<double>(), c["phi_single_err"].get<double>(), c["energy_escape"].get<double>(),
                  c["energy_escape_err"].get<double>(), c["steady"].get<bool>() ? 1 : 0);
    out << line;
  }
}

}  // namespace

int run_sweep(int argc, char** argv) {
  po::options_description opts("sweep options");
  opts.add_options()
      ("profile", po::value<std::string>(), "case list: a figure profile, figures/figN/profiles/<profile>.ini (required)")
      ("out", po::value<std::string>()->default_value("sweep"), "output directory (one run directory per replica)")
      ("replicas", po::value<int>()->default_value(0), "independent runs per case, seeds 1..N (0: as the profile says)")
      ("threads", po::value<int>()->default_value(1), "threads per run, where the case does not set them")
      ("only", po::value<std::vector<std::string>>()->composing(), "run only this case (repeatable)")
      ("task", po::value<int>(), "run only task I (0-based, as --list numbers them) and merge nothing: one job-array element")
      ("list", "print the tasks and their ranks, run nothing");
  po::variables_map vm;
  if (!parse(argc, argv,
             "Usage: kinescape sweep --profile FILE [--out DIR] [--replicas N] [--threads T] [--only CASE]...\n"
             "       mpirun -np P kinescape sweep ...   (tasks split over the ranks)\n"
             "       kinescape sweep ... --task I        (one task, no merge: a job-array element)",
             opts, vm))
    return exit_ok;
  const std::string profile = required<std::string>(vm, "profile");
  const int replicas = vm["replicas"].as<int>(), threads = vm["threads"].as<int>();
  if (replicas < 0 || replicas > 10000)
    throw InputError("replicas = " + std::to_string(replicas) + " is out of range (accepted: 0 to 10000)");
  if (threads < 1 || threads > 256) throw InputError("threads = " + std::to_string(threads) + " is out of range (accepted: 1 to 256)");
  std::vector<io::SweepCase> cases = io::read_sweep_cases(profile);
  if (vm.count("only")) {
    std::vector<io::SweepCase> chosen;
    for (const auto& name : vm["only"].as<std::vector<std::string>>()) {
      const auto it = std::find_if(cases.begin(), cases.end(), [&](const io::SweepCase& c) { return c.name == name; });
      if (it == cases.end()) throw InputError("--only '" + name + "': no such case in " + profile);
      chosen.push_back(*it);
    }
    cases = chosen;
  }
  const std::string out = vm["out"].as<std::string>();
  std::vector<Task> tasks;
  for (auto& c : cases) {
    if (replicas > 0) c.replicas = replicas;
    const bool own_seed = (" " + c.args + " ").find(" --seed ") != std::string::npos;
    if (c.replicas > 1 && own_seed) throw InputError("sweep: case " + c.name + " sets --seed and has replicas (they use seeds 1..N)");
    std::string args = c.args;
    if ((" " + args + " ").find(" --threads ") == std::string::npos) args += " --threads " + std::to_string(threads);
    for (int k = 1; k <= c.replicas; ++k)
      tasks.push_back({&c, k, (fs::path(out) / io::replica_name(c, k)).string(),
                       args + (own_seed ? "" : " --seed " + std::to_string(k))});
  }
  const Ranks ranks;
  if (vm.count("list")) {
    if (ranks.rank() == 0)
      for (std::size_t i = 0; i < tasks.size(); ++i)
        std::cout << "task " << i << " rank " << i % static_cast<std::size_t>(ranks.size()) << ": " << tasks[i].dir << ": "
                  << tasks[i].args << '\n';
    return exit_ok;
  }
  if (vm.count("task")) {
    const int task = vm["task"].as<int>();
    if (task < 0 || static_cast<std::size_t>(task) >= tasks.size())
      throw InputError("task = " + std::to_string(task) + " is out of range (accepted: 0 to " +
                       std::to_string(tasks.size() - 1) + ")");
    return run_task(tasks[static_cast<std::size_t>(task)]);
  }
  int status = exit_ok;
  for (std::size_t i = static_cast<std::size_t>(ranks.rank()); i < tasks.size(); i += static_cast<std::size_t>(ranks.size())) {
    const int s = run_task(tasks[i]);
    if (s == exit_interrupted || s == exit_bad_input) {
      status = s;
      break;
    }
    if (s == exit_not_steady) status = exit_not_steady;
  }
  status = ranks.agree(status);
  if (status == exit_interrupted || status == exit_bad_input) return status;
  if (ranks.rank() == 0) {
    const nlohmann::json merged = merge(cases, tasks, profile);
    std::ofstream(fs::path(out) / "sweep.json") << merged.dump(2) << '\n';
    write_table(merged, fs::path(out) / "sweep.dat");
    std::cout << (fs::path(out) / "sweep.json").string() << '\n';
  }
  return status;
}

}  // namespace kinescape::cli
