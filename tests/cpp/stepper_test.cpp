// FractionalStepper and the kernel compression against closed forms (the reference values,
// Mittag-Leffler series summed here in long double, the Diethelm-Ford-Freed solution).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <memory>
#include <new>
#include <stdexcept>

#include "fracpp/solvers/model.hpp"
#include "fracpp/solvers/soe.hpp"
#include "fracpp/solvers/stepper.hpp"

#include "allocation_counter.hpp"

namespace {

using fracpp::FractionalStepper;
using fracpp::LinearFodeModel;
using fracpp::StepperMemory;
using fracpp::StepperOptions;

// E_{a,b}(z) by its power series in long double (|z| moderate).
std::complex<long double> ml_series(long double a, long double b, std::complex<long double> z) {
  std::complex<long double> sum = 0, zk = 1;
  for (int k = 0; k < 400; ++k) {
    const std::complex<long double> term = zk / std::tgamma(a * k + b);
    sum += term;
    if (k > 10 && std::abs(term) < 1e-22L * std::abs(sum)) break;
    zk *= z;
  }
  return sum;
}

std::shared_ptr<LinearFodeModel> scalar_model(double a, double b, double alpha) {
  return std::make_shared<LinearFodeModel>(Eigen::MatrixXd::Constant(1, 1, a),
                                           Eigen::MatrixXd::Constant(1, 1, b),
                                           Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1),
                                           alpha);
}

// Dissertation eq. 2.95.
std::shared_ptr<LinearFodeModel> dissertation_model() {
  Eigen::MatrixXd a(2, 2), b(2, 1), c(1, 2);
  a << 0, 1, -0.1, -0.2;
  b << 0, 1;
  c << 0.1, 0.3;
  return std::make_shared<LinearFodeModel>(a, b, c, Eigen::MatrixXd::Zero(1, 1), 0.7);
}

// Step response of (3 s^0.7 + 1)/(10 s^1.4 + 2 s^0.7 + 1), by partial fractions in lambda = s^0.7:
// L^-1[1/(s (s^a - l))] = t^a E_{a,a+1}(l t^a).
double dissertation_step(double t) {
  using C = std::complex<long double>;
  const long double a = 0.7L;
  const C l1(-0.1L, 0.3L), l2(-0.1L, -0.3L);
  const C r1 = (3.0L * l1 + 1.0L) / (10.0L * (l1 - l2));
  const long double ta = std::pow(static_cast<long double>(t), a);
  return static_cast<double>(2.0L * std::real(r1 * ta * ml_series(a, a + 1, l1 * ta)));
}

Eigen::MatrixXd run_constant(FractionalStepper& s, double u, Eigen::Index n) {
  return s.run(Eigen::MatrixXd::Constant(s.model().n_inputs(), n, u));
}

StepperOptions with_memory(StepperMemory m) {
  StepperOptions o;
  o.memory = m;
  return o;
}

TEST(KernelSoe, MatchesPowerKernelOverTheInterval) {
  for (double alpha : {0.2, 0.5, 0.8, 0.99, 1.3, 1.8}) {
    for (double tol : {1e-6, 1e-10}) {
      const auto soe = fracpp::fractional_kernel_soe(alpha, 0.01, 1e4, tol);
      double worst = 0.0;
      for (int i = 0; i <= 7919; ++i) {  // a grid the builder does not use
        const double t = 0.01 * std::pow(1e6, i / 7919.0);
        const double exact = std::pow(t, alpha - 1.0) / std::tgamma(alpha);
        worst = std::max(worst, std::abs(soe(t) - exact) / exact);
      }
      EXPECT_LT(worst, tol) << "alpha " << alpha << " tol " << tol;
      EXPECT_LT(soe.size(), tol > 1e-8 ? 50 : 85) << "alpha " << alpha;
    }
  }
  const auto one = fracpp::fractional_kernel_soe(1.0, 0.01, 1e4, 1e-8);
  EXPECT_EQ(one.size(), 1);
  EXPECT_DOUBLE_EQ(one(123.0), 1.0);
}

TEST(KernelSoe, RejectsBadArguments) {
  EXPECT_THROW(fracpp::fractional_kernel_soe(0.0, 0.01, 1.0, 1e-8), std::domain_error);
  EXPECT_THROW(fracpp::fractional_kernel_soe(2.0, 0.01, 1.0, 1e-8), std::domain_error);
  EXPECT_THROW(fracpp::fractional_kernel_soe(0.5, 0.0, 1.0, 1e-8), std::invalid_argument);
  EXPECT_THROW(fracpp::fractional_kernel_soe(0.5, 1.0, 0.5, 1e-8), std::invalid_argument);
  EXPECT_THROW(fracpp::fractional_kernel_soe(0.5, 0.01, 1.0, 1e-16), std::domain_error);
  EXPECT_THROW(fracpp::fractional_kernel_soe(0.5, 0.01, 1.0, 0.1), std::domain_error);
}

