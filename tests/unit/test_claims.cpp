#include "kinescape/io/claims.hpp"

#include <doctest/doctest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "kinescape/error.hpp"
#include "kinescape/io/measurements.hpp"
#include "kinescape/io/table.hpp"

namespace io = kinescape::io;
namespace fs = std::filesystem;
using doctest::Approx;
using kinescape::InputError;

namespace {

/// Hard-sphere Chapman-Enskog conductivity in n0 k C0 R0, written out: (75/64) sqrt(pi) Kn0 sqrt(T).
double kappa(double T, double kn0) { return 75.0 / 64.0 * std::sqrt(std::numbers::pi) * kn0 * std::sqrt(T); }

std::vector<double> grid(double from, double to, int points) {
  std::vector<double> r;
  for (int i = 0; i < points; ++i) r.push_back(from + (to - from) * i / (points - 1));
  return r;
}

std::vector<double> map(const std::vector<double>& x, const std::function<double(double)>& f) {
  std::vector<double> y;
  for (double v : x) y.push_back(f(v));
  return y;
}

io::Table table_of(const std::string& text) {
  std::istringstream in(text);
  return io::Table::parse(in, "t.dat");
}

std::vector<io::Claim> claims_of(const std::string& text) {
  std::istringstream in(text);
  return io::parse_claims(in, "c.ini");
}

/// The InputError message of f (empty if f does not throw it).
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string statuses = "status.quick = checked\nstatus.standard = checked\nstatus.paper = checked\n";

}  // namespace

TEST_CASE("tables: the last comment line before the first row names the columns") {
  const auto t = table_of("# title line\n# units: r in R0\n# r_R0 T_T0 q_q0\n1 0.9 1e-3\n\n2 0.8 -2e-4\n# trailer\n");
  CHECK(t.rows() == 2);
  CHECK(t.names() == std::vector<std::string>{"r_R0", "T_T0", "q_q0"});
  CHECK(t.column("q_q0")[1] == -2e-4);
  CHECK(t.has_column("T_T0"));
  CHECK_FALSE(t.has_column("n_n0"));
  CHECK(error_of([&] { (void)t.column("n_n0"); }) == "t.dat: no column 'n_n0' (columns: r_R0, T_T0, q_q0)");
  CHECK(error_of([] { table_of("# a b\n1 2\n3\n"); }) == "t.dat:3: 1 fields (the header names 2)");
  CHECK(error_of([] { table_of("# a b\n1 x2\n"); }) == "t.dat:2: 'x2' is not a number");
  CHECK(error_of([] { table_of("1 2\n"); }) == "t.dat:1: no '#' line naming the columns before the first row");
  CHECK(error_of([] { table_of("# a b\n"); }) == "t.dat: no data rows");
}

TEST_CASE("local quadratic fit: exact on a parabola, window widened on coarse samples") {
  const auto x = grid(1.0, 2.0, 101);
  const auto y = map(x, [](double v) { return 3.0 - 2.0 * v + 0.7 * v * v; });
  const auto f = io::local_quadratic_fit(x, y, 1.37, 0.1);
  CHECK(f.points == 21);  // 1.27 .. 1.47 on a 0.01 grid
  CHECK(f.value == Approx(3.0 - 2.0 * 1.37 + 0.7 * 1.37 * 1.37).epsilon(1e-12).scale(0));
  CHECK(f.slope == Approx(-2.0 + 1.4 * 1.37).epsilon(1e-10).scale(0));
  CHECK(f.value_err < 1e-12);
  CHECK(f.slope_err < 1e-10);

  // Samples 0.1 apart: +- 0.05 holds one, so the window reaches the 7 nearest (1.1 .. 1.7 around 1.4).
  const auto coarse = grid(1.0, 2.0, 11);
  const auto g = io::local_quadratic_fit(coarse, map(coarse, [](double v) { return v * v; }), 1.4, 0.05);
  CHECK(g.points == 7);
  CHECK(g.half_width == Approx(0.3).epsilon(1e-12));
  CHECK(g.slope == Approx(2.8).epsilon(1e-10).scale(0));
  CHECK(error_of([&] { io::local_quadratic_fit(grid(1, 2, 5), grid(1, 2, 5), 1.5, 1.0); }) ==
        "local fit: 5 samples (accepted: at least 7)");
  CHECK_THROWS_AS(io::local_quadratic_fit(x, y, 1.5, 0.0), InputError);
}

