"""Linear theory from the same initial state: the predicted motion and its envelope.

The state matrix is the core's :func:`~ggstab.core.motion.linear.linear_system`; here
it is propagated exactly (matrix exponential) and decomposed into modes, to draw the
linear prediction beside the nonlinear motion and to judge whether the nonlinear motion
stayed bounded.
"""

from __future__ import annotations

import numpy as np

from ggstab.core.types import BoolArray, FloatArray

#: Samples of the linear response stepped one by one before stepping by blocks.
LINEAR_BLOCK = 512


def linear_response(a: FloatArray, x0: FloatArray, tau: FloatArray) -> FloatArray:
    """Return the exact solution of ``x' = A x`` at uniformly spaced times.

    Parameters
    ----------
    a : ndarray, shape (B, 6, 6)
        State matrices (τ = Ω t).
    x0 : ndarray, shape (6, B)
        Initial states.
    tau : ndarray, shape (K, B)
        Sample times, uniformly spaced per case, starting at 0.

    Returns
    -------
    ndarray, shape (K, 6, B)
        ``x(τ_k) = (e^{A Δτ})^k x0``; one step matrix per case, so drift, Jordan-block
        growth and divergence are all exact to rounding.
    """
    from scipy.linalg import expm

    n_samples = tau.shape[0]
    step = tau[1] - tau[0] if n_samples > 1 else np.zeros(tau.shape[1])
    out = np.empty((n_samples, *x0.shape))
    # Step by step through the first block, then a block at a time: x over the next
    # block is e^{A L Δτ} times x over this one (one matrix product per block, not per
    # sample, for long records).
    block = min(n_samples, LINEAR_BLOCK)
    m = expm(a * step[:, None, None])
    x = np.ascontiguousarray(x0.T)[:, :, None]
    out[0] = x0
    for k in range(1, block):
        x = m @ x
        out[k] = x[:, :, 0].T
    if block < n_samples:
        jump = expm(a * (block * step)[:, None, None])
        states = np.moveaxis(out[:block], 0, -1)  # (6, B, L)
        states = np.ascontiguousarray(np.moveaxis(states, 1, 0))  # (B, 6, L)
        for k in range(block, n_samples, block):
            states = jump @ states
            stop = min(k + block, n_samples)
            out[k:stop] = np.moveaxis(states[:, :, : stop - k], -1, 0).transpose(0, 2, 1)
    return out


def modal_envelope(a: FloatArray, x0: FloatArray) -> FloatArray:
    """Return the per-angle envelope of the linear motion with every mode held neutral.

    Parameters
    ----------
    a : ndarray, shape (B, 6, 6)
    x0 : ndarray, shape (6, B)

    Returns
    -------
    ndarray, shape (3, B)
        ``E_j = Σ_m |c_m| |v_jm|`` over the modes ``x0 = Σ_m c_m v_m`` of A, for the
        three angles j. For a stable body this is the least upper bound of the linear
        motion over all time (incommensurate modes eventually align in phase), which is
        why a stable body's transient can reach several times its initial angle: it
        is the mode shapes, not the start, that set the envelope. For an unstable body
        it is the size the motion would keep if nothing grew.

    Notes
    -----
    Needs distinct roots (a diagonalizable A): at a critical point the modes are
    defective; callers use the run's linear maximum there instead.
    """
    _, vectors = np.linalg.eig(a)
    coeffs = np.linalg.solve(vectors, np.asarray(x0.T, dtype=np.complex128)[:, :, None])[:, :, 0]
    shapes, sizes = np.abs(vectors[:, :3, :]), np.abs(coeffs)
    # A fixed summation order (no einsum/BLAS): a case's envelope must not depend on
    # which other cases share its batch.
    out = np.zeros((3, a.shape[0]))
    for m in range(a.shape[-1]):
        out += shapes[:, :, m].T * sizes[:, m]
    return out


def envelope(
    a: FloatArray, x0: FloatArray, response: FloatArray, critical: BoolArray
) -> FloatArray:
    """Return the linear envelope of each angle (shape (3, B)) the nonlinear motion is judged by.

    The modal envelope (:func:`modal_envelope`) where the roots are distinct; at a
    critical point (repeated or zero roots, no modal decomposition) the largest angle
    of the exact linear ``response`` (shape (K, 6, B)) over the run, drift included.
    """
    out = np.max(np.abs(response[:, :3, :]), axis=0)
    regular = ~np.asarray(critical, dtype=bool)
    if np.any(regular):
        out[:, regular] = modal_envelope(a[regular], x0[:, regular])
    return np.asarray(out)


#: Linear-state indices of the pitch and roll–yaw subsystems (before the rings): the
#: wheel couples roll and yaw only, and a ring on o2 couples to pitch only, so the two
#: never exchange motion in linear theory.
PITCH_STATES = (1, 4)
ROLL_YAW_STATES = (0, 2, 3, 5)


def excited_subsystems(x0: FloatArray) -> tuple[BoolArray, BoolArray]:
    """Return whether each start (shape (6 + n, B)) moves pitch, and roll–yaw, in linear theory."""
    x0 = np.asarray(x0, dtype=np.float64)
    pitch = np.any(x0[list(PITCH_STATES)] != 0.0, axis=0)
    roll_yaw = np.any(x0[list(ROLL_YAW_STATES)] != 0.0, axis=0)
    return pitch, roll_yaw


def excited_growth(
    a: FloatArray, x0: FloatArray, ring_axes: tuple[int, ...]
) -> tuple[FloatArray, BoolArray]:
    """Return the largest Re λ of the subsystems a start excites, and which one it is.

    Parameters
    ----------
    a : ndarray, shape (B, 6 + n, 6 + n)
        State matrices with a wheel and rings
        (:func:`~ggstab.core.motion.linear.linear_system_from_moments`).
    x0 : ndarray, shape (6 + n, B)
        Starts (the rings at rest).
    ring_axes : tuple of int
        Flight axis of each ring (0, 1, 2 for o1, o2, o3).

    Returns
    -------
    growth : ndarray, shape (B,)
        The largest real part of the roots (over Ω) of the pitch subsystem (pitch and
        the rings on o2) if the start moves pitch, and of the roll–yaw subsystem (roll,
        yaw, the rings on o1 and o3) if it moves roll or yaw: the rate at which this
        start's linear motion grows (negative: decays). A subsystem the start leaves at
        rest stays at rest, so its roots do not count. NaN for a start at rest.
    from_pitch : ndarray of bool, shape (B,)
        The largest is the pitch subsystem's (else roll–yaw's): the one a measurement of
        the same rate must fit.
    """
    rings = [6 + k for k, axis in enumerate(ring_axes) if axis == 1]
    others = [6 + k for k, axis in enumerate(ring_axes) if axis != 1]
    rates = []
    for states, moved in zip(
        ([*PITCH_STATES, *rings], [*ROLL_YAW_STATES, *others]), excited_subsystems(x0), strict=True
    ):
        rate = np.full(a.shape[0], -np.inf)
        if np.any(moved):
            index = np.asarray(states, dtype=np.int64)
            sub = a[np.ix_(np.flatnonzero(moved), index, index)]
            rate[moved] = np.max(np.linalg.eigvals(sub).real, axis=-1)
        rates.append(rate)
    pitch, roll_yaw = rates
    out = np.fmax(pitch, roll_yaw)
    out[~np.isfinite(out)] = np.nan
    return out, pitch >= roll_yaw
