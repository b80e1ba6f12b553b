#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "bind.hpp"
#include "fracpp/control/linearize.hpp"
#include "fracpp/solvers/stepper.hpp"

namespace py = pybind11;

namespace fracpp::bindings {

namespace {

using control::AffineFoSystem;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Copies a Python callable's result into `out` (rows x cols), checking its size; a (rows,) array
// is accepted for a one-column matrix. Runs with the GIL held (the maps are Python callables).
void copy_result(const py::object& result, Eigen::Ref<Eigen::MatrixXd> out, const char* name) {
  const Array a = Array::ensure(result);
  if (!a) throw std::invalid_argument(std::string(name) + " must return an array of numbers");
  const auto rows = out.rows(), cols = out.cols();
  if (a.size() != rows * cols || (a.ndim() == 2 && (a.shape(0) != rows || a.shape(1) != cols)) || a.ndim() > 2) {
    throw std::invalid_argument(std::string(name) + " must return shape (" + std::to_string(rows) + ", " +
                                std::to_string(cols) + "), got " + std::to_string(a.size()) + " values");
  }
  const double* d = a.data();
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) out(i, j) = d[i * cols + j];
}

py::array_t<double> as_array(const Eigen::Ref<const Eigen::VectorXd>& x) {
  py::array_t<double> a(x.size());
  std::copy(x.data(), x.data() + x.size(), a.mutable_data());
  return a;
}

AffineFoSystem python_system(py::object f, py::object g, py::object h, double alpha, Eigen::Index n, Eigen::Index p,
                             Eigen::Index m, py::object f_jac, py::object h_jac) {
  AffineFoSystem s;
  s.alpha = alpha;
  s.n_states = n;
  s.n_inputs = p;
  s.n_outputs = m;
  auto vec = [](py::object fun, const char* name) {
    return [fun, name](const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out) {
      Eigen::Map<Eigen::MatrixXd> o(out.data(), out.size(), 1);
      copy_result(fun(as_array(x)), o, name);
    };
  };
  auto mat = [](py::object fun, const char* name) {
    return [fun, name](const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::MatrixXd> out) {
      copy_result(fun(as_array(x)), out, name);
    };
  };
  s.f = vec(f, "f");
  s.g = mat(g, "g");
  s.h = vec(h, "h");
  if (!f_jac.is_none()) s.f_jacobian = mat(f_jac, "f_jacobian");
  if (!h_jac.is_none()) s.h_jacobian = mat(h_jac, "h_jacobian");
  return s;
}

}  // namespace

