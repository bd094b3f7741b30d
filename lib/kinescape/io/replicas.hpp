#pragma once
// Independent replicas of one measured value (different seeds) combined into one, by the project's one
// rule (the figure checks and `kinescape sweep` both use it): their mean, with the larger of the
// replicas' scatter / sqrt(N) and the mean single-run error / sqrt(N). The scatter catches what single-run
// errors miss (correlations across cells and batches); the single-run errors guard against a small N
// whose values happen to agree.
#include <cstddef>
#include <vector>

namespace kinescape::io {

struct ReplicaMean {
  double mean = 0, err = 0;
  double scatter_err = 0;  // scatter / sqrt(N) (0 for N = 1)
  double single_err = 0;   // mean single-run error / sqrt(N)
  std::size_t count = 0;
};

/// values[k] +- errors[k] of N >= 1 replicas (the same length).
ReplicaMean combine_replicas(const std::vector<double>& values, const std::vector<double>& errors);

}  // namespace kinescape::io
