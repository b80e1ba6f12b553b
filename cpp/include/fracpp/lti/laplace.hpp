#pragma once
/// \file
/// Numerical inverse Laplace transforms f(t) = (1 / 2 pi i) int_Bromwich e^{st} F(s) ds at t > 0.
///
/// Two methods:
/// - talbot: trapezoidal rule on the Weideman-Trefethen optimal hyperbola
///   s(u) = mu (1 + sin(i u - a)), a = 1.1721, h = 1.0818 / N, mu = 4.4921 N / t, one contour per t
///   (Weideman & Trefethen 2007, Math. Comp. 76, sec. 3, fixed-t parameters). Exponentially
///   accurate (about 1e-13 at N = 16) for F analytic off the negative real axis, the fractional-order
///   case. Poles of F off the cut (first-sheet poles of a fractional-order transfer function, stable
///   or not) are handled by subtracting their principal parts, F_reg = F - sum r_k / (s - p_k), and
///   adding back r_k e^{p_k t} exactly (the residue idea of Garrappa 2015, SIAM J. Numer. Anal. 53),
///   so the contour can stay where it is optimal, whatever side of it the poles lie on.
/// - dehoog: Fourier series on the line Re s = gamma, accelerated by the quotient-difference
///   continued fraction with the remainder estimate (de Hoog, Knight & Stokes 1982, SIAM J. Sci.
///   Stat. Comput. 3, eqs. (12)-(20)); period 2T with T = 2 t per point. Needs only that all
///   singularities have Re s < abscissa; slower to converge, the general-purpose reference. Weak for
///   lightly damped oscillations with many periods in [0, 2T] (e.g. 1/(s^2 + 0.01 s + 1) at
///   t = 50: error 8e-3 at M = 24..200); the error estimate flags such cases.
///
/// F must be the transform of a real function (F(conj s) = conj F(s)); both methods use that
/// symmetry. F must not contain a delay factor e^{-Ls} (the hyperbola's left branch would make it
/// blow up): invert the delay-free transform and shift.

#include <complex>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace fracpp {

using LaplaceFunction = std::function<std::complex<double>(std::complex<double>)>;

enum class InverseLaplaceMethod { talbot, dehoog };

/// Options; zeros mean "default".
struct InverseLaplaceOptions {
  int nodes = 0;          ///< talbot: N (default 16); dehoog: M, 2M + 1 terms (default 24)
  double abscissa = 0.0;  ///< dehoog: Re s above every singularity of F (default 0)
  double tol = 1e-8;      ///< success when the error estimate is <= tol * max(1, max |f|)
};

/// Samples f(t) with a per-sample error estimate: talbot compares against a second contour
/// (N + 4 nodes, mu scaled by 0.7), dehoog against M - 4 terms with period 2.75 t instead of 2 t. success = false when the estimate
/// exceeds tol, or when a pole or residue could not be determined; the message says which.
struct InverseLaplaceResult {
  Eigen::VectorXd t, f, error_estimate;
  bool success = false;
  std::string message;
  InverseLaplaceMethod method = InverseLaplaceMethod::talbot;
  int nodes = 0;
  Eigen::VectorXcd poles;  ///< talbot: poles whose principal parts were subtracted, one per conjugate pair
};

/// Inverse transform of a callable at times t (each > 0 and finite). `poles`: the poles of F off
/// the negative real axis (one of each conjugate pair is enough; both are accepted); their residues
/// (simple poles) are computed by a 64-point trapezoidal rule on a circle around each pole whose
/// radius is a third of the distance to the nearest other pole or to the origin, half the distance
/// to the negative real axis, and at most 1e-2 |p| + 1e-3.
/// Throws std::invalid_argument for bad t or options.
InverseLaplaceResult invert_laplace(const LaplaceFunction& F, const Eigen::Ref<const Eigen::VectorXd>& t,
                                    InverseLaplaceMethod method = InverseLaplaceMethod::talbot,
                                    const std::vector<std::complex<double>>& poles = {},
                                    const InverseLaplaceOptions& options = {});

/// Options of invert_laplace_fourier(); see there.
struct FourierInversionOptions {
  double abscissa = 0.0;       ///< a: Re s above every singularity of F
  double damping = 32.0;       ///< 2 (gamma - a) T: the aliased copies are damped by e^{-damping}
  double period_factor = 4.0;  ///< T = period_factor * max t (half period of the series)
  int min_terms = 4096;        ///< first N; doubled until the estimate meets tol
  int max_terms = 131072;      ///< last N tried
  double tol = 1e-8;           ///< success when the error estimate is <= tol * max(1, max |f|)
};

/// Samples and error estimate of invert_laplace_fourier().
struct FourierInversion {
  Eigen::VectorXd t, f, error_estimate;
  int terms = 0;             ///< N of the returned sums
  double abscissa = 0.0;     ///< gamma, the line of the series
  double half_period = 0.0;  ///< T
  bool success = false;
  std::string message;
};

