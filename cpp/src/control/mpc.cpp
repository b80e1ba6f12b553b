#include "fracpp/control/mpc.hpp"

#include <nlopt.h>

#include <Eigen/Eigenvalues>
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

Eigen::VectorXd sized_or_default(const Eigen::VectorXd& v, Eigen::Index n, double fill, const char* name) {
  if (v.size() == 0) return Eigen::VectorXd::Constant(n, fill);
  if (v.size() != n) {
    throw std::invalid_argument(std::string(name) + " must have " + std::to_string(n) + " entries, got " +
                                std::to_string(v.size()));
  }
  return v;
}

void require_weights(const Eigen::VectorXd& w, const char* name) {
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    if (!(std::isfinite(w(i)) && w(i) >= 0.0)) {
      throw std::invalid_argument(std::string(name) + " must be finite and >= 0, got " + fmt(w(i)) + " at " +
                                  std::to_string(i));
    }
  }
}

void require_bounds(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const char* lo_name, const char* hi_name) {
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    if (std::isnan(lo(i)) || lo(i) == kInf) {
      throw std::invalid_argument(std::string(lo_name) + " must be a number < inf, got " + fmt(lo(i)));
    }
    if (std::isnan(hi(i)) || hi(i) == -kInf) {
      throw std::invalid_argument(std::string(hi_name) + " must be a number > -inf, got " + fmt(hi(i)));
    }
    if (lo(i) > hi(i)) {
      throw std::invalid_argument(std::string(lo_name) + " must be <= " + hi_name + ", got " + fmt(lo(i)) + " > " +
                                  fmt(hi(i)) + " on channel " + std::to_string(i));
    }
  }
}

// Smallest eigenvalue relative to the largest, of a symmetric matrix (construction only).
void require_positive_definite(const Eigen::MatrixXd& H, const char* what) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H, Eigen::EigenvaluesOnly);
  const double lo = es.eigenvalues().minCoeff(), hi = es.eigenvalues().maxCoeff();
  if (!(hi > 0.0 && lo > 1e-12 * hi)) {
    throw std::invalid_argument(std::string("wy, wu, wdu: the Hessian of the condensed cost") + what +
                                " is not positive definite (eigenvalues in [" + fmt(lo) + ", " + fmt(hi) +
                                "]); give wdu > 0 or wu > 0, or outputs that see every move");
  }
}

}  // namespace

struct Mpc::Callbacks {
  static double objective(unsigned n, const double* x, double* grad, void* data) {
    auto* self = static_cast<Mpc*>(data);
    ++self->evaluations_;
    self->from_solver(x, self->z_);
    const double f = self->cost_and_gradient(self->z_.data(), grad ? self->gs_.data() : nullptr);
    if (grad) {
      Eigen::Map<Eigen::VectorXd> gx(grad, n);
      if (self->whiten_) {
        gx.noalias() = self->Tu_.transpose() * self->gs_;
      } else {
        gx = self->gs_.cwiseQuotient(self->scale_);
      }
    }
    return f;
  }
  static void constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
    auto* self = static_cast<Mpc*>(data);
    self->from_solver(x, self->z_);
    if (self->whiten_) {
      // Linear map: every constraint is linear in z, so its Jacobian in x is fixed (Jx_); NLopt
      // sees the working set only.
      self->constraints(self->call_.data(), self->z_.data(), nullptr);
      for (unsigned k = 0; k < m; ++k) {
        const int i = self->work_[k];
        result[k] = self->call_(i);
        if (grad) std::copy(self->Jx_.data() + i * n, self->Jx_.data() + (i + 1) * n, grad + k * n);
      }
      return;
    }
    self->constraints(result, self->z_.data(), grad);
    if (grad) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(grad, m, n);
      J = J * self->scale_.cwiseInverse().asDiagonal();
    }
  }
};

void Mpc::from_solver(const double* x, Eigen::VectorXd& z) const {
  const Eigen::Map<const Eigen::VectorXd> xs(x, nz_);
  if (whiten_) {
    z.noalias() = Tu_ * xs;
  } else {
    z = xs.cwiseQuotient(scale_);
  }
}

void Mpc::to_solver(const Eigen::VectorXd& z, double* x) const {
  Eigen::Map<Eigen::VectorXd> xs(x, nz_);
  if (whiten_) {
    xs.noalias() = Lt_ * z;
  } else {
    xs = z.cwiseProduct(scale_);
  }
}

