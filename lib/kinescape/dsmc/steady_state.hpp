#pragma once
// Steady-state test (the paper's criterion, made statistical): over the last window the number
// flux 4 pi r^2 n u agrees with the escape rate Phi everywhere in the domain, and Phi agrees with
// the previous window, each within max(1%, 3 sigma). Sigma comes from the scatter of sub-windows
// (flux) and from Poisson counting (escapes), so rare escape at large lambda0 is not mistaken for
// a converged zero.
// Bound and transitional atmospheres relax far more slowly than one window (a subsonic outflow fills
// the domain in ~R1/u, tens of R0/C0), so a drift of a few per cent per window can hide in the noise
// of two windows. Hence a third test on a long baseline, the last half of the time watched so far: a
// straight line fitted to every radial group's molecule count over its windows may change by at most
// max(1%, 3 sigma of the fit) across that half, and Phi over its second quarter agrees with Phi over the
// first within max(1%, 3 sigma, Poisson). An exponential relaxation with time constant tau passes only after
// ~7 tau, within ~1% of its end state. The exosphere takes part: at lambda0 = 10 (Kn0 = 3e-3, R1 = 12) the
// orbits whose periapsis lies above the exobase fill only through rare collisions, over
// ~100 R0/C0; as they fill, the exobase loses less energy, warms by 2%, and Phi rises by 40% (measured,
// see paper.md "Steady state and error bars"); the drift showed in groups with l / r > 10. Only a gas with
// no collisional group at all (l / r < 1 nowhere: Kn0 >~ 1) skips the content test: its satellite orbits fill
// for thousands of R0/C0 with nothing below to act back on (lambda0 = 1, Kn0 = 10: content +21% over 45 R0/C0
// at t = 86, while Phi/Phi00 = 0.744 +- 0.007 agrees with the collisionless 0.736).
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace kinescape::dsmc {

struct SubWindow {
  double time = 0;                  // simulated duration
  double escaped = 0;               // simulated escapes in it
  std::vector<double> group_flux;   // mean 4 pi r^2 n u per radial group, Phi00
  std::vector<double> group_content;  // number of simulated molecules per radial group (at its end)
  std::vector<double> group_knudsen;  // local Knudsen number l / r of each group
};

/// One complete window, kept for the long-baseline comparison.
struct WindowRecord {
  double end_time = 0;  // since the monitor began watching
  double time = 0;      // duration
  double escaped = 0;   // simulated escapes, at the current weight
  double phi = 0, phi_err = 0;
  std::vector<double> content;  // per radial group: mean number of simulated molecules
  std::vector<double> knudsen;  // per radial group: largest l / r over the window
};

struct SteadyVerdict {
  bool steady = false;
  double phi = 0, phi_err = 0;        // last window
  double phi_change = 0, phi_change_err = 0;
  double max_flux_deviation = 0;      // max over groups |F_g/Phi - 1|
  double max_flux_deviation_sigma = 0;  // the same in combined standard errors
  double baseline = 0;                  // the last half of the watched time (R0/C0)
  double baseline_phi_change = 0;       // relative change of Phi between its quarters
  double max_content_change = 0;        // max over groups of |fitted content change over it| / mean
  double max_content_change_sigma = 0;  // the same in standard errors of the fit
  std::string describe() const;
};

class SteadyStateMonitor {
 public:
  /// `per_window` sub-windows make one window; `weight_rate` converts simulated escapes per unit
  /// time to Phi/Phi00 (weight / Phi00).
  SteadyStateMonitor(std::size_t per_window = 8, double weight_rate = 1) : per_window_(per_window), scale_(weight_rate) {}
  void add(SubWindow sub);  // every per_window-th sub-window closes a window of the baseline history
  bool window_complete() const { return !subs_.empty() && subs_.size() % per_window_ == 0; }
  /// Verdict on the last two complete windows and the long baseline (steady = false until the last half of
  /// the watched time holds min_trend_windows windows).
  SteadyVerdict verdict() const;
  void rescale(double weight_rate) { scale_ = weight_rate; }
  /// The gas was split: every molecule became `factor` molecules of 1/factor the weight (so weight_rate is
  /// divided by it). The full-resolution gas is watched afresh (sub-windows, history and clock dropped): the
  /// warm-up already passed the long-baseline test over its own last half, and a coarse state that differs
  /// slightly from the fine one would otherwise keep the trend test failing until the split leaves the half
  /// (measured: lambda0 = 2, Kn0 = 0.01, R1 = 12 split at t = 830 R0/C0).
  void split(double factor);
  /// Start two fresh windows (after the mesh and step changed at the re-adaptation) but keep the
  /// long-baseline history and the clock: the gas is the same, and a slow drift that began before must
  /// still be seen (a full reset let bound atmospheres start sampling while still filling).
  void restart_windows() {
    subs_.clear();
    since_record_ = 0;
  }
  /// Checkpoint I/O with a Writer or Reader (see checkpoint.cpp).
  template <class IO>
  void serialize(IO& io) {
    std::uint64_t n = subs_.size();
    io.pod(n);
    subs_.resize(n);
    for (auto& s : subs_) {
      io.pod(s.time);
      io.pod(s.escaped);
      io.vec(s.group_flux);
      io.vec(s.group_content);
      io.vec(s.group_knudsen);
    }
    io.pod(clock_);
    io.pod(since_record_);
    std::uint64_t h = history_.size();
    io.pod(h);
    history_.resize(h);
    for (auto& w : history_) {
      io.pod(w.end_time);
      io.pod(w.time);
      io.pod(w.escaped);
      io.pod(w.phi);
      io.pod(w.phi_err);
      io.vec(w.content);
      io.vec(w.knudsen);
    }
  }

 private:
  std::size_t per_window_;
  double scale_;
  std::deque<SubWindow> subs_;
  std::vector<WindowRecord> history_;
  double clock_ = 0;  // time watched
  std::uint64_t since_record_ = 0;  // sub-windows since the last window went into the history

  WindowRecord record(std::size_t begin) const;  // the window of subs_[begin, begin + per_window_)
  static constexpr std::size_t min_trend_windows = 4;
  /// The windows of the history that ended in (from, to].
  std::vector<const WindowRecord*> windows_ending_in(double from, double to) const;
  /// Phi over these windows (escapes and time summed) and its Poisson error.
  std::pair<double, double> pooled_phi(const std::vector<const WindowRecord*>& windows) const;
  /// Mean of group g's content over the windows, and its change over their span from a straight-line fit
  /// with the fit's standard error.
  struct Trend {
    double mean, change, change_err;
  };
  static Trend content_trend(const std::vector<const WindowRecord*>& windows, std::size_t g);
};

}  // namespace kinescape::dsmc
