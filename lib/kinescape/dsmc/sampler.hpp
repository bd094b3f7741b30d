#pragma once
// Time-averaged velocity moments per cell, and the macroscopic profile derived from them
// (DESIGN.md section 4): n, u, T_par, T_perp, T, Mach, heat flux q, number flux.
#include "kinescape/dsmc/shell_mesh.hpp"

#include <cstdint>
#include <vector>

namespace kinescape::dsmc {

/// Raw moment sums per cell over sampled steps: 1, v_r, v_r^2, v_r^3, |v_t|^2, v_r |v_t|^2.
struct CellMoments {
  std::vector<double> s0, vr, vr2, vr3, vt2, vr_vt2;
  std::uint64_t steps = 0;

  void reset(std::uint32_t cells);
  void add(std::uint32_t c, double v_r, double v_t2) {
    s0[c] += 1;
    vr[c] += v_r;
    vr2[c] += v_r * v_r;
    vr3[c] += v_r * v_r * v_r;
    vt2[c] += v_t2;
    vr_vt2[c] += v_r * v_t2;
  }
  void merge(const CellMoments& other);
};

/// Macroscopic profile, one entry per cell, in R0, n0, C0, T0, q0, Phi00.
struct Profile {
  std::vector<double> r, dr, n, u, T, T_par, T_perp, mach, q, flux, molecules;
  std::size_t size() const { return r.size(); }
};

/// Profile of moments sampled over `moments.steps` steps with `weight` real molecules (n0 R0^3)
/// per simulated one. Cells without molecules get n = 0 and NaN for the velocity moments.
Profile make_profile(const ShellMesh& mesh, const CellMoments& moments, double weight);

}  // namespace kinescape::dsmc
