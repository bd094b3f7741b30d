#pragma once
// The quantities a claim can measure from run outputs (run.json, profile.dat, vdf_r<R>.dat of a run
// directory), each a value with its standard error and a note on where and how it was measured.
// Profile values come from local quadratic fits over a window of cells (io/measurements.hpp).
#include "kinescape/error.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace kinescape::io {

/// A measured value with its standard error and a note on where and how it was measured.
struct Measured {
  double value = 0, err = 0;
  std::string detail;
  double r = 0;  ///< radius (R0) the value belongs to; 0 for a value of the whole run
};

/// A case without run output (its run.json absent): the claim is not run, which is not a measured failure.
class MissingRun : public InputError {
 public:
  using InputError::InputError;
};

/// A measurement the checker knows, with the parameters it takes.
struct QuantityInfo {
  std::string_view name;
  std::vector<std::string_view> required, optional;
  std::string_view description;
};
/// Every measurable quantity.
const std::vector<QuantityInfo>& quantities();

/// Measures `quantity` (one of quantities()) from one run directory with the claim's parameters; a
/// parameter `other_case` names a sibling directory of run_dir. id names the claim in messages.
/// Throws MissingRun when a case has no run output, InputError when the data do not allow the measurement.
Measured measure_run(const std::string& id, const std::string& quantity,
                     const std::map<std::string, std::string>& parameters, const std::filesystem::path& run_dir);

}  // namespace kinescape::io
