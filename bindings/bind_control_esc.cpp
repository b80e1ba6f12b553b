#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <limits>
#include <string>
#include <vector>

#include "bind.hpp"
#include "fracpp/control/esc.hpp"
#include "fracpp/control/plasma.hpp"

namespace py = pybind11;

namespace fracpp::bindings {

namespace {

using namespace control;

Eigen::VectorXd run_block(SlidingModeEsc& b, const Eigen::Ref<const Eigen::VectorXd>& y) {
  Eigen::VectorXd out(y.size());
  b.run(y, out);
  return out;
}

Eigen::VectorXd run_block(SinusoidalEsc& b, const Eigen::Ref<const Eigen::VectorXd>& y) {
  Eigen::VectorXd out(y.size());
  b.run(y, out);
  return out;
}

std::vector<PlasmaRecipe> recipes_from(const Eigen::Ref<const Eigen::MatrixXd>& r) {
  if (r.cols() != 3) {
    throw std::invalid_argument("recipes must have shape (n, 3) (temperature, pressure, gas_flow), got (" +
                                std::to_string(r.rows()) + ", " + std::to_string(r.cols()) + ")");
  }
  std::vector<PlasmaRecipe> out(static_cast<std::size_t>(r.rows()));
  for (Eigen::Index i = 0; i < r.rows(); ++i) out[static_cast<std::size_t>(i)] = PlasmaRecipe{r(i, 0), r(i, 1), r(i, 2)};
  return out;
}

}  // namespace

void bind_control_esc(py::module_& m) {
  const double inf = std::numeric_limits<double>::infinity();

  py::class_<HeldFractionalIntegral>(
      m, "HeldFractionalIntegral",
      "Riemann-Liouville integral I^alpha of a signal held backward between samples, bounded memory (exact for a "
      "sign pattern switching at samples: the closed forms of dissertation eq. 4.44).")
      .def(py::init([](double dt, double alpha, double tol, Eigen::Index window, double horizon_steps) {
             HeldFractionalIntegralOptions o;
             o.dt = dt;
             o.alpha = alpha;
             o.tol = tol;
             o.window = window;
             o.horizon_steps = horizon_steps;
             return HeldFractionalIntegral(o);
           }),
           py::arg("dt"), py::arg("alpha"), py::arg("tol") = 1e-10, py::arg("window") = 16,
           py::arg("horizon_steps") = 1e9)
      .def("update", &HeldFractionalIntegral::update, py::arg("x"))
      .def("reset", &HeldFractionalIntegral::reset)
      .def_property_readonly("steps", &HeldFractionalIntegral::steps)
      .def_property_readonly("n_modes", &HeldFractionalIntegral::n_modes)
      .def_property_readonly("kernel_error", &HeldFractionalIntegral::kernel_error);

  const SlidingModeEscOptions sd;
  py::class_<SlidingModeEsc>(
      m, "SlidingModeEsc",
      "Fractional-order sliding-mode extremum seeking (maximum), dissertation eqs. 4.40-4.43 with rho of Theorem 9; "
      "q = 1 is the integer-order SM-ESC. update(y) takes y(t_n) and returns the next process input.")
      .def(py::init([](double dt, double q, double gamma0, double gamma1, double gamma2, double k_r1, double k_r2,
                       double y_r0, double y_r_max, double h_bar, double f_tilde, double varpi, double k_min,
                       double alpha, double alpha1, double u0, double u_min, double u_max, double tol,
                       Eigen::Index window, double horizon_steps) {
             SlidingModeEscOptions o;
             o.dt = dt;
             o.q = q;
             o.gamma0 = gamma0;
             o.gamma1 = gamma1;
             o.gamma2 = gamma2;
             o.k_r1 = k_r1;
             o.k_r2 = k_r2;
             o.y_r0 = y_r0;
             o.y_r_max = y_r_max;
             o.h_bar = h_bar;
             o.f_tilde = f_tilde;
             o.varpi = varpi;
             o.k_min = k_min;
             o.alpha = alpha;
             o.alpha1 = alpha1;
             o.u0 = u0;
             o.u_min = u_min;
             o.u_max = u_max;
             o.tol = tol;
             o.window = window;
             o.horizon_steps = horizon_steps;
             return SlidingModeEsc(o);
           }),
           py::arg("dt"), py::arg("q") = sd.q, py::arg("gamma0") = sd.gamma0, py::arg("gamma1") = sd.gamma1,
           py::arg("gamma2") = sd.gamma2, py::arg("k_r1") = sd.k_r1, py::arg("k_r2") = sd.k_r2,
           py::arg("y_r0") = sd.y_r0, py::arg("y_r_max") = inf, py::arg("h_bar") = sd.h_bar,
           py::arg("f_tilde") = sd.f_tilde, py::arg("varpi") = sd.varpi, py::arg("k_min") = sd.k_min,
           py::arg("alpha") = sd.alpha, py::arg("alpha1") = sd.alpha1, py::arg("u0") = sd.u0,
           py::arg("u_min") = -inf, py::arg("u_max") = inf, py::arg("tol") = sd.tol, py::arg("window") = sd.window,
           py::arg("horizon_steps") = sd.horizon_steps)
      .def("update", &SlidingModeEsc::update, py::arg("y"))
      .def("run", [](SlidingModeEsc& b, const Eigen::Ref<const Eigen::VectorXd>& y) { return run_block(b, y); },
           py::arg("measurement"))
      .def("reset", &SlidingModeEsc::reset)
      .def_property_readonly("output", &SlidingModeEsc::output)
      .def_property_readonly("time", &SlidingModeEsc::time)
      .def_property_readonly("reference", &SlidingModeEsc::reference)
      .def_property_readonly("error", &SlidingModeEsc::error)
      .def_property_readonly("fractional_term", &SlidingModeEsc::fractional_term)
      .def_property_readonly("tau", &SlidingModeEsc::tau)
      .def_property_readonly("rho", &SlidingModeEsc::rho)
      .def_property_readonly("velocity", &SlidingModeEsc::velocity)
      .def_property_readonly("steps", &SlidingModeEsc::steps)
      .def_property_readonly("n_modes", &SlidingModeEsc::n_modes)
      .def_property_readonly("dt", &SlidingModeEsc::dt)
      .def_property_readonly("q", [](const SlidingModeEsc& b) { return b.options().q; });

  const SinusoidalEscOptions so;
  py::class_<SinusoidalEsc>(m, "SinusoidalEsc",
                            "Classic sinusoidal (perturbation) extremum seeking: dither a sin(omega t), high-pass "
                            "washout omega_h, demodulation, low-pass omega_l, integrator gain k (> 0: maximum).")
      .def(py::init([](double dt, double a, double omega, double omega_h, double omega_l, double k, double phase,
                       double u0, double u_min, double u_max) {
             SinusoidalEscOptions o;
             o.dt = dt;
             o.a = a;
             o.omega = omega;
             o.omega_h = omega_h;
             o.omega_l = omega_l;
             o.k = k;
             o.phase = phase;
             o.u0 = u0;
             o.u_min = u_min;
             o.u_max = u_max;
             return SinusoidalEsc(o);
           }),
           py::arg("dt"), py::arg("a") = so.a, py::arg("omega") = so.omega, py::arg("omega_h") = so.omega_h,
           py::arg("omega_l") = so.omega_l, py::arg("k") = so.k, py::arg("phase") = so.phase, py::arg("u0") = so.u0,
           py::arg("u_min") = -inf, py::arg("u_max") = inf)
      .def("update", &SinusoidalEsc::update, py::arg("y"))
      .def("run", [](SinusoidalEsc& b, const Eigen::Ref<const Eigen::VectorXd>& y) { return run_block(b, y); },
           py::arg("measurement"))
      .def("reset", &SinusoidalEsc::reset)
      .def_property_readonly("output", &SinusoidalEsc::output)
      .def_property_readonly("estimate", &SinusoidalEsc::estimate)
      .def_property_readonly("gradient", &SinusoidalEsc::gradient)
      .def_property_readonly("steps", &SinusoidalEsc::steps)
      .def_property_readonly("dt", &SinusoidalEsc::dt);

  py::class_<EscResponse>(m, "EscResponse", "Samples of an ESC run: time, inputs u, outputs y; unpacks as t, u, y.")
      .def_readonly("time", &EscResponse::time)
      .def_readonly("inputs", &EscResponse::inputs)
      .def_readonly("outputs", &EscResponse::outputs)
      .def_readonly("success", &EscResponse::success)
      .def_readonly("message", &EscResponse::message)
      .def("__iter__", [](const EscResponse& r) {
        return py::iter(py::make_tuple(r.time, r.inputs, r.outputs));
      });
  m.def("run_esc", py::overload_cast<const std::function<double(double)>&, SlidingModeEsc&, Eigen::Index>(&run_esc),
        py::arg("process"), py::arg("esc"), py::arg("steps"));
  m.def("run_esc", py::overload_cast<const std::function<double(double)>&, SinusoidalEsc&, Eigen::Index>(&run_esc),
        py::arg("process"), py::arg("esc"), py::arg("steps"));

  const PlasmaCaseOptions po;
  py::class_<PlasmaCaseOptions>(m, "PlasmaCaseOptions",
                                "The plasma impedance-matching case of dissertation sec. 5.7 (capacitances in pF).")
      .def(py::init([](double dt, double c_initial, double c_min, double c_max, std::uint64_t seed,
                       const Eigen::VectorXd& actuator_num, const Eigen::VectorXd& actuator_den, double actuator_dt,
                       double temperature_amplitude, double temperature_period, double pressure_step,
                       double pressure_step_time, double gas_flow_noise, double noise_interval, double frequency,
                       double source_resistance, double forward_power, double inductance,
                       std::complex<double> nominal_impedance, double vacuum_capacitance, double temperature,
                       double pressure, double gas_flow, double temperature_exponent, double flow_exponent,
                       double pressure_exponent) {
             PlasmaCaseOptions o;
             o.dt = dt;
             o.c_initial = c_initial;
             o.c_min = c_min;
             o.c_max = c_max;
             o.seed = seed;
             o.actuator_num = actuator_num;
             o.actuator_den = actuator_den;
             o.actuator_dt = actuator_dt;
             o.drift = RecipeDrift{temperature_amplitude, temperature_period, pressure_step, pressure_step_time,
                                   gas_flow_noise, noise_interval};
             o.network = MatchingNetwork{frequency, source_resistance, forward_power, inductance};
             o.plasma.frequency = frequency;
             o.plasma.nominal_impedance = nominal_impedance;
             o.plasma.vacuum_capacitance = vacuum_capacitance;
             o.plasma.nominal = PlasmaRecipe{temperature, pressure, gas_flow};
             o.plasma.temperature_exponent = temperature_exponent;
             o.plasma.flow_exponent = flow_exponent;
             o.plasma.pressure_exponent = pressure_exponent;
             PlasmaMatchingCase check(o);  // validates
             return o;
           }),
           py::arg("dt") = po.dt, py::arg("c_initial") = po.c_initial, py::arg("c_min") = po.c_min,
           py::arg("c_max") = po.c_max, py::arg("seed") = po.seed, py::arg("actuator_num") = po.actuator_num,
           py::arg("actuator_den") = po.actuator_den, py::arg("actuator_dt") = po.actuator_dt,
           py::arg("temperature_amplitude") = po.drift.temperature_amplitude,
           py::arg("temperature_period") = po.drift.temperature_period,
           py::arg("pressure_step") = po.drift.pressure_step,
           py::arg("pressure_step_time") = po.drift.pressure_step_time,
           py::arg("gas_flow_noise") = po.drift.gas_flow_noise, py::arg("noise_interval") = po.drift.noise_interval,
           py::arg("frequency") = po.network.frequency, py::arg("source_resistance") = po.network.source_resistance,
           py::arg("forward_power") = po.network.forward_power, py::arg("inductance") = po.network.inductance,
           py::arg("nominal_impedance") = po.plasma.nominal_impedance,
           py::arg("vacuum_capacitance") = po.plasma.vacuum_capacitance,
           py::arg("temperature") = po.plasma.nominal.temperature, py::arg("pressure") = po.plasma.nominal.pressure,
           py::arg("gas_flow") = po.plasma.nominal.gas_flow,
           py::arg("temperature_exponent") = po.plasma.temperature_exponent,
           py::arg("flow_exponent") = po.plasma.flow_exponent,
           py::arg("pressure_exponent") = po.plasma.pressure_exponent)
      .def_readonly("dt", &PlasmaCaseOptions::dt)
      .def_readonly("c_initial", &PlasmaCaseOptions::c_initial)
      .def_readonly("c_min", &PlasmaCaseOptions::c_min)
      .def_readonly("c_max", &PlasmaCaseOptions::c_max)
      .def_readonly("seed", &PlasmaCaseOptions::seed)
      .def_readonly("actuator_num", &PlasmaCaseOptions::actuator_num)
      .def_readonly("actuator_den", &PlasmaCaseOptions::actuator_den)
      .def_readonly("actuator_dt", &PlasmaCaseOptions::actuator_dt)
      .def_property_readonly("forward_power", [](const PlasmaCaseOptions& o) { return o.network.forward_power; })
      .def_property_readonly("source_resistance",
                             [](const PlasmaCaseOptions& o) { return o.network.source_resistance; })
      .def_property_readonly("inductance", [](const PlasmaCaseOptions& o) { return o.network.inductance; })
      .def_property_readonly("frequency", [](const PlasmaCaseOptions& o) { return o.network.frequency; })
      .def_property_readonly("nominal_impedance",
                             [](const PlasmaCaseOptions& o) { return o.plasma.nominal_impedance; })
      .def_property_readonly("vacuum_capacitance",
                             [](const PlasmaCaseOptions& o) { return o.plasma.vacuum_capacitance; })
      .def("with_seed", [](const PlasmaCaseOptions& o, std::uint64_t seed) {
        PlasmaCaseOptions c = o;
        c.seed = seed;
        return c;
      }, py::arg("seed"));

  py::class_<MatchingOptimum>(m, "MatchingOptimum", "Capacitance (pF) of maximum load power and that power (W).")
      .def_readonly("capacitance", &MatchingOptimum::capacitance)
      .def_readonly("power", &MatchingOptimum::power);

  m.def("plasma_impedance",
        [](const PlasmaCaseOptions& o, double temperature, double pressure, double gas_flow) {
          return plasma_impedance(o.plasma, PlasmaRecipe{temperature, pressure, gas_flow});
        },
        py::arg("options"), py::arg("temperature"), py::arg("pressure"), py::arg("gas_flow"));
  m.def("matching_input_impedance",
        [](const PlasmaCaseOptions& o, double c, std::complex<double> zp) { return input_impedance(o.network, c, zp); },
        py::arg("options"), py::arg("capacitance"), py::arg("plasma"));
  m.def("matching_load_power",
        [](const PlasmaCaseOptions& o, double c, std::complex<double> zp) { return load_power(o.network, c, zp); },
        py::arg("options"), py::arg("capacitance"), py::arg("plasma"));
  m.def("matching_reflection",
        [](const PlasmaCaseOptions& o, double c, std::complex<double> zp) {
          return reflection_coefficient(o.network, c, zp);
        },
        py::arg("options"), py::arg("capacitance"), py::arg("plasma"));
  m.def("optimal_capacitance",
        [](const PlasmaCaseOptions& o, std::complex<double> zp) {
          return optimal_capacitance(o.network, zp, o.c_min, o.c_max);
        },
        py::arg("options"), py::arg("plasma"));
  m.def("plasma_power_sweep",
        [](const PlasmaCaseOptions& o, const Eigen::Ref<const Eigen::MatrixXd>& recipes,
           const Eigen::Ref<const Eigen::VectorXd>& c) {
          return plasma_power_sweep(o.plasma, o.network, recipes_from(recipes), c);
        },
        py::arg("options"), py::arg("recipes"), py::arg("capacitance"));

  py::class_<PlasmaMatchingCase>(m, "PlasmaMatchingCase",
                                 "The plasma matching case as a process: step(C command, pF) -> load power (W).")
      .def(py::init<const PlasmaCaseOptions&>(), py::arg("options"))
      .def("step", &PlasmaMatchingCase::step, py::arg("command"))
      .def("reset", &PlasmaMatchingCase::reset)
      .def_property_readonly("dt", &PlasmaMatchingCase::dt)
      .def_property_readonly("time", &PlasmaMatchingCase::time)
      .def_property_readonly("capacitance", &PlasmaMatchingCase::capacitance)
      .def_property_readonly("impedance", &PlasmaMatchingCase::impedance)
      .def_property_readonly("temperature", [](const PlasmaMatchingCase& c) { return c.recipe().temperature; })
      .def_property_readonly("pressure", [](const PlasmaMatchingCase& c) { return c.recipe().pressure; })
      .def_property_readonly("gas_flow", [](const PlasmaMatchingCase& c) { return c.recipe().gas_flow; });

  py::class_<PlasmaEscResult>(m, "PlasmaEscResult", "Samples of a closed loop of the plasma case and an ESC.")
      .def_readonly("time", &PlasmaEscResult::time)
      .def_readonly("command", &PlasmaEscResult::command)
      .def_readonly("capacitance", &PlasmaEscResult::capacitance)
      .def_readonly("load_power", &PlasmaEscResult::load_power)
      .def_readonly("reflected_power", &PlasmaEscResult::reflected_power)
      .def_readonly("reflection", &PlasmaEscResult::reflection)
      .def_readonly("optimum_power", &PlasmaEscResult::optimum_power)
      .def_readonly("optimum_capacitance", &PlasmaEscResult::optimum_capacitance)
      .def_readonly("temperature", &PlasmaEscResult::temperature)
      .def_readonly("pressure", &PlasmaEscResult::pressure)
      .def_readonly("gas_flow", &PlasmaEscResult::gas_flow)
      .def_readonly("success", &PlasmaEscResult::success)
      .def_readonly("message", &PlasmaEscResult::message);
  m.def("run_plasma_esc",
        [](const PlasmaCaseOptions& o, SlidingModeEsc& esc, double duration) {
          py::gil_scoped_release release;
          return run_plasma_esc(o, esc, duration);
        },
        py::arg("options"), py::arg("esc"), py::arg("duration"));
  m.def("run_plasma_esc",
        [](const PlasmaCaseOptions& o, SinusoidalEsc& esc, double duration) {
          py::gil_scoped_release release;
          return run_plasma_esc(o, esc, duration);
        },
        py::arg("options"), py::arg("esc"), py::arg("duration"));
}

}  // namespace fracpp::bindings
