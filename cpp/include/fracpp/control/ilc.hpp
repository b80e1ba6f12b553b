#pragma once
/// \file
/// Fractional-order iterative learning control (dissertation sec. 4.5.3, eqs. 4.61-4.62) for a
/// batch process that repeats a trial of N samples t_j = j dt from the same initial state.
///
/// Learning law (eq. 4.62 with R the PD^alpha-type update of Li, Chen & Ahn 2011, "Fractional-order
/// iterative learning control for fractional-order linear systems", Asian J. Control 13(1), and
/// Chen & Moore 2001, "On D^alpha-type iterative learning control", IEEE CDC): with the error
/// e_k = y_d - y_k of trial k shifted by the plant's dead time, e~_k(j) = e_k(j + shift),
///   u_{k+1} = Q[ (1 - beta) u_k + beta u_0 + Gamma_p e~_k + Gamma_d D^alpha e~_k ]
/// on the first N - shift samples (the last `shift` inputs cannot act within the trial and keep
/// (1 - beta) u_k + beta u_0). D^alpha is the Gruenwald-Letnikov derivative of the samples with its
/// lower terminal where the shifted error starts (dissertation eq. 2.8), Q an optional zero-phase
/// FIR filter (each row normalised to unit sum, so constants pass) and beta a forgetting factor towards the
/// first trial's input (Heinzinger et al. 1992). Optional input limits project u_{k+1} onto
/// [u_min, u_max]. P-type: Gamma_d = 0; D^alpha-type: Gamma_p = 0.
///
/// Convergence (lifted system). For a linear plant with Markov parameters h_0, h_1, ... at dt the
/// trial is y = G u with G lower-triangular Toeplitz; on the learnable samples the input error
/// u_k - u_d obeys d_{k+1} = M d_k with M = Q((1 - beta) I - L G_s), L the lower-triangular
/// Toeplitz matrix of the learning weights and G_s(i, j) = h_{i + shift - j}. Without Q and beta
/// (and with shift equal to the dead time) the tracking error obeys the same recursion, since
/// lower-triangular Toeplitz matrices commute: e~_{k+1} = (I - L G_s) e~_k exactly. ||M||_2 < 1
/// is monotone convergence and bounds the per-trial ratio; when G_s is lower triangular and there
/// is no Q filter, M is triangular with the single eigenvalue (1 - beta) - l_0 h_shift, and
/// |(1 - beta) - l_0 h_shift| < 1 is the necessary and sufficient condition for convergence: the
/// sampled form of the text's |1 - Gamma C B| < 1 (Li, Chen & Ahn 2011, thm 1; completed here for
/// sampled trials, a dead time and the P part, which the dissertation does not state).

#include <functional>
#include <limits>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "fracpp/lti/fotf.hpp"

namespace fracpp::control {

/// Options of an Ilc (validated by its constructor).
struct IlcOptions {
  double p_gain = 0.0;    ///< Gamma_p (finite; Gamma_p and Gamma_d not both 0)
  double d_gain = 0.0;    ///< Gamma_d (finite)
  double alpha = 1.0;     ///< order of D^alpha, in (0, 2]
  Eigen::Index shift = 0; ///< dead time in samples, in [0, N - 1]
  double forgetting = 0.0;  ///< beta in [0, 1)
  /// Zero-phase FIR Q filter, half of it: q_0 > 0, q_1.. >= 0 for lags +-1, +-2, ...; empty = none.
  Eigen::VectorXd q_filter;
  double u_min = -std::numeric_limits<double>::infinity();  ///< input limits, u_min < u_max
  double u_max = std::numeric_limits<double>::infinity();
  /// A trial whose RMS error exceeds divergence_ratio times the first trial's is reported as
  /// diverging (IlcStatus::diverged); > 1.
  double divergence_ratio = 1e3;
};

/// Run-time state of an Ilc after its last update().
struct IlcStatus {
  Eigen::Index trials = 0;      ///< updates done since reset()
  double first_error_rms = 0.0; ///< RMS of the whole error of the first trial
  double error_rms = 0.0;       ///< RMS of the last trial's error (all N samples)
  double error_max = 0.0;       ///< max |e| of the last trial
  bool diverged = false;        ///< error_rms > divergence_ratio * first_error_rms, or u not finite
  bool saturated = false;       ///< the last update hit an input limit
};

/// Real-time ILC block: construction allocates and validates, reset() returns to the first trial,
/// update() turns one trial's error into the next trial's input without allocating.
class Ilc {
 public:
  /// Throws std::invalid_argument / std::domain_error naming the parameter (n_samples < 1, dt <= 0,
  /// alpha outside (0, 2], shift outside [0, n_samples - 1], both gains 0, ...).
  Ilc(Eigen::Index n_samples, double dt, IlcOptions options);

  /// First trial again with u_0 = 0 (or the given u_0, n_samples finite values).
  void reset();
  void reset(const Eigen::Ref<const Eigen::VectorXd>& u0);

  /// Learning update after a trial: e_k = y_d - y_k of the trial just run with input(), n_samples
  /// values; writes u_{k+1} (n_samples) and makes it input(). Throws std::invalid_argument when
  /// e_k is not finite (naming the element). Does not allocate.
  void update(const double* e_k, double* u_next);
  /// The same on Eigen vectors (sizes checked).
  void update(const Eigen::Ref<const Eigen::VectorXd>& e_k, Eigen::Ref<Eigen::VectorXd> u_next);

