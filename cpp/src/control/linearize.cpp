#include "fracpp/control/linearize.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "fracpp/common/brent.hpp"
#include "fracpp/common/validate.hpp"

namespace fracpp::control {

namespace {

std::string point_string(const Eigen::Ref<const Eigen::VectorXd>& x) {
  std::ostringstream os;
  os << "[";
  for (Eigen::Index i = 0; i < x.size(); ++i) os << (i ? ", " : "") << detail::format_double(x(i));
  os << "]";
  return os.str();
}

void require_finite_vector(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index size, const char* name) {
  if (x.size() != size) {
    throw std::invalid_argument(std::string(name) + " must have " + std::to_string(size) + " entries, got " +
                                std::to_string(x.size()));
  }
  if (!x.allFinite()) throw std::invalid_argument(std::string(name) + " must be finite, got " + point_string(x));
}

Eigen::VectorXd eval_f(const AffineFoSystem& s, const Eigen::Ref<const Eigen::VectorXd>& x) {
  Eigen::VectorXd out(s.n_states);
  s.f(x, out);
  return out;
}
Eigen::MatrixXd eval_g(const AffineFoSystem& s, const Eigen::Ref<const Eigen::VectorXd>& x) {
  Eigen::MatrixXd out(s.n_states, s.n_inputs);
  s.g(x, out);
  return out;
}
Eigen::VectorXd eval_h(const AffineFoSystem& s, const Eigen::Ref<const Eigen::VectorXd>& x) {
  Eigen::VectorXd out(s.n_outputs);
  s.h(x, out);
  return out;
}

// Central differences of a vector map (step cbrt(eps) max(1, |x_j|): the error balances the
// O(h^2) truncation against rounding).
template <class Map>
Eigen::MatrixXd central_jacobian(Map&& map, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index rows) {
  const double c = std::cbrt(std::numeric_limits<double>::epsilon());
  Eigen::MatrixXd jac(rows, x.size());
  Eigen::VectorXd xp = x, xm = x;
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double h = c * std::max(1.0, std::abs(x(j)));
    xp(j) = x(j) + h;
    xm(j) = x(j) - h;
    jac.col(j) = (map(xp) - map(xm)) / (xp(j) - xm(j));
    xp(j) = xm(j) = x(j);
  }
  return jac;
}

double rank_ratio(const Eigen::MatrixXd& m) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const auto& sv = svd.singularValues();
  if (sv.size() == 0 || !(sv(0) > 0.0)) return 0.0;
  return sv(sv.size() - 1) / sv(0);
}

void check_options(const LinearizationOptions& o) {
  require_in_range(o.tol, 0.0, 1.0, "tol");
  require_in_range(o.rank_tol, 0.0, 1.0, "rank_tol");
}

// x0 followed by the columns of points, all checked.
std::vector<Eigen::VectorXd> region(const AffineFoSystem& s, const Eigen::Ref<const Eigen::VectorXd>& x0,
                                    const Eigen::Ref<const Eigen::MatrixXd>& points) {
  require_finite_vector(x0, s.n_states, "x0");
  if (points.cols() > 0 && points.rows() != s.n_states) {
    throw std::invalid_argument("points must have n_states = " + std::to_string(s.n_states) +
                                " rows (one point per column), got " + std::to_string(points.rows()));
  }
  std::vector<Eigen::VectorXd> out{x0};
  for (Eigen::Index k = 0; k < points.cols(); ++k) {
    if (!points.col(k).allFinite()) {
      throw std::invalid_argument("points must be finite, column " + std::to_string(k) + " is " +
                                  point_string(points.col(k)));
    }
    out.emplace_back(points.col(k));
  }
  return out;
}

}  // namespace

void validate(const AffineFoSystem& s) {
  require_in_range(s.alpha, 0.0, 2.0, "alpha");
  if (s.n_states < 1) throw std::invalid_argument("n_states must be >= 1, got " + std::to_string(s.n_states));
  if (s.n_inputs < 1) throw std::invalid_argument("n_inputs must be >= 1, got " + std::to_string(s.n_inputs));
  if (s.n_outputs < 1) throw std::invalid_argument("n_outputs must be >= 1, got " + std::to_string(s.n_outputs));
  if (!s.f) throw std::invalid_argument("f must be given");
  if (!s.g) throw std::invalid_argument("g must be given");
  if (!s.h) throw std::invalid_argument("h must be given");
}