Mpc::Mpc(const MpcModel& model, const MpcOptions& options) : model_(model), opt_(options) {
  model_.validate();
  split_ = model_.input_map == MpcInputMap::split_sign;
  n_ = model_.n_states();
  m_ = model_.n_inputs();
  ny_ = model_.n_outputs();
  nv_ = model_.B.cols();
  if (opt_.Np < 1) throw std::invalid_argument("Np must be >= 1, got " + std::to_string(opt_.Np));
  if (opt_.Nu < 1 || opt_.Nu > opt_.Np) {
    throw std::invalid_argument("Nu must be in [1, Np = " + std::to_string(opt_.Np) + "], got " +
                                std::to_string(opt_.Nu));
  }
  if (split_ && opt_.solver == MpcSolver::active_set) {
    throw std::invalid_argument("solver: active_set needs the linear input map (split_sign is solved by nlopt or auto)");
  }
  Np_ = opt_.Np;
  Nu_ = opt_.Nu;
  nu_ = Nu_ * m_;
  opt_.wy = sized_or_default(opt_.wy, ny_, 1.0, "wy");
  opt_.wu = sized_or_default(opt_.wu, m_, 0.0, "wu");
  opt_.wdu = sized_or_default(opt_.wdu, m_, 0.1, "wdu");
  opt_.u_target = sized_or_default(opt_.u_target, m_, 0.0, "u_target");
  opt_.u_min = sized_or_default(opt_.u_min, m_, -kInf, "u_min");
  opt_.u_max = sized_or_default(opt_.u_max, m_, kInf, "u_max");
  opt_.du_min = sized_or_default(opt_.du_min, m_, -kInf, "du_min");
  opt_.du_max = sized_or_default(opt_.du_max, m_, kInf, "du_max");
  opt_.y_min = sized_or_default(opt_.y_min, ny_, -kInf, "y_min");
  opt_.y_max = sized_or_default(opt_.y_max, ny_, kInf, "y_max");
  require_weights(opt_.wy, "wy");
  require_weights(opt_.wu, "wu");
  require_weights(opt_.wdu, "wdu");
  if (!opt_.u_target.allFinite()) throw std::invalid_argument("u_target must be finite");
  require_bounds(opt_.u_min, opt_.u_max, "u_min", "u_max");
  require_bounds(opt_.y_min, opt_.y_max, "y_min", "y_max");
  for (Eigen::Index c = 0; c < m_; ++c) {
    // Moves after Nu are zero, so 0 must be an admissible move (and a hard constraint feasible).
    if (!(opt_.du_min(c) < 0.0) || std::isnan(opt_.du_min(c))) {
      throw std::invalid_argument("du_min must be < 0 (moves after Nu are zero), got " + fmt(opt_.du_min(c)) +
                                  " on channel " + std::to_string(c));
    }
    if (!(opt_.du_max(c) > 0.0) || std::isnan(opt_.du_max(c))) {
      throw std::invalid_argument("du_max must be > 0 (moves after Nu are zero), got " + fmt(opt_.du_max(c)) +
                                  " on channel " + std::to_string(c));
    }
  }
  if (!(std::isfinite(opt_.slack_weight) && opt_.slack_weight > 0.0)) {
    throw std::invalid_argument("slack_weight must be positive and finite, got " + fmt(opt_.slack_weight));
  }
  if (!(std::isfinite(opt_.slack_linear_weight) && opt_.slack_linear_weight >= 0.0)) {
    throw std::invalid_argument("slack_linear_weight must be finite and >= 0, got " + fmt(opt_.slack_linear_weight));
  }
  if (!(opt_.time_budget > 0.0)) throw std::invalid_argument("time_budget must be > 0 (inf = none), got " + fmt(opt_.time_budget));
  if (opt_.max_iterations < 1) {
    throw std::invalid_argument("max_iterations must be >= 1, got " + std::to_string(opt_.max_iterations));
  }
  if (!(std::isfinite(opt_.tolerance) && opt_.tolerance >= 0.0)) {
    throw std::invalid_argument("tolerance must be finite and >= 0, got " + fmt(opt_.tolerance));
  }

  // Markov parameters M_0 = D, M_t = C A^{t-1} B, their sums S_t, and F = [C A; ...; C A^Np].
  const Eigen::MatrixXd& A = model_.A;
  std::vector<Eigen::MatrixXd> M(static_cast<std::size_t>(Np_ + 1)), S(static_cast<std::size_t>(Np_ + 1));
  F_.resize(Np_ * ny_, n_);
  Eigen::MatrixXd CA = model_.C;
  M[0] = model_.D;
  for (Eigen::Index t = 1; t <= Np_; ++t) {
    M[static_cast<std::size_t>(t)] = CA * model_.B;
    CA = CA * A;
    F_.middleRows((t - 1) * ny_, ny_) = CA;
  }
  S[0] = M[0];
  for (std::size_t t = 1; t < M.size(); ++t) S[t] = S[t - 1] + M[t];
  // G: y(k+j) in the blocked model inputs v_0 .. v_{Nu-1} (v_{Nu-1} held from Nu-1 to Np).
  G_ = Eigen::MatrixXd::Zero(Np_ * ny_, Nu_ * nv_);
  for (Eigen::Index j = 1; j <= Np_; ++j) {
    for (Eigen::Index l = 0; l < Nu_; ++l) {
      if (j < l) continue;
      const Eigen::MatrixXd& blk = l < Nu_ - 1 ? M[static_cast<std::size_t>(j - l)] : S[static_cast<std::size_t>(j - l)];
      G_.block((j - 1) * ny_, l * nv_, ny_, nv_) = blk;
    }
  }
  if (split_) {
    Gp_.resize(Np_ * ny_, nu_);
    Gm_.resize(Np_ * ny_, nu_);
    for (Eigen::Index l = 0; l < Nu_; ++l) {
      Gp_.middleCols(l * m_, m_) = G_.middleCols(l * nv_, m_);
      Gm_.middleCols(l * m_, m_) = G_.middleCols(l * nv_ + m_, m_);
    }
  }
  const double gmax = G_.cwiseAbs().maxCoeff();
  auto reaches = [&](const Eigen::MatrixXd& Gu, Eigen::Index c) {
    double mx = 0.0;
    for (Eigen::Index l = 0; l < Nu_; ++l) mx = std::max(mx, Gu.col(l * m_ + c).cwiseAbs().maxCoeff());
    return gmax > 0.0 && mx > 1e-12 * gmax;
  };
  for (Eigen::Index c = 0; c < m_; ++c) {
    const bool ok = split_ ? reaches(Gp_, c) && reaches(Gm_, c) : reaches(G_, c);
    if (!ok) {
      throw std::invalid_argument("Np: input " + std::to_string(c) + (split_ ? " (one of its signs)" : "") +
                                  " does not affect the outputs within the prediction horizon Np = " +
                                  std::to_string(Np_) + " (a delay longer than the horizon?)");
    }
  }

  wyb_ = opt_.wy.replicate(Np_, 1);
  wub_ = opt_.wu.replicate(Nu_, 1);
  wub_.tail(m_) *= static_cast<double>(Np_ - Nu_ + 1);
  wdub_ = opt_.wdu.replicate(Nu_, 1);
  utb_ = opt_.u_target.replicate(Nu_, 1);
  // The input and move terms of the Hessian: diag(wu x multiplicity) + Dd' diag(wdu) Dd.
  Eigen::MatrixXd Hu = wub_.asDiagonal();
  for (Eigen::Index l = 0; l < Nu_; ++l) {
    for (Eigen::Index c = 0; c < m_; ++c) {
      const Eigen::Index i = l * m_ + c;
      Hu(i, i) += opt_.wdu(c);
      if (l + 1 < Nu_) {
        Hu(i, i) += opt_.wdu(c);
        Hu(i, i + m_) -= opt_.wdu(c);
        Hu(i + m_, i) -= opt_.wdu(c);
      }
    }
  }
  Eigen::VectorXd hdiag;
  if (!split_) {
    GtW_ = G_.transpose() * wyb_.asDiagonal();
    H_ = GtW_ * G_ + Hu;
    require_positive_definite(H_, "");
    llt_.compute(H_);
    hdiag = H_.diagonal();
  } else {
    const Eigen::MatrixXd Hp = Gp_.transpose() * wyb_.asDiagonal() * Gp_ + Hu;
    const Eigen::MatrixXd Hm = Gm_.transpose() * wyb_.asDiagonal() * Gm_ + Hu;
    require_positive_definite(Hp, " (all inputs positive)");
    require_positive_definite(Hm, " (all inputs negative)");
    hdiag = 0.5 * (Hp.diagonal() + Hm.diagonal());
  }

  for (Eigen::Index c = 0; c < m_; ++c) {
    if (std::isfinite(opt_.du_max(c))) rate_.push_back({c, 1.0, opt_.du_max(c)});
    if (std::isfinite(opt_.du_min(c))) rate_.push_back({c, -1.0, opt_.du_min(c)});
  }
  for (Eigen::Index i = 0; i < ny_; ++i) {
    if (std::isfinite(opt_.y_max(i))) soft_.push_back({i, 1.0, opt_.y_max(i)});
    if (std::isfinite(opt_.y_min(i))) soft_.push_back({i, -1.0, opt_.y_min(i)});
  }
  nz_ = nu_;
  nrate_ = static_cast<Eigen::Index>(rate_.size()) * Nu_;

  scale_ = hdiag.cwiseSqrt();
  lb_.resize(nz_);
  ub_.resize(nz_);
  lb_.head(nu_) = opt_.u_min.replicate(Nu_, 1);
  ub_.head(nu_) = opt_.u_max.replicate(Nu_, 1);
  lbs_ = lb_.cwiseProduct(scale_);
  ubs_ = ub_.cwiseProduct(scale_);

  const bool constrained = nrate_ > 0;
  // SLSQP on the linear map works in whitened variables x = L' U (H = L L'): its quasi-Newton
  // start (the identity) is then the exact Hessian and the first QP subproblem is the problem
  // itself; the input bounds become linear constraints. Otherwise the variables are scaled by
  // sqrt(diag H) and the input bounds stay bounds.
  whiten_ = constrained && !split_;
  if (whiten_) {
    const Eigen::MatrixXd L = llt_.matrixL();
    Lt_ = L.transpose();
    Tu_ = Lt_.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(nu_, nu_));
    for (Eigen::Index c = 0; c < m_; ++c) {
      if (std::isfinite(opt_.u_max(c))) ubound_.push_back({c, 1.0, opt_.u_max(c)});
      if (std::isfinite(opt_.u_min(c))) ubound_.push_back({c, -1.0, opt_.u_min(c)});
    }
    lbs_.head(nu_).setConstant(-kInf);
    ubs_.head(nu_).setConstant(kInf);
  }
  nbound_ = static_cast<Eigen::Index>(ubound_.size()) * Nu_;
  nc_ = nrate_ + nbound_;
  const nlopt_algorithm algorithm = constrained ? NLOPT_LD_SLSQP
                                    : opt_.bound_solver == MpcBoundSolver::ccsaq ? NLOPT_LD_CCSAQ
                                                                                 : NLOPT_LD_LBFGS;
  solver_ = nlopt_create(algorithm, static_cast<unsigned>(nz_));
  if (solver_ == nullptr) throw std::runtime_error("Mpc: nlopt_create failed");
  nlopt_set_lower_bounds(solver_, lbs_.data());
  nlopt_set_upper_bounds(solver_, ubs_.data());
  nlopt_set_min_objective(solver_, &Callbacks::objective, this);
  if (constrained) {
    tol_ = Eigen::VectorXd::Constant(nc_, 1e-10);
    nlopt_add_inequality_mconstraint(solver_, static_cast<unsigned>(nc_), &Callbacks::constraints, this, tol_.data());
  }
  nlopt_set_ftol_rel(solver_, opt_.tolerance);
  nlopt_set_xtol_rel(solver_, opt_.tolerance);
  nlopt_set_maxeval(solver_, opt_.max_iterations);
  if (std::isfinite(opt_.time_budget)) nlopt_set_maxtime(solver_, opt_.time_budget);

  x_ = Eigen::VectorXd::Zero(n_);
  x_solve_ = x_;
  d_ = Eigen::VectorXd::Zero(ny_);
  u_prev_ = Eigen::VectorXd::Zero(m_);
  u_out_ = Eigen::VectorXd::Zero(m_);
  R_.resize(Np_ * ny_);
  base_.resize(Np_ * ny_);
  yhat_.resize(Np_ * ny_);
  e_.resize(Np_ * ny_);
  w_.resize(Np_ * ny_);
  g_.resize(nu_);
  vstack_.resize(Nu_ * nv_);
  gp_.resize(nu_);
  gm_.resize(nu_);
  z_.resize(nz_);
  zstart_ = Eigen::VectorXd::Zero(nz_);
  zsol_ = Eigen::VectorXd::Zero(nz_);
  zalt_ = Eigen::VectorXd::Zero(nz_);
  xs_.resize(nz_);
  gs_.resize(nz_);
  reset();
  if (whiten_) {
    call_.resize(nc_);
    work_.reserve(static_cast<std::size_t>(nc_) + 1);
    in_work_.assign(static_cast<std::size_t>(nc_), 0);
    active_.assign(static_cast<std::size_t>(nc_), 0);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Jz(nc_, nz_);
    Eigen::VectorXd c(nc_);
    constraints(c.data(), zstart_.data(), Jz.data());
    Jx_ = Jz * Tu_;
  }
  if (!split_ && opt_.solver != MpcSolver::nlopt) {
    // The condensed QP in [U; s]: 1/2 [U; s]' diag(H, rho I) [U; s] + g' U + rho1/2 1's = (J - c0) / 2, rows
    // sign (u_i - u_{i-m}) <= sign du_bound (rate) and sign (G_r U - s_(j,b)) <= sign (bound - base_r)
    // (soft), bounds u_min <= U <= u_max and s >= 0.
    const Eigen::Index nsoft = static_cast<Eigen::Index>(soft_.size());
    const Eigen::Index ns = Np_ * nsoft, nq = nu_ + ns;
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(nq, nq);
    P.topLeftCorner(nu_, nu_) = H_;
    P.diagonal().tail(ns).setConstant(opt_.slack_weight);
    Eigen::MatrixXd Aq = Eigen::MatrixXd::Zero(nrate_ + ns, nq);
    Eigen::Index row = 0;
    for (Eigen::Index l = 0; l < Nu_; ++l) {
      for (const Bound& b : rate_) {
        const Eigen::Index i = l * m_ + b.channel;
        Aq(row, i) = b.sign;
        if (l > 0) Aq(row, i - m_) = -b.sign;
        ++row;
      }
    }
    for (Eigen::Index j = 0; j < Np_; ++j) {
      for (Eigen::Index k = 0; k < nsoft; ++k) {
        const Bound& b = soft_[static_cast<std::size_t>(k)];
        Aq.row(row).head(nu_) = b.sign * G_.row(j * ny_ + b.channel);
        Aq(row, nu_ + j * nsoft + k) = -1.0;
        ++row;
      }
    }
    DenseQpOptions qo;
    qo.max_iterations = opt_.max_iterations;
    qp_ = std::make_unique<DenseQp>(P, Aq, qo);
    warm_.reserve(static_cast<std::size_t>(2 * nq));
    qf_ = Eigen::VectorXd::Zero(nq);
    qf_.tail(ns).setConstant(0.5 * opt_.slack_linear_weight);
    qb_ = Eigen::VectorXd::Zero(nrate_ + ns);
    qlb_.resize(nq);
    qub_.resize(nq);
    qlb_.head(nu_) = lb_;
    qub_.head(nu_) = ub_;
    qlb_.tail(ns).setZero();
    qub_.tail(ns).setConstant(kInf);
  }
  // Sparse products for the per-step model update and free response when they pay (the kernel
  // models are block diagonal with sparse blocks); exact zeros only are dropped.
  auto sparse_enough = [](const Eigen::MatrixXd& M) {
    return M.size() >= 1024 && 4 * (M.array() != 0.0).count() <= M.size();
  };
  sparse_A_ = sparse_enough(model_.A);
  if (sparse_A_) As_ = model_.A.sparseView();
  sparse_F_ = sparse_enough(F_);
  if (sparse_F_) Fs_ = F_.sparseView();
}

