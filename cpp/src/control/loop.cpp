#include "fracpp/control/loop.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "fracpp/common/brent.hpp"
#include "fracpp/common/interrupt.hpp"
#include "fracpp/common/validate.hpp"
#include "fracpp/lti/laplace.hpp"
#include "fracpp/lti/roots.hpp"
#include "fracpp/lti/timeresp.hpp"

namespace fracpp::control {

namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

double siso_relative_order(const Siso& g) {
  return std::visit(Overloaded{[](const Fotf& f) { return f.relative_order(); },
                               [](const FotfSum& f) {
                                 double r = kInf;
                                 for (const Fotf& t : f.terms()) r = std::min(r, t.relative_order());
                                 return r;
                               }},
                    g);
}

double controller_relative_order(const FeedbackLoop::Controller& c) {
  return std::visit(Overloaded{[](const FoPid& p) {
                                 switch (p.form) {
                                   case FoPidForm::parallel: return p.to_fotf().relative_order();
                                   case FoPidForm::pi_power: return 0.0;
                                   case FoPidForm::pd_power: return (p.tf > 0.0 || p.kd == 0.0) ? 0.0 : -p.mu;
                                 }
                                 return 0.0;
                               },
                               [](const Siso& g) { return siso_relative_order(g); }},
                    c);
}

double controller_delay(const FeedbackLoop::Controller& c) {
  return std::visit(Overloaded{[](const FoPid&) { return 0.0; }, [](const Siso& g) { return fracpp::delay(g); }},
                    c);
}

double controller_dc(const FeedbackLoop::Controller& c) {
  return std::visit(Overloaded{[](const FoPid& p) {
                                 switch (p.form) {
                                   case FoPidForm::parallel: return p.to_fotf().dc_gain();
                                   case FoPidForm::pi_power: return p.ki > 0.0 ? kInf : std::pow(p.kp, p.lambda);
                                   case FoPidForm::pd_power: return std::pow(p.kp, p.mu);
                                 }
                                 return 0.0;
                               },
                               [](const Siso& g) { return fracpp::dc_gain(g); }},
                    c);
}

// The denominators whose first-sheet roots are the open-loop poles (none for the power forms:
// their only singularities are branch points on the closed negative real axis).
void collect_denominators(const Siso& g, std::vector<Fotf>* store) {
  std::visit(Overloaded{[&](const Fotf& f) { store->push_back(f); },
                        [&](const FotfSum& f) {
                          for (const Fotf& t : f.terms()) store->push_back(t);
                        }},
             g);
}

// The arg increment of f from (x0, f0) to (x1, f1), bisecting wherever one step would turn by more
// than pi/8 (a full turn inside one step then needs a feature sharper than 2^-depth of it).
template <class Fn>
double arg_increment(const Fn& f, double x0, cd f0, double x1, cd f1, int depth, double* min_abs) {
  const double d = std::arg(f1 / f0);
  if (std::abs(d) <= kPi / 8 || depth >= 48) return d;
  const double xm = 0.5 * (x0 + x1);
  const cd fm = f(xm);
  *min_abs = std::min(*min_abs, std::abs(fm));
  return arg_increment(f, x0, f0, xm, fm, depth + 1, min_abs) + arg_increment(f, xm, fm, x1, f1, depth + 1, min_abs);
}

// Total continuous arg change of f along the parameter grid x (increasing).
template <class Fn>
double follow_arg(const Fn& f, const std::vector<double>& x, double* min_abs) {
  double total = 0.0;
  cd prev = f(x.front());
  *min_abs = std::min(*min_abs, std::abs(prev));
  for (std::size_t i = 1; i < x.size(); ++i) {
    check_interrupt_every(i, 1024);
    const cd next = f(x[i]);
    *min_abs = std::min(*min_abs, std::abs(next));
    total += arg_increment(f, x[i - 1], prev, x[i], next, 0, min_abs);
    prev = next;
  }
  return total;
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = a + (b - a) * i / (n - 1);
  return x;
}

void check_scan(double omega_min, double omega_max, int points_per_decade) {
  require_positive(omega_min, "omega_min");
  require_positive(omega_max, "omega_max");
  if (!(omega_max > omega_min)) {
    throw std::invalid_argument("omega_max must be > omega_min, got " + detail::format_double(omega_max) +
                                " <= " + detail::format_double(omega_min));
  }
  if (points_per_decade < 2 || points_per_decade > 100000) {
    throw std::invalid_argument("points_per_decade must be in [2, 100000], got " +
                                std::to_string(points_per_decade));
  }
}

std::vector<double> log_grid(double omega_min, double omega_max, int points_per_decade) {
  const double decades = std::log10(omega_max / omega_min);
  const int n = static_cast<int>(std::ceil(decades * points_per_decade)) + 1;
  std::vector<double> x = linspace(std::log(omega_min), std::log(omega_max), std::max(n, 2));
  return x;
}

// Golden-section search for the maximum of g on [a, b] (log omega), to xtol.
template <class Fn>
double golden_max(const Fn& g, double a, double b, double xtol) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - r * (b - a), d = a + r * (b - a);
  double gc = g(c), gd = g(d);
  for (int it = 0; it < 200 && (b - a) > xtol; ++it) {
    if (gc > gd) {
      b = d;
      d = c;
      gd = gc;
      c = b - r * (b - a);
      gc = g(c);
    } else {
      a = c;
      c = d;
      gc = gd;
      d = a + r * (b - a);
      gd = g(d);
    }
  }
  return gc > gd ? c : d;
}

