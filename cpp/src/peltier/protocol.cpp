#include "fracpp/peltier/protocol.hpp"

// Portable code: compiled for the host and by avr-g++ 5.4 (C++11, no libstdc++). Bytes are
// assembled explicitly (little-endian) so that neither the host's nor the AVR's layout of the
// structs matters.

namespace fracpp {
namespace peltier {

namespace {

// The payload sizes of docs/protocol.md.
constexpr size_t kSetOutSize = 6;
constexpr size_t kSampleSize = 4 + 4 + 2 * kSensors + 2 * kSensors + kSensors + 2 * kOutputs + 2 + 1;
constexpr size_t kConfigSize = 1 + 1 + 2 + 2 + 2 + 2 + 2;
constexpr size_t kHelloSize = 1 + 3 + 4 + kSensors + kConfigSize + 1;
constexpr size_t kBootSize = 5;
constexpr size_t kFaultSize = 2 + 4 + 1 + 2;
constexpr size_t kDiagnosticsSize = 4 + 4 + 4 * 2 + 4 + 2 + 4 * 2;
static_assert(kSampleSize + 1 <= kMaxPayload, "a status byte and a Sample must fit a frame");
static_assert(kHelloSize + 1 <= kMaxPayload, "a status byte and a HelloInfo must fit a frame");

// Sequential little-endian writer/reader over a buffer whose size the caller checked.
struct Writer {
  uint8_t* p;
  void u8(uint8_t v) { *p++ = v; }
  void u16(uint16_t v) {
    *p++ = static_cast<uint8_t>(v & 0xFFu);
    *p++ = static_cast<uint8_t>(v >> 8);
  }
  void i16(int16_t v) { u16(static_cast<uint16_t>(v)); }  // two's complement bits
  void u32(uint32_t v) {
    u16(static_cast<uint16_t>(v & 0xFFFFu));
    u16(static_cast<uint16_t>(v >> 16));
  }
};

struct Reader {
  const uint8_t* p;
  uint8_t u8() { return *p++; }
  uint16_t u16() {
    const uint16_t lo = p[0];
    const uint16_t hi = p[1];
    p += 2;
    return static_cast<uint16_t>(lo | static_cast<uint16_t>(hi << 8));
  }
  int16_t i16() {
    const uint16_t u = u16();
    // Two's complement without relying on an implementation-defined narrowing conversion.
    return u < 0x8000u ? static_cast<int16_t>(u)
                       : static_cast<int16_t>(-static_cast<int16_t>(static_cast<uint16_t>(~u)) - 1);
  }
  uint32_t u32() {
    const uint32_t lo = u16();
    const uint32_t hi = u16();
    return lo | (hi << 16);
  }
};

void write_config(Writer& w, const Config& v) {
  w.u8(v.output_limit);
  w.u8(v.slew_limit);
  w.u16(v.t_max_raw);
  w.u16(v.t_min_raw);
  w.u16(v.lease_min_ms);
  w.u16(v.lease_max_ms);
  w.u16(v.stale_ms);
}

void read_config(Reader& r, Config* v) {
  v->output_limit = r.u8();
  v->slew_limit = r.u8();
  v->t_max_raw = r.u16();
  v->t_min_raw = r.u16();
  v->lease_min_ms = r.u16();
  v->lease_max_ms = r.u16();
  v->stale_ms = r.u16();
}

ResetCause to_reset_cause(uint8_t b) {
  return b <= static_cast<uint8_t>(ResetCause::unknown) ? static_cast<ResetCause>(b)
                                                        : ResetCause::unknown;
}

}  // namespace

// CRC-16/CCITT-FALSE (Williams 1993, "A painless guide to CRC error detection algorithms"; the
// parameters width 16, poly 0x1021, init 0xFFFF, refin/refout false, xorout 0). A byte at a
// time without a table (no 512 bytes the AVR would have to hold in RAM): with x the byte xor
// the CRC's high byte, x ^= x >> 4 folds the polynomial's x^12 term back, and the new CRC is
// (crc << 8) ^ x ^ (x << 5) ^ (x << 12), from 0x1021 = x^12 + x^5 + 1. The eight conditional
// shifts per byte it replaces took about a quarter of the firmware's reply time.
uint16_t crc16_ccitt_false(const uint8_t* data, size_t n) {
  uint16_t crc = 0xFFFFu;
  for (size_t i = 0; i < n; ++i) {
    uint8_t x = static_cast<uint8_t>((crc >> 8) ^ data[i]);
    x = static_cast<uint8_t>(x ^ (x >> 4));
    crc = static_cast<uint16_t>((crc << 8) ^ (static_cast<uint16_t>(x) << 12) ^
                                (static_cast<uint16_t>(x) << 5) ^ x);
  }
  return crc;
}

// COBS (Cheshire & Baker, IEEE/ACM Trans. Networking 7(2), 1999): each block is a code byte c
// followed by c - 1 non-zero bytes; a block with c < 0xFF stands for those bytes and a zero,
// except the last block, whose zero is the phantom one the encoder appended.
size_t cobs_encode(const uint8_t* in, size_t n, uint8_t* out, size_t capacity) {
  if (capacity == 0) return 0;
  size_t code_at = 0;
  size_t o = 1;
  uint8_t code = 1;
  for (size_t i = 0; i < n; ++i) {
    if (in[i] == 0) {
      out[code_at] = code;
      code_at = o;
      if (o >= capacity) return 0;
      ++o;
      code = 1;
    } else {
      if (o >= capacity) return 0;
      out[o++] = in[i];
      ++code;
      // A full block of 254 data bytes; start a new one only if more input follows, so the
      // encoding of exactly 254 non-zero bytes is FF + data (no trailing 01 block).
      if (code == 0xFF && i + 1 < n) {
        out[code_at] = code;
        code_at = o;
        if (o >= capacity) return 0;
        ++o;
        code = 1;
      }
    }
  }
  out[code_at] = code;
  return o;
}

// Strict: accepts exactly what cobs_encode produces, so that a decoded message has one encoding
// (the only other form, a trailing empty 01 block after a full FF block, is refused). A zero
// byte, a block running past the end, or an empty input is malformed.
size_t cobs_decode(const uint8_t* in, size_t n, uint8_t* out, size_t capacity) {
  size_t i = 0;
  size_t o = 0;
  bool after_full_block = false;
  if (n == 0) return 0;
  while (i < n) {
    const uint8_t code = in[i];
    if (code == 0) return 0;
    const size_t end = i + code;  // index of the next code byte
    if (end > n) return 0;
    if (code == 1 && end == n && after_full_block) return 0;  // non-canonical trailing block
    ++i;
    for (; i < end; ++i) {
      if (in[i] == 0) return 0;
      if (o >= capacity) return 0;
      out[o++] = in[i];
    }
    if (code != 0xFF && i < n) {
      if (o >= capacity) return 0;
      out[o++] = 0;
    }
    after_full_block = code == 0xFF;
  }
  return o;
}

size_t encode_frame(const Frame& frame, uint8_t* out, size_t capacity) {
  if (frame.length > kMaxPayload) return 0;
  uint8_t raw[kMaxFrame];
  raw[0] = frame.version;
  raw[1] = frame.type;
  raw[2] = frame.seq;
  for (size_t k = 0; k < frame.length; ++k) raw[kHeaderSize + k] = frame.payload[k];
  const size_t body = kHeaderSize + frame.length;
  const uint16_t crc = crc16_ccitt_false(raw, body);
  raw[body] = static_cast<uint8_t>(crc & 0xFFu);
  raw[body + 1] = static_cast<uint8_t>(crc >> 8);
  if (capacity < 1) return 0;
  const size_t encoded = cobs_encode(raw, body + kCrcSize, out, capacity - 1);
  if (encoded == 0) return 0;
  out[encoded] = 0x00;
  return encoded + 1;
}

bool FrameDecoder::push(uint8_t byte) {
  if (byte != 0) {
    if (used_ < sizeof(buffer_)) {
      buffer_[used_++] = byte;
    } else {
      overflowed_ = true;
    }
    return false;
  }
  // A delimiter. Repeated delimiters (idle line, a host resynchronising) are not errors.
  const size_t used = used_;
  const bool overflowed = overflowed_;
  used_ = 0;
  overflowed_ = false;
  if (used == 0 && !overflowed) return false;
  DecodeError error = DecodeError::none;
  uint8_t raw[kMaxFrame];
  size_t n = 0;
  if (overflowed) {
    error = DecodeError::overflow;
  } else {
    n = cobs_decode(buffer_, used, raw, sizeof(raw));
    if (n == 0) {
      // Either malformed or longer than a frame can be.
      error = DecodeError::cobs;
    } else if (n < kHeaderSize + kCrcSize) {
      error = DecodeError::too_short;
    } else {
      const size_t body = n - kCrcSize;
      const uint16_t got = static_cast<uint16_t>(raw[body] | (static_cast<uint16_t>(raw[body + 1]) << 8));
      if (crc16_ccitt_false(raw, body) != got) error = DecodeError::crc;
    }
  }
  last_error_ = error;
  if (error != DecodeError::none) {
    ++errors_;
    uint16_t& kind = by_kind_[static_cast<uint8_t>(error) - 1u];
    if (kind != 0xFFFFu) ++kind;
    return false;
  }
  frame_.version = raw[0];
  frame_.type = raw[1];
  frame_.seq = raw[2];
  frame_.length = static_cast<uint8_t>(n - kHeaderSize - kCrcSize);
  for (size_t k = 0; k < frame_.length; ++k) frame_.payload[k] = raw[kHeaderSize + k];
  return true;
}

uint16_t FrameDecoder::errors(DecodeError kind) const {
  return kind == DecodeError::none ? 0 : by_kind_[static_cast<uint8_t>(kind) - 1u];
}

void FrameDecoder::reset() {
  used_ = 0;
  overflowed_ = false;
  last_error_ = DecodeError::none;
  errors_ = 0;
  for (uint16_t& k : by_kind_) k = 0;
}

size_t pack_set_out(const SetOut& v, uint8_t* out, size_t capacity) {
  if (capacity < kSetOutSize) return 0;
  Writer w{out};
  w.i16(v.u1);
  w.i16(v.u2);
  w.u16(v.lease_ms);
  return kSetOutSize;
}

bool unpack_set_out(const uint8_t* in, size_t n, SetOut* v) {
  if (n != kSetOutSize) return false;
  Reader r{in};
  v->u1 = r.i16();
  v->u2 = r.i16();
  v->lease_ms = r.u16();
  return true;
}

size_t pack_sample(const Sample& v, uint8_t* out, size_t capacity) {
  if (capacity < kSampleSize) return 0;
  Writer w{out};
  w.u32(v.device_time_ms);
  w.u32(v.counter);
  for (int k = 0; k < kSensors; ++k) w.u16(v.object_raw[k]);
  for (int k = 0; k < kSensors; ++k) w.u16(v.ambient_raw[k]);
  for (int k = 0; k < kSensors; ++k) w.u8(v.sensor_flags[k]);
  for (int k = 0; k < kOutputs; ++k) w.i16(v.applied[k]);
  w.u16(v.fault_bits);
  w.u8(v.state_bits);
  return kSampleSize;
}

bool unpack_sample(const uint8_t* in, size_t n, Sample* v) {
  if (n != kSampleSize) return false;
  Reader r{in};
  v->device_time_ms = r.u32();
  v->counter = r.u32();
  for (int k = 0; k < kSensors; ++k) v->object_raw[k] = r.u16();
  for (int k = 0; k < kSensors; ++k) v->ambient_raw[k] = r.u16();
  for (int k = 0; k < kSensors; ++k) v->sensor_flags[k] = r.u8();
  for (int k = 0; k < kOutputs; ++k) v->applied[k] = r.i16();
  v->fault_bits = r.u16();
  v->state_bits = r.u8();
  return true;
}

size_t pack_config(const Config& v, uint8_t* out, size_t capacity) {
  if (capacity < kConfigSize) return 0;
  Writer w{out};
  write_config(w, v);
  return kConfigSize;
}

bool unpack_config(const uint8_t* in, size_t n, Config* v) {
  if (n != kConfigSize) return false;
  Reader r{in};
  read_config(r, v);
  return true;
}

size_t pack_hello(const HelloInfo& v, uint8_t* out, size_t capacity) {
  if (capacity < kHelloSize) return 0;
  Writer w{out};
  w.u8(v.protocol_version);
  w.u8(v.firmware_major);
  w.u8(v.firmware_minor);
  w.u8(v.firmware_patch);
  w.u32(v.board_id);
  for (int k = 0; k < kSensors; ++k) w.u8(v.sensor_address[k]);
  write_config(w, v.config);
  w.u8(static_cast<uint8_t>(v.reset_cause));
  return kHelloSize;
}

bool unpack_hello(const uint8_t* in, size_t n, HelloInfo* v) {
  if (n != kHelloSize) return false;
  Reader r{in};
  v->protocol_version = r.u8();
  v->firmware_major = r.u8();
  v->firmware_minor = r.u8();
  v->firmware_patch = r.u8();
  v->board_id = r.u32();
  for (int k = 0; k < kSensors; ++k) v->sensor_address[k] = r.u8();
  read_config(r, &v->config);
  v->reset_cause = to_reset_cause(r.u8());
  return true;
}

size_t pack_boot(const BootInfo& v, uint8_t* out, size_t capacity) {
  if (capacity < kBootSize) return 0;
  Writer w{out};
  w.u8(v.protocol_version);
  w.u8(v.firmware_major);
  w.u8(v.firmware_minor);
  w.u8(v.firmware_patch);
  w.u8(static_cast<uint8_t>(v.reset_cause));
  return kBootSize;
}

bool unpack_boot(const uint8_t* in, size_t n, BootInfo* v) {
  if (n != kBootSize) return false;
  Reader r{in};
  v->protocol_version = r.u8();
  v->firmware_major = r.u8();
  v->firmware_minor = r.u8();
  v->firmware_patch = r.u8();
  v->reset_cause = to_reset_cause(r.u8());
  return true;
}

size_t pack_fault(const FaultInfo& v, uint8_t* out, size_t capacity) {
  if (capacity < kFaultSize) return 0;
  Writer w{out};
  w.u16(v.fault_bits);
  w.u32(v.device_time_ms);
  w.u8(v.sensor);
  w.u16(v.raw_value);
  return kFaultSize;
}

bool unpack_fault(const uint8_t* in, size_t n, FaultInfo* v) {
  if (n != kFaultSize) return false;
  Reader r{in};
  v->fault_bits = r.u16();
  v->device_time_ms = r.u32();
  v->sensor = r.u8();
  v->raw_value = r.u16();
  return true;
}

size_t pack_diagnostics(const Diagnostics& v, uint8_t* out, size_t capacity) {
  if (capacity < kDiagnosticsSize) return 0;
  Writer w{out};
  w.u32(v.frames_received);
  w.u32(v.decode_errors);
  w.u16(v.overflow_errors);
  w.u16(v.cobs_errors);
  w.u16(v.short_errors);
  w.u16(v.crc_errors);
  w.u32(v.duplicates);
  w.u16(v.rx_overruns);
  w.u16(v.envelope_t_max_raw);
  w.u16(v.envelope_t_min_raw);
  w.u16(v.envelope_lease_max_ms);
  w.u16(v.envelope_stale_max_ms);
  return kDiagnosticsSize;
}

bool unpack_diagnostics(const uint8_t* in, size_t n, Diagnostics* v) {
  if (n != kDiagnosticsSize) return false;
  Reader r{in};
  v->frames_received = r.u32();
  v->decode_errors = r.u32();
  v->overflow_errors = r.u16();
  v->cobs_errors = r.u16();
  v->short_errors = r.u16();
  v->crc_errors = r.u16();
  v->duplicates = r.u32();
  v->rx_overruns = r.u16();
  v->envelope_t_max_raw = r.u16();
  v->envelope_t_min_raw = r.u16();
  v->envelope_lease_max_ms = r.u16();
  v->envelope_stale_max_ms = r.u16();
  return true;
}

}  // namespace peltier
}  // namespace fracpp
