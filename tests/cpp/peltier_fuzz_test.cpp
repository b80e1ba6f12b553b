// Randomised and exhaustive corruption of frames through the streaming decoder.
//
// What is provable, and asserted exactly:
//  - The decoder accepts a fragment only if it is the canonical COBS encoding of header +
//    payload + CRC with a matching CRC-16/CCITT-FALSE (checked against a table-driven reference
//    CRC and a reference COBS encoder written here from Cheshire & Baker 1999).
//  - A substituted non-code byte that stays non-zero changes exactly one decoded byte: an error
//    burst of at most 8 bits, which a degree-16 CRC always detects (Peterson & Brown 1961). So
//    every such corruption, bit flips included, is rejected.
//  - CRC-16/CCITT (0x1021 = (x + 1) * primitive) has Hamming distance 4 below 32751 bits
//    (Koopman & Chakravarty 2004): every 1-, 2- and 3-bit error and every burst of at most 16
//    bits within header + payload is rejected. Checked exhaustively over syndromes for every
//    frame length, together with the bursts that reach into the CRC field (sent LSB first, the
//    frame is not a codeword of the cyclic code, so those are not covered by the theorem).
// What is not provable: a corrupted COBS code byte, a byte turned into the delimiter, a
// dropped or inserted byte moves bytes around and changes the length; the CRC then catches all
// but about 2^-16 of them. Those cases are counted: each accepted one must be, byte for byte,
// the valid encoding of a different frame, and their number must stay within twice the 2^-16
// expectation (fixed seeds: the counts are deterministic).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "fracpp/peltier/protocol.hpp"

namespace pt = fracpp::peltier;
using Bytes = std::vector<uint8_t>;

namespace {

// Reference CRC-16/CCITT-FALSE, table-driven (the codec's is bitwise).
struct RefCrc {
  uint16_t table[256];
  RefCrc() {
    for (int b = 0; b < 256; ++b) {
      uint16_t r = static_cast<uint16_t>(b << 8);
      for (int k = 0; k < 8; ++k) r = static_cast<uint16_t>((r & 0x8000) ? (r << 1) ^ 0x1021 : r << 1);
      table[b] = r;
    }
  }
  uint16_t operator()(const uint8_t* d, size_t n) const {
    uint16_t c = 0xFFFF;
    for (size_t i = 0; i < n; ++i) c = static_cast<uint16_t>((c << 8) ^ table[((c >> 8) ^ d[i]) & 0xFF]);
    return c;
  }
};
const RefCrc ref_crc;

// Reference COBS encoder: split at zeros (and every 254 non-zero bytes), code = run + 1.
// (Element-wise copies: GCC 12 at -O3 misjudges vector::insert here with -Wstringop-overflow.)
void append_block(Bytes& out, const Bytes& run) {
  out.push_back(static_cast<uint8_t>(run.size() + 1));
  for (uint8_t b : run) out.push_back(b);
}
Bytes ref_cobs(const Bytes& in) {
  Bytes out;
  Bytes run;
  for (size_t i = 0; i < in.size(); ++i) {
    if (in[i] == 0) {
      append_block(out, run);
      run.clear();
    } else {
      run.push_back(in[i]);
      if (run.size() == 254 && i + 1 < in.size()) {
        append_block(out, run);
        run.clear();
      }
    }
  }
  append_block(out, run);
  return out;
}

// Header + payload + CRC (LSB first), as docs/protocol.md specifies.
Bytes ref_raw(const pt::Frame& f) {
  Bytes raw = {f.version, f.type, f.seq};
  for (int k = 0; k < f.length; ++k) raw.push_back(f.payload[k]);
  const uint16_t c = ref_crc(raw.data(), raw.size());
  raw.push_back(static_cast<uint8_t>(c & 0xFF));
  raw.push_back(static_cast<uint8_t>(c >> 8));
  return raw;
}

pt::Frame random_frame(std::mt19937& rng) {
  pt::Frame f{};
  f.version = (rng() % 8 == 0) ? static_cast<uint8_t>(rng()) : pt::kProtocolVersion;
  f.type = static_cast<uint8_t>(rng());
  f.seq = static_cast<uint8_t>(rng());
  f.length = static_cast<uint8_t>(rng() % (pt::kMaxPayload + 1));
  const unsigned zero_every = 1 + rng() % 16;  // dense zeros to none
  for (int k = 0; k < f.length; ++k) f.payload[k] = (rng() % zero_every == 0) ? 0 : static_cast<uint8_t>(rng());
  return f;
}

// Feeds fragments to one decoder and checks every accepted frame against the references.
struct Harness {
  pt::FrameDecoder dec;
  uint64_t accepted = 0;
  uint64_t invalid_accepts = 0;  // accepted although not a valid encoding: must stay 0
  uint64_t same_as_original = 0;

