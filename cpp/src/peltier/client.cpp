#include "fracpp/peltier/client.hpp"

#include "fracpp/peltier/device_core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace fracpp {
namespace peltier {

namespace {

const double kEdgesMs[] = {0.0, 0.1, 0.2, 0.5, 1.0, 1.5, 2.0, 3.0, 5.0, 10.0, 20.0, 50.0,
                           100.0, 200.0, 500.0, 1000.0};
constexpr std::size_t kBins = sizeof(kEdgesMs) / sizeof(kEdgesMs[0]);  // last bin open-ended

std::string hex(unsigned v) {
  static const char* digits = "0123456789abcdef";
  std::string s = "0x";
  s += digits[(v >> 4) & 0xF];
  s += digits[v & 0xF];
  return s;
}

void require_output(int u, const char* name) {
  if (u < -kOutputMax || u > kOutputMax) {
    throw std::invalid_argument(std::string(name) + " must be in -255..255, got " + std::to_string(u));
  }
}

void require_lease(int lease_ms) {
  if (lease_ms < 1 || lease_ms > 65535) {
    throw std::invalid_argument("lease_ms must be in 1..65535, got " + std::to_string(lease_ms));
  }
}

uint16_t get_u16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }

}  // namespace

void ClientOptions::validate() const {
  if (baud <= 0) throw std::invalid_argument("baud must be > 0, got " + std::to_string(baud));
  if (!(timeout > 0.0) || !std::isfinite(timeout)) throw std::invalid_argument("timeout must be > 0 (s)");
  if (retries < 0 || retries > 100) {
    throw std::invalid_argument("retries must be in 0..100, got " + std::to_string(retries));
  }
  if (!(boot_wait > 0.0) || !std::isfinite(boot_wait)) throw std::invalid_argument("boot_wait must be > 0 (s)");
  if (stream_queue == 0) throw std::invalid_argument("stream_queue must be > 0");
  if (latency_window == 0) throw std::invalid_argument("latency_window must be > 0");
}

double raw_to_celsius(uint16_t raw) { return raw * kRawKelvin - 273.15; }

uint16_t celsius_to_raw(double celsius) {
  if (!std::isfinite(celsius)) throw std::invalid_argument("temperature must be finite");
  const double r = std::round((celsius + 273.15) / kRawKelvin);
  if (r < 0.0 || r > 65535.0) throw std::domain_error("temperature out of the sensor's raw range");
  return static_cast<uint16_t>(r);
}

const char* status_name(Status status) {
  switch (status) {
    case Status::ok: return "ok";
    case Status::bad_length: return "bad_length";
    case Status::bad_value: return "bad_value";
    case Status::not_armed: return "not_armed";
    case Status::faulted: return "faulted";
    case Status::unknown_type: return "unknown_type";
    case Status::bad_version: return "bad_version";
  }
  return "unknown";
}

std::string fault_names(uint16_t bits) {
  static const struct {
    uint16_t bit;
    const char* name;
  } names[] = {{fault_over_temperature, "over_temperature"},
               {fault_under_temperature, "under_temperature"},
               {fault_sensor_error, "sensor_error"},
               {fault_sensor_stale, "sensor_stale"},
               {fault_sensor_stuck, "sensor_stuck"}};
  std::string s;
  uint16_t rest = bits;
  for (const auto& n : names) {
    if (bits & n.bit) {
      if (!s.empty()) s += "|";
      s += n.name;
      rest = static_cast<uint16_t>(rest & ~n.bit);
    }
  }
  if (rest) {
    if (!s.empty()) s += "|";
    s += "bits " + std::to_string(rest);
  }
  return s.empty() ? "none" : s;
}

const char* reset_cause_name(ResetCause cause) {
  switch (cause) {
    case ResetCause::power_on: return "power_on";
    case ResetCause::external: return "external";
    case ResetCause::brown_out: return "brown_out";
    case ResetCause::watchdog: return "watchdog";
    case ResetCause::unknown: return "unknown";
  }
  return "unknown";
}

Client::Client(const std::string& port, ClientOptions options)
    : port_((options.validate(), port), SerialOptions{options.baud, options.exclusive, 1.0}),
      options_(options),
      latencies_(options.latency_window, 0.0) {
  stats_.histogram_edges_ms.assign(kEdgesMs, kEdgesMs + kBins);
  stats_.histogram_edges_ms.push_back(std::numeric_limits<double>::infinity());
  stats_.histogram_counts.assign(kBins, 0);
  handshake();
}

