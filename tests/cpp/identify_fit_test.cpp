// Time-domain identification and nonlinear processes: every reference here is independent of the
// code under test (series and exponential closed forms computed in the test, erfc closed forms,
// algebraic identities, published constants).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>

#include "fracpp/identify/fit.hpp"
#include "fracpp/identify/nonlinear.hpp"
#include "fracpp/identify/pso.hpp"
#include "fracpp/lti/laplace.hpp"

namespace {

using namespace fracpp::identify;
using Eigen::VectorXd;

// E_alpha(z) by its power series in long double (|z| <= ~4 here, so the series is accurate).
double ml_series(double z, double alpha) {
  long double sum = 0.0L, zk = 1.0L;
  for (int k = 0; k < 400; ++k) {
    const long double term = zk / std::tgamma(static_cast<long double>(alpha * k + 1.0));
    sum += term;
    if (k > 10 && std::fabs(term) < 1e-22L) break;
    zk *= z;
  }
  return static_cast<double>(sum);
}

// FOPDT step response K (1 - E_alpha(-(t-L)^alpha / T)) from the series.
double fopdt_reference(double t, double K, double T, double alpha, double L) {
  if (t <= L) return 0.0;
  return K * (1.0 - ml_series(-std::pow(t - L, alpha) / T, alpha));
}

VectorXd grid(Eigen::Index n, double dt) { return VectorXd::LinSpaced(n, 0.0, dt * static_cast<double>(n - 1)); }

TEST(FitStructures, FopdtStepResponseMatchesSeries) {
  const VectorXd p = (VectorXd(4) << 0.1584, 15.79, 0.8, 0.86).finished();
  const VectorXd t = grid(2000, 0.05);
  const VectorXd tab = model_response(ModelStructure::fopdt, p, 0.05, t.size());
  const VectorXd direct = model_step_response(ModelStructure::fopdt, p, t);
  for (Eigen::Index i = 0; i < t.size(); i += 7) {
    const double ref = fopdt_reference(t[i], 0.1584, 15.79, 0.8, 0.86);
    EXPECT_NEAR(direct[i], ref, 1e-12) << "t = " << t[i];
    EXPECT_NEAR(tab[i], ref, 1e-8 * 0.1584) << "t = " << t[i];
  }
}

TEST(FitStructures, FopdtOscillatoryOrderMatchesSeries) {
  // alpha = 1.6: the tabulated path switches to uniform spacing to resolve the oscillation.
  const VectorXd p = (VectorXd(4) << 2.0, 1.5, 1.6, 0.3).finished();
  const VectorXd t = grid(3000, 0.002);
  const VectorXd tab = model_response(ModelStructure::fopdt, p, 0.002, t.size());
  for (Eigen::Index i = 0; i < t.size(); i += 11) {
    EXPECT_NEAR(tab[i], fopdt_reference(t[i], 2.0, 1.5, 1.6, 0.3), 2e-7) << "t = " << t[i];
  }
}

TEST(FitStructures, FopdtHeldInputMatchesExactDiscretisation) {
  // alpha = 1: for a zero-order-hold input the exact sampled response obeys
  // y_{n+1} = e^{-dt/T} y_n + K (1 - e^{-dt/T}) u_{n-d}, with the delay L = d dt.
  const double K = 1.7, T = 3.0, dt = 0.1;
  const int d = 5;
  const VectorXd p = (VectorXd(4) << K, T, 1.0, d * dt).finished();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  VectorXd u(600);
  for (Eigen::Index i = 0; i < u.size(); ++i) u[i] = (i / 25) % 2 ? U(rng) : 0.5;
  const VectorXd y = model_response(ModelStructure::fopdt, p, dt, u.size(), u);
  const double a = std::exp(-dt / T);
  double yr = 0.0;
  for (Eigen::Index n = 0; n + 1 < u.size(); ++n) {
    const double un = n - d >= 0 ? u[n - d] : 0.0;
    yr = a * yr + K * (1.0 - a) * un;
    ASSERT_NEAR(y[n + 1], yr, 1e-9) << "n = " << n + 1;
  }
}

// Integer-order inverse response K (1 - b s) / (a2 s^2 + a1 s + 1): S = K [1 + sum_i r_i e^{p_i t}],
// r_i = (1 - b p_i) / (p_i a2 (p_i - p_j)).
double inverse_reference(double t, double K, double b, double a2, double a1) {
  using cd = std::complex<double>;
  const cd sq = std::sqrt(cd(a1 * a1 - 4 * a2, 0.0));
  const cd p1 = (-a1 + sq) / (2 * a2), p2 = (-a1 - sq) / (2 * a2);
  const cd r1 = (1.0 - b * p1) / (p1 * a2 * (p1 - p2)), r2 = (1.0 - b * p2) / (p2 * a2 * (p2 - p1));
  return K * (1.0 + (r1 * std::exp(p1 * t) + r2 * std::exp(p2 * t)).real());
}

TEST(FitStructures, InverseResponseIntegerOrderMatchesExponentials) {
  for (double a1 : {3.0, 0.5}) {  // real and complex poles
    const VectorXd p = (VectorXd(6) << 1.3, 0.8, 1.0, 2.0, a1, 1.0).finished();
    const VectorXd t = grid(800, 0.05);
    const VectorXd direct = model_step_response(ModelStructure::inverse_response, p, t);
    const VectorXd tab = model_response(ModelStructure::inverse_response, p, 0.05, t.size());
    for (Eigen::Index i = 0; i < t.size(); i += 5) {
      const double ref = inverse_reference(t[i], 1.3, 0.8, 2.0, a1);
      EXPECT_NEAR(direct[i], ref, 1e-10) << "a1 = " << a1 << ", t = " << t[i];
      EXPECT_NEAR(tab[i], ref, 3e-7) << "a1 = " << a1 << ", t = " << t[i];
    }
  }
}

TEST(FitStructures, InverseResponseRepeatedRootMatchesExponentials) {
  // a1^2 = 4 a2: double pole at -1 (alpha = 1): S = K [1 - e^{-t} - (1 + b) t e^{-t}].
  const VectorXd p = (VectorXd(6) << 2.0, 0.5, 1.0, 1.0, 2.0, 1.0).finished();
  const VectorXd t = grid(200, 0.05);
  const VectorXd s = model_step_response(ModelStructure::inverse_response, p, t);
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    const double ref = 2.0 * (1.0 - std::exp(-t[i]) - 1.5 * t[i] * std::exp(-t[i]));
    EXPECT_NEAR(s[i], ref, 1e-9) << t[i];
  }
}

