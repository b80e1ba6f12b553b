#include "fracpp/solvers/soe.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "fracpp/common/validate.hpp"

namespace fracpp {

namespace {
constexpr double kPi = 3.14159265358979323846;

KernelSoe build(double alpha, double t_min, double t_max, double tol, double eta_scale,
                double lower_shift) {
  KernelSoe soe;
  soe.alpha = alpha;
  soe.t_min = t_min;
  soe.t_max = t_max;
  soe.tol = tol;
  soe.power = alpha > 1.0 ? 1 : 0;
  const double beta = 1.0 - alpha + soe.power;  // kernel = t^power * t^(-beta) / Gamma(alpha)
  const double eps = tol / 3.0;                // split between discretization and the two cuts
  const double d = kPi / 2.0 - 0.1;
  const double eta =
      eta_scale * 2.0 * kPi * d / std::log1p(2.0 * std::pow(std::cos(d), -beta) / eps);
  // Upper cut: exp(-t_min e^b) <= eps (Gamma(beta, z) <= z^(beta-1) e^(-z) <= e^(-z) for z >= 1).
  const double b = std::log((std::log(1.0 / eps) + 1.0) / t_min);
  // Lower cut: the second-moment mismatch of the tail mode is ~ (t_max e^a)^(2+beta).
  const double a = std::log(eps) / (2.0 + beta) - std::log(t_max) - lower_shift;
  const long j_lo = static_cast<long>(std::ceil(a / eta));
  const long j_hi = static_cast<long>(std::floor(b / eta)) + 1;
  const double scale = eta / (std::tgamma(beta) * std::tgamma(alpha));
  std::vector<double> s, w;
  for (long j = j_lo; j <= j_hi; ++j) {
    const double x = static_cast<double>(j) * eta;
    s.push_back(std::exp(x));
    w.push_back(scale * std::exp(beta * x));
  }
  // Nodes j < j_lo: sum_{k>=1} e^{c (j_lo - k) eta} = e^{c j_lo eta} q/(1-q), q = e^{-c eta}.
  const double x_lo = static_cast<double>(j_lo) * eta;
  auto geometric = [&](double c) {
    const double q = std::exp(-c * eta);
    return std::exp(c * x_lo) * q / (1.0 - q);
  };
  const double s0 = geometric(beta), s1 = geometric(1.0 + beta);
  s.push_back(s1 / s0);
  w.push_back(scale * s0);
  soe.exponents = Eigen::Map<Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
  soe.weights = Eigen::Map<Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
  return soe;
}
}  // namespace

double KernelSoe::operator()(double t) const {
  double sum = 0.0;
  for (Eigen::Index j = 0; j < exponents.size(); ++j) sum += weights(j) * std::exp(-exponents(j) * t);
  return power == 1 ? t * sum : sum;
}

double kernel_soe_error(const KernelSoe& soe, Eigen::Index n_points) {
  if (n_points < 2) throw std::invalid_argument("n_points must be >= 2");
  const double l0 = std::log(soe.t_min), l1 = std::log(soe.t_max);
  const double g = std::tgamma(soe.alpha);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < n_points; ++i) {
    const double t = std::exp(l0 + (l1 - l0) * static_cast<double>(i) / static_cast<double>(n_points - 1));
    const double exact = std::pow(t, soe.alpha - 1.0) / g;
    worst = std::max(worst, std::abs(soe(t) - exact) / exact);
  }
  return worst;
}

KernelSoe fractional_kernel_soe(double alpha, double t_min, double t_max, double tol) {
  require_in_range(alpha, 0.0, 2.0, "alpha");
  require_positive(t_min, "t_min");
  require_positive(t_max, "t_max");
  if (!(t_max > t_min)) {
    throw std::invalid_argument("t_max must be > t_min, got t_min = " + detail::format_double(t_min) +
                                ", t_max = " + detail::format_double(t_max));
  }
  require_in_range(tol, 1e-14, 1e-2, "tol", true, true);
  if (alpha == 1.0) {
    KernelSoe soe;
    soe.alpha = 1.0;
    soe.t_min = t_min;
    soe.t_max = t_max;
    soe.tol = tol;
    soe.exponents = Eigen::VectorXd::Zero(1);
    soe.weights = Eigen::VectorXd::Ones(1);
    return soe;
  }
  double eta_scale = 1.5, shift = -1.5;
  for (int attempt = 0; attempt < 12; ++attempt) {
    KernelSoe soe = build(alpha, t_min, t_max, tol, eta_scale, shift);
    soe.measured_error = kernel_soe_error(soe);
    if (soe.measured_error <= tol) return soe;
    eta_scale *= 0.9;
    shift += 0.5;
  }
  throw std::domain_error("fractional_kernel_soe: could not reach tol = " + detail::format_double(tol) +
                          " for alpha = " + detail::format_double(alpha));
}

void exponential_moments(double z, double mu[3]) {
  if (z < 1.0) {
    // Series sum_n (-z)^n / (n! (n + k + 1)); 30 terms reach full precision for z < 1.
    for (int k = 0; k < 3; ++k) {
      double term = 1.0, sum = 0.0;
      for (int n = 0; n < 30; ++n) {
        sum += term / static_cast<double>(n + k + 1);
        term *= -z / static_cast<double>(n + 1);
      }
      mu[k] = sum;
    }
    return;
  }
  // Upward recurrence mu_k = (k mu_{k-1} - e^-z) / z is stable for z >= k.
  const double ez = std::exp(-z);
  mu[0] = -std::expm1(-z) / z;
  mu[1] = (mu[0] - ez) / z;
  mu[2] = (2.0 * mu[1] - ez) / z;
}

void validate_kernel_memory(double tol, Eigen::Index window, double horizon_steps) {
  require_in_range(tol, 1e-14, 1e-2, "tol", true, true);
  if (window < 1 || window > 100000) {
    throw std::invalid_argument("window must be in [1, 100000], got " + std::to_string(window));
  }
  require_finite(horizon_steps, "horizon_steps");
  if (!(horizon_steps >= 10.0 * static_cast<double>(window))) {
    throw std::invalid_argument("horizon_steps must be >= 10 * window, got " + detail::format_double(horizon_steps));
  }
}

}  // namespace fracpp
