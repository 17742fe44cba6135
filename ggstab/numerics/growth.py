"""The largest exponential growth rate of a sampled signal: matrix pencil, then least squares.

:func:`growth_rate` takes uniformly sampled signals over a time ``t``; in ``ggstab
simulate`` that is ``tau = Omega t``, so growth rates come out in units of the orbit
rate (``sigma / Omega``). Nothing here knows the equations of motion; the tests use
synthetic signals with known answers.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from ggstab.numerics.arrays import BoolArray, ComplexArray, FloatArray, IntArray
from ggstab.numerics.projection import (
    DEGENERATE_AMPLITUDE,
    LSQ_TOL,
    Projection,
    project,
    samples,
)

#: Growth: a term counts only if its envelope at the end of the window is at least
#: this fraction of the largest term's (weaker terms are transients, noise or
#: nonlinear products still too small to matter).
GROWTH_SHARE = 0.05
#: Growth: a term whose exponent matches a sum of two or three stronger terms'
#: exponents within this fraction (plus half of one over the window length) is a nonlinear
#: product (``2 lambda``, ``3 lambda``, ``lambda1 + lambda2``), not a mode.
PRODUCT_TOLERANCE = 0.05
#: Growth: matrix-pencil singular values below this fraction of the largest are noise.
PENCIL_RTOL = 1e-10
#: Growth: at most this many exponents (a conjugate pair counts two).
MAX_ORDER = 24
#: Growth: singular values below this many times their median are noise.
NOISE_SINGULAR = 4.0
#: Growth: the pencil parameter (Hankel window length) is at most this.
MAX_PENCIL = 100
#: Growth: at most this many Hankel rows (shifts) per channel.
PENCIL_ROWS = 400
#: Growth: the refinement gives up (the pencil's exponents stand) after this many
#: residual evaluations per parameter (plus one). A refinement that converges on the
#: shipped examples needs at most 12; one that does not is crawling along a flat
#: valley of weak, noise-fitting terms and would not converge in 50 either.
NFEV_PER_PARAMETER = 20
#: Growth: the refinement also gives up (as when out of budget) when its lowest sum of
#: squares has fallen by less than this fraction over the last :data:`STALL_WINDOW`
#: evaluations per parameter (plus one; at least :data:`MIN_STALL_WINDOW`): it
#: crawls along the floor of a flat valley. On the shipped examples a converging fit
#: falls by at least 5% in any such window until it converges; the wheeled example's
#: falls by 1e-6 per 50 evaluations from its 100th on, the 3U boom's by 3e-3 around
#: its 350th, and both used to run to their budgets of 1200 and 1250 evaluations.
STALLED = 1e-2
STALL_WINDOW = 2
MIN_STALL_WINDOW = 50


def growth_rate(t: FloatArray, signals: FloatArray) -> float:
    """Measure the largest exponential growth rate present in the signals.

    Parameters
    ----------
    t : ndarray, shape (K,)
        Uniformly spaced, increasing sample times: the window to fit, while the
        motion is still small enough to be linear.
    signals : ndarray, shape (K,) or (m, K)
        One row per channel.

    Returns
    -------
    float
        The largest real part ``sigma`` of the exponents ``lambda`` of the terms
        ``c exp(lambda t)`` the signals are made of, per unit of ``t``. For bounded
        signals it is about 0 (of either sign: ~1e-10 for clean samples, larger with
        noise or over a short window), negative for decaying ones; NaN for an
        all-zero signal. A caller judging stability should compare it with a
        threshold of the order of one over the window length.

    Raises
    ------
    ValueError
        If ``t`` is not one-dimensional, increasing and uniformly sampled, the lengths
        differ, values are not finite or there are fewer than 12 samples.

    Notes
    -----
    The signals are modelled as a sum of real exponentials and exponentially
    growing or decaying sinusoids, shared by the channels:
    ``x_c(t) = sum_i exp(sigma_i t) (a_ci cos(omega_i t) + b_ci sin(omega_i t))``.
    This covers divergence (``a e^{sigma t} + b e^{-sigma t}``), oscillatory growth
    with its decaying partners, stable librations (``sigma = 0``) and an offset.

    1. **Matrix pencil** (Hua and Sarkar, *IEEE Trans. ASSP* 38, 814, 1990; Sarkar
       and Pereira, *IEEE Antennas Propag. Mag.* 37(1), 48, 1995): the channels'
       Hankel matrices, stacked, are reduced to the right singular vectors above
       :data:`PENCIL_RTOL` of the largest singular value and above
       :data:`NOISE_SINGULAR` times their median (a noise level); the eigenvalues
       ``z`` of the shifted pencil give ``lambda = log(z) / dt``. The pencil
       parameter is ``min(K / 2, MAX_PENCIL)`` and at most :data:`PENCIL_ROWS`
       evenly spread shifts are kept per channel (any shifts span the same row
       space), which bounds the cost. Exact for noiseless sums of exponentials.
    2. **Least squares**: the exponents are refined by variable projection (for
       given exponents the per-channel coefficients are linear), started from the
       pencil's; the refinement is kept only if it converges (within
       :data:`NFEV_PER_PARAMETER` evaluations per parameter) and lowers the
       residual.
    3. **Which terms count**: a term's envelope at the end of the window must be at
       least :data:`GROWTH_SHARE` of the largest term's there, and a term whose
       exponent is the sum of two or three stronger terms' exponents (within
       :data:`PRODUCT_TOLERANCE`) is a nonlinear product (``2 lambda``,
       ``3 lambda``...), not a mode, and is ignored. Products that grow faster than
       the mode are thus ignored, but the window should still end while the motion
       is small.

    Components at the Nyquist frequency (negative real ``z``) are ignored. On clean
    synthetic signals with three to six e-foldings (and at least one cycle of any
    oscillation) the tests find the rate to better than 1e-6 relative (about 1e-10
    typically); with white noise of 1e-3 of the final amplitude, to a few 1e-3;
    with quadratic and cubic products reaching 5% of a 0.05 rad mode, to 1e-3.
    A window of under one e-folding, or under a cycle of an oscillatory mode with
    noise, is unreliable.

    Examples
    --------
    >>> t = np.linspace(0.0, 10.0, 500)
    >>> x = 1e-3 * (np.exp(0.4 * t) + 0.5 * np.exp(-0.4 * t))
    >>> round(growth_rate(t, x), 10)
    0.4
    """
    tt, x = samples(t, signals, min_samples=12)
    k = x.shape[0]
    dt = (tt[-1] - tt[0]) / (k - 1)
    peak = float(np.max(np.abs(x)))
    if peak == 0.0:
        return math.nan
    x = x / peak
    lam = _pencil(x, dt)
    if lam.size == 0:
        return math.nan
    tc = tt - tt[0]
    span = float(tc[-1])
    fit = project(_exp_basis(tc, lam), x)
    weights = _envelopes(fit.coef, lam, span)[0]
    lam = lam[weights >= 1e-9]
    lam, fit = _refine_growth(tc, x, lam, span)
    return _largest_mode(lam, _envelopes(fit.coef, lam, span)[1], span)


def _pencil(x: FloatArray, dt: float) -> ComplexArray:
    """Matrix-pencil exponents, one per real root or conjugate pair (Im >= 0)."""
    k = x.shape[0]
    pencil = min(k // 2, MAX_PENCIL)
    # Any set of shifts spans the same row space: keep at most PENCIL_ROWS of them
    # per channel, evenly spread, to bound the SVD's cost.
    shifts = np.unique(np.linspace(0, k - pencil - 1, min(k - pencil, PENCIL_ROWS)).astype(int))
    hankel = np.vstack(
        [sliding_window_view(x[:, c], pencil + 1)[shifts] for c in range(x.shape[1])]
    )
    _, s, vt = np.linalg.svd(hankel, full_matrices=False)
    if not s[0] > 0.0:
        return np.empty(0, dtype=np.complex128)
    level = max(PENCIL_RTOL * s[0], NOISE_SINGULAR * float(np.median(s)))
    order = min(int(np.sum(s > level)), MAX_ORDER, pencil - 1)
    if order == 0:
        return np.empty(0, dtype=np.complex128)
    v = vt[:order].T
    shift = np.linalg.lstsq(v[:-1], v[1:], rcond=None)[0]
    z = np.linalg.eigvals(shift)
    z = z[(z.imag > 0.0) | ((z.imag == 0.0) & (z.real > 0.0))]
    # Terms that would swing by more than e^300 over the record are not measurable
    # (and z = 0 has no logarithm).
    z = z[np.abs(np.log(np.abs(z) + 1e-300)) * k < 300.0]
    lam: ComplexArray = np.log(z.astype(np.complex128)) / dt
    return lam


def _exp_basis(tc: FloatArray, lam: ComplexArray, pairs: BoolArray | None = None) -> FloatArray:
    """Columns exp(sigma t) [cos, sin](omega t), each scaled to peak 1 at an end.

    ``pairs`` marks the terms that take two columns; by default those with omega > 0.
    A refinement passes its own, fixed, so that a trial omega crossing zero keeps the
    basis's layout.
    """
    cols = []
    span = tc[-1]
    two = lam.imag > 0.0 if pairs is None else pairs
    for lm, pair in zip(lam, two, strict=True):
        ref = span if lm.real > 0.0 else 0.0
        env = np.exp(lm.real * (tc - ref))
        if pair:
            cols += [env * np.cos(lm.imag * tc), env * np.sin(lm.imag * tc)]
        else:
            cols.append(env)
    return np.column_stack(cols) if cols else np.empty((tc.size, 0))


def _envelopes(coef: FloatArray, lam: ComplexArray, span: float) -> tuple[FloatArray, FloatArray]:
    """Each term's largest envelope over the window and its envelope at the end.

    Both are the maximum over channels, relative to the signal's peak (1 here).
    """
    peak = np.empty(lam.size)
    end = np.empty(lam.size)
    row = 0
    for i, lm in enumerate(lam):
        width = 2 if lm.imag > 0.0 else 1
        a = float(np.max(np.sqrt(np.sum(coef[row : row + width] ** 2, axis=0))))
        row += width
        peak[i] = a
        end[i] = a if lm.real > 0.0 else a * math.exp(lm.real * span)
    return peak, end


def _refine_growth(
    tc: FloatArray, x: FloatArray, lam: ComplexArray, span: float
) -> tuple[ComplexArray, Projection]:
    """Refine the exponents by variable projection; keep the pencil's if that is better.

    Parameters are every term's ``sigma`` then every pair's ``omega``. The basis
    columns peak at 1 at one end of the window (:func:`_exp_basis`), so no trial
    exponent overflows and no bounds are needed.
    """
    # Imported here: a third of a second that a run with no growth to fit never pays.
    from scipy.optimize import least_squares

    start = project(_exp_basis(tc, lam), x)
    if lam.size == 0:
        return lam, start
    pairs = lam.imag > 0.0
    width = np.where(pairs, 2, 1)
    first = np.concatenate(([0], np.cumsum(width)[:-1]))
    pair_terms = np.flatnonzero(pairs)

    def unpack(p: FloatArray) -> ComplexArray:
        out = p[: lam.size].astype(np.complex128)
        out[pairs] += 1j * p[lam.size :]
        return out

    # Levenberg–Marquardt asks for the Jacobian where it last evaluated the residual:
    # the basis and its projection are kept for it (the same numbers, computed once).
    last: dict[bytes, tuple[FloatArray, Projection]] = {}

    def projected(p: FloatArray) -> tuple[FloatArray, Projection]:
        key = p.tobytes()
        if key not in last:
            last.clear()
            basis = _exp_basis(tc, unpack(p), pairs)
            last[key] = (basis, project(basis, x))
        return last[key]

    # The lowest sum of squares after each evaluation, to tell a crawl (see STALLED).
    lowest: list[float] = []
    window = max(STALL_WINDOW * (lam.size + pair_terms.size + 1), MIN_STALL_WINDOW)

    def fun(p: FloatArray) -> FloatArray:
        r = projected(p)[1].residual
        ss = float(np.sum(r**2))
        lowest.append(min(ss, lowest[-1]) if lowest else ss)
        if len(lowest) > window and lowest[-window - 1] - lowest[-1] <= STALLED * lowest[-1]:
            raise _Stalled
        return r.ravel()

    # Which columns make each term: summing a column block is a product with this.
    selector = np.zeros((int(width.sum()), lam.size))
    selector[np.arange(selector.shape[0]), np.repeat(np.arange(lam.size), width)] = 1.0

    def jac(p: FloatArray) -> FloatArray:
        basis, fit = projected(p)
        return _growth_jacobian(tc, basis, fit, p[: lam.size], first, pair_terms, selector)

    x0 = np.concatenate((lam.real, lam.imag[pairs]))
    try:
        sol = least_squares(
            fun,
            x0,
            jac=jac,
            method="lm",
            x_scale=np.full(x0.size, 1.0 / span),
            xtol=LSQ_TOL,
            ftol=LSQ_TOL,
            gtol=LSQ_TOL,
            max_nfev=NFEV_PER_PARAMETER * (x0.size + 1),
        )
    except _Stalled:
        return lam, start
    if sol.status > 0 and np.all(np.isfinite(sol.x)):
        new = unpack(np.concatenate((sol.x[: lam.size], np.abs(sol.x[lam.size :]))))
        fit = project(_exp_basis(tc, new), x)
        # Not if it is worse, or degenerate: near-collinear terms with huge cancelling
        # coefficients, the least-squares way of fitting a term the model lacks.
        better = np.sum(fit.residual**2) <= np.sum(start.residual**2)
        if better and np.max(_envelopes(fit.coef, new, span)[0]) <= DEGENERATE_AMPLITUDE:
            return new, fit
    return lam, start


class _Stalled(Exception):
    """The refinement crawls: its sum of squares has stopped falling (:data:`STALLED`)."""


def _growth_jacobian(
    tc: FloatArray,
    b: FloatArray,
    fit: Projection,
    sigma: FloatArray,
    first: IntArray,
    pair_terms: IntArray,
    selector: FloatArray,
) -> FloatArray:
    """Golub–Pereyra Jacobian of the projected residual, all parameters at once.

    For each parameter, ``-P_perp dB C - (B+)^T dB^T r`` (Golub and Pereyra 1973,
    eq. 4.1; ``B+ = V S^-1 U^T`` from the projection's SVD), with the derivatives
    of the basis written out: ``d/d sigma`` of a term's columns is ``(t - ref)`` times them
    (``ref`` the end where they peak at 1), ``d/d omega`` of ``(e cos, e sin)`` is
    ``t (-e sin, e cos)``. Parameters: the terms' sigmas, then the pairs' omegas.
    """
    k, m = fit.residual.shape
    r = fit.residual
    c0 = first[pair_terms]
    ref = np.where(sigma > 0.0, tc[-1], 0.0)
    # dB C, (K, m, n). Each term's columns summed (a product with ``selector``, but
    # at most two nonzero entries a row: the same sums, without the product).
    coef_t = np.ascontiguousarray(fit.coef.T)  # (m, q): broadcasting a strided one is slow
    products = b[:, np.newaxis, :] * coef_t  # (K, m, q)
    terms = products[:, :, first]
    terms[:, :, pair_terms] += products[:, :, c0 + 1]
    d_sigma = (tc[:, np.newaxis] - ref)[:, np.newaxis, :] * terms
    b_cos = b[:, c0][:, np.newaxis, :]
    b_sin = b[:, c0 + 1][:, np.newaxis, :]
    d_omega = tc[:, np.newaxis, np.newaxis] * (b_cos * coef_t[:, c0 + 1] - b_sin * coef_t[:, c0])
    dbc = np.concatenate((d_sigma, d_omega), axis=2).reshape(k, -1)
    term1 = dbc - fit.u @ (fit.u.T @ dbc)
    # V^T dB^T r for each parameter, (rank, m, n).
    g_sigma = ((tc[:, np.newaxis] - selector @ ref) * b).T @ r  # (q, m)
    w_sigma = np.einsum("rq,qm,qt->rmt", fit.vt, g_sigma, selector)
    tr = tc[:, np.newaxis] * r
    g_cos = -(b[:, c0 + 1].T @ tr)  # (P, m): the cosine columns' rows, (-t e sin)^T r
    g_sin = b[:, c0].T @ tr  # the sine columns' rows, (t e cos)^T r
    w_omega = fit.vt[:, np.newaxis, c0] * g_cos.T + fit.vt[:, np.newaxis, c0 + 1] * g_sin.T
    w = np.concatenate((w_sigma, w_omega), axis=2) / fit.s[:, np.newaxis, np.newaxis]
    term2 = fit.u @ w.reshape(w.shape[0], -1)
    jac: FloatArray = -(term1 + term2).reshape(k * m, -1)
    return jac


def _largest_mode(lam: ComplexArray, end: FloatArray, span: float) -> float:
    """Largest growth rate among the terms that count (step 3 of :func:`growth_rate`)."""
    if lam.size == 0 or not np.max(end) > 0.0:
        return math.nan
    share = end / np.max(end)
    order = np.argsort(-share, kind="stable")
    modes: list[complex] = []
    for i in order:
        if share[i] < GROWTH_SHARE:
            break
        lm = complex(lam[i])
        basis = [b for mm in modes if abs(mm) > 1.0 / span for b in (mm, mm.conjugate())]
        sums = [
            complex(sum(combo))
            for r in (2, 3)
            for combo in itertools.combinations_with_replacement(basis, r)
        ]
        product = any(
            abs(lm - c) <= PRODUCT_TOLERANCE * abs(c) + 0.5 / span
            for c in sums
            if abs(c) > 1.0 / span
        )
        if not product:
            modes.append(lm)
    return max(mm.real for mm in modes) if modes else math.nan
