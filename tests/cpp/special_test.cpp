#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "fracpp/special/gamma.hpp"
#include "fracpp/special/mittag_leffler.hpp"

#include "error_message.hpp"

using cplx = std::complex<double>;
using fracpp::mittag_leffler;
using fracpp::mittag_leffler_derivative;
using fracpp::mittag_leffler_matrix;

namespace {

constexpr double kSqrtPi = 1.7724538509055160273;

double rel(cplx a, cplx b) { return std::abs(a - b) / std::abs(b); }

// erfc(x) e^(x^2) for x > 0 by Laplace's continued fraction
// erfc x = e^(-x^2) / sqrt(pi) * 1 / (x + (1/2) / (x + 1 / (x + (3/2) / (x + 2 / (x + ...))))),
// evaluated bottom-up; accurate to rounding for x >= 5 with 200 levels.
double erfcx_cf(double x) {
  double t = x;
  for (int k = 200; k >= 1; --k) t = x + 0.5 * k / t;
  return 1.0 / (kSqrtPi * t);
}

using fracpp_test::message_of;

}  // namespace

TEST(MittagLeffler, OneOneIsExp) {
  for (double x : {-50.0, -20.0, -7.5, -1.0, -0.3, 0.0, 0.4, 1.0, 3.0, 12.0, 50.0, 700.0}) {
    // e^x has condition number |x|: allow a few ulps times that.
    EXPECT_LE(rel(mittag_leffler(x, 1.0), std::exp(x)), 4e-16 * std::max(1.0, std::abs(x))) << x;
  }
  for (cplx z : {cplx(2, 3), cplx(-5, 0.1), cplx(-30, 20), cplx(0.5, -0.7), cplx(10, -40)}) {
    EXPECT_LE(rel(mittag_leffler(z, 1.0), std::exp(z)), 4e-16 * std::max(1.0, std::abs(z))) << z;
  }
  EXPECT_EQ(mittag_leffler(710.0, 1.0), std::numeric_limits<double>::infinity());
}

TEST(MittagLeffler, TwoOneIsCosAndCosh) {
  for (double x : {0.1, 0.9, 2.0, 5.0, 17.3, 40.0, 100.0}) {
    // E_2(-x^2) = cos x: absolute error against the O(1) scale (cos x has zeros).
    EXPECT_NEAR(mittag_leffler(-x * x, 2.0), std::cos(x), 2e-15 * x) << x;
  }
  for (double z : {0.5, 3.0, 30.0, 400.0}) {
    EXPECT_LE(rel(mittag_leffler(z, 2.0), std::cosh(std::sqrt(z))), 1e-15 * std::sqrt(z) + 4e-16)
        << z;
  }
}

TEST(MittagLeffler, OneTwoIsExpm1OverZ) {
  for (double z : {-40.0, -3.0, -0.5, 0.7, 2.5, 9.0, 30.0}) {
    EXPECT_LE(rel(mittag_leffler(z, 1.0, 2.0), std::expm1(z) / z), 1e-15 * std::max(1.0, z)) << z;
  }
  const cplx z(1.5, -2.5);
  EXPECT_LE(rel(mittag_leffler(z, 1.0, 2.0), (std::exp(z) - 1.0) / z), 2e-15);
}

TEST(MittagLeffler, OneHalfIsErfcx) {
  // E_{1/2}(z) = exp(z^2) erfc(-z); direct where exp(z^2) does not overflow.
  for (double z : {-5.0, -2.0, -0.9, -0.2, 0.3, 1.0, 2.5, 6.0}) {
    const double exact = std::exp(z * z) * std::erfc(-z);
    EXPECT_LE(rel(mittag_leffler(z, 0.5), exact), 1e-14 * std::max(1.0, z * z)) << z;
  }
  // E_{1/2}(-30) = erfcx(30): exp(900) overflows. Reference 0.0187958888614167514971253290494
  // (mpmath 1.3, 50 digits: exp(900) * erfc(30)), and Laplace's continued fraction.
  EXPECT_LE(rel(mittag_leffler(-30.0, 0.5), 0.0187958888614167514971253290494), 4e-16);
  for (double x : {10.0, 30.0, 300.0, 1e4}) {
    EXPECT_LE(rel(mittag_leffler(-x, 0.5), erfcx_cf(x)), 1e-15) << x;
  }
  EXPECT_LE(rel(erfcx_cf(10.0), 0.0561409927438225858575173872204683), 1e-15);  // mpmath
  EXPECT_EQ(mittag_leffler(30.0, 0.5), std::numeric_limits<double>::infinity());  // ~2e390
}

