"""Small ODE systems with known solutions, as compiled kernels for the DOP853 integrator.

Each system is a kernel (``ggstab.numerics.compiled.kernel``) writing dy/dt of one case,
and a parameter table with a row per case: the ``System`` protocol of
``ggstab.numerics.dop853``.
"""

from __future__ import annotations

import numpy as np

from ggstab.core.types import FloatArray
from ggstab.numerics.compiled import kernel


@kernel
def oscillator_rhs(t: float, y: FloatArray, p: FloatArray, out: FloatArray) -> None:
    out[0] = y[1]
    out[1] = -(p[0] * p[0]) * y[0]


class Oscillators:
    """x'' = -w^2 x, one frequency per case; state (x, x')."""

    kernel = oscillator_rhs

    def __init__(self, omega: FloatArray) -> None:
        self.parameters = np.asarray(omega, dtype=np.float64).reshape(-1, 1)


def oscillator_exact(omega: FloatArray, t: FloatArray) -> FloatArray:
    """(K, 2, B) exact solution from x = 1, x' = 0 at t[0] (t shape (K,) or (K, B))."""
    phase = omega * (t - t[0]) if t.ndim == 2 else np.outer(t - t[0], omega)
    return np.stack([np.cos(phase), -omega * np.sin(phase)], axis=1)


@kernel
def kepler_rhs(t: float, y: FloatArray, p: FloatArray, out: FloatArray) -> None:
    r2 = y[0] * y[0] + y[1] * y[1]
    r3 = r2 * np.sqrt(r2)
    out[0] = y[2]
    out[1] = y[3]
    out[2] = -y[0] / r3
    out[3] = -y[1] / r3


class Kepler:
    """Planar two-body problem, mu = 1; state (x, y, vx, vy); no parameters."""

    kernel = kepler_rhs

    def __init__(self, cases: int) -> None:
        self.parameters = np.zeros((cases, 0))


def kepler_numpy(t: float, z: FloatArray) -> FloatArray:
    """The same equations for scipy, written again in numpy."""
    x, yy, vx, vy = z
    r3 = np.hypot(x, yy) ** 3
    return np.array([vx, vy, -x / r3, -yy / r3])


@kernel
def chain_rhs(t: float, y: FloatArray, p: FloatArray, out: FloatArray) -> None:
    # Five unit masses joined by springs of stiffness p[0], ends fixed.
    for i in range(5):
        left = y[i] - (y[i - 1] if i > 0 else 0.0)
        right = (y[i + 1] if i < 4 else 0.0) - y[i]
        out[i] = y[5 + i]
        out[5 + i] = p[0] * (right - left)


class Chain:
    """Five masses on springs; state (positions, velocities): n = 10."""

    kernel = chain_rhs

    def __init__(self, k: FloatArray) -> None:
        self.parameters = np.asarray(k, dtype=np.float64).reshape(-1, 1)


OSC, VDP, BLOWUP, NAN_AFTER = 0, 1, 2, 3


@kernel
def mixed_rhs(t: float, y: FloatArray, p: FloatArray, out: FloatArray) -> None:
    kind, q = int(p[0]), p[1]
    x, v = y[0], y[1]
    if kind == 1:  # VDP
        out[0], out[1] = v, q * (1.0 - x * x) * v - x + t / (1.0 + t * t)
    elif kind == 2:  # BLOWUP
        out[0], out[1] = x * x, 0.0
    elif kind == 3:  # NAN_AFTER
        out[0], out[1] = v, (np.nan if t > q else -x)
    else:  # OSC
        out[0], out[1] = v, -(q * q) * x


class Mixed:
    """Cases of different kinds in one batch; state (x, v).

    OSC: x'' = -p^2 x. VDP: forced van der Pol, x'' = p (1 - x^2) x' - x + t/(1 + t^2).
    BLOWUP: x' = x^2 (infinite at t = t0 + 1/x0), v' = 0. NAN_AFTER: the oscillator with
    p = 1, but the derivative is NaN for t > p.
    """

    kernel = mixed_rhs

    def __init__(self, kind: np.ndarray, p: FloatArray) -> None:
        self.parameters = np.stack(
            [np.asarray(kind, dtype=np.float64), np.asarray(p, dtype=np.float64)], axis=1
        )


@kernel
def power_rhs(t: float, y: FloatArray, p: FloatArray, out: FloatArray) -> None:
    out[0] = 7.0 * t**6


class Power:
    """y' = 7 t^6: y = t^7 from 0."""

    kernel = power_rhs
    parameters = np.zeros((1, 0))
