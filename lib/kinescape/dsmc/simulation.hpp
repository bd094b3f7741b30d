#pragma once
// The DSMC run loop for the 1-D spherical atmosphere: inject at R0, move on exact orbits, apply the
// boundaries, sort by cell, collide (NTC) and sample; transient until steady, one re-adaptation of
// the mesh from the sampled density, then sampling in batches until the escape rate is known to
// the target error.
#include "kinescape/dsmc/boundary.hpp"
#include "kinescape/dsmc/collide_vss.hpp"
#include "kinescape/dsmc/escape_probes.hpp"
#include "kinescape/dsmc/kepler_mover.hpp"
#include "kinescape/dsmc/particles.hpp"
#include "kinescape/dsmc/random.hpp"
#include "kinescape/dsmc/run_config.hpp"
#include "kinescape/dsmc/sampler.hpp"
#include "kinescape/dsmc/shell_mesh.hpp"
#include "kinescape/dsmc/steady_state.hpp"
#include "kinescape/dsmc/thread_team.hpp"

#include <algorithm>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace kinescape::dsmc {

enum class Phase { transient, sampling, done };

/// Histogram of v_par (C0) in the cell containing `radius`.
struct VelocityHistogram {
  double radius;
  double v_min = -4, v_max = 6;
  std::vector<double> counts;  // per bin
  double bin_width() const { return (v_max - v_min) / static_cast<double>(counts.size()); }
};

/// Running mean and standard error of batch values (appended one by one; clear() starts again).
struct BatchSeries {
  std::vector<double> values;
  double mean() const;
  double standard_error() const;  // of the mean, for lag-1 and longer (blocked) autocorrelation
  double lag1_autocorrelation() const;
  /// The second half's mean minus the first half's, and the combined standard error (a drift test).
  std::pair<double, double> half_difference() const;
  void clear();

 private:
  // The error and the autocorrelation are asked after every batch, and a rare-escape run samples 1e5 of them:
  // running sums, brought up to date from `values` when asked, make each question O(log n), not O(n log n).
  // The values enter shifted by the first one, so that no sum cancels to round-off.
  struct Sums {
    double sum = 0, sum_sq = 0, count = 0;
    void add(double y);
    double sample_error() const;  // of the mean of the values added
  };
  struct Blocks {
    std::size_t length;  // values per block
    double partial = 0;  // sum of the values of the block being filled
    Sums means;          // of the complete blocks
  };
  mutable std::size_t seen_ = 0;
  mutable double shift_ = 0, lag_sum_ = 0;  // lag_sum_: sum of y_i y_(i+1)
  mutable Sums sums_;
  mutable std::vector<Blocks> blocks_;  // lengths 2, 4, 8, ...
  void catch_up() const;
  void forget() const;
};

struct RunSummary {
  bool steady = false;
  std::string steady_reason;        // why steady was declared or not
  double phi = 0, phi_err = 0;      // Phi / Phi00
  double energy_escape = 0, energy_escape_err = 0;  // energy escape rate / (Phi00 k T0), at infinity
  double n_emitted = 0, n_escaped = 0, n_absorbed = 0;  // simulated molecules
  double particle_steps = 0, collisions = 0;
  double time_transient = 0, time_sampling = 0;  // R0/C0
  double time_warmup = 0;                         // R0/C0 of the transient spent at coarse weight
  double dt = 0, dt_collision_time = 0;          // step and the shortest sampled collision time
  double dt_max = 0;                              // longest cell-local step (dt * 2^level)
  int step_levels_used = 1;                       // distinct cell-local step levels in the final mesh
  int weight_zones_used = 1;                      // lightest weight zone factor in use (1: one weight)
  double weight_zone_radius = 0;                  // where the lightest zone begins (R0; 0 without zones)
  double weight = 0;                              // real molecules (n0 R0^3) per simulated one
  std::size_t cells = 0, molecules_final = 0;
  double max_separation_over_mfp = 0;             // mean collision partner separation / local l (max over cells)
  double batches = 0, batch_autocorrelation = 0;
  double batch_drift = 0, batch_drift_err = 0;    // mean Phi/Phi00 of the second half of the batches minus the first
  int sampling_restarts = 0;                      // samplings discarded because Phi drifted across them
  double flux_max_deviation = 0;                  // max |4 pi r^2 n u / Phi - 1| over the sampled domain
  double wall_seconds = 0;
  // Escape probes (escape_probes.hpp). With them on, phi and energy_escape are the probes' estimate and
  // phi_direct the count of real escapes at R1 over the same batches; probe_difference is the mean of the
  // batches' (probes - direct), with its batch-mean error.
  std::string estimator = "direct";             // "probes" or "direct"
  std::string probe_note;                       // why probes were asked for but not used (empty otherwise)
  double phi_direct = 0, phi_direct_err = 0;
  double probe_difference = 0, probe_difference_err = 0;
  double probe_radius = 0;
  ProbeTally probes;
};

