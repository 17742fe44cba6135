"""What map marks (assess/markers.py): each marker's verdict is the verdict of its cell.

The raster (core.plane.rasterize, with the wheel's fast cell paths) is written apart
from the markers' point classification, so a marker drawn on a cell of another colour
would show here; the wheel chart's H axis is checked against I2 Ω worked out by hand.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from helpers import PITCH_UNSTABLE, PSIAKI, write

from ggstab.assess.analysis import analyze
from ggstab.assess.markers import points, wheel_axis
from ggstab.config import load_case
from ggstab.core.plane import Grid, rasterize
from ggstab.core.rigid.regions import REGIONS, Region

BODIES = {
    "psiaki.toml": PSIAKI,
    "pitchy.toml": PITCH_UNSTABLE,
    # Roll-yaw unstable without a wheel (k_Y < 0 < k_R region), stabilized by one.
    "spun.toml": '[spacecraft]\nname = "spun"\ninertia_kg_m2 = [150.0, 99.0, 102.0]\n',
}


@pytest.mark.parametrize("wheel_ratio", [0.0, 0.5, -0.3, 2.0])
def test_each_marker_has_the_verdict_of_the_cell_it_sits_on(
    tmp_path: Path, wheel_ratio: float
) -> None:
    analyses = [analyze(load_case(write(tmp_path, n, t))) for n, t in BODIES.items()]
    grid = Grid.square(2001)
    codes = rasterize(grid, wheel_ratio)
    marks = points(analyses, orientations=True, wheel_ratio=wheel_ratio)
    assert len(marks) == 6 * len(analyses)
    checked = 0
    for p in marks:
        cell = grid.cell_of(p.k_Y, p.k_R)
        assert cell is not None
        # A point within a cell of a boundary may sit on either side of it.
        near = codes[max(cell[0] - 1, 0) : cell[0] + 2, max(cell[1] - 1, 0) : cell[1] + 2].ravel()
        if len(set(near.tolist())) > 1:
            continue
        stable_cell = REGIONS[Region(int(codes[cell]))].stable
        assert p.stable == stable_cell, (p, wheel_ratio)
        checked += 1
    assert checked >= 3 * len(analyses)


def test_without_a_wheel_markers_are_each_bodys_own_verdict(tmp_path: Path) -> None:
    analyses = [analyze(load_case(write(tmp_path, n, t))) for n, t in BODIES.items()]
    marks = [p for p in points(analyses, orientations=False) if p.primary]
    assert [p.stable for p in marks] == [a.stable for a in analyses]
    assert [p.label for p in marks] == ["Psiaki", "pitchy", "spun"]


def test_wheel_axis_is_i2_times_the_orbit_rate(tmp_path: Path) -> None:
    text = PSIAKI + "[wheel]\nmomentum_N_m_s = 0.05\n"
    a = analyze(load_case(write(tmp_path, "w.toml", text)))
    omega = 2.0 * math.pi / (104.71975511965977 * 60.0)  # the config's period
    i2 = 110.0  # b2 on the orbit normal
    axis = wheel_axis(a)
    assert axis.scale == pytest.approx(i2 * omega, rel=1e-12)
    assert axis.configured == pytest.approx(0.05 / (i2 * omega), rel=1e-12)


def test_wheel_axis_without_an_orbit(tmp_path: Path) -> None:
    a = analyze(load_case(write(tmp_path, "p.toml", PITCH_UNSTABLE)))
    assert wheel_axis(a).scale is None
    assert wheel_axis(a).configured == 0.0
