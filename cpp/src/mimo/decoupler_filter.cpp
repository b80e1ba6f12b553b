#include "fracpp/mimo/decoupler_filter.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>
#include <variant>

#include <Eigen/SVD>

#include "fracpp/common/validate.hpp"

namespace fracpp::mimo {

namespace {

int side_of(std::size_t count, const char* name) {
  const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(count))));
  if (count == 0 || static_cast<std::size_t>(n) * static_cast<std::size_t>(n) != count) {
    throw std::invalid_argument(std::string(name) + " must hold n x n elements (row-major), got " +
                                std::to_string(count));
  }
  return n;
}

std::string element_name(const char* matrix, int i, int j) {
  return std::string(matrix) + "[" + std::to_string(i) + "," + std::to_string(j) + "]";
}

RealizedElement realize_named(const Fotf& g, double dt, const ElementFilterOptions& o, const std::string& name) {
  try {
    return realize_element(g, dt, o);
  } catch (const std::domain_error& e) {
    throw std::domain_error(name + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(name + ": " + e.what());
  }
}

std::complex<double> response_at(const RealizedElement& e, double w) {
  Eigen::VectorXd omega(1);
  omega(0) = w;
  return e.frequency_response(omega)(0);
}

double spectral_norm(const Eigen::MatrixXcd& m) {
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(m).singularValues()(0);
}

}  // namespace

DecouplerFilter::DecouplerFilter(DecouplerStructure structure, const std::vector<Fotf>& direct,
                                 const std::vector<Fotf>& feedback, double dt, const DecouplerFilterOptions& options)
    : structure_(structure), dt_(dt) {
  require_positive(dt, "dt");
  const bool inverted = structure == DecouplerStructure::inverted;
  n_ = side_of(direct.size(), inverted ? "direct" : "D");
  const auto n = static_cast<std::size_t>(n_);
  if (inverted) {
    if (feedback.size() != direct.size()) {
      throw std::invalid_argument("feedback must hold n x n = " + std::to_string(direct.size()) +
                                  " elements like direct, got " + std::to_string(feedback.size()));
    }
    for (int i = 0; i < n_; ++i) {
      if (!feedback[static_cast<std::size_t>(i) * n + static_cast<std::size_t>(i)].is_zero()) {
        throw std::invalid_argument("feedback diagonal " + element_name("F", i, i) +
                                    " must be zero: u_i is fed back only to the other inputs");
      }
    }
  } else if (!feedback.empty()) {
    throw std::invalid_argument("feedback must be empty for the series structure, got " +
                                std::to_string(feedback.size()) + " elements");
  }
  auto limits = [&](const Eigen::VectorXd& v, double fill, const char* name) {
    if (v.size() == 0) return std::vector<double>(n, fill);
    if (v.size() != n_) {
      throw std::invalid_argument(std::string(name) + " must have one limit per input (" + std::to_string(n_) +
                                  "), got " + std::to_string(v.size()));
    }
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (std::isnan(v(i))) throw std::invalid_argument(std::string(name) + " must not be NaN");
    }
    return std::vector<double>(v.data(), v.data() + v.size());
  };
  const double inf = std::numeric_limits<double>::infinity();
  lower_ = limits(options.lower, -inf, "lower");
  upper_ = limits(options.upper, inf, "upper");
  for (std::size_t i = 0; i < n; ++i) {
    if (lower_[i] > upper_[i]) {
      throw std::invalid_argument("lower must be <= upper, got lower[" + std::to_string(i) + "] = " +
                                  detail::format_double(lower_[i]) + " > upper = " + detail::format_double(upper_[i]));
    }
    if (std::isfinite(lower_[i]) || std::isfinite(upper_[i])) limited_ = true;
  }

  const char* dname = inverted ? "Dd" : "D";
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      const std::size_t k = static_cast<std::size_t>(i) * n + static_cast<std::size_t>(j);
      direct_realized_.push_back(realize_named(direct[k], dt, options.element, element_name(dname, i, j)));
      direct_.emplace_back(direct_realized_.back());
      direct_active_.push_back(direct[k].is_zero() ? 0 : 1);
      if (inverted) {
        feedback_realized_.push_back(realize_named(feedback[k], dt, options.element, element_name("F", i, j)));
        feedback_.emplace_back(feedback_realized_.back());
        feedback_active_.push_back(feedback[k].is_zero() ? 0 : 1);
      }
    }
  }
  omega_ = direct_realized_.front().omega;

  fd_.assign(n * n, 0.0);
  inverse_.assign(n * n, 0.0);
  if (inverted) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n_, n_);
    for (std::size_t k = 0; k < n * n; ++k) {
      fd_[k] = feedback_[k].feedthrough();
      if (fd_[k] != 0.0) algebraic_ = true;
      a(static_cast<Eigen::Index>(k / n), static_cast<Eigen::Index>(k % n)) -= fd_[k];
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
    if (!lu.isInvertible() || std::abs(lu.determinant()) < 1e-12) {
      throw std::domain_error("the inverted decoupler's algebraic loop is singular: det(I - Fd) = " +
                              detail::format_double(lu.determinant()) +
                              " for the feedthrough Fd of the feedback elements");
    }
    const Eigen::MatrixXd inv = lu.inverse();
    for (std::size_t k = 0; k < n * n; ++k) {
      inverse_[k] = inv(static_cast<Eigen::Index>(k / n), static_cast<Eigen::Index>(k % n));
    }
  }
  b_.assign(n, 0.0);
  v_.assign(n, 0.0);
  work_.assign(n * (n + 1), 0.0);
  set_.assign(n, 0);
  index_.assign(n, 0);

  relative_error_.resize(omega_.size());
  for (Eigen::Index k = 0; k < omega_.size(); ++k) {
    const Eigen::MatrixXcd exact = exact_response(omega_(k));
    const double scale = spectral_norm(exact);
    const double err = spectral_norm(frequency_response(omega_(k)) - exact);
    relative_error_(k) = scale > 0.0 ? err / scale : err;
  }
  max_relative_error_ = relative_error_.size() ? relative_error_.maxCoeff() : 0.0;
}

