// The device core against a fake board with a manual clock. The expectations are the rules of
// docs/protocol.md (replies, arming, leases, limits, interlocks, timing), not recorded output.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "fracpp/peltier/device_core.hpp"

namespace pt = fracpp::peltier;
using Bytes = std::vector<uint8_t>;

namespace {

// 25 degC in MLX90614 units: (273.15 + 25) / 0.02.
constexpr uint16_t kRoom = 14908;

class FakeBoard final : public pt::Hardware {
 public:
  uint32_t now = 0;
  int16_t out[2] = {99, 99};  // not yet written
  int writes = 0;
  uint16_t object[pt::kSensors] = {kRoom, kRoom, kRoom, kRoom};
  uint16_t ambient[pt::kSensors] = {kRoom - 50, kRoom - 50, kRoom - 50, kRoom - 50};
  bool fail[pt::kSensors] = {false, false, false, false};
  std::vector<uint8_t> reads;      // sensor index per read
  std::vector<pt::Frame> frames;   // everything the device sent
  pt::FrameDecoder decoder;
  pt::ResetCause cause = pt::ResetCause::watchdog;

  uint32_t millis() override { return now; }
  void write_outputs(int16_t u1, int16_t u2) override {
    out[0] = u1;
    out[1] = u2;
    ++writes;
  }
  bool read_sensor(uint8_t index, uint16_t* o, uint16_t* a) override {
    reads.push_back(index);
    if (fail[index]) return false;
    *o = object[index];
    *a = ambient[index];
    return true;
  }
  void write_bytes(const uint8_t* data, size_t n) override {
    for (size_t k = 0; k < n; ++k)
      if (decoder.push(data[k])) frames.push_back(decoder.frame());
  }
  uint32_t board_id() override { return 0xC0FFEE01u; }
  uint8_t sensor_address(uint8_t index) override { return static_cast<uint8_t>(0x5A + index); }
  pt::ResetCause reset_cause() override { return cause; }
};

class Device : public ::testing::Test {
 protected:
  FakeBoard board;
  pt::DeviceCore core{board};
  uint8_t seq = 0;

  void SetUp() override {
    core.begin();
  }

  // Send one command frame; return the device's reply to it.
  pt::Frame command(pt::MsgType type, const Bytes& payload = {}, uint8_t version = pt::kProtocolVersion) {
    return raw_command(static_cast<uint8_t>(type), payload, version);
  }
  pt::Frame raw_command(uint8_t type, const Bytes& payload, uint8_t version = pt::kProtocolVersion) {
    pt::Frame f{};
    f.version = version;
    f.type = type;
    f.seq = ++seq;
    f.length = static_cast<uint8_t>(payload.size());
    for (size_t k = 0; k < payload.size(); ++k) f.payload[k] = payload[k];
    uint8_t buf[pt::kMaxEncoded];
    const size_t n = pt::encode_frame(f, buf, sizeof(buf));
    const size_t before = board.frames.size();
    for (size_t k = 0; k < n; ++k) core.on_byte(buf[k]);
    EXPECT_EQ(board.frames.size(), before + 1) << "exactly one reply";
    const pt::Frame r = board.frames.back();
    EXPECT_EQ(r.type, type | pt::kReplyBit);
    EXPECT_EQ(r.seq, f.seq);
    EXPECT_EQ(r.version, pt::kProtocolVersion);
    EXPECT_GE(r.length, 1);
    return r;
  }
  static pt::Status status(const pt::Frame& r) { return static_cast<pt::Status>(r.payload[0]); }

  static Bytes set_out_payload(int16_t u1, int16_t u2, uint16_t lease) {
    pt::SetOut v{u1, u2, lease};
    uint8_t b[6];
    pt::pack_set_out(v, b, sizeof(b));
    return Bytes(b, b + 6);
  }
  pt::Status set_out(int16_t u1, int16_t u2, uint16_t lease = 1000) {
    return status(command(pt::MsgType::set_out, set_out_payload(u1, u2, lease)));
  }
  pt::Sample sample() {
    const pt::Frame r = command(pt::MsgType::sample);
    EXPECT_EQ(status(r), pt::Status::ok);
    pt::Sample s{};
    EXPECT_TRUE(pt::unpack_sample(r.payload + 1, r.length - 1u, &s));
    return s;
  }
  pt::Config hello_config() {
    const pt::Frame r = command(pt::MsgType::hello);
    pt::HelloInfo h{};
    EXPECT_TRUE(pt::unpack_hello(r.payload + 1, r.length - 1u, &h));
    return h.config;
  }
  pt::Frame set_config(const pt::Config& c) {
    uint8_t b[32];
    const size_t n = pt::pack_config(c, b, sizeof(b));
    return command(pt::MsgType::set_config, Bytes(b, b + n));
  }
  // Advance the clock to now + ms, polling every step ms.
  void run(uint32_t ms, uint32_t step = 1) {
    for (uint32_t t = 0; t < ms; t += step) {
      board.now += step;
      core.poll();
    }
  }
  std::vector<pt::Frame> unsolicited(pt::MsgType type) const {
    std::vector<pt::Frame> v;
    for (const auto& f : board.frames)
      if (f.type == static_cast<uint8_t>(type)) v.push_back(f);
    return v;
  }
  void arm() { ASSERT_EQ(status(command(pt::MsgType::arm)), pt::Status::ok); }
};

}  // namespace

TEST_F(Device, BeginSendsBootAndStartsSafe) {
  ASSERT_EQ(board.frames.size(), 1u);
  const pt::Frame& b = board.frames[0];
  EXPECT_EQ(b.type, static_cast<uint8_t>(pt::MsgType::boot));
  pt::BootInfo info{};
  ASSERT_TRUE(pt::unpack_boot(b.payload, b.length, &info));
  EXPECT_EQ(info.protocol_version, pt::kProtocolVersion);
  EXPECT_EQ(info.firmware_major, pt::kFirmwareMajor);
  EXPECT_EQ(info.reset_cause, pt::ResetCause::watchdog);
  EXPECT_EQ(board.out[0], 0);
  EXPECT_EQ(board.out[1], 0);
  EXPECT_FALSE(core.armed());
  EXPECT_EQ(core.fault_bits(), 0);
}

