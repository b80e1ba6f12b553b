// Google Benchmark of control::Mpc (issue 13's performance check): 2 x 2, Np = 40, Nu = 10 (20
// decision variables), input and rate bounds, on a random stable discrete model of 30 states and
// on the Peltier platform's kernel models (eq. 5.14 linear, 204 states; the switched eq. 5.13 /
// 5.14 model, 408 states), each with the active-set QP (solver 1) and NLopt (solver 0).
// Cold = a fresh controller's first step; warm = the median step of a closed-loop run (the
// counters report the median, worst case and budget-hit rate of that run).
#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>
#include <vector>

#include <Eigen/SparseCore>

#include "fracpp/control/mpc.hpp"
#include "fracpp/control/mpc_model.hpp"
#include "fracpp/mimo/tf_matrix.hpp"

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

fracpp::mimo::TfMatrix eq_5_13() {
  return fracpp::mimo::TfMatrix::parse({{"-0.018/(6.73s^0.9+1)", "-0.008/(6.91s^0.9+1)"},
                                        {"-0.008/(6.86s^0.9+1)", "-0.019/(6.68s^0.9+1)"}});
}
fracpp::mimo::TfMatrix eq_5_14() {
  return fracpp::mimo::TfMatrix::parse({{"-0.158/(15.7s^0.8+1)", "-0.035/(15.9s^0.8+1)"},
                                        {"-0.037/(15.8s^0.8+1)", "-0.16/(16.0s^0.8+1)"}});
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
  o.solver = MpcSolver::nlopt;
  return o;
}

VectorXd reference(int k) {
  VectorXd r(2);
  r << ((k / 60) % 2 ? 8.0 : -8.0), ((k / 45) % 2 ? -4.0 : 4.0);
  return r;
}

// range(0): 0 = input and rate bounds (SLSQP), 1 = input bounds only (LBFGS), 2 = (CCSAQ),
// 3 = input and rate bounds plus soft output bounds y <= 6 (reported separately);
// range(1): 0 = NLopt, 1 = the active-set QP (mode 2 is NLopt only).
void BM_MpcClosedLoopStep(benchmark::State& state) {
  const int mode = static_cast<int>(state.range(0));
  const bool qp = state.range(1) == 1;
  const MpcModel p = bench_model(30);
  std::vector<double> times;
  int budget = 0, nlopt = 0, steps = 0;
  long evals = 0;
  for (auto _ : state) {
    state.PauseTiming();
    MpcOptions o = bench_options(mode == 2 ? 1 : 0, mode == 0 || mode == 3);
    if (mode == 3) o.y_max = VectorXd::Constant(2, 6.0);
    if (qp) o.solver = MpcSolver::active_set;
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
      nlopt += mpc.status().nlopt_result != 0 || mpc.status().active_set;
      evals += mpc.status().iterations;
      ++steps;
    }
  }
  std::sort(times.begin(), times.end());
  state.counters["median_ms"] = 1e3 * times[times.size() / 2];
  state.counters["worst_ms"] = 1e3 * times.back();
  state.counters["budget_hit_rate"] = static_cast<double>(budget) / steps;
  state.counters["solver_rate"] = static_cast<double>(nlopt) / steps;  // steps that needed a solver
  state.counters["mean_evaluations"] = static_cast<double>(evals) / steps;
}
BENCHMARK(BM_MpcClosedLoopStep)
    ->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Args({2, 0})->Args({3, 0})->Args({3, 1})
    ->Unit(benchmark::kMillisecond)->Iterations(3);

// The first step of a fresh controller (cold start from u = 0) towards a far reference.
void BM_MpcColdStep(benchmark::State& state) {
  const int mode = static_cast<int>(state.range(0));
  const bool qp = state.range(1) == 1;
  const MpcModel p = bench_model(30);
  std::vector<double> times;
  long evals = 0;
  for (auto _ : state) {
    state.PauseTiming();
    MpcOptions o = bench_options(mode == 2 ? 1 : 0, mode == 0);
    if (qp) o.solver = MpcSolver::active_set;
    Mpc mpc(p, o);
    state.ResumeTiming();
    benchmark::DoNotOptimize(mpc.step(VectorXd::Zero(2), reference(0)));
    times.push_back(mpc.status().solve_time);
    evals += mpc.status().iterations;
  }
  std::sort(times.begin(), times.end());
  state.counters["median_ms"] = 1e3 * times[times.size() / 2];
  state.counters["mean_evaluations"] = static_cast<double>(evals) / static_cast<double>(times.size());
}
BENCHMARK(BM_MpcColdStep)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Args({2, 0})
    ->Unit(benchmark::kMicrosecond);

