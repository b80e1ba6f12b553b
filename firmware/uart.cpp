#include "uart.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>

namespace fw {

namespace {

// Ring sizes are powers of two: head and tail wrap with a mask, and each index is one byte, so
// the ISR and the main loop exchange them without tearing.
constexpr uint8_t kRxSize = 64;
constexpr uint8_t kTxSize = 128;
volatile uint8_t rx_buf[kRxSize];
volatile uint8_t rx_head = 0;  // written by the ISR
volatile uint8_t rx_tail = 0;  // written by the main loop
volatile uint8_t tx_buf[kTxSize];
volatile uint8_t tx_head = 0;  // written by the main loop
volatile uint8_t tx_tail = 0;  // written by the ISR
volatile uint16_t rx_overruns = 0;

}  // namespace

void uart_init() {
  UCSR0A = _BV(U2X0);
  UBRR0H = 0;
  UBRR0L = 7;  // 16 MHz / (8 * (7 + 1)) = 250000 baud, 0 % error
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);  // 8N1
  UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
}

bool uart_read(uint8_t* byte) {
  const uint8_t tail = rx_tail;
  if (tail == rx_head) return false;
  *byte = rx_buf[tail];
  rx_tail = static_cast<uint8_t>((tail + 1) & (kRxSize - 1));
  return true;
}

bool uart_rx_empty() { return rx_tail == rx_head; }

void uart_write(const uint8_t* data, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    const uint8_t head = tx_head;
    const uint8_t next = static_cast<uint8_t>((head + 1) & (kTxSize - 1));
    while (next == tx_tail) {
    }
    tx_buf[head] = data[i];
    tx_head = next;
    UCSR0B |= _BV(UDRIE0);
  }
}

uint16_t uart_rx_overruns() {
  uint16_t v;
  const uint8_t sreg = SREG;
  cli();
  v = rx_overruns;
  SREG = sreg;
  return v;
}

}  // namespace fw

ISR(USART_RX_vect) {
  const uint8_t status = UCSR0A;
  const uint8_t byte = UDR0;
  // A framing error is passed on: the frame's CRC will reject it.
  (void)status;
  const uint8_t head = fw::rx_head;
  const uint8_t next = static_cast<uint8_t>((head + 1) & (fw::kRxSize - 1));
  if (next == fw::rx_tail) {
    ++fw::rx_overruns;
    return;
  }
  fw::rx_buf[head] = byte;
  fw::rx_head = next;
}

ISR(USART_UDRE_vect) {
  const uint8_t tail = fw::tx_tail;
  if (tail == fw::tx_head) {
    UCSR0B &= static_cast<uint8_t>(~_BV(UDRIE0));
    return;
  }
  UDR0 = fw::tx_buf[tail];
  fw::tx_tail = static_cast<uint8_t>((tail + 1) & (fw::kTxSize - 1));
}
