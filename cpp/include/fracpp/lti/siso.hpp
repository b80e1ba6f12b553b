#pragma once
/// \file
/// One SISO element of fracpp's systems: a single-delay Fotf or an exact FotfSum of differently
/// delayed terms. Transfer-function matrices (mimo/tf_matrix.hpp) and the time responses
/// (lti/timeresp.hpp) hold and take elements of this type; the free functions below dispatch on it.

#include <complex>
#include <variant>

#include <Eigen/Dense>

#include "fracpp/lti/fotf.hpp"
#include "fracpp/lti/fotf_sum.hpp"

namespace fracpp {

using Siso = std::variant<Fotf, FotfSum>;

/// G(s) at complex points, delay included.
Eigen::VectorXcd evaluate(const Siso& g, const Eigen::Ref<const Eigen::VectorXcd>& s);
std::complex<double> evaluate(const Siso& g, std::complex<double> s);
/// The element's dead time (a FotfSum's smallest term delay).
double delay(const Siso& g);
/// The element with its dead time removed (a FotfSum's terms all reduced by it).
Siso without_delay(const Siso& g);
/// A Fotf whose numerator is identically zero (a FotfSum never is: its terms are merged).
bool is_zero(const Siso& g);
bool is_proper(const Siso& g);
/// lim_{s->0+} G(s), summed over a FotfSum's terms.
double dc_gain(const Siso& g);
/// Magnitude and unwrapped phase at increasing omega >= 0.
FoFrequencyResponse frequency_response(const Siso& g, const Eigen::Ref<const Eigen::VectorXd>& omega);

/// Exact algebra that keeps zeros exact: a + 0 = a, a * 0 = 0 (no spurious delayed sums), and a
/// sum of differently delayed Fotf terms becomes a FotfSum; a FotfSum of one term collapses back
/// to a Fotf. Products and quotients of a FotfSum by a FotfSum throw std::domain_error.
Siso add(const Siso& a, const Siso& b);
Siso negate(const Siso& a);
Siso subtract(const Siso& a, const Siso& b);
Siso multiply(const Siso& a, const Siso& b);
/// a / b for a Fotf b (throws std::domain_error for a FotfSum divisor, division by zero, or a
/// negative delay of the quotient).
Siso divide(const Siso& a, const Siso& b);

}  // namespace fracpp
