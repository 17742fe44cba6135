"""Libration frequencies of sampled signals: sinusoids shared by the channels.

:func:`tones` takes uniformly sampled libration angles (radians) over a time ``t``; in
``ggstab simulate`` that is ``tau = Omega t``, so frequencies come out in units of the
orbit rate (``omega / Omega``). It measures ``n`` sinusoid frequencies shared by one or
more channels (pitch alone; roll and yaw together): a windowed, zero-padded FFT finds
the peaks, and a joint nonlinear least-squares fit by variable projection
(:mod:`ggstab.numerics.projection`) refines them. Growth rates of unstable motion are
measured by :func:`ggstab.numerics.growth.growth_rate`.

Nothing here knows the equations of motion; the tests use synthetic signals with known
answers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import qr

from ggstab.numerics.arrays import BoolArray, FloatArray
from ggstab.numerics.projection import (
    DEGENERATE_AMPLITUDE,
    Projection,
    project,
    refine,
    samples,
)

IntArray = NDArray[np.intp]

#: A component whose amplitude (root-sum-square over channels) is below this fraction
#: of the largest component's is negligible: its frequency is reported as NaN.
NEGLIGIBLE = 1e-6
#: A component completing fewer cycles than this over the record (K samples of dt) is
#: reported as NaN: with the offset free, a fraction of a cycle is barely told from a
#: slow drift; clean records of 0.75 to 1 cycle still give the frequency.
MIN_CYCLES = 0.75
#: The FFT length is the next power of two of at least this many times the record.
ZERO_PADDING = 16
#: Components extracted beyond the ``n`` requested, to model harmonics (3f, f1 ± f2)
#: and offsets in the fit and to give a ``guess`` peaks to choose from.
EXTRA_COMPONENTS = 8
#: A spectral peak is a component rather than noise only if its power exceeds this
#: many times the median power of the residual spectrum (about 1e-6 false alarms per
#: record for white noise, see :func:`tones`).
NOISE_PEAK_RATIO = 30.0
#: Hann main-lobe half width in frequency bins (``2 pi / T``): peaks nearer than this
#: to each other are not resolved by the spectrum alone, and peaks below it (at low
#: frequency) are disturbed by their negative-frequency image.
HANN_HALF_WIDTH = 2.0
#: A guess takes the strongest free component within this fraction of its value (or
#: :data:`HANN_HALF_WIDTH` bins, if wider), else the nearest one.
GUESS_WINDOW = 0.15
#: A component seeded at a guess must end at least this many bins from the others.
SEED_APART = 0.05
#: The joint refinement has converged when its next step moves no frequency by more
#: than this many bins (about 1e-12 of a libration's frequency over 20 orbits).
STEP_TOL = 1e-10
#: The joint refinement gives up (not converged) after this many evaluations.
MAX_EVALUATIONS = 200


@dataclass(frozen=True)
class Tones:
    """Sinusoid frequencies shared by the channels of a signal, with their amplitudes.

    Attributes
    ----------
    frequencies : ndarray, shape (n,)
        Angular frequencies in radians per unit of ``t`` (over Omega when ``t`` is
        ``Omega t``), ascending; NaN (sorted last) where a component could not be
        resolved: negligible, indistinguishable from noise, too slow for the record,
        or from a fit that did not converge.
    amplitudes : ndarray, shape (m, n)
        Amplitude ``sqrt(a**2 + b**2)`` of each component (column) in each channel
        (row), in the signal's units; NaN in the columns of unresolved components.
    residual : float
        Root-mean-square of what the offset and the resolved components leave of the
        signal, over the root-mean-square of the signal less its mean (0 for a perfect
        fit; NaN for a constant signal). Harmonics and noise raise it.
    """

    frequencies: FloatArray
    amplitudes: FloatArray
    residual: float


# --------------------------------------------------------------------------- input


def _tone_basis(tc: FloatArray, freqs: FloatArray) -> FloatArray:
    """Columns 1, cos(w1 t), sin(w1 t), cos(w2 t), ... (K, 1 + 2 n)."""
    phase = np.outer(tc, freqs)
    b = np.empty((tc.size, 1 + 2 * freqs.size))
    b[:, 0] = 1.0
    b[:, 1::2] = np.cos(phase)
    b[:, 2::2] = np.sin(phase)
    return b


def _tone_derivative(tc: FloatArray, b: FloatArray, coef: FloatArray) -> FloatArray:
    """d/dw_j of a_j cos(w_j t) + b_j sin(w_j t): t (b_j cos - a_j sin), (K, m, n)."""
    c = b[:, np.newaxis, 1::2]
    s = b[:, np.newaxis, 2::2]
    d: FloatArray = tc[:, np.newaxis, np.newaxis] * (c * coef[2::2].T - s * coef[1::2].T)
    return d


def _refine_tones(
    tc: FloatArray, x: FloatArray, freqs: FloatArray, bin_width: float
) -> tuple[FloatArray, bool]:
    """Jointly refine the frequencies by variable projection; return them and success.

    A refinement stops, successfully, on a cancelling pair closing in: an amplitude
    above :data:`DEGENERATE_AMPLITUDE` times the signal and growing, two frequencies
    approaching each other to model a decay or a drift of amplitude, along a valley
    with no minimum at any finite separation. The pair is reported as NaN, unless a
    later component's refinement opens it up again.
    """
    peak = DEGENERATE_AMPLITUDE * float(np.max(np.abs(x)))
    end = refine(
        lambda w: _tone_basis(tc, w),
        lambda w, b, coef: _tone_derivative(tc, b, coef),
        x,
        freqs,
        np.full(freqs.size, bin_width),
        xtol=STEP_TOL,
        max_evaluations=MAX_EVALUATIONS,
        degeneracy=lambda coef: float(np.max(_amplitudes(coef))) / peak,
    )
    ok = end.converged and bool(np.all(np.isfinite(end.parameters)))
    return (np.abs(end.parameters) if ok else freqs), ok


# ------------------------------------------------------------------- spectrum


@dataclass(frozen=True)
class _Peak:
    omega: float
    power: float  # summed over channels, in the windowed spectrum's units
    significant: bool


class _Spectrum:
    """Hann-windowed, zero-padded power spectrum of residuals, summed over channels."""

    def __init__(self, tc: FloatArray, dt: float) -> None:
        k = tc.size
        self.tc = tc
        self.window = np.hanning(k)
        self.nfft = 1 << max(0, math.ceil(math.log2(ZERO_PADDING * k)))
        self.domega = 2.0 * math.pi / (self.nfft * dt)
        self.bin_width = 2.0 * math.pi / (k * dt)
        self.nyquist = math.pi / dt
        # A unit-amplitude tone has peak |sum w x e^{-iwt}| = sum(w) / 2.
        self.unit_power = (self.window.sum() / 2.0) ** 2
        # The low band's exact scan (see strongest): the same candidates for every
        # residual, none if the band reaches the Nyquist frequency.
        w_lo = MIN_CYCLES * self.bin_width
        w_hi = (HANN_HALF_WIDTH + 1.0) * self.bin_width
        self.low_grid = np.linspace(w_lo, w_hi, 64)
        self.low_band = _candidates(tc, self.low_grid) if w_hi < self.nyquist else None

    def power(self, r: FloatArray) -> FloatArray:
        spec = np.fft.rfft(self.window[:, np.newaxis] * r, n=self.nfft, axis=0)
        p: FloatArray = np.sum(spec.real**2 + spec.imag**2, axis=1)
        return p

    def noise_floor(self, p: FloatArray) -> float:
        """Median power away from zero frequency (a robust white-noise level)."""
        start = int(HANN_HALF_WIDTH * self.bin_width / self.domega) + 1
        return float(np.median(p[start:])) if p.size > start + 1 else 0.0

    def strongest(self, basis: FloatArray, r: FloatArray) -> _Peak | None:
        """Find the strongest component left in the residual ``r`` of a fit on ``basis``.

        Candidates are the interpolated local maxima of the Hann spectrum above
        :data:`HANN_HALF_WIDTH` bins and, below it, the maximum of an exact
        least-squares scan (where a Hann peak merges with its negative-frequency
        image). The winner is polished by an exact scan over ±1 bin.
        """
        p = self.power(r)
        floor = self.noise_floor(p)
        u = _orthonormal(basis)
        lo = int(HANN_HALF_WIDTH * self.bin_width / self.domega) + 1
        hi = p.size - 1
        inner = p[lo:hi]
        is_max = (inner > p[lo - 1 : hi - 1]) & (inner >= p[lo + 1 : hi + 1])
        best: tuple[float, float] | None = None
        if np.any(is_max):
            idx = lo + np.flatnonzero(is_max)
            i = int(idx[np.argmax(p[idx])])
            best = (self._interpolate(p, i), float(p[i]))
        # Low band: exact scan (powers converted to the windowed spectrum's scale).
        if self.low_band is not None:
            grid = self.low_grid
            gain = _scan(self.low_band, u, r)
            j = int(np.argmax(gain))
            low_power = self._gain_to_power(float(gain[j]))
            if best is None or low_power > best[1]:
                best = (float(grid[j]), low_power)
        if best is None or not best[1] > 0.0:
            return None
        omega = self._polish(u, r, best[0])
        return _Peak(omega, best[1], best[1] > NOISE_PEAK_RATIO * floor)

    def _gain_to_power(self, gain: float) -> float:
        # Removing a tone of amplitude A cuts the residual sum of squares by K A^2 / 2.
        return float(2.0 * gain / self.tc.size * self.unit_power)

    def _interpolate(self, p: FloatArray, i: int) -> float:
        # Quadratic through the log power of the three bins around the maximum
        # (Gaussian interpolation: nearly exact for a Hann main lobe once zero-padded).
        with np.errstate(divide="ignore"):
            a, b, c = np.log(p[i - 1 : i + 2])
        den = a - 2.0 * b + c
        delta = 0.5 * (a - c) / den if np.isfinite(den) and den < 0.0 else 0.0
        return (i + float(np.clip(delta, -0.5, 0.5))) * self.domega

    def _polish(self, u: FloatArray, r: FloatArray, omega: float) -> float:
        grid = omega + self.bin_width * np.linspace(-1.0, 1.0, 41)
        grid = grid[(grid > 0.5 * MIN_CYCLES * self.bin_width) & (grid < self.nyquist)]
        if grid.size < 3:
            return omega
        gain = _scan(_candidates(self.tc, grid), u, r)
        j = int(np.argmax(gain))
        if 0 < j < grid.size - 1:
            a, b, c = gain[j - 1 : j + 2]
            den = a - 2.0 * b + c
            if den < 0.0:
                return float(grid[j] + 0.5 * (a - c) / den * (grid[1] - grid[0]))
        return float(grid[j])


@dataclass(frozen=True)
class _Candidates:
    """The sinusoids a scan tries: one row per column, the cosines then the sines."""

    rows: FloatArray  # (2G, K)
    cc: FloatArray  # (G,) the cosines' squared norms
    ss: FloatArray  # (G,) the sines'
    cs: FloatArray  # (G,) their products


def _candidates(tc: FloatArray, grid: FloatArray) -> _Candidates:
    """``cos(w_g t)`` and ``sin(w_g t)`` on the uniform ``grid``, with their Gram terms."""
    g = grid.size
    # exp(i w_g t) for the uniform grid by repeated multiplication (phase errors of
    # a few g ulps), cheaper than 2 G trigonometric columns; row by row in place (a
    # cumulative product along the first axis of a complex array is several times
    # slower).
    e = np.empty((g, tc.size), dtype=np.complex128)
    e[0] = np.exp(1j * grid[0] * tc)
    if g > 1:
        step = np.exp(1j * (grid[1] - grid[0]) * tc)
        for i in range(1, g):
            np.multiply(e[i - 1], step, out=e[i])
    c, s = e.real, e.imag
    return _Candidates(
        np.concatenate((c, s)),
        np.einsum("gk,gk->g", c, c),
        np.einsum("gk,gk->g", s, s),
        np.einsum("gk,gk->g", c, s),
    )


def _scan(cand: _Candidates, u: FloatArray, r: FloatArray) -> FloatArray:
    """Exact cut in the residual sum of squares from adding a sinusoid at each frequency.

    ``r`` is the residual of the least-squares fit on a basis whose range ``u``
    spans orthonormally; each candidate pair ``c, s`` (:func:`_candidates`) is
    projected off the basis and the residual projected on the pair. As ``r`` is
    orthogonal to ``u``, ``P_perp c . r = c . r`` and ``P_perp c . P_perp s =
    c . s - (u^T c) . (u^T s)``: one product with ``u``, and the candidates' own
    Gram terms reusable from scan to scan.
    """
    g = cand.cc.size
    a = cand.rows @ u  # (2G, q): the candidates' components in range(u)
    ac, as_ = a[:g], a[g:]
    gcc = cand.cc - np.einsum("gq,gq->g", ac, ac)
    gss = cand.ss - np.einsum("gq,gq->g", as_, as_)
    gcs = cand.cs - np.einsum("gq,gq->g", ac, as_)
    ucs = cand.rows @ r  # (2G, m)
    uc, us = ucs[:g], ucs[g:]
    det = gcc * gss - gcs**2
    num = (
        gss[:, np.newaxis] * uc**2
        - 2.0 * gcs[:, np.newaxis] * uc * us
        + gcc[:, np.newaxis] * us**2
    )
    good = (det > 1e-12 * gcc * gss) & (gcc > 0.0) & (gss > 0.0)
    gain = np.zeros(g)
    gain[good] = np.sum(num[good], axis=1) / det[good]
    return gain


def _orthonormal(basis: FloatArray) -> FloatArray:
    """Return an orthonormal basis of the basis's range (Householder QR)."""
    q: FloatArray = np.asarray(qr(basis, mode="economic", check_finite=False)[0], np.float64)
    return q


