#include "kinescape/dsmc/steady_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kinescape::dsmc {

namespace {

/// Mean and standard error of the mean of v(i) over [begin, begin + m).
template <class F>
std::pair<double, double> mean_and_error(std::size_t begin, std::size_t m, F v) {
  double s = 0, s2 = 0;
  for (std::size_t i = begin; i < begin + m; ++i) {
    s += v(i);
    s2 += v(i) * v(i);
  }
  const double n = static_cast<double>(m), mean = s / n;
  return {mean, std::sqrt(std::max(0.0, s2 / n - mean * mean) / (n - 1))};
}

/// |a - b| within max(1% of a, 3 combined sigma).
bool agree(double a, double a_err, double b, double b_err) {
  return std::abs(a - b) <= std::max(0.01 * std::abs(a), 3 * std::hypot(a_err, b_err));
}

}  // namespace

WindowRecord SteadyStateMonitor::record(std::size_t begin) const {
  WindowRecord w;
  double n = 0, t = 0;
  for (std::size_t i = begin; i < begin + per_window_; ++i) {
    n += subs_[i].escaped;
    t += subs_[i].time;
  }
  // Poisson error; an empty window still carries the uncertainty of one count.
  w.time = t;
  w.escaped = n;
  w.phi = scale_ * n / t;
  w.phi_err = scale_ * std::sqrt(std::max(n, 1.0)) / t;
  const std::size_t groups = subs_[begin].group_content.size();
  for (std::size_t g = 0; g < groups; ++g) {
    w.content.push_back(mean_and_error(begin, per_window_, [&](std::size_t i) { return subs_[i].group_content[g]; }).first);
    double knudsen = 0;
    for (std::size_t i = begin; i < begin + per_window_; ++i)
      knudsen = std::max(knudsen, g < subs_[i].group_knudsen.size() ? subs_[i].group_knudsen[g] : INFINITY);
    w.knudsen.push_back(knudsen);
  }
  return w;
}

std::vector<const WindowRecord*> SteadyStateMonitor::windows_ending_in(double from, double to) const {
  std::vector<const WindowRecord*> in;
  // A relative margin so that a window ending exactly at `to` (a sum of equal durations) counts, one
  // ending exactly at `from` does not.
  const double eps = 1e-9 * clock_;
  for (const auto& w : history_)
    if (w.end_time > from + eps && w.end_time <= to + eps) in.push_back(&w);
  return in;
}

std::pair<double, double> SteadyStateMonitor::pooled_phi(const std::vector<const WindowRecord*>& in) const {
  double n = 0, t = 0;
  for (const auto* w : in) {
    n += w->escaped;
    t += w->time;
  }
  return {scale_ * n / t, scale_ * std::sqrt(std::max(n, 1.0)) / t};
}

SteadyStateMonitor::Trend SteadyStateMonitor::content_trend(const std::vector<const WindowRecord*>& in, std::size_t g) {
  // Least-squares line through the window means against their mid times; its slope's error from the
  // residuals, widened by sqrt((1 + rho)/(1 - rho)) for their lag-1 autocorrelation rho (molecules that stay
  // in an exospheric group for many windows make neighbouring windows alike), and at least the error the
  // count's Poisson noise alone would give (the variance of a count is its mean; measured: a collisionless
  // gas at lambda0 = 5 scatters less around the line than that over 10 windows, and the residual error
  // alone then fails a stationary gas at 6 sigma).
  const auto m = static_cast<double>(in.size());
  const auto mid = [](const WindowRecord* w) { return w->end_time - w->time / 2; };
  double tm = 0, cm = 0;
  for (const auto* w : in) {
    tm += mid(w) / m;
    cm += w->content[g] / m;
  }
  double stt = 0, stc = 0;
  for (const auto* w : in) {
    stt += (mid(w) - tm) * (mid(w) - tm);
    stc += (mid(w) - tm) * (w->content[g] - cm);
  }
  const double slope = stc / stt;
  std::vector<double> res;
  for (const auto* w : in) res.push_back(w->content[g] - cm - slope * (mid(w) - tm));
  double ss = 0, lag = 0;
  for (std::size_t i = 0; i < res.size(); ++i) {
    ss += res[i] * res[i];
    if (i > 0) lag += res[i] * res[i - 1];
  }
  const double rho = ss > 0 ? std::clamp(lag / ss, 0.0, 0.9) : 0.0;
  const double variance = std::max(ss / (m - 2) * (1 + rho) / (1 - rho), cm);
  const double slope_err = std::sqrt(variance / stt);
  const double span = in.back()->end_time - (in.front()->end_time - in.front()->time);
  return {cm, slope * span, slope_err * span};
}

void SteadyStateMonitor::split(double factor) {
  restart_windows();
  history_.clear();
  clock_ = 0;
  scale_ /= factor;
}

