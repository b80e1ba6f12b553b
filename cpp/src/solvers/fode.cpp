#include "fracpp/solvers/fode.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fracpp/calculus/convolution.hpp"
#include "fracpp/calculus/weights.hpp"
#include "fracpp/common/interrupt.hpp"
#include "fracpp/common/validate.hpp"
#include "fracpp/solvers/nested_history.hpp"

namespace fracpp {

namespace {

constexpr Eigen::Index kMaxSteps = 200'000'000;

// Weights of one distinct order, in the form y_n = T_n + h^alpha [ sum_{j<n} w_{n-j} f_j
// + boundary_n f_0 + sum_k start(n, k) f_k + w_0 f_n ].
struct OrderData {
  double alpha = 0.0;
  double h_alpha = 0.0;
  Eigen::VectorXd w;          // corrector / implicit weights
  Eigen::VectorXd predictor;  // PredictorCorrector only (predictor[0] = 0)
  Eigen::VectorXd boundary;   // product integration only
  Eigen::MatrixXd start;      // FLMM starting weights, (N+1) x s
};

// Product-integration rectangle weights (Diethelm, Ford & Freed 2002, eq. (3.5)) as a
// convolution kernel of lags: w_0 = 0, w_k = (k^alpha - (k-1)^alpha) / Gamma(alpha + 1),
// via expm1/log1p so large lags do not cancel.
Eigen::VectorXd rectangle_weights(double alpha, Eigen::Index n) {
  Eigen::VectorXd w(n);
  const double g = std::tgamma(alpha + 1.0);
  w(0) = 0.0;
  for (Eigen::Index k = 1; k < n; ++k) {
    const double kd = static_cast<double>(k);
    w(k) = k == 1 ? 1.0 / g
                  : -std::pow(kd, alpha) * std::expm1(alpha * std::log1p(-1.0 / kd)) / g;
  }
  return w;
}

// Coefficients of ((1 + z) / (2 (1 - z)))^alpha, the fractional trapezoidal generating
// function (Lubich 1986, eq. (2.6) with the trapezoidal rule).
Eigen::VectorXd trapezoidal_flmm_weights(double alpha, Eigen::Index n) {
  Eigen::VectorXd plus(2), minus(2);
  plus << 1.0, 1.0;
  minus << 1.0, -1.0;
  const Eigen::VectorXd a = power_series_power(plus, alpha, n);
  const Eigen::VectorXd b = power_series_power(minus, -alpha, n);
  return causal_convolution(a, b) * std::pow(2.0, -alpha);
}

// Lubich's index set {k + j alpha <= p - 1} for p = 2 (Lubich 1986, thm 2.4), at most 6
// exponents (the Vandermonde system gets ill-conditioned beyond).
std::vector<double> flmm_exponents(double alpha) {
  std::vector<double> g;
  for (int k = 0; k <= 1; ++k) {
    for (int j = 0; j <= 20; ++j) {
      const double v = k + j * alpha;
      if (v <= 1.0 + 1e-12) g.push_back(v);
    }
  }
  std::sort(g.begin(), g.end());
  std::vector<double> out;
  for (double v : g) {
    if (out.empty() || v - out.back() > 1e-6) out.push_back(v);
  }
  if (out.size() > 6) out.resize(6);
  return out;
}

std::string at_step(Eigen::Index n, double t) {
  std::ostringstream os;
  os.precision(10);
  os << "step " << n << " (t = " << t << "): ";
  return os.str();
}

class Solver {
 public:
  Solver(const FodeModel& model, double t0, double t_end,
         const Eigen::Ref<const Eigen::MatrixXd>& y0, double dt, const FodeOptions& opt,
         const Eigen::Ref<const Eigen::MatrixXd>& u)
      : model_(model), opt_(opt), u_(u) {
    n_ = model.n_states();
    if (n_ < 1) throw std::invalid_argument("the model must have at least one state");
    const Eigen::VectorXd& alpha = model.alpha();
    if (alpha.size() != 1 && alpha.size() != n_) {
      throw std::invalid_argument("alpha must have one order or one per state (" +
                                  std::to_string(n_) + "), got " +
                                  std::to_string(alpha.size()));
    }
    double amax = 0.0;
    for (Eigen::Index i = 0; i < alpha.size(); ++i) {
      require_in_range(alpha(i), 0.0, 2.0, "alpha");
      amax = std::max(amax, alpha(i));
    }
    require_finite(t0, "t_span[0]");
    require_finite(t_end, "t_span[1]");
    if (!(t_end > t0)) {
      throw std::invalid_argument("t_span must be increasing (t_span[1] > t_span[0]), got [" +
                                  detail::format_double(t0) + ", " +
                                  detail::format_double(t_end) + "]");
    }
    N_ = fode_steps(t0, t_end, dt);
    const Eigen::Index m = amax > 1.0 ? 2 : 1;
    if (y0.rows() != n_ || y0.cols() != m) {
      throw std::invalid_argument("y0 must have shape (" + std::to_string(n_) + ", " +
                                  std::to_string(m) + ") (states x ceil(max alpha)), got (" +
                                  std::to_string(y0.rows()) + ", " +
                                  std::to_string(y0.cols()) + ")");
    }
    if (!y0.allFinite()) throw std::invalid_argument("y0 must be finite");
    y0_ = y0;
    if (u.size() != 0) {
      if (u.rows() != model.n_inputs() || u.cols() != N_ + 1) {
        throw std::invalid_argument("u must have shape (" + std::to_string(model.n_inputs()) +
                                    ", " + std::to_string(N_ + 1) +
                                    ") (inputs x grid points), got (" +
                                    std::to_string(u.rows()) + ", " +
                                    std::to_string(u.cols()) + ")");
      }
      if (!u.allFinite()) throw std::invalid_argument("u must be finite");
    }
    if (opt.corrector_iterations < 1) {
      throw std::invalid_argument("corrector_iterations must be >= 1");
    }
    if (opt.newton_max_iterations < 1) {
      throw std::invalid_argument("newton_max_iterations must be >= 1");
    }
    require_positive(opt.newton_tol, "newton_tol");
    require_positive(opt.divergence_limit, "divergence_limit");
    if (opt.block_size < 1) throw std::invalid_argument("block_size must be >= 1");

    t0_ = t0;
    h_ = (t_end - t0) / static_cast<double>(N_);
    zero_u_ = Eigen::VectorXd::Zero(model.n_inputs());
    build_weights(alpha);
    linear_ = dynamic_cast<const LinearFodeModel*>(&model);
  }