Eigen::MatrixXd f_jacobian(const AffineFoSystem& s, const Eigen::Ref<const Eigen::VectorXd>& x) {
  validate(s);
  require_finite_vector(x, s.n_states, "x");
  if (s.f_jacobian) {
    Eigen::MatrixXd j(s.n_states, s.n_states);
    s.f_jacobian(x, j);
    return j;
  }
  return central_jacobian([&](const Eigen::VectorXd& p) { return eval_f(s, p); }, x, s.n_states);
}

Eigen::MatrixXd h_jacobian(const AffineFoSystem& s, const Eigen::Ref<const Eigen::VectorXd>& x) {
  validate(s);
  require_finite_vector(x, s.n_states, "x");
  if (s.h_jacobian) {
    Eigen::MatrixXd j(s.n_outputs, s.n_states);
    s.h_jacobian(x, j);
    return j;
  }
  return central_jacobian([&](const Eigen::VectorXd& p) { return eval_h(s, p); }, x, s.n_outputs);
}

JacobianLinearization jacobian_linearization(const AffineFoSystem& s, const Eigen::Ref<const Eigen::VectorXd>& x0,
                                             const Eigen::Ref<const Eigen::VectorXd>& u0) {
  validate(s);
  require_finite_vector(x0, s.n_states, "x0");
  require_finite_vector(u0, s.n_inputs, "u0");
  JacobianLinearization r;
  r.x0 = x0;
  r.u0 = u0;
  const Eigen::VectorXd u = u0;
  r.A = f_jacobian(s, x0) +
        central_jacobian([&](const Eigen::VectorXd& p) -> Eigen::VectorXd { return eval_g(s, p) * u; }, x0, s.n_states);
  r.B = eval_g(s, x0);
  r.C = h_jacobian(s, x0);
  r.y0 = eval_h(s, x0);
  r.residual = eval_f(s, x0) + r.B * u;
  return r;
}

std::string to_string(LinearizationKind kind) {
  return kind == LinearizationKind::input_state ? "input_state" : "input_output";
}

void LinearizingControl::allocate() {
  const Eigen::Index n = system_->n_states, p = system_->n_inputs;
  fx_.resize(n);
  rhs_.resize(n);
  u_s_.resize(p);
  tp_.resize(p);
  tpp_.resize(p, p);
  gx_.resize(n, p);
  sig_.resize(p, p);
  m_.resize(p, p);
  mb_ = Eigen::MatrixXd::Identity(p, p);
  lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(p);
}

void LinearizingControl::compute(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  const AffineFoSystem& s = *system_;
  s.f(x, fx_);
  s.g(x, gx_);
  if (!fx_.allFinite() || !gx_.allFinite()) {
    throw std::domain_error("f(x) or G(x) is not finite at x = " + point_string(x) +
                            ": the process model gives no linearizing control there");
  }
  if (kind_ == LinearizationKind::input_state) {
    // G^+ = (G^T G)^-1 G^T: exact for a matched system (the right-hand side lies in range G).
    m_.noalias() = gx_.transpose() * gx_;
    rhs_.noalias() = A_ * (x - x0_);
    rhs_ -= fx_;
    lu_.compute(m_);
    if (!(lu_.rcond() > rank_tol_ * rank_tol_)) {
      throw std::domain_error("G(x) has rank < n_inputs at x = " + point_string(x) +
                              ": the linearizing control is not defined there (outside the checked region)");
    }
    tp_.noalias() = gx_.transpose() * rhs_;
    u_s_ = lu_.solve(tp_);
    tpp_.noalias() = gx_.transpose() * B_;
    sig_ = lu_.solve(tpp_);
  } else {
    m_.noalias() = crow_ * gx_;
    lu_.compute(m_);
    if (!(lu_.rcond() > rank_tol_)) {
      throw std::domain_error("the decoupling matrix E(x) is singular at x = " + point_string(x) +
                              ": the linearizing control is not defined there (outside the checked region)");
    }
    tp_.noalias() = -(crow_ * fx_);
    u_s_ = lu_.solve(tp_);
    sig_ = lu_.solve(mb_);
  }
}

