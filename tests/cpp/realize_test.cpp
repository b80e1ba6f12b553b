#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

#include "fracpp/lti/element_filter.hpp"
#include "fracpp/lti/fotf.hpp"
#include "fracpp/mimo/decoupler_filter.hpp"
#include "fracpp/special/mittag_leffler.hpp"

#include "allocation_counter.hpp"

namespace {

using fracpp::ElementFilter;
using fracpp::ElementFilterOptions;
using fracpp::Fotf;
using fracpp::RealizedElement;
using fracpp::mimo::DecouplerFilter;
using fracpp::mimo::DecouplerFilterOptions;
using cd = std::complex<double>;

constexpr double kPi = 3.14159265358979323846;
const cd kJ(0.0, 1.0);

Fotf vec_fotf(std::vector<double> nc, std::vector<double> ne, std::vector<double> dc, std::vector<double> de,
              double delay = 0.0) {
  auto v = [](const std::vector<double>& x) { return Eigen::Map<const Eigen::VectorXd>(x.data(), x.size()).eval(); };
  return Fotf(v(nc), v(ne), v(dc), v(de), delay);
}

// H(e^{j w dt}) of an SOS cascade evaluated directly from its rows (independent of
// sos_frequency_response).
cd sos_at(const Eigen::MatrixXd& sos, double w, double dt) {
  const cd z1 = std::exp(-kJ * w * dt);
  cd h = 1.0;
  for (Eigen::Index i = 0; i < sos.rows(); ++i) {
    h *= (sos(i, 0) + sos(i, 1) * z1 + sos(i, 2) * z1 * z1) / (sos(i, 3) + sos(i, 4) * z1 + sos(i, 5) * z1 * z1);
  }
  return h;
}

// Least-squares fit y ~ a cos(w t) + b sin(w t) + c + d t over samples [from, y.size()): the phasor
// Y with y ~ Re(Y e^{j w t}), the constant and the drift absorbing what is left of the transient.
cd phasor(const std::vector<double>& y, double w, double dt, std::size_t from) {
  const auto m = static_cast<Eigen::Index>(y.size() - from);
  Eigen::MatrixXd A(m, 4);
  Eigen::VectorXd b(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    const double t = static_cast<double>(from + static_cast<std::size_t>(k)) * dt;
    A(k, 0) = std::cos(w * t);
    A(k, 1) = std::sin(w * t);
    A(k, 2) = 1.0;
    A(k, 3) = t;
    b(k) = y[from + static_cast<std::size_t>(k)];
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
  return {x(0), -x(1)};
}

// First-order FO element K exp(-L s) / (T s^alpha + 1) with its closed forms.
struct Fopdt {
  double K, T, alpha, L;
  Fotf fotf() const { return vec_fotf({K}, {0.0}, {T, 1.0}, {alpha, 0.0}, L); }
  cd at(double w) const { return K * std::exp(-kJ * w * L) / (T * std::pow(kJ * w, alpha) + 1.0); }
  // step response K (1 - E_alpha(-(t - L)^alpha / T)), t > L
  double step(double t) const {
    if (t <= L) return 0.0;
    return K * (1.0 - fracpp::mittag_leffler(-std::pow(t - L, alpha) / T, alpha));
  }
};

// The plant driven through a zero-order hold by u (N x 2 samples, row k held on [k dt, (k+1) dt)),
// sampled at t_n = n dt: y_i(t_n) = sum_j sum_k (u_j(k) - u_j(k-1)) S_ij((n - k) dt), exact.
std::vector<std::vector<double>> simulate_zoh(const Fopdt (&P)[2][2], const std::vector<std::vector<double>>& u,
                                              double dt) {
  const std::size_t N = u[0].size();
  std::vector<std::vector<double>> y(2, std::vector<double>(N, 0.0));
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      std::vector<double> S(N), du(N);
      for (std::size_t m = 0; m < N; ++m) S[m] = P[i][j].step(static_cast<double>(m) * dt);
      for (std::size_t k = 0; k < N; ++k) du[k] = u[static_cast<std::size_t>(j)][k] - (k ? u[static_cast<std::size_t>(j)][k - 1] : 0.0);
      for (std::size_t n = 0; n < N; ++n) {
        double acc = 0.0;
        for (std::size_t k = 0; k <= n; ++k) acc += du[k] * S[n - k];
        y[static_cast<std::size_t>(i)][n] += acc;
      }
    }
  }
  return y;
}

