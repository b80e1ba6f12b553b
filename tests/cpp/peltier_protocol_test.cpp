// The Peltier serial protocol codec (docs/protocol.md) against published check values:
// the CRC catalogue's CRC-16/CCITT-FALSE entry, Geluso's CRC16-CCITT table, Python's
// binascii.crc_hqx (an independent implementation of the same CRC), and the COBS examples of
// Cheshire & Baker 1999 as tabulated on Wikipedia's "Consistent Overhead Byte Stuffing" page.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "fracpp/peltier/protocol.hpp"
#include "../../firmware/smbus_pec.hpp"

namespace pt = fracpp::peltier;
using Bytes = std::vector<uint8_t>;

namespace {

uint16_t crc(const std::string& s) {
  return pt::crc16_ccitt_false(reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

Bytes encode(const Bytes& in) {
  Bytes out(in.size() + in.size() / 254 + 2);
  const size_t n = pt::cobs_encode(in.data(), in.size(), out.data(), out.size());
  EXPECT_GT(n, 0u);
  out.resize(n);
  return out;
}

// Decoded bytes, or nullopt-like flag through ok.
Bytes decode(const Bytes& in, bool* ok) {
  Bytes out(in.size() + 1);
  const size_t n = pt::cobs_decode(in.data(), in.size(), out.data(), out.size());
  *ok = n > 0;
  out.resize(n);
  return out;
}

Bytes range(int first, int last) {  // inclusive
  Bytes b;
  for (int v = first; v <= last; ++v) b.push_back(static_cast<uint8_t>(v));
  return b;
}

Bytes cat(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

pt::Frame make_frame(uint8_t type, uint8_t seq, const Bytes& payload) {
  pt::Frame f{};
  f.version = pt::kProtocolVersion;
  f.type = type;
  f.seq = seq;
  f.length = static_cast<uint8_t>(payload.size());
  for (size_t k = 0; k < payload.size(); ++k) f.payload[k] = payload[k];
  return f;
}

Bytes encode_frame(const pt::Frame& f) {
  Bytes out(pt::kMaxEncoded);
  const size_t n = pt::encode_frame(f, out.data(), out.size());
  EXPECT_GT(n, 0u);
  out.resize(n);
  return out;
}

}  // namespace

TEST(PeltierCrc, CatalogueCheckValue) {
  // Greg Cook's CRC catalogue, CRC-16/IBM-3740 (alias CRC-16/CCITT-FALSE): check=0x29b1.
  EXPECT_EQ(crc("123456789"), 0x29B1);
}

TEST(PeltierCrc, GelusoTestVectors) {
  // Joe Geluso, "CRC16-CCITT", the column for initial value 0xFFFF.
  EXPECT_EQ(crc(""), 0xFFFF);
  EXPECT_EQ(crc("A"), 0xB915);
  EXPECT_EQ(crc(std::string(256, 'A')), 0xEA0B);
}

TEST(PeltierCrc, AffineInXor) {
  // A CRC is affine over GF(2): crc(a ^ b) ^ crc(0) == crc(a) ^ crc(b) for equal lengths.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const size_t n = 1 + rng() % 80;
    Bytes a(n), b(n), x(n), z(n, 0);
    for (size_t k = 0; k < n; ++k) {
      a[k] = static_cast<uint8_t>(rng());
      b[k] = static_cast<uint8_t>(rng());
      x[k] = a[k] ^ b[k];
    }
    EXPECT_EQ(pt::crc16_ccitt_false(x.data(), n) ^ pt::crc16_ccitt_false(z.data(), n),
              pt::crc16_ccitt_false(a.data(), n) ^ pt::crc16_ccitt_false(b.data(), n));
  }
}

TEST(PeltierCobs, WikipediaExamples) {
  struct Case {
    Bytes in, out;
  };
  const std::vector<Case> cases = {
      {{0x00}, {0x01, 0x01}},
      {{0x00, 0x00}, {0x01, 0x01, 0x01}},
      {{0x00, 0x11, 0x00}, {0x01, 0x02, 0x11, 0x01}},
      {{0x11, 0x22, 0x00, 0x33}, {0x03, 0x11, 0x22, 0x02, 0x33}},
      {{0x11, 0x22, 0x33, 0x44}, {0x05, 0x11, 0x22, 0x33, 0x44}},
      {{0x11, 0x00, 0x00, 0x00}, {0x02, 0x11, 0x01, 0x01, 0x01}},
      // The 254-byte runs: 01..FE; 00 01..FE; 01..FF; 02..FF 00; 03..FF 00 01.
      {range(0x01, 0xFE), cat({0xFF}, range(0x01, 0xFE))},
      {cat({0x00}, range(0x01, 0xFE)), cat({0x01, 0xFF}, range(0x01, 0xFE))},
      {range(0x01, 0xFF), cat(cat({0xFF}, range(0x01, 0xFE)), {0x02, 0xFF})},
      {cat(range(0x02, 0xFF), {0x00}), cat(cat({0xFF}, range(0x02, 0xFF)), {0x01, 0x01})},
      {cat(range(0x03, 0xFF), {0x00, 0x01}), cat(cat({0xFE}, range(0x03, 0xFF)), {0x02, 0x01})},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(encode(c.in), c.out) << "input of " << c.in.size() << " bytes";
    bool ok = false;
    EXPECT_EQ(decode(c.out, &ok), c.in);
    EXPECT_TRUE(ok);
  }
  // The empty message encodes as a single 01 block.
  EXPECT_EQ(encode({}), Bytes({0x01}));
}

TEST(PeltierCobs, RoundTripsWithBoundedOverheadAndNoZeros) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 2000; ++trial) {
    const size_t n = 1 + rng() % 700;
    Bytes in(n);
    const unsigned zero_every = 1 + rng() % 300;  // from dense zeros to long non-zero runs
    for (auto& b : in) b = (rng() % zero_every == 0) ? 0 : static_cast<uint8_t>(1 + rng() % 255);
    const Bytes enc = encode(in);
    for (uint8_t b : enc) ASSERT_NE(b, 0);
    // Cheshire & Baker: at most one byte per 254 (and at least one) of overhead.
    EXPECT_LE(enc.size(), n + (n + 253) / 254);
    EXPECT_GE(enc.size(), n + 1);
    bool ok = false;
    EXPECT_EQ(decode(enc, &ok), in);
    EXPECT_TRUE(ok);
  }
}

