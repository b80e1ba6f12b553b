#pragma once
/// \file
/// Relative gain array (dissertation 4.2.5) and input-output pairing.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "fracpp/mimo/tf_matrix.hpp"

namespace fracpp::mimo {

/// Lambda = G .* (G^-1)^T for a square G (dissertation eq. 4.23); for an n x m G of full rank the
/// non-square RGA G .* (G^+)^T with the pseudo-inverse (Chang and Yu, AIChE J. 36(4), 1990).
/// Throws std::invalid_argument "gain matrix is singular (condition number ...)" (or
/// rank-deficient) when the 2-norm condition number is not finite or exceeds 1e14.
Eigen::MatrixXd rga(const Eigen::MatrixXd& G);
Eigen::MatrixXcd rga(const Eigen::MatrixXcd& G);

/// Static RGA from P's DC gains. Throws std::invalid_argument for an integrating element (an
/// infinite DC gain) or a singular / rank-deficient DC gain matrix ("static RGA: DC ...").
Eigen::MatrixXd static_rga(const TfMatrix& P);

/// Frequency-dependent RGA Lambda(j omega_k), one matrix per omega (finite, >= 0, non-empty);
/// a singular P(j omega_k) throws "RGA at omega=...: gain matrix is singular ...".
std::vector<Eigen::MatrixXcd> rga(const TfMatrix& P, const Eigen::Ref<const Eigen::VectorXd>& omega);

/// A pairing: pairs[k] = (output, input), their RGA elements, sum |lambda - 1|.
struct RgaPairing {
  std::vector<std::pair<int, int>> pairs;
  Eigen::VectorXd lambdas;
  double score = 0.0;
  bool all_positive = false;
  std::string message;
};

/// Pairing from a square (real) RGA: over all permutations (n <= 8), those whose paired elements
/// are all positive first, then the smallest sum |lambda - 1| (the first in lexicographic order
/// on ties). Throws std::invalid_argument for a non-square RGA or n > 8.
RgaPairing rga_pairing(const Eigen::Ref<const Eigen::MatrixXd>& rga);

/// Pairing of a process from its static RGA, or from the real part of its RGA at one omega. A
/// non-square process first keeps the min(n, m) outputs (inputs) with the largest row (column)
/// sums of its non-square RGA (Chang and Yu 1990), then pairs on that square subsystem's RGA;
/// pairs index the full process and the message names the selection.
RgaPairing rga_pairing(const TfMatrix& P, std::optional<double> omega = std::nullopt);

}  // namespace fracpp::mimo
