#include "response_table.hpp"

#include <complex>

#include "fracpp/lti/roots.hpp"
#include "model_response.hpp"

namespace fracpp::identify {

double spacing_limit(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p) {
  double omega = 0.0;
  if (s == ModelStructure::fopdt) {
    if (p[2] > 1.0) omega = std::pow(1.0 / p[1], 1.0 / p[2]);
  } else if (s == ModelStructure::inverse_response) {
    // The poles are the first-sheet solutions of s^alpha = lambda_i (lti/roots.hpp's convention).
    const QuadraticRoots r = quadratic_roots(p[3], p[4]);
    for (std::complex<double> l : {r.l1, r.l2})
      for (std::complex<double> pole : sheet_preimages(l, p[5])) omega = std::max(omega, std::abs(pole.imag()));
  } else if (p[2] > 1.0) {
    // two_order: a cheap scale estimate instead of the (costly, non-commensurate) pole search;
    // only orders above 1 can oscillate noticeably.
    omega = std::pow(1.0 / p[1], 1.0 / p[2]);
  }
  return omega > 0.0 ? 0.05 / omega : std::numeric_limits<double>::infinity();
}

}  // namespace fracpp::identify
