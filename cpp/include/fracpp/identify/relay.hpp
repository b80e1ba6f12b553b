#pragma once
/// \file
/// Relay-feedback identification (dissertation section 3.3.2): the relay element family as
/// real-time blocks, sample sources (an exactly simulated Fotf plant, or any device behind the
/// SampleSource interface), the closed-loop experiment, and the limit-cycle analysis that extracts
/// the exact first harmonics of the process input and output over whole periods, so that
/// G(j w) = Y1 / U1 is measured directly instead of through the describing function.

#include <complex>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fracpp/lti/fotf.hpp"
#include "fracpp/solvers/stepper.hpp"

namespace fracpp {

/// The relay variants of dissertation section 3.3.2.2 and the FO-integrator relay of 3.3.2.3.
enum class RelayKind { ideal, hysteresis, delay, integrator, two_channel, biased, fo_integrator };

/// "ideal", "hysteresis", "delay", "integrator", "two_channel", "biased", "fo_integrator".
std::string relay_kind_name(RelayKind kind);
/// Inverse of relay_kind_name(); throws std::invalid_argument naming `kind` otherwise.
RelayKind relay_kind_from_name(const std::string& name);

/// Parameters of a relay. Which are used depends on the kind:
/// ideal: amplitude H; hysteresis: H, hysteresis epsilon > 0; delay: H, delay l > 0 (seconds);
/// integrator: H (integrator 1/s in front); two_channel: amplitude Hp and integral_amplitude Hi
/// (u = Hp sgn(e) + Hi sgn(int e)); biased: H and bias H0 with |H0| < H (u = H0 + H sgn(e));
/// fo_integrator: H and alpha in (0, 2) (1/s^alpha in front). `hysteresis` >= 0 may be given for
/// every kind (it acts on the switching input), which keeps noisy experiments from chattering.
struct RelayParameters {
  RelayKind kind = RelayKind::ideal;
  double amplitude = 1.0;
  double hysteresis = 0.0;
  double delay = 0.0;
  double integral_amplitude = 0.0;
  double bias = 0.0;
  double alpha = 1.0;
};

/// Throws std::invalid_argument / std::domain_error naming the offending parameter.
void validate_relay(const RelayParameters& p);

/// A relay as a real-time block at a fixed sample period dt: update(e_k) takes the control
/// error at t_k = k dt and returns the relay output (a deviation from the input bias u0), to be
/// held over [t_k, t_{k+1}). The first output for e = 0 is +H (sgn(0) = +1, dissertation eq.
/// 3.37). Allocates at construction only. The FO integrator is the bounded-memory
/// FractionalStepper on D^alpha v = e (product trapezoidal rule on the piecewise-linear error,
/// kernel compressed to sum-of-exponentials with relative tolerance 1e-10): exact for polynomial
/// pieces of degree <= 1 up to that tolerance, for every alpha in (0, 2). The integer integrator
/// is the trapezoidal rule; the delay relay keeps a ring buffer of errors and interpolates
/// linearly at t_k - l (output 0 until t = l, as in the dissertation's figure 3.10).
class Relay {
 public:
  Relay(const RelayParameters& parameters, double dt);
  /// One sample: returns the relay output for the error e (finite; throws otherwise).
  double update(double error);
  /// Same, checking that t is the block's next sample time k dt (within dt / 1000).
  double update(double error, double t);
  void reset();
  const RelayParameters& parameters() const { return p_; }
  double dt() const { return dt_; }
  Eigen::Index steps_taken() const { return n_; }
  /// The last switching input (filtered error) of the main channel.
  double switching_input() const { return v_; }

 private:
  double integrate(double e);
  double delayed(double e);
  static int switch_state(int state, double v, double eps);

