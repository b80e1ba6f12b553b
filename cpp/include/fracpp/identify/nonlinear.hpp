#pragma once
/// \file
/// Identification of nonlinear processes (dissertation section 3.4): input design (stair,
/// PRBS, the three input types of figure 3.13), steady-state levels of stair experiments, the
/// relative, absolute and potential nonlinear gains (eqs. 3.79-3.83) as interpolating look-up
/// tables, fractional-order Hammerstein models (a static nonlinearity in front of an FO linear
/// model, section 3.4.1 / figure 3.11), and the chuck-heater reference process (eqs. 5.9-5.10).

#include <memory>
#include <string>

#include <Eigen/Core>

#include "fracpp/identify/fit.hpp"
#include "fracpp/solvers/stepper.hpp"

namespace fracpp::identify {

/// Stair input (figure 3.14): u_low, u_low + du, ..., u_high (n_steps steps of
/// du = (u_high - u_low) / n_steps, so n_steps + 1 levels), each held for `hold` samples.
/// Throws std::invalid_argument unless n_steps >= 1, hold >= 1, u_low != u_high (finite).
Eigen::VectorXd stair_input(double u_low, double u_high, int n_steps, int hold);

/// The three input types of figure 3.13, one per gain (levels u_i = u_low + i du, i = 0..n):
/// - "relative" (K_r, eq. 3.79): the stair u_0, u_1, ..., u_n;
/// - "absolute" (K_a, eq. 3.81): from u_low to each u_i and back, u_0, u_1, u_0, u_2, u_0, ...;
/// - "potential" (K_p, eq. 3.82): from each u_i to u_high (the saturated input) and back,
///   u_0, u_n, u_1, u_n, ..., u_{n-1}, u_n.
/// Every level is held for `hold` samples. Throws std::invalid_argument for an unknown kind.
Eigen::VectorXd gain_input(const std::string& kind, double u_low, double u_high, int n_steps, int hold);

/// Maximal-length pseudo-random binary sequence of period 2^n_bits - 1 from a Fibonacci LFSR
/// with a primitive feedback polynomial (n_bits in [2, 24]), values +-1 (sequence starts from
/// the all-ones register), each bit held `hold` samples, `periods` periods. Properties: per
/// period 2^(n-1) ones and 2^(n-1) - 1 minus ones; circular autocorrelation 1 at lag 0 and
/// -1/(2^n - 1) at every other lag. Throws std::invalid_argument for bad arguments.
Eigen::VectorXd prbs(int n_bits, int periods = 1, int hold = 1);

/// Steady-state levels of a piecewise-constant input record: for every run of equal input
/// samples, the input level and the mean output over the last `tail_fraction` of the run, and
/// the drift of the output over that tail (|linear-fit slope| x tail duration in samples).
struct StairLevels {
  Eigen::VectorXd u, y, drift;
  Eigen::VectorXi start, length;  ///< first sample and length of every run
};
/// Throws std::invalid_argument unless u and y have equal size >= 2 and are finite, and
/// tail_fraction is in (0, 1].
StairLevels stair_levels(const Eigen::Ref<const Eigen::VectorXd>& u, const Eigen::Ref<const Eigen::VectorXd>& y,
                         double tail_fraction = 0.2);

/// The nonlinear gains of a static input/output map sampled at increasing inputs u_1 < ... <
/// u_{N+1} with steady outputs T_1..T_{N+1} (u_l = u_1, u_h = u_{N+1}, T_l = T_1, T_h = T_{N+1}):
/// - relative K_r(T_i) = (T_{i+1} - T_i) / (u_{i+1} - u_i), i = 1..N (eq. 3.79);
/// - absolute K_a(u_i) = (T_i - T_l) / (u_i - u_l), i = 2..N+1 (eq. 3.81);
/// - potential K_p(T_i) = (T_h - T_i) / (u_h - u_i), i = 1..N (eq. 3.82).
/// The tables are completed at the ends by eq. 3.83: K_a(u_l) = K_r(T_l), K_p(T_h) = K_r at u_h
/// (the last segment), and K_a(u_h) = K_p(T_l) holds by construction. Every table has N + 1
/// entries aligned with u and y; the look-ups interpolate linearly (clamped at the ends).
class NonlinearGains {
 public:
  /// Throws std::invalid_argument unless u has >= 2 strictly increasing finite entries and y
  /// has the same size (finite).
  NonlinearGains(Eigen::VectorXd u, Eigen::VectorXd y);

  const Eigen::VectorXd& u() const { return u_; }
  const Eigen::VectorXd& y() const { return y_; }
  const Eigen::VectorXd& relative() const { return kr_; }
  const Eigen::VectorXd& absolute() const { return ka_; }
  const Eigen::VectorXd& potential() const { return kp_; }

