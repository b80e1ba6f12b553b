#include "fracpp/lti/roots.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "fracpp/approx/polynomial.hpp"
#include "fracpp/common/validate.hpp"

namespace fracpp {

namespace {
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// Continued-fraction convergents of x >= 0; the first p/q with |x - p/q| <= tol and q <= max_q.
bool rational(double x, int max_q, double tol, long* p_out, long* q_out) {
  long p0 = 0, q0 = 1, p1 = 1, q1 = 0;
  double r = x;
  for (int it = 0; it < 64; ++it) {
    const double a = std::floor(r);
    if (a > 1e12) break;
    const long ai = static_cast<long>(a);
    const long p2 = ai * p1 + p0, q2 = ai * q1 + q0;
    if (q2 > max_q) break;
    if (std::abs(x - static_cast<double>(p2) / static_cast<double>(q2)) <= tol) {
      *p_out = p2;
      *q_out = q2;
      return true;
    }
    p0 = p1; q0 = q1; p1 = p2; q1 = q2;
    const double frac = r - a;
    if (frac <= 0) break;
    r = 1.0 / frac;
  }
  return false;
}

// The non-zero terms of D, validated.
struct Terms {
  Eigen::VectorXd a, alpha;
  double scale(cd s) const {
    const double r = std::abs(s);
    double m = 0.0;
    for (Eigen::Index j = 0; j < a.size(); ++j) m += std::abs(a(j)) * (alpha(j) == 0.0 ? 1.0 : std::pow(r, alpha(j)));
    return m;
  }
  // D(s) and D'(s) on the principal branch.
  void eval(cd s, cd* d, cd* dp) const {
    const cd ls = std::log(s);
    cd v = 0.0, dv = 0.0;
    for (Eigen::Index j = 0; j < a.size(); ++j) {
      if (alpha(j) == 0.0) {
        v += a(j);
        continue;
      }
      const cd p = std::exp((alpha(j) - 1.0) * ls);
      v += a(j) * p * s;
      dv += a(j) * alpha(j) * p;
    }
    *d = v;
    *dp = dv;
  }
  double residual(cd s) const {
    if (s == cd(0.0, 0.0)) return 0.0;
    cd d, dp;
    eval(s, &d, &dp);
    const double m = scale(s);
    return m > 0.0 ? std::abs(d) / m : std::abs(d);
  }
};

Terms validated(const Eigen::Ref<const Eigen::VectorXd>& c, const Eigen::Ref<const Eigen::VectorXd>& e) {
  if (c.size() != e.size())
    throw std::invalid_argument("coefficients and exponents must have the same length, got " +
                                std::to_string(c.size()) + " and " + std::to_string(e.size()));
  require_nonempty(static_cast<std::size_t>(c.size()), "coefficients");
  std::vector<double> av, xv;
  for (Eigen::Index j = 0; j < c.size(); ++j) {
    require_finite(c(j), "coefficients");
    require_finite(e(j), "exponents");
    if (e(j) < 0.0) throw std::invalid_argument("exponents must be >= 0, got " + detail::format_double(e(j)));
    if (c(j) != 0.0) av.push_back(c(j)), xv.push_back(e(j));
  }
  if (av.empty()) throw std::invalid_argument("coefficients must not be all zero");
  Terms t;
  t.a = Eigen::Map<Eigen::VectorXd>(av.data(), static_cast<Eigen::Index>(av.size()));
  t.alpha = Eigen::Map<Eigen::VectorXd>(xv.data(), static_cast<Eigen::Index>(xv.size()));
  return t;
}

// Newton's method on D from s (at most 40 steps, until the step is below 1e-15 |s|); false if it
// hits s = 0, a zero derivative or a non-finite iterate.
bool newton(const Terms& D, cd* s) {
  cd x = *s;
  for (int it = 0; it < 40; ++it) {
    cd d, dp;
    D.eval(x, &d, &dp);
    if (dp == cd(0.0, 0.0) || !std::isfinite(std::abs(x))) return false;
    const cd step = d / dp;
    x -= step;
    if (x == cd(0.0, 0.0) || !std::isfinite(std::abs(x))) return false;
    if (std::abs(step) <= 1e-15 * std::abs(x)) break;
  }
  *s = x;
  return true;
}

// The sheet convention in the w plane of order 1/lambda (lambda may be any positive real here):
// -1 off the sheet, 0 on it, 1 on the branch cut (arg w = pi/lambda within the tolerance).
int classify(double arg_w, double lim) {
  const double tol = kSheetAngleTolerance * lim;
  if (std::abs(arg_w - lim) <= tol) return 1;
  if (std::abs(arg_w + lim) <= tol) return -1;
  return (arg_w > -lim && arg_w < lim) ? 0 : -1;
}

// w^lambda with an exact integer power (the product is conjugate-symmetric and exact for w real).
cd ipow(cd w, int lambda) {
  cd r = 1.0;
  for (int i = 0; i < lambda; ++i) r *= w;
  return r;
}

FirstSheetRoots companion_roots(const Terms& D, int lambda, const RootOptions&) {
  FirstSheetRoots r;
  r.method = RootMethod::companion;
  r.lambda = lambda;
  int degree = 0;
  Eigen::VectorXi k(D.alpha.size());
  for (Eigen::Index j = 0; j < D.alpha.size(); ++j) {
    k(j) = static_cast<int>(std::lround(D.alpha(j) * lambda));
    degree = std::max(degree, k(j));
  }
  std::vector<long double> c(static_cast<std::size_t>(degree) + 1, 0.0L);
  for (Eigen::Index j = 0; j < D.a.size(); ++j) c[static_cast<std::size_t>(k(j))] += D.a(j);
  if (degree == 0) {
    r.message = "constant: no roots";
    return r;
  }
  r.w = polynomial_roots(c);
  const Eigen::Index n = r.w.size();
  r.s.resize(n);
  r.error.resize(n);
  r.on_sheet.assign(static_cast<std::size_t>(n), false);
  r.on_cut.assign(static_cast<std::size_t>(n), false);
  const double lim = kPi / lambda;
  int n_on = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const cd w = r.w(i);
    const std::size_t ui = static_cast<std::size_t>(i);
    if (w == cd(0.0, 0.0)) {
      r.s(i) = 0.0;
      r.error(i) = 0.0;
      r.on_sheet[ui] = true;
      ++n_on;
      continue;
    }
    const int where = classify(std::arg(w), lim);
    if (where < 0) {
      r.s(i) = ipow(w, lambda);
      const std::complex<long double> wl(w.real(), w.imag());
      std::complex<long double> acc = 0.0L, wp = 1.0L;
      long double pm = 0.0L;
      for (std::size_t q = 0; q < c.size(); ++q) {
        acc += c[q] * wp;
        pm += std::abs(c[q]) * std::abs(wp);
        wp *= wl;
      }
      r.error(i) = static_cast<double>(std::abs(acc) / pm);
      continue;
    }
    r.on_sheet[ui] = true;
    ++n_on;
    if (where == 1) {
      // On the cut: s real negative exactly; no polish (the principal branch jumps across it).
      r.on_cut[ui] = true;
      r.s(i) = cd(-std::pow(std::abs(w), static_cast<double>(lambda)), 0.0);
      r.error(i) = D.residual(r.s(i));
      continue;
    }
    const cd s0 = ipow(w, lambda);
    const double e0 = D.residual(s0);
    cd s1 = s0;
    // Keep the polished root only if it improved and stayed off the cut on the same side.
    if (newton(D, &s1) && std::abs(std::arg(s1)) < kPi && (s1.imag() >= 0) == (s0.imag() >= 0) &&
        D.residual(s1) <= e0) {
      r.s(i) = s1;
      r.error(i) = D.residual(s1);
    } else {
      r.s(i) = s0;
      r.error(i) = e0;
    }
  }
  for (Eigen::Index i = 0; i < n; ++i)
    if (r.on_sheet[static_cast<std::size_t>(i)]) r.max_error = std::max(r.max_error, r.error(i));
  r.message = "companion matrix: lambda = " + std::to_string(lambda) + ", " + std::to_string(n) +
              " roots in w = s^(1/lambda), " + std::to_string(n_on) + " on the first sheet";
  return r;
}

// Roots in w of the rounding sum a_j w^{round(alpha_j q)}, mapped to s = w^q, for
// |arg w| < 1.5 pi / q (seeds for Newton on the exact D).
std::vector<cd> seeds(const Terms& D, int q) {
  int deg = 0;
  for (Eigen::Index j = 0; j < D.a.size(); ++j) deg = std::max(deg, static_cast<int>(std::lround(D.alpha(j) * q)));
  std::vector<long double> c(static_cast<std::size_t>(deg) + 1, 0.0L);
  for (Eigen::Index j = 0; j < D.a.size(); ++j) c[static_cast<std::size_t>(std::lround(D.alpha(j) * q))] += D.a(j);
  std::vector<cd> out;
  while (!c.empty() && c.back() == 0.0L) c.pop_back();
  if (c.size() < 2) return out;
  const Eigen::VectorXcd w = polynomial_roots(c);
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    const double r = std::abs(w(i)), ph = std::arg(w(i));
    if (r == 0.0 || std::abs(ph) >= 1.5 * kPi / q) continue;
    out.push_back(std::polar(std::pow(r, static_cast<double>(q)), ph * q));
  }
  return out;
}

