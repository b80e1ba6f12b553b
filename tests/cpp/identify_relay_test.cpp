// Relay-feedback identification against independent references: closed forms of the FO integral
// (t^alpha / Gamma(alpha + 1), 1/(j w)^alpha), the exact frequency response of the known plant at
// the measured frequency, and the known K, T, alpha, L of the dissertation's simulation cases
// (section 5.2, tables 5.1-5.4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <complex>
#include <limits>
#include <stdexcept>
#include <vector>

#include "fracpp/identify/relay.hpp"
#include "fracpp/identify/relay_fopdt.hpp"

namespace {
using fracpp::Fotf;
using fracpp::RelayKind;
using fracpp::RelayParameters;
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

Fotf fopdt_plant(double K, double T, double alpha, double L) {
  return Fotf(Eigen::VectorXd::Constant(1, K), Eigen::VectorXd::Zero(1), (Eigen::VectorXd(2) << T, 1.0).finished(),
              (Eigen::VectorXd(2) << alpha, 0.0).finished(), L);
}

RelayParameters relay(RelayKind kind) {
  RelayParameters p;
  p.kind = kind;
  return p;
}

fracpp::RelayExperimentResult run(const Fotf& plant, const RelayParameters& p, double dt, double noise = 0.0,
                                  int settle = 2, int periods = 4, double t_max = 5000.0) {
  fracpp::FotfPlantSource source(plant, dt, noise, 7);
  fracpp::RelayExperimentOptions o;
  o.t_max = t_max;
  o.reference = 0.0;
  o.cycle.settle_periods = settle;
  o.cycle.min_periods = periods;
  return fracpp::run_relay_experiment(source, p, o);
}

double phase_error_deg(cd measured, cd truth) { return std::abs(std::arg(measured / truth)) * 180.0 / kPi; }

// The six relay variants of table 5.1 (the dissertation does not list its relay settings; these
// are the ones of section 3.3.2 with H = 1).
std::vector<RelayParameters> table51_relays() {
  std::vector<RelayParameters> v;
  v.push_back(relay(RelayKind::ideal));
  auto h = relay(RelayKind::hysteresis);
  h.hysteresis = 0.1;
  v.push_back(h);
  auto d = relay(RelayKind::delay);
  d.delay = 1.0;
  v.push_back(d);
  v.push_back(relay(RelayKind::integrator));
  auto tc = relay(RelayKind::two_channel);
  tc.integral_amplitude = 2.0;
  v.push_back(tc);
  auto fo = relay(RelayKind::fo_integrator);
  fo.alpha = 0.8;
  v.push_back(fo);
  return v;
}
}  // namespace

TEST(RelayBlock, FoIntegratorOfStepIsPowerLaw) {
  // I^alpha 1 = t^alpha / Gamma(alpha + 1) for every alpha in (0, 2).
  for (double alpha : {0.1, 0.5, 1.0, 1.3, 1.7, 1.9}) {
    auto p = relay(RelayKind::fo_integrator);
    p.alpha = alpha;
    const double dt = 0.01;
    fracpp::Relay block(p, dt);
    double worst = 0.0;
    for (int k = 0; k <= 5000; ++k) {
      block.update(1.0, k * dt);
      const double t = k * dt;
      const double exact = std::pow(t, alpha) / std::tgamma(alpha + 1.0);
      worst = std::max(worst, std::abs(block.switching_input() - exact) / std::max(1.0, exact));
    }
    EXPECT_LT(worst, 1e-8) << "alpha = " << alpha;
  }
}