TEST_CASE("local quadratic fit: the reported errors match the scatter of independent noisy replicas") {
  // Independent route: Monte Carlo. The fit's standard errors from residuals must equal the spread of the
  // fitted values over replicas of the noise.
  boost::random::mt19937 rng(5);
  boost::random::normal_distribution<double> noise(0.0, 0.02);
  const auto x = grid(0.0, 1.0, 41);
  const int replicas = 1500;
  double sum_v = 0, sum_v2 = 0, sum_s = 0, sum_s2 = 0, mean_err_v = 0, mean_err_s = 0;
  for (int k = 0; k < replicas; ++k) {
    const auto y = map(x, [&](double v) { return 1.0 - v + 0.3 * v * v + noise(rng); });
    const auto f = io::local_quadratic_fit(x, y, 0.5, 0.3);
    sum_v += f.value;
    sum_v2 += f.value * f.value;
    sum_s += f.slope;
    sum_s2 += f.slope * f.slope;
    mean_err_v += f.value_err / replicas;
    mean_err_s += f.slope_err / replicas;
  }
  const double sd_v = std::sqrt(sum_v2 / replicas - std::pow(sum_v / replicas, 2));
  const double sd_s = std::sqrt(sum_s2 / replicas - std::pow(sum_s / replicas, 2));
  CHECK(mean_err_v == Approx(sd_v).epsilon(0.06).scale(0));
  CHECK(mean_err_s == Approx(sd_s).epsilon(0.06).scale(0));
  // And unbiased on a parabola: the mean of 1500 replicas is within 0.2 sd (about 8 of its own sigmas).
  CHECK(std::abs(sum_v / replicas - 0.575) < 0.2 * sd_v);
  CHECK(std::abs(sum_s / replicas + 0.7) < 0.2 * sd_s);
}

TEST_CASE("scale heights: isothermal closed form and quadrature of dr/H for a linear T(r)") {
  const double lambda0 = 10;
  const auto r = grid(1.0, 8.0, 701);
  // T = 1: the integral of lambda0 / r^2 from a to b is lambda0 (1/a - 1/b).
  const auto iso = map(r, [](double) { return 1.0; });
  for (double s : {-2.0, -0.5, 0.0, 1.0, 3.0}) {
    const double from = 2.0;
    const double want = 1.0 / (1.0 / from - s / lambda0);
    CHECK(io::radius_at_scale_heights(r, iso, lambda0, from, s) == Approx(want).epsilon(1e-9).scale(0));
  }
  // T linear in r is interpolated exactly: the returned radius must close the Gauss-Kronrod integral.
  const auto T_of = [](double v) { return 1.2 - 0.1 * v; };
  const auto lin = map(r, T_of);
  using boost::math::quadrature::gauss_kronrod;
  const auto inv_h = [&](double v) { return lambda0 / (T_of(v) * v * v); };
  for (double s : {-2.0, 2.0}) {
    const double from = 2.3;
    const double to = io::radius_at_scale_heights(r, lin, lambda0, from, s);
    const double heights = s > 0 ? gauss_kronrod<double, 31>::integrate(inv_h, from, to)
                                 : -gauss_kronrod<double, 31>::integrate(inv_h, to, from);
    CHECK(heights == Approx(s).epsilon(1e-9).scale(0));
  }
  CHECK(error_of([&] { io::radius_at_scale_heights(r, iso, lambda0, 2.0, -20.0); }).starts_with(
      "scale heights: the samples end"));
  CHECK_THROWS_AS(io::radius_at_scale_heights(r, iso, lambda0, 9.0, 1.0), InputError);
}

TEST_CASE("Fourier comparison: a heat flux that is a known multiple of -kappa dT/dr") {
  const double kn0 = 1e-3;
  const auto r = grid(1.0, 2.0, 201);
  const auto T_of = [](double v) { return 1.0 - 0.3 * (v - 1) + 0.1 * (v - 1) * (v - 1); };
  const auto dT_of = [](double v) { return -0.3 + 0.2 * (v - 1); };
  // q = 0.8 x Fourier, so Fourier / q = 1.25 (q is not a parabola: the fit is approximate, to ~1e-6).
  const auto q = map(r, [&](double v) { return -0.8 * kappa(T_of(v), kn0) * dT_of(v); });
  const auto c = io::compare_with_fourier(r, map(r, T_of), q, kn0, 1.4, 0.05);
  CHECK(c.T == Approx(T_of(1.4)).epsilon(1e-12).scale(0));
  CHECK(c.dT_dr == Approx(dT_of(1.4)).epsilon(1e-10).scale(0));
  CHECK(c.q_fourier == Approx(-kappa(T_of(1.4), kn0) * dT_of(1.4)).epsilon(1e-10).scale(0));
  CHECK(c.ratio == Approx(1.25).epsilon(1e-6).scale(0));
  CHECK(c.ratio_err < 1e-5);
  CHECK(c.points == 21);
}

