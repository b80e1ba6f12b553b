#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <stdexcept>

#include "fracpp/lti/siso.hpp"

namespace {
using cd = std::complex<double>;
using fracpp::Fotf;
using fracpp::FotfSum;
using fracpp::Siso;

TEST(SisoAlgebra, DifferentlyDelayedSumIsExactAndCollapsesBack) {
  const Fotf a = Fotf::parse("exp(-s)/(s+1)");
  const Fotf b = Fotf::parse("2*exp(-3s)/(s^0.5+2)");
  const Siso sum = fracpp::add(a, b);
  ASSERT_TRUE(std::holds_alternative<FotfSum>(sum));
  const cd s(0.3, 0.7);
  const cd expected = std::exp(-s) / (s + 1.0) + 2.0 * std::exp(-3.0 * s) / (std::sqrt(s) + 2.0);
  EXPECT_NEAR(std::abs(fracpp::evaluate(sum, s) - expected), 0.0, 1e-14);
  EXPECT_DOUBLE_EQ(fracpp::delay(sum), 1.0);
  EXPECT_NEAR(fracpp::dc_gain(sum), 1.0 + 1.0, 1e-15);
  // (a + b) - b leaves the single term a, a Fotf again.
  const Siso back = fracpp::subtract(sum, b);
  ASSERT_TRUE(std::holds_alternative<Fotf>(back));
  EXPECT_NEAR(std::abs(fracpp::evaluate(back, s) - std::exp(-s) / (s + 1.0)), 0.0, 1e-14);
}

TEST(SisoAlgebra, ZerosStayExact) {
  const Fotf a = Fotf::parse("exp(-2s)/(s+1)");
  const Siso zero = Fotf::constant(0.0);
  EXPECT_TRUE(fracpp::is_zero(fracpp::multiply(a, zero)));
  const Siso kept = fracpp::add(zero, a);
  ASSERT_TRUE(std::holds_alternative<Fotf>(kept));
  EXPECT_DOUBLE_EQ(fracpp::delay(kept), 2.0);
}

TEST(SisoAlgebra, ProductAndQuotientByAFotfDistributeOverASum) {
  const Siso sum = fracpp::add(Fotf::parse("exp(-s)"), Fotf::parse("exp(-2s)"));
  const Fotf g = Fotf::parse("1/(s^0.5+1)");
  const cd s(0.2, 1.1);
  const cd base = std::exp(-s) + std::exp(-2.0 * s);
  EXPECT_NEAR(std::abs(fracpp::evaluate(fracpp::multiply(sum, g), s) - base / (std::sqrt(s) + 1.0)), 0.0, 1e-14);
  EXPECT_NEAR(std::abs(fracpp::evaluate(fracpp::divide(sum, g), s) - base * (std::sqrt(s) + 1.0)), 0.0, 1e-13);
  EXPECT_THROW(fracpp::divide(g, sum), std::domain_error);
  EXPECT_THROW(fracpp::multiply(sum, sum), std::domain_error);
}
}  // namespace
