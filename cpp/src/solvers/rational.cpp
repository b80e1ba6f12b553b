#include "fracpp/solvers/rational.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "fracpp/approx/continuous.hpp"
#include "fracpp/common/validate.hpp"

namespace fracpp {

namespace {

// Input at `time`: linear between the samples u(:, k) at t(k), held outside [t(0), t(end)].
void interpolate_input(const Eigen::VectorXd& t, const Eigen::MatrixXd& u, double time,
                       Eigen::VectorXd& out) {
  const Eigen::Index nt = t.size();
  if (time <= t(0)) {
    out = u.col(0);
  } else if (time >= t(nt - 1)) {
    out = u.col(nt - 1);
  } else {
    const Eigen::Index k = std::upper_bound(t.data(), t.data() + nt, time) - t.data();  // t(k-1) <= time < t(k)
    const double s = (time - t(k - 1)) / (t(k) - t(k - 1));
    out = (1.0 - s) * u.col(k - 1) + s * u.col(k);
  }
}

// The integer-order system xi' = M xi + N w(t), z = P xi + Q w(t), w = A (x0 + (t - t0) dx0) + B u(t).
struct OdeData {
  Eigen::MatrixXd m, n, p, q, a, b;
  Eigen::VectorXd x0, dx0;
  const Eigen::VectorXd* t = nullptr;
  const Eigen::MatrixXd* u = nullptr;
  double t0 = 0.0;
  Eigen::VectorXd ut, w;  // work

