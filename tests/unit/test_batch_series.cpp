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
