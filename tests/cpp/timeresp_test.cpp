#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "fracpp/lti/fotf_sum.hpp"
#include "fracpp/lti/timeresp.hpp"
#include "fracpp/special/mittag_leffler.hpp"

namespace {
using fracpp::Fotf;
using fracpp::ResponseMethod;
using fracpp::ResponseOptions;
using fracpp::Siso;
using Eigen::VectorXd;

constexpr double kPi = 3.14159265358979323846;

// Runs f and returns the message of the std::invalid_argument it throws ("" if none).
template <class F>
std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

ResponseOptions with_method(ResponseMethod m) {
  ResponseOptions o;
  o.method = m;
  return o;
}

TEST(StepResponse, MatchesMittagLefflerClosedForm) {
  // 1/(s^a + 1) has the step response 1 - E_a(-t^a).
  for (double a : {0.5, 0.7, 1.3}) {
    const Fotf G(VectorXd::Constant(1, 1.0), VectorXd::Zero(1), (VectorXd(2) << 1.0, 1.0).finished(),
                 (VectorXd(2) << a, 0.0).finished());
    const VectorXd t = VectorXd::LinSpaced(101, 0.0, 10.0);
    const fracpp::TimeResponse r = fracpp::step_response(G, t);
    ASSERT_EQ(r.outputs.rows(), 1);
    ASSERT_EQ(r.outputs.cols(), t.size());
    EXPECT_TRUE(r.success) << r.message;
    EXPECT_EQ(r.method, "nilt");
    EXPECT_EQ(r.outputs(0, 0), 0.0);
    for (Eigen::Index i = 1; i < t.size(); ++i) {
      const double exact = 1.0 - fracpp::mittag_leffler(-std::pow(t(i), a), a);
      EXPECT_NEAR(r.outputs(0, i), exact, 1e-8) << "alpha " << a << ", t " << t(i);
    }
    const fracpp::TimeResponse d = fracpp::step_response(G, t, with_method(ResponseMethod::dehoog));
    EXPECT_EQ(d.method, "dehoog");
    EXPECT_NEAR(d.outputs(0, 50), 1.0 - fracpp::mittag_leffler(-std::pow(t(50), a), a), 1e-6);
  }
}

TEST(StepResponse, DelayedFirstOrderIsShiftedExactly) {
  // 2 e^{-1.5 s} / (3 s + 1): y = 2 (1 - exp(-(t - L) / T)) for t >= L, 0 before.
  const Fotf G = Fotf::parse("2*exp(-1.5*s)/(3*s + 1)");
  const VectorXd t = (VectorXd(7) << 0.0, 1.0, 1.4999, 1.5, 1.6, 4.0, 20.0).finished();
  const fracpp::TimeResponse r = fracpp::step_response(G, t);
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    const double exact = t(i) < 1.5 ? 0.0 : 2.0 * (1.0 - std::exp(-(t(i) - 1.5) / 3.0));
    EXPECT_NEAR(r.outputs(0, i), exact, 1e-10) << "t " << t(i);
  }
  EXPECT_EQ(r.outputs(0, 2), 0.0);
  EXPECT_EQ(r.outputs(0, 3), 0.0);
}

TEST(StepResponse, BiproperValueAtTheDelayIsTheLimitFromTheRight) {
  // (s + 2) / (s + 1) e^{-s}: y = 2 - exp(-(t - 1)) for t >= 1, so y(1) = 1 (not 0, not 1/2).
  const Fotf G = Fotf::parse("(s + 2)*exp(-s)/(s + 1)");
  const VectorXd t = (VectorXd(4) << 0.5, 1.0, 2.0, 5.0).finished();
  const fracpp::TimeResponse r = fracpp::step_response(G, t);
  EXPECT_EQ(r.outputs(0, 0), 0.0);
  for (Eigen::Index i = 1; i < t.size(); ++i) EXPECT_NEAR(r.outputs(0, i), 2.0 - std::exp(-(t(i) - 1.0)), 1e-10);
}

