#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>

#include "fracpp/lti/analysis.hpp"
#include "fracpp/lti/fotf.hpp"

namespace {
using fracpp::Fotf;
using cd = std::complex<double>;
const double kPi = std::acos(-1.0);

cd p(cd s, double a) { return std::exp(a * std::log(s)); }

std::vector<cd> random_points() {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> re(-2.0, 3.0), im(-3.0, 3.0);
  std::vector<cd> pts;
  for (int i = 0; i < 20; ++i) pts.emplace_back(re(gen), im(gen));
  return pts;
}

void expect_close(cd a, cd b, double tol = 1e-12) { EXPECT_LE(std::abs(a - b), tol * (1 + std::abs(b))) << a << " vs " << b; }

Fotf make(std::vector<double> nc, std::vector<double> ne, std::vector<double> dc, std::vector<double> de, double L = 0) {
  using V = Eigen::Map<Eigen::VectorXd>;
  return Fotf(V(nc.data(), nc.size()), V(ne.data(), ne.size()), V(dc.data(), dc.size()), V(de.data(), de.size()), L);
}
}  // namespace

TEST(FotfParse, WoodBerryLikeStringMatchesHandFormula) {
  const Fotf g = Fotf::parse("12.8*exp(-s)/(16.7*s^0.5 + 1)");
  EXPECT_DOUBLE_EQ(g.delay(), 1.0);
  for (cd s : random_points()) expect_close(g.evaluate(s), 12.8 * std::exp(-s) / (16.7 * p(s, 0.5) + 1.0));
}

TEST(FotfParse, OperatorsScientificNotationAndImplicitProducts) {
  const Fotf g = Fotf::parse("-(2.5e-1 s**1.5 - 3) / (s^2.2*0.8 + 0.5 s^0.9 + 1E0) * exp(-0.25 s)");
  EXPECT_DOUBLE_EQ(g.delay(), 0.25);
  for (cd s : random_points())
    expect_close(g.evaluate(s), -(0.25 * p(s, 1.5) - 3.0) / (0.8 * p(s, 2.2) + 0.5 * p(s, 0.9) + 1.0) * std::exp(-0.25 * s));
  const Fotf h = Fotf::parse("1/s^-0.5 + s^(1/2)");  // 1/s^-0.5 = s^0.5, so h = 2 s^0.5
  for (cd s : random_points()) expect_close(h.evaluate(s), 2.0 * p(s, 0.5));
}

