#include "fracpp/mimo/tf_matrix.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <utility>

#include "format.hpp"

namespace fracpp::mimo {

namespace {
using cd = std::complex<double>;

std::vector<std::string> checked_names(std::vector<std::string> names, std::size_t n, const char* what,
                                       const char* prefix) {
  if (names.empty()) {
    for (std::size_t k = 0; k < n; ++k) names.push_back(std::string(prefix) + "[" + std::to_string(k) + "]");
    return names;
  }
  if (names.size() != n) {
    throw std::invalid_argument(std::string(what) + " must have " + std::to_string(n) + " names, got " +
                                std::to_string(names.size()));
  }
  if (std::set<std::string>(names.begin(), names.end()).size() != n) {
    throw std::invalid_argument(std::string(what) + " names must be unique, got " + format_names(names));
  }
  return names;
}

// Largest exponent computed by repeated multiplication rather than exp(a log s).
constexpr int kMaxIntegerPower = 64;

int find_or_add(std::vector<double>& values, double x) {
  for (std::size_t k = 0; k < values.size(); ++k)
    if (values[k] == x) return static_cast<int>(k);
  values.push_back(x);
  return static_cast<int>(values.size()) - 1;
}

bool is_small_integer(double a) { return a >= 0.0 && a <= kMaxIntegerPower && a == std::floor(a); }

// Complex product and Smith's quotient written out: std::complex's operators call the
// Annex G helpers (__muldc3, __divdc3), which dominate the per-point cost.
inline cd mul(cd a, cd b) {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}

inline cd div(cd a, cd b) {
  if (std::abs(b.real()) >= std::abs(b.imag())) {
    const double r = b.imag() / b.real(), t = 1.0 / (b.real() + b.imag() * r);
    return {(a.real() + a.imag() * r) * t, (a.imag() - a.real() * r) * t};
  }
  const double r = b.real() / b.imag(), t = 1.0 / (b.real() * r + b.imag());
  return {(a.real() * r + a.imag()) * t, (a.imag() * r - a.real()) * t};
}
}  // namespace

std::string format_names(const std::vector<std::string>& names) {
  std::string out = "[";
  for (std::size_t k = 0; k < names.size(); ++k) out += (k ? ", '" : "'") + names[k] + "'";
  return out + "]";
}

TfMatrix::TfMatrix(Rows rows, std::vector<std::string> inputs, std::vector<std::string> outputs)
    : rows_(std::move(rows)) {
  if (rows_.empty() || rows_.front().empty())
    throw std::invalid_argument("elements must have at least one row and one column");
  const std::size_t ncols = rows_.front().size();
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    if (rows_[i].size() != ncols) {
      throw std::invalid_argument("dimension mismatch: row 0 has " + std::to_string(ncols) + " elements, row " +
                                  std::to_string(i) + " has " + std::to_string(rows_[i].size()));
    }
  }
  inputs_ = checked_names(std::move(inputs), ncols, "inputs", "u");
  outputs_ = checked_names(std::move(outputs), rows_.size(), "outputs", "y");
  build_plan();
}

TfMatrix TfMatrix::parse(const std::vector<std::vector<std::string>>& rows, std::vector<std::string> inputs,
                         std::vector<std::string> outputs) {
  Rows out;
  for (const auto& r : rows) {
    std::vector<Siso> row;
    for (const auto& text : r) row.emplace_back(Fotf::parse(text));
    out.push_back(std::move(row));
  }
  return TfMatrix(std::move(out), std::move(inputs), std::move(outputs));
}

void TfMatrix::build_plan() {
  exponents_.clear();
  delays_.clear();
  terms_.assign(rows_.size() * rows_.front().size(), {});
  max_integer_power_ = 0;
  auto add_poly = [&](const Eigen::VectorXd& c, const Eigen::VectorXd& e, std::vector<std::pair<int, double>>& out) {
    for (Eigen::Index k = 0; k < c.size(); ++k) {
      if (c(k) == 0.0) continue;
      out.emplace_back(find_or_add(exponents_, e(k)), c(k));
      if (is_small_integer(e(k))) max_integer_power_ = std::max(max_integer_power_, static_cast<int>(e(k)));
    }
  };
  auto add_fotf = [&](const Fotf& f, std::vector<Term>& out) {
    if (f.is_zero()) return;
    Term t;
    add_poly(f.num_coeffs(), f.num_exponents(), t.num);
    add_poly(f.den_coeffs(), f.den_exponents(), t.den);
    if (f.delay() != 0.0) t.delay = find_or_add(delays_, f.delay());
    out.push_back(std::move(t));
  };
  const std::size_t m = rows_.front().size();
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    for (std::size_t j = 0; j < m; ++j) {
      auto& out = terms_[i * m + j];
      if (const Fotf* f = std::get_if<Fotf>(&rows_[i][j])) {
        add_fotf(*f, out);
      } else {
        for (const Fotf& t : std::get<FotfSum>(rows_[i][j]).terms()) add_fotf(t, out);
      }
    }
  }
}

