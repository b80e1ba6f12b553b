#include "bind.hpp"

namespace py = pybind11;

namespace fracpp::bindings {
void bind_identify_relay(py::module_& /*m*/) {}
}  // namespace fracpp::bindings
