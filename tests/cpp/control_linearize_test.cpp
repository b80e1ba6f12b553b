#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "fracpp/control/linearize.hpp"
#include "fracpp/solvers/stepper.hpp"
#include "fracpp/special/mittag_leffler.hpp"

#include "allocation_counter.hpp"

namespace {
using namespace fracpp;
using namespace fracpp::control;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// D^alpha x1 = x2, D^alpha x2 = -sin x1 + (2 + cos x1) u, y = x1: u = (v + sin x1) / (2 + cos x1).
AffineFoSystem pendulum(double alpha) {
  AffineFoSystem s;
  s.alpha = alpha;
  s.n_states = 2;
  s.n_inputs = s.n_outputs = 1;
  s.f = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> out) {
    out(0) = x(1);
    out(1) = -std::sin(x(0));
  };
  s.g = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<MatrixXd> out) {
    out(0, 0) = 0.0;
    out(1, 0) = 2.0 + std::cos(x(0));
  };
  s.h = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> out) { out(0) = x(0); };
  return s;
}

MatrixXd box_points(double half_width, int n) {
  MatrixXd p(2, n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      p(0, i * n + j) = -half_width + 2.0 * half_width * i / (n - 1);
      p(1, i * n + j) = -half_width + 2.0 * half_width * j / (n - 1);
    }
  return p;
}

template <class F>
std::string domain_message(F&& f) {
  try {
    f();
  } catch (const std::domain_error& e) {
    return e.what();
  }
  return "no std::domain_error";
}

TEST(InputOutputLinearize, PendulumControlIsTheClosedForm) {
  const LinearizingControl lc = input_output_linearize(pendulum(0.8), VectorXd::Zero(2), box_points(1.5, 5));
  ASSERT_EQ(lc.relative_degree().size(), 1);
  EXPECT_EQ(lc.relative_degree()(0), 2);
  EXPECT_EQ(lc.linear_dimension(), 2);
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  EXPECT_TRUE(lc.A().isApprox(A));
  EXPECT_TRUE(lc.B().isApprox(B));
  EXPECT_NEAR((lc.transform_matrix() - MatrixXd::Identity(2, 2)).norm(), 0.0, 1e-7);
  for (double x1 : {-1.2, 0.3, 1.4})
    for (double x2 : {-0.7, 0.9})
      for (double v : {-2.0, 0.5}) {
        const VectorXd x = (VectorXd(2) << x1, x2).finished();
        const double exact = (v + std::sin(x1)) / (2.0 + std::cos(x1));
        EXPECT_NEAR(lc.evaluate(x, VectorXd::Constant(1, v))(0), exact, 1e-8);
        EXPECT_NEAR(lc.sigma(x)(0, 0), 1.0 / (2.0 + std::cos(x1)), 1e-8);
      }
}

// The closed loop v = -k1 x1 - k2 x2 is D^alpha z = Acl z; Acl = [0 1; -2 -3] has eigenvalues -1, -2,
// so z(t) = V diag(E_alpha(lambda t^alpha)) V^-1 z(0) (the Mittag-Leffler closed form).
TEST(LinearizedModel, PendulumClosedLoopIsTheLinearMittagLefflerResponse) {
  const double alpha = 0.8, dt = 1e-3;
  const LinearizingControl lc = input_output_linearize(pendulum(alpha), VectorXd::Zero(2), box_points(1.0, 3));
  MatrixXd K(1, 2);
  K << 2.0, 3.0;
  auto model = std::make_shared<const LinearizedModel>(lc, K);
  StepperOptions so;
  so.memory = StepperMemory::full;
  FractionalStepper stepper(model, dt, so);
  const VectorXd z0 = (VectorXd(2) << 0.5, 0.0).finished();
  stepper.reset(z0);
  MatrixXd V(2, 2);
  V << 1, 1, -1, -2;  // eigenvectors of Acl for -1, -2
  const VectorXd c = V.inverse() * z0;
  double worst = 0.0;
  VectorXd y(1);
  for (int k = 0; k <= 3000; ++k) {
    stepper.step(VectorXd::Zero(1), y);
    const double t = k * dt;
    const double e1 = mittag_leffler(-std::pow(t, alpha), alpha), e2 = mittag_leffler(-2.0 * std::pow(t, alpha), alpha);
    const double exact = V(0, 0) * c(0) * e1 + V(0, 1) * c(1) * e2;
    worst = std::max(worst, std::abs(y(0) - exact));
  }
  // The product-integration rule's error at dt = 1e-3 (the solution behaves like t^alpha at 0).
  EXPECT_LT(worst, 2e-5);
}