  void input(double time) {
    interpolate_input(*t, *u, time, ut);
    w.noalias() = b * ut;
    w.noalias() += a * (x0 + (time - t0) * dx0);
  }
};

int ode_rhs(sunrealtype time, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<OdeData*>(user);
  const Eigen::Index n = d->m.rows();
  Eigen::Map<const Eigen::VectorXd> xi(N_VGetArrayPointer(y), n);
  Eigen::Map<Eigen::VectorXd> dxi(N_VGetArrayPointer(ydot), n);
  d->input(time);
  dxi.noalias() = d->m * xi;
  dxi.noalias() += d->n * d->w;
  return dxi.allFinite() ? 0 : 1;  // recoverable: CVODE retries with a smaller step
}

int ode_jac(sunrealtype, N_Vector, N_Vector, SUNMatrix jac, void* user, N_Vector, N_Vector, N_Vector) {
  auto* d = static_cast<OdeData*>(user);
  const Eigen::Index n = d->m.rows();
  Eigen::Map<Eigen::MatrixXd>(SUNDenseMatrix_Data(jac), n, n) = d->m;  // column-major, ldim n
  return 0;
}

// Keeps CVODE's own error text for the result's message instead of printing it to stderr.
void capture_error(int, const char* module, const char* function, char* msg, void* user) {
  *static_cast<std::string*>(user) = std::string(module) + "/" + function + ": " + msg;
}

// Owns the SUNDIALS objects of one simulation.
struct Cvode {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix jac = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  ~Cvode() {
    if (mem) CVodeFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (jac) SUNMatDestroy(jac);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

void check(int flag, const char* what) {
  if (flag < 0) {
    throw std::runtime_error(std::string("SUNDIALS ") + what + " failed with flag " + std::to_string(flag));
  }
}

}  // namespace

namespace {

// Validated arguments, band and the stacked realization of the 1/s^alpha_i.
struct Realization {
  RationalSimulation out;
  Eigen::MatrixXd ablk, bblk, cblk, dg;
  Eigen::Index n = 0;
};

Realization realize(const FodeModel& model, const Eigen::Ref<const Eigen::VectorXd>& t,
                    const Eigen::Ref<const Eigen::MatrixXd>& u, const Eigen::Ref<const Eigen::VectorXd>& x0,
                    const Eigen::Ref<const Eigen::VectorXd>& dx0, const RationalOptions& options) {
  const Eigen::Index ns = model.n_states(), ni = model.n_inputs(), nt = t.size();
  if (nt < 2) throw std::invalid_argument("t must have at least 2 times, got " + std::to_string(nt));
  require_all_finite(t.data(), t.data() + nt, "t");
  double dt_min = INFINITY;
  for (Eigen::Index k = 1; k < nt; ++k) {
    const double h = t(k) - t(k - 1);
    if (!(h > 0.0)) throw std::invalid_argument("t must be strictly increasing (at index " + std::to_string(k) + ")");
    dt_min = std::min(dt_min, h);
  }
  if (u.rows() != ni || u.cols() != nt) {
    throw std::invalid_argument("u must be " + std::to_string(ni) + " x " + std::to_string(nt) + ", got " +
                                std::to_string(u.rows()) + " x " + std::to_string(u.cols()));
  }
  for (Eigen::Index j = 0; j < u.cols(); ++j) {
    for (Eigen::Index i = 0; i < ni; ++i) require_finite(u(i, j), "u");
  }
  if (x0.size() != ns || dx0.size() != ns) {
    throw std::invalid_argument("x0 and dx0 must have " + std::to_string(ns) + " elements");
  }
  require_all_finite(x0.data(), x0.data() + ns, "x0");
  require_all_finite(dx0.data(), dx0.data() + ns, "dx0");
  require_in_range(options.rtol, 1e-14, 1e-2, "rtol", true, true);
  require_positive(options.atol, "atol");
  if (options.max_steps < 1) throw std::invalid_argument("max_steps must be >= 1");
  if (model.alpha().size() != ns) throw std::invalid_argument("model alpha must have one order per state");

  Realization r;
  const double span = t(nt - 1) - t(0);
  r.out.omega_b = options.omega_b > 0.0 ? options.omega_b : 1e-4 / span;
  r.out.omega_h = options.omega_h > 0.0 ? options.omega_h : 100.0 / dt_min;
  require_positive(r.out.omega_b, "omega_b");
  require_positive(r.out.omega_h, "omega_h");
  if (!(r.out.omega_h > r.out.omega_b)) {
    throw std::invalid_argument("omega_h must be > omega_b, got omega_b = " + detail::format_double(r.out.omega_b) +
                                ", omega_h = " + detail::format_double(r.out.omega_h));
  }
  r.out.order = options.order > 0
                    ? options.order
                    : static_cast<int>(std::ceil(std::log10(r.out.omega_h / r.out.omega_b) / 2.0)) + 2;
  if (r.out.order > 50) throw std::domain_error("order must be in [1, 50], got " + std::to_string(r.out.order));

  // Realize each 1/s^alpha_i: xi_i' = A_i xi_i + B_i v_i, x_i = C_i xi_i + D_i v_i.
  std::vector<StateSpace> parts;
  for (Eigen::Index i = 0; i < ns; ++i) {
    const double a = model.alpha()(i);
    require_in_range(a, 0.0, 2.0, "alpha");
    const Zpk g = options.method == RationalMethod::oustaloup
                      ? oustaloup(-a, r.out.omega_b, r.out.omega_h, r.out.order)
                      : refined_oustaloup(-a, r.out.omega_b, r.out.omega_h, r.out.order);
    parts.push_back(g.to_state_space());
    r.n += parts.back().A.rows();
  }
  r.ablk = Eigen::MatrixXd::Zero(r.n, r.n);
  r.bblk = Eigen::MatrixXd::Zero(r.n, ns);
  r.cblk = Eigen::MatrixXd::Zero(ns, r.n);
  r.dg = Eigen::MatrixXd::Zero(ns, ns);
  Eigen::Index off = 0;
  for (Eigen::Index i = 0; i < ns; ++i) {
    const StateSpace& s = parts[static_cast<std::size_t>(i)];
    const Eigen::Index k = s.A.rows();
    r.ablk.block(off, off, k, k) = s.A;
    r.bblk.block(off, i, k, 1) = s.B;
    r.cblk.block(i, off, 1, k) = s.C;
    r.dg(i, i) = s.D(0, 0);
    off += k;
  }
  r.out.n_ode_states = r.n;
  return r;
}

// Runs CVODE (BDF, dense direct solver) from xi = 0 and calls observe(k, xi) at every output time.
template <class Observe>
void run_cvode(RationalSimulation& out, Eigen::Index n, CVRhsFn rhs, CVLsJacFn jac, void* user,
               const Eigen::Ref<const Eigen::VectorXd>& t, const RationalOptions& options, Observe observe) {
  const Eigen::Index nt = t.size();
  Cvode cv;
  check(SUNContext_Create(nullptr, &cv.ctx), "SUNContext_Create");
  cv.y = N_VNew_Serial(static_cast<sunindextype>(n), cv.ctx);
  if (!cv.y) throw std::runtime_error("SUNDIALS N_VNew_Serial failed");
  N_VConst(0.0, cv.y);
  cv.mem = CVodeCreate(CV_BDF, cv.ctx);
  if (!cv.mem) throw std::runtime_error("SUNDIALS CVodeCreate failed");
  std::string cvode_error;
  check(CVodeSetErrHandlerFn(cv.mem, capture_error, &cvode_error), "CVodeSetErrHandlerFn");
  check(CVodeInit(cv.mem, rhs, t(0), cv.y), "CVodeInit");
  check(CVodeSetUserData(cv.mem, user), "CVodeSetUserData");
  check(CVodeSStolerances(cv.mem, options.rtol, options.atol), "CVodeSStolerances");
  cv.jac = SUNDenseMatrix(static_cast<sunindextype>(n), static_cast<sunindextype>(n), cv.ctx);
  cv.ls = SUNLinSol_Dense(cv.y, cv.jac, cv.ctx);
  if (!cv.jac || !cv.ls) throw std::runtime_error("SUNDIALS dense matrix/linear solver creation failed");
  check(CVodeSetLinearSolver(cv.mem, cv.ls, cv.jac), "CVodeSetLinearSolver");
  if (jac) check(CVodeSetJacFn(cv.mem, jac), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(cv.mem, options.max_steps), "CVodeSetMaxNumSteps");

  out.t = t;
  Eigen::Map<Eigen::VectorXd> xi(N_VGetArrayPointer(cv.y), n);
  Eigen::Index done = 0;
  out.success = true;
  for (Eigen::Index k = 0; k < nt; ++k) {
    if (k > 0) {
      sunrealtype tret = t(k - 1);
      const int flag = CVode(cv.mem, t(k), cv.y, &tret, CV_NORMAL);
      if (flag < 0) {
        out.success = false;
        char* name = CVodeGetReturnFlagName(flag);  // malloc'd by SUNDIALS: the caller frees it
        const std::string flag_name = name ? name : "flag " + std::to_string(flag);
        std::free(name);
        out.message = std::string("CVODE failed at t = ") + detail::format_double(tret) + " (output " +
                      std::to_string(k) + "): " + flag_name +
                      (cvode_error.empty() ? "" : " (" + cvode_error + ")");
        break;
      }
    }
    if (!observe(k, xi)) {
      out.success = false;
      out.message = "the algebraic loop of the realization did not converge at output " + std::to_string(k);
      break;
    }
    done = k + 1;
  }
  if (out.success) out.message = "ok";
  long v = 0;
  CVodeGetNumSteps(cv.mem, &v);
  out.n_steps = v;
  CVodeGetNumRhsEvals(cv.mem, &v);
  out.n_rhs_evals = v;
  if (done < nt) {
    out.t.conservativeResize(done);
    out.x.conservativeResize(Eigen::NoChange, done);
    out.y.conservativeResize(Eigen::NoChange, done);
  }
}

// Nonlinear models: xi' = Ablk xi + Bblk f(t, x, u), x = base(t) + Cblk xi + dg .* f(t, x, u).
struct NonlinearData {
  const FodeModel* model = nullptr;
  Eigen::MatrixXd ablk, bblk, cblk;
  Eigen::VectorXd dg, x0, dx0;
  const Eigen::VectorXd* t = nullptr;
  const Eigen::MatrixXd* u = nullptr;
  double t0 = 0.0;
  Eigen::VectorXd ut, x, base, fx, res, dx, work, work2;
  Eigen::MatrixXd jac, newton;