TEST(RelayBlock, FoIntegratorMatchesFrequencyResponseInTheLoop) {
  // In a sustained oscillation the relay input e and the integrator output v are periodic: over
  // whole periods V1 / E1 must be 1/(j w)^alpha at the oscillation frequency.
  const Fotf plant = fopdt_plant(12.8, 16.7, 1.0, 1.0);
  for (double alpha : {0.3, 1.1, 1.9}) {
    auto p = relay(RelayKind::fo_integrator);
    p.alpha = alpha;
    const double dt = alpha > 1.5 ? 0.05 : 0.01;
    const auto r = run(plant, p, dt, 0.0, 2, 4, 20000.0);
    ASSERT_TRUE(r.success) << "alpha = " << alpha << ": " << r.message;
    // Re-run the same loop recording e and v (deterministic, noise free).
    fracpp::FotfPlantSource source(plant, dt);
    fracpp::Relay block(p, dt);
    const Eigen::Index n = r.t.size();
    std::vector<double> e(static_cast<std::size_t>(n)), v(static_cast<std::size_t>(n));
    double y = source.step(0.0);
    for (Eigen::Index k = 0; k < n; ++k) {
      e[static_cast<std::size_t>(k)] = -y;
      const double u = block.update(-y);
      v[static_cast<std::size_t>(k)] = block.switching_input();
      y = source.step(u);
    }
    const double w = r.cycle.omega, t0 = r.cycle.t_start, t1 = r.cycle.t_end;
    cd E = 0.0, V = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      const double t = k * dt;
      if (t < t0 || t > t1) continue;
      const cd z = std::polar(1.0, -w * t);
      E += e[static_cast<std::size_t>(k)] * z;
      V += v[static_cast<std::size_t>(k)] * z;
    }
    const cd expected = std::pow(cd(0.0, w), -alpha);
    EXPECT_LT(std::abs(V / E / expected - 1.0), 5e-3) << "alpha = " << alpha;
  }
}

TEST(RelayBlock, InvalidParametersNameThemselves) {
  auto bad = relay(RelayKind::fo_integrator);
  bad.alpha = 2.5;
  try {
    fracpp::Relay block(bad, 0.01);
    FAIL() << "no exception";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("alpha"), std::string::npos);
  }
  auto h = relay(RelayKind::hysteresis);
  EXPECT_THROW(fracpp::Relay(h, 0.01), std::invalid_argument);
  auto b = relay(RelayKind::biased);
  b.bias = 1.5;
  EXPECT_THROW(fracpp::Relay(b, 0.01), std::domain_error);
  EXPECT_THROW(fracpp::Relay(relay(RelayKind::ideal), -1.0), std::invalid_argument);
  auto d = relay(RelayKind::delay);
  EXPECT_THROW(fracpp::Relay(d, 0.01), std::invalid_argument);
}

TEST(DescribingFunction, ClosedForms) {
  // eq. 3.38: 4H/(pi A); eq. 3.49: -j 4H/(pi A); eq. 3.54: 4H/(pi A) j^-alpha.
  const double A = 0.8, w = 1.3;
  EXPECT_NEAR(std::abs(fracpp::describing_function(relay(RelayKind::ideal), A, w) - 4.0 / (kPi * A)), 0.0, 1e-14);
  EXPECT_NEAR(std::abs(fracpp::describing_function(relay(RelayKind::integrator), A, w) - cd(0.0, -4.0 / (kPi * A))),
              0.0, 1e-14);
  auto fo = relay(RelayKind::fo_integrator);
  fo.alpha = 0.6;
  EXPECT_NEAR(std::abs(fracpp::describing_function(fo, A, w) - 4.0 / (kPi * A) * std::pow(cd(0.0, 1.0), -0.6)), 0.0,
              1e-14);
  EXPECT_NEAR(fracpp::describing_function_phase(fo, A, w), -kPi + 0.6 * kPi / 2.0, 1e-12);
  auto h = relay(RelayKind::hysteresis);
  h.hysteresis = 0.4;
  EXPECT_NEAR(fracpp::describing_function_phase(h, A, w), -kPi + std::asin(0.4 / A), 1e-12);
  EXPECT_THROW(fracpp::describing_function(h, 0.3, w), std::domain_error);
}