void LinearizingControl::evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& v,
                                  Eigen::Ref<Eigen::VectorXd> u) const {
  require_finite_vector(x, system_->n_states, "x");
  require_finite_vector(v, system_->n_inputs, "v");
  if (u.size() != system_->n_inputs) {
    throw std::invalid_argument("u must have n_inputs = " + std::to_string(system_->n_inputs) + " entries");
  }
  compute(x);
  u.noalias() = sig_ * v;
  u += u_s_;
}

Eigen::VectorXd LinearizingControl::evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                                             const Eigen::Ref<const Eigen::VectorXd>& v) const {
  Eigen::VectorXd u(system_->n_inputs);
  evaluate(x, v, u);
  return u;
}

Eigen::VectorXd LinearizingControl::s(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  require_finite_vector(x, system_->n_states, "x");
  compute(x);
  return u_s_;
}

Eigen::MatrixXd LinearizingControl::sigma(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  require_finite_vector(x, system_->n_states, "x");
  compute(x);
  return sig_;
}

Eigen::VectorXd LinearizingControl::transform(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  require_finite_vector(x, system_->n_states, "x");
  return tm_ * x + tc_;
}

Eigen::VectorXd LinearizingControl::inverse_transform(const Eigen::Ref<const Eigen::VectorXd>& z) const {
  require_finite_vector(z, system_->n_states, "z");
  return tm_inv_ * (z - tc_);
}

LinearizingControl input_state_linearize(const AffineFoSystem& system, const Eigen::Ref<const Eigen::VectorXd>& x0,
                                         const Eigen::Ref<const Eigen::MatrixXd>& points,
                                         const LinearizationOptions& options, const Eigen::MatrixXd* A_target) {
  validate(system);
  check_options(options);
  const auto pts = region(system, x0, points);
  const Eigen::Index n = system.n_states, p = system.n_inputs;
  if (p > n) {
    throw std::invalid_argument("input-state linearization needs n_inputs <= n_states, got " + std::to_string(p) +
                                " > " + std::to_string(n));
  }
  LinearizingControl lc;
  lc.kind_ = LinearizationKind::input_state;
  lc.system_ = std::make_shared<const AffineFoSystem>(system);
  lc.rank_tol_ = options.rank_tol;
  lc.x0_ = x0;
  const Eigen::VectorXd f0 = eval_f(system, x0);
  const Eigen::MatrixXd g0 = eval_g(system, x0);
  if (!f0.allFinite() || !g0.allFinite()) {
    throw std::invalid_argument("f(x0) and G(x0) must be finite at x0 = " + point_string(x0));
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(g0, Eigen::ComputeFullU | Eigen::ComputeThinV);
  const double ratio0 = rank_ratio(g0);
  if (!(ratio0 >= options.rank_tol)) {
    throw std::domain_error("rank G(x0) < n_inputs = " + std::to_string(p) + " at x0 = " + point_string(x0) +
                            " (rank condition of theorem 5: rank G = p)");
  }
  const Eigen::MatrixXd Q = svd.matrixU().leftCols(p);
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n) - Q * Q.transpose();
  lc.u0_ = -svd.solve(f0);
  const double eq = (P * f0).norm() / (1.0 + f0.norm());
  if (eq > options.tol) {
    throw std::domain_error("x0 = " + point_string(x0) +
                            " is not an equilibrium for any constant input: the part of f(x0) outside range G(x0) "
                            "has relative size " + detail::format_double(eq) + " (it must be 0)");
  }
  if (A_target) {
    if (A_target->rows() != n || A_target->cols() != n || !A_target->allFinite()) {
      throw std::invalid_argument("A_target must be a finite n_states x n_states matrix");
    }
    lc.A_ = *A_target;
  } else {
    lc.A_ = jacobian_linearization(system, x0, lc.u0_).A;
  }
  lc.B_ = g0;
  double worst = eq, min_ratio = ratio0;
  for (const auto& x : pts) {
    const Eigen::VectorXd fx = eval_f(system, x);
    const Eigen::MatrixXd gx = eval_g(system, x);
    if (!fx.allFinite() || !gx.allFinite()) {
      throw std::invalid_argument("f and G must be finite at x = " + point_string(x));
    }
    const double ratio = rank_ratio(gx);
    min_ratio = std::min(min_ratio, ratio);
    if (!(ratio >= options.rank_tol)) {
      throw std::domain_error("rank G(x) < n_inputs = " + std::to_string(p) + " at x = " + point_string(x) +
                              " (rank condition: G(x) must have full column rank over the region)");
    }
    const double matched = (P * gx).norm() / (1.0 + gx.norm());
    worst = std::max(worst, matched);
    if (matched > options.tol) {
      throw std::domain_error("range G(x) differs from range G(x0) at x = " + point_string(x) + " (relative " +
                              detail::format_double(matched) +
                              "): the nonlinearity is not matched, input-state linearization with an affine "
                              "transformation needs range G constant over the region");
    }
    const Eigen::VectorXd lin = lc.A_ * (x - x0);
    const double affine = (P * (fx - f0 - lin)).norm() / (1.0 + fx.norm() + lin.norm());
    worst = std::max(worst, affine);
    if (affine > options.tol) {
      throw std::domain_error("the part of f outside range G is not affine (equal to A (x - x0)) at x = " +
                              point_string(x) + " (relative " + detail::format_double(affine) +
                              "): no state feedback cancels it, and a nonlinear change of coordinates would need "
                              "the chain rule, which D^alpha does not obey");
    }
  }
  lc.max_residual_ = worst;
  lc.min_rank_ratio_ = min_ratio;
  lc.tm_ = Eigen::MatrixXd::Identity(n, n);
  lc.tm_inv_ = lc.tm_;
  lc.tc_ = -x0;
  lc.C_ = h_jacobian(system, x0);
  lc.y_offset_ = eval_h(system, x0);
  lc.allocate();
  return lc;
}