void bind_control_linearize(py::module_& m) {
  using namespace control;
  py::class_<AffineFoSystem>(m, "AffineFoSystem",
                             "D^alpha x = f(x) + G(x) u, y = h(x) with Python maps (private; use "
                             "fracpp.control.affine_fo_system).")
      .def(py::init(&python_system), py::arg("f"), py::arg("g"), py::arg("h"), py::arg("alpha"), py::arg("n_states"),
           py::arg("n_inputs"), py::arg("n_outputs"), py::arg("f_jacobian") = py::none(),
           py::arg("h_jacobian") = py::none())
      .def_readonly("alpha", &AffineFoSystem::alpha)
      .def_readonly("n_states", &AffineFoSystem::n_states)
      .def_readonly("n_inputs", &AffineFoSystem::n_inputs)
      .def_readonly("n_outputs", &AffineFoSystem::n_outputs);
  m.def("chuck_heater_system", &chuck_heater_system);

  py::class_<JacobianLinearization>(m, "JacobianLinearization", "Jacobian linearization (eqs. 3.88-3.89).")
      .def_readonly("A", &JacobianLinearization::A)
      .def_readonly("B", &JacobianLinearization::B)
      .def_readonly("C", &JacobianLinearization::C)
      .def_readonly("x0", &JacobianLinearization::x0)
      .def_readonly("u0", &JacobianLinearization::u0)
      .def_readonly("y0", &JacobianLinearization::y0)
      .def_readonly("residual", &JacobianLinearization::residual);
  m.def("jacobian_linearization", &jacobian_linearization, py::arg("system"), py::arg("x0"), py::arg("u0"));

  py::class_<LinearizingControl>(m, "LinearizingControl",
                                 "u = s(x) + sigma(x) v and z = T(x) (private; use fracpp.control.feedback_linearize).")
      .def_property_readonly("kind", [](const LinearizingControl& c) { return to_string(c.kind()); })
      .def_property_readonly("relative_degree", &LinearizingControl::relative_degree)
      .def_property_readonly("linear_dimension", &LinearizingControl::linear_dimension)
      .def_property_readonly("A", &LinearizingControl::A)
      .def_property_readonly("B", &LinearizingControl::B)
      .def_property_readonly("C", &LinearizingControl::C)
      .def_property_readonly("y_offset", &LinearizingControl::y_offset)
      .def_property_readonly("transform_matrix", &LinearizingControl::transform_matrix)
      .def_property_readonly("transform_offset", &LinearizingControl::transform_offset)
      .def_property_readonly("x0", &LinearizingControl::x0)
      .def_property_readonly("u0", &LinearizingControl::u0)
      .def_property_readonly("max_residual", &LinearizingControl::max_residual)
      .def_property_readonly("min_rank_ratio", &LinearizingControl::min_rank_ratio)
      .def_property_readonly("alpha", [](const LinearizingControl& c) { return c.system().alpha; })
      .def("evaluate",
           py::overload_cast<const Eigen::Ref<const Eigen::VectorXd>&, const Eigen::Ref<const Eigen::VectorXd>&>(
               &LinearizingControl::evaluate, py::const_),
           py::arg("x"), py::arg("v"))
      .def("s", &LinearizingControl::s, py::arg("x"))
      .def("sigma", &LinearizingControl::sigma, py::arg("x"))
      .def("transform", &LinearizingControl::transform, py::arg("x"))
      .def("inverse_transform", &LinearizingControl::inverse_transform, py::arg("z"))
      .def(
          "simulate",
          [](const LinearizingControl& c, double dt, const Eigen::MatrixXd& r, const Eigen::VectorXd& x0,
             const Eigen::MatrixXd& K, const std::string& memory) {
            // r: n_inputs x n_steps; returns (states n x n_steps, outputs m x n_steps). The maps are
            // Python callables, so the GIL stays held (one Python call per evaluation).
            auto model = std::make_shared<const LinearizedModel>(c, K);
            StepperOptions o;
            if (memory == "full") {
              o.memory = StepperMemory::full;
            } else if (memory != "bounded") {
              throw std::invalid_argument("memory must be 'bounded' or 'full', got '" + memory + "'");
            }
            if (r.rows() != model->n_inputs()) {
              throw std::invalid_argument("reference must have n_inputs = " + std::to_string(model->n_inputs()) +
                                          " rows");
            }
            FractionalStepper stepper(model, dt, o);
            stepper.reset(x0);
            Eigen::MatrixXd xs(model->n_states(), r.cols()), ys(model->n_outputs(), r.cols());
            Eigen::VectorXd y(model->n_outputs());
            for (Eigen::Index k = 0; k < r.cols(); ++k) {
              stepper.step(r.col(k), y);
              ys.col(k) = y;
              xs.col(k) = stepper.state();
            }
            return py::make_tuple(xs, ys);
          },
          py::arg("dt"), py::arg("reference"), py::arg("x0"), py::arg("K"), py::arg("memory") = "bounded");

  m.def(
      "input_state_linearize",
      [](const AffineFoSystem& s, const Eigen::VectorXd& x0, const Eigen::MatrixXd& points, double tol,
         double rank_tol, std::optional<Eigen::MatrixXd> A) {
        LinearizationOptions o;
        o.tol = tol;
        o.rank_tol = rank_tol;
        return input_state_linearize(s, x0, points, o, A ? &*A : nullptr);
      },
      py::arg("system"), py::arg("x0"), py::arg("points"), py::arg("tol"), py::arg("rank_tol"), py::arg("A") = py::none());
  m.def(
      "input_output_linearize",
      [](const AffineFoSystem& s, const Eigen::VectorXd& x0, const Eigen::MatrixXd& points, double tol,
         double rank_tol) {
        LinearizationOptions o;
        o.tol = tol;
        o.rank_tol = rank_tol;
        return input_output_linearize(s, x0, points, o);
      },
      py::arg("system"), py::arg("x0"), py::arg("points"), py::arg("tol"), py::arg("rank_tol"));

  py::class_<StaticInverse>(m, "StaticInverse", "Inverse of a monotone static map (private).")
      .def(py::init<std::function<double(double)>, double, double, int>(), py::arg("map"), py::arg("u_min"),
           py::arg("u_max"), py::arg("grid"))
      .def("__call__", [](const StaticInverse& inv, const Eigen::VectorXd& w) {
        Eigen::VectorXd u(w.size());
        for (Eigen::Index i = 0; i < w.size(); ++i) u(i) = inv(w(i));
        return u;
      })
      .def("map", &StaticInverse::map, py::arg("u"))
      .def_property_readonly("u_min", &StaticInverse::u_min)
      .def_property_readonly("u_max", &StaticInverse::u_max)
      .def_property_readonly("w_min", &StaticInverse::w_min)
      .def_property_readonly("w_max", &StaticInverse::w_max)
      .def_property_readonly("increasing", &StaticInverse::increasing);
  m.def(
      "hammerstein_inverse",
      [](const Eigen::VectorXd& u_nodes, const Eigen::VectorXd& y_nodes) {
        // The identified static map (piecewise linear through the nodes) inverted in C++.
        auto g = std::make_shared<const identify::NonlinearGains>(u_nodes, y_nodes);
        return StaticInverse([g](double u) { return g->static_output(u); }, u_nodes(0), u_nodes(u_nodes.size() - 1),
                             static_cast<int>(4 * u_nodes.size()));
      },
      py::arg("u_nodes"), py::arg("y_nodes"));

  py::class_<ChuckHeaterLinearization>(m, "ChuckHeaterLinearization", "The chuck heater's linearizing control.")
      .def_readonly("control", &ChuckHeaterLinearization::control)
      .def_readonly("inverse", &ChuckHeaterLinearization::inverse)
      .def_readonly("y0", &ChuckHeaterLinearization::y0)
      .def_property_readonly("v_min", &ChuckHeaterLinearization::v_min)
      .def_property_readonly("v_max", &ChuckHeaterLinearization::v_max)
      .def("input", [](const ChuckHeaterLinearization& c, const Eigen::VectorXd& v) {
        Eigen::VectorXd u(v.size());
        for (Eigen::Index i = 0; i < v.size(); ++i) u(i) = c.input(v(i));
        return u;
      });
  m.def("linearize_chuck_heater", &linearize_chuck_heater, py::arg("y0"), py::arg("u_min"), py::arg("u_max"),
        py::arg("power_min"), py::arg("power_max"));
  m.def("gain_compensation", &gain_compensation, py::arg("gains"), py::arg("kind"), py::arg("v"));

  py::class_<CompensatedLoopRun>(m, "CompensatedLoopRun", "A set-point run of a compensated FO-PI (private).")
      .def_readonly("t", &CompensatedLoopRun::t)
      .def_readonly("reference", &CompensatedLoopRun::reference)
      .def_readonly("output", &CompensatedLoopRun::output)
      .def_readonly("input", &CompensatedLoopRun::input)
      .def_readonly("pi_output", &CompensatedLoopRun::pi_output)
      .def_readonly("segment_start", &CompensatedLoopRun::segment_start)
      .def_readonly("metrics", &CompensatedLoopRun::metrics);
  m.def(
      "run_compensated_loop",
      [](const FoPid& controller, const FoPidBlockOptions& options, const std::string& compensation,
         const std::optional<StaticInverse>& inverse, const std::optional<identify::NonlinearGains>& gains,
         const std::string& gain_kind, identify::ChuckHeater& plant, const Eigen::VectorXd& reference) {
        std::unique_ptr<CompensatedFoPi> c;
        if (compensation == "linearizing") {
          if (!inverse) throw std::invalid_argument("the linearizing compensation needs the static map's inverse");
          c = std::make_unique<CompensatedFoPi>(controller, options, *inverse);
        } else if (compensation == "gain_scheduled") {
          if (!gains) throw std::invalid_argument("the gain-scheduled compensation needs the gain tables");
          c = std::make_unique<CompensatedFoPi>(controller, options, scheduled_gain(*gains, gain_kind));
        } else {
          throw std::invalid_argument("compensation must be 'linearizing' or 'gain_scheduled', got '" + compensation +
                                      "'");
        }
        py::gil_scoped_release release;
        return run_chuck_heater_loop(*c, plant, reference);
      },
      py::arg("controller"), py::arg("options"), py::arg("compensation"), py::arg("inverse"), py::arg("gains"),
      py::arg("gain_kind"), py::arg("plant"), py::arg("reference"));
}

}  // namespace fracpp::bindings