TEST(RelayExperiment, Table51ExactHarmonicsOnIntegerPlant) {
  // Plant 12.8 e^{-s}/(16.7 s + 1): the measured point equals G(j w) of the true plant, and T, L
  // from it (eqs. 3.43-3.44 with the true K) are within 2 % for every variant (the dissertation's
  // describing-function estimates: 1.5 .. 20 % off).
  const Fotf plant = fopdt_plant(12.8, 16.7, 1.0, 1.0);
  for (const auto& p : table51_relays()) {
    const auto r = run(plant, p, 0.01);
    ASSERT_TRUE(r.success) << fracpp::relay_kind_name(p.kind) << ": " << r.message;
    const cd truth = plant.evaluate(cd(0.0, r.cycle.omega));
    EXPECT_LT(std::abs(std::abs(r.cycle.g) / std::abs(truth) - 1.0), 1e-3) << fracpp::relay_kind_name(p.kind);
    EXPECT_LT(phase_error_deg(r.cycle.g, truth), 0.1) << fracpp::relay_kind_name(p.kind);
    const auto e = fracpp::fopdt_from_points(12.8, {{r.cycle.omega, r.cycle.g}}, 1.0);
    ASSERT_TRUE(e.success) << e.message;
    EXPECT_NEAR(e.T, 16.7, 0.02 * 16.7) << fracpp::relay_kind_name(p.kind);
    EXPECT_NEAR(e.L, 1.0, 0.02) << fracpp::relay_kind_name(p.kind);
  }
}

TEST(RelayExperiment, Table51RefinementWithinHalfPercent) {
  const Fotf plant = fopdt_plant(12.8, 16.7, 1.0, 1.0);
  std::vector<fracpp::LimitCycle> cycles;
  std::vector<fracpp::FrequencyPoint> points;
  auto b = relay(RelayKind::biased);
  b.bias = 0.2;
  // The mean settles with the plant's 16.7 s; a finer sample period keeps the duty cycle's
  // quantisation (one sample per switch) small against the small mean input of the limit cycle.
  const auto rb = run(plant, b, 0.002, 0.0, 30, 6);
  ASSERT_TRUE(rb.success) << rb.message;
  EXPECT_NEAR(rb.shen_gain, 12.8, 0.005 * 12.8);  // Shen's ratio, eq. 3.69
  for (const auto& p : table51_relays()) {
    const auto r = run(plant, p, 0.01);
    ASSERT_TRUE(r.success) << r.message;
    cycles.push_back(r.cycle);
    points.push_back({r.cycle.omega, r.cycle.g});
  }
  const auto e = fracpp::fopdt_from_points(rb.shen_gain, {points[0], points[3]}, 1.0);
  ASSERT_TRUE(e.success) << e.message;
  EXPECT_NEAR(e.T, 16.7, 0.02 * 16.7);
  EXPECT_NEAR(e.L, 1.0, 0.02);
  const auto rf = fracpp::refine_fopdt(e, cycles, std::vector<bool>(cycles.size(), false),
                                       [] { fracpp::FopdtRefineOptions o; o.fixed_alpha = 1.0; o.n_harmonics = 1; o.use_dc = false; return o; }());
  ASSERT_TRUE(rf.success) << rf.message;
  EXPECT_NEAR(rf.K, 12.8, 0.005 * 12.8);
  EXPECT_NEAR(rf.T, 16.7, 0.005 * 16.7);
  EXPECT_NEAR(rf.L, 1.0, 0.005);
}

TEST(RelayExperiment, Table52FoIntegratorSweep) {
  // alpha = 0.1 .. 1.9: sustained oscillation, measured point within 1 % / 1 degree of the true
  // G(j w) at the measured frequency (the dissertation's Oustaloup realisation failed above 1.3).
  const Fotf plant = fopdt_plant(12.8, 16.7, 1.0, 1.0);
  for (int i = 0; i < 10; ++i) {
    const double alpha = 0.1 + 0.2 * i;
    auto p = relay(RelayKind::fo_integrator);
    p.alpha = alpha;
    const double dt = alpha > 1.4 ? 0.05 : 0.01;
    const auto r = run(plant, p, dt, 0.0, 2, 4, 20000.0);
    ASSERT_TRUE(r.success) << "alpha = " << alpha << ": " << r.message;
    const cd truth = plant.evaluate(cd(0.0, r.cycle.omega));
    EXPECT_LT(std::abs(std::abs(r.cycle.g) / std::abs(truth) - 1.0), 1e-2) << "alpha = " << alpha;
    EXPECT_LT(phase_error_deg(r.cycle.g, truth), 1.0) << "alpha = " << alpha;
    EXPECT_NEAR(r.df_phase, -kPi + alpha * kPi / 2.0, 1e-12);
  }
}

