#pragma once
/// \file
/// Prediction models of the model predictive controller (control/mpc.hpp): every model it accepts
/// (FO pseudo state space or TfMatrix predicted exactly by the real-time stepper's bounded-memory
/// kernel compression, the Oustaloup realization of eq. 4.38, the switched cooling/heating model of
/// the Peltier platform, any discrete LTI state space) becomes one discrete-time linear state
///   xi(k+1) = A xi(k) + B v(k),   y(k) = C xi(k) + D v(k),   sampled at Ts,
/// with the inputs held over each sample and v = the input map of the controller's inputs u.

#include <Eigen/Core>
#include <string>

#include "fracpp/lti/fotf.hpp"
#include "fracpp/mimo/tf_matrix.hpp"
#include "fracpp/solvers/model.hpp"

namespace fracpp {
namespace control {

/// How the controller's inputs u (m channels) drive the model's inputs v.
enum class MpcInputMap {
  linear,      ///< v = u (B and D have m columns)
  /// v = [max(u, 0); min(u, 0)] (B and D have 2m columns): a model switched by the sign of each
  /// input, such as the Peltier platform's cooling (eq. 5.13, u > 0) and heating (eq. 5.14, u < 0)
  split_sign,
};

/// A discrete linear prediction model (see the file comment). Input delays are part of the state
/// (delay lines built by the model constructors), so A, B, C, D say everything.
struct MpcModel {
  Eigen::MatrixXd A, B, C, D;
  double Ts = 0.0;
  MpcInputMap input_map = MpcInputMap::linear;
  /// One line saying where the model came from (shown in reports and errors).
  std::string description;

