#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <vector>

#include "fracpp/lti/analysis.hpp"
#include "fracpp/lti/fotf.hpp"
#include "fracpp/lti/laplace.hpp"
#include "fracpp/lti/roots.hpp"

namespace {
using cd = std::complex<double>;
using fracpp::FirstSheetRoots;
using fracpp::RootMethod;
const double kPi = std::acos(-1.0);

Eigen::VectorXd vec(std::vector<double> v) { return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())); }

// D(s) = sum a_j s^alpha_j on the principal branch, written independently of the library.
cd eval(const std::vector<double>& a, const std::vector<double>& e, cd s) {
  cd v = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j) v += a[j] * (e[j] == 0.0 ? cd(1.0) : std::pow(s, e[j]));
  return v;
}

double rel_residual(const std::vector<double>& a, const std::vector<double>& e, cd s) {
  double m = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j) m += std::abs(a[j]) * std::pow(std::abs(s), e[j]);
  return std::abs(eval(a, e, s)) / m;
}

// Zeros of D on the first sheet by the argument principle on the boundary of
// {eps < |s| < R, -pi < arg s <= pi}: the big circle, the upper side of the cut (arg pi) inward,
// the small circle clockwise, the lower side (arg -pi) outward. D must not vanish on it.
double winding_count(const std::vector<double>& a, const std::vector<double>& e, double eps, double R) {
  std::vector<cd> path;
  const int n = 40000;
  for (int k = 0; k <= n; ++k) path.push_back(std::polar(R, -kPi + 2 * kPi * k / n));
  for (int k = 0; k <= n; ++k) path.push_back(std::polar(R * std::pow(eps / R, double(k) / n), kPi));
  for (int k = 0; k <= n; ++k) path.push_back(std::polar(eps, kPi - 2 * kPi * k / n));
  for (int k = 0; k <= n; ++k) path.push_back(std::polar(eps * std::pow(R / eps, double(k) / n), -kPi));
  double total = 0.0;
  cd prev = eval(a, e, path[0]);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const cd cur = eval(a, e, path[i]);
    total += std::arg(cur / prev);
    prev = cur;
  }
  return total / (2 * kPi);
}

std::vector<cd> sorted(const Eigen::VectorXcd& v) {
  std::vector<cd> out(v.data(), v.data() + v.size());
  std::sort(out.begin(), out.end(), [](cd x, cd y) { return x.imag() != y.imag() ? x.imag() < y.imag() : x.real() < y.real(); });
  return out;
}
}  // namespace

TEST(FirstSheetRoots, QuadraticInSAlphaMatchesClosedForm) {
  // s^(2/lambda) + 2 zeta s^(1/lambda) + 1: w = -zeta +- j sqrt(1 - zeta^2) (w = s^(1/lambda)),
  // on the first sheet iff |arg w| < pi/lambda, then s = w^lambda.
  for (int lambda : {1, 2, 3, 4, 5}) {
    for (double zeta : {-0.9, -0.3, 0.2, 0.7}) {
      const std::vector<double> a{1.0, 2 * zeta, 1.0}, e{2.0 / lambda, 1.0 / lambda, 0.0};
      const FirstSheetRoots r = fracpp::first_sheet_roots(vec(a), vec(e));
      ASSERT_EQ(r.method, RootMethod::companion);
      ASSERT_EQ(r.lambda, lambda);
      ASSERT_EQ(r.w.size(), 2);
      const cd w_ref(-zeta, std::sqrt(1 - zeta * zeta));
      const auto w = sorted(r.w);
      EXPECT_LT(std::abs(w[1] - w_ref), 1e-14);
      EXPECT_LT(std::abs(w[0] - std::conj(w_ref)), 1e-14);
      const bool on = std::arg(w_ref) < kPi / lambda;
      const Eigen::VectorXcd s = r.first_sheet();
      ASSERT_EQ(s.size(), on ? 2 : 0) << "lambda " << lambda << " zeta " << zeta;
      if (on) {
        const auto ss = sorted(s);
        EXPECT_LT(std::abs(ss[1] - std::pow(w_ref, lambda)), 1e-13);
        EXPECT_LT(std::abs(ss[0] - std::pow(std::conj(w_ref), lambda)), 1e-13);
        for (cd x : ss) EXPECT_LT(rel_residual(a, e, x), 1e-14);
        EXPECT_LT(r.max_error, 1e-14);
      }
    }
  }
}

