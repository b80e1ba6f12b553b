#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <limits>
#include <string>

#include "bind.hpp"
#include "fracpp/control/ilc.hpp"

namespace py = pybind11;

namespace fracpp::bindings {

namespace {

control::IlcOptions make_options(double p_gain, double d_gain, double alpha, Eigen::Index shift, double forgetting,
                                 const Eigen::VectorXd& q_filter, double u_min, double u_max,
                                 double divergence_ratio) {
  control::IlcOptions o;
  o.p_gain = p_gain;
  o.d_gain = d_gain;
  o.alpha = alpha;
  o.shift = shift;
  o.forgetting = forgetting;
  o.q_filter = q_filter;
  o.u_min = u_min;
  o.u_max = u_max;
  o.divergence_ratio = divergence_ratio;
  return o;
}

// A Python callable u -> y as one trial of a batch process (called with the GIL held).
control::BatchProcess python_process(py::function f) {
  return [f](const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> y) {
    py::gil_scoped_acquire gil;
    const Eigen::VectorXd out = f(Eigen::VectorXd(u)).cast<Eigen::VectorXd>();
    if (out.size() != y.size()) {
      throw std::invalid_argument("plant(u) must return " + std::to_string(y.size()) + " samples, got " +
                                  std::to_string(out.size()));
    }
    y = out;
  };
}

}  // namespace

void bind_control_ilc(py::module_& m) {
  using namespace control;
  const double inf = std::numeric_limits<double>::infinity();

  py::class_<IlcOptions>(m, "IlcOptions", "Options of an Ilc (private; use fracpp.control.Ilc).")
      .def(py::init(&make_options), py::arg("p_gain") = 0.0, py::arg("d_gain") = 0.0, py::arg("alpha") = 1.0,
           py::arg("shift") = 0, py::arg("forgetting") = 0.0, py::arg("q_filter") = Eigen::VectorXd(),
           py::arg("u_min") = -inf, py::arg("u_max") = inf, py::arg("divergence_ratio") = 1e3)
      .def_readonly("p_gain", &IlcOptions::p_gain)
      .def_readonly("d_gain", &IlcOptions::d_gain)
      .def_readonly("alpha", &IlcOptions::alpha)
      .def_readonly("shift", &IlcOptions::shift)
      .def_readonly("forgetting", &IlcOptions::forgetting)
      .def_readonly("q_filter", &IlcOptions::q_filter)
      .def_readonly("u_min", &IlcOptions::u_min)
      .def_readonly("u_max", &IlcOptions::u_max)
      .def_readonly("divergence_ratio", &IlcOptions::divergence_ratio);

  py::class_<IlcStatus>(m, "IlcStatus", "Run-time state of an Ilc after its last update.")
      .def_readonly("trials", &IlcStatus::trials)
      .def_readonly("first_error_rms", &IlcStatus::first_error_rms)
      .def_readonly("error_rms", &IlcStatus::error_rms)
      .def_readonly("error_max", &IlcStatus::error_max)
      .def_readonly("diverged", &IlcStatus::diverged)
      .def_readonly("saturated", &IlcStatus::saturated)
      .def("__repr__", [](const IlcStatus& s) {
        return "IlcStatus(trials=" + std::to_string(s.trials) + ", error_rms=" + std::to_string(s.error_rms) +
               ", diverged=" + (s.diverged ? "True" : "False") + ", saturated=" + (s.saturated ? "True" : "False") +
               ")";
      });

  py::class_<Ilc>(m, "Ilc", "Real-time ILC block (private; use fracpp.control.Ilc).")
      .def(py::init<Eigen::Index, double, IlcOptions>(), py::arg("n_samples"), py::arg("dt"), py::arg("options"))
      .def("reset", py::overload_cast<>(&Ilc::reset))
      .def("reset", py::overload_cast<const Eigen::Ref<const Eigen::VectorXd>&>(&Ilc::reset), py::arg("u0"))
      .def(
          "update",
          [](Ilc& ilc, const Eigen::Ref<const Eigen::VectorXd>& e) {
            if (e.size() != ilc.n_samples()) {
              throw std::invalid_argument("error must have n_samples = " + std::to_string(ilc.n_samples()) +
                                          " entries, got " + std::to_string(e.size()));
            }
            Eigen::VectorXd u(ilc.n_samples());
            ilc.update(e, u);
            return u;
          },
          py::arg("error"))
      .def_property_readonly("input", &Ilc::input)
      .def_property_readonly("learning_weights", &Ilc::learning_weights)
      .def_property_readonly("status", &Ilc::status)
      .def_property_readonly("message", &Ilc::message)
      .def_property_readonly("n_samples", &Ilc::n_samples)
      .def_property_readonly("dt", &Ilc::dt)
      .def_property_readonly("options", &Ilc::options);

  py::class_<IlcConvergence>(m, "IlcConvergence", "Contraction of an ILC predicted from a plant model.")
      .def_readonly("first_markov", &IlcConvergence::first_markov)
      .def_readonly("scalar_factor", &IlcConvergence::scalar_factor)
      .def_readonly("contraction", &IlcConvergence::contraction)
      .def_readonly("triangular", &IlcConvergence::triangular)
      .def_readonly("converges", &IlcConvergence::converges)
      .def_readonly("monotone", &IlcConvergence::monotone)
      .def_readonly("text_applies", &IlcConvergence::text_applies)
      .def_readonly("text_factor", &IlcConvergence::text_factor)
      .def_readonly("message", &IlcConvergence::message)
      .def("__repr__", [](const IlcConvergence& c) {
        return "IlcConvergence(converges=" + std::string(c.converges ? "True" : "False") +
               ", scalar_factor=" + std::to_string(c.scalar_factor) + ", contraction=" + std::to_string(c.contraction) +
               ")";
      });

  py::class_<IlcRun>(m, "IlcRun", "Per-trial record of an ILC run (private; use fracpp.control.run_ilc).")
      .def_readonly("time", &IlcRun::time)
      .def_readonly("reference", &IlcRun::reference)
      .def_readonly("inputs", &IlcRun::inputs)
      .def_readonly("outputs", &IlcRun::outputs)
      .def_readonly("errors", &IlcRun::errors)
      .def_readonly("error_rms", &IlcRun::error_rms)
      .def_readonly("error_max", &IlcRun::error_max)
      .def_readonly("trials", &IlcRun::trials)
      .def_readonly("status", &IlcRun::status)
      .def_readonly("success", &IlcRun::success)
      .def_readonly("message", &IlcRun::message);

  m.def(
      "ilc_iteration_matrix",
      [](const Eigen::Ref<const Eigen::VectorXd>& markov, double dt, const IlcOptions& options) {
        py::gil_scoped_release release;
        return ilc_iteration_matrix(markov, dt, options);
      },
      py::arg("markov"), py::arg("dt"), py::arg("options"));
  m.def(
      "ilc_convergence",
      [](const Fotf& plant, Eigen::Index n_samples, double dt, const IlcOptions& options) {
        py::gil_scoped_release release;
        return ilc_convergence(plant, n_samples, dt, options);
      },
      py::arg("plant"), py::arg("n_samples"), py::arg("dt"), py::arg("options"));
  m.def(
      "ilc_convergence",
      [](const Eigen::Ref<const Eigen::VectorXd>& markov, double dt, const IlcOptions& options) {
        py::gil_scoped_release release;
        return ilc_convergence(markov, dt, options);
      },
      py::arg("markov"), py::arg("dt"), py::arg("options"));
  m.def(
      "batch_markov_parameters",
      [](const Fotf& plant, double dt, Eigen::Index n_samples) {
        py::gil_scoped_release release;
        return batch_markov_parameters(plant, dt, n_samples);
      },
      py::arg("plant"), py::arg("dt"), py::arg("n_samples"));
  m.def(
      "run_ilc",
      [](const py::object& plant, const Eigen::Ref<const Eigen::VectorXd>& reference, Eigen::Index trials, double dt,
         const IlcOptions& options, double noise_std, unsigned long long seed, const Eigen::VectorXd& u0) {
        IlcRunOptions run;
        run.noise_std = noise_std;
        run.seed = seed;
        run.u0 = u0;
        if (py::isinstance<Fotf>(plant)) {
          const Fotf g = plant.cast<Fotf>();
          py::gil_scoped_release release;
          return run_ilc(g, reference, trials, dt, options, run);
        }
        if (!PyCallable_Check(plant.ptr())) {
          throw py::type_error("plant must be a Fotf or a callable u -> y (one trial)");
        }
        return run_ilc(python_process(plant.cast<py::function>()), reference, trials, dt, options, run);
      },
      py::arg("plant"), py::arg("reference"), py::arg("trials"), py::arg("dt"), py::arg("options"),
      py::arg("noise_std") = 0.0, py::arg("seed") = 0, py::arg("u0") = Eigen::VectorXd());
}

}  // namespace fracpp::bindings
