// The host side on real pseudo-terminals: the termios transport (raw bytes both ways, read
// timeouts, exclusive open), and the protocol client against the device core running in the
// in-process emulator (retries through injected corruption and drops, duplicates dropped by seq,
// lease expiry, typed faults, a device reset), plus a foreign protocol version refused.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include "fracpp/peltier/client.hpp"
#include "fracpp/peltier/device_core.hpp"
#include "fracpp/peltier/emulator.hpp"
#include "fracpp/peltier/pty.hpp"
#include "fracpp/peltier/serial.hpp"

using namespace fracpp::peltier;

namespace {

// Bytes the master end receives within a few seconds (stops early once `want` arrived).
std::vector<uint8_t> read_master(PseudoTerminal& pty, std::size_t want) {
  std::vector<uint8_t> got;
  for (int i = 0; i < 3000 && got.size() < want; ++i) {
    uint8_t buf[256];
    if (pty.wait_readable(1e-3)) {
      const std::size_t n = pty.read(buf, sizeof buf);
      got.insert(got.end(), buf, buf + n);
    }
  }
  return got;
}

EmulatorOptions quiet(double speed = 1.0) {
  EmulatorOptions o;
  o.speed = speed;
  o.noise = false;
  return o;
}

ClientOptions patient() {
  ClientOptions c;
  c.timeout = 0.2;  // generous on a loaded machine; retries cover the rest
  c.retries = 5;
  c.boot_wait = 5.0;
  return c;
}

// Samples until every sensor has been read once (the core reads them round-robin after boot).
SampleFrame first_full_sample(Client& client) {
  SampleFrame s = client.sample();
  for (int i = 0; i < 2000; ++i) {
    bool all = true;
    for (int k = 0; k < kSensors; ++k) all = all && (s.sample.sensor_flags[k] & sensor_ok);
    if (all) break;
    s = client.sample();
  }
  return s;
}

}  // namespace

TEST(PeltierSerial, RawModeCarriesEveryByteUnchanged) {
  PseudoTerminal pty;
  SerialPort port(pty.slave_path());
  termios tio{};
  ASSERT_EQ(::tcgetattr(port.fd(), &tio), 0);
  EXPECT_EQ(tio.c_lflag & (ICANON | ECHO | ISIG | IEXTEN), 0u);
  EXPECT_EQ(tio.c_oflag & OPOST, 0u);
  EXPECT_EQ(tio.c_iflag & (ICRNL | INLCR | IXON | ISTRIP), 0u);
  EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  // Every byte value, including NUL, CR, LF, ^C, XON/XOFF and DEL, both ways.
  std::vector<uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[static_cast<std::size_t>(i)] = static_cast<uint8_t>(i);
  port.write_all(all.data(), all.size());
  EXPECT_EQ(read_master(pty, all.size()), all);
  ASSERT_EQ(pty.write(all.data(), all.size()), all.size());
  std::vector<uint8_t> back;
  for (int i = 0; i < 100 && back.size() < all.size(); ++i) {
    uint8_t buf[512];
    const std::size_t n = port.read(buf, sizeof buf, 0.05);
    back.insert(back.end(), buf, buf + n);
  }
  EXPECT_EQ(back, all);
}

TEST(PeltierSerial, ReadReturnsNothingOnTimeout) {
  PseudoTerminal pty;
  SerialPort port(pty.slave_path());
  uint8_t buf[16];
  EXPECT_EQ(port.read(buf, sizeof buf, 0.02), 0u);
  EXPECT_EQ(port.read(buf, sizeof buf, 0.0), 0u);
  const uint8_t x = 0x5A;
  ASSERT_EQ(pty.write(&x, 1), 1u);
  EXPECT_EQ(port.read(buf, sizeof buf, 1.0), 1u);
  EXPECT_EQ(buf[0], 0x5A);
}