double relaxation_error(double dt, StepperMemory memory) {
  // D^0.8 y = -10 y, y(0) = 1: y(1) = E_0.8(-10) = 0.024902819761976537 (issue 3).
  FractionalStepper s(scalar_model(-10.0, 0.0, 0.8), dt, with_memory(memory));
  s.reset(Eigen::VectorXd::Ones(1));
  const Eigen::Index n = static_cast<Eigen::Index>(std::llround(1.0 / dt));
  const Eigen::MatrixXd y = run_constant(s, 0.0, n + 1);
  return std::abs(y(0, n) - 0.024902819761976537);
}

TEST(FullStepper, RelaxationConvergesWithObservedOrder) {
  double prev = relaxation_error(1.0 / 100, StepperMemory::full);
  EXPECT_LT(prev, 2e-3);
  for (double dt : {1.0 / 200, 1.0 / 400, 1.0 / 800}) {
    const double err = relaxation_error(dt, StepperMemory::full);
    const double order = std::log2(prev / err);
    EXPECT_GT(order, 0.95) << "dt " << dt;
    prev = err;
  }
  EXPECT_LT(prev, 2e-4);
}

TEST(BoundedStepper, RelaxationMatchesFullAndReference) {
  EXPECT_NEAR(relaxation_error(1.0 / 400, StepperMemory::bounded),
              relaxation_error(1.0 / 400, StepperMemory::full), 1e-9);
}

TEST(FullStepper, StepResponseOfOneStateModelMatchesMittagLeffler) {
  // D^a x = -2 x + u, u = 1: x = t^a E_{a,a+1}(-2 t^a).
  for (double alpha : {0.5, 0.9}) {
    const double dt = 1e-3;
    FractionalStepper s(scalar_model(-2.0, 1.0, alpha), dt, with_memory(StepperMemory::full));
    const Eigen::MatrixXd y = run_constant(s, 1.0, 2001);
    for (Eigen::Index k : {100, 500, 1000, 2000}) {
      const long double t = k * dt, ta = std::pow(t, static_cast<long double>(alpha));
      const double exact = static_cast<double>(ta * std::real(ml_series(alpha, alpha + 1, -2.0L * ta)));
      EXPECT_NEAR(y(0, k), exact, 2e-4) << "alpha " << alpha << " t " << static_cast<double>(t);
    }
  }
}

TEST(FullStepper, OrderAboveOneMatchesReference) {
  // D^1.8 y = 1 - y, y(0) = y'(0) = 0: y(5) = 0.90947621519843272 (issue 3).
  for (StepperMemory m : {StepperMemory::full, StepperMemory::bounded}) {
    FractionalStepper s(scalar_model(-1.0, 1.0, 1.8), 0.005, with_memory(m));
    const Eigen::MatrixXd y = run_constant(s, 1.0, 1001);
    EXPECT_NEAR(y(0, 1000), 0.90947621519843272, 2e-5);
  }
}

TEST(BoundedStepper, DissertationExampleStepResponse) {
  // Dissertation eq. 2.95 against the transfer function's closed form.
  for (StepperMemory m : {StepperMemory::full, StepperMemory::bounded}) {
    FractionalStepper s(dissertation_model(), 0.01, with_memory(m));
    const Eigen::MatrixXd y = run_constant(s, 1.0, 3001);
    for (Eigen::Index k : {50, 300, 1000, 3000}) {
      EXPECT_NEAR(y(0, k), dissertation_step(0.01 * k), 2e-4) << "k " << k;
    }
  }
}

Eigen::MatrixXd test_input(Eigen::Index n_inputs, Eigen::Index n, double dt) {
  Eigen::MatrixXd u(n_inputs, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = k * dt;
    for (Eigen::Index i = 0; i < n_inputs; ++i) {
      u(i, k) = (t > 5.0 * (i + 1) ? 1.0 : 0.0) + 0.5 * std::sin(0.3 * t + i) +
                0.2 * std::sin(2.1 * t) + (std::fmod(t, 40.0) < 20.0 ? 0.3 : -0.3);
    }
  }
  return u;
}

double relative_gap(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / (b.maxCoeff() - b.minCoeff());
}

