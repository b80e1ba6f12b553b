#include "fracpp/mimo/decoupler.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "format.hpp"

namespace fracpp::mimo {

namespace {
using cd = std::complex<double>;
constexpr double kDelayTol = 1e-12;

// Eq. 4.21 (corrected remark): v(L) = L for L > 0, else 0.
double v(double L) { return L > kDelayTol ? L : 0.0; }

Siso one() { return Fotf::constant(1.0); }
Siso zero() { return Fotf::constant(0.0); }
Siso delay_factor(double L) { return v(L) > 0.0 ? Siso(Fotf::constant(1.0).with_delay(v(L))) : one(); }

void check_fotf(const TfMatrix& P) {
  for (Eigen::Index i = 0; i < P.noutputs(); ++i) {
    for (Eigen::Index j = 0; j < P.ninputs(); ++j) {
      const std::string where = "[" + std::to_string(i) + ", " + std::to_string(j) + "]";
      if (!std::holds_alternative<Fotf>(P(i, j)))
        throw std::invalid_argument("decoupling needs Fotf elements; element " + where + " is FotfSum");
      if (i == j && is_zero(P(i, j)))
        throw std::invalid_argument("diagonal element " + where + " is zero; pair the loops differently");
    }
  }
}

void require_square(const TfMatrix& P) {
  if (P.noutputs() != P.ninputs()) {
    throw std::invalid_argument("decoupling needs a square process, got " + std::to_string(P.noutputs()) +
                                " outputs x " + std::to_string(P.ninputs()) + " inputs");
  }
}

double relative_order(const Siso& g) { return std::get<Fotf>(g).relative_order(); }

std::string improper_message(const std::string& name, const Siso& g) {
  return name + " = " + detail::element_string(g) + " is improper (relative order " +
         detail::py_g(relative_order(g), 3) + " < 0): it would need a fractional differentiator; condition eq. 4.16 fails";
}

std::string py_list(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t k = 0; k < items.size(); ++k) out += (k ? ", '" : "'") + items[k] + "'";
  return out + "]";
}

std::string py_dict(const std::map<std::string, double>& d) {
  std::string out = "{";
  for (const auto& [k, x] : d) out += (out.size() > 1 ? ", '" : "'") + k + "': " + detail::py_repr(x);
  return out + "}";
}

std::string py_matrix(const Eigen::MatrixXd& K) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < K.rows(); ++i) {
    out += i ? ", [" : "[";
    for (Eigen::Index j = 0; j < K.cols(); ++j) out += (j ? ", " : "") + detail::py_repr(K(i, j));
    out += "]";
  }
  return out + "]";
}

std::vector<std::string> improper_elements(const TfMatrix& D) {
  std::vector<std::string> bad;
  for (Eigen::Index i = 0; i < D.noutputs(); ++i)
    for (Eigen::Index j = 0; j < D.ninputs(); ++j)
      if (!is_zero(D(i, j)) && !is_proper(D(i, j)))
        bad.push_back("D[" + std::to_string(i) + "," + std::to_string(j) + "]");
  return bad;
}

// Points where the decoupling claims are checked numerically.
Eigen::VectorXcd axis_points(double lo, double hi, int n) {
  Eigen::VectorXcd s(n);
  for (int k = 0; k < n; ++k) s(k) = cd(0.0, std::pow(10.0, lo + (hi - lo) * k / (n - 1)));
  return s;
}

// Largest |det P(s)| / (|P11 P22| + |P12 P21|) over points on the imaginary axis and in the
// right half plane: 0 up to rounding when det P is identically zero.
double det_ratio(const TfMatrix& P) {
  Eigen::VectorXcd s(26);
  s << axis_points(-3, 3, 13), axis_points(-3, 3, 13).array() + cd(0.5, 0.0);
  const PointMatrix G = P.evaluate(s);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < s.size(); ++k) {
    const cd a = G(k, 0) * G(k, 3), b = G(k, 1) * G(k, 2);
    const double scale = std::abs(a) + std::abs(b);
    if (scale > 0.0 && std::isfinite(scale)) worst = std::max(worst, std::abs(a - b) / scale);
  }
  return worst;
}

