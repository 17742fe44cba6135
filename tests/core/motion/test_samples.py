"""The compiled pass over a run's samples against the numpy functions it stands for.

:mod:`ggstab.core.motion.samples` computes per sample what the numpy functions of the
core compute (the DCM, 3-2-1 angles, rates, pointing angles, rotation from the start's
equilibrium, the Jacobi integral), and what ``classify_motion`` and the batch's cone
summary derive from them. The references here are those numpy functions, called as
``simulate_batch`` called them before the pass was compiled (block by block), and the
numpy ``classify_motion`` and summary as they were written: every output must be the
same bits, on random states and at the edges (the poles of the 3-2-1 angles, q0 at and
near −1, quaternions off unit length, exact zeros, half turns, NaN after a stop).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ggstab.core.motion.attitude import (
    dcm_from_quaternion,
    euler321_from_dcm,
    principal_angle,
    quaternion_from_euler321,
)
from ggstab.core.motion.equations import (
    AttitudeModel,
    RingDampers,
    jacobi_integral,
    relative_rates,
)
from ggstab.core.motion.pointing import (
    EQUILIBRIA,
    HELD_FRACTION,
    HELD_TAU,
    UPRIGHT,
    Motion,
    MotionClass,
    classify_motion,
    hemisphere_cosines,
    nearest_equilibrium,
    pointing_angles,
    principal_angle_from_dcm,
    relative_attitude,
    vertical_axis,
)
from ggstab.core.motion.samples import _pairwise_sum
from ggstab.simulate import batch
from ggstab.simulate.batch import sample_times, simulate_batch

_SPAN_TOLERANCE = 1e-9
_TIE = 1e-12
BLOCK = 128


def _numpy_calls_the_c_library() -> bool:
    """Return whether numpy's float64 arctan2 and arcsin are the C library's here.

    They are on x86-64 without AVX-512; numpy's AVX-512 builds have their own (the
    compiled pass calls the C library's, as Python's math module does), which may differ
    in the last bit: there the comparison allows 2 ulp. (numpy's hypot is the C
    library's everywhere; Python's math.hypot is not, so it is not the reference.)
    """
    rng = np.random.default_rng(0)
    y, x = rng.normal(size=(2, 2000))
    s = np.clip(y, -1.0, 1.0)
    return bool(
        np.all(np.arctan2(y, x) == [math.atan2(a, b) for a, b in zip(y, x, strict=True)])
        and np.all(np.arcsin(s) == [math.asin(a) for a in s])
    )


BIT_FOR_BIT = _numpy_calls_the_c_library()


def _bits(x: np.ndarray) -> np.ndarray:
    x = np.ascontiguousarray(x)
    if x.dtype == bool:
        return x.view(np.uint8)
    return x.view(np.int64 if x.itemsize == 8 else np.int8)


def assert_same_bits(actual: np.ndarray, expected: np.ndarray, what: str) -> None:
    actual, expected = np.asarray(actual), np.asarray(expected)
    assert actual.shape == expected.shape, what
    if not BIT_FOR_BIT and expected.dtype == np.float64:
        np.testing.assert_array_max_ulp(actual, expected, maxulp=2)
        return
    same = _bits(actual.astype(expected.dtype)) == _bits(expected)
    assert np.all(same), f"{what}: {np.count_nonzero(~same)} of {same.size} differ"


# --- References: the numpy code the compiled pass replaced, as it was written ----------


def reference_pass(model, states, tau, start):
    n_samples, _, n_cases = states.shape
    angles = np.empty((n_samples, 3, n_cases))
    rates = np.empty((n_samples, 3, n_cases))
    rotation = np.empty((n_samples, n_cases))
    cone = np.empty((n_samples, n_cases))
    twist = np.empty((n_samples, n_cases))
    zenith = np.empty((n_samples, 3, n_cases))
    energy_low = np.full(n_cases, np.inf)
    energy_high = np.full(n_cases, -np.inf)
    max_normal = np.full(n_cases, -np.inf)
    horizontal_low = np.full(n_cases, np.inf)
    moved_start = bool(np.any(start != UPRIGHT))
    with np.errstate(invalid="ignore", divide="ignore"):
        for k in range(0, n_samples, BLOCK):
            y = np.moveaxis(states[k : k + BLOCK], 1, 0)
            c = dcm_from_quaternion(y[:4])
            angles[k : k + BLOCK] = np.moveaxis(euler321_from_dcm(c), 0, 1)
            frame = model.orbit_rate(tau[k : k + BLOCK])
            rates[k : k + BLOCK] = np.moveaxis(relative_rates(y, c, frame), 0, 1)
            rotation[k : k + BLOCK] = (
                np.where(
                    start == UPRIGHT,
                    principal_angle(y[:4]),
                    principal_angle_from_dcm(relative_attitude(c, start)),
                )
                if moved_start
                else principal_angle(y[:4])
            )
            block_cone, normal, block_twist = pointing_angles(c, start)
            cone[k : k + BLOCK] = block_cone
            twist[k : k + BLOCK] = block_twist
            zenith[k : k + BLOCK] = np.moveaxis(c[:, 2], 0, 1)
            max_normal = np.fmax(max_normal, np.max(normal, axis=0))
            cosines = hemisphere_cosines(c, start)[:2]
            horizontal_low = np.fmin(horizontal_low, np.min(cosines, axis=(0, 1)))
            energy = jacobi_integral(
                model.inertia, y, c, wheel_momentum=model.wheel_momentum, dampers=model.dampers
            )
            energy_low = np.fmin(energy_low, energy.min(axis=0))
            energy_high = np.fmax(energy_high, energy.max(axis=0))
        extremes = {
            "peak": np.max(rotation, axis=0),
            "reached": np.fmax.reduce(rotation, axis=0),
            "max_abs": np.max(np.abs(angles), axis=0),
        }
    return {
        "angles": angles,
        "rates": rates,
        "rotation": rotation,
        "cone": cone,
        "twist": twist,
        "zenith": zenith,
        "max_normal": max_normal,
        "horizontal_low": horizontal_low,
        "energy_low": energy_low,
        "energy_high": energy_high,
        **extremes,
    }


def reference_classify(tau, zenith, start, horizontal_held, final_c, success, budget):
    n_samples, _, n_cases = zenith.shape
    cases = np.arange(n_cases)
    valid = np.all(np.isfinite(zenith), axis=1)
    axis0, sign0 = vertical_axis(start)
    with np.errstate(invalid="ignore"):
        held0 = sign0 * zenith[:, axis0, cases] > 0.0
    vertical_held = np.all(held0 | ~valid, axis=0) & valid[0]
    reached = np.any(valid, axis=0)
    last = np.where(reached, n_samples - 1 - np.argmax(valid[::-1], axis=0), 0)
    signed = np.concatenate([zenith, -zenith], axis=1)
    with np.errstate(invalid="ignore"):
        held = (signed > 0.0) & valid[:, None, :]
    k = np.arange(n_samples)[:, None, None]
    broken = ~held & (k <= last)
    first = np.where(np.any(broken, axis=0), n_samples - np.argmax(broken[::-1], axis=0), 0)
    inside = first <= last
    span = np.where(
        inside & reached, tau[last, cases] - tau[np.minimum(first, last), cases], -np.inf
    )
    end = np.where(np.isfinite(signed[last, :, cases]), signed[last, :, cases], -np.inf).T
    longest = np.max(span, axis=0)
    best = np.argmax(np.where(span >= longest, end, -np.inf), axis=0)
    first_held = np.minimum(first[best, cases], last)
    nearest = np.argmax(np.where(valid[:, None, :], signed, -np.inf), axis=1)
    arrived = (nearest == best) & (k[:, 0] >= first_held) & (k[:, 0] <= last)
    captured = np.where(np.any(arrived, axis=0), np.argmax(arrived, axis=0), last)
    span = np.where(reached, tau[last, cases] - tau[captured, cases], 0.0)
    run = tau[last, cases] - tau[0, cases]
    need = np.maximum(HELD_TAU, HELD_FRACTION * run) * (1.0 - _SPAN_TOLERANCE)
    holds = reached & (longest > -np.inf) & (span >= need)
    failed = ~success & ~budget
    motion = np.full(n_cases, Motion.TUMBLING, dtype=np.int8)
    motion[vertical_held & ~horizontal_held] = Motion.YAW_FREE
    motion[vertical_held & horizontal_held] = Motion.LIBRATING
    motion[~vertical_held & holds] = Motion.FLIPPED
    motion[failed] = Motion.TUMBLING
    motion[budget & vertical_held] = Motion.UNDECIDED
    capture = np.full(n_cases, np.nan)
    kept = (motion == Motion.LIBRATING) | (motion == Motion.YAW_FREE)
    capture[kept] = 0.0
    flipped = motion == Motion.FLIPPED
    capture[flipped] = tau[captured, cases][flipped]
    final = np.where(np.isfinite(final_c), final_c, 0.0)
    equilibrium = nearest_equilibrium(final)
    equilibrium[vertical_held] = start[vertical_held]
    if np.any(flipped):
        axis, sign = vertical_axis(np.arange(len(EQUILIBRIA)))
        code = axis + 3 * (sign < 0.0)
        trace = np.einsum("ekj,kjb->eb", EQUILIBRIA, final)
        trace = np.where(code[:, None] == best[None, :], trace, -np.inf)
        top = np.max(trace, axis=0)
        equilibrium[flipped] = np.argmax(trace >= top - _TIE, axis=0)[flipped]
    return MotionClass(motion, equilibrium, np.asarray(final[2, 2] > 0.0), capture)


def reference_summary(tau, cone, twist):
    n_samples, n_cases = cone.shape
    cases = np.arange(n_cases)
    valid = np.isfinite(cone)
    reached = np.any(valid, axis=0)
    last = np.where(reached, n_samples - 1 - np.argmax(valid[::-1], axis=0), 0)
    with np.errstate(invalid="ignore"):
        count = np.maximum(np.sum(valid, axis=0), 1)
        last_orbit = valid & (tau >= tau[last, cases] - HELD_TAU * (1.0 + 1e-12))
        return {
            "max_cone_rad": np.where(
                reached, np.nanmax(np.where(valid, cone, -np.inf), axis=0), np.nan
            ),
            "rms_cone_rad": np.where(
                reached,
                np.sqrt(
                    np.ascontiguousarray((np.where(valid, cone, 0.0) ** 2).T).sum(axis=1) / count
                ),
                np.nan,
            ),
            "final_cone_rad": np.where(reached, cone[last, cases], np.nan),
            "last_orbit_max_cone_rad": np.where(
                reached, np.max(np.where(last_orbit, cone, -np.inf), axis=0), np.nan
            ),
            "max_rotation_rad": np.where(
                reached, np.max(np.where(valid, np.abs(twist), -np.inf), axis=0), np.nan
            ),
        }, last


# --- States: random, smooth librations and tumbles, and the edges ----------------------


def _edge_quaternions(n_samples: int) -> list[np.ndarray]:
    """Runs (K, 4) that sit on or step through the edges of the functions."""
    k = np.linspace(0.0, 1.0, n_samples)
    runs = []
    # The poles of the 3-2-1 angles, exactly and a hair off, with yaw and roll turning.
    for pitch in (math.pi / 2, -math.pi / 2, math.radians(89.9999999)):
        runs.append(quaternion_from_euler321(3.0 * k, np.full(n_samples, pitch), -2.0 * k).T)
    # q0 at and near −1 (the identity, from its other side), and exactly upright.
    runs.append(np.tile([-1.0, 0.0, 0.0, 0.0], (n_samples, 1)))
    near = np.tile([-1.0, 1e-9, -2e-9, 3e-9], (n_samples, 1))
    near[:, 1:] *= k[:, None]
    runs.append(near)
    runs.append(np.tile([1.0, 0.0, 0.0, 0.0], (n_samples, 1)))
    # Half turns about each axis and about a horizontal axis (0/0 in the twist).
    for axis in range(3):
        q = np.zeros((n_samples, 4))
        q[:, axis + 1] = 1.0
        runs.append(q)
    runs.append(np.tile([0.0, math.sqrt(0.5), math.sqrt(0.5), 0.0], (n_samples, 1)))
    # Off unit length (the integrator lets |q| drift; the functions divide by |q|²).
    runs.append(quaternion_from_euler321(0.3 * k, 0.2 * k, -0.1 * k).T * (1.0 + 1e-3 * k)[:, None])
    runs.append(quaternion_from_euler321(2.0 * k, 1.0 * k, 3.0 * k).T * 7.5)
    return runs


def _states(rng: np.random.Generator, n_samples: int, n_rings: int = 0) -> np.ndarray:
    """Return states (K, 7 + n, B): random, librating, tumbling and edge runs, NaN tails."""
    t = np.linspace(0.0, 40.0, n_samples)
    runs = _edge_quaternions(n_samples)
    for _ in range(12):  # librations of growing and steady amplitude, some large
        amplitude = rng.uniform(0.0, 1.6, 3) * rng.choice([1e-6, 0.1, 1.0])
        phase = rng.uniform(0, 2 * np.pi, 3)
        w = rng.uniform(0.3, 2.0, 3)
        grow = 1.0 + rng.uniform(0, 0.05) * t
        a = amplitude[:, None] * grow * np.sin(w[:, None] * t + phase[:, None])
        runs.append(quaternion_from_euler321(a[0], a[1], a[2]).T)
    for _ in range(8):  # tumbles, and samples flat for a while (ties of the extremes)
        a = rng.uniform(-1, 1, (3, 1)) * t * rng.uniform(0.1, 2.0)
        if rng.random() < 0.5:
            a[:, n_samples // 3 : n_samples // 2] = a[:, n_samples // 3 : n_samples // 3 + 1]
        runs.append(quaternion_from_euler321(*a).T)
    for _ in range(10):  # random, off unit length, some with a negative q0
        q = rng.normal(size=(n_samples, 4)) * rng.uniform(0.5, 2.0, (n_samples, 1))
        runs.append(q)
    q = np.stack(runs, axis=-1)  # (K, 4, B)
    n_cases = q.shape[-1]
    rates = rng.normal(size=(n_samples, 3, n_cases)) * rng.choice([0.0, 0.01, 1.0], n_cases)
    rings = rng.normal(size=(n_samples, n_rings, n_cases))
    states = np.concatenate([q, rates, rings], axis=1)
    # Stops: NaN from some sample on (in the first block, in a later one, at the last
    # sample, from the start).
    for b, stop in zip(
        rng.choice(n_cases, 6, replace=False),
        (1, BLOCK - 1, BLOCK + 5, n_samples - 1, 0, 2 * BLOCK),
        strict=True,
    ):
        states[min(stop, n_samples - 1) :, :, b] = np.nan
    return np.ascontiguousarray(states)


def _model(rng: np.random.Generator, n_cases: int, kind: str) -> AttitudeModel:
    moments = rng.uniform(20.0, 150.0, (n_cases, 3))
    inertia = np.zeros((3, 3, n_cases))
    for i in range(3):
        inertia[i, i] = moments[:, i]
    if kind == "tensor":  # a full symmetric tensor (the misaligned principal axes)
        for i, j in ((0, 1), (0, 2), (1, 2)):
            off = rng.uniform(-5.0, 5.0, n_cases)
            inertia[i, j] = inertia[j, i] = off
    wheel = rng.normal(0.0, 80.0, n_cases) if kind in ("wheel", "both") else None
    dampers = None
    if kind in ("rings", "both"):
        dampers = RingDampers(
            np.array([0, 2]),
            rng.uniform(1.0, 8.0, (2, n_cases)),
            rng.uniform(0.0, 3.0, (2, n_cases)),
        )
    eccentricity = rng.uniform(0.0, 0.2, n_cases) if kind == "elliptic" else None
    return AttitudeModel(inertia, wheel, dampers, eccentricity)


@pytest.mark.parametrize("kind", ["rigid", "tensor", "wheel", "rings", "both", "elliptic"])
@pytest.mark.parametrize("n_samples", [1, 7, 300])
def test_sample_pass_is_the_numpy_functions_bit_for_bit(kind, n_samples):
    rng = np.random.default_rng(hash((kind, n_samples)) % 2**32)
    n_rings = 2 if kind in ("rings", "both") else 0
    states = _states(rng, n_samples, n_rings)
    n_cases = states.shape[-1]
    model = _model(rng, n_cases, kind)
    tau = sample_times(rng.uniform(0.05, 0.2, n_cases), n_samples)
    # Starts at every equilibrium, upright the most often.
    start = np.where(rng.random(n_cases) < 0.5, 0, rng.integers(0, 24, n_cases)).astype(np.intp)
    expected = reference_pass(model, states, tau, start)
    full = batch._samples(model, states, tau, start, full=True)
    summary = batch._samples(model, states, tau, start, full=False)
    for name, value in expected.items():
        assert_same_bits(getattr(full, name), value, name)
        if getattr(summary, name).shape[0] or not value.shape[0]:
            assert_same_bits(getattr(summary, name), value, f"{name} (summary)")
    for name in ("angles", "rates", "rotation", "twist"):
        assert getattr(summary, name).shape[0] == 0
    # The largest |twist| over the samples whose cone is not NaN (the summary's).
    with np.errstate(invalid="ignore"):
        valid = np.isfinite(expected["cone"])
        twist = np.max(np.where(valid, np.abs(expected["twist"]), -np.inf), axis=0)
    assert_same_bits(full.max_twist, twist, "max_twist")
    assert_same_bits(summary.max_twist, twist, "max_twist (summary)")
    if kind == "rigid" and n_samples == 300:  # states laid out case by case (a view)
        per_case = np.ascontiguousarray(states.transpose(2, 0, 1)).transpose(1, 2, 0)
        strided = batch._samples(model, per_case, tau, start, full=True)
        for name, value in expected.items():
            assert_same_bits(getattr(strided, name), value, f"{name} (strided)")


def test_sample_pass_keeps_the_signed_zeros_of_einsum():
    # Where the DCM has exact zeros, D = Eᵀ C summed from zero (einsum) turns −0 entries
    # into +0, and the twist atan2(±0, x < 0) is ±π by it: a half turn about roll
    # measured from the pitch mirror is π, not −π.
    quaternions = [(-0.0, -1.0, -0.0, 0.0), (-1.0, -0.0, -0.0, 1.0), (1.0, 0.0, -0.0, 0.0)]
    q = np.repeat(np.array(quaternions).T, 24, axis=1)  # every start for each
    start = np.tile(np.arange(24), len(quaternions)).astype(np.intp)
    n_cases = q.shape[1]
    states = np.ascontiguousarray(np.concatenate([q, np.zeros((3, n_cases))])[None].repeat(3, 0))
    model = AttitudeModel.from_principal(np.tile([3.0, 2.0, 1.0], (n_cases, 1)))
    tau = sample_times(np.full(n_cases, 0.1), 3)
    expected = reference_pass(model, states, tau, start)
    assert expected["twist"][0, 2] == math.pi  # the edge is reached
    for full in (True, False):
        actual = batch._samples(model, states, tau, start, full=full)
        for name, value in expected.items():
            if getattr(actual, name).shape[0]:  # without full, no angles, rates, ...
                assert_same_bits(getattr(actual, name), value, name)


def _zenith_runs(rng: np.random.Generator, n_samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Return zenith (K, 3, B) and final C (3, 3, B): holds, flips, tumbles, stops."""
    t = np.linspace(0.0, 1.0, n_samples)
    runs = []
    for _ in range(40):
        kind = rng.integers(0, 4)
        if kind == 0:  # libration about a random equilibrium
            e = EQUILIBRIA[rng.integers(0, 24)]
            a = rng.uniform(0.0, 1.2, (3, 1)) * np.sin(rng.uniform(5, 40, (3, 1)) * t)
            c = np.einsum("ij,jkn->ikn", e, dcm_from_quaternion(quaternion_from_euler321(*a)))
        elif kind == 1:  # a flip at a random time, then held
            switch = rng.uniform(0.1, 0.9)
            angle = np.where(t < switch, 0.0, np.minimum((t - switch) * 30, 1.0)) * np.pi
            angle = angle * rng.choice([0.5, 1.0]) + 0.1 * np.sin(50 * t)
            pick = rng.integers(0, 3)
            args = [0.1 * np.sin(30 * t)] * 3
            args[pick] = angle
            c = dcm_from_quaternion(quaternion_from_euler321(*args))
        elif kind == 2:  # tumbling
            a = rng.uniform(-60, 60, (3, 1)) * t
            c = dcm_from_quaternion(quaternion_from_euler321(*a))
        else:  # an axis exactly on the horizon, exactly on the zenith (ties), random
            c = np.zeros((3, 3, n_samples))
            c[:, 2] = rng.choice([-1.0, 0.0, 1.0, -0.0], (3, n_samples))
            c[:, 2, : n_samples // 2] = np.array([0.0, 0.0, 1.0])[:, None]
        runs.append(c)
    c = np.stack(runs, axis=-1)  # (3, 3, K, B)
    zenith = np.ascontiguousarray(np.moveaxis(c[:, 2], 0, 1))
    n_cases = zenith.shape[-1]
    for b, stop in zip(
        rng.choice(n_cases, 5, replace=False),
        (0, 1, n_samples // 2, n_samples - 1, 3),
        strict=True,
    ):
        zenith[stop:, :, b] = np.nan
    final = c[:, :, -1]
    return zenith, final


@pytest.mark.parametrize("n_samples", [1, 2, 9, 257])
def test_classify_motion_is_the_numpy_rule_bit_for_bit(n_samples):
    rng = np.random.default_rng(n_samples)
    zenith, final_c = _zenith_runs(rng, n_samples)
    n_cases = zenith.shape[-1]
    tau = sample_times(rng.uniform(0.05, 0.5, n_cases), n_samples)
    start = rng.integers(0, 24, n_cases).astype(np.intp)
    horizontal = rng.random(n_cases) < 0.7
    success = rng.random(n_cases) < 0.8
    budget = ~success & (rng.random(n_cases) < 0.5)
    expected = reference_classify(tau, zenith, start, horizontal, final_c, success, budget)
    actual = classify_motion(tau, zenith, start, horizontal, final_c, success, budget)
    if n_samples > 100:  # long enough (tau) to hold after a flip: the test reaches flips
        assert np.count_nonzero(expected.motion == Motion.FLIPPED) > 0
    for name in ("motion", "equilibrium", "upright", "capture_tau"):
        assert_same_bits(getattr(actual, name), getattr(expected, name), name)


@pytest.mark.parametrize("n_samples", [1, 5, 128, 129, 1001])
def test_cone_summary_is_the_numpy_summary_bit_for_bit(n_samples):
    rng = np.random.default_rng(n_samples + 1)
    states = _states(rng, n_samples)
    n_cases = states.shape[-1]
    model = _model(rng, n_cases, "rigid")
    tau = sample_times(rng.uniform(0.05, 0.2, n_cases), n_samples)
    start = rng.integers(0, 4, n_cases).astype(np.intp)
    samples = batch._samples(model, states, tau, start)
    success = np.all(np.isfinite(states[-1]), axis=0)
    budget = ~success
    _, summary, _ = batch._pointing(
        tau, states, samples.cone, samples.max_twist, samples.zenith, start,
        samples.horizontal_low, success, budget,
    )  # fmt: skip
    expected, _ = reference_summary(tau, samples.cone, samples.twist)
    for name, value in expected.items():
        assert_same_bits(summary[name], value, name)


def test_pairwise_sum_is_numpys_sum_of_a_row():
    rng = np.random.default_rng(5)
    for n in [*range(0, 300), 1001, 4097, 100_003]:
        row = rng.random(n) ** 2 * 10.0 ** rng.integers(-8, 3, n)
        assert _pairwise_sum(row, n) == np.sum(row), n


def test_batch_without_samples_has_the_same_verdicts_and_summaries():
    # Librating, flipping and tumbling bodies, some stopped on a small step budget
    # (NaN samples): every field but the per-sample arrays is the same bits.
    rng = np.random.default_rng(11)
    n = 24
    moments = np.array([(95.0, 110.0, 20.0), (40.0, 82.0, 70.0), (150.0, 99.0, 102.0)])[
        rng.integers(0, 3, n)
    ]
    i1, i2, i3 = moments.T
    ratios = ((i2 - i1) / i3, (i2 - i3) / i1, (i1 - i3) / i2)
    angles = np.radians(rng.normal(0.0, 30.0, (3, n)))
    angles[2, :4] += np.pi  # inverted starts
    rates = rng.normal(0.0, 0.5, (3, n))
    tau = sample_times(np.full(n, 6 * np.pi / 300), 301)
    critical = rng.random(n) < 0.3
    steps = np.where(rng.random(n) < 0.25, 40, 100_000)
    args = (moments, ratios, critical, angles, rates, tau, 1e-8)
    full = simulate_batch(*args, max_steps=steps)
    brief = simulate_batch(*args, max_steps=steps, keep_samples=False)
    per_sample = {
        "angles_rad", "rates_over_omega", "rotation_rad", "linear_rad", "cone_rad",
        "vertical_rotation_rad",
    }  # fmt: skip
    assert len(set(full.motion.tolist())) >= 3
    assert np.any(~full.success)
    for name, value in vars(full).items():
        if value is None:
            continue
        if name in per_sample:
            assert getattr(brief, name).shape[0] == 0, name
        else:
            assert_same_bits(getattr(brief, name), value, name)
