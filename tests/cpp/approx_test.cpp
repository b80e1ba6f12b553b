#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <new>
#include <random>
#include <stdexcept>
#include <string>

#include "fracpp/approx/continuous.hpp"
#include "fracpp/approx/discrete.hpp"
#include "fracpp/approx/filter.hpp"

#include "allocation_counter.hpp"
#include "error_message.hpp"

namespace {
using fracpp::CfeRule;
constexpr double kPi = 3.14159265358979323846;

Eigen::VectorXd logspace(double lo, double hi, int n) {
  Eigen::VectorXd w(n);
  for (int i = 0; i < n; ++i) w(i) = lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
  return w;
}

using fracpp_test::message_of;
}  // namespace

TEST(Oustaloup, MatchesPublishedFomconCheckValues) {
  // Issue 2 / FOMCON convention: alpha = 0.5, N = 2, band [0.01, 100].
  const fracpp::Zpk g = fracpp::oustaloup(0.5, 0.01, 100.0, 2);
  const double zeros[] = {0.01584893192, 0.1, 0.6309573445, 3.981071706, 25.11886432};
  const double poles[] = {0.03981071706, 0.2511886432, 1.584893192, 10.0, 63.09573445};
  ASSERT_EQ(g.zeros().size(), 5);
  ASSERT_EQ(g.poles().size(), 5);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(g.zeros()(i).real(), -zeros[i], 1e-9 * zeros[i]);
    EXPECT_EQ(g.zeros()(i).imag(), 0.0);
    EXPECT_NEAR(g.poles()(i).real(), -poles[i], 1e-9 * poles[i]);
  }
  EXPECT_NEAR(g.gain(), 10.0, 1e-12);
  Eigen::VectorXd w(1);
  w << 1.0;
  EXPECT_NEAR(g.phase(w)(0) * 180.0 / kPi, 45.02266839, 1e-8);
  EXPECT_NEAR(std::arg(g.frequency_response(w)(0)) * 180.0 / kPi, 45.02266839, 1e-8);
}

TEST(Oustaloup, MidBandErrorWithinRippleForSeveralOrders) {
  // 11 zero/pole pairs over 6 decades (0.55 decade apart): the ripple of the recursive
  // distribution is about 0.01 dB and 0.1 degree. Two decades inside the band the missing
  // roots beyond the edges still shift the phase by about alpha (omega_b/w + w/omega_h) rad,
  // i.e. 0.57 |alpha| degrees at w = 0.1 and 10.
  const Eigen::VectorXd w = logspace(0.1, 10.0, 301);
  for (double alpha : {0.5, -0.5, 0.25, 0.9, -0.8}) {
    const auto e = fracpp::approximation_error(fracpp::oustaloup(alpha, 1e-3, 1e3, 5), alpha, w);
    EXPECT_LT(e.max_abs_magnitude_db, 0.02) << "alpha " << alpha;
    EXPECT_LT(e.max_abs_phase_deg, 0.1 + 0.6 * std::abs(alpha)) << "alpha " << alpha;
  }
  // The ripple shrinks quickly with the order: N = 2 over the same band is far worse.
  const auto coarse = fracpp::approximation_error(fracpp::oustaloup(0.5, 1e-3, 1e3, 2), 0.5, w);
  EXPECT_GT(coarse.max_abs_magnitude_db, 0.1);
}

TEST(Oustaloup, IntegerPartIsSplitOffAsOriginRoots) {
  const fracpp::Zpk g = fracpp::oustaloup(1.5, 1e-3, 1e3, 5);
  EXPECT_EQ(g.zeros().size(), 13);  // s^2 s^-0.5: 11 + two at the origin
  EXPECT_EQ(g.poles().size(), 11);
  const auto e = fracpp::approximation_error(g, 1.5, logspace(0.1, 10.0, 101));
  EXPECT_LT(e.max_abs_magnitude_db, 0.02);
  EXPECT_LT(e.max_abs_phase_deg, 0.4);
  const fracpp::Zpk gi = fracpp::oustaloup(-2.3, 1e-3, 1e3, 5);
  EXPECT_EQ(gi.poles().size(), 13);
  EXPECT_LT(fracpp::approximation_error(gi, -2.3, logspace(0.1, 10.0, 101)).max_abs_phase_deg, 0.3);  // fraction -0.3
  EXPECT_TRUE(std::isinf(gi.dc_gain()));
}

