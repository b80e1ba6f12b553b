#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <vector>

#include "fracpp/calculus/convolution.hpp"
#include "fracpp/calculus/weights.hpp"
#include "fracpp/common/interrupt.hpp"
#include "fracpp/solvers/fode.hpp"
#include "fracpp/solvers/nested_history.hpp"

namespace {

using fracpp::FodeMethod;
using Fn = std::function<void(double, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd>)>;
using Jac = std::function<void(double, const Eigen::VectorXd&, Eigen::Ref<Eigen::MatrixXd>)>;

// A model from lambdas (the test problems); Jacobian optional.
class LambdaModel final : public fracpp::FodeModel {
 public:
  LambdaModel(Eigen::VectorXd alpha, Fn f, Jac j = nullptr)
      : alpha_(std::move(alpha)), f_(std::move(f)), j_(std::move(j)) {}
  Eigen::Index n_states() const override { return alpha_.size(); }
  Eigen::Index n_inputs() const override { return 0; }
  Eigen::Index n_outputs() const override { return alpha_.size(); }
  const Eigen::VectorXd& alpha() const override { return alpha_; }
  void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
           const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> dx) const override {
    f_(t, x, dx);
  }
  void output(double, const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> y) const override {
    y = x;
  }
  bool jacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::MatrixXd> jac) const override {
    if (!j_) return false;
    j_(t, x, jac);
    return true;
  }

 private:
  Eigen::VectorXd alpha_;
  Fn f_;
  Jac j_;
};

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out(i++) = x;
  return out;
}

fracpp::FodeOptions with(FodeMethod m) {
  fracpp::FodeOptions o;
  o.method = m;
  return o;
}

const FodeMethod kAll[] = {FodeMethod::PredictorCorrector, FodeMethod::ProductTrapezoidal,
                           FodeMethod::Flmm2Bdf, FodeMethod::Flmm2Trapezoidal};

LambdaModel relaxation(bool with_jac) {
  return LambdaModel(
      vec({0.8}), [](double, const Eigen::VectorXd& y, Eigen::Ref<Eigen::VectorXd> f) { f = -10 * y; },
      with_jac ? Jac([](double, const Eigen::VectorXd&, Eigen::Ref<Eigen::MatrixXd> j) { j(0, 0) = -10; })
               : Jac());
}

LambdaModel second_order() {
  return LambdaModel(vec({1.8}), [](double, const Eigen::VectorXd& y, Eigen::Ref<Eigen::VectorXd> f) {
    f(0) = 1.0 - y(0);
  });
}

// Diethelm, Ford & Freed 2002, example with a = 0.5: exact y = t^8 - 3 t^(4+a/2) + 9/4 t^a.
constexpr double kDffA = 0.5;
double dff_exact(double t) {
  const double a = kDffA;
  return std::pow(t, 8) - 3 * std::pow(t, 4 + a / 2) + 2.25 * std::pow(t, a);
}
LambdaModel dff() {
  return LambdaModel(vec({kDffA}), [](double t, const Eigen::VectorXd& y, Eigen::Ref<Eigen::VectorXd> f) {
    const double a = kDffA;
    f(0) = 40320 / std::tgamma(9 - a) * std::pow(t, 8 - a) -
           3 * std::tgamma(5 + a / 2) / std::tgamma(5 - a / 2) * std::pow(t, 4 - a / 2) +
           2.25 * std::tgamma(a + 1) + std::pow(1.5 * std::pow(t, a / 2) - std::pow(t, 4), 3) -
           std::pow(std::abs(y(0)), 1.5);
  });
}

// Xue & Bai, multi-order problem 5: exact [t + 1, t^1.2 + 0.5, t^1.8 + 0.3].
LambdaModel xue_bai() {
  return LambdaModel(vec({0.5, 0.2, 0.6}), [](double t, const Eigen::VectorXd& y, Eigen::Ref<Eigen::VectorXd> f) {
    const double p = std::max(0.0, (y(1) - 0.5) * (y(2) - 0.3));
    f(0) = (std::pow(p, 1.0 / 6.0) + std::sqrt(t)) / std::sqrt(M_PI);
    f(1) = std::tgamma(2.2) * (y(0) - 1.0);
    f(2) = std::tgamma(2.8) / std::tgamma(2.2) * (y(1) - 0.5);
  });
}