TEST(PeltierCobs, RejectsMalformedAndNonCanonicalInput) {
  bool ok = true;
  decode({}, &ok);
  EXPECT_FALSE(ok);
  decode({0x03, 0x11, 0x00}, &ok);  // a zero inside
  EXPECT_FALSE(ok);
  decode({0x05, 0x11, 0x22}, &ok);  // block past the end
  EXPECT_FALSE(ok);
  decode({0x00}, &ok);
  EXPECT_FALSE(ok);
  // FF block then an empty 01 block decodes to the same bytes as FF alone: refused.
  decode(cat(cat({0xFF}, range(0x01, 0xFE)), {0x01}), &ok);
  EXPECT_FALSE(ok);
}

TEST(PeltierCobs, NeverWritesPastCapacity) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 500; ++trial) {
    const size_t n = rng() % 300;
    Bytes in(n);
    for (auto& b : in) b = static_cast<uint8_t>(rng() % 4 == 0 ? 0 : rng());
    const Bytes enc = encode(in);
    for (size_t cap = 0; cap < enc.size(); ++cap) {
      Bytes out(cap + 8, 0xA5);
      EXPECT_EQ(pt::cobs_encode(in.data(), n, out.data(), cap), 0u);
      for (size_t k = cap; k < out.size(); ++k) ASSERT_EQ(out[k], 0xA5);
    }
    if (n == 0) continue;
    for (size_t cap = 0; cap < n; ++cap) {
      Bytes out(cap + 8, 0xA5);
      EXPECT_EQ(pt::cobs_decode(enc.data(), enc.size(), out.data(), cap), 0u);
      for (size_t k = cap; k < out.size(); ++k) ASSERT_EQ(out[k], 0xA5);
    }
  }
}