TEST(MittagLeffler, ZeroAndVanishingReciprocalGammas) {
  for (double b : {-2.0, -0.5, 0.0, 0.3, 1.0, 2.5}) {
    EXPECT_DOUBLE_EQ(mittag_leffler(0.0, 0.7, b), fracpp::rgamma(b)) << b;
  }
  // E_{1,0}(z) = z e^z and E_{2,0}(z) = sqrt(z) sinh(sqrt(z)): the k = 0 term vanishes.
  for (double z : {-6.0, -1.0, 0.5, 3.0, 20.0}) {
    EXPECT_LE(rel(mittag_leffler(z, 1.0, 0.0), z * std::exp(z)), 4e-16 * std::max(1.0, std::abs(z)))
        << z;
  }
  for (double x : {0.5, 2.0, 7.0}) {
    EXPECT_LE(rel(mittag_leffler(x * x, 2.0, 0.0), x * std::sinh(x)), 2e-15) << x;
    EXPECT_NEAR(mittag_leffler(-x * x, 2.0, 0.0), -x * std::sin(x), 4e-15 * x) << x;
  }
}

TEST(MittagLeffler, PrabhakarClosedForms) {
  // E^g_{1,g}(z) = e^z / Gamma(g), since (g)_k / Gamma(k + g) = 1 / Gamma(g).
  for (double g : {0.5, 2.0, 2.7}) {
    for (cplx z : {cplx(-0.5, 0), cplx(0.4, 0), cplx(3, 0), cplx(-4, 3), cplx(2, -6)}) {
      EXPECT_LE(rel(mittag_leffler(z, 1.0, g, g), std::exp(z) / std::tgamma(g)),
                1e-15 * std::max(1.0, std::abs(z)))
          << "gamma " << g << " z " << z;
    }
    // Exponentially small value (the algebraic part vanishes): needs Kummer's transformation.
    EXPECT_LE(rel(mittag_leffler(-8.0, 1.0, g, g), std::exp(-8.0) / std::tgamma(g)), 1e-15) << g;
  }
  // E^2_{1,1}(z) = sum (k + 1) z^k / k! = (1 + z) e^z.
  for (double z : {-9.0, -2.0, 0.5, 4.0}) {
    EXPECT_LE(rel(mittag_leffler(z, 1.0, 1.0, 2.0), (1.0 + z) * std::exp(z)), 1e-14) << z;
  }
  // gamma = 1 reduces to the two-parameter function.
  EXPECT_DOUBLE_EQ(mittag_leffler(-3.0, 0.6, 1.4, 1.0), mittag_leffler(-3.0, 0.6, 1.4));
}

TEST(MittagLeffler, PrabhakarAlphaAboveOneClosedForm) {
  // d/dz E_{2,1} = E^2_{2,3} and E_{2,1}(z) = cosh(sqrt z): E^2_{2,3}(z) = sinh(sqrt z) / (2 sqrt z).
  // Refused before (alpha must be in (0, 1] when gamma != 1).
  for (cplx z : {cplx(-30.0), cplx(-9.0), cplx(-2.5), cplx(3.0), cplx(10.0), cplx(-4.0, 3.0), cplx(2.0, -6.0)}) {
    const cplx r = std::sqrt(z), ref = std::sinh(r) / (2.0 * r);
    EXPECT_LE(std::abs(mittag_leffler(z, 2.0, 3.0, 2.0) - ref), 2e-14 * std::abs(ref)) << z;
  }
}

