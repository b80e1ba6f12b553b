#pragma once
/// \file
/// Feedback linearization of fractional-order (FO) systems (dissertation section 3.4.4) and its
/// chuck-heater case study (section 5.5, eqs. 5.9-5.10, figures 5.32-5.33).
///
/// The class (eqs. 3.84-3.85, 3.103-3.104): the commensurate Caputo system
///   D^alpha x = f(x) + G(x) u,   y = h(x),   G(x) = [g_1(x) ... g_p(x)],
/// and the aim: a control u = s(x) + sigma(x) v and coordinates z = T(x) making the system
/// D^alpha z = A z + B v (eq. 3.86 input-state, eq. 3.100 input-output).
///
/// What the FO setting changes, and what is exact here. The chain rule does not hold for
/// D^alpha (eq. 3.87): D^alpha h(x(t)) is not dh/dx D^alpha x for a nonlinear h, so the
/// integer-order construction (Lie derivatives L_f^k h, a nonlinear diffeomorphism T) carries over
/// only where the maps involved are affine. Caputo's operator is linear and kills constants, so
/// for an affine z = T x + c it is exact that D^alpha z = T D^alpha x. fracpp therefore builds
/// only affine transformations and checks, at the caller's points of the operating region, the
/// conditions under which the result is exact:
///  - input-state (input_state_linearize): z = x - x0, and D^alpha z = A z + B v holds exactly
///    iff range G(x) = range G(x0) at every point (the nonlinearity is matched) and the component
///    of f outside that range is affine in x; then s(x) = G(x)^+ (A (x - x0) - f(x)),
///    sigma(x) = G(x)^+ B, with B = G(x0) and A by default the Jacobian linearization at
///    (x0, u0) (so the linearized system is the Jacobian model of eq. 3.88, now exact over the
///    whole region).
///  - input-output (input_output_linearize): the sequential derivatives y^(k) = D^alpha y^(k-1)
///    (y^(0) = y) are affine in x, y^(k) = C_k x + d_k, as long as C_{k-1} G(x) = 0 and
///    C_{k-1} f(x) is affine; the relative degree r_j of output j is the first k with
///    C_{k-1} G(x) != 0, and the decoupling matrix E(x) (row j: C_{j, r_j - 1} G(x)) must be
///    nonsingular. Then u = E(x)^-1 (v - b(x)), b_j(x) = C_{j, r_j-1} f(x), gives
///    y_j^(r_j) = v_j exactly (a chain of D^alpha integrators, the Brunovsky form, in the
///    sequential sense D^alpha ... D^alpha, which differs from D^(r alpha) by initial terms).
///    Where C_{k-1} f is not affine, the integer-order step (y^(k) = L_f^k h) would be the chain
///    rule the FO case does not have: fracpp refuses with a std::domain_error naming it.
/// The text's own approximation is eq. 3.85: an input nonlinearity G(x, u) replaced by an affine
/// sum g_i(x) u. The chuck heater needs none: its input enters through a static map N(u) (a
/// Hammerstein structure), and D^alpha x = f(x) + G(x) w with w = N(u) is affine in w; the
/// linearizing control inverts N exactly (StaticInverse), so the y-v relation is linear in the
/// transient as well as in steady state. The Mittag-Leffler stability of the linear closed loop
/// (section 3.4.4.7) is then that of D^alpha z = (A - B K) z: |arg eig| > alpha pi / 2.
/// Jacobians are the caller's or central differences (step cbrt(eps) max(1, |x_j|)).

#include <Eigen/Core>
#include <Eigen/LU>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fracpp/control/fopid.hpp"
#include "fracpp/control/fopid_block.hpp"
#include "fracpp/control/loop.hpp"
#include "fracpp/identify/nonlinear.hpp"
#include "fracpp/solvers/model.hpp"

