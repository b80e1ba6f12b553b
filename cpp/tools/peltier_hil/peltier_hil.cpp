// fracpp-peltier-hil: the Peltier board's firmware ELF (build/firmware/peltier.elf) running on
// simavr's ATmega328P at 16 MHz, with a harness that plays the board's electronics:
//   - USART0 bridged to a real pseudo-terminal (raw mode, `PTY <path>` on stdout), host bytes fed
//     to the chip one per byte time at 250000 baud 8N1 (640 cycles) in simulated time;
//   - four MLX90614 thermometers on the TWI bus (0x5A..0x5D) answering SMBus read word with the
//     plant's temperatures and a correct PEC, with injectable faults (bad PEC, NACK, error flag,
//     bus held low);
//   - the two PWM outputs (OCR1A / OCR2B with their COM bits) and the bridge direction pins read
//     back every simulated millisecond and fed, as signed duty, to the plant of eqs. 5.13/5.14
//     (fracpp::peltier::Plant, the emulator's plant) on the simulated clock;
//   - a reset button and an injected main-loop hang (the watchdog must reset the chip).
// Control channel: one command per line on stdin (see kHelp); end of file stops the harness.
#include <fcntl.h>
#include <getopt.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fracpp/peltier/plant.hpp"
#include "fracpp/peltier/protocol.hpp"
#include "fracpp/peltier/pty.hpp"

extern "C" {
#include <avr_extint.h>
#include <avr_ioport.h>
#include <avr_timer.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
}

namespace pt = fracpp::peltier;

namespace {

constexpr const char* kHelp =
    "usage: fracpp-peltier-hil --elf PATH [--speed S] [--seed N] [--ambient C] [--no-noise]\n"
    "                          [--fault KIND[:SENSOR]]... [--lockstep] [--timing] [--ignore-stdin]\n"
    "Runs the Peltier firmware ELF on simavr's ATmega328P (16 MHz) against the simulated plant,\n"
    "its UART0 on a pseudo-terminal (prints 'PTY <path>' first).\n"
    "  --speed S      simulated time / wall time (default 1: real time; 0: as fast as possible)\n"
    "  --seed N       seed of the sensor noise (default 0)\n"
    "  --ambient C    ambient temperature, degC (default 22)\n"
    "  --no-noise     exact quantised readings and no random read errors\n"
    "  --fault F      inject from the start: bad_pec:K, nack:K, error_flag:K (sensor K in 0..3), bus_low\n"
    "  --lockstep     simulated time advances only by 'run MS' commands and while host bytes are\n"
    "                 on the line (until the chip has been silent for 5 ms): a run is then\n"
    "                 deterministic for a seed and the same host program, whatever the load\n"
    "  --timing       measure the main loop period, the UART RX interrupt latency and the reply\n"
    "                 times in cycles (slower; reported by the 'timing' command and at exit)\n"
    "  --ignore-stdin run until SIGTERM/SIGINT instead of stopping at end of file on stdin\n"
    "stdin commands (one per line; each answered by one line on stdout):\n"
    "  fault KIND[:SENSOR]   inject a fault (kinds as for --fault)\n"
    "  clear                 remove every injected fault\n"
    "  reset                 press the reset button (external reset)\n"
    "  hang                  stall the firmware's main loop (interrupts still run)\n"
    "  status                one line of key=value: time, outputs, resets, sensor reads, zones\n"
    "  timing                one line of key=value cycle counts (needs --timing)\n"
    "  time                  'TIME <ms>': simulated milliseconds since start\n"
    "  run MS                lockstep: run MS more simulated milliseconds, then 'DONE <ms>'\n";

constexpr uint32_t kFrequency = 16000000;
constexpr avr_cycle_count_t kCyclesPerMs = kFrequency / 1000;
constexpr avr_cycle_count_t kByteCycles = 640;  // 10 bits at 250000 baud, 16 MHz
// Lockstep: after host bytes the chip runs until the line has been silent this long, more than
// the longest main loop pass measured (2.4 ms), so that a reply is always out before it stops.
constexpr avr_cycle_count_t kQuietCycles = 5 * kCyclesPerMs;
constexpr uint8_t kSensorBase = 0x5A;           // board.hpp: 0x5A..0x5D
constexpr uint8_t kRamAmbient = 0x06, kRamObject = 0x07;  // MLX90614 datasheet, section 8.3.3

// ATmega328P data-space addresses (datasheet, register summary).
constexpr uint16_t kPortB = 0x25, kDdrB = 0x24, kPortD = 0x2B, kDdrD = 0x2A;
constexpr uint16_t kTccr1a = 0x80, kTccr1b = 0x81, kOcr1al = 0x88;
constexpr uint16_t kTccr2a = 0xB0, kTccr2b = 0xB1, kOcr2b = 0xB4;
constexpr uint16_t kTwbr = 0xB8, kTwsr = 0xB9, kTwdr = 0xBB, kTwcr = 0xBC, kUcsr0a = 0xC0, kUdr0 = 0xC6;
constexpr uint8_t kTwint = 0x80, kTwsta = 0x20, kTwsto = 0x10, kTwen = 0x04, kRxc0 = 0x80;
constexpr int kUsartRxVector = 18;
constexpr uint16_t kOpWdr = 0x95A8, kOpRjmpSelf = 0xCFFF;

// SMBus PEC, CRC-8 with polynomial x^8 + x^2 + x + 1 (SMBus 2.0, section 5.4.3.3). Written here
// rather than taken from firmware/smbus_pec.hpp: the sensor model must not share the firmware's
// code, or a defect in it would pass unseen.
uint8_t crc8_07(const uint8_t* data, size_t n) {
  unsigned crc = 0;
  for (size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int b = 0; b < 8; ++b) crc = (crc & 0x80u) ? ((crc << 1) ^ 0x07u) & 0xFFu : (crc << 1) & 0xFFu;
  }
  return static_cast<uint8_t>(crc);
}

