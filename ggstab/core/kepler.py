r"""Kepler's equation: where a body is on an elliptic orbit at a given time, vectorized.

Time is the mean anomaly ``M = n (t − t_p)`` (n the mean motion, t_p the time of
perigee), so in orbit-rate units τ = n t with perigee at τ = 0, ``M = τ``. The
eccentric anomaly E solves ``E − e sin E = M`` (Vallado, *Fundamentals of
Astrodynamics and Applications*, 4th ed., algorithm 2). From it,

.. math:: \frac{r}{a} = 1 - e\cos E,\qquad
          \frac{\dot\nu}{n} = \frac{\sqrt{1 - e^2}}{(1 - e\cos E)^2},\qquad
          \tan\frac{\nu}{2} = \sqrt{\frac{1 + e}{1 - e}}\,\tan\frac{E}{2},

the distance, the rate of the orbit frame (the true anomaly's rate over the mean
motion) and the true anomaly itself.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ggstab.core.types import FloatArray

#: Newton iterations at most: from the starting value below, e <= 0.99 converges to
#: round-off in fewer than 10 (tested over e and M).
MAX_ITERATIONS = 50


def eccentric_anomaly(mean_anomaly: ArrayLike, eccentricity: ArrayLike) -> FloatArray:
    """Solve Kepler's equation ``E − e sin E = M`` for E.

    Parameters
    ----------
    mean_anomaly : array_like
        M (rad), any real value.
    eccentricity : array_like
        e in [0, 1), broadcast against M.

    Returns
    -------
    ndarray
        E (rad), in the same revolution as M (``E − M`` is within ``e`` of 0); exactly
        M where e = 0.

    Examples
    --------
    >>> round(float(eccentric_anomaly(1.0, 0.5)), 12)
    1.498701133518
    """
    m = np.asarray(mean_anomaly, dtype=np.float64)
    e = np.asarray(eccentricity, dtype=np.float64)
    m, e = np.broadcast_arrays(m, e)
    # Reduce to [−π, π) so the guess is good, and add the revolutions back at the end.
    turns = np.floor((m + np.pi) / (2.0 * np.pi))
    reduced = m - 2.0 * np.pi * turns
    # Vallado's starting value E0 = M ± e (the sign of the reduced M): Newton's method
    # converges from it for every e < 1, monotonically after the first step.
    eccentric = np.asarray(reduced + e * np.sign(reduced), dtype=np.float64)
    for _ in range(MAX_ITERATIONS):
        f = eccentric - e * np.sin(eccentric) - reduced
        step = f / (1.0 - e * np.cos(eccentric))
        eccentric = eccentric - step
        if not np.any(np.abs(step) > 4e-16 * (1.0 + np.abs(eccentric))):
            break
    return np.asarray(np.where(e == 0.0, m, eccentric + 2.0 * np.pi * turns), dtype=np.float64)


def orbit_state(
    mean_anomaly: ArrayLike, eccentricity: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return the true anomaly, ``a / r`` and ``ν̇ / n`` at the given mean anomalies.

    Parameters
    ----------
    mean_anomaly : array_like
        M = τ (rad) with perigee at 0.
    eccentricity : array_like
        e in [0, 1).

    Returns
    -------
    nu, a_over_r, nu_rate : ndarray
        ν (rad, continuous in M: it gains 2π per orbit), a/r and ν̇/n. At e = 0 they
        are exactly M, 1 and 1.

    Examples
    --------
    At perigee the orbit frame turns fastest, at ``(1 + e)² / (1 − e²)^{3/2}`` n:

    >>> nu, a_r, rate = orbit_state(0.0, 0.1)
    >>> float(nu), round(float(a_r), 12), round(float(rate), 12)
    (0.0, 1.111111111111, 1.228379551983)
    """
    e = np.asarray(eccentricity, dtype=np.float64)
    big_e = eccentric_anomaly(mean_anomaly, e)
    e = np.broadcast_to(e, big_e.shape)
    one_minus = 1.0 - e * np.cos(big_e)
    a_over_r = 1.0 / one_minus
    nu_rate = np.sqrt(1.0 - e * e) * a_over_r * a_over_r
    # ν − E = 2 atan(β sin E / (1 − β cos E)), β = e / (1 + √(1 − e²)): continuous in E.
    beta = e / (1.0 + np.sqrt(1.0 - e * e))
    nu = big_e + 2.0 * np.arctan2(beta * np.sin(big_e), 1.0 - beta * np.cos(big_e))
    circular = e == 0.0
    m = np.broadcast_to(np.asarray(mean_anomaly, dtype=np.float64), big_e.shape)
    return (
        np.asarray(np.where(circular, m, nu), dtype=np.float64),
        np.asarray(np.where(circular, 1.0, a_over_r), dtype=np.float64),
        np.asarray(np.where(circular, 1.0, nu_rate), dtype=np.float64),
    )