namespace {
std::vector<Fotf> fotf_elements(const TfMatrix& M, const char* name) {
  std::vector<Fotf> out;
  for (Eigen::Index i = 0; i < M.noutputs(); ++i) {
    for (Eigen::Index j = 0; j < M.ninputs(); ++j) {
      const Fotf* g = std::get_if<Fotf>(&M(i, j));
      if (g == nullptr) {
        throw std::invalid_argument(std::string(name) + "[" + std::to_string(i) + "," + std::to_string(j) +
                                    "] is a sum of differently delayed terms; realize its terms separately");
      }
      out.push_back(*g);
    }
  }
  return out;
}
}  // namespace

DecouplerFilter DecouplerFilter::from_design(const Decoupler& design, double dt, const DecouplerFilterOptions& options) {
  const bool inverted = design.method == DecouplerMethod::inverted;
  if (!design.exact || (inverted ? !(design.direct && design.feedback) : !design.D)) {
    throw std::domain_error("the " + to_string(design.method) + " design has no realizable decoupler: " +
                            design.message);
  }
  if (inverted) {
    return DecouplerFilter(DecouplerStructure::inverted, fotf_elements(*design.direct, "direct"),
                           fotf_elements(*design.feedback, "feedback"), dt, options);
  }
  return series(fotf_elements(*design.D, "D"), dt, options);
}

DecouplerFilter DecouplerFilter::series(const std::vector<Fotf>& D, double dt, const DecouplerFilterOptions& options) {
  return DecouplerFilter(DecouplerStructure::series, D, {}, dt, options);
}

DecouplerFilter DecouplerFilter::inverted(const std::vector<Fotf>& feedback, double dt,
                                          const DecouplerFilterOptions& options) {
  const int n = side_of(feedback.size(), "feedback");
  std::vector<Fotf> direct;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) direct.push_back(Fotf::constant(i == j ? 1.0 : 0.0));
  }
  return DecouplerFilter(DecouplerStructure::inverted, direct, feedback, dt, options);
}

void DecouplerFilter::reset() {
  for (auto& f : direct_) f.reset();
  for (auto& f : feedback_) f.reset();
  std::fill(set_.begin(), set_.end(), 0);
  samples_ = saturated_ = unresolved_ = 0;
}

