#include "fracpp/control/plasma.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fracpp/approx/discrete.hpp"
#include "fracpp/common/interrupt.hpp"
#include "fracpp/common/validate.hpp"

namespace fracpp::control {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kKelvin = 273.15;
using cd = std::complex<double>;

void check_network(const MatchingNetwork& n) {
  require_positive(n.frequency, "frequency");
  require_positive(n.source_resistance, "source_resistance");
  require_positive(n.forward_power, "forward_power");
  require_positive(n.inductance, "inductance");
}

void check_recipe(const PlasmaRecipe& r) {
  require_finite(r.temperature, "temperature");
  if (!(r.temperature > -kKelvin)) {
    throw std::invalid_argument("temperature must be > -273.15 deg C, got " + detail::format_double(r.temperature));
  }
  require_positive(r.pressure, "pressure");
  require_positive(r.gas_flow, "gas_flow");
}

// Multiples of dt: the ratio, or throws naming `name`.
Eigen::Index multiple_of(double interval, double dt, const char* name) {
  require_positive(interval, name);
  const double ratio = interval / dt;
  const double rounded = std::round(ratio);
  if (rounded < 1.0 || std::abs(ratio - rounded) > 1e-9 * std::max(1.0, ratio)) {
    throw std::invalid_argument(std::string(name) + " must be a positive multiple of dt = " + detail::format_double(dt) +
                                ", got " + detail::format_double(interval));
  }
  return static_cast<Eigen::Index>(rounded);
}

}  // namespace

cd plasma_impedance(const PlasmaModel& m, const PlasmaRecipe& recipe) {
  require_positive(m.frequency, "frequency");
  require_positive(m.vacuum_capacitance, "vacuum_capacitance");
  require_finite(m.nominal_impedance.real(), "nominal_impedance");
  require_finite(m.nominal_impedance.imag(), "nominal_impedance");
  if (!(m.nominal_impedance.real() > 0.0)) {
    throw std::invalid_argument("nominal_impedance must have a positive real part, got " +
                                detail::format_double(m.nominal_impedance.real()));
  }
  for (double e : {m.temperature_exponent, m.flow_exponent, m.pressure_exponent}) require_finite(e, "exponents");
  check_recipe(m.nominal);
  check_recipe(recipe);
  const double w = 2.0 * kPi * m.frequency;
  const cd branch_admittance = 1.0 / m.nominal_impedance - cd(0.0, w * m.vacuum_capacitance);
  const cd branch = 1.0 / branch_admittance;
  if (!(branch.imag() > 0.0)) {
    throw std::invalid_argument("vacuum_capacitance must exceed Im(1 / nominal_impedance) / omega = " +
                                detail::format_double((1.0 / m.nominal_impedance).imag() / w) +
                                " F for an inductive plasma branch, got " + detail::format_double(m.vacuum_capacitance));
  }
  const double lp0 = branch.imag() / w;
  const double nu0 = branch.real() / lp0;
  const double density = std::pow((recipe.temperature + kKelvin) / (m.nominal.temperature + kKelvin), m.temperature_exponent) *
                         std::pow(recipe.gas_flow / m.nominal.gas_flow, m.flow_exponent);
  const double lp = lp0 / density;
  const double nu = nu0 * std::pow(recipe.pressure / m.nominal.pressure, m.pressure_exponent);
  const cd y = cd(0.0, w * m.vacuum_capacitance) + 1.0 / cd(nu * lp, w * lp);
  return 1.0 / y;
}

cd input_impedance(const MatchingNetwork& n, double capacitance_pf, cd plasma) {
  check_network(n);
  require_positive(capacitance_pf, "capacitance");
  const double w = 2.0 * kPi * n.frequency;
  const cd series = plasma + cd(0.0, w * n.inductance);
  return 1.0 / (1.0 / series + cd(0.0, w * capacitance_pf * 1e-12));
}

double load_power(const MatchingNetwork& n, double capacitance_pf, cd plasma) {
  const cd z = input_impedance(n, capacitance_pf, plasma);
  const double vs2 = 8.0 * n.source_resistance * n.forward_power;
  return 0.5 * vs2 * z.real() / std::norm(n.source_resistance + z);
}

cd reflection_coefficient(const MatchingNetwork& n, double capacitance_pf, cd plasma) {
  const cd z = input_impedance(n, capacitance_pf, plasma);
  return (z - n.source_resistance) / (z + n.source_resistance);
}

