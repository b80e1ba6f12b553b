#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include "fracpp/control/fopid.hpp"
#include "fracpp/control/loop.hpp"

using namespace fracpp;
using namespace fracpp::control;
using cd = std::complex<double>;

namespace {

constexpr double kPi = 3.14159265358979323846;

Fotf integrator(double k, double delay = 0.0) {
  return Fotf((Eigen::VectorXd(1) << k).finished(), Eigen::VectorXd::Zero(1), (Eigen::VectorXd(1) << 1.0).finished(),
              (Eigen::VectorXd(1) << 1.0).finished(), delay);
}

Fotf first_order(double k, double tau, double a, double delay = 0.0) {
  // k / (tau s^a + 1) e^{-delay s}
  return Fotf((Eigen::VectorXd(1) << k).finished(), Eigen::VectorXd::Zero(1),
              (Eigen::VectorXd(2) << tau, 1.0).finished(), (Eigen::VectorXd(2) << a, 0.0).finished(), delay);
}

Fotf power_integrator(double wc, double lambda, double delay = 0.0) {
  // (wc / s)^lambda e^{-delay s}: Bode's ideal loop
  return Fotf((Eigen::VectorXd(1) << std::pow(wc, lambda)).finished(), Eigen::VectorXd::Zero(1),
              (Eigen::VectorXd(1) << 1.0).finished(), (Eigen::VectorXd(1) << lambda).finished(), delay);
}

FeedbackLoop gain_loop(const Fotf& g, double k) { return FeedbackLoop(Siso(g), Siso(Fotf::constant(k))); }

}  // namespace

TEST(FeedbackLoop, SensitivitiesOfAnIntegratorLoopMatchClosedForms) {
  const double k = 2.0;
  const FeedbackLoop loop = gain_loop(integrator(1.0), k);
  for (double w : {0.01, 0.5, 2.0, 30.0}) {
    const cd s(0.0, w);
    EXPECT_LT(std::abs(loop.evaluate(LoopTransfer::S, s) - s / (s + k)), 1e-14);
    EXPECT_LT(std::abs(loop.evaluate(LoopTransfer::T, s) - k / (s + k)), 1e-14);
    EXPECT_LT(std::abs(loop.evaluate(LoopTransfer::CS, s) - k * s / (s + k)), 1e-13);
    EXPECT_LT(std::abs(loop.evaluate(LoopTransfer::GS, s) - 1.0 / (s + k)), 1e-14);
  }
  Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(50, 0.01, 20.0);
  const FoFrequencyResponse fs = loop.frequency_response(LoopTransfer::S, w);
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    EXPECT_NEAR(fs.magnitude(i), w(i) / std::hypot(w(i), k), 1e-14);
    EXPECT_NEAR(fs.phase(i), kPi / 2 - std::atan(w(i) / k), 1e-12);
  }
  const PeakGain ms = loop.peak_sensitivity();
  EXPECT_EQ(ms.value, 1.0);
  EXPECT_TRUE(std::isinf(ms.omega));
  EXPECT_DOUBLE_EQ(loop.dc_gain(LoopTransfer::T), 1.0);
  EXPECT_DOUBLE_EQ(loop.dc_gain(LoopTransfer::S), 0.0);
  EXPECT_DOUBLE_EQ(loop.dc_gain(LoopTransfer::GS), 1.0 / k);
}

TEST(FeedbackLoop, PeakSensitivityOfDelayedIntegratorMatchesDenseScan) {
  const double k = 0.8;
  const FeedbackLoop loop = gain_loop(integrator(k, 1.0), 1.0);
  const PeakGain ms = loop.peak_sensitivity();
  // Independent: a dense scan of 1 / |1 + k e^{-jw} / (jw)| refined by parabolic interpolation.
  double best = 0.0, wbest = 0.0;
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    const double w = 0.01 + 5.0 * i / n;
    const double v = 1.0 / std::abs(1.0 + k * std::exp(cd(0, -w)) / cd(0, w));
    if (v > best) {
      best = v;
      wbest = w;
    }
  }
  EXPECT_NEAR(ms.value, best, 1e-9 * best);
  EXPECT_NEAR(ms.omega, wbest, 2e-4);
}