// Eq. 3.90: D^alpha x1 = -x2, D^alpha x2 = x1 - 2 sin(x1 + x2 + 0.5) + x2^2 + u; with the text's
// target A = [0 -1; 1 0] the control is u = 2 sin(x1 + x2 + 0.5) - x2^2 + v.
TEST(InputStateLinearize, TextExampleWithItsTargetMatrix) {
  AffineFoSystem s;
  s.alpha = 0.7;
  s.n_states = 2;
  s.n_inputs = s.n_outputs = 1;
  s.f = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> out) {
    out(0) = -x(1);
    out(1) = x(0) - 2.0 * std::sin(x(0) + x(1) + 0.5) + x(1) * x(1);
  };
  s.g = [](const Eigen::Ref<const VectorXd>&, Eigen::Ref<MatrixXd> out) { out << 0.0, 1.0; };
  s.h = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> out) { out(0) = x(0); };
  MatrixXd A(2, 2);
  A << 0, -1, 1, 0;
  const LinearizingControl lc = input_state_linearize(s, VectorXd::Zero(2), box_points(2.0, 4), {}, &A);
  EXPECT_NEAR(lc.u0()(0), 2.0 * std::sin(0.5), 1e-12);
  for (double x1 : {-1.0, 0.4})
    for (double x2 : {-1.5, 0.8}) {
      const VectorXd x = (VectorXd(2) << x1, x2).finished();
      EXPECT_NEAR(lc.evaluate(x, VectorXd::Constant(1, 0.3))(0), 2.0 * std::sin(x1 + x2 + 0.5) - x2 * x2 + 0.3, 1e-12);
    }
  // Default target: the Jacobian linearization at the origin, A = [0 -1; 1 - 2 cos 0.5, -2 cos 0.5].
  const LinearizingControl lj = input_state_linearize(s, VectorXd::Zero(2), box_points(2.0, 4));
  EXPECT_NEAR(lj.A()(1, 0), 1.0 - 2.0 * std::cos(0.5), 1e-8);
  EXPECT_NEAR(lj.A()(1, 1), -2.0 * std::cos(0.5), 1e-8);
  // A target whose unactuated row differs from f's is refused.
  MatrixXd bad = A;
  bad(0, 0) = 1.0;
  EXPECT_NE(domain_message([&] { input_state_linearize(s, VectorXd::Zero(2), box_points(1.0, 3), {}, &bad); })
                .find("not affine"),
            std::string::npos);
}

