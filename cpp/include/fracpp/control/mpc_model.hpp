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

}  // namespace control
}  // namespace fracpp
