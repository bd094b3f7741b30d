#include "kinescape/io/quantities.hpp"

#include <doctest/doctest.h>

#include <boost/math/quadrature/exp_sinh.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "kinescape/analytic/collisionless.hpp"
#include "kinescape/analytic/isentropic.hpp"
#include "kinescape/error.hpp"
#include "kinescape/io/claims.hpp"
#include "kinescape/io/measurements.hpp"

namespace io = kinescape::io;
namespace analytic = kinescape::analytic;
namespace fs = std::filesystem;
using doctest::Approx;
using kinescape::InputError;
using Parameters = std::map<std::string, std::string>;

namespace {

/// One row of profile.dat (the columns run_output.cpp writes; dr, errors and counts are not measured).
struct Cell {
  double r, n, u, T, Tpar, Tperp, Ma, q, flux;
};

/// An isotropic cell of a flow at (n, u, T): Ma = u / sqrt((5/6) T), flux 4 pi r^2 n u = 2 sqrt(pi) r^2 n u.
Cell flow_cell(double r, double n, double u, double T) {
  return {r, n, u, T, T, T, u / std::sqrt(5.0 * T / 6.0), 0.0, 2.0 * std::sqrt(std::numbers::pi) * r * r * n * u};
}

/// Radii k / per_unit for k in [first, last]: each correctly rounded, so exact grid points like 1.2 are hit.
std::vector<double> radii(int first, int last, double per_unit) {
  std::vector<double> r;
  for (int k = first; k <= last; ++k) r.push_back(k / per_unit);
  return r;
}

std::vector<Cell> cells_of(const std::vector<double>& r, const std::function<Cell(double)>& cell) {
  std::vector<Cell> out;
  for (double v : r) out.push_back(cell(v));
  return out;
}

/// Deterministic pseudo-noise: every field of every cell times (1 + relative N(0, 1)).
std::vector<Cell> with_noise(std::vector<Cell> cells, double relative, unsigned seed) {
  boost::random::mt19937 rng(seed);
  boost::random::normal_distribution<double> g(0.0, relative);
  for (auto& c : cells)
    for (double* field : {&c.n, &c.u, &c.T, &c.Tpar, &c.Tperp, &c.Ma, &c.q, &c.flux}) *field *= 1 + g(rng);
  return cells;
}

/// Synthetic run directories (run.json, profile.dat, vdf_r<R>.dat) under a unique temporary root.
class RunTree {
 public:
  explicit RunTree(const std::string& test)
      : root_(fs::temp_directory_path() /
              ("kinescape_test_quantities_" + test + "_" + std::to_string(::getpid()))) {
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  ~RunTree() {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  RunTree(const RunTree&) = delete;
  RunTree& operator=(const RunTree&) = delete;

  fs::path dir(const std::string& name) const { return root_ / name; }
  const fs::path& root() const { return root_; }

  fs::path write_case(const std::string& name, const std::vector<Cell>& cells, const std::string& run_json) const {
    const fs::path d = dir(name);
    fs::create_directories(d);
    std::ofstream(d / "run.json") << run_json;
    std::ofstream p(d / "profile.dat");
    p << "# synthetic profile\n# r_R0 n_n0 u_C0 T_T0 Tpar_T0 Tperp_T0 Ma q_q0 flux_Phi00 dr_R0 n_err flux_err molecules\n";
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const Cell& c = cells[i];
      const double dr = i + 1 < cells.size() ? cells[i + 1].r - c.r : cells[i].r - cells[i - 1].r;
      char line[512];
      std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g 0 0 1000\n", c.r,
                    c.n, c.u, c.T, c.Tpar, c.Tperp, c.Ma, c.q, c.flux, dr);
      p << line;
    }
    return d;
  }

  /// A run directory holding only run.json (and the one-row profile every case must have).
  fs::path write_run_json(const std::string& name, const std::string& run_json) const {
    const fs::path d = dir(name);
    fs::create_directories(d);
    std::ofstream(d / "run.json") << run_json;
    std::ofstream(d / "profile.dat") << "# r_R0\n1\n";
    return d;
  }

