#pragma once
/// \file
/// The Mittag-Leffler function in one, two and three (Prabhakar) parameters,
///
///     E^gamma_{alpha,beta}(z) = sum_k (gamma)_k z^k / (k! Gamma(alpha k + beta)),
///
/// its derivatives in z, and array versions. Scalar evaluation combines three methods:
/// the power series for small |z|, the asymptotic expansion for large |z| (gamma = 1), and
/// otherwise the numerical inversion of the Laplace transform
/// s^(alpha gamma - beta) / (s^alpha - z)^gamma on Garrappa's optimal parabolic contour
/// (Garrappa 2015, SIAM J. Numer. Anal. 53(3), 1350-1369), adding the residues at the poles
/// s_j = |z|^(1/alpha) exp(i (arg z + 2 j pi) / alpha) that lie on the main sheet to the right
/// of the contour (gamma = 1).

#include <complex>
#include <vector>

#include <Eigen/Core>

namespace fracpp {

/// Evaluator of E^gamma_{alpha,beta}(z) for fixed (alpha, beta, gamma), so that what does not
/// depend on z (series and asymptotic coefficients) is computed once. Validates its parameters:
/// alpha in (0, 2], beta finite, gamma > 0.
/// Accuracy (measured against mpmath, bench/bench_special.py): about 3e-14 relative or better
/// for gamma = 1 over alpha 0.1..2, beta 0.1..5, real z in [-1e4, 50], complex |z| <= 100.
/// gamma != 1: the points s_j are branch points, so the contour passes right of them; where
/// that would cancel catastrophically (|arg z| < alpha pi with large |z|^(1/alpha)) the
/// evaluation throws std::domain_error instead of returning an inaccurate value.
/// Thread-safe for concurrent evaluation (all methods are const and touch no shared state).
class MittagLeffler {
 public:
  /// \param tabulate  precompute the coefficient tables (worth it from about 10 evaluations on).
  explicit MittagLeffler(double alpha, double beta = 1.0, double gamma = 1.0, bool tabulate = true);

