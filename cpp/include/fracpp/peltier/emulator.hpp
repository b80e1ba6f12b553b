#pragma once
/// \file
/// The Peltier board emulator: the firmware's DeviceCore (device_core.hpp) running against an
/// emulated Hardware (the plant and sensors of plant.hpp on a virtual clock) and speaking the
/// protocol over a real pseudo-terminal (pty.hpp). The virtual device clock runs `speed` times
/// faster than the wall clock: a host loop aiming at a period T of device time waits T / speed.
/// Faults can be injected per run (line errors, delayed replies, a reset, a stuck sensor, an
/// over-temperature event). Deterministic for a seed, given the same host traffic.
///
/// In lockstep mode (EmulatorOptions::lockstep) the device clock does not follow the wall clock:
/// it stands still until the host calls advance(). Host bytes are then always handled at the
/// same device time whatever the host's scheduling, so a run is deterministic for a seed and the
/// same host program; the pty, the protocol and the core are the same as in real time.
#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "fracpp/peltier/plant.hpp"

namespace fracpp {
namespace peltier {

/// What goes wrong in a run. Times are device seconds since the emulator started; a negative
/// time means "never".
struct FaultPlan {
  double byte_drop = 0.0;       // probability that a byte on the line (either way) is lost
  double byte_corrupt = 0.0;    // probability that a byte is flipped
  double reply_delay_ms = 0.0;  // device ms added before the device's bytes reach the line
  double reply_delay_prob = 1.0;// fraction of device frames delayed (when reply_delay_ms > 0)
  double reset_at_s = -1.0;     // the device restarts (BOOT frame, safe state, clock from 0)
  int stuck_sensor = -1;        // this sensor's reading freezes ...
  double stuck_at_s = 0.0;      // ... from this time on
  int dead_sensor = -1;         // every read of this sensor fails, from boot (a disconnected sensor)
  double over_temperature_at_s = -1.0;   // sensor 0 reads 10 K above T_max ...
  double over_temperature_for_s = 2.0;   // ... for this long
  void validate() const;
};

struct EmulatorOptions {
  double speed = 1.0;           // device time / wall time, in [0.01, 1000]
  uint64_t seed = 0;
  /// Device time advances only through Emulator::advance() (no reply delays in this mode).
  bool lockstep = false;
  double ambient_c = 22.0;
  bool noise = true;            // sensor noise and read errors; off: exact quantised readings
  FaultPlan faults;
  PlantParams plant = PlantParams::dissertation();   // its ambient_c is replaced by ambient_c
  SensorParams sensors;
  void validate() const;
};

/// Snapshot of the emulated board, for status displays and tests.
struct EmulatorStatus {
  uint32_t device_time_ms = 0;   // millis() of the core (restarts at 0 after a reset)
  uint64_t virtual_time_ms = 0;  // since start, never restarts
  std::array<int16_t, 2> applied{{0, 0}};
  bool armed = false;
  uint16_t fault_bits = 0;
  uint32_t resets = 0;
  uint32_t frames_received = 0, decode_errors = 0;
  uint64_t bytes_in = 0, bytes_out = 0, bytes_dropped = 0, bytes_corrupted = 0;
  std::array<double, 2> zones_c{{0.0, 0.0}};
};

class Emulator {
 public:
  explicit Emulator(const EmulatorOptions& options = {});
  ~Emulator();
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  /// Opens the pseudo-terminal, boots the core and starts the real-time thread; returns the
  /// slave path. Throws std::logic_error when already started, SerialError when no pty.
  std::string start();
  /// Stops the thread and closes the pty (idempotent).
  void stop();
  bool running() const { return running_.load(); }
  const std::string& path() const { return path_; }
  double speed() const { return options_.speed; }
  const EmulatorOptions& options() const { return options_; }
  EmulatorStatus status() const;
  bool lockstep() const { return options_.lockstep; }
  /// Lockstep only: runs `seconds` of device time (rounded to whole milliseconds, the rounding
  /// carried over to the next call) and returns when the device has handled all of it, replies
  /// and stream frames written to the pty. Throws std::logic_error in real-time mode or when not
  /// running, std::invalid_argument for a negative or non-finite `seconds`.
  void advance(double seconds);
  /// Device seconds since start (never restarts; in real time it follows the wall clock).
  double virtual_time() const;

 private:
  struct Impl;
  void run();

  EmulatorOptions options_;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> target_ms_{0};   // lockstep: run the device up to here
  std::atomic<uint64_t> reached_ms_{0};  // device time handled so far
  double requested_s_ = 0.0;             // lockstep: sum of advance() requests
  std::mutex advance_mutex_;
  std::condition_variable advanced_;
  mutable std::mutex status_mutex_;
  EmulatorStatus status_;
};

}  // namespace peltier
}  // namespace fracpp