void Client::handshake() {
  // An Arduino resets when the port opens (DTR) and runs its bootloader for a while: drop
  // whatever is buffered, then poll HELLO until it answers, restarting at once on a BOOT frame.
  port_.flush_input();
  decoder_.reset();
  rx_pos_ = rx_len_ = 0;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(options_.boot_wait));
  while (Clock::now() < deadline) {
    const uint8_t seq = next_seq_++;
    send(MsgType::hello, seq, nullptr, 0);
    const auto attempt_end = std::min(
        deadline, Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(options_.timeout)));
    Frame f;
    while (read_frame(attempt_end, &f, nullptr)) {
      if (handle_unsolicited(f)) {
        if (f.type == static_cast<uint8_t>(MsgType::boot)) break;  // fresh boot: ask again now
        continue;
      }
      if (f.type == (static_cast<uint8_t>(MsgType::hello) | kReplyBit) && f.seq == seq) {
        check_status(f, MsgType::hello);
        if (!unpack_hello(f.payload + 1, f.length - 1u, &hello_)) {
          throw PeltierError("port " + port() + ": malformed HELLO reply (" + std::to_string(f.length) + " bytes)");
        }
        if (hello_.protocol_version != kProtocolVersion) {
          ++stats_.version_errors;
          throw VersionError("port " + port() + ": device speaks protocol version " +
                             std::to_string(hello_.protocol_version) + ", this host " +
                             std::to_string(kProtocolVersion));
        }
        config_ = hello_.config;
        fault_pending_ = false;  // faults before we connected are reported by the samples
        return;
      }
      ++stats_.duplicates;
    }
  }
  ++stats_.timeouts;
  throw TimeoutError("port " + port() + ": no HELLO answer within boot_wait = " +
                     std::to_string(options_.boot_wait) + " s (is a fracpp Peltier board or emulator there?)");
}

void Client::send(MsgType type, uint8_t seq, const uint8_t* payload, std::size_t n) {
  Frame f{};
  f.version = kProtocolVersion;
  f.type = static_cast<uint8_t>(type);
  f.seq = seq;
  f.length = static_cast<uint8_t>(n);
  if (n > kMaxPayload) throw std::invalid_argument("payload too long");
  for (std::size_t i = 0; i < n; ++i) f.payload[i] = payload[i];
  uint8_t out[kMaxEncoded];
  const std::size_t m = encode_frame(f, out, sizeof out);
  if (m == 0) throw PeltierError("port " + port() + ": frame does not encode");
  port_.write_all(out, m);
  ++stats_.frames_sent;
}

bool Client::read_frame(Clock::time_point deadline, Frame* frame, bool* corrupted) {
  for (;;) {
    while (rx_pos_ < rx_len_) {
      const uint32_t errors_before = decoder_.errors();
      const bool done = decoder_.push(rx_[rx_pos_++]);
      if (decoder_.errors() != errors_before) {
        if (decoder_.last_error() == DecodeError::crc) {
          ++stats_.crc_errors;
        } else {
          ++stats_.decode_errors;
        }
        if (corrupted) {
          *corrupted = true;
          return false;
        }
      }
      if (done) {
        *frame = decoder_.frame();
        ++stats_.frames_received;
        return true;
      }
    }
    const auto now = Clock::now();
    if (now >= deadline) return false;
    const double left = std::chrono::duration<double>(deadline - now).count();
    rx_len_ = port_.read(rx_, sizeof rx_, left);
    rx_pos_ = 0;
    if (rx_len_ == 0 && Clock::now() >= deadline) return false;
  }
}

bool Client::handle_unsolicited(const Frame& f) {
  const bool unsolicited = f.type == static_cast<uint8_t>(MsgType::boot) ||
                           f.type == static_cast<uint8_t>(MsgType::fault) ||
                           f.type == static_cast<uint8_t>(MsgType::stream_sample);
  if (unsolicited) {
    // One device counter for all unsolicited frames (docs/protocol.md): a gap is a lost frame.
    // A BOOT starts a new count (the core restarted).
    if (unsolicited_known_ && f.type != static_cast<uint8_t>(MsgType::boot)) {
      stats_.unsolicited_lost += static_cast<uint8_t>(f.seq - unsolicited_seq_ - 1u);
    }
    unsolicited_known_ = true;
    unsolicited_seq_ = f.seq;
  }
  if (f.type == static_cast<uint8_t>(MsgType::boot)) {
    ++stats_.boots;
    BootInfo info{};
    if (unpack_boot(f.payload, f.length, &info)) hello_.reset_cause = info.reset_cause;
    config_ = default_config();  // a reset restores the defaults
    fault_pending_ = false;
    return true;
  }
  if (f.type == static_cast<uint8_t>(MsgType::fault)) {
    ++stats_.fault_frames;
    FaultInfo info{};
    if (unpack_fault(f.payload, f.length, &info)) {
      faults_.push_back(info);
      last_fault_bits_ = info.fault_bits;
      fault_pending_ = true;
    } else {
      ++stats_.decode_errors;
    }
    return true;
  }
  if (f.type == static_cast<uint8_t>(MsgType::stream_sample)) {
    SampleFrame s{};
    if (unpack_sample(f.payload, f.length, &s.sample)) {
      s.seq = f.seq;
      if (stream_.size() >= options_.stream_queue) {
        stream_.pop_front();
        ++stats_.stream_overflows;
      }
      stream_.push_back(s);
      ++stats_.stream_samples;
    } else {
      ++stats_.decode_errors;
    }
    return true;
  }
  return false;
}