LinearizingControl input_output_linearize(const AffineFoSystem& system, const Eigen::Ref<const Eigen::VectorXd>& x0,
                                          const Eigen::Ref<const Eigen::MatrixXd>& points,
                                          const LinearizationOptions& options) {
  validate(system);
  check_options(options);
  const auto pts = region(system, x0, points);
  const Eigen::Index n = system.n_states, p = system.n_inputs, m = system.n_outputs;
  if (m != p) {
    throw std::invalid_argument("input-output linearization needs as many outputs as inputs, got n_outputs = " +
                                std::to_string(m) + ", n_inputs = " + std::to_string(p));
  }
  LinearizingControl lc;
  lc.kind_ = LinearizationKind::input_output;
  lc.system_ = std::make_shared<const AffineFoSystem>(system);
  lc.rank_tol_ = options.rank_tol;
  lc.x0_ = x0;
  std::vector<Eigen::VectorXd> fs, hs;
  std::vector<Eigen::MatrixXd> gs;
  for (const auto& x : pts) {
    fs.push_back(eval_f(system, x));
    gs.push_back(eval_g(system, x));
    hs.push_back(eval_h(system, x));
    if (!fs.back().allFinite() || !gs.back().allFinite() || !hs.back().allFinite()) {
      throw std::invalid_argument("f, G and h must be finite at x = " + point_string(x));
    }
  }
  const Eigen::MatrixXd Ch = h_jacobian(system, x0);
  const Eigen::MatrixXd Jf = f_jacobian(system, x0);
  double worst = 0.0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Eigen::VectorXd lin = Ch * (pts[k] - x0);
    const double r = (hs[k] - hs[0] - lin).norm() / (1.0 + hs[k].norm() + lin.norm());
    worst = std::max(worst, r);
    if (r > options.tol) {
      throw std::domain_error("h is not affine at x = " + point_string(pts[k]) + " (relative " +
                              detail::format_double(r) +
                              "): input-output linearization of an FO system needs y affine in x, since D^alpha "
                              "does not obey the chain rule (eq. 3.87)");
    }
  }
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> offsets;
  Eigen::VectorXi rdeg(m);
  Eigen::MatrixXd crow(m, n);
  for (Eigen::Index j = 0; j < m; ++j) {
    Eigen::RowVectorXd c = Ch.row(j);
    double d = hs[0](j) - c.dot(x0);
    int r = 0;
    for (int k = 1; k <= n; ++k) {
      rows.push_back(c);
      offsets.push_back(d);
      auto cg_size = [&](std::size_t i) { return (c * gs[i]).norm() / (1.0 + c.norm() * gs[i].norm()); };
      if (cg_size(0) > options.tol) {
        r = k;
        break;
      }
      for (std::size_t i = 1; i < pts.size(); ++i) {
        if (cg_size(i) > options.tol) {
          throw std::domain_error("relative degree of output " + std::to_string(j) +
                                  " is not defined: C_" + std::to_string(k - 1) + " G(x) is 0 at x0 but not at x = " +
                                  point_string(pts[i]));
        }
        worst = std::max(worst, cg_size(i));
      }
      worst = std::max(worst, cg_size(0));
      const Eigen::RowVectorXd cnext = c * Jf;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const double lin = cnext.dot(pts[i] - x0);
        const double res = std::abs(c.dot(fs[i]) - c.dot(fs[0]) - lin) / (1.0 + std::abs(c.dot(fs[i])) + std::abs(lin));
        worst = std::max(worst, res);
        if (res > options.tol) {
          throw std::domain_error(
              "output " + std::to_string(j) + ": D^alpha of y^(" + std::to_string(k - 1) + ") = C_" +
              std::to_string(k - 1) + " f(x) is not affine in x (at x = " + point_string(pts[i]) + ", relative " +
              detail::format_double(res) +
              "), and its next fractional derivative has no closed form since D^alpha does not obey the chain rule: "
              "input-output linearization of relative degree > " + std::to_string(k) + " is not available");
        }
      }
      d = c.dot(fs[0]) - cnext.dot(x0);
      c = cnext;
    }
    if (r == 0) {
      throw std::domain_error("relative degree of output " + std::to_string(j) + " is not defined: C_k G(x) = 0 for k < " +
                              std::to_string(n) + " (the input does not reach the output)");
    }
    rdeg(j) = r;
    crow.row(j) = rows.back();
  }
  const Eigen::Index nr = static_cast<Eigen::Index>(rows.size());
  if (nr > n) throw std::domain_error("the relative degrees sum to more than n_states: the output rows are dependent");
  Eigen::MatrixXd cs(nr, n);
  Eigen::VectorXd ds(nr);
  for (Eigen::Index i = 0; i < nr; ++i) {
    cs.row(i) = rows[static_cast<std::size_t>(i)];
    ds(i) = offsets[static_cast<std::size_t>(i)];
  }
  if (!(rank_ratio(cs) >= options.rank_tol)) {
    throw std::domain_error("the rows C_{j,k} of the outputs and their fractional derivatives are linearly dependent: "
                            "z = T(x) is not a change of coordinates");
  }
  double min_ratio = 1.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double ratio = rank_ratio(crow * gs[i]);
    min_ratio = std::min(min_ratio, ratio);
    if (!(ratio >= options.rank_tol)) {
      throw std::domain_error("the decoupling matrix E(x) is singular at x = " + point_string(pts[i]) +
                              ": the relative degree is not defined there");
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(cs, Eigen::ComputeFullV);
  lc.tm_.resize(n, n);
  lc.tm_.topRows(nr) = cs;
  lc.tc_.resize(n);
  lc.tc_.head(nr) = ds;
  if (nr < n) {
    const Eigen::MatrixXd N = svd.matrixV().rightCols(n - nr).transpose();
    lc.tm_.bottomRows(n - nr) = N;
    lc.tc_.tail(n - nr) = -N * x0;
  }
  lc.tm_inv_ = lc.tm_.inverse();
  lc.A_ = Eigen::MatrixXd::Zero(nr, nr);
  lc.B_ = Eigen::MatrixXd::Zero(nr, p);
  lc.C_ = Eigen::MatrixXd::Zero(m, nr);
  Eigen::Index first = 0;
  for (Eigen::Index j = 0; j < m; ++j) {
    for (Eigen::Index i = 0; i + 1 < rdeg(j); ++i) lc.A_(first + i, first + i + 1) = 1.0;
    lc.B_(first + rdeg(j) - 1, j) = 1.0;
    lc.C_(j, first) = 1.0;
    first += rdeg(j);
  }
  lc.y_offset_ = Eigen::VectorXd::Zero(m);
  lc.relative_degree_ = rdeg;
  lc.crow_ = crow;
  lc.max_residual_ = worst;
  lc.min_rank_ratio_ = min_ratio;
  lc.allocate();
  lc.u0_ = lc.s(x0);
  return lc;
}

