#pragma once
// A flat list of named results that a subcommand prints either as an aligned table or as JSON.
#include <nlohmann/json.hpp>

#include <iosfwd>
#include <string>
#include <vector>

namespace kinescape::io {

class Report {
 public:
  explicit Report(std::string title) : title_(std::move(title)) {}

  /// A number with its unit (may be empty) and a human label.
  void add(const std::string& key, double value, const std::string& unit, const std::string& label);
  /// A text value.
  void add(const std::string& key, const std::string& value, const std::string& label);
  /// A note printed under the table (JSON: "notes" array).
  void note(const std::string& text);

  void print_table(std::ostream& os) const;
  nlohmann::ordered_json to_json() const;

 private:
  struct Row {
    std::string key, text, unit, label;
  };
  std::string title_;
  std::vector<Row> rows_;
  std::vector<std::string> notes_;
  nlohmann::ordered_json json_ = nlohmann::ordered_json::object();
};

}  // namespace kinescape::io
