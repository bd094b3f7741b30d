#include "kinescape/dsmc/collide_vss.hpp"

#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"

#include <boost/math/special_functions/gamma.hpp>

namespace kinescape::dsmc {

CollisionModel parse_collision_model(const std::string& name) {
  if (name == "hs") return CollisionModel::hard_sphere;
  if (name == "vhs") return CollisionModel::vhs;
  if (name == "vss") return CollisionModel::vss;
  throw InputError("collision model '" + name + "' is unknown (accepted: hs, vhs, vss)");
}

std::string to_string(CollisionModel model) {
  switch (model) {
    case CollisionModel::hard_sphere: return "hs";
    case CollisionModel::vhs: return "vhs";
    case CollisionModel::vss: return "vss";
  }
  return "?";
}

CollideVss::CollideVss(double sigma_ref, double omega, double alpha)
    : sigma_ref_(sigma_ref), omega_(omega), alpha_(alpha) {
  require_positive("sigma_ref", sigma_ref);
  require_between("omega", omega, 0.5, 1.0);
  require_between("alpha", alpha, 1.0, 2.0);
  prefactor_ = sigma_ref * std::pow(2.0, omega - 0.5) / boost::math::tgamma(2.5 - omega);
  hard_sphere_ = omega == 0.5;
  isotropic_ = alpha == 1.0;
}

double CollideVss::mean_sigma_g(double T) const {
  return sigma_ref_ * std::sqrt(2.0) * 2 / std::sqrt(constants::pi) * std::pow(T, 1 - omega_);
}

void CollideVss::scatter(double& gr, double& g1, double& g2, Engine& rng) const {
  const double g = std::sqrt(gr * gr + g1 * g1 + g2 * g2);
  const double eps = 2 * constants::pi * uniform_open(rng);
  if (isotropic_) {
    const double cos_t = 2 * uniform_open(rng) - 1;
    const double sin_t = std::sqrt(1 - cos_t * cos_t);
    gr = g * cos_t;
    g1 = g * sin_t * std::cos(eps);
    g2 = g * sin_t * std::sin(eps);
    return;
  }
  // VSS deflection chi about the incoming g: cos chi = 2 U^(1/alpha) - 1 (Bird 1994, eq. 2.36; 11.6).
  const double cos_x = 2 * std::pow(uniform_open(rng), 1 / alpha_) - 1;
  const double sin_x = std::sqrt(std::max(0.0, 1 - cos_x * cos_x));
  const double gp = std::sqrt(g1 * g1 + g2 * g2);
  const double ce = std::cos(eps), se = std::sin(eps);
  if (gp < 1e-12 * g) {  // g along the radial axis
    const double s = gr >= 0 ? 1.0 : -1.0;
    gr = s * g * cos_x;
    g1 = g * sin_x * ce;
    g2 = g * sin_x * se;
    return;
  }
  // Bird (1994) eq. 2.22 with (u, v, w) = (r, 1, 2).
  const double nr = cos_x * gr + sin_x * se * gp;
  const double n1 = cos_x * g1 + sin_x * (g * g2 * ce - gr * g1 * se) / gp;
  const double n2 = cos_x * g2 - sin_x * (g * g1 * ce + gr * g2 * se) / gp;
  gr = nr;
  g1 = n1;
  g2 = n2;
}

std::uint64_t collide_cell(const CollideVss& model, Particles& p, const CollisionCell& cell, double weight_dt,
                           NtcState& state, Engine& rng, double* separation) {
  const std::uint32_t count = cell.end - cell.begin;
  if (count < 2) return 0;
  const double majorant = state.sigma_g_max;
  const double candidates = 0.5 * count * (count - 1.0) * weight_dt * majorant / cell.volume + state.carry;
  const auto pairs = static_cast<std::uint64_t>(candidates);
  state.carry = candidates - static_cast<double>(pairs);
  const double sub_scale = cell.subcells / (cell.hi - cell.lo);
  std::uint64_t collisions = 0;
  for (std::uint64_t k = 0; k < pairs; ++k) {
    const std::uint32_t i = cell.begin + static_cast<std::uint32_t>(uniform_open(rng) * count);
    const auto sub = std::min(cell.subcells - 1,
                              static_cast<std::uint32_t>(std::max(0.0, (p.r[i] - cell.lo) * sub_scale)));
    const std::uint32_t sb = cell.sub_offsets[sub], se = cell.sub_offsets[sub + 1];
    const auto partner = [&] {
      if (se - sb >= 2) {
        const std::uint32_t j = sb + static_cast<std::uint32_t>(uniform_open(rng) * (se - sb - 1));
        return j >= i ? j + 1 : j;
      }
      return (i + 1 < cell.end && (i == cell.begin || uniform_open(rng) < 0.5)) ? i + 1 : i - 1;
    };
    const std::uint32_t j = partner();
    const double dr = p.vr[i] - p.vr[j], d1 = p.vt1[i] - p.vt1[j], d2 = p.vt2[i] - p.vt2[j];
    const double sg = model.sigma_g(std::sqrt(dr * dr + d1 * d1 + d2 * d2));
    // The raised max serves from the next step: this step's candidates were counted with `majorant`.
    if (sg > majorant) state.sigma_g_max = std::max(state.sigma_g_max, sg);
    for (int k = ntc_collisions(sg, majorant, rng); k > 0; --k) {
      double gr = p.vr[i] - p.vr[j], g1 = p.vt1[i] - p.vt1[j], g2 = p.vt2[i] - p.vt2[j];
      const double cr = 0.5 * (p.vr[i] + p.vr[j]), c1 = 0.5 * (p.vt1[i] + p.vt1[j]), c2 = 0.5 * (p.vt2[i] + p.vt2[j]);
      model.scatter(gr, g1, g2, rng);
      p.vr[i] = cr + 0.5 * gr;
      p.vt1[i] = c1 + 0.5 * g1;
      p.vt2[i] = c2 + 0.5 * g2;
      p.vr[j] = cr - 0.5 * gr;
      p.vt1[j] = c1 - 0.5 * g1;
      p.vt2[j] = c2 - 0.5 * g2;
      ++collisions;
      if (separation) *separation += std::abs(p.r[i] - p.r[j]);
    }
  }
  return collisions;
}

}  // namespace kinescape::dsmc
