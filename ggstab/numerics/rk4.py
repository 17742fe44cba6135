r"""A batched fixed-step classical Runge–Kutta (RK4) integrator.

The state is an array of shape ``(n_state, *batch)`` and one step advances every
member of the batch, so a grid of 10⁵ cells costs one integration, not 10⁵ solves. The
classical fourth-order scheme (Kutta 1901; Hairer, Nørsett and Wanner, *Solving
Ordinary Differential Equations I*, 2nd ed., 1993, §II.1) with a fixed step
keeps the batch in lock-step (one abscissa per stage for the whole batch) and needs no
dense output. It knows nothing of the equations it integrates; the step count is the
caller's (see :func:`ggstab.core.eccentric.steps.steps_for`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ggstab.numerics.arrays import FloatArray

#: Right-hand side ``f(nu, y) -> dy/dnu`` for a state of shape ``(n_state, *batch)``.
Rhs = Callable[[float, FloatArray], FloatArray]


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