TEST(RefinedOustaloup, EqualsThePublishedFormulaAndHasAFlatPhase) {
  // Xue, Zhao & Chen 2006, evaluated term by term at a few points of the imaginary axis.
  const double b = 10.0, d = 9.0, wb = 1e-3, wh = 1e3;
  const int n = 5;
  for (double alpha : {0.5, 0.3, 0.8}) {
    const fracpp::Zpk g = fracpp::refined_oustaloup(alpha, wb, wh, n);
    for (double w : {1e-2, 0.3, 1.0, 7.0, 100.0}) {
      const std::complex<double> s(0.0, w);
      std::complex<double> expected = std::pow(d * wh / b, alpha) * (d * s * s + b * wh * s) /
                                      (d * (1.0 - alpha) * s * s + b * wh * s + d * alpha);
      for (int k = -n; k <= n; ++k) {
        expected *= (s + std::pow(d * wb / b, (alpha - 2.0 * k) / (2 * n + 1))) /
                    (s + std::pow(b * wh / d, (alpha + 2.0 * k) / (2 * n + 1)));
      }
      EXPECT_LT(std::abs(g.evaluate(s) / expected - 1.0), 1e-12) << alpha << " " << w;
    }
    const auto e = fracpp::approximation_error(g, alpha, logspace(0.01, 100.0, 301));
    EXPECT_LT(e.max_abs_phase_deg, 0.3) << "alpha " << alpha;
  }
  const fracpp::Zpk gi = fracpp::refined_oustaloup(-0.5, wb, wh, n);
  EXPECT_LT(fracpp::approximation_error(gi, -0.5, logspace(0.1, 10.0, 101)).max_abs_phase_deg, 0.3);
  EXPECT_TRUE(fracpp::refined_oustaloup(0.5, wb, wh, n).is_stable());
}

TEST(Matsuda, InterpolatesTheGainAtTheSampleFrequencies) {
  // Thiele interpolation: G(w_k) = w_k^alpha exactly at the 2N+1 real points w_k.
  const int order = 4;
  const double wb = 0.01, wh = 100.0, alpha = 0.5;
  const fracpp::Zpk g = fracpp::matsuda(alpha, wb, wh, order);
  EXPECT_EQ(g.zeros().size(), order);
  EXPECT_EQ(g.poles().size(), order);
  for (int k = 0; k <= 2 * order; ++k) {
    const double wk = wb * std::pow(wh / wb, k / (2.0 * order));
    const std::complex<double> v = g.evaluate(std::complex<double>(wk, 0.0));
    EXPECT_NEAR(v.real(), std::pow(wk, alpha), 1e-9 * std::pow(wk, alpha)) << "k " << k;
    EXPECT_NEAR(v.imag(), 0.0, 1e-12);
  }
  EXPECT_TRUE(g.is_stable());
  EXPECT_TRUE(g.is_minimum_phase());
  const auto e = fracpp::approximation_error(fracpp::matsuda(alpha, wb, wh, 6), alpha, logspace(0.1, 10.0, 201));
  EXPECT_LT(e.max_abs_magnitude_db, 0.1);
  EXPECT_LT(e.max_abs_phase_deg, 1.0);
}

TEST(Carlson, FirstIterationIsTheClosedForm) {
  // q = 2, H_0 = 1: H_1 = (3 s + 1)/(s + 3).
  const fracpp::Zpk g = fracpp::carlson(0.5, 1);
  ASSERT_EQ(g.zeros().size(), 1);
  EXPECT_NEAR(g.zeros()(0).real(), -1.0 / 3.0, 1e-14);
  EXPECT_NEAR(g.poles()(0).real(), -3.0, 1e-14);
  EXPECT_NEAR(g.gain(), 3.0, 1e-14);
  // Newton converges quadratically around omega_c = 1: three iterations are exact to 1e-3 dB on
  // a decade either side, and centring at omega_c moves the band.
  const auto e = fracpp::approximation_error(fracpp::carlson(0.5, 3), 0.5, logspace(0.1, 10.0, 201));
  EXPECT_LT(e.max_abs_magnitude_db, 1e-3);
  EXPECT_LT(e.max_abs_phase_deg, 1e-3);
  const auto e2 = fracpp::approximation_error(fracpp::carlson(-1.0 / 3.0, 2, 100.0), -1.0 / 3.0, logspace(30.0, 300.0, 51));
  EXPECT_LT(e2.max_abs_magnitude_db, 0.2);
  EXPECT_LT(e2.max_abs_phase_deg, 2.0);
}

