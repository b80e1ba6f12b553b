#include "bind.hpp"

namespace py = pybind11;

namespace fracpp::bindings {

void bind_control_mpc(py::module_& m) { (void)m; }

}  // namespace fracpp::bindings
