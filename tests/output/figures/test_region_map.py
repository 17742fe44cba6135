"""The k-plane map of ``ggstab map``, read from the Figure's artists (not its pixels)."""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import PathCollection
from matplotlib.figure import Figure

from ggstab.config.overlay import SweepCrossing
from ggstab.core.plane import Grid, rasterize
from ggstab.output.figures.region_map import (
    CURVE_LABEL_GAP_PT,
    CURVE_LABELS,
    Marker,
    Track,
    crossing_point,
    parameter_name,
    region_map,
    spread_cases,
    sweep_style,
)

GRID = Grid.square(41)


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


def _rendered(fig: Figure) -> Any:
    # The Agg canvas lays the figure out as a PNG would; extents are then in pixels.
    FigureCanvasAgg(fig)
    fig.canvas.draw()
    return fig.canvas.get_renderer()  # type: ignore[attr-defined]


def _track(name: str, k_y: Any, k_r: Any, curve: bool) -> Track:
    k_y, k_r = np.asarray(k_y, float), np.asarray(k_r, float)
    stable = (k_y > k_r) & (k_r > 0)
    return Track(k_y, k_r, stable, name, curve=curve)


@pytest.fixture(scope="module")
def sweeps() -> list[Track]:
    rng = np.random.default_rng(5)
    boom = np.linspace(-0.4, 1.0, 40)
    return [
        _track("boom length study", boom, np.full_like(boom, 0.39), curve=True),
        _track(
            "inertia uncertainty, 5 % 1-sigma (a long name a legend must not cut)",
            rng.normal(0.45, 0.1, 3000),
            rng.normal(0.4, 0.1, 3000),
            curve=False,
        ),
        _track(
            "deployment errors and 5 % inertia, simulated",
            rng.normal(0.6, 0.03, 300),
            rng.normal(0.39, 0.03, 300),
            curve=False,
        ),
        _track("a second curve", boom, boom / 3, curve=True),
    ]


def _scatters(fig: Figure) -> list[PathCollection]:
    return [c for c in fig.axes[0].collections if isinstance(c, PathCollection)]


def test_each_sweep_has_its_own_colour_and_marker(sweeps: list[Track]) -> None:
    fig = region_map(GRID, rasterize(GRID), tracks=sweeps)
    drawn = _scatters(fig)
    assert len(drawn) == len(sweeps)
    colours = {tuple(np.round(c.get_edgecolor()[0], 3)) for c in drawn}
    shapes = {c.get_paths()[0].vertices.tobytes() for c in drawn}
    assert len(colours) == len(sweeps) and len(shapes) == len(sweeps)
    # Within a sweep, stable cases are hollow (white) and the others filled.
    for c, t in zip(drawn, sweeps, strict=True):
        faces = c.get_facecolor()[:, :3]
        assert np.all(faces[t.stable] == 1.0)
        assert not np.any(np.all(faces[~t.stable] == 1.0, axis=1))
    assert len({sweep_style(i) for i in range(30)}) == 30


def test_every_sweep_has_a_legend_entry_with_its_whole_name_inside_the_figure(
    sweeps: list[Track],
) -> None:
    fig = region_map(GRID, rasterize(GRID), tracks=sweeps)
    renderer = _rendered(fig)
    (legend,) = fig.legends
    frame = fig.bbox
    texts = {t.get_text().replace("\n", " "): t for t in legend.get_texts()}
    for t in sweeps:
        share = f"{100 * t.stable.sum() / len(t.k_y):.0f} % of {len(t.k_y)} stable"
        entry = texts[f"{t.label}: {share}"]  # the full name, not cut with an ellipsis
        box = entry.get_window_extent(renderer)
        assert frame.x0 <= box.x0 and box.x1 <= frame.x1, t.label
        assert frame.y0 <= box.y0 and box.y1 <= frame.y1, t.label


