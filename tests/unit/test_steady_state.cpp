#include "kinescape/dsmc/steady_state.hpp"

#include <doctest/doctest.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <functional>
#include <vector>

using doctest::Approx;
using kinescape::dsmc::SteadyStateMonitor;
using kinescape::dsmc::SteadyVerdict;
using kinescape::dsmc::SubWindow;

namespace {

// Sub-windows of 0.5 R0/C0, 8 to a window (4 R0/C0); Phi = weight_rate x escapes / time.
constexpr double sub_time = 0.5;
constexpr std::size_t per_window = 8;
constexpr double weight_rate = 0.25;
constexpr double escapes_per_sub = 1e4;  // Phi = 0.25 x 8e4 / 4 = 5000, Poisson error 0.35%
constexpr double phi = weight_rate * escapes_per_sub / sub_time;
// Three radial groups; the largest count's Poisson noise is 0.1%, so the 1% floor rules its comparisons.
const std::vector<double> group_sizes{1e6, 2e5, 5e4};

/// A synthetic run: the group contents as a function of the sub-window's mid time, group fluxes equal to
/// Phi times flux_factor[g], 1e-4 relative deterministic noise on both.
class Series {
 public:
  explicit Series(std::function<double(double)> content_shape, std::vector<double> flux_factor = {1, 1, 1},
                  std::function<double(int)> escapes = [](int) { return escapes_per_sub; })
      : shape_(std::move(content_shape)), flux_factor_(std::move(flux_factor)), escapes_(std::move(escapes)) {}

  SubWindow next() {
    const double mid = (count_ + 0.5) * sub_time;
    SubWindow s{sub_time, escapes_(count_), {}, {}, {}};
    for (std::size_t g = 0; g < group_sizes.size(); ++g) {
      s.group_flux.push_back(phi * flux_factor_[g] * (1 + noise_(rng_)));
      s.group_content.push_back(group_sizes[g] * shape_(mid) * (1 + noise_(rng_)));
      s.group_knudsen.push_back(knudsen);
    }
    ++count_;
    return s;
  }
  double knudsen = 0.5;  // l / r of every group: collisional unless a test says otherwise
  void feed(SteadyStateMonitor& m, int subs) {
    for (int k = 0; k < subs; ++k) m.add(next());
  }

 private:
  std::function<double(double)> shape_;
  std::vector<double> flux_factor_;
  std::function<double(int)> escapes_;
  int count_ = 0;
  boost::random::mt19937 rng_{17};
  boost::random::normal_distribution<double> noise_{0.0, 1e-4};
};

double constant(double) { return 1.0; }

}  // namespace

TEST_CASE("steady state: a stationary series is steady once the last half of the watched time holds 4 windows") {
  SteadyStateMonitor monitor(per_window, weight_rate);
  Series series(constant);
  series.feed(monitor, 7);
  CHECK_FALSE(monitor.window_complete());
  series.feed(monitor, 1);
  CHECK(monitor.window_complete());
  CHECK_FALSE(monitor.verdict().steady);  // one window: nothing to compare with
  series.feed(monitor, 1);
  CHECK_FALSE(monitor.window_complete());
  series.feed(monitor, 5 * per_window - 1);
  REQUIRE(monitor.window_complete());
  CHECK_FALSE(monitor.verdict().steady);  // 6 windows: 3 end in the last half, too few for a trend and its error
  series.feed(monitor, per_window);
  const SteadyVerdict v = monitor.verdict();
  CHECK(v.steady);
  // Phi from the count, its error Poisson: 5000 +- 0.25 sqrt(8e4) / 4.
  CHECK(v.phi == Approx(phi).epsilon(1e-12).scale(0));
  CHECK(v.phi_err == Approx(weight_rate * std::sqrt(8 * escapes_per_sub) / 4).epsilon(1e-12).scale(0));
  CHECK(v.phi_change == 0);  // constant escapes
  CHECK(v.max_flux_deviation < 1e-3);
  CHECK(v.max_content_change < 1e-3);
  CHECK(v.baseline == Approx(16.0).epsilon(1e-12).scale(0));  // the 4 windows of 4 R0/C0 ending after 14
  CHECK(v.describe().starts_with("4 pi r^2 n u within 0.0"));
}

TEST_CASE("steady state: a window without escapes is described without an infinite percentage") {
  SteadyVerdict v;
  v.max_flux_deviation = INFINITY;  // Phi = 0: no relative measure
  v.max_flux_deviation_sigma = 2.4;
  CHECK(v.describe().starts_with("4 pi r^2 n u within 2.4 sigma of Phi (no escape in the last window) everywhere"));
  CHECK(v.describe().find("inf") == std::string::npos);
}

