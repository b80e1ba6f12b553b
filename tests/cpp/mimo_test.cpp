#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fracpp/mimo/decoupler.hpp"
#include "fracpp/mimo/rga.hpp"
#include "fracpp/mimo/tf_matrix.hpp"

namespace {
using cd = std::complex<double>;
using fracpp::Fotf;
using fracpp::Siso;
using fracpp::mimo::DecouplerMethod;
using fracpp::mimo::PointMatrix;
using fracpp::mimo::TfMatrix;
using Element = std::function<cd(cd)>;
using Closed = std::vector<std::vector<Element>>;

// K exp(-L s) / (T s^a + 1) evaluated independently (principal branch of std::pow).
Element fo(double K, double T, double a, double L = 0.0) {
  return [=](cd s) { return K * std::exp(-L * s) / (T * std::pow(s, a) + 1.0); };
}

Eigen::MatrixXcd closed(const Closed& F, cd s) {
  Eigen::MatrixXcd P(static_cast<Eigen::Index>(F.size()), static_cast<Eigen::Index>(F[0].size()));
  for (std::size_t i = 0; i < F.size(); ++i)
    for (std::size_t j = 0; j < F[0].size(); ++j)
      P(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = F[i][j](s);
  return P;
}

Eigen::MatrixXcd at(const PointMatrix& v, Eigen::Index k, Eigen::Index n, Eigen::Index m) {
  return Eigen::Map<const PointMatrix>(v.row(k).data(), n, m);
}

// Points in the right half plane and on the imaginary axis.
std::vector<cd> test_points() {
  std::vector<cd> s;
  for (int k = 0; k < 20; ++k) {
    const double w = std::pow(10.0, -3.0 + 5.0 * k / 19.0);
    s.emplace_back(0.0, w);
    s.emplace_back(0.3 * w, w);
    s.emplace_back(w, 0.2);
  }
  return s;
}

Eigen::VectorXcd as_vector(const std::vector<cd>& s) { return Eigen::Map<const Eigen::VectorXcd>(s.data(), static_cast<Eigen::Index>(s.size())); }

const std::vector<std::vector<std::string>> kWoodBerry = {{"12.8*exp(-s)/(16.7s+1)", "-18.9*exp(-3s)/(21s+1)"},
                                                          {"6.6*exp(-7s)/(10.9s+1)", "-19.4*exp(-3s)/(14.4s+1)"}};
// Section 5.4.1, examples 1 and 2.
const std::vector<std::vector<std::string>> kEx1 = {{"1.2/(2s^0.5+1)", "0.6/(3s^0.7+1)"},
                                                    {"0.5/(s^0.8+1)", "1.5/(3s^0.6+1)"}};
const std::vector<std::vector<std::string>> kEx2 = {{"12.8*exp(-3s)/(16.7s^0.5+1)", "-18.9*exp(-s)/(21s^0.5+1)"},
                                                    {"6.6*exp(-s)/(10.9s^0.5+1)", "-19.4*exp(-7s)/(14.4s^0.5+1)"}};
const Closed kEx1F = {{fo(1.2, 2, 0.5), fo(0.6, 3, 0.7)}, {fo(0.5, 1, 0.8), fo(1.5, 3, 0.6)}};
const Closed kEx2F = {{fo(12.8, 16.7, 0.5, 3), fo(-18.9, 21, 0.5, 1)}, {fo(6.6, 10.9, 0.5, 1), fo(-19.4, 14.4, 0.5, 7)}};

double rel(cd a, cd b) { return std::abs(a - b) / std::max(1e-300, std::abs(b)); }

TEST(TfMatrix, EvaluatesElementsWithDelaysAgainstClosedForms) {
  const TfMatrix P = TfMatrix::parse(kEx2, {"u1", "u2"}, {"y1", "y2"});
  EXPECT_EQ(P.noutputs(), 2);
  EXPECT_EQ(P.ninputs(), 2);
  EXPECT_EQ(P.input_index("u2"), 1);
  EXPECT_DOUBLE_EQ(fracpp::delay(P(1, 0)), 1.0);
  const std::vector<cd> s = test_points();
  const PointMatrix v = P.evaluate(as_vector(s));
  ASSERT_EQ(v.rows(), static_cast<Eigen::Index>(s.size()));
  ASSERT_EQ(v.cols(), 4);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Eigen::MatrixXcd want = closed(kEx2F, s[k]);
    const Eigen::MatrixXcd got = at(v, static_cast<Eigen::Index>(k), 2, 2);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) EXPECT_LT(rel(got(i, j), want(i, j)), 1e-12) << "s=" << s[k];
    EXPECT_LT((P.evaluate(s[k]) - want).norm() / want.norm(), 1e-12);
  }
  const TfMatrix col = P.select({0, 1}, {1});
  EXPECT_EQ(col.ninputs(), 1);
  EXPECT_EQ(col.input_names(), std::vector<std::string>{"u2"});
}