def test_a_monte_carlo_cloud_lies_over_every_curve(sweeps: list[Track]) -> None:
    fig = region_map(GRID, rasterize(GRID), tracks=sweeps)
    ax = fig.axes[0]
    clouds = [c for c, t in zip(_scatters(fig), sweeps, strict=True) if not t.curve]
    curves = [c for c, t in zip(_scatters(fig), sweeps, strict=True) if t.curve]
    curve_lines = [line for line in ax.lines if len(line.get_xdata()) > 1]
    below = [a.get_zorder() for a in [*curves, *curve_lines]]
    assert clouds and below
    assert min(c.get_zorder() for c in clouds) > max(below)
    # Translucent but present: a dense cloud lets the region colours through.
    assert all(0.3 <= (c.get_alpha() or 1.0) <= 0.9 for c in clouds)


def _marker_lines(fig: Figure) -> list[Any]:
    return [line for line in fig.axes[0].lines if len(line.get_xdata()) == 1]


def test_markers_on_the_frame_are_drawn_whole_inside_the_figure() -> None:
    # Boom designs sit near k_Y = 1; a corner and an edge, as far out as a body goes.
    on_frame = [
        Marker(1.0, 0.385, "boom at the edge", True),
        Marker(0.999, -1.0, "corner", False),
        Marker(-1.0, 1.0, "other corner", False, primary=False),
    ]
    boom = np.linspace(0.5, 1.0, 6)
    curve = _track("boom", boom, np.full_like(boom, 0.385), curve=True)
    fig = region_map(GRID, rasterize(GRID), markers=on_frame, tracks=[curve])
    _rendered(fig)
    frame = fig.bbox
    lines = _marker_lines(fig)
    assert len(lines) == len(on_frame)
    for line in lines:
        assert not line.get_clip_on()  # the frame does not cut it in half
        x, y = line.get_transform().transform((line.get_xdata()[0], line.get_ydata()[0]))
        radius = line.get_markersize() / 2 * fig.dpi / 72
        assert frame.x0 < x - radius and x + radius < frame.x1
        assert frame.y0 < y - radius and y + radius < frame.y1
    (dots,) = _scatters(fig)
    assert not dots.get_clip_on()
    assert np.isclose(dots.get_offsets()[:, 0].max(), 1.0)  # the last case is drawn


def test_a_zoom_draws_no_marker_outside_its_view() -> None:
    zoom = Grid.square(21, (0.5, 0.9), (0.2, 0.6))
    outside = [Marker(0.95, 0.75, "out", True), Marker(0.7, 0.4, "in", True)]
    boom = np.linspace(0.0, 1.0, 11)
    curve = _track("boom", boom, np.full_like(boom, 0.385), curve=True)
    fig = region_map(zoom, rasterize(zoom), markers=outside, tracks=[curve])
    assert [(line.get_xdata()[0], line.get_ydata()[0]) for line in _marker_lines(fig)] == [
        (0.7, 0.4)
    ]
    (dots,) = _scatters(fig)
    assert np.all((dots.get_offsets()[:, 0] >= 0.5) & (dots.get_offsets()[:, 0] <= 0.9))
    # The curve itself is whole, and clipped to the view as before.
    (line,) = [ln for ln in fig.axes[0].lines if np.array_equal(ln.get_xdata(), boom)]
    assert line.get_clip_on()


def _display(fig: Figure, line: Any) -> tuple[float, float]:
    x, y = line.get_transform().transform((line.get_xdata()[0], line.get_ydata()[0]))
    return float(x), float(y)


@pytest.mark.parametrize(
    ("k_y_range", "k_r_range"), [((-0.2, 0.02), (-1.0, 0.02)), ((-1.0, 1.0), (0.3, 0.4))]
)
def test_the_not_to_scale_note_covers_no_marker(
    k_y_range: tuple[float, float], k_r_range: tuple[float, float]
) -> None:
    # Markers in every corner and along every edge of a stretched zoom.
    grid = Grid.square(31, k_y_range, k_r_range)
    xs = np.linspace(*k_y_range, 5)
    ys = np.linspace(*k_r_range, 5)
    around = [Marker(float(x), float(y), f"m{x:.2f},{y:.2f}", True) for x in xs for y in ys]
    fig = region_map(grid, rasterize(grid), markers=around)
    _rendered(fig)
    (note,) = [t for t in fig.texts if "not to scale" in t.get_text()]
    box = note.get_window_extent()
    assert not box.overlaps(fig.axes[0].bbox)  # outside the frame, whatever is in it
    assert fig.bbox.x0 <= box.x0 and box.x1 <= fig.bbox.x1
    for line in _marker_lines(fig):
        x, y = _display(fig, line)
        radius = line.get_markersize() / 2 * fig.dpi / 72
        assert not (
            box.x0 - radius < x < box.x1 + radius and box.y0 - radius < y < box.y1 + radius
        )
    (legend,) = fig.legends
    assert not box.overlaps(legend.get_window_extent())


