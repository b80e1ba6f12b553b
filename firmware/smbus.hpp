#pragma once
// The ATmega328P's TWI as an SMBus master at 100 kHz (the MLX90614's maximum), with a bounded
// wait on every bus event and a nine-clock bus recovery after a timeout.
#include <stdint.h>

namespace fw {

void smbus_init();
// SMBus "read word" with PEC from a 7-bit address: START, SA+W, command, repeated START, SA+R,
// LSB, MSB, PEC, STOP. False on a NACK, a timeout, a PEC mismatch or the MLX90614 error flag.
bool smbus_read_word(uint8_t address, uint8_t command, uint16_t* word);

}  // namespace fw