TEST(Zpk, StateSpaceRealizationHasTheSameFrequencyResponse) {
  const Eigen::VectorXd w = logspace(1e-3, 1e3, 61);
  for (const fracpp::Zpk& g : {fracpp::oustaloup(0.5, 1e-2, 1e2, 3), fracpp::matsuda(-0.4, 1e-2, 1e2, 4),
                               fracpp::carlson(0.5, 2), fracpp::refined_oustaloup(0.7, 1e-2, 1e2, 2)}) {
    const fracpp::StateSpace ss = g.to_state_space();
    const Eigen::Index n = ss.A.rows();
    EXPECT_EQ(n, g.poles().size());
    const Eigen::VectorXcd h = g.frequency_response(w);
    for (Eigen::Index i = 0; i < w.size(); ++i) {
      const Eigen::MatrixXcd M = std::complex<double>(0.0, w(i)) * Eigen::MatrixXcd::Identity(n, n) - ss.A.cast<std::complex<double>>();
      const std::complex<double> v = (ss.C.cast<std::complex<double>>() * M.partialPivLu().solve(ss.B.cast<std::complex<double>>()))(0, 0) + ss.D(0, 0);
      EXPECT_NEAR(std::abs(v - h(i)) / std::abs(h(i)), 0.0, 1e-10) << "w " << w(i);
    }
  }
  // Complex poles: a resonant second-order section.
  Eigen::VectorXcd z(1), p(2);
  z << -2.0;
  p << std::complex<double>(-0.1, 5.0), std::complex<double>(-0.1, -5.0);
  const fracpp::Zpk g(z, p, 3.0);
  const fracpp::StateSpace ss = g.to_state_space();
  const std::complex<double> s(0.0, 4.0);
  const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(2, 2) - ss.A.cast<std::complex<double>>();
  const std::complex<double> v = (ss.C.cast<std::complex<double>>() * M.inverse() * ss.B.cast<std::complex<double>>())(0, 0) + ss.D(0, 0);
  EXPECT_NEAR(std::abs(v - 3.0 * (s + 2.0) / ((s + 0.1) * (s + 0.1) + 25.0)), 0.0, 1e-12);
  EXPECT_NEAR(g.dc_gain(), 3.0 * 2.0 / (0.01 + 25.0), 1e-14);
}

TEST(Zpk, SeriesProductMultipliesTheResponses) {
  const fracpp::Zpk a = fracpp::oustaloup(0.5, 0.01, 100.0, 2), b = fracpp::carlson(-0.5, 2);
  const fracpp::Zpk ab = a * b * 2.0;
  EXPECT_EQ(ab.zeros().size(), a.zeros().size() + b.zeros().size());
  const std::complex<double> s(0.0, 3.0);
  EXPECT_NEAR(std::abs(ab.evaluate(s) - 2.0 * a.evaluate(s) * b.evaluate(s)), 0.0, 1e-13);
  EXPECT_THROW(a * INFINITY, std::invalid_argument);
}

TEST(Cfe, MatchesTheGeneratingFunctionRaisedToAlpha) {
  // The CFE approximates w(z^-1)^alpha; against the closed form of w^alpha its error is the
  // truncation error of the [n/n] approximant, which shrinks with n away from z = 1.
  const double dt = 1e-3, nyq = kPi / dt;
  const Eigen::VectorXd w = logspace(0.03 * nyq, 0.5 * nyq, 101);
  for (CfeRule rule : {CfeRule::euler, CfeRule::tustin, CfeRule::al_alaoui}) {
    const double scale = rule == CfeRule::euler ? 1.0 : rule == CfeRule::tustin ? 2.0 : 8.0 / 7.0;
    const double beta = rule == CfeRule::euler ? 0.0 : rule == CfeRule::tustin ? 1.0 : 1.0 / 7.0;
    for (double alpha : {0.5, -0.5, 0.3}) {
      const fracpp::DiscreteTf h = fracpp::cfe(alpha, dt, rule, 9);
      EXPECT_TRUE(h.is_stable());
      EXPECT_TRUE(h.is_minimum_phase());
      const Eigen::VectorXcd r = h.frequency_response(w);
      double worst = 0.0;
      for (Eigen::Index i = 0; i < w.size(); ++i) {
        const std::complex<double> x = std::polar(1.0, -w(i) * dt);
        const std::complex<double> exact = std::pow(scale / dt * (1.0 - x) / (1.0 + beta * x), alpha);
        worst = std::max(worst, std::abs(r(i) / exact - 1.0));
      }
      EXPECT_LT(worst, 0.02) << "rule " << static_cast<int>(rule) << " alpha " << alpha;
    }
  }
}

