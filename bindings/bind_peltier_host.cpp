#include "bind.hpp"

namespace py = pybind11;

namespace fracpp::bindings {
void bind_peltier_host(py::module_& /*m*/) {}
}  // namespace fracpp::bindings