// Solves (I - Fd)_FF u_F = b_F + Fd_FS u_S for the free inputs F (set_ == 0), the others held at
// their limits, by Gaussian elimination with partial pivoting in work_. False if singular.
bool DecouplerFilter::solve_free(double* u) {
  const std::size_t n = static_cast<std::size_t>(n_);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (set_[i] == 0) {
      index_[m++] = static_cast<int>(i);
    } else {
      u[i] = set_[i] > 0 ? upper_[i] : lower_[i];
    }
  }
  if (m == 0) return true;
  const std::size_t w = m + 1;
  for (std::size_t r = 0; r < m; ++r) {
    const auto i = static_cast<std::size_t>(index_[r]);
    double rhs = b_[i];
    for (std::size_t j = 0; j < n; ++j) {
      if (set_[j] != 0) rhs += fd_[i * n + j] * u[j];
    }
    for (std::size_t c = 0; c < m; ++c) {
      const auto j = static_cast<std::size_t>(index_[c]);
      work_[r * w + c] = (i == j ? 1.0 : 0.0) - fd_[i * n + j];
    }
    work_[r * w + m] = rhs;
  }
  for (std::size_t c = 0; c < m; ++c) {
    std::size_t p = c;
    for (std::size_t r = c + 1; r < m; ++r) {
      if (std::abs(work_[r * w + c]) > std::abs(work_[p * w + c])) p = r;
    }
    if (std::abs(work_[p * w + c]) < 1e-14) return false;
    if (p != c) {
      for (std::size_t k = 0; k < w; ++k) std::swap(work_[p * w + k], work_[c * w + k]);
    }
    for (std::size_t r = c + 1; r < m; ++r) {
      const double f = work_[r * w + c] / work_[c * w + c];
      for (std::size_t k = c; k < w; ++k) work_[r * w + k] -= f * work_[c * w + k];
    }
  }
  for (std::size_t c = m; c-- > 0;) {
    double acc = work_[c * w + m];
    for (std::size_t k = c + 1; k < m; ++k) acc -= work_[c * w + k] * u[static_cast<std::size_t>(index_[k])];
    u[static_cast<std::size_t>(index_[c])] = acc / work_[c * w + c];
  }
  return true;
}

void DecouplerFilter::solve_loop(double* u) {
  const std::size_t n = static_cast<std::size_t>(n_);
  bool saturated = false;
  if (!algebraic_) {
    for (std::size_t i = 0; i < n; ++i) {
      u[i] = std::clamp(b_[i], lower_[i], upper_[i]);
      saturated = saturated || u[i] != b_[i];
    }
  } else if (!limited_) {
    for (std::size_t i = 0; i < n; ++i) {
      double acc = 0.0;
      for (std::size_t j = 0; j < n; ++j) acc += inverse_[i * n + j] * b_[j];
      u[i] = acc;
    }
  } else {
    bool settled = false;
    for (int pass = 0; pass < 2 * n_ + 2 && !settled; ++pass) {
      if (!solve_free(u)) break;
      settled = true;
      for (std::size_t i = 0; i < n; ++i) {
        double v = b_[i];
        for (std::size_t j = 0; j < n; ++j) v += fd_[i * n + j] * u[j];
        v_[i] = v;
      }
      for (std::size_t i = 0; i < n; ++i) {
        const double v = v_[i];
        int next = set_[i];
        if (set_[i] == 0) {
          next = v > upper_[i] ? 1 : (v < lower_[i] ? -1 : 0);
        } else if ((set_[i] > 0 && v < upper_[i]) || (set_[i] < 0 && v > lower_[i])) {
          next = 0;
        }
        if (next != set_[i]) {
          set_[i] = next;
          settled = false;
        }
      }
    }
    if (!settled) {
      ++unresolved_;
      for (std::size_t i = 0; i < n; ++i) {
        double v = b_[i];
        for (std::size_t j = 0; j < n; ++j) v += fd_[i * n + j] * u[j];
        v_[i] = v;
      }
      for (std::size_t i = 0; i < n; ++i) u[i] = std::clamp(v_[i], lower_[i], upper_[i]);
    }
    for (std::size_t i = 0; i < n; ++i) saturated = saturated || set_[i] != 0;
  }
  if (saturated) ++saturated_;
}