void Mpc::solve_active_set(std::chrono::steady_clock::time_point t0, MpcStatus& st) {
  qf_.head(nu_) = g_;
  Eigen::Index row = 0;
  for (Eigen::Index l = 0; l < Nu_; ++l) {
    for (const Bound& b : rate_) {
      qb_(row++) = b.sign * (b.value + (l == 0 ? u_prev_(b.channel) : 0.0));
    }
  }
  for (Eigen::Index j = 0; j < Np_; ++j) {
    for (const Bound& b : soft_) qb_(row++) = b.sign * (b.value - base_(j * ny_ + b.channel));
  }
  const double left = opt_.time_budget - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  st.active_set = true;
  if (!(left > 0.0)) {
    st.status = MpcSolveStatus::time_budget;
    st.message = "time budget reached before the QP: the shifted plan, projected on the bounds, is applied";
    zsol_ = zstart_;
    return;
  }
  const DenseQpResult& r = qp_->solve(qf_, qb_, qlb_, qub_, left);
  st.iterations = r.iterations;
  switch (r.status) {
    case DenseQpStatus::optimal: {
      // The next step's problem is this one a sample later: its active set shifted by one move
      // (rate rows, input bounds) or one sample (soft rows, slacks), the held last move and the
      // last sample kept as well, is the likely final set; DenseQp tries it first.
      const Eigen::Index nsoft = static_cast<Eigen::Index>(soft_.size()), nrb = static_cast<Eigen::Index>(rate_.size());
      const Eigen::Index mrows = nrate_ + Np_ * nsoft, nq = nu_ + Np_ * nsoft;
      warm_.clear();
      auto push = [&](Eigen::Index k) {
        if (warm_.size() < warm_.capacity()) warm_.push_back(static_cast<int>(k));
      };
      // Block of `width` indices per step, `steps` steps from `start`: step t -> t - 1 (t = 0
      // dropped), the last step also kept.
      auto shift = [&](Eigen::Index k, Eigen::Index start, Eigen::Index width, Eigen::Index steps) {
        const Eigen::Index t = (k - start) / width;
        if (t > 0) push(k - width);
        if (t == steps - 1) push(k);
      };
      for (int k : r.active) {
        if (k < nrate_) {
          shift(k, 0, nrb, Nu_);
        } else if (k < mrows) {
          shift(k, nrate_, nsoft, Np_);
        } else {
          const Eigen::Index side = k < mrows + nq ? mrows : mrows + nq, v = k - side;
          if (v < nu_) {
            shift(k, side, m_, Nu_);
          } else {
            shift(k, side + nu_, nsoft, Np_);
          }
        }
      }
      qp_->set_warm_start(warm_.data(), warm_.size());
      zsol_ = r.x.head(nu_);
      project(zsol_.data());  // removes rounding-level excess over the hard bounds
      st.status = MpcSolveStatus::converged;
      st.success = true;
      st.message = "optimal (active-set QP, Goldfarb-Idnani)";
      break;
    }
    case DenseQpStatus::iteration_limit:
      zsol_ = zstart_;
      st.status = MpcSolveStatus::iteration_limit;
      st.message = "QP iteration limit reached: the shifted plan, projected on the bounds, is applied";
      break;
    case DenseQpStatus::time_limit:
      zsol_ = zstart_;
      st.status = MpcSolveStatus::time_budget;
      st.message = "time budget reached in the QP: the shifted plan, projected on the bounds, is applied";
      break;
    default:
      zsol_ = zstart_;
      st.status = MpcSolveStatus::fallback;
      st.message = "the QP reported its hard constraints infeasible (rounding): the shifted plan, projected, is applied";
      break;
  }
}

