"""Labels of map markers: apart from each other, off every marker, inside the axes."""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.text import Annotation

from ggstab.core.plane import Grid, rasterize
from ggstab.output.figures.labels import Label, place_labels
from ggstab.output.figures.region_map import Marker, Track, region_map

from .test_region_map import boom_track

GRID = Grid.square(41)

#: The shipped configs' names and points, roughly: a cluster near Psiaki, three
#: DeBra–Delp variants on one point, and designs near the frame.
SHIPPED = [
    Marker(0.947, 0.75, "Psiaki example", True),
    Marker(0.947, 0.75, "Psiaki body, e = 0.05", True),
    Marker(0.93, 0.675, "full-tensor example", True),
    Marker(0.92, 0.385, "6U with boom", True),
    Marker(-0.02, -0.5, "DeBra-Delp example", True),
    Marker(-0.02, -0.5, "DeBra-Delp with a yaw ring damper", False),
    Marker(-0.02, -0.5, "DeBra-Delp with a pitch wheel and a yaw ring damper", True),
    Marker(0.6, 0.0, "axisymmetric (critical) example", False),
    Marker(0.3, 0.6, "pitch-unstable example", False),
    Marker(0.5, -0.3, "roll-yaw divergent example", False),
    Marker(-0.3, -0.6, "roll-yaw oscillatory example", False),
    Marker(-0.25, 0.84, "Shuttle-like orbiter", False),
]

