#include "fracpp/control/esc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fracpp/common/interrupt.hpp"
#include "fracpp/common/validate.hpp"
#include "fracpp/solvers/soe.hpp"

namespace fracpp::control {

namespace {

constexpr double kPi = 3.14159265358979323846;

void require_nonnegative(double value, const char* name) {
  require_finite(value, name);
  if (value < 0.0) throw std::invalid_argument(std::string(name) + " must be >= 0, got " + detail::format_double(value));
}

void require_limits(double u0, double u_min, double u_max) {
  if (std::isnan(u_min) || std::isnan(u_max) || !(u_min < u_max)) {
    throw std::invalid_argument("u_min must be < u_max, got u_min = " + detail::format_double(u_min) +
                                ", u_max = " + detail::format_double(u_max));
  }
  require_finite(u0, "u0");
  if (u0 < u_min || u0 > u_max) {
    throw std::invalid_argument("u0 must be in [u_min, u_max] = [" + detail::format_double(u_min) + ", " +
                                detail::format_double(u_max) + "], got " + detail::format_double(u0));
  }
}

double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

/// One block's update over a whole record (the `run` of both seekers).
template <class Block>
void run_block(Block& block, const Eigen::Ref<const Eigen::VectorXd>& measurement, Eigen::Ref<Eigen::VectorXd> output) {
  if (output.size() != measurement.size()) {
    throw std::invalid_argument("measurement and output must have the same length, got " +
                                std::to_string(measurement.size()) + " and " + std::to_string(output.size()));
  }
  require_all_finite(measurement.data(), measurement.data() + measurement.size(), "measurement");
  for (Eigen::Index k = 0; k < measurement.size(); ++k) {
    check_interrupt_every(static_cast<std::size_t>(k));
    output(k) = block.update(measurement(k));
  }
}

}  // namespace

HeldFractionalIntegral::HeldFractionalIntegral(const HeldFractionalIntegralOptions& options) : options_(options) {
  const HeldFractionalIntegralOptions& o = options_;
  require_positive(o.dt, "dt");
  require_in_range(o.alpha, 0.0, 1.0, "alpha", true, false);
  validate_kernel_memory(o.tol, o.window, o.horizon_steps);
  if (o.alpha > 0.0) {
    const double scale = std::pow(o.dt, o.alpha) / std::tgamma(o.alpha + 1.0);
    b_.resize(static_cast<std::size_t>(o.window));
    for (Eigen::Index m = 0; m < o.window; ++m) {
      const double md = static_cast<double>(m);
      b_[static_cast<std::size_t>(m)] = scale * (std::pow(md + 1.0, o.alpha) - std::pow(md, o.alpha));
    }
    ring_.assign(static_cast<std::size_t>(o.window) + 1, 0.0);
    const double lag = static_cast<double>(o.window) * o.dt;
    const KernelSoe soe = fractional_kernel_soe(o.alpha, lag, o.horizon_steps * o.dt, o.tol);
    kernel_error_ = soe.measured_error;
    const auto m = static_cast<std::size_t>(soe.size());
    decay_.resize(m);
    gain_.resize(m);
    weight_.resize(m);
    z_.assign(m, 0.0);
    for (std::size_t i = 0; i < m; ++i) {
      const double s = soe.exponents(static_cast<Eigen::Index>(i));
      double mu[3];
      exponential_moments(s * o.dt, mu);
      decay_[i] = std::exp(-s * o.dt);
      // The interval (t_{j-1}, t_j] seen from t_j: int_0^dt e^(-s r) dr.
      gain_[i] = o.dt * mu[0];
      weight_[i] = soe.weights(static_cast<Eigen::Index>(i)) * std::exp(-s * lag);
    }
  }
  reset();
}

void HeldFractionalIntegral::reset() {
  std::fill(ring_.begin(), ring_.end(), 0.0);
  std::fill(z_.begin(), z_.end(), 0.0);
  n_ = 0;
}

double HeldFractionalIntegral::update(double x) {
  require_finite(x, "x");
  const Eigen::Index n = n_++;
  if (options_.alpha == 0.0) return x;
  const Eigen::Index w = options_.window;
  const Eigen::Index ring = w + 1;
  ring_[static_cast<std::size_t>(n % ring)] = x;
  // Interval j = n - w leaves the exact window at this sample and enters the modes.
  const Eigen::Index old = n - w;
  if (old >= 1) {
    const double xo = ring_[static_cast<std::size_t>(old % ring)];
    for (std::size_t i = 0; i < z_.size(); ++i) z_[i] = decay_[i] * z_[i] + gain_[i] * xo;
  }
  double r = 0.0;
  for (Eigen::Index m = 0; m < w && n - m >= 1; ++m) {
    r += b_[static_cast<std::size_t>(m)] * ring_[static_cast<std::size_t>((n - m) % ring)];
  }
  if (old >= 1) {
    for (std::size_t i = 0; i < z_.size(); ++i) r += weight_[i] * z_[i];
  }
  return r;
}

SlidingModeEsc::SlidingModeEsc(const SlidingModeEscOptions& options)
    : options_(options),
      integral_([&options] {
        require_positive(options.dt, "dt");
        require_in_range(options.q, 0.0, 1.0, "q", false, true);
        HeldFractionalIntegralOptions io;
        io.dt = options.dt;
        io.alpha = 1.0 - options.q;
        io.tol = options.tol;
        io.window = options.window;
        io.horizon_steps = options.horizon_steps;
        return io;
      }()) {
  const SlidingModeEscOptions& o = options_;
  require_positive(o.gamma0, "gamma0");
  require_positive(o.gamma1, "gamma1");
  require_nonnegative(o.gamma2, "gamma2");
  require_nonnegative(o.k_r1, "k_r1");
  require_nonnegative(o.k_r2, "k_r2");
  require_finite(o.y_r0, "y_r0");
  if (std::isnan(o.y_r_max) || o.y_r_max < o.y_r0) {
    throw std::invalid_argument("y_r_max must be >= y_r0 (inf: no saturation), got " + detail::format_double(o.y_r_max));
  }
  require_nonnegative(o.h_bar, "h_bar");
  require_nonnegative(o.f_tilde, "f_tilde");
  require_nonnegative(o.varpi, "varpi");
  require_positive(o.k_min, "k_min");
  require_positive(o.alpha, "alpha");
  require_positive(o.alpha1, "alpha1");
  require_limits(o.u0, o.u_min, o.u_max);
  rho_const_ = o.gamma1 * o.h_bar * o.f_tilde + o.gamma1 * o.h_bar * o.h_bar + o.gamma1 * o.k_r2 + o.gamma2 * o.varpi;
  reset();
}

void SlidingModeEsc::reset() {
  integral_.reset();
  u_ = options_.u0;
  t_ = y_r_ = e_ = i_ = tau_ = rho_ = v_ = y_norm_ = 0.0;
  n_ = 0;
}

double SlidingModeEsc::update(double y) {
  require_finite(y, "y");
  const SlidingModeEscOptions& o = options_;
  const double t = static_cast<double>(n_) * o.dt;
  const double y_r = std::min(o.k_r1 * t * t * t + o.k_r2 * t + o.y_r0, o.y_r_max);
  const double e = y - y_r;
  const double i = integral_.update(sign(e));
  const double tau = o.gamma1 * e + o.gamma2 * i;
  y_norm_ = std::max(y_norm_, std::abs(y));
  const double rho = (rho_const_ + y_norm_ * std::exp(-o.alpha1 * t)) / o.k_min + o.alpha;
  const double v = rho * std::tanh(std::sin(kPi * tau / o.gamma0));
  u_ = std::clamp(u_ + o.dt * v, o.u_min, o.u_max);
  t_ = t;
  y_r_ = y_r;
  e_ = e;
  i_ = i;
  tau_ = tau;
  rho_ = rho;
  v_ = v;
  ++n_;
  return u_;
}

void SlidingModeEsc::run(const Eigen::Ref<const Eigen::VectorXd>& measurement, Eigen::Ref<Eigen::VectorXd> output) {
  run_block(*this, measurement, output);
}

SinusoidalEsc::SinusoidalEsc(const SinusoidalEscOptions& options) : options_(options) {
  const SinusoidalEscOptions& o = options_;
  require_positive(o.dt, "dt");
  require_positive(o.a, "a");
  require_in_range(o.omega, 0.0, kPi / o.dt, "omega");
  require_positive(o.omega_h, "omega_h");
  if (std::isnan(o.omega_l) || !(o.omega_l > 0.0)) {
    throw std::invalid_argument("omega_l must be > 0 (inf: no low-pass), got " + detail::format_double(o.omega_l));
  }
  require_finite(o.k, "k");
  if (o.k == 0.0) throw std::invalid_argument("k must be nonzero (> 0 seeks a maximum, < 0 a minimum), got 0");
  require_finite(o.phase, "phase");
  require_limits(o.u0, o.u_min, o.u_max);
  c_h_ = -std::expm1(-o.omega_h * o.dt);
  c_l_ = std::isinf(o.omega_l) ? 1.0 : -std::expm1(-o.omega_l * o.dt);
  reset();
}

void SinusoidalEsc::reset() {
  w_ = 0.0;
  zeta_ = 0.0;
  theta_ = options_.u0;
  u_ = options_.u0;
  n_ = 0;
}

double SinusoidalEsc::update(double y) {
  require_finite(y, "y");
  const SinusoidalEscOptions& o = options_;
  if (n_ == 0) w_ = y;
  const double t = static_cast<double>(n_) * o.dt;
  const double eta = y - w_;
  w_ += c_h_ * eta;
  const double xi = eta * std::sin(o.omega * t - o.phase);
  zeta_ += c_l_ * (xi - zeta_);
  theta_ = std::clamp(theta_ + o.k * o.dt * zeta_, o.u_min, o.u_max);
  ++n_;
  u_ = theta_ + o.a * std::sin(o.omega * static_cast<double>(n_) * o.dt);
  return u_;
}

void SinusoidalEsc::run(const Eigen::Ref<const Eigen::VectorXd>& measurement, Eigen::Ref<Eigen::VectorXd> output) {
  run_block(*this, measurement, output);
}

}  // namespace fracpp::control