TEST(FeedbackLoop, BodeIdealLoopHasGainIndependentPhaseMargin) {
  // L = (wc / s)^lambda: |L| = 1 at wc, phase margin 180 (1 - lambda / 2) deg for every wc.
  for (double lambda : {0.6, 1.2, 1.7}) {
    for (double wc : {0.3, 2.0}) {
      const FeedbackLoop loop = gain_loop(power_integrator(wc, lambda), 1.0);
      const StabilityMargins m = loop.margins();
      EXPECT_NEAR(m.gain_crossover, wc, 1e-10 * wc);
      EXPECT_NEAR(m.phase_margin_deg, 180.0 * (1.0 - lambda / 2.0), 1e-9);
      EXPECT_TRUE(std::isinf(m.gain_margin));
    }
  }
}

TEST(FeedbackLoop, EvaluationMarginsOfPiPowerLoopMatchClosedForm) {
  // C = (Kp + Ki / s)^lambda, G = e^{-theta s}: |L| = 1 at w = Ki / sqrt(1 - Kp^2), phase
  // -lambda atan(Ki / (Kp w)) - theta w (the evaluation path: [PI]^lambda is no Fotf).
  const double kp = 0.6, ki = 0.8, lambda = 0.7, theta = 0.3;
  const FeedbackLoop loop(Siso(Fotf::constant(1.0).with_delay(theta)), pi_power(kp, ki, lambda));
  const double wc = ki / std::sqrt(1.0 - kp * kp);
  const double pm = 180.0 - (lambda * std::atan(ki / (kp * wc)) + theta * wc) * 180.0 / kPi;
  // Biproper with a delay: margins are fine, the Nyquist count is not decidable.
  const StabilityMargins m = loop.margins();
  EXPECT_NEAR(m.gain_crossover, wc, 1e-10 * wc);
  EXPECT_NEAR(m.phase_margin_deg, pm, 1e-8);
  EXPECT_NEAR(m.delay_margin, pm * kPi / 180.0 / wc, 1e-9);
  const LoopStability st = loop.stability();
  EXPECT_FALSE(st.success);
  EXPECT_NE(st.message.find("neutral"), std::string::npos);
}

TEST(FeedbackLoop, DelayedIntegratorStableIffGainTimesDelayBelowHalfPi) {
  for (double kl : {0.5, 1.5, 1.55}) {
    const LoopStability st = gain_loop(integrator(kl, 1.0), 1.0).stability();
    ASSERT_TRUE(st.success) << st.message;
    EXPECT_TRUE(st.stable) << kl << " " << st.message;
    EXPECT_LT(st.error, 1e-6);
  }
  for (double kl : {1.6, 3.0}) {
    const LoopStability st = gain_loop(integrator(kl, 1.0), 1.0).stability();
    ASSERT_TRUE(st.success) << st.message;
    EXPECT_FALSE(st.stable);
    EXPECT_EQ(st.closed_loop_rhp_poles, 2);
  }
}

TEST(FeedbackLoop, DelayedFirstOrderStabilityBoundaryFromPhaseCrossover) {
  // k e^{-s} / (s + 1): -w - atan(w) = -pi at w*, k_crit = sqrt(1 + w*^2).
  double a = 1.0, b = 3.0;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    (m + std::atan(m) < kPi ? a : b) = m;
  }
  const double kcrit = std::sqrt(1.0 + a * a);
  const Fotf g = first_order(1.0, 1.0, 1.0, 1.0);
  EXPECT_TRUE(gain_loop(g, 0.98 * kcrit).stability().stable);
  const LoopStability un = gain_loop(g, 1.02 * kcrit).stability();
  EXPECT_TRUE(un.success);
  EXPECT_FALSE(un.stable);
  EXPECT_EQ(un.closed_loop_rhp_poles, 2);
  const StabilityMargins m = gain_loop(g, 1.0).margins();
  EXPECT_NEAR(m.gain_margin, kcrit, 1e-10);
}

