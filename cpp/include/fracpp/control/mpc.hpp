#pragma once
/// \file
/// Model predictive control of MIMO processes on a discrete prediction model (control/mpc_model.hpp),
/// dissertation sec. 4.3: the cost of eq. 4.36 with input and move weights, the constraints of
/// eq. 4.37 (input and input-rate bounds hard, output bounds soft), a condensed formulation solved
/// by NLopt with analytic gradients, and a real-time block `step(y_measured, reference) -> u`.
///
/// Prediction at sample k (the measurement y(k) is taken before u(k) is applied):
///   xi(k+j+1) = A xi(k+j) + B v(u(k+j)),   y(k+j) = C xi(k+j) + D v(u(k+j)) + d,   j = 1..Np,
/// with moves blocked after Nu (u(k+j) = u(k+Nu-1) for j >= Nu) and d the disturbance estimate.
/// Cost (eq. 4.36 plus input and move weights, W diagonal per channel):
///   J = sum_{j=1..Np} (y(k+j) - r(k+j))' W_y (y(k+j) - r(k+j))
///     + sum_{j=0..Np-1} (u(k+j) - u_target)' W_u (u(k+j) - u_target)
///     + sum_{j=0..Nu-1} du(k+j)' W_du du(k+j)
///     + sum_{j=1..Np} sum_i (rho eps_i(k+j)^2 + rho1 eps_i(k+j)),
/// du(k) = u(k) - u(k-1) (the last applied input), rho = slack_weight, rho1 = slack_linear_weight
/// (default 0). Constraints (eq. 4.37), per channel:
///   u_min <= u(k+j) <= u_max,  du_min <= du(k+j) <= du_max  (hard),
///   y_min - eps_i(k+j) <= y_i(k+j) <= y_max + eps_i(k+j), eps >= 0  (soft: one slack per bounded
///   output and sample, eliminated: eps = max(0, y - y_max, y_min - y)).
/// The quadratic slack penalty keeps the cost convex and continuously differentiable, so the same
/// smooth solvers apply and the problem is never infeasible; it is not an exact penalty: at the
/// optimum a bound that binds is exceeded by about multiplier / (2 rho) (raise slack_weight to
/// tighten it). A linear (exact) slack term was tried first: its large multipliers and the shared
/// slack of all samples made SLSQP's line search stall on about half the soft-constrained cases.
/// The active-set path (MpcSolver, control/qp.hpp) solves this same cost exactly: the slacks
/// become QP variables s(j, i) >= 0 with rho s^2 + rho1 s in the cost and one linear row per
/// bounded output and sample, so the optimum of the slack-penalized problem is reached to rounding.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <chrono>
#include <limits>
#include <memory>
#include <vector>

#include "fracpp/control/mpc_model.hpp"
#include "fracpp/control/qp.hpp"

struct nlopt_opt_s;

