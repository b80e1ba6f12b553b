#include "fracpp/identify/relay_fopdt.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>


#include "fracpp/common/brent.hpp"
#include "fracpp/common/validate.hpp"
#include "optimize.hpp"

namespace fracpp {

namespace {
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Golden-section minimisation on [a, b].
double golden_min(const std::function<double(double)>& f, double a, double b, double tol) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = f(x1), f2 = f(x2);
  while (b - a > tol) {
    if (f1 < f2) {
      b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = f(x1);
    } else {
      a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = f(x2);
    }
  }
  return 0.5 * (a + b);
}

void finish_estimate(FopdtEstimate& r) {
  double s = 0.0;
  for (const auto& p : r.points) {
    const cd m = fopdt_response(r.K, r.T, r.alpha, r.L, p.omega);
    s += std::norm((m - p.g) / p.g);
  }
  r.residual = r.points.empty() ? 0.0 : std::sqrt(s / static_cast<double>(r.points.size()));
}

bool physical(FopdtEstimate& r) {
  if (!(std::isfinite(r.T) && r.T > 0.0)) {
    r.message = "no physically meaningful fit: T = " + fmt(r.T);
    return false;
  }
  if (!(r.alpha > 0.0 && r.alpha < 2.0)) {
    r.message = "no physically meaningful fit: alpha = " + fmt(r.alpha) + " outside (0, 2)";
    return false;
  }
  if (!(std::isfinite(r.L) && r.L >= 0.0)) {
    r.message = "no physically meaningful fit: negative delay L = " + fmt(r.L);
    return false;
  }
  return true;
}
}  // namespace

cd fopdt_response(double K, double T, double alpha, double L, double omega) {
  // dissertation eq. 3.62
  const cd jw_a = std::polar(std::pow(omega, alpha), alpha * kPi / 2.0);
  return K * std::polar(1.0, -L * omega) / (T * jw_a + 1.0);
}

double lagging_phase(cd g) {
  double ph = std::arg(g);
  if (ph > 0.0) ph -= 2.0 * kPi;
  return ph;
}

double fopdt_time_constant(double K, double alpha, const FrequencyPoint& p) {
  // dissertation eq. 3.67
  const double r2 = std::norm(K / p.g);
  if (!(r2 > 1.0)) return kNaN;
  const double c = std::cos(alpha * kPi / 2.0);
  return (-c + std::sqrt(c * c + r2 - 1.0)) / std::pow(p.omega, alpha);
}

double fopdt_delay(double T, double alpha, const FrequencyPoint& p) {
  // dissertation eq. 3.68
  const double x = T * std::pow(p.omega, alpha);
  const double lag = std::atan2(x * std::sin(alpha * kPi / 2.0), x * std::cos(alpha * kPi / 2.0) + 1.0);
  return -(lagging_phase(p.g) + lag) / p.omega;
}

