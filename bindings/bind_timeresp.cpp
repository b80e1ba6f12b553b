#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "bind.hpp"
#include "fracpp/lti/realization.hpp"
#include "fracpp/lti/timeresp.hpp"

namespace py = pybind11;

namespace fracpp::bindings {

namespace {

ResponseOptions options(const std::string& method, int nodes, double tol) {
  ResponseOptions o;
  o.method = parse_response_method(method);
  o.nodes = nodes;
  o.tol = tol;
  return o;
}

// A _core.Fotf or _core.FotfSum (pybind11's variant caster needs default-constructible
// alternatives, which Fotf is not).
Siso to_siso(py::handle h, const char* name) {
  if (py::isinstance<Fotf>(h)) return h.cast<Fotf>();
  if (py::isinstance<FotfSum>(h)) return h.cast<FotfSum>();
  throw std::invalid_argument(std::string(name) + " must be a _core.Fotf or _core.FotfSum, got " +
                              std::string(py::str(py::type::of(h).attr("__name__"))));
}

std::vector<Siso> to_elements(const py::sequence& seq) {
  std::vector<Siso> out;
  out.reserve(seq.size());
  for (py::handle h : seq) out.push_back(to_siso(h, "elements"));
  return out;
}

// Copies (so Python owns writable arrays); an empty matrix (a field the method does not compute)
// reads as None.
py::object optional_matrix(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return py::none();
  return py::cast(Eigen::MatrixXd(m));
}

}  // namespace

void bind_timeresp(py::module_& m) {
  py::enum_<ResponseKind>(m, "ResponseKind")
      .value("step", ResponseKind::step)
      .value("impulse", ResponseKind::impulse)
      .value("forced", ResponseKind::forced);

  py::class_<TimeResponse>(m, "TimeResponse",
                           "Result of step_response, impulse_response and forced_response (private; fracpp."
                           "TimeResponse wraps it). outputs: one row per trace (step/impulse: trace i * ninputs + j "
                           "from input j to output i; forced: one per output), one column per time.")
      .def_readonly("kind", &TimeResponse::kind)
      .def_readonly("noutputs", &TimeResponse::noutputs)
      .def_readonly("ninputs", &TimeResponse::ninputs)
      .def_property_readonly("time", [](const TimeResponse& r) { return Eigen::VectorXd(r.time); })
      .def_property_readonly("outputs", [](const TimeResponse& r) { return Eigen::MatrixXd(r.outputs); })
      .def_property_readonly("error_estimate", [](const TimeResponse& r) { return optional_matrix(r.error_estimate); })
      .def_property_readonly("states", [](const TimeResponse& r) { return optional_matrix(r.states); })
      .def_readonly("success", &TimeResponse::success)
      .def_readonly("message", &TimeResponse::message)
      .def_readonly("method", &TimeResponse::method)
      .def("__repr__", [](const TimeResponse& r) {
        return "<_core.TimeResponse " + std::to_string(r.outputs.rows()) + " traces x " +
               std::to_string(r.outputs.cols()) + " times, method '" + r.method + "', success " +
               (r.success ? "True" : "False") + ">";
      });

  py::class_<CommensurateRealization>(m, "CommensurateRealization",
                                      "Controllable canonical pseudo state space D^alpha x = A x + B u, y = C x + D u.")
      .def_readonly("A", &CommensurateRealization::A)
      .def_readonly("B", &CommensurateRealization::B)
      .def_readonly("C", &CommensurateRealization::C)
      .def_readonly("D", &CommensurateRealization::D)
      .def_readonly("alpha", &CommensurateRealization::alpha)
      .def_readonly("lambda_", &CommensurateRealization::lambda);

  m.def("default_times", &default_times, py::arg("final_time"), "1001 points from 0 to final_time.");
  m.def("validate_times", &validate_times, py::arg("t"), "Raises ValueError for empty, non-finite or negative times.");

  const auto release = py::call_guard<py::gil_scoped_release>();
  m.def(
      "step_response",
      [](py::handle obj, const Eigen::Ref<const Eigen::VectorXd>& t, const std::string& method, int nodes,
         double tol) {
        const ResponseOptions o = options(method, nodes, tol);
        const Siso sys = to_siso(obj, "sys");
        py::gil_scoped_release unlocked;
        return step_response(sys, t, o);
      },
      py::arg("sys"), py::arg("t"), py::arg("method") = "auto", py::arg("nodes") = 0, py::arg("tol") = 1e-8,
      "Step response of a Fotf or FotfSum.");
  m.def(
      "step_response",
      [](const py::sequence& seq, int noutputs, int ninputs, const Eigen::Ref<const Eigen::VectorXd>& t,
         const std::string& method, int nodes, double tol) {
        const ResponseOptions o = options(method, nodes, tol);
        const std::vector<Siso> elements = to_elements(seq);
        py::gil_scoped_release unlocked;
        return step_response(elements, noutputs, ninputs, t, o);
      },
      py::arg("elements"), py::arg("noutputs"), py::arg("ninputs"), py::arg("t"), py::arg("method") = "auto",
      py::arg("nodes") = 0, py::arg("tol") = 1e-8, "Step responses of a matrix of row-major elements.");
  m.def(
      "impulse_response",
      [](py::handle obj, const Eigen::Ref<const Eigen::VectorXd>& t, const std::string& method, int nodes,
         double tol) {
        const ResponseOptions o = options(method, nodes, tol);
        const Siso sys = to_siso(obj, "sys");
        py::gil_scoped_release unlocked;
        return impulse_response(sys, t, o);
      },
      py::arg("sys"), py::arg("t"), py::arg("method") = "auto", py::arg("nodes") = 0, py::arg("tol") = 1e-8,
      "Impulse response of a Fotf or FotfSum.");
  m.def(
      "impulse_response",
      [](const py::sequence& seq, int noutputs, int ninputs, const Eigen::Ref<const Eigen::VectorXd>& t,
         const std::string& method, int nodes, double tol) {
        const ResponseOptions o = options(method, nodes, tol);
        const std::vector<Siso> elements = to_elements(seq);
        py::gil_scoped_release unlocked;
        return impulse_response(elements, noutputs, ninputs, t, o);
      },
      py::arg("elements"), py::arg("noutputs"), py::arg("ninputs"), py::arg("t"), py::arg("method") = "auto",
      py::arg("nodes") = 0, py::arg("tol") = 1e-8, "Impulse responses of a matrix of row-major elements.");
  m.def(
      "forced_response",
      [](py::handle obj, const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& u,
         const std::string& method, int nodes, double tol) {
        const ResponseOptions o = options(method, nodes, tol);
        const Siso sys = to_siso(obj, "sys");
        py::gil_scoped_release unlocked;
        return forced_response(sys, t, u, o);
      },
      py::arg("sys"), py::arg("t"), py::arg("u"), py::arg("method") = "auto", py::arg("nodes") = 0,
      py::arg("tol") = 1e-8, "Forced response of a Fotf or FotfSum to input samples u (one per time).");
  m.def(
      "forced_response",
      [](const py::sequence& seq, int noutputs, int ninputs, const Eigen::Ref<const Eigen::VectorXd>& t,
         const Eigen::Ref<const Eigen::MatrixXd>& u, const std::string& method, int nodes, double tol) {
        const ResponseOptions o = options(method, nodes, tol);
        const std::vector<Siso> elements = to_elements(seq);
        py::gil_scoped_release unlocked;
        return forced_response(elements, noutputs, ninputs, t, u, o);
      },
      py::arg("elements"), py::arg("noutputs"), py::arg("ninputs"), py::arg("t"), py::arg("u"),
      py::arg("method") = "auto", py::arg("nodes") = 0, py::arg("tol") = 1e-8,
      "Forced response of a matrix of row-major elements to u (ninputs x ntimes).");
  m.def(
      "ss_step_response",
      [](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C, const Eigen::MatrixXd& D,
         double alpha, const Eigen::Ref<const Eigen::VectorXd>& t) {
        return step_response(LinearFodeModel(A, B, C, D, alpha), t);
      },
      py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"), py::arg("alpha"), py::arg("t"), release,
      "Exact unit-step responses (one per input) of D^alpha x = A x + B u, y = C x + D u from rest.");
  m.def(
      "commensurate_realization",
      [](const std::vector<Fotf>& elements, int noutputs, int ninputs, int max_denominator, double tolerance) {
        return commensurate_realization(elements, noutputs, ninputs, max_denominator, tolerance);
      },
      py::arg("elements"), py::arg("noutputs"), py::arg("ninputs"), py::arg("max_denominator") = 1000,
      py::arg("tolerance") = 1e-9, release,
      "Controllable canonical pseudo state space of row-major delay-free commensurate elements.");
}

}  // namespace fracpp::bindings