Mpc::~Mpc() {
  if (solver_ != nullptr) nlopt_destroy(solver_);
}

void Mpc::reset(const Eigen::Ref<const Eigen::VectorXd>& x0, const Eigen::Ref<const Eigen::VectorXd>& u0) {
  if (x0.size() != 0 && x0.size() != n_) {
    throw std::invalid_argument("x0 must have n_states = " + std::to_string(n_) + " entries, got " +
                                std::to_string(x0.size()));
  }
  if (u0.size() != 0 && u0.size() != m_) {
    throw std::invalid_argument("u0 must have " + std::to_string(m_) + " entries, got " + std::to_string(u0.size()));
  }
  if (x0.size() && !x0.allFinite()) throw std::invalid_argument("x0 must be finite");
  if (u0.size()) {
    for (Eigen::Index c = 0; c < m_; ++c) {
      if (!(u0(c) >= opt_.u_min(c) && u0(c) <= opt_.u_max(c))) {
        throw std::invalid_argument("u0 must lie within [u_min, u_max], got " + fmt(u0(c)) + " on channel " +
                                    std::to_string(c));
      }
    }
  }
  if (x0.size()) x_ = x0; else x_.setZero();
  if (u0.size()) {
    u_prev_ = u0;
  } else {
    u_prev_ = Eigen::VectorXd::Zero(m_).cwiseMax(opt_.u_min).cwiseMin(opt_.u_max);
  }
  u_out_ = u_prev_;
  x_solve_ = x_;
  d_.setZero();
  base_ = F_ * x_;
  R_ = base_;
  have_plan_ = false;
  if (qp_) qp_->reset_warm_start();
  zsol_.head(nu_) = u_prev_.replicate(Nu_, 1);
  status_ = MpcStatus{};
}