TEST(FitStructures, TwoOrderAgreesWithInverseResponseOnCommensurateOrders) {
  // two_order (inverse Laplace route) with alpha2 = 2 alpha1 and no delay equals
  // inverse_response (Mittag-Leffler route) with b = 0.
  const VectorXd pt = (VectorXd(6) << 1.2, 3.0, 1.4, 2.5, 0.7, 0.0).finished();
  const VectorXd pi = (VectorXd(6) << 1.2, 0.0, 0.3, 3.0, 2.5, 0.7).finished();
  const VectorXd t = grid(500, 0.04);
  const VectorXd a = model_response(ModelStructure::two_order, pt, 0.04, t.size());
  const VectorXd c = model_step_response(ModelStructure::two_order, pt, t);
  const VectorXd b = model_step_response(ModelStructure::inverse_response, pi, t);
  for (Eigen::Index i = 0; i < t.size(); i += 3) {
    EXPECT_NEAR(c[i], b[i], 1e-9) << t[i];  // inverse Laplace
    EXPECT_NEAR(a[i], b[i], 2e-6) << t[i];  // multi-term solver on dt / 8
  }
}

TEST(FitCriteria, ValuesAndAic) {
  const VectorXd r = (VectorXd(4) << 1.0, -2.0, 0.5, 0.0).finished();
  EXPECT_DOUBLE_EQ(criterion_value(Criterion::ise, r, 0.5), 0.5 * 5.25);
  EXPECT_DOUBLE_EQ(criterion_value(Criterion::iae, r, 0.5), 0.5 * 3.5);
  EXPECT_DOUBLE_EQ(criterion_value(Criterion::itae, r, 0.5), 0.5 * (0.5 * 2.0 + 1.0 * 0.5));
  // Gaussian likelihood at sigma^2 = SSE/n: -2 ln L = n ln(2 pi SSE/n) + n.
  const double sse = 3.0;
  const int n = 30, k = 4;
  EXPECT_NEAR(aic(sse, n, k), 2 * k + n * std::log(2 * M_PI * sse / n) + n, 1e-12);
  EXPECT_THROW(aic(0.0, n, k), std::invalid_argument);
  EXPECT_THROW(aic(1.0, 0, k), std::invalid_argument);
}

