#include "fracpp/identify/fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "fracpp/common/validate.hpp"
#include "model_response.hpp"
#include "optimize.hpp"

namespace fracpp::identify {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string lower_case(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string num(double v) { return detail::format_double(v); }

void check_size(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p, const char* name) {
  if (p.size() != n_params(s)) {
    throw std::invalid_argument(std::string(name) + " must have " + std::to_string(n_params(s)) +
                                " entries for structure " + structure_name(s) + ", got " +
                                std::to_string(p.size()));
  }
}

// The fit's objective.
struct Problem {
  ModelStructure s;
  const ResponseModel* model;
  Eigen::VectorXd y;
  double dt;
  Criterion criterion;
  bool profile;  // gain p[0] by linear least squares (ISE with a free gain)
  mutable int nfev = 0;

  // Criterion at p; for ISE the gain p[0] is replaced by its least-squares value (returned in
  // gain). Non-physical points and failed evaluations cost +inf.
  double cost(const Eigen::VectorXd& p, double* gain = nullptr) const {
    if (!physical_violation(s, p).empty()) return std::numeric_limits<double>::infinity();
    ++nfev;
    Eigen::VectorXd r;
    try {
      const Eigen::VectorXd u = model->unit_response(p);
      if (!u.allFinite()) return std::numeric_limits<double>::infinity();
      double K = p[0];
      if (profile) {
        const double uu = u.squaredNorm();
        if (!(uu > 0.0)) return std::numeric_limits<double>::infinity();
        K = u.dot(y) / uu;
        if (K == 0.0) K = std::numeric_limits<double>::min();
      }
      if (gain) *gain = K;
      r = y - K * u;
    } catch (const std::exception&) {
      return std::numeric_limits<double>::infinity();
    }
    const double c = criterion_value(criterion, r, dt);
    return std::isfinite(c) ? c : std::numeric_limits<double>::infinity();
  }
};

// Coordinates of the optimiser: z in [0, 1] per free parameter, linear or logarithmic in p.

struct OptimOutcome {
  Eigen::VectorXd p;
  double cost = std::numeric_limits<double>::infinity();
  std::string note;
};


OptimOutcome optimise(const Problem& prob, const Coordinates& co, const Eigen::VectorXd& start,
                      const std::string& name, const FitOptions& opt) {
  OptimOutcome out;
  out.p = start;
  const Eigen::Index d = static_cast<Eigen::Index>(co.free.size());
  auto eval = [&](const double* z) {
    Eigen::VectorXd p = co.to_p(z, start);
    double K = p[0];
    const double c = prob.cost(p, &K);
    if (prob.profile) p[0] = K;
    if (c < out.cost) {
      out.cost = c;
      out.p = p;
    }
    return c;
  };
  if (d == 0) {
    eval(nullptr);
    return out;
  }
  std::vector<double> z0 = co.to_z(start);
  const int maxeval = opt.max_evaluations > 0 ? opt.max_evaluations : (is_global(name) ? 4000 : 400);
  if (name == "pso") {
    PsoOptions po = opt.pso;
    po.iterations = std::max(1, std::min(po.iterations, maxeval / std::max(1, po.particles)));
    const Eigen::VectorXd lo = Eigen::VectorXd::Zero(d), hi = Eigen::VectorXd::Ones(d);
    const Eigen::Map<const Eigen::VectorXd> zs(z0.data(), d);
    const PsoResult r = levy_pso([&](const Eigen::VectorXd& z) { return eval(z.data()); }, lo, hi, zs, po);
    out.note = r.message;
    return out;
  }
  // Infinite costs would derail NLopt's local models: a large finite penalty instead.
  const std::function<double(const double*)> f = [&](const double* z) {
    const double c = eval(z);
    return std::isfinite(c) ? c : 1e30;
  };
  NloptSettings settings;
  settings.algorithm = name;
  settings.max_evaluations = maxeval;
  settings.xtol_rel = opt.xtol_rel;
  settings.ftol_rel = 1e-12;
  const std::vector<double> lo(static_cast<std::size_t>(d), 0.0), hi(static_cast<std::size_t>(d), 1.0);
  const NloptOutcome r = nlopt_minimize(f, z0, lo, hi, settings);
  if (r.ok) {
    out.note = r.max_evaluations_reached ? "evaluation limit reached" : "converged";
  } else {
    out.note = "optimiser stopped: " + r.error;
  }
  return out;
}

void check_uniform(const Eigen::Ref<const Eigen::VectorXd>& t, double& dt) {
  require_all_finite(t.data(), t.data() + t.size(), "t");
  dt = (t[t.size() - 1] - t[0]) / static_cast<double>(t.size() - 1);
  if (!(dt > 0.0)) throw std::invalid_argument("t must be increasing");
  for (Eigen::Index i = 1; i < t.size(); ++i) {
    if (std::abs(t[i] - t[i - 1] - dt) > 1e-6 * dt) {
      throw std::invalid_argument("t must be uniformly spaced (sample " + std::to_string(i) + " is off the grid)");
    }
  }
}

// Default bounds and start from the data (step-test heuristics: gain from the final value, delay
// from the first visible change, time constant from the 63 % point).
void default_bounds(ModelStructure s, const Eigen::VectorXd& y, const Eigen::VectorXd& u, double dt,
                    Eigen::VectorXd& lo, Eigen::VectorXd& hi, Eigen::VectorXd& x0) {
  const Eigen::Index n = y.size();
  const double span = dt * static_cast<double>(n - 1);
  const Eigen::Index tail = std::max<Eigen::Index>(1, n / 20);
  const double yend = y.tail(tail).mean();
  const double uend = u.size() ? u.tail(tail).mean() : 1.0;
  const double umax = u.size() ? u.cwiseAbs().maxCoeff() : 1.0;
  const double ymax = y.cwiseAbs().maxCoeff();
  double K0 = (uend != 0.0 && yend != 0.0) ? yend / uend : (umax > 0 ? ymax / umax : 1.0);
  if (!(std::abs(K0) > 0.0) || !std::isfinite(K0)) K0 = 1.0;
  const double Kmax = 100.0 * std::max(std::abs(K0), (umax > 0 ? ymax / umax : 1.0));
  // Delay and 63 % time from the step-like record.
  double L0 = 0.0, t63 = 0.1 * span;
  bool step_like = u.size() == 0;
  if (u.size() != 0) step_like = (u.array() == u[0]).all();
  if (step_like && yend != 0.0) {
    bool seen = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double frac = y[i] / yend;
      if (!seen && frac > 0.05) {
        L0 = std::max(0.0, (static_cast<double>(i) - 1.0) * dt);
        seen = true;
      }
      if (frac > 0.632) {
        t63 = static_cast<double>(i) * dt;
        break;
      }
    }
  }
  const double tc = std::max(t63 - L0, 2.0 * dt);
  switch (s) {
    case ModelStructure::fopdt:
      lo.resize(4);
      hi.resize(4);
      x0.resize(4);
      lo << -Kmax, 1e-4 * std::pow(dt, 1.0), 0.05, 0.0;
      hi << Kmax, 1e4 * std::max(1.0, std::pow(span, 2.0)), 1.95, 0.5 * span;
      x0 << K0, tc, 1.0, L0;
      break;
    case ModelStructure::inverse_response:
      lo.resize(6);
      hi.resize(6);
      x0.resize(6);
      lo << -Kmax, 1e-4 * dt, 0.05, 1e-4 * dt * dt, 1e-4 * dt, 0.1;
      hi << Kmax, 1e2 * std::max(1.0, span), 1.9, 1e4 * std::max(1.0, span * span), 1e3 * std::max(1.0, span), 1.0;
      x0 << K0, 0.5 * tc, 0.5, tc * tc / 4.0, tc, 0.9;
      break;
    case ModelStructure::two_order:
      lo.resize(6);
      hi.resize(6);
      x0.resize(6);
      lo << -Kmax, 1e-4 * dt * dt, 0.2, 1e-4 * dt, 0.05, 0.0;
      hi << Kmax, 1e4 * std::max(1.0, span * span), 1.95, 1e3 * std::max(1.0, span), 1.5, 0.5 * span;
      x0 << K0, tc * tc / 4.0, 1.5, tc, 0.8, L0;
      break;
  }
  if (!(std::abs(x0[0]) > 0.0)) x0[0] = 1.0;
}

Eigen::MatrixXd default_grid(ModelStructure s) {
  if (s == ModelStructure::fopdt) {
    Eigen::MatrixXd g(37, 1);
    for (int i = 0; i < 37; ++i) g(i, 0) = 0.1 + 0.05 * i;
    return g;
  }
  std::vector<std::pair<double, double>> pts;
  if (s == ModelStructure::inverse_response) {
    for (int a = 2; a <= 10; ++a)
      for (int b = 1; b < 2 * a && b <= 19; ++b) pts.emplace_back(0.1 * b, 0.1 * a);  // (beta, alpha)
  } else {
    for (int a2 = 2; a2 <= 19; ++a2)
      for (int a1 = 1; a1 < a2 && a1 <= 15; ++a1) pts.emplace_back(0.1 * a2, 0.1 * a1);  // (alpha2, alpha1)
  }
  Eigen::MatrixXd g(static_cast<Eigen::Index>(pts.size()), 2);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    g(static_cast<Eigen::Index>(i), 0) = pts[i].first;
    g(static_cast<Eigen::Index>(i), 1) = pts[i].second;
  }
  return g;
}

}  // namespace