TEST_F(Device, HelloReportsIdentityAndDefaults) {
  const pt::Frame r = command(pt::MsgType::hello);
  ASSERT_EQ(status(r), pt::Status::ok);
  pt::HelloInfo h{};
  ASSERT_TRUE(pt::unpack_hello(r.payload + 1, r.length - 1u, &h));
  EXPECT_EQ(h.protocol_version, pt::kProtocolVersion);
  EXPECT_EQ(h.firmware_major, 1);
  EXPECT_EQ(h.firmware_minor, 0);
  EXPECT_EQ(h.firmware_patch, 0);
  EXPECT_EQ(h.board_id, 0xC0FFEE01u);
  for (int k = 0; k < pt::kSensors; ++k) EXPECT_EQ(h.sensor_address[k], 0x5A + k);
  EXPECT_EQ(h.reset_cause, pt::ResetCause::watchdog);
  // The documented defaults: 70 degC and 5 degC as (273.15 + T) / 0.02, rounded up.
  EXPECT_EQ(h.config.output_limit, 255);
  EXPECT_EQ(h.config.slew_limit, 0);
  EXPECT_EQ(h.config.t_max_raw, 17158);
  EXPECT_EQ(h.config.t_min_raw, 13908);
  EXPECT_EQ(h.config.lease_min_ms, 10);
  EXPECT_EQ(h.config.lease_max_ms, 10000);
  EXPECT_EQ(h.config.stale_ms, 500);
}

TEST_F(Device, ForeignVersionIsRefusedWithTheDevicesVersion) {
  const pt::Frame r = command(pt::MsgType::hello, {}, 2);
  EXPECT_EQ(status(r), pt::Status::bad_version);
  ASSERT_EQ(r.length, 2);
  EXPECT_EQ(r.payload[1], pt::kProtocolVersion);
  // Nothing else happened: a foreign ARM does not arm.
  EXPECT_EQ(status(command(pt::MsgType::arm, {}, 0)), pt::Status::bad_version);
  EXPECT_FALSE(core.armed());
}

TEST_F(Device, UnknownTypesAndBadLengths) {
  EXPECT_EQ(status(raw_command(0x20, {})), pt::Status::unknown_type);
  EXPECT_EQ(status(raw_command(0x40, {})), pt::Status::unknown_type);  // BOOT is not a command
  EXPECT_EQ(status(raw_command(0x81, {})), pt::Status::unknown_type);  // nor is a reply
  for (pt::MsgType t : {pt::MsgType::hello, pt::MsgType::arm, pt::MsgType::disarm, pt::MsgType::sample,
                        pt::MsgType::clear_fault}) {
    const pt::Frame r = command(t, {0});
    EXPECT_EQ(status(r), pt::Status::bad_length) << int(t);
    EXPECT_EQ(r.length, 1);
  }
  EXPECT_EQ(status(command(pt::MsgType::set_out, {1, 0, 1, 0, 100})), pt::Status::bad_length);
  EXPECT_EQ(status(command(pt::MsgType::set_and_read, {1, 0, 1, 0, 100, 0, 0})), pt::Status::bad_length);
  EXPECT_EQ(status(command(pt::MsgType::stream, {100})), pt::Status::bad_length);
  EXPECT_EQ(status(command(pt::MsgType::set_config, Bytes(11, 1))), pt::Status::bad_length);
  EXPECT_FALSE(core.armed());
}

TEST_F(Device, OutputsOnlyWhileArmed) {
  EXPECT_EQ(set_out(100, -50), pt::Status::not_armed);
  EXPECT_EQ(board.out[0], 0);
  EXPECT_EQ(set_out(0, 0), pt::Status::ok);  // a zero heartbeat is always accepted
  arm();
  EXPECT_TRUE(core.armed());
  EXPECT_EQ(set_out(100, -50), pt::Status::ok);
  EXPECT_EQ(board.out[0], 100);
  EXPECT_EQ(board.out[1], -50);
  EXPECT_EQ(core.applied(0), 100);
  ASSERT_EQ(status(command(pt::MsgType::disarm)), pt::Status::ok);
  EXPECT_EQ(board.out[0], 0);
  EXPECT_EQ(board.out[1], 0);
  EXPECT_FALSE(core.armed());
  // Re-arming does not resurrect the old targets.
  arm();
  run(5);
  EXPECT_EQ(board.out[0], 0);
}

TEST_F(Device, SetOutRejectsOutOfRangeValuesAndLeases) {
  arm();
  EXPECT_EQ(set_out(256, 0), pt::Status::bad_value);
  EXPECT_EQ(set_out(0, -256), pt::Status::bad_value);
  EXPECT_EQ(set_out(10, 0, 9), pt::Status::bad_value);      // below lease_min 10
  EXPECT_EQ(set_out(10, 0, 10001), pt::Status::bad_value);  // above lease_max 10000
  EXPECT_EQ(board.out[0], 0);
  EXPECT_EQ(set_out(255, -255, 10), pt::Status::ok);
  EXPECT_EQ(board.out[0], 255);
  EXPECT_EQ(board.out[1], -255);
}

TEST_F(Device, SetAndReadAppliesThenSamples) {
  arm();
  const pt::Frame r = command(pt::MsgType::set_and_read, set_out_payload(-30, 40, 500));
  ASSERT_EQ(status(r), pt::Status::ok);
  pt::Sample s{};
  ASSERT_TRUE(pt::unpack_sample(r.payload + 1, r.length - 1u, &s));
  EXPECT_EQ(s.applied[0], -30);
  EXPECT_EQ(s.applied[1], 40);
  EXPECT_EQ(s.state_bits & pt::state_armed, pt::state_armed);
  // Refused: only the status byte comes back.
  const pt::Frame bad = command(pt::MsgType::set_and_read, set_out_payload(300, 0, 500));
  EXPECT_EQ(status(bad), pt::Status::bad_value);
  EXPECT_EQ(bad.length, 1);
}

TEST_F(Device, SampleCarriesCachedReadingsTimeAndCounter) {
  board.object[2] = 15000;
  board.ambient[3] = 14000;
  run(20);  // one sweep of the round robin is 4 sensors x 4 ms
  const pt::Sample a = sample();
  EXPECT_EQ(a.device_time_ms, 20u);
  EXPECT_EQ(a.object_raw[0], kRoom);
  EXPECT_EQ(a.object_raw[2], 15000);
  EXPECT_EQ(a.ambient_raw[3], 14000);
  for (int k = 0; k < pt::kSensors; ++k) EXPECT_EQ(a.sensor_flags[k], pt::sensor_ok);
  EXPECT_EQ(a.fault_bits, 0);
  EXPECT_EQ(a.state_bits, 0);
  const pt::Sample b = sample();
  EXPECT_EQ(b.counter, a.counter + 1);
}

TEST_F(Device, SensorRoundRobinOneReadPerPeriod) {
  // begin() read every sensor once at t = 0; then, with many polls per millisecond, still one
  // read every kSensorPeriodMs from t = kSensorPeriodMs on, sensors in turn.
  ASSERT_EQ(board.reads.size(), static_cast<size_t>(pt::kSensors));
  for (uint32_t t = 0; t < 1000; ++t) {
    for (int k = 0; k < 7; ++k) core.poll();
    ++board.now;
  }
  ASSERT_EQ(board.reads.size(), pt::kSensors + 1000u / pt::kSensorPeriodMs - 1);
  for (size_t k = 0; k < board.reads.size(); ++k) EXPECT_EQ(board.reads[k], k % pt::kSensors);
}

