#pragma once
/// \file
/// A dense strictly convex quadratic program with a fixed Hessian,
///   min 1/2 x' H x + f' x   subject to   A x <= b,   lb <= x <= ub,
/// solved by the dual active-set method of Goldfarb and Idnani (1983, "A numerically stable dual
/// method for solving strictly convex quadratic programs", Math. Programming 27, 1-33): it starts
/// from the unconstrained minimum -H^-1 f, adds a violated constraint at each iteration (dropping
/// active ones whose multiplier would turn negative) and keeps the factorization of the active set
/// as their J = L^-T Q and upper-triangular R (H = L L', L^-1 N_active = Q [R; 0]), updated by
/// Givens rotations in O(n^2) per change. Every iterate is dual feasible; the method terminates
/// finitely at the optimum or proves the constraints infeasible.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <limits>
#include <vector>

namespace fracpp {
namespace control {

/// Outcome of DenseQp::solve.
enum class DenseQpStatus {
  optimal,          ///< KKT conditions hold (primal feasible to the tolerance, multipliers >= 0)
  infeasible,       ///< the constraints have no common point (Goldfarb-Idnani step 2(c)(i))
  iteration_limit,  ///< max_iterations active-set changes without finishing: x is not feasible
  time_limit,       ///< the solve's time limit was reached: x is not feasible
  not_solved,       ///< no solve yet
};

/// Options of a DenseQp.
struct DenseQpOptions {
  int max_iterations = 1000;  ///< active-set changes (additions and drops) per solve, >= 1
  /// A constraint counts as violated when its residual exceeds this times max(1, |b_i|), >= 0.
  double feasibility_tolerance = 1e-12;
  /// Try the constraints of the previous solve's active set first (when violated): valid in any
  /// order (the method may add any violated constraint) and usually the final set of the next
  /// solve of a receding-horizon problem.
  bool warm_start = true;
};

/// Result of DenseQp::solve (sized at construction; solve() overwrites it without allocating).
/// Constraint indices: k < m is row k of A; m + j the lower bound of x_j; m + n + j its upper bound.
struct DenseQpResult {
  bool success = false;  ///< status == optimal
  DenseQpStatus status = DenseQpStatus::not_solved;
  int iterations = 0;        ///< active-set changes (additions and drops)
  double objective = 0.0;    ///< 1/2 x' H x + f' x at x
  Eigen::VectorXd x;         ///< the solution (optimal) or the last dual-feasible iterate
  /// Multipliers y >= 0 of the rows of A (zero for inactive rows): H x + f + A' y + z = 0.
  Eigen::VectorXd multipliers;
  /// Signed multipliers z of the bounds: z_j > 0 at an active upper bound, < 0 at a lower one.
  Eigen::VectorXd bound_multipliers;
  std::vector<int> active;   ///< active constraint indices (see the struct comment); capacity n
  const char* message = "no solve yet";
};

/// Dense strictly convex QP by the Goldfarb-Idnani dual method (see the file comment).
/// H is fixed (factored once at construction), f, b, lb, ub change per solve; solve() allocates
/// nothing (all work arrays are sized at construction).
class DenseQp {
 public:
  /// H: n x n symmetric positive definite; A: m x n (m may be 0). Throws std::invalid_argument
  /// naming the parameter (H not square / not positive definite / not finite, A's columns, options).
  DenseQp(const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::MatrixXd>& A,
          const DenseQpOptions& options = {});

  /// Solve for the linear term f (n), the right-hand sides b (m) and the bounds lb, ub (n each, or
  /// size 0 = none; entries may be -inf / +inf). time_limit: seconds (inf = none), checked per
  /// iteration. Throws std::invalid_argument for wrong sizes or NaN data only; infeasibility and
  /// limits are statuses. A lower bound above its upper bound is reported infeasible.
  const DenseQpResult& solve(const Eigen::Ref<const Eigen::VectorXd>& f, const Eigen::Ref<const Eigen::VectorXd>& b,
                             const Eigen::Ref<const Eigen::VectorXd>& lb, const Eigen::Ref<const Eigen::VectorXd>& ub,
                             double time_limit = std::numeric_limits<double>::infinity());

  /// Forget the previous active set (the next solve starts cold).
  void reset_warm_start() { previous_.clear(); }
  /// The constraints the next solve tries first (replacing the previous active set), indices as
  /// in DenseQpResult; out-of-range ones are ignored, at most 2n kept. Any list is safe: only
  /// violated constraints are ever added. A receding-horizon caller passes the last active set
  /// shifted by one step.
  void set_warm_start(const int* indices, std::size_t count);

  const DenseQpResult& result() const { return result_; }
  Eigen::Index n_variables() const { return n_; }
  Eigen::Index n_constraints() const { return m_; }
  const DenseQpOptions& options() const { return opt_; }

 private:
  double residual(int k) const;                        // s_k(x) = n_k' x - b0_k (>= 0 feasible)
  void normal_times(int k, Eigen::VectorXd& out) const;  // out = J' n_k
  void add_to_active(int k);
  void drop_from_active(Eigen::Index position);

  Eigen::Index n_, m_;
  DenseQpOptions opt_;
  Eigen::MatrixXd H_, A_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd anorm_;   // norms of A's rows
  Eigen::MatrixXd J0_;      // L^-T
  Eigen::MatrixXd J_, R_;   // J = L^-T Q (n x n), R upper triangular (first q columns used)
  Eigen::VectorXd d_, z_, r_, u_, un_, lo_, hi_, bb_;
  std::vector<int> act_, previous_;
  std::vector<char> is_active_;
  Eigen::Index q_ = 0;
  DenseQpResult result_;
};

}  // namespace control
}  // namespace fracpp