void Mpc::input_map(const double* u, Eigen::VectorXd& v) const {
  if (!split_) {
    v = Eigen::Map<const Eigen::VectorXd>(u, nu_);
    return;
  }
  for (Eigen::Index l = 0; l < Nu_; ++l) {
    for (Eigen::Index c = 0; c < m_; ++c) {
      const double x = u[l * m_ + c];
      v(l * nv_ + c) = x > 0.0 ? x : 0.0;
      v(l * nv_ + m_ + c) = x < 0.0 ? x : 0.0;
    }
  }
}

void Mpc::residual(const double* u) {
  input_map(u, vstack_);
  yhat_ = base_;
  yhat_.noalias() += G_ * vstack_;
}

double Mpc::cost_and_gradient(const double* z, double* grad) {
  const Eigen::Map<const Eigen::VectorXd> U(z, nu_);
  double J;
  if (!split_) {
    // J = U' H U + 2 g' U + c0 with g and c0 formed by step() (base_ and R_ fixed over the solve).
    gp_.noalias() = H_ * U;
    J = U.dot(gp_) + 2.0 * g_.dot(U) + c0_;
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, nu_) = 2.0 * (gp_ + g_);
  } else {
    residual(z);
    e_ = yhat_ - R_;
    w_ = wyb_.cwiseProduct(e_);
    J = e_.dot(w_);
    if (grad) {
      gp_.noalias() = Gp_.transpose() * w_;
      gm_.noalias() = Gm_.transpose() * w_;
    }
    for (Eigen::Index i = 0; i < nu_; ++i) {
      const double du = z[i] - (i < m_ ? u_prev_(i) : z[i - m_]);
      const double eu = z[i] - utb_(i);
      J += wub_(i) * eu * eu + wdub_(i) * du * du;
      if (grad) grad[i] = 2.0 * ((z[i] >= 0.0 ? gp_(i) : gm_(i)) + wub_(i) * eu + wdub_(i) * du);
    }
    if (grad) {
      for (Eigen::Index i = 0; i + m_ < nu_; ++i) grad[i] -= 2.0 * wdub_(i + m_) * (z[i + m_] - z[i]);
    }
  }
  if (!soft_.empty()) {
    // Soft output bounds: rho sum_j max(0, sign (y - bound))^2 (the per-sample slacks eliminated).
    if (!split_) residual(z);
    w_.setZero();
    for (Eigen::Index j = 0; j < Np_; ++j) {
      for (const Bound& b : soft_) {
        const Eigen::Index r = j * ny_ + b.channel;
        const double v = b.sign * (yhat_(r) - b.value);
        if (v > 0.0) {
          J += (opt_.slack_weight * v + opt_.slack_linear_weight) * v;
          w_(r) += (opt_.slack_weight * v + 0.5 * opt_.slack_linear_weight) * b.sign;
        }
      }
    }
    if (grad) {
      Eigen::Map<Eigen::VectorXd> gU(grad, nu_);
      if (!split_) {
        gm_.noalias() = G_.transpose() * w_;
        gU += 2.0 * gm_;
      } else {
        gp_.noalias() = Gp_.transpose() * w_;
        gm_.noalias() = Gm_.transpose() * w_;
        for (Eigen::Index i = 0; i < nu_; ++i) gU(i) += 2.0 * (z[i] >= 0.0 ? gp_(i) : gm_(i));
      }
    }
  }
  return J;
}

