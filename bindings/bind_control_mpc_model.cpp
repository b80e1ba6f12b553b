#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>

#include "bind.hpp"
#include "fracpp/control/mpc_model.hpp"

namespace py = pybind11;

namespace fracpp::bindings {

namespace {

using control::MpcInputMap;
using control::MpcModel;
using control::MpcModelMethod;
using control::MpcModelOptions;
using control::MpcPredictorOptions;

MpcInputMap parse_input_map(const std::string& s) {
  if (s == "linear") return MpcInputMap::linear;
  if (s == "split_sign") return MpcInputMap::split_sign;
  throw std::invalid_argument("input_map must be 'linear' or 'split_sign', got '" + s + "'");
}

std::string input_map_name(MpcInputMap map) { return map == MpcInputMap::split_sign ? "split_sign" : "linear"; }

MpcPredictorOptions predictor_options(double tol, Eigen::Index window, double horizon_steps, int substeps) {
  MpcPredictorOptions o;
  o.tol = tol;
  o.window = window;
  o.horizon_steps = horizon_steps;
  o.substeps = substeps;
  return o;
}

MpcModelOptions model_options(const std::string& method, double tol, Eigen::Index window, double horizon_steps,
                              int substeps, double omega_b, double omega_h, int order) {
  MpcModelOptions o;
  if (method == "kernel") {
    o.method = MpcModelMethod::kernel;
  } else if (method == "oustaloup") {
    o.method = MpcModelMethod::oustaloup;
  } else if (method == "integer") {
    o.method = MpcModelMethod::integer;
  } else {
    throw std::invalid_argument("method must be 'kernel', 'oustaloup' or 'integer', got '" + method + "'");
  }
  o.predictor = predictor_options(tol, window, horizon_steps, substeps);
  o.omega_b = omega_b;
  o.omega_h = omega_h;
  o.order = order;
  return o;
}

}  // namespace

void bind_control_mpc_model(py::module_& m) {
  const MpcPredictorOptions dp;
  const MpcModelOptions dm;
  py::class_<MpcModel>(m, "MpcModel", "Discrete prediction model of the MPC (private; use fracpp.control.MpcModel).")
      .def(py::init([](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                       const Eigen::MatrixXd& d, double ts, const std::string& input_map, const std::string& description) {
             MpcModel model;
             model.A = a;
             model.B = b;
             model.C = c;
             model.D = d;
             model.Ts = ts;
             model.input_map = parse_input_map(input_map);
             model.description = description;
             model.validate();
             return model;
           }),
           py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"), py::arg("Ts"), py::arg("input_map") = "linear",
           py::arg("description") = "")
      .def_property_readonly("A", [](const MpcModel& s) { return Eigen::MatrixXd(s.A); })
      .def_property_readonly("B", [](const MpcModel& s) { return Eigen::MatrixXd(s.B); })
      .def_property_readonly("C", [](const MpcModel& s) { return Eigen::MatrixXd(s.C); })
      .def_property_readonly("D", [](const MpcModel& s) { return Eigen::MatrixXd(s.D); })
      .def_property_readonly("Ts", [](const MpcModel& s) { return s.Ts; })
      .def_property_readonly("input_map", [](const MpcModel& s) { return input_map_name(s.input_map); })
      .def_property_readonly("description", [](const MpcModel& s) { return s.description; })
      .def_property_readonly("n_states", &MpcModel::n_states)
      .def_property_readonly("n_inputs", &MpcModel::n_inputs)
      .def_property_readonly("n_outputs", &MpcModel::n_outputs)
      .def(
          "simulate",
          [](const MpcModel& s, const Eigen::MatrixXd& u, const Eigen::VectorXd& x0) {
            return control::simulate_mpc_model(s, u, x0);
          },
          py::arg("u"), py::arg("x0") = Eigen::VectorXd(), "Outputs (n_outputs x N) for inputs u (n_inputs x N).");

  m.def(
      "mpc_model_from_fode",
      [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c, const Eigen::MatrixXd& d,
         const Eigen::VectorXd& alpha, double ts, double tol, Eigen::Index window, double horizon_steps, int substeps) {
        const LinearFodeModel model(a, b, c, d, alpha);
        return control::mpc_model_from_fode(model, ts, predictor_options(tol, window, horizon_steps, substeps));
      },
      py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"), py::arg("alpha"), py::arg("Ts"), py::arg("tol") = dp.tol,
      py::arg("window") = dp.window, py::arg("horizon_steps") = dp.horizon_steps, py::arg("substeps") = dp.substeps);
  m.def(
      "mpc_model_from_tf_matrix",
      [](const mimo::TfMatrix& p, double ts, const std::string& method, double tol, Eigen::Index window,
         double horizon_steps, int substeps, double omega_b, double omega_h, int order) {
        return control::mpc_model_from_tf_matrix(
            p, ts, model_options(method, tol, window, horizon_steps, substeps, omega_b, omega_h, order));
      },
      py::arg("P"), py::arg("Ts"), py::arg("method") = "kernel", py::arg("tol") = dp.tol, py::arg("window") = dp.window,
      py::arg("horizon_steps") = dp.horizon_steps, py::arg("substeps") = dp.substeps, py::arg("omega_b") = dm.omega_b,
      py::arg("omega_h") = dm.omega_h, py::arg("order") = dm.order);
  m.def(
      "mpc_model_from_fotf",
      [](const Fotf& g, double ts, const std::string& method, double tol, Eigen::Index window, double horizon_steps,
         int substeps, double omega_b, double omega_h, int order) {
        return control::mpc_model_from_fotf(
            g, ts, model_options(method, tol, window, horizon_steps, substeps, omega_b, omega_h, order));
      },
      py::arg("G"), py::arg("Ts"), py::arg("method") = "kernel", py::arg("tol") = dp.tol, py::arg("window") = dp.window,
      py::arg("horizon_steps") = dp.horizon_steps, py::arg("substeps") = dp.substeps, py::arg("omega_b") = dm.omega_b,
      py::arg("omega_h") = dm.omega_h, py::arg("order") = dm.order);
  m.def(
      "mpc_model_switched",
      [](const mimo::TfMatrix& positive, const mimo::TfMatrix& negative, double ts, const std::string& method,
         double tol, Eigen::Index window, double horizon_steps, int substeps, double omega_b, double omega_h,
         int order) {
        return control::mpc_model_switched(
            positive, negative, ts, model_options(method, tol, window, horizon_steps, substeps, omega_b, omega_h, order));
      },
      py::arg("positive"), py::arg("negative"), py::arg("Ts"), py::arg("method") = "kernel", py::arg("tol") = dp.tol,
      py::arg("window") = dp.window, py::arg("horizon_steps") = dp.horizon_steps, py::arg("substeps") = dp.substeps,
      py::arg("omega_b") = dm.omega_b, py::arg("omega_h") = dm.omega_h, py::arg("order") = dm.order);
  m.def(
      "mpc_model_from_state_space",
      [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c, const Eigen::MatrixXd& d,
         double ts, bool continuous) {
        return continuous ? control::mpc_model_from_continuous_state_space(a, b, c, d, ts)
                          : control::mpc_model_from_state_space(a, b, c, d, ts);
      },
      py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"), py::arg("Ts"), py::arg("continuous") = false);
}

}  // namespace fracpp::bindings