  FodeResult run() {
    res_.t = Eigen::VectorXd::LinSpaced(N_ + 1, 0.0, static_cast<double>(N_)) * h_;
    res_.t.array() += t0_;
    res_.t(N_) = t0_ + h_ * static_cast<double>(N_);
    res_.y.resize(n_, N_ + 1);
    F_.resize(N_ + 1, n_);
    f_.resize(n_);
    y_.resize(n_);
    jac_.resize(n_, n_);
    res_.y.col(0) = y0_.col(0);
    if (!eval(0, y0_.col(0), f_)) return stop(0, "the right-hand side is not finite at y0");
    F_.row(0) = f_.transpose();

    // Kernels 0..n-1: corrector/implicit weights of each state; n..2n-1: predictor weights
    // (PredictorCorrector), on the same columns so the block FFTs are shared.
    const bool pc = opt_.method == FodeMethod::PredictorCorrector;
    std::vector<const Eigen::VectorXd*> kernels;
    std::vector<Eigen::Index> columns;
    for (int pass = 0; pass < (pc ? 2 : 1); ++pass) {
      for (Eigen::Index i = 0; i < n_; ++i) {
        const OrderData& od = orders_[state_order_[i]];
        kernels.push_back(pass == 0 ? &od.w : &od.predictor);
        columns.push_back(i);
      }
    }
    NestedHistory hist(F_, kernels, opt_.block_size, columns);
    hist.push(1);

    Eigen::Index first = 1;
    if (n_start_ > 0) {
      if (!starting_steps()) return finish();
      for (Eigen::Index n = 1; n <= n_start_; ++n) hist.push(n + 1);
      first = n_start_ + 1;
    }

    Eigen::VectorXd c(n_), r(n_), yp(n_);
    for (Eigen::Index i = 0; i < n_; ++i) {
      const OrderData& od = orders_[state_order_[i]];
      c(i) = od.h_alpha * od.w(0);
    }
    if (linear_ != nullptr && opt_.method != FodeMethod::PredictorCorrector) {
      // Linear fast path: the implicit step is one solve with a matrix factorised once.
      Eigen::MatrixXd mat = -(c.asDiagonal() * linear_->A());
      mat.diagonal().array() += 1.0;
      linear_lu_.compute(mat);
    }

    for (Eigen::Index n = first; n <= N_; ++n) {
      check_interrupt_every(static_cast<std::size_t>(n), 1024);
      const double t = res_.t(n);
      for (Eigen::Index i = 0; i < n_; ++i) {
        const OrderData& od = orders_[state_order_[i]];
        double hsum = hist.sum(n, i);
        if (od.boundary.size() != 0) hsum += od.boundary(n) * F_(0, i);
        for (Eigen::Index k = 0; k < od.start.cols(); ++k) hsum += od.start(n, k) * F_(k, i);
        r(i) = taylor(i, t) + od.h_alpha * hsum;
      }
      if (opt_.method == FodeMethod::PredictorCorrector) {
        for (Eigen::Index i = 0; i < n_; ++i) {
          const OrderData& od = orders_[state_order_[i]];
          yp(i) = taylor(i, t) + od.h_alpha * hist.sum(n, n_ + i);
        }
        if (!eval(n, yp, f_)) {
          return stop(n, "the right-hand side is not finite at the predictor");
        }
        for (int it = 0; it < opt_.corrector_iterations; ++it) {
          y_ = r + c.cwiseProduct(f_);
          if (!eval(n, y_, f_)) return stop(n, "the right-hand side is not finite");
        }
      } else if (linear_ != nullptr) {
        const auto un = input(n);
        r += c.cwiseProduct(linear_->B() * un);
        y_ = linear_lu_.solve(r);
        f_.noalias() = linear_->A() * y_;
        f_.noalias() += linear_->B() * un;
        ++res_.nfev;
      } else {
        y_ = res_.y.col(n - 1);
        if (!newton(n, c, r)) return finish();
      }
      if (!check(n, y_)) return finish();
      res_.y.col(n) = y_;
      F_.row(n) = f_.transpose();
      hist.push(n + 1);
      done_ = n;
    }
    res_.success = true;
    res_.message = "The solver successfully reached the end of the integration interval.";
    return finish();
  }