ModelStructure parse_structure(const std::string& name) {
  const std::string n = lower_case(name);
  if (n == "fopdt") return ModelStructure::fopdt;
  if (n == "inverse_response") return ModelStructure::inverse_response;
  if (n == "two_order") return ModelStructure::two_order;
  throw std::invalid_argument("structure must be 'fopdt', 'inverse_response' or 'two_order', got '" + name + "'");
}

std::string structure_name(ModelStructure s) {
  switch (s) {
    case ModelStructure::fopdt: return "fopdt";
    case ModelStructure::inverse_response: return "inverse_response";
    case ModelStructure::two_order: return "two_order";
  }
  return "";
}

Criterion parse_criterion(const std::string& name) {
  const std::string n = lower_case(name);
  if (n == "ise") return Criterion::ise;
  if (n == "iae") return Criterion::iae;
  if (n == "itae") return Criterion::itae;
  throw std::invalid_argument("criterion must be 'ise', 'iae' or 'itae', got '" + name + "'");
}

std::string criterion_name(Criterion c) {
  switch (c) {
    case Criterion::ise: return "ise";
    case Criterion::iae: return "iae";
    case Criterion::itae: return "itae";
  }
  return "";
}

std::vector<std::string> parameter_names(ModelStructure s) {
  switch (s) {
    case ModelStructure::fopdt: return {"K", "T", "alpha", "L"};
    case ModelStructure::inverse_response: return {"K", "b", "beta", "a2", "a1", "alpha"};
    case ModelStructure::two_order: return {"b0", "a2", "alpha2", "a1", "alpha1", "L"};
  }
  return {};
}

