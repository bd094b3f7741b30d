#include "kinescape/bodies/catalogue.hpp"

#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"
#include "kinescape/species.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <optional>

namespace kinescape::bodies {

namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

/// G M is given in SI: no unit suffix (km^3 s^-2 is not a unit parse_quantity knows).
double parse_gm(std::string_view text) {
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size())
    throw InputError("cannot read '" + std::string(text) + "' as G M (accepted: a number in m^3 s^-2)");
  return value;
}

constexpr const char* accepted_keys =
    "gm or mass, radius, r0, t0, n0, species, source_<each of them>, note";

/// Collects one section's lines, then checks that the case is complete.
class SectionReader {
 public:
  SectionReader(std::string name, std::string where) : where_(std::move(where)) { body_.name = std::move(name); }

  void set(const std::string& key, std::string_view value, const std::string& line_where) {
    if (seen_.count(key)) throw InputError(line_where + ": key '" + key + "' given twice in [" + body_.name + "]");
    seen_[key] = std::string(value);
    if (key == "gm") {
      body_.gm = parse_gm(value);
    } else if (key == "mass") {
      body_.gm = constants::gravitational * parse_quantity(value, "mass");
    } else if (key == "radius") {
      body_.radius = parse_quantity(value, "length");
    } else if (key == "r0") {
      body_.r0 = parse_quantity(value, "length");
    } else if (key == "t0") {
      body_.t0 = parse_quantity(value, "temperature");
    } else if (key == "n0") {
      body_.n0 = parse_quantity(value, "density");
    } else if (key == "species") {
      body_.species = std::string(value);
    } else if (key == "note") {
      body_.note = std::string(value);
    } else if (key.starts_with("source_")) {
      // The mass's source is filed under gm: both name the same number.
      const std::string field = key == "source_mass" ? "gm" : key.substr(7);
      if (std::ranges::find_if(body_fields, [&](const char* f) { return field == f; }) == std::end(body_fields))
        throw InputError(line_where + ": unknown key '" + key + "' in [" + body_.name + "] (accepted: " +
                         accepted_keys + ")");
      body_.sources[field] = std::string(value);
    } else {
      throw InputError(line_where + ": unknown key '" + key + "' in [" + body_.name + "] (accepted: " +
                       accepted_keys + ")");
    }
  }

  BodyCase finish() const {
    const std::string where = where_ + " [" + body_.name + "]";
    if (seen_.count("gm") && seen_.count("mass")) throw InputError(where + ": give gm or mass, not both");
    for (const char* field : body_fields) {
      const bool given = std::string(field) == "gm" ? seen_.count("gm") || seen_.count("mass") : seen_.count(field);
      if (!given) throw InputError(where + ": missing " + field + " (every case needs " + accepted_keys + ")");
      const std::string key = std::string(field) == "gm" && seen_.count("mass") ? "mass" : field;
      if (!body_.sources.count(field))
        throw InputError(where + ": missing source_" + key + " (every number needs its source, or 'assumption: ...')");
    }
    try {
      validate(body_);
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
    return body_;
  }

 private:
  std::string where_;
  BodyCase body_;
  std::map<std::string, std::string> seen_;
};

}  // namespace

PhysicalCase BodyCase::physical() const {
  const Species& gas = find_species(species);
  return {gm, r0, t0, n0, gas.mass, vhs_cross_section(gas, t0)};
}

void validate(const BodyCase& body) {
  require_positive("gm", body.gm);
  require_positive("radius", body.radius);
  require_positive("r0", body.r0);
  require_positive("t0", body.t0);
  require_positive("n0", body.n0);
  if (body.r0 < body.radius)
    throw InputError("r0 = " + format_number(body.r0) + " m is below the body's radius " +
                     format_number(body.radius) + " m (accepted: r0 >= radius)");
  find_species(body.species);
}

bool is_assumption(std::string_view source) { return trim(source).starts_with("assumption"); }

std::vector<BodyCase> parse_catalogue(std::istream& in, const std::string& source) {
  std::vector<BodyCase> cases;
  std::optional<SectionReader> section;
  std::size_t line_number = 0;
  for (std::string raw; std::getline(in, raw);) {
    ++line_number;
    const std::string where = source + ":" + std::to_string(line_number);
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#' || line.front() == ';') continue;
    if (line.front() == '[') {
      if (line.back() != ']' || line.size() < 3) throw InputError(where + ": malformed section header '" + raw + "'");
      const std::string name(trim(line.substr(1, line.size() - 2)));
      if (section) cases.push_back(section->finish());
      if (std::ranges::any_of(cases, [&](const BodyCase& b) { return b.name == name; }))
        throw InputError(where + ": case [" + name + "] defined twice");
      section.emplace(name, source);
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string_view::npos) throw InputError(where + ": invalid line '" + std::string(line) + "' (expected key = value)");
    if (!section) throw InputError(where + ": '" + std::string(line) + "' before the first [name] section");
    const std::string key(trim(line.substr(0, eq)));
    const std::string_view value = trim(line.substr(eq + 1));
    if (value.empty()) throw InputError(where + ": key '" + key + "' has no value");
    try {
      section->set(key, value, where);
    } catch (const InputError& e) {
      const std::string what = e.what();
      throw InputError(what.starts_with(where) ? what : where + ": " + what);
    }
  }
  if (section) cases.push_back(section->finish());
  if (cases.empty()) throw InputError(source + ": no [name] sections");
  return cases;
}

std::vector<BodyCase> read_catalogue(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("catalogue '" + path + "' cannot be read");
  return parse_catalogue(in, path);
}

namespace {

std::string joined_names(const std::vector<const BodyCase*>& cases) {
  std::string names;
  for (const BodyCase* b : cases) names += (names.empty() ? "" : ", ") + b->name;
  return names;
}

}  // namespace

std::string body_names(const std::vector<BodyCase>& catalogue) {
  std::vector<const BodyCase*> cases;
  for (const auto& b : catalogue) cases.push_back(&b);
  return joined_names(cases);
}

const BodyCase& find_body(const std::vector<BodyCase>& catalogue, std::string_view name) {
  for (const auto& b : catalogue)
    if (b.name == name) return b;
  // A body's name alone ("titan") names its one case ("titan-n2"); with several cases the user picks.
  std::vector<const BodyCase*> cases;
  const std::string stem = std::string(name) + "-";
  if (!name.empty())
    for (const auto& b : catalogue)
      if (b.name.starts_with(stem)) cases.push_back(&b);
  if (cases.size() == 1) return *cases.front();
  if (cases.size() > 1)
    throw InputError("body '" + std::string(name) + "' has " + std::to_string(cases.size()) + " cases (" +
                     joined_names(cases) + "): give one");
  throw InputError("unknown body '" + std::string(name) + "' (accepted: " + body_names(catalogue) + ")");
}

}  // namespace kinescape::bodies
