#pragma once
/// \file
/// The plasma impedance-matching case of dissertation sec. 5.7 as a simulation model: a 13.56 MHz
/// RF source with a 50 Ohm inner resistance at 1000 W forward power, an "L" matching network (a
/// shunt motor-driven capacitor C across the source, a series L = 528 nH toward the plasma,
/// fig. 5.45), a capacitively coupled plasma whose LRC impedance (eq. 5.22) drifts with the
/// recipe (fig. 5.46), the load power (eq. 5.23), the reflection coefficient (eq. 5.26) and the
/// capacitor's actuator (eq. 5.28). Capacitances in the public API are in pF.

#include <complex>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fracpp/control/esc.hpp"

namespace fracpp::control {

/// Reactor recipe: temperature (deg C), pressure (mTorr), gas flow (sccm).
struct PlasmaRecipe {
  double temperature = 110.0;
  double pressure = 300.0;
  double gas_flow = 45.0;
};

/// LRC plasma model in the spirit of eqs. 5.20-5.22, Y_p = j w C0 + 1 / (j w L_p + R_p), with
/// C0 = eps0 A / d the vacuum capacitance, L_p = 1 / (w_pe^2 C0) the plasma inductance and
/// R_p = nu_m L_p the plasma resistance. At the nominal recipe the branch L_p, R_p is solved from
/// the nominal impedance and C0 (5 - 30j Ohm and 500 pF give L_p = 900 nH, R_p = 40.8 Ohm,
/// nu_m = 4.5e7 1/s). The recipe enters through the physics of eq. 5.21 (our choice, documented):
/// the electron density n_e (w_pe^2 ~ n_e, so L_p ~ 1/n_e) grows as
/// (T / T0)^temperature_exponent (T in kelvin) and (G / G0)^flow_exponent; the collision frequency
/// nu_m grows with the pressure as (P / P0)^pressure_exponent.
struct PlasmaModel {
  double frequency = 13.56e6;                               ///< RF frequency (Hz), > 0
  std::complex<double> nominal_impedance{5.0, -30.0};       ///< Z_p0 (Ohm), Re > 0
  PlasmaRecipe nominal{};                                   ///< recipe of Z_p0
  double vacuum_capacitance = 500e-12;                      ///< C0 (F): must exceed Im(1/Z_p0) / w
  double temperature_exponent = 2.0;
  double flow_exponent = 1.0;
  double pressure_exponent = 1.0;
};

/// Z_p of the model at a recipe (temperature > -273.15, pressure > 0, gas_flow > 0). Throws
/// std::invalid_argument naming the parameter if C0 is too small for an inductive branch.
std::complex<double> plasma_impedance(const PlasmaModel& model, const PlasmaRecipe& recipe);

/// The source and the "L" network (fig. 5.45).
struct MatchingNetwork {
  double frequency = 13.56e6;       ///< Hz, > 0
  double source_resistance = 50.0;  ///< R_s (Ohm), > 0
  double forward_power = 1000.0;    ///< P_f = V_s^2 / (8 R_s) (W), > 0 (eq. 5.25)
  double inductance = 528e-9;       ///< series L (H), > 0
};

/// Impedance the source sees: (Z_p + j w L) in parallel with 1 / (j w C). The text's C = 778.5 pF
/// comes from a Smith chart; with these circuit laws the match of Z_p0 = 5 - 30j is at 705 pF.
std::complex<double> input_impedance(const MatchingNetwork& network, double capacitance_pf,
                                     std::complex<double> plasma);
/// Load power, eq. 5.23: P_l = |V_s|^2 Re(Z_in) / (2 |R_s + Z_in|^2) (the network is lossless).
double load_power(const MatchingNetwork& network, double capacitance_pf, std::complex<double> plasma);
/// Reflection coefficient, eq. 5.26: (Z_in - R_s) / (Z_in + R_s); P_r = |Gamma|^2 P_f.
std::complex<double> reflection_coefficient(const MatchingNetwork& network, double capacitance_pf,
                                            std::complex<double> plasma);

/// The capacitance of maximum load power in [c_min, c_max] (pF) and that power.
struct MatchingOptimum {
  double capacitance = 0.0;
  double power = 0.0;
};
/// Dense search on a 1 pF grid of [c_min, c_max], refined by golden section in the best bracket.
MatchingOptimum optimal_capacitance(const MatchingNetwork& network, std::complex<double> plasma, double c_min,
                                    double c_max);

/// Recipe drift of fig. 5.46: a periodic fluctuation of the temperature, a step of the pressure and
/// white noise on the gas flow (redrawn every noise_interval, held in between).
struct RecipeDrift {
  double temperature_amplitude = 10.0;  ///< deg C
  double temperature_period = 20.0;     ///< s, > 0
  double pressure_step = 30.0;          ///< mTorr
  double pressure_step_time = 15.0;     ///< s
  double gas_flow_noise = 0.5;          ///< standard deviation (sccm), >= 0
  double noise_interval = 0.1;          ///< s, > 0
};

/// Options of PlasmaMatchingCase.
struct PlasmaCaseOptions {
  PlasmaModel plasma{};
  MatchingNetwork network{};
  RecipeDrift drift{};
  double dt = 0.01;              ///< process sample time (s), > 0; actuator_dt must be a multiple
  /// Actuator of eq. 5.28 in powers of z^-1: G(z) = 0.04 (z + 0.72) / (z - 0.74)^2. The text prints
  /// the denominator as (z - 0.74)^-2; we use the stable reading (z - 0.74)^2 (DC gain 1.018).
  Eigen::VectorXd actuator_num = (Eigen::VectorXd(3) << 0.0, 0.04, 0.0288).finished();
  Eigen::VectorXd actuator_den = (Eigen::VectorXd(3) << 1.0, -1.48, 0.5476).finished();
  double actuator_dt = 0.1;      ///< f_PWM = 10 Hz
  double c_initial = 400.0;      ///< pF: capacitance at rest at t = 0
  double c_min = 100.0;          ///< pF: the capacitor's range (and the optimum search range)
  double c_max = 2000.0;
  std::uint64_t seed = 0;        ///< seed of the gas-flow noise
};

/// The case as a process: step(C command) -> load power, at sample time dt. The actuator acts on
/// deviations from c_initial, C = c_initial + G(z) [command - c_initial], sampled (zero-order
/// hold) every actuator_dt, C held in between and clamped to [c_min, c_max].
class PlasmaMatchingCase {
 public:
  /// Throws std::invalid_argument naming the parameter: non-positive times, actuator_dt not a
  /// multiple of dt, an actuator with a pole on or outside the unit circle ("actuator_den"), a
  /// capacitance range that does not hold c_initial, drift options out of range.
  explicit PlasmaMatchingCase(const PlasmaCaseOptions& options);
  /// Back to t = 0, C = c_initial, the noise re-seeded.
  void reset();
  /// Applies the command (pF) at t_n and returns the load power P_l(t_n) (W); t advances by dt.
  double step(double command);
  double dt() const { return options_.dt; }
  double time() const { return static_cast<double>(n_) * options_.dt; }  ///< t of the next step
  double capacitance() const { return c_; }      ///< C at the last step (pF)
  const PlasmaRecipe& recipe() const { return recipe_; }  ///< recipe at the last step
  std::complex<double> impedance() const { return zp_; }  ///< Z_p at the last step
  /// The recipe at time t with the gas-flow noise value `noise` (sccm).
  PlasmaRecipe recipe_at(double t, double noise) const;
  const PlasmaCaseOptions& options() const { return options_; }

