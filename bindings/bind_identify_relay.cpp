#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <vector>

#include "bind.hpp"
#include "fracpp/identify/relay.hpp"
#include "fracpp/identify/relay_fopdt.hpp"

namespace py = pybind11;

namespace fracpp::bindings {
namespace {

// A Python object with `dt` and `step(u) -> float` as a SampleSource (one call per sample; the
// GIL is held by the calling binding).
class PySampleSource final : public SampleSource {
 public:
  PySampleSource(py::object obj, double dt)
      : obj_(std::move(obj)), step_(obj_.attr("step")), dt_(dt), has_time_(py::hasattr(obj_, "time")) {}
  double dt() const override { return dt_; }
  // The source's `time` attribute (s, the instant of the last sample), when it has one.
  double time() const override {
    if (!has_time_) return std::numeric_limits<double>::quiet_NaN();
    py::object t = obj_.attr("time");
    try {
      return t.cast<double>();
    } catch (const py::cast_error&) {
      throw std::invalid_argument("source.time must be a float (s), got " +
                                  std::string(py::str(py::type::of(t).attr("__name__"))));
    }
  }
  double step(double u) override {
    py::object y = step_(u);  // a Python exception (device fault) propagates
    try {
      return y.cast<double>();
    } catch (const py::cast_error&) {
      throw std::invalid_argument("source.step(u) must return a float, got " +
                                  std::string(py::str(py::type::of(y).attr("__name__"))));
    }
  }