const Siso& TfMatrix::operator()(Eigen::Index i, Eigen::Index j) const {
  if (i < 0 || i >= noutputs() || j < 0 || j >= ninputs()) {
    throw std::out_of_range("index (" + std::to_string(i) + ", " + std::to_string(j) + ") outside the " +
                            std::to_string(noutputs()) + " x " + std::to_string(ninputs()) + " matrix");
  }
  return rows_[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
}

namespace {
Eigen::Index name_index(const std::vector<std::string>& names, const std::string& name, const char* what) {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return static_cast<Eigen::Index>(k);
  throw std::invalid_argument(std::string("unknown ") + what + " name '" + name + "'; known: " + format_names(names));
}
}  // namespace

Eigen::Index TfMatrix::input_index(const std::string& name) const { return name_index(inputs_, name, "input"); }
Eigen::Index TfMatrix::output_index(const std::string& name) const { return name_index(outputs_, name, "output"); }

TfMatrix TfMatrix::select(const std::vector<Eigen::Index>& outputs, const std::vector<Eigen::Index>& inputs) const {
  Rows rows;
  std::vector<std::string> in, out;
  for (Eigen::Index j : inputs) in.push_back(inputs_.at(static_cast<std::size_t>(j)));
  for (Eigen::Index i : outputs) {
    out.push_back(outputs_.at(static_cast<std::size_t>(i)));
    std::vector<Siso> row;
    for (Eigen::Index j : inputs) row.push_back((*this)(i, j));
    rows.push_back(std::move(row));
  }
  return TfMatrix(std::move(rows), std::move(in), std::move(out));
}

Eigen::MatrixXcd TfMatrix::evaluate(std::complex<double> s) const {
  const PointMatrix v = evaluate(Eigen::VectorXcd::Constant(1, s));
  return Eigen::Map<const Eigen::Matrix<cd, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(v.data(), noutputs(),
                                                                                              ninputs());
}

PointMatrix TfMatrix::evaluate(const Eigen::Ref<const Eigen::VectorXcd>& s) const {
  const std::size_t ne = exponents_.size();
  PointMatrix out(s.size(), static_cast<Eigen::Index>(terms_.size()));
  std::vector<cd> pw(ne), ipow(static_cast<std::size_t>(max_integer_power_) + 1), dl(delays_.size());
  for (Eigen::Index k = 0; k < s.size(); ++k) {
    const cd x = s(k);
    ipow[0] = 1.0;
    for (std::size_t p = 1; p < ipow.size(); ++p) ipow[p] = mul(ipow[p - 1], x);
    const bool origin = x == cd(0.0, 0.0);
    const cd logx = origin ? cd(0.0, 0.0) : std::log(x);
    for (std::size_t e = 0; e < ne; ++e) {
      const double a = exponents_[e];
      if (is_small_integer(a)) {
        pw[e] = ipow[static_cast<std::size_t>(a)];
      } else if (origin) {
        pw[e] = a > 0.0 ? cd(0.0, 0.0) : cd(std::numeric_limits<double>::infinity(), 0.0);
      } else {
        pw[e] = std::exp(a * logx);
      }
    }
    for (std::size_t d = 0; d < delays_.size(); ++d) dl[d] = std::exp(-delays_[d] * x);
    for (std::size_t el = 0; el < terms_.size(); ++el) {
      cd g = 0.0;
      for (const Term& t : terms_[el]) {
        cd num = 0.0, den = 0.0;
        for (const auto& [e, c] : t.num) num += c * pw[static_cast<std::size_t>(e)];
        for (const auto& [e, c] : t.den) den += c * pw[static_cast<std::size_t>(e)];
        cd v = div(num, den);
        if (t.delay >= 0) v = mul(v, dl[static_cast<std::size_t>(t.delay)]);
        g += v;
      }
      out(k, static_cast<Eigen::Index>(el)) = g;
    }
  }
  return out;
}

MatrixFrequencyResponse TfMatrix::frequency_response(const Eigen::Ref<const Eigen::VectorXd>& omega) const {
  if (omega.size() == 0 || !omega.allFinite() || (omega.array() < 0.0).any())
    throw std::invalid_argument("omega must be a non-empty array of finite frequencies >= 0");
  const Eigen::Index m = ninputs();
  MatrixFrequencyResponse r{omega, Eigen::MatrixXd::Zero(noutputs() * m, omega.size()),
                            Eigen::MatrixXd::Zero(noutputs() * m, omega.size())};
  for (Eigen::Index i = 0; i < noutputs(); ++i) {
    for (Eigen::Index j = 0; j < m; ++j) {
      const Siso& g = (*this)(i, j);
      if (is_zero(g)) continue;
      const FoFrequencyResponse f = fracpp::frequency_response(g, omega);
      r.magnitude.row(i * m + j) = f.magnitude.transpose();
      r.phase.row(i * m + j) = f.phase.transpose();
    }
  }
  return r;
}

Eigen::MatrixXd TfMatrix::dc_gain() const {
  Eigen::MatrixXd K(noutputs(), ninputs());
  for (Eigen::Index i = 0; i < noutputs(); ++i)
    for (Eigen::Index j = 0; j < ninputs(); ++j) K(i, j) = fracpp::dc_gain((*this)(i, j));
  return K;
}

namespace {
void require_same_shape(const TfMatrix& a, const TfMatrix& b) {
  if (a.noutputs() != b.noutputs() || a.ninputs() != b.ninputs()) {
    throw std::invalid_argument("dimension mismatch in sum: " + detail::py_shape(a.noutputs(), a.ninputs()) +
                                " and " + detail::py_shape(b.noutputs(), b.ninputs()));
  }
}

template <class F>
TfMatrix elementwise(const TfMatrix& a, F f) {
  TfMatrix::Rows rows;
  for (const auto& r : a.rows()) {
    std::vector<Siso> row;
    for (const Siso& g : r) row.push_back(f(g));
    rows.push_back(std::move(row));
  }
  return TfMatrix(std::move(rows), a.input_names(), a.output_names());
}
}  // namespace

TfMatrix TfMatrix::operator+(const TfMatrix& other) const {
  require_same_shape(*this, other);
  Rows rows = rows_;
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[i].size(); ++j) rows[i][j] = fracpp::add(rows_[i][j], other.rows_[i][j]);
  return TfMatrix(std::move(rows), inputs_, outputs_);
}