struct Faults {
  std::array<bool, pt::kSensors> bad_pec{}, nack{}, error_flag{};
  bool bus_low = false;
};

// "bad_pec:2" etc.; throws std::invalid_argument naming the accepted forms.
void apply_fault(Faults& f, const std::string& spec) {
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  if (kind == "bus_low" && colon == std::string::npos) {
    f.bus_low = true;
    return;
  }
  int k = -1;
  if (colon != std::string::npos) {
    const std::string s = spec.substr(colon + 1);
    if (s.size() == 1 && s[0] >= '0' && s[0] < '0' + pt::kSensors) k = s[0] - '0';
  }
  if (k < 0 || (kind != "bad_pec" && kind != "nack" && kind != "error_flag")) {
    throw std::invalid_argument("fault must be bad_pec:K, nack:K, error_flag:K (K in 0..3) or bus_low, got '" +
                                spec + "'");
  }
  (kind == "bad_pec" ? f.bad_pec : kind == "nack" ? f.nack : f.error_flag)[static_cast<size_t>(k)] = true;
}

struct Options {
  std::string elf;
  double speed = 1.0;
  uint64_t seed = 0;
  double ambient_c = 22.0;
  bool noise = true;
  bool timing = false;
  bool lockstep = false;
  bool ignore_stdin = false;
  Faults faults;
};

// Running statistics of a cycle count.
struct CycleStats {
  uint64_t n = 0, min = ~0ull, max = 0;
  double sum = 0.0;
  void add(uint64_t v) {
    ++n;
    min = std::min(min, v);
    max = std::max(max, v);
    sum += static_cast<double>(v);
  }
  std::string str(const char* name) const {
    std::ostringstream os;
    os << name << "_n=" << n;
    if (n) os << ' ' << name << "_min=" << min << ' ' << name << "_mean=" << sum / static_cast<double>(n) << ' '
               << name << "_max=" << max;
    return os.str();
  }
};

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

// simavr's errors on stderr. Its warnings are left out: with timers 1 and 2 detached every
// OCR1A/OCR2B write warns "mode 0 UNSUPPORTED".
void log_to_stderr(avr_t*, const int level, const char* format, va_list ap) {
  if (level <= LOG_ERROR) std::vfprintf(stderr, format, ap);
}

