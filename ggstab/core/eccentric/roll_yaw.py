r"""Linear roll–yaw in an eccentric orbit: periodic coefficients and their Floquet multipliers.

Derivation (the method of Hughes, *Spacecraft Attitude Dynamics*, Wiley 1986,
§9.2, with the orbit rate and the gravity-gradient strength both varying, as in
Kane and Barba 1966, J. Appl. Mech. 33(2), and Modi and Brereton 1969). The orbit
frame turns at ν̇ about the orbit normal o2; small 3-2-1 angles (φ roll about o1,
ψ yaw about o3) give the body rate ω = (φ̇ + ν̇ψ, θ̇ + ν̇, ψ̇ − ν̇φ) and the radial
unit vector (−θ, φ, 1) in body axes; the gravity-gradient torque is
3 (μ/r³) r̂ × I r̂. At linear order roll–yaw decouples from pitch:

.. math::

    \ddot\phi + \dot\nu_{\,t}\,\psi + (1 - k_Y)\,\dot\nu\,\dot\psi
        + k_Y (\dot\nu^2 + 3\mu/r^3)\,\phi = 0, \qquad
    \ddot\psi - \ddot\nu\,\phi - (1 - k_R)\,\dot\nu\,\dot\phi + k_R\,\dot\nu^2\,\psi = 0,

with ``ν̇_t = ν̈``. Kepler: ν̇² = μ ρ⁴ / p³ and μ/r³ = μ ρ³ / p³ = ν̇²/ρ with
ρ = 1 + e cos ν, and ν̈ = (2ρ'/ρ) ν̇². With ν as the variable (' = d/dν) and
multiplied by ρ:

.. math::

    \rho\phi'' - 2e\sin\nu\,\phi' + (1-k_Y)\rho\,\psi' - 2e\sin\nu\,\psi
        + k_Y (4 + e\cos\nu)\,\phi = 0

    \rho\psi'' - 2e\sin\nu\,\psi' - (1-k_R)\rho\,\phi' + 2e\sin\nu\,\phi
        + k_R\,\rho\,\psi = 0

At e = 0 these are the circular-orbit equations of docs/theory.md, Conventions. The
monodromy over ν ∈ [0, 2π] is 4×4 with determinant 1 (the system's trace is
−4ρ'/ρ, which integrates to zero over an orbit); the motion is stable when every
multiplier has |λ| <= 1 + ``MULTIPLIER_TOL`` and no two coincide (a double
multiplier is a band edge, critical, as equality is on the circular boundaries).

Limitation: linear in all three angles, so the coupling of roll–yaw to the forced
pitch libration (of amplitude about 2e/|3k_P − 1|) is neglected; near the pitch
resonance k_P = 1/3 this verdict is not to be trusted, and the report says so.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ggstab.core.eccentric.pitch import check_eccentricity
from ggstab.core.eccentric.steps import steps_for
from ggstab.core.types import BoolArray, ComplexArray, FloatArray
from ggstab.numerics.rk4 import rk4

#: max |multiplier| − 1 above which roll–yaw is called unstable (the RK4 error of
#: the multipliers is below 1e-8 at the default step counts, and near a double
#: multiplier it grows like its square root, hence the margin).
MULTIPLIER_TOL = 1e-5
#: Two multipliers closer than this are a double multiplier: a band edge (a Krein
#: collision, or a double ±1 where a parametric band starts), where the motion may
#: grow secularly; as on the circular-orbit boundaries, not called stable.
REPEAT_TOL = 1e-4


class RollYaw(NamedTuple):
    """Floquet results of linear roll–yaw over one eccentric orbit, per cell.

    Attributes
    ----------
    monodromy : ndarray, shape ``(*batch, 4, 4)``
        Transition of (φ, ψ, φ', ψ') over ν ∈ [0, 2π].
    multipliers : ndarray, shape ``(*batch, 4)``
        Its eigenvalues.
    max_abs : ndarray
        Largest |multiplier| (growth factor per orbit).
    stable : ndarray of bool
        ``max_abs <= 1 + MULTIPLIER_TOL`` and no two multipliers within
        ``REPEAT_TOL`` (a double multiplier is a boundary, critical).
    """

    monodromy: FloatArray
    multipliers: ComplexArray
    max_abs: FloatArray
    stable: BoolArray


def roll_yaw_floquet(
    k_R: ArrayLike, k_Y: ArrayLike, e: ArrayLike, steps: int | None = None
) -> RollYaw:
    """Return the Floquet multipliers of linear roll–yaw in an eccentric orbit, batched.

    Parameters
    ----------
    k_R, k_Y : array_like
        Roll–yaw inertia ratios (I2 − I1)/I3 and (I2 − I3)/I1.
    e : array_like
        Eccentricity (broadcast with the ratios).
    steps : int, optional
        RK4 steps per orbit; default :func:`~.steps.steps_for` the largest e.

    Returns
    -------
    RollYaw

    Examples
    --------
    >>> r = roll_yaw_floquet(0.75, 0.947368, 0.0)   # Lagrange, circular: on the circle
    >>> bool(r.stable), round(float(r.max_abs), 6)
    (True, 1.0)
    """
    kr, ky, ecc = np.broadcast_arrays(
        np.asarray(k_R, dtype=np.float64),
        np.asarray(k_Y, dtype=np.float64),
        np.asarray(e, dtype=np.float64),
    )
    shape = kr.shape
    kr, ky, ecc = (np.array(a, dtype=np.float64).ravel() for a in (kr, ky, ecc))
    n = steps if steps is not None else steps_for(check_eccentricity(ecc))
    roll_gyro, yaw_gyro = 1.0 - ky, 1.0 - kr

    def rhs(nu: float, y: FloatArray) -> FloatArray:
        # y: (4 state, 4 columns, n cells)
        c, s = math.cos(nu), math.sin(nu)
        rho = 1.0 + ecc * c
        inv_rho = 1.0 / rho
        two_es = 2.0 * ecc * s
        phi, psi, dphi, dpsi = y[0], y[1], y[2], y[3]
        out = np.empty_like(y)
        out[0] = dphi
        out[1] = dpsi
        out[2] = (two_es * (dphi + psi) - ky * (4.0 + ecc * c) * phi) * inv_rho - roll_gyro * dpsi
        out[3] = (two_es * (dpsi - phi)) * inv_rho + yaw_gyro * dphi - kr * psi
        return out

    y0 = np.broadcast_to(np.eye(4)[:, :, None], (4, 4, kr.size)).copy()
    y = rk4(rhs, y0, 2.0 * math.pi, n)
    mono = np.moveaxis(y, -1, 0)  # (n, 4 state, 4 columns)
    mult = np.linalg.eigvals(mono)
    max_abs = np.abs(mult).max(axis=-1)
    gaps = np.abs(mult[:, :, None] - mult[:, None, :]) + 2.0 * REPEAT_TOL * np.eye(4)
    distinct = gaps.reshape(-1, 16).min(axis=-1) > REPEAT_TOL
    stable = np.isfinite(max_abs) & (max_abs <= 1.0 + MULTIPLIER_TOL) & distinct
    return RollYaw(
        mono.reshape((*shape, 4, 4)),
        mult.reshape((*shape, 4)).astype(np.complex128),
        max_abs.reshape(shape),
        stable.reshape(shape),
    )
