// A controller-side program that links the installed fracpp package, without Python:
//  1. a real-time fractional-order integrator 1/s^0.5 (Oustaloup, Tustin at 1 kHz) against the
//     exact step response t^0.5 / Gamma(1.5);
//  2. the Wood-Berry column (dissertation section 5.4) built from strings: its static RGA, the
//     simplified decoupler with the artificial delays of eq. 4.20, that decoupler realized as a
//     real-time block for Ts = 0.1 s and driven by a step on r1, and the step response of the
//     first decoupled loop (P D)[0, 0].
// Lines starting with "rga", "u" and "loop1" are read by tests/py/test_consumer.py, which checks
// them against closed forms.
#include <cmath>
#include <cstdio>

#include "fracpp/approx/continuous.hpp"
#include "fracpp/approx/filter.hpp"
#include "fracpp/common/version.hpp"
#include "fracpp/mimo/decoupler.hpp"
#include "fracpp/mimo/decoupler_filter.hpp"
#include "fracpp/mimo/response.hpp"
#include "fracpp/mimo/rga.hpp"
#include "fracpp/mimo/tf_matrix.hpp"

namespace {

int half_order_integrator() {
  const double dt = 1e-3;
  fracpp::SosFilter integrator(fracpp::tustin_sos(fracpp::oustaloup(-0.5, 0.01, 1000.0, 6), dt));
  double worst = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    const double y = integrator.process(1.0);  // no allocation per sample
    const double t = k * dt;
    const double exact = std::sqrt(t) / std::tgamma(1.5);
    if (t >= 0.1) worst = std::fmax(worst, std::fabs(y - exact) / exact);
  }
  std::printf("1/s^0.5 step response on [0.1, 2] s: max relative error %.3g\n", worst);
  return worst < 0.05 ? 0 : 1;
}

void wood_berry() {
  namespace mimo = fracpp::mimo;
  const mimo::TfMatrix P = mimo::TfMatrix::parse({{"12.8*exp(-s)/(16.7s+1)", "-18.9*exp(-3s)/(21s+1)"},
                                                  {"6.6*exp(-7s)/(10.9s+1)", "-19.4*exp(-3s)/(14.4s+1)"}});
  const Eigen::MatrixXd L = mimo::static_rga(P);
  std::printf("rga %.10g %.10g %.10g %.10g\n", L(0, 0), L(0, 1), L(1, 0), L(1, 1));

  const mimo::Decoupler design = mimo::decoupler(P, mimo::DecouplerMethod::simplified);
  std::printf("decoupler: %s\n", design.message.c_str());

  // The decoupler as a real-time block at Ts = 0.1 s: a unit step on r1, u = D r sample by sample.
  const double Ts = 0.1;
  mimo::DecouplerFilter block = mimo::DecouplerFilter::from_design(design, Ts);
  std::printf("realized for Ts = %g s: max relative error over the band %.3g\n", Ts, block.max_relative_error());
  const double r[2] = {1.0, 0.0};
  double u[2];
  for (int k = 0; k <= 400; ++k) {
    block.update(r, u);  // no allocation per sample
    if (k % 50 == 0) std::printf("u %.1f %.10g %.10g\n", k * Ts, u[0], u[1]);
  }

  // The first decoupled loop, (P D)[0, 0] = P11 - P12 P21 / P22 (eq. 4.15), by the exact
  // inverse Laplace transform with its delays.
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(9, 0.0, 80.0);
  const fracpp::TimeResponse loop = mimo::step_response(*design.decoupled, t);
  for (Eigen::Index k = 0; k < t.size(); ++k) std::printf("loop1 %.1f %.10g\n", t(k), loop.outputs(0, k));
  std::printf("first decoupled loop: %s\n", loop.message.c_str());
}

}  // namespace

int main() {
  std::printf("fracpp %s (SUNDIALS %s, NLopt %s)\n", fracpp::version().c_str(), fracpp::sundials_version().c_str(),
              fracpp::nlopt_version().c_str());
  const int status = half_order_integrator();
  wood_berry();
  return status;
}
