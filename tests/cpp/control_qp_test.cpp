#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>

#include "fracpp/control/qp.hpp"

#include "allocation_counter.hpp"

namespace {
using namespace fracpp::control;
using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

MatrixXd random_matrix(std::mt19937& gen, Eigen::Index r, Eigen::Index c) {
  std::normal_distribution<double> nd(0.0, 1.0);
  MatrixXd M(r, c);
  for (Eigen::Index i = 0; i < r; ++i)
    for (Eigen::Index j = 0; j < c; ++j) M(i, j) = nd(gen);
  return M;
}

// The KKT conditions of min 1/2 x'Hx + f'x, A x <= b, lb <= x <= ub, checked independently of
// the solver's internals: stationarity H x + f + A' y + z = 0, primal feasibility, dual
// feasibility (y >= 0, z >= 0 at upper and <= 0 at lower bounds, 0 elsewhere), complementarity.
// For a strictly convex QP they certify the unique optimum.
void expect_kkt(const MatrixXd& H, const VectorXd& f, const MatrixXd& A, const VectorXd& b, const VectorXd& lb,
                const VectorXd& ub, const DenseQpResult& r, double tol = 1e-9) {
  ASSERT_EQ(r.status, DenseQpStatus::optimal) << r.message;
  const VectorXd& x = r.x;
  const VectorXd& y = r.multipliers;
  const VectorXd& z = r.bound_multipliers;
  const double scale = 1.0 + H.cwiseAbs().maxCoeff() * (1.0 + x.cwiseAbs().maxCoeff()) + f.cwiseAbs().maxCoeff() +
                       (A.size() ? A.cwiseAbs().maxCoeff() * y.cwiseAbs().maxCoeff() : 0.0) + z.cwiseAbs().maxCoeff();
  VectorXd grad = H * x + f + z;
  if (A.rows()) grad += A.transpose() * y;
  EXPECT_LE(grad.cwiseAbs().maxCoeff(), tol * scale);
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    const double slack = b(i) - A.row(i).dot(x);
    EXPECT_GE(slack, -tol * (1.0 + std::abs(b(i)))) << "row " << i;
    EXPECT_GE(y(i), 0.0);
    EXPECT_LE(std::abs(y(i) * slack), tol * scale * (1.0 + std::abs(b(i))));
  }
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    EXPECT_GE(x(j), lb(j) - tol * (1.0 + std::abs(lb(j))));
    EXPECT_LE(x(j), ub(j) + tol * (1.0 + std::abs(ub(j))));
    if (z(j) > 0.0) {
      EXPECT_LE(std::abs(ub(j) - x(j)) * z(j), tol * scale * (1.0 + std::abs(ub(j))));
    }
    if (z(j) < 0.0) {
      EXPECT_LE(std::abs(x(j) - lb(j)) * -z(j), tol * scale * (1.0 + std::abs(lb(j))));
    }
  }
}

struct Instance {
  MatrixXd H, A;
  VectorXd f, b, lb, ub;
};

// A random strictly convex QP with a known feasible point x0: rows with zero slack at x0
// (several constraints through one point), duplicated rows and rows that are sums of others
// (linearly dependent normals: degenerate), and bounds of which some pass through x0.
Instance random_instance(std::mt19937& gen, Eigen::Index n, Eigen::Index m, bool degenerate) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  Instance I;
  const MatrixXd M = random_matrix(gen, n, n);
  I.H = M * M.transpose() + 0.1 * MatrixXd::Identity(n, n);
  I.f = 10.0 * random_matrix(gen, n, 1);
  const VectorXd x0 = random_matrix(gen, n, 1);
  I.A = random_matrix(gen, m, n);
  if (degenerate && m >= 4) {
    I.A.row(1) = I.A.row(0);
    I.A.row(3) = I.A.row(0) + I.A.row(2);
  }
  I.b = I.A * x0;
  for (Eigen::Index i = 0; i < m; ++i) {
    if (!(degenerate && i < 4) && uni(gen) < 0.6) I.b(i) += uni(gen);
  }
  I.lb = VectorXd::Constant(n, -kInf);
  I.ub = VectorXd::Constant(n, kInf);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double u = uni(gen);
    if (u < 0.3) I.lb(j) = x0(j) - (degenerate ? 0.0 : uni(gen));
    if (u > 0.5) I.ub(j) = x0(j) + (degenerate && u > 0.8 ? 0.0 : uni(gen));
  }
  return I;
}