TEST(TfMatrix, IntegerOrdersUseExactPowersIncludingTheOrigin) {
  // (s^2 + 2)/(s^3 + 3 s + 1) and 3/(2 s + 1): integer exponents by multiplication
  const TfMatrix P = TfMatrix::parse({{"(s^2+2)/(s^3+3s+1)", "3/(2s+1)"}});
  for (cd s : {cd(0.0, 0.0), cd(0.0, 2.0), cd(-0.5, 1.5), cd(3.0, -1.0)}) {
    const Eigen::MatrixXcd v = P.evaluate(s);
    EXPECT_LT(rel(v(0, 0), (s * s + 2.0) / (s * s * s + 3.0 * s + 1.0)), 1e-14);
    EXPECT_LT(rel(v(0, 1), 3.0 / (2.0 * s + 1.0)), 1e-14);
  }
}

TEST(TfMatrix, ProductsAndSumsKeepDelaysExactly) {
  const TfMatrix P = TfMatrix::parse(kEx2);
  const TfMatrix PP = P * P;
  const TfMatrix S = P + P - P;
  for (cd s : test_points()) {
    const Eigen::MatrixXcd F = closed(kEx2F, s);
    EXPECT_LT((PP.evaluate(s) - F * F).norm() / (F * F).norm(), 1e-11);
    EXPECT_LT((S.evaluate(s) - F).norm() / F.norm(), 1e-12);
    EXPECT_LT((P.scale(Fotf::parse("1/(s+1)")).evaluate(s) - F / (s + 1.0)).norm() / F.norm(), 1e-12);
  }
  // FotfSum elements (differently delayed products) evaluate as their sum
  EXPECT_TRUE(std::holds_alternative<fracpp::FotfSum>(PP(0, 0)));
}

TEST(TfMatrix, DcGainAndFrequencyResponse) {
  const TfMatrix P = TfMatrix::parse({{"12.8*exp(-s)/(16.7s+1)", "1/s"}});
  const Eigen::MatrixXd K = P.dc_gain();
  EXPECT_DOUBLE_EQ(K(0, 0), 12.8);
  EXPECT_TRUE(std::isinf(K(0, 1)));
  Eigen::VectorXd w(3);
  w << 0.01, 0.1, 1.0;
  const auto r = P.frequency_response(w);
  for (Eigen::Index k = 0; k < 3; ++k) {
    const cd jw(0.0, w(k));
    EXPECT_NEAR(r.magnitude(0, k), 12.8 / std::abs(16.7 * jw + 1.0), 1e-12);
    EXPECT_NEAR(r.phase(0, k), -std::atan(16.7 * w(k)) - w(k), 1e-12);  // unwrapped: delay included
    EXPECT_NEAR(r.magnitude(1, k), 1.0 / w(k), 1e-12);
  }
}

TEST(TfMatrix, BadInputNamesTheProblem) {
  EXPECT_THROW(TfMatrix::parse({{"1", "2"}, {"3"}}), std::invalid_argument);
  EXPECT_THROW(TfMatrix::parse({{"1", "2"}}, {"a"}), std::invalid_argument);
  EXPECT_THROW(TfMatrix::parse({{"1", "2"}}, {"a", "a"}), std::invalid_argument);
  const TfMatrix A = TfMatrix::parse({{"1", "2", "3"}});
  try {
    (void)(A * A);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dimension mismatch in product: (1, 3) @ (1, 3)"), std::string::npos);
  }
  EXPECT_THROW((void)(A + TfMatrix::parse({{"1", "2"}})), std::invalid_argument);
  try {
    (void)A.input_index("c");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown input name 'c'; known: ['u[0]', 'u[1]', 'u[2]']");
  }
  Eigen::VectorXd w(1);
  w << -1.0;
  EXPECT_THROW((void)A.frequency_response(w), std::invalid_argument);
}

