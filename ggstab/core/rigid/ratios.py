r"""Inertia ratios k_R, k_Y, k_P and the bodies they describe.

Convention (Schaub and Junkins' naming, docs/theory.md, Conventions): I1, I2, I3 are
the principal moments about the body axes that point along-track (roll axis, o1),
along the orbit normal (pitch axis, o2) and along the local vertical (yaw axis, o3).

.. math::

    k_R = (I_2 - I_1) / I_3, \qquad k_Y = (I_2 - I_3) / I_1, \qquad
    k_P = (I_1 - I_3) / I_2

Beware the mnemonic: k_Y has the *roll* moment in its denominator and sets the roll
stiffness; k_R has the *yaw* moment and sets the yaw stiffness. In other sources:
Hughes k1 = k_Y, k3 = k_R, k2 = k_P; Sidi sigma_x = k_Y, sigma_z = k_R.

Every function broadcasts over numpy arrays and accepts scalars.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ggstab.core.types import FloatArray


def k_ratios(i1: ArrayLike, i2: ArrayLike, i3: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Return the roll–yaw inertia ratios ``(k_R, k_Y)``.

    Parameters
    ----------
    i1, i2, i3 : array_like
        Principal moments about the roll (along-track), pitch (orbit-normal) and
        yaw (radial) axes (kg m^2, or any common unit: only ratios matter).

    Returns
    -------
    k_R, k_Y : ndarray
        ``k_R = (I2 - I1) / I3`` and ``k_Y = (I2 - I3) / I1`` (dimensionless).

    Notes
    -----
    Schaub and Junkins, *Analytical Mechanics of Space Systems* (4th ed., AIAA,
    2018), gravity-gradient stabilization; docs/theory.md, Conventions.

    Examples
    --------
    >>> k_R, k_Y = k_ratios(95.0, 110.0, 20.0)
    >>> float(k_R), round(float(k_Y), 6)
    (0.75, 0.947368)
    """
    a1, a2, a3 = (np.asarray(i, dtype=np.float64) for i in (i1, i2, i3))
    return (a2 - a1) / a3, (a2 - a3) / a1


def k_pitch(i1: ArrayLike, i2: ArrayLike, i3: ArrayLike) -> FloatArray:
    """Return the pitch inertia ratio ``k_P = (I1 - I3) / I2``.

    Parameters
    ----------
    i1, i2, i3 : array_like
        Principal moments about the roll, pitch and yaw axes (kg m^2).

    Returns
    -------
    ndarray
        k_P (dimensionless); pitch is stable iff ``k_P > 0``.
    """
    a1, a2, a3 = (np.asarray(i, dtype=np.float64) for i in (i1, i2, i3))
    return (a1 - a3) / a2


def k_pitch_from_ratios(k_R: ArrayLike, k_Y: ArrayLike) -> FloatArray:
    """Return ``k_P`` from the roll–yaw ratios.

    .. math:: k_P = (k_Y - k_R) / (1 - k_R k_Y)

    The denominator vanishes only at the corners (1, 1) and (-1, -1) of the
    physical square, where the pitch moment is zero; the result is then ``nan``
    (or ``inf``) as numpy gives it.

    Parameters
    ----------
    k_R, k_Y : array_like
        Roll–yaw inertia ratios (dimensionless).

    Returns
    -------
    ndarray
        k_P (dimensionless).
    """
    kr = np.asarray(k_R, dtype=np.float64)
    ky = np.asarray(k_Y, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        return (ky - kr) / (1.0 - kr * ky)


def moments_from_ratios(k_R: ArrayLike, k_Y: ArrayLike) -> FloatArray:
    """Return principal moments with the given ratios, normalized to sum to 1.

    .. math:: I_1 : I_2 : I_3 = (1 - k_R) : (1 - k_R k_Y) : (1 - k_Y)

    Inverting the ratio definitions leaves one free scale; this picks
    ``I1 + I2 + I3 = 1``. Every point of the open square ``|k_R|, |k_Y| < 1`` is a
    real body and only those are; edges are flat plates (-1) or thin rods (+1).

    Parameters
    ----------
    k_R, k_Y : array_like
        Roll–yaw inertia ratios (dimensionless).

    Returns
    -------
    ndarray, shape ``(..., 3)``
        ``(I1, I2, I3)`` along the last axis.
    """
    kr, ky = np.broadcast_arrays(
        np.asarray(k_R, dtype=np.float64), np.asarray(k_Y, dtype=np.float64)
    )
    moments = np.stack([1.0 - kr, 1.0 - kr * ky, 1.0 - ky], axis=-1)
    return np.asarray(moments / moments.sum(axis=-1, keepdims=True), dtype=np.float64)


def is_physical(k_R: ArrayLike, k_Y: ArrayLike, atol: float = 0.0) -> NDArray[np.bool_]:
    """Return whether ``(k_R, k_Y)`` lies in the closed physical square.

    ``|k_R| <= 1`` and ``|k_Y| <= 1`` is equivalent to positive moments obeying
    the triangle inequality (equality on an edge: a flat plate or a thin rod).
    ``nan`` is not physical.

    Parameters
    ----------
    k_R, k_Y : array_like
        Roll–yaw inertia ratios (dimensionless).
    atol : float, optional
        Widen the square to ``|k| <= 1 + atol`` (the classifier's critical band).

    Returns
    -------
    ndarray of bool
    """
    kr = np.asarray(k_R, dtype=np.float64)
    ky = np.asarray(k_Y, dtype=np.float64)
    limit = 1.0 + atol
    return np.asarray((np.abs(kr) <= limit) & (np.abs(ky) <= limit), dtype=np.bool_)
