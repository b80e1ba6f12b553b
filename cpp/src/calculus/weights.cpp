#include "fracpp/calculus/weights.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fracpp/calculus/convolution.hpp"
#include "fracpp/common/validate.hpp"

namespace fracpp {
namespace {

using Index = Eigen::Index;
using MatrixXld = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

void require_count(Index n, const char* name) {
  if (n < 1) {
    throw std::invalid_argument(std::string(name) + " must be >= 1, got " + std::to_string(n));
  }
}

// k(m) = m^beta / Gamma(1 + beta) with beta = 1 - order (product integration).
long double pi_k(long double m, long double beta, long double rg) {
  return m == 0.0L ? 0.0L : std::pow(m, beta) * rg;
}

// (m+1)^beta - 2 m^beta + (m-1)^beta without cancellation: for m >= 16 the even series
// 2 m^beta sum_{k>=1} binom(beta, 2k) m^(-2k) (a few terms; double is enough there).
double second_difference(Index m, double beta) {
  if (m < 16) {
    const long double lm = static_cast<long double>(m), b = beta;
    return static_cast<double>(std::pow(lm + 1, b) - 2 * std::pow(lm, b) + std::pow(lm - 1, b));
  }
  const double lm = static_cast<double>(m);
  const double x2 = 1.0 / (lm * lm);
  double binom = 1.0, xp = 1.0, sum = 0.0;
  for (int j = 1; j <= 120; ++j) {
    binom *= (beta - (j - 1)) / j;
    if (j % 2 == 1) continue;
    xp *= x2;
    const double term = binom * xp;
    sum += term;
    if (std::fabs(term) <= 1e-18 * std::fabs(sum) || binom == 0.0) break;
  }
  return 2 * std::pow(lm, beta) * sum;
}

}  // namespace

namespace calculus {
double reciprocal_gamma(double x) {
  if (x <= 0.0 && x == std::floor(x)) return 0.0;
  if (x > 171.5) return 0.0;
  return 1.0 / std::tgamma(x);
}

double index_power(Index j, double g) {
  if (j == 0) return g == 0.0 ? 1.0 : 0.0;
  const double x = static_cast<double>(j);
  const double twice = 2.0 * g;
  if (twice == std::floor(twice) && twice >= 0.0 && twice <= 16.0) {
    const int k = static_cast<int>(twice);
    double r = (k % 2) ? std::sqrt(x) : 1.0;
    for (int i = 0; i < k / 2; ++i) r *= x;
    return r;
  }
  return std::pow(x, g);
}
}  // namespace calculus

using calculus::index_power;
using calculus::reciprocal_gamma;

Eigen::VectorXd grunwald_letnikov_weights(double order, Index n) {
  require_finite(order, "order");
  require_count(n, "n");
  Eigen::VectorXd g(n);
  long double gj = 1.0L;
  g[0] = 1.0;
  for (Index j = 1; j < n; ++j) {
    gj *= 1.0L - (static_cast<long double>(order) + 1.0L) / static_cast<long double>(j);
    g[j] = static_cast<double>(gj);
  }
  return g;
}

Eigen::VectorXd power_series_power(const Eigen::Ref<const Eigen::VectorXd>& a, double power,
                                   Index n) {
  require_nonempty(static_cast<std::size_t>(a.size()), "a");
  require_all_finite(a.data(), a.data() + a.size(), "a");
  require_finite(power, "power");
  require_count(n, "n");
  if (!(a[0] > 0.0)) {
    throw std::domain_error("a[0] must be > 0, got " + detail::format_double(a[0]));
  }
  const Index deg = a.size() - 1;
  const long double p = power, a0 = a[0];
  std::vector<long double> b(static_cast<std::size_t>(n));
  b[0] = std::pow(a0, p);
  for (Index m = 1; m < n; ++m) {
    long double s = 0.0L;
    for (Index k = 1; k <= std::min(m, deg); ++k) {
      s += ((p + 1.0L) * k - m) * static_cast<long double>(a[k]) * b[m - k];
    }
    b[m] = s / (m * a0);
  }
  Eigen::VectorXd out(n);
  for (Index m = 0; m < n; ++m) out[m] = static_cast<double>(b[m]);
  return out;
}

Eigen::VectorXd bdf_generating_polynomial(int bdf_order) {
  if (bdf_order < 1 || bdf_order > 6) {
    throw std::domain_error("bdf_order must be in [1, 6], got " + std::to_string(bdf_order));
  }
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(bdf_order + 1);
  Eigen::VectorXd pw = Eigen::VectorXd::Zero(bdf_order + 1);  // (1 - zeta)^k
  pw[0] = 1.0;
  for (int k = 1; k <= bdf_order; ++k) {
    for (int i = k; i >= 1; --i) pw[i] -= pw[i - 1];
    delta += pw / k;
  }
  return delta;
}

Eigen::VectorXd lubich_weights(double order, Index n, int bdf_order) {
  require_finite(order, "order");
  require_count(n, "n");
  if (bdf_order == 1) return grunwald_letnikov_weights(order, n);
  return power_series_power(bdf_generating_polynomial(bdf_order), order, n);
}

Eigen::VectorXd product_integration_weights(double order, Index n) {
  require_finite(order, "order");
  require_count(n, "n");
  // Below -100 (an integral of order 100) 1 / Gamma(2 - order) underflows and the weights came
  // out 0 or NaN instead of their (large) values.
  if (!(order < 2.0) || order < -100.0) {
    throw std::domain_error("order must be in [-100, 2) for product integration, got " +
                            detail::format_double(order));
  }
  const long double beta = 1.0L - order;
  const long double rg = reciprocal_gamma(2.0 - order);
  const double beta_d = 1.0 - order, rg_d = reciprocal_gamma(2.0 - order);
  Eigen::VectorXd b(n);
  b[0] = static_cast<double>(pi_k(1, beta, rg));
  if (n > 1) b[1] = static_cast<double>(pi_k(2, beta, rg) - 2 * pi_k(1, beta, rg));
  for (Index m = 2; m < n; ++m) b[m] = rg_d * second_difference(m, beta_d);
  return b;
}

Eigen::VectorXd product_integration_boundary(double order, Index n) {
  require_finite(order, "order");
  require_count(n, "n");
  const double beta = 1.0 - order;
  const double rg2 = reciprocal_gamma(2.0 - order);
  const double rg1 = reciprocal_gamma(1.0 - order);
  Eigen::VectorXd c(n);
  c[0] = 0.0;
  for (Index m = 1; m < n; ++m) {
    const double lm = static_cast<double>(m);
    const double pw = std::pow(lm, -order);  // m^-order; m^beta = m * m^-order
    // k(m) - k(m+1) = -m^beta expm1(beta log1p(1/m)) / Gamma(2-order), accurate for large m.
    c[m] = pw * rg1 - lm * pw * std::expm1(beta * std::log1p(1.0 / lm)) * rg2;
  }
  return c;
}

std::vector<double> default_starting_exponents() { return {0.0, 0.5, 1.0, 1.5}; }

Eigen::MatrixXd lubich_starting_weights(const Eigen::Ref<const Eigen::VectorXd>& w,
                                        double order, const std::vector<double>& exponents,
                                        Index n) {
  require_finite(order, "order");
  require_count(n, "n");
  const Index s = static_cast<Index>(exponents.size());
  if (s < 1 || s > 8) {
    throw std::invalid_argument("exponents must have 1 to 8 entries, got " + std::to_string(s));
  }
  if (exponents[0] != 0.0) {
    throw std::invalid_argument("exponents[0] must be 0, got " +
                                detail::format_double(exponents[0]));
  }
  for (Index i = 1; i < s; ++i) {
    require_in_range(exponents[i], exponents[i - 1], 8.0, "exponents (increasing, <= 8)", false,
                     true);
  }
  if (w.size() < n) {
    throw std::invalid_argument("w must have at least n = " + std::to_string(n) +
                                " entries, got " + std::to_string(w.size()));
  }
  // V(i, k) = k^{g_i}, k = 0..s-1 (0^0 = 1); a tiny system, solved once in long double.
  MatrixXld v(s, s);
  for (Index i = 0; i < s; ++i) {
    for (Index k = 0; k < s; ++k) {
      v(i, k) = (k == 0) ? (exponents[i] == 0.0 ? 1.0L : 0.0L)
                         : std::pow(static_cast<long double>(k), exponents[i]);
    }
  }
  const MatrixXld vinv = v.colPivHouseholderQr().solve(MatrixXld::Identity(s, s));
  MatrixXld rhs(n, s);
  Eigen::VectorXd pw(n);
  for (Index i = 0; i < s; ++i) {
    const double g = exponents[i];
    for (Index j = 0; j < n; ++j) pw[j] = index_power(j, g);
    const Eigen::VectorXd conv = causal_convolution_graded(w.head(n), pw);
    const long double ratio = std::tgamma(static_cast<long double>(g) + 1) *
                              static_cast<long double>(reciprocal_gamma(g + 1 - order));
    rhs(0, i) = 0.0L;
    // conv is only double-accurate, so m^(g - order) needs no more than double either.
    for (Index m = 1; m < n; ++m) {
      rhs(m, i) = ratio * std::pow(static_cast<double>(m), g - order) - conv[m];
    }
  }
  Eigen::MatrixXd out = (rhs * vinv.transpose()).cast<double>();
  out.row(0).setZero();
  return out;
}

}  // namespace fracpp