Decoupler singular_process(DecouplerMethod method, double ratio) {
  Decoupler r;
  r.method = method;
  r.message = "P is singular: det P = P11 P22 - P12 P21 is identically zero (|det P(s)| <= " + detail::py_g(ratio, 2) +
              " of |P11 P22| + |P12 P21| at the test points), so P @ D = diag(P11 - P12 P21/P22, P22 - P12 "
              "P21/P11) = 0 and no decoupler gives two independent loops: the outputs cannot be set "
              "independently; choose other inputs or outputs";
  return r;
}

// Cofactor expansion along the first row (small n).
Siso determinant(const std::vector<std::vector<Siso>>& M) {
  const std::size_t n = M.size();
  if (n == 1) return M[0][0];
  Siso acc = zero();
  for (std::size_t j = 0; j < n; ++j) {
    if (is_zero(M[0][j])) continue;
    std::vector<std::vector<Siso>> minor;
    for (std::size_t r = 1; r < n; ++r) {
      std::vector<Siso> row;
      for (std::size_t c = 0; c < n; ++c)
        if (c != j) row.push_back(M[r][c]);
      minor.push_back(std::move(row));
    }
    const Siso term = multiply(M[0][j], determinant(minor));
    acc = add(acc, j % 2 == 0 ? term : negate(term));
  }
  return acc;
}

Eigen::MatrixXcd loop_solve(const Eigen::MatrixXcd& direct, const Eigen::MatrixXcd& feedback) {
  const Eigen::Index n = direct.rows();
  return (Eigen::MatrixXcd::Identity(n, n) - feedback).partialPivLu().solve(direct);
}
}  // namespace

DecouplerMethod parse_decoupler_method(const std::string& method) {
  if (method == "ideal") return DecouplerMethod::ideal;
  if (method == "simplified") return DecouplerMethod::simplified;
  if (method == "inverted") return DecouplerMethod::inverted;
  throw std::invalid_argument("method must be 'ideal', 'simplified' or 'inverted', got '" + method + "'");
}

std::string to_string(DecouplerMethod method) {
  switch (method) {
    case DecouplerMethod::ideal: return "ideal";
    case DecouplerMethod::simplified: return "simplified";
    case DecouplerMethod::inverted: return "inverted";
  }
  return "simplified";
}

Eigen::MatrixXcd Decoupler::evaluate(std::complex<double> s) const {
  if (method == DecouplerMethod::inverted && direct && feedback)
    return loop_solve(direct->evaluate(s), feedback->evaluate(s));
  if (!D) throw std::invalid_argument("no decoupler: " + message);
  return D->evaluate(s);
}

PointMatrix Decoupler::evaluate(const Eigen::Ref<const Eigen::VectorXcd>& s) const {
  if (method == DecouplerMethod::inverted && direct && feedback) {
    const PointMatrix Dd = direct->evaluate(s), Do = feedback->evaluate(s);
    const Eigen::Index n = direct->noutputs();
    PointMatrix out(s.size(), n * n);
    using Fixed = Eigen::Matrix<cd, 2, 2, Eigen::RowMajor>;
    for (Eigen::Index k = 0; k < s.size(); ++k) {
      if (n == 2) {  // closed-form 2 x 2 inverse, no allocation per point
        Eigen::Map<Fixed>(out.row(k).data()) =
            (Fixed::Identity() - Eigen::Map<const Fixed>(Do.row(k).data())).inverse() *
            Eigen::Map<const Fixed>(Dd.row(k).data());
        continue;
      }
      const Eigen::MatrixXcd x = loop_solve(Eigen::Map<const PointMatrix>(Dd.row(k).data(), n, n),
                                            Eigen::Map<const PointMatrix>(Do.row(k).data(), n, n));
      Eigen::Map<PointMatrix>(out.row(k).data(), n, n) = x;
    }
    return out;
  }
  if (!D) throw std::invalid_argument("no decoupler: " + message);
  return D->evaluate(s);
}