TEST(Rga, WoodBerryStaticMatchesPublishedValue) {
  const Eigen::MatrixXd L = fracpp::mimo::static_rga(TfMatrix::parse(kWoodBerry));
  const double g11 = 12.8, g12 = -18.9, g21 = 6.6, g22 = -19.4;
  const double lam = 1.0 / (1.0 - g12 * g21 / (g11 * g22));
  EXPECT_NEAR(L(0, 0), 2.0094, 5e-5);  // published (dissertation 4.2.5)
  EXPECT_NEAR(L(0, 0), lam, 1e-12);
  EXPECT_NEAR(L(0, 1), 1.0 - lam, 1e-12);
  EXPECT_NEAR(L(1, 1), lam, 1e-12);
  const auto pairing = fracpp::mimo::rga_pairing(TfMatrix::parse(kWoodBerry));
  EXPECT_EQ(pairing.pairs, (std::vector<std::pair<int, int>>{{0, 0}, {1, 1}}));
  EXPECT_TRUE(pairing.all_positive);
}

TEST(Rga, FrequencyDependentAgainstEigenInverse) {
  const TfMatrix P = TfMatrix::parse(kEx2);
  Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(30, -3.0, 1.0);
  for (Eigen::Index k = 0; k < w.size(); ++k) w(k) = std::pow(10.0, w(k));
  const std::vector<Eigen::MatrixXcd> L = fracpp::mimo::rga(P, w);
  ASSERT_EQ(L.size(), 30u);
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    const Eigen::MatrixXcd G = closed(kEx2F, cd(0.0, w(k)));
    const Eigen::MatrixXcd want = G.cwiseProduct(G.inverse().transpose());
    EXPECT_LT((L[static_cast<std::size_t>(k)] - want).norm() / want.norm(), 1e-12);
  }
}

TEST(Rga, NonSquareAgainstNormalEquationsPseudoInverse) {
  Eigen::MatrixXd K(3, 2);
  K << 2.0, 0.3, 0.1, 1.5, 0.2, 0.25;
  const Eigen::MatrixXd pinv = (K.transpose() * K).inverse() * K.transpose();
  const Eigen::MatrixXd want = K.cwiseProduct(pinv.transpose());
  const Eigen::MatrixXd L = fracpp::mimo::rga(K);
  EXPECT_LT((L - want).norm(), 1e-12);
  for (int j = 0; j < 2; ++j) EXPECT_NEAR(L.col(j).sum(), 1.0, 1e-12);
  // As a system: outputs 0 and 1 have the largest row sums and are kept.
  TfMatrix::Rows rows;
  for (int i = 0; i < 3; ++i)
    rows.push_back({Fotf::parse(std::to_string(K(i, 0)) + "/(3s^0.7+1)"), Fotf::parse(std::to_string(K(i, 1)) + "/(2s^0.9+1)")});
  const auto pairing = fracpp::mimo::rga_pairing(TfMatrix(rows));
  EXPECT_EQ(pairing.pairs, (std::vector<std::pair<int, int>>{{0, 0}, {1, 1}}));
  const Eigen::Matrix2d sub = K.topRows(2);
  EXPECT_NEAR(pairing.lambdas(0), sub(0, 0) * sub.inverse()(0, 0), 1e-12);
  Eigen::MatrixXd R(3, 2);
  R << 1.0, 2.0, 2.0, 4.0, 3.0, 6.0;
  try {
    (void)fracpp::mimo::rga(R);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rank-deficient"), std::string::npos);
  }
}

