#include "fracpp/peltier/plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fracpp/common/validate.hpp"

namespace fracpp {
namespace peltier {

namespace {

constexpr double kPwmMax = 255.0;
constexpr double kKelvin = 273.15;

void check_element(const FoElement& e, const std::string& name) {
  require_finite(e.gain, (name + ".gain").c_str());
  require_positive(e.time_constant, (name + ".time_constant").c_str());
  require_in_range(e.alpha, 0.0, 1.0, (name + ".alpha").c_str(), false, true);
}

// One block of four elements (zone i, input j) -> the rows of A, B, C.
void fill_block(const FoElement (&el)[2][2], Eigen::Index state0, Eigen::Index input0,
                Eigen::MatrixXd& a, Eigen::MatrixXd& b, Eigen::MatrixXd& c, Eigen::VectorXd& alpha) {
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      const Eigen::Index s = state0 + 2 * i + j;
      const FoElement& e = el[i][j];
      // T D^alpha x = -x + K v
      a(s, s) = -1.0 / e.time_constant;
      b(s, input0 + j) = e.gain / e.time_constant;
      c(i, s) = 1.0;
      alpha(s) = e.alpha;
    }
  }
}

std::shared_ptr<LinearFodeModel> build_model(const PlantParams& p) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(12, 12), b = Eigen::MatrixXd::Zero(12, 6),
                  c = Eigen::MatrixXd::Zero(2, 12), d = Eigen::MatrixXd::Zero(2, 6);
  Eigen::VectorXd alpha(12);
  fill_block(p.cooling, 0, 0, a, b, c, alpha);
  fill_block(p.heating, 4, 2, a, b, c, alpha);
  fill_block(p.hot_side, 8, 4, a, b, c, alpha);
  return std::make_shared<LinearFodeModel>(a, b, c, d, alpha);
}

StepperOptions plant_stepper_options() {
  StepperOptions o;
  o.memory = StepperMemory::bounded;
  o.tol = 1e-8;
  o.window = 16;
  o.horizon_steps = 1e8;
  return o;
}

}  // namespace

PlantParams PlantParams::dissertation() {
  PlantParams p;
  // Eq. 5.13 (cooling, u > 0).
  p.cooling[0][0] = {-0.018, 6.73, 0.9};
  p.cooling[0][1] = {-0.008, 6.91, 0.9};
  p.cooling[1][0] = {-0.008, 6.86, 0.9};
  p.cooling[1][1] = {-0.019, 6.68, 0.9};
  // Eq. 5.14 (heating, u < 0).
  p.heating[0][0] = {-0.158, 15.7, 0.8};
  p.heating[0][1] = {-0.035, 15.9, 0.8};
  p.heating[1][0] = {-0.037, 15.8, 0.8};
  p.heating[1][1] = {-0.16, 16.0, 0.8};
  // Hot-side accumulation: slower than the cooling path, so hard cooling first drops the
  // temperature and then loses ground (sec. 2.3.4). Full cooling: -0.018*255 + 0.02*255 > 0.
  p.hot_side[0][0] = {0.020, 60.0, 0.8};
  p.hot_side[0][1] = {0.006, 70.0, 0.8};
  p.hot_side[1][0] = {0.006, 70.0, 0.8};
  p.hot_side[1][1] = {0.021, 60.0, 0.8};
  const double mix[4][2] = {{1.0, 0.0}, {0.75, 0.25}, {0.25, 0.75}, {0.0, 1.0}};
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 2; ++i) p.sensor_mix[k][i] = mix[k][i];
  return p;
}

void PlantParams::validate() const {
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      const std::string ij = "[" + std::to_string(i) + "][" + std::to_string(j) + "]";
      check_element(cooling[i][j], "cooling" + ij);
      check_element(heating[i][j], "heating" + ij);
      check_element(hot_side[i][j], "hot_side" + ij);
    }
  }
  for (int k = 0; k < 4; ++k) {
    const std::string name = "sensor_mix[" + std::to_string(k) + "]";
    require_in_range(sensor_mix[k][0], 0.0, 1.0, name.c_str(), true, true);
    require_in_range(sensor_mix[k][1], 0.0, 1.0, name.c_str(), true, true);
    if (std::fabs(sensor_mix[k][0] + sensor_mix[k][1] - 1.0) > 1e-9) {
      throw std::invalid_argument(name + " must sum to 1");
    }
  }
  require_in_range(ambient_c, -50.0, 100.0, "ambient_c", true, true);
  require_in_range(dt, 0.0, 1.0, "dt", false, true);
}

void plant_drive(double u1, double u2, Eigen::Ref<Eigen::VectorXd> v) {
  const double u[2] = {std::clamp(u1, -kPwmMax, kPwmMax), std::clamp(u2, -kPwmMax, kPwmMax)};
  for (int j = 0; j < 2; ++j) {
    const double cool = std::max(u[j], 0.0);
    v(j) = cool;
    v(2 + j) = std::min(u[j], 0.0);
    v(4 + j) = cool * cool / kPwmMax;
  }
}

