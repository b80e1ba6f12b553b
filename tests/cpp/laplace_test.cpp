// Inverse Laplace transforms against closed forms (and a Mittag-Leffler series reference).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <stdexcept>

#include <Eigen/Core>

#include "fracpp/lti/laplace.hpp"

namespace {

using cd = std::complex<double>;
using fracpp::FoRational;
using fracpp::InverseLaplaceMethod;
using fracpp::invert_laplace;
const double kPi = std::acos(-1.0);

Eigen::VectorXd grid(double t0, double t1, int n) { return Eigen::VectorXd::LinSpaced(n, t0, t1); }
Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) x(i++) = d;
  return x;
}

// e^t erfc(sqrt t) through the continued-fraction-free asymptotic-safe form erfc from <cmath>
// (fine for t <= 10: e^10 erfc(3.16) has no overflow).
double exp_erfc(double t) { return std::exp(t) * std::erfc(std::sqrt(t)); }

// Power series of the step response of 1 / (0.8 s^2.2 + 0.5 s^0.9 + 1): with
// y = sum_k (-1)^k / 0.8^{k+1} sum_j C(k, j) 0.5^j t^{2.2(k+1) - 0.9 j} / Gamma(2.2(k+1) - 0.9 j + 1)
// (expansion of 1/(s (0.8 s^2.2 (1 + (0.5 s^0.9 + 1)/(0.8 s^2.2))))) evaluated in long double.
long double series_22(double t) {
  long double sum = 0.0L;
  for (int k = 0; k < 120; ++k) {
    long double binom = 1.0L;
    for (int j = 0; j <= k; ++j) {
      if (j > 0) binom = binom * (k - j + 1) / j;
      const long double e = 2.2L * (k + 1) - 0.9L * j;
      // (0.5 s^0.9)^j * 1^(k-j) / (0.8 s^2.2)^(k+1) / s  ->  t^e / Gamma(e + 1)
      const long double term = binom * std::pow(0.5L, j) / std::pow(0.8L, k + 1) *
                               std::exp(e * std::log(static_cast<long double>(t)) - std::lgamma(e + 1.0L));
      sum += (k % 2 == 0 ? 1.0L : -1.0L) * term;
    }
  }
  return sum;
}

TEST(InverseLaplace, FirstOrderPoleBothMethods) {
  const auto F = [](cd s) { return 1.0 / (s + 2.0); };
  const Eigen::VectorXd t = grid(0.05, 10.0, 200);
  for (auto m : {InverseLaplaceMethod::talbot, InverseLaplaceMethod::dehoog}) {
    const auto r = invert_laplace(F, t, m, m == InverseLaplaceMethod::talbot ? std::vector<cd>{cd(-2.0)} : std::vector<cd>{});
    double err = 0.0;
    for (Eigen::Index i = 0; i < t.size(); ++i) err = std::max(err, std::abs(r.f(i) - std::exp(-2.0 * t(i))));
    EXPECT_LT(err, m == InverseLaplaceMethod::talbot ? 1e-11 : 1e-8) << static_cast<int>(m);
    EXPECT_TRUE(r.success) << r.message;
  }
}

TEST(InverseLaplace, HalfOrderIntegratorAndPowerLaw) {
  const Eigen::VectorXd t = grid(0.05, 10.0, 200);
  for (double alpha : {0.5, 0.3, 1.7}) {
    const auto F = [alpha](cd s) { return std::pow(s, -alpha); };
    for (auto m : {InverseLaplaceMethod::talbot, InverseLaplaceMethod::dehoog}) {
      const auto r = invert_laplace(F, t, m);
      double err = 0.0;
      for (Eigen::Index i = 0; i < t.size(); ++i) {
        const double exact = std::pow(t(i), alpha - 1.0) / std::tgamma(alpha);
        err = std::max(err, std::abs(r.f(i) - exact) / std::max(1.0, std::abs(exact)));
      }
      EXPECT_LT(err, m == InverseLaplaceMethod::talbot ? 1e-11 : 1e-7) << alpha << " " << static_cast<int>(m);
    }
  }
}