TEST(Rga, PairingPicksTheKnownBestPermutationOf3x3) {
  // Dominated by the permutation (0->1, 1->2, 2->0): its RGA elements are near 1.
  Eigen::Matrix3d K;
  K << 0.1, 1.0, 0.0, 0.0, 0.2, 2.0, 3.0, 0.0, 0.1;
  const Eigen::Matrix3d L = K.cwiseProduct(K.inverse().transpose());
  const auto p = fracpp::mimo::rga_pairing(L);
  EXPECT_EQ(p.pairs, (std::vector<std::pair<int, int>>{{0, 1}, {1, 2}, {2, 0}}));
  EXPECT_NEAR(p.score, std::abs(L(0, 1) - 1) + std::abs(L(1, 2) - 1) + std::abs(L(2, 0) - 1), 1e-14);
  EXPECT_THROW((void)fracpp::mimo::rga_pairing(Eigen::MatrixXd::Ones(2, 3)), std::invalid_argument);
  EXPECT_THROW((void)fracpp::mimo::static_rga(TfMatrix::parse({{"1/(s+1)", "2/(2s^0.5+1)"}, {"2/(s+1)", "4/(3s^0.5+1)"}})),
               std::invalid_argument);
  EXPECT_THROW((void)fracpp::mimo::static_rga(TfMatrix::parse({{"1/s", "1"}, {"1", "2"}})), std::invalid_argument);
}

// P(s) D(s) from closed-form P and the result's D(s): off-diagonal zero, diagonal as expected.
void expect_decoupled(const fracpp::mimo::Decoupler& r, const Closed& F, const std::function<cd(cd)>& g11,
                      const std::function<cd(cd)>& g22, double tol) {
  const std::vector<cd> s = test_points();
  const PointMatrix D = r.evaluate(as_vector(s));
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Eigen::MatrixXcd P = closed(F, s[k]);
    const Eigen::MatrixXcd PD = P * at(D, static_cast<Eigen::Index>(k), 2, 2);
    const double scale = P.cwiseAbs().maxCoeff();
    EXPECT_LE(std::abs(PD(0, 1)) / scale, tol) << "s=" << s[k];
    EXPECT_LE(std::abs(PD(1, 0)) / scale, tol) << "s=" << s[k];
    EXPECT_LT(rel(PD(0, 0), g11(s[k])), 1e3 * tol);
    EXPECT_LT(rel(PD(1, 1), g22(s[k])), 1e3 * tol);
    ASSERT_TRUE(r.decoupled.has_value());
    EXPECT_LT(rel(r.decoupled->evaluate(s[k])(0, 0), g11(s[k])), 1e3 * tol);
  }
}

TEST(Decoupler, SimplifiedEq414WithArtificialDelaysEq420) {
  for (int ex = 1; ex <= 2; ++ex) {
    const Closed& F = ex == 1 ? kEx1F : kEx2F;
    const auto r = fracpp::mimo::decoupler(TfMatrix::parse(ex == 1 ? kEx1 : kEx2), DecouplerMethod::simplified);
    EXPECT_TRUE(r.proper) << r.message;  // eq. 4.16: 0.5 <= 0.7, 0.6 <= 0.8; example 2 equal orders
    EXPECT_EQ(r.causal, ex == 1);
    EXPECT_TRUE(r.exact);
    // eq. 4.15 times v(L22 - L21), v(L11 - L12) of eqs. 4.20-4.21 (example 2: 6 and 2)
    const double d1 = ex == 1 ? 0.0 : 6.0, d2 = ex == 1 ? 0.0 : 2.0;
    auto g11 = [&](cd s) { return (F[0][0](s) - F[0][1](s) * F[1][0](s) / F[1][1](s)) * std::exp(-d1 * s); };
    auto g22 = [&](cd s) { return (F[1][1](s) - F[0][1](s) * F[1][0](s) / F[0][0](s)) * std::exp(-d2 * s); };
    expect_decoupled(r, F, g11, g22, 1e-12);
    if (ex == 2) {
      EXPECT_DOUBLE_EQ(r.artificial_delays.at("D11"), 6.0);
      EXPECT_DOUBLE_EQ(r.artificial_delays.at("D22"), 2.0);
      EXPECT_DOUBLE_EQ(r.artificial_delays.at("D12"), 0.0);
      EXPECT_NE(r.message.find("{'D11': 6.0, 'D12': 0.0, 'D21': 0.0, 'D22': 2.0}"), std::string::npos) << r.message;
    }
  }
}

