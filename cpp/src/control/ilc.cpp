#include "fracpp/control/ilc.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <Eigen/SVD>

#include "fracpp/calculus/weights.hpp"
#include "fracpp/common/validate.hpp"
#include "fracpp/lti/analysis.hpp"
#include "fracpp/lti/realization.hpp"
#include "fracpp/solvers/model.hpp"
#include "fracpp/solvers/stepper.hpp"

namespace fracpp::control {

namespace {

void validate(Eigen::Index n, double dt, const IlcOptions& o) {
  if (n < 1) throw std::invalid_argument("n_samples must be >= 1, got " + std::to_string(n));
  require_positive(dt, "dt");
  require_finite(o.p_gain, "p_gain");
  require_finite(o.d_gain, "d_gain");
  if (o.p_gain == 0.0 && o.d_gain == 0.0) {
    throw std::invalid_argument("p_gain and d_gain must not both be 0 (no learning)");
  }
  require_in_range(o.alpha, 0.0, 2.0, "alpha", false, true);
  if (o.shift < 0 || o.shift > n - 1) {
    throw std::domain_error("shift must be in [0, " + std::to_string(n - 1) + "] (n_samples - 1), got " +
                            std::to_string(o.shift));
  }
  require_in_range(o.forgetting, 0.0, 1.0, "forgetting", true, false);
  if (o.q_filter.size() > 0) {
    require_all_finite(o.q_filter.data(), o.q_filter.data() + o.q_filter.size(), "q_filter");
    if (!(o.q_filter(0) > 0.0)) {
      throw std::domain_error("q_filter[0] must be > 0, got " + fracpp::detail::format_double(o.q_filter(0)));
    }
    for (Eigen::Index j = 1; j < o.q_filter.size(); ++j) {
      if (o.q_filter(j) < 0.0) {
        throw std::domain_error("q_filter[" + std::to_string(j) + "] must be >= 0, got " +
                                fracpp::detail::format_double(o.q_filter(j)));
      }
    }
  }
  if (std::isnan(o.u_min) || std::isnan(o.u_max) || !(o.u_min < o.u_max)) {
    throw std::invalid_argument("u_min must be < u_max, got " + fracpp::detail::format_double(o.u_min) + " and " +
                                fracpp::detail::format_double(o.u_max));
  }
  require_finite(o.divergence_ratio, "divergence_ratio");
  if (!(o.divergence_ratio > 1.0)) {
    throw std::domain_error("divergence_ratio must be > 1, got " + fracpp::detail::format_double(o.divergence_ratio));
  }
}

// l = Gamma_p delta + Gamma_d dt^-alpha g (g: Gruenwald-Letnikov weights, eq. 2.8).
Eigen::VectorXd learning_weights_of(Eigen::Index n, double dt, const IlcOptions& o) {
  Eigen::VectorXd l = Eigen::VectorXd::Zero(n);
  if (o.d_gain != 0.0) l = (o.d_gain * std::pow(dt, -o.alpha)) * grunwald_letnikov_weights(o.alpha, n);
  l(0) += o.p_gain;
  return l;
}

// Zero-phase FIR on the first m entries of w, each row normalised to unit sum.
void apply_q(const Eigen::VectorXd& q, const double* w, Eigen::Index m, double* out) {
  const Eigen::Index half = q.size() - 1;
  for (Eigen::Index i = 0; i < m; ++i) {
    double acc = 0.0, norm = 0.0;
    const Eigen::Index lo = std::max<Eigen::Index>(0, i - half), hi = std::min<Eigen::Index>(m - 1, i + half);
    for (Eigen::Index j = lo; j <= hi; ++j) {
      const double c = q(std::abs(j - i));
      acc += c * w[j];
      norm += c;
    }
    out[i] = acc / norm;
  }
}

Eigen::Index whole_delay(const Fotf& plant, double dt) {
  const double samples = plant.delay() / dt;
  const double rounded = std::round(samples);
  if (std::abs(samples - rounded) > 1e-9 * std::max(1.0, samples)) {
    throw std::domain_error("plant delay must be a whole number of samples of dt (delay / dt = " +
                            fracpp::detail::format_double(samples) + ")");
  }
  return static_cast<Eigen::Index>(rounded);
}

}  // namespace

Ilc::Ilc(Eigen::Index n_samples, double dt, IlcOptions options)
    : n_(n_samples), dt_(dt), options_(std::move(options)) {
  validate(n_, dt_, options_);
  l_ = learning_weights_of(n_, dt_, options_);
  u_.setZero(n_);
  u0_.setZero(n_);
  w_.setZero(n_);
}

void Ilc::reset() {
  u_.setZero();
  u0_.setZero();
  status_ = IlcStatus{};
}

void Ilc::reset(const Eigen::Ref<const Eigen::VectorXd>& u0) {
  if (u0.size() != n_) {
    throw std::invalid_argument("u0 must have n_samples = " + std::to_string(n_) + " entries, got " +
                                std::to_string(u0.size()));
  }
  require_all_finite(u0.data(), u0.data() + n_, "u0");
  u_ = u0;
  u0_ = u0;
  status_ = IlcStatus{};
}

void Ilc::update(const double* e_k, double* u_next) {
  if (e_k == nullptr || u_next == nullptr) throw std::invalid_argument("e_k and u_next must not be null");
  require_all_finite(e_k, e_k + n_, "e_k");
  double sum2 = 0.0, emax = 0.0;
  for (Eigen::Index i = 0; i < n_; ++i) {
    sum2 += e_k[i] * e_k[i];
    emax = std::max(emax, std::abs(e_k[i]));
  }
  const double rms = std::sqrt(sum2 / static_cast<double>(n_));
  if (status_.trials == 0) status_.first_error_rms = rms;
  ++status_.trials;
  status_.error_rms = rms;
  status_.error_max = emax;

  const Eigen::Index s = options_.shift, m = n_ - s;
  const double keep = 1.0 - options_.forgetting, beta = options_.forgetting;
  // Nonzero learning weights: one for P-type, all for D^alpha.
  const Eigen::Index nl = options_.d_gain != 0.0 ? n_ : 1;
  for (Eigen::Index i = 0; i < n_; ++i) w_(i) = keep * u_(i) + beta * u0_(i);
  for (Eigen::Index i = 0; i < m; ++i) {
    double v = 0.0;
    const Eigen::Index top = std::min(i, nl - 1);
    for (Eigen::Index j = 0; j <= top; ++j) v += l_(j) * e_k[i + s - j];
    w_(i) += v;
  }
  if (options_.q_filter.size() > 0) {
    apply_q(options_.q_filter, w_.data(), m, u_next);
  } else {
    for (Eigen::Index i = 0; i < m; ++i) u_next[i] = w_(i);
  }
  for (Eigen::Index i = m; i < n_; ++i) u_next[i] = w_(i);
  bool saturated = false, finite = true;
  for (Eigen::Index i = 0; i < n_; ++i) {
    if (!std::isfinite(u_next[i])) finite = false;
    if (u_next[i] > options_.u_max) {
      u_next[i] = options_.u_max;
      saturated = true;
    } else if (u_next[i] < options_.u_min) {
      u_next[i] = options_.u_min;
      saturated = true;
    }
    u_(i) = u_next[i];
  }
  status_.saturated = saturated;
  if (!finite || (status_.trials > 1 && status_.first_error_rms > 0.0 &&
                  rms > options_.divergence_ratio * status_.first_error_rms)) {
    status_.diverged = true;
  }
}

void Ilc::update(const Eigen::Ref<const Eigen::VectorXd>& e_k, Eigen::Ref<Eigen::VectorXd> u_next) {
  if (e_k.size() != n_ || u_next.size() != n_) {
    throw std::invalid_argument("e_k and u_next must have n_samples = " + std::to_string(n_) + " entries, got " +
                                std::to_string(e_k.size()) + " and " + std::to_string(u_next.size()));
  }
  update(e_k.data(), u_next.data());
}

std::string Ilc::message() const {
  std::ostringstream os;
  os.precision(6);
  if (status_.trials == 0) return "no trial yet";
  if (status_.diverged) {
    os << "the learning diverges: RMS tracking error " << status_.error_rms << " at trial " << status_.trials - 1
       << " against " << status_.first_error_rms << " at trial 0 (above divergence_ratio "
       << options_.divergence_ratio << " times, or a non-finite input)";
  } else {
    os << status_.trials << " trials, RMS tracking error " << status_.first_error_rms << " -> " << status_.error_rms;
    if (status_.saturated) os << " (the last update hit an input limit)";
  }
  return os.str();
}

Eigen::MatrixXd ilc_iteration_matrix(const Eigen::Ref<const Eigen::VectorXd>& markov, double dt,
                                     const IlcOptions& options) {
  const Eigen::Index n = markov.size();
  validate(n, dt, options);
  require_all_finite(markov.data(), markov.data() + n, "markov");
  const Eigen::Index s = options.shift, m = n - s;
  const Eigen::VectorXd l = learning_weights_of(n, dt, options);
  Eigen::MatrixXd gs = Eigen::MatrixXd::Zero(m, m), lm = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    for (Eigen::Index i = 0; i < m; ++i) {
      const Eigen::Index lag = i + s - j;
      if (lag >= 0) gs(i, j) = markov(lag);
      if (i >= j) lm(i, j) = l(i - j);
    }
  }
  Eigen::MatrixXd it = (1.0 - options.forgetting) * Eigen::MatrixXd::Identity(m, m) - lm * gs;
  if (options.q_filter.size() == 0) return it;
  Eigen::MatrixXd out(m, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    Eigen::VectorXd col = it.col(j);
    apply_q(options.q_filter, col.data(), m, out.col(j).data());
  }
  return out;
}