FopdtEstimate fopdt_from_points(double K, const std::vector<FrequencyPoint>& points, double fixed_alpha) {
  require_finite(K, "K");
  if (K == 0.0) throw std::invalid_argument("K must be non-zero");
  require_finite(fixed_alpha, "fixed_alpha");
  if (fixed_alpha != 0.0) require_in_range(fixed_alpha, 0.0, 2.0, "fixed_alpha");
  const std::size_t need = fixed_alpha > 0.0 ? 1 : 2;
  if (points.size() < need) {
    throw std::invalid_argument("points must hold at least " + std::to_string(need) + " frequency points, got " +
                                std::to_string(points.size()));
  }
  FopdtEstimate r;
  const double sgn = K < 0.0 ? -1.0 : 1.0;
  std::vector<FrequencyPoint> pts = points;
  for (auto& p : pts) {
    require_positive(p.omega, "omega");
    if (!(std::isfinite(p.g.real()) && std::isfinite(p.g.imag())) || p.g == 0.0) {
      throw std::invalid_argument("each point's G must be finite and non-zero");
    }
    p.g *= sgn;  // a negative gain is a phase of pi: work with -G and |K|
  }
  const double k = std::abs(K);
  r.K = K;
  r.points = points;
  for (const auto& p : pts) {
    if (!(std::abs(p.g) < k)) {
      r.message = "|G(j w)| = " + fmt(std::abs(p.g)) + " at w = " + fmt(p.omega) + " is not below |K| = " + fmt(k) +
                  ": no FOPDT fits (K too small?)";
      return r;
    }
  }
  auto delays_for = [&](double T, double alpha) {
    Eigen::VectorXd d(static_cast<Eigen::Index>(pts.size()));
    for (std::size_t i = 0; i < pts.size(); ++i) d(static_cast<Eigen::Index>(i)) = fopdt_delay(T, alpha, pts[i]);
    return d;
  };
  auto log_ts = [&](double alpha) {
    Eigen::VectorXd v(static_cast<Eigen::Index>(pts.size()));
    for (std::size_t i = 0; i < pts.size(); ++i) v(static_cast<Eigen::Index>(i)) = std::log(fopdt_time_constant(k, alpha, pts[i]));
    return v;
  };
  std::vector<double> candidates;
  if (fixed_alpha > 0.0) {
    candidates.push_back(fixed_alpha);
  } else {
    const int n_grid = 400;
    std::vector<double> grid(n_grid), val(n_grid);
    for (int i = 0; i < n_grid; ++i) grid[static_cast<std::size_t>(i)] = 0.0025 + (1.995 / (n_grid - 1)) * i;
    if (pts.size() == 2) {
      auto f = [&](double a) { const Eigen::VectorXd v = log_ts(a); return v(0) - v(1); };
      for (int i = 0; i < n_grid; ++i) val[static_cast<std::size_t>(i)] = f(grid[static_cast<std::size_t>(i)]);
      for (std::size_t i = 0; i + 1 < grid.size(); ++i) {
        const double fa = val[i], fb = val[i + 1];
        if (fa == 0.0) candidates.push_back(grid[i]);
        else if ((fa < 0.0) != (fb < 0.0) && fb != 0.0)
          candidates.push_back(detail::brent_root(f, grid[i], grid[i + 1], fa, fb, 1e-13));
      }
    } else {
      auto v = [&](double a) {
        const Eigen::VectorXd l = log_ts(a);
        return (l.array() - l.mean()).square().sum();
      };
      for (int i = 0; i < n_grid; ++i) val[static_cast<std::size_t>(i)] = v(grid[static_cast<std::size_t>(i)]);
      for (int i = 1; i + 1 < n_grid; ++i) {
        const auto s = static_cast<std::size_t>(i);
        if (val[s] <= val[s - 1] && val[s] <= val[s + 1]) candidates.push_back(golden_min(v, grid[s - 1], grid[s + 1], 1e-12));
      }
    }
    if (candidates.empty()) {
      r.message = "no fractional order in (0, 2) reconciles the magnitudes of the frequency points (eqs. 3.71-3.72)";
      return r;
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (double a : candidates) {
    const double T = std::exp(log_ts(a).mean());
    const Eigen::VectorXd d = delays_for(T, a);
    const double spread = d.size() > 1 ? d.maxCoeff() - d.minCoeff() : 0.0;
    const double penalty = spread + (d.minCoeff() < 0.0 ? 1e6 * -d.minCoeff() : 0.0);
    if (penalty < best) {
      best = penalty;
      r.alpha = a;
      r.T = T;
      r.delays = d;
      r.L = d.mean();
    }
  }
  finish_estimate(r);
  if (!physical(r)) return r;
  r.success = true;
  r.message = candidates.size() > 1 ? std::to_string(candidates.size()) + " roots in alpha; kept the one whose delays agree best"
                                    : "solved";
  return r;
}

FopdtEstimate refine_fopdt(const FopdtEstimate& initial, const std::vector<LimitCycle>& cycles,
                           const std::vector<bool>& biased, const FopdtRefineOptions& o) {
  if (cycles.size() != biased.size()) throw std::invalid_argument("cycles and biased must have the same length");
  if (cycles.empty()) throw std::invalid_argument("cycles must not be empty");
  if (o.max_evaluations < 10) throw std::invalid_argument("max_evaluations must be >= 10");
  require_positive(o.xtol, "xtol");
  if (o.n_harmonics < 1) throw std::invalid_argument("n_harmonics must be >= 1");
  if (o.fixed_alpha != 0.0) require_in_range(o.fixed_alpha, 0.0, 2.0, "fixed_alpha");
  require_finite(initial.K, "initial K");
  if (initial.K == 0.0) throw std::invalid_argument("initial K must be non-zero");
  require_positive(initial.T, "initial T");
  require_in_range(initial.alpha, 0.0, 2.0, "initial alpha");
  require_finite(initial.L, "initial L");
  for (const auto& c : cycles) {
    if (!c.success) throw std::invalid_argument("every cycle must be a successful limit cycle");
  }
  const double sgn = initial.K < 0.0 ? -1.0 : 1.0;
  const bool fix = o.fixed_alpha > 0.0;
  double pmax = 0.0;
  for (const auto& c : cycles) pmax = std::max(pmax, c.period);

  struct Term { double omega; cd u, y; double w; };
  std::vector<Term> terms;
  std::vector<std::pair<double, double>> dc;  // (u0, y0) / weight
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    const auto& c = cycles[i];
    const int kmax = std::min<int>(o.n_harmonics, static_cast<int>(c.u_harmonics.size()) - 1);
    const double u1 = std::abs(c.u_harmonics(1)), w = 1.0 / std::norm(c.y_harmonics(1));
    for (int k = 1; k <= kmax; ++k) {
      if (std::abs(c.u_harmonics(k)) < 1e-3 * u1) continue;
      terms.push_back({k * c.omega, c.u_harmonics(k), c.y_harmonics(k), w});
    }
    if (o.use_dc && biased[i]) dc.emplace_back(c.u_harmonics(0).real(), c.y_harmonics(0).real());
  }
  std::vector<double> dcw;
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    if (o.use_dc && biased[i]) dcw.push_back(1.0 / std::norm(cycles[i].y_harmonics(1)));
  }

  FopdtEstimate r = initial;
  int evals = 0;
  // x = [log |K| (unless fixed_K), log T, alpha (unless fixed), L]
  const std::size_t iT = o.fixed_K ? 0 : 1, iL = iT + (fix ? 1 : 2);
  auto unpack = [&](const std::vector<double>& x, double& K, double& T, double& a, double& L) {
    K = o.fixed_K ? initial.K : sgn * std::exp(x[0]);
    T = std::exp(x[iT]);
    a = fix ? o.fixed_alpha : x[iT + 1];
    L = x[iL];
  };
  auto cost = [&](const std::vector<double>& x) {
    ++evals;
    double K, T, a, L;
    unpack(x, K, T, a, L);
    double s = 0.0;
    for (const auto& t : terms) s += t.w * std::norm(t.y - fopdt_response(K, T, a, L, t.omega) * t.u);
    for (std::size_t i = 0; i < dc.size(); ++i) s += dcw[i] * std::pow(dc[i].second - K * dc[i].first, 2);
    return s;
  };
  const double a0 = fix ? o.fixed_alpha : std::clamp(initial.alpha, 0.03, 1.97);
  std::vector<double> x, lb, ub;
  const auto add = [&](double v, double lo, double hi) {
    x.push_back(v);
    lb.push_back(lo);
    ub.push_back(hi);
  };
  if (!o.fixed_K) add(std::log(std::abs(initial.K)), std::log(std::abs(initial.K) / 10.0), std::log(std::abs(initial.K) * 10.0));
  add(std::log(initial.T), std::log(initial.T / 10.0), std::log(initial.T * 10.0));
  if (!fix) add(a0, 0.02, 1.98);
  const double lmax = 3.0 * std::max(0.0, initial.L) + 5.0 * pmax / (2.0 * kPi);
  add(std::clamp(initial.L, 0.0, lmax), 0.0, lmax);
  identify::NloptSettings settings;
  settings.xtol_rel = o.xtol;
  settings.max_evaluations = o.max_evaluations;
  const std::size_t nx = x.size();
  const std::function<double(const double*)> fn = [&](const double* z) { return cost(std::vector<double>(z, z + nx)); };
  const identify::NloptOutcome opt = identify::nlopt_minimize(fn, x, lb, ub, settings);
  if (!opt.ok) {
    r.success = false;
    r.message = "refinement failed: " + opt.error;
    r.evaluations = evals;
    return r;
  }
  x = opt.x;
  unpack(x, r.K, r.T, r.alpha, r.L);
  r.evaluations = evals;
  r.refined = true;
  for (std::size_t i = 0; i < r.points.size() && static_cast<Eigen::Index>(i) < r.delays.size(); ++i) {
    r.delays(static_cast<Eigen::Index>(i)) = fopdt_delay(r.T, r.alpha, {r.points[i].omega, sgn * r.points[i].g});
  }
  finish_estimate(r);
  if (!physical(r)) {
    r.success = false;
    return r;
  }
  r.success = true;
  r.message = "refined on " + std::to_string(terms.size()) + " harmonics and " + std::to_string(dc.size()) +
              " mean values (" + std::to_string(evals) + " evaluations)";
  return r;
}

}  // namespace fracpp