LinearizedModel::LinearizedModel(LinearizingControl control, Eigen::MatrixXd K)
    : control_(std::move(control)), K_(std::move(K)) {
  const Eigen::Index p = control_.system().n_inputs, l = control_.linear_dimension();
  if (K_.size() == 0) K_ = Eigen::MatrixXd::Zero(p, l);
  if (K_.rows() != p || K_.cols() != l) {
    throw std::invalid_argument("K must be n_inputs x linear_dimension = " + std::to_string(p) + " x " +
                                std::to_string(l) + ", got " + std::to_string(K_.rows()) + " x " +
                                std::to_string(K_.cols()));
  }
  if (!K_.allFinite()) throw std::invalid_argument("K must be finite");
  alpha_ = Eigen::VectorXd::Constant(control_.system().n_states, control_.system().alpha);
  z_.resize(l);
  v_.resize(p);
  u_.resize(p);
  fx_.resize(control_.system().n_states);
  gx_.resize(control_.system().n_states, p);
}

void LinearizedModel::rhs(double, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& r,
                          Eigen::Ref<Eigen::VectorXd> dx) const {
  const Eigen::Index l = control_.linear_dimension();
  z_.noalias() = control_.transform_matrix().topRows(l) * x;
  z_ += control_.transform_offset().head(l);
  v_ = r;
  v_.noalias() -= K_ * z_;
  control_.evaluate(x, v_, u_);
  const AffineFoSystem& s = control_.system();
  s.f(x, fx_);
  s.g(x, gx_);
  dx = fx_;
  dx.noalias() += gx_ * u_;
}

