#include "kinescape/dsmc/shell_mesh.hpp"

#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kinescape::dsmc {

ShellMesh::ShellMesh(std::vector<double> edges) : edges_(std::move(edges)) {
  if (edges_.size() < 2) throw InputError("a shell mesh needs at least one cell");
  for (std::size_t i = 1; i < edges_.size(); ++i)
    if (!(edges_[i] > edges_[i - 1])) throw InputError("shell mesh edges must increase strictly");
  volumes_.resize(edges_.size() - 1);
  for (std::size_t i = 0; i + 1 < edges_.size(); ++i)
    volumes_[i] = 4.0 / 3.0 * constants::pi * (std::pow(edges_[i + 1], 3) - std::pow(edges_[i], 3));
  double narrowest = INFINITY;
  for (std::size_t i = 0; i + 1 < edges_.size(); ++i) narrowest = std::min(narrowest, edges_[i + 1] - edges_[i]);
  // Capped at 4 Mi bins (16 MiB; molecules are visited in radial order, so the look-ups stream).
  const double span = edges_.back() - edges_.front();
  const auto bins = static_cast<std::size_t>(std::min(std::ceil(span / narrowest), 4194304.0));
  bin_scale_ = static_cast<double>(bins) / span;
  bin_cell_.resize(bins);
  std::uint32_t c = 0;
  for (std::size_t b = 0; b < bins; ++b) {
    const double r = edges_.front() + static_cast<double>(b) / bin_scale_;
    while (c + 1 < cells() && r >= edges_[c + 1]) ++c;
    bin_cell_[b] = c;
  }
}

std::uint32_t ShellMesh::find(double r) const {
  const auto it = std::upper_bound(edges_.begin(), edges_.end(), r);
  const auto c = static_cast<std::int64_t>(it - edges_.begin()) - 1;
  return static_cast<std::uint32_t>(std::clamp<std::int64_t>(c, 0, cells() - 1));
}

ShellMesh ShellMesh::build(const MeshRules& rules, const std::function<double(double)>& density,
                           const std::function<double(double)>& temperature) {
  require_at_least("r1", rules.r1, 1.0, true);
  require_positive("kn0", rules.kn0);
  require_positive("cell mean-free-path fraction", rules.mfp_fraction);
  std::vector<double> edges{1.0};
  double r = 1.0;
  double previous = std::numeric_limits<double>::infinity();
  while (r < rules.r1) {
    const double n = std::max(density(r), 1e-300);
    double width = rules.mfp_fraction * rules.kn0 / n;
    width = std::min(width, rules.radius_fraction * r);
    if (rules.lambda0 > 0) width = std::min(width, rules.scale_height_fraction * temperature(r) * r * r / rules.lambda0);
    width = std::min(width, rules.max_growth * previous);
    previous = width;
    r += width;
    // The last cell absorbs a remainder smaller than half a width instead of leaving a sliver.
    if (rules.r1 - r < 0.5 * width) r = rules.r1;
    edges.push_back(r);
  }
  edges.back() = rules.r1;
  return ShellMesh(std::move(edges));
}

}  // namespace kinescape::dsmc