TEST(FotfParse, ErrorsNameThePosition) {
  auto where = [](const std::string& text) -> std::string {
    try {
      Fotf::parse(text);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(where("2*x + 1").find("unexpected 'x' at position 2"), std::string::npos) << where("2*x + 1");
  EXPECT_NE(where("1/(s + 1").find("missing ')' at position 8"), std::string::npos) << where("1/(s + 1");
  EXPECT_NE(where("s^").find("at position 2"), std::string::npos);
  EXPECT_NE(where("exp(2 s)").find("non-causal"), std::string::npos);
  EXPECT_NE(where("1e+").find("malformed exponent in number at position 3"), std::string::npos) << where("1e+");
  EXPECT_NE(where("").find("empty expression"), std::string::npos);
  EXPECT_NE(where("(s+1)^0.5").find("monomials"), std::string::npos) << where("(s+1)^0.5");
}

TEST(FotfArithmetic, IdentitiesHoldAtRandomPoints) {
  const Fotf g1 = Fotf::parse("(s^0.5 + 2)/(s^1.3 + s + 1)");
  const Fotf g2 = Fotf::parse("3 s^0.7/(s^2 + 0.5)");
  auto G1 = [](cd s) { return (p(s, 0.5) + 2.0) / (p(s, 1.3) + s + 1.0); };
  auto G2 = [](cd s) { return 3.0 * p(s, 0.7) / (s * s + 0.5); };
  const Fotf sum = g1 + g2, diff = g1 - g2, prod = g1 * g2, quot = g1 / g2;
  const Fotf fb = fracpp::feedback(g1, g2), pfb = fracpp::feedback(g1, g2, +1);
  for (cd s : random_points()) {
    expect_close(sum.evaluate(s), G1(s) + G2(s), 1e-10);
    expect_close(diff.evaluate(s), G1(s) - G2(s), 1e-10);
    expect_close(prod.evaluate(s), G1(s) * G2(s), 1e-10);
    expect_close(quot.evaluate(s), G1(s) / G2(s), 1e-10);
    expect_close(fb.evaluate(s), G1(s) / (1.0 + G1(s) * G2(s)), 1e-10);
    expect_close(pfb.evaluate(s), G1(s) / (1.0 - G1(s) * G2(s)), 1e-10);
  }
}

TEST(FotfArithmetic, TermsMergeAndCommonPowersCancel) {
  const Fotf g = Fotf::parse("(s^0.5 + s^0.5000000000000001 + 2 s^0.5)/(s^0.5 * (s + 1))");
  ASSERT_EQ(g.num_coeffs().size(), 1);
  EXPECT_DOUBLE_EQ(g.num_coeffs()(0), 4.0);
  EXPECT_EQ(g.num_exponents()(0), 0.0);
  EXPECT_EQ(g.den_coeffs().size(), 2);
  const Fotf zero = Fotf::parse("(s+1) - (1+s)");
  EXPECT_TRUE(zero.is_zero());
}

TEST(FotfDelay, ProductsAddQuotientsSubtractSumsNeedACommonDelay) {
  const Fotf a = Fotf::parse("exp(-s)/(s+1)"), b = Fotf::parse("2 exp(-2 s)/(s^0.5+1)");
  EXPECT_DOUBLE_EQ((a * b).delay(), 3.0);
  EXPECT_DOUBLE_EQ((b / a).delay(), 1.0);
  EXPECT_THROW(a / b, std::domain_error);
  EXPECT_THROW(a + b, std::domain_error);
  EXPECT_DOUBLE_EQ((a + a * Fotf::parse("s")).delay(), 1.0);
  EXPECT_THROW(fracpp::feedback(a, Fotf::constant(1.0)), std::domain_error);
  EXPECT_THROW(make({1}, {0}, {1, 1}, {1, 0}, -1.0), std::invalid_argument);
  EXPECT_THROW(make({1, 2}, {0}, {1}, {0}), std::invalid_argument);
  EXPECT_THROW(make({}, {}, {1}, {0}), std::invalid_argument);
  EXPECT_THROW(make({NAN}, {0}, {1}, {0}), std::invalid_argument);
  EXPECT_THROW(make({1}, {0}, {0}, {0}), std::invalid_argument);
}

TEST(FotfEvaluation, DcGainPropernessHighFrequency) {
  EXPECT_DOUBLE_EQ(Fotf::parse("3/(2 s^0.5 + 4)").dc_gain(), 0.75);
  EXPECT_EQ(Fotf::parse("s^0.5/(s + 1)").dc_gain(), 0.0);
  EXPECT_TRUE(std::isinf(Fotf::parse("1/(s^1.5 + s^0.5)").dc_gain()));
  const Fotf g = Fotf::parse("(s^1.2 + s^0.8 + s^0.4 + 1)/(s^1.6 + s^0.8 + 1)");  // eq. 2.69: strictly proper
  EXPECT_TRUE(g.is_strictly_proper());
  EXPECT_NEAR(g.relative_order(), 0.4, 1e-15);
  EXPECT_FALSE(Fotf::parse("s^1.5/(s+1)").is_proper());
  EXPECT_TRUE(Fotf::parse("(2 s+1)/(s+1)").is_proper());
  EXPECT_FALSE(Fotf::parse("(2 s+1)/(s+1)").is_strictly_proper());
  EXPECT_DOUBLE_EQ(Fotf::parse("(2 s+1)/(4 s+1)").high_frequency_gain(), 0.5);
}

TEST(FotfFrequencyResponse, UnwrappedPhaseIncludesDelayExactly) {
  const Fotf g = Fotf::parse("exp(-s)/(s + 1)^3");
  Eigen::VectorXd w(4);
  w << 0.01, 1.0, 10.0, 100.0;
  const auto fr = fracpp::frequency_response(g, w);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(fr.phase(i), -3 * std::atan(w(i)) - w(i), 1e-12);
    EXPECT_NEAR(fr.magnitude(i), std::pow(1 + w(i) * w(i), -1.5), 1e-14);
  }
  const Fotf h = Fotf::parse("1/(s^0.5 + 1)");
  const auto fh = fracpp::frequency_response(h, w);
  for (int i = 0; i < 4; ++i) {
    const cd v = 1.0 / (p(cd(0, w(i)), 0.5) + 1.0);
    EXPECT_NEAR(fh.phase(i), std::arg(v), 1e-13);
    EXPECT_NEAR(fh.magnitude(i), std::abs(v), 1e-14);
  }
}

TEST(Commensurate, Table22PolesOfDissertationEq266) {
  const Fotf g = Fotf::parse("1/(s^2.6 + s^1.3 + 1)");
  const auto c = fracpp::commensurate_order(g);
  ASSERT_TRUE(c.commensurate);
  EXPECT_EQ(c.lambda, 10);
  EXPECT_EQ(c.den_degree, 26);
  const auto r = fracpp::pole_roots(g);
  ASSERT_EQ(r.w.size(), 26);
  int first = 0;
  for (bool b : r.first_sheet) first += b;
  EXPECT_EQ(first, 2);
  ASSERT_EQ(r.s.size(), 2);
  EXPECT_NEAR(std::abs(r.s(0) - std::conj(r.s(1))), 0.0, 1e-12);
  // Table 2.2 row: w = 0.9871 +- 0.1604i, s = -0.0403 +- 0.9992i.
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(r.s(k).real(), -0.0403, 1e-4);
    EXPECT_NEAR(std::abs(r.s(k).imag()), 0.9992, 1e-4);
  }
  // Every table 2.2 w-plane root appears in the computed set.
  const double tab[13][2] = {{-0.9968, 0.0805}, {-0.9200, 0.3920}, {-0.8452, 0.5345}, {-0.6324, 0.7746},
                             {-0.5000, 0.8660}, {-0.2000, 0.9798}, {-0.0403, 0.9992}, {0.2782, 0.9605},
                             {0.4287, 0.9035},  {0.6927, 0.7212},  {0.9871, 0.1604},  {0.9485, 0.3167},
                             {0.7994, 0.6007}};
  for (const auto& t : tab) {
    double best = 1e9;
    for (Eigen::Index i = 0; i < r.w.size(); ++i) best = std::min(best, std::abs(r.w(i) - cd(t[0], t[1])));
    EXPECT_LT(best, 1e-4) << t[0] << " " << t[1];
  }
}

