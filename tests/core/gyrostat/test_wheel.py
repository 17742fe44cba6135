"""The closed-form wheel classifier and the damping-robust predicate of the wheel map.

References: eigenvalues of ``linear_system_from_moments`` (the nonlinear model's
linearization, tested in tests/core/motion/test_wheel_damper.py), ``krein_modes`` and
the damped roots with a small ring damper; the rigid classifier at H = 0.
"""

from __future__ import annotations

import numpy as np
import pytest

from ggstab import Region, classify
from ggstab.core.gyrostat.wheel import (
    classify_wheel,
    gyroscopic_only,
    stable_intervals,
    wheel_conditions,
    wheel_max_real,
)
from ggstab.core.motion.equations import RingDampers
from ggstab.core.motion.linear import krein_modes, linear_system_from_moments
from ggstab.core.plane import Grid, rasterize

STABLE = (Region.LAGRANGE, Region.DEBRA_DELP)


def test_zero_wheel_is_the_rigid_classifier_on_the_default_raster() -> None:
    grid = Grid.square(1001)
    codes = classify_wheel(grid.k_r[:, None], grid.k_y[None, :], 0.0)
    assert np.array_equal(codes, rasterize(grid))


def test_zero_wheel_is_the_rigid_classifier_on_boundaries() -> None:
    k = np.array([-1.0, -0.5, -1e-10, 0.0, 1e-10, 0.3, 1.0])
    kr, ky = np.meshgrid(k, k)
    assert np.array_equal(classify_wheel(kr, ky, 0.0), classify(kr, ky))


def _random_bodies(rng: np.random.Generator, n: int) -> np.ndarray:
    m = rng.uniform(0.05, 1.0, size=(4 * n, 3))
    ok = (m.sum(axis=1) > 2.0 * m.max(axis=1) + 0.05) & (np.ptp(m, axis=1) > 0.02)
    return m[ok][:n]