double end_error(const fracpp::FodeModel& model, const Eigen::MatrixXd& y0, double t_end, double dt,
                 FodeMethod m, double exact, Eigen::Index state = 0) {
  const auto r = fracpp::solve_fode(model, 0.0, t_end, y0, dt, with(m));
  EXPECT_TRUE(r.success) << r.message;
  return std::abs(r.y(state, r.y.cols() - 1) - exact);
}

}  // namespace

TEST(NestedHistory, MatchesDirectConvolution) {
  const Eigen::Index n = 1000;
  Eigen::MatrixXd f(n, 2);
  for (Eigen::Index j = 0; j < n; ++j) {
    f(j, 0) = std::sin(0.01 * j);
    f(j, 1) = 1.0 + 0.001 * j;
  }
  const Eigen::VectorXd w0 = fracpp::product_integration_weights(-0.6, n);
  const Eigen::VectorXd w1 = fracpp::lubich_weights(-1.3, n, 2);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, 2);
  fracpp::NestedHistory hist(g, {&w0, &w1}, 8);
  Eigen::VectorXd sum0(n), sum1(n);
  for (Eigen::Index m = 0; m < n; ++m) {
    hist.push(m);
    sum0(m) = hist.sum(m, 0);
    sum1(m) = hist.sum(m, 1);
    g.row(m) = f.row(m);
  }
  // Reference: sum_{j<m} w_{m-j} f_j = full convolution minus the j = m term.
  const Eigen::VectorXd r0 = fracpp::causal_convolution_direct(w0, f.col(0));
  const Eigen::VectorXd r1 = fracpp::causal_convolution_direct(w1, f.col(1));
  for (Eigen::Index m = 0; m < n; ++m) {
    EXPECT_NEAR(sum0(m), r0(m) - w0(0) * f(m, 0), 1e-11 * (1 + std::abs(r0(m))));
    EXPECT_NEAR(sum1(m), r1(m) - w1(0) * f(m, 1), 1e-11 * (1 + std::abs(r1(m))));
  }
}

TEST(SolveFode, RelaxationMatchesMittagLeffler) {
  // y = E_0.8(-10 t^0.8), y(1) = 0.024902819761976537.
  const double exact = 0.024902819761976537;
  for (FodeMethod m : kAll) {
    const auto model = relaxation(true);
    EXPECT_LT(end_error(model, Eigen::MatrixXd::Ones(1, 1), 1.0, 1.0 / 512, m, exact), 2e-5)
        << static_cast<int>(m);
  }
}

namespace {
int g_interrupt_calls = 0;
bool interrupt_on_third_call() { return ++g_interrupt_calls >= 3; }
}  // namespace

TEST(SolveFode, InstalledInterruptCheckStopsTheStepLoop) {
  // The loop polls every 1024 steps: the third poll (step 2048) throws, far before step 20000.
  g_interrupt_calls = 0;
  const fracpp::InterruptCheck previous = fracpp::set_interrupt_check(&interrupt_on_third_call);
  const auto model = relaxation(true);
  EXPECT_THROW(fracpp::solve_fode(model, 0.0, 1.0, Eigen::MatrixXd::Ones(1, 1), 1.0 / 20000), fracpp::Interrupted);
  EXPECT_EQ(g_interrupt_calls, 3);
  EXPECT_EQ(fracpp::set_interrupt_check(previous), &interrupt_on_third_call);
  g_interrupt_calls = 0;
  EXPECT_TRUE(fracpp::solve_fode(model, 0.0, 1.0, Eigen::MatrixXd::Ones(1, 1), 1.0 / 4096).success);
  EXPECT_EQ(g_interrupt_calls, 0);
}

