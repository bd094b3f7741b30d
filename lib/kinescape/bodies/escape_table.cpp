#include "kinescape/bodies/escape_table.hpp"
#include "kinescape/bodies/regime.hpp"

#include "kinescape/analytic/barometric.hpp"
#include "kinescape/analytic/isentropic.hpp"
#include "kinescape/analytic/jeans.hpp"
#include "kinescape/error.hpp"
#include "kinescape/io/text.hpp"
#include "kinescape/version.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <ranges>
#include <sstream>
#include <tuple>

namespace kinescape::bodies {

namespace fs = std::filesystem;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr const char* column_header =
    "lambda0 kn0 phi_over_phi00 phi_err energy_escape energy_err r_exo phi_jeans_over_phi00 steady runs source";
constexpr std::size_t column_count = 11;
constexpr const char* provenance_prefix = "provenance: ";

bool same_value(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); }

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  return first == std::string::npos ? std::string() : s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, sep))
    if (!item.empty()) out.push_back(item);
  return out;
}

/// A number of run.json that may be null (no exobase found): NaN then.
double optional_number(const nlohmann::json& run, const char* key) {
  const auto it = run.find(key);
  return it == run.end() || it->is_null() ? nan : it->get<double>();
}

/// The cell [axis[lo], axis[hi]] of a sorted axis that holds x (lo = hi at a node) and x's position t in it.
struct Bracket {
  std::size_t lo, hi;
  double t;  // position in the cell, 0 at lo, 1 at hi
};

/// Largest |quadratic correction| to the linear interpolation of f between axis[lo] and axis[hi] at x,
/// using each neighbour outside the cell as the third node: f[x_k, x_lo, x_hi] (x - x_lo)(x - x_hi).
/// NaN when the axis has no third node; 0 on a single-valued axis (no interpolation happens there).
double curvature_error(const std::vector<double>& axis, const Bracket& b, double x,
                       const std::function<double(std::size_t)>& f) {
  if (b.lo == b.hi) return 0.0;
  double worst = nan;
  for (const std::ptrdiff_t k : {static_cast<std::ptrdiff_t>(b.lo) - 1, static_cast<std::ptrdiff_t>(b.hi) + 1}) {
    if (k < 0 || k >= static_cast<std::ptrdiff_t>(axis.size())) continue;
    const auto kk = static_cast<std::size_t>(k);
    const double x0 = axis[kk], x1 = axis[b.lo], x2 = axis[b.hi];
    const double d01 = (f(b.lo) - f(kk)) / (x1 - x0), d12 = (f(b.hi) - f(b.lo)) / (x2 - x1);
    const double second = (d12 - d01) / (x2 - x0);
    const double e = std::abs(second * (x - x1) * (x - x2));
    worst = std::isnan(worst) ? e : std::max(worst, e);
  }
  return worst;
}

std::string range_text(const std::vector<double>& axis, const char* name) {
  return format("%g", axis.front()) + " <= " + name + " <= " + format("%g", axis.back());
}

/// Source path as stored: relative to the table's directory when inside it, else absolute.
std::string stored_source(const std::string& run_dir, const std::string& table_dir) {
  const fs::path run = fs::weakly_canonical(fs::absolute(run_dir));
  const fs::path table = fs::weakly_canonical(fs::absolute(table_dir));
  const fs::path rel = run.lexically_relative(table);
  const bool inside = !rel.empty() && *rel.begin() != "..";
  const std::string s = (inside ? rel : run).string();
  if (s.find_first_of(" \t,") != std::string::npos)
    throw InputError("run directory '" + s + "' contains a blank or comma (the table stores sources as one word)");
  return s;
}

}  // namespace

nlohmann::json read_run_json(const fs::path& dir) {
  const fs::path path = dir / "run.json";
  std::ifstream in(path);
  if (!in) throw InputError("'" + path.string() + "' cannot be read");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError("'" + path.string() + "' is not a kinescape run.json: " + e.what());
  }
}

std::string known_bias_of_run(const nlohmann::json& run) {
  if (!run.contains("config")) return {};
  return dsmc::RunConfig::from_json(run.at("config")).known_bias();
}

