#include "bind.hpp"

namespace py = pybind11;

namespace fracpp::bindings {
void bind_identify_fit(py::module_& /*m*/) {}
}  // namespace fracpp::bindings