FirstSheetRoots search_roots(const Terms& D, const std::string& why) {
  FirstSheetRoots r;
  r.method = RootMethod::search;
  r.lambda = 0;
  const double amax = D.alpha.maxCoeff();
  std::vector<cd> found;
  std::vector<double> err;
  std::vector<bool> cut;
  const bool zero_root = D.alpha.minCoeff() > 0.0;  // no constant term: D(0) = 0
  if (zero_root) {
    found.push_back(0.0);
    err.push_back(0.0);
    cut.push_back(false);
  }
  for (int q : {10, 16, 20}) {
    if (amax * q > 400.0) break;
    for (cd s : seeds(D, q)) {
      if (!newton(D, &s)) continue;
      const double a = std::arg(s);
      const bool on_cut = std::abs(a) >= kPi * (1.0 - kSheetAngleTolerance);
      if (on_cut) s = cd(s.real(), 0.0);
      const double e = D.residual(s);
      if (!(e <= kRootResidualTolerance)) continue;
      bool dup = false;
      for (cd o : found) dup = dup || std::abs(o - s) <= 1e-8 * (1.0 + std::abs(s));
      if (dup) continue;
      found.push_back(s);
      err.push_back(e);
      cut.push_back(on_cut);
    }
  }
  const Eigen::Index n = static_cast<Eigen::Index>(found.size());
  r.s.resize(n);
  r.error.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    r.s(i) = found[static_cast<std::size_t>(i)];
    r.error(i) = err[static_cast<std::size_t>(i)];
    r.max_error = std::max(r.max_error, r.error(i));
  }
  r.on_sheet.assign(static_cast<std::size_t>(n), true);
  r.on_cut = cut;
  r.message = "search (" + why + "): " + std::to_string(n) +
              " first-sheet roots from Newton's method seeded by the roundings lambda = 10, 16, 20";
  if (amax * 10 > 400.0) r.message += " (none seeded: the highest exponent exceeds 40)";
  return r;
}

}  // namespace

