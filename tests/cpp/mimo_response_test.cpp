// The TfMatrix entry points of the time responses, the realization and the real-time decoupler
// block, against closed forms evaluated in the test.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <stdexcept>

#include <Eigen/Dense>
#include <Eigen/SVD>

#include "fracpp/mimo/decoupler.hpp"
#include "fracpp/mimo/decoupler_filter.hpp"
#include "fracpp/mimo/response.hpp"
#include "fracpp/mimo/tf_matrix.hpp"

namespace {
using cd = std::complex<double>;
using fracpp::mimo::TfMatrix;

TEST(TfMatrixResponse, StepOfDelayedLagsMatchesClosedForm) {
  const TfMatrix P = TfMatrix::parse({{"2*exp(-s)/(3s+1)", "-1/(s+1)"}, {"0.5*exp(-0.25s)/(2s+1)", "4"}});
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(81, 0.0, 8.0);
  const fracpp::TimeResponse r = fracpp::mimo::step_response(P, t);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.outputs.rows(), 4);
  auto lag = [](double K, double T, double L, double tk) { return tk < L ? 0.0 : K * (1.0 - std::exp(-(tk - L) / T)); };
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    EXPECT_NEAR(r.outputs(0, k), lag(2.0, 3.0, 1.0, t(k)), 1e-9);
    EXPECT_NEAR(r.outputs(1, k), lag(-1.0, 1.0, 0.0, t(k)), 1e-9);
    EXPECT_NEAR(r.outputs(2, k), lag(0.5, 2.0, 0.25, t(k)), 1e-9);
    EXPECT_NEAR(r.outputs(3, k), 4.0, 1e-9);
  }
}

TEST(TfMatrixResponse, ForcedSumsTheInputsPerOutput) {
  const TfMatrix P = TfMatrix::parse({{"1/(s+1)", "2/(s+1)"}});
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(201, 0.0, 10.0);
  Eigen::MatrixXd u(2, t.size());
  u.row(0).setOnes();
  u.row(1) = t.transpose();  // ramp: response t - 1 + exp(-t)
  const fracpp::TimeResponse r = fracpp::mimo::forced_response(P, t, u);
  ASSERT_TRUE(r.success) << r.message;
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    const double expected = (1.0 - std::exp(-t(k))) + 2.0 * (t(k) - 1.0 + std::exp(-t(k)));
    EXPECT_NEAR(r.outputs(0, k), expected, 1e-8);
  }
}

TEST(TfMatrixRealization, ReproducesTheElementsAtComplexPoints) {
  const TfMatrix P = TfMatrix::parse({{"1/(s^0.5+1)", "(s+2)/(s^1.5+3s+1)"}, {"0", "0.5/(2s+1)"}});
  const fracpp::CommensurateRealization r = fracpp::mimo::to_state_space(P);
  EXPECT_NEAR(r.alpha, 0.5, 1e-15);
  for (const cd s : {cd(0.3, 0.4), cd(2.0, -1.0), cd(0.0, 5.0)}) {
    const cd q = std::pow(s, r.alpha);
    const Eigen::Index n = r.A.rows();
    const Eigen::MatrixXcd G =
        r.C.cast<cd>() * (q * Eigen::MatrixXcd::Identity(n, n) - r.A.cast<cd>()).lu().solve(r.B.cast<cd>()) +
        r.D.cast<cd>();
    EXPECT_NEAR(std::abs(G(0, 0) - 1.0 / (std::sqrt(s) + 1.0)), 0.0, 1e-11);
    EXPECT_NEAR(std::abs(G(0, 1) - (s + 2.0) / (std::pow(s, 1.5) + 3.0 * s + 1.0)), 0.0, 1e-11);
    EXPECT_NEAR(std::abs(G(1, 0)), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(G(1, 1) - 0.5 / (2.0 * s + 1.0)), 0.0, 1e-11);
  }
  EXPECT_THROW(fracpp::mimo::to_state_space(TfMatrix::parse({{"exp(-s)/(s+1)"}})), std::invalid_argument);
}

// The block built from a design realizes that design: its frequency response is the decoupler
// -P12/P11 ... of eq. 4.14 (evaluated here in closed form) within the error it reports.
TEST(DecouplerFilterFromDesign, SimplifiedDesignOfExample1WithinReportedError) {
  const TfMatrix P = TfMatrix::parse({{"1.2/(2s^0.5+1)", "0.6/(3s^0.7+1)"}, {"0.5/(s^0.8+1)", "1.5/(3s^0.6+1)"}});
  const auto design = fracpp::mimo::decoupler(P, fracpp::mimo::DecouplerMethod::simplified);
  ASSERT_TRUE(design.exact) << design.message;
  const auto block = fracpp::mimo::DecouplerFilter::from_design(design, 0.05);
  // At each frequency of the block's report, its error is measured here against the closed form.
  for (Eigen::Index k = 0; k < block.omega().size(); k += 37) {
    const double w = block.omega()(k);
    const cd s(0.0, w);
    const cd d12 = -(0.6 / (3.0 * std::pow(s, 0.7) + 1.0)) / (1.2 / (2.0 * std::pow(s, 0.5) + 1.0));
    const cd d21 = -(0.5 / (std::pow(s, 0.8) + 1.0)) / (1.5 / (3.0 * std::pow(s, 0.6) + 1.0));
    Eigen::Matrix2cd exact;
    exact << 1.0, d12, d21, 1.0;
    const Eigen::MatrixXcd H = block.frequency_response(w);
    const double measured = Eigen::JacobiSVD<Eigen::MatrixXcd>(H - exact).singularValues()(0) /
                            Eigen::JacobiSVD<Eigen::MatrixXcd>(exact).singularValues()(0);
    EXPECT_NEAR(measured, block.relative_error()(k), 1e-9 + 1e-6 * measured) << "omega " << w;
  }
  EXPECT_LT(block.max_relative_error(), 0.05);
}

TEST(DecouplerFilterFromDesign, RefusesTheNonCausalInvertedDesign) {
  // Section 5.4, example 2: L12 < L11 and L21 < L22.
  const TfMatrix P = TfMatrix::parse({{"12.8*exp(-3s)/(16.7s^0.5+1)", "-18.9*exp(-s)/(21s^0.5+1)"},
                                      {"6.6*exp(-s)/(10.9s^0.5+1)", "-19.4*exp(-7s)/(14.4s^0.5+1)"}});
  const auto design = fracpp::mimo::decoupler(P, fracpp::mimo::DecouplerMethod::inverted);
  EXPECT_FALSE(design.exact);
  EXPECT_THROW(fracpp::mimo::DecouplerFilter::from_design(design, 0.1), std::domain_error);
}
}  // namespace