MatchingOptimum optimal_capacitance(const MatchingNetwork& n, cd plasma, double c_min, double c_max) {
  require_positive(c_min, "c_min");
  require_finite(c_max, "c_max");
  if (!(c_max > c_min)) {
    throw std::invalid_argument("c_max must be > c_min, got c_min = " + detail::format_double(c_min) +
                                ", c_max = " + detail::format_double(c_max));
  }
  check_network(n);
  const auto cells = static_cast<Eigen::Index>(std::ceil(c_max - c_min));
  const double h = (c_max - c_min) / static_cast<double>(cells);
  Eigen::Index best = 0;
  double best_p = -1.0;
  for (Eigen::Index k = 0; k <= cells; ++k) {
    const double p = load_power(n, c_min + h * static_cast<double>(k), plasma);
    if (p > best_p) {
      best_p = p;
      best = k;
    }
  }
  double a = c_min + h * static_cast<double>(std::max<Eigen::Index>(best - 1, 0));
  double b = c_min + h * static_cast<double>(std::min(best + 1, cells));
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = load_power(n, x1, plasma), f2 = load_power(n, x2, plasma);
  for (int it = 0; it < 60 && b - a > 1e-9; ++it) {
    if (f1 > f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = load_power(n, x1, plasma);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = load_power(n, x2, plasma);
    }
  }
  MatchingOptimum r;
  r.capacitance = 0.5 * (a + b);
  r.power = load_power(n, r.capacitance, plasma);
  if (best_p > r.power) {  // the maximum at an end of the range
    r.capacitance = c_min + h * static_cast<double>(best);
    r.power = best_p;
  }
  return r;
}

PlasmaMatchingCase::PlasmaMatchingCase(const PlasmaCaseOptions& options) : options_(options) {
  const PlasmaCaseOptions& o = options_;
  require_positive(o.dt, "dt");
  ratio_ = multiple_of(o.actuator_dt, o.dt, "actuator_dt");
  const RecipeDrift& d = o.drift;
  require_finite(d.temperature_amplitude, "temperature_amplitude");
  require_positive(d.temperature_period, "temperature_period");
  require_finite(d.pressure_step, "pressure_step");
  require_finite(d.pressure_step_time, "pressure_step_time");
  require_finite(d.gas_flow_noise, "gas_flow_noise");
  if (d.gas_flow_noise < 0.0) {
    throw std::invalid_argument("gas_flow_noise must be >= 0, got " + detail::format_double(d.gas_flow_noise));
  }
  noise_ratio_ = multiple_of(d.noise_interval, o.dt, "noise_interval");
  check_network(o.network);
  if (o.actuator_num.size() < 1 || o.actuator_den.size() < 1 || o.actuator_num.size() > o.actuator_den.size()) {
    throw std::invalid_argument("actuator_num must be nonempty and no longer than actuator_den (a proper model)");
  }
  if (o.actuator_num.size() > 0 && o.actuator_num(0) != 0.0) {
    throw std::invalid_argument("actuator_num[0] must be 0 (a strictly proper actuator, one sample of delay), got " +
                                detail::format_double(o.actuator_num(0)));
  }
  const DiscreteTf g(o.actuator_num, o.actuator_den, o.actuator_dt);
  if (!g.is_stable()) {
    const Eigen::VectorXcd p = g.poles();
    throw std::invalid_argument("actuator_den must have all poles strictly inside the unit circle (a stable actuator), "
                                "largest |pole| = " + detail::format_double(p.cwiseAbs().maxCoeff()));
  }
  require_positive(o.c_min, "c_min");
  require_finite(o.c_max, "c_max");
  require_finite(o.c_initial, "c_initial");
  if (!(o.c_min < o.c_initial && o.c_initial < o.c_max)) {
    throw std::invalid_argument("c_initial must be in (c_min, c_max) = (" + detail::format_double(o.c_min) + ", " +
                                detail::format_double(o.c_max) + "), got " + detail::format_double(o.c_initial));
  }
  plasma_impedance(o.plasma, o.plasma.nominal);  // validates the plasma model
  const auto len = static_cast<std::size_t>(o.actuator_den.size());
  u_hist_.assign(len, 0.0);
  y_hist_.assign(len, 0.0);
  reset();
}

void PlasmaMatchingCase::reset() {
  std::fill(u_hist_.begin(), u_hist_.end(), 0.0);
  std::fill(y_hist_.begin(), y_hist_.end(), 0.0);
  rng_.seed(options_.seed);
  normal_.reset();
  noise_ = 0.0;
  c_ = options_.c_initial;
  recipe_ = options_.plasma.nominal;
  zp_ = plasma_impedance(options_.plasma, recipe_);
  n_ = 0;
}

PlasmaRecipe PlasmaMatchingCase::recipe_at(double t, double noise) const {
  const RecipeDrift& d = options_.drift;
  PlasmaRecipe r = options_.plasma.nominal;
  r.temperature += d.temperature_amplitude * std::sin(2.0 * kPi * t / d.temperature_period);
  if (t >= d.pressure_step_time) r.pressure += d.pressure_step;
  r.gas_flow += noise;
  return r;
}

