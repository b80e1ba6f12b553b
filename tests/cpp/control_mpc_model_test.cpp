// Prediction models of the MPC against independent references: the FractionalStepper run in the
// test on the held inputs (bounded: to rounding; full memory: within the kernel tolerance), exact
// closed forms of first-order-plus-dead-time step responses, and the two halves of a switched
// model run separately.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "fracpp/control/mpc_model.hpp"
#include "fracpp/solvers/stepper.hpp"

namespace {

using fracpp::Fotf;
using fracpp::FractionalStepper;
using fracpp::LinearFodeModel;
using fracpp::StepperMemory;
using fracpp::StepperOptions;
using fracpp::control::mpc_model_from_continuous_state_space;
using fracpp::control::mpc_model_from_fode;
using fracpp::control::mpc_model_from_fotf;
using fracpp::control::mpc_model_from_state_space;
using fracpp::control::mpc_model_from_tf_matrix;
using fracpp::control::mpc_model_switched;
using fracpp::control::MpcInputMap;
using fracpp::control::MpcModel;
using fracpp::control::MpcModelMethod;
using fracpp::control::MpcModelOptions;
using fracpp::control::MpcPredictorOptions;
using fracpp::control::simulate_mpc_model;
using fracpp::mimo::TfMatrix;

// A held input u (m x N) as the stepper's samples: the rest value 0 at t = 0, then u(k) at steps
// kS + 1 .. (k + 1) S; returns the stepper's outputs at t = k Ts (steps kS) and, in xmax, the
// largest |x| it met.
Eigen::MatrixXd stepper_on_held(FractionalStepper& s, const Eigen::MatrixXd& u, int substeps,
                                double* xmax = nullptr) {
  Eigen::MatrixXd y(s.model().n_outputs(), u.cols());
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(u.rows());
  y.col(0) = s.step(zero);
  double big = 0.0;
  for (Eigen::Index k = 0; k + 1 < u.cols(); ++k) {
    for (int i = 0; i < substeps; ++i) {
      Eigen::VectorXd yk = s.step(Eigen::VectorXd(u.col(k)));
      big = std::max(big, s.state().cwiseAbs().maxCoeff());
      if (i == substeps - 1) y.col(k + 1) = yk;
    }
  }
  if (xmax) *xmax = big;
  return y;
}

Eigen::MatrixXd random_held_inputs(Eigen::Index m, Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  Eigen::MatrixXd u(m, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    for (Eigen::Index i = 0; i < m; ++i) u(i, k) = (k % 7 == 0 || k == 0) ? dist(rng) : u(i, k - 1);
  }
  return u;
}

// Two states of different orders (one above 1), coupled, two inputs, two outputs, D = 0.
LinearFodeModel coupled_model() {
  Eigen::MatrixXd a(3, 3), b(3, 2), c(2, 3), d = Eigen::MatrixXd::Zero(2, 2);
  a << -1.0, 0.3, 0.0, 0.2, -0.5, 0.1, 0.0, 0.4, -2.0;
  b << 1.0, 0.0, 0.5, 1.0, 0.0, 2.0;
  c << 1.0, 0.0, 0.5, 0.0, 1.0, -1.0;
  Eigen::VectorXd alpha(3);
  alpha << 0.6, 0.9, 1.3;
  return LinearFodeModel(a, b, c, d, alpha);
}

StepperOptions stepper_options(const MpcPredictorOptions& o, StepperMemory memory) {
  StepperOptions s;
  s.memory = memory;
  s.tol = o.tol;
  s.window = o.window;
  s.horizon_steps = o.horizon_steps;
  return s;
}

TEST(MpcModelFromFode, EqualsBoundedStepperToRounding) {
  const LinearFodeModel model = coupled_model();
  for (int substeps : {1, 3}) {
    MpcPredictorOptions o;
    o.window = 5;
    o.substeps = substeps;
    const double ts = 0.1;
    const MpcModel m = mpc_model_from_fode(model, ts, o);
    const Eigen::MatrixXd u = random_held_inputs(2, 400, 3u + static_cast<unsigned>(substeps));
    FractionalStepper s(std::make_shared<LinearFodeModel>(model), ts / substeps,
                        stepper_options(o, StepperMemory::bounded));
    const Eigen::MatrixXd y_ref = stepper_on_held(s, u, substeps);
    const Eigen::MatrixXd y = simulate_mpc_model(m, u);
    EXPECT_LT((y - y_ref).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + y_ref.cwiseAbs().maxCoeff()))
        << "substeps " << substeps;
    Eigen::Index modes = 0;  // z modes, and y modes too for an order above 1
    for (Eigen::Index i = 0; i < 3; ++i) modes += s.kernel(i).size() * (s.kernel(i).power == 1 ? 2 : 1);
    EXPECT_EQ(m.n_states(), 3 * (o.window + 2) + modes);
    EXPECT_EQ(m.input_map, MpcInputMap::linear);
  }
}

