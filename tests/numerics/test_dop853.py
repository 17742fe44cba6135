"""The batch DOP853 integrator against exact solutions, scipy, and itself in other batches."""

from __future__ import annotations

import functools
import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from odes import (
    BLOWUP,
    NAN_AFTER,
    OSC,
    VDP,
    Chain,
    Kepler,
    Mixed,
    Oscillators,
    Power,
    kepler_numpy,
    oscillator_exact,
)
from scipy.integrate import solve_ivp
from scipy.integrate._ivp import dop853_coefficients as dop853

from ggstab.core.types import FloatArray
from ggstab.numerics import dop853 as integrate_module
from ggstab.numerics.dop853 import Solution, Status, evaluate, integrate

# A batch of very different cases: stiff-ish and mild van der Pol, fast and slow
# oscillators. Integrated to t = 12 they take from ~30 to ~1000 steps.
MIX_KIND = np.array([VDP, OSC, VDP, OSC, VDP, OSC, VDP])
MIX_P = np.array([0.1, 0.7, 1.0, 3.0, 8.0, 0.05, 2.5])
MIX_Y0 = np.array([[2.0, 1.0, 0.5, -1.0, 1.5, 0.3, -2.0], [0.0, 0.5, 0.0, 2.0, -1.0, 0.0, 0.5]])
MIX_T = np.linspace(0.0, 12.0, 61)
MIX_TOL = {"rtol": 1e-9, "atol": 1e-11}


def run_mixed(index: np.ndarray, t_eval: FloatArray = MIX_T, **kw: float) -> Solution:
    index = np.asarray(index)
    tol = {**MIX_TOL, **kw}
    t = t_eval if t_eval.ndim == 1 else t_eval[:, index]
    return integrate(Mixed(MIX_KIND[index], MIX_P[index]), MIX_Y0[:, index], t, **tol)


def assert_same_cases(a: Solution, ia: np.ndarray, b: Solution, ib: np.ndarray) -> None:
    """Cases ``a[ia]`` and ``b[ib]`` are bit-identical (NaN where NaN)."""
    assert np.array_equal(a.y[:, :, ia], b.y[:, :, ib], equal_nan=True)
    for field in ("success", "status", "n_steps", "n_rejected"):
        assert np.array_equal(getattr(a, field)[ia], getattr(b, field)[ib]), field
    assert np.array_equal(a.t_final[ia], b.t_final[ib])


@pytest.fixture(scope="module")
def mixed() -> Solution:
    return run_mixed(np.arange(MIX_KIND.size))


# --- The tableau -----------------------------------------------------------------------


def test_tableau_satisfies_basic_order_conditions() -> None:
    """scipy's copy of Hairer's DOP853 coefficients is what this module assumes."""
    a, b, c = dop853.A, dop853.B, dop853.C
    assert dop853.N_STAGES == 12 and dop853.N_STAGES_EXTENDED == 16
    assert a.shape == (16, 16) and b.shape == (12,) and c.shape == (16,)
    assert dop853.E3.shape == dop853.E5.shape == (13,) and dop853.D.shape == (4, 16)
    assert np.allclose(a.sum(axis=1), c, rtol=0.0, atol=1e-14)  # row sums are the nodes
    assert np.all(np.triu(a) == 0.0)  # explicit
    # Quadrature conditions up to order 8: sum b_i c_i^(q-1) = 1/q.
    for q in range(1, 9):
        assert np.isclose(b @ c[:12] ** (q - 1), 1.0 / q, rtol=0.0, atol=1e-14), q
    # First same as last: stage 12 is f(t + h, y_new).
    assert c[11] == c[12] == 1.0 and np.array_equal(a[12, :12], b)
    # Both error estimators are differences of consistent weights: they sum to zero and
    # vanish on y' = 1 (also on y' = t, y' = t^2 for the 5th-order one).
    for q in range(1, 4):
        assert np.isclose(dop853.E5[:12] @ c[:12] ** (q - 1), 0.0, atol=1e-14)
    assert np.isclose(dop853.E3.sum(), 0.0, atol=1e-14)
    assert np.all(dop853.E3[12:] == 0.0) and np.all(dop853.E5[12:] == 0.0)


# --- Accuracy --------------------------------------------------------------------------