Eigen::VectorXcd FirstSheetRoots::first_sheet() const {
  std::vector<cd> v;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (on_sheet[static_cast<std::size_t>(i)]) v.push_back(s(i));
  Eigen::VectorXcd out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) out(static_cast<Eigen::Index>(i)) = v[i];
  return out;
}

int commensurate_lambda(const Eigen::Ref<const Eigen::VectorXd>& exponents, int max_denominator, double tolerance) {
  if (max_denominator < 1)
    throw std::invalid_argument("max_denominator must be >= 1, got " + std::to_string(max_denominator));
  if (!(tolerance >= 0.0)) throw std::invalid_argument("tolerance must be >= 0, got " + detail::format_double(tolerance));
  long lambda = 1;
  for (Eigen::Index i = 0; i < exponents.size(); ++i) {
    long p = 0, q = 1;
    if (!rational(exponents(i), max_denominator, tolerance, &p, &q)) return 0;
    lambda = std::lcm(lambda, q);
    if (lambda > max_denominator) return 0;
  }
  return static_cast<int>(lambda);
}

FirstSheetRoots first_sheet_roots(const Eigen::Ref<const Eigen::VectorXd>& coefficients,
                                  const Eigen::Ref<const Eigen::VectorXd>& exponents, const RootOptions& options) {
  if (options.max_degree < 0)
    throw std::invalid_argument("max_degree must be >= 0, got " + std::to_string(options.max_degree));
  const Terms D = validated(coefficients, exponents);
  if (options.lambda < 0) throw std::invalid_argument("lambda must be >= 0, got " + std::to_string(options.lambda));
  int lambda = options.lambda;
  if (lambda > 0) {
    for (Eigen::Index j = 0; j < D.alpha.size(); ++j)
      if (std::abs(D.alpha(j) * lambda - std::round(D.alpha(j) * lambda)) > options.tolerance * lambda)
        throw std::invalid_argument("exponents must be multiples of 1/lambda = 1/" + std::to_string(lambda) +
                                    ", got " + detail::format_double(D.alpha(j)));
  } else {
    lambda = commensurate_lambda(D.alpha, options.max_denominator, options.tolerance);
  }
  if (lambda == 0) return search_roots(D, "orders not commensurate with lambda <= " + std::to_string(options.max_denominator));
  const double degree = std::round(D.alpha.maxCoeff() * lambda);
  if (degree > options.max_degree)
    return search_roots(D, "lambda = " + std::to_string(lambda) + ", fractional degree " +
                               std::to_string(static_cast<long>(degree)) + " > max_degree " +
                               std::to_string(options.max_degree));
  return companion_roots(D, lambda, options);
}