TEST(MittagLeffler, DerivativeClosedForms) {
  for (double z : {-20.0, -1.5, 0.0, 0.3, 2.0, 10.0}) {
    EXPECT_LE(rel(mittag_leffler_derivative(z, 1.0), std::exp(z)), 4e-16 * std::max(1.0, std::abs(z)) + 1e-15)
        << z;
  }
  // d/dz e^(z^2) erfc(-z) = 2 z e^(z^2) erfc(-z) + 2 / sqrt(pi).
  for (double z : {-4.0, -1.0, -0.4, 0.5, 1.5}) {
    const double exact = 2.0 * z * std::exp(z * z) * std::erfc(-z) + 2.0 / kSqrtPi;
    EXPECT_LE(rel(mittag_leffler_derivative(z, 0.5), exact), 2e-14) << z;
  }
  // d/dz cosh(sqrt z) = sinh(sqrt z) / (2 sqrt z); second derivative (w cosh w - sinh w) / (4 w^3).
  for (double z : {0.5, 4.0, 25.0}) {
    const double w = std::sqrt(z);
    EXPECT_LE(rel(mittag_leffler_derivative(z, 2.0), std::sinh(w) / (2 * w)), 1e-14) << z;
    EXPECT_LE(rel(mittag_leffler_derivative(z, 2.0, 1.0, 1.0, 2),
                  (w * std::cosh(w) - std::sinh(w)) / (4 * w * w * w)),
              1e-13)
        << z;
  }
  // Prabhakar: d/dz E^g_{1,g}(z) = e^z / Gamma(g).
  EXPECT_LE(rel(mittag_leffler_derivative(-3.0, 1.0, 2.5, 2.5), std::exp(-3.0) / std::tgamma(2.5)),
            1e-14);
}

TEST(MittagLeffler, ArraysBroadcastParameters) {
  Eigen::VectorXd x(4);
  x << -2.0, -0.5, 0.5, 2.0;
  Eigen::VectorXd one(1), alpha(4);
  one << 1.0;
  alpha << 1.0, 1.0, 2.0, 2.0;
  const Eigen::VectorXd e = mittag_leffler(x, alpha, one, one);
  EXPECT_NEAR(e[0], std::exp(-2.0), 1e-15);
  EXPECT_NEAR(e[3], std::cosh(std::sqrt(2.0)), 1e-15);
  Eigen::VectorXd bad(2);
  bad << 1.0, 1.0;
  EXPECT_EQ(message_of([&] { mittag_leffler(x, bad, one, one); }),
            "alpha must have length 1 or 4 (the length of z), got 2");
  Eigen::VectorXcd z(2);
  z << cplx(1, 1), cplx(-3, 0.5);
  const Eigen::VectorXcd ez = mittag_leffler(z, one, one, one);
  EXPECT_LE(rel(ez[1], std::exp(z[1])), 1e-15);
}

TEST(MittagLeffler, MatrixAlphaOneIsExpm) {
  // Non-normal matrices against Eigen's Pade-based exp(), an independent implementation.
  Eigen::MatrixXd a(4, 4);
  a << -1.0, 30.0, 0.0, 5.0,
       0.0, -1.2, 40.0, 0.0,
       0.0, 0.0, -0.9, 25.0,
       0.3, 0.0, 0.0, -2.0;
  const Eigen::MatrixXd expected = a.exp();
  const Eigen::MatrixXd got = mittag_leffler_matrix(a, 1.0);
  EXPECT_LE((got - expected).norm() / expected.norm(), 1e-13);
  Eigen::MatrixXcd c(3, 3);
  c << cplx(0.5, 1), cplx(2, 0), cplx(0, -1),
       cplx(0, 0), cplx(-1, 0.5), cplx(3, 1),
       cplx(1, 0), cplx(0, 0), cplx(0.2, -2);
  const Eigen::MatrixXcd ce = c.exp();
  EXPECT_LE((mittag_leffler_matrix(c, 1.0) - ce).norm() / ce.norm(), 1e-13);
}