#: Eight spacecraft within 0.03 of each other: the labels cannot all touch their point.
CLUSTER = [
    Marker(0.5 + 0.01 * (i % 3), 0.25 + 0.01 * (i // 3), f"design variant {i}", True)
    for i in range(8)
]


def _draw(fig: Figure) -> Any:
    FigureCanvasAgg(fig)
    fig.canvas.draw()
    return fig.canvas.get_renderer()  # type: ignore[attr-defined]


def _labels(fig: Figure) -> list[Annotation]:
    names = {m.label for m in [*SHIPPED, *CLUSTER]}

    def name(text: str) -> str:
        return text.removesuffix(" (stable)").removesuffix(" (not stable)")

    return [
        t for t in fig.axes[0].texts if isinstance(t, Annotation) and name(t.get_text()) in names
    ]


def _boxes(fig: Figure, renderer: Any) -> list[Any]:
    # The drawn box of each label: its background patch, the text's padded rectangle.
    return [a.get_bbox_patch().get_window_extent(renderer) for a in _labels(fig)]


def _marker_discs(fig: Figure) -> list[tuple[float, float, float]]:
    discs = []
    for line in fig.axes[0].lines:
        if len(line.get_xdata()) == 1:
            x, y = line.get_transform().transform((line.get_xdata()[0], line.get_ydata()[0]))
            discs.append((float(x), float(y), line.get_markersize() / 2 * fig.dpi / 72))
    return discs


@pytest.mark.parametrize(
    "markers", [SHIPPED, CLUSTER, SHIPPED + CLUSTER], ids=["shipped", "cluster", "both"]
)
def test_labels_do_not_overlap_each_other_or_any_marker(markers: list[Marker]) -> None:
    fig = region_map(GRID, rasterize(GRID), markers=markers)
    renderer = _draw(fig)
    boxes = _boxes(fig, renderer)
    assert len(boxes) == len(markers)
    for a, b in itertools.combinations(boxes, 2):
        assert not a.overlaps(b), (a, b)
    for box in boxes:
        for x, y, r in _marker_discs(fig):
            # The disc's nearest point to the box lies outside it.
            nx, ny = np.clip(x, box.x0, box.x1), np.clip(y, box.y0, box.y1)
            assert np.hypot(nx - x, ny - y) >= r - 0.5
    frame = fig.axes[0].bbox
    for box in boxes:  # inside the axes: no label is cut by the frame
        assert frame.x0 <= box.x0 and box.x1 <= frame.x1
        assert frame.y0 <= box.y0 and box.y1 <= frame.y1


def test_clustered_labels_have_leader_lines_to_their_points() -> None:
    fig = region_map(GRID, rasterize(GRID), markers=CLUSTER)
    renderer = _draw(fig)
    labels = _labels(fig)
    led = [a for a in labels if a.arrow_patch is not None]
    assert len(led) >= 2  # eight labels cannot all touch their points
    for a in led:  # the leader goes to the labelled point
        assert a.xy in {(m.k_y, m.k_r) for m in CLUSTER}
    # A label without a leader touches its marker: its box is within the radius + 4 pt
    # (a diagonal candidate: its corner, √2 farther).
    reach = (9 / 2 + 1.2 / 2 + 4) * np.sqrt(2) * fig.dpi / 72
    for a in labels:
        if a.arrow_patch is None:
            box = a.get_bbox_patch().get_window_extent(renderer)
            x, y = fig.axes[0].transData.transform(a.xy)
            nx, ny = np.clip(x, box.x0, box.x1), np.clip(y, box.y0, box.y1)
            assert np.hypot(nx - x, ny - y) <= reach
    # A lone marker's label touches it: no leader line.
    alone = region_map(
        GRID, rasterize(GRID), markers=[Marker(0.3, 0.6, "pitch-unstable example", False)]
    )
    _draw(alone)
    assert [a.arrow_patch for a in _labels(alone)] == [None]


def test_labels_stay_off_the_region_names_and_prefer_free_space_to_a_cloud() -> None:
    rng = np.random.default_rng(1)
    cloud = Track(
        rng.normal(0.45, 0.08, 4000),
        rng.normal(0.3, 0.08, 4000),
        np.ones(4000, bool),
        "mc",
        curve=False,
    )
    fig = region_map(
        GRID, rasterize(GRID), markers=[Marker(0.45, 0.3, "in the cloud", True)], tracks=[cloud]
    )
    renderer = _draw(fig)
    names = [t for t in fig.axes[0].texts if t.get_text() == "Lagrange"]
    (label,) = [t for t in fig.axes[0].texts if t.get_text() == "in the cloud"]
    box = label.get_bbox_patch().get_window_extent(renderer)
    for name in names:
        assert not box.overlaps(name.get_window_extent(renderer))
    # The region's name moved off the cloud's centre to a spot with fewer cases.
    (name,) = names
    assert name.get_position() != (2 / 3, 1 / 3)


def test_place_labels_gives_offsets_in_points_independent_of_dpi() -> None:
    offsets = []
    for dpi in (72, 200):
        fig = Figure(figsize=(4, 3), dpi=dpi)
        ax = fig.add_subplot()
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        (a,) = place_labels(ax, [Label(0.5, 0.5, "a label", fontsize=8, radius_pt=4.5)])
        offsets.append(np.array(a.xyann))
    assert np.allclose(offsets[0], offsets[1], atol=0.5)


def test_spacecraft_on_one_point_with_different_verdicts_say_which_is_which() -> None:
    same = [m for m in SHIPPED if m.label.startswith("DeBra-Delp")]
    fig = region_map(GRID, rasterize(GRID), markers=[*same, SHIPPED[0]])
    texts = {t.get_text() for t in fig.axes[0].texts}
    assert "DeBra-Delp with a yaw ring damper (not stable)" in texts
    assert "DeBra-Delp example (stable)" in texts
    assert "Psiaki example" in texts  # alone on its point: no verdict added
    # The cross is drawn over the circles it shares a point with.
    lines = [ln for ln in fig.axes[0].lines if len(ln.get_xdata()) == 1]
    crosses = [ln.get_zorder() for ln in lines if ln.get_marker() == "X"]
    circles = [ln.get_zorder() for ln in lines if ln.get_marker() == "o"]
    assert min(crosses) > max(circles)


@pytest.mark.parametrize("markers", [[], SHIPPED], ids=["alone", "with-spacecraft"])
def test_a_curves_value_and_crossing_labels_cover_no_label_marker_or_case(
    markers: list[Marker],
) -> None:
    # The boom-length study over the shipped spacecraft (6U with boom sits on its curve).
    track = boom_track()
    fig = region_map(GRID, rasterize(GRID), markers=markers, tracks=[track])
    renderer = _draw(fig)
    ax = fig.axes[0]
    ours = [
        t
        for t in ax.texts
        if isinstance(t, Annotation) and t.get_text().startswith(("length ", "stable from "))
    ]
    assert len(ours) >= 5  # the crossing and at least four cases
    boxes = _boxes(fig, renderer) + [a.get_bbox_patch().get_window_extent(renderer) for a in ours]
    assert len(boxes) == len(markers) + len(ours)
    for a, b in itertools.combinations(boxes, 2):
        assert not a.overlaps(b), (a, b)
    (cases,) = [c for c in ax.collections if len(c.get_offsets()) == len(track.k_y)]
    discs = _marker_discs(fig) + [
        (float(x), float(y), 2.35 * fig.dpi / 72)
        for x, y in ax.transData.transform(cases.get_offsets())
    ]
    assert len(discs) == len(markers) + 1 + len(track.k_y)  # spacecraft, star, cases
    for box in boxes:
        for x, y, r in discs:
            nx, ny = np.clip(x, box.x0, box.x1), np.clip(y, box.y0, box.y1)
            assert np.hypot(nx - x, ny - y) >= r - 0.5
        frame = ax.bbox
        assert frame.x0 <= box.x0 and box.x1 <= frame.x1
        assert frame.y0 <= box.y0 and box.y1 <= frame.y1