TEST(InverseLaplace, HalfOrderPoleMatchesErfcClosedForm) {
  // 1 / (s^0.5 + 1)  <->  1 / sqrt(pi t) - e^t erfc(sqrt t)
  const FoRational G(vec({1.0}), vec({0.0}), vec({1.0, 1.0}), vec({0.5, 0.0}), 0);
  const Eigen::VectorXd t = grid(0.05, 10.0, 200);
  for (auto m : {InverseLaplaceMethod::talbot, InverseLaplaceMethod::dehoog}) {
    const auto r = invert_laplace(G, t, m);
    double err = 0.0;
    for (Eigen::Index i = 0; i < t.size(); ++i) {
      err = std::max(err, std::abs(r.f(i) - (1.0 / std::sqrt(kPi * t(i)) - exp_erfc(t(i)))));
    }
    EXPECT_LT(err, m == InverseLaplaceMethod::talbot ? 1e-11 : 1e-7);
  }
}

TEST(InverseLaplace, StepOfOrder22SystemMatchesSeriesAndPublishedValues) {
  // Step response of 1 / (0.8 s^2.2 + 0.5 s^0.9 + 1): lightly damped first-sheet pole pair.
  const FoRational G(vec({1.0}), vec({0.0}), vec({0.8, 0.5, 1.0}), vec({2.2, 0.9, 0.0}), 1);
  const Eigen::VectorXd t = vec({0.0, 1.0, 2.0, 5.0, 10.0});
  const double published[] = {0.0, 0.423976252450147, 1.26928390160689, 0.585082992742685, 0.820332518587934};
  const auto r = invert_laplace(G, t, InverseLaplaceMethod::talbot);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.poles.size(), 1);  // one per conjugate pair
  for (Eigen::Index i = 0; i < t.size(); ++i) EXPECT_NEAR(r.f(i), published[i], 1e-12) << t(i);
  for (double ti : {0.5, 1.0, 2.0, 3.0}) {
    const auto ri = invert_laplace(G, vec({ti}), InverseLaplaceMethod::talbot);
    EXPECT_NEAR(ri.f(0), static_cast<double>(series_22(ti)), 1e-10) << ti;
  }
  const auto d = invert_laplace(G, t.tail(4), InverseLaplaceMethod::dehoog);
  for (Eigen::Index i = 0; i < 4; ++i) EXPECT_NEAR(d.f(i), published[i + 1], 1e-6);
}

TEST(InverseLaplace, UnstablePoleIsExact) {
  // 1 / (s^0.5 - 2): first-sheet pole at s = 4; f = 1/sqrt(pi t) + 2 e^{4t} erfc(-2 sqrt t).
  const FoRational G(vec({1.0}), vec({0.0}), vec({1.0, -2.0}), vec({0.5, 0.0}), 0);
  const Eigen::VectorXd t = vec({0.1, 0.5, 1.0, 2.0});
  const auto r = invert_laplace(G, t, InverseLaplaceMethod::talbot);
  ASSERT_EQ(r.poles.size(), 1);
  EXPECT_NEAR(r.poles(0).real(), 4.0, 1e-12);
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    const double exact = 1.0 / std::sqrt(kPi * t(i)) + 2.0 * std::exp(4.0 * t(i)) * std::erfc(-2.0 * std::sqrt(t(i)));
    EXPECT_NEAR(r.f(i) / exact, 1.0, 1e-11) << t(i);
  }
}

TEST(InverseLaplace, CallableWithPolesMatchesDampedOscillation) {
  // 1 / ((s + 0.1)^2 + 4) <-> e^{-0.1 t} sin(2t) / 2; the poles sit right of the contour at large t.
  const auto F = [](cd s) { return 1.0 / ((s + 0.1) * (s + 0.1) + 4.0); };
  const Eigen::VectorXd t = grid(0.1, 30.0, 100);
  const auto r = invert_laplace(F, t, InverseLaplaceMethod::talbot, {cd(-0.1, 2.0)});
  for (Eigen::Index i = 0; i < t.size(); ++i) EXPECT_NEAR(r.f(i), std::exp(-0.1 * t(i)) * std::sin(2 * t(i)) / 2, 1e-10);
  // Without the pole the contour misses it at late times, and the estimate says so.
  const auto bad = invert_laplace(F, t, InverseLaplaceMethod::talbot);
  EXPECT_FALSE(bad.success);
}

