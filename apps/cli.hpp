#pragma once
// Shared plumbing of the subcommands: option parsing (command line over INI config file), output.
#include "kinescape/io/report.hpp"

#include <boost/program_options.hpp>

#include <string>

namespace kinescape::cli {

namespace po = boost::program_options;

/// Exit statuses of the CLI.
inline constexpr int exit_ok = 0;
inline constexpr int exit_bad_input = 2;
inline constexpr int exit_not_steady = 3;
inline constexpr int exit_interrupted = 4;  // checkpoint written; rerun with --resume

/// Parses a subcommand's options. Adds --help, --json and --config FILE (INI, same option names;
/// the command line wins). Unknown options and malformed config lines throw InputError.
/// Returns false when --help was printed (the caller then exits 0).
bool parse(int argc, char** argv, const std::string& usage, po::options_description& options,
           po::variables_map& vm);

/// Prints the report as a table, or as JSON when --json was given.
void emit(const io::Report& report, const po::variables_map& vm);

[[noreturn]] void throw_missing(const std::string& name);

/// A required option: throws InputError naming it when absent.
template <class T>
T required(const po::variables_map& vm, const std::string& name) {
  if (!vm.count(name)) throw_missing(name);
  return vm[name].as<T>();
}

}  // namespace kinescape::cli
