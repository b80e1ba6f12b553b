// The portable protocol and device core executed on the ATmega328P itself (in simavr, from
// scripts/build-firmware.sh): 16-bit int, 8-bit registers and avr-g++ 5.4 code generation,
// checked against the same published values and rules as the host tests. Prints over USART0
// and ends with "selftest: PASS" or "selftest: FAIL", then sleeps with interrupts off, which
// ends the simulation.
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>
#include <avr/sleep.h>

#include "fracpp/peltier/device_core.hpp"
#include "smbus_pec.hpp"

namespace pt = fracpp::peltier;

extern "C" void __cxa_pure_virtual() {
  for (;;) {
  }
}

namespace {

void put(char c) {
  while (!(UCSR0A & _BV(UDRE0))) {
  }
  UDR0 = static_cast<uint8_t>(c);
}
void print(const char* s) {
  while (*s) put(*s++);
}
void print_u(uint32_t v) {
  char buf[11];
  int n = 0;
  do {
    buf[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  while (n > 0) put(buf[--n]);
}

uint16_t checks = 0, failures = 0;
void print_flash(const char* s) {
  for (char c = static_cast<char>(pgm_read_byte(s)); c != 0; c = static_cast<char>(pgm_read_byte(++s))) put(c);
}
// what is a PSTR: the messages stay in flash (RAM is the scarce resource here).
void check(bool ok, const char* what) {
  ++checks;
  if (!ok) {
    ++failures;
    print("selftest: failed: ");
    print_flash(what);
    put('\n');
  }
}
#define CHECK(ok, what) check((ok), PSTR(what))

bool equal(const uint8_t* a, const uint8_t* b, size_t n) {
  for (size_t k = 0; k < n; ++k)
    if (a[k] != b[k]) return false;
  return true;
}

class SimBoard final : public pt::Hardware {
 public:
  uint32_t now = 0;
  int16_t out[2] = {0, 0};
  uint16_t object[pt::kSensors] = {14908, 14908, 14908, 14908};
  pt::FrameDecoder rx;
  bool fail[pt::kSensors] = {false, false, false, false};
  uint16_t faults = 0, streams = 0, replies = 0;
  uint8_t last_status = 0xFF;
  uint16_t last_bits = 0;            // the u16 after a faulted status
  uint16_t last_fault_frame = 0;     // fault_bits of the last FAULT frame
  pt::Sample last_sample{};          // of the last reply that carried one

  uint32_t millis() override { return now; }
  void write_outputs(int16_t u1, int16_t u2) override {
    out[0] = u1;
    out[1] = u2;
  }
  bool read_sensor(uint8_t index, uint16_t* o, uint16_t* a) override {
    if (fail[index]) return false;
    *o = object[index];
    *a = 14800;
    return true;
  }
  void write_bytes(const uint8_t* data, size_t n) override {
    for (size_t k = 0; k < n; ++k) {
      if (!rx.push(data[k])) continue;
      const pt::Frame& f = rx.frame();
      if (f.type == static_cast<uint8_t>(pt::MsgType::fault)) {
        ++faults;
        last_fault_frame = static_cast<uint16_t>(f.payload[0] | (f.payload[1] << 8));
      }
      if (f.type == static_cast<uint8_t>(pt::MsgType::stream_sample)) ++streams;
      if (f.type & pt::kReplyBit) {
        ++replies;
        last_status = f.payload[0];
        last_bits = f.length >= 3 ? static_cast<uint16_t>(f.payload[1] | (f.payload[2] << 8)) : 0;
        if (f.length == 36) pt::unpack_sample(f.payload + 1, 35, &last_sample);
      }
    }
  }
  uint32_t board_id() override { return 7; }
  uint8_t sensor_address(uint8_t index) override { return static_cast<uint8_t>(0x5A + index); }
  pt::ResetCause reset_cause() override { return pt::ResetCause::power_on; }
};

// The board and the core live on device_checks()'s stack, so that their RAM is not taken while
// the codec checks use their large buffers (the chip has 2 KB).
SimBoard* g_board = nullptr;
pt::DeviceCore* g_core = nullptr;
uint8_t g_seq = 0;

uint8_t command_with_seq(pt::MsgType type, const uint8_t* payload, uint8_t n, uint8_t seq) {
  SimBoard& board = *g_board;
  pt::DeviceCore& core = *g_core;
  pt::Frame f{};
  f.version = pt::kProtocolVersion;
  f.type = static_cast<uint8_t>(type);
  f.seq = seq;
  f.length = n;
  for (uint8_t k = 0; k < n; ++k) f.payload[k] = payload[k];
  uint8_t buf[pt::kMaxEncoded];
  const size_t m = pt::encode_frame(f, buf, sizeof(buf));
  board.last_status = 0xFF;
  for (size_t k = 0; k < m; ++k) core.on_byte(buf[k]);
  return board.last_status;
}

// A new seq per command: a repeated one is answered from the reply cache.
uint8_t command(pt::MsgType type, const uint8_t* payload, uint8_t n) { return command_with_seq(type, payload, n, ++g_seq); }

void run(uint32_t ms) {
  SimBoard& board = *g_board;
  pt::DeviceCore& core = *g_core;
  for (uint32_t t = 0; t < ms; ++t) {
    ++board.now;
    core.poll();
  }
}

void codec_checks() {
  uint8_t big_in[256], big_out[260], big_back[256];
  const uint8_t digits[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  CHECK(pt::crc16_ccitt_false(digits, 9) == 0x29B1, "CRC-16/CCITT-FALSE check value");
  CHECK(fw::smbus_pec(digits, 9) == 0xF4, "CRC-8/SMBUS check value");
  CHECK(fw::mlx_word_valid(0x5A, fw::kMlxRamObject, 0xD2, 0x3A, 0x30), "MLX90614 datasheet PEC example");

  const uint8_t in1[4] = {0x11, 0x22, 0x00, 0x33};
  const uint8_t out1[5] = {0x03, 0x11, 0x22, 0x02, 0x33};
  uint8_t enc[8], dec[8];
  CHECK(pt::cobs_encode(in1, 4, enc, sizeof(enc)) == 5 && equal(enc, out1, 5), "COBS 11 22 00 33");
  CHECK(pt::cobs_decode(out1, 5, dec, sizeof(dec)) == 4 && equal(dec, in1, 4), "COBS decode 11 22 00 33");
  // Wikipedia's 01..FF example: FF 01..FE 02 FF.
  for (int k = 0; k < 255; ++k) big_in[k] = static_cast<uint8_t>(k + 1);
  const size_t n = pt::cobs_encode(big_in, 255, big_out, sizeof(big_out));
  CHECK(n == 257 && big_out[0] == 0xFF && big_out[254] == 0xFE && big_out[255] == 0x02 && big_out[256] == 0xFF,
        "COBS 254-byte run");
  CHECK(pt::cobs_decode(big_out, n, big_back, sizeof(big_back)) == 255 && equal(big_back, big_in, 255),
        "COBS 254-byte run decodes");

  pt::Frame hello{};
  hello.version = 1;
  hello.type = 1;
  hello.seq = 7;
  const uint8_t wire[7] = {0x06, 0x01, 0x01, 0x07, 0x7A, 0xB8, 0x00};
  uint8_t buf[pt::kMaxEncoded];
  CHECK(pt::encode_frame(hello, buf, sizeof(buf)) == 7 && equal(buf, wire, 7), "HELLO frame bytes");
  pt::FrameDecoder d;
  bool got = false;
  for (int k = 0; k < 7; ++k) got = d.push(wire[k]) || got;
  CHECK(got && d.frame().seq == 7 && d.frame().length == 0, "HELLO frame decodes");

  pt::Sample s{};
  s.device_time_ms = 0x04030201u;
  s.applied[0] = -255;
  s.fault_bits = 0x0102;
  uint8_t packed[40];
  CHECK(pt::pack_sample(s, packed, sizeof(packed)) == 35, "Sample size");
  CHECK(packed[0] == 1 && packed[3] == 4 && packed[28] == 0x01 && packed[29] == 0xFF && packed[32] == 2 &&
            packed[33] == 1,
        "Sample little-endian layout");
  pt::Sample t{};
  CHECK(pt::unpack_sample(packed, 35, &t) && t.applied[0] == -255 && t.device_time_ms == 0x04030201u,
        "Sample round trip");
}

void device_checks() {
  SimBoard board;
  pt::DeviceCore core(board);
  g_board = &board;
  g_core = &core;
  board.now = 0xFFFFFF00u;  // the millis wrap falls inside these checks
  core.begin();
  run(20);
  CHECK(command(pt::MsgType::hello, nullptr, 0) == 0, "HELLO");
  CHECK(command(pt::MsgType::sample, nullptr, 0) == 0, "SAMPLE");
  CHECK(command(pt::MsgType::arm, nullptr, 0) == 0, "ARM");
  pt::SetOut so{200, -100, 300};
  uint8_t p[6];
  pt::pack_set_out(so, p, sizeof(p));
  CHECK(command(pt::MsgType::set_out, p, 6) == 0 && board.out[0] == 200 && board.out[1] == -100, "SET_OUT applies");
  run(299);
  CHECK(board.out[0] == 200, "lease holds across the wrap");
  run(1);
  CHECK(board.out[0] == 0 && core.lease_expired(), "lease expires across the wrap");

  const uint8_t period[2] = {50, 0};
  CHECK(command(pt::MsgType::stream, period, 2) == 0, "STREAM");
  run(1000);
  CHECK(board.streams == 20, "20 stream samples in 1000 ms at 50 ms");
  CHECK(command(pt::MsgType::stream, period, 1) == static_cast<uint8_t>(pt::Status::bad_length), "bad length");

  pt::Config c = core.config();
  c.slew_limit = 2;
  uint8_t cfg[12];
  pt::pack_config(c, cfg, sizeof(cfg));
  CHECK(command(pt::MsgType::set_config, cfg, 12) == 0, "SET_CONFIG");
  so.u1 = 100;
  so.u2 = 0;
  so.lease_ms = 1000;
  pt::pack_set_out(so, p, sizeof(p));
  CHECK(command(pt::MsgType::set_out, p, 6) == 0, "SET_OUT with slew");
  run(10);
  CHECK(board.out[0] == 20, "slew 2 counts/ms");

  board.object[1] = 17159;
  run(16);
  CHECK(core.fault_bits() == pt::fault_over_temperature && board.out[0] == 0 && board.faults == 1,
        "over-temperature trips");
  CHECK(command(pt::MsgType::clear_fault, nullptr, 0) == static_cast<uint8_t>(pt::Status::faulted),
        "CLEAR_FAULT refused while hot");
  board.object[1] = 14908;
  run(16);
  CHECK(command(pt::MsgType::clear_fault, nullptr, 0) == 0 && core.fault_bits() == 0, "CLEAR_FAULT once cool");

  // Issue 11. The envelope: a configuration may tighten the limits, never widen them.
  pt::pack_config(pt::default_config(), cfg, sizeof(cfg));
  CHECK(command(pt::MsgType::set_config, cfg, 12) == 0 && core.config().slew_limit == 0, "SET_CONFIG defaults");
  pt::Config wide = core.config();
  wide.t_max_raw = 65535;
  wide.t_min_raw = 0;
  wide.lease_max_ms = 65535;
  pt::pack_config(wide, cfg, sizeof(cfg));
  CHECK(command(pt::MsgType::set_config, cfg, 12) == static_cast<uint8_t>(pt::Status::bad_value) &&
            core.config().t_max_raw == 17158,
        "SET_CONFIG cannot switch the interlocks off");
  wide = core.config();
  wide.t_max_raw = pt::kEnvelopeTMaxRaw + 1;
  pt::pack_config(wide, cfg, sizeof(cfg));
  CHECK(command(pt::MsgType::set_config, cfg, 12) == static_cast<uint8_t>(pt::Status::bad_value), "t_max above the envelope");
  wide = core.config();
  wide.stale_ms = pt::kEnvelopeStaleMaxMs + 1;
  pt::pack_config(wide, cfg, sizeof(cfg));
  CHECK(command(pt::MsgType::set_config, cfg, 12) == static_cast<uint8_t>(pt::Status::bad_value), "stale_ms above the envelope");

  // A refused CLEAR_FAULT names the conditions that still hold, not every latched bit.
  board.object[2] = 17159;
  run(16);
  board.object[2] = 14908;
  board.object[1] = 13907;
  run(16);
  CHECK(command(pt::MsgType::clear_fault, nullptr, 0) == static_cast<uint8_t>(pt::Status::faulted) &&
            board.last_bits == pt::fault_under_temperature &&
            core.fault_bits() == (pt::fault_over_temperature | pt::fault_under_temperature),
        "refused CLEAR_FAULT returns what still holds");
  board.object[1] = 14908;
  run(16);
  CHECK(command(pt::MsgType::clear_fault, nullptr, 0) == 0, "CLEAR_FAULT after both");

  // Exactly-once retries compare the payload, not its CRC: these two share the CRC 0x6A1B.
  const uint8_t a[6] = {0x14, 0x00, 0x14, 0x00, 0xE8, 0x03};
  const uint8_t b[6] = {0x4C, 0xFF, 0xEC, 0xFF, 0x53, 0x00};
  CHECK(pt::crc16_ccitt_false(a, 6) == 0x6A1B && pt::crc16_ccitt_false(b, 6) == 0x6A1B, "CRC collision pair");
  CHECK(command(pt::MsgType::arm, nullptr, 0) == 0, "ARM again");
  const uint8_t same = ++g_seq;
  CHECK(command_with_seq(pt::MsgType::set_and_read, a, 6, same) == 0 && board.out[0] == 20, "first of the pair");
  CHECK(command_with_seq(pt::MsgType::set_and_read, b, 6, same) == 0 && board.out[0] == -180 && board.out[1] == -20 &&
            core.duplicates() == 0,
        "same seq, same CRC, other payload: executed");
  CHECK(command_with_seq(pt::MsgType::set_and_read, b, 6, same) == 0 && core.duplicates() == 1, "a true repeat is cached");

  // A sensor frozen through a sustained step of its Peltier is stuck: fault, outputs cut.
  so.u1 = 200;
  so.u2 = 0;
  so.lease_ms = 6000;
  pt::pack_set_out(so, p, sizeof(p));
  CHECK(command(pt::MsgType::set_out, p, 6) == 0, "SET_OUT step");
  run(pt::kStuckWindowMs - 1);
  CHECK(core.fault_bits() == 0, "not judged before the window ends");
  run(1);
  CHECK(core.fault_bits() == pt::fault_sensor_stuck && board.out[0] == 0 && board.last_fault_frame == pt::fault_sensor_stuck,
        "stuck sensor trips");
  CHECK(command(pt::MsgType::clear_fault, nullptr, 0) == 0, "CLEAR_FAULT forgets the stuck verdict");

  // A sensor never read since boot is flagged unread and stale, and its 0 trips nothing.
  board.fail[3] = true;
  core.begin();
  CHECK(command(pt::MsgType::sample, nullptr, 0) == 0 && board.last_sample.object_raw[3] == 0 &&
            board.last_sample.sensor_flags[3] == (pt::sensor_read_error | pt::sensor_stale | pt::sensor_unread) &&
            board.last_sample.sensor_flags[0] == pt::sensor_ok && board.last_sample.object_raw[0] == 14908,
        "first reply: every sensor read, the unread one flagged");
  run(20);
  CHECK((core.fault_bits() & pt::fault_under_temperature) == 0, "no interlock on a placeholder");
  CHECK(command(pt::MsgType::diagnostics, nullptr, 0) == 0, "DIAGNOSTICS");
}

// Stack high-water mark: paint the free RAM between the static data and the stack at start,
// find the deepest byte overwritten at the end.
extern "C" uint8_t __heap_start;
constexpr uint8_t kPaint = 0xA5;
void paint_stack() {
  uint8_t here;
  for (uint8_t* p = &__heap_start; p < &here - 16; ++p) *p = kPaint;
}
uint16_t stack_used() {
  const uint8_t* p = &__heap_start;
  while (*p == kPaint && p < reinterpret_cast<const uint8_t*>(RAMEND)) ++p;
  return static_cast<uint16_t>(RAMEND + 1 - reinterpret_cast<uintptr_t>(p));
}

}  // namespace

int main() {
  paint_stack();
  UCSR0A = _BV(U2X0);
  UBRR0L = 7;
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
  UCSR0B = _BV(TXEN0);
  codec_checks();
  const uint16_t codec_stack = stack_used();
  paint_stack();
  device_checks();
  const uint16_t device_stack = stack_used();
  print("selftest: ");
  print_u(checks);
  print(" checks, ");
  print_u(failures);
  print(" failed; stack high-water: codec checks ");
  print_u(codec_stack);
  print(" B (their 772 B of test buffers included), device core ");
  print_u(device_stack);
  print(" B (its board and core objects of ");
  print_u(static_cast<uint16_t>(sizeof(SimBoard) + sizeof(pt::DeviceCore)));
  print(" B included), static RAM ");
  print_u(reinterpret_cast<uintptr_t>(&__heap_start) - RAMSTART);
  print(" B\n");
  print(failures == 0 ? "selftest: PASS\n" : "selftest: FAIL\n");
  while (!(UCSR0A & _BV(TXC0))) {
  }
  cli();
  sleep_enable();
  sleep_cpu();
  return 0;
}
