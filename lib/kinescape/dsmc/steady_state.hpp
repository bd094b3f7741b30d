#pragma once
// Steady-state test (the paper's criterion, made statistical): over the last window the number
// flux 4 pi r^2 n u agrees with the escape rate Phi everywhere in the domain, and Phi agrees with
// the previous window, each within max(1%, 3 sigma). Sigma comes from the scatter of sub-windows
// (flux) and from Poisson counting (escapes), so rare escape at large lambda0 is not mistaken for
// a converged zero.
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
};

struct SteadyVerdict {
  bool steady = false;
  double phi = 0, phi_err = 0;        // last window
  double phi_change = 0, phi_change_err = 0;
  double max_flux_deviation = 0;      // max over groups |F_g/Phi - 1|
  double max_flux_deviation_sigma = 0;  // the same in combined standard errors
  std::string describe() const;
};

class SteadyStateMonitor {
 public:
  /// `per_window` sub-windows make one window; `weight_rate` converts simulated escapes per unit
  /// time to Phi/Phi00 (weight / Phi00).
  SteadyStateMonitor(std::size_t per_window = 8, double weight_rate = 1) : per_window_(per_window), scale_(weight_rate) {}
  void add(SubWindow sub);
  bool window_complete() const { return !subs_.empty() && subs_.size() % per_window_ == 0; }
  /// Verdict on the last two complete windows (steady = false until two exist).
  SteadyVerdict verdict() const;
  void clear() { subs_.clear(); }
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
    }
  }

 private:
  std::size_t per_window_;
  double scale_;
  std::deque<SubWindow> subs_;
};

}  // namespace kinescape::dsmc