TEST(Commensurate, IrrationalOrdersAreNotCommensurate) {
  const Fotf g = make({1}, {0}, {1, 1}, {std::sqrt(2.0), 0});
  EXPECT_FALSE(fracpp::commensurate_order(g).commensurate);
  EXPECT_THROW(fracpp::pole_roots(g), std::domain_error);
}

TEST(Stability, ExplicitMatignonAboveItsDegreeLimitIsRefused) {
  // lambda = 1000, degree 1001: the companion eigenproblem would take minutes.
  const Fotf g = Fotf::parse("1/(s^1.001 + 1)");
  EXPECT_THROW(fracpp::stability(g, fracpp::StabilityMethod::matignon), std::domain_error);
  // s^1.001 = -1 at s = exp(+-j pi / 1.001): on the first sheet, |arg s| > pi / 2: stable.
  const auto r = fracpp::stability(g);
  EXPECT_EQ(r.method, "argument principle");
  EXPECT_TRUE(r.stable);
  EXPECT_EQ(r.rhp_poles, 0);
}

TEST(Stability, MatignonChecksOfTheIssue) {
  struct Case { const char* tf; bool stable; };
  for (const Case& c : {Case{"1/(s^1.5+1)", true}, Case{"1/(s^2.5+1)", false}, Case{"1/(s^1.9+1)", true},
                        Case{"1/(s^2.1+1)", false}, Case{"1/(0.8 s^2.2 + 0.5 s^0.9 + 1)", true}}) {
    const auto r = fracpp::stability(Fotf::parse(c.tf));
    EXPECT_EQ(r.method, "matignon");
    EXPECT_EQ(r.stable, c.stable) << c.tf;
    EXPECT_EQ(r.margin_deg > 0, c.stable) << c.tf;
    const auto a = fracpp::stability(Fotf::parse(c.tf), fracpp::StabilityMethod::argument_principle);
    EXPECT_EQ(a.stable, c.stable) << "argument principle " << c.tf;
    EXPECT_LT(a.error, 1e-3);
  }
  // s^1.5 + 1: roots w^3 = -1, the closest w has arg 60 deg > 45 deg: margin 2*60 - 90 = 30 deg.
  EXPECT_NEAR(fracpp::stability(Fotf::parse("1/(s^1.5+1)")).margin_deg, 30.0, 1e-9);
  // s^2.5 + 1: s = e^{+-j pi/2.5}, two poles in the right half plane.
  EXPECT_EQ(fracpp::stability(Fotf::parse("1/(s^2.5+1)")).rhp_poles, 2);
  EXPECT_EQ(fracpp::stability(Fotf::parse("1/(s^2.5+1)"), fracpp::StabilityMethod::argument_principle).rhp_poles, 2);
}