void Mpc::constraints(double* result, const double* z, double* grad) {
  const Eigen::Index n = nz_;
  if (grad) std::fill(grad, grad + nc_ * n, 0.0);
  Eigen::Index row = 0;
  for (Eigen::Index l = 0; l < Nu_; ++l) {
    for (const Bound& b : rate_) {
      const Eigen::Index i = l * m_ + b.channel;
      const double prev = l == 0 ? u_prev_(b.channel) : z[i - m_];
      result[row] = b.sign * (z[i] - prev - b.value);
      if (grad) {
        grad[row * n + i] = b.sign;
        if (l > 0) grad[row * n + i - m_] = -b.sign;
      }
      ++row;
    }
  }
  for (Eigen::Index l = 0; l < Nu_; ++l) {
    for (const Bound& b : ubound_) {
      const Eigen::Index i = l * m_ + b.channel;
      result[row] = b.sign * (z[i] - b.value);
      if (grad) grad[row * n + i] = b.sign;
      ++row;
    }
  }
}

void Mpc::project(double* z) {
  for (Eigen::Index l = 0; l < Nu_; ++l) {
    for (Eigen::Index c = 0; c < m_; ++c) {
      const Eigen::Index i = l * m_ + c;
      const double prev = l == 0 ? u_prev_(c) : z[i - m_];
      const double lo = std::max(opt_.u_min(c), prev + opt_.du_min(c));
      const double hi = std::min(opt_.u_max(c), prev + opt_.du_max(c));
      z[i] = std::isfinite(z[i]) ? std::min(std::max(z[i], lo), hi) : prev;
    }
  }
}

double Mpc::soft_violation(const double* z) {
  if (soft_.empty()) return 0.0;
  residual(z);
  double v = 0.0;
  for (Eigen::Index j = 0; j < Np_; ++j) {
    for (const Bound& b : soft_) v = std::max(v, b.sign * (yhat_(j * ny_ + b.channel) - b.value));
  }
  return v;
}

double Mpc::hard_violation(const double* z) const {
  double v = 0.0;
  for (Eigen::Index l = 0; l < Nu_; ++l) {
    for (Eigen::Index c = 0; c < m_; ++c) {
      const Eigen::Index i = l * m_ + c;
      const double du = z[i] - (l == 0 ? u_prev_(c) : z[i - m_]);
      v = std::max({v, opt_.u_min(c) - z[i], z[i] - opt_.u_max(c), opt_.du_min(c) - du, du - opt_.du_max(c)});
    }
  }
  return v;
}

void Mpc::start_plan(bool shifted) {
  if (shifted && have_plan_) {
    for (Eigen::Index i = 0; i < nu_; ++i) zstart_(i) = i + m_ < nu_ ? zsol_(i + m_) : zsol_(i);
  } else {
    zstart_.head(nu_) = u_prev_.replicate(Nu_, 1);
  }
  project(zstart_.data());
}

