// libFuzzer target for the transfer-function parser Fotf::parse, which takes user strings
// (fracpp.tf("...")). Run by bench/bench_fuzz.py (`make fuzz`).
//
// Invariants checked on every input (abort on violation):
//  - parse either returns a Fotf or throws std::invalid_argument / std::domain_error (what
//    pybind11 turns into ValueError); any other exception, a crash or a sanitizer report is a
//    finding;
//  - a parsed Fotf has finite coefficients and exponents, orders within Fotf::max_order, a
//    finite delay >= 0, and its to_string() form parses again.
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "fracpp/lti/fotf.hpp"

namespace {

void require(bool ok) {
  if (!ok) abort();
}

bool finite_within(const Eigen::VectorXd& v, double bound) {
  for (Eigen::Index k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]) || std::fabs(v[k]) > bound) return false;
  return true;
}

// true when text parses; false when parse refused it with the documented exceptions
bool parses(const std::string& text, fracpp::Fotf* out) {
  try {
    *out = fracpp::Fotf::parse(text);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  } catch (const std::domain_error&) {
    return false;
  } catch (...) {
    abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 4096) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fracpp::Fotf g = fracpp::Fotf::constant(1.0);
  if (!parses(text, &g)) return 0;
  const double inf = std::numeric_limits<double>::infinity();
  require(finite_within(g.num_coeffs(), inf) && finite_within(g.den_coeffs(), inf));
  require(finite_within(g.num_exponents(), fracpp::Fotf::max_order) &&
          finite_within(g.den_exponents(), fracpp::Fotf::max_order));
  require(std::isfinite(g.delay()) && g.delay() >= 0.0);
  fracpp::Fotf again = fracpp::Fotf::constant(1.0);
  require(parses(g.to_string(), &again));
  return 0;
}