  /// The input of the next trial.
  const Eigen::VectorXd& input() const { return u_; }
  /// l_j, j = 0..N-1: the update adds sum_j l_j e~(i - j); l = Gamma_p delta + Gamma_d dt^-alpha g
  /// with g the Gruenwald-Letnikov weights of alpha.
  const Eigen::VectorXd& learning_weights() const { return l_; }
  const IlcStatus& status() const { return status_; }
  /// What status() means, in words (allocates).
  std::string message() const;
  Eigen::Index n_samples() const { return n_; }
  double dt() const { return dt_; }
  const IlcOptions& options() const { return options_; }

 private:
  Eigen::Index n_;
  double dt_;
  IlcOptions options_;
  Eigen::VectorXd l_, u_, u0_, w_;
  IlcStatus status_;
};

/// The contraction of an ILC predicted from a plant model (see the file comment).
struct IlcConvergence {
  double first_markov = 0.0;  ///< h_shift, the first Markov parameter the learning acts through
  /// |(1 - beta) - l_0 h_shift|: the spectral radius of M when G_s is lower triangular and there is
  /// no Q filter (the sampled |1 - Gamma C B|).
  double scalar_factor = 0.0;
  double contraction = 0.0;   ///< ||M||_2, bound on the per-trial ratio
  bool triangular = false;    ///< G_s lower triangular (h_j = 0 for j < shift) and no Q filter
  bool converges = false;     ///< triangular ? scalar_factor < 1 : contraction < 1 (sufficient)
  bool monotone = false;      ///< contraction < 1
  /// The text's continuous-time condition |1 - Gamma_d C B| < 1 (Li, Chen & Ahn 2011, thm 1) for
  /// a plant D^alpha x = A x + B u, y = C x: it applies (text_applies) to a Fotf plant whose
  /// commensurate realization has the learning order alpha, D = 0 and C B != 0 (relative degree
  /// one in s^alpha) and to a law with d_gain != 0; text_factor = |1 - Gamma_d C B| (0 otherwise).
  bool text_applies = false;
  double text_factor = 0.0;
  std::string message;
};

/// The lifted iteration matrix M on the first N - shift samples, N = markov.size() (markov =
/// h_0..h_{N-1} including the dead time's zeros). Throws as Ilc's constructor does.
Eigen::MatrixXd ilc_iteration_matrix(const Eigen::Ref<const Eigen::VectorXd>& markov, double dt,
                                     const IlcOptions& options);

/// Convergence of the ILC on a plant given by its Markov parameters (N = markov.size()).
IlcConvergence ilc_convergence(const Eigen::Ref<const Eigen::VectorXd>& markov, double dt,
                               const IlcOptions& options);
/// Convergence on a Fotf plant, its Markov parameters from batch_markov_parameters(), and the
/// text's continuous-time condition where it applies.
IlcConvergence ilc_convergence(const Fotf& plant, Eigen::Index n_samples, double dt, const IlcOptions& options);

/// A linear trial of a Fotf plant from rest: y = G u. The delay-free part is its commensurate
/// pseudo state space stepped by FractionalStepper (the implicit fractional trapezoidal rule, the
/// input piecewise linear between samples and 0 one sample before the trial); the delay, a whole
/// number of samples, shifts the input. So the trial is exactly lower-triangular Toeplitz in its
/// Markov parameters. Throws std::invalid_argument / std::domain_error for a plant that is not
/// proper and commensurate, an unstable plant (a batch process must settle to rest between
/// trials: the identical initial condition of ILC) or a delay that is not whole samples.
class BatchPlant {
 public:
  BatchPlant(const Fotf& plant, double dt, Eigen::Index n_samples);
  /// One trial from rest; u and y have n_samples entries.
  void run(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> y);
  Eigen::Index n_samples() const { return n_; }
  Eigen::Index delay_samples() const { return delay_; }

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
  Eigen::Index n_, delay_;
};

/// h_0..h_{n-1}: the batch trial's response to a unit pulse at sample 0 (BatchPlant).
Eigen::VectorXd batch_markov_parameters(const Fotf& plant, double dt, Eigen::Index n_samples);

/// One trial of a batch process: writes y (n_samples) for the input u (n_samples), from the same
/// initial state every call.
using BatchProcess = std::function<void(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> y)>;

/// Options of run_ilc().
struct IlcRunOptions {
  double noise_std = 0.0;   ///< white Gaussian measurement noise added to y, >= 0
  unsigned long long seed = 0;
  Eigen::VectorXd u0;       ///< input of the first trial (empty: zeros)
};

/// Per-trial record of run_ilc(): row k of inputs / outputs / errors is trial k.
struct IlcRun {
  Eigen::VectorXd time, reference;
  Eigen::MatrixXd inputs, outputs, errors;
  Eigen::VectorXd error_rms, error_max;  ///< per trial, all samples
  Eigen::Index trials = 0;               ///< trials completed (rows)
  IlcStatus status;
  bool success = true;
  std::string message;
};

/// Runs `trials` trials of ILC on a batch process: trial k with input u_k, e_k = reference - y_k
/// (y_k with the measurement noise), then Ilc::update. Stops with success = false when the ILC
/// reports divergence or the process returns non-finite outputs (saying at which trial), keeping
/// the trials run. Throws std::invalid_argument for trials < 1 or bad sizes.
IlcRun run_ilc(const BatchProcess& process, const Eigen::Ref<const Eigen::VectorXd>& reference, Eigen::Index trials,
               double dt, const IlcOptions& options, const IlcRunOptions& run = {});
/// The same on a Fotf plant (BatchPlant).
IlcRun run_ilc(const Fotf& plant, const Eigen::Ref<const Eigen::VectorXd>& reference, Eigen::Index trials, double dt,
               const IlcOptions& options, const IlcRunOptions& run = {});

}  // namespace fracpp::control
