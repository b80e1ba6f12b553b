#include "fracpp/lti/laplace.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "fracpp/common/interrupt.hpp"
#include "fracpp/common/validate.hpp"
#include "fracpp/lti/roots.hpp"

namespace fracpp {
namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
// Weideman & Trefethen 2007, hyperbola with fixed t (their table for Lambda = 1).
constexpr double kHypAlpha = 1.1721, kHypH = 1.0818, kHypMu = 4.4921;

void check_times(const Eigen::Ref<const Eigen::VectorXd>& t, bool allow_zero) {
  require_nonempty(static_cast<std::size_t>(t.size()), "t");
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t(i))) {
      throw std::invalid_argument("t must be finite, element " + std::to_string(i) + " is " +
                                  detail::format_double(t(i)));
    }
    if (allow_zero ? t(i) < 0.0 : !(t(i) > 0.0)) {
      throw std::invalid_argument(std::string("t must be ") + (allow_zero ? ">= 0" : "> 0") +
                                  ", element " + std::to_string(i) + " is " +
                                  detail::format_double(t(i)));
    }
  }
}

// Poles with Im p >= 0 (conjugates implied) and the principal parts of their Laurent series,
// c[p][j] the coefficient of (s - p)^-(j+1); the inverse of c / (s - p)^(j+1) is c t^j / j! e^{pt}.
struct PoleSet {
  std::vector<cd> p;
  std::vector<std::vector<cd>> c;
  void add(cd pole, std::vector<cd> coefficients) {
    p.push_back(pole);
    c.push_back(std::move(coefficients));
  }
  cd principal(cd z) const {
    cd sum = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const cd u = 1.0 / (z - p[i]), v = 1.0 / (z - std::conj(p[i]));
      cd uk = u, vk = v;
      for (const cd& ck : c[i]) {
        sum += ck * uk;
        if (p[i].imag() > 0.0) sum += std::conj(ck) * vk;
        uk *= u, vk *= v;
      }
    }
    return sum;
  }
  double exact(double t) const {
    double sum = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      cd poly = 0.0;
      double tk = 1.0;
      for (std::size_t j = 0; j < c[i].size(); ++j) {
        poly += c[i][j] * tk;
        tk *= t / static_cast<double>(j + 1);
      }
      const double v = (poly * std::exp(p[i] * t)).real();
      sum += p[i].imag() > 0.0 ? 2.0 * v : v;
    }
    return sum;
  }
};

// Radius of the circle used for Laurent coefficients at poles[j]: a third of the distance to the
// nearest other pole (conjugates included), to the origin (a branch point), and half the distance
// to the negative real axis (the cut) for poles in the left half plane.
// `local`: also at most 1e-2 |p| + 1e-3 (simple poles of an unknown callable, whose other
// singularities are not known).
double laurent_radius(const std::vector<cd>& poles, std::size_t j, bool local) {
  const cd p = poles[j];
  double dist = std::abs(p) / 3.0;
  if (local) dist = std::min(dist, 1e-2 * std::abs(p) + 1e-3);
  for (std::size_t l = 0; l < poles.size(); ++l) {
    if (l != j) dist = std::min(dist, std::abs(poles[l] - p) / 3.0);
    if (poles[l].imag() != 0.0) dist = std::min(dist, std::abs(std::conj(poles[l]) - p) / 3.0);
  }
  if (p.real() < 0.0 && p.imag() != 0.0) dist = std::min(dist, p.imag() / 2.0);
  return dist;
}

// Laurent coefficients c_{-1..-m} = (1 / 2 pi i) int F (s - p)^(j-1) ds on the circle |s - p| = rho,
// by the 64-point trapezoidal rule (geometrically convergent); trailing coefficients that are
// negligible on the circle (|c_j| rho^-j below 1e-10 of the largest) are dropped.
template <class Fn>
std::vector<cd> laurent_coefficients(const Fn& F, cd p, double rho, int m) {
  constexpr int K = 64;
  constexpr double kTwoPi = 6.28318530717958647692;
  std::vector<cd> c(static_cast<std::size_t>(m), cd(0.0));
  for (int k = 0; k < K; ++k) {
    const cd e = std::polar(rho, kTwoPi * k / K);
    const cd fv = F(p + e);
    cd ej = e;
    for (int j = 0; j < m; ++j, ej *= e) c[static_cast<std::size_t>(j)] += fv * ej;
  }
  double biggest = 0.0;
  for (int j = 0; j < m; ++j) {
    c[static_cast<std::size_t>(j)] /= static_cast<double>(K);
    biggest = std::max(biggest, std::abs(c[static_cast<std::size_t>(j)]) * std::pow(rho, -(j + 1)));
  }
  while (c.size() > 1 && std::abs(c.back()) * std::pow(rho, -static_cast<double>(c.size())) <= 1e-10 * biggest) {
    c.pop_back();
  }
  return c;
}

