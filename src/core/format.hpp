#pragma once
// Numbers in messages and log lines: printf's %g with a given number of significant digits,
// or the shortest text that reads back to the same double.
#include <charconv>
#include <cstdio>
#include <string>

namespace meltdem {

inline std::string fmtG(double v, int prec = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

// std::to_chars' shortest round trip: 0.025, not 0.025000000000000001; "inf", "-inf", "nan".
inline std::string fmtShortest(double v) {
  char b[64];
  const auto [end, ec] = std::to_chars(b, b + sizeof b, v);
  return ec == std::errc() ? std::string(b, end) : fmtG(v, 17);
}

}  // namespace meltdem