TEST(PeltierSerial, ExclusiveOpenIsRefusedWhileHeld) {
  PseudoTerminal pty;
  {
    SerialPort first(pty.slave_path());
    for (int attempt = 0; attempt < 2; ++attempt) {
      try {
        SerialPort second(pty.slave_path());
        FAIL() << "second open of a held port succeeded";
      } catch (const PortBusyError& e) {
        EXPECT_NE(std::string(e.what()).find(pty.slave_path()), std::string::npos) << e.what();
      }
    }
  }
  // Released with the first: opens again.
  SerialPort again(pty.slave_path());
  EXPECT_TRUE(again.is_open());
  EXPECT_EQ(again.baud(), 250000);
}

TEST(PeltierSerial, ErrorsNameThePort) {
  try {
    SerialPort port("/dev/fracpp-no-such-port");
    FAIL() << "opened a missing port";
  } catch (const SerialError& e) {
    EXPECT_EQ(e.error_code(), ENOENT);
    EXPECT_NE(std::string(e.what()).find("/dev/fracpp-no-such-port"), std::string::npos);
  }
  EXPECT_THROW(SerialPort(""), std::invalid_argument);
  SerialOptions bad;
  bad.baud = 0;
  EXPECT_THROW(SerialPort("/dev/null", bad), std::invalid_argument);
}