TEST(StepResponse, DifferentlyDelayedSumIsTheSumOfShiftedClosedForms) {
  const fracpp::FotfSum g = fracpp::delayed_sum(Fotf::parse("exp(-s)/(s+1)"), Fotf::parse("2*exp(-3*s)/(s^0.5+1)"));
  const VectorXd t = VectorXd::LinSpaced(33, 0.0, 8.0);
  const fracpp::TimeResponse r = fracpp::step_response(Siso(g), t);
  EXPECT_TRUE(r.success) << r.message;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    double exact = 0.0;
    if (t(i) >= 1.0) exact += 1.0 - std::exp(-(t(i) - 1.0));
    if (t(i) > 3.0) exact += 2.0 * (1.0 - fracpp::mittag_leffler(-std::sqrt(t(i) - 3.0), 0.5));
    EXPECT_NEAR(r.outputs(0, i), exact, 1e-9) << "t " << t(i);
  }
}

TEST(StepResponse, SolverAndRationalTrackTheClosedForm) {
  const Fotf G = Fotf::parse("1/(s^0.5 + 1)");
  const VectorXd t = VectorXd::LinSpaced(501, 0.0, 5.0);
  const fracpp::TimeResponse s = fracpp::step_response(G, t, with_method(ResponseMethod::solver));
  const fracpp::TimeResponse c = fracpp::step_response(G, t, with_method(ResponseMethod::rational));
  EXPECT_EQ(s.method, "solver");
  EXPECT_EQ(c.method, "rational");
  EXPECT_EQ(s.error_estimate.size(), 0);
  EXPECT_TRUE(c.success) << c.message;
  for (Eigen::Index i = 100; i < t.size(); i += 100) {
    const double exact = 1.0 - fracpp::mittag_leffler(-std::sqrt(t(i)), 0.5);
    EXPECT_NEAR(s.outputs(0, i), exact, 1e-3);
    EXPECT_NEAR(c.outputs(0, i), exact, 1e-2);
  }
}

TEST(ImpulseResponse, HalfIntegratorIsOneOverSqrtPiT) {
  const Fotf G = Fotf::parse("1/s^0.5");
  const VectorXd t = VectorXd::LinSpaced(51, 0.0, 5.0);
  const fracpp::TimeResponse r = fracpp::impulse_response(G, t);
  EXPECT_TRUE(std::isinf(r.outputs(0, 0)));
  for (Eigen::Index i = 1; i < t.size(); ++i) EXPECT_NEAR(r.outputs(0, i), 1.0 / std::sqrt(kPi * t(i)), 1e-9);
}

TEST(ImpulseResponse, BiproperGivesTheRegularPart) {
  // (s + 2) / (s + 1) = 1 + 1 / (s + 1): e^{-t} for t > 0.
  const VectorXd t = (VectorXd(3) << 0.5, 1.0, 3.0).finished();
  const fracpp::TimeResponse r = fracpp::impulse_response(Fotf::parse("(s+2)/(s+1)"), t);
  for (Eigen::Index i = 0; i < t.size(); ++i) EXPECT_NEAR(r.outputs(0, i), std::exp(-t(i)), 1e-10);
}

TEST(ForcedResponse, RampThroughFirstOrderLag) {
  // u = t through 1/(s + 1): y = t - 1 + e^{-t}; the input is piecewise linear, so exact.
  const VectorXd t = VectorXd::LinSpaced(201, 0.0, 10.0);
  const fracpp::TimeResponse r = fracpp::forced_response(Fotf::parse("1/(s+1)"), t, t);
  EXPECT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.error_estimate.cols(), t.size());
  for (Eigen::Index i = 0; i < t.size(); ++i) EXPECT_NEAR(r.outputs(0, i), t(i) - 1.0 + std::exp(-t(i)), 1e-9);
}