  void write_vdf(const std::string& name, const std::string& radius, const std::vector<double>& v,
                 const std::vector<double>& f, double width, double total) const {
    std::ofstream out(dir(name) / ("vdf_r" + radius + ".dat"));
    out << "# distribution of v_par/C0\n# v_C0 f count\n";
    for (std::size_t b = 0; b < v.size(); ++b) {
      char line[128];
      std::snprintf(line, sizeof line, "%.10g %.17g %.0f\n", v[b], f[b], f[b] * total * width);
      out << line;
    }
  }

 private:
  fs::path root_;
};

io::Measured measure(const std::string& quantity, const Parameters& parameters, const fs::path& dir) {
  return io::measure_run("T.1", quantity, parameters, dir);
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

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A sonic profile with known answers: Ma rises quadratically through 1 at r* = 1.2345, T and n are smooth
// (not polynomial, so the local fits are approximations, good to ~1e-7 over +- 0.01 R0).
constexpr double sonic_r = 1.2345;
double sonic_mach(double r) { return 1 + 2 * (r - sonic_r) + 1.5 * (r - sonic_r) * (r - sonic_r); }
double sonic_T(double r) { return 0.6 + 0.4 * std::exp(-(r - 1) / 0.5); }
double sonic_n(double r) { return std::exp(-3 * (r - 1)); }
Cell sonic_cell(double r) {
  return flow_cell(r, sonic_n(r), sonic_mach(r) * std::sqrt(5 * sonic_T(r) / 6), sonic_T(r));
}

}  // namespace

TEST_CASE("sonic_state and isentropic_lambda0_max: a known sonic point, exact and with pseudo-noise") {
  const RunTree tree("sonic");
  const auto r = radii(1000, 1600, 1000);
  const auto exact = tree.write_case("exact", cells_of(r, sonic_cell), R"({"lambda0": 2})");
  const double T_star = sonic_T(sonic_r), n_star = sonic_n(sonic_r);

  const auto of = [&](const char* what, const fs::path& dir) { return measure("sonic_state", {{"of", what}}, dir); };
  const auto rs = of("r", exact), Ts = of("T", exact), ns = of("n", exact);
  CHECK(rs.value == Approx(sonic_r).epsilon(1e-6).scale(0));
  CHECK(Ts.value == Approx(T_star).epsilon(1e-6).scale(0));
  CHECK(ns.value == Approx(n_star).epsilon(1e-6).scale(0));
  CHECK(rs.r == Approx(sonic_r).epsilon(1e-6).scale(0));
  CHECK(rs.err < 1e-9);  // Ma is a parabola: no residuals
  CHECK(contains(rs.detail, "sonic point of case 'exact': r* = 1.2345"));

  // Bernoulli constant (5/4) T* + u*^2/2 - lambda0/(2 r*) vanishes at the returned lambda0 (second formula).
  const auto lmax = measure("isentropic_lambda0_max", {}, exact);
  CHECK(lmax.value == Approx(10.0 / 3.0 * T_star * sonic_r).epsilon(1e-6).scale(0));
  CHECK(std::abs(analytic::IsentropicOutflow({sonic_r, n_star, T_star}, lmax.value).bernoulli()) < 1e-6);

  // 0.3% pseudo-noise on every column: non-zero error bars that hold the truth within 3 sigma, and that are
  // not inflated (r_err ~ sigma(Ma fit) / slope ~ 0.003 sqrt(9/80) / 2 ~ 5e-4).
  const auto noisy = tree.write_case("noisy", with_noise(cells_of(r, sonic_cell), 0.003, 11), R"({"lambda0": 2})");
  const auto rn = of("r", noisy), Tn = of("T", noisy), nn = of("n", noisy);
  for (const auto& [m, truth] : {std::pair{rn, sonic_r}, std::pair{Tn, T_star}, std::pair{nn, n_star}}) {
    CHECK(m.err > 0);
    CHECK(m.err < 0.01 * truth);
    CHECK(std::abs(m.value - truth) < 3 * m.err);
  }
  // (10/3) T* r* with the relative errors of T* and r* in quadrature.
  const auto ln = measure("isentropic_lambda0_max", {}, noisy);
  CHECK(ln.value == Approx(10.0 / 3.0 * Tn.value * rn.value).epsilon(1e-12).scale(0));
  CHECK(ln.err == Approx(ln.value * std::sqrt(std::pow(Tn.err / Tn.value, 2) + std::pow(rn.err / rn.value, 2)))
                      .epsilon(1e-12)
                      .scale(0));
  CHECK(std::abs(ln.value - 10.0 / 3.0 * T_star * sonic_r) < 3 * ln.err);

  // The search window is the claim's: half_width = 0.05 fits over 101 cells.
  CHECK(measure("sonic_state", {{"of", "r"}, {"half_width", "0.05"}}, exact).value ==
        Approx(sonic_r).epsilon(1e-6).scale(0));
  CHECK(error_of([&] { of("u", exact); }) == "T.1: of = 'u' is unknown (accepted: T, r, n)");
  const auto subsonic = tree.write_case(
      "subsonic", cells_of(r, [](double v) { return flow_cell(v, 1, 0.3 * v, 1); }), R"({"lambda0": 2})");
  CHECK(error_of([&] { of("r", subsonic); }) == "case 'subsonic': the flow never reaches Ma = 1 (no sonic point)");
}

TEST_CASE("find_sonic_point: the reported errors match the scatter of independent noisy replicas") {
  // Independent route: Monte Carlo. r_err = sigma(Ma fit) / slope, and T_err, n_err add slope x r_err to their
  // own fit errors; all three must equal the spread of the results over replicas of the noise.
  boost::random::mt19937 rng(3);
  boost::random::normal_distribution<double> noise(0.0, 0.003);
  const auto r = radii(1000, 1600, 1000);
  const int replicas = 600;
  double sum[3] = {}, sum2[3] = {}, mean_err[3] = {};
  for (int k = 0; k < replicas; ++k) {
    std::vector<double> mach, T, n;
    for (double v : r) {
      mach.push_back(sonic_mach(v) + noise(rng));
      T.push_back(sonic_T(v) * (1 + noise(rng)));
      n.push_back(sonic_n(v) * (1 + noise(rng)));
    }
    const auto s = io::find_sonic_point(r, mach, T, n, 0.01);
    const double value[3] = {s.r, s.T, s.n}, err[3] = {s.r_err, s.T_err, s.n_err};
    for (int q = 0; q < 3; ++q) {
      sum[q] += value[q];
      sum2[q] += value[q] * value[q];
      mean_err[q] += err[q] / replicas;
    }
  }
  const double truth[3] = {sonic_r, sonic_T(sonic_r), sonic_n(sonic_r)};
  for (int q = 0; q < 3; ++q) {
    const double mean = sum[q] / replicas, sd = std::sqrt(sum2[q] / replicas - mean * mean);
    CAPTURE(q);
    CHECK(mean_err[q] == Approx(sd).epsilon(0.12).scale(0));
    CHECK(std::abs(mean - truth[q]) < 4 * sd / std::sqrt(replicas));  // unbiased
  }
}

TEST_CASE("isentropic_ratio: a profile built from Eq. 1 is 1 at 3 r*, and follows a departure in n") {
  // Sonic state r* = 1.2, n* = 0.3, T* = 0.65 in lambda0 = 1.5 (Bernoulli constant > 0: the flow reaches 3 r*).
  // The supersonic branch leaves r* like sqrt(r - r*); below r* the continuation is its point reflection
  // through the sonic state (Ma = 2 - Ma(2 r* - r) < 1, likewise n and T), so the local fits at r* are exact.
  const analytic::SonicState sonic{1.2, 0.3, 0.65};
  const analytic::IsentropicOutflow flow(sonic, 1.5);
  const auto profile = [&](const std::function<double(double)>& n_factor) {
    std::vector<Cell> cells;
    for (int k = 1000; k <= 4000; ++k) {
      const double r = k / 1000.0;
      analytic::FlowState s;
      if (k >= 1200) {
        s = flow.at(r);
      } else {
        const auto above = flow.at((2400 - k) / 1000.0);
        s = {r, 2 * sonic.n - above.n, 0, 2 * sonic.T - above.T, 2 - above.mach};
        s.u = s.mach * std::sqrt(5 * s.T / 6);
      }
      cells.push_back(flow_cell(r, s.n * n_factor(r), s.u, s.T));
      cells.back().Ma = s.mach;
    }
    return cells;
  };
  const RunTree tree("isentropic");
  const auto iso = tree.write_case("iso", profile([](double) { return 1.0; }), R"({"lambda0": 1.5})");
  const auto below = profile([](double) { return 1.0; });
  for (std::size_t k = 0; k < 200; ++k) {  // the continuation below r* is subsonic and physical
    CHECK(below[k].Ma > 0);
    CHECK(below[k].Ma < 1);
    CHECK(below[k].n > 0);
    CHECK(below[k].T > 0);
  }

  const auto ratio = [&](const char* column, const fs::path& dir) {
    return measure("isentropic_ratio", {{"column", column}, {"r", "3.6"}}, dir);
  };
  for (const std::string column : {"n_n0", "T_T0", "u_C0", "Ma"}) {
    CAPTURE(column);
    const auto m = ratio(column.c_str(), iso);
    CHECK(m.value == Approx(1.0).epsilon(1e-3).scale(0));
    // Noise-free, yet the quadratic fits across the sqrt(r - r*) cusp leave residuals that the sonic state's
    // errors count as scatter (~0.5%).
    CHECK(m.err > 0);
    CHECK(m.err < 0.01);
    CHECK(m.r == 3.6);
  }
  CHECK(measure("sonic_state", {{"of", "r"}}, iso).value == Approx(1.2).epsilon(1e-9).scale(0));

  // n raised by 10% above r = 2.5 only (the sonic state is untouched): the n ratio is 1.1, T and u stay 1.
  const auto denser = tree.write_case(
      "denser", profile([](double r) { return r > 2.5 ? 1.1 : 1.0; }), R"({"lambda0": 1.5})");
  CHECK(ratio("n_n0", denser).value == Approx(1.1).epsilon(1e-3).scale(0));
  CHECK(ratio("T_T0", denser).value == Approx(1.0).epsilon(1e-3).scale(0));
  CHECK(ratio("u_C0", denser).value == Approx(1.0).epsilon(1e-3).scale(0));
  // n raised by 10% everywhere raises n* too, and Eq. 1 is linear in n*: the ratio stays 1.
  const auto scaled = tree.write_case("scaled", profile([](double) { return 1.1; }), R"({"lambda0": 1.5})");
  CHECK(ratio("n_n0", scaled).value == Approx(1.0).epsilon(1e-3).scale(0));

  CHECK(error_of([&] { ratio("q_q0", iso); }) ==
        "T.1: column 'q_q0' has no isentropic counterpart (accepted: n_n0, T_T0, u_C0, Ma)");
  CHECK(contains(error_of([&] { ratio("bogus", iso); }), "no column 'bogus'"));
  // lambda0 = 5: the Bernoulli constant of the same sonic state is negative, the flow cannot reach 3.6.
  const auto bound = tree.write_case("bound", profile([](double) { return 1.0; }), R"({"lambda0": 5})");
  CHECK(error_of([&] { ratio("n_n0", bound); })
            .starts_with("T.1: the isentropic flow from the sampled sonic state does not reach r = 3.6 ("));
  const auto no_lambda = tree.write_case("no_lambda", profile([](double) { return 1.0; }), R"({"kn0": 0.01})");
  CHECK(error_of([&] { ratio("n_n0", no_lambda); }) == "run.json of case 'no_lambda' has no number 'lambda0'");
}

TEST_CASE("vdf_peak: the most probable speed of a binned shifted Maxwellian, absolute and over u") {
  // f = exp(-(v - u)^2) / sqrt(pi) averaged over bins 0.04 wide; u = 0.83 lies a quarter bin from a centre.
  const double u = 0.83, width = 0.04;
  std::vector<double> v, f;
  for (int b = 0; b < 125; ++b) {
    const double lo = -1.5 + b * width, hi = lo + width;
    v.push_back(lo + width / 2);
    f.push_back((std::erf(hi - u) - std::erf(lo - u)) / (2 * width));
  }
  const RunTree tree("vdf");
  // The profile's bulk speed at r = 2 is u (u(r) = u sqrt(r/2)).
  tree.write_case("vdf", cells_of(radii(100, 300, 100), [&](double r) { return flow_cell(r, 1, u * std::sqrt(r / 2), 1); }),
                  R"({"lambda0": 3})");
  tree.write_vdf("vdf", "2", v, f, width, 1e6);
  const auto dir = tree.dir("vdf");

  const auto peak = measure("vdf_peak", {{"r", "2"}}, dir);
  CHECK(std::abs(peak.value - u) < 0.02 * width);
  CHECK(peak.r == 2);
  // The default window is one local thermal width, sqrt(T_par / 2) C0 = 0.707 C0 at T_par = T0; half_width overrides it.
  CHECK(contains(peak.detail, "quadratic over +- 0.707107 C0"));
  const auto narrow = measure("vdf_peak", {{"r", "2"}, {"half_width", "0.3"}}, dir);
  CHECK(contains(narrow.detail, "quadratic over +- 0.3 C0"));
  CHECK(std::abs(narrow.value - u) < 0.02 * width);
  const auto over_u = measure("vdf_peak", {{"r", "2"}, {"relative_to", "u"}}, dir);
  CHECK(over_u.value == Approx(peak.value / u).epsilon(1e-6).scale(0));
  CHECK(std::abs(over_u.value - 1) < 0.02 * width / u);
  CHECK(error_of([&] { measure("vdf_peak", {{"r", "2"}, {"relative_to", "T"}}, dir); }) ==
        "T.1: relative_to = 'T' (accepted: u)");

  // A rising histogram has no maximum inside: curvature >= 0 is refused, not extrapolated.
  std::vector<double> ramp;
  for (double x : v) ramp.push_back(std::exp(x));
  tree.write_vdf("vdf", "1.5", v, ramp, width, 1e6);
  CHECK(error_of([&] { measure("vdf_peak", {{"r", "1.5"}}, dir); }) ==
        "T.1: the histogram of case 'vdf' has no rounded peak");
  const std::string missing = error_of([&] { measure("vdf_peak", {{"r", "2.5"}}, dir); });
  CHECK(missing.starts_with("T.1: case 'vdf' has no histogram "));
  CHECK(contains(missing, "vdf_r2.5.dat"));
}

TEST_CASE("profile_value, max_in_range, profile_ratio_between_cases: fits of known columns") {
  // T = 0.5 + 0.5/r, T_par = T (1 + 0.3 x), T_perp = T (1 - 0.15 x), x = 1 - 1/r (so T = (T_par + 2 T_perp)/3);
  // q_q0 = 1.2 - 3 (r - 1.7)^2 is a parabola with its maximum on the cell r = 1.7.
  const auto cell = [](double r, double n_scale, double T_scale) {
    const double T = (0.5 + 0.5 / r) * T_scale, x = 1 - 1 / r;
    Cell c = flow_cell(r, n_scale * std::exp(-(r - 1)), 0.1, T);
    c.Tpar = T * (1 + 0.3 * x);
    c.Tperp = T * (1 - 0.15 * x);
    c.q = 1.2 - 3 * (r - 1.7) * (r - 1.7);
    return c;
  };
  const RunTree tree("profile");
  const auto r = radii(100, 400, 100);
  const auto base = tree.write_case("base", cells_of(r, [&](double v) { return cell(v, 1, 1); }), "{}");
  tree.write_case("hot", cells_of(r, [&](double v) { return cell(v, 1.3, 1.1); }), "{}");

  const auto T = measure("profile_value", {{"column", "T_T0"}, {"r", "2.5"}}, base);
  CHECK(T.value == Approx(0.7).epsilon(1e-6).scale(0));
  CHECK(T.r == 2.5);
  CHECK(contains(T.detail, "T_T0 = 0.7 +- "));
  // Derived column: at r = 3, x = 2/3 and T_perp/T_par = 0.9/1.2.
  CHECK(measure("profile_value", {{"column", "Tperp_over_Tpar"}, {"r", "3"}}, base).value ==
        Approx(0.75).epsilon(1e-6).scale(0));

  const auto peak = measure("max_in_range", {{"column", "q_q0"}, {"r_min", "1.5"}, {"r_max", "2.5"}}, base);
  CHECK(peak.value == Approx(1.2).epsilon(1e-9).scale(0));
  CHECK(peak.r == Approx(1.7).epsilon(1e-12).scale(0));
  // Above the parabola's vertex the largest value in range is at its lower end, 1.2 - 3 (0.3)^2.
  const auto edge = measure("max_in_range", {{"column", "q_q0"}, {"r_min", "2"}, {"r_max", "3"}}, base);
  CHECK(edge.value == Approx(0.93).epsilon(1e-9).scale(0));
  CHECK(edge.r == Approx(2.0).epsilon(1e-12).scale(0));
  CHECK(error_of([&] { measure("max_in_range", {{"column", "q_q0"}, {"r_min", "4.5"}, {"r_max", "5"}}, base); }) ==
        "T.1: no cell of case 'base' in [4.5, 5]");

  // Between cases: n x 1.3 and T x 1.1 in 'hot'.
  const auto ratio = [&](const char* column, const fs::path& dir) {
    return measure("profile_ratio_between_cases", {{"column", column}, {"r", "2"}, {"other_case", "base"}}, dir);
  };
  CHECK(ratio("n_n0", tree.dir("hot")).value == Approx(1.3).epsilon(1e-6).scale(0));
  CHECK(ratio("T_T0", tree.dir("hot")).value == Approx(1.1).epsilon(1e-6).scale(0));
  // With pseudo-noise the error is the two fits' relative errors in quadrature.
  tree.write_case("noisy_hot", with_noise(cells_of(r, [&](double v) { return cell(v, 1.3, 1.1); }), 0.01, 5), "{}");
  tree.write_case("noisy_base", with_noise(cells_of(r, [&](double v) { return cell(v, 1, 1); }), 0.01, 6), "{}");
  const auto a = measure("profile_value", {{"column", "n_n0"}, {"r", "2"}}, tree.dir("noisy_hot"));
  const auto b = measure("profile_value", {{"column", "n_n0"}, {"r", "2"}}, tree.dir("noisy_base"));
  const auto noisy = measure("profile_ratio_between_cases", {{"column", "n_n0"}, {"r", "2"}, {"other_case", "noisy_base"}},
                             tree.dir("noisy_hot"));
  CHECK(a.err > 0);
  CHECK(noisy.value == Approx(a.value / b.value).epsilon(1e-12).scale(0));
  CHECK(noisy.err == Approx(a.value / b.value * std::hypot(a.err / a.value, b.err / b.value)).epsilon(1e-12).scale(0));
  CHECK(std::abs(noisy.value - 1.3) < 3 * noisy.err);
  CHECK(contains(error_of([&] { ratio("n_n0", tree.dir("nowhere")); }), "nowhere/run.json' (run the case first)"));
}

TEST_CASE("heat_flux_over_collisionless: a heat flux that is a known multiple of the collisionless one") {
  // q = 0.8 q_collisionless(r) from the analytic module itself: the quantity must return the factor.
  const double lambda0 = 3;
  const RunTree tree("heat_flux");
  const auto dir = tree.write_case("free", cells_of(radii(100, 300, 100), [&](double r) {
                                     Cell c = flow_cell(r, 1, 0.1, 1);
                                     c.q = 0.8 * analytic::collisionless_state(lambda0, r).q;
                                     return c;
                                   }),
                                   R"({"lambda0": 3})");
  const auto m = measure("heat_flux_over_collisionless", {{"r", "2"}, {"half_width", "0.1"}}, dir);
  CHECK(m.value == Approx(0.8).epsilon(1e-5).scale(0));
  CHECK(m.r == 2);
  CHECK(error_of([&] { measure("heat_flux_over_collisionless", {{"r", "2"}}, dir); }) ==
        "T.1: parameter 'half_width' is missing");
  CHECK(contains(error_of([&] { measure("heat_flux_over_collisionless", {{"r", "0.5"}, {"half_width", "0.1"}}, dir); }),
                 "T.1: r = 0.5"));
}

TEST_CASE("run_value_ratio and phi_over_collisionless: run.json numbers and their propagated errors") {
  const RunTree tree("run_values");
  const auto rates = tree.write_run_json(
      "rates", R"({"lambda0": 5, "phi_over_phi00": 2e-4, "phi_over_phi00_err": 1e-5, "energy_escape": 5e-4,
                  "energy_escape_err": 2e-5, "label": "x"})");
  tree.write_run_json("other", R"({"phi_over_phi00": 1e-4})");
  tree.write_run_json("zero", R"({"phi_over_phi00": 0})");

