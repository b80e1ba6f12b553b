#include "optimize.hpp"

#include <algorithm>
#include <cmath>

#include <nlopt.hpp>

#include "fracpp/common/interrupt.hpp"

namespace fracpp::identify {

bool is_global(const std::string& name) { return name == "pso" || name.rfind("G", 0) == 0; }

bool is_nlopt_algorithm(const std::string& name) {
  return static_cast<int>(nlopt_algorithm_from_string(name.c_str())) >= 0;
}

NloptOutcome nlopt_minimize(const std::function<double(const double*)>& f, std::vector<double> x0,
                            const std::vector<double>& lower, const std::vector<double>& upper,
                            const NloptSettings& s) {
  const unsigned d = static_cast<unsigned>(x0.size());
  nlopt::opt o(s.algorithm.c_str(), d);
  o.set_lower_bounds(lower);
  o.set_upper_bounds(upper);
  // NLopt swallows exceptions thrown by the objective (nlopt.hpp maps them to a failure code),
  // so an interrupt, here or anywhere inside f, is noted, stops the run as nlopt::forced_stop
  // and is rethrown below.
  struct Objective {
    const std::function<double(const double*)>* f;
    bool interrupted = false;
  } data{&f};
  auto objective = [](unsigned, const double* z, double*, void* p) -> double {
    auto* d = static_cast<Objective*>(p);
    try {
      check_interrupt();
      return (*d->f)(z);
    } catch (const Interrupted&) {
      d->interrupted = true;
      throw nlopt::forced_stop();
    }
  };
  o.set_min_objective(objective, &data);
  o.set_maxeval(s.max_evaluations);
  o.set_xtol_rel(s.xtol_rel);
  o.set_ftol_rel(s.ftol_rel);
  if (s.algorithm.find("MLSL") != std::string::npos || s.algorithm.find("AUGLAG") != std::string::npos) {
    nlopt::opt local("LN_BOBYQA", d);
    local.set_xtol_rel(s.xtol_rel);
    local.set_maxeval(std::max(50, s.max_evaluations / 20));
    o.set_local_optimizer(local);
  }
  NloptOutcome out;
  try {
    const nlopt::result r = o.optimize(x0, out.f);
    out.ok = true;
    out.max_evaluations_reached = r == nlopt::MAXEVAL_REACHED;
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  if (data.interrupted) throw Interrupted();
  out.x = std::move(x0);
  return out;
}

Eigen::VectorXd Coordinates::to_p(const double* z, Eigen::VectorXd base) const {
  if (tau) base[1] = std::pow(base[1], 1.0 / base[2]);
  for (std::size_t k = 0; k < free.size(); ++k) {
    const int i = free[k];
    const double zk = std::min(1.0, std::max(0.0, z[k]));
    base[i] = log_scale[k] ? lo[i] * std::pow(hi[i] / lo[i], zk) : lo[i] + zk * (hi[i] - lo[i]);
  }
  if (tau) base[1] = std::pow(base[1], base[2]);
  return base;
}

std::vector<double> Coordinates::to_z(Eigen::VectorXd p) const {
  if (tau) p[1] = std::pow(p[1], 1.0 / p[2]);
  std::vector<double> z(free.size());
  for (std::size_t k = 0; k < free.size(); ++k) {
    const int i = free[k];
    const double v = std::min(hi[i], std::max(lo[i], p[i]));
    z[k] = log_scale[k] ? std::log(v / lo[i]) / std::log(hi[i] / lo[i])
                        : (hi[i] > lo[i] ? (v - lo[i]) / (hi[i] - lo[i]) : 0.0);
  }
  return z;
}

Coordinates make_coordinates(const std::vector<int>& free, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                             bool tau) {
  Coordinates c;
  c.lo = lo;
  c.hi = hi;
  c.tau = tau;
  for (int i : free) {
    if (hi[i] > lo[i]) {
      c.free.push_back(i);
      c.log_scale.push_back(lo[i] > 0.0 && hi[i] > 10.0 * lo[i]);
    }
  }
  return c;
}

}  // namespace fracpp::identify