TEST(Decoupler, IdealEqualsInverseTimesTarget) {
  const auto r = fracpp::mimo::decoupler(TfMatrix::parse(kEx1), DecouplerMethod::ideal);
  ASSERT_TRUE(r.D.has_value());
  EXPECT_TRUE(r.proper && r.causal && r.exact);
  for (cd s : test_points()) {
    const Eigen::MatrixXcd P = closed(kEx1F, s);
    Eigen::Matrix2cd T = Eigen::Matrix2cd::Zero();
    T(0, 0) = P(0, 0);
    T(1, 1) = P(1, 1);
    const Eigen::MatrixXcd want = P.inverse() * T;
    EXPECT_LT((r.D->evaluate(s) - want).norm() / want.norm(), 1e-10) << "s=" << s;
  }
  expect_decoupled(r, kEx1F, kEx1F[0][0], kEx1F[1][1], 1e-10);
  const auto mixed = fracpp::mimo::decoupler(TfMatrix::parse(kEx2), DecouplerMethod::ideal);
  EXPECT_FALSE(mixed.proper || mixed.D.has_value());
  EXPECT_NE(mixed.message.find("quasi-polynomial"), std::string::npos);
}

TEST(Decoupler, InvertedCausalLoopEquationsGiveDiagP11P22) {
  const auto r = fracpp::mimo::decoupler(TfMatrix::parse(kEx1), DecouplerMethod::inverted);
  EXPECT_TRUE(r.proper && r.causal && r.exact);
  // Figure 4.4: u = r + Fb u, Fb = [[0, -P12/P11], [-P21/P22, 0]], solved with Eigen at each s.
  const std::vector<cd> s = test_points();
  const PointMatrix D = r.evaluate(as_vector(s));
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Eigen::MatrixXcd P = closed(kEx1F, s[k]);
    Eigen::Matrix2cd Fb = Eigen::Matrix2cd::Zero();
    Fb(0, 1) = -P(0, 1) / P(0, 0);
    Fb(1, 0) = -P(1, 0) / P(1, 1);
    const Eigen::Matrix2cd want = (Eigen::Matrix2cd::Identity() - Fb).inverse();
    EXPECT_LT((at(D, static_cast<Eigen::Index>(k), 2, 2) - want).norm() / want.norm(), 1e-12);
    ASSERT_TRUE(r.D.has_value());
    EXPECT_LT((r.D->evaluate(s[k]) - want).norm() / want.norm(), 1e-10);
  }
  expect_decoupled(r, kEx1F, kEx1F[0][0], kEx1F[1][1], 1e-12);
}

TEST(Decoupler, InvertedNonCausalIsRefusedWithTheInteractionItLeaves) {
  const auto r = fracpp::mimo::decoupler(TfMatrix::parse(kEx2), DecouplerMethod::inverted);
  EXPECT_TRUE(r.proper);
  EXPECT_FALSE(r.causal);
  EXPECT_FALSE(r.exact);
  EXPECT_FALSE(r.D.has_value());
  EXPECT_FALSE(r.decoupled.has_value());
  EXPECT_NE(r.message.find("method='simplified'"), std::string::npos) << r.message;
  // Independent numerics: the loop equations with the delay-free feedback elements of eq. 4.20
  // (v(L12 - L11) = v(L21 - L22) = 0), solved at each s; the largest off-diagonal of P D is the
  // interaction the message states.
  double off = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const cd s(0.0, std::pow(10.0, -3.0 + 5.0 * k / 999.0));
    const Eigen::MatrixXcd P = closed(kEx2F, s);
    Eigen::Matrix2cd Fb = Eigen::Matrix2cd::Zero();
    Fb(0, 1) = -fo(-18.9, 21, 0.5)(s) / fo(12.8, 16.7, 0.5)(s);
    Fb(1, 0) = -fo(6.6, 10.9, 0.5)(s) / fo(-19.4, 14.4, 0.5)(s);
    const Eigen::Matrix2cd D = (Eigen::Matrix2cd::Identity() - Fb).inverse();
    EXPECT_LT((r.evaluate(s) - D).norm() / D.norm(), 1e-12);
    const Eigen::MatrixXcd PD = P * D;
    off = std::max({off, std::abs(PD(0, 1)), std::abs(PD(1, 0))});
  }
  EXPECT_GT(off, 1.0);  // not approximately decoupled
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", off);
  EXPECT_NE(r.message.find(std::string("P(jw) D(jw)| = ") + buf), std::string::npos) << r.message << " vs " << buf;
}