nlohmann::json trajectory_of_run(const nlohmann::json& run) {
  // The physics, the numerics and the seed. The run controls (when sampling may start or must stop, batch length,
  // target, histograms) and the escape estimator (probes have random streams of their own and leave the gas's
  // history as it is) decide which stretch of one random history is averaged, so two runs equal here share
  // (at least the start of) their history and are not independent. Read through RunConfig and resolved, so that
  // a run.json written before a field existed compares at the value it had.
  if (!run.contains("config")) return nlohmann::json::object();
  dsmc::RunConfig config = dsmc::RunConfig::from_json(run.at("config"));
  config.resolve();
  nlohmann::json c = config.to_json();
  for (const char* control : {"target_error", "min_batches", "max_batches", "max_time", "vdf_radii", "batch_time",
                              "min_transient", "max_transient", "min_fine_time", "escape_probes", "probe_depth",
                              "probe_energy_split"})
    c.erase(control);
  return c;
}

TablePoint point_from_run(const nlohmann::json& run, const std::string& source) {
  try {
    const auto& cfg = run.at("config");
    if (!cfg.at("collisions").get<bool>())
      throw InputError(source + ": collisionless run (the table holds collisional hard-sphere runs)");
    if (cfg.at("model").get<std::string>() != "hs")
      throw InputError(source + ": model " + cfg.at("model").get<std::string>() +
                       " (the table holds hard-sphere runs, model hs)");
    if (const auto bias = known_bias_of_run(run); !bias.empty())
      throw InputError(source + ": known bias (" + bias + "); the table takes runs without one");
    TablePoint p;
    p.lambda0 = run.at("lambda0").get<double>();
    p.kn0 = run.at("kn0").get<double>();
    // Errors are null when the run ended before two sampling batches.
    p.phi = run.at("phi_over_phi00").get<double>();
    p.phi_err = optional_number(run, "phi_over_phi00_err");
    p.energy = run.at("energy_escape").get<double>();
    p.energy_err = optional_number(run, "energy_escape_err");
    p.r_exo = optional_number(run, "r_exo");
    p.phi_jeans = optional_number(run, "phi_jeans_over_phi00");
    p.steady = run.at("steady").get<bool>();
    p.sources = {source};
    return p;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": not a kinescape run.json (" + e.what() + ")");
  }
}

TablePoint combine(std::span<const TablePoint> runs) {
  if (runs.empty()) throw std::logic_error("combine: no runs");
  if (runs.size() == 1) return runs.front();
  TablePoint c = runs.front();
  double w_sum = 0, phi = 0, we_sum = 0, energy = 0, w_exo = 0, r_exo = 0, w_jeans = 0, jeans = 0;
  c.runs = 0;
  c.sources.clear();
  for (const auto& p : runs) {
    if (!same_value(p.lambda0, c.lambda0) || !same_value(p.kn0, c.kn0))
      throw std::logic_error("combine: runs of different (lambda0, Kn0)");
    if (!(p.phi_err > 0) || !(p.energy_err > 0))
      throw InputError("cannot combine the runs at lambda0 = " + format_number(p.lambda0) + ", Kn0 = " +
                       format_number(p.kn0) + ": " + (p.sources.empty() ? "a run" : p.sources.front()) +
                       " has no error estimate > 0 (inverse-variance weighting needs one)");
    const double w = 1 / (p.phi_err * p.phi_err), we = 1 / (p.energy_err * p.energy_err);
    w_sum += w;
    phi += w * p.phi;
    we_sum += we;
    energy += we * p.energy;
    if (std::isfinite(p.r_exo)) {
      w_exo += w;
      r_exo += w * p.r_exo;
    }
    if (std::isfinite(p.phi_jeans)) {
      w_jeans += w;
      jeans += w * p.phi_jeans;
    }
    c.steady = c.steady && p.steady;
    c.runs += p.runs;
    c.sources.insert(c.sources.end(), p.sources.begin(), p.sources.end());
  }
  c.phi = phi / w_sum;
  c.phi_err = 1 / std::sqrt(w_sum);
  c.energy = energy / we_sum;
  c.energy_err = 1 / std::sqrt(we_sum);
  c.r_exo = w_exo > 0 ? r_exo / w_exo : nan;
  c.phi_jeans = w_jeans > 0 ? jeans / w_jeans : nan;
  return c;
}

