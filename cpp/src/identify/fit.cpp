#include "fracpp/identify/fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <nlopt.hpp>

#include "fracpp/calculus/convolution.hpp"
#include "fracpp/common/validate.hpp"
#include "fracpp/lti/laplace.hpp"
#include "fracpp/solvers/multiterm.hpp"
#include "fracpp/special/mittag_leffler.hpp"

namespace fracpp::identify {

namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

std::string lower_case(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string num(double v) { return detail::format_double(v); }

int n_params(ModelStructure s) { return s == ModelStructure::fopdt ? 4 : 6; }

void check_size(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p, const char* name) {
  if (p.size() != n_params(s)) {
    throw std::invalid_argument(std::string(name) + " must have " + std::to_string(n_params(s)) +
                                " entries for structure " + structure_name(s) + ", got " +
                                std::to_string(p.size()));
  }
}

// ---------------------------------------------------------------------------------------------
// Step responses without delay, point by point (the closed forms).

// Commensurate roots lambda of a2 l^2 + a1 l + 1 and the partial-fraction weights c_i with
// 1 / (a2 l^2 + a1 l + 1) = sum_i c_i / (l - lambda_i); repeated = the double-root case.
struct QuadraticRoots {
  cd l1, l2, c1, c2;
  bool repeated = false;
};

QuadraticRoots quadratic_roots(double a2, double a1) {
  QuadraticRoots r;
  const double disc = a1 * a1 - 4.0 * a2;
  const cd sq = std::sqrt(cd(disc, 0.0));
  r.l1 = (-a1 + sq) / (2.0 * a2);
  r.l2 = (-a1 - sq) / (2.0 * a2);
  r.repeated = std::abs(r.l1 - r.l2) <= 1e-6 * std::abs(r.l1);
  if (r.repeated) {
    r.l1 = r.l2 = cd(-a1 / (2.0 * a2), 0.0);
  } else {
    r.c1 = 1.0 / (a2 * (r.l1 - r.l2));
    r.c2 = -r.c1;
  }
  return r;
}

// L^{-1}[ s^{-gamma} / (s^alpha - lambda) ](t) = t^(alpha+gamma-1) E_{alpha,alpha+gamma}(lambda t^alpha).
struct InverseResponseEvaluator {
  double K, b, beta, a2, a1, alpha;
  QuadraticRoots roots;
  std::unique_ptr<MittagLeffler> e1, e2, d1, d2;  // betas alpha+1 and alpha+1-beta (simple / double)
  explicit InverseResponseEvaluator(const Eigen::Ref<const Eigen::VectorXd>& p)
      : K(p[0]), b(p[1]), beta(p[2]), a2(p[3]), a1(p[4]), alpha(p[5]), roots(quadratic_roots(a2, a1)) {
    if (roots.repeated) {
      d1 = std::make_unique<MittagLeffler>(alpha, 2.0 * alpha + 1.0, 2.0);
      d2 = std::make_unique<MittagLeffler>(alpha, 2.0 * alpha + 1.0 - beta, 2.0);
    } else {
      e1 = std::make_unique<MittagLeffler>(alpha, alpha + 1.0);
      e2 = std::make_unique<MittagLeffler>(alpha, alpha + 1.0 - beta);
    }
  }
  double operator()(double t) const {
    if (t <= 0.0) return 0.0;
    const double ta = std::pow(t, alpha);
    if (roots.repeated) {
      // 1 / (a2 (l - l1)^2): L^{-1}[s^{-gamma} / (s^a - l1)^2] = t^(2a+gamma-1) E^2_{a,2a+gamma}.
      const double z = roots.l1.real() * ta;
      const double f1 = std::pow(t, 2.0 * alpha) * (*d1)(z);
      const double f2 = std::pow(t, 2.0 * alpha - beta) * (*d2)(z);
      return K * (f1 - b * f2) / a2;
    }
    const double tb = std::pow(t, alpha - beta);
    const bool real_roots = roots.l1.imag() == 0.0;
    if (real_roots) {
      const double z1 = roots.l1.real() * ta, z2 = roots.l2.real() * ta;
      const double f1 = roots.c1.real() * ta * (*e1)(z1) + roots.c2.real() * ta * (*e1)(z2);
      const double f2 = roots.c1.real() * tb * (*e2)(z1) + roots.c2.real() * tb * (*e2)(z2);
      return K * (f1 - b * f2);
    }
    // Conjugate pair: the two terms are conjugate, their sum twice the real part of one.
    const cd z1 = roots.l1 * ta;
    const double f1 = 2.0 * std::real(roots.c1 * ta * (*e1)(z1));
    const double f2 = 2.0 * std::real(roots.c1 * tb * (*e2)(z1));
    return K * (f1 - b * f2);
  }
};

// Delay-free step response at positive times t, by structure.
Eigen::VectorXd step_no_delay(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p,
                              const Eigen::Ref<const Eigen::VectorXd>& t) {
  Eigen::VectorXd out(t.size());
  switch (s) {
    case ModelStructure::fopdt: {
      const MittagLeffler ml(p[2], 1.0);
      Eigen::VectorXd z(t.size());
      for (Eigen::Index i = 0; i < t.size(); ++i) z[i] = -std::pow(std::max(t[i], 0.0), p[2]) / p[1];
      const Eigen::VectorXd e = ml(z);
      for (Eigen::Index i = 0; i < t.size(); ++i) out[i] = t[i] > 0.0 ? p[0] * (1.0 - e[i]) : 0.0;
      return out;
    }
    case ModelStructure::inverse_response: {
      const InverseResponseEvaluator ev(p);
      for (Eigen::Index i = 0; i < t.size(); ++i) out[i] = ev(t[i]);
      return out;
    }
    case ModelStructure::two_order: {
      out.setZero();
      std::vector<Eigen::Index> pos;
      for (Eigen::Index i = 0; i < t.size(); ++i)
        if (t[i] > 0.0) pos.push_back(i);
      if (pos.empty()) return out;
      Eigen::VectorXd tp(static_cast<Eigen::Index>(pos.size()));
      for (std::size_t k = 0; k < pos.size(); ++k) tp[static_cast<Eigen::Index>(k)] = t[pos[k]];
      Eigen::VectorXd den_c(3), den_e(3);
      den_c << p[1], p[3], 1.0;
      den_e << p[2], p[4], 0.0;
      const FoRational F(Eigen::VectorXd::Constant(1, p[0]), Eigen::VectorXd::Zero(1), den_c, den_e, 1);
      const InverseLaplaceResult r = invert_laplace(F, tp);
      for (std::size_t k = 0; k < pos.size(); ++k) out[pos[k]] = r.f[static_cast<Eigen::Index>(k)];
      return out;
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Tabulated step response: nodes uniform in xi = ln tau + tau / tau_s (an analytic map), so the
// spacing is geometric for tau << tau_s and uniform (h tau_s) for tau >> tau_s. Local 4-point
// Lagrange interpolation in xi.
class Table {
 public:
  Table(double tau_lo, double tau_hi, double tau_s, double h) : tau_s_(tau_s), h_(h) {
    xi0_ = xi(tau_lo);
    const double xi1 = xi(tau_hi);
    const Eigen::Index n = std::max<Eigen::Index>(4, static_cast<Eigen::Index>(std::ceil((xi1 - xi0_) / h)) + 3);
    nodes_.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) nodes_[i] = tau(xi0_ + h * static_cast<double>(i - 1));
    lo_ = nodes_[1];
    hi_ = nodes_[n - 2];
  }
  const Eigen::VectorXd& nodes() const { return nodes_; }
  void set_values(Eigen::VectorXd v) { values_ = std::move(v); }
  // The first node (index 0) lies below tau_lo: valid interpolation for tau in [lo, hi].
  bool covers(double t) const { return t >= lo_ && t <= hi_; }
  double operator()(double t) const {
    const double x = (xi(t) - xi0_) / h_ + 1.0;
    Eigen::Index i = static_cast<Eigen::Index>(std::floor(x));
    i = std::min<Eigen::Index>(std::max<Eigen::Index>(i, 1), nodes_.size() - 3);
    const double f = x - static_cast<double>(i);
    const double y0 = values_[i - 1], y1 = values_[i], y2 = values_[i + 1], y3 = values_[i + 2];
    // Lagrange weights for nodes at -1, 0, 1, 2.
    const double w0 = -f * (f - 1.0) * (f - 2.0) / 6.0;
    const double w1 = (f + 1.0) * (f - 1.0) * (f - 2.0) / 2.0;
    const double w2 = -(f + 1.0) * f * (f - 2.0) / 2.0;
    const double w3 = (f + 1.0) * f * (f - 1.0) / 6.0;
    return w0 * y0 + w1 * y1 + w2 * y2 + w3 * y3;
  }

 private:
  double xi(double t) const { return std::isinf(tau_s_) ? std::log(t) : std::log(t) + t / tau_s_; }
  // Inverse of xi: Newton's method on v + e^v / tau_s = x in v = ln tau (monotone, convex).
  double tau(double x) const {
    if (std::isinf(tau_s_)) return std::exp(x);
    double v = x > 1.0 + std::log(tau_s_) ? std::log(tau_s_ * x) : x;
    v = std::min(v, x);
    for (int it = 0; it < 60; ++it) {
      const double e = std::exp(v) / tau_s_;
      const double dv = (v + e - x) / (1.0 + e);
      v -= dv;
      if (std::abs(dv) <= 1e-15 * std::max(1.0, std::abs(v))) break;
    }
    return std::exp(v);
  }
  double tau_s_, h_, xi0_ = 0.0, lo_ = 0.0, hi_ = 0.0;
  Eigen::VectorXd nodes_, values_;
};

// Below this fraction of the largest time the table is not used (direct evaluation).
constexpr double kTableFloor = 1e-7;
constexpr double kStepsPerDecade = 96.0;

// Evaluates f at the times tau (all > 0) through a table when that is cheaper.
template <class F>
Eigen::VectorXd tabulated(const F& f, const Eigen::Ref<const Eigen::VectorXd>& tau, double spacing_max) {
  const Eigen::Index n = tau.size();
  if (n == 0) return Eigen::VectorXd();
  const double hi = tau.maxCoeff();
  const double lo = std::max(tau.minCoeff(), 1e-6 * hi);
  const double h = std::log(10.0) / 80.0;
  const double tau_s = std::max(spacing_max / h, lo);
  Table table(lo, hi, tau_s, h);
  if (table.nodes().size() * 2 >= n) return f(tau);
  table.set_values(f(table.nodes()));
  Eigen::VectorXd out(n);
  std::vector<Eigen::Index> direct;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (table.covers(tau[i])) {
      out[i] = table(tau[i]);
    } else {
      direct.push_back(i);
    }
  }
  if (!direct.empty()) {
    Eigen::VectorXd td(static_cast<Eigen::Index>(direct.size()));
    for (std::size_t k = 0; k < direct.size(); ++k) td[static_cast<Eigen::Index>(k)] = tau[direct[k]];
    const Eigen::VectorXd vd = f(td);
    for (std::size_t k = 0; k < direct.size(); ++k) out[direct[k]] = vd[static_cast<Eigen::Index>(k)];
  }
  return out;
}

// Largest table spacing that resolves oscillations: a fraction of the shortest natural period
// (first-sheet poles with non-zero imaginary part), or unlimited.
double spacing_limit(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p) {
  double omega = 0.0;
  if (s == ModelStructure::fopdt) {
    if (p[2] > 1.0) omega = std::pow(1.0 / p[1], 1.0 / p[2]);
  } else if (s == ModelStructure::inverse_response) {
    // s = lambda^(1/alpha) is a first-sheet pole only when |arg lambda| < alpha pi.
    const QuadraticRoots r = quadratic_roots(p[3], p[4]);
    for (cd l : {r.l1, r.l2}) {
      const double a = std::abs(std::arg(l));
      if (a < p[5] * kPi) omega = std::max(omega, std::pow(std::abs(l), 1.0 / p[5]) * std::sin(a / p[5]));
    }
  } else if (p[2] > 1.0) {
    // two_order: a cheap scale estimate instead of the (costly, non-commensurate) pole search;
    // only orders above 1 can oscillate noticeably.
    omega = std::pow(1.0 / p[1], 1.0 / p[2]);
  }
  return omega > 0.0 ? 0.05 / omega : std::numeric_limits<double>::infinity();
}

// The scan and the optimisers evaluate the same structure many times: this keeps the grid.
class ResponseModel {
 public:
  ResponseModel(ModelStructure s, double dt, Eigen::Index n, const Eigen::VectorXd& u)
      : s_(s), dt_(dt), n_(n) {
    if (u.size() != 0) {
      du_.resize(n);
      du_[0] = u[0];
      for (Eigen::Index i = 1; i < n; ++i) du_[i] = u[i] - u[i - 1];
      // A step (one jump at the first sample) needs no convolution.
      is_step_ = (du_.tail(n - 1).array() == 0.0).all();
      step_height_ = u[0];
    }
  }

  // Unit-gain response (p[0] replaced by 1): the gain is linear and profiled where possible.
  Eigen::VectorXd unit_response(const Eigen::VectorXd& p) const {
    Eigen::VectorXd q = p;
    q[0] = 1.0;
    const double delay = delay_of(q);
    Eigen::VectorXd S = Eigen::VectorXd::Zero(n_);
    std::vector<Eigen::Index> idx;
    for (Eigen::Index i = 0; i < n_; ++i)
      if (static_cast<double>(i) * dt_ - delay > 0.0) idx.push_back(i);
    if (!idx.empty()) {
      Eigen::VectorXd tau(static_cast<Eigen::Index>(idx.size()));
      for (std::size_t k = 0; k < idx.size(); ++k)
        tau[static_cast<Eigen::Index>(k)] = static_cast<double>(idx[k]) * dt_ - delay;
      Eigen::VectorXd v;
      if (s_ == ModelStructure::fopdt) {
        v = fopdt_unit(q[1], q[2], tau);
      } else if (s_ == ModelStructure::two_order) {
        v = two_order_unit(q, tau);
      } else {
        auto f = [&](const Eigen::Ref<const Eigen::VectorXd>& tt) { return step_no_delay(s_, q, tt); };
        v = tabulated(f, tau, spacing_limit(s_, q));
      }
      for (std::size_t k = 0; k < idx.size(); ++k) S[idx[k]] = v[static_cast<Eigen::Index>(k)];
    }
    if (du_.size() == 0) return S;
    if (is_step_) return step_height_ * S;
    return causal_convolution(S, du_);
  }

  Eigen::Index size() const { return n_; }

 private:
  double delay_of(const Eigen::VectorXd& p) const {
    return s_ == ModelStructure::fopdt ? p[3] : s_ == ModelStructure::two_order ? p[5] : 0.0;
  }

  // 1 - E_alpha(-tau^alpha / T) = 1 - g(tau T^(-1/alpha)), g(x) = E_alpha(-x^alpha): the table
  // of g for one alpha serves every T (a time scaling), so an order scan builds it once.
  Eigen::VectorXd fopdt_unit(double T, double alpha, const Eigen::Ref<const Eigen::VectorXd>& tau) const {
    const double scale = std::pow(T, -1.0 / alpha);
    const Eigen::VectorXd x = tau * scale;
    // For alpha > 1 the oscillating part of g decays like exp(x cos(pi / alpha)): past
    // x_e it is below 1e-16 and g is its (cheap) asymptotic series, evaluated directly.
    const double x_e = alpha > 1.0 ? 37.0 / std::abs(std::cos(kPi / alpha)) : std::numeric_limits<double>::infinity();
    const double hi = std::min(x.maxCoeff(), x_e);
    const double lo = std::min(std::max(x.minCoeff(), kTableFloor * x.maxCoeff()), hi / 2.0);
    const double h = std::log(10.0) / kStepsPerDecade;
    // g oscillates for alpha > 1 with angular frequency sin(pi / alpha) <= 1 in x.
    const double spacing = alpha > 1.0 ? 0.05 : std::numeric_limits<double>::infinity();
    const double tau_s = std::max(spacing / h, lo);
    const bool reuse = table_ && table_alpha_ == alpha && table_->covers(lo) && table_->covers(hi) &&
                       table_tau_s_ == tau_s;
    if (!reuse) {
      // Widen the range so that nearby T values reuse the table.
      auto t = std::make_unique<Table>(lo / 1.5, std::min(hi * 1.5, x_e), tau_s, h);
      if (t->nodes().size() * 2 >= x.size()) {
        // Table not worth it for this few samples: direct.
        const MittagLeffler ml(alpha, 1.0);
        Eigen::VectorXd z = -x.array().pow(alpha).matrix();
        return (1.0 - ml(z).array()).matrix();
      }
      const MittagLeffler ml(alpha, 1.0);
      const Eigen::VectorXd z = -t->nodes().array().pow(alpha).matrix();
      t->set_values(ml(z));
      table_ = std::move(t);
      table_alpha_ = alpha;
      table_tau_s_ = tau_s;
    }
    Eigen::VectorXd out(x.size());
    const MittagLeffler* direct = nullptr;
    std::unique_ptr<MittagLeffler> ml;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      if (table_->covers(x[i])) {
        out[i] = 1.0 - (*table_)(x[i]);
      } else {
        if (!direct) {
          ml = std::make_unique<MittagLeffler>(alpha, 1.0);
          direct = ml.get();
        }
        out[i] = 1.0 - (*direct)(-std::pow(x[i], alpha));
      }
    }
    return out;
  }

  // two_order: the non-commensurate inverse Laplace transform needs a costly pole search per
  // parameter set, so fits integrate a2 D^alpha2 S + a1 D^alpha1 S + S = 1 instead
  // (solve_multiterm, product-integration trapezoidal rule) on the grid dt / kSubsteps and
  // interpolate it by local cubics.
  static constexpr int kSubsteps = 8;
  Eigen::VectorXd two_order_unit(const Eigen::VectorXd& q, const Eigen::Ref<const Eigen::VectorXd>& tau) const {
    const double h = dt_ / kSubsteps;
    const Eigen::Index nf = static_cast<Eigen::Index>(std::ceil(tau.maxCoeff() / h)) + 3;
    Eigen::VectorXd coeffs(3), orders(3);
    coeffs << q[1], q[3], 1.0;
    orders << q[2], q[4], 0.0;
    const MultitermResult r = solve_multiterm(coeffs, orders, Eigen::VectorXd::Ones(nf), 0.0, h,
                                              Eigen::VectorXd::Zero(static_cast<Eigen::Index>(std::ceil(q[2]))));
    Eigen::VectorXd out(tau.size());
    if (!r.success || !r.y.allFinite()) {
      out.setConstant(std::numeric_limits<double>::quiet_NaN());
      return out;
    }
    for (Eigen::Index k = 0; k < tau.size(); ++k) {
      const double x = tau[k] / h;
      Eigen::Index i = static_cast<Eigen::Index>(std::floor(x));
      i = std::min<Eigen::Index>(std::max<Eigen::Index>(i, 1), nf - 3);
      const double f = x - static_cast<double>(i);
      const double w0 = -f * (f - 1.0) * (f - 2.0) / 6.0, w1 = (f + 1.0) * (f - 1.0) * (f - 2.0) / 2.0;
      const double w2 = -(f + 1.0) * f * (f - 2.0) / 2.0, w3 = (f + 1.0) * f * (f - 1.0) / 6.0;
      out[k] = w0 * r.y[i - 1] + w1 * r.y[i] + w2 * r.y[i + 1] + w3 * r.y[i + 2];
    }
    return out;
  }

  ModelStructure s_;
  double dt_;
  Eigen::Index n_;
  Eigen::VectorXd du_;
  bool is_step_ = false;
  double step_height_ = 1.0;
  mutable std::unique_ptr<Table> table_;
  mutable double table_alpha_ = std::numeric_limits<double>::quiet_NaN();
  mutable double table_tau_s_ = 0.0;
};

// ---------------------------------------------------------------------------------------------
// Fitting.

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
// fopdt with default T bounds: the coordinate of T is the time constant tau = T^(1/alpha) in
// seconds, which does not move with alpha (T and alpha are strongly coupled otherwise).
struct Coordinates {
  std::vector<int> free;
  Eigen::VectorXd lo, hi;
  std::vector<bool> log_scale;
  bool tau = false;
  Eigen::VectorXd to_p(const double* z, Eigen::VectorXd base) const {
    if (tau) base[1] = std::pow(base[1], 1.0 / base[2]);
    for (std::size_t k = 0; k < free.size(); ++k) {
      const int i = free[k];
      const double zk = std::min(1.0, std::max(0.0, z[k]));
      base[i] = log_scale[k] ? lo[i] * std::pow(hi[i] / lo[i], zk) : lo[i] + zk * (hi[i] - lo[i]);
    }
    if (tau) base[1] = std::pow(base[1], base[2]);
    return base;
  }
  std::vector<double> to_z(Eigen::VectorXd p) const {
    if (tau) p[1] = std::pow(p[1], 1.0 / p[2]);
    std::vector<double> z(free.size());
    for (std::size_t k = 0; k < free.size(); ++k) {
      const int i = free[k];
      const double v = std::min(hi[i], std::max(lo[i], p[i]));
      z[k] = log_scale[k] ? std::log(v / lo[i]) / std::log(hi[i] / lo[i])
                          : (hi[i] > lo[i] ? (v - lo[i]) / (hi[i] - lo[i]) : 0.0);
    }
    return z;
  }
};

Coordinates make_coordinates(const std::vector<int>& free, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                             bool tau) {
  Coordinates c;
  c.lo = lo;
  c.hi = hi;
  c.tau = tau;
  for (int i : free) {
    if (hi[i] > lo[i]) {
      c.free.push_back(i);
      c.log_scale.push_back(lo[i] > 0.0 && hi[i] > 10.0 * lo[i]);
    }
  }
  return c;
}

bool is_global(const std::string& name) { return name == "pso" || name.rfind("G", 0) == 0; }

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
  nlopt::opt o(name.c_str(), static_cast<unsigned>(d));
  o.set_lower_bounds(std::vector<double>(static_cast<std::size_t>(d), 0.0));
  o.set_upper_bounds(std::vector<double>(static_cast<std::size_t>(d), 1.0));
  // Infinite costs would derail NLopt's local models: a large finite penalty instead.
  auto f = [](unsigned, const double* z, double*, void* data) -> double {
    auto& e = *static_cast<std::function<double(const double*)>*>(data);
    const double c = e(z);
    return std::isfinite(c) ? c : 1e30;
  };
  std::function<double(const double*)> fe = eval;
  o.set_min_objective(f, &fe);
  o.set_maxeval(maxeval);
  o.set_xtol_rel(opt.xtol_rel);
  o.set_ftol_rel(1e-12);
  if (name.find("MLSL") != std::string::npos || name.find("AUGLAG") != std::string::npos) {
    nlopt::opt local("LN_BOBYQA", static_cast<unsigned>(d));
    local.set_xtol_rel(opt.xtol_rel);
    local.set_maxeval(std::max(50, maxeval / 20));
    o.set_local_optimizer(local);
  }
  double fmin = 0.0;
  try {
    const nlopt::result r = o.optimize(z0, fmin);
    out.note = r == nlopt::MAXEVAL_REACHED ? "evaluation limit reached" : "converged";
  } catch (const std::exception& e) {
    out.note = std::string("optimiser stopped: ") + e.what();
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

// ---------------------------------------------------------------------------------------------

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

Eigen::VectorXd model_step_response(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p,
                                    const Eigen::Ref<const Eigen::VectorXd>& t) {
  const std::string why = physical_violation(s, p);
  if (!why.empty()) throw std::domain_error(why);
  require_all_finite(t.data(), t.data() + t.size(), "t");
  const double delay = s == ModelStructure::fopdt ? p[3] : s == ModelStructure::two_order ? p[5] : 0.0;
  return step_no_delay(s, p, (t.array() - delay).matrix());
}

Eigen::VectorXd model_response(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p, double dt,
                               Eigen::Index n_samples, const Eigen::Ref<const Eigen::VectorXd>& u) {
  const std::string why = physical_violation(s, p);
  if (!why.empty()) throw std::domain_error(why);
  require_positive(dt, "dt");
  if (n_samples < 1) throw std::invalid_argument("n_samples must be >= 1, got " + std::to_string(n_samples));
  if (u.size() != 0 && u.size() != n_samples)
    throw std::invalid_argument("u must be empty or have n_samples = " + std::to_string(n_samples) + " entries");
  require_all_finite(u.data(), u.data() + u.size(), "u");
  const ResponseModel m(s, dt, n_samples, u);
  return p[0] * m.unit_response(p);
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

FitResult fit_model(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& t,
                    const Eigen::Ref<const Eigen::VectorXd>& y, const Eigen::Ref<const Eigen::VectorXd>& u,
                    const FitOptions& options) {
  const auto start_clock = std::chrono::steady_clock::now();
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
  if (options.optimizer != "pso" && static_cast<int>(nlopt_algorithm_from_string(options.optimizer.c_str())) < 0)
    throw std::invalid_argument("optimizer must be 'pso' or an NLopt algorithm name such as 'LN_BOBYQA', got '" +
                                options.optimizer + "'");
  if (options.optimizer.rfind("LD_", 0) == 0 || options.optimizer.rfind("GD_", 0) == 0)
    throw std::invalid_argument("optimizer must be derivative-free (LN_*, GN_*, G_MLSL*, or 'pso'), got '" +
                                options.optimizer + "'");
  if (options.max_evaluations < 0) throw std::invalid_argument("max_evaluations must be >= 0");
  require_in_range(options.xtol_rel, 0.0, 1.0, "xtol_rel", false, true);

  Eigen::VectorXd lo, hi, x0;
  default_bounds(s, y, u, dt, lo, hi, x0);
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
  const bool tau = s == ModelStructure::fopdt && !given(options.lower) && !given(options.upper);
  if (tau) {
    lo[1] = dt / 20.0;
    hi[1] = 20.0 * dt * static_cast<double>(t.size() - 1);
  }
  take(options.lower, lo, "lower");
  take(options.upper, hi, "upper");
  take(options.initial, x0, "initial");
  for (int i = 0; i < k; ++i) {
    if (lo[i] > hi[i]) throw std::invalid_argument("lower must be <= upper element-wise (entry " + std::to_string(i) + ")");
    if (!(tau && i == 1)) x0[i] = std::min(hi[i], std::max(lo[i], x0[i]));
  }
  if (tau && x0[1] > 0.0 && x0[2] > 0.0) {
    const double tc = std::min(hi[1], std::max(lo[1], std::pow(x0[1], 1.0 / x0[2])));
    x0[1] = std::pow(tc, x0[2]);
  }

  // IAE and ITAE cannot profile the gain: start them from the ISE fit, with the gain searched
  // within a factor 4 of its ISE value (unless the caller bounded it).
  int pre_nfev = 0;
  if (options.criterion != Criterion::ise && options.initial.size() == 0) {
    FitOptions pre = options;
    pre.criterion = Criterion::ise;
    pre.method = "joint";
    pre.optimizer = "LN_BOBYQA";
    pre.max_evaluations = 0;
    const FitResult r0 = fit_model(s, t, y, u, pre);
    pre_nfev = r0.nfev;
    if (r0.success) {
      x0 = r0.params;
      const bool k_given = (options.lower.size() && !std::isnan(options.lower[0])) ||
                           (options.upper.size() && !std::isnan(options.upper[0]));
      if (!k_given) {
        lo[0] = x0[0] > 0 ? x0[0] / 4.0 : 4.0 * x0[0];
        hi[0] = x0[0] > 0 ? 4.0 * x0[0] : x0[0] / 4.0;
      }
    }
  }

  FitResult res;
  res.structure = s;
  res.names = parameter_names(s);
  const Eigen::VectorXd uvec = u;
  const ResponseModel model(s, dt, t.size(), uvec);
  const bool profile = options.criterion == Criterion::ise && hi[0] > lo[0];
  Problem prob{s, &model, y, dt, options.criterion, profile};

  // Gain: profiled (ISE) or free; the bounds of p[0] keep the sign region requested.
  std::vector<int> all(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) all[static_cast<std::size_t>(i)] = i;
  auto without = [&](std::vector<int> v, const std::vector<int>& drop) {
    v.erase(std::remove_if(v.begin(), v.end(),
                           [&](int i) { return std::find(drop.begin(), drop.end(), i) != drop.end(); }),
            v.end());
    return v;
  };
  const std::vector<int> nongain = profile ? without(all, {0}) : all;
  const std::vector<int> orders = order_indices(s);
  std::string note;
  Eigen::VectorXd best = x0;
  double best_cost = std::numeric_limits<double>::infinity();
  auto consider = [&](const OptimOutcome& o) {
    if (o.cost < best_cost) {
      best_cost = o.cost;
      best = o.p;
      note = o.note;
    }
  };

  if (options.method == "scan") {
    Eigen::MatrixXd grid = options.order_grid.size() ? options.order_grid : default_grid(s);
    if (grid.cols() != static_cast<Eigen::Index>(orders.size()))
      throw std::invalid_argument("order_grid must have " + std::to_string(orders.size()) + " column(s) (" +
                                  res.names[static_cast<std::size_t>(orders[0])] + (orders.size() > 1 ? ", " + res.names[static_cast<std::size_t>(orders[1])] : std::string()) + ")");
    if (grid.rows() < 1) throw std::invalid_argument("order_grid must have at least one row");
    require_all_finite(grid.data(), grid.data() + grid.size(), "order_grid");
    res.scan_orders = grid;
    res.scan_costs = Eigen::VectorXd::Constant(grid.rows(), std::numeric_limits<double>::infinity());
    const Coordinates co = make_coordinates(without(nongain, orders), lo, hi, tau);
    // A global search per grid point is affordable only with a small budget.
    FitOptions per_point = options;
    if (per_point.max_evaluations == 0 && is_global(options.optimizer)) per_point.max_evaluations = 400;
    Eigen::VectorXd warm = x0;
    for (Eigen::Index g = 0; g < grid.rows(); ++g) {
      Eigen::VectorXd start = warm;
      for (std::size_t j = 0; j < orders.size(); ++j) start[orders[j]] = grid(g, static_cast<Eigen::Index>(j));
      // Each order starts from the previous order's optimum (the optimum moves smoothly with
      // the order), or from the data heuristic when that is better.
      Eigen::VectorXd start2 = x0;
      for (std::size_t j = 0; j < orders.size(); ++j) start2[orders[j]] = grid(g, static_cast<Eigen::Index>(j));
      if (prob.cost(start2) < prob.cost(start)) start = start2;
      const OptimOutcome a = optimise(prob, co, start, options.optimizer, per_point);
      res.scan_costs[g] = a.cost;
      if (std::isfinite(a.cost)) warm = a.p;
      consider(a);
    }
  } else {
    const Coordinates co = make_coordinates(nongain, lo, hi, tau);
    consider(optimise(prob, co, x0, options.optimizer, options));
    // A local optimiser also starts without delay (the record's heuristics can mislead it,
    // e.g. a periodic input where a delay of one period fits all but the first period).
    const int delay_index = s == ModelStructure::fopdt ? 3 : s == ModelStructure::two_order ? 5 : -1;
    if (!is_global(options.optimizer) && delay_index >= 0 && options.initial.size() == 0 && x0[delay_index] != lo[delay_index]) {
      Eigen::VectorXd x1 = x0;
      x1[delay_index] = lo[delay_index];
      consider(optimise(prob, co, x1, options.optimizer, options));
    }
    // The inverse-response surface has several valleys: a second start at lower orders.
    if (!is_global(options.optimizer) && s == ModelStructure::inverse_response && options.initial.size() == 0) {
      Eigen::VectorXd x1 = x0;
      x1[5] = std::min(hi[5], std::max(lo[5], 0.6));
      x1[2] = std::min(hi[2], std::max(lo[2], 0.5 * x1[5]));
      consider(optimise(prob, co, x1, options.optimizer, options));
    }
  }
  if (options.polish && std::isfinite(best_cost)) {
    const Coordinates co = make_coordinates(nongain, lo, hi, tau);
    consider(optimise(prob, co, best, "LN_BOBYQA", options));
    // IAE / ITAE weigh the onset little, so their surfaces are flat along the delay: polish
    // from the ISE fit too and keep the better.
    if (pre_nfev > 0) consider(optimise(prob, co, x0, "LN_BOBYQA", options));
  }

  res.nfev = prob.nfev + pre_nfev;
  res.params = best;
  const std::string why = physical_violation(s, best);
  if (!std::isfinite(best_cost) || !why.empty()) {
    res.success = false;
    res.message = why.empty() ? "no physically meaningful parameters within the bounds gave a finite cost"
                              : "rejected: " + why;
    res.cost = std::numeric_limits<double>::infinity();
    res.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_clock).count();
    return res;
  }
  res.fitted = best[0] * model.unit_response(best);
  res.cost = criterion_value(options.criterion, y - res.fitted, dt);
  res.sse = (y - res.fitted).squaredNorm();
  res.aic = aic(std::max(res.sse, std::numeric_limits<double>::min()), y.size(), k);
  res.success = true;
  // Parameters pinned at a bound usually mean the structure or the bounds do not fit the data.
  std::ostringstream msg;
  msg << (note.empty() ? "converged" : note);
  for (int i = 0; i < k; ++i) {
    bool at = false;
    if (hi[i] > lo[i]) {
      const std::vector<double> z = make_coordinates({i}, lo, hi, tau).to_z(best);
      at = z[0] <= 1e-6 || z[0] >= 1.0 - 1e-6;
    }
    if (at && !(i == 3 && s == ModelStructure::fopdt && best[i] == 0.0) &&
        !(i == 5 && s == ModelStructure::two_order && best[i] == 0.0))
      msg << "; " << res.names[static_cast<std::size_t>(i)] << " at its bound";
  }
  res.message = msg.str();
  res.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_clock).count();
  return res;
}

}  // namespace fracpp::identify