TEST_F(Device, OutputLimitClampsAndLoweringItCutsAtOnce) {
  pt::Config c = hello_config();
  c.output_limit = 100;
  const pt::Frame r = set_config(c);
  ASSERT_EQ(status(r), pt::Status::ok);
  pt::Config applied{};
  ASSERT_TRUE(pt::unpack_config(r.payload + 1, r.length - 1u, &applied));
  EXPECT_EQ(applied.output_limit, 100);
  arm();
  EXPECT_EQ(set_out(200, -255), pt::Status::ok);
  EXPECT_EQ(board.out[0], 100);
  EXPECT_EQ(board.out[1], -100);
  c.output_limit = 40;
  c.slew_limit = 1;  // even with a slow slew the lower limit holds immediately
  ASSERT_EQ(status(set_config(c)), pt::Status::ok);
  EXPECT_EQ(board.out[0], 40);
  EXPECT_EQ(board.out[1], -40);
}

TEST_F(Device, SlewLimitRampsLinearly) {
  pt::Config c = hello_config();
  c.slew_limit = 3;  // counts per millisecond
  ASSERT_EQ(status(set_config(c)), pt::Status::ok);
  arm();
  ASSERT_EQ(set_out(200, -90), pt::Status::ok);
  EXPECT_EQ(board.out[0], 0);
  for (int t = 1; t <= 80; ++t) {
    run(1);
    EXPECT_EQ(board.out[0], t * 3 < 200 ? t * 3 : 200) << t;
    EXPECT_EQ(board.out[1], -(t * 3 < 90 ? t * 3 : 90)) << t;
  }
  // Polled every 5 ms: the same ramp, 15 counts per poll.
  ASSERT_EQ(set_out(-200, 0), pt::Status::ok);
  run(20, 5);
  EXPECT_EQ(board.out[0], 200 - 60);
  // A cut (disarm) ignores the slew limit.
  ASSERT_EQ(status(command(pt::MsgType::disarm)), pt::Status::ok);
  EXPECT_EQ(board.out[0], 0);
}

TEST_F(Device, LeaseExpiryZeroesOutputsAndFlagsIt) {
  arm();
  ASSERT_EQ(set_out(120, 60, 100), pt::Status::ok);
  run(99);
  EXPECT_EQ(board.out[0], 120);
  EXPECT_FALSE(core.lease_expired());
  run(1);
  EXPECT_EQ(board.out[0], 0);
  EXPECT_EQ(board.out[1], 0);
  EXPECT_TRUE(core.lease_expired());
  EXPECT_TRUE(core.armed());  // expiry is not a fault
  EXPECT_EQ(sample().state_bits & pt::state_lease_expired, pt::state_lease_expired);
  // A heartbeat renews: SET_OUT every 50 ms with a 100 ms lease never expires.
  ASSERT_EQ(set_out(120, 60, 100), pt::Status::ok);
  EXPECT_FALSE(core.lease_expired());
  for (int k = 0; k < 20; ++k) {
    run(50);
    ASSERT_EQ(set_out(120, 60, 100), pt::Status::ok);
    EXPECT_EQ(board.out[0], 120);
  }
  EXPECT_EQ(sample().state_bits & pt::state_lease_expired, 0);
}

TEST_F(Device, SetConfigValidatesAndKeepsTheOldConfigOnError) {
  const pt::Config good = hello_config();
  pt::Config c = good;
  c.t_min_raw = c.t_max_raw;
  EXPECT_EQ(status(set_config(c)), pt::Status::bad_value);
  c = good;
  c.lease_min_ms = 4;
  EXPECT_EQ(status(set_config(c)), pt::Status::bad_value);
  c = good;
  c.lease_min_ms = 600;
  c.lease_max_ms = 500;
  EXPECT_EQ(status(set_config(c)), pt::Status::bad_value);
  c = good;
  c.stale_ms = 49;
  EXPECT_EQ(status(set_config(c)), pt::Status::bad_value);
  const pt::Config now = hello_config();
  EXPECT_EQ(now.lease_min_ms, good.lease_min_ms);
  EXPECT_EQ(now.stale_ms, good.stale_ms);
  c = good;
  c.lease_min_ms = 200;
  c.lease_max_ms = 300;
  ASSERT_EQ(status(set_config(c)), pt::Status::ok);
  arm();
  EXPECT_EQ(set_out(1, 1, 100), pt::Status::bad_value);
  EXPECT_EQ(set_out(1, 1, 250), pt::Status::ok);
}

TEST_F(Device, OverTemperatureLatchesCutsAndReports) {
  run(20);
  arm();
  ASSERT_EQ(set_out(200, 200), pt::Status::ok);
  board.object[2] = 17159;  // just above the 17158 default
  board.now += 1;
  const uint32_t start = board.now;
  // Within one sweep (16 ms) the reading arrives and trips the interlock.
  for (int t = 0; t < 16 && core.fault_bits() == 0; ++t) run(1);
  EXPECT_EQ(core.fault_bits(), pt::fault_over_temperature);
  EXPECT_EQ(board.out[0], 0);
  EXPECT_EQ(board.out[1], 0);
  EXPECT_FALSE(core.armed());
  const auto faults = unsolicited(pt::MsgType::fault);
  ASSERT_EQ(faults.size(), 1u);
  pt::FaultInfo info{};
  ASSERT_TRUE(pt::unpack_fault(faults[0].payload, faults[0].length, &info));
  EXPECT_EQ(info.fault_bits, pt::fault_over_temperature);
  EXPECT_EQ(info.sensor, 2);
  EXPECT_EQ(info.raw_value, 17159);
  EXPECT_GE(info.device_time_ms, start);
  EXPECT_LE(info.device_time_ms, start + 16);
  // While latched: no outputs, no arming; the replies carry the fault bits.
  const pt::Frame r = command(pt::MsgType::set_out, set_out_payload(10, 0, 100));
  EXPECT_EQ(status(r), pt::Status::faulted);
  ASSERT_EQ(r.length, 3);
  EXPECT_EQ(r.payload[1] | (r.payload[2] << 8), pt::fault_over_temperature);
  EXPECT_EQ(status(command(pt::MsgType::arm)), pt::Status::faulted);
  EXPECT_EQ(sample().fault_bits, pt::fault_over_temperature);
  // The plate cools, but CLEAR_FAULT only works once the reading shows it.
  board.object[2] = kRoom;
  EXPECT_EQ(status(command(pt::MsgType::clear_fault)), pt::Status::faulted);
  run(20);
  EXPECT_EQ(core.fault_bits(), pt::fault_over_temperature);  // still latched
  EXPECT_EQ(status(command(pt::MsgType::clear_fault)), pt::Status::ok);
  EXPECT_EQ(core.fault_bits(), 0);
  EXPECT_FALSE(core.armed());  // the host arms again explicitly
  arm();
  EXPECT_EQ(set_out(10, 0), pt::Status::ok);
  EXPECT_EQ(board.out[0], 10);
}

