#include "fracpp/lti/timeresp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "fracpp/common/validate.hpp"
#include "fracpp/calculus/convolution.hpp"
#include "fracpp/lti/laplace.hpp"
#include "fracpp/lti/realization.hpp"
#include "fracpp/solvers/linear.hpp"
#include "fracpp/solvers/rational.hpp"
#include "fracpp/solvers/stepper.hpp"
#include "py_format.hpp"

namespace fracpp {

namespace {

// One trace and how it was obtained.
struct Trace {
  Eigen::VectorXd y, err;
  bool success = true;
  std::string message;
  std::string method;
};

const char* kind_name(ResponseKind kind) {
  switch (kind) {
    case ResponseKind::step: return "step";
    case ResponseKind::impulse: return "impulse";
    case ResponseKind::forced: return "forced";
  }
  return "";
}

bool is_inversion(ResponseMethod m) {
  return m == ResponseMethod::automatic || m == ResponseMethod::nilt || m == ResponseMethod::dehoog;
}

double degree(const Eigen::VectorXd& coef, const Eigen::VectorXd& exponent) {
  double d = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < coef.size(); ++i) {
    if (coef(i) != 0.0) d = std::max(d, exponent(i));
  }
  return d;
}

// The response to be computed is the inverse transform of G(s) / s^k. When G(s) / s^k does not
// vanish at infinity it contains a Dirac impulse (or a fractional derivative of one, a
// finite-part distribution) at t = 0 that no array of samples can represent. The biproper
// impulse response (k = 0, equal degrees) is allowed: its regular part for t > 0.
void check_proper(const Siso& sys, int s_power, ResponseKind kind) {
  const std::string what = kind_name(kind);
  if (const Fotf* g = std::get_if<Fotf>(&sys)) {
    const double db = degree(g->num_coeffs(), g->num_exponents());
    const double da = degree(g->den_coeffs(), g->den_exponents());
    const double excess = db - da - s_power;
    if ((s_power == 0 && excess > 1e-12) || (s_power > 0 && excess >= -1e-12)) {
      throw std::invalid_argument("the system is not proper (numerator order " + detail::py_g(db) +
                                  " > denominator order " + detail::py_g(da) + "): its " + what +
                                  " response contains a distribution (an impulse or a fractional derivative of "
                                  "one) at t = 0 and cannot be sampled");
    }
  } else if (!is_proper(sys)) {
    throw std::invalid_argument("the system is not proper: its " + what +
                                " response contains a distribution at t = 0");
  }
}

// Inverse transform of G(s) / s^s_power (G one Fotf with its delay) at t >= 0: the delay-free
// inverse at t - L for t >= L (t = L: the limit from the right), zero before.
Trace invert_term(const Fotf& g, const Eigen::VectorXd& t, int s_power, const ResponseOptions& o) {
  const double L = g.delay();
  Trace r;
  r.y = Eigen::VectorXd::Zero(t.size());
  r.err = Eigen::VectorXd::Zero(t.size());
  r.message = "all samples before the delay";
  r.method = "nilt";
  std::vector<Eigen::Index> on;
  on.reserve(static_cast<std::size_t>(t.size()));
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (t(i) - L >= 0.0) on.push_back(i);
  }
  if (on.empty()) return r;
  Eigen::VectorXd tau(static_cast<Eigen::Index>(on.size()));
  for (std::size_t k = 0; k < on.size(); ++k) tau(static_cast<Eigen::Index>(k)) = std::max(t(on[k]) - L, 0.0);
  const FoRational F(g.num_coeffs(), g.num_exponents(), g.den_coeffs(), g.den_exponents(), s_power);
  InverseLaplaceOptions lo;
  lo.nodes = o.nodes;
  lo.tol = o.tol;
  const bool dehoog = o.method == ResponseMethod::dehoog;
  const InverseLaplaceResult inv =
      invert_laplace(F, tau, dehoog ? InverseLaplaceMethod::dehoog : InverseLaplaceMethod::talbot, lo);
  for (std::size_t k = 0; k < on.size(); ++k) {
    r.y(on[k]) = inv.f(static_cast<Eigen::Index>(k));
    r.err(on[k]) = inv.error_estimate(static_cast<Eigen::Index>(k));
  }
  r.success = inv.success;
  r.message = inv.message;
  r.method = dehoog ? "dehoog" : "nilt";
  return r;
}

