// The Peltier board's firmware: the portable DeviceCore (cpp/src/peltier/) on the Uno's
// hardware (board.cpp). The loop feeds received bytes to the core and polls it; the watchdog
// resets the board (into the safe state, with reset cause "watchdog") if the loop ever hangs.
// Between passes the CPU idles (SLEEP_MODE_IDLE: timers, USART and TWI keep running) until the
// next interrupt: the 1 kHz tick that is the core's clock, a received byte or a transmit slot.
#include <avr/interrupt.h>
#include <avr/sleep.h>
#include <avr/wdt.h>

#include "board.hpp"
#include "uart.hpp"

// Called if a pure virtual function were ever invoked; avr-libc has no C++ runtime to provide it.
extern "C" void __cxa_pure_virtual() {
  for (;;) {
  }
}

namespace {
fw::Board board;
fracpp::peltier::DeviceCore core(board);
}  // namespace

int main() {
  board.init();
  sei();
  core.begin();
  wdt_enable(WDTO_250MS);
  set_sleep_mode(SLEEP_MODE_IDLE);
  for (;;) {
    wdt_reset();
    // Bounded per pass, so a flood of bytes cannot starve the interlocks in poll().
    uint8_t byte = 0;
    for (uint8_t budget = 64; budget != 0 && fw::uart_read(&byte); --budget) core.on_byte(byte);
    core.poll();
    // Sleep only when no byte waits; the instruction after sei runs before any interrupt, so
    // a byte arriving between the check and the sleep still wakes the loop.
    cli();
    if (fw::uart_rx_empty()) {
      sleep_enable();
      sei();
      sleep_cpu();
      sleep_disable();
    }
    sei();
  }
}
