#pragma once
// The NLopt adapter of the identify area (fit.cpp, nonlinear.cpp, relay_fopdt.cpp): one place
// that builds an nlopt::opt, runs it and reports the outcome, plus the unit-box coordinates of
// the time-domain fits. Internal header: nothing outside cpp/src/identify includes it.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace fracpp::identify {

/// True for the global searches: "pso" and the NLopt G* algorithms.
bool is_global(const std::string& name);

/// True iff NLopt knows the algorithm name (e.g. "LN_BOBYQA").
bool is_nlopt_algorithm(const std::string& name);

/// One NLopt run. Zeros mean NLopt's defaults (no limit, no tolerance). MLSL and AUGLAG get a
/// local LN_BOBYQA with xtol_rel and max(50, max_evaluations / 20) evaluations.
struct NloptSettings {
  std::string algorithm = "LN_BOBYQA";
  int max_evaluations = 0;
  double xtol_rel = 0.0;
  double ftol_rel = 0.0;
};

struct NloptOutcome {
  std::vector<double> x;          ///< NLopt's final point (also after an exception)
  double f = 0.0;                 ///< its objective value
  bool ok = false;                ///< false: NLopt threw (error says what)
  bool max_evaluations_reached = false;
  std::string error;
};

/// Minimises f over the box [lower, upper] from x0 (sizes equal).
NloptOutcome nlopt_minimize(const std::function<double(const double*)>& f, std::vector<double> x0,
                            const std::vector<double>& lower, const std::vector<double>& upper,
                            const NloptSettings& settings);

/// Coordinates of the fit optimiser: z in [0, 1] per free parameter, linear or logarithmic in p.
/// fopdt with default T bounds: the coordinate of T is the time constant tau = T^(1/alpha) in
/// seconds, which does not move with alpha (T and alpha are strongly coupled otherwise).
struct Coordinates {
  std::vector<int> free;
  Eigen::VectorXd lo, hi;
  std::vector<bool> log_scale;
  bool tau = false;
  Eigen::VectorXd to_p(const double* z, Eigen::VectorXd base) const;
  std::vector<double> to_z(Eigen::VectorXd p) const;
};

/// The parameters in `free` with hi > lo, logarithmic where lo > 0 and hi > 10 lo.
Coordinates make_coordinates(const std::vector<int>& free, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                             bool tau);

}  // namespace fracpp::identify
