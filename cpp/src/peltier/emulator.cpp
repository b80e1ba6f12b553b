#include "fracpp/peltier/emulator.hpp"

#include <chrono>
#include <cmath>
#include <deque>
#include <optional>
#include <random>
#include <stdexcept>

#include "fracpp/common/validate.hpp"
#include "fracpp/peltier/device_core.hpp"
#include "fracpp/peltier/pty.hpp"

namespace fracpp {
namespace peltier {

namespace {
constexpr uint32_t kBoardId = 0x454D5531;  // "EMU1"
constexpr uint8_t kSensorAddress[kSensors] = {0x5A, 0x5B, 0x5C, 0x5D};
}  // namespace

void FaultPlan::validate() const {
  require_in_range(byte_drop, 0.0, 1.0, "byte_drop", true, false);
  require_in_range(byte_corrupt, 0.0, 1.0, "byte_corrupt", true, false);
  require_in_range(reply_delay_ms, 0.0, 60000.0, "reply_delay_ms", true, true);
  require_in_range(reply_delay_prob, 0.0, 1.0, "reply_delay_prob", true, true);
  require_finite(reset_at_s, "reset_at_s");
  if (stuck_sensor < -1 || stuck_sensor >= kSensors) {
    throw std::invalid_argument("stuck_sensor must be in 0..3 (or -1: none), got " + std::to_string(stuck_sensor));
  }
  require_finite(stuck_at_s, "stuck_at_s");
  if (dead_sensor < -1 || dead_sensor >= kSensors) {
    throw std::invalid_argument("dead_sensor must be in 0..3 (or -1: none), got " + std::to_string(dead_sensor));
  }
  require_finite(over_temperature_at_s, "over_temperature_at_s");
  require_positive(over_temperature_for_s, "over_temperature_for_s");
}

void EmulatorOptions::validate() const {
  require_in_range(speed, 0.01, 1000.0, "speed", true, true);
  require_in_range(ambient_c, -40.0, 80.0, "ambient_c", true, true);
  faults.validate();
  if (lockstep && faults.reply_delay_ms > 0.0) {
    throw std::invalid_argument("faults.reply_delay_ms needs the real-time clock: in lockstep the device "
                                "time stands still while the host waits for a reply");
  }
  plant.validate();
  sensors.validate();
}

struct Emulator::Impl {
  // The board as the core sees it.
  struct Board final : Hardware {
    Impl* impl = nullptr;
    uint32_t millis() override { return static_cast<uint32_t>(impl->virtual_ms - impl->boot_ms); }
    void write_outputs(int16_t u1, int16_t u2) override {
      impl->outputs[0] = u1;
      impl->outputs[1] = u2;
    }
    bool read_sensor(uint8_t index, uint16_t* object_raw, uint16_t* ambient_raw) override {
      return impl->read_sensor(index, object_raw, ambient_raw);
    }
    void write_bytes(const uint8_t* data, size_t n) override { impl->queue_out(data, n); }
    uint32_t board_id() override { return kBoardId; }
    uint8_t sensor_address(uint8_t index) override { return kSensorAddress[index % kSensors]; }
    ResetCause reset_cause() override { return impl->cause; }
  };

  Impl(const EmulatorOptions& o, PlantParams plant_params, SensorParams sensor_params)
      : options(o),
        plant(plant_params),
        sensors(sensor_params, plant_params.dt, o.seed),
        line_rng(o.seed ^ 0x9E3779B97F4A7C15ull),
        plant_period_ms(static_cast<uint64_t>(std::llround(plant_params.dt * 1e3))) {
    board.impl = this;
    if (plant_period_ms == 0) plant_period_ms = 1;
  }

  bool read_sensor(uint8_t index, uint16_t* object_raw, uint16_t* ambient_raw) {
    if (index >= kSensors) return false;
    const double t = static_cast<double>(virtual_ms) * 1e-3;
    const FaultPlan& f = options.faults;
    if (f.dead_sensor == index) return false;
    if (f.stuck_sensor == index && t >= f.stuck_at_s) {
      if (!stuck_valid) {
        if (!sensors.read(index, &stuck_object, &stuck_ambient)) return false;
        stuck_valid = true;
      }
      *object_raw = stuck_object;
      *ambient_raw = stuck_ambient;
      return true;
    }
    if (!sensors.read(index, object_raw, ambient_raw)) return false;
    if (index == 0 && f.over_temperature_at_s >= 0.0 && t >= f.over_temperature_at_s &&
        t < f.over_temperature_at_s + f.over_temperature_for_s && core) {
      const uint32_t hot = static_cast<uint32_t>(core->config().t_max_raw) + 500u;  // +10 K
      *object_raw = static_cast<uint16_t>(hot > 65535u ? 65535u : hot);
    }
    return true;
  }