EscapeTable EscapeTable::parse(std::istream& in, const std::string& source) {
  EscapeTable t;
  t.source_ = source;
  std::string header;
  std::size_t line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const std::string where = source + ":" + std::to_string(line_number);
    if (line[first] == '#') {
      const std::string text = trim(line.substr(first + 1));
      if (text.starts_with(provenance_prefix))
        t.provenance.push_back(text.substr(std::string(provenance_prefix).size()));
      else if (t.points.empty())
        header = text;
      continue;
    }
    if (t.points.empty() && header != column_header)
      throw InputError(where + ": not a kinescape escape table (the last '#' line before the rows must be '# " +
                       column_header + "')");
    std::istringstream words(line);
    std::vector<std::string> f;
    for (std::string w; words >> w;) f.push_back(w);
    if (f.size() != column_count)
      throw InputError(where + ": " + std::to_string(f.size()) + " fields (the header names " +
                       std::to_string(column_count) + ")");
    TablePoint p;
    p.lambda0 = io::table_number(f[0], where);
    p.kn0 = io::table_number(f[1], where);
    p.phi = io::table_number(f[2], where);
    p.phi_err = io::table_number(f[3], where);
    p.energy = io::table_number(f[4], where);
    p.energy_err = io::table_number(f[5], where);
    p.r_exo = io::table_number(f[6], where);
    p.phi_jeans = io::table_number(f[7], where);
    p.steady = io::table_number(f[8], where) != 0;
    p.runs = static_cast<int>(io::table_number(f[9], where));
    if (f[10] != "-") p.sources = split(f[10], ',');
    require_at_least(where + ": lambda0", p.lambda0, 0.0);
    require_positive(where + ": kn0", p.kn0);
    if (t.find(p.lambda0, p.kn0))
      throw InputError(where + ": a second row for lambda0 = " + f[0] + ", kn0 = " + f[1]);
    t.points.push_back(std::move(p));
  }
  if (t.points.empty()) throw InputError(source + ": no data rows");
  return t;
}

EscapeTable EscapeTable::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("escape table '" + path + "' cannot be read");
  return parse(in, path);
}

void EscapeTable::write(std::ostream& out) const {
  out << "# kinescape escape-rate table: hard-sphere DSMC escape rates on a (lambda0, Kn0) grid\n"
         "# units: phi in Phi00 = 4 pi R0^2 n0 sqrt(kT0/(2 pi m)); energy_escape in Phi00 k T0 (carried to "
         "infinity); r_exo (nominal exobase) in R0; phi_jeans_over_phi00 = Jeans rate at r_exo; nan = no exobase\n"
         "# errors: batch-mean standard errors; rows with runs > 1 combine their runs by inverse-variance weighting\n"
         "# source: the run directories (relative to this file's directory when inside it)\n";
  for (const auto& line : provenance) out << "# " << provenance_prefix << line << '\n';
  out << "# " << column_header << '\n';
  std::vector<const TablePoint*> sorted;
  for (const auto& p : points) sorted.push_back(&p);
  std::ranges::sort(sorted, [](const TablePoint* a, const TablePoint* b) {
    return a->lambda0 != b->lambda0 ? a->lambda0 < b->lambda0 : a->kn0 < b->kn0;
  });
  for (const TablePoint* p : sorted) {
    std::string sources;
    for (const auto& s : p->sources) sources += (sources.empty() ? "" : ",") + s;
    char line[512];
    std::snprintf(line, sizeof line, "%.10g %.10g %.10g %.4g %.10g %.4g %.6g %.10g %d %d %s\n", p->lambda0, p->kn0,
                  p->phi, p->phi_err, p->energy, p->energy_err, p->r_exo, p->phi_jeans, p->steady ? 1 : 0, p->runs,
                  sources.empty() ? "-" : sources.c_str());
    out << line;
  }
}

void EscapeTable::write(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw InputError("cannot write '" + tmp + "'");
    write(out);
    if (!out) throw InputError("cannot write '" + tmp + "'");
  }
  fs::rename(tmp, path);
}

const TablePoint* EscapeTable::find(double lambda0, double kn0) const {
  for (const auto& p : points)
    if (same_value(p.lambda0, lambda0) && same_value(p.kn0, kn0)) return &p;
  return nullptr;
}

