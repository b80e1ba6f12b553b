#include "bind.hpp"

namespace fracpp::bindings {

void bind_control_ilc(pybind11::module_& /*m*/) {}

}  // namespace fracpp::bindings