TEST(FeedbackLoop, UnstablePlantCountsOpenLoopPoles) {
  // k / (s - 1): closed-loop pole at 1 - k.
  const Fotf g((Eigen::VectorXd(1) << 1.0).finished(), Eigen::VectorXd::Zero(1),
               (Eigen::VectorXd(2) << 1.0, -1.0).finished(), (Eigen::VectorXd(2) << 1.0, 0.0).finished());
  const LoopStability st = gain_loop(g, 2.0).stability();
  ASSERT_TRUE(st.success);
  EXPECT_TRUE(st.stable);
  EXPECT_EQ(st.open_loop_rhp_poles, 1);
  EXPECT_EQ(st.encirclements, -1);
  const LoopStability un = gain_loop(g, 0.5).stability();
  EXPECT_FALSE(un.stable);
  EXPECT_EQ(un.closed_loop_rhp_poles, 1);
}

TEST(FeedbackLoop, FractionalIdealLoopWithDelayStableIffDelayBelowPhaseMarginOverCrossover) {
  // (1 / s)^1.2 e^{-theta s}: phase margin 0.4 pi at w = 1, so stable iff theta < 0.4 pi.
  const double lim = 0.4 * kPi;
  const LoopStability st = gain_loop(power_integrator(1.0, 1.2, 0.97 * lim), 1.0).stability();
  ASSERT_TRUE(st.success) << st.message;
  EXPECT_TRUE(st.stable);
  const LoopStability un = gain_loop(power_integrator(1.0, 1.2, 1.03 * lim), 1.0).stability();
  ASSERT_TRUE(un.success) << un.message;
  EXPECT_FALSE(un.stable);
  EXPECT_EQ(un.closed_loop_rhp_poles, 2);
}

TEST(FeedbackLoop, StepOfDelayedIntegratorLoopMatchesExactSeries) {
  // T = k e^{-s}/s / (1 + k e^{-s}/s) = sum_n (-1)^{n+1} (k e^{-s} / s)^n, so
  // y(t) = sum_{n <= t} (-1)^{n+1} k^n (t - n)^n / n!  (exact, finitely many terms).
  const double k = 0.5;
  const FeedbackLoop loop = gain_loop(integrator(1.0, 1.0), k);
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(61, 0.0, 12.0);
  const LoopResponse r = loop.step_response(t, LoopSignal::reference);
  ASSERT_TRUE(r.success) << r.message;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    double y = 0.0, fact = 1.0;
    for (int n = 1; n < t(i); ++n) {
      fact *= n;
      y += (n % 2 ? 1.0 : -1.0) * std::pow(k, n) * std::pow(t(i) - n, n) / fact;
    }
    EXPECT_NEAR(r.output(i), y, 1e-7) << t(i);
    // u = k (r - y) at once (C = k is static).
    EXPECT_NEAR(r.control(i), k * (1.0 - y), 1e-7) << t(i);
  }
}

