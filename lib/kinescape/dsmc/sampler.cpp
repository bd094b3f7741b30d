#include "kinescape/dsmc/sampler.hpp"

#include "kinescape/constants.hpp"

#include <cmath>
#include <limits>

namespace kinescape::dsmc {

void CellMoments::reset(std::uint32_t cells) {
  for (auto* v : {&s0, &vr, &vr2, &vr3, &vt2, &vr_vt2}) v->assign(cells, 0.0);
  steps = 0;
}

void CellMoments::merge(const CellMoments& o) {
  for (std::size_t c = 0; c < s0.size(); ++c) {
    s0[c] += o.s0[c];
    vr[c] += o.vr[c];
    vr2[c] += o.vr2[c];
    vr3[c] += o.vr3[c];
    vt2[c] += o.vt2[c];
    vr_vt2[c] += o.vr_vt2[c];
  }
  steps += o.steps;
}

Profile make_profile(const ShellMesh& mesh, const CellMoments& m, const std::vector<double>& cell_weight) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double flux_unit = 2 * std::sqrt(constants::pi);  // 4 pi r^2 n u in Phi00 = 2 sqrt(pi) r^2 n u
  Profile p;
  for (std::uint32_t c = 0; c < mesh.cells(); ++c) {
    const double count = m.s0[c];
    const double steps = static_cast<double>(m.steps);
    const double n = steps > 0 ? count * cell_weight[c] / (mesh.volume(c) * steps) : 0.0;
    const double rc = mesh.center(c);
    p.r.push_back(rc);
    p.dr.push_back(mesh.hi(c) - mesh.lo(c));
    p.n.push_back(n);
    p.molecules.push_back(steps > 0 ? count / steps : 0.0);
    if (count == 0) {
      for (auto* v : {&p.u, &p.T, &p.T_par, &p.T_perp, &p.mach, &p.q}) v->push_back(nan);
      p.flux.push_back(0.0);
      continue;
    }
    const double u = m.vr[c] / count;
    const double cr2 = m.vr2[c] / count - u * u;                                   // <c_r^2>
    const double cr3 = m.vr3[c] / count - 3 * u * m.vr2[c] / count + 2 * u * u * u;  // <c_r^3>
    const double vt2 = m.vt2[c] / count;                                           // <|v_t|^2>
    const double cr_vt2 = m.vr_vt2[c] / count - u * vt2;                            // <c_r |v_t|^2>
    const double T_par = 2 * cr2;   // m <c_r^2> / k in T0 (k T0 = m C0^2 / 2)
    const double T_perp = vt2;      // m <|v_t|^2> / (2 k) in T0
    const double T = (T_par + 2 * T_perp) / 3;
    p.u.push_back(u);
    p.T_par.push_back(T_par);
    p.T_perp.push_back(T_perp);
    p.T.push_back(T);
    p.mach.push_back(T > 0 ? u / std::sqrt(5.0 / 6.0 * T) : nan);  // sound speed^2 = (5/3) kT/m = (5/6) T C0^2
    p.q.push_back(n * (cr3 + cr_vt2));  // (m/2) n <c_r c^2> in n0 k T0 C0
    // Volume-averaged n u of a 1/r^2 flux pairs with the shell's mean r^2 = (lo^2 + lo hi + hi^2)/3.
    const double lo = mesh.lo(c), hi = mesh.hi(c);
    p.flux.push_back(flux_unit * (lo * lo + lo * hi + hi * hi) / 3 * n * u);
  }
  return p;
}

}  // namespace kinescape::dsmc
