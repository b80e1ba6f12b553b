#include "fracpp/control/optimal.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

#include <nlopt.hpp>

#include "fracpp/common/interrupt.hpp"
#include "fracpp/common/validate.hpp"
#include "fracpp/control/loop.hpp"
#include "fracpp/control/rules.hpp"
#include "fracpp/lti/laplace.hpp"
#include "format.hpp"

namespace fracpp::control {

using text::fmt;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using cd = std::complex<double>;

// lim_{s -> +inf} C(s) (the set-point response's u(0+)).
double controller_at_infinity(const FoPid& c) {
  switch (c.form) {
    case FoPidForm::parallel:
      if (c.kd != 0.0 && c.tf > 0.0 && c.mu == 1.0) return c.kp + c.kd / c.tf;
      if (c.kd != 0.0 && (c.tf == 0.0 || c.mu > 1.0)) return kInf;
      return c.kp;
    case FoPidForm::pi_power:
      return std::pow(c.kp, c.lambda);
    case FoPidForm::pd_power:
      return c.tf > 0.0 ? std::pow(c.kp + c.kd / c.tf, c.mu) : kInf;
  }
  return c.kp;
}

void require_strictly_proper_loop(const Fotf& G, const FoPid& c) {
  const double rel = FeedbackLoop(Siso(G), c).relative_order();
  if (!(rel > 0.0)) {
    throw std::invalid_argument("the loop C G must be strictly proper, got relative order " + fmt(rel) +
                                " (the plant's " + fmt(G.relative_order()) +
                                " minus the controller's growth; use a derivative filter Tf > 0)");
  }
}

bool is_fopdt(const Fotf& G) {
  try {
    static_cast<void>(fopdt_from_fotf(G));
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

struct Scales {
  double time_scale, h, t_final;
};

Scales plant_scales(const Fotf& G, double t_final) {
  if (is_fopdt(G)) {
    const Fopdt p = fopdt_from_fotf(G);
    const double ts = p.delay + p.time_scale();
    const double h = p.delay > 0.0 ? p.delay / 40.0 : p.time_scale() / 100.0;
    return {ts, h, t_final > 0.0 ? t_final : 10.0 * ts};
  }
  if (!(t_final > 0.0)) {
    throw std::invalid_argument("t_final must be > 0 for a plant that is not K exp(-L s) / (T s^alpha + 1), got " +
                                fmt(t_final));
  }
  return {t_final / 10.0, t_final / 2000.0, t_final};
}

// The criterion's integral of the error e = reference - y on the response's samples: the
// trapezoidal integrals of step_metrics() (control/loop.hpp), whose e is final_value - y.
double criterion_integral(CostCriterion c, const CostResponse& r, double reference) {
  if (!r.output.allFinite()) return kInf;
  const StepMetrics m = step_metrics(r.t, r.output, Eigen::VectorXd(), reference);
  switch (c) {
    case CostCriterion::ise: return m.ise;
    case CostCriterion::iae: return m.iae;
    case CostCriterion::itae: return m.itae;
    case CostCriterion::itse: return m.itse;
  }
  return kInf;
}

enum class Input { setpoint, load };

// e and (optionally) u of one step response on the grid [0, t...].
CostResponse response(const Fotf& G, const FoPid& C, const Eigen::VectorXd& grid, Input input, bool with_control) {
  const Eigen::Index n = grid.size();
  const bool setpoint = input == Input::setpoint;
  CostResponse r;
  r.t.resize(n + 1);
  r.t(0) = 0.0;
  r.t.tail(n) = grid;
  // f on [0, grid] with f(0+) = at_zero, by de Hoog on numerator(C, G) / (s (1 + C G)).
  auto invert = [&](auto&& numerator, double at_zero, Eigen::VectorXd* f, double* estimate) {
    auto F = [&](cd s) -> cd {
      const cd c = C.evaluate(s), g = G.evaluate(s);
      return numerator(c, g) / (s * (1.0 + c * g));
    };
    const InverseLaplaceResult res = invert_laplace(F, grid, InverseLaplaceMethod::dehoog, {}, InverseLaplaceOptions{});
    f->resize(n + 1);
    (*f)(0) = at_zero;
    f->tail(n) = res.f;
    *estimate = res.error_estimate.size() ? res.error_estimate.cwiseAbs().maxCoeff() : 0.0;
  };
  invert([&](cd, cd g) { return setpoint ? cd(1.0) : -g; }, setpoint ? 1.0 : 0.0, &r.error, &r.error_estimate);
  r.output = setpoint ? (1.0 - r.error.array()).matrix() : (-r.error).eval();
  if (with_control) {
    invert([&](cd c, cd g) { return setpoint ? c : -c * g; }, setpoint ? controller_at_infinity(C) : 0.0, &r.control,
           &r.control_error_estimate);
  }
  return r;
}

void validate_cost_options(const LoopCostOptions& o) {
  require_in_range(o.setpoint_weight, 0.0, kInf, "setpoint_weight", true);
  require_in_range(o.load_weight, 0.0, kInf, "load_weight", true);
  if (!(o.setpoint_weight + o.load_weight > 0.0)) {
    throw std::invalid_argument("setpoint_weight + load_weight must be > 0, got 0");
  }
  require_in_range(o.t_final, 0.0, kInf, "t_final", true);
}

LoopCost evaluate(const Fotf& G, const FoPid& C, const LoopCostOptions& o, const Scales& sc,
                        const Eigen::VectorXd& grid, bool with_control, bool all_responses) {
  LoopCost ev;
  const FeedbackLoop loop(Siso(G), C);
  ev.stability = loop.stability();
  const PeakGain peak = loop.peak_sensitivity(1e-6 / sc.time_scale, 1e6 / sc.time_scale, 100);
  ev.ms = peak.value;
  ev.ms_omega = peak.omega;
  if (!ev.stability.stable) {
    ev.cost = ev.setpoint_cost = ev.load_cost = kInf;
    ev.peak_effort = kInf;
    ev.message = ev.stability.message;
    return ev;
  }
  ev.cost = 0.0;
  auto add = [&](Input input, double weight, double reference, CostResponse* r, double* cost) {
    if (!(weight > 0.0 || all_responses)) return;
    *r = response(G, C, grid, input, with_control);
    *cost = criterion_integral(o.criterion, *r, reference);
    ev.cost += weight * *cost;
    ev.error_estimate = std::max(ev.error_estimate, r->error_estimate);
    if (with_control && weight > 0.0) ev.peak_effort = std::max(ev.peak_effort, r->control.cwiseAbs().maxCoeff());
  };
  add(Input::setpoint, o.setpoint_weight, 1.0, &ev.setpoint, &ev.setpoint_cost);
  add(Input::load, o.load_weight, 0.0, &ev.load, &ev.load_cost);
  ev.success = std::isfinite(ev.cost);
  ev.message = "stable; largest inversion error estimate " + fmt(ev.error_estimate);
  if (ev.error_estimate > 1e-3) ev.message += " (above 1e-3: the costs are approximate)";
  return ev;
}

}  // namespace

CostCriterion parse_cost_criterion(const std::string& name) {
  if (name == "ise") return CostCriterion::ise;
  if (name == "iae") return CostCriterion::iae;
  if (name == "itae") return CostCriterion::itae;
  if (name == "itse") return CostCriterion::itse;
  throw std::invalid_argument("criterion must be one of 'ise', 'iae', 'itae', 'itse', got '" + name + "'");
}

std::string to_string(CostCriterion c) {
  switch (c) {
    case CostCriterion::ise: return "ise";
    case CostCriterion::iae: return "iae";
    case CostCriterion::itae: return "itae";
    case CostCriterion::itse: return "itse";
  }
  return "?";
}

OptimalForm parse_optimal_form(const std::string& name) {
  if (name == "pi") return OptimalForm::pi;
  if (name == "pid") return OptimalForm::pid;
  if (name == "fopi") return OptimalForm::fopi;
  if (name == "fopid") return OptimalForm::fopid;
  throw std::invalid_argument("form must be one of 'pi', 'pid', 'fopi', 'fopid', got '" + name + "'");
}

std::string to_string(OptimalForm f) {
  switch (f) {
    case OptimalForm::pi: return "pi";
    case OptimalForm::pid: return "pid";
    case OptimalForm::fopi: return "fopi";
    case OptimalForm::fopid: return "fopid";
  }
  return "?";
}

Eigen::VectorXd cost_time_grid(double h, double t_final) {
  require_positive(h, "h");
  require_positive(t_final, "t_final");
  if (t_final / h > 1e6) throw std::invalid_argument("t_final / h must be <= 1e6, got " + fmt(t_final / h));
  std::vector<double> t;
  double tk = h;
  while (tk < t_final * (1.0 - 1e-12)) {
    t.push_back(tk);
    tk += std::max(h, 0.02 * tk);
  }
  t.push_back(t_final);
  return Eigen::Map<Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()));
}

