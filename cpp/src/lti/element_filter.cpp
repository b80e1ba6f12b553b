#include "fracpp/lti/element_filter.hpp"

#include <cmath>
#include <algorithm>
#include <complex>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "fracpp/approx/continuous.hpp"
#include "fracpp/approx/discrete.hpp"
#include "fracpp/approx/filter.hpp"
#include "fracpp/approx/polynomial.hpp"
#include "fracpp/common/validate.hpp"

namespace fracpp {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Polynomials in x with ascending coefficients.
using Poly = std::vector<double>;

Poly poly_mul(const Poly& a, const Poly& b) {
  Poly out(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) out[i + j] += a[i] * b[j];
  }
  return out;
}

Poly poly_add(const Poly& a, const Poly& b) {
  Poly out(std::max(a.size(), b.size()), 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) out[i] += a[i];
  for (std::size_t i = 0; i < b.size(); ++i) out[i] += b[i];
  return out;
}

Poly poly_from_roots(const Eigen::VectorXcd& roots, double gain) {
  std::vector<std::complex<double>> c{1.0};
  for (Eigen::Index k = 0; k < roots.size(); ++k) {
    std::vector<std::complex<double>> next(c.size() + 1, 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      next[i + 1] += c[i];
      next[i] -= roots(k) * c[i];
    }
    c = std::move(next);
  }
  Poly out(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) out[i] = gain * c[i].real();
  return out;
}

Eigen::VectorXcd roots_of(const Poly& p) {
  std::vector<long double> c(p.begin(), p.end());
  if (c.size() <= 1) return Eigen::VectorXcd(0);
  return polynomial_roots(c);
}

void trim(Poly& p) {
  while (p.size() > 1 && p.back() == 0.0) p.pop_back();
}

Eigen::VectorXcd concat(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  Eigen::VectorXcd out(a.size() + b.size());
  out << a, b;
  return out;
}

// Approximation of x^f (x = s / omega_0) as num(x) / den(x), with the roots of den kept: the
// denominator of a sum of terms is the product of these, so its roots need no root finding.
struct Power {
  Poly num, den;
  Eigen::VectorXcd den_roots;
  double den_lead = 1.0;
};

Power fractional_power(double f, double w0, double dt, const ElementFilterOptions& o) {
  if (f == 0.0) return {Poly{1.0}, Poly{1.0}, Eigen::VectorXcd(0), 1.0};
  if (o.method == FractionalApprox::oustaloup) {
    const Zpk z = oustaloup(f, 0.1 * o.omega_b / w0, 10.0 * o.omega_h / w0, o.order);
    return {poly_from_roots(z.zeros(), z.gain()), poly_from_roots(z.poles(), 1.0), z.poles(), 1.0};
  }
  // CFE of (c (1 - z^-1)/(1 + z^-1))^f with the prewarped c: cfe() for the sampling time 2 / c.
  // z^-1 = (1 - q)/(1 + q), q = s / c = rho x, turns sum a_k z^-k (degree n) into
  // (1 + q)^-n sum a_k (1 - q)^k (1 + q)^(n - k); the factor (1 + q)^-n cancels in the ratio.
  const double c = w0 / std::tan(w0 * dt / 2.0);
  const DiscreteTf h = cfe(f, 2.0 / c, CfeRule::tustin, o.order);
  const Eigen::Index n = std::max(h.num().size(), h.den().size()) - 1;
  const double rho = w0 / c;
  auto substitute = [&](const Eigen::VectorXd& a) {
    Poly out(static_cast<std::size_t>(n) + 1, 0.0);
    for (Eigen::Index k = 0; k < a.size(); ++k) {
      Poly term{a(k)};
      for (Eigen::Index i = 0; i < k; ++i) term = poly_mul(term, Poly{1.0, -rho});
      for (Eigen::Index i = 0; i < n - k; ++i) term = poly_mul(term, Poly{1.0, rho});
      out = poly_add(out, term);
    }
    return out;
  };
  Poly num = substitute(h.num());
  const double scale = std::pow(w0, -f);  // s^f = w0^f x^f
  for (double& v : num) v *= scale;
  Poly den = substitute(h.den());
  trim(den);
  return {num, den, roots_of(den), den.back()};
}