std::vector<int> order_indices(ModelStructure s) {
  switch (s) {
    case ModelStructure::fopdt: return {2};
    case ModelStructure::inverse_response: return {2, 5};
    case ModelStructure::two_order: return {2, 4};
  }
  return {};
}

std::string physical_violation(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p) {
  check_size(s, p, "p");
  const std::vector<std::string> names = parameter_names(s);
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p[i])) return names[static_cast<std::size_t>(i)] + " must be finite, got " + num(p[i]);
  }
  if (p[0] == 0.0) return names[0] + " must be non-zero";
  switch (s) {
    case ModelStructure::fopdt:
      if (!(p[1] > 0.0)) return "T must be > 0, got " + num(p[1]);
      if (!(p[2] > 0.0 && p[2] < 2.0)) return "alpha must be in (0, 2), got " + num(p[2]);
      if (!(p[3] >= 0.0)) return "L must be >= 0, got " + num(p[3]);
      break;
    case ModelStructure::inverse_response:
      if (!(p[1] >= 0.0)) return "b must be >= 0, got " + num(p[1]);
      if (!(p[5] > 0.0 && p[5] <= 1.0)) return "alpha must be in (0, 1] (2 alpha <= 2), got " + num(p[5]);
      if (!(p[2] > 0.0 && p[2] < 2.0 * p[5]))
        return "beta must be in (0, 2 alpha) = (0, " + num(2.0 * p[5]) + "), got " + num(p[2]);
      if (!(p[3] > 0.0)) return "a2 must be > 0, got " + num(p[3]);
      if (!(p[4] >= 0.0)) return "a1 must be >= 0, got " + num(p[4]);
      break;
    case ModelStructure::two_order:
      if (!(p[1] > 0.0)) return "a2 must be > 0, got " + num(p[1]);
      if (!(p[3] >= 0.0)) return "a1 must be >= 0, got " + num(p[3]);
      if (!(p[2] > 0.0 && p[2] < 2.0)) return "alpha2 must be in (0, 2), got " + num(p[2]);
      if (!(p[4] > 0.0 && p[4] < p[2]))
        return "alpha1 must be in (0, alpha2) = (0, " + num(p[2]) + "), got " + num(p[4]);
      if (!(p[5] >= 0.0)) return "L must be >= 0, got " + num(p[5]);
      break;
  }
  return "";
}