// Bound of the stepper's doc: tol times the history integral of |f|, with |f_i| <= sum_j |A_ij|
// max|x_j| + sum |B_ij| max|u| and int_0^t k = t^alpha / Gamma(alpha + 1); twice that for the
// propagation through the (stable) dynamics.
double kernel_bound(const LinearFodeModel& model, double tol, double t, double xmax, double umax) {
  double bound = 0.0;
  for (Eigen::Index i = 0; i < model.n_states(); ++i) {
    const double a = model.alpha()(model.alpha().size() == 1 ? 0 : i);
    const double fmax = model.A().row(i).cwiseAbs().sum() * xmax + model.B().row(i).cwiseAbs().sum() * umax;
    bound = std::max(bound, fmax * std::pow(t, a) / std::tgamma(a + 1.0));
  }
  return 2.0 * tol * bound * model.C().cwiseAbs().rowwise().sum().maxCoeff();
}

TEST(MpcModelFromFode, FullMemoryStepperWithinKernelTolerance) {
  const LinearFodeModel model = coupled_model();
  MpcPredictorOptions o;
  o.tol = 1e-6;
  o.window = 8;
  o.substeps = 2;
  const double ts = 0.05;
  const MpcModel m = mpc_model_from_fode(model, ts, o);
  for (Eigen::Index n : {40, 2000}) {
    const Eigen::MatrixXd u = random_held_inputs(2, n, 11u);
    FractionalStepper full(std::make_shared<LinearFodeModel>(model), ts / o.substeps,
                           stepper_options(o, StepperMemory::full));
    double xmax = 0.0;
    const Eigen::MatrixXd y_ref = stepper_on_held(full, u, o.substeps, &xmax);
    const Eigen::MatrixXd y = simulate_mpc_model(m, u);
    const double err = (y - y_ref).cwiseAbs().maxCoeff();
    const double bound = kernel_bound(model, o.tol, static_cast<double>(n) * ts, xmax, 1.0);
    EXPECT_LT(err, bound) << "N = " << n;
    // The compression matters at all: the predictor is not the full-memory run to rounding.
    if (n == 2000) {
      EXPECT_GT(err, 1e-13);
    }
    std::printf("kernel predictor vs full memory, N = %ld: max error %.3g (bound %.3g)\n", static_cast<long>(n), err,
                bound);
  }
}

TfMatrix eq_5_13() {
  return TfMatrix::parse({{"-0.018/(6.73s^0.9+1)", "-0.008/(6.91s^0.9+1)"},
                          {"-0.008/(6.86s^0.9+1)", "-0.019/(6.68s^0.9+1)"}});
}
TfMatrix eq_5_14() {
  return TfMatrix::parse({{"-0.158/(15.7s^0.8+1)", "-0.035/(15.9s^0.8+1)"},
                          {"-0.037/(15.8s^0.8+1)", "-0.16/(16.0s^0.8+1)"}});
}

// The four elements K / (T s^alpha + 1) as T D^alpha x = -x + K u, one state each (eq. 5.15).
LinearFodeModel element_model(const double k[2][2], const double t[2][2], double alpha) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4, 4), b = Eigen::MatrixXd::Zero(4, 2), c = Eigen::MatrixXd::Zero(2, 4);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      a(2 * i + j, 2 * i + j) = -1.0 / t[i][j];
      b(2 * i + j, j) = k[i][j] / t[i][j];
      c(i, 2 * i + j) = 1.0;
    }
  }
  return LinearFodeModel(a, b, c, Eigen::MatrixXd::Zero(2, 2), alpha);
}