std::pair<double, double> EscapeTable::lambda0_range() const {
  std::pair<double, double> range{INFINITY, -INFINITY};
  for (const auto& p : points) range = {std::min(range.first, p.lambda0), std::max(range.second, p.lambda0)};
  return range;
}

void EscapeTable::insert(TablePoint p) {
  for (auto& q : points)
    if (same_value(q.lambda0, p.lambda0) && same_value(q.kn0, p.kn0)) {
      q = std::move(p);
      return;
    }
  points.push_back(std::move(p));
}

Grid EscapeTable::grid() const {
  Grid g;
  for (const auto& p : points) {
    if (std::ranges::none_of(g.lambda0, [&](double v) { return same_value(v, p.lambda0); })) g.lambda0.push_back(p.lambda0);
    if (std::ranges::none_of(g.kn0, [&](double v) { return same_value(v, p.kn0); })) g.kn0.push_back(p.kn0);
  }
  std::ranges::sort(g.lambda0);
  std::ranges::sort(g.kn0);
  while (!g.lambda0.empty() && !g.kn0.empty()) {
    // Fraction of missing points per axis value; drop the worst until the grid is complete.
    double worst = 0;
    bool worst_is_lambda = true;
    std::size_t worst_at = 0;
    for (std::size_t i = 0; i < g.lambda0.size(); ++i) {
      const double missing = static_cast<double>(std::ranges::count_if(g.kn0, [&](double k) { return !find(g.lambda0[i], k); })) /
                             static_cast<double>(g.kn0.size());
      if (missing > worst) std::tie(worst, worst_is_lambda, worst_at) = std::tuple(missing, true, i);
    }
    for (std::size_t j = 0; j < g.kn0.size(); ++j) {
      const double missing = static_cast<double>(std::ranges::count_if(g.lambda0, [&](double l) { return !find(l, g.kn0[j]); })) /
                             static_cast<double>(g.lambda0.size());
      if (missing > worst) std::tie(worst, worst_is_lambda, worst_at) = std::tuple(missing, false, j);
    }
    if (worst == 0) break;
    auto& axis = worst_is_lambda ? g.lambda0 : g.kn0;
    axis.erase(axis.begin() + static_cast<std::ptrdiff_t>(worst_at));
  }
  g.index.assign(g.lambda0.size(), std::vector<std::size_t>(g.kn0.size()));
  for (std::size_t i = 0; i < g.lambda0.size(); ++i)
    for (std::size_t j = 0; j < g.kn0.size(); ++j)
      g.index[i][j] = static_cast<std::size_t>(find(g.lambda0[i], g.kn0[j]) - points.data());
  return g;
}

