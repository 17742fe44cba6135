"""The k-plane map of ``ggstab map``, read from the Figure's artists (not its pixels)."""

from __future__ import annotations

from matplotlib.figure import Figure

from ggstab.core.plane import Grid, rasterize
from ggstab.output.figures.region_map import region_map


def _footnote(fig: Figure) -> str:
    (text,) = fig.texts
    return str(text.get_text())


def test_the_wheel_map_footnote_cites_the_docs_page() -> None:
    grid = Grid.square(21)
    fig = region_map(grid, rasterize(grid, 0.5), wheel_ratio=0.5)
    note = _footnote(fig)
    assert "b1² > 4 b0" in note  # the wheel's conditions, not the rigid body's
    assert "(docs: commands/map)" in note
    assert "README" not in note


def test_the_rigid_map_footnote_states_the_convention() -> None:
    grid = Grid.square(21)
    note = _footnote(region_map(grid, rasterize(grid)))
    assert "k_R = (I2 − I1)/I3" in note and "README" not in note