TEST(MpcModelFromTfMatrix, Eq513KernelMatchesFullMemoryStepper) {
  const double k[2][2] = {{-0.018, -0.008}, {-0.008, -0.019}};
  const double t[2][2] = {{6.73, 6.91}, {6.86, 6.68}};
  const LinearFodeModel ref = element_model(k, t, 0.9);
  MpcModelOptions o;
  const auto t0 = std::chrono::steady_clock::now();
  const MpcModel m = mpc_model_from_tf_matrix(eq_5_13(), 0.2, o);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("eq. 5.13 kernel model at Ts = 0.2: %ld states, built in %.2f ms\n", static_cast<long>(m.n_states()), ms);
  const Eigen::MatrixXd u = 255.0 * random_held_inputs(2, 2000, 5u);
  const int sub = o.predictor.substeps;
  FractionalStepper full(std::make_shared<LinearFodeModel>(ref), 0.2 / sub,
                         stepper_options(o.predictor, StepperMemory::full));
  double xmax = 0.0;
  const Eigen::MatrixXd y_ref = stepper_on_held(full, u, sub, &xmax);
  const Eigen::MatrixXd y = simulate_mpc_model(m, u);
  const double err = (y - y_ref).cwiseAbs().maxCoeff(), bound = kernel_bound(ref, o.predictor.tol, 2000 * 0.2, xmax, 255.0);
  EXPECT_LT(err, bound);
  std::printf("eq. 5.13 kernel vs full memory over 2000 samples: max error %.3g degC (bound %.3g)\n", err, bound);
  // Element by element: a unit step in input j seen only at output i.
  for (int j = 0; j < 2; ++j) {
    Eigen::MatrixXd step = Eigen::MatrixXd::Zero(2, 40);
    step.row(j).setOnes();
    FractionalStepper s(std::make_shared<LinearFodeModel>(ref), 0.2 / sub,
                        stepper_options(o.predictor, StepperMemory::bounded));
    const Eigen::MatrixXd ys = simulate_mpc_model(m, step), ys_ref = stepper_on_held(s, step, sub);
    EXPECT_LT((ys - ys_ref).cwiseAbs().maxCoeff(), 1e-14 * ys_ref.cwiseAbs().maxCoeff()) << "input " << j;
  }
}

// The mean of the held input u (1 x N, u(k) on [k Ts, (k+1) Ts), 0 before 0) delayed by L over
// (a, b], integrated piecewise here.
double delayed_mean(const Eigen::MatrixXd& u, double ts, double l, double a, double b) {
  double sum = 0.0;
  for (Eigen::Index k = 0; k < u.cols(); ++k) {
    const double lo = std::max(a, static_cast<double>(k) * ts + l), hi = std::min(b, static_cast<double>(k + 1) * ts + l);
    if (hi > lo) sum += u(0, k) * (hi - lo);
  }
  return sum / (b - a);
}

TEST(MpcModelFromFotf, KernelFractionalDelayTakesTheMeanOfEachStep) {
  const double ts = 0.2, l = 0.27;  // 1.35 samples; substeps 4: the switch lies inside the 2nd step
  MpcModelOptions o;
  o.predictor.substeps = 4;
  const MpcModel m = mpc_model_from_fotf(Fotf::parse("1.5*exp(-0.27*s)/(2s^0.7+1)"), ts, o);
  const Eigen::MatrixXd u = random_held_inputs(1, 120, 21u);
  Eigen::MatrixXd a(1, 1), b(1, 1), c(1, 1), d = Eigen::MatrixXd::Zero(1, 1);
  a << -0.5;
  b << 0.75;
  c << 1.0;
  FractionalStepper s(std::make_shared<LinearFodeModel>(a, b, c, d, 0.7), ts / 4,
                      stepper_options(o.predictor, StepperMemory::bounded));
  const double dt = ts / 4;
  Eigen::VectorXd w(1);
  w(0) = 0.0;
  Eigen::MatrixXd y_ref(1, u.cols());
  y_ref(0, 0) = s.step(w)(0);
  for (Eigen::Index j = 1; j < 4 * u.cols() - 3; ++j) {
    w(0) = delayed_mean(u, ts, l, static_cast<double>(j - 1) * dt, static_cast<double>(j) * dt);
    const double yj = s.step(w)(0);
    if (j % 4 == 0) y_ref(0, j / 4) = yj;
  }
  const Eigen::MatrixXd y = simulate_mpc_model(m, u);
  EXPECT_LT((y - y_ref).cwiseAbs().maxCoeff(), 1e-12 * y_ref.cwiseAbs().maxCoeff());
  EXPECT_EQ(y(0, 1), 0.0);  // nothing arrives before L
}