TEST(BoundedStepper, StaysCloseToFullHistoryOverManySteps) {
  const Eigen::Index n = 20000;
  const double dt = 0.01;
  FractionalStepper full(dissertation_model(), dt, with_memory(StepperMemory::full));
  FractionalStepper bounded(dissertation_model(), dt, with_memory(StepperMemory::bounded));
  const Eigen::MatrixXd u = test_input(1, n, dt);
  const Eigen::MatrixXd yf = full.run(u), yb = bounded.run(u);
  EXPECT_LT(relative_gap(yb, yf), 1e-6);
  EXPECT_GT(relative_gap(yb, yf), 0.0);  // really a different computation
  EXPECT_LE(bounded.n_modes(), 2 * 64);  // ~60 modes per state at tol 1e-8, horizon 1e8 steps
  EXPECT_LT(bounded.memory_bytes(), 20000u);
  // Past the compression's horizon (here 200 steps) the tail mode keeps the error small.
  StepperOptions short_horizon;
  short_horizon.horizon_steps = 200;
  FractionalStepper beyond(dissertation_model(), dt, short_horizon);
  EXPECT_LT(relative_gap(beyond.run(u), yf), 1e-6);
}

TEST(BoundedStepper, MultiOrderModelStaysCloseToFull) {
  Eigen::MatrixXd a(3, 3), b(3, 2), c(2, 3), d = Eigen::MatrixXd::Zero(2, 2);
  a << -1, 0.5, 0, -0.3, -2, 0.4, 0.1, 0, -0.5;
  b << 1, 0, 0, 1, 0.5, 0.5;
  c << 1, 0, 0, 0, 1, 1;
  Eigen::VectorXd alpha(3);
  alpha << 0.4, 0.9, 1.5;
  auto model = std::make_shared<LinearFodeModel>(a, b, c, d, alpha);
  const Eigen::Index n = 10000;
  const double dt = 0.01;
  FractionalStepper full(model, dt, with_memory(StepperMemory::full));
  FractionalStepper bounded(model, dt, with_memory(StepperMemory::bounded));
  const Eigen::MatrixXd u = test_input(2, n, dt);
  EXPECT_LT(relative_gap(bounded.run(u), full.run(u)), 1e-6);
}

// D^alpha x = -x - x^3 + u, with or without an analytic Jacobian.
class CubicModel final : public fracpp::FodeModel {
 public:
  CubicModel(double alpha, bool analytic) : alpha_(Eigen::VectorXd::Constant(1, alpha)), analytic_(analytic) {}
  Eigen::Index n_states() const override { return 1; }
  Eigen::Index n_inputs() const override { return 1; }
  Eigen::Index n_outputs() const override { return 1; }
  const Eigen::VectorXd& alpha() const override { return alpha_; }
  void rhs(double, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
           Eigen::Ref<Eigen::VectorXd> dx) const override {
    dx(0) = -x(0) - x(0) * x(0) * x(0) + u(0);
  }
  void output(double, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>&,
              Eigen::Ref<Eigen::VectorXd> y) const override {
    y(0) = x(0);
  }
  bool jacobian(double, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>&,
                Eigen::Ref<Eigen::MatrixXd> jac) const override {
    if (!analytic_) return false;
    jac(0, 0) = -1.0 - 3.0 * x(0) * x(0);
    return true;
  }

 private:
  Eigen::VectorXd alpha_;
  bool analytic_;
};

// Diethelm, Ford & Freed 2002 example: exact y = t^8 - 3 t^(4 + a/2) + 9/4 t^a.
class DffModel final : public fracpp::FodeModel {
 public:
  explicit DffModel(double a) : a_(a), alpha_(Eigen::VectorXd::Constant(1, a)) {}
  Eigen::Index n_states() const override { return 1; }
  Eigen::Index n_inputs() const override { return 1; }
  Eigen::Index n_outputs() const override { return 1; }
  const Eigen::VectorXd& alpha() const override { return alpha_; }
  void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>&,
           Eigen::Ref<Eigen::VectorXd> dx) const override {
    const double a = a_;
    const double g = 1.5 * std::pow(t, a / 2) - std::pow(t, 4);
    dx(0) = 40320.0 / std::tgamma(9 - a) * std::pow(t, 8 - a) -
            3.0 * std::tgamma(5 + a / 2) / std::tgamma(5 - a / 2) * std::pow(t, 4 - a / 2) +
            2.25 * std::tgamma(a + 1) + g * g * g - std::pow(std::abs(x(0)), 1.5);
  }
  void output(double, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>&,
              Eigen::Ref<Eigen::VectorXd> y) const override {
    y(0) = x(0);
  }

 private:
  double a_;
  Eigen::VectorXd alpha_;
};