Fotf model_fotf(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p) {
  const std::string why = physical_violation(s, p);
  if (!why.empty()) throw std::domain_error(why);
  switch (s) {
    case ModelStructure::fopdt: {
      Eigen::VectorXd dc(2), de(2);
      dc << p[1], 1.0;
      de << p[2], 0.0;
      return Fotf(Eigen::VectorXd::Constant(1, p[0]), Eigen::VectorXd::Zero(1), dc, de, p[3]);
    }
    case ModelStructure::inverse_response: {
      Eigen::VectorXd nc(2), ne(2), dc(3), de(3);
      nc << -p[0] * p[1], p[0];
      ne << p[2], 0.0;
      dc << p[3], p[4], 1.0;
      de << 2.0 * p[5], p[5], 0.0;
      return Fotf(nc, ne, dc, de, 0.0);
    }
    case ModelStructure::two_order: {
      Eigen::VectorXd dc(3), de(3);
      dc << p[1], p[3], 1.0;
      de << p[2], p[4], 0.0;
      return Fotf(Eigen::VectorXd::Constant(1, p[0]), Eigen::VectorXd::Zero(1), dc, de, p[5]);
    }
  }
  throw std::logic_error("unknown structure");
}


double criterion_value(Criterion c, const Eigen::Ref<const Eigen::VectorXd>& r, double dt) {
  switch (c) {
    case Criterion::ise: return r.squaredNorm() * dt;
    case Criterion::iae: return r.cwiseAbs().sum() * dt;
    case Criterion::itae: {
      double acc = 0.0;
      for (Eigen::Index i = 0; i < r.size(); ++i) acc += static_cast<double>(i) * dt * std::abs(r[i]);
      return acc * dt;
    }
  }
  return 0.0;
}

double aic(double sse, Eigen::Index n, int k) {
  if (n < 1) throw std::invalid_argument("n must be >= 1, got " + std::to_string(n));
  if (k < 0) throw std::invalid_argument("k must be >= 0, got " + std::to_string(k));
  require_positive(sse, "sse");
  const double nn = static_cast<double>(n);
  return 2.0 * k + nn * std::log(2.0 * kPi * sse / nn) + nn;
}


// The steps of fit_model().