TEST(Cfe, TustinIsCloseToTheIdealOperatorInItsBand) {
  // Tustin's own phase is exact; its magnitude error is (tan(wT/2)/(wT/2))^alpha: at 0.3 Nyquist,
  // 20 * 0.5 * log10(tan(0.471)/0.471) = 0.32 dB.
  const double dt = 1e-3, nyq = kPi / dt;
  const auto e = fracpp::approximation_error(fracpp::cfe(0.5, dt, CfeRule::tustin, 9), 0.5, logspace(0.03 * nyq, 0.3 * nyq, 101));
  EXPECT_LT(e.max_abs_magnitude_db, 0.35);
  EXPECT_LT(e.max_abs_phase_deg, 0.5);
}

TEST(Cfe, StableAndMinimumPhaseForAllOrders) {
  for (CfeRule rule : {CfeRule::euler, CfeRule::tustin, CfeRule::al_alaoui})
    for (double alpha : {-0.9, -0.5, -0.1, 0.2, 0.5, 0.95})
      for (int n = 1; n <= fracpp::kMaxCfeOrder; ++n) {
        const fracpp::DiscreteTf h = fracpp::cfe(alpha, 0.01, rule, n);
        EXPECT_TRUE(h.is_stable() && h.is_minimum_phase()) << static_cast<int>(rule) << " " << alpha << " " << n;
      }
  const fracpp::DiscreteTf d = fracpp::cfe(1.0, 0.1, CfeRule::euler, 3);  // exact (1 - z^-1)/T
  EXPECT_EQ(d.num().size(), 2);
  EXPECT_DOUBLE_EQ(d.num()(0), 10.0);
  EXPECT_DOUBLE_EQ(d.num()(1), -10.0);
}

TEST(GlFir, TapsAreTheBinomialCoefficientsAndTheResponseMeetsTheTailBound) {
  const double dt = 0.01;
  for (double alpha : {0.5, -0.5, 1.3}) {
    const int length = 400;
    const fracpp::DiscreteTf h = fracpp::gl_fir(alpha, dt, length);
    ASSERT_TRUE(h.is_fir());
    ASSERT_EQ(h.num().size(), length);
    // (-1)^k binom(alpha, k) = Gamma(k - alpha) / (Gamma(-alpha) Gamma(k + 1)).
    for (int k : {1, 2, 7, 50, 399}) {
      const double exact = std::exp(std::lgamma(k - alpha) - std::lgamma(k + 1.0) - std::lgamma(-alpha)) *
                           std::copysign(1.0, std::tgamma(k - alpha)) * std::copysign(1.0, std::tgamma(-alpha)) *
                           std::pow(dt, -alpha);
      EXPECT_NEAR(h.num()(k), exact, 1e-12 * std::abs(exact)) << alpha << " " << k;
    }
    EXPECT_DOUBLE_EQ(h.num()(0), std::pow(dt, -alpha));
    // |H - ((1 - z^-1)/dt)^alpha| <= dt^-alpha sum_(k >= L) |w_k| (summed with the closed form).
    if (alpha < 0) continue;  // the tail of an integrator's weights is not summable
    double tail = 0.0;
    for (int k = length; k < 2000000; ++k)
      tail += std::exp(std::lgamma(k - alpha) - std::lgamma(k + 1.0) - std::lgamma(-alpha));
    tail *= std::pow(dt, -alpha);
    const Eigen::VectorXd w = logspace(1.0, 300.0, 41);
    const Eigen::VectorXcd r = h.frequency_response(w);
    for (Eigen::Index i = 0; i < w.size(); ++i) {
      const std::complex<double> exact = std::pow((1.0 - std::polar(1.0, -w(i) * dt)) / dt, alpha);
      EXPECT_LE(std::abs(r(i) - exact), tail * 1.05) << alpha << " " << w(i);
    }
  }
}

