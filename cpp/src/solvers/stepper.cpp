#include "fracpp/solvers/stepper.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "fracpp/calculus/weights.hpp"
#include "fracpp/common/validate.hpp"
#include "fracpp/solvers/soe.hpp"

namespace fracpp {

namespace {

std::string step_label(Eigen::Index n, double t) {
  return "step " + std::to_string(n) + " (t = " + detail::format_double(t) + ")";
}

}  // namespace

FractionalStepper::FractionalStepper(std::shared_ptr<const FodeModel> model, double dt,
                                     StepperOptions options)
    : model_(std::move(model)), dt_(dt), options_(options) {
  if (!model_) throw std::invalid_argument("model must not be null");
  require_positive(dt_, "dt");
  validate_kernel_memory(options_.tol, options_.window, options_.horizon_steps);
  if (options_.max_iterations < 1 || options_.max_iterations > 1000) {
    throw std::invalid_argument("max_iterations must be in [1, 1000], got " +
                                std::to_string(options_.max_iterations));
  }
  require_in_range(options_.newton_tol, 1e-15, 1e-3, "newton_tol", true, true);

  ns_ = model_->n_states();
  ni_ = model_->n_inputs();
  no_ = model_->n_outputs();
  if (ns_ < 1) throw std::invalid_argument("model must have at least one state");
  const Eigen::VectorXd& alpha = model_->alpha();
  if (alpha.size() != ns_) throw std::invalid_argument("model alpha must have one order per state");

  const bool bounded = options_.memory == StepperMemory::bounded;
  const Eigen::Index window = options_.window;
  const Eigen::Index initial = bounded ? window + 1 : 1024;
  kernels_.resize(static_cast<std::size_t>(ns_));
  for (Eigen::Index i = 0; i < ns_; ++i) {
    StateKernel& k = kernels_[static_cast<std::size_t>(i)];
    k.alpha = alpha(i);
    require_in_range(k.alpha, 0.0, 2.0, "alpha");
    k.gamma = std::pow(dt_, k.alpha) * product_integration_weights(-k.alpha, 1)(0);
    if (!bounded) continue;
    // History arguments t_n - tau lie in [window dt, t_n].
    k.soe = fractional_kernel_soe(k.alpha, static_cast<double>(window) * dt_,
                                  options_.horizon_steps * dt_, options_.tol);
    k.power = k.soe.power;
    const Eigen::Index m = k.soe.size();
    for (Eigen::ArrayXd* a : {&k.e, &k.p, &k.q, &k.p2, &k.q2, &k.wz, &k.wy, &k.z, &k.y}) {
      a->setZero(m);
    }
    const double lag = static_cast<double>(window) * dt_;
    for (Eigen::Index j = 0; j < m; ++j) {
      const double s = k.soe.exponents(j), w = k.soe.weights(j);
      double mu[3];
      exponential_moments(s * dt_, mu);
      k.e(j) = std::exp(-s * dt_);
      k.p(j) = dt_ * mu[1];
      k.q(j) = dt_ * (mu[0] - mu[1]);
      k.p2(j) = dt_ * dt_ * mu[2];
      k.q2(j) = dt_ * dt_ * (mu[1] - mu[2]);
      const double decay = w * std::exp(-s * lag);
      k.wz(j) = k.power == 1 ? decay * lag : decay;
      k.wy(j) = k.power == 1 ? decay : 0.0;
    }
  }
  fhist_.setZero(ns_, initial);
  compute_weights(initial);

  x0_.setZero(ns_);
  dx0_.setZero(ns_);
  x_.setZero(ns_);
  r_.setZero(ns_);
  fx_.setZero(ns_);
  xnew_.setZero(ns_);
  work_.setZero(ns_);
  work2_.setZero(ns_);
  dx_.setZero(ns_);
  res_.setZero(ns_);

  Eigen::VectorXd gamma(ns_);
  for (Eigen::Index i = 0; i < ns_; ++i) gamma(i) = kernels_[static_cast<std::size_t>(i)].gamma;
  const auto* lin = dynamic_cast<const LinearFodeModel*>(model_.get());
  linear_ = lin != nullptr && model_->is_linear();
  if (linear_) {
    Eigen::MatrixXd m = Eigen::MatrixXd::Identity(ns_, ns_) - gamma.asDiagonal() * lin->A();
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(m);
    m_inv_ = lu.inverse();
    if (!m_inv_.allFinite() || lu.rcond() < 1e-14) {
      throw std::domain_error("dt makes I - gamma A singular (gamma = dt^alpha / Gamma(alpha + 2)); "
                              "choose another dt");
    }
    g_ = m_inv_ * gamma.asDiagonal() * lin->B();
  } else {
    jac_.setZero(ns_, ns_);
    newton_.setZero(ns_, ns_);
    lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(ns_);
  }
}

Eigen::Index FractionalStepper::n_modes() const {
  Eigen::Index total = 0;
  for (const StateKernel& k : kernels_) total += k.soe.size();
  return options_.memory == StepperMemory::bounded ? total : 0;
}

const KernelSoe& FractionalStepper::kernel(Eigen::Index state) const {
  if (options_.memory != StepperMemory::bounded) {
    throw std::invalid_argument("kernel() needs memory = bounded");
  }
  if (state < 0 || state >= ns_) throw std::invalid_argument("state index out of range");
  return kernels_[static_cast<std::size_t>(state)].soe;
}

StepperRecurrence FractionalStepper::linear_recurrence() const {
  if (options_.memory != StepperMemory::bounded) {
    throw std::invalid_argument("linear_recurrence() needs memory = bounded");
  }
  if (!linear_) throw std::invalid_argument("linear_recurrence() needs a linear model (LinearFodeModel)");
  const auto& lin = static_cast<const LinearFodeModel&>(*model_);
  const Eigen::Index w = options_.window;
  const Eigen::Index ring0 = ns_;
  auto ring = [&](Eigen::Index lag, Eigen::Index i) { return ring0 + lag * ns_ + i; };
  Eigen::Index dim = ns_ * (w + 2);
  std::vector<Eigen::Index> zoff(static_cast<std::size_t>(ns_)), yoff(static_cast<std::size_t>(ns_));
  for (Eigen::Index i = 0; i < ns_; ++i) {
    const StateKernel& k = kernels_[static_cast<std::size_t>(i)];
    zoff[static_cast<std::size_t>(i)] = dim;
    dim += k.soe.size();
    yoff[static_cast<std::size_t>(i)] = dim;
    if (k.power == 1) dim += k.soe.size();
  }
  StepperRecurrence rec;
  rec.n_states = ns_;
  rec.F.setZero(dim, dim);
  rec.G.setZero(dim, ni_);
  // r = R s: the history sum of step n + 1 (after advance_modes), as in step().
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(ns_, dim);
  for (Eigen::Index i = 0; i < ns_; ++i) {
    const StateKernel& k = kernels_[static_cast<std::size_t>(i)];
    const Eigen::Index zo = zoff[static_cast<std::size_t>(i)], yo = yoff[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < k.soe.size(); ++j) {
      // z <- e z + p f_old + q f_new over the interval [t_(n-w), t_(n+1-w)].
      rec.F(zo + j, zo + j) = k.e(j);
      rec.F(zo + j, ring(w, i)) = k.p(j);
      rec.F(zo + j, ring(w - 1, i)) = k.q(j);
      if (k.power == 1) {
        rec.F(yo + j, yo + j) = k.e(j);
        rec.F(yo + j, zo + j) = k.e(j) * dt_;
        rec.F(yo + j, ring(w, i)) = k.p2(j);
        rec.F(yo + j, ring(w - 1, i)) = k.q2(j);
        r.row(i) += k.wy(j) * rec.F.row(yo + j);
      }
      r.row(i) += k.wz(j) * rec.F.row(zo + j);
    }
    r(i, ring(w - 1, i)) += we_(i, w);
    for (Eigen::Index j = 1; j < w; ++j) r(i, ring(j - 1, i)) += wb_(i, j);
  }
  rec.F.topRows(ns_) = m_inv_ * r;
  rec.G.topRows(ns_) = g_;
  rec.F.middleRows(ring0, ns_) = lin.A() * rec.F.topRows(ns_);
  rec.G.middleRows(ring0, ns_) = lin.A() * g_ + lin.B();
  for (Eigen::Index lag = 1; lag <= w; ++lag) {
    for (Eigen::Index i = 0; i < ns_; ++i) rec.F(ring(lag, i), ring(lag - 1, i)) = 1.0;
  }
  return rec;
}

std::size_t FractionalStepper::memory_bytes() const {
  std::size_t bytes = static_cast<std::size_t>(fhist_.size() + wb_.size() + we_.size()) * sizeof(double);
  for (const StateKernel& k : kernels_) {
    bytes += 9 * static_cast<std::size_t>(k.e.size()) * sizeof(double);
  }
  return bytes;
}

void FractionalStepper::reset() {
  x0_.setZero();
  dx0_.setZero();
  x_.setZero();
  n_ = 0;
  failed_ = false;
  message_.clear();
  for (StateKernel& k : kernels_) {
    k.z.setZero();
    k.y.setZero();
  }
}

void FractionalStepper::reset(const Eigen::Ref<const Eigen::VectorXd>& x0) {
  reset(x0, Eigen::VectorXd::Zero(ns_));
}

void FractionalStepper::reset(const Eigen::Ref<const Eigen::VectorXd>& x0,
                              const Eigen::Ref<const Eigen::VectorXd>& dx0) {
  if (x0.size() != ns_) {
    throw std::invalid_argument("x0 must have " + std::to_string(ns_) + " elements, got " +
                                std::to_string(x0.size()));
  }
  if (dx0.size() != ns_) {
    throw std::invalid_argument("dx0 must have " + std::to_string(ns_) + " elements, got " +
                                std::to_string(dx0.size()));
  }
  require_all_finite(x0.data(), x0.data() + x0.size(), "x0");
  require_all_finite(dx0.data(), dx0.data() + dx0.size(), "dx0");
  reset();
  x0_ = x0;
  for (Eigen::Index i = 0; i < ns_; ++i) {
    dx0_(i) = kernels_[static_cast<std::size_t>(i)].alpha > 1.0 ? dx0(i) : 0.0;
  }
  x_ = x0_;
}

void FractionalStepper::check_step_arguments(const Eigen::Ref<const Eigen::VectorXd>& u,
                                             Eigen::Index y_size) const {
  if (u.size() != ni_) {
    throw std::invalid_argument("u must have " + std::to_string(ni_) + " elements, got " +
                                std::to_string(u.size()));
  }
  if (y_size != no_) {
    throw std::invalid_argument("y must have " + std::to_string(no_) + " elements, got " +
                                std::to_string(y_size));
  }
  for (Eigen::Index i = 0; i < ni_; ++i) {
    if (!std::isfinite(u(i))) {
      throw std::invalid_argument("u must be finite, element " + std::to_string(i) + " is " +
                                  detail::format_double(u(i)));
    }
  }
  if (failed_) {
    throw std::runtime_error("stepper failed earlier (" + message_ + "); call reset()");
  }
}

void FractionalStepper::ensure_full_capacity(Eigen::Index samples) {
  if (fhist_.cols() >= samples) return;
  const Eigen::Index cap = std::max<Eigen::Index>(2 * fhist_.cols(), samples);
  fhist_.conservativeResize(Eigen::NoChange, cap);
  compute_weights(cap);
}

void FractionalStepper::compute_weights(Eigen::Index samples) {
  wb_.resize(ns_, samples);
  we_.resize(ns_, samples);
  for (Eigen::Index i = 0; i < ns_; ++i) {
    const double alpha = kernels_[static_cast<std::size_t>(i)].alpha;
    const double scale = std::pow(dt_, alpha);
    const Eigen::VectorXd b = scale * product_integration_weights(-alpha, samples);
    wb_.row(i) = b.transpose();
    we_.row(i) = (scale * product_integration_boundary(-alpha, samples) + b).transpose();
  }
}

double FractionalStepper::fsample(Eigen::Index j, Eigen::Index i) const {
  if (options_.memory == StepperMemory::full) return fhist_(i, j);
  return fhist_(i, j % (options_.window + 1));
}

void FractionalStepper::advance_modes() {
  // Brings the modes from sample m - 1 to m = n - window, exact for piecewise-linear f.
  const Eigen::Index m = n_ - options_.window;
  for (Eigen::Index i = 0; i < ns_; ++i) {
    StateKernel& k = kernels_[static_cast<std::size_t>(i)];
    const double fa = fsample(m - 1, i), fb = fsample(m, i);
    if (k.power == 1) k.y = k.e * (k.y + dt_ * k.z) + k.p2 * fa + k.q2 * fb;
    k.z = k.e * k.z + k.p * fa + k.q * fb;
  }
}

void FractionalStepper::fail(const std::string& why) {
  failed_ = true;
  message_ = step_label(n_, static_cast<double>(n_) * dt_) + ": " + why;
  throw std::runtime_error("FractionalStepper " + message_);
}

bool FractionalStepper::solve_nonlinear(double t, const Eigen::Ref<const Eigen::VectorXd>& u) {
  // x = r + gamma .* f(t, x, u) by Newton's method from the previous state.
  xnew_ = x_;
  for (int it = 0; it < options_.max_iterations; ++it) {
    model_->rhs(t, xnew_, u, fx_);
    for (Eigen::Index i = 0; i < ns_; ++i) {
      res_(i) = xnew_(i) - r_(i) - kernels_[static_cast<std::size_t>(i)].gamma * fx_(i);
    }
    if (!res_.allFinite()) return false;
    if (!model_->jacobian(t, xnew_, u, jac_)) {
      finite_difference_jacobian(*model_, t, xnew_, u, fx_, work_, work2_, jac_);
    }
    for (Eigen::Index i = 0; i < ns_; ++i) {
      const double g = kernels_[static_cast<std::size_t>(i)].gamma;
      for (Eigen::Index j = 0; j < ns_; ++j) newton_(i, j) = (i == j ? 1.0 : 0.0) - g * jac_(i, j);
    }
    lu_.compute(newton_);
    dx_ = lu_.solve(res_);
    xnew_ -= dx_;
    if (!xnew_.allFinite()) return false;
    if (dx_.cwiseAbs().maxCoeff() <= options_.newton_tol * (1.0 + xnew_.cwiseAbs().maxCoeff())) {
      return true;
    }
  }
  return false;
}

void FractionalStepper::step(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> y) {
  check_step_arguments(u, y.size());
  const bool bounded = options_.memory == StepperMemory::bounded;
  const double t = static_cast<double>(n_) * dt_;
  if (!bounded) ensure_full_capacity(n_ + 1);
  if (n_ == 0) {
    xnew_ = x0_;
  } else {
    const Eigen::Index window = options_.window;
    const bool history = bounded && n_ > window;
    if (history) advance_modes();
    const Eigen::Index m = bounded ? std::min(n_, window) : n_;
    const Eigen::Index ring = bounded ? window + 1 : fhist_.cols() + 1;
    double* r = r_.data();
    {
      const double* w = we_.col(m).data();
      const double* f = fhist_.col((n_ - m) % ring).data();
      for (Eigen::Index i = 0; i < ns_; ++i) r[i] = w[i] * f[i];
    }
    // Column of sample n - j, walking back through the ring without a division per lag.
    for (Eigen::Index j = 1, c = (n_ - 1) % ring; j < m; ++j, c = c == 0 ? ring - 1 : c - 1) {
      const double* w = wb_.col(j).data();
      const double* f = fhist_.col(c).data();
      for (Eigen::Index i = 0; i < ns_; ++i) r[i] += w[i] * f[i];
    }
    for (Eigen::Index i = 0; i < ns_; ++i) {
      const StateKernel& k = kernels_[static_cast<std::size_t>(i)];
      if (history) {
        r[i] += (k.wz * k.z).sum();
        if (k.power == 1) r[i] += (k.wy * k.y).sum();
      }
      r[i] += x0_(i) + t * dx0_(i);
    }
    if (linear_) {
      xnew_.noalias() = m_inv_ * r_;
      xnew_.noalias() += g_ * u;
    } else if (!solve_nonlinear(t, u)) {
      fail(xnew_.allFinite() ? "Newton iteration did not converge in " +
                                   std::to_string(options_.max_iterations) + " iterations"
                             : "the state is not finite (the solution diverges or dt is too large)");
    }
    if (!xnew_.allFinite()) fail("the state is not finite (the solution diverges)");
  }
  model_->rhs(t, xnew_, u, fx_);
  if (!fx_.allFinite()) fail("f(t, x, u) is not finite (the solution diverges)");
  const Eigen::Index col = bounded ? n_ % (options_.window + 1) : n_;
  fhist_.col(col) = fx_;
  x_ = xnew_;
  model_->output(t, x_, u, y);
  ++n_;
}

Eigen::VectorXd FractionalStepper::step(const Eigen::Ref<const Eigen::VectorXd>& u) {
  Eigen::VectorXd y(no_);
  step(u, y);
  return y;
}

Eigen::MatrixXd FractionalStepper::run(const Eigen::Ref<const Eigen::MatrixXd>& u) {
  if (u.rows() != ni_) {
    throw std::invalid_argument("u must have " + std::to_string(ni_) + " rows (inputs), got " +
                                std::to_string(u.rows()));
  }
  Eigen::MatrixXd y(no_, u.cols());
  for (Eigen::Index k = 0; k < u.cols(); ++k) step(u.col(k), y.col(k));
  return y;
}

}  // namespace fracpp