/// Progress callback: phase, simulated time, molecules in the domain, escapes so far, current
/// Phi/Phi00 and its error (0 if not yet known), fraction done (0..1, or < 0 if unknown).
struct ProgressInfo {
  Phase phase;
  double time, phi, phi_err, fraction;
  std::size_t molecules;
  double escaped;
};

/// Called at every sub-window / batch boundary of a run.
struct RunHooks {
  std::function<void(const ProgressInfo&)> progress;
  /// Returns true to stop the run now (e.g. a signal): the state is then complete for save().
  std::function<bool()> interrupt;
};

class Simulation {
 public:
  explicit Simulation(RunConfig config);

  /// Runs to completion (steady state, then sampling to the target error or max-batches), or until
  /// --max-time; returns early, with interrupted() set, when hooks.interrupt() says so.
  RunSummary run(const RunHooks& hooks = {});
  bool interrupted() const { return interrupted_; }

  /// Checkpoint: the complete state between two steps, binary. load() checks that the checkpoint
  /// belongs to this configuration (InputError otherwise); run() then continues exactly where it was.
  void save(std::ostream& out) const;
  void load(std::istream& in);

  const RunConfig& config() const { return config_; }
  const ShellMesh& mesh() const { return mesh_; }
  /// Profile time-averaged over the sampling phase (with per-cell batch errors of n and flux).
  const Profile& profile() const { return profile_; }
  const std::vector<double>& flux_error() const { return flux_err_; }
  const std::vector<double>& density_error() const { return n_err_; }
  const std::vector<VelocityHistogram>& histograms() const { return histograms_; }
  /// The sampling batches in order: end time (R0/C0), Phi/Phi00 and energy escape rate of each.
  const std::vector<double>& batch_end_times() const { return batch_end_times_; }
  const BatchSeries& phi_batches() const { return phi_batches_; }
  const BatchSeries& energy_batches() const { return energy_batches_; }
  /// With escape probes: each batch's Phi/Phi00 from the count of real escapes (phi_batches() holds the probes').
  const BatchSeries& direct_batches() const { return direct_batches_; }
  /// With KINESCAPE_PHASE_TIMES=1 in the environment: the parallel phases' times, and the steps' wall seconds
  /// (the part outside the phases runs on one thread). Since this process started, not across a resume.
  const ThreadTeam& team() const { return *team_; }
  double step_seconds() const { return step_seconds_; }

