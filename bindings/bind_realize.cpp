#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bind.hpp"
#include "fracpp/lti/element_filter.hpp"
#include "fracpp/common/validate.hpp"
#include "fracpp/mimo/decoupler.hpp"
#include "fracpp/mimo/decoupler_filter.hpp"

namespace py = pybind11;

namespace fracpp::bindings {

namespace {
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// omega_h = None selects the default 0.1 pi/dt (ElementFilterOptions' 0); an explicit value <= 0 is
// out of range rather than "default".
ElementFilterOptions make_options(double dt, double omega_b, std::optional<double> omega_h, int order,
                                  FractionalApprox method, int delay_order, int points) {
  ElementFilterOptions o;
  o.omega_b = omega_b;
  o.omega_h = omega_h ? *omega_h : 0.0;
  if (omega_h && !(*omega_h > 0.0)) {
    throw std::invalid_argument("need 0 < omega_b < omega_h <= pi/dt, got omega_b = " + detail::format_double(omega_b) +
                                ", omega_h = " + detail::format_double(*omega_h) + ", pi/dt = " +
                                detail::format_double(3.14159265358979323846 / dt));
  }
  o.order = order;
  o.method = method;
  o.delay_order = delay_order;
  o.points = points;
  return o;
}

// Stacks n x n responses at each omega into a (len(omega), n, n) complex array.
template <class F>
py::array_t<std::complex<double>> stacked(const mimo::DecouplerFilter& d, const Eigen::Ref<const Eigen::VectorXd>& w,
                                          F f) {
  const auto n = static_cast<py::ssize_t>(d.size());
  py::array_t<std::complex<double>> out({static_cast<py::ssize_t>(w.size()), n, n});
  auto a = out.mutable_unchecked<3>();
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    const Eigen::MatrixXcd m = f(w(k));
    for (py::ssize_t i = 0; i < n; ++i) {
      for (py::ssize_t j = 0; j < n; ++j) a(k, i, j) = m(i, j);
    }
  }
  return out;
}
}  // namespace