// The argument principle on the contour of FeedbackLoop::stability() for a characteristic
// function f (1 + L, or det(I + L)), with `bound` an upper bound of the loop's size in Re s >= 0
// (the delay-free magnitude) that must fall below 1e-3 on the large arc. Fills r.
void count_on_contour(const std::function<cd(cd)>& f, const std::function<double(cd)>& bound, int rhp,
                      const std::string& name, bool searched, LoopStability* r) {
  r->open_loop_rhp_poles = rhp;
  double big = 1e2;
  auto arc_max = [&](double radius) {
    double mx = 0.0;
    for (double th : linspace(-kPi / 2, kPi / 2, 65)) mx = std::max(mx, bound(std::polar(radius, th)));
    return mx;
  };
  while (arc_max(big) >= 1e-3 && big < 1e15) big *= 10.0;
  if (arc_max(big) >= 1e-3) {
    r->message = "the loop gain does not fall below 1e-3 on any arc up to radius 1e15: the count cannot be closed";
    return;
  }
  const double small = 1e-8;
  double min_abs = kInf;
  const std::vector<double> axis = log_grid(small, big, 50);
  const double a_up = follow_arg([&](double x) { return f(cd(0.0, std::exp(x))); }, axis, &min_abs);
  const double a_small =
      follow_arg([&](double th) { return f(std::polar(small, th)); }, linspace(kPi / 2, -kPi / 2, 33), &min_abs);
  const double a_big =
      follow_arg([&](double th) { return f(std::polar(big, th)); }, linspace(-kPi / 2, kPi / 2, 65), &min_abs);
  // Counter-clockwise around Re s > 0: down the imaginary axis (twice the upper half by conjugate
  // symmetry), the indentation to the right of 0, the large arc.
  const double z = rhp + (-2.0 * a_up + a_small + a_big) / (2.0 * kPi);
  const double zi = std::round(z);
  r->closed_loop_rhp_poles = static_cast<int>(zi);
  r->encirclements = r->closed_loop_rhp_poles - rhp;
  r->error = std::abs(z - zi);
  r->min_return_difference = min_abs;
  r->omega_min = small;
  r->omega_max = big;
  const std::string range = " on the contour with indentation radius " + detail::format_double(small) +
                            " and arc radius " + detail::format_double(big);
  if (min_abs < 1e-8) {
    r->message = name + " nearly vanishes on the imaginary axis (min |" + name + "| = " +
                 detail::format_double(min_abs) + "): the loop is marginally stable" + range;
    return;
  }
  if (r->error > 0.05) {
    r->message = "the winding count is " + detail::format_double(z) + ", not close to an integer" + range;
    return;
  }
  r->success = true;
  r->stable = r->closed_loop_rhp_poles == 0;
  r->message = std::string(r->stable ? "stable" : "unstable") + ": Z = N + P = " + std::to_string(r->encirclements) +
               " + " + std::to_string(rhp) + " = " + std::to_string(r->closed_loop_rhp_poles) +
               " closed-loop poles in Re s > 0 (count error " + detail::format_double(r->error) + ", min |" + name +
               "| = " + detail::format_double(min_abs) + range + ")" +
               (searched ? "; open-loop poles by the irrational-order search, which can miss poles" : "");
}

// Open-loop first-sheet poles of the given denominators: the number in Re s > 0, or -1 with a
// message when one lies on the imaginary axis away from s = 0.
int rhp_poles(const std::vector<Fotf>& dens, bool* searched, std::string* message) {
  int rhp = 0;
  for (const Fotf& f : dens) {
    const FirstSheetRoots roots = first_sheet_roots(f.den_coeffs(), f.den_exponents());
    *searched = *searched || roots.method == RootMethod::search;
    const Eigen::VectorXcd s = roots.first_sheet();
    for (Eigen::Index k = 0; k < s.size(); ++k) {
      const double mag = std::abs(s(k));
      if (mag <= 1e-300) continue;  // s = 0: the indentation handles it
      if (std::abs(s(k).real()) <= 1e-9 * mag) {
        *message = "open-loop pole on the imaginary axis at s = " + detail::format_double(s(k).real()) + " + " +
                   detail::format_double(s(k).imag()) +
                   "j: the contour would need an indentation there (not supported)";
        return -1;
      }
      if (s(k).real() > 0.0) ++rhp;
    }
  }
  return rhp;
}

void controller_denominators(const FeedbackLoop::Controller& c, std::vector<Fotf>* dens) {
  if (const FoPid* p = std::get_if<FoPid>(&c)) {
    if (p->form == FoPidForm::parallel) dens->push_back(p->to_fotf());
  } else {
    collect_denominators(std::get<Siso>(c), dens);
  }
}

cd controller_value(const FeedbackLoop::Controller& c, cd s) {
  return std::visit(Overloaded{[&](const FoPid& p) { return p.evaluate(s); },
                               [&](const Siso& g) { return fracpp::evaluate(g, s); }},
                    c);
}

}  // namespace

LoopTransfer parse_loop_transfer(const std::string& name) {
  if (name == "L") return LoopTransfer::L;
  if (name == "S") return LoopTransfer::S;
  if (name == "T") return LoopTransfer::T;
  if (name == "CS") return LoopTransfer::CS;
  if (name == "GS") return LoopTransfer::GS;
  throw std::invalid_argument("which must be one of 'L', 'S', 'T', 'CS', 'GS', got '" + name + "'");
}

std::string to_string(LoopTransfer which) {
  switch (which) {
    case LoopTransfer::L: return "L";
    case LoopTransfer::S: return "S";
    case LoopTransfer::T: return "T";
    case LoopTransfer::CS: return "CS";
    case LoopTransfer::GS: return "GS";
  }
  return "L";
}

LoopSignal parse_loop_signal(const std::string& name) {
  if (name == "reference") return LoopSignal::reference;
  if (name == "disturbance") return LoopSignal::disturbance;
  throw std::invalid_argument("signal must be 'reference' or 'disturbance', got '" + name + "'");
}

std::string to_string(LoopSignal signal) {
  return signal == LoopSignal::reference ? "reference" : "disturbance";
}

FeedbackLoop::FeedbackLoop(Siso plant, Controller controller)
    : plant_(std::move(plant)), controller_(std::move(controller)) {
  if (is_zero(plant_)) throw std::invalid_argument("plant must not be zero");
  if (const Siso* c = std::get_if<Siso>(&controller_); c != nullptr && is_zero(*c)) {
    throw std::invalid_argument("controller must not be zero");
  }
  if (const FoPid* c = std::get_if<FoPid>(&controller_);
      c != nullptr && c->kp == 0.0 && c->ki == 0.0 && c->kd == 0.0) {
    throw std::invalid_argument("controller must not be zero (Kp = Ki = Kd = 0)");
  }
  delay_ = fracpp::delay(plant_) + controller_delay(controller_);
  relative_order_ = siso_relative_order(plant_) + controller_relative_order(controller_);
}

cd FeedbackLoop::controller_at(cd s) const { return controller_value(controller_, s); }

double FeedbackLoop::dc_gain(LoopTransfer which) const {
  const double c = controller_dc(controller_), g = fracpp::dc_gain(plant_);
  const bool ci = std::isinf(c), gi = std::isinf(g);
  // The limits of the closed-loop transfers as s -> 0+ with L(0) = c g, written so that
  // infinite DC gains (integral action) give the exact limits.
  switch (which) {
    case LoopTransfer::L:
      if ((ci && g == 0.0) || (gi && c == 0.0)) return 0.0;  // a zero cancels the integrator: limit not from DC gains
      return c * g;
    case LoopTransfer::S:
      if (ci || gi) return (ci && g == 0.0) || (gi && c == 0.0) ? 1.0 : 0.0;
      return 1.0 / (1.0 + c * g);
    case LoopTransfer::T:
      if (ci || gi) return (ci && g == 0.0) || (gi && c == 0.0) ? 0.0 : 1.0;
      return c * g / (1.0 + c * g);
    case LoopTransfer::CS:
      if (ci && gi) return 0.0;
      if (ci) return g == 0.0 ? c : 1.0 / g;
      if (gi) return 0.0;
      return c / (1.0 + c * g);
    case LoopTransfer::GS:
      if (ci && gi) return 0.0;
      if (gi) return c == 0.0 ? g : 1.0 / c;
      if (ci) return 0.0;
      return g / (1.0 + c * g);
  }
  return 0.0;
}

