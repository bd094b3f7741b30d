#pragma once
// Simulated molecules as a structure of arrays. Velocities are in the molecule's local frame:
// radial v_r and two tangential components (any orthonormal pair; spherical symmetry makes the
// tangential frame's orientation irrelevant, so collisions treat the frames of partners as aligned).
#include <cstddef>
#include <vector>

namespace kinescape::dsmc {

struct Particles {
  std::vector<double> r, vr, vt1, vt2;

  std::size_t size() const { return r.size(); }
  void resize(std::size_t n) {
    r.resize(n);
    vr.resize(n);
    vt1.resize(n);
    vt2.resize(n);
  }
  void push_back(double r_, double vr_, double vt1_, double vt2_) {
    r.push_back(r_);
    vr.push_back(vr_);
    vt1.push_back(vt1_);
    vt2.push_back(vt2_);
  }
  void append(const Particles& other) {
    r.insert(r.end(), other.r.begin(), other.r.end());
    vr.insert(vr.end(), other.vr.begin(), other.vr.end());
    vt1.insert(vt1.end(), other.vt1.begin(), other.vt1.end());
    vt2.insert(vt2.end(), other.vt2.begin(), other.vt2.end());
  }
};

}  // namespace kinescape::dsmc