TEST(RelayExperiment, Table53FoPlantFourParameters) {
  // 12.8 e^{-s}/(16.7 s^0.5 + 1): T, alpha from two exact points (eqs. 3.71-3.72) with the true
  // K, and all four parameters after refinement, within 1 % (dissertation: K 3.9 %, T 15.6 %,
  // L 7 %).
  const Fotf plant = fopdt_plant(12.8, 16.7, 0.5, 1.0);
  std::vector<RelayParameters> relays;
  relays.push_back(relay(RelayKind::ideal));
  auto h = relay(RelayKind::hysteresis);
  h.hysteresis = 0.1;
  relays.push_back(h);
  relays.push_back(relay(RelayKind::integrator));
  auto d = relay(RelayKind::delay);
  d.delay = 0.5;
  relays.push_back(d);
  std::vector<fracpp::LimitCycle> cycles;
  std::vector<fracpp::FrequencyPoint> points;
  for (const auto& p : relays) {
    const auto r = run(plant, p, 0.002);
    ASSERT_TRUE(r.success) << r.message;
    const cd truth = plant.evaluate(cd(0.0, r.cycle.omega));
    EXPECT_LT(std::abs(r.cycle.g / truth - 1.0), 2e-3);
    cycles.push_back(r.cycle);
    points.push_back({r.cycle.omega, r.cycle.g});
  }
  // The FO-integrator relay reaches a low-frequency point (phase -45 deg), which conditions K.
  auto fo = relay(RelayKind::fo_integrator);
  fo.alpha = 1.5;
  const auto rfo = run(plant, fo, 0.01, 0.0, 2, 4, 5000.0);
  ASSERT_TRUE(rfo.success) << rfo.message;
  EXPECT_LT(std::abs(rfo.cycle.g / plant.evaluate(cd(0.0, rfo.cycle.omega)) - 1.0), 2e-3);
  cycles.push_back(rfo.cycle);
  const auto e = fracpp::fopdt_from_points(12.8, {points[0], points[1]});
  ASSERT_TRUE(e.success) << e.message;
  EXPECT_NEAR(e.T, 16.7, 0.01 * 16.7);
  EXPECT_NEAR(e.alpha, 0.5, 0.01 * 0.5);
  EXPECT_NEAR(e.L, 1.0, 0.01);
  fracpp::FopdtEstimate start = e;
  start.K = 11.0;  // a poor start (e.g. Shen's ratio before the FO memory has settled)
  start.T = 14.0;
  fracpp::FopdtRefineOptions o;
  o.n_harmonics = 1;
  o.use_dc = false;
  const auto rf = fracpp::refine_fopdt(start, cycles, std::vector<bool>(cycles.size(), false), o);
  ASSERT_TRUE(rf.success) << rf.message;
  EXPECT_NEAR(rf.K, 12.8, 0.01 * 12.8);
  EXPECT_NEAR(rf.T, 16.7, 0.01 * 16.7);
  EXPECT_NEAR(rf.alpha, 0.5, 0.01 * 0.5);
  EXPECT_NEAR(rf.L, 1.0, 0.01);
  // K held at a known value (a step test's): T, alpha, L alone from the same poor start
  fracpp::FopdtEstimate known = start;
  known.K = 12.8;
  o.fixed_K = true;
  const auto rk = fracpp::refine_fopdt(known, cycles, std::vector<bool>(cycles.size(), false), o);
  ASSERT_TRUE(rk.success) << rk.message;
  EXPECT_EQ(rk.K, 12.8);
  EXPECT_NEAR(rk.T, 16.7, 0.005 * 16.7);
  EXPECT_NEAR(rk.alpha, 0.5, 0.005 * 0.5);
  EXPECT_NEAR(rk.L, 1.0, 0.005);
}