std::vector<cd> upper_half(const std::vector<cd>& poles) {
  std::vector<cd> out;
  for (cd p : poles) {
    if (!std::isfinite(p.real()) || !std::isfinite(p.imag())) {
      throw std::invalid_argument("poles must be finite");
    }
    cd q = p.imag() < 0.0 ? std::conj(p) : p;
    if (std::abs(q.imag()) <= 1e-14 * std::abs(q)) q = cd(q.real(), 0.0);
    bool dup = false;
    for (cd o : out) dup = dup || std::abs(o - q) <= 1e-10 * (1.0 + std::abs(q));
    if (!dup) out.push_back(q);
  }
  return out;
}

// f(t) by the trapezoidal rule on the hyperbola, using F(conj s) = conj F(s): the terms at -u
// are the negated conjugates of those at u, so f = (h / pi) Im(sum' e^{zt} F(z) z') over u >= 0.
template <class Fn>
double talbot_one(const Fn& F, const PoleSet& poles, double t, int n, double mu_scale) {
  const double h = kHypH / n, mu = kHypMu * n / t * mu_scale;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const cd iu_a(-kHypAlpha, k * h);
    const cd z = mu * (1.0 + std::sin(iu_a));
    const cd dz = cd(0.0, mu) * std::cos(iu_a);
    cd fz = F(z);
    if (!poles.p.empty()) fz -= poles.principal(z);
    const double term = (std::exp(z * t) * dz * fz).imag();
    sum += k == 0 ? 0.5 * term : term;
  }
  return h / kPi * sum + poles.exact(t);
}

// de Hoog, Knight & Stokes 1982: the series a_0/2 + sum a_k z^k, a_k = F(gamma + i k pi / T),
// z = e^{i pi t / T}, turned into a continued fraction by the quotient-difference algorithm
// (their eqs. (14)-(16)) and evaluated with the remainder estimate (their eq. (20)).
template <class Fn>
double dehoog_one(const Fn& F, double t, int m, double abscissa, double period_factor) {
  const double T = period_factor * t;
  const double gamma = abscissa - std::log(1e-12) / (2.0 * T);
  const int n = 2 * m;
  std::vector<cd> a(n + 1);
  for (int k = 0; k <= n; ++k) a[k] = F(cd(gamma, k * kPi / T));
  a[0] *= 0.5;
  // qd table, column by column: q holds q_r^(i), e holds e_r^(i).
  std::vector<cd> d(n + 1), q(n), e(n + 1, cd(0.0));
  d[0] = a[0];
  for (int i = 0; i < n; ++i) q[i] = a[i + 1] / a[i];
  d[1] = -q[0];
  for (int r = 1; r <= m; ++r) {
    std::vector<cd> e_new(n - 2 * r + 1);
    for (int i = 0; i <= n - 2 * r; ++i) e_new[i] = q[i + 1] - q[i] + e[i + 1];
    d[2 * r] = -e_new[0];
    if (r < m) {
      std::vector<cd> q_new(n - 2 * r);
      for (int i = 0; i < n - 2 * r; ++i) q_new[i] = q[i + 1] * e_new[i + 1] / e_new[i];
      d[2 * r + 1] = -q_new[0];
      q = std::move(q_new);
    }
    e = std::move(e_new);
  }
  const cd z = std::exp(cd(0.0, kPi * t / T));
  cd A_prev = 0.0, B_prev = 1.0, A = d[0], B = 1.0;
  for (int k = 1; k < n; ++k) {
    const cd A_next = A + d[k] * z * A_prev, B_next = B + d[k] * z * B_prev;
    A_prev = A, B_prev = B, A = A_next, B = B_next;
  }
  const cd hm = 0.5 * (1.0 + (d[n - 1] - d[n]) * z);
  const cd rem = -hm * (1.0 - std::sqrt(1.0 + d[n] * z / (hm * hm)));
  A = A + rem * A_prev;
  B = B + rem * B_prev;
  return std::exp(gamma * t) / T * (A / B).real();
}