namespace {

// Step 1: argument checks; returns the sample spacing.
double validate_fit(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& t,
                    const Eigen::Ref<const Eigen::VectorXd>& y, const Eigen::Ref<const Eigen::VectorXd>& u,
                    const FitOptions& options) {
  const int k = n_params(s);
  if (t.size() < 2 * k + 2)
    throw std::invalid_argument("t must have at least " + std::to_string(2 * k + 2) + " samples, got " +
                                std::to_string(t.size()));
  if (y.size() != t.size()) throw std::invalid_argument("y must have the size of t");
  if (u.size() != 0 && u.size() != t.size()) throw std::invalid_argument("u must be empty or have the size of t");
  require_all_finite(y.data(), y.data() + y.size(), "y");
  require_all_finite(u.data(), u.data() + u.size(), "u");
  double dt = 0.0;
  check_uniform(t, dt);
  if (options.method != "scan" && options.method != "joint")
    throw std::invalid_argument("method must be 'scan' or 'joint', got '" + options.method + "'");
  if (options.optimizer != "pso" && !is_nlopt_algorithm(options.optimizer))
    throw std::invalid_argument("optimizer must be 'pso' or an NLopt algorithm name such as 'LN_BOBYQA', got '" +
                                options.optimizer + "'");
  if (options.optimizer.rfind("LD_", 0) == 0 || options.optimizer.rfind("GD_", 0) == 0)
    throw std::invalid_argument("optimizer must be derivative-free (LN_*, GN_*, G_MLSL*, or 'pso'), got '" +
                                options.optimizer + "'");
  if (options.max_evaluations < 0) throw std::invalid_argument("max_evaluations must be >= 0");
  require_in_range(options.xtol_rel, 0.0, 1.0, "xtol_rel", false, true);
  return dt;
}

struct Bounds {
  Eigen::VectorXd lo, hi, x0;
  bool tau = false;  // fopdt: optimise the time constant T^(1/alpha) instead of T
};

// Step 2: the data's default bounds and start, overridden by the caller's (NaN keeps a default).
Bounds fit_bounds(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& y,
                  const Eigen::Ref<const Eigen::VectorXd>& u, double dt, const FitOptions& options) {
  const int k = n_params(s);
  Bounds b;
  default_bounds(s, y, u, dt, b.lo, b.hi, b.x0);
  auto take = [&](const Eigen::VectorXd& v, Eigen::VectorXd& dst, const char* name) {
    if (v.size() == 0) return;
    if (v.size() != k)
      throw std::invalid_argument(std::string(name) + " must be empty or have " + std::to_string(k) + " entries");
    for (int i = 0; i < k; ++i) {
      if (std::isnan(v[i])) continue;  // NaN: keep the default of this entry
      require_finite(v[i], name);
      dst[i] = v[i];
    }
  };
  // fopdt without user bounds on T: optimise tau = T^(1/alpha) in [dt / 20, 20 span].
  const auto given = [&](const Eigen::VectorXd& v) { return v.size() != 0 && !std::isnan(v[1]); };
  b.tau = s == ModelStructure::fopdt && !given(options.lower) && !given(options.upper);
  if (b.tau) {
    b.lo[1] = dt / 20.0;
    b.hi[1] = 20.0 * dt * static_cast<double>(t.size() - 1);
  }
  take(options.lower, b.lo, "lower");
  take(options.upper, b.hi, "upper");
  take(options.initial, b.x0, "initial");
  for (int i = 0; i < k; ++i) {
    if (b.lo[i] > b.hi[i])
      throw std::invalid_argument("lower must be <= upper element-wise (entry " + std::to_string(i) + ")");
    if (!(b.tau && i == 1)) b.x0[i] = std::min(b.hi[i], std::max(b.lo[i], b.x0[i]));
  }
  if (b.tau && b.x0[1] > 0.0 && b.x0[2] > 0.0) {
    const double tc = std::min(b.hi[1], std::max(b.lo[1], std::pow(b.x0[1], 1.0 / b.x0[2])));
    b.x0[1] = std::pow(tc, b.x0[2]);
  }
  return b;
}

// Step 3: IAE and ITAE cannot profile the gain: start them from the ISE fit, with the gain
// searched within a factor 4 of its ISE value (unless the caller bounded it). Returns the ISE
// fit's evaluations (0 when there was none).
int ise_start(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& y,
              const Eigen::Ref<const Eigen::VectorXd>& u, const FitOptions& options, Bounds& b) {
  if (options.criterion == Criterion::ise || options.initial.size() != 0) return 0;
  FitOptions pre = options;
  pre.criterion = Criterion::ise;
  pre.method = "joint";
  pre.optimizer = "LN_BOBYQA";
  pre.max_evaluations = 0;
  const FitResult r0 = fit_model(s, t, y, u, pre);
  if (r0.success) {
    b.x0 = r0.params;
    const bool k_given = (options.lower.size() && !std::isnan(options.lower[0])) ||
                         (options.upper.size() && !std::isnan(options.upper[0]));
    if (!k_given) {
      b.lo[0] = b.x0[0] > 0 ? b.x0[0] / 4.0 : 4.0 * b.x0[0];
      b.hi[0] = b.x0[0] > 0 ? 4.0 * b.x0[0] : b.x0[0] / 4.0;
    }
  }
  return r0.nfev;
}

std::vector<int> without(std::vector<int> v, const std::vector<int>& drop) {
  v.erase(std::remove_if(v.begin(), v.end(), [&](int i) { return std::find(drop.begin(), drop.end(), i) != drop.end(); }),
          v.end());
  return v;
}

// The best outcome so far over the searches.
struct Best {
  Eigen::VectorXd p;
  double cost = std::numeric_limits<double>::infinity();
  std::string note;
  void consider(const OptimOutcome& o) {
    if (o.cost < cost) {
      cost = o.cost;
      p = o.p;
      note = o.note;
    }
  }
};

// Step 4a: the orders on a grid, the other parameters (nongain minus the orders) optimised at
// each grid point; records the grid and its costs in res.
void scan_search(ModelStructure s, const Problem& prob, const Bounds& b, const std::vector<int>& nongain,
                 const FitOptions& options, FitResult& res, Best& best) {
  const std::vector<int> orders = order_indices(s);
  Eigen::MatrixXd grid = options.order_grid.size() ? options.order_grid : default_grid(s);
  if (grid.cols() != static_cast<Eigen::Index>(orders.size()))
    throw std::invalid_argument("order_grid must have " + std::to_string(orders.size()) + " column(s) (" +
                                res.names[static_cast<std::size_t>(orders[0])] +
                                (orders.size() > 1 ? ", " + res.names[static_cast<std::size_t>(orders[1])] : std::string()) +
                                ")");
  if (grid.rows() < 1) throw std::invalid_argument("order_grid must have at least one row");
  require_all_finite(grid.data(), grid.data() + grid.size(), "order_grid");
  res.scan_orders = grid;
  res.scan_costs = Eigen::VectorXd::Constant(grid.rows(), std::numeric_limits<double>::infinity());
  const Coordinates co = make_coordinates(without(nongain, orders), b.lo, b.hi, b.tau);
  // A global search per grid point is affordable only with a small budget.
  FitOptions per_point = options;
  if (per_point.max_evaluations == 0 && is_global(options.optimizer)) per_point.max_evaluations = 400;
  Eigen::VectorXd warm = b.x0;
  for (Eigen::Index g = 0; g < grid.rows(); ++g) {
    Eigen::VectorXd start = warm;
    for (std::size_t j = 0; j < orders.size(); ++j) start[orders[j]] = grid(g, static_cast<Eigen::Index>(j));
    // Each order starts from the previous order's optimum (the optimum moves smoothly with
    // the order), or from the data heuristic when that is better.
    Eigen::VectorXd start2 = b.x0;
    for (std::size_t j = 0; j < orders.size(); ++j) start2[orders[j]] = grid(g, static_cast<Eigen::Index>(j));
    if (prob.cost(start2) < prob.cost(start)) start = start2;
    const OptimOutcome a = optimise(prob, co, start, options.optimizer, per_point);
    res.scan_costs[g] = a.cost;
    if (std::isfinite(a.cost)) warm = a.p;
    best.consider(a);
  }
}

// Step 4b: all parameters together, from the start and (local optimisers) from the alternative
// starts the structure needs.
void joint_search(ModelStructure s, const Problem& prob, const Bounds& b, const std::vector<int>& nongain,
                  const FitOptions& options, Best& best) {
  const Coordinates co = make_coordinates(nongain, b.lo, b.hi, b.tau);
  best.consider(optimise(prob, co, b.x0, options.optimizer, options));
  // A local optimiser also starts without delay (the record's heuristics can mislead it,
  // e.g. a periodic input where a delay of one period fits all but the first period).
  const int delay_index = s == ModelStructure::fopdt ? 3 : s == ModelStructure::two_order ? 5 : -1;
  if (!is_global(options.optimizer) && delay_index >= 0 && options.initial.size() == 0 &&
      b.x0[delay_index] != b.lo[delay_index]) {
    Eigen::VectorXd x1 = b.x0;
    x1[delay_index] = b.lo[delay_index];
    best.consider(optimise(prob, co, x1, options.optimizer, options));
  }
  // The inverse-response surface has several valleys: a second start at lower orders.
  if (!is_global(options.optimizer) && s == ModelStructure::inverse_response && options.initial.size() == 0) {
    Eigen::VectorXd x1 = b.x0;
    x1[5] = std::min(b.hi[5], std::max(b.lo[5], 0.6));
    x1[2] = std::min(b.hi[2], std::max(b.lo[2], 0.5 * x1[5]));
    best.consider(optimise(prob, co, x1, options.optimizer, options));
  }
}

// Step 4c: all parameters jointly with LN_BOBYQA from the best point (and, after an ISE start,
// from it too: IAE / ITAE weigh the onset little, so their surfaces are flat along the delay).
void polish_search(const Problem& prob, const Bounds& b, const std::vector<int>& nongain, const FitOptions& options,
                   bool from_ise_start, Best& best) {
  if (!options.polish || !std::isfinite(best.cost)) return;
  const Coordinates co = make_coordinates(nongain, b.lo, b.hi, b.tau);
  best.consider(optimise(prob, co, best.p, "LN_BOBYQA", options));
  if (from_ise_start) best.consider(optimise(prob, co, b.x0, "LN_BOBYQA", options));
}

// Step 5: the fitted response, figures of merit and the message (parameters pinned at a bound
// usually mean the structure or the bounds do not fit the data).
void assemble_result(ModelStructure s, const ResponseModel& model, const Eigen::Ref<const Eigen::VectorXd>& y, double dt,
                     const Bounds& b, const FitOptions& options, const Best& best, FitResult& res) {
  const int k = n_params(s);
  res.params = best.p;
  const std::string why = physical_violation(s, best.p);
  if (!std::isfinite(best.cost) || !why.empty()) {
    res.success = false;
    res.message = why.empty() ? "no physically meaningful parameters within the bounds gave a finite cost"
                              : "rejected: " + why;
    res.cost = std::numeric_limits<double>::infinity();
    return;
  }
  res.fitted = best.p[0] * model.unit_response(best.p);
  res.cost = criterion_value(options.criterion, y - res.fitted, dt);
  res.sse = (y - res.fitted).squaredNorm();
  res.aic = aic(std::max(res.sse, std::numeric_limits<double>::min()), y.size(), k);
  res.success = true;
  std::ostringstream msg;
  msg << (best.note.empty() ? "converged" : best.note);
  for (int i = 0; i < k; ++i) {
    bool at = false;
    if (b.hi[i] > b.lo[i]) {
      const std::vector<double> z = make_coordinates({i}, b.lo, b.hi, b.tau).to_z(best.p);
      at = z[0] <= 1e-6 || z[0] >= 1.0 - 1e-6;
    }
    if (at && !(i == 3 && s == ModelStructure::fopdt && best.p[i] == 0.0) &&
        !(i == 5 && s == ModelStructure::two_order && best.p[i] == 0.0))
      msg << "; " << res.names[static_cast<std::size_t>(i)] << " at its bound";
  }
  res.message = msg.str();
}

}  // namespace

