"""The wheel classifier's fast paths give the definition's codes.

References: ``wheel_conditions`` (the u, v form of the conditions, not the scaled
polynomials the fast paths use) and the term-by-term definition ``_definition``,
on grids built to put cells exactly on every kind of boundary.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ggstab import Region
from ggstab.core.gyrostat import wheel_cells, wheel_tiles
from ggstab.core.gyrostat.wheel import _definition, classify_wheel, wheel_conditions
from ggstab.core.plane import Grid


def _scaled(kr, ky, h):  # type: ignore[no-untyped-def]
    """Â, Ĉ, b̂1, Δ̂ from wheel_conditions and the scale factors."""
    c = wheel_conditions(kr, ky, h)
    w, w2 = 1.0 - kr, 1.0 - ky
    return (
        4.0 * w * c.roll_stiffness,
        w2 * c.yaw_stiffness,
        w * w2 * c.b1,
        (w * w2) ** 2 * c.discriminant,
    )


def test_enclosures_of_points_are_the_scaled_conditions() -> None:
    rng = np.random.default_rng(1)
    kr, ky = rng.uniform(-0.999, 0.999, (2, 5000))
    h = rng.uniform(-4.0, 4.0)
    e = wheel_tiles.enclosures(kr, kr, ky, ky, h)
    for name, ref in zip(("roll", "yaw", "b1", "disc"), _scaled(kr, ky, h), strict=True):
        scale = 1.0 + np.abs(ref)
        assert np.all(np.abs(e[name].lo - ref) <= 1e-12 * scale), name
        assert np.all(np.abs(e[name].hi - ref) <= 1e-12 * scale), name
    assert np.allclose(e["pitch"].lo, ky - kr, rtol=0, atol=1e-15)


@settings(max_examples=60, deadline=None)
@given(
    corner=st.tuples(st.floats(-0.999, 0.95), st.floats(-0.999, 0.95)),
    size=st.tuples(st.floats(1e-4, 0.3), st.floats(1e-4, 0.3)),
    h=st.floats(-5.0, 5.0),
)
def test_enclosures_contain_the_conditions_over_the_box(corner, size, h) -> None:  # type: ignore[no-untyped-def]
    r0, y0 = corner
    r1, y1 = min(r0 + size[0], 0.9999), min(y0 + size[1], 0.9999)
    e = wheel_tiles.enclosures(np.array(r0), np.array(r1), np.array(y0), np.array(y1), h)
    rng = np.random.default_rng(0)
    kr = np.concatenate([[r0, r0, r1, r1], rng.uniform(r0, r1, 400)])
    ky = np.concatenate([[y0, y1, y0, y1], rng.uniform(y0, y1, 400)])
    values = dict(zip(("roll", "yaw", "b1", "disc"), _scaled(kr, ky, h), strict=True))
    values["pitch"] = ky - kr
    for name, v in values.items():
        tol = 1e-12 * (1.0 + np.max(np.abs(v)))
        assert np.all(v >= e[name].lo - tol), name
        assert np.all(v <= e[name].hi + tol), name


def _disc_roots(kr_rows: np.ndarray, h: float) -> np.ndarray:
    """Real k_Y in (−1, 1) where Δ̂ = 0 or b̂1 = 0, for each k_R row (float64 roots)."""
    from numpy.polynomial import Polynomial as P

    out = []
    y = P([0.0, 1.0])
    for kr in kr_rows:
        a = h + y * (4.0 - (4.0 + h) * kr)
        c = h + kr * (1.0 - (1.0 + h) * y)
        b1 = (1.0 - kr) * ((1.0 + 3.0 * y) * (1.0 - y) - 3.0 * y * c) + a * c
        disc = b1 * b1 - 4.0 * (1.0 - kr) * (1.0 - y) * a * c
        for poly in (b1, disc):
            r = poly.roots()
            r = r.real[(np.abs(r.imag) < 1e-9) & (np.abs(r.real) < 1.0)]
            out.extend(r)
    return np.asarray(out)


@pytest.mark.parametrize("h", [0.5, -1.5, 0.05, 3.0, -0.3])
def test_grid_cells_on_every_boundary(h: float) -> None:
    # Rows and columns that put cells on A = 0, C = 0, b1 = 0, Δ = 0 and pitch = 0,
    # and one float64 step either side.
    rng = np.random.default_rng(3)
    rows = np.sort(rng.uniform(-0.99, 0.99, 90))
    with np.errstate(divide="ignore", invalid="ignore"):
        on_a = -h / (4.0 - (4.0 + h) * rows)  # the k_Y of Â = 0 in each row
    cols = np.concatenate([on_a, _disc_roots(rows[::6], h), rows[::3]])
    cols = cols[np.isfinite(cols) & (np.abs(cols) < 1.0)]
    cols = np.concatenate([cols, np.nextafter(cols, 2.0), np.nextafter(cols, -2.0)])
    cols = np.concatenate([cols, np.linspace(-1.0, 1.0, 257)])
    with np.errstate(divide="ignore", invalid="ignore"):
        on_c = -h / (1.0 - (1.0 + h) * cols[:60])  # the k_R of Ĉ = 0 in those columns
    rows = np.concatenate([rows, np.nextafter(rows, 2.0), on_c])
    rows = rows[np.isfinite(rows) & (np.abs(rows) < 1.0)]
    kr, ky = rows[:, None], cols[None, :]
    assert kr.size * ky.size >= 1 << 16  # the grid path
    codes = classify_wheel(kr, ky, h)
    assert np.array_equal(codes, _definition(kr, ky, h))
    assert np.count_nonzero(codes == Region.CRITICAL) > 200


@pytest.mark.parametrize("h", [0.5, -1.5, 1e-7, 25.0, -4.0])
def test_grid_path_on_a_fine_map(h: float) -> None:
    grid = Grid.square(1501)
    kr, ky = grid.k_r[:, None], grid.k_y[None, :]
    assert np.array_equal(classify_wheel(kr, ky, h), _definition(kr, ky, h))


def test_grid_path_with_shuffled_nonphysical_and_nan_vectors() -> None:
    rng = np.random.default_rng(5)
    rows = rng.permutation(np.linspace(-1.3, 1.3, 400))
    cols = rng.permutation(
        np.concatenate([np.linspace(-1.0, 1.0, 300), [np.nan, np.inf, -1.0, 1.0]])
    )
    rows[7] = np.nan
    kr, ky = rows[:, None], cols[None, :]
    for h in (0.5, -2.0):
        codes = classify_wheel(kr, ky, h)
        assert np.array_equal(codes, _definition(kr, ky, h))
        assert np.all(codes[7] == Region.NONPHYSICAL)


@settings(max_examples=20, deadline=None)
@given(
    lo=st.tuples(st.floats(-1.1, 0.5), st.floats(-1.1, 0.5)),
    span=st.tuples(st.floats(0.01, 0.8), st.floats(0.01, 0.8)),
    h=st.floats(-6.0, 6.0) | st.sampled_from([0.0, 1e-9, -1e-9]),
)
def test_grid_path_equals_the_definition_on_any_window(lo, span, h) -> None:  # type: ignore[no-untyped-def]
    grid = Grid.square(300, (lo[1], lo[1] + span[1]), (lo[0], lo[0] + span[0]))
    kr, ky = grid.k_r[:, None], grid.k_y[None, :]
    assert np.array_equal(classify_wheel(kr, ky, h), _definition(kr, ky, h))


def test_cell_path_near_the_discriminant_and_b1_zeros() -> None:
    rng = np.random.default_rng(8)
    h = 0.7
    rows = rng.uniform(-0.99, 0.99, 400)
    ky = []
    kr = []
    for r in rows:
        roots = _disc_roots(np.array([r]), h)
        for y in roots:
            for step in (0.0, 1e-12, -1e-12, 1e-9, -1e-9, 1e-7, -1e-7):
                kr.append(r)
                ky.append(y + step)
    k_r, k_y = np.array(kr), np.array(ky)
    codes = classify_wheel(k_r, k_y, h)
    assert np.array_equal(codes, _definition(k_r, k_y, h))
    assert np.count_nonzero(codes == Region.CRITICAL) > 50


def test_threaded_cell_path_and_huge_wheels() -> None:
    rng = np.random.default_rng(9)
    n = wheel_cells._THREADED + 1000
    k_r, k_y = rng.uniform(-1.05, 1.05, (2, n))
    codes = classify_wheel(k_r, k_y, 0.8)
    assert np.array_equal(codes, _definition(k_r, k_y, 0.8))
    small = slice(0, 20000)
    for h in (1e31, -1e200):  # past float32 (stage 1 skipped), and float64's squares
        assert np.array_equal(
            classify_wheel(k_r[small], k_y[small], h), _definition(k_r[small], k_y[small], h)
        )


@pytest.mark.parametrize(
    ("unit", "dtype"), [(wheel_cells.UNIT_32, np.float32), (wheel_cells.UNIT_64, np.float64)]
)
def test_each_stage_alone_is_right_where_it_claims_a_proof(unit: float, dtype: type) -> None:
    rng = np.random.default_rng(12)
    n = 200_000
    k_r, k_y = rng.uniform(-0.999, 0.999, (2, n))
    h = 1.3
    with np.errstate(divide="ignore"):
        k_y[: n // 4] = -h / (4.0 - (4.0 + h) * k_r[: n // 4]) + rng.normal(0, 1e-6, n // 4)
    k_y = np.clip(k_y, -0.999, 0.999)
    bands = wheel_cells.bands(h, 1e-9, unit, 2.0)
    codes = np.empty(n, dtype=np.int8)
    floats = [np.empty(n, dtype=dtype) for _ in range(4)]
    bools = [np.empty(n, dtype=np.bool_) for _ in range(4)]
    proven = wheel_cells.decide(
        codes, k_r.astype(dtype), k_y.astype(dtype), h, bands, floats, bools
    )
    reference = _definition(k_r, k_y, h)
    assert np.array_equal(codes[proven], reference[proven])
    # Bands are round-off sized: nearly every cell off the A = 0 line is proven.
    assert np.mean(proven[n // 4 :]) > 0.97


def _critical_zero(condition: str, h: float) -> tuple[float, float, float]:
    """A row k_R, a zero k_Y of the condition in it where the cell is critical, the slope."""
    ys = np.linspace(-0.99, 0.99, 4001)
    for r in np.linspace(-0.95, 0.95, 39):

        def f(y, r=r):  # type: ignore[no-untyped-def]
            return np.asarray(getattr(wheel_conditions(r, y, h), condition))

        v = f(ys)
        for i in np.flatnonzero(np.sign(v[:-1]) * np.sign(v[1:]) < 0):
            lo, hi = ys[i], ys[i + 1]
            for _ in range(100):  # bisect to the zero
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if np.sign(f(mid)) == np.sign(f(lo)) else (lo, mid)
            if _definition(r, hi, h) == Region.CRITICAL:
                return float(r), float(hi), float((f(hi + 1e-7) - f(hi - 1e-7)) / 2e-7)
    raise AssertionError(f"no critical zero of {condition}")


@pytest.mark.parametrize("condition", ["roll_stiffness", "yaw_stiffness", "discriminant"])
def test_a_tile_straddling_the_critical_band_edge(condition: str) -> None:
    # One tile whose cells have a condition from 0.2 to 3 atol: some critical, some
    # not, none on the zero itself. Only the band (not the zero) separates them.
    h, atol = 0.9, 1e-9
    r, zero, slope = _critical_zero(condition, h)
    special = zero + np.linspace(0.2, 3.0, wheel_tiles.TILE_COLS) * atol / slope
    cols = np.concatenate([special, np.linspace(-0.99, 0.99, 2048)])
    rows = np.concatenate([np.full(wheel_tiles.TILE_ROWS, r), np.linspace(-0.99, 0.99, 32)])
    kr, ky = rows[:, None], cols[None, :]
    codes = classify_wheel(kr, ky, h)
    assert np.array_equal(codes, _definition(kr, ky, h))
    tile = codes[: wheel_tiles.TILE_ROWS, : wheel_tiles.TILE_COLS]
    assert (tile == Region.CRITICAL).any() and (tile != Region.CRITICAL).any()


def test_cell_path_across_the_pitch_band() -> None:
    rng = np.random.default_rng(13)
    k_y = rng.uniform(-0.9, 0.9, 20000)
    k_r = k_y - np.linspace(-3e-9, 3e-9, 20000)  # k_Y − k_R from −3 atol to 3 atol
    codes = classify_wheel(k_r, k_y, 0.4)
    assert np.array_equal(codes, _definition(k_r, k_y, 0.4))
    assert (codes == Region.CRITICAL).sum() > 1000


@pytest.mark.parametrize("h", [1e35, -1e200, np.inf, np.nan, 5e-324])
def test_extreme_wheels_give_the_definitions_codes_without_warnings(h: float) -> None:
    # pytest turns warnings into errors: an overflow inside a fast path would fail.
    grid = Grid.square(300, (-1.2, 1.2), (-1.2, 1.2))
    kr, ky = grid.k_r[:, None], grid.k_y[None, :]
    with np.errstate(all="ignore"):
        reference = _definition(kr, ky, h)
    assert np.array_equal(classify_wheel(kr, ky, h), reference)
    full = np.broadcast_arrays(kr, ky)
    assert np.array_equal(classify_wheel(full[0].copy(), full[1].copy(), h), reference)


def test_a_wide_grid_strip_is_split_into_blocks(monkeypatch: pytest.MonkeyPatch) -> None:
    # Two rows by 600 000 columns: each block handed to the cell path stays within
    # CHUNK cells (its work buffers are a block's size).
    sizes: list[int] = []
    inner = wheel_tiles.classify_block

    def spy(block, sb):  # type: ignore[no-untyped-def]
        sizes.append(block[0].size)
        return inner(block, sb)

    monkeypatch.setattr(wheel_tiles, "classify_block", spy)
    kr = np.array([[0.3], [0.31]])
    ky = np.linspace(-1.0, 1.0, 600_000)[None, :]
    codes = classify_wheel(kr, ky, 0.5, atol=0.05)
    assert np.array_equal(codes, _definition(kr, ky, 0.5, atol=0.05))
    assert len(sizes) > 1 and max(sizes) <= wheel_cells.CHUNK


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
    assert fast[31, 31] == reference[31, 31] == 6  # the tile's bound said 8
    assert np.array_equal(fast, reference)


def test_a_wheel_the_fast_paths_cannot_bound_goes_straight_to_the_definition(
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


def test_cells_left_to_the_definition_are_resolved_block_by_block() -> None:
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