  void queue_out(const uint8_t* data, size_t n) {
    uint64_t due = virtual_ms;
    const FaultPlan& f = options.faults;
    if (f.reply_delay_ms > 0.0 && (f.reply_delay_prob >= 1.0 || uniform(line_rng) < f.reply_delay_prob)) {
      due += static_cast<uint64_t>(std::llround(f.reply_delay_ms));
    }
    for (size_t i = 0; i < n; ++i) out.push_back({due, data[i]});
  }

  // Line faults on one byte; false when it is lost.
  bool line(uint8_t* byte) {
    const FaultPlan& f = options.faults;
    if (f.byte_drop > 0.0 && uniform(line_rng) < f.byte_drop) {
      ++status.bytes_dropped;
      return false;
    }
    if (f.byte_corrupt > 0.0 && uniform(line_rng) < f.byte_corrupt) {
      const uint8_t flip = static_cast<uint8_t>(1u + (line_rng() % 255u));
      *byte = static_cast<uint8_t>(*byte ^ flip);
      ++status.bytes_corrupted;
    }
    return true;
  }

  void boot(ResetCause why) {
    cause = why;
    boot_ms = virtual_ms;
    out.clear();
    outputs[0] = outputs[1] = 0;
    core.reset();
    core.emplace(board);
    core->begin();
  }

  // One millisecond of device time.
  void tick() {
    ++virtual_ms;
    const FaultPlan& f = options.faults;
    if (f.reset_at_s >= 0.0 && !reset_done && static_cast<double>(virtual_ms) * 1e-3 >= f.reset_at_s) {
      reset_done = true;
      ++status.resets;
      boot(ResetCause::watchdog);
    }
    if (virtual_ms % plant_period_ms == 0) {
      plant.step(outputs[0], outputs[1]);
      sensors.update(plant.spots_c(), options.ambient_c);
    }
    core->poll();
  }

  void flush(PseudoTerminal& pty) {
    uint8_t buf[512];
    std::size_t n = 0;
    while (!out.empty() && out.front().first <= virtual_ms && n < sizeof buf) {
      uint8_t b = out.front().second;
      out.pop_front();
      if (line(&b)) buf[n++] = b;
    }
    if (n > 0) status.bytes_out += pty.write(buf, n);
  }

