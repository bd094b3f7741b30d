#pragma once
// `kinescape run` inside another command (sweep, table build, body --run), so that the caller's long runs
// checkpoint and resume exactly as `kinescape run` does: SIGINT/SIGTERM and every --checkpoint-minutes
// write DIR/checkpoint.bin, and calling again with the same request goes on from it.
#include "kinescape/dsmc/run_config.hpp"

#include <string>
#include <vector>

namespace kinescape::cli {

/// Runs `kinescape run ARGS --out DIR --progress never` in this process, unless DIR already holds it.
/// `request` identifies the run (its options, or its configuration); DIR/run-request.txt records it with the
/// engine digest. Same request and engine: DIR/run.json is reused, or DIR/checkpoint.bin resumed; otherwise
/// the run starts afresh (an old checkpoint and run.json in DIR are removed first). `who` prefixes the line
/// saying which on stderr. Returns `kinescape run`'s exit status (exit_interrupted: checkpoint written).
int run_resumable(const std::string& who, const std::string& dir, const std::vector<std::string>& args,
                  const std::string& request);

/// run_resumable for a configuration built in code: DIR/request.json holds it (`kinescape run --replay`
/// reads it) and it is the request.
int run_from_config(const std::string& who, const dsmc::RunConfig& config, const std::string& dir);

}  // namespace kinescape::cli
