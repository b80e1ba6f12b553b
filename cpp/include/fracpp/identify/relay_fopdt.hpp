#pragma once
/// \file
/// FOPDT models K e^{-L s} / (T s^alpha + 1) from relay-feedback frequency points (dissertation
/// section 3.3.3): K from the biased relay (Shen's integral ratio, eq. 3.69), T and alpha from two
/// frequency points (eqs. 3.71-3.72, bracketed root finding in alpha), L from eq. 3.68; the
/// integer-order FOPDT (eqs. 3.42-3.44) as alpha = 1; and a refinement that fits K, T, alpha, L
/// to the recorded limit cycles themselves (NLopt, bounded local search).

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fracpp/identify/relay.hpp"

namespace fracpp {

/// One measured point G(j omega) of the process.
struct FrequencyPoint {
  double omega = 0.0;
  std::complex<double> g;
};

/// K e^{-L s} / (T s^alpha + 1) at s = j omega (dissertation eq. 3.62).
std::complex<double> fopdt_response(double K, double T, double alpha, double L, double omega);

struct FopdtEstimate {
  bool success = false;
  std::string message;
  double K = 0.0, T = 0.0, alpha = 1.0, L = 0.0;
  std::vector<FrequencyPoint> points;   ///< the points used
  Eigen::VectorXd delays;               ///< L from each point (eq. 3.68); their spread is a check
  double residual = 0.0;                ///< rms relative misfit |G_model - G| / |G| over the points
  bool refined = false;
  int evaluations = 0;                  ///< refinement cost evaluations
};

/// Phase of a measured relay point in (-2 pi, 0] (a lagging process at its relay frequency).
double lagging_phase(std::complex<double> g);

/// T from one point for a given alpha (eq. 3.67); NaN when |K / G| <= 1.
double fopdt_time_constant(double K, double alpha, const FrequencyPoint& p);
/// L from one point for given T, alpha (eq. 3.68), with the measured phase in (-2 pi, 0].
double fopdt_delay(double T, double alpha, const FrequencyPoint& p);

/// T and alpha from two or more points and a known K: two points solve eqs. 3.71-3.72 exactly
/// (sign changes of log T_1(alpha) - log T_2(alpha) bracketed on a grid of (0, 2), each root
/// refined by Brent's method to 1e-12; among several roots the one whose delays agree best);
/// more points minimise the variance of log T_i(alpha) (Brent minimisation around the grid's
/// minima). L is the mean of the per-point delays. fixed_alpha > 0 fixes the order (1: the
/// integer FOPDT of eqs. 3.42-3.44; then one point suffices). Failures (|G| >= |K| at a point,
/// no root in (0, 2), negative T or L) are results with success = false.
FopdtEstimate fopdt_from_points(double K, const std::vector<FrequencyPoint>& points,
                                double fixed_alpha = 0.0);

/// Options of refine_fopdt().
struct FopdtRefineOptions {
  double fixed_alpha = 0.0;   ///< > 0: keep alpha fixed
  bool fixed_K = false;       ///< keep K at the initial value (e.g. from a step test)
  int max_evaluations = 4000;
  double xtol = 1e-10;        ///< relative parameter tolerance
  int n_harmonics = 15;       ///< harmonics of each cycle used (<= the analysed ones)
  bool use_dc = true;         ///< include the biased cycles' mean values (K)
};

/// Refinement by simulation of the limit cycles: for each cycle, the candidate model's periodic
/// steady-state response to the recorded (zero-order-held) input over the analysis window, taken
/// through its Fourier series y_k = G(j k omega) u_k, is compared with the recorded output's
/// harmonics (by Parseval, the time-domain least squares of the periodic parts over the window),
/// plus the mean values of biased cycles (y_0 = K u_0). Harmonics whose input coefficient is
/// below 1e-3 of the fundamental are skipped. NLopt LN_BOBYQA in log K, log T, alpha, L within
/// bounds around `initial` (K, T / 5..5, alpha (0.02, 1.98), L in [0, 3 L + 5 P / 2 pi]); K and
/// alpha can be held (options.fixed_K, options.fixed_alpha).
FopdtEstimate refine_fopdt(const FopdtEstimate& initial, const std::vector<LimitCycle>& cycles,
                           const std::vector<bool>& biased, const FopdtRefineOptions& options = {});

}  // namespace fracpp
