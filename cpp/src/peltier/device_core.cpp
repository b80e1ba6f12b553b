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
  frames_received_ = 0;
  update_outputs(now);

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

void DeviceCore::on_byte(uint8_t byte) {
  if (decoder_.push(byte)) {
    ++frames_received_;
    handle(decoder_.frame());
  }
}

void DeviceCore::poll() {
  const uint32_t now = hw_.millis();
  read_next_sensor(now);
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
  uint16_t object = 0, ambient = 0;
  if (hw_.read_sensor(k, &object, &ambient)) {
    object_raw_[k] = object;
    ambient_raw_[k] = ambient;
    have_reading_[k] = true;
    failures_[k] = 0;
    last_good_ms_[k] = now;
  } else if (failures_[k] < 0xFF) {
    ++failures_[k];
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
  for (uint8_t k = 0; k < kSensors; ++k) {
    uint8_t f = 0;
    if (failures_[k] > 0) f |= sensor_read_error;
    if (static_cast<uint32_t>(now - last_good_ms_[k]) > config_.stale_ms) f |= sensor_stale;
    if (have_reading_[k] && f == 0) f |= sensor_ok;
    sensor_flags_[k] = f;
  }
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

void DeviceCore::send(uint8_t type, uint8_t seq, const uint8_t* payload, size_t n) {
  Frame f{};
  f.version = kProtocolVersion;
  f.type = type;
  f.seq = seq;
  f.length = static_cast<uint8_t>(n);
  for (size_t k = 0; k < n; ++k) f.payload[k] = payload[k];
  uint8_t out[kMaxEncoded];
  const size_t m = encode_frame(f, out, sizeof(out));
  if (m != 0) hw_.write_bytes(out, m);
}

void DeviceCore::reply(const Frame& in, Status status, const uint8_t* data, size_t n) {
  uint8_t payload[kMaxPayload];
  payload[0] = static_cast<uint8_t>(status);
  size_t len = 1;
  for (size_t k = 0; k < n && len < kMaxPayload; ++k) payload[len++] = data[k];
  send(static_cast<uint8_t>(in.type | kReplyBit), in.seq, payload, len);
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
      if (c.t_min_raw >= c.t_max_raw || c.lease_min_ms < kLeaseFloorMs || c.lease_min_ms > c.lease_max_ms ||
          c.stale_ms < kStaleFloorMs) {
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
      if (conditions(now, &sensor, &value) != 0) {
        reply_status(in, Status::faulted);
        return;
      }
      fault_bits_ = 0;
      reply_status(in, Status::ok);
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
