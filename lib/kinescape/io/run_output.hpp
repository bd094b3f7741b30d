#pragma once
// The files of one DSMC run, machine-read by the figures and the checks (names are an interface):
// DIR/profile.dat, DIR/vdf_r<R>.dat, DIR/batches.dat, DIR/run.json.
#include "kinescape/dsmc/simulation.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace kinescape::io {

/// run.json content: results, derived exobase and Jeans rates, the effective configuration, provenance.
nlohmann::ordered_json run_record(const dsmc::Simulation& sim, const dsmc::RunSummary& summary);

/// Writes profile.dat, the histograms, the batch series and run.json into dir (created if needed).
void write_run_outputs(const std::string& dir, const dsmc::Simulation& sim, const dsmc::RunSummary& summary);

}  // namespace kinescape::io
