#include "fracpp/control/tuning.hpp"

#include <algorithm>
#include <array>
#include <optional>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>

#include <nlopt.hpp>

#include "fracpp/common/brent.hpp"
#include "fracpp/common/interrupt.hpp"
#include "fracpp/common/validate.hpp"
#include "fracpp/control/loop.hpp"
#include "fracpp/lti/analysis.hpp"
#include "format.hpp"

namespace fracpp::control {

using text::fmt;

namespace {
using cd = std::complex<double>;
const double kPi = std::acos(-1.0);
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A plant seen from the tuner: G(j w) and d ln G(j w) / d w (its imaginary part is the phase
// slope, its real part d ln|G| / d w).
struct Plant {
  std::function<cd(double)> value;
  std::function<cd(double)> dlog;
  int sign = 1;
  bool assess_stability = true;
  std::optional<Siso> siso;  // the plant as a transfer function: analysed by FeedbackLoop
};

cd spow(cd s, double a) { return std::exp(a * std::log(s)); }

// p(s) and p'(s) of a fractional polynomial sum c_i s^e_i.
std::pair<cd, cd> poly_and_derivative(const Eigen::VectorXd& c, const Eigen::VectorXd& e, cd s) {
  cd p = 0.0, dp = 0.0;
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    if (e(i) == 0.0) {
      p += c(i);
      continue;
    }
    const cd t = c(i) * spow(s, e(i));
    p += t;
    dp += e(i) * t / s;
  }
  return {p, dp};
}

// d ln G / d s of N/D exp(-L s).
cd fotf_dlog_ds(const Fotf& g, cd s) {
  const auto [n, dn] = poly_and_derivative(g.num_coeffs(), g.num_exponents(), s);
  const auto [d, dd] = poly_and_derivative(g.den_coeffs(), g.den_exponents(), s);
  return dn / n - dd / d - g.delay();
}

int sign_of(double x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

Plant make_plant(const Siso& g, double omega_c) {
  if (is_zero(g)) throw std::invalid_argument("plant must not be zero");
  if (!is_proper(g)) throw std::invalid_argument("plant must be proper (relative order >= 0)");
  Plant p;
  p.siso = g;
  p.value = [g](double w) { return evaluate(g, cd(0.0, w)); };
  if (std::holds_alternative<Fotf>(g)) {
    const Fotf f = std::get<Fotf>(g);
    p.dlog = [f](double w) { return cd(0.0, 1.0) * fotf_dlog_ds(f, cd(0.0, w)); };
  } else {
    const FotfSum f = std::get<FotfSum>(g);
    p.dlog = [f](double w) {
      const cd s(0.0, w);
      cd v = 0.0, dv = 0.0;
      for (const Fotf& t : f.terms()) {
        const cd tv = t.evaluate(s);
        v += tv;
        dv += tv * fotf_dlog_ds(t, s);
      }
      return cd(0.0, 1.0) * dv / v;
    };
  }
  const double k = dc_gain(g);
  p.sign = std::isnan(k) ? 0 : sign_of(k);
  if (p.sign == 0) p.sign = sign_of(p.value(omega_c * 1e-4).real());
  if (p.sign == 0) p.sign = 1;
  return p;
}

Plant make_plant(const PlantResponse& f, double omega_c) {
  if (!f) throw std::invalid_argument("plant must be a callable frequency response");
  Plant p;
  p.value = f;
  // Fourth-order central difference of ln G in ln w (h = 1e-3: truncation ~1e-12, rounding
  // ~1e-13); the quotients keep the branch of ln continuous.
  p.dlog = [f](double w) {
    const double h = 1e-3;
    const cd g0 = f(w);
    auto lr = [&](double k) { return std::log(f(w * std::exp(k * h)) / g0); };
    const cd d = (8.0 * (lr(1) - lr(-1)) - (lr(2) - lr(-2))) / (12.0 * h);
    return d / w;
  };
  const int s = sign_of(f(omega_c * 1e-4).real());
  p.sign = s == 0 ? 1 : s;
  return p;
}

// C(j w) and d C(j w) / d w of a parallel FO-PID.
std::pair<cd, cd> controller_and_derivative(const FoPid& c, double w) {
  const cd s(0.0, w);
  cd v = c.kp, dv = 0.0;
  if (c.ki != 0.0) {
    const cd t = c.ki * spow(s, -c.lambda);
    v += t;
    dv += -c.lambda * t / w;
  }
  if (c.kd != 0.0) {
    const cd f = 1.0 + c.tf * s;
    const cd t = c.kd * spow(s, c.mu) / f;
    v += t;
    dv += c.mu * t / w - t * cd(0.0, c.tf) / f;
  }
  return {v, dv};
}

// omega d arg L / d omega (rad per unit ln omega).
double phase_slope(const FoPid& c, const Plant& p, double w) {
  const auto [v, dv] = controller_and_derivative(c, w);
  return w * (dv / v + p.dlog(w)).imag();
}

double wrap_deg(double d) {
  while (d >= 180.0) d -= 360.0;
  while (d < -180.0) d += 360.0;
  return d;
}

double db(double x) { return 20.0 * std::log10(x); }

double t_db(const FoPid& c, const Plant& p, double w) {
  const cd l = c.evaluate(cd(0.0, w)) * p.value(w);
  return db(std::abs(l / (1.0 + l)));
}
double s_db(const FoPid& c, const Plant& p, double w) {
  const cd l = c.evaluate(cd(0.0, w)) * p.value(w);
  return db(std::abs(1.0 / (1.0 + l)));
}

bool has_t(const FrequencySpecs& s) { return std::isfinite(s.omega_t); }
bool has_s(const FrequencySpecs& s) { return std::isfinite(s.omega_s); }

void validate_specs(const FrequencySpecs& s) {
  require_positive(s.omega_c, "omega_c");
  require_in_range(s.phase_margin, 0.0, 180.0, "phase_margin");
  if (!std::isnan(s.omega_t)) {
    require_positive(s.omega_t, "omega_t");
    require_finite(s.t_max_db, "t_max_db");
  }
  if (!std::isnan(s.omega_s)) {
    require_positive(s.omega_s, "omega_s");
    require_finite(s.s_max_db, "s_max_db");
  }
}

void validate_options(const TuningOptions& o) {
  require_in_range(o.lambda_min, 0.0, 2.0, "lambda_min");
  require_in_range(o.lambda_max, 0.0, 2.0, "lambda_max");
  require_in_range(o.mu_min, 0.0, 2.0, "mu_min");
  require_in_range(o.mu_max, 0.0, 2.0, "mu_max");
  if (!(o.lambda_min < o.lambda_max)) throw std::invalid_argument("lambda_min must be < lambda_max");
  if (!(o.mu_min < o.mu_max)) throw std::invalid_argument("mu_min must be < mu_max");
  if (!std::isnan(o.lambda)) require_in_range(o.lambda, 0.0, 2.0, "lambda");
  require_finite(o.derivative_filter, "derivative_filter");
  if (o.derivative_filter < 0.0) {
    throw std::invalid_argument("derivative_filter must be >= 0, got " + detail::format_double(o.derivative_filter));
  }
  if (o.starts_per_order < 1) throw std::invalid_argument("starts_per_order must be >= 1");
  if (o.max_evaluations < 10) throw std::invalid_argument("max_evaluations must be >= 10");
  if (o.plant_sign < -1 || o.plant_sign > 1) throw std::invalid_argument("plant_sign must be -1, 0 or 1");
}

// The gain crossover of L nearest w0 within a decade either side (Brent in ln w on log|L|).
std::pair<bool, double> crossover_near(const FoPid& c, const Plant& p, double w0) {
  auto g = [&](double x) {
    const double w = std::exp(x);
    return std::log(std::abs(c.evaluate(cd(0.0, w)) * p.value(w)));
  };
  const double x0 = std::log(w0), span = std::log(10.0);
  const int n = 400;
  double best = kNaN, bestd = std::numeric_limits<double>::infinity();
  double xa = x0 - span, ga = g(xa);
  double closest = xa, closest_g = std::abs(ga);
  for (int i = 1; i <= n; ++i) {
    const double xb = x0 - span + 2.0 * span * i / n, gb = g(xb);
    if (std::abs(gb) < closest_g) closest_g = std::abs(gb), closest = xb;
    if (std::isfinite(ga) && std::isfinite(gb) && (ga == 0.0 || (ga > 0) != (gb > 0))) {
      const double r = detail::brent_root(g, xa, xb, ga, gb, 1e-15);
      if (std::abs(r - x0) < bestd) bestd = std::abs(r - x0), best = r;
    }
    xa = xb, ga = gb;
  }
  if (std::isnan(best)) return {false, std::exp(closest)};
  return {true, std::exp(best)};
}

// Closed-loop stability and Ms: FeedbackLoop's Nyquist count and peak_sensitivity() for a plant
// given as a transfer function. A callable plant is known on the imaginary axis only, so its
// count follows arg F, F = 1 + L, up the axis (log_scan_arg_change(), the winding rule of
// FeedbackLoop::stability()) from eps = 1e-12 omega_c to where |L| < 1e-4: with L ~ c s^-nu at 0
// (nu = lambda plus the plant's order there, estimated from the response) the indentation turns
// arg F by -max(nu, 0) pi and the large arc by nothing, so Z = max(nu, 0) / 2 - (arg F(jR) -
// arg F(j eps)) / pi (the plant assumed stable).
struct NyquistCount {
  bool assessed = false;
  double z = 0.0;
  std::string note;
};

const char* const kNoRollOff =
    "closed-loop stability not assessed: |L(j omega)| does not fall below 1e-4 by 1e12 omega_c (a loop that does "
    "not roll off, e.g. Kd s^mu rising faster than the plant falls: use a derivative filter or a smaller mu)";

NyquistCount nyquist(const FoPid& c, const Plant& p, double wc) {
  NyquistCount out;
  if (p.siso) {
    try {
      const LoopStability st = FeedbackLoop(*p.siso, c).stability();
      out.assessed = st.success;
      out.z = st.closed_loop_rhp_poles;
      if (!st.success) out.note = "closed-loop stability not assessed: " + st.message;
    } catch (const std::domain_error&) {
      out.note = kNoRollOff;
    }
    return out;
  }
  auto loop = [&](double w) { return c.evaluate(cd(0.0, w)) * p.value(w); };
  const double eps = wc * 1e-12;
  const double nu_g = std::log(std::abs(p.value(eps) / p.value(10.0 * eps))) / std::log(10.0);
  const double nu = std::max(0.0, (c.ki != 0.0 ? c.lambda : 0.0) + nu_g);
  double r = wc;
  while (r < wc * 1e12 && std::abs(loop(r)) >= 1e-4) r *= 2.0;
  if (std::abs(loop(r)) >= 1e-4) {
    out.note = kNoRollOff;
    return out;
  }
  const double total = log_scan_arg_change([&](double w) { return 1.0 + loop(w); }, eps, 4.0 * r, 100);
  out.z = nu / 2.0 - total / kPi;
  out.assessed = std::abs(out.z - std::round(out.z)) < 0.05;
  if (!out.assessed) out.note = "closed-loop stability not assessed: the Nyquist count " + std::to_string(out.z) +
                                " is not near an integer";
  return out;
}

double max_sensitivity(const FoPid& c, const Plant& p, double wc) {
  if (p.siso) return FeedbackLoop(*p.siso, c).peak_sensitivity(wc * 1e-4, wc * 1e4, 50).value;
  return std::pow(10.0, log_scan_peak([&](double x) { return s_db(c, p, std::exp(x)); }, wc * 1e-4, wc * 1e4, 50)
                            .value / 20.0);
}

SpecCheck row(const std::string& name, double target, double achieved, double error, bool holds,
              const std::string& unit) {
  SpecCheck s;
  s.name = name;
  s.target = target;
  s.achieved = achieved;
  s.error = error;
  s.holds = holds;
  s.unit = unit;
  return s;
}

void add_bound_rows(TuningResult& r, const FoPid& c, const Plant& p, const FrequencySpecs& specs) {
  if (has_t(specs)) {
    const double m =
        log_scan_peak([&](double x) { return t_db(c, p, std::exp(x)); }, specs.omega_t, specs.omega_t * 1e4, 80).value;
    const double e = m - specs.t_max_db;
    r.specs.push_back(row("t_bound", specs.t_max_db, m, e, e <= kSpecTolerance * std::max(1.0, std::abs(specs.t_max_db)),
                          "dB"));
  }
  if (has_s(specs)) {
    const double m =
        log_scan_peak([&](double x) { return s_db(c, p, std::exp(x)); }, specs.omega_s * 1e-4, specs.omega_s, 80).value;
    const double e = m - specs.s_max_db;
    r.specs.push_back(row("s_bound", specs.s_max_db, m, e, e <= kSpecTolerance * std::max(1.0, std::abs(specs.s_max_db)),
                          "dB"));
  }
}

// The spec table of c on p (the check every tuner reports), with success and message.
TuningResult check(const FoPid& c, const Plant& p, const FrequencySpecs& specs) {
  TuningResult r;
  r.controller = c;
  r.targets = specs;
  const auto [found, wc] = crossover_near(c, p, specs.omega_c);
  const double wce = std::abs(wc - specs.omega_c) / specs.omega_c;
  r.specs.push_back(row("omega_c", specs.omega_c, wc, wce, found && wce <= kSpecTolerance, "rad/s"));
  const cd l = c.evaluate(cd(0.0, wc)) * p.value(wc);
  const double pm = wrap_deg(180.0 + std::arg(l) * 180.0 / kPi);
  const double pme = std::abs(pm - specs.phase_margin) / specs.phase_margin;
  r.specs.push_back(row("phase_margin", specs.phase_margin, pm, pme, found && pme <= kSpecTolerance, "deg"));
  if (specs.flat_phase) {
    const double sl = phase_slope(c, p, wc);
    r.specs.push_back(row("flat_phase", 0.0, sl, std::abs(sl), std::abs(sl) <= kSpecTolerance, "rad"));
  }
  add_bound_rows(r, c, p, specs);
  r.ms = max_sensitivity(c, p, specs.omega_c);
  std::string failed;
  if (p.assess_stability) {
    const NyquistCount nq = nyquist(c, p, specs.omega_c);
    r.stability_assessed = nq.assessed;
    r.closed_loop_rhp_poles = nq.z;
    r.closed_loop_stable = nq.assessed && std::lround(nq.z) == 0;
    if (!nq.assessed) {
      failed = nq.note;
    } else if (!r.closed_loop_stable) {
      failed = "closed loop unstable (Nyquist: " + std::to_string(std::lround(nq.z)) + " poles in Re s > 0)";
    }
  }
  for (const SpecCheck& s : r.specs) {
    if (s.holds) continue;
    failed += (failed.empty() ? "" : "; ") + s.name + " (target " + fmt(s.target) + " " + s.unit + ", achieved " +
              fmt(s.achieved) + ", " + (s.unit == "dB" ? "excess " : "error ") + fmt(s.error) + ")";
  }
  if (!found) failed = "no gain crossover within a decade of omega_c; " + failed;
  r.success = failed.empty();
  r.message = r.success ? "all specifications met" : "specifications not met: " + failed;
  return r;
}

// |T(j wc)| = |S(j wc)| = 1 / (2 sin(phi_m / 2)) once |L| = 1 and the phase margin is phi_m: a T
// bound from w_t <= wc or an S bound up to w_s >= wc below it contradicts them.
std::string contradiction(const FrequencySpecs& s) {
  const double at_wc = db(1.0 / (2.0 * std::sin(s.phase_margin * kPi / 360.0)));
  std::string out;
  if (has_t(s) && s.omega_t <= s.omega_c && s.t_max_db < at_wc) {
    out += "t_bound contradicts omega_c and phase_margin: omega_t <= omega_c and |T(j omega_c)| = 1 / (2 sin(pm/2)) = " +
           fmt(at_wc) + " dB > t_max_db = " + fmt(s.t_max_db) + " dB";
  }
  if (has_s(s) && s.omega_s >= s.omega_c && s.s_max_db < at_wc) {
    out += std::string(out.empty() ? "" : "; ") +
           "s_bound contradicts omega_c and phase_margin: omega_s >= omega_c and |S(j omega_c)| = 1 / (2 sin(pm/2)) = " +
           fmt(at_wc) + " dB > s_max_db = " + fmt(s.s_max_db) + " dB";
  }
  return out;
}

void prepend(TuningResult& r, const std::string& text) {
  if (text.empty()) return;
  r.success = false;
  r.message = r.message == "all specifications met" ? text : text + "; " + r.message;
}

// Kp, Ki of Kp + Ki (j wc)^-lambda = target (a complex number).
std::pair<double, double> pi_gains(cd target, double lambda, double wc) {
  const double ki = -target.imag() * std::pow(wc, lambda) / std::sin(lambda * kPi / 2.0);
  const double kp = target.real() - ki * std::pow(wc, -lambda) * std::cos(lambda * kPi / 2.0);
  return {kp, ki};
}

bool signs_ok(double kp, double ki, int sign) { return sign * ki > 0.0 && sign * kp >= 0.0; }

FoPid raw_fopid(double kp, double ki, double lambda, double kd, double mu, double tf) {
  FoPid c;
  c.kp = kp, c.ki = ki, c.lambda = lambda, c.kd = kd, c.mu = mu, c.tf = tf;
  return c;
}

TuningResult tune_fopi_impl(const Plant& p, const FrequencySpecs& specs, const TuningOptions& o) {
  validate_specs(specs);
  validate_options(o);
  if (!specs.flat_phase && std::isnan(o.lambda)) {
    throw std::invalid_argument(
        "options.lambda must be set when flat_phase is false (FO-PI has three parameters for two equations; "
        "lambda = 1 is the integer PI)");
  }
  const double wc = specs.omega_c;
  const cd g = p.value(wc);
  if (!(std::isfinite(g.real()) && std::isfinite(g.imag())) || std::abs(g) == 0.0) {
    throw std::invalid_argument("plant response at omega_c must be finite and non-zero");
  }
  const int sign = o.plant_sign != 0 ? o.plant_sign : p.sign;
  const cd target = std::polar(1.0, (specs.phase_margin - 180.0) * kPi / 180.0) / g;
  int nfev = 0;
  auto controller = [&](double lam) {
    const auto [kp, ki] = pi_gains(target, lam, wc);
    return raw_fopid(kp, ki, lam, 0.0, 1.0, 0.0);
  };
  auto flat = [&](double lam) {
    ++nfev;
    check_interrupt_every(static_cast<std::size_t>(nfev), 256);
    return phase_slope(controller(lam), p, wc);
  };
  std::vector<double> roots;
  std::string note;
  if (!std::isnan(o.lambda)) {
    roots.push_back(o.lambda);
  } else {
    const int n = 400;
    double la = o.lambda_min, fa = flat(la);
    double closest = la, closest_f = std::abs(fa);
    for (int i = 1; i <= n; ++i) {
      const double lb = o.lambda_min + (o.lambda_max - o.lambda_min) * i / n, fb = flat(lb);
      if (std::abs(fb) < closest_f) closest_f = std::abs(fb), closest = lb;
      if (fa == 0.0 || (fa > 0) != (fb > 0)) roots.push_back(detail::brent_root(flat, la, lb, fa, fb, 1e-15));
      la = lb, fa = fb;
    }
    if (roots.empty()) {
      roots.push_back(closest);
      note = "flat phase cannot be met with lambda in [" + fmt(o.lambda_min) + ", " + fmt(o.lambda_max) +
             "]: the smallest |omega d arg L / d omega| is " + fmt(closest_f) + " rad at lambda = " + fmt(closest);
    }
  }
  TuningResult best;
  bool have = false;
  std::string wrong_sign;
  int feasible = 0;
  for (double lam : roots) {
    const FoPid c = controller(lam);
    if (!signs_ok(c.kp, c.ki, sign)) {
      wrong_sign += (wrong_sign.empty() ? "" : ", ") + std::string("lambda = ") + fmt(lam) + " (Kp = " + fmt(c.kp) +
                    ", Ki = " + fmt(c.ki) + ")";
      if (have) continue;
    }
    TuningResult r = check(c, p, specs);
    const bool ok = r.success && signs_ok(c.kp, c.ki, sign);
    feasible += ok ? 1 : 0;
    const bool best_ok = have && best.success && signs_ok(best.controller.kp, best.controller.ki, sign);
    if (!have || (ok && !best_ok) || (ok == best_ok && r.ms < best.ms)) best = std::move(r), have = true;
  }
  best.controller = fopi(best.controller.kp, best.controller.ki, best.controller.lambda);
  best.nfev = nfev;
  best.candidates = feasible;
  if (!signs_ok(best.controller.kp, best.controller.ki, sign)) {
    prepend(best, "omega_c = " + fmt(wc) + " rad/s with phase_margin = " + fmt(specs.phase_margin) + " deg" +
                      (specs.flat_phase ? " and flat_phase" : "") +
                      " cannot be met by an FO-PI with gains of the plant's sign (" + std::to_string(sign) +
                      "): every solution has Kp or Ki of the other sign: " + wrong_sign);
  }
  prepend(best, note);
  prepend(best, contradiction(specs));
  return best;
}

struct PidObjective {
  const Plant* p;
  const FrequencySpecs* specs;
  cd target;
  double wc, tf;
  int sign;
  double fixed_lambda = std::numeric_limits<double>::quiet_NaN();  // NaN: lambda is z[0]
  int nfev = 0;
  bool interrupted = false;

  // NLopt's variables z: (lambda, mu, ln Kd share), or (mu, ln Kd share) for a fixed lambda.
  std::array<double, 3> full(const double* z) const {
    if (std::isnan(fixed_lambda)) return {z[0], z[1], z[2]};
    return {fixed_lambda, z[0], z[1]};
  }

  FoPid controller(const double* x) const {
    const double lam = x[0], mu = x[1];
    const cd f = 1.0 + tf * cd(0.0, wc);
    const double kd = sign * std::abs(target) * std::pow(wc, -mu) * std::abs(f) * std::exp(x[2]);
    const cd d = kd * spow(cd(0.0, wc), mu) / f;
    const auto [kp, ki] = pi_gains(target - d, lam, wc);
    return raw_fopid(kp, ki, lam, kd, mu, tf);
  }

  // Squared flat-phase residual plus penalties (bounds kept 1e-3 dB inside, gains' signs).
  double operator()(const double* x) {
    ++nfev;
    const FoPid c = controller(x);
    const double sl = phase_slope(c, *p, wc);
    double pen = 0.0;
    const double scale = std::abs(target);
    pen += std::pow(std::max(0.0, -sign * c.ki) / scale, 2) + std::pow(std::max(0.0, -sign * c.kp) / scale, 2);
    if (has_t(*specs)) {
      const double m = log_scan_peak([&](double z) { return t_db(c, *p, std::exp(z)); }, specs->omega_t,
                                     specs->omega_t * 1e3, 15)
                           .value;
      pen += std::pow(std::max(0.0, m - specs->t_max_db + 1e-3) / 20.0, 2);
    }
    if (has_s(*specs)) {
      const double m = log_scan_peak([&](double z) { return s_db(c, *p, std::exp(z)); }, specs->omega_s * 1e-3,
                                     specs->omega_s, 15)
                           .value;
      pen += std::pow(std::max(0.0, m - specs->s_max_db + 1e-3) / 20.0, 2);
    }
    const double v = sl * sl + 100.0 * pen;
    return std::isfinite(v) ? v : 1e10;
  }
};

double nlopt_objective(unsigned, const double* x, double*, void* data) {
  auto* o = static_cast<PidObjective*>(data);
  try {
    check_interrupt();
    return (*o)(o->full(x).data());
  } catch (const Interrupted&) {
    o->interrupted = true;
    throw nlopt::forced_stop();
  }
}

TuningResult tune_fopid_impl(const Plant& p, const FrequencySpecs& specs, const TuningOptions& o) {
  validate_specs(specs);
  validate_options(o);
  const double wc = specs.omega_c;
  const cd g = p.value(wc);
  if (!(std::isfinite(g.real()) && std::isfinite(g.imag())) || std::abs(g) == 0.0) {
    throw std::invalid_argument("plant response at omega_c must be finite and non-zero");
  }
  PidObjective obj{&p, &specs, std::polar(1.0, (specs.phase_margin - 180.0) * kPi / 180.0) / g, wc,
                   o.derivative_filter, o.plant_sign != 0 ? o.plant_sign : p.sign};
  obj.fixed_lambda = o.lambda;
  const bool fixed_lambda = !std::isnan(o.lambda);
  const std::vector<double> lo = {fixed_lambda ? o.lambda : o.lambda_min, o.mu_min, -8.0};
  const std::vector<double> hi = {fixed_lambda ? o.lambda : o.lambda_max, o.mu_max, 3.0};
  const int n = o.starts_per_order;
  TuningResult best;
  bool have = false;
  int feasible = 0;
  for (int i = 0; i < (fixed_lambda ? 1 : n); ++i) {
    for (int j = 0; j < n; ++j) {
      std::vector<double> x = {fixed_lambda ? o.lambda : lo[0] + (hi[0] - lo[0]) * (i + 0.5) / n,
                               lo[1] + (hi[1] - lo[1]) * (j + 0.5) / n, -1.0};
      const std::size_t skip = fixed_lambda ? 1 : 0;
      std::vector<double> z(x.begin() + static_cast<std::ptrdiff_t>(skip), x.end());
      nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(z.size()));
      opt.set_lower_bounds(std::vector<double>(lo.begin() + static_cast<std::ptrdiff_t>(skip), lo.end()));
      opt.set_upper_bounds(std::vector<double>(hi.begin() + static_cast<std::ptrdiff_t>(skip), hi.end()));
      opt.set_min_objective(nlopt_objective, &obj);
      opt.set_maxeval(o.max_evaluations);
      opt.set_xtol_rel(1e-12);
      opt.set_ftol_abs(1e-26);
      double f = 0.0;
      try {
        opt.optimize(z, f);
      } catch (const std::exception&) {
        // NLopt leaves its best point in z when it stops early (forced stop, roundoff-limited).
      }
      if (obj.interrupted) throw Interrupted();
      const std::array<double, 3> xf = obj.full(z.data());
      x.assign(xf.begin(), xf.end());
      FoPid c = obj.controller(x.data());
      // Polish the flat-phase root in lambda (mu and the derivative share fixed), or in the
      // derivative share when lambda is fixed.
      const int k = fixed_lambda ? 2 : 0;
      auto slope_at = [&](double v) {
        std::vector<double> y = x;
        y[k] = v;
        return phase_slope(obj.controller(y.data()), p, wc);
      };
      const double step = k == 0 ? 0.02 : 0.2;
      const double a = std::max(lo[k], x[k] - step), b = std::min(hi[k], x[k] + step);
      const double fa = slope_at(a), fb = slope_at(b);
      if ((fa > 0) != (fb > 0)) {
        std::vector<double> y = x;
        y[k] = detail::brent_root(slope_at, a, b, fa, fb, 1e-15);
        const FoPid cp = obj.controller(y.data());
        if (std::abs(phase_slope(cp, p, wc)) < std::abs(phase_slope(c, p, wc))) c = cp;
      }
      TuningResult r = check(c, p, specs);
      const bool ok = r.success && signs_ok(c.kp, c.ki, obj.sign);
      feasible += ok ? 1 : 0;
      const bool best_ok = have && best.success && signs_ok(best.controller.kp, best.controller.ki, obj.sign);
      auto worst = [](const TuningResult& t) {
        double w = 0.0;
        for (const SpecCheck& s : t.specs) w = std::max(w, s.unit == "dB" ? std::max(0.0, s.error) : s.error);
        return w;
      };
      if (!have || (ok && !best_ok) || (ok && best_ok && r.ms < best.ms) || (!ok && !best_ok && worst(r) < worst(best))) {
        best = std::move(r);
        have = true;
      }
    }
  }
  const FoPid& c = best.controller;
  best.controller = fopid(c.kp, c.ki, c.lambda, c.kd, c.mu, c.tf);
  best.nfev = obj.nfev;
  best.candidates = feasible;
  if (!signs_ok(best.controller.kp, best.controller.ki, obj.sign)) {
    prepend(best, "omega_c = " + fmt(wc) + " rad/s with phase_margin = " + fmt(specs.phase_margin) +
                      " deg: no solution found with gains of the plant's sign (" + std::to_string(obj.sign) + ")");
  }
  prepend(best, contradiction(specs));
  return best;
}

}  // namespace

namespace {

// The public overloads: a Siso or a callable plant, the same tuner.
template <class P>
TuningResult tune(const P& plant, const FrequencySpecs& specs, const TuningOptions& options,
                  TuningResult (*impl)(const Plant&, const FrequencySpecs&, const TuningOptions&)) {
  validate_specs(specs);
  return impl(make_plant(plant, specs.omega_c), specs, options);
}

template <class P>
TuningResult evaluate_specs_of(const FoPid& controller, const P& plant, const FrequencySpecs& specs) {
  validate_specs(specs);
  if (controller.form != FoPidForm::parallel) throw std::invalid_argument("controller must be of the parallel form");
  TuningResult r = check(controller, make_plant(plant, specs.omega_c), specs);
  prepend(r, contradiction(specs));
  return r;
}

}  // namespace

TuningResult tune_fopi(const Siso& plant, const FrequencySpecs& specs, const TuningOptions& options) {
  return tune(plant, specs, options, tune_fopi_impl);
}
TuningResult tune_fopi(const PlantResponse& plant, const FrequencySpecs& specs, const TuningOptions& options) {
  return tune(plant, specs, options, tune_fopi_impl);
}
TuningResult tune_fopid(const Siso& plant, const FrequencySpecs& specs, const TuningOptions& options) {
  return tune(plant, specs, options, tune_fopid_impl);
}
TuningResult tune_fopid(const PlantResponse& plant, const FrequencySpecs& specs, const TuningOptions& options) {
  return tune(plant, specs, options, tune_fopid_impl);
}

TuningResult evaluate_specs(const FoPid& controller, const Siso& plant, const FrequencySpecs& specs) {
  return evaluate_specs_of(controller, plant, specs);
}
TuningResult evaluate_specs(const FoPid& controller, const PlantResponse& plant, const FrequencySpecs& specs) {
  return evaluate_specs_of(controller, plant, specs);
}

InvariantPhaseMarginDesign invariant_phase_margin_design(const Fotf& g_hat, double time_constant, double beta,
                                                         double omega_c, double phase_margin,
                                                         const TuningOptions& options) {
  require_positive(time_constant, "time_constant");
  require_in_range(beta, 0.0, 2.0, "beta");
  if (g_hat.is_zero()) throw std::invalid_argument("g_hat must not be zero");
  if (g_hat.delay() != 0.0) {
    throw std::domain_error("g_hat must be delay-free: its inverse would be a prediction exp(+L s)");
  }
  const Fotf inv = Fotf::constant(1.0) / g_hat;
  if (!inv.is_proper()) {
    throw std::domain_error("g_hat^-1 must be proper (g_hat of relative order <= 0), got relative order " +
                            fmt(g_hat.relative_order()));
  }
  const StabilityResult zeros = stability(inv);
  if (!zeros.stable) {
    throw std::domain_error("g_hat must be minimum phase: g_hat^-1 has " + std::to_string(zeros.rhp_poles) +
                            " poles (zeros of g_hat) in Re s >= 0, so C = (h s^alpha + L) g_hat^-1 would be unstable");
  }
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(1), zero = Eigen::VectorXd::Zero(1);
  const Eigen::VectorXd den_c = (Eigen::VectorXd(2) << time_constant, 1.0).finished();
  const Eigen::VectorXd den_e = (Eigen::VectorXd(2) << beta, 0.0).finished();
  const Fotf lag(one, zero, den_c, den_e);
  FrequencySpecs specs;
  specs.omega_c = omega_c;
  specs.phase_margin = phase_margin;
  specs.flat_phase = true;
  TuningOptions o = options;
  o.plant_sign = 1;
  InvariantPhaseMarginDesign d;
  d.tuning = tune_fopi(Siso(lag), specs, o);
  d.factor = d.tuning.controller;
  d.h = d.factor.ki;
  d.l = d.factor.kp;
  d.alpha = -d.factor.lambda;
  for (const SpecCheck& s : d.tuning.specs) {
    if (s.name == "phase_margin") d.predicted_phase_margin = s.achieved;
  }
  d.loop = d.factor.to_fotf() * lag;
  d.controller = d.factor.to_fotf() * inv;
  d.success = d.tuning.success;
  d.message = d.tuning.message;
  return d;
}

TuningResult tune_fopi_from_relay(const std::vector<FrequencyPoint>& points, double phase_margin, double phase_slope_in,
                                  const TuningOptions& options, double omega_c) {
  if (points.empty() || points.size() > 2) {
    throw std::invalid_argument("points must hold one or two frequency points, got " + std::to_string(points.size()));
  }
  for (const FrequencyPoint& pt : points) {
    require_positive(pt.omega, "points.omega");
    require_finite(pt.response.real(), "points.response");
    require_finite(pt.response.imag(), "points.response");
    if (std::abs(pt.response) == 0.0) throw std::invalid_argument("points.response must be non-zero");
  }
  double wc = 0.0;
  cd g, dlog;
  if (points.size() == 2) {
    const FrequencyPoint& a = points[0];
    const FrequencyPoint& b = points[1];
    const double dl = std::log(b.omega / a.omega);
    if (!(std::abs(dl) > 1e-9)) throw std::invalid_argument("points must be at different frequencies");
    const cd ratio = std::log(b.response / a.response);  // principal: the points must be within pi in phase
    double t = 0.5;
    if (!std::isnan(omega_c)) {
      require_positive(omega_c, "omega_c");
      t = std::log(omega_c / a.omega) / dl;
      if (t < 0.0 || t > 1.0) {
        throw std::invalid_argument("omega_c must lie between the two measured frequencies " + fmt(a.omega) + " and " +
                                    fmt(b.omega) + ", got " + fmt(omega_c));
      }
    }
    wc = a.omega * std::exp(t * dl);
    g = a.response * std::exp(t * ratio);
    dlog = ratio / dl / wc;
    if (!std::isnan(phase_slope_in)) dlog = cd(dlog.real(), phase_slope_in);
  } else {
    if (std::isnan(phase_slope_in)) {
      throw std::invalid_argument("phase_slope (d arg G / d omega at the point) must be given with a single point");
    }
    require_finite(phase_slope_in, "phase_slope");
    if (!std::isnan(omega_c) && std::abs(omega_c - points[0].omega) > 1e-12 * points[0].omega) {
      throw std::invalid_argument("omega_c must be the measured frequency with a single point, got " + fmt(omega_c));
    }
    wc = points[0].omega;
    g = points[0].response;
    // d ln|G| / d ln w from Bode's gain-phase relation for a minimum-phase plant (exact for
    // s^a): only the reported crossover estimate uses it.
    dlog = cd(2.0 / kPi * std::arg(g) / wc, phase_slope_in);
  }
  // The local model: a power law through the point with the measured slopes,
  // G(j w) ~ g (w / wc)^(wc dlog).
  Plant p;
  const cd n = wc * dlog;
  p.value = [g, n, wc](double w) { return g * std::exp(n * std::log(w / wc)); };
  p.dlog = [n](double w) { return n / w; };
  p.assess_stability = false;
  p.sign = options.plant_sign == 0 ? 1 : options.plant_sign;
  FrequencySpecs specs;
  specs.omega_c = wc;
  specs.phase_margin = phase_margin;
  specs.flat_phase = true;
  TuningResult r = tune_fopi_impl(p, specs, options);
  r.message += " (on the local model of the measured points at omega_c = " + fmt(wc) +
               " rad/s; closed-loop stability is not assessed from two points)";
  return r;
}

}  // namespace fracpp::control