 private:
  /// The threads' work split: one contiguous range of cells per thread.
  struct ThreadSplit {
    std::vector<std::uint32_t> cell;  // per thread: first cell it works, and cells
    std::vector<std::size_t> begin;   // per thread: its first molecule, and the end of the sorted ones
    std::vector<double> cost;         // split_threads(): the work of cells [0, c)
  };
  void step();  // one time step: move, inject, sort, collide and sample
  void build_initial_mesh();
  void fill_barometric();
  void adopt_mesh(ShellMesh mesh);
  /// The global step dt_ (the shortest any cell allows) and each cell's step level, from the sampled
  /// profile on the mesh before the re-adaptation (its own cell centres), or the estimated density.
  void choose_time_step(const Profile* sampled);
  void apply_levels();  // cell_weight_, zone_factor_ and level_begin_cell_ from cell_level_, cell_zone_ and weight_
  /// Radial weight zones (RunConfig::weight_zones) from the sampled profile on the mesh before the
  /// re-adaptation, onto the current mesh; every molecule split into its new cell's zone.
  void place_weight_zones(const Profile& sampled);
  /// key_ from the molecules' order after sort() (which permutes the molecules, not their keys).
  void keys_from_order();
  /// The cell holding molecule index i (the molecules in cell order, as after sort()).
  std::uint32_t cell_of_index(std::size_t i) const;
  /// Molecules per radial group (as group_fluxes), each counted with its zone factor, so that a split leaves
  /// the steadiness test's content history continuous.
  std::vector<double> group_contents() const;
  double cell_dt(std::uint32_t c) const { return dt_ * static_cast<double>(1u << cell_level_[c]); }
  void inject();
  /// Thread t's share of the move, its range of `split` over the first n molecules; finish_move() then adds the
  /// threads' tallies and the weight zones' copies, in thread order.
  void move_molecules(int t, const ThreadSplit& split, std::size_t n);
  void finish_move();
  /// The next step follows this one with nothing in between (no window boundary, no probes): its move may
  /// then run inside this step's collision phase.
  bool next_step_is_plain() const;
  double window_length() const;  // R0/C0 of the current window: a sub-window in the transient, a batch after
  /// A molecule whose step of `level` from (r, vr, vt) ends in a cell of level `to`: its flight redone so
  /// that it reaches the new level at a sampling phase uniform over that level's step. Arriving after a
  /// shorter step over-weights a molecule's first sample in a longer-step level and under-weights it the other
  /// way (measured: cells beside level boundaries 2% low in free molecular flow).
  Fate cross_level(double& r, double& vr, double& vt, int level, int to, Engine& rng) const;
  void sort();  // count_threads(), then order_by_keys()
  /// partition_threads(), then each thread's key counts of its range (and an empty count of appended molecules).
  void count_threads();
  /// The key counts of the molecules [begin, end) into hist_[t] (t = threads: those appended after the move),
  /// the live keys they lie in (count_range_[t]) and, with a shared prefix, their number in each thread's share
  /// of `split` (share_count_[t]).
  void count_keys(int t, const ThreadSplit& split, std::size_t begin, std::size_t end);
  /// The counting sort, from the counts in hist_ (one per thread, over its range of split_): begin_sort(), then
  /// each thread's share_prefix() where shared and scatter(), then end_sort().
  void order_by_keys();
  /// The molecules and keys to scratch_ and sort_keys_ (parts_ and key_ receive the sorted order) and, when
  /// the threads do not share it, the exclusive prefix of the keys' counts; true when they share it.
  bool begin_sort();
  /// Thread t's part of the prefix shared by the threads, over its share of the keys, then a barrier.
  void share_prefix(int t);
  bool shares_prefix() const;  // the threads share the sort's prefix (on many keys)
  /// The first key of thread u's share of the prefix (the keys of its cells in `split`, that of its count).
  std::uint32_t prefix_share_begin(const ThreadSplit& split, std::size_t u) const;
  /// The exclusive prefix over (key, thread) of keys [first, last), from `running` molecules before them: each
  /// thread then scatters into its own slots (hist_), deterministic.
  void prefix_keys(std::uint32_t first, std::uint32_t last, std::uint32_t running);
  /// Thread t's molecules of the sort's input (its range of scatter_split_) whose keys lie in [lo, hi)
  /// (inside) or outside it (not inside), each into its slot in parts_.
  void scatter(int t, std::uint32_t lo, std::uint32_t hi, bool inside);
  /// The sort's input molecules [begin, end) of one count (slot: its slots) with keys in [lo, hi) or outside it.
  void scatter_range(std::uint32_t* slot, std::size_t begin, std::size_t end, std::uint32_t lo, std::uint32_t hi,
                     bool inside);
  void end_sort();  // parts_ and key_ cut to the live molecules
  /// The work split of the parallel phases (move, sort, collide) from the sorted order (offsets_) into
  /// split_; false when there was none for the current mesh (the split then follows the molecule count).
  bool partition_threads() { return split_threads(split_, offsets_); }
  /// The first molecules of `split`'s cells in the sorted order (offsets_) into split.begin.
  void set_ranges_in_order(ThreadSplit& split) const;
  /// The split from the sorted order `offsets` (offsets_, or previous_offsets_ during a sort).
  bool split_threads(ThreadSplit& split, const std::vector<std::uint32_t>& offsets) const;
  /// A molecule's move in cell c against one of a single leapfrog sub-step (where the gas is collisional, all of
  /// them): the sub-steps KeplerMover::advance takes at a thermal molecule's rate (v^2 = 1.5 C0^2), at least one.
  double move_cost(std::uint32_t c) const;
  /// The molecules thread t works in a phase over n: its cells' of the sorted order, and for the last thread
  /// also those appended since the sort.
  static std::pair<std::size_t, std::size_t> thread_range(const ThreadSplit& split, int t, std::size_t n);
  /// cell * subcells + sub-cell of r (lo(cell) <= r < hi(cell)); a multiply, no division (hot path).
  std::uint32_t sort_key(std::uint32_t cell, double r) const {
    const auto S = static_cast<std::uint32_t>(config_.subcells);
    const auto sub = static_cast<std::uint32_t>((r - mesh_.lo(cell)) * sub_scale_[cell]);
    return cell * S + (sub < S ? sub : S - 1);
  }
  /// The sort (order_by_keys()) and the collisions in one parallel phase, the next move after them where
  /// nothing happens between the steps.
  void sort_collide_and_sample();
  bool probing() const { return phase_ == Phase::sampling && probes_.on(); }
  void trace_probes();
  void reset_window();
  void finish_batch();
  bool advance_transient();  // one step; true at a sub-window boundary
  bool advance_sampling();   // one step; true at a batch boundary
  bool fine_gas_settled() const;  // no coarse warm-up, or min_fine_time of full-resolution gas since its end
  void split_warmup();  // end of the coarse warm-up: every molecule split into warmup_split_
  void end_transient();
  static constexpr int max_sampling_restarts = 4;
  ProgressInfo progress_info() const;
  RunSummary summary();

