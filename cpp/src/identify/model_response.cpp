#include "model_response.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "fracpp/calculus/convolution.hpp"
#include "fracpp/common/validate.hpp"
#include "fracpp/lti/laplace.hpp"
#include "fracpp/solvers/multiterm.hpp"
#include "fracpp/special/mittag_leffler.hpp"

namespace fracpp::identify {

namespace {
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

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

}  // namespace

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

ResponseModel::ResponseModel(ModelStructure s, double dt, Eigen::Index n, const Eigen::VectorXd& u)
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

Eigen::VectorXd ResponseModel::unit_response(const Eigen::VectorXd& p) const {
  Eigen::VectorXd q = p;
  q[0] = 1.0;
  const double delay = delay_of(s_, q);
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

// 1 - E_alpha(-tau^alpha / T) = 1 - g(tau T^(-1/alpha)), g(x) = E_alpha(-x^alpha): the table
// of g for one alpha serves every T (a time scaling), so an order scan builds it once.
Eigen::VectorXd ResponseModel::fopdt_unit(double T, double alpha, const Eigen::Ref<const Eigen::VectorXd>& tau) const {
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
Eigen::VectorXd ResponseModel::two_order_unit(const Eigen::VectorXd& q, const Eigen::Ref<const Eigen::VectorXd>& tau) const {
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

Eigen::VectorXd model_step_response(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p,
                                    const Eigen::Ref<const Eigen::VectorXd>& t) {
  const std::string why = physical_violation(s, p);
  if (!why.empty()) throw std::domain_error(why);
  require_all_finite(t.data(), t.data() + t.size(), "t");
  const double delay = delay_of(s, p);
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

}  // namespace fracpp::identify