  RelayParameters p_;
  double dt_;
  Eigen::Index n_ = 0;
  int state_ = 1, state_i_ = 1;
  double v_ = 0.0, integral_ = 0.0, prev_e_ = 0.0;
  std::vector<double> ring_;
  Eigen::Index ring_pos_ = 0;
  std::unique_ptr<FractionalStepper> fo_;
  Eigen::VectorXd in_, out_;
};

/// Pseudo frequency response N(A, omega) of the relay (describing function of the relay with its
/// linear pre-filter) for an error A sin(omega t) (dissertation eqs. 3.38, 3.45, 3.47, 3.49, 3.50,
/// 3.54). The harmonic-balance condition 1 + N G(j omega) = 0 gives the describing-function
/// estimate of the process point, -1/N. The delay relay uses the phase omega l (the dissertation
/// writes e^{-j l}, i.e. treats l as a phase); the biased relay the ideal relay's N (small bias).
/// Throws std::domain_error when A <= epsilon (no switching) or A, omega are not positive.
std::complex<double> describing_function(const RelayParameters& p, double amplitude, double omega);

/// The process phase the dissertation assigns to each variant (eqs. 3.40, 3.46, 3.48, 3.49,
/// 3.52, 3.61): -pi, -pi + asin(eps/A), -pi + omega l, -pi/2, -pi + atan(Hi/Hp), -pi + alpha pi/2.
double describing_function_phase(const RelayParameters& p, double amplitude, double omega);

/// A source of samples: step(u) applies u for one sample period dt and returns the measured
/// output at its end. A live device implements it (the Python bindings wrap any object with
/// `dt` and `step(u)`); FotfPlantSource simulates a transfer function exactly.
class SampleSource {
 public:
  virtual ~SampleSource() = default;
  virtual double dt() const = 0;
  virtual double step(double u) = 0;
  /// Time of the sample the last step() returned, on the source's own clock (a device's), or
  /// NaN when the samples are exactly dt apart. A live loop whose host is late or misses a
  /// period reports the true sampling instants here; the experiment then analyses the record
  /// on them instead of on the nominal grid k dt.
  virtual double time() const { return std::numeric_limits<double>::quiet_NaN(); }
};

/// Exact simulation of a SISO Fotf with input delay, starting at rest, driven by a zero-order
/// held input: y(t) = sum_j (u_j - u_{j-1}) S(t - t_j - L) with S the delay-free step response
/// tabulated on the grid m dt - L (so any L, not only multiples of dt, is exact). S in closed
/// form for K/(a s^alpha + b) (Mittag-Leffler, S = K/b (1 - E_alpha(-b/a t^alpha))) and for
/// K/(a s^alpha); otherwise by the Talbot inverse Laplace transform of G(s)/s (laplace.hpp),
/// whose error estimate must stay below 1e-8 (else step() throws std::runtime_error). Optional
/// Gaussian measurement noise (standard deviation `noise_std`, reproducible from `seed`).
/// Cost per step: the number of input changes so far.
class FotfPlantSource final : public SampleSource {
 public:
  FotfPlantSource(const Fotf& plant, double dt, double noise_std = 0.0, std::uint64_t seed = 0);
  double dt() const override { return dt_; }
  double step(double u) override;
  /// Noise-free output at the end of the last step.
  double clean_output() const { return clean_; }
  Eigen::Index steps_taken() const { return n_; }
  std::size_t n_input_changes() const { return jumps_.size(); }