  // Feeds 0x00, bytes, 0x00; returns the frames accepted.
  int feed(const Bytes& bytes, const Bytes* original_encoding = nullptr) {
    int got = 0;
    dec.push(0x00);
    size_t fragment_start = 0;
    for (size_t i = 0; i <= bytes.size(); ++i) {
      const uint8_t b = i < bytes.size() ? bytes[i] : 0x00;
      if (dec.push(b)) {
        ++got;
        ++accepted;
        const Bytes fragment(bytes.begin() + static_cast<long>(fragment_start), bytes.begin() + static_cast<long>(i));
        const Bytes canonical = ref_cobs(ref_raw(dec.frame()));
        if (fragment != canonical) ++invalid_accepts;
        if (original_encoding && fragment == *original_encoding) ++same_as_original;
      }
      if (b == 0x00) fragment_start = i + 1;
    }
    return got;
  }
};

// Positions of COBS code bytes in an encoding (without its delimiter).
std::vector<bool> code_positions(const Bytes& enc) {
  std::vector<bool> is_code(enc.size(), false);
  for (size_t i = 0; i < enc.size(); i += enc[i]) is_code[i] = true;
  return is_code;
}

}  // namespace

TEST(PeltierFuzz, ValidFramesRoundTrip) {
  std::mt19937 rng(1);
  Harness h;
  for (int trial = 0; trial < 100000; ++trial) {
    const pt::Frame f = random_frame(rng);
    uint8_t buf[pt::kMaxEncoded];
    const size_t n = pt::encode_frame(f, buf, sizeof(buf));
    ASSERT_GT(n, 0u);
    Bytes enc(buf, buf + n - 1);
    ASSERT_EQ(enc, ref_cobs(ref_raw(f)));
    ASSERT_EQ(h.feed(enc), 1);
    const pt::Frame& g = h.dec.frame();
    ASSERT_EQ(g.version, f.version);
    ASSERT_EQ(g.type, f.type);
    ASSERT_EQ(g.seq, f.seq);
    ASSERT_EQ(g.length, f.length);
    for (int k = 0; k < f.length; ++k) ASSERT_EQ(g.payload[k], f.payload[k]);
  }
  EXPECT_EQ(h.invalid_accepts, 0u);
}

TEST(PeltierFuzz, RandomBytesOnlyEverYieldValidFrames) {
  // Random fragments with zeros at several densities: short garbage, frame-sized, overlong.
  std::mt19937 rng(2);
  Harness h;
  uint64_t fragments = 0;
  for (int chunk = 0; chunk < 700; ++chunk) {
    const unsigned zero_every = 3 + rng() % 50;
    Bytes bytes(20000);
    for (auto& b : bytes) b = (rng() % zero_every == 0) ? 0 : static_cast<uint8_t>(1 + rng() % 255);
    for (uint8_t b : bytes) fragments += b == 0;
    h.feed(bytes);
  }
  EXPECT_GT(fragments, 400000u);
  EXPECT_EQ(h.invalid_accepts, 0u);
  EXPECT_LE(h.accepted, 2 * fragments / 65536 + 4);
}

