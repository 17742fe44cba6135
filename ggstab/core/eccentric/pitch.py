r"""Planar pitch in an eccentric orbit: the linear equation about θ = 0.

With the true anomaly ν as the independent variable, the planar pitch angle θ of
a rigid body whose principal axes are on the orbit axes obeys (Beletskii 1966;
Modi and Brereton 1969, AIAA J. 7(7); docs/eccentric.md)

.. math::

    (1 + e\cos\nu)\,\theta'' - 2e\sin\nu\,(\theta' + 1) + 3k_P\sin\theta\cos\theta = 0,

``' = d/dν``, k_P = (I1 − I3)/I2. The term ``−2e sin ν`` comes from the varying
orbit rate ν̇ (the orbit frame's angular acceleration), so θ = 0 is not a solution
when e > 0: the body is forced. Linearized about θ = 0,

.. math:: (1 + e\cos\nu)\,\theta'' - 2e\sin\nu\,\theta' + 3k_P\theta = 2e\sin\nu .

Its homogeneous part is the first stability question (Floquet over one orbit, a
2×2 monodromy; unstable iff |trace| > 2). With u = (1 + e cos ν) θ it becomes
Hill's equation ``u'' + [1 + (3k_P − 1)/(1 + e cos ν)] u = 0``, whose main
instability band starts at k_P = 1/12 (edges 1/12 ∓ e/8 to first order in e) and
whose second band vanishes identically at k_P = 1/3 (coexistence: u'' + u = 0).
The first-order forced solution is θ ≈ 2e sin ν / (3k_P − 1): resonant at
k_P = 1/3, where the pitch frequency sqrt(3 k_P) equals the orbit rate.

Liouville: the first-order system has trace 2e sin ν / (1 + e cos ν) =
−2 ρ'/ρ with ρ = 1 + e cos ν, so det Φ(ν) = (ρ(0)/ρ(ν))² and det M = 1 over an orbit.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ggstab.core.eccentric.steps import MAX_ECCENTRICITY, steps_for
from ggstab.core.types import BoolArray, FloatArray
from ggstab.numerics.rk4 import rk4

#: Half-width of the band around |trace| = 2 where a 2×2 monodromy is a band edge
#: (critical): well above the RK4 error of the traces (about 1e-7 relative at the
#: default step counts), well below any band that matters (a growth of 1e-3 per orbit).
TRACE_TOL = 1e-6
#: Largest entry of M ∓ I at which a monodromy at a band edge is ±I itself
#: (coexistence: bounded) rather than a Jordan block (secular growth).
COEXISTENCE_TOL = 1e-6


def forced_amplitude_first_order(k_P: ArrayLike, e: ArrayLike) -> FloatArray:
    """Return the first-order forced pitch amplitude ``2e / |3 k_P − 1|`` (rad).

    Parameters
    ----------
    k_P : array_like
        Pitch inertia ratio (I1 − I3)/I2.
    e : array_like
        Orbit eccentricity.

    Returns
    -------
    ndarray
        Amplitude in radians; ``inf`` at the resonance k_P = 1/3 (e > 0), where the
        first-order theory fails.

    Examples
    --------
    >>> round(float(forced_amplitude_first_order(0.8, 0.01)), 6)
    0.014286
    """
    k = np.asarray(k_P, dtype=np.float64)
    ecc = np.asarray(e, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        amp = 2.0 * ecc / np.abs(3.0 * k - 1.0)
    return np.asarray(np.where(ecc == 0.0, 0.0, amp), dtype=np.float64)


def pitch_stable(
    trace: ArrayLike, monodromy: ArrayLike | None = None, tol: float = TRACE_TOL
) -> BoolArray:
    """Return whether a 2×2 area-preserving monodromy is stable (bounded, strictly).

    ``|trace| < 2 − tol`` is stable (multipliers distinct on the unit circle);
    ``|trace| > 2 + tol`` unstable. Within ``tol`` of 2 the multipliers are a double
    ±1: stable only when the monodromy is ±I itself (coexistence, e.g. k_P = 1/3),
    not when it is a Jordan block (secular growth), which is the boundary of a band
    and, as on the circular-orbit boundaries, not called stable. Without the
    monodromy the band edge is not stable. NaN is not stable.
    """
    t = np.asarray(trace, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        inside = np.abs(t) < 2.0 - tol
        edge = np.abs(np.abs(t) - 2.0) <= tol
    if monodromy is None:
        return np.asarray(inside, dtype=np.bool_)
    m = np.asarray(monodromy, dtype=np.float64)
    sign = np.where(t >= 0.0, 1.0, -1.0)[..., None, None]
    with np.errstate(invalid="ignore"):
        scalar = np.max(np.abs(m - sign * np.eye(2)), axis=(-2, -1)) <= COEXISTENCE_TOL
    return np.asarray(inside | (edge & scalar), dtype=np.bool_)


def multiplier_abs(trace: ArrayLike) -> FloatArray:
    """Return the largest |multiplier| of a 2×2 monodromy of determinant 1.

    ``(|t| + sqrt(t² − 4)) / 2`` outside the band |t| <= 2, else 1.
    """
    t = np.abs(np.asarray(trace, dtype=np.float64))
    with np.errstate(invalid="ignore"):
        return np.asarray(
            np.where(t > 2.0, 0.5 * (t + np.sqrt(np.maximum(t * t - 4.0, 0.0))), 1.0),
            dtype=np.float64,
        )


class LinearPitch(NamedTuple):
    """Floquet results of the linear pitch equation about θ = 0, per cell.

    Attributes
    ----------
    monodromy : ndarray, shape ``(*batch, 2, 2)``
        State transition of (θ, θ') over ν ∈ [0, 2π] (homogeneous equation).
    trace : ndarray
        Its trace.
    stable : ndarray of bool
        :func:`pitch_stable`: strictly inside |trace| < 2, or the identity-like
        monodromy of coexistence.
    forced_state : ndarray, shape ``(*batch, 2)``
        (θ, θ') at ν = 0 of the 2π-periodic solution of the linear forced equation
        (NaN where ``I − M`` is singular, e.g. at e = 0 or k_P = 1/3 exactly).
    """

    monodromy: FloatArray
    trace: FloatArray
    stable: BoolArray
    forced_state: FloatArray


def _broadcast(k_P: ArrayLike, e: ArrayLike) -> tuple[FloatArray, FloatArray]:
    k, ecc = np.broadcast_arrays(
        np.asarray(k_P, dtype=np.float64), np.asarray(e, dtype=np.float64)
    )
    return np.array(k, dtype=np.float64), np.array(ecc, dtype=np.float64)


def check_eccentricity(e: FloatArray) -> float:
    """Return the largest eccentricity of a batch, refusing any outside the integrator's range.

    Raises
    ------
    ValueError
        If an eccentricity is not finite or not in ``[0, MAX_ECCENTRICITY]``.
    """
    if e.size == 0:
        return 0.0
    if not np.all(np.isfinite(e)) or np.any(e < 0.0) or np.any(e > MAX_ECCENTRICITY):
        raise ValueError(f"eccentricities must be in [0, {MAX_ECCENTRICITY}]")
    return float(np.max(e))


def linear_pitch(k_P: ArrayLike, e: ArrayLike, steps: int | None = None) -> LinearPitch:
    """Return the Floquet monodromy of the linear pitch equation about θ = 0.

    One batched RK4 integration over ν ∈ [0, 2π] of the two fundamental solutions
    and of the forced solution from rest, for every (k_P, e) cell at once.

    Parameters
    ----------
    k_P, e : array_like
        Pitch inertia ratio and eccentricity (broadcast together).
    steps : int, optional
        RK4 steps per orbit; default :func:`~.steps.steps_for` the largest e.

    Returns
    -------
    LinearPitch

    Examples
    --------
    >>> r = linear_pitch(0.5, 0.0)
    >>> round(float(r.trace), 6) == round(2 * math.cos(2 * math.pi * math.sqrt(1.5)), 6)
    True
    """
    k, ecc = _broadcast(k_P, e)
    n = steps if steps is not None else steps_for(check_eccentricity(ecc))
    three_k = 3.0 * k

    def rhs(nu: float, y: FloatArray) -> FloatArray:
        c, s = math.cos(nu), math.sin(nu)
        inv_rho = 1.0 / (1.0 + ecc * c)
        two_es = 2.0 * ecc * s
        th, dth = y[0::2], y[1::2]  # (3, *batch): two fundamental solutions, one forced
        acc = (two_es * dth - three_k * th) * inv_rho
        acc[2] += two_es * inv_rho  # the forcing 2e sin ν / ρ acts on the third only
        out = np.empty_like(y)
        out[0::2] = dth
        out[1::2] = acc
        return out

    y0 = np.zeros((6, *k.shape))
    y0[0] = 1.0
    y0[3] = 1.0
    y = rk4(rhs, y0, 2.0 * math.pi, n)
    mono = np.stack([np.stack([y[0], y[2]], -1), np.stack([y[1], y[3]], -1)], -2)
    trace = mono[..., 0, 0] + mono[..., 1, 1]
    # The periodic solution of the forced linear equation: x0 = M x0 + b.
    b = np.stack([y[4], y[5]], -1)
    a = np.eye(2) - mono
    det = a[..., 0, 0] * a[..., 1, 1] - a[..., 0, 1] * a[..., 1, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        x0 = np.stack(
            [
                (a[..., 1, 1] * b[..., 0] - a[..., 0, 1] * b[..., 1]) / det,
                (a[..., 0, 0] * b[..., 1] - a[..., 1, 0] * b[..., 0]) / det,
            ],
            -1,
        )
    x0 = np.where((np.abs(det) > 1e-12)[..., None], x0, np.nan)
    return LinearPitch(mono, trace, pitch_stable(trace, mono), x0)
