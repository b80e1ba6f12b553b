#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>

#include "bind.hpp"
#include "fracpp/lti/analysis.hpp"
#include "fracpp/lti/fotf.hpp"
#include "fracpp/lti/fotf_sum.hpp"
#include "fracpp/lti/roots.hpp"

namespace py = pybind11;

namespace fracpp::bindings {

namespace {
StabilityMethod parse_method(const std::string& m) {
  if (m == "auto") return StabilityMethod::automatic;
  if (m == "matignon") return StabilityMethod::matignon;
  if (m == "argument" || m == "argument principle") return StabilityMethod::argument_principle;
  throw std::invalid_argument("method must be 'auto', 'matignon' or 'argument', got '" + m + "'");
}

Eigen::VectorXcd preimages(const Eigen::Ref<const Eigen::VectorXcd>& sigma, double order) {
  std::vector<std::complex<double>> out;
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    const auto p = sheet_preimages(sigma(i), order);
    out.insert(out.end(), p.begin(), p.end());
  }
  return Eigen::Map<Eigen::VectorXcd>(out.data(), static_cast<Eigen::Index>(out.size()));
}
}  // namespace

void bind_lti(py::module_& m) {
  py::class_<Fotf>(m, "Fotf", "Fractional-order transfer function with delay (private; use fracpp.Fotf).")
      .def(py::init<const Eigen::Ref<const Eigen::VectorXd>&, const Eigen::Ref<const Eigen::VectorXd>&,
                    const Eigen::Ref<const Eigen::VectorXd>&, const Eigen::Ref<const Eigen::VectorXd>&, double>(),
           py::arg("num_coeffs"), py::arg("num_exponents"), py::arg("den_coeffs"), py::arg("den_exponents"),
           py::arg("delay") = 0.0)
      .def_static("parse", &Fotf::parse, py::arg("text"))
      .def_static("constant", &Fotf::constant, py::arg("gain"))
      .def_static("s", &Fotf::s)
      .def_property_readonly("num_coeffs", &Fotf::num_coeffs)
      .def_property_readonly("num_exponents", &Fotf::num_exponents)
      .def_property_readonly("den_coeffs", &Fotf::den_coeffs)
      .def_property_readonly("den_exponents", &Fotf::den_exponents)
      .def_property_readonly("delay", &Fotf::delay)
      .def("without_delay", &Fotf::without_delay)
      .def("with_delay", &Fotf::with_delay, py::arg("delay"))
      .def("evaluate", [](const Fotf& g, const Eigen::Ref<const Eigen::VectorXcd>& s) { return g.evaluate(s); },
           py::arg("s"))
      .def("is_proper", &Fotf::is_proper)
      .def("is_strictly_proper", &Fotf::is_strictly_proper)
      .def("relative_order", &Fotf::relative_order)
      .def("high_frequency_gain", &Fotf::high_frequency_gain)
      .def("dc_gain", &Fotf::dc_gain)
      .def("is_zero", &Fotf::is_zero)
      .def("pow", &Fotf::pow, py::arg("exponent"))
      .def("to_string", &Fotf::to_string)
      .def(-py::self)
      .def(py::self + py::self)
      .def(py::self - py::self)
      .def(py::self * py::self)
      .def(py::self / py::self);

  py::class_<FotfSum>(m, "FotfSum", "Exact sum of differently delayed Fotf terms (private; use fracpp.FotfSum).")
      .def(py::init<const std::vector<Fotf>&>(), py::arg("terms"))
      .def_property_readonly("terms", &FotfSum::terms)
      .def_property_readonly("delay", &FotfSum::delay)
      .def("without_delay", &FotfSum::without_delay)
      .def("evaluate", [](const FotfSum& g, const Eigen::Ref<const Eigen::VectorXcd>& s) { return g.evaluate(s); },
           py::arg("s"))
      .def("is_proper", &FotfSum::is_proper)
      .def(-py::self)
      .def(py::self + py::self)
      .def("add", [](const FotfSum& a, const Fotf& b) { return a + b; }, py::arg("other"))
      .def("mul", [](const FotfSum& a, const Fotf& b) { return a * b; }, py::arg("other"))
      .def("div", [](const FotfSum& a, const Fotf& b) { return a / b; }, py::arg("other"));
  m.def("fotf_delayed_sum", &delayed_sum, py::arg("a"), py::arg("b"));
  m.def("fotf_sum_frequency_response", [](const FotfSum& g, const Eigen::Ref<const Eigen::VectorXd>& omega) {
    const FoFrequencyResponse r = frequency_response(g, omega);
    return py::make_tuple(r.magnitude, r.phase);
  }, py::arg("sys"), py::arg("omega"));

  m.def("fotf_feedback", &feedback, py::arg("sys1"), py::arg("sys2"), py::arg("sign") = -1);

  m.def("fotf_frequency_response", [](const Fotf& g, const Eigen::Ref<const Eigen::VectorXd>& omega) {
    const FoFrequencyResponse r = frequency_response(g, omega);
    return py::make_tuple(r.magnitude, r.phase);
  }, py::arg("sys"), py::arg("omega"));

  py::enum_<StabilityMethod>(m, "StabilityMethod", "How stability() decides (fracpp.stability's method strings).")
      .value("automatic", StabilityMethod::automatic)
      .value("matignon", StabilityMethod::matignon)
      .value("argument_principle", StabilityMethod::argument_principle);
  py::enum_<RootMethod>(m, "RootMethod", "How first_sheet_roots found the roots.")
      .value("companion", RootMethod::companion)
      .value("search", RootMethod::search);

  py::class_<CommensurateOrder>(m, "CommensurateOrder", "Definition 3: exponents k / lambda_.")
      .def_readonly("commensurate", &CommensurateOrder::commensurate)
      .def_readonly("lambda_", &CommensurateOrder::lambda)
      .def_readonly("num_powers", &CommensurateOrder::num_powers)
      .def_readonly("den_powers", &CommensurateOrder::den_powers)
      .def_readonly("num_degree", &CommensurateOrder::num_degree)
      .def_readonly("den_degree", &CommensurateOrder::den_degree)
      .def_readonly("max_rounding", &CommensurateOrder::max_rounding);

  py::class_<FirstSheetRoots>(m, "FirstSheetRoots",
                              "Roots of sum a_j s^alpha_j; s, on_sheet, on_cut, error aligned (and w for companion).")
      .def_readonly("method", &FirstSheetRoots::method)
      .def_readonly("lambda_", &FirstSheetRoots::lambda)
      .def_readonly("w", &FirstSheetRoots::w)
      .def_readonly("s", &FirstSheetRoots::s)
      .def_readonly("on_sheet", &FirstSheetRoots::on_sheet)
      .def_readonly("on_cut", &FirstSheetRoots::on_cut)
      .def_readonly("error", &FirstSheetRoots::error)
      .def_readonly("max_error", &FirstSheetRoots::max_error)
      .def_readonly("message", &FirstSheetRoots::message)
      .def("first_sheet", &FirstSheetRoots::first_sheet);
  m.def("first_sheet_roots",
        [](const Eigen::Ref<const Eigen::VectorXd>& c, const Eigen::Ref<const Eigen::VectorXd>& e, int max_denominator,
           double tolerance, int max_degree, int lambda) {
          RootOptions o;
          o.max_denominator = max_denominator;
          o.tolerance = tolerance;
          o.max_degree = max_degree;
          o.lambda = lambda;
          return first_sheet_roots(c, e, o);
        },
        py::arg("coefficients"), py::arg("exponents"), py::arg("max_denominator") = 1000, py::arg("tolerance") = 1e-9,
        py::arg("max_degree") = kCompanionMaxDegree, py::arg("lambda_") = 0);
  m.def("sheet_preimages", &preimages, py::arg("sigma"), py::arg("order"),
        "First-sheet solutions s of s^order = sigma for each sigma, concatenated.");
  m.attr("COMPANION_MAX_DEGREE") = kCompanionMaxDegree;

  py::class_<FoRoots>(m, "FoRoots", "Poles or zeros of a commensurate Fotf in w = s^(1/lambda_).")
      .def_readonly("lambda_", &FoRoots::lambda)
      .def_readonly("method", &FoRoots::method)
      .def_readonly("w", &FoRoots::w)
      .def_readonly("first_sheet", &FoRoots::first_sheet)
      .def_readonly("s", &FoRoots::s)
      .def_readonly("max_error", &FoRoots::max_error);

  py::class_<StabilityResult>(m, "StabilityResult", "BIBO stability verdict.")
      .def_readonly("stable", &StabilityResult::stable)
      .def_readonly("margin_deg", &StabilityResult::margin_deg)
      .def_readonly("rhp_poles", &StabilityResult::rhp_poles)
      .def_readonly("method", &StabilityResult::method)
      .def_readonly("error", &StabilityResult::error)
      .def_readonly("message", &StabilityResult::message);

  py::class_<StabilityMargins>(m, "StabilityMargins", "Gain and phase margins of a loop.")
      .def_readonly("gain_margin", &StabilityMargins::gain_margin)
      .def_readonly("phase_margin_deg", &StabilityMargins::phase_margin_deg)
      .def_readonly("phase_crossover", &StabilityMargins::phase_crossover)
      .def_readonly("gain_crossover", &StabilityMargins::gain_crossover)
      .def_readonly("phase_crossovers", &StabilityMargins::phase_crossovers)
      .def_readonly("gain_crossovers", &StabilityMargins::gain_crossovers)
      .def_readonly("delay_margin", &StabilityMargins::delay_margin);

  py::class_<RootLocus>(m, "RootLocus", "Root locus of den(w) + K num(w) = 0.")
      .def_readonly("lambda_", &RootLocus::lambda)
      .def_readonly("gains", &RootLocus::gains)
      .def_readonly("w", &RootLocus::w)
      .def_readonly("s", &RootLocus::s)
      .def_property_readonly("on_first_sheet",
                             [](const RootLocus& r) { return Eigen::MatrixXi(r.on_first_sheet.cast<int>()); })
      .def_readonly("open_loop_poles_w", &RootLocus::open_loop_poles_w)
      .def_readonly("open_loop_zeros_w", &RootLocus::open_loop_zeros_w)
      .def_readonly("open_loop_poles_s", &RootLocus::open_loop_poles_s)
      .def_readonly("open_loop_zeros_s", &RootLocus::open_loop_zeros_s)
      .def_readonly("asymptote_centroid_w", &RootLocus::asymptote_centroid_w)
      .def_readonly("asymptote_angles_w", &RootLocus::asymptote_angles_w)
      .def_readonly("asymptote_angles_s", &RootLocus::asymptote_angles_s);

  m.def("fotf_commensurate_order", &commensurate_order, py::arg("sys"), py::arg("max_denominator") = 1000,
        py::arg("tolerance") = 1e-9);
  m.def("fotf_pole_roots", [](const Fotf& g) { return pole_roots(g); }, py::arg("sys"));
  m.def("fotf_zero_roots", [](const Fotf& g) { return zero_roots(g); }, py::arg("sys"));
  m.def("fotf_stability", [](const Fotf& g, const std::string& method) { return stability(g, parse_method(method)); },
        py::arg("sys"), py::arg("method") = "auto");
  m.def("fotf_stability_margins", &stability_margins, py::arg("sys"), py::arg("omega_min") = 1e-4,
        py::arg("omega_max") = 1e4, py::arg("points_per_decade") = 200, py::call_guard<py::gil_scoped_release>());
  m.def("fotf_root_locus",
        [](const Fotf& g, const Eigen::Ref<const Eigen::VectorXd>& gains, double max_step) {
          return root_locus(g, gains, max_step);
        },
        py::arg("sys"), py::arg("gains"), py::arg("max_step") = 0.05, py::call_guard<py::gil_scoped_release>());
}
}  // namespace fracpp::bindings