IlcConvergence ilc_convergence(const Eigen::Ref<const Eigen::VectorXd>& markov, double dt,
                               const IlcOptions& options) {
  const Eigen::MatrixXd it = ilc_iteration_matrix(markov, dt, options);
  const Eigen::Index s = options.shift;
  const Eigen::VectorXd l = learning_weights_of(markov.size(), dt, options);
  IlcConvergence c;
  c.first_markov = markov(s);
  c.scalar_factor = std::abs((1.0 - options.forgetting) - l(0) * markov(s));
  const double scale = markov.cwiseAbs().maxCoeff();
  bool zeros = true;
  for (Eigen::Index j = 0; j < s; ++j) zeros = zeros && std::abs(markov(j)) <= 1e-13 * scale;
  c.triangular = zeros && options.q_filter.size() == 0;
  c.contraction = Eigen::BDCSVD<Eigen::MatrixXd>(it).singularValues()(0);
  c.monotone = c.contraction < 1.0;
  c.converges = c.triangular ? c.scalar_factor < 1.0 : c.monotone;
  std::ostringstream os;
  os.precision(6);
  if (scale == 0.0) {
    os << "the plant's Markov parameters are all 0: nothing to learn through";
    c.converges = c.monotone = false;
  } else if (c.triangular) {
    os << "lifted map triangular: converges iff |(1 - beta) - l_0 h_" << s << "| = " << c.scalar_factor
       << " < 1 (" << (c.converges ? "yes" : "no") << "); ||M||_2 = " << c.contraction
       << (c.monotone ? " < 1: monotone" : " >= 1: not monotone in the 2-norm");
  } else {
    os << "||M||_2 = " << c.contraction
       << (c.monotone ? " < 1: converges monotonically" : " >= 1: convergence not guaranteed")
       << (options.q_filter.size() > 0 ? " (with the Q filter, to a nonzero error floor)"
                                       : " (h_j != 0 before the shift: the shift is longer than the dead time)");
  }
  c.message = os.str();
  return c;
}

