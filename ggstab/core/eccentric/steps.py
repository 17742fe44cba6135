r"""RK4 steps per orbit for the Floquet integrations over the true anomaly.

Every Floquet computation of :mod:`ggstab.core.eccentric` integrates a whole grid of
cells at once with the batched fixed-step integrator :func:`ggstab.numerics.rk4.rk4`.
The coefficients of the equations vary like ``1 / (1 + e cos ν)``, sharpest at
apoapsis, where the ν-width of the fast part scales like ``sqrt(1 - e)``; the step
count scales like its inverse. The tests show traces converged to better than 1e-7 at
the default counts (halving the step changes them by less than that).
"""

from __future__ import annotations

import math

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