Interpolation EscapeTable::interpolate(double lambda0, double kn0) const {
  require_at_least("lambda0", lambda0, 0.0);
  require_positive("kn0", kn0);
  if (points.empty()) throw InputError(name() + ": no points to interpolate");
  const auto axis_of = [&](auto value, auto keep) {
    std::vector<double> axis;
    for (const auto& p : points)
      if (keep(p) && std::ranges::none_of(axis, [&](double v) { return same_value(v, value(p)); })) axis.push_back(value(p));
    std::ranges::sort(axis);
    return axis;
  };
  const auto lambda_of = [](const TablePoint& p) { return p.lambda0; };
  const auto kn_of = [](const TablePoint& p) { return p.kn0; };
  const auto every = [](const TablePoint&) { return true; };
  const std::vector<double> all_lambda = axis_of(lambda_of, every), all_kn = axis_of(kn_of, every);
  const auto outside = [&](const char* quantity, double v, const std::vector<double>& axis) {
    const double lo = axis.front(), hi = axis.back();
    if ((v < lo && !same_value(v, lo)) || (v > hi && !same_value(v, hi)))
      throw InputError(std::string(quantity) + " = " + format("%.4g", v) + " is outside the " + name() +
                       " (accepted: " + range_text(axis, quantity) + ")");
  };
  outside("lambda0", lambda0, all_lambda);
  outside("kn0", kn0, all_kn);

  // The cell: a node where x is one (no interpolation along that axis), else the two neighbouring values.
  struct Edge {
    double lo, hi, t;
  };
  const auto edge_on = [](const std::vector<double>& axis, double x, bool logarithmic) -> std::optional<Edge> {
    if (axis.empty() || (x < axis.front() && !same_value(x, axis.front())) ||
        (x > axis.back() && !same_value(x, axis.back())))
      return std::nullopt;
    for (double v : axis)
      if (same_value(v, x)) return Edge{v, v, 0.0};
    const auto hi = static_cast<std::size_t>(std::upper_bound(axis.begin(), axis.end(), x) - axis.begin());
    const double a = axis[hi - 1], b = axis[hi];
    const auto f = [&](double v) { return logarithmic ? std::log10(v) : v; };
    return Edge{a, b, (f(x) - f(a)) / (f(b) - f(a))};
  };
  // The table need not be a rectangle: the cell is bracketed along one axis over every value, then along
  // the other over the values whose two corners exist (Kn0 first, then lambda0 first).
  const auto cell_with = [&](bool kn_first) -> std::optional<std::pair<Edge, Edge>> {
    const auto first = kn_first ? edge_on(all_kn, kn0, true) : edge_on(all_lambda, lambda0, false);
    if (!first) return std::nullopt;
    const auto both = [&](const TablePoint& p) {
      const double other = kn_first ? p.lambda0 : p.kn0;
      return kn_first ? find(other, first->lo) && find(other, first->hi) : find(first->lo, other) && find(first->hi, other);
    };
    const auto second = kn_first ? edge_on(axis_of(lambda_of, both), lambda0, false) : edge_on(axis_of(kn_of, both), kn0, true);
    if (!second) return std::nullopt;
    return kn_first ? std::pair{*second, *first} : std::pair{*first, *second};
  };
  auto cell = cell_with(true);
  if (!cell) cell = cell_with(false);
  if (!cell) {
    const Edge el = *edge_on(all_lambda, lambda0, false), ek = *edge_on(all_kn, kn0, true);
    std::vector<std::string> corners;
    for (double l : {el.lo, el.hi})
      for (double k : {ek.lo, ek.hi}) {
        std::string corner = "(";
        corner.append(format_number(l)).append(", ").append(format_number(k)).append(")");
        if (!find(l, k) && std::ranges::find(corners, corner) == corners.end()) corners.push_back(std::move(corner));
      }
    std::string missing;
    for (const auto& c : corners) missing.append(missing.empty() ? "" : " and ").append(c);
    throw InputError("(lambda0, kn0) = (" + format("%.4g", lambda0) + ", " + format("%.3g", kn0) + ") lies in no complete cell of the " +
                     name() + ": it has no point at (lambda0, Kn0) = " + missing);
  }
  const auto [el, ek] = *cell;
  // The axes of the cell's lines: lambda0 values holding both Kn0 corners, Kn0 values holding both lambda0 ones.
  const std::vector<double> lambda_axis =
      axis_of(lambda_of, [&](const TablePoint& p) { return find(p.lambda0, ek.lo) && find(p.lambda0, ek.hi); });
  const std::vector<double> kn_axis = axis_of(kn_of, [&](const TablePoint& p) { return find(el.lo, p.kn0) && find(el.hi, p.kn0); });
  const auto index_in = [](const std::vector<double>& axis, double v) {
    return static_cast<std::size_t>(std::ranges::find_if(axis, [&](double a) { return same_value(a, v); }) - axis.begin());
  };
  const Bracket bx{index_in(lambda_axis, el.lo), index_in(lambda_axis, el.hi), el.t};
  const Bracket by{index_in(kn_axis, ek.lo), index_in(kn_axis, ek.hi), ek.t};
  std::vector<double> log_kn(kn_axis.size());
  std::ranges::transform(kn_axis, log_kn.begin(), [](double k) { return std::log10(k); });
  const double y = std::log10(kn0);
  const auto at = [&](std::size_t i, std::size_t j) -> const TablePoint& { return *find(lambda_axis[i], kn_axis[j]); };
  const auto log_phi = [&](std::size_t i, std::size_t j) {
    const TablePoint& p = at(i, j);
    if (!(p.phi > 0))
      throw InputError(name() + ": the point lambda0 = " + format_number(p.lambda0) + ", kn0 = " +
                       format_number(p.kn0) + " has Phi/Phi00 = " + format_number(p.phi) +
                       " (no escapes: ln Phi cannot be interpolated; rerun it longer)");
    return std::log(p.phi);
  };

  Interpolation r;
  const std::size_t xs[] = {bx.lo, bx.hi}, ys[] = {by.lo, by.hi};
  const double wx[] = {1 - bx.t, bx.t}, wy[] = {1 - by.t, by.t};
  double f = 0, var = 0, fj = 0, fe = 0;
  bool jeans_ok = true, energy_ok = true;
  // Below the isentropic limit (10/3) T*/T0 the outflow can be supersonic, and then R1 needs no exobase below it
  // (zero gravity: R1 = 5 and 10 agree).
  const double subsonic_above = analytic::isentropic_lambda0_max(RegimeCriteria{}.sonic_temperature);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      if ((a == 1 && bx.lo == bx.hi) || (b == 1 && by.lo == by.hi)) continue;
      const double w = (bx.lo == bx.hi ? 1.0 : wx[a]) * (by.lo == by.hi ? 1.0 : wy[b]);
      const TablePoint& p = at(xs[a], ys[b]);
      f += w * log_phi(xs[a], ys[b]);
      var += w * w * (p.phi_err / p.phi) * (p.phi_err / p.phi);
      jeans_ok = jeans_ok && p.phi_jeans > 0;
      if (jeans_ok) fj += w * std::log(p.phi_jeans);
      energy_ok = energy_ok && p.energy > 0;
      if (energy_ok) fe += w * std::log(p.energy);
      r.steady = r.steady && p.steady;
      r.exobase_beyond_r1 = r.exobase_beyond_r1 || (p.lambda0 > subsonic_above && !(p.r_exo > 0));
    }
  r.phi = std::exp(f);
  r.phi_jeans = jeans_ok ? std::exp(fj) : nan;
  r.energy = energy_ok ? std::exp(fe) : nan;
  r.stat_err = r.phi * std::sqrt(var);

  // Curvature along each axis of ln Phi, taken on the other axis's interpolated line.
  const auto along_lambda = [&](std::size_t i) {
    return by.lo == by.hi ? log_phi(i, by.lo) : (1 - by.t) * log_phi(i, by.lo) + by.t * log_phi(i, by.hi);
  };
  const auto along_kn = [&](std::size_t j) {
    return bx.lo == bx.hi ? log_phi(bx.lo, j) : (1 - bx.t) * log_phi(bx.lo, j) + bx.t * log_phi(bx.hi, j);
  };
  r.interp_err_lambda0 = r.phi * curvature_error(lambda_axis, bx, lambda0, along_lambda);
  r.interp_err_kn0 = r.phi * curvature_error(log_kn, by, y, along_kn);
  double total = r.stat_err * r.stat_err;
  for (double e : {r.interp_err_lambda0, r.interp_err_kn0})
    if (std::isfinite(e)) total += e * e;
  r.err = std::sqrt(total);
  return r;
}