@pytest.mark.parametrize("rtol", [1e-5, 1e-7, 1e-9, 1e-11])
def test_oscillators_meet_the_tolerance(rtol: float) -> None:
    omega = np.linspace(0.5, 3.0, 6)  # 0.8 to 4.8 periods on [0, 10]
    t = np.linspace(0.0, 10.0, 201)
    sol = integrate(
        Oscillators(omega), np.stack([np.ones(6), np.zeros(6)]), t, rtol=rtol, atol=rtol
    )
    assert sol.success.all() and np.all(sol.status == Status.SUCCESS)
    amplitude = np.stack([np.ones(6), omega])  # of x and x'
    err = np.abs(sol.y - oscillator_exact(omega, t)) / amplitude
    # Global error over a few periods: a few times the local tolerance (3.4 to 4.6
    # times here), per case.
    assert np.all(err.max(axis=(0, 1)) < 8.0 * rtol)


def test_error_scales_with_rtol() -> None:
    omega = np.array([0.5, 1.3, 2.9])
    t = np.linspace(0.0, 10.0, 101)
    y0 = np.stack([np.ones(3), np.zeros(3)])
    errors = []
    for rtol in (1e-6, 1e-8, 1e-10):
        sol = integrate(Oscillators(omega), y0, t, rtol=rtol, atol=rtol)
        errors.append(np.abs(sol.y - oscillator_exact(omega, t)).max(axis=(0, 1)))
    for coarse, fine in itertools.pairwise(errors):
        ratio = coarse / fine  # 100 ideally: an 8th-order method at a 100x smaller rtol
        assert np.all((ratio > 20.0) & (ratio < 500.0)), ratio


def kepler_start(e: FloatArray, omega: FloatArray) -> FloatArray:
    """(4, B) periapsis states of orbits with a = 1, eccentricity e, periapsis angle omega."""
    rp = 1.0 - e
    vp = np.sqrt((1.0 + e) / (1.0 - e))
    return np.stack(
        [rp * np.cos(omega), rp * np.sin(omega), -vp * np.sin(omega), vp * np.cos(omega)]
    )


def test_kepler_orbits_conserve_energy_and_match_scipy() -> None:
    e = np.array([0.45, 0.5, 0.55])
    y0 = kepler_start(e, np.array([0.0, 1.0, 2.5]))
    t = np.linspace(0.0, 3 * 2 * np.pi, 301)  # three orbits
    rtol = 1e-10
    sol = integrate(Kepler(3), y0, t, rtol=rtol, atol=1e-12)
    assert sol.success.all()
    x, yy, vx, vy = sol.y.transpose(1, 0, 2)
    energy = 0.5 * (vx * vx + vy * vy) - 1.0 / np.hypot(x, yy)
    momentum = x * vy - yy * vx
    assert np.abs(energy / -0.5 - 1.0).max() < 100 * rtol
    assert np.abs(momentum / np.sqrt(1.0 - e * e) - 1.0).max() < 100 * rtol
    for b in range(3):
        ref = solve_ivp(
            kepler_numpy,
            (t[0], t[-1]),
            y0[:, b],
            method="DOP853",
            t_eval=t,
            rtol=1e-13,
            atol=1e-15,
        )
        assert np.abs(sol.y[:, :2, b] - ref.y[:2].T).max() < 500 * rtol


def test_dense_output_is_exact_for_a_degree_7_solution() -> None:
    """y = t^7: DOP853's steps and its 7th-order continuous extension are exact."""

    t = np.linspace(0.0, 2.0, 1001)
    sol = integrate(Power(), np.zeros((1, 1)), t, rtol=1e-6, atol=1e-6)
    assert sol.n_steps[0] < 20  # 1000 samples do not make 1000 steps
    assert np.allclose(sol.y[:, 0, 0], t**7, rtol=1e-13, atol=1e-15)


def test_samples_do_not_change_the_steps() -> None:
    omega = np.array([0.5, 1.7, 3.0])
    y0 = np.stack([np.ones(3), np.zeros(3)])
    ends = integrate(Oscillators(omega), y0, np.array([0.0, 10.0]), rtol=1e-8, atol=1e-8)
    dense = integrate(Oscillators(omega), y0, np.linspace(0.0, 10.0, 1001), rtol=1e-8, atol=1e-8)
    assert np.array_equal(ends.n_steps, dense.n_steps)
    assert np.array_equal(ends.y[-1], dense.y[-1])  # the end sample is the last step's y
    assert ends.n_steps.max() < 60
    amplitude = np.stack([np.ones(3), omega])
    exact = oscillator_exact(omega, np.linspace(0.0, 10.0, 1001))
    assert np.all(np.abs(dense.y - exact) < 1e-7 * amplitude)


