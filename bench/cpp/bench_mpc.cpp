// Google Benchmark of control::Mpc (issue 13's performance check): 2 x 2, Np = 40, Nu = 10 (20
// decision variables), input and rate bounds, on a random stable discrete model of 30 states.
// Cold = a fresh controller's first step; warm = the median step of a closed-loop run (the
// counters report the median, worst case and budget-hit rate of that run).
#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>
#include <vector>

#include "fracpp/control/mpc.hpp"

namespace {
using namespace fracpp::control;
using Eigen::MatrixXd;
using Eigen::VectorXd;

MpcModel bench_model(Eigen::Index n) {
  std::mt19937 gen(42);
  std::normal_distribution<double> nd(0.0, 1.0);
  auto rnd = [&](Eigen::Index r, Eigen::Index c) {
    MatrixXd M(r, c);
    for (Eigen::Index i = 0; i < r; ++i)
      for (Eigen::Index j = 0; j < c; ++j) M(i, j) = nd(gen);
    return M;
  };
  MpcModel p;
  p.A = rnd(n, n);
  p.A *= 0.95 / Eigen::EigenSolver<MatrixXd>(p.A).eigenvalues().cwiseAbs().maxCoeff();
  p.B = rnd(n, 2);
  p.C = rnd(2, n);
  p.D = MatrixXd::Zero(2, 2);
  p.Ts = 0.2;
  return p;
}

MpcOptions bench_options(int solver, bool rate) {
  MpcOptions o;
  o.Np = 40;
  o.Nu = 10;
  o.wy = (VectorXd(2) << 1.0, 0.5).finished();
  o.wdu = VectorXd::Constant(2, 0.05);
  o.u_min = VectorXd::Constant(2, -1.0);
  o.u_max = VectorXd::Constant(2, 1.0);
  if (rate) {
    o.du_min = VectorXd::Constant(2, -0.2);
    o.du_max = VectorXd::Constant(2, 0.2);
  }
  o.bound_solver = solver == 0 ? MpcBoundSolver::lbfgs : MpcBoundSolver::ccsaq;
  o.time_budget = 5e-3;
  return o;
}

VectorXd reference(int k) {
  VectorXd r(2);
  r << ((k / 60) % 2 ? 8.0 : -8.0), ((k / 45) % 2 ? -4.0 : 4.0);
  return r;
}

// range(0): 0 = input and rate bounds (SLSQP), 1 = input bounds only (LBFGS), 2 = (CCSAQ),
// 3 = input and rate bounds plus soft output bounds y <= 6 (reported separately).
void BM_MpcClosedLoopStep(benchmark::State& state) {
  const int mode = static_cast<int>(state.range(0));
  const MpcModel p = bench_model(30);
  std::vector<double> times;
  int budget = 0, nlopt = 0, steps = 0;
  long evals = 0;
  for (auto _ : state) {
    state.PauseTiming();
    MpcOptions o = bench_options(mode == 2 ? 1 : 0, mode == 0 || mode == 3);
    if (mode == 3) o.y_max = VectorXd::Constant(2, 6.0);
    Mpc mpc(p, o);
    VectorXd x = VectorXd::Zero(30), xn(30), y(2);
    state.ResumeTiming();
    for (int k = 0; k < 300; ++k) {
      y.noalias() = p.C * x;
      const VectorXd& u = mpc.step(y, reference(k));
      xn.noalias() = p.A * x;
      xn.noalias() += p.B * u;
      x.swap(xn);
      times.push_back(mpc.status().solve_time);
      budget += mpc.status().status == MpcSolveStatus::time_budget;
      nlopt += mpc.status().nlopt_result != 0;
      evals += mpc.status().iterations;
      ++steps;
    }
  }
  std::sort(times.begin(), times.end());
  state.counters["median_ms"] = 1e3 * times[times.size() / 2];
  state.counters["worst_ms"] = 1e3 * times.back();
  state.counters["budget_hit_rate"] = static_cast<double>(budget) / steps;
  state.counters["nlopt_rate"] = static_cast<double>(nlopt) / steps;
  state.counters["mean_evaluations"] = static_cast<double>(evals) / steps;
}
BENCHMARK(BM_MpcClosedLoopStep)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(3);

// The first step of a fresh controller (cold start from u = 0) towards a far reference.
void BM_MpcColdStep(benchmark::State& state) {
  const int mode = static_cast<int>(state.range(0));
  const MpcModel p = bench_model(30);
  std::vector<double> times;
  long evals = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Mpc mpc(p, bench_options(mode == 2 ? 1 : 0, mode == 0));
    state.ResumeTiming();
    benchmark::DoNotOptimize(mpc.step(VectorXd::Zero(2), reference(0)));
    times.push_back(mpc.status().solve_time);
    evals += mpc.status().iterations;
  }
  std::sort(times.begin(), times.end());
  state.counters["median_ms"] = 1e3 * times[times.size() / 2];
  state.counters["mean_evaluations"] = static_cast<double>(evals) / static_cast<double>(times.size());
}
BENCHMARK(BM_MpcColdStep)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