TEST(PeltierFrame, EncodesTheDocumentedBytes) {
  // HELLO, seq 7: 01 01 07 + CRC 0xB87A (binascii.crc_hqx(b"\x01\x01\x07", 0xFFFF)) sent LSB
  // first; COBS adds one code byte (no zeros inside), then the delimiter.
  EXPECT_EQ(encode_frame(make_frame(0x01, 7, {})),
            Bytes({0x06, 0x01, 0x01, 0x07, 0x7A, 0xB8, 0x00}));
  // SET_OUT u1 = 1, u2 = -1, lease 1000 ms: 01 04 07 | 01 00 FF FF E8 03 | CRC 0x8D60.
  EXPECT_EQ(encode_frame(make_frame(0x04, 7, {0x01, 0x00, 0xFF, 0xFF, 0xE8, 0x03})),
            Bytes({0x05, 0x01, 0x04, 0x07, 0x01, 0x07, 0xFF, 0xFF, 0xE8, 0x03, 0x60, 0x8D, 0x00}));
}

TEST(PeltierFrame, LargestFrameFitsTheBounds) {
  Bytes payload(pt::kMaxPayload, 0x5A);
  const Bytes enc = encode_frame(make_frame(0x42, 1, payload));
  EXPECT_LE(enc.size(), pt::kMaxEncoded);
  pt::Frame too_long = make_frame(0x42, 1, payload);
  too_long.length = pt::kMaxPayload + 1;
  uint8_t out[pt::kMaxEncoded + 8];
  EXPECT_EQ(pt::encode_frame(too_long, out, sizeof(out)), 0u);
  EXPECT_EQ(pt::encode_frame(make_frame(0x42, 1, payload), out, enc.size() - 1), 0u);
}

TEST(PeltierDecoder, DecodesFramesBackToBackAndIgnoresIdleDelimiters) {
  pt::FrameDecoder dec;
  std::vector<pt::Frame> got;
  Bytes stream = {0x00, 0x00};
  std::mt19937 rng(8);
  std::vector<Bytes> payloads;
  for (int k = 0; k < 50; ++k) {
    Bytes p(rng() % (pt::kMaxPayload + 1));
    for (auto& b : p) b = static_cast<uint8_t>(rng() % 3 == 0 ? 0 : rng());
    payloads.push_back(p);
    stream = cat(stream, encode_frame(make_frame(static_cast<uint8_t>(k), static_cast<uint8_t>(200 + k), p)));
    if (k % 7 == 0) stream.push_back(0x00);
  }
  for (uint8_t b : stream)
    if (dec.push(b)) got.push_back(dec.frame());
  ASSERT_EQ(got.size(), payloads.size());
  for (size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].version, pt::kProtocolVersion);
    EXPECT_EQ(got[k].type, k);
    EXPECT_EQ(got[k].seq, static_cast<uint8_t>(200 + k));
    ASSERT_EQ(got[k].length, payloads[k].size());
    EXPECT_EQ(Bytes(got[k].payload, got[k].payload + got[k].length), payloads[k]);
  }
  EXPECT_EQ(dec.errors(), 0u);
}

