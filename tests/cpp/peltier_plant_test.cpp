// The simulated Peltier plate and its sensors against closed forms: the DC gains of the pseudo
// state space (-C A^-1 B) and of long simulations against the literal gains of dissertation
// eqs. 5.13-5.14, one element's step response against K (1 - E_alpha(-t^alpha / T)), and the
// sensor model's quantisation, first-order filter, latency, noise and error rate.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

#include "fracpp/peltier/plant.hpp"
#include "fracpp/special/mittag_leffler.hpp"

using namespace fracpp;
using namespace fracpp::peltier;

namespace {

// Eq. 5.13 (cooling) and eq. 5.14 (heating) gains, [zone][input], as printed.
const double kCooling[2][2] = {{-0.018, -0.008}, {-0.008, -0.019}};
const double kHeating[2][2] = {{-0.158, -0.035}, {-0.037, -0.16}};

PlantParams without_hot_side(double dt) {
  PlantParams p = PlantParams::dissertation();
  for (auto& row : p.hot_side)
    for (auto& e : row) e.gain = 0.0;
  p.dt = dt;
  return p;
}

SensorParams ideal_sensor() {
  SensorParams s;
  s.noise_c = 0.0;
  s.read_error_prob = 0.0;
  s.filter_tau_s = 0.0;
  s.latency_s = 0.0;
  return s;
}

}  // namespace

TEST(PeltierPlant, ModelDcGainsAreEquations513And514) {
  const Plant plant;
  const auto& m = plant.model();
  // D^alpha x = A x + B v at rest: x = -A^-1 B v, y = C x.
  const Eigen::MatrixXd dc = -m.C() * m.A().fullPivLu().solve(m.B());
  ASSERT_EQ(dc.rows(), 2);
  ASSERT_EQ(dc.cols(), 6);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(dc(i, j), kCooling[i][j], 1e-15) << "cooling " << i << j;
      EXPECT_NEAR(dc(i, 2 + j), kHeating[i][j], 1e-15) << "heating " << i << j;
    }
  }
  // Orders: 0.9 for the cooling path, 0.8 for heating (eqs. 5.13, 5.14).
  for (int s = 0; s < 4; ++s) EXPECT_EQ(m.alpha()(s), 0.9);
  for (int s = 4; s < 8; ++s) EXPECT_EQ(m.alpha()(s), 0.8);
}

TEST(PeltierPlant, LongRunSettlesOnTheDirectionDependentGains) {
  // dt = 0.5 s over 10^4 s. The Mittag-Leffler tail decays only like t^-alpha, so the value
  // reached is compared with each element's closed form K u (1 - E_alpha(-t^alpha / T)), whose
  // limit is the eq. 5.13 / 5.14 gain; the tail itself is checked to be small (< 0.3 %).
  const PlantParams p = without_hot_side(0.5);
  for (const double u1 : {100.0, -50.0}) {
    Plant plant(p);
    for (int k = 0; k < 20000; ++k) plant.step(u1, 0.0);
    const auto& gain = u1 > 0 ? kCooling : kHeating;
    const auto& el = u1 > 0 ? p.cooling : p.heating;
    const Eigen::Vector2d z = plant.zones_c();
    const double t = plant.time() - 0.5 * p.dt;
    for (int i = 0; i < 2; ++i) {
      const MittagLeffler ml(el[i][0].alpha);
      const double tail = ml(-std::pow(t, el[i][0].alpha) / el[i][0].time_constant);
      EXPECT_LT(tail, 3e-3);
      EXPECT_NEAR(z(i) - 22.0, gain[i][0] * u1 * (1.0 - tail), 2e-4 * std::fabs(gain[i][0] * u1))
          << "zone " << i << ", u1 = " << u1;
    }
  }
}

TEST(PeltierPlant, HotSideAccumulationGivesAnInverseResponse) {
  // Full cooling: the closed-form steady state is above ambient (sum of K v over the
  // cooling and hot-side elements), while the plate first cools (sec. 2.3.4, fig. 2.13).
  const Plant ref;
  const Eigen::Vector2d ss = ref.steady_state_rise(255.0, 0.0);
  const double expected = -0.018 * 255.0 + 0.020 * 255.0 * 255.0 / 255.0;
  EXPECT_NEAR(ss(0), expected, 1e-12);
  EXPECT_GT(ss(0), 0.0);
  PlantParams p = PlantParams::dissertation();
  p.dt = 0.1;
  Plant plant(p);
  double lowest = 0.0;
  for (int k = 0; k < 1000; ++k) {
    plant.step(255.0, 0.0);
    lowest = std::min(lowest, plant.zones_c()(0) - 22.0);
  }
  EXPECT_LT(lowest, -2.0);
  // Small inputs: the hot side is quadratic, so the small-signal gain is eq. 5.13's.
  const Eigen::Vector2d small = ref.steady_state_rise(1.0, 0.0);
  EXPECT_NEAR(small(0), -0.018 + 0.020 / 255.0, 1e-15);
}

