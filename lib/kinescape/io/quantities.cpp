#include "kinescape/io/quantities.hpp"

#include "kinescape/analytic/collisionless.hpp"
#include "kinescape/analytic/isentropic.hpp"
#include "kinescape/error.hpp"
#include "kinescape/io/measurements.hpp"
#include "kinescape/io/table.hpp"
#include "kinescape/io/text.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace kinescape::io {

namespace {

namespace fs = std::filesystem;

/// What a measurement is asked: the claim's id (for messages) and its parameters.
struct Request {
  const std::string& id;
  const std::map<std::string, std::string>& parameters;

  const std::string& text(const std::string& name) const {
    const auto it = parameters.find(name);
    if (it == parameters.end()) throw InputError(id + ": parameter '" + name + "' is missing");
    return it->second;
  }
  double number(const std::string& name) const {
    const auto v = to_number(text(name));
    if (!v) throw InputError(id + ": parameter " + name + " = '" + text(name) + "' is not a number");
    return *v;
  }
  double number(const std::string& name, double fallback) const {
    return parameters.contains(name) ? number(name) : fallback;
  }
};

struct CaseData {
  std::string name;
  nlohmann::json run;
  Table profile;

  double number(const std::string& key) const {
    const auto it = run.find(key);
    if (it == run.end() || !it->is_number())
      throw InputError("run.json of case '" + name + "' has no number '" + key + "'");
    return it->get<double>();
  }
  /// <key>_err when run.json has it, else 0.
  double error_of(const std::string& key) const {
    const auto it = run.find(key + "_err");
    return it != run.end() && it->is_number() ? it->get<double>() : 0.0;
  }
  /// A profile column; Tperp_over_Tpar is derived.
  std::vector<double> column(const std::string& name) const {
    if (name == "Tperp_over_Tpar") {
      const auto a = profile.column("Tperp_T0"), b = profile.column("Tpar_T0");
      std::vector<double> out(a.size());
      for (std::size_t i = 0; i < a.size(); ++i) out[i] = a[i] / b[i];
      return out;
    }
    const auto c = profile.column(name);
    return {c.begin(), c.end()};
  }
  std::vector<double> radii() const { return column("r_R0"); }
};

CaseData load_case(const fs::path& dir) {
  const fs::path json_path = dir / "run.json";
  std::ifstream in(json_path);
  if (!in) throw MissingRun("no run output '" + json_path.string() + "' (run the case first)");
  nlohmann::json run;
  try {
    run = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError("'" + json_path.string() + "' is not JSON: " + e.what());
  }
  // A run that never became steady sampled nothing (or a drifting gas): no claim is judged on it.
  if (run.contains("steady") && run["steady"].is_boolean() && !run["steady"].get<bool>())
    throw InputError("case '" + dir.filename().string() + "' did not reach steady state (" +
                     run.value("steady_reason", std::string("run.json: steady = false")) + ")");
  return {dir.filename().string(), std::move(run), Table::read((dir / "profile.dat").string())};
}

CaseData other_case(const Request& q, const fs::path& run_dir) {
  return load_case(run_dir.parent_path() / q.text("other_case"));
}

double interpolate(std::span<const double> x, std::span<const double> y, double at) {
  const auto k = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  if (k == 0) return y.front();
  if (k >= x.size()) return y.back();
  return y[k - 1] + (y[k] - y[k - 1]) * (at - x[k - 1]) / (x[k] - x[k - 1]);
}

/// Fit of a profile column around r over +- half_width (default 5% of r).
LocalFit fit_column(const CaseData& c, const std::string& column, double r, double half_width) {
  const auto x = c.radii();
  if (!(r >= x.front() && r <= x.back()))
    throw InputError("r = " + format_number(r) + " is outside the sampled profile of case '" + c.name + "' [" +
                     format_number(x.front()) + ", " + format_number(x.back()) + "]");
  return local_quadratic_fit(x, c.column(column), r, half_width);
}

std::string describe_fit(const std::string& column, const LocalFit& f, const std::string& case_name) {
  return column + " = " + format("%.4g", f.value) + " +- " + format("%.2g", f.value_err) + " at r = " +
         format("%.4g", f.at) + " R0 in case '" + case_name + "' (quadratic fit over +- " +
         format("%.3g", f.half_width) + " R0, " + std::to_string(f.points) + " cells)";
}

double ratio_error(double a, double a_err, double b, double b_err) {
  return std::abs(a / b) * std::hypot(a_err / a, b_err / b);
}

SonicPoint sonic_point(const CaseData& c, double half_width) {
  try {
    return find_sonic_point(c.radii(), c.column("Ma"), c.column("T_T0"), c.column("n_n0"), half_width);
  } catch (const InputError& e) {
    throw InputError("case '" + c.name + "': " + e.what());
  }
}

std::string describe_sonic(const SonicPoint& s, const std::string& case_name) {
  return "sonic point of case '" + case_name + "': r* = " + format("%.5g", s.r) + " +- " + format("%.2g", s.r_err) +
         " R0, T* = " + format("%.4g", s.T) + " +- " + format("%.2g", s.T_err) + " T0, n* = " + format("%.4g", s.n) +
         " +- " + format("%.2g", s.n_err) + " n0";
}

// ---- the quantities -------------------------------------------------------------------------------------

Measured heat_flux_ratio_fourier_over_dsmc(const Request& q, const fs::path& run_dir) {
  const CaseData c = load_case(run_dir);
  const double lambda0 = c.number("lambda0"), kn0 = c.number("kn0");
  if (!c.run.contains("r_exo") || !c.run["r_exo"].is_number())
    throw InputError("case '" + c.name + "' has no exobase inside its domain");
  const double r_exo = c.run["r_exo"].get<double>();
  const double heights = q.number("scale_heights_from_exobase");
  const double window = q.number("window_scale_heights", 0.5);
  require_positive(q.id + ": window_scale_heights", window);
  const auto r = c.profile.column("r_R0"), T = c.profile.column("T_T0"), heat = c.profile.column("q_q0");
  const double at = radius_at_scale_heights(r, T, lambda0, r_exo, heights);
  const double half_width = window * interpolate(r, T, at) * at * at / lambda0;
  const HeatFluxComparison h = compare_with_fourier(r, T, heat, kn0, at, half_width);
  Measured m{h.ratio, h.ratio_err, "", at};
  m.detail = "r = " + format("%.4g", at) + " R0 (" + format("%+g", heights) + " H from r_exo = " +
             format("%.4g", r_exo) + " R0), fit over +- " + format("%.3g", h.half_width) + " R0 (" +
             std::to_string(h.points) + " cells): q_Fourier = " + format("%.4g", h.q_fourier) + " +- " +
             format("%.2g", h.q_fourier_err) + ", q_DSMC = " + format("%.4g", h.q) + " +- " +
             format("%.2g", h.q_err) + " q0, T = " + format("%.4g", h.T) + " T0";
  return m;
}

Measured heat_flux_over_collisionless(const Request& q, const fs::path& run_dir) {
  const CaseData c = load_case(run_dir);
  const double at = q.number("r");
  require_at_least(q.id + ": r", at, 1.0);
  const double half_width = q.number("half_width");
  require_positive(q.id + ": half_width", half_width);
  const LocalFit f = fit_column(c, "q_q0", at, half_width);
  const double exact = analytic::collisionless_state(c.number("lambda0"), at).q;
  return {f.value / exact, f.value_err / std::abs(exact),
          describe_fit("q_q0", f, c.name) + ", collisionless q = " + format("%.4g", exact) + " q0", at};
}

Measured run_value(const Request& q, const fs::path& run_dir) {
  const CaseData c = load_case(run_dir);
  const std::string& key = q.text("key");
  return {c.number(key), c.error_of(key), "run.json '" + key + "' of case '" + c.name + "'", 0};
}

Measured run_value_ratio(const Request& q, const fs::path& run_dir) {
  const CaseData c = load_case(run_dir);
  const CaseData d = q.parameters.contains("other_case") ? other_case(q, run_dir) : c;
  const std::string& key = q.text("key");
  const std::string other_key = q.parameters.contains("other_key") ? q.text("other_key") : key;
  const double a = c.number(key), b = d.number(other_key);
  if (b == 0) throw InputError(q.id + ": '" + other_key + "' of case '" + d.name + "' is 0");
  return {a / b, ratio_error(a, c.error_of(key), b, d.error_of(other_key)),
          key + " of case '" + c.name + "' = " + format("%.4g", a) + " +- " + format("%.2g", c.error_of(key)) + " over " +
              other_key + " of case '" + d.name + "' = " + format("%.4g", b) + " +- " + format("%.2g", d.error_of(other_key)),
          0};
}

Measured phi_over_collisionless(const Request&, const fs::path& run_dir) {
  const CaseData c = load_case(run_dir);
  const double lambda0 = c.number("lambda0");
  const double free = (1 + lambda0) * std::exp(-lambda0);
  const double phi = c.number("phi_over_phi00"), err = c.error_of("phi_over_phi00");
  return {phi / free, err / free,
          "Phi/Phi00 = " + format("%.4g", phi) + " +- " + format("%.2g", err) + " of case '" + c.name +
              "' over the collisionless (1 + lambda0) exp(-lambda0) = " + format("%.4g", free),
          0};
}

Measured profile_value(const Request& q, const fs::path& run_dir) {
  const CaseData c = load_case(run_dir);
  const std::string& column = q.text("column");
  const double at = q.number("r");
  const LocalFit f = fit_column(c, column, at, q.number("half_width", 0.05 * at));
  return {f.value, f.value_err, describe_fit(column, f, c.name), at};
}

Measured profile_ratio_between_cases(const Request& q, const fs::path& run_dir) {
  const CaseData c = load_case(run_dir), d = other_case(q, run_dir);
  const std::string& column = q.text("column");
  const double at = q.number("r"), half_width = q.number("half_width", 0.05 * at);
  const LocalFit a = fit_column(c, column, at, half_width), b = fit_column(d, column, at, half_width);
  return {a.value / b.value, ratio_error(a.value, a.value_err, b.value, b.value_err),
          describe_fit(column, a, c.name) + " over " + describe_fit(column, b, d.name), at};
}

Measured max_in_range(const Request& q, const fs::path& run_dir) {
  const CaseData c = load_case(run_dir);
  const std::string& column = q.text("column");
  const double lo = q.number("r_min"), hi = q.number("r_max");
  const auto r = c.radii(), y = c.column(column);
  std::size_t best = r.size();
  for (std::size_t i = 0; i < r.size(); ++i)
    if (r[i] >= lo && r[i] <= hi && std::isfinite(y[i]) && (best == r.size() || y[i] > y[best])) best = i;
  if (best == r.size())
    throw InputError(q.id + ": no cell of case '" + c.name + "' in [" + format_number(lo) + ", " + format_number(hi) + "]");
  // The fitted value at the highest cell, so a single noisy cell does not set the maximum.
  const LocalFit f = local_quadratic_fit(r, y, r[best], q.number("half_width", 0.05 * r[best]));
  return {f.value, f.value_err, "largest " + column + " in [" + format("%g", lo) + ", " + format("%g", hi) + "] R0: " +
                                    describe_fit(column, f, c.name), r[best]};
}

Measured sonic_state(const Request& q, const fs::path& run_dir) {
  const CaseData c = load_case(run_dir);
  const SonicPoint s = sonic_point(c, q.number("half_width", 0.01));
  const std::string& of = q.text("of");
  const std::string detail = describe_sonic(s, c.name);
  if (of == "T") return {s.T, s.T_err, detail, s.r};
  if (of == "r") return {s.r, s.r_err, detail, s.r};
  if (of == "n") return {s.n, s.n_err, detail, s.r};
  throw InputError(q.id + ": of = '" + of + "' is unknown (accepted: T, r, n)");
}

Measured isentropic_lambda0_max(const Request& q, const fs::path& run_dir) {
  // Bernoulli constant (5/4) T* + u*^2/2 - lambda0/(2 r*) = 0 with u*^2 = (5/6) T*: lambda0 = (10/3) T* r*.
  const CaseData c = load_case(run_dir);
  const SonicPoint s = sonic_point(c, q.number("half_width", 0.01));
  const double value = analytic::isentropic_lambda0_max(s.T) * s.r;
  return {value, value * std::hypot(s.T_err / s.T, s.r_err / s.r),
          "(10/3) T* r* from the " + describe_sonic(s, c.name), s.r};
}

Measured isentropic_ratio(const Request& q, const fs::path& run_dir) {
  const CaseData c = load_case(run_dir);
  const double lambda0 = c.number("lambda0");
  const SonicPoint s = sonic_point(c, q.number("sonic_half_width", 0.01));
  const std::string& column = q.text("column");
  const double at = q.number("r");
  const LocalFit f = fit_column(c, column, at, q.number("half_width", 0.05 * at));
  const auto predicted = [&](double r_star, double n_star, double T_star) {
    const analytic::FlowState state = analytic::IsentropicOutflow({r_star, n_star, T_star}, lambda0).at(at);
    if (column == "n_n0") return state.n;
    if (column == "T_T0") return state.T;
    if (column == "u_C0") return state.u;
    if (column == "Ma") return state.mach;
    throw InputError(q.id + ": column '" + column + "' has no isentropic counterpart (accepted: n_n0, T_T0, u_C0, Ma)");
  };
  double iso = 0, iso_err = 0;
  try {
    iso = predicted(s.r, s.n, s.T);
    // The sonic state's errors, one at a time (they come from the same few cells: added in quadrature).
    iso_err = std::hypot(std::hypot(predicted(s.r + s.r_err, s.n, s.T) - iso, predicted(s.r, s.n + s.n_err, s.T) - iso),
                         predicted(s.r, s.n, s.T + s.T_err) - iso);
  } catch (const analytic::NoSupersonicSolution& e) {
    throw InputError(q.id + ": the isentropic flow from the sampled sonic state does not reach r = " +
                     format_number(at) + " (" + e.what() + ")");
  }
  return {f.value / iso, ratio_error(f.value, f.value_err, iso, iso_err),
          describe_fit(column, f, c.name) + " over the isentropic " + format("%.4g", iso) + " +- " +
              format("%.2g", iso_err) + " from the " + describe_sonic(s, c.name),
          at};
}

Measured vdf_peak(const Request& q, const fs::path& run_dir) {
  // Most probable v_par: vertex of a quadratic fitted around the highest bin of the histogram, over +- one local
  // thermal width sqrt(kT_par/m) = sqrt(T_par/2) C0 unless half_width says otherwise: a fixed width in C0 would be a
  // narrow, noise-led window where the gas is hot (lambda0 = 10 at r = 10: +- 0.3 C0 was 0.56 widths, and four seeds
  // put the vertex from -0.29 to +0.24 C0 on a flat top) and a wide, skewed one where the flow is cold.
  const CaseData c = load_case(run_dir);
  const double at = q.number("r");
  const fs::path file = run_dir / ("vdf_r" + format("%g", at) + ".dat");
  if (!fs::exists(file)) throw InputError(q.id + ": case '" + c.name + "' has no histogram " + file.string());
  const Table vdf = Table::read(file.string());
  const auto v = vdf.column("v_C0"), f = vdf.column("f");
  const auto top = static_cast<std::size_t>(std::max_element(f.begin(), f.end()) - f.begin());
  const double width = q.parameters.contains("half_width")
                           ? q.number("half_width")
                           : std::sqrt(std::max(0.0, fit_column(c, "Tpar_T0", at, 0.05 * at).value) / 2);
  const LocalFit fit = local_quadratic_fit(v, f, v[top], width);
  if (!(fit.curvature < 0)) throw InputError(q.id + ": the histogram of case '" + c.name + "' has no rounded peak");
  const double peak = v[top] - fit.slope / (2 * fit.curvature), peak_err = fit.slope_err / (2 * std::abs(fit.curvature));
  std::string detail = "most probable v_par = " + format("%.4g", peak) + " +- " + format("%.2g", peak_err) +
                       " C0 at r = " + format("%g", at) + " R0 in case '" + c.name + "' (quadratic over +- " +
                       format("%g", width) + " C0 around the highest bin)";
  if (q.parameters.contains("relative_to") && q.text("relative_to") == "u") {
    const LocalFit u = fit_column(c, "u_C0", at, 0.05 * at);
    return {peak / u.value, ratio_error(peak, peak_err, u.value, u.value_err), detail + " over " + describe_fit("u_C0", u, c.name), at};
  }
  if (q.parameters.contains("relative_to")) throw InputError(q.id + ": relative_to = '" + q.text("relative_to") + "' (accepted: u)");
  return {peak, peak_err, detail, at};
}

using MeasureFn = Measured (*)(const Request&, const fs::path&);

struct Quantity {
  QuantityInfo info;
  MeasureFn fn;
};

const std::vector<Quantity>& table() {
  static const std::vector<Quantity> list{
      {{"heat_flux_ratio_fourier_over_dsmc",
        {"case", "scale_heights_from_exobase"},
        {"window_scale_heights"},
        "Fourier -kappa(T) dT/dr over the DSMC q at the radius `scale_heights_from_exobase` local scale heights "
        "from run.json's r_exo; T, dT/dr and q from quadratic fits over +- window_scale_heights (0.5) H"},
       heat_flux_ratio_fourier_over_dsmc},
      {{"heat_flux_over_collisionless",
        {"case", "r", "half_width"},
        {},
        "DSMC q (quadratic fit over r +- half_width) over the analytic collisionless q at r"},
       heat_flux_over_collisionless},
      {{"run_value", {"case", "key"}, {}, "a number of run.json; its error from <key>_err when present"}, run_value},
      {{"run_value_ratio",
        {"case", "key"},
        {"other_key", "other_case"},
        "run.json's key over other_key (default: key) of other_case (default: the same case), errors propagated"},
       run_value_ratio},
      {{"phi_over_collisionless", {"case"}, {}, "Phi/Phi00 over the free-molecular (1 + lambda0) exp(-lambda0)"},
       phi_over_collisionless},
      {{"profile_value",
        {"case", "column", "r"},
        {"half_width"},
        "a profile.dat column (or Tperp_over_Tpar) from a quadratic fit over r +- half_width (5% of r)"},
       profile_value},
      {{"profile_ratio_between_cases",
        {"case", "other_case", "column", "r"},
        {"half_width"},
        "a fitted profile column at r in case over the same in other_case"},
       profile_ratio_between_cases},
      {{"max_in_range",
        {"case", "column", "r_min", "r_max"},
        {"half_width"},
        "the fitted column at the cell of its largest value in [r_min, r_max]"},
       max_in_range},
      {{"sonic_state",
        {"case", "of"},
        {"half_width"},
        "T, r or n at the first radius where the fitted Ma reaches 1 (fits over +- half_width, 0.01 R0)"},
       sonic_state},
      {{"isentropic_lambda0_max",
        {"case"},
        {"half_width"},
        "largest lambda0 whose isentropic outflow from the sampled sonic state reaches infinity, (10/3) T* r*"},
       isentropic_lambda0_max},
      {{"isentropic_ratio",
        {"case", "column", "r"},
        {"half_width", "sonic_half_width"},
        "a fitted profile column at r over Eq. 1's isentropic flow from the sampled sonic state"},
       isentropic_ratio},
      {{"vdf_peak",
        {"case", "r"},
        {"half_width", "relative_to"},
        "most probable v_par (C0) of vdf_r<r>.dat (quadratic over +- half_width, default the local thermal width "
        "sqrt(T_par / 2) C0 of the profile at r); relative_to = u divides by the bulk speed there"},
       vdf_peak},
  };
  return list;
}

}  // namespace

const std::vector<QuantityInfo>& quantities() {
  static const std::vector<QuantityInfo> infos = [] {
    std::vector<QuantityInfo> out;
    for (const auto& q : table()) out.push_back(q.info);
    return out;
  }();
  return infos;
}

Measured measure_run(const std::string& id, const std::string& quantity,
                     const std::map<std::string, std::string>& parameters, const fs::path& run_dir) {
  for (const auto& q : table())
    if (q.info.name == quantity) return q.fn(Request{id, parameters}, run_dir);
  throw InputError(id + ": quantity '" + quantity + "' is unknown");
}

}  // namespace kinescape::io