// A FotfSum term by term: each term is a Fotf with known poles, and the sum is exact.
Trace invert(const Siso& sys, const Eigen::VectorXd& t, int s_power, const ResponseOptions& o) {
  if (const Fotf* g = std::get_if<Fotf>(&sys)) return invert_term(*g, t, s_power, o);
  const auto& terms = std::get<FotfSum>(sys).terms();
  Trace r;
  r.y = Eigen::VectorXd::Zero(t.size());
  r.err = Eigen::VectorXd::Zero(t.size());
  std::string msgs;
  for (std::size_t k = 0; k < terms.size(); ++k) {
    const Trace tk = invert_term(terms[k], t, s_power, o);
    r.y += tk.y;
    r.err += tk.err.cwiseAbs();
    r.method = tk.method;
    if (!tk.success) {
      r.success = false;
      msgs += (msgs.empty() ? "" : "; ") + std::string("term ") + std::to_string(k) + ": " + tk.message;
    }
  }
  r.message = msgs.empty() ? "converged" : msgs;
  return r;
}

double uniform_dt(const Eigen::VectorXd& t) {
  if (t.size() < 2) throw std::invalid_argument("forced_response needs at least 2 time points");
  const Eigen::VectorXd d = t.tail(t.size() - 1) - t.head(t.size() - 1);
  if ((d.array() <= 0.0).any()) throw std::invalid_argument("timepts must be strictly increasing for forced_response");
  const double mean = d.mean();
  if ((d.array() - mean).abs().maxCoeff() > 1e-9 * std::max(1.0, std::abs(t(t.size() - 1)))) {
    throw std::invalid_argument("timepts must be uniformly spaced for forced_response");
  }
  return mean;
}

// y = u0 S(t) + sum_k dm_k R(t - t_k) (file comment), the sum as an FFT convolution.
Trace forced_inversion(const Siso& sys, const Eigen::VectorXd& t, const Eigen::VectorXd& u, const ResponseOptions& o) {
  const double dt = uniform_dt(t);
  check_proper(sys, 1, ResponseKind::forced);
  const Eigen::VectorXd tau = t.array() - t(0);
  const Trace S = invert(sys, tau, 1, o);
  const Trace R = invert(sys, tau, 2, o);
  const Eigen::Index n = t.size();
  Eigen::VectorXd dm = Eigen::VectorXd::Zero(n);
  double previous_slope = 0.0;
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    const double slope = (u(k + 1) - u(k)) / dt;
    dm(k) = slope - previous_slope;
    previous_slope = slope;
  }
  Trace r;
  r.y = u(0) * S.y + causal_convolution(R.y, dm);
  r.err = std::abs(u(0)) * S.err + causal_convolution(R.err, dm.cwiseAbs()).cwiseAbs();
  r.success = S.success && R.success;
  r.message = r.success ? S.message : S.message + "; " + R.message;
  r.method = S.method;
  return r;
}

const char* method_literal(ResponseMethod m) { return m == ResponseMethod::solver ? "'solver'" : "'rational'"; }

// The stepper or CVODE on the element's commensurate realization, input u from rest.
Trace forced_simulation(const Siso& sys, const Eigen::VectorXd& t, const Eigen::VectorXd& u, ResponseMethod m) {
  const Fotf* g = std::get_if<Fotf>(&sys);
  if (g == nullptr || g->delay() > 0.0) {
    throw std::invalid_argument(std::string("method=") + method_literal(m) +
                                " needs a delay-free system (use method='nilt')");
  }
  CommensurateRealization real;
  try {
    real = commensurate_realization(*g);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("method=") + method_literal(m) + ": " + e.what());
  }
  const Eigen::Index ns = real.A.rows();
  Trace r;
  if (m == ResponseMethod::solver) {
    const double dt = uniform_dt(t);
    auto model = std::make_shared<const LinearFodeModel>(real.A, real.B, real.C, real.D, real.alpha);
    FractionalStepper stepper(model, dt);
    r.method = "solver";
    try {
      r.y = stepper.run(u.transpose()).row(0).transpose();
      r.message = "FractionalStepper on a " + std::to_string(ns) + "-state pseudo state space, order " +
                  detail::py_g(real.alpha);
    } catch (const std::runtime_error& e) {
      r.y = Eigen::VectorXd::Constant(t.size(), std::numeric_limits<double>::quiet_NaN());
      r.success = false;
      r.message = e.what();
    }
    return r;
  }
  const LinearFodeModel model(real.A, real.B, real.C, real.D, real.alpha);
  const RationalSimulation sim =
      simulate_rational(model, t, u.transpose(), Eigen::VectorXd::Zero(ns), Eigen::VectorXd::Zero(ns));
  r.method = "rational";
  r.y = Eigen::VectorXd::Constant(t.size(), std::numeric_limits<double>::quiet_NaN());
  const Eigen::Index got = std::min<Eigen::Index>(sim.y.cols(), t.size());
  if (got > 0) r.y.head(got) = sim.y.row(0).head(got).transpose();
  r.success = sim.success;
  r.message = sim.message;
  return r;
}