def test_legend_text_wraps_names_shows_dollars_and_cuts_only_a_pathological_name() -> None:
    from ggstab.output.figures.region_map import LEGEND_LINES, legend_text

    assert legend_text("boom length study: 92 % of 60 stable") == (
        "boom length study: 92 % of 60 stable"
    )
    assert legend_text("cost $5 sweep") == r"cost \$5 sweep"
    huge = legend_text("word " * 200)
    assert huge.count("\n") == LEGEND_LINES - 1 and huge.endswith("…")


# --- A one-dimensional sweep's labelled cases and stability crossings ------------------

LENGTH = "spacecraft.components.boom.length_m"
#: A boom-length study as the shipped one draws it: k_Y rises with the length and piles
#: up below 1, k_R stays put. k_Y(L) = 1 - 1.4 / (1 + 4 L²) crosses k_R = 0.385 (the
#: Lagrange boundary k_Y = k_R) at L* = sqrt((1.4 / 0.615 - 1) / 4).
BOOM_L = np.linspace(0.05, 3.0, 60)
BOOM_KR = 0.385
L_STAR = float(np.sqrt((1.4 / (1 - BOOM_KR) - 1) / 4))


def _k_y(length: Any) -> Any:
    return 1 - 1.4 / (1 + 4 * np.asarray(length) ** 2)


def boom_track(crossing: SweepCrossing | None = None, reverse: bool = False) -> Track:
    length = BOOM_L[::-1] if reverse else BOOM_L
    k_y = _k_y(length)
    k_r = np.full_like(k_y, BOOM_KR)
    n = int(np.searchsorted(BOOM_L, L_STAR)) - 1  # BOOM_L[n] < L* < BOOM_L[n + 1]
    if reverse:
        n = len(BOOM_L) - 2 - n
    default = SweepCrossing(n, L_STAR, to_stable=not reverse)
    return Track(
        k_y,
        k_r,
        k_y > k_r,
        "boom length study",
        curve=True,
        parameter=LENGTH,
        values=length,
        case=np.arange(len(length)),
        crossings=(crossing or default,),
    )


def _annotations(fig: Figure, prefix: str) -> list[Any]:
    return [t for t in fig.axes[0].texts if t.get_text().startswith(prefix)]


def _stars(fig: Figure) -> list[tuple[float, float]]:
    return [
        (float(line.get_xdata()[0]), float(line.get_ydata()[0]))
        for line in fig.axes[0].lines
        if line.get_marker() == "*"
    ]


def test_parameter_names_come_from_the_path_and_its_unit_suffix() -> None:
    assert parameter_name(LENGTH) == ("length", "m")
    assert parameter_name("spacecraft.components.boom.position_m[2]") == ("position[2]", "m")
    assert parameter_name("spacecraft.inertia_kg_m2[0]") == ("inertia[0]", "kg m²")
    assert parameter_name("spacecraft.wheel.rate_rad_s") == ("rate", "rad/s")
    assert parameter_name("orbit.eccentricity") == ("eccentricity", "")


