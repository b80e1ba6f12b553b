#include "bind.hpp"

namespace py = pybind11;

namespace fracpp::bindings {
void bind_peltier_protocol(py::module_& /*m*/) {}
}  // namespace fracpp::bindings