namespace fracpp {
namespace control {

/// What the measured outputs feed (offset-free tracking).
enum class MpcDisturbance {
  /// d = y_measured - y_model held over the horizon: zero steady-state error under a constant
  /// output disturbance or a model error, for stable plants (the classic DMC estimate).
  constant_output,
  none,  ///< d = 0: the prediction is the model driven by the applied inputs (open loop)
};

/// The NLopt algorithm of a step whose only constraints are the input bounds.
enum class MpcBoundSolver {
  lbfgs,   ///< NLOPT_LD_LBFGS (bound-constrained limited-memory BFGS)
  ccsaq,   ///< NLOPT_LD_CCSAQ (conservative convex separable quadratic approximations)
};

/// The solver of a step whose unconstrained optimum violates a constraint.
enum class MpcSolver {
  /// active_set for the linear input map, nlopt for split_sign (Python "auto")
  automatic,
  /// The condensed QP by DenseQp (Goldfarb-Idnani 1983; control/qp.hpp), exact: input bounds as
  /// bounds, rate bounds as rows, soft output bounds as slack variables (linear input map only).
  active_set,
  nlopt,  ///< NLopt as described in the file comment (LD_SLSQP / the bound solver)
};

/// Options of an Mpc: horizons, weights (vectors, one entry per channel; empty = default),
/// bounds (empty = unbounded, entries may be +-inf), solver limits.
struct MpcOptions {
  int Np = 10;  ///< prediction horizon (samples), >= 1
  int Nu = 2;   ///< control horizon (free moves), 1 <= Nu <= Np
  Eigen::VectorXd wy;        ///< output weights (ny, >= 0); default ones
  Eigen::VectorXd wu;        ///< input weights (m, >= 0); default zeros
  Eigen::VectorXd wdu;       ///< move weights (m, >= 0); default 0.1 (MATLAB's MPC default)
  Eigen::VectorXd u_target;  ///< input target of W_u (m); default zeros
  Eigen::VectorXd u_min, u_max, du_min, du_max, y_min, y_max;
  /// Weight rho of the squared output slacks (see the file comment), > 0.
  double slack_weight = 1e4;
  /// Weight of a linear term on the output slacks, sum_j sum_i eps_i(k+j), >= 0: above the largest
  /// multiplier of a binding output bound it makes the penalty exact (no bound exceeded when the
  /// hard constraints allow meeting it). Exact in the active-set QP; NLopt sees a cost whose
  /// gradient jumps at a bound (slower, see the file comment). Default 0 (squared slacks only).
  double slack_linear_weight = 0.0;
  MpcDisturbance disturbance = MpcDisturbance::constant_output;
  MpcBoundSolver bound_solver = MpcBoundSolver::lbfgs;
  MpcSolver solver = MpcSolver::automatic;
  /// Wall-clock budget of one step's solve in seconds (NLopt maxtime, or DenseQp's time limit);
  /// inf = none.
  double time_budget = std::numeric_limits<double>::infinity();
  /// NLopt maxeval (objective evaluations) per step, or DenseQp's active-set changes, >= 1
  int max_iterations = 2000;
  double tolerance = 1e-12;   ///< relative tolerance on the cost and the decision variables
};

/// Outcome of a step's solve.
enum class MpcSolveStatus {
  /// NLopt met its tolerances, the QP is optimal, or the unconstrained optimum was feasible
  converged,
  /// max_iterations reached: the best feasible iterate is applied (with the active-set solver,
  /// whose iterates are not primal feasible, the shifted plan projected on the bounds)
  iteration_limit,
  time_budget,      ///< time_budget reached: the best feasible iterate is applied (as iteration_limit)
  roundoff_limited, ///< NLopt stopped on roundoff, usually at the optimum: its iterate is applied
  fallback,         ///< the solver failed or produced a non-finite plan: the shifted plan, projected
  not_solved,       ///< no step yet
};

/// Status of the last step (no allocation: the message is a static string).
struct MpcStatus {
  bool success = false;  ///< converged or roundoff_limited
  MpcSolveStatus status = MpcSolveStatus::not_solved;
  /// objective evaluations of NLopt, active-set changes of DenseQp (0 for the closed-form path)
  int iterations = 0;
  double cost = 0.0;                ///< J of the applied plan (the file comment's cost)
  double constraint_violation = 0;  ///< largest violation of the hard constraints (input, rate)
  double output_violation = 0;      ///< largest slack: the soft output bounds exceeded by
  double solve_time = 0.0;          ///< seconds spent in the step's solve
  int nlopt_result = 0;             ///< NLopt's return code (0 when NLopt was not called)
  bool active_set = false;          ///< the step was solved by the active-set QP (DenseQp)
  const char* message = "no step yet";
};

/// Model predictive controller (see the file comment; dissertation sec. 4.3, eqs. 4.36-4.37).
///
/// Construction condenses the prediction (free response F xi and forced response G of the blocked
/// inputs), and for the linear input map the fixed Hessian H = G' W_y G + W_u + W_du (Cholesky
/// factored); a step only forms the linear term. A step first tries the unconstrained optimum
/// (one Cholesky solve, exact); when it violates a constraint, NLopt solves the condensed problem
/// from the shifted previous plan: LD_SLSQP when rate bounds apply, in whitened variables
/// x = L' U (H = L L', so its quasi-Newton start is the exact Hessian) on a working set of the
/// constraints (SLSQP's cost grows with their number; violated ones are added until none is);
/// otherwise the bound solver in variables scaled by sqrt(diag H). The split_sign map makes the cost piecewise quadratic; it is
/// solved as such (the gradient follows the sign of each input, one-sided at u = 0), from two
/// starts (the shifted plan and u = 0); the result is a local optimum, not certified global.
///
/// With MpcSolver::active_set (the default for linear models), a step that needs a solver solves
/// the condensed QP exactly by DenseQp in the variables [U; slacks], warm-started from the previous
/// step's active set; it allocates nothing. The model update and the free response use sparse
/// products (Eigen::SparseMatrix, built at construction) when A or F has at most a quarter of
/// its entries nonzero (the block-diagonal kernel models of mpc_model_from_tf_matrix).
///
/// Allocation: step() allocates nothing itself (checked by counting operator new in the test);
/// NLopt's C code allocates with malloc when it is called: nlopt_optimize's work arrays (SLSQP's,
/// Luksan's LBFGS's, CCSA's workspaces) and, with rate bounds, the working set's constraint
/// record (nlopt_add_inequality_mconstraint); no option avoids it. Steps whose unconstrained
/// optimum is feasible do not call NLopt and allocate nothing at all.
class Mpc {
 public:
  /// Throws std::invalid_argument naming the parameter: model (MpcModel::validate), Np, Nu,
  /// weight sizes or negative/non-finite entries, a Hessian that is not positive definite
  /// ("wy, wu, wdu"), an input that does not reach the outputs within Np ("Np"), u_min > u_max,
  /// du_min >= 0 or du_max <= 0 (the input could not be held), y_min > y_max, NaN bounds.
  Mpc(const MpcModel& model, const MpcOptions& options);
  ~Mpc();
  Mpc(const Mpc&) = delete;
  Mpc& operator=(const Mpc&) = delete;