TEST(Linearize, FailingConditionsNameThemselves) {
  AffineFoSystem s = pendulum(0.6);
  // Unmatched nonlinearity in the unactuated equation: D^alpha x1 = x2 + x1^2.
  s.f = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> out) {
    out(0) = x(1) + x(0) * x(0);
    out(1) = 0.0;
  };
  const MatrixXd pts = box_points(1.0, 3);
  EXPECT_NE(domain_message([&] { input_state_linearize(s, VectorXd::Zero(2), pts); }).find("not affine"),
            std::string::npos);
  EXPECT_NE(domain_message([&] { input_output_linearize(s, VectorXd::Zero(2), pts); }).find("chain rule"),
            std::string::npos);
  // L_g h = 0 at x0 but not elsewhere: G = [x1; 1], y = x1.
  AffineFoSystem r = pendulum(0.6);
  r.g = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<MatrixXd> out) { out << x(0), 1.0; };
  EXPECT_NE(domain_message([&] { input_output_linearize(r, VectorXd::Zero(2), pts); })
                .find("relative degree of output 0 is not defined"),
            std::string::npos);
  // Decoupling matrix singular inside the region: G = [0; x1].
  AffineFoSystem q = pendulum(0.6);
  q.g = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<MatrixXd> out) { out << 0.0, 1.0 + x(0); };
  EXPECT_NE(domain_message([&] { input_output_linearize(q, VectorXd::Zero(2), pts); }).find("decoupling matrix"),
            std::string::npos);
  // Range of G not constant.
  AffineFoSystem w = pendulum(0.6);
  w.g = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<MatrixXd> out) { out << x(1), 1.0; };
  EXPECT_NE(domain_message([&] { input_state_linearize(w, VectorXd::Zero(2), pts); }).find("not matched"),
            std::string::npos);
  // Nonlinear output.
  AffineFoSystem o = pendulum(0.6);
  o.h = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> out) { out(0) = std::sin(x(0)); };
  EXPECT_NE(domain_message([&] { input_output_linearize(o, VectorXd::Zero(2), pts); }).find("h is not affine"),
            std::string::npos);
}

TEST(Linearize, BadInputIsRefused) {
  AffineFoSystem s = pendulum(2.5);
  EXPECT_NE(domain_message([&] { input_output_linearize(s, VectorXd::Zero(2), MatrixXd(2, 0)); }).find("alpha"),
            std::string::npos);
  s.alpha = 0.5;
  const VectorXd nan_x = (VectorXd(2) << std::nan(""), 0.0).finished();
  EXPECT_THROW(input_output_linearize(s, nan_x, MatrixXd(2, 0)), std::invalid_argument);
  const LinearizingControl lc = input_output_linearize(s, VectorXd::Zero(2), MatrixXd(2, 0));
  EXPECT_THROW(lc.evaluate(nan_x, VectorXd::Zero(1)), std::invalid_argument);
  EXPECT_THROW(lc.evaluate(VectorXd::Zero(3), VectorXd::Zero(1)), std::invalid_argument);
  // A process model whose output is NaN somewhere: a clear error at that point, not a NaN control.
  AffineFoSystem n = pendulum(0.6);
  n.f = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> out) {
    out(0) = x(1);
    out(1) = x(0) > 2.0 ? std::nan("") : -std::sin(x(0));
  };
  const LinearizingControl ln = input_output_linearize(n, VectorXd::Zero(2), box_points(1.0, 3));
  EXPECT_NE(domain_message([&] { ln.evaluate((VectorXd(2) << 3.0, 0.0).finished(), VectorXd::Zero(1)); })
                .find("not finite"),
            std::string::npos);
  EXPECT_THROW(input_output_linearize(n, VectorXd::Zero(2), box_points(3.0, 3)), std::invalid_argument);
  // cos x1 = -2 never happens; E(x) = 0 where the input matrix vanishes: pi is outside the region.
  AffineFoSystem q = pendulum(0.6);
  q.g = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<MatrixXd> out) { out << 0.0, 1.0 + std::cos(x(0)); };
  const LinearizingControl lq = input_output_linearize(q, VectorXd::Zero(2), box_points(1.0, 3));
  const double pi = std::acos(-1.0);
  EXPECT_THROW(lq.evaluate((VectorXd(2) << pi, 0.0).finished(), VectorXd::Zero(1)), std::domain_error);
  LinearizationOptions bad;
  bad.tol = 0.0;
  EXPECT_THROW(input_output_linearize(s, VectorXd::Zero(2), MatrixXd(2, 0), bad), std::domain_error);
}

