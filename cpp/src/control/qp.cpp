#include "fracpp/control/qp.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "format.hpp"

namespace fracpp::control {

using text::fmt;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// n_p counts as linearly dependent on the active normals when the part of J' n_p outside the
// active span is this small relative to the whole (roundoff of the Givens updates is ~n eps).
constexpr double kDependent = 1e-11;
}  // namespace

DenseQp::DenseQp(const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::MatrixXd>& A,
                 const DenseQpOptions& options)
    : n_(H.rows()), m_(A.rows()), opt_(options) {
  if (H.rows() != H.cols() || H.rows() == 0) {
    throw std::invalid_argument("H must be square and non-empty, got " + std::to_string(H.rows()) + " x " +
                                std::to_string(H.cols()));
  }
  if (!H.allFinite()) throw std::invalid_argument("H must be finite");
  if (A.cols() != n_ && A.rows() > 0) {
    throw std::invalid_argument("A must have n = " + std::to_string(n_) + " columns, got " + std::to_string(A.cols()));
  }
  if (!A.allFinite()) throw std::invalid_argument("A must be finite");
  if (opt_.max_iterations < 1) {
    throw std::invalid_argument("max_iterations must be >= 1, got " + std::to_string(opt_.max_iterations));
  }
  if (!(std::isfinite(opt_.feasibility_tolerance) && opt_.feasibility_tolerance >= 0.0)) {
    throw std::invalid_argument("feasibility_tolerance must be finite and >= 0, got " + fmt(opt_.feasibility_tolerance));
  }
  H_ = 0.5 * (H + H.transpose());
  llt_.compute(H_);
  const double scale = H_.diagonal().cwiseAbs().maxCoeff();
  if (llt_.info() != Eigen::Success || !(llt_.matrixLLT().diagonal().minCoeff() > 1e-12 * std::sqrt(scale))) {
    throw std::invalid_argument("H must be symmetric positive definite (its Cholesky factorization failed)");
  }
  A_ = A.rows() > 0 ? Eigen::MatrixXd(A) : Eigen::MatrixXd(0, n_);
  anorm_ = A_.rowwise().norm();
  J0_ = Eigen::MatrixXd::Identity(n_, n_);
  llt_.matrixU().solveInPlace(J0_);  // L^-T, the start of every solve
  J_.resize(n_, n_);
  R_ = Eigen::MatrixXd::Zero(n_, n_);
  d_.resize(n_);
  z_.resize(n_);
  r_.resize(n_);
  u_.resize(n_);
  un_.resize(n_);
  lo_.resize(n_);
  hi_.resize(n_);
  bb_.resize(m_);
  act_.reserve(static_cast<std::size_t>(n_));
  previous_.reserve(static_cast<std::size_t>(2 * n_));
  is_active_.assign(static_cast<std::size_t>(m_ + 2 * n_), 0);
  result_.x = Eigen::VectorXd::Zero(n_);
  result_.multipliers = Eigen::VectorXd::Zero(m_);
  result_.bound_multipliers = Eigen::VectorXd::Zero(n_);
  result_.active.reserve(static_cast<std::size_t>(n_));
}

void DenseQp::set_warm_start(const int* indices, std::size_t count) {
  previous_.clear();
  const int total = static_cast<int>(m_ + 2 * n_);
  for (std::size_t i = 0; i < count && previous_.size() < previous_.capacity(); ++i) {
    if (indices[i] >= 0 && indices[i] < total) previous_.push_back(indices[i]);
  }
}

double DenseQp::residual(int k) const {
  const Eigen::VectorXd& x = result_.x;
  if (k < m_) return bb_(k) - A_.row(k).dot(x);
  if (k < m_ + n_) return x(k - m_) - lo_(k - m_);
  return hi_(k - m_ - n_) - x(k - m_ - n_);
}

void DenseQp::normal_times(int k, Eigen::VectorXd& out) const {
  if (k < m_) {
    out.noalias() = -(J_.transpose() * A_.row(k).transpose());
  } else if (k < m_ + n_) {
    out = J_.row(k - m_).transpose();
  } else {
    out = -J_.row(k - m_ - n_).transpose();
  }
}

