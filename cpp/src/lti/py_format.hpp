#pragma once
// Numbers in error messages formatted as Python's repr() and "{:g}" do, so that messages that
// moved from Python to C++ read the same.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace fracpp::detail {

// Shortest round-trip form, with ".0" for integral values ("1.0", "0.1", "1e-05", "inf", "nan").
inline std::string py_repr(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s(buf);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

// Python's "{:g}".
inline std::string py_g(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace fracpp::detail
