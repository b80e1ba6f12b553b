#pragma once
/// \file
/// Real-time stepper for Caputo FODE models: advances a FodeModel one sample at a time with the
/// input known at that sample, with exact ("full") or bounded ("bounded") memory of the past.
///
/// Discretization (both modes): the Volterra form x(t) = T0(t) + int_0^t k(t - tau) f(tau) dtau,
/// k(t) = t^(alpha-1)/Gamma(alpha), T0(t) = x0 + t dx0 (dx0 only for alpha > 1), with f replaced
/// by its piecewise-linear interpolant over the samples: the implicit fractional trapezoidal rule
/// (product integration; Diethelm, Ford & Freed 2002, Nonlinear Dyn. 29, eq. (3.3); Garrappa 2015
/// "Trapezoidal methods for fractional differential equations", Math. Comput. Simul. 110).
/// "bounded": the last `window` intervals keep those exact weights; the older history is the
/// kernel compressed into exponential modes (soe.hpp), each integrated exactly over dt for the
/// piecewise-linear f (Jiang et al. 2017 sec. 3; Baffet & Hesthaven 2017), so per-step cost and
/// memory do not depend on the number of steps. The difference to "full" is bounded by the kernel
/// tolerance times the history integral of |f|.

#include <Eigen/Core>
#include <Eigen/LU>
#include <memory>
#include <string>
#include <vector>

#include "fracpp/solvers/model.hpp"
#include "fracpp/solvers/soe.hpp"

namespace fracpp {

enum class StepperMemory { full, bounded };

/// Options of FractionalStepper (validated by its constructor).
struct StepperOptions {
  StepperMemory memory = StepperMemory::bounded;
  /// Relative tolerance of the kernel compression, in [1e-14, 1e-2] (bounded only).
  double tol = 1e-8;
  /// Intervals treated with exact weights before the compressed history, in [1, 100000].
  Eigen::Index window = 8;
  /// The compression is accurate to `tol` for times up to horizon_steps * dt (>= 10 * window);
  /// beyond, its error grows slowly. Each decade costs ~5 modes per state.
  double horizon_steps = 1e8;
  /// Newton iterations per step for nonlinear models, in [1, 1000].
  int max_iterations = 50;
  /// Newton stops when max |dx| <= newton_tol (1 + max |x|); in [1e-15, 1e-3].
  double newton_tol = 1e-12;
};

/// One bounded-memory step of a linear model as a linear map, exported by
/// FractionalStepper::linear_recurrence(): s(n+1) = F s(n) + G u(n+1), with the stepper's whole
/// state after step n stacked as
///   s = [x_n; f_n; f_(n-1); ...; f_(n-window); z modes of state 0, y modes of state 0 (power 1
///        only), ..., of state n_states - 1]
/// (f_j = A x_j + B u_j, the samples of the product-integration window; the modes of soe.hpp).
/// The modes are advanced at every step, so the map is time-invariant: from s = 0 it reproduces a
/// stepper started at rest whose first input sample is 0 (then f_0 = 0 and the stepper's start-up
/// branches add nothing), to rounding.
struct StepperRecurrence {
  Eigen::MatrixXd F, G;
  Eigen::Index n_states = 0;  ///< the model's states: rows 0..n_states-1 of s are x_n
};

/// Fixed-step real-time integrator of D^alpha_i x_i = f_i(t, x, u), y = g(t, x, u).
/// The k-th call to step() (k = 0, 1, ...) takes u(t_k), t_k = k dt, and returns y(t_k); the
/// first call returns the output at the initial state. Linear models (FodeModel::is_linear())
/// use a precomputed inverse of (I - diag(gamma) A) (implicit, stable for stiff plants);
/// nonlinear ones Newton's method with the model's Jacobian or finite differences.
/// Memory "bounded" allocates only at construction (step() and reset() never allocate;
/// reset(x0) without dx0 makes one small temporary); "full" grows its history (amortised
/// doubling) and costs O(k) per step: it is the reference.
/// A step whose state is not finite or whose Newton iteration does not converge throws
/// std::runtime_error (saying which step and why), leaves the state at the last good sample and
/// marks the stepper failed() until reset().
class FractionalStepper {
 public:
  /// The stepper shares ownership of `model`. Throws std::invalid_argument / std::domain_error
  /// naming the parameter (dt <= 0, options out of range, null model).
  FractionalStepper(std::shared_ptr<const FodeModel> model, double dt, StepperOptions options = {});