TEST(FullStepper, NonlinearDiethelmFordFreedConverges) {
  const double a = 0.5;
  auto exact = [a](double t) { return std::pow(t, 8) - 3 * std::pow(t, 4 + a / 2) + 2.25 * std::pow(t, a); };
  double prev = 0.0;
  for (int n : {40, 80, 160}) {
    FractionalStepper s(std::make_shared<DffModel>(a), 1.0 / n, with_memory(StepperMemory::full));
    const Eigen::MatrixXd y = run_constant(s, 0.0, n + 1);
    const double err = std::abs(y(0, n) - exact(1.0));
    if (prev > 0) {
      EXPECT_GT(std::log2(prev / err), 1.2) << "n " << n;
    }
    prev = err;
  }
  EXPECT_LT(prev, 1e-3);
}

TEST(BoundedStepper, NonlinearModelStaysCloseToFull) {
  for (bool analytic : {true, false}) {
    auto model = std::make_shared<CubicModel>(0.6, analytic);
    const Eigen::Index n = 8000;
    FractionalStepper full(model, 0.01, with_memory(StepperMemory::full));
    FractionalStepper bounded(model, 0.01, with_memory(StepperMemory::bounded));
    const Eigen::MatrixXd u = 2.0 * test_input(1, n, 0.01);
    EXPECT_LT(relative_gap(bounded.run(u), full.run(u)), 1e-6) << "analytic " << analytic;
  }
}

TEST(BoundedStepper, StiffLinearPlantStaysStable) {
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << -1e6, 0, 1, -1;
  b << 1e6, 0;
  auto model = std::make_shared<LinearFodeModel>(a, b, Eigen::MatrixXd::Identity(2, 2),
                                                 Eigen::MatrixXd::Zero(2, 1), 0.9);
  FractionalStepper s(model, 0.01);
  const Eigen::MatrixXd y = run_constant(s, 1.0, 5000);
  EXPECT_TRUE(y.allFinite());
  EXPECT_NEAR(y(0, 4999), 1.0, 1e-4);  // x1 -> 1 (fast), x2 -> 1 (slow, fractional tail)
  EXPECT_GT(y(1, 4999), 0.9);
  EXPECT_LT(y(1, 4999), 1.0);
}

void expect_no_allocation_per_step(FractionalStepper& s) {
  Eigen::VectorXd u = Eigen::VectorXd::Constant(s.model().n_inputs(), 0.7);
  Eigen::VectorXd y(s.model().n_outputs());
  for (int k = 0; k < 50; ++k) s.step(u, y);  // past the window, into the history
  const long long before = fracpp_test::allocations();
  for (int k = 0; k < 2000; ++k) {
    u(0) = std::sin(0.01 * k);
    s.step(u, y);
  }
  EXPECT_EQ(fracpp_test::allocations() - before, 0);
}

TEST(BoundedStepper, DoesNotAllocatePerStep) {
  {
    // The counter itself works.
    const long long before = fracpp_test::allocations();
    Eigen::VectorXd v(100);
    v.setZero();
    EXPECT_GE(fracpp_test::allocations() - before, 1);
  }
  Eigen::MatrixXd a = -Eigen::MatrixXd::Identity(4, 4) + 0.1 * Eigen::MatrixXd::Ones(4, 4);
  auto model = std::make_shared<LinearFodeModel>(a, Eigen::MatrixXd::Ones(4, 1), Eigen::MatrixXd::Ones(1, 4),
                                                 Eigen::MatrixXd::Zero(1, 1), 0.6);
  FractionalStepper linear(model, 0.01);
  expect_no_allocation_per_step(linear);
  FractionalStepper analytic(std::make_shared<CubicModel>(0.6, true), 0.01);
  expect_no_allocation_per_step(analytic);
  FractionalStepper numeric(std::make_shared<CubicModel>(1.4, false), 0.01);
  expect_no_allocation_per_step(numeric);
}