TEST(FirstSheetRoots, HalfAndThreeHalvesOrders) {
  // s^0.5 + 1: w = -1 has arg pi > pi/2, no first-sheet root.
  const FirstSheetRoots h = fracpp::first_sheet_roots(vec({1.0, 1.0}), vec({0.5, 0.0}));
  EXPECT_EQ(h.w.size(), 1);
  EXPECT_EQ(h.first_sheet().size(), 0);
  // s^1.5 + 1: w^3 = -1, w = e^{+-i pi/3} on the sheet (pi/3 < pi/2), s = e^{+-2 i pi/3}.
  const FirstSheetRoots t = fracpp::first_sheet_roots(vec({1.0, 1.0}), vec({1.5, 0.0}));
  EXPECT_EQ(t.w.size(), 3);
  const auto s = sorted(t.first_sheet());
  ASSERT_EQ(s.size(), 2u);
  EXPECT_LT(std::abs(s[0] - std::polar(1.0, -2 * kPi / 3)), 1e-14);
  EXPECT_LT(std::abs(s[1] - std::polar(1.0, 2 * kPi / 3)), 1e-14);
}

TEST(FirstSheetRoots, RootOnTheBranchCutCountsOnce) {
  // s^(2/3) - s^(1/3) + 1: w = e^{+-i pi/3}, exactly on the boundary arg w = pi/lambda; the
  // root s = -1 (where (-1)^(1/3) = e^{i pi/3} on the principal branch) is counted once.
  const std::vector<double> a{1.0, -1.0, 1.0}, e{2.0 / 3, 1.0 / 3, 0.0};
  EXPECT_LT(std::abs(eval(a, e, cd(-1.0, 0.0))), 1e-15);
  const FirstSheetRoots r = fracpp::first_sheet_roots(vec(a), vec(e));
  ASSERT_EQ(r.lambda, 3);
  const Eigen::VectorXcd s = r.first_sheet();
  ASSERT_EQ(s.size(), 1);
  EXPECT_EQ(s(0).imag(), 0.0);
  EXPECT_NEAR(s(0).real(), -1.0, 1e-14);
  for (Eigen::Index i = 0; i < r.w.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    EXPECT_EQ(r.on_sheet[k], r.w(i).imag() > 0) << r.w(i);
    EXPECT_EQ(r.on_cut[k], r.w(i).imag() > 0);
  }
  // s + 1 in the w plane of order 1/2 (w = +-i on the boundary) and of order 1 (w = -1): the
  // same single root.
  fracpp::RootOptions o;
  o.lambda = 2;
  const FirstSheetRoots r2 = fracpp::first_sheet_roots(vec({1.0, 1.0}), vec({1.0, 0.0}), o);
  const FirstSheetRoots r1 = fracpp::first_sheet_roots(vec({1.0, 1.0}), vec({1.0, 0.0}));
  ASSERT_EQ(r2.w.size(), 2);
  ASSERT_EQ(r2.first_sheet().size(), 1);
  ASSERT_EQ(r1.first_sheet().size(), 1);
  EXPECT_EQ(r2.first_sheet()(0), cd(-1.0, 0.0));
  EXPECT_EQ(r1.first_sheet()(0), cd(-1.0, 0.0));
  // The boundary in the w plane: arg w = pi/lambda is on the sheet, -pi/lambda is not.
  EXPECT_TRUE(fracpp::on_first_sheet(std::polar(2.0, kPi / 4), 4));
  EXPECT_FALSE(fracpp::on_first_sheet(std::polar(2.0, -kPi / 4), 4));
  EXPECT_TRUE(fracpp::on_first_sheet(std::polar(2.0, kPi / 4 * (1 - 1e-6)), 4));
  EXPECT_TRUE(fracpp::on_first_sheet(std::polar(2.0, -kPi / 4 * (1 - 1e-6)), 4));
  EXPECT_FALSE(fracpp::on_first_sheet(std::polar(2.0, kPi / 4 * (1 + 1e-6)), 4));
  EXPECT_TRUE(fracpp::on_first_sheet(cd(0.0, 0.0), 4));
}