  // Same case: 2e-4 / 5e-4 = 0.4, relative errors 5% and 4%: 0.4 sqrt(0.05^2 + 0.04^2) = 0.4 sqrt(0.0041).
  const auto same = measure("run_value_ratio", {{"key", "phi_over_phi00"}, {"other_key", "energy_escape"}}, rates);
  CHECK(same.value == Approx(0.4).epsilon(1e-12).scale(0));
  CHECK(same.err == Approx(0.025612496949731).epsilon(1e-12).scale(0));
  CHECK(same.r == 0);
  // Other case without an _err: 2e-4 / 1e-4 = 2 with the numerator's 5% alone.
  const auto across = measure("run_value_ratio", {{"key", "phi_over_phi00"}, {"other_case", "other"}}, rates);
  CHECK(across.value == Approx(2.0).epsilon(1e-12).scale(0));
  CHECK(across.err == Approx(0.1).epsilon(1e-12).scale(0));
  CHECK(error_of([&] { measure("run_value_ratio", {{"key", "phi_over_phi00"}, {"other_case", "zero"}}, rates); }) ==
        "T.1: 'phi_over_phi00' of case 'zero' is 0");
  CHECK(error_of([&] { measure("run_value_ratio", {{"key", "nokey"}}, rates); }) ==
        "run.json of case 'rates' has no number 'nokey'");
  CHECK(error_of([&] { measure("run_value_ratio", {{"key", "label"}}, rates); }) ==
        "run.json of case 'rates' has no number 'label'");

