#pragma once
/// \file
/// A whole n x n decoupler as one real-time discrete block for a sampling time Ts: every element
/// realized by realize_element() (SOS, delay line and fractional-delay FIR), connected either in
/// series (u = D r, dissertation eqs. 4.11, 4.13 and 4.20) or as the inverted decoupler of
/// dissertation figure 4.4 (section 4.2.3), u = Dd r + F u, with the feedback path realized as a
/// loop so that input limits inside it act as the figure intends.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fracpp/lti/element_filter.hpp"
#include "fracpp/lti/fotf.hpp"
#include "fracpp/mimo/decoupler.hpp"

namespace fracpp::mimo {

/// series: u = D r. inverted (figure 4.4): u_i = sum_j Dd_ij r_j + sum_{j != i} F_ij u_j.
enum class DecouplerStructure { series, inverted };

/// Options of a DecouplerFilter: the realization of every element, and optional input limits.
struct DecouplerFilterOptions {
  ElementFilterOptions element;  ///< band, order, approximation and delay FIR of every element
  Eigen::VectorXd lower;         ///< per-input lower limits of u (empty: none; -inf allowed)
  Eigen::VectorXd upper;         ///< per-input upper limits of u (empty: none; +inf allowed)
};

/// Run-time record of a DecouplerFilter.
struct DecouplerFilterStatus {
  bool success = true;            ///< every algebraic loop so far was solved exactly
  long long samples = 0;          ///< update() calls since construction or reset()
  long long saturated_samples = 0;  ///< samples with at least one input at a limit
  long long unresolved_samples = 0;  ///< samples whose saturated loop had no consistent active set
  std::string message;
};

/// Real-time MIMO decoupler block. Construction realizes and validates every element and allocates
/// all storage (element filters, the loop's feedthrough matrix, its precomputed inverse and a
/// Gaussian-elimination workspace, all std::vector); update() only indexes into that storage and
/// never allocates.
///
/// Inverted structure: each sample, the direct elements run on r, the feedback elements report
/// their output for a zero input (free_response) and their feedthrough coefficient f_ij, and
/// u = sat(b + Fd u) is solved with b = Dd r + free responses and Fd = [f_ij]. Without limits this
/// is u = (I - Fd)^-1 b (inverse precomputed at construction; the loop is exact, no one-sample
/// lag). With limits it is the fixed point of the saturated loop, found exactly by an active-set
/// iteration (solve for the inputs inside their limits with the others held at their limits,
/// move inputs whose unclipped value crosses a limit, repeat; warm-started from the previous
/// sample): the value fed back is the limited u, as in figure 4.4 with the saturation at the
/// actuator. The fixed point is unique when the spectral radius of |Fd| is below 1; should the
/// iteration not settle within 2n + 2 passes, the clipped last iterate is used and
/// status().unresolved_samples counts it. Series structure: limits simply clip u = D r.
class DecouplerFilter {
 public:
  /// `direct` (n x n, row-major) is D for the series structure and Dd for the inverted one;
  /// `feedback` (n x n, row-major, zero diagonal) is F for the inverted structure and must be empty
  /// for the series one. A zero element is Fotf::constant(0). Throws std::invalid_argument for sizes
  /// that are not n x n, a non-zero diagonal in F, limits of the wrong size or lower > upper, and
  /// whatever realize_element() throws (message prefixed with the element's name, e.g. "D[0,1]");
  /// std::domain_error if I - Fd is singular (the algebraic loop has no unique solution).
  DecouplerFilter(DecouplerStructure structure, const std::vector<Fotf>& direct, const std::vector<Fotf>& feedback,
                  double dt, const DecouplerFilterOptions& options = {});

  /// Series decoupler u = D r.
  static DecouplerFilter series(const std::vector<Fotf>& D, double dt, const DecouplerFilterOptions& options = {});
  /// Inverted decoupler of figure 4.4 with Dd = I and feedback F (the off-diagonals -P_ij / P_ii).
  static DecouplerFilter inverted(const std::vector<Fotf>& feedback, double dt,
                                  const DecouplerFilterOptions& options = {});
  /// The block of a designed decoupler: inverted designs as figure 4.4 (direct and feedback),
  /// the others in series with D. Throws std::domain_error for a design that is not exact (a
  /// refused non-causal inverted decoupler, a singular process: the design's message says why)
  /// and std::invalid_argument for an element that is a sum of differently delayed terms.
  static DecouplerFilter from_design(const Decoupler& design, double dt, const DecouplerFilterOptions& options = {});

  DecouplerStructure structure() const { return structure_; }
  int size() const { return n_; }
  double dt() const { return dt_; }

  /// Back to rest; also clears the status counters.
  void reset();
  /// One sample: references r[0..n) in, inputs u[0..n) out. No allocation. Throws
  /// std::invalid_argument for a non-finite reference (state unchanged).
  void update(const double* r, double* u);
  /// Eigen overload; throws std::invalid_argument unless both have size n.
  void update(const Eigen::Ref<const Eigen::VectorXd>& r, Eigen::Ref<Eigen::VectorXd> u);
  /// `samples` consecutive samples, row-major (sample k's references at r[k n .. k n + n)).
  void run(const double* r, double* u, long long samples);

  DecouplerFilterStatus status() const;

  /// Realized element (i, j) of D (series) or Dd (inverted), and of F (inverted only).
  const RealizedElement& direct_element(int i, int j) const;
  const RealizedElement& feedback_element(int i, int j) const;
  /// Frequencies of the error report (those of ElementFilterOptions).
  const Eigen::VectorXd& omega() const { return omega_; }
  /// max_relative_error_with_delay of every direct (and feedback) element, n x n (0 for zero ones).
  Eigen::MatrixXd element_errors() const;
  Eigen::MatrixXd feedback_errors() const;
  /// Whole-block error at each omega: ||H(e^{j w dt}) - D_eq(j w)||_2 / ||D_eq(j w)||_2 (spectral
  /// norms) with D_eq = D (series) or (I - F)^-1 Dd (inverted), H the realized counterpart.
  const Eigen::VectorXd& relative_error() const { return relative_error_; }
  double max_relative_error() const { return max_relative_error_; }
  /// Realized equivalent H(e^{j w dt}) and exact D_eq(j w), n x n, at one frequency.
  Eigen::MatrixXcd frequency_response(double omega) const;
  Eigen::MatrixXcd exact_response(double omega) const;

 private:
  void solve_loop(double* u);
  bool solve_free(double* u);

  DecouplerStructure structure_;
  int n_ = 0;
  double dt_ = 0.0;
  std::vector<RealizedElement> direct_realized_, feedback_realized_;
  std::vector<ElementFilter> direct_, feedback_;
  std::vector<char> direct_active_, feedback_active_;
  std::vector<double> lower_, upper_;
  bool limited_ = false;
  bool algebraic_ = false;
  std::vector<double> fd_;        // feedthrough of F, n x n row-major
  std::vector<double> inverse_;   // (I - Fd)^-1, row-major
  std::vector<double> b_, v_, work_;
  std::vector<int> set_;          // -1 at lower limit, 0 free, +1 at upper limit
  std::vector<int> index_;
  Eigen::VectorXd omega_;
  Eigen::VectorXd relative_error_;
  double max_relative_error_ = 0.0;
  long long samples_ = 0, saturated_ = 0, unresolved_ = 0;
};

}  // namespace fracpp::mimo