cd FeedbackLoop::evaluate(LoopTransfer which, cd s) const {
  const cd c = controller_at(s), g = fracpp::evaluate(plant_, s), l = c * g;
  switch (which) {
    case LoopTransfer::L: return l;
    case LoopTransfer::S: return 1.0 / (1.0 + l);
    case LoopTransfer::T: return l / (1.0 + l);
    case LoopTransfer::CS: return c / (1.0 + l);
    case LoopTransfer::GS: return g / (1.0 + l);
  }
  return l;
}

Eigen::VectorXcd FeedbackLoop::evaluate(LoopTransfer which, const Eigen::Ref<const Eigen::VectorXcd>& s) const {
  Eigen::VectorXcd out(s.size());
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    check_interrupt_every(static_cast<std::size_t>(i));
    out(i) = evaluate(which, s(i));
  }
  return out;
}

FoFrequencyResponse FeedbackLoop::frequency_response(LoopTransfer which,
                                                     const Eigen::Ref<const Eigen::VectorXd>& omega) const {
  require_nonempty(static_cast<std::size_t>(omega.size()), "omega");
  for (Eigen::Index i = 0; i < omega.size(); ++i) {
    if (!std::isfinite(omega(i)) || omega(i) < 0.0) {
      throw std::invalid_argument("omega must be finite and >= 0, element " + std::to_string(i) + " is " +
                                  detail::format_double(omega(i)));
    }
    if (i > 0 && !(omega(i) > omega(i - 1))) {
      throw std::invalid_argument("omega must be strictly increasing, element " + std::to_string(i) + " is " +
                                  detail::format_double(omega(i)));
    }
  }
  const FoFrequencyResponse fc = std::visit(
      Overloaded{[&](const FoPid& p) { return p.frequency_response(omega); },
                 [&](const Siso& g) { return fracpp::frequency_response(g, omega); }},
      controller_);
  const FoFrequencyResponse fg = fracpp::frequency_response(plant_, omega);
  FoFrequencyResponse r;
  r.omega = omega;
  const Eigen::Index n = omega.size();
  Eigen::VectorXd lmag = fc.magnitude.cwiseProduct(fg.magnitude), lph = fc.phase + fg.phase;
  if (which == LoopTransfer::L) {
    r.magnitude = lmag;
    r.phase = lph;
    return r;
  }
  // Continuous arg of 1 + L: branch fixed at the first frequency by L's own phase where |L| > 1
  // (1 + L ~ L), by 0 otherwise, then followed with sub-steps.
  auto one_plus_l = [&](double w) { return 1.0 + evaluate(LoopTransfer::L, cd(0.0, w)); };
  Eigen::VectorXd rd_mag(n), rd_ph(n);
  double min_abs = kInf;
  for (Eigen::Index i = 0; i < n; ++i) {
    cd v;
    if (std::isfinite(lmag(i))) {
      v = 1.0 + std::polar(lmag(i), lph(i));
    } else {
      v = cd(kInf, 0.0);
    }
    rd_mag(i) = std::isfinite(lmag(i)) ? std::abs(v) : kInf;
    if (i == 0) {
      const double principal = std::isfinite(lmag(i)) ? std::arg(v) : lph(i);
      const double ref = lmag(i) > 1.0 ? lph(i) : 0.0;
      rd_ph(i) = principal + 2 * kPi * std::round((ref - principal) / (2 * kPi));
      continue;
    }
    if (!std::isfinite(lmag(i - 1)) || !std::isfinite(lmag(i))) {
      rd_ph(i) = rd_ph(i - 1) + (lph(i) - lph(i - 1));
      continue;
    }
    const cd prev = 1.0 + std::polar(lmag(i - 1), lph(i - 1));
    rd_ph(i) = rd_ph(i - 1) + arg_increment(one_plus_l, omega(i - 1), prev, omega(i), v, 0, &min_abs);
  }
  switch (which) {
    case LoopTransfer::S:
      r.magnitude = rd_mag.cwiseInverse();
      r.phase = -rd_ph;
      break;
    case LoopTransfer::T:
      r.magnitude.resize(n);
      for (Eigen::Index i = 0; i < n; ++i) r.magnitude(i) = std::isfinite(lmag(i)) ? lmag(i) / rd_mag(i) : 1.0;
      r.phase = lph - rd_ph;
      break;
    case LoopTransfer::CS:
      r.magnitude.resize(n);
      for (Eigen::Index i = 0; i < n; ++i) {
        r.magnitude(i) = std::isfinite(lmag(i)) ? fc.magnitude(i) / rd_mag(i) : 1.0 / fg.magnitude(i);
      }
      r.phase = fc.phase - rd_ph;
      break;
    case LoopTransfer::GS:
      r.magnitude.resize(n);
      for (Eigen::Index i = 0; i < n; ++i) {
        r.magnitude(i) = std::isfinite(lmag(i)) ? fg.magnitude(i) / rd_mag(i) : 1.0 / fc.magnitude(i);
      }
      r.phase = fg.phase - rd_ph;
      break;
    case LoopTransfer::L: break;
  }
  return r;
}

PeakGain log_scan_peak(const std::function<double(double)>& mag, double omega_min, double omega_max,
                       int points_per_decade) {
  check_scan(omega_min, omega_max, points_per_decade);
  const std::vector<double> x = log_grid(omega_min, omega_max, points_per_decade);
  std::size_t best = 0;
  double best_val = -kInf;
  for (std::size_t i = 0; i < x.size(); ++i) {
    check_interrupt_every(i, 1024);
    const double v = mag(x[i]);
    if (v > best_val) {
      best_val = v;
      best = i;
    }
  }
  PeakGain p;
  const double a = x[best > 0 ? best - 1 : 0], b = x[std::min(best + 1, x.size() - 1)];
  const double xm = golden_max(mag, a, b, 1e-12 * std::max(1.0, std::abs(x[best])));
  const double vm = mag(xm);
  p.value = std::max(vm, best_val);
  p.omega = vm >= best_val ? std::exp(xm) : std::exp(x[best]);
  return p;
}

