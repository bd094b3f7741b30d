// The escape table: interpolation checked against the functions a synthetic table is built from, the
// error estimate against the exact error of curved data, file round trip, run import and combination,
// reuse of finished runs, the Jeans extrapolation against an independent root and a known limit, and the
// regime boundaries against crossings worked out by hand.
#include "kinescape/analytic/barometric.hpp"
#include "kinescape/analytic/jeans.hpp"
#include "kinescape/bodies/escape_table.hpp"
#include "kinescape/bodies/regime.hpp"
#include "kinescape/version.hpp"
#include "kinescape/error.hpp"

#include <boost/math/tools/roots.hpp>
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

using namespace kinescape;
using namespace kinescape::bodies;
namespace fs = std::filesystem;

namespace {

/// A table whose ln(Phi/Phi00) is f(lambda0, log10 Kn0), relative error rel_err, Phi_J = Phi / 1.5.
EscapeTable synthetic(const std::vector<double>& lambdas, const std::vector<double>& kns,
                      const std::function<double(double, double)>& f, double rel_err = 0.02) {
  EscapeTable t;
  for (double l : lambdas)
    for (double k : kns) {
      TablePoint p;
      p.lambda0 = l;
      p.kn0 = k;
      p.phi = std::exp(f(l, std::log10(k)));
      p.phi_err = rel_err * p.phi;
      p.energy = 2 * p.phi;
      p.energy_err = 2 * p.phi_err;
      p.r_exo = 1.5;
      p.phi_jeans = p.phi / 1.5;
      p.steady = true;
      p.sources = {"synthetic"};
      t.points.push_back(p);
    }
  return t;
}

const std::vector<double> lambdas{0, 1, 3, 6};
const std::vector<double> kns{1e-3, 1e-2, 1e-1, 1};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

/// A fresh empty directory under the system's temporary directory.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("kinescape_test_escape_table_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// A hard-sphere collisional run's configuration at (lambda0, Kn0), the other fields at their defaults.
dsmc::RunConfig config_at(double lambda0, double kn0) {
  dsmc::RunConfig c;
  c.lambda0 = lambda0;
  c.kn0 = kn0;
  return c;
}

/// A run.json as io::run_record writes it (only the keys the table reads), for config c.
nlohmann::json fake_run(const dsmc::RunConfig& c, double phi, double phi_err, double batches = 20) {
  dsmc::RunConfig resolved = c;
  resolved.resolve();
  return {{"lambda0", c.lambda0}, {"kn0", c.kn0}, {"steady", true}, {"phi_over_phi00", phi},
          {"phi_over_phi00_err", phi_err}, {"energy_escape", 3 * phi}, {"energy_escape_err", 3 * phi_err},
          {"r_exo", 2.0}, {"phi_jeans_over_phi00", phi / 2}, {"batches", batches}, {"config", resolved.to_json()},
          {"engine_digest", kinescape::engine_digest}};
}

void write_run(const fs::path& dir, const nlohmann::json& run) {
  fs::create_directories(dir);
  std::ofstream(dir / "run.json") << run.dump(2);
}

}  // namespace

TEST_CASE("interpolation is exact for ln Phi bilinear in (lambda0, log10 Kn0), with zero curvature error") {
  const auto f = [](double l, double y) { return -0.2 - 0.7 * l + 0.3 * y + 0.05 * l * y; };
  const EscapeTable t = synthetic(lambdas, kns, f);
  for (const auto& [l, k] : {std::pair{2.2, 0.05}, std::pair{0.4, 3e-3}, std::pair{6.0, 1.0}, std::pair{3.0, 0.1}}) {
    CAPTURE(l);
    CAPTURE(k);
    const Interpolation v = t.interpolate(l, k);
    CHECK(v.phi == doctest::Approx(std::exp(f(l, std::log10(k)))).epsilon(1e-12).scale(0));
    CHECK(v.phi_jeans == doctest::Approx(v.phi / 1.5).epsilon(1e-12).scale(0));
    CHECK(v.energy == doctest::Approx(2 * v.phi).epsilon(1e-12).scale(0));
    CHECK(std::abs(v.interp_err_lambda0) <= 1e-12 * v.phi);
    CHECK(std::abs(v.interp_err_kn0) <= 1e-12 * v.phi);
    CHECK(v.steady);
  }
}