namespace fracpp::control {

/// D^alpha x = f(x) + G(x) u, y = h(x) (eqs. 3.84-3.85), commensurate alpha in (0, 2). The maps
/// write into caller-owned outputs (f: n, g: n x p, h: m; the Jacobians n x n and m x n) and
/// must not allocate when used by a real-time loop. Empty Jacobians: central differences.
struct AffineFoSystem {
  using VectorMap = std::function<void(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out)>;
  using MatrixMap = std::function<void(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::MatrixXd> out)>;
  double alpha = 1.0;
  Eigen::Index n_states = 0, n_inputs = 0, n_outputs = 0;
  VectorMap f;
  MatrixMap g;
  VectorMap h;
  MatrixMap f_jacobian;  ///< optional df/dx
  MatrixMap h_jacobian;  ///< optional dh/dx
};

/// Throws std::domain_error (alpha outside (0, 2)) or std::invalid_argument (sizes < 1, a
/// missing f, g or h), naming the field.
void validate(const AffineFoSystem& system);

/// df/dx at x (the system's Jacobian or central differences).
Eigen::MatrixXd f_jacobian(const AffineFoSystem& system, const Eigen::Ref<const Eigen::VectorXd>& x);
/// dh/dx at x.
Eigen::MatrixXd h_jacobian(const AffineFoSystem& system, const Eigen::Ref<const Eigen::VectorXd>& x);

/// The Jacobian (tangential) linearization of eq. 3.88-3.89 at (x0, u0):
/// D^alpha (x - x0) = A (x - x0) + B (u - u0) + residual, y = y0 + C (x - x0), with
/// A = df/dx + sum_i u0_i dg_i/dx, B = G(x0), C = dh/dx, residual = f(x0) + G(x0) u0 (zero at
/// an equilibrium).
struct JacobianLinearization {
  Eigen::MatrixXd A, B, C;
  Eigen::VectorXd x0, u0, y0, residual;
};
/// Throws std::invalid_argument for wrong sizes or non-finite x0 / u0.
JacobianLinearization jacobian_linearization(const AffineFoSystem& system, const Eigen::Ref<const Eigen::VectorXd>& x0,
                                             const Eigen::Ref<const Eigen::VectorXd>& u0);

/// Tolerances of the condition checks.
struct LinearizationOptions {
  /// Relative tolerance of the matching / affinity checks (a residual is compared with
  /// tol (1 + the size of the quantity it is a residual of)), in (0, 1).
  double tol = 1e-6;
  /// Smallest admissible ratio of smallest to largest singular value of G(x) (input-state) or
  /// of the decoupling matrix E(x) (input-output), in (0, 1).
  double rank_tol = 1e-9;
};

/// Which construction a LinearizingControl holds.
enum class LinearizationKind { input_state, input_output };
/// "input_state" / "input_output".
std::string to_string(LinearizationKind kind);

/// The linearizing control u = s(x) + sigma(x) v and the affine transformation z = T(x) =
/// Tm x + c (section 3.4.4.5-3.4.4.6). The linear system is D^alpha z_lin = A z_lin + B v,
/// y = C z_lin + y_offset, on the first `linear_dimension()` coordinates of z; the remaining
/// n - linear_dimension() coordinates (input-output with sum r_j < n) are the internal dynamics,
/// which the construction does not linearize (their stability is the user's to check, as the
/// text says). evaluate(x, v, u) does not allocate (the system's maps must not either); a
/// non-finite f(x) or G(x) throws std::domain_error naming x.
class LinearizingControl {
 public:
  LinearizationKind kind() const { return kind_; }
  /// Relative degree per output (input-output; empty for input-state).
  const Eigen::VectorXi& relative_degree() const { return relative_degree_; }
  Eigen::Index linear_dimension() const { return A_.rows(); }
  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  const Eigen::MatrixXd& C() const { return C_; }
  const Eigen::VectorXd& y_offset() const { return y_offset_; }
  /// T(x) = transform_matrix() x + transform_offset().
  const Eigen::MatrixXd& transform_matrix() const { return tm_; }
  const Eigen::VectorXd& transform_offset() const { return tc_; }
  /// The operating point the construction used (input-state: the equilibrium x0 with input u0).
  const Eigen::VectorXd& x0() const { return x0_; }
  const Eigen::VectorXd& u0() const { return u0_; }
  /// Largest residual of the checked conditions over the points, relative (see options.tol).
  double max_residual() const { return max_residual_; }
  /// Smallest singular-value ratio of G (input-state) or E (input-output) over the points.
  double min_rank_ratio() const { return min_rank_ratio_; }
  const AffineFoSystem& system() const { return *system_; }

