"""Defects found by the third hostile trial (the wheel fast paths and the rigid classifier).

Each test failed before its fix.
"""

from __future__ import annotations

import numpy as np
import pytest

from ggstab import Region, classify
from ggstab.core.gyrostat.wheel import _definition, classify_wheel
from ggstab.core.rigid.classifier import _classify_tolerant


def test_a_nan_k_y_is_nonphysical_in_both_classifiers() -> None:
    # Python's min(0.5, nan) is 0.5: the block's range check lost a NaN in k_Y, so a
    # NaN cell came back LAGRANGE and a cell beyond the square got an ordinary code.
    kr, ky = np.array([0.5, 0.5, 0.5]), np.array([3.0, np.nan, 0.9])
    assert classify(kr, ky).tolist() == [Region.NONPHYSICAL, Region.NONPHYSICAL, 1]
    assert np.array_equal(classify(kr, ky), _classify_tolerant(kr, ky, 1e-9))
    assert np.array_equal(classify_wheel(kr, ky, 0.5), _definition(kr, ky, 0.5))
    grid = np.r_[np.linspace(-1.2, 1.2, 300), np.nan]
    assert np.array_equal(
        classify_wheel(grid[:, None], grid[None, :], 0.5),
        _definition(grid[:, None], grid[None, :], 0.5),
    )


@pytest.mark.parametrize("shape", [(5, 0), (0, 5), (0,), (3, 0, 2)])
def test_empty_inputs_of_any_shape(shape: tuple[int, ...]) -> None:
    z = np.zeros(shape)
    assert classify(z, 0.0).shape == shape
    assert classify_wheel(z, 0.0, 0.5).shape == shape


@pytest.mark.parametrize("atol", [-3e-6, float("nan")])
def test_a_negative_or_nan_critical_band_is_refused(atol: float) -> None:
    # A negative half-width flipped the wheel fast path's C <= 0 flag (code 2, not 1).
    with pytest.raises(ValueError, match="atol"):
        classify_wheel(0.5, 0.9, 0.5, atol=atol)
    with pytest.raises(ValueError, match="atol"):
        classify(0.5, 0.9, atol=atol)


def test_a_tile_within_ulps_of_a_discriminant_zero_at_a_large_wheel() -> None:
    # H = 1e4 near the (-1, -1) corner: the tile's bound on the discriminant missed
    # the true value (the centre rounded by half an ulp, float64 round-off of the
    # cancelling terms H + k_Y (4 - (4 + H) k_R) not in the slack), so the tile was
    # called uniform while its corner cell is critical.
    h = 1e4
    rows = -0.9999190639858743 + np.arange(32) * 2.0**-53
    cols = -0.9999371761218508 + np.arange(32) * 2.0**-53
    kr = rows[:, None]
    ky = np.concatenate([cols, np.linspace(-0.5, 0.5, 2016)])[None, :]
    fast, reference = classify_wheel(kr, ky, h), _definition(kr, ky, h)
    assert fast[31, 31] == reference[31, 31] == 6  # the helper measured 8 beside 6
    assert np.array_equal(fast, reference)


def test_nothing_provable_goes_straight_to_the_definition(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # H = 1e78 overflows the round-off bounds and H = nan has none: the fast paths
    # proved nothing, copied every cell and handed them all to the definition at once
    # (4-5 s and 2 GB for a 4096² map, three times the definition alone).
    from ggstab.core.gyrostat import wheel

    def refuse(*args: object) -> None:
        raise AssertionError("a fast path ran")

    monkeypatch.setattr(wheel, "classify_grid", refuse)
    monkeypatch.setattr(wheel, "classify_cells", refuse)
    kr, ky = np.linspace(-1, 1, 300)[:, None], np.linspace(-1, 1, 300)[None, :]
    for h in (1e78, float("nan")):
        with np.errstate(all="ignore"):
            reference = _definition(kr, ky, h)
        assert np.array_equal(classify_wheel(kr, ky, h), reference)


def test_large_leftovers_are_resolved_block_by_block() -> None:
    # A wide critical band leaves most cells to the definition: each block's go in
    # their own call, so memory stays a block's, not the whole input's.
    from ggstab.core.gyrostat import wheel_cells

    calls: list[int] = []

    def rule(k_r: np.ndarray, k_y: np.ndarray, h: float, atol: float) -> np.ndarray:
        calls.append(k_r.size)
        return _definition(k_r, k_y, h, atol=atol)

    rng = np.random.default_rng(4)
    k_r, k_y = rng.uniform(-1, 1, (2, 3 * wheel_cells.CHUNK))
    codes = wheel_cells.classify_cells(k_r, k_y, wheel_cells.stages(0.5, 0.1, rule))
    assert np.array_equal(codes, _definition(k_r, k_y, 0.5, atol=0.1))
    assert len(calls) >= 3 and max(calls) <= wheel_cells.CHUNK


def test_a_nan_pitch_ratio_is_critical_as_the_definition_says() -> None:
    # The fast path never sent a nan k_P to the definition (|nan| <= margin is false)
    # and kept the stable code it had worked out as if pitch were fine.
    kr, ky = np.array([0.5, -0.5, 0.5]), np.array([0.9, -0.02, 0.9])
    kp = np.array([np.nan, np.nan, np.inf])
    codes = classify(kr, ky, k_P=kp)
    assert np.array_equal(codes, _classify_tolerant(kr, ky, 1e-9, pitch=kp))
    assert codes.tolist()[:2] == [Region.CRITICAL, Region.CRITICAL]
    assert classify(0.5, 0.9, k_P=np.nan) == Region.CRITICAL
