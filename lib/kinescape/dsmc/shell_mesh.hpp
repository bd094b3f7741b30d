#pragma once
// Non-uniform spherical-shell mesh on [1, r1] (R0 units). Cells are narrow (a fraction of the local
// mean free path) where the gas is collisional and widen, with bounded growth, where it is not.
#include <cstdint>
#include <functional>
#include <vector>

namespace kinescape::dsmc {

struct MeshRules {
  double lambda0 = 0;            // sets the scale height H = T r^2 / lambda0
  double kn0 = 1e-3;             // mean free path l = kn0 / n
  double r1 = 40;                // outer boundary
  double mfp_fraction = 1.0 / 3;  // cell width <= mfp_fraction * l
  double scale_height_fraction = 0.25;  // cell width <= this * H, so n(r) is resolved above the exobase
  double radius_fraction = 0.05;        // cell width <= this * r (profile resolution on a log axis)
  double max_growth = 1.1;              // neighbouring widths differ by at most this factor
};

class ShellMesh {
 public:
  ShellMesh() = default;
  explicit ShellMesh(std::vector<double> edges);

  /// Mesh following the rules for estimated density n(r) (n0) and temperature T(r) (T0).
  static ShellMesh build(const MeshRules& rules, const std::function<double(double)>& density,
                         const std::function<double(double)>& temperature);

  std::uint32_t cells() const { return static_cast<std::uint32_t>(edges_.size() - 1); }
  double lo(std::uint32_t c) const { return edges_[c]; }
  double hi(std::uint32_t c) const { return edges_[c + 1]; }
  double center(std::uint32_t c) const { return 0.5 * (edges_[c] + edges_[c + 1]); }
  double volume(std::uint32_t c) const { return volumes_[c]; }
  double r1() const { return edges_.back(); }
  const std::vector<double>& edges() const { return edges_; }

  /// Cell containing r, which must satisfy 1 <= r < r1: a look-up in uniform bins no wider than the
  /// narrowest cell, then at most one step (more only where the bin count is capped). The hinted linear
  /// search this replaces cost ~10 ns a molecule at Kn0 = 1e-3, where a molecule crosses a cell or two a
  /// step and every crossing was a mispredicted branch.
  std::uint32_t locate(double r) const {
    const auto b = std::min(static_cast<std::size_t>((r - edges_.front()) * bin_scale_), bin_cell_.size() - 1);
    std::uint32_t c = bin_cell_[b];
    c += r >= edges_[c + 1];
    while (r >= edges_[c + 1]) ++c;
    while (r < edges_[c]) --c;  // rounding at a bin's lower edge
    return c;
  }
  /// Cell containing r by bisection (no hint).
  std::uint32_t find(double r) const;

 private:
  std::vector<double> edges_;
  std::vector<double> volumes_;
  double bin_scale_ = 0;                 // bins per unit radius
  std::vector<std::uint32_t> bin_cell_;  // per bin: the cell holding its lower edge
};

}  // namespace kinescape::dsmc
