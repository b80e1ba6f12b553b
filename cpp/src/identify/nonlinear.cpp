#include "fracpp/identify/nonlinear.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

#include "fracpp/calculus/convolution.hpp"
#include "fracpp/common/validate.hpp"
#include "fracpp/solvers/model.hpp"
#include "optimize.hpp"

namespace fracpp::identify {

namespace {

void check_levels(double u_low, double u_high, int n_steps, int hold) {
  require_finite(u_low, "u_low");
  require_finite(u_high, "u_high");
  if (u_low == u_high) throw std::invalid_argument("u_high must differ from u_low");
  if (n_steps < 1) throw std::invalid_argument("n_steps must be >= 1, got " + std::to_string(n_steps));
  if (hold < 1) throw std::invalid_argument("hold must be >= 1, got " + std::to_string(hold));
}

Eigen::VectorXd held(const std::vector<double>& levels, int hold) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(levels.size()) * hold);
  for (std::size_t i = 0; i < levels.size(); ++i)
    out.segment(static_cast<Eigen::Index>(i) * hold, hold).setConstant(levels[i]);
  return out;
}

// Linear interpolation in a table with increasing x, clamped at the ends.
double interp(const Eigen::VectorXd& x, const Eigen::VectorXd& v, double q) {
  const Eigen::Index n = x.size();
  if (q <= x[0]) return v[0];
  if (q >= x[n - 1]) return v[n - 1];
  const Eigen::Index i = static_cast<Eigen::Index>(std::upper_bound(x.data(), x.data() + n, q) - x.data()) - 1;
  const double f = (q - x[i]) / (x[i + 1] - x[i]);
  return v[i] + f * (v[i + 1] - v[i]);
}

// Hat basis functions of the piecewise-linear interpolant on `nodes` (clamped outside).
void hat_weights(const Eigen::VectorXd& nodes, double q, Eigen::Index& i, double& wi, double& wj) {
  const Eigen::Index n = nodes.size();
  if (q <= nodes[0]) {
    i = 0;
    wi = 1.0;
    wj = 0.0;
    return;
  }
  if (q >= nodes[n - 1]) {
    i = n - 2;
    wi = 0.0;
    wj = 1.0;
    return;
  }
  i = static_cast<Eigen::Index>(std::upper_bound(nodes.data(), nodes.data() + n, q) - nodes.data()) - 1;
  i = std::min(i, n - 2);
  wj = (q - nodes[i]) / (nodes[i + 1] - nodes[i]);
  wi = 1.0 - wj;
}

// r = S * dv (causal), dense FFT or a sparse sum when dv has few non-zeros.
Eigen::VectorXd respond(const Eigen::VectorXd& S, const Eigen::VectorXd& dv) {
  const Eigen::Index n = S.size();
  std::vector<Eigen::Index> nz;
  for (Eigen::Index k = 0; k < n; ++k)
    if (dv[k] != 0.0) nz.push_back(k);
  if (nz.size() > 64) return causal_convolution(S, dv);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k : nz) r.tail(n - k) += dv[k] * S.head(n - k);
  return r;
}

}  // namespace

Eigen::VectorXd stair_input(double u_low, double u_high, int n_steps, int hold) {
  check_levels(u_low, u_high, n_steps, hold);
  std::vector<double> lv;
  for (int i = 0; i <= n_steps; ++i) lv.push_back(u_low + (u_high - u_low) * i / n_steps);
  return held(lv, hold);
}

Eigen::VectorXd gain_input(const std::string& kind, double u_low, double u_high, int n_steps, int hold) {
  check_levels(u_low, u_high, n_steps, hold);
  auto level = [&](int i) { return u_low + (u_high - u_low) * i / n_steps; };
  std::vector<double> lv;
  if (kind == "relative") {
    for (int i = 0; i <= n_steps; ++i) lv.push_back(level(i));
  } else if (kind == "absolute") {
    lv.push_back(level(0));
    for (int i = 1; i <= n_steps; ++i) {
      lv.push_back(level(i));
      lv.push_back(level(0));
    }
  } else if (kind == "potential") {
    for (int i = 0; i < n_steps; ++i) {
      lv.push_back(level(i));
      lv.push_back(level(n_steps));
    }
  } else {
    throw std::invalid_argument("kind must be 'relative', 'absolute' or 'potential', got '" + kind + "'");
  }
  return held(lv, hold);
}