double log_scan_arg_change(const std::function<cd(double)>& f, double omega_min, double omega_max,
                           int points_per_decade, double* min_abs) {
  check_scan(omega_min, omega_max, points_per_decade);
  double seen = kInf;
  const double total =
      follow_arg([&](double x) { return f(std::exp(x)); }, log_grid(omega_min, omega_max, points_per_decade), &seen);
  if (min_abs != nullptr) *min_abs = seen;
  return total;
}

namespace {

PeakGain find_peak(const std::function<double(double)>& mag, double high_limit, double omega_min, double omega_max,
                   int points_per_decade) {
  PeakGain p = log_scan_peak(mag, omega_min, omega_max, points_per_decade);
  if (high_limit > p.value) {
    p.value = high_limit;
    p.omega = kInf;
  }
  return p;
}

}  // namespace

PeakGain FeedbackLoop::peak_sensitivity(double omega_min, double omega_max, int points_per_decade) const {
  // |S| -> 1 as omega -> inf for a strictly proper loop, 1/|1 + L(inf)| for a biproper one.
  double high = 1.0;
  if (relative_order_ <= 0.0) high = 0.0;
  auto mag = [&](double x) { return std::abs(evaluate(LoopTransfer::S, cd(0.0, std::exp(x)))); };
  return find_peak(mag, high, omega_min, omega_max, points_per_decade);
}

PeakGain FeedbackLoop::peak_complementary(double omega_min, double omega_max, int points_per_decade) const {
  auto mag = [&](double x) { return std::abs(evaluate(LoopTransfer::T, cd(0.0, std::exp(x)))); };
  return find_peak(mag, 0.0, omega_min, omega_max, points_per_decade);
}

StabilityMargins FeedbackLoop::margins(double omega_min, double omega_max, int points_per_decade) const {
  check_scan(omega_min, omega_max, points_per_decade);
  const FoPid* pid = std::get_if<FoPid>(&controller_);
  const Fotf* plant = std::get_if<Fotf>(&plant_);
  const Siso* csiso = std::get_if<Siso>(&controller_);
  const Fotf* cfotf = csiso != nullptr ? std::get_if<Fotf>(csiso) : nullptr;
  if (plant != nullptr && ((pid != nullptr && pid->is_fotf()) || cfotf != nullptr)) {
    const Fotf c = pid != nullptr ? pid->to_fotf() : *cfotf;
    return stability_margins(c * *plant, omega_min, omega_max, points_per_decade);
  }
  // Evaluation-based: the grid is refined until the phase changes by at most pi/8 per step, and
  // each bracket's phase continues from its left end as the principal angle of L(jx) / L(jw_i).
  const std::vector<double> x0 = log_grid(omega_min, omega_max, points_per_decade);
  auto lval = [&](double x) { return evaluate(LoopTransfer::L, cd(0.0, std::exp(x))); };
  Eigen::VectorXd w0(static_cast<Eigen::Index>(x0.size()));
  for (std::size_t i = 0; i < x0.size(); ++i) w0(static_cast<Eigen::Index>(i)) = std::exp(x0[i]);
  const FoFrequencyResponse fl = frequency_response(LoopTransfer::L, w0);
  std::vector<double> x, ph;
  std::vector<cd> val;
  for (std::size_t i = 0; i < x0.size(); ++i) {
    check_interrupt_every(i, 1024);
    const cd v = lval(x0[i]);
    if (i > 0) {
      // Insert sub-steps where the bracket turns by more than pi/8.
      std::vector<std::pair<double, cd>> stack{{x0[i], v}};
      while (!stack.empty()) {
        const auto [xr, vr] = stack.back();
        const double d = std::arg(vr / val.back());
        if (std::abs(d) > kPi / 8 && xr - x.back() > 1e-12) {
          const double xm = 0.5 * (x.back() + xr);
          stack.emplace_back(xm, lval(xm));
          continue;
        }
        stack.pop_back();
        ph.push_back(ph.back() + d);
        x.push_back(xr);
        val.push_back(vr);
      }
      // Re-anchor on the exact continuation at the grid point.
      ph.back() = fl.phase(static_cast<Eigen::Index>(i));
    } else {
      x.push_back(x0[0]);
      val.push_back(v);
      ph.push_back(fl.phase(0));
    }
  }
  const std::size_t n = x.size();
  auto phase_at = [&](std::size_t i, double xx) { return ph[i] + std::arg(lval(xx) / val[i]); };
  std::vector<double> gcs, pcs;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double a = std::log(std::abs(val[i])), b = std::log(std::abs(val[i + 1]));
    if (a == 0.0) gcs.push_back(x[i]);
    if ((a < 0.0) != (b < 0.0) && b != 0.0 && a != 0.0) {
      gcs.push_back(detail::brent_root([&](double xx) { return std::log(std::abs(lval(xx))); }, x[i], x[i + 1], a, b,
                                       1e-14));
    }
    const double ka = std::floor((ph[i] + kPi) / (2 * kPi)), kb = std::floor((ph[i + 1] + kPi) / (2 * kPi));
    if (ka != kb) {
      const double level = 2 * kPi * std::max(ka, kb) - kPi;
      auto f = [&](double xx) { return phase_at(i, xx) - level; };
      pcs.push_back(detail::brent_root(f, x[i], x[i + 1], ph[i] - level, ph[i + 1] - level, 1e-14));
    }
  }
  auto bracket = [&](double xx) {
    return std::min<std::size_t>(n - 2, static_cast<std::size_t>(std::max<std::ptrdiff_t>(
                                            0, std::upper_bound(x.begin(), x.end(), xx) - x.begin() - 1)));
  };
  return detail::assemble_margins(
      gcs, pcs, [&](double xx) { return std::abs(lval(xx)); }, [&](double xx) { return phase_at(bracket(xx), xx); });
}

void FeedbackLoop::require_proper(const char* what) const {
  if (relative_order_ < 0.0) {
    throw std::domain_error(std::string(what) + " needs a proper loop C G (relative order >= 0), got relative order " +
                            detail::format_double(relative_order_) +
                            ": filter the derivative action (Tf > 0) or lower its order");
  }
}

