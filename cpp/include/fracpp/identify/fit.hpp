#pragma once
/// \file
/// Time-domain identification of fractional-order models (dissertation section 3.3.1): fit a
/// model structure to step or arbitrary-input data by order scanning (the orders on a grid, the
/// other parameters optimised at each point) or by optimising all parameters together, with the
/// ISE, IAE or ITAE criterion, NLopt local/global algorithms or the Lévy-flight PSO (section 6.1),
/// and AIC (eq. 3.33) to compare structures.
///
/// Structures and their parameter vectors p (the gain is always p[0]):
/// - fopdt:            K e^{-L s} / (T s^alpha + 1),                 p = [K, T, alpha, L]
/// - inverse_response: K (-b s^beta + 1) / (a2 s^(2 alpha) + a1 s^alpha + 1)
///                     (sections 2.3.4 and 3.2.2),                    p = [K, b, beta, a2, a1, alpha]
/// - two_order:        b0 e^{-L s} / (a2 s^alpha2 + a1 s^alpha1 + 1), p = [b0, a2, alpha2, a1, alpha1, L]
///
/// Data: samples on a uniform grid t_n = t_0 + n dt; the input u is held constant between
/// samples (zero-order hold) and is 0 before t_0 (empty u: a unit step at t_0). Output and input
/// are deviations from the initial steady state. The model response on the grid is
/// y_n = sum_{k<=n} (u_k - u_{k-1}) S(t_n - t_k), S the model's step response, computed by an
/// FFT convolution (exact for held inputs). S comes from the Mittag-Leffler closed forms
/// (fopdt: K (1 - E_alpha(-(t-L)^alpha / T)), dissertation eq. 2.10; inverse_response: partial
/// fractions in s^alpha, terms t^(alpha-gamma) E_{alpha,alpha+1-gamma}(lambda t^alpha)),
/// tabulated on a grid uniform in log t (uniform in t past the point where that spacing reaches
/// the oscillation scale) and interpolated by local cubics, so one evaluation costs a few
/// hundred special-function values whatever the number of samples. The non-commensurate
/// two_order structure has no such closed form: model_step_response() inverts its Laplace
/// transform (lti/laplace.hpp; accurate, but its pole search costs ~0.3 s), while
/// model_response() and the fits integrate its multi-term equation (solvers/multiterm.hpp) on
/// the grid dt / 8 (relative error ~1e-5, a few ms per evaluation).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "fracpp/identify/pso.hpp"
#include "fracpp/lti/fotf.hpp"