Eigen::VectorXd prbs(int n_bits, int periods, int hold) {
  // Feedback taps of primitive polynomials (positions 1..n of a Fibonacci register).
  static const std::vector<std::vector<int>> taps = {
      {},           {},           {2, 1},       {3, 2},         {4, 3},       {5, 3},       {6, 5},
      {7, 6},       {8, 6, 5, 4}, {9, 5},       {10, 7},        {11, 9},      {12, 6, 4, 1}, {13, 4, 3, 1},
      {14, 5, 3, 1}, {15, 14},    {16, 15, 13, 4}, {17, 14},    {18, 11},     {19, 6, 2, 1}, {20, 17},
      {21, 19},     {22, 21},     {23, 18},     {24, 23, 22, 17}};
  if (n_bits < 2 || n_bits > 24) throw std::invalid_argument("n_bits must be in [2, 24], got " + std::to_string(n_bits));
  if (periods < 1) throw std::invalid_argument("periods must be >= 1, got " + std::to_string(periods));
  if (hold < 1) throw std::invalid_argument("hold must be >= 1, got " + std::to_string(hold));
  const long long period = (1LL << n_bits) - 1;
  const long long total = period * periods * hold;
  if (total > 100000000LL) throw std::invalid_argument("prbs: more than 1e8 samples requested");
  Eigen::VectorXd out(static_cast<Eigen::Index>(total));
  const unsigned long long mask = (1ULL << n_bits) - 1;
  unsigned long long state = mask;
  Eigen::Index pos = 0;
  for (long long k = 0; k < period * periods; ++k) {
    const double bit = ((state >> (n_bits - 1)) & 1ULL) ? 1.0 : -1.0;
    unsigned long long fb = 0;
    for (int tp : taps[static_cast<std::size_t>(n_bits)]) fb ^= (state >> (tp - 1)) & 1ULL;
    state = ((state << 1) | fb) & mask;
    out.segment(pos, hold).setConstant(bit);
    pos += hold;
  }
  return out;
}

StairLevels stair_levels(const Eigen::Ref<const Eigen::VectorXd>& u, const Eigen::Ref<const Eigen::VectorXd>& y,
                         double tail_fraction) {
  if (u.size() < 2) throw std::invalid_argument("u must have at least 2 samples");
  if (y.size() != u.size()) throw std::invalid_argument("y must have the size of u");
  require_all_finite(u.data(), u.data() + u.size(), "u");
  require_all_finite(y.data(), y.data() + y.size(), "y");
  require_in_range(tail_fraction, 0.0, 1.0, "tail_fraction", false, true);
  std::vector<Eigen::Index> starts;
  starts.push_back(0);
  for (Eigen::Index i = 1; i < u.size(); ++i)
    if (u[i] != u[i - 1]) starts.push_back(i);
  const Eigen::Index m = static_cast<Eigen::Index>(starts.size());
  StairLevels r;
  r.u.resize(m);
  r.y.resize(m);
  r.drift.resize(m);
  r.start.resize(m);
  r.length.resize(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    const Eigen::Index a = starts[static_cast<std::size_t>(k)];
    const Eigen::Index b = k + 1 < m ? starts[static_cast<std::size_t>(k + 1)] : u.size();
    const Eigen::Index len = b - a;
    const Eigen::Index nt = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(std::ceil(tail_fraction * len)));
    const Eigen::VectorXd tail = y.segment(b - nt, nt);
    r.u[k] = u[a];
    r.y[k] = tail.mean();
    r.start[k] = static_cast<int>(a);
    r.length[k] = static_cast<int>(len);
    if (nt >= 2) {
      // Least-squares slope over the tail, times its length.
      const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(nt, 0.0, static_cast<double>(nt - 1));
      const double xm = x.mean();
      const double sxx = (x.array() - xm).square().sum();
      const double sxy = ((x.array() - xm) * (tail.array() - r.y[k])).sum();
      r.drift[k] = std::abs(sxy / sxx) * static_cast<double>(nt);
    } else {
      r.drift[k] = 0.0;
    }
  }
  return r;
}

