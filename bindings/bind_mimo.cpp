#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

#include "bind.hpp"
#include "fracpp/mimo/decoupler.hpp"
#include "fracpp/mimo/rga.hpp"
#include "fracpp/mimo/tf_matrix.hpp"

namespace py = pybind11;

namespace fracpp::bindings {

namespace {
using mimo::TfMatrix;

// (n * m, k) row-major-by-element values as an (n, m, k) array.
template <class Scalar, class Matrix>
py::array_t<Scalar> element_cube(const Matrix& values, Eigen::Index n, Eigen::Index m) {
  const Eigen::Index k = values.cols();
  py::array_t<Scalar> out({n, m, k});
  auto a = out.template mutable_unchecked<3>();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < m; ++j)
      for (Eigen::Index c = 0; c < k; ++c) a(i, j, c) = values(i * m + j, c);
  return out;
}

// pybind11's std::variant caster needs a default-constructible first alternative; Fotf has none.
Siso to_siso(const py::handle& h, const char* what) {
  if (py::isinstance<Fotf>(h)) return h.cast<Fotf>();
  if (py::isinstance<FotfSum>(h)) return h.cast<FotfSum>();
  throw std::invalid_argument(std::string(what) + " must be a _core.Fotf or _core.FotfSum, got " +
                              std::string(py::str(py::type::of(h).attr("__name__"))));
}

py::object from_siso(const Siso& g) {
  return std::visit([](const auto& x) { return py::cast(x); }, g);
}

TfMatrix::Rows to_rows(const py::sequence& rows) {
  TfMatrix::Rows out;
  for (const py::handle r : rows) {
    std::vector<Siso> row;
    for (const py::handle x : py::reinterpret_borrow<py::sequence>(r)) row.push_back(to_siso(x, "element"));
    out.push_back(std::move(row));
  }
  return out;
}

py::list rows_list(const TfMatrix& P) {
  py::list out;
  for (const auto& r : P.rows()) {
    py::list row;
    for (const Siso& g : r) row.append(from_siso(g));
    out.append(row);
  }
  return out;
}

Eigen::VectorXcd points(const py::array_t<std::complex<double>, py::array::c_style | py::array::forcecast>& s) {
  if (s.ndim() != 1) throw std::invalid_argument("s must be a 1-D array of complex points, got " +
                                                 std::to_string(s.ndim()) + " dimensions");
  return Eigen::Map<const Eigen::VectorXcd>(s.data(), s.shape(0));
}
}  // namespace