void Client::check_status(const Frame& reply, MsgType type) {
  if (reply.version != kProtocolVersion) {
    ++stats_.version_errors;
    throw VersionError("port " + port() + ": reply in protocol version " + std::to_string(reply.version) +
                       ", this host speaks " + std::to_string(kProtocolVersion));
  }
  if (reply.length < 1) throw PeltierError("port " + port() + ": reply without a status byte");
  const Status status = static_cast<Status>(reply.payload[0]);
  if (status == Status::ok) return;
  const std::string what = "port " + port() + ": command " + hex(static_cast<unsigned>(type)) +
                           " answered " + status_name(status);
  if (status == Status::bad_version) {
    ++stats_.version_errors;
    throw VersionError(what + " (the device refused protocol version " + std::to_string(kProtocolVersion) + ")");
  }
  if (status == Status::faulted) {
    uint16_t bits = last_fault_bits_;
    if (reply.length >= 3) bits = get_u16(reply.payload + 1);
    fault_pending_ = false;
    throw FaultError(what + ": " + fault_names(bits), bits);
  }
  throw StatusError(what, status);
}

void Client::raise_pending_fault() {
  if (!fault_pending_) return;
  fault_pending_ = false;
  throw FaultError("port " + port() + ": device fault " + fault_names(last_fault_bits_), last_fault_bits_);
}

void Client::record_latency(double ms) {
  latencies_[latency_next_ % latencies_.size()] = ms;
  ++latency_next_;
  ++stats_.latency_count;
  std::size_t bin = 0;
  while (bin + 1 < kBins && ms >= kEdgesMs[bin + 1]) ++bin;
  ++stats_.histogram_counts[bin];
}

Frame Client::request(MsgType type, const uint8_t* payload, std::size_t n, bool raise_pending) {
  if (!port_.is_open()) throw PeltierError("client is closed");
  if (raise_pending) raise_pending_fault();
  const uint8_t seq = next_seq_++;
  const uint8_t want = static_cast<uint8_t>(static_cast<uint8_t>(type) | kReplyBit);
  const auto per_attempt =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.timeout));
  bool corrupted = false;
  for (int attempt = 0; attempt <= options_.retries; ++attempt) {
    if (attempt > 0) ++stats_.retries;
    const auto sent = Clock::now();
    send(type, seq, payload, n);
    const auto deadline = sent + per_attempt;
    Frame f;
    bool damaged = false;
    // A frame that arrives damaged is most likely our reply: resend at once rather than wait
    // out the attempt (the device answers a repeated seq idempotently).
    while (read_frame(deadline, &f, &damaged)) {
      if (handle_unsolicited(f)) continue;
      if (f.type == want && f.seq == seq) {
        record_latency(std::chrono::duration<double, std::milli>(Clock::now() - sent).count());
        check_status(f, type);
        if (raise_pending) raise_pending_fault();
        return f;
      }
      ++stats_.duplicates;  // a late answer to an earlier attempt or request
    }
    if (damaged) {
      corrupted = true;
    } else {
      ++stats_.timeouts;
    }
  }
  const std::string what = "port " + port() + ": no valid answer to command " +
                           hex(static_cast<unsigned>(type)) + " (seq " + std::to_string(seq) + ") after " +
                           std::to_string(options_.retries + 1) + " attempts of " +
                           std::to_string(options_.timeout * 1e3) + " ms";
  if (corrupted) throw CrcError(what + " (corrupted frames received)");
  throw TimeoutError(what);
}

HelloInfo Client::hello() {
  const Frame f = request(MsgType::hello, nullptr, 0, false);
  HelloInfo h{};
  if (!unpack_hello(f.payload + 1, f.length - 1u, &h)) throw PeltierError("port " + port() + ": malformed HELLO reply");
  if (h.protocol_version != kProtocolVersion) {
    ++stats_.version_errors;
    throw VersionError("port " + port() + ": device speaks protocol version " + std::to_string(h.protocol_version) +
                       ", this host " + std::to_string(kProtocolVersion));
  }
  hello_ = h;
  config_ = h.config;
  return h;
}