  /// Advances one sample: u = u(t_k) (n_inputs), writes y(t_k) (n_outputs). Does not allocate
  /// (bounded memory). Throws std::invalid_argument on wrong sizes or non-finite u.
  void step(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> y);
  /// Convenience overload returning y (allocates the result).
  Eigen::VectorXd step(const Eigen::Ref<const Eigen::VectorXd>& u);
  /// Block run: u is n_inputs x n_steps, returns n_outputs x n_steps (continues from the current
  /// state; call reset() first for a fresh run).
  Eigen::MatrixXd run(const Eigen::Ref<const Eigen::MatrixXd>& u);

  /// Back to t = 0 with zero initial state (or x0, and dx0 for orders above 1).
  void reset();
  void reset(const Eigen::Ref<const Eigen::VectorXd>& x0);
  void reset(const Eigen::Ref<const Eigen::VectorXd>& x0, const Eigen::Ref<const Eigen::VectorXd>& dx0);

  /// x(t_k) after the last step (the initial state before the first).
  const Eigen::VectorXd& state() const { return x_; }
  /// Number of steps taken since the last reset; the next step is at t = steps_taken() * dt.
  Eigen::Index steps_taken() const { return n_; }
  double dt() const { return dt_; }
  StepperMemory memory() const { return options_.memory; }
  const StepperOptions& options() const { return options_; }
  const FodeModel& model() const { return *model_; }
  /// Total number of exponential modes (summed over the states; 0 for full memory).
  Eigen::Index n_modes() const;
  /// The kernel compression of state i (bounded memory only).
  const KernelSoe& kernel(Eigen::Index state) const;
  /// Bytes of per-step state kept (history samples and modes); constant for bounded memory.
  std::size_t memory_bytes() const;
  /// The step of a linear model (LinearFodeModel) with bounded memory as a linear map (see
  /// StepperRecurrence); the same weights, modes and implicit solve that step() uses. Throws
  /// std::invalid_argument for full memory or a nonlinear model.
  StepperRecurrence linear_recurrence() const;
  bool failed() const { return failed_; }
  const std::string& message() const { return message_; }

 private:
  struct StateKernel {
    double alpha = 0.5;
    double gamma = 0.0;              // dt^alpha b_0: weight of f_n
    // Modes (bounded): z <- e z + p f_old + q f_new, and for power 1 also
    // y <- e (y + dt z) + p2 f_old + q2 f_new; history = sum wz z + wy y.
    int power = 0;
    Eigen::ArrayXd e, p, q, p2, q2, wz, wy, z, y;
    KernelSoe soe;
  };

  void check_step_arguments(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Index y_size) const;
  void ensure_full_capacity(Eigen::Index samples);
  void compute_weights(Eigen::Index samples);
  double fsample(Eigen::Index j, Eigen::Index i) const;
  void advance_modes();
  void fail(const std::string& why);
  bool solve_nonlinear(double t, const Eigen::Ref<const Eigen::VectorXd>& u);

  std::shared_ptr<const FodeModel> model_;
  double dt_;
  StepperOptions options_;
  Eigen::Index ns_, ni_, no_;
  bool linear_;
  std::vector<StateKernel> kernels_;
  Eigen::MatrixXd fhist_;   // f samples: ring of window+1 columns (bounded) or all (full)
  // Column j: dt^alpha_i * product-integration weight b_j of each state (wb_), and the weight of
  // f_0 when nothing is cut, dt^alpha_i (b_j + c_j) (we_); one column per lag keeps the history sum
  // contiguous in memory.
  Eigen::MatrixXd wb_, we_;
  Eigen::Index n_ = 0;      // steps taken
  Eigen::VectorXd x0_, dx0_, x_, r_, fx_, xnew_, work_, work2_;
  // Linear models: x_n = m_inv (r + gamma B u) = m_inv r + g u.
  Eigen::MatrixXd m_inv_, g_;
  // Nonlinear models.
  Eigen::MatrixXd jac_, newton_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  Eigen::VectorXd dx_, res_;
  bool failed_ = false;
  std::string message_;
};

}  // namespace fracpp