int Mpc::solve_working_set(std::chrono::steady_clock::time_point t0, double& f) {
  // SLSQP's cost grows with its constraint count (its QP subproblem is a dense NNLS over all of
  // them), so it is given a working set: the constraints violated by the unconstrained optimum
  // (in z_) or active at the previous solution; constraints its solution violates are added and
  // the solve repeated from there. The problem is convex, so a working-set optimum that satisfies
  // every constraint is the optimum of the whole problem.
  constraints(call_.data(), z_.data(), nullptr);
  for (Eigen::Index i = 0; i < nc_; ++i) in_work_[static_cast<std::size_t>(i)] = call_(i) > 0.0 || active_[static_cast<std::size_t>(i)];
  nlopt_result r = NLOPT_FAILURE;
  for (int round = 0; round < 20; ++round) {
    work_.clear();
    for (Eigen::Index i = 0; i < nc_; ++i) {
      if (in_work_[static_cast<std::size_t>(i)]) work_.push_back(static_cast<int>(i));
    }
    if (work_.empty()) work_.push_back(0);
    nlopt_remove_inequality_constraints(solver_);
    nlopt_add_inequality_mconstraint(solver_, static_cast<unsigned>(work_.size()), &Callbacks::constraints, this,
                                     tol_.data());
    if (std::isfinite(opt_.time_budget)) {
      const double left = opt_.time_budget - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!(left > 0.0)) return NLOPT_MAXTIME_REACHED;
      nlopt_set_maxtime(solver_, left);
    }
    nlopt_set_maxeval(solver_, std::max(1, opt_.max_iterations - evaluations_));
    r = nlopt_optimize(solver_, xs_.data(), &f);
    if (r == NLOPT_MAXTIME_REACHED || r == NLOPT_MAXEVAL_REACHED || (r < 0 && r != NLOPT_ROUNDOFF_LIMITED)) break;
    from_solver(xs_.data(), z_);
    constraints(call_.data(), z_.data(), nullptr);
    bool added = false;
    for (Eigen::Index i = 0; i < nc_; ++i) {
      if (call_(i) > 1e-10 && !in_work_[static_cast<std::size_t>(i)]) {
        in_work_[static_cast<std::size_t>(i)] = 1;
        added = true;
      }
    }
    if (!added) break;
    if (evaluations_ >= opt_.max_iterations) return NLOPT_MAXEVAL_REACHED;
  }
  from_solver(xs_.data(), z_);
  constraints(call_.data(), z_.data(), nullptr);
  for (Eigen::Index i = 0; i < nc_; ++i) active_[static_cast<std::size_t>(i)] = call_(i) > -1e-8;
  return r;
}