// Data of section 5.3.2: 0.1584 e^{-0.86 s} / (15.79 s^0.8 + 1), 2000 samples over 100 s,
// Gaussian noise of 1 % of the step amplitude.
struct PeltierData {
  VectorXd t, y;
  explicit PeltierData(unsigned seed = 42) {
    t = grid(2000, 0.05);
    y.resize(t.size());
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.01 * 0.1584);
    for (Eigen::Index i = 0; i < t.size(); ++i) y[i] = fopdt_reference(t[i], 0.1584, 15.79, 0.8, 0.86) + noise(rng);
  }
};

// alpha within 0.02 and K, T within 2 %. The delay's scatter over noise realisations at this
// noise level is about 3 % (1 sigma; bench/bench_identify_fit.py), so a single realisation is
// held to 10 % and the 2 % target is checked on the mean of several (PeltierDelayIsUnbiased).
void expect_peltier(const FitResult& r, double delay_tol = 0.10) {
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(r.params[2], 0.8, 0.02);
  EXPECT_NEAR(r.params[0] / 0.1584, 1.0, 0.02);
  EXPECT_NEAR(r.params[1] / 15.79, 1.0, 0.02);
  EXPECT_NEAR(r.params[3] / 0.86, 1.0, delay_tol);
}

TEST(FitModel, OrderScanRecoversPeltierModel) {
  const PeltierData d;
  FitOptions o;
  o.method = "scan";
  const FitResult r = fit_model(ModelStructure::fopdt, d.t, d.y, VectorXd(), o);
  expect_peltier(r);
  // The scan curve has its minimum near the true order.
  Eigen::Index imin;
  r.scan_costs.minCoeff(&imin);
  EXPECT_NEAR(r.scan_orders(imin, 0), 0.8, 0.051);
  EXPECT_EQ(r.scan_costs.size(), 37);
}

TEST(FitModel, PeltierDelayIsUnbiased) {
  double sum = 0.0;
  const int runs = 8;
  for (int seed = 1; seed <= runs; ++seed) {
    const PeltierData d(static_cast<unsigned>(seed));
    FitOptions o;
    o.method = "joint";
    const FitResult r = fit_model(ModelStructure::fopdt, d.t, d.y, VectorXd(), o);
    SCOPED_TRACE(seed);
    expect_peltier(r);
    sum += r.params[3];
  }
  EXPECT_NEAR(sum / runs / 0.86, 1.0, 0.02);
}

TEST(FitModel, JointFitsRecoverPeltierModel) {
  const PeltierData d;
  for (const char* name : {"LN_BOBYQA", "LN_NELDERMEAD", "GN_DIRECT_L", "pso"}) {
    FitOptions o;
    o.method = "joint";
    o.optimizer = name;
    o.max_evaluations = std::string(name) == "pso" || std::string(name) == "GN_DIRECT_L" ? 1500 : 0;
    const FitResult r = fit_model(ModelStructure::fopdt, d.t, d.y, VectorXd(), o);
    SCOPED_TRACE(name);
    expect_peltier(r);
  }
}

TEST(FitModel, IaeAndItaeRecoverPeltierModel) {
  const PeltierData d;
  for (Criterion c : {Criterion::iae, Criterion::itae}) {
    FitOptions o;
    o.method = "joint";
    o.criterion = c;
    const FitResult r = fit_model(ModelStructure::fopdt, d.t, d.y, VectorXd(), o);
    SCOPED_TRACE(criterion_name(c));
    expect_peltier(r);
  }
}

