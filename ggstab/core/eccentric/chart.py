"""Stability charts for eccentric orbits: the (k_P, e) pitch chart and the k-plane at one e.

Both evaluate every cell of a grid in batched integrations (:func:`ggstab.numerics.rk4.rk4`): the
cells are cut into chunks of :data:`CHUNK` only to bound memory, never integrated
one by one. Cells are sampled at their centres, as the circular map's are.
"""

from __future__ import annotations

from collections.abc import Callable
from enum import IntEnum
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ggstab.core.eccentric.periodic import periodic_pitch
from ggstab.core.eccentric.pitch import check_eccentricity, linear_pitch
from ggstab.core.eccentric.roll_yaw import roll_yaw_floquet
from ggstab.core.eccentric.steps import steps_for
from ggstab.core.rigid.ratios import is_physical, k_pitch_from_ratios
from ggstab.core.types import BoolArray, FloatArray

#: Cells integrated together at most (memory: a few hundred bytes per cell and state).
CHUNK = 32768

#: Progress callback: called with the number of cells just finished.
Progress = Callable[[int], None]


def centres(lo: float, hi: float, n: int) -> FloatArray:
    """Return ``n`` cell centres spanning ``[lo, hi]``."""
    return np.asarray(lo + (np.arange(n) + 0.5) * ((hi - lo) / n), dtype=np.float64)


class PitchChart(NamedTuple):
    """The (k_P, e) pitch chart; arrays of shape ``(n_e, n_k)`` (rows e, columns k_P).

    Attributes
    ----------
    k_P, e : ndarray
        Cell centres along each axis (1-D).
    linear_trace, linear_stable : ndarray
        Monodromy trace and verdict of the linear equation about θ = 0.
    periodic_trace, periodic_stable : ndarray
        The same about the forced periodic libration (NaN and False where it is not
        found or not unique).
    known : ndarray of bool
        The periodic libration was found and is unique.
    amplitude_rad : ndarray
        Its amplitude (NaN where not known).
    steps : int
        RK4 steps per orbit.
    """

    k_P: FloatArray
    e: FloatArray
    linear_trace: FloatArray
    linear_stable: BoolArray
    periodic_trace: FloatArray
    periodic_stable: BoolArray
    known: BoolArray
    amplitude_rad: FloatArray
    steps: int


def _chunks(n: int) -> list[slice]:
    return [slice(i, min(i + CHUNK, n)) for i in range(0, n, CHUNK)]


def pitch_chart(
    k_P: FloatArray,
    e: FloatArray,
    periodic: bool = True,
    steps: int | None = None,
    progress: Progress | None = None,
) -> PitchChart:
    """Evaluate the pitch chart on the grid ``k_P`` (columns) × ``e`` (rows).

    Parameters
    ----------
    k_P, e : ndarray, 1-D
        Cell centres.
    periodic : bool, optional
        Also find the periodic libration and its verdict (the costly part); without,
        the periodic arrays are NaN / False.
    steps : int, optional
        RK4 steps per orbit (default from the largest e).
    progress : callable, optional
        Called with the number of cells finished, chunk by chunk.

    Returns
    -------
    PitchChart
    """
    kk, ee = np.meshgrid(np.asarray(k_P, float), np.asarray(e, float))
    k, ecc = kk.ravel(), ee.ravel()
    n = steps if steps is not None else steps_for(check_eccentricity(ecc))
    n += n % 2
    lt = np.full(k.size, np.nan)
    ls = np.zeros(k.size, dtype=np.bool_)
    pt = np.full(k.size, np.nan)
    amp = np.full(k.size, np.nan)
    known = np.zeros(k.size, dtype=np.bool_)
    ps = np.zeros(k.size, dtype=np.bool_)
    for part in _chunks(k.size):
        lin = linear_pitch(k[part], ecc[part], n)
        lt[part], ls[part] = lin.trace, lin.stable
        if periodic:
            r = periodic_pitch(k[part], ecc[part], n)
            ok = r.found & r.unique
            known[part] = ok
            pt[part] = np.where(ok, r.trace, np.nan)
            amp[part] = np.where(ok, r.amplitude_rad, np.nan)
            ps[part] = ok & r.stable
        if progress is not None:
            progress(part.stop - part.start)
    shape = kk.shape
    return PitchChart(
        np.asarray(k_P, float),
        np.asarray(e, float),
        lt.reshape(shape),
        ls.reshape(shape),
        pt.reshape(shape),
        ps.reshape(shape),
        known.reshape(shape),
        amp.reshape(shape),
        n,
    )


class PlaneCode(IntEnum):
    """Cell codes of the k-plane in an eccentric orbit (int8 in rasters)."""

    NONPHYSICAL = 0
    STABLE = 1
    PITCH = 2  # pitch unstable about its periodic libration
    PITCH_NO_LIBRATION = 3  # no (unique) forced periodic libration
    ROLL_YAW = 4
    PITCH_AND_ROLL_YAW = 5
    NO_LIBRATION_AND_ROLL_YAW = 6


def eccentric_plane(
    k_Y: FloatArray,
    k_R: FloatArray,
    e: float,
    steps: int | None = None,
    progress: Progress | None = None,
) -> NDArray[np.int8]:
    """Classify the (k_Y, k_R) plane in an orbit of eccentricity ``e``.

    Each physical cell's body has k_P = (k_Y − k_R)/(1 − k_R k_Y); its pitch is
    judged about its forced periodic libration and its roll–yaw by the Floquet
    multipliers of the linear periodic-coefficient equations.

    Parameters
    ----------
    k_Y, k_R : ndarray, 1-D
        Cell centres (columns k_Y, rows k_R).
    e : float
        Eccentricity.
    steps : int, optional
        RK4 steps per orbit.
    progress : callable, optional
        Called with the number of cells finished.

    Returns
    -------
    ndarray of int8, shape ``(len(k_R), len(k_Y))``
        :class:`PlaneCode` values.
    """
    ky, kr = np.meshgrid(np.asarray(k_Y, float), np.asarray(k_R, float))
    codes = np.zeros(ky.shape, dtype=np.int8).ravel()
    kyf, krf = ky.ravel(), kr.ravel()
    kp = k_pitch_from_ratios(krf, kyf)
    live = np.flatnonzero(
        is_physical(krf, kyf) & np.isfinite(kp) & (np.abs(krf) < 1) & (np.abs(kyf) < 1)
    )
    n = steps if steps is not None else steps_for(check_eccentricity(np.array([e])))
    n += n % 2
    for part in _chunks(live.size):
        idx = live[part]
        pitch = periodic_pitch(kp[idx], e, n)
        ry = roll_yaw_floquet(krf[idx], kyf[idx], e, n).stable
        known = pitch.found & pitch.unique
        p_bad = known & ~pitch.stable
        p_none = ~known
        code = np.full(idx.size, PlaneCode.STABLE, dtype=np.int8)
        code[p_bad] = PlaneCode.PITCH
        code[p_none] = PlaneCode.PITCH_NO_LIBRATION
        code[~ry] = PlaneCode.ROLL_YAW
        code[p_bad & ~ry] = PlaneCode.PITCH_AND_ROLL_YAW
        code[p_none & ~ry] = PlaneCode.NO_LIBRATION_AND_ROLL_YAW
        codes[idx] = code
        if progress is not None:
            progress(idx.size)
    return codes.reshape(ky.shape)
