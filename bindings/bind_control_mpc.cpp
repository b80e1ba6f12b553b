#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <limits>
#include <stdexcept>
#include <string>

#include "bind.hpp"
#include "fracpp/control/mpc.hpp"
#include "fracpp/control/qp.hpp"

namespace py = pybind11;

namespace fracpp::bindings {

namespace {

control::MpcInputMap parse_input_map(const std::string& s) {
  if (s == "linear") return control::MpcInputMap::linear;
  if (s == "split_sign") return control::MpcInputMap::split_sign;
  throw std::invalid_argument("input_map must be 'linear' or 'split_sign', got '" + s + "'");
}

control::MpcDisturbance parse_disturbance(const std::string& s) {
  if (s == "constant_output") return control::MpcDisturbance::constant_output;
  if (s == "none") return control::MpcDisturbance::none;
  throw std::invalid_argument("disturbance must be 'constant_output' or 'none', got '" + s + "'");
}

control::MpcBoundSolver parse_bound_solver(const std::string& s) {
  if (s == "lbfgs") return control::MpcBoundSolver::lbfgs;
  if (s == "ccsaq") return control::MpcBoundSolver::ccsaq;
  throw std::invalid_argument("bound_solver must be 'lbfgs' or 'ccsaq', got '" + s + "'");
}

control::MpcSolver parse_solver(const std::string& s) {
  if (s == "auto") return control::MpcSolver::automatic;
  if (s == "active_set") return control::MpcSolver::active_set;
  if (s == "nlopt") return control::MpcSolver::nlopt;
  throw std::invalid_argument("solver must be 'auto', 'active_set' or 'nlopt', got '" + s + "'");
}

}  // namespace

void bind_control_mpc(py::module_& m) {
  using namespace control;
  const double inf = std::numeric_limits<double>::infinity();
  py::enum_<MpcSolveStatus>(m, "MpcSolveStatus", "Outcome of an Mpc step's solve.")
      .value("converged", MpcSolveStatus::converged)
      .value("iteration_limit", MpcSolveStatus::iteration_limit)
      .value("time_budget", MpcSolveStatus::time_budget)
      .value("roundoff_limited", MpcSolveStatus::roundoff_limited)
      .value("fallback", MpcSolveStatus::fallback)
      .value("not_solved", MpcSolveStatus::not_solved);

  py::enum_<DenseQpStatus>(m, "DenseQpStatus", "Outcome of a dense QP solve (Goldfarb-Idnani).")
      .value("optimal", DenseQpStatus::optimal)
      .value("infeasible", DenseQpStatus::infeasible)
      .value("iteration_limit", DenseQpStatus::iteration_limit)
      .value("time_limit", DenseQpStatus::time_limit)
      .value("not_solved", DenseQpStatus::not_solved);

  py::class_<DenseQpResult>(m, "DenseQpResult", "Result of dense_qp_solve.")
      .def_readonly("success", &DenseQpResult::success)
      .def_readonly("status", &DenseQpResult::status)
      .def_readonly("iterations", &DenseQpResult::iterations)
      .def_readonly("objective", &DenseQpResult::objective)
      .def_readonly("x", &DenseQpResult::x)
      .def_readonly("multipliers", &DenseQpResult::multipliers)
      .def_readonly("bound_multipliers", &DenseQpResult::bound_multipliers)
      .def_readonly("active", &DenseQpResult::active)
      .def_property_readonly("message", [](const DenseQpResult& r) { return std::string(r.message); });

  m.def(
      "dense_qp_solve",
      [](const Eigen::MatrixXd& H, const Eigen::VectorXd& f, const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
         const Eigen::VectorXd& lb, const Eigen::VectorXd& ub, int max_iterations) {
        DenseQpOptions o;
        o.max_iterations = max_iterations;
        const Eigen::MatrixXd Am = A.size() == 0 ? Eigen::MatrixXd(0, H.cols()) : A;
        DenseQp qp(H, Am, o);
        return qp.solve(f, b, lb, ub);
      },
      py::arg("H"), py::arg("f"), py::arg("A"), py::arg("b"), py::arg("lb") = Eigen::VectorXd(),
      py::arg("ub") = Eigen::VectorXd(), py::arg("max_iterations") = 1000,
      "min 1/2 x'Hx + f'x s.t. A x <= b, lb <= x <= ub by control::DenseQp (Goldfarb-Idnani 1983); "
      "A may be empty (0 rows), lb/ub empty = none.");

  py::class_<MpcStatus>(m, "MpcStatus", "Status of the last Mpc step.")
      .def_readonly("success", &MpcStatus::success)
      .def_readonly("status", &MpcStatus::status)
      .def_readonly("iterations", &MpcStatus::iterations)
      .def_readonly("cost", &MpcStatus::cost)
      .def_readonly("constraint_violation", &MpcStatus::constraint_violation)
      .def_readonly("output_violation", &MpcStatus::output_violation)
      .def_readonly("solve_time", &MpcStatus::solve_time)
      .def_readonly("nlopt_result", &MpcStatus::nlopt_result)
      .def_readonly("active_set", &MpcStatus::active_set)
      .def_property_readonly("message", [](const MpcStatus& s) { return std::string(s.message); })
      .def("__repr__", [](const MpcStatus& s) {
        return "MpcStatus(success=" + std::string(s.success ? "True" : "False") +
               ", status=" + std::to_string(static_cast<int>(s.status)) + ", iterations=" + std::to_string(s.iterations) +
               ", cost=" + std::to_string(s.cost) + ", solve_time=" + std::to_string(s.solve_time) + ", message='" +
               s.message + "')";
      });

  py::class_<Mpc>(m, "Mpc", "Model predictive controller (private; use fracpp.control.Mpc).")
      .def(py::init([](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                       const Eigen::MatrixXd& D, double Ts, const std::string& input_map, int Np, int Nu,
                       const Eigen::VectorXd& wy, const Eigen::VectorXd& wu, const Eigen::VectorXd& wdu,
                       const Eigen::VectorXd& u_target, const Eigen::VectorXd& u_min, const Eigen::VectorXd& u_max,
                       const Eigen::VectorXd& du_min, const Eigen::VectorXd& du_max, const Eigen::VectorXd& y_min,
                       const Eigen::VectorXd& y_max, double slack_weight, const std::string& disturbance,
                       const std::string& bound_solver, double time_budget, int max_iterations, double tolerance,
                       const std::string& solver, double slack_linear_weight) {
             MpcModel model;
             model.A = A;
             model.B = B;
             model.C = C;
             model.D = D;
             model.Ts = Ts;
             model.input_map = parse_input_map(input_map);
             MpcOptions o;
             o.Np = Np;
             o.Nu = Nu;
             o.wy = wy;
             o.wu = wu;
             o.wdu = wdu;
             o.u_target = u_target;
             o.u_min = u_min;
             o.u_max = u_max;
             o.du_min = du_min;
             o.du_max = du_max;
             o.y_min = y_min;
             o.y_max = y_max;
             o.slack_weight = slack_weight;
             o.disturbance = parse_disturbance(disturbance);
             o.bound_solver = parse_bound_solver(bound_solver);
             o.time_budget = time_budget;
             o.max_iterations = max_iterations;
             o.tolerance = tolerance;
             o.solver = parse_solver(solver);
             o.slack_linear_weight = slack_linear_weight;
             return new Mpc(model, o);
           }),
           py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"), py::arg("Ts"), py::arg("input_map") = "linear",
           py::arg("Np") = 10, py::arg("Nu") = 2, py::arg("wy") = Eigen::VectorXd(), py::arg("wu") = Eigen::VectorXd(),
           py::arg("wdu") = Eigen::VectorXd(), py::arg("u_target") = Eigen::VectorXd(),
           py::arg("u_min") = Eigen::VectorXd(), py::arg("u_max") = Eigen::VectorXd(),
           py::arg("du_min") = Eigen::VectorXd(), py::arg("du_max") = Eigen::VectorXd(),
           py::arg("y_min") = Eigen::VectorXd(), py::arg("y_max") = Eigen::VectorXd(), py::arg("slack_weight") = 1e4,
           py::arg("disturbance") = "constant_output", py::arg("bound_solver") = "lbfgs", py::arg("time_budget") = inf,
           py::arg("max_iterations") = 2000, py::arg("tolerance") = 1e-12, py::arg("solver") = "auto",
           py::arg("slack_linear_weight") = 0.0)
      .def(
          "step",
          [](Mpc& c, const Eigen::Ref<const Eigen::VectorXd>& y, const Eigen::Ref<const Eigen::MatrixXd>& r) {
            Eigen::VectorXd u;
            {
              py::gil_scoped_release release;
              u = c.step(y, r);
            }
            return u;
          },
          py::arg("y_measured"), py::arg("reference"))
      .def(
          "run_plant",
          [](Mpc& c, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
             const Eigen::MatrixXd& D, const std::string& input_map, const Eigen::VectorXd& x0,
             const Eigen::MatrixXd& reference, const Eigen::MatrixXd& disturbance) {
            // Closed loop on a discrete plant (the same conventions as the prediction model):
            // y(k) = C x(k) + D v(u(k-1)) + disturbance(:, k), u(k) = step(y(k), r(:, k)),
            // x(k+1) = A x(k) + B v(u(k)). reference / disturbance: ny x steps (or ny x 1 held).
            MpcModel plant;
            plant.A = A;
            plant.B = B;
            plant.C = C;
            plant.D = D;
            plant.Ts = c.model().Ts;
            plant.input_map = parse_input_map(input_map);
            plant.validate();
            const Eigen::Index ny = c.n_outputs(), m = c.n_inputs();
            if (plant.C.rows() != ny || plant.n_inputs() != m) {
              throw std::invalid_argument("plant must have the controller's inputs and outputs");
            }
            if (x0.size() != plant.A.rows()) throw std::invalid_argument("x0 must have the plant's states");
            if (reference.rows() != ny || disturbance.rows() != ny) {
              throw std::invalid_argument("reference and disturbance must have n_outputs rows");
            }
            const Eigen::Index steps = reference.cols();
            if (disturbance.cols() != 1 && disturbance.cols() != steps) {
              throw std::invalid_argument("disturbance must have 1 or steps columns");
            }
            Eigen::MatrixXd Y(ny, steps), U(m, steps);
            Eigen::VectorXd x = x0, v(plant.B.cols()), vprev = Eigen::VectorXd::Zero(plant.B.cols());
            auto map = [&](const Eigen::VectorXd& u, Eigen::VectorXd& out) {
              if (plant.input_map == MpcInputMap::linear) {
                out = u;
              } else {
                out.head(m) = u.cwiseMax(0.0);
                out.tail(m) = u.cwiseMin(0.0);
              }
            };
            map(c.last_input(), vprev);
            {
              py::gil_scoped_release release;
              for (Eigen::Index k = 0; k < steps; ++k) {
                Y.col(k) = plant.C * x + plant.D * vprev + disturbance.col(disturbance.cols() == 1 ? 0 : k);
                U.col(k) = c.step(Y.col(k), reference.col(k));
                map(U.col(k), v);
                x = plant.A * x + plant.B * v;
                vprev = v;
              }
            }
            return py::make_tuple(Y, U);
          },
          py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"), py::arg("input_map"), py::arg("x0"),
          py::arg("reference"), py::arg("disturbance"))
      .def(
          "reset",
          [](Mpc& c, const Eigen::VectorXd& x0, const Eigen::VectorXd& u0) { c.reset(x0, u0); },
          py::arg("x0") = Eigen::VectorXd(), py::arg("u0") = Eigen::VectorXd())
      .def_property_readonly("status", [](const Mpc& c) { return c.status(); })
      .def("predicted_outputs", &Mpc::predicted_outputs)
      .def("planned_inputs", &Mpc::planned_inputs)
      .def_property_readonly("state", &Mpc::state)
      .def_property_readonly("disturbance", &Mpc::disturbance)
      .def_property_readonly("last_input", &Mpc::last_input)
      .def_property_readonly("n_inputs", &Mpc::n_inputs)
      .def_property_readonly("n_outputs", &Mpc::n_outputs)
      .def_property_readonly("n_variables", &Mpc::n_variables);
}

}  // namespace fracpp::bindings