TEST(FitModel, ArbitraryInputFit) {
  // alpha = 1 plant under a held multi-level input; data from the exact discretisation.
  const double K = -2.0, T = 4.0, dt = 0.1;
  const int d = 7;
  VectorXd u(1500);
  for (Eigen::Index i = 0; i < u.size(); ++i) u[i] = std::sin(0.013 * i) + ((i / 90) % 2 ? 0.6 : -0.4);
  VectorXd y = VectorXd::Zero(u.size());
  const double a = std::exp(-dt / T);
  for (Eigen::Index n = 0; n + 1 < u.size(); ++n) y[n + 1] = a * y[n] + K * (1 - a) * (n - d >= 0 ? u[n - d] : 0.0);
  FitOptions o;
  o.method = "joint";
  const FitResult r = fit_model(ModelStructure::fopdt, grid(u.size(), dt), y, u, o);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(r.params[0], K, 1e-4);
  EXPECT_NEAR(r.params[1], T, 1e-3);
  EXPECT_NEAR(r.params[2], 1.0, 1e-4);
  EXPECT_NEAR(r.params[3], d * dt, 1e-4);
}

TEST(FitModel, InverseResponseRecovered) {
  // Integer-order inverse response (exponential closed form), 0.2 % noise.
  const VectorXd t = grid(300, 0.1);
  VectorXd y(t.size());
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.002);
  for (Eigen::Index i = 0; i < t.size(); ++i) y[i] = inverse_reference(t[i], 1.0, 1.5, 2.0, 3.0) + noise(rng);
  FitOptions o;
  o.method = "joint";
  const FitResult r = fit_model(ModelStructure::inverse_response, t, y, VectorXd(), o);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(r.params[0], 1.0, 0.02);
  EXPECT_NEAR(r.params[1], 1.5, 0.1);
  EXPECT_NEAR(r.params[5], 1.0, 0.05);
  // The undershoot (the non-minimum-phase signature) is reproduced.
  EXPECT_LT(r.fitted.minCoeff(), -0.2);
}

TEST(FitModel, AicPrefersTheTrueStructure) {
  // FOPDT data: the inverse-response structure (6 parameters, no delay) fits worse.
  const PeltierData full;
  VectorXd td(500), yd(500);
  for (Eigen::Index i = 0; i < 500; ++i) {
    td[i] = full.t[4 * i];
    yd[i] = full.y[4 * i];
  }
  FitOptions o;
  o.method = "joint";
  const FitResult f = fit_model(ModelStructure::fopdt, td, yd, VectorXd(), o);
  const FitResult g = fit_model(ModelStructure::inverse_response, td, yd, VectorXd(), o);
  ASSERT_TRUE(f.success && g.success) << f.message << " / " << g.message;
  EXPECT_LT(f.aic, g.aic);
  // two_order contains the FOPDT in the limit a2 -> 0: no better fit, two more parameters.
  const FitResult h = fit_model(ModelStructure::two_order, td, yd, VectorXd(), o);
  ASSERT_TRUE(h.success) << h.message;
  EXPECT_LT(f.aic, h.aic);
  // Inverse-response data: the FOPDT cannot produce the undershoot.
  const VectorXd t = grid(300, 0.1);
  VectorXd y(t.size());
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 0.002);
  for (Eigen::Index i = 0; i < t.size(); ++i) y[i] = inverse_reference(t[i], 1.0, 1.5, 2.0, 3.0) + noise(rng);
  const FitResult a = fit_model(ModelStructure::inverse_response, t, y, VectorXd(), o);
  const FitResult b = fit_model(ModelStructure::fopdt, t, y, VectorXd(), o);
  ASSERT_TRUE(a.success && b.success);
  EXPECT_LT(a.aic, b.aic - 100.0);
}