 private:
  void extend_table(Eigen::Index size);
  Fotf plant_;
  double dt_, noise_std_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  int closed_form_ = 0;  // 0: Talbot, 1: K/(a s^alpha + b), 2: K/(a s^alpha)
  double gain_ = 0.0, rate_ = 0.0, order_ = 1.0;
  std::vector<double> table_;
  std::vector<std::pair<Eigen::Index, double>> jumps_;
  double last_u_ = 0.0, clean_ = 0.0;
  Eigen::Index n_ = 0;
};

/// Options of analyze_limit_cycle().
struct LimitCycleOptions {
  /// Whole periods required in the analysis window (>= 1).
  int min_periods = 4;
  /// Cycles discarded at the start (the transient), >= 0.
  int settle_periods = 2;
  /// Relative spread allowed between the periods and between the amplitudes of the cycles in
  /// the window (sustained oscillation); widened automatically by the measured noise.
  double rtol = 5e-3;
  /// Harmonics computed (k = 0..n_harmonics), >= 1.
  int n_harmonics = 15;
  /// Largest number of cycles used (the most recent ones).
  int max_periods = 200;
  /// Remove the linear drift of u and y over the window (slope from the first and last period's
  /// means) from the harmonics: the slow operating-point drift of FO plants otherwise leaks in.
  bool detrend = true;
};

/// The analysed limit cycle. u and y are the input deviation from u0 and output deviation from
/// the reference; t_k = k dt, u_k held on [t_k, t_{k+1}), y_k measured at t_k.
struct LimitCycle {
  bool success = false;
  std::string message;
  double period = 0.0, omega = 0.0;
  int n_periods = 0;                  ///< whole periods in the window
  double t_start = 0.0, t_end = 0.0;  ///< window (exact period boundaries, between samples)
  double amplitude = 0.0;             ///< mean half peak-to-peak of y over the window's cycles
  double u_amplitude = 0.0;           ///< half peak-to-peak of u in the window
  Eigen::VectorXcd u_harmonics, y_harmonics;  ///< c_k = (2 / (n P)) int x e^{-j k w t} (k >= 1), mean for k = 0
  std::complex<double> g;             ///< Y1 / U1: the process frequency response at omega
  double distortion = 0.0;            ///< sqrt(sum_{k>=2} |Y_k|^2) / |Y_1|
  double u_distortion = 0.0;
  double noise_level = 0.0;           ///< robust estimate of the output noise standard deviation
  /// mean(y) over the window's last period minus over its first (NaN for a one-period window):
  /// a mean still moving (the slow settling of an FO plant) makes Shen's ratio unreliable.
  double mean_drift = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd cycle_periods, cycle_amplitudes;  ///< every detected cycle (whole record)
  int n_cycles = 0;
};

/// Finds sustained oscillation in uniformly sampled records and measures it: cycles from the
/// upward crossings of y through its centre (Schmitt trigger, band 0.3 of the amplitude, crossing
/// time interpolated), the most recent cycles whose periods, amplitudes and means agree within
/// rtol (plus 4 noise standard deviations relative to the amplitude, plus the 2-4 dt / P by which
/// sampled switching instants make sustained cycles differ), then the harmonics over that
/// window: u exactly (zero-order hold), y by the trapezoidal rule with linear interpolation at the
/// window's ends (spectrally accurate for a smooth periodic signal), with the window's linear
/// drift removed (options.detrend). Failure (no oscillation, not sustained, too few periods) is
/// reported in success / message.
LimitCycle analyze_limit_cycle(double dt, const Eigen::Ref<const Eigen::VectorXd>& u,
                               const Eigen::Ref<const Eigen::VectorXd>& y,
                               const LimitCycleOptions& options = {});

/// The same on sampling instants t (strictly increasing, not necessarily uniform: a loaded host
/// samples late or misses periods): u_k held on [t_k, t_{k+1}), y_k measured at t_k, y linear
/// between samples; the sampled-switching tolerance uses the mean spacing.
LimitCycle analyze_limit_cycle(const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& u,
                               const Eigen::Ref<const Eigen::VectorXd>& y,
                               const LimitCycleOptions& options = {});

/// Options of run_relay_experiment().
struct RelayExperimentOptions {
  double t_max = 1000.0;         ///< time limit (s)
  double u0 = 0.0;               ///< input bias (operating point)
  /// Output operating point; NaN: the mean of the baseline samples.
  double reference = std::numeric_limits<double>::quiet_NaN();
  int baseline_samples = 1;      ///< samples measured at u0 before the relay starts (>= 1)
  /// Gain direction: e = sign (reference - y). +1, -1, or 0 (auto: the relay starts with +H and
  /// the sign is read from the direction of the first output change beyond `auto_threshold`).
  int sign = 1;
  double auto_threshold = 0.0;   ///< 0: 5 times the baseline noise, at least 1e-9
  double y_min = -std::numeric_limits<double>::infinity();  ///< output limits: leaving them
  double y_max = std::numeric_limits<double>::infinity();   ///< aborts ("saturation")
  double u_min = -std::numeric_limits<double>::infinity();  ///< input limits: relay levels
  double u_max = std::numeric_limits<double>::infinity();   ///< beyond them abort the run
  long max_switches = 20000;     ///< more relay switches abort the run (chattering)
  /// Fewest samples per period of the limit cycle (>= 4). A sampled relay switches only on the
  /// sample grid: with few samples per period the cycle is shaped by the sampling (at 2 dt, the
  /// relay switching every sample, by the sampling alone, whatever the plant) and its harmonics
  /// are not the plant's. 16 samples keep the switching lag w dt / 2 under 11.25 degrees; the
  /// error of G from the sampled output is then about 7 % for the sqrt(t) onset of a half-order
  /// plant with delay (4 % at 20 samples, 1 % at 50), under 3 % for a smooth output.
  int min_samples_per_period = 16;
  LimitCycleOptions cycle;
};

/// A relay experiment: the records (deviations), the limit cycle, and the describing-function
/// view of the same data.
struct RelayExperimentResult {
  bool success = false;
  std::string message;
  RelayParameters relay;
  double dt = 0.0, u0 = 0.0, reference = 0.0;
  int sign = 1;
  /// Sampling instants from 0 (k dt, or the source's time() from the first sample), u - u0 and
  /// y - reference.
  Eigen::VectorXd t, u, y;
  LimitCycle cycle;
  std::complex<double> df_estimate;   ///< -1/N(A, omega) (process point by describing function)
  double df_phase = 0.0;              ///< dissertation's phase of the variant
  double shen_gain = 0.0;             ///< mean(y) / mean(u) over whole periods (eq. 3.69)
  long n_switches = 0;
};

/// Runs relay + source in closed loop, sample by sample, until the oscillation is sustained for
/// options.cycle.min_periods whole periods after the settling cycles (checked as cycles complete),
/// or t_max. Never throws for an experiment that fails (the message says why: no oscillation,
/// saturation, chattering, a std::runtime_error of the source, time limit, a limit cycle of
/// fewer than options.min_samples_per_period samples, with the dt to use); throws on invalid
/// options. Other exceptions from source.step() (a device fault) propagate.
RelayExperimentResult run_relay_experiment(SampleSource& source, const RelayParameters& relay,
                                           const RelayExperimentOptions& options = {});

}  // namespace fracpp