TEST(FirstSheetPoles, CommensurateAndIrrationalOrders) {
  // 1 / (s^2.6 + s^1.3 + 1): one conjugate pair on the first sheet (dissertation table 2.2).
  const auto p = fracpp::first_sheet_poles(vec({1.0, 1.0, 1.0}), vec({2.6, 1.3, 0.0}));
  ASSERT_EQ(p.size(), 2);
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    const cd s = p(i);
    EXPECT_LT(std::abs(std::pow(s, 2.6) + std::pow(s, 1.3) + 1.0), 1e-12);
  }
  // s^1.5 + 1 is stable, s^0.5 + 1 has no first-sheet root.
  EXPECT_EQ(fracpp::first_sheet_poles(vec({1.0, 1.0}), vec({0.5, 0.0})).size(), 0);
  const double r2 = std::sqrt(2.0), r5 = std::sqrt(5.0);
  const auto q = fracpp::first_sheet_poles(vec({1.0, 3.0, 1.0}), vec({r5, r2, 0.0}));
  ASSERT_EQ(q.size(), 2);
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    EXPECT_LT(std::abs(std::pow(q(i), r5) + 3.0 * std::pow(q(i), r2) + 1.0), 1e-12);
  }
}

TEST(FoRational, InitialValueTheorem) {
  // step of 1/(s+1): 0; step of (2s+1)/(s+1): 2; impulse of 1/sqrt(s): inf
  EXPECT_EQ(FoRational(vec({1.0}), vec({0.0}), vec({1.0, 1.0}), vec({1.0, 0.0}), 1).initial_value(), 0.0);
  EXPECT_DOUBLE_EQ(FoRational(vec({2.0, 1.0}), vec({1.0, 0.0}), vec({1.0, 1.0}), vec({1.0, 0.0}), 1).initial_value(), 2.0);
  EXPECT_TRUE(std::isinf(FoRational(vec({1.0}), vec({0.0}), vec({1.0}), vec({0.5}), 0).initial_value()));
}

TEST(InverseLaplace, RejectsBadTimes) {
  const auto F = [](cd s) { return 1.0 / s; };
  EXPECT_THROW(invert_laplace(F, vec({1.0, -1.0})), std::invalid_argument);
  EXPECT_THROW(invert_laplace(F, vec({0.0})), std::invalid_argument);
  EXPECT_THROW(invert_laplace(F, vec({std::nan("")})), std::invalid_argument);
  EXPECT_THROW(invert_laplace(F, Eigen::VectorXd(0)), std::invalid_argument);
  const FoRational G(vec({1.0}), vec({0.0}), vec({1.0, 1.0}), vec({1.0, 0.0}), 1);
  EXPECT_THROW(invert_laplace(G, vec({-0.5})), std::invalid_argument);
  EXPECT_THROW(FoRational(vec({1.0}), vec({0.0, 1.0}), vec({1.0}), vec({1.0}), 0), std::invalid_argument);
}

}  // namespace

namespace {
TEST(InverseLaplace, DeHoogFlagsLightlyDampedOscillationAtLateTimes) {
  // 1/(s^2 + 0.01 s + 1): many oscillations per de Hoog period at t = 50, 100; talbot subtracts the
  // poles and stays exact, dehoog must at least say it is not accurate.
  const FoRational G(vec({1.0}), vec({0.0}), vec({1.0, 0.01, 1.0}), vec({2.0, 1.0, 0.0}), 0);
  const Eigen::VectorXd t = vec({50.0, 100.0});
  const double wd = std::sqrt(1.0 - 0.005 * 0.005);
  const auto r = invert_laplace(G, t, InverseLaplaceMethod::talbot);
  for (Eigen::Index i = 0; i < 2; ++i) EXPECT_NEAR(r.f(i), std::exp(-0.005 * t(i)) * std::sin(wd * t(i)) / wd, 1e-12);
  const auto d = invert_laplace(G, t, InverseLaplaceMethod::dehoog);
  EXPECT_FALSE(d.success) << d.message;
}
}  // namespace

