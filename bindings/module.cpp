#include "bind.hpp"

#include "fracpp/common/version.hpp"

namespace py = pybind11;

namespace fracpp::bindings {
void bind_common(py::module_& m) {
  m.def("version", &fracpp::version, "fracpp's version.");
  m.def("sundials_version", &fracpp::sundials_version, "Version of the linked SUNDIALS.");
  m.def("nlopt_version", &fracpp::nlopt_version, "Version of the linked NLopt.");
}
}  // namespace fracpp::bindings

PYBIND11_MODULE(_core, m) {
  m.doc() = "fracpp's C++ core. Private: import fracpp instead.";
  fracpp::bindings::bind_exceptions(m);
  fracpp::bindings::bind_common(m);
  fracpp::bindings::bind_special(m);
  fracpp::bindings::bind_calculus(m);
  fracpp::bindings::bind_approx(m);
  fracpp::bindings::bind_solvers(m);
  fracpp::bindings::bind_stepper(m);
  fracpp::bindings::bind_lti(m);
  fracpp::bindings::bind_laplace(m);
  fracpp::bindings::bind_mimo(m);
  fracpp::bindings::bind_statespace(m);
  fracpp::bindings::bind_timeresp(m);
  fracpp::bindings::bind_identify_relay(m);
  fracpp::bindings::bind_identify_fit(m);
  fracpp::bindings::bind_peltier_protocol(m);
  fracpp::bindings::bind_peltier_host(m);
  fracpp::bindings::bind_realize(m);
  fracpp::bindings::bind_control(m);
  fracpp::bindings::bind_control_block(m);
  fracpp::bindings::bind_control_loop(m);
  fracpp::bindings::bind_control_tuning(m);
  fracpp::bindings::bind_control_rules(m);
  fracpp::bindings::bind_control_mimo(m);
  fracpp::bindings::bind_control_mpc_model(m);
  fracpp::bindings::bind_control_mpc(m);
  fracpp::bindings::bind_control_esc(m);
  fracpp::bindings::bind_control_linearize(m);
  fracpp::bindings::bind_control_ilc(m);
}