TEST_CASE("on curved data the error estimate is the exact interpolation error of a quadratic") {
  // ln Phi = -l^2/4 - 0.3 y^2: bilinear interpolation misses exactly (f''/2)(x - x0)(x - x1) along each
  // axis (both positive inside a cell for this concave f), which the quadratic third-node estimate recovers.
  const auto f = [](double l, double y) { return -0.25 * l * l - 0.3 * y * y; };
  const EscapeTable t = synthetic(lambdas, kns, f);
  const double l = 2.2, k = 0.05, y = std::log10(k);
  const Interpolation v = t.interpolate(l, k);
  const double along_lambda = 0.25 * (l - 1) * (3 - l);  // -(f_ll/2)(l - 1)(l - 3), f_ll = -1/2
  const double along_kn = 0.3 * (y + 2) * (-1 - y);     // -(f_yy/2)(y - y0)(y - y1), f_yy = -0.6, y0 = -2, y1 = -1
  CHECK(v.interp_err_lambda0 > 0);
  CHECK(v.interp_err_kn0 > 0);
  CHECK(v.interp_err_lambda0 / v.phi == doctest::Approx(along_lambda).epsilon(1e-9).scale(0));
  CHECK(v.interp_err_kn0 / v.phi == doctest::Approx(along_kn).epsilon(1e-9).scale(0));
  // The true error in ln Phi is the sum of the two terms.
  CHECK(f(l, y) - std::log(v.phi) == doctest::Approx(along_lambda + along_kn).epsilon(1e-9).scale(0));
  CHECK(v.err > v.stat_err);
  CHECK(v.err == doctest::Approx(std::hypot(v.stat_err, v.interp_err_lambda0, v.interp_err_kn0)).epsilon(1e-12).scale(0));
}

TEST_CASE("statistical errors propagate with the interpolation weights, and a two-node axis has no curvature estimate") {
  EscapeTable t;
  t.points = {TablePoint{0, 0.1, 1.0, 0.1, 2, 0.2, 1.5, 0.5, true, 1, {"a"}},
              TablePoint{1, 0.1, 4.0, 0.8, 8, 0.8, 1.5, 2.0, true, 1, {"b"}}};
  const Interpolation v = t.interpolate(0.25, 0.1);
  // ln Phi = 0.75 ln 1 + 0.25 ln 4; relative error sqrt(0.75^2 0.1^2 + 0.25^2 0.2^2).
  CHECK(v.phi == doctest::Approx(std::pow(4.0, 0.25)).epsilon(1e-12).scale(0));
  CHECK(v.stat_err / v.phi == doctest::Approx(std::sqrt(0.5625 * 0.01 + 0.0625 * 0.04)).epsilon(1e-12).scale(0));
  CHECK(std::isnan(v.interp_err_lambda0));
  CHECK(v.interp_err_kn0 == 0.0);  // a single Kn0: nothing is interpolated along it
  CHECK(v.err == v.stat_err);
  // At a node the interpolation returns the node.
  CHECK(t.interpolate(1, 0.1).phi == doctest::Approx(4.0).epsilon(1e-12).scale(0));
  CHECK(t.interpolate(1, 0.1).stat_err == doctest::Approx(0.8).epsilon(1e-12).scale(0));
}