TEST(StaticInverse, QuadraticInverseIsTheClosedForm) {
  const StaticInverse inv([](double u) { return (-0.016 * u + 3.6) * u; }, 0.0, 100.0);
  for (double w : {0.0, 3.0, 57.5, 133.3, 199.9, 200.0}) {
    const double exact = (3.6 - std::sqrt(3.6 * 3.6 - 4.0 * 0.016 * w)) / (2.0 * 0.016);
    EXPECT_NEAR(inv(w), exact, 1e-9);
  }
  EXPECT_EQ(inv(250.0), 100.0);
  EXPECT_TRUE(inv.saturated());
  EXPECT_EQ(inv(-5.0), 0.0);
  const StaticInverse dec([](double u) { return -2.0 * u + 1.0; }, 0.0, 1.0);
  EXPECT_NEAR(dec(0.5), 0.25, 1e-12);
  EXPECT_NE(domain_message([] { StaticInverse([](double u) { return (-0.016 * u + 3.6) * u; }, 0.0, 150.0); })
                .find("not strictly monotone"),
            std::string::npos);
  EXPECT_THROW(StaticInverse([](double) { return std::nan(""); }, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(inv(std::nan("")), std::invalid_argument);
}

// The linearized chuck heater: y_ss(u(v)) = phi(p(u(v))) - 10 = y0 + v over the whole range
// (the closed-form quadratic, eq. 5.9 at steady state), and its y-v map is a line.
TEST(ChuckHeaterLinearization, SteadyStateMapIsLinearOverTheRange) {
  const ChuckHeaterLinearization lin = linearize_chuck_heater(40.0);
  EXPECT_NEAR(lin.v_min(), -50.0, 1e-9);
  EXPECT_NEAR(lin.v_max(), 150.0, 1e-9);
  for (double v = -50.0; v <= 150.0; v += 2.5) {
    const double u = lin.input(v);
    const double y = (-0.016 * u + 3.6) * u - 10.0;
    EXPECT_NEAR(y, 40.0 + v, 1e-8) << v;
  }
  EXPECT_NEAR(lin.control.A()(0, 0), -1.0 / 21.0, 1e-12);
  EXPECT_NEAR(lin.control.s(VectorXd::Constant(1, 123.0))(0), 50.0, 1e-12);
}

TEST(CompensatedFoPi, UpdateDoesNotAllocate) {
  FoPidBlockOptions o;
  o.dt = 1.0;
  o.antiwindup = AntiWindup::back_calculation;
  const ChuckHeaterLinearization lin = linearize_chuck_heater(0.0);
  CompensatedFoPi a(fopi(0.5, 0.05, 0.9), o, lin.inverse);
  o.u_min = 0.0;
  o.u_max = 100.0;
  CompensatedFoPi b(fopi(0.5, 0.05, 0.9), o, [](double r) { return 3.6 - 0.032 * std::max(0.0, r) / 2.0; });
  const LinearizingControl lc = input_output_linearize(pendulum(0.8), VectorXd::Zero(2), MatrixXd(2, 0));
  const LinearizingControl ls = input_state_linearize(chuck_heater_system(), VectorXd::Constant(1, 50.0), MatrixXd(1, 0));
  VectorXd x(2), v(1), u(1), xs = VectorXd::Constant(1, 70.0);
  x << 0.3, -0.2;
  v << 1.0;
  const long long before = fracpp_test::allocations();
  double sum = 0.0;
  for (int k = 0; k < 200; ++k) {
    sum += a.update(50.0, 10.0 + 0.1 * k) + b.update(50.0, 10.0 + 0.1 * k);
    lc.evaluate(x, v, u);
    sum += u(0);
    ls.evaluate(xs, v, u);
    sum += u(0);
  }
  EXPECT_EQ(fracpp_test::allocations(), before);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_GE(a.block().status().steps, 200);
}

TEST(CompensatedFoPi, GainScheduleRejectsNonPositiveGain) {
  FoPidBlockOptions o;
  o.dt = 1.0;
  CompensatedFoPi b(fopi(0.5, 0.05, 0.9), o, [](double r) { return r; });
  EXPECT_THROW(b.update(-1.0, 0.0), std::domain_error);
  identify::ChuckHeater plant(2.0);
  EXPECT_THROW(run_chuck_heater_loop(b, plant, VectorXd::Constant(3, 1.0)), std::invalid_argument);  // dt
}

}  // namespace