TEST(SolveFode, RelaxationConvergenceOrders) {
  const double exact = 0.024902819761976537;
  const auto model = relaxation(false);
  // Expected orders: FLMM2 2 (starting weights); product integration 1 + alpha capped at 2,
  // observed lower on this non-smooth solution.
  const double expected[] = {1.8, 1.8, 2.0, 2.0};
  int k = 0;
  for (FodeMethod m : kAll) {
    const double e1 = end_error(model, Eigen::MatrixXd::Ones(1, 1), 1.0, 1.0 / 256, m, exact);
    const double e2 = end_error(model, Eigen::MatrixXd::Ones(1, 1), 1.0, 1.0 / 512, m, exact);
    const double order = std::log2(e1 / e2);
    std::printf("method %d: errors %.3e %.3e order %.3f\n", static_cast<int>(m), e1, e2, order);
    EXPECT_NEAR(order, expected[k], 0.35) << "method " << static_cast<int>(m);
    ++k;
  }
}

TEST(SolveFode, OrderAboveOneUsesInitialDerivative) {
  // D^1.8 y = 1 - y, y(0) = y'(0) = 0: y(5) = 0.90947621519843272.
  const auto model = second_order();
  const double exact = 0.90947621519843272;
  for (FodeMethod m : kAll) {
    const double e1 = end_error(model, Eigen::MatrixXd::Zero(1, 2), 5.0, 1.0 / 64, m, exact);
    const double e2 = end_error(model, Eigen::MatrixXd::Zero(1, 2), 5.0, 1.0 / 128, m, exact);
    std::printf("method %d: errors %.3e %.3e order %.3f\n", static_cast<int>(m), e1, e2,
                std::log2(e1 / e2));
    EXPECT_LT(e2, 1e-4);
    EXPECT_GT(std::log2(e1 / e2), 1.6);
  }
  // A non-zero initial derivative enters the Taylor term: D^1.8 y = 0 keeps y = 1 + 2t.
  LambdaModel line(vec({1.8}), [](double, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> f) { f(0) = 0; });
  Eigen::MatrixXd y0(1, 2);
  y0 << 1.0, 2.0;
  const auto r = fracpp::solve_fode(line, 0.0, 1.0, y0, 0.1);
  EXPECT_NEAR(r.y(0, 10), 3.0, 1e-12);
}

TEST(SolveFode, DiethelmFordFreedProblem) {
  const auto model = dff();
  const double exact = dff_exact(1.0);
  for (FodeMethod m : kAll) {
    const double e1 = end_error(model, Eigen::MatrixXd::Zero(1, 1), 1.0, 1.0 / 128, m, exact);
    const double e2 = end_error(model, Eigen::MatrixXd::Zero(1, 1), 1.0, 1.0 / 256, m, exact);
    std::printf("method %d: errors %.3e %.3e order %.3f\n", static_cast<int>(m), e1, e2,
                std::log2(e1 / e2));
    // PECE: order 1 + alpha = 1.5 asymptotically, lower at these steps (DFF 2002, table 2).
    EXPECT_LT(e2, 1e-4);
    EXPECT_GT(std::log2(e1 / e2), m == FodeMethod::PredictorCorrector ? 1.15 : 1.8);
  }
}

TEST(SolveFode, MultiOrderXueBaiSystem) {
  const auto model = xue_bai();
  Eigen::MatrixXd y0(3, 1);
  y0 << 1.0, 0.5, 0.3;
  for (FodeMethod m : kAll) {
    const auto r = fracpp::solve_fode(model, 0.0, 1.0, y0, 1.0 / 256, with(m));
    ASSERT_TRUE(r.success) << r.message;
    const Eigen::Index last = r.y.cols() - 1;
    std::printf("method %d: errors %.3e %.3e %.3e\n", static_cast<int>(m),
                std::abs(r.y(0, last) - 2.0), std::abs(r.y(1, last) - 1.5),
                std::abs(r.y(2, last) - 1.3));
    // The explicit method converges like h^(1 + min alpha) = h^1.2 here.
    const double tol = m == FodeMethod::PredictorCorrector ? 1e-2
                       : m == FodeMethod::ProductTrapezoidal ? 1e-3 : 2e-5;
    EXPECT_NEAR(r.y(0, last), 2.0, tol);
    EXPECT_NEAR(r.y(1, last), 1.5, tol);
    EXPECT_NEAR(r.y(2, last), 1.3, tol);
  }
}

