#pragma once
// One bind_<area>() per bindings/bind_<area>.cpp; module.cpp calls them all.
#include <pybind11/pybind11.h>

namespace fracpp::bindings {
void bind_exceptions(pybind11::module_& m);
void bind_common(pybind11::module_& m);
void bind_special(pybind11::module_& m);
void bind_calculus(pybind11::module_& m);
void bind_approx(pybind11::module_& m);
void bind_solvers(pybind11::module_& m);
void bind_stepper(pybind11::module_& m);
void bind_lti(pybind11::module_& m);
void bind_laplace(pybind11::module_& m);
void bind_mimo(pybind11::module_& m);
void bind_statespace(pybind11::module_& m);
void bind_timeresp(pybind11::module_& m);
void bind_identify_relay(pybind11::module_& m);
void bind_identify_fit(pybind11::module_& m);
void bind_peltier_protocol(pybind11::module_& m);
void bind_peltier_host(pybind11::module_& m);
void bind_realize(pybind11::module_& m);
void bind_control(pybind11::module_& m);
void bind_control_block(pybind11::module_& m);
void bind_control_loop(pybind11::module_& m);
void bind_control_tuning(pybind11::module_& m);
void bind_control_rules(pybind11::module_& m);
void bind_control_mimo(pybind11::module_& m);
void bind_control_mpc_model(pybind11::module_& m);
void bind_control_mpc(pybind11::module_& m);
void bind_control_esc(pybind11::module_& m);
void bind_control_linearize(pybind11::module_& m);
void bind_control_ilc(pybind11::module_& m);
}  // namespace fracpp::bindings
