"""Shared by the fits: sample validation and variable projection (separable least squares).

For a model ``X ≈ B(p) C`` whose basis ``B`` depends nonlinearly on parameters ``p``
and whose coefficients ``C`` enter linearly, variable projection eliminates ``C`` and
minimises the projected residual ``(I - B B⁺) X`` over ``p`` alone (Golub and Pereyra,
*SIAM J. Numer. Anal.* 10, 413, 1973). :mod:`ggstab.numerics.tones` and
:mod:`ggstab.numerics.growth` fit with it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ggstab.numerics.arrays import FloatArray

#: Tolerances of the nonlinear least-squares refinements.
LSQ_TOL = 1e-12
#: A component whose amplitude exceeds this many times the signal's largest absolute
#: value is one of a cancelling pair: the fit is degenerate, reported as NaN.
DEGENERATE_AMPLITUDE = 10.0


def samples(t: FloatArray, signals: FloatArray, min_samples: int) -> tuple[FloatArray, FloatArray]:
    """Validate the sample times and signals; return ``t`` (K,) and the signals as (K, m)."""
    if np.iscomplexobj(t) or np.iscomplexobj(signals):
        raise ValueError("t and signals must be real")
    tt = np.asarray(t, dtype=np.float64)
    x = np.asarray(signals, dtype=np.float64)
    if tt.ndim != 1:
        raise ValueError(f"t must be one-dimensional, got shape {tt.shape}")
    if x.ndim == 1:
        x = x[np.newaxis, :]
    if x.ndim != 2 or x.shape[0] == 0:
        raise ValueError(f"signals must have shape (K,) or (m, K) with m >= 1, got {x.shape}")
    if x.shape[1] != tt.size:
        raise ValueError(
            f"signals have {x.shape[1]} samples per channel but t has {tt.size}: lengths differ"
        )
    if tt.size < min_samples:
        raise ValueError(f"need at least {min_samples} samples, got {tt.size}")
    if not (np.all(np.isfinite(tt)) and np.all(np.isfinite(x))):
        raise ValueError("t and signals must be finite")
    steps = np.diff(tt)
    dt = (tt[-1] - tt[0]) / (tt.size - 1)
    if not dt > 0.0 or np.max(np.abs(steps - dt)) > 1e-6 * dt:
        raise ValueError("t must be increasing and uniformly sampled")
    return tt, np.ascontiguousarray(x.T)


@dataclass(frozen=True)
class Projection:
    """The linear least-squares fit of the columns of X on a basis B (SVD based)."""

    u: FloatArray  # (K, r) orthonormal basis of range(B)
    s: FloatArray  # (r,) singular values
    vt: FloatArray  # (r, p)
    coef: FloatArray  # (p, m) minimum-norm coefficients
    residual: FloatArray  # (K, m)


def project(b: FloatArray, x: FloatArray) -> Projection:
    """Fit the columns of ``x`` on the basis ``b`` by least squares (SVD, rank-revealing)."""
    u, s, vt = np.linalg.svd(b, full_matrices=False)
    keep = s > s[0] * 1e-12 if s.size and s[0] > 0 else np.zeros(s.size, dtype=bool)
    u, s, vt = u[:, keep], s[keep], vt[keep]
    ux = u.T @ x
    coef = vt.T @ (ux / s[:, np.newaxis])
    return Projection(u, s, vt, coef, x - u @ ux)


def vp_jacobian(
    fit: Projection, dcols: Callable[[int], tuple[FloatArray, list[int]]], n_par: int
) -> FloatArray:
    """Golub–Pereyra Jacobian of the projected residual ``(I - B B+) X``.

    ``dcols(j)`` returns the derivative of the basis columns that depend on parameter
    ``j`` (K, q) and their column indices. For each parameter the derivative of the
    residual is ``-P_perp dB beta - (B+)^T dB^T r`` (Golub and Pereyra 1973, eq. 4.1).
    """
    k, m = fit.residual.shape
    jac = np.empty((k * m, n_par))
    for j in range(n_par):
        d, cols = dcols(j)
        db_beta = d @ fit.coef[cols]  # (K, m)
        term1 = db_beta - fit.u @ (fit.u.T @ db_beta)
        g = np.zeros((fit.coef.shape[0], m))
        g[cols] = d.T @ fit.residual
        term2 = fit.u @ ((fit.vt @ g) / fit.s[:, np.newaxis])
        jac[:, j] = -(term1 + term2).ravel()
    return jac