def test_the_kernel_over_a_batch_is_the_equations() -> None:
    """``evaluate`` applies the compiled kernel case by case, each with its own row."""
    omega = np.array([0.5, 2.0, 3.0])
    y = np.array([[1.0, -2.0, 0.5], [0.25, 1.0, -3.0]])
    assert np.array_equal(
        evaluate(Oscillators(omega), np.zeros(3), y), np.stack([y[1], -(omega * omega) * y[0]])
    )
    z = kepler_start(np.array([0.1, 0.6]), np.array([0.3, 2.0]))
    got = evaluate(Kepler(2), np.zeros(2), z)
    assert np.allclose(got, np.stack([kepler_numpy(0.0, z[:, b]) for b in range(2)], axis=1))


# --- Bit-identity whatever the batch ---------------------------------------------------


def test_each_case_is_what_it_is_alone(mixed: Solution) -> None:
    assert mixed.success.all()
    assert mixed.n_steps.max() > 10 * mixed.n_steps.min()  # cases finish far apart
    for b in range(MIX_KIND.size):
        assert_same_cases(mixed, np.array([b]), run_mixed(np.array([b])), np.array([0]))


def test_ten_components_alone_and_in_a_batch() -> None:
    rng = np.random.default_rng(11)
    k = rng.uniform(0.5, 4.0, 9)
    y0 = rng.uniform(-1.0, 1.0, (10, 9)) * 10.0 ** rng.integers(-3, 3, (10, 9))
    t = np.linspace(0.0, 6.0, 31)
    batch = integrate(Chain(k), y0, t, rtol=1e-9, atol=1e-9)
    assert batch.success.all()
    for b in range(9):
        alone = integrate(Chain(k[b : b + 1]), y0[:, b : b + 1], t, rtol=1e-9, atol=1e-9)
        assert_same_cases(batch, np.array([b]), alone, np.array([0]))


def test_reversed_and_shuffled_batches_give_the_same_rows(mixed: Solution) -> None:
    everything = np.arange(MIX_KIND.size)
    for order in (everything[::-1], np.random.default_rng(5).permutation(everything)):
        assert_same_cases(mixed, order, run_mixed(order), everything)


def test_per_case_t_eval_equal_to_the_shared_one(mixed: Solution) -> None:
    per_case = np.repeat(MIX_T[:, None], MIX_KIND.size, axis=1)
    everything = np.arange(MIX_KIND.size)
    assert_same_cases(mixed, everything, run_mixed(everything, per_case), everything)


SHORT_T = np.linspace(0.0, 4.0, 21)


@functools.cache
def short_reference() -> Solution:
    return run_mixed(np.arange(MIX_KIND.size), SHORT_T)


@settings(max_examples=12)
@given(
    order=st.permutations(range(MIX_KIND.size)),
    cuts=st.sets(st.integers(1, MIX_KIND.size - 1), max_size=MIX_KIND.size - 1),
)
def test_any_chunking_gives_the_same_rows(order: list[int], cuts: set[int]) -> None:
    bounds = [0, *sorted(cuts), MIX_KIND.size]
    for lo, hi in itertools.pairwise(bounds):
        chunk = np.array(order[lo:hi])
        result = run_mixed(chunk, SHORT_T)
        assert_same_cases(short_reference(), chunk, result, np.arange(chunk.size))