NonlinearGains::NonlinearGains(Eigen::VectorXd u, Eigen::VectorXd y) : u_(std::move(u)), y_(std::move(y)) {
  const Eigen::Index n = u_.size();
  if (n < 2) throw std::invalid_argument("u must have at least 2 levels");
  if (y_.size() != n) throw std::invalid_argument("y must have the size of u");
  require_all_finite(u_.data(), u_.data() + n, "u");
  require_all_finite(y_.data(), y_.data() + n, "y");
  for (Eigen::Index i = 1; i < n; ++i)
    if (!(u_[i] > u_[i - 1])) throw std::invalid_argument("u must be strictly increasing");
  kr_.resize(n);
  ka_.resize(n);
  kp_.resize(n);
  for (Eigen::Index i = 0; i + 1 < n; ++i) kr_[i] = (y_[i + 1] - y_[i]) / (u_[i + 1] - u_[i]);  // eq. 3.79
  kr_[n - 1] = kr_[n - 2];  // K_r at u_h: the last segment
  for (Eigen::Index i = 1; i < n; ++i) ka_[i] = (y_[i] - y_[0]) / (u_[i] - u_[0]);  // eq. 3.81
  ka_[0] = kr_[0];                                                                // eq. 3.83
  for (Eigen::Index i = 0; i + 1 < n; ++i) kp_[i] = (y_[n - 1] - y_[i]) / (u_[n - 1] - u_[i]);  // eq. 3.82
  kp_[n - 1] = kr_[n - 1];                                                                     // eq. 3.83
  y_increasing_ = y_decreasing_ = true;
  for (Eigen::Index i = 1; i < n; ++i) {
    y_increasing_ = y_increasing_ && y_[i] > y_[i - 1];
    y_decreasing_ = y_decreasing_ && y_[i] < y_[i - 1];
  }
}

double NonlinearGains::on_output(const Eigen::VectorXd& table, double y) const {
  require_finite(y, "y");
  if (y_increasing_) return interp(y_, table, y);
  if (y_decreasing_) {
    const Eigen::VectorXd yr = y_.reverse(), tr = table.reverse();
    return interp(yr, tr, y);
  }
  throw std::domain_error("the output levels are not monotone: look up the gains by input instead");
}

double NonlinearGains::relative_at_output(double y) const { return on_output(kr_, y); }
double NonlinearGains::potential_at_output(double y) const { return on_output(kp_, y); }
double NonlinearGains::relative_at_input(double u) const {
  require_finite(u, "u");
  return interp(u_, kr_, u);
}
double NonlinearGains::absolute_at_input(double u) const {
  require_finite(u, "u");
  return interp(u_, ka_, u);
}
double NonlinearGains::potential_at_input(double u) const {
  require_finite(u, "u");
  return interp(u_, kp_, u);
}
double NonlinearGains::static_output(double u) const {
  require_finite(u, "u");
  return interp(u_, y_, u);
}
Eigen::VectorXd NonlinearGains::static_output(const Eigen::Ref<const Eigen::VectorXd>& u) const {
  Eigen::VectorXd out(u.size());
  for (Eigen::Index i = 0; i < u.size(); ++i) out[i] = static_output(u[i]);
  return out;
}

double HammersteinModel::static_output(double u) const { return gains().static_output(u); }

Eigen::VectorXd HammersteinModel::simulate(const Eigen::Ref<const Eigen::VectorXd>& u, double dt) const {
  if (u.size() < 1) throw std::invalid_argument("u must not be empty");
  require_all_finite(u.data(), u.data() + u.size(), "u");
  const NonlinearGains g = gains();
  Eigen::VectorXd p(4);
  p << 1.0, T, alpha, L;
  const Eigen::VectorXd v = (g.static_output(u).array() - g.static_output(u[0])).matrix();
  return (model_response(ModelStructure::fopdt, p, dt, u.size(), v).array() + g.static_output(u[0])).matrix();
}