LoopCost evaluate_loop_cost(const Fotf& G, const FoPid& C, const LoopCostOptions& o) {
  validate_cost_options(o);
  require_strictly_proper_loop(G, C);
  const Scales sc = plant_scales(G, o.t_final);
  return evaluate(G, C, o, sc, cost_time_grid(sc.h, sc.t_final), true, true);
}

namespace {

struct Candidate {
  FoPid controller;
  std::string rule;
};

std::vector<Candidate> rule_starts(const Fotf& G, OptimalForm form) {
  std::vector<Candidate> out;
  if (!is_fopdt(G)) return out;
  const Fopdt p = fopdt_from_fotf(G);
  auto add = [&](auto&& make) {
    try {
      const RuleTuning r = make();
      out.push_back({r.controller, r.rule});
    } catch (const std::domain_error&) {
    } catch (const std::invalid_argument&) {
    }
  };
  if (form == OptimalForm::pi || form == OptimalForm::fopi) {
    add([&] { return simc(p); });
    add([&] { return amigo(p, false); });
    if (form == OptimalForm::fopi) add([&] { return fmigo(p); });
  } else {
    add([&] { return amigo(p, true); });
  }
  return out;
}

// The search coordinates z in [0, 1]^d: gains on a log scale around the start, orders linear.
struct Coordinates {
  OptimalForm form;
  double sign = 1.0;
  std::vector<double> lo, hi;
  std::vector<bool> log_scale;
  double filter_ratio = 10.0;

