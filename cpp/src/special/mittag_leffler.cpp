#include "fracpp/special/mittag_leffler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "fracpp/common/validate.hpp"
#include "fracpp/special/gamma.hpp"

namespace fracpp {

namespace {

using cplx = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
// Target of the quadrature and the series/asymptotic truncation, relative to |E|.
constexpr double kTol = 1e-17;
// -log(kTol) plus a margin for the rough error constants of the contour analysis.
constexpr double kLogTol = 39.1439465808987777 + 1.0;
constexpr double kAmpMax = 1.0;  // allowed log round-off amplification of the contour sum
constexpr int kAsymMax = 64;       // terms of the asymptotic expansion considered
constexpr int kSeriesMax = 4000;   // hard cap on series terms

inline double real_part(double x) { return x; }
inline double real_part(cplx x) { return x.real(); }

template <class T>
T from_complex(cplx v);
template <>
double from_complex<double>(cplx v) { return v.real(); }
template <>
cplx from_complex<cplx>(cplx v) { return v; }

bool is_integer(double x) { return x == std::nearbyint(x); }

// The residue s^(1-beta) e^s / alpha at s = |z|^(1/alpha) exp(i th), th = (arg z + 2 pi j) /
// alpha. |s| can reach 1e4 here and e^s is then as accurate as s is absolutely, so s and the
// exponent are formed in long double (64-bit mantissa on x86: about 2e-16 relative in the
// result up to |s| ~ 1e3) when |s| is large; one exp, so it overflows only if the value does.
cplx pole_term(cplx z, double alpha, double beta, int j, double ra) {
  if (ra < 1.0) {
    const double th = (std::arg(z) + 2.0 * 3.14159265358979323846 * j) / alpha;
    const cplx ls(std::log(std::abs(z)) / alpha, th);
    return std::exp(std::polar(ra, th) + (1.0 - beta) * ls - std::log(alpha));
  }
  using ld = long double;
  const ld pi = 3.141592653589793238462643383279502884L;
  const ld x = z.real(), y = z.imag();
  const ld lr = std::log(std::hypot(x, y)) / static_cast<ld>(alpha);
  const ld th = (std::atan2(y, x) + 2 * pi * j) / static_cast<ld>(alpha);
  const ld rs = std::exp(lr);
  const ld re = rs * std::cos(th) + (1 - static_cast<ld>(beta)) * lr - std::log(static_cast<ld>(alpha));
  const ld im = (th == 0 ? 0 : rs * std::sin(th)) + (1 - static_cast<ld>(beta)) * th;
  if (re > 710) {  // |value| > DBL_MAX: overflow, with the phase where it is still defined
    const double inf = std::numeric_limits<double>::infinity();
    if (im == 0) return cplx(inf, 0.0);
    if (!std::isfinite(static_cast<double>(im))) return cplx(inf, inf);
    return cplx(std::cos(im) * inf, std::sin(im) * inf);
  }
  const ld m = std::exp(re);
  return cplx(static_cast<double>(m * std::cos(im)), static_cast<double>(m * std::sin(im)));
}

// |z|^(1/alpha), exact for alpha = 1 and as accurate as pow allows otherwise.
double root_abs(double r, double alpha) { return alpha == 1.0 ? r : std::pow(r, 1.0 / alpha); }

// The singular point s = |z|^(1/alpha) exp(i th) with th = (arg z + 2 pi j) / alpha; computed
// from z directly where possible (alpha = 1, 1/2, 2), which keeps e^s accurate for large |s|.
cplx singular_point(cplx z, double ra, double th, double alpha, int j) {
  if (j == 0) {
    if (alpha == 1.0) return z;
    if (alpha == 0.5) return z * z;
    if (alpha == 2.0) return std::sqrt(z);
  }
  return std::polar(ra, th);
}

void check_parameters(double alpha, double beta, double gamma) {
  require_finite(alpha, "alpha");
  require_finite(beta, "beta");
  require_positive(gamma, "gamma");
  require_in_range(alpha, 0.0, 2.0, "alpha", false, true);
}

void check_z(cplx z) {
  if (!std::isfinite(z.real()) || !std::isfinite(z.imag())) {
    throw std::invalid_argument("z must be finite, got (" + detail::format_double(z.real()) +
                                ", " + detail::format_double(z.imag()) + ")");
  }
}

}  // namespace

MittagLeffler::MittagLeffler(double alpha, double beta, double gamma, bool tabulate)
    : alpha_(alpha), beta_(beta), gamma_(gamma) {
  check_parameters(alpha, beta, gamma);
  gamma_one_ = gamma == 1.0;
  for (int k = 0; k < 3; ++k) rg_[k] = rgamma(beta - alpha * k);
  if (!gamma_one_) {  // leading terms of (-z)^-g sum_k (g)_k / k! z^-k / Gamma(b - a (g + k))
    rg_[1] = rgamma(beta - alpha * gamma);
    rg_[2] = gamma * rgamma(beta - alpha * (gamma + 1.0));
  }
  // Inside this disc the series converges fast and its cancellation for negative z stays mild
  // (the largest term is about E(|z|), compared with |E(z)|).
  series_radius_ = alpha < 1.0 ? 0.8 : 2.0;
  if (!tabulate) return;
  double poch = 1.0;  // (gamma)_k / k!
  double rk = 1.0;    // series_radius^k
  for (int k = 0; k < kSeriesMax; ++k) {
    if (k > 0) {
      poch *= (gamma + k - 1) / k;
      rk *= series_radius_;
    }
    const double c = poch * rgamma(alpha * k + beta);
    series_.push_back(c);
    if (alpha * k + beta > 2.0 && std::abs(c) * rk < 1e-3 * kTol) break;
  }
  if (gamma_one_) {
    for (int k = 0; k <= kAsymMax; ++k) {
      asym_.push_back(rgamma(beta - alpha * k));
      const double x = alpha * k + 1.0 - beta;
      // |1/Gamma(beta - alpha k)| <= Gamma(1 - beta + alpha k) / pi (reflection formula).
      asym_log_.push_back(x > 0.0 ? std::lgamma(x) - std::log(kPi)
                                  : std::log(std::abs(asym_.back()) + 1e-300));
    }
  }
}

double MittagLeffler::series_coef(int k) const {
  if (k < static_cast<int>(series_.size())) return series_[k];
  double poch = 1.0;
  for (int j = 1; j <= k; ++j) poch *= (gamma_ + j - 1) / j;
  return poch * rgamma(alpha_ * k + beta_);
}

double MittagLeffler::asym_coef(int k) const {
  if (k < static_cast<int>(asym_.size())) return asym_[k];
  return rgamma(beta_ - alpha_ * k);
}

// Power series; stops once the terms have started to decrease (alpha k + beta past the minimum
// of Gamma) and the current term is below kTol |sum|.
template <class T>
T MittagLeffler::series(T z) const {
  const bool tab = !series_.empty();
  T sum = 0.0, zk = 1.0;
  double poch = 1.0;
  for (int k = 0; k < kSeriesMax; ++k) {
    double c;
    if (tab && k < static_cast<int>(series_.size())) {
      c = series_[k];
    } else {
      if (k > 0) poch *= (gamma_ + k - 1) / k;
      c = poch * rgamma(alpha_ * k + beta_);
    }
    if (tab && k >= static_cast<int>(series_.size())) break;
    const T term = c * zk;
    sum += term;
    if (!tab && alpha_ * k + beta_ > 2.0 && k > 0 && std::abs(term) <= kTol * std::abs(sum)) {
      break;
    }
    zk *= z;
  }
  return sum;
}

// E(z) = sum over main-sheet poles of s_j^(1-beta) e^(s_j) / alpha - sum_k z^-k / Gamma(beta -
// alpha k) (Gorenflo, Kilbas, Mainardi, Rogosin, Mittag-Leffler Functions, Thm 4.3 / 4.4).
// Accepted only where the terms reach kTol |E| before they start to grow (the remainder after
// the smallest term is of that term's size) and the exponentials neglected beyond the Stokes
// lines, of size exp(-|z|^(1/alpha)), are below it too. For alpha = 1 and integer beta the sum
// is finite and the formula exact.
template <class T>
bool MittagLeffler::asymptotic(T z, T& value) const {
  if (!gamma_one_) return false;
  const cplx zc(z);
  const double r = std::abs(zc);
  const double logr = std::log(r);
  const bool exact = alpha_ == 1.0 && is_integer(beta_);
  const double logra = logr / alpha_;
  if (!exact && logra < 3.4) return false;  // |z|^(1/alpha) < 30: exp(-30) is too large
  const double phi = std::arg(zc);
  const double ra = root_abs(r, alpha_);
  cplx ex = 0.0;
  for (int j = -1; j <= 1; ++j) {
    const double th = (phi + 2.0 * kPi * j) / alpha_;
    if (!(th > -kPi && th <= kPi)) continue;  // the main sheet, arg in (-pi, pi]
    if (th == kPi && !exact) continue;
    // s^(1-beta) e^s / alpha, in one exponential so that it overflows only if the value does.
    ex += pole_term(zc, alpha_, beta_, j, ra);
  }
  cplx alg = 0.0;
  const cplx zi = 1.0 / zc;
  cplx zk = 1.0;
  double prev_log = std::numeric_limits<double>::infinity();
  bool converged = exact;
  const int kmax = exact ? std::max(0, static_cast<int>(beta_) - 1) : kAsymMax;
  for (int k = 1; k <= kmax; ++k) {
    zk *= zi;
    if (zk == 0.0) {  // z^-k underflows: the remaining terms are zero in double
      converged = true;
      break;
    }
    const double c = asym_coef(k);
    if (!std::isfinite(c)) break;
    alg -= c * zk;
    if (exact) continue;
    const double env_log = (k < static_cast<int>(asym_log_.size())
                                ? asym_log_[k]
                                : std::lgamma(std::max(alpha_ * k + 1.0 - beta_, 1e-300)) -
                                      std::log(kPi)) -
                           k * logr;
    const double tot = std::abs(ex + alg);
    if (env_log < std::log(kTol * tot) && env_log < prev_log) {
      converged = true;
      break;
    }
    if (env_log > prev_log && alpha_ * k + 1.0 - beta_ > 1.0) break;  // diverging already
    prev_log = env_log;
  }
  if (!converged) return false;
  const cplx total = ex + alg;
  if (!exact) {
    // A pole near the branch cut (|th_j| close to pi) switches on or off across it, which
    // the remainder must absorb: its term, about exp(-ra) ra^(1-beta) / alpha, must be below
    // the target (Stokes phenomenon). Poles away from the cut leave the remainder of the size
    // of the smallest term.
    double dmin = kPi;
    for (int j = -2; j <= 2; ++j) {
      dmin = std::min(dmin, std::abs(std::abs((phi + 2.0 * kPi * j) / alpha_) - kPi));
    }
    const double neglected = -ra * std::cos(dmin) + (1.0 - beta_) * logra - std::log(alpha_);
    if (dmin < 0.5 && total != 0.0 && neglected > std::log(kTol * std::abs(total))) return false;
  }
  value = from_complex<T>(total);
  return true;
}

namespace {

struct Pole {
  cplx s;         // the singular point s_j
  double mu;      // the parabola mu (1 + i u)^2 through s_j has this mu: |s| cos^2(arg s / 2)
  double logres;  // log of its strength |s|^(gamma-beta) e^Re(s) / alpha^gamma
};

struct ContourParams {
  double mu, h;
  int n;
  double cost;
  double amp;      // log of the round-off amplification
  double nh = 0;   // required N h (truncation)
  int q = kNoGrid;  // mu = 2^(q/2) when taken from the grid shared by a NodeCache
  static constexpr int kNoGrid = std::numeric_limits<int>::min();
};

}  // namespace

// Quadrature nodes of contours with mu = 2^(q/2) and h = 2^(-j/8), for one evaluator and one
// array call: w_k = s_k^alpha and e_k = e^(s_k) s_k^p (1 + i u_k) h mu / pi, k = 0..n (the
// nodes at -u_k are their conjugates). Rounding h down to the grid only adds accuracy.
struct MittagLeffler::NodeCache {
  struct Entry {
    int q, j;
    std::vector<cplx> w, e;
  };
  std::vector<Entry> entries;
};

// Laplace-transform inversion on the parabola s(u) = mu (1 + i u)^2 with the trapezoidal rule
// u_k = k h, |k| <= N (Garrappa 2015, Sec. 3; Weideman & Trefethen 2007). The integrand is
// analytic in the strip of the u-plane between the images of the singular points: a point s
// with parabola parameter mu_s sits on Im u = 1 - sqrt(mu_s / mu) (the branch cut at Im u = 1).
// For each admissible region between singular points we balance the discretisation errors
// towards both sides (each ~ strength exp(-2 pi d / h)) and the truncation error
// exp(mu (1 - (N h)^2)) against the target, as in Garrappa's eqs. (3.5)-(3.9), and keep the
// cheapest region whose round-off amplification exp(mu) |F| / |E| stays small (his Sec. 4).
// Poles right of the contour contribute their residues s_j^(1-beta) e^(s_j) / alpha.
template <class T>
T MittagLeffler::contour(T z, NodeCache* cache) const {
  constexpr bool is_real = std::is_same<T, double>::value;
  const cplx zc(z);
  const double r = std::abs(zc);
  const double phi = std::arg(zc);
  const double a = alpha_, b = beta_, g = gamma_;
  const double logr = std::log(r);
  const double logra = logr / a;
  const double ra = root_abs(r, a);

  Pole poles[3];
  int pole_j[3];
  int np = 0;
  for (int j = -1; j <= 1; ++j) {
    const double th = (phi + 2.0 * kPi * j) / a;
    if (std::abs(th) >= kPi) continue;  // not on the main sheet (or on the branch cut)
    const double c2 = std::cos(0.5 * th);
    pole_j[np] = j;
    poles[np++] = {singular_point(zc, ra, th, a, j), ra * c2 * c2,
                   ra * std::cos(th) + (g - b) * logra - g * std::log(a)};
  }
  for (int i = 1; i < np; ++i) {  // at most 3 poles: insertion sort by mu
    for (int j = i; j > 0 && poles[j].mu < poles[j - 1].mu; --j) {
      std::swap(poles[j], poles[j - 1]);
      std::swap(pole_j[j], pole_j[j - 1]);
    }
  }

  // Rough log |E|: the largest pole strength, or the leading terms of the algebraic part
  // -z^-1 / Gamma(beta - alpha) - z^-2 / Gamma(beta - 2 alpha) (gamma = 1), which can vanish.
  double alg = gamma_one_ ? std::max(std::abs(rg_[1]) / r, std::abs(rg_[2]) / (r * r))
                          : std::pow(r, -g) * std::max(std::abs(rg_[1]), std::abs(rg_[2]) / r);
  if (r < 4.0) alg = std::max(alg, 0.1 * std::abs(rg_[0]));
  double log_e = std::log(std::max(alg, 1e-300));
  for (int i = 0; i < np; ++i) log_e = std::max(log_e, poles[i].logres);

  const double L = kLogTol;
  const double p = a * g - b;  // F(s) = s^p / (s^a - z)^g
  auto params = [&](double mu, double logmu, int region) {
    ContourParams cp{mu, 0.0, 0, std::numeric_limits<double>::infinity(), 0.0};
    const double log_f = p * logmu - g * std::max(a * logmu, logr);  // |F| near s = mu
    // Round-off: the terms of the sum peak at about exp(mu) |F(mu)| mu / pi, against |E|; each
    // unit of amp costs a factor e in accuracy, so beyond kAmpMax it outweighs the nodes saved.
    const double amp = mu + log_f + logmu - std::log(kPi) - log_e;
    // gamma != 1 has one region (every branch point inside), so its least amplified candidate
    // may be "hopeless" and still be used: it gets the full step-size analysis below.
    const bool hopeless = amp > kAmpMax + 3.0;
    if (hopeless && gamma_one_) {  // rank by amplification only
      cp.cost = 1e6 * (1.0 + amp);
      cp.amp = amp;
      cp.h = 2.0 * kPi / L;
      cp.nh = std::sqrt(1.0 + L / mu);
      cp.n = static_cast<int>(std::ceil(cp.nh / cp.h));
      for (int i = 0; i < np; ++i) {
        const double c = 1.0 - std::sqrt(poles[i].mu / mu);
        if ((i < region && c <= 0) || (i >= region && c >= 0)) cp.cost = HUGE_VAL;
      }
      return cp;
    }
    const double a0 = L + log_f - log_e;  // target, relative to the integrand's scale
    double h = std::numeric_limits<double>::infinity();
    // Towards the branch cut: the line Im u = d passes at mu (1 - d)^2 from the origin.
    double hc = 0.0;
    constexpr double kD[4] = {0.5, 0.75, 0.9, 0.97};
    constexpr double kLog1mD2[4] = {-1.3862943611198906, -2.7725887222397811,  // 2 log(1 - d)
                                    -4.6051701859880914, -7.0131157946567981};
    for (int i = 0; i < 4; ++i) {
      const double dist = mu * (1.0 - kD[i]) * (1.0 - kD[i]);
      const double ldist = logmu + kLog1mD2[i];
      const double lf = p * ldist - g * std::max(a * ldist, logr);
      const double need = L + dist + std::max(lf, -g * std::max(0.0, logr)) - log_e;
      hc = std::max(hc, need > 0 ? 2.0 * kPi * kD[i] / need : 10.0);
    }
    h = std::min(h, hc);
    // Towards the right (no singularity other than the poles): the optimal width
    // d = sqrt(1 + a0 / mu) maximises 2 pi d / (mu (1 + d)^2 + a0).
    if (a0 > 0) {
      const double d = std::sqrt(1.0 + a0 / mu);
      h = std::min(h, 2.0 * kPi * d / (mu * (1.0 + d) * (1.0 + d) + a0));
    }
    for (int i = 0; i < np; ++i) {
      const double c = 1.0 - std::sqrt(poles[i].mu / mu);
      const double need = L + poles[i].logres - log_e;
      if (need <= 0) continue;
      if ((i < region && c <= 0) || (i >= region && c >= 0)) return cp;  // wrong side
      h = std::min(h, 2.0 * kPi * std::abs(c) / need);
    }
    const double nh = std::sqrt(1.0 + std::max(a0, 0.0) / mu);
    const double n = std::ceil(nh / h);
    if (!(n < 20000)) return cp;
    cp.h = h;
    cp.n = static_cast<int>(n);
    cp.cost = hopeless ? 1e6 * (1.0 + amp) : n + (amp > kAmpMax ? 1000.0 * (amp - kAmpMax) : 0.0);
    cp.amp = amp;
    cp.nh = nh;
    return cp;
  };

  ContourParams best{1.0, 0.0, 0, std::numeric_limits<double>::infinity(), 0.0};
  const int first_region = gamma_one_ ? 0 : np;  // branch points (gamma != 1): all enclosed
  for (int region = first_region; region <= np; ++region) {
    const double lo = region == 0 ? 0.0 : poles[region - 1].mu;
    const double hi = region == np ? std::numeric_limits<double>::infinity() : poles[region].mu;
    const double lo_eff = region == 0 ? 0.25 : lo * 1.02;
    // Beyond mu ~ log|E| + 12 the round-off amplification alone rules a contour out.
    const double hi_eff =
        region == np ? std::max(lo_eff * 3.0, std::min(lo + 60.0, log_e + 12.0)) : hi / 1.02;
    if (!(lo_eff < hi_eff)) continue;
    if (cache) {  // sample mu on the shared grid 2^(q/2) so that contours get reused
      const int q0 = static_cast<int>(std::ceil(2.0 * std::log2(lo_eff)));
      const int q1 = static_cast<int>(std::floor(2.0 * std::log2(hi_eff)));
      if (q0 <= q1 && q1 - q0 <= 24) {
        // Every second grid point, then the neighbours of the best one.
        auto eval_q = [&](int q) {
          const double m = std::exp2(0.5 * q);
          ContourParams cp = params(m, 0.34657359027997264 * q, region);
          cp.q = q;
          return cp;
        };
        ContourParams rb{1.0, 0.0, 0, std::numeric_limits<double>::infinity(), 0.0};
        for (int q = q0; q <= q1; q += 2) {
          const ContourParams cp = eval_q(q);
          if (cp.cost < rb.cost) rb = cp;
        }
        if (rb.q != ContourParams::kNoGrid) {
          const int qb = rb.q;
          for (int q : {qb - 1, qb + 1}) {
            if (q < q0 || q > q1) continue;
            const ContourParams cp = eval_q(q);
            if (cp.cost < rb.cost) rb = cp;
          }
        }
        if (rb.cost < best.cost) best = rb;
        continue;
      }
    }
    constexpr int kSamples = 16;
    const double ratio = std::pow(hi_eff / lo_eff, 1.0 / (kSamples - 1));
    double mu = lo_eff;
    for (int i = 0; i < kSamples; ++i, mu *= ratio) {
      const ContourParams cp = params(mu, std::log(mu), region);
      if (cp.cost < best.cost) best = cp;
    }
  }
  const bool found = best.cost < std::numeric_limits<double>::infinity();
  if (!found && gamma_one_) {
    throw std::runtime_error("mittag_leffler: no admissible contour (internal error)");
  }
  // gamma != 1: the branch point s_0 cannot be passed with a residue, so the contour runs right
  // of it; when s_0 lies far up the parabola family (|arg z| < alpha pi, |z|^(1/alpha) large,
  // Re s_0 < 0) the sum cancels catastrophically. Refuse rather than return noise.
  if (!gamma_one_ && (!found || best.amp > 14.0)) {
    throw std::domain_error(
        "mittag_leffler: E^gamma with gamma != 1 cannot be evaluated accurately at z = (" +
        detail::format_double(zc.real()) + ", " + detail::format_double(zc.imag()) +
        ") for alpha = " + detail::format_double(a) +
        (found ? " (estimated relative error " + detail::format_double(1e-16 * std::exp(best.amp)) + ")"
               : " (a branch point too close to every admissible contour)") +
        "; supported: |arg z| >= alpha pi, or moderate |z|^(1/alpha)");
  }

  const double mu = best.mu;
  double h = best.h;
  int n = best.n;
  cplx res = 0.0;
  for (int i = 0; i < np; ++i) {
    if (poles[i].mu > mu) {  // right of the contour: add the residue
      res += pole_term(zc, a, b, pole_j[i], ra);
    }
  }
  const double logmu = std::log(mu);
  // One node: e^s s^p (s^a - z)^-g (1 + i u), with s = mu (1 + i u)^2 and
  // log s = log mu + log(1 + u^2) + 2 i atan(u); written out to avoid the generic complex
  // exp/division (C99 Annex G scaling) that dominate the cost otherwise.
  // (s^a - z)^-g for gamma != 1 with the branch of the Laplace transform, the continuation
  // from large positive s. For alpha <= 1 it is the principal one along the whole contour. For
  // alpha > 1, s^a covers more than the principal w plane and s^a - z crosses the negative axis
  // on the contour (a jump of the principal power), so arg(s^a - z) is continued node by node
  // from u = 0 (s = mu > 0, where it is principal) in each direction: *arg_prev holds the
  // previous node's argument on the same side.
  const bool track = !gamma_one_ && a > 1.0;
  auto branch_power = [&](cplx d, double* arg_prev) {
    double ph = std::arg(d);
    if (track) {
      ph += 2.0 * kPi * std::nearbyint((*arg_prev - ph) / (2.0 * kPi));
      *arg_prev = ph;
    }
    return std::exp(-g * cplx(std::log(std::abs(d)), ph));
  };
  auto node = [&](double u, double* arg_prev) {
    const double lre = logmu + std::log1p(u * u), lim = 2.0 * std::atan(u);
    const double wm = std::exp(a * lre);
    const cplx w(wm * std::cos(a * lim), wm * std::sin(a * lim));
    const double em = std::exp(mu * (1.0 - u * u) + p * lre);
    const double eph = 2.0 * mu * u + p * lim;
    const cplx e(em * std::cos(eph), em * std::sin(eph));
    const cplx d = w - zc;
    cplx f;
    if (gamma_one_) {
      f = e * std::conj(d) / std::norm(d);
    } else {
      f = e * branch_power(d, arg_prev);
    }
    return f * cplx(1.0, u);
  };
  const double arg0 = std::arg(std::exp(a * logmu) - zc);
  cplx sum;
  if (cache && best.q != ContourParams::kNoGrid) {
    const int j = static_cast<int>(std::ceil(-8.0 * std::log2(h)));
    h = std::exp2(-j / 8.0);
    n = static_cast<int>(std::ceil(best.nh / h));
    NodeCache::Entry* entry = nullptr;
    for (auto& en : cache->entries) {
      if (en.q == best.q && en.j == j) entry = &en;
    }
    if (!entry) {
      if (cache->entries.size() >= 32) cache->entries.clear();
      cache->entries.push_back({best.q, j, {}, {}});
      entry = &cache->entries.back();
    }
    for (int k = static_cast<int>(entry->w.size()); k <= n; ++k) {
      const double u = k * h;
      const double lre = logmu + std::log1p(u * u), lim = 2.0 * std::atan(u);
      const double wm = std::exp(a * lre);
      entry->w.emplace_back(wm * std::cos(a * lim), wm * std::sin(a * lim));
      const double em = std::exp(mu * (1.0 - u * u) + p * lre) * (h * mu / kPi);
      const double eph = 2.0 * mu * u + p * lim;
      entry->e.push_back(cplx(em * std::cos(eph), em * std::sin(eph)) * cplx(1.0, u));
    }
    const cplx* w = entry->w.data();
    const cplx* e = entry->e.data();
    auto term = [&](cplx wk, cplx ek, double* arg_prev) {
      const cplx d = wk - zc;
      return gamma_one_ ? ek * std::conj(d) / std::norm(d) : ek * branch_power(d, arg_prev);
    };
    double up = arg0, down = arg0;
    if (is_real) {
      double acc = 0.5 * term(w[0], e[0], &up).real();
      for (int k = 1; k <= n; ++k) acc += term(w[k], e[k], &up).real();
      sum = 2.0 * acc;
    } else {
      sum = term(w[0], e[0], &up);
      for (int k = 1; k <= n; ++k)
        sum += term(w[k], e[k], &up) + term(std::conj(w[k]), std::conj(e[k]), &down);
    }
    return from_complex<T>(sum + res);
  }
  double up = arg0, down = arg0;
  if (is_real) {
    double acc = 0.5 * node(0.0, &up).real();
    for (int k = 1; k <= n; ++k) acc += node(k * h, &up).real();
    sum = 2.0 * acc;
  } else {
    sum = node(0.0, &up);
    for (int k = 1; k <= n; ++k) sum += node(k * h, &up) + node(-k * h, &down);
  }
  return from_complex<T>(sum * (h * mu / kPi) + res);
}

template <class T>
T MittagLeffler::value(T z, NodeCache* cache) const {
  if (gamma_one_ && alpha_ == 1.0 && beta_ == 1.0) return std::exp(z);  // E_1 = exp, rounded once
  if (z == T(0.0)) return series_coef(0);
  if (std::abs(z) <= series_radius_) return series(z);
  if (!gamma_one_ && alpha_ == 1.0 && real_part(z) < 0.0 &&
      (beta_ >= gamma_ || is_integer(beta_ - gamma_))) {
    // E^g_{1,b}(z) = 1F1(g; b; z) / Gamma(b) = e^z E^{b-g}_{1,b}(-z) (Kummer's transformation,
    // DLMF 13.2.39): on the left half-plane the value is exponentially small against the
    // contour integrand, on the right it is not.
    const T ez = std::exp(z);
    if (beta_ == gamma_) return ez * rgamma(beta_);
    if (beta_ < gamma_) {  // b - g = -n: 1F1(-n; b; -z) is a polynomial of degree n
      const int n = static_cast<int>(gamma_ - beta_);
      T sum = 0.0, term = 1.0;  // (-n)_k (-z)^k / k!
      for (int k = 0; k <= n; ++k) {
        sum += term * rgamma(k + beta_);
        term *= static_cast<double>(k - n) * (-z) / (k + 1.0);
      }
      return ez * sum;
    }
    const MittagLeffler other(1.0, beta_, beta_ - gamma_, false);
    return ez * other.value(-z);
  }
  T v;
  if (asymptotic(z, v)) return v;
  return contour(z, cache);
}

namespace {

// Last line of defence for extreme arguments (|z| near DBL_MAX with tiny alpha, ...): an
// exception naming the arguments instead of a silent NaN.
template <class T>
T checked(T v, cplx z, double alpha, double beta, double gamma) {
  if (std::isnan(std::real(v)) || std::isnan(std::imag(v))) {
    throw std::domain_error("mittag_leffler: no reliable value at z = (" +
                            detail::format_double(z.real()) + ", " +
                            detail::format_double(z.imag()) + "), alpha = " +
                            detail::format_double(alpha) + ", beta = " +
                            detail::format_double(beta) + ", gamma = " +
                            detail::format_double(gamma) + " (arguments too extreme)");
  }
  return v;
}

}  // namespace

std::complex<double> MittagLeffler::operator()(std::complex<double> z) const {
  check_z(z);
  if (z.imag() == 0.0) return checked(cplx(value(z.real())), z, alpha_, beta_, gamma_);
  return checked(value(z), z, alpha_, beta_, gamma_);
}

double MittagLeffler::operator()(double x) const {
  check_z(x);
  return checked(value(x), x, alpha_, beta_, gamma_);
}

Eigen::VectorXcd MittagLeffler::operator()(const Eigen::Ref<const Eigen::VectorXcd>& z) const {
  NodeCache cache;
  Eigen::VectorXcd out(z.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    check_z(z[i]);
    out[i] = checked(z[i].imag() == 0.0 ? cplx(value(z[i].real(), &cache)) : value(z[i], &cache),
                     z[i], alpha_, beta_, gamma_);
  }
  return out;
}

Eigen::VectorXd MittagLeffler::operator()(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  NodeCache cache;
  Eigen::VectorXd out(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    check_z(x[i]);
    out[i] = checked(value(x[i], &cache), x[i], alpha_, beta_, gamma_);
  }
  return out;
}

// d^k/dz^k E^gamma_{alpha,beta}. Inside the series disc: the differentiated series
// sum_{j>=k} j!/(j-k)! c_j z^(j-k). Outside, gamma = 1: with D E_{a,b} = (E_{a,b-1} - (b-1) E_{a,b})
// / (a z) iterated k times, d^k E = (a z)^-k sum_j c^(k)_j E_{a,b-j} where
// c^(k+1)_j = c^(k)_(j-1) + (j + 1 - b - k a) c^(k)_j, c^(0)_0 = 1 (Garrappa & Popolizio 2018,
// Sec. 4.2). gamma != 1: (gamma)_k E^{gamma+k}_{a, a k + b} by the contour.
template <class T>
T MittagLeffler::deriv(T z, int k) const {
  if (k == 0 || (gamma_one_ && alpha_ == 1.0 && beta_ == 1.0)) return value(z);
  if (std::abs(z) <= series_radius_) {
    T sum = 0.0, zk = 1.0;
    for (int j = k; j < kSeriesMax; ++j) {
      double f = 1.0;  // j! / (j - k)!
      for (int i = 0; i < k; ++i) f *= j - i;
      const T term = f * series_coef(j) * zk;
      sum += term;
      if (alpha_ * j + beta_ > 2.0 && j > k + 2 && std::abs(term) <= kTol * std::abs(sum)) break;
      if (z == T(0.0)) break;
      zk *= z;
    }
    return sum;
  }
  if (!gamma_one_) {
    double poch = 1.0;
    for (int i = 0; i < k; ++i) poch *= gamma_ + i;
    return poch * MittagLeffler(alpha_, alpha_ * k + beta_, gamma_ + k, false).value(z);
  }
  std::vector<double> c(k + 1, 0.0), next(k + 1, 0.0);
  c[0] = 1.0;
  for (int m = 0; m < k; ++m) {
    std::fill(next.begin(), next.end(), 0.0);
    for (int j = 0; j <= m + 1; ++j) {
      if (j > 0) next[j] += c[j - 1];
      if (j <= m) next[j] += (j + 1 - beta_ - m * alpha_) * c[j];
    }
    c.swap(next);
  }
  const T e0 = value(z);
  T sum = c[0] * e0;
  for (int j = 1; j <= k; ++j) {
    sum += c[j] * MittagLeffler(alpha_, beta_ - j, 1.0, false).value(z);
  }
  // Where E overflows (large z > 0, E ~ exp(z^(1/alpha))) so do its derivatives, growing
  // the same way: inf - inf would give NaN.
  if (std::isinf(std::abs(e0)) && !std::isfinite(std::abs(sum))) return e0;
  return sum / std::pow(alpha_ * z, k);
}

std::complex<double> MittagLeffler::derivative(std::complex<double> z, int order) const {
  check_z(z);
  if (order < 0) throw std::invalid_argument("order must be >= 0, got " + std::to_string(order));
  if (z.imag() == 0.0) return checked(cplx(deriv(z.real(), order)), z, alpha_, beta_, gamma_);
  return checked(deriv(z, order), z, alpha_, beta_, gamma_);
}

double MittagLeffler::derivative(double x, int order) const {
  check_z(x);
  if (order < 0) throw std::invalid_argument("order must be >= 0, got " + std::to_string(order));
  return checked(deriv(x, order), x, alpha_, beta_, gamma_);
}

std::complex<double> mittag_leffler(std::complex<double> z, double alpha, double beta,
                                    double gamma) {
  return MittagLeffler(alpha, beta, gamma, false)(z);
}

double mittag_leffler(double x, double alpha, double beta, double gamma) {
  return MittagLeffler(alpha, beta, gamma, false)(x);
}

std::complex<double> mittag_leffler_derivative(std::complex<double> z, double alpha, double beta,
                                               double gamma, int order) {
  return MittagLeffler(alpha, beta, gamma, false).derivative(z, order);
}

double mittag_leffler_derivative(double x, double alpha, double beta, double gamma, int order) {
  return MittagLeffler(alpha, beta, gamma, false).derivative(x, order);
}

namespace {

void check_length(Eigen::Index n, Eigen::Index m, const char* name) {
  if (m != 1 && m != n) {
    throw std::invalid_argument(std::string(name) + " must have length 1 or " +
                                std::to_string(n) + " (the length of z), got " +
                                std::to_string(m));
  }
}

// Applies op(evaluator, segment) to each run of consecutive elements with the same parameters,
// which share one evaluator (tabulated when the run is long enough to pay for the tables).
template <class Vec, class Op>
Vec map_runs(const Eigen::Ref<const Vec>& z, const Eigen::Ref<const Eigen::VectorXd>& alpha,
             const Eigen::Ref<const Eigen::VectorXd>& beta,
             const Eigen::Ref<const Eigen::VectorXd>& gamma, Op op) {
  const Eigen::Index n = z.size();
  check_length(n, alpha.size(), "alpha");
  check_length(n, beta.size(), "beta");
  check_length(n, gamma.size(), "gamma");
  auto par = [](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Index i) {
    return v.size() == 1 ? v[0] : v[i];
  };
  Vec out(n);
  Eigen::Index i = 0;
  while (i < n) {
    const double a = par(alpha, i), b = par(beta, i), g = par(gamma, i);
    Eigen::Index j = i + 1;
    while (j < n && par(alpha, j) == a && par(beta, j) == b && par(gamma, j) == g) ++j;
    const MittagLeffler ml(a, b, g, j - i >= 16);
    out.segment(i, j - i) = op(ml, z.segment(i, j - i));
    i = j;
  }
  return out;
}

}  // namespace

Eigen::VectorXcd mittag_leffler(const Eigen::Ref<const Eigen::VectorXcd>& z,
                                const Eigen::Ref<const Eigen::VectorXd>& alpha,
                                const Eigen::Ref<const Eigen::VectorXd>& beta,
                                const Eigen::Ref<const Eigen::VectorXd>& gamma) {
  return map_runs<Eigen::VectorXcd>(z, alpha, beta, gamma,
                                    [](const MittagLeffler& ml, const auto& seg) { return ml(seg); });
}

Eigen::VectorXd mittag_leffler(const Eigen::Ref<const Eigen::VectorXd>& x,
                               const Eigen::Ref<const Eigen::VectorXd>& alpha,
                               const Eigen::Ref<const Eigen::VectorXd>& beta,
                               const Eigen::Ref<const Eigen::VectorXd>& gamma) {
  return map_runs<Eigen::VectorXd>(x, alpha, beta, gamma,
                                   [](const MittagLeffler& ml, const auto& seg) { return ml(seg); });
}

Eigen::VectorXcd mittag_leffler_derivative(const Eigen::Ref<const Eigen::VectorXcd>& z,
                                           const Eigen::Ref<const Eigen::VectorXd>& alpha,
                                           const Eigen::Ref<const Eigen::VectorXd>& beta,
                                           const Eigen::Ref<const Eigen::VectorXd>& gamma) {
  return map_runs<Eigen::VectorXcd>(z, alpha, beta, gamma, [](const MittagLeffler& ml,
                                                              const auto& seg) {
    Eigen::VectorXcd out(seg.size());
    for (Eigen::Index k = 0; k < seg.size(); ++k) out[k] = ml.derivative(seg[k], 1);
    return out;
  });
}

Eigen::VectorXd mittag_leffler_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                          const Eigen::Ref<const Eigen::VectorXd>& alpha,
                                          const Eigen::Ref<const Eigen::VectorXd>& beta,
                                          const Eigen::Ref<const Eigen::VectorXd>& gamma) {
  return map_runs<Eigen::VectorXd>(x, alpha, beta, gamma, [](const MittagLeffler& ml,
                                                             const auto& seg) {
    Eigen::VectorXd out(seg.size());
    for (Eigen::Index k = 0; k < seg.size(); ++k) out[k] = ml.derivative(seg[k], 1);
    return out;
  });
}

}  // namespace fracpp
