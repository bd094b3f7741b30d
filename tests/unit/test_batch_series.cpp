#include "kinescape/dsmc/simulation.hpp"

#include <doctest/doctest.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cmath>

using kinescape::dsmc::BatchSeries;

namespace {

/// 200 batches of mean 1 and scatter 0.05, plus `step` added to the second half.
BatchSeries series(double step) {
  boost::random::mt19937 rng(5);
  boost::random::normal_distribution<double> noise(0.0, 0.05);
  BatchSeries s;
  for (int i = 0; i < 200; ++i) s.values.push_back(1 + noise(rng) + (i >= 100 ? step : 0.0));
  return s;
}

}  // namespace

TEST_CASE("batch series: the halves of a stationary series agree within their error, a 3% step does not") {
  // Each half's mean has error 0.05 / sqrt(100) = 0.005, the difference sqrt(2) x 0.005 = 0.0071.
  const auto [flat, flat_err] = series(0.0).half_difference();
  CHECK(flat_err == doctest::Approx(0.0071).epsilon(0.2).scale(0));
  CHECK(std::abs(flat) < 2 * flat_err);  // what Simulation requires before it accepts a sampling
  const auto [step, step_err] = series(0.03).half_difference();
  CHECK(step == doctest::Approx(0.03 + flat).epsilon(1e-9).scale(0));
  CHECK(std::abs(step) > 2 * step_err);  // the sampling would be discarded and restarted
}

TEST_CASE("batch series: fewer than four batches leave the halves' difference without a finite error") {
  BatchSeries s;
  s.values = {1.0, 1.1, 0.9};
  CHECK_FALSE(std::isfinite(s.half_difference().second));
}

TEST_CASE("batch series: a correlation spanning many batches widens the error to the blocked one") {
  // White noise (0.05) on slow plateaus 16 batches long (0.02): lag-1 correlation only ~0.13, as measured with
  // cell-local steps, yet the plateaus dominate the error of the mean: sqrt(0.05^2 / 512 + 0.02^2 / 32) = 0.0042,
  // against the AR(1) estimate ~0.0027. Blocks of 16 and 32 batches see the plateaus.
  boost::random::mt19937 rng(7);
  boost::random::normal_distribution<double> noise(0.0, 1.0);
  BatchSeries slow, white;
  for (int plateau = 0; plateau < 32; ++plateau) {
    const double level = 0.02 * noise(rng);
    for (int i = 0; i < 16; ++i) slow.values.push_back(1 + level + 0.05 * noise(rng));
  }
  for (int i = 0; i < 512; ++i) white.values.push_back(1 + 0.05 * noise(rng));
  const double rho = slow.lag1_autocorrelation();
  double s2 = 0;
  for (double v : slow.values) s2 += (v - slow.mean()) * (v - slow.mean());
  const double ar1 = std::sqrt(s2 / 511 / 512) * std::sqrt((1 + rho) / (1 - rho));
  CHECK(ar1 < 0.8 * 0.0042);  // what the AR(1) factor alone would report
  // 30%: an error estimated from 32 blocks is itself uncertain by 1 / sqrt(2 x 31) = 13%, and the largest of the
  // several block sizes lies above a single one.
  CHECK(slow.standard_error() == doctest::Approx(0.0042).epsilon(0.3).scale(0));
  // Independent batches: the blocked errors scatter around the plain one (0.05 / sqrt(512) = 0.0022), and the
  // largest of them stays close to it.
  CHECK(white.standard_error() == doctest::Approx(0.0022).epsilon(0.3).scale(0));
}

TEST_CASE("batch series: the running sums give the error and autocorrelation of a direct two-pass computation") {
  // 1000 AR(1) values (rho = 0.5) around 1e-4 with a 30% scatter, as escape-rate batches are: the running sums
  // must agree with the textbook formulas to round-off, asked after every value, after clear() and after
  // values were shortened directly.
  boost::random::mt19937 rng(11);
  boost::random::normal_distribution<double> noise(0.0, 1.0);
  BatchSeries s;
  const auto direct = [](const std::vector<double>& v) {
    const auto n = static_cast<double>(v.size());
    double m = 0;
    for (double x : v) m += x / n;
    double s2 = 0, lag = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      s2 += (v[i] - m) * (v[i] - m);
      if (i + 1 < v.size()) lag += (v[i] - m) * (v[i + 1] - m);
    }
    const double rho = lag / s2, plain = std::sqrt(s2 / (n - 1) / n);
    double error = plain * std::sqrt((1 + std::clamp(rho, 0.0, 0.9)) / (1 - std::clamp(rho, 0.0, 0.9)));
    for (std::size_t block = 2; v.size() / block >= 12; block *= 2) {
      std::vector<double> means;
      for (std::size_t b = 0; b + block <= v.size(); b += block) {
        double sum = 0;
        for (std::size_t i = b; i < b + block; ++i) sum += v[i];
        means.push_back(sum / static_cast<double>(block));
      }
      const auto nb = static_cast<double>(means.size());
      double mb = 0, sb = 0;
      for (double x : means) mb += x / nb;
      for (double x : means) sb += (x - mb) * (x - mb);
      error = std::max(error, std::sqrt(sb / (nb - 1) / nb));
    }
    return std::pair{rho, error};
  };
  double y = 0;
  for (int i = 0; i < 1000; ++i) {
    y = 0.5 * y + 0.3 * std::sqrt(0.75) * noise(rng);
    s.values.push_back(1e-4 * (1 + y));
    if (i >= 2 && (i % 97 == 0 || i == 999)) {
      const auto [rho, error] = direct(s.values);
      CHECK(s.lag1_autocorrelation() == doctest::Approx(rho).epsilon(1e-9).scale(0));
      CHECK(s.standard_error() == doctest::Approx(error).epsilon(1e-9).scale(0));
    }
  }
  const double full = s.standard_error();
  CHECK(s.lag1_autocorrelation() == doctest::Approx(0.5).epsilon(0.2).scale(0));  // the AR(1) it was made with
  s.values.resize(300);
  CHECK(s.standard_error() == doctest::Approx(direct(s.values).second).epsilon(1e-9).scale(0));
  CHECK(s.standard_error() > full);  // fewer values, larger error: the sums did start again
  s.clear();
  s.values = {1.0, 1.2, 0.8, 1.1};
  CHECK(s.standard_error() == doctest::Approx(direct(s.values).second).epsilon(1e-12).scale(0));
}