LoopStability FeedbackLoop::stability() const {
  require_proper("stability");
  LoopStability r;
  if (relative_order_ <= 1e-12 && delay_ > 0.0) {
    r.message =
        "neutral-type loop: L = C G does not vanish at high frequency (relative order 0) and has a delay, so "
        "chains of closed-loop roots approach the imaginary axis and the Nyquist count cannot be decided; add "
        "roll-off (a derivative filter or a strictly proper plant)";
    return r;
  }
  // Open-loop poles in Re s > 0 (first sheet) of the delay-free denominators.
  std::vector<Fotf> dens;
  collect_denominators(plant_, &dens);
  controller_denominators(controller_, &dens);
  bool searched = false;
  const int rhp = rhp_poles(dens, &searched, &r.message);
  if (rhp < 0) return r;
  auto lfun = [&](cd s) { return evaluate(LoopTransfer::L, s); };
  // |e^{-Ls}| <= 1 in Re s >= 0, so the delay-free |L| bounds |L| beyond the arc.
  auto bound = [&](cd s) { return std::abs(lfun(s) * std::exp(delay_ * s)); };
  count_on_contour([&](cd s) { return 1.0 + lfun(s); }, bound, rhp, "1 + L", searched, &r);
  return r;
}

namespace {
// K of FeedbackLoop::step_response()'s delay-free pieces.
constexpr int kSeriesPieces = 6;

// The arguments shared by the SISO and MIMO step responses.
void validate_step_arguments(const Eigen::Ref<const Eigen::VectorXd>& t, int nodes, double tol) {
  validate_times(t);
  if (nodes < 0 || nodes > 2000) {
    throw std::invalid_argument("nodes must be in [0, 2000] (0: default), got " + std::to_string(nodes));
  }
  require_positive(tol, "tol");
}

// True for a loop proven stable; otherwise *message says why there is no bounded step response.
template <class Stability>
bool stable_for_step(const Stability& st, std::string* message) {
  if (st.success && st.stable) return true;
  *message = st.success ? "the closed loop is unstable (" + st.message + "): no bounded step response"
                        : "closed-loop stability undecided: " + st.message;
  return false;
}
}  // namespace

LoopResponse FeedbackLoop::step_response(const Eigen::Ref<const Eigen::VectorXd>& t, LoopSignal signal, int nodes,
                                         double tol) const {
  validate_step_arguments(t, nodes, tol);
  require_proper("step_response");
  LoopResponse r;
  r.signal = signal;
  r.time = t;
  if (!stable_for_step(stability(), &r.message)) return r;
  const double gdelay = fracpp::delay(plant_), cdelay = controller_delay(controller_);
  const Siso g0 = without_delay(plant_);
  const std::optional<Siso> c0 = std::holds_alternative<Siso>(controller_)
                                     ? std::optional<Siso>(without_delay(std::get<Siso>(controller_)))
                                     : std::nullopt;
  auto c0_at = [&](cd s) { return c0 ? fracpp::evaluate(*c0, s) : std::get<FoPid>(controller_).evaluate(s); };
  // The numerator N0 of each response: L0 = C0 G0, C0 or G0 (C0 and G0 are evaluated once per node).
  enum class Numerator { loop, controller, plant };
  // Each response is e^{-tau s} N0(s) / ((1 + L(s)) s) with N0 delay-free. With a loop delay Ld,
  // 1 / (1 + L) = sum_{n < K} (-L0)^n e^{-n Ld s} + (-L0)^K e^{-K Ld s} / (1 + L): the first K terms
  // are delay-free transforms shifted exactly by n Ld, so the kinks of the response at t = n Ld,
  // which a Fourier-series inversion would smear, are placed exactly; the remainder is K orders
  // of L0's roll-off smoother there.
  // Adds sign x (the inverse transform of X(s) / s)(t - shift) for t > shift into f, its error
  // estimate into err (de Hoog on Re s > 0); at t == shift the initial value X(infinity).
  auto add_shifted = [&](const auto& X, double shift, double sign, Eigen::VectorXd* f, Eigen::VectorXd* err) {
    std::vector<double> shifted;
    std::vector<Eigen::Index> idx;
    for (Eigen::Index i = 0; i < t.size(); ++i) {
      if (t(i) > shift) {
        shifted.push_back(t(i) - shift);
        idx.push_back(i);
      } else if (t(i) == shift) {
        (*f)(i) += sign * X(cd(1e12, 0.0)).real();
      }
    }
    if (shifted.empty()) return;
    InverseLaplaceOptions opt;
    opt.nodes = nodes;
    opt.tol = tol;
    const Eigen::Map<const Eigen::VectorXd> ts(shifted.data(), static_cast<Eigen::Index>(shifted.size()));
    const InverseLaplaceResult res =
        invert_laplace([&](cd s) { return X(s) / s; }, ts, InverseLaplaceMethod::dehoog, {}, opt);
    for (std::size_t k = 0; k < idx.size(); ++k) {
      (*f)(idx[k]) += sign * res.f(static_cast<Eigen::Index>(k));
      (*err)(idx[k]) += res.error_estimate(static_cast<Eigen::Index>(k));
    }
  };
  const int pieces = delay_ > 0.0 ? 4 : 0;
  auto invert = [&](Numerator n0, double tau, double sign, Eigen::VectorXd* f,
                    Eigen::VectorXd* err) {
    f->setZero(t.size());
    err->setZero(t.size());
    for (int n = 0; n <= pieces; ++n) {
      const bool remainder = n == pieces;
      const double shift = tau + n * delay_;
      const double sgn = sign * (n % 2 ? -1.0 : 1.0);
      auto x0 = [&, n, remainder](cd s) {
        const cd c = c0_at(s), g = fracpp::evaluate(g0, s), lz = c * g;
        cd v = n0 == Numerator::loop ? lz : (n0 == Numerator::controller ? c : g);
        for (int k = 0; k < n; ++k) v *= lz;
        return remainder ? v / (1.0 + lz * std::exp(-delay_ * s)) : v;
      };
      add_shifted(x0, shift, sgn, f, err);
    }
  };
  // With a stable delay-free loop S0 = 1 / (1 + L0), T0 = L0 S0 and Y = T0 (1 - e^{-Ld s}), the
  // identity 1 - Y = S0 (1 + L) gives 1 / (1 + L) = S0 sum_{n < K} Y^n + Y^K / (1 + L): the pieces
  // N0 S0 T0^n / s are delay-free and bounded (T0(0) = 1, S0 removes the integral action that makes
  // the powers (-L0)^n / s above grow like t^n), each shifted exactly by the binomial expansion of
  // (1 - e^{-Ld s})^n, so the kinks at t = tau + j Ld are placed exactly; the remainder, K orders
  // of T0's roll-off smoother at every kink, is one Fourier series over the whole horizon
  // (invert_laplace_fourier), whose error does not grow with t as de Hoog's does (period 4 t, about
  // 4 t / Ld kinks per period).
  bool series = delay_ > 0.0 && std::holds_alternative<Fotf>(plant_) &&
                (!std::holds_alternative<Siso>(controller_) || std::holds_alternative<Fotf>(std::get<Siso>(controller_)));
  if (series) {
    const FeedbackLoop delay_free = c0 ? FeedbackLoop(g0, *c0) : FeedbackLoop(g0, controller_);
    const LoopStability st0 = delay_free.stability();
    series = st0.success && st0.stable;
  }
  std::string remainder_message;
  auto invert_series = [&](Numerator n0, double tau, double sign, Eigen::VectorXd* f, Eigen::VectorXd* err) {
    f->setZero(t.size());
    err->setZero(t.size());
    auto parts = [&](cd s, cd* num, cd* lz) {
      const cd c = c0_at(s), g = fracpp::evaluate(g0, s);
      *lz = c * g;
      *num = n0 == Numerator::loop ? *lz : (n0 == Numerator::controller ? c : g);
    };
    // The pieces gathered by shift: the terms with e^{-j Ld s} add up to
    // (-1)^j N0 S0 sum_{n = j}^{K-1} C(n, j) T0^n, one delay-free transform per shift.
    for (int j = 0; j < kSeriesPieces; ++j) {
      auto piece = [&, j](cd s) {
        cd num, lz;
        parts(s, &num, &lz);
        const cd s0 = 1.0 / (1.0 + lz), t0 = lz * s0;
        cd power = 1.0, sum = 0.0;
        double binom = 1.0;  // C(n, j)
        for (int n = 0; n < kSeriesPieces; ++n) {
          if (n > j) binom = binom * n / (n - j);
          if (n >= j) sum += binom * power;
          power *= t0;
        }
        return (j % 2 ? -1.0 : 1.0) * num * s0 * sum;
      };
      add_shifted(piece, tau + j * delay_, sign, f, err);
    }
    std::vector<double> shifted;
    std::vector<Eigen::Index> idx;
    for (Eigen::Index i = 0; i < t.size(); ++i) {
      if (t(i) > tau) {
        shifted.push_back(t(i) - tau);
        idx.push_back(i);
      }
    }
    if (shifted.empty()) return;
    auto remainder = [&](cd s) {
      cd num, lz;
      parts(s, &num, &lz);
      const cd e = std::exp(-delay_ * s), y = lz / (1.0 + lz) * (1.0 - e);
      cd v = num / ((1.0 + lz * e) * s);
      for (int k = 0; k < kSeriesPieces; ++k) v *= y;
      return v;
    };
    FourierInversionOptions fo;
    fo.tol = 0.25 * tol;
    const Eigen::Map<const Eigen::VectorXd> ts(shifted.data(), static_cast<Eigen::Index>(shifted.size()));
    const FourierInversion res = invert_laplace_fourier(remainder, ts, fo);
    for (std::size_t k = 0; k < idx.size(); ++k) {
      (*f)(idx[k]) += sign * res.f(static_cast<Eigen::Index>(k));
      (*err)(idx[k]) += res.error_estimate(static_cast<Eigen::Index>(k));
    }
    remainder_message += (remainder_message.empty() ? "" : "; ") + std::string("remainder ") + res.message;
  };
  const auto run = [&](Numerator n0, double tau, double sign, Eigen::VectorXd* f, Eigen::VectorXd* err) {
    if (series) {
      invert_series(n0, tau, sign, f, err);
    } else {
      invert(n0, tau, sign, f, err);
    }
  };
  if (signal == LoopSignal::reference) {
    run(Numerator::loop, delay_, 1.0, &r.output, &r.output_error);
    run(Numerator::controller, cdelay, 1.0, &r.control, &r.control_error);
  } else {
    run(Numerator::plant, gdelay, 1.0, &r.output, &r.output_error);
    run(Numerator::loop, delay_, -1.0, &r.control, &r.control_error);
  }
  auto judge = [&](const Eigen::VectorXd& f, const Eigen::VectorXd& e, const char* name, std::string* msg) {
    const bool finite = f.allFinite() && e.allFinite();
    const double emax = finite ? e.maxCoeff() : kInf, scale = finite ? std::max(1.0, f.cwiseAbs().maxCoeff()) : 1.0;
    *msg = std::string(name) + " error estimate " + detail::format_double(emax);
    return finite && emax <= tol * scale;
  };
  std::string my, mu;
  const bool oky = judge(r.output, r.output_error, "output", &my);
  const bool oku = judge(r.control, r.control_error, "control", &mu);
  r.success = oky && oku;
  const std::string method = series ? "delay-free closed-loop pieces by de Hoog, remainder by a Fourier series"
                                    : "de Hoog on Re s > 0";
  r.message = (r.success ? "converged (" + method + "): "
                         : "accuracy not assured (" + method + ", tol " + detail::format_double(tol) + "): ") +
              my + ", " + mu + (remainder_message.empty() ? "" : " (" + remainder_message + ")");
  return r;
}

