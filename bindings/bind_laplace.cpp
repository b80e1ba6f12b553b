#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>

#include "bind.hpp"
#include "fracpp/lti/laplace.hpp"

namespace py = pybind11;

namespace fracpp::bindings {
namespace {

InverseLaplaceMethod parse_method(const std::string& m) {
  if (m == "talbot") return InverseLaplaceMethod::talbot;
  if (m == "dehoog") return InverseLaplaceMethod::dehoog;
  throw std::invalid_argument("method must be 'talbot' or 'dehoog', got '" + m + "'");
}

}  // namespace

void bind_laplace(py::module_& m) {
  py::enum_<InverseLaplaceMethod>(m, "InverseLaplaceMethod")
      .value("talbot", InverseLaplaceMethod::talbot)
      .value("dehoog", InverseLaplaceMethod::dehoog);
  py::class_<InverseLaplaceResult>(m, "InverseLaplaceResult",
                                   "Samples f(t) of an inverse Laplace transform with per-sample error estimates; "
                                   "poles: those whose principal parts were subtracted (talbot).")
      .def_readonly("t", &InverseLaplaceResult::t)
      .def_readonly("f", &InverseLaplaceResult::f)
      .def_readonly("error_estimate", &InverseLaplaceResult::error_estimate)
      .def_readonly("success", &InverseLaplaceResult::success)
      .def_readonly("message", &InverseLaplaceResult::message)
      .def_readonly("method", &InverseLaplaceResult::method)
      .def_readonly("nodes", &InverseLaplaceResult::nodes)
      .def_readonly("poles", &InverseLaplaceResult::poles);
  m.def(
      "invert_laplace_fo",
      [](const Eigen::VectorXd& num_coef, const Eigen::VectorXd& num_exp, const Eigen::VectorXd& den_coef,
         const Eigen::VectorXd& den_exp, int s_power, const Eigen::VectorXd& t, const std::string& method, int nodes,
         double abscissa, double tol) {
        const FoRational F(num_coef, num_exp, den_coef, den_exp, s_power);
        InverseLaplaceOptions o;
        o.nodes = nodes;
        o.abscissa = abscissa;
        o.tol = tol;
        InverseLaplaceResult r;
        {
          py::gil_scoped_release release;
          r = invert_laplace(F, t, parse_method(method), o);
        }
        return r;
      },
      py::arg("num_coef"), py::arg("num_exp"), py::arg("den_coef"), py::arg("den_exp"), py::arg("s_power"),
      py::arg("t"), py::arg("method") = "talbot", py::arg("nodes") = 0, py::arg("abscissa") = 0.0,
      py::arg("tol") = 1e-8,
      "Inverse Laplace transform of sum b s^beta / (s^k sum a s^alpha) at t >= 0.");
  m.def(
      "talbot_contour",
      [](const Eigen::VectorXd& t, int nodes, double mu_scale) {
        const TalbotContour c = talbot_contour(t, nodes, mu_scale);
        return py::make_tuple(c.nodes, c.weights);
      },
      py::arg("t"), py::arg("nodes") = 16, py::arg("mu_scale") = 1.0,
      "Nodes S and weights W (n_t x (nodes + 1)) with f(t_i) = Im sum_k W[i, k] F(S[i, k]).");
  m.def("first_sheet_poles", &first_sheet_poles, py::arg("den_coef"), py::arg("den_exp"),
        "Poles of 1 / sum a s^alpha on the first Riemann sheet.");
}

}  // namespace fracpp::bindings
