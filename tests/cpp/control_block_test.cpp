#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <new>
#include <stdexcept>

#include "fracpp/control/fopid_block.hpp"
#include "fracpp/control/simulate.hpp"

#include "allocation_counter.hpp"

namespace {
using namespace fracpp::control;
using cd = std::complex<double>;
const double kPi = std::acos(-1.0);

FoPidBlockOptions kernel_options(double dt) {
  FoPidBlockOptions o;
  o.dt = dt;
  o.tol = 1e-10;
  return o;
}

// Open loop, e = unit step: u(t) = Kp + Ki t^lam / Gamma(lam + 1) (the closed form of C(s) / s).
TEST(FoPidBlock, KernelIntegralStepIsTheClosedFormToTheTolerance) {
  for (double lam : {0.4, 1.0, 1.5}) {
    const FoPid c = fopi(0.7, 1.3, lam);
    const double dt = 0.01;
    FoPidBlock block(c, kernel_options(dt));
    double worst = 0.0;
    for (int k = 0; k < 5000; ++k) {
      const double u = block.update(1.0, 0.0);
      const double t = k * dt;
      const double exact = 0.7 + 1.3 * std::pow(t, lam) / std::tgamma(lam + 1.0);
      worst = std::max(worst, std::abs(u - exact) / std::abs(exact));
    }
    // A constant is its own piecewise-linear interpolant: only the compression's error remains.
    EXPECT_LT(worst, 1e-8) << lam;
    EXPECT_GT(block.n_modes(), 0);
  }
}

TEST(FoPidBlock, KernelDerivativeStepIsTheRiemannLiouvilleClosedForm) {
  // Kd D^mu of a step: Kd t^-mu / Gamma(1 - mu), the L1 scheme is exact on a constant.
  const double mu = 0.6, dt = 0.005;
  FoPidBlock block(fopd(0.0, 2.0, mu), kernel_options(dt));
  double worst = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const double u = block.update(1.0, 0.0);
    if (k < 1) continue;
    const double t = k * dt;
    const double exact = 2.0 * std::pow(t, -mu) / std::tgamma(1.0 - mu);
    worst = std::max(worst, std::abs(u - exact) / exact);
  }
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(1, 1.0);
  EXPECT_LT(worst, 20 * block.realization_error(w).kernel_error + 1e-9);
  EXPECT_LT(worst, 1e-6);
}

TEST(FoPidBlock, FilteredFirstOrderDerivativeIsExactOnAStep) {
  // Kd s / (Tf s + 1) on a step: (Kd / Tf) e^(-t / Tf).
  const double dt = 0.01, tf = 0.2;
  FoPidBlock block(fopd(0.0, 0.5, 1.0, tf), kernel_options(dt));
  for (int k = 0; k < 300; ++k) {
    const double u = block.update(1.0, 0.0);
    const double exact = k == 0 ? 0.0 : 0.5 / tf * std::exp(-k * dt / tf);
    if (k > 0) {
      EXPECT_NEAR(u, exact, 1e-12) << k;
    }
  }
}

TEST(FoPidBlock, KernelSineSteadyStateMatchesItsFrequencyResponseAndC) {
  // u for e = sin(w t) tends to |H| sin(w t + arg H); H(e^{jw dt}) must be close to C(jw).
  const FoPid c = fopid(1.0, 0.8, 0.7, 0.2, 0.5, 0.05);
  const double dt = 0.002, w = 2.0;
  FoPidBlock block(c, kernel_options(dt));
  const int n = 60000;
  double sc = 0.0, ss = 0.0;
  const int period = static_cast<int>(std::lround(2 * kPi / w / dt));
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const double u = block.update(std::sin(w * t), 0.0);
    if (k >= n - 10 * period) {
      sc += u * std::cos(w * t);
      ss += u * std::sin(w * t);
    }
  }
  // First harmonic over whole periods (trapezoid sums of a periodic signal).
  const cd measured = cd(ss, sc) * (2.0 / (10 * period));
  const Eigen::VectorXd om = Eigen::VectorXd::Constant(1, w);
  const RealizationReport r = block.realization_error(om);
  // The transient of a fractional integrator decays like t^(-lam-1) times the tail: small here.
  EXPECT_LT(std::abs(measured - r.response(0)) / std::abs(r.response(0)), 2e-3);
  EXPECT_LT(std::abs(measured - r.exact(0)) / std::abs(r.exact(0)), r.max_relative_error + 2e-3);
  EXPECT_LT(r.max_relative_error, 1e-3);
}

