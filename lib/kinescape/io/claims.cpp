#include "kinescape/io/claims.hpp"

#include "kinescape/analytic/collisionless.hpp"
#include "kinescape/error.hpp"
#include "kinescape/io/measurements.hpp"
#include "kinescape/io/table.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

namespace kinescape::io {

namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

std::optional<double> to_number(std::string_view text) {
  text = trim(text);
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

[[noreturn]] void bad_expectation(std::string_view text, const std::string& why) {
  throw InputError("expectation '" + std::string(text) + "' " + why +
                   " (accepted: > X, < X, in [A, B], not in [A, B], X +- T, X +- P%)");
}

double number_in(std::string_view whole, std::string_view part) {
  const auto v = to_number(part);
  if (!v) bad_expectation(whole, "has '" + std::string(trim(part)) + "' where a number belongs");
  return *v;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Expectation

Expectation Expectation::parse(std::string_view text) {
  Expectation e;
  const std::string_view s = trim(text);
  e.text_ = std::string(s);
  const auto interval = [&](std::string_view body) {
    body = trim(body);
    if (body.size() < 2 || body.front() != '[' || body.back() != ']') bad_expectation(s, "needs [A, B]");
    const auto comma = body.find(',');
    if (comma == std::string_view::npos) bad_expectation(s, "needs [A, B]");
    e.lo_ = number_in(s, body.substr(1, comma - 1));
    e.hi_ = number_in(s, body.substr(comma + 1, body.size() - comma - 2));
    if (!(e.lo_ < e.hi_)) bad_expectation(s, "has an empty interval");
  };
  if (s.starts_with('>')) {
    e.kind_ = Kind::greater;
    e.lo_ = number_in(s, s.substr(1));
  } else if (s.starts_with('<')) {
    e.kind_ = Kind::less;
    e.hi_ = number_in(s, s.substr(1));
  } else if (s.starts_with("not in")) {
    e.kind_ = Kind::outside;
    interval(s.substr(6));
  } else if (s.starts_with("in")) {
    e.kind_ = Kind::inside;
    interval(s.substr(2));
  } else if (const auto pm = s.find("+-"); pm != std::string_view::npos) {
    e.kind_ = Kind::inside;
    const double centre = number_in(s, s.substr(0, pm));
    std::string_view width_text = trim(s.substr(pm + 2));
    const bool percent = width_text.ends_with('%');
    if (percent) width_text.remove_suffix(1);
    double width = number_in(s, width_text);
    if (percent) width *= std::abs(centre) / 100;
    if (!(width > 0)) bad_expectation(s, "has a tolerance that is not positive");
    e.lo_ = centre - width;
    e.hi_ = centre + width;
  } else {
    bad_expectation(s, "is not understood");
  }
  return e;
}

bool Expectation::holds(double value, double err, double sigmas) const {
  const double low = value - sigmas * err, high = value + sigmas * err;
  switch (kind_) {
    case Kind::greater: return low > lo_;
    case Kind::less: return high < hi_;
    case Kind::inside: return low >= lo_ && high <= hi_;
    case Kind::outside: return high < lo_ || low > hi_;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------------------
// Quantities

namespace {

struct CaseData {
  nlohmann::json run;
  Table profile;
};

CaseData load_case(const std::filesystem::path& dir) {
  const std::filesystem::path json_path = dir / "run.json";
  std::ifstream in(json_path);
  if (!in) throw InputError("no run output '" + json_path.string() + "' (run the case first)");
  nlohmann::json run;
  try {
    run = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError("'" + json_path.string() + "' is not JSON: " + e.what());
  }
  return {std::move(run), Table::read((dir / "profile.dat").string())};
}

double run_number(const CaseData& c, const std::string& key, const Claim& claim) {
  const auto it = c.run.find(key);
  if (it == c.run.end() || !it->is_number())
    throw InputError("run.json of case '" + claim.parameters.at("case") + "' has no number '" + key + "'");
  return it->get<double>();
}

double parameter_number(const Claim& claim, const std::string& name, double fallback) {
  const auto it = claim.parameters.find(name);
  if (it == claim.parameters.end()) return fallback;
  const auto v = to_number(it->second);
  if (!v) throw InputError(claim.id + ": parameter " + name + " = '" + it->second + "' is not a number");
  return *v;
}

double interpolate(std::span<const double> x, std::span<const double> y, double at) {
  const auto k = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  if (k == 0) return y.front();
  if (k >= x.size()) return y.back();
  return y[k - 1] + (y[k] - y[k - 1]) * (at - x[k - 1]) / (x[k] - x[k - 1]);
}

Measured heat_flux_ratio_fourier_over_dsmc(const Claim& claim, const std::filesystem::path& run_dir) {
  const CaseData c = load_case(run_dir);
  const double lambda0 = run_number(c, "lambda0", claim), kn0 = run_number(c, "kn0", claim);
  if (!c.run.contains("r_exo") || !c.run["r_exo"].is_number())
    throw InputError("case '" + claim.parameters.at("case") + "' has no exobase inside its domain");
  const double r_exo = c.run["r_exo"].get<double>();
  const double heights = parameter_number(claim, "scale_heights_from_exobase", 0);
  const double window = parameter_number(claim, "window_scale_heights", 0.5);
  require_positive(claim.id + ": window_scale_heights", window);
  const auto r = c.profile.column("r_R0"), T = c.profile.column("T_T0"), q = c.profile.column("q_q0");
  const double at = radius_at_scale_heights(r, T, lambda0, r_exo, heights);
  const double half_width = window * interpolate(r, T, at) * at * at / lambda0;
  const HeatFluxComparison h = compare_with_fourier(r, T, q, kn0, at, half_width);
  Measured m{h.ratio, h.ratio_err, "", at};
  m.detail = "r = " + format("%.4g", at) + " R0 (" + format("%+g", heights) + " H from r_exo = " +
             format("%.4g", r_exo) + " R0), fit over +- " + format("%.3g", h.half_width) + " R0 (" +
             std::to_string(h.points) + " cells): q_Fourier = " + format("%.4g", h.q_fourier) + " +- " +
             format("%.2g", h.q_fourier_err) + ", q_DSMC = " + format("%.4g", h.q) + " +- " +
             format("%.2g", h.q_err) + " q0, T = " + format("%.4g", h.T) + " T0";
  return m;
}

Measured heat_flux_over_collisionless(const Claim& claim, const std::filesystem::path& run_dir) {
  const CaseData c = load_case(run_dir);
  const double lambda0 = run_number(c, "lambda0", claim);
  const double at = parameter_number(claim, "r", 0);
  require_at_least(claim.id + ": r", at, 1.0);
  const double half_width = parameter_number(claim, "half_width", 0);
  require_positive(claim.id + ": half_width", half_width);
  const LocalFit f = local_quadratic_fit(c.profile.column("r_R0"), c.profile.column("q_q0"), at, half_width);
  const double exact = analytic::collisionless_state(lambda0, at).q;
  return {f.value / exact, f.value_err / std::abs(exact),
          "q_DSMC = " + format("%.4g", f.value) + " +- " + format("%.2g", f.value_err) + " q0 (fit over " +
              std::to_string(f.points) + " cells), collisionless q = " + format("%.4g", exact) + " q0 at r = " +
              format("%g", at) + " R0",
          at};
}

Measured run_value(const Claim& claim, const std::filesystem::path& run_dir) {
  const CaseData c = load_case(run_dir);
  const std::string& key = claim.parameters.at("key");
  const double value = run_number(c, key, claim);
  const auto err = c.run.find(key + "_err");
  return {value, err != c.run.end() && err->is_number() ? err->get<double>() : 0.0,
          "run.json '" + key + "' of case '" + claim.parameters.at("case") + "'", 0};
}

using MeasureFn = Measured (*)(const Claim&, const std::filesystem::path&);

const std::map<std::string_view, MeasureFn>& measure_functions() {
  static const std::map<std::string_view, MeasureFn> fns{
      {"heat_flux_ratio_fourier_over_dsmc", heat_flux_ratio_fourier_over_dsmc},
      {"heat_flux_over_collisionless", heat_flux_over_collisionless},
      {"run_value", run_value},
  };
  return fns;
}

}  // namespace

const std::vector<QuantityInfo>& quantities() {
  static const std::vector<QuantityInfo> list{
      {"heat_flux_ratio_fourier_over_dsmc",
       {"case", "scale_heights_from_exobase"},
       {"window_scale_heights"},
       "Fourier -kappa(T) dT/dr over the DSMC q at the radius `scale_heights_from_exobase` local scale heights "
       "from run.json's r_exo; T, dT/dr and q from quadratic fits over +- window_scale_heights (0.5) H"},
      {"heat_flux_over_collisionless",
       {"case", "r", "half_width"},
       {},
       "DSMC q (quadratic fit over r +- half_width) over the analytic collisionless q at r"},
      {"run_value", {"case", "key"}, {}, "a number of run.json; its error from <key>_err when present"},
  };
  return list;
}

// ---------------------------------------------------------------------------------------------------------
// Claims files

namespace {

struct Entry {
  std::string value;
  std::size_t line;
};

struct Section {
  std::string id;
  std::size_t line;
  std::map<std::string, Entry> entries;
};

std::vector<Section> parse_ini(std::istream& in, const std::string& source) {
  std::vector<Section> sections;
  Entry* open = nullptr;  // the value an indented line continues
  std::size_t number = 0;
  for (std::string raw; std::getline(in, raw);) {
    ++number;
    const std::string where = source + ":" + std::to_string(number);
    const std::string_view line = trim(raw);
    if (line.empty()) {
      open = nullptr;
      continue;
    }
    if (line.front() == '#' || line.front() == ';') continue;
    if (open && (raw.front() == ' ' || raw.front() == '\t')) {
      open->value += " " + std::string(line);
      continue;
    }
    open = nullptr;
    if (line.front() == '[') {
      if (line.back() != ']') throw InputError(where + ": section header '" + std::string(line) + "' lacks ']'");
      const std::string id(trim(line.substr(1, line.size() - 2)));
      if (id.empty() || id.find_first_of(" \t") != std::string::npos)
        throw InputError(where + ": claim id '" + id + "' must be one word");
      for (const auto& s : sections)
        if (s.id == id)
          throw InputError(where + ": claim " + id + " is declared twice (first at line " + std::to_string(s.line) +
                           ")");
      sections.push_back({id, number, {}});
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string_view::npos)
      throw InputError(where + ": invalid line '" + std::string(line) + "' (accepted: key = value)");
    if (sections.empty()) throw InputError(where + ": '" + std::string(line) + "' comes before any [claim] section");
    const std::string key(trim(line.substr(0, eq)));
    auto& entries = sections.back().entries;
    if (entries.count(key))
      throw InputError(where + ": key '" + key + "' repeated in [" + sections.back().id + "]");
    open = &entries.emplace(key, Entry{std::string(trim(line.substr(eq + 1))), number}).first->second;
  }
  return sections;
}

const QuantityInfo* find_quantity(std::string_view name) {
  for (const auto& q : quantities())
    if (q.name == name) return &q;
  return nullptr;
}

std::string quantity_names() {
  std::string names;
  for (const auto& q : quantities()) names += (names.empty() ? "" : ", ") + std::string(q.name);
  return names;
}

bool is_profile(std::string_view p) {
  return std::find(fidelity_profiles.begin(), fidelity_profiles.end(), p) != fidelity_profiles.end();
}

Claim to_claim(const Section& s, const std::string& source) {
  Claim c;
  c.id = s.id;
  c.location = source + ":" + std::to_string(s.line);
  const auto at = [&](std::size_t line) { return source + ":" + std::to_string(line) + ": " + s.id + ": "; };
  const auto need = [&](const std::string& key) -> const Entry& {
    const auto it = s.entries.find(key);
    if (it == s.entries.end() || it->second.value.empty())
      throw InputError(c.location + ": claim " + s.id + " has no '" + key + "'");
    return it->second;
  };
  c.text = need("claim").value;
  c.rationale = need("rationale").value;
  c.quantity = need("quantity").value;
  const QuantityInfo* q = find_quantity(c.quantity);
  if (!q)
    throw InputError(at(need("quantity").line) + "quantity '" + c.quantity + "' is unknown (accepted: " +
                     quantity_names() + ")");
  std::optional<Expectation> fallback;
  for (const auto& [key, entry] : s.entries) {
    const auto dot = key.find('.');
    const std::string head = key.substr(0, dot), profile = dot == std::string::npos ? "" : key.substr(dot + 1);
    try {
      if (key == "claim" || key == "rationale" || key == "quantity") continue;
      if (key == "sigmas") {
        const auto v = to_number(entry.value);
        if (!v || *v < 0) throw InputError("sigmas = '" + entry.value + "' is out of range (accepted: a number >= 0)");
        c.sigmas = *v;
      } else if (key == "expect") {
        fallback = Expectation::parse(entry.value);
      } else if ((head == "expect" || head == "status") && !profile.empty()) {
        if (!is_profile(profile))
          throw InputError("profile '" + profile + "' in '" + key + "' is unknown (accepted: quick, standard, paper)");
        if (head == "expect") {
          c.expectations.emplace(profile, Expectation::parse(entry.value));
        } else if (entry.value == "checked") {
          c.status[profile] = {true, ""};
        } else if (entry.value.starts_with("not-checked:") && !trim(entry.value.substr(12)).empty()) {
          c.status[profile] = {false, std::string(trim(entry.value.substr(12)))};
        } else {
          throw InputError("status '" + entry.value + "' is not understood (accepted: checked, not-checked: <reason>)");
        }
      } else if (std::find(q->required.begin(), q->required.end(), key) != q->required.end() ||
                 std::find(q->optional.begin(), q->optional.end(), key) != q->optional.end()) {
        c.parameters[key] = entry.value;
      } else {
        std::string accepted = "claim, quantity, rationale, sigmas, expect[.<profile>], status.<profile>";
        for (const auto& p : q->required) accepted += ", " + std::string(p);
        for (const auto& p : q->optional) accepted += ", " + std::string(p);
        throw InputError("key '" + key + "' is unknown for quantity " + c.quantity + " (accepted: " + accepted + ")");
      }
    } catch (const InputError& e) {
      throw InputError(at(entry.line) + e.what());
    }
  }
  for (const auto& p : q->required)
    if (!c.parameters.count(std::string(p))) need(std::string(p));
  for (const auto& p : fidelity_profiles) {
    const std::string profile(p);
    if (!c.status.count(profile)) throw InputError(c.location + ": claim " + s.id + " has no 'status." + profile + "'");
    if (fallback) c.expectations.emplace(profile, *fallback);  // no effect where expect.<profile> is given
    if (c.status[profile].checked && !c.expectations.count(profile))
      throw InputError(c.location + ": claim " + s.id + " is checked at " + profile + " but has no 'expect' or 'expect." +
                       profile + "'");
  }
  return c;
}

}  // namespace

std::vector<Claim> parse_claims(std::istream& in, const std::string& source) {
  std::vector<Claim> claims;
  for (const auto& s : parse_ini(in, source)) claims.push_back(to_claim(s, source));
  if (claims.empty()) throw InputError(source + ": no claims");
  return claims;
}

std::vector<Claim> read_claims(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("claims file '" + path + "' cannot be read");
  return parse_claims(in, path);
}

// ---------------------------------------------------------------------------------------------------------
// Evaluation

Measured measure(const Claim& claim, const std::string& data_dir) {
  namespace fs = std::filesystem;
  const MeasureFn fn = measure_functions().at(claim.quantity);
  const std::string& name = claim.parameters.at("case");
  std::vector<Measured> runs;
  for (int k = 1; fs::exists(fs::path(data_dir) / (name + "." + std::to_string(k))); ++k)
    runs.push_back(fn(claim, fs::path(data_dir) / (name + "." + std::to_string(k))));
  if (runs.size() < 2) {
    Measured m = fn(claim, fs::path(data_dir) / (runs.empty() ? name : name + ".1"));
    m.detail += "; one run: error from that run alone";
    return m;
  }
  // Replicas: the values of one run are correlated across cells (a molecule crosses many between
  // collisions), which the single-run errors ignore; the scatter between independent runs does not.
  const auto count = static_cast<double>(runs.size());
  double mean = 0, single_err = 0;
  for (const auto& m : runs) {
    mean += m.value / count;
    single_err += m.err / count;
  }
  double scatter = 0;
  for (const auto& m : runs) scatter += (m.value - mean) * (m.value - mean) / (count - 1);
  const double replica_err = std::sqrt(scatter / count);
  double mean_r = 0;
  for (const auto& m : runs) mean_r += m.r / count;
  Measured m{mean, std::max(replica_err, single_err / std::sqrt(count)), "", mean_r};
  m.detail = "mean of " + std::to_string(runs.size()) + " independent runs (";
  for (std::size_t k = 0; k < runs.size(); ++k) m.detail += (k ? ", " : "") + format("%.4g", runs[k].value);
  m.detail += "); error: the larger of their scatter/sqrt(N) = " + format("%.2g", replica_err) +
              " and the mean single-run error/sqrt(N) = " + format("%.2g", single_err / std::sqrt(count)) +
              "; run 1: " + runs.front().detail;
  return m;
}

ClaimResult evaluate(const Claim& claim, const std::string& data_dir, std::string_view profile) {
  if (!is_profile(profile))
    throw InputError("profile '" + std::string(profile) + "' is unknown (accepted: quick, standard, paper)");
  ClaimResult r;
  r.id = claim.id;
  r.sigmas = claim.sigmas;
  const auto expectation = claim.expectations.find(std::string(profile));
  if (expectation != claim.expectations.end()) r.expected = expectation->second.text();
  const ProfileStatus& status = claim.status.at(std::string(profile));
  try {
    r.measured = measure(claim, data_dir);
  } catch (const InputError& e) {
    r.reason = e.what();
  }
  if (!status.checked) {
    r.verdict = Verdict::not_checked;
    r.reason = status.reason;
  } else if (r.measured) {
    r.verdict = expectation->second.holds(r.measured->value, r.measured->err, claim.sigmas) ? Verdict::pass
                                                                                            : Verdict::fail;
  }
  return r;
}

std::string format_result(const ClaimResult& result) {
  std::string line = result.id;
  line.resize(std::max<std::size_t>(line.size() + 2, 10), ' ');
  std::string value = result.measured ? format("%.4g", result.measured->value) + " +- " +
                                            format("%.2g", result.measured->err)
                                      : "-";
  value.resize(std::max<std::size_t>(value.size() + 2, 22), ' ');
  line += value;
  if (!result.expected.empty()) line += "expected " + result.expected + " (" + format("%g", result.sigmas) + " sigma)  ";
  switch (result.verdict) {
    case Verdict::pass: return line + "PASS";
    case Verdict::fail: return line + "FAIL" + (result.reason.empty() ? "" : " (" + result.reason + ")");
    case Verdict::not_checked: return line + "NOT-CHECKED (" + result.reason + ")";
  }
  return line;
}

}  // namespace kinescape::io
