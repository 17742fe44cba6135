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

The extremes over a run keep the numpy code's block semantics: the samples are taken
:data:`SAMPLE_BLOCK` at a time, a block's extreme is NaN when one of its samples is
(``numpy.max``), and NaN blocks are skipped when they are merged (``numpy.fmax``).

Each function handles the cases ``b0 <= b < b1`` alone, so callers share a batch among
threads (the kernels release the GIL) and a case's numbers do not depend on its batch.
"""

from __future__ import annotations

import math
from typing import Final

import numpy as np

from ggstab.core.types import BoolArray, FloatArray
from ggstab.numerics.compiled import kernel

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
def sample_pass(
    b0: int,
    b1: int,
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
        Out: 3-2-1 angles (yaw, pitch, roll); ω_B/O over Ω.
    rotation, cone, twist : ndarray, shape (K, B)
        Out: the principal rotation from the starting equilibrium; the cone and the
        rotation about the vertical of :func:`~ggstab.core.motion.pointing.pointing_angles`.
    zenith : ndarray, shape (K, 3, B)
        Out: column 3 of ``C`` (o3 in body components).
    extremes : ndarray, shape (9, B)
        Out, per case: the largest normal angle, the smallest horizontal cosine, the
        smallest and largest Jacobi integral (block semantics, module docstring; ±inf
        where no block was finite); the largest rotation (NaN if any sample is NaN), the
        largest rotation over the samples that are not NaN (NaN if none), the largest
        |yaw|, |pitch|, |roll| (NaN if any is).
    """
    n_samples = states.shape[0]
    n_rings = ring_axis.shape[0]
    width = _TILE
    block_normal = np.empty(width)
    block_cosine = np.empty(width)
    block_low = np.empty(width)
    block_high = np.empty(width)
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
        for k0 in range(0, n_samples, SAMPLE_BLOCK):
            for i in range(t1 - t0):
                block_normal[i] = -np.inf
                block_cosine[i] = np.inf
                block_low[i] = np.inf
                block_high[i] = -np.inf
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
                    yaw = math.atan2(c01, c00)
                    pitch = -math.asin(s)
                    roll = math.atan2(c12, c22)
                    angles[k, 0, b] = yaw
                    angles[k, 1, b] = pitch
                    angles[k, 2, b] = roll
                    extremes[6, b] = _block_max(abs(yaw), extremes[6, b])
                    extremes[7, b] = _block_max(abs(pitch), extremes[7, b])
                    extremes[8, b] = _block_max(abs(roll), extremes[8, b])
                    # relative_rates
                    w0 = states[k, 4, b]
                    w1 = states[k, 5, b]
                    w2 = states[k, 6, b]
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
                        r = 2.0 * math.atan2(math.sqrt(q1 * q1 + q2 * q2 + q3 * q3), abs(q0))
                    else:
                        a = d12 - d21
                        bb = d20 - d02
                        cc = d01 - d10
                        sin = 0.5 * math.sqrt(a * a + bb * bb + cc * cc)
                        cos = 0.5 * (d00 + d11 + d22 - 1.0)
                        r = math.atan2(sin, cos)
                    rotation[k, b] = r
                    extremes[4, b] = _block_max(r, extremes[4, b])
                    if r == r and not (r <= extremes[5, b]):
                        extremes[5, b] = r
                    # pointing_angles
                    cone[k, b] = math.atan2(math.hypot(d02, d12), d22)
                    normal = math.atan2(math.hypot(d01, d21), d11)
                    twist[k, b] = math.atan2(d01 - d10, d00 + d11)
                    block_normal[i] = _block_max(normal, block_normal[i])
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
