#include "fracpp/identify/relay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fracpp/common/validate.hpp"
#include "fracpp/lti/laplace.hpp"
#include "fracpp/solvers/model.hpp"
#include "fracpp/special/mittag_leffler.hpp"

namespace fracpp {

namespace {
constexpr double kPi = 3.14159265358979323846;
const char* const kKindNames[] = {"ideal", "hysteresis", "delay", "integrator",
                                  "two_channel", "biased", "fo_integrator"};
}  // namespace

std::string relay_kind_name(RelayKind kind) { return kKindNames[static_cast<int>(kind)]; }

RelayKind relay_kind_from_name(const std::string& name) {
  for (int i = 0; i < 7; ++i) {
    if (name == kKindNames[i]) return static_cast<RelayKind>(i);
  }
  throw std::invalid_argument("kind must be one of ideal, hysteresis, delay, integrator, two_channel, "
                              "biased, fo_integrator; got '" + name + "'");
}

void validate_relay(const RelayParameters& p) {
  require_positive(p.amplitude, "amplitude");
  require_finite(p.hysteresis, "hysteresis");
  if (p.hysteresis < 0.0) {
    throw std::invalid_argument("hysteresis must be >= 0, got " + detail::format_double(p.hysteresis));
  }
  require_finite(p.delay, "delay");
  require_finite(p.integral_amplitude, "integral_amplitude");
  require_finite(p.bias, "bias");
  require_finite(p.alpha, "alpha");
  switch (p.kind) {
    case RelayKind::hysteresis:
      require_positive(p.hysteresis, "hysteresis");
      break;
    case RelayKind::delay:
      require_positive(p.delay, "delay");
      break;
    case RelayKind::two_channel:
      require_positive(p.integral_amplitude, "integral_amplitude");
      break;
    case RelayKind::biased:
      if (!(std::abs(p.bias) < p.amplitude)) {
        throw std::domain_error("bias must satisfy |bias| < amplitude (" +
                                detail::format_double(p.amplitude) + "), got " +
                                detail::format_double(p.bias));
      }
      break;
    case RelayKind::fo_integrator:
      require_in_range(p.alpha, 0.0, 2.0, "alpha");
      break;
    default:
      break;
  }
}

Relay::Relay(const RelayParameters& parameters, double dt) : p_(parameters), dt_(dt) {
  validate_relay(p_);
  require_positive(dt, "dt");
  if (p_.kind == RelayKind::delay) {
    const double lag = p_.delay / dt_;
    if (lag > 1e7) throw std::invalid_argument("delay / dt must be <= 1e7");
    ring_.assign(static_cast<std::size_t>(std::floor(lag)) + 2, 0.0);
  }
  if (p_.kind == RelayKind::fo_integrator) {
    auto model = std::make_shared<LinearFodeModel>(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1),
                                                   Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1),
                                                   p_.alpha);
    StepperOptions o;
    o.memory = StepperMemory::bounded;
    o.tol = 1e-10;
    o.window = 16;
    fo_ = std::make_unique<FractionalStepper>(model, dt_, o);
    in_ = Eigen::VectorXd::Zero(1);
    out_ = Eigen::VectorXd::Zero(1);
  }
  reset();
}

void Relay::reset() {
  n_ = 0;
  state_ = state_i_ = 1;
  v_ = integral_ = prev_e_ = 0.0;
  std::fill(ring_.begin(), ring_.end(), 0.0);
  ring_pos_ = 0;
  if (fo_) fo_->reset();
}

int Relay::switch_state(int state, double v, double eps) {
  if (eps <= 0.0) return v >= 0.0 ? 1 : -1;
  if (v > eps) return 1;
  if (v < -eps) return -1;
  return state;
}

double Relay::integrate(double e) {
  // Trapezoidal rule: the integral of the piecewise-linear error up to t_k.
  if (n_ > 0) integral_ += 0.5 * dt_ * (prev_e_ + e);
  return integral_;
}

double Relay::delayed(double e) {
  const auto size = static_cast<Eigen::Index>(ring_.size());
  ring_[static_cast<std::size_t>(ring_pos_)] = e;
  const double lag = p_.delay / dt_;
  const double t_back = static_cast<double>(n_) - lag;  // sample index of t_k - l
  if (t_back < 0.0) return std::numeric_limits<double>::quiet_NaN();
  const auto m = static_cast<Eigen::Index>(std::floor(lag));
  const double f = lag - static_cast<double>(m);
  auto at = [&](Eigen::Index back) {
    return ring_[static_cast<std::size_t>(((ring_pos_ - back) % size + size) % size)];
  };
  const double a = at(m);
  const double b = (f > 0.0) ? at(m + 1) : a;
  return (1.0 - f) * a + f * b;
}