TEST(FitModel, NonPhysicalBoundsAreRejectedWithReason) {
  const PeltierData d;
  FitOptions o;
  o.method = "joint";
  o.lower = (VectorXd(4) << -1.0, -10.0, 0.5, 0.0).finished();
  o.upper = (VectorXd(4) << 1.0, -1.0, 1.0, 2.0).finished();
  const FitResult r = fit_model(ModelStructure::fopdt, d.t, d.y, VectorXd(), o);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("T must be > 0"), std::string::npos) << r.message;
  EXPECT_NE(physical_violation(ModelStructure::fopdt, (VectorXd(4) << 1.0, 2.0, 2.5, 0.0).finished()).find("alpha"),
            std::string::npos);
  EXPECT_THROW(model_fotf(ModelStructure::fopdt, (VectorXd(4) << 1.0, -2.0, 0.5, 0.0).finished()), std::domain_error);
}

TEST(FitModel, BadArgumentsThrow) {
  const PeltierData d;
  FitOptions o;
  EXPECT_THROW(fit_model(ModelStructure::fopdt, d.t, d.y.head(10), VectorXd(), o), std::invalid_argument);
  VectorXd tn = d.t;
  tn[5] += 0.01;
  EXPECT_THROW(fit_model(ModelStructure::fopdt, tn, d.y, VectorXd(), o), std::invalid_argument);
  VectorXd yn = d.y;
  yn[3] = std::nan("");
  EXPECT_THROW(fit_model(ModelStructure::fopdt, d.t, yn, VectorXd(), o), std::invalid_argument);
  o.optimizer = "NOT_AN_ALGORITHM";
  EXPECT_THROW(fit_model(ModelStructure::fopdt, d.t, d.y, VectorXd(), o), std::invalid_argument);
  o.optimizer = "LD_MMA";
  EXPECT_THROW(fit_model(ModelStructure::fopdt, d.t, d.y, VectorXd(), o), std::invalid_argument);
  o.optimizer = "LN_BOBYQA";
  o.method = "other";
  EXPECT_THROW(fit_model(ModelStructure::fopdt, d.t, d.y, VectorXd(), o), std::invalid_argument);
  o.method = "scan";
  o.order_grid = Eigen::MatrixXd::Constant(3, 2, 0.5);
  EXPECT_THROW(fit_model(ModelStructure::fopdt, d.t, d.y, VectorXd(), o), std::invalid_argument);
  EXPECT_THROW(parse_structure("foo"), std::invalid_argument);
  EXPECT_THROW(parse_criterion("mse"), std::invalid_argument);
}

TEST(LevyPso, MantegnaSigmaPublishedValue) {
  // sigma_u(1.5) = 0.6966 (Yang & Deb 2009, cuckoo search; Mantegna 1994).
  EXPECT_NEAR(mantegna_sigma(1.5), 0.6966, 1e-4);
  EXPECT_THROW(mantegna_sigma(2.0), std::domain_error);
}

