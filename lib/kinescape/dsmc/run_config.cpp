#include "kinescape/dsmc/run_config.hpp"

#include "kinescape/error.hpp"

#include <algorithm>
#include <cmath>

namespace kinescape::dsmc {

bool RunConfig::slow_to_settle() const { return collisions && lambda0 > 1.5; }

std::string RunConfig::known_bias() const {
  std::string bias;
  if (warmup_split > 1 && particles_per_cell / warmup_split < min_warmup_molecules_per_cell)
    bias = "warmup-split = " + std::to_string(warmup_split) + " leaves " +
           format_number(particles_per_cell / warmup_split) + " molecules per cell at n0 in the coarse warm-up (fewer than " +
           format_number(min_warmup_molecules_per_cell) + "): two per cell were measured to bias Phi/Phi00 low by 12% at "
           "lambda0 = 2.5, Kn0 = 0.01 (paper.md, 'The coarse warm-up'); the default split keeps at least " +
           format_number(min_warmup_molecules_per_cell);
  if (slow_to_settle() && kn0 < 1 && min_transient < std::min(max_transient, slow_fill_time))
    bias += (bias.empty() ? "" : "; ") + std::string("min-transient = ") + format_number(min_transient) +
            " R0/C0 is below " + format_number(slow_fill_time) + " for a collisional gas with lambda0 > 1.5 and Kn0 < 1: "
            "sampling that early was measured up to 30% low (paper.md, 'Early sampling in slowly filling atmospheres')";
  if (warmup_split > 1 && min_fine_time < fine_settle_time)
    bias += (bias.empty() ? "" : "; ") + std::string("min-fine-time = ") + format_number(min_fine_time) +
            " R0/C0 is below " + format_number(fine_settle_time) + " after a coarse warm-up: the full-resolution gas "
            "still remembers the coarse state; sampled 10 R0/C0 after the split, lambda0 = 3, Kn0 = 0.01 came out 5.9% "
            "low (paper.md, 'Long sampling')";
  return bias;
}

void RunConfig::resolve() {
  require_at_least("lambda0", lambda0, 0.0);
  require_positive("kn0", kn0);
  if (r1 == 0) r1 = lambda0 >= 12 ? 6.0 : 40.0;  // the paper's domains
  if (!(r1 > 1) || !std::isfinite(r1))
    throw InputError("r1 = " + format_number(r1) + " is out of range (accepted: r1 > 1, or 0 for the default)");
  if (model == CollisionModel::hard_sphere) {
    if (omega != 0.5 || alpha != 1.0) throw InputError("model hs takes no omega/alpha (use --model vhs or vss)");
  } else if (model == CollisionModel::vhs && alpha != 1.0) {
    throw InputError("model vhs scatters isotropically: alpha = " + format_number(alpha) + " needs --model vss");
  }
  require_between("omega", omega, 0.5, 1.0);
  require_between("alpha", alpha, 1.0, 2.0);
  require_at_least("particles-per-cell", particles_per_cell, 1.0);
  require_between("step-factor", step_factor, 0.0, 2.0, true);
  require_between("cell-factor", cell_factor, 0.0, 2.0, true);
  require_between("subcells", subcells, 1, 64);
  require_between("step-levels", step_levels, 1, 12);
  // A batch long enough to decorrelate escape counts: a few crossings of the inner region.
  // The escape count at R1 lags the source by a transit of the domain: batches shorter than a fraction of
  // it are correlated (measured: lag-1 autocorrelation 0.36 with 0.5 R0/C0 batches at Kn0 = 10, R1 = 12).
  if (batch_time == 0) batch_time = std::max(0.5, (r1 - 1) / 8);
  require_positive("batch-time", batch_time);
  require_between("min-batches", min_batches, 4, 100000);
  require_between("max-batches", max_batches, min_batches, 1e7);
  require_between("target-error", target_error, 0.0, 1.0, true);
  require_at_least("max-time", max_time, 0.0);
  // Fill-in time of the domain: several slow crossings of R1 - R0; far longer where the outflow is
  // subsonic and fills the domain at the escape rate.
  if (max_transient == 0) max_transient = 20 + (slow_to_settle() ? 200 : 6) * (r1 - 1);
  require_positive("max-transient", max_transient);
  // The front of the expanding gas must at least have crossed the domain once. A collisional layer under a
  // slowly filling extended atmosphere or exosphere passes the steady-state tests early, while its rare
  // escapes leave them no power to see the drift: at least slow_fill_time there.
  if (min_transient == 0)
    min_transient = std::min(max_transient, std::max(2 + (r1 - 1), slow_to_settle() && kn0 < 1 ? slow_fill_time : 0.0));
  require_between("min-transient", min_transient, 0.0, max_transient, true);
  for (double r : vdf_radii) require_between("vdf-radius", r, 1.0, r1, false, true);
  require_between("escape-probes", escape_probes, 0, 4096);
  require_between("probe-depth", probe_depth, 0.0, 1.0, true);
  require_between("probe-energy-split", probe_energy_split, 0.0, 40.0);
  require_between("threads", threads, 1, max_threads);
  require_between("weight-zones", weight_zones, 1, 1024);
  if ((weight_zones & (weight_zones - 1)) != 0)
    throw InputError("weight-zones = " + std::to_string(weight_zones) + " is not a power of 2 (accepted: 1, 2, 4, ..., 1024)");
  require_between("weight-zone-depth", weight_zone_depth, 0.0, 1.0, true);
  if (weight_zones > 1 && escape_probes > 0)
    throw InputError("weight-zones = " + std::to_string(weight_zones) + " with escape-probes = " + std::to_string(escape_probes) +
                     ": the probes launch at one weight (accepted: one of the two)");
  // No coarse warm-up for lambda0 >= 8: what settles slowly there is the exosphere, where the copies of a
  // split molecule would stay together (they rarely collide) and add no information.
  if (warmup_split == 0)
    warmup_split = slow_to_settle() && lambda0 < 8
                       ? std::clamp(static_cast<int>(particles_per_cell / min_warmup_molecules_per_cell), 1, 15)
                       : 1;
  require_between("warmup-split", warmup_split, 1, 64);
  if (min_fine_time == 0 && warmup_split > 1) min_fine_time = fine_settle_time;
  require_between("min-fine-time", min_fine_time, 0.0, max_transient);
  if (particles_per_cell / warmup_split < 1)
    throw InputError("warmup-split = " + std::to_string(warmup_split) + " leaves fewer than one molecule per cell at n0 (accepted: <= particles-per-cell = " + format_number(particles_per_cell) + ")");
  // Free molecular flow: a hydrostatic start would leave its bound orbits above R0 in the domain for ever.
  if (initial_state == "auto") initial_state = lambda0 >= 3 && collisions ? "barometric" : "empty";
  if (initial_state != "empty" && initial_state != "barometric")
    throw InputError("initial state '" + initial_state + "' is unknown (accepted: auto, empty, barometric)");
}

NLOHMANN_JSON_SERIALIZE_ENUM(CollisionModel, {{CollisionModel::hard_sphere, "hs"},
                                             {CollisionModel::vhs, "vhs"},
                                             {CollisionModel::vss, "vss"}})

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RunConfig, lambda0, kn0, r1, collisions, model, omega, alpha,
                                   particles_per_cell, step_factor, cell_factor, subcells, step_levels, batch_time,
                                   min_batches, max_batches, target_error, max_time, min_transient, max_transient,
                                   min_fine_time, vdf_radii, escape_probes, probe_depth, probe_energy_split, initial_state, warmup_split, weight_zones, weight_zone_depth, seed, threads)

nlohmann::json RunConfig::to_json() const { return *this; }

RunConfig RunConfig::from_json(const nlohmann::json& j) {
  // Fields added since the first run.json files, at the values those runs had: one global step, the default
  // minimum transient, no escape probes, one weight, and sampling as soon as the full-resolution gas passed the tests
  // after a warm-up.
  nlohmann::json with = j;
  if (!with.contains("step_levels")) with["step_levels"] = 1;
  if (!with.contains("min_transient")) with["min_transient"] = 0.0;
  if (!with.contains("escape_probes")) with["escape_probes"] = 0;
  if (!with.contains("probe_depth")) with["probe_depth"] = RunConfig{}.probe_depth;
  if (!with.contains("probe_energy_split")) with["probe_energy_split"] = 0.0;
  if (!with.contains("weight_zones")) with["weight_zones"] = 1;
  if (!with.contains("weight_zone_depth")) with["weight_zone_depth"] = RunConfig{}.weight_zone_depth;
  if (!with.contains("min_fine_time")) with["min_fine_time"] = with.value("warmup_split", 1) > 1 ? 10.0 : 0.0;
  return with.get<RunConfig>();
}

}  // namespace kinescape::dsmc