 private:
  PlasmaCaseOptions options_;
  Eigen::Index ratio_ = 10, noise_ratio_ = 10;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::vector<double> u_hist_, y_hist_;
  double noise_ = 0.0, c_ = 0.0;
  PlasmaRecipe recipe_{};
  std::complex<double> zp_{};
  Eigen::Index n_ = 0;
};

/// A closed loop of the plasma case and an ESC block, sample by sample (y_n = P_l(t_n) from the
/// command u_n, u_{n+1} = esc.update(y_n)), with the moving optimum of each sample.
struct PlasmaEscResult {
  Eigen::VectorXd time;
  Eigen::VectorXd command;              ///< ESC output (pF)
  Eigen::VectorXd capacitance;          ///< actuator output C (pF)
  Eigen::VectorXd load_power;           ///< W
  Eigen::VectorXd reflected_power;      ///< |Gamma|^2 P_f (W)
  Eigen::VectorXd reflection;           ///< |Gamma|
  Eigen::VectorXd optimum_power;        ///< max over C of P_l at the recipe of the sample (W)
  Eigen::VectorXd optimum_capacitance;  ///< its C (pF)
  Eigen::VectorXd temperature, pressure, gas_flow;  ///< the recipe (fig. 5.46)
  bool success = true;
  std::string message;
};

/// Runs the case (reset, then `duration` s) under `esc` (reset first; its dt must equal the
/// case's, its initial output is the first command). Throws std::invalid_argument for a dt
/// mismatch or duration <= 0.
PlasmaEscResult run_plasma_esc(const PlasmaCaseOptions& options, SlidingModeEsc& esc, double duration);
PlasmaEscResult run_plasma_esc(const PlasmaCaseOptions& options, SinusoidalEsc& esc, double duration);

/// Load power (W) over a capacitance grid (pF) for each recipe (fig. 5.47): rows are recipes.
Eigen::MatrixXd plasma_power_sweep(const PlasmaModel& plasma, const MatchingNetwork& network,
                                   const std::vector<PlasmaRecipe>& recipes,
                                   const Eigen::Ref<const Eigen::VectorXd>& capacitance_pf);

}  // namespace fracpp::control
