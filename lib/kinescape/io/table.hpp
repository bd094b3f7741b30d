#pragma once
// Numeric tables as the runs and `kinescape profile` write them: whitespace-separated columns, '#' comment
// lines, and the column names on the last comment line before the first row (e.g. profile.dat's
// "# r_R0 n_n0 u_C0 ...").
#include <cstddef>
#include <iosfwd>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace kinescape::io {

class Table {
 public:
  /// Parses a table; source names it in error messages. Throws InputError on a row whose field count
  /// differs from the header's, a field that is not a number, or a table without a header or rows.
  static Table parse(std::istream& in, const std::string& source);
  /// Reads and parses the file at path.
  static Table read(const std::string& path);

  /// The column called name; throws InputError listing the available names when there is none.
  std::span<const double> column(std::string_view name) const;
  bool has_column(std::string_view name) const;
  std::size_t rows() const { return columns_.empty() ? 0 : columns_.front().size(); }
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::string source_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
};

}  // namespace kinescape::io
