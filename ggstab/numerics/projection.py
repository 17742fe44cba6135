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
from scipy.linalg import qr, solve_triangular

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


@dataclass(frozen=True)
class Refinement:
    """Where a variable-projection refinement (:func:`refine`) ended.

    Attributes
    ----------
    parameters : ndarray, shape (n,)
        The last accepted parameters (the start if no step was accepted).
    converged : bool
        The step fell below the tolerance (or the sum of squares stopped falling):
        a minimum. False if the evaluations ran out first or the start was unusable.
    degenerate : bool
        The refinement stopped on a growing cancelling pair (the caller's
        ``degeneracy`` above 1 and up since the previous accepted point; then
        ``converged`` is True: a verdict on the model, reached).
    evaluations : int
        Evaluations of the projection (one QR of the basis each).
    """

    parameters: FloatArray
    converged: bool
    degenerate: bool
    evaluations: int


@dataclass(frozen=True)
class _Point:
    q: FloatArray  # (K, p) orthonormal basis of range(B)
    coef: FloatArray  # (p, m)
    residual: FloatArray  # (K, m)
    ss: float  # sum of squared residuals


def _evaluate(b: FloatArray, x: FloatArray) -> _Point | None:
    """Project ``x`` on ``b`` by Householder QR; None if ``b`` is not of full rank."""
    if not np.all(np.isfinite(b)):
        return None
    q, r = (np.asarray(a, dtype=np.float64) for a in qr(b, mode="economic", check_finite=False))
    d = np.abs(np.diag(r))
    if d.size and not np.min(d) > 1e-13 * np.max(d):
        return None
    qx = q.T @ x
    residual = x - q @ qx
    coef = solve_triangular(r, qx, check_finite=False)
    return _Point(q, coef, residual, float(np.sum(residual**2)))


def refine(
    basis: Callable[[FloatArray], FloatArray],
    derivative: Callable[[FloatArray, FloatArray, FloatArray], FloatArray],
    x: FloatArray,
    start: FloatArray,
    scale: FloatArray,
    *,
    xtol: float,
    max_evaluations: int,
    degeneracy: Callable[[FloatArray], float] | None = None,
) -> Refinement:
    """Minimise the projected residual ``(I - B B+) X`` over the basis's parameters.

    Levenberg–Marquardt (Madsen, Nielsen and Tingleff, *Methods for Non-Linear Least
    Squares Problems*, DTU 2004, algorithm 3.16, with Nielsen's damping update) on the
    variable-projection functional, with Kaufman's Jacobian ``J_j = -P_perp dB_j C``
    (*BIT* 15, 49, 1975): the Golub–Pereyra term it drops lies in ``range(B)``, which
    the residual is orthogonal to, so the gradient ``J^T r`` is exact and the minima
    are the same; only the Gauss–Newton model of the curvature is simplified. One
    Householder QR of the basis per evaluation, reused for the Jacobian.

    Parameters
    ----------
    basis : callable
        ``basis(p)`` returns the basis ``B`` (K, q) at parameters ``p`` (n,).
    derivative : callable
        ``derivative(p, B, C)`` returns ``d(B C) / dp_j``, (K, m, n): channel by
        channel, for coefficients ``C`` (q, m).
    x : ndarray, shape (K, m)
        The data, one column per channel.
    start : ndarray, shape (n,)
        Starting parameters.
    scale : ndarray, shape (n,)
        Each parameter's natural unit: steps are measured in it.
    xtol : float
        Converged when the proposed step is at most this in every parameter's unit.
    max_evaluations : int
        Give up (not converged) after this many evaluations.
    degeneracy : callable, optional
        ``degeneracy(C)`` of the coefficients: above 1 for a cancelling pair. The
        refinement stops at an accepted point where it is above 1 and has grown since
        the previous one: the pair is closing in, along a valley with no minimum (a
        pair that is opening up again may be on its way out, and goes on).

    Returns
    -------
    Refinement
    """
    p = np.array(start, dtype=np.float64)
    k, m = x.shape
    n = p.size

    def normal(at: FloatArray, b: FloatArray, pt: _Point) -> tuple[FloatArray, FloatArray]:
        # Kaufman's Jacobian in the parameters' units: its Gram matrix and the gradient.
        d = derivative(at, b, pt.coef).reshape(k, m * n)
        d = d - pt.q @ (pt.q.T @ d)
        jac = d.reshape(k * m, n) * -scale
        h = jac.T @ jac
        g = jac.T @ pt.residual.ravel()
        return h, g

    b = basis(p)
    point = _evaluate(b, x)
    evaluations = 1
    if point is None or n == 0:
        return Refinement(p, point is not None, False, evaluations)
    h, g = normal(p, b, point)
    spread = degeneracy(point.coef) if degeneracy is not None else 0.0
    largest = float(np.max(np.diag(h)))
    # Nearly Gauss–Newton at first: the starts are close (the previous fit and a
    # spectral peak), and a larger damping would hold back a weak new component,
    # whose column of the Jacobian is short beside the strong ones'.
    damping = 1e-9 * largest
    nu = 2.0
    while True:
        if not (np.any(g) and largest > 0.0):
            return Refinement(p, True, False, evaluations)
        try:
            dz = -np.linalg.solve(h + damping * np.eye(n), g)
        except np.linalg.LinAlgError:  # singular only with a zero damping's underflow
            dz = np.full(n, np.inf)
        if not float(np.max(np.abs(dz))) > xtol:
            return Refinement(p, True, False, evaluations)
        if evaluations >= max_evaluations:
            return Refinement(p, False, False, evaluations)
        trial_p = p + dz * scale
        trial_b = basis(trial_p)
        trial = _evaluate(trial_b, x)
        evaluations += 1
        predicted = -float(2.0 * (g @ dz) + dz @ (h @ dz))
        if trial is not None and trial.ss < point.ss:
            rho = (point.ss - trial.ss) / predicted if predicted > 0.0 else 0.0
            flat = point.ss - trial.ss <= LSQ_TOL * point.ss and 0.0 < predicted <= (
                LSQ_TOL * point.ss
            )
            p, point = trial_p, trial
            if degeneracy is not None:
                was, spread = spread, degeneracy(point.coef)
                if spread > 1.0 and spread > was:
                    return Refinement(p, True, True, evaluations)
            if flat:
                return Refinement(p, True, False, evaluations)
            h, g = normal(p, trial_b, point)
            largest = float(np.max(np.diag(h)))
            damping = max(damping * max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3), 1e-15 * largest)
            nu = 2.0
        else:
            damping *= nu
            nu *= 2.0