class Harness {
 public:
  explicit Harness(const Options& o)
      : opt_(o),
        plant_(plant_params(o)),
        sensors_(sensor_params(o), plant_.params().dt, o.seed),
        plant_period_ms_(std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(plant_.params().dt * 1e3)))) {
    faults_ = o.faults;
    avr_global_logger_set(log_to_stderr);
    elf_firmware_t fw;
    std::memset(&fw, 0, sizeof fw);
    if (elf_read_firmware(o.elf.c_str(), &fw) != 0) throw std::runtime_error("cannot read the ELF " + o.elf);
    std::strcpy(fw.mmcu, "atmega328p");
    fw.frequency = kFrequency;
    avr_ = avr_make_mcu_by_name("atmega328p");
    if (!avr_) throw std::runtime_error("simavr has no atmega328p core");
    avr_init(avr_);
    avr_->log = LOG_ERROR;
    avr_load_firmware(avr_, &fw);
    avr_->frequency = kFrequency;
    uint32_t uart_flags = 0;  // no console echo of the UART, no sleeping in UCSR0A polls
    avr_ioctl(avr_, AVR_IOCTL_UART_SET_FLAGS('0'), &uart_flags);
    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), &Harness::uart_out, this);
    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON), &Harness::uart_xon, this);
    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF), &Harness::uart_xoff, this);
    uart_in_ = avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('C'), 5), &Harness::scl_pin, this);
    install_twi();
    // A sleeping core skips to its next event instead of sleeping the wall time (the pacing
    // to --speed is the harness's).
    avr_->sleep = [](avr_t*, avr_cycle_count_t) {};
    detach_pwm_timers();
    // simavr 1.6 polls INT0/INT1 every cycle while their pin is low in the reset default
    // "low level" sense (PD3 is OC2B, low whenever u2 = 0), which also limits the core to one
    // cycle per step. The firmware uses neither interrupt: no polling, and the core runs up
    // to the next cycle timer (--timing keeps one instruction per step, to watch each one).
    avr_extint_set_strict_lvl_trig(avr_, 0, 0);
    avr_extint_set_strict_lvl_trig(avr_, 1, 0);
    if (!opt_.timing) avr_->run_cycle_limit = kCyclesPerMs;
    if (opt_.timing) {
      core_run_ = avr_->run;
      avr_->run = &Harness::timed_run;
      auto& udr = avr_->io[AVR_DATA_TO_IO(kUdr0)];
      udr_read_ = udr.r.c;
      udr_param_ = udr.r.param;
      udr.r.c = &Harness::udr_read;
      udr.r.param = this;
    }
    sensors_.update(plant_.spots_c(), opt_.ambient_c);
    arm_timers();
  }

  ~Harness() {
    if (avr_) avr_terminate(avr_);
  }

  int run() {
    pty_ = std::make_unique<pt::PseudoTerminal>();
    std::printf("PTY %s\n", pty_->slave_path().c_str());
    std::fflush(stdout);
    using Clock = std::chrono::steady_clock;
    const auto wall0 = Clock::now();
    cycle0_ = avr_->cycle;
    const avr_cycle_count_t cycle0 = cycle0_;
    target_cycle_ = cycle0_;
    bool stdin_open = !opt_.ignore_stdin;
    while (!g_stop) {
      if (opt_.lockstep) {
        pull_host();
        if (stdin_open) stdin_open = control();
        const bool line_busy = !host_.empty() || feeding_ || avr_->cycle - last_io_cycle_ < kQuietCycles;
        if (avr_->cycle >= target_cycle_ && !line_busy) {
          if (run_pending_) {
            run_pending_ = false;
            std::printf("DONE %llu\n", static_cast<unsigned long long>(sim_ms()));
            std::fflush(stdout);
          }
          wait_io(1e-3, stdin_open);
          continue;
        }
      }
      avr_cycle_count_t slice_end = avr_->cycle + kCyclesPerMs;
      if (opt_.lockstep && target_cycle_ > avr_->cycle && target_cycle_ < slice_end) slice_end = target_cycle_;
      while (avr_->cycle < slice_end) {
        const int state = avr_run(avr_);
        if (state == cpu_Done || state == cpu_Crashed) {
          std::fprintf(stderr, "fracpp-peltier-hil: the firmware %s at cycle %llu (pc 0x%04x)\n",
                       state == cpu_Done ? "stopped" : "crashed", static_cast<unsigned long long>(avr_->cycle),
                       static_cast<unsigned>(avr_->pc));
          return 3;
        }
      }
      if (avr_->cycle > next_tick_ + kCyclesPerMs) {
        // The tick is a millisecond late: a reset (ours, or the watchdog's inside simavr)
        // cancelled every cycle timer.
        ++resets_;
        arm_timers();
      }
      flush_tx();
      if (opt_.lockstep) continue;
      pull_host();
      if (stdin_open) stdin_open = control();
      if (opt_.speed > 0.0) {
        const double sim_s = static_cast<double>(avr_->cycle - cycle0) / kFrequency;
        const double ahead = sim_s / opt_.speed - std::chrono::duration<double>(Clock::now() - wall0).count();
        if (ahead > 0.0) wait_io(std::min(ahead, 2e-3), stdin_open);
      }
    }
    return 0;
  }

  uint64_t sim_ms() const { return (avr_->cycle - cycle0_) / kCyclesPerMs; }

  std::string status() const {
    std::ostringstream os;
    const Eigen::Vector2d z = plant_.zones_c();
    os << "STATUS cycle=" << avr_->cycle << " time_ms=" << ms_ << " u1=" << u_[0] << " u2=" << u_[1]
       << " resets=" << resets_ << " external_resets=" << external_resets_ << " hangs=" << hangs_
       << " reads=" << reads_ << " bad_pec_served=" << bad_pec_served_ << " nacks=" << nacks_
       << " error_flag_served=" << error_flag_served_ << " bus_low_events=" << bus_low_events_
       << " recovery_clocks=" << recovery_clocks_ << " bridge_conflicts=" << bridge_conflicts_
       << " bytes_in=" << bytes_in_ << " bytes_out=" << bytes_out_ << " xoff=" << xoffs_ << " zone0_c=" << z(0)
       << " zone1_c=" << z(1);
    return os.str();
  }

  std::string timing() const {
    std::ostringstream os;
    os << "TIMING " << loop_.str("loop_cycles") << ' ' << rx_latency_.str("rx_latency_cycles") << ' '
       << reply_.str("reply_cycles") << ' ' << set_and_read_.str("set_and_read_reply_cycles");
    return os.str();
  }

 private:
  static pt::PlantParams plant_params(const Options& o) {
    pt::PlantParams p = pt::PlantParams::dissertation();
    p.ambient_c = o.ambient_c;
    return p;
  }
  static pt::SensorParams sensor_params(const Options& o) {
    pt::SensorParams s;
    if (!o.noise) {
      s.noise_c = 0.0;
      s.read_error_prob = 0.0;
    }
    return s;
  }

  // Timers 1 and 2 make the 31 kHz PWM (board.hpp). simavr would simulate each of their compare
  // matches (about 250000 events per simulated second, most of the run time); the harness reads
  // the duty from OCR1A / OCR2B and the COM and clock-select bits instead (read_outputs), so
  // their clock select is pointed at a reserved, always-zero register and they never start.
  // The firmware only writes them; Timer0, the 1 kHz tick, runs as simulated.
  void detach_pwm_timers() {
    constexpr uint16_t kReservedZero = 0xFF;  // ATmega328P: 0xC7..0xFF reserved
    for (avr_io_t* io = avr_->io_port; io; io = io->next) {
      if (!io->kind || std::strcmp(io->kind, "timer") != 0) continue;
      auto* t = reinterpret_cast<avr_timer_t*>(io);
      if (t->name != '1' && t->name != '2') continue;
      for (auto& cs : t->cs) cs = avr_regbit_t{kReservedZero, 0, 1};
    }
  }

  void arm_timers() {
    twi_reset();
    next_tick_ = avr_->cycle + kCyclesPerMs;
    avr_cycle_timer_register(avr_, kCyclesPerMs, &Harness::ms_tick, this);
    feeding_ = false;
    if (!host_.empty()) start_feed();
  }

  // The bridge inputs as the chip drives them: duty from the compare register while its
  // compare output is connected (else the pin level), sign from IN_A / IN_B.
  void read_outputs(double* u1, double* u2) {
    const uint8_t* d = avr_->data;
    const auto out_high = [&](uint16_t port, uint16_t ddr, int bit) {
      return ((d[ddr] >> bit) & 1) && ((d[port] >> bit) & 1);
    };
    const auto duty = [&](uint16_t tccra, uint8_t com, uint16_t tccrb, uint16_t ocr, bool pin) -> int {
      if ((d[tccra] & com) && (d[tccrb] & 0x07)) return d[ocr];
      return pin ? 255 : 0;
    };
    const int duty1 = (d[kDdrB] & 0x02) ? duty(kTccr1a, 0x80, kTccr1b, kOcr1al, d[kPortB] & 0x02) : 0;
    const int duty2 = (d[kDdrD] & 0x08) ? duty(kTccr2a, 0x20, kTccr2b, kOcr2b, d[kPortD] & 0x08) : 0;
    const bool a1 = out_high(kPortD, kDdrD, 7), b1 = out_high(kPortB, kDdrB, 0);
    const bool a2 = out_high(kPortD, kDdrD, 4), b2 = out_high(kPortD, kDdrD, 5);
    if ((a1 && b1 && duty1) || (a2 && b2 && duty2)) ++bridge_conflicts_;
    *u1 = (a1 && !b1) ? duty1 : (b1 && !a1) ? -duty1 : 0;
    *u2 = (a2 && !b2) ? duty2 : (b2 && !a2) ? -duty2 : 0;
  }

  static avr_cycle_count_t ms_tick(avr_t*, avr_cycle_count_t when, void* param) {
    auto* h = static_cast<Harness*>(param);
    double u1 = 0.0, u2 = 0.0;
    h->read_outputs(&u1, &u2);
    h->u_[0] = static_cast<int>(u1);
    h->u_[1] = static_cast<int>(u2);
    h->sum_[0] += u1;
    h->sum_[1] += u2;
    ++h->ms_;
    if (h->ms_ % h->plant_period_ms_ == 0) {
      // The plate integrates the heat of the PWM: the mean duty over the plant step.
      const double n = static_cast<double>(h->plant_period_ms_);
      h->plant_.step(h->sum_[0] / n, h->sum_[1] / n);
      h->sum_[0] = h->sum_[1] = 0.0;
      h->sensors_.update(h->plant_.spots_c(), h->opt_.ambient_c);
    }
    h->next_tick_ = when + kCyclesPerMs;
    return h->next_tick_;
  }

  // UART: host bytes onto the RX line at one byte per byte time, holding back on XOFF.
  void start_feed() {
    if (feeding_ || xoff_ || host_.empty()) return;
    feeding_ = true;
    avr_cycle_timer_register(avr_, kByteCycles, &Harness::feed, this);
  }
  static avr_cycle_count_t feed(avr_t* avr, avr_cycle_count_t when, void* param) {
    auto* h = static_cast<Harness*>(param);
    if (h->xoff_ || h->host_.empty()) {
      h->feeding_ = false;
      return 0;
    }
    const uint8_t b = h->host_.front();
    h->host_.pop_front();
    avr_raise_irq(h->uart_in_, b);
    h->last_io_cycle_ = avr->cycle;
    if (h->host_.empty()) {
      h->feeding_ = false;
      return 0;
    }
    return when + kByteCycles;
  }
  static void uart_xon(avr_irq_t*, uint32_t, void* param) {
    auto* h = static_cast<Harness*>(param);
    h->xoff_ = false;
    h->start_feed();
  }
  static void uart_xoff(avr_irq_t*, uint32_t value, void* param) {
    auto* h = static_cast<Harness*>(param);
    if (value) {
      h->xoff_ = true;
      ++h->xoffs_;
    }
  }
  static void uart_out(avr_irq_t*, uint32_t value, void* param) {
    auto* h = static_cast<Harness*>(param);
    h->tx_.push_back(static_cast<uint8_t>(value));
    h->last_io_cycle_ = h->avr_->cycle;
    if (h->await_reply_) {
      h->await_reply_ = false;
      const uint64_t dt = h->avr_->cycle - h->last_in_cycle_;
      h->reply_.add(dt);
      if (h->last_type_ == static_cast<uint8_t>(pt::MsgType::set_and_read)) h->set_and_read_.add(dt);
    }
  }

  void flush_tx() {
    if (tx_.empty()) return;
    if (pty_) bytes_out_ += pty_->write(tx_.data(), tx_.size());
    tx_.clear();
  }

  void pull_host() {
    uint8_t buf[512];
    for (;;) {
      const std::size_t n = pty_->read(buf, sizeof buf);
      if (n == 0) break;
      bytes_in_ += n;
      host_.insert(host_.end(), buf, buf + n);
    }
    start_feed();
  }

  // The TWI as an SMBus master (ATmega328P datasheet, section 22), modelled here in place of
  // simavr 1.6's: that one reports SLA+W and the data byte after it with each other's status
  // codes (0x28 for SLA+W, 0x18 for the data byte), leaves TWINT set after SLA+R so that the
  // status still reads 0x10, and completes every event at once. Here a START takes one SCL
  // period and a byte with its ACK nine (SCL = F_CPU / (16 + 2 TWBR 4^TWPS), 100 kHz); TWINT
  // and TWSR are set when the event completes, as on the chip. The firmware polls TWINT, so
  // TWIE (the TWI interrupt) is not modelled.
  void install_twi() {
    const auto hook = [&](uint16_t addr, avr_io_read_t r, avr_io_write_t w) {
      auto& io = avr_->io[AVR_DATA_TO_IO(addr)];
      io.r.c = r;
      io.r.param = this;
      io.w.c = w;
      io.w.param = this;
    };
    hook(kTwcr, &Harness::twi_read, &Harness::twcr_write);
    hook(kTwdr, &Harness::twi_read, &Harness::twi_plain_write);
    hook(kTwsr, &Harness::twi_read, &Harness::twsr_write);
    hook(kTwbr, &Harness::twi_read, &Harness::twi_plain_write);
    twi_reset();
  }

  void twi_reset() {
    avr_cycle_timer_cancel(avr_, &Harness::twi_done, this);
    twi_phase_ = TwiPhase::idle;
    twi_pending_ = false;
    avr_->data[kTwsr] = 0xF8;
    avr_->data[kTwdr] = 0xFF;
    selected_ = -1;
  }

  static uint8_t twi_read(avr_t* avr, avr_io_addr_t addr, void*) { return avr->data[addr]; }
  static void twi_plain_write(avr_t* avr, avr_io_addr_t addr, uint8_t v, void*) { avr->data[addr] = v; }
  static void twsr_write(avr_t* avr, avr_io_addr_t addr, uint8_t v, void*) {
    avr->data[addr] = static_cast<uint8_t>((avr->data[addr] & 0xF8) | (v & 0x03));  // only TWPS is writable
  }

  avr_cycle_count_t scl_cycles() const {
    const unsigned prescale = 1u << (2u * (avr_->data[kTwsr] & 0x03));
    return 16u + 2u * avr_->data[kTwbr] * prescale;
  }

  void twi_complete_after(avr_cycle_count_t cycles, uint8_t status, bool data_valid, uint8_t data) {
    twi_status_ = status;
    twi_data_valid_ = data_valid;
    twi_data_ = data;
    twi_pending_ = true;
    avr_cycle_timer_register(avr_, cycles, &Harness::twi_done, this);
  }

  static avr_cycle_count_t twi_done(avr_t* avr, avr_cycle_count_t, void* param) {
    auto* h = static_cast<Harness*>(param);
    h->twi_pending_ = false;
    if (h->twi_data_valid_) avr->data[kTwdr] = h->twi_data_;
    avr->data[kTwsr] = static_cast<uint8_t>(h->twi_status_ | (avr->data[kTwsr] & 0x03));
    avr->data[kTwcr] = static_cast<uint8_t>(avr->data[kTwcr] | kTwint);
    return 0;
  }

  static void twcr_write(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
    auto* h = static_cast<Harness*>(param);
    const uint8_t old = avr->data[addr];
    // TWINT is cleared by writing one to it; the other bits are as written.
    uint8_t now = static_cast<uint8_t>((v & ~kTwint) | ((v & kTwint) ? 0 : (old & kTwint)));
    if (!(v & kTwen)) {
      avr->data[addr] = now;
      if (h->twi_phase_ != TwiPhase::idle) h->slave_stop();
      h->twi_reset();
      return;
    }
    if (!(v & kTwint) || h->twi_pending_) {
      avr->data[addr] = now;
      return;
    }
    const avr_cycle_count_t byte = 9 * h->scl_cycles();
    if (v & kTwsto) {
      // STOP: TWSTO clears itself once the condition is on the bus; TWINT stays clear.
      h->slave_stop();
      h->twi_phase_ = TwiPhase::idle;
      now = static_cast<uint8_t>(now & ~kTwsto);
      avr->data[kTwsr] = static_cast<uint8_t>(0xF8 | (avr->data[kTwsr] & 0x03));
      avr->data[addr] = now;
      return;
    }
    avr->data[addr] = now;
    if (v & kTwsta) {
      if (h->faults_.bus_low) {  // SDA held low: the START never gets onto the bus
        ++h->bus_low_events_;
        return;
      }
      const bool repeated = h->twi_phase_ != TwiPhase::idle;
      h->twi_phase_ = TwiPhase::address;
      h->twi_complete_after(h->scl_cycles(), repeated ? 0x10 : 0x08, false, 0);
      return;
    }
    const uint8_t data = avr->data[kTwdr];
    switch (h->twi_phase_) {
      case TwiPhase::address: {
        const bool ack = h->slave_start(data);
        const bool read = data & 1;
        h->twi_phase_ = ack ? (read ? TwiPhase::reading : TwiPhase::writing) : TwiPhase::nacked;
        h->twi_complete_after(byte, read ? (ack ? 0x40 : 0x48) : (ack ? 0x18 : 0x20), false, 0);
        break;
      }
      case TwiPhase::writing: {
        const bool ack = h->slave_write(data);
        h->twi_complete_after(byte, ack ? 0x28 : 0x30, false, 0);
        break;
      }
      case TwiPhase::reading: {
        const uint8_t b = h->slave_read();
        const bool ack = v & 0x40;  // TWEA: the master ACKs (more bytes wanted) or NACKs
        h->twi_complete_after(byte, ack ? 0x50 : 0x58, true, b);
        break;
      }
      default:  // a byte after a NACK, or with no START: nobody drives the bus
        h->twi_complete_after(byte, 0x00, true, 0xFF);
        break;
    }
  }

  // The four MLX90614: SMBus read word (datasheet, section 8.4.3.1).
  bool slave_start(uint8_t addr8) {
    selected_ = -1;
    const int k = (addr8 >> 1) - kSensorBase;
    if (k < 0 || k >= pt::kSensors) return false;
    if (faults_.nack[static_cast<size_t>(k)]) {
      ++nacks_;
      return false;
    }
    selected_ = k;
    if (addr8 & 1) prepare_word(k, addr8);
    return true;
  }
  bool slave_write(uint8_t byte) {
    if (selected_ < 0) return false;
    command_ = byte;
    return true;
  }
  uint8_t slave_read() {
    if (selected_ < 0) return 0xFF;
    const uint8_t b = index_ < 3 ? word_[index_] : 0xFF;
    ++index_;
    return b;
  }
  void slave_stop() { selected_ = -1; }

  void prepare_word(int k, uint8_t read_addr) {
    index_ = 0;
    uint16_t raw = 0;
    bool corrupt = false;
    if (command_ == kRamObject) {
      uint16_t object = 0, ambient = 0;
      corrupt = !sensors_.read(k, &object, &ambient);  // a random read error: a garbled transfer
      ambient_[static_cast<size_t>(k)] = ambient;
      raw = object;
      ++reads_;
      if (faults_.error_flag[static_cast<size_t>(k)]) {
        raw = static_cast<uint16_t>(raw | 0x8000u);
        ++error_flag_served_;
      }
    } else if (command_ == kRamAmbient) {
      raw = ambient_[static_cast<size_t>(k)];
    }
    word_[0] = static_cast<uint8_t>(raw & 0xFF);
    word_[1] = static_cast<uint8_t>(raw >> 8);
    const uint8_t bytes[5] = {static_cast<uint8_t>(read_addr & 0xFE), command_, read_addr, word_[0], word_[1]};
    word_[2] = crc8_07(bytes, 5);
    if (corrupt || faults_.bad_pec[static_cast<size_t>(k)]) {
      // A bit error on the wire: the word arrives changed, its PEC computed on the original.
      word_[0] = static_cast<uint8_t>(word_[0] ^ 0x5A);
      ++bad_pec_served_;
    }
  }

  static void scl_pin(avr_irq_t*, uint32_t value, void* param) {
    auto* h = static_cast<Harness*>(param);
    // Bus recovery: SCL clocked by hand with the TWI off.
    if (!(h->avr_->data[kTwcr] & kTwen) && value == 0 && h->scl_level_ != 0) ++h->recovery_clocks_;
    h->scl_level_ = static_cast<int>(value);
  }

  // --timing: one instruction at a time through the core, watching the main loop's wdr, the
  // RXC0 flag rising (a byte complete in UDR0) and the RX vector.
  static void timed_run(avr_t* avr) {
    Harness* h = g_harness;
    const bool rxc_before = avr->data[kUcsr0a] & kRxc0;
    const uint32_t pc_before = avr->pc;
    const uint16_t op = static_cast<uint16_t>(avr->flash[pc_before] | (avr->flash[pc_before + 1] << 8));
    h->core_run_(avr);
    if (op == kOpWdr) {
      // Intervals between passes of the same wdr (wdt_enable has one of its own).
      if (pc_before == h->last_wdr_pc_ && h->last_wdr_resets_ == h->resets_) h->loop_.add(avr->cycle - h->last_wdr_);
      h->last_wdr_ = avr->cycle;
      h->last_wdr_pc_ = pc_before;
      h->last_wdr_resets_ = h->resets_;
    }
    const bool rxc_after = avr->data[kUcsr0a] & kRxc0;
    if (!rxc_before && rxc_after) {
      h->rxc_cycle_ = avr->cycle;
      h->rxc_pending_ = true;
    }
    if (h->rxc_pending_ && avr->pc == static_cast<uint32_t>(kUsartRxVector * avr->vector_size)) {
      h->rx_latency_.add(avr->cycle - h->rxc_cycle_);
      h->rxc_pending_ = false;
    }
  }

  // --timing: UDR0 reads wrapped around simavr's, so that the bytes the firmware takes are
  // seen in order with their cycle.
  static uint8_t udr_read(avr_t* avr, avr_io_addr_t addr, void* param) {
    auto* h = static_cast<Harness*>(param);
    const uint8_t b = h->udr_read_(avr, addr, h->udr_param_);
    if (h->decoder_.push(b)) {
      h->last_type_ = h->decoder_.frame().type;
      h->last_in_cycle_ = avr->cycle;
      h->await_reply_ = true;
    }
    return b;
  }

  void hang() {
    // An endless loop where the main loop was: interrupts still run, wdt_reset() no longer.
    const uint32_t at = avr_->flashend - 1;
    avr_->flash[at] = static_cast<uint8_t>(kOpRjmpSelf & 0xFF);
    avr_->flash[at + 1] = static_cast<uint8_t>(kOpRjmpSelf >> 8);
    avr_->pc = at;
    ++hangs_;
  }

  void external_reset() {
    avr_reset(avr_);
    avr_regbit_set(avr_, avr_->reset_flags.extrf);
    host_.clear();
    ++external_resets_;
  }

  // One command line from stdin; false at end of file.
  bool control() {
    pollfd pfd{0, POLLIN, 0};
    while (::poll(&pfd, 1, 0) > 0) {
      if (pfd.revents & (POLLIN | POLLHUP)) {
        char buf[256];
        const ssize_t n = ::read(0, buf, sizeof buf);
        if (n <= 0) {
          g_stop = 1;
          break;
        }
        line_.append(buf, static_cast<size_t>(n));
      } else {
        break;
      }
    }
    for (auto nl = line_.find('\n'); nl != std::string::npos; nl = line_.find('\n')) {
      std::string cmd = line_.substr(0, nl);
      line_.erase(0, nl + 1);
      while (!cmd.empty() && (cmd.back() == '\r' || cmd.back() == ' ')) cmd.pop_back();
      command(cmd);
    }
    return !g_stop;
  }

  void command(const std::string& cmd) {
    std::string reply;
    try {
      if (cmd.rfind("fault ", 0) == 0) {
        apply_fault(faults_, cmd.substr(6));
        reply = "OK " + cmd;
      } else if (cmd == "clear") {
        faults_ = Faults{};
        reply = "OK clear";
      } else if (cmd == "reset") {
        external_reset();
        reply = "OK reset";
      } else if (cmd == "hang") {
        hang();
        reply = "OK hang";
      } else if (cmd == "status") {
        reply = status();
      } else if (cmd == "time") {
        reply = "TIME " + std::to_string(sim_ms());
      } else if (cmd.rfind("run ", 0) == 0) {
        if (!opt_.lockstep) throw std::invalid_argument("run needs --lockstep");
        char* end = nullptr;
        const double ms = std::strtod(cmd.c_str() + 4, &end);
        if (end == cmd.c_str() + 4 || *end != '\0' || !(ms >= 0.0 && ms <= 1e9)) {
          throw std::invalid_argument("run MS needs MS in [0, 1e9] simulated milliseconds, got '" + cmd.substr(4) + "'");
        }
        const avr_cycle_count_t from = std::max(target_cycle_, avr_->cycle);
        target_cycle_ = from + static_cast<avr_cycle_count_t>(std::llround(ms * static_cast<double>(kCyclesPerMs)));
        run_pending_ = true;
        return;
      } else if (cmd == "timing") {
        reply = opt_.timing ? timing() : "ERROR timing needs --timing";
      } else if (cmd.empty()) {
        return;
      } else {
        reply = "ERROR unknown command '" + cmd + "' (fault, clear, reset, hang, status, timing)";
      }
    } catch (const std::invalid_argument& e) {
      reply = std::string("ERROR ") + e.what();
    }
    std::printf("%s\n", reply.c_str());
    std::fflush(stdout);
  }

  void wait_io(double seconds, bool with_stdin) {
    pollfd pfd[2] = {{pty_->master_fd(), POLLIN, 0}, {0, POLLIN, 0}};
    timespec ts{static_cast<time_t>(seconds), static_cast<long>((seconds - std::floor(seconds)) * 1e9)};
    const int r = ::ppoll(pfd, with_stdin ? 2 : 1, &ts, nullptr);
    if (r > 0 && (pfd[0].revents & POLLHUP)) ::nanosleep(&ts, nullptr);  // no host on the pty
  }

 public:
  static Harness* g_harness;

 private:
  Options opt_;
  pt::Plant plant_;
  pt::SensorBank sensors_;
  uint64_t plant_period_ms_;
  Faults faults_;
  avr_t* avr_ = nullptr;
  avr_irq_t* uart_in_ = nullptr;
  void (*core_run_)(avr_t*) = nullptr;
  avr_io_read_t udr_read_ = nullptr;
  void* udr_param_ = nullptr;
  std::unique_ptr<pt::PseudoTerminal> pty_;
  avr_cycle_count_t next_tick_ = 0;
  avr_cycle_count_t cycle0_ = 0, target_cycle_ = 0, last_io_cycle_ = 0;
  bool run_pending_ = false;
  uint64_t ms_ = 0;
  int u_[2] = {0, 0};
  double sum_[2] = {0.0, 0.0};
  std::deque<uint8_t> host_;
  std::vector<uint8_t> tx_;
  bool feeding_ = false, xoff_ = false;
  std::string line_;
  // MLX90614 bus state.
  enum class TwiPhase { idle, address, writing, reading, nacked };
  TwiPhase twi_phase_ = TwiPhase::idle;
  bool twi_pending_ = false, twi_data_valid_ = false;
  uint8_t twi_status_ = 0xF8, twi_data_ = 0xFF;
  int selected_ = -1;
  uint8_t command_ = 0;
  uint8_t index_ = 0;
  uint8_t word_[3] = {0, 0, 0};
  std::array<uint16_t, pt::kSensors> ambient_{};
  int scl_level_ = 1;
  // Counters.
  uint64_t resets_ = 0, external_resets_ = 0, hangs_ = 0, reads_ = 0, bad_pec_served_ = 0, nacks_ = 0,
           error_flag_served_ = 0, bus_low_events_ = 0, recovery_clocks_ = 0, bridge_conflicts_ = 0,
           bytes_in_ = 0, bytes_out_ = 0, xoffs_ = 0;
  // Timing.
  CycleStats loop_, rx_latency_, reply_, set_and_read_;
  avr_cycle_count_t last_wdr_ = 0, rxc_cycle_ = 0, last_in_cycle_ = 0;
  uint64_t last_wdr_resets_ = 0;
  uint32_t last_wdr_pc_ = 0;
  bool rxc_pending_ = false, await_reply_ = false;
  uint8_t last_type_ = 0;
  pt::FrameDecoder decoder_;
};

