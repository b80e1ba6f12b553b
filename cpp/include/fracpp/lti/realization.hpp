#pragma once
/// \file
/// The one commensurate realization of fracpp: the controllable canonical pseudo state space
///   D^q x = A x + B u,  y = C x + D u
/// in sigma = s^q of a delay-free, proper, commensurate Fotf (dissertation eqs. 2.95-2.96 read
/// backwards), and of an n x m matrix of them on one common base order (one block per element,
/// stacked). Both FoStateSpace.from_tf and the time responses' "solver"/"rational" methods use it.
///
/// Base order. Every exponent is p / lambda (definition 3, commensurate_order()) with lambda the
/// lcm of the denominators over all elements; q0 = gcd(p) / lambda is the largest order of which
/// every exponent is an integer multiple. The realization needs q in (0, 2) (the Caputo order
/// accepted by FractionalStepper, simulate_rational, solve_linear_fode and linear_fode_exact), so
/// q0 >= 2 is divided by k = floor(q0 / 2) + 1, the smallest integer with q0 / k < 2. Any integer
/// divisor keeps every exponent an integer multiple of q; the smallest one gives the largest
/// admissible q, hence the fewest states (n = degree / q). The former "halve while q >= 2" rule of
/// timeresp.py agreed for q0 < 4 and gave up to twice the states above (q0 = 5: 1.25 and 16 states
/// per s^20 against 5/3 and 12).

#include <vector>

#include <Eigen/Dense>

#include "fracpp/lti/fotf.hpp"

namespace fracpp {

/// A pseudo state space of commensurate order alpha = q in (0, 2) (controllable canonical form).
struct CommensurateRealization {
  Eigen::MatrixXd A, B, C, D;
  double alpha = 1.0;
  int lambda = 1;  ///< the exponents' common denominator (fundamental order 1 / lambda)
};

/// The common base order q in (0, 2) of the elements (see the file comment). Each element must be
/// delay-free, proper and commensurate (commensurate_order(G, max_denominator, tolerance)), and
/// some element must have a denominator of positive degree. Throws std::invalid_argument naming
/// the first element that fails (by its row-major index when there are several).
double common_base_order(const std::vector<Fotf>& elements, int max_denominator = 1000, double tolerance = 1e-9);

/// SISO: b(sigma) / a(sigma) with monic a of degree n gives A the companion of a (last row
/// -a_0 .. -a_{n-1}), B = e_n, C = [b_0 - a_0 b_n, ..., b_{n-1} - a_{n-1} b_n], D = b_n.
/// Throws std::invalid_argument as common_base_order() does.
CommensurateRealization commensurate_realization(const Fotf& G, int max_denominator = 1000,
                                                 double tolerance = 1e-9);

/// n x m matrix of elements (row-major: element (i, j) at i * ninputs + j): each element's block
/// (its own companion form in the common sigma = s^q) on the diagonal of A, input j driving the
/// blocks of column j, output i summing the blocks of row i. Static gains add no state. Not
/// minimal: the order is the sum of the elements' degrees in sigma.
CommensurateRealization commensurate_realization(const std::vector<Fotf>& elements, int noutputs, int ninputs,
                                                 int max_denominator = 1000, double tolerance = 1e-9);

}  // namespace fracpp
