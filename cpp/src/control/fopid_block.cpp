#include "fracpp/control/fopid_block.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "fracpp/approx/continuous.hpp"
#include "fracpp/approx/discrete.hpp"
#include "fracpp/approx/filter.hpp"
#include "fracpp/calculus/weights.hpp"
#include "fracpp/common/interrupt.hpp"
#include "fracpp/common/validate.hpp"
#include "fracpp/lti/element_filter.hpp"
#include "fracpp/solvers/soe.hpp"

namespace fracpp::control {

namespace {

constexpr double kPi = 3.14159265358979323846;
using cd = std::complex<double>;

}  // namespace

class FoPidBlock::Channel {
 public:
  virtual ~Channel() = default;
  virtual void reset() = 0;
  /// Coefficient of the coming input in the coming output.
  virtual double feedthrough() const = 0;
  /// The coming output for a zero input (nothing advanced).
  virtual double free_response() const = 0;
  /// Takes the sample x (the output was free_response() + feedthrough() x).
  virtual void advance(double x) = 0;
  virtual cd response(double omega) const = 0;
  virtual Eigen::Index n_modes() const = 0;
  virtual std::size_t memory_bytes() const = 0;
  virtual double kernel_error() const { return 0.0; }
};

namespace {

// I^alpha (integral) or D^mu = d/dt I^(1-mu) (derivative, 0 < mu < 1) of the piecewise-linear
// interpolant of the samples, which start at t = 0 (zero before): product-integration weights on
// the last `window` intervals, the older history in exponential modes.
class KernelChannel final : public FoPidBlock::Channel {
 public:
  KernelChannel(bool derivative, double order, double dt, double tol, Eigen::Index window, double horizon)
      : derivative_(derivative), dt_(dt), window_(window) {
    const double op = derivative ? order : -order;
    const double scale = std::pow(dt, -op);
    const Eigen::VectorXd b = scale * product_integration_weights(op, window + 1);
    const Eigen::VectorXd c = scale * product_integration_boundary(op, window + 1);
    b_.assign(b.data(), b.data() + b.size());
    we_.resize(b_.size());
    for (std::size_t j = 0; j < b_.size(); ++j) we_[j] = b_[j] + c(static_cast<Eigen::Index>(j));
    const double lag = static_cast<double>(window) * dt;
    const double kernel_order = derivative ? 1.0 - order : order;
    soe_ = fractional_kernel_soe(kernel_order, lag, horizon * dt, tol);
    power_ = soe_.power;
    const Eigen::Index m = soe_.size();
    for (std::vector<double>* a : {&e_, &p_, &q_, &p2_, &q2_, &wz_, &wy_, &z_, &y_}) a->assign(m, 0.0);
    for (Eigen::Index j = 0; j < m; ++j) {
      const auto i = static_cast<std::size_t>(j);
      const double s = soe_.exponents(j), w = soe_.weights(j);
      double mu[3];
      exponential_moments(s * dt, mu);
      e_[i] = std::exp(-s * dt);
      p_[i] = dt * mu[1];
      q_[i] = dt * (mu[0] - mu[1]);
      p2_[i] = dt * dt * mu[2];
      q2_[i] = dt * dt * (mu[1] - mu[2]);
      const double decay = w * std::exp(-s * lag);
      if (derivative) {
        // d/dt of int_0^a k(t - tau) f dtau is int_0^a k'(t - tau) f dtau, k' = -sum w s e^(-s t).
        wz_[i] = -s * decay;
      } else {
        wz_[i] = power_ == 1 ? decay * lag : decay;
        wy_[i] = power_ == 1 ? decay : 0.0;
      }
    }
    error_ = kernel_soe_error(soe_);
    if (derivative) {
      // The derivative kernel -k'(t) = mu t^(-mu-1) / Gamma(1-mu), checked on a log grid.
      const double lo = std::log(lag), hi = std::log(horizon * dt);
      const double g = std::tgamma(1.0 - order);
      double worst = 0.0;
      for (int k = 0; k < 400; ++k) {
        const double t = std::exp(lo + (hi - lo) * k / 399.0);
        double approx = 0.0;
        for (Eigen::Index j = 0; j < m; ++j) approx += soe_.weights(j) * soe_.exponents(j) * std::exp(-soe_.exponents(j) * t);
        const double exact = order * std::pow(t, -order - 1.0) / g;
        worst = std::max(worst, std::abs(approx - exact) / exact);
      }
      error_ = std::max(error_, worst);
    }
    f_.assign(static_cast<std::size_t>(window) + 1, 0.0);
  }