TEST(SolveFode, ImplicitMethodsAreStableOnStiffProblem) {
  // D^0.6 y = -1000 (y - cos t): y follows cos t closely; the step 0.1 is far beyond the
  // explicit method's stability limit.
  LambdaModel stiff(vec({0.6}), [](double t, const Eigen::VectorXd& y, Eigen::Ref<Eigen::VectorXd> f) {
    f(0) = -1000.0 * (y(0) - std::cos(t));
  });
  const auto ref = fracpp::solve_fode(stiff, 0.0, 10.0, Eigen::MatrixXd::Ones(1, 1), 1e-3,
                                      with(FodeMethod::ProductTrapezoidal));
  ASSERT_TRUE(ref.success);
  for (FodeMethod m : {FodeMethod::ProductTrapezoidal, FodeMethod::Flmm2Bdf}) {
    const auto r = fracpp::solve_fode(stiff, 0.0, 10.0, Eigen::MatrixXd::Ones(1, 1), 0.1, with(m));
    ASSERT_TRUE(r.success) << r.message;
    EXPECT_NEAR(r.y(0, 100), ref.y(0, 10000), 1e-3);
    EXPECT_LT(r.max_newton_iterations, 4);
  }
  const auto pc = fracpp::solve_fode(stiff, 0.0, 10.0, Eigen::MatrixXd::Ones(1, 1), 0.1,
                                     with(FodeMethod::PredictorCorrector));
  EXPECT_FALSE(pc.success);
  EXPECT_NE(pc.message.find("diverged"), std::string::npos) << pc.message;
  EXPECT_NE(pc.message.find("step"), std::string::npos);
  EXPECT_EQ(pc.t.size(), pc.y.cols());
}

TEST(SolveFode, NewtonFailureIsReportedNotHung) {
  // f = -1e8 cbrt(y): Newton on a cube root overshoots by a factor -2 per iteration.
  LambdaModel bad(vec({0.5}), [](double, const Eigen::VectorXd& y, Eigen::Ref<Eigen::VectorXd> f) {
    f(0) = -1e8 * std::cbrt(y(0));
  });
  fracpp::FodeOptions o;
  o.newton_max_iterations = 5;
  const auto r = fracpp::solve_fode(bad, 0.0, 1.0, Eigen::MatrixXd::Ones(1, 1), 0.1, o);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("step"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("Newton"), std::string::npos) << r.message;
  EXPECT_TRUE(r.y.allFinite());
  EXPECT_LE(r.newton_iterations, 5 + 0L);
}

TEST(SolveFode, RejectsBadArguments) {
  const auto model = relaxation(true);
  const Eigen::MatrixXd y0 = Eigen::MatrixXd::Ones(1, 1);
  EXPECT_THROW(fracpp::solve_fode(model, 0.0, 1.0, y0, 0.0), std::invalid_argument);
  EXPECT_THROW(fracpp::solve_fode(model, 0.0, 1.0, y0, -0.1), std::invalid_argument);
  EXPECT_THROW(fracpp::solve_fode(model, 1.0, 0.0, y0, 0.1), std::invalid_argument);
  EXPECT_THROW(fracpp::solve_fode(model, 0.0, 1.0, Eigen::MatrixXd::Ones(2, 1), 0.1),
               std::invalid_argument);
  EXPECT_THROW(fracpp::solve_fode(model, 0.0, 1.0, Eigen::MatrixXd::Constant(1, 1, NAN), 0.1),
               std::invalid_argument);
  EXPECT_THROW(fracpp::solve_fode(model, 0.0, INFINITY, y0, 0.1), std::invalid_argument);
  LambdaModel high(vec({2.5}), [](double, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> f) { f(0) = 0; });
  EXPECT_THROW(fracpp::solve_fode(high, 0.0, 1.0, Eigen::MatrixXd::Ones(1, 3), 0.1), std::domain_error);
  // alpha > 1 needs the initial derivative column.
  EXPECT_THROW(fracpp::solve_fode(second_order(), 0.0, 1.0, y0, 0.1), std::invalid_argument);
}