bool on_first_sheet(cd w, int lambda) {
  if (lambda < 1) throw std::invalid_argument("lambda must be >= 1, got " + std::to_string(lambda));
  return w == cd(0.0, 0.0) || classify(std::arg(w), kPi / lambda) >= 0;
}

std::vector<cd> sheet_preimages(cd sigma, double order) {
  require_positive(order, "order");
  if (!std::isfinite(sigma.real()) || !std::isfinite(sigma.imag()))
    throw std::invalid_argument("sigma must be finite");
  std::vector<cd> out;
  if (sigma == cd(0.0, 0.0)) {
    out.push_back(0.0);
    return out;
  }
  // arg s = (arg sigma + 2 pi k) / order in (-pi, pi]: w = s^(1/lambda) with lambda = 1/order
  // has arg w = arg sigma + 2 pi k in (-order pi, order pi], the same classification.
  const double r = std::pow(std::abs(sigma), 1.0 / order), lim = order * kPi, a0 = std::arg(sigma);
  const long kmax = static_cast<long>(std::ceil((lim - a0) / (2 * kPi))) + 1;
  const long kmin = static_cast<long>(std::floor((-lim - a0) / (2 * kPi))) - 1;
  for (long k = kmin; k <= kmax; ++k) {
    const double a = a0 + 2 * kPi * static_cast<double>(k);
    const int where = classify(a, lim);
    if (where < 0) continue;
    out.push_back(where == 1 ? cd(-r, 0.0) : std::polar(r, a / order));
  }
  return out;
}

}  // namespace fracpp