TfMatrix TfMatrix::operator-(const TfMatrix& other) const {
  require_same_shape(*this, other);
  return *this + (-other);
}

TfMatrix TfMatrix::operator-() const {
  return elementwise(*this, [](const Siso& g) { return negate(g); });
}

TfMatrix TfMatrix::operator*(const TfMatrix& other) const {
  if (ninputs() != other.noutputs()) {
    throw std::invalid_argument("dimension mismatch in product: " + detail::py_shape(noutputs(), ninputs()) + " @ " +
                                detail::py_shape(other.noutputs(), other.ninputs()) + " (ninputs " +
                                std::to_string(ninputs()) + " != noutputs " + std::to_string(other.noutputs()) + ")");
  }
  Rows rows;
  for (Eigen::Index i = 0; i < noutputs(); ++i) {
    std::vector<Siso> row;
    for (Eigen::Index j = 0; j < other.ninputs(); ++j) {
      Siso acc = Fotf::constant(0.0);
      for (Eigen::Index k = 0; k < ninputs(); ++k) acc = fracpp::add(acc, multiply((*this)(i, k), other(k, j)));
      row.push_back(std::move(acc));
    }
    rows.push_back(std::move(row));
  }
  return TfMatrix(std::move(rows), other.inputs_, outputs_);
}

TfMatrix TfMatrix::add(const Siso& g) const {
  return elementwise(*this, [&](const Siso& a) { return fracpp::add(a, g); });
}

TfMatrix TfMatrix::scale(const Siso& g) const {
  return elementwise(*this, [&](const Siso& a) { return multiply(a, g); });
}

std::string TfMatrix::to_string() const {
  std::string out = "TfMatrix " + std::to_string(noutputs()) + "x" + std::to_string(ninputs()) +
                    " inputs=" + format_names(inputs_) + " outputs=" + format_names(outputs_);
  for (Eigen::Index i = 0; i < noutputs(); ++i)
    for (Eigen::Index j = 0; j < ninputs(); ++j)
      out += "\n  [" + std::to_string(i) + ", " + std::to_string(j) + "] " + detail::element_string((*this)(i, j));
  return out;
}

}  // namespace fracpp::mimo
