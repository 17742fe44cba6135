"""Variable projection's Levenberg–Marquardt (:func:`ggstab.numerics.projection.refine`).

Checked against signals with known frequencies, against a finite-difference gradient
of the sum of squares (Kaufman's Jacobian keeps the gradient exact), and for its
budget: a realistic many-component record converges in a bounded number of
evaluations, and a decaying libration, which no sum of steady tones fits, is given
up quickly (the old refinement crawled for over a thousand evaluations there).
"""

from __future__ import annotations

import numpy as np
import pytest

import ggstab.numerics.tones as tones_module
from ggstab.numerics.projection import Refinement, project, refine
from ggstab.numerics.tones import _tone_basis, _tone_derivative, tones

T20 = np.linspace(0.0, 40.0 * np.pi, 2001)  # 20 orbits, 100 samples per orbit
TC = T20 - 0.5 * T20[-1]  # time on the record's middle, as tones() fits
BIN = 2.0 * np.pi / (T20[-1] - T20[0])
# Two roll–yaw modes with the harmonics and combination tones a nonlinear libration
# shows, each channel its own amplitudes and phases: ten components.
MODES = np.array([0.8636, 1.9506])
FREQS = np.concatenate((MODES, [3 * MODES[0], 1.9506 - 0.8636, 1.9506 + 0.8636, 2 * 1.9506]))
FREQS = np.concatenate((FREQS, [2 * 0.8636 + 1.9506, 2 * 1.9506 - 0.8636, 3.9, 0.31]))


def _record(freqs: np.ndarray, seed: int = 3) -> np.ndarray:
    rng = np.random.default_rng(seed)
    amp = np.concatenate(([1.0, 0.6], 10.0 ** rng.uniform(-4.0, -2.0, freqs.size - 2)))
    out = np.zeros((TC.size, 2))
    for c in range(2):
        phase = rng.uniform(0.0, 2.0 * np.pi, freqs.size)
        gain = rng.uniform(0.3, 1.0, freqs.size)
        out[:, c] = 0.02 + np.sum(gain * amp * np.cos(np.outer(TC, freqs) + phase), axis=1)
    return out


def _refine(x: np.ndarray, start: np.ndarray, **kw: object) -> Refinement:
    return refine(
        lambda w: _tone_basis(TC, w),
        lambda w, b, coef: _tone_derivative(TC, b, coef),
        x,
        start,
        np.full(start.size, BIN),
        xtol=kw.pop("xtol", 1e-10),  # type: ignore[arg-type]
        max_evaluations=kw.pop("max_evaluations", 200),  # type: ignore[arg-type]
    )


def test_ten_components_converge_to_the_truth_in_few_evaluations() -> None:
    x = _record(FREQS)
    start = FREQS + BIN * np.linspace(-0.2, 0.2, FREQS.size)  # a spectrum's accuracy
    end = _refine(x, start)
    assert end.converged and not end.degenerate
    assert np.max(np.abs(end.parameters / FREQS - 1.0)) < 1e-10
    assert end.evaluations <= 30


def test_the_minimum_has_a_zero_gradient_by_finite_differences() -> None:
    # Noise makes the residual non-zero, where Kaufman's Jacobian differs from the
    # exact one: the gradient it uses must still be exact, so the minimum is.
    x = _record(FREQS) + 1e-3 * np.random.default_rng(5).standard_normal((TC.size, 2))
    end = _refine(x, FREQS)
    assert end.converged

    def ss(w: np.ndarray) -> float:
        return float(np.sum(project(_tone_basis(TC, w), x).residual ** 2))

    # Along each frequency, the exact sum of squares' own minimum (from a parabola
    # through three points 1e-4 bin apart): the modes' is where the refinement
    # ended, and no frequency's would lower the sum by more than the tolerance.
    h = 1e-4 * BIN
    base = ss(end.parameters)
    for j in range(FREQS.size):
        e = np.zeros(FREQS.size)
        e[j] = h
        up, down = ss(end.parameters + e), ss(end.parameters - e)
        curvature = up - 2.0 * base + down
        offset = 0.5 * (down - up) / curvature  # in units of h
        if j < MODES.size:
            assert abs(offset * h / BIN) < 1e-8, (j, offset * h / BIN)
        assert 0.5 * curvature * offset**2 <= 1e-12 * base, j


def test_an_exhausted_budget_is_not_converged() -> None:
    x = _record(FREQS)
    start = FREQS + 0.3 * BIN
    end = _refine(x, start, max_evaluations=2)
    assert not end.converged
    assert end.evaluations == 2


def test_a_rank_deficient_start_is_not_converged() -> None:
    # Two equal frequencies: the basis has repeated columns, nothing to fit.
    x = _record(FREQS)
    end = _refine(x, np.array([0.8636, 0.8636]))
    assert not end.converged
    assert end.evaluations == 1


def test_a_decaying_libration_is_given_up_quickly(monkeypatch: pytest.MonkeyPatch) -> None:
    # A ring damper's libration: 0.7 Omega, decaying to a third over the record. A
    # sum of steady tones fits it with a cancelling pair closing on 0.7 (a valley
    # with no minimum); the measurement is NaN, and reached in few evaluations.
    x = np.exp(-T20 / 110.0) * np.cos(0.7 * T20 + 0.4) + 0.01 * np.cos(2.1 * T20)
    counts: list[int] = []

    def counting(*args: object, **kw: object) -> Refinement:
        end = refine(*args, **kw)  # type: ignore[arg-type]
        counts.append(end.evaluations)
        return end

    monkeypatch.setattr(tones_module, "refine", counting)
    got = tones(T20, x, 1)
    assert np.isnan(got.frequencies[0])
    assert sum(counts) <= 100, counts