// One element's outcome into a matrix result: a single element's own status and message, or
// for a matrix the failures named by element (the message is set once all are in).
void merge_status(TimeResponse& r, const Trace& tr, bool single, const std::string& name, std::string& msgs) {
  r.method = tr.method;
  if (single) {
    r.success = tr.success;
    r.message = tr.message;
  } else if (!tr.success) {
    r.success = false;
    msgs += (msgs.empty() ? "" : "; ") + name + ": " + tr.message;
  }
}

void check_shape(const std::vector<Siso>& elements, int noutputs, int ninputs) {
  require_row_major_shape(elements.size(), noutputs, ninputs);
}

std::string element_name(std::size_t k, int ninputs) {
  const int n = ninputs;
  return "[" + std::to_string(static_cast<int>(k) / n) + ", " + std::to_string(static_cast<int>(k) % n) + "]";
}

// Step (s_power 1) or impulse (0) responses of every element.
TimeResponse element_responses(const std::vector<Siso>& elements, int noutputs, int ninputs,
                               const Eigen::Ref<const Eigen::VectorXd>& t_in, int s_power, const ResponseOptions& o,
                               bool single) {
  check_shape(elements, noutputs, ninputs);
  validate_times(t_in);
  const Eigen::VectorXd t = t_in;
  const ResponseKind kind = s_power == 0 ? ResponseKind::impulse : ResponseKind::step;
  TimeResponse r;
  r.kind = kind;
  r.noutputs = noutputs;
  r.ninputs = ninputs;
  r.time = t;
  const auto count = static_cast<Eigen::Index>(elements.size());
  r.outputs.resize(count, t.size());
  const bool inversion = is_inversion(o.method);
  if (!inversion && s_power != 1) {
    throw std::invalid_argument(std::string("method=") + method_literal(o.method) +
                                " is available for step and forced responses only");
  }
  if (inversion) {
    for (const Siso& g : elements) check_proper(g, s_power, kind);
    r.error_estimate.resize(count, t.size());
  }
  std::string msgs;
  r.method = inversion ? "nilt" : (o.method == ResponseMethod::solver ? "solver" : "rational");
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(t.size());
  for (std::size_t k = 0; k < elements.size(); ++k) {
    const Trace tr = inversion ? invert(elements[k], t, s_power, o) : forced_simulation(elements[k], t, ones, o.method);
    r.outputs.row(static_cast<Eigen::Index>(k)) = tr.y.transpose();
    if (inversion) r.error_estimate.row(static_cast<Eigen::Index>(k)) = tr.err.transpose();
    merge_status(r, tr, single, element_name(k, ninputs), msgs);
  }
  if (!single) r.message = msgs.empty() ? "converged" : msgs;
  return r;
}

void check_finite_times(const Eigen::Ref<const Eigen::VectorXd>& t) {
  if (t.size() == 0) throw std::invalid_argument("timepts must not be empty");
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t(i))) {
      throw std::invalid_argument("timepts must be finite, element " + std::to_string(i) + " is not");
    }
  }
}

}  // namespace

ResponseMethod parse_response_method(const std::string& name) {
  if (name == "auto") return ResponseMethod::automatic;
  if (name == "nilt") return ResponseMethod::nilt;
  if (name == "dehoog") return ResponseMethod::dehoog;
  if (name == "solver") return ResponseMethod::solver;
  if (name == "rational") return ResponseMethod::rational;
  throw std::invalid_argument("method must be one of ('auto', 'nilt', 'dehoog', 'solver', 'rational'), got '" +
                              name + "'");
}

std::string to_string(ResponseMethod method) {
  switch (method) {
    case ResponseMethod::automatic: return "auto";
    case ResponseMethod::nilt: return "nilt";
    case ResponseMethod::dehoog: return "dehoog";
    case ResponseMethod::solver: return "solver";
    case ResponseMethod::rational: return "rational";
  }
  return "";
}

Eigen::VectorXd default_times(double final_time) {
  if (!(std::isfinite(final_time) && final_time > 0.0)) {
    throw std::invalid_argument("timepts as a final time must be finite and > 0, got " + detail::py_repr(final_time));
  }
  return Eigen::VectorXd::LinSpaced(1001, 0.0, final_time);
}

void validate_times(const Eigen::Ref<const Eigen::VectorXd>& t) {
  check_finite_times(t);
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (t(i) < 0.0) {
      throw std::invalid_argument("timepts must be >= 0, element " + std::to_string(i) + " is " +
                                  detail::py_repr(t(i)));
    }
  }
}