  void reset() override {
    std::fill(f_.begin(), f_.end(), 0.0);
    std::fill(z_.begin(), z_.end(), 0.0);
    std::fill(y_.begin(), y_.end(), 0.0);
    history_ = 0.0;
    n_ = 0;
  }

  double feedthrough() const override { return n_ == 0 && !derivative_ ? 0.0 : b_[0]; }

  double free_response() const override {
    if (n_ == 0) return 0.0;
    const Eigen::Index m = std::min(n_, window_);
    const Eigen::Index ring = window_ + 1;
    double r = we_[static_cast<std::size_t>(m)] * f_[static_cast<std::size_t>((n_ - m) % ring)];
    for (Eigen::Index j = 1, c = (n_ - 1) % ring; j < m; ++j, c = c == 0 ? ring - 1 : c - 1) {
      r += b_[static_cast<std::size_t>(j)] * f_[static_cast<std::size_t>(c)];
    }
    if (n_ > window_) r += history_;
    return r;
  }

  void advance(double x) override {
    const Eigen::Index ring = window_ + 1;
    f_[static_cast<std::size_t>(n_ % ring)] = x;
    ++n_;
    if (n_ > window_) {
      // Modes from sample m - 1 to m = n - window, exact for the piecewise-linear input.
      const Eigen::Index m = n_ - window_;
      const double fa = f_[static_cast<std::size_t>((m - 1) % ring)], fb = f_[static_cast<std::size_t>(m % ring)];
      const std::size_t modes = z_.size();
      double h = 0.0;
      if (power_ == 1) {
        for (std::size_t i = 0; i < modes; ++i) {
          y_[i] = e_[i] * (y_[i] + dt_ * z_[i]) + p2_[i] * fa + q2_[i] * fb;
          h += wy_[i] * y_[i];
        }
      }
      for (std::size_t i = 0; i < modes; ++i) {
        z_[i] = e_[i] * z_[i] + p_[i] * fa + q_[i] * fb;
        h += wz_[i] * z_[i];
      }
      history_ = h;  // the compressed history's contribution to the coming samples' output
    }
  }

  cd response(double omega) const override {
    const cd zeta = std::polar(1.0, -omega * dt_);
    cd h = 0.0, zk = 1.0;
    for (Eigen::Index j = 0; j < window_; ++j) {
      h += b_[static_cast<std::size_t>(j)] * zk;
      zk *= zeta;
    }
    h += we_[static_cast<std::size_t>(window_)] * zk;
    cd tail = 0.0;
    for (std::size_t i = 0; i < z_.size(); ++i) {
      const cd den = 1.0 - e_[i] * zeta;
      const cd zr = (q_[i] + p_[i] * zeta) / den;
      tail += wz_[i] * zr;
      if (power_ == 1) tail += wy_[i] * (e_[i] * dt_ * zeta * zr + q2_[i] + p2_[i] * zeta) / den;
    }
    return h + zk * tail;
  }

  Eigen::Index n_modes() const override { return static_cast<Eigen::Index>(z_.size()); }
  std::size_t memory_bytes() const override {
    return (f_.size() + (power_ == 1 ? 2 : 1) * z_.size()) * sizeof(double);
  }
  double kernel_error() const override { return error_; }

