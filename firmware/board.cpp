#include "board.hpp"

#include <avr/eeprom.h>
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/wdt.h>
#include <util/atomic.h>

#include "smbus.hpp"
#include "smbus_pec.hpp"
#include "uart.hpp"

namespace pt = fracpp::peltier;

// MCUSR as found at reset, saved before anything clears it (avr-libc's <avr/wdt.h> notes: after
// a watchdog reset the watchdog stays on, so it is switched off this early too).
uint8_t fw_mcusr_at_boot __attribute__((section(".noinit")));
extern "C" void fw_save_mcusr() __attribute__((naked, used, section(".init3")));
extern "C" void fw_save_mcusr() {
  fw_mcusr_at_boot = MCUSR;
  MCUSR = 0;
  wdt_disable();
}

namespace {
volatile uint32_t millis_count = 0;
constexpr uint8_t kSensorAddress[pt::kSensors] = {0x5A, 0x5B, 0x5C, 0x5D};
}  // namespace

ISR(TIMER0_COMPA_vect) { millis_count = millis_count + 1; }

namespace fw {

void Board::init() {
  // Outputs first, all low: both bridges off before anything else runs.
  PORTB &= static_cast<uint8_t>(~(_BV(PB0) | _BV(PB1) | _BV(PB5)));
  PORTD &= static_cast<uint8_t>(~(_BV(PD3) | _BV(PD4) | _BV(PD5) | _BV(PD7)));
  DDRB |= _BV(PB0) | _BV(PB1) | _BV(PB5);
  DDRD |= _BV(PD3) | _BV(PD4) | _BV(PD5) | _BV(PD6) | _BV(PD7);
  PORTD |= _BV(PD6);  // fans on

  TCCR1A = _BV(COM1A1) | _BV(WGM10);  // phase-correct 8-bit PWM on OC1A
  TCCR1B = _BV(CS10);
  OCR1A = 0;
  TCCR2A = _BV(COM2B1) | _BV(WGM20);  // phase-correct PWM on OC2B
  TCCR2B = _BV(CS20);
  OCR2B = 0;

  TCCR0A = _BV(WGM01);  // CTC
  OCR0A = 249;
  TCCR0B = _BV(CS01) | _BV(CS00);  // / 64
  TIMSK0 = _BV(OCIE0A);

  uart_init();
  smbus_init();
}

uint32_t Board::millis() {
  uint32_t v;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { v = millis_count; }
  return v;
}

void Board::write_outputs(int16_t u1, int16_t u2) {
  const int16_t lim = pt::kOutputMax;
  if (u1 > lim) u1 = lim;
  if (u1 < -lim) u1 = -lim;
  if (u2 > lim) u2 = lim;
  if (u2 < -lim) u2 = -lim;
  // Duty to 0 before a direction pin changes, so the bridge never sees a reversed full duty;
  // an unchanged direction keeps the PWM running without a gap.
  const int8_t d1 = u1 > 0 ? 1 : (u1 < 0 ? -1 : 0);
  const int8_t d2 = u2 > 0 ? 1 : (u2 < 0 ? -1 : 0);
  if (d1 != direction_[0]) OCR1A = 0;
  if (d2 != direction_[1]) OCR2B = 0;
  direction_[0] = d1;
  direction_[1] = d2;
  if (u1 > 0) {
    PORTB &= static_cast<uint8_t>(~_BV(PB0));
    PORTD |= _BV(PD7);
  } else if (u1 < 0) {
    PORTD &= static_cast<uint8_t>(~_BV(PD7));
    PORTB |= _BV(PB0);
  } else {
    PORTD &= static_cast<uint8_t>(~_BV(PD7));
    PORTB &= static_cast<uint8_t>(~_BV(PB0));
  }
  if (u2 > 0) {
    PORTD = static_cast<uint8_t>((PORTD & ~_BV(PD5)) | _BV(PD4));
  } else if (u2 < 0) {
    PORTD = static_cast<uint8_t>((PORTD & ~_BV(PD4)) | _BV(PD5));
  } else {
    PORTD &= static_cast<uint8_t>(~(_BV(PD4) | _BV(PD5)));
  }
  OCR1A = static_cast<uint8_t>(u1 < 0 ? -u1 : u1);
  OCR2B = static_cast<uint8_t>(u2 < 0 ? -u2 : u2);
  if (u1 != 0 || u2 != 0) {
    PORTB |= _BV(PB5);
  } else {
    PORTB &= static_cast<uint8_t>(~_BV(PB5));
  }
}

bool Board::read_sensor(uint8_t index, uint16_t* object_raw, uint16_t* ambient_raw) {
  if (index >= pt::kSensors) return false;
  const uint8_t sa = kSensorAddress[index];
  uint16_t object = 0, ambient = 0;
  if (!smbus_read_word(sa, kMlxRamObject, &object)) return false;
  if (!smbus_read_word(sa, kMlxRamAmbient, &ambient)) return false;
  *object_raw = object;
  *ambient_raw = ambient;
  return true;
}

void Board::write_bytes(const uint8_t* data, size_t n) { uart_write(data, n); }

// Bytes 0..3 of the EEPROM, little-endian; an erased EEPROM (all 0xFF) reads as board 0.
uint32_t Board::board_id() {
  const uint32_t id = eeprom_read_dword(reinterpret_cast<const uint32_t*>(0));
  return id == 0xFFFFFFFFu ? 0 : id;
}

uint8_t Board::sensor_address(uint8_t index) { return index < pt::kSensors ? kSensorAddress[index] : 0; }

pt::ResetCause Board::reset_cause() {
  const uint8_t f = fw_mcusr_at_boot;
  if (f & _BV(WDRF)) return pt::ResetCause::watchdog;
  if (f & _BV(PORF)) return pt::ResetCause::power_on;
  if (f & _BV(BORF)) return pt::ResetCause::brown_out;
  if (f & _BV(EXTRF)) return pt::ResetCause::external;
  return pt::ResetCause::unknown;  // e.g. the bootloader cleared MCUSR before starting us
}

uint16_t Board::rx_overruns() { return uart_rx_overruns(); }

}  // namespace fw
