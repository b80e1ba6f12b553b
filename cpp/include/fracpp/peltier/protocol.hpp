#pragma once
// The Peltier board's serial protocol (docs/protocol.md): binary frames, little-endian,
//   version | type | seq | payload | CRC-16/CCITT-FALSE (over version..payload, sent LSB first)
// COBS-encoded and ended by one 0x00 delimiter. A decoded frame is at most kMaxFrame bytes so
// that it fits the ATmega328P's 64-byte receive buffer.
//
// Portable: compiled for the host, the emulator and the AVR firmware (avr-gcc, no libstdc++).
// Only C headers; no heap, no exceptions, no STL containers.
#include <stddef.h>
#include <stdint.h>

namespace fracpp {
namespace peltier {

constexpr uint8_t kProtocolVersion = 1;
constexpr size_t kMaxFrame = 64;                       // decoded: header + payload + CRC
constexpr size_t kHeaderSize = 3;                      // version, type, seq
constexpr size_t kCrcSize = 2;
constexpr size_t kMaxPayload = kMaxFrame - kHeaderSize - kCrcSize;  // 59
constexpr size_t kMaxEncoded = kMaxFrame + kMaxFrame / 254 + 2;      // COBS overhead + 0x00

constexpr int16_t kOutputMax = 255;                    // PWM counts, bidirectional
constexpr double kRawKelvin = 0.02;                    // MLX90614 raw unit, K per count
constexpr int kSensors = 4;
constexpr int kOutputs = 2;

// Host -> device commands. Every reply has type (command | kReplyBit), the command's seq,
// and the status byte as its first payload byte.
enum class MsgType : uint8_t {
  hello = 0x01,
  arm = 0x02,
  disarm = 0x03,
  set_out = 0x04,       // payload SetOut; doubles as the heartbeat (renews the lease)
  set_and_read = 0x05,  // payload SetOut; reply: status + Sample
  sample = 0x06,        // reply: status + Sample
  stream = 0x07,        // payload u16 period_ms (0 stops); samples arrive as stream_sample
  set_config = 0x08,    // payload Config; reply: status + Config as applied
  clear_fault = 0x09,
  diagnostics = 0x0A,   // reply: status + Diagnostics (link counters and the safety envelope)
  // Unsolicited device -> host frames (seq is the device's own counter).
  boot = 0x40,          // payload BootInfo
  fault = 0x41,         // payload FaultInfo, sent when a fault latches
  stream_sample = 0x42  // payload Sample
};
constexpr uint8_t kReplyBit = 0x80;

enum class Status : uint8_t {
  ok = 0,
  bad_length = 1,
  bad_value = 2,
  not_armed = 3,
  faulted = 4,
  unknown_type = 5,
  bad_version = 6
};

// Fault bits (latched until CLEAR_FAULT; outputs are cut while any is set).
enum FaultBit : uint16_t {
  fault_over_temperature = 1u << 0,
  fault_under_temperature = 1u << 1,
  fault_sensor_error = 1u << 2,
  fault_sensor_stale = 1u << 3,
  fault_sensor_stuck = 1u << 4   // a reading did not move after a sustained step of its Peltier
};
// Per-sensor flags in a Sample.
enum SensorFlag : uint8_t {
  sensor_ok = 1u << 0,
  sensor_read_error = 1u << 1,   // last read failed (bus timeout or PEC mismatch)
  sensor_stale = 1u << 2,        // not a current reading: none for longer than stale_ms, or never
  sensor_unread = 1u << 3,       // never read since boot: the temperature fields are 0, not a reading
  sensor_stuck = 1u << 4         // judged frozen (fault_sensor_stuck) until CLEAR_FAULT
};
// State bits in a Sample.
enum StateBit : uint8_t {
  state_armed = 1u << 0,
  state_lease_expired = 1u << 1, // outputs zeroed because the host's lease ran out
  state_streaming = 1u << 2
};

enum class ResetCause : uint8_t { power_on = 0, external = 1, brown_out = 2, watchdog = 3, unknown = 4 };

struct SetOut {
  int16_t u1, u2;       // -255 .. 255 (limited further by Config::output_limit)
  uint16_t lease_ms;    // outputs return to 0 when no SET_OUT/SET_AND_READ arrives within it
};

struct Sample {
  uint32_t device_time_ms;
  uint32_t counter;                  // samples taken since boot
  uint16_t object_raw[kSensors];     // 0.02 K units
  uint16_t ambient_raw[kSensors];
  uint8_t sensor_flags[kSensors];
  int16_t applied[kOutputs];         // outputs actually applied (after limits and slew)
  uint16_t fault_bits;
  uint8_t state_bits;
};

struct Config {
  uint8_t output_limit;      // |u| <= output_limit <= 255
  uint8_t slew_limit;        // max change of an output per millisecond, counts (0: none)
  uint16_t t_max_raw;        // interlock: any object temperature above it trips
  uint16_t t_min_raw;        // interlock: any object temperature below it trips
  uint16_t lease_min_ms;     // accepted lease range
  uint16_t lease_max_ms;
  uint16_t stale_ms;         // a sensor without a good read for this long is stale
};

struct HelloInfo {
  uint8_t protocol_version;
  uint8_t firmware_major, firmware_minor, firmware_patch;
  uint32_t board_id;
  uint8_t sensor_address[kSensors];  // SMBus addresses
  Config config;                     // the limits in force
  ResetCause reset_cause;
};

struct BootInfo {
  uint8_t protocol_version;
  uint8_t firmware_major, firmware_minor, firmware_patch;
  ResetCause reset_cause;
};

struct FaultInfo {
  uint16_t fault_bits;
  uint32_t device_time_ms;
  uint8_t sensor;            // sensor that tripped (0xFF: none)
  uint16_t raw_value;        // its reading
};

// The device's link counters since boot and the compile-time safety envelope (DIAGNOSTICS).
struct Diagnostics {
  uint32_t frames_received;   // valid frames decoded (repeats included)
  uint32_t decode_errors;     // fragments dropped by the decoder, all kinds
  uint16_t overflow_errors;   // ... longer than a frame can be (each saturates at 65535)
  uint16_t cobs_errors;       // ... not a canonical COBS encoding
  uint16_t short_errors;      // ... shorter than header + CRC
  uint16_t crc_errors;        // ... with a CRC mismatch
  uint32_t duplicates;        // repeated commands answered from the reply cache
  uint16_t rx_overruns;       // bytes lost because the receive buffer was full (0 on the emulator)
  uint16_t envelope_t_max_raw;     // the highest t_max_raw SET_CONFIG accepts
  uint16_t envelope_t_min_raw;     // the lowest t_min_raw
  uint16_t envelope_lease_max_ms;  // the longest lease_max_ms
  uint16_t envelope_stale_max_ms;  // the longest stale_ms
};

// A decoded frame.
struct Frame {
  uint8_t version;
  uint8_t type;
  uint8_t seq;
  uint8_t length;            // payload bytes
  uint8_t payload[kMaxPayload];
};

uint16_t crc16_ccitt_false(const uint8_t* data, size_t n);

// COBS (Cheshire & Baker 1999). Return bytes written, or 0 when the output does not fit or the
// input is malformed. Encoding does not append the 0x00 delimiter. Decoding is strict: it accepts
// exactly what cobs_encode produces (so every message has one encoding); the encoding of the
// empty message, 01, also returns 0.
size_t cobs_encode(const uint8_t* in, size_t n, uint8_t* out, size_t capacity);
size_t cobs_decode(const uint8_t* in, size_t n, uint8_t* out, size_t capacity);

// Frame -> COBS bytes followed by the 0x00 delimiter; 0 if it does not fit.
size_t encode_frame(const Frame& frame, uint8_t* out, size_t capacity);

enum class DecodeError : uint8_t { none = 0, overflow, cobs, too_short, crc };

// Byte-at-a-time decoder with a fixed buffer. push() returns true when a delimiter completes
// a frame that passes COBS and CRC checks; frame() is then valid until the next push().
// Anything else is counted and dropped; resynchronises on the next 0x00.
// The version byte is not judged here: the receiver answers a foreign version with
// Status::bad_version (device) or a version error (host).
class FrameDecoder {
 public:
  bool push(uint8_t byte);
  const Frame& frame() const { return frame_; }
  DecodeError last_error() const { return last_error_; }
  uint32_t errors() const { return errors_; }
  // Errors of one kind since the last reset(), saturating at 65535 (0 for DecodeError::none).
  uint16_t errors(DecodeError kind) const;
  void reset();

