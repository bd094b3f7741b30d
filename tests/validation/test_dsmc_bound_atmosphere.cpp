// lambda0 = 10, Kn0 = 0.01: a gravitationally bound, nearly isothermal atmosphere below the exobase.
#include "kinescape/analytic/barometric.hpp"
#include "kinescape/analytic/exobase.hpp"
#include "kinescape/dsmc/simulation.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace kinescape;

TEST_CASE("below the exobase n(r) is barometric and T ~ T0, and the number flux is uniform within its error") {
  dsmc::RunConfig c;
  c.lambda0 = 10;
  c.kn0 = 0.01;
  c.r1 = 6;
  c.particles_per_cell = 400;
  c.target_error = 0.2;  // the profile, not the (rare) escape, is under test here
  // One crossing, not the default slow_fill_time: the layer below the exobase settles within it, while the
  // exosphere whose filling the default waits for only moves the escape rate (31 s instead of 117 s here).
  c.min_transient = 2 + (c.r1 - 1);
  c.min_batches = 20;
  c.seed = 3;
  c.threads = 2;
  dsmc::Simulation sim(c);
  const auto s = sim.run();
  REQUIRE(s.steady);
  const auto& p = sim.profile();
  std::vector<double> r, n, T;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.n[i] > 0) {
      r.push_back(p.r[i]);
      n.push_back(p.n[i]);
      T.push_back(p.T[i]);
    }
  const auto exo = analytic::find_exobase(r, n, T, c.lambda0, c.kn0);
  REQUIRE(exo.found);
  MESSAGE("exobase: ", exo.describe());
  // From half a scale height (H = r^2/lambda0 at T0) below the exobase down to R0 + a few mean free paths
  // (the Knudsen layer at the source is not barometric).
  const double r_top = exo.r - 0.5 * exo.r * exo.r / c.lambda0;
  int checked = 0;
  double worst_n = 0, worst_T = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (r[i] < 1 + 5 * c.kn0 || r[i] > r_top) continue;
    worst_n = std::max(worst_n, std::abs(n[i] / analytic::barometric_density(c.lambda0, r[i]) - 1));
    worst_T = std::max(worst_T, std::abs(T[i] - 1));
    ++checked;
  }
  MESSAGE("barometric range 1..", r_top, ": ", checked, " cells, worst |n/n_bar - 1| = ", worst_n,
          ", worst |T - 1| = ", worst_T);
  REQUIRE(checked >= 10);
  CHECK(worst_n < 0.05);  // "within a few percent": the source Knudsen layer and the onset of escape cooling
  CHECK(worst_T < 0.05);
  // 4 pi r^2 n u constant and equal to Phi: each cell within 4 batch-mean errors (combined).
  int outliers = 0, cells = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double err = std::hypot(sim.flux_error()[i], s.phi_err);
    if (!(sim.flux_error()[i] > 0)) continue;
    ++cells;
    outliers += std::abs(p.flux[i] - s.phi) > 4 * err;
  }
  MESSAGE("flux: ", outliers, " of ", cells, " cells beyond 4 sigma of Phi/Phi00 = ", s.phi, " +- ", s.phi_err);
  CHECK(outliers <= cells / 100 + 1);
}
