#include "fracpp/identify/pso.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "fracpp/common/interrupt.hpp"
#include "fracpp/common/validate.hpp"

namespace fracpp::identify {

double mantegna_sigma(double index) {
  require_in_range(index, 0.0, 2.0, "levy_index");
  const double pi = 3.14159265358979323846;
  const double num = std::tgamma(1.0 + index) * std::sin(pi * index / 2.0);
  const double den = std::tgamma((1.0 + index) / 2.0) * index * std::pow(2.0, (index - 1.0) / 2.0);
  return std::pow(num / den, 1.0 / index);
}

namespace {

void validate(const PsoOptions& o) {
  if (o.particles < 2) throw std::invalid_argument("particles must be >= 2, got " + std::to_string(o.particles));
  if (o.iterations < 1) throw std::invalid_argument("iterations must be >= 1, got " + std::to_string(o.iterations));
  if (o.stall < 1) throw std::invalid_argument("stall must be >= 1, got " + std::to_string(o.stall));
  require_in_range(o.inertia, 0.0, 1.0, "inertia", true, false);
  require_in_range(o.cognitive, 0.0, 1e3, "cognitive", true, true);
  require_in_range(o.social, 0.0, 1e3, "social", true, true);
  require_in_range(o.levy_index, 0.0, 2.0, "levy_index");
  require_in_range(o.levy_scale, 0.0, 1e3, "levy_scale", true, true);
  require_in_range(o.ftol_rel, 0.0, 1.0, "ftol_rel", true, true);
}

double reflect(double x, double lo, double hi) {
  const double w = hi - lo;
  double r = std::fmod(x - lo, 2.0 * w);
  if (r < 0) r += 2.0 * w;
  return r <= w ? lo + r : hi - (r - w);
}

double safe(double c) { return std::isnan(c) ? std::numeric_limits<double>::infinity() : c; }

}  // namespace

PsoResult levy_pso(const CostFunction& cost, const Eigen::Ref<const Eigen::VectorXd>& lower,
                   const Eigen::Ref<const Eigen::VectorXd>& upper,
                   const Eigen::Ref<const Eigen::VectorXd>& initial, const PsoOptions& options) {
  validate(options);
  const Eigen::Index d = lower.size();
  if (d == 0) throw std::invalid_argument("lower must not be empty");
  if (upper.size() != d) throw std::invalid_argument("upper must have the size of lower");
  for (Eigen::Index i = 0; i < d; ++i) {
    require_finite(lower[i], "lower");
    require_finite(upper[i], "upper");
    if (!(lower[i] < upper[i])) throw std::invalid_argument("lower must be < upper element-wise");
  }
  if (initial.size() != 0) {
    if (initial.size() != d) throw std::invalid_argument("initial must be empty or have the size of lower");
    for (Eigen::Index i = 0; i < d; ++i)
      if (!(initial[i] >= lower[i] && initial[i] <= upper[i]))
        throw std::domain_error("initial must lie inside [lower, upper]");
  }
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double sigma_u = mantegna_sigma(options.levy_index);
  auto levy = [&]() {
    const double u = sigma_u * normal(rng);
    const double v = std::abs(normal(rng));
    return u / std::pow(std::max(v, 1e-300), 1.0 / options.levy_index);
  };
  const Eigen::VectorXd width = upper - lower;
  const int np = options.particles;
  Eigen::MatrixXd x(d, np), v(d, np), p(d, np);
  Eigen::VectorXd pcost(np);
  PsoResult res;
  res.cost = std::numeric_limits<double>::infinity();
  res.x = lower + 0.5 * width;
  for (int k = 0; k < np; ++k) {
    for (Eigen::Index i = 0; i < d; ++i) {
      x(i, k) = lower[i] + unif(rng) * width[i];
      v(i, k) = (unif(rng) - 0.5) * 0.2 * width[i];
    }
    if (k == 0 && initial.size() != 0) x.col(0) = initial;
    p.col(k) = x.col(k);
    pcost[k] = safe(cost(x.col(k)));
    ++res.evaluations;
    if (pcost[k] < res.cost) {
      res.cost = pcost[k];
      res.x = x.col(k);
    }
  }
  double last_best = res.cost;
  int since = 0;
  for (int it = 0; it < options.iterations; ++it) {
    check_interrupt();
    res.iterations = it + 1;
    for (int k = 0; k < np; ++k) {
      for (Eigen::Index i = 0; i < d; ++i) {
        double vi = options.inertia * v(i, k) + options.cognitive * unif(rng) * (p(i, k) - x(i, k)) +
                    options.social * unif(rng) * (res.x[i] - x(i, k));
        if (options.levy_scale > 0) {
          // Heavy-tailed kick scaled by the distance to the swarm's best (as the Lévy steps of
          // cuckoo search, Yang & Deb 2009): it fades as the swarm converges, but long jumps
          // stay possible; clipped to the box width so one jump cannot overflow.
          const double dist = std::max(std::abs(x(i, k) - res.x[i]), 1e-6 * width[i]);
          vi += std::max(-width[i], std::min(width[i], options.levy_scale * levy() * dist));
        }
        vi = std::max(-width[i], std::min(width[i], vi));
        v(i, k) = vi;
        x(i, k) = reflect(x(i, k) + vi, lower[i], upper[i]);
      }
      const double c = safe(cost(x.col(k)));
      ++res.evaluations;
      if (c < pcost[k]) {
        pcost[k] = c;
        p.col(k) = x.col(k);
        if (c < res.cost) {
          res.cost = c;
          res.x = x.col(k);
        }
      }
    }
    const double scale = std::max(std::abs(last_best), 1e-300);
    if (std::isfinite(last_best) && last_best - res.cost <= options.ftol_rel * scale) {
      if (++since >= options.stall) break;
    } else {
      since = 0;
      last_best = res.cost;
    }
  }
  res.success = std::isfinite(res.cost);
  res.message = res.success ? (since >= options.stall ? "converged (best cost stalled)"
                                                      : "iteration limit reached")
                            : "no point with a finite cost was found";
  return res;
}

}  // namespace fracpp::identify
