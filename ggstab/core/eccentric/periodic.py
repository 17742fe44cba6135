r"""The forced 2π-periodic pitch libration in an eccentric orbit, and its stability.

The nonlinear planar pitch equation (see :mod:`.pitch`) is reversible: if θ(ν)
solves it, so does −θ(−ν). Its forced libration, the one that continues θ = 0 from
a circular orbit, is the odd periodic solution: θ(0) = 0 and θ(π) = 0, which by the
symmetry about ν = 0 and ν = π is 2π-periodic (Modi and Brereton 1969, "Periodic
solutions associated with the gravity-gradient-oriented system", AIAA J. 7(7) and
7(8); Zlatoustov, Okhotsimsky, Sarychev and Torzhevsky 1964). It is found by
shooting on the one unknown p = θ'(0): Newton's method on g(p) = θ(π; p), with
g'(p) from the variational equation, for every cell of a grid at once.

Newton starts from two guesses per cell: the exact periodic solution of the
*linear* forced equation and the first-order 2e/(3k_P − 1) (0 where that exceeds
2, beyond its validity); the second is run only where it lies farther than
``NEAR_START`` (relative) from the first's root. The solution is
``found`` when a start converges and the full-orbit residual confirms
periodicity; ``unique`` when every start that converged agrees. Near the
resonance k_P = 1/3 (and in the nonlinear bands) the starts reach different
forced librations: the result says so instead of picking one.

The engineering verdict is the Floquet monodromy of the variational equation
about that solution, ``(1 + e cos ν) δ'' − 2e sin ν δ' + 3k_P cos 2θ(ν) δ = 0``,
det = 1 by the same Liouville argument as the linear equation.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ggstab.core.eccentric.pitch import (
    _broadcast,
    check_eccentricity,
    forced_amplitude_first_order,
    linear_pitch,
    pitch_stable,
)
from ggstab.core.eccentric.steps import steps_for
from ggstab.core.types import BoolArray, FloatArray
from ggstab.numerics.rk4 import rk4

#: Newton iterations at most; converged cells leave the batch.
MAX_NEWTON = 15
#: |θ(π)| (rad) below which a Newton iterate is converged.
RESIDUAL_TOL = 1e-11
#: Full-orbit periodicity residual |x(2π) − x(0)| (rad, rad per rad) accepted.
PERIODIC_TOL = 1e-7
#: Two converged starts are the same solution when their θ'(0) agree this well.
SAME_TOL = 1e-6
#: Largest Newton step in p = θ'(0): keeps an iterate from jumping to a tumbling motion.
MAX_STEP = 0.5
#: After this many Newton iterations, a start whose |θ(π)| is still above
#: SLOW_RESIDUAL is abandoned: it wanders (no root near), and costs the whole batch.
SLOW_AFTER = 6
SLOW_RESIDUAL = 1e-4
#: A second start within this fraction of the first start's root is taken to reach
#: it (Newton converges quadratically near a simple root) and is not run.
NEAR_START = 0.1
#: An iterate with |θ'(0)| beyond this has left the librations (θ' = −1 is the body
#: at rest in inertial space, 2 already a tumble): the start is abandoned.
MAX_RATE = 3.0


class PeriodicPitch(NamedTuple):
    """The forced odd 2π-periodic pitch libration and its Floquet verdict, per cell.

    Attributes
    ----------
    rate0 : ndarray
        θ'(0) of the solution (θ(0) = 0), in rad per rad of true anomaly
        (NaN where not found).
    amplitude_rad : ndarray
        max |θ(ν)| over the orbit (rad; NaN where not found).
    found : ndarray of bool
        A Newton start converged and the full orbit closes to ``PERIODIC_TOL``.
    unique : ndarray of bool
        Every start that converged reached this solution (False where not found).
    monodromy : ndarray, shape ``(*batch, 2, 2)``
        Monodromy of the variational equation about it (NaN where not found).
    trace : ndarray
        Its trace (NaN where not found).
    stable : ndarray of bool
        Found and stable by :func:`~.pitch.pitch_stable`.
    steps : int
        RK4 steps per orbit used.
    """

    rate0: FloatArray
    amplitude_rad: FloatArray
    found: BoolArray
    unique: BoolArray
    monodromy: FloatArray
    trace: FloatArray
    stable: BoolArray
    steps: int


def _shoot_half(k: FloatArray, e: FloatArray, p: FloatArray, steps: int) -> FloatArray:
    """Return (θ(π), ∂θ(π)/∂p) from θ(0) = 0, θ'(0) = p; arrays of shape (n,)."""

    def rhs(nu: float, y: FloatArray) -> FloatArray:
        c, s = math.cos(nu), math.sin(nu)
        inv_rho = 1.0 / (1.0 + e * c)
        two_es = 2.0 * e * s
        th = y[0]
        out = np.empty_like(y)
        out[0] = y[1]
        out[1] = (two_es * (y[1] + 1.0) - 1.5 * k * np.sin(2.0 * th)) * inv_rho
        out[2] = y[3]
        out[3] = (two_es * y[3] - 3.0 * k * np.cos(2.0 * th) * y[2]) * inv_rho
        return out

    y0 = np.zeros((4, p.size))
    y0[1] = p
    y0[3] = 1.0
    y = rk4(rhs, y0, math.pi, steps // 2)
    return np.stack([y[0], y[2]])


def _newton(
    k: FloatArray, e: FloatArray, p0: FloatArray, steps: int
) -> tuple[FloatArray, BoolArray]:
    """Newton on θ(π; p) = 0 for every cell; return (p, converged)."""
    p = np.array(p0, dtype=np.float64, copy=True)
    done = np.zeros(p.shape, dtype=np.bool_)
    active = np.flatnonzero(np.isfinite(p))
    for it in range(MAX_NEWTON):
        if active.size == 0:
            break
        g, dg = _shoot_half(k[active], e[active], p[active], steps)
        ok = np.isfinite(g) & np.isfinite(dg) & (dg != 0.0)
        if it >= SLOW_AFTER:  # Newton near a simple root is done by now: a wanderer
            ok &= np.abs(g) <= SLOW_RESIDUAL
        conv = ok & (np.abs(g) < RESIDUAL_TOL)
        done[active[conv]] = True
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.clip(-g / dg, -MAX_STEP, MAX_STEP)
        nxt = p[active] + np.where(conv, 0.0, step)
        ok &= np.abs(nxt) <= MAX_RATE
        p[active] = np.where(ok, nxt, np.nan)
        active = active[ok & ~conv]
    return p, done


def periodic_pitch(k_P: ArrayLike, e: ArrayLike, steps: int | None = None) -> PeriodicPitch:
    """Find the forced periodic pitch libration and its Floquet verdict, batched.

    Parameters
    ----------
    k_P, e : array_like
        Pitch inertia ratio and eccentricity (broadcast together). At e = 0 the
        solution is θ ≡ 0 and the verdict is the circular one.
    steps : int, optional
        RK4 steps per orbit (even); default :func:`~.steps.steps_for` the largest e.

    Returns
    -------
    PeriodicPitch

    Examples
    --------
    >>> r = periodic_pitch(0.8, 0.01)
    >>> bool(r.found), bool(r.unique), round(float(np.degrees(r.amplitude_rad)), 3)
    (True, True, 0.819)
    """
    k_b, e_b = _broadcast(k_P, e)
    shape = k_b.shape
    k, ecc = k_b.ravel(), e_b.ravel()
    n = steps if steps is not None else steps_for(check_eccentricity(ecc))
    n += n % 2
    lin = linear_pitch(k, ecc, n)
    with np.errstate(invalid="ignore", divide="ignore"):
        first = 2.0 * ecc / (3.0 * k - 1.0)
    first = np.where(np.abs(first) <= 2.0, first, 0.0)  # no start beyond the validity
    starts = np.stack([lin.forced_state[:, 1], first])  # (2, n)
    starts = np.where(ecc[None] == 0.0, 0.0, starts)
    m = k.size
    p_all = np.full((2, m), np.nan)
    conv = np.zeros((2, m), dtype=np.bool_)
    p_all[0], conv[0] = _newton(k, ecc, starts[0], n)
    near = conv[0] & (np.abs(starts[1] - p_all[0]) <= NEAR_START * np.abs(p_all[0]))
    near |= conv[0] & (ecc == 0.0)
    p_all[1, near], conv[1, near] = p_all[0, near], True
    run = np.flatnonzero(~near)
    p_all[1, run], conv[1, run] = _newton(k[run], ecc[run], starts[1, run], n)
    pick = np.argmax(conv, axis=0)  # the first start that converged
    any_conv = conv.any(axis=0)
    p = np.where(any_conv, p_all[pick, np.arange(m)], np.nan)
    agree = np.where(conv, np.abs(p_all - p[None]) <= SAME_TOL, True).all(axis=0)

    # One full orbit from the solution with its variational equation: confirms
    # periodicity, gives the monodromy and tracks the amplitude.
    idx = np.flatnonzero(any_conv)
    kk, ee = k[idx], ecc[idx]
    prev = np.zeros(idx.size)
    best = np.zeros(idx.size)
    best_prev = np.zeros(idx.size)
    best_next = np.zeros(idx.size)
    grab_next = np.zeros(idx.size, dtype=np.bool_)

    def rhs(nu: float, y: FloatArray) -> FloatArray:
        c, s = math.cos(nu), math.sin(nu)
        inv_rho = 1.0 / (1.0 + ee * c)
        two_es = 2.0 * ee * s
        th = y[0]
        stiff = 3.0 * kk * np.cos(2.0 * th)
        out = np.empty_like(y)
        out[0] = y[1]
        out[1] = (two_es * (y[1] + 1.0) - 1.5 * kk * np.sin(2.0 * th)) * inv_rho
        out[2::2] = y[3::2]
        out[3::2] = (two_es * y[3::2] - stiff * y[2::2]) * inv_rho
        return out

    def observe(_nu: float, y: FloatArray) -> None:
        # Track |θ| at the nodes and its neighbours, for a parabolic peak refinement.
        a = np.abs(y[0])
        best_next[grab_next] = a[grab_next]
        new = a > best
        best_prev[new] = prev[new]
        best[new] = a[new]
        grab_next[:] = new
        prev[:] = a

    y0 = np.zeros((6, idx.size))
    y0[1] = p[idx]
    y0[2] = 1.0
    y0[5] = 1.0
    y = rk4(rhs, y0, 2.0 * math.pi, n, observe)
    residual = np.hypot(y[0], y[1] - p[idx])
    closes = np.isfinite(residual) & (residual < PERIODIC_TOL)
    found = np.zeros(m, dtype=np.bool_)
    found[idx] = closes
    mono = np.full((m, 2, 2), np.nan)
    mono[idx] = np.stack([np.stack([y[2], y[4]], -1), np.stack([y[3], y[5]], -1)], -2)
    mono[~found] = np.nan
    # Vertex of the parabola through the largest node and its two neighbours.
    denom = best_prev - 2.0 * best + best_next
    with np.errstate(divide="ignore", invalid="ignore"):
        shift = np.where(denom < 0.0, 0.5 * (best_prev - best_next) / denom, 0.0)
        peak = best - 0.25 * (best_prev - best_next) * shift
    amp = np.full(m, np.nan)
    amp[idx] = np.where(np.abs(shift) <= 1.0, peak, best)
    amp[~found] = np.nan
    p[~found] = np.nan
    trace = mono[:, 0, 0] + mono[:, 1, 1]
    zero = ecc == 0.0
    amp[zero & found] = 0.0
    unique = found & agree
    return PeriodicPitch(
        p.reshape(shape),
        amp.reshape(shape),
        found.reshape(shape),
        unique.reshape(shape),
        mono.reshape((*shape, 2, 2)),
        trace.reshape(shape),
        (found & pitch_stable(trace, mono)).reshape(shape),
        n,
    )


def libration_path(
    k_P: float, e: float, rate0: float, samples: int = 361, steps: int | None = None
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return the pitch motion from perigee with θ(0) = 0, θ'(0) = ``rate0`` over one orbit.

    With ``rate0`` from :func:`periodic_pitch` this is the forced periodic libration
    (e.g. to compare a simulation with). Times: ν̇ = n (1 + e cos ν)² / (1 − e²)^{3/2},
    so the pitch rate relative to the orbit frame is θ' ν̇ (rad/s).

    Parameters
    ----------
    k_P, e : float
        Pitch inertia ratio and eccentricity.
    rate0 : float
        θ'(0) at perigee (rad per rad of true anomaly).
    samples : int, optional
        Points over ν ∈ [0, 2π], both ends included.
    steps : int, optional
        RK4 steps per orbit (rounded up to a multiple of ``samples − 1``).

    Returns
    -------
    nu, theta, theta_prime : ndarray
        True anomaly (rad), pitch angle (rad) and dθ/dν at each sample.

    Examples
    --------
    >>> r = periodic_pitch(0.8, 0.01)
    >>> nu, th, _ = libration_path(0.8, 0.01, float(r.rate0), samples=5)
    >>> bool(abs(th[-1]) < 1e-9), round(float(np.degrees(th[1])), 3)
    (True, 0.819)
    """
    n = steps if steps is not None else steps_for(check_eccentricity(np.array([e])))
    per = max(1, math.ceil(n / (samples - 1)))
    out = np.zeros((2, samples))
    out[1, 0] = rate0
    count = [0]

    def rhs(nu: float, y: FloatArray) -> FloatArray:
        inv_rho = 1.0 / (1.0 + e * math.cos(nu))
        acc = (2.0 * e * math.sin(nu) * (y[1] + 1.0) - 1.5 * k_P * np.sin(2.0 * y[0])) * inv_rho
        return np.stack([y[1], acc])

    def observe(_nu: float, y: FloatArray) -> None:
        count[0] += 1
        if count[0] % per == 0:
            out[:, count[0] // per] = y[:, 0]

    rk4(rhs, np.array([[0.0], [rate0]]), 2.0 * math.pi, per * (samples - 1), observe)
    return np.linspace(0.0, 2.0 * math.pi, samples), out[0], out[1]


__all__ = ["PeriodicPitch", "forced_amplitude_first_order", "libration_path", "periodic_pitch"]