TEST(RelayExperiment, FailuresAreResults) {
  const Fotf plant = fopdt_plant(12.8, 16.7, 1.0, 1.0);
  fracpp::RelayExperimentOptions o;
  o.reference = 0.0;
  // Wrong gain direction: positive feedback, the relay never switches.
  fracpp::FotfPlantSource s1(plant, 0.01);
  o.t_max = 100.0;
  o.sign = -1;
  const auto r1 = fracpp::run_relay_experiment(s1, relay(RelayKind::ideal), o);
  EXPECT_FALSE(r1.success);
  EXPECT_NE(r1.message.find("no oscillation"), std::string::npos) << r1.message;
  // Output limit: saturation.
  fracpp::FotfPlantSource s2(plant, 0.01);
  o.sign = 1;
  o.t_max = 1000.0;
  o.y_max = 0.5;
  const auto r2 = fracpp::run_relay_experiment(s2, relay(RelayKind::ideal), o);
  EXPECT_FALSE(r2.success);
  EXPECT_NE(r2.message.find("saturation"), std::string::npos) << r2.message;
  // Input limits narrower than the relay levels.
  fracpp::FotfPlantSource s3(plant, 0.01);
  o.y_max = std::numeric_limits<double>::infinity();
  o.u_max = 0.5;
  const auto r3 = fracpp::run_relay_experiment(s3, relay(RelayKind::ideal), o);
  EXPECT_FALSE(r3.success);
  EXPECT_NE(r3.message.find("saturation"), std::string::npos) << r3.message;
  // Time limit before enough periods.
  fracpp::FotfPlantSource s4(plant, 0.01);
  o.u_max = std::numeric_limits<double>::infinity();
  o.t_max = 8.0;
  const auto r4 = fracpp::run_relay_experiment(s4, relay(RelayKind::ideal), o);
  EXPECT_FALSE(r4.success);
  EXPECT_NE(r4.message.find("time limit"), std::string::npos) << r4.message;
  // A negative-gain plant with sign -1 (or auto) oscillates and the measured point keeps the sign.
  const Fotf neg = fopdt_plant(-12.8, 16.7, 1.0, 1.0);
  fracpp::FotfPlantSource s5(neg, 0.01);
  o.t_max = 1000.0;
  o.sign = 0;
  const auto r5 = fracpp::run_relay_experiment(s5, relay(RelayKind::ideal), o);
  ASSERT_TRUE(r5.success) << r5.message;
  EXPECT_EQ(r5.sign, -1);
  const cd truth = neg.evaluate(cd(0.0, r5.cycle.omega));
  EXPECT_LT(std::abs(r5.cycle.g / truth - 1.0), 1e-3);
}

TEST(LimitCycleAnalysis, ExactHarmonicsOfKnownPeriodicSignals) {
  // u = cos(w t) + 0.3 cos(3 w t), y = 2 cos(w t - 0.5) + 0.1 cos(3 w t + 1): Y1 / U1 = 2 e^{-0.5 j}
  // over whole periods, with a period that is not a multiple of dt. u is sampled and held, so its
  // exact first harmonic over whole periods is that of the held signal; y is smooth.
  const double dt = 0.01, w = 2.0 * kPi / 3.14159;
  const Eigen::Index n = 6000;
  Eigen::VectorXd u(n), y(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = k * dt;
    u(k) = std::cos(w * t) + 0.3 * std::cos(3.0 * w * t);
    y(k) = 2.0 * std::cos(w * t - 0.5) + 0.1 * std::cos(3.0 * w * t + 1.0);
  }
  fracpp::LimitCycleOptions o;
  o.settle_periods = 1;
  const auto c = fracpp::analyze_limit_cycle(dt, u, y, o);
  ASSERT_TRUE(c.success) << c.message;
  EXPECT_NEAR(c.period, 3.14159, 1e-6);
  // The held input's first harmonic is the sampled cosine's times the hold's e^{-j w dt/2} sinc.
  const double x = w * dt / 2.0;
  const cd hold = std::polar(std::sin(x) / x, -x);
  EXPECT_LT(std::abs(c.g * hold - std::polar(2.0, -0.5)), 1e-5);
  EXPECT_NEAR(std::abs(c.y_harmonics(3)), 0.1, 1e-5);
  EXPECT_NEAR(c.distortion, 0.05, 1e-5);
  EXPECT_NEAR(c.amplitude, 2.0, 0.1);  // half peak-to-peak of the sum
}

