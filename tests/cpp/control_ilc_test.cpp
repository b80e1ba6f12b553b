#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include "allocation_counter.hpp"
#include "fracpp/control/ilc.hpp"

using fracpp::Fotf;
using namespace fracpp::control;

namespace {

// Tustin (trapezoidal) pulse response of 1/(s + 1) with the input 0 one sample before the pulse:
// H(z) = c (1 + z^-1) / (1 - p z^-1), c = (dt/2) / (1 + dt/2), p = (1 - dt/2) / (1 + dt/2).
Eigen::VectorXd tustin_first_order(double dt, Eigen::Index n, Eigen::Index delay) {
  const double c = 0.5 * dt / (1.0 + 0.5 * dt), p = (1.0 - 0.5 * dt) / (1.0 + 0.5 * dt);
  Eigen::VectorXd h = Eigen::VectorXd::Zero(n);
  for (Eigen::Index m = 0; m + delay < n; ++m) h(m + delay) = m == 0 ? c : c * std::pow(p, m - 1) * (p + 1.0);
  return h;
}

Eigen::MatrixXd toeplitz(const Eigen::VectorXd& h) {
  const Eigen::Index n = h.size();
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j <= i; ++j) g(i, j) = h(i - j);
  return g;
}

double binomial_gl(double alpha, int j) {  // (-1)^j binom(alpha, j) by the gamma function
  if (alpha - j + 1.0 <= 0.0 && alpha == std::floor(alpha)) return 0.0;
  const double b = std::tgamma(alpha + 1.0) / (std::tgamma(j + 1.0) * std::tgamma(alpha - j + 1.0));
  return (j % 2 == 0 ? 1.0 : -1.0) * b;
}

}  // namespace

TEST(Ilc, DAlphaWeightsAreGrunwaldLetnikovBinomials) {
  IlcOptions o;
  o.d_gain = 0.7;
  o.p_gain = 0.2;
  o.alpha = 0.6;
  const double dt = 0.05;
  Ilc ilc(12, dt, o);
  for (int j = 0; j < 12; ++j) {
    const double expected = (j == 0 ? 0.2 : 0.0) + 0.7 * std::pow(dt, -0.6) * binomial_gl(0.6, j);
    EXPECT_NEAR(ilc.learning_weights()(j), expected, 1e-12 * std::abs(expected) + 1e-14) << j;
  }
}

TEST(Ilc, OneSampleGainPlantContractsExactlyAtThePredictedRate) {
  // y(j) = b u(j - 1): on samples 1..N-1 the error obeys e_{k+1} = (1 - Gamma b) e_k.
  const Eigen::Index n = 20;
  const double b = 0.8, gamma = 0.9;
  IlcOptions o;
  o.p_gain = gamma;
  o.shift = 1;
  BatchProcess process = [b](const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> y) {
    y(0) = 0.0;
    for (Eigen::Index j = 1; j < u.size(); ++j) y(j) = b * u(j - 1);
  };
  Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(n, 0.0, 1.0).array().sin();
  const IlcRun run = run_ilc(process, r, 6, 0.1, o);
  ASSERT_TRUE(run.success) << run.message;
  const double rate = std::abs(1.0 - gamma * b);
  for (Eigen::Index k = 1; k < 6; ++k) {
    const Eigen::VectorXd expected = std::pow(1.0 - gamma * b, static_cast<double>(k)) * r.tail(n - 1);
    EXPECT_LT((run.errors.row(k).tail(n - 1).transpose() - expected).cwiseAbs().maxCoeff(), 1e-13);
  }
  Eigen::VectorXd markov = Eigen::VectorXd::Zero(n);
  markov(1) = b;
  const IlcConvergence c = ilc_convergence(markov, 0.1, o);
  EXPECT_NEAR(c.contraction, rate, 1e-13);
  EXPECT_NEAR(c.scalar_factor, rate, 1e-15);
  EXPECT_TRUE(c.triangular && c.converges && c.monotone);
}

