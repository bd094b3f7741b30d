#pragma once
// The cases of a figure profile (figures/figN/profiles/<profile>.ini), expanded as scripts/figure does:
// [sweep NAME] (values = V1 V2 ..., run = options with {} for the value, run.<V> = options for one value)
// gives cases NAME@V; [case NAME] (run = options) gives NAME; `replicas = N` in either gives N independent
// runs NAME.1 .. NAME.N with seeds 1 .. N. `kinescape sweep` runs them; its outputs follow the figures'.
#include <string>
#include <vector>

namespace kinescape::io {

struct SweepCase {
  std::string name;  // NAME@V or NAME
  std::string args;  // `kinescape run` options
  int replicas = 1;
};

/// Reads and expands a profile (InputError, one line naming file:line, on a malformed file).
std::vector<SweepCase> read_sweep_cases(const std::string& path);

/// The run directory of replica k (1-based) of a case: NAME for a single run, NAME.k for replicas.
std::string replica_name(const SweepCase& c, int k);

}  // namespace kinescape::io
