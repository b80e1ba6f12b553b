// Every exception type that crosses into Python, registered in one place. std::invalid_argument
// and std::domain_error (every argument check of the core) become ValueError through pybind11's
// defaults; the Peltier link and device faults get typed exceptions under one base.
#include "bind.hpp"

#include <string>

#include "fracpp/peltier/client.hpp"
#include "fracpp/peltier/serial.hpp"

namespace py = pybind11;

namespace fracpp::bindings {
namespace {
using namespace fracpp::peltier;

struct ExceptionTypes {
  py::object base, timeout, crc, version, status, fault;
};
// Leaked on purpose: the translator may run during interpreter shutdown.
ExceptionTypes* g_exc = nullptr;

void raise_as(const py::object& type, const std::string& what) { PyErr_SetString(type.ptr(), what.c_str()); }

}  // namespace

void bind_exceptions(py::module_& m) {
  g_exc = new ExceptionTypes();
  g_exc->base = py::exception<PeltierError>(m, "PeltierError", PyExc_RuntimeError);
  g_exc->timeout = py::exception<TimeoutError>(m, "PeltierTimeoutError", g_exc->base.ptr());
  g_exc->crc = py::exception<CrcError>(m, "PeltierCrcError", g_exc->base.ptr());
  g_exc->version = py::exception<VersionError>(m, "PeltierVersionError", g_exc->base.ptr());
  g_exc->status = py::exception<StatusError>(m, "PeltierStatusError", g_exc->base.ptr());
  g_exc->fault = py::exception<FaultError>(m, "PeltierFaultError", g_exc->base.ptr());
  g_exc->status.attr("status") = py::none();
  g_exc->fault.attr("fault_bits") = py::none();
  g_exc->base.attr("__doc__") = "Base of the Peltier host errors (link, protocol, device).";
  g_exc->status.attr("__doc__") = "The device answered with a non-ok status; .status is its code.";
  g_exc->fault.attr("__doc__") =
      "A latched device fault (interlock); .fault_bits holds the device's fault code.";

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const FaultError& e) {
      py::object exc = g_exc->fault(e.what());
      exc.attr("fault_bits") = e.fault_bits();
      PyErr_SetObject(g_exc->fault.ptr(), exc.ptr());
    } catch (const StatusError& e) {
      py::object exc = g_exc->status(e.what());
      exc.attr("status") = static_cast<int>(e.status());
      PyErr_SetObject(g_exc->status.ptr(), exc.ptr());
    } catch (const TimeoutError& e) {
      raise_as(g_exc->timeout, e.what());
    } catch (const CrcError& e) {
      raise_as(g_exc->crc, e.what());
    } catch (const VersionError& e) {
      raise_as(g_exc->version, e.what());
    } catch (const PeltierError& e) {
      raise_as(g_exc->base, e.what());
    }
  });
}
}  // namespace fracpp::bindings