struct BatchPlant::Impl {
  std::shared_ptr<const LinearFodeModel> model;
  FractionalStepper stepper;
  Eigen::VectorXd in, out;
  Impl(std::shared_ptr<const LinearFodeModel> m, double dt, const StepperOptions& so)
      : model(m), stepper(m, dt, so), in(1), out(1) {}
};

BatchPlant::BatchPlant(const Fotf& plant, double dt, Eigen::Index n_samples) : n_(n_samples) {
  if (n_samples < 1) throw std::invalid_argument("n_samples must be >= 1, got " + std::to_string(n_samples));
  require_positive(dt, "dt");
  delay_ = whole_delay(plant, dt);
  const Fotf g = plant.without_delay();
  if (!g.is_proper()) throw std::invalid_argument("plant must be proper");
  const StabilityResult st = stability(g);
  if (!st.stable) {
    throw std::domain_error("plant must be stable (a batch process must settle to rest between trials): " +
                            st.message);
  }
  const CommensurateRealization real = commensurate_realization(g);
  auto model = std::make_shared<const LinearFodeModel>(real.A, real.B, real.C, real.D, real.alpha);
  StepperOptions so;
  so.tol = 1e-12;
  so.window = 16;
  so.horizon_steps = std::max(static_cast<double>(n_samples) + 2.0, 10.0 * static_cast<double>(so.window));
  impl_ = std::make_shared<Impl>(model, dt, so);
}

void BatchPlant::run(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> y) {
  if (u.size() != n_ || y.size() != n_) {
    throw std::invalid_argument("u and y must have n_samples = " + std::to_string(n_) + " entries, got " +
                                std::to_string(u.size()) + " and " + std::to_string(y.size()));
  }
  require_all_finite(u.data(), u.data() + n_, "u");
  Impl& p = *impl_;
  p.stepper.reset();
  p.in(0) = 0.0;
  p.stepper.step(p.in, p.out);  // the zero input one sample before the trial
  for (Eigen::Index k = 0; k < n_; ++k) {
    p.in(0) = k >= delay_ ? u(k - delay_) : 0.0;
    p.stepper.step(p.in, p.out);
    y(k) = p.out(0);
  }
}

