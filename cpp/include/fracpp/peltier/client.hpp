#pragma once
/// \file
/// The host side of the Peltier protocol (docs/protocol.md): requests with sequence numbers, a
/// timeout per attempt, bounded retries that resend the same seq (the device answers a
/// repeated seq idempotently), late and duplicate replies dropped by seq, typed errors, the
/// unsolicited BOOT / FAULT / stream frames kept while waiting, link statistics, and the
/// Arduino's reset on open (drain, then wait for BOOT or poll HELLO until boot_wait).
#include <chrono>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "fracpp/peltier/protocol.hpp"
#include "fracpp/peltier/serial.hpp"

namespace fracpp {
namespace peltier {

/// Every attempt's reply was corrupted (CRC or framing) and none arrived intact.
class CrcError : public PeltierError {
 public:
  using PeltierError::PeltierError;
};
/// The device speaks another protocol version (or refused ours).
class VersionError : public PeltierError {
 public:
  using PeltierError::PeltierError;
};
/// The device answered with a status other than ok (and other than faulted).
class StatusError : public PeltierError {
 public:
  StatusError(const std::string& what, Status status) : PeltierError(what), status_(status) {}
  Status status() const { return status_; }

 private:
  Status status_;
};
/// A latched device fault: a reply with status faulted, or an unsolicited FAULT frame.
class FaultError : public PeltierError {
 public:
  FaultError(const std::string& what, uint16_t fault_bits) : PeltierError(what), fault_bits_(fault_bits) {}
  uint16_t fault_bits() const { return fault_bits_; }

 private:
  uint16_t fault_bits_;
};

struct ClientOptions {
  int baud = 250000;
  double timeout = 0.05;    // s per attempt
  int retries = 3;          // extra attempts after the first
  double boot_wait = 2.5;   // s: handshake deadline after open
  bool exclusive = true;
  std::size_t stream_queue = 4096;   // stream samples kept (oldest dropped beyond)
  std::size_t latency_window = 8192; // round trips kept for the median / p99
  void validate() const;
};

/// A sample and the seq of the frame that carried it.
struct SampleFrame {
  Sample sample;
  uint8_t seq;
};

struct ClientStats {
  uint64_t frames_sent = 0, frames_received = 0, crc_errors = 0, decode_errors = 0;
  uint64_t retries = 0, timeouts = 0, duplicates = 0, boots = 0, fault_frames = 0;
  uint64_t stream_samples = 0, stream_overflows = 0, version_errors = 0;
  uint64_t unsolicited_lost = 0;  // gaps in the device's BOOT/FAULT/STREAM_SAMPLE counter
  double latency_median_ms = 0.0, latency_p99_ms = 0.0;  // NaN-free: 0 before any round trip
  uint64_t latency_count = 0;
  std::vector<double> histogram_edges_ms;     // counts[i] in [edges[i], edges[i+1]); last edge inf
  std::vector<uint64_t> histogram_counts;
};

/// Blocking protocol client over a SerialPort. Not thread-safe (one caller at a time).
class Client {
 public:
  /// Opens the port and performs the handshake (HELLO). Throws std::invalid_argument on bad
  /// options, SerialError / PortBusyError, TimeoutError (no device within boot_wait),
  /// VersionError.
  explicit Client(const std::string& port, ClientOptions options = {});

  HelloInfo hello();
  void arm();
  void disarm();
  void clear_fault();
  /// u1, u2 in -255..255, lease_ms in 1..65535 (std::invalid_argument otherwise).
  void set_out(int u1, int u2, int lease_ms);
  SampleFrame set_and_read(int u1, int u2, int lease_ms);
  SampleFrame sample();
  /// Device-paced samples every period_ms (0 stops).
  void stream(int period_ms);
  /// The next stream sample, waiting up to `timeout` s; false when none arrived.
  bool next_stream_sample(double timeout, SampleFrame* out);
  /// Sends a whole configuration; returns it as applied by the device.
  Config set_config(const Config& config);
  /// DIAGNOSTICS: the device's decode-error counters, repeats and receive overruns since boot,
  /// and its compile-time safety envelope.
  Diagnostics diagnostics();

  /// Last HELLO answer / configuration known to be in force.
  const HelloInfo& last_hello() const { return hello_; }
  const Config& config() const { return config_; }
  ClientStats stats() const;
  const std::vector<FaultInfo>& faults() const { return faults_; }
  const std::string& port() const { return port_.path(); }
  bool is_open() const { return port_.is_open(); }
  void close() noexcept { port_.close(); }
  /// Raw bytes to the line (tests: inject garbage).
  void write_raw(const uint8_t* data, std::size_t n) { port_.write_all(data, n); }

 private:
  using Clock = std::chrono::steady_clock;
  Frame request(MsgType type, const uint8_t* payload, std::size_t n, bool raise_pending_fault);
  void handshake();
  void send(MsgType type, uint8_t seq, const uint8_t* payload, std::size_t n);
  // Reads until a frame arrives or the deadline passes; false on timeout. With `corrupted`, also
  // returns false (setting it) as soon as a damaged frame is detected.
  bool read_frame(Clock::time_point deadline, Frame* frame, bool* corrupted);
  // Unsolicited frames: recorded; returns true when `frame` was one.
  bool handle_unsolicited(const Frame& frame);
  void check_status(const Frame& reply, MsgType type);
  void raise_pending_fault();
  SampleFrame parse_sample(const Frame& reply, MsgType type);
  void record_latency(double ms);

  SerialPort port_;
  ClientOptions options_;
  FrameDecoder decoder_;
  uint8_t rx_[256];
  std::size_t rx_pos_ = 0, rx_len_ = 0;
  uint8_t next_seq_ = 1;
  HelloInfo hello_{};
  Config config_{};
  uint16_t last_fault_bits_ = 0;
  bool fault_pending_ = false;
  std::vector<FaultInfo> faults_;
  std::deque<SampleFrame> stream_;
  ClientStats stats_;
  std::vector<double> latencies_;   // ring of options_.latency_window
  bool unsolicited_known_ = false;
  uint8_t unsolicited_seq_ = 0;     // last unsolicited seq seen
  std::size_t latency_next_ = 0;
};

/// Temperature in degC of a raw 0.02 K reading, and back (rounded).
double raw_to_celsius(uint16_t raw);
uint16_t celsius_to_raw(double celsius);
const char* status_name(Status status);
/// "over_temperature|sensor_error" etc.
std::string fault_names(uint16_t fault_bits);
const char* reset_cause_name(ResetCause cause);

}  // namespace peltier
}  // namespace fracpp