def test_a_curve_names_a_few_well_spaced_cases_by_their_swept_value() -> None:
    t = boom_track()
    fig = region_map(GRID, rasterize(GRID), tracks=[t])
    labels = _annotations(fig, "length ")
    assert 4 <= len(labels) <= CURVE_LABELS
    named = []
    for a in labels:
        (i,) = np.flatnonzero(t.k_y == a.xy[0])  # the case the label points at
        assert a.get_text() == f"length {BOOM_L[i]:.3g} m"
        named.append(i)
    assert {0, len(BOOM_L) - 1} <= set(named)  # both ends
    # Apart in display space: the cases piled up below k_Y = 1 get one label.
    ax = fig.axes[0]
    px = ax.transData.transform(np.column_stack([t.k_y[named], t.k_r[named]]))
    gap = CURVE_LABEL_GAP_PT * fig.dpi / 72
    for a, b in itertools.combinations(px, 2):
        assert np.hypot(*(a - b)) >= gap
    assert spread_cases(np.zeros((0, 2)), 5, 1.0) == []
    assert spread_cases(np.zeros((7, 2)), 5, 1.0) == [0]  # all on one point: one label


def test_the_crossing_is_starred_on_the_curve_between_its_bracketing_cases() -> None:
    t = boom_track()
    fig = region_map(GRID, rasterize(GRID), tracks=[t])
    ((x, y),) = _stars(fig)
    n = t.crossings[0].case
    assert t.k_y[n] < x < t.k_y[n + 1] and y == BOOM_KR
    # Linear in the length between the cases: the exact boundary is within one step.
    assert abs(x - BOOM_KR) < t.k_y[n + 1] - t.k_y[n]
    f = (L_STAR - BOOM_L[n]) / (BOOM_L[n + 1] - BOOM_L[n])
    assert x == pytest.approx(t.k_y[n] + f * (t.k_y[n + 1] - t.k_y[n]))
    (label,) = _annotations(fig, "stable ")
    assert label.get_text() == f"stable from {L_STAR:.3g} m"
    assert any(h.get_label() == "sweep: stability crossing" for h in fig.legends[0].legend_handles)


def test_a_crossing_given_its_point_is_drawn_there_and_a_falling_sweep_says_up_to() -> None:
    at = SweepCrossing(3, L_STAR, to_stable=True, k_y=0.41, k_r=0.38)
    assert _stars(region_map(GRID, rasterize(GRID), tracks=[boom_track(at)])) == [(0.41, 0.38)]
    fig = region_map(GRID, rasterize(GRID), tracks=[boom_track(reverse=True)])
    (label,) = _annotations(fig, "stable ")
    # Cases run from 3 m down: stable before the crossing, i.e. for lengths above L*.
    assert label.get_text() == f"stable from {L_STAR:.3g} m"
    # Stable after the crossing of a falling sweep: for the shorter lengths.
    falling = SweepCrossing(boom_track(reverse=True).crossings[0].case, L_STAR, True)
    fig = region_map(GRID, rasterize(GRID), tracks=[boom_track(falling, reverse=True)])
    (label,) = _annotations(fig, "stable ")
    assert label.get_text() == f"stable up to {L_STAR:.3g} m"


def test_without_crossings_or_values_a_curve_is_drawn_plain() -> None:
    t = boom_track()
    bare = Track(t.k_y, t.k_r, t.stable, t.label, curve=True)
    fig = region_map(GRID, rasterize(GRID), tracks=[bare])
    assert _stars(fig) == [] and _annotations(fig, "length ") == []
    # A crossing whose bracketing case is not drawn (no body) is not drawn either.
    gap = Track(
        t.k_y[1:], t.k_r[1:], t.stable[1:], t.label, True, 0, 0, LENGTH, t.values[1:],
        np.arange(1, 60), (SweepCrossing(0, 0.07, True),),
    )  # fmt: skip
    assert crossing_point(gap, gap.crossings[0]) is None
    assert _stars(region_map(GRID, rasterize(GRID), tracks=[gap])) == []


def test_a_monte_carlo_cloud_gets_no_labels() -> None:
    t = boom_track()
    cloud = Track(
        t.k_y, t.k_r, t.stable, t.label, False, 0, 0, LENGTH, t.values, t.case, t.crossings
    )
    fig = region_map(GRID, rasterize(GRID), tracks=[cloud])
    assert _stars(fig) == [] and _annotations(fig, "length ") == []
