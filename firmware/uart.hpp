#pragma once
// USART0 at 250000 baud (exact at 16 MHz with U2X0: UBRR0 = 7), interrupt-driven both ways.
#include <stdint.h>
#include <stddef.h>

namespace fw {

void uart_init();
// The next received byte, if any (from the 64-byte receive ring filled by the RX interrupt).
bool uart_read(uint8_t* byte);
// True when the receive ring holds no byte.
bool uart_rx_empty();
// Queue bytes for sending; waits while the 128-byte transmit ring is full.
void uart_write(const uint8_t* data, size_t n);
// Bytes lost because the receive ring was full (a main loop that fell behind).
uint16_t uart_rx_overruns();

}  // namespace fw