TEST(PeltierDecoder, ClassifiesErrorsAndResynchronises) {
  pt::FrameDecoder dec;
  const Bytes good = encode_frame(make_frame(0x06, 9, {1, 2, 3}));
  auto feed = [&](const Bytes& b) {
    int frames = 0;
    for (uint8_t x : b) frames += dec.push(x) ? 1 : 0;
    return frames;
  };
  // A run longer than any frame, then a delimiter: overflow; the next frame decodes.
  EXPECT_EQ(feed(cat(Bytes(500, 0x33), {0x00})), 0);
  EXPECT_EQ(dec.last_error(), pt::DecodeError::overflow);
  EXPECT_EQ(feed(good), 1);
  EXPECT_EQ(dec.frame().seq, 9);
  // Malformed COBS.
  EXPECT_EQ(feed({0x09, 0x11, 0x22, 0x00}), 0);
  EXPECT_EQ(dec.last_error(), pt::DecodeError::cobs);
  // Valid COBS, fewer than header + CRC bytes.
  EXPECT_EQ(feed({0x05, 0x01, 0x01, 0x07, 0x7A, 0x00}), 0);
  EXPECT_EQ(dec.last_error(), pt::DecodeError::too_short);
  // One flipped bit in the CRC.
  ASSERT_EQ(good.size(), 10u);  // 3 header + 3 payload + 2 CRC, one COBS code byte, delimiter
  Bytes bad = good;
  bad[8] ^= 0x10;  // the CRC's high byte
  EXPECT_EQ(feed(bad), 0);
  EXPECT_EQ(dec.last_error(), pt::DecodeError::crc);
  EXPECT_EQ(dec.errors(), 4u);
  for (pt::DecodeError kind : {pt::DecodeError::overflow, pt::DecodeError::cobs, pt::DecodeError::too_short,
                               pt::DecodeError::crc}) {
    EXPECT_EQ(dec.errors(kind), 1) << static_cast<int>(kind);
  }
  EXPECT_EQ(dec.errors(pt::DecodeError::none), 0);
  // Garbage without a delimiter before a frame is swallowed with it; the next one decodes.
  EXPECT_EQ(feed(cat({0x12, 0x34}, good)), 0);
  EXPECT_EQ(feed(good), 1);
  dec.reset();
  EXPECT_EQ(dec.errors(), 0u);
  EXPECT_EQ(dec.last_error(), pt::DecodeError::none);
}

TEST(PeltierPayload, SetOutByteLayout) {
  pt::SetOut v{-2, 255, 1000};
  uint8_t b[6];
  ASSERT_EQ(pt::pack_set_out(v, b, sizeof(b)), 6u);
  EXPECT_EQ(Bytes(b, b + 6), Bytes({0xFE, 0xFF, 0xFF, 0x00, 0xE8, 0x03}));
  pt::SetOut w{};
  ASSERT_TRUE(pt::unpack_set_out(b, 6, &w));
  EXPECT_EQ(w.u1, -2);
  EXPECT_EQ(w.u2, 255);
  EXPECT_EQ(w.lease_ms, 1000);
  EXPECT_FALSE(pt::unpack_set_out(b, 5, &w));
  EXPECT_FALSE(pt::unpack_set_out(b, 7, &w));
  EXPECT_EQ(pt::pack_set_out(v, b, 5), 0u);
  const uint8_t extremes[6] = {0x00, 0x80, 0xFF, 0x7F, 0xFF, 0xFF};
  ASSERT_TRUE(pt::unpack_set_out(extremes, 6, &w));
  EXPECT_EQ(w.u1, -32768);
  EXPECT_EQ(w.u2, 32767);
  EXPECT_EQ(w.lease_ms, 65535);
}

