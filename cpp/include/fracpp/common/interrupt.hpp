#pragma once
/// \file
/// A cooperative interrupt for long computations. The library has no idea what an interrupt
/// is (no signals, no Python): a host installs a check (the Python bindings install one that
/// asks the interpreter whether Ctrl-C was pressed), and long loops call check_interrupt()
/// every few thousand iterations, which throws Interrupted when the check says so.

#include <cstddef>

namespace fracpp {

/// Thrown by check_interrupt() when the installed check reports an interrupt; the computation
/// is abandoned (no partial result). The Python bindings turn it into KeyboardInterrupt.
///
/// It deliberately does not derive from std::exception (as boost::thread_interrupted does not):
/// an interrupt is not an error, and the library's many `catch (const std::exception&)` that turn
/// a failed evaluation into "infeasible" or a result's message must not swallow it. Code that
/// calls back into the library from a C interface that catches everything (NLopt's C++ wrapper
/// maps any exception to a failure) notes the interrupt itself and rethrows it afterwards.
class Interrupted {
 public:
  const char* what() const noexcept { return "interrupted"; }
};

/// A check that returns true when the running computation should stop. It may be called from
/// any thread that runs library code, so it must be thread-safe.
using InterruptCheck = bool (*)();

/// Installs the process-wide check (nullptr removes it); returns the previous one.
InterruptCheck set_interrupt_check(InterruptCheck check);

/// Calls the installed check (if any) and throws Interrupted when it returns true.
void check_interrupt();

/// check_interrupt() every `stride` iterations: for a loop counter i, checks when i % stride == 0
/// (stride a power of two keeps it a mask). Cheap enough for per-sample loops.
inline void check_interrupt_every(std::size_t i, std::size_t stride = 4096) {
  if (i % stride == 0) check_interrupt();
}

}  // namespace fracpp