  EmulatorOptions options;
  Board board;
  Plant plant;
  SensorBank sensors;
  std::optional<DeviceCore> core;
  std::mt19937_64 line_rng;
  std::uniform_real_distribution<double> uniform{0.0, 1.0};
  uint64_t plant_period_ms;
  uint64_t virtual_ms = 0, boot_ms = 0;
  ResetCause cause = ResetCause::power_on;
  bool reset_done = false;
  int16_t outputs[2] = {0, 0};
  bool stuck_valid = false;
  uint16_t stuck_object = 0, stuck_ambient = 0;
  std::deque<std::pair<uint64_t, uint8_t>> out;
  std::unique_ptr<PseudoTerminal> pty;
  EmulatorStatus status;
};

Emulator::Emulator(const EmulatorOptions& options) : options_(options) {
  options_.validate();
  PlantParams plant = options_.plant;
  plant.ambient_c = options_.ambient_c;
  SensorParams sensors = options_.sensors;
  if (!options_.noise) {
    sensors.noise_c = 0.0;
    sensors.read_error_prob = 0.0;
  }
  impl_ = std::make_unique<Impl>(options_, plant, sensors);
}

Emulator::~Emulator() { stop(); }

std::string Emulator::start() {
  if (running_.load() || impl_->pty) throw std::logic_error("the emulator is already started");
  impl_->pty = std::make_unique<PseudoTerminal>();
  path_ = impl_->pty->slave_path();
  // Settle the sensors on the plate before the core's first read.
  impl_->sensors.update(impl_->plant.spots_c(), options_.ambient_c);
  impl_->boot(ResetCause::power_on);
  stop_.store(false);
  target_ms_.store(0);
  reached_ms_.store(0);
  requested_s_ = 0.0;
  running_.store(true);
  thread_ = std::thread([this] { run(); });
  return path_;
}

void Emulator::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  running_.store(false);
  advanced_.notify_all();
  if (impl_ && impl_->pty) impl_->pty->close();
}

EmulatorStatus Emulator::status() const {
  std::lock_guard<std::mutex> lock(status_mutex_);
  return status_;
}

void Emulator::advance(double seconds) {
  if (!options_.lockstep) throw std::logic_error("advance() needs an emulator started with lockstep = true");
  require_finite(seconds, "seconds");
  if (seconds < 0.0) throw std::invalid_argument("seconds must be >= 0, got " + std::to_string(seconds));
  std::unique_lock<std::mutex> lock(advance_mutex_);
  if (!running_.load()) throw std::logic_error("advance(): the emulator is not running");
  requested_s_ += seconds;
  const auto target = static_cast<uint64_t>(std::llround(requested_s_ * 1e3));
  target_ms_.store(target);
  // The thread polls at least every millisecond of wall time; 60 s is a hung device thread.
  const bool done = advanced_.wait_for(lock, std::chrono::seconds(60), [&] {
    return reached_ms_.load() >= target || !running_.load() || stop_.load();
  });
  if (!done) throw std::runtime_error("advance(): the emulator thread did not reach the target in 60 s");
  if (reached_ms_.load() < target) throw std::logic_error("advance(): the emulator was stopped");
}

double Emulator::virtual_time() const { return static_cast<double>(reached_ms_.load()) * 1e-3; }

void Emulator::run() {
  using Clock = std::chrono::steady_clock;
  Impl& im = *impl_;
  PseudoTerminal& pty = *im.pty;
  const auto wall0 = Clock::now();
  const double ms_per_wall_s = options_.speed * 1e3;
  uint8_t buf[512];
  // Host bytes: through the line faults into the core (replies are queued at once).
  const auto drain_host = [&](PseudoTerminal& line) {
    for (;;) {
      const std::size_t n = line.read(buf, sizeof buf);
      if (n == 0) break;
      im.status.bytes_in += n;
      for (std::size_t i = 0; i < n; ++i) {
        uint8_t b = buf[i];
        if (im.line(&b)) im.core->on_byte(b);
      }
      im.core->poll();
    }
    im.flush(line);
  };
  while (!stop_.load(std::memory_order_relaxed)) {
    // Catch the device clock up with the wall clock, one device millisecond at a time, so that
    // leases, sensor reads and stream periods see every millisecond even at high speed.
    // In lockstep the target is the host's (advance()); the bytes the host sent before its
    // advance() call are handled first, at the device time they were sent at.
    const bool lockstep = options_.lockstep;
    uint64_t target = lockstep ? target_ms_.load() : 0;
    if (lockstep) drain_host(pty);
    else target = static_cast<uint64_t>(std::chrono::duration<double>(Clock::now() - wall0).count() * ms_per_wall_s);
    while (im.virtual_ms < target) {
      im.tick();
      im.flush(pty);
    }
    drain_host(pty);
    {
      std::lock_guard<std::mutex> lock(status_mutex_);
      EmulatorStatus& s = status_;
      s = im.status;
      s.device_time_ms = static_cast<uint32_t>(im.virtual_ms - im.boot_ms);
      s.virtual_time_ms = im.virtual_ms;
      s.applied = {{im.core->applied(0), im.core->applied(1)}};
      s.armed = im.core->armed();
      s.fault_bits = im.core->fault_bits();
      s.frames_received = im.core->frames_received();
      s.decode_errors = im.core->decode_errors();
      const Eigen::Vector2d z = im.plant.zones_c();
      s.zones_c = {{z(0), z(1)}};
    }
    reached_ms_.store(im.virtual_ms);
    if (lockstep) {
      { std::lock_guard<std::mutex> guard(advance_mutex_); }  // no lost wake-up in advance()
      advanced_.notify_all();
      pty.wait_readable(2e-4);  // host bytes, or a new target within 0.2 ms
      continue;
    }
    // Sleep until host bytes arrive or the next device millisecond is due (at most 1 ms wall).
    const double next_ms_wall = (static_cast<double>(im.virtual_ms + 1) / ms_per_wall_s) -
                                std::chrono::duration<double>(Clock::now() - wall0).count();
    double wait = std::min(1e-3, std::max(0.0, next_ms_wall));
    if (wait < 2e-4) wait = 2e-4;  // at high speed: batch the ticks rather than spin
    pty.wait_readable(wait);
  }
}

}  // namespace peltier
}  // namespace fracpp