TEST(FeedbackLoop, LongHorizonStepOfDelayedIntegratorLoopMatchesMethodOfSteps) {
  // y' = k (1 - y(t - 1)), y = 0 for t <= 1 (G = e^{-s}/s, C = k): by the method of steps y is a
  // polynomial on each [m, m + 1], y(m + tau) = sum_j c_j^(m) tau^j with
  // c_j^(m) = -k c_{j-1}^(m-1) / j (j >= 2), c_1^(m) = k (1 - c_0^(m-1)), c_0^(m) = y(m); its
  // coefficients fall like k^j / j!, so the recursion is exact to rounding at any horizon. The
  // horizon is 20 (L + 2 pi / omega_c) = 20 (1 + 4 pi) = 271 s.
  const double k = 0.5;
  const int last = 272;
  // c[m]: the coefficients of y on [m, m + 1] in tau = t - m; y = 0 on [0, 1].
  std::vector<std::vector<double>> c(static_cast<std::size_t>(last + 1));
  c[0] = {0.0};
  for (std::size_t m = 1; m <= static_cast<std::size_t>(last); ++m) {
    const std::vector<double>& p = c[m - 1];
    std::vector<double> q(p.size() + 1, 0.0);
    for (double v : p) q[0] += v;
    q[1] = k * (1.0 - p[0]);
    for (std::size_t j = 2; j < q.size(); ++j) q[j] = -k * p[j - 1] / static_cast<double>(j);
    c[m] = q;
  }
  auto exact = [&](double t) {
    const auto m = static_cast<std::size_t>(std::floor(t));
    double v = 0.0, p = 1.0;
    for (double cj : c[m]) {
      v += cj * p;
      p *= t - static_cast<double>(m);
    }
    return v;
  };
  const FeedbackLoop loop = gain_loop(integrator(1.0, 1.0), k);
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(300, 0.0, 271.0);
  for (LoopSignal signal : {LoopSignal::reference, LoopSignal::disturbance}) {
    const LoopResponse r = loop.step_response(t, signal);
    ASSERT_TRUE(r.success) << r.message;
    for (Eigen::Index i = 0; i < t.size(); ++i) {
      const double y = exact(t(i));
      // disturbance: G / (1 + k G) / s = T / (k s), and u = -T / s.
      const double ys = signal == LoopSignal::reference ? y : y / k;
      const double us = signal == LoopSignal::reference ? k * (1.0 - y) : -y;
      EXPECT_NEAR(r.output(i), ys, 1e-6) << t(i);
      EXPECT_NEAR(r.control(i), us, 1e-6) << t(i);
      EXPECT_LE(std::abs(r.output(i) - ys), std::max(r.output_error(i), 1e-12) * 10.0 + 1e-9) << t(i);
    }
    EXPECT_LE(r.output_error.maxCoeff(), 1e-6);
  }
}

namespace {

// Grunwald-Letnikov simulation (step h, 1 / h whole, full history) of the issue's loop
// y = 12.8 e^{-s} / (16.7 s^0.5 + 1) u, u = (kp + ki s^-lambda)(1 - y): 16.7 D^0.5 y + y =
// 12.8 u(t - 1) implicit in y, the delay an exact line of 1 / h samples. Returns y at every step.
std::vector<double> gl_loop(double h, double tend, double kp, double ki, double lambda) {
  const auto n = static_cast<std::size_t>(std::lround(tend / h)) + 1;
  const auto d = static_cast<std::size_t>(std::lround(1.0 / h));
  std::vector<double> wa(n), wi(n), y(n, 0.0), e(n, 0.0), u(n, 0.0);
  wa[0] = wi[0] = 1.0;
  for (std::size_t k = 1; k < n; ++k) {
    wa[k] = wa[k - 1] * (1.0 - 1.5 / static_cast<double>(k));
    wi[k] = wi[k - 1] * (1.0 - (1.0 - lambda) / static_cast<double>(k));
  }
  const double c = 16.7 / std::sqrt(h), ci = ki * std::pow(h, lambda);
  for (std::size_t k = 0; k < n; ++k) {
    double hist = 0.0;
    for (std::size_t j = 1; j <= k; ++j) hist += wa[j] * y[k - j];
    const double drive = k >= d ? 12.8 * u[k - d] : 0.0;
    y[k] = (drive - c * hist) / (c + 1.0);
    e[k] = 1.0 - y[k];
    double integral = 0.0;
    for (std::size_t j = 0; j <= k; ++j) integral += wi[j] * e[k - j];
    u[k] = kp * e[k] + ci * integral;
  }
  return y;
}

}  // namespace