  /// Controller inputs m (B.cols() for linear, B.cols() / 2 for split_sign).
  Eigen::Index n_inputs() const;
  Eigen::Index n_outputs() const { return C.rows(); }
  Eigen::Index n_states() const { return A.rows(); }
  /// Throws std::invalid_argument naming the field: non-square A, B/C/D sizes inconsistent with A
  /// and the input map, Ts <= 0 or not finite, non-finite entries.
  void validate() const;
};

/// Options of the exact FO predictor (mpc_model_from_fode, method kernel): the bounded-memory
/// FractionalStepper (solvers/stepper.hpp) stepping at dt = Ts / substeps.
struct MpcPredictorOptions {
  /// Relative tolerance of the kernel compression, in [1e-14, 1e-2] (StepperOptions::tol).
  double tol = 1e-8;
  /// Intervals with exact product-integration weights, in [1, 100000] (StepperOptions::window).
  Eigen::Index window = 8;
  /// The compression is accurate to `tol` for ages up to horizon_steps * dt (stepper steps of
  /// dt = Ts / substeps, as StepperOptions::horizon_steps; >= 10 window). An MPC's prediction
  /// needs Np samples, its state the memory of the run: 1e5 steps (1.4 h at Ts = 0.2 s with the
  /// default 4 substeps) keeps the memory of a closed-loop run within `tol` with 13 modes per
  /// state fewer than the stepper's default 1e8; older memory fades slowly instead of being kept.
  double horizon_steps = 1e5;
  /// Stepper steps per sample Ts, in [1, 1000]: the inputs are held over Ts, so each sample is the
  /// composition of `substeps` steps with the same input. The product integration spreads each
  /// switch of the held input over one step, an error first order in dt = Ts / substeps: for
  /// eq. 5.13's element -0.018 / (6.73 s^0.9 + 1) at Ts = 0.2 the step response is within 1.7 % of
  /// the gain of K (1 - E_0.9(-t^0.9 / T)) with 1 substep, 0.40 % with 4 (the default), 0.10 % with
  /// 16 (largest at the first sample; tests/py/test_control_mpc_model.py). The state dimension
  /// does not depend on it.
  int substeps = 4;
};

/// How mpc_model_from_tf_matrix realizes each element.
enum class MpcModelMethod {
  kernel,     ///< exact FO predictor: the element's pseudo state space stepped by the bounded stepper
  oustaloup,  ///< each s^alpha by Oustaloup on a band (eq. 4.38), the rational model discretized by exact ZOH
  integer,    ///< integer orders only (e.g. FOPDT baselines): the rational element by exact ZOH
};

/// Options of mpc_model_from_tf_matrix / mpc_model_switched.
struct MpcModelOptions {
  MpcModelMethod method = MpcModelMethod::kernel;
  MpcPredictorOptions predictor;  ///< method kernel
  /// Method oustaloup: the band and order of realize_element (lti/element_filter.hpp), which widens
  /// the band by 10 at each edge; omega_h = 0 selects 0.1 pi / Ts. order N: 2N + 1 pole/zero pairs.
  double omega_b = 1e-3;
  double omega_h = 0.0;
  int order = 5;
};

/// The exact FO predictor of a linear pseudo state space D^alpha x = A x + B u, y = C x + D u
/// (orders per state): one sample is `substeps` bounded-memory steps of FractionalStepper, whose
/// step is a linear map of (x, its window of f samples, its exponential modes) and the input
/// (StepperRecurrence, Jiang et al. 2017 sec. 3 for the modes), so
///   xi = [x; f_n .. f_(n-window); modes],   A = F^S,   B = sum_i F^(S-i) G,   C = [C 0],  D = D.
/// From xi = 0 the prediction equals a bounded FractionalStepper with the same options run from
/// rest on the held inputs sampled at the end of each step (the stepper's first sample, t = 0, is
/// the rest value 0, and u(k) is its input at steps kS+1 .. (k+1)S), to rounding; y(k) = C x(kTs) +
/// D u(k). n_states() = n (window + 2) + the modes (z, and y for orders above 1). Throws
/// std::invalid_argument naming the parameter (Ts, options).
MpcModel mpc_model_from_fode(const LinearFodeModel& model, double Ts, const MpcPredictorOptions& options = {});

/// A TfMatrix P (P_ij from input j to output i; each element with its own orders and delay; a
/// FotfSum element term by term) as one prediction model, realized element by element as
/// options.method says (one block per element: eqs. 5.15-5.16 give one pseudo state per
/// K / (T s^alpha + 1)). Delays L = (M + phi) Ts: a delay line of the inputs' past samples in the
/// state; the fractional part is exact for held inputs with oustaloup / integer (the delayed input
/// switches at phi Ts inside the sample, and the ZOH integral is split there) and, with kernel,
/// enters each stepper step as the mean of the delayed held input over that step (the stepper's own
/// piecewise-linear treatment of a jump then applies, as for an undelayed input). Throws
/// std::invalid_argument naming the element for an improper element, a non-integer order with
/// method integer, Ts <= 0. The state is one block per element term (A block diagonal there; eq.
/// 5.13 at Ts = 0.2 by kernel with the defaults: 4 blocks of 51, by Oustaloup N = 3: 4 of 7),
/// then one delay line per input, a structure a controller may exploit.
MpcModel mpc_model_from_tf_matrix(const mimo::TfMatrix& P, double Ts, const MpcModelOptions& options = {});
/// The SISO case of mpc_model_from_tf_matrix.
MpcModel mpc_model_from_fotf(const Fotf& G, double Ts, const MpcModelOptions& options = {});

/// The switched model of a process whose dynamics depend on the sign of each input (input map
/// split_sign): v = [max(u, 0); min(u, 0)], the first m columns driving `positive`, the last m
/// `negative`, outputs added. For the Peltier platform positive u is cooling (eq. 5.13) and
/// negative u heating (eq. 5.14), as peltier::Plant drives its plant. Both matrices n x m.
MpcModel mpc_model_switched(const mimo::TfMatrix& positive, const mimo::TfMatrix& negative, double Ts,
                            const MpcModelOptions& options = {});

/// A discrete LTI model x(k+1) = A x + B u, y = C x + D u sampled at Ts (integer-order baselines).
MpcModel mpc_model_from_state_space(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                    const Eigen::Ref<const Eigen::MatrixXd>& B,
                                    const Eigen::Ref<const Eigen::MatrixXd>& C,
                                    const Eigen::Ref<const Eigen::MatrixXd>& D, double Ts);
/// A continuous integer-order model x' = A x + B u, y = C x + D u discretized exactly for inputs
/// held over Ts (zero-order hold: Phi = e^(A Ts), Gamma = int_0^Ts e^(A s) ds B, by the block
/// exponential of [[A, B], [0, 0]] Ts, Van Loan 1978).
MpcModel mpc_model_from_continuous_state_space(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                               const Eigen::Ref<const Eigen::MatrixXd>& B,
                                               const Eigen::Ref<const Eigen::MatrixXd>& C,
                                               const Eigen::Ref<const Eigen::MatrixXd>& D, double Ts);

/// Outputs of `model` (n_outputs x N) for the controller inputs u (n_inputs x N, the input map
/// applied) from the state x0 (empty: rest): y(k) = C xi(k) + D v(k), xi(k+1) = A xi(k) + B v(k).
Eigen::MatrixXd simulate_mpc_model(const MpcModel& model, const Eigen::Ref<const Eigen::MatrixXd>& u,
                                   const Eigen::Ref<const Eigen::VectorXd>& x0 = Eigen::VectorXd());

}  // namespace control
}  // namespace fracpp
