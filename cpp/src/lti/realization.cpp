#include "fracpp/lti/realization.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <stdexcept>
#include <string>

#include "fracpp/common/validate.hpp"
#include "fracpp/lti/analysis.hpp"
#include "py_format.hpp"

namespace fracpp {

namespace {

std::string element_prefix(std::size_t k, std::size_t count, int ninputs) {
  if (count <= 1) return "";
  const int n = ninputs > 0 ? ninputs : 1;
  return "element [" + std::to_string(static_cast<int>(k) / n) + ", " + std::to_string(static_cast<int>(k) % n) +
         "]: ";
}

// The element's exponents times lambda (its own lambda), after the checks of the file comment.
CommensurateOrder checked_order(const Fotf& G, const std::string& prefix, int max_denominator, double tolerance) {
  if (G.delay() != 0.0) {
    throw std::invalid_argument(prefix + "G must have no delay (pseudo state space has none), got delay " +
                                detail::py_repr(G.delay()));
  }
  if (!G.is_proper()) {
    throw std::invalid_argument(prefix +
                                "G must be proper (highest numerator exponent <= highest denominator exponent)");
  }
  CommensurateOrder c = commensurate_order(G, max_denominator, tolerance);
  if (!c.commensurate) {
    throw std::invalid_argument(prefix + "G must be commensurate (exponents rational multiples of one base order)");
  }
  return c;
}

double base_order(const std::vector<Fotf>& elements, int ninputs, int max_denominator, double tolerance,
                  int* lambda_out) {
  if (elements.empty()) throw std::invalid_argument("elements must not be empty");
  std::vector<CommensurateOrder> orders;
  orders.reserve(elements.size());
  long lambda = 1;
  for (std::size_t k = 0; k < elements.size(); ++k) {
    orders.push_back(checked_order(elements[k], element_prefix(k, elements.size(), ninputs), max_denominator,
                                   tolerance));
    lambda = std::lcm(lambda, static_cast<long>(orders.back().lambda));
  }
  long g = 0;
  for (std::size_t k = 0; k < elements.size(); ++k) {
    const long scale = lambda / orders[k].lambda;
    // Zero coefficients carry no exponent (a zero numerator's placeholder exponent included).
    const Fotf& G = elements[k];
    for (Eigen::Index i = 0; i < G.num_coeffs().size(); ++i) {
      if (G.num_coeffs()(i) != 0.0) g = std::gcd(g, std::labs(orders[k].num_powers(i) * scale));
    }
    for (Eigen::Index i = 0; i < G.den_coeffs().size(); ++i) {
      if (G.den_coeffs()(i) != 0.0) g = std::gcd(g, std::labs(orders[k].den_powers(i) * scale));
    }
  }
  if (g == 0) {
    throw std::invalid_argument("G must have a denominator of positive degree (a static gain has no state)");
  }
  const double q0 = static_cast<double>(g) / static_cast<double>(lambda);
  if (lambda_out != nullptr) *lambda_out = static_cast<int>(lambda);
  return q0 >= 2.0 ? q0 / (std::floor(q0 / 2.0) + 1.0) : q0;
}

struct Block {
  Eigen::MatrixXd A;
  Eigen::VectorXd B, C;
  double D = 0.0;
};

// Companion form of one element in sigma = s^q.
Block companion(const Fotf& G, double q) {
  auto power = [q](double exponent) { return static_cast<Eigen::Index>(std::lround(exponent / q)); };
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < G.den_coeffs().size(); ++i) {
    if (G.den_coeffs()(i) != 0.0) n = std::max(n, power(G.den_exponents()(i)));
  }
  Eigen::VectorXd a = Eigen::VectorXd::Zero(n + 1), b = Eigen::VectorXd::Zero(n + 1);
  for (Eigen::Index i = 0; i < G.den_coeffs().size(); ++i) {
    if (G.den_coeffs()(i) != 0.0) a(power(G.den_exponents()(i))) += G.den_coeffs()(i);
  }
  for (Eigen::Index i = 0; i < G.num_coeffs().size(); ++i) {
    if (G.num_coeffs()(i) != 0.0) b(power(G.num_exponents()(i))) += G.num_coeffs()(i);
  }
  const double an = a(n);
  a /= an;
  b /= an;
  Block blk;
  blk.A = Eigen::MatrixXd::Zero(n, n);
  blk.B = Eigen::VectorXd::Zero(n);
  if (n > 0) {
    blk.A.topRightCorner(n - 1, n - 1).setIdentity();
    blk.A.row(n - 1) = -a.head(n).transpose();
    blk.B(n - 1) = 1.0;
  }
  blk.C = b.head(n) - a.head(n) * b(n);
  blk.D = b(n);
  return blk;
}

}  // namespace

double common_base_order(const std::vector<Fotf>& elements, int max_denominator, double tolerance) {
  return base_order(elements, static_cast<int>(elements.size()), max_denominator, tolerance, nullptr);
}

CommensurateRealization commensurate_realization(const Fotf& G, int max_denominator, double tolerance) {
  return commensurate_realization(std::vector<Fotf>{G}, 1, 1, max_denominator, tolerance);
}

CommensurateRealization commensurate_realization(const std::vector<Fotf>& elements, int noutputs, int ninputs,
                                                 int max_denominator, double tolerance) {
  require_row_major_shape(elements.size(), noutputs, ninputs);
  CommensurateRealization r;
  r.alpha = base_order(elements, ninputs, max_denominator, tolerance, &r.lambda);
  std::vector<Block> blocks;
  blocks.reserve(elements.size());
  Eigen::Index n = 0;
  for (const Fotf& G : elements) {
    blocks.push_back(companion(G, r.alpha));
    n += blocks.back().A.rows();
  }
  r.A = Eigen::MatrixXd::Zero(n, n);
  r.B = Eigen::MatrixXd::Zero(n, ninputs);
  r.C = Eigen::MatrixXd::Zero(noutputs, n);
  r.D = Eigen::MatrixXd::Zero(noutputs, ninputs);
  Eigen::Index k = 0;
  for (int i = 0; i < noutputs; ++i) {
    for (int j = 0; j < ninputs; ++j) {
      const Block& blk = blocks[static_cast<std::size_t>(i * ninputs + j)];
      const Eigen::Index nk = blk.A.rows();
      r.A.block(k, k, nk, nk) = blk.A;
      r.B.block(k, j, nk, 1) = blk.B;
      r.C.block(i, k, 1, nk) = blk.C.transpose();
      r.D(i, j) = blk.D;
      k += nk;
    }
  }
  return r;
}

}  // namespace fracpp