TEST_CASE("outside the grid, or at a corner without escapes, interpolation refuses with the range") {
  EscapeTable t = synthetic(lambdas, kns, [](double l, double) { return -l; });
  CHECK(error_of([&] { t.interpolate(7, 0.1); }).find("lambda0 = 7 is outside the escape table") != std::string::npos);
  CHECK(error_of([&] { t.interpolate(7, 0.1); }).find("(accepted: 0 <= lambda0 <= 6)") != std::string::npos);
  CHECK(error_of([&] { t.interpolate(2, 1e-4); }).find("kn0 = 0.0001 is outside the escape table") !=
        std::string::npos);
  CHECK(error_of([&] { t.interpolate(2, 1e-4); }).find("(accepted: 0.001 <= kn0 <= 1)") != std::string::npos);
  CHECK(error_of([&] { t.interpolate(-1, 0.1); }).find("lambda0 = -1 is out of range") != std::string::npos);
  t.points.front().phi = 0;  // lambda0 = 0, Kn0 = 1e-3
  CHECK(error_of([&] { t.interpolate(0.5, 2e-3); }).find("has Phi/Phi00 = 0 (no escapes") != std::string::npos);
  CHECK_NOTHROW(t.interpolate(4, 0.5));  // cells without that corner still work
}

TEST_CASE("table.dat round trip keeps every column, NaN (no exobase), sources and provenance") {
  EscapeTable t = synthetic({0, 2}, {0.1, 1}, [](double l, double y) { return -l + 0.1 * y; });
  t.points[1].r_exo = std::nan("");
  t.points[1].phi_jeans = std::nan("");
  t.points[2].steady = false;
  t.points[3].runs = 2;
  t.points[3].sources = {"runs/l2_k1", "/abs/fig3/run"};
  t.provenance = {"kinescape 0.1.0 (git abc): kinescape table build --lambda0 0,2"};
  std::stringstream text;
  t.write(text);
  const EscapeTable back = EscapeTable::parse(text, "round-trip");
  REQUIRE(back.points.size() == 4);
  CHECK(back.provenance == t.provenance);
  for (const auto& p : t.points) {
    const TablePoint* q = back.find(p.lambda0, p.kn0);
    REQUIRE(q != nullptr);
    CHECK(q->phi == doctest::Approx(p.phi).epsilon(1e-8).scale(0));
    CHECK(q->phi_err == doctest::Approx(p.phi_err).epsilon(1e-3).scale(0));
    CHECK(q->energy == doctest::Approx(p.energy).epsilon(1e-8).scale(0));
    CHECK(std::isnan(q->r_exo) == std::isnan(p.r_exo));
    CHECK(std::isnan(q->phi_jeans) == std::isnan(p.phi_jeans));
    CHECK(q->steady == p.steady);
    CHECK(q->runs == p.runs);
    CHECK(q->sources == p.sources);
  }
  std::istringstream wrong("# lambda0 kn0 phi\n0 1 0.5\n");
  CHECK(error_of([&] { EscapeTable::parse(wrong, "wrong.dat"); }).find("wrong.dat:2: not a kinescape escape table") !=
        std::string::npos);
}

TEST_CASE("a point off the rectangular grid is interpolated only in the cells it completes") {
  EscapeTable t = synthetic({0, 5}, {1e-3, 1e-2}, [](double l, double) { return -l; });
  TablePoint extra = t.points.front();  // Phi/Phi00 = 1 (not e^-2.5) at lambda0 = 2.5, Kn0 = 1e-3
  extra.lambda0 = 2.5;
  t.points.push_back(extra);
  const Grid g = t.grid();
  CHECK(g.lambda0 == std::vector<double>{0, 5});
  CHECK(g.kn0 == std::vector<double>{1e-3, 1e-2});
  // On its own row it is a node, and it bounds the cells of that row...
  CHECK(t.interpolate(2.5, 1e-3).phi == doctest::Approx(1.0).epsilon(1e-12).scale(0));
  CHECK(t.interpolate(3.75, 1e-3).phi == doctest::Approx(std::exp(-0.5 * 5)).epsilon(1e-12).scale(0));
  // ...but between Kn0 rows the lambda0 = 2.5 column has no second corner: the cell is (0, 5) x (1e-3, 1e-2).
  CHECK(t.interpolate(2.5, 3e-3).phi == doctest::Approx(std::exp(-2.5)).epsilon(1e-12).scale(0));
}

