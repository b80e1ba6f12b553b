#pragma once
/// \file
/// SISO fractional-order transfer function with input delay,
///   G(s) = (sum_i b_i s^beta_i) / (sum_j a_j s^alpha_j) * exp(-L s),
/// with real (also irrational) exponents and L >= 0 (dissertation eq. 2.61 times a delay).
///
/// Argument order follows python-control: numerator first. (FOMCON's fotf(a, na, b, nb) and
/// Xue's FOTF put the denominator first.)
///
/// Delays: one delay per transfer function. Products add delays, quotients subtract them (a
/// negative result, i.e. a prediction, throws), sums keep a common delay. operator+ on
/// differently delayed operands throws std::domain_error; delayed_sum() (fotf_sum.hpp) keeps
/// such a sum exact as a FotfSum (the Python API does this automatically). Feedback loops
/// containing a delay have a quasi-polynomial denominator and throw std::domain_error. No
/// operation drops a delay.

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace fracpp {

/// Coefficient / exponent pairs of one fractional polynomial (exponents descending, merged).
struct FoPolynomial {
  Eigen::VectorXd coefficients;
  Eigen::VectorXd exponents;
};

/// Frequency below which |p|'s lowest term exceeds the sum of the others by `factor`
/// (at least 1e-100).
double low_dominance(const FoPolynomial& p, double factor);
/// Frequency above which |p|'s highest term exceeds the sum of the others by `factor`
/// (at most 1e100).
double high_dominance(const FoPolynomial& p, double factor);

class Fotf {
 public:
  /// Exponents equal within this (relative to max(1, |exponent|)) are merged into one term.
  static constexpr double exponent_tolerance = 1e-12;
  /// The largest order (exponent, after clearing negative ones) a Fotf may have: every
  /// construction and operation beyond it throws std::domain_error.
  static constexpr double max_order = 1000.0;

  /// Numerator first (python-control order). Coefficients and exponents must be finite, of equal
  /// non-zero length per polynomial; exponents real; delay >= 0. Negative exponents are cleared by
  /// multiplying numerator and denominator by a power of s. Throws std::invalid_argument.
  Fotf(const Eigen::Ref<const Eigen::VectorXd>& num_coeffs, const Eigen::Ref<const Eigen::VectorXd>& num_exponents,
       const Eigen::Ref<const Eigen::VectorXd>& den_coeffs, const Eigen::Ref<const Eigen::VectorXd>& den_exponents,
       double delay = 0.0);

  /// The constant gain k.
  static Fotf constant(double k);
  /// The Laplace variable s.
  static Fotf s();
  /// Parses e.g. "12.8*exp(-s)/(16.7*s^0.5 + 1)": numbers (scientific notation too), + - * /,
  /// parentheses, implicit products ("2s", "exp(-2 s)"), s^x or s**x, exp(-L*s), unary minus.
  /// Errors are std::invalid_argument naming the 0-based position of the offending character.
  static Fotf parse(const std::string& text);

  const Eigen::VectorXd& num_coeffs() const { return num_.coefficients; }
  const Eigen::VectorXd& num_exponents() const { return num_.exponents; }
  const Eigen::VectorXd& den_coeffs() const { return den_.coefficients; }
  const Eigen::VectorXd& den_exponents() const { return den_.exponents; }
  double delay() const { return delay_; }
  Fotf without_delay() const;
  Fotf with_delay(double delay) const;

  /// G(s) including exp(-L s); s^a = exp(a log s) on the principal branch, 0^a = 0 for a > 0.
  std::complex<double> evaluate(std::complex<double> s) const;
  Eigen::VectorXcd evaluate(const Eigen::Ref<const Eigen::VectorXcd>& s) const;
  std::complex<double> numerator(std::complex<double> s) const;
  std::complex<double> denominator(std::complex<double> s) const;

  /// Definition 4: highest numerator exponent <= (strictly: <) highest denominator exponent.
  bool is_proper() const;
  bool is_strictly_proper() const;
  /// alpha_max - beta_max: |G(jw)| falls as w^-(relative order) (20*order dB/decade).
  double relative_order() const;
  /// b_max / a_max: G(s) ~ gain * s^-(relative order) * exp(-L s) as |s| -> inf.
  double high_frequency_gain() const;
  /// lim_{s->0+} G(s): b0/a0 if the lowest exponents agree, 0 or +-inf otherwise.
  double dc_gain() const;
  bool is_zero() const;

  Fotf operator-() const;
  /// Throws std::domain_error when the operands carry different delays (see file comment).
  Fotf operator+(const Fotf& other) const;
  Fotf operator-(const Fotf& other) const;
  Fotf operator*(const Fotf& other) const;
  /// Throws std::domain_error for division by zero or when the quotient's delay would be < 0.
  Fotf operator/(const Fotf& other) const;
  /// Integer powers of any G; real powers only of monomials c s^a with c > 0 (e.g. s^0.5).
  Fotf pow(double exponent) const;

  /// Readable form, e.g. "(12.8) / (16.7 s^0.5 + 1) * exp(-1 s)".
  std::string to_string() const;

 private:
  Fotf(FoPolynomial num, FoPolynomial den, double delay);
  void canonicalize();
  FoPolynomial num_;
  FoPolynomial den_;
  double delay_ = 0.0;
};

/// Closed loop G / (1 - sign G H) for sign = -1 (negative feedback) or +1.
/// Throws std::domain_error if the loop G H contains a delay (the result is not a Fotf).
Fotf feedback(const Fotf& G, const Fotf& H, int sign = -1);
Fotf series(const Fotf& a, const Fotf& b);
Fotf parallel(const Fotf& a, const Fotf& b);

/// Magnitude and unwrapped phase (radians) of G(j omega).
struct FoFrequencyResponse {
  Eigen::VectorXd omega;
  Eigen::VectorXd magnitude;
  Eigen::VectorXd phase;
};

/// Phase = arg N(jw) - arg D(jw) - L w. arg N and arg D are each continued from their
/// low-frequency asymptote arg(b_0) + beta_0 pi/2 (lowest term dominant) along the frequency axis,
/// with sub-steps wherever the argument would change by more than pi/8, so the phase is unwrapped
/// independently of the grid. omega must be finite and >= 0 (at 0 the limit phase is returned).
FoFrequencyResponse frequency_response(const Fotf& G, const Eigen::Ref<const Eigen::VectorXd>& omega);

/// Continuous argument of a fractional polynomial on the positive imaginary axis at increasing
/// frequencies (see frequency_response).
Eigen::VectorXd polynomial_phase(const FoPolynomial& p, const Eigen::Ref<const Eigen::VectorXd>& omega);

}  // namespace fracpp