TEST(FeedbackLoop, LongHorizonStepOfIssuePlantMatchesGrunwaldLetnikov) {
  // The issue's plant and FO-PI out to 20 (L + 2 pi / omega_c) = 438 s (before: de Hoog with the
  // delay pieces erred by 1e-3 at 220 s and 1e-2 at 400 s, and its estimate said 0.29). Reference:
  // GL at h = 0.02 and 0.01, Richardson-extrapolated (first-order scheme), at times off the
  // delay's multiples (where the scheme's step jumps).
  const double kp = 0.307467, ki = 0.21825, lambda = 0.947867;
  const FeedbackLoop loop(Siso(first_order(12.8, 16.7, 0.5, 1.0)), fopi(kp, ki, lambda));
  const double tend = 440.0;
  const std::vector<double> y1 = gl_loop(0.02, tend, kp, ki, lambda), y2 = gl_loop(0.01, tend, kp, ki, lambda);
  Eigen::VectorXd t(23);
  for (Eigen::Index i = 0; i < t.size(); ++i) t(i) = 0.5 + 0.5 * static_cast<double>(i) + 19.0 * static_cast<double>(i);
  const LoopResponse r = loop.step_response(t, LoopSignal::reference);
  ASSERT_TRUE(r.success) << r.message;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    const auto k = static_cast<std::size_t>(std::lround(t(i) / 0.02));
    EXPECT_NEAR(r.output(i), 2.0 * y2[2 * k] - y1[k], 3e-6) << t(i);
  }
  EXPECT_LE(r.output_error.maxCoeff(), 1e-6);
}

TEST(FeedbackLoop, DisturbanceStepOfFirstOrderLoopMatchesClosedForm) {
  // G = 1/s, C = k: y_d = (1 - e^{-kt}) / k, u_d = -(1 - e^{-kt}).
  const double k = 1.5;
  const FeedbackLoop loop = gain_loop(integrator(1.0), k);
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(41, 0.0, 6.0);
  const LoopResponse r = loop.step_response(t, LoopSignal::disturbance);
  ASSERT_TRUE(r.success) << r.message;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(r.output(i), (1.0 - std::exp(-k * t(i))) / k, 1e-7);
    EXPECT_NEAR(r.control(i), -(1.0 - std::exp(-k * t(i))), 1e-7);
  }
}

TEST(FeedbackLoop, UnstableLoopHasNoStepResponse) {
  const LoopResponse r = gain_loop(integrator(2.0, 1.0), 1.0).step_response(Eigen::VectorXd::LinSpaced(5, 0, 4));
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("unstable"), std::string::npos);
  EXPECT_EQ(r.output.size(), 0);
}

TEST(FeedbackLoop, BadInput) {
  // An unfiltered PD on a biproper plant: improper loop.
  const FeedbackLoop improper(Siso(Fotf::constant(1.0)), fopd(1.0, 1.0, 0.8));
  EXPECT_THROW(improper.stability(), std::domain_error);
  EXPECT_THROW(improper.step_response(Eigen::VectorXd::LinSpaced(3, 0, 1)), std::domain_error);
  const FeedbackLoop ok = gain_loop(integrator(1.0), 1.0);
  EXPECT_THROW(ok.step_response((Eigen::VectorXd(2) << 0.0, -1.0).finished()), std::invalid_argument);
  EXPECT_THROW(ok.peak_sensitivity(-1.0), std::invalid_argument);
  EXPECT_THROW(ok.frequency_response(LoopTransfer::S, (Eigen::VectorXd(2) << 1.0, 0.5).finished()),
               std::invalid_argument);
  EXPECT_THROW(parse_loop_transfer("X"), std::invalid_argument);
  EXPECT_THROW(gain_loop(integrator(1.0), 0.0), std::invalid_argument);
}