 private:
  void build_weights(const Eigen::VectorXd& alpha) {
    const Eigen::Index len = N_ + 1;
    state_order_.resize(n_);
    for (Eigen::Index i = 0; i < n_; ++i) {
      const double a = alpha.size() == 1 ? alpha(0) : alpha(i);
      Eigen::Index idx = -1;
      for (std::size_t q = 0; q < orders_.size(); ++q) {
        if (orders_[q].alpha == a) idx = static_cast<Eigen::Index>(q);
      }
      if (idx < 0) {
        OrderData od;
        od.alpha = a;
        od.h_alpha = std::pow(h_, a);
        switch (opt_.method) {
          case FodeMethod::PredictorCorrector:
            od.predictor = rectangle_weights(a, len);
            [[fallthrough]];
          case FodeMethod::ProductTrapezoidal:
            od.w = product_integration_weights(-a, len);
            od.boundary = product_integration_boundary(-a, len);
            break;
          case FodeMethod::Flmm2Bdf:
          case FodeMethod::Flmm2Trapezoidal: {
            od.w = opt_.method == FodeMethod::Flmm2Bdf ? lubich_weights(-a, len, 2)
                                                       : trapezoidal_flmm_weights(a, len);
            od.start = lubich_starting_weights(od.w, -a, flmm_exponents(a), len);
            n_start_ = std::max(n_start_, od.start.cols() - 1);
            break;
          }
        }
        orders_.push_back(std::move(od));
        idx = static_cast<Eigen::Index>(orders_.size()) - 1;
      }
      state_order_[i] = idx;
    }
    if (n_start_ > N_) n_start_ = N_;
  }

  Eigen::Ref<const Eigen::VectorXd> input(Eigen::Index n) const {
    if (u_.size() == 0) return zero_u_;
    return u_.col(n);
  }

  // T_i(t): Taylor polynomial of the initial values (Caputo), degree ceil(alpha_i) - 1.
  double taylor(Eigen::Index i, double t) const {
    double v = y0_(i, 0);
    if (orders_[state_order_[i]].alpha > 1.0) v += y0_(i, 1) * (t - t0_);
    return v;
  }

  bool eval(Eigen::Index n, const Eigen::Ref<const Eigen::VectorXd>& y,
            Eigen::Ref<Eigen::VectorXd> f) {
    ++res_.nfev;
    model_.rhs(t0_ + h_ * static_cast<double>(n), y, input(n), f);
    return f.allFinite();
  }

