"""The raster of the (k_Y, k_R) plane: exact areas, vertices and boundaries; goldens; cells."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import GOLDEN

from ggstab import Region, classify
from ggstab.core.plane import Grid, rasterize
from ggstab.core.rigid.conditions import conditions, discriminant_curve_k_R
from ggstab.core.rigid.geometry import (
    DEBRA_DELP_DIAGONAL_VERTEX,
    DEBRA_DELP_EDGE_VERTEX,
    boundary_curves,
)

# The Conventions of docs/theory.md: DeBra–Delp area ≈ 0.079465 (6 significant digits).
DEBRA_DELP_AREA = 0.079465


def region_area(grid: Grid, codes: np.ndarray, region: Region) -> float:
    dy, dr = grid.cell_width
    return float(np.count_nonzero(codes == region) * dy * dr)


def test_region_areas_match_exact_values() -> None:
    grid = Grid.square(2000)
    codes = rasterize(grid)
    # Counting cells errs by at most (perimeter x cell width): 3.5 * 1e-3 for the triangle.
    assert region_area(grid, codes, Region.LAGRANGE) == pytest.approx(0.5, abs=3.5e-3)
    assert region_area(grid, codes, Region.DEBRA_DELP) == pytest.approx(
        DEBRA_DELP_AREA, abs=2.5e-3
    )
    # A zoom on the sliver gives the area to the 6 digits docs/theory.md quotes: cells of
    # 5e-5 x 3e-4 along a 2.3-long boundary err by < 1e-4 (and cancel on average).
    zoom = Grid((-0.15, 0.0), (-1.0, 0.0), 3000, 3000)
    assert region_area(zoom, rasterize(zoom), Region.DEBRA_DELP) == pytest.approx(
        DEBRA_DELP_AREA, abs=2e-5
    )
    # Nothing outside the physical square is ever counted as stable.
    wide = Grid.square(300, (-1.5, 1.5), (-1.5, 1.5))
    wide_codes = rasterize(wide)
    outside = (np.abs(wide.k_y)[None, :] > 1) | (np.abs(wide.k_r)[:, None] > 1)
    assert np.all(wide_codes[outside] == Region.NONPHYSICAL)
    assert not np.any(wide_codes[~outside] == Region.NONPHYSICAL)


def test_debra_delp_vertices_are_where_the_boundaries_meet() -> None:
    v = DEBRA_DELP_DIAGONAL_VERTEX
    w = DEBRA_DELP_EDGE_VERTEX
    assert v == pytest.approx(-0.1458980337503155, abs=1e-15)  # (3√5 − 7)/2
    assert w == pytest.approx(-0.0505102572168219, abs=1e-15)  # √6 − 5/2
    # Diagonal vertex: pitch and discriminant conditions both vanish there.
    c = conditions(v, v)
    assert abs(float(c.pitch)) == 0.0 and abs(float(c.discriminant)) < 1e-14
    # Edge vertex: on k_R = -1 the discriminant vanishes.
    assert abs(float(conditions(-1.0, w).discriminant)) < 1e-14
    assert float(discriminant_curve_k_R(w)) == pytest.approx(-1.0, abs=1e-14)
    # Just inside each corner of the sliver is DeBra–Delp; just across each side is not.
    eps = 1e-4
    inside = [(v + 3 * eps, v - eps), (w + eps, -1 + eps), (-eps, -1 + eps), (-eps, -2 * eps)]
    for k_y, k_r in inside:
        assert classify(k_R=k_r, k_Y=k_y) == Region.DEBRA_DELP, (k_y, k_r)
    assert classify(k_R=v + eps, k_Y=v) != Region.DEBRA_DELP  # across the diagonal
    assert classify(k_R=-0.5, k_Y=eps) != Region.DEBRA_DELP  # across k_Y = 0
    assert classify(k_R=-1 + eps, k_Y=w - eps) != Region.DEBRA_DELP  # across the curve


def test_boundary_curves_are_exact_closed_forms() -> None:
    curves = {name: (x, y) for name, x, y in boundary_curves((-1, 1), (-1, 1))}
    assert set(curves) == {"pitch: k_R = k_Y", "b0 = 0: k_R = 0", "b0 = 0: k_Y = 0", "b1² = 4 b0"}
    x, y = curves["b1² = 4 b0"]
    ok = ~np.isnan(x)
    disc = conditions(y[ok], x[ok]).discriminant
    np.testing.assert_allclose(disc, 0.0, atol=1e-12)
    # The curve runs from the left edge to the bottom edge, touching k_R = 0 at k_Y = -1/3.
    assert x[ok][0] == -1.0 and y[ok][-1] == pytest.approx(-1.0, abs=1e-12)
    assert float(np.nanmax(y)) == pytest.approx(0.0, abs=1e-7)
    assert float(x[ok][np.argmax(y[ok])]) == pytest.approx(-1 / 3, abs=1e-3)
    # A zoom samples the curve inside the view only.
    zoom = {name: (x, y) for name, x, y in boundary_curves((-0.2, 0.02), (-1.0, 0.02))}
    zx, zy = zoom["b1² = 4 b0"]
    assert np.nanmin(zx) >= -0.2 and np.nanmax(zy) <= 0.02


@pytest.mark.parametrize(
    ("name", "grid"),
    [
        ("raster_full_32.txt", Grid.square(32)),
        ("raster_debra_delp_22x34.txt", Grid((-0.2, 0.02), (-1.0, 0.02), 22, 34)),
    ],
)
def test_golden_rasters(name: str, grid: Grid) -> None:
    golden = np.loadtxt(GOLDEN / name, dtype=np.int8, comments="#")
    np.testing.assert_array_equal(rasterize(grid), golden)


def test_raster_cell_lookup() -> None:
    grid = Grid((-1.0, 1.0), (0.0, 1.0), 4, 2)
    assert grid.cell_of(-1.0, 0.0) == (0, 0)
    assert grid.cell_of(0.99, 0.99) == (1, 3)
    assert grid.cell_of(1.0, 0.5) is None  # the upper edge belongs to no cell
    assert math.isclose(grid.cell_width[0], 0.5) and math.isclose(grid.cell_width[1], 0.5)