TEST(StepMetrics, FirstOrderIntegralsAndRiseTime) {
  // y = 1 - e^{-t/tau}: IAE = tau, ISE = tau / 2, ITAE = tau^2, ITSE = tau^2 / 4,
  // rise time tau ln 9, settling (2 %) tau ln 50.
  const double tau = 2.0;
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(200001, 0.0, 80.0);
  Eigen::VectorXd y = 1.0 - (-t.array() / tau).exp();
  const StepMetrics m = step_metrics(t, y, Eigen::VectorXd(), 1.0);
  const double dt = t(1) - t(0);
  EXPECT_NEAR(m.iae, tau, 1e-6);
  EXPECT_NEAR(m.ise, tau / 2, 1e-6);
  EXPECT_NEAR(m.itae, tau * tau, 1e-5);
  EXPECT_NEAR(m.itse, tau * tau / 4, 1e-5);
  EXPECT_NEAR(m.rise_time, tau * std::log(9.0), 2 * dt);
  EXPECT_NEAR(m.settling_time, tau * std::log(50.0), 2 * dt);
  EXPECT_EQ(m.overshoot, 0.0);
}

TEST(StepMetrics, SecondOrderOvershootAndPeakTime) {
  // Underdamped second order: overshoot exp(-zeta pi / sqrt(1 - zeta^2)), peak at pi / wd.
  const double zeta = 0.3, wn = 2.0, wd = wn * std::sqrt(1 - zeta * zeta);
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(100001, 0.0, 30.0);
  Eigen::VectorXd y(t.size()), u = Eigen::VectorXd::Constant(t.size(), -3.0);
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    y(i) = 1 - std::exp(-zeta * wn * t(i)) * (std::cos(wd * t(i)) + zeta / std::sqrt(1 - zeta * zeta) *
                                                                         std::sin(wd * t(i)));
  }
  const StepMetrics m = step_metrics(t, y, u, 1.0);
  EXPECT_NEAR(m.overshoot, 100.0 * std::exp(-zeta * kPi / std::sqrt(1 - zeta * zeta)), 1e-5);
  EXPECT_NEAR(m.peak_time, kPi / wd, 1e-3);
  EXPECT_EQ(m.peak_control, 3.0);
  EXPECT_THROW(step_metrics(t, y.head(3), u, 1.0), std::invalid_argument);
}

TEST(MimoFeedbackLoop, DiagonalDelayedIntegratorsMatchExactSeriesWithoutInteraction) {
  // P = diag(e^{-s}/s, e^{-s}/s), K = diag(0.5, 0.5): each loop is the exact series above, the
  // off-diagonal responses vanish.
  const Siso g = integrator(1.0, 1.0), zero = Fotf::constant(0.0);
  const mimo::TfMatrix P({{g, zero}, {zero, g}});
  const MimoFeedbackLoop loop(P, {Siso(Fotf::constant(0.5)), Siso(Fotf::constant(0.5))});
  const LoopStability st = loop.stability();
  ASSERT_TRUE(st.success) << st.message;
  EXPECT_TRUE(st.stable);
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(31, 0.0, 9.0);
  const MimoLoopResponse r = loop.step_response(t, LoopSignal::reference, 48);
  ASSERT_TRUE(r.success) << r.message;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    double y = 0.0, fact = 1.0;
    for (int n = 1; n < t(i); ++n) {
      fact *= n;
      y += (n % 2 ? 1.0 : -1.0) * std::pow(0.5, n) * std::pow(t(i) - n, n) / fact;
    }
    EXPECT_NEAR(r.outputs(0, i), y, 2e-4) << t(i);
    EXPECT_NEAR(r.outputs(3, i), y, 2e-4) << t(i);
    EXPECT_NEAR(r.outputs(1, i), 0.0, 1e-12);
    EXPECT_NEAR(r.inputs(0, i), 0.5 * (1.0 - y), 2e-4) << t(i);
  }
}

