#pragma once
/// \file
/// One SISO element G(s) = N(s)/D(s) exp(-L s) (a Fotf, e.g. a decoupler element) realized as a
/// real-time discrete filter for a sampling time dt: the delay-free part as second-order sections,
/// the delay as a delay line of whole samples followed by a Lagrange fractional-delay FIR, and
/// the frequency-response error of the whole realized element over a band.

#include <vector>

#include <Eigen/Dense>

#include "fracpp/approx/zpk.hpp"
#include "fracpp/lti/fotf.hpp"

namespace fracpp {

/// How each fractional power s^f (0 < f < 1) of an element is approximated.
enum class FractionalApprox {
  oustaloup,  ///< Oustaloup et al. 2000 on the widened band [omega_b / 10, 10 omega_h]
  /// continued-fraction expansion of the (prewarped) Tustin rule (Chen, Vinagre & Podlubny 2004); it
  /// expands about z = infinity, so it is accurate only within a couple of decades below Nyquist
  /// (order 8, dt = 0.01: under 4 % on [5, 60] rad/s, 37 % at 1 rad/s)
  cfe,
};

/// Options of realize_element().
struct ElementFilterOptions {
  double omega_b = 1e-3;  ///< lower edge of the band where the filter should be accurate (rad/s)
  double omega_h = 0.0;   ///< upper edge; 0 selects 0.1 pi / dt (a tenth of Nyquist)
  int order = 5;          ///< Oustaloup N (2N + 1 zero/pole pairs) or CFE order, per fractional power
  FractionalApprox method = FractionalApprox::oustaloup;
  int delay_order = 3;    ///< order of the Lagrange fractional-delay FIR, in [1, 9]
  int points = 200;       ///< frequencies of the error report, log-spaced over [omega_b, omega_h]
};

/// A realized element: what realize_element() computed, and its error report.
struct RealizedElement {
  Fotf element;                ///< the continuous element, with its delay
  double dt = 0.0;
  double omega_b = 0.0;
  double omega_h = 0.0;
  double prewarp_omega = 0.0;  ///< omega_0 = sqrt(omega_b omega_h): Tustin is exact there
  FractionalApprox method = FractionalApprox::oustaloup;
  Zpk zpk{};                   ///< continuous rational approximation of the delay-free part
  Eigen::MatrixXd sos{};       ///< its Tustin image, rows [b0 b1 b2 1 a1 a2]
  int delay_samples = 0;       ///< whole samples of the delay line before the FIR
  Eigen::VectorXd delay_taps{};  ///< Lagrange FIR h_k on x_(n - delay_samples - k); {1} if L/dt is whole
  double fractional_delay = 0.0;  ///< the FIR's delay in samples (delay_samples + this = L / dt)
  Eigen::VectorXd omega{};        ///< frequencies of the error report
  /// |H_sos(e^{j w dt}) - G_0(j w)| / |G_0(j w)| with G_0 the delay-free element (delay excluded).
  Eigen::VectorXd relative_error{};
  /// |H(e^{j w dt}) - G(j w)| / |G(j w)| of the whole realized element, delay line and FIR included.
  Eigen::VectorXd relative_error_with_delay{};
  double max_relative_error = 0.0;
  double max_relative_error_with_delay = 0.0;

  /// H(e^{j w dt}) of the whole realized element (SOS times delay line times FIR).
  Eigen::VectorXcd frequency_response(const Eigen::Ref<const Eigen::VectorXd>& omega) const;
};

/// Realizes a proper element for sampling time dt. Every fractional power s^a (a = k + f,
/// 0 < f < 1) becomes s^k times the approximation of s^f chosen by `method` (Oustaloup on the
/// band widened by 10 at each edge, or the CFE of the Tustin rule prewarped at omega_0, mapped back
/// to s); sums of terms are combined into one rational function in x = s / omega_0 (conditioning),
/// which Tustin with prewarping at omega_0 maps to z (tustin_sos). The delay L = dt (M + d) is a
/// delay line of M samples and a Lagrange FIR of fractional delay d in [(N-1)/2, (N+1)/2)
/// (maximally flat at DC; Laakso, Valimaki, Karjalainen & Laine 1996, "Splitting the unit delay",
/// IEEE SP Magazine 13(1), eq. 42), or d = L/dt itself when the delay is shorter than (N-1)/2
/// samples. A zero element is realized exactly (error 0).
/// Throws std::invalid_argument for dt <= 0, a band outside 0 < omega_b < omega_h <= pi/dt, an
/// improper element (message naming it), delay_order outside [1, 9] or points < 2; the
/// approximations throw for an order outside their range.
RealizedElement realize_element(const Fotf& g, double dt, const ElementFilterOptions& options = {});

/// Lagrange fractional-delay FIR of order `order` with delay `delay` samples:
/// h_n = prod_{k != n} (delay - k) / (n - k), n = 0..order (Laakso et al. 1996, eq. 42).
Eigen::VectorXd lagrange_fractional_delay(double delay, int order);

/// Real-time filter of a RealizedElement: delay line, FIR, then the SOS cascade (transposed direct
/// form II). All storage is std::vector sized at construction; update() only indexes into it, so
/// it never allocates.
class ElementFilter {
 public:
  explicit ElementFilter(const RealizedElement& realized);

  /// Back to rest (all delay-line samples and section states zero).
  void reset();
  /// One sample in, one out. A non-finite x throws std::invalid_argument, state unchanged.
  double update(double x);
  /// The output at the coming sample is feedthrough() * x + free_response(): the coefficient of the
  /// current input (0 when the delay line holds at least one whole sample).
  double feedthrough() const { return feedthrough_; }
  /// The coming output for x = 0, from the stored state (nothing is advanced).
  double free_response() const;
  /// True for the zero element (update always returns 0).
  bool is_zero() const { return zero_; }

 private:
  std::vector<double> coeffs_;  // per section b0 b1 b2 a1 a2
  std::vector<double> state_;   // per section s1 s2
  std::vector<double> taps_;
  std::vector<double> history_;  // circular: past inputs, slot head_ is the coming one
  std::size_t head_ = 0;
  int delay_samples_ = 0;
  double feedthrough_ = 0.0;
  bool zero_ = false;
};

}  // namespace fracpp
