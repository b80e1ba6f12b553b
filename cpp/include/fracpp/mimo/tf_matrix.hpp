#pragma once
/// \file
/// Transfer-function matrices of fractional-order elements (dissertation 4.2): P(s) with
/// P_ij(s) the element from input j to output i, each a Siso (a Fotf with its own delay, or an
/// exact FotfSum of differently delayed terms), with signal names.

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fracpp/lti/siso.hpp"

namespace fracpp::mimo {

/// Complex values at many points, one row per point and one column per element i * m + j
/// (row-major, so it reshapes to (npoints, n, m) without a copy).
using PointMatrix = Eigen::Matrix<std::complex<double>, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Magnitude and unwrapped phase (rad) of every element: row i * m + j, column k for omega(k).
struct MatrixFrequencyResponse {
  Eigen::VectorXd omega;
  Eigen::MatrixXd magnitude;
  Eigen::MatrixXd phase;
};

/// n x m matrix of Siso elements; P(s) maps the m inputs to the n outputs.
class TfMatrix {
 public:
  using Rows = std::vector<std::vector<Siso>>;

  /// `rows` are the n outputs, each with m elements (n, m >= 1, equal row lengths). Empty
  /// `inputs` / `outputs` give "u[k]" / "y[k]"; otherwise m (n) unique names. Throws
  /// std::invalid_argument.
  explicit TfMatrix(Rows rows, std::vector<std::string> inputs = {}, std::vector<std::string> outputs = {});
  /// Elements parsed by Fotf::parse, e.g. {{"12.8*exp(-s)/(16.7s+1)", "-18.9*exp(-3s)/(21s+1)"}, ...}.
  static TfMatrix parse(const std::vector<std::vector<std::string>>& rows, std::vector<std::string> inputs = {},
                        std::vector<std::string> outputs = {});

  Eigen::Index noutputs() const { return static_cast<Eigen::Index>(rows_.size()); }
  Eigen::Index ninputs() const { return static_cast<Eigen::Index>(rows_.front().size()); }
  const std::vector<std::string>& input_names() const { return inputs_; }
  const std::vector<std::string>& output_names() const { return outputs_; }
  const Rows& rows() const { return rows_; }

  /// Element P_ij (throws std::out_of_range for an index outside the matrix).
  const Siso& operator()(Eigen::Index i, Eigen::Index j) const;
  /// Index of a named input / output (std::invalid_argument naming the known names).
  Eigen::Index input_index(const std::string& name) const;
  Eigen::Index output_index(const std::string& name) const;
  /// The submatrix of the given outputs and inputs (in that order, names kept).
  TfMatrix select(const std::vector<Eigen::Index>& outputs, const std::vector<Eigen::Index>& inputs) const;

  /// P(s), n x m.
  Eigen::MatrixXcd evaluate(std::complex<double> s) const;
  /// P at every point s(k): row k holds P(s(k)) row-major. s^a is computed once per point and
  /// distinct exponent of the whole matrix (log s shared, integer powers by multiplication), and
  /// exp(-L s) once per distinct delay.
  PointMatrix evaluate(const Eigen::Ref<const Eigen::VectorXcd>& s) const;
  /// Magnitude and unwrapped phase of every element at omega (finite, >= 0, non-empty).
  MatrixFrequencyResponse frequency_response(const Eigen::Ref<const Eigen::VectorXd>& omega) const;
  /// lim_{s->0+} P_ij(s) (delays do not change it; +-inf for an integrating element).
  Eigen::MatrixXd dc_gain() const;

  TfMatrix operator+(const TfMatrix& other) const;
  TfMatrix operator-(const TfMatrix& other) const;
  TfMatrix operator-() const;
  /// Matrix product, the series connection: (P * D)(s) = P(s) D(s), D first.
  TfMatrix operator*(const TfMatrix& other) const;
  /// Every element plus g.
  TfMatrix add(const Siso& g) const;
  /// Every element times g (elementwise scaling).
  TfMatrix scale(const Siso& g) const;

  /// Header line "TfMatrix n x m inputs=[...] outputs=[...]" and one line per element.
  std::string to_string() const;

 private:
  void build_plan();

  Rows rows_;
  std::vector<std::string> inputs_;
  std::vector<std::string> outputs_;

  // Evaluation plan: every term of every element refers to shared exponents and delays.
  struct Term {
    std::vector<std::pair<int, double>> num;  // (exponent index, coefficient)
    std::vector<std::pair<int, double>> den;
    int delay = -1;  // index into delays_, -1 for none
  };
  std::vector<double> exponents_;
  std::vector<double> delays_;
  std::vector<std::vector<Term>> terms_;  // per element i * m + j; empty for an exact zero
  int max_integer_power_ = 0;
};

/// The Python-style list of names, "['u1', 'u2']", used in error messages.
std::string format_names(const std::vector<std::string>& names);

}  // namespace fracpp::mimo
