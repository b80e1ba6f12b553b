#include <algorithm>
#include <cstdio>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "fracpp/common/validate.hpp"
#include "fracpp/identify/relay.hpp"

namespace fracpp {

namespace {
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Robust noise standard deviation from the residuals of linear interpolation between neighbours,
// e_i = y_i - (h2 y_{i-1} + h1 y_{i+1}) / (h1 + h2) (on a uniform grid minus half the second
// difference): white noise gives var(e_i) = sigma^2 (1 + (h1^2 + h2^2) / (h1 + h2)^2); the smooth
// signal's contribution y'' h^2 and the few kinks at relay switches are outliers for the median
// absolute deviation.
double noise_from_residuals(const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& y,
                            Eigen::Index lo, Eigen::Index hi) {
  std::vector<double> d;
  for (Eigen::Index i = std::max<Eigen::Index>(lo, 1); i + 1 < hi; ++i) {
    const double h1 = t(i) - t(i - 1), h2 = t(i + 1) - t(i), h = h1 + h2;
    const double e = y(i) - (h2 * y(i - 1) + h1 * y(i + 1)) / h;
    d.push_back(e / std::sqrt(1.0 + (h1 * h1 + h2 * h2) / (h * h)));
  }
  if (d.size() < 8) return 0.0;
  const double med = median_of(d);
  for (double& x : d) x = std::abs(x - med);
  return 1.482602218505602 * median_of(d);
}

struct Cycles {
  std::vector<double> events;  // upward crossing times of the centre
  std::vector<double> periods, amplitudes, means;
  double centre = 0.0, half = 0.0, noise = 0.0;
  std::string message;
  bool ok = false;
};

// Index of the last sample at or before x (clamped to [0, n - 2]): the interval holding x.
Eigen::Index interval_at(const Eigen::Ref<const Eigen::VectorXd>& t, double x) {
  const double* b = t.data();
  const double* e = b + t.size();
  const auto i = static_cast<Eigen::Index>(std::upper_bound(b, e, x) - b) - 1;
  return std::clamp<Eigen::Index>(i, 0, t.size() - 2);
}

// First sample at or after x.
Eigen::Index first_at_or_after(const Eigen::Ref<const Eigen::VectorXd>& t, double x) {
  return static_cast<Eigen::Index>(std::lower_bound(t.data(), t.data() + t.size(), x) - t.data());
}

Cycles detect_cycles(const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& y) {
  Cycles c;
  const Eigen::Index n = y.size();
  const Eigen::Index lo = n / 2;
  if (n < 16) {
    c.message = "no oscillation: only " + std::to_string(n) + " samples";
    return c;
  }
  const double ymax = y.segment(lo, n - lo).maxCoeff(), ymin = y.segment(lo, n - lo).minCoeff();
  c.centre = 0.5 * (ymax + ymin);
  c.half = 0.5 * (ymax - ymin);
  c.noise = noise_from_residuals(t, y, lo, n);
  if (!(c.half > 1e-12 * (1.0 + std::abs(c.centre))) || c.half < 6.0 * c.noise) {
    c.message = "no oscillation: the output's half range " + fmt(c.half) + " is not above the noise level " +
                fmt(c.noise);
    return c;
  }
  const double band = 0.3 * c.half;
  int state = 0;
  Eigen::Index last_event = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (y(i) < c.centre - band) {
      state = -1;
    } else if (y(i) > c.centre + band) {
      if (state == -1) {
        // last crossing of the centre before i
        Eigen::Index j = i - 1;
        while (j > last_event && !(y(j) < c.centre && y(j + 1) >= c.centre)) --j;
        if (y(j) < c.centre && y(j + 1) >= c.centre) {
          const double f = (c.centre - y(j)) / (y(j + 1) - y(j));
          c.events.push_back(t(j) + f * (t(j + 1) - t(j)));
        }
        last_event = i;
      }
      state = 1;
    }
  }
  for (std::size_t k = 1; k < c.events.size(); ++k) {
    c.periods.push_back(c.events[k] - c.events[k - 1]);
    const Eigen::Index i0 = first_at_or_after(t, c.events[k - 1]);
    const Eigen::Index i1 = std::min<Eigen::Index>(n - 1, first_at_or_after(t, c.events[k]) - 1);
    double mx = y(i0), mn = y(i0), sum = 0.0;
    for (Eigen::Index i = i0; i <= i1; ++i) mx = std::max(mx, y(i)), mn = std::min(mn, y(i)), sum += y(i);
    c.amplitudes.push_back(0.5 * (mx - mn));
    c.means.push_back(sum / static_cast<double>(std::max<Eigen::Index>(1, i1 - i0 + 1)));
  }
  if (c.events.size() < 2) {
    c.message = "no oscillation: fewer than two output cycles";
    return c;
  }
  c.ok = true;
  return c;
}

// Window of the most recent consistent cycles: [first, first + count).
bool select_window(const Cycles& c, double dt, const LimitCycleOptions& o, std::size_t& first, int& count,
                   std::string& message) {
  const auto m = c.periods.size();
  const auto need = static_cast<std::size_t>(o.settle_periods + o.min_periods);
  if (m < need) {
    message = "oscillation not sustained yet: " + std::to_string(m) + " cycles, need " + std::to_string(need) +
              " (" + std::to_string(o.settle_periods) + " settling + " + std::to_string(o.min_periods) + ")";
    return false;
  }
  std::vector<double> lastp(c.periods.end() - o.min_periods, c.periods.end());
  std::vector<double> lasta(c.amplitudes.end() - o.min_periods, c.amplitudes.end());
  std::vector<double> lastm(c.means.end() - o.min_periods, c.means.end());
  const double pref = median_of(lastp), aref = median_of(lasta), mref = median_of(lastm);
  // Sampling quantises the relay's switching instants: periods, amplitudes and means of the
  // cycles of a sampled loop vary by about dt / P even when the oscillation is sustained.
  const double tol_p = o.rtol + 4.0 * c.noise / aref + 2.0 * dt / pref;
  const double tol = tol_p + 2.0 * dt / pref;
  count = 0;
  std::size_t i = m;
  while (i > static_cast<std::size_t>(o.settle_periods) && count < o.max_periods) {
    const std::size_t k = i - 1;
    if (std::abs(c.periods[k] - pref) > tol_p * pref || std::abs(c.amplitudes[k] - aref) > tol * aref ||
        std::abs(c.means[k] - mref) > tol * aref) {
      break;
    }
    ++count;
    i = k;
  }
  first = i;
  if (count < o.min_periods) {
    double sp = 0.0, sa = 0.0, sm = 0.0;
    for (std::size_t k = m - static_cast<std::size_t>(o.min_periods); k < m; ++k) {
      sp = std::max(sp, std::abs(c.periods[k] - pref) / pref);
      sa = std::max(sa, std::abs(c.amplitudes[k] - aref) / aref);
      sm = std::max(sm, std::abs(c.means[k] - mref) / aref);
    }
    message = "oscillation not sustained: the last " + std::to_string(o.min_periods) +
              " cycles differ by " + fmt(sp) + " in period, " + fmt(sa) + " in amplitude and " + fmt(sm) +
              " in mean (relative to the amplitude; tolerance " + fmt(tol) + ")";
    return false;
  }
  return true;
}

void validate_cycle_options(const LimitCycleOptions& o) {
  if (o.min_periods < 1) throw std::invalid_argument("min_periods must be >= 1, got " + std::to_string(o.min_periods));
  if (o.settle_periods < 0) {
    throw std::invalid_argument("settle_periods must be >= 0, got " + std::to_string(o.settle_periods));
  }
  require_positive(o.rtol, "rtol");
  if (o.n_harmonics < 1) throw std::invalid_argument("n_harmonics must be >= 1, got " + std::to_string(o.n_harmonics));
  if (o.max_periods < o.min_periods) throw std::invalid_argument("max_periods must be >= min_periods");
}

}  // namespace