namespace fracpp::control {

namespace {

template <class Esc>
EscResponse run_esc_impl(const std::function<double(double)>& process, Esc& esc, Eigen::Index steps) {
  if (steps < 1) throw std::invalid_argument("steps must be >= 1, got " + std::to_string(steps));
  if (!process) throw std::invalid_argument("process must be callable");
  esc.reset();
  EscResponse r;
  r.time.resize(steps);
  r.inputs.resize(steps);
  r.outputs.resize(steps);
  double u = esc.output();
  Eigen::Index n = 0;
  for (; n < steps; ++n) {
    check_interrupt_every(static_cast<std::size_t>(n), 256);
    const double y = process(u);
    if (!std::isfinite(y)) {
      r.success = false;
      r.message = "the process output is not finite (" + detail::format_double(y) + ") at t = " +
                  detail::format_double(static_cast<double>(n) * esc.dt()) + " for the input " +
                  detail::format_double(u) + "; the run stopped there";
      break;
    }
    r.time(n) = static_cast<double>(n) * esc.dt();
    r.inputs(n) = u;
    r.outputs(n) = y;
    u = esc.update(y);
  }
  r.time.conservativeResize(n);
  r.inputs.conservativeResize(n);
  r.outputs.conservativeResize(n);
  if (r.success) r.message = "completed " + std::to_string(steps) + " samples";
  return r;
}

}  // namespace

EscResponse run_esc(const std::function<double(double)>& process, SlidingModeEsc& esc, Eigen::Index steps) {
  return run_esc_impl(process, esc, steps);
}

EscResponse run_esc(const std::function<double(double)>& process, SinusoidalEsc& esc, Eigen::Index steps) {
  return run_esc_impl(process, esc, steps);
}

}  // namespace fracpp::control
