#include "kinescape/io/report.hpp"

#include <algorithm>
#include <cstdio>
#include <ostream>

namespace kinescape::io {

void Report::add(const std::string& key, double value, const std::string& unit, const std::string& label) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  rows_.push_back({key, buf, unit, label});
  json_[key] = value;
}

void Report::add(const std::string& key, const std::string& value, const std::string& label) {
  rows_.push_back({key, value, "", label});
  json_[key] = value;
}

void Report::note(const std::string& text) { notes_.push_back(text); }

void Report::print_table(std::ostream& os) const {
  std::size_t wl = 0, wt = 0;
  for (const auto& r : rows_) {
    wl = std::max(wl, r.label.size());
    wt = std::max(wt, r.text.size());
  }
  os << title_ << '\n';
  for (const auto& r : rows_) {
    os << "  " << r.label << std::string(wl - r.label.size() + 2, ' ') << std::string(wt - r.text.size(), ' ')
       << r.text << (r.unit.empty() ? "" : " " + r.unit) << '\n';
  }
  for (const auto& n : notes_) os << "  note: " << n << '\n';
}

nlohmann::ordered_json Report::to_json() const {
  auto j = json_;
  if (!notes_.empty()) j["notes"] = notes_;
  return j;
}

}  // namespace kinescape::io