TEST(FoPidBlock, OustaloupResponseMatchesTheRealizedElements) {
  const FoPid c = fopi(1.0, 0.5, 0.5);
  FoPidBlockOptions o;
  o.dt = 0.01;
  o.realization = BlockRealization::oustaloup;
  o.omega_b = 0.01;
  o.omega_h = 100.0;
  FoPidBlock block(c, o);
  const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(50, -1.5, 1.5).unaryExpr([](double x) { return std::pow(10.0, x); });
  const RealizationReport r = block.realization_error(w);
  EXPECT_LT(r.max_relative_error, 0.05);
  EXPECT_EQ(r.n_modes, block.n_modes());
  // The reference is the closed form 1 + 0.5 (j w)^-0.5 on the principal branch.
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    EXPECT_NEAR(std::abs(r.exact(k) - (1.0 + 0.5 * std::pow(cd(0.0, w(k)), -0.5))), 0.0, 1e-12);
  }
  // Time domain: the step response within the band follows 1 + 0.5 t^0.5 / Gamma(1.5) to about the
  // reported frequency-domain error.
  block.reset();
  double worst = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const double u = block.update(1.0, 0.0), t = k * 0.01;
    if (t < 0.01 || t > 10.0) continue;
    const double exact = 1.0 + 0.5 * std::sqrt(t) / std::tgamma(1.5);
    worst = std::max(worst, std::abs(u - exact) / exact);
  }
  const Eigen::VectorXd band = Eigen::VectorXd::LinSpaced(81, -2.0, 2.0).unaryExpr([](double x) { return std::pow(10.0, x); });
  EXPECT_LT(worst, block.realization_error(band).max_relative_error);
}

TEST(FoPidBlock, LimitsAndSlewLimitHold) {
  FoPidBlockOptions o = kernel_options(0.01);
  o.u_min = -1.0;
  o.u_max = 2.0;
  o.rate_limit = 10.0;
  FoPidBlock block(fopi(5.0, 1.0, 0.8), o);
  double prev = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double u = block.update(k < 100 ? 3.0 : -3.0, 0.0);
    EXPECT_LE(u, 2.0);
    EXPECT_GE(u, -1.0);
    EXPECT_LE(std::abs(u - prev), 10.0 * 0.01 + 1e-12);
    prev = u;
  }
  EXPECT_GT(block.status().rate_limited_steps, 0);
  EXPECT_GT(block.status().saturated_steps, 0);
  block.reset();
  EXPECT_EQ(block.status().steps, 0);
}

