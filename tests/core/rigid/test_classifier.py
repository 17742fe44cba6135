"""The classifier's fast path must agree with its term-by-term definition everywhere."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import ggstab.core.rigid.classifier as classifier
from ggstab.core.gyrostat.wheel import _definition, classify_wheel
from ggstab.core.rigid.classifier import (
    CRITICAL_ATOL,
    _classify_tolerant,
    classify,
    classify_grid,
)
from ggstab.core.rigid.conditions import discriminant_curve_k_R
from ggstab.core.rigid.geometry import DEBRA_DELP_DIAGONAL_VERTEX, DEBRA_DELP_EDGE_VERTEX
from ggstab.core.rigid.regions import Region


def reference(k_r: np.ndarray, k_y: np.ndarray, atol: float = CRITICAL_ATOL) -> np.ndarray:
    kr, ky = np.broadcast_arrays(np.asarray(k_r, float), np.asarray(k_y, float))
    with np.errstate(invalid="ignore", over="ignore"):
        return _classify_tolerant(kr.reshape(-1), ky.reshape(-1), atol).reshape(kr.shape)


def boundary_points() -> tuple[np.ndarray, np.ndarray]:
    """Points on, and a hair (below, at and above atol) off, every boundary."""
    t = np.linspace(-1.0, 1.0, 401)
    ky_curve = np.linspace(-1.0, DEBRA_DELP_EDGE_VERTEX, 401)
    on = [
        (t, t),  # diagonal
        (np.zeros_like(t), t),
        (t, np.zeros_like(t)),  # axes
        (discriminant_curve_k_R(ky_curve), ky_curve),  # discriminant
        (
            np.array([DEBRA_DELP_DIAGONAL_VERTEX, -1.0, 0.0, 0.0, 1.0, -1 / 3]),
            np.array(
                [DEBRA_DELP_DIAGONAL_VERTEX, DEBRA_DELP_EDGE_VERTEX, 0.0, -1.0, 0.25, -1 / 3]
            ),
        ),
    ]
    kr = np.concatenate([p[0] for p in on])
    ky = np.concatenate([p[1] for p in on])
    # Offsets at the critical band (atol) and at the fast path's float32 margins.
    scales = np.array([0.0, 0.5, 1.0, 1.5]) * CRITICAL_ATOL
    scales = np.concatenate([scales, [1e-7, 3e-7, 1e-6, 2e-6, 5e-6, 2e-5, 1e-4, 3e-4, 1e-3]])
    offsets = np.concatenate([scales, -scales])[:, None]
    return (kr + offsets).reshape(-1), np.broadcast_to(ky, offsets.shape[:1] + ky.shape).reshape(
        -1
    )


def test_fast_path_matches_definition_on_and_near_boundaries() -> None:
    kr, ky = boundary_points()
    for dk_r, dk_y in (
        (0.0, 0.0),
        (0.0, 0.7e-9),
        (0.0, -2e-9),
        (3e-9, 0.0),
        (0.0, 1e-6),
        (-4e-6, 0.0),
        (2e-5, -1e-5),
    ):
        np.testing.assert_array_equal(
            classify(kr + dk_r, ky + dk_y), reference(kr + dk_r, ky + dk_y)
        )


def test_fast_path_matches_definition_on_random_and_special_values() -> None:
    rng = np.random.default_rng(7)
    kr = rng.uniform(-1.3, 1.3, 200_000)
    ky = rng.uniform(-1.3, 1.3, 200_000)
    np.testing.assert_array_equal(classify(kr, ky), reference(kr, ky))
    special = np.array([np.nan, np.inf, -np.inf, 1.0, -1.0, 1 + 2e-9, 0.0])
    sr, sy = np.meshgrid(special, special)
    codes = classify(sr, sy)
    np.testing.assert_array_equal(codes, reference(sr, sy))
    assert np.all(codes[~(np.isfinite(sr) & np.isfinite(sy))] == Region.NONPHYSICAL)


@given(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0), st.sampled_from([0.0, 1e-12, 1e-9, 1e-6, 1e-3]))
def test_fast_path_matches_definition_for_any_atol(k_r: float, k_y: float, atol: float) -> None:
    assert classify(k_r, k_y, atol=atol) == reference(np.array(k_r), np.array(k_y), atol)


def test_broadcast_grid_equals_materialized_grid() -> None:
    k_r = np.linspace(-1, 1, 301)
    k_y = np.linspace(-1, 1, 257)
    full_r, full_y = np.meshgrid(k_r, k_y, indexing="ij")
    np.testing.assert_array_equal(classify(k_r[:, None], k_y[None, :]), classify(full_r, full_y))
    # Rows longer than a chunk, and a leading axis of one.
    long_y = np.linspace(-1, 1, 600_000)  # rows longer than a block (2**19 cells)
    np.testing.assert_array_equal(
        classify(np.array([[0.3], [-0.5]]), long_y[None, :]),
        reference(np.array([[0.3], [-0.5]]), long_y[None, :]),
    )


@given(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0), st.floats(-1.0, 1.0))
def test_fast_path_matches_definition_with_k_p(k_r: float, k_y: float, k_p: float) -> None:
    got = classify(k_r, k_y, k_P=k_p)
    with np.errstate(invalid="ignore"):
        want = _classify_tolerant(
            np.array([k_r]), np.array([k_y]), CRITICAL_ATOL, pitch=np.array([k_p])
        )
    assert got == want[0]


def test_threaded_path_matches_single_block(monkeypatch) -> None:
    import ggstab.core.rigid.classifier as classifier

    rng = np.random.default_rng(11)
    kr = rng.uniform(-1.05, 1.05, 3_000_000)
    ky = rng.uniform(-1.05, 1.05, 3_000_000)
    threaded = classify(kr, ky)
    monkeypatch.setattr(classifier, "_THREADED", 1 << 40)
    np.testing.assert_array_equal(threaded, classify(kr, ky))
    np.testing.assert_array_equal(threaded[:200_000], reference(kr[:200_000], ky[:200_000]))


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
def test_both_classifiers_keep_empty_inputs_of_any_shape(shape: tuple[int, ...]) -> None:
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


def test_a_nan_pitch_ratio_is_critical_as_the_definition_says() -> None:
    # The fast path never sent a nan k_P to the definition (|nan| <= margin is false)
    # and kept the stable code it had worked out as if pitch were fine.
    kr, ky = np.array([0.5, -0.5, 0.5]), np.array([0.9, -0.02, 0.9])
    kp = np.array([np.nan, np.nan, np.inf])
    codes = classify(kr, ky, k_P=kp)
    assert np.array_equal(codes, _classify_tolerant(kr, ky, 1e-9, pitch=kp))
    assert codes.tolist()[:2] == [Region.CRITICAL, Region.CRITICAL]
    assert classify(0.5, 0.9, k_P=np.nan) == Region.CRITICAL


def test_classify_accepts_any_shape_by_keyword() -> None:
    k_r = np.linspace(-0.9, 0.9, 24).reshape(2, 3, 4)
    codes = classify(k_R=k_r, k_Y=0.5)
    assert codes.shape == (2, 3, 4) and codes.dtype == np.int8
    np.testing.assert_array_equal(codes.reshape(-1), classify(k_r.reshape(-1), 0.5))


# --- classify_grid: runs between closed-form windows, cell for cell the definition ---

#: Grids whose rows cross every boundary, touch the discriminant curve (its double
#: roots at k_R = 0 and k_R = 1), lie beyond the square (k_R = -3, where b1 and the
#: discriminant lose a degree), are far too wide for float32, or are zoomed to a few
#: critical bands.
GRID_CASES = [
    ((-1.0, 1.0), (-1.0, 1.0), 257, 256),
    ((-1.0, 1.0), (-1.0, 1.0), 1025, 1024),  # odd: a column at k_Y = 0 exactly
    ((-1.5, 1.5), (-1.5, 1.5), 300, 301),
    ((-6.0, 1.0), (-3.5, -2.5), 512, 513),
    ((-1e6, 1e6), (-1e6, 1e6), 400, 300),
    ((-1e-6, 1e-6), (-1e-6, 1e-6), 400, 400),
    ((-1.0, 1.0), (-1e-7, 1e-7), 512, 256),
    ((-1.0, 1.0), (1.0 - 1e-7, 1.0 + 1e-7), 512, 256),
    ((0.99, 1.01), (0.99, 1.01), 400, 400),
    ((-0.2, 0.02), (-1.0, 0.02), 700, 300),
    ((-1.0 - 1e-8, -1.0 + 1e-8), (-1.0 - 1e-8, 1.0 + 1e-8), 600, 600),
]


@pytest.mark.parametrize(("k_y_range", "k_r_range", "n_y", "n_r"), GRID_CASES)
def test_grid_equals_the_definition_cell_for_cell(
    k_y_range: tuple[float, float], k_r_range: tuple[float, float], n_y: int, n_r: int
) -> None:
    k_y = np.linspace(*k_y_range, n_y)
    k_r = np.linspace(*k_r_range, n_r)
    codes = classify_grid(k_r, k_y)
    np.testing.assert_array_equal(codes, reference(k_r[:, None], k_y[None, :]))
    np.testing.assert_array_equal(codes, classify(k_r[:, None], k_y[None, :]))


def test_grid_on_the_boundaries_themselves() -> None:
    # Columns exactly on k_Y = 0, ±atol, the square's edges (widened by atol) and a
    # hair beyond; rows on the same values, so the diagonal k_Y = k_R is hit exactly.
    a = CRITICAL_ATOL
    special = [0.0, a, -a, 2 * a, 1.0, -1.0, 1.0 + a, -1.0 - a, 1.0 + 2 * a, 0.5, 0.25]
    k_y = np.unique(np.concatenate([np.linspace(-1.0, 1.0, 1001), special]))
    k_r = np.concatenate([k_y[::7], special, discriminant_curve_k_R(k_y[k_y < -0.1][::40])])
    codes = classify_grid(k_r, k_y)
    np.testing.assert_array_equal(codes, reference(k_r[:, None], k_y[None, :]))
    assert (codes == Region.CRITICAL).sum() > 1000  # the boundaries were on the grid


@given(
    st.floats(-1.3, 1.3),
    st.floats(1e-6, 2.6),
    st.floats(-1.3, 1.3),
    st.floats(1e-6, 2.6),
    st.integers(256, 700),
    st.sampled_from([0.0, 1e-12, 1e-9, 1e-6, 1e-3]),
)
def test_grid_equals_the_definition_on_any_grid(
    y0: float, y_span: float, r0: float, r_span: float, n: int, atol: float
) -> None:
    k_y = y0 + np.linspace(0.0, y_span, n)
    k_r = r0 + np.linspace(0.0, r_span, 300)
    np.testing.assert_array_equal(
        classify_grid(k_r, k_y, atol=atol), reference(k_r[:, None], k_y[None, :], atol)
    )


def test_grid_of_unordered_or_nan_values_still_equals_the_definition(monkeypatch) -> None:
    monkeypatch.setattr(classifier, "_GRID_MIN", 1)  # the runs even on a small grid
    k_y = np.linspace(-1.0, 1.0, 64)
    k_r = np.linspace(-1.0, 1.0, 48)
    k_r[[3, 30]] = np.nan, -3.0
    np.testing.assert_array_equal(classify_grid(k_r, k_y), reference(k_r[:, None], k_y))
    shuffled = np.random.default_rng(5).permutation(k_y)
    np.testing.assert_array_equal(
        classify_grid(k_r, shuffled), reference(k_r[:, None], shuffled[None, :])
    )
