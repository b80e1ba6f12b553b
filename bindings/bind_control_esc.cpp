#include "bind.hpp"

namespace fracpp::bindings {

void bind_control_esc(pybind11::module_& /*m*/) {}

}  // namespace fracpp::bindings