void bind_mimo(py::module_& m) {
  py::class_<TfMatrix>(m, "TfMatrix", "n x m matrix of Fotf / FotfSum elements (private; use fracpp.TfMatrix).")
      .def(py::init([](const py::sequence& rows, std::vector<std::string> inputs, std::vector<std::string> outputs) {
             return TfMatrix(to_rows(rows), std::move(inputs), std::move(outputs));
           }),
           py::arg("rows"), py::arg("inputs") = std::vector<std::string>{},
           py::arg("outputs") = std::vector<std::string>{})
      .def_static("parse", &TfMatrix::parse, py::arg("rows"), py::arg("inputs") = std::vector<std::string>{},
                  py::arg("outputs") = std::vector<std::string>{})
      .def_property_readonly("noutputs", &TfMatrix::noutputs)
      .def_property_readonly("ninputs", &TfMatrix::ninputs)
      .def_property_readonly("input_names", &TfMatrix::input_names)
      .def_property_readonly("output_names", &TfMatrix::output_names)
      .def_property_readonly("rows", &rows_list)
      .def("element", [](const TfMatrix& P, Eigen::Index i, Eigen::Index j) { return from_siso(P(i, j)); }, py::arg("i"),
           py::arg("j"))
      .def("input_index", &TfMatrix::input_index, py::arg("name"))
      .def("output_index", &TfMatrix::output_index, py::arg("name"))
      .def("select", &TfMatrix::select, py::arg("outputs"), py::arg("inputs"))
      .def("evaluate",
           [](const TfMatrix& P, const py::array_t<std::complex<double>, py::array::c_style | py::array::forcecast>& s) {
             const Eigen::VectorXcd x = points(s);
             py::gil_scoped_release release;
             return P.evaluate(x);
           },
           py::arg("s"), "P at every point: (npoints, n * m), row k = P(s_k) row-major.")
      .def("frequency_response",
           [](const TfMatrix& P, const Eigen::Ref<const Eigen::VectorXd>& omega) {
             const mimo::MatrixFrequencyResponse r = P.frequency_response(omega);
             return py::make_tuple(element_cube<double>(r.magnitude, P.noutputs(), P.ninputs()),
                                   element_cube<double>(r.phase, P.noutputs(), P.ninputs()));
           },
           py::arg("omega"))
      .def("dc_gain", &TfMatrix::dc_gain)
      .def(py::self + py::self)
      .def(py::self - py::self)
      .def(-py::self)
      .def(py::self * py::self)
      .def("add", [](const TfMatrix& P, const py::object& g) { return P.add(to_siso(g, "element")); },
           py::arg("element"))
      .def("scale", [](const TfMatrix& P, const py::object& g) { return P.scale(to_siso(g, "element")); },
           py::arg("element"))
      .def("to_string", &TfMatrix::to_string);

  m.def("rga_gains", [](const Eigen::Ref<const Eigen::MatrixXd>& K) { return mimo::rga(Eigen::MatrixXd(K)); }, py::arg("gains"));
  m.def("rga_static", &mimo::static_rga, py::arg("sys"));
  m.def("rga_frequency", [](const TfMatrix& P, const Eigen::Ref<const Eigen::VectorXd>& omega) {
    const std::vector<Eigen::MatrixXcd> L = mimo::rga(P, omega);
    const Eigen::Index n = P.noutputs(), mm = P.ninputs();
    py::array_t<std::complex<double>> out({n, mm, static_cast<Eigen::Index>(L.size())});
    auto a = out.mutable_unchecked<3>();
    for (std::size_t k = 0; k < L.size(); ++k)
      for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < mm; ++j) a(i, j, static_cast<Eigen::Index>(k)) = L[k](i, j);
    return out;
  }, py::arg("sys"), py::arg("omega"));

  py::class_<mimo::RgaPairing>(m, "RgaPairing",
                               "pairs[k] = (output, input); lambdas their RGA elements; score = sum |lambda - 1|.")
      .def_readonly("pairs", &mimo::RgaPairing::pairs)
      .def_readonly("lambdas", &mimo::RgaPairing::lambdas)
      .def_readonly("score", &mimo::RgaPairing::score)
      .def_readonly("all_positive", &mimo::RgaPairing::all_positive)
      .def_readonly("message", &mimo::RgaPairing::message)
      .def("__repr__", [](const mimo::RgaPairing& r) {
        std::string pairs;
        for (const auto& [i, j] : r.pairs)
          pairs += (pairs.empty() ? "(" : ", (") + std::to_string(i) + ", " + std::to_string(j) + ")";
        return "RgaPairing(pairs=[" + pairs + "], score=" + std::to_string(r.score) +
               ", all_positive=" + (r.all_positive ? "True" : "False") + ", message='" + r.message + "')";
      });
  m.def("rga_pairing", [](const Eigen::Ref<const Eigen::MatrixXd>& L) { return mimo::rga_pairing(L); },
        py::arg("rga"));
  m.def("rga_pairing_system", [](const TfMatrix& P, std::optional<double> omega) {
    return mimo::rga_pairing(P, omega);
  }, py::arg("sys"), py::arg("omega") = py::none());

  py::enum_<mimo::DecouplerMethod>(m, "DecouplerMethod")
      .value("ideal", mimo::DecouplerMethod::ideal)
      .value("simplified", mimo::DecouplerMethod::simplified)
      .value("inverted", mimo::DecouplerMethod::inverted);

  py::class_<mimo::Decoupler>(m, "Decoupler", "Decoupler design result (private; use fracpp.Decoupler).")
      .def_readonly("method", &mimo::Decoupler::method)
      .def_readonly("D", &mimo::Decoupler::D)
      .def_readonly("decoupled", &mimo::Decoupler::decoupled)
      .def_readonly("direct", &mimo::Decoupler::direct)
      .def_readonly("feedback", &mimo::Decoupler::feedback)
      .def_readonly("proper", &mimo::Decoupler::proper)
      .def_readonly("causal", &mimo::Decoupler::causal)
      .def_readonly("exact", &mimo::Decoupler::exact)
      .def_readonly("message", &mimo::Decoupler::message)
      .def_readonly("artificial_delays", &mimo::Decoupler::artificial_delays)
      .def("evaluate",
           [](const mimo::Decoupler& d,
              const py::array_t<std::complex<double>, py::array::c_style | py::array::forcecast>& s) {
             const Eigen::VectorXcd x = points(s);
             return d.evaluate(x);
           },
           py::arg("s"));

  m.def("decoupler", [](const TfMatrix& P, const std::string& method, const py::object& target) {
    const mimo::DecouplerMethod how = mimo::parse_decoupler_method(method);
    std::optional<std::pair<Siso, Siso>> t;
    if (!target.is_none()) {
      const py::sequence pair = target.cast<py::sequence>();
      if (pair.size() != 2) throw std::invalid_argument("target must be a pair (T1, T2)");
      t.emplace(to_siso(pair[0], "target[0]"), to_siso(pair[1], "target[1]"));
    }
    return mimo::decoupler(P, how, t);
  }, py::arg("sys"), py::arg("method") = "simplified", py::arg("target") = py::none());
  m.def("simplified_decoupler", &mimo::simplified_decoupler, py::arg("sys"));
}
}  // namespace fracpp::bindings
