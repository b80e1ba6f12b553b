#pragma once
/// \file
/// Roots of a fractional polynomial D(s) = sum_j a_j s^alpha_j on the first Riemann sheet: the
/// one root finder behind poles, zeros, stability (lti/analysis.hpp), the inverse Laplace
/// transform's residues (lti/laplace.hpp), the state-space poles and the identification's
/// oscillation scale.
///
/// Sheet convention (one for the whole library): s^x = exp(x log s) with the principal logarithm,
/// so the first sheet is -pi < arg s <= pi. For commensurate orders (every alpha_j = k_j / lambda)
/// D(s) = P(w) with w = s^(1/lambda), and a root w of P is a root of D iff
/// -pi/lambda < arg w <= pi/lambda (dissertation theorem 1 and definition 3). Roots within
/// kSheetAngleTolerance (relative) of the boundary are on the branch cut, the negative real s
/// axis: the one with arg w > 0 is on the sheet (snapped to arg w = pi/lambda exactly, so that s is
/// real), its conjugate is not, so a real root on the cut is counted once. w = 0 (D without a
/// constant term) is the branch point s = 0: reported as a first-sheet root (a pole at s = 0).

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace fracpp {

/// Relative angular tolerance of the sheet boundary: |arg w| within
/// kSheetAngleTolerance * pi/lambda of pi/lambda counts as on the branch cut.
constexpr double kSheetAngleTolerance = 1e-10;

/// A root found by the search (or a Newton-polished companion root) is accepted when
/// |D(s)| <= kRootResidualTolerance * sum_j |a_j| |s|^alpha_j.
constexpr double kRootResidualTolerance = 1e-10;

/// Largest fractional degree (degree of P in w) solved through the companion matrix by default;
/// above it the irrational-order search is used (a degree-1000 companion eigenproblem in long
/// double takes ~27 s, the search a few ms).
constexpr int kCompanionMaxDegree = 300;

/// How first_sheet_roots() found the roots.
enum class RootMethod {
  companion,  ///< commensurate orders: eigenvalues of the companion matrix of P(w); all roots
  search      ///< irrational (or too fine) orders: seeded Newton search on D(s); may miss roots
};

/// Options of first_sheet_roots(); the commensurate test is the one of commensurate_order().
struct RootOptions {
  int max_denominator = 1000;             ///< lambda <= max_denominator for the companion path
  double tolerance = 1e-9;                ///< |alpha_j - k_j / lambda| allowed
  int max_degree = kCompanionMaxDegree;   ///< fractional degrees above it take the search path
  /// > 0: the w plane of this fundamental order 1/lambda (e.g. a system's, shared by its
  /// numerator and denominator); every exponent must then be k/lambda within tolerance.
  int lambda = 0;
};

/// Result of first_sheet_roots(). s, on_sheet, on_cut and error are aligned; with
/// method == companion w is aligned with them too (s(k) = w(k)^lambda, a root of D only where
/// on_sheet(k)), with method == search w is empty and every entry of s is a first-sheet root.
struct FirstSheetRoots {
  RootMethod method = RootMethod::companion;
  int lambda = 0;                 ///< companion: fundamental order 1/lambda; search: 0
  Eigen::VectorXcd w;             ///< companion: all fdeg roots of P(w) (theorem 1)
  Eigen::VectorXcd s;             ///< w^lambda (companion) or the roots found (search)
  std::vector<bool> on_sheet;     ///< -pi < arg s <= pi (the convention above)
  std::vector<bool> on_cut;       ///< on the negative real s axis (arg s = pi), on_sheet entries only
  /// Per entry: the relative residual |D(s)| / sum_j |a_j| |s|^alpha_j for first-sheet roots
  /// (after a Newton polish on D), |P(w)| / sum_k |c_k| |w|^k for the other companion roots;
  /// 0 at s = 0.
  Eigen::VectorXd error;
  double max_error = 0.0;         ///< max of error over the first-sheet roots
  std::string message;            ///< how the roots were found (lambda, degree, counts)
  /// The first-sheet roots (entries of s with on_sheet), in order.
  Eigen::VectorXcd first_sheet() const;
};

/// Roots of D(s) = sum_j coefficients(j) s^exponents(j) (exponents >= 0, zero coefficients
/// ignored) on the first sheet. Commensurate orders with fractional degree <= max_degree: all
/// roots of P(w) from the companion matrix (approx/polynomial.hpp, long double, Newton-polished
/// in w), classified by the sheet convention, the first-sheet ones polished by Newton's method on
/// D(s). Otherwise (irrational orders, lambda > max_denominator or degree > max_degree) a search:
/// the first-sheet roots of the commensurate roundings with lambda = 10, 16 and 20 (seeds within
/// 1.5 pi/lambda of the sheet) polished by Newton's method on D(s), kept when the relative
/// residual is <= kRootResidualTolerance, duplicates (1e-8 relative) merged; it can miss roots
/// and finds none when the highest exponent exceeds 40 (the seed polynomials would exceed
/// degree 400).
/// Throws std::invalid_argument for mismatched or empty arrays, non-finite entries, negative
/// exponents, all-zero coefficients or bad options.
FirstSheetRoots first_sheet_roots(const Eigen::Ref<const Eigen::VectorXd>& coefficients,
                                  const Eigen::Ref<const Eigen::VectorXd>& exponents,
                                  const RootOptions& options = {});

/// The sheet convention in the w plane: true iff -pi/lambda < arg w <= pi/lambda, with the
/// boundary tolerance above (w = 0 is on the sheet).
bool on_first_sheet(std::complex<double> w, int lambda);

/// The first-sheet solutions s of s^order = sigma (order > 0) under the sheet convention above:
/// s = |sigma|^(1/order) exp(i (arg sigma + 2 pi k) / order) for every integer k with
/// -pi < (arg sigma + 2 pi k) / order <= pi (none, one or several; sigma = 0 gives s = 0), with
/// the same branch-cut tolerance. Poles of a commensurate state space (eigenvalues of A in
/// sigma = s^alpha) and of the identification models map to s through it.
std::vector<std::complex<double>> sheet_preimages(std::complex<double> sigma, double order);

/// Definition 3: lambda, the least common multiple of the denominators q_j of the first
/// continued-fraction convergents p_j / q_j with |exponents(j) - p_j / q_j| <= tolerance, when
/// every q_j and lambda are <= max_denominator; otherwise 0 (not commensurate).
int commensurate_lambda(const Eigen::Ref<const Eigen::VectorXd>& exponents, int max_denominator = 1000,
                        double tolerance = 1e-9);

}  // namespace fracpp