TEST_F(Device, UnderTemperatureTrips) {
  board.object[1] = 13907;
  run(20);
  EXPECT_EQ(core.fault_bits(), pt::fault_under_temperature);
  pt::FaultInfo info{};
  const auto faults = unsolicited(pt::MsgType::fault);
  ASSERT_EQ(faults.size(), 1u);
  ASSERT_TRUE(pt::unpack_fault(faults[0].payload, faults[0].length, &info));
  EXPECT_EQ(info.sensor, 1);
  // At exactly T_min nothing trips ("below T_min").
  board.object[1] = 13908;
  run(20);
  EXPECT_EQ(status(command(pt::MsgType::clear_fault)), pt::Status::ok);
  run(100);
  EXPECT_EQ(core.fault_bits(), 0);
}

TEST_F(Device, SensorErrorTripsAfterConsecutiveFailures) {
  run(20);
  arm();
  ASSERT_EQ(set_out(50, 0), pt::Status::ok);
  // Two failed reads of sensor 3 in a row, then a good one: flagged, no fault.
  board.fail[3] = true;
  const size_t reads_before = board.reads.size();
  while (std::count(board.reads.begin() + static_cast<long>(reads_before), board.reads.end(), 3) < 2) run(1);
  EXPECT_EQ(core.fault_bits(), 0);
  EXPECT_EQ(sample().sensor_flags[3], pt::sensor_read_error);
  board.fail[3] = false;
  run(16);
  EXPECT_EQ(core.fault_bits(), 0);
  EXPECT_EQ(sample().sensor_flags[3], pt::sensor_ok);
  // Three in a row trip it.
  board.fail[3] = true;
  run(3 * 16);
  EXPECT_EQ(core.fault_bits(), pt::fault_sensor_error);
  EXPECT_EQ(board.out[0], 0);
  EXPECT_EQ(status(command(pt::MsgType::clear_fault)), pt::Status::faulted);
  board.fail[3] = false;
  run(16);
  EXPECT_EQ(status(command(pt::MsgType::clear_fault)), pt::Status::ok);
}

TEST_F(Device, StaleSensorTrips) {
  pt::Config c = hello_config();
  c.stale_ms = 100;
  ASSERT_EQ(status(set_config(c)), pt::Status::ok);
  run(20);
  // The main loop stalls (no poll) for longer than stale_ms: the next poll finds every
  // sensor but the one it reads stale.
  board.now += 150;
  core.poll();
  EXPECT_EQ(core.fault_bits(), pt::fault_sensor_stale);
  const pt::Sample s = sample();
  int stale = 0;
  for (int k = 0; k < pt::kSensors; ++k) stale += (s.sensor_flags[k] & pt::sensor_stale) ? 1 : 0;
  EXPECT_EQ(stale, pt::kSensors - 1);
  EXPECT_EQ(status(command(pt::MsgType::clear_fault)), pt::Status::faulted);
  run(16);
  EXPECT_EQ(status(command(pt::MsgType::clear_fault)), pt::Status::ok);
}

TEST_F(Device, NoSensorEverAnsweringTripsErrorThenStale) {
  for (bool& f : board.fail) f = true;
  run(48);
  EXPECT_EQ(core.fault_bits(), pt::fault_sensor_error);
  run(500);
  EXPECT_EQ(core.fault_bits(), pt::fault_sensor_error | pt::fault_sensor_stale);
  EXPECT_EQ(unsolicited(pt::MsgType::fault).size(), 2u);  // one report per newly latched bit set
  const pt::Sample s = sample();
  for (int k = 0; k < pt::kSensors; ++k) EXPECT_EQ(s.sensor_flags[k], pt::sensor_read_error | pt::sensor_stale);
}

TEST_F(Device, StreamsAtTheDevicePeriod) {
  EXPECT_EQ(status(command(pt::MsgType::stream, {5, 0})), pt::Status::bad_value);  // below 10 ms
  EXPECT_EQ(status(command(pt::MsgType::stream, {0x61, 0xEA})), pt::Status::bad_value);  // 60001 ms
  const uint32_t t0 = board.now;
  ASSERT_EQ(status(command(pt::MsgType::stream, {50, 0})), pt::Status::ok);
  run(1000, 1);
  auto samples = unsolicited(pt::MsgType::stream_sample);
  ASSERT_EQ(samples.size(), 20u);
  for (size_t k = 0; k < samples.size(); ++k) {
    pt::Sample s{};
    ASSERT_TRUE(pt::unpack_sample(samples[k].payload, samples[k].length, &s));
    EXPECT_EQ(s.device_time_ms, t0 + 50 * (k + 1));
    EXPECT_EQ(s.state_bits & pt::state_streaming, pt::state_streaming);
    if (k > 0) {
      EXPECT_EQ(samples[k].seq, static_cast<uint8_t>(samples[k - 1].seq + 1));
    }
  }
  // Polled coarsely (every 7 ms), the schedule does not drift: 50 ms apart on average.
  run(7 * 143, 7);  // 1001 ms
  samples = unsolicited(pt::MsgType::stream_sample);
  EXPECT_EQ(samples.size(), 40u);
  ASSERT_EQ(status(command(pt::MsgType::stream, {0, 0})), pt::Status::ok);
  run(500);
  EXPECT_EQ(unsolicited(pt::MsgType::stream_sample).size(), 40u);
}

TEST_F(Device, MillisWrapAroundIsHarmless) {
  board.now = 0xFFFFFF00u;  // 256 ms before the wrap
  core.begin();
  run(100);
  arm();
  ASSERT_EQ(set_out(80, 0, 300), pt::Status::ok);  // deadline is past the wrap
  ASSERT_EQ(status(command(pt::MsgType::stream, {100, 0})), pt::Status::ok);
  run(299);
  EXPECT_EQ(board.out[0], 80);
  EXPECT_EQ(core.fault_bits(), 0);  // no false staleness across the wrap
  run(1);
  EXPECT_EQ(board.out[0], 0);
  EXPECT_TRUE(core.lease_expired());
  const auto samples = unsolicited(pt::MsgType::stream_sample);
  EXPECT_EQ(samples.size(), 3u);
  run(1000);
  EXPECT_EQ(core.fault_bits(), 0);
  EXPECT_EQ(unsolicited(pt::MsgType::stream_sample).size(), 13u);
}