Eigen::Index nearest(const Eigen::VectorXd& grid, double w) {
  Eigen::Index best = 0;
  for (Eigen::Index k = 1; k < grid.size(); ++k) {
    if (std::abs(std::log(grid(k) / w)) < std::abs(std::log(grid(best) / w))) best = k;
  }
  return best;
}

TEST(RealizeElement, HalfOrderIntegratorWithinReportedBandError) {
  // s^-0.5 (s^0.5 itself is improper, eq. 4.16's sense, and refused)
  const Fotf g = vec_fotf({1.0}, {0.0}, {1.0}, {0.5});
  const double dt = 0.01;
  ElementFilterOptions o;
  o.omega_b = 1e-2;
  const RealizedElement r = fracpp::realize_element(g, dt, o);
  EXPECT_DOUBLE_EQ(r.omega_h, 0.1 * kPi / dt);
  ASSERT_EQ(r.omega.size(), 200);
  EXPECT_DOUBLE_EQ(r.omega(0), 1e-2);
  EXPECT_NEAR(r.omega(199), 0.1 * kPi / dt, 1e-9);
  for (Eigen::Index k = 0; k < r.omega.size(); ++k) {
    const double w = r.omega(k);
    const cd exact = std::pow(w, -0.5) * std::exp(-kJ * kPi / 4.0);  // (j w)^-0.5
    const double err = std::abs(sos_at(r.sos, w, dt) - exact) / std::abs(exact);
    // the report agrees with the closed form to the rounding of evaluating the SOS near z = 1
    EXPECT_NEAR(err, r.relative_error(k), 1e-6 * err) << "w = " << w;
  }
  // worst at the band edges, a decade inside Oustaloup's own band: about 5 % for f = 0.5 whatever N
  EXPECT_LT(r.max_relative_error, 0.06);
  EXPECT_LT(r.relative_error(100), 0.005);  // mid-band
  EXPECT_DOUBLE_EQ(r.max_relative_error, r.max_relative_error_with_delay);  // no delay
}

TEST(RealizeElement, CfeApproximationReportsItsTrueError) {
  const Fotf g = vec_fotf({1.0}, {0.0}, {1.0}, {0.5});
  const double dt = 0.01;
  ElementFilterOptions o;
  o.method = fracpp::FractionalApprox::cfe;
  o.order = 8;
  o.omega_b = 5.0;  // CFE expands about z = infinity: accurate within a couple of decades below Nyquist
  o.omega_h = 60.0;
  const RealizedElement r = fracpp::realize_element(g, dt, o);
  for (Eigen::Index k = 0; k < r.omega.size(); ++k) {
    const double w = r.omega(k);
    const cd exact = std::pow(w, -0.5) * std::exp(-kJ * kPi / 4.0);
    const double err = std::abs(sos_at(r.sos, w, dt) - exact) / std::abs(exact);
    EXPECT_NEAR(err, r.relative_error(k), 1e-6 * err);
  }
  EXPECT_LT(r.max_relative_error, 0.05);
}

TEST(RealizeElement, DelayedFirstOrderImpulseResponseMatchesClosedForm) {
  // 1/(2 s + 1) exp(-0.1234 s), dt = 0.01: 12.34 samples of delay, 10 whole + a Lagrange FIR of 2.34
  const double dt = 0.01, L = 0.1234;
  const Fotf g = vec_fotf({1.0}, {0.0}, {2.0, 1.0}, {1.0, 0.0}, L);
  ElementFilterOptions o;
  o.omega_b = 0.01;
  const RealizedElement r = fracpp::realize_element(g, dt, o);
  EXPECT_EQ(r.delay_samples, 11);
  EXPECT_NEAR(r.fractional_delay, 1.34, 1e-12);
  ElementFilter f(r);
  const int N = 40000;  // time constant 200 samples: the tail beyond is below e^-200
  std::vector<double> h(N);
  for (int n = 0; n < N; ++n) h[static_cast<std::size_t>(n)] = f.update(n == 0 ? 1.0 : 0.0);
  for (Eigen::Index k = 0; k < r.omega.size(); k += 7) {
    const double w = r.omega(k);
    cd H = 0.0;
    for (int n = 0; n < N; ++n) H += h[static_cast<std::size_t>(n)] * std::exp(-kJ * (w * dt * n));
    const cd exact = std::exp(-kJ * w * L) / (2.0 * kJ * w + 1.0);
    EXPECT_LE(std::abs(H - exact) / std::abs(exact), r.relative_error_with_delay(k) * (1 + 1e-6) + 1e-9) << w;
  }
  EXPECT_LT(r.max_relative_error_with_delay, 0.01);
}

