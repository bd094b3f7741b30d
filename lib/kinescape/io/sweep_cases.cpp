#include "kinescape/io/sweep_cases.hpp"

#include "kinescape/error.hpp"
#include "kinescape/io/ini.hpp"

#include <fstream>
#include <sstream>

namespace kinescape::io {

namespace {

/// The section's `key` (a sweep value's own `replicas.<value>`, else `replicas`), 1 when neither is set.
int replicas_of(const IniSection& s, const std::string& key, const std::string& source) {
  auto it = s.entries.find(key);
  if (it == s.entries.end()) it = s.entries.find("replicas");
  if (it == s.entries.end()) return 1;
  const std::string& v = it->second.value;
  if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos || v == "0" || v.size() > 6)
    throw InputError(source + ":" + std::to_string(it->second.line) + ": [" + s.id + "] " + it->first + " = '" + v +
                     "' (accepted: 1, 2, ...)");
  return std::stoi(v);
}

std::string entry(const IniSection& s, const std::string& key, const std::string& source) {
  const auto it = s.entries.find(key);
  if (it == s.entries.end() || it->second.value.empty())
    throw InputError(source + ":" + std::to_string(s.line) + ": [" + s.id + "] has no '" + key + "'");
  return it->second.value;
}

}  // namespace

std::vector<SweepCase> read_sweep_cases(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("profile '" + path + "' cannot be read");
  std::vector<SweepCase> cases;
  for (const auto& s : parse_ini(in, path, "section")) {
    std::istringstream words(s.id);
    std::string kind, name, extra;
    words >> kind >> name;
    if (name.empty() || (words >> extra))
      throw InputError(path + ":" + std::to_string(s.line) + ": section [" + s.id +
                       "] (accepted: [sweep NAME] or [case NAME])");
    if (kind == "case") {
      cases.push_back({name, entry(s, "run", path), replicas_of(s, "replicas", path)});
    } else if (kind == "sweep") {
      std::istringstream values(entry(s, "values", path));
      for (std::string v; values >> v;) {
        const auto specific = s.entries.find("run." + v);
        std::string args = specific != s.entries.end() ? specific->second.value : entry(s, "run", path);
        for (std::size_t at; (at = args.find("{}")) != std::string::npos;) args.replace(at, 2, v);
        cases.push_back({name + "@" + v, args, replicas_of(s, "replicas." + v, path)});
      }
    } else {
      throw InputError(path + ":" + std::to_string(s.line) + ": section [" + s.id +
                       "] (accepted: [sweep NAME] or [case NAME])");
    }
  }
  if (cases.empty()) throw InputError("profile '" + path + "' declares no cases");
  return cases;
}

std::string replica_name(const SweepCase& c, int k) { return c.replicas == 1 ? c.name : c.name + "." + std::to_string(k); }

}  // namespace kinescape::io