  // The free-molecular fraction (1 + lambda0) exp(-lambda0) is the emitted flux-weighted Maxwellian's share
  // above v_esc: the integral of 2 v^3 exp(-v^2) from sqrt(lambda0) to infinity (v in C0).
  boost::math::quadrature::exp_sinh<double> integrator;
  // (Beyond v = 30 the integrand underflows; v^3 exp(-v^2) itself would be inf x 0 at the far end.)
  const double free = integrator.integrate([](double v) { return v > 30 ? 0.0 : 2 * v * v * v * std::exp(-v * v); },
                                           std::sqrt(5.0), std::numeric_limits<double>::infinity());
  CHECK(free == Approx(0.04043).epsilon(1e-4).scale(0));  // reference/formulas.md table
  const auto phi = measure("phi_over_collisionless", {}, rates);
  CHECK(phi.value == Approx(2e-4 / free).epsilon(1e-10).scale(0));
  CHECK(phi.err == Approx(1e-5 / free).epsilon(1e-10).scale(0));
  CHECK(error_of([&] { measure("phi_over_collisionless", {}, tree.dir("other")); }) ==
        "run.json of case 'other' has no number 'lambda0'");
}

TEST_CASE("measure_run: missing, non-number and out-of-range parameters name the parameter") {
  const RunTree tree("errors");
  const auto dir = tree.write_case("base", cells_of(radii(100, 400, 100), [](double r) { return flow_cell(r, 1, 0.1, 1); }),
                                   "{}");
  CHECK(error_of([&] { measure("profile_value", {{"r", "2"}}, dir); }) == "T.1: parameter 'column' is missing");
  CHECK(error_of([&] { measure("profile_value", {{"column", "n_n0"}, {"r", "two"}}, dir); }) ==
        "T.1: parameter r = 'two' is not a number");
  CHECK(error_of([&] { measure("profile_value", {{"column", "n_n0"}, {"r", "2"}, {"half_width", "wide"}}, dir); }) ==
        "T.1: parameter half_width = 'wide' is not a number");
  CHECK(error_of([&] { measure("profile_value", {{"column", "n_n0"}, {"r", "5"}}, dir); }) ==
        "r = 5 is outside the sampled profile of case 'base' [1, 4]");
  CHECK(error_of([&] { measure("profile_value", {{"column", "n_n0"}, {"r", "0.5"}}, dir); }) ==
        "r = 0.5 is outside the sampled profile of case 'base' [1, 4]");
  CHECK(error_of([&] { measure("magic", {}, dir); }) == "T.1: quantity 'magic' is unknown");
  CHECK(contains(error_of([&] { measure("profile_value", {{"column", "n_n0"}, {"r", "2"}}, tree.dir("none")); }),
                 "none/run.json' (run the case first)"));
}