namespace fracpp::identify {

enum class ModelStructure { fopdt, inverse_response, two_order };
enum class Criterion { ise, iae, itae };

/// "fopdt", "inverse_response", "two_order"; throws std::invalid_argument otherwise.
ModelStructure parse_structure(const std::string& name);
std::string structure_name(ModelStructure s);
/// "ise", "iae", "itae" (case-insensitive); throws std::invalid_argument otherwise.
Criterion parse_criterion(const std::string& name);
std::string criterion_name(Criterion c);

/// Parameter names in the order of p, e.g. {"K", "T", "alpha", "L"}.
std::vector<std::string> parameter_names(ModelStructure s);
/// Indices in p of the fractional orders (the parameters order scanning puts on a grid).
std::vector<int> order_indices(ModelStructure s);

/// Empty when p is a physically meaningful parameter vector of the structure, otherwise the
/// reason (e.g. "T must be > 0, got -1"): gain non-zero; time constants and coefficients > 0
/// (a1 >= 0, b >= 0); fopdt alpha in (0, 2); inverse_response alpha in (0, 1] (so 2 alpha <= 2)
/// and beta in (0, 2 alpha); two_order 0 < alpha1 < alpha2 < 2; delays >= 0.
/// Throws std::invalid_argument when p has the wrong size.
std::string physical_violation(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p);

/// The model as a Fotf (with its delay). Throws like physical_violation() when p is not physical.
Fotf model_fotf(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p);

/// Step response S(t) of the structure at arbitrary times t (finite; S = 0 for t <= L), by the
/// closed forms evaluated point by point (no table): the reference of the tabulated path.
Eigen::VectorXd model_step_response(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p,
                                    const Eigen::Ref<const Eigen::VectorXd>& t);

/// Response on the grid n dt, n < n_samples, to the held input u (empty: unit step), through the
/// tabulated step response (see file comment). Throws std::invalid_argument on bad arguments.
Eigen::VectorXd model_response(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p, double dt,
                               Eigen::Index n_samples,
                               const Eigen::Ref<const Eigen::VectorXd>& u = Eigen::VectorXd());

/// Criterion value of the residual r on the grid t_n = n dt: ISE = sum r^2 dt,
/// IAE = sum |r| dt, ITAE = sum t_n |r_n| dt (rectangle rule).
double criterion_value(Criterion c, const Eigen::Ref<const Eigen::VectorXd>& residual, double dt);

/// Akaike information criterion, eq. 3.33: AIC = 2k - 2 ln L with the Gaussian likelihood of the
/// residuals at its maximum over the noise variance (sigma^2 = SSE/n):
/// AIC = 2k + n ln(2 pi SSE / n) + n. Lower is better. Throws unless n > 0, sse > 0, k >= 0.
double aic(double sse, Eigen::Index n, int k);

/// Options of fit_model(); zeros/empties mean "derived from the data".
struct FitOptions {
  std::string method = "scan";           ///< "scan" (orders on a grid) or "joint" (all together)
  /// ISE profiles the gain (linear least squares at every evaluation); IAE and ITAE start
  /// from an ISE fit and search the gain within a factor 4 of it unless it is bounded.
  Criterion criterion = Criterion::ise;
  /// NLopt algorithm name ("LN_BOBYQA", "LN_NELDERMEAD", "GN_DIRECT_L", "GN_CRS2_LM",
  /// "GN_ISRES", "G_MLSL_LDS", ...), or "pso" for the Lévy-flight swarm. In "scan" mode it
  /// optimises the non-order parameters at each grid point.
  std::string optimizer = "LN_BOBYQA";
  /// Bounds and start for p (sizes of p, or empty; NaN entries keep their defaults). The
  /// optimiser works in log coordinates for parameters whose bounds are both > 0 and span more
  /// than a factor 10; for fopdt without user bounds on T it searches the time constant
  /// T^(1/alpha) in [dt / 20, 20 x record length] instead of T (decoupling T from alpha).
  Eigen::VectorXd lower, upper, initial;
  /// Scan grid: one row per grid point, one column per order (order_indices()). Empty: fopdt
  /// alpha = 0.1, 0.15, ..., 1.9; inverse_response (beta, alpha) and two_order (alpha2, alpha1)
  /// on a 0.1-step grid within the physical region.
  Eigen::MatrixXd order_grid;
  /// After the scan (or a global optimiser), polish all parameters jointly with LN_BOBYQA from
  /// the best point.
  bool polish = true;
  /// Per optimisation (0: 400 local; 4000 global, 400 per grid point when scanning).
  int max_evaluations = 0;
  double xtol_rel = 1e-7;
  PsoOptions pso;
};

/// Result of fit_model(). success = false (with the reason in message) when the data cannot
/// be fitted or the best parameters are not physically meaningful.
struct FitResult {
  bool success = false;
  std::string message;
  ModelStructure structure = ModelStructure::fopdt;
  std::vector<std::string> names;
  Eigen::VectorXd params;
  double cost = 0.0;          ///< criterion value at params
  double sse = 0.0;           ///< sum of squared residuals at params
  double aic = 0.0;           ///< aic(sse, n, k)
  int nfev = 0;               ///< model evaluations
  double time = 0.0;          ///< wall-clock seconds
  Eigen::VectorXd fitted;     ///< model output on the data grid
  Eigen::MatrixXd scan_orders;  ///< scan mode: the grid (rows)
  Eigen::VectorXd scan_costs;   ///< scan mode: best criterion value at each grid point
};

/// Fits the structure to (t, y, u): t uniform (relative spacing error <= 1e-6) with at least
/// 2k + 2 samples, y and u (or empty u) of t's size, finite. Throws std::invalid_argument /
/// std::domain_error on bad arguments (naming them) and unknown optimiser names.
FitResult fit_model(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& t,
                    const Eigen::Ref<const Eigen::VectorXd>& y,
                    const Eigen::Ref<const Eigen::VectorXd>& u = Eigen::VectorXd(),
                    const FitOptions& options = {});

}  // namespace fracpp::identify