# ---------------------------------------------------------------------- tones


def _check_n_and_guess(
    n: int, guess: FloatArray | None, k: int, nyquist: float
) -> FloatArray | None:
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    if 2 * n + 2 > k:
        raise ValueError(f"{n} tones need at least {2 * n + 2} samples, got {k}")
    if guess is None:
        return None
    if np.iscomplexobj(guess):
        raise ValueError("guess must be real")
    g = np.asarray(guess, dtype=np.float64)
    if g.shape != (n,):
        raise ValueError(f"guess must have shape ({n},), got {g.shape}")
    if not np.all(np.isfinite(g)) or np.any(g <= 0.0) or np.any(g >= nyquist):
        raise ValueError(f"guess frequencies must be in (0, {nyquist:.6g}) (the Nyquist limit)")
    return g


def tones(t: FloatArray, signals: FloatArray, n: int, *, guess: FloatArray | None = None) -> Tones:
    """Measure ``n`` sinusoid frequencies shared by the channels of a signal.

    Parameters
    ----------
    t : ndarray, shape (K,)
        Uniformly spaced, increasing sample times.
    signals : ndarray, shape (K,) or (m, K)
        One row per channel (pitch; or roll and yaw), each a sum of the same
        sinusoids with its own amplitudes and phases, plus an offset.
    n : int
        Number of frequencies to measure.
    guess : ndarray, shape (n,), optional
        Expected frequencies (e.g. linear theory's). They only choose among the
        components the spectrum shows and seed a component the spectrum cannot
        separate from a neighbour; every reported frequency is fitted to the data.

    Returns
    -------
    Tones
        Frequencies (ascending, NaN last for unresolved components), amplitudes per
        channel and the relative rms residual.

    Raises
    ------
    ValueError
        If ``t`` is not one-dimensional, increasing and uniformly sampled, the lengths
        differ, values are not finite, ``n`` is not a positive integer or ``guess``
        has the wrong shape or values outside ``(0, Nyquist)``.

    Notes
    -----
    The method, with the signal centred on its mean and time on the record's middle:

    1. **Extraction** (greedy, after Laskar's frequency analysis, NAFF: Laskar,
       *Icarus* 88, 266, 1990). Repeatedly take the strongest peak of the summed
       power spectrum of what the current fit leaves: Hann window, zero padding to
       :data:`ZERO_PADDING` times the record, quadratic interpolation of the log
       power around the peak bin (a Hann main lobe is nearly Gaussian; Gasior and
       Gonzalez, CERN-AB-2004-023). Below :data:`HANN_HALF_WIDTH` bins a tone merges
       with its negative-frequency image, so there an exact least-squares scan (the
       cut in the residual sum of squares from adding that sinusoid, i.e. the
       generalized periodogram) takes the spectrum's place; each new frequency is
       polished by the same scan over ±1 bin. After each addition all frequencies
       so far are refitted jointly (step 2), so the residual no longer carries the
       strong components' leakage and a weak or close neighbour shows as a peak of
       its own. Up to :data:`EXTRA_COMPONENTS` more components than ``n`` are taken
       while they stand out of the noise, to model harmonics and offsets.
    2. **Variable projection** (Golub and Pereyra, *SIAM J. Numer. Anal.* 10, 413,
       1973). For given frequencies the per-channel offset and cosine and sine
       amplitudes are a linear least-squares problem; its residual, a function of
       the shared frequencies alone, is minimised by Levenberg–Marquardt with
       Kaufman's Jacobian (:func:`ggstab.numerics.projection.refine`) until no
       frequency would move by more than :data:`STEP_TOL` bins, within
       :data:`MAX_EVALUATIONS` evaluations. A signal that is not a sum of steady
       tones (a decaying, growing or beating libration) is fitted by a cancelling
       pair: two frequencies closing on each other with amplitudes above
       :data:`DEGENERATE_AMPLITUDE` times the signal, along a valley with no
       minimum. The refinement stops when such a pair closes in (its amplitudes
       growing), and the pair is reported as NaN unless a later component's
       refinement opens it up again.
       Noiseless, this converges to the true frequencies to rounding error;
       with white noise it is the maximum-likelihood estimate, whose error reaches
       the Cramér–Rao bound (Rife and Boorstyn, *IEEE Trans. Inf. Theory* 20, 591,
       1974).
    3. **Selection.** Without ``guess`` the ``n`` components of largest summed
       squared amplitude are reported (a mode weaker than the ``n``-th strongest
       harmonic is then missed: give a guess). With ``guess``, each guessed
       frequency in turn (the best-matched first) takes the strongest component not
       yet taken within :data:`GUESS_WINDOW` of it (at least
       :data:`HANN_HALF_WIDTH` bins), else the nearest one not taken. If the
       nearest component is already taken and lies within
       :data:`HANN_HALF_WIDTH` bins, the spectrum may not have separated two
       components: one is started at the guess and the whole fit refined again,
       and kept only if it ends resolved and at least :data:`SEED_APART` bins from
       the others. A wrong guess therefore ends on a component the data show, never
       on the guess.

    A component is reported as NaN when its amplitude (root-sum-square over the
    channels) is below :data:`NEGLIGIBLE` of the largest, its power in the residual
    spectrum would not exceed :data:`NOISE_PEAK_RATIO` times that spectrum's median
    (white noise reaches that with probability ``2**-30`` per bin for one channel),
    it completes fewer than :data:`MIN_CYCLES` cycles over the record (too short a
    record: a fraction of a cycle cannot be told from drift), its amplitude exceeds
    :data:`DEGENERATE_AMPLITUDE` times the signal (a cancelling pair), or the fit
    did not converge (then all are NaN). Nothing above the Nyquist frequency can be
    measured; a tone there aliases.

    Examples
    --------
    >>> t = np.linspace(0.0, 40.0 * np.pi, 2000)
    >>> x = 0.1 * np.cos(0.7 * t + 0.3) + 0.02 * np.sin(1.9 * t)
    >>> m = tones(t, x, 2)
    >>> np.round(m.frequencies, 10).tolist(), np.round(m.amplitudes, 10).tolist()
    ([0.7, 1.9], [[0.1, 0.02]])
    """
    tt, x = samples(t, signals, min_samples=4)
    k, m = x.shape
    dt = (tt[-1] - tt[0]) / (k - 1)
    g = _check_n_and_guess(n, guess, k, math.pi / dt)
    n = int(n)
    nan = Tones(np.full(n, np.nan), np.full((m, n), np.nan), math.nan)
    x = x - x.mean(axis=0)
    scale = float(np.sqrt(np.mean(x**2)))
    if scale == 0.0:
        return nan
    x = x / scale
    tc = tt - 0.5 * (tt[0] + tt[-1])
    spectrum = _Spectrum(tc, dt)

    freqs, ok = _extract(spectrum, x, n)
    if not ok:
        return nan
    if g is not None:
        freqs, chosen = _choose_by_guess(spectrum, x, freqs, g)
    else:
        chosen = np.argsort(-_strength(tc, x, freqs), kind="stable")[:n]

    fit = project(_tone_basis(tc, freqs), x)
    amp = _amplitudes(fit.coef)
    resolved = _resolved(spectrum, fit, freqs, amp, np.max(np.abs(x)))
    sel = chosen[resolved[chosen]]
    order = sel[np.argsort(freqs[sel], kind="stable")]
    out_f = np.full(n, np.nan)
    out_a = np.full((m, n), np.nan)
    out_f[: order.size] = freqs[order]
    out_a[:, : order.size] = amp[:, order] * scale
    # What the offset and the reported components leave.
    cols = np.concatenate(([0], 1 + 2 * order, 2 + 2 * order))
    left = x - _tone_basis(tc, freqs)[:, cols] @ fit.coef[cols]
    residual = float(np.sqrt(np.mean(left**2)))
    return Tones(out_f, out_a, residual)