// sum_i c_i s^(a_i) = num(x) / den(x), x = s / w0, each fractional part approximated once; den is
// returned by its roots and leading coefficient.
struct Rational {
  Poly num;
  Eigen::VectorXcd den_roots;
  double den_lead = 1.0;
};

Rational rational(const Eigen::VectorXd& coeffs, const Eigen::VectorXd& exps, double w0, double dt,
                  const ElementFilterOptions& o, std::map<double, Power>& cache) {
  std::map<double, Poly> groups;
  for (Eigen::Index i = 0; i < coeffs.size(); ++i) {
    const double a = exps(i);
    int k = static_cast<int>(std::floor(a + 1e-12));
    double f = std::round((a - k) * 1e12) / 1e12;
    if (f >= 1.0 - 1e-12) {
      k += 1;
      f = 0.0;
    }
    if (f <= 0.0) f = 0.0;
    auto it = cache.find(f);
    if (it == cache.end()) it = cache.emplace(f, fractional_power(f, w0, dt, o)).first;
    Poly term(static_cast<std::size_t>(k), 0.0);
    const double scale = coeffs(i) * std::pow(w0, a);
    for (double v : it->second.num) term.push_back(v * scale);
    auto g = groups.find(f);
    groups[f] = g == groups.end() ? term : poly_add(g->second, term);
  }
  Rational r{Poly{0.0}, Eigen::VectorXcd(0), 1.0};
  Poly den{1.0};
  for (const auto& [f, nf] : groups) {
    const Power& p = cache.at(f);
    r.num = poly_add(poly_mul(r.num, p.den), poly_mul(nf, den));
    den = poly_mul(den, p.den);
    r.den_roots = concat(r.den_roots, p.den_roots);
    r.den_lead *= p.den_lead;
  }
  trim(r.num);
  return r;
}

