#include "kinescape/io/replicas.hpp"

#include "kinescape/error.hpp"

#include <algorithm>
#include <cmath>

namespace kinescape::io {

ReplicaMean combine_replicas(const std::vector<double>& values, const std::vector<double>& errors) {
  if (values.empty() || values.size() != errors.size())
    throw InputError("combine_replicas: " + std::to_string(values.size()) + " values and " +
                     std::to_string(errors.size()) + " errors (accepted: the same number, at least one)");
  ReplicaMean m;
  m.count = values.size();
  const auto n = static_cast<double>(m.count);
  double single = 0;
  for (std::size_t k = 0; k < m.count; ++k) {
    m.mean += values[k] / n;
    single += errors[k] / n;
  }
  double scatter = 0;
  for (double v : values) scatter += m.count > 1 ? (v - m.mean) * (v - m.mean) / (n - 1) : 0.0;
  m.scatter_err = std::sqrt(scatter / n);
  m.single_err = single / std::sqrt(n);
  m.err = std::max(m.scatter_err, m.single_err);
  return m;
}

}  // namespace kinescape::io