TEST(MittagLeffler, MatrixJordanBlockUsesDerivatives) {
  // E(J) for J = lambda I + N (3x3 Jordan block) has entries f^(k)(lambda) / k!;
  // f = E_2 = cosh(sqrt z) at lambda = 2: f' = sinh(w) / (2 w), f'' = (w cosh w - sinh w) / (4 w^3).
  const double lam = 2.0, w = std::sqrt(lam);
  Eigen::Matrix3d j;
  j << lam, 1, 0, 0, lam, 1, 0, 0, lam;
  const double f0 = std::cosh(w), f1 = std::sinh(w) / (2 * w),
               f2 = (w * std::cosh(w) - std::sinh(w)) / (4 * w * w * w);
  Eigen::Matrix3d expected;
  expected << f0, f1, f2 / 2, 0, f0, f1, 0, 0, f0;
  const Eigen::MatrixXd got = mittag_leffler_matrix(j, 2.0);
  EXPECT_LE((got - expected).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(MittagLeffler, MatrixDiagonalisableWithKnownEigenvectors) {
  // A = V diag(d) V^-1, E_{1/2}(A) = V diag(erfcx(-d)) V^-1 with a non-orthogonal V.
  Eigen::Matrix3d v;
  v << 1, 2, 0, 0, 1, 3, 1, 0, 1;
  const Eigen::Vector3d d(-1.5, -0.4, 0.8);
  const Eigen::Matrix3d vi = v.inverse();
  const Eigen::Matrix3d a = v * d.asDiagonal() * vi;
  Eigen::Vector3d fd;
  for (int i = 0; i < 3; ++i) fd[i] = std::exp(d[i] * d[i]) * std::erfc(-d[i]);
  const Eigen::Matrix3d expected = v * fd.asDiagonal() * vi;
  const Eigen::MatrixXd got = mittag_leffler_matrix(a, 0.5);
  EXPECT_LE((got - expected).norm() / expected.norm(), 1e-13);
}

TEST(MittagLeffler, InvalidArgumentsNameTheParameter) {
  EXPECT_EQ(message_of([] { mittag_leffler(1.0, 2.5); }), "alpha must be in (0, 2], got 2.5");
  EXPECT_THROW(mittag_leffler(1.0, 0.0), std::domain_error);
  EXPECT_THROW(mittag_leffler(1.0, -1.0), std::domain_error);
  EXPECT_EQ(message_of([] { mittag_leffler(1.0, std::nan("")); }), "alpha must be finite, got nan");
  EXPECT_THROW(mittag_leffler(1.0, 0.5, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  EXPECT_EQ(message_of([] { mittag_leffler(1.0, 0.5, 1.0, 0.0); }), "gamma must be > 0, got 0");
  EXPECT_EQ(message_of([] { mittag_leffler(1.0, 2.5, 1.0, 2.0); }), "alpha must be in (0, 2], got 2.5");
  EXPECT_THROW(mittag_leffler(std::nan(""), 0.5), std::invalid_argument);
  EXPECT_THROW(mittag_leffler(cplx(1.0, std::numeric_limits<double>::infinity()), 0.5),
               std::invalid_argument);
  EXPECT_THROW(mittag_leffler_derivative(1.0, 0.5, 1.0, 1.0, -1), std::invalid_argument);
  EXPECT_EQ(message_of([] { mittag_leffler_matrix(Eigen::MatrixXd::Zero(2, 3), 0.5); }),
            "a must be a square matrix, got 2x3");
  EXPECT_THROW(mittag_leffler_matrix(Eigen::MatrixXd(0, 0), 0.5), std::invalid_argument);
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(2, 2);
  m(0, 1) = std::nan("");
  EXPECT_THROW(mittag_leffler_matrix(m, 0.5), std::invalid_argument);
  EXPECT_THROW(mittag_leffler_matrix(Eigen::MatrixXd::Identity(2, 2), 3.0), std::domain_error);
}