TEST(PeltierPayload, SampleByteLayout) {
  pt::Sample s{};
  s.device_time_ms = 0x04030201u;
  s.counter = 0xA0B0C0D0u;
  for (int k = 0; k < pt::kSensors; ++k) {
    s.object_raw[k] = static_cast<uint16_t>(0x3900 + k);  // about 292 K
    s.ambient_raw[k] = static_cast<uint16_t>(0x3800 + k);
    s.sensor_flags[k] = static_cast<uint8_t>(1 << k);
  }
  s.applied[0] = -255;
  s.applied[1] = 17;
  s.fault_bits = 0x0102;
  s.state_bits = 0x05;
  uint8_t b[64];
  ASSERT_EQ(pt::pack_sample(s, b, sizeof(b)), 35u);
  const Bytes expect = {0x01, 0x02, 0x03, 0x04, 0xD0, 0xC0, 0xB0, 0xA0,
                        0x00, 0x39, 0x01, 0x39, 0x02, 0x39, 0x03, 0x39,
                        0x00, 0x38, 0x01, 0x38, 0x02, 0x38, 0x03, 0x38,
                        0x01, 0x02, 0x04, 0x08,
                        0x01, 0xFF, 0x11, 0x00,
                        0x02, 0x01, 0x05};
  EXPECT_EQ(Bytes(b, b + 35), expect);
  pt::Sample t{};
  ASSERT_TRUE(pt::unpack_sample(b, 35, &t));
  EXPECT_EQ(t.device_time_ms, s.device_time_ms);
  EXPECT_EQ(t.counter, s.counter);
  for (int k = 0; k < pt::kSensors; ++k) {
    EXPECT_EQ(t.object_raw[k], s.object_raw[k]);
    EXPECT_EQ(t.ambient_raw[k], s.ambient_raw[k]);
    EXPECT_EQ(t.sensor_flags[k], s.sensor_flags[k]);
  }
  EXPECT_EQ(t.applied[0], -255);
  EXPECT_EQ(t.applied[1], 17);
  EXPECT_EQ(t.fault_bits, 0x0102);
  EXPECT_EQ(t.state_bits, 0x05);
  EXPECT_FALSE(pt::unpack_sample(b, 34, &t));
  EXPECT_EQ(pt::pack_sample(s, b, 34), 0u);
}

TEST(PeltierPayload, ConfigHelloBootFaultLayouts) {
  pt::Config c{200, 3, 0x3AAA, 0x3500, 50, 5000, 1000};
  uint8_t b[64];
  ASSERT_EQ(pt::pack_config(c, b, sizeof(b)), 12u);
  EXPECT_EQ(Bytes(b, b + 12),
            Bytes({200, 3, 0xAA, 0x3A, 0x00, 0x35, 50, 0, 0x88, 0x13, 0xE8, 0x03}));
  pt::Config c2{};
  ASSERT_TRUE(pt::unpack_config(b, 12, &c2));
  EXPECT_EQ(c2.t_max_raw, 0x3AAA);
  EXPECT_EQ(c2.lease_max_ms, 5000);
  EXPECT_FALSE(pt::unpack_config(b, 11, &c2));

  pt::HelloInfo h{};
  h.protocol_version = 1;
  h.firmware_major = 1;
  h.firmware_minor = 2;
  h.firmware_patch = 3;
  h.board_id = 0xDEADBEEFu;
  for (int k = 0; k < pt::kSensors; ++k) h.sensor_address[k] = static_cast<uint8_t>(0x5A + k);
  h.config = c;
  h.reset_cause = pt::ResetCause::watchdog;
  ASSERT_EQ(pt::pack_hello(h, b, sizeof(b)), 25u);
  EXPECT_EQ(Bytes(b, b + 12), Bytes({1, 1, 2, 3, 0xEF, 0xBE, 0xAD, 0xDE, 0x5A, 0x5B, 0x5C, 0x5D}));
  EXPECT_EQ(b[12], 200);
  EXPECT_EQ(b[24], 3);
  pt::HelloInfo h2{};
  ASSERT_TRUE(pt::unpack_hello(b, 25, &h2));
  EXPECT_EQ(h2.board_id, 0xDEADBEEFu);
  EXPECT_EQ(h2.sensor_address[3], 0x5D);
  EXPECT_EQ(h2.config.stale_ms, 1000);
  EXPECT_EQ(h2.reset_cause, pt::ResetCause::watchdog);
  b[24] = 0x77;  // a cause this version does not know
  ASSERT_TRUE(pt::unpack_hello(b, 25, &h2));
  EXPECT_EQ(h2.reset_cause, pt::ResetCause::unknown);

  pt::BootInfo bi{1, 1, 0, 0, pt::ResetCause::brown_out};
  ASSERT_EQ(pt::pack_boot(bi, b, sizeof(b)), 5u);
  EXPECT_EQ(Bytes(b, b + 5), Bytes({1, 1, 0, 0, 2}));
  pt::BootInfo bi2{};
  ASSERT_TRUE(pt::unpack_boot(b, 5, &bi2));
  EXPECT_EQ(bi2.reset_cause, pt::ResetCause::brown_out);

  pt::FaultInfo f{pt::fault_over_temperature | pt::fault_sensor_stale, 0x11223344u, 2, 0x3B00};
  ASSERT_EQ(pt::pack_fault(f, b, sizeof(b)), 9u);
  EXPECT_EQ(Bytes(b, b + 9), Bytes({0x09, 0x00, 0x44, 0x33, 0x22, 0x11, 0x02, 0x00, 0x3B}));
  pt::FaultInfo f2{};
  ASSERT_TRUE(pt::unpack_fault(b, 9, &f2));
  EXPECT_EQ(f2.device_time_ms, 0x11223344u);
  EXPECT_FALSE(pt::unpack_fault(b, 10, &f2));
}