TEST(MpcModelSwitched, EqualsTheTwoModelsOnMaxAndMin) {
  MpcModelOptions o;
  const auto t0 = std::chrono::steady_clock::now();
  const MpcModel sw = mpc_model_switched(eq_5_13(), eq_5_14(), 0.2, o);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("switched eq. 5.13/5.14 kernel model at Ts = 0.2: %ld states, built in %.2f ms\n",
              static_cast<long>(sw.n_states()), ms);
  EXPECT_EQ(sw.input_map, MpcInputMap::split_sign);
  EXPECT_EQ(sw.n_inputs(), 2);
  const Eigen::MatrixXd u = 255.0 * random_held_inputs(2, 300, 9u);
  const double kc[2][2] = {{-0.018, -0.008}, {-0.008, -0.019}}, tc[2][2] = {{6.73, 6.91}, {6.86, 6.68}};
  const double kh[2][2] = {{-0.158, -0.035}, {-0.037, -0.16}}, th[2][2] = {{15.7, 15.9}, {15.8, 16.0}};
  const int sub = o.predictor.substeps;
  FractionalStepper cool(std::make_shared<LinearFodeModel>(element_model(kc, tc, 0.9)), 0.2 / sub,
                         stepper_options(o.predictor, StepperMemory::bounded));
  FractionalStepper heat(std::make_shared<LinearFodeModel>(element_model(kh, th, 0.8)), 0.2 / sub,
                         stepper_options(o.predictor, StepperMemory::bounded));
  const Eigen::MatrixXd y_ref =
      stepper_on_held(cool, u.cwiseMax(0.0), sub) + stepper_on_held(heat, u.cwiseMin(0.0), sub);
  EXPECT_LT((simulate_mpc_model(sw, u) - y_ref).cwiseAbs().maxCoeff(), 1e-12 * y_ref.cwiseAbs().maxCoeff());
}

// y(t) = K (1 - exp(-(t - L) / T)) for t > L: the exact ZOH must hit it at the samples.
void expect_fopdt_step(const MpcModel& m, double k, double t, double l, double ts, double tol) {
  Eigen::MatrixXd u = Eigen::MatrixXd::Ones(1, 60);
  const Eigen::MatrixXd y = simulate_mpc_model(m, u);
  for (Eigen::Index n = 0; n < 60; ++n) {
    const double tn = static_cast<double>(n) * ts;
    const double ref = tn > l ? k * (1.0 - std::exp(-(tn - l) / t)) : 0.0;
    EXPECT_NEAR(y(0, n), ref, tol) << "sample " << n;
  }
}

TEST(MpcModelFromFotf, IntegerFopdtIsExactZohWithWholeAndFractionalDelays) {
  MpcModelOptions o;
  o.method = MpcModelMethod::integer;
  for (double l : {0.0, 0.6, 0.75, 1.33}) {
    const Fotf g = Fotf::parse("2.5*exp(-" + std::to_string(l) + "*s)/(3s+1)");
    const MpcModel m = mpc_model_from_fotf(g, 0.3, o);
    expect_fopdt_step(m, 2.5, 3.0, l, 0.3, 1e-12);
  }
  // A slow process sampled slowly (the realization's band follows Ts).
  expect_fopdt_step(mpc_model_from_fotf(Fotf::parse("2*exp(-75*s)/(300s+1)"), 50.0, o), 2.0, 300.0, 75.0, 50.0, 1e-12);
  // A fractional delay shifts each switch of a held input inside the sample: a pulse of one sample.
  const MpcModel m = mpc_model_from_fotf(Fotf::parse("exp(-0.45*s)/(2s+1)"), 0.3, o);
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(1, 20);
  u(0, 2) = 1.0;
  const Eigen::MatrixXd y = simulate_mpc_model(m, u);
  auto step = [](double t) { return t > 0.0 ? 1.0 - std::exp(-t / 2.0) : 0.0; };
  for (Eigen::Index n = 0; n < 20; ++n) {
    const double tn = 0.3 * static_cast<double>(n);
    EXPECT_NEAR(y(0, n), step(tn - 0.6 - 0.45) - step(tn - 0.9 - 0.45), 1e-12) << "sample " << n;
  }
}