TEST_CASE("expectations: syntax, and the whole error bar must meet the condition") {
  const auto e = [](const char* t) { return io::Expectation::parse(t); };
  CHECK(e("> 3").holds(4.0, 0.4, 2));         // 3.2 > 3
  CHECK_FALSE(e("> 3").holds(4.0, 0.6, 2));   // 2.8
  CHECK(e("> 3").holds(4.0, 0.6, 1));
  CHECK(e("< 0.5").holds(0.3, 0.05, 2));
  CHECK_FALSE(e("< 0.5").holds(0.45, 0.05, 2));
  CHECK(e("in [0.78, 0.86]").holds(0.82, 0.01, 2));
  CHECK_FALSE(e("in [0.78, 0.86]").holds(0.82, 0.03, 2));
  CHECK(e("not in [0.9, 1.1]").holds(0.8, 0.04, 2));   // 0.88 < 0.9
  CHECK_FALSE(e("not in [0.9, 1.1]").holds(0.85, 0.03, 2));
  CHECK(e("not in [0.9, 1.1]").holds(1.3, 0.05, 2));
  CHECK(e("0.82 +- 0.04").holds(0.85, 0.005, 2));
  CHECK_FALSE(e("0.82 +- 0.04").holds(0.87, 0.0, 2));
  CHECK(e("2e-4 +- 10%").holds(2.1e-4, 0.0, 2));
  CHECK_FALSE(e("2e-4 +- 10%").holds(2.3e-4, 0.0, 2));
  CHECK_FALSE(e("> 0").holds(std::nan(""), 0.0, 2));
  CHECK(e("  in [1, 2]  ").text() == "in [1, 2]");
  for (const char* bad : {"", "about 3", "> x", "in [2, 1]", "in 1, 2", "not in [1]", "3 +- -1", "3 +- 0%"})
    CHECK_THROWS_AS(io::Expectation::parse(bad), InputError);
  CHECK(error_of([] { io::Expectation::parse("in [2, 1]"); }) ==
        "expectation 'in [2, 1]' has an empty interval (accepted: > X, < X, in [A, B], not in [A, B], X +- T, X +- P%)");
}

TEST_CASE("claims files: fields, per-profile expectations and statuses, continuation lines") {
  const auto claims = claims_of(
      "# comment\n"
      "[F5.a]\n"
      "claim = Fourier fails\n"
      "  below the exobase.\n"
      "quantity = heat_flux_ratio_fourier_over_dsmc\n"
      "case = collisional\n"
      "scale_heights_from_exobase = -2\n"
      "expect = not in [0.9, 1.1]\n"
      "expect.paper = not in [0.95, 1.05]\n"
      "sigmas = 3\n"
      "rationale = why\n"
      "status.quick = not-checked: the quick run's error bar is as wide as the departure\n"
      "status.standard = checked\n"
      "status.paper = checked\n"
      "\n"
      "[F5.b]\n"
      "claim = c\nquantity = run_value\ncase = x\nkey = phi_over_phi00\nexpect = > 0\nrationale = r\n" +
      statuses);
  REQUIRE(claims.size() == 2);
  const auto& a = claims[0];
  CHECK(a.id == "F5.a");
  CHECK(a.text == "Fourier fails below the exobase.");
  CHECK(a.quantity == "heat_flux_ratio_fourier_over_dsmc");
  CHECK(a.parameters.at("case") == "collisional");
  CHECK(a.parameters.at("scale_heights_from_exobase") == "-2");
  CHECK(a.sigmas == 3);
  CHECK(a.location == "c.ini:2");
  CHECK_FALSE(a.status.at("quick").checked);
  CHECK(a.status.at("quick").reason == "the quick run's error bar is as wide as the departure");
  CHECK(a.status.at("standard").checked);
  CHECK(a.expectations.at("standard").text() == "not in [0.9, 1.1]");
  CHECK(a.expectations.at("paper").text() == "not in [0.95, 1.05]");
  CHECK(claims[1].sigmas == 2);
  CHECK(claims[1].parameters.at("key") == "phi_over_phi00");
}