void LinearizedModel::output(double, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>&,
                             Eigen::Ref<Eigen::VectorXd> y) const {
  control_.system().h(x, y);
}

StaticInverse::StaticInverse(std::function<double(double)> map, double u_min, double u_max, int grid)
    : map_(std::move(map)), u_min_(u_min), u_max_(u_max) {
  if (!map_) throw std::invalid_argument("map must be given");
  require_finite(u_min, "u_min");
  require_finite(u_max, "u_max");
  if (!(u_min < u_max)) {
    throw std::invalid_argument("u_min must be < u_max, got " + detail::format_double(u_min) + " and " +
                                detail::format_double(u_max));
  }
  if (grid < 2) throw std::invalid_argument("grid must be >= 2, got " + std::to_string(grid));
  ugrid_ = Eigen::VectorXd::LinSpaced(grid + 1, u_min, u_max);
  wgrid_.resize(grid + 1);
  for (Eigen::Index i = 0; i <= grid; ++i) {
    wgrid_(i) = map_(ugrid_(i));
    if (!std::isfinite(wgrid_(i))) {
      throw std::invalid_argument("the static map must be finite on [u_min, u_max], got " +
                                  detail::format_double(wgrid_(i)) + " at u = " + detail::format_double(ugrid_(i)));
    }
  }
  increasing_ = wgrid_(grid) > wgrid_(0);
  for (Eigen::Index i = 0; i < grid; ++i) {
    const double dw = wgrid_(i + 1) - wgrid_(i);
    if (!(increasing_ ? dw > 0.0 : dw < 0.0)) {
      throw std::domain_error("the static map is not strictly monotone on [u_min, u_max]: between u = " +
                              detail::format_double(ugrid_(i)) + " and " + detail::format_double(ugrid_(i + 1)) +
                              " it goes from " + detail::format_double(wgrid_(i)) + " to " +
                              detail::format_double(wgrid_(i + 1)) + ", so it has no inverse there");
    }
  }
  w_lo_ = std::min(wgrid_(0), wgrid_(grid));
  w_hi_ = std::max(wgrid_(0), wgrid_(grid));
}