TEST(Decoupler, Eq416VerdictNamesTheImproperElement) {
  // alpha11 = 0.9 > alpha12 = 0.5: D12 = -P12/P11 has relative order 0.5 - 0.9 < 0
  const TfMatrix P = TfMatrix::parse({{"1/(s^0.9+1)", "0.5/(s^0.5+1)"}, {"0.3/(s^0.8+1)", "1/(s^0.6+1)"}});
  const auto r = fracpp::mimo::decoupler(P, DecouplerMethod::simplified);
  EXPECT_FALSE(r.proper);
  EXPECT_NE(r.message.find("D12 = -P12/P11"), std::string::npos);
  EXPECT_NE(r.message.find("relative order -0.4 < 0"), std::string::npos) << r.message;
  EXPECT_EQ(r.message.find("D21"), std::string::npos);  // 0.6 <= 0.8: D21 is proper
  EXPECT_FALSE(fracpp::mimo::decoupler(P, DecouplerMethod::inverted).proper);
}

TEST(Decoupler, SingularProcessIsReportedNotDecoupled) {
  // Rows proportional: det P = 0 for every s, so P D = 0 whatever D.
  const TfMatrix P = TfMatrix::parse({{"1/(s^0.5+1)", "2/(s^0.5+1)"}, {"3/(2s^0.7+1)", "6/(2s^0.7+1)"}});
  for (auto method : {DecouplerMethod::simplified, DecouplerMethod::inverted}) {
    const auto r = fracpp::mimo::decoupler(P, method);
    EXPECT_FALSE(r.proper || r.causal || r.exact);
    EXPECT_FALSE(r.D.has_value());
    EXPECT_NE(r.message.find("singular"), std::string::npos) << r.message;
  }
  EXPECT_THROW((void)fracpp::mimo::decoupler(P, DecouplerMethod::ideal), std::invalid_argument);
}

TEST(Decoupler, NxNByCofactorsDiagonalisesP) {
  // 3 x 3 delay-free FO process; P D = diag(1 / (P^-1)_jj) with P^-1 from Eigen.
  const Closed F = {{fo(1.0, 2.0, 0.6), fo(0.2, 1.5, 0.6), fo(0.1, 1.0, 1.0)},
                    {fo(0.15, 1.0, 0.6), fo(1.0, 1.8, 0.6), fo(0.12, 2.0, 0.6)},
                    {fo(0.1, 1.2, 1.0), fo(0.2, 1.0, 0.6), fo(1.0, 2.2, 0.6)}};
  const TfMatrix P = TfMatrix::parse({{"1/(2s^0.6+1)", "0.2/(1.5s^0.6+1)", "0.1/(s+1)"},
                                      {"0.15/(s^0.6+1)", "1/(1.8s^0.6+1)", "0.12/(2s^0.6+1)"},
                                      {"0.1/(1.2s+1)", "0.2/(s^0.6+1)", "1/(2.2s^0.6+1)"}});
  const auto r = fracpp::mimo::simplified_decoupler(P);
  EXPECT_TRUE(r.proper && r.exact) << r.message;
  for (cd s : test_points()) {
    const Eigen::MatrixXcd Pc = closed(F, s);
    const Eigen::MatrixXcd PD = Pc * r.evaluate(s);
    const Eigen::MatrixXcd Pi = Pc.inverse();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (i == j) {
          EXPECT_LT(rel(PD(i, i), 1.0 / Pi(i, i)), 1e-9);
        } else {
          EXPECT_LT(std::abs(PD(i, j)), 1e-10) << "s=" << s;
        }
      }
    }
  }
  EXPECT_THROW((void)fracpp::mimo::simplified_decoupler(TfMatrix::parse({{"exp(-s)/(s+1)", "1"}, {"1", "1/(s+2)"}})),
               std::invalid_argument);
}

TEST(Decoupler, BadInputThrows) {
  EXPECT_THROW((void)fracpp::mimo::decoupler(TfMatrix::parse({{"1", "2", "3"}})), std::invalid_argument);
  EXPECT_THROW((void)fracpp::mimo::parse_decoupler_method("best"), std::invalid_argument);
  EXPECT_THROW((void)fracpp::mimo::decoupler(TfMatrix::parse({{"0", "1"}, {"1", "1/(s+1)"}})), std::invalid_argument);
  const TfMatrix P3 = TfMatrix::parse({{"1", "0", "0"}, {"0", "1", "0"}, {"0", "0", "1"}});
  EXPECT_THROW((void)fracpp::mimo::decoupler(P3, DecouplerMethod::ideal), std::invalid_argument);
}

}  // namespace
