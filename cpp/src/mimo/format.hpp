#pragma once
// Number and shape formatting for messages, spelled as Python prints them (the Python API's
// messages moved here unchanged): repr(float), format(x, ".3g"), "(2, 3)".

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fracpp/lti/siso.hpp"

namespace fracpp::mimo::detail {

// repr(float): the shortest digits that round-trip, fixed notation for 1e-4 <= |v| < 1e16.
inline std::string py_repr(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == 0.0) return std::signbit(v) ? "-0.0" : "0.0";
  char buf[64];
  int digits = 1;
  for (; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  const char* e = buf;
  while (*e != 'e') ++e;
  const int exponent = std::atoi(e + 1);
  if (exponent < -4 || exponent >= 16) {
    std::string mant(static_cast<const char*>(buf), e);
    if (mant.find('.') != std::string::npos) {
      while (mant.back() == '0') mant.pop_back();
      if (mant.back() == '.') mant.pop_back();
    }
    char ex[16];
    std::snprintf(ex, sizeof ex, "e%c%02d", exponent < 0 ? '-' : '+', std::abs(exponent));
    return mant + ex;
  }
  const int decimals = std::max(0, digits - 1 - exponent);
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string out(buf);
  if (out.find('.') == std::string::npos) out += ".0";
  return out;
}

// format(v, ".Ng") / format(v, "g"): C's %g agrees with Python's for finite values.
inline std::string py_g(double v, int precision = 6) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

inline std::string py_shape(long n, long m) { return "(" + std::to_string(n) + ", " + std::to_string(m) + ")"; }

// str() of a Python element: a Fotf's to_string, a FotfSum's terms joined by " + ".
inline std::string element_string(const Siso& g) {
  if (const Fotf* f = std::get_if<Fotf>(&g)) return f->to_string();
  std::string out;
  for (const Fotf& t : std::get<FotfSum>(g).terms()) out += (out.empty() ? "" : " + ") + t.to_string();
  return out;
}

}  // namespace fracpp::mimo::detail
