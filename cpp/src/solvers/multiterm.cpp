#include "fracpp/solvers/multiterm.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fracpp/calculus/convolution.hpp"
#include "fracpp/calculus/weights.hpp"
#include "fracpp/common/interrupt.hpp"
#include "fracpp/common/validate.hpp"
#include "fracpp/solvers/nested_history.hpp"

namespace fracpp {

namespace {

struct Term {
  double coeff, gamma, h_gamma;
  Eigen::Index taylor_terms;  // ceil(beta_k): initial values entering T_k
  Eigen::VectorXd w, boundary;
};

}  // namespace

MultitermResult solve_multiterm(const Eigen::Ref<const Eigen::VectorXd>& coeffs,
                                const Eigen::Ref<const Eigen::VectorXd>& orders,
                                const Eigen::Ref<const Eigen::VectorXd>& rhs, double t0,
                                double dt, const Eigen::Ref<const Eigen::VectorXd>& initial) {
  if (coeffs.size() == 0 || coeffs.size() != orders.size()) {
    throw std::invalid_argument("coeffs and orders must be non-empty and of equal length, got " +
                                std::to_string(coeffs.size()) + " and " +
                                std::to_string(orders.size()));
  }
  if (!coeffs.allFinite()) throw std::invalid_argument("coeffs must be finite");
  Eigen::Index top = 0;
  for (Eigen::Index k = 0; k < orders.size(); ++k) {
    require_in_range(orders(k), 0.0, 1e3, "orders", true);
    for (Eigen::Index j = 0; j < k; ++j) {
      if (orders(j) == orders(k)) throw std::invalid_argument("orders must be distinct");
    }
    if (orders(k) > orders(top)) top = k;
  }
  const double beta = orders(top);
  if (!(beta > 0.0)) throw std::domain_error("the highest order must be > 0");
  if (coeffs(top) == 0.0) {
    throw std::invalid_argument("the coefficient of the highest order must be non-zero");
  }
  const auto m0 = static_cast<Eigen::Index>(std::ceil(beta));
  if (initial.size() != m0) {
    throw std::invalid_argument("initial must hold y^(j)(t0) for j < ceil(max order) = " +
                                std::to_string(m0) + " values, got " +
                                std::to_string(initial.size()));
  }
  if (!initial.allFinite()) throw std::invalid_argument("initial must be finite");
  if (rhs.size() < 2) throw std::invalid_argument("rhs must have at least 2 samples");
  if (!rhs.allFinite()) throw std::invalid_argument("rhs must be finite");
  require_positive(dt, "dt");
  require_finite(t0, "t0");

  const Eigen::Index len = rhs.size(), N = len - 1;
  const double h = dt;
  // I^beta f by product integration over the whole (known) record.
  const Eigen::VectorXd wf = product_integration_weights(-beta, len);
  const Eigen::VectorXd cf = product_integration_boundary(-beta, len);
  const Eigen::VectorXd integral_f =
      std::pow(h, beta) * (causal_convolution(wf, rhs) + cf * rhs(0));

  std::vector<Term> terms;
  for (Eigen::Index k = 0; k < orders.size(); ++k) {
    if (k == top || coeffs(k) == 0.0) continue;
    Term tm;
    tm.coeff = coeffs(k);
    tm.gamma = beta - orders(k);
    tm.h_gamma = std::pow(h, tm.gamma);
    tm.taylor_terms = static_cast<Eigen::Index>(std::ceil(orders(k)));
    tm.w = product_integration_weights(-tm.gamma, len);
    tm.boundary = product_integration_boundary(-tm.gamma, len);
    terms.push_back(std::move(tm));
  }
  const auto K = static_cast<Eigen::Index>(terms.size());
  const double am = coeffs(top);
  double denom = am;
  for (const Term& tm : terms) denom += tm.coeff * tm.h_gamma * tm.w(0);

  MultitermResult res;
  res.t = Eigen::VectorXd::LinSpaced(len, 0.0, static_cast<double>(N)) * h;
  res.t.array() += t0;
  res.y.resize(len);
  const double y0 = initial(0);
  res.y(0) = y0;
  Eigen::MatrixXd ys(len, 1);  // every kernel acts on y (shared block FFTs)
  std::vector<const Eigen::VectorXd*> kernels;
  for (const Term& tm : terms) kernels.push_back(&tm.w);
  ys(0, 0) = y0;
  NestedHistory hist(ys, kernels, 64, std::vector<Eigen::Index>(kernels.size(), 0));
  hist.push(1);

  for (Eigen::Index n = 1; n <= N; ++n) {
    check_interrupt_every(static_cast<std::size_t>(n), 1024);
    const double tau = h * static_cast<double>(n);
    double taylor = 0.0, pw = 1.0, fact = 1.0;
    for (Eigen::Index j = 0; j < m0; ++j) {
      if (j > 0) {
        pw *= tau;
        fact *= static_cast<double>(j);
      }
      taylor += initial(j) * pw / fact;
    }
    double num = am * taylor + integral_f(n);
    for (Eigen::Index k = 0; k < K; ++k) {
      const Term& tm = terms[static_cast<std::size_t>(k)];
      double it = 0.0;  // I^gamma T_k, exactly: t^(j+gamma) / Gamma(j+1+gamma)
      for (Eigen::Index j = 0; j < tm.taylor_terms; ++j) {
        it += initial(j) * std::pow(tau, static_cast<double>(j) + tm.gamma) /
              std::tgamma(static_cast<double>(j) + 1.0 + tm.gamma);
      }
      num += tm.coeff * (it - tm.h_gamma * (hist.sum(n, k) + tm.boundary(n) * y0));
    }
    const double yn = num / denom;
    if (!std::isfinite(yn)) {
      std::ostringstream os;
      os << "step " << n << " (t = " << res.t(n) << "): the solution is not finite";
      res.message = os.str();
      res.t.conservativeResize(n);
      res.y.conservativeResize(n);
      return res;
    }
    res.y(n) = yn;
    ys(n, 0) = yn;
    hist.push(n + 1);
  }
  res.success = true;
  res.message = "The solver successfully reached the end of the integration interval.";
  return res;
}

}  // namespace fracpp