double Relay::update(double error, double t) {
  require_finite(t, "t");
  const double expect = static_cast<double>(n_) * dt_;
  if (std::abs(t - expect) > 1e-3 * dt_) {
    throw std::invalid_argument("t must be the relay's next sample time " + detail::format_double(expect) +
                                ", got " + detail::format_double(t));
  }
  return update(error);
}

double Relay::update(double error) {
  require_finite(error, "error");
  double u = 0.0;
  const double eps = p_.hysteresis;
  switch (p_.kind) {
    case RelayKind::ideal:
    case RelayKind::hysteresis:
      v_ = error;
      state_ = switch_state(state_, v_, eps);
      u = p_.amplitude * state_;
      break;
    case RelayKind::biased:
      v_ = error;
      state_ = switch_state(state_, v_, eps);
      u = p_.bias + p_.amplitude * state_;
      break;
    case RelayKind::delay: {
      const double d = delayed(error);
      if (std::isnan(d)) {
        u = 0.0;  // nothing has come through the delay yet
      } else {
        v_ = d;
        state_ = switch_state(state_, v_, eps);
        u = p_.amplitude * state_;
      }
      ring_pos_ = (ring_pos_ + 1) % static_cast<Eigen::Index>(ring_.size());
      break;
    }
    case RelayKind::integrator:
      v_ = integrate(error);
      state_ = switch_state(state_, v_, eps);
      u = p_.amplitude * state_;
      break;
    case RelayKind::two_channel: {
      v_ = error;
      state_ = switch_state(state_, v_, eps);
      const double vi = integrate(error);
      state_i_ = switch_state(state_i_, vi, 0.0);
      u = p_.amplitude * state_ + p_.integral_amplitude * state_i_;
      break;
    }
    case RelayKind::fo_integrator:
      in_(0) = error;
      fo_->step(in_, out_);
      v_ = out_(0);
      state_ = switch_state(state_, v_, eps);
      u = p_.amplitude * state_;
      break;
  }
  prev_e_ = error;
  ++n_;
  return u;
}

std::complex<double> describing_function(const RelayParameters& p, double amplitude, double omega) {
  validate_relay(p);
  require_positive(amplitude, "amplitude");
  require_positive(omega, "omega");
  using cd = std::complex<double>;
  const double n0 = 4.0 * p.amplitude / (kPi * amplitude);
  auto hyst = [&](double a_in) {  // eq. 3.45: e^{-j asin(eps / A)}
    if (p.hysteresis <= 0.0) return cd(1.0, 0.0);
    if (!(a_in > p.hysteresis)) {
      throw std::domain_error("amplitude must exceed the hysteresis " + detail::format_double(p.hysteresis) +
                              " at the relay input, got " + detail::format_double(a_in));
    }
    return std::polar(1.0, -std::asin(p.hysteresis / a_in));
  };
  switch (p.kind) {
    case RelayKind::ideal:
    case RelayKind::hysteresis:
    case RelayKind::biased:
      return n0 * hyst(amplitude);                                    // eqs. 3.38, 3.45
    case RelayKind::delay:
      return n0 * hyst(amplitude) * std::polar(1.0, -omega * p.delay);  // eq. 3.47 (phase w l)
    case RelayKind::integrator:
      return cd(0.0, -1.0) * n0 * hyst(amplitude / omega);           // eq. 3.49
    case RelayKind::two_channel:
      return n0 * hyst(amplitude) - cd(0.0, 4.0 * p.integral_amplitude / (kPi * amplitude));  // eq. 3.50
    case RelayKind::fo_integrator:                                    // eq. 3.54
      return n0 * std::polar(1.0, -p.alpha * kPi / 2.0) * hyst(amplitude / std::pow(omega, p.alpha));
  }
  return n0;
}

double describing_function_phase(const RelayParameters& p, double amplitude, double omega) {
  double phase = std::arg(-1.0 / describing_function(p, amplitude, omega));
  if (phase > 1e-12) phase -= 2.0 * kPi;
  return phase;
}

