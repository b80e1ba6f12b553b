#pragma once
/// \file
/// Time responses of fractional-order systems: step, impulse and forced responses of a SISO
/// element (Fotf or FotfSum, lti/siso.hpp), of an n x m matrix of them (row-major elements:
/// element (i, j) at i * ninputs + j, from input j to output i) and of a commensurate pseudo
/// state space, with one result type.
///
/// Methods (ResponseMethod):
/// - nilt (and automatic): the numerical inverse Laplace transform of G(s) / s^k on the
///   Weideman-Trefethen hyperbola with the first-sheet poles subtracted (lti/laplace.hpp; about
///   1e-12 on the dissertation's table 2.4 problems), grid-free: each sample is computed on its
///   own, so a delay L shifts the delay-free response exactly, y(t) = y0(t - L) for t >= L and 0
///   before; at t = L (and t = 0) the value is the limit from the right (initial value theorem).
///   A FotfSum is inverted term by term (each term has its own delay and known poles).
/// - dehoog: de Hoog, Knight & Stokes (1982), the general-purpose reference.
/// - solver: FractionalStepper (solvers/stepper.hpp) on the controllable canonical pseudo state
///   space of lti/realization.hpp (commensurate, delay-free elements, uniform grid).
/// - rational: Oustaloup + CVODE (solvers/rational.hpp) on the same pseudo state space.
///
/// Forced responses with nilt/dehoog treat the input as piecewise linear between the samples
/// (python-control's convention): u = u0 H(t) + sum_k dm_k (t - t_k)_+ with dm_k the slope
/// changes, so y = u0 S(t) + sum_k dm_k R(t - t_k), S and R the step and ramp responses
/// (inverse transforms of G/s and G/s^2); on the uniform grid the sum is a causal convolution,
/// done by FFT (calculus/convolution.hpp). Exact for piecewise-linear inputs up to the
/// inversion error.
///
/// Invalid arguments throw std::invalid_argument / std::domain_error naming the parameter;
/// numerical outcomes (an error estimate above tol, a CVODE failure, a diverging stepper) are
/// reported by TimeResponse::success and message.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fracpp/lti/siso.hpp"
#include "fracpp/solvers/model.hpp"

namespace fracpp {

/// How a response is computed (see the file comment); automatic is nilt.
enum class ResponseMethod { automatic, nilt, dehoog, solver, rational };

/// "auto", "nilt", "dehoog", "solver", "rational"; throws std::invalid_argument naming the
/// allowed values otherwise.
ResponseMethod parse_response_method(const std::string& name);
/// The name parse_response_method() accepts ("auto" for automatic).
std::string to_string(ResponseMethod method);

/// Options of the responses; zero nodes means the inversion's default (16 nilt, 24 dehoog).
struct ResponseOptions {
  ResponseMethod method = ResponseMethod::automatic;
  int nodes = 0;
  double tol = 1e-8;  ///< success when each inversion's error estimate is <= tol * max(1, max |y|)
};

/// Which response a TimeResponse holds (it decides the layout of outputs).
enum class ResponseKind { step, impulse, forced };

/// One result type for every response (python-control's TimeResponseData without the inputs,
/// which the caller has).
struct TimeResponse {
  ResponseKind kind = ResponseKind::step;
  int noutputs = 1;
  int ninputs = 1;
  Eigen::VectorXd time;
  /// One row per trace, one column per time. Step and impulse: noutputs * ninputs traces,
  /// trace i * ninputs + j the response of output i to input j. Forced: noutputs traces.
  Eigen::MatrixXd outputs;
  /// Per-sample error estimate, shaped like outputs; empty (0 x 0) where the method has none
  /// (solver, rational).
  Eigen::MatrixXd error_estimate;
  /// States (pseudo state space responses only; otherwise empty): step, nstates * ninputs rows
  /// (row j * nstates + k: state k for a step on input j); forced, nstates rows.
  Eigen::MatrixXd states;
  bool success = true;
  std::string message;
  std::string method;  ///< the method used: "nilt", "dehoog", "solver", "rational" or "exact"
};

/// 1001 points from 0 to final_time (what a scalar time argument means); throws
/// std::invalid_argument unless final_time is finite and > 0.
Eigen::VectorXd default_times(double final_time);
/// Throws std::invalid_argument for empty, non-finite or negative times (naming the element).
void validate_times(const Eigen::Ref<const Eigen::VectorXd>& t);

/// Step response (inverse transform of G(s)/s) at times t >= 0, any order. Throws
/// std::invalid_argument for bad times and when G(s)/s does not vanish at infinity (numerator
/// order >= denominator order + 1: a distribution at t = 0 that samples cannot represent).
TimeResponse step_response(const Siso& sys, const Eigen::Ref<const Eigen::VectorXd>& t,
                           const ResponseOptions& options = {});
/// Every element's step response (noutputs * ninputs traces).
TimeResponse step_response(const std::vector<Siso>& elements, int noutputs, int ninputs,
                           const Eigen::Ref<const Eigen::VectorXd>& t, const ResponseOptions& options = {});

/// Impulse response (inverse transform of G(s)); at t = 0 (t = L) lim s G(s): 0 for relative
/// order above 1, b/a at 1, inf below. A biproper G gives the regular part for t > 0 (its
/// D delta(t) is left out, as python-control does); an improper G throws. Methods nilt, dehoog
/// and automatic only (solver and rational throw std::invalid_argument).
TimeResponse impulse_response(const Siso& sys, const Eigen::Ref<const Eigen::VectorXd>& t,
                              const ResponseOptions& options = {});
TimeResponse impulse_response(const std::vector<Siso>& elements, int noutputs, int ninputs,
                              const Eigen::Ref<const Eigen::VectorXd>& t, const ResponseOptions& options = {});

/// Response from rest to the input samples u (one per time) on a uniform, strictly increasing
/// grid; t(0) is when the input starts. See the file comment for the method.
TimeResponse forced_response(const Siso& sys, const Eigen::Ref<const Eigen::VectorXd>& t,
                             const Eigen::Ref<const Eigen::VectorXd>& u, const ResponseOptions& options = {});
/// u is ninputs x t.size(); output i is the sum over j of element (i, j) driven by input j.
TimeResponse forced_response(const std::vector<Siso>& elements, int noutputs, int ninputs,
                             const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::MatrixXd>& u,
                             const ResponseOptions& options = {});

/// Unit-step response of a commensurate pseudo state space from rest, one step per input, exact
/// through the matrix Mittag-Leffler function (linear_fode_exact, solvers/linear.hpp; Garrappa &
/// Popolizio 2018), the steps applied at t(0) (time measured from it). t finite and increasing
/// (linear_fode_exact throws otherwise); method "exact"; states filled.
TimeResponse step_response(const LinearFodeModel& sys, const Eigen::Ref<const Eigen::VectorXd>& t);

}  // namespace fracpp
