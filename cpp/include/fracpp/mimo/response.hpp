#pragma once
/// \file
/// Time responses and the pseudo state space of a TfMatrix: the row-major entry points of
/// lti/timeresp.hpp and lti/realization.hpp called on the matrix's elements.

#include <Eigen/Dense>

#include "fracpp/lti/realization.hpp"
#include "fracpp/lti/timeresp.hpp"
#include "fracpp/mimo/tf_matrix.hpp"

namespace fracpp::mimo {

/// Step responses of every element, trace i * ninputs + j for output i and input j.
TimeResponse step_response(const TfMatrix& P, const Eigen::Ref<const Eigen::VectorXd>& t,
                           const ResponseOptions& options = {});
/// Impulse responses of every element (traces as step_response).
TimeResponse impulse_response(const TfMatrix& P, const Eigen::Ref<const Eigen::VectorXd>& t,
                              const ResponseOptions& options = {});
/// Response of the outputs to `inputs` (ninputs x t.size(), linearly interpolated), one trace
/// per output.
TimeResponse forced_response(const TfMatrix& P, const Eigen::Ref<const Eigen::VectorXd>& t,
                             const Eigen::Ref<const Eigen::MatrixXd>& inputs, const ResponseOptions& options = {});

/// The commensurate realization (controllable canonical, one block per element on a common base
/// order) of a delay-free matrix of Fotf elements. Throws std::invalid_argument naming the
/// element that is a FotfSum, delayed, improper or not commensurate.
CommensurateRealization to_state_space(const TfMatrix& P, int max_denominator = 1000, double tolerance = 1e-9);

}  // namespace fracpp::mimo