  void input(double time) {
    interpolate_input(*t, *u, time, ut);
  }

  // Solves the algebraic loop for x (Newton from the last solution); leaves f(t, x, u) in fx.
  bool solve(double time, const Eigen::Ref<const Eigen::VectorXd>& xi) {
    input(time);
    base = x0 + (time - t0) * dx0 + cblk * xi;
    const Eigen::Index ns = x.size();
    if (!x.allFinite()) x = base;
    for (int it = 0; it < 30; ++it) {
      model->rhs(time, x, ut, fx);
      res = x - base - dg.cwiseProduct(fx);
      if (!res.allFinite()) return false;
      if (res.cwiseAbs().maxCoeff() <= 1e-13 * (1.0 + x.cwiseAbs().maxCoeff())) return true;
      if (!model->jacobian(time, x, ut, jac)) {
        finite_difference_jacobian(*model, time, x, ut, fx, work, work2, jac);
      }
      newton = Eigen::MatrixXd::Identity(ns, ns) - dg.asDiagonal() * jac;
      dx = newton.partialPivLu().solve(res);
      x -= dx;
    }
    model->rhs(time, x, ut, fx);
    res = x - base - dg.cwiseProduct(fx);
    return res.allFinite() && res.cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + x.cwiseAbs().maxCoeff());
  }
};

int nonlinear_rhs(sunrealtype time, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<NonlinearData*>(user);
  const Eigen::Index n = d->ablk.rows();
  Eigen::Map<const Eigen::VectorXd> xi(N_VGetArrayPointer(y), n);
  Eigen::Map<Eigen::VectorXd> dxi(N_VGetArrayPointer(ydot), n);
  if (!d->solve(time, xi)) {
    d->x.setConstant(NAN);  // restart the next loop from the linear guess
    return 1;               // recoverable: CVODE retries with a smaller step
  }
  dxi.noalias() = d->ablk * xi;
  dxi.noalias() += d->bblk * d->fx;
  return dxi.allFinite() ? 0 : 1;
}

}  // namespace

RationalSimulation simulate_rational(const LinearFodeModel& model, const Eigen::Ref<const Eigen::VectorXd>& t,
                                     const Eigen::Ref<const Eigen::MatrixXd>& u,
                                     const Eigen::Ref<const Eigen::VectorXd>& x0,
                                     const Eigen::Ref<const Eigen::VectorXd>& dx0, const RationalOptions& options) {
  Realization r = realize(model, t, u, x0, dx0, options);
  const Eigen::Index ns = model.n_states(), ni = model.n_inputs(), nt = t.size();
  // v = A z + w, z = C xi + Dg v  =>  z = (I - Dg A)^-1 (C xi + Dg w).
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(ns, ns) - r.dg * model.A());
  OdeData data;
  data.p = lu.solve(r.cblk);
  data.q = lu.solve(r.dg);
  data.m = r.ablk + r.bblk * model.A() * data.p;
  data.n = r.bblk * (model.A() * data.q + Eigen::MatrixXd::Identity(ns, ns));
  data.a = model.A();
  data.b = model.B();
  data.x0 = x0;
  data.dx0 = dx0;
  const Eigen::VectorXd tt = t;
  const Eigen::MatrixXd uu = u;
  data.t = &tt;
  data.u = &uu;
  data.t0 = t(0);
  data.ut.setZero(ni);
  data.w.setZero(ns);
  if (!data.m.allFinite() || !data.n.allFinite()) {
    throw std::domain_error("the rational realization is singular (I - D A not invertible)");
  }
  RationalSimulation& out = r.out;
  out.x.setZero(ns, nt);
  out.y.setZero(model.n_outputs(), nt);
  run_cvode(out, r.n, ode_rhs, ode_jac, &data, t, options, [&](Eigen::Index k, const Eigen::VectorXd& xi) {
    data.input(t(k));
    const Eigen::VectorXd z = data.p * xi + data.q * data.w;
    out.x.col(k) = x0 + (t(k) - t(0)) * dx0 + z;
    out.y.col(k) = model.C() * out.x.col(k) + model.D() * data.ut;
    return true;
  });
  return out;
}

RationalSimulation simulate_rational(const FodeModel& model, const Eigen::Ref<const Eigen::VectorXd>& t,
                                     const Eigen::Ref<const Eigen::MatrixXd>& u,
                                     const Eigen::Ref<const Eigen::VectorXd>& x0,
                                     const Eigen::Ref<const Eigen::VectorXd>& dx0, const RationalOptions& options) {
  if (const auto* lin = dynamic_cast<const LinearFodeModel*>(&model)) {
    return simulate_rational(*lin, t, u, x0, dx0, options);
  }
  Realization r = realize(model, t, u, x0, dx0, options);
  const Eigen::Index ns = model.n_states(), ni = model.n_inputs(), nt = t.size();
  NonlinearData data;
  data.model = &model;
  data.ablk = r.ablk;
  data.bblk = r.bblk;
  data.cblk = r.cblk;
  data.dg = r.dg.diagonal();
  data.x0 = x0;
  data.dx0 = dx0;
  const Eigen::VectorXd tt = t;
  const Eigen::MatrixXd uu = u;
  data.t = &tt;
  data.u = &uu;
  data.t0 = t(0);
  data.ut.setZero(ni);
  data.x = x0;
  for (Eigen::VectorXd* v : {&data.base, &data.fx, &data.res, &data.dx, &data.work, &data.work2}) v->setZero(ns);
  data.jac.setZero(ns, ns);
  data.newton.setZero(ns, ns);
  RationalSimulation& out = r.out;
  out.x.setZero(ns, nt);
  out.y.setZero(model.n_outputs(), nt);
  run_cvode(out, r.n, nonlinear_rhs, nullptr, &data, t, options, [&](Eigen::Index k, const Eigen::VectorXd& xi) {
    if (!data.solve(t(k), xi)) return false;
    out.x.col(k) = data.x;
    Eigen::VectorXd y(model.n_outputs());
    model.output(t(k), data.x, data.ut, y);
    out.y.col(k) = y;
    return true;
  });
  return out;
}

}  // namespace fracpp