 private:
  uint8_t buffer_[kMaxEncoded];
  size_t used_ = 0;
  bool overflowed_ = false;
  Frame frame_{};
  DecodeError last_error_ = DecodeError::none;
  uint32_t errors_ = 0;
  uint16_t by_kind_[4] = {0, 0, 0, 0};  // overflow, cobs, too_short, crc
};

// Payload (de)serialisation, little-endian. pack_* return the bytes written (0 if capacity is
// too small); unpack_* return false on a wrong length.
size_t pack_set_out(const SetOut& v, uint8_t* out, size_t capacity);
bool unpack_set_out(const uint8_t* in, size_t n, SetOut* v);
size_t pack_sample(const Sample& v, uint8_t* out, size_t capacity);
bool unpack_sample(const uint8_t* in, size_t n, Sample* v);
size_t pack_config(const Config& v, uint8_t* out, size_t capacity);
bool unpack_config(const uint8_t* in, size_t n, Config* v);
size_t pack_hello(const HelloInfo& v, uint8_t* out, size_t capacity);
bool unpack_hello(const uint8_t* in, size_t n, HelloInfo* v);
size_t pack_boot(const BootInfo& v, uint8_t* out, size_t capacity);
bool unpack_boot(const uint8_t* in, size_t n, BootInfo* v);
size_t pack_fault(const FaultInfo& v, uint8_t* out, size_t capacity);
bool unpack_fault(const uint8_t* in, size_t n, FaultInfo* v);
size_t pack_diagnostics(const Diagnostics& v, uint8_t* out, size_t capacity);
bool unpack_diagnostics(const uint8_t* in, size_t n, Diagnostics* v);

}  // namespace peltier
}  // namespace fracpp
