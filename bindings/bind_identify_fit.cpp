#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <string>

#include "bind.hpp"
#include "fracpp/identify/fit.hpp"
#include "fracpp/identify/nonlinear.hpp"
#include "fracpp/identify/pso.hpp"

namespace py = pybind11;

namespace fracpp::bindings {

namespace {

using namespace fracpp::identify;

PsoOptions pso_options(const py::dict& d) {
  PsoOptions o;
  for (auto item : d) {
    const std::string k = py::cast<std::string>(item.first);
    const py::handle v = item.second;
    if (k == "particles") o.particles = py::cast<int>(v);
    else if (k == "iterations") o.iterations = py::cast<int>(v);
    else if (k == "inertia") o.inertia = py::cast<double>(v);
    else if (k == "cognitive") o.cognitive = py::cast<double>(v);
    else if (k == "social") o.social = py::cast<double>(v);
    else if (k == "levy_index") o.levy_index = py::cast<double>(v);
    else if (k == "levy_scale") o.levy_scale = py::cast<double>(v);
    else if (k == "ftol_rel") o.ftol_rel = py::cast<double>(v);
    else if (k == "stall") o.stall = py::cast<int>(v);
    else if (k == "seed") o.seed = py::cast<std::uint64_t>(v);
    else throw std::invalid_argument("pso_options: unknown option '" + k + "'");
  }
  return o;
}

py::dict to_dict(const FitResult& r) {
  py::dict d;
  d["success"] = r.success;
  d["message"] = r.message;
  d["structure"] = structure_name(r.structure);
  d["names"] = r.names;
  d["params"] = r.params;
  d["cost"] = r.cost;
  d["sse"] = r.sse;
  d["aic"] = r.aic;
  d["nfev"] = r.nfev;
  d["time"] = r.time;
  d["fitted"] = r.fitted;
  d["scan_orders"] = r.scan_orders;
  d["scan_costs"] = r.scan_costs;
  return d;
}

}  // namespace

void bind_identify_fit(py::module_& m) {
  m.def(
      "fit_model",
      [](const std::string& structure, const Eigen::VectorXd& t, const Eigen::VectorXd& y, const Eigen::VectorXd& u,
         const std::string& method, const std::string& criterion, const std::string& optimizer,
         const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const Eigen::VectorXd& initial,
         const Eigen::MatrixXd& order_grid, bool polish, int max_evaluations, double xtol_rel,
         const py::dict& pso) {
        FitOptions o;
        o.method = method;
        o.criterion = parse_criterion(criterion);
        o.optimizer = optimizer;
        o.lower = lower;
        o.upper = upper;
        o.initial = initial;
        o.order_grid = order_grid;
        o.polish = polish;
        o.max_evaluations = max_evaluations;
        o.xtol_rel = xtol_rel;
        o.pso = pso_options(pso);
        const ModelStructure s = parse_structure(structure);
        FitResult r;
        {
          py::gil_scoped_release release;
          r = fit_model(s, t, y, u, o);
        }
        return to_dict(r);
      },
      py::arg("structure"), py::arg("t"), py::arg("y"), py::arg("u"), py::arg("method"), py::arg("criterion"),
      py::arg("optimizer"), py::arg("lower"), py::arg("upper"), py::arg("initial"), py::arg("order_grid"),
      py::arg("polish"), py::arg("max_evaluations"), py::arg("xtol_rel"), py::arg("pso"),
      "Fits a model structure to time-domain data; returns a dict (see fracpp.identify.fit_model).");
  m.def(
      "model_step_response",
      [](const std::string& s, const Eigen::VectorXd& p, const Eigen::VectorXd& t) {
        return model_step_response(parse_structure(s), p, t);
      },
      py::arg("structure"), py::arg("params"), py::arg("t"));
  m.def(
      "model_response",
      [](const std::string& s, const Eigen::VectorXd& p, double dt, Eigen::Index n, const Eigen::VectorXd& u) {
        return model_response(parse_structure(s), p, dt, n, u);
      },
      py::arg("structure"), py::arg("params"), py::arg("dt"), py::arg("n_samples"), py::arg("u"));
  m.def(
      "criterion_value",
      [](const std::string& c, const Eigen::VectorXd& r, double dt) { return criterion_value(parse_criterion(c), r, dt); },
      py::arg("criterion"), py::arg("residual"), py::arg("dt"));
  m.def("aic", &aic, py::arg("sse"), py::arg("n"), py::arg("k"));
  m.def(
      "physical_violation",
      [](const std::string& s, const Eigen::VectorXd& p) { return physical_violation(parse_structure(s), p); },
      py::arg("structure"), py::arg("params"));
  m.def(
      "parameter_names", [](const std::string& s) { return parameter_names(parse_structure(s)); },
      py::arg("structure"));
  m.def(
      "order_indices", [](const std::string& s) { return order_indices(parse_structure(s)); }, py::arg("structure"));
  m.def(
      "levy_pso",
      [](const std::function<double(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& lower,
         const Eigen::VectorXd& upper, const Eigen::VectorXd& initial, const py::dict& options) {
        const PsoResult r = levy_pso(f, lower, upper, initial, pso_options(options));
        py::dict d;
        d["x"] = r.x;
        d["cost"] = r.cost;
        d["evaluations"] = r.evaluations;
        d["iterations"] = r.iterations;
        d["success"] = r.success;
        d["message"] = r.message;
        return d;
      },
      py::arg("cost"), py::arg("lower"), py::arg("upper"), py::arg("initial"), py::arg("options"));
  m.def("mantegna_sigma", &mantegna_sigma, py::arg("index"));

  m.def("stair_input", &stair_input, py::arg("u_low"), py::arg("u_high"), py::arg("n_steps"), py::arg("hold"));
  m.def("gain_input", &gain_input, py::arg("kind"), py::arg("u_low"), py::arg("u_high"), py::arg("n_steps"),
        py::arg("hold"));
  m.def("prbs", &prbs, py::arg("n_bits"), py::arg("periods"), py::arg("hold"));
  m.def(
      "stair_levels",
      [](const Eigen::VectorXd& u, const Eigen::VectorXd& y, double tail) {
        const StairLevels s = stair_levels(u, y, tail);
        py::dict d;
        d["u"] = s.u;
        d["y"] = s.y;
        d["drift"] = s.drift;
        d["start"] = s.start;
        d["length"] = s.length;
        return d;
      },
      py::arg("u"), py::arg("y"), py::arg("tail_fraction"));
  py::class_<NonlinearGains>(m, "NonlinearGains", "Nonlinear gain tables (private; use fracpp.identify.nonlinear_gains).")
      .def(py::init<Eigen::VectorXd, Eigen::VectorXd>(), py::arg("u"), py::arg("y"))
      .def_property_readonly("u", &NonlinearGains::u)
      .def_property_readonly("y", &NonlinearGains::y)
      .def_property_readonly("relative", &NonlinearGains::relative)
      .def_property_readonly("absolute", &NonlinearGains::absolute)
      .def_property_readonly("potential", &NonlinearGains::potential)
      .def("relative_at_output", &NonlinearGains::relative_at_output)
      .def("relative_at_input", &NonlinearGains::relative_at_input)
      .def("absolute_at_input", &NonlinearGains::absolute_at_input)
      .def("potential_at_output", &NonlinearGains::potential_at_output)
      .def("potential_at_input", &NonlinearGains::potential_at_input)
      .def("static_output", py::overload_cast<const Eigen::Ref<const Eigen::VectorXd>&>(
                                &NonlinearGains::static_output, py::const_));
  m.def(
      "hammerstein_simulate",
      [](const Eigen::VectorXd& un, const Eigen::VectorXd& yn, double T, double alpha, double L,
         const Eigen::VectorXd& u, double dt) {
        HammersteinModel h;
        h.u_nodes = un;
        h.y_nodes = yn;
        h.T = T;
        h.alpha = alpha;
        h.L = L;
        return h.simulate(u, dt);
      },
      py::arg("u_nodes"), py::arg("y_nodes"), py::arg("T"), py::arg("alpha"), py::arg("L"), py::arg("u"),
      py::arg("dt"));
  m.def(
      "fit_hammerstein",
      [](const Eigen::VectorXd& t, const Eigen::VectorXd& u, const Eigen::VectorXd& y, const Eigen::VectorXd& nodes,
         const Eigen::VectorXd& alpha_grid, double T_min, double T_max, double L_max, int max_evaluations) {
        HammersteinOptions o;
        o.u_nodes = nodes;
        o.alpha_grid = alpha_grid;
        o.T_min = T_min;
        o.T_max = T_max;
        o.L_max = L_max;
        o.max_evaluations = max_evaluations;
        HammersteinFit r;
        {
          py::gil_scoped_release release;
          r = fit_hammerstein(t, u, y, o);
        }
        py::dict d;
        d["success"] = r.success;
        d["message"] = r.message;
        d["u_nodes"] = r.model.u_nodes;
        d["y_nodes"] = r.model.y_nodes;
        d["T"] = r.model.T;
        d["alpha"] = r.model.alpha;
        d["L"] = r.model.L;
        d["sse"] = r.sse;
        d["aic"] = r.aic;
        d["nfev"] = r.nfev;
        d["time"] = r.time;
        d["fitted"] = r.fitted;
        return d;
      },
      py::arg("t"), py::arg("u"), py::arg("y"), py::arg("u_nodes"), py::arg("alpha_grid"), py::arg("T_min"),
      py::arg("T_max"), py::arg("L_max"), py::arg("max_evaluations"));
  py::class_<ChuckHeater>(m, "ChuckHeater", "Chuck-heater process (private; use fracpp.identify.chuck_heater).")
      .def(py::init<double, double, double, double>(), py::arg("dt"), py::arg("u0"), py::arg("power_min"),
           py::arg("power_max"))
      .def("step", &ChuckHeater::step, py::arg("u"))
      .def("run", &ChuckHeater::run, py::arg("u"))
      .def("reset", &ChuckHeater::reset, py::arg("u0"))
      .def("power", &ChuckHeater::power, py::arg("u"))
      .def("static_output", &ChuckHeater::static_output, py::arg("u"))
      .def_property_readonly("dt", &ChuckHeater::dt)
      .def_property_readonly("time", &ChuckHeater::time)
      .def_property_readonly("output", &ChuckHeater::output);
}

}  // namespace fracpp::bindings