Plant::Plant(const PlantParams& params)
    : params_((params.validate(), params)),
      model_(build_model(params_)),
      stepper_(model_, params_.dt, plant_stepper_options()),
      input_(Eigen::VectorXd::Zero(6)),
      output_(Eigen::VectorXd::Zero(2)) {
  reset();
}

void Plant::step(double u1, double u2) {
  if (!std::isfinite(u1) || !std::isfinite(u2)) {
    throw std::invalid_argument("plant outputs u1, u2 must be finite");
  }
  plant_drive(u1, u2, input_);
  stepper_.step(input_, output_);
  time_ = static_cast<double>(stepper_.steps_taken() - 1) * params_.dt;
}

Eigen::Vector2d Plant::zones_c() const {
  return Eigen::Vector2d(params_.ambient_c + output_(0), params_.ambient_c + output_(1));
}

std::array<double, 4> Plant::spots_c() const {
  const Eigen::Vector2d z = zones_c();
  std::array<double, 4> s{};
  for (int k = 0; k < 4; ++k) s[k] = params_.sensor_mix[k][0] * z(0) + params_.sensor_mix[k][1] * z(1);
  return s;
}

void Plant::reset() {
  // The stepper's k-th call returns the sample at t_k for the input at t_k: the first call is
  // the initial state (t = 0, outputs off); each step() then moves to the next sample.
  stepper_.reset();
  input_.setZero();
  stepper_.step(input_, output_);
  time_ = 0.0;
}

Eigen::Vector2d Plant::steady_state_rise(double u1, double u2) const {
  Eigen::VectorXd v(6);
  plant_drive(u1, u2, v);
  Eigen::Vector2d rise = Eigen::Vector2d::Zero();
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      rise(i) += params_.cooling[i][j].gain * v(j) + params_.heating[i][j].gain * v(2 + j) +
                 params_.hot_side[i][j].gain * v(4 + j);
    }
  }
  return rise;
}

void SensorParams::validate() const {
  require_positive(quantum_c, "quantum_c");
  require_in_range(noise_c, 0.0, 10.0, "noise_c", true, true);
  require_in_range(filter_tau_s, 0.0, 100.0, "filter_tau_s", true, true);
  require_in_range(latency_s, 0.0, 10.0, "latency_s", true, true);
  require_in_range(read_error_prob, 0.0, 1.0, "read_error_prob", true, true);
  require_in_range(die_coupling, 0.0, 1.0, "die_coupling", true, true);
}

SensorBank::SensorBank(const SensorParams& params, double dt, uint64_t seed)
    : params_((params.validate(), params)), rng_(seed) {
  require_positive(dt, "dt");
  a_ = params_.filter_tau_s > 0.0 ? 1.0 - std::exp(-dt / params_.filter_tau_s) : 1.0;
  delay_ = static_cast<std::size_t>(std::llround(params_.latency_s / dt));
  line_ = Eigen::MatrixXd::Zero(4, static_cast<Eigen::Index>(delay_ + 1));
}

void SensorBank::update(const std::array<double, 4>& spots_c, double ambient_c) {
  if (!primed_) {
    // A sensor switched on in front of the plate has settled on it.
    for (int k = 0; k < 4; ++k) state_[k] = spots_c[k];
    for (Eigen::Index j = 0; j < line_.cols(); ++j)
      for (int k = 0; k < 4; ++k) line_(k, j) = spots_c[k];
    primed_ = true;
  }
  head_ = (head_ + 1) % line_.cols();
  for (int k = 0; k < 4; ++k) {
    state_[k] += a_ * (spots_c[k] - state_[k]);
    line_(k, head_) = state_[k];
    ambient_[k] = ambient_c + params_.die_coupling * (state_[k] - ambient_c);
  }
}

double SensorBank::filtered_c(int k) const {
  // The oldest entry of the ring is delay_ updates old.
  const Eigen::Index oldest = (head_ + 1) % line_.cols();
  return line_(k, oldest);
}

uint16_t SensorBank::to_raw(double celsius, double quantum_c) {
  // Quantised to quantum_c, expressed in the device's raw unit (0.02 K per count).
  const double kelvin = std::round((celsius + kKelvin) / quantum_c) * quantum_c;
  const double counts = std::round(kelvin / 0.02);
  return static_cast<uint16_t>(std::clamp(counts, 0.0, 65535.0));
}

bool SensorBank::read(int k, uint16_t* object_raw, uint16_t* ambient_raw) {
  if (k < 0 || k > 3) throw std::invalid_argument("sensor index must be in 0..3, got " + std::to_string(k));
  if (params_.read_error_prob > 0.0 && uniform_(rng_) < params_.read_error_prob) return false;
  const double noise = params_.noise_c > 0.0 ? params_.noise_c * normal_(rng_) : 0.0;
  *object_raw = to_raw(filtered_c(k) + noise, params_.quantum_c);
  *ambient_raw = to_raw(ambient_[k], params_.quantum_c);
  return true;
}

}  // namespace peltier
}  // namespace fracpp
