#pragma once
/// \file
/// Kernel compression: sum-of-exponentials (SOE) approximation of the Riemann-Liouville kernel
///   k(t) = t^(alpha-1) / Gamma(alpha),   t in [t_min, t_max],
/// in the form k(t) ~ t^m * sum_j w_j exp(-s_j t) (m = 0 for alpha <= 1, m = 1 for 1 < alpha < 2),
/// so that a history integral  int k(t - tau) f(tau) dtau  becomes a fixed set of exponential
/// modes, each obeying z' = -s_j z + f (Jiang, Zhang, Zhang & Zhang 2017, Commun. Comput. Phys.
/// 21, sec. 2; Baffet & Hesthaven 2017, SIAM J. Numer. Anal. 55; McLean 2018).

#include <Eigen/Core>

namespace fracpp {

/// t^power * sum_j weights(j) * exp(-exponents(j) * t), an approximation of
/// t^(alpha-1)/Gamma(alpha) with relative error at most `tol` on [t_min, t_max].
struct KernelSoe {
  double alpha = 0.5;
  int power = 0;               ///< m: 0 for alpha <= 1, 1 for 1 < alpha < 2
  double t_min = 0.0, t_max = 0.0, tol = 0.0;
  Eigen::VectorXd exponents;   ///< s_j >= 0
  Eigen::VectorXd weights;     ///< w_j > 0
  /// Measured max relative error on a logarithmic grid of [t_min, t_max] (set by the builder).
  double measured_error = 0.0;

  Eigen::Index size() const { return exponents.size(); }
  /// The approximation at t.
  double operator()(double t) const;
};

/// Builds the SOE by the trapezoidal rule on the integral representation
///   t^(-beta) = 1/Gamma(beta) int_R exp(-t e^x + beta x) dx,   beta = 1 - alpha + m in (0, 1)
/// (Jiang et al. 2017 eq. (2.6); McLean 2018 sec. 2): nodes x_j = j*eta, with the step eta from
/// the strip-of-analyticity error bound 2 cos(d)^(-beta) / (exp(2 pi d / eta) - 1) (d = pi/2 - 0.1),
/// the upper cut where exp(-t_min e^x) < tol/3, and the lower cut where the nodes left out, summed
/// exactly as geometric series, are replaced by one mode matching their first two moments in t
/// (relative error ~ (t_max e^x)^(2+beta)). The result is then checked on a logarithmic grid and the
/// step refined until the error is below `tol`. alpha = 1 gives the exact single mode s = 0, w = 1.
/// alpha in (0, 2), 0 < t_min < t_max, tol in [1e-14, 1e-2].
KernelSoe fractional_kernel_soe(double alpha, double t_min, double t_max, double tol);

/// Max relative error of `soe` against t^(alpha-1)/Gamma(alpha) at n_points logarithmically
/// spaced points of [t_min, t_max].
double kernel_soe_error(const KernelSoe& soe, Eigen::Index n_points = 2000);

/// Checks the options of a bounded-memory kernel (the stepper, the FO-PID block's kernel
/// realization, the extremum seeker's R-L operator): tol in [1e-14, 1e-2], window in [1, 100000]
/// exact intervals, horizon_steps >= 10 window. Throws std::invalid_argument naming the option.
void validate_kernel_memory(double tol, Eigen::Index window, double horizon_steps);

/// mu_k(z) = int_0^1 r^k e^(-z r) dr for k = 0, 1, 2 (z >= 0): the exact integrals of one
/// exponential mode against the two hat functions of a step, which the bounded-memory product
/// integration of the stepper and of the FO-PID block needs per mode.
void exponential_moments(double z, double mu[3]);

}  // namespace fracpp
