#pragma once
/// \file
/// Extremum seeking control (dissertation sec. 4.4, eqs. 4.40-4.47): the fractional-order
/// sliding-mode ESC (q in (0, 1); q = 1 is the integer-order SM-ESC), the classic sinusoidal
/// (perturbation) ESC, and the bounded-memory Riemann-Liouville integral of a held signal that
/// realizes the FO term D^(q-1) sgn(e) = I^(1-q) sgn(e). All three are real-time blocks:
/// construction validates and allocates, update() and reset() never allocate.

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace fracpp::control {

/// Options of HeldFractionalIntegral.
struct HeldFractionalIntegralOptions {
  double dt = 0.01;              ///< sampling time, > 0
  double alpha = 0.5;            ///< order of the integral, in [0, 1); 0 is the identity
  double tol = 1e-10;            ///< kernel compression tolerance, in [1e-14, 1e-2]
  Eigen::Index window = 16;      ///< intervals with exact weights, in [1, 100000]
  double horizon_steps = 1e9;    ///< compression accurate up to horizon_steps * dt, >= 10 window
};

/// Riemann-Liouville integral I^alpha of a signal held backward between samples (the sample x_n
/// taken at t_n = n dt is the value on (t_{n-1}, t_n]; x_0 covers nothing):
///   I^alpha x (t_n) = sum_{j=1}^{n} x_j [(t_n - t_{j-1})^alpha - (t_n - t_j)^alpha] / Gamma(alpha + 1),
/// exact for a piecewise-constant signal that switches at sample instants, so for a sign pattern it
/// is the sum of the closed forms of dissertation eq. 4.44, +-2 (t - t_s)^alpha / Gamma(alpha + 1)
/// per switch. The last `window` intervals use these weights, the older history the kernel
/// t^(alpha-1)/Gamma(alpha) compressed into exponential modes (fractional_kernel_soe, Jiang et al.
/// 2017; the interval integrals of a mode are exponential_moments), so the cost per sample is
/// constant and a run can last for hours. alpha = 0 returns the input.
class HeldFractionalIntegral {
 public:
  /// Throws std::invalid_argument / std::domain_error naming the parameter out of range.
  explicit HeldFractionalIntegral(const HeldFractionalIntegralOptions& options);
  /// Back to t = 0 with no history.
  void reset();
  /// Takes x_n (finite, else std::invalid_argument) and returns I^alpha x (t_n).
  double update(double x);
  Eigen::Index steps() const { return n_; }
  /// Exponential modes of the compressed history (0 for alpha = 0).
  Eigen::Index n_modes() const { return static_cast<Eigen::Index>(z_.size()); }
  /// Measured max relative error of the compressed kernel on [window dt, horizon_steps dt].
  double kernel_error() const { return kernel_error_; }
  const HeldFractionalIntegralOptions& options() const { return options_; }

 private:
  HeldFractionalIntegralOptions options_;
  std::vector<double> b_;      // exact weights of the last `window` intervals
  std::vector<double> ring_;   // the last window + 1 samples
  std::vector<double> decay_, gain_, weight_, z_;
  double kernel_error_ = 0.0;
  Eigen::Index n_ = 0;
};

/// Options of SlidingModeEsc, named as in dissertation eqs. 4.40-4.47.
struct SlidingModeEscOptions {
  double dt = 0.01;     ///< sampling time, > 0
  double q = 0.5;       ///< order of eq. 4.41, in (0, 1]; 1 is the integer-order SM-ESC
  double gamma0 = 1.0;  ///< switching period of the periodic switching function, > 0
  double gamma1 = 1.0;  ///< weight of e in tau, > 0
  double gamma2 = 1.0;  ///< weight of D^(q-1) sgn(e) in tau, >= 0
  double k_r1 = 0.0;    ///< cubic slope of the reference y_r (eq. 4.43), >= 0
  double k_r2 = 0.0;    ///< linear slope of the reference y_r (eq. 4.43), >= 0
  double y_r0 = 0.0;    ///< y_r(0): above the estimated upper bound of the optimum (Remark 1)
  /// Saturation of y_r (the proof of Theorem 10 allows a saturated y_r); inf: none.
  double y_r_max = std::numeric_limits<double>::infinity();
  // The modulation function of Theorem 9 (eq. 4.47):
  //   rho(t) = [gamma1 h_bar f_tilde + gamma1 h_bar^2 + gamma1 k_r2 + gamma2 varpi
  //             + ||y_t|| exp(-alpha1 t)] / k_min + alpha.
  double h_bar = 0.0;    ///< bound of |h'| (Assumption 3), >= 0
  double f_tilde = 0.0;  ///< bound of |f| (eta_1(2|x|) + psi_1), >= 0
  double varpi = 0.0;    ///< bound of |D^q sgn(e)| over the run, >= 0
  double k_min = 1.0;    ///< lower bound k of |k| = gamma1 |h' g| outside D_rho, > 0
  double alpha = 1.0;    ///< constant term of rho, > 0
  double alpha1 = 1.0;   ///< decay rate of the ||y_t|| term, > 0
  double u0 = 0.0;       ///< initial output (the process input at t = 0)
  double u_min = -std::numeric_limits<double>::infinity();  ///< output limits (the integrator clamps)
  double u_max = std::numeric_limits<double>::infinity();
  double tol = 1e-10;            ///< kernel compression tolerance of I^(1-q)
  Eigen::Index window = 16;      ///< exact intervals of I^(1-q)
  double horizon_steps = 1e9;    ///< I^(1-q) accurate up to horizon_steps * dt
};

/// Fractional-order sliding-mode extremum seeking (maximum seeking), dissertation eqs. 4.40-4.43
/// with the modulation function of Theorem 9 (Yin, Chen & Zhong 2014, Automatica 50):
///   y_r = min(k_r1 t^3 + k_r2 t + y_r0, y_r_max),  e = y - y_r,
///   tau = gamma1 e + gamma2 I^(1-q) sgn(e)   (D^(q-1) = I^(1-q), Riemann-Liouville, eq. 4.41),
///   v = rho(t) tanh(sin(pi tau / gamma0))    (eq. 4.40 with the tanh of the proof, eq. 4.48),
///   u' = v                                  (the plant's integrator of eq. 4.39, f = 0, g = 1),
/// so the block drives a static map y = h(u) (or a process whose input is u); u is clamped to
/// [u_min, u_max]. Eq. 4.47 prints rho tanh^2(sin(pi tau / gamma0)) on its left side, which would
/// make rho singular on the sliding manifolds tau = l gamma0; as in Yin et al. 2014 the right
/// side is rho itself. ||y_t|| is the running maximum of |y|. I^(1-q) sgn(e) is the
/// HeldFractionalIntegral of the samples of sgn(e) (exact for switches at sample instants, eq.
/// 4.44), so the block runs for hours at constant cost; q = 1 gives sgn(e) itself.
class SlidingModeEsc {
 public:
  /// Throws std::invalid_argument / std::domain_error naming the parameter: q outside (0, 1],
  /// gamma0, gamma1, k_min, alpha, alpha1 <= 0, gamma2, k_r1, k_r2, h_bar, f_tilde, varpi < 0,
  /// u_min >= u_max or u0 outside them, dt <= 0, kernel options out of range.
  explicit SlidingModeEsc(const SlidingModeEscOptions& options);
  /// Back to t = 0, u = u0, no history.
  void reset();
  /// One sample: the measurement y(t_n), t_n = n dt (the response to the previous output) in,
  /// the next process input u(t_{n+1}) = u(t_n) + dt v(t_n) out. Non-finite y throws
  /// std::invalid_argument with the state unchanged.
  double update(double y);
  /// update() over a whole array of measurements into `output` (same length).
  void run(const Eigen::Ref<const Eigen::VectorXd>& measurement, Eigen::Ref<Eigen::VectorXd> output);

  double output() const { return u_; }          ///< the present process input
  double time() const { return t_; }            ///< t of the last update
  double reference() const { return y_r_; }     ///< y_r of the last update
  double error() const { return e_; }           ///< e of the last update
  double fractional_term() const { return i_; } ///< I^(1-q) sgn(e) of the last update
  double tau() const { return tau_; }           ///< tau of the last update
  double rho() const { return rho_; }           ///< rho of the last update
  double velocity() const { return v_; }        ///< v = u' of eq. 4.40 of the last update
  Eigen::Index steps() const { return n_; }
  Eigen::Index n_modes() const { return integral_.n_modes(); }
  double dt() const { return options_.dt; }
  const SlidingModeEscOptions& options() const { return options_; }

 private:
  SlidingModeEscOptions options_;
  HeldFractionalIntegral integral_;
  double rho_const_ = 0.0;
  double u_ = 0.0, t_ = 0.0, y_r_ = 0.0, e_ = 0.0, i_ = 0.0, tau_ = 0.0, rho_ = 0.0, v_ = 0.0, y_norm_ = 0.0;
  Eigen::Index n_ = 0;
};

/// Options of SinusoidalEsc (Krstic & Wang 2000, Automatica 36; Ariyur & Krstic 2003, ch. 1).
struct SinusoidalEscOptions {
  double dt = 0.01;       ///< sampling time, > 0
  double a = 1.0;         ///< dither amplitude, > 0
  double omega = 1.0;     ///< dither frequency (rad/s), in (0, pi/dt)
  double omega_h = 0.1;   ///< high-pass (washout) corner (rad/s), > 0
  double omega_l = 1.0;   ///< low-pass corner (rad/s), > 0; inf: no low-pass
  double k = 1.0;         ///< integrator gain, nonzero: > 0 seeks a maximum, < 0 a minimum
  double phase = 0.0;     ///< demodulation phase lag (rad), finite
  double u0 = 0.0;        ///< initial estimate theta(0)
  double u_min = -std::numeric_limits<double>::infinity();  ///< limits of the estimate theta
  double u_max = std::numeric_limits<double>::infinity();
};

/// Classic sinusoidal (perturbation) extremum seeking, discretized sample by sample (t_n = n dt,
/// c_h = 1 - exp(-omega_h dt), c_l = 1 - exp(-omega_l dt), c_l = 1 for omega_l = inf):
///   eta_n = y_n - w_n,  w_{n+1} = w_n + c_h eta_n      (washout, w_0 = y_0)
///   xi_n = eta_n sin(omega t_n - phase)                (demodulation)
///   zeta_n = zeta_{n-1} + c_l (xi_n - zeta_{n-1})      (low-pass, zeta_{-1} = 0)
///   theta_{n+1} = clamp(theta_n + k dt zeta_n)         (integrator, theta_0 = u0)
///   u_n = theta_{n+1} + a sin(omega t_{n+1})           (the output: estimate plus dither).
class SinusoidalEsc {
 public:
  /// Throws std::invalid_argument / std::domain_error naming the parameter out of range.
  explicit SinusoidalEsc(const SinusoidalEscOptions& options);
  void reset();
  /// One sample: y_n in, u_n out. Non-finite y throws std::invalid_argument, state unchanged.
  double update(double y);
  /// update() over a whole array of measurements into `output` (same length).
  void run(const Eigen::Ref<const Eigen::VectorXd>& measurement, Eigen::Ref<Eigen::VectorXd> output);
  double output() const { return u_; }
  double estimate() const { return theta_; }   ///< theta, the estimate of the optimum
  double gradient() const { return zeta_; }    ///< zeta, the demodulated, filtered gradient signal
  Eigen::Index steps() const { return n_; }
  double dt() const { return options_.dt; }
  const SinusoidalEscOptions& options() const { return options_; }

 private:
  SinusoidalEscOptions options_;
  double c_h_ = 0.0, c_l_ = 1.0;
  double w_ = 0.0, zeta_ = 0.0, theta_ = 0.0, u_ = 0.0;
  Eigen::Index n_ = 0;
};

/// A generic ESC run: y_n = process(u_n), u_{n+1} = esc.update(y_n), u_0 = the block's output.
struct EscResponse {
  Eigen::VectorXd time, inputs, outputs;
  bool success = true;
  std::string message;
};
/// Drives `process` (any y = h(u), or a live source's step) for `steps` samples. A non-finite
/// process output stops the run: success = false, the arrays end at the last finite sample.
EscResponse run_esc(const std::function<double(double)>& process, SlidingModeEsc& esc, Eigen::Index steps);
EscResponse run_esc(const std::function<double(double)>& process, SinusoidalEsc& esc, Eigen::Index steps);

}  // namespace fracpp::control