namespace {
// Sampling instants of a loop that runs late and sometimes misses periods: spacing dt (1 +/- 0.4)
// with every 23rd interval three periods long, plus the given instants inserted exactly.
Eigen::VectorXd jittered_grid(double dt, double t_end, const std::vector<double>& insert, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(0.6, 1.4);
  std::vector<double> t{0.0};
  for (long k = 1; t.back() < t_end; ++k) t.push_back(t.back() + dt * (k % 23 == 0 ? 3.0 : jitter(rng)));
  for (double x : insert) t.push_back(x);
  std::sort(t.begin(), t.end());
  std::vector<double> unique;
  for (double x : t) {
    if (unique.empty() || x > unique.back() + 1e-9) unique.push_back(x);
  }
  return Eigen::Map<Eigen::VectorXd>(unique.data(), static_cast<Eigen::Index>(unique.size()));
}
}  // namespace

TEST(LimitCycleAnalysis, NonUniformSamplingInstants) {
  // u: square wave +-1 of period P switching exactly at sample instants; y = 2 cos(w t - 0.5) +
  // 0.1 cos(3 w t + 1). Over whole periods U1 = (2 / P) int u e^{-j w t} dt = -4 j / pi and
  // Y1 = 2 e^{-0.5 j}, so G = (pi / 2) e^{j (pi / 2 - 0.5)}; the trapezoidal rule on the uneven
  // grid (about 600 samples a period) costs O((w dt)^2).
  const double P = 3.14159, w = 2.0 * kPi / P, dt = 0.005;
  std::vector<double> switches;
  for (int m = 0; m <= 16; ++m) switches.push_back(0.5 * m * P);
  const Eigen::VectorXd t = jittered_grid(dt, 8.0 * P - 1e-3, switches, 3);
  const Eigen::Index n = t.size();
  Eigen::VectorXd u(n), y(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double phase = std::fmod(t(k) + 1e-12, P);
    u(k) = phase < 0.5 * P ? 1.0 : -1.0;
    y(k) = 2.0 * std::cos(w * t(k) - 0.5) + 0.1 * std::cos(3.0 * w * t(k) + 1.0);
  }
  fracpp::LimitCycleOptions o;
  o.settle_periods = 1;
  const auto c = fracpp::analyze_limit_cycle(t, u, y, o);
  ASSERT_TRUE(c.success) << c.message;
  EXPECT_NEAR(c.period, P, 1e-4 * P);
  EXPECT_LT(std::abs(c.g - std::polar(kPi / 2.0, kPi / 2.0 - 0.5)), 2e-4 * kPi / 2.0);
  EXPECT_LT(c.noise_level, 1e-4);  // smooth: no noise read into the uneven spacing
  // The same samples taken on the loop's nominal grid k dt: the missed periods shorten the time
  // axis and the period comes out wrong, the failure the instants avoid.
  const auto wrong = fracpp::analyze_limit_cycle(dt, u, y, o);
  EXPECT_TRUE(!wrong.success || std::abs(wrong.period / P - 1.0) > 1e-2) << wrong.period;
  EXPECT_THROW(fracpp::analyze_limit_cycle(Eigen::VectorXd(t.reverse()), u, y, o), std::invalid_argument);
}

namespace {
// A first-order plant K / (T s + 1) sampled by a late, period-missing loop: exact zero-order-hold
// steps of the uneven lengths of jittered_grid, reporting the true instants through time().
class LateFirstOrderSource final : public fracpp::SampleSource {
 public:
  LateFirstOrderSource(double K, double T, double dt, bool report_time)
      : K_(K), T_(T), dt_(dt), report_(report_time), grid_(jittered_grid(dt, 1e4 * dt, {}, 11)) {}
  double dt() const override { return dt_; }
  double step(double u) override {
    if (k_ >= 0) {
      const double h = grid_(k_ + 1) - grid_(k_);
      y_ = K_ * u + (y_ - K_ * u) * std::exp(-h / T_);
    }
    ++k_;
    return y_;
  }
  double time() const override { return report_ ? grid_(k_) : std::numeric_limits<double>::quiet_NaN(); }