 private:
  bool derivative_;
  double dt_;
  Eigen::Index window_;
  KernelSoe soe_;
  int power_ = 0;
  double error_ = 0.0;
  std::vector<double> b_, we_, f_;
  std::vector<double> e_, p_, q_, p2_, q2_, wz_, wy_, z_, y_;
  double history_ = 0.0;
  Eigen::Index n_ = 0;
};

// s^mu / (Tf s + 1): w = x / (Tf s + 1), exact for the piecewise-linear input, then D^mu w by a
// KernelChannel (mu < 1) or (x - w) / Tf (mu = 1).
class FilteredKernelChannel final : public FoPidBlock::Channel {
 public:
  FilteredKernelChannel(double mu, double tf, double dt, double tol, Eigen::Index window, double horizon)
      : tf_(tf) {
    const double h = dt / tf;
    a_ = std::exp(-h);
    g_ = 1.0 + std::expm1(-h) / h;  // 1 - (1 - a) / h
    if (mu < 1.0) d_ = std::make_unique<KernelChannel>(true, mu, dt, tol, window, horizon);
    dt_ = dt;
  }
  void reset() override {
    w_ = 0.0;
    x_prev_ = 0.0;
    n_ = 0;
    if (d_) d_->reset();
  }
  // w_n = wfree + gw x_n.
  double gw() const { return n_ == 0 ? 0.0 : g_; }
  double wfree() const { return n_ == 0 ? 0.0 : a_ * w_ + (1.0 - a_) * x_prev_ - g_ * x_prev_; }
  double feedthrough() const override { return d_ ? d_->feedthrough() * gw() : (1.0 - gw()) / tf_; }
  double free_response() const override {
    return d_ ? d_->free_response() + d_->feedthrough() * wfree() : -wfree() / tf_;
  }
  void advance(double x) override {
    const double w = wfree() + gw() * x;
    if (d_) d_->advance(w);
    w_ = w;
    x_prev_ = x;
    ++n_;
  }
  cd response(double omega) const override {
    const cd zeta = std::polar(1.0, -omega * dt_);
    const cd hw = (g_ + (1.0 - a_ - g_) * zeta) / (1.0 - a_ * zeta);
    return d_ ? hw * d_->response(omega) : (1.0 - hw) / tf_;
  }
  Eigen::Index n_modes() const override { return d_ ? d_->n_modes() : 0; }
  std::size_t memory_bytes() const override { return 2 * sizeof(double) + (d_ ? d_->memory_bytes() : 0); }
  double kernel_error() const override { return d_ ? d_->kernel_error() : 0.0; }

 private:
  double tf_, a_ = 0.0, g_ = 0.0, dt_ = 0.0;
  std::unique_ptr<KernelChannel> d_;
  double w_ = 0.0, x_prev_ = 0.0;
  Eigen::Index n_ = 0;
};

// A RealizedElement run by an ElementFilter (second-order sections).
class SosChannel final : public FoPidBlock::Channel {
 public:
  explicit SosChannel(RealizedElement r) : realized_(std::move(r)), filter_(realized_) {}
  void reset() override { filter_.reset(); }
  double feedthrough() const override { return filter_.feedthrough(); }
  double free_response() const override { return filter_.free_response(); }
  void advance(double x) override { filter_.update(x); }
  cd response(double omega) const override {
    Eigen::VectorXd w(1);
    w(0) = omega;
    return realized_.frequency_response(w)(0);
  }
  Eigen::Index n_modes() const override { return realized_.sos.rows(); }
  std::size_t memory_bytes() const override {
    return static_cast<std::size_t>(2 * realized_.sos.rows() + realized_.delay_taps.size()) * sizeof(double);
  }

