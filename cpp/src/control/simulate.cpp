#include "fracpp/control/simulate.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "fracpp/common/interrupt.hpp"
#include "fracpp/common/validate.hpp"
#include "fracpp/lti/element_filter.hpp"
#include "fracpp/lti/realization.hpp"
#include "fracpp/solvers/model.hpp"

namespace fracpp::control {

LoopSimulation simulate_loop(const Fotf& plant, const FoPid& controller, const FoPidBlockOptions& block,
                             const Eigen::Ref<const Eigen::VectorXd>& reference,
                             const Eigen::Ref<const Eigen::VectorXd>& disturbance,
                             const LoopSimulationOptions& options) {
  const Eigen::Index n = reference.size();
  require_nonempty(static_cast<std::size_t>(n), "reference");
  if (disturbance.size() != n) {
    throw std::invalid_argument("disturbance must have the length of reference (" + std::to_string(n) + "), got " +
                                std::to_string(disturbance.size()));
  }
  require_all_finite(reference.data(), reference.data() + n, "reference");
  require_all_finite(disturbance.data(), disturbance.data() + n, "disturbance");
  if (options.delay_order < 1 || options.delay_order > 9) {
    throw std::invalid_argument("delay_order must be in [1, 9], got " + std::to_string(options.delay_order));
  }
  FoPidBlock pid(controller, block);
  const double dt = block.dt;

  const double samples = plant.delay() / dt;
  int whole = 0;
  Eigen::VectorXd taps;
  double fraction = 0.0;
  const double rounded = std::round(samples);
  if (std::abs(samples - rounded) <= 1e-9 * std::max(1.0, samples)) {
    whole = static_cast<int>(rounded);
    taps = Eigen::VectorXd::Ones(1);
  } else {
    // Centre the FIR (fractional delay in [(N-1)/2, (N+1)/2)) with at least one whole sample before
    // it; lower the order when the delay is too short for that (below one sample: linear
    // interpolation between the present and the previous output).
    int order = options.delay_order;
    while (order > 1 && std::floor(samples - (order - 1) / 2.0) < 1.0) --order;
    whole = static_cast<int>(std::max(0.0, std::floor(samples - (order - 1) / 2.0)));
    fraction = samples - whole;
    taps = lagrange_fractional_delay(fraction, order);
  }
  // Weight of the present plant output in the present measurement: non-zero without a whole
  // sample of delay, which makes every sample an algebraic loop.
  const double w0 = whole == 0 ? taps(0) : 0.0;

  const CommensurateRealization real = commensurate_realization(plant.without_delay());
  auto model = std::make_shared<const LinearFodeModel>(real.A, real.B, real.C, real.D, real.alpha);
  StepperOptions so;
  so.memory = options.memory;
  so.tol = options.tol;
  so.window = options.window;
  FractionalStepper stepper(model, dt, so);
  FractionalStepper scratch = stepper;

  LoopSimulation out;
  out.delay_samples = whole;
  out.fractional_delay = taps.size() > 1 ? fraction : 0.0;
  out.t = Eigen::VectorXd::LinSpaced(n, 0.0, dt * static_cast<double>(n - 1));
  out.y.setZero(n);
  out.u.setZero(n);
  out.e.setZero(n);
  out.reference = reference;
  out.disturbance = disturbance;

  // Past delay-free outputs, circular: slot k % size holds y_free(t_k).
  const std::size_t size = static_cast<std::size_t>(whole) + static_cast<std::size_t>(taps.size());
  std::vector<double> history(size, 0.0);
  Eigen::VectorXd uin(1), yout(1);
  Eigen::Index k = 0;
  try {
    for (; k < n; ++k) {
      check_interrupt_every(static_cast<std::size_t>(k));
      double known = 0.0;
      for (Eigen::Index j = 0; j < taps.size(); ++j) {
        const Eigen::Index lag = whole + j;
        if (lag == 0 || k - lag < 0) continue;
        known += taps(j) * history[static_cast<std::size_t>((k - lag) % static_cast<Eigen::Index>(size))];
      }
      double y = known;
      if (w0 != 0.0) {
        // y = known + w0 (y0 + h u): the plant's free response y0 and input gain h from two trial
        // steps of a copy, then u = block(r, y(u)) by the secant method (exact on each linear piece
        // of the block's limits).
        scratch = stepper;
        uin(0) = disturbance(k);
        scratch.step(uin, yout);
        const double y0 = yout(0);
        scratch = stepper;
        uin(0) = disturbance(k) + 1.0;
        scratch.step(uin, yout);
        const double h = yout(0) - y0;
        auto measured = [&](double u) { return known + w0 * (y0 + h * u); };
        auto phi = [&](double u) { return pid.preview(reference(k), measured(u)) - u; };
        double u0 = pid.output(), f0 = phi(u0);
        double u1 = u0 + f0, f1 = phi(u1);
        int it = 0;
        for (; it < 100 && std::abs(f1) > 1e-13 * (1.0 + std::abs(u1)); ++it) {
          const double u2 = f1 != f0 ? u1 - f1 * (u1 - u0) / (f1 - f0) : u1 + f1;
          u0 = u1;
          f0 = f1;
          u1 = u2;
          f1 = phi(u1);
        }
        if (std::abs(f1) > 1e-13 * (1.0 + std::abs(u1))) {
          throw std::runtime_error("step " + std::to_string(k) + ": the algebraic loop (no whole sample of delay) " +
                                   "did not converge in 100 secant steps");
        }
        y = measured(u1);
      }
      const double u = pid.update(reference(k), y);
      uin(0) = u + disturbance(k);
      stepper.step(uin, yout);
      history[static_cast<std::size_t>(k % static_cast<Eigen::Index>(size))] = yout(0);
      out.y(k) = y;
      out.u(k) = u;
      out.e(k) = reference(k) - y;
    }
  } catch (const std::runtime_error& err) {
    out.success = false;
    out.message = std::string("the simulation stopped: ") + err.what();
    for (Eigen::VectorXd* v : {&out.t, &out.y, &out.u, &out.e, &out.reference, &out.disturbance}) {
      v->conservativeResize(k);
    }
  }
  out.status = pid.status();
  if (out.success) out.message = "simulated " + std::to_string(n) + " samples";
  return out;
}

}  // namespace fracpp::control
