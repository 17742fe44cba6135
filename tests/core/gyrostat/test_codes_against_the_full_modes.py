"""The damped margin's cheap classifier against the full modes and verdict.

:func:`~ggstab.core.gyrostat.verdict.gyrostat_codes` skips the roots where the closed
forms already decide, and :func:`~ggstab.core.gyrostat.modes.max_growth` keeps only the
largest real part: both must give exactly what :func:`gyrostat_stability` and
:func:`system_modes` give, on random bodies and on the edges (critical bodies, a free
ring c = 0 against c -> 0+, a zero wheel, rings too heavy to fit, not-a-body input),
and the margin must be the same bits as the straightforward march that classifies
every candidate point with :func:`gyrostat_stability`.
"""

from __future__ import annotations

import numpy as np
import pytest

from ggstab.core.gyrostat import margin as margin_module
from ggstab.core.gyrostat.margin import gyrostat_margin
from ggstab.core.gyrostat.modes import max_growth, system_modes
from ggstab.core.gyrostat.verdict import Stability, gyrostat_codes, gyrostat_stability
from ggstab.core.motion.equations import RingDampers


def _bodies(seed: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    moments = rng.uniform(10.0, 200.0, (n, 3))
    # Edges: pitch critical (I1 = I3), the zero yaw stiffness at h = 51, a
    # flat plate, a not-a-body row.
    moments[0] = [150.0, 99.0, 150.0]
    moments[1] = [150.0, 99.0, 102.0]
    moments[2] = [60.0, 100.0, 40.0]
    moments[3] = [np.nan, 1.0, 1.0]
    h = rng.choice([0.0, 0.0, 5.0, -30.0, 51.0, 200.0], n)
    h[1] = 51.0
    return moments, h


RINGS = [
    ([2], [[5.0]], [[0.3]]),
    ([2], [[5.0]], [[0.0]]),  # a free ring
    ([2], [[5.0]], [[1e-12]]),  # c -> 0+
    ([0, 2], [[3.0], [8.0]], [[0.0], [2.0]]),
    ([0, 1, 2], [[3.0], [4.0], [8.0]], [[0.5], [0.7], [0.0]]),
    ([1], [[4.0]], [[0.7]]),  # pitch only
    ([2], [[120.0]], [[1.0]]),  # too heavy for many bodies
]


@pytest.mark.parametrize("rings", RINGS)
def test_max_growth_is_the_modes_largest_real_part(rings: tuple) -> None:
    moments, h = _bodies(1, 400)
    d = RingDampers(*rings)
    full = system_modes(moments, h, d, labelled=False).max_growth
    fast = max_growth(moments, h, d)
    assert fast.shape == full.shape
    assert np.array_equal(fast, full, equal_nan=True)


@pytest.mark.parametrize("rings", RINGS)
def test_codes_are_the_verdicts_codes(rings: tuple) -> None:
    moments, h = _bodies(2, 400)
    d = RingDampers(*rings)
    valid = np.arange(400) % 7 != 3
    expected = gyrostat_stability(moments, h, d, valid=valid)[1]
    assert np.array_equal(gyrostat_codes(moments, h, d, valid=valid), expected)
    # Several classes occur, and the closed forms decided some of them.
    assert len(set(expected.tolist())) >= 3


def test_codes_broadcast_as_the_verdict_does_with_one_ring_per_case() -> None:
    rng = np.random.default_rng(3)
    moments = rng.uniform(10.0, 200.0, (5, 6, 3))
    h = rng.uniform(-50.0, 50.0, 6)
    d = RingDampers([2], rng.uniform(1.0, 9.0, (1, 6)), rng.choice([0.0, 0.2, 3.0], (1, 6)))
    expected = gyrostat_stability(moments, h, d)[1]
    assert np.array_equal(gyrostat_codes(moments, h, d), expected)
    one = gyrostat_codes([150.0, 99.0, 102.0], 0.0, RingDampers([2], [5.0], [0.3]))
    assert one.shape == () and int(one) == Stability.UNSTABLE


def _straightforward(monkeypatch: pytest.MonkeyPatch, *args: object) -> np.ndarray:
    # Every candidate point classified by the full verdict, roots and all.
    with monkeypatch.context() as m:
        m.setattr(
            margin_module,
            "gyrostat_codes",
            lambda moments, h, rings, valid: gyrostat_stability(moments, h, rings, valid)[1],
        )
        return np.asarray(gyrostat_margin(*args))


def test_the_margin_is_the_straightforward_marchs_bits(monkeypatch: pytest.MonkeyPatch) -> None:
    # Stable and unstable points near a damped boundary, a free ring, a zero wheel, one
    # ring per point (B = the number of points), and a critical point.
    kr = np.array([0.6, 0.5, -0.5, 0.3, 0.9])
    ky = np.array([0.65, 0.56, -0.02, 0.2, 0.9])
    h = np.array([0.0, 0.02, 0.1, 0.0, 0.0])
    d = RingDampers([2], [[0.05, 0.02, 0.05, 0.03, 0.05]], [[0.01, 0.0, 0.005, 2.0, 0.01]])
    fast = gyrostat_margin(kr, ky, h, d, 1.0)
    slow = _straightforward(monkeypatch, kr, ky, h, d, 1.0)
    assert np.array_equal(fast, slow, equal_nan=True)
    assert np.any(fast > 0.0) and np.any(fast < 0.0)


def test_max_growth_with_a_damping_pattern_per_case() -> None:
    # Two rings on roll and yaw and one on pitch, each damped or free case by case:
    # every pattern of damped rings is its own group of matrices.
    moments, h = _bodies(4, 300)
    rng = np.random.default_rng(4)
    j = rng.uniform(1.0, 6.0, (3, 300))
    c = rng.choice([0.0, 0.4, 2.5], (3, 300))
    d = RingDampers([0, 2, 1], j, c)
    full = system_modes(moments, h, d, labelled=False).max_growth
    assert np.array_equal(max_growth(moments, h, d), full, equal_nan=True)
    assert np.array_equal(gyrostat_codes(moments, h, d), gyrostat_stability(moments, h, d)[1])
