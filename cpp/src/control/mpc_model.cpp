#include "fracpp/control/mpc_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace fracpp {
namespace control {

Eigen::Index MpcModel::n_inputs() const {
  return input_map == MpcInputMap::split_sign ? B.cols() / 2 : B.cols();
}

void MpcModel::validate() const {
  if (!(std::isfinite(Ts) && Ts > 0.0)) throw std::invalid_argument("MpcModel: Ts must be positive and finite");
  if (A.rows() != A.cols()) throw std::invalid_argument("MpcModel: A must be square");
  if (B.rows() != A.rows()) throw std::invalid_argument("MpcModel: B must have as many rows as A");
  if (C.cols() != A.rows()) throw std::invalid_argument("MpcModel: C must have as many columns as A");
  if (D.rows() != C.rows() || D.cols() != B.cols())
    throw std::invalid_argument("MpcModel: D must be n_outputs x (columns of B)");
  if (B.cols() == 0 || C.rows() == 0) throw std::invalid_argument("MpcModel: the model needs inputs and outputs");
  if (input_map == MpcInputMap::split_sign && B.cols() % 2 != 0)
    throw std::invalid_argument("MpcModel: a split_sign model needs 2m input columns (max(u,0) then min(u,0))");
  if (!A.allFinite() || !B.allFinite() || !C.allFinite() || !D.allFinite())
    throw std::invalid_argument("MpcModel: A, B, C, D must be finite");
}

}  // namespace control
}  // namespace fracpp