// Removes zero/pole pairs that are exactly equal (common factors of the approximations).
void cancel_common(Eigen::VectorXcd& zeros, Eigen::VectorXcd& poles) {
  std::vector<std::complex<double>> z(zeros.data(), zeros.data() + zeros.size());
  std::vector<std::complex<double>> p(poles.data(), poles.data() + poles.size());
  for (std::size_t i = 0; i < z.size();) {
    const auto it = std::find(p.begin(), p.end(), z[i]);
    if (it != p.end()) {
      p.erase(it);
      z.erase(z.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
  zeros = Eigen::Map<Eigen::VectorXcd>(z.data(), static_cast<Eigen::Index>(z.size()));
  poles = Eigen::Map<Eigen::VectorXcd>(p.data(), static_cast<Eigen::Index>(p.size()));
}

}  // namespace

Eigen::VectorXd lagrange_fractional_delay(double delay, int order) {
  if (order < 1 || order > 9) {
    throw std::invalid_argument("delay_order must be in [1, 9], got " + std::to_string(order));
  }
  require_finite(delay, "delay");
  Eigen::VectorXd h(order + 1);
  for (int n = 0; n <= order; ++n) {
    double v = 1.0;
    for (int k = 0; k <= order; ++k) {
      if (k != n) v *= (delay - k) / static_cast<double>(n - k);
    }
    h(n) = v;
  }
  return h;
}

Eigen::VectorXcd RealizedElement::frequency_response(const Eigen::Ref<const Eigen::VectorXd>& w) const {
  Eigen::VectorXcd h = sos_frequency_response(sos, dt, w);
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    std::complex<double> fir = 0.0;
    for (Eigen::Index k = 0; k < delay_taps.size(); ++k) {
      fir += delay_taps(k) * std::polar(1.0, -w(i) * dt * static_cast<double>(k));
    }
    h(i) *= fir * std::polar(1.0, -w(i) * dt * delay_samples);
  }
  return h;
}

RealizedElement realize_element(const Fotf& g, double dt, const ElementFilterOptions& options) {
  require_positive(dt, "dt");
  ElementFilterOptions o = options;
  const double nyquist = kPi / dt;
  if (o.omega_h == 0.0) o.omega_h = 0.1 * nyquist;
  if (!(std::isfinite(o.omega_b) && std::isfinite(o.omega_h) && 0.0 < o.omega_b && o.omega_b < o.omega_h &&
        o.omega_h <= nyquist * (1.0 + 1e-12))) {
    throw std::invalid_argument("need 0 < omega_b < omega_h <= pi/dt, got omega_b = " +
                                detail::format_double(o.omega_b) + ", omega_h = " + detail::format_double(o.omega_h) +
                                ", pi/dt = " + detail::format_double(nyquist));
  }
  if (o.delay_order < 1 || o.delay_order > 9) {
    throw std::invalid_argument("delay_order must be in [1, 9], got " + std::to_string(o.delay_order));
  }
  if (o.points < 2) throw std::invalid_argument("points must be >= 2, got " + std::to_string(o.points));
  if (!g.is_proper()) {
    throw std::invalid_argument("element " + g.to_string() +
                                " is improper (numerator order above denominator order): no causal discrete "
                                "filter realises it");
  }
  RealizedElement r{g};
  r.dt = dt;
  r.omega_b = o.omega_b;
  r.omega_h = o.omega_h;
  r.method = o.method;
  const double w0 = std::sqrt(o.omega_b * o.omega_h);
  r.prewarp_omega = w0;
  r.omega.resize(o.points);
  const double lb = std::log10(o.omega_b), lh = std::log10(o.omega_h);
  for (int k = 0; k < o.points; ++k) r.omega(k) = std::pow(10.0, lb + (lh - lb) * k / (o.points - 1.0));

  if (g.is_zero()) {
    r.zpk = Zpk(Eigen::VectorXcd(0), Eigen::VectorXcd(0), 0.0);
    r.sos = Eigen::MatrixXd::Zero(1, 6);
    r.sos(0, 3) = 1.0;
    r.delay_taps = Eigen::VectorXd::Ones(1);
    r.relative_error = Eigen::VectorXd::Zero(o.points);
    r.relative_error_with_delay = Eigen::VectorXd::Zero(o.points);
    return r;
  }

  // G = (Nn / Nd) / (Dn / Dd): zeros are the roots of Nn and Dd, poles those of Nd and Dn; only the
  // sums Nn and Dn need root finding (the product of the whole polynomials would be ill-conditioned).
  std::map<double, Power> cache;
  const Rational n = rational(g.num_coeffs(), g.num_exponents(), w0, dt, o, cache);
  const Rational d = rational(g.den_coeffs(), g.den_exponents(), w0, dt, o, cache);
  Eigen::VectorXcd zx = concat(roots_of(n.num), d.den_roots), px = concat(n.den_roots, roots_of(d.num));
  cancel_common(zx, px);
  const double gain = n.num.back() * d.den_lead / (n.den_lead * d.num.back()) *
                      std::pow(w0, static_cast<double>(px.size() - zx.size()));
  r.zpk = Zpk(zx * w0, px * w0, gain);
  r.sos = tustin_sos(r.zpk, dt, w0);

  const double samples = g.delay() / dt;
  const double whole = std::round(samples);
  if (std::abs(samples - whole) <= 1e-9 * std::max(1.0, samples)) {
    r.delay_samples = static_cast<int>(whole);
    r.delay_taps = Eigen::VectorXd::Ones(1);
  } else {
    const double centre = (o.delay_order - 1) / 2.0;
    const double m = std::floor(samples - centre);
    r.delay_samples = m < 0.0 ? 0 : static_cast<int>(m);
    r.fractional_delay = samples - r.delay_samples;
    r.delay_taps = lagrange_fractional_delay(r.fractional_delay, o.delay_order);
  }

  const Eigen::VectorXcd s = std::complex<double>(0.0, 1.0) * r.omega.cast<std::complex<double>>();
  const Eigen::VectorXcd exact = g.evaluate(s);
  const Eigen::VectorXcd exact0 = g.without_delay().evaluate(s);
  const Eigen::VectorXcd hsos = sos_frequency_response(r.sos, dt, r.omega);
  const Eigen::VectorXcd h = r.frequency_response(r.omega);
  r.relative_error = (hsos - exact0).cwiseAbs().cwiseQuotient(exact0.cwiseAbs());
  r.relative_error_with_delay = (h - exact).cwiseAbs().cwiseQuotient(exact.cwiseAbs());
  r.max_relative_error = r.relative_error.maxCoeff();
  r.max_relative_error_with_delay = r.relative_error_with_delay.maxCoeff();
  return r;
}

ElementFilter::ElementFilter(const RealizedElement& realized)
    : delay_samples_(realized.delay_samples), zero_(realized.element.is_zero()) {
  const Eigen::MatrixXd& sos = realized.sos;
  if (sos.cols() != 6 || sos.rows() < 1) {
    throw std::invalid_argument("sos must have 6 columns and at least one row");
  }
  if (realized.delay_samples < 0 || realized.delay_taps.size() < 1) {
    throw std::invalid_argument("the delay line needs delay_samples >= 0 and at least one tap");
  }
  coeffs_.reserve(static_cast<std::size_t>(sos.rows()) * 5);
  double g0 = 1.0;
  for (Eigen::Index i = 0; i < sos.rows(); ++i) {
    const double a0 = sos(i, 3);
    if (a0 == 0.0 || !sos.row(i).allFinite()) throw std::invalid_argument("sos rows need finite entries and a0 != 0");
    for (int c : {0, 1, 2, 4, 5}) coeffs_.push_back(sos(i, c) / a0);
    g0 *= sos(i, 0) / a0;
  }
  state_.assign(static_cast<std::size_t>(sos.rows()) * 2, 0.0);
  taps_.assign(realized.delay_taps.data(), realized.delay_taps.data() + realized.delay_taps.size());
  history_.assign(static_cast<std::size_t>(delay_samples_) + taps_.size(), 0.0);
  feedthrough_ = delay_samples_ == 0 ? taps_[0] * g0 : 0.0;
}

void ElementFilter::reset() {
  std::fill(state_.begin(), state_.end(), 0.0);
  std::fill(history_.begin(), history_.end(), 0.0);
  head_ = 0;
}

double ElementFilter::free_response() const {
  if (zero_) return 0.0;
  const std::size_t size = history_.size();
  double v = 0.0;
  for (std::size_t k = 0; k < taps_.size(); ++k) {
    const std::size_t lag = static_cast<std::size_t>(delay_samples_) + k;
    if (lag == 0) continue;
    v += taps_[k] * history_[(head_ + size - lag) % size];
  }
  double y = v;
  for (std::size_t i = 0; i < state_.size() / 2; ++i) y = coeffs_[5 * i] * y + state_[2 * i];
  return y;
}

double ElementFilter::update(double x) {
  if (!std::isfinite(x)) throw std::invalid_argument("ElementFilter input must be finite, got " + detail::format_double(x));
  if (zero_) return 0.0;
  const std::size_t size = history_.size();
  history_[head_] = x;
  double v = 0.0;
  for (std::size_t k = 0; k < taps_.size(); ++k) {
    const std::size_t lag = static_cast<std::size_t>(delay_samples_) + k;
    v += taps_[k] * history_[(head_ + size - lag) % size];
  }
  head_ = (head_ + 1) % size;
  double y = v;
  for (std::size_t i = 0; i < state_.size() / 2; ++i) {
    const double* c = &coeffs_[5 * i];
    double* s = &state_[2 * i];
    const double in = y;
    y = c[0] * in + s[0];
    s[0] = c[1] * in - c[3] * y + s[1];
    s[1] = c[2] * in - c[4] * y;
  }
  return y;
}

}  // namespace fracpp