  /// One sample: the measured outputs (ny) and the reference, ny x 1 (held over the horizon) or
  /// ny x Np (preview: column j-1 is r(k+j)); returns u(k) (m), valid until the next call.
  /// Throws std::invalid_argument only for wrong sizes; numerical failures and non-finite
  /// measurements are reported in status() (a non-finite y holds the disturbance estimate; a
  /// non-finite reference applies the fallback plan).
  const Eigen::VectorXd& step(const Eigen::Ref<const Eigen::VectorXd>& y_measured,
                              const Eigen::Ref<const Eigen::MatrixXd>& reference);

  /// Back to the initial state: model state x0 (n_states; empty = zeros), last input u0 (m;
  /// empty = zeros projected on the bounds; otherwise it must lie within [u_min, u_max]).
  void reset(const Eigen::Ref<const Eigen::VectorXd>& x0 = Eigen::VectorXd(),
             const Eigen::Ref<const Eigen::VectorXd>& u0 = Eigen::VectorXd());

  const MpcStatus& status() const { return status_; }
  /// Outputs y(k+1..k+Np) predicted by the last step's plan (ny x Np; allocates).
  Eigen::MatrixXd predicted_outputs() const;
  /// Inputs u(k..k+Np-1) of the last step's plan (m x Np, blocked after Nu; allocates).
  Eigen::MatrixXd planned_inputs() const;
  /// Model state (the next step's xi(k)) and the last disturbance estimate.
  const Eigen::VectorXd& state() const { return x_; }
  const Eigen::VectorXd& disturbance() const { return d_; }
  const Eigen::VectorXd& last_input() const { return u_prev_; }
  const MpcModel& model() const { return model_; }
  const MpcOptions& options() const { return opt_; }
  Eigen::Index n_inputs() const { return m_; }
  Eigen::Index n_outputs() const { return ny_; }
  /// The decision variables of the solver: the m Nu free inputs.
  Eigen::Index n_variables() const { return nz_; }

