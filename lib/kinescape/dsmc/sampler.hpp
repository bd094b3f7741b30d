#pragma once
// Time-averaged velocity moments per cell, and the macroscopic profile derived from them
// (DESIGN.md section 4): n, u, T_par, T_perp, T, Mach, heat flux q, number flux.
#include "kinescape/dsmc/particles.hpp"
#include "kinescape/dsmc/shell_mesh.hpp"

#include <cstdint>
#include <vector>

namespace kinescape::dsmc {

/// Raw moment sums per cell over sampled steps: 1, v_r, v_r^2, v_r^3, |v_t|^2, v_r |v_t|^2.
struct CellMoments {
  std::vector<double> s0, vr, vr2, vr3, vt2, vr_vt2;
  std::uint64_t steps = 0;

  void reset(std::uint32_t cells);
  /// Adds molecules [begin, end) of cell c (sums kept in registers, then stored once).
  void add_cell(std::uint32_t c, const Particles& p, std::uint32_t begin, std::uint32_t end) {
    double a0 = 0, a1 = 0, a2 = 0, a3 = 0, b2 = 0, ab = 0;
    for (std::uint32_t i = begin; i < end; ++i) {
      const double v = p.vr[i], t2 = p.vt1[i] * p.vt1[i] + p.vt2[i] * p.vt2[i];
      a0 += 1;
      a1 += v;
      a2 += v * v;
      a3 += v * v * v;
      b2 += t2;
      ab += v * t2;
    }
    s0[c] += a0;
    vr[c] += a1;
    vr2[c] += a2;
    vr3[c] += a3;
    vt2[c] += b2;
    vr_vt2[c] += ab;
  }
  void merge(const CellMoments& other);
};

/// Macroscopic profile, one entry per cell, in R0, n0, C0, T0, q0, Phi00.
struct Profile {
  std::vector<double> r, dr, n, u, T, T_par, T_perp, mach, q, flux, molecules;
  std::size_t size() const { return r.size(); }
};

/// Profile of moments sampled over `moments.steps` steps with `cell_weight[c]` real molecules (n0 R0^3)
/// per simulated one in cell c. Cells without molecules get n = 0 and NaN for the velocity moments.
Profile make_profile(const ShellMesh& mesh, const CellMoments& moments, const std::vector<double>& cell_weight);

}  // namespace kinescape::dsmc
