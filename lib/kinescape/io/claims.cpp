#include "kinescape/io/claims.hpp"

#include "kinescape/error.hpp"
#include "kinescape/io/ini.hpp"
#include "kinescape/io/quantities.hpp"
#include "kinescape/io/replicas.hpp"
#include "kinescape/io/text.hpp"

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
// Claims files

namespace {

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

Claim to_claim(const IniSection& s, const std::string& source) {
  Claim c;
  c.id = s.id;
  c.location = source + ":" + std::to_string(s.line);
  if (c.id.find_first_of(" \t") != std::string::npos)
    throw InputError(c.location + ": claim id '" + c.id + "' must be one word");
  const auto at = [&](std::size_t line) { return source + ":" + std::to_string(line) + ": " + s.id + ": "; };
  const auto need = [&](const std::string& key) -> const IniEntry& {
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
        } else if (entry.value.starts_with("disagrees:") && !trim(entry.value.substr(10)).empty()) {
          c.status[profile] = {true, std::string(trim(entry.value.substr(10))), true};
        } else {
          throw InputError("status '" + entry.value +
                           "' is not understood (accepted: checked, not-checked: <reason>, disagrees: <evidence>)");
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
  for (const auto& s : parse_ini(in, source, "claim")) claims.push_back(to_claim(s, source));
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
  const auto fn = [&](const fs::path& dir) { return measure_run(claim.id, claim.quantity, claim.parameters, dir); };
  const std::string& name = claim.parameters.at("case");
  std::vector<Measured> runs;
  for (int k = 1; fs::exists(fs::path(data_dir) / (name + "." + std::to_string(k))); ++k)
    runs.push_back(fn(fs::path(data_dir) / (name + "." + std::to_string(k))));
  if (runs.size() < 2) {
    Measured m = fn(fs::path(data_dir) / (runs.empty() ? name : name + ".1"));
    m.detail += "; one run: error from that run alone";
    return m;
  }
  // Replicas: the values of one run are correlated across cells (a molecule crosses many between
  // collisions), which the single-run errors ignore; the scatter between independent runs does not.
  std::vector<double> values, errors;
  double mean_r = 0;
  for (const auto& m : runs) {
    values.push_back(m.value);
    errors.push_back(m.err);
    mean_r += m.r / static_cast<double>(runs.size());
  }
  const ReplicaMean ensemble = combine_replicas(values, errors);
  Measured m{ensemble.mean, ensemble.err, "", mean_r};
  m.detail = "mean of " + std::to_string(runs.size()) + " independent runs (";
  for (std::size_t k = 0; k < runs.size(); ++k) m.detail += (k ? ", " : "") + format("%.4g", runs[k].value);
  m.detail += "); error: the larger of their scatter/sqrt(N) = " + format("%.2g", ensemble.scatter_err) +
              " and the mean single-run error/sqrt(N) = " + format("%.2g", ensemble.single_err) +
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
  } catch (const MissingRun& e) {
    r.reason = e.what();
    r.verdict = Verdict::not_run;  // stays so where the claim is checked at this profile
  } catch (const InputError& e) {
    r.reason = e.what();
  }
  if (!status.checked) {
    r.verdict = Verdict::not_checked;
    r.reason = status.reason;
  } else if (r.measured) {
    const bool holds = expectation->second.holds(r.measured->value, r.measured->err, claim.sigmas);
    r.verdict = holds ? Verdict::pass : status.disagreement ? Verdict::disagrees : Verdict::fail;
    if (r.verdict == Verdict::disagrees) r.reason = status.reason;
    if (holds && status.disagreement) r.reason = "the documented disagreement did not show: " + status.reason;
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
    case Verdict::pass: return line + "PASS" + (result.reason.empty() ? "" : " (" + result.reason + ")");
    case Verdict::disagrees: return line + "DISAGREES (documented: " + result.reason + ")";
    case Verdict::fail: return line + "FAIL" + (result.reason.empty() ? "" : " (" + result.reason + ")");
    case Verdict::not_checked: return line + "NOT-CHECKED (" + result.reason + ")";
    case Verdict::not_run: return line + "NOT-RUN (" + result.reason + ")";
  }
  return line;
}

}  // namespace kinescape::io
