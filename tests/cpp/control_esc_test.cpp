#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include "fracpp/control/esc.hpp"
#include "fracpp/control/plasma.hpp"

#include "allocation_counter.hpp"
#include "error_message.hpp"

namespace {
using namespace fracpp::control;
using cd = std::complex<double>;
const double kPi = std::acos(-1.0);

using fracpp_test::message_of;

// A sign pattern held on (t_{j-1}, t_j]: -1 up to t = 2, +1 up to t = 5, -1 after. By eq. 4.44
// each constant piece of sgn contributes +-t^(1-q) / Gamma(2-q) from its start, so
// I^(1-q) sgn(t) = [-t^a + 2 (t - 2)_+^a - 2 (t - 5)_+^a] / Gamma(1 + a), a = 1 - q.
TEST(HeldFractionalIntegral, SignPatternIsTheClosedFormOfEq444) {
  const double dt = 0.01;
  for (double q : {0.3, 0.5, 0.8}) {
    const double a = 1.0 - q;
    HeldFractionalIntegralOptions o;
    o.dt = dt;
    o.alpha = a;
    o.tol = 1e-10;
    HeldFractionalIntegral op(o);
    double worst = 0.0;
    for (int n = 0; n <= 30000; ++n) {  // 300 s: most of the history is in the compressed modes
      const double s = n <= 200 ? -1.0 : (n <= 500 ? 1.0 : -1.0);
      const double value = op.update(s);
      const double t = n * dt;
      const auto pos = [&](double x) { return x > 0.0 ? std::pow(x, a) : 0.0; };
      const double exact = (-pos(t) + 2.0 * pos(t - 2.0) - 2.0 * pos(t - 5.0)) / std::tgamma(1.0 + a);
      // The kernel's relative tolerance, applied to I^a |sgn| = t^a / Gamma(1 + a).
      worst = std::max(worst, std::abs(value - exact) / (1.0 + pos(t)));
    }
    EXPECT_LT(worst, 1e-9) << "q = " << q;
    EXPECT_GT(op.n_modes(), 0);
    EXPECT_LT(op.n_modes(), 200);
  }
}

TEST(HeldFractionalIntegral, OrderZeroIsTheIdentity) {
  HeldFractionalIntegralOptions o;
  o.alpha = 0.0;
  HeldFractionalIntegral op(o);
  for (double x : {1.0, -1.0, 0.25, 3.0}) EXPECT_EQ(op.update(x), x);
}

// I^a of the constant 1 from t = 0 is t^a / Gamma(a + 1) at every sample (eq. 4.44 for e > 0).
TEST(HeldFractionalIntegral, ConstantIsThePowerLaw) {
  HeldFractionalIntegralOptions o;
  o.dt = 0.05;
  o.alpha = 0.35;
  o.window = 4;
  HeldFractionalIntegral op(o);
  for (int n = 0; n < 5000; ++n) {
    const double t = n * o.dt;
    EXPECT_NEAR(op.update(1.0), std::pow(t, o.alpha) / std::tgamma(1.0 + o.alpha), 1e-9 * (1.0 + t)) << n;
  }
}

SlidingModeEscOptions quadratic_sm_options(double q) {
  SlidingModeEscOptions o;
  o.dt = 1e-3;
  o.q = q;
  o.gamma0 = 0.5;
  o.gamma1 = 1.0;
  o.gamma2 = 2.0;
  o.k_r2 = 1.0;
  o.y_r0 = 6.0;  // above the maximum 5 (Remark 1)
  o.k_min = 1.0;
  o.alpha = 1.0;
  o.alpha1 = 1.0;
  o.u0 = 0.0;
  return o;
}

// y = -(u - 3)^2 + 5: the block climbs to u* = 3 and stays in an O(gamma0) band around it.
TEST(SlidingModeEsc, FindsTheMaximumOfAQuadraticMap) {
  for (double q : {0.5, 1.0}) {
    SlidingModeEsc esc(quadratic_sm_options(q));
    const auto h = [](double u) { return -(u - 3.0) * (u - 3.0) + 5.0; };
    double u = esc.output(), worst_late = 0.0;
    double reached = -1.0;
    for (int n = 0; n < 20000; ++n) {
      u = esc.update(h(u));
      const double t = n * 1e-3;
      if (reached < 0.0 && std::abs(u - 3.0) < 0.2) reached = t;
      if (t > 10.0) worst_late = std::max(worst_late, std::abs(u - 3.0));
    }
    EXPECT_GT(reached, 0.0) << "q = " << q;
    EXPECT_LT(reached, q < 1.0 ? 8.0 : 12.0) << "q = " << q;
    EXPECT_LT(worst_late, 0.5) << "q = " << q;
  }
}

// The FO term adds the drag (gamma2/gamma1) t^(-q)/Gamma(1-q) of Remark 3: q < 1 reaches sooner.
TEST(SlidingModeEsc, FractionalOrderReachesSoonerThanIntegerOrder) {
  const auto reach = [](double q) {
    SlidingModeEsc esc(quadratic_sm_options(q));
    double u = esc.output();
    for (int n = 0; n < 20000; ++n) {
      u = esc.update(-(u - 3.0) * (u - 3.0) + 5.0);
      if (std::abs(u - 3.0) < 0.2) return n * 1e-3;
    }
    return 1e9;
  };
  EXPECT_LT(reach(0.5), reach(1.0));
}

// The first update: t = 0, y_r = y_r0, I^(1-q) sgn = 0, rho = |y| / k_min + alpha, so
// u_1 = u0 + dt rho tanh(sin(pi gamma1 (y - y_r0) / gamma0)).
TEST(SlidingModeEsc, FirstSampleIsEq440) {
  SlidingModeEscOptions o = quadratic_sm_options(0.5);
  o.h_bar = 0.5;
  o.f_tilde = 2.0;
  o.varpi = 3.0;
  SlidingModeEsc esc(o);
  const double y = 1.7;
  const double rho = (o.gamma1 * o.h_bar * o.f_tilde + o.gamma1 * o.h_bar * o.h_bar + o.gamma1 * o.k_r2 +
                      o.gamma2 * o.varpi + std::abs(y)) / o.k_min + o.alpha;
  const double u = esc.update(y);
  EXPECT_NEAR(esc.rho(), rho, 1e-14);
  EXPECT_NEAR(u, o.u0 + o.dt * rho * std::tanh(std::sin(kPi * o.gamma1 * (y - o.y_r0) / o.gamma0)), 1e-14);
}

TEST(SinusoidalEsc, FindsTheMaximumOfAQuadraticMap) {
  SinusoidalEscOptions o;
  o.dt = 0.01;
  o.a = 0.1;
  o.omega = 20.0;
  o.omega_h = 1.0;
  o.omega_l = 10.0;
  o.k = 5.0;
  o.u0 = 0.0;
  SinusoidalEsc esc(o);
  double u = esc.output();
  // Averaged: theta' = k a h'(theta) / 2 = -k a (theta - 2), a time constant of 2 s.
  for (int n = 0; n < 3000; ++n) u = esc.update(-(u - 2.0) * (u - 2.0) + 1.0);
  EXPECT_NEAR(esc.estimate(), 2.0, 0.01);
}

TEST(EscBlocks, UpdateDoesNotAllocate) {
  SlidingModeEsc sm(quadratic_sm_options(0.4));
  SinusoidalEsc sin_esc{SinusoidalEscOptions{}};
  double u = 0.0;
  const long long before = fracpp_test::allocations();
  for (int n = 0; n < 5000; ++n) {
    u = sm.update(-(u - 3.0) * (u - 3.0));
    sin_esc.update(-u * u);
  }
  sm.reset();
  sin_esc.reset();
  EXPECT_EQ(fracpp_test::allocations(), before);
}

TEST(EscBlocks, BadInputNamesTheParameter) {
  const auto sm = [](auto change) {
    SlidingModeEscOptions o = quadratic_sm_options(0.5);
    change(o);
    return message_of([&] { SlidingModeEsc esc(o); });
  };
  EXPECT_NE(sm([](SlidingModeEscOptions& o) { o.q = 0.0; }).find("q must be in (0, 1]"), std::string::npos);
  EXPECT_NE(sm([](SlidingModeEscOptions& o) { o.q = 1.5; }).find("q must be in (0, 1]"), std::string::npos);
  EXPECT_NE(sm([](SlidingModeEscOptions& o) { o.gamma0 = 0.0; }).find("gamma0"), std::string::npos);
  EXPECT_NE(sm([](SlidingModeEscOptions& o) { o.gamma1 = -1.0; }).find("gamma1"), std::string::npos);
  EXPECT_NE(sm([](SlidingModeEscOptions& o) { o.gamma2 = -1.0; }).find("gamma2"), std::string::npos);
  EXPECT_NE(sm([](SlidingModeEscOptions& o) { o.k_min = 0.0; }).find("k_min"), std::string::npos);
  EXPECT_NE(sm([](SlidingModeEscOptions& o) { o.alpha = 0.0; }).find("alpha"), std::string::npos);
  EXPECT_NE(sm([](SlidingModeEscOptions& o) { o.alpha1 = -2.0; }).find("alpha1"), std::string::npos);
  EXPECT_NE(sm([](SlidingModeEscOptions& o) { o.k_r2 = -1.0; }).find("k_r2"), std::string::npos);
  EXPECT_NE(sm([](SlidingModeEscOptions& o) { o.u0 = 5.0, o.u_max = 1.0; }).find("u0"), std::string::npos);
  const auto sine = [](auto change) {
    SinusoidalEscOptions o;
    change(o);
    return message_of([&] { SinusoidalEsc esc(o); });
  };
  EXPECT_NE(sine([](SinusoidalEscOptions& o) { o.a = 0.0; }).find("a must be > 0"), std::string::npos);
  EXPECT_NE(sine([](SinusoidalEscOptions& o) { o.omega = 1000.0; }).find("omega"), std::string::npos);
  EXPECT_NE(sine([](SinusoidalEscOptions& o) { o.k = 0.0; }).find("k must be nonzero"), std::string::npos);
  EXPECT_NE(sine([](SinusoidalEscOptions& o) { o.omega_h = -1.0; }).find("omega_h"), std::string::npos);
  SlidingModeEsc esc(quadratic_sm_options(0.5));
  EXPECT_THROW(esc.update(std::nan("")), std::invalid_argument);
  EXPECT_EQ(esc.steps(), 0);
  const auto unstable = message_of([] {
    PlasmaCaseOptions o;
    o.actuator_num = Eigen::Vector2d(0.0, 0.2);
    o.actuator_den = Eigen::Vector2d(1.0, -1.2);  // pole at z = 1.2
    PlasmaMatchingCase c(o);
  });
  EXPECT_NE(unstable.find("actuator_den"), std::string::npos) << unstable;
  // The actuator samples at 10 Hz: its interval must be a multiple of the process dt.
  EXPECT_NE(message_of([] {
              PlasmaCaseOptions o;
              o.actuator_dt = 0.015;
              PlasmaMatchingCase c(o);
            }).find("actuator_dt"),
            std::string::npos);
}

// The textbook L match (Pozar, Microwave Engineering, sec. 5.1): series X = sqrt(R (R_s - R)) - X_p
// and shunt B = sqrt((R_s - R) / R) / R_s give Z_in = R_s, so P_l = P_f and Gamma = 0.
TEST(PlasmaCase, ExactLMatchDeliversTheForwardPower) {
  MatchingNetwork net;
  const double w = 2.0 * kPi * net.frequency;
  const cd zp(5.0, -30.0);
  const double xs = std::sqrt(5.0 * 45.0);
  net.inductance = (xs + 30.0) / w;
  const double c_pf = std::sqrt(45.0 / 5.0) / 50.0 / w * 1e12;
  EXPECT_NEAR(load_power(net, c_pf, zp), 1000.0, 1e-9);
  EXPECT_NEAR(std::abs(reflection_coefficient(net, c_pf, zp)), 0.0, 1e-12);
  const MatchingOptimum best = optimal_capacitance(net, zp, 100.0, 2000.0);
  EXPECT_NEAR(best.capacitance, c_pf, 1e-3);
  // Lossless network: P_l + |Gamma|^2 P_f = P_f at any C.
  for (double c : {200.0, 705.0, 1500.0}) {
    const double g = std::abs(reflection_coefficient(net, c, zp));
    EXPECT_NEAR(load_power(net, c, zp) + g * g * 1000.0, 1000.0, 1e-9);
  }
}

TEST(PlasmaCase, NominalRecipeGivesTheNominalImpedance) {
  const PlasmaModel m;
  const cd z = plasma_impedance(m, m.nominal);
  EXPECT_NEAR(z.real(), 5.0, 1e-12);
  EXPECT_NEAR(z.imag(), -30.0, 1e-12);
}

// Actuator of eq. 5.28: one sample of delay, then 0.04 du, and the final value G(1) du.
TEST(PlasmaCase, ActuatorStepIsTheDifferenceEquation) {
  PlasmaCaseOptions o;
  o.drift.temperature_amplitude = 0.0;
  o.drift.pressure_step = 0.0;
  o.drift.gas_flow_noise = 0.0;
  PlasmaMatchingCase plant(o);
  const double du = 100.0, c0 = o.c_initial;
  std::vector<double> c;
  for (int n = 0; n < 1000; ++n) {
    plant.step(c0 + du);
    c.push_back(plant.capacitance());
  }
  EXPECT_EQ(c[0], c0);
  EXPECT_EQ(c[9], c0);
  EXPECT_NEAR(c[10], c0 + 0.04 * du, 1e-12);
  EXPECT_NEAR(c[20], c0 + (1.48 * 0.04 + 0.04 + 0.0288) * du, 1e-12);
  EXPECT_NEAR(c.back(), c0 + 0.0688 / (0.26 * 0.26) * du, 1e-9);
}

TEST(PlasmaCase, ClosedLoopRunReportsTheMovingOptimum) {
  PlasmaCaseOptions o;
  SlidingModeEscOptions e;
  e.dt = o.dt;
  e.u0 = o.c_initial;
  e.u_min = o.c_min;
  e.u_max = o.c_max;
  e.y_r0 = 1100.0;
  SlidingModeEsc esc(e);
  const PlasmaEscResult r = run_plasma_esc(o, esc, 1.0);
  ASSERT_EQ(r.time.size(), 100);
  for (Eigen::Index n = 0; n < r.time.size(); ++n) {
    const PlasmaRecipe rec{r.temperature(n), r.pressure(n), r.gas_flow(n)};
    const cd zp = plasma_impedance(o.plasma, rec);
    EXPECT_NEAR(r.load_power(n), load_power(o.network, r.capacitance(n), zp), 1e-9);
    EXPECT_GE(r.optimum_power(n) + 1e-9, r.load_power(n));
  }
  SinusoidalEscOptions s;
  s.dt = 0.02;
  SinusoidalEsc wrong_dt(s);
  EXPECT_THROW(run_plasma_esc(o, wrong_dt, 1.0), std::invalid_argument);
}

TEST(RunEsc, NonFiniteOutputStopsWithAStatus) {
  SinusoidalEscOptions o;
  SinusoidalEsc esc(o);
  int calls = 0;
  const EscResponse r = run_esc([&calls](double u) { return ++calls > 50 ? std::nan("") : -u * u; }, esc, 1000);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.time.size(), 50);
  EXPECT_NE(r.message.find("not finite"), std::string::npos);
}

}  // namespace
