#pragma once
// Escape probes: an estimator of the escape rate for bound atmospheres, where escape is rare.
//
// Every escaping molecule crosses a launch radius r_b (below the exobase) upward a last time and never again
// falls below it. So the escape rate is the rate of upward crossings of r_b times the probability P that a
// molecule crossing there escapes before it is back below r_b. During sampling every such crossing is offered
// as a probe of weight 1 (one crossing molecule) to the weight window below. Probes are tagged molecules that
// start from the crossing molecule's state and move through the gas as the step left it (a snapshot, after its
// collisions), colliding with its molecules at the rate of one more molecule in the cell (partners from the
// probe's sub-cell, as NTC picks them, never the crossing molecule itself) without changing them, in the gas's
// own steps: the collisions of a step where the move left the probe, then the move of the next step (across a
// step-level boundary continued as the gas continues it, Simulation::cross_level). A probe
// ends when it falls below r_b (score 0) or leaves through R1 with positive energy (score its weight and energy).
// The score of a step's crossings is that step's estimate: no lag behind the source, unlike the count of real
// escapes at R1.
//
// Weight window: probes are split where they rise and rouletted where they fall, so that at the exobase
// (l = H) and above `per_molecule` probes of weight 1/per_molecule stand for each real molecule, and below it
// the weight grows like the density (a population about even in height up to the exobase, instead of one
// thinning like the chance of rising there). A probe below half its window's weight survives a roulette with
// the window's weight, one above twice it is split into copies of that weight. Copies share one record until
// they collide: each is a collision candidate with the probability of one molecule, and those that collide go
// on alone, so a copy costs nothing until its history departs from the others'. The window follows height,
// not energy: escape starts near the exobase, where a collision energizes a molecule that then flies out, and
// a split after the last collision would only make copies that fly together. A probe older than max_life
// survives a roulette of 1/2 (weight doubled, age reset). Splitting and roulette keep every expectation, whatever
// the number of copies a split makes: so a launch's splits are cut to a budget of copies (max_launch_copies), which
// bounds the work one crossing can take.
//
// Energy window (optional, for rare escape): the weight window's weight is also divided by exp((e - e_lo) / kT)
// for a probe's specific energy e between e_lo = -K kT and 0 (kT of the exobase; none below e_lo, e^K at and
// above 0), so that a probe raised in energy by a collision is split, and one that loses it rouletted. That is
// importance sampling of the energizing collisions by the Boltzmann factor, which is how the chance to reach an
// energy falls in a near-Maxwellian gas: at lambda0 = 20 an escape needs ~20 kT and the height window alone
// leaves one scored escape per ~10^8 launches. Expectations are kept (splitting and roulette), whatever K.
//
// Quiet stretches: most of a bound probe's flight is through thin gas where a step holds few candidate pairs
// (measured at lambda0 = 10, Kn0 = 0.01: 48% of probe steps had < 0.01 candidates, 82% < 0.1). There the next
// J gas steps (about 1/2 candidate per copy in all at most, within one step level, above r_b, below R1 and half a
// radial period) are flown as one move, and the candidates drawn against a majorant over the stretch's radii,
// the null-collision method on the gas's own step lattice: each copy's first step with a candidate is drawn
// from the truncated geometric law, the copy moved there and the candidates thinned to the density there. The
// steps' law is kept exactly (collisions at step starts, where the gas's own step has them); only the moves
// between them are merged, and the weight window and age roulette are played at the stretch's end.
//
// Variance: the count of real escapes is a Bernoulli trial per crossing; the probes follow per_molecule times
// more of the energizing collisions near the exobase. What no estimator removes is the gas's own fluctuation:
// the escape rate of the simulated atmosphere wanders with its finite number of molecules (batch
// autocorrelations of ~0.2 once the probes' own noise is small), and only longer sampling or more molecules
// average that. The probes never touch the gas or its random streams: a run with probes follows the trajectory
// of the same run without them (the sampled stretch may differ when the batches' stationarity test decides
// otherwise), and its real escape count is kept beside the probes' estimate batch by batch, so that their
// difference tests the method in every run.
//
// The snapshot stands for the steady gas: a probe sees one instant's fluctuations along its whole path where a
// real molecule sees them change as it flies (second order in the fluctuations; four times the molecules per
// cell changed nothing measurable at lambda0 <= 15, paper.md "Escape probes"). The partners keep their
// velocities, but the partner of a probe's last collision is met again as that collision left it (momentum and
// energy conserved in the pair), as in the gas. Without that, one molecule alone in a thin cell (at lambda0 = 20 a
// satellite at r = 1.4 R0, the only molecule above 1.3 R0) kicked probe after probe onto orbits through its cell
// and kicked them again, unchanged, on every pass: an energy source the gas does not have (the probes read 2.2
// times the real count), and a population of long-lived copies whose tracing outlasted a 44 min batch (paper.md,
// session 17).
#include "kinescape/dsmc/collide_vss.hpp"
#include "kinescape/dsmc/kepler_mover.hpp"
#include "kinescape/dsmc/particles.hpp"
#include "kinescape/dsmc/random.hpp"
#include "kinescape/dsmc/sampler.hpp"
#include "kinescape/dsmc/shell_mesh.hpp"
#include "kinescape/dsmc/thread_team.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace kinescape::dsmc {