double PlasmaMatchingCase::step(double command) {
  require_finite(command, "command");
  const PlasmaCaseOptions& o = options_;
  if (n_ > 0 && n_ % ratio_ == 0) {
    // y_k = sum_{i>=1} b_i u_{k-i} - sum_{i>=1} a_i y_{k-i} (deviations; u_hist_[i-1] = u_{k-i}).
    const Eigen::Index len = o.actuator_den.size();
    double y = 0.0;
    for (Eigen::Index i = 1; i < len; ++i) {
      const auto k = static_cast<std::size_t>(i - 1);
      if (i < o.actuator_num.size()) y += o.actuator_num(i) * u_hist_[k];
      y -= o.actuator_den(i) * y_hist_[k];
    }
    y /= o.actuator_den(0);
    for (std::size_t k = u_hist_.size() - 1; k > 0; --k) {
      u_hist_[k] = u_hist_[k - 1];
      y_hist_[k] = y_hist_[k - 1];
    }
    u_hist_[0] = command - o.c_initial;
    y_hist_[0] = y;
    c_ = std::clamp(o.c_initial + y, o.c_min, o.c_max);
  } else if (n_ == 0) {
    u_hist_[0] = command - o.c_initial;
  }
  if (n_ > 0 && n_ % noise_ratio_ == 0) noise_ = o.drift.gas_flow_noise * normal_(rng_);
  const double t = static_cast<double>(n_) * o.dt;
  recipe_ = recipe_at(t, noise_);
  zp_ = plasma_impedance(o.plasma, recipe_);
  ++n_;
  return load_power(o.network, c_, zp_);
}

namespace {

template <class Esc>
PlasmaEscResult run_plasma_impl(const PlasmaCaseOptions& options, Esc& esc, double duration) {
  PlasmaMatchingCase plant(options);
  require_positive(duration, "duration");
  if (std::abs(esc.dt() - plant.dt()) > 1e-12 * plant.dt()) {
    throw std::invalid_argument("the ESC's dt (" + detail::format_double(esc.dt()) + ") must equal the case's dt (" +
                                detail::format_double(plant.dt()) + ")");
  }
  esc.reset();
  const auto steps = static_cast<Eigen::Index>(std::floor(duration / plant.dt() + 1e-9));
  PlasmaEscResult r;
  for (Eigen::VectorXd* v : {&r.time, &r.command, &r.capacitance, &r.load_power, &r.reflected_power, &r.reflection,
                             &r.optimum_power, &r.optimum_capacitance, &r.temperature, &r.pressure, &r.gas_flow}) {
    v->resize(steps);
  }
  const MatchingNetwork& net = options.network;
  double u = esc.output();
  for (Eigen::Index n = 0; n < steps; ++n) {
    check_interrupt_every(static_cast<std::size_t>(n), 256);
    const double y = plant.step(u);
    const cd zp = plant.impedance();
    const double gamma = std::abs(reflection_coefficient(net, plant.capacitance(), zp));
    const MatchingOptimum best = optimal_capacitance(net, zp, options.c_min, options.c_max);
    r.time(n) = static_cast<double>(n) * plant.dt();
    r.command(n) = u;
    r.capacitance(n) = plant.capacitance();
    r.load_power(n) = y;
    r.reflection(n) = gamma;
    r.reflected_power(n) = gamma * gamma * net.forward_power;
    r.optimum_power(n) = best.power;
    r.optimum_capacitance(n) = best.capacitance;
    r.temperature(n) = plant.recipe().temperature;
    r.pressure(n) = plant.recipe().pressure;
    r.gas_flow(n) = plant.recipe().gas_flow;
    u = esc.update(y);
  }
  r.message = "completed " + std::to_string(steps) + " samples";
  return r;
}

}  // namespace

PlasmaEscResult run_plasma_esc(const PlasmaCaseOptions& options, SlidingModeEsc& esc, double duration) {
  return run_plasma_impl(options, esc, duration);
}

PlasmaEscResult run_plasma_esc(const PlasmaCaseOptions& options, SinusoidalEsc& esc, double duration) {
  return run_plasma_impl(options, esc, duration);
}

Eigen::MatrixXd plasma_power_sweep(const PlasmaModel& plasma, const MatchingNetwork& network,
                                   const std::vector<PlasmaRecipe>& recipes,
                                   const Eigen::Ref<const Eigen::VectorXd>& capacitance_pf) {
  require_nonempty(recipes.size(), "recipes");
  require_nonempty(static_cast<std::size_t>(capacitance_pf.size()), "capacitance");
  Eigen::MatrixXd p(static_cast<Eigen::Index>(recipes.size()), capacitance_pf.size());
  for (std::size_t i = 0; i < recipes.size(); ++i) {
    const cd zp = plasma_impedance(plasma, recipes[i]);
    for (Eigen::Index k = 0; k < capacitance_pf.size(); ++k) {
      p(static_cast<Eigen::Index>(i), k) = load_power(network, capacitance_pf(k), zp);
    }
  }
  return p;
}

}  // namespace fracpp::control
