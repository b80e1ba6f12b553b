#pragma once
// The device side of the protocol: state machine, leases, limits and interlocks, written
// against an abstract Hardware. The same code runs in the AVR firmware (firmware/) and in the
// host emulator (fracpp-peltier-emu). Portable: no heap, no exceptions, no STL.
#include "fracpp/peltier/protocol.hpp"

namespace fracpp {
namespace peltier {

// What the core needs from a board. Implemented by the firmware (timers, PWM, SMBus, UART)
// and by the emulator (virtual clock, simulated plant, pseudo-terminal).
class Hardware {
 public:
  virtual uint32_t millis() = 0;                                 // monotonic device time
  virtual void write_outputs(int16_t u1, int16_t u2) = 0;        // -255..255 PWM counts
  // One MLX90614 read (object and ambient, raw 0.02 K); false on bus timeout or PEC error.
  virtual bool read_sensor(uint8_t index, uint16_t* object_raw, uint16_t* ambient_raw) = 0;
  virtual void write_bytes(const uint8_t* data, size_t n) = 0;   // to the serial line
  virtual uint32_t board_id() = 0;
  virtual uint8_t sensor_address(uint8_t index) = 0;
  virtual ResetCause reset_cause() = 0;

 protected:
  ~Hardware() = default;
};

constexpr uint8_t kFirmwareMajor = 1;
constexpr uint8_t kFirmwareMinor = 0;
constexpr uint8_t kFirmwarePatch = 0;

Config default_config();

class DeviceCore {
 public:
  explicit DeviceCore(Hardware& hardware);
  // Safe state (disarmed, outputs 0, default config) and an unsolicited BOOT frame.
  void begin();
  // Feed one received byte; complete frames are handled at once (replies written).
  void on_byte(uint8_t byte);
  // Call as often as possible: sensor round-robin, lease expiry, interlocks, slew, streaming.
  void poll();

  // Inspection (tests, emulator status).
  bool armed() const { return armed_; }
  uint16_t fault_bits() const { return fault_bits_; }
  int16_t applied(int k) const { return applied_[k]; }
  const Config& config() const { return config_; }
  uint32_t frames_received() const { return frames_received_; }
  uint32_t decode_errors() const { return decoder_.errors(); }

 private:
  // Implementation details are the core's; this layout is a suggestion, not a contract.
  Hardware& hw_;
  FrameDecoder decoder_;
  Config config_{};
  bool armed_ = false;
  uint16_t fault_bits_ = 0;
  int16_t target_[kOutputs] = {0, 0};
  int16_t applied_[kOutputs] = {0, 0};
  uint32_t lease_deadline_ms_ = 0;
  bool lease_expired_ = false;
  uint32_t last_slew_ms_ = 0;
  uint16_t stream_period_ms_ = 0;
  uint32_t next_stream_ms_ = 0;
  uint8_t unsolicited_seq_ = 0;
  uint32_t counter_ = 0;
  uint8_t next_sensor_ = 0;
  uint32_t next_sensor_ms_ = 0;
  uint16_t object_raw_[kSensors] = {0, 0, 0, 0};
  uint16_t ambient_raw_[kSensors] = {0, 0, 0, 0};
  uint8_t sensor_flags_[kSensors] = {0, 0, 0, 0};
  uint32_t last_good_ms_[kSensors] = {0, 0, 0, 0};
  uint32_t frames_received_ = 0;
};

}  // namespace peltier
}  // namespace fracpp