TEST(Irid, StableMinimumPhaseAndCloseToTheOperator) {
  // Impulse invariance aliases the spectrum, so the fit is good well below Nyquist only:
  // [0.003, 0.3] Nyquist within about 1 dB and 6 degrees for order >= 4.
  const double dt = 0.01, nyq = kPi / dt;
  const Eigen::VectorXd w = logspace(0.003 * nyq, 0.3 * nyq, 101);
  for (double alpha : {-0.9, -0.5, -0.2, 0.3, 0.5, 0.8}) {
    for (int order : {4, 6, 8}) {
      const fracpp::DiscreteTf h = fracpp::irid(alpha, dt, order);
      EXPECT_TRUE(h.is_stable()) << alpha << " " << order;
      EXPECT_TRUE(h.is_minimum_phase()) << alpha << " " << order;
      const auto e = fracpp::approximation_error(h, alpha, w);
      EXPECT_LT(e.max_abs_magnitude_db, 1.0) << alpha << " " << order;
      EXPECT_LT(e.max_abs_phase_deg, 6.0) << alpha << " " << order;
    }
  }
}

TEST(SosFilter, MatchesTheDirectDifferenceEquation) {
  const fracpp::DiscreteTf h = fracpp::cfe(0.5, 0.01, CfeRule::tustin, 6);
  const Eigen::MatrixXd sos = fracpp::tf_to_sos(h.num(), h.den());
  fracpp::SosFilter f(sos);
  std::mt19937 rng(7);
  std::normal_distribution<double> nd;
  const int n = 500;
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = nd(rng);
  // a0 y_k = sum b_j x_(k-j) - sum_(j>=1) a_j y_(k-j)
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n; ++k) {
    double v = 0.0;
    for (Eigen::Index j = 0; j < h.num().size() && j <= k; ++j) v += h.num()(j) * x(k - j);
    for (Eigen::Index j = 1; j < h.den().size() && j <= k; ++j) v -= h.den()(j) * y(k - j);
    y(k) = v / h.den()(0);
  }
  const Eigen::VectorXd out = f.process(x);
  EXPECT_LT((out - y).cwiseAbs().maxCoeff(), 1e-9 * y.cwiseAbs().maxCoeff());
  f.reset();
  for (int k = 0; k < n; ++k) EXPECT_DOUBLE_EQ(f.process(x(k)), out(k));
}

TEST(SosFilter, ProcessAllocatesNothing) {
  fracpp::SosFilter f(fracpp::tustin_sos(fracpp::oustaloup(0.5, 0.1, 100.0, 3), 0.001));
  fracpp::FirFilter fir(fracpp::gl_fir(0.5, 0.001, 256).num());
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(1000, 0.0, 1.0), y(1000);
  const long long before = fracpp_test::allocations();
  double acc = 0.0;
  for (int k = 0; k < 1000; ++k) acc += f.process(x(k)) + fir.process(x(k));
  f.process(x, y);
  fir.process(x, y);
  f.reset();
  EXPECT_EQ(fracpp_test::allocations() - before, 0);
  EXPECT_TRUE(std::isfinite(acc));
}

TEST(SosFilter, FirFilterIsTheConvolution) {
  const Eigen::VectorXd taps = fracpp::gl_fir(-0.5, 0.1, 7).num();
  fracpp::FirFilter fir(taps);
  Eigen::VectorXd x(20);
  for (int i = 0; i < 20; ++i) x(i) = std::sin(0.7 * i) + 0.1 * i;
  const Eigen::VectorXd y = fir.process(x);
  for (int k = 0; k < 20; ++k) {
    double v = 0.0;
    for (int j = 0; j < 7 && j <= k; ++j) v += taps(j) * x(k - j);
    EXPECT_NEAR(y(k), v, 1e-12 * (1.0 + std::abs(v)));
  }
}