std::vector<std::string> add_runs(EscapeTable& table, std::span<const std::string> run_dirs,
                                  const std::string& table_dir) {
  // New runs grouped by grid point, each with the sources its row already lists.
  struct Touched {
    double lambda0, kn0;
    std::vector<std::string> sources;
    std::size_t inherited = 0;  // the first sources, those the row already listed
    int added = 0;
  };
  std::vector<Touched> touched;
  for (const auto& dir : run_dirs) {
    const std::string source = stored_source(dir, table_dir);
    const TablePoint p = point_from_run(read_run_json(dir), dir);
    auto it = std::ranges::find_if(touched, [&](const Touched& t) {
      return same_value(t.lambda0, p.lambda0) && same_value(t.kn0, p.kn0);
    });
    if (it == touched.end()) {
      touched.push_back({p.lambda0, p.kn0, {}, 0, 0});
      it = std::prev(touched.end());
      if (const TablePoint* old = table.find(p.lambda0, p.kn0)) {
        it->sources = old->sources;
        it->inherited = old->sources.size();
      }
    }
    if (std::ranges::find(it->sources, source) == it->sources.end()) {
      it->sources.push_back(source);
      ++it->added;
    }
  }
  std::vector<std::string> lines;
  for (const auto& t : touched) {
    std::vector<TablePoint> runs;
    std::vector<nlohmann::json> trajectories;  // of runs
    std::vector<std::size_t> listed;           // each kept run's index in t.sources
    std::string dropped;
    const auto dir_of = [&](const std::string& s) { return fs::path(s).is_absolute() ? fs::path(s) : fs::path(table_dir) / s; };
    const auto r1_of = [](const nlohmann::json& run) { return run.at("config").at("r1").get<double>(); };
    // A row estimates the escape rate of one domain, its largest R1: where the gas is still collisional at R1
    // a smaller domain reads low (paper.md, "R1 check"), so runs with a smaller R1 leave the row.
    std::vector<nlohmann::json> run_files;  // of t.sources, read once
    double r1 = 0;
    for (const auto& s : t.sources) {
      run_files.push_back(read_run_json(dir_of(s)));
      r1 = std::max(r1, r1_of(run_files.back()));
    }
    for (std::size_t k = 0; k < t.sources.size(); ++k) {
      const std::string& s = t.sources[k];
      const fs::path dir = dir_of(s);
      const nlohmann::json& run = run_files[k];
      // A run the row held before its bias became known leaves it when the row is next touched.
      if (k < t.inherited && !known_bias_of_run(run).empty()) {
        dropped += " (dropped " + s + ": known bias)";
        continue;
      }
      if (r1_of(run) < r1) {
        dropped += " (" + std::string(k < t.inherited ? "dropped " : "left out ") + s + ": R1 = " +
                   format("%g", r1_of(run)) + " below the row's " + format("%g", r1) + ")";
        continue;
      }
      TablePoint p = point_from_run(run, dir.string());
      p.sources = {s};
      nlohmann::json trajectory = trajectory_of_run(run);
      const auto twin = std::ranges::find(trajectories, trajectory);
      if (twin == trajectories.end()) {
        runs.push_back(std::move(p));
        trajectories.push_back(std::move(trajectory));
        listed.push_back(k);
        continue;
      }
      const auto j = static_cast<std::size_t>(twin - trajectories.begin());
      if (listed[j] >= t.inherited)
        throw InputError(s + " repeats the trajectory of " + t.sources[listed[j]] +
                         " (same seed and numerics): not an independent run; give one of them another --seed");
      // Of a twin pair the more precisely sampled run stays (the later one where they are equal: a rerun by a
      // newer engine); both would count one history twice.
      if (p.phi_err <= runs[j].phi_err) {
        dropped += " (replaced " + t.sources[listed[j]] + ": same seed and numerics as " + s + ")";
        runs[j] = std::move(p);
        listed[j] = k;
      } else {
        dropped += " (left out " + s + ": same seed and numerics as " + t.sources[listed[j]] + ", sampled less)";
      }
    }
    const TablePoint c = combine(runs);
    table.insert(c);
    std::string line = "lambda0 = " + format("%g", t.lambda0) + ", Kn0 = " + format("%g", t.kn0) + ": Phi/Phi00 = " +
                       format("%.5g", c.phi) + " +- " + format("%.2g", c.phi_err);
    line += runs.size() > 1 ? " (" + std::to_string(runs.size()) + " runs combined by inverse-variance weighting)"
                            : "";
    if (t.added == 0) line += " (already in the table: re-read)";
    line += dropped;
    if (!c.steady) line += " [NOT steady]";
    lines.push_back(line);
  }
  return lines;
}