TEST(PeltierClient, RefusesAForeignProtocolVersion) {
  // A device that answers HELLO in protocol version kProtocolVersion + 1.
  PseudoTerminal pty;
  std::atomic<bool> stop{false};
  std::thread device([&] {
    FrameDecoder decoder;
    while (!stop.load()) {
      if (!pty.wait_readable(1e-3)) continue;
      uint8_t buf[256];
      const std::size_t n = pty.read(buf, sizeof buf);
      for (std::size_t i = 0; i < n; ++i) {
        if (!decoder.push(buf[i])) continue;
        Frame reply{};
        reply.version = kProtocolVersion + 1;
        reply.type = static_cast<uint8_t>(decoder.frame().type | kReplyBit);
        reply.seq = decoder.frame().seq;
        reply.length = 1;
        reply.payload[0] = 0;
        uint8_t out[kMaxEncoded];
        const std::size_t m = encode_frame(reply, out, sizeof out);
        pty.write(out, m);
      }
    }
  });
  try {
    Client client(pty.slave_path(), patient());
    ADD_FAILURE() << "a version " << int(kProtocolVersion + 1) << " device was accepted";
  } catch (const VersionError& e) {
    EXPECT_NE(std::string(e.what()).find("version"), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected VersionError, got: " << e.what();
  }
  stop.store(true);
  device.join();
}

TEST(PeltierClient, TimesOutWithoutADevice) {
  PseudoTerminal pty;  // nobody behind the master
  ClientOptions o;
  o.timeout = 0.01;
  o.boot_wait = 0.1;
  EXPECT_THROW(Client(pty.slave_path(), o), TimeoutError);
}

TEST(PeltierClient, HandshakeArmAndSetAndRead) {
  Emulator emu(quiet());
  const std::string path = emu.start();
  Client client(path, patient());
  const HelloInfo& h = client.last_hello();
  EXPECT_EQ(h.protocol_version, kProtocolVersion);
  EXPECT_EQ(h.firmware_major, kFirmwareMajor);
  EXPECT_EQ(h.board_id, 0x454D5531u);
  EXPECT_EQ(h.sensor_address[0], 0x5A);
  first_full_sample(client);
  // Outputs need arming: the device's status comes back typed.
  try {
    client.set_out(10, 0, 1000);
    ADD_FAILURE() << "set_out accepted while disarmed";
  } catch (const StatusError& e) {
    EXPECT_EQ(e.status(), Status::not_armed);
  }
  EXPECT_THROW(client.set_out(256, 0, 1000), std::invalid_argument);
  client.arm();
  const SampleFrame s = client.set_and_read(60, -40, 2000);
  EXPECT_TRUE(s.sample.state_bits & state_armed);
  // The plate starts at ambient (22 degC): every sensor within a kelvin of it.
  for (int k = 0; k < kSensors; ++k) {
    EXPECT_NEAR(raw_to_celsius(s.sample.object_raw[k]), 22.0, 1.0) << k;
  }
  // With the default limits the targets are applied (possibly slewing towards them).
  SampleFrame later = client.set_and_read(60, -40, 2000);
  for (int i = 0; i < 200 && (later.sample.applied[0] != 60 || later.sample.applied[1] != -40); ++i) {
    later = client.set_and_read(60, -40, 2000);
  }
  EXPECT_EQ(later.sample.applied[0], 60);
  EXPECT_EQ(later.sample.applied[1], -40);
  EXPECT_GE(later.sample.device_time_ms, s.sample.device_time_ms);
  client.disarm();
  const SampleFrame off = client.sample();
  EXPECT_EQ(off.sample.applied[0], 0);
  EXPECT_EQ(off.sample.applied[1], 0);
  const ClientStats st = client.stats();
  EXPECT_EQ(st.crc_errors, 0u);
  EXPECT_GT(st.latency_count, 0u);
  EXPECT_GT(st.latency_median_ms, 0.0);
  EXPECT_GE(st.latency_p99_ms, st.latency_median_ms);
  uint64_t total = 0;
  for (uint64_t c : st.histogram_counts) total += c;
  EXPECT_EQ(total, st.latency_count);
}

TEST(PeltierClient, RetriesRecoverFromCorruptedAndDroppedBytes) {
  EmulatorOptions o = quiet();
  o.seed = 3;
  o.faults.byte_corrupt = 0.004;
  o.faults.byte_drop = 0.002;
  Emulator emu(o);
  const std::string path = emu.start();
  ClientOptions c = patient();
  c.timeout = 0.05;
  c.retries = 10;
  Client client(path, c);
  first_full_sample(client);
  client.arm();
  int good = 0;
  for (int i = 0; i < 200; ++i) {
    const int u = (i % 2) ? 30 : -30;
    const SampleFrame s = client.set_and_read(u, -u, 5000);
    // Nothing corrupted gets through: plausible temperatures, armed, the counter moving on.
    for (int k = 0; k < kSensors; ++k) ASSERT_NEAR(raw_to_celsius(s.sample.object_raw[k]), 22.0, 3.0);
    ASSERT_TRUE(s.sample.state_bits & state_armed);
    ASSERT_LE(std::abs(s.sample.applied[0]), 30);
    ++good;
  }
  EXPECT_EQ(good, 200);
  const ClientStats st = client.stats();
  EXPECT_GT(st.retries, 0u);
  EXPECT_GT(st.crc_errors + st.decode_errors + st.timeouts, 0u);
  EXPECT_GT(emu.status().bytes_corrupted, 0u);
}

TEST(PeltierClient, LateRepliesAreDroppedAsDuplicates) {
  EmulatorOptions o = quiet();
  o.seed = 5;
  o.faults.reply_delay_ms = 120.0;  // longer than one attempt
  o.faults.reply_delay_prob = 0.3;
  Emulator emu(o);
  const std::string path = emu.start();
  ClientOptions c = patient();
  c.timeout = 0.06;
  c.retries = 6;
  Client client(path, c);
  uint32_t last_counter = 0;
  for (int i = 0; i < 40; ++i) {
    const SampleFrame s = client.sample();
    EXPECT_GE(s.sample.counter, last_counter);
    last_counter = s.sample.counter;
  }
  const ClientStats st = client.stats();
  EXPECT_GT(st.retries, 0u);
  EXPECT_GT(st.duplicates, 0u);
}

TEST(PeltierClient, LeaseExpiryZeroesTheOutputs) {
  Emulator emu(quiet(5.0));
  const std::string path = emu.start();
  Client client(path, patient());
  client.arm();
  SampleFrame s = client.set_and_read(80, 80, 300);
  const uint32_t t0 = s.sample.device_time_ms;
  // No renewal: poll (SAMPLE does not renew the lease) until the lease is over in device time.
  while (s.sample.device_time_ms < t0 + 600) s = client.sample();
  EXPECT_EQ(s.sample.applied[0], 0);
  EXPECT_EQ(s.sample.applied[1], 0);
  EXPECT_TRUE(s.sample.state_bits & state_lease_expired);
}

TEST(PeltierClient, OverTemperatureRaisesTheTypedFault) {
  EmulatorOptions o = quiet(2.0);
  o.faults.over_temperature_at_s = 0.5;
  Emulator emu(o);
  const std::string path = emu.start();
  Client client(path, patient());
  client.arm();
  uint16_t bits = 0;
  try {
    // Bounded by device time: the event is at 0.5 s, a sensor sweep takes 16 ms.
    while (client.set_and_read(20, 20, 1000).sample.device_time_ms < 5000) {
    }
    ADD_FAILURE() << "no fault within 5 s of device time";
  } catch (const FaultError& e) {
    bits = e.fault_bits();
  }
  EXPECT_TRUE(bits & fault_over_temperature) << bits;
  ASSERT_FALSE(client.faults().empty());
  EXPECT_TRUE(client.faults().front().fault_bits & fault_over_temperature);
  // Latched: outputs cut.
  const SampleFrame s = [&] {
    for (;;) {
      try {
        return client.sample();
      } catch (const FaultError&) {
      }
    }
  }();
  EXPECT_EQ(s.sample.applied[0], 0);
  EXPECT_TRUE(s.sample.fault_bits & fault_over_temperature);
}

TEST(PeltierClient, RecoversAfterADeviceReset) {
  EmulatorOptions o = quiet(2.0);
  o.faults.reset_at_s = 0.6;
  Emulator emu(o);
  const std::string path = emu.start();
  Client client(path, patient());
  // The power-on BOOT may arrive during the handshake; wait for the next one.
  const uint64_t boots0 = client.stats().boots;
  while (client.stats().boots == boots0) {
    const SampleFrame s = client.sample();
    (void)s;
  }
  const HelloInfo h = client.hello();
  EXPECT_EQ(h.reset_cause, ResetCause::watchdog);
  client.arm();
  const SampleFrame s = client.set_and_read(10, 10, 1000);
  EXPECT_TRUE(s.sample.state_bits & state_armed);
  EXPECT_EQ(emu.status().resets, 1u);
}

TEST(PeltierClient, StuckSensorFreezesWhileThePlateHeats) {
  EmulatorOptions o = quiet(10.0);
  o.faults.stuck_sensor = 1;
  o.faults.stuck_at_s = 0.0;
  Emulator emu(o);
  const std::string path = emu.start();
  Client client(path, patient());
  const SampleFrame before = first_full_sample(client);
  client.arm();
  // Full heating on both modules for 3 s of device time (eq. 5.14: 0.16 K per count at rest).
  SampleFrame s = client.set_and_read(-255, -255, 1000);
  while (s.sample.device_time_ms < before.sample.device_time_ms + 3000) s = client.set_and_read(-255, -255, 1000);
  client.disarm();
  EXPECT_EQ(s.sample.object_raw[1], before.sample.object_raw[1]);
  EXPECT_TRUE(s.sample.sensor_flags[1] & sensor_ok);  // stuck, not failing: only plausibility tells
  EXPECT_GT(raw_to_celsius(s.sample.object_raw[0]), raw_to_celsius(before.sample.object_raw[0]) + 2.0);
  EXPECT_GT(raw_to_celsius(s.sample.object_raw[3]), raw_to_celsius(before.sample.object_raw[3]) + 2.0);
}

TEST(PeltierClient, ALostDeviceIsAnErrorNotAHang) {
  Emulator emu(quiet());
  const std::string path = emu.start();
  ClientOptions c = patient();
  c.timeout = 0.02;
  c.retries = 2;
  Client client(path, c);
  client.sample();
  emu.stop();  // the master end closes: the line is gone
  EXPECT_THROW(client.sample(), PeltierError);
}

TEST(PeltierClient, LostStreamFramesAreCountedFromTheDeviceCounter) {
  EmulatorOptions o = quiet(5.0);
  o.seed = 9;
  o.faults.byte_corrupt = 0.01;
  Emulator emu(o);
  const std::string path = emu.start();
  Client client(path, patient());
  client.stream(10);
  SampleFrame first{}, s{};
  ASSERT_TRUE(client.next_stream_sample(2.0, &first));
  const uint64_t lost0 = client.stats().unsolicited_lost;
  uint64_t received = 1;
  s = first;
  while (s.sample.device_time_ms < first.sample.device_time_ms + 3000) {
    ASSERT_TRUE(client.next_stream_sample(2.0, &s));
    ++received;
  }
  // Gaps are counted when the next frame arrives: read the count before stopping the stream,
  // whose reply wait would process frames after s (and count losses beyond the span).
  const uint64_t lost = client.stats().unsolicited_lost - lost0;
  client.stream(0);
  // Device-paced every 10 ms: the device time spanned says how many were sent.
  const uint64_t sent = (s.sample.device_time_ms - first.sample.device_time_ms) / 10 + 1;
  EXPECT_GT(lost, 0u);
  EXPECT_EQ(received + lost, sent);
}

namespace {
// One scripted host session against a lockstep emulator: arm, then 40 periods of 250 ms with a
// square wave on u1; every sample's device time, readings and applied outputs.
std::vector<std::vector<long>> lockstep_session(uint64_t seed) {
  EmulatorOptions o;
  o.seed = seed;
  o.lockstep = true;  // noise on: the sensor noise must repeat too
  Emulator emu(o);
  Client client(emu.start(), patient());
  emu.advance(0.5);  // the core reads its sensors round-robin
  client.arm();
  std::vector<std::vector<long>> rows;
  const SampleFrame frozen = client.sample();
  EXPECT_EQ(client.sample().sample.device_time_ms, frozen.sample.device_time_ms);  // time stands still
  for (int k = 0; k < 40; ++k) {
    client.set_out(k % 8 < 4 ? 200 : -200, 0, 2000);
    emu.advance(0.25);
    const Sample s = client.sample().sample;
    std::vector<long> row{static_cast<long>(s.device_time_ms), s.applied[0], s.applied[1]};
    for (int i = 0; i < kSensors; ++i) row.push_back(s.object_raw[i]);
    rows.push_back(row);
  }
  EXPECT_NEAR(emu.virtual_time(), 0.5 + 40 * 0.25, 1e-12);
  return rows;
}
}  // namespace

TEST(PeltierEmulator, LockstepRunsRepeatExactlyForASeed) {
  const auto a = lockstep_session(9), b = lockstep_session(9);
  ASSERT_EQ(a.size(), 40u);
  EXPECT_EQ(a, b);
  const long t0 = a[0][0];
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k][0], t0 + 250 * static_cast<long>(k)) << k;  // exactly the host's periods
  }
  EXPECT_EQ(a[3][1], 200);
  EXPECT_EQ(a[7][1], -200);
  // the plate moves (the comparison above is not between constant records)
  EXPECT_NE(a.front()[3], a.back()[3]);
}

TEST(PeltierEmulator, LockstepMisuseIsRefused) {
  EmulatorOptions delayed;
  delayed.lockstep = true;
  delayed.faults.reply_delay_ms = 10.0;
  EXPECT_THROW(Emulator{delayed}, std::invalid_argument);
  EmulatorOptions o;
  o.lockstep = true;
  Emulator idle(o);
  EXPECT_THROW(idle.advance(0.1), std::logic_error);  // not started
  idle.start();
  EXPECT_THROW(idle.advance(-0.1), std::invalid_argument);
  EXPECT_THROW(idle.advance(std::nan("")), std::invalid_argument);
  Emulator realtime(quiet());
  realtime.start();
  EXPECT_THROW(realtime.advance(0.1), std::logic_error);
}