TEST_CASE("steady state: a 10% linear rise over the watched time is caught on the long baseline only") {
  // 40 windows over 160 R0/C0; content C (1 + 0.1 t / 160). Consecutive windows differ by 0.25%, below the 1%
  // floor and below 3 sigma of the largest group's Poisson noise (3 sqrt(2) x 0.1% ~ 0.42%).
  const double watched = 40 * per_window * sub_time;
  const auto rise = [&](double t) { return 1 + 0.1 * t / watched; };
  SteadyStateMonitor monitor(per_window, weight_rate);
  Series series(rise);
  series.feed(monitor, 40 * per_window);
  const SteadyVerdict v = monitor.verdict();
  CHECK_FALSE(v.steady);
  // Phi and the fluxes pass: only the baseline fails.
  CHECK(std::abs(v.phi_change) <= 3 * v.phi_change_err);
  CHECK(v.max_flux_deviation < 0.01);
  // The line through the last half (20 windows, 80 R0/C0, mean mid time 120) rises by 0.1 x 80/160 over a
  // mean of 1 + 0.1 x 120/160.
  CHECK(v.baseline == Approx(80.0).epsilon(1e-9).scale(0));
  CHECK(v.max_content_change == Approx(0.1 * 80 / 160 / (1 + 0.1 * 120 / 160)).epsilon(0.02).scale(0));
  CHECK(v.max_content_change_sigma > 3);

  // In a gas with no collisional group (l / r >= 1 everywhere) the same rise does not hold the verdict.
  SteadyStateMonitor free_gas(per_window, weight_rate);
  Series rarefied(rise);
  rarefied.knudsen = 2;
  rarefied.feed(free_gas, 40 * per_window);
  CHECK(free_gas.verdict().steady);
  CHECK(free_gas.verdict().max_content_change == 0);
}

TEST_CASE("steady state: an exponential filling (tau = 20) becomes steady only late, within 1% of its end") {
  // Content C (1 - exp(-t/tau)) from an empty domain. The line through the last half of the watched time t
  // changes by about exp(-t/(2 tau)) - exp(-t/tau) across it: below the 1% floor from t ~ 9 tau on.
  const double tau = 20;
  SteadyStateMonitor monitor(per_window, weight_rate);
  Series series([&](double t) { return 1 - std::exp(-t / tau); });
  double first_steady = 0;
  bool stayed = true;
  for (int window = 1; window <= 50; ++window) {
    series.feed(monitor, per_window);
    const double t = window * per_window * sub_time;
    const bool steady = monitor.verdict().steady;
    if (t <= 4 * tau) CHECK_FALSE(steady);
    if (steady && first_steady == 0) first_steady = t;
    if (first_steady > 0 && !steady) stayed = false;
  }
  CHECK(first_steady >= 8 * tau);
  CHECK(first_steady <= 10 * tau);
  CHECK(std::exp(-first_steady / tau) < 0.01);  // the content is within 1% of its end state
  CHECK(stayed);
}

TEST_CASE("steady state: a group whose flux is 20% off Phi is not steady, one 0.5% off is within the 1% floor") {
  SteadyStateMonitor off(per_window, weight_rate);
  Series(constant, {1, 1.2, 1}).feed(off, 8 * per_window);
  const SteadyVerdict v = off.verdict();
  CHECK_FALSE(v.steady);
  CHECK(v.max_flux_deviation == Approx(0.2).epsilon(0.01).scale(0));
  CHECK(v.max_flux_deviation_sigma > 10);

  SteadyStateMonitor close(per_window, weight_rate);
  Series(constant, {1, 1.005, 1}).feed(close, 8 * per_window);
  CHECK(close.verdict().steady);
  CHECK(close.verdict().max_flux_deviation == Approx(0.005).epsilon(0.05).scale(0));
}