void DecouplerFilter::update(const double* r, double* u) {
  const std::size_t n = static_cast<std::size_t>(n_);
  for (std::size_t j = 0; j < n; ++j) {
    if (!std::isfinite(r[j])) {
      throw std::invalid_argument("reference r[" + std::to_string(j) + "] must be finite, got " +
                                  detail::format_double(r[j]));
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    double acc = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t k = i * n + j;
      if (direct_active_[k]) acc += direct_[k].update(r[j]);
    }
    b_[i] = acc;
  }
  if (structure_ == DecouplerStructure::series) {
    bool saturated = false;
    for (std::size_t i = 0; i < n; ++i) {
      u[i] = std::clamp(b_[i], lower_[i], upper_[i]);
      saturated = saturated || u[i] != b_[i];
    }
    if (saturated) ++saturated_;
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t k = i * n + j;
        if (feedback_active_[k]) b_[i] += feedback_[k].free_response();
      }
    }
    solve_loop(u);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t k = i * n + j;
        if (feedback_active_[k]) feedback_[k].update(u[j]);
      }
    }
  }
  ++samples_;
}

void DecouplerFilter::update(const Eigen::Ref<const Eigen::VectorXd>& r, Eigen::Ref<Eigen::VectorXd> u) {
  if (r.size() != n_ || u.size() != n_) {
    throw std::invalid_argument("r and u must have size n = " + std::to_string(n_) + ", got " +
                                std::to_string(r.size()) + " and " + std::to_string(u.size()));
  }
  if (r.innerStride() != 1 || u.innerStride() != 1) {
    throw std::invalid_argument("r and u must be contiguous");
  }
  update(r.data(), u.data());
}

void DecouplerFilter::run(const double* r, double* u, long long samples) {
  for (long long k = 0; k < samples; ++k) update(r + k * n_, u + k * n_);
}

DecouplerFilterStatus DecouplerFilter::status() const {
  DecouplerFilterStatus s;
  s.samples = samples_;
  s.saturated_samples = saturated_;
  s.unresolved_samples = unresolved_;
  s.success = unresolved_ == 0;
  s.message = s.success ? "every sample's loop solved exactly"
                        : std::to_string(unresolved_) +
                              " samples: the saturated algebraic loop found no consistent set of limited inputs; "
                              "the clipped last iterate was used";
  return s;
}

const RealizedElement& DecouplerFilter::direct_element(int i, int j) const {
  if (i < 0 || i >= n_ || j < 0 || j >= n_) {
    throw std::invalid_argument("element index must be in [0, " + std::to_string(n_) + ")");
  }
  return direct_realized_[static_cast<std::size_t>(i * n_ + j)];
}

const RealizedElement& DecouplerFilter::feedback_element(int i, int j) const {
  if (structure_ != DecouplerStructure::inverted) {
    throw std::invalid_argument("feedback elements exist only for the inverted structure");
  }
  if (i < 0 || i >= n_ || j < 0 || j >= n_) {
    throw std::invalid_argument("element index must be in [0, " + std::to_string(n_) + ")");
  }
  return feedback_realized_[static_cast<std::size_t>(i * n_ + j)];
}

Eigen::MatrixXd DecouplerFilter::element_errors() const {
  Eigen::MatrixXd e(n_, n_);
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) e(i, j) = direct_element(i, j).max_relative_error_with_delay;
  }
  return e;
}

Eigen::MatrixXd DecouplerFilter::feedback_errors() const {
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(n_, n_);
  if (structure_ != DecouplerStructure::inverted) return e;
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) e(i, j) = feedback_element(i, j).max_relative_error_with_delay;
  }
  return e;
}

Eigen::MatrixXcd DecouplerFilter::frequency_response(double omega) const {
  Eigen::MatrixXcd d(n_, n_), f = Eigen::MatrixXcd::Zero(n_, n_);
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      d(i, j) = response_at(direct_element(i, j), omega);
      if (structure_ == DecouplerStructure::inverted) f(i, j) = response_at(feedback_element(i, j), omega);
    }
  }
  if (structure_ == DecouplerStructure::series) return d;
  return (Eigen::MatrixXcd::Identity(n_, n_) - f).partialPivLu().solve(d);
}

Eigen::MatrixXcd DecouplerFilter::exact_response(double omega) const {
  const std::complex<double> s(0.0, omega);
  Eigen::MatrixXcd d(n_, n_), f = Eigen::MatrixXcd::Zero(n_, n_);
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      d(i, j) = direct_element(i, j).element.evaluate(s);
      if (structure_ == DecouplerStructure::inverted) f(i, j) = feedback_element(i, j).element.evaluate(s);
    }
  }
  if (structure_ == DecouplerStructure::series) return d;
  return (Eigen::MatrixXcd::Identity(n_, n_) - f).partialPivLu().solve(d);
}

}  // namespace fracpp::mimo