HammersteinFit fit_hammerstein(const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& u,
                               const Eigen::Ref<const Eigen::VectorXd>& y, const HammersteinOptions& options) {
  const auto clock0 = std::chrono::steady_clock::now();
  const Eigen::Index n = t.size();
  if (n < 16) throw std::invalid_argument("t must have at least 16 samples, got " + std::to_string(n));
  if (u.size() != n || y.size() != n) throw std::invalid_argument("u and y must have the size of t");
  require_all_finite(t.data(), t.data() + n, "t");
  require_all_finite(u.data(), u.data() + n, "u");
  require_all_finite(y.data(), y.data() + n, "y");
  const double dt = (t[n - 1] - t[0]) / static_cast<double>(n - 1);
  if (!(dt > 0.0)) throw std::invalid_argument("t must be increasing");
  for (Eigen::Index i = 1; i < n; ++i)
    if (std::abs(t[i] - t[i - 1] - dt) > 1e-6 * dt) throw std::invalid_argument("t must be uniformly spaced");
  if (options.max_evaluations < 1) throw std::invalid_argument("max_evaluations must be >= 1");

  Eigen::VectorXd nodes = options.u_nodes;
  if (nodes.size() == 0) {
    std::vector<double> lv(u.data(), u.data() + n);
    std::sort(lv.begin(), lv.end());
    lv.erase(std::unique(lv.begin(), lv.end()), lv.end());
    if (lv.size() <= 40) {
      nodes = Eigen::Map<Eigen::VectorXd>(lv.data(), static_cast<Eigen::Index>(lv.size()));
    } else {
      nodes = Eigen::VectorXd::LinSpaced(11, lv.front(), lv.back());
    }
  }
  if (nodes.size() < 2) throw std::invalid_argument("the input must take at least 2 distinct values (u_nodes)");
  require_all_finite(nodes.data(), nodes.data() + nodes.size(), "u_nodes");
  for (Eigen::Index i = 1; i < nodes.size(); ++i)
    if (!(nodes[i] > nodes[i - 1])) throw std::invalid_argument("u_nodes must be strictly increasing");
  Eigen::VectorXd grid = options.alpha_grid;
  if (grid.size() == 0) grid = Eigen::VectorXd::LinSpaced(19, 0.1, 1.9);
  for (Eigen::Index i = 0; i < grid.size(); ++i) require_in_range(grid[i], 0.0, 2.0, "alpha_grid");
  const double span = dt * static_cast<double>(n - 1);
  const double tmin = options.T_min > 0 ? options.T_min : 1e-3 * dt;
  const double tmax = options.T_max > 0 ? options.T_max : 1e3 * std::max(1.0, span * span);
  if (!(tmax > tmin)) throw std::invalid_argument("T_max must be > T_min");
  const double lmax = options.L_max >= 0 ? options.L_max : 0.25 * span;

  // Basis inputs: hat functions of the static map minus their initial values.
  const Eigen::Index m = nodes.size();
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(n, m);
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::Index i;
    double wi, wj;
    hat_weights(nodes, u[k], i, wi, wj);
    V(k, i) += wi;
    V(k, i + 1) += wj;
  }
  const Eigen::RowVectorXd v0 = V.row(0);
  std::vector<Eigen::VectorXd> dV(static_cast<std::size_t>(m));
  std::vector<bool> excited(static_cast<std::size_t>(m));
  for (Eigen::Index j = 0; j < m; ++j) {
    Eigen::VectorXd d = V.col(j).array() - v0[j];
    excited[static_cast<std::size_t>(j)] = d.cwiseAbs().maxCoeff() > 0.0 || v0[j] > 0.0;
    Eigen::VectorXd dd(n);
    dd[0] = d[0];
    for (Eigen::Index k = 1; k < n; ++k) dd[k] = d[k] - d[k - 1];
    dV[static_cast<std::size_t>(j)] = dd;
  }

  HammersteinFit res;
  int nfev = 0;
  Eigen::VectorXd best_nodes_y;
  double best = std::numeric_limits<double>::infinity();
  double bT = 1.0, ba = 1.0, bL = 0.0;
  auto evaluate = [&](double T, double alpha, double L, Eigen::VectorXd* coef) {
    ++nfev;
    if (!(T > 0.0 && alpha > 0.0 && alpha < 2.0 && L >= 0.0)) return std::numeric_limits<double>::infinity();
    Eigen::VectorXd p(4);
    p << 1.0, T, alpha, L;
    Eigen::VectorXd S;
    try {
      S = model_response(ModelStructure::fopdt, p, dt, n);
    } catch (const std::exception&) {
      return std::numeric_limits<double>::infinity();
    }
    // y = sum_j N_j (v0_j + r_j): the initial steady output plus the dynamic responses.
    Eigen::MatrixXd A(n, m);
    for (Eigen::Index j = 0; j < m; ++j) A.col(j) = (respond(S, dV[static_cast<std::size_t>(j)]).array() + v0[j]).matrix();
    const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(A);
    const Eigen::VectorXd c = cod.solve(y);
    const double sse = (y - A * c).squaredNorm();
    if (coef) *coef = c;
    return std::isfinite(sse) ? sse : std::numeric_limits<double>::infinity();
  };
  const double lt0 = std::log(tmin), lt1 = std::log(tmax);
  // z = (log T scaled to [0, 1], L / lmax[, alpha]); alpha fixed at the grid value when z has two entries.
  double grid_alpha = 1.0;
  auto objective = [&](const double* z, bool free_alpha) {
    const double T = std::exp(lt0 + z[0] * (lt1 - lt0));
    const double L = z[1] * lmax;
    const double a = free_alpha ? z[2] : grid_alpha;
    const double v = evaluate(T, a, L, nullptr);
    return std::isfinite(v) ? v : 1e300;
  };
  const std::function<double(const double*)> on_grid = [&](const double* z) { return objective(z, false); };
  const std::function<double(const double*)> all_free = [&](const double* z) { return objective(z, true); };
  const double z_of_T = 0.5;
  for (Eigen::Index g = 0; g < grid.size(); ++g) {
    grid_alpha = grid[g];
    NloptSettings settings;
    settings.max_evaluations = options.max_evaluations;
    settings.xtol_rel = 1e-6;
    std::vector<double> z{z_of_T, 0.0};
    if (std::isfinite(best)) z[0] = (std::log(bT) - lt0) / (lt1 - lt0);
    const NloptOutcome r = nlopt_minimize(on_grid, z, {0.0, 0.0}, {1.0, lmax > 0 ? 1.0 : 0.0}, settings);
    if (!r.ok) continue;
    if (r.f < best) {
      best = r.f;
      bT = std::exp(lt0 + r.x[0] * (lt1 - lt0));
      bL = r.x[1] * lmax;
      ba = grid[g];
    }
  }
  if (std::isfinite(best)) {
    NloptSettings settings;
    settings.max_evaluations = options.max_evaluations;
    settings.xtol_rel = 1e-8;
    const std::vector<double> z{(std::log(bT) - lt0) / (lt1 - lt0), lmax > 0 ? bL / lmax : 0.0, ba};
    const NloptOutcome r = nlopt_minimize(all_free, z, {0.0, 0.0, 0.02}, {1.0, lmax > 0 ? 1.0 : 0.0, 1.98}, settings);
    if (r.ok && r.f < best) {
      best = r.f;
      bT = std::exp(lt0 + r.x[0] * (lt1 - lt0));
      bL = r.x[1] * lmax;
      ba = r.x[2];
    }
  }
  res.nfev = nfev;
  if (!std::isfinite(best)) {
    res.success = false;
    res.message = "no (T, alpha, L) gave a finite fit";
  } else {
    evaluate(bT, ba, bL, &best_nodes_y);
    res.model.u_nodes = nodes;
    res.model.y_nodes = best_nodes_y;
    res.model.T = bT;
    res.model.alpha = ba;
    res.model.L = bL;
    res.sse = best;
    res.aic = aic(std::max(best, std::numeric_limits<double>::min()), n, static_cast<int>(m) + 3);
    res.fitted = res.model.simulate(u, dt);
    res.success = true;
    res.message = "converged";
    for (Eigen::Index j = 0; j < m; ++j)
      if (!excited[static_cast<std::size_t>(j)]) {
        res.message += "; node u = " + detail::format_double(nodes[j]) + " is never excited (its output is a minimum-norm guess)";
      }
  }
  res.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count();
  return res;
}

