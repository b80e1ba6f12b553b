#include "fracpp/common/interrupt.hpp"

#include <atomic>

namespace fracpp {

namespace {
std::atomic<InterruptCheck> g_check{nullptr};
}  // namespace

InterruptCheck set_interrupt_check(InterruptCheck check) { return g_check.exchange(check); }

void check_interrupt() {
  const InterruptCheck check = g_check.load(std::memory_order_relaxed);
  if (check != nullptr && check()) throw Interrupted();
}

}  // namespace fracpp