  FoPid controller(const std::vector<double>& z) const {
    std::vector<double> p(z.size());
    for (std::size_t k = 0; k < z.size(); ++k) {
      const double zk = std::min(1.0, std::max(0.0, z[k]));
      p[k] = log_scale[k] ? lo[k] * std::pow(hi[k] / lo[k], zk) : lo[k] + zk * (hi[k] - lo[k]);
    }
    switch (form) {
      case OptimalForm::pi: return fopi(sign * p[0], sign * p[1], 1.0);
      case OptimalForm::fopi: return fopi(sign * p[0], sign * p[1], p[2]);
      case OptimalForm::pid: {
        const double tf = p[2] / p[0] / filter_ratio;
        return fopid(sign * p[0], sign * p[1], 1.0, sign * p[2], 1.0, tf);
      }
      case OptimalForm::fopid: {
        const double tf = std::pow(p[3] / p[0], 1.0 / p[4]) / filter_ratio;
        return fopid(sign * p[0], sign * p[1], p[2], sign * p[3], p[4], tf);
      }
    }
    return FoPid{};
  }

  std::vector<double> z_of(const FoPid& c) const {
    std::vector<double> p;
    p.push_back(std::abs(c.kp));
    p.push_back(std::abs(c.ki));
    if (form == OptimalForm::fopi || form == OptimalForm::fopid) p.push_back(c.lambda);
    if (form == OptimalForm::pid || form == OptimalForm::fopid) p.push_back(std::abs(c.kd));
    if (form == OptimalForm::fopid) p.push_back(c.mu);
    std::vector<double> z(p.size());
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double v = std::min(hi[k], std::max(lo[k], p[k]));
      z[k] = log_scale[k] ? std::log(v / lo[k]) / std::log(hi[k] / lo[k]) : (v - lo[k]) / (hi[k] - lo[k]);
    }
    return z;
  }
};

bool supports_constraints(const std::string& a) {
  return a == "GN_ISRES" || a == "LN_COBYLA" || a == "GN_ORIG_DIRECT" || a == "GN_ORIG_DIRECT_L" || a == "GN_AGS";
}

void validate_algorithm(const std::string& a, const char* name, char kind) {
  if (a == "none") return;
  if (static_cast<int>(nlopt_algorithm_from_string(a.c_str())) < 0) {
    throw std::invalid_argument(std::string(name) + " must be an NLopt algorithm name or 'none', got '" + a + "'");
  }
  if (a.size() < 3 || a[0] != kind || a[1] != 'N') {
    throw std::invalid_argument(std::string(name) + " must be a derivative-free " +
                                (kind == 'G' ? "global (GN_...)" : "local (LN_...)") + " algorithm, got '" + a + "'");
  }
}

}  // namespace