  RunConfig config_;
  KeplerMover mover_;
  CollideVss collide_;
  ShellMesh mesh_;
  Particles parts_, scratch_;  // scratch_: the sort's input
  std::vector<std::uint32_t> offsets_;  // per sub-cell key: start index after sort
  std::vector<std::uint32_t> previous_offsets_;  // the sort before: kept during a sort (begin_sort())
  std::vector<std::uint32_t> key_;      // per molecule: cell * subcells + sub-cell, or dead
  std::vector<std::uint32_t> sort_keys_;  // the sort's input keys
  std::vector<double> sub_scale_;       // per cell: subcells / width
  std::vector<std::vector<std::uint32_t>> hist_;  // per thread, then the appended molecules': key counts (sort scratch)
  std::size_t appended_begin_ = 0;  // the first molecule appended since the move (the last count's)
  std::vector<std::vector<std::uint32_t>> share_count_;  // per thread: its molecules in each share of the prefix
  std::vector<std::pair<std::uint32_t, std::uint32_t>> count_range_;  // per thread: the live keys it has molecules in
  std::vector<NtcState> ntc_;
  ThreadSplit split_;          // the split of the phases
  ThreadSplit scatter_split_;  // the sort's: the split its counts were made over
  std::vector<ThreadSplit> split_in_order_;  // per thread: split_ with the ranges after a shared prefix
  std::vector<double> cell_move_cost_;      // per cell: move_cost()
  std::vector<double> cell_pair_factor_;    // per cell: NTC candidates / (molecules^2 majorant)
  std::unique_ptr<ThreadTeam> team_;    // config_.threads threads for the parallel phases of a step
  double step_seconds_ = 0;             // in step(), when the team is timed
  std::vector<Engine> streams_;         // one per thread
  Engine source_stream_;
  double weight_ = 0, dt_ = 0, dt_collision_time_ = 0, time_ = 0, inject_carry_ = 0;
  // Cell-local steps: cell c steps dt_ * 2^cell_level_[c] with molecules of weight cell_weight_[c] =
  // weight_ * 2^level; levels never decrease outward, so level k holds cells [level_begin_cell_[k], [k + 1]).
  std::vector<std::uint8_t> cell_level_;
  std::vector<double> cell_weight_;
  // Weight zones: cell c's molecules weigh 2^-cell_zone_[c] (zone_factor_) of their level's weight; zones
  // never decrease outward and the source cell is zone 0. Copies made by splitting in move(), per thread.
  std::vector<std::uint8_t> cell_zone_;
  std::vector<double> zone_factor_;
  std::vector<Particles> clones_;
  struct MoveTally {
    double escaped = 0, energy = 0, absorbed = 0;  // simulated molecules (zone-weighted), energy at infinity
    std::size_t molecules = 0;                     // molecules moved (the team's, all threads alike)
  };
  std::vector<MoveTally> move_tally_;  // per thread, from move_molecules()
  bool moved_ahead_ = false;           // this step's move was run in the previous step's collision phase
  std::vector<std::vector<std::uint32_t>> clone_keys_;
  std::vector<std::uint32_t> level_begin_cell_;
  Phase phase_ = Phase::transient;
  // tallies (simulated molecules)
  double emitted_ = 0, escaped_ = 0, absorbed_ = 0, escaped_energy_ = 0, collisions_ = 0, particle_steps_ = 0;
  // window / batch accumulation
  CellMoments window_, sampling_;
  double window_escaped_ = 0, window_energy_ = 0, window_time_ = 0;
  std::vector<double> sep_sum_, sep_count_;
  BatchSeries phi_batches_, energy_batches_;
  // Escape probes: launched during sampling only; their score per window, total tally and the real count's batches.
  EscapeProbes probes_;
  double window_probe_score_ = 0, window_probe_energy_ = 0;
  ProbeTally probe_tally_;
  BatchSeries direct_batches_;
  std::vector<double> batch_end_times_;
  std::vector<double> n_batch_sum_, n_batch_sq_, flux_batch_sum_, flux_batch_sq_;
  SteadyStateMonitor monitor_;
  SteadyVerdict verdict_;
  CellMoments last_window_;  // the current steadiness window (for the re-adaptation)
  bool remeshed_ = false, transient_steady_ = false, out_of_time_ = false, interrupted_ = false;
  bool batches_stationary_ = true;  // the two halves of the batch series agreed when sampling stopped
  int sampling_restarts_ = 0;       // samplings discarded because their halves disagreed
  double transient_time_ = 0, wall_before_ = 0;
  int warmup_split_ = 1;    // molecules per warm-up molecule still to come (1: warm-up over or none)
  double warmup_time_ = 0;  // simulated time at the end of the warm-up
  Profile profile_;
  std::vector<double> flux_err_, n_err_;
  std::vector<VelocityHistogram> histograms_;
  std::vector<std::uint32_t> histogram_cells_;
};

}  // namespace kinescape::dsmc