TEST(PeltierFuzz, EverySingleByteCorruptionDropAndInsertion) {
  std::mt19937 rng(3);
  Harness h;
  uint64_t provable = 0, provable_accepted = 0;
  uint64_t other = 0, other_accepted = 0;
  for (int trial = 0; trial < 170; ++trial) {
    const pt::Frame f = random_frame(rng);
    const Bytes enc = ref_cobs(ref_raw(f));
    const std::vector<bool> is_code = code_positions(enc);
    for (size_t i = 0; i < enc.size(); ++i) {
      // Substitution by every other value.
      for (int v = 0; v < 256; ++v) {
        if (v == enc[i]) continue;
        Bytes m = enc;
        m[static_cast<size_t>(i)] = static_cast<uint8_t>(v);
        const int got = h.feed(m, &enc);
        if (!is_code[i] && v != 0) {
          ++provable;
          provable_accepted += static_cast<uint64_t>(got);
        } else {
          ++other;
          other_accepted += static_cast<uint64_t>(got);
        }
      }
      // Dropped byte.
      Bytes d = enc;
      d.erase(d.begin() + static_cast<long>(i));
      ++other;
      other_accepted += static_cast<uint64_t>(h.feed(d, &enc));
    }
    // Inserted byte (every value, every position including the end).
    for (size_t i = 0; i <= enc.size(); ++i) {
      for (int v = 0; v < 256; ++v) {
        if (v == 0 && (i == 0 || i == enc.size())) continue;  // an extra idle delimiter, no corruption
        Bytes m = enc;
        m.insert(m.begin() + static_cast<long>(i), static_cast<uint8_t>(v));
        ++other;
        other_accepted += static_cast<uint64_t>(h.feed(m, &enc));
      }
    }
  }
  EXPECT_GT(provable + other, 3000000u);
  EXPECT_GT(provable, 1000000u);
  EXPECT_EQ(provable_accepted, 0u) << "of " << provable << " non-code substitutions";
  EXPECT_EQ(h.invalid_accepts, 0u);
  EXPECT_EQ(h.same_as_original, 0u);
  EXPECT_LE(other_accepted, 2 * other / 65536 + 4) << "of " << other;
  RecordProperty("undetected_structural", static_cast<int>(other_accepted));
  RecordProperty("structural_mutants", static_cast<int>(other));
}

TEST(PeltierFuzz, EveryBitFlipOfTheEncoding) {
  std::mt19937 rng(4);
  Harness h;
  for (int trial = 0; trial < 3000; ++trial) {
    const pt::Frame f = random_frame(rng);
    const Bytes enc = ref_cobs(ref_raw(f));
    const std::vector<bool> is_code = code_positions(enc);
    for (size_t i = 0; i < enc.size(); ++i) {
      for (int bit = 0; bit < 8; ++bit) {
        Bytes m = enc;
        m[i] = static_cast<uint8_t>(m[i] ^ (1u << bit));
        const int got = h.feed(m, &enc);
        if (!is_code[i] && m[i] != 0) {
          ASSERT_EQ(got, 0) << "bit " << bit << " of byte " << i;
        }
      }
    }
  }
  EXPECT_EQ(h.invalid_accepts, 0u);
  EXPECT_EQ(h.same_as_original, 0u);
}