LimitCycle analyze_limit_cycle(double dt, const Eigen::Ref<const Eigen::VectorXd>& u,
                               const Eigen::Ref<const Eigen::VectorXd>& y, const LimitCycleOptions& o) {
  require_positive(dt, "dt");
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(y.size(), 0.0, dt * static_cast<double>(y.size() - 1));
  return analyze_limit_cycle(t, u, y, o);
}

LimitCycle analyze_limit_cycle(const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& u,
                               const Eigen::Ref<const Eigen::VectorXd>& y, const LimitCycleOptions& o) {
  validate_cycle_options(o);
  if (u.size() != y.size() || t.size() != y.size()) {
    throw std::invalid_argument("t, u and y must have the same length, got " + std::to_string(t.size()) + ", " +
                                std::to_string(u.size()) + " and " + std::to_string(y.size()));
  }
  if (!t.allFinite()) throw std::invalid_argument("t must be finite");
  for (Eigen::Index i = 1; i < t.size(); ++i) {
    if (!(t(i) > t(i - 1))) throw std::invalid_argument("t must be strictly increasing (at index " + std::to_string(i) + ")");
  }
  if (!u.allFinite()) throw std::invalid_argument("u must be finite");
  if (!y.allFinite()) throw std::invalid_argument("y must be finite");
  LimitCycle r;
  const Cycles c = detect_cycles(t, y);
  // the mean sample spacing sets the tolerance for sampled switching instants
  const double dt = y.size() > 1 ? (t(y.size() - 1) - t(0)) / static_cast<double>(y.size() - 1) : 1.0;
  r.noise_level = c.noise;
  r.cycle_periods = Eigen::Map<const Eigen::VectorXd>(c.periods.data(), static_cast<Eigen::Index>(c.periods.size()));
  r.cycle_amplitudes =
      Eigen::Map<const Eigen::VectorXd>(c.amplitudes.data(), static_cast<Eigen::Index>(c.amplitudes.size()));
  r.n_cycles = static_cast<int>(c.periods.size());
  if (!c.ok) {
    r.message = c.message;
    return r;
  }
  std::size_t first = 0;
  int count = 0;
  if (!select_window(c, dt, o, first, count, r.message)) return r;

  const double ta = c.events[first], tb = c.events[first + static_cast<std::size_t>(count)];
  r.t_start = ta;
  r.t_end = tb;
  r.n_periods = count;
  r.period = (tb - ta) / count;
  r.omega = 2.0 * kPi / r.period;
  double asum = 0.0;
  for (std::size_t k = first; k < first + static_cast<std::size_t>(count); ++k) asum += c.amplitudes[k];
  r.amplitude = asum / count;

  const int K = o.n_harmonics;
  const double w = r.omega, len = tb - ta;
  Eigen::VectorXcd U = Eigen::VectorXcd::Zero(K + 1), Y = Eigen::VectorXcd::Zero(K + 1);
  const Eigen::Index n = y.size();
  const Eigen::Index ia = interval_at(t, ta);  // t_ia <= ta < t_ia+1
  const Eigen::Index ib = std::min<Eigen::Index>(n - 1, first_at_or_after(t, tb));
  std::vector<cd> pw(static_cast<std::size_t>(K + 1));
  auto powers = [&](double t) {
    const cd z = std::polar(1.0, -w * t);
    pw[0] = 1.0;
    for (int k = 1; k <= K; ++k) pw[static_cast<std::size_t>(k)] = pw[static_cast<std::size_t>(k - 1)] * z;
  };
  auto yat = [&](double x) {
    const Eigen::Index i = interval_at(t, x);
    const double f = (x - t(i)) / (t(i + 1) - t(i));
    return (1.0 - f) * y(i) + f * y(i + 1);
  };
  // Piece [lo, hi] within sample interval i: u held at u(i); y by the trapezoidal rule.
  std::vector<cd> plo(static_cast<std::size_t>(K + 1));
  double umin = u(std::min(ia, n - 1)), umax = umin;
  for (Eigen::Index i = ia; i < ib; ++i) {
    const double lo = std::max(ta, t(i)), hi = std::min(tb, t(i + 1));
    if (!(hi > lo)) continue;
    umin = std::min(umin, u(i));
    umax = std::max(umax, u(i));
    powers(lo);
    plo = pw;
    const double ylo = (lo == t(i)) ? y(i) : yat(lo);
    powers(hi);
    const double yhi = (hi == t(i + 1)) ? y(i + 1) : yat(hi);
    const double h = hi - lo;
    U(0) += u(i) * h;
    Y(0) += 0.5 * h * (ylo + yhi);
    for (int k = 1; k <= K; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      U(k) += u(i) * (plo[ks] - pw[ks]) / cd(0.0, k * w);
      Y(k) += 0.5 * h * (ylo * plo[ks] + yhi * pw[ks]);
    }
  }
  U(0) /= len;
  Y(0) /= len;
  U.tail(K) *= 2.0 / len;
  Y.tail(K) *= 2.0 / len;
  if (count >= 2) {
    // A slow drift of the operating point (the long memory of FO plants) leaks into the
    // harmonics; its linear part, slope from the means of the first and last period (exact for
    // the periodic part), is removed analytically: over whole periods
    // (2 / len) int (t - t_a) e^{-j k w t} dt = 2 j e^{-j k w t_a} / (k w).
    auto means = [&](double lo, double hi, double& um, double& ym) {
      um = ym = 0.0;
      for (Eigen::Index i = interval_at(t, lo); i < ib; ++i) {
        const double a = std::max(lo, t(i)), b = std::min(hi, t(i + 1));
        if (!(b > a)) continue;
        um += u(i) * (b - a);
        ym += 0.5 * (b - a) * (yat(a) + yat(b));
      }
      um /= hi - lo;
      ym /= hi - lo;
    };
    double u_first, y_first, u_last, y_last;
    means(ta, ta + r.period, u_first, y_first);
    means(tb - r.period, tb, u_last, y_last);
    r.mean_drift = y_last - y_first;
    const double span = tb - ta - r.period;
    const double bu = (u_last - u_first) / span, by = (y_last - y_first) / span;
    for (int k = 1; o.detrend && k <= K; ++k) {
      const cd f = cd(0.0, 2.0) * std::polar(1.0, -k * w * ta) / (k * w);
      U(k) -= bu * f;
      Y(k) -= by * f;
    }
  }
  r.u_harmonics = U;
  r.y_harmonics = Y;
  r.u_amplitude = 0.5 * (umax - umin);
  if (!(std::abs(U(1)) > 1e-9 * std::max(1.0, r.u_amplitude))) {
    r.message = "the input has no first harmonic at the oscillation frequency";
    return r;
  }
  r.g = Y(1) / U(1);
  r.distortion = K >= 2 ? Y.tail(K - 1).norm() / std::abs(Y(1)) : 0.0;
  r.u_distortion = K >= 2 ? U.tail(K - 1).norm() / std::abs(U(1)) : 0.0;
  r.noise_level = noise_from_residuals(t, y, std::max<Eigen::Index>(ia, 1), ib);
  r.success = true;
  r.message = "sustained oscillation: " + std::to_string(count) + " periods of " + fmt(r.period) + " s";
  return r;
}