  // df/dy at step n and y (f = f(y) already known): analytic when the model has it.
  bool jacobian(Eigen::Index n, const Eigen::VectorXd& y, const Eigen::VectorXd& f,
                Eigen::MatrixXd& jac) {
    if (model_.jacobian(t0_ + h_ * static_cast<double>(n), y, input(n), jac)) {
      ++res_.njev;
      return jac.allFinite();
    }
    Eigen::VectorXd yp = y, fp(n_);
    for (Eigen::Index j = 0; j < n_; ++j) {
      const double d = std::sqrt(std::numeric_limits<double>::epsilon()) *
                       std::max(1.0, std::abs(y(j)));
      yp(j) = y(j) + d;
      if (!eval(n, yp, fp)) return false;
      jac.col(j) = (fp - f) / d;
      yp(j) = y(j);
    }
    return true;
  }

  // Newton for y = r + c .* f(t_n, y), from y_ as initial guess; leaves f_ = f(y_).
  bool newton(Eigen::Index n, const Eigen::VectorXd& c, const Eigen::VectorXd& r) {
    Eigen::MatrixXd mat(n_, n_);
    Eigen::VectorXd g(n_);
    double last_step = std::numeric_limits<double>::infinity();
    for (int it = 0;; ++it) {
      if (!eval(n, y_, f_)) {
        fail(n, "the right-hand side is not finite during the Newton iterations");
        return false;
      }
      g = y_ - r - c.cwiseProduct(f_);
      const double scale = opt_.newton_tol * (1.0 + y_.lpNorm<Eigen::Infinity>());
      if (it > 0 && (g.lpNorm<Eigen::Infinity>() <= scale || last_step <= scale)) {
        res_.max_newton_iterations = std::max<long>(res_.max_newton_iterations, it);
        return true;
      }
      if (it == opt_.newton_max_iterations) {
        std::ostringstream os;
        os << "Newton did not converge in " << it << " iterations (residual "
           << g.lpNorm<Eigen::Infinity>() << ")";
        fail(n, os.str());
        return false;
      }
      if (!jacobian(n, y_, f_, jac_)) {
        fail(n, "the Jacobian is not finite");
        return false;
      }
      mat = -(c.asDiagonal() * jac_);
      mat.diagonal().array() += 1.0;
      Eigen::PartialPivLU<Eigen::MatrixXd> lu(mat);
      const Eigen::VectorXd dy = lu.solve(-g);
      ++res_.newton_iterations;
      if (!dy.allFinite()) {
        fail(n, "the Newton matrix is singular");
        return false;
      }
      y_ += dy;
      last_step = dy.lpNorm<Eigen::Infinity>();
    }
  }

  // FLMM steps 1..s-1: the starting weights couple them, so they are solved together by
  // Newton on n_states * (s-1) unknowns (Garrappa 2018, section 4.1).
  bool starting_steps() {
    const Eigen::Index m = n_start_, dim = n_ * m;
    Eigen::VectorXd x(dim), g(dim), fall(dim), rr(dim), fp(n_);
    Eigen::MatrixXd mat(dim, dim);
    std::vector<Eigen::MatrixXd> jacs(m, Eigen::MatrixXd(n_, n_));
    for (Eigen::Index p = 0; p < m; ++p) x.segment(p * n_, n_) = y0_.col(0);
    for (Eigen::Index p = 1; p <= m; ++p) {
      for (Eigen::Index i = 0; i < n_; ++i) rr((p - 1) * n_ + i) = taylor(i, res_.t(p));
    }
    // weight(i, p, q): coefficient of f_q in step p for state i (q = 0..m).
    auto weight = [&](Eigen::Index i, Eigen::Index p, Eigen::Index q) {
      const OrderData& od = orders_[state_order_[i]];
      double v = q <= p ? od.w(p - q) : 0.0;
      if (q < od.start.cols()) v += od.start(p, q);
      return od.h_alpha * v;
    };
    double last_step = std::numeric_limits<double>::infinity();
    for (int it = 0;; ++it) {
      for (Eigen::Index p = 1; p <= m; ++p) {
        auto fseg = fall.segment((p - 1) * n_, n_);
        if (!eval(p, x.segment((p - 1) * n_, n_), fseg)) {
          return fail(p, "the right-hand side is not finite in the starting steps");
        }
      }
      for (Eigen::Index p = 1; p <= m; ++p) {
        for (Eigen::Index i = 0; i < n_; ++i) {
          double s = weight(i, p, 0) * F_(0, i);
          for (Eigen::Index q = 1; q <= m; ++q) s += weight(i, p, q) * fall((q - 1) * n_ + i);
          g((p - 1) * n_ + i) = x((p - 1) * n_ + i) - rr((p - 1) * n_ + i) - s;
        }
      }
      const double scale = opt_.newton_tol * (1.0 + x.lpNorm<Eigen::Infinity>());
      if (it > 0 && (g.lpNorm<Eigen::Infinity>() <= scale || last_step <= scale)) break;
      if (it == opt_.newton_max_iterations) {
        return fail(1, "Newton did not converge in the starting steps");
      }
      for (Eigen::Index q = 1; q <= m; ++q) {
        const Eigen::VectorXd yq = x.segment((q - 1) * n_, n_);
        const Eigen::VectorXd fq = fall.segment((q - 1) * n_, n_);
        if (!jacobian(q, yq, fq, jacs[q - 1])) return fail(q, "the Jacobian is not finite");
      }
      mat.setIdentity();
      for (Eigen::Index p = 1; p <= m; ++p) {
        for (Eigen::Index q = 1; q <= m; ++q) {
          for (Eigen::Index i = 0; i < n_; ++i) {
            mat.block((p - 1) * n_ + i, (q - 1) * n_, 1, n_) -=
                weight(i, p, q) * jacs[q - 1].row(i);
          }
        }
      }
      const Eigen::VectorXd dx = Eigen::PartialPivLU<Eigen::MatrixXd>(mat).solve(-g);
      ++res_.newton_iterations;
      if (!dx.allFinite()) return fail(1, "the Newton matrix of the starting steps is singular");
      x += dx;
      last_step = dx.lpNorm<Eigen::Infinity>();
    }
    for (Eigen::Index p = 1; p <= m; ++p) {
      y_ = x.segment((p - 1) * n_, n_);
      if (!check(p, y_)) return false;
      res_.y.col(p) = y_;
      F_.row(p) = fall.segment((p - 1) * n_, n_).transpose();
      done_ = p;
    }
    return true;
  }