def _ratios(m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    i1, i2, i3 = m.T
    return (i2 - i1) / i3, (i2 - i3) / i1, (i1 - i3) / i2


def _clear(kr, ky, h, kp):  # type: ignore[no-untyped-def]
    """Cells with every condition clearly away from zero."""
    c = wheel_conditions(kr, ky, h)
    scale = 1.0 + np.abs(c.b1) ** 2
    return (
        (np.abs(kp) > 1e-2)
        & (np.abs(c.roll_stiffness) > 1e-2)
        & (np.abs(c.yaw_stiffness) > 1e-2)
        & (np.abs(c.b1) > 1e-2)
        & (np.abs(c.discriminant) > 1e-2 * scale)
    )


def test_wheel_classifier_matches_eigenvalues_of_the_linearization() -> None:
    rng = np.random.default_rng(9)
    m = _random_bodies(rng, 3000)
    big_h = rng.uniform(-3.0, 3.0, size=len(m))
    kr, ky, kp = _ratios(m)
    keep = _clear(kr, ky, big_h, kp)
    m, big_h, kr, ky, kp = m[keep], big_h[keep], kr[keep], ky[keep], kp[keep]
    codes = classify_wheel(kr, ky, big_h, k_P=kp)
    a = linear_system_from_moments(m, wheel_momentum=big_h * m[:, 1])
    growth = np.abs(np.linalg.eigvals(a).real).max(axis=-1)
    stable = np.isin(codes, STABLE)
    assert stable.sum() > 200 and (~stable).sum() > 200
    assert np.all(growth[stable] < 1e-7)
    assert np.all(growth[~stable] > 1e-4)
    assert np.allclose(wheel_max_real(kr, ky, big_h, k_P=kp), growth, atol=1e-6)
    # Both kinds of stability occur with a wheel.
    assert np.count_nonzero(codes == Region.DEBRA_DELP) > 20
    assert np.count_nonzero(codes == Region.LAGRANGE) > 20


def test_wheel_classifier_on_the_plane_bodies() -> None:
    # The map's cells: I1 : I2 : I3 = (1 − k_R) : (1 − k_R k_Y) : (1 − k_Y).
    rng = np.random.default_rng(3)
    kr, ky = rng.uniform(-0.98, 0.98, size=(2, 2000))
    big_h = rng.uniform(-3.0, 3.0, size=2000)
    m = np.stack([1 - kr, 1 - kr * ky, 1 - ky], axis=1)
    keep = _clear(kr, ky, big_h, ky - kr)
    codes = classify_wheel(kr[keep], ky[keep], big_h[keep])
    a = linear_system_from_moments(m[keep], wheel_momentum=big_h[keep] * m[keep, 1])
    growth = np.abs(np.linalg.eigvals(a).real).max(axis=-1)
    stable = np.isin(codes, STABLE)
    assert np.array_equal(stable, growth < 1e-7)


def test_gyroscopic_only_cells_grow_with_a_ring_damper() -> None:
    rng = np.random.default_rng(5)
    m = _random_bodies(rng, 4000)
    big_h = rng.uniform(-3.0, 3.0, size=len(m))
    kr, ky, kp = _ratios(m)
    keep = _clear(kr, ky, big_h, kp)
    m, big_h, kr, ky, kp = m[keep], big_h[keep], kr[keep], ky[keep], kp[keep]
    codes = classify_wheel(kr, ky, big_h, k_P=kp)
    weak = gyroscopic_only(codes)
    robust = codes == Region.LAGRANGE
    assert weak.sum() > 20 and robust.sum() > 20
    for axis in (0, 2):  # a roll ring, then a yaw ring: 1 % of the moment, light damping
        j = 0.01 * m[:, axis]
        rings = RingDampers([axis], j[None, :], 0.5 * j[None, :])
        a = linear_system_from_moments(m, wheel_momentum=big_h * m[:, 1], dampers=rings)
        growth = np.linalg.eigvals(a).real.max(axis=-1)
        assert np.all(growth[weak] > 1e-11), axis  # round-off is ~1e-14
        assert np.all(growth[robust] < 1e-11), axis
    # The Krein picture: a mode of negative energy, which damping makes grow.
    for body, h in zip(m[weak][:20], big_h[weak][:20], strict=True):
        modes = krein_modes(body, h * body[1], damping=np.diag([0.01, 0.0]))
        assert np.any(modes.energy_sign < 0) and np.any(modes.growth > 0.0)
    for body, h in zip(m[robust][:20], big_h[robust][:20], strict=True):
        modes = krein_modes(body, h * body[1], damping=np.diag([0.01, 0.0]))
        assert np.all(modes.energy_sign > 0) and np.all(modes.growth <= 0.0)


def test_classifier_broadcasts() -> None:
    codes = classify_wheel(np.zeros((3, 1)) - 0.5, np.full((1, 4), -0.02), np.zeros((2, 1, 1)))
    assert codes.shape == (2, 3, 4)
    assert np.all(codes == Region.DEBRA_DELP)


@pytest.mark.parametrize(
    "moments", [(150.0, 99.0, 102.0), (95.0, 110.0, 20.0), (300.0, 410.0, 170.0), (40, 82, 70)]
)
def test_stable_intervals_match_a_dense_classification(moments) -> None:  # type: ignore[no-untyped-def]
    m = np.asarray(moments, dtype=np.float64)
    kr, ky, kp = _ratios(m[None, :])
    big_h = np.linspace(-3.0, 3.0, 60001)
    codes = classify_wheel(kr, ky, big_h, k_P=kp)
    inside = np.zeros(big_h.shape, dtype=np.int8)
    intervals = stable_intervals(m, (-3.0, 3.0))
    for i in intervals:
        above = big_h >= i.low if i.clipped_low else big_h > i.low
        below = big_h <= i.high if i.clipped_high else big_h < i.high
        inside[above & below] = i.code
    stable = np.isin(codes, STABLE)
    assert np.array_equal(np.where(stable, codes, 0), inside)
    if kp[0] < 0:  # the wheel does not change pitch
        assert not intervals
    # And against eigenvalues at the interval midpoints.
    for i in intervals:
        mid = 0.5 * (i.low + i.high)
        a = linear_system_from_moments(m, wheel_momentum=mid * m[1])
        assert np.abs(np.linalg.eigvals(a).real).max() < 1e-7


def test_debra_delp_intervals() -> None:
    got = [(round(i.low, 6), round(i.high, 6), i.code) for i in stable_intervals((150, 99, 102))]
    assert got == [
        (-3.0, -1.465324, Region.DEBRA_DELP),
        (-0.521229, 0.121212, Region.DEBRA_DELP),
        (0.515152, 3.0, Region.LAGRANGE),
    ]


@pytest.mark.parametrize("big_h", [0.0, 0.5, -1.5, 3.0, 1e-6, -1e-9])
def test_fast_path_equals_the_definition(big_h: float) -> None:
    from ggstab.core.gyrostat.wheel import _definition

    grid = Grid.square(1001, (-1.2, 1.2), (-1.2, 1.2))
    kr, ky = grid.k_r[:, None], grid.k_y[None, :]
    assert np.array_equal(classify_wheel(kr, ky, big_h), _definition(kr, ky, big_h))
    # Points on and near the boundaries: zeros of A and C, exact degenerate values.
    rng = np.random.default_rng(11)
    k_r = rng.uniform(-1.0, 1.0, 200_000)
    k_y = rng.uniform(-1.0, 1.0, 200_000)
    noise = rng.normal(0, 1e-9, 50_000)
    with np.errstate(divide="ignore"):
        on_a = -big_h / (4 * (1 - k_r[:50_000]) - big_h * k_r[:50_000])  # A = 0
        on_c = -big_h / (1 - k_y[50_000:100_000] * (1 + big_h))  # C = 0
    k_y[:50_000] = np.where(np.abs(on_a) < 1, on_a, k_y[:50_000]) + noise
    k_r[50_000:100_000] = np.where(np.abs(on_c) < 1, on_c, k_r[50_000:100_000]) + noise
    k_r[100_000:110_000] = k_y[100_000:110_000]  # pitch = 0
    k_r[110_000:111_000] = 1.0
    codes = classify_wheel(k_r, k_y, big_h)
    assert np.array_equal(codes, _definition(k_r, k_y, big_h))
    if big_h != 0.0:
        assert np.count_nonzero(codes[:100_000] == Region.CRITICAL) > 1000