TEST(FractionalStepper, ResetReproducesTheRun) {
  for (StepperMemory m : {StepperMemory::full, StepperMemory::bounded}) {
    FractionalStepper s(dissertation_model(), 0.05, with_memory(m));
    const Eigen::MatrixXd u = test_input(1, 500, 0.05);
    const Eigen::MatrixXd y1 = s.run(u);
    EXPECT_EQ(s.steps_taken(), 500);
    s.reset();
    EXPECT_EQ(s.steps_taken(), 0);
    EXPECT_TRUE(s.state().isZero());
    const Eigen::MatrixXd y2 = s.run(u);
    EXPECT_EQ((y1 - y2).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(FractionalStepper, StepOneAtATimeEqualsBlockRun) {
  FractionalStepper a(dissertation_model(), 0.02), b(dissertation_model(), 0.02);
  const Eigen::MatrixXd u = test_input(1, 300, 0.02);
  const Eigen::MatrixXd yb = b.run(u);
  for (Eigen::Index k = 0; k < 300; ++k) EXPECT_EQ(a.step(u.col(k))(0), yb(0, k));
}

TEST(FractionalStepper, RejectsBadArguments) {
  auto model = dissertation_model();
  EXPECT_THROW(FractionalStepper(model, 0.0), std::invalid_argument);
  EXPECT_THROW(FractionalStepper(model, -0.1), std::invalid_argument);
  EXPECT_THROW(FractionalStepper(model, std::nan("")), std::invalid_argument);
  EXPECT_THROW(FractionalStepper(nullptr, 0.1), std::invalid_argument);
  StepperOptions o;
  o.tol = 1.0;
  EXPECT_THROW(FractionalStepper(model, 0.1, o), std::domain_error);
  o = StepperOptions{};
  o.window = 0;
  EXPECT_THROW(FractionalStepper(model, 0.1, o), std::invalid_argument);
  o = StepperOptions{};
  o.max_iterations = 0;
  EXPECT_THROW(FractionalStepper(model, 0.1, o), std::invalid_argument);
  o = StepperOptions{};
  o.horizon_steps = 5;  // below 10 * window
  EXPECT_THROW(FractionalStepper(model, 0.1, o), std::invalid_argument);
  o = StepperOptions{};
  o.newton_tol = 0.1;
  EXPECT_THROW(FractionalStepper(model, 0.1, o), std::domain_error);
  try {
    FractionalStepper(model, -0.1);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dt must be > 0"), std::string::npos) << e.what();
  }
  FractionalStepper s(model, 0.1);
  Eigen::VectorXd y(1);
  EXPECT_THROW(s.step(Eigen::VectorXd::Zero(2), y), std::invalid_argument);
  EXPECT_THROW(s.step(Eigen::VectorXd::Constant(1, std::nan("")), y), std::invalid_argument);
  EXPECT_THROW(s.step(Eigen::VectorXd::Constant(1, INFINITY), y), std::invalid_argument);
  Eigen::VectorXd y2(2);
  EXPECT_THROW(s.step(Eigen::VectorXd::Zero(1), y2), std::invalid_argument);
  EXPECT_THROW(s.run(Eigen::MatrixXd::Zero(2, 5)), std::invalid_argument);
  EXPECT_THROW(s.reset(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(s.reset(Eigen::VectorXd::Constant(2, std::nan(""))), std::invalid_argument);
  EXPECT_EQ(s.steps_taken(), 0);
}

// D^0.9 x = x^2: blows up in finite time from x0 = 1.
class BlowUpModel final : public fracpp::FodeModel {
 public:
  Eigen::Index n_states() const override { return 1; }
  Eigen::Index n_inputs() const override { return 1; }
  Eigen::Index n_outputs() const override { return 1; }
  const Eigen::VectorXd& alpha() const override { return alpha_; }
  void rhs(double, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>&,
           Eigen::Ref<Eigen::VectorXd> dx) const override {
    dx(0) = x(0) * x(0);
  }
  void output(double, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>&,
              Eigen::Ref<Eigen::VectorXd> y) const override {
    y(0) = x(0);
  }

 private:
  Eigen::VectorXd alpha_ = Eigen::VectorXd::Constant(1, 0.9);
};

TEST(FractionalStepper, DivergenceIsReportedNotSilent) {
  FractionalStepper s(std::make_shared<BlowUpModel>(), 0.05);
  s.reset(Eigen::VectorXd::Ones(1));
  Eigen::VectorXd u = Eigen::VectorXd::Zero(1), y(1);
  bool thrown = false;
  for (int k = 0; k < 1000 && !thrown; ++k) {
    try {
      s.step(u, y);
      EXPECT_TRUE(std::isfinite(y(0)));
    } catch (const std::runtime_error& e) {
      thrown = true;
      EXPECT_NE(std::string(e.what()).find("step"), std::string::npos);
    }
  }
  EXPECT_TRUE(thrown);
  EXPECT_TRUE(s.failed());
  EXPECT_TRUE(s.state().allFinite());
  EXPECT_THROW(s.step(u, y), std::runtime_error);
  s.reset(Eigen::VectorXd::Zero(1));
  EXPECT_FALSE(s.failed());
  s.step(u, y);
  EXPECT_EQ(y(0), 0.0);
}

}  // namespace