 private:
  struct Callbacks;
  double cost_and_gradient(const double* z, double* grad);
  void constraints(double* result, const double* z, double* grad);
  void input_map(const double* u, Eigen::VectorXd& v_stack) const;
  void residual(const double* u);  // fills yhat_ = F xi + d + G v(U) (without the reference)
  void from_solver(const double* x, Eigen::VectorXd& z) const;
  void to_solver(const Eigen::VectorXd& z, double* x) const;
  int solve_working_set(std::chrono::steady_clock::time_point t0, double& f);
  double soft_violation(const double* z);  // largest excess over the output bounds
  void project(double* z);         // hard constraints by sequential clamping
  double hard_violation(const double* z) const;
  void start_plan(bool shifted);   // the (shifted) previous plan, projected, into zstart_

  MpcModel model_;
  MpcOptions opt_;
  Eigen::Index n_, m_, ny_, nv_, Np_, Nu_, nu_, nz_, nrate_;
  bool split_;
  // Condensed prediction: Y = F xi + 1 d + G V, V the blocked model inputs (Nu nv).
  Eigen::MatrixXd F_, G_, Gp_, Gm_;  // Gp_/Gm_: the columns of the positive/negative part (split)
  Eigen::VectorXd wyb_, wub_, wdub_, utb_;  // stacked: wy over Np, wu x multiplicity, wdu per move, u_target
  Eigen::MatrixXd H_, GtW_;           // linear map: Hessian and G' W_y
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd scale_;             // variable scaling (solver sees scale .* z)
  Eigen::VectorXd lb_, ub_;           // bounds of z (unscaled) and scaled copies
  Eigen::VectorXd lbs_, ubs_;
  struct Bound {
    Eigen::Index channel;  // input (rate) or output channel
    double sign;           // +1: upper bound, -1: lower bound
    double value;
  };
  std::vector<Bound> rate_, soft_;  // finite rate bounds (per move) and output bounds (per sample)
  std::vector<Bound> ubound_;       // input bounds as constraints (whitened variables only)
  // Active-set path: QP in [U; s] (s: one slack per soft bound and sample), rows rate then soft.
  std::unique_ptr<DenseQp> qp_;
  Eigen::VectorXd qf_, qb_, qlb_, qub_;
  std::vector<int> warm_;  // the QP's active set shifted by one step (capacity reserved)
  void solve_active_set(std::chrono::steady_clock::time_point t0, MpcStatus& st);
  // Sparse copies of A and F when sparse enough (empty otherwise).
  Eigen::SparseMatrix<double, Eigen::RowMajor> As_, Fs_;
  bool sparse_A_ = false, sparse_F_ = false;
  Eigen::Index nbound_ = 0, nc_ = 0;
  bool whiten_ = false;             // SLSQP in x = L' U (linear map with constraints)
  Eigen::MatrixXd Lt_, Tu_;         // L' and its inverse
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Jx_;  // constraint Jacobian in x
  Eigen::VectorXd call_;            // all constraint values (working-set solve)
  std::vector<int> work_;           // the working set given to SLSQP (capacity reserved)
  std::vector<char> in_work_, active_;
  nlopt_opt_s* solver_ = nullptr;
  int evaluations_ = 0;
  double c0_ = 0.0;  // constant of the linear map's cost U'HU + 2 g'U + c0 at the current step
  // Run-time state and scratch (sized at construction).
  Eigen::VectorXd x_, d_, u_prev_, u_out_, x_solve_;
  Eigen::VectorXd R_, base_, yhat_, e_, w_, g_, vstack_, gp_, gm_;
  Eigen::VectorXd z_, zstart_, zsol_, zalt_, xs_, gs_;
  Eigen::VectorXd tol_;
  bool have_plan_ = false;
  MpcStatus status_;
};

}  // namespace control
}  // namespace fracpp