TimeResponse step_response(const Siso& sys, const Eigen::Ref<const Eigen::VectorXd>& t,
                           const ResponseOptions& options) {
  return element_responses({sys}, 1, 1, t, 1, options, true);
}

TimeResponse step_response(const std::vector<Siso>& elements, int noutputs, int ninputs,
                           const Eigen::Ref<const Eigen::VectorXd>& t, const ResponseOptions& options) {
  return element_responses(elements, noutputs, ninputs, t, 1, options, false);
}

TimeResponse impulse_response(const Siso& sys, const Eigen::Ref<const Eigen::VectorXd>& t,
                              const ResponseOptions& options) {
  return element_responses({sys}, 1, 1, t, 0, options, true);
}

TimeResponse impulse_response(const std::vector<Siso>& elements, int noutputs, int ninputs,
                              const Eigen::Ref<const Eigen::VectorXd>& t, const ResponseOptions& options) {
  return element_responses(elements, noutputs, ninputs, t, 0, options, false);
}

TimeResponse forced_response(const Siso& sys, const Eigen::Ref<const Eigen::VectorXd>& t,
                             const Eigen::Ref<const Eigen::VectorXd>& u, const ResponseOptions& options) {
  return forced_response(std::vector<Siso>{sys}, 1, 1, t, u.transpose(), options);
}

TimeResponse forced_response(const std::vector<Siso>& elements, int noutputs, int ninputs,
                             const Eigen::Ref<const Eigen::VectorXd>& t_in, const Eigen::Ref<const Eigen::MatrixXd>& u,
                             const ResponseOptions& options) {
  check_shape(elements, noutputs, ninputs);
  validate_times(t_in);
  const Eigen::VectorXd t = t_in;
  if (u.rows() != ninputs || u.cols() != t.size()) {
    throw std::invalid_argument("inputs must have shape (" + std::to_string(ninputs) + ", " +
                                std::to_string(t.size()) + "), got (" + std::to_string(u.rows()) + ", " +
                                std::to_string(u.cols()) + ")");
  }
  if (!u.allFinite()) throw std::invalid_argument("inputs must be finite");
  const bool single = elements.size() == 1;
  const bool inversion = is_inversion(options.method);
  TimeResponse r;
  r.kind = ResponseKind::forced;
  r.noutputs = noutputs;
  r.ninputs = ninputs;
  r.time = t;
  r.outputs = Eigen::MatrixXd::Zero(noutputs, t.size());
  if (inversion) r.error_estimate = Eigen::MatrixXd::Zero(noutputs, t.size());
  r.method = inversion ? "nilt" : (options.method == ResponseMethod::solver ? "solver" : "rational");
  std::string msgs;
  for (int i = 0; i < noutputs; ++i) {
    for (int j = 0; j < ninputs; ++j) {
      const std::size_t k = static_cast<std::size_t>(i * ninputs + j);
      const Eigen::VectorXd row = u.row(j).transpose();
      const Trace tr = inversion ? forced_inversion(elements[k], t, row, options)
                                 : forced_simulation(elements[k], t, row, options.method);
      r.outputs.row(i) += tr.y.transpose();
      if (inversion) r.error_estimate.row(i) += tr.err.transpose();
      merge_status(r, tr, single, element_name(k, ninputs), msgs);
    }
  }
  if (!single) r.message = msgs.empty() ? "converged" : msgs;
  return r;
}

TimeResponse step_response(const LinearFodeModel& sys, const Eigen::Ref<const Eigen::VectorXd>& t_in) {
  check_finite_times(t_in);
  const Eigen::VectorXd t = t_in;
  const auto ni = static_cast<int>(sys.n_inputs());
  const auto no = static_cast<int>(sys.n_outputs());
  const Eigen::Index ns = sys.n_states();
  TimeResponse r;
  r.kind = ResponseKind::step;
  r.noutputs = no;
  r.ninputs = ni;
  r.time = t;
  r.method = "exact";
  r.outputs.resize(static_cast<Eigen::Index>(no) * ni, t.size());
  r.states.resize(ns * ni, t.size());
  r.message = "";
  for (int j = 0; j < ni; ++j) {
    Eigen::MatrixXd u = Eigen::MatrixXd::Zero(ni, t.size());
    u.row(j).setOnes();
    const LinearFodeResult res = linear_fode_exact(sys, t, u, Eigen::MatrixXd());
    for (int i = 0; i < no; ++i) r.outputs.row(static_cast<Eigen::Index>(i) * ni + j) = res.y.row(i);
    r.states.middleRows(static_cast<Eigen::Index>(j) * ns, ns) = res.x;
    if (!res.success && r.success) {
      r.success = false;
      r.message = res.message;
    }
    if (r.message.empty()) r.message = res.message;
  }
  return r;
}

}  // namespace fracpp
