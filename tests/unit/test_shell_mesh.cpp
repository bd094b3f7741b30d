// ShellMesh: the binned look-up (the mover's hot path) must name the same cell as bisection.
#include "kinescape/dsmc/random.hpp"
#include "kinescape/dsmc/shell_mesh.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using namespace kinescape::dsmc;

namespace {

/// Fraction of random radii in [1, r1) where locate() and find() disagree (0 expected).
double disagreement(const ShellMesh& mesh, int samples) {
  Engine rng = make_stream(7, 1);
  int wrong = 0;
  for (int k = 0; k < samples; ++k) {
    const double r = std::min(1 + (mesh.r1() - 1) * uniform_open(rng), std::nextafter(mesh.r1(), 0.0));
    wrong += mesh.locate(r) != mesh.find(r);
  }
  // Every edge and the doubles on either side of it, where rounding in the bin index would show.
  for (double e : mesh.edges()) {
    for (double r : {std::nextafter(e, 0.0), e, std::nextafter(e, INFINITY)}) {
      if (!(r >= 1 && r < mesh.r1())) continue;
      wrong += mesh.locate(r) != mesh.find(r);
    }
  }
  return static_cast<double>(wrong);
}

}  // namespace

TEST_CASE("locate agrees with bisection on a mesh graded like a dense source layer") {
  MeshRules rules;
  rules.lambda0 = 10;
  rules.kn0 = 1e-3;
  rules.r1 = 12;
  const ShellMesh mesh = ShellMesh::build(rules, [](double r) { return std::exp(-10 * (1 - 1 / r)); }, [](double) { return 1.0; });
  REQUIRE(mesh.cells() > 100);
  CHECK(disagreement(mesh, 200000) == 0);
}

TEST_CASE("locate agrees with bisection where the bin count is capped (cells far narrower than a bin)") {
  // 8 Mi cells' worth of span in the narrowest one: more than the 4 Mi bin cap, so a bin spans several cells.
  std::vector<double> edges{1.0};
  for (int k = 1; k <= 50; ++k) edges.push_back(1 + 1e-7 * k);
  edges.push_back(2.0);
  edges.push_back(3.0);
  const ShellMesh mesh(edges);
  CHECK(disagreement(mesh, 200000) == 0);
}