TEST(PeltierFuzz, CrcCatchesEveryShortErrorInTheDecodedFrame) {
  // Errors applied to header + payload + CRC, then encoded as the line would carry them.
  std::mt19937 rng(5);
  Harness h;
  uint64_t patterns = 0;
  for (int trial = 0; trial < 4; ++trial) {
    pt::Frame f = random_frame(rng);
    f.length = static_cast<uint8_t>(pt::kMaxPayload - trial);  // long frames: the hardest case
    for (int k = 0; k < f.length; ++k) f.payload[k] = static_cast<uint8_t>(rng());
    const Bytes raw = ref_raw(f);
    const size_t bits = raw.size() * 8;
    auto flip = [&](Bytes& r, size_t bit) { r[bit / 8] = static_cast<uint8_t>(r[bit / 8] ^ (0x80u >> (bit % 8))); };
    auto check = [&](const Bytes& r) {
      ++patterns;
      ASSERT_EQ(h.feed(ref_cobs(r)), 0);
    };
    // All 1- and 2-bit errors.
    for (size_t a = 0; a < bits; ++a) {
      Bytes r = raw;
      flip(r, a);
      check(r);
      for (size_t b = a + 1; b < bits; ++b) {
        Bytes s = r;
        flip(s, b);
        check(s);
      }
    }
    // 3-bit errors, sampled.
    for (int k = 0; k < 100000; ++k) {
      const size_t a = rng() % bits, b = rng() % bits, c = rng() % bits;
      if (a == b || b == c || a == c) continue;
      Bytes r = raw;
      flip(r, a);
      flip(r, b);
      flip(r, c);
      check(r);
    }
    // Bursts of 3..16 bits within header + payload (first and last bit set, the inside
    // sampled), MSB-first bit order; those reaching into the CRC are counted exhaustively below.
    for (size_t len = 3; len <= 16; ++len) {
      for (size_t start = 0; start + len <= bits - 8 * pt::kCrcSize; ++start) {
        for (int k = 0; k < 4; ++k) {
          Bytes r = raw;
          flip(r, start);
          flip(r, start + len - 1);
          const uint32_t inside = k == 0 ? 0xFFFFFFFFu : static_cast<uint32_t>(rng());
          for (size_t j = 1; j + 1 < len; ++j)
            if ((inside >> j) & 1u) flip(r, start + j);
          check(r);
        }
      }
    }
  }
  EXPECT_GT(patterns, 500000u);
  EXPECT_EQ(h.accepted, 0u);
}

namespace {

// The decoder accepts a corrupted frame iff crc(data ^ e_data) == crc_received ^ e_crc. The CRC is
// affine, crc(a ^ e) = crc(a) ^ crc(e) ^ crc(0), so that happens iff the syndrome
// S(e) = crc(e_data) ^ crc(0) ^ e_crc is zero, whatever the data. S is linear in the error bits:
// one syndrome per bit position of the longest frame (64 bytes; a shorter frame's bits are the
// last ones of it, as the syndrome depends only on the distance from the end) settles every
// error pattern of every frame length exactly.
std::vector<uint16_t> bit_syndromes() {
  const size_t n = pt::kMaxFrame;
  std::vector<uint16_t> syn(n * 8);
  Bytes zero(n - 2, 0);
  const uint16_t crc0 = ref_crc(zero.data(), zero.size());
  for (size_t b = 0; b < n * 8; ++b) {
    const size_t byte = b / 8;
    const uint8_t mask = static_cast<uint8_t>(0x80u >> (b % 8));  // MSB-first, the CRC's order
    if (byte < n - 2) {
      Bytes e = zero;
      e[byte] = mask;
      syn[b] = static_cast<uint16_t>(ref_crc(e.data(), e.size()) ^ crc0);
    } else {
      syn[b] = static_cast<uint16_t>(byte == n - 2 ? mask : mask << 8);  // CRC sent LSB first
    }
  }
  return syn;
}

// Bursts of exactly `len` bits (first and last bit in error), every start and every interior,
// enumerated in Gray-code order; position maps a burst bit index to a syndrome index. Counts the
// undetected ones, and separately those lying wholly in header + payload (syndrome indices
// below `data_bits`), which the burst theorem rules out.
struct BurstCount {
  uint64_t total = 0, missed = 0, missed_in_data = 0;
};
template <class Position>
void count_bursts(const std::vector<uint16_t>& syn, size_t len, size_t data_bits, Position position, BurstCount* c) {
  const size_t bits = syn.size();
  for (size_t s = 0; s + len <= bits; ++s) {
    bool in_data = true;
    for (size_t j = 0; j < len; ++j) in_data = in_data && position(s + j) < data_bits;
    uint16_t acc = syn[position(s)];
    if (len > 1) acc = static_cast<uint16_t>(acc ^ syn[position(s + len - 1)]);
    const size_t inner = len > 2 ? len - 2 : 0;
    const uint32_t count = 1u << inner;
    for (uint32_t g = 0;; ++g) {
      ++c->total;
      if (acc == 0) {
        ++c->missed;
        if (in_data) ++c->missed_in_data;
      }
      if (g + 1 == count) break;
      const int flip = __builtin_ctz(g + 1);  // Gray code: one interior bit changes per step
      acc = static_cast<uint16_t>(acc ^ syn[position(s + 1 + static_cast<size_t>(flip))]);
    }
  }
}

}  // namespace

