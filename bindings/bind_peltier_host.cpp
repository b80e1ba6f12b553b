// The Peltier host side in Python: PeltierClient (serial transport + protocol client),
// PeltierSample, the exception hierarchy, and PeltierEmulator (the board on a pseudo-terminal).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "bind.hpp"
#include "fracpp/peltier/client.hpp"
#include "fracpp/peltier/emulator.hpp"

namespace py = pybind11;

namespace fracpp::bindings {
namespace {

using namespace fracpp::peltier;

// Exception types live for the interpreter's lifetime (never decref'd at shutdown).
// A sensor never read since boot has no temperature (its raw 0 is a placeholder): NaN.
py::array_t<double> celsius_array(const uint16_t (&raw)[kSensors], const uint8_t (&flags)[kSensors]) {
  py::array_t<double> a(kSensors);
  auto v = a.mutable_unchecked<1>();
  for (int k = 0; k < kSensors; ++k) {
    v(k) = (flags[k] & sensor_unread) ? std::numeric_limits<double>::quiet_NaN() : raw_to_celsius(raw[k]);
  }
  a.attr("setflags")(false);
  return a;
}

py::tuple tuple4(const uint16_t (&x)[kSensors]) { return py::make_tuple(x[0], x[1], x[2], x[3]); }
py::tuple tuple4(const uint8_t (&x)[kSensors]) { return py::make_tuple(x[0], x[1], x[2], x[3]); }

py::dict config_dict(const Config& c) {
  py::dict d;
  d["output_limit"] = c.output_limit;
  d["slew_limit"] = c.slew_limit;
  d["t_max_c"] = raw_to_celsius(c.t_max_raw);
  d["t_min_c"] = raw_to_celsius(c.t_min_raw);
  d["lease_min_ms"] = c.lease_min_ms;
  d["lease_max_ms"] = c.lease_max_ms;
  d["stale_ms"] = c.stale_ms;
  return d;
}

py::dict hello_dict(const HelloInfo& h) {
  py::dict d;
  d["protocol_version"] = h.protocol_version;
  d["firmware"] = std::to_string(h.firmware_major) + "." + std::to_string(h.firmware_minor) + "." +
                  std::to_string(h.firmware_patch);
  d["board_id"] = h.board_id;
  d["sensor_address"] = py::make_tuple(h.sensor_address[0], h.sensor_address[1], h.sensor_address[2],
                                       h.sensor_address[3]);
  d["config"] = config_dict(h.config);
  d["reset_cause"] = std::string(reset_cause_name(h.reset_cause));
  return d;
}

py::dict element_dict(const FoElement& e) {
  py::dict d;
  d["gain"] = e.gain;
  d["time_constant"] = e.time_constant;
  d["alpha"] = e.alpha;
  return d;
}

py::list block_list(const FoElement (&b)[2][2]) {
  py::list rows;
  for (int i = 0; i < 2; ++i) {
    py::list row;
    for (int j = 0; j < 2; ++j) row.append(element_dict(b[i][j]));
    rows.append(row);
  }
  return rows;
}

template <class T>
T require_int_range(py::handle v, long lo, long hi, const char* name) {
  const long x = v.cast<long>();
  if (x < lo || x > hi) {
    throw std::invalid_argument(std::string(name) + " must be in " + std::to_string(lo) + ".." +
                                std::to_string(hi) + ", got " + std::to_string(x));
  }
  return static_cast<T>(x);
}

// The Python-side client: owns the C++ client; closed clients refuse every call.
class PyClient {
 public:
  PyClient(const std::string& port, int baud, double timeout, int retries, double boot_wait) {
    ClientOptions o;
    o.baud = baud;
    o.timeout = timeout;
    o.retries = retries;
    o.boot_wait = boot_wait;
    o.validate();
    port_ = port;
    py::gil_scoped_release release;
    client_ = std::make_unique<Client>(port, o);
  }
  // Every use holds the lock (taken after the GIL is released), so Python threads sharing a
  // client take turns instead of racing on the port and the decoder.
  struct Locked {
    std::unique_lock<std::mutex> lock;
    Client& client;
    Client* operator->() { return &client; }
  };
  Locked c() {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!client_) throw PeltierError("PeltierClient on " + port_ + " is closed");
    return Locked{std::move(lock), *client_};
  }
  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    client_.reset();
  }
  const std::string& port() const { return port_; }
  bool closed() const { return !client_; }