TEST_F(Device, BeginReturnsToTheSafeState) {
  pt::Config c = hello_config();
  c.output_limit = 10;
  ASSERT_EQ(status(set_config(c)), pt::Status::ok);
  arm();
  ASSERT_EQ(set_out(10, 10), pt::Status::ok);
  ASSERT_EQ(status(command(pt::MsgType::stream, {20, 0})), pt::Status::ok);
  board.cause = pt::ResetCause::external;
  core.begin();
  EXPECT_FALSE(core.armed());
  EXPECT_EQ(board.out[0], 0);
  EXPECT_EQ(core.config().output_limit, 255);
  EXPECT_EQ(core.stream_period_ms(), 0);
  EXPECT_EQ(board.frames.back().type, static_cast<uint8_t>(pt::MsgType::boot));
}

TEST_F(Device, GarbageIsCountedAndDoesNotDisturb) {
  const Bytes junk = {0x11, 0x22, 0x00, 0x05, 0x01, 0x02, 0x00, 0x00, 0xFF, 0x00};
  for (uint8_t b : junk) core.on_byte(b);
  EXPECT_EQ(core.decode_errors(), 3u);
  EXPECT_EQ(board.frames.size(), 1u);  // only BOOT; no reply to garbage
  EXPECT_EQ(status(command(pt::MsgType::hello)), pt::Status::ok);
  EXPECT_EQ(core.frames_received(), 1u);
}

// Random command sequences (valid and invalid payloads), clock steps, sensor excursions and
// failures; after every step the safety rules of docs/protocol.md must hold, checked against a
// model kept here from the replies alone.
TEST_F(Device, RandomSequencesKeepTheSafetyRules) {
  std::mt19937 rng(17);
  bool lease_live = false;
  uint32_t lease_deadline = 0;
  int16_t prev[2] = {0, 0};
  uint32_t prev_time = board.now;
  uint8_t slew = 0;
  uint8_t limit = 255;
  int driving = 0, expiries = 0;  // coverage: the sequences do reach the interesting states
  for (int step = 0; step < 60000; ++step) {
    const unsigned what = rng() % 100;
    bool cut = false;  // an event that may zero the outputs regardless of the slew limit
    if (what < 35) {
      board.now += rng() % 40;
      core.poll();
      cut = true;  // lease expiry or an interlock may happen here
    } else if (what < 38) {
      const int k = static_cast<int>(rng() % pt::kSensors);
      board.object[k] = static_cast<uint16_t>(kRoom + static_cast<int>(rng() % 2001) - 1000);
      if (rng() % 20 == 0) board.object[k] = 17200;  // over T_max
    } else if (what < 40) {
      const int k = static_cast<int>(rng() % pt::kSensors);
      board.fail[k] = rng() % 4 == 0;
    } else {
      const pt::MsgType types[] = {pt::MsgType::hello,  pt::MsgType::arm,        pt::MsgType::disarm,
                                   pt::MsgType::set_out, pt::MsgType::set_and_read, pt::MsgType::sample,
                                   pt::MsgType::stream, pt::MsgType::set_config, pt::MsgType::clear_fault};
      const pt::MsgType t = types[rng() % 9];
      Bytes payload;
      if (t == pt::MsgType::set_out || t == pt::MsgType::set_and_read) {
        payload = set_out_payload(static_cast<int16_t>(static_cast<int>(rng() % 601) - 300),
                                  static_cast<int16_t>(static_cast<int>(rng() % 601) - 300),
                                  static_cast<uint16_t>(rng() % 400));
        if (rng() % 30 == 0) payload.pop_back();
      } else if (t == pt::MsgType::stream) {
        payload = {static_cast<uint8_t>(rng() % 120), 0};
      } else if (t == pt::MsgType::set_config) {
        pt::Config c = pt::default_config();
        c.output_limit = static_cast<uint8_t>(rng());
        c.slew_limit = static_cast<uint8_t>(rng() % 4 == 0 ? rng() % 10 : 0);
        c.lease_min_ms = static_cast<uint16_t>(rng() % 60);
        c.lease_max_ms = static_cast<uint16_t>(c.lease_min_ms + rng() % 400);
        uint8_t b[12];
        pt::pack_config(c, b, sizeof(b));
        payload.assign(b, b + 12);
      } else if (rng() % 40 == 0) {
        payload = {1};
      }
      const pt::Frame r = command(t, payload);
      const pt::Status st = status(r);
      if (st == pt::Status::ok && (t == pt::MsgType::set_out || t == pt::MsgType::set_and_read)) {
        pt::SetOut v{};
        ASSERT_TRUE(pt::unpack_set_out(payload.data(), payload.size(), &v));
        lease_live = true;
        lease_deadline = board.now + v.lease_ms;
        // A non-zero request is accepted only while armed and unfaulted.
        if (v.u1 != 0 || v.u2 != 0) {
          EXPECT_TRUE(core.armed());
          EXPECT_EQ(core.fault_bits(), 0);
        }
      }
      if (t == pt::MsgType::set_config && st == pt::Status::ok) cut = true;  // a lower limit holds at once
      if (t == pt::MsgType::disarm) cut = true;
    }
    slew = core.config().slew_limit;
    limit = core.config().output_limit;
    for (int k = 0; k < pt::kOutputs; ++k) {
      const int16_t u = core.applied(k);
      ASSERT_EQ(board.out[k], u);
      if (!core.armed() || core.fault_bits() != 0) {
        ASSERT_EQ(u, 0) << "step " << step;
      }
      ASSERT_LE(u < 0 ? -u : u, limit);
      if (lease_live && static_cast<uint32_t>(board.now - lease_deadline) < 0x80000000u) {
        ASSERT_EQ(u, 0) << "output after the lease ran out, step " << step;
      }
      if (slew != 0 && !cut && u != 0) {
        const int32_t dt = static_cast<int32_t>(board.now - prev_time);
        const int32_t change = u - prev[k];
        ASSERT_LE(change < 0 ? -change : change, slew * dt) << "step " << step;
      }
    }
    driving += (core.applied(0) != 0 || core.applied(1) != 0) ? 1 : 0;
    expiries += (core.lease_expired() && lease_live) ? 1 : 0;
    prev[0] = core.applied(0);
    prev[1] = core.applied(1);
    prev_time = board.now;
  }
  EXPECT_GT(driving, 2000);
  EXPECT_GT(expiries, 2000);
  EXPECT_GT(unsolicited(pt::MsgType::fault).size(), 20u);
  EXPECT_GT(unsolicited(pt::MsgType::stream_sample).size(), 100u);
}