Eigen::VectorXd batch_markov_parameters(const Fotf& plant, double dt, Eigen::Index n_samples) {
  BatchPlant batch(plant, dt, n_samples);
  Eigen::VectorXd pulse = Eigen::VectorXd::Zero(n_samples), h(n_samples);
  pulse(0) = 1.0;
  batch.run(pulse, h);
  return h;
}

IlcConvergence ilc_convergence(const Fotf& plant, Eigen::Index n_samples, double dt, const IlcOptions& options) {
  validate(n_samples, dt, options);
  IlcConvergence c = ilc_convergence(batch_markov_parameters(plant, dt, n_samples), dt, options);
  if (options.d_gain != 0.0) {
    const CommensurateRealization real = commensurate_realization(plant.without_delay());
    const double cb = (real.C * real.B)(0, 0);
    if (std::abs(real.alpha - options.alpha) <= 1e-12 && real.D.cwiseAbs().maxCoeff() == 0.0 && cb != 0.0) {
      c.text_applies = true;
      c.text_factor = std::abs(1.0 - options.d_gain * cb);
      std::ostringstream os;
      os.precision(6);
      os << "; the text's |1 - Gamma_d C B| = " << c.text_factor << (c.text_factor < 1.0 ? " < 1" : " >= 1");
      c.message += os.str();
    }
  }
  return c;
}

IlcRun run_ilc(const BatchProcess& process, const Eigen::Ref<const Eigen::VectorXd>& reference, Eigen::Index trials,
               double dt, const IlcOptions& options, const IlcRunOptions& run) {
  if (!process) throw std::invalid_argument("process must not be empty");
  if (trials < 1) throw std::invalid_argument("trials must be >= 1, got " + std::to_string(trials));
  const Eigen::Index n = reference.size();
  require_nonempty(static_cast<std::size_t>(n), "reference");
  require_all_finite(reference.data(), reference.data() + n, "reference");
  require_finite(run.noise_std, "noise_std");
  if (run.noise_std < 0.0) {
    throw std::domain_error("noise_std must be >= 0, got " + fracpp::detail::format_double(run.noise_std));
  }
  Ilc ilc(n, dt, options);
  if (run.u0.size() > 0) {
    if (run.u0.size() != n) {
      throw std::invalid_argument("u0 must have the length of reference (" + std::to_string(n) + "), got " +
                                  std::to_string(run.u0.size()));
    }
    ilc.reset(run.u0);
  }
  IlcRun out;
  out.time = Eigen::VectorXd::LinSpaced(n, 0.0, dt * static_cast<double>(n - 1));
  out.reference = reference;
  out.inputs.setZero(trials, n);
  out.outputs.setZero(trials, n);
  out.errors.setZero(trials, n);
  out.error_rms.setZero(trials);
  out.error_max.setZero(trials);
  std::mt19937_64 rng(run.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd u(n), y(n), e(n), next(n);
  Eigen::Index k = 0;
  for (; k < trials; ++k) {
    u = ilc.input();
    y.setConstant(std::numeric_limits<double>::quiet_NaN());
    process(u, y);
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!std::isfinite(y(i))) {
        out.success = false;
        out.message = "the process output is not finite at trial " + std::to_string(k) + ", sample " +
                      std::to_string(i) + " (" + fracpp::detail::format_double(y(i)) + ")";
        break;
      }
    }
    if (!out.success) break;
    if (run.noise_std > 0.0) {
      for (Eigen::Index i = 0; i < n; ++i) y(i) += run.noise_std * normal(rng);
    }
    e = reference - y;
    out.inputs.row(k) = u.transpose();
    out.outputs.row(k) = y.transpose();
    out.errors.row(k) = e.transpose();
    out.error_rms(k) = std::sqrt(e.squaredNorm() / static_cast<double>(n));
    out.error_max(k) = e.cwiseAbs().maxCoeff();
    ilc.update(e, next);
    if (ilc.status().diverged) {
      ++k;
      out.success = false;
      out.message = ilc.message() + "; stopped after trial " + std::to_string(k - 1);
      break;
    }
  }
  out.trials = k;
  out.inputs.conservativeResize(k, n);
  out.outputs.conservativeResize(k, n);
  out.errors.conservativeResize(k, n);
  out.error_rms.conservativeResize(k);
  out.error_max.conservativeResize(k);
  out.status = ilc.status();
  if (out.success) out.message = ilc.message();
  return out;
}

IlcRun run_ilc(const Fotf& plant, const Eigen::Ref<const Eigen::VectorXd>& reference, Eigen::Index trials, double dt,
               const IlcOptions& options, const IlcRunOptions& run) {
  auto batch = std::make_shared<BatchPlant>(plant, dt, reference.size());
  return run_ilc([batch](const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> y) { batch->run(u, y); },
                 reference, trials, dt, options, run);
}

}  // namespace fracpp::control