 private:
  std::string port_;
  std::mutex mutex_;
  std::unique_ptr<Client> client_;
};

class PyEmulator {
 public:
  explicit PyEmulator(const EmulatorOptions& o) : emu_(o) {}
  Emulator emu_;
};

FaultPlan parse_faults(const py::object& faults) {
  FaultPlan f;
  if (faults.is_none()) return f;
  for (auto item : faults.cast<py::dict>()) {
    const std::string key = py::str(item.first);
    const py::handle v = item.second;
    if (key == "byte_drop") f.byte_drop = v.cast<double>();
    else if (key == "byte_corrupt") f.byte_corrupt = v.cast<double>();
    else if (key == "reply_delay_ms") f.reply_delay_ms = v.cast<double>();
    else if (key == "reply_delay_prob") f.reply_delay_prob = v.cast<double>();
    else if (key == "reset_at_s") f.reset_at_s = v.cast<double>();
    else if (key == "stuck_sensor") f.stuck_sensor = require_int_range<int>(v, 0, 3, "faults['stuck_sensor']");
    else if (key == "stuck_at_s") f.stuck_at_s = v.cast<double>();
    else if (key == "dead_sensor") f.dead_sensor = require_int_range<int>(v, 0, 3, "faults['dead_sensor']");
    else if (key == "over_temperature_at_s") f.over_temperature_at_s = v.cast<double>();
    else if (key == "over_temperature_for_s") f.over_temperature_for_s = v.cast<double>();
    else {
      throw std::invalid_argument(
          "faults: unknown key '" + key +
          "' (known: byte_drop, byte_corrupt, reply_delay_ms, reply_delay_prob, reset_at_s, stuck_sensor, "
          "stuck_at_s, dead_sensor, over_temperature_at_s, over_temperature_for_s)");
    }
  }
  f.validate();
  return f;
}

}  // namespace