TEST(FractionalDelay, LagrangeFirMatchesExpOfDelay) {
  const double dt = 0.01, L = 0.0537;  // 5.37 samples: 4 whole + 1.37 in the cubic FIR
  const Fotf g = Fotf::constant(1.0).with_delay(L);
  ElementFilterOptions o;
  o.omega_b = 0.1;
  const RealizedElement r = fracpp::realize_element(g, dt, o);
  ASSERT_EQ(r.delay_samples, 4);
  ASSERT_EQ(r.delay_taps.size(), 4);
  // Lagrange interpolation of order N is exact on polynomials of degree <= N: sum h_n n^p = d^p.
  for (int p = 0; p <= 3; ++p) {
    double acc = 0.0;
    for (int n = 0; n <= 3; ++n) acc += r.delay_taps(n) * std::pow(n, p);
    EXPECT_NEAR(acc, std::pow(1.37, p), 1e-12) << p;
  }
  for (Eigen::Index k = 0; k < r.omega.size(); ++k) {
    const double w = r.omega(k);
    cd H = 0.0;
    for (Eigen::Index n = 0; n < r.delay_taps.size(); ++n) H += r.delay_taps(n) * std::exp(-kJ * (w * dt * double(n + 4)));
    EXPECT_NEAR(std::abs(H - std::exp(-kJ * w * L)), r.relative_error_with_delay(k), 1e-12);
  }
  // the running filter on a sinusoid: after the FIR has filled, y_n differs from sin(w (t_n - L)) by
  // at most |H - exp(-j w L)|, the reported error at w
  const Eigen::Index k = nearest(r.omega, 20.0);
  const double w = r.omega(k);
  ElementFilter f(r);
  double worst = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const double y = f.update(std::sin(w * n * dt));
    if (n >= 8) worst = std::max(worst, std::abs(y - std::sin(w * (n * dt - L))));
  }
  EXPECT_LE(worst, r.relative_error_with_delay(k) + 1e-12);
  EXPECT_GT(r.relative_error_with_delay(k), 0.0);
  EXPECT_LT(r.max_relative_error_with_delay, 1e-3);  // (w dt)^4 / 24-sized at a tenth of Nyquist
}

TEST(RealizeElement, RefusesBadInput) {
  const Fotf g = vec_fotf({1.0}, {0.0}, {2.0, 1.0}, {1.0, 0.0});
  ElementFilterOptions o;
  EXPECT_THROW(fracpp::realize_element(g, 0.0, o), std::invalid_argument);
  o.omega_b = 10.0;
  o.omega_h = 1.0;
  EXPECT_THROW(fracpp::realize_element(g, 0.01, o), std::invalid_argument);
  o.omega_b = 1e-3;
  o.omega_h = 400.0;  // above pi/dt = 314
  EXPECT_THROW(fracpp::realize_element(g, 0.01, o), std::invalid_argument);
  o.omega_h = 0.0;
  o.delay_order = 0;
  EXPECT_THROW(fracpp::realize_element(g, 0.01, o), std::invalid_argument);
  try {
    fracpp::realize_element(vec_fotf({1.0, 1.0}, {0.5, 0.0}, {1.0}, {0.0}), 0.01);
    FAIL() << "improper element accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("improper"), std::string::npos) << e.what();
  }
  EXPECT_THROW(vec_fotf({1.0}, {0.0}, {1.0}, {0.0}, -1.0), std::invalid_argument);  // delay >= 0
}

TEST(ElementFilter, ZeroElementIsExact) {
  const RealizedElement r = fracpp::realize_element(Fotf::constant(0.0), 0.1);
  EXPECT_EQ(r.max_relative_error_with_delay, 0.0);
  ElementFilter f(r);
  EXPECT_TRUE(f.is_zero());
  EXPECT_EQ(f.update(3.0), 0.0);
}

// Section 5.4.1, example 1 and example 2 (the half-order Wood-Berry with swapped delays).
const Fopdt kEx1[2][2] = {{{1.2, 2.0, 0.5, 0.0}, {0.6, 3.0, 0.7, 0.0}}, {{0.5, 1.0, 0.8, 0.0}, {1.5, 3.0, 0.6, 0.0}}};
const Fopdt kEx2[2][2] = {{{12.8, 16.7, 0.5, 3.0}, {-18.9, 21.0, 0.5, 1.0}},
                          {{6.6, 10.9, 0.5, 1.0}, {-19.4, 14.4, 0.5, 7.0}}};