FitResult fit_model(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& t,
                    const Eigen::Ref<const Eigen::VectorXd>& y, const Eigen::Ref<const Eigen::VectorXd>& u,
                    const FitOptions& options) {
  const auto start_clock = std::chrono::steady_clock::now();
  const double dt = validate_fit(s, t, y, u, options);
  Bounds b = fit_bounds(s, t, y, u, dt, options);
  const int pre_nfev = ise_start(s, t, y, u, options, b);

  FitResult res;
  res.structure = s;
  res.names = parameter_names(s);
  const Eigen::VectorXd uvec = u;
  const ResponseModel model(s, dt, t.size(), uvec);
  // Gain: profiled (ISE) or free; the bounds of p[0] keep the sign region requested.
  const bool profile = options.criterion == Criterion::ise && b.hi[0] > b.lo[0];
  Problem prob{s, &model, y, dt, options.criterion, profile};
  const int k = n_params(s);
  std::vector<int> all(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) all[static_cast<std::size_t>(i)] = i;
  const std::vector<int> nongain = profile ? without(all, {0}) : all;

  Best best;
  best.p = b.x0;
  if (options.method == "scan") {
    scan_search(s, prob, b, nongain, options, res, best);
  } else {
    joint_search(s, prob, b, nongain, options, best);
  }
  polish_search(prob, b, nongain, options, pre_nfev > 0, best);

  res.nfev = prob.nfev + pre_nfev;
  assemble_result(s, model, y, dt, b, options, best, res);
  res.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_clock).count();
  return res;
}

}  // namespace fracpp::identify