  /// E^gamma_{alpha,beta}(z); z must be finite. Overflows to inf only where the value does.
  std::complex<double> operator()(std::complex<double> z) const;
  /// E^gamma_{alpha,beta}(x) for real x (the function is real on the real axis).
  double operator()(double x) const;
  /// Element-wise over an array; contours (nodes of the quadrature) shared between the
  /// elements are computed once per call.
  Eigen::VectorXcd operator()(const Eigen::Ref<const Eigen::VectorXcd>& z) const;
  Eigen::VectorXd operator()(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  /// The order-th derivative in z, order >= 0:
  /// d^k/dz^k E^gamma_{alpha,beta}(z) = (gamma)_k E^{gamma+k}_{alpha,alpha k+beta}(z).
  /// For gamma = 1, |z| beyond the series disc: order 1 uses the recurrence
  /// E' = (E_{alpha,beta-1} - (beta-1) E_{alpha,beta}) / (alpha z) (Gorenflo et al.,
  /// Mittag-Leffler Functions, eq. 4.3.1), higher orders its k-fold iterate
  /// (Garrappa & Popolizio 2018, eq. (4.4)).
  std::complex<double> derivative(std::complex<double> z, int order = 1) const;
  double derivative(double x, int order = 1) const;

  double alpha() const { return alpha_; }
  double beta() const { return beta_; }
  double gamma() const { return gamma_; }

 private:
  double series_coef(int k) const;
  double asym_coef(int k) const;
  template <class T>
  T series(T z) const;
  template <class T>
  bool asymptotic(T z, T& value) const;
  struct NodeCache;
  template <class T>
  T contour(T z, NodeCache* cache) const;
  template <class T>
  T value(T z, NodeCache* cache = nullptr) const;
  template <class T>
  T deriv(T z, int order) const;

  double alpha_, beta_, gamma_;
  bool gamma_one_;
  double series_radius_;
  double rg_[3];                  // 1/Gamma(beta - alpha k), k = 0, 1, 2 (k = 1: alpha gamma)
  std::vector<double> series_;    // (gamma)_k / k! / Gamma(alpha k + beta)
  std::vector<double> asym_;      // 1 / Gamma(beta - alpha k)
  std::vector<double> asym_log_;  // log of an envelope of |asym_[k]|: lgamma(alpha k + 1 - beta) - log pi
};

/// E^gamma_{alpha,beta}(z), complex z. alpha in (0, 2],
/// beta real, gamma > 0. Throws std::invalid_argument / std::domain_error on bad arguments.
std::complex<double> mittag_leffler(std::complex<double> z, double alpha, double beta = 1.0,
                                    double gamma = 1.0);
/// E^gamma_{alpha,beta}(x), real x (real result).
double mittag_leffler(double x, double alpha, double beta = 1.0, double gamma = 1.0);

/// Element-wise E^gamma_{alpha,beta}(z) over flat arrays. alpha, beta and gamma each have the
/// length of z or length 1 (broadcast). Runs of equal parameters share one MittagLeffler.
Eigen::VectorXcd mittag_leffler(const Eigen::Ref<const Eigen::VectorXcd>& z,
                                const Eigen::Ref<const Eigen::VectorXd>& alpha,
                                const Eigen::Ref<const Eigen::VectorXd>& beta,
                                const Eigen::Ref<const Eigen::VectorXd>& gamma);
Eigen::VectorXd mittag_leffler(const Eigen::Ref<const Eigen::VectorXd>& x,
                               const Eigen::Ref<const Eigen::VectorXd>& alpha,
                               const Eigen::Ref<const Eigen::VectorXd>& beta,
                               const Eigen::Ref<const Eigen::VectorXd>& gamma);

/// d^order/dz^order E^gamma_{alpha,beta}(z) (see MittagLeffler::derivative).
std::complex<double> mittag_leffler_derivative(std::complex<double> z, double alpha,
                                               double beta = 1.0, double gamma = 1.0,
                                               int order = 1);
double mittag_leffler_derivative(double x, double alpha, double beta = 1.0, double gamma = 1.0,
                                 int order = 1);
/// Element-wise first derivative over flat arrays (broadcasting as for mittag_leffler).
Eigen::VectorXcd mittag_leffler_derivative(const Eigen::Ref<const Eigen::VectorXcd>& z,
                                           const Eigen::Ref<const Eigen::VectorXd>& alpha,
                                           const Eigen::Ref<const Eigen::VectorXd>& beta,
                                           const Eigen::Ref<const Eigen::VectorXd>& gamma);
Eigen::VectorXd mittag_leffler_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                          const Eigen::Ref<const Eigen::VectorXd>& alpha,
                                          const Eigen::Ref<const Eigen::VectorXd>& beta,
                                          const Eigen::Ref<const Eigen::VectorXd>& gamma);

/// The matrix Mittag-Leffler function E_{alpha,beta}(A) of a square matrix, by the
/// Schur-Parlett algorithm (Davies & Higham 2003, as in Eigen's MatrixFunctions module) fed with
/// the derivatives of the scalar function, as proposed by Garrappa & Popolizio 2018 (Comput.
/// Math. Appl. 75(3)); accurate for non-normal matrices. alpha in (0, 2], beta real.
/// E_{alpha,1}(A t^alpha) is the state transition matrix of D^alpha x = A x.
Eigen::MatrixXcd mittag_leffler_matrix(const Eigen::Ref<const Eigen::MatrixXcd>& a, double alpha,
                                       double beta = 1.0);
/// Real matrix: the result is real.
Eigen::MatrixXd mittag_leffler_matrix(const Eigen::Ref<const Eigen::MatrixXd>& a, double alpha,
                                      double beta = 1.0);

}  // namespace fracpp
