#include "fracpp/mimo/response.hpp"

#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace fracpp::mimo {

namespace {
std::vector<Siso> elements(const TfMatrix& P) {
  std::vector<Siso> out;
  out.reserve(static_cast<std::size_t>(P.noutputs() * P.ninputs()));
  for (const auto& row : P.rows()) out.insert(out.end(), row.begin(), row.end());
  return out;
}
}  // namespace

TimeResponse step_response(const TfMatrix& P, const Eigen::Ref<const Eigen::VectorXd>& t,
                           const ResponseOptions& options) {
  return fracpp::step_response(elements(P), static_cast<int>(P.noutputs()), static_cast<int>(P.ninputs()), t,
                               options);
}

TimeResponse impulse_response(const TfMatrix& P, const Eigen::Ref<const Eigen::VectorXd>& t,
                              const ResponseOptions& options) {
  return fracpp::impulse_response(elements(P), static_cast<int>(P.noutputs()), static_cast<int>(P.ninputs()), t,
                                  options);
}

TimeResponse forced_response(const TfMatrix& P, const Eigen::Ref<const Eigen::VectorXd>& t,
                             const Eigen::Ref<const Eigen::MatrixXd>& inputs, const ResponseOptions& options) {
  return fracpp::forced_response(elements(P), static_cast<int>(P.noutputs()), static_cast<int>(P.ninputs()), t,
                                 inputs, options);
}

CommensurateRealization to_state_space(const TfMatrix& P, int max_denominator, double tolerance) {
  std::vector<Fotf> fotfs;
  for (Eigen::Index i = 0; i < P.noutputs(); ++i) {
    for (Eigen::Index j = 0; j < P.ninputs(); ++j) {
      const Fotf* g = std::get_if<Fotf>(&P(i, j));
      if (g == nullptr) {
        throw std::invalid_argument("element [" + std::to_string(i) + ", " + std::to_string(j) +
                                    "] is a sum of differently delayed terms: a pseudo state space has no delay");
      }
      fotfs.push_back(*g);
    }
  }
  return commensurate_realization(fotfs, static_cast<int>(P.noutputs()), static_cast<int>(P.ninputs()),
                                  max_denominator, tolerance);
}

}  // namespace fracpp::mimo