double StaticInverse::operator()(double w) const {
  if (std::isnan(w)) throw std::invalid_argument("w must not be NaN");
  saturated_ = w < w_lo_ || w > w_hi_;
  if (w <= w_lo_) return increasing_ ? u_min_ : u_max_;
  if (w >= w_hi_) return increasing_ ? u_max_ : u_min_;
  const Eigen::Index last = wgrid_.size() - 1;
  // The bracket [u_i, u_i+1] with w between w_i and w_i+1 (bisection on the table).
  Eigen::Index lo = 0, hi = last;
  while (hi - lo > 1) {
    const Eigen::Index mid = (lo + hi) / 2;
    if ((wgrid_(mid) < w) == increasing_) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  auto g = [&](double u) { return map_(u) - w; };
  return detail::brent_root(g, ugrid_(lo), ugrid_(hi), wgrid_(lo) - w, wgrid_(hi) - w, 1e-12 * (u_max_ - u_min_));
}

AffineFoSystem chuck_heater_system() {
  AffineFoSystem s;
  s.alpha = 0.5;
  s.n_states = s.n_inputs = s.n_outputs = 1;
  s.f = [](const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out) { out(0) = -x(0) / 21.0; };
  s.g = [](const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::MatrixXd> out) { out(0, 0) = 1.0 / 21.0; };
  s.h = [](const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out) { out(0) = x(0) - 10.0; };
  s.f_jacobian = [](const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::MatrixXd> out) {
    out(0, 0) = -1.0 / 21.0;
  };
  s.h_jacobian = [](const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::MatrixXd> out) { out(0, 0) = 1.0; };
  return s;
}

double ChuckHeaterLinearization::input(double v) const {
  if (std::isnan(v)) throw std::invalid_argument("v must not be NaN");
  // w = s + sigma v with s = x0 = y0 + 10 and sigma = 1 (constant: the state does not enter).
  return inverse(y0 + 10.0 + v);
}

ChuckHeaterLinearization linearize_chuck_heater(double y0, double u_min, double u_max, double power_min,
                                                double power_max) {
  require_finite(y0, "y0");
  const auto plant = std::make_shared<const identify::ChuckHeater>(1.0, u_min, power_min, power_max);
  const AffineFoSystem sys = chuck_heater_system();
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(1, y0 + 10.0);
  LinearizingControl lc = input_state_linearize(sys, x0, Eigen::MatrixXd(1, 0));
  StaticInverse inv([plant](double u) { return plant->power(u); }, u_min, u_max, 400);
  return ChuckHeaterLinearization{std::move(lc), std::move(inv), y0};
}

namespace {

void check_gain_kind(const std::string& kind) {
  if (kind != "relative" && kind != "absolute" && kind != "potential") {
    throw std::invalid_argument("kind must be 'relative', 'absolute' or 'potential', got '" + kind + "'");
  }
}

// The input whose static output (the table's piecewise-linear map) is y: the inverse interpolant.
double table_input_at_output(const identify::NonlinearGains& g, double y) {
  const Eigen::VectorXd& us = g.u();
  const Eigen::VectorXd& ys = g.y();
  const Eigen::Index n = us.size();
  const bool up = ys(n - 1) > ys(0);
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    if (!(up ? ys(i + 1) > ys(i) : ys(i + 1) < ys(i))) {
      throw std::domain_error("the gain table's outputs must be strictly monotone to look K_a up at an output");
    }
  }
  if (up ? y <= ys(0) : y >= ys(0)) return us(0);
  if (up ? y >= ys(n - 1) : y <= ys(n - 1)) return us(n - 1);
  Eigen::Index i = 0;
  while (i + 2 < n && (up ? y > ys(i + 1) : y < ys(i + 1))) ++i;
  return us(i) + (y - ys(i)) * (us(i + 1) - us(i)) / (ys(i + 1) - ys(i));
}

}  // namespace

std::function<double(double)> scheduled_gain(const identify::NonlinearGains& gains, const std::string& kind) {
  check_gain_kind(kind);
  auto g = std::make_shared<const identify::NonlinearGains>(gains);
  if (kind == "relative") {
    g->relative_at_output(g->y()(0));  // throws now for a non-monotone table
    return [g](double y) { return g->relative_at_output(y); };
  }
  if (kind == "potential") {
    g->potential_at_output(g->y()(0));
    return [g](double y) { return g->potential_at_output(y); };
  }
  table_input_at_output(*g, g->y()(0));
  return [g](double y) { return g->absolute_at_input(table_input_at_output(*g, y)); };
}

