#pragma once
// The project's INI dialect (claims files, figure profiles): [section] headers, key = value lines, values
// continued on indented lines, '#' or ';' comments. Every error is one line naming file:line.
#include <cstddef>
#include <istream>
#include <map>
#include <string>
#include <vector>

namespace kinescape::io {

struct IniEntry {
  std::string value;
  std::size_t line;
};

struct IniSection {
  std::string id;  // the header's text, trimmed
  std::size_t line;
  std::map<std::string, IniEntry> entries;
};

/// Parses `in` (source names it in messages); `noun` names a section in messages ("claim": "claim X is
/// declared twice", "... comes before any [claim] section").
std::vector<IniSection> parse_ini(std::istream& in, const std::string& source, const std::string& noun);

}  // namespace kinescape::io