StepMetrics step_metrics(const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& y,
                         const Eigen::Ref<const Eigen::VectorXd>& u, double final_value, double settling_threshold,
                         double rise_low, double rise_high) {
  require_nonempty(static_cast<std::size_t>(t.size()), "t");
  if (y.size() != t.size()) {
    throw std::invalid_argument("y must have one sample per time (" + std::to_string(t.size()) + "), got " +
                                std::to_string(y.size()));
  }
  if (u.size() != 0 && u.size() != t.size()) {
    throw std::invalid_argument("u must be empty or have one sample per time (" + std::to_string(t.size()) +
                                "), got " + std::to_string(u.size()));
  }
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    require_finite(t(i), "t");
    require_finite(y(i), "y");
    if (i > 0 && !(t(i) > t(i - 1))) throw std::invalid_argument("t must be strictly increasing");
  }
  require_finite(final_value, "final_value");
  require_in_range(settling_threshold, 0.0, 1.0, "settling_threshold");
  if (!(rise_low >= 0.0 && rise_low < rise_high && rise_high <= 1.0)) {
    throw std::invalid_argument("rise limits must satisfy 0 <= rise_low < rise_high <= 1, got " +
                                detail::format_double(rise_low) + ", " + detail::format_double(rise_high));
  }
  StepMetrics m;
  const Eigen::Index n = t.size();
  const double yinf = final_value, sgn = yinf > 0 ? 1.0 : (yinf < 0 ? -1.0 : 0.0);
  m.steady_state_value = yinf;
  Eigen::Index lo = -1, hi = -1;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (lo < 0 && sgn * (y(i) - rise_low * yinf) >= 0) lo = i;
    if (hi < 0 && sgn * (y(i) - rise_high * yinf) >= 0) hi = i;
  }
  m.rise_time = (lo >= 0 && hi >= 0) ? t(hi) - t(lo) : kNaN;
  Eigen::Index last_out = -1;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(std::abs(y(i) / yinf - 1.0) < settling_threshold)) last_out = i;
  }
  m.settling_time = last_out + 1 < n ? t(last_out + 1) : kNaN;
  const Eigen::Index ku = hi >= 0 ? hi : n;
  if (ku < n) {
    m.settling_min = std::min(y.tail(n - ku).minCoeff(), yinf);
    m.settling_max = std::max(y.tail(n - ku).maxCoeff(), yinf);
  } else {
    m.settling_min = m.settling_max = kNaN;
  }
  const double dy = std::abs((sgn * y).maxCoeff()) - std::abs(yinf);
  m.overshoot = (dy > 0 && yinf != 0.0) ? std::abs(100.0 * dy / yinf) : 0.0;
  Eigen::Index kus;
  (sgn * y).minCoeff(&kus);
  m.undershoot = sgn * y(kus) < 0 ? -100.0 * y(kus) / yinf : 0.0;
  Eigen::Index kp;
  m.peak = y.cwiseAbs().maxCoeff(&kp);
  m.peak_time = t(kp);
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const double h = t(i + 1) - t(i);
    const double e0 = yinf - y(i), e1 = yinf - y(i + 1);
    m.iae += 0.5 * h * (std::abs(e0) + std::abs(e1));
    m.ise += 0.5 * h * (e0 * e0 + e1 * e1);
    m.itae += 0.5 * h * (t(i) * std::abs(e0) + t(i + 1) * std::abs(e1));
    m.itse += 0.5 * h * (t(i) * e0 * e0 + t(i + 1) * e1 * e1);
  }
  m.peak_control = u.size() ? u.cwiseAbs().maxCoeff() : 0.0;
  return m;
}