TEST(FirstSheetRoots, BranchPointIsARootAtTheOrigin) {
  // s^1.5 + s^0.5 = s^0.5 (s + 1): w = 0 (s = 0, the branch point) and w = +-i (s = -1 once).
  const FirstSheetRoots r = fracpp::first_sheet_roots(vec({1.0, 1.0}), vec({1.5, 0.5}));
  const auto s = sorted(r.first_sheet());
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0].real(), -1.0, 1e-14);
  EXPECT_EQ(s[0].imag(), 0.0);
  EXPECT_EQ(s[1], cd(0.0, 0.0));
  // The inverse Laplace transform subtracts neither (both lie inside its contour).
  EXPECT_EQ(fracpp::first_sheet_poles(vec({1.0, 1.0}), vec({1.5, 0.5})).size(), 0);
}

TEST(FirstSheetRoots, IrrationalOrdersBySearchWithIndependentCount) {
  const double r2 = std::sqrt(2.0), r5 = std::sqrt(5.0);
  for (const auto& [a, e] : {std::pair<std::vector<double>, std::vector<double>>{{1.0, 3.0, 1.0}, {r5, r2, 0.0}},
                             {{1.0, -0.5, 1.0}, {r5, r2, 0.0}},
                             {{1.0, 0.4, 2.0}, {kPi / 2, 0.5, 0.0}}}) {
    const FirstSheetRoots r = fracpp::first_sheet_roots(vec(a), vec(e));
    EXPECT_EQ(r.method, RootMethod::search);
    EXPECT_EQ(r.w.size(), 0);
    const double count = winding_count(a, e, 1e-6, 1e3);
    EXPECT_NEAR(count, std::round(count), 1e-6);
    EXPECT_EQ(r.s.size(), static_cast<Eigen::Index>(std::lround(count)));
    for (Eigen::Index i = 0; i < r.s.size(); ++i) {
      EXPECT_LT(rel_residual(a, e, r.s(i)), 1e-12);
      EXPECT_LE(r.error(i), fracpp::kRootResidualTolerance);
    }
  }
}

TEST(FirstSheetRoots, HugeCommensurateDegreeTakesTheSearchFast) {
  // lambda = 1000: a degree-1000 (1999) companion matrix would take tens of seconds.
  struct Case { std::vector<double> a, e; };
  for (const Case& c : {Case{{1.0, 1.0, 1.0}, {0.999, 0.001, 0.0}}, Case{{1.0, 0.5, 1.0}, {1.999, 0.999, 0.0}}}) {
    const auto t0 = std::chrono::steady_clock::now();
    const FirstSheetRoots r = fracpp::first_sheet_roots(vec(c.a), vec(c.e));
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(secs, 0.5);
    EXPECT_EQ(r.method, RootMethod::search);
    const double count = winding_count(c.a, c.e, 1e-6, 1e3);
    EXPECT_NEAR(count, std::round(count), 1e-6);
    ASSERT_EQ(r.s.size(), static_cast<Eigen::Index>(std::lround(count)));
    for (Eigen::Index i = 0; i < r.s.size(); ++i) EXPECT_LT(rel_residual(c.a, c.e, r.s(i)), 1e-12);
  }
  // The same through poles(): the commensurate G takes the search above kCompanionMaxDegree.
  const auto p = fracpp::pole_roots(fracpp::Fotf::parse("1/(s^1.999 + 0.5 s^0.999 + 1)"));
  EXPECT_EQ(p.method, RootMethod::search);
  EXPECT_EQ(p.s.size(), 2);
  EXPECT_EQ(fracpp::pole_roots(fracpp::Fotf::parse("1/(s^0.999 + s^0.001 + 1)")).s.size(), 0);
}

