#pragma once
/// \file
/// Closed-loop analysis of fractional-order loops with delay (issue 12; dissertation sec. 4.5):
/// unity negative feedback of a plant G (a Fotf with delay or a FotfSum) and a controller C (an
/// FO-PID of any form, also the power forms that are not transfer functions, or any Siso).
/// With a delay the closed loop T = L / (1 + L), L = C G, has a quasi-polynomial denominator and
/// is no Fotf, so everything here is computed from pointwise evaluation: the sensitivities,
/// their peaks, the margins, the Nyquist count of the closed-loop poles in Re s > 0 (argument
/// principle on 1 + L(s)) and the time responses (inversions on a vertical line, de Hoog's and a
/// plain Fourier series, which, unlike the Talbot contour, tolerate e^{-Ls}).

#include <complex>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Dense>

#include "fracpp/control/fopid.hpp"
#include "fracpp/lti/analysis.hpp"
#include "fracpp/lti/siso.hpp"
#include "fracpp/mimo/tf_matrix.hpp"

namespace fracpp::control {

/// The closed-loop transfer functions of unity negative feedback u = C (r - y), y = G (u + d).
enum class LoopTransfer {
  L,   ///< loop gain C G
  S,   ///< sensitivity 1 / (1 + L): reference to error
  T,   ///< complementary sensitivity L / (1 + L): reference to output
  CS,  ///< C / (1 + L): reference to controller output
  GS,  ///< G / (1 + L): load disturbance at the plant input to output
};
/// "L", "S", "T", "CS", "GS"; throws std::invalid_argument naming the allowed values.
LoopTransfer parse_loop_transfer(const std::string& name);
std::string to_string(LoopTransfer which);

/// Which step a closed-loop response is to.
enum class LoopSignal {
  reference,    ///< unit set-point step r
  disturbance,  ///< unit load-disturbance step d at the plant input
};
/// "reference", "disturbance"; throws std::invalid_argument otherwise.
LoopSignal parse_loop_signal(const std::string& name);
std::string to_string(LoopSignal signal);

/// A peak of |S(j omega)| or |T(j omega)| over omega >= 0.
struct PeakGain {
  double value = 0.0;  ///< the maximum (the supremum when it is approached as omega -> inf)
  double omega = 0.0;  ///< where it is attained (inf for a supremum at infinity)
};

/// The largest value of f(ln omega) over [omega_min, omega_max]: the scan of
/// FeedbackLoop::peak_sensitivity() (points_per_decade log-spaced samples, golden-section search
/// around the largest to 1e-12 relative in ln omega). Throws std::invalid_argument for a bad range.
PeakGain log_scan_peak(const std::function<double(double)>& f, double omega_min, double omega_max,
                       int points_per_decade);

/// The continuous change of arg f(omega) from omega_min to omega_max along a log grid of
/// points_per_decade samples, sub-stepped wherever one step would turn by more than pi/8 (the
/// winding rule of FeedbackLoop::stability()); min_abs (if given) receives min |f| seen.
/// Throws std::invalid_argument for a bad range.
double log_scan_arg_change(const std::function<std::complex<double>(double)>& f, double omega_min,
                           double omega_max, int points_per_decade, double* min_abs = nullptr);

/// Nyquist count of the closed-loop poles in Re s > 0 (argument principle on 1 + L(s)).
struct LoopStability {
  bool success = false;           ///< the count is decided (see message otherwise)
  bool stable = false;            ///< success and no closed-loop pole in Re s >= 0
  int closed_loop_rhp_poles = 0;  ///< Z = N + P
  int open_loop_rhp_poles = 0;    ///< P: first-sheet poles of C and G in Re s > 0
  int encirclements = 0;          ///< N: clockwise encirclements of -1 by L along the contour
  double error = 0.0;             ///< distance of the computed (real) count from the integer Z
  double min_return_difference = 0.0;  ///< min |1 + L| on the contour
  double omega_min = 0.0;         ///< radius of the indentation around s = 0
  double omega_max = 0.0;         ///< radius of the large arc
  std::string message;
};

/// A closed-loop step response: output y and controller output u (C's output, before the load
/// disturbance is added) at the times given.
struct LoopResponse {
  LoopSignal signal = LoopSignal::reference;
  Eigen::VectorXd time;
  Eigen::VectorXd output;          ///< y(t)
  Eigen::VectorXd control;         ///< u(t)
  Eigen::VectorXd output_error;    ///< de Hoog error estimate of y, per sample
  Eigen::VectorXd control_error;   ///< of u
  bool success = false;
  std::string message;
};

/// Step-response characteristics. rise_time, settling_time, overshoot, undershoot, peak,
/// peak_time, steady_state_value follow python-control's step_info (values read at the samples;
/// overshoot and undershoot in percent of the steady state); the integrals are of the error
/// e = y_final - y (trapezoidal rule on the samples): IAE = int |e|, ISE = int e^2,
/// ITAE = int t |e|, ITSE = int t e^2. peak_control is max |u|.
struct StepMetrics {
  double rise_time = 0.0;
  double settling_time = 0.0;
  double settling_min = 0.0;
  double settling_max = 0.0;
  double overshoot = 0.0;
  double undershoot = 0.0;
  double peak = 0.0;
  double peak_time = 0.0;
  double steady_state_value = 0.0;
  double iae = 0.0;
  double ise = 0.0;
  double itae = 0.0;
  double itse = 0.0;
  double peak_control = 0.0;
};
/// Metrics of samples y (and u, may be empty) at increasing times t against the final value
/// `final_value` (python-control: settling band `settling_threshold`, rise between the fractions
/// rise_low and rise_high). Throws std::invalid_argument for mismatched sizes, non-increasing
/// times, a non-finite final value or bad thresholds.
StepMetrics step_metrics(const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& y,
                         const Eigen::Ref<const Eigen::VectorXd>& u, double final_value,
                         double settling_threshold = 0.02, double rise_low = 0.1, double rise_high = 0.9);

/// Unity negative feedback of a plant and a controller, analysed exactly by evaluation.
class FeedbackLoop {
 public:
  using Controller = std::variant<FoPid, Siso>;
  /// Throws std::invalid_argument for a zero plant or controller.
  FeedbackLoop(Siso plant, Controller controller);

