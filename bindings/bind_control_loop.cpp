#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>

#include "bind.hpp"
#include "fracpp/control/loop.hpp"

namespace py = pybind11;

namespace fracpp::bindings {

namespace {

Siso loop_siso(const py::handle& h, const char* name) {
  if (py::isinstance<Fotf>(h)) return h.cast<Fotf>();
  if (py::isinstance<FotfSum>(h)) return h.cast<FotfSum>();
  throw py::type_error(std::string(name) + " must be a Fotf or FotfSum");
}

control::FeedbackLoop::Controller loop_controller(const py::handle& h, const char* name) {
  if (py::isinstance<control::FoPid>(h)) return h.cast<control::FoPid>();
  return loop_siso(h, name);
}

}  // namespace

void bind_control_loop(py::module_& m) {
  using namespace fracpp::control;
  py::enum_<LoopTransfer>(m, "LoopTransfer", "A closed-loop transfer function of unity negative feedback.")
      .value("L", LoopTransfer::L)
      .value("S", LoopTransfer::S)
      .value("T", LoopTransfer::T)
      .value("CS", LoopTransfer::CS)
      .value("GS", LoopTransfer::GS);
  py::enum_<LoopSignal>(m, "LoopSignal", "Which step a closed-loop response is to.")
      .value("reference", LoopSignal::reference)
      .value("disturbance", LoopSignal::disturbance);
  py::class_<PeakGain>(m, "PeakGain", "A peak of |S(jw)| or |T(jw)|.")
      .def_readonly("value", &PeakGain::value)
      .def_readonly("omega", &PeakGain::omega);
  py::class_<LoopStability>(m, "LoopStability", "Nyquist count of the closed-loop poles in Re s > 0.")
      .def_readonly("success", &LoopStability::success)
      .def_readonly("stable", &LoopStability::stable)
      .def_readonly("closed_loop_rhp_poles", &LoopStability::closed_loop_rhp_poles)
      .def_readonly("open_loop_rhp_poles", &LoopStability::open_loop_rhp_poles)
      .def_readonly("encirclements", &LoopStability::encirclements)
      .def_readonly("error", &LoopStability::error)
      .def_readonly("min_return_difference", &LoopStability::min_return_difference)
      .def_readonly("omega_min", &LoopStability::omega_min)
      .def_readonly("omega_max", &LoopStability::omega_max)
      .def_readonly("message", &LoopStability::message);
  py::class_<LoopResponse>(m, "LoopResponse", "A closed-loop step response (y and u).")
      .def_readonly("signal", &LoopResponse::signal)
      .def_readonly("time", &LoopResponse::time)
      .def_readonly("output", &LoopResponse::output)
      .def_readonly("control", &LoopResponse::control)
      .def_readonly("output_error", &LoopResponse::output_error)
      .def_readonly("control_error", &LoopResponse::control_error)
      .def_readonly("success", &LoopResponse::success)
      .def_readonly("message", &LoopResponse::message);
  py::class_<StepMetrics>(m, "StepMetrics", "Step-response characteristics with error integrals.")
      .def_readonly("rise_time", &StepMetrics::rise_time)
      .def_readonly("settling_time", &StepMetrics::settling_time)
      .def_readonly("settling_min", &StepMetrics::settling_min)
      .def_readonly("settling_max", &StepMetrics::settling_max)
      .def_readonly("overshoot", &StepMetrics::overshoot)
      .def_readonly("undershoot", &StepMetrics::undershoot)
      .def_readonly("peak", &StepMetrics::peak)
      .def_readonly("peak_time", &StepMetrics::peak_time)
      .def_readonly("steady_state_value", &StepMetrics::steady_state_value)
      .def_readonly("iae", &StepMetrics::iae)
      .def_readonly("ise", &StepMetrics::ise)
      .def_readonly("itae", &StepMetrics::itae)
      .def_readonly("itse", &StepMetrics::itse)
      .def_readonly("peak_control", &StepMetrics::peak_control);
  m.def("step_metrics", &step_metrics, py::arg("t"), py::arg("y"), py::arg("u"), py::arg("final_value"),
        py::arg("settling_threshold") = 0.02, py::arg("rise_low") = 0.1, py::arg("rise_high") = 0.9);
  py::class_<FeedbackLoop>(m, "FeedbackLoop",
                           "Unity negative feedback loop (private; use fracpp.control.feedback_loop).")
      .def(py::init([](const py::object& plant, const py::object& controller) {
             return FeedbackLoop(loop_siso(plant, "plant"), loop_controller(controller, "controller"));
           }),
           py::arg("plant"), py::arg("controller"))
      .def_property_readonly("delay", &FeedbackLoop::delay)
      .def_property_readonly("relative_order", &FeedbackLoop::relative_order)
      .def("dc_gain", &FeedbackLoop::dc_gain, py::arg("which"))
      .def("evaluate",
           py::overload_cast<LoopTransfer, const Eigen::Ref<const Eigen::VectorXcd>&>(&FeedbackLoop::evaluate,
                                                                                     py::const_),
           py::arg("which"), py::arg("s"))
      .def(
          "frequency_response",
          [](const FeedbackLoop& l, LoopTransfer which, const Eigen::Ref<const Eigen::VectorXd>& omega) {
            const FoFrequencyResponse r = l.frequency_response(which, omega);
            return py::make_tuple(r.magnitude, r.phase);
          },
          py::arg("which"), py::arg("omega"))
      .def("peak_sensitivity", &FeedbackLoop::peak_sensitivity, py::arg("omega_min") = 1e-4,
           py::arg("omega_max") = 1e4, py::arg("points_per_decade") = 100, py::call_guard<py::gil_scoped_release>())
      .def("peak_complementary", &FeedbackLoop::peak_complementary, py::arg("omega_min") = 1e-4,
           py::arg("omega_max") = 1e4, py::arg("points_per_decade") = 100, py::call_guard<py::gil_scoped_release>())
      .def("margins", &FeedbackLoop::margins, py::arg("omega_min") = 1e-4, py::arg("omega_max") = 1e4,
           py::arg("points_per_decade") = 200, py::call_guard<py::gil_scoped_release>())
      .def("stability", &FeedbackLoop::stability, py::call_guard<py::gil_scoped_release>())
      .def("step_response", &FeedbackLoop::step_response, py::arg("t"), py::arg("signal") = LoopSignal::reference,
           py::arg("nodes") = 0, py::arg("tol") = 1e-6, py::call_guard<py::gil_scoped_release>());
  py::class_<MimoLoopResponse>(m, "MimoLoopResponse", "Step-response matrix of a decentralized loop.")
      .def_readonly("signal", &MimoLoopResponse::signal)
      .def_readonly("time", &MimoLoopResponse::time)
      .def_readonly("outputs", &MimoLoopResponse::outputs)
      .def_readonly("inputs", &MimoLoopResponse::inputs)
      .def_readonly("output_error", &MimoLoopResponse::output_error)
      .def_readonly("input_error", &MimoLoopResponse::input_error)
      .def_readonly("success", &MimoLoopResponse::success)
      .def_readonly("message", &MimoLoopResponse::message);
  py::class_<MimoFeedbackLoop>(m, "MimoFeedbackLoop",
                               "Decentralized loop L = P D K (private; use fracpp.control.feedback_loop).")
      .def(py::init([](const mimo::TfMatrix& plant, const py::sequence& controllers,
                       const std::optional<mimo::TfMatrix>& decoupler) {
             std::vector<FeedbackLoop::Controller> cs;
             for (std::size_t k = 0; k < controllers.size(); ++k) {
               cs.push_back(loop_controller(controllers[k], "controllers"));
             }
             return MimoFeedbackLoop(plant, cs, decoupler);
           }),
           py::arg("plant"), py::arg("controllers"), py::arg("decoupler") = py::none())
      .def_property_readonly("size", &MimoFeedbackLoop::size)
      .def("evaluate", &MimoFeedbackLoop::evaluate, py::arg("which"), py::arg("s"))
      .def(
          "evaluate_points",
          [](const MimoFeedbackLoop& l, LoopTransfer which, const Eigen::Ref<const Eigen::VectorXcd>& s) {
            const Eigen::Index n = l.size();
            py::array_t<std::complex<double>> out({s.size(), n, n});
            auto a = out.mutable_unchecked<3>();
            for (Eigen::Index k = 0; k < s.size(); ++k) {
              const Eigen::MatrixXcd m = l.evaluate(which, s(k));
              for (Eigen::Index i = 0; i < n; ++i)
                for (Eigen::Index j = 0; j < n; ++j) a(k, i, j) = m(i, j);
            }
            return out;
          },
          py::arg("which"), py::arg("s"), "The matrix at every point of s, shape (len(s), n, n).")
      .def("stability", &MimoFeedbackLoop::stability, py::call_guard<py::gil_scoped_release>())
      .def("step_response", &MimoFeedbackLoop::step_response, py::arg("t"),
           py::arg("signal") = LoopSignal::reference, py::arg("nodes") = 0, py::arg("tol") = 1e-6, py::call_guard<py::gil_scoped_release>());
}

}  // namespace fracpp::bindings