void Client::arm() { request(MsgType::arm, nullptr, 0, true); }
void Client::disarm() { request(MsgType::disarm, nullptr, 0, false); }
void Client::clear_fault() {
  request(MsgType::clear_fault, nullptr, 0, false);
  fault_pending_ = false;
  last_fault_bits_ = 0;
}

namespace {
// The SetOut payload of SET_OUT and SET_AND_READ, validated.
std::size_t outputs_payload(int u1, int u2, int lease_ms, uint8_t* buf, std::size_t capacity) {
  require_output(u1, "u1");
  require_output(u2, "u2");
  require_lease(lease_ms);
  const SetOut v{static_cast<int16_t>(u1), static_cast<int16_t>(u2), static_cast<uint16_t>(lease_ms)};
  return pack_set_out(v, buf, capacity);
}
}  // namespace

void Client::set_out(int u1, int u2, int lease_ms) {
  uint8_t buf[kMaxPayload];
  const std::size_t n = outputs_payload(u1, u2, lease_ms, buf, sizeof buf);
  request(MsgType::set_out, buf, n, true);
}

SampleFrame Client::parse_sample(const Frame& f, MsgType type) {
  SampleFrame s{};
  if (!unpack_sample(f.payload + 1, f.length - 1u, &s.sample)) {
    throw PeltierError("port " + port() + ": malformed sample in the reply to " + hex(static_cast<unsigned>(type)));
  }
  s.seq = f.seq;
  if (s.sample.fault_bits) last_fault_bits_ = s.sample.fault_bits;
  return s;
}

SampleFrame Client::set_and_read(int u1, int u2, int lease_ms) {
  uint8_t buf[kMaxPayload];
  const std::size_t n = outputs_payload(u1, u2, lease_ms, buf, sizeof buf);
  return parse_sample(request(MsgType::set_and_read, buf, n, true), MsgType::set_and_read);
}

SampleFrame Client::sample() { return parse_sample(request(MsgType::sample, nullptr, 0, true), MsgType::sample); }

void Client::stream(int period_ms) {
  if (period_ms < 0 || period_ms > 65535) {
    throw std::invalid_argument("period_ms must be in 0..65535, got " + std::to_string(period_ms));
  }
  const uint8_t buf[2] = {static_cast<uint8_t>(period_ms & 0xFF), static_cast<uint8_t>(period_ms >> 8)};
  request(MsgType::stream, buf, 2, period_ms != 0);
  if (period_ms == 0) stream_.clear();
}

bool Client::next_stream_sample(double timeout, SampleFrame* out) {
  if (!port_.is_open()) throw PeltierError("client is closed");
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout > 0.0 ? timeout : 0.0));
  for (;;) {
    raise_pending_fault();
    if (!stream_.empty()) {
      *out = stream_.front();
      stream_.pop_front();
      return true;
    }
    Frame f;
    if (!read_frame(deadline, &f, nullptr)) return false;
    if (!handle_unsolicited(f)) ++stats_.duplicates;
  }
}

Config Client::set_config(const Config& config) {
  uint8_t buf[kMaxPayload];
  const std::size_t n = pack_config(config, buf, sizeof buf);
  const Frame f = request(MsgType::set_config, buf, n, false);
  Config applied{};
  if (!unpack_config(f.payload + 1, f.length - 1u, &applied)) {
    throw PeltierError("port " + port() + ": malformed SET_CONFIG reply");
  }
  config_ = applied;
  return applied;
}

Diagnostics Client::diagnostics() {
  const Frame f = request(MsgType::diagnostics, nullptr, 0, false);
  Diagnostics d{};
  if (!unpack_diagnostics(f.payload + 1, f.length - 1u, &d)) {
    throw PeltierError("port " + port() + ": malformed DIAGNOSTICS reply (" + std::to_string(f.length) + " bytes)");
  }
  return d;
}

ClientStats Client::stats() const {
  ClientStats s = stats_;
  const std::size_t n = std::min<std::size_t>(latency_next_, latencies_.size());
  if (n > 0) {
    std::vector<double> v(latencies_.begin(), latencies_.begin() + static_cast<std::ptrdiff_t>(n));
    auto quantile = [&v](double q) {
      // Nearest rank: the smallest value with at least q of the samples at or below it.
      const double rank = std::ceil(q * static_cast<double>(v.size()));
      const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(std::max(rank, 1.0)) - 1);
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
      return v[k];
    };
    s.latency_median_ms = quantile(0.5);
    s.latency_p99_ms = quantile(0.99);
  }
  return s;
}

}  // namespace peltier
}  // namespace fracpp