TEST(PeltierFuzz, ExhaustiveCrcGuaranteesForEveryFrameLength) {
  const std::vector<uint16_t> syn = bit_syndromes();
  const size_t bits = syn.size();
  // Every 1-bit error: no zero syndrome. Every 2-bit error: all syndromes distinct.
  std::vector<int> where(65536, -1);
  for (size_t b = 0; b < bits; ++b) {
    ASSERT_NE(syn[b], 0) << "bit " << b;
    ASSERT_EQ(where[syn[b]], -1) << "bits " << where[syn[b]] << " and " << b;
    where[syn[b]] = static_cast<int>(b);
  }
  // Every 3-bit error: no pair's syndrome equals a third bit's.
  for (size_t a = 0; a < bits; ++a)
    for (size_t b = a + 1; b < bits; ++b) ASSERT_EQ(where[syn[a] ^ syn[b]], -1) << a << ", " << b;
  // Every burst of up to 16 bits, in the CRC's bit order (MSB first within each byte) and in the
  // line's (the UART sends each byte LSB first).
  const size_t data_bits = (pt::kMaxFrame - pt::kCrcSize) * 8;
  auto crc_order = [](size_t i) { return i; };
  auto line_order = [](size_t w) { return (w / 8) * 8 + (7 - w % 8); };
  BurstCount crc_all, line_all;
  for (size_t len = 1; len <= 16; ++len) {
    BurstCount a, b;
    count_bursts(syn, len, data_bits, crc_order, &a);
    count_bursts(syn, len, data_bits, line_order, &b);
    // Peterson & Brown: none within header + payload, in CRC order.
    EXPECT_EQ(a.missed_in_data, 0u) << "length " << len;
    // Exhaustively: nothing up to 12 bits escapes anywhere, in either order.
    if (len <= 12) {
      EXPECT_EQ(a.missed, 0u) << "length " << len;
      EXPECT_EQ(b.missed, 0u) << "line burst of " << len << " bits";
    }
    crc_all.total += a.total;
    crc_all.missed += a.missed;
    line_all.total += b.total;
    line_all.missed += b.missed;
    line_all.missed_in_data += b.missed_in_data;
  }
  EXPECT_GT(crc_all.total, 16000000u);
  // The CRC goes LSB first (little-endian like everything else): a burst of 13..16 bits that
  // reaches into it can escape, a handful among millions. The alternative, MSB first, makes the
  // frame a codeword, but then a decoded zero appended after it (one inserted 0x01 before the
  // delimiter) yields another valid frame every time: a far worse trade.
  EXPECT_LE(crc_all.missed, 16u);
  EXPECT_LE(line_all.missed, 16u);
  RecordProperty("crc_order_bursts_undetected", static_cast<int>(crc_all.missed));
  RecordProperty("line_bursts_undetected", static_cast<int>(line_all.missed));
  RecordProperty("line_bursts_undetected_in_data", static_cast<int>(line_all.missed_in_data));
  RecordProperty("bursts_per_order", static_cast<int>(crc_all.total));
}
