// Every exception type that crosses into Python, registered in one place. std::invalid_argument
// and std::domain_error (every argument check of the core) become ValueError through pybind11's
// defaults; the Peltier link and device faults get typed exceptions under one base; an
// interrupted computation (fracpp::Interrupted) re-raises the interpreter's KeyboardInterrupt.
#include "bind.hpp"

#include <pythread.h>

#include <string>

#include "fracpp/common/interrupt.hpp"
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

// Signals reach Python handlers on the main thread only, so only its long calls poll them; the
// exception a handler raised (KeyboardInterrupt for SIGINT) is kept until the C++ stack has
// unwound and then restored as the call's exception.
unsigned long g_main_thread = 0;
struct PendingError {
  PyObject *type = nullptr, *value = nullptr, *traceback = nullptr;
};
PendingError g_pending;  // main thread only

bool python_interrupt_check() {
  if (PyThread_get_thread_ident() != g_main_thread || !Py_IsInitialized()) return false;
  // Sticky: while a handler's exception waits to be raised, every later check reports it too, so
  // an interrupt that some layer abandoned without unwinding (a C callback interface) is reported
  // again at the next poll instead of being lost.
  if (g_pending.type != nullptr) return true;
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() == 0) return false;
  Py_XDECREF(g_pending.type);
  Py_XDECREF(g_pending.value);
  Py_XDECREF(g_pending.traceback);
  PyErr_Fetch(&g_pending.type, &g_pending.value, &g_pending.traceback);
  return true;
}

void raise_interrupted() {
  if (PyThread_get_thread_ident() == g_main_thread && g_pending.type != nullptr) {
    PyErr_Restore(g_pending.type, g_pending.value, g_pending.traceback);
    g_pending = PendingError{};
  } else {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
  }
}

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

  g_main_thread = py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
  fracpp::set_interrupt_check(&python_interrupt_check);

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const fracpp::Interrupted&) {
      raise_interrupted();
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