 private:
  py::object obj_, step_;
  double dt_;
  bool has_time_;
};

LimitCycleOptions cycle_options(int min_periods, int settle_periods, double rtol, int n_harmonics, int max_periods) {
  LimitCycleOptions o;
  o.min_periods = min_periods;
  o.settle_periods = settle_periods;
  o.rtol = rtol;
  o.n_harmonics = n_harmonics;
  o.max_periods = max_periods;
  return o;
}

RelayExperimentOptions make_options(double t_max, double u0, double reference, int baseline_samples, int sign,
                                    double auto_threshold, double y_min, double y_max, double u_min, double u_max,
                                    long max_switches, int min_periods, int settle_periods, double rtol,
                                    int n_harmonics, int max_periods, int min_samples_per_period) {
  RelayExperimentOptions o;
  o.min_samples_per_period = min_samples_per_period;
  o.t_max = t_max;
  o.u0 = u0;
  o.reference = reference;
  o.baseline_samples = baseline_samples;
  o.sign = sign;
  o.auto_threshold = auto_threshold;
  o.y_min = y_min;
  o.y_max = y_max;
  o.u_min = u_min;
  o.u_max = u_max;
  o.max_switches = max_switches;
  o.cycle = cycle_options(min_periods, settle_periods, rtol, n_harmonics, max_periods);
  return o;
}

py::dict to_dict(RelayExperimentResult&& r) {
  py::dict d;
  d["success"] = r.success;
  d["message"] = r.message;
  d["dt"] = r.dt;
  d["u0"] = r.u0;
  d["reference"] = r.reference;
  d["sign"] = r.sign;
  d["t"] = std::move(r.t);
  d["u"] = std::move(r.u);
  d["y"] = std::move(r.y);
  d["cycle"] = r.cycle;
  d["df_estimate"] = r.df_estimate;
  d["df_phase"] = r.df_phase;
  d["shen_gain"] = r.shen_gain;
  d["n_switches"] = r.n_switches;
  return d;
}

}  // namespace

void bind_identify_relay(py::module_& m) {
  py::class_<RelayParameters>(m, "RelayParameters", "Relay parameters (private; use fracpp.identify.Relay).")
      .def(py::init([](const std::string& kind, double amplitude, double hysteresis, double delay,
                       double integral_amplitude, double bias, double alpha) {
             RelayParameters p;
             p.kind = relay_kind_from_name(kind);
             p.amplitude = amplitude;
             p.hysteresis = hysteresis;
             p.delay = delay;
             p.integral_amplitude = integral_amplitude;
             p.bias = bias;
             p.alpha = alpha;
             validate_relay(p);
             return p;
           }),
           py::arg("kind"), py::arg("amplitude"), py::arg("hysteresis"), py::arg("delay"),
           py::arg("integral_amplitude"), py::arg("bias"), py::arg("alpha"))
      .def_property_readonly("kind", [](const RelayParameters& p) { return relay_kind_name(p.kind); })
      .def_readonly("amplitude", &RelayParameters::amplitude)
      .def_readonly("hysteresis", &RelayParameters::hysteresis)
      .def_readonly("delay", &RelayParameters::delay)
      .def_readonly("integral_amplitude", &RelayParameters::integral_amplitude)
      .def_readonly("bias", &RelayParameters::bias)
      .def_readonly("alpha", &RelayParameters::alpha);

  py::class_<Relay>(m, "RelayBlock", "Real-time relay block (private; use fracpp.identify.Relay.block).")
      .def(py::init<const RelayParameters&, double>(), py::arg("parameters"), py::arg("dt"))
      .def("update", py::overload_cast<double>(&Relay::update), py::arg("error"))
      .def("update_at", py::overload_cast<double, double>(&Relay::update), py::arg("error"), py::arg("t"))
      .def("reset", &Relay::reset)
      .def_property_readonly("dt", &Relay::dt)
      .def_property_readonly("steps_taken", &Relay::steps_taken)
      .def_property_readonly("switching_input", &Relay::switching_input);

  m.def("relay_describing_function", &describing_function, py::arg("parameters"), py::arg("amplitude"),
        py::arg("omega"));
  m.def("relay_describing_function_phase", &describing_function_phase, py::arg("parameters"), py::arg("amplitude"),
        py::arg("omega"));

  py::class_<LimitCycle>(m, "LimitCycle", "Analysed limit cycle (private).")
      .def_readonly("success", &LimitCycle::success)
      .def_readonly("message", &LimitCycle::message)
      .def_readonly("period", &LimitCycle::period)
      .def_readonly("omega", &LimitCycle::omega)
      .def_readonly("n_periods", &LimitCycle::n_periods)
      .def_readonly("t_start", &LimitCycle::t_start)
      .def_readonly("t_end", &LimitCycle::t_end)
      .def_readonly("amplitude", &LimitCycle::amplitude)
      .def_readonly("u_amplitude", &LimitCycle::u_amplitude)
      .def_readonly("u_harmonics", &LimitCycle::u_harmonics)
      .def_readonly("y_harmonics", &LimitCycle::y_harmonics)
      .def_readonly("g", &LimitCycle::g)
      .def_readonly("distortion", &LimitCycle::distortion)
      .def_readonly("u_distortion", &LimitCycle::u_distortion)
      .def_readonly("noise_level", &LimitCycle::noise_level)
      .def_readonly("cycle_periods", &LimitCycle::cycle_periods)
      .def_readonly("cycle_amplitudes", &LimitCycle::cycle_amplitudes)
      .def_readonly("n_cycles", &LimitCycle::n_cycles)
      .def_readonly("mean_drift", &LimitCycle::mean_drift);

  m.def(
      "analyze_limit_cycle",
      [](double dt, const Eigen::Ref<const Eigen::VectorXd>& u, const Eigen::Ref<const Eigen::VectorXd>& y,
         int min_periods, int settle_periods, double rtol, int n_harmonics, int max_periods) {
        return analyze_limit_cycle(dt, u, y, cycle_options(min_periods, settle_periods, rtol, n_harmonics, max_periods));
      },
      py::arg("dt"), py::arg("u"), py::arg("y"), py::arg("min_periods"), py::arg("settle_periods"), py::arg("rtol"),
      py::arg("n_harmonics"), py::arg("max_periods"));
  m.def(
      "analyze_limit_cycle_at",
      [](const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& u,
         const Eigen::Ref<const Eigen::VectorXd>& y, int min_periods, int settle_periods, double rtol,
         int n_harmonics, int max_periods) {
        return analyze_limit_cycle(t, u, y, cycle_options(min_periods, settle_periods, rtol, n_harmonics, max_periods));
      },
      py::arg("t"), py::arg("u"), py::arg("y"), py::arg("min_periods"), py::arg("settle_periods"), py::arg("rtol"),
      py::arg("n_harmonics"), py::arg("max_periods"));

  m.def(
      "relay_experiment_fotf",
      [](const Fotf& plant, double dt, double noise_std, std::uint64_t seed, const RelayParameters& relay,
         double t_max, double u0, double reference, int baseline_samples, int sign, double auto_threshold,
         double y_min, double y_max, double u_min, double u_max, long max_switches, int min_periods,
         int settle_periods, double rtol, int n_harmonics, int max_periods, int min_samples_per_period) {
        FotfPlantSource source(plant, dt, noise_std, seed);
        const auto o = make_options(t_max, u0, reference, baseline_samples, sign, auto_threshold, y_min, y_max,
                                    u_min, u_max, max_switches, min_periods, settle_periods, rtol, n_harmonics,
                                    max_periods, min_samples_per_period);
        RelayExperimentResult r;
        {
          py::gil_scoped_release release;
          r = run_relay_experiment(source, relay, o);
        }
        return to_dict(std::move(r));
      },
      py::arg("plant"), py::arg("dt"), py::arg("noise_std"), py::arg("seed"), py::arg("relay"), py::arg("t_max"),
      py::arg("u0"), py::arg("reference"), py::arg("baseline_samples"), py::arg("sign"), py::arg("auto_threshold"),
      py::arg("y_min"), py::arg("y_max"), py::arg("u_min"), py::arg("u_max"), py::arg("max_switches"),
      py::arg("min_periods"), py::arg("settle_periods"), py::arg("rtol"), py::arg("n_harmonics"),
      py::arg("max_periods"), py::arg("min_samples_per_period") = 16);

  m.def(
      "relay_experiment_source",
      [](py::object source, double dt, const RelayParameters& relay, double t_max, double u0, double reference,
         int baseline_samples, int sign, double auto_threshold, double y_min, double y_max, double u_min,
         double u_max, long max_switches, int min_periods, int settle_periods, double rtol, int n_harmonics,
         int max_periods, int min_samples_per_period) {
        PySampleSource src(std::move(source), dt);
        const auto o = make_options(t_max, u0, reference, baseline_samples, sign, auto_threshold, y_min, y_max,
                                    u_min, u_max, max_switches, min_periods, settle_periods, rtol, n_harmonics,
                                    max_periods, min_samples_per_period);
        return to_dict(run_relay_experiment(src, relay, o));
      },
      py::arg("source"), py::arg("dt"), py::arg("relay"), py::arg("t_max"), py::arg("u0"), py::arg("reference"),
      py::arg("baseline_samples"), py::arg("sign"), py::arg("auto_threshold"), py::arg("y_min"), py::arg("y_max"),
      py::arg("u_min"), py::arg("u_max"), py::arg("max_switches"), py::arg("min_periods"),
      py::arg("settle_periods"), py::arg("rtol"), py::arg("n_harmonics"), py::arg("max_periods"),
      py::arg("min_samples_per_period") = 16);

  py::class_<FopdtEstimate>(m, "FopdtEstimate", "FOPDT estimate (private; use fracpp.identify.FopdtResult).")
      .def(py::init<>())
      .def_readwrite("success", &FopdtEstimate::success)
      .def_readwrite("message", &FopdtEstimate::message)
      .def_readwrite("K", &FopdtEstimate::K)
      .def_readwrite("T", &FopdtEstimate::T)
      .def_readwrite("alpha", &FopdtEstimate::alpha)
      .def_readwrite("L", &FopdtEstimate::L)
      .def_readonly("delays", &FopdtEstimate::delays)
      .def_readonly("residual", &FopdtEstimate::residual)
      .def_readonly("refined", &FopdtEstimate::refined)
      .def_readonly("evaluations", &FopdtEstimate::evaluations)
      .def_property_readonly("omegas",
                             [](const FopdtEstimate& e) {
                               std::vector<double> w;
                               for (const auto& p : e.points) w.push_back(p.omega);
                               return w;
                             })
      .def_property_readonly("points", [](const FopdtEstimate& e) {
        std::vector<std::complex<double>> g;
        for (const auto& p : e.points) g.push_back(p.g);
        return g;
      });

  m.def(
      "fopdt_from_points",
      [](double K, const std::vector<double>& omega, const std::vector<std::complex<double>>& g, double fixed_alpha) {
        if (omega.size() != g.size()) throw std::invalid_argument("omega and g must have the same length");
        std::vector<FrequencyPoint> pts;
        for (std::size_t i = 0; i < omega.size(); ++i) pts.push_back({omega[i], g[i]});
        return fopdt_from_points(K, pts, fixed_alpha);
      },
      py::arg("K"), py::arg("omega"), py::arg("g"), py::arg("fixed_alpha"));

  m.def(
      "refine_fopdt",
      [](const FopdtEstimate& initial, const std::vector<LimitCycle>& cycles, const std::vector<bool>& biased,
         double fixed_alpha, int max_evaluations, int n_harmonics, bool use_dc, bool fixed_K) {
        FopdtRefineOptions o;
        o.fixed_alpha = fixed_alpha;
        o.fixed_K = fixed_K;
        o.max_evaluations = max_evaluations;
        o.n_harmonics = n_harmonics;
        o.use_dc = use_dc;
        return refine_fopdt(initial, cycles, biased, o);
      },
      py::arg("initial"), py::arg("cycles"), py::arg("biased"), py::arg("fixed_alpha"), py::arg("max_evaluations"),
      py::arg("n_harmonics"), py::arg("use_dc"), py::arg("fixed_K") = false);

  m.def(
      "fopdt_response",
      [](double K, double T, double alpha, double L, const Eigen::Ref<const Eigen::VectorXd>& omega) {
        Eigen::VectorXcd out(omega.size());
        for (Eigen::Index i = 0; i < omega.size(); ++i) out(i) = fopdt_response(K, T, alpha, L, omega(i));
        return out;
      },
      py::arg("K"), py::arg("T"), py::arg("alpha"), py::arg("L"), py::arg("omega"));
}
}  // namespace fracpp::bindings