void bind_peltier_host(py::module_& m) {
  py::class_<SampleFrame>(m, "PeltierSample", "One sample of the board (read-only).")
      .def_property_readonly("device_time_ms", [](const SampleFrame& s) { return s.sample.device_time_ms; })
      .def_property_readonly("counter", [](const SampleFrame& s) { return s.sample.counter; })
      .def_property_readonly("seq", [](const SampleFrame& s) { return s.seq; })
      .def_property_readonly("object_raw", [](const SampleFrame& s) { return tuple4(s.sample.object_raw); },
                             "Object temperatures, raw 0.02 K units.")
      .def_property_readonly("ambient_raw", [](const SampleFrame& s) { return tuple4(s.sample.ambient_raw); })
      .def_property_readonly(
          "object_c", [](const SampleFrame& s) { return celsius_array(s.sample.object_raw, s.sample.sensor_flags); },
          "Object temperatures in degC, array (4,); NaN for a sensor never read since boot (flag unread).")
      .def_property_readonly(
          "ambient_c", [](const SampleFrame& s) { return celsius_array(s.sample.ambient_raw, s.sample.sensor_flags); },
          "Die (ambient) temperatures in degC, array (4,); NaN for a sensor never read since boot.")
      .def_property_readonly("sensor_flags", [](const SampleFrame& s) { return tuple4(s.sample.sensor_flags); },
                             "Per sensor: bit 0 ok, 1 read_error, 2 stale, 3 unread (never read since boot), "
                             "4 stuck (docs/protocol.md).")
      .def_property_readonly(
          "sensor_ok",
          [](const SampleFrame& s) {
            const auto& f = s.sample.sensor_flags;
            return py::make_tuple((f[0] & sensor_ok) != 0, (f[1] & sensor_ok) != 0, (f[2] & sensor_ok) != 0,
                                  (f[3] & sensor_ok) != 0);
          },
          "Per sensor: the reading is current and trusted (flag ok); use only these in a baseline or a fit.")
      .def_property_readonly("applied",
                             [](const SampleFrame& s) { return py::make_tuple(s.sample.applied[0], s.sample.applied[1]); })
      .def_property_readonly("fault_bits", [](const SampleFrame& s) { return s.sample.fault_bits; })
      .def_property_readonly("armed", [](const SampleFrame& s) { return (s.sample.state_bits & state_armed) != 0; })
      .def_property_readonly("lease_expired",
                             [](const SampleFrame& s) { return (s.sample.state_bits & state_lease_expired) != 0; })
      .def("__repr__", [](const SampleFrame& s) {
        std::string r = "PeltierSample(device_time_ms=" + std::to_string(s.sample.device_time_ms) +
                        ", counter=" + std::to_string(s.sample.counter) + ", object_c=[";
        for (int k = 0; k < kSensors; ++k) {
          char buf[32];
          if (s.sample.sensor_flags[k] & sensor_unread) {
            std::snprintf(buf, sizeof buf, "%snan", k ? ", " : "");
          } else {
            std::snprintf(buf, sizeof buf, "%s%.2f", k ? ", " : "", raw_to_celsius(s.sample.object_raw[k]));
          }
          r += buf;
        }
        r += "], applied=(" + std::to_string(s.sample.applied[0]) + ", " + std::to_string(s.sample.applied[1]) +
             "), fault_bits=" + std::to_string(s.sample.fault_bits) + ")";
        return r;
      });

  py::class_<Diagnostics>(m, "PeltierDiagnostics",
                          "The device's link counters since boot and its compile-time safety envelope "
                          "(DIAGNOSTICS, docs/protocol.md); read-only.")
      .def_property_readonly("frames_received", [](const Diagnostics& d) { return d.frames_received; },
                             "Valid frames the device decoded (repeats included).")
      .def_property_readonly("decode_errors", [](const Diagnostics& d) { return d.decode_errors; },
                             "Fragments the device's decoder dropped, all kinds.")
      .def_property_readonly("overflow_errors", [](const Diagnostics& d) { return d.overflow_errors; })
      .def_property_readonly("cobs_errors", [](const Diagnostics& d) { return d.cobs_errors; })
      .def_property_readonly("short_errors", [](const Diagnostics& d) { return d.short_errors; })
      .def_property_readonly("crc_errors", [](const Diagnostics& d) { return d.crc_errors; })
      .def_property_readonly("duplicates", [](const Diagnostics& d) { return d.duplicates; },
                             "Repeated commands answered from the reply cache.")
      .def_property_readonly("rx_overruns", [](const Diagnostics& d) { return d.rx_overruns; },
                             "Bytes lost because the device's receive buffer was full.")
      .def_property_readonly("envelope_t_max_c", [](const Diagnostics& d) { return raw_to_celsius(d.envelope_t_max_raw); },
                             "The highest t_max_c a configuration may set, degC.")
      .def_property_readonly("envelope_t_min_c", [](const Diagnostics& d) { return raw_to_celsius(d.envelope_t_min_raw); },
                             "The lowest t_min_c a configuration may set, degC.")
      .def_property_readonly("envelope_lease_max_ms", [](const Diagnostics& d) { return d.envelope_lease_max_ms; })
      .def_property_readonly("envelope_stale_max_ms", [](const Diagnostics& d) { return d.envelope_stale_max_ms; })
      .def("__repr__", [](const Diagnostics& d) {
        return "PeltierDiagnostics(frames_received=" + std::to_string(d.frames_received) +
               ", decode_errors=" + std::to_string(d.decode_errors) + " (overflow " + std::to_string(d.overflow_errors) +
               ", cobs " + std::to_string(d.cobs_errors) + ", short " + std::to_string(d.short_errors) + ", crc " +
               std::to_string(d.crc_errors) + "), duplicates=" + std::to_string(d.duplicates) +
               ", rx_overruns=" + std::to_string(d.rx_overruns) + ")";
      });

  using Release = py::call_guard<py::gil_scoped_release>;
  py::class_<PyClient>(m, "PeltierClient",
                       "Client of the Peltier board (or its emulator) over a serial port; opens the port "
                       "exclusively and performs the HELLO handshake.")
      .def(py::init<const std::string&, int, double, int, double>(), py::arg("port"), py::arg("baud") = 250000,
           py::arg("timeout") = 0.05, py::arg("retries") = 3, py::arg("boot_wait") = 2.5)
      .def("hello", [](PyClient& c) {
        HelloInfo h;
        {
          py::gil_scoped_release r;
          h = c.c()->hello();
        }
        return hello_dict(h);
      },
           "HELLO: protocol_version, firmware ('1.0.0'), board_id, sensor_address (4), config (dict), "
           "reset_cause (str).")
      .def("arm", [](PyClient& c) { c.c()->arm(); }, Release(),
           "Allow non-zero outputs (PeltierFaultError while a fault is latched).")
      .def("disarm", [](PyClient& c) { c.c()->disarm(); }, Release())
      .def("clear_fault", [](PyClient& c) { c.c()->clear_fault(); }, Release(),
           "Unlatch the faults (PeltierFaultError while a condition still holds).")
      .def("set_out", [](PyClient& c, int u1, int u2, int lease_ms) { c.c()->set_out(u1, u2, lease_ms); },
           py::arg("u1"), py::arg("u2"), py::arg("lease_ms"), Release(),
           "Set the outputs (-255..255) for lease_ms of device time (the heartbeat); needs arm().")
      .def("set_and_read",
           [](PyClient& c, int u1, int u2, int lease_ms) { return c.c()->set_and_read(u1, u2, lease_ms); },
           py::arg("u1"), py::arg("u2"), py::arg("lease_ms"), Release(),
           "set_out() and a PeltierSample in one round trip.")
      .def("sample", [](PyClient& c) { return c.c()->sample(); }, Release())
      .def("stream", [](PyClient& c, int period_ms) { c.c()->stream(period_ms); }, py::arg("period_ms"), Release(),
           "Device-paced samples every period_ms of device time (0 stops); read them with "
           "next_stream_sample().")
      .def("next_stream_sample",
           [](PyClient& c, double timeout) -> py::object {
             SampleFrame s{};
             bool got;
             {
               py::gil_scoped_release r;
               got = c.c()->next_stream_sample(timeout, &s);
             }
             if (!got) return py::none();
             return py::cast(s);
           },
           py::arg("timeout"), "The next stream sample, or None after timeout seconds (wall clock).")
      .def("set_config",
           [](PyClient& c, py::object output_limit, py::object slew_limit, py::object t_max_c, py::object t_min_c,
              py::object lease_min_ms, py::object lease_max_ms, py::object stale_ms) {
             Config cfg = c.c()->config();
             if (!output_limit.is_none()) cfg.output_limit = require_int_range<uint8_t>(output_limit, 0, 255, "output_limit");
             if (!slew_limit.is_none()) cfg.slew_limit = require_int_range<uint8_t>(slew_limit, 0, 255, "slew_limit");
             if (!t_max_c.is_none()) cfg.t_max_raw = celsius_to_raw(t_max_c.cast<double>());
             if (!t_min_c.is_none()) cfg.t_min_raw = celsius_to_raw(t_min_c.cast<double>());
             if (!lease_min_ms.is_none()) cfg.lease_min_ms = require_int_range<uint16_t>(lease_min_ms, 0, 65535, "lease_min_ms");
             if (!lease_max_ms.is_none()) cfg.lease_max_ms = require_int_range<uint16_t>(lease_max_ms, 0, 65535, "lease_max_ms");
             if (!stale_ms.is_none()) cfg.stale_ms = require_int_range<uint16_t>(stale_ms, 0, 65535, "stale_ms");
             Config applied;
             {
               py::gil_scoped_release r;
               applied = c.c()->set_config(cfg);
             }
             return config_dict(applied);
           },
           py::arg("output_limit") = py::none(), py::arg("slew_limit") = py::none(), py::arg("t_max_c") = py::none(),
           py::arg("t_min_c") = py::none(), py::arg("lease_min_ms") = py::none(),
           py::arg("lease_max_ms") = py::none(), py::arg("stale_ms") = py::none(),
           "Changes the given limits (others stay); returns the configuration as applied by the device.")
      .def("stats", [](PyClient& c) {
        const ClientStats s = c.c()->stats();
        py::dict d;
        d["frames_sent"] = s.frames_sent;
        d["frames_received"] = s.frames_received;
        d["crc_errors"] = s.crc_errors;
        d["decode_errors"] = s.decode_errors;
        d["retries"] = s.retries;
        d["timeouts"] = s.timeouts;
        d["duplicates"] = s.duplicates;
        d["boots"] = s.boots;
        d["fault_frames"] = s.fault_frames;
        d["stream_samples"] = s.stream_samples;
        d["stream_overflows"] = s.stream_overflows;
        d["unsolicited_lost"] = s.unsolicited_lost;
        d["round_trips"] = s.latency_count;
        d["latency_median_ms"] = s.latency_median_ms;
        d["latency_p99_ms"] = s.latency_p99_ms;
        py::dict h;
        h["edges_ms"] = s.histogram_edges_ms;
        h["counts"] = s.histogram_counts;
        d["latency_histogram"] = h;
        return d;
      })
      .def("diagnostics", [](PyClient& c) { return c.c()->diagnostics(); }, Release(),
           "DIAGNOSTICS: the device's decode-error counters, repeats and receive overruns since boot, and its "
           "safety envelope (PeltierDiagnostics).")
      .def("faults", [](PyClient& c) {
        py::list out;
        const std::vector<FaultInfo> faults = c.c()->faults();  // a copy, taken under the lock
        for (const FaultInfo& f : faults) {
          py::dict d;
          d["fault_bits"] = f.fault_bits;
          d["device_time_ms"] = f.device_time_ms;
          d["sensor"] = f.sensor;
          d["value_c"] = f.sensor == 0xFF ? py::object(py::none()) : py::object(py::float_(raw_to_celsius(f.raw_value)));
          out.append(d);
        }
        return out;
      })
      .def_property_readonly("port", &PyClient::port)
      .def_property_readonly("closed", &PyClient::closed)
      .def("close", &PyClient::close, Release())
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](PyClient& c, py::args) {
        py::gil_scoped_release r;
        c.close();
        return false;
      });

  py::class_<PyEmulator>(m, "PeltierEmulator",
                         "The Peltier board emulated on a pseudo-terminal: the firmware core against a simulated "
                         "FO MIMO plate (dissertation eqs. 5.13-5.14) in a C++ thread.")
      .def(py::init([](double speed, uint64_t seed, double ambient_c, bool noise, py::object faults,
                       bool lockstep) {
             EmulatorOptions o;
             o.speed = speed;
             o.lockstep = lockstep;
             o.seed = seed;
             o.ambient_c = ambient_c;
             o.noise = noise;
             o.faults = parse_faults(faults);
             return std::make_unique<PyEmulator>(o);
           }),
           py::arg("speed") = 1.0, py::arg("seed") = 0, py::arg("ambient_c") = 22.0, py::arg("noise") = true,
           py::arg("faults") = py::none(), py::arg("lockstep") = false)
      .def("start", [](PyEmulator& e) { return e.emu_.start(); }, Release())
      .def("advance", [](PyEmulator& e, double seconds) { e.emu_.advance(seconds); }, py::arg("seconds"),
           Release(),
           "Lockstep only: run `seconds` of device time and return when the device has handled it "
           "(replies and stream frames written).")
      .def_property_readonly("lockstep", [](const PyEmulator& e) { return e.emu_.lockstep(); })
      .def_property_readonly("virtual_time", [](const PyEmulator& e) { return e.emu_.virtual_time(); },
                             "Device seconds since start (never restarts).")
      .def("stop", [](PyEmulator& e) { e.emu_.stop(); }, Release())
      .def_property_readonly("path", [](const PyEmulator& e) { return e.emu_.path(); })
      .def_property_readonly("running", [](const PyEmulator& e) { return e.emu_.running(); })
      .def_property_readonly("speed", [](const PyEmulator& e) { return e.emu_.speed(); })
      .def_property_readonly("device_time_ms", [](const PyEmulator& e) { return e.emu_.status().device_time_ms; })
      .def_property_readonly("applied", [](const PyEmulator& e) {
        const auto s = e.emu_.status();
        return py::make_tuple(s.applied[0], s.applied[1]);
      })
      .def_property_readonly("armed", [](const PyEmulator& e) { return e.emu_.status().armed; })
      .def_property_readonly("fault_bits", [](const PyEmulator& e) { return e.emu_.status().fault_bits; })
      .def("status", [](const PyEmulator& e) {
        const EmulatorStatus s = e.emu_.status();
        py::dict d;
        d["device_time_ms"] = s.device_time_ms;
        d["virtual_time_ms"] = s.virtual_time_ms;
        d["applied"] = py::make_tuple(s.applied[0], s.applied[1]);
        d["armed"] = s.armed;
        d["fault_bits"] = s.fault_bits;
        d["resets"] = s.resets;
        d["frames_received"] = s.frames_received;
        d["decode_errors"] = s.decode_errors;
        d["bytes_in"] = s.bytes_in;
        d["bytes_out"] = s.bytes_out;
        d["bytes_dropped"] = s.bytes_dropped;
        d["bytes_corrupted"] = s.bytes_corrupted;
        d["zones_c"] = py::make_tuple(s.zones_c[0], s.zones_c[1]);
        return d;
      })
      .def("true_model", [](const PyEmulator& e) {
        const EmulatorOptions& o = e.emu_.options();
        py::dict d;
        d["structure"] =
            "zone_i = ambient + sum_j G_ij(s) v_j, G = K / (T s^alpha + 1); v_j = max(u_j, 0) for 'cooling' "
            "(eq. 5.13), min(u_j, 0) for 'heating' (eq. 5.14), max(u_j, 0)^2/255 for 'hot_side'; "
            "sensor_k = sum_i sensor_mix[k][i] zone_i";
        d["cooling"] = block_list(o.plant.cooling);
        d["heating"] = block_list(o.plant.heating);
        d["hot_side"] = block_list(o.plant.hot_side);
        py::list mix;
        for (int k = 0; k < 4; ++k) mix.append(py::make_tuple(o.plant.sensor_mix[k][0], o.plant.sensor_mix[k][1]));
        d["sensor_mix"] = mix;
        d["ambient_c"] = o.ambient_c;
        d["dt"] = o.plant.dt;
        py::dict sensor;  // what the sensors add between a zone and its reading
        sensor["filter_tau_s"] = o.sensors.filter_tau_s;
        sensor["latency_s"] = o.sensors.latency_s;
        sensor["noise_c"] = o.noise ? o.sensors.noise_c : 0.0;
        sensor["quantum_c"] = o.sensors.quantum_c;
        d["sensor"] = sensor;
        d["units"] = "degC per PWM count; time constants in s^alpha; device time in s";
        return d;
      })
      .def("__enter__", [](py::object self) {
        self.cast<PyEmulator&>().emu_.start();
        return self;
      })
      .def("__exit__", [](PyEmulator& e, py::args) {
        py::gil_scoped_release r;
        e.emu_.stop();
        return false;
      });
}

}  // namespace fracpp::bindings