template <class Fn>
InverseLaplaceResult run(const Fn& F, const Eigen::Ref<const Eigen::VectorXd>& t,
                         InverseLaplaceMethod method, const PoleSet& poles,
                         const InverseLaplaceOptions& opt, double initial_value) {
  InverseLaplaceResult res;
  res.method = method;
  res.t = t;
  res.f.resize(t.size());
  res.error_estimate.resize(t.size());
  const bool talbot = method == InverseLaplaceMethod::talbot;
  const int n = opt.nodes > 0 ? opt.nodes : (talbot ? 16 : 24);
  res.nodes = n;
  double fmax = 0.0, emax = 0.0;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    check_interrupt_every(static_cast<std::size_t>(i), 1024);
    if (t(i) == 0.0) {
      res.f(i) = initial_value;
      res.error_estimate(i) = 0.0;
      continue;
    }
    double f, g;
    if (talbot) {
      f = talbot_one(F, poles, t(i), n, 1.0);
      g = talbot_one(F, poles, t(i), n + 4, 0.7);
    } else {
      // The second evaluation changes the period as well as the number of terms: with M vs M - 4
      // alone, a continued fraction that converged to a wrong value (many oscillations per period)
      // goes unnoticed.
      f = dehoog_one(F, t(i), n, opt.abscissa, 2.0);
      g = dehoog_one(F, t(i), std::max(2, n - 4), opt.abscissa, 2.75);
    }
    res.f(i) = f;
    res.error_estimate(i) = std::isfinite(f - g) ? std::abs(f - g) : std::numeric_limits<double>::infinity();
    if (std::isfinite(f)) fmax = std::max(fmax, std::abs(f));
    emax = std::max(emax, res.error_estimate(i));
  }
  res.poles.resize(static_cast<Eigen::Index>(poles.p.size()));
  for (std::size_t j = 0; j < poles.p.size(); ++j) res.poles(static_cast<Eigen::Index>(j)) = poles.p[j];
  res.success = emax <= opt.tol * std::max(1.0, fmax);
  res.message = res.success ? "converged: estimated error " + detail::format_double(emax)
                            : "accuracy not assured: estimated error " + detail::format_double(emax) +
                                  " exceeds tol * max(1, max|f|)";
  return res;
}

void check_options(const InverseLaplaceOptions& opt) {
  if (opt.nodes < 0 || opt.nodes > 2000) {
    throw std::invalid_argument("nodes must be in [0, 2000] (0: default), got " + std::to_string(opt.nodes));
  }
  require_finite(opt.abscissa, "abscissa");
  require_positive(opt.tol, "tol");
}

double max_exponent(const Eigen::VectorXd& c, const Eigen::VectorXd& x) {
  double m = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    if (c(i) != 0.0) m = std::max(m, x(i));
  }
  return m;
}

}  // namespace

InverseLaplaceResult invert_laplace(const LaplaceFunction& F, const Eigen::Ref<const Eigen::VectorXd>& t,
                                    InverseLaplaceMethod method, const std::vector<cd>& poles,
                                    const InverseLaplaceOptions& options) {
  if (!F) throw std::invalid_argument("F must be a callable");
  check_times(t, false);
  check_options(options);
  PoleSet ps;
  if (method == InverseLaplaceMethod::talbot) {
    const std::vector<cd> up = upper_half(poles);
    for (std::size_t j = 0; j < up.size(); ++j) {
      ps.add(up[j], laurent_coefficients(F, up[j], laurent_radius(up, j, true), 1));
    }
  }
  return run(F, t, method, ps, options, 0.0);
}