/// The state of a molecule that just crossed the launch radius upward (r >= r1: it escaped in that step).
struct ProbeLaunch {
  double r, vr, vt1, vt2;
};

/// Probe results of one or more steps (escape score and energy in simulated molecules, like real escapes).
struct ProbeTally {
  double score = 0, energy = 0;  // sum of escaped probe weights, and of weight x twice the specific energy
  double launches = 0, escapes = 0, steps = 0;  // crossings traced, probes escaped, probe steps taken
  double splits = 0;     // probes created by splitting
  double split_cut = 0;  // splits cut short by a launch's copy budget (max_launch_copies)
  double most_splits = 0;  // the most probes one launch created by splitting (a maximum, not a sum)
  double aged = 0;       // roulettes played on probes older than max_life
  double clamped = 0;    // collision tests above the majorant (sigma g / bound > 1 collisions in expectation)
  double stretched = 0;  // gas steps flown in quiet stretches that end between r_b and R1 (one probe step each)
  double score2 = 0;     // sum over launches of the squared score: the probes' own variance, were the gas frozen
  void add(const ProbeTally& o);
};

/// The sorted gas of a step, read-only: molecules of sub-cell k are [offsets[k], offsets[k + 1]).
struct GasSnapshot {
  const Particles& molecules;
  const std::vector<std::uint32_t>& offsets;
  const ShellMesh& mesh;
  const std::vector<double>& cell_weight;  // real molecules per simulated one, per cell
  const std::vector<NtcState>& ntc;        // per cell: the majorant of sigma g
  std::uint32_t subcells;
  double dt;                                   // the shortest step; cell c steps dt * 2^cell_level[c]
  const std::vector<std::uint8_t>& cell_level;
};

class EscapeProbes {
 public:
  /// Age (R0/C0) at which a probe plays a roulette: bound probes rise and fall back within a few R0/C0; only a
  /// probe put on an orbit that never dips below r_b (a satellite orbit, reached through collisions) lives longer.
  static constexpr double max_life = 100;
  /// Probes one launch may create by splitting, at most: a split that would pass it makes fewer copies of more
  /// weight (still unbiased). It bounds a launch's work, which grows with its copies wherever they collide: with
  /// the energy window a probe raised to zero energy wants e^K copies (8.9e6 at K = 16; at lambda0 = 20 launch
  /// after launch made 10^4 copies and more, and a batch outlasted 44 min, paper.md session 17).
  static constexpr std::uint64_t max_launch_copies = std::uint64_t{1} << 16;
  /// A quiet stretch holds at most about this many candidate pairs per copy (where more, the probe takes one step).
  static constexpr double quiet_candidates = 0.5;
  static constexpr std::uint64_t max_stretch = std::uint64_t{1} << 20;  // gas steps in one stretch, at most