Harness* Harness::g_harness = nullptr;

Options parse(int argc, char** argv) {
  Options o;
  if (const char* e = std::getenv("FRACPP_FIRMWARE_ELF")) o.elf = e;
  static const option longs[] = {{"elf", required_argument, nullptr, 'e'},
                                 {"speed", required_argument, nullptr, 's'},
                                 {"seed", required_argument, nullptr, 'r'},
                                 {"ambient", required_argument, nullptr, 'a'},
                                 {"no-noise", no_argument, nullptr, 'n'},
                                 {"fault", required_argument, nullptr, 'f'},
                                 {"timing", no_argument, nullptr, 't'},
                                 {"lockstep", no_argument, nullptr, 'l'},
                                 {"ignore-stdin", no_argument, nullptr, 'i'},
                                 {"help", no_argument, nullptr, 'h'},
                                 {nullptr, 0, nullptr, 0}};
  const auto number = [](const char* text, const char* name) {
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    if (end == text || *end != '\0' || !std::isfinite(v)) {
      throw std::invalid_argument(std::string(name) + " must be a number, got '" + text + "'");
    }
    return v;
  };
  for (int c; (c = getopt_long(argc, argv, "", longs, nullptr)) != -1;) {
    switch (c) {
      case 'e': o.elf = optarg; break;
      case 's':
        o.speed = number(optarg, "--speed");
        if (o.speed < 0.0 || o.speed > 1000.0) {
          throw std::invalid_argument("--speed must be in [0, 1000] (0: as fast as possible), got " +
                                      std::string(optarg));
        }
        break;
      case 'r': o.seed = static_cast<uint64_t>(number(optarg, "--seed")); break;
      case 'a':
        o.ambient_c = number(optarg, "--ambient");
        if (o.ambient_c < -40.0 || o.ambient_c > 80.0) {
          throw std::invalid_argument("--ambient must be in [-40, 80] degC, got " + std::string(optarg));
        }
        break;
      case 'n': o.noise = false; break;
      case 'f': apply_fault(o.faults, optarg); break;
      case 't': o.timing = true; break;
      case 'l': o.lockstep = true; break;
      case 'i': o.ignore_stdin = true; break;
      case 'h': std::fputs(kHelp, stdout); std::exit(0);
      default: throw std::invalid_argument("unknown option (see --help)");
    }
  }
  if (optind < argc) throw std::invalid_argument(std::string("unexpected argument '") + argv[optind] + "'");
  if (o.elf.empty()) throw std::invalid_argument("--elf is required (or set FRACPP_FIRMWARE_ELF)");
  if (::access(o.elf.c_str(), R_OK) != 0) throw std::invalid_argument("--elf: cannot read '" + o.elf + "'");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parse(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "fracpp-peltier-hil: %s\n", e.what());
    return 2;
  }
  struct sigaction sa{};
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  try {
    Harness h(o);
    Harness::g_harness = &h;
    const int rc = h.run();
    std::fprintf(stderr, "fracpp-peltier-hil: %s\n", h.status().c_str());
    if (o.timing) std::fprintf(stderr, "fracpp-peltier-hil: %s\n", h.timing().c_str());
    return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fracpp-peltier-hil: %s\n", e.what());
    return 1;
  }
}
