#include "kinescape/dsmc/steady_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kinescape::dsmc {

void SteadyStateMonitor::add(SubWindow sub) {
  subs_.push_back(std::move(sub));
  while (subs_.size() > 2 * per_window_) subs_.pop_front();
}

SteadyVerdict SteadyStateMonitor::verdict() const {
  SteadyVerdict v;
  if (subs_.size() < 2 * per_window_) return v;
  auto rate = [&](std::size_t begin) {
    double n = 0, t = 0;
    for (std::size_t i = begin; i < begin + per_window_; ++i) {
      n += subs_[i].escaped;
      t += subs_[i].time;
    }
    // Poisson error; an empty window still carries the uncertainty of one count.
    return std::pair{scale_ * n / t, scale_ * std::sqrt(std::max(n, 1.0)) / t};
  };
  const auto [phi_prev, err_prev] = rate(0);
  const auto [phi, err] = rate(per_window_);
  v.phi = phi;
  v.phi_err = err;
  v.phi_change = phi - phi_prev;
  v.phi_change_err = std::hypot(err, err_prev);
  const bool phi_stationary = std::abs(v.phi_change) <= std::max(0.01 * phi, 3 * v.phi_change_err);

  bool flux_uniform = true;
  const std::size_t groups = subs_.back().group_flux.size();
  const double m = static_cast<double>(per_window_);
  for (std::size_t g = 0; g < groups; ++g) {
    double s = 0, s2 = 0;
    for (std::size_t i = per_window_; i < 2 * per_window_; ++i) {
      s += subs_[i].group_flux[g];
      s2 += subs_[i].group_flux[g] * subs_[i].group_flux[g];
    }
    const double mean = s / m;
    const double sem = std::sqrt(std::max(0.0, s2 / m - mean * mean) / (m - 1));
    const double sigma = std::hypot(sem, err);
    const double dev = std::abs(mean - phi);
    v.max_flux_deviation = std::max(v.max_flux_deviation, phi > 0 ? dev / phi : INFINITY);
    v.max_flux_deviation_sigma = std::max(v.max_flux_deviation_sigma, sigma > 0 ? dev / sigma : INFINITY);
    if (dev > std::max(0.01 * phi, 3 * sigma)) flux_uniform = false;
  }
  v.steady = phi_stationary && flux_uniform;
  return v;
}

std::string SteadyVerdict::describe() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "4 pi r^2 n u within %.2f%% (%.1f sigma) of Phi everywhere; Phi/Phi00 = %.4g +- %.2g, change "
                "over the last window %.2g +- %.2g",
                100 * max_flux_deviation, max_flux_deviation_sigma, phi, phi_err, phi_change, phi_change_err);
  return buf;
}

}  // namespace kinescape::dsmc