  EscapeProbes() = default;
  /// `per_molecule` probes per real molecule at the exobase (0: off), `energy_split` the energy window's K (0:
  /// none); `collisions` as the gas's.
  EscapeProbes(int per_molecule, double energy_split, bool collisions, int threads, std::uint64_t seed);

  /// Places the probes on a sampled profile: the launch radius is the lower edge of the first cell whose mean
  /// free path reaches `depth` times the scale height T r^2 / lambda0 (r without gravity), at least the first
  /// cell's upper edge (the source emits there); the weight window follows the profile's density (and the energy
  /// window its temperature at the exobase). Leaves the
  /// probes off (radius 0) if no cell below R1 qualifies.
  void place(const Profile& profile, const ShellMesh& mesh, double lambda0, double kn0, double depth);

  double radius() const { return radius_; }
  /// The weight window's weight in cell c (real molecules per probe; infinite below the launch cell), for a probe
  /// of twice the specific energy e2 (C0^2): the energy window divides it by up to e^K.
  double window_weight(std::uint32_t c, double e2) const {
    if (energy_split_ == 0) return target_[c];
    const double floor = -energy_split_ * theta2_;  // theta2_ = 2 kT / m, the unit of e2's Boltzmann factor
    return target_[c] * std::exp(-(std::clamp(e2, floor, 0.0) - floor) / theta2_);
  }
  bool on() const { return probe_weight_ > 0 && radius_ > 0; }

  /// Thread t's crossings of this step (appended during the move, traced and cleared by trace()).
  std::vector<ProbeLaunch>& launches(int t) { return launches_[static_cast<std::size_t>(t)]; }
  /// Traces every launch of the step through the gas, dealt out to the threads in turn from first_thread (each
  /// with its own stream).
  ProbeTally trace(const GasSnapshot& gas, const CollideVss& model, const KeplerMover& mover, ThreadTeam& team,
                   std::size_t first_thread);

  /// Reads or writes the state a checkpoint keeps (streams, radius, window) with its reader or writer.
  template <class IO>
  void serialize(IO& io) {
    for (auto& e : streams_) io.engine(e);
    io.pod(radius_);
    io.pod(theta2_);
    io.vec(target_);
  }

 private:
  /// `copies` identical probes of `weight` each (copies made by splitting share a state until they collide:
  /// one record moves them all); `collided`: this step's collisions are done (a copy that left its record).
  struct Probe {
    double r, vr, v1, v2, weight, age;
    std::uint64_t copies;
    bool collided;
    std::uint64_t reach;  // the longest quiet stretch to try next (4x one that fit; 1/16 of the first try when none did)
    std::uint32_t partner;  // the molecule of its last collision (UINT32_MAX: none yet), and its velocity after it
    double partner_vr, partner_v1, partner_v2;
  };
  void trace_one(const ProbeLaunch& launch, const GasSnapshot& gas, const CollideVss& model,
                 const KeplerMover& mover, Engine& rng, std::vector<Probe>& stack, ProbeTally& tally) const;
  /// Applies the weight window to probe p in cell c, in the field GM (its energy for the energy window): a
  /// roulette or more copies, no more than `spare` (the launch's copies still to make, reduced by those made);
  /// false if none is left.
  bool window(Probe& p, std::uint32_t c, double gm, std::uint64_t& spare, Engine& rng, ProbeTally& tally) const;

  double probe_weight_ = 0;  // the weight window at the exobase
  double energy_split_ = 0;  // the energy window's K (0: none)
  bool collisions_ = true;
  double radius_ = 0;
  double theta2_ = 1;  // T / T0 at the exobase: 2 kT / m in C0^2
  std::vector<double> target_;        // per cell: the weight window's weight (real molecules per probe)
  std::vector<std::vector<ProbeLaunch>> launches_;
  std::vector<ProbeLaunch> crossings_;       // a step's launches of all threads, in thread order
  std::vector<std::vector<Probe>> stacks_;  // per thread: probes of the launch being traced
  std::vector<Engine> streams_;
};

}  // namespace kinescape::dsmc
