#include "resumable_run.hpp"

#include "cli.hpp"
#include "commands.hpp"
#include "kinescape/version.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace kinescape::cli {

namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

int run_resumable(const std::string& who, const std::string& dir, const std::vector<std::string>& args,
                  const std::string& request) {
  const fs::path out(dir), stamp = out / "run-request.txt";
  const std::string want = request + "\nengine " + engine_digest + "\n";
  const bool same = fs::exists(stamp) && read_text(stamp) == want;
  if (same && fs::exists(out / "run.json")) {
    std::cerr << who << ": " << dir << ": reused (same request and engine)\n";
    return exit_ok;
  }
  std::vector<std::string> words{"run"};
  words.insert(words.end(), args.begin(), args.end());
  words.insert(words.end(), {"--out", dir, "--progress", "never"});
  if (same && fs::exists(out / "checkpoint.bin")) {
    words.push_back("--resume");
    std::cerr << who << ": " << dir << ": resumed from its checkpoint\n";
  } else {
    std::cerr << who << ": " << dir << ": computed (" << (fs::exists(stamp) ? "request or engine changed" : "new") << ")\n";
    fs::create_directories(out);
    fs::remove(out / "checkpoint.bin");
    fs::remove(out / "run.json");
    std::ofstream(stamp) << want;
  }
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  std::ostringstream quiet;  // `run` names its run.json on stdout; the caller reports its own outputs
  // Restored however run_run ends: a bad configuration throws, and std::cout must not outlive `quiet`'s buffer.
  struct Restore {
    std::streambuf* saved;
    ~Restore() { std::cout.rdbuf(saved); }
  } restore{std::cout.rdbuf(quiet.rdbuf())};
  return run_run(static_cast<int>(words.size()), argv.data());
}

int run_from_config(const std::string& who, const dsmc::RunConfig& config, const std::string& dir) {
  const nlohmann::json request{{"config", config.to_json()}};
  const fs::path file = fs::path(dir) / "request.json";
  fs::create_directories(dir);
  std::ofstream(file) << request.dump(2) << '\n';
  return run_resumable(who, dir, {"--replay", file.string()}, request.dump());
}

}  // namespace kinescape::cli