double v(double L) { return L > 0.0 ? L : 0.0; }  // eq. 4.21

// Simplified decoupler, eq. 4.14 on the delay-free parts with the artificial delays of eq. 4.20.
std::vector<Fotf> simplified(const Fopdt (&P)[2][2]) {
  const Fotf p11 = P[0][0].fotf().without_delay(), p12 = P[0][1].fotf().without_delay();
  const Fotf p21 = P[1][0].fotf().without_delay(), p22 = P[1][1].fotf().without_delay();
  const double L11 = P[0][0].L, L12 = P[0][1].L, L21 = P[1][0].L, L22 = P[1][1].L;
  return {Fotf::constant(1.0).with_delay(v(L22 - L21)), (-(p12 / p11)).with_delay(v(L12 - L11)),
          (-(p21 / p22)).with_delay(v(L21 - L22)), Fotf::constant(1.0).with_delay(v(L11 - L12))};
}

// The check: the realized decoupler in series with the plant (exact ZOH simulation through
// the Mittag-Leffler step responses) leaves off-diagonal outputs no larger than the reported band
// errors allow. At a reference r_c = sin(w t), the fundamental of the sampled off-diagonal output
// y_o is Z(w) sum_j P_oj(jw) (H_jc - D_jc) + the aliases of the held input, sum_{k != 0} Z(w_k)
// sum_j P_oj(j w_k) H_jc, w_k = w + 2 pi k / dt, Z the ZOH factor; since P D is diagonal,
// |y_o| <= sum_j |P_oj| |D_jc| e_jc(w) + sum_{k != 0} |Z(w_k)| sum_j |P_oj(j w_k)| |D_jc| (1 + e_jc).
void check_decoupled(const Fopdt (&P)[2][2], double dt, std::vector<double> targets, double t_end) {
  DecouplerFilterOptions o;
  const DecouplerFilter block = DecouplerFilter::series(simplified(P), dt, o);
  const auto N = static_cast<std::size_t>(t_end / dt);
  auto dmag = [&](int j, int c, double w) {  // |D_jc(jw)| from the closed forms of P
    return j == c ? 1.0 : std::abs(P[j][c].at(w)) / std::abs(P[j][j].at(w));
  };
  for (double target : targets) {
    const Eigen::Index k = nearest(block.omega(), target);
    const double w = block.omega()(k);
    for (int c = 0; c < 2; ++c) {
      const int o_ = 1 - c;
      DecouplerFilter d = block;
      d.reset();
      std::vector<std::vector<double>> u(2, std::vector<double>(N));
      for (std::size_t n = 0; n < N; ++n) {
        double r[2] = {0.0, 0.0}, un[2];
        r[c] = std::sin(w * static_cast<double>(n) * dt);
        d.update(r, un);
        u[0][n] = un[0];
        u[1][n] = un[1];
      }
      const auto y = simulate_zoh(P, u, dt);
      const auto from = N - static_cast<std::size_t>(std::ceil(2.0 * 2.0 * kPi / w / dt));
      const double measured = std::abs(phasor(y[static_cast<std::size_t>(o_)], w, dt, from));
      double bound = 0.0;
      for (int j = 0; j < 2; ++j) {
        const double e = block.direct_element(j, c).relative_error_with_delay(k);
        bound += std::abs(P[o_][j].at(w)) * dmag(j, c, w) * e;
        for (int a = -2000; a <= 2000; ++a) {
          if (a == 0) continue;
          const double wk = w + 2.0 * kPi * a / dt;
          const double zoh = std::abs(std::sin(wk * dt / 2.0) / (wk * dt / 2.0));
          bound += zoh * std::abs(P[o_][j].at(std::abs(wk))) * dmag(j, c, w) * (1.0 + e);
        }
      }
      std::printf("  w = %.3g rad/s, r%d -> y%d: off-diagonal %.3g, bound %.3g, P%d%d alone %.3g\n", w, c + 1,
                  o_ + 1, measured, bound, o_ + 1, c + 1, std::abs(P[o_][c].at(w)));
      EXPECT_LE(measured, bound) << "w = " << w << ", reference " << c;
      // and the decoupling is worth the name: the bound is far below the interaction it removes
      EXPECT_LT(bound, 0.1 * std::abs(P[o_][c].at(w))) << "w = " << w;
    }
  }
}

