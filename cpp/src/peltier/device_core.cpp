#include "fracpp/peltier/device_core.hpp"

// Portable: compiled for the host (emulator, tests) and by avr-g++ 5.4 for the ATmega328P.
// No heap, no exceptions, no library beyond <stdint.h>/<stddef.h>.

namespace fracpp {
namespace peltier {

namespace {

// millis() wraps after 2^32 ms (49.7 days): compare through the unsigned difference, which is
// exact modulo 2^32, and treat a difference below 2^31 as "not earlier".
bool reached(uint32_t now, uint32_t deadline) { return static_cast<uint32_t>(now - deadline) < 0x80000000u; }

int16_t clamp_magnitude(int16_t u, int16_t limit) {
  if (u > limit) return limit;
  if (u < -limit) return static_cast<int16_t>(-limit);
  return u;
}

constexpr uint16_t kDefaultTMaxRaw = 17158;  // 343.16 K = 70.01 degC
constexpr uint16_t kDefaultTMinRaw = 13908;  // 278.16 K = 5.01 degC

}  // namespace

Config default_config() {
  Config c{};
  c.output_limit = 255;
  c.slew_limit = 0;
  c.t_max_raw = kDefaultTMaxRaw;
  c.t_min_raw = kDefaultTMinRaw;
  c.lease_min_ms = 10;
  c.lease_max_ms = 10000;
  c.stale_ms = 500;
  return c;
}

DeviceCore::DeviceCore(Hardware& hardware) : hw_(hardware), config_(default_config()) {}

void DeviceCore::begin() {
  const uint32_t now = hw_.millis();
  decoder_.reset();
  last_valid_ = false;
  last_reply_length_ = 0;
  duplicates_ = 0;
  config_ = default_config();
  armed_ = false;
  fault_bits_ = 0;
  for (int k = 0; k < kOutputs; ++k) {
    target_[k] = 0;
    applied_[k] = 0;
  }
  outputs_written_ = false;
  lease_active_ = false;
  lease_expired_ = false;
  last_slew_ms_ = now;
  stream_period_ms_ = 0;
  counter_ = 0;
  next_sensor_ = 0;
  next_sensor_ms_ = now;
  for (int k = 0; k < kSensors; ++k) {
    object_raw_[k] = 0;
    ambient_raw_[k] = 0;
    sensor_flags_[k] = 0;
    failures_[k] = 0;
    have_reading_[k] = false;
    last_good_ms_[k] = now;  // staleness counts from boot until a first good read
  }
  for (int j = 0; j < kOutputs; ++j) {
    stuck_ref_[j] = 0;
    stuck_level_[j] = 0;
    stuck_watch_[j] = false;
  }
  moved_ = 0;
  stuck_ = 0;
  frames_received_ = 0;
  update_outputs(now);
  // One reading of every sensor before the first frame, so that no reply carries a
  // placeholder; a sensor whose read fails here stays flagged unread (and stale).
  for (uint8_t k = 0; k < kSensors; ++k) read_sensor_now(k, now);
  next_sensor_ms_ = now + kSensorPeriodMs;
  update_flags(now);

  unsolicited_seq_ = 0;  // every boot restarts the unsolicited counter: BOOT has seq 0
  BootInfo boot{};
  boot.protocol_version = kProtocolVersion;
  boot.firmware_major = kFirmwareMajor;
  boot.firmware_minor = kFirmwareMinor;
  boot.firmware_patch = kFirmwarePatch;
  boot.reset_cause = hw_.reset_cause();
  uint8_t payload[kMaxPayload];
  const size_t n = pack_boot(boot, payload, sizeof(payload));
  send(static_cast<uint8_t>(MsgType::boot), unsolicited_seq_++, payload, n);
}

// A host that lost a reply resends the command with the same seq (docs/protocol.md, retries).
// It is answered from the reply cache, not executed again: a repeated SET_AND_READ neither
// renews the lease from the later arrival nor takes a second sample, and a repeated STREAM
// keeps its phase. Only the last command is remembered (its header and payload CRC; the host
// increments seq for every new command, so consecutive commands never share a seq).
bool DeviceCore::is_repeat(const Frame& in) const {
  if (!last_valid_ || in.version != last_version_ || in.type != last_type_ || in.seq != last_seq_ ||
      in.length != last_length_) {
    return false;
  }
  for (uint8_t k = 0; k < in.length; ++k)
    if (in.payload[k] != last_payload_[k]) return false;
  return true;
}

void DeviceCore::on_byte(uint8_t byte) {
  if (!decoder_.push(byte)) return;
  ++frames_received_;
  const Frame& in = decoder_.frame();
  if (is_repeat(in)) {
    ++duplicates_;
    if (last_reply_length_ != 0) hw_.write_bytes(last_reply_, last_reply_length_);
    return;
  }
  last_valid_ = true;
  last_version_ = in.version;
  last_type_ = in.type;
  last_seq_ = in.seq;
  last_length_ = in.length;
  for (uint8_t k = 0; k < in.length; ++k) last_payload_[k] = in.payload[k];
  last_reply_length_ = 0;
  handle(in);
}

void DeviceCore::poll() {
  const uint32_t now = hw_.millis();
  read_next_sensor(now);
  check_stuck(now);
  check_interlocks(now);
  if (lease_active_ && reached(now, lease_deadline_ms_)) {
    lease_active_ = false;
    lease_expired_ = true;
    target_[0] = target_[1] = 0;
    cut_outputs();
  }
  update_outputs(now);
  if (stream_period_ms_ != 0 && reached(now, next_stream_ms_)) {
    Sample s{};
    fill_sample(&s);
    uint8_t payload[kMaxPayload];
    const size_t n = pack_sample(s, payload, sizeof(payload));
    send(static_cast<uint8_t>(MsgType::stream_sample), unsolicited_seq_++, payload, n);
    // Device-timed: the next deadline follows the schedule, not the time this one was served,
    // unless the loop fell a whole period behind (then it restarts from now, never bursts).
    next_stream_ms_ += stream_period_ms_;
    if (reached(now, next_stream_ms_)) next_stream_ms_ = now + stream_period_ms_;
  }
}

void DeviceCore::read_next_sensor(uint32_t now) {
  if (!reached(now, next_sensor_ms_)) return;
  next_sensor_ms_ += kSensorPeriodMs;
  if (reached(now, next_sensor_ms_)) next_sensor_ms_ = now + kSensorPeriodMs;
  const uint8_t k = next_sensor_;
  next_sensor_ = static_cast<uint8_t>((k + 1) % kSensors);
  read_sensor_now(k, now);
}

void DeviceCore::read_sensor_now(uint8_t k, uint32_t now) {
  uint16_t object = 0, ambient = 0;
  if (hw_.read_sensor(k, &object, &ambient)) {
    if (object != stuck_raw_[k]) moved_ = static_cast<uint8_t>(moved_ | (1u << k));
    object_raw_[k] = object;
    ambient_raw_[k] = ambient;
    have_reading_[k] = true;
    failures_[k] = 0;
    last_good_ms_[k] = now;
  } else if (failures_[k] < 0xFF) {
    ++failures_[k];
  }
}

// Sensors 0 and 1 sit on Peltier 1 (u1), sensors 2 and 3 on Peltier 2 (u2) (docs/protocol.md).
// A sustained step of an output must move its sensors' readings: a window opens when the applied
// output is kStuckStepCounts away from the level of the last window (0 at boot), runs for
// kStuckWindowMs unless the output returns within half a step of that level, and at its end
// every sensor of the output with a reading that never changed is stuck (latched until
// CLEAR_FAULT, which cannot re-check it without a new step).
void DeviceCore::check_stuck(uint32_t now) {
  for (uint8_t j = 0; j < kOutputs; ++j) {
    const int32_t u = applied_[j];
    const int32_t from_ref = u - stuck_ref_[j];
    const int32_t distance = from_ref < 0 ? -from_ref : from_ref;
    const uint8_t mine = static_cast<uint8_t>(j == 0 ? 0x03u : 0x0Cu);
    if (!stuck_watch_[j]) {
      if (distance < kStuckStepCounts) continue;
      stuck_watch_[j] = true;
      stuck_start_ms_[j] = now;
      stuck_level_[j] = static_cast<int16_t>(u);
      moved_ = static_cast<uint8_t>(moved_ & ~mine);
      for (uint8_t k = 0; k < kSensors; ++k)
        if (mine & (1u << k)) stuck_raw_[k] = object_raw_[k];
      continue;
    }
    if (distance < kStuckStepCounts / 2) {
      stuck_watch_[j] = false;  // not sustained: the output came back
      stuck_ref_[j] = static_cast<int16_t>(u);
      continue;
    }
    if (static_cast<uint32_t>(now - stuck_start_ms_[j]) < kStuckWindowMs) continue;
    stuck_watch_[j] = false;
    stuck_ref_[j] = static_cast<int16_t>(u);
    for (uint8_t k = 0; k < kSensors; ++k) {
      const uint8_t bit = static_cast<uint8_t>(1u << k);
      if ((mine & bit) && have_reading_[k] && !(moved_ & bit)) stuck_ = static_cast<uint8_t>(stuck_ | bit);
    }
  }
}

// The interlock conditions that hold now, with the first sensor involved and its reading.
uint16_t DeviceCore::conditions(uint32_t now, uint8_t* sensor, uint16_t* value) const {
  uint16_t bits = 0;
  *sensor = 0xFF;
  *value = 0;
  for (uint8_t k = 0; k < kSensors; ++k) {
    uint16_t here = 0;
    if (have_reading_[k] && object_raw_[k] > config_.t_max_raw) here |= fault_over_temperature;
    if (have_reading_[k] && object_raw_[k] < config_.t_min_raw) here |= fault_under_temperature;
    if (failures_[k] >= kSensorErrorLimit) here |= fault_sensor_error;
    if (static_cast<uint32_t>(now - last_good_ms_[k]) > config_.stale_ms) here |= fault_sensor_stale;
    if (stuck_ & (1u << k)) here |= fault_sensor_stuck;
    if (here != 0 && *sensor == 0xFF) {
      *sensor = k;
      *value = object_raw_[k];
    }
    bits = static_cast<uint16_t>(bits | here);
  }
  return bits;
}

void DeviceCore::check_interlocks(uint32_t now) {
  uint8_t sensor = 0xFF;
  uint16_t value = 0;
  const uint16_t bits = conditions(now, &sensor, &value);
  const uint16_t fresh = static_cast<uint16_t>(bits & ~fault_bits_);
  update_flags(now);
  if (fresh == 0) return;
  fault_bits_ = static_cast<uint16_t>(fault_bits_ | fresh);
  armed_ = false;
  target_[0] = target_[1] = 0;
  cut_outputs();
  FaultInfo info{};
  info.fault_bits = fault_bits_;
  info.device_time_ms = now;
  info.sensor = sensor;
  info.raw_value = value;
  uint8_t payload[kMaxPayload];
  const size_t n = pack_fault(info, payload, sizeof(payload));
  send(static_cast<uint8_t>(MsgType::fault), unsolicited_seq_++, payload, n);
}

// ok: a good last read of a current, unjudged reading; anything else says why not.
void DeviceCore::update_flags(uint32_t now) {
  for (uint8_t k = 0; k < kSensors; ++k) {
    uint8_t f = 0;
    if (failures_[k] > 0) f |= sensor_read_error;
    if (!have_reading_[k]) f |= sensor_stale | sensor_unread;
    if (static_cast<uint32_t>(now - last_good_ms_[k]) > config_.stale_ms) f |= sensor_stale;
    if (stuck_ & (1u << k)) f |= sensor_stuck;
    if (f == 0) f = sensor_ok;
    sensor_flags_[k] = f;
  }
}

// Safety paths bypass the slew limit: the outputs drop to 0 at once.
void DeviceCore::cut_outputs() {
  applied_[0] = applied_[1] = 0;
  update_outputs(hw_.millis());
}

void DeviceCore::update_outputs(uint32_t now) {
  const uint32_t elapsed = static_cast<uint32_t>(now - last_slew_ms_);
  last_slew_ms_ = now;
  const bool live = armed_ && fault_bits_ == 0;
  // The largest step the slew limit allows since the last update (2 * 255 is the widest swing).
  int32_t max_step = 510;
  if (config_.slew_limit != 0 && elapsed < 510u) {
    max_step = static_cast<int32_t>(config_.slew_limit) * static_cast<int32_t>(elapsed);
  }
  for (int k = 0; k < kOutputs; ++k) {
    const int16_t limit = config_.output_limit;
    const int32_t want = live ? clamp_magnitude(target_[k], limit) : 0;
    applied_[k] = clamp_magnitude(applied_[k], limit);  // a lowered limit holds at once
    int32_t step = want - applied_[k];
    if (!live) {
      step = -applied_[k];  // cut at once
    } else if (step > max_step) {
      step = max_step;
    } else if (step < -max_step) {
      step = -max_step;
    }
    applied_[k] = static_cast<int16_t>(applied_[k] + step);
  }
  if (!outputs_written_ || applied_[0] != written_[0] || applied_[1] != written_[1]) {
    hw_.write_outputs(applied_[0], applied_[1]);
    written_[0] = applied_[0];
    written_[1] = applied_[1];
    outputs_written_ = true;
  }
}

void DeviceCore::fill_sample(Sample* s) {
  s->device_time_ms = hw_.millis();
  s->counter = ++counter_;
  for (int k = 0; k < kSensors; ++k) {
    s->object_raw[k] = object_raw_[k];
    s->ambient_raw[k] = ambient_raw_[k];
    s->sensor_flags[k] = sensor_flags_[k];
  }
  s->applied[0] = applied_[0];
  s->applied[1] = applied_[1];
  s->fault_bits = fault_bits_;
  uint8_t state = 0;
  if (armed_) state |= state_armed;
  if (lease_expired_) state |= state_lease_expired;
  if (stream_period_ms_ != 0) state |= state_streaming;
  s->state_bits = state;
}

void DeviceCore::send(uint8_t type, uint8_t seq, const uint8_t* payload, size_t n, bool keep) {
  Frame f{};
  f.version = kProtocolVersion;
  f.type = type;
  f.seq = seq;
  f.length = static_cast<uint8_t>(n);
  for (size_t k = 0; k < n; ++k) f.payload[k] = payload[k];
  uint8_t out[kMaxEncoded];
  const size_t m = encode_frame(f, out, sizeof(out));
  if (m == 0) return;
  if (keep) {
    for (size_t k = 0; k < m; ++k) last_reply_[k] = out[k];
    last_reply_length_ = m;
  }
  hw_.write_bytes(out, m);
}

void DeviceCore::reply(const Frame& in, Status status, const uint8_t* data, size_t n) {
  uint8_t payload[kMaxPayload];
  payload[0] = static_cast<uint8_t>(status);
  size_t len = 1;
  for (size_t k = 0; k < n && len < kMaxPayload; ++k) payload[len++] = data[k];
  send(static_cast<uint8_t>(in.type | kReplyBit), in.seq, payload, len, true);
}

void DeviceCore::reply_status(const Frame& in, Status status) {
  if (status == Status::faulted) {
    const uint8_t bits[2] = {static_cast<uint8_t>(fault_bits_ & 0xFFu), static_cast<uint8_t>(fault_bits_ >> 8)};
    reply(in, status, bits, 2);
  } else if (status == Status::bad_version) {
    const uint8_t version = kProtocolVersion;
    reply(in, status, &version, 1);
  } else {
    reply(in, status, nullptr, 0);
  }
}

// SET_OUT / SET_AND_READ: validate, then renew the lease and take the new targets.
bool DeviceCore::accept_set_out(const Frame& in, uint32_t now) {
  SetOut v{};
  if (!unpack_set_out(in.payload, in.length, &v)) {
    reply_status(in, Status::bad_length);
    return false;
  }
  if (v.u1 < -kOutputMax || v.u1 > kOutputMax || v.u2 < -kOutputMax || v.u2 > kOutputMax ||
      v.lease_ms < config_.lease_min_ms || v.lease_ms > config_.lease_max_ms) {
    reply_status(in, Status::bad_value);
    return false;
  }
  const bool nonzero = v.u1 != 0 || v.u2 != 0;
  if (nonzero && fault_bits_ != 0) {
    reply_status(in, Status::faulted);
    return false;
  }
  if (nonzero && !armed_) {
    reply_status(in, Status::not_armed);
    return false;
  }
  target_[0] = v.u1;
  target_[1] = v.u2;
  lease_deadline_ms_ = now + v.lease_ms;
  lease_active_ = true;
  lease_expired_ = false;
  update_outputs(now);
  check_stuck(now);  // a step's window starts when the command applies it
  return true;
}

void DeviceCore::handle(const Frame& in) {
  const uint32_t now = hw_.millis();
  if (in.version != kProtocolVersion) {
    reply_status(in, Status::bad_version);
    return;
  }
  uint8_t data[kMaxPayload];
  switch (in.type) {
    case static_cast<uint8_t>(MsgType::hello): {
      if (in.length != 0) break;
      HelloInfo h{};
      h.protocol_version = kProtocolVersion;
      h.firmware_major = kFirmwareMajor;
      h.firmware_minor = kFirmwareMinor;
      h.firmware_patch = kFirmwarePatch;
      h.board_id = hw_.board_id();
      for (uint8_t k = 0; k < kSensors; ++k) h.sensor_address[k] = hw_.sensor_address(k);
      h.config = config_;
      h.reset_cause = hw_.reset_cause();
      reply(in, Status::ok, data, pack_hello(h, data, sizeof(data)));
      return;
    }
    case static_cast<uint8_t>(MsgType::arm):
      if (in.length != 0) break;
      if (fault_bits_ != 0) {
        reply_status(in, Status::faulted);
        return;
      }
      armed_ = true;
      update_outputs(now);
      reply_status(in, Status::ok);
      return;
    case static_cast<uint8_t>(MsgType::disarm):
      if (in.length != 0) break;
      armed_ = false;
      target_[0] = target_[1] = 0;
      cut_outputs();
      reply_status(in, Status::ok);
      return;
    case static_cast<uint8_t>(MsgType::set_out):
      if (accept_set_out(in, now)) reply_status(in, Status::ok);
      return;
    case static_cast<uint8_t>(MsgType::set_and_read):
      if (accept_set_out(in, now)) {
        Sample s{};
        fill_sample(&s);
        reply(in, Status::ok, data, pack_sample(s, data, sizeof(data)));
      }
      return;
    case static_cast<uint8_t>(MsgType::sample): {
      if (in.length != 0) break;
      Sample s{};
      fill_sample(&s);
      reply(in, Status::ok, data, pack_sample(s, data, sizeof(data)));
      return;
    }
    case static_cast<uint8_t>(MsgType::stream): {
      if (in.length != 2) break;
      const uint16_t period = static_cast<uint16_t>(in.payload[0] | (static_cast<uint16_t>(in.payload[1]) << 8));
      if (period != 0 && (period < kStreamMinMs || period > kStreamMaxMs)) {
        reply_status(in, Status::bad_value);
        return;
      }
      stream_period_ms_ = period;
      next_stream_ms_ = now + period;
      reply_status(in, Status::ok);
      return;
    }
    case static_cast<uint8_t>(MsgType::set_config): {
      Config c{};
      if (!unpack_config(in.payload, in.length, &c)) break;
      if (c.t_min_raw >= c.t_max_raw || c.t_max_raw > kEnvelopeTMaxRaw || c.t_min_raw < kEnvelopeTMinRaw ||
          c.lease_min_ms < kLeaseFloorMs || c.lease_min_ms > c.lease_max_ms || c.lease_max_ms > kEnvelopeLeaseMaxMs ||
          c.stale_ms < kStaleFloorMs || c.stale_ms > kEnvelopeStaleMaxMs) {
        reply_status(in, Status::bad_value);
        return;
      }
      config_ = c;
      update_outputs(now);  // a lowered output limit takes effect at once
      reply(in, Status::ok, data, pack_config(config_, data, sizeof(data)));
      return;
    }
    case static_cast<uint8_t>(MsgType::clear_fault): {
      if (in.length != 0) break;
      uint8_t sensor = 0;
      uint16_t value = 0;
      // A stuck verdict cannot be re-checked without a step: clearing forgets it. Every other
      // condition is evaluated on the current readings, and the refusal names what still holds.
      const uint8_t stuck = stuck_;
      stuck_ = 0;
      const uint16_t holding = conditions(now, &sensor, &value);
      if (holding != 0) {
        stuck_ = stuck;
        const uint8_t bits[2] = {static_cast<uint8_t>(holding & 0xFFu), static_cast<uint8_t>(holding >> 8)};
        reply(in, Status::faulted, bits, 2);
        return;
      }
      fault_bits_ = 0;
      update_flags(now);
      reply_status(in, Status::ok);
      return;
    }
    case static_cast<uint8_t>(MsgType::diagnostics): {
      if (in.length != 0) break;
      Diagnostics d{};
      d.frames_received = frames_received_;
      d.decode_errors = decoder_.errors();
      d.overflow_errors = decoder_.errors(DecodeError::overflow);
      d.cobs_errors = decoder_.errors(DecodeError::cobs);
      d.short_errors = decoder_.errors(DecodeError::too_short);
      d.crc_errors = decoder_.errors(DecodeError::crc);
      d.duplicates = duplicates_;
      d.rx_overruns = hw_.rx_overruns();
      d.envelope_t_max_raw = kEnvelopeTMaxRaw;
      d.envelope_t_min_raw = kEnvelopeTMinRaw;
      d.envelope_lease_max_ms = kEnvelopeLeaseMaxMs;
      d.envelope_stale_max_ms = kEnvelopeStaleMaxMs;
      reply(in, Status::ok, data, pack_diagnostics(d, data, sizeof(data)));
      return;
    }
    default:
      reply_status(in, Status::unknown_type);
      return;
  }
  reply_status(in, Status::bad_length);
}

}  // namespace peltier
}  // namespace fracpp