// Retries are exactly-once (docs/protocol.md): a command repeated with the same seq gets the
// first reply back byte for byte, without a second execution.
TEST_F(Device, RepeatedCommandIsAnsweredFromTheReplyCache) {
  ASSERT_EQ(status(command(pt::MsgType::arm)), pt::Status::ok);
  pt::Frame f{};
  f.version = pt::kProtocolVersion;
  f.type = static_cast<uint8_t>(pt::MsgType::set_and_read);
  f.seq = ++seq;
  const Bytes payload = set_out_payload(40, -40, 100);
  f.length = static_cast<uint8_t>(payload.size());
  for (size_t k = 0; k < payload.size(); ++k) f.payload[k] = payload[k];
  uint8_t buf[pt::kMaxEncoded];
  const size_t n = pt::encode_frame(f, buf, sizeof(buf));
  for (size_t k = 0; k < n; ++k) core.on_byte(buf[k]);
  ASSERT_FALSE(board.frames.empty());
  const pt::Frame first = board.frames.back();
  pt::Sample s1{};
  ASSERT_TRUE(pt::unpack_sample(first.payload + 1, first.length - 1u, &s1));

  run(60);  // the lease (100 ms) was granted at t0, not renewed by the repeat below
  const size_t before = board.frames.size();
  for (size_t k = 0; k < n; ++k) core.on_byte(buf[k]);
  ASSERT_EQ(board.frames.size(), before + 1);
  const pt::Frame again = board.frames.back();
  EXPECT_EQ(again.type, first.type);
  EXPECT_EQ(again.seq, first.seq);
  ASSERT_EQ(again.length, first.length);
  for (uint8_t k = 0; k < first.length; ++k) EXPECT_EQ(again.payload[k], first.payload[k]) << k;
  EXPECT_EQ(core.duplicates(), 1u);

  run(45);  // 105 ms after the original: expired although the repeat came at 60 ms
  EXPECT_TRUE(core.lease_expired());
  EXPECT_EQ(board.out[0], 0);
  // The next sample is the second one taken: the repeat took none.
  EXPECT_EQ(sample().counter, s1.counter + 1);

  // The same seq with another payload is a new command, executed.
  EXPECT_EQ(set_out(10, 10), pt::Status::ok);
  const uint8_t last = seq;
  pt::Frame g{};
  g.version = pt::kProtocolVersion;
  g.type = static_cast<uint8_t>(pt::MsgType::set_out);
  g.seq = last;
  const Bytes other = set_out_payload(20, 20, 1000);
  g.length = static_cast<uint8_t>(other.size());
  for (size_t k = 0; k < other.size(); ++k) g.payload[k] = other[k];
  const size_t m = pt::encode_frame(g, buf, sizeof(buf));
  for (size_t k = 0; k < m; ++k) core.on_byte(buf[k]);
  EXPECT_EQ(core.applied(0), 20);
  EXPECT_EQ(core.duplicates(), 1u);
}

// Issue 11: the reply cache once keyed on the CRC-16 of the payload, so a different command
// with the same seq and a colliding CRC was answered from the cache and never executed. These
// two SET_AND_READ payloads (20, 20, 1000 ms and -180, -20, 83 ms) share the CRC 0x6A1B.
TEST_F(Device, SameSeqAndSameCrcButAnotherPayloadIsExecuted) {
  const Bytes a = {0x14, 0x00, 0x14, 0x00, 0xE8, 0x03};
  const Bytes b = {0x4C, 0xFF, 0xEC, 0xFF, 0x53, 0x00};
  ASSERT_EQ(pt::crc16_ccitt_false(a.data(), a.size()), 0x6A1B);
  ASSERT_EQ(pt::crc16_ccitt_false(b.data(), b.size()), 0x6A1B);
  arm();
  const uint8_t same = ++seq;
  const auto send = [&](const Bytes& payload) {
    pt::Frame f{};
    f.version = pt::kProtocolVersion;
    f.type = static_cast<uint8_t>(pt::MsgType::set_and_read);
    f.seq = same;
    f.length = static_cast<uint8_t>(payload.size());
    for (size_t k = 0; k < payload.size(); ++k) f.payload[k] = payload[k];
    uint8_t buf[pt::kMaxEncoded];
    const size_t n = pt::encode_frame(f, buf, sizeof(buf));
    for (size_t k = 0; k < n; ++k) core.on_byte(buf[k]);
    pt::Sample s{};
    EXPECT_TRUE(pt::unpack_sample(board.frames.back().payload + 1, board.frames.back().length - 1u, &s));
    return s;
  };
  const pt::Sample first = send(a);
  EXPECT_EQ(first.applied[0], 20);
  EXPECT_EQ(first.applied[1], 20);
  const pt::Sample second = send(b);
  EXPECT_EQ(core.duplicates(), 0u);
  EXPECT_EQ(second.applied[0], -180);
  EXPECT_EQ(second.applied[1], -20);
  EXPECT_EQ(second.counter, first.counter + 1);
  EXPECT_EQ(board.out[0], -180);
  run(83);  // the second command's lease, 83 ms, is the one in force
  EXPECT_TRUE(core.lease_expired());
  EXPECT_EQ(board.out[0], 0);
}

// docs/protocol.md: a refused CLEAR_FAULT answers faulted with the conditions that still hold
// (what the host must wait for), not every latched bit.
TEST_F(Device, RefusedClearFaultReportsTheConditionsThatStillHold) {
  run(20);
  board.object[2] = 17159;  // over T_max
  run(20);
  ASSERT_EQ(core.fault_bits(), pt::fault_over_temperature);
  board.object[2] = kRoom;  // cooled again ...
  board.object[1] = 13907;  // ... but another sensor is now below T_min
  run(20);
  ASSERT_EQ(core.fault_bits(), pt::fault_over_temperature | pt::fault_under_temperature);
  const pt::Frame r = command(pt::MsgType::clear_fault);
  EXPECT_EQ(status(r), pt::Status::faulted);
  ASSERT_EQ(r.length, 3);
  EXPECT_EQ(r.payload[1] | (r.payload[2] << 8), pt::fault_under_temperature);
  EXPECT_EQ(core.fault_bits(), pt::fault_over_temperature | pt::fault_under_temperature);  // nothing changed
  // Other refusals while latched still carry the latched bits.
  const pt::Frame arm_reply = command(pt::MsgType::arm);
  ASSERT_EQ(arm_reply.length, 3);
  EXPECT_EQ(arm_reply.payload[1] | (arm_reply.payload[2] << 8), pt::fault_over_temperature | pt::fault_under_temperature);
}

