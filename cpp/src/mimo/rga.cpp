#include "fracpp/mimo/rga.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "format.hpp"

namespace fracpp::mimo {

namespace {
template <class Matrix>
Matrix rga_of(const Matrix& G) {
  using Scalar = typename Matrix::Scalar;
  const bool square = G.rows() == G.cols();
  // A NaN or inf entry would pass the condition checks below as "singular" or not at all (a
  // 1 x 1 NaN gave a NaN RGA): name it instead.
  for (Eigen::Index i = 0; i < G.rows(); ++i)
    for (Eigen::Index j = 0; j < G.cols(); ++j)
      if (!std::isfinite(std::abs(G(i, j))))
        throw std::invalid_argument("gain matrix must be finite, element (" + std::to_string(i) + ", " +
                                    std::to_string(j) + ") is " + detail::py_g(std::abs(G(i, j)), 3));
  if (G.rows() == 2 && G.cols() == 2) {
    // TITO closed form: RGA = [[l, 1 - l], [1 - l, l]] with l = G11 G22 / det G; the 2-norm
    // condition number from sigma_max^2 + sigma_min^2 = ||G||_F^2 and sigma_max sigma_min = |det G|.
    const Scalar det = G(0, 0) * G(1, 1) - G(0, 1) * G(1, 0);
    const double f = G.squaredNorm(), d = std::abs(det);
    const double smax2 = 0.5 * (f + std::sqrt(std::max(0.0, f * f - 4.0 * d * d)));
    const double cond = d > 0.0 ? std::sqrt(smax2) / (d / std::sqrt(smax2)) : std::numeric_limits<double>::infinity();
    if (!std::isfinite(cond) || cond > 1e14) {
      throw std::invalid_argument("gain matrix is singular (condition number " + detail::py_g(cond, 3) +
                                  "); the RGA does not exist");
    }
    const Scalar l = G(0, 0) * G(1, 1) / det;
    Matrix out(2, 2);
    out << l, Scalar(1.0) - l, Scalar(1.0) - l, l;
    return out;
  }
  if (square) {
    // A well-conditioned square G (the common case) needs no SVD: the LU's estimate of the
    // 1-norm condition number is within a small factor of the 2-norm one (kappa_2 <= n kappa_1),
    // far below the 1e14 limit here; near that limit the SVD below decides.
    const Eigen::PartialPivLU<Matrix> lu(G);
    const double rcond = lu.rcond();
    if (std::isfinite(rcond) && rcond > 1e-10) return G.cwiseProduct(lu.inverse().transpose());
  }
  // Singular vectors only for the pseudo-inverse of a non-square G.
  Eigen::JacobiSVD<Matrix> svd(G, square ? 0 : Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  const double cond = sv(sv.size() - 1) > 0.0 ? sv(0) / sv(sv.size() - 1) : std::numeric_limits<double>::infinity();
  if (!std::isfinite(cond) || cond > 1e14) {
    const char* what = square ? "singular" : "rank-deficient";
    throw std::invalid_argument(std::string("gain matrix is ") + what + " (condition number " +
                                detail::py_g(cond, 3) + "); the RGA does not exist");
  }
  Matrix inverse;
  if (square) {
    inverse = G.partialPivLu().inverse();
  } else {
    const Eigen::VectorXd inv_sv = sv.cwiseInverse();
    inverse = svd.matrixV() * inv_sv.cast<Scalar>().asDiagonal() * svd.matrixU().adjoint();
  }
  return G.cwiseProduct(inverse.transpose());
}

void require_omega(const Eigen::Ref<const Eigen::VectorXd>& omega) {
  if (omega.size() == 0 || !omega.allFinite() || (omega.array() < 0.0).any())
    throw std::invalid_argument("omega must be a non-empty array of finite frequencies >= 0");
}

Eigen::MatrixXd real_rga_at(const TfMatrix& P, std::optional<double> omega) {
  if (!omega) return static_rga(P);
  return rga(P, Eigen::VectorXd::Constant(1, *omega)).front().real();
}
}  // namespace

Eigen::MatrixXd rga(const Eigen::MatrixXd& G) {
  if (G.rows() == 0 || G.cols() == 0) throw std::invalid_argument("RGA needs a non-empty gain matrix");
  return rga_of<Eigen::MatrixXd>(G);
}

Eigen::MatrixXcd rga(const Eigen::MatrixXcd& G) {
  if (G.rows() == 0 || G.cols() == 0) throw std::invalid_argument("RGA needs a non-empty gain matrix");
  return rga_of<Eigen::MatrixXcd>(G);
}

Eigen::MatrixXd static_rga(const TfMatrix& P) {
  const Eigen::MatrixXd K = P.dc_gain();
  if (!K.allFinite()) {
    throw std::invalid_argument(
        "RGA: a DC gain is infinite (integrating element); use omega= for the frequency-dependent RGA");
  }
  try {
    return rga_of<Eigen::MatrixXd>(K);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("static RGA: DC ") + e.what());
  }
}

std::vector<Eigen::MatrixXcd> rga(const TfMatrix& P, const Eigen::Ref<const Eigen::VectorXd>& omega) {
  require_omega(omega);
  const Eigen::VectorXcd s = omega.cast<std::complex<double>>() * std::complex<double>(0.0, 1.0);
  const PointMatrix G = P.evaluate(s);
  std::vector<Eigen::MatrixXcd> out;
  out.reserve(static_cast<std::size_t>(omega.size()));
  for (Eigen::Index k = 0; k < omega.size(); ++k) {
    const Eigen::MatrixXcd Gk = Eigen::Map<const PointMatrix>(G.row(k).data(), P.noutputs(), P.ninputs());
    try {
      out.push_back(rga_of<Eigen::MatrixXcd>(Gk));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("RGA at omega=" + detail::py_g(omega(k)) + ": " + e.what());
    }
  }
  return out;
}

RgaPairing rga_pairing(const Eigen::Ref<const Eigen::MatrixXd>& L) {
  const Eigen::Index n = L.rows();
  if (n == 0 || L.cols() != n) {
    throw std::invalid_argument("pairing needs a square RGA, got shape " + detail::py_shape(L.rows(), L.cols()) +
                                "; for a non-square process pass the system itself (outputs or inputs are "
                                "selected first)");
  }
  if (n > 8) {
    throw std::invalid_argument("pairing search is exhaustive over permutations; n=" + std::to_string(n) +
                                " > 8 is too large");
  }
  std::vector<int> perm(static_cast<std::size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  std::vector<int> best;
  bool best_negative = true;
  double best_score = 0.0;
  do {
    bool positive = true;
    double score = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double lam = L(i, perm[static_cast<std::size_t>(i)]);
      positive = positive && lam > 0.0;
      score += std::abs(lam - 1.0);
    }
    const bool negative = !positive;
    if (best.empty() || negative < best_negative || (negative == best_negative && score < best_score)) {
      best = perm;
      best_negative = negative;
      best_score = score;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  RgaPairing r;
  r.lambdas.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    r.pairs.emplace_back(static_cast<int>(i), best[static_cast<std::size_t>(i)]);
    r.lambdas(i) = L(i, best[static_cast<std::size_t>(i)]);
  }
  r.score = best_score;
  r.all_positive = !best_negative;
  r.message = r.all_positive ? "paired RGA elements all positive"
                             : "no pairing with all RGA elements positive exists; best by sum |lambda - 1|";
  return r;
}

RgaPairing rga_pairing(const TfMatrix& P, std::optional<double> omega) {
  if (P.noutputs() == P.ninputs()) return rga_pairing(real_rga_at(P, omega));
  const Eigen::MatrixXd L = real_rga_at(P, omega);
  const Eigen::Index n = L.rows(), m = L.cols();
  const bool tall = n > m;
  const Eigen::VectorXd sums = tall ? Eigen::VectorXd(L.rowwise().sum()) : Eigen::VectorXd(L.colwise().sum().transpose());
  std::vector<Eigen::Index> order(static_cast<std::size_t>(sums.size()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return -sums(a) < -sums(b); });
  std::vector<Eigen::Index> keep(order.begin(), order.begin() + std::min(n, m));
  std::sort(keep.begin(), keep.end());
  std::vector<Eigen::Index> all(static_cast<std::size_t>(tall ? m : n));
  std::iota(all.begin(), all.end(), 0);
  const TfMatrix sub = tall ? P.select(keep, all) : P.select(all, keep);
  RgaPairing inner = rga_pairing(real_rga_at(sub, omega));
  for (auto& [i, j] : inner.pairs) {
    if (tall) {
      i = static_cast<int>(keep[static_cast<std::size_t>(i)]);
    } else {
      j = static_cast<int>(keep[static_cast<std::size_t>(j)]);
    }
  }
  std::string sel;
  for (Eigen::Index k : keep) sel += (sel.empty() ? "" : ", ") + std::to_string(k) + " (" + detail::py_g(sums(k), 3) + ")";
  inner.message = std::string(tall ? "outputs " : "inputs ") + sel + " kept by the non-square RGA's " +
                  (tall ? "row" : "column") + " sums; " + inner.message;
  return inner;
}

}  // namespace fracpp::mimo