def test_a_steady_record_is_measured_in_bounded_evaluations(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    x = _record(FREQS).T
    counts: list[int] = []

    def counting(*args: object, **kw: object) -> Refinement:
        end = refine(*args, **kw)  # type: ignore[arg-type]
        counts.append(end.evaluations)
        return end

    monkeypatch.setattr(tones_module, "refine", counting)
    got = tones(T20, x, 2, guess=MODES)
    assert np.max(np.abs(got.frequencies / MODES - 1.0)) < 1e-9
    # n + EXTRA_COMPONENTS refinements, each within a few Gauss–Newton steps.
    assert max(counts) <= 30, counts
    assert sum(counts) <= 150, counts


def test_the_growth_jacobian_against_central_differences() -> None:
    # Growing, decaying and oscillating terms on two channels, away from any fit's
    # minimum (the Golub–Pereyra second term is then not negligible).
    from ggstab.numerics.growth import _exp_basis, _growth_jacobian

    tc = np.linspace(0.0, 12.0, 400)
    lam = np.array([0.3 + 1.1j, -0.2 + 0.0j, 0.05 + 2.3j, 0.4 + 0.0j])
    pairs = lam.imag > 0.0
    width = np.where(pairs, 2, 1)
    first = np.concatenate(([0], np.cumsum(width)[:-1])).astype(np.intp)
    selector = np.zeros((int(width.sum()), lam.size))
    selector[np.arange(selector.shape[0]), np.repeat(np.arange(lam.size), width)] = 1.0
    rng = np.random.default_rng(7)
    x = _exp_basis(tc, lam) @ rng.standard_normal((int(width.sum()), 2))
    x += 0.05 * rng.standard_normal(x.shape)

    def unpack(p: np.ndarray) -> np.ndarray:
        out = p[: lam.size].astype(np.complex128)
        out[pairs] += 1j * p[lam.size :]
        return out

    def residual(p: np.ndarray) -> np.ndarray:
        return project(_exp_basis(tc, unpack(p), pairs), x).residual.ravel()

    p0 = np.concatenate((lam.real, lam.imag[pairs])) * 1.03
    basis = _exp_basis(tc, unpack(p0), pairs)
    got = _growth_jacobian(
        tc, basis, project(basis, x), p0[: lam.size], first, np.flatnonzero(pairs), selector
    )
    h = 1e-6
    want = np.column_stack(
        [(residual(p0 + h * e) - residual(p0 - h * e)) / (2.0 * h) for e in np.eye(p0.size)]
    )
    assert np.max(np.abs(got - want)) < 1e-6 * np.max(np.abs(want))


def test_the_scan_against_refitting_with_each_candidate() -> None:
    # The scan's gain at each frequency is the fall in the residual sum of squares
    # from adding that cosine and sine to the basis: refit directly and compare,
    # on a grid that comes within 1e-3 bins of a fitted frequency (where the
    # candidate lies nearly in the basis's range) and on one that misses them.
    from ggstab.numerics.tones import _candidates, _orthonormal, _scan

    x = _record(FREQS)
    basis = _tone_basis(TC, FREQS[:4])
    r = project(basis, x).residual
    u = _orthonormal(basis)
    for grid in (
        FREQS[1] + BIN * (1e-3 + np.linspace(-1.0, 1.0, 41)),
        np.linspace(0.75 * BIN, 3.0 * BIN, 64),
    ):
        got = _scan(_candidates(TC, grid), u, r)
        want = np.array(
            [
                np.sum(r**2)
                - np.sum(
                    project(
                        np.column_stack((basis, _tone_basis(TC, np.array([w]))[:, 1:])), x
                    ).residual
                    ** 2
                )
                for w in grid
            ]
        )
        assert np.allclose(got, want, rtol=1e-7, atol=1e-9 * np.sum(r**2))


def test_the_growth_basis_against_its_definition() -> None:
    # Column by column: e^(sigma (t - ref)) for a real term, then e^(...) cos and
    # sin (omega t) for a pair, ref the end where the envelope peaks; a fixed
    # ``pairs`` layout keeps two columns for a pair whose omega is zero.
    from ggstab.numerics.growth import _exp_basis

    tc = np.linspace(0.0, 12.0, 300)
    lam = np.array([0.3 + 1.1j, -0.2 + 0.0j, 0.05 + 0.0j, -0.4 + 2.3j])
    pairs = np.array([True, False, True, True])
    cols = []
    for lm, pair in zip(lam, pairs, strict=True):
        env = np.exp(lm.real * (tc - (tc[-1] if lm.real > 0.0 else 0.0)))
        cols += [env * np.cos(lm.imag * tc), env * np.sin(lm.imag * tc)] if pair else [env]
    assert np.array_equal(_exp_basis(tc, lam, pairs), np.column_stack(cols))
    default = _exp_basis(tc, lam)
    assert default.shape == (tc.size, 6)
    assert np.array_equal(default[:, [0, 1, 2, 3]], np.column_stack(cols)[:, [0, 1, 2, 3]])
    assert _exp_basis(tc, lam[:0]).shape == (tc.size, 0)