// Issue 11: SET_CONFIG with t_max 65535, t_min 0 and a 65.5 s lease used to be accepted, which
// switched the temperature interlocks off. The compile-time envelope (docs/protocol.md, Config)
// lets a configuration tighten the limits, never widen them: outside it is bad_value, and
// nothing changes.
TEST_F(Device, SetConfigCannotWidenTheSafetyEnvelope) {
  const pt::Config good = hello_config();
  pt::Config wide = good;
  wide.t_max_raw = 65535;
  wide.t_min_raw = 0;
  wide.lease_max_ms = 65535;
  EXPECT_EQ(status(set_config(wide)), pt::Status::bad_value);
  // Each widening alone is refused, one count past the documented bound.
  pt::Config c = good;
  c.t_max_raw = 17659;  // 80.03 degC, above the envelope's 80.01 degC (17658)
  EXPECT_EQ(status(set_config(c)), pt::Status::bad_value);
  c = good;
  c.t_min_raw = 13657;  // -0.01 degC, below the envelope's 0.01 degC (13658)
  EXPECT_EQ(status(set_config(c)), pt::Status::bad_value);
  c = good;
  c.lease_max_ms = 10001;
  EXPECT_EQ(status(set_config(c)), pt::Status::bad_value);
  c = good;
  c.stale_ms = 1001;
  EXPECT_EQ(status(set_config(c)), pt::Status::bad_value);
  const pt::Config now = hello_config();
  EXPECT_EQ(now.t_max_raw, good.t_max_raw);
  EXPECT_EQ(now.t_min_raw, good.t_min_raw);
  EXPECT_EQ(now.lease_max_ms, good.lease_max_ms);
  EXPECT_EQ(now.stale_ms, good.stale_ms);
  // The envelope's own bounds are accepted (tightening is always allowed), and they are the
  // constants the firmware is built with.
  c = good;
  c.t_max_raw = pt::kEnvelopeTMaxRaw;
  c.t_min_raw = pt::kEnvelopeTMinRaw;
  c.lease_max_ms = pt::kEnvelopeLeaseMaxMs;
  c.stale_ms = pt::kEnvelopeStaleMaxMs;
  EXPECT_EQ(status(set_config(c)), pt::Status::ok);
  EXPECT_EQ(pt::kEnvelopeTMaxRaw, 17658);
  EXPECT_EQ(pt::kEnvelopeTMinRaw, 13658);
  EXPECT_EQ(pt::kEnvelopeLeaseMaxMs, 10000);
  EXPECT_EQ(pt::kEnvelopeStaleMaxMs, 1000);
  // With the widest configuration the interlock still trips just above 80.01 degC.
  run(20);
  board.object[0] = 17659;
  run(20);
  EXPECT_EQ(core.fault_bits(), pt::fault_over_temperature);
}

// Issue 11: before its first read a sensor reported temperature 0 (-273.15 degC) with flags 0,
// which a host took for a reading. The core now reads every sensor once in begin(), before the
// BOOT frame, and a sensor that has never been read is flagged stale and unread.
TEST_F(Device, EverySensorIsReadBeforeTheFirstReply) {
  EXPECT_EQ(board.reads.size(), static_cast<size_t>(pt::kSensors));
  const pt::Sample s = sample();  // at device time 0, before any poll()
  EXPECT_EQ(s.device_time_ms, 0u);
  for (int k = 0; k < pt::kSensors; ++k) {
    EXPECT_EQ(s.object_raw[k], kRoom) << k;
    EXPECT_EQ(s.ambient_raw[k], kRoom - 50) << k;
    EXPECT_EQ(s.sensor_flags[k], pt::sensor_ok) << k;
  }
}

TEST_F(Device, ASensorNeverReadIsFlaggedUnreadAndStaleAndTripsNothingOnItsZero) {
  board.fail[1] = true;
  core.begin();
  pt::Sample s = sample();
  EXPECT_EQ(s.object_raw[1], 0);
  EXPECT_EQ(s.sensor_flags[1], pt::sensor_read_error | pt::sensor_stale | pt::sensor_unread);
  EXPECT_EQ(s.sensor_flags[0], pt::sensor_ok);
  // Its placeholder 0 is not a reading: no under-temperature fault (the interlocks act on
  // readings only), while the read errors and the staleness still trip as documented.
  run(100);
  EXPECT_EQ(core.fault_bits() & pt::fault_under_temperature, 0);
  EXPECT_EQ(core.fault_bits(), pt::fault_sensor_error);
  // A first good read clears the unread and stale flags.
  board.fail[1] = false;
  run(16);
  s = sample();
  EXPECT_EQ(s.sensor_flags[1], pt::sensor_ok);
  EXPECT_EQ(s.object_raw[1], kRoom);
}

// Issue 11: a frozen sensor (the emulator's stuck_sensor) was never detected. A sustained step
// of at least kStuckStepCounts on a Peltier must move the object reading of each of its two
// sensors (0, 1 for u1; 2, 3 for u2) by at least one count within kStuckWindowMs.
TEST_F(Device, AReadingThatDoesNotMoveAfterASustainedStepIsStuck) {
  run(20);
  arm();
  board.object[1] = kRoom + 3;  // sensor 1 is frozen at another value than the rest
  run(16);
  ASSERT_EQ(set_out(200, 0, 2000), pt::Status::ok);
  const uint32_t step_at = board.now;
  // Sensors 2 and 3 (on u2, not driven) never move either: they are not judged.
  for (int k = 0; k < 4; ++k) {
    run(1000);
    ASSERT_EQ(set_out(200, 0, 2000), pt::Status::ok) << k;
  }
  run(pt::kStuckWindowMs - 4000 - 1);
  EXPECT_EQ(core.fault_bits(), 0) << "judged before the window ended";
  run(1);
  EXPECT_EQ(board.now - step_at, pt::kStuckWindowMs);
  EXPECT_EQ(core.fault_bits(), pt::fault_sensor_stuck);
  EXPECT_EQ(board.out[0], 0);
  EXPECT_FALSE(core.armed());
  const auto faults = unsolicited(pt::MsgType::fault);
  ASSERT_EQ(faults.size(), 1u);
  pt::FaultInfo info{};
  ASSERT_TRUE(pt::unpack_fault(faults[0].payload, faults[0].length, &info));
  EXPECT_EQ(info.fault_bits, pt::fault_sensor_stuck);
  EXPECT_EQ(info.sensor, 0);
  EXPECT_EQ(info.raw_value, kRoom);
  const pt::Sample s = sample();
  EXPECT_EQ(s.sensor_flags[0], pt::sensor_stuck);  // a good read, but not "ok"
  EXPECT_EQ(s.sensor_flags[1], pt::sensor_stuck);
  EXPECT_EQ(s.sensor_flags[2], pt::sensor_ok);
  EXPECT_EQ(s.sensor_flags[3], pt::sensor_ok);
  // The verdict cannot be re-checked without another step: CLEAR_FAULT forgets it.
  EXPECT_EQ(status(command(pt::MsgType::clear_fault)), pt::Status::ok);
  EXPECT_EQ(sample().sensor_flags[0], pt::sensor_ok);
  // The next sustained step judges again. The cut from 200 to 0 was a step of u1 too: its
  // sensors move now, so only u2's sensors stay frozen.
  board.object[0] = kRoom + 1;
  board.object[1] = kRoom + 4;
  arm();
  ASSERT_EQ(set_out(0, -150, 6000), pt::Status::ok);
  run(pt::kStuckWindowMs);
  EXPECT_EQ(core.fault_bits(), pt::fault_sensor_stuck);
  EXPECT_EQ(sample().sensor_flags[3], pt::sensor_stuck);
  EXPECT_EQ(sample().sensor_flags[0], pt::sensor_ok);
}