namespace {

double element_order(const Siso& g) { return is_zero(g) ? kInf : siso_relative_order(g); }

// |g(s)| without the delays (each FotfSum term's own), an upper bound of |g| in Re s >= 0.
double delay_free_abs(const Siso& g, cd s) {
  return std::visit(Overloaded{[&](const Fotf& f) {
                                 return f.is_zero() ? 0.0 : std::abs(f.without_delay().evaluate(s));
                               },
                               [&](const FotfSum& f) {
                                 double v = 0.0;
                                 for (const Fotf& t : f.terms()) v += std::abs(t.without_delay().evaluate(s));
                                 return v;
                               }},
                    g);
}

}  // namespace

MimoFeedbackLoop::MimoFeedbackLoop(mimo::TfMatrix plant, std::vector<FeedbackLoop::Controller> controllers,
                                   std::optional<mimo::TfMatrix> decoupler)
    : plant_(std::move(plant)), controllers_(std::move(controllers)), decoupler_(std::move(decoupler)) {
  n_ = plant_.noutputs();
  if (plant_.ninputs() != n_) {
    throw std::invalid_argument("plant must be square, got " + std::to_string(plant_.noutputs()) + " x " +
                                std::to_string(plant_.ninputs()));
  }
  if (static_cast<Eigen::Index>(controllers_.size()) != n_) {
    throw std::invalid_argument("controllers must have one entry per loop (" + std::to_string(n_) + "), got " +
                                std::to_string(controllers_.size()));
  }
  if (decoupler_ && (decoupler_->noutputs() != n_ || decoupler_->ninputs() != n_)) {
    throw std::invalid_argument("decoupler must be " + std::to_string(n_) + " x " + std::to_string(n_) + ", got " +
                                std::to_string(decoupler_->noutputs()) + " x " + std::to_string(decoupler_->ninputs()));
  }
  for (std::size_t k = 0; k < controllers_.size(); ++k) {
    const bool zero = std::visit(Overloaded{[](const FoPid& c) { return c.kp == 0.0 && c.ki == 0.0 && c.kd == 0.0; },
                                            [](const Siso& g) { return is_zero(g); }},
                                 controllers_[k]);
    if (zero) throw std::invalid_argument("controllers[" + std::to_string(k) + "] must not be zero");
  }
}

Eigen::MatrixXcd MimoFeedbackLoop::loop_parts(cd s, Eigen::MatrixXcd* dk) const {
  Eigen::MatrixXcd d = decoupler_ ? decoupler_->evaluate(s) : Eigen::MatrixXcd::Identity(n_, n_);
  for (Eigen::Index k = 0; k < n_; ++k) d.col(k) *= controller_value(controllers_[static_cast<std::size_t>(k)], s);
  *dk = d;
  return plant_.evaluate(s) * d;
}

Eigen::MatrixXcd MimoFeedbackLoop::evaluate(LoopTransfer which, cd s) const {
  Eigen::MatrixXcd dk;
  const Eigen::MatrixXcd l = loop_parts(s, &dk);
  if (which == LoopTransfer::L) return l;
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(Eigen::MatrixXcd::Identity(n_, n_) + l);
  switch (which) {
    case LoopTransfer::S: return lu.inverse();
    case LoopTransfer::T: return lu.solve(l);
    case LoopTransfer::CS: return dk * lu.inverse();
    case LoopTransfer::GS: return lu.solve(plant_.evaluate(s));
    case LoopTransfer::L: break;
  }
  return l;
}

double MimoFeedbackLoop::min_relative_order() const {
  // Order of L_ik = sum_j P_ij D_jk C_k, bounded below by its terms' orders.
  double r = kInf;
  for (Eigen::Index i = 0; i < n_; ++i) {
    for (Eigen::Index k = 0; k < n_; ++k) {
      const double ck = controller_relative_order(controllers_[static_cast<std::size_t>(k)]);
      for (Eigen::Index j = 0; j < n_; ++j) {
        const double dj = decoupler_ ? element_order((*decoupler_)(j, k)) : (j == k ? 0.0 : kInf);
        r = std::min(r, element_order(plant_(i, j)) + dj + ck);
      }
    }
  }
  return r;
}