TEST(Stability, ArgumentPrincipleForIrrationalOrders) {
  // s^a + 1 = 0 at s = e^{+-j pi/a} on the principal sheet iff a > 1; in the RHP iff a >= 2.
  const auto st = fracpp::stability(make({1}, {0}, {1, 1}, {std::sqrt(3.0), 0}));
  EXPECT_EQ(st.method, "argument principle");
  EXPECT_TRUE(st.stable);
  const auto un = fracpp::stability(make({1}, {0}, {1, 1}, {std::sqrt(5.0), 0}));
  EXPECT_FALSE(un.stable);
  EXPECT_EQ(un.rhp_poles, 2);
  EXPECT_FALSE(fracpp::stability(Fotf::parse("1/(s^1.5 - 1)"), fracpp::StabilityMethod::argument_principle).stable);
}

TEST(Margins, IntegratorWithDelayClosedForm) {
  const double K = 2.0, L = 0.3;
  const Fotf g = Fotf::constant(K) / Fotf::s() * Fotf::constant(1.0).with_delay(L);
  const auto m = fracpp::stability_margins(g);
  EXPECT_NEAR(m.gain_crossover, K, 1e-9);
  EXPECT_NEAR(m.phase_margin_deg, 90.0 - L * K * 180.0 / kPi, 1e-8);
  EXPECT_NEAR(m.phase_crossover, kPi / (2 * L), 1e-9);
  EXPECT_NEAR(m.gain_margin, kPi / (2 * L) / K, 1e-9);
}

TEST(Margins, FractionalIntegratorHasConstantPhase) {
  // K / s^a: |L| = 1 at w = K^(1/a), phase -a*90 deg everywhere: PM = 180 - 90 a, no phase crossover.
  const Fotf g = Fotf::parse("4/s^1.5");
  const auto m = fracpp::stability_margins(g);
  EXPECT_NEAR(m.gain_crossover, std::pow(4.0, 1 / 1.5), 1e-9);
  EXPECT_NEAR(m.phase_margin_deg, 45.0, 1e-9);
  EXPECT_TRUE(std::isinf(m.gain_margin));
}

TEST(Margins, CrossoversOnGridPointsAreExact) {
  // 4/(s (s+1)^2): L(j1) = -2, so gm = 1/2 at 1 rad/s; 100/(s (s^2+10s+100)): L(j10) = -1/10.
  // Both crossovers sit on points of the default grid (200 per decade from 1e-4).
  const auto a = fracpp::stability_margins(Fotf::parse("4/(s^3 + 2 s^2 + s)"));
  EXPECT_NEAR(a.gain_margin, 0.5, 1e-12);
  EXPECT_NEAR(a.phase_crossover, 1.0, 1e-12);
  const auto b = fracpp::stability_margins(Fotf::parse("100/(s^3 + 10 s^2 + 100 s)"));
  EXPECT_NEAR(b.gain_margin, 10.0, 1e-11);
  EXPECT_NEAR(b.phase_crossover, 10.0, 1e-11);
  ASSERT_EQ(b.phase_crossovers.size(), 1);
}