Decoupler decoupler(const TfMatrix& P, DecouplerMethod method, const std::optional<std::pair<Siso, Siso>>& target) {
  if (P.noutputs() != 2 || P.ninputs() != 2) {
    require_square(P);
    if (method != DecouplerMethod::simplified) {
      throw std::invalid_argument("method '" + to_string(method) +
                                  "' is for TITO (2x2) processes; use simplified_decoupler for n x n");
    }
    return simplified_decoupler(P);
  }
  check_fotf(P);
  const Siso &P11 = P(0, 0), &P12 = P(0, 1), &P21 = P(1, 0), &P22 = P(1, 1);
  const double L11 = delay(P11), L12 = delay(P12), L21 = delay(P21), L22 = delay(P22);
  const std::vector<std::string> &in = P.input_names(), &out = P.output_names();
  Decoupler r;
  r.method = method;
  if (method == DecouplerMethod::ideal) {
    const Eigen::MatrixXd K = P.dc_gain();
    if (K.allFinite() && std::abs(K.determinant()) <= 1e-12 * std::pow(K.cwiseAbs().maxCoeff(), 2)) {
      throw std::invalid_argument("the DC gain matrix " + py_matrix(K) +
                                  " of P is singular: the ideal decoupler P^-1 diag(P11, P22) (eq. 4.11) has "
                                  "infinite static gain");
    }
    const Siso T1 = target ? target->first : P11;
    const Siso T2 = target ? target->second : P22;
    const Siso det = subtract(multiply(P11, P22), multiply(P12, P21));
    if (std::holds_alternative<FotfSum>(det)) {
      r.message = "det P = P11 P22 - P12 P21 mixes delays " + detail::py_g(L11 + L22) + " and " +
                  detail::py_g(L12 + L21) +
                  ": a quasi-polynomial, so no finite FO ideal decoupler (eq. 4.11) exists; use "
                  "method='simplified' or 'inverted' with the delays of eq. 4.20";
      return r;
    }
    try {
      // eq. 4.11 generalised: D = P^-1 diag(T1, T2)
      r.D = TfMatrix({{divide(multiply(P22, T1), det), divide(negate(multiply(P12, T2)), det)},
                      {divide(negate(multiply(P21, T1)), det), divide(multiply(P11, T2), det)}},
                     in, in);
    } catch (const std::exception& e) {
      r.message = std::string("ideal decoupler not causal: ") + e.what();
      return r;
    }
    const std::vector<std::string> bad = improper_elements(*r.D);
    r.proper = bad.empty();
    r.causal = r.exact = true;
    r.message = r.proper ? "proper and causal" : "improper elements " + py_list(bad) + ": not realizable";
    r.decoupled = TfMatrix({{T1, zero()}, {zero(), T2}}, in, out);
    return r;
  }
  const double ratio = det_ratio(P);
  if (ratio <= 1e-10) return singular_process(method, ratio);
  // eq. 4.14 on the delay-free parts, then eqs. 4.18-4.20 for the delays
  const Siso d12 = negate(divide(without_delay(P12), without_delay(P11)));
  const Siso d21 = negate(divide(without_delay(P21), without_delay(P22)));
  const bool causal = L12 >= L11 - kDelayTol && L21 >= L22 - kDelayTol;
  std::vector<std::string> problems;
  if (!is_zero(d12) && !is_proper(d12)) problems.push_back(improper_message("D12 = -P12/P11", d12));
  if (!is_zero(d21) && !is_proper(d21)) problems.push_back(improper_message("D21 = -P21/P22", d21));
  std::string proper_msg;
  for (const auto& p : problems) proper_msg += (proper_msg.empty() ? "" : "; ") + p;
  if (problems.empty()) proper_msg = "proper";
  const Siso D12 = multiply(d12, delay_factor(L12 - L11));
  const Siso D21 = multiply(d21, delay_factor(L21 - L22));
  const Siso D11 = delay_factor(L22 - L21);
  const Siso D22 = delay_factor(L11 - L12);
  const std::map<std::string, double> art{
      {"D11", v(L22 - L21)}, {"D12", v(L12 - L11)}, {"D21", v(L21 - L22)}, {"D22", v(L11 - L12)}};
  const std::string delay_msg =
      causal ? ""
             : " non-causal -P12/P11 or -P21/P22 (L12 < L11 or L21 < L22) made causal with the artificial delays "
               "of eq. 4.20: " + py_dict(art) + ".";
  r.proper = problems.empty();
  r.causal = causal;
  if (method == DecouplerMethod::simplified) {
    r.D = TfMatrix({{D11, D12}, {D21, D22}}, in, in);
    // eq. 4.15 times the artificial delays: G11 = (P11 - P12 P21/P22) D11, G22 = (P22 - P12 P21/P11) D22
    const Siso G11 = add(multiply(P11, D11), multiply(P12, D21));
    const Siso G22 = add(multiply(P21, D12), multiply(P22, D22));
    r.decoupled = TfMatrix({{G11, zero()}, {zero(), G22}}, in, out);
    r.exact = true;
    r.message = proper_msg + (causal ? "; causal" : ";" + delay_msg);
    r.artificial_delays = art;
    return r;
  }
  // inverted (figure 4.4): u = r + feedback u with feedback = [[0, D12], [D21, 0]].
  r.direct = TfMatrix({{one(), zero()}, {zero(), one()}}, in, in);
  r.feedback = TfMatrix({{zero(), D12}, {D21, zero()}}, in, in);
  r.artificial_delays = {{"D12", art.at("D12")}, {"D21", art.at("D21")}};
  if (causal) {
    r.decoupled = TfMatrix({{P11, zero()}, {zero(), P22}}, in, out);
    r.exact = true;
    const Siso den = subtract(one(), multiply(D12, D21));
    if (std::holds_alternative<Fotf>(den)) {
      r.D = TfMatrix({{divide(one(), den), divide(D12, den)}, {divide(D21, den), divide(one(), den)}}, in, in);
    }
    r.message = proper_msg + "; causal: P @ D = diag(P11, P22) exactly";
    return r;
  }
  // (I - feedback) D = direct and P D diagonal force feedback_12 = -P12/P11 and feedback_21 =
  // -P21/P22 for every diagonal direct path: a delayed feedback element cannot decouple.
  const Eigen::VectorXcd s = axis_points(-3, 2, 1000);
  const PointMatrix Pv = P.evaluate(s), Dv = r.evaluate(s);
  double off = 0.0, scale = 0.0;
  for (Eigen::Index k = 0; k < s.size(); ++k) {
    const Eigen::Matrix2cd PD = Eigen::Map<const Eigen::Matrix<cd, 2, 2, Eigen::RowMajor>>(Pv.row(k).data()) *
                                Eigen::Map<const Eigen::Matrix<cd, 2, 2, Eigen::RowMajor>>(Dv.row(k).data());
    off = std::max({off, std::abs(PD(0, 1)), std::abs(PD(1, 0))});
    scale = std::max(scale, Pv.row(k).cwiseAbs().maxCoeff());
  }
  r.message = proper_msg + "; non-causal: -P12/P11 or -P21/P22 would need a prediction (L12 < L11 or L21 < L22). " +
              "In the inverted structure (figure 4.4) the feedback elements must equal -P12/P11 and -P21/P22 "
              "whatever the direct path, so the artificial delays of eq. 4.20 cannot make it causal: with " +
              py_dict(r.artificial_delays) +
              " in the feedback path P @ D is not even approximately diagonal (largest |off-diagonal of "
              "P(jw) D(jw)| = " + detail::py_g(off, 3) + ", largest |P_ij(jw)| " + detail::py_g(scale, 3) +
              ", w in [1e-3, 1e2] rad/s). Refused: use method='simplified', which decouples exactly with the "
              "artificial delays of eq. 4.20";
  return r;
}