@pytest.mark.parametrize(("threads", "round_steps"), [(1, 4096), (2, 4096), (3, 7), (1, 1)])
def test_threads_and_pauses_do_not_change_results(
    threads: int, round_steps: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Cases shared among threads, and paused between rounds, compute the same bits."""
    kinds = np.tile(MIX_KIND, 12)
    p = np.tile(MIX_P, 12) * np.repeat(np.linspace(1.0, 1.3, 12), MIX_KIND.size)
    y0 = np.tile(MIX_Y0, 12)
    t = np.linspace(0.0, 12.0, 5)
    reference = integrate(Mixed(kinds, p), y0, t, threads=1, **MIX_TOL)
    monkeypatch.setattr(integrate_module, "ROUND_STEPS", round_steps)
    changed = integrate(Mixed(kinds, p), y0, t, threads=threads, **MIX_TOL)
    everything = np.arange(kinds.size)
    assert_same_cases(reference, everything, changed, everything)


# --- Failures --------------------------------------------------------------------------


def test_failing_cases_fail_alone() -> None:
    kind = np.array([OSC, BLOWUP, VDP, NAN_AFTER, NAN_AFTER, OSC])
    p = np.array([1.5, 0.0, 2.0, 3.0, -1.0, 0.4])
    y0 = np.array([[1.0, 1.0, 0.5, 1.0, 1.0, -0.5], [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]])
    t = np.linspace(0.0, 5.0, 51)
    sol = integrate(Mixed(kind, p), y0, t, **MIX_TOL)
    good = np.array([0, 2, 5])
    assert np.array_equal(sol.success, np.isin(np.arange(6), good))
    alone = integrate(Mixed(kind[good], p[good]), y0[:, good], t, **MIX_TOL)
    assert_same_cases(sol, good, alone, np.arange(3))
    assert np.array_equal(sol.y[0], y0)

    # x' = x^2 from 1 blows up at t = 1: accurate before, NaN after it stopped.
    blow = sol.y[:, 0, 1]
    assert abs(sol.t_final[1] - 1.0) < 1e-6
    assert sol.status[1] in (Status.STEP_UNDERFLOW, Status.NONFINITE)
    assert np.allclose(blow[t < 0.95], 1.0 / (1.0 - t[t < 0.95]), rtol=1e-6)
    assert np.all(np.isnan(blow[t > sol.t_final[1]]))
    # NaN for t > 3: it gets as close to 3 as steps allow, then fails as non-finite.
    assert sol.status[3] == Status.NONFINITE and "non-finite" in sol.message(3)
    assert 3.0 - 1e-6 < sol.t_final[3] <= 3.0
    assert np.all(np.isfinite(sol.y[t <= sol.t_final[3], :, 3]))
    assert np.all(np.isnan(sol.y[t > sol.t_final[3], :, 3]))
    # NaN from the start: no step at all.
    assert sol.status[4] == Status.NONFINITE and sol.n_steps[4] == 0
    assert sol.t_final[4] == 0.0 and np.all(np.isnan(sol.y[1:, :, 4]))


def test_a_non_finite_initial_state_fails_that_case_only() -> None:
    y0 = np.array([[1.0, np.inf, 1.0], [0.0, 0.0, np.nan]])
    t = np.linspace(0.0, 1.0, 3)
    sol = integrate(Oscillators(np.ones(3)), y0, t, rtol=1e-8, atol=1e-8)
    assert np.array_equal(sol.success, [True, False, False])
    assert np.array_equal(sol.y[0], y0, equal_nan=True)
    assert np.all(np.isnan(sol.y[1:, :, 1:]))


def test_max_steps_stops_a_case_and_not_the_short_ones() -> None:
    omega = np.array([1.0, 1.0])
    t = np.array([[0.0, 0.0], [1e-3, 50.0], [2e-3, 100.0]])  # per case
    sol = integrate(
        Oscillators(omega),
        np.array([[1.0, 1.0], [0.0, 0.0]]),
        t,
        rtol=1e-8,
        atol=1e-8,
        max_steps=10,
    )
    assert sol.success[0] and sol.status[1] == Status.MAX_STEPS
    assert sol.n_steps[1] + sol.n_rejected[1] == 10
    assert np.all(np.isnan(sol.y[1:, :, 1]))
    assert sol.t_final[1] < 50.0


# --- Odd shapes and spans --------------------------------------------------------------


def test_two_sample_times() -> None:
    omega = np.array([0.3, 2.0])
    t = np.array([0.5, 4.0])
    sol = integrate(
        Oscillators(omega), np.stack([np.ones(2), np.zeros(2)]), t, rtol=1e-10, atol=1e-10
    )
    assert sol.y.shape == (2, 2, 2) and sol.success.all()
    assert np.array_equal(sol.t_final, [4.0, 4.0])
    assert np.allclose(sol.y, oscillator_exact(omega, t), atol=1e-9)


@pytest.mark.parametrize("span", [1e-12, np.spacing(1.0), 1e-3])
def test_a_very_short_span(span: float) -> None:
    omega = np.array([1.0, 2.0])
    t = np.array([[1.0, 1.0], [1.0 + span, 3.0]])
    sol = integrate(
        Oscillators(omega), np.array([[0.0, 1.0], [1.0, 0.0]]), t, rtol=1e-10, atol=1e-12
    )
    assert sol.success.all()
    dt = t[1, 0] - t[0, 0]
    assert np.isclose(sol.y[1, 0, 0], np.sin(dt), rtol=1e-10, atol=1e-300)
    assert sol.n_steps[0] <= 3


def test_per_case_sample_times_with_different_starts_and_spans() -> None:
    omega = np.array([0.5, 1.0, 2.0, 3.0])
    starts = np.array([0.0, -3.0, 10.0, 1e3])
    spans = np.array([5.0, 1.0, 20.0, 7.0])
    t = starts + np.linspace(0.0, 1.0, 41)[:, None] * spans
    t[1:-1] += np.random.default_rng(3).uniform(-0.2, 0.2, (39, 4)) * spans / 41
    sol = integrate(
        Oscillators(omega), np.stack([np.ones(4), np.zeros(4)]), t, rtol=1e-10, atol=1e-10
    )
    assert sol.success.all() and np.array_equal(sol.t_final, t[-1])
    assert np.abs(sol.y - oscillator_exact(omega, t)).max() < 1e-8


def test_no_cases_and_a_single_sample_time() -> None:
    empty = integrate(
        Oscillators(np.zeros(0)), np.zeros((2, 0)), np.array([0.0, 1.0]), rtol=1e-6, atol=1e-6
    )
    assert empty.y.shape == (2, 2, 0) and empty.success.shape == (0,)
    one = integrate(
        Oscillators(np.ones(2)), np.ones((2, 2)), np.array([3.0]), rtol=1e-6, atol=1e-6
    )
    assert np.array_equal(one.y, np.ones((1, 2, 2))) and one.success.all()


@pytest.mark.parametrize(
    ("y0", "t_eval", "tol"),
    [
        (np.ones(2), np.array([0.0, 1.0]), {}),  # y0 not (n, B)
        (np.ones((2, 3)), np.array([0.0, 0.0]), {}),  # not strictly increasing
        (np.ones((2, 3)), np.array([1.0, 0.0]), {}),
        (np.ones((2, 3)), np.array([0.0, np.nan]), {}),
        (np.ones((2, 3)), np.array([[0.0, 0.0], [1.0, 1.0]]), {}),  # 2 columns for 3 cases
        (np.ones((2, 3)), np.array([0.0, 1.0]), {"atol": 0.0}),
        (np.ones((2, 3)), np.array([0.0, 1.0]), {"rtol": -1e-6}),
        (np.ones((2, 3)), np.array([0.0, 1.0]), {"max_steps": 0}),
    ],
)
def test_bad_input_is_refused(y0: FloatArray, t_eval: FloatArray, tol: dict[str, float]) -> None:
    kw = {"rtol": 1e-6, "atol": 1e-6, **tol}
    with pytest.raises(ValueError):  # noqa: PT011 (the messages are checked by reading)
        integrate(Oscillators(np.ones(3)), y0, t_eval, **kw)  # type: ignore[arg-type]


def test_a_parameter_table_of_the_wrong_shape_is_refused() -> None:
    for parameters in (np.ones((2, 1)), np.ones(3)):
        system = Oscillators(np.ones(3))
        system.parameters = parameters
        with pytest.raises(ValueError, match="parameters"):
            integrate(system, np.ones((2, 3)), np.array([0.0, 1.0]), rtol=1e-6, atol=1e-6)


# --- Progress --------------------------------------------------------------------------


def test_progress_is_a_non_decreasing_fraction_ending_at_one(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(integrate_module, "PROGRESS_INTERVAL", 0.0)  # report every round
    monkeypatch.setattr(integrate_module, "ROUND_STEPS", 1)  # a round is one step
    seen: list[float] = []
    kind = np.append(MIX_KIND, BLOWUP)
    p = np.append(MIX_P, 0.0)
    y0 = np.append(MIX_Y0, [[1.0], [0.0]], axis=1)  # and one that fails at t = 1
    sol = integrate(Mixed(kind, p), y0, MIX_T, progress=seen.append, **MIX_TOL)
    assert not sol.success[-1]
    assert len(seen) > 100
    assert all(0.0 <= f <= 1.0 for f in seen)
    assert all(a <= b for a, b in itertools.pairwise(seen))
    assert seen[-1] == 1.0 and seen[0] < 0.1