void bind_realize(py::module_& m) {
  py::enum_<FractionalApprox>(m, "FractionalApprox", "Approximation of each fractional power s^f.")
      .value("oustaloup", FractionalApprox::oustaloup)
      .value("cfe", FractionalApprox::cfe);

  py::class_<RealizedElement>(m, "RealizedElement", "A Fotf element realized as a discrete filter (dt).")
      .def_property_readonly("element", [](const RealizedElement& r) { return r.element; })
      .def_readonly("dt", &RealizedElement::dt)
      .def_readonly("omega_b", &RealizedElement::omega_b)
      .def_readonly("omega_h", &RealizedElement::omega_h)
      .def_readonly("prewarp_omega", &RealizedElement::prewarp_omega)
      .def_readonly("method", &RealizedElement::method)
      .def_property_readonly("zpk", [](const RealizedElement& r) { return r.zpk; })
      .def_readonly("sos", &RealizedElement::sos)
      .def_readonly("delay_samples", &RealizedElement::delay_samples)
      .def_readonly("delay_taps", &RealizedElement::delay_taps)
      .def_readonly("fractional_delay", &RealizedElement::fractional_delay)
      .def_readonly("omega", &RealizedElement::omega)
      .def_readonly("relative_error", &RealizedElement::relative_error)
      .def_readonly("relative_error_with_delay", &RealizedElement::relative_error_with_delay)
      .def_readonly("max_relative_error", &RealizedElement::max_relative_error)
      .def_readonly("max_relative_error_with_delay", &RealizedElement::max_relative_error_with_delay)
      .def("frequency_response", &RealizedElement::frequency_response, py::arg("omega"));

  m.def(
      "realize_element",
      [](const Fotf& g, double dt, double omega_b, std::optional<double> omega_h, int order, FractionalApprox method,
         int delay_order, int points) {
        return realize_element(g, dt, make_options(dt, omega_b, omega_h, order, method, delay_order, points));
      },
      py::arg("element"), py::arg("dt"), py::arg("omega_b") = 1e-3, py::arg("omega_h") = py::none(),
      py::arg("order") = 5, py::arg("method") = FractionalApprox::oustaloup, py::arg("delay_order") = 3,
      py::arg("points") = 200);
  m.def("lagrange_fractional_delay", &lagrange_fractional_delay, py::arg("delay"), py::arg("order"));

  py::class_<ElementFilter>(m, "ElementFilter", "Real-time filter of a RealizedElement.")
      .def(py::init<const RealizedElement&>(), py::arg("realized"))
      .def("reset", &ElementFilter::reset)
      .def("update", &ElementFilter::update, py::arg("x"))
      .def("run",
           [](ElementFilter& f, py::array_t<double, py::array::c_style | py::array::forcecast> x) {
             if (x.ndim() != 1) throw std::invalid_argument("x must be 1-D, got " + std::to_string(x.ndim()) + " dimensions");
             Eigen::VectorXd out(x.shape(0));
             const double* p = x.data();
             for (py::ssize_t k = 0; k < x.shape(0); ++k) {
               if (!std::isfinite(p[k])) throw std::invalid_argument("x must be finite, element " + std::to_string(k));
             }
             py::gil_scoped_release release;
             for (py::ssize_t k = 0; k < x.shape(0); ++k) out(k) = f.update(p[k]);
             return out;
           },
           py::arg("x"))
      .def_property_readonly("feedthrough", &ElementFilter::feedthrough)
      .def("free_response", &ElementFilter::free_response);

  py::enum_<mimo::DecouplerStructure>(m, "DecouplerStructure", "Series (u = D r) or inverted (figure 4.4).")
      .value("series", mimo::DecouplerStructure::series)
      .value("inverted", mimo::DecouplerStructure::inverted);

  py::class_<mimo::DecouplerFilterStatus>(m, "DecouplerFilterStatus", "Run-time record of a DecouplerFilter.")
      .def_readonly("success", &mimo::DecouplerFilterStatus::success)
      .def_readonly("samples", &mimo::DecouplerFilterStatus::samples)
      .def_readonly("saturated_samples", &mimo::DecouplerFilterStatus::saturated_samples)
      .def_readonly("unresolved_samples", &mimo::DecouplerFilterStatus::unresolved_samples)
      .def_readonly("message", &mimo::DecouplerFilterStatus::message);

  py::class_<mimo::DecouplerFilter>(m, "DecouplerFilter", "Real-time MIMO decoupler (private; use fracpp.DecouplerFilter).")
      .def(py::init([](mimo::DecouplerStructure structure, const std::vector<Fotf>& direct,
                       const std::vector<Fotf>& feedback, double dt, double omega_b, std::optional<double> omega_h,
                       int order, FractionalApprox method, int delay_order, int points,
                       std::optional<Eigen::VectorXd> lower, std::optional<Eigen::VectorXd> upper) {
             mimo::DecouplerFilterOptions o;
             o.element = make_options(dt, omega_b, omega_h, order, method, delay_order, points);
             if (lower) o.lower = *lower;
             if (upper) o.upper = *upper;
             return mimo::DecouplerFilter(structure, direct, feedback, dt, o);
           }),
           py::arg("structure"), py::arg("direct"), py::arg("feedback"), py::arg("dt"), py::arg("omega_b") = 1e-3,
           py::arg("omega_h") = py::none(), py::arg("order") = 5, py::arg("method") = FractionalApprox::oustaloup,
           py::arg("delay_order") = 3, py::arg("points") = 200, py::arg("lower") = py::none(),
           py::arg("upper") = py::none())
      .def_static(
          "from_design",
          [](const mimo::Decoupler& design, double dt, double omega_b, std::optional<double> omega_h, int order,
             FractionalApprox method, int delay_order, int points, std::optional<Eigen::VectorXd> lower,
             std::optional<Eigen::VectorXd> upper) {
            mimo::DecouplerFilterOptions o;
            o.element = make_options(dt, omega_b, omega_h, order, method, delay_order, points);
            if (lower) o.lower = *lower;
            if (upper) o.upper = *upper;
            return mimo::DecouplerFilter::from_design(design, dt, o);
          },
          py::arg("design"), py::arg("dt"), py::arg("omega_b") = 1e-3, py::arg("omega_h") = py::none(),
          py::arg("order") = 5, py::arg("method") = FractionalApprox::oustaloup, py::arg("delay_order") = 3,
          py::arg("points") = 200, py::arg("lower") = py::none(), py::arg("upper") = py::none(),
          "The block of a designed decoupler (mimo::DecouplerFilter::from_design).")
      .def_property_readonly("structure", &mimo::DecouplerFilter::structure)
      .def_property_readonly("size", &mimo::DecouplerFilter::size)
      .def_property_readonly("dt", &mimo::DecouplerFilter::dt)
      .def("reset", &mimo::DecouplerFilter::reset)
      .def("update",
           [](mimo::DecouplerFilter& d, const Eigen::Ref<const Eigen::VectorXd>& r) {
             if (r.size() != d.size()) {
               throw std::invalid_argument("r must have " + std::to_string(d.size()) + " references, got " +
                                           std::to_string(r.size()));
             }
             Eigen::VectorXd u(d.size());
             d.update(r, u);
             return u;
           },
           py::arg("r"))
      .def("run",
           [](mimo::DecouplerFilter& d, py::array_t<double, py::array::c_style | py::array::forcecast> r) {
             if (r.ndim() != 2 || r.shape(1) != d.size()) {
               throw std::invalid_argument("references must have shape (samples, " + std::to_string(d.size()) +
                                           "), got " + std::to_string(r.ndim()) + "-D");
             }
             RowMatrix u(r.shape(0), d.size());
             {
               py::gil_scoped_release release;
               d.run(r.data(), u.data(), static_cast<long long>(r.shape(0)));
             }
             return u;
           },
           py::arg("references"))
      .def("status", &mimo::DecouplerFilter::status)
      .def("direct_element", &mimo::DecouplerFilter::direct_element, py::arg("i"), py::arg("j"))
      .def("feedback_element", &mimo::DecouplerFilter::feedback_element, py::arg("i"), py::arg("j"))
      .def_property_readonly("omega", &mimo::DecouplerFilter::omega)
      .def_property_readonly("element_errors", &mimo::DecouplerFilter::element_errors)
      .def_property_readonly("feedback_errors", &mimo::DecouplerFilter::feedback_errors)
      .def_property_readonly("relative_error", &mimo::DecouplerFilter::relative_error)
      .def_property_readonly("max_relative_error", &mimo::DecouplerFilter::max_relative_error)
      .def("frequency_response",
           [](const mimo::DecouplerFilter& d, const Eigen::Ref<const Eigen::VectorXd>& w) {
             return stacked(d, w, [&](double x) { return d.frequency_response(x); });
           },
           py::arg("omega"))
      .def("exact_response",
           [](const mimo::DecouplerFilter& d, const Eigen::Ref<const Eigen::VectorXd>& w) {
             return stacked(d, w, [&](double x) { return d.exact_response(x); });
           },
           py::arg("omega"));
}

}  // namespace fracpp::bindings