TEST_CASE("claims files: each mistake is one message with its file and line") {
  const std::string head = "[X.1]\nclaim = c\nquantity = run_value\ncase = x\nkey = k\nrationale = r\n";
  CHECK(error_of([&] { claims_of(head + "expect = > 1\nstatus.quick = checked\nstatus.standard = checked\n"); }) ==
        "c.ini:1: claim X.1 has no 'status.paper'");
  CHECK(error_of([&] { claims_of(head + "expect = > 1\ncolour = red\n" + statuses); }).starts_with(
      "c.ini:8: X.1: key 'colour' is unknown for quantity run_value (accepted: claim, quantity"));
  CHECK(error_of([&] { claims_of(head + statuses); }) ==
        "c.ini:1: claim X.1 is checked at quick but has no 'expect' or 'expect.quick'");
  CHECK(error_of([&] { claims_of(head + "expect = > 1\nstatus.fast = checked\n" + statuses); }) ==
        "c.ini:8: X.1: profile 'fast' in 'status.fast' is unknown (accepted: quick, standard, paper)");
  CHECK(error_of([&] {
          claims_of(head + "expect = > 1\nstatus.quick = skipped\nstatus.standard = checked\nstatus.paper = checked\n");
        }) == "c.ini:8: X.1: status 'skipped' is not understood (accepted: checked, not-checked: <reason>, disagrees: <evidence>)");
  CHECK(error_of([&] { claims_of(head + "expect = about 1\n" + statuses); }).starts_with(
      "c.ini:7: X.1: expectation 'about 1' is not understood"));
  CHECK(error_of([&] { claims_of("[X.1]\nclaim = c\nquantity = magic\nrationale = r\n"); }).starts_with(
      "c.ini:3: X.1: quantity 'magic' is unknown (accepted: heat_flux_ratio_fourier_over_dsmc, "
      "heat_flux_over_collisionless, run_value, "));
  CHECK(error_of([&] { claims_of("[X.1]\nclaim = c\nquantity = run_value\ncase = x\nrationale = r\n" + statuses); }) ==
        "c.ini:1: claim X.1 has no 'key'");
  CHECK(error_of([&] { claims_of(head + "expect = > 1\n" + statuses + head); }) ==
        "c.ini:11: claim X.1 is declared twice (first at line 1)");
  CHECK(error_of([] { claims_of("claim = c\n"); }) == "c.ini:1: 'claim = c' comes before any [claim] section");
  CHECK(error_of([] { claims_of("[X.1]\nclaim c\n"); }) == "c.ini:2: invalid line 'claim c' (accepted: key = value)");
  CHECK(error_of([] { claims_of("# nothing\n"); }) == "c.ini: no claims");
}

