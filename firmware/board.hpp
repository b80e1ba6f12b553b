#pragma once
// The Arduino Uno (ATmega328P, 16 MHz) as a fracpp::peltier::Hardware. Pin map:
//   u1: PWM D9  (PB1, OC1A, Timer1), direction D7 (PD7) = IN_A1, D8 (PB0) = IN_B1
//   u2: PWM D3  (PD3, OC2B, Timer2), direction D4 (PD4) = IN_A2, D5 (PD5) = IN_B2
//   fans: D6 (PD6) driven high at boot (constant speed); LED D13 (PB5) lit while an output is on
//   SMBus: A4 = SDA (PC4), A5 = SCL (PC5), external pull-ups; MLX90614 at 0x5A, 0x5B, 0x5C, 0x5D
//   serial: D0/D1 (USART0) through the Uno's USB bridge, 250000 baud 8N1
// PWM: 8-bit phase-correct, no prescaler: 16 MHz / 510 = 31.37 kHz on both timers.
// Time: Timer0 in CTC mode, 16 MHz / 64 / 250 = exactly 1 kHz.
#include "fracpp/peltier/device_core.hpp"

namespace fw {

class Board final : public fracpp::peltier::Hardware {
 public:
  void init();
  uint32_t millis() override;
  void write_outputs(int16_t u1, int16_t u2) override;
  bool read_sensor(uint8_t index, uint16_t* object_raw, uint16_t* ambient_raw) override;
  void write_bytes(const uint8_t* data, size_t n) override;
  uint32_t board_id() override;
  uint8_t sensor_address(uint8_t index) override;
  fracpp::peltier::ResetCause reset_cause() override;
  uint16_t rx_overruns() override;

 private:
  int8_t direction_[2] = {0, 0};  // sign of each output as last written
};

}  // namespace fw