TEST(DecouplerFilter, Example1SeriesDecouplesPlantWithinReportedBandError) {
  check_decoupled(kEx1, 0.05, {0.2, 1.0, 4.0}, 250.0);
}

TEST(DecouplerFilter, Example2WithArtificialDelaysDecouplesWithinReportedBandError) {
  // dt = 0.07 puts the artificial delays 6 s and 2 s between samples (85.71 and 28.57 samples)
  check_decoupled(kEx2, 0.07, {0.2, 1.0, 3.0}, 280.0);
}

std::vector<Fotf> ex1_feedback() {
  const std::vector<Fotf> D = simplified(kEx1);
  return {Fotf::constant(0.0), D[1], D[2], Fotf::constant(0.0)};
}

TEST(DecouplerFilter, InvertedMatchesSeriesEquivalentWithinReportedError) {
  const double dt = 0.05;
  const DecouplerFilter inv = DecouplerFilter::inverted(ex1_feedback(), dt);
  EXPECT_LT(inv.max_relative_error(), 0.05);
  DecouplerFilterOptions wide;
  wide.lower = Eigen::Vector2d(-100.0, -100.0);
  wide.upper = Eigen::Vector2d(100.0, 100.0);
  DecouplerFilter inv_wide = DecouplerFilter::inverted(ex1_feedback(), dt, wide);
  const auto& m = kEx1;
  for (double target : {0.3, 2.0}) {
    const Eigen::Index k = nearest(inv.omega(), target);
    const double w = inv.omega()(k);
    // the series equivalent (I - F)^-1 of figure 4.4, from the closed forms of P
    const cd d12 = -m[0][1].at(w) / m[0][0].at(w), d21 = -m[1][0].at(w) / m[1][1].at(w);
    Eigen::Matrix2cd deq;
    deq << 1.0, d12, d21, 1.0;
    deq /= (1.0 - d12 * d21);
    const double tol = inv.relative_error()(k) * Eigen::JacobiSVD<Eigen::Matrix2cd>(deq).singularValues()(0);
    DecouplerFilter a = inv;
    a.reset();
    inv_wide.reset();
    const auto N = static_cast<std::size_t>(250.0 / dt);
    std::vector<std::vector<double>> u(2, std::vector<double>(N));
    for (std::size_t n = 0; n < N; ++n) {
      const double r[2] = {std::sin(w * static_cast<double>(n) * dt), 0.0};
      double un[2], uw[2];
      a.update(r, un);
      inv_wide.update(r, uw);
      EXPECT_NEAR(uw[0], un[0], 1e-9 * (1.0 + std::abs(un[0])));  // limits that are not hit change nothing
      EXPECT_NEAR(uw[1], un[1], 1e-9 * (1.0 + std::abs(un[1])));
      u[0][n] = un[0];
      u[1][n] = un[1];
    }
    const auto from = N - static_cast<std::size_t>(std::ceil(2.0 * 2.0 * kPi / w / dt));
    for (int i = 0; i < 2; ++i) {
      // sin(w t) = Re(-j e^{j w t}): the output phasor is -j H(e^{j w dt})
      const cd measured = kJ * phasor(u[static_cast<std::size_t>(i)], w, dt, from);
      EXPECT_LE(std::abs(measured - deq(i, 0)), tol) << "w = " << w << ", u" << i << ": " << measured;
    }
    EXPECT_EQ(inv_wide.status().saturated_samples, 0);
  }
}

