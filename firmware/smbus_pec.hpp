#pragma once
// SMBus packet error code and the MLX90614 word format, portable so that the host tests check
// them too (tests/cpp/peltier_protocol_test.cpp).
#include <stdint.h>
#include <stddef.h>

namespace fw {

// SMBus 2.0 PEC: CRC-8, polynomial x^8 + x^2 + x + 1 (0x07), initial value 0, over every byte
// of the transaction including the address bytes (SMBus specification 2.0, section 5.4.3.3).
inline uint8_t smbus_pec(const uint8_t* data, size_t n) {
  uint8_t crc = 0;
  for (size_t i = 0; i < n; ++i) {
    crc = static_cast<uint8_t>(crc ^ data[i]);
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x80u) ? static_cast<uint8_t>((crc << 1) ^ 0x07u) : static_cast<uint8_t>(crc << 1);
    }
  }
  return crc;
}

// MLX90614 RAM addresses (datasheet, section 8.3.3): Ta ambient, Tobj1 object.
constexpr uint8_t kMlxRamAmbient = 0x06;
constexpr uint8_t kMlxRamObject = 0x07;

// Check one "read word" transaction as received: sa is the 7-bit address, command the RAM
// address, lsb/msb/pec the three bytes read. The word is valid when the PEC matches and the
// error flag (bit 15, set by the sensor on an internal fault) is clear.
inline bool mlx_word_valid(uint8_t sa, uint8_t command, uint8_t lsb, uint8_t msb, uint8_t pec) {
  const uint8_t bytes[5] = {static_cast<uint8_t>(sa << 1), command, static_cast<uint8_t>((sa << 1) | 1u), lsb, msb};
  return smbus_pec(bytes, 5) == pec && (msb & 0x80u) == 0;
}

}  // namespace fw
