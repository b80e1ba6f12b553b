#pragma once
// Closed-form model responses of the identification structures (Mittag-Leffler partial
// fractions in s^alpha, the inverse Laplace transform for two_order) and ResponseModel, the
// grid-bound unit-gain response that model_response() and the fits evaluate. Internal header of
// cpp/src/identify.

#include <complex>
#include <limits>
#include <memory>

#include <Eigen/Core>

#include "fracpp/identify/fit.hpp"
#include "response_table.hpp"

namespace fracpp::identify {

/// Number of parameters of the structure (4 for fopdt, 6 otherwise).
inline int n_params(ModelStructure s) { return s == ModelStructure::fopdt ? 4 : 6; }

/// The delay parameter of p (inverse_response has none).
inline double delay_of(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p) {
  return s == ModelStructure::fopdt ? p[3] : s == ModelStructure::two_order ? p[5] : 0.0;
}

// Commensurate roots lambda of a2 l^2 + a1 l + 1 and the partial-fraction weights c_i with
// 1 / (a2 l^2 + a1 l + 1) = sum_i c_i / (l - lambda_i); repeated = the double-root case.
struct QuadraticRoots {
  std::complex<double> l1, l2, c1, c2;
  bool repeated = false;
};

QuadraticRoots quadratic_roots(double a2, double a1);

// Delay-free step response at positive times t, by structure.
Eigen::VectorXd step_no_delay(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p,
                              const Eigen::Ref<const Eigen::VectorXd>& t);

// The scan and the optimisers evaluate the same structure many times: this keeps the grid.
class ResponseModel {
 public:
  ResponseModel(ModelStructure s, double dt, Eigen::Index n, const Eigen::VectorXd& u);

  // Unit-gain response (p[0] replaced by 1): the gain is linear and profiled where possible.
  Eigen::VectorXd unit_response(const Eigen::VectorXd& p) const;

  Eigen::Index size() const { return n_; }

 private:
  Eigen::VectorXd fopdt_unit(double T, double alpha, const Eigen::Ref<const Eigen::VectorXd>& tau) const;
  static constexpr int kSubsteps = 8;
  Eigen::VectorXd two_order_unit(const Eigen::VectorXd& q, const Eigen::Ref<const Eigen::VectorXd>& tau) const;

  ModelStructure s_;
  double dt_;
  Eigen::Index n_;
  Eigen::VectorXd du_;
  bool is_step_ = false;
  double step_height_ = 1.0;
  mutable std::unique_ptr<Table> table_;
  mutable double table_alpha_ = std::numeric_limits<double>::quiet_NaN();
  mutable double table_tau_s_ = 0.0;
};

}  // namespace fracpp::identify