TEST(DenseQp, RandomInstancesSatisfyKkt) {
  std::mt19937 gen(11);
  int active_total = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::Index n = 2 + trial % 19, m = trial % 37;
    const Instance I = random_instance(gen, n, m, trial % 3 == 0);
    DenseQp qp(I.H, I.A);
    const DenseQpResult& r = qp.solve(I.f, I.b, I.lb, I.ub);
    SCOPED_TRACE(trial);
    expect_kkt(I.H, I.f, I.A, I.b, I.lb, I.ub, r);
    active_total += static_cast<int>(r.active.size());
    // The objective reported is 1/2 x'Hx + f'x at x.
    EXPECT_NEAR(r.objective, 0.5 * r.x.dot(I.H * r.x) + I.f.dot(r.x), 1e-9 * (1.0 + std::abs(r.objective)));
  }
  EXPECT_GT(active_total, 400);  // the instances are constrained, not mostly unconstrained
}

TEST(DenseQp, UnconstrainedIsTheNewtonStep) {
  std::mt19937 gen(3);
  const MatrixXd M = random_matrix(gen, 6, 6);
  const MatrixXd H = M * M.transpose() + MatrixXd::Identity(6, 6);
  const VectorXd f = random_matrix(gen, 6, 1);
  DenseQp qp(H, MatrixXd(0, 6));
  const DenseQpResult& r = qp.solve(f, VectorXd(0), VectorXd(), VectorXd());
  ASSERT_TRUE(r.success);
  EXPECT_LE((r.x - H.fullPivLu().solve(-f)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(r.iterations, 0);
}

// A vertex of a box with more constraints through it than variables (highly degenerate), whose
// optimum is known: min |x - c|^2 over x <= 0 with c > 0 is x = 0, multipliers 2 c (H = 2 I).
TEST(DenseQp, DegenerateVertexClosedForm) {
  const Eigen::Index n = 5;
  MatrixXd A(3 * n, n);
  A << MatrixXd::Identity(n, n), MatrixXd::Identity(n, n), 0.5 * MatrixXd::Identity(n, n);
  const VectorXd c = VectorXd::LinSpaced(n, 1.0, 2.0);
  DenseQp qp(2.0 * MatrixXd::Identity(n, n), A);
  const DenseQpResult& r = qp.solve(-2.0 * c, VectorXd::Zero(3 * n), VectorXd(), VectorXd::Zero(n));
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_LE(r.x.cwiseAbs().maxCoeff(), 1e-12);
  expect_kkt(2.0 * MatrixXd::Identity(n, n), -2.0 * c, A, VectorXd::Zero(3 * n), VectorXd::Constant(n, -kInf),
             VectorXd::Zero(n), r);
}

TEST(DenseQp, InfeasibleConstraintsAreAStatus) {
  std::mt19937 gen(5);
  const Eigen::Index n = 4;
  const MatrixXd H = MatrixXd::Identity(n, n);
  // a'x <= -1 and -a'x <= -1 (a'x >= 1): no common point.
  MatrixXd A(3, n);
  A.row(0) = random_matrix(gen, 1, n);
  A.row(1) = -A.row(0);
  A.row(2) = random_matrix(gen, 1, n);
  DenseQp qp(H, A);
  const VectorXd b = (VectorXd(3) << -1.0, -1.0, 5.0).finished();
  const DenseQpResult& r = qp.solve(VectorXd::Ones(n), b, VectorXd(), VectorXd());
  EXPECT_EQ(r.status, DenseQpStatus::infeasible);
  EXPECT_FALSE(r.success);
  // Bounds against a row: x_0 >= 1 by its bound, x_0 <= 0 by a row.
  MatrixXd A2 = MatrixXd::Zero(1, n);
  A2(0, 0) = 1.0;
  DenseQp qp2(H, A2);
  VectorXd lb = VectorXd::Constant(n, -kInf);
  lb(0) = 1.0;
  EXPECT_EQ(qp2.solve(VectorXd::Zero(n), VectorXd::Zero(1), lb, VectorXd()).status, DenseQpStatus::infeasible);
  // lb > ub.
  VectorXd ub = VectorXd::Constant(n, kInf);
  ub(0) = 0.5;
  EXPECT_EQ(qp2.solve(VectorXd::Zero(n), VectorXd::Ones(1), lb, ub).status, DenseQpStatus::infeasible);
  // The solver is usable after an infeasible solve: a feasible one is optimal.
  const DenseQpResult& ok = qp2.solve(VectorXd::Zero(n), VectorXd::Constant(1, 2.0), lb, VectorXd());
  ASSERT_TRUE(ok.success);
  EXPECT_NEAR(ok.x(0), 1.0, 1e-12);
}

TEST(DenseQp, IterationLimitIsAStatus) {
  std::mt19937 gen(8);
  const Instance I = random_instance(gen, 10, 30, false);
  DenseQpOptions o;
  o.max_iterations = 1;
  DenseQp qp(I.H, I.A, o);
  DenseQp full(I.H, I.A);
  const DenseQpResult& ref = full.solve(I.f, I.b, I.lb, I.ub);
  ASSERT_TRUE(ref.success);
  ASSERT_GT(ref.iterations, 1);
  const DenseQpResult& r = qp.solve(I.f, I.b, I.lb, I.ub);
  EXPECT_EQ(r.status, DenseQpStatus::iteration_limit);
  EXPECT_FALSE(r.success);
}

// A sequence of related problems (f drifting, as in a receding horizon): the warm start from the
// previous active set reaches the same KKT point, in fewer iterations in total.
TEST(DenseQp, WarmStartReachesTheSameOptimumWithoutAllocating) {
  std::mt19937 gen(21);
  const Instance I = random_instance(gen, 20, 40, false);
  DenseQp warm(I.H, I.A);
  DenseQpOptions co;
  co.warm_start = false;
  DenseQp cold(I.H, I.A, co);
  VectorXd f = I.f;
  const VectorXd df = random_matrix(gen, 20, 1);
  long warm_iterations = 0, cold_iterations = 0;
  long long allocations = 0;
  for (int k = 0; k < 50; ++k) {
    f += 0.05 * df;
    const long long before = fracpp_test::allocations();
    const DenseQpResult& rw = warm.solve(f, I.b, I.lb, I.ub);
    const DenseQpResult& rc = cold.solve(f, I.b, I.lb, I.ub);
    allocations += fracpp_test::allocations() - before;
    expect_kkt(I.H, f, I.A, I.b, I.lb, I.ub, rw);
    expect_kkt(I.H, f, I.A, I.b, I.lb, I.ub, rc);
    EXPECT_LE((rw.x - rc.x).cwiseAbs().maxCoeff(), 1e-9);
    warm_iterations += rw.iterations;
    cold_iterations += rc.iterations;
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_LT(warm_iterations, cold_iterations);
}

// set_warm_start with any list (out-of-range, inactive, duplicated indices) reaches the same
// KKT point; given the optimal active set, the solve only adds those constraints.
TEST(DenseQp, AnyWarmStartListIsSafe) {
  std::mt19937 gen(31);
  std::uniform_int_distribution<int> pick(-5, 120);
  for (int trial = 0; trial < 50; ++trial) {
    const Instance I = random_instance(gen, 12, 30, trial % 2 == 0);
    DenseQp qp(I.H, I.A);
    const DenseQpResult& cold = qp.solve(I.f, I.b, I.lb, I.ub);
    ASSERT_TRUE(cold.success);
    // An Eigen copy of the active set (a std::vector copy's inlined new/free pair once tripped
    // GCC's mismatched-new-delete check against counting operators).
    const Eigen::VectorXi optimal_set =
        Eigen::Map<const Eigen::VectorXi>(cold.active.data(), static_cast<Eigen::Index>(cold.active.size()));
    const VectorXd x_cold = cold.x;
    const int cold_iterations = cold.iterations;
    Eigen::VectorXi junk(30);
    for (Eigen::Index i = 0; i < junk.size(); ++i) junk(i) = pick(gen);
    qp.set_warm_start(junk.data(), static_cast<std::size_t>(junk.size()));
    const DenseQpResult& r = qp.solve(I.f, I.b, I.lb, I.ub);
    expect_kkt(I.H, I.f, I.A, I.b, I.lb, I.ub, r);
    EXPECT_LE((r.x - x_cold).cwiseAbs().maxCoeff(), 1e-9);
    qp.set_warm_start(optimal_set.data(), static_cast<std::size_t>(optimal_set.size()));
    const DenseQpResult& w = qp.solve(I.f, I.b, I.lb, I.ub);
    expect_kkt(I.H, I.f, I.A, I.b, I.lb, I.ub, w);
    EXPECT_LE((w.x - x_cold).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LE(w.iterations, cold_iterations);
  }
}

TEST(DenseQp, BadInputNamesTheParameter) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  const MatrixXd H = MatrixXd::Identity(2, 2);
  EXPECT_NE(message([&] { DenseQp(MatrixXd::Identity(2, 3), MatrixXd(0, 2)); }).find("H"), std::string::npos);
  EXPECT_NE(message([&] { DenseQp(-H, MatrixXd(0, 2)); }).find("positive definite"), std::string::npos);
  EXPECT_NE(message([&] { DenseQp(H, MatrixXd::Ones(1, 3)); }).find("A must"), std::string::npos);
  DenseQp qp(H, MatrixXd::Ones(1, 2));
  EXPECT_NE(message([&] { qp.solve(VectorXd::Ones(3), VectorXd::Ones(1), VectorXd(), VectorXd()); }).find("f must"),
            std::string::npos);
  EXPECT_NE(message([&] { qp.solve(VectorXd::Ones(2), VectorXd::Ones(2), VectorXd(), VectorXd()); }).find("b must"),
            std::string::npos);
  EXPECT_NE(message([&] {
              qp.solve(VectorXd::Ones(2), VectorXd::Ones(1), VectorXd::Constant(2, std::nan("")), VectorXd());
            }).find("lb"),
            std::string::npos);
}

}  // namespace
