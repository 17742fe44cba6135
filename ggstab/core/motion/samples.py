"""What a simulation reads off its samples, compiled: one pass over each case's samples.

:func:`ggstab.simulate.batch.simulate_batch` turns the integrator's states into 3-2-1
angles, rates relative to the orbit frame, the rotation from the starting equilibrium,
the pointing angles and the Jacobi integral at every sample, then summarizes each run.
Written with numpy over a batch that is a dozen passes over memory per quantity and
(K, 3, 3, B) temporaries; here each case's samples are read once by a compiled loop
(:func:`ggstab.numerics.compiled.kernel`) that computes, per sample, what the numpy
functions compute, with the same operations in the same order:

* ``C = [BO]`` of :func:`~ggstab.core.motion.attitude.dcm_from_quaternion`, and the
  angles of :func:`~ggstab.core.motion.attitude.euler321_from_dcm`;
* the rates of :func:`~ggstab.core.motion.equations.relative_rates`;
* ``D = Eᵀ C`` of :func:`~ggstab.core.motion.pointing.relative_attitude` (``E`` a signed
  permutation: each entry of ``D`` is one entry of ``C``, signed, plus zeros, summed from
  a zero as ``numpy.einsum`` does), and from it the angles of
  :func:`~ggstab.core.motion.pointing.pointing_angles`,
  :func:`~ggstab.core.motion.pointing.hemisphere_cosines` and
  :func:`~ggstab.core.motion.pointing.principal_angle_from_dcm`, or
  :func:`~ggstab.core.motion.attitude.principal_angle` about upright;
* the Jacobi integral of :func:`~ggstab.core.motion.equations.jacobi_integral`, its
  quadratic forms term by term in the same order.

Compiled code does IEEE arithmetic as written (no ``fastmath``) and calls the C
library's ``atan2``, ``asin``, ``hypot`` and ``sqrt`` as numpy does for float64 on
x86-64 without AVX-512 (numpy's AVX-512 builds use their own ``arctan2`` and
``arcsin``, which may differ in the last bit). The tests compare every output with the
numpy functions, bit for bit, on random states and at the edges (the poles of the Euler
angles, q0 near −1, non-unit quaternions, NaN samples after a stop).

A sweep reads only a run's extremes and summaries (``sample_pass(full=False)``): the
largest |yaw|, |pitch|, |roll|, rotation, twist and normal angle are then taken over
the few samples where a cheap increasing function of the angle (:func:`_turn`, no
``atan2``) is within :data:`_KEEP` of its largest so far. The sample with the largest
computed angle always is one (its function is within rounding of the largest: 1-ulp
``atan2`` and a few roundings of the function against the 1e-12 kept), so the extreme
is the same bits, for about one ``atan2`` in thirty samples instead of five a sample.

The extremes over a run keep the numpy code's block semantics: the samples are taken
:data:`SAMPLE_BLOCK` at a time, a block's extreme is NaN when one of its samples is
(``numpy.max``), and NaN blocks are skipped when they are merged (``numpy.fmax``).

Each function handles the cases ``b0 <= b < b1`` alone, so callers share a batch among
threads (the kernels release the GIL) and a case's numbers do not depend on its batch.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Final

import numpy as np

from ggstab.core.types import BoolArray, FloatArray
from ggstab.numerics.compiled import kernel, threads

#: Samples taken together for the run's extremes (the numpy code's block).
SAMPLE_BLOCK: Final = 128
#: Cases a kernel sweeps together, sample by sample (their states share cache lines).
_TILE: Final = 32


@kernel
def _block_max(value: float, acc: float) -> float:
    # numpy.max: the largest, NaN once one is NaN.
    if value > acc or value != value:
        return value
    return acc


@kernel
def _block_min(value: float, acc: float) -> float:
    if value < acc or value != value:
        return value
    return acc


@kernel
def _merge_max(running: float, block: float) -> float:
    # numpy.fmax(running, block) with a running value never NaN.
    if block > running:
        return block
    return running


@kernel
def _merge_min(running: float, block: float) -> float:
    if block < running:
        return block
    return running


@kernel
def _turn_squared(y2: float, x: float) -> float:
    """Return a cheap increasing function of ``|atan2(y, x)|`` on [0, π] from ``y²``.

    ``sin²`` of the angle where ``x >= 0``, ``2 − sin²`` beyond a quarter turn: rounding
    of a few 1e-16 relative, where a 1-ulp change of the angle moves it by at most
    4e-16 relative (near 0 as near π). NaN at ``0/0``, and below :data:`_TINY`, where
    ``y²`` loses digits to underflow: such a sample is always a candidate.
    """
    u = y2 / (x * x + y2)
    if x >= 0.0:
        return u if u >= _TINY else np.nan
    return 2.0 - u


@kernel
def _turn(y: float, x: float) -> float:
    return _turn_squared(y * y, x)


#: Below this the squares in :func:`_turn_squared` may have lost digits to underflow.
_TINY: Final = 1e-250
#: A sample is a candidate for a run's largest angle while its :func:`_turn` is at least
#: this fraction of the largest so far: a thousand times the rounding of both.
_KEEP: Final = 1.0 - 1e-12


@kernel
def sample_pass(
    b0: int,
    b1: int,
    full: bool,
    states: FloatArray,
    frame: FloatArray,
    has_frame: bool,
    equilibrium: FloatArray,
    upright: BoolArray,
    inertia: FloatArray,
    wheel: FloatArray,
    has_wheel: bool,
    ring_axis: np.ndarray,
    ring_inertia: FloatArray,
    angles: FloatArray,
    rates: FloatArray,
    rotation: FloatArray,
    cone: FloatArray,
    twist: FloatArray,
    zenith: FloatArray,
    extremes: FloatArray,
) -> None:
    """Fill the per-sample outputs and the run's extremes of cases ``b0 <= b < b1``.

    Parameters
    ----------
    full : bool
        Write every sample's angles, rates, rotation and twist. Without, only the cone
        and the zenith are written, and each extreme of an angle is that of the
        samples whose cheap monotone function of it (:func:`_turn`; for the pitch,
        ``|C13|``) came within rounding of the largest so far: the same extreme, with
        a few ``atan2`` calls a run instead of one a sample.
    states : ndarray, shape (K, 7 + n, B)
        The integrator's samples (NaN after a stop).
    frame : ndarray, shape (K, B)
        The orbit frame's rate over Ω at each sample (used only if ``has_frame``).
    equilibrium : ndarray, shape (3, 3, B)
        ``E`` of each case's starting equilibrium.
    upright : ndarray of bool, shape (B,)
        The starting equilibrium is upright (the rotation is then ``principal_angle(q)``).
    inertia : ndarray, shape (3, 3, B)
        The model's tensor.
    wheel : ndarray, shape (B,)
        h/Ω (used only if ``has_wheel``).
    ring_axis : ndarray of int, shape (n,); ring_inertia : ndarray, shape (n, B)
        The rings' axes and axial inertias (their spins are ``states[:, 7:]``).
    angles, rates : ndarray, shape (K, 3, B)
        Out (if ``full``): 3-2-1 angles (yaw, pitch, roll); ω_B/O over Ω.
    rotation, twist : ndarray, shape (K, B)
        Out (if ``full``): the principal rotation from the starting equilibrium; the
        rotation about the vertical of :func:`~ggstab.core.motion.pointing.pointing_angles`.
    cone : ndarray, shape (K, B)
        Out: the cone of :func:`~ggstab.core.motion.pointing.pointing_angles`.
    zenith : ndarray, shape (K, 3, B)
        Out: column 3 of ``C`` (o3 in body components).
    extremes : ndarray, shape (10, B)
        Out, per case: the largest normal angle, the smallest horizontal cosine, the
        smallest and largest Jacobi integral (block semantics, module docstring; ±inf
        where no block was finite); the largest rotation (NaN if any sample is NaN), the
        largest rotation over the samples that are not NaN (NaN if none), the largest
        |yaw|, |pitch|, |roll| (NaN if any is), the largest |twist| over the samples
        whose cone is not NaN (NaN if one of theirs is; −inf if none).
    """
    n_samples = states.shape[0]
    n_rings = ring_axis.shape[0]
    width = _TILE
    block_normal = np.empty(width)
    block_cosine = np.empty(width)
    block_low = np.empty(width)
    block_high = np.empty(width)
    # The largest _turn so far of yaw, |pitch|, roll, rotation, twist (run) and the
    # normal angle (block).
    top = np.empty((6, width))
    for t0 in range(b0, b1, width):
        t1 = min(t0 + width, b1)
        for b in range(t0, t1):
            extremes[0, b] = -np.inf
            extremes[1, b] = np.inf
            extremes[2, b] = np.inf
            extremes[3, b] = -np.inf
            extremes[4, b] = -np.inf
            extremes[5, b] = np.nan
            extremes[6, b] = -np.inf
            extremes[7, b] = -np.inf
            extremes[8, b] = -np.inf
            extremes[9, b] = -np.inf
            for row in range(5):
                top[row, b - t0] = -np.inf
        for k0 in range(0, n_samples, SAMPLE_BLOCK):
            for i in range(t1 - t0):
                block_normal[i] = -np.inf
                block_cosine[i] = np.inf
                block_low[i] = np.inf
                block_high[i] = -np.inf
                top[5, i] = -np.inf
            for k in range(k0, min(k0 + SAMPLE_BLOCK, n_samples)):
                for b in range(t0, t1):
                    i = b - t0
                    q0 = states[k, 0, b]
                    q1 = states[k, 1, b]
                    q2 = states[k, 2, b]
                    q3 = states[k, 3, b]
                    # dcm_from_quaternion
                    inv_n = 1.0 / (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
                    c00 = (q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3) * inv_n
                    c01 = 2.0 * (q1 * q2 + q0 * q3) * inv_n
                    c02 = 2.0 * (q1 * q3 - q0 * q2) * inv_n
                    c10 = 2.0 * (q1 * q2 - q0 * q3) * inv_n
                    c11 = (q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3) * inv_n
                    c12 = 2.0 * (q2 * q3 + q0 * q1) * inv_n
                    c20 = 2.0 * (q1 * q3 + q0 * q2) * inv_n
                    c21 = 2.0 * (q2 * q3 - q0 * q1) * inv_n
                    c22 = (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) * inv_n
                    # euler321_from_dcm (the clip passes NaN, as numpy.clip does)
                    s = c02
                    if s < -1.0:
                        s = -1.0
                    elif s > 1.0:
                        s = 1.0
                    if full:
                        yaw = math.atan2(c01, c00)
                        pitch = -math.asin(s)
                        roll = math.atan2(c12, c22)
                        angles[k, 0, b] = yaw
                        angles[k, 1, b] = pitch
                        angles[k, 2, b] = roll
                        extremes[6, b] = _block_max(abs(yaw), extremes[6, b])
                        extremes[7, b] = _block_max(abs(pitch), extremes[7, b])
                        extremes[8, b] = _block_max(abs(roll), extremes[8, b])
                    else:
                        p = _turn(c01, c00)
                        if not p < top[0, i] * _KEEP:
                            extremes[6, b] = _block_max(abs(math.atan2(c01, c00)), extremes[6, b])
                            if p > top[0, i]:
                                top[0, i] = p
                        p = abs(s)
                        if not p < top[1, i] * _KEEP:
                            extremes[7, b] = _block_max(abs(-math.asin(s)), extremes[7, b])
                            if p > top[1, i]:
                                top[1, i] = p
                        p = _turn(c12, c22)
                        if not p < top[2, i] * _KEEP:
                            extremes[8, b] = _block_max(abs(math.atan2(c12, c22)), extremes[8, b])
                            if p > top[2, i]:
                                top[2, i] = p
                    # relative_rates
                    w0 = states[k, 4, b]
                    w1 = states[k, 5, b]
                    w2 = states[k, 6, b]
                    if full:
                        if has_frame:
                            f = frame[k, b]
                            rates[k, 0, b] = w0 - c01 * f
                            rates[k, 1, b] = w1 - c11 * f
                            rates[k, 2, b] = w2 - c21 * f
                        else:
                            rates[k, 0, b] = w0 - c01
                            rates[k, 1, b] = w1 - c11
                            rates[k, 2, b] = w2 - c21
                    # relative_attitude: D[j, l] = sum_k E[k, j] C[k, l]
                    e00 = equilibrium[0, 0, b]
                    e01 = equilibrium[0, 1, b]
                    e02 = equilibrium[0, 2, b]
                    e10 = equilibrium[1, 0, b]
                    e11 = equilibrium[1, 1, b]
                    e12 = equilibrium[1, 2, b]
                    e20 = equilibrium[2, 0, b]
                    e21 = equilibrium[2, 1, b]
                    e22 = equilibrium[2, 2, b]
                    d00 = 0.0 + e00 * c00 + e10 * c10 + e20 * c20
                    d01 = 0.0 + e00 * c01 + e10 * c11 + e20 * c21
                    d02 = 0.0 + e00 * c02 + e10 * c12 + e20 * c22
                    d10 = 0.0 + e01 * c00 + e11 * c10 + e21 * c20
                    d11 = 0.0 + e01 * c01 + e11 * c11 + e21 * c21
                    d12 = 0.0 + e01 * c02 + e11 * c12 + e21 * c22
                    d20 = 0.0 + e02 * c00 + e12 * c10 + e22 * c20
                    d21 = 0.0 + e02 * c01 + e12 * c11 + e22 * c21
                    d22 = 0.0 + e02 * c02 + e12 * c12 + e22 * c22
                    # principal_angle (about upright) or principal_angle_from_dcm
                    if upright[b]:
                        sin = math.sqrt(q1 * q1 + q2 * q2 + q3 * q3)
                        cos = abs(q0)
                    else:
                        a = d12 - d21
                        bb = d20 - d02
                        cc = d01 - d10
                        sin = 0.5 * math.sqrt(a * a + bb * bb + cc * cc)
                        cos = 0.5 * (d00 + d11 + d22 - 1.0)
                    p = _turn(sin, cos)
                    if full or not p < top[3, i] * _KEEP:
                        r = math.atan2(sin, cos)
                        if upright[b]:
                            r = 2.0 * r
                        if full:
                            rotation[k, b] = r
                        extremes[4, b] = _block_max(r, extremes[4, b])
                        if r == r and not (r <= extremes[5, b]):
                            extremes[5, b] = r
                        if p > top[3, i]:
                            top[3, i] = p
                    # pointing_angles
                    c = math.atan2(math.hypot(d02, d12), d22)
                    cone[k, b] = c
                    p = _turn(d01 - d10, d00 + d11)
                    if full or (c == c and not p < top[4, i] * _KEEP):
                        turn = math.atan2(d01 - d10, d00 + d11)
                        if full:
                            twist[k, b] = turn
                        if c == c:
                            extremes[9, b] = _block_max(abs(turn), extremes[9, b])
                            if p > top[4, i]:
                                top[4, i] = p
                    p = _turn_squared(d01 * d01 + d21 * d21, d11)
                    if full or not p < top[5, i] * _KEEP:
                        normal = math.atan2(math.hypot(d01, d21), d11)
                        block_normal[i] = _block_max(normal, block_normal[i])
                        if p > top[5, i]:
                            top[5, i] = p
                    block_cosine[i] = _block_min(d00, block_cosine[i])
                    block_cosine[i] = _block_min(d11, block_cosine[i])
                    zenith[k, 0, b] = c02
                    zenith[k, 1, b] = c12
                    zenith[k, 2, b] = c22
                    # jacobi_integral: w = ω − n̂ (the orbit frame's rate not applied)
                    v0 = w0 - c01
                    v1 = w1 - c11
                    v2 = w2 - c21
                    t00 = inertia[0, 0, b]
                    t01 = inertia[0, 1, b]
                    t02 = inertia[0, 2, b]
                    t10 = inertia[1, 0, b]
                    t11 = inertia[1, 1, b]
                    t12 = inertia[1, 2, b]
                    t20 = inertia[2, 0, b]
                    t21 = inertia[2, 1, b]
                    t22 = inertia[2, 2, b]
                    qw = _quadratic(v0, v1, v2, t00, t01, t02, t10, t11, t12, t20, t21, t22)
                    qn = _quadratic(c01, c11, c21, t00, t01, t02, t10, t11, t12, t20, t21, t22)
                    qr = _quadratic(c02, c12, c22, t00, t01, t02, t10, t11, t12, t20, t21, t22)
                    energy = 0.5 * qw - 0.5 * qn + 1.5 * qr
                    if has_wheel:
                        energy = energy - wheel[b] * c11
                    for m in range(n_rings):
                        j = ring_inertia[m, b]
                        rho = states[k, 7 + m, b]
                        axis = ring_axis[m]
                        va = v0 if axis == 0 else (v1 if axis == 1 else v2)
                        energy = energy + j * rho * va + 0.5 * j * rho * rho
                    block_low[i] = _block_min(energy, block_low[i])
                    block_high[i] = _block_max(energy, block_high[i])
            for b in range(t0, t1):
                i = b - t0
                extremes[0, b] = _merge_max(extremes[0, b], block_normal[i])
                extremes[1, b] = _merge_min(extremes[1, b], block_cosine[i])
                extremes[2, b] = _merge_min(extremes[2, b], block_low[i])
                extremes[3, b] = _merge_max(extremes[3, b], block_high[i])


@kernel
def _quadratic(
    v0: float,
    v1: float,
    v2: float,
    t00: float,
    t01: float,
    t02: float,
    t10: float,
    t11: float,
    t12: float,
    t20: float,
    t21: float,
    t22: float,
) -> float:
    # vᵀ T v term by term from zero, i then j (jacobi_integral's order).
    out = 0.0
    out = out + v0 * t00 * v0
    out = out + v0 * t01 * v1
    out = out + v0 * t02 * v2
    out = out + v1 * t10 * v0
    out = out + v1 * t11 * v1
    out = out + v1 * t12 * v2
    out = out + v2 * t20 * v0
    out = out + v2 * t21 * v1
    out = out + v2 * t22 * v2
    return out


@kernel
def _valid(zenith: FloatArray, k: int, b: int) -> bool:
    return (
        math.isfinite(zenith[k, 0, b])
        and math.isfinite(zenith[k, 1, b])
        and math.isfinite(zenith[k, 2, b])
    )


@kernel
def _signed(zenith: FloatArray, k: int, a: int, b: int) -> float:
    # The signed body axes +b1, +b2, +b3, −b1, −b2, −b3 on the zenith.
    return float(zenith[k, a, b]) if a < 3 else float(-zenith[k, a - 3, b])


@kernel
def classify_pass(
    b0: int,
    b1: int,
    tau: FloatArray,
    zenith: FloatArray,
    axis0: np.ndarray,
    sign0: FloatArray,
    held_tau: float,
    held_fraction: float,
    span_tolerance: float,
    index: np.ndarray,
    flags: BoolArray,
) -> None:
    """Find what :func:`~ggstab.core.motion.pointing.classify_motion` needs of cases b0 to b1.

    Parameters
    ----------
    tau : ndarray, shape (K, B)
    zenith : ndarray, shape (K, 3, B)
    axis0, sign0 : ndarray, shape (B,)
        The start's vertical body axis and its sign.
    held_tau, held_fraction, span_tolerance : float
        The hold's least span (:data:`~ggstab.core.motion.pointing.HELD_TAU` …).
    index : ndarray of int, shape (3, B)
        Out: the last sample reached (0 if none), the signed axis held longest
        (``best``), the sample of its arrival (``captured``).
    flags : ndarray of bool, shape (3, B)
        Out: the vertical axis held, some sample was reached, the hold is long enough.
    """
    n_samples = zenith.shape[0]
    first = np.empty(6, dtype=np.int64)
    span = np.empty(6)
    for b in range(b0, b1):
        last = -1
        for k in range(n_samples - 1, -1, -1):
            if _valid(zenith, k, b):
                last = k
                break
        reached = last >= 0
        if not reached:
            last = 0
        vertical = _valid(zenith, 0, b)
        a0 = axis0[b]
        s0 = sign0[b]
        if vertical:
            for k in range(n_samples):
                if _valid(zenith, k, b) and not (s0 * zenith[k, a0, b] > 0.0):
                    vertical = False
                    break
        # The first sample of each signed axis' final held stretch, up to ``last``.
        for a in range(6):
            first[a] = 0
            for k in range(last, -1, -1):
                if not (_valid(zenith, k, b) and _signed(zenith, k, a, b) > 0.0):
                    first[a] = k + 1
                    break
        longest = -np.inf
        for a in range(6):
            if first[a] <= last and reached:
                span[a] = tau[last, b] - tau[min(first[a], last), b]
            else:
                span[a] = -np.inf
            if span[a] > longest:
                longest = span[a]
        # The axis held longest; ties to the one nearest the zenith at the end.
        best = 0
        best_end = -np.inf
        for a in range(6):
            end = _signed(zenith, last, a, b)
            if not math.isfinite(end) or not span[a] >= longest:
                end = -np.inf
            if a == 0 or end > best_end:
                best = a
                best_end = end
        first_held = min(first[best], last)
        captured = last
        for k in range(first_held, last + 1):
            nearest = 0
            if _valid(zenith, k, b):
                top = _signed(zenith, k, 0, b)
                for a in range(1, 6):
                    value = _signed(zenith, k, a, b)
                    if value > top:
                        top = value
                        nearest = a
            if nearest == best:
                captured = k
                break
        held = tau[last, b] - tau[captured, b] if reached else 0.0
        run = tau[last, b] - tau[0, b]
        need = max(held_tau, held_fraction * run) * (1.0 - span_tolerance)
        index[0, b] = last
        index[1, b] = best
        index[2, b] = captured
        flags[0, b] = vertical
        flags[1, b] = reached
        flags[2, b] = reached and longest > -np.inf and held >= need


@kernel
def _block_sum(a: FloatArray, lo: int, n: int) -> float:
    # A leaf of numpy's pairwise summation: up to 128 terms, eight running sums.
    if n < 8:
        res = -0.0
        for i in range(lo, lo + n):
            res += a[i]
        return res
    r0 = a[lo]
    r1 = a[lo + 1]
    r2 = a[lo + 2]
    r3 = a[lo + 3]
    r4 = a[lo + 4]
    r5 = a[lo + 5]
    r6 = a[lo + 6]
    r7 = a[lo + 7]
    i = 8
    while i < n - (n % 8):
        r0 += a[lo + i]
        r1 += a[lo + i + 1]
        r2 += a[lo + i + 2]
        r3 += a[lo + i + 3]
        r4 += a[lo + i + 4]
        r5 += a[lo + i + 5]
        r6 += a[lo + i + 6]
        r7 += a[lo + i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[lo + i]
        i += 1
    return float(res)


@kernel
def _pairwise_sum(a: FloatArray, n: int) -> float:
    """Return ``numpy.sum`` of the contiguous row ``a[:n]``, bit for bit.

    numpy sums a contiguous row pairwise (numpy/_core/src/umath/loops_utils.h.src):
    up to 128 terms in eight running sums, longer rows split in two at a multiple of
    eight below the half and the halves' sums added. The recursion is run here on an
    explicit stack (numba's cached machine code cannot call itself).
    """
    starts = np.empty(64, dtype=np.int64)
    sizes = np.empty(64, dtype=np.int64)
    stage = np.empty(64, dtype=np.int64)
    left = np.empty(64)
    top = 0
    starts[0] = 0
    sizes[0] = n
    stage[0] = 0
    while True:
        m = sizes[top]
        if m > 128:
            half = m // 2 - (m // 2) % 8
            stage[top] = 1
            starts[top + 1] = starts[top]
            sizes[top + 1] = half
            stage[top + 1] = 0
            top += 1
            continue
        value = _block_sum(a, starts[top], m)
        top -= 1
        while top >= 0:
            if stage[top] == 1:  # the left half is done: the right one next
                left[top] = value
                stage[top] = 2
                half = sizes[top] // 2 - (sizes[top] // 2) % 8
                starts[top + 1] = starts[top] + half
                sizes[top + 1] = sizes[top] - half
                stage[top + 1] = 0
                top += 1
                break
            value = left[top] + value
            top -= 1
        if top < 0:
            return float(value)


@kernel
def cone_summary(
    b0: int,
    b1: int,
    tau: FloatArray,
    cone: FloatArray,
    held_tau: float,
    last: np.ndarray,
    summary: FloatArray,
) -> None:
    """Summarize the cone of cases ``b0 <= b < b1`` over the samples reached (not NaN).

    Out: ``last[b]`` the last sample reached (0 if none); ``summary[:, b]`` the largest
    cone, its RMS (the squares summed as ``numpy.sum`` sums the case's own row), its
    value at the last sample and its largest within ``held_tau`` (τ, with a relative
    1e-12) of the last sample; NaN where no sample was reached.
    """
    n_samples = cone.shape[0]
    squares = np.empty(n_samples)
    for b in range(b0, b1):
        end = -1
        for k in range(n_samples - 1, -1, -1):
            if math.isfinite(cone[k, b]):
                end = k
                break
        if end < 0:
            last[b] = 0
            for row in range(4):
                summary[row, b] = np.nan
            continue
        last[b] = end
        since = tau[end, b] - held_tau * (1.0 + 1e-12)
        largest = -np.inf
        recent = -np.inf
        count = 0
        for k in range(n_samples):
            value = cone[k, b]
            if math.isfinite(value):
                count += 1
                squares[k] = value * value
                largest = max(largest, value)
                if tau[k, b] >= since:
                    recent = _block_max(value, recent)
            else:
                squares[k] = 0.0
        summary[0, b] = largest
        summary[1, b] = math.sqrt(_pairwise_sum(squares, n_samples) / max(count, 1))
        summary[2, b] = cone[end, b]
        summary[3, b] = recent


_pool: ThreadPoolExecutor | None = None
_pool_size = 0


def share(n_cases: int, work: Callable[[int, int], None]) -> None:
    """Run ``work(b0, b1)`` over ranges of the cases, in threads when there are several.

    Each case is computed alone, so its numbers do not depend on the ranges
    (:func:`ggstab.numerics.compiled.threads` of them).
    """
    global _pool, _pool_size
    size = min(threads(), n_cases)
    if size <= 1:
        work(0, n_cases)
        return
    if _pool is None or _pool_size != size:
        if _pool is not None:
            _pool.shutdown(wait=False)
        _pool = ThreadPoolExecutor(max_workers=size, thread_name_prefix="ggstab-samples")
        _pool_size = size
    bounds = np.linspace(0, n_cases, 4 * size + 1).astype(np.int64)
    futures = [
        _pool.submit(work, int(b0), int(b1)) for b0, b1 in itertools.pairwise(bounds) if b1 > b0
    ]
    for future in futures:
        future.result()
