r"""The closed-form linear stability conditions of the gravity-gradient equilibrium.

Linearized about the orbit frame (docs/theory.md, Conventions), pitch decouples,

.. math:: \ddot\theta + 3\Omega^2 k_P\,\theta = 0,

and roll–yaw obey the biquadratic characteristic equation

.. math:: \lambda^4 + b_1 \Omega^2 \lambda^2 + b_0 \Omega^4 = 0,\qquad
          b_1 = 1 + 3 k_Y + k_R k_Y,\qquad b_0 = 4 k_R k_Y.

The equilibrium is linearly stable (all six roots distinct and on the imaginary
axis) iff, all strictly,

* pitch: ``k_Y - k_R > 0`` (equivalently ``I1 > I3``, ``k_P > 0``);
* roll–yaw: ``b0 > 0``, ``b1 > 0`` and ``b1**2 - 4*b0 > 0``.

Equality in any condition is critical: zero or repeated roots, with secular drift
or Jordan-block growth.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ggstab.core.types import FloatArray


class Conditions(NamedTuple):
    """The four condition values whose signs decide linear stability.

    Attributes
    ----------
    pitch : ndarray
        ``k_Y - k_R``; positive iff pitch is stable. Same sign as ``k_P``.
    b1 : ndarray
        ``1 + 3 k_Y + k_R k_Y``, the lambda^2 coefficient over Omega^2.
    b0 : ndarray
        ``4 k_R k_Y``, the constant coefficient over Omega^4.
    discriminant : ndarray
        ``b1**2 - 4 b0 = (1 + 3 k_Y + k_R k_Y)**2 - 16 k_R k_Y``.
    """

    pitch: FloatArray
    b1: FloatArray
    b0: FloatArray
    discriminant: FloatArray


def conditions(k_R: ArrayLike, k_Y: ArrayLike) -> Conditions:
    """Evaluate the stability condition functions at ``(k_R, k_Y)``.

    Parameters
    ----------
    k_R, k_Y : array_like
        Roll–yaw inertia ratios (dimensionless); broadcast together.

    Returns
    -------
    Conditions
        ``pitch = k_Y - k_R``, ``b1 = 1 + 3 k_Y + k_R k_Y``, ``b0 = 4 k_R k_Y``
        and ``discriminant = b1**2 - 4 b0``. Stable iff all four are > 0.

    Notes
    -----
    Schaub and Junkins, *Analytical Mechanics of Space Systems*, gravity-gradient
    stability; Hughes, *Spacecraft Attitude Dynamics*, ch. 9 (with Hughes
    k1 = k_Y, k3 = k_R).

    Examples
    --------
    >>> c = conditions(0.75, 0.9)
    >>> [round(float(v), 4) for v in c]
    [0.15, 4.375, 2.7, 8.3406]
    """
    kr, ky = np.broadcast_arrays(
        np.asarray(k_R, dtype=np.float64), np.asarray(k_Y, dtype=np.float64)
    )
    b1 = 1.0 + 3.0 * ky + kr * ky
    b0 = 4.0 * kr * ky
    return Conditions(pitch=ky - kr, b1=b1, b0=b0, discriminant=b1 * b1 - 4.0 * b0)


def discriminant_curve_k_R(k_Y: ArrayLike) -> FloatArray:
    r"""Return k_R on the third-quadrant branch of the curve ``b1**2 = 4 b0``.

    .. math:: k_R = \left(2 - \sqrt{3 (1 - k_Y)}\right)^2 / k_Y

    Solving ``1 + 3 k_Y + k_R k_Y = 4 sqrt(k_R k_Y)`` (the branch with ``b1 > 0``)
    for k_R. For ``k_Y`` in ``[(3 sqrt 5 - 7)/2, sqrt 6 - 5/2]`` it bounds the
    DeBra–Delp region from the diagonal down to the edge ``k_R = -1``.

    Parameters
    ----------
    k_Y : array_like
        Negative k_Y values (dimensionless).

    Returns
    -------
    ndarray
        The k_R of the curve (negative).
    """
    ky = np.asarray(k_Y, dtype=np.float64)
    # (2 - s)**2 = (4 - s**2)**2 / (2 + s)**2 with s**2 = 3 (1 - k_Y): the same value
    # without the cancellation of 2 - s near k_Y = -1/3.
    with np.errstate(divide="ignore", invalid="ignore"):
        return (1.0 + 3.0 * ky) ** 2 / (ky * (2.0 + np.sqrt(3.0 * (1.0 - ky))) ** 2)