namespace {
TEST(InverseLaplace, RepeatedComplexPairIsSubtractedExactly) {
  // 1 / ((s + 0.1)^2 + 1)^2  <->  e^{-0.1 t} (sin t - t cos t) / 2; double poles right of the
  // contour at late times.
  const FoRational G(vec({1.0}), vec({0.0}), vec({1.0201, 0.404, 2.06, 0.4, 1.0}), vec({0.0, 1.0, 2.0, 3.0, 4.0}), 0);
  const Eigen::VectorXd t = vec({1.0, 5.0, 20.0, 40.0, 60.0});
  const auto r = invert_laplace(G, t, InverseLaplaceMethod::talbot);
  EXPECT_TRUE(r.success) << r.message;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(r.f(i), std::exp(-0.1 * t(i)) * (std::sin(t(i)) - t(i) * std::cos(t(i))) / 2, 1e-9) << t(i);
  }
}
}  // namespace

namespace {
TEST(InverseLaplace, TripleRealPoleStep) {
  // step of 1 / (s + 1)^3  <->  1 - e^{-t} (1 + t + t^2 / 2)
  const FoRational G(vec({1.0}), vec({0.0}), vec({1.0, 3.0, 3.0, 1.0}), vec({0.0, 1.0, 2.0, 3.0}), 1);
  const Eigen::VectorXd t = vec({0.5, 1.0, 5.0, 20.0, 60.0, 200.0});
  const auto r = invert_laplace(G, t, InverseLaplaceMethod::talbot);
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(r.f(i), 1.0 - std::exp(-t(i)) * (1.0 + t(i) + t(i) * t(i) / 2.0), 1e-9) << t(i);
  }
}
}  // namespace

TEST(InverseLaplaceFourier, DelayedThirdOrderStepMatchesClosedForm) {
  // e^{-s} / (s (s + 1)^3): f(t) = 1 - e^{-u} (1 + u + u^2 / 2), u = t - 1 > 0, and 0 before; the
  // kink at t = 1 (f ~ u^3 / 6) is what a Fourier series on the Bromwich line has to resolve.
  const Eigen::VectorXd t = grid(0.05, 30.0, 120);
  const fracpp::FourierInversion r = fracpp::invert_laplace_fourier(
      [](cd s) { return std::exp(-s) / (s * std::pow(s + 1.0, 3)); }, t);
  ASSERT_TRUE(r.success) << r.message;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    const double u = t(i) - 1.0;
    const double f = u > 0.0 ? 1.0 - std::exp(-u) * (1.0 + u + 0.5 * u * u) : 0.0;
    EXPECT_NEAR(r.f(i), f, 1e-8) << t(i);
    EXPECT_LE(std::abs(r.f(i) - f), r.error_estimate(i) + 1e-12) << t(i);
  }
  EXPECT_DOUBLE_EQ(r.half_period, 4.0 * 30.0);
  EXPECT_DOUBLE_EQ(r.abscissa, 32.0 / (2.0 * 120.0));
}

TEST(InverseLaplaceFourier, EstimateBoundsTheErrorWhenTooFewTerms) {
  // e^{-s} / (s (s + 1)): f = 1 - e^{-(t - 1)} after 1, a kink of f' (terms fall like k^-2): 512
  // terms are not enough for 1e-8, and the estimate says so and still bounds the error.
  const Eigen::VectorXd t = grid(0.1, 20.0, 60);
  fracpp::FourierInversionOptions opt;
  opt.min_terms = opt.max_terms = 512;
  const fracpp::FourierInversion r =
      fracpp::invert_laplace_fourier([](cd s) { return std::exp(-s) / (s * (s + 1.0)); }, t, opt);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.terms, 512);
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    const double f = t(i) > 1.0 ? 1.0 - std::exp(-(t(i) - 1.0)) : 0.0;
    EXPECT_LE(std::abs(r.f(i) - f), r.error_estimate(i)) << t(i);
  }
}

TEST(InverseLaplaceFourier, RejectsBadInput) {
  auto F = [](cd s) { return 1.0 / (s + 1.0); };
  EXPECT_THROW(fracpp::invert_laplace_fourier(F, vec({1.0, 0.0})), std::invalid_argument);
  fracpp::FourierInversionOptions opt;
  opt.damping = 0.5;
  EXPECT_THROW(fracpp::invert_laplace_fourier(F, vec({1.0}), opt), std::domain_error);
  opt = {};
  opt.min_terms = 8;
  opt.max_terms = 4;
  EXPECT_THROW(fracpp::invert_laplace_fourier(F, vec({1.0}), opt), std::invalid_argument);
  EXPECT_THROW(fracpp::invert_laplace_fourier(nullptr, vec({1.0})), std::invalid_argument);
}