TEST_CASE("a table that is not a rectangle interpolates in any complete cell and names a missing corner") {
  // ln Phi = -l + 0.2 y on lambda0 = 0, 2, 4 x Kn0 = 1e-3, 1e-2, 0.1, without (4, 1e-3) and (0, 0.1).
  const auto f = [](double l, double y) { return -l + 0.2 * y; };
  EscapeTable t = synthetic({0, 2, 4}, {1e-3, 1e-2, 0.1}, f);
  std::erase_if(t.points, [](const TablePoint& p) {
    return (p.lambda0 == 4 && p.kn0 == 1e-3) || (p.lambda0 == 0 && p.kn0 == 0.1);
  });
  CHECK(t.grid().lambda0.size() * t.grid().kn0.size() < t.points.size());  // no rectangle holds them all
  for (const auto& [l, k] : {std::pair{1.0, 3e-3}, std::pair{3.0, 0.03}, std::pair{1.0, 1e-2}, std::pair{3.0, 1e-2}}) {
    CAPTURE(l);
    CAPTURE(k);
    CHECK(t.interpolate(l, k).phi == doctest::Approx(std::exp(f(l, std::log10(k)))).epsilon(1e-12).scale(0));
  }
  const std::string e = error_of([&] { t.interpolate(3, 3e-3); });
  CHECK(e.find("lies in no complete cell") != std::string::npos);
  CHECK(e.find("no point at (lambda0, Kn0) = (4, 0.001)") != std::string::npos);
}

TEST_CASE("runs of one grid point combine by inverse-variance weighting") {
  TablePoint a{3, 0.01, 1.0, 0.1, 2.0, 0.1, 1.2, 0.5, true, 1, {"a"}};
  TablePoint b{3, 0.01, 2.0, 0.2, 4.0, 0.4, 1.4, std::nan(""), false, 1, {"b"}};
  const TablePoint runs[] = {a, b};
  const TablePoint c = combine(runs);
  // Weights 1/0.01 = 100 and 1/0.04 = 25: (100 * 1 + 25 * 2) / 125 = 1.2, error 1/sqrt(125).
  CHECK(c.phi == doctest::Approx(1.2).epsilon(1e-12).scale(0));
  CHECK(c.phi_err == doctest::Approx(1 / std::sqrt(125.0)).epsilon(1e-12).scale(0));
  // Energy by its own errors: weights 100 and 6.25.
  CHECK(c.energy == doctest::Approx((100 * 2.0 + 6.25 * 4.0) / 106.25).epsilon(1e-12).scale(0));
  CHECK(c.r_exo == doctest::Approx((100 * 1.2 + 25 * 1.4) / 125).epsilon(1e-12).scale(0));
  CHECK(c.phi_jeans == doctest::Approx(0.5).epsilon(1e-12).scale(0));  // b has none
  CHECK_FALSE(c.steady);
  CHECK(c.runs == 2);
  CHECK(c.sources == std::vector<std::string>{"a", "b"});
  b.phi_err = 0;
  const TablePoint zero[] = {a, b};
  CHECK(error_of([&] { combine(zero); }).find("has no error estimate > 0") != std::string::npos);
}

TEST_CASE("run.json import: hard-sphere collisional runs only, a missing exobase is NaN") {
  dsmc::RunConfig c = config_at(5, 0.1);
  nlohmann::json run = fake_run(c, 0.04, 0.001);
  run["r_exo"] = nullptr;
  run["phi_jeans_over_phi00"] = nullptr;
  const TablePoint p = point_from_run(run, "x");
  CHECK(p.phi == 0.04);
  CHECK(std::isnan(p.r_exo));
  CHECK(std::isnan(p.phi_jeans));
  run["config"]["collisions"] = false;
  CHECK(error_of([&] { point_from_run(run, "x"); }).find("x: collisionless run") != std::string::npos);
  run["config"]["collisions"] = true;
  run["config"]["model"] = "vhs";
  CHECK(error_of([&] { point_from_run(run, "x"); }).find("model vhs") != std::string::npos);
  run["config"]["model"] = "hs";
  run["config"]["warmup_split"] = 15;  // two molecules per cell in the warm-up: a known bias
  CHECK(error_of([&] { point_from_run(run, "x"); }).find("x: known bias (warmup-split = 15 leaves 2") !=
        std::string::npos);
  CHECK(error_of([&] { point_from_run(nlohmann::json::object(), "y"); }).find("y: not a kinescape run.json") !=
        std::string::npos);
}