TEST_CASE("steady state: Phi's error is Poisson, and an empty window carries the error of one count") {
  // Escapes alternating 0 and 2e4 per sub-window: the count 8e4 fixes the error, not the sub-window scatter.
  SteadyStateMonitor bursty(per_window, weight_rate);
  Series(constant, {1, 1, 1}, [](int k) { return k % 2 ? 2 * escapes_per_sub : 0.0; }).feed(bursty, 8 * per_window);
  CHECK(bursty.verdict().phi == Approx(phi).epsilon(1e-12).scale(0));
  CHECK(bursty.verdict().phi_err == Approx(weight_rate * std::sqrt(8e4) / 4).epsilon(1e-12).scale(0));
  CHECK(bursty.verdict().steady);

  // Rare escape: windows of 4 and 1 counts in turn; the last two differ by less than 3 Poisson sigma,
  // sqrt(4 + 1) counts, and the quarters of the last half hold 5 counts each.
  SteadyStateMonitor rare(per_window, weight_rate);
  for (int k = 0; k < 64; ++k) {
    const int in_window = k % 8;
    const double escaped = ((k / 8) % 2 == 0 ? in_window < 4 : in_window == 0) ? 1.0 : 0.0;
    rare.add({sub_time, escaped, {2.5 * weight_rate / 4, 2.5 * weight_rate / 4}, {1e6, 2e5}, {0.5, 0.5}});
  }
  const SteadyVerdict r = rare.verdict();
  CHECK(r.phi == Approx(weight_rate / 4).epsilon(1e-12).scale(0));
  CHECK(r.phi_change == Approx(-3 * weight_rate / 4).epsilon(1e-12).scale(0));
  CHECK(r.phi_change_err == Approx(weight_rate * std::sqrt(5.0) / 4).epsilon(1e-12).scale(0));
  CHECK(r.steady);

  // No escapes while the groups carry an outward flux of 50 counts per window: Phi = 0 +- 1 count is not
  // a converged zero.
  SteadyStateMonitor empty(per_window, weight_rate);
  for (int k = 0; k < 64; ++k) empty.add({sub_time, 0.0, {50 * weight_rate / 4, 50 * weight_rate / 4}, {1e6, 2e5}, {0.5, 0.5}});
  const SteadyVerdict e = empty.verdict();
  CHECK(e.phi == 0);
  CHECK(e.phi_err == Approx(weight_rate / 4).epsilon(1e-12).scale(0));
  CHECK_FALSE(e.steady);
  CHECK(e.max_flux_deviation_sigma == Approx(50).epsilon(1e-12).scale(0));

  // A bound gas: no escapes and no net flux agree with Phi = 0 within the one-count error, so it is steady.
  SteadyStateMonitor bound(per_window, weight_rate);
  for (int k = 0; k < 64; ++k) bound.add({sub_time, 0.0, {0.0, 0.0}, {1e6, 2e5}, {0.5, 0.5}});
  CHECK(bound.verdict().steady);
  CHECK(bound.verdict().max_flux_deviation_sigma == 0);
}

TEST_CASE("steady state: restart_windows() at the re-mesh needs two new windows but keeps the long baseline") {
  // A stationary gas: not steady one window after the restart, steady after two.
  SteadyStateMonitor still(per_window, weight_rate);
  Series flat(constant);
  flat.feed(still, 8 * per_window);
  REQUIRE(still.verdict().steady);
  still.restart_windows();
  CHECK_FALSE(still.window_complete());
  flat.feed(still, per_window);
  CHECK_FALSE(still.verdict().steady);
  flat.feed(still, per_window);
  CHECK(still.verdict().steady);
  // The 10% rise of the test above, restarted after 38 windows: the two new windows agree with each other,
  // and only the baseline from before the restart shows the drift.
  const double watched = 40 * per_window * sub_time;
  SteadyStateMonitor rising(per_window, weight_rate);
  Series rise([&](double t) { return 1 + 0.1 * t / watched; });
  rise.feed(rising, 38 * per_window);
  rising.restart_windows();
  rise.feed(rising, 2 * per_window);
  const SteadyVerdict v = rising.verdict();
  CHECK_FALSE(v.steady);
  CHECK(v.baseline > 30);
  CHECK(v.max_content_change > 0.015);
}

TEST_CASE("steady state: after a warm-up split the full-resolution gas is watched afresh at its own weight") {
  // A stationary coarse gas split into 4: 4x the molecules and escapes at 1/4 the weight, so Phi is unchanged;
  // not steady until the fine gas alone has 7 windows (4 of them in the last half of its watched time).
  SteadyStateMonitor monitor(per_window, weight_rate);
  Series(constant).feed(monitor, 38 * per_window);
  REQUIRE(monitor.verdict().steady);
  monitor.split(4);
  CHECK_FALSE(monitor.window_complete());
  Series fine([](double) { return 4.0; }, {1, 1, 1}, [](int) { return 4 * escapes_per_sub; });
  fine.feed(monitor, 6 * per_window);
  CHECK_FALSE(monitor.verdict().steady);
  fine.feed(monitor, per_window);
  const SteadyVerdict v = monitor.verdict();
  CHECK(v.steady);
  CHECK(v.phi == Approx(phi).epsilon(1e-12).scale(0));
  CHECK(v.baseline == Approx(16.0).epsilon(1e-12).scale(0));
  // A fine gas still filling (the 10% rise per 160 R0/C0 of the test above, x 4) is caught on its own data.
  SteadyStateMonitor rising(per_window, weight_rate);
  Series(constant).feed(rising, 38 * per_window);
  rising.split(4);
  Series fine_rise([](double t) { return 4 * (1 + 0.1 * t / 40); }, {1, 1, 1}, [](int) { return 4 * escapes_per_sub; });
  fine_rise.feed(rising, 8 * per_window);
  CHECK_FALSE(rising.verdict().steady);
}