OptimalTuning optimize_fopid(const Fotf& G, const OptimalTuningOptions& o) {
  validate_cost_options(o.cost);
  if (o.ms_max != 0.0) require_in_range(o.ms_max, 1.0, kInf, "ms_max");
  require_in_range(o.u_max, 0.0, kInf, "u_max", true);
  if (o.max_evaluations < 20) {
    throw std::invalid_argument("max_evaluations must be >= 20, got " + std::to_string(o.max_evaluations));
  }
  require_positive(o.max_seconds, "max_seconds");
  require_in_range(o.lambda_min, 0.0, 2.0, "lambda_min");
  require_in_range(o.lambda_max, o.lambda_min, 2.0, "lambda_max", true);
  require_in_range(o.mu_min, 0.0, 1.0, "mu_min", false, true);
  require_in_range(o.mu_max, o.mu_min, 1.0, "mu_max", true, true);
  require_in_range(o.gain_range, 1.0, kInf, "gain_range");
  require_positive(o.filter_ratio, "filter_ratio");
  validate_algorithm(o.global_algorithm, "global_algorithm", 'G');
  const bool constrained = o.ms_max > 0.0 || o.u_max > 0.0;
  const std::string local_algorithm =
      o.local_algorithm == "auto" ? (constrained ? "LN_COBYLA" : "LN_BOBYQA") : o.local_algorithm;
  validate_algorithm(local_algorithm, "local_algorithm", 'L');
  if (G.relative_order() <= 0.0) {
    throw std::invalid_argument("the plant must be strictly proper, got relative order " + fmt(G.relative_order()));
  }
  const Scales sc = plant_scales(G, o.cost.t_final);
  const Eigen::VectorXd grid = cost_time_grid(sc.h, sc.t_final);
  const bool need_u = o.u_max > 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

  OptimalTuning res;
  res.t_final = sc.t_final;
  int evaluations = 0;
  auto run = [&](const FoPid& c) {
    ++evaluations;
    return evaluate(G, c, o.cost, sc, grid, need_u, false);
  };
  auto feasible = [&](const LoopCost& e) {
    return e.stability.stable && std::isfinite(e.cost) && (o.ms_max == 0.0 || e.ms <= o.ms_max) &&
           (!need_u || e.peak_effort <= o.u_max);
  };

  // The start: the best rule (or the user's controller).
  std::vector<Candidate> starts;
  if (o.has_initial) {
    starts.push_back({o.initial, "user"});
  } else {
    starts = rule_starts(G, o.form);
    if (starts.empty()) {
      throw std::invalid_argument("initial: no tuning rule applies to " + G.to_string() +
                                  " (not a FOPDT with delay > 0); pass an initial controller");
    }
  }
  Candidate start = starts.front();
  LoopCost start_eval = run(start.controller);
  // The start: feasible rules before infeasible ones, then the lowest cost.
  for (std::size_t k = 1; k < starts.size(); ++k) {
    const LoopCost e = run(starts[k].controller);
    const bool f = feasible(e), f0 = feasible(start_eval);
    if ((f && !f0) || (f == f0 && e.cost < start_eval.cost)) {
      start = starts[k];
      start_eval = e;
    }
  }
  res.initial = start.controller;
  res.initial_rule = start.rule;
  res.initial_cost = start_eval.cost;

  Coordinates co;
  co.form = o.form;
  co.filter_ratio = o.filter_ratio;
  co.sign = start.controller.kp < 0.0 ? -1.0 : 1.0;
  const double kp0 = std::abs(start.controller.kp) > 0.0 ? std::abs(start.controller.kp) : 1.0 / std::abs(G.dc_gain());
  const double ki0 = std::abs(start.controller.ki) > 0.0 ? std::abs(start.controller.ki) : kp0 / sc.time_scale;
  const double kd0 = std::abs(start.controller.kd) > 0.0 ? std::abs(start.controller.kd) : 0.1 * kp0 * sc.time_scale;
  auto add_gain = [&](double g) {
    co.lo.push_back(g / o.gain_range);
    co.hi.push_back(g * o.gain_range);
    co.log_scale.push_back(true);
  };
  auto add_order = [&](double a, double b) {
    co.lo.push_back(a);
    co.hi.push_back(b);
    co.log_scale.push_back(false);
  };
  add_gain(kp0);
  add_gain(ki0);
  if (o.form == OptimalForm::fopi || o.form == OptimalForm::fopid) add_order(o.lambda_min, o.lambda_max);
  if (o.form == OptimalForm::pid || o.form == OptimalForm::fopid) add_gain(kd0);
  if (o.form == OptimalForm::fopid) add_order(o.mu_min, o.mu_max);
  const unsigned dim = static_cast<unsigned>(co.lo.size());

  // Cached evaluation at z; the best feasible point is kept whatever the algorithm does.
  struct State {
    std::vector<double> z;
    LoopCost e;
    bool interrupted = false;
    std::string error;
  } st;
  std::vector<double> best_z = co.z_of(start.controller);
  LoopCost best_e = start_eval;
  bool have_best = false;
  {
    // The start mapped into the form (e.g. lambda = 1 for fopi) is the first candidate.
    const FoPid c = co.controller(best_z);
    best_e = run(c);
    have_best = feasible(best_e);
  }
  const double cost_scale = std::isfinite(best_e.cost) && best_e.cost > 0.0 ? best_e.cost : 1.0;
  const std::function<const LoopCost&(const double*)> at = [&](const double* z) -> const LoopCost& {
    if (!st.z.empty() && std::equal(st.z.begin(), st.z.end(), z)) return st.e;
    // NLopt maps any exception of a callback to a failure, so an interrupt (here or inside the
    // loop's simulation) is noted and rethrown after opt.optimize() returns.
    try {
      check_interrupt();
      st.z.assign(z, z + dim);
      st.e = run(co.controller(st.z));
    } catch (const Interrupted&) {
      st.z.clear();
      st.interrupted = true;
      throw nlopt::forced_stop();
    }
    if (feasible(st.e) && (!have_best || st.e.cost < best_e.cost)) {
      best_e = st.e;
      best_z = st.z;
      have_best = true;
    }
    return st.e;
  };
  const std::function<double(const LoopCost&)> violation = [&](const LoopCost& e) {
    double v = 0.0;
    if (o.ms_max > 0.0) v += std::max(0.0, e.ms / o.ms_max - 1.0);
    if (need_u) v += std::max(0.0, e.peak_effort / o.u_max - 1.0);
    return v;
  };
  struct Ctx {
    const std::function<const LoopCost&(const double*)>* at;
    const std::function<double(const LoopCost&)>* violation;
    const OptimalTuningOptions* o;
    double cost_scale;
    bool penalty;
  };
  auto objective = [](unsigned, const double* z, double*, void* data) -> double {
    auto* c = static_cast<Ctx*>(data);
    const LoopCost& e = (*c->at)(z);
    if (!e.stability.stable || !std::isfinite(e.cost)) {
      return 1e6 * c->cost_scale * (1.0 + std::abs(e.stability.closed_loop_rhp_poles));
    }
    return c->penalty ? e.cost * (1.0 + 100.0 * (*c->violation)(e)) : e.cost;
  };
  auto ms_constraint = [](unsigned, const double* z, double*, void* data) -> double {
    auto* c = static_cast<Ctx*>(data);
    const LoopCost& e = (*c->at)(z);
    return e.stability.stable ? e.ms / c->o->ms_max - 1.0 : 1.0;
  };
  auto u_constraint = [](unsigned, const double* z, double*, void* data) -> double {
    auto* c = static_cast<Ctx*>(data);
    const LoopCost& e = (*c->at)(z);
    return e.stability.stable && std::isfinite(e.peak_effort) ? e.peak_effort / c->o->u_max - 1.0 : 1.0;
  };

  nlopt::srand(o.seed);
  bool local_converged = local_algorithm == "none";
  bool budget = false;
  bool local_budget = false;
  auto phase = [&](const std::string& algorithm, int max_eval, bool is_local, std::vector<double> z) {
    if (algorithm == "none" || max_eval <= 0) return;
    const double remaining = o.max_seconds - elapsed();
    if (remaining <= 0.0) {
      budget = true;
      return;
    }
    // A local algorithm without native constraints runs inside NLopt's augmented Lagrangian
    // (AUGLAG, Birgin & Martinez 2008) when there are constraints.
    const bool auglag = is_local && constrained && !supports_constraints(algorithm);
    nlopt::opt opt(auglag ? "LN_AUGLAG" : algorithm.c_str(), dim);
    opt.set_lower_bounds(std::vector<double>(dim, 0.0));
    opt.set_upper_bounds(std::vector<double>(dim, 1.0));
    Ctx ctx{&at, &violation, &o, cost_scale, !auglag && !supports_constraints(algorithm)};
    opt.set_min_objective(objective, &ctx);
    if (!ctx.penalty) {
      if (o.ms_max > 0.0) opt.add_inequality_constraint(ms_constraint, &ctx, 0.0);
      if (need_u) opt.add_inequality_constraint(u_constraint, &ctx, 0.0);
    }
    opt.set_maxeval(max_eval);
    opt.set_maxtime(remaining);
    if (is_local) {
      opt.set_xtol_rel(1e-4);
      opt.set_ftol_rel(1e-7);
      opt.set_initial_step(std::vector<double>(dim, 0.05));
    }
    if (auglag) {
      nlopt::opt inner(algorithm.c_str(), dim);
      inner.set_xtol_rel(1e-4);
      inner.set_ftol_rel(1e-7);
      inner.set_maxeval(std::max(20, max_eval / 4));
      inner.set_initial_step(std::vector<double>(dim, 0.05));
      opt.set_local_optimizer(inner);
    }
    double f = 0.0;
    try {
      const nlopt::result r = opt.optimize(z, f);
      if (r == nlopt::MAXTIME_REACHED) budget = true;
      if (r == nlopt::MAXEVAL_REACHED || r == nlopt::MAXTIME_REACHED) {
        if (is_local) local_budget = true;
      } else if (is_local) {
        local_converged = true;
      }
    } catch (const nlopt::roundoff_limited&) {
      if (is_local) local_converged = true;
    } catch (const std::exception& e) {
      if (st.interrupted) throw Interrupted();
      st.error = e.what();
    }
    if (st.interrupted) throw Interrupted();
  };
  // Global search (half the remaining budget), then local searches from the global best and
  // from the start (a quarter each): the start's basin is often the best one (e.g. lambda = 1
  // for an FO-PI on an integer plant), which a short stochastic global phase can miss.
  const std::vector<double> start_z = co.z_of(start.controller);
  const bool has_global = o.global_algorithm != "none";
  if (has_global) {
    const int remaining_eval = o.max_evaluations - evaluations;
    phase(o.global_algorithm, local_algorithm == "none" ? remaining_eval : remaining_eval / 2, false, start_z);
    if (local_algorithm != "none") {
      phase(local_algorithm, (o.max_evaluations - evaluations) / 2, true, best_z);
      phase(local_algorithm, o.max_evaluations - evaluations, true, start_z);
    }
  } else {
    phase(local_algorithm, o.max_evaluations - evaluations, true, start_z);
  }
  if (!local_converged && local_budget) budget = true;

  res.evaluations = evaluations;
  res.seconds = elapsed();
  const LoopCost& e = best_e;
  res.controller = have_best ? co.controller(best_z) : start.controller;
  res.cost = e.cost;
  res.setpoint_cost = e.setpoint_cost;
  res.load_cost = e.load_cost;
  res.ms = e.ms;
  res.peak_effort = need_u ? e.peak_effort : evaluate(G, res.controller, o.cost, sc, grid, true, false).peak_effort;
  if (!have_best) {
    res.success = false;
    res.controller = start.controller;
    res.cost = start_eval.cost;
    res.ms = start_eval.ms;
    std::string why;
    if (!start_eval.stability.stable) why = "the start is unstable; ";
    if (o.ms_max > 0.0) why += "Ms <= " + fmt(o.ms_max) + " ";
    if (need_u) why += std::string(o.ms_max > 0.0 ? "and " : "") + "|u| <= " + fmt(o.u_max) + " ";
    res.message = "no evaluated controller was stable and met " + (why.empty() ? std::string("stability") : why) +
                  "(start: Ms = " + fmt(start_eval.ms) + ", peak |u| = " + fmt(start_eval.peak_effort) + ")";
    return res;
  }
  res.success = local_converged && !budget && st.error.empty();
  if (!st.error.empty()) {
    res.message = "NLopt stopped: " + st.error;
  } else if (budget) {
    res.message = "budget reached (" + std::to_string(evaluations) + " evaluations, " + fmt(res.seconds) +
                  " s): best feasible point returned";
  } else {
    res.message = "converged";
  }
  res.message += "; " + to_string(o.cost.criterion) + " = " + fmt(res.cost) + ", Ms = " + fmt(res.ms);
  return res;
}

}  // namespace fracpp::control