TEST(MimoFeedbackLoop, LoadDisturbanceOnDiagonalDelayedIntegratorsMatchesExactSeries) {
  // G = e^{-s}/s, K = k: G / (1 + k G) = sum_{n >= 1} (-k)^{n-1} (e^{-s}/s)^n, so the output of a
  // unit load step is y(t) = sum_{n < t} (-k)^{n-1} (t - n)^n / n! and the controller's output
  // -k y; no interaction.
  const double k = 0.5;
  const Siso g = integrator(1.0, 1.0), zero = Fotf::constant(0.0);
  const mimo::TfMatrix P({{g, zero}, {zero, g}});
  const MimoFeedbackLoop loop(P, {Siso(Fotf::constant(k)), Siso(Fotf::constant(k))});
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(31, 0.0, 9.0);
  const MimoLoopResponse r = loop.step_response(t, LoopSignal::disturbance, 48);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.signal, LoopSignal::disturbance);
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    double y = 0.0, fact = 1.0;
    for (int n = 1; n < t(i); ++n) {
      fact *= n;
      y += std::pow(-k, n - 1) * std::pow(t(i) - n, n) / fact;
    }
    EXPECT_NEAR(r.outputs(0, i), y, 2e-4) << t(i);
    EXPECT_NEAR(r.outputs(3, i), y, 2e-4) << t(i);
    EXPECT_NEAR(r.outputs(2, i), 0.0, 1e-12);
    EXPECT_NEAR(r.inputs(3, i), -k * y, 2e-4) << t(i);
    EXPECT_NEAR(r.inputs(1, i), 0.0, 1e-12);
  }
}

TEST(MimoFeedbackLoop, GeneralizedNyquistCountsTheUnstableLoop) {
  // det(I + L) = (1 + L1)(1 + L2): Z adds the loops' counts (k L = 1.6 > pi/2 is unstable).
  const Siso zero = Fotf::constant(0.0);
  const mimo::TfMatrix P({{Siso(integrator(1.0, 1.0)), zero}, {zero, Siso(integrator(1.6, 1.0))}});
  const LoopStability st = MimoFeedbackLoop(P, {Siso(Fotf::constant(1.0)), Siso(Fotf::constant(1.0))}).stability();
  ASSERT_TRUE(st.success) << st.message;
  EXPECT_FALSE(st.stable);
  EXPECT_EQ(st.closed_loop_rhp_poles, 2);
}

TEST(MimoFeedbackLoop, StaticCouplingMatchesMatrixClosedForm) {
  // P = M / s with constant M, K = k I: T(s) = (s I + k M)^-1 k M, L evaluated directly.
  Eigen::Matrix2d M;
  M << 1.0, 0.4, -0.3, 0.8;
  const double k = 1.5;
  mimo::TfMatrix::Rows rows(2);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) rows[static_cast<std::size_t>(i)].push_back(Siso(integrator(M(i, j))));
  const MimoFeedbackLoop loop(mimo::TfMatrix(rows), {Siso(Fotf::constant(k)), Siso(Fotf::constant(k))});
  const cd s(0.2, 1.3);
  const Eigen::MatrixXcd ref = (s * Eigen::Matrix2cd::Identity() + k * M.cast<cd>()).inverse() * (k * M.cast<cd>());
  EXPECT_LT((loop.evaluate(LoopTransfer::T, s) - ref).norm(), 1e-13);
  EXPECT_TRUE(loop.stability().stable);
}

TEST(MimoFeedbackLoop, BadInput) {
  const Siso g = integrator(1.0);
  const mimo::TfMatrix wide({{g, g}});
  EXPECT_THROW(MimoFeedbackLoop(wide, {Siso(Fotf::constant(1.0))}), std::invalid_argument);
  const mimo::TfMatrix P({{g, g}, {g, g}});
  EXPECT_THROW(MimoFeedbackLoop(P, {Siso(Fotf::constant(1.0))}), std::invalid_argument);
  EXPECT_THROW(MimoFeedbackLoop(P, {Siso(Fotf::constant(1.0)), Siso(Fotf::constant(1.0))}, wide),
               std::invalid_argument);
}
