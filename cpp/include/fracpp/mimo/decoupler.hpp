#pragma once
/// \file
/// Decouplers for square processes (dissertation 4.2): ideal (eq. 4.11), simplified (eqs.
/// 4.13-4.15, with the artificial delays of eqs. 4.20-4.21), inverted (figure 4.4, 4.2.3), and
/// simplified decoupling of n x n delay-free processes by cofactors; each with the eq. 4.16
/// properness verdict.

#include <complex>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include <Eigen/Dense>

#include "fracpp/mimo/tf_matrix.hpp"

namespace fracpp::mimo {

enum class DecouplerMethod { ideal, simplified, inverted };

/// "ideal", "simplified" or "inverted" (std::invalid_argument otherwise).
DecouplerMethod parse_decoupler_method(const std::string& method);
std::string to_string(DecouplerMethod method);

/// A decoupler D for P: P * D is (promised to be) `decoupled`, a diagonal matrix.
struct Decoupler {
  DecouplerMethod method = DecouplerMethod::simplified;
  /// The series decoupler (references -> P's inputs); for "inverted" the equivalent
  /// (I - feedback)^-1 direct where that is a finite Fotf expression. Empty when there is none.
  std::optional<TfMatrix> D;
  /// The promised diagonal P * D; empty when nothing is promised.
  std::optional<TfMatrix> decoupled;
  /// Inverted decoupling (figure 4.4): u = direct r + feedback u.
  std::optional<TfMatrix> direct;
  std::optional<TfMatrix> feedback;
  /// Every element proper (eq. 4.16).
  bool proper = false;
  /// No negative delay was needed (before eq. 4.20 was applied).
  bool causal = false;
  /// P * D equals `decoupled` exactly.
  bool exact = false;
  std::string message;
  /// The artificial delays v(L) of eqs. 4.20-4.21 by element name ("D11", "D12", ...).
  std::map<std::string, double> artificial_delays;

  /// The equivalent series decoupler at s: D(s), or for "inverted" the solution of
  /// (I - feedback(s)) D = direct(s). Throws std::invalid_argument when there is no decoupler.
  Eigen::MatrixXcd evaluate(std::complex<double> s) const;
  /// D at every point, row k = D(s(k)) row-major (see TfMatrix::evaluate).
  PointMatrix evaluate(const Eigen::Ref<const Eigen::VectorXcd>& s) const;
};

/// Decoupler of a TITO (2 x 2) process of Fotf elements. `target` (ideal only) is the diagonal
/// T of D = P^-1 T, default diag(P11, P22). A square n x n process with n != 2 goes to
/// simplified_decoupler (method simplified only).
///
/// - ideal (eq. 4.11): needs L11 + L22 = L12 + L21 (otherwise det P is a quasi-polynomial and
///   proper = false); throws std::invalid_argument for a singular DC gain matrix.
/// - simplified (eqs. 4.13-4.15): D11 = exp(-v(L22 - L21) s), D12 = -P12/P11, D21 = -P21/P22,
///   D22 = exp(-v(L11 - L12) s) with v of eq. 4.21, so P * D = diag((P11 - P12 P21/P22) D11,
///   (P22 - P12 P21/P11) D22). A process with det P identically zero (P * D = 0) is reported
///   with proper = causal = exact = false.
/// - inverted (figure 4.4): u1 = r1 + D12 u2, u2 = r2 + D21 u1 gives P * D = diag(P11, P22)
///   exactly when D12 and D21 are causal. For any diagonal direct path the feedback elements of
///   figure 4.4 must be exactly -P12/P11 and -P21/P22, so a non-causal one cannot be repaired
///   with the delays of eq. 4.20: such a design is refused (causal = exact = false, no D, no
///   `decoupled`); `direct` and `feedback` hold the delayed structure for inspection and the
///   message gives the largest off-diagonal of P * D it leaves and points to the simplified one.
Decoupler decoupler(const TfMatrix& P, DecouplerMethod method = DecouplerMethod::simplified,
                    const std::optional<std::pair<Siso, Siso>>& target = std::nullopt);

/// Simplified decoupling of an n x n delay-free process by inversion (generalises eq. 4.14):
/// D_ij = C_ji / C_jj with C the cofactors of P, D_jj = 1, P * D = diag(det P / C_jj). `exact`
/// reports whether the Fotf elements agree with P(s)^-1 column-normalised to 1e-8 at 13 points
/// on the imaginary axis (the multiplied-out polynomials can lose precision).
Decoupler simplified_decoupler(const TfMatrix& P);

}  // namespace fracpp::mimo