def _amplitudes(coef: FloatArray) -> FloatArray:
    """Per channel amplitude of each component, (m, n), from coefficients (1 + 2 n, m)."""
    out: FloatArray = np.hypot(coef[1::2], coef[2::2]).T
    return out


def _extract(spectrum: _Spectrum, x: FloatArray, n: int) -> tuple[FloatArray, bool]:
    """Greedy extraction with joint refinement (step 1 of :func:`tones`)."""
    tc = spectrum.tc
    k = tc.size
    most = min(n + EXTRA_COMPONENTS, (k - 2) // 2)
    freqs = np.empty(0)
    largest = 0.0
    while freqs.size < most:
        basis = _tone_basis(tc, freqs)
        fit = project(basis, x)
        peak = spectrum.strongest(basis, fit.residual)
        if peak is None:
            if freqs.size >= n:
                break
            return freqs, False
        if freqs.size >= n and (not peak.significant or peak.power < (NEGLIGIBLE**2) * largest):
            break
        largest = max(largest, peak.power)
        refined, ok = _refine_tones(tc, x, np.append(freqs, peak.omega), spectrum.bin_width)
        if not ok:
            if freqs.size >= n:
                break
            return freqs, False
        freqs = refined
    return freqs, freqs.size >= n


def _strength(tc: FloatArray, x: FloatArray, freqs: FloatArray) -> FloatArray:
    """Root-sum-square amplitude over the channels of each component."""
    strength: FloatArray = np.sqrt(
        np.sum(_amplitudes(project(_tone_basis(tc, freqs), x).coef) ** 2, axis=0)
    )
    return strength


def _choose_by_guess(
    spectrum: _Spectrum, x: FloatArray, freqs: FloatArray, guess: FloatArray
) -> tuple[FloatArray, IntArray]:
    """Give each guess a component (step 3 of :func:`tones`); seed unresolved ones."""
    tc = spectrum.tc
    near = HANN_HALF_WIDTH * spectrum.bin_width
    strength = _strength(tc, x, freqs)
    taken: list[int] = []
    # Guesses with a clear match first.
    for gi in np.argsort(np.min(np.abs(freqs[:, None] - guess[None, :]), axis=0)):
        g = float(guess[gi])
        dist = np.abs(freqs - g)
        window = max(near, GUESS_WINDOW * g)
        free = [c for c in np.argsort(dist).tolist() if c not in taken]
        in_window = [c for c in free if dist[c] <= window]
        pick = max(in_window, key=lambda c: strength[c]) if in_window else None
        nearest = int(np.argmin(dist))
        if nearest in taken and dist[nearest] < near and (pick is None or dist[pick] >= near):
            seeded = _seed(spectrum, x, freqs, g)
            if seeded is not None:
                freqs = seeded
                strength = _strength(tc, x, freqs)
                taken.append(freqs.size - 1)
                continue
        if pick is None and free:
            pick = free[0]
        if pick is not None:
            taken.append(pick)
    return freqs, np.array(taken, dtype=np.intp)


def _seed(spectrum: _Spectrum, x: FloatArray, freqs: FloatArray, g: float) -> FloatArray | None:
    """Refit with a component started at ``g``; None unless it ends resolved and apart."""
    trial, ok = _refine_tones(spectrum.tc, x, np.append(freqs, g), spectrum.bin_width)
    if not ok:
        return None
    fit = project(_tone_basis(spectrum.tc, trial), x)
    resolved = _resolved(spectrum, fit, trial, _amplitudes(fit.coef), float(np.max(np.abs(x))))
    apart = np.min(np.abs(trial[:-1] - trial[-1])) > SEED_APART * spectrum.bin_width
    return trial if resolved[-1] and apart else None


def _resolved(
    spectrum: _Spectrum, fit: Projection, freqs: FloatArray, amp: FloatArray, peak: float
) -> BoolArray:
    """Which components are resolved (see the Notes of :func:`tones`)."""
    strength = np.sqrt(np.sum(amp**2, axis=0))
    floor = spectrum.noise_floor(spectrum.power(fit.residual))
    cycles = freqs / spectrum.bin_width
    ok: BoolArray = (
        (strength >= NEGLIGIBLE * np.max(strength))
        & (strength**2 * spectrum.unit_power > NOISE_PEAK_RATIO * floor)
        & (cycles >= MIN_CYCLES)
        & (freqs < spectrum.nyquist)
        & np.all(amp <= DEGENERATE_AMPLITUDE * peak, axis=0)
    )
    return ok