void DenseQp::add_to_active(int k) {
  // d_ = J' n_k (current). Rotate its entries q+1..n-1 into entry q (Givens, bottom up), rotating
  // J's columns alike; R's new column is then d_(0..q) (Goldfarb-Idnani sec. 4, adding).
  for (Eigen::Index i = n_ - 1; i > q_; --i) {
    const double a = d_(i - 1), b = d_(i);
    if (b == 0.0) continue;
    const double h = std::hypot(a, b), c = a / h, s = b / h;
    d_(i - 1) = h;
    d_(i) = 0.0;
    for (Eigen::Index row = 0; row < n_; ++row) {
      const double ji = J_(row, i - 1), jj = J_(row, i);
      J_(row, i - 1) = c * ji + s * jj;
      J_(row, i) = -s * ji + c * jj;
    }
  }
  R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  act_.push_back(k);
  is_active_[static_cast<std::size_t>(k)] = 1;
  ++q_;
}

void DenseQp::drop_from_active(Eigen::Index pos) {
  // Remove column pos of R and restore its triangular form by rotations of rows pos..q-1, applied
  // to J's columns alike (Goldfarb-Idnani sec. 4, dropping); the multipliers shift with the set.
  is_active_[static_cast<std::size_t>(act_[static_cast<std::size_t>(pos)])] = 0;
  for (Eigen::Index c = pos; c + 1 < q_; ++c) {
    R_.col(c).head(c + 2) = R_.col(c + 1).head(c + 2);
    u_(c) = u_(c + 1);
    act_[static_cast<std::size_t>(c)] = act_[static_cast<std::size_t>(c + 1)];
  }
  act_.pop_back();
  --q_;
  R_.col(q_).setZero();
  for (Eigen::Index i = pos; i < q_; ++i) {
    const double a = R_(i, i), b = R_(i + 1, i);
    if (b == 0.0) continue;
    const double h = std::hypot(a, b), c = a / h, s = b / h;
    for (Eigen::Index col = i; col < q_; ++col) {
      const double ri = R_(i, col), rj = R_(i + 1, col);
      R_(i, col) = c * ri + s * rj;
      R_(i + 1, col) = -s * ri + c * rj;
    }
    R_(i + 1, i) = 0.0;
    for (Eigen::Index row = 0; row < n_; ++row) {
      const double ji = J_(row, i), jj = J_(row, i + 1);
      J_(row, i) = c * ji + s * jj;
      J_(row, i + 1) = -s * ji + c * jj;
    }
  }
}