FourierInversion invert_laplace_fourier(const LaplaceFunction& F, const Eigen::Ref<const Eigen::VectorXd>& t,
                                        const FourierInversionOptions& options) {
  if (!F) throw std::invalid_argument("F must be a callable");
  check_times(t, false);
  require_finite(options.abscissa, "abscissa");
  require_in_range(options.damping, 1.0, 700.0, "damping");
  require_in_range(options.period_factor, 1.0, 1e6, "period_factor");
  if (options.min_terms < 2 || options.max_terms < options.min_terms || options.max_terms > (1 << 24)) {
    throw std::invalid_argument("terms must satisfy 2 <= min_terms <= max_terms <= 2^24, got " +
                                std::to_string(options.min_terms) + " and " + std::to_string(options.max_terms));
  }
  require_positive(options.tol, "tol");
  FourierInversion res;
  res.t = t;
  const double T = options.period_factor * t.maxCoeff();
  const double gamma = options.abscissa + options.damping / (2.0 * T);
  res.half_period = T;
  res.abscissa = gamma;
  const double eps = std::numeric_limits<double>::epsilon();
  const double alias = std::exp(-options.damping) / (1.0 - std::exp(-options.damping));
  std::vector<cd> values;
  // Per time: the running sum Re S_N (extended when N doubles); mag = sum |F_k| (any t).
  std::vector<double> sums(static_cast<std::size_t>(t.size()), 0.0);
  double mag = 0.0;
  int done = 0;  // terms already in sums
  int n = options.min_terms;
  for (;;) {
    for (int k = static_cast<int>(values.size()); k <= n; ++k) {
      check_interrupt_every(static_cast<std::size_t>(k), 4096);
      values.push_back(F(cd(gamma, k * kPi / T)));
      mag += (k == 0 ? 0.5 : 1.0) * std::abs(values.back());
    }
    // Tail bound without cancellation: |F| on the line falling like k^-p beyond N (p from the
    // largest |F_k| on [N/4, N/2] and on [N/2, N]) gives sum_{k > N} |F_k| <= max |F_k| N / (p - 1).
    double a1 = 0.0, a2 = 0.0;
    for (int k = n / 4; k <= n; ++k) {
      (k < n / 2 ? a1 : a2) = std::max(k < n / 2 ? a1 : a2, std::abs(values[static_cast<std::size_t>(k)]));
    }
    const double p = a2 > 0.0 ? std::log2(a1 / a2) : std::numeric_limits<double>::infinity();
    const double tail = a2 == 0.0 ? 0.0 : (p > 1.05 ? a2 * n / (p - 1.0) : std::numeric_limits<double>::infinity());
    res.f.resize(t.size());
    res.error_estimate.resize(t.size());
    double fmax = 0.0;
    bool finite = true;
    for (Eigen::Index i = 0; i < t.size(); ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const double theta = kPi * t(i) / T;
      double sum = sums[ui];
      cd z = std::polar(1.0, theta * done);
      const cd w = std::polar(1.0, theta);
      // The partial sums of an oscillating tail swing around the limit with the tail's size, which
      // is larger in [N/2, N] than after N: their largest distance from S_N bounds |S_inf - S_N|
      // (S_N - S_{N/2} alone can be small by phase where the error is not). After a doubling the
      // new terms are exactly that range.
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      if (done >= n / 2) lo = hi = sum;
      for (int k = done + 1; k <= n; ++k) {
        // The phase is re-anchored every 256 terms so that the product's rounding does not build up.
        z = (k % 256 == 0) ? std::polar(1.0, theta * k) : z * w;
        const cd& v = values[static_cast<std::size_t>(k)];
        sum += v.real() * z.real() - v.imag() * z.imag();
        if (k >= n / 2) {
          lo = std::min(lo, sum);
          hi = std::max(hi, sum);
        }
      }
      sums[ui] = sum;
      const double swing = std::max(hi - sum, sum - lo);
      const double scale = std::exp(gamma * t(i)) / T, base = 0.5 * values[0].real();
      res.f(i) = scale * (base + sum);
      res.error_estimate(i) = scale * (swing + tail + 4.0 * eps * mag);
      finite = finite && std::isfinite(res.f(i)) && std::isfinite(res.error_estimate(i));
      if (std::isfinite(res.f(i))) fmax = std::max(fmax, std::abs(res.f(i)));
    }
    done = n;
    double emax = 0.0;
    for (Eigen::Index i = 0; i < t.size(); ++i) {
      res.error_estimate(i) += fmax * alias * std::exp(options.abscissa * t(i));
      emax = std::max(emax, res.error_estimate(i));
    }
    res.terms = n;
    res.success = finite && emax <= options.tol * std::max(1.0, fmax);
    if (res.success || n >= options.max_terms || !finite) {
      res.message = std::string(res.success ? "converged" : "accuracy not assured") + " with " +
                    std::to_string(n) + " terms: estimated error " + detail::format_double(emax);
      return res;
    }
    n = std::min(2 * n, options.max_terms);
  }
}

