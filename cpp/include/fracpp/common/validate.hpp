#pragma once
/// \file
/// Argument checks shared by every area. Each throws an exception derived from
/// std::invalid_argument (pybind11 maps it to ValueError) whose message names the parameter
/// and the allowed range, e.g. "alpha must be in (0, 2], got 2.5".

#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>

namespace fracpp {

namespace detail {
inline std::string format_double(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}
}  // namespace detail

/// Throws std::invalid_argument unless `value` is finite.
inline void require_finite(double value, const char* name) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string(name) + " must be finite, got " +
                                detail::format_double(value));
  }
}

/// Throws std::invalid_argument unless value > 0 (and finite).
inline void require_positive(double value, const char* name) {
  require_finite(value, name);
  if (!(value > 0.0)) {
    throw std::invalid_argument(std::string(name) + " must be > 0, got " +
                                detail::format_double(value));
  }
}

/// Throws std::domain_error unless lo < value < hi (open) / lo < value <= hi (`closed_hi`).
inline void require_in_range(double value, double lo, double hi, const char* name,
                             bool closed_lo = false, bool closed_hi = false) {
  require_finite(value, name);
  const bool ok_lo = closed_lo ? value >= lo : value > lo;
  const bool ok_hi = closed_hi ? value <= hi : value < hi;
  if (!(ok_lo && ok_hi)) {
    throw std::domain_error(std::string(name) + " must be in " + (closed_lo ? "[" : "(") +
                            detail::format_double(lo) + ", " + detail::format_double(hi) +
                            (closed_hi ? "]" : ")") + ", got " + detail::format_double(value));
  }
}

/// Throws std::invalid_argument if an array argument is empty.
inline void require_nonempty(std::size_t size, const char* name) {
  if (size == 0) throw std::invalid_argument(std::string(name) + " must not be empty");
}

/// Throws std::invalid_argument unless a row-major list of `size` matrix elements has the shape
/// noutputs x ninputs (both >= 1).
inline void require_row_major_shape(std::size_t size, int noutputs, int ninputs) {
  if (noutputs < 1 || ninputs < 1) {
    throw std::invalid_argument("noutputs and ninputs must be >= 1, got " + std::to_string(noutputs) + " and " +
                                std::to_string(ninputs));
  }
  if (size != static_cast<std::size_t>(noutputs) * static_cast<std::size_t>(ninputs)) {
    throw std::invalid_argument("elements must have noutputs * ninputs = " + std::to_string(noutputs * ninputs) +
                                " entries (row-major), got " + std::to_string(size));
  }
}

/// Throws std::invalid_argument unless every element of a contiguous range is finite.
template <class Iterator>
inline void require_all_finite(Iterator first, Iterator last, const char* name) {
  std::size_t i = 0;
  for (; first != last; ++first, ++i) {
    if (!std::isfinite(*first)) {
      throw std::invalid_argument(std::string(name) + " must be finite, element " +
                                  std::to_string(i) + " is " + detail::format_double(*first));
    }
  }
}

}  // namespace fracpp