TEST(Tustin, FirstOrderSectionMatchesTheBilinearClosedFormAndPrewarpIsExact) {
  // (s + 1)/(s + 10) with s = c (1 - x)/(1 + x): ((c + 1) - (c - 1) x)/((c + 10) - (c - 10) x).
  Eigen::VectorXcd z(1), p(1);
  z << -1.0;
  p << -10.0;
  const fracpp::Zpk g(z, p, 1.0);
  const double dt = 0.05, c = 2.0 / dt;
  const Eigen::MatrixXd sos = fracpp::tustin_sos(g, dt);
  ASSERT_EQ(sos.rows(), 1);
  EXPECT_NEAR(sos(0, 0), (c + 1.0) / (c + 10.0), 1e-14);
  EXPECT_NEAR(sos(0, 1), -(c - 1.0) / (c + 10.0), 1e-14);
  EXPECT_NEAR(sos(0, 4), -(c - 10.0) / (c + 10.0), 1e-14);
  // Prewarped at 20 rad/s the discrete and continuous responses coincide there.
  const fracpp::Zpk o = fracpp::oustaloup(0.5, 0.1, 100.0, 3);
  Eigen::VectorXd w(1);
  w << 20.0;
  const Eigen::VectorXcd hd = fracpp::sos_frequency_response(fracpp::tustin_sos(o, dt, 20.0), dt, w);
  EXPECT_NEAR(std::abs(hd(0) - o.frequency_response(w)(0)), 0.0, 1e-12 * std::abs(hd(0)));
  // Without prewarping they do not (frequency warping), by more than 1e-3 relative.
  const Eigen::VectorXcd hn = fracpp::sos_frequency_response(fracpp::tustin_sos(o, dt), dt, w);
  EXPECT_GT(std::abs(hn(0) - o.frequency_response(w)(0)) / std::abs(hn(0)), 1e-3);
}

TEST(Robustness, HighOrderWideBandStaysFiniteAndAccurate) {
  // 101 zero/pole pairs over 20 decades: the factors are evaluated pairwise, no overflow.
  const fracpp::Zpk g = fracpp::oustaloup(-0.5, 1e-10, 1e10, 50);
  const auto e = fracpp::approximation_error(g, -0.5, logspace(1e-5, 1e5, 201));
  EXPECT_TRUE(e.magnitude_db.allFinite());
  EXPECT_LT(e.max_abs_magnitude_db, 0.01);
  EXPECT_LT(e.max_abs_phase_deg, 0.05);
  EXPECT_TRUE(g.is_stable());
  // Ill-conditioned Matsuda/Carlson requests are refused instead of returning unstable models.
  EXPECT_THROW(fracpp::matsuda(0.5, 1.0, 1.0 + 1e-7, 5), std::domain_error);
  for (int order = 1; order <= fracpp::kMaxMatsudaOrder; ++order) {
    const fracpp::Zpk m = fracpp::matsuda(0.5, 1e-3, 1e3, order);
    EXPECT_TRUE(m.is_stable() && m.is_minimum_phase()) << order;
  }
}

TEST(SosFilter, NonFiniteSamplesAreRejectedAndTheStateKept) {
  fracpp::SosFilter f(fracpp::tf_to_sos(fracpp::cfe(0.5, 0.01, CfeRule::euler, 3).num(),
                                        fracpp::cfe(0.5, 0.01, CfeRule::euler, 3).den()));
  fracpp::SosFilter g = f;
  f.process(1.0);
  g.process(1.0);
  EXPECT_THROW(f.process(std::nan("")), std::invalid_argument);
  Eigen::VectorXd block = Eigen::VectorXd::Ones(3);
  block(2) = INFINITY;
  EXPECT_THROW(f.process(block), std::invalid_argument);
  EXPECT_EQ(f.process(0.5), g.process(0.5));
}

