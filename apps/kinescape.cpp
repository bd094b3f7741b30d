// kinescape: the command-line front end. Thin: each subcommand parses options and calls the library.
#include "cli.hpp"
#include "commands.hpp"
#include "kinescape/error.hpp"
#include "kinescape/version.hpp"

#include <cstring>
#include <iostream>
#include <span>

namespace {

struct Subcommand {
  const char* name;
  const char* summary;
  int (*run)(int, char**);
};

constexpr Subcommand subcommands[] = {
    {"demo", "a short tour: scaling, Jeans, isentropic outflow and a small DSMC run",
     kinescape::cli::run_demo},
    {"scale", "physical set-up <-> (lambda0, Kn0): body mass, n0, SI units", kinescape::cli::run_scale},
    {"jeans", "Jeans and modified-Jeans escape flux and rate", kinescape::cli::run_jeans},
    {"run", "one DSMC case: profiles, v_par histograms and the escape rate with its error",
     kinescape::cli::run_run},
    {"profile", "analytic profile tables: collisionless flow, Fourier heat flux of a DSMC T(r)",
     kinescape::cli::run_profile},
    {"check", "judge published claims (validation/claims/*.ini) against run outputs", kinescape::cli::run_check},
    {"body", "escape rate of a catalogued or described body, from the escape table or a fresh run",
     kinescape::cli::run_body},
    {"table", "escape-rate table on a (lambda0, Kn0) grid: build, add runs, show", kinescape::cli::run_table},
    {"sweep", "a profile's cases and replicas, serially or over MPI ranks, merged with combined errors",
     kinescape::cli::run_sweep},
};

void print_usage(std::ostream& os) {
  os << "kinescape " << kinescape::version << " — kinetic (DSMC) thermal atmospheric escape\n\n"
     << "Usage: kinescape <subcommand> [options]   (kinescape <subcommand> --help for its options)\n\n"
     << "Subcommands:\n";
  for (const auto& s : subcommands) os << "  " << s.name << std::string(10 - std::strlen(s.name), ' ') << s.summary << '\n';
}

std::string accepted_names() {
  std::string names;
  for (const auto& s : subcommands) names += (names.empty() ? "" : ", ") + std::string(s.name);
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = kinescape::cli;
  try {
    if (argc < 2) throw kinescape::InputError("no subcommand given (accepted: " + accepted_names() + ")");
    const std::string name = argv[1];
    if (name == "--help" || name == "-h") {
      print_usage(std::cout);
      return cli::exit_ok;
    }
    if (name == "--version") {
      std::cout << "kinescape " << kinescape::version << " (" << kinescape::git_revision << ", engine "
                << kinescape::engine_digest << ")\n";
      return cli::exit_ok;
    }
    for (const auto& s : std::span(subcommands))
      if (name == s.name) return s.run(argc - 1, argv + 1);
    throw kinescape::InputError("unknown subcommand '" + name + "' (accepted: " + accepted_names() + ")");
  } catch (const kinescape::InputError& e) {
    std::cerr << "kinescape: error: " << e.what() << '\n';
    return cli::exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "kinescape: internal error: " << e.what() << '\n';
    return 1;
  }
}