const DenseQpResult& DenseQp::solve(const Eigen::Ref<const Eigen::VectorXd>& f,
                                    const Eigen::Ref<const Eigen::VectorXd>& b,
                                    const Eigen::Ref<const Eigen::VectorXd>& lb,
                                    const Eigen::Ref<const Eigen::VectorXd>& ub, double time_limit) {
  if (f.size() != n_) throw std::invalid_argument("f must have " + std::to_string(n_) + " entries, got " + std::to_string(f.size()));
  if (b.size() != m_) throw std::invalid_argument("b must have " + std::to_string(m_) + " entries, got " + std::to_string(b.size()));
  if (lb.size() != 0 && lb.size() != n_) throw std::invalid_argument("lb must have 0 or " + std::to_string(n_) + " entries, got " + std::to_string(lb.size()));
  if (ub.size() != 0 && ub.size() != n_) throw std::invalid_argument("ub must have 0 or " + std::to_string(n_) + " entries, got " + std::to_string(ub.size()));
  if (!f.allFinite()) throw std::invalid_argument("f must be finite");
  if (b.hasNaN()) throw std::invalid_argument("b must not contain NaN");
  if (lb.hasNaN()) throw std::invalid_argument("lb must not contain NaN");
  if (ub.hasNaN()) throw std::invalid_argument("ub must not contain NaN");
  const auto t0 = std::chrono::steady_clock::now();
  DenseQpResult& res = result_;
  bb_ = b;
  if (lb.size()) lo_ = lb; else lo_.setConstant(-kInf);
  if (ub.size()) hi_ = ub; else hi_.setConstant(kInf);
  res.multipliers.setZero();
  res.bound_multipliers.setZero();
  res.active.clear();
  res.iterations = 0;
  res.success = false;
  for (Eigen::Index j = 0; j < n_; ++j) {
    if (lo_(j) > hi_(j) || lo_(j) == kInf || hi_(j) == -kInf) {
      res.status = DenseQpStatus::infeasible;
      res.message = "infeasible: a lower bound exceeds its upper bound";
      res.x.setZero();
      res.objective = kInf;
      return res;
    }
  }
  // Unconstrained minimum x = -H^-1 f; J = L^-T (Q = I), no active constraint.
  Eigen::VectorXd& x = res.x;
  x = -f;
  llt_.matrixL().solveInPlace(x);
  llt_.matrixU().solveInPlace(x);
  J_ = J0_;
  q_ = 0;
  act_.clear();
  std::fill(is_active_.begin(), is_active_.end(), 0);
  const int total = static_cast<int>(m_ + 2 * n_);
  auto violation = [&](int k) {
    // Normalized violation of constraint k (> 0: violated beyond the tolerance), 0 otherwise.
    double b0, norm;
    if (k < m_) {
      b0 = bb_(k);
      norm = anorm_(k);
    } else if (k < m_ + n_) {
      b0 = lo_(k - m_);
      norm = 1.0;
    } else {
      b0 = hi_(k - m_ - n_);
      norm = 1.0;
    }
    if (!std::isfinite(b0)) {
      if (b0 == -kInf && k < m_) return kInf;  // A_k x <= -inf: infeasible row
      return 0.0;
    }
    const double s = residual(k);
    if (!(s < -opt_.feasibility_tolerance * std::max(1.0, std::abs(b0)))) return 0.0;
    return norm > 0.0 ? -s / norm : kInf;
  };

  const bool timed = std::isfinite(time_limit);
  while (true) {
    // Step 1: a violated constraint p (of the previous active set first, when warm).
    int p = -1;
    double worst = 0.0;
    auto consider = [&](int k) {
      if (is_active_[static_cast<std::size_t>(k)]) return;
      const double v = violation(k);
      if (v > worst) {
        worst = v;
        p = k;
      }
    };
    if (opt_.warm_start) {
      for (int k : previous_) consider(k);
    }
    if (p < 0) {
      for (int k = 0; k < total; ++k) consider(k);
    }
    if (p < 0) {
      res.status = DenseQpStatus::optimal;
      res.success = true;
      res.message = "optimal (Goldfarb-Idnani: every constraint satisfied, multipliers >= 0)";
      break;
    }
    double up = 0.0;  // multiplier of p
    bool added = false, failed = false;
    while (!added) {
      if (res.iterations >= opt_.max_iterations) {
        res.status = DenseQpStatus::iteration_limit;
        res.message = "iteration limit reached before the optimum (the iterate is not feasible)";
        failed = true;
        break;
      }
      if (timed && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > time_limit) {
        res.status = DenseQpStatus::time_limit;
        res.message = "time limit reached before the optimum (the iterate is not feasible)";
        failed = true;
        break;
      }
      // Step 2(a): primal direction z = J2 J2' n_p and dual direction r = R^-1 J1' n_p.
      normal_times(p, d_);
      const Eigen::Index free = n_ - q_;
      z_.noalias() = J_.rightCols(free) * d_.tail(free);
      r_.head(q_) = d_.head(q_);
      R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r_.head(q_));
      // Step 2(b): partial step (the first active multiplier to reach zero) and full step.
      double t1 = kInf;
      Eigen::Index drop = -1;
      for (Eigen::Index j = 0; j < q_; ++j) {
        if (r_(j) > 0.0 && u_(j) / r_(j) < t1) {
          t1 = u_(j) / r_(j);
          drop = j;
        }
      }
      const double d2 = d_.tail(free).squaredNorm();
      const bool dependent = !(d2 > kDependent * kDependent * d_.squaredNorm()) || d2 == 0.0;
      const double s = residual(p);
      const double t2 = dependent ? kInf : -s / d2;
      // Step 2(c).
      if (t1 == kInf && t2 == kInf) {
        res.status = DenseQpStatus::infeasible;
        res.message = "infeasible: the constraints have no common point";
        failed = true;
        break;
      }
      if (t2 == kInf) {
        // Dual step only: p depends on the active normals; drop the blocking one.
        u_.head(q_) -= t1 * r_.head(q_);
        up += t1;
        drop_from_active(drop);
        ++res.iterations;
        continue;
      }
      const double t = std::min(t1, t2);
      x += t * z_;
      u_.head(q_) -= t * r_.head(q_);
      up += t;
      if (t2 <= t1) {
        add_to_active(p);
        u_(q_ - 1) = up;
        added = true;
      } else {
        drop_from_active(drop);
      }
      ++res.iterations;
    }
    if (failed) break;
  }
  if (res.success) previous_.assign(act_.begin(), act_.end());
  for (Eigen::Index j = 0; j < q_; ++j) {
    const int k = act_[static_cast<std::size_t>(j)];
    res.active.push_back(k);
    if (k < m_) {
      res.multipliers(k) = u_(j);
    } else if (k < m_ + n_) {
      res.bound_multipliers(k - m_) = -u_(j);
    } else {
      res.bound_multipliers(k - m_ - n_) = u_(j);
    }
  }
  z_.noalias() = H_ * x;
  res.objective = 0.5 * x.dot(z_) + f.dot(x);
  return res;
}

}  // namespace fracpp::control