TEST(ForcedResponse, SineThroughFirstOrderLagMatchesClosedForm) {
  // u = sin(w t) through 1/(T s + 1) from rest:
  // y = (sin(w t) - w T cos(w t) + w T e^{-t/T}) / (1 + (w T)^2).
  // The linear interpolation of the sine differs from it by at most dt^2 w^2 / 8 = 5e-7.
  const double T = 0.8, w = 2.0;
  const VectorXd t = VectorXd::LinSpaced(10001, 0.0, 10.0);
  const VectorXd u = (w * t.array()).sin();
  const fracpp::TimeResponse r = fracpp::forced_response(Fotf::parse("1/(0.8*s + 1)"), t, u);
  EXPECT_TRUE(r.success) << r.message;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    const double wt = w * t(i), wT = w * T;
    const double exact = (std::sin(wt) - wT * std::cos(wt) + wT * std::exp(-t(i) / T)) / (1.0 + wT * wT);
    worst = std::max(worst, std::abs(r.outputs(0, i) - exact));
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(ForcedResponse, InputStartingAtALaterTimeIsShifted) {
  // A unit step starting at t0 = 2 through 1/(s + 1): 1 - e^{-(t - t0)}.
  const VectorXd t = VectorXd::LinSpaced(41, 2.0, 6.0);
  const fracpp::TimeResponse r = fracpp::forced_response(Fotf::parse("1/(s+1)"), t, VectorXd::Ones(t.size()));
  for (Eigen::Index i = 0; i < t.size(); ++i) EXPECT_NEAR(r.outputs(0, i), 1.0 - std::exp(-(t(i) - 2.0)), 1e-9);
}

TEST(MimoResponse, ShapesAndElementsMatchClosedForms) {
  // [[1/(s+1), 2 e^{-0.5 s}/(s+1)], [1/s^0.5, -e^{-2 s}/(3 s + 1)]]
  const std::vector<Siso> P = {Fotf::parse("1/(s+1)"), Fotf::parse("2*exp(-0.5*s)/(s+1)"), Fotf::parse("1/s^0.5"),
                               Fotf::parse("-exp(-2*s)/(3*s+1)")};
  const VectorXd t = VectorXd::LinSpaced(41, 0.0, 4.0);
  auto step = [](int k, double x) {
    switch (k) {
      case 0: return 1.0 - std::exp(-x);
      case 1: return x < 0.5 ? 0.0 : 2.0 * (1.0 - std::exp(-(x - 0.5)));
      case 2: return 2.0 * std::sqrt(x / kPi);
      default: return x < 2.0 ? 0.0 : -(1.0 - std::exp(-(x - 2.0) / 3.0));
    }
  };
  const fracpp::TimeResponse r = fracpp::step_response(P, 2, 2, t);
  EXPECT_EQ(r.noutputs, 2);
  EXPECT_EQ(r.ninputs, 2);
  ASSERT_EQ(r.outputs.rows(), 4);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.message, "converged");
  for (int k = 0; k < 4; ++k) {
    for (Eigen::Index i = 0; i < t.size(); ++i) EXPECT_NEAR(r.outputs(k, i), step(k, t(i)), 1e-9) << k;
  }
  EXPECT_EQ(fracpp::impulse_response(P, 2, 2, t).outputs.rows(), 4);
  // Steps of 1 on input 0 and 0.5 on input 1.
  Eigen::MatrixXd u(2, t.size());
  u.row(0).setOnes();
  u.row(1).setConstant(0.5);
  const fracpp::TimeResponse f = fracpp::forced_response(P, 2, 2, t, u);
  ASSERT_EQ(f.outputs.rows(), 2);
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(f.outputs(0, i), step(0, t(i)) + 0.5 * step(1, t(i)), 1e-8);
    EXPECT_NEAR(f.outputs(1, i), step(2, t(i)) + 0.5 * step(3, t(i)), 1e-8);
  }
}