  /// u = s(x) + sigma(x) v. Throws std::invalid_argument for wrong sizes or non-finite x or v,
  /// std::domain_error when G(x) (or E(x)) is singular at x (outside the checked region).
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& v,
                Eigen::Ref<Eigen::VectorXd> u) const;
  Eigen::VectorXd evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& v) const;
  Eigen::VectorXd s(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  Eigen::MatrixXd sigma(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  Eigen::VectorXd transform(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  Eigen::VectorXd inverse_transform(const Eigen::Ref<const Eigen::VectorXd>& z) const;

 private:
  friend LinearizingControl input_state_linearize(const AffineFoSystem&, const Eigen::Ref<const Eigen::VectorXd>&,
                                                  const Eigen::Ref<const Eigen::MatrixXd>&, const LinearizationOptions&,
                                                  const Eigen::MatrixXd*);
  friend LinearizingControl input_output_linearize(const AffineFoSystem&, const Eigen::Ref<const Eigen::VectorXd>&,
                                                   const Eigen::Ref<const Eigen::MatrixXd>&, const LinearizationOptions&);
  void allocate();
  // s and sigma at x into the workspace (u_s_, sig_); throws std::domain_error when singular.
  void compute(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  LinearizationKind kind_ = LinearizationKind::input_state;
  std::shared_ptr<const AffineFoSystem> system_;
  Eigen::VectorXi relative_degree_;
  Eigen::MatrixXd A_, B_, C_, tm_, tm_inv_, crow_;  // crow_: rows C_{j, r_j - 1} (input-output)
  Eigen::VectorXd y_offset_, tc_, x0_, u0_;
  double max_residual_ = 0.0, min_rank_ratio_ = 1.0, rank_tol_ = 1e-9;
  mutable Eigen::VectorXd fx_, rhs_, u_s_, tp_;
  mutable Eigen::MatrixXd gx_, sig_, m_, mb_, tpp_;
  mutable Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

/// Input-state linearization (section 3.4.4.5, theorem 4): z = x - x0 and
/// D^alpha z = A z + B v with B = G(x0) and A = `A_target` (nullptr: the Jacobian linearization
/// at (x0, u0)), u0 = G(x0)^+ (-f(x0)). Checked at x0 and at every column of `points`
/// (n x N, may have no columns): x0 is an equilibrium for u0; rank G(x) = p; range G(x) =
/// range B; the part of f outside range B is affine (matches A). A failing condition throws
/// std::domain_error naming it and the point; bad sizes or non-finite entries
/// std::invalid_argument; options out of range std::domain_error.
LinearizingControl input_state_linearize(const AffineFoSystem& system, const Eigen::Ref<const Eigen::VectorXd>& x0,
                                         const Eigen::Ref<const Eigen::MatrixXd>& points,
                                         const LinearizationOptions& options = {},
                                         const Eigen::MatrixXd* A_target = nullptr);

/// Input-output linearization (section 3.4.4.6, definition 21) for a square system (m = p):
/// relative degrees r_j, the decoupling matrix E(x), u = E(x)^-1 (v - b(x)); the linear part is
/// the chain D^alpha z = A z + B v with y_j = z_{j,1} (Brunovsky form, y_offset = 0) in the
/// coordinates z = [y_1, y_1^(1), ..., y_1^(r_1 - 1), y_2, ..., internal], the internal ones an
/// orthonormal complement of the output rows, centred at x0. Conditions (checked at x0 and at the
/// points): h affine; C_{k-1} G(x) = 0 for k < r_j, C_{k-1} f affine for k < r_j (the FO chain
/// rule caveat); E(x) nonsingular; the rows C_{j,k} linearly independent. A failure throws
/// std::domain_error naming the condition (e.g. "relative degree of output 0 is not defined: ...").
LinearizingControl input_output_linearize(const AffineFoSystem& system, const Eigen::Ref<const Eigen::VectorXd>& x0,
                                          const Eigen::Ref<const Eigen::MatrixXd>& points,
                                          const LinearizationOptions& options = {});

/// The system under its linearizing control with a linear state feedback on the linear
/// coordinates: u = s(x) + sigma(x) (r - K z_lin(x)) (K: p x linear_dimension(), may be
/// empty = 0), as a FodeModel with input r (p) and output y = h(x), for FractionalStepper or the
/// FODE solvers. With K chosen so that A - B K is Mittag-Leffler stable this is the closed loop
/// of section 3.4.4.7.
class LinearizedModel final : public FodeModel {
 public:
  /// Throws std::invalid_argument when K has the wrong shape or non-finite entries.
  LinearizedModel(LinearizingControl control, Eigen::MatrixXd K = {});
  Eigen::Index n_states() const override { return control_.system().n_states; }
  Eigen::Index n_inputs() const override { return control_.system().n_inputs; }
  Eigen::Index n_outputs() const override { return control_.system().n_outputs; }
  const Eigen::VectorXd& alpha() const override { return alpha_; }
  void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& r,
           Eigen::Ref<Eigen::VectorXd> dx) const override;
  void output(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& r,
              Eigen::Ref<Eigen::VectorXd> y) const override;
  const LinearizingControl& control() const { return control_; }
  const Eigen::MatrixXd& K() const { return K_; }

 private:
  LinearizingControl control_;
  Eigen::MatrixXd K_;
  Eigen::VectorXd alpha_;
  mutable Eigen::VectorXd z_, v_, u_, fx_;
  mutable Eigen::MatrixXd gx_;
};

/// The inverse u = N^-1(w) of a continuous strictly monotone static map N on [u_min, u_max]
/// (the input nonlinearity of a Hammerstein-type process, the chuck heater's phi(p(u))).
/// Construction tabulates N on `grid` + 1 equally spaced points (the monotonicity check and the
/// bracket); evaluation finds the root of N(u) = w in its bracket by Brent's method to
/// 1e-12 (u_max - u_min), without allocating. w outside N's image is clamped to the nearest
/// end (the saturation the input cannot exceed) and counted in saturated().
class StaticInverse {
 public:
  /// Throws std::invalid_argument for u_min >= u_max, grid < 2, a non-finite N on the grid, and
  /// std::domain_error "the static map is not strictly monotone ..." naming where.
  StaticInverse(std::function<double(double)> map, double u_min, double u_max, int grid = 200);
  /// u with N(u) = w (clamped); throws std::invalid_argument for a NaN w.
  double operator()(double w) const;
  double map(double u) const { return map_(u); }
  double u_min() const { return u_min_; }
  double u_max() const { return u_max_; }
  /// N's image [w_min, w_max] (w_min <= w_max whatever the direction of monotonicity).
  double w_min() const { return w_lo_; }
  double w_max() const { return w_hi_; }
  bool increasing() const { return increasing_; }
  /// Whether the last evaluation was clamped.
  bool saturated() const { return saturated_; }

 private:
  std::function<double(double)> map_;
  double u_min_, u_max_, w_lo_ = 0.0, w_hi_ = 0.0;
  bool increasing_ = true;
  Eigen::VectorXd ugrid_, wgrid_;
  mutable bool saturated_ = false;
};

/// The chuck heater of eqs. 5.9-5.10 (identify::ChuckHeater) in the affine class: state x, input
/// w = phi((-0.016 u + 3.6) u) (the heating power after the saturation), f = -x / 21, G = 1 / 21,
/// h = x - 10, alpha = 0.5.
AffineFoSystem chuck_heater_system();

/// The chuck heater's linearizing control (section 5.5; the text's construction: the static
/// map inverted through the model). The affine part by input_state_linearize at the equilibrium
/// y = y0 (A = -1/21, B = 1/21: s = x0, sigma = 1, so w = w0 + v), the input map inverted by a
/// StaticInverse of phi(p(u)) on [u_min, u_max]: u(v) = N^-1(y0 + 10 + v). Then
/// D^0.5 (y - y0) = (-(y - y0) + v) / 21 exactly while N^-1 does not clamp, so the steady state
/// is y = y0 + v over the whole range (figure 5.32). Offset form: v is in output units around y0.
struct ChuckHeaterLinearization {
  LinearizingControl control;
  StaticInverse inverse;
  double y0 = 0.0;
  /// u for the transformed input v (the state does not enter: s and sigma are constant).
  double input(double v) const;
  /// [v_min, v_max]: the v the saturation admits.
  double v_min() const { return inverse.w_min() - 10.0 - y0; }
  double v_max() const { return inverse.w_max() - 10.0 - y0; }
};
/// Throws as identify::ChuckHeater for bad power limits, std::invalid_argument unless
/// u_min < u_max and y0 is finite.
ChuckHeaterLinearization linearize_chuck_heater(double y0 = 0.0, double u_min = 0.0, double u_max = 100.0,
                                                double power_min = 0.0, double power_max = 200.0);

/// The gain a gain-scheduled compensation looks up at an output level y (section 3.4.4.1):
/// "relative" K_r(y) (eq. 3.79), "potential" K_p(y) (eq. 3.82), "absolute" K_a at the input
/// whose static output is y (eq. 3.81; K_a is a table over u). Throws std::invalid_argument for
/// another kind (naming the allowed ones) and std::domain_error for a non-monotone table.
std::function<double(double)> scheduled_gain(const identify::NonlinearGains& gains, const std::string& kind);

/// The static gain compensation u = c(v) of figure 5.33 that a gain table gives for a desired
/// steady output v, each from the reference point its gain is defined from (u_l, T_l the low
/// end, u_h, T_h the high end of the table):
///  - "relative": u = u_l + (v - T_l) / K_r(v) (the local slope used as if it held from u_l);
///  - "absolute": u = u_l + (v - T_l) / K_a (K_a at the output v, the secant from (u_l, T_l));
///  - "potential": u = u_h - (T_h - v) / K_p(v) (the secant to the saturated end);
/// clamped to [u_l, u_h]. The absolute and potential forms are exact at the table's nodes and
/// interpolate between them; the relative one is exact only at the low end.
Eigen::VectorXd gain_compensation(const identify::NonlinearGains& gains, const std::string& kind,
                                  const Eigen::Ref<const Eigen::VectorXd>& v);

/// How a CompensatedFoPi turns its FO-PI's output into the process input.
enum class Compensation {
  /// Feedback linearization: the FO-PI acts on the linearized process in v (output units; its
  /// limits are the image of [u_min, u_max]) and u = N^-1(v) (the static map's inverse).
  linearizing,
  /// Gain scheduling: the FO-PI designed for the unit-gain process acts on e / K(r) (K the gain
  /// looked up at the set point r, e.g. K_r of eq. 3.79), its output is u in [u_min, u_max].
  gain_scheduled,
};

/// A real-time FO-PI with the compensation of a static nonlinearity (section 5.5's comparison):
/// update(r, y) -> u. Both compensations use one FoPidBlock (anti-windup, limits) designed for
/// the unit-gain linear part. Construction allocates; update() does not.
class CompensatedFoPi {
 public:
  /// linearizing: `inverse` maps v (= the static map's output) to u; the block's limits become
  /// [inverse.w_min(), inverse.w_max()]. Throws as FoPidBlock.
  CompensatedFoPi(const FoPid& controller, FoPidBlockOptions options, StaticInverse inverse);
  /// gain_scheduled: gain(r) > 0 the process gain at the set point; the block's limits stay
  /// options.u_min / u_max. A non-positive or non-finite gain at run time throws std::domain_error.
  CompensatedFoPi(const FoPid& controller, FoPidBlockOptions options, std::function<double(double)> gain);
  Compensation compensation() const { return compensation_; }
  double update(double reference, double measurement);
  void reset();
  /// The FO-PI's output at the last update (v for linearizing, u for gain_scheduled).
  double pi_output() const { return v_; }
  const FoPidBlock& block() const { return *block_; }

 private:
  Compensation compensation_;
  std::unique_ptr<FoPidBlock> block_;
  std::unique_ptr<StaticInverse> inverse_;
  std::function<double(double)> gain_;
  double v_ = 0.0;
};

/// A set-point run of a CompensatedFoPi on the chuck heater (run_chuck_heater_loop): the
/// samples (t_k = k dt: reference, output, input, PI output) and per set-point segment the
/// step metrics (step_metrics against the segment's set point, its time from the segment start).
struct CompensatedLoopRun {
  Eigen::VectorXd t, reference, output, input, pi_output;
  Eigen::VectorXi segment_start;
  std::vector<StepMetrics> metrics;
};

/// Runs `controller` in closed loop with `plant` (its state as it is: reset both first) over the
/// reference samples: y_k = plant output, u_k = controller.update(r_k, y_k), then plant.step(u_k).
/// Segments are the runs of equal reference values. Throws std::invalid_argument for an empty or
/// non-finite reference.
CompensatedLoopRun run_chuck_heater_loop(CompensatedFoPi& controller, identify::ChuckHeater& plant,
                                         const Eigen::Ref<const Eigen::VectorXd>& reference);

}  // namespace fracpp::control
