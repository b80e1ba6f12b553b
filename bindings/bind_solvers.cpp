#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>

#include "bind.hpp"
#include "py_fode_model.hpp"
#include "fracpp/solvers/fode.hpp"
#include "fracpp/solvers/linear.hpp"
#include "fracpp/solvers/model.hpp"
#include "fracpp/solvers/multiterm.hpp"

namespace py = pybind11;

namespace fracpp::bindings {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

FodeMethod parse_method(const std::string& s) {
  if (s == "pi-pc") return FodeMethod::PredictorCorrector;
  if (s == "pi-trapezoidal") return FodeMethod::ProductTrapezoidal;
  if (s == "flmm2" || s == "flmm2-bdf") return FodeMethod::Flmm2Bdf;
  if (s == "flmm2-trapezoidal") return FodeMethod::Flmm2Trapezoidal;
  throw py::value_error(
      "method must be one of 'pi-pc', 'pi-trapezoidal', 'flmm2', 'flmm2-trapezoidal', got '" +
      s + "'");
}

}  // namespace

void bind_solvers(py::module_& m) {
  py::class_<FodeResult>(m, "FodeResult", R"doc(Outcome of solve_fode; unpacks as ``t, y``.

t : (n_times,) grid points (the steps computed before a failure when ``success`` is False);
y : (n_states, n_times) solution; success : False when the solve stopped early (Newton not
converging, non-finite or diverging values); message : the reason, naming the step and time on
failure; status : 0 on success, -1 otherwise; nfev, njev : right-hand-side evaluations (finite
differences included) and Jacobian calls; newton_iterations, max_newton_iterations : Newton
iterations in total and in the worst step.)doc")
      .def_readonly("t", &FodeResult::t)
      .def_readonly("y", &FodeResult::y)
      .def_readonly("success", &FodeResult::success)
      .def_readonly("message", &FodeResult::message)
      .def_readonly("nfev", &FodeResult::nfev)
      .def_readonly("njev", &FodeResult::njev)
      .def_readonly("newton_iterations", &FodeResult::newton_iterations)
      .def_readonly("max_newton_iterations", &FodeResult::max_newton_iterations)
      .def_property_readonly("status", [](const FodeResult& r) { return r.success ? 0 : -1; })
      .def("__iter__", [](py::object self) { return py::iter(py::make_tuple(self.attr("t"), self.attr("y"))); })
      .def("__repr__", [](const FodeResult& r) {
        return "FodeResult(success=" + std::string(r.success ? "True" : "False") + ", message=" +
               py::repr(py::str(r.message)).cast<std::string>() + ", n_times=" + std::to_string(r.t.size()) +
               ", nfev=" + std::to_string(r.nfev) + ")";
      });

  py::class_<LinearFodeResult>(m, "LinearFodeResult", R"doc(Response of solve_linear_fode and linear_fode_exact;
unpacks as ``t, y``.

t (alias time) : (n_times,); x (alias states) : (n_states, n_times); y (alias outputs) :
(n_outputs, n_times), C x + D u; success; message.)doc")
      .def_readonly("t", &LinearFodeResult::t)
      .def_readonly("x", &LinearFodeResult::x)
      .def_readonly("y", &LinearFodeResult::y)
      .def_readonly("time", &LinearFodeResult::t)
      .def_readonly("states", &LinearFodeResult::x)
      .def_readonly("outputs", &LinearFodeResult::y)
      .def_readonly("success", &LinearFodeResult::success)
      .def_readonly("message", &LinearFodeResult::message)
      .def("__iter__", [](py::object self) { return py::iter(py::make_tuple(self.attr("t"), self.attr("y"))); })
      .def("__repr__", [](const LinearFodeResult& r) {
        return "LinearFodeResult(success=" + std::string(r.success ? "True" : "False") +
               ", n_times=" + std::to_string(r.t.size()) + ")";
      });

  py::class_<MultitermResult>(m, "MultitermResult",
                              "Solution of solve_multiterm; unpacks as ``t, y`` (both 1-D); success, message.")
      .def_readonly("t", &MultitermResult::t)
      .def_readonly("y", &MultitermResult::y)
      .def_readonly("success", &MultitermResult::success)
      .def_readonly("message", &MultitermResult::message)
      .def("__iter__", [](py::object self) { return py::iter(py::make_tuple(self.attr("t"), self.attr("y"))); })
      .def("__repr__", [](const MultitermResult& r) {
        return "MultitermResult(success=" + std::string(r.success ? "True" : "False") +
               ", n_times=" + std::to_string(r.t.size()) + ")";
      });

  m.def(
      "_solve_fode",
      [](py::object fun, py::object jac, py::tuple args, double t0, double t_end,
         const Eigen::MatrixXd& y0, const Eigen::VectorXd& alpha, double dt,
         const std::string& method, int corrector_iterations, int newton_max_iterations,
         double newton_tol) {
        if (alpha.size() != 1 && alpha.size() != y0.rows()) {
          throw py::value_error("alpha must be a scalar or have one order per state (" +
                                std::to_string(y0.rows()) + "), got " +
                                std::to_string(alpha.size()));
        }
        const Eigen::VectorXd a =
            alpha.size() == 1 ? Eigen::VectorXd::Constant(y0.rows(), alpha(0)) : alpha;
        PyFodeModel model(std::move(fun), a, /*pass_input=*/false, 0, std::move(jac), py::none(), -1,
                          std::move(args));
        FodeOptions o;
        o.method = parse_method(method);
        o.corrector_iterations = corrector_iterations;
        o.newton_max_iterations = newton_max_iterations;
        o.newton_tol = newton_tol;
        return solve_fode(model, t0, t_end, y0, dt, o);
      },
      py::arg("fun"), py::arg("jac"), py::arg("args"), py::arg("t0"), py::arg("t_end"),
      py::arg("y0"), py::arg("alpha"), py::arg("dt"), py::arg("method"),
      py::arg("corrector_iterations"), py::arg("newton_max_iterations"),
      py::arg("newton_tol"));

  m.def(
      "_solve_linear_fode",
      [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
         const Eigen::MatrixXd& d, const Eigen::VectorXd& alpha, double t0, double dt,
         Eigen::Index n_times, const Eigen::MatrixXd& u, const Eigen::MatrixXd& x0,
         const std::string& method) {
        const FodeMethod fm = parse_method(method);
        LinearFodeModel model(a, b, c, d, alpha);
        LinearFodeResult r;
        {
          py::gil_scoped_release release;
          r = solve_linear_fode(model, t0, dt, n_times, u, x0, fm);
        }
        return r;
      },
      py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"), py::arg("alpha"), py::arg("t0"),
      py::arg("dt"), py::arg("n_times"), py::arg("u"), py::arg("x0"), py::arg("method"));

  m.def(
      "_linear_fode_exact",
      [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
         const Eigen::MatrixXd& d, const Eigen::VectorXd& alpha, const Eigen::VectorXd& t,
         const Eigen::MatrixXd& u, const Eigen::MatrixXd& x0) {
        LinearFodeModel model(a, b, c, d, alpha);
        LinearFodeResult r;
        {
          py::gil_scoped_release release;
          r = linear_fode_exact(model, t, u, x0);
        }
        return r;
      },
      py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"), py::arg("alpha"), py::arg("t"),
      py::arg("u"), py::arg("x0"));

  m.def(
      "_solve_multiterm",
      [](const Eigen::VectorXd& coeffs, const Eigen::VectorXd& orders, const Eigen::VectorXd& rhs,
         double t0, double dt, const Eigen::VectorXd& initial) {
        MultitermResult r;
        {
          py::gil_scoped_release release;
          r = solve_multiterm(coeffs, orders, rhs, t0, dt, initial);
        }
        return r;
      },
      py::arg("coeffs"), py::arg("orders"), py::arg("rhs"), py::arg("t0"), py::arg("dt"),
      py::arg("initial"));

  m.def(
      "_fode_grid",
      [](double t0, double t_end, double dt) {
        if (!(t_end > t0)) throw py::value_error("t_span must be increasing");
        const Eigen::Index n = fode_steps(t0, t_end, dt);
        const double h = (t_end - t0) / static_cast<double>(n);
        Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n + 1, 0.0, static_cast<double>(n)) * h;
        t.array() += t0;
        return t;
      },
      py::arg("t0"), py::arg("t_end"), py::arg("dt"));
}

}  // namespace fracpp::bindings