TEST(FirstSheetRoots, LaplaceAndAnalysisGiveIdenticalRoots) {
  for (const char* text : {"1/(s^2.6 + s^1.3 + 1)", "1/(s^1.5 + 1)", "1/(s^2.5 - 0.2 s^0.5 + 4)", "1/(s^2 + 0.4 s + 4)"}) {
    const fracpp::Fotf g = fracpp::Fotf::parse(text);
    const auto a = sorted(fracpp::pole_roots(g).s);
    const auto b = sorted(fracpp::first_sheet_poles(g.den_coeffs(), g.den_exponents()));
    const auto c = sorted(fracpp::first_sheet_roots(g.den_coeffs(), g.den_exponents()).first_sheet());
    ASSERT_EQ(a.size(), b.size()) << text;
    ASSERT_EQ(a.size(), c.size()) << text;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i], b[i]) << text;
      EXPECT_EQ(a[i], c[i]) << text;
    }
  }
}

TEST(SheetPreimages, AllSolutionsOfThePrincipalPower) {
  // s^1.5 = e^{0.6 i pi}: s = e^{0.4 i pi} and e^{-(1.4/1.5) i pi} (1.5 (-1.4/1.5) pi = -1.4 pi).
  const auto p = fracpp::sheet_preimages(std::polar(1.0, 0.6 * kPi), 1.5);
  ASSERT_EQ(p.size(), 2u);
  for (cd s : p) EXPECT_LT(std::abs(std::pow(s, 1.5) - std::polar(1.0, 0.6 * kPi)), 1e-14);
  // The same poles from the characteristic polynomial s^3 - 2 cos(0.6 pi) s^1.5 + 1 of the
  // state space with eigenvalues e^{+-0.6 i pi} in sigma = s^1.5.
  const auto q = fracpp::first_sheet_roots(vec({1.0, -2 * std::cos(0.6 * kPi), 1.0}), vec({3.0, 1.5, 0.0})).first_sheet();
  auto pm = p;
  for (cd s : fracpp::sheet_preimages(std::polar(1.0, -0.6 * kPi), 1.5)) pm.push_back(s);
  ASSERT_EQ(static_cast<Eigen::Index>(pm.size()), q.size());
  const auto qs = sorted(q);
  std::sort(pm.begin(), pm.end(), [](cd x, cd y) { return x.imag() != y.imag() ? x.imag() < y.imag() : x.real() < y.real(); });
  for (std::size_t i = 0; i < pm.size(); ++i) EXPECT_LT(std::abs(pm[i] - qs[i]), 1e-13);
  // order 0.5: at most one preimage, none for |arg sigma| > pi/2; the boundary +pi/2 maps to the cut.
  EXPECT_EQ(fracpp::sheet_preimages(std::polar(1.0, 0.6 * kPi), 0.5).size(), 0u);
  const auto c = fracpp::sheet_preimages(std::polar(1.0, 0.5 * kPi), 0.5);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0], cd(-1.0, 0.0));
  EXPECT_EQ(fracpp::sheet_preimages(std::polar(1.0, -0.5 * kPi), 0.5).size(), 0u);
  const auto d = fracpp::sheet_preimages(cd(4.0, 0.0), 0.5);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d[0].real(), 16.0, 1e-13);
  EXPECT_EQ(fracpp::sheet_preimages(cd(0.0, 0.0), 0.7), std::vector<cd>{cd(0.0, 0.0)});
  EXPECT_THROW(fracpp::sheet_preimages(cd(1.0, 0.0), 0.0), std::invalid_argument);
}

TEST(FirstSheetRoots, BadInputThrowsNamingTheParameter) {
  EXPECT_THROW(fracpp::first_sheet_roots(vec({1.0}), vec({1.0, 0.0})), std::invalid_argument);
  EXPECT_THROW(fracpp::first_sheet_roots(vec({}), vec({})), std::invalid_argument);
  EXPECT_THROW(fracpp::first_sheet_roots(vec({1.0, 1.0}), vec({-0.5, 0.0})), std::invalid_argument);
  EXPECT_THROW(fracpp::first_sheet_roots(vec({0.0, 0.0}), vec({0.5, 0.0})), std::invalid_argument);
  EXPECT_THROW(fracpp::first_sheet_roots(vec({NAN, 1.0}), vec({0.5, 0.0})), std::invalid_argument);
  fracpp::RootOptions o;
  o.lambda = 3;
  try {
    fracpp::first_sheet_roots(vec({1.0, 1.0}), vec({0.5, 0.0}), o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1/lambda"), std::string::npos);
  }
}