  bool check(Eigen::Index n, const Eigen::VectorXd& y) {
    if (!y.allFinite()) return fail(n, "the solution is not finite");
    if (y.lpNorm<Eigen::Infinity>() > opt_.divergence_limit) {
      return fail(n, "the solution diverged (|y| > divergence_limit)");
    }
    return true;
  }

  bool fail(Eigen::Index n, const std::string& why) {
    res_.success = false;
    res_.message = at_step(n, t0_ + h_ * static_cast<double>(n)) + why;
    failed_ = true;
    return false;
  }

  FodeResult stop(Eigen::Index n, const std::string& why) {
    fail(n, why);
    return finish();
  }

  FodeResult finish() {
    if (failed_) {
      res_.t.conservativeResize(done_ + 1);
      res_.y.conservativeResize(Eigen::NoChange, done_ + 1);
    }
    return std::move(res_);
  }

  const FodeModel& model_;
  FodeOptions opt_;
  Eigen::Ref<const Eigen::MatrixXd> u_;
  Eigen::VectorXd zero_u_;
  Eigen::Index n_ = 0, N_ = 0, n_start_ = 0, done_ = 0;
  double t0_ = 0.0, h_ = 0.0;
  Eigen::MatrixXd y0_;
  std::vector<OrderData> orders_;
  std::vector<Eigen::Index> state_order_;
  const LinearFodeModel* linear_ = nullptr;
  Eigen::PartialPivLU<Eigen::MatrixXd> linear_lu_;
  Eigen::MatrixXd F_, jac_;
  Eigen::VectorXd f_, y_;
  FodeResult res_;
  bool failed_ = false;
};

}  // namespace

Eigen::Index fode_steps(double t0, double t_end, double dt) {
  require_positive(dt, "dt");
  const double steps = std::ceil((t_end - t0) / dt * (1.0 - 1e-12));
  if (!(steps >= 1.0)) return 1;
  if (steps > static_cast<double>(kMaxSteps)) {
    throw std::invalid_argument("dt is too small for t_span: more than " +
                                std::to_string(kMaxSteps) + " steps");
  }
  return static_cast<Eigen::Index>(steps);
}

FodeResult solve_fode(const FodeModel& model, double t0, double t_end,
                      const Eigen::Ref<const Eigen::MatrixXd>& y0, double dt,
                      const FodeOptions& options, const Eigen::Ref<const Eigen::MatrixXd>& u) {
  Solver solver(model, t0, t_end, y0, dt, options, u);
  return solver.run();
}

}  // namespace fracpp