MimoStability MimoFeedbackLoop::stability() const {
  const double order = min_relative_order();
  if (order < 0.0) {
    throw std::domain_error("stability needs every element of L = P D K proper, got relative order " +
                            detail::format_double(order) + ": filter the derivative action (Tf > 0)");
  }
  MimoStability r;
  bool delayed = false;
  std::vector<Fotf> dens;
  for (Eigen::Index i = 0; i < n_; ++i) {
    for (Eigen::Index j = 0; j < n_; ++j) {
      delayed = delayed || fracpp::delay(plant_(i, j)) > 0.0 || std::holds_alternative<FotfSum>(plant_(i, j));
      if (!is_zero(plant_(i, j))) collect_denominators(plant_(i, j), &dens);
      if (decoupler_ && !is_zero((*decoupler_)(i, j))) {
        delayed = delayed || fracpp::delay((*decoupler_)(i, j)) > 0.0;
        collect_denominators((*decoupler_)(i, j), &dens);
      }
    }
  }
  if (order <= 1e-12 && delayed) {
    r.message = "neutral-type loop: an element of L = P D K does not vanish at high frequency and the loop has "
                "delays, so the Nyquist count cannot be decided; add roll-off";
    return r;
  }
  for (const auto& c : controllers_) controller_denominators(c, &dens);
  bool searched = false;
  const int rhp = rhp_poles(dens, &searched, &r.message);
  if (rhp < 0) return r;
  if (rhp > 0) {
    r.message = "an element of P, D or K has a pole in Re s > 0: the open-loop count P of a transfer-function "
                "matrix needs its McMillan form (not supported); decide such loops element by element";
    return r;
  }
  auto bound = [&](cd s) {
    double total = 0.0;
    for (Eigen::Index i = 0; i < n_; ++i) {
      for (Eigen::Index k = 0; k < n_; ++k) {
        const double ck = std::abs(controller_value(controllers_[static_cast<std::size_t>(k)], s));
        for (Eigen::Index j = 0; j < n_; ++j) {
          const double dj = decoupler_ ? delay_free_abs((*decoupler_)(j, k), s) : (j == k ? 1.0 : 0.0);
          total += delay_free_abs(plant_(i, j), s) * dj * ck;
        }
      }
    }
    return total;
  };
  auto det = [&](cd s) {
    Eigen::MatrixXcd dk;
    const Eigen::MatrixXcd l = loop_parts(s, &dk);
    return (Eigen::MatrixXcd::Identity(n_, n_) + l).determinant();
  };
  count_on_contour(det, bound, 0, "det(I + L)", searched, &r);
  return r;
}

MimoLoopResponse MimoFeedbackLoop::step_response(const Eigen::Ref<const Eigen::VectorXd>& t, LoopSignal signal,
                                                 int nodes, double tol) const {
  validate_step_arguments(t, nodes, tol);
  MimoLoopResponse r;
  r.signal = signal;
  r.time = t;
  if (!stable_for_step(stability(), &r.message)) return r;
  const Eigen::Index n = n_, m = t.size();
  r.outputs.setZero(n * n, m);
  r.inputs.setZero(n * n, m);
  r.output_error.setZero(n * n, m);
  r.input_error.setZero(n * n, m);
  // Every element is inverted at the same nodes in the same order (they depend only on t), so the
  // output and input matrices (T and D K S, or S P and -D K S P) are computed once, on the first
  // element's pass, and replayed.
  std::vector<cd> nodes_seen;
  std::vector<Eigen::MatrixXcd> tvals, uvals;
  std::size_t cursor = 0;
  auto matrices = [&](cd s) -> std::size_t {
    if (cursor < nodes_seen.size() && nodes_seen[cursor] == s) return cursor++;
    Eigen::MatrixXcd dk;
    const Eigen::MatrixXcd l = loop_parts(s, &dk);
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(Eigen::MatrixXcd::Identity(n, n) + l);
    nodes_seen.push_back(s);
    if (signal == LoopSignal::reference) {
      tvals.push_back(lu.solve(l));
      uvals.push_back(dk * lu.inverse());
    } else {
      tvals.push_back(lu.solve(plant_.evaluate(s)));
      uvals.push_back(-dk * tvals.back());
    }
    cursor = nodes_seen.size();
    return nodes_seen.size() - 1;
  };
  InverseLaplaceOptions opt;
  opt.nodes = nodes;
  opt.abscissa = 0.0;
  opt.tol = tol;
  std::vector<double> positive;
  std::vector<Eigen::Index> idx;
  for (Eigen::Index k = 0; k < m; ++k) {
    if (t(k) > 0.0) {
      positive.push_back(t(k));
      idx.push_back(k);
    }
  }
  const Eigen::Map<const Eigen::VectorXd> tp(positive.data(), static_cast<Eigen::Index>(positive.size()));
  double ymax = 1.0, umax = 1.0, yerr = 0.0, uerr = 0.0;
  bool finite = true;
  for (int which = 0; which < 2; ++which) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        if (positive.empty()) continue;
        cursor = 0;
        double elem_max = 0.0, all_max = 0.0;
        auto f = [&](cd s) {
          const std::size_t k = matrices(s);
          const Eigen::MatrixXcd& mat = which == 0 ? tvals[k] : uvals[k];
          elem_max = std::max(elem_max, std::abs(mat(i, j)));
          all_max = std::max(all_max, mat.cwiseAbs().maxCoeff());
          return mat(i, j) / s;
        };
        const InverseLaplaceResult res = invert_laplace(f, tp, InverseLaplaceMethod::dehoog, {}, opt);
        // An element that vanishes (exactly, or to rounding: a decoupled interaction) is zero; the
        // quotient-difference table of such a series is 0/0.
        if (elem_max <= 1e-12 * all_max) continue;
        Eigen::MatrixXd& sig = which == 0 ? r.outputs : r.inputs;
        Eigen::MatrixXd& err = which == 0 ? r.output_error : r.input_error;
        for (std::size_t k = 0; k < idx.size(); ++k) {
          sig(i * n + j, idx[k]) = res.f(static_cast<Eigen::Index>(k));
          err(i * n + j, idx[k]) = res.error_estimate(static_cast<Eigen::Index>(k));
        }
        finite = finite && res.f.allFinite() && res.error_estimate.allFinite();
      }
    }
  }
  // t = 0: the limit from the right, the matrices at a large real s.
  for (Eigen::Index k = 0; k < m; ++k) {
    if (t(k) != 0.0) continue;
    cursor = nodes_seen.size();
    const std::size_t q = matrices(cd(1e12, 0.0));
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        r.outputs(i * n + j, k) = tvals[q](i, j).real();
        r.inputs(i * n + j, k) = uvals[q](i, j).real();
      }
    }
  }
  if (finite) {
    ymax = std::max(1.0, r.outputs.cwiseAbs().maxCoeff());
    umax = std::max(1.0, r.inputs.cwiseAbs().maxCoeff());
    yerr = r.output_error.maxCoeff();
    uerr = r.input_error.maxCoeff();
  }
  r.success = finite && yerr <= tol * ymax && uerr <= tol * umax;
  r.message = std::string(r.success ? "converged" : "accuracy not assured") + " (de Hoog on Re s > 0)" +
              ": output error estimate " + detail::format_double(yerr) + ", input error estimate " +
              detail::format_double(uerr);
  return r;
}

}  // namespace fracpp::control