TEST(Margins, FractionalIntegratorWithDelayClosedForm) {
  // L = K e^(-T s) / s^a: |L| = 1 at wc = K^(1/a); phase -a pi/2 - T w reaches -pi at
  // wp = (pi - a pi/2) / T; gm = wp^a / K, pm = pi - a pi/2 - T wc, delay margin pm / wc.
  for (double a : {0.5, 0.8, 1.3, 1.7}) {
    const double K = 1.7, T = 0.2;
    const Fotf g = (Fotf::constant(K) / Fotf::parse("s^" + std::to_string(a))).with_delay(T);
    const auto m = fracpp::stability_margins(g);
    const double wc = std::pow(K, 1.0 / a), wp = (kPi - a * kPi / 2) / T, pm = kPi - a * kPi / 2 - T * wc;
    EXPECT_NEAR(m.gain_crossover, wc, 1e-12 * wc) << a;
    EXPECT_NEAR(m.phase_margin_deg, pm * 180.0 / kPi, 1e-9) << a;
    EXPECT_NEAR(m.phase_crossover, wp, 1e-12 * wp) << a;
    EXPECT_NEAR(m.gain_margin, std::pow(wp, a) / K, 1e-11 * std::pow(wp, a) / K) << a;
    EXPECT_NEAR(m.delay_margin, pm / wc, 1e-11) << a;
  }
}

TEST(RootLocus, BranchesStartAtPolesAndEndAtZeros) {
  // (s+2)/((s+1)(s+3)): integer case, closed-loop poles roots of s^2 + (4+K)s + 3 + 2K.
  const Fotf g = Fotf::parse("(s+2)/(s^2+4 s+3)");
  Eigen::VectorXd K(3);
  K << 0.0, 1.0, 10.0;
  const auto rl = fracpp::root_locus(g, K);
  EXPECT_EQ(rl.lambda, 1);
  EXPECT_EQ(rl.w.cols(), 2);
  for (Eigen::Index k = 0; k < rl.gains.size(); ++k) {
    const double kk = rl.gains(k);
    for (int j = 0; j < 2; ++j) {
      const cd s = rl.s(k, j);
      EXPECT_LT(std::abs(s * s + (4 + kk) * s + 3.0 + 2 * kk), 1e-8);
    }
  }
  EXPECT_EQ(rl.asymptote_angles_w.size(), 1);
  EXPECT_NEAR(rl.asymptote_angles_w(0), kPi, 1e-12);
  const auto fr = fracpp::root_locus(Fotf::parse("(s^1.2 + 1)/(0.8 s^2.2 + 0.5 s^0.9 + 1)"), Eigen::VectorXd());
  EXPECT_EQ(fr.lambda, 10);
  EXPECT_EQ(fr.w.cols(), 22);
  // Continuity: consecutive points of a branch move by less than the step bound (or bisection limit).
  double worst = 0;
  for (Eigen::Index k = 1; k < fr.gains.size(); ++k)
    for (Eigen::Index j = 0; j < fr.w.cols(); ++j)
      worst = std::max(worst, std::abs(fr.w(k, j) - fr.w(k - 1, j)) / (1 + std::abs(fr.w(k - 1, j))));
  EXPECT_LT(worst, 0.06);
}

TEST(RootLocus, AsymptotesFollowTheorem2) {
  // 1/(s^1.5 + 1): lambda = 2, alpha_n - beta_m = 3; theorem 2 directions (2h+1) lambda/3 * 180 deg
  // on the first sheet are +-120 deg; in w the three asymptotes are at +-60 and 180 deg.
  const auto rl = fracpp::root_locus(Fotf::parse("1/(s^1.5 + 1)"), Eigen::VectorXd::LinSpaced(3, 0.0, 1.0));
  ASSERT_EQ(rl.asymptote_angles_w.size(), 3);
  ASSERT_EQ(rl.asymptote_angles_s.size(), 2);
  EXPECT_NEAR(std::abs(rl.asymptote_angles_s(0)), 2 * kPi / 3, 1e-12);
  EXPECT_NEAR(rl.asymptote_angles_s(0), -rl.asymptote_angles_s(1), 1e-12);
  // Centroid: (sum of the roots of w^3 + 1) / 3 = 0.
  EXPECT_NEAR(std::abs(rl.asymptote_centroid_w), 0.0, 1e-12);
}

#include "fracpp/lti/fotf_sum.hpp"