TEST_CASE("check: a synthetic run whose heat flux departs from Fourier's law by a known factor") {
  // A fake run output: lambda0 = 10, Kn0 = 1e-3, exobase at r = 2, T(r) smooth, and q = Fourier / g(r)
  // with g = 1.5 above r = 2 and g = 0.8 below (a smooth step), so Fourier/q is g at the measuring radius.
  const fs::path dir = fs::temp_directory_path() / ("kinescape_test_claims_" + std::to_string(::getpid()));
  fs::create_directories(dir / "collisional");
  const double lambda0 = 10, kn0 = 1e-3, r_exo = 2.0;
  const auto T_of = [](double v) { return 1.0 - 0.1 * (v - 1); };
  const auto g_of = [](double v) { return 0.8 + 0.7 / (1 + std::exp(-(v - 2) / 0.05)); };
  {
    std::ofstream p(dir / "collisional" / "profile.dat");
    p << "# synthetic\n# r_R0 n_n0 T_T0 q_q0\n";
    for (double v : grid(1.0, 4.0, 3001)) {
      char line[128];
      std::snprintf(line, sizeof line, "%.12g 1 %.12g %.12g\n", v, T_of(v), kappa(T_of(v), kn0) * 0.1 / g_of(v));
      p << line;
    }
    std::ofstream(dir / "collisional" / "run.json")
        << R"({"lambda0": 10, "kn0": 0.001, "r_exo": 2.0, "phi_over_phi00": 2.1e-4, "phi_over_phi00_err": 1e-5})";
  }
  const auto claims = claims_of(
      "[below]\nclaim = c\nquantity = heat_flux_ratio_fourier_over_dsmc\ncase = collisional\n"
      "scale_heights_from_exobase = -2\nwindow_scale_heights = 0.2\nexpect = not in [0.9, 1.1]\nrationale = r\n" +
      statuses +
      "[above]\nclaim = c\nquantity = heat_flux_ratio_fourier_over_dsmc\ncase = collisional\n"
      "scale_heights_from_exobase = 2\nexpect = > 2\nrationale = r\n" + statuses +
      "[rate]\nclaim = c\nquantity = run_value\ncase = collisional\nkey = phi_over_phi00\nexpect = 2e-4 +- 20%\n"
      "rationale = r\nstatus.quick = not-checked: too short\nstatus.standard = checked\nstatus.paper = checked\n"
      "[missing]\nclaim = c\nquantity = run_value\ncase = nowhere\nkey = phi_over_phi00\nexpect = > 0\n"
      "rationale = r\n" + statuses);

  // Two scale heights below r_exo along T(r), from the same integral the checker uses (tested above).
  const auto r = grid(1.0, 4.0, 3001);
  const double r_below = io::radius_at_scale_heights(r, map(r, T_of), lambda0, r_exo, -2);
  const auto below = io::evaluate(claims[0], dir.string(), "standard");
  REQUIRE(below.measured);
  CHECK(below.measured->value == Approx(g_of(r_below)).epsilon(1e-4).scale(0));
  CHECK(below.measured->r == Approx(r_below).epsilon(1e-12).scale(0));
  CHECK(below.verdict == io::Verdict::pass);

  const auto above = io::evaluate(claims[1], dir.string(), "standard");
  REQUIRE(above.measured);
  CHECK(above.measured->value == Approx(1.5).epsilon(1e-3).scale(0));
  CHECK(above.verdict == io::Verdict::fail);  // 1.5 is not > 2
  CHECK(io::format_result(above).starts_with("above     1."));
  CHECK(io::format_result(above).ends_with("expected > 2 (2 sigma)  FAIL"));

  const auto rate_quick = io::evaluate(claims[2], dir.string(), "quick");
  CHECK(rate_quick.verdict == io::Verdict::not_checked);
  CHECK(io::format_result(rate_quick) ==
        "rate      0.00021 +- 1e-05      expected 2e-4 +- 20% (2 sigma)  NOT-CHECKED (too short)");
  CHECK(io::evaluate(claims[2], dir.string(), "paper").verdict == io::Verdict::pass);  // 2.1e-4 +- 2e-5 in [1.6, 2.4]e-4

  const auto missing = io::evaluate(claims[3], dir.string(), "standard");
  CHECK_FALSE(missing.measured);
  CHECK(missing.verdict == io::Verdict::not_run);  // no run output: not run, not a measured FAIL
  CHECK(missing.reason.find("nowhere/run.json' (run the case first)") != std::string::npos);
  CHECK(io::format_result(missing).ends_with("expected > 0 (2 sigma)  NOT-RUN (" + missing.reason + ")"));
  CHECK(io::evaluate(claims[3], dir.string(), "quick").verdict == io::Verdict::not_run);
  CHECK_THROWS_AS(io::evaluate(claims[0], dir.string(), "fast"), InputError);
  fs::remove_all(dir);
}

TEST_CASE("check: independent replicas <case>.1, <case>.2, ... are averaged, with their scatter as the error") {
  const fs::path dir = fs::temp_directory_path() / ("kinescape_test_replicas_" + std::to_string(::getpid()));
  const double phi[] = {1e-4, 2e-4, 4e-4};
  for (int k = 1; k <= 3; ++k) {
    const fs::path run = dir / ("rates." + std::to_string(k));
    fs::create_directories(run);
    std::ofstream(run / "profile.dat") << "# r_R0\n1\n";
    std::ofstream(run / "run.json") << R"({"phi_over_phi00": )" << phi[k - 1] << R"(, "phi_over_phi00_err": 1e-6})";
  }
  const auto claims = claims_of("[rate]\nclaim = c\nquantity = run_value\ncase = rates\nkey = phi_over_phi00\n"
                                "expect = > 0\nrationale = r\n" + statuses);
  const auto m = io::measure(claims[0], dir.string());
  // Mean 7/3 e-4; sample variance ((4/3)^2 + (1/3)^2 + (5/3)^2)/2 e-8 = 7/3 e-8; error sqrt(7/9) e-4.
  CHECK(m.value == Approx(7.0 / 3 * 1e-4).epsilon(1e-12).scale(0));
  CHECK(m.err == Approx(std::sqrt(7.0 / 9) * 1e-4).epsilon(1e-12).scale(0));
  CHECK(m.detail.starts_with("mean of 3 independent runs (0.0001, 0.0002, 0.0004)"));
  CHECK(m.r == 0);  // a number of the whole run
  // Replicas that agree closely: the single-run errors set the floor (1e-6 / sqrt(3)).
  for (int k = 1; k <= 3; ++k)
    std::ofstream(dir / ("rates." + std::to_string(k)) / "run.json")
        << R"({"phi_over_phi00": 2e-4, "phi_over_phi00_err": 1e-6})";
  CHECK(io::measure(claims[0], dir.string()).err == Approx(1e-6 / std::sqrt(3.0)).epsilon(1e-12).scale(0));
  fs::remove_all(dir);
}