  /// K_r at an output level (table over y; needs y monotone, else throws std::domain_error).
  double relative_at_output(double y) const;
  /// K_r at an input level (table over u).
  double relative_at_input(double u) const;
  /// K_a at an input level.
  double absolute_at_input(double u) const;
  /// K_p at an output level (needs y monotone).
  double potential_at_output(double y) const;
  /// K_p at an input level.
  double potential_at_input(double u) const;
  /// The static map from K_a: T_l + K_a(u) (u - u_l), i.e. the piecewise-linear interpolant of
  /// (u_i, T_i), clamped outside [u_l, u_h].
  double static_output(double u) const;
  Eigen::VectorXd static_output(const Eigen::Ref<const Eigen::VectorXd>& u) const;

 private:
  double on_output(const Eigen::VectorXd& table, double y) const;
  Eigen::VectorXd u_, y_, kr_, ka_, kp_;
  bool y_increasing_ = false, y_decreasing_ = false;
};

/// Fractional-order Hammerstein model: y = y_ss(u0) + G[y_ss(u) - y_ss(u0)] with the static
/// map y_ss (piecewise linear through (u_nodes, y_nodes), clamped outside; its K_a table is
/// NonlinearGains(u_nodes, y_nodes).absolute()) and the unit-gain linear part
/// G(s) = e^{-L s} / (T s^alpha + 1); u0 = u[0] is the initial steady input.
struct HammersteinModel {
  Eigen::VectorXd u_nodes, y_nodes;
  double T = 1.0, alpha = 1.0, L = 0.0;
  /// Response on the grid n dt to the held input u (size >= 1). Throws std::invalid_argument.
  Eigen::VectorXd simulate(const Eigen::Ref<const Eigen::VectorXd>& u, double dt) const;
  NonlinearGains gains() const { return NonlinearGains(u_nodes, y_nodes); }
  double static_output(double u) const;
};

/// Options of fit_hammerstein().
struct HammersteinOptions {
  /// Nodes of the static map (increasing); empty: the distinct input levels when there are at
  /// most 40 of them, otherwise 11 equally spaced nodes over [min u, max u].
  Eigen::VectorXd u_nodes;
  Eigen::VectorXd alpha_grid;     ///< scanned orders; empty: 0.1, 0.2, ..., 1.9
  double T_min = 0.0, T_max = 0.0;  ///< bounds of T (0: from the record length)
  double L_max = -1.0;            ///< bound of L (< 0: a quarter of the record)
  int max_evaluations = 300;      ///< per local optimisation
};

/// Result of fit_hammerstein().
struct HammersteinFit {
  bool success = false;
  std::string message;
  HammersteinModel model;
  double sse = 0.0, aic = 0.0;
  int nfev = 0;
  double time = 0.0;
  Eigen::VectorXd fitted;
};

/// Fits a Hammerstein model to (t, u, y) (t uniform, input held between samples, process at rest
/// at u[0] before t[0]): the node outputs y_nodes enter linearly and are solved by least squares
/// for every (T, alpha, L), which are found by an order scan with a local search (LN_BOBYQA) at
/// each order and a final joint polish. Throws std::invalid_argument on bad arguments.
HammersteinFit fit_hammerstein(const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& u,
                               const Eigen::Ref<const Eigen::VectorXd>& y, const HammersteinOptions& options = {});

/// The dissertation's chuck-heater process (eqs. 5.9-5.10):
///   D^0.5 x = -x / 21 + phi((-0.016 u + 3.6) u) / 21,  y = x - 10,
/// phi the saturation protection. The text does not give phi's limits; fracpp clips the heating
/// power to [power_min, power_max] = [0, 200] by default, which is the range of the quadratic over
/// the input range u in [0, 100] % where it is increasing (its maximum 202.5 is at u = 112.5).
/// A sample source in the sense of the identification experiments: step(u) holds u for one
/// period dt and returns y at its end. Simulated by FractionalStepper (product-integration
/// trapezoidal rule, bounded memory) with 10 sub-steps per period, so a change of the held input
/// becomes a ramp over dt / 10; starts at the steady state of the input u0.
class ChuckHeater {
 public:
  /// Throws std::invalid_argument for dt <= 0, non-finite arguments or power_min >= power_max.
  explicit ChuckHeater(double dt = 1.0, double u0 = 0.0, double power_min = 0.0, double power_max = 200.0);
  double step(double u);
  /// Outputs after each of the inputs (one step per sample).
  Eigen::VectorXd run(const Eigen::Ref<const Eigen::VectorXd>& u);
  /// Back to the steady state of u0 at time 0.
  void reset(double u0 = 0.0);
  double dt() const { return dt_; }
  double time() const { return time_; }
  double output() const { return y_; }
  /// phi((-0.016 u + 3.6) u) / 1, the heating power after the saturation.
  double power(double u) const;
  /// Steady-state output power(u) - 10 (the true static map).
  double static_output(double u) const { return power(u) - 10.0; }

 private:
  static constexpr int kSubsteps = 10;
  double dt_, pmin_, pmax_, time_ = 0.0, y_ = 0.0;
  std::unique_ptr<FractionalStepper> stepper_;
  Eigen::VectorXd w_ = Eigen::VectorXd::Zero(1), yb_ = Eigen::VectorXd::Zero(1);
};

}  // namespace fracpp::identify