FoRational::FoRational(Eigen::VectorXd num_coef, Eigen::VectorXd num_exp, Eigen::VectorXd den_coef,
                       Eigen::VectorXd den_exp, int s_power)
    : b_(std::move(num_coef)), beta_(std::move(num_exp)), a_(std::move(den_coef)),
      alpha_(std::move(den_exp)), k_(s_power) {
  if (b_.size() != beta_.size()) throw std::invalid_argument("num_coef and num_exp must have the same length");
  if (a_.size() != alpha_.size()) throw std::invalid_argument("den_coef and den_exp must have the same length");
  require_nonempty(static_cast<std::size_t>(b_.size()), "num_coef");
  require_nonempty(static_cast<std::size_t>(a_.size()), "den_coef");
  require_all_finite(b_.data(), b_.data() + b_.size(), "num_coef");
  require_all_finite(beta_.data(), beta_.data() + beta_.size(), "num_exp");
  require_all_finite(a_.data(), a_.data() + a_.size(), "den_coef");
  require_all_finite(alpha_.data(), alpha_.data() + alpha_.size(), "den_exp");
  if ((a_.array() == 0.0).all()) throw std::invalid_argument("den_coef must not be all zero");
  if (s_power < 0) throw std::invalid_argument("s_power must be >= 0, got " + std::to_string(s_power));
}

cd FoRational::num(cd s) const {
  const cd ls = std::log(s);
  cd v = 0.0;
  for (Eigen::Index i = 0; i < b_.size(); ++i) v += b_(i) * (beta_(i) == 0.0 ? cd(1.0) : std::exp(beta_(i) * ls));
  return v;
}

cd FoRational::den(cd s) const {
  const cd ls = std::log(s);
  cd v = 0.0;
  for (Eigen::Index i = 0; i < a_.size(); ++i) v += a_(i) * (alpha_(i) == 0.0 ? cd(1.0) : std::exp(alpha_(i) * ls));
  return v;
}

cd FoRational::den_derivative(cd s) const {
  const cd ls = std::log(s);
  cd v = 0.0;
  for (Eigen::Index i = 0; i < a_.size(); ++i) {
    if (alpha_(i) != 0.0) v += a_(i) * alpha_(i) * std::exp((alpha_(i) - 1.0) * ls);
  }
  return v;
}

cd FoRational::operator()(cd s) const {
  const cd ls = std::log(s);
  cd n = 0.0, d = 0.0;
  for (Eigen::Index i = 0; i < b_.size(); ++i) n += b_(i) * std::exp(beta_(i) * ls);
  for (Eigen::Index i = 0; i < a_.size(); ++i) d += a_(i) * std::exp((alpha_(i) + k_) * ls);
  return n / d;
}

double FoRational::num_degree() const { return max_exponent(b_, beta_); }
double FoRational::den_degree() const { return max_exponent(a_, alpha_) + k_; }

double FoRational::initial_value() const {
  const double e = num_degree() + 1.0 - den_degree();
  if (!std::isfinite(e)) return 0.0;  // zero numerator
  if (e < -1e-12) return 0.0;
  double bt = 0.0, at = 0.0;
  for (Eigen::Index i = 0; i < b_.size(); ++i) if (b_(i) != 0.0 && beta_(i) == num_degree()) bt += b_(i);
  for (Eigen::Index i = 0; i < a_.size(); ++i) if (a_(i) != 0.0 && alpha_(i) + k_ == den_degree()) at += a_(i);
  if (e <= 1e-12) return bt / at;
  return bt / at > 0.0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
}

Eigen::VectorXcd first_sheet_poles(const Eigen::Ref<const Eigen::VectorXd>& den_coef,
                                   const Eigen::Ref<const Eigen::VectorXd>& den_exp) {
  if (den_coef.size() != den_exp.size()) throw std::invalid_argument("den_coef and den_exp must have the same length");
  require_nonempty(static_cast<std::size_t>(den_coef.size()), "den_coef");
  for (Eigen::Index j = 0; j < den_coef.size(); ++j) {
    require_finite(den_coef(j), "den_coef");
    require_finite(den_exp(j), "den_exp");
    if (den_exp(j) < 0.0) throw std::invalid_argument("den_exp must be >= 0");
  }
  if ((den_coef.array() == 0.0).all()) throw std::invalid_argument("den_coef must not be all zero");
  const FirstSheetRoots r = first_sheet_roots(den_coef, den_exp);
  // The branch point s = 0 and roots on the cut lie inside the talbot contour, which treats them;
  // only poles off the cut get their principal parts subtracted.
  std::vector<cd> out;
  for (Eigen::Index i = 0; i < r.s.size(); ++i) {
    const std::size_t ui = static_cast<std::size_t>(i);
    const cd s = r.s(i);
    if (!r.on_sheet[ui] || r.on_cut[ui] || s == cd(0.0, 0.0) || !(r.error(i) <= kRootResidualTolerance)) continue;
    bool dup = false;
    for (cd o : out) dup = dup || std::abs(o - s) <= 1e-8 * (1.0 + std::abs(s));
    if (!dup) out.push_back(s);
  }
  return Eigen::Map<Eigen::VectorXcd>(out.data(), static_cast<Eigen::Index>(out.size()));
}

