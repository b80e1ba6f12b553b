#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include "fracpp/lti/realization.hpp"

namespace {
using cd = std::complex<double>;
using fracpp::Fotf;

// C (sigma I - A)^{-1} B + D at sigma = s^alpha (principal branch), solved with Eigen.
Eigen::MatrixXcd transfer(const fracpp::CommensurateRealization& r, cd s) {
  const cd sigma = std::pow(s, r.alpha);
  const Eigen::Index n = r.A.rows();
  Eigen::MatrixXcd M = sigma * Eigen::MatrixXcd::Identity(n, n) - r.A.cast<cd>();
  return r.C.cast<cd>() * M.partialPivLu().solve(r.B.cast<cd>()) + r.D.cast<cd>();
}

const std::vector<cd>& points() {
  static const std::vector<cd> p = {cd(0.3, 0.1), cd(1.2, -2.0), cd(-0.7, 1.5), cd(4.0, 0.5), cd(-2.0, -0.3)};
  return p;
}

TEST(CommensurateRealization, RecoversTheTransferFunction) {
  // Dissertation eq. 2.95: (3 s^0.7 + 1) / (10 s^1.4 + 2 s^0.7 + 1), and a biproper one.
  for (const char* text : {"(3*s^0.7 + 1)/(10*s^1.4 + 2*s^0.7 + 1)", "(2*s^1.5 + s^0.5 + 4)/(s^1.5 + 3*s + 1)"}) {
    const Fotf G = Fotf::parse(text);
    const fracpp::CommensurateRealization r = fracpp::commensurate_realization(G);
    for (cd s : points()) EXPECT_NEAR(std::abs(transfer(r, s)(0, 0) - G.evaluate(s)), 0.0, 1e-12 * std::abs(G.evaluate(s))) << text;
  }
  const fracpp::CommensurateRealization r = fracpp::commensurate_realization(Fotf::parse("(3*s^0.7 + 1)/(10*s^1.4 + 2*s^0.7 + 1)"));
  EXPECT_NEAR(r.alpha, 0.7, 1e-15);
  EXPECT_EQ(r.A.rows(), 2);
  EXPECT_EQ(r.lambda, 10);
}

TEST(CommensurateRealization, BaseOrderIsReducedBelowTwoByTheSmallestDivisor) {
  // 1/(s^5 + 1): q0 = 5 -> 5/3 (3 states); 1/(s^4 + 2): 4/3; 1/(s^2 + 1): 1 (2 states).
  const struct {
    const char* text;
    double alpha;
    int states;
  } cases[] = {{"1/(s^5 + 1)", 5.0 / 3.0, 3}, {"1/(s^4 + 2)", 4.0 / 3.0, 3}, {"1/(s^2 + 1)", 1.0, 2},
               {"1/(s^1.4 + 1)", 1.4, 1}};
  for (const auto& c : cases) {
    const Fotf G = Fotf::parse(c.text);
    const fracpp::CommensurateRealization r = fracpp::commensurate_realization(G);
    EXPECT_NEAR(r.alpha, c.alpha, 1e-14) << c.text;
    EXPECT_EQ(r.A.rows(), c.states) << c.text;
    for (cd s : points()) EXPECT_NEAR(std::abs(transfer(r, s)(0, 0) - G.evaluate(s)), 0.0, 1e-11) << c.text;
  }
}

TEST(CommensurateRealization, MatrixSharesOneBaseOrder) {
  // Orders 0.5, 1, 1.5 and a static gain share the base order 0.5.
  const std::vector<Fotf> P = {Fotf::parse("1/(s^0.5+1)"), Fotf::parse("2/(3*s+1)"),
                               Fotf::parse("(s^0.5+2)/(s^1.5+s+1)"), Fotf::constant(0.5)};
  const fracpp::CommensurateRealization r = fracpp::commensurate_realization(P, 2, 2);
  EXPECT_EQ(r.alpha, 0.5);
  EXPECT_EQ(r.A.rows(), 1 + 2 + 3);
  ASSERT_EQ(r.B.cols(), 2);
  ASSERT_EQ(r.C.rows(), 2);
  for (cd s : points()) {
    const Eigen::MatrixXcd H = transfer(r, s);
    const cd expected[2][2] = {{1.0 / (std::sqrt(s) + 1.0), 2.0 / (3.0 * s + 1.0)},
                               {(std::sqrt(s) + 2.0) / (std::pow(s, 1.5) + s + 1.0), 0.5}};
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) EXPECT_NEAR(std::abs(H(i, j) - expected[i][j]), 0.0, 1e-12);
    }
  }
}

TEST(CommensurateRealization, RejectsWhatHasNoPseudoStateSpace) {
  auto message = [](const std::vector<Fotf>& P, int no, int ni) {
    try {
      fracpp::commensurate_realization(P, no, ni);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({Fotf::parse("exp(-s)/(s+1)")}, 1, 1),
            "G must have no delay (pseudo state space has none), got delay 1.0");
  EXPECT_EQ(message({Fotf::parse("(s+1)/(s^0.5+1)")}, 1, 1),
            "G must be proper (highest numerator exponent <= highest denominator exponent)");
  EXPECT_EQ(message({Fotf::parse("1/(s^1.41421356237+1)")}, 1, 1),
            "G must be commensurate (exponents rational multiples of one base order)");
  EXPECT_EQ(message({Fotf::constant(2.0)}, 1, 1),
            "G must have a denominator of positive degree (a static gain has no state)");
  EXPECT_EQ(message({Fotf::parse("1/(s+1)"), Fotf::parse("exp(-2*s)/(s+1)")}, 1, 2),
            "element [0, 1]: G must have no delay (pseudo state space has none), got delay 2.0");
  EXPECT_NE(message({Fotf::parse("1/(s+1)")}, 1, 2).find("noutputs * ninputs"), std::string::npos);
}

}  // namespace
