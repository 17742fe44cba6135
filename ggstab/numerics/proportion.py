"""Confidence intervals of a binomial proportion (physics-free).

One implementation of the Wilson score interval for every count a report gives a
share of: the stable fraction of a sweep, and the share of simulated cases in each
motion class or ending upright.
"""

from __future__ import annotations

import math

#: Two-sided 95 % normal quantile, Φ⁻¹(0.975).
Z95 = 1.959963984540054


def wilson_interval(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    r"""Return the Wilson score interval of a binomial proportion.

    .. math:: \frac{\hat p + z^2/2n \pm z\sqrt{\hat p(1-\hat p)/n + z^2/4n^2}}{1 + z^2/n},
       \qquad \hat p = \text{successes}/n

    (E. B. Wilson, *J. Amer. Statist. Assoc.* 22, 209–212, 1927; method 3 of
    R. G. Newcombe, *Statistics in Medicine* 17, 857–872, 1998.) Unlike the normal
    approximation it stays inside [0, 1] and is sensible at 0 or n successes, where
    its bound is exactly 0 (or 1).

    Parameters
    ----------
    successes, n : int
        Successes and trials, ``0 <= successes <= n``.
    z : float, optional
        Normal quantile (default 95 %, two-sided).

    Returns
    -------
    (float, float)
        Lower and upper end; (0, 1) when ``n`` is 0 (nothing observed).

    Raises
    ------
    ValueError
        If ``successes`` is outside [0, n].

    Examples
    --------
    Newcombe's Table I, 81 of 263:

    >>> lo, hi = wilson_interval(81, 263)
    >>> round(lo, 4), round(hi, 4)
    (0.2553, 0.3662)
    >>> wilson_interval(0, 200)[0], wilson_interval(200, 200)[1]
    (0.0, 1.0)
    """
    if not 0 <= successes <= n:
        raise ValueError(f"expected 0 <= successes <= n, got {successes} of {n}")
    if n == 0:
        return (0.0, 1.0)
    p = successes / n
    centre = p + z * z / (2 * n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    denom = 1 + z * z / n
    # At 0 (or n) successes the bound is exactly 0 (or 1); the formula leaves rounding.
    low = 0.0 if successes == 0 else max(0.0, (centre - half) / denom)
    high = 1.0 if successes == n else min(1.0, (centre + half) / denom)
    return (low, high)