TEST(LevyPso, FindsGlobalMinimumOfRastrigin) {
  // Rastrigin in 3-D: global minimum 0 at the origin among many local minima.
  auto f = [](const VectorXd& x) {
    double s = 10.0 * x.size();
    for (Eigen::Index i = 0; i < x.size(); ++i) s += x[i] * x[i] - 10.0 * std::cos(2 * M_PI * x[i]);
    return s;
  };
  PsoOptions o;
  o.particles = 40;
  o.iterations = 400;
  const PsoResult r = levy_pso(f, VectorXd::Constant(3, -5.12), VectorXd::Constant(3, 5.12), VectorXd(), o);
  ASSERT_TRUE(r.success);
  EXPECT_LT(r.cost, 1e-6);
  EXPECT_LT(r.x.cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_THROW(levy_pso(f, VectorXd::Constant(2, 1.0), VectorXd::Constant(2, 0.0)), std::invalid_argument);
  o.levy_index = 2.5;
  EXPECT_THROW(levy_pso(f, VectorXd::Constant(2, -1.0), VectorXd::Constant(2, 1.0), VectorXd(), o), std::domain_error);
}

TEST(Nonlinear, QuadraticMapGainsMatchClosedForms) {
  // T(u) = c0 + c1 u + c2 u^2: K_r on [u_i, u_{i+1}] = c1 + c2 (u_i + u_{i+1}),
  // K_a(u) = c1 + c2 (u + u_l), K_p(u) = c1 + c2 (u + u_h).
  const double c0 = -10.0, c1 = 3.6, c2 = -0.016;
  const VectorXd u = VectorXd::LinSpaced(11, 0.0, 100.0);
  const VectorXd y = (c0 + c1 * u.array() + c2 * u.array().square()).matrix();
  const NonlinearGains g(u, y);
  const double ul = 0.0, uh = 100.0;
  for (Eigen::Index i = 0; i + 1 < u.size(); ++i) EXPECT_NEAR(g.relative()[i], c1 + c2 * (u[i] + u[i + 1]), 1e-12);
  for (Eigen::Index i = 1; i < u.size(); ++i) EXPECT_NEAR(g.absolute()[i], c1 + c2 * (u[i] + ul), 1e-12);
  for (Eigen::Index i = 0; i + 1 < u.size(); ++i) EXPECT_NEAR(g.potential()[i], c1 + c2 * (u[i] + uh), 1e-12);
  // Eq. 3.83.
  EXPECT_DOUBLE_EQ(g.absolute()[0], g.relative()[0]);
  EXPECT_DOUBLE_EQ(g.potential()[10], g.relative()[10]);
  EXPECT_NEAR(g.absolute()[10], g.potential()[0], 1e-14);
  // Look-ups interpolate between the table entries.
  EXPECT_NEAR(g.absolute_at_input(15.0), 0.5 * (g.absolute()[1] + g.absolute()[2]), 1e-12);
  EXPECT_NEAR(g.relative_at_output(y[3]), g.relative()[3], 1e-12);
  EXPECT_NEAR(g.static_output(35.0), 0.5 * (y[3] + y[4]), 1e-12);
  // The limit relations of eq. 3.83 with the derivative: K_a(u_l+) -> T'(u_l) as the step shrinks.
  const VectorXd uf = VectorXd::LinSpaced(1001, 0.0, 100.0);
  const NonlinearGains gf(uf, (c0 + c1 * uf.array() + c2 * uf.array().square()).matrix());
  EXPECT_NEAR(gf.absolute()[1], c1 + 2 * c2 * ul, 0.01);
  EXPECT_NEAR(gf.relative()[999], c1 + 2 * c2 * uh, 0.01);
  EXPECT_THROW(NonlinearGains((VectorXd(2) << 1.0, 1.0).finished(), VectorXd::Zero(2)), std::invalid_argument);
}

TEST(Nonlinear, PrbsIsMaximalLength) {
  for (int n = 2; n <= 16; ++n) {
    const Eigen::Index N = (Eigen::Index(1) << n) - 1;
    const VectorXd s = prbs(n, 2);
    ASSERT_EQ(s.size(), 2 * N);
    // Periodic with period N and no shorter period dividing N.
    for (Eigen::Index i = 0; i < N; ++i) ASSERT_EQ(s[i], s[i + N]);
    EXPECT_EQ((s.head(N).array() > 0).count(), N / 2 + 1) << n;
    // Circular autocorrelation: N at lag 0, -1 elsewhere (all lags for n <= 10, a sample above).
    const Eigen::Index step = n <= 10 ? 1 : N / 97;
    for (Eigen::Index lag = 1; lag < N; lag += step) {
      double acc = 0.0;
      for (Eigen::Index i = 0; i < N; ++i) acc += s[i] * s[(i + lag) % N];
      ASSERT_EQ(acc, -1.0) << "n = " << n << ", lag = " << lag;
    }
  }
  EXPECT_EQ(prbs(20).size(), (1 << 20) - 1);
  EXPECT_EQ(prbs(4, 1, 3).size(), 45);
  EXPECT_THROW(prbs(1), std::invalid_argument);
  EXPECT_THROW(prbs(25), std::invalid_argument);
}

TEST(Nonlinear, InputTypesOfFigure313) {
  const VectorXd st = stair_input(0.0, 30.0, 3, 2);
  EXPECT_EQ(st, (VectorXd(8) << 0, 0, 10, 10, 20, 20, 30, 30).finished());
  EXPECT_EQ(gain_input("absolute", 0.0, 30.0, 3, 1), (VectorXd(7) << 0, 10, 0, 20, 0, 30, 0).finished());
  EXPECT_EQ(gain_input("potential", 0.0, 30.0, 3, 1), (VectorXd(6) << 0, 30, 10, 30, 20, 30).finished());
  EXPECT_THROW(gain_input("other", 0.0, 1.0, 2, 1), std::invalid_argument);
  EXPECT_THROW(stair_input(1.0, 1.0, 2, 1), std::invalid_argument);
  EXPECT_THROW(stair_input(0.0, 1.0, 0, 1), std::invalid_argument);
}

TEST(Nonlinear, StairLevels) {
  const VectorXd u = (VectorXd(9) << 1, 1, 1, 2, 2, 2, 2, 5, 5).finished();
  const VectorXd y = (VectorXd(9) << 0, 1, 1, 3, 4, 4, 4, 6, 8).finished();
  const StairLevels s = stair_levels(u, y, 0.5);
  ASSERT_EQ(s.u.size(), 3);
  EXPECT_EQ(s.u, (VectorXd(3) << 1, 2, 5).finished());
  EXPECT_DOUBLE_EQ(s.y[0], 1.0);  // last ceil(1.5) = 2 of 3 samples
  EXPECT_DOUBLE_EQ(s.y[1], 4.0);  // last 2 of 4
  EXPECT_DOUBLE_EQ(s.y[2], 8.0);  // last 1 of 2
  EXPECT_DOUBLE_EQ(s.drift[1], 0.0);
  EXPECT_EQ(s.start, (Eigen::VectorXi(3) << 0, 3, 7).finished());
  // A ramp of slope 1 over a 4-sample tail drifts by 4.
  const StairLevels r = stair_levels(VectorXd::Ones(4), (VectorXd(4) << 0, 1, 2, 3).finished(), 1.0);
  EXPECT_NEAR(r.drift[0], 4.0, 1e-12);
  EXPECT_THROW(stair_levels(VectorXd::Ones(4), VectorXd::Ones(3), 0.5), std::invalid_argument);
  EXPECT_THROW(stair_levels(VectorXd::Ones(4), VectorXd::Ones(4), 0.0), std::domain_error);
}

TEST(ChuckHeater, StepMatchesErfcClosedForm) {
  // D^0.5 x = (-x + P)/21 from x(0) = 0: x = P (1 - E_{1/2}(-sqrt(t)/21)), and
  // E_{1/2}(-z) = exp(z^2) erfc(z) (Gorenflo et al., Mittag-Leffler Functions, eq. 4.1.3).
  const double dt = 2.0, u = 40.0;
  ChuckHeater h(dt, 0.0);
  EXPECT_DOUBLE_EQ(h.output(), -10.0);
  const double P = (-0.016 * u + 3.6) * u;
  EXPECT_DOUBLE_EQ(h.power(u), P);
  double worst = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    const double y = h.step(u);
    const double z = std::sqrt(k * dt) / 21.0;
    const double ref = P * (1.0 - std::exp(z * z) * std::erfc(z)) - 10.0;
    worst = std::max(worst, std::abs(y - ref));
  }
  // Internal sub-steps of dt / 10 make the held input a short ramp at the jump.
  EXPECT_LT(worst, 0.005 * P);
  // The saturation: power clipped to [0, 200].
  EXPECT_DOUBLE_EQ(h.power(150.0), 180.0);  // (-2.4 + 3.6) * 150 = 180, inside
  EXPECT_DOUBLE_EQ(h.power(-5.0), 0.0);
  ChuckHeater tight(1.0, 0.0, 0.0, 100.0);
  EXPECT_DOUBLE_EQ(tight.power(60.0), 100.0);
  EXPECT_THROW(ChuckHeater(0.0), std::invalid_argument);
  EXPECT_THROW(ChuckHeater(1.0, 0.0, 5.0, 5.0), std::invalid_argument);
}

}  // namespace
