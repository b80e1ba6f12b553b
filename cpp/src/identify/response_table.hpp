#pragma once
// The interpolation tables of the identification's step responses: nodes uniform in an analytic
// map of tau, local cubic (4-point Lagrange) interpolation, and the spacing limit that resolves
// a model's oscillations. Internal header of cpp/src/identify.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "fracpp/identify/fit.hpp"

namespace fracpp::identify {

// Tabulated step response: nodes uniform in xi = ln tau + tau / tau_s (an analytic map), so the
// spacing is geometric for tau << tau_s and uniform (h tau_s) for tau >> tau_s. Local 4-point
// Lagrange interpolation in xi.
class Table {
 public:
  Table(double tau_lo, double tau_hi, double tau_s, double h) : tau_s_(tau_s), h_(h) {
    xi0_ = xi(tau_lo);
    const double xi1 = xi(tau_hi);
    const Eigen::Index n = std::max<Eigen::Index>(4, static_cast<Eigen::Index>(std::ceil((xi1 - xi0_) / h)) + 3);
    nodes_.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) nodes_[i] = tau(xi0_ + h * static_cast<double>(i - 1));
    lo_ = nodes_[1];
    hi_ = nodes_[n - 2];
  }
  const Eigen::VectorXd& nodes() const { return nodes_; }
  void set_values(Eigen::VectorXd v) { values_ = std::move(v); }
  // The first node (index 0) lies below tau_lo: valid interpolation for tau in [lo, hi].
  bool covers(double t) const { return t >= lo_ && t <= hi_; }
  double operator()(double t) const {
    const double x = (xi(t) - xi0_) / h_ + 1.0;
    Eigen::Index i = static_cast<Eigen::Index>(std::floor(x));
    i = std::min<Eigen::Index>(std::max<Eigen::Index>(i, 1), nodes_.size() - 3);
    const double f = x - static_cast<double>(i);
    const double y0 = values_[i - 1], y1 = values_[i], y2 = values_[i + 1], y3 = values_[i + 2];
    // Lagrange weights for nodes at -1, 0, 1, 2.
    const double w0 = -f * (f - 1.0) * (f - 2.0) / 6.0;
    const double w1 = (f + 1.0) * (f - 1.0) * (f - 2.0) / 2.0;
    const double w2 = -(f + 1.0) * f * (f - 2.0) / 2.0;
    const double w3 = (f + 1.0) * f * (f - 1.0) / 6.0;
    return w0 * y0 + w1 * y1 + w2 * y2 + w3 * y3;
  }

 private:
  double xi(double t) const { return std::isinf(tau_s_) ? std::log(t) : std::log(t) + t / tau_s_; }
  // Inverse of xi: Newton's method on v + e^v / tau_s = x in v = ln tau (monotone, convex).
  double tau(double x) const {
    if (std::isinf(tau_s_)) return std::exp(x);
    double v = x > 1.0 + std::log(tau_s_) ? std::log(tau_s_ * x) : x;
    v = std::min(v, x);
    for (int it = 0; it < 60; ++it) {
      const double e = std::exp(v) / tau_s_;
      const double dv = (v + e - x) / (1.0 + e);
      v -= dv;
      if (std::abs(dv) <= 1e-15 * std::max(1.0, std::abs(v))) break;
    }
    return std::exp(v);
  }
  double tau_s_, h_, xi0_ = 0.0, lo_ = 0.0, hi_ = 0.0;
  Eigen::VectorXd nodes_, values_;
};

// Below this fraction of the largest time the table is not used (direct evaluation).
constexpr double kTableFloor = 1e-7;
constexpr double kStepsPerDecade = 96.0;


// Evaluates f at the times tau (all > 0) through a table when that is cheaper.
template <class F>
Eigen::VectorXd tabulated(const F& f, const Eigen::Ref<const Eigen::VectorXd>& tau, double spacing_max) {
  const Eigen::Index n = tau.size();
  if (n == 0) return Eigen::VectorXd();
  const double hi = tau.maxCoeff();
  const double lo = std::max(tau.minCoeff(), 1e-6 * hi);
  const double h = std::log(10.0) / 80.0;
  const double tau_s = std::max(spacing_max / h, lo);
  Table table(lo, hi, tau_s, h);
  if (table.nodes().size() * 2 >= n) return f(tau);
  table.set_values(f(table.nodes()));
  Eigen::VectorXd out(n);
  std::vector<Eigen::Index> direct;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (table.covers(tau[i])) {
      out[i] = table(tau[i]);
    } else {
      direct.push_back(i);
    }
  }
  if (!direct.empty()) {
    Eigen::VectorXd td(static_cast<Eigen::Index>(direct.size()));
    for (std::size_t k = 0; k < direct.size(); ++k) td[static_cast<Eigen::Index>(k)] = tau[direct[k]];
    const Eigen::VectorXd vd = f(td);
    for (std::size_t k = 0; k < direct.size(); ++k) out[direct[k]] = vd[static_cast<Eigen::Index>(k)];
  }
  return out;
}

// Largest table spacing that resolves oscillations: a fraction of the shortest natural period
// (first-sheet poles with non-zero imaginary part), or unlimited.
double spacing_limit(ModelStructure s, const Eigen::Ref<const Eigen::VectorXd>& p);

}  // namespace fracpp::identify
