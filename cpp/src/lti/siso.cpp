#include "fracpp/lti/siso.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace fracpp {

namespace {
// A FotfSum of one term is that term.
Siso collapse(const FotfSum& g) {
  if (g.terms().size() == 1) return g.terms().front();
  return g;
}
FotfSum as_sum(const Siso& g) {
  if (const Fotf* f = std::get_if<Fotf>(&g)) return FotfSum({*f});
  return std::get<FotfSum>(g);
}
}  // namespace

Eigen::VectorXcd evaluate(const Siso& g, const Eigen::Ref<const Eigen::VectorXcd>& s) {
  return std::visit([&](const auto& x) -> Eigen::VectorXcd { return x.evaluate(s); }, g);
}

std::complex<double> evaluate(const Siso& g, std::complex<double> s) {
  return std::visit([&](const auto& x) { return x.evaluate(s); }, g);
}

double delay(const Siso& g) {
  return std::visit([](const auto& x) { return x.delay(); }, g);
}

Siso without_delay(const Siso& g) {
  return std::visit([](const auto& x) -> Siso { return x.without_delay(); }, g);
}

bool is_zero(const Siso& g) {
  const Fotf* f = std::get_if<Fotf>(&g);
  return f != nullptr && f->is_zero();
}

bool is_proper(const Siso& g) {
  return std::visit([](const auto& x) { return x.is_proper(); }, g);
}

double dc_gain(const Siso& g) {
  if (const Fotf* f = std::get_if<Fotf>(&g)) return f->dc_gain();
  double sum = 0.0;
  for (const Fotf& t : std::get<FotfSum>(g).terms()) sum += t.dc_gain();
  return sum;
}

FoFrequencyResponse frequency_response(const Siso& g, const Eigen::Ref<const Eigen::VectorXd>& omega) {
  return std::visit([&](const auto& x) { return frequency_response(x, omega); }, g);
}

Siso add(const Siso& a, const Siso& b) {
  if (is_zero(a)) return b;
  if (is_zero(b)) return a;
  const Fotf* fa = std::get_if<Fotf>(&a);
  const Fotf* fb = std::get_if<Fotf>(&b);
  if (fa != nullptr && fb != nullptr &&
      std::abs(fa->delay() - fb->delay()) <= 1e-12 * std::max({1.0, fa->delay(), fb->delay()})) {
    return *fa + *fb;
  }
  return collapse(as_sum(a) + as_sum(b));
}

Siso negate(const Siso& a) {
  return std::visit([](const auto& x) -> Siso { return -x; }, a);
}

Siso subtract(const Siso& a, const Siso& b) { return add(a, negate(b)); }

Siso multiply(const Siso& a, const Siso& b) {
  if (is_zero(a) || is_zero(b)) return Fotf::constant(0.0);
  const Fotf* fa = std::get_if<Fotf>(&a);
  const Fotf* fb = std::get_if<Fotf>(&b);
  if (fa != nullptr && fb != nullptr) return *fa * *fb;
  if (fb != nullptr) return collapse(std::get<FotfSum>(a) * *fb);
  if (fa != nullptr) return collapse(std::get<FotfSum>(b) * *fa);
  throw std::domain_error("the product of two FotfSum elements is not supported; expand it term by term");
}

Siso divide(const Siso& a, const Siso& b) {
  const Fotf* fb = std::get_if<Fotf>(&b);
  if (fb == nullptr) {
    throw std::domain_error(
        "dividing by a sum of differently delayed terms gives a quasi-polynomial denominator, which is not a Fotf");
  }
  if (const Fotf* fa = std::get_if<Fotf>(&a)) return *fa / *fb;
  return collapse(std::get<FotfSum>(a) / *fb);
}

}  // namespace fracpp