TEST(FotfSum, DifferentlyDelayedTermsStayExact) {
  const Fotf a = Fotf::parse("exp(-s)/(s+1)"), b = Fotf::parse("2 exp(-3 s)/(s^0.5+1)");
  const fracpp::FotfSum g = fracpp::delayed_sum(a, b);
  EXPECT_EQ(g.terms().size(), 2u);
  EXPECT_DOUBLE_EQ(g.delay(), 1.0);
  for (cd s : random_points()) {
    const cd ref = std::exp(-s) / (s + 1.0) + 2.0 * std::exp(-3.0 * s) / (p(s, 0.5) + 1.0);
    expect_close(g.evaluate(s), ref);
    expect_close(g.without_delay().evaluate(s) * std::exp(-s), ref);
    expect_close((g * Fotf::parse("exp(-0.5 s) s")).evaluate(s), ref * std::exp(-0.5 * s) * s);
  }
  // Equal delays merge back into one term; cancellation leaves the other term only.
  EXPECT_EQ((g + (-b)).terms().size(), 1u);
  EXPECT_THROW(g / Fotf::parse("exp(-2 s)"), std::domain_error);
}

TEST(FotfSum, FrequencyResponsePhaseIsUnwrapped) {
  // e^{-jw} (1 + 0.5 e^{-2jw}): the second factor's argument stays in (-pi/6, pi/6).
  const fracpp::FotfSum g = fracpp::delayed_sum(Fotf::parse("exp(-s)"), Fotf::parse("0.5 exp(-3 s)"));
  Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(101, 0.0, 50.0);
  const auto fr = fracpp::frequency_response(g, w);
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    const cd f = 1.0 + 0.5 * std::exp(cd(0, -2 * w(i)));
    EXPECT_NEAR(fr.phase(i), -w(i) + std::arg(f), 1e-9) << w(i);
    EXPECT_NEAR(fr.magnitude(i), std::abs(f), 1e-12);
  }
}

TEST(FotfDelay, DelaysFromArithmeticCompareWithTolerance) {
  const Fotf a = Fotf::parse("exp(-0.1 s)") * Fotf::parse("exp(-0.2 s)");
  const Fotf b = Fotf::parse("exp(-0.3 s)/(s+1)");
  EXPECT_NO_THROW(a + b);
  EXPECT_EQ(fracpp::delayed_sum(a, b).terms().size(), 1u);
}

TEST(Stability, FineOrdersFallBackToTheArgumentPrinciple) {
  // s^1.001 + 1: lambda = 1000, degree 1001 (too large for the companion matrix); stable (a < 2).
  const auto r = fracpp::stability(Fotf::parse("1/(s^1.001 + 1)"));
  EXPECT_EQ(r.method, "argument principle");
  EXPECT_TRUE(r.stable);
}

namespace {
// Issue 11: inputs that crashed, hung or raised the wrong exception.
TEST(FotfParse, DeepNestingIsRefusedNotAStackOverflow) {
  const std::string deep = std::string(7000, '(') + "s" + std::string(7000, ')');
  try {
    (void)Fotf::parse(deep);
    FAIL() << "7000 nested parentheses were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nesting deeper than 200 levels"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)Fotf::parse(std::string(5000, '-') + "s"), std::invalid_argument);
  const Fotf g = Fotf::parse(std::string(100, '(') + "s" + std::string(100, ')'));
  expect_close(g.evaluate(cd(0.3, 0.4)), cd(0.3, 0.4));
}

TEST(FotfParse, NumberBeyondDoubleRangeIsAnInvalidArgument) {
  try {
    (void)Fotf::parse("1e309/(s+1)");
    FAIL() << "1e309 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("number out of range"), std::string::npos) << e.what();
  }
  EXPECT_DOUBLE_EQ(Fotf::parse("1e308").dc_gain(), 1e308);
}

TEST(Fotf, OrdersAboveTheLimitAreRefused) {
  EXPECT_THROW((void)Fotf::parse("1/(s^1e308 + 1)"), std::invalid_argument);
  EXPECT_THROW((void)make({1}, {0}, {1, 1}, {1001, 0}), std::domain_error);
  EXPECT_THROW((void)Fotf::parse("s^600 * s^600"), std::invalid_argument);
  const Fotf ok = make({1}, {0}, {1, 1}, {1000, 0});
  EXPECT_DOUBLE_EQ(ok.den_exponents()(0), Fotf::max_order);
}
}  // namespace