TEST(PeltierPlant, StepResponseMatchesMittagLefflerClosedForm) {
  // One element alone: zone 1 from u1 cooling, K / (T s^alpha + 1) with K = -0.018,
  // T = 6.73, alpha = 0.9; unit-step response K (1 - E_alpha(-t^alpha / T)).
  PlantParams p = without_hot_side(0.005);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      if (i != 0 || j != 0) p.cooling[i][j].gain = 0.0;
      p.heating[i][j].gain = 0.0;
    }
  Plant plant(p);
  const double u = 200.0, K = -0.018, T = 6.73, alpha = 0.9;
  const MittagLeffler ml(alpha);
  double worst = 0.0;
  for (int k = 1; k <= 6000; ++k) {
    plant.step(u, 0.0);
    if (k % 200 != 0) continue;
    // The input ramps from 0 to u over the first step: the step acts at t = dt / 2.
    const double t = plant.time() - 0.5 * p.dt;
    const double exact = K * u * (1.0 - ml(-std::pow(t, alpha) / T));
    worst = std::max(worst, std::fabs(plant.zones_c()(0) - 22.0 - exact));
    EXPECT_NEAR(plant.zones_c()(1), 22.0, 1e-15);
  }
  // Second order in dt away from t = 0 (about 1e-7 relative at dt = 5 ms).
  EXPECT_LT(worst, 1e-5 * std::fabs(K * u));
}

TEST(PeltierPlant, RejectsBadParameters) {
  PlantParams p = PlantParams::dissertation();
  p.cooling[0][1].alpha = 1.5;
  try {
    Plant bad(p);
    FAIL() << "alpha 1.5 accepted";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("cooling[0][1].alpha"), std::string::npos) << e.what();
  }
  PlantParams q = PlantParams::dissertation();
  q.sensor_mix[2][0] = 0.9;
  EXPECT_THROW(Plant{q}, std::invalid_argument);
  Plant plant;
  EXPECT_THROW(plant.step(std::nan(""), 0.0), std::invalid_argument);
}

TEST(PeltierSensors, QuantisesToTwoHundredthsOfAKelvin) {
  SensorBank bank(ideal_sensor(), 0.01, 1);
  for (const double t : {21.0137, -3.456, 36.99999, 0.0}) {
    bank.update({t, t, t, t}, 22.0);
    uint16_t obj = 0, amb = 0;
    ASSERT_TRUE(bank.read(2, &obj, &amb));
    // MLX90614 raw: kelvin / 0.02, rounded.
    EXPECT_EQ(obj, static_cast<uint16_t>(std::lround((t + 273.15) / 0.02))) << t;
    EXPECT_LE(std::fabs(obj * 0.02 - 273.15 - t), 0.01 + 1e-9);
  }
  SensorParams coarse = ideal_sensor();
  coarse.quantum_c = 0.1;
  SensorBank c(coarse, 0.01, 1);
  c.update({25.043, 25.043, 25.043, 25.043}, 22.0);
  uint16_t obj = 0, amb = 0;
  ASSERT_TRUE(c.read(0, &obj, &amb));
  EXPECT_EQ(obj, static_cast<uint16_t>(std::lround(298.2 / 0.02)));
}

TEST(PeltierSensors, FirstOrderFilterAndLatency) {
  SensorParams s = ideal_sensor();
  s.filter_tau_s = 0.2;
  const double dt = 0.01;
  SensorBank bank(s, dt, 1);
  SensorParams late = s;
  late.latency_s = 0.05;  // five updates
  SensorBank delayed(late, dt, 1);
  bank.update({0, 0, 0, 0}, 22.0);
  delayed.update({0, 0, 0, 0}, 22.0);
  std::vector<double> history;
  for (int n = 1; n <= 100; ++n) {
    bank.update({1, 1, 1, 1}, 22.0);
    delayed.update({1, 1, 1, 1}, 22.0);
    // Sampled first-order low-pass: 1 - exp(-n dt / tau) after n updates of a unit step.
    EXPECT_NEAR(bank.filtered_c(1), 1.0 - std::exp(-n * dt / 0.2), 1e-12) << n;
    history.push_back(bank.filtered_c(1));
    const double expected = n > 5 ? history[static_cast<std::size_t>(n - 6)] : 0.0;
    EXPECT_NEAR(delayed.filtered_c(1), expected, 1e-12) << n;
  }
}

TEST(PeltierSensors, NoiseAndReadErrorsHaveTheirStatistics) {
  SensorParams s = ideal_sensor();
  s.noise_c = 0.05;
  s.read_error_prob = 0.1;
  SensorBank bank(s, 0.01, 42);
  bank.update({30.0, 30.0, 30.0, 30.0}, 22.0);
  const int n = 20000;
  int failures = 0, good = 0;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    uint16_t obj = 0, amb = 0;
    if (!bank.read(i % 4, &obj, &amb)) {
      ++failures;
      continue;
    }
    const double c = obj * 0.02 - 273.15;
    sum += c, sum2 += c * c, ++good;
  }
  // Binomial(n, 0.1): 5 standard deviations.
  EXPECT_NEAR(failures, 0.1 * n, 5.0 * std::sqrt(n * 0.1 * 0.9));
  const double mean = sum / good, sd = std::sqrt(sum2 / good - mean * mean);
  // Gaussian noise plus uniform quantisation error: variance 0.05^2 + 0.02^2 / 12.
  const double sd_expected = std::sqrt(0.05 * 0.05 + 0.02 * 0.02 / 12.0);
  EXPECT_NEAR(mean, 30.0, 5.0 * sd_expected / std::sqrt(good));
  EXPECT_NEAR(sd, sd_expected, 0.05 * sd_expected);
}

TEST(PeltierSensors, DeterministicForASeed) {
  SensorParams s;
  SensorBank a(s, 0.01, 7), b(s, 0.01, 7);
  for (int i = 0; i < 200; ++i) {
    a.update({25, 26, 27, 28}, 22.0);
    b.update({25, 26, 27, 28}, 22.0);
    uint16_t oa = 0, aa = 0, ob = 0, ab = 0;
    const bool ra = a.read(i % 4, &oa, &aa), rb = b.read(i % 4, &ob, &ab);
    ASSERT_EQ(ra, rb);
    if (ra) {
      ASSERT_EQ(oa, ob);
    }
  }
}