ChuckHeater::ChuckHeater(double dt, double u0, double power_min, double power_max)
    : dt_(dt), pmin_(power_min), pmax_(power_max) {
  require_positive(dt, "dt");
  require_finite(u0, "u0");
  require_finite(power_min, "power_min");
  require_finite(power_max, "power_max");
  if (!(power_min < power_max)) throw std::invalid_argument("power_min must be < power_max");
  Eigen::MatrixXd a(1, 1), b(1, 1), c(1, 1), d(1, 1);
  a << -1.0 / 21.0;
  b << 1.0 / 21.0;
  c << 1.0;
  d << 0.0;
  auto model = std::make_shared<const LinearFodeModel>(a, b, c, d, 0.5);
  stepper_ = std::make_unique<FractionalStepper>(model, dt / kSubsteps);
  reset(u0);
}

double ChuckHeater::power(double u) const {
  const double raw = (-0.016 * u + 3.6) * u;
  return std::min(pmax_, std::max(pmin_, raw));  // phi: the saturation protection
}

void ChuckHeater::reset(double u0) {
  require_finite(u0, "u0");
  const double x0 = power(u0);
  stepper_->reset(Eigen::VectorXd::Constant(1, x0));
  const Eigen::VectorXd y = stepper_->step(Eigen::VectorXd::Constant(1, power(u0)));
  y_ = y[0] - 10.0;
  time_ = 0.0;
}

double ChuckHeater::step(double u) {
  require_finite(u, "u");
  w_[0] = power(u);
  for (int k = 0; k < kSubsteps; ++k) stepper_->step(w_, yb_);
  y_ = yb_[0] - 10.0;
  time_ += dt_;
  return y_;
}

Eigen::VectorXd ChuckHeater::run(const Eigen::Ref<const Eigen::VectorXd>& u) {
  Eigen::VectorXd out(u.size());
  for (Eigen::Index i = 0; i < u.size(); ++i) out[i] = step(u[i]);
  return out;
}

}  // namespace fracpp::identify