FotfPlantSource::FotfPlantSource(const Fotf& plant, double dt, double noise_std, std::uint64_t seed)
    : plant_(plant), dt_(dt), noise_std_(noise_std), rng_(seed) {
  require_positive(dt, "dt");
  require_finite(noise_std, "noise_std");
  if (noise_std < 0.0) throw std::invalid_argument("noise_std must be >= 0, got " + detail::format_double(noise_std));
  if (!plant.is_proper()) throw std::domain_error("plant must be proper (numerator order <= denominator order)");
  const auto& nc = plant.num_coeffs();
  const auto& ne = plant.num_exponents();
  const auto& dc = plant.den_coeffs();
  const auto& de = plant.den_exponents();
  if (nc.size() == 1 && ne(0) == 0.0) {
    if (dc.size() == 2 && de(1) == 0.0 && de(0) > 0.0 && de(0) < 2.0) {
      closed_form_ = 1;
      gain_ = nc(0) / dc(1);
      rate_ = dc(1) / dc(0);
      order_ = de(0);
    } else if (dc.size() == 1 && de(0) > 0.0 && de(0) <= 2.0) {
      closed_form_ = 2;
      gain_ = nc(0) / dc(0) / std::tgamma(de(0) + 1.0);
      order_ = de(0);
    }
  }
  jumps_.reserve(1024);
}

void FotfPlantSource::extend_table(Eigen::Index size) {
  const auto old = static_cast<Eigen::Index>(table_.size());
  if (size <= old) return;
  const Eigen::Index grow = std::max<Eigen::Index>(size, std::max<Eigen::Index>(old * 2, 4096));
  const double L = plant_.delay();
  Eigen::VectorXd tau(grow - old);
  for (Eigen::Index m = old; m < grow; ++m) tau(m - old) = static_cast<double>(m) * dt_ - L;
  table_.resize(static_cast<std::size_t>(grow), 0.0);
  if (closed_form_ == 1) {
    if (order_ == 1.0) {
      for (Eigen::Index i = 0; i < tau.size(); ++i) {
        if (tau(i) > 0.0) table_[static_cast<std::size_t>(old + i)] = gain_ * -std::expm1(-rate_ * tau(i));
      }
    } else {
      const MittagLeffler ml(order_);
      for (Eigen::Index i = 0; i < tau.size(); ++i) {
        if (tau(i) > 0.0) {
          table_[static_cast<std::size_t>(old + i)] = gain_ * (1.0 - ml(-rate_ * std::pow(tau(i), order_)));
        }
      }
    }
    return;
  }
  if (closed_form_ == 2) {
    for (Eigen::Index i = 0; i < tau.size(); ++i) {
      if (tau(i) > 0.0) table_[static_cast<std::size_t>(old + i)] = gain_ * std::pow(tau(i), order_);
    }
    return;
  }
  std::vector<Eigen::Index> idx;
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    if (tau(i) > 0.0) idx.push_back(i);
  }
  if (idx.empty()) return;
  Eigen::VectorXd tp(static_cast<Eigen::Index>(idx.size()));
  for (std::size_t i = 0; i < idx.size(); ++i) tp(static_cast<Eigen::Index>(i)) = tau(idx[i]);
  const FoRational F(plant_.num_coeffs(), plant_.num_exponents(), plant_.den_coeffs(), plant_.den_exponents(), 1);
  const InverseLaplaceResult r = invert_laplace(F, tp);
  if (!r.success) throw std::runtime_error("plant step response: " + r.message);
  for (std::size_t i = 0; i < idx.size(); ++i) {
    table_[static_cast<std::size_t>(old + idx[i])] = r.f(static_cast<Eigen::Index>(i));
  }
}

double FotfPlantSource::step(double u) {
  require_finite(u, "u");
  if (u != last_u_) {
    jumps_.emplace_back(n_, u - last_u_);
    last_u_ = u;
  }
  ++n_;
  extend_table(n_ + 1);
  double y = 0.0;
  for (const auto& [j, du] : jumps_) y += du * table_[static_cast<std::size_t>(n_ - j)];
  clean_ = y;
  if (!std::isfinite(y)) throw std::runtime_error("plant output is not finite at t = " + detail::format_double(n_ * dt_));
  return noise_std_ > 0.0 ? y + noise_std_ * normal_(rng_) : y;
}

}  // namespace fracpp