// The DIAGNOSTICS reply data, offset by offset as tabulated in docs/protocol.md.
TEST(PeltierPayload, DiagnosticsLayout) {
  pt::Diagnostics d{0x01020304u, 0x05060708u, 0x090A, 0x0B0C, 0x0D0E, 0x0F10, 0x11121314u, 0x1516,
                    17658, 13658, 10000, 1000};
  uint8_t b[40];
  ASSERT_EQ(pt::pack_diagnostics(d, b, sizeof(b)), 30u);
  EXPECT_EQ(Bytes(b, b + 30), Bytes({0x04, 0x03, 0x02, 0x01, 0x08, 0x07, 0x06, 0x05, 0x0A, 0x09, 0x0C, 0x0B,
                                     0x0E, 0x0D, 0x10, 0x0F, 0x14, 0x13, 0x12, 0x11, 0x16, 0x15,
                                     0xFA, 0x44, 0x5A, 0x35, 0x10, 0x27, 0xE8, 0x03}));
  pt::Diagnostics e{};
  ASSERT_TRUE(pt::unpack_diagnostics(b, 30, &e));
  EXPECT_EQ(e.duplicates, 0x11121314u);
  EXPECT_EQ(e.envelope_t_min_raw, 13658);
  EXPECT_EQ(e.envelope_stale_max_ms, 1000);
  EXPECT_FALSE(pt::unpack_diagnostics(b, 29, &e));
  EXPECT_EQ(pt::pack_diagnostics(d, b, 29), 0u);
}

TEST(PeltierSmbusPec, MatchesPublishedValues) {
  // CRC catalogue, CRC-8/SMBUS: check=0xf4.
  const uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(fw::smbus_pec(check, sizeof(check)), 0xF4);
  // MLX90614 datasheet, SMBus examples: read word SA 0x5A, command 0x07, data 0x3AD2, PEC 0x30;
  // write word SA 0x5A, command 0x22, data 0xC807, PEC 0x48.
  const uint8_t write[] = {0xB4, 0x22, 0x07, 0xC8};
  EXPECT_EQ(fw::smbus_pec(write, sizeof(write)), 0x48);
  EXPECT_TRUE(fw::mlx_word_valid(0x5A, fw::kMlxRamObject, 0xD2, 0x3A, 0x30));
  EXPECT_FALSE(fw::mlx_word_valid(0x5A, fw::kMlxRamObject, 0xD2, 0x3A, 0x31));
  EXPECT_FALSE(fw::mlx_word_valid(0x5B, fw::kMlxRamObject, 0xD2, 0x3A, 0x30));  // another sensor's address
  // Bit 15 is the sensor's error flag: a valid PEC over it still is no reading.
  const uint8_t flagged[] = {0xB4, 0x07, 0xB5, 0xD2, 0xBA};
  EXPECT_FALSE(fw::mlx_word_valid(0x5A, fw::kMlxRamObject, 0xD2, 0xBA, fw::smbus_pec(flagged, 5)));
}