TEST(StateSpaceResponse, ScalarStepIsMittagLeffler) {
  // D^a x = -x + u, y = x: x = 1 - E_a(-t^a).
  const double a = 0.6;
  const fracpp::LinearFodeModel sys(Eigen::MatrixXd::Constant(1, 1, -1.0), Eigen::MatrixXd::Ones(1, 1),
                                    Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1), a);
  const VectorXd t = VectorXd::LinSpaced(21, 0.0, 4.0);
  const fracpp::TimeResponse r = fracpp::step_response(sys, t);
  EXPECT_EQ(r.method, "exact");
  ASSERT_EQ(r.states.rows(), 1);
  for (Eigen::Index i = 1; i < t.size(); ++i) {
    EXPECT_NEAR(r.outputs(0, i), 1.0 - fracpp::mittag_leffler(-std::pow(t(i), a), a), 1e-9);
  }
}

TEST(TimeResponseErrors, MessagesNameTheProblem) {
  const Fotf G = Fotf::parse("1/(s+1)");
  EXPECT_EQ(invalid_argument_message([&] { fracpp::step_response(G, (VectorXd(3) << -1.0, 0.0, 1.0).finished()); }),
            "timepts must be >= 0, element 0 is -1.0");
  EXPECT_EQ(invalid_argument_message([&] {
              fracpp::step_response(G, (VectorXd(2) << 0.0, std::numeric_limits<double>::quiet_NaN()).finished());
            }),
            "timepts must be finite, element 1 is not");
  EXPECT_EQ(invalid_argument_message([&] { fracpp::step_response(G, VectorXd()); }), "timepts must not be empty");
  EXPECT_EQ(invalid_argument_message([] { fracpp::default_times(-2.0); }),
            "timepts as a final time must be finite and > 0, got -2.0");
  EXPECT_EQ(invalid_argument_message([] { fracpp::parse_response_method("euler"); }),
            "method must be one of ('auto', 'nilt', 'dehoog', 'solver', 'rational'), got 'euler'");
  EXPECT_EQ(invalid_argument_message([] {
              fracpp::impulse_response(Fotf::parse("s^2/(s+1)"), VectorXd::Ones(1));
            }),
            "the system is not proper (numerator order 2 > denominator order 1): its impulse response contains a "
            "distribution (an impulse or a fractional derivative of one) at t = 0 and cannot be sampled");
  EXPECT_NE(invalid_argument_message([] { fracpp::step_response(Fotf::parse("s^1.5/(s^0.5+1)"), VectorXd::Ones(1)); })
                .find("distribution"),
            std::string::npos);
  EXPECT_EQ(invalid_argument_message([&] {
              fracpp::forced_response(G, (VectorXd(3) << 0.0, 0.1, 0.3).finished(), VectorXd::Ones(3));
            }),
            "timepts must be uniformly spaced for forced_response");
  EXPECT_EQ(invalid_argument_message([&] {
              fracpp::forced_response(G, (VectorXd(3) << 0.0, 0.1, 0.2).finished(), VectorXd::Ones(2));
            }),
            "inputs must have shape (1, 3), got (1, 2)");
  EXPECT_EQ(invalid_argument_message([&] {
              fracpp::impulse_response(G, VectorXd::Ones(2), with_method(ResponseMethod::solver));
            }),
            "method='solver' is available for step and forced responses only");
  EXPECT_EQ(invalid_argument_message([] {
              fracpp::step_response(Fotf::parse("exp(-s)/(s+1)"), VectorXd::LinSpaced(3, 0.0, 1.0),
                                    with_method(ResponseMethod::solver));
            }),
            "method='solver' needs a delay-free system (use method='nilt')");
  EXPECT_NE(invalid_argument_message([&] {
              fracpp::step_response(std::vector<Siso>{G, G}, 2, 2, VectorXd::Ones(1));
            }).find("noutputs * ninputs = 4"),
            std::string::npos);
}

}  // namespace
