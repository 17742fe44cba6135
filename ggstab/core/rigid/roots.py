"""Characteristic roots of the linearized attitude motion, and what they mean.

All roots are in units of the orbit rate Omega (multiply by Omega in rad/s for
dimensional values). From docs/theory.md, Conventions:

* pitch: ``lambda**2 = -3 k_P``;
* roll–yaw: ``lambda**2 = (-b1 ± sqrt(b1**2 - 4 b0)) / 2``.

The roots come in ± pairs. Each of the three modes is represented by its root
``lambda`` with ``Re >= 0`` (and ``Im >= 0`` on the imaginary axis): its real part is
the growth rate and its imaginary part the angular frequency, both over Omega.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ggstab.core.rigid.conditions import conditions
from ggstab.core.rigid.ratios import k_pitch_from_ratios
from ggstab.core.types import ComplexArray, FloatArray

#: Mode names in the order of :func:`mode_roots` and :func:`characteristic_roots`.
#: ``roll-yaw-1`` is the ``+sqrt`` branch (``omega**2 = (b1 - sqrt(disc)) / 2``, the
#: lower roll–yaw frequency when stable); ``roll-yaw-2`` the ``-sqrt`` branch.
MODES = ("pitch", "roll-yaw-1", "roll-yaw-2")


def _principal_root(lam2: ComplexArray) -> ComplexArray:
    # sqrt's principal branch has Re >= 0; on the negative real axis it gives
    # +i*sqrt(|x|) only if the imaginary part is +0, so clear any -0.0 first.
    return np.sqrt(lam2.real + 1j * (lam2.imag + 0.0))


def roll_yaw_lambda_squared(k_R: ArrayLike, k_Y: ArrayLike) -> tuple[ComplexArray, ComplexArray]:
    """Return the two roll–yaw ``lambda**2 / Omega**2`` values.

    Parameters
    ----------
    k_R, k_Y : array_like
        Roll–yaw inertia ratios (dimensionless).

    Returns
    -------
    lam2_1, lam2_2 : ndarray of complex
        ``(-b1 + sqrt(d)) / 2`` and ``(-b1 - sqrt(d)) / 2`` with
        ``d = b1**2 - 4 b0`` (complex square root when ``d < 0``).

    Notes
    -----
    Evaluated without cancellation: the root of larger magnitude is
    ``q = -(b1 + sign(b1) sqrt(d)) / 2`` and the other is ``b0 / q`` (Vieta), as
    in Press et al., *Numerical Recipes*, section 5.6.
    """
    c = conditions(k_R, k_Y)
    return biquadratic_lambda_squared(c.b1, c.b0, c.discriminant)


def biquadratic_lambda_squared(
    b1: ArrayLike, b0: ArrayLike, discriminant: ArrayLike
) -> tuple[ComplexArray, ComplexArray]:
    """Return the two ``lambda**2`` roots of ``x**2 + b1 x + b0`` given ``b1**2 - 4 b0``.

    ``(-b1 + sqrt(d)) / 2`` and ``(-b1 - sqrt(d)) / 2``, without cancellation (see
    :func:`roll_yaw_lambda_squared`); also the roots of a body with a wheel or free rings.
    """
    b1 = np.asarray(b1, dtype=np.float64)
    b0 = np.asarray(b0, dtype=np.float64)
    sq = np.sqrt(np.asarray(discriminant, dtype=np.float64).astype(np.complex128))
    sign = np.where(b1 >= 0.0, 1.0, -1.0)
    q = -(b1 + sign * sq) / 2.0
    with np.errstate(divide="ignore", invalid="ignore"):
        other = np.where(q != 0.0, b0 / np.where(q != 0.0, q, 1.0), 0.0)
    # q is the -sqrt branch when b1 >= 0 and the +sqrt branch when b1 < 0.
    plus = np.where(b1 >= 0.0, other, q)
    minus = np.where(b1 >= 0.0, q, other)
    return plus.astype(np.complex128), minus.astype(np.complex128)


def mode_roots(k_R: ArrayLike, k_Y: ArrayLike, *, k_P: ArrayLike | None = None) -> ComplexArray:
    """Return one representative root per mode, over Omega.

    Parameters
    ----------
    k_R, k_Y : array_like
        Roll–yaw inertia ratios (dimensionless).
    k_P : array_like, optional
        Pitch ratio ``(I1 - I3) / I2``; by default ``(k_Y - k_R) / (1 - k_R k_Y)``,
        which is ``nan`` at the corner ``k_R = k_Y = 1`` (give ``k_P`` there).

    Returns
    -------
    ndarray of complex, shape ``(..., 3)``
        For the modes :data:`MODES`, the root with ``Re >= 0`` (``Im >= 0`` when
        ``Re == 0``). Its negative is the other root of the pair.
    """
    kp = k_pitch_from_ratios(k_R, k_Y) if k_P is None else np.asarray(k_P, dtype=np.float64)
    lam2_1, lam2_2 = roll_yaw_lambda_squared(k_R, k_Y)
    pitch = (-3.0 * kp).astype(np.complex128)
    pitch, lam2_1, lam2_2 = np.broadcast_arrays(pitch, lam2_1, lam2_2)
    return np.stack([_principal_root(lam) for lam in (pitch, lam2_1, lam2_2)], axis=-1)


def characteristic_roots(
    k_R: ArrayLike, k_Y: ArrayLike, *, k_P: ArrayLike | None = None
) -> ComplexArray:
    """Return the six characteristic roots over Omega.

    Parameters
    ----------
    k_R, k_Y : array_like
        Roll–yaw inertia ratios (dimensionless).
    k_P : array_like, optional
        Pitch ratio, as for :func:`mode_roots`.

    Returns
    -------
    ndarray of complex, shape ``(..., 6)``
        ``[p, -p, r1, -r1, r2, -r2]`` where ``p, r1, r2`` are :func:`mode_roots`
        (pitch pair, then the two roll–yaw pairs).

    Examples
    --------
    Psiaki's published example, I = (95, 110, 20) kg m^2 (roll, pitch, yaw):

    >>> from ggstab.core.rigid.ratios import k_ratios
    >>> roots = characteristic_roots(*k_ratios(95.0, 110.0, 20.0))
    >>> [round(float(r.imag), 9) for r in roots[::2]]
    [1.430193884, 0.864158931, 1.950861584]
    """
    m = mode_roots(k_R, k_Y, k_P=k_P)
    return np.stack([m[..., 0], -m[..., 0], m[..., 1], -m[..., 1], m[..., 2], -m[..., 2]], axis=-1)


class ModeSummary(NamedTuple):
    """Frequencies and growth rates of the three modes, over Omega.

    Attributes
    ----------
    frequency : ndarray, shape ``(..., 3)``
        ``|Im lambda| / Omega``: libration (angular) frequency over the orbit rate.
    growth_rate : ndarray, shape ``(..., 3)``
        ``Re lambda / Omega >= 0``: exponential growth rate over the orbit rate
        (0 for a stable mode).
    """

    frequency: FloatArray
    growth_rate: FloatArray


def mode_summary(k_R: ArrayLike, k_Y: ArrayLike, *, k_P: ArrayLike | None = None) -> ModeSummary:
    """Return frequency and growth rate of each mode over Omega.

    Parameters
    ----------
    k_R, k_Y : array_like
        Roll–yaw inertia ratios (dimensionless).
    k_P : array_like, optional
        Pitch ratio, as for :func:`mode_roots`.

    Returns
    -------
    ModeSummary
        Libration period of a stable mode is ``2 pi / (frequency * Omega)``; the
        e-folding time of an unstable one is ``1 / (growth_rate * Omega)``.

    Notes
    -----
    For a stable body, pitch ``omega_p = Omega sqrt(3 k_P)`` and roll–yaw
    ``omega**2 = Omega**2 (b1 ∓ sqrt(b1**2 - 4 b0)) / 2`` (docs/theory.md, Conventions).
    """
    m = mode_roots(k_R, k_Y, k_P=k_P)
    return ModeSummary(frequency=np.abs(m.imag), growth_rate=np.abs(m.real))