TEST_F(Device, ReadingsThatMoveOrStepsThatAreNotSustainedAreNotStuck) {
  run(20);
  arm();
  // Each sensor of u1 moves by one count once, late in the window: not stuck.
  ASSERT_EQ(set_out(-120, 0, 6000), pt::Status::ok);
  run(pt::kStuckWindowMs - 100);
  board.object[0] = kRoom - 1;
  board.object[1] = kRoom + 1;
  run(200);
  EXPECT_EQ(core.fault_bits(), 0);
  // After the window a steady drive with steady readings is not judged again.
  ASSERT_EQ(set_out(-120, 0, 10000), pt::Status::ok);
  run(9000, 5);  // within the lease: its expiry would be a step back to 0
  ASSERT_EQ(set_out(-120, 0, 10000), pt::Status::ok);
  EXPECT_EQ(core.fault_bits(), 0);
  // A pulse that comes back within half a step of where it started is no sustained step.
  ASSERT_EQ(set_out(0, 0, 10000), pt::Status::ok);  // a step back to 0 is itself a step ...
  run(100);
  ASSERT_EQ(set_out(-120, 0, 10000), pt::Status::ok);  // ... abandoned by the return to -120
  run(9000, 5);
  EXPECT_EQ(core.fault_bits(), 0);
  // A step smaller than kStuckStepCounts is not judged.
  ASSERT_EQ(set_out(-120 + pt::kStuckStepCounts - 1, 0, 10000), pt::Status::ok);
  run(9000, 5);
  EXPECT_EQ(core.fault_bits(), 0);
  // Nor is one whose reading moves: the readings are steady here, so the same step is judged
  // stuck when nothing moves (the check above was not vacuous).
  ASSERT_EQ(set_out(-120 + pt::kStuckStepCounts, 0, 10000), pt::Status::ok);
  run(pt::kStuckWindowMs, 5);
  EXPECT_EQ(core.fault_bits(), pt::fault_sensor_stuck);
}

// DIAGNOSTICS (docs/protocol.md): the decoder's counters by kind, the frames, the repeats and
// the compile-time envelope, so that a host can see what the line did to its commands.
TEST_F(Device, DiagnosticsReportTheDecodeCountersAndTheEnvelope) {
  // One fragment of each kind: overflow (70 non-zero bytes), COBS (code 05 with 2 bytes after
  // it), too short (03 01 02 decodes to 2 bytes, fewer than header + CRC) and CRC.
  for (int k = 0; k < 70; ++k) core.on_byte(0x11);
  core.on_byte(0x00);
  for (uint8_t b : {0x05, 0x01, 0x02, 0x00}) core.on_byte(b);
  for (uint8_t b : {0x03, 0x01, 0x02, 0x00}) core.on_byte(b);
  for (uint8_t b : {0x06, 0x01, 0x01, 0x07, 0x7A, 0xB9, 0x00}) core.on_byte(b);  // HELLO, CRC off by one bit
  EXPECT_EQ(status(command(pt::MsgType::hello)), pt::Status::ok);
  const pt::Frame r = command(pt::MsgType::diagnostics);
  ASSERT_EQ(status(r), pt::Status::ok);
  pt::Diagnostics d{};
  ASSERT_TRUE(pt::unpack_diagnostics(r.payload + 1, r.length - 1u, &d));
  EXPECT_EQ(d.decode_errors, 4u);
  EXPECT_EQ(d.overflow_errors, 1);
  EXPECT_EQ(d.cobs_errors, 1);
  EXPECT_EQ(d.short_errors, 1);
  EXPECT_EQ(d.crc_errors, 1);
  EXPECT_EQ(d.frames_received, 2u);  // HELLO and this DIAGNOSTICS
  EXPECT_EQ(d.duplicates, 0u);
  EXPECT_EQ(d.rx_overruns, 0);
  EXPECT_EQ(d.envelope_t_max_raw, 17658);
  EXPECT_EQ(d.envelope_t_min_raw, 13658);
  EXPECT_EQ(d.envelope_lease_max_ms, 10000);
  EXPECT_EQ(d.envelope_stale_max_ms, 1000);
  EXPECT_EQ(status(command(pt::MsgType::diagnostics, {0})), pt::Status::bad_length);
}

// The unsolicited counter restarts at every boot: BOOT always carries seq 0.
TEST_F(Device, BootRestartsTheUnsolicitedSeq) {
  EXPECT_EQ(board.frames[0].seq, 0);
  ASSERT_EQ(status(command(pt::MsgType::stream, {10, 0})), pt::Status::ok);
  run(35);
  ASSERT_EQ(unsolicited(pt::MsgType::stream_sample).size(), 3u);
  EXPECT_EQ(unsolicited(pt::MsgType::stream_sample).back().seq, 3);
  core.begin();
  EXPECT_EQ(board.frames.back().type, static_cast<uint8_t>(pt::MsgType::boot));
  EXPECT_EQ(board.frames.back().seq, 0);
}

// The first STREAM sample comes one period after the command; a second STREAM replaces the
// period and restarts the schedule from its own arrival.
TEST_F(Device, ASecondStreamRestartsTheSchedule) {
  const uint32_t t0 = board.now;
  ASSERT_EQ(status(command(pt::MsgType::stream, {100, 0})), pt::Status::ok);
  run(99);
  EXPECT_TRUE(unsolicited(pt::MsgType::stream_sample).empty());
  run(1);
  ASSERT_EQ(unsolicited(pt::MsgType::stream_sample).size(), 1u);
  run(30);
  ASSERT_EQ(status(command(pt::MsgType::stream, {40, 0})), pt::Status::ok);  // at t0 + 130
  run(200);
  const auto s = unsolicited(pt::MsgType::stream_sample);
  ASSERT_EQ(s.size(), 6u);  // t0 + 100, then t0 + 170, 210, 250, 290, 330
  for (size_t k = 1; k < s.size(); ++k) {
    pt::Sample x{};
    ASSERT_TRUE(pt::unpack_sample(s[k].payload, s[k].length, &x));
    EXPECT_EQ(x.device_time_ms, t0 + 130 + 40 * k);
  }
}
