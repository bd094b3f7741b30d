#include "kinescape/error.hpp"

#include <charconv>
#include <cmath>

namespace kinescape {

std::string format_number(double value) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  return ec == std::errc{} ? std::string(buf, end) : std::string("?");
}

namespace {
[[noreturn]] void reject(std::string_view name, double value, const std::string& accepted) {
  throw InputError(std::string(name) + " = " + format_number(value) + " is out of range (accepted: " +
                   accepted + ")");
}
}  // namespace

void require_at_least(std::string_view name, double value, double lo, bool lo_open) {
  const std::string accepted = std::string(name) + (lo_open ? " > " : " >= ") + format_number(lo) + ", finite";
  if (!std::isfinite(value) || (lo_open ? !(value > lo) : !(value >= lo))) reject(name, value, accepted);
}

void require_positive(std::string_view name, double value) { require_at_least(name, value, 0.0, true); }

void require_between(std::string_view name, double value, double lo, double hi, bool lo_open, bool hi_open) {
  const std::string accepted = format_number(lo) + (lo_open ? " < " : " <= ") + std::string(name) +
                               (hi_open ? " < " : " <= ") + format_number(hi);
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) &&
                  (hi_open ? value < hi : value <= hi);
  if (!ok) reject(name, value, accepted);
}

}  // namespace kinescape
