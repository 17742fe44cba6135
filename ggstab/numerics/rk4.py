r"""A batched fixed-step Runge–Kutta integrator over the true anomaly.

Every Floquet computation here integrates a whole grid of cells at once: the state
is an array of shape ``(n_state, *batch)`` and one step advances every cell, so a
chart of 10⁵ cells costs one integration, not 10⁵ solves. The classical fourth-
order Runge–Kutta scheme with a fixed step is used because a fixed step keeps the
cells in lock-step (one ν per stage for the whole batch) and a monodromy over one
orbit needs no dense output.

The step count comes from :func:`steps_for`: the coefficients of the equations
vary like ``1 / (1 + e cos ν)``, sharpest at apoapsis, where the ν-width of the
fast part scales like ``sqrt(1 - e)``; the count scales like its inverse. The
tests show traces converged to better than 1e-7 at the default counts (halving
the step changes them by less than that).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ggstab.numerics.arrays import FloatArray

#: Right-hand side ``f(nu, y) -> dy/dnu`` for a state of shape ``(n_state, *batch)``.
Rhs = Callable[[float, FloatArray], FloatArray]

#: Steps per orbit (2π of true anomaly) at e = 0; the count grows as 1/sqrt(1 - e).
BASE_STEPS = 720
#: Largest eccentricity the integrator is used for: beyond it the apoapsis
#: coefficients (1 / (1 - e)) need step counts that no chart can afford.
MAX_ECCENTRICITY = 0.99


def steps_for(e_max: float, base: int = BASE_STEPS) -> int:
    """Return the RK4 step count per orbit for eccentricities up to ``e_max``.

    Parameters
    ----------
    e_max : float
        Largest eccentricity in the batch, in ``[0, MAX_ECCENTRICITY]``.
    base : int, optional
        Steps at e = 0.

    Returns
    -------
    int
        An even step count (so that a half orbit is a whole number of steps).

    Examples
    --------
    >>> steps_for(0.0), steps_for(0.75)
    (720, 1440)
    """
    if not 0.0 <= e_max <= MAX_ECCENTRICITY:
        raise ValueError(f"e_max must be in [0, {MAX_ECCENTRICITY}], got {e_max}")
    n = math.ceil(base / math.sqrt(1.0 - e_max))
    return n + (n % 2)


def rk4(
    rhs: Rhs,
    y0: FloatArray,
    nu_end: float,
    steps: int,
    observe: Callable[[float, FloatArray], None] | None = None,
) -> FloatArray:
    """Integrate ``dy/dnu = rhs(nu, y)`` from ν = 0 to ``nu_end`` in fixed RK4 steps.

    Parameters
    ----------
    rhs : callable
        ``rhs(nu, y)`` returning an array shaped like ``y``.
    y0 : ndarray, shape ``(n_state, *batch)``
        Initial state of every cell.
    nu_end : float
        Final true anomaly (rad).
    steps : int
        Number of equal steps.
    observe : callable, optional
        Called as ``observe(nu, y)`` after every step (e.g. to track a maximum).

    Returns
    -------
    ndarray
        The state at ``nu_end``.
    """
    h = nu_end / steps
    y = np.array(y0, dtype=np.float64, copy=True)
    for i in range(steps):
        nu = i * h
        k1 = rhs(nu, y)
        k2 = rhs(nu + 0.5 * h, y + (0.5 * h) * k1)
        k3 = rhs(nu + 0.5 * h, y + (0.5 * h) * k2)
        k4 = rhs(nu + h, y + h * k3)
        y += (h / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)
        if observe is not None:
            observe(nu + h, y)
    return y
