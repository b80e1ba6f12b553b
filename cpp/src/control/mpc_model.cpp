#include "fracpp/control/mpc_model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <variant>
#include <vector>

#include "fracpp/common/validate.hpp"
#include "fracpp/lti/element_filter.hpp"
#include "fracpp/lti/realization.hpp"
#include "fracpp/solvers/stepper.hpp"

namespace fracpp {
namespace control {

Eigen::Index MpcModel::n_inputs() const {
  return input_map == MpcInputMap::split_sign ? B.cols() / 2 : B.cols();
}

void MpcModel::validate() const {
  if (!(std::isfinite(Ts) && Ts > 0.0)) throw std::invalid_argument("MpcModel: Ts must be positive and finite");
  if (A.rows() != A.cols()) throw std::invalid_argument("MpcModel: A must be square");
  if (B.rows() != A.rows()) throw std::invalid_argument("MpcModel: B must have as many rows as A");
  if (C.cols() != A.rows()) throw std::invalid_argument("MpcModel: C must have as many columns as A");
  if (D.rows() != C.rows() || D.cols() != B.cols())
    throw std::invalid_argument("MpcModel: D must be n_outputs x (columns of B)");
  if (B.cols() == 0 || C.rows() == 0) throw std::invalid_argument("MpcModel: the model needs inputs and outputs");
  if (input_map == MpcInputMap::split_sign && B.cols() % 2 != 0)
    throw std::invalid_argument("MpcModel: a split_sign model needs 2m input columns (max(u,0) then min(u,0))");
  if (!A.allFinite() || !B.allFinite() || !C.allFinite() || !D.allFinite())
    throw std::invalid_argument("MpcModel: A, B, C, D must be finite");
}

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kPi = 3.14159265358979323846;

// A number as a description shows it (6 significant digits; errors use detail::format_double).
std::string shown(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// One input sample v_input(k - lag) entering a block's state (b) and the outputs (d).
struct Tap {
  Index input = 0;
  Index lag = 0;
  VectorXd b, d;
};

// x_b(k+1) = Phi x_b + sum b v(k - lag),  y += C x_b + sum d v(k - lag).
struct Block {
  MatrixXd phi, c;
  std::vector<Tap> taps;
};

// Whole samples M and the fraction phi of a delay L = (M + phi) Ts.
struct SampleDelay {
  Index whole = 0;
  double fraction = 0.0;
};

SampleDelay split_delay(double delay, double ts) {
  const double d = delay / ts;
  SampleDelay s;
  s.whole = static_cast<Index>(std::floor(d));
  s.fraction = d - static_cast<double>(s.whole);
  if (s.fraction < 1e-9) {
    s.fraction = 0.0;
  } else if (s.fraction > 1.0 - 1e-9) {
    s.whole += 1;
    s.fraction = 0.0;
  }
  return s;
}

void check_ts(double ts) {
  if (!(std::isfinite(ts) && ts > 0.0)) {
    throw std::invalid_argument("Ts must be positive and finite, got " + detail::format_double(ts));
  }
}

void check_predictor_options(const MpcPredictorOptions& o) {
  if (o.substeps < 1 || o.substeps > 1000) {
    throw std::invalid_argument("substeps must be in [1, 1000], got " + std::to_string(o.substeps));
  }
}

// Taps of a column driven by input `input` delayed by `delay`: weight_new on v(k - M), weight_old
// on v(k - M - 1) (absent without a fractional part).
void add_delayed_taps(std::vector<Tap>& taps, Index input, const SampleDelay& delay, const VectorXd& b_new,
                      const VectorXd& b_old, const VectorXd& d_new, const VectorXd& d_old) {
  taps.push_back({input, delay.whole, b_new, d_new});
  if (delay.fraction > 0.0) taps.push_back({input, delay.whole + 1, b_old, d_old});
}

// The bounded stepper's recurrence composed over `substeps` steps with the input held. `old_share`
// (i) is the share of step i (1-based) during which the delayed input still has its previous
// value; returns Phi and the two input maps (new value, old value).
void compose_substeps(const StepperRecurrence& rec, int substeps, double fraction, MatrixXd& phi,
                      MatrixXd& g_new, MatrixXd& g_old) {
  const Index n = rec.F.rows(), m = rec.G.cols();
  phi = MatrixXd::Identity(n, n);
  g_new.setZero(n, m);
  g_old.setZero(n, m);
  for (int i = 1; i <= substeps; ++i) {
    const double old_share = std::clamp(fraction * substeps - (i - 1), 0.0, 1.0);
    phi = rec.F * phi;
    g_new = rec.F * g_new + (1.0 - old_share) * rec.G;
    g_old = rec.F * g_old + old_share * rec.G;
  }
}

StepperRecurrence fode_recurrence(const LinearFodeModel& model, double ts, const MpcPredictorOptions& o) {
  check_predictor_options(o);
  StepperOptions so;
  so.memory = StepperMemory::bounded;
  so.tol = o.tol;
  so.window = o.window;
  so.horizon_steps = o.horizon_steps;
  const FractionalStepper stepper(std::make_shared<LinearFodeModel>(model), ts / o.substeps, so);
  return stepper.linear_recurrence();
}

// Exact ZOH of a continuous SISO-column model with the column's delay split at fraction phi.
void zoh_column(const MatrixXd& a, const VectorXd& b, double ts, double fraction, MatrixXd& phi, VectorXd& g_new,
                VectorXd& g_old) {
  const Index n = a.rows();
  auto integral = [&](double t, MatrixXd& e) {
    MatrixXd m = MatrixXd::Zero(n + 1, n + 1);
    m.topLeftCorner(n, n) = a * t;
    m.topRightCorner(n, 1) = b * t;
    const MatrixXd em = m.exp();
    e = em.topLeftCorner(n, n);
    return VectorXd(em.topRightCorner(n, 1));
  };
  MatrixXd e_full, e_new, e_old;
  integral(ts, e_full);
  phi = e_full;
  g_new = integral((1.0 - fraction) * ts, e_new);
  g_old = fraction > 0.0 ? VectorXd(e_new * integral(fraction * ts, e_old)) : VectorXd::Zero(n);
}

std::string element_label(const std::string& prefix, Index i, Index j) {
  return prefix + "(" + std::to_string(i) + ", " + std::to_string(j) + ")";
}

bool is_static(const Fotf& g) { return g.den_exponents().maxCoeff() == 0.0; }

void check_integer_orders(const Fotf& g, const std::string& label) {
  for (const VectorXd* e : {&g.num_exponents(), &g.den_exponents()}) {
    for (Index k = 0; k < e->size(); ++k) {
      if (std::abs((*e)(k) - std::round((*e)(k))) > 1e-12) {
        throw std::invalid_argument("method integer needs integer orders (alpha = 1 elements); " + label +
                                    " has the exponent " + detail::format_double((*e)(k)));
      }
    }
  }
}

// One term g (with its delay) from input j to output i of an n_outputs model, as a block.
Block element_block(const Fotf& g, Index i, Index input, Index n_outputs, double ts, const MpcModelOptions& o,
                    const std::string& label) {
  if (!g.is_proper()) throw std::invalid_argument(label + " is improper: " + g.to_string());
  const SampleDelay delay = split_delay(g.delay(), ts);
  const Fotf g0 = g.without_delay();
  Block block;
  VectorXd unit = VectorXd::Zero(n_outputs);
  unit(i) = 1.0;
  if (is_static(g0)) {
    block.phi.resize(0, 0);
    block.c.resize(n_outputs, 0);
    const VectorXd d = g0.dc_gain() * unit, none = VectorXd::Zero(n_outputs);
    // y(k) sees the delayed input held from t_k: v(k - M - 1) while the fraction lasts.
    add_delayed_taps(block.taps, input, delay, VectorXd(), VectorXd(), delay.fraction > 0.0 ? none : d, d);
    return block;
  }
  if (o.method == MpcModelMethod::kernel) {
    const CommensurateRealization r = commensurate_realization(g0);
    const LinearFodeModel model(r.A, r.B, r.C, r.D, r.alpha);
    const StepperRecurrence rec = fode_recurrence(model, ts, o.predictor);
    MatrixXd g_new, g_old;
    compose_substeps(rec, o.predictor.substeps, delay.fraction, block.phi, g_new, g_old);
    block.c = MatrixXd::Zero(n_outputs, block.phi.rows());
    block.c.row(i).head(r.C.cols()) = r.C.row(0);
    const VectorXd d = r.D(0, 0) * unit, none = VectorXd::Zero(n_outputs);
    add_delayed_taps(block.taps, input, delay, g_new.col(0), g_old.col(0), delay.fraction > 0.0 ? none : d, d);
    return block;
  }
  ElementFilterOptions eo;
  eo.omega_b = o.omega_b;
  eo.omega_h = o.omega_h;
  eo.order = o.order;
  if (o.method == MpcModelMethod::integer) {
    check_integer_orders(g0, label);
    // Integer powers are realized exactly; the band only scales the rational function in s / omega_0.
    eo.omega_b = 1e-3 * kPi / ts;
    eo.omega_h = 0.1 * kPi / ts;
  }
  eo.method = FractionalApprox::oustaloup;
  const StateSpace ss = realize_element(g0, ts, eo).zpk.to_state_space();
  VectorXd g_new, g_old;
  zoh_column(ss.A, ss.B.col(0), ts, delay.fraction, block.phi, g_new, g_old);
  block.c = MatrixXd::Zero(n_outputs, ss.A.rows());
  block.c.row(i) = ss.C.row(0);
  const VectorXd d = ss.D(0, 0) * unit, none = VectorXd::Zero(n_outputs);
  add_delayed_taps(block.taps, input, delay, g_new, g_old, delay.fraction > 0.0 ? none : d, d);
  return block;
}

void add_matrix_blocks(const mimo::TfMatrix& p, Index input0, double ts, const MpcModelOptions& o,
                       const std::string& prefix, std::vector<Block>& blocks) {
  for (Index i = 0; i < p.noutputs(); ++i) {
    for (Index j = 0; j < p.ninputs(); ++j) {
      const Siso& s = p(i, j);
      const std::string label = element_label(prefix, i, j);
      const std::vector<Fotf> terms =
          std::holds_alternative<Fotf>(s) ? std::vector<Fotf>{std::get<Fotf>(s)} : std::get<FotfSum>(s).terms();
      for (const Fotf& g : terms) {
        if (g.is_zero()) continue;
        blocks.push_back(element_block(g, i, input0 + j, p.noutputs(), ts, o, label));
      }
    }
  }
}

// Stacks the blocks and one delay line per input (v(k-1) .. v(k-lag_max)).
MpcModel assemble(const std::vector<Block>& blocks, Index n_v, Index n_y, double ts, MpcInputMap map,
                  std::string description) {
  std::vector<Index> lines(static_cast<std::size_t>(n_v), 0), line0(static_cast<std::size_t>(n_v), 0);
  Index n = 0;
  for (const Block& b : blocks) {
    n += b.phi.rows();
    for (const Tap& t : b.taps) lines[static_cast<std::size_t>(t.input)] = std::max(lines[static_cast<std::size_t>(t.input)], t.lag);
  }
  for (Index j = 0; j < n_v; ++j) {
    line0[static_cast<std::size_t>(j)] = n;
    n += lines[static_cast<std::size_t>(j)];
  }
  MpcModel m;
  m.A.setZero(n, n);
  m.B.setZero(n, n_v);
  m.C.setZero(n_y, n);
  m.D.setZero(n_y, n_v);
  m.Ts = ts;
  m.input_map = map;
  m.description = std::move(description);
  Index off = 0;
  for (const Block& b : blocks) {
    const Index nb = b.phi.rows();
    m.A.block(off, off, nb, nb) = b.phi;
    m.C.middleCols(off, nb) += b.c;
    for (const Tap& t : b.taps) {
      if (t.lag == 0) {
        if (nb > 0) m.B.block(off, t.input, nb, 1) += t.b;
        m.D.col(t.input) += t.d;
      } else {
        const Index col = line0[static_cast<std::size_t>(t.input)] + t.lag - 1;
        if (nb > 0) m.A.block(off, col, nb, 1) += t.b;
        m.C.col(col) += t.d;
      }
    }
    off += nb;
  }
  for (Index j = 0; j < n_v; ++j) {
    const Index l0 = line0[static_cast<std::size_t>(j)], len = lines[static_cast<std::size_t>(j)];
    if (len == 0) continue;
    m.B(l0, j) = 1.0;
    for (Index k = 1; k < len; ++k) m.A(l0 + k, l0 + k - 1) = 1.0;
  }
  if (n == 0) {
    // A static model still needs a state for the controller's algebra: one decoupled zero state.
    m.A.setZero(1, 1);
    m.B.setZero(1, n_v);
    m.C.setZero(n_y, 1);
  }
  m.validate();
  return m;
}

const char* method_name(MpcModelMethod method) {
  switch (method) {
    case MpcModelMethod::kernel: return "kernel";
    case MpcModelMethod::oustaloup: return "oustaloup";
    case MpcModelMethod::integer: return "integer";
  }
  return "?";
}

std::string matrix_description(const char* what, const mimo::TfMatrix& p, double ts, const MpcModelOptions& o) {
  std::string s = std::string(what) + " " + std::to_string(p.noutputs()) + "x" + std::to_string(p.ninputs()) +
                  ", method " + method_name(o.method) + ", Ts = " + shown(ts);
  if (o.method == MpcModelMethod::kernel) {
    s += ", tol " + shown(o.predictor.tol) + ", window " + std::to_string(o.predictor.window) +
         ", substeps " + std::to_string(o.predictor.substeps);
  } else if (o.method == MpcModelMethod::oustaloup) {
    s += ", Oustaloup N = " + std::to_string(o.order);
  }
  return s;
}

void check_state_space_shapes(const Eigen::Ref<const MatrixXd>& a, const Eigen::Ref<const MatrixXd>& b,
                              const Eigen::Ref<const MatrixXd>& c, const Eigen::Ref<const MatrixXd>& d) {
  if (a.rows() != a.cols() || a.rows() == 0) throw std::invalid_argument("A must be a non-empty square matrix");
  if (b.rows() != a.rows()) throw std::invalid_argument("B must have as many rows as A");
  if (c.cols() != a.rows()) throw std::invalid_argument("C must have as many columns as A");
  if (d.rows() != c.rows() || d.cols() != b.cols()) throw std::invalid_argument("D must be (rows of C) x (columns of B)");
  if (!a.allFinite() || !b.allFinite() || !c.allFinite() || !d.allFinite()) {
    throw std::invalid_argument("A, B, C, D must be finite");
  }
}

}  // namespace

MpcModel mpc_model_from_fode(const LinearFodeModel& model, double Ts, const MpcPredictorOptions& options) {
  check_ts(Ts);
  const StepperRecurrence rec = fode_recurrence(model, Ts, options);
  Block block;
  MatrixXd g_new, g_old;
  compose_substeps(rec, options.substeps, 0.0, block.phi, g_new, g_old);
  block.c = MatrixXd::Zero(model.n_outputs(), block.phi.rows());
  block.c.leftCols(model.n_states()) = model.C();
  for (Index j = 0; j < model.n_inputs(); ++j) block.taps.push_back({j, 0, g_new.col(j), model.D().col(j)});
  return assemble({block}, model.n_inputs(), model.n_outputs(), Ts, MpcInputMap::linear,
                  "FO pseudo state space, " + std::to_string(model.n_states()) + " states, kernel predictor, Ts = " +
                      shown(Ts) + ", tol " + shown(options.tol) + ", window " +
                      std::to_string(options.window) + ", substeps " + std::to_string(options.substeps));
}

MpcModel mpc_model_from_tf_matrix(const mimo::TfMatrix& P, double Ts, const MpcModelOptions& options) {
  check_ts(Ts);
  if (options.method == MpcModelMethod::kernel) check_predictor_options(options.predictor);
  std::vector<Block> blocks;
  add_matrix_blocks(P, 0, Ts, options, "P", blocks);
  return assemble(blocks, P.ninputs(), P.noutputs(), Ts, MpcInputMap::linear,
                  matrix_description("TfMatrix", P, Ts, options));
}

MpcModel mpc_model_from_fotf(const Fotf& G, double Ts, const MpcModelOptions& options) {
  check_ts(Ts);
  if (options.method == MpcModelMethod::kernel) check_predictor_options(options.predictor);
  std::vector<Block> blocks;
  if (!G.is_zero()) blocks.push_back(element_block(G, 0, 0, 1, Ts, options, "G"));
  return assemble(blocks, 1, 1, Ts, MpcInputMap::linear, "Fotf " + G.to_string() + ", method " +
                                                            method_name(options.method) + ", Ts = " +
                                                            shown(Ts));
}

MpcModel mpc_model_switched(const mimo::TfMatrix& positive, const mimo::TfMatrix& negative, double Ts,
                            const MpcModelOptions& options) {
  check_ts(Ts);
  if (options.method == MpcModelMethod::kernel) check_predictor_options(options.predictor);
  if (positive.noutputs() != negative.noutputs() || positive.ninputs() != negative.ninputs()) {
    throw std::invalid_argument("positive and negative must have the same shape, got " +
                                std::to_string(positive.noutputs()) + "x" + std::to_string(positive.ninputs()) +
                                " and " + std::to_string(negative.noutputs()) + "x" +
                                std::to_string(negative.ninputs()));
  }
  std::vector<Block> blocks;
  add_matrix_blocks(positive, 0, Ts, options, "positive", blocks);
  add_matrix_blocks(negative, positive.ninputs(), Ts, options, "negative", blocks);
  return assemble(blocks, 2 * positive.ninputs(), positive.noutputs(), Ts, MpcInputMap::split_sign,
                  matrix_description("switched (u > 0: positive, u < 0: negative)", positive, Ts, options));
}

MpcModel mpc_model_from_state_space(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const MatrixXd>& B,
                                    const Eigen::Ref<const MatrixXd>& C, const Eigen::Ref<const MatrixXd>& D,
                                    double Ts) {
  check_ts(Ts);
  check_state_space_shapes(A, B, C, D);
  MpcModel m;
  m.A = A;
  m.B = B;
  m.C = C;
  m.D = D;
  m.Ts = Ts;
  m.description = "discrete state space, " + std::to_string(A.rows()) + " states, Ts = " + shown(Ts);
  m.validate();
  return m;
}

MpcModel mpc_model_from_continuous_state_space(const Eigen::Ref<const MatrixXd>& A,
                                               const Eigen::Ref<const MatrixXd>& B,
                                               const Eigen::Ref<const MatrixXd>& C,
                                               const Eigen::Ref<const MatrixXd>& D, double Ts) {
  check_ts(Ts);
  check_state_space_shapes(A, B, C, D);
  const Index n = A.rows(), m = B.cols();
  MatrixXd big = MatrixXd::Zero(n + m, n + m);
  big.topLeftCorner(n, n) = A * Ts;
  big.topRightCorner(n, m) = B * Ts;
  const MatrixXd e = big.exp();
  MpcModel model = mpc_model_from_state_space(e.topLeftCorner(n, n), e.topRightCorner(n, m), C, D, Ts);
  model.description = "continuous state space by exact ZOH, " + std::to_string(n) + " states, Ts = " +
                      shown(Ts);
  return model;
}

Eigen::MatrixXd simulate_mpc_model(const MpcModel& model, const Eigen::Ref<const Eigen::MatrixXd>& u,
                                   const Eigen::Ref<const Eigen::VectorXd>& x0) {
  model.validate();
  const Index m = model.n_inputs();
  if (u.rows() != m) {
    throw std::invalid_argument("u must have " + std::to_string(m) + " rows (inputs), got " + std::to_string(u.rows()));
  }
  if (!u.allFinite()) throw std::invalid_argument("u must be finite");
  if (x0.size() != 0 && x0.size() != model.n_states()) {
    throw std::invalid_argument("x0 must have " + std::to_string(model.n_states()) + " elements (or none), got " +
                                std::to_string(x0.size()));
  }
  VectorXd x = x0.size() == 0 ? VectorXd::Zero(model.n_states()) : VectorXd(x0);
  VectorXd v(model.B.cols());
  MatrixXd y(model.n_outputs(), u.cols());
  for (Index k = 0; k < u.cols(); ++k) {
    if (model.input_map == MpcInputMap::split_sign) {
      v.head(m) = u.col(k).cwiseMax(0.0);
      v.tail(m) = u.col(k).cwiseMin(0.0);
    } else {
      v = u.col(k);
    }
    y.col(k).noalias() = model.C * x + model.D * v;
    x = model.A * x + model.B * v;
  }
  return y;
}

}  // namespace control
}  // namespace fracpp
