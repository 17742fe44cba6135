"""Measured frequencies and growth rates on synthetic signals with known answers.

Time is in orbit-rate units (tau = Omega t): the usual record is 20 orbits of 100
samples, tau from 0 to 40 pi, so one frequency bin is 2 pi / (40 pi) = 0.05.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ggstab.numerics.growth import growth_rate
from ggstab.numerics.tones import MIN_CYCLES, tones

T20 = np.linspace(0.0, 40.0 * np.pi, 2000)  # 20 orbits, ~100 samples per orbit
DT = T20[1] - T20[0]
SPAN = T20[-1] - T20[0]


def rel(measured: np.ndarray | float, true: np.ndarray | float) -> float:
    return float(np.max(np.abs(np.asarray(measured) / np.asarray(true) - 1.0)))


def two_channel(
    t: np.ndarray, f: tuple[float, float], amp: np.ndarray, phase: np.ndarray
) -> np.ndarray:
    """Roll and yaw: each channel its own amplitude and phase of both frequencies."""
    return np.array(
        [sum(amp[c, j] * np.cos(f[j] * t + phase[c, j]) for j in range(2)) for c in range(2)]
    )


# ------------------------------------------------------------------ one tone


@pytest.mark.parametrize("cycles", [2.0, 3.7, 10.0, 25.3, 40.0])
@pytest.mark.parametrize("phase", [0.0, 1.1, 2.9])
def test_single_tone_noiseless_is_exact(cycles: float, phase: float) -> None:
    w = 2.0 * np.pi * cycles / SPAN
    x = 0.2 * np.cos(w * T20 + phase) + 0.03  # a libration about a small offset
    got = tones(T20, x, 1)
    assert rel(got.frequencies, w) < 1e-8
    assert rel(got.amplitudes, 0.2) < 1e-8
    assert got.residual < 1e-8


def test_pitch_range_low_and_high() -> None:
    # sqrt(3 k_P) from ~0.05 (one cycle in 20 orbits) to ~1.8.
    for w in (0.05, 0.1, 0.6, 1.8):
        got = tones(T20, 0.1 * np.sin(w * T20 + 0.4), 1)
        assert rel(got.frequencies, w) < 1e-8, w


def test_single_tone_in_white_noise_reaches_the_cramer_rao_bound() -> None:
    # Real tone A cos(w t + phi) in white noise of variance s^2, K samples dt apart:
    # var(w) >= 24 s^2 / (A^2 dt^2 K (K^2 - 1))  (Rife and Boorstyn 1974).
    rng = np.random.default_rng(20240601)
    w, a, s, k = 0.7, 1.0, 0.1, T20.size
    crb = math.sqrt(24.0 * s**2 / (a**2 * DT**2 * k * (k**2 - 1)))
    err = np.array(
        [
            tones(
                T20, a * np.cos(w * T20 + rng.uniform(0, 2 * np.pi)) + s * rng.normal(size=k), 1
            ).frequencies[0]
            - w
            for _ in range(60)
        ]
    )
    rms = math.sqrt(np.mean(err**2))
    # 60 trials: the sample rms is within ~10% (1 sigma) of the true rms, and the
    # maximum-likelihood estimate is efficient at this signal-to-noise ratio.
    assert 0.75 < rms / crb < 1.3, rms / crb
    assert abs(np.mean(err)) < 3.0 * rms / math.sqrt(err.size)  # unbiased


def test_too_short_record_gives_nan_not_a_guess() -> None:
    t = np.linspace(0.0, 10.0, 500)
    w = 2.0 * np.pi * 0.5 / 10.0  # half a cycle: cannot be told from drift
    got = tones(t, np.cos(w * t + 0.3), 1)
    assert np.isnan(got.frequencies[0])
    assert np.isnan(got.amplitudes[0, 0])
    # Just above MIN_CYCLES, clean data still give the frequency.
    w = 2.0 * np.pi * (MIN_CYCLES + 0.1) / 10.0
    assert rel(tones(t, np.cos(w * t + 0.3), 1).frequencies, w) < 1e-8


def test_constant_signal_has_no_tones() -> None:
    got = tones(T20, np.full((2, T20.size), 0.25), 2)
    assert np.all(np.isnan(got.frequencies)) and np.all(np.isnan(got.amplitudes))
    assert math.isnan(got.residual)


# ---------------------------------------------------------------- roll–yaw


def test_two_tones_on_two_channels() -> None:
    f = (0.62, 1.91)
    amp = np.array([[0.1, 0.02], [0.03, 0.08]])
    phase = np.array([[0.3, 2.0], [1.0, -0.7]])
    got = tones(T20, two_channel(T20, f, amp, phase), 2)
    assert rel(got.frequencies, f) < 1e-8
    np.testing.assert_allclose(got.amplitudes, amp, rtol=1e-8)
    assert got.amplitudes.shape == (2, 2)


@pytest.mark.parametrize("f1", [0.5, 1.0, 2.0])
def test_close_frequencies_ratio_1_1_over_20_orbits(f1: float) -> None:
    # f2 - f1 = 0.1 f1: one to four bins, inside the Hann main lobe.
    f = (f1, 1.1 * f1)
    amp = np.array([[1.0, 0.6], [0.4, 0.9]])
    phase = np.array([[0.0, 1.3], [2.2, 0.4]])
    got = tones(T20, two_channel(T20, f, amp, phase), 2)
    assert rel(got.frequencies, f) < 1e-8
    np.testing.assert_allclose(got.amplitudes, amp, rtol=1e-7)


def test_weak_component_is_measured() -> None:
    # The second mode barely excited: 1e-4 of the first in roll, 1e-5 in yaw.
    f = (0.9, 1.35)
    amp = np.array([[0.1, 1e-5], [0.05, 5e-7]])
    phase = np.array([[0.3, 1.0], [2.0, 0.1]])
    got = tones(T20, two_channel(T20, f, amp, phase), 2)
    assert rel(got.frequencies, f) < 1e-8
    np.testing.assert_allclose(got.amplitudes, amp, rtol=1e-6)


def test_component_absent_in_one_channel() -> None:
    f = (0.45, 1.6)
    amp = np.array([[0.1, 0.0], [0.02, 0.07]])  # roll carries only the first
    phase = np.array([[0.3, 0.0], [1.0, 2.0]])
    got = tones(T20, two_channel(T20, f, amp, phase), 2)
    assert rel(got.frequencies, f) < 1e-8
    assert got.amplitudes[0, 1] < 1e-12
    assert rel(got.amplitudes[1], amp[1]) < 1e-8


def test_negligible_component_is_nan() -> None:
    # Asking for three tones in a two-tone signal: the third is rounding error.
    x = np.cos(0.7 * T20) + 0.5 * np.cos(1.3 * T20 + 1.0)
    got = tones(T20, x, 3)
    assert rel(got.frequencies[:2], (0.7, 1.3)) < 1e-8
    assert np.isnan(got.frequencies[2]) and np.isnan(got.amplitudes[0, 2])


def test_noise_peak_is_not_a_component() -> None:
    rng = np.random.default_rng(7)
    x = np.cos(0.7 * T20) + 0.5 * np.cos(1.3 * T20 + 1.0) + 0.01 * rng.normal(size=T20.size)
    got = tones(T20, x, 3)
    assert rel(got.frequencies[:2], (0.7, 1.3)) < 1e-4
    assert np.isnan(got.frequencies[2])


def nonlinear_like(f1: float, f2: float, h: float) -> np.ndarray:
    """Two modes on two channels with harmonics and combination tones of relative size h."""
    x = two_channel(
        T20, (f1, f2), np.array([[0.1, 0.05], [0.07, 0.12]]), np.array([[0.3, 0.0], [2.0, 1.6]])
    )
    x += np.array([[0.004], [-0.002]])  # a small offset
    extra = [
        (3 * f1, 1.0),
        (3 * f2, 0.5),
        (f1 + f2, 1.0),
        (f2 - f1, 0.8),
        (2 * f1 + f2, 0.2),
        (2 * f2 - f1, 0.3),
    ]
    for i, (f, a) in enumerate(extra):
        x[0] += 0.1 * h * a * np.cos(f * T20 + i)
        x[1] += 0.1 * h * a * np.sin(f * T20 + 2 * i)
    return x


def test_harmonics_and_offset_do_not_bias_the_modes() -> None:
    f1, f2 = 0.83, 1.47
    x = nonlinear_like(f1, f2, 1e-2)
    got = tones(T20, x, 2)
    assert rel(got.frequencies, (f1, f2)) < 1e-8
    # The harmonics stay in the residual: what the two tones do not explain.
    assert 1e-3 < got.residual < 3e-2
    clean = tones(T20, nonlinear_like(f1, f2, 0.0), 2)
    assert clean.residual < 1e-10


def test_guess_picks_a_weak_mode_over_stronger_harmonics() -> None:
    # Mode 2 at 1e-4 is weaker than the 3 f1 harmonic at 1e-3: the two strongest
    # components are f1 and 3 f1, but a guess near f2 finds f2 itself, to 1e-8, though
    # the guess is 3% off.
    f1, f2 = 0.6, 1.45
    x = np.cos(f1 * T20) + 1e-4 * np.cos(f2 * T20 + 0.5) + 1e-3 * np.cos(3 * f1 * T20)
    assert rel(tones(T20, x, 2).frequencies, (f1, 3 * f1)) < 1e-8
    got = tones(T20, x, 2, guess=np.array([0.62, 1.40]))
    assert rel(got.frequencies, (f1, f2)) < 1e-8


def test_guess_seeds_a_close_partner_the_spectrum_cannot_separate() -> None:
    # A partner 0.6 bins from a mode 1000 times stronger, and nine stronger tones
    # elsewhere that take every extracted component: without a guess the second
    # strongest is one of those; a guess near the partner seeds it and the fit finds
    # it exactly.
    f1, f2 = 0.6, 0.63
    x = np.cos(f1 * T20) + 1e-3 * np.cos(f2 * T20 + 0.4)
    for i, h in enumerate((1.9, 2.2, 2.5, 2.8, 3.1, 3.4, 3.7, 4.0, 4.3)):
        x += 1e-2 * np.cos(h * T20 + i)
    assert tones(T20, x, 2).frequencies[1] > 1.8
    for guess in ((0.6, 0.64), (0.58, 0.66)):
        got = tones(T20, x, 2, guess=np.array(guess))
        assert rel(got.frequencies, (f1, f2)) < 1e-8, guess


@pytest.mark.parametrize(
    "guess", [(0.5, 1.0), (1.0, 1.6), (0.3, 2.2), (0.69, 0.71), (1.3, 1.31), (0.1, 0.2)]
)
def test_wrong_guess_still_converges_to_the_data(guess: tuple[float, float]) -> None:
    amp = np.array([[1.0, 0.5], [0.3, 0.8]])
    phase = np.array([[0.0, 1.0], [2.0, 0.0]])
    x = two_channel(T20, (0.7, 1.3), amp, phase)
    got = tones(T20, x, 2, guess=np.array(guess))
    assert rel(got.frequencies, (0.7, 1.3)) < 1e-8


def test_guess_near_the_truth_changes_nothing() -> None:
    f = (0.5, 0.55)
    amp = np.array([[1.0, 0.5], [0.3, 0.8]])
    phase = np.array([[0.0, 1.0], [2.0, 0.0]])
    x = two_channel(T20, f, amp, phase)
    got = tones(T20, x, 2, guess=np.array(f) * 1.003)
    assert rel(got.frequencies, f) < 1e-8


@settings(max_examples=40, deadline=None)  # each example is a full nonlinear fit
@given(
    f1=st.floats(0.1, 2.0),
    ratio=st.floats(1.1, 3.0),
    amp=st.lists(st.floats(0.01, 1.0), min_size=4, max_size=4),
    phase=st.lists(st.floats(0.0, 2.0 * np.pi), min_size=4, max_size=4),
    offset=st.floats(-0.1, 0.1),
)
def test_two_tones_property(
    f1: float, ratio: float, amp: list[float], phase: list[float], offset: float
) -> None:
    f2 = min(f1 * ratio, 2.3)
    if f2 / f1 < 1.1:
        f2 = 1.1 * f1
    x = two_channel(T20, (f1, f2), np.reshape(amp, (2, 2)), np.reshape(phase, (2, 2))) + offset
    got = tones(T20, x, 2)
    assert rel(got.frequencies, (f1, f2)) < 1e-8
    np.testing.assert_allclose(got.amplitudes, np.reshape(amp, (2, 2)), rtol=1e-6)


@settings(max_examples=40, deadline=None)
@given(cycles=st.floats(2.0, 40.0), phase=st.floats(0.0, 2.0 * np.pi), a=st.floats(1e-6, 1.0))
def test_one_tone_property(cycles: float, phase: float, a: float) -> None:
    w = 2.0 * np.pi * cycles / SPAN
    got = tones(T20, a * np.cos(w * T20 + phase), 1)
    assert rel(got.frequencies, w) < 1e-8
    assert rel(got.amplitudes, a) < 1e-8


# ------------------------------------------------------------------- inputs


def test_mismatched_lengths_raise() -> None:
    with pytest.raises(ValueError, match="lengths differ"):
        tones(T20, np.zeros(T20.size - 1), 1)
    with pytest.raises(ValueError, match="lengths differ"):
        growth_rate(T20, np.zeros((2, T20.size + 1)))


@pytest.mark.parametrize(
    ("t", "x", "match"),
    [
        (T20[None, :], np.cos(T20), "one-dimensional"),
        (T20, np.zeros((1, 2, T20.size)), "shape"),
        (T20, np.zeros((0, T20.size)), "shape"),
        (T20[::-1], np.cos(T20), "uniformly"),
        (np.concatenate((T20[:10], T20[11:])), np.cos(T20[1:]), "uniformly"),
        (T20, np.where(T20 > 3, np.nan, 0.0), "finite"),
        (T20, np.cos(T20) + 0j, "real"),
        (T20[:3], np.cos(T20[:3]), "at least"),
    ],
)
def test_bad_samples_raise(t: np.ndarray, x: np.ndarray, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        tones(t, x, 1)
    with pytest.raises(ValueError, match=match):
        growth_rate(t, x)


@pytest.mark.parametrize("n", [0, -1, True, 1.5])
def test_bad_n_raises(n: object) -> None:
    with pytest.raises(ValueError, match="positive integer"):
        tones(T20, np.cos(T20), n)  # type: ignore[arg-type]


@pytest.mark.parametrize("guess", [[0.7], [0.7, -1.0], [0.7, np.nan], [0.7, 99.0]])
def test_bad_guess_raises(guess: list[float]) -> None:
    # 99 is above the Nyquist frequency, pi / dt = 50.
    with pytest.raises(ValueError, match="guess"):
        tones(T20, np.cos(T20), 2, guess=np.array(guess))


# ------------------------------------------------------------------- growth


def window(sigma: float, efoldings: float) -> np.ndarray:
    return np.arange(round(efoldings / sigma / DT) + 1) * DT


@pytest.mark.parametrize("sigma", [0.05, 0.2, 0.8, 2.0])
@pytest.mark.parametrize("efoldings", [3.0, 5.0])
def test_divergent_motion(sigma: float, efoldings: float) -> None:
    # Real roots +-sigma: a e^{sigma t} + b e^{-sigma t}, the partner comparable.
    t = window(sigma, efoldings)
    x = 1e-4 * np.array(
        [
            0.7 * np.exp(sigma * t) + 0.9 * np.exp(-sigma * t),
            -0.3 * np.exp(sigma * t) + 1.2 * np.exp(-sigma * t),
        ]
    )
    assert rel(growth_rate(t, x), sigma) < 1e-6


@pytest.mark.parametrize("sigma", [0.05, 0.2, 0.8])
@pytest.mark.parametrize("omega", [0.4, 1.3])
def test_oscillatory_growth_with_decaying_partners(sigma: float, omega: float) -> None:
    t = window(sigma, 4.0)
    if omega * t[-1] < 2.0 * np.pi:  # at least one cycle of the oscillation
        t = np.arange(round(2.0 * np.pi / omega / DT) + 1) * DT
    grow, decay = np.exp(sigma * t), np.exp(-sigma * t)
    c, s = np.cos(omega * t), np.sin(omega * t)
    x = 1e-4 * np.array(
        [
            grow * (c + 0.3 * s) + decay * (0.5 * c - 0.2 * s),
            grow * (0.2 * c - 0.7 * s) + decay * (-0.3 * c + 0.6 * s),
        ]
    )
    assert rel(growth_rate(t, x), sigma) < 1e-6
    assert rel(growth_rate(t, x[1]), sigma) < 1e-6  # one channel is enough


def test_divergence_beside_a_stable_libration() -> None:
    # Roll–yaw with b0 < 0: one real pair +-sigma and one oscillation +-i omega.
    sigma = 0.3
    t = window(sigma, 4.0)
    x = 1e-4 * (0.1 * np.exp(sigma * t) + 0.3 * np.exp(-sigma * t) + np.cos(1.1 * t + 0.3))
    assert rel(growth_rate(t, x), sigma) < 1e-6


def test_nonlinear_products_are_not_modes() -> None:
    # x + x^2 / 2 + x^3 / 6 of a mode reaching 0.05 rad: the 2 sigma and 3 sigma terms
    # grow faster than the mode but are products, not modes.
    for sigma, omega in ((0.2, 0.0), (0.2, 0.8), (0.5, 0.8)):
        t = window(sigma, 5.0)
        lin = 0.05 * np.exp(sigma * (t - t[-1])) * np.cos(omega * t)
        lin += 0.015 * np.exp(-sigma * (t + t[-1])) * np.sin(omega * t + 0.4)
        x = np.array([lin - 0.5 * lin**2 - lin**3 / 6.0, 0.3 * lin + 0.2 * lin**2])
        assert rel(growth_rate(t, x), sigma) < 1e-3, (sigma, omega)


@settings(max_examples=40, deadline=None)
@given(
    sigma=st.floats(0.03, 2.5),
    efoldings=st.floats(3.0, 6.0),
    omega=st.one_of(st.just(0.0), st.floats(0.2, 2.3)),
    coef=st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4),
)
def test_growth_property(sigma: float, efoldings: float, omega: float, coef: list[float]) -> None:
    t = window(sigma, efoldings)
    if omega * t[-1] < 2.0 * np.pi:
        t = np.arange(round(2.0 * np.pi / omega / DT) + 1) * DT if omega else t
    a, b, c, d = coef
    if abs(a) + abs(b) < 0.05:
        a = 0.5  # the growing term must be there
    grow, decay = np.exp(sigma * t), np.exp(-sigma * t)
    if omega:
        cos, sin = np.cos(omega * t), np.sin(omega * t)
        x = grow * (a * cos + b * sin) + decay * (c * cos + d * sin)
    else:
        x = (abs(a) + abs(b)) * grow + c * decay
    assert rel(growth_rate(t, 1e-4 * x), sigma) < 1e-6


def test_growth_in_noise() -> None:
    rng = np.random.default_rng(3)
    sigma = 0.1
    t = window(sigma, 5.0)
    clean = np.exp(sigma * (t - t[-1])) + 0.5 * np.exp(-sigma * t)
    err = [rel(growth_rate(t, clean + 1e-3 * rng.normal(size=t.size)), sigma) for _ in range(5)]
    assert max(err) < 3e-3


def test_bounded_and_decaying_signals() -> None:
    x = np.array([0.1 * np.cos(0.7 * T20) + 0.03 * np.sin(1.9 * T20) + 0.01, 0.05 * np.sin(T20)])
    assert abs(growth_rate(T20, x)) < 1e-8
    assert abs(growth_rate(T20[:300], x[:, :300])) < 1e-8  # a short window too
    assert abs(growth_rate(T20, nonlinear_like(0.83, 1.47, 1e-2))) < 1e-8
    assert rel(growth_rate(T20, np.exp(-0.1 * T20) * np.cos(T20)), -0.1) < 1e-8
    noisy = np.cos(0.7 * T20) + 1e-2 * np.random.default_rng(1).normal(size=T20.size)
    assert abs(growth_rate(T20, noisy)) < 1e-3
    assert abs(growth_rate(T20, np.full(T20.size, 0.2))) < 1e-10
    assert math.isnan(growth_rate(T20, np.zeros(T20.size)))