TEST_CASE("add_runs stores sources relative to the table, combines repeated runs and never counts one twice") {
  const fs::path dir = scratch("add");
  dsmc::RunConfig c = config_at(2, 0.1);
  write_run(dir / "runs" / "one", fake_run(c, 1.0, 0.1));
  dsmc::RunConfig replica = c;
  replica.seed = 2;
  write_run(dir / "elsewhere" / "two", fake_run(replica, 2.0, 0.2));
  EscapeTable t;
  const std::vector<std::string> first{(dir / "runs" / "one").string()};
  add_runs(t, first, dir.string());
  REQUIRE(t.points.size() == 1);
  CHECK(t.points.front().sources == std::vector<std::string>{"runs/one"});
  const std::vector<std::string> again{(dir / "runs" / "one").string(), (dir / "elsewhere" / "two").string()};
  const auto lines = add_runs(t, again, dir.string());
  REQUIRE(t.points.size() == 1);
  CHECK(t.points.front().runs == 2);
  CHECK(t.points.front().phi == doctest::Approx(1.2).epsilon(1e-12).scale(0));
  CHECK(lines.front().find("2 runs combined by inverse-variance weighting") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("of two runs that repeat one history the more precise stays, and two new twins are refused") {
  const fs::path dir = scratch("twins");
  dsmc::RunConfig c = config_at(2.5, 0.01);
  write_run(dir / "runs" / "old", fake_run(c, 0.24, 0.004));
  EscapeTable t;
  add_runs(t, std::vector<std::string>{(dir / "runs" / "old").string()}, dir.string());
  // The same seed and numerics sampled longer, or later (or by a newer engine): the same history, not a replica.
  dsmc::RunConfig longer = c;
  longer.target_error = 0.002;
  longer.max_batches = 4000;
  longer.max_transient = 3000;
  nlohmann::json longer_run = fake_run(longer, 0.25, 0.001);
  longer_run["config"].erase("step_levels");  // as written before the field existed: read at its value then, 1
  write_run(dir / "runs" / "longer", longer_run);
  const auto lines = add_runs(t, std::vector<std::string>{(dir / "runs" / "longer").string()}, dir.string());
  REQUIRE(t.points.size() == 1);
  CHECK(t.points.front().sources == std::vector<std::string>{"runs/longer"});
  CHECK(t.points.front().runs == 1);
  CHECK(lines.front().find("(replaced runs/old: same seed and numerics as runs/longer)") != std::string::npos);
  write_run(dir / "runs" / "shorter", fake_run(c, 0.23, 0.01));  // the same history sampled less: left out
  const auto kept = add_runs(t, std::vector<std::string>{(dir / "runs" / "shorter").string()}, dir.string());
  CHECK(t.points.front().sources == std::vector<std::string>{"runs/longer"});
  CHECK(kept.front().find("(left out runs/shorter: same seed and numerics as runs/longer, sampled less)") !=
        std::string::npos);
  // A run.json from before min_transient existed, at lambda0 = 0: its resolved default is what that run used.
  dsmc::RunConfig outflow;
  nlohmann::json before = fake_run(outflow, 0.9, 0.01);
  before["config"].erase("min_transient");
  CHECK(trajectory_of_run(before) == trajectory_of_run(fake_run(outflow, 0.9, 0.01)));
  dsmc::RunConfig other = c;  // another history, imported twice under two names
  other.seed = 5;
  write_run(dir / "runs" / "again", fake_run(other, 0.26, 0.004));
  write_run(dir / "runs" / "twice", fake_run(other, 0.26, 0.004));
  const std::vector<std::string> twins{(dir / "runs" / "again").string(), (dir / "runs" / "twice").string()};
  CHECK_THROWS_WITH_AS(add_runs(t, twins, dir.string()),
                       doctest::Contains("runs/twice repeats the trajectory of runs/again (same seed and numerics)"),
                       kinescape::InputError);
  fs::remove_all(dir);
}

TEST_CASE("a run whose bias became known after it entered a row leaves the row when the row is next touched") {
  const fs::path dir = scratch("drop");
  dsmc::RunConfig c = config_at(2.5, 0.01);
  nlohmann::json old_run = fake_run(c, 0.22, 0.003);
  write_run(dir / "runs" / "old", old_run);
  EscapeTable t;
  add_runs(t, std::vector<std::string>{(dir / "runs" / "old").string()}, dir.string());
  old_run["config"]["warmup_split"] = 15;  // as the runs of the first coarse warm-up were made
  write_run(dir / "runs" / "old", old_run);
  write_run(dir / "runs" / "new", fake_run(c, 0.25, 0.005));
  const auto lines = add_runs(t, std::vector<std::string>{(dir / "runs" / "new").string()}, dir.string());
  REQUIRE(t.points.size() == 1);
  CHECK(t.points.front().sources == std::vector<std::string>{"runs/new"});
  CHECK(t.points.front().phi == 0.25);
  CHECK(lines.front().find("(dropped runs/old: known bias)") != std::string::npos);
}

TEST_CASE("a finished run is reused only for the same configuration (threads and max-time aside), engine and target") {
  const fs::path dir = scratch("reuse");
  dsmc::RunConfig c = config_at(2, 0.1);
  c.target_error = 0.01;
  dsmc::RunConfig other_threads = c;
  other_threads.threads = 2;
  other_threads.max_time = 100;
  write_run(dir, fake_run(other_threads, 0.5, 0.004));
  CHECK(reusable_run(dir.string(), c).has_value());
  dsmc::RunConfig finer = c;
  finer.particles_per_cell = 100;
  CHECK_FALSE(reusable_run(dir.string(), finer).has_value());
  write_run(dir, fake_run(c, 0.5, 0.05));  // missed its target with batches left: stopped early
  CHECK_FALSE(reusable_run(dir.string(), c).has_value());
  write_run(dir, fake_run(c, 0.5, 0.05, c.max_batches));  // used every batch: rerunning gives the same
  CHECK(reusable_run(dir.string(), c).has_value());
  CHECK_FALSE(reusable_run((dir / "absent").string(), c).has_value());
  nlohmann::json older = fake_run(c, 0.5, 0.004);  // made by other engine code, or before runs recorded it
  older["engine_digest"] = "0123456789abcdef";
  write_run(dir, older);
  CHECK_FALSE(reusable_run(dir.string(), c).has_value());
  older.erase("engine_digest");
  write_run(dir, older);
  CHECK_FALSE(reusable_run(dir.string(), c).has_value());
  fs::remove_all(dir);
}

TEST_CASE("the barometric exobase matches an independent root of l = H, and Kn0 = 1 puts it at R0") {
  const double lambda0 = 20, kn0 = 1e-6;
  // ln l - ln H = ln Kn0 + lambda0 (1 - 1/r) - ln(r^2/lambda0), increasing on [1, lambda0/2].
  const auto g = [&](double r) { return std::log(kn0) + lambda0 * (1 - 1 / r) - std::log(r * r / lambda0); };
  const auto [lo, hi] = boost::math::tools::bisect(g, 1.0, 10.0, boost::math::tools::eps_tolerance<double>(50));
  const double root = 0.5 * (lo + hi);
  const analytic::Exobase e = barometric_exobase(lambda0, kn0);
  REQUIRE(e.found);
  CHECK(e.r == doctest::Approx(root).epsilon(1e-4).scale(0));
  CHECK(e.n == doctest::Approx(analytic::barometric_density(lambda0, root)).epsilon(1e-3).scale(0));
  // Kn0 = 1: l0 = 1 > H0 = 1/20, the exobase is the source surface.
  const analytic::Exobase top = barometric_exobase(lambda0, 1.0);
  CHECK(top.r == 1.0);
}

TEST_CASE("the Jeans extrapolation: labelled, only beyond the table, the collisionless limit at Kn0 = 1") {
  const EscapeTable t = synthetic(lambdas, kns, [](double l, double) { return -l; });
  CHECK(error_of([&] { jeans_extrapolation(t, 5, 0.1); }).find("inside the table") != std::string::npos);
  // Known limit: exobase at R0 with n = n0, T = T0, so Phi/Phi00 = (1 + lambda0) e^-lambda0.
  const JeansExtrapolation top = jeans_extrapolation(t, 20, 1.0);
  CHECK(top.phi == doctest::Approx(21 * std::exp(-20.0)).epsilon(1e-12).scale(0));
  // The synthetic table's edge is 1.5 x Jeans: the uncertainty is half the value.
  CHECK(top.edge_ratio == doctest::Approx(1.5).epsilon(1e-12).scale(0));
  CHECK(top.err == doctest::Approx(0.5 * top.phi).epsilon(1e-12).scale(0));
  CHECK(top.warning.find("Jeans EXTRAPOLATION, not a kinetic result") != std::string::npos);
  // A bound case: r^2 n (1 + lambda) e^-lambda at the exobase root, lambda = lambda0 / r.
  const JeansExtrapolation deep = jeans_extrapolation(t, 20, 1e-6);
  const double r = deep.exobase.r, lam = 20 / r;
  CHECK(deep.phi == doctest::Approx(r * r * analytic::barometric_density(20, r) * (1 + lam) * std::exp(-lam))
                        .epsilon(1e-3)
                        .scale(0));
  CHECK(deep.edge_kn0 == 1e-3);  // Kn0 below the table: the edge ratio is read at its smallest Kn0
  // An edge ratio interpolated through 1 between points far from it: the points' departure is the uncertainty.
  EscapeTable crossing = synthetic({0, 6}, {1e-2, 1}, [](double l, double) { return -l; });
  for (auto& p : crossing.points)
    if (p.lambda0 == 6) p.phi_jeans = p.phi / (p.kn0 == 1e-2 ? 1.5 : 0.6);
  const JeansExtrapolation mid = jeans_extrapolation(crossing, 20, 0.1);
  CHECK(mid.edge_ratio == doctest::Approx(std::sqrt(1.5 * 0.6)).epsilon(1e-12).scale(0));  // log-midpoint
  CHECK(mid.err == doctest::Approx(0.5 * mid.phi).epsilon(1e-12).scale(0));
}

TEST_CASE("regime boundaries are the crossings of the table's own plateau and Jeans-ratio criteria") {
  // Phi/Phi00 = 0.8 up to lambda0 = 2, then 0.8 e^{-3 (lambda0 - 2)}; Phi/Phi_J = 5, 5, 5, 3, 1.5, 1.2.
  const std::vector<double> ls{0, 1, 2, 3, 4, 6};
  const std::vector<double> ratio{5, 5, 5, 3, 1.5, 1.2};
  EscapeTable t;
  for (std::size_t i = 0; i < ls.size(); ++i)
    for (double k : {0.01, 0.1}) {
      const double phi = 0.8 * std::exp(-3 * std::max(0.0, ls[i] - 2));
      t.points.push_back(TablePoint{ls[i], k, phi, 0.01 * phi, phi, 0.01 * phi, 1.5, phi / ratio[i], true, 1, {"s"}});
    }
  const RegimeBoundaries b = regime_boundaries(t, 0.03);
  CHECK(b.kn0 == 0.03);
  CHECK(b.plateau_phi == doctest::Approx(0.8).epsilon(1e-12).scale(0));
  // 90% of 0.8, reached in ln Phi between lambda0 = 2 and 3: 2 + ln(0.9)/(-3).
  REQUIRE(b.outflow_end.has_value());
  CHECK(*b.outflow_end == doctest::Approx(2 - std::log(0.9) / 3).epsilon(1e-12).scale(0));
  // Ratio 2 between (3, 3) and (4, 1.5): 3 + (3 - 2)/(3 - 1.5).
  REQUIRE(b.jeans_like_start.has_value());
  CHECK(*b.jeans_like_start == doctest::Approx(3 + 1 / 1.5).epsilon(1e-12).scale(0));
  CHECK(b.isentropic_lambda0_max == doctest::Approx(10.0 / 3 * 0.62).epsilon(1e-12).scale(0));
  CHECK(classify(1, b) == Regime::hydrodynamic_outflow);
  CHECK(classify(2.5, b) == Regime::transition);
  CHECK(classify(3.6, b) == Regime::transition);
  CHECK(classify(3.7, b) == Regime::jeans_like);
  CHECK(classify(20, b) == Regime::jeans_like);
  CHECK(to_string(Regime::jeans_like) == "Jeans-like");
  CHECK(regime_boundaries(t, 10).kn0 == 0.1);  // clamped to the table
  // Never within a factor 2 of Jeans at the top: no Jeans-like boundary, the top stays "transition".
  for (auto& p : t.points) p.phi_jeans = p.phi / 3;
  const RegimeBoundaries none = regime_boundaries(t, 0.03);
  CHECK_FALSE(none.jeans_like_start.has_value());
  CHECK(classify(20, none) == Regime::transition);
}

TEST_CASE("a subsonic corner without an exobase inside its domain is flagged, a supersonic one is not") {
  // Corners at lambda0 = 1 (supersonic outflow: no exobase needed) and 3 (subsonic: R1 acts as the exobase).
  EscapeTable t = synthetic({1, 3}, {1e-3, 1e-2}, [](double l, double) { return -l; });
  CHECK_FALSE(t.interpolate(2, 3e-3).exobase_beyond_r1);
  for (auto& p : t.points)
    if (p.lambda0 == 1) p.r_exo = std::nan("");
  CHECK_FALSE(t.interpolate(2, 3e-3).exobase_beyond_r1);
  CHECK_FALSE(t.interpolate(1, 3e-3).exobase_beyond_r1);
  for (auto& p : t.points)
    if (p.lambda0 == 3 && p.kn0 == 1e-3) p.r_exo = std::nan("");
  CHECK(t.interpolate(2, 3e-3).exobase_beyond_r1);
  CHECK_FALSE(t.interpolate(2, 1e-2).exobase_beyond_r1);  // the cell's corners at Kn0 = 1e-2 only
}

TEST_CASE("a row holds the runs of its largest R1: a larger domain replaces a smaller one, a smaller one is left out") {
  const fs::path dir = scratch("r1");
  dsmc::RunConfig small = config_at(3, 0.01), large = small;
  small.r1 = 12;
  large.r1 = 40;
  large.seed = 2;
  write_run(dir / "runs" / "r12", fake_run(small, 0.100, 0.001));
  write_run(dir / "runs" / "r40", fake_run(large, 0.107, 0.002));
  EscapeTable t;
  add_runs(t, std::vector<std::string>{(dir / "runs" / "r12").string()}, dir.string());
  const auto lines = add_runs(t, std::vector<std::string>{(dir / "runs" / "r40").string()}, dir.string());
  REQUIRE(t.points.size() == 1);
  CHECK(t.points.front().sources == std::vector<std::string>{"runs/r40"});
  CHECK(t.points.front().phi == 0.107);
  CHECK(lines.front().find("(dropped runs/r12: R1 = 12 below the row's 40)") != std::string::npos);
  // Offered again, the R1 = 12 run stays out and the row is unchanged.
  const auto again = add_runs(t, std::vector<std::string>{(dir / "runs" / "r12").string()}, dir.string());
  CHECK(t.points.front().sources == std::vector<std::string>{"runs/r40"});
  CHECK(again.front().find("(left out runs/r12: R1 = 12 below the row's 40)") != std::string::npos);
}