const Eigen::VectorXd& Mpc::step(const Eigen::Ref<const Eigen::VectorXd>& y_measured,
                                 const Eigen::Ref<const Eigen::MatrixXd>& reference) {
  if (y_measured.size() != ny_) {
    throw std::invalid_argument("y_measured must have " + std::to_string(ny_) + " entries, got " +
                                std::to_string(y_measured.size()));
  }
  if (reference.rows() != ny_ || (reference.cols() != 1 && reference.cols() != Np_)) {
    throw std::invalid_argument("reference must be ny x 1 or ny x Np = " + std::to_string(ny_) + " x " +
                                std::to_string(Np_) + ", got " + std::to_string(reference.rows()) + " x " +
                                std::to_string(reference.cols()));
  }
  const auto t0 = std::chrono::steady_clock::now();
  MpcStatus st;
  const char* note = nullptr;
  if (opt_.disturbance == MpcDisturbance::constant_output) {
    if (y_measured.allFinite()) {
      // y_model(k) = C xi(k) + D v(u(k-1)): the input held until the measurement.
      d_ = y_measured;
      d_.noalias() -= model_.C * x_;  // (y - C x would evaluate the product into a temporary)
      input_map(u_prev_.data(), vstack_);
      d_.noalias() -= model_.D * vstack_.head(nv_);
    } else {
      note = "non-finite measurement: the disturbance estimate is held";
    }
  }
  x_solve_ = x_;
  if (sparse_F_) {
    base_.noalias() = Fs_ * x_;
  } else {
    base_.noalias() = F_ * x_;
  }
  for (Eigen::Index j = 0; j < Np_; ++j) {
    base_.segment(j * ny_, ny_) += d_;
    R_.segment(j * ny_, ny_) = reference.col(reference.cols() == 1 ? 0 : j);
  }
  const bool reference_ok = R_.allFinite() && base_.allFinite();
  start_plan(true);

  if (!reference_ok) {
    zsol_ = zstart_;
    st.status = MpcSolveStatus::fallback;
    st.message = "non-finite reference or prediction: the shifted plan, projected on the bounds, is applied";
  } else {
    if (!split_) {
      // Linear term and constant of J = U'HU + 2 g'U + c0 (cost_and_gradient reports J itself).
      e_ = base_ - R_;
      g_.noalias() = GtW_ * e_;
      g_ -= wub_.cwiseProduct(utb_);
      g_.head(m_) -= opt_.wdu.cwiseProduct(u_prev_);
      c0_ = e_.dot(wyb_.cwiseProduct(e_)) + wub_.dot(utb_.cwiseProduct(utb_)) +
                     u_prev_.dot(opt_.wdu.cwiseProduct(u_prev_));
      // The unconstrained optimum (exact): the answer when it satisfies every constraint.
      auto zu = z_.head(nu_);
      zu = -g_;
      llt_.matrixL().solveInPlace(zu);
      llt_.matrixU().solveInPlace(zu);
      const bool feasible = hard_violation(z_.data()) <= 0.0 && soft_violation(z_.data()) <= 0.0;
      if (feasible && z_.allFinite()) {
        zsol_ = z_;
        st.status = MpcSolveStatus::converged;
        st.success = true;
        st.message = "unconstrained optimum (closed form), all constraints inactive";
      }
    }
    if (st.status == MpcSolveStatus::not_solved && qp_) {
      solve_active_set(t0, st);
    } else if (st.status == MpcSolveStatus::not_solved) {
      to_solver(zstart_, xs_.data());
      evaluations_ = 0;
      double f = 0.0;
      nlopt_result r = NLOPT_FAILURE;
      // The soft-bound penalty adds 2 rho G_r' G_r to the Hessian where a bound is exceeded, which
      // the quasi-Newton start does not know: with soft bounds the solve restarts from its result
      // (a fresh quasi-Newton model there) while that still lowers the cost.
      double f_prev = std::numeric_limits<double>::infinity();
      for (int pass = 0; pass < (soft_.empty() ? 1 : 8); ++pass) {
        if (whiten_) {
          r = static_cast<nlopt_result>(solve_working_set(t0, f));
        } else {
          if (std::isfinite(opt_.time_budget)) {
            const double left = opt_.time_budget - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (!(left > 0.0)) {
              r = NLOPT_MAXTIME_REACHED;
              break;
            }
            nlopt_set_maxtime(solver_, left);
          }
          if (evaluations_ >= opt_.max_iterations) {
            r = NLOPT_MAXEVAL_REACHED;
            break;
          }
          nlopt_set_maxeval(solver_, opt_.max_iterations - evaluations_);
          r = nlopt_optimize(solver_, xs_.data(), &f);
        }
        if (!(r > 0 && r < NLOPT_MAXEVAL_REACHED) && r != NLOPT_ROUNDOFF_LIMITED) break;
        if (!(f < f_prev - opt_.tolerance * std::abs(f_prev)) && pass > 0) break;
        f_prev = f;
      }
      st.nlopt_result = static_cast<int>(r);
      st.iterations = evaluations_;
      from_solver(xs_.data(), zsol_);
      const bool finite = zsol_.allFinite();
      if (finite) project(zsol_.data());
      switch (r) {
        case NLOPT_SUCCESS:
        case NLOPT_STOPVAL_REACHED:
        case NLOPT_FTOL_REACHED:
        case NLOPT_XTOL_REACHED:
          st.status = MpcSolveStatus::converged;
          st.success = true;
          st.message = "converged (NLopt tolerance reached)";
          break;
        case NLOPT_MAXEVAL_REACHED:
          st.status = MpcSolveStatus::iteration_limit;
          st.message = "iteration limit reached: the best feasible iterate is applied";
          break;
        case NLOPT_MAXTIME_REACHED:
          st.status = MpcSolveStatus::time_budget;
          st.message = "time budget reached: the best feasible iterate is applied";
          break;
        case NLOPT_ROUNDOFF_LIMITED:
          st.status = MpcSolveStatus::roundoff_limited;
          st.success = true;
          st.message = "NLopt stopped on roundoff (no progress in floating point): its iterate is applied";
          break;
        default:
          st.status = MpcSolveStatus::fallback;
          st.message = "NLopt failed: the shifted plan, projected on the bounds, is applied";
          break;
      }
      if (!finite) {
        st.status = MpcSolveStatus::fallback;
        st.success = false;
        st.message = "the solver returned a non-finite plan: the shifted plan, projected on the bounds, is applied";
      }
      if (st.status == MpcSolveStatus::fallback) {
        zsol_ = zstart_;
      } else if (cost_and_gradient(zstart_.data(), nullptr) < cost_and_gradient(zsol_.data(), nullptr)) {
        zsol_ = zstart_;  // the start was better than the (projected) iterate: it is the best feasible one
      }
      const double left =
          opt_.time_budget - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (split_ && st.status != MpcSolveStatus::fallback && left > 0.0 && st.iterations < opt_.max_iterations) {
        if (std::isfinite(left)) nlopt_set_maxtime(solver_, left);
        nlopt_set_maxeval(solver_, opt_.max_iterations - st.iterations);
        // The piecewise-quadratic cost may have a local minimum per sign orthant: a second start
        // from u = 0 (projected), the point where every orthant meets; the better plan is kept.
        zalt_.setZero();
        project(zalt_.data());
        to_solver(zalt_, xs_.data());
        evaluations_ = 0;
        const nlopt_result r2 = nlopt_optimize(solver_, xs_.data(), &f);
        st.iterations += evaluations_;
        from_solver(xs_.data(), zalt_);
        if (r2 > 0 && zalt_.allFinite()) {
          project(zalt_.data());
          if (cost_and_gradient(zalt_.data(), nullptr) < cost_and_gradient(zsol_.data(), nullptr)) zsol_ = zalt_;
        }
        if (st.success) st.message = "converged to a local optimum of the piecewise-quadratic cost (split_sign; best of the shifted plan and u = 0 as starts)";
      }
    }
  }
  if (!zsol_.allFinite()) {
    // Unreachable in exact arithmetic (the start is a clamped finite plan); kept so u is never NaN.
    zsol_.head(nu_) = u_prev_.replicate(Nu_, 1);
    st.status = MpcSolveStatus::fallback;
    st.success = false;
  }
  st.cost = reference_ok ? cost_and_gradient(zsol_.data(), nullptr) : std::numeric_limits<double>::quiet_NaN();
  st.constraint_violation = hard_violation(zsol_.data());
  st.output_violation = soft_violation(zsol_.data());
  if (note != nullptr && st.status != MpcSolveStatus::fallback) st.message = note;
  have_plan_ = true;
  u_out_ = zsol_.head(m_);
  // The model state follows the applied input: xi(k+1) = A xi(k) + B v(u(k)).
  input_map(zsol_.data(), vstack_);
  if (sparse_A_) {
    x_.noalias() = As_ * x_solve_;
  } else {
    x_.noalias() = model_.A * x_solve_;
  }
  x_.noalias() += model_.B * vstack_.head(nv_);
  u_prev_ = u_out_;
  st.solve_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  status_ = st;
  return u_out_;
}

Eigen::MatrixXd Mpc::predicted_outputs() const {
  Eigen::VectorXd v(Nu_ * nv_);
  input_map(zsol_.data(), v);
  Eigen::VectorXd y = F_ * x_solve_ + G_ * v;
  Eigen::MatrixXd Y = Eigen::Map<const Eigen::MatrixXd>(y.data(), ny_, Np_);
  Y.colwise() += d_;
  return Y;
}

Eigen::MatrixXd Mpc::planned_inputs() const {
  Eigen::MatrixXd U(m_, Np_);
  for (Eigen::Index j = 0; j < Np_; ++j) U.col(j) = zsol_.segment(std::min<Eigen::Index>(j, Nu_ - 1) * m_, m_);
  return U;
}

}  // namespace fracpp::control
