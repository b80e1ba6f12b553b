#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "fracpp/common/interrupt.hpp"
#include "fracpp/control/optimal.hpp"
#include "fracpp/control/rules.hpp"

namespace {
using cd = std::complex<double>;
using namespace fracpp::control;
const double kPi = std::acos(-1.0);

TEST(Rules, SimcPiMatchesSkogestadsFormulas) {
  // Skogestad 2003: Kc = T / (K (tau_c + L)), tau_I = min(T, 4 (tau_c + L)), tau_c = L.
  const RuleTuning r = simc(fopdt(12.8, 16.7, 1.0, 1.0));
  EXPECT_NEAR(r.controller.kp, 16.7 / (12.8 * 2.0), 1e-14);
  EXPECT_NEAR(r.controller.ki, 16.7 / (12.8 * 2.0) / 8.0, 1e-14);
  EXPECT_EQ(r.controller.lambda, 1.0);
  EXPECT_TRUE(r.valid);
  // tau_I = T when the lag is short: K = 2, T = 1, L = 1, tau_c = 0.5 -> 4 (1.5) > 1.
  const RuleTuning s = simc(fopdt(2.0, 1.0, 1.0, 1.0), 0.5);
  EXPECT_NEAR(s.controller.kp, 1.0 / (2.0 * 1.5), 1e-14);
  EXPECT_NEAR(s.controller.ki, s.controller.kp / 1.0, 1e-14);
  EXPECT_NE(s.message.find("tighter"), std::string::npos);
}

TEST(Rules, AmigoMatchesAstromHagglundFormulas) {
  const double K = 2.0, T = 3.0, L = 1.5;
  const RuleTuning pi = amigo(fopdt(K, T, 1.0, L));
  const double kc = (0.15 + (0.35 - L * T / std::pow(L + T, 2)) * T / L) / K;
  const double ti = 0.35 * L + 13 * L * T * T / (T * T + 12 * L * T + 7 * L * L);
  EXPECT_NEAR(pi.controller.kp, kc, 1e-14);
  EXPECT_NEAR(pi.controller.ki, kc / ti, 1e-14);
  const RuleTuning pid = amigo(fopdt(K, T, 1.0, L), true, 8.0);
  const double kc2 = (0.2 + 0.45 * T / L) / K;
  const double ti2 = (0.4 * L + 0.8 * T) * L / (L + 0.1 * T);
  const double td2 = 0.5 * L * T / (0.3 * L + T);
  EXPECT_NEAR(pid.controller.kp, kc2, 1e-14);
  EXPECT_NEAR(pid.controller.ki, kc2 / ti2, 1e-14);
  EXPECT_NEAR(pid.controller.kd, kc2 * td2, 1e-14);
  EXPECT_NEAR(pid.controller.tf, td2 / 8.0, 1e-14);
  EXPECT_THROW(amigo(fopdt(K, T, 1.0, 0.0)), std::domain_error);
}

TEST(Rules, FmigoMatchesChenBhaskaranXue) {
  // tau = L / (L + T) picks lambda; Kp = 0.2978 / (K (tau + 0.00307)), Ti = 0.8578 T / (tau^2 - 3.402 tau + 2.405).
  struct Case { double T, L, lambda; };
  for (const Case c : {Case{19.0, 1.0, 0.7}, Case{4.0, 1.0, 0.9}, Case{1.0, 1.0, 1.0}, Case{1.0, 3.0, 1.1}}) {
    const RuleTuning r = fmigo(fopdt(1.7, c.T, 1.0, c.L));
    const double tau = c.L / (c.L + c.T);
    const double kp = 0.2978 / (1.7 * (tau + 0.00307));
    EXPECT_EQ(r.controller.lambda, c.lambda) << tau;
    EXPECT_NEAR(r.controller.kp, kp, 1e-13);
    EXPECT_NEAR(r.controller.ki, kp / (0.8578 * c.T / (tau * tau - 3.402 * tau + 2.405)), 1e-13);
    EXPECT_NEAR(r.relative_delay, tau, 1e-15);
  }
}

TEST(Rules, IntegerConversionIsTheIdentityAtAlphaOne) {
  const IntegerFopdt m = integer_fopdt(fopdt(12.8, 16.7, 1.0, 1.0));
  EXPECT_NEAR(m.model.time_constant, 16.7, 1e-10);
  EXPECT_NEAR(m.model.delay, 1.0, 1e-12);
  EXPECT_EQ(m.model.gain, 12.8);
  // omega_180 solves atan(T w) + L w = pi.
  EXPECT_NEAR(std::atan(16.7 * m.phase_crossover) + m.phase_crossover, kPi, 1e-12);
}

TEST(Rules, IntegerConversionMatchesTheFoModelAtItsPhaseCrossover) {
  const Fopdt p = fopdt(12.8, 16.7, 0.5, 1.0);
  const IntegerFopdt m = integer_fopdt(p);
  const cd s(0.0, m.phase_crossover);
  const cd g = p.to_fotf().evaluate(s), gi = m.model.to_fotf().evaluate(s);
  EXPECT_NEAR(std::abs(g), std::abs(gi), 1e-12 * std::abs(g));
  EXPECT_NEAR(std::abs(std::arg(g)), kPi, 1e-9);  // -pi, reported by arg as +pi or -pi
  EXPECT_NEAR(std::abs(std::arg(gi)), kPi, 1e-9);
  EXPECT_THROW(integer_fopdt(fopdt(1.0, 1.0, 0.5, 0.0)), std::domain_error);
}

TEST(Rules, FromFotfReadsTheShapeAndRefusesOthers) {
  const fracpp::Fotf g = fracpp::Fotf::parse("12.8 exp(-s)/(16.7 s^0.5 + 1)");
  const Fopdt p = fopdt_from_fotf(g);
  EXPECT_NEAR(p.gain, 12.8, 1e-14);
  EXPECT_NEAR(p.time_constant, 16.7, 1e-14);
  EXPECT_EQ(p.alpha, 0.5);
  EXPECT_EQ(p.delay, 1.0);
  EXPECT_NEAR(fopdt_from_fotf(fracpp::Fotf::parse("6/(4 s + 2)")).time_constant, 2.0, 1e-15);
  EXPECT_THROW(fopdt_from_fotf(fracpp::Fotf::parse("(s + 1)/(s^0.5 + 1)")), std::invalid_argument);
  EXPECT_THROW(fopdt_from_fotf(fracpp::Fotf::parse("1/(s^2 + s + 1)")), std::invalid_argument);
  EXPECT_THROW(fopdt_from_fotf(fracpp::Fotf::parse("1/s^0.5")), std::invalid_argument);
  EXPECT_THROW(fopdt_from_fotf(fracpp::Fotf::parse("1/(s^2.5 + 1)")), std::domain_error);
  EXPECT_THROW(fopdt(1.0, 1.0, 2.0, 0.0), std::domain_error);
  EXPECT_THROW(fopdt(1.0, 1.0, 1.0, -1.0), std::domain_error);
  EXPECT_THROW(fopdt(0.0, 1.0, 1.0, 1.0), std::invalid_argument);
  // alpha > 1: an overshooting step response, outside every rule's range.
  EXPECT_FALSE(simc(fopdt(1.0, 1.0, 1.3, 0.5)).valid);
}

TEST(Loop, CostsOfAPControlledLagMatchTheClosedForm) {
  // G = k / (s + 1), C = Kc: e(t) = a + b exp(-p t), a = 1 / (1 + k Kc), b = k Kc a, p = 1 + k Kc.
  const double k = 1.5, kc = 2.0, tf = 6.0;
  const double a = 1.0 / (1.0 + k * kc), b = k * kc * a, p = 1.0 + k * kc;
  const fracpp::Fotf g = fopdt(k, 1.0, 1.0, 0.0).to_fotf();
  LoopCostOptions o;
  o.t_final = tf;
  const double ise = a * a * tf + 2 * a * b * (1 - std::exp(-p * tf)) / p + b * b * (1 - std::exp(-2 * p * tf)) / (2 * p);
  const double iae = a * tf + b * (1 - std::exp(-p * tf)) / p;
  const double itae = a * tf * tf / 2 + b * (1 - std::exp(-p * tf) * (1 + p * tf)) / (p * p);
  const FoPid c = fopi(kc, 0.0, 1.0);
  o.criterion = CostCriterion::ise;
  EXPECT_NEAR(evaluate_loop_cost(g, c, o).cost, ise, 1e-3 * ise);
  o.criterion = CostCriterion::iae;
  const LoopCost e = evaluate_loop_cost(g, c, o);
  EXPECT_NEAR(e.cost, iae, 1e-3 * iae);
  EXPECT_TRUE(e.stability.stable);
  EXPECT_NEAR(e.setpoint.control(0), kc, 1e-15);  // u(0+) = Kc
  for (Eigen::Index i = 1; i < e.setpoint.t.size(); i += 17) {
    EXPECT_NEAR(e.setpoint.error(i), a + b * std::exp(-p * e.setpoint.t(i)), 1e-7);
  }
  o.criterion = CostCriterion::itae;
  EXPECT_NEAR(evaluate_loop_cost(g, c, o).cost, itae, 1e-3 * itae);
}

TEST(Loop, StabilityOfADelayedLoopFlipsAtTheUltimateGain) {
  // e^{-s} / (s + 1) under P control: the phase crosses -180 deg at atan(w) + w = pi, w = 2.0288;
  // the ultimate gain is sqrt(1 + w^2) = 2.2618.
  const fracpp::Fotf g = fopdt(1.0, 1.0, 1.0, 1.0).to_fotf();
  const double w = 2.028757838110434;
  const double ku = std::sqrt(1 + w * w);
  // The verdict evaluate_loop_cost (and so optimize_fopid) acts on.
  auto stability = [&](const FoPid& c) { return evaluate_loop_cost(g, c).stability; };
  const LoopStability s1 = stability(fopi(0.98 * ku, 0.0, 1.0));
  EXPECT_TRUE(s1.stable) << s1.message;
  const LoopStability s2 = stability(fopi(1.02 * ku, 0.0, 1.0));
  EXPECT_FALSE(s2.stable);
  EXPECT_EQ(s2.closed_loop_rhp_poles, 2);
  // With FO integral action: 0.5 + 0.1 / s^0.7 is stable, 5 + 5 / s^0.7 is not.
  EXPECT_TRUE(stability(fopi(0.5, 0.1, 0.7)).stable);
  EXPECT_FALSE(stability(fopi(5.0, 5.0, 0.7)).stable);
}

TEST(Loop, MaximumSensitivityMatchesADenseScan) {
  const fracpp::Fotf g = fopdt(12.8, 16.7, 0.5, 1.0).to_fotf();
  const FoPid c = fopi(0.3, 0.1, 0.9);
  const double ms = evaluate_loop_cost(g, c).ms;
  double best = 0.0;
  for (int i = 0; i <= 400000; ++i) {
    const double w = std::pow(10.0, -3.0 + 5.0 * i / 400000.0);
    best = std::max(best, 1.0 / std::abs(1.0 + c.evaluate(cd(0, w)) * g.evaluate(cd(0, w))));
  }
  EXPECT_GE(ms, best - 1e-12);
  EXPECT_LE(ms, best * (1 + 1e-8));
}

int g_polls = 0;
int g_interrupt_at = 0;  // 0: never
bool count_polls() { return ++g_polls == g_interrupt_at; }

TEST(Optimize, AnInterruptStopsTheSearchWhereverItLands) {
  // The search polls between evaluations and inside each loop simulation; an interrupt at any of
  // those polls must end the call with Interrupted, never be taken for a failed evaluation.
  const fracpp::Fotf g = fopdt(1.0, 2.0, 0.5, 0.5).to_fotf();
  OptimalTuningOptions o;
  o.form = OptimalForm::fopid;
  o.max_evaluations = 20;
  const fracpp::InterruptCheck previous = fracpp::set_interrupt_check(&count_polls);
  g_polls = 0;
  g_interrupt_at = 0;
  static_cast<void>(optimize_fopid(g, o));  // uninterrupted: counts the polls
  const int polls = g_polls;
  ASSERT_GT(polls, 2 * o.max_evaluations);
  for (int k = 0; k < 12; ++k) {
    g_polls = 0;
    g_interrupt_at = 1 + k * (polls - 1) / 11;
    EXPECT_THROW(optimize_fopid(g, o), fracpp::Interrupted) << "interrupt at poll " << g_interrupt_at << " of " << polls;
    EXPECT_EQ(g_polls, g_interrupt_at);
  }
  fracpp::set_interrupt_check(previous);
}

TEST(Optimize, IntegerPiBeatsTheRulesAndMeetsMs) {
  const fracpp::Fotf g = fopdt(1.0, 1.0, 1.0, 0.5).to_fotf();
  OptimalTuningOptions o;
  o.form = OptimalForm::pi;
  o.max_evaluations = 150;
  const OptimalTuning free = optimize_fopid(g, o);
  EXPECT_TRUE(free.success) << free.message;
  EXPECT_LE(free.cost, free.initial_cost);
  EXPECT_GT(free.ms, 1.4);  // the unconstrained IAE optimum is less robust
  o.ms_max = 1.4;
  o.global_algorithm = "none";
  const OptimalTuning r = optimize_fopid(g, o);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_LE(r.ms, 1.4);
  EXPECT_GE(r.cost, free.cost);
  EXPECT_THROW(optimize_fopid(g, [] { OptimalTuningOptions x; x.ms_max = 0.9; return x; }()), std::domain_error);
  EXPECT_THROW(parse_cost_criterion("mse"), std::invalid_argument);
}

}  // namespace
