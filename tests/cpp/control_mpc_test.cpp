#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <stdexcept>
#include <string>

#include "fracpp/control/mpc.hpp"

#include "allocation_counter.hpp"

namespace {
using namespace fracpp::control;
using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd random_matrix(std::mt19937& gen, Eigen::Index r, Eigen::Index c) {
  std::normal_distribution<double> n(0.0, 1.0);
  MatrixXd M(r, c);
  for (Eigen::Index i = 0; i < r; ++i)
    for (Eigen::Index j = 0; j < c; ++j) M(i, j) = n(gen);
  return M;
}

// A random stable discrete model: A scaled to spectral radius rho.
MpcModel random_model(std::mt19937& gen, Eigen::Index n, Eigen::Index m, Eigen::Index ny, double rho = 0.9) {
  MpcModel model;
  model.A = random_matrix(gen, n, n);
  const double radius = Eigen::EigenSolver<MatrixXd>(model.A).eigenvalues().cwiseAbs().maxCoeff();
  model.A *= rho / radius;
  model.B = random_matrix(gen, n, m);
  model.C = random_matrix(gen, ny, n);
  model.D = MatrixXd::Zero(ny, m);
  model.Ts = 0.1;
  return model;
}

// The outputs y(k+1..k+Np) of the model from state x driven by the inputs U (m x Np), simulated
// sample by sample (independent of the controller's condensed matrices).
VectorXd simulate(const MpcModel& p, VectorXd x, const MatrixXd& U) {
  const Eigen::Index ny = p.C.rows(), Np = U.cols();
  VectorXd y(ny * Np);
  for (Eigen::Index j = 0; j < Np; ++j) {
    x = p.A * x + p.B * U.col(j);
    y.segment(j * ny, ny) = p.C * x + p.D * (j + 1 < Np ? U.col(j + 1) : U.col(j));
  }
  return y;
}

// Unconstrained MPC = weighted least squares over the free moves (QR in the test): the residual
// sqrt(wy) (y - r), sqrt(wu mult) (u - 0), sqrt(wdu) du, y built by simulating unit moves.
TEST(Mpc, UnconstrainedControlIsTheLeastSquaresSolution) {
  std::mt19937 gen(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Index n = 3 + trial % 5, m = 1 + trial % 2, ny = 1 + (trial / 2) % 2;
    const MpcModel p = random_model(gen, n, m, ny);
    MpcOptions o;
    o.Np = 8 + trial % 7;
    o.Nu = 1 + trial % 4;
    o.wy = VectorXd::LinSpaced(ny, 1.0, 2.0);
    o.wu = VectorXd::Constant(m, 0.05);
    o.wdu = VectorXd::LinSpaced(m, 0.1, 0.3);
    o.disturbance = MpcDisturbance::none;
    Mpc mpc(p, o);
    const VectorXd x0 = random_matrix(gen, n, 1);
    const VectorXd u0 = random_matrix(gen, m, 1);
    const VectorXd r = random_matrix(gen, ny, 1);
    mpc.reset(x0, u0);
    const VectorXd u = mpc.step(p.C * x0, r);

    const Eigen::Index Np = o.Np, Nu = o.Nu, nz = Nu * m;
    auto plan = [&](const VectorXd& z) {
      MatrixXd U(m, Np);
      for (Eigen::Index j = 0; j < Np; ++j) U.col(j) = z.segment(std::min<Eigen::Index>(j, Nu - 1) * m, m);
      return U;
    };
    const VectorXd y0 = simulate(p, x0, plan(VectorXd::Zero(nz)));
    const Eigen::Index rows = ny * Np + m * Np + m * Nu;
    MatrixXd Als = MatrixXd::Zero(rows, nz);
    VectorXd bls = VectorXd::Zero(rows);
    for (Eigen::Index i = 0; i < nz; ++i) {
      VectorXd e = VectorXd::Zero(nz);
      e(i) = 1.0;
      const VectorXd dy = simulate(p, x0, plan(e)) - y0;
      for (Eigen::Index j = 0; j < Np; ++j) Als.block(j * ny, i, ny, 1) = o.wy.cwiseSqrt().cwiseProduct(dy.segment(j * ny, ny));
      const MatrixXd Ue = plan(e);
      for (Eigen::Index j = 0; j < Np; ++j) Als.block(ny * Np + j * m, i, m, 1) = o.wu.cwiseSqrt().cwiseProduct(Ue.col(j));
      for (Eigen::Index l = 0; l < Nu; ++l) {
        const VectorXd du = Ue.col(l) - (l == 0 ? VectorXd::Zero(m) : VectorXd(Ue.col(l - 1)));
        Als.block(ny * Np + m * Np + l * m, i, m, 1) = o.wdu.cwiseSqrt().cwiseProduct(du);
      }
    }
    for (Eigen::Index j = 0; j < Np; ++j) bls.segment(j * ny, ny) = o.wy.cwiseSqrt().cwiseProduct(r - y0.segment(j * ny, ny));
    bls.segment(ny * Np + m * Np, m) = o.wdu.cwiseSqrt().cwiseProduct(u0);
    const VectorXd z = Als.colPivHouseholderQr().solve(bls);
    EXPECT_LT((u - z.head(m)).norm(), 1e-8 * (1.0 + z.norm())) << "trial " << trial;
    EXPECT_EQ(mpc.status().status, MpcSolveStatus::converged);
  }
}

MpcOptions bounded_options(Eigen::Index m) {
  MpcOptions o;
  o.Np = 40;
  o.Nu = 10;
  o.wy = VectorXd::Ones(2);
  o.wdu = VectorXd::Constant(m, 0.05);
  o.u_min = VectorXd::Constant(m, -1.0);
  o.u_max = VectorXd::Constant(m, 1.0);
  o.du_min = VectorXd::Constant(m, -0.2);
  o.du_max = VectorXd::Constant(m, 0.2);
  return o;
}

// Closed loop on the model with a square-wave reference: step() allocates nothing (neither
// operator new nor malloc on the QP path; no operator new on NLopt's) while the hard constraints
// hold and the input is finite.
TEST(Mpc, StepAllocatesNothingOutsideNloptAndKeepsTheHardConstraints) {
  std::mt19937 gen(3);
  const MpcModel p = random_model(gen, 30, 2, 2);
  for (int variant = 0; variant < 6; ++variant) {
    const bool rate = variant % 3 > 0;
    const bool qp = variant >= 3;  // the active-set QP, otherwise NLopt
    MpcOptions o = bounded_options(2);
    if (!rate) o.du_min = o.du_max = VectorXd();
    if (variant % 3 == 2) o.y_max = VectorXd::Constant(2, 2.0);  // soft output bounds
    o.solver = qp ? MpcSolver::active_set : MpcSolver::nlopt;
    Mpc mpc(p, o);
    VectorXd x = VectorXd::Zero(30), xn(30), u_last = VectorXd::Zero(2), y(2), r(2);
    int nlopt_calls = 0, qp_calls = 0;
    const long long before = fracpp_test::allocations(), new_before = fracpp_test::new_calls();
    for (int k = 0; k < 200; ++k) {
      y.noalias() = p.C * x;
      r(0) = (k / 50) % 2 ? 20.0 : -20.0;
      r(1) = 0.5;
      const VectorXd& u = mpc.step(y, r);
      xn.noalias() = p.A * x;
      xn.noalias() += p.B * u;
      x.swap(xn);
      if (mpc.status().nlopt_result != 0) ++nlopt_calls;
      if (mpc.status().active_set) ++qp_calls;
      ASSERT_TRUE(u.allFinite());
      EXPECT_LE((u.array().abs() - 1.0).maxCoeff(), 1e-12);
      if (rate) {
        EXPECT_LE(((u - u_last).array().abs() - 0.2).maxCoeff(), 1e-12) << k;
      }
      u_last = u;
    }
    // NLopt's C code mallocs its work arrays inside nlopt_optimize: only C++ allocations are
    // absent there; the QP path allocates nothing at all.
    EXPECT_EQ(fracpp_test::new_calls() - new_before, 0) << "variant " << variant;
    if (qp) {
      EXPECT_EQ(fracpp_test::allocations() - before, 0) << "variant " << variant;
    } else {
      EXPECT_GT(fracpp_test::allocations() - before, 0) << "variant " << variant << " (the counter sees NLopt's mallocs)";
    }
    EXPECT_GT(qp ? qp_calls : nlopt_calls, 100) << "variant " << variant;
    EXPECT_EQ(qp ? nlopt_calls : qp_calls, 0) << "variant " << variant;
  }
}

// A constant output disturbance and a plant with a 30 % gain error: zero steady-state error.
TEST(Mpc, OffsetFreeUnderOutputDisturbanceAndGainMismatch) {
  std::mt19937 gen(11);
  const MpcModel model = random_model(gen, 6, 2, 2, 0.8);
  for (int kind = 0; kind < 2; ++kind) {
    MpcModel plant = model;
    VectorXd dist = VectorXd::Zero(2);
    if (kind == 0) {
      dist << 0.7, -0.4;
    } else {
      plant.B *= 1.3;
    }
    MpcOptions o;
    o.Np = 20;
    o.Nu = 3;
    o.u_min = VectorXd::Constant(2, -50.0);
    o.u_max = VectorXd::Constant(2, 50.0);
    Mpc mpc(model, o);
    VectorXd x = VectorXd::Zero(6), r(2);
    r << 1.0, -0.5;
    VectorXd y(2);
    for (int k = 0; k < 400; ++k) {
      y = plant.C * x + dist;
      const VectorXd& u = mpc.step(y, r);
      x = plant.A * x + plant.B * u;
    }
    EXPECT_LT((plant.C * x + dist - r).cwiseAbs().maxCoeff(), 1e-8) << "kind " << kind;
  }
}

TEST(Mpc, TinyTimeBudgetReturnsAFeasibleInputAndSaysSo) {
  std::mt19937 gen(5);
  const MpcModel p = random_model(gen, 30, 2, 2);
  MpcOptions o = bounded_options(2);
  o.time_budget = 1e-9;
  Mpc mpc(p, o);
  VectorXd r(2);
  r << 5.0, -5.0;
  const VectorXd u = mpc.step(VectorXd::Zero(2), r);
  EXPECT_EQ(mpc.status().status, MpcSolveStatus::time_budget);
  EXPECT_FALSE(mpc.status().success);
  EXPECT_TRUE(u.allFinite());
  EXPECT_LE(mpc.status().constraint_violation, 0.0);
  EXPECT_LE(u.cwiseAbs().maxCoeff(), 0.2);  // the first move from u = 0 is rate limited
}

TEST(Mpc, NonFiniteMeasurementOrReferenceNeverGivesANanInput) {
  std::mt19937 gen(9);
  const MpcModel p = random_model(gen, 5, 2, 2);
  Mpc mpc(p, bounded_options(2));
  VectorXd r(2);
  r << 1.0, 1.0;
  mpc.step(VectorXd::Zero(2), r);
  VectorXd y(2);
  y << std::nan(""), 0.0;
  EXPECT_TRUE(mpc.step(y, r).allFinite());
  EXPECT_NE(std::string(mpc.status().message).find("non-finite measurement"), std::string::npos);
  r(1) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(mpc.step(VectorXd::Zero(2), r).allFinite());
  EXPECT_EQ(mpc.status().status, MpcSolveStatus::fallback);
}

void expect_invalid(const MpcModel& p, const MpcOptions& o, const std::string& name) {
  try {
    Mpc mpc(p, o);
    ADD_FAILURE() << "no exception for " << name;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

TEST(Mpc, BadInputNamesTheParameter) {
  std::mt19937 gen(1);
  const MpcModel p = random_model(gen, 4, 2, 2);
  MpcOptions o;
  o.Nu = 11;
  expect_invalid(p, o, "Nu");
  o.Nu = 0;
  expect_invalid(p, o, "Nu");
  o = MpcOptions();
  o.Np = 0;
  expect_invalid(p, o, "Np");
  o = MpcOptions();
  o.wy = VectorXd::Ones(3);
  expect_invalid(p, o, "wy");
  o.wy = -VectorXd::Ones(2);
  expect_invalid(p, o, "wy");
  o = MpcOptions();
  o.wdu = VectorXd::Zero(2);
  o.wy = VectorXd::Zero(2);
  expect_invalid(p, o, "Hessian");
  o = MpcOptions();
  o.u_min = VectorXd::Constant(2, 1.0);
  o.u_max = VectorXd::Constant(2, 0.0);
  expect_invalid(p, o, "u_min");
  o = MpcOptions();
  o.du_min = VectorXd::Constant(2, 0.1);
  expect_invalid(p, o, "du_min");
  o = MpcOptions();
  o.u_max = VectorXd::Constant(2, std::nan(""));
  expect_invalid(p, o, "u_max");
  o = MpcOptions();
  o.time_budget = 0.0;
  expect_invalid(p, o, "time_budget");
  MpcModel bad = p;
  bad.B = MatrixXd::Zero(5, 2);
  expect_invalid(bad, MpcOptions(), "B");
  // An input that reaches the outputs only after 6 samples (a delay line) and Np = 5.
  MpcModel delayed;
  delayed.A = MatrixXd::Zero(6, 6);
  delayed.A.diagonal(-1).setOnes();
  delayed.B = MatrixXd::Zero(6, 1);
  delayed.B(0, 0) = 1.0;
  delayed.C = MatrixXd::Zero(1, 6);
  delayed.C(0, 5) = 1.0;
  delayed.D = MatrixXd::Zero(1, 1);
  delayed.Ts = 1.0;
  o = MpcOptions();
  o.Np = 5;
  expect_invalid(delayed, o, "Np");
  o.Np = 6;
  EXPECT_NO_THROW(Mpc(delayed, o));
  Mpc mpc(p, MpcOptions());
  EXPECT_THROW(mpc.step(VectorXd::Zero(3), VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(mpc.step(VectorXd::Zero(2), MatrixXd::Zero(2, 3)), std::invalid_argument);
}

}  // namespace

namespace {
TEST(Mpc, ActiveSetNeedsTheLinearInputMap) {
  std::mt19937 gen(2);
  MpcModel p = random_model(gen, 4, 4, 2);  // 4 model inputs: 2 controller inputs, split by sign
  p.input_map = MpcInputMap::split_sign;
  MpcOptions o;
  o.solver = MpcSolver::active_set;
  expect_invalid(p, o, "solver");
}
}  // namespace

namespace {
// A block-diagonal model of 64 states (8 blocks of 8: an eighth of A nonzero), so Mpc takes its
// sparse products: the state update is checked against a dense product here, the inputs against
// a controller on the same model in dense coordinates x' = T x (T orthogonal, T A T' dense: the
// dense path, the same input-output map), and the steps (active-set QP with rate and soft
// bounds) allocate nothing.
TEST(Mpc, SparseModelPathMatchesDenseProductsWithoutAllocating) {
  std::mt19937 gen(17);
  const Eigen::Index nb = 8, bs = 8, n = nb * bs;
  MpcModel p;
  p.A = MatrixXd::Zero(n, n);
  for (Eigen::Index k = 0; k < nb; ++k) {
    MatrixXd blk = random_matrix(gen, bs, bs);
    blk *= 0.9 / Eigen::EigenSolver<MatrixXd>(blk).eigenvalues().cwiseAbs().maxCoeff();
    p.A.block(k * bs, k * bs, bs, bs) = blk;
  }
  p.B = random_matrix(gen, n, 2);
  p.C = MatrixXd::Zero(2, n);
  // Each output sees one block, so F = [C A; ..; C A^Np] is sparse too (an eighth nonzero).
  p.C.block(0, 0, 1, bs) = random_matrix(gen, 1, bs);
  p.C.block(1, bs, 1, bs) = random_matrix(gen, 1, bs);
  p.D = MatrixXd::Zero(2, 2);
  p.Ts = 0.1;
  MpcOptions o = bounded_options(2);
  o.y_max = VectorXd::Constant(2, 3.0);
  o.disturbance = MpcDisturbance::none;
  Mpc mpc(p, o);
  const MatrixXd T = random_matrix(gen, n, n).householderQr().householderQ();
  MpcModel pd = p;
  pd.A = T * p.A * T.transpose();
  pd.B = T * p.B;
  pd.C = p.C * T.transpose();
  Mpc dense(pd, o);
  VectorXd x = VectorXd::Zero(n), r(2), expected(n);
  long long allocations = 0;
  int qp_steps = 0;
  for (int k = 0; k < 60; ++k) {
    r << ((k / 20) % 2 ? 4.0 : -4.0), 1.0;
    const VectorXd xs = mpc.state();
    const VectorXd y = p.C * x;
    const long long before = fracpp_test::allocations();
    const VectorXd& u = mpc.step(y, r);
    allocations += fracpp_test::allocations() - before;
    qp_steps += mpc.status().active_set;
    EXPECT_TRUE(mpc.status().success) << mpc.status().message;
    const VectorXd ud = dense.step(p.C * x, r);
    EXPECT_LE((u - ud).cwiseAbs().maxCoeff(), 1e-8) << k;
    expected = p.A * xs + p.B * u;
    EXPECT_LE((mpc.state() - expected).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + expected.cwiseAbs().maxCoeff()));
    x = expected;
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(qp_steps, 10);
}
}  // namespace
