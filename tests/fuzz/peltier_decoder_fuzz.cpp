// libFuzzer target for the Peltier frame decoder and device core (not run by make test).
// `make fuzz` builds it in build/sanitize (clang, -fsanitize=fuzzer,address,undefined) and
// bench/bench_fuzz.py runs it for a fixed budget from a seed corpus of encoder-made frames.
// Without clang, -DFRACPP_FUZZ_REPLAY builds a driver that replays files given on the command line.
//
// Invariants checked on every input (abort on violation):
//  - every frame the decoder accepts is the canonical COBS encoding of the bytes it returned,
//    with a valid CRC (re-encoding it reproduces the fragment exactly);
//  - the device core, fed the same bytes as commands with the clock advancing, never drives a
//    non-zero output while disarmed or faulted, never exceeds its output limit, and answers
//    each accepted command with exactly one reply.
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "fracpp/peltier/device_core.hpp"

namespace pt = fracpp::peltier;

namespace {

class FuzzBoard final : public pt::Hardware {
 public:
  uint32_t now = 0;
  int16_t out[2] = {0, 0};
  uint32_t replies = 0;
  uint16_t object = 14908;
  bool fail = false;
  pt::FrameDecoder rx;

  uint32_t millis() override { return now; }
  void write_outputs(int16_t u1, int16_t u2) override {
    out[0] = u1;
    out[1] = u2;
  }
  bool read_sensor(uint8_t, uint16_t* o, uint16_t* a) override {
    if (fail) return false;
    *o = object;
    *a = 14800;
    return true;
  }
  void write_bytes(const uint8_t* data, size_t n) override {
    for (size_t k = 0; k < n; ++k)
      if (rx.push(data[k]) && (rx.frame().type & pt::kReplyBit)) ++replies;
  }
  uint32_t board_id() override { return 1; }
  uint8_t sensor_address(uint8_t index) override { return static_cast<uint8_t>(0x5A + index); }
  pt::ResetCause reset_cause() override { return pt::ResetCause::power_on; }
};

void require(bool ok) {
  if (!ok) abort();
}

void check_decoder(const uint8_t* data, size_t size) {
  pt::FrameDecoder dec;
  size_t start = 0;
  for (size_t i = 0; i < size; ++i) {
    if (dec.push(data[i])) {
      uint8_t enc[pt::kMaxEncoded];
      const size_t n = pt::encode_frame(dec.frame(), enc, sizeof(enc));
      require(n != 0 && n - 1 == i - start);
      for (size_t k = 0; k + 1 < n; ++k) require(enc[k] == data[start + k]);
    }
    if (data[i] == 0) start = i + 1;
  }
}

void check_device(const uint8_t* data, size_t size) {
  FuzzBoard board;
  pt::DeviceCore core(board);
  core.begin();
  uint32_t frames_before = 0;
  for (size_t i = 0; i < size; ++i) {
    // Some input bytes also steer the clock and the sensor, so time-dependent paths are reached.
    if ((data[i] & 0xE0) == 0xE0) board.now += data[i] & 0x1F;
    if (data[i] == 0xDF) board.object = static_cast<uint16_t>(board.object + 500);
    if (data[i] == 0xDE) board.fail = !board.fail;
    const uint32_t replies_before = board.replies;
    frames_before = core.frames_received();
    core.on_byte(data[i]);
    if (core.frames_received() != frames_before) require(board.replies == replies_before + 1);
    core.poll();
    for (int k = 0; k < pt::kOutputs; ++k) {
      const int16_t u = core.applied(k);
      if (!core.armed() || core.fault_bits() != 0) require(u == 0);
      require(u <= core.config().output_limit && u >= -static_cast<int16_t>(core.config().output_limit));
      require(board.out[k] == u);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  check_decoder(data, size);
  check_device(data, size);
  return 0;
}

#ifdef FRACPP_FUZZ_REPLAY
#include <stdio.h>
int main(int argc, char** argv) {
  static uint8_t buf[1 << 20];
  for (int a = 1; a < argc; ++a) {
    FILE* f = fopen(argv[a], "rb");
    if (!f) return 2;
    const size_t n = fread(buf, 1, sizeof(buf), f);
    fclose(f);
    LLVMFuzzerTestOneInput(buf, n);
  }
  return 0;
}
#endif
