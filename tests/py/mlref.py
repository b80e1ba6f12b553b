"""Mittag-Leffler reference values for the tests: the power series summed in mpmath, independent
of fracpp's algorithms."""
import functools

import mpmath


@functools.lru_cache(maxsize=None)
def _inverse_gammas(alpha, beta, dps, terms):
    with mpmath.workdps(dps):
        return tuple(1 / mpmath.gamma(alpha * k + beta) for k in range(terms))


def mittag_leffler_series(z, alpha, beta=1.0, dps=40, terms=600, tol=1e-25):
    """E_{alpha,beta}(z) = sum_k z^k / Gamma(alpha k + beta) (an mpmath number), summed at
    ``dps`` digits until a term falls below ``tol`` (after the first ten). Enough digits must
    cover the cancellation: the terms peak near e^(|z|^(1/alpha)). Raises AssertionError when
    ``terms`` terms do not converge."""
    with mpmath.workdps(dps):
        z = mpmath.mpmathify(z)
        acc, zk = mpmath.mpf(0), mpmath.mpf(1)
        for k, c in enumerate(_inverse_gammas(float(alpha), float(beta), dps, terms)):
            term = zk * c
            acc += term
            if k > 10 and abs(term) < tol:
                return +acc
            zk *= z
    raise AssertionError(f"the Mittag-Leffler series did not converge in {terms} terms at z = {z}")