  const Siso& plant() const { return plant_; }
  const Controller& controller() const { return controller_; }
  /// Dead time of L (the delays of C and G added).
  double delay() const { return delay_; }
  /// Relative order of L: |L(j omega)| falls as omega^-r (r < 0: improper loop).
  double relative_order() const { return relative_order_; }

  /// The limit of the transfer at s -> 0+ (from the DC gains of C and G, +-inf included: integral
  /// action gives T(0) = 1 and S(0) = 0 exactly).
  double dc_gain(LoopTransfer which) const;

  std::complex<double> evaluate(LoopTransfer which, std::complex<double> s) const;
  Eigen::VectorXcd evaluate(LoopTransfer which, const Eigen::Ref<const Eigen::VectorXcd>& s) const;
  /// Magnitude and continuous phase (rad) at increasing omega >= 0: L's phase is C's plus G's
  /// (each continued exactly, lti/fotf.hpp); S, T, CS, GS add -arg(1 + L) continued along omega
  /// with sub-steps wherever it would change by more than pi/8.
  FoFrequencyResponse frequency_response(LoopTransfer which, const Eigen::Ref<const Eigen::VectorXd>& omega) const;

  /// Ms = sup |S(j omega)|: a log scan (points_per_decade over [omega_min, omega_max]) refined by
  /// golden-section search in log omega around the largest sample (to 1e-12 relative in omega,
  /// i.e. far below 1e-10 relative in the peak), compared with the limit at omega -> inf.
  PeakGain peak_sensitivity(double omega_min = 1e-4, double omega_max = 1e4, int points_per_decade = 100) const;
  /// Mt = sup |T(j omega)|, as peak_sensitivity.
  PeakGain peak_complementary(double omega_min = 1e-4, double omega_max = 1e4, int points_per_decade = 100) const;

  /// Gain and phase margins, crossovers and delay margin with stability_margins()' definitions
  /// (lti/analysis.hpp): that function itself when L is a Fotf, otherwise the same scan of log|L|
  /// and of the continuous phase + pi - 2 pi k with Brent refinement (Brent 1973, ch. 4).
  StabilityMargins margins(double omega_min = 1e-4, double omega_max = 1e4, int points_per_decade = 200) const;

  /// Nyquist criterion Z = N + P on the contour: the imaginary axis from j omega_min to
  /// j omega_max (and its mirror image), a right indentation of radius omega_min around s = 0
  /// (where a fractional integrator s^-lambda has its branch point) and an arc of radius
  /// omega_max; the winding of 1 + L is followed with adaptive sub-steps (at most pi/8 per
  /// step). omega_max is raised by decades from 100 until the delay-free |L| < 1e-3 on the arc
  /// (|e^{-Ls}| <= 1 there, so no zero lies beyond it); omega_min is 1e-8, and zeros of 1 + L
  /// inside that indentation are not counted. P comes from first_sheet_roots() of the
  /// delay-free denominators.
  /// success = false (with the reason) for a neutral loop (relative order 0 with a delay: the
  /// chains of roots approach the imaginary axis), an open-loop pole on the imaginary axis
  /// other than s = 0, 1 + L vanishing on the contour (marginal stability), or a count more
  /// than 0.05 from an integer. Throws std::domain_error for an improper loop.
  LoopStability stability() const;