TEST(FoPidBlock, BadInputNamesTheParameter) {
  auto msg = [](auto f) {
    try {
      f();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  FoPidBlockOptions o;
  o.dt = 0.0;
  EXPECT_NE(msg([&] { FoPidBlock b(fopi(1, 1, 0.5), o); }).find("dt"), std::string::npos);
  o.dt = 0.01;
  EXPECT_NE(msg([&] { FoPidBlock b(fopd(1, 1, 1.0), o); }).find("Tf"), std::string::npos);
  EXPECT_NE(msg([&] { FoPidBlock b(fopd(1, 1, 1.5, 0.1), o); }).find("mu"), std::string::npos);
  EXPECT_NE(msg([&] { FoPidBlock b(pi_power(1, 1, 0.5), o); }).find("pi_power"), std::string::npos);
  FoPid bad = fopi(1, 1, 0.5);
  bad.lambda = 2.5;
  EXPECT_NE(msg([&] { FoPidBlock b(bad, o); }).find("lambda"), std::string::npos);
  FoPidBlockOptions lim = o;
  lim.u_min = 1.0;
  lim.u_max = 1.0;
  EXPECT_NE(msg([&] { FoPidBlock b(fopi(1, 1, 0.5), lim); }).find("u_min"), std::string::npos);
  FoPidBlockOptions bw = o;
  bw.b = 1.5;
  EXPECT_THROW(FoPidBlock(fopi(1, 1, 0.5), bw), std::domain_error);
  FoPidBlock block(fopi(1, 1, 0.5), o);
  block.update(1.0, 0.0);
  const double next = [&] {
    FoPidBlock copy(fopi(1, 1, 0.5), o);
    copy.update(1.0, 0.0);
    return copy.update(1.0, 0.0);
  }();
  EXPECT_THROW(block.update(std::nan(""), 0.0), std::invalid_argument);
  EXPECT_THROW(block.update(1.0, INFINITY), std::invalid_argument);
  EXPECT_EQ(block.status().steps, 1);
  EXPECT_DOUBLE_EQ(block.update(1.0, 0.0), next);  // the bad updates left no trace
}

TEST(FoPidBlock, UpdateNeverAllocates) {
  for (BlockRealization real : {BlockRealization::kernel, BlockRealization::oustaloup, BlockRealization::cfe}) {
    for (double tf : {0.0, 0.05}) {
      FoPidBlockOptions o;
      o.dt = 0.01;
      o.realization = real;
      o.omega_b = 0.1;
      o.u_max = 1.0;
      o.u_min = -1.0;
      o.rate_limit = 50.0;
      o.antiwindup = tf == 0.0 ? AntiWindup::back_calculation : AntiWindup::conditional;
      FoPidBlock block(fopid(2.0, 1.0, 0.7, 0.1, 0.6, tf), o);
      const long long before = fracpp_test::allocations();
      for (int k = 0; k < 2000; ++k) {
        if (k == 500) block.set_manual(0.3);
        if (k == 900) block.set_auto();
        block.update(std::sin(0.01 * k), 0.2 * std::cos(0.03 * k));
      }
      block.reset();
      EXPECT_EQ(fracpp_test::allocations() - before, 0) << to_string(real) << " Tf " << tf;
    }
  }
}

TEST(SimulateLoop, ProportionalLoopOnADelayedIntegratorMatchesTheRecursion) {
  // G = e^{-s} / s, C = Kp: y' = Kp (r - y(t - 1)). Exactly: y = Kp t on [0, 1], then
  // y = Kp t - Kp^2 (t - 1)^2 / 2 on [1, 2] (method of steps); the trapezoid plant is exact for
  // piecewise-linear u, and u is linear on each interval here.
  const double kp = 0.4, dt = 0.01;
  const fracpp::Fotf g = fracpp::Fotf::parse("exp(-s)/s");
  FoPidBlockOptions o;
  o.dt = dt;
  const int n = 201;
  const LoopSimulation r = simulate_loop(g, fopid(kp, 0.0, 1.0, 0.0, 1.0), o, Eigen::VectorXd::Ones(n),
                                         Eigen::VectorXd::Zero(n));
  ASSERT_TRUE(r.success) << r.message;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    // The output lags the plant by the delay: y(t) = plant state at t - 1.
    const double s = t - 1.0;
    const double exact = s <= 0 ? 0.0 : (s <= 1.0 ? kp * s : kp * s - kp * kp * (s - 1.0) * (s - 1.0) / 2.0);
    EXPECT_NEAR(r.y(k), exact, 1e-9) << t;
  }
  EXPECT_EQ(r.delay_samples, 100);
}

TEST(SimulateLoop, DelayFreeLoopSolvesTheAlgebraicLoopExactly) {
  // G = 1/s, C = Kp, no delay: the sampled loop is the trapezoidal rule of y' = Kp (1 - y),
  // y_k = 1 - ((1 - a) / (1 + a))^k with a = Kp dt / 2 (the plant starts at rest: y_0 = 0).
  const double kp = 2.0, dt = 0.01, a = kp * dt / 2.0;
  FoPidBlockOptions o;
  o.dt = dt;
  const int n = 300;
  const LoopSimulation r = simulate_loop(fracpp::Fotf::parse("1/s"), fopid(kp, 0.0, 1.0, 0.0, 1.0), o,
                                         Eigen::VectorXd::Ones(n), Eigen::VectorXd::Zero(n));
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.delay_samples, 0);
  for (int k = 0; k < n; ++k) {
    EXPECT_NEAR(r.y(k), 1.0 - std::pow((1.0 - a) / (1.0 + a), k), 1e-12) << k;
    EXPECT_NEAR(r.u(k), kp * (1.0 - r.y(k)), 1e-12) << k;
  }
  // With a limit the loop is still solved on the saturated piece.
  o.u_max = 1.0;
  const LoopSimulation s = simulate_loop(fracpp::Fotf::parse("1/s"), fopid(kp, 0.0, 1.0, 0.0, 1.0), o,
                                         Eigen::VectorXd::Ones(n), Eigen::VectorXd::Zero(n));
  ASSERT_TRUE(s.success) << s.message;
  for (int k = 0; k < n; ++k) EXPECT_NEAR(s.u(k), std::min(1.0, kp * (1.0 - s.y(k))), 1e-12) << k;
  EXPECT_GT(s.status.saturated_steps, 0);
}

}  // namespace