TEST_CASE("claims: a documented disagreement is DISAGREES when it shows and PASS with a note when it does not") {
  const RunTree tree("disagrees");
  tree.write_run_json("rates", R"({"phi_over_phi00": 2e-4, "phi_over_phi00_err": 1e-5})");
  const std::string statuses =
      "status.quick = checked\nstatus.standard = disagrees: our Phi is 5x below the paper's (paper.md)\n"
      "status.paper = not-checked: too long\n";
  const auto claim = [&](const char* c, const char* expect) {
    std::istringstream in(std::string("[R.1]\nclaim = c\nquantity = run_value\ncase = ") + c +
                          "\nkey = phi_over_phi00\nexpect = " + expect + "\nrationale = r\n" + statuses);
    return io::parse_claims(in, "c.ini").front();
  };
  const std::string root = tree.root().string();

  const auto shows = io::evaluate(claim("rates", "> 1e-3"), root, "standard");
  CHECK(shows.verdict == io::Verdict::disagrees);
  CHECK(shows.reason == "our Phi is 5x below the paper's (paper.md)");
  CHECK(contains(io::format_result(shows), "DISAGREES (documented: our Phi is 5x below the paper's (paper.md))"));
  // The same measurement at a plainly checked profile is a failure.
  CHECK(io::evaluate(claim("rates", "> 1e-3"), root, "quick").verdict == io::Verdict::fail);

  const auto absent = io::evaluate(claim("rates", "> 1e-4"), root, "standard");
  CHECK(absent.verdict == io::Verdict::pass);
  CHECK(absent.reason == "the documented disagreement did not show: our Phi is 5x below the paper's (paper.md)");
  CHECK(io::format_result(absent).ends_with("PASS (the documented disagreement did not show: our Phi is 5x below the "
                                            "paper's (paper.md))"));
  // No measurement is no evidence either way: a missing run is NOT-RUN (which fails the figure), not DISAGREES,
  // even where a disagreement is documented.
  const auto missing = io::evaluate(claim("nowhere", "> 1e-3"), root, "standard");
  CHECK_FALSE(missing.measured);
  CHECK(missing.verdict == io::Verdict::not_run);
}

TEST_CASE("measure_run: a run that never became steady is refused, with its reason") {
  const RunTree tree("unsteady");
  const auto run = tree.write_run_json(
      "drifting", R"({"lambda0": 3, "phi_over_phi00": 0.02, "steady": false, "steady_reason": "NOT steady: still filling"})");
  CHECK(error_of([&] { measure("run_value", {{"key", "phi_over_phi00"}}, run); }) ==
        "case 'drifting' did not reach steady state (NOT steady: still filling)");
  const auto settled = tree.write_run_json("settled", R"({"phi_over_phi00": 0.02, "steady": true})");
  CHECK(measure("run_value", {{"key", "phi_over_phi00"}}, settled).value == Approx(0.02).epsilon(1e-12).scale(0));
}
