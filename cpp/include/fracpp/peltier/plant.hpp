#pragma once
/// \file
/// The simulated Peltier cold plate: an asymmetric, input-direction-dependent fractional-order
/// MIMO thermal process (2 PWM inputs, 2 plate zones) and the four MLX90614 thermometers that
/// look at it.
///
/// Each element is K / (T s^alpha + 1), realised as the pseudo state T D^alpha x = -x + K v
/// (dissertation eq. 5.15 is the same realisation) and integrated by FractionalStepper.
/// Zone i, input j (u_j in PWM counts, -255..255):
///   cooling (u_j > 0) follows eq. 5.13 on v = max(u_j, 0),
///   heating (u_j < 0) follows eq. 5.14 on v = min(u_j, 0),
///   hot-side heat accumulation (sections 2.3.4 and 5.1.4): a slow positive element driven by
///   v = max(u_j, 0)^2 / 255, so hard cooling warms the plate again later (a fractional-order
///   inverse response) while the small-signal gain at u = 0 stays eq. 5.13's.
/// Zone temperatures are ambient plus the element outputs; sensor k sees the mix
/// sum_i mix(k, i) zone_i (sensors 0 and 3 sit on the two Peltiers, 1 and 2 between them).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <random>

#include "fracpp/solvers/model.hpp"
#include "fracpp/solvers/stepper.hpp"

namespace fracpp {
namespace peltier {

/// K / (T s^alpha + 1).
struct FoElement {
  double gain = 0.0;           // degC per PWM count (per count^2/255 for the hot side)
  double time_constant = 1.0;  // T, s^alpha
  double alpha = 1.0;
};

struct PlantParams {
  FoElement cooling[2][2];   // [zone][input], eq. 5.13
  FoElement heating[2][2];   // [zone][input], eq. 5.14
  FoElement hot_side[2][2];  // [zone][input], driven by max(u, 0)^2 / 255
  double sensor_mix[4][2];   // rows sum to 1
  double ambient_c = 22.0;
  double dt = 0.01;          // integration step, s of device time

  /// The dissertation's models (eqs. 5.13 and 5.14) with the hot-side element calibrated so that
  /// full cooling (u = 255) ends slightly above ambient (the "always on" regime of sec. 5.1.4).
  static PlantParams dissertation();
  /// Throws std::invalid_argument / std::domain_error naming the offending field.
  void validate() const;
};

/// The plate: zone temperatures driven by the two PWM outputs.
class Plant {
 public:
  explicit Plant(const PlantParams& params = PlantParams::dissertation());

  /// Advances one step of params().dt to the next sample, where the outputs (PWM counts, clamped
  /// to +-255) take the given values (linear in between: the product-integration interpolant).
  void step(double u1, double u2);
  /// Device time of the current state, s.
  double time() const { return time_; }
  /// Zone temperatures, degC.
  Eigen::Vector2d zones_c() const;
  /// What each sensor spot is at (before the sensor's own filter and noise), degC.
  std::array<double, 4> spots_c() const;
  void reset();

  const PlantParams& params() const { return params_; }
  /// The linear pseudo state space (12 states: cooling, heating, hot side; 6 inputs:
  /// max(u,0), min(u,0), max(u,0)^2/255 for u1, u2; 2 outputs: zone rises over ambient).
  const LinearFodeModel& model() const { return *model_; }
  /// Steady-state rise of the zones for constant outputs, from the model's closed form
  /// (sum of element gains times their drive), degC.
  Eigen::Vector2d steady_state_rise(double u1, double u2) const;

 private:
  PlantParams params_;
  std::shared_ptr<LinearFodeModel> model_;
  FractionalStepper stepper_;
  Eigen::VectorXd input_, output_;
  double time_ = 0.0;
};

/// Drive vector of the plant model for outputs u1, u2 (see Plant::model()).
void plant_drive(double u1, double u2, Eigen::Ref<Eigen::VectorXd> v);

struct SensorParams {
  double quantum_c = 0.02;        // MLX90614 resolution, degC per raw count
  double noise_c = 0.03;          // white noise standard deviation before quantisation, degC
  double filter_tau_s = 0.2;      // the sensor's IIR low-pass time constant, s
  double latency_s = 0.05;        // age of the value a read returns, s
  double read_error_prob = 0.002; // probability that a read fails (bus timeout / PEC)
  double die_coupling = 0.05;     // ambient (die) reading = ambient + coupling (object - ambient)
  void validate() const;
};

/// Four MLX90614-like thermometers: first-order IIR filter per update (a = 1 - exp(-dt/tau)),
/// a read latency (delay line), additive Gaussian noise, 0.02 degC quantisation in the
/// device's raw unit (kelvin / 0.02), occasional read errors. Deterministic for a seed.
class SensorBank {
 public:
  SensorBank(const SensorParams& params, double dt, uint64_t seed);
  /// One update with the true spot temperatures and the ambient temperature (degC).
  void update(const std::array<double, 4>& spots_c, double ambient_c);
  /// A read of sensor k: false on a read error; raw values in 0.02 K units.
  bool read(int k, uint16_t* object_raw, uint16_t* ambient_raw);
  /// The filtered, delayed, noise-free object temperature sensor k would report, degC.
  double filtered_c(int k) const;
  /// Filter coefficient per update.
  double filter_coefficient() const { return a_; }
  /// Raw count (0.02 K units) of a temperature in degC quantised to quantum_c degC.
  static uint16_t to_raw(double celsius, double quantum_c = 0.02);
  const SensorParams& params() const { return params_; }

 private:
  SensorParams params_;
  double a_;
  std::size_t delay_;
  std::array<double, 4> state_{};
  std::array<double, 4> ambient_{};
  bool primed_ = false;
  // Delay line of filtered values, delay_ + 1 entries per sensor.
  Eigen::MatrixXd line_;
  Eigen::Index head_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

}  // namespace peltier
}  // namespace fracpp