Decoupler simplified_decoupler(const TfMatrix& P) {
  require_square(P);
  check_fotf(P);
  const Eigen::Index n = P.noutputs();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (delay(P(i, j)) > kDelayTol) {
        throw std::invalid_argument(
            "simplified_decoupler handles delay-free n x n elements; for TITO processes with delay use "
            "decoupler(P, 'simplified') (eq. 4.20)");
      }
  const auto& M = P.rows();
  const auto un = static_cast<std::size_t>(n);
  auto cofactor = [&](std::size_t i, std::size_t j) {
    Siso c = one();
    if (un > 1) {
      std::vector<std::vector<Siso>> minor;
      for (std::size_t r = 0; r < un; ++r) {
        if (r == i) continue;
        std::vector<Siso> row;
        for (std::size_t k = 0; k < un; ++k)
          if (k != j) row.push_back(M[r][k]);
        minor.push_back(std::move(row));
      }
      c = determinant(minor);
    }
    return (i + j) % 2 == 0 ? c : negate(c);
  };
  std::vector<std::vector<Siso>> C(un);
  for (std::size_t i = 0; i < un; ++i)
    for (std::size_t j = 0; j < un; ++j) C[i].push_back(cofactor(i, j));
  for (std::size_t j = 0; j < un; ++j) {
    if (is_zero(C[j][j])) {
      const std::string jj = std::to_string(j);
      throw std::invalid_argument("cofactor C[" + jj + "," + jj + "] is zero: (P^-1)_" + jj + jj +
                                  " = 0, no simplified decoupler");
    }
  }
  const Eigen::MatrixXd K = P.dc_gain();
  if (std::abs(K.determinant()) < 1e-12 * std::pow(std::max(1.0, K.cwiseAbs().maxCoeff()), static_cast<double>(n)))
    throw std::invalid_argument("the DC gain matrix of P is singular; no decoupler by inversion");
  TfMatrix::Rows rows(un), diag(un);
  for (std::size_t i = 0; i < un; ++i)
    for (std::size_t j = 0; j < un; ++j)
      rows[i].push_back(i == j ? one() : (is_zero(C[j][i]) ? zero() : divide(C[j][i], C[j][j])));
  const Siso det = determinant(M);
  for (std::size_t i = 0; i < un; ++i)
    for (std::size_t j = 0; j < un; ++j) diag[i].push_back(i == j ? divide(det, C[j][j]) : zero());
  Decoupler r;
  r.method = DecouplerMethod::simplified;
  r.D = TfMatrix(std::move(rows), P.input_names(), P.input_names());
  r.decoupled = TfMatrix(std::move(diag), P.input_names(), P.output_names());
  const std::vector<std::string> bad = improper_elements(*r.D);
  r.proper = bad.empty();
  r.causal = true;
  r.message = r.proper ? "proper" : "improper elements " + py_list(bad) + ": not realizable (cf. eq. 4.16)";
  // The Fotf algebra multiplies out numerators and denominators; verify the result numerically
  // against the inverse of P(s) so that lost precision is reported, not hidden.
  const Eigen::VectorXcd s = axis_points(-3, 3, 13);
  const PointMatrix Pv = P.evaluate(s), Dv = r.D->evaluate(s);
  double dev = 0.0, ref = 0.0;
  for (Eigen::Index k = 0; k < s.size(); ++k) {
    const Eigen::MatrixXcd Pi = Eigen::Map<const PointMatrix>(Pv.row(k).data(), n, n).partialPivLu().inverse();
    const Eigen::MatrixXcd Dk = Eigen::Map<const PointMatrix>(Dv.row(k).data(), n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        const cd want = Pi(i, j) / Pi(j, j);
        dev = std::max(dev, std::abs(Dk(i, j) - want));
        ref = std::max(ref, std::abs(want));
      }
    }
  }
  dev /= std::max(1.0, ref);
  r.exact = dev <= 1e-8;
  if (!r.exact) {
    r.message += "; the Fotf elements deviate from P(s)^-1 by " + detail::py_g(dev, 2) +
                 " (relative) at test points on the imaginary axis: precision lost in the multiplied-out polynomials";
  }
  return r;
}

}  // namespace fracpp::mimo