TEST(Validation, MessagesNameTheParameterAndRange) {
  EXPECT_EQ(message_of([] { fracpp::matsuda(0.5, 0.1, 10.0, 13); }), "order must be in [1, 12], got 13");
  EXPECT_EQ(message_of([] { fracpp::carlson(0.5, 4); }), "iterations = 4 gives degree 40 for q = 2; the maximum is 21");
  EXPECT_EQ(message_of([] { fracpp::oustaloup(0.5, 100.0, 10.0, 2); }), "omega_b must be < omega_h, got 100 >= 10");
  EXPECT_EQ(message_of([] { fracpp::oustaloup(0.5, 0.0, 10.0, 2); }), "omega_b must be > 0, got 0");
  EXPECT_EQ(message_of([] { fracpp::oustaloup(0.5, 0.1, 10.0, 0); }), "order must be in [1, 50], got 0");
  EXPECT_EQ(message_of([] { fracpp::oustaloup(std::nan(""), 0.1, 10.0, 2); }), "alpha must be finite, got nan");
  EXPECT_EQ(message_of([] { fracpp::oustaloup(11.0, 0.1, 10.0, 2); }), "alpha must be in [-10, 10], got 11");
  EXPECT_EQ(message_of([] { fracpp::matsuda(0.5, 0.1, INFINITY, 2); }), "omega_h must be finite, got inf");
  EXPECT_EQ(message_of([] { fracpp::refined_oustaloup(0.5, 0.1, 10.0, 2, -1.0); }), "b must be > 0, got -1");
  EXPECT_EQ(message_of([] { fracpp::carlson(0.4, 2); }), "alpha must be +-1/q for an integer q in [2, 10], got 0.40000000000000002");
  EXPECT_EQ(message_of([] { fracpp::carlson(0.5, 0); }), "iterations must be in [1, 8], got 0");
  EXPECT_EQ(message_of([] { fracpp::cfe(0.5, 0.0, CfeRule::tustin, 3); }), "dt must be > 0, got 0");
  EXPECT_EQ(message_of([] { fracpp::cfe(1.5, 0.1, CfeRule::tustin, 3); }), "alpha must be in [-1, 1], got 1.5");
  EXPECT_EQ(message_of([] { fracpp::cfe(0.5, 0.1, CfeRule::euler, 13); }), "order must be in [1, 12], got 13");
  EXPECT_EQ(message_of([] { fracpp::gl_fir(0.5, 0.1, 0); }), "length must be in [1, 1000000], got 0");
  EXPECT_EQ(message_of([] { fracpp::irid(1.0, 0.1, 3); }), "alpha must be in (-1, 1), got 1");
  EXPECT_EQ(message_of([] { fracpp::irid(0.5, -0.1, 3); }), "dt must be > 0, got -0.10000000000000001");
  EXPECT_EQ(message_of([] { fracpp::irid(0.5, 0.1, 0); }), "order must be in [1, 20], got 0");
  const fracpp::DiscreteTf h = fracpp::cfe(0.5, 0.1, CfeRule::euler, 3);
  Eigen::VectorXd w(1);
  w << 40.0;
  EXPECT_EQ(message_of([&] { fracpp::approximation_error(h, 0.5, w); }),
            "omega must be in (0, pi/dt) = (0, 31.415926535897931), element 0 is 40");
  EXPECT_EQ(message_of([] { fracpp::SosFilter(Eigen::MatrixXd::Zero(2, 5)); }),
            "sos must have 6 columns [b0 b1 b2 a0 a1 a2], got 5");
  EXPECT_EQ(message_of([] { fracpp::SosFilter(Eigen::MatrixXd::Zero(1, 6)); }), "sos row 0 has a0 = 0");
  EXPECT_EQ(message_of([] { fracpp::DiscreteTf(Eigen::VectorXd(0), Eigen::VectorXd::Ones(1), 0.1); }), "num must not be empty");
  EXPECT_EQ(message_of([] { fracpp::tf_to_sos(fracpp::gl_fir(0.5, 0.1, 100).num(), Eigen::VectorXd::Ones(1)); }),
            "num has degree 99; conversion to sections is limited to degree 40 (use FirFilter for a long FIR)");
  Eigen::VectorXcd bad(1);
  bad << std::complex<double>(-1.0, 2.0);
  EXPECT_EQ(message_of([&] { fracpp::Zpk(bad, Eigen::VectorXcd(0), 1.0); }),
            "zeros must come in complex-conjugate pairs, element 0 has no partner");
  EXPECT_EQ(message_of([] { fracpp::Zpk(Eigen::VectorXcd::Zero(2), Eigen::VectorXcd::Zero(1), 1.0).to_state_space(); }),
            "to_state_space needs a proper Zpk (zeros <= poles), got 2 zeros and 1 poles");
}