RelayExperimentResult run_relay_experiment(SampleSource& source, const RelayParameters& relay,
                                           const RelayExperimentOptions& o) {
  validate_relay(relay);
  validate_cycle_options(o.cycle);
  const double dt = source.dt();
  require_positive(dt, "dt");
  require_positive(o.t_max, "t_max");
  require_finite(o.u0, "u0");
  if (!std::isnan(o.reference)) require_finite(o.reference, "reference");
  if (o.baseline_samples < 1) {
    throw std::invalid_argument("baseline_samples must be >= 1, got " + std::to_string(o.baseline_samples));
  }
  if (o.sign != 1 && o.sign != -1 && o.sign != 0) {
    throw std::invalid_argument("sign must be 1, -1 or 0 (auto), got " + std::to_string(o.sign));
  }
  if (!(o.auto_threshold >= 0.0)) throw std::invalid_argument("auto_threshold must be >= 0");
  if (!(o.y_min < o.y_max)) throw std::invalid_argument("y_min must be < y_max");
  if (!(o.u_min < o.u_max)) throw std::invalid_argument("u_min must be < u_max");
  if (o.max_switches < 4) throw std::invalid_argument("max_switches must be >= 4");
  if (o.min_samples_per_period < 4) {
    throw std::invalid_argument("min_samples_per_period must be >= 4, got " +
                                std::to_string(o.min_samples_per_period));
  }
  const double n_max_d = std::ceil(o.t_max / dt) + o.baseline_samples;
  if (n_max_d > 5e7) throw std::invalid_argument("t_max / dt must be <= 5e7 samples");
  const auto n_max = static_cast<Eigen::Index>(n_max_d);

  RelayExperimentResult res;
  res.relay = relay;
  res.dt = dt;
  res.u0 = o.u0;
  res.sign = o.sign;
  Relay block(relay, dt);
  std::vector<double> us, ys, ts;
  us.reserve(static_cast<std::size_t>(std::min<Eigen::Index>(n_max, 1 << 22)));
  ys.reserve(us.capacity());
  ts.reserve(us.capacity());
  double t_first = 0.0;  // source time of the first sample

  auto finish = [&](bool ok, const std::string& msg) {
    res.success = ok;
    res.message = msg;
    res.t = Eigen::Map<Eigen::VectorXd>(ts.data(), static_cast<Eigen::Index>(ts.size()));
    res.y = Eigen::Map<Eigen::VectorXd>(ys.data(), static_cast<Eigen::Index>(ys.size())).array() - res.reference;
    us.resize(ys.size(), us.empty() ? o.u0 : us.back());
    res.u = Eigen::Map<Eigen::VectorXd>(us.data(), static_cast<Eigen::Index>(us.size())).array() - o.u0;
    return res;
  };
  auto measure = [&](double u, std::string& err) {
    try {
      const double y = source.step(u);
      const double nominal = static_cast<double>(ts.size()) * dt;
      const double st = source.time();
      if (ts.empty() && std::isfinite(st)) t_first = st;
      double t = std::isnan(st) ? nominal : st - t_first;
      if (!std::isfinite(t) || (!ts.empty() && !(t > ts.back()))) {
        err = "the source's sample time " + fmt(st) + " does not follow the previous sample's (" +
              (ts.empty() ? std::string("none") : fmt(ts.back() + t_first)) + "): a device restart?";
        return false;
      }
      if (!std::isfinite(y)) {
        err = "the source returned a non-finite output at t = " + fmt(t);
        return false;
      }
      ts.push_back(t);
      ys.push_back(y);
      if (y < o.y_min || y > o.y_max) {
        err = "saturation: the output " + fmt(y) + " left [" + fmt(o.y_min) + ", " + fmt(o.y_max) + "] at t = " +
              fmt(t);
        return false;
      }
      return true;
    } catch (const std::runtime_error& e) {
      // numerical failure of a simulated source; other exceptions (a device fault, an
      // interrupt, misuse) propagate to the caller
      err = std::string("the source failed: ") + e.what();
      return false;
    }
  };

  std::string err;
  for (int i = 0; i < o.baseline_samples; ++i) {
    if (i > 0) us.push_back(o.u0);
    if (!measure(o.u0, err)) {
      res.reference = std::isnan(o.reference) ? 0.0 : o.reference;
      return finish(false, err);
    }
  }
  double mean = 0.0, var = 0.0;
  for (double y : ys) mean += y;
  mean /= static_cast<double>(ys.size());
  for (double y : ys) var += (y - mean) * (y - mean);
  const double base_sd = ys.size() > 1 ? std::sqrt(var / static_cast<double>(ys.size() - 1)) : 0.0;
  res.reference = std::isnan(o.reference) ? mean : o.reference;
  int sign = o.sign;
  const double threshold = o.auto_threshold > 0.0 ? o.auto_threshold : std::max(1e-9, 5.0 * base_sd);

  const double levels[] = {relay.bias + relay.amplitude + relay.integral_amplitude,
                           relay.bias - relay.amplitude - relay.integral_amplitude};
  for (double l : levels) {
    if (o.u0 + l > o.u_max || o.u0 + l < o.u_min) {
      res.reference = std::isnan(o.reference) ? mean : o.reference;
      return finish(false, "saturation: the relay level u0 + " + fmt(l) + " = " + fmt(o.u0 + l) +
                               " is outside the input limits [" + fmt(o.u_min) + ", " + fmt(o.u_max) + "]");
    }
  }

  long switches = 0, checked_switches = 0;
  Eigen::Index last_check = 0;
  double u_prev = o.u0;
  LimitCycleOptions quick = o.cycle;
  quick.n_harmonics = 1;
  while (static_cast<Eigen::Index>(ys.size()) < n_max) {
    const double y = ys.back();
    if (sign == 0 && std::abs(y - res.reference) > threshold) sign = y > res.reference ? 1 : -1;
    const double e = sign == 0 ? 0.0 : sign * (res.reference - y);
    const double u = o.u0 + block.update(e);
    us.push_back(u);
    if (u != u_prev && us.size() > static_cast<std::size_t>(o.baseline_samples)) ++switches;
    u_prev = u;
    if (switches > o.max_switches) {
      res.n_switches = switches;
      res.sign = sign;
      return finish(false, "chattering: more than " + std::to_string(o.max_switches) +
                               " relay switches (noise? add hysteresis)");
    }
    if (!measure(u, err)) {
      res.n_switches = switches;
      res.sign = sign;
      return finish(false, err);
    }
    const auto n = static_cast<Eigen::Index>(ys.size());
    if (sign != 0 && switches - checked_switches >= 2 && n - last_check >= std::max<Eigen::Index>(20, n / 50)) {
      checked_switches = switches;
      last_check = n;
      Eigen::Map<const Eigen::VectorXd> ym(ys.data(), n - 1);
      Eigen::Map<const Eigen::VectorXd> um(us.data(), n - 1);
      Eigen::Map<const Eigen::VectorXd> tm(ts.data(), n - 1);
      const LimitCycle q = analyze_limit_cycle(tm, um, ym, quick);
      if (q.success) break;
    }
  }
  res.n_switches = switches;
  res.sign = sign;
  finish(false, "");
  if (sign == 0) {
    return finish(false, "gain direction not detected: the output never moved by more than " + fmt(threshold) +
                             " within t_max");
  }
  res.cycle = analyze_limit_cycle(res.t, res.u, res.y, o.cycle);
  if (!res.cycle.success) {
    std::string why = res.cycle.message;
    if (switches == 0) why = "no oscillation: the relay never switched (" + why + ")";
    return finish(false, "time limit t_max = " + fmt(o.t_max) + " s reached: " + why);
  }
  const LimitCycle& cy = res.cycle;
  const Eigen::Index n_rec = res.t.size();
  const double mean_dt = n_rec > 1 ? (res.t(n_rec - 1) - res.t(0)) / static_cast<double>(n_rec - 1) : dt;
  const double per_period = cy.period / mean_dt;
  if (per_period < o.min_samples_per_period) {
    const double dt_use = cy.period / o.min_samples_per_period;
    std::string why = "the limit cycle has " + fmt(per_period) + " samples per period (period " + fmt(cy.period) +
                      " s at dt " + fmt(mean_dt) + " s), fewer than min_samples_per_period = " +
                      std::to_string(o.min_samples_per_period) + ": ";
    if (per_period < 5.0) {
      why += "a cycle of a few samples is set by the sampling (the relay switches every sample or two), not by "
             "the plant, and its harmonics are not the plant's; ";
    } else {
      why += "the relay switches only on the sample grid, which shifts the cycle and its harmonics; ";
    }
    why += "use dt <= " + fmt(dt_use) + " s (the period / " + std::to_string(o.min_samples_per_period) +
           "); if the period shrinks with dt, the loop has no oscillation of its own (add hysteresis or a delay "
           "to the relay)";
    return finish(false, why);
  }
  if (std::abs(cy.u_harmonics(0)) > 1e-6 * cy.u_amplitude) {
    res.shen_gain = std::real(cy.y_harmonics(0)) / std::real(cy.u_harmonics(0));  // eq. 3.69
  }
  RelayParameters df_relay = relay;
  try {
    res.df_estimate = -1.0 / (static_cast<double>(sign) * describing_function(relay, cy.amplitude, cy.omega));
    res.df_phase = describing_function_phase(relay, cy.amplitude, cy.omega);
  } catch (const std::domain_error&) {
    df_relay.hysteresis = 0.0;
    if (df_relay.kind == RelayKind::hysteresis) df_relay.kind = RelayKind::ideal;
    res.df_estimate = -1.0 / (static_cast<double>(sign) * describing_function(df_relay, cy.amplitude, cy.omega));
    res.df_phase = describing_function_phase(df_relay, cy.amplitude, cy.omega);
  }
  return finish(true, cy.message);
}

}  // namespace fracpp
