#include "smbus.hpp"

#include <avr/io.h>
#include <util/delay.h>

#include "smbus_pec.hpp"

namespace fw {

namespace {

// TWI status codes (ATmega328P datasheet, tables 22-2 and 22-3), prescaler bits masked off.
constexpr uint8_t kStart = 0x08, kRepeatedStart = 0x10, kAddressWriteAck = 0x18, kDataWriteAck = 0x28,
                  kAddressReadAck = 0x40, kDataReadAck = 0x50, kDataReadNack = 0x58;

// 2 to 4 ms at 16 MHz (one poll of TWCR is 4 to 8 cycles): a byte at 100 kHz takes 90 us, the
// MLX90614 may stretch the clock, and anything longer is a hung bus.
constexpr uint16_t kSpin = 8000;

bool wait_twint() {
  for (uint16_t n = 0; n < kSpin; ++n) {
    if (TWCR & _BV(TWINT)) return true;
  }
  return false;
}

uint8_t status() { return TWSR & 0xF8; }

bool start(uint8_t expect_a, uint8_t expect_b) {
  TWCR = _BV(TWINT) | _BV(TWSTA) | _BV(TWEN);
  if (!wait_twint()) return false;
  return status() == expect_a || status() == expect_b;
}

bool send(uint8_t byte, uint8_t expect) {
  TWDR = byte;
  TWCR = _BV(TWINT) | _BV(TWEN);
  return wait_twint() && status() == expect;
}

bool receive(bool ack, uint8_t* byte) {
  TWCR = static_cast<uint8_t>(_BV(TWINT) | _BV(TWEN) | (ack ? _BV(TWEA) : 0));
  if (!wait_twint()) return false;
  *byte = TWDR;
  return status() == (ack ? kDataReadAck : kDataReadNack);
}

void stop() {
  TWCR = _BV(TWINT) | _BV(TWSTO) | _BV(TWEN);
  for (uint16_t n = 0; n < kSpin && (TWCR & _BV(TWSTO)); ++n) {
  }
}

// A slave stuck mid-byte holds SDA low: clock SCL (PC5) nine times by hand, then restart TWI.
void recover() {
  TWCR = 0;
  DDRC |= _BV(PC5);
  for (uint8_t k = 0; k < 9; ++k) {
    PORTC &= static_cast<uint8_t>(~_BV(PC5));
    _delay_us(5);
    PORTC |= _BV(PC5);
    _delay_us(5);
  }
  DDRC &= static_cast<uint8_t>(~_BV(PC5));
  smbus_init();
}

}  // namespace

void smbus_init() {
  TWSR = 0;                           // prescaler 1
  TWBR = (F_CPU / 100000UL - 16) / 2;  // 72: SCL = 16 MHz / (16 + 2 * 72) = 100 kHz
  TWCR = _BV(TWEN);
}

bool smbus_read_word(uint8_t address, uint8_t command, uint16_t* word) {
  uint8_t lsb = 0, msb = 0, pec = 0;
  const bool ok = start(kStart, kRepeatedStart) && send(static_cast<uint8_t>(address << 1), kAddressWriteAck) &&
                  send(command, kDataWriteAck) && start(kRepeatedStart, kRepeatedStart) &&
                  send(static_cast<uint8_t>((address << 1) | 1u), kAddressReadAck) && receive(true, &lsb) &&
                  receive(true, &msb) && receive(false, &pec);
  if (!ok) {
    // A timeout leaves TWINT clear: the bus may be hung. A NACK only needs the STOP.
    if (!(TWCR & _BV(TWINT))) {
      recover();
    } else {
      stop();
    }
    return false;
  }
  stop();
  if (!mlx_word_valid(address, command, lsb, msb, pec)) return false;
  *word = static_cast<uint16_t>(lsb | (static_cast<uint16_t>(msb) << 8));
  return true;
}

}  // namespace fw