std::optional<nlohmann::json> reusable_run(const std::string& dir, dsmc::RunConfig config) {
  const fs::path path = fs::path(dir) / "run.json";
  if (!fs::exists(path)) return std::nullopt;
  nlohmann::json run;
  try {
    run = read_run_json(dir);
  } catch (const InputError&) {
    return std::nullopt;  // a damaged or partial file is recomputed
  }
  config.resolve();
  nlohmann::json want = config.to_json();
  auto have = run.value("config", nlohmann::json::object());
  for (auto* j : {&want, &have}) {
    j->erase("threads");
    j->erase("max_time");
  }
  if (want != have) return std::nullopt;
  if (run.value("engine_digest", std::string()) != engine_digest) return std::nullopt;  // other engine code
  try {
    const double phi = optional_number(run, "phi_over_phi00"), err = optional_number(run, "phi_over_phi00_err");
    const bool reached = phi > 0 && err <= config.target_error * phi;
    const bool exhausted = optional_number(run, "batches") >= config.max_batches;
    if (!reached && !exhausted) return std::nullopt;  // stopped early (e.g. --max-time): computed again
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
  return run;
}

analytic::Exobase barometric_exobase(double lambda0, double kn0) {
  require_positive("lambda0", lambda0);
  require_positive("kn0", kn0);
  // Geometric samples, fine enough that the linear crossing search is accurate to ~1e-4 in r.
  constexpr int samples = 30000;
  constexpr double r_max = 1000;
  std::vector<double> r(samples), n(samples), T(samples, 1.0);
  for (int k = 0; k < samples; ++k) {
    r[static_cast<std::size_t>(k)] = std::pow(r_max, static_cast<double>(k) / (samples - 1));
    n[static_cast<std::size_t>(k)] = analytic::barometric_density(lambda0, r[static_cast<std::size_t>(k)]);
  }
  return analytic::find_exobase(r, n, T, lambda0, kn0);
}

JeansExtrapolation jeans_extrapolation(const EscapeTable& table, double lambda0, double kn0) {
  if (table.points.empty()) throw InputError("escape table: no points");
  JeansExtrapolation x;
  x.edge_lambda0 = table.lambda0_range().second;
  if (!(lambda0 > x.edge_lambda0))
    throw InputError("lambda0 = " + format("%.4g", lambda0) + " is inside the table (Jeans extrapolation is only "
                     "for lambda0 > " + format("%g", x.edge_lambda0) + ")");
  x.exobase = barometric_exobase(lambda0, kn0);
  if (!x.exobase.found)
    throw InputError("no Jeans extrapolation at lambda0 = " + format("%.4g", lambda0) + ", Kn0 = " +
                     format("%.3g", kn0) + ": the isothermal atmosphere has " + x.exobase.describe());
  x.phi = analytic::jeans_rate_over_phi00(x.exobase.r, x.exobase.n, x.exobase.T, lambda0);
  // The edge ratio is read on the edge row itself, at Kn0 clamped to that row's range. The uncertainty is the
  // largest departure from Jeans among the edge points it was read between (an interpolated ratio can pass
  // through 1 between points that are far from it).
  std::vector<const TablePoint*> row;
  for (const auto& p : table.points)
    if (same_value(p.lambda0, x.edge_lambda0)) row.push_back(&p);
  std::ranges::sort(row, {}, &TablePoint::kn0);
  x.edge_kn0 = std::clamp(kn0, row.front()->kn0, row.back()->kn0);
  const Interpolation edge = table.interpolate(x.edge_lambda0, x.edge_kn0);
  x.edge_ratio = edge.phi / edge.phi_jeans;
  const auto departure_of = [](const TablePoint* p) { return std::abs(p->phi / p->phi_jeans - 1); };
  const auto above = std::ranges::find_if(row, [&](const TablePoint* p) { return p->kn0 >= x.edge_kn0; });
  const auto below = std::ranges::find_if(row | std::views::reverse, [&](const TablePoint* p) { return p->kn0 <= x.edge_kn0; });
  // NaN first (no Jeans rate at the edge) stays NaN; a corner without one is passed over.
  const double departure = std::max({std::abs(x.edge_ratio - 1), departure_of(*above), departure_of(*below)});
  x.err = std::isfinite(departure) ? departure * x.phi : x.phi;
  x.warning = "lambda0 = " + format("%.4g", lambda0) + " is beyond the table (largest lambda0 " +
              format("%g", x.edge_lambda0) + "): Jeans EXTRAPOLATION, not a kinetic result: the Jeans rate at the "
              "exobase of an isothermal T0 atmosphere (" + x.exobase.describe() + "); " +
              (std::isfinite(x.edge_ratio)
                   ? "at the table's edge (Kn0 = " + format("%.3g", x.edge_kn0) + ") the kinetic rate was " +
                         format("%.3g", x.edge_ratio) + " x Jeans; its largest departure from Jeans there, " +
                         format("%.2g", departure) + ", is used as the relative uncertainty"
                   : "the table's edge has no Jeans rate, so the uncertainty is taken as 100%");
  return x;
}

}  // namespace kinescape::bodies