Eigen::VectorXd gain_compensation(const identify::NonlinearGains& gains, const std::string& kind,
                                  const Eigen::Ref<const Eigen::VectorXd>& v) {
  const auto k = scheduled_gain(gains, kind);
  const Eigen::VectorXd& us = gains.u();
  const Eigen::VectorXd& ys = gains.y();
  const double ul = us(0), uh = us(us.size() - 1), tl = ys(0), th = ys(ys.size() - 1);
  Eigen::VectorXd u(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    require_finite(v(i), "v");
    const double gain = k(v(i));
    if (!(std::isfinite(gain) && gain != 0.0)) {
      throw std::domain_error("the " + kind + " gain is " + detail::format_double(gain) + " at the output " +
                              detail::format_double(v(i)) + ": no compensation");
    }
    const double raw = kind == "potential" ? uh - (th - v(i)) / gain : ul + (v(i) - tl) / gain;
    u(i) = std::min(uh, std::max(ul, raw));
  }
  return u;
}

CompensatedFoPi::CompensatedFoPi(const FoPid& controller, FoPidBlockOptions options, StaticInverse inverse)
    : compensation_(Compensation::linearizing), inverse_(std::make_unique<StaticInverse>(std::move(inverse))) {
  options.u_min = inverse_->w_min();
  options.u_max = inverse_->w_max();
  block_ = std::make_unique<FoPidBlock>(controller, options);
}

CompensatedFoPi::CompensatedFoPi(const FoPid& controller, FoPidBlockOptions options, std::function<double(double)> gain)
    : compensation_(Compensation::gain_scheduled),
      block_(std::make_unique<FoPidBlock>(controller, options)),
      gain_(std::move(gain)) {
  if (!gain_) throw std::invalid_argument("gain must be given");
}

double CompensatedFoPi::update(double reference, double measurement) {
  require_finite(reference, "reference");
  require_finite(measurement, "measurement");
  if (compensation_ == Compensation::linearizing) {
    v_ = block_->update(reference, measurement);
    return (*inverse_)(v_);
  }
  const double k = gain_(reference);
  if (!(std::isfinite(k) && k > 0.0)) {
    throw std::domain_error("the scheduled gain must be finite and > 0, got " + detail::format_double(k) +
                            " at the set point " + detail::format_double(reference));
  }
  v_ = block_->update(reference / k, measurement / k);
  return v_;
}

void CompensatedFoPi::reset() {
  block_->reset();
  v_ = 0.0;
}

CompensatedLoopRun run_chuck_heater_loop(CompensatedFoPi& controller, identify::ChuckHeater& plant,
                                         const Eigen::Ref<const Eigen::VectorXd>& reference) {
  require_nonempty(static_cast<std::size_t>(reference.size()), "reference");
  if (!reference.allFinite()) throw std::invalid_argument("reference must be finite");
  const Eigen::Index n = reference.size();
  const double dt = plant.dt();
  if (std::abs(controller.block().dt() - dt) > 1e-12 * dt) {
    throw std::invalid_argument("the controller's dt (" + detail::format_double(controller.block().dt()) +
                                ") must equal the plant's (" + detail::format_double(dt) + ")");
  }
  CompensatedLoopRun run;
  run.t = Eigen::VectorXd::LinSpaced(n, 0.0, dt * static_cast<double>(n - 1));
  run.reference = reference;
  run.output.resize(n);
  run.input.resize(n);
  run.pi_output.resize(n);
  double y = plant.output();
  for (Eigen::Index k = 0; k < n; ++k) {
    run.output(k) = y;
    run.input(k) = controller.update(reference(k), y);
    run.pi_output(k) = controller.pi_output();
    y = plant.step(run.input(k));
  }
  std::vector<int> starts{0};
  for (Eigen::Index k = 1; k < n; ++k)
    if (reference(k) != reference(k - 1)) starts.push_back(static_cast<int>(k));
  run.segment_start = Eigen::Map<const Eigen::VectorXi>(starts.data(), static_cast<Eigen::Index>(starts.size()));
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const Eigen::Index a = starts[i], b = i + 1 < starts.size() ? starts[i + 1] : n;
    const double y_start = run.output(a), step = reference(a) - y_start;
    StepMetrics m;
    if (b - a >= 2 && std::abs(step) > 1e-12) {
      const Eigen::VectorXd ts = run.t.segment(a, b - a).array() - run.t(a);
      const Eigen::VectorXd ys = run.output.segment(a, b - a).array() - y_start;
      m = step_metrics(ts, ys, run.input.segment(a, b - a), step);
    }
    run.metrics.push_back(m);
  }
  return run;
}

}  // namespace fracpp::control