// The Peltier platform's kernel models at Ts = 0.2 s (mpc_model_from_tf_matrix, defaults): u in
// [-255, 255], |du| <= 25 per sample, W_y = diag(1, 0.5), Np = 40, Nu = 10, references 2 and
// 5 degC above ambient then 1 and 3, the plant being the model itself (simulate here).
// range(0): 0 = linear eq. 5.14 (204 states), 1 = switched eqs. 5.13 / 5.14 (408 states, split_sign:
// NLopt only); range(1): 0 = NLopt, 1 = active-set QP; range(2): 1 = cold (first step only).
void BM_MpcPeltier(benchmark::State& state) {
  const bool switched = state.range(0) == 1, qp = state.range(1) == 1, cold = state.range(2) == 1;
  const MpcModel p = switched ? mpc_model_switched(eq_5_13(), eq_5_14(), 0.2) : mpc_model_from_tf_matrix(eq_5_14(), 0.2);
  MpcOptions o;
  o.Np = 40;
  o.Nu = 10;
  o.wy = (VectorXd(2) << 1.0, 0.5).finished();
  o.wdu = VectorXd::Constant(2, 1e-4);
  o.u_min = VectorXd::Constant(2, -255.0);
  o.u_max = VectorXd::Constant(2, 255.0);
  o.du_min = VectorXd::Constant(2, -25.0);
  o.du_max = VectorXd::Constant(2, 25.0);
  o.time_budget = 5e-3;
  o.solver = qp ? MpcSolver::active_set : MpcSolver::nlopt;
  const Eigen::Index n = p.n_states(), nv = p.B.cols();
  std::vector<double> times;
  int budget = 0, steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Mpc mpc(p, o);
    VectorXd x = VectorXd::Zero(n), xn(n), y(2), v(nv), r(2);
    state.ResumeTiming();
    for (int k = 0; k < (cold ? 1 : 300); ++k) {
      if (switched) {
        v << mpc.last_input().cwiseMax(0.0), mpc.last_input().cwiseMin(0.0);
      } else {
        v = mpc.last_input();
      }
      y.noalias() = p.C * x;
      y.noalias() += p.D * v;
      if (k < 150) r << 2.0, 5.0; else r << 1.0, 3.0;
      const VectorXd& u = mpc.step(y, r);
      if (switched) {
        v << u.cwiseMax(0.0), u.cwiseMin(0.0);
      } else {
        v = u;
      }
      xn.noalias() = p.A * x;
      xn.noalias() += p.B * v;
      x.swap(xn);
      times.push_back(mpc.status().solve_time);
      budget += mpc.status().status == MpcSolveStatus::time_budget;
      ++steps;
    }
  }
  std::sort(times.begin(), times.end());
  state.counters["states"] = static_cast<double>(n);
  state.counters["median_ms"] = 1e3 * times[times.size() / 2];
  state.counters["worst_ms"] = 1e3 * times.back();
  state.counters["budget_hit_rate"] = static_cast<double>(budget) / steps;
}
BENCHMARK(BM_MpcPeltier)
    ->Args({0, 0, 0})->Args({0, 1, 0})->Args({1, 0, 0})->Args({0, 0, 1})->Args({0, 1, 1})->Args({1, 0, 1})
    ->Unit(benchmark::kMillisecond)->Iterations(2);

// The per-step model update xi <- A xi of the switched 408-state model: dense (range 0) against
// the sparse copy Mpc builds (range 1).
void BM_MpcModelUpdate(benchmark::State& state) {
  const MpcModel p = mpc_model_switched(eq_5_13(), eq_5_14(), 0.2);
  const Eigen::SparseMatrix<double, Eigen::RowMajor> As = p.A.sparseView();
  VectorXd x = VectorXd::Random(p.n_states()), y(p.n_states());
  for (auto _ : state) {
    if (state.range(0) == 1) {
      y.noalias() = As * x;
    } else {
      y.noalias() = p.A * x;
    }
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.counters["nnz_fraction"] = static_cast<double>(As.nonZeros()) / static_cast<double>(p.A.size());
}
BENCHMARK(BM_MpcModelUpdate)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
