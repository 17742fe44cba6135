"""Orientation search: which principal axis to fly along which orbit axis.

Every relative equilibrium has the principal axes on the orbit axes; there are six
ways to assign three principal axes to (roll, pitch, yaw) = (along-track, orbit
normal, radial). Sign flips do not change stability. This module classifies all
six and picks the one to fly (docs/commands/check.md works the Shuttle example).
"""

from __future__ import annotations

from itertools import permutations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ggstab.core.rigid.classifier import classify
from ggstab.core.rigid.margin import stability_margin
from ggstab.core.rigid.ratios import k_pitch, k_ratios
from ggstab.core.rigid.regions import Region
from ggstab.core.types import FloatArray

#: The six assignments as ``(roll, pitch, yaw)`` body-axis indices (0-based); the
#: first is the identity, the body flown as configured.
PERMUTATIONS: tuple[tuple[int, int, int], ...] = tuple(permutations(range(3)))  # type: ignore[arg-type]


def orientation_table(
    moments: ArrayLike,
) -> tuple[FloatArray, FloatArray, NDArray[np.int8], FloatArray]:
    """Classify all six axis assignments of principal moments.

    Parameters
    ----------
    moments : array_like, shape ``(..., 3)``
        Principal moments (kg m^2) of body axes b1, b2, b3.

    Returns
    -------
    k_R, k_Y, codes, margins : ndarray, shape ``(..., 6)``
        For each assignment of :data:`PERMUTATIONS`, the ratios of the moments on
        (roll, pitch, yaw), the region code and the signed stability margin.
    """
    m = np.asarray(moments, dtype=np.float64)
    p = np.array(PERMUTATIONS)
    i1, i2, i3 = m[..., p[:, 0]], m[..., p[:, 1]], m[..., p[:, 2]]
    k_R, k_Y = k_ratios(i1, i2, i3)
    k_P = k_pitch(i1, i2, i3)
    return k_R, k_Y, classify(k_R, k_Y, k_P=k_P), stability_margin(k_R, k_Y, k_P=k_P)


def recommend(codes: ArrayLike, margins: ArrayLike) -> NDArray[np.intp]:
    """Pick the assignment to fly: stable, Lagrange before DeBra–Delp, then largest margin.

    Lagrange is preferred because it survives energy dissipation (it is a minimum
    of the energy-like integral); DeBra–Delp is only gyroscopically stable.

    Parameters
    ----------
    codes, margins : array_like, shape ``(..., 6)``
        Output of :func:`orientation_table`.

    Returns
    -------
    ndarray of int
        Index into :data:`PERMUTATIONS`, or -1 where no assignment is stable.
    """
    c = np.asarray(codes)
    score = np.where(c == Region.LAGRANGE, 10.0, np.where(c == Region.DEBRA_DELP, 5.0, -np.inf))
    score = score + np.nan_to_num(np.asarray(margins, dtype=np.float64))
    best = np.argmax(score, axis=-1)
    return np.where(np.isfinite(np.max(score, axis=-1)), best, -1)