void SteadyStateMonitor::add(SubWindow sub) {
  clock_ += sub.time;
  subs_.push_back(std::move(sub));
  while (subs_.size() > 2 * per_window_) subs_.pop_front();
  // The history holds consecutive, non-overlapping windows (the verdict slides by one sub-window).
  if (++since_record_ == per_window_) {
    history_.push_back(record(subs_.size() - per_window_));
    history_.back().end_time = clock_;
    since_record_ = 0;
  }
}

SteadyVerdict SteadyStateMonitor::verdict() const {
  SteadyVerdict v;
  if (subs_.size() < 2 * per_window_) return v;
  const WindowRecord previous = record(0), last = record(per_window_);
  v.phi = last.phi;
  v.phi_err = last.phi_err;
  v.phi_change = last.phi - previous.phi;
  v.phi_change_err = std::hypot(last.phi_err, previous.phi_err);
  const bool phi_stationary = agree(last.phi, last.phi_err, previous.phi, previous.phi_err);

  bool flux_uniform = true;
  const std::size_t groups = subs_.back().group_flux.size();
  for (std::size_t g = 0; g < groups; ++g) {
    // A group without gas in some sub-window (an expanding front, a sparse exosphere) has no flux to test.
    bool filled = true;
    for (std::size_t i = per_window_; i < 2 * per_window_; ++i) filled = filled && std::isfinite(subs_[i].group_flux[g]);
    if (!filled) continue;
    const auto [mean, sem] = mean_and_error(per_window_, per_window_, [&](std::size_t i) { return subs_[i].group_flux[g]; });
    const double sigma = std::hypot(sem, last.phi_err);
    const double dev = std::abs(mean - last.phi);
    v.max_flux_deviation = std::max(v.max_flux_deviation, last.phi > 0 ? dev / last.phi : INFINITY);
    v.max_flux_deviation_sigma = std::max(v.max_flux_deviation_sigma, sigma > 0 ? dev / sigma : INFINITY);
    if (!agree(mean, sem, last.phi, last.phi_err)) flux_uniform = false;
  }

  // Long baseline: over the last half of the watched time, Phi in its second quarter against its first,
  // and the trend of every group's content (at least min_trend_windows windows for a line and its error).
  const auto half = windows_ending_in(0.5 * clock_, clock_);
  bool settled = half.size() >= min_trend_windows;
  if (settled) {
    v.baseline = clock_ - (half.front()->end_time - half.front()->time);
    const auto [phi_recent, phi_recent_err] = pooled_phi(windows_ending_in(0.75 * clock_, clock_));
    const auto [phi_before, phi_before_err] = pooled_phi(windows_ending_in(0.5 * clock_, 0.75 * clock_));
    v.baseline_phi_change = phi_recent > 0 ? (phi_recent - phi_before) / phi_recent : 0;
    if (!agree(phi_recent, phi_recent_err, phi_before, phi_before_err)) settled = false;
    // A gas with no collisional group (l / r < 1) is free-molecular throughout: nothing below its orbits
    // to act back on, so their slow filling through rare collisions does not decide Phi.
    bool collisional = false;
    for (double kn : half.back()->knudsen) collisional = collisional || kn < 1;
    for (std::size_t g = 0; collisional && g < half.back()->content.size(); ++g) {
      const Trend t = content_trend(half, g);
      const double change = std::abs(t.change);
      v.max_content_change = std::max(v.max_content_change, t.mean > 0 ? change / t.mean : INFINITY);
      v.max_content_change_sigma = std::max(v.max_content_change_sigma, t.change_err > 0 ? change / t.change_err : INFINITY);
      if (change > std::max(0.01 * t.mean, 3 * t.change_err)) settled = false;
    }
  }
  v.steady = phi_stationary && flux_uniform && settled;
  return v;
}

std::string SteadyVerdict::describe() const {
  // With no escape in the last window (rare escape, an early check) Phi = 0 has no relative measure.
  char flux[96];
  if (std::isfinite(max_flux_deviation))
    std::snprintf(flux, sizeof flux, "within %.2f%% (%.1f sigma) of Phi", 100 * max_flux_deviation,
                  max_flux_deviation_sigma);
  else
    std::snprintf(flux, sizeof flux, "within %.1f sigma of Phi (no escape in the last window)",
                  max_flux_deviation_sigma);
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "4 pi r^2 n u %s everywhere; Phi/Phi00 = %.4g +- %.2g, change "
                "over the last window %.2g +- %.2g; over the last %.3g R0/C0 Phi changed by %.2f%% (second quarter "
                "against first) and the trend of the gas content of the radial groups is at most %.2f%% (%.1f sigma)",
                flux, phi, phi_err, phi_change, phi_change_err, baseline, 100 * baseline_phi_change,
                100 * max_content_change, max_content_change_sigma);
  return buf;
}

}  // namespace kinescape::dsmc