  /// Closed-loop step response to a unit set-point step (y = T/s, u = CS/s) or load-disturbance
  /// step at the plant input (y = GS/s, u = -T/s) at times t >= 0. Each response is
  /// e^{-tau s} N0 / ((1 + L) s) with N0 delay-free. With a loop delay Ld and a stable delay-free
  /// loop (S0 = 1 / (1 + L0), T0 = L0 S0; plant a Fotf), Y = T0 (1 - e^{-Ld s}) satisfies
  /// 1 - Y = S0 (1 + L), so 1 / (1 + L) = S0 sum_{n < 6} Y^n + Y^6 / (1 + L): the first terms,
  /// expanded binomially, are bounded delay-free transforms shifted exactly by tau + j Ld (the
  /// response's kinks placed exactly, y(t) = 0 exactly before tau), inverted by de Hoog's method
  /// (lti/laplace.hpp, `nodes` terms, 0 = default); the remainder, six orders of T0's roll-off
  /// smoother at every kink, by one trapezoidal Fourier series on the Bromwich line over the whole
  /// horizon (invert_laplace_fourier: Dubner & Abate 1968, Durbin 1974; thousands of terms, no
  /// growth of its error with t). Without a delay (or with a FotfSum plant or an unstable
  /// delay-free loop) the expansion is in (-L0 e^{-Ld s})^n, n < 4, all by de Hoog, whose error
  /// grows with t (about 4 t / Ld kinks per period). The error estimates are the parts'
  /// estimates summed. Stability is checked first: an unstable or undecided loop gives success =
  /// false with the reason and empty signals. Throws std::invalid_argument for bad times and
  /// std::domain_error for an improper loop.
  LoopResponse step_response(const Eigen::Ref<const Eigen::VectorXd>& t, LoopSignal signal = LoopSignal::reference,
                             int nodes = 0, double tol = 1e-6) const;

 private:
  std::complex<double> controller_at(std::complex<double> s) const;
  void require_proper(const char* what) const;

  Siso plant_;
  Controller controller_;
  double delay_ = 0.0;
  double relative_order_ = 0.0;
};

/// Generalized Nyquist count (MacFarlane & Postlethwaite 1977) of a square loop: the winding of
/// det(I + L(s)) on LoopStability's contour.
using MimoStability = LoopStability;

/// The step-response matrix of a decentralized loop: unit steps on each reference (signal
/// reference) or of load disturbance at each plant input (signal disturbance), one at a time.
struct MimoLoopResponse {
  LoopSignal signal = LoopSignal::reference;
  Eigen::VectorXd time;
  /// n x n traces of y, row i * n + j: output i for a unit step on reference j (or on the
  /// disturbance at plant input j); off-diagonal rows are the interactions; one column per time.
  Eigen::MatrixXd outputs;
  /// Plant inputs from the controllers (after the decoupler, before the disturbance is added),
  /// laid out as outputs: input i for step j.
  Eigen::MatrixXd inputs;
  Eigen::MatrixXd output_error, input_error;  ///< de Hoog estimates, shaped like the signals
  bool success = false;
  std::string message;
};

/// Decentralized control of a square process (dissertation sec. 4.2 and 5.4): controller k acts
/// on error k = r_k - y_k, the decoupler D (identity when absent) maps the n controller outputs
/// to the plant inputs, so L = P D K with K = diag(C_1, ..., C_n) (output-side loop),
/// S = (I + L)^-1, T = S L = (I + L)^-1 L, and the plant inputs are D K S r. Evaluated pointwise
/// (Eigen's partial-pivoting LU of I + L(s) per point).
class MimoFeedbackLoop {
 public:
  /// P square (n >= 1), exactly n controllers, D n x n when given. Throws std::invalid_argument
  /// naming the mismatch.
  MimoFeedbackLoop(mimo::TfMatrix plant, std::vector<FeedbackLoop::Controller> controllers,
                   std::optional<mimo::TfMatrix> decoupler = std::nullopt);
  Eigen::Index size() const { return n_; }
  /// L(s), S(s), T(s) (n x n); CS is D K S (references to plant inputs), GS is S P (plant
  /// inputs to outputs).
  Eigen::MatrixXcd evaluate(LoopTransfer which, std::complex<double> s) const;
  /// The generalized Nyquist criterion with the contour, safeguards and error of
  /// FeedbackLoop::stability(). P is counted only for open-loop stable elements: an element with
  /// a first-sheet pole in Re s > 0 gives success = false (the count of a matrix's unstable
  /// poles needs its McMillan form). Throws std::domain_error when an element of L is improper.
  MimoStability stability() const;
  /// Every unit step to every output and controller-side plant input, by de Hoog on each element
  /// (lti/laplace.hpp), after the stability check (unstable or undecided: success = false, empty
  /// signals). signal reference: outputs T / s, inputs D K S / s; signal disturbance (a unit step
  /// d_j added at plant input j, u = D K e + d): outputs S P / s, inputs -D K S P / s (column j).
  MimoLoopResponse step_response(const Eigen::Ref<const Eigen::VectorXd>& t, LoopSignal signal = LoopSignal::reference,
                                 int nodes = 0, double tol = 1e-6) const;

 private:
  Eigen::MatrixXcd loop_parts(std::complex<double> s, Eigen::MatrixXcd* dk) const;
  double min_relative_order() const;

  mimo::TfMatrix plant_;
  std::vector<FeedbackLoop::Controller> controllers_;
  std::optional<mimo::TfMatrix> decoupler_;
  Eigen::Index n_ = 0;
};

}  // namespace fracpp::control
