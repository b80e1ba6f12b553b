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
  // One MLX90614 read (object and ambient, raw 0.02 K); false on bus timeout, PEC error or
  // the sensor's own error flag (bit 15 of the object reading).
  virtual bool read_sensor(uint8_t index, uint16_t* object_raw, uint16_t* ambient_raw) = 0;
  virtual void write_bytes(const uint8_t* data, size_t n) = 0;   // to the serial line
  virtual uint32_t board_id() = 0;
  virtual uint8_t sensor_address(uint8_t index) = 0;
  virtual ResetCause reset_cause() = 0;
  // Bytes the receive buffer dropped because it was full (DIAGNOSTICS); 0 where none can be.
  virtual uint16_t rx_overruns() { return 0; }

 protected:
  ~Hardware() = default;
};

constexpr uint8_t kFirmwareMajor = 1;
constexpr uint8_t kFirmwareMinor = 0;
constexpr uint8_t kFirmwarePatch = 0;

// Timing of the core (docs/protocol.md, "Timing").
constexpr uint16_t kSensorPeriodMs = 4;     // one sensor read per period, round robin (16 ms a sweep)
constexpr uint8_t kSensorErrorLimit = 3;    // consecutive failed reads of a sensor that trip fault_sensor_error
constexpr uint16_t kStreamMinMs = 10;       // STREAM period bounds (0 stops streaming)
constexpr uint16_t kStreamMaxMs = 60000;
constexpr uint16_t kLeaseFloorMs = 5;       // SET_CONFIG may not set lease_min_ms below it
constexpr uint16_t kStaleFloorMs = 50;      // nor stale_ms below it (a sweep is 16 ms)

// The safety envelope, fixed when the firmware is built (docs/protocol.md, Config): SET_CONFIG
// may tighten these limits but never widen them (bad_value outside, nothing changes).
constexpr uint16_t kEnvelopeTMaxRaw = 17658;     // 353.16 K = 80.01 degC: the highest t_max_raw
constexpr uint16_t kEnvelopeTMinRaw = 13658;     // 273.16 K = 0.01 degC: the lowest t_min_raw
constexpr uint16_t kEnvelopeLeaseMaxMs = 10000;  // the longest lease_max_ms
constexpr uint16_t kEnvelopeStaleMaxMs = 1000;   // the longest stale_ms

// Stuck-sensor check (docs/protocol.md, Interlocks): a sustained step of at least
// kStuckStepCounts on an output must move each of its two sensors' object readings by a count
// within kStuckWindowMs; a step is abandoned when the output comes back within half of it.
constexpr int16_t kStuckStepCounts = 100;
constexpr uint16_t kStuckWindowMs = 5000;

// The defaults in force after begin(): output_limit 255, slew_limit 0 (none), T_max 70 degC,
// T_min 5 degC, leases 10 .. 10000 ms, stale after 500 ms.
Config default_config();

// Replies (type = command | kReplyBit, the command's seq, version kProtocolVersion):
//   payload[0] = Status; then, only when the status is ok, the command's reply data
//   (HELLO: HelloInfo; SET_AND_READ and SAMPLE: Sample; SET_CONFIG: Config as applied).
//   Status::faulted is followed by the u16 fault bits; Status::bad_version by the device's
//   protocol version (u8). Every other non-ok status has no further bytes.
// Safety: outputs are non-zero only while armed and unfaulted. A fault latches, disarms and cuts
// the outputs at once (no slew); CLEAR_FAULT clears only when no interlock condition holds,
// and the host must ARM again. Lease expiry zeroes the outputs and sets state_lease_expired
// until the next accepted SET_OUT/SET_AND_READ.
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
  bool lease_expired() const { return lease_expired_; }
  uint16_t stream_period_ms() const { return stream_period_ms_; }
  // Repeated commands (same version, type, seq and payload as the last one handled) answered
  // from the reply cache instead of being executed again.
  uint32_t duplicates() const { return duplicates_; }

 private:
  void handle(const Frame& in);
  void reply(const Frame& in, Status status, const uint8_t* data, size_t n);
  void reply_status(const Frame& in, Status status);
  void send(uint8_t type, uint8_t seq, const uint8_t* payload, size_t n, bool keep = false);
  bool is_repeat(const Frame& in) const;
  void fill_sample(Sample* s);
  bool accept_set_out(const Frame& in, uint32_t now);
  uint16_t conditions(uint32_t now, uint8_t* sensor, uint16_t* value) const;
  void check_interlocks(uint32_t now);
  void check_stuck(uint32_t now);
  void cut_outputs();
  void update_outputs(uint32_t now);
  void read_next_sensor(uint32_t now);
  void read_sensor_now(uint8_t k, uint32_t now);
  void update_flags(uint32_t now);

  Hardware& hw_;
  FrameDecoder decoder_;
  Config config_{};
  bool armed_ = false;
  uint16_t fault_bits_ = 0;
  int16_t target_[kOutputs] = {0, 0};
  int16_t applied_[kOutputs] = {0, 0};
  int16_t written_[kOutputs] = {0, 0};
  bool outputs_written_ = false;
  uint32_t lease_deadline_ms_ = 0;
  bool lease_active_ = false;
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
  uint8_t failures_[kSensors] = {0, 0, 0, 0};
  bool have_reading_[kSensors] = {false, false, false, false};
  uint32_t last_good_ms_[kSensors] = {0, 0, 0, 0};
  // Stuck-sensor check: per output the level a step is measured from, whether a window runs,
  // its start and the level at its start; per sensor the reading at the start of its output's
  // window. Bit masks over the sensors: moved during the window, judged stuck.
  int16_t stuck_ref_[kOutputs] = {0, 0};
  int16_t stuck_level_[kOutputs] = {0, 0};
  bool stuck_watch_[kOutputs] = {false, false};
  uint32_t stuck_start_ms_[kOutputs] = {0, 0};
  uint16_t stuck_raw_[kSensors] = {0, 0, 0, 0};
  uint8_t moved_ = 0;
  uint8_t stuck_ = 0;
  uint32_t frames_received_ = 0;
  // Exactly-once replies: the last command (header and payload itself: a CRC match is not
  // identity) and its encoded reply.
  bool last_valid_ = false;
  uint8_t last_version_ = 0, last_type_ = 0, last_seq_ = 0, last_length_ = 0;
  uint8_t last_payload_[kMaxPayload] = {};
  uint8_t last_reply_[kMaxEncoded] = {};
  size_t last_reply_length_ = 0;
  uint32_t duplicates_ = 0;
};

}  // namespace peltier
}  // namespace fracpp