 private:
  double K_, T_, dt_;
  bool report_;
  Eigen::VectorXd grid_;
  Eigen::Index k_ = -1;
  double y_ = 0.0;
};
}  // namespace

TEST(RelayExperiment, LateLoopAnalysedOnItsTrueSampleTimes) {
  // A relay with hysteresis around 1 / (10 s + 1), 400 samples a period: G at the measured
  // frequency against the exact 1 / (10 j w + 1) when the source reports its instants; taken on
  // the nominal grid instead, the missed periods put the point at the wrong frequency.
  auto p = relay(RelayKind::hysteresis);
  p.hysteresis = 0.1;
  fracpp::RelayExperimentOptions o;
  o.t_max = 100.0;
  o.reference = 0.0;
  o.u0 = 0.0;
  LateFirstOrderSource timed(1.0, 10.0, 0.01, true);
  const auto r = fracpp::run_relay_experiment(timed, p, o);
  ASSERT_TRUE(r.success) << r.message;
  const cd truth = 1.0 / cd(1.0, 10.0 * r.cycle.omega);
  EXPECT_LT(std::abs(r.cycle.g / truth - 1.0), 2e-3);
  EXPECT_GT(r.t(r.t.size() - 1), r.dt * static_cast<double>(r.t.size() - 1) * 1.02);  // the true clock ran longer
  LateFirstOrderSource untimed(1.0, 10.0, 0.01, false);
  const auto bad = fracpp::run_relay_experiment(untimed, p, o);
  EXPECT_TRUE(!bad.success || std::abs(bad.cycle.g / (1.0 / cd(1.0, 10.0 * bad.cycle.omega)) - 1.0) > 2e-2)
      << bad.message;
}

// A limit cycle set by the sampling is a failure: 1/(s + 1) never reaches -180 degrees, and an
// ideal relay around it oscillates at 2 dt, switching every sample, whatever dt; the "G" of that
// cycle (0.0002-0.0076j at 313 rad/s for dt = 0.01) is not 1/(1 + j w) there (1e-5-0.0032j).
TEST(RelayExperiment, CycleSetByTheSamplingIsAFailureWithTheDtToUse) {
  const Fotf plant = fopdt_plant(1.0, 1.0, 1.0, 0.0);
  for (double dt : {0.01, 0.001}) {
    fracpp::FotfPlantSource source(plant, dt);
    fracpp::RelayExperimentOptions o;
    o.reference = 0.0;
    o.t_max = 10000.0 * dt;
    const auto r = fracpp::run_relay_experiment(source, relay(RelayKind::ideal), o);
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.message.find("samples per period"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("set by the sampling"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("use dt <= "), std::string::npos) << r.message;
  }
}

// Too few samples per period on the FO plant of table 5.3 (12.8 e^{-s} / (16.7 s^0.5 + 1)): an
// ideal relay at dt = 0.2 s has 14 samples per period and its G is 7 % off the closed form;
// at dt = 0.05 s (50 samples) the point is within 1.5 % of G(j w) evaluated exactly.
TEST(RelayExperiment, TooFewSamplesPerPeriodFailsAndEnoughMeasureThePlant) {
  const Fotf plant = fopdt_plant(12.8, 16.7, 0.5, 1.0);
  const auto coarse = run(plant, relay(RelayKind::ideal), 0.2, 0.0, 2, 4, 600.0);
  EXPECT_FALSE(coarse.success);
  EXPECT_NE(coarse.message.find("samples per period"), std::string::npos) << coarse.message;
  const auto fine = run(plant, relay(RelayKind::ideal), 0.05, 0.0, 2, 4, 600.0);
  ASSERT_TRUE(fine.success) << fine.message;
  EXPECT_GE(fine.cycle.period / 0.05, 16.0);
  const cd truth = plant.evaluate(cd(0.0, fine.cycle.omega));
  EXPECT_LT(std::abs(fine.cycle.g / truth - 1.0), 0.015);
  fracpp::FotfPlantSource source(plant, 0.05);
  fracpp::RelayExperimentOptions o;
  o.min_samples_per_period = 3;
  EXPECT_THROW(fracpp::run_relay_experiment(source, relay(RelayKind::ideal), o), std::invalid_argument);
}