InverseLaplaceResult invert_laplace(const FoRational& F, const Eigen::Ref<const Eigen::VectorXd>& t,
                                    InverseLaplaceMethod method, const InverseLaplaceOptions& options) {
  check_times(t, true);
  check_options(options);
  if ((F.den_exp().array() < 0.0).any() || (F.num_exp().array() < 0.0).any()) {
    throw std::invalid_argument("num_exp and den_exp must be >= 0");
  }
  const Eigen::VectorXcd all = first_sheet_poles(F.den_coef(), F.den_exp());
  std::vector<cd> pv(all.data(), all.data() + all.size());
  PoleSet ps;
  double max_re = 0.0;
  // A repeated real root comes out of the companion matrix as a cluster of width ~ eps^(1/m) that
  // may have split into a conjugate pair: snap near-real repeated roots to the real axis, so that
  // one circle encloses the whole cluster.
  for (cd& p : pv) {
    double scale = 0.0;
    for (Eigen::Index j = 0; j < F.den_coef().size(); ++j) {
      scale += std::abs(F.den_coef()(j)) * std::pow(std::abs(p), F.den_exp()(j));
    }
    if (std::abs(p.imag()) <= 1e-4 * std::abs(p) && std::abs(F.den_derivative(p)) * std::abs(p) <= 1e-3 * scale) {
      p = cd(p.real(), 0.0);
    }
  }
  std::vector<cd> up;
  for (cd p : upper_half(pv)) {
    bool dup = false;
    for (cd o : up) dup = dup || std::abs(o - p) <= 1e-4 * std::abs(p);
    if (!dup) up.push_back(p);
  }
  for (std::size_t i = 0; i < up.size(); ++i) {
    const cd p = up[i];
    max_re = std::max(max_re, p.real());
    const cd dp = F.den_derivative(p);
    double scale = 0.0;
    for (Eigen::Index j = 0; j < F.den_coef().size(); ++j) {
      scale += std::abs(F.den_coef()(j)) * std::pow(std::abs(p), F.den_exp()(j));
    }
    if (std::abs(dp) * std::abs(p) > 1e-6 * scale) {
      ps.add(p, {F.num(p) / (std::pow(p, static_cast<double>(F.s_power())) * dp)});
    } else {
      // A repeated pole: its principal part (up to order 6, enough for a triple pole whose computed
      // centre is off by eps^(1/3)) from the Laurent coefficients, on a circle as large as the
      // other singularities allow (F loses relative accuracy ~ eps / rho^m near an m-fold pole).
      ps.add(p, laurent_coefficients(F, p, laurent_radius(up, i, false), 6));
    }
  }
  InverseLaplaceOptions opt = options;
  if (method == InverseLaplaceMethod::dehoog && opt.abscissa == 0.0) opt.abscissa = max_re + 0.1;
  if (method == InverseLaplaceMethod::dehoog) ps = PoleSet{};
  InverseLaplaceResult res = run(F, t, method, ps, opt, F.initial_value());
  if (method == InverseLaplaceMethod::dehoog) res.poles = all;
  return res;
}

TalbotContour talbot_contour(const Eigen::Ref<const Eigen::VectorXd>& t, int nodes, double mu_scale) {
  check_times(t, false);
  if (nodes < 2 || nodes > 2000) throw std::invalid_argument("nodes must be in [2, 2000], got " + std::to_string(nodes));
  require_positive(mu_scale, "mu_scale");
  TalbotContour c;
  c.nodes.resize(t.size(), nodes + 1);
  c.weights.resize(t.size(), nodes + 1);
  const double h = kHypH / nodes;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    const double mu = kHypMu * nodes / t(i) * mu_scale;
    for (int k = 0; k <= nodes; ++k) {
      const cd iu_a(-kHypAlpha, k * h);
      const cd z = mu * (1.0 + std::sin(iu_a));
      const cd dz = cd(0.0, mu) * std::cos(iu_a);
      c.nodes(i, k) = z;
      c.weights(i, k) = (k == 0 ? 0.5 : 1.0) * h / kPi * std::exp(z * t(i)) * dz;
    }
  }
  return c;
}

}  // namespace fracpp
