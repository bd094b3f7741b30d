#pragma once
// Everything that defines a DSMC run. Physics (lambda0, Kn0, R1, model) plus numerics, whose
// defaults derive from (lambda0, Kn0) so a user only names the physics.
#include "kinescape/dsmc/collide_vss.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace kinescape::dsmc {

struct RunConfig {
  static constexpr int max_threads = 256;
  // Physics
  double lambda0 = 0;      // Jeans parameter at R0
  double kn0 = 1e-3;       // l0 / R0
  double r1 = 0;           // outer boundary (R0); 0 = default for lambda0 (see resolve())
  bool collisions = true;
  CollisionModel model = CollisionModel::hard_sphere;
  double omega = 0.5;      // VHS/VSS exponent (0.5 = hard sphere)
  double alpha = 1.0;      // VSS scattering exponent
  // Numerics
  double particles_per_cell = 30;  // simulated molecules per cell at the reference density n0
  double step_factor = 1.0 / 3;    // time step / shortest collision time
  double cell_factor = 1.0 / 3;    // cell width / local mean free path
  int subcells = 4;                // sub-cells per cell for choosing close partners
  // Cell-local time steps (Kannenberg & Boyd): a cell steps with dt * 2^k, k < step_levels, as its own
  // collision time allows, and its molecules weigh 2^k as much, so a flux carries the same number of
  // simulated molecules on either side of a level boundary (none are created or destroyed there).
  // 1 = one global step. Exact in steady state only, which is all that is sampled.
  int step_levels = 1;
  // Radial weight zones for rare escape: from the re-adaptation on, molecules from a little below the
  // nominal exobase (where l = weight_zone_depth H, so that copies meet different partners before they
  // escape) weigh 1/weight_zones as much, with a zone of half the weight wherever the sampled density
  // halves on the way up to it (so a cell below keeps about its molecules); a molecule entering a lighter
  // zone is split into copies, one entering a heavier zone survives with the weight ratio (Russian
  // roulette). Weights are equal inside a cell, and a zoned cell collides as one sub-cell (its copies share a
  // radius). A power of 2; 1 = one weight everywhere.
  int weight_zones = 1;
  double weight_zone_depth = 0.25;  // the lightest zone begins where l = this * H (1: at the nominal exobase)
  double batch_time = 0;           // sampling batch length (R0/C0); 0 = default
  int min_batches = 10;
  int max_batches = 400;
  double target_error = 0.01;      // stop sampling when sigma(Phi)/Phi <= this
  double max_time = 0;             // wall-clock seconds; 0 = unlimited
  double max_transient = 0;        // simulated time allowed to reach steady state; 0 = default
  double min_transient = 0;        // simulated time before steadiness may be declared; 0 = default (2 + R1 - 1,
                                   // at least slow_fill_time where slow_to_settle() and Kn0 < 1)
  double min_fine_time = 0;        // simulated time the full-resolution gas runs after a coarse warm-up before
                                   // steadiness may be declared; 0 = default (fine_settle_time where warmup_split > 1)
  std::vector<double> vdf_radii;   // v_par histograms at these radii
  // Escape probes (escape_probes.hpp): test molecules launched from every upward crossing of the radius where
  // the mean free path is probe_depth scale heights, estimating the escape rate with far less variance where
  // escape is rare. 0 = off (the count of real escapes at R1 is the estimate).
  int escape_probes = 0;           // probes per crossing
  double probe_depth = 0.25;       // l / H at the launch radius
  double probe_energy_split = 0;   // K: probes of positive energy split e^K times more than those K kT below (0: off)
  // Start: "empty" (evaporation into vacuum, the paper's start), "barometric" (isothermal hydrostatic gas
  // at T0 below the barometric exobase: bound atmospheres settle far sooner), or "auto" (barometric for
  // collisional gas with lambda0 >= 3, where the gas is bound, else empty).
  std::string initial_state = "auto";
  // Coarse warm-up: the transient runs with warmup_split times fewer (heavier) molecules until it is
  // steady, then every molecule is split and the full-resolution gas must prove steady again before
  // sampling. 0 = auto: the largest split that keeps min_warmup_molecules_per_cell molecules per cell at
  // n0 (5 at the default 30), at most 15, where slow_to_settle() and lambda0 < 8, otherwise 1 (none).
  int warmup_split = 0;
  // Run control
  std::uint64_t seed = 1;
  int threads = 1;  // at most max_threads

  /// Collisional flows with lambda0 > 1.5: up to lambda0 ~ 8 subsonic in much of the domain, which they
  /// fill at about the escape rate (measured: lambda0 = 2 and 3 at Kn0 = 0.01, R1 = 12, still drifting after
  /// 86 R0/C0); above, the exosphere's orbits with periapsis above the exobase fill through rare collisions
  /// (lambda0 = 10, Kn0 = 3e-3: Phi rising for ~300 R0/C0). Either way the transient lasts hundreds of R0/C0.
  bool slow_to_settle() const;
  /// Fewest molecules per n0-cell a coarse warm-up may keep without a known bias: with two, the warm-up
  /// settled 12% below the full-resolution Phi/Phi00 at lambda0 = 2.5, Kn0 = 0.01 (paper.md, "The coarse
  /// warm-up"), a state the short watch after the split cannot relax; with six it agreed within errors.
  static constexpr double min_warmup_molecules_per_cell = 6;
  /// Least transient (R0/C0) of a collisional gas with lambda0 > 1.5 and a collisional layer (Kn0 < 1): sampled
  /// from the default t = 16, lambda0 = 10, Kn0 = 0.1 gave 29% less than from t >= 50 and lambda0 = 10, Kn0 = 3e-3
  /// (R1 = 6, from t = 15) 30% less than from t = 300; lambda0 = 3, Kn0 = 0.1 kept rising up to t ~ 400 (from
  /// t = 146: -6%). paper.md, "Early sampling in slowly filling atmospheres".
  static constexpr double slow_fill_time = 400;
  /// Least time (R0/C0) of full-resolution gas after a coarse warm-up: the fine gas inherits the coarse state
  /// (whose Phi wandered 0.090-0.100 between seeds at lambda0 = 3, Kn0 = 0.01, against the settled 0.098) and
  /// forgets it over a few hundred R0/C0. Sampled from 10 R0/C0 after the split, the standard run there gave 5.9%
  /// (3.8 sigma) too little; seven of eight runs sampled from ~10 failed the halves test over their first 275
  /// R0/C0 and restarted ~290 after the split, and sampled stationary from there (paper.md, "Long sampling").
  static constexpr double fine_settle_time = 300;
  /// Non-empty once resolved where the options are known to bias the result (the drivers print it): a warm-up
  /// coarser than min_warmup_molecules_per_cell, a minimum transient below slow_fill_time where it applies, or
  /// less than fine_settle_time of full-resolution gas after a warm-up, or escape probes in a collisional gas.
  std::string known_bias() const;

  /// Fills the derived defaults (r1, batch_time, min_transient, max_transient) and validates every field
  /// (InputError naming the value and the accepted range).
  void resolve();

  nlohmann::json to_json() const;
  static RunConfig from_json(const nlohmann::json& j);
};

}  // namespace kinescape::dsmc
