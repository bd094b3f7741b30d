#pragma once
// Input validation: every rejected value produces one line naming the value and the accepted range.
#include <stdexcept>
#include <string>
#include <string_view>

namespace kinescape {

/// Bad user input (option, config line, physical parameter). The CLI maps it to exit status 2.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Formats a double the way messages show it (shortest round-trip form).
std::string format_number(double value);

/// Throws InputError unless value is finite and value >= lo (or > lo when lo_open).
void require_at_least(std::string_view name, double value, double lo, bool lo_open = false);
/// Throws InputError unless value is finite and > 0.
void require_positive(std::string_view name, double value);
/// Throws InputError unless lo <= value <= hi (open ends when the flags say so).
void require_between(std::string_view name, double value, double lo, double hi, bool lo_open = false,
                     bool hi_open = false);

}  // namespace kinescape