TEST(MpcModelFromStateSpace, ContinuousZohOfAnIntegratorAndDiscretePassThrough) {
  // x' = u: ZOH gives x(k+1) = x(k) + Ts u(k) exactly (a singular A).
  const Eigen::MatrixXd a = Eigen::MatrixXd::Zero(1, 1), b = Eigen::MatrixXd::Ones(1, 1), c = Eigen::MatrixXd::Ones(1, 1),
                        d = Eigen::MatrixXd::Zero(1, 1);
  const MpcModel m = mpc_model_from_continuous_state_space(a, b, c, d, 0.25);
  EXPECT_NEAR(m.A(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(m.B(0, 0), 0.25, 1e-15);
  const MpcModel dm = mpc_model_from_state_space(0.5 * b, b, c, d, 0.1);
  Eigen::MatrixXd u = Eigen::MatrixXd::Ones(1, 5);
  const Eigen::MatrixXd y = simulate_mpc_model(dm, u);
  double x = 0.0;
  for (int k = 0; k < 5; ++k) {
    EXPECT_DOUBLE_EQ(y(0, k), x);
    x = 0.5 * x + 1.0;
  }
}

void expect_invalid(const std::function<void()>& f, const std::string& word) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one naming " << word;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

TEST(StepperRecurrence, NeedsBoundedMemory) {
  StepperOptions full;
  full.memory = StepperMemory::full;
  const FractionalStepper s(std::make_shared<LinearFodeModel>(coupled_model()), 0.1, full);
  expect_invalid([&] { s.linear_recurrence(); }, "bounded");
}

TEST(MpcModel, BadInputNamesTheParameter) {
  const LinearFodeModel model = coupled_model();
  MpcModelOptions integer;
  integer.method = MpcModelMethod::integer;
  expect_invalid([&] { mpc_model_from_fode(model, 0.0, {}); }, "Ts");
  expect_invalid([&] { mpc_model_from_fode(model, -1.0, {}); }, "Ts");
  expect_invalid([&] { mpc_model_from_tf_matrix(eq_5_13(), 0.2, integer); }, "exponent 0.9");
  expect_invalid([&] { mpc_model_from_fotf(Fotf::parse("(s^2+1)/(s+1)"), 0.2, {}); }, "improper");
  MpcPredictorOptions bad;
  bad.substeps = 0;
  expect_invalid([&] { mpc_model_from_fode(model, 0.1, bad); }, "substeps");
  bad = {};
  bad.window = 0;
  expect_invalid([&] { mpc_model_from_fode(model, 0.1, bad); }, "window");
  expect_invalid([&] { mpc_model_switched(eq_5_13(), eq_5_13().select({0}, {0, 1}), 0.2, {}); }, "same shape");
  const Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2, 2), b = Eigen::MatrixXd::Ones(2, 1), c = Eigen::MatrixXd::Ones(1, 2);
  expect_invalid([&] { mpc_model_from_state_space(a, b, c, Eigen::MatrixXd::Zero(2, 1), 0.1); }, "D");
  expect_invalid([&] { mpc_model_from_state_space(a, Eigen::MatrixXd::Ones(3, 1), c, Eigen::MatrixXd::Zero(1, 1), 0.1); },
                 "B");
  const MpcModel m = mpc_model_from_state_space(a, b, c, Eigen::MatrixXd::Zero(1, 1), 0.1);
  expect_invalid([&] { simulate_mpc_model(m, Eigen::MatrixXd::Ones(2, 3)); }, "u");
  expect_invalid([&] { simulate_mpc_model(m, Eigen::MatrixXd::Ones(1, 3), Eigen::VectorXd::Zero(3)); }, "x0");
}

}  // namespace
