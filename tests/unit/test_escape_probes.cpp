// Escape probes: where they are launched and the weight window they follow (escape_probes.hpp).
#include "kinescape/dsmc/escape_probes.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace kinescape::dsmc;

namespace {

constexpr double lambda0 = 10, kn0 = 0.01;

/// A barometric profile at T0 on 60 uniform cells over [1, 4].
Profile barometric(const ShellMesh& mesh, double scale = 1) {
  Profile p;
  for (std::uint32_t c = 0; c < mesh.cells(); ++c) {
    p.r.push_back(mesh.center(c));
    p.n.push_back(scale * std::exp(-lambda0 * (1 - 1 / mesh.center(c))));
    p.T.push_back(1);
  }
  return p;
}

ShellMesh uniform_mesh() {
  std::vector<double> edges;
  for (int k = 0; k <= 60; ++k) edges.push_back(1 + 3.0 * k / 60);
  return ShellMesh(edges);
}

/// l / H in cell c of the barometric profile.
double knudsen(const Profile& p, std::uint32_t c) { return kn0 / p.n[c] / (p.r[c] * p.r[c] / lambda0); }

}  // namespace

TEST_CASE("the launch radius is the first cell with l >= depth H and the window weight follows n up to the exobase") {
  const ShellMesh mesh = uniform_mesh();
  const Profile p = barometric(mesh);
  const int per_molecule = 32;
  EscapeProbes probes(per_molecule, 0, true, 1, 1);
  probes.place(p, mesh, lambda0, kn0, 0.25);
  REQUIRE(probes.on());
  std::uint32_t launch = 0, exobase = 0;
  while (knudsen(p, launch) < 0.25) ++launch;
  while (knudsen(p, exobase) < 1) ++exobase;
  REQUIRE(launch > 1);
  REQUIRE(exobase > launch + 3);
  CHECK(probes.radius() == mesh.lo(launch));
  CHECK(std::isinf(probes.window_weight(launch - 1, -lambda0)));  // below: no probes
  for (std::uint32_t c = launch; c < mesh.cells(); ++c) {
    const double expected = (c < exobase ? p.n[c] / p.n[exobase] : 1.0) / per_molecule;
    for (double e2 : {-lambda0, -1.0, 0.5})  // no energy window: the same weight at any energy
      CHECK(probes.window_weight(c, e2) == doctest::Approx(expected).epsilon(1e-12).scale(0));
  }
}

TEST_CASE("the energy window divides the weight by the Boltzmann factor from K kT below zero energy up to zero") {
  const ShellMesh mesh = uniform_mesh();
  Profile p = barometric(mesh);
  for (double& T : p.T) T = 0.8;  // 2 kT / m = 0.8 C0^2 at the exobase
  const double K = 6;
  EscapeProbes plain(32, 0, true, 1, 1), split(32, K, true, 1, 1);
  plain.place(p, mesh, lambda0, kn0, 0.25);
  split.place(p, mesh, lambda0, kn0, 0.25);
  REQUIRE(split.on());
  const std::uint32_t c = mesh.locate(2.0);
  const double w = plain.window_weight(c, 0);
  CHECK(split.window_weight(c, -lambda0) == doctest::Approx(w).epsilon(1e-12).scale(0));     // below -K kT: none
  CHECK(split.window_weight(c, -K * 0.8) == doctest::Approx(w).epsilon(1e-12).scale(0));
  CHECK(split.window_weight(c, -2 * 0.8) == doctest::Approx(w * std::exp(-4)).epsilon(1e-12).scale(0));
  CHECK(split.window_weight(c, 0) == doctest::Approx(w * std::exp(-K)).epsilon(1e-12).scale(0));
  CHECK(split.window_weight(c, 3) == doctest::Approx(w * std::exp(-K)).epsilon(1e-12).scale(0));  // at most e^K
}

TEST_CASE("a profile collisional up to R1 leaves the probes off") {
  const ShellMesh mesh = uniform_mesh();
  EscapeProbes probes(32, 0, true, 1, 1);
  probes.place(barometric(mesh, 1e6), mesh, lambda0, kn0, 0.25);
  CHECK_FALSE(probes.on());
  CHECK(probes.radius() == 0);
}

TEST_CASE("without collisions every probe with positive energy escapes and no other, its thin-gas flight merged") {
  // With the energy window too: it splits an unbound probe at its launch and never roulettes it (its energy
  // stays, and the height window only falls outward), so its copies' weights still add up to exactly 1. At
  // K = 16 an unbound probe wants ~10^8 copies: the launch's copy budget cuts the split, the weights still add up.
  for (const double K : {0.0, 8.0, 16.0}) {
    CAPTURE(K);
    const ShellMesh mesh = uniform_mesh();
    EscapeProbes probes(8, K, false, 1, 1);
    probes.place(barometric(mesh), mesh, lambda0, kn0, 0.25);
    REQUIRE(probes.on());
    // An empty gas: the probes fly their orbits, split by the window as they rise.
    const Particles none;
    const std::vector<std::uint32_t> offsets(mesh.cells() * 2 + 1, 0);
    const std::vector<double> cell_weight(mesh.cells(), 1);
    const std::vector<NtcState> ntc(mesh.cells(), NtcState{1});
    const std::vector<std::uint8_t> levels(mesh.cells(), 0);
    const GasSnapshot gas{none, offsets, mesh, cell_weight, ntc, 2, 0.01, levels};
    const KeplerMover mover{lambda0 / 2};  // GM = lambda0 C0^2 / 2 in R0 C0^2
    const double r = probes.radius() * (1 + 1e-9);
    int unbound = 0, launched = 0;
    for (double vr = 0.5; vr < 6; vr += 0.25)
      for (double vt : {0.0, 0.7, 2.0}) {
        probes.launches(0).push_back({r, vr, vt, 0});
        ++launched;
        if (vr * vr + vt * vt - 2 * mover.gm / r > 0) ++unbound;
      }
    REQUIRE(unbound > 3);
    REQUIRE(unbound < launched - 3);
    ThreadTeam team(1);
    const ProbeTally tally = probes.trace(gas, CollideVss(1.0), mover, team, 0);
    CHECK(tally.launches == launched);
    CHECK(tally.score == doctest::Approx(unbound).epsilon(1e-9).scale(0));
    CHECK(tally.score2 == doctest::Approx(unbound).epsilon(1e-9).scale(0));  // each launch scores 1 or 0
    // Flights of ~100 gas steps each (dt = 0.01), flown in a few long moves (the trials of halved stretches
    // included): step by step they would take over 100 moves each.
    CHECK(tally.steps < 16 * launched);
    CHECK(tally.stretched > 2000);
    CHECK(tally.most_splits <= static_cast<double>(EscapeProbes::max_launch_copies));
    CHECK((tally.split_cut > 0) == (K == 16));
  }
}