 private:
  RealizedElement realized_;
  ElementFilter filter_;
};

Fotf power_fotf(double num_exp, double den_exp) {
  return Fotf(Eigen::VectorXd::Ones(1), Eigen::VectorXd::Constant(1, num_exp), Eigen::VectorXd::Ones(1),
              Eigen::VectorXd::Constant(1, den_exp));
}

// s^mu (0 < mu < 1) alone: realize_element() refuses it (improper as a transfer function), but the
// Oustaloup and CFE approximations of s^mu are biproper; the same construction as for one
// fractional power inside realize_element().
RealizedElement unfiltered_derivative(double mu, double dt, const ElementFilterOptions& o) {
  RealizedElement r{power_fotf(mu, 0.0)};
  r.dt = dt;
  r.omega_b = o.omega_b;
  r.omega_h = o.omega_h;
  r.method = o.method;
  const double w0 = std::sqrt(o.omega_b * o.omega_h);
  r.prewarp_omega = w0;
  if (o.method == FractionalApprox::oustaloup) {
    r.zpk = oustaloup(mu, 0.1 * o.omega_b, 10.0 * o.omega_h, o.order);
    r.sos = tustin_sos(r.zpk, dt, w0);
  } else {
    const double c = w0 / std::tan(w0 * dt / 2.0);
    const DiscreteTf h = cfe(mu, 2.0 / c, CfeRule::tustin, o.order);
    r.sos = tf_to_sos(h.num(), h.den());
  }
  r.delay_taps = Eigen::VectorXd::Ones(1);
  return r;
}

double clamp(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

// The parallel equivalent of a whole-power form; throws for a non-integer power.
FoPid parallel_form(const FoPid& c) {
  if (c.form == FoPidForm::parallel) return c;
  const bool pi = c.form == FoPidForm::pi_power;
  const double power = pi ? c.lambda : c.mu;
  if (power != 1.0) {
    throw std::invalid_argument(std::string("form ") + (pi ? "pi_power ([PI]^lambda" : "pd_power ([PD]^mu") +
                                ") with the non-integer power " + detail::format_double(power) +
                                " has no FoPidBlock realization (it is not a finite fractional transfer "
                                "function); use the parallel form");
  }
  return pi ? fopid(c.kp, c.ki, 1.0, 0.0, 1.0, 0.0) : fopid(c.kp, 0.0, 1.0, c.kd, 1.0, c.tf);
}

}  // namespace

BlockRealization parse_block_realization(const std::string& name) {
  if (name == "kernel") return BlockRealization::kernel;
  if (name == "oustaloup") return BlockRealization::oustaloup;
  if (name == "cfe") return BlockRealization::cfe;
  throw std::invalid_argument("realization must be 'kernel', 'oustaloup' or 'cfe', got '" + name + "'");
}

std::string to_string(BlockRealization realization) {
  switch (realization) {
    case BlockRealization::kernel: return "kernel";
    case BlockRealization::oustaloup: return "oustaloup";
    case BlockRealization::cfe: return "cfe";
  }
  return "kernel";
}

AntiWindup parse_antiwindup(const std::string& name) {
  if (name == "none") return AntiWindup::none;
  if (name == "back_calculation") return AntiWindup::back_calculation;
  if (name == "conditional") return AntiWindup::conditional;
  throw std::invalid_argument("antiwindup must be 'none', 'back_calculation' or 'conditional', got '" + name + "'");
}

std::string to_string(AntiWindup scheme) {
  switch (scheme) {
    case AntiWindup::none: return "none";
    case AntiWindup::back_calculation: return "back_calculation";
    case AntiWindup::conditional: return "conditional";
  }
  return "none";
}

FoPidBlock::FoPidBlock(const FoPid& controller, const FoPidBlockOptions& options)
    : controller_(controller), options_(options) {
  FoPidBlockOptions& o = options_;
  require_positive(o.dt, "dt");
  for (double g : {controller.kp, controller.ki, controller.kd}) require_finite(g, "controller gains");
  require_in_range(controller.lambda, 0.0, 2.0, "lambda");
  require_in_range(controller.mu, 0.0, 2.0, "mu");
  require_finite(controller.tf, "Tf");
  if (controller.tf < 0.0) throw std::invalid_argument("Tf must be >= 0, got " + detail::format_double(controller.tf));
  controller_ = parallel_form(controller);
  const FoPid& c = controller_;
  if (c.kd != 0.0) {
    if (c.tf == 0.0 && c.mu >= 1.0) {
      throw std::invalid_argument("the unfiltered derivative Kd s^mu with mu = " + detail::format_double(c.mu) +
                                  " >= 1 is improper: give a derivative filter Tf > 0");
    }
    if (c.tf > 0.0 && c.mu > 1.0) {
      throw std::invalid_argument("Kd s^mu / (Tf s + 1) with mu = " + detail::format_double(c.mu) +
                                  " > 1 is improper whatever Tf: mu must be <= 1 for a filtered derivative");
    }
  }
  if (std::isnan(o.u_min) || std::isnan(o.u_max) || !(o.u_min < o.u_max)) {
    throw std::invalid_argument("u_min must be < u_max, got u_min = " + detail::format_double(o.u_min) +
                                ", u_max = " + detail::format_double(o.u_max));
  }
  if (std::isnan(o.rate_limit) || !(o.rate_limit > 0.0)) {
    throw std::invalid_argument("rate_limit must be > 0 (inf: none), got " + detail::format_double(o.rate_limit));
  }
  require_in_range(o.b, 0.0, 1.0, "b", true, true);
  require_in_range(o.c, 0.0, 1.0, "c", true, true);
  require_finite(o.tracking_gain, "tracking_gain");
  if (o.tracking_gain < 0.0) {
    throw std::invalid_argument("tracking_gain must be >= 0 (0: default), got " + detail::format_double(o.tracking_gain));
  }
  require_finite(o.transfer_time, "transfer_time");
  if (o.transfer_time < 0.0) {
    throw std::invalid_argument("transfer_time must be >= 0 (0: 10 dt), got " + detail::format_double(o.transfer_time));
  }

  if (o.realization == BlockRealization::kernel) {
    validate_kernel_memory(o.tol, o.window, o.horizon_steps);
    if (c.ki != 0.0) integral_ = std::make_unique<KernelChannel>(false, c.lambda, o.dt, o.tol, o.window, o.horizon_steps);
    if (c.kd != 0.0) {
      if (c.tf > 0.0) {
        derivative_ = std::make_unique<FilteredKernelChannel>(c.mu, c.tf, o.dt, o.tol, o.window, o.horizon_steps);
      } else {
        derivative_ = std::make_unique<KernelChannel>(true, c.mu, o.dt, o.tol, o.window, o.horizon_steps);
      }
    }
  } else {
    ElementFilterOptions eo;
    eo.omega_b = o.omega_b;
    eo.omega_h = o.omega_h == 0.0 ? 0.1 * kPi / o.dt : o.omega_h;
    eo.order = o.order;
    eo.method = o.realization == BlockRealization::oustaloup ? FractionalApprox::oustaloup : FractionalApprox::cfe;
    const double nyquist = kPi / o.dt;
    if (!(std::isfinite(eo.omega_b) && std::isfinite(eo.omega_h) && 0.0 < eo.omega_b && eo.omega_b < eo.omega_h &&
          eo.omega_h <= nyquist * (1.0 + 1e-12))) {
      throw std::invalid_argument("need 0 < omega_b < omega_h <= pi/dt, got omega_b = " +
                                  detail::format_double(eo.omega_b) + ", omega_h = " +
                                  detail::format_double(eo.omega_h) + ", pi/dt = " + detail::format_double(nyquist));
    }
    o.omega_h = eo.omega_h;
    if (c.ki != 0.0) integral_ = std::make_unique<SosChannel>(realize_element(power_fotf(0.0, c.lambda), o.dt, eo));
    if (c.kd != 0.0) {
      if (c.tf > 0.0) {
        const Fotf d(Eigen::VectorXd::Ones(1), Eigen::VectorXd::Constant(1, c.mu), Eigen::Vector2d(c.tf, 1.0),
                     Eigen::Vector2d(1.0, 0.0));
        derivative_ = std::make_unique<SosChannel>(realize_element(d, o.dt, eo));
      } else {
        derivative_ = std::make_unique<SosChannel>(unfiltered_derivative(c.mu, o.dt, eo));
      }
    }
  }

  if (o.tracking_gain > 0.0) {
    kt_ = o.tracking_gain;
  } else if (c.ki == 0.0) {
    kt_ = 1.0 / o.dt;
  } else {
    kt_ = c.kp != 0.0 ? std::abs(c.ki / c.kp) : std::abs(c.ki);
  }
  const double transfer = o.transfer_time > 0.0 ? o.transfer_time : 10.0 * o.dt;
  bias_decay_ = std::exp(-o.dt / transfer);
  reset();
}

FoPidBlock::~FoPidBlock() = default;
FoPidBlock::FoPidBlock(FoPidBlock&&) noexcept = default;
FoPidBlock& FoPidBlock::operator=(FoPidBlock&&) noexcept = default;

void FoPidBlock::reset() {
  if (integral_) integral_->reset();
  if (derivative_) derivative_->reset();
  status_ = FoPidBlockStatus{};
  u_prev_ = clamp(0.0, options_.u_min, options_.u_max);
  u_unsat_prev_ = u_prev_;
  u_manual_ = 0.0;
  bias_ = 0.0;
}

void FoPidBlock::set_manual(double u) {
  require_finite(u, "u");
  u_manual_ = clamp(u, options_.u_min, options_.u_max);
  status_.manual = true;
}

void FoPidBlock::set_auto() {
  if (!status_.manual) return;
  status_.manual = false;
  // The difference left between the manual output and what the controller would give becomes a
  // bias that decays; u_unsat_prev_ holds P + I + D of the last manual sample.
  bias_ = u_prev_ - u_unsat_prev_;
}

void FoPidBlock::compute(double reference, double measurement, Sample& s) const {
  const FoPid& c = controller_;
  const FoPidBlockOptions& o = options_;
  const double e = reference - measurement;
  const double p = c.kp * (o.b * reference - measurement);
  s.d_in = o.c * reference - measurement;
  const double d = derivative_ ? c.kd * (derivative_->free_response() + derivative_->feedthrough() * s.d_in) : 0.0;
  double i = 0.0;
  s.held = false;
  const bool manual = status_.manual;
  s.x = 0.0;
  if (integral_) {
    const double free = integral_->free_response(), g = integral_->feedthrough();
    double x = c.ki * e;
    if (manual) {
      // Tracking a fifth of the remaining difference per sample: a fractional integrator closed by a
      // gain converges only algebraically (Mittag-Leffler), so the gain is high, yet stable.
      x += (g > 0.0 ? 0.2 / g : kt_) * (u_manual_ - u_unsat_prev_);
    } else if (o.antiwindup == AntiWindup::back_calculation) {
      x += kt_ * (u_prev_ - u_unsat_prev_);
    } else if (o.antiwindup == AntiWindup::conditional) {
      const double predicted = p + d + bias_ + free + g * x;
      if ((predicted > o.u_max && x > 0.0) || (predicted < o.u_min && x < 0.0)) {
        x = 0.0;
        s.held = true;
      }
    }
    s.x = x;
    i = free + g * x;
  }
  s.saturated = false;
  s.rate_limited = false;
  if (manual) {
    s.u = u_manual_;
    s.unsat = p + i + d;
  } else {
    s.unsat = p + i + d + bias_;
    s.u = clamp(s.unsat, o.u_min, o.u_max);
    s.saturated = s.u != s.unsat;
    if (std::isfinite(o.rate_limit)) {
      const double step = o.rate_limit * o.dt;
      const double limited = clamp(s.u, u_prev_ - step, u_prev_ + step);
      s.rate_limited = limited != s.u;
      s.u = limited;
    }
  }
}

double FoPidBlock::preview(double reference, double measurement) const {
  require_finite(reference, "reference");
  require_finite(measurement, "measurement");
  Sample s;
  compute(reference, measurement, s);
  return s.u;
}

double FoPidBlock::update(double reference, double measurement) {
  require_finite(reference, "reference");
  require_finite(measurement, "measurement");
  Sample s;
  compute(reference, measurement, s);
  if (derivative_) derivative_->advance(s.d_in);
  if (integral_) integral_->advance(s.x);
  status_.integrator_held = s.held;
  status_.saturated = s.saturated;
  status_.rate_limited = s.rate_limited;
  if (status_.manual) {
    bias_ = 0.0;
  } else {
    bias_ *= bias_decay_;
  }
  u_unsat_prev_ = s.unsat;
  u_prev_ = s.u;
  ++status_.steps;
  if (s.saturated) ++status_.saturated_steps;
  if (s.rate_limited) ++status_.rate_limited_steps;
  return s.u;
}

void FoPidBlock::run(const Eigen::Ref<const Eigen::VectorXd>& reference,
                     const Eigen::Ref<const Eigen::VectorXd>& measurement, Eigen::Ref<Eigen::VectorXd> output) {
  if (reference.size() != measurement.size() || output.size() != reference.size()) {
    throw std::invalid_argument("reference, measurement and output must have the same length, got " +
                                std::to_string(reference.size()) + ", " + std::to_string(measurement.size()) +
                                " and " + std::to_string(output.size()));
  }
  require_all_finite(reference.data(), reference.data() + reference.size(), "reference");
  require_all_finite(measurement.data(), measurement.data() + measurement.size(), "measurement");
  for (Eigen::Index k = 0; k < reference.size(); ++k) {
    check_interrupt_every(static_cast<std::size_t>(k));
    output(k) = update(reference(k), measurement(k));
  }
}

Eigen::Index FoPidBlock::n_modes() const {
  return (integral_ ? integral_->n_modes() : 0) + (derivative_ ? derivative_->n_modes() : 0);
}

std::size_t FoPidBlock::memory_bytes() const {
  return (integral_ ? integral_->memory_bytes() : 0) + (derivative_ ? derivative_->memory_bytes() : 0) +
         6 * sizeof(double);
}

Eigen::VectorXcd FoPidBlock::frequency_response(const Eigen::Ref<const Eigen::VectorXd>& omega) const {
  require_all_finite(omega.data(), omega.data() + omega.size(), "omega");
  Eigen::VectorXcd h(omega.size());
  for (Eigen::Index k = 0; k < omega.size(); ++k) {
    cd v = controller_.kp;
    if (integral_) v += controller_.ki * integral_->response(omega(k));
    if (derivative_) v += controller_.kd * derivative_->response(omega(k));
    h(k) = v;
  }
  return h;
}

RealizationReport FoPidBlock::realization_error(const Eigen::Ref<const Eigen::VectorXd>& omega) const {
  require_nonempty(static_cast<std::size_t>(omega.size()), "omega");
  for (Eigen::Index k = 0; k < omega.size(); ++k) require_positive(omega(k), "omega");
  RealizationReport r;
  r.realization = options_.realization;
  r.omega = omega;
  r.response = frequency_response(omega);
  r.exact = controller_.evaluate(cd(0.0, 1.0) * omega.cast<cd>());
  r.relative_error = (r.response - r.exact).cwiseAbs().cwiseQuotient(r.exact.cwiseAbs());
  r.max_relative_error = r.relative_error.maxCoeff();
  r.n_modes = n_modes();
  r.memory_bytes = memory_bytes();
  r.kernel_error = std::max(integral_ ? integral_->kernel_error() : 0.0, derivative_ ? derivative_->kernel_error() : 0.0);
  return r;
}

}  // namespace fracpp::control