TEST(DecouplerFilter, InvertedWithSaturationKeepsLimitsAndSolvesTheLoop) {
  const double dt = 0.05;
  DecouplerFilterOptions o;
  o.lower = Eigen::Vector2d(-0.5, -0.3);
  o.upper = Eigen::Vector2d(0.5, 0.3);
  DecouplerFilter d = DecouplerFilter::inverted(ex1_feedback(), dt, o);
  // replay the feedback elements on the limited inputs: u_i = sat(r_i + sum_j F_ij u_j) must hold
  ElementFilter f12(d.feedback_element(0, 1)), f21(d.feedback_element(1, 0));
  ASSERT_NE(f12.feedthrough(), 0.0);  // the loop is algebraic: the case the exact solve is for
  const int N = 3000;
  for (int n = 0; n < N; ++n) {
    // u1 limited, then nothing limited, then u2 limited
    const double r[2] = {n < 1000 ? 1.0 : 0.2, n < 1000 ? 0.2 : (n < 2000 ? 0.1 : -0.8)};
    double u[2];
    d.update(r, u);
    EXPECT_GE(u[0], -0.5);
    EXPECT_LE(u[0], 0.5);
    EXPECT_GE(u[1], -0.3);
    EXPECT_LE(u[1], 0.3);
    const double w1 = f12.update(u[1]), w2 = f21.update(u[0]);
    EXPECT_NEAR(u[0], std::clamp(r[0] + w1, -0.5, 0.5), 1e-12) << n;
    EXPECT_NEAR(u[1], std::clamp(r[1] + w2, -0.3, 0.3), 1e-12) << n;
  }
  const auto s = d.status();
  EXPECT_TRUE(s.success) << s.message;
  EXPECT_EQ(s.samples, N);
  EXPECT_GT(s.saturated_samples, 0);
  EXPECT_LT(s.saturated_samples, N);
}

TEST(DecouplerFilter, UpdateDoesNotAllocate) {
  DecouplerFilterOptions o;
  o.lower = Eigen::Vector2d(-0.5, -0.3);
  o.upper = Eigen::Vector2d(0.5, 0.3);
  DecouplerFilter inv = DecouplerFilter::inverted(ex1_feedback(), 0.05, o);
  DecouplerFilter ser = DecouplerFilter::series(simplified(kEx2), 0.07);
  ElementFilter e(ser.direct_element(0, 1));
  double r[2] = {1.0, -0.5}, u[2];
  const long long before = fracpp_test::allocations();
  for (int n = 0; n < 5000; ++n) {
    r[1] = n % 700 < 350 ? -0.8 : 0.4;
    inv.update(r, u);
    ser.update(r, u);
    e.update(r[1]);
    (void)e.free_response();
  }
  EXPECT_EQ(fracpp_test::allocations(), before);
  EXPECT_GT(inv.status().saturated_samples, 0);
}

TEST(DecouplerFilter, RefusesBadStructure) {
  const std::vector<Fotf> D = simplified(kEx1);
  EXPECT_THROW(DecouplerFilter::series({D[0], D[1], D[2]}, 0.05), std::invalid_argument);
  EXPECT_THROW(DecouplerFilter::inverted(D, 0.05), std::invalid_argument);  // non-zero diagonal
  DecouplerFilterOptions o;
  o.lower = Eigen::Vector2d(1.0, 0.0);
  o.upper = Eigen::Vector2d(0.0, 1.0);
  EXPECT_THROW(DecouplerFilter::series(D, 0.05, o), std::invalid_argument);
  std::vector<Fotf> bad = D;
  bad[1] = vec_fotf({1.0, 1.0}, {0.5, 0.0}, {1.0}, {0.0});
  try {
    DecouplerFilter::series(bad, 0.05);
    FAIL() << "improper element accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("D[0,1]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("improper"), std::string::npos) << e.what();
  }
}

}  // namespace

namespace {

TEST(DecouplerFilter, RunEigenUpdateAndResetAgree) {
  DecouplerFilter d = DecouplerFilter::series(simplified(kEx2), 0.07);
  const int N = 400;
  std::vector<double> r(2 * N), u(2 * N);
  for (int k = 0; k < 2 * N; ++k) r[static_cast<std::size_t>(k)] = std::sin(0.37 * k) + (k % 2 ? 0.5 : -0.2);
  d.run(r.data(), u.data(), N);
  EXPECT_EQ(d.status().samples, N);
  d.reset();
  EXPECT_EQ(d.status().samples, 0);
  Eigen::Vector2d rk, uk;
  for (int k = 0; k < N; ++k) {
    rk << r[2 * static_cast<std::size_t>(k)], r[2 * static_cast<std::size_t>(k) + 1];
    d.update(rk, uk);
    EXPECT_EQ(uk(0), u[2 * static_cast<std::size_t>(k)]);
    EXPECT_EQ(uk(1), u[2 * static_cast<std::size_t>(k) + 1]);
  }
  Eigen::Vector3d wrong;
  EXPECT_THROW(d.update(wrong, uk), std::invalid_argument);
  const double bad[2] = {std::nan(""), 0.0};
  double out[2];
  EXPECT_THROW(d.update(bad, out), std::invalid_argument);
}

}  // namespace