TEST(Ilc, BatchMarkovParametersOfFirstOrderPlantAreTustin) {
  const double dt = 0.1;
  const Eigen::VectorXd h = batch_markov_parameters(Fotf::parse("exp(-0.2 s)/(s + 1)"), dt, 60);
  const Eigen::VectorXd ref = tustin_first_order(dt, 60, 2);
  EXPECT_LT((h - ref).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(Ilc, FirstOrderPlantErrorsFollowLiftedMatrixPowers) {
  // P and D^alpha-type on 1/(s + 1) e^{-2 dt s}: e~_k = (I - L G_s)^k e~_0 with G_s from the Tustin
  // closed form and L from the gamma-function binomials.
  const double dt = 0.1;
  const Eigen::Index n = 40, d = 2, m = n - d;
  const Fotf plant = Fotf::parse("exp(-0.2 s)/(s + 1)");
  Eigen::VectorXd r(n);
  for (Eigen::Index i = 0; i < n; ++i) r(i) = i < d ? 0.0 : 1.0 - std::cos(0.15 * static_cast<double>(i - d));
  const Eigen::MatrixXd gs = toeplitz(tustin_first_order(dt, n, 0).head(m));
  for (int type = 0; type < 2; ++type) {
    IlcOptions o;
    o.shift = d;
    Eigen::MatrixXd l = Eigen::MatrixXd::Zero(m, m);
    if (type == 0) {
      o.p_gain = 1.5;
      l.diagonal().setConstant(1.5);
    } else {
      o.d_gain = 1.0;
      o.alpha = 0.5;
      Eigen::VectorXd w(m);
      for (int j = 0; j < m; ++j) w(j) = 1.0 * std::pow(dt, -0.5) * binomial_gl(0.5, j);
      l = toeplitz(w);
    }
    const Eigen::MatrixXd it = Eigen::MatrixXd::Identity(m, m) - l * gs;
    const IlcRun run = run_ilc(plant, r, 8, dt, o);
    ASSERT_TRUE(run.success) << run.message;
    Eigen::VectorXd e = r.tail(m);
    for (Eigen::Index k = 0; k < 8; ++k) {
      EXPECT_LT((run.errors.row(k).tail(m).transpose() - e).cwiseAbs().maxCoeff(), 1e-8) << type << " " << k;
      e = it * e;
    }
    const IlcConvergence c = ilc_convergence(plant, n, dt, o);
    EXPECT_NEAR(c.contraction, Eigen::JacobiSVD<Eigen::MatrixXd>(it).singularValues()(0), 1e-8);
    EXPECT_NEAR(c.scalar_factor, std::abs(1.0 - l(0, 0) * gs(0, 0)), 1e-10);
    EXPECT_TRUE(c.triangular);
    for (Eigen::Index k = 0; k + 1 < 8; ++k) {
      EXPECT_LE(run.errors.row(k + 1).tail(m).norm(), c.contraction * run.errors.row(k).tail(m).norm() * (1 + 1e-9));
    }
  }
}

TEST(Ilc, DivergentGainIsReportedAndStopsTheRun) {
  const double dt = 0.1;
  const Fotf plant = Fotf::parse("exp(-0.1 s)/(s + 1)");
  IlcOptions o;
  o.p_gain = 60.0;  // |1 - 60 h_1| = |1 - 60 * 0.0476| > 1
  o.shift = 1;
  const IlcConvergence c = ilc_convergence(plant, 50, dt, o);
  EXPECT_FALSE(c.converges);
  EXPECT_GT(c.scalar_factor, 1.0);
  const IlcRun run = run_ilc(plant, Eigen::VectorXd::Ones(50), 500, dt, o);
  EXPECT_FALSE(run.success);
  EXPECT_LT(run.trials, 500);
  EXPECT_TRUE(run.status.diverged);
  EXPECT_TRUE(run.errors.allFinite());
  EXPECT_NE(run.message.find("diverges"), std::string::npos) << run.message;
}

TEST(Ilc, NonFiniteProcessOutputIsAStatus) {
  IlcOptions o;
  o.p_gain = 0.5;
  BatchProcess bad = [](const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> y) {
    y.setZero();
    y(3) = std::nan("");
  };
  const IlcRun run = run_ilc(bad, Eigen::VectorXd::Ones(10), 5, 0.1, o);
  EXPECT_FALSE(run.success);
  EXPECT_EQ(run.trials, 0);
  EXPECT_NE(run.message.find("sample 3"), std::string::npos) << run.message;
}

TEST(Ilc, QFilterOfOneTapAndForgettingMatchTheirDefinitions) {
  const Eigen::Index n = 30;
  Eigen::VectorXd markov = tustin_first_order(0.1, n, 1);
  IlcOptions o;
  o.p_gain = 5.0;
  o.shift = 1;
  o.forgetting = 0.1;
  const Eigen::MatrixXd plain = ilc_iteration_matrix(markov, 0.1, o);
  o.q_filter = Eigen::VectorXd::Constant(1, 2.0);  // normalised rows: the identity
  EXPECT_LT((ilc_iteration_matrix(markov, 0.1, o) - plain).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::MatrixXd g = toeplitz(markov.tail(n - 1));
  EXPECT_LT((plain - (0.9 * Eigen::MatrixXd::Identity(n - 1, n - 1) - 5.0 * g)).cwiseAbs().maxCoeff(), 1e-12);
  // Three-tap Q (1/4, 1/2, 1/4) in the interior, renormalised rows at the ends.
  o.q_filter = Eigen::Vector2d(0.5, 0.25);
  Ilc ilc(n, 0.1, o);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n), u(n);
  e(11) = 1.0;  // e~(10) = 1: w(10..) = 5 * 1 at i = 10 only (P-type)
  ilc.update(e, u);
  EXPECT_NEAR(u(9), 1.25, 1e-15);
  EXPECT_NEAR(u(10), 2.5, 1e-15);
  EXPECT_NEAR(u(11), 1.25, 1e-15);
  EXPECT_EQ(u(12), 0.0);
}

TEST(Ilc, InputLimitsProjectTheUpdate) {
  IlcOptions o;
  o.p_gain = 10.0;
  o.u_max = 2.0;
  Ilc ilc(5, 0.1, o);
  Eigen::VectorXd u(5);
  ilc.update(Eigen::VectorXd::Constant(5, 1.0), u);
  EXPECT_TRUE((u.array() == 2.0).all());
  EXPECT_TRUE(ilc.status().saturated);
}

TEST(Ilc, UpdateDoesNotAllocate) {
  IlcOptions o;
  o.d_gain = 0.5;
  o.alpha = 0.8;
  o.shift = 2;
  o.q_filter = Eigen::Vector3d(0.5, 0.2, 0.05);
  o.forgetting = 0.05;
  Ilc ilc(200, 0.2, o);
  Eigen::VectorXd e = Eigen::VectorXd::LinSpaced(200, 0.0, 1.0), u(200);
  ilc.update(e, u);
  const long long before = fracpp_test::allocations();
  for (int k = 0; k < 5; ++k) ilc.update(e.data(), u.data());
  ilc.reset();
  ilc.update(e, u);
  EXPECT_EQ(fracpp_test::allocations() - before, 0);
}

TEST(Ilc, BadInputNamesTheParameter) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    } catch (const std::domain_error& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  IlcOptions o;
  o.d_gain = 1.0;
  o.alpha = 0.0;
  EXPECT_NE(message([&] { Ilc(10, 0.1, o); }).find("alpha must be in (0, 2]"), std::string::npos);
  o.alpha = 2.5;
  EXPECT_NE(message([&] { Ilc(10, 0.1, o); }).find("alpha"), std::string::npos);
  o.alpha = 0.5;
  EXPECT_NE(message([&] { Ilc(0, 0.1, o); }).find("n_samples must be >= 1"), std::string::npos);
  EXPECT_NE(message([&] { Ilc(10, 0.0, o); }).find("dt must be > 0"), std::string::npos);
  o.shift = 10;
  EXPECT_NE(message([&] { Ilc(10, 0.1, o); }).find("shift must be in [0, 9]"), std::string::npos);
  o.shift = 0;
  o.forgetting = 1.0;
  EXPECT_NE(message([&] { Ilc(10, 0.1, o); }).find("forgetting"), std::string::npos);
  o.forgetting = 0.0;
  IlcOptions none;
  EXPECT_NE(message([&] { Ilc(10, 0.1, none); }).find("p_gain and d_gain"), std::string::npos);
  Ilc ilc(10, 0.1, o);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(10), u(10);
  e(4) = std::nan("");
  EXPECT_NE(message([&] { ilc.update(e, u); }).find("e_k must be finite, element 4"), std::string::npos);
  EXPECT_NE(message([&] { batch_markov_parameters(Fotf::parse("1/(s - 1)"), 0.1, 10); }).find("plant must be stable"),
            std::string::npos);
  EXPECT_NE(message([&] { batch_markov_parameters(Fotf::parse("exp(-0.15 s)/(s + 1)"), 0.1, 10); })
                .find("whole number of samples"),
            std::string::npos);
  EXPECT_NE(message([&] { run_ilc(Fotf::parse("1/(s + 1)"), Eigen::VectorXd::Ones(10), 0, 0.1, o); })
                .find("trials must be >= 1"),
            std::string::npos);
}

TEST(Ilc, TextConditionIsOneMinusGammaCB) {
  // K / (T s^0.8 + 1): D^0.8 x = (K u - x) / T, so C B = K / T (Li, Chen & Ahn 2011).
  const double K = -0.158, T = 15.7;
  const Fotf plant = Fotf::parse("-0.158 exp(-0.4 s)/(15.7 s^0.8 + 1)");
  IlcOptions o;
  o.d_gain = -50.0;
  o.alpha = 0.8;
  o.shift = 2;
  const IlcConvergence c = ilc_convergence(plant, 100, 0.2, o);
  EXPECT_TRUE(c.text_applies);
  EXPECT_NEAR(c.text_factor, std::abs(1.0 + 50.0 * K / T), 1e-12);
  o.alpha = 0.5;  // not the plant's order
  EXPECT_FALSE(ilc_convergence(plant, 100, 0.2, o).text_applies);
  o.alpha = 0.8;
  EXPECT_FALSE(ilc_convergence(Fotf::parse("1/(s^1.6 + 2 s^0.8 + 1)"), 100, 0.2, o).text_applies);  // C B = 0
  IlcOptions p;
  p.p_gain = 1.0;
  EXPECT_FALSE(ilc_convergence(plant, 100, 0.2, p).text_applies);
}
