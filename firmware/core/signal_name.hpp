// The rule a debug signal's name (and a plugin parameter's) follows, shared by the simulator's
// host and the board's: [a-z][a-z0-9_]{0,31}, an identifier in C, Python and MATLAB alike, so
// it can be a log column and a field name ("a,b" or a newline would break the log).
#pragma once

#include <cstddef>

namespace gnc::flight {

constexpr std::size_t max_name_length = 32;

constexpr bool valid_name(const char* name) {
  if (!name || !(name[0] >= 'a' && name[0] <= 'z')) return false;
  std::size_t n = 0;
  for (; name[n]; ++n) {
    const char c = name[n];
    if (n >= max_name_length || !((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

// A unit is metadata beside the name: any text without a comma, quote or line break.
constexpr bool valid_unit(const char* unit) {
  for (; unit && *unit; ++unit)
    if (*unit == ',' || *unit == '"' || *unit == '\n' || *unit == '\r') return false;
  return true;
}

}  // namespace gnc::flight