/// Inverse Laplace transform by the plain trapezoidal rule on the Bromwich line Re s = gamma, one
/// Fourier series for all t (Dubner & Abate 1968, J. ACM 15, eq. (14); Durbin 1974, Comput. J. 17,
/// eq. (15)):
///   f(t) ~ (e^{gamma t} / T) [F(gamma) / 2 + sum_{k=1}^{N} Re(F(gamma + i k pi / T) e^{i k pi t / T})],
/// with T = period_factor max t and gamma = a + damping / (2 T). Poisson summation gives its error
/// exactly as the aliased copies sum_{n >= 1} e^{-2 n gamma T} f(t + 2 n T) (bounded here by
/// max |f| e^{-damping} e^{a t} / (1 - e^{-damping})) plus the truncation of the series; unlike
/// de Hoog's method (period 4 t per point, a few dozen terms) it needs no analyticity in t, only a
/// decay of |F| along the line, so it suits transforms that are smooth in t but have many
/// non-analytic points (the delay kinks of a closed loop), with N in the thousands: N doubles from
/// min_terms until the estimate meets tol: max_{N/2 <= M <= N} |f_M - f_N| (the swing of the
/// partial sums, which an oscillating tail makes about as large as the truncation error) plus
/// the tail bound e^{gamma t} max_{N/2 <= k <= N} |F_k| N / ((p - 1) T), p the decay exponent of
/// |F_k| read from [N/4, N/2] against [N/2, N] (infinite for p <= 1.05: no estimate), plus the
/// aliasing bound, plus rounding (e^{gamma t} eps sum |F_k| / T). F must satisfy F(conj s) = conj F(s). Throws std::invalid_argument for
/// bad t (each > 0 and finite) or options.
FourierInversion invert_laplace_fourier(const LaplaceFunction& F, const Eigen::Ref<const Eigen::VectorXd>& t,
                                        const FourierInversionOptions& options = {});

/// The fractional-order rational function
///   F(s) = (sum_i b_i s^beta_i) / (s^k sum_j a_j s^alpha_j)
/// (k = s_power: 0 for an impulse response, 1 for a step response), evaluated without
/// std::function overhead (one complex log per node, s^x = exp(x log s), principal branch).
class FoRational {
 public:
  /// Throws std::invalid_argument for mismatched or empty arrays, non-finite entries, an
  /// all-zero denominator, or s_power < 0.
  FoRational(Eigen::VectorXd num_coef, Eigen::VectorXd num_exp, Eigen::VectorXd den_coef,
             Eigen::VectorXd den_exp, int s_power = 0);
  std::complex<double> operator()(std::complex<double> s) const;
  /// sum_j a_j alpha_j s^(alpha_j - 1) (derivative of the denominator without s^k).
  std::complex<double> den_derivative(std::complex<double> s) const;
  std::complex<double> den(std::complex<double> s) const;
  std::complex<double> num(std::complex<double> s) const;
  /// Highest exponent with a non-zero coefficient (numerator, and denominator including s^k).
  double num_degree() const;
  double den_degree() const;
  /// lim_{s -> inf} s F(s), the value of the inverse at t = 0+ (initial value theorem): 0 when
  /// num_degree + 1 < den_degree, b/a when equal, +-inf when greater (f singular at 0).
  double initial_value() const;
  int s_power() const { return k_; }

  const Eigen::VectorXd& num_coef() const { return b_; }
  const Eigen::VectorXd& num_exp() const { return beta_; }
  const Eigen::VectorXd& den_coef() const { return a_; }
  const Eigen::VectorXd& den_exp() const { return alpha_; }

 private:
  Eigen::VectorXd b_, beta_, a_, alpha_;
  int k_;
};

/// The poles of 1 / sum_j a_j s^alpha_j whose principal parts the talbot method subtracts: the
/// first-sheet roots of first_sheet_roots() (lti/roots.hpp, its sheet convention and its
/// companion-matrix or search path) that are off the negative real axis (the cut and the branch
/// point s = 0 lie inside the contour) and have a relative residual <= kRootResidualTolerance,
/// duplicates (1e-8 relative) merged; all of them, not one per conjugate pair. The search path
/// for irrational orders can miss poles; the inversion's error estimate then usually flags it.
Eigen::VectorXcd first_sheet_poles(const Eigen::Ref<const Eigen::VectorXd>& den_coef,
                                   const Eigen::Ref<const Eigen::VectorXd>& den_exp);

/// Inverse transform of an FoRational at t >= 0 (t = 0: initial_value()). talbot subtracts the
/// first-sheet poles found by first_sheet_poles(): simple poles with residues N(p) / (p^k D'(p)),
/// repeated poles (|D'(p)| |p| <= 1e-6 sum |a_j| |p|^alpha_j) with their principal part up to order
/// 6 from Laurent coefficients computed on a circle (64-point trapezoidal rule); near-real repeated
/// roots are snapped to the real axis. dehoog uses abscissa max(0, max Re p) + 0.1 (when the
/// option is 0). Throws std::invalid_argument for bad t.
InverseLaplaceResult invert_laplace(const FoRational& F, const Eigen::Ref<const Eigen::VectorXd>& t,
                                    InverseLaplaceMethod method = InverseLaplaceMethod::talbot,
                                    const InverseLaplaceOptions& options = {});

/// Quadrature nodes and weights of the talbot method for each t (rows), so that a caller that
/// evaluates F on whole arrays (Python) computes f(t_i) = Im sum_k W(i, k) F(S(i, k)) itself.
struct TalbotContour {
  Eigen::MatrixXcd nodes, weights;
};
TalbotContour talbot_contour(const Eigen::Ref<const Eigen::VectorXd>& t, int nodes = 16, double mu_scale = 1.0);

}  // namespace fracpp
