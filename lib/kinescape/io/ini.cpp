#include "kinescape/io/ini.hpp"

#include "kinescape/error.hpp"
#include "kinescape/io/text.hpp"

namespace kinescape::io {

std::vector<IniSection> parse_ini(std::istream& in, const std::string& source, const std::string& noun) {
  std::vector<IniSection> sections;
  IniEntry* open = nullptr;  // the value an indented line continues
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
      open->value += ' ';
      open->value += line;
      continue;
    }
    open = nullptr;
    if (line.front() == '[') {
      if (line.back() != ']') throw InputError(where + ": section header '" + std::string(line) + "' lacks ']'");
      const std::string id(trim(line.substr(1, line.size() - 2)));
      if (id.empty()) throw InputError(where + ": empty section header");
      for (const auto& s : sections)
        if (s.id == id)
          throw InputError(where + ": " + noun + ' ' + id + " is declared twice (first at line " +
                           std::to_string(s.line) + ")");
      sections.push_back({id, number, {}});
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string_view::npos)
      throw InputError(where + ": invalid line '" + std::string(line) + "' (accepted: key = value)");
    if (sections.empty())
      throw InputError(where + ": '" + std::string(line) + "' comes before any [" + noun + "] section");
    const std::string key(trim(line.substr(0, eq)));
    auto& entries = sections.back().entries;
    if (entries.count(key)) throw InputError(where + ": key '" + key + "' repeated in [" + sections.back().id + "]");
    open = &entries.emplace(key, IniEntry{std::string(trim(line.substr(eq + 1))), number}).first->second;
  }
  return sections;
}

}  // namespace kinescape::io
