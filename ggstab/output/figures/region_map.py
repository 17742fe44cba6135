"""Stability-region maps of the k-plane with matplotlib's Figure API (no pyplot).

Categorical cells are coloured by table lookup and drawn with
``imshow(interpolation="nearest")``, so one code is always one colour and colours
never blend;
boundaries are drawn on top from their closed forms (:mod:`ggstab.core.rigid.geometry`).
matplotlib is imported here only, and this module is imported only by ``map``.
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.colors import to_rgba_array
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import MaxNLocator
from numpy.typing import NDArray

from ggstab.core.plane import Grid
from ggstab.core.rigid.geometry import boundary_curves
from ggstab.core.rigid.regions import REGIONS, Region
from ggstab.output.figures.labels import Label, place_labels
from ggstab.output.figures.saving import save as save  # the map command saves through here
from ggstab.output.io.text import mathtext, visible

if TYPE_CHECKING:  # the overlay reader (and its validation messages) only for --overlay
    from ggstab.config.overlay import SweepCrossing

#: Cells drawn per axis at most: a larger raster is thinned by taking every k-th
#: cell centre (what nearest-neighbour resampling to the figure's pixels does
#: anyway), so memory does not grow with --resolution.
MAX_DRAWN = 4096
DEFAULT_TITLE = "Gravity-gradient stability regions (linear, circular orbit)"
CONVENTION = (
    "Schaub's naming: k_R = (I2 − I1)/I3, k_Y = (I2 − I3)/I1, with I1, I2, I3 the principal "
    "moments about the\nalong-track (roll), orbit-normal (pitch) and radial (yaw) axes. "
    "Stable iff k_Y > k_R, k_R k_Y > 0, 1 + 3k_Y + k_R k_Y > 4√(k_R k_Y)."
)

WHEEL_CONVENTION = (
    "Cell = body I1 : I2 : I3 = (1 − k_R) : (1 − k_R k_Y) : (1 − k_Y) with a pitch wheel "
    "h = {0:g} I2 Ω (along the orbit normal).\nStable iff k_Y > k_R and "
    "b0 = K11 K33/(I1 I3) > 0, b1 = (I1 K33 + I3 K11 + g²)/(I1 I3) > 0, b1² > 4 b0 "
    "(docs: commands/map)."
)


@dataclass(frozen=True)
class Marker:
    """A point to overlay on the map.

    Attributes
    ----------
    k_y, k_r : float
        Position.
    label : str
        Text beside the point (shown literally: a ``$`` never starts math).
    stable : bool
        Filled marker if stable, a cross otherwise.
    primary : bool
        A spacecraft as configured (large) or one of its other orientations (small).
    """

    k_y: float
    k_r: float
    label: str
    stable: bool
    primary: bool = True


@dataclass(frozen=True)
class Track:
    """A sweep's cases to overlay: a curve for a one-dimensional sweep, else a cloud.

    A curve with ``parameter`` (the swept parameter's path) and ``values`` (its value
    per case) has a few cases labelled with their value; ``case`` (the case numbers)
    places the ``crossings`` between their bracketing cases.
    """

    k_y: NDArray[np.float64]
    k_r: NDArray[np.float64]
    stable: NDArray[np.bool_]
    label: str
    curve: bool
    cases: int = 0
    stable_cases: int = 0
    parameter: str | None = None
    values: NDArray[np.float64] | None = None
    case: NDArray[np.int64] | None = None
    crossings: Sequence[SweepCrossing] = ()


def _colour_cells(codes: NDArray[np.int8]) -> NDArray[np.uint8]:
    """Return the RGBA image of region codes: one exact colour per code, from the table.

    Colouring by table lookup (not a colormap and norm) keeps one code one colour by
    construction and lets matplotlib skip its float colour pipeline (faster drawing).
    """
    lut = np.round(to_rgba_array([REGIONS[Region(c)].colour for c in range(len(Region))]) * 255)
    # take() indexes with the int8 codes as they are: a tenth of the time of fancy
    # indexing, which first widens a default map's million codes to intp.
    return np.take(lut.astype(np.uint8), codes, axis=0)


def region_map(
    grid: Grid,
    codes: NDArray[np.int8],
    *,
    title: str | None = None,
    markers: Sequence[Marker] = (),
    tracks: Sequence[Track] = (),
    figsize: tuple[float, float] = (9.4, 6.6),
    wheel_ratio: float = 0.0,
    damping_robust: bool = False,
) -> Figure:
    """Draw a raster of region codes with exact boundaries, legend and convention.

    Parameters
    ----------
    grid : Grid
        The grid the codes were computed on.
    codes : ndarray of int8, shape ``grid.shape``
        Region codes (rows k_R, columns k_Y).
    title : str, optional
        Figure title (default :data:`DEFAULT_TITLE`).
    markers : sequence of Marker, optional
        Spacecraft to overlay.
    tracks : sequence of Track, optional
        Sweep results to overlay.
    figsize : (float, float), optional
        Size in inches.
    wheel_ratio : float, optional
        Pitch wheel momentum ratio ``H = h / (I2 Ω)`` the codes were classified with
        (:func:`~ggstab.core.gyrostat.wheel.classify_wheel`); named in the legend. With a
        wheel the rigid closed-form boundary curves do not apply and are not drawn.
    damping_robust : bool, optional
        Hatch the cells stable only gyroscopically (code DEBRA_DELP): dissipation
        destroys their stability.

    Returns
    -------
    matplotlib.figure.Figure
    """
    (x0, x1), (y0, y1) = grid.k_y_range, grid.k_r_range
    # A fixed layout (not "constrained"): the legend and caption have reserved room and
    # the axes keep the same place in every map, zoomed or not.
    fig = Figure(figsize=figsize)
    fig.subplots_adjust(left=0.095, right=0.665, bottom=0.12, top=0.93)
    ax = fig.add_subplot()
    span_ratio = (y1 - y0) / (x1 - x0)
    to_scale = 0.5 <= span_ratio <= 2
    step_r, step_y = (-(-n // MAX_DRAWN) for n in codes.shape)
    drawn = codes[step_r // 2 :: step_r, step_y // 2 :: step_y]
    ax.imshow(
        _colour_cells(drawn),
        origin="lower",
        extent=(x0, x1, y0, y1),
        interpolation="nearest",
        aspect="equal" if to_scale else "auto",
    )
    if not to_scale:
        _note_stretch(fig, ax, span_ratio)
    wheel = wheel_ratio != 0.0
    for _, xs, ys in () if wheel else boundary_curves(grid.k_y_range, grid.k_r_range):
        ax.plot(xs, ys, color="black", linewidth=0.9, solid_capstyle="butt")
    if damping_robust and np.any(drawn == Region.DEBRA_DELP):
        ax.contourf(
            np.linspace(x0, x1, drawn.shape[1]),
            np.linspace(y0, y1, drawn.shape[0]),
            (drawn == Region.DEBRA_DELP).astype(np.float64),
            levels=[0.5, 1.5],
            colors="none",
            hatches=["////"],
        )
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    # Bounded tick counts keep tiny zooms legible; these steps give 0.25 on [-1, 1].
    ax.xaxis.set_major_locator(MaxNLocator(nbins=8, steps=[1, 2, 2.5, 5, 10]))
    ax.yaxis.set_major_locator(MaxNLocator(nbins=8, steps=[1, 2, 2.5, 5, 10]))
    if not wheel:  # the named regions are the rigid body's
        _label_regions(ax, grid, drawn, _overlaid(markers, tracks))
    track_handles, track_labels, case_points = _draw_tracks(ax, tracks)
    # Labels are placed after every marker is drawn, primary spacecraft first, then the
    # sweeps' crossings and cases, away from each other, from all markers, from the
    # region names and from the sweep cases (a curve's cases are never covered).
    spacecraft = _draw_markers(ax, markers)
    primary = [lab for lab in spacecraft if lab.fontsize >= _PRIMARY_FONT]
    others = [lab for lab in spacecraft if lab.fontsize < _PRIMARY_FONT]
    soft = (
        np.column_stack(
            [np.concatenate([t.k_y for t in tracks]), np.concatenate([t.k_r for t in tracks])]
        )
        if tracks
        else None
    )
    place_labels(ax, [*primary, *track_labels, *others], soft, hard=case_points)
    ax.set_xlabel(r"$k_Y = (I_2 - I_3)\,/\,I_1$  (roll stiffness ratio)")
    ax.set_ylabel(r"$k_R = (I_2 - I_1)\,/\,I_3$  (yaw stiffness ratio)")
    # The title may hold $...$ math (on purpose), but no control character.
    default = DEFAULT_TITLE if not wheel else f"{DEFAULT_TITLE}, pitch wheel H = {wheel_ratio:g}"
    ax.set_title(visible(title) if title is not None else default, fontsize=11)
    ax.grid(True, color="white", linewidth=0.3, alpha=0.6)

    # The legend lists what is drawn (the thinned raster), counted without a sort.
    present = set(np.flatnonzero(np.bincount(drawn.ravel(), minlength=len(Region))).tolist())
    labels = {int(code): info.label for code, info in REGIONS.items()}
    if wheel:
        labels[Region.LAGRANGE] = "stable (K positive definite)"
        labels[Region.DEBRA_DELP] = "stable, gyroscopic only"
    handles: list[Any] = [
        Patch(facecolor=info.colour, edgecolor="0.3", linewidth=0.5, label=labels[int(code)])
        for code, info in REGIONS.items()
        if int(code) in present
    ]
    if damping_robust and Region.DEBRA_DELP in present:
        handles.append(
            Patch(
                facecolor="none",
                edgecolor="0.1",
                hatch="////",
                linewidth=0.5,
                label="destroyed by dissipation (damper)",
            )
        )
    if not wheel:
        handles.append(Line2D([], [], color="black", linewidth=0.9, label="exact boundaries"))
    if markers:
        # The legend's markers are the plotted ones (same style, same size).
        handles += [
            Line2D([], [], linestyle="none", markersize=8, label=label, **style)
            for label, style in (
                ("spacecraft: stable", _STABLE_MARKER),
                ("spacecraft: not stable", _UNSTABLE_MARKER),
            )
        ]
    handles += track_handles
    if any(t.crossings for t in tracks):
        handles.append(
            Line2D([], [], linestyle="none", label="sweep: stability crossing", **_CROSSING_MARKER)
        )
    if tracks:
        handles += [
            Line2D([], [], linestyle="none", label=label, **style)
            for label, style in (
                ("sweep case: stable", _TRACK_STABLE),
                ("sweep case: not stable", _TRACK_UNSTABLE),
            )
        ]
    legend_title = f"pitch wheel H = h/(I₂Ω) = {wheel_ratio:g}" if wheel else None
    fig.legend(
        handles=handles,
        loc="upper left",
        bbox_to_anchor=(0.675, 0.93),
        fontsize=8,
        frameon=False,
        title=legend_title,
        title_fontsize=8.5,
        alignment="left",
    )
    fig.text(
        0.095,
        0.012,
        WHEEL_CONVENTION.format(wheel_ratio) if wheel else CONVENTION,
        fontsize=7.5,
        color="0.25",
        ha="left",
        va="bottom",
    )
    return fig


def _note_stretch(fig: Figure, ax: Any, span_ratio: float) -> None:
    # With aspect "auto" the axes box is filled: one unit of k_R is drawn
    # (box height / k_R span) / (box width / k_Y span) times as long as one of k_Y.
    pos = ax.get_position()
    width, height = fig.get_size_inches()
    stretch = (pos.height * height) / (pos.width * width) / span_ratio
    axis, factor = ("k_R", stretch) if stretch >= 1 else ("k_Y", 1 / stretch)
    # Outside the axes, in the legend's column level with the axes' bottom edge: a
    # note inside the frame would cover whatever marker sits in its corner.
    fig.text(
        0.675,
        pos.y0,
        f"axes not to scale: {axis} stretched {factor:.3g}×",
        ha="left",
        va="bottom",
        fontsize=7.5,
        color="0.15",
    )


def _overlaid(markers: Sequence[Marker], tracks: Sequence[Track]) -> NDArray[np.float64]:
    # Every overlaid point (k_Y, k_R): spacecraft and sweep cases.
    xs = [np.array([m.k_y for m in markers]), *(t.k_y for t in tracks)]
    ys = [np.array([m.k_r for m in markers]), *(t.k_r for t in tracks)]
    return np.column_stack([np.concatenate(xs), np.concatenate(ys)]).astype(np.float64)


#: Where the Lagrange triangle (0 < k_R < k_Y < 1) is named, in order of preference:
#: its centroid first, then spots away from it, for when overlays crowd the centroid.
LAGRANGE_SPOTS = ((2 / 3, 1 / 3), (0.8, 0.12), (0.5, 0.1), (0.88, 0.62), (0.35, 0.2))


def _label_regions(
    ax: Any, grid: Grid, drawn: NDArray[np.int8], overlaid: NDArray[np.float64]
) -> None:
    (x0, x1), (y0, y1) = grid.k_y_range, grid.k_r_range
    n_r, n_y = drawn.shape

    def visible(x: float, y: float, region: Region) -> bool:
        # Inside the view and drawn in that region's colour there: a coarse raster
        # (map -n 2) may show another region under the label's point.
        if not (x0 < x < x1 and y0 < y < y1):
            return False
        col = min(int((x - x0) / (x1 - x0) * n_y), n_y - 1)
        row = min(int((y - y0) / (y1 - y0) * n_r), n_r - 1)
        return bool(drawn[row, col] == region)

    box = {"boxstyle": "round,pad=0.2", "facecolor": "white", "alpha": 0.75, "linewidth": 0}
    # The name goes where it covers fewest overlaid points (a Monte Carlo cloud often
    # sits on the centroid): count them in a box about the label's size.
    half = np.array([0.09 * (x1 - x0), 0.035 * (y1 - y0)])
    spots = [s for s in LAGRANGE_SPOTS if visible(*s, Region.LAGRANGE)]
    if spots:
        covered = [
            int(np.sum(np.all(np.abs(overlaid - np.array(s)) <= half, axis=1))) for s in spots
        ]
        x, y = spots[int(np.argmin(covered))]  # the first of the least covered
        ax.text(x, y, "Lagrange", ha="center", va="center", fontsize=10, bbox=box)
    # The DeBra–Delp sliver is ~0.05-0.15 wide: label it with an arrow unless it fills
    # enough of the view to hold the text.
    # Low in the sliver, where it is widest and designs rarely sit.
    target = (-0.025, -0.85)
    if not visible(*target, Region.DEBRA_DELP):
        return
    if (x1 - x0) < 0.6:
        ax.text(*target, "DeBra–Delp", ha="center", va="center", fontsize=9, rotation=90, bbox=box)
    else:
        ax.annotate(
            "DeBra–Delp",
            xy=target,
            xytext=(0.3, -0.93),
            fontsize=9,
            bbox=box,
            arrowprops={"arrowstyle": "->", "color": "black", "linewidth": 0.8},
        )


#: One style per sweep, so overlaid sweeps are told apart: a marker shape and a dark
#: colour (Paul Tol's muted dark tones and black, legible on every region colour).
#: Stable cases are hollow (white inside), the others filled, in the sweep's colour.
SWEEP_COLOURS = ("black", "#332288", "#882255", "#5A3A1A", "#1F4E79")
SWEEP_MARKERS = ("o", "s", "^", "D", "v", "P")
#: Legend text is wrapped to this many characters a line (the legend column's width
#: at its font size) and to at most this many lines (a pathological name is cut).
LEGEND_WRAP = 38
LEGEND_LINES = 3


def sweep_style(index: int) -> tuple[str, str]:
    """Return the (colour, marker) of the ``index``-th overlaid sweep.

    The colours and markers cycle with coprime periods (5 and 6), so the first 30
    sweeps all differ in colour or marker, and neighbours in both.
    """
    return SWEEP_COLOURS[index % len(SWEEP_COLOURS)], SWEEP_MARKERS[index % len(SWEEP_MARKERS)]


def legend_text(text: str) -> str:
    """Return user text for a legend entry: shown literally and wrapped, not cut short."""
    lines = textwrap.wrap(
        visible(text),
        LEGEND_WRAP,
        max_lines=LEGEND_LINES,
        placeholder=" …",
        break_on_hyphens=False,
    )
    return "\n".join(line.replace("$", r"\$") for line in lines)


def _cloud_size(n: int) -> tuple[float, float]:
    # Marker area (pt²) and opacity by the number of cases: a few hundred cases are
    # drawn large and opaque enough to be seen, 10⁴ small and translucent so the
    # density shows.
    size = float(np.clip(600.0 / np.sqrt(max(n, 1)), 3.0, 14.0))
    alpha = float(np.clip(8.0 / np.sqrt(max(n, 1)) + 0.35, 0.35, 0.9))
    return size, alpha


def _in_view(ax: Any, x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Return which points lie in the view, its edges included.

    Points in the view are drawn unclipped (``clip_on=False``): a design on the frame,
    such as a boom at k_Y ≈ 1, shows its whole marker instead of half of it. Points
    outside a zoom are not drawn at all, so nothing spills over the frame.
    """
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    return np.asarray((x0 <= x) & (x <= x1) & (y0 <= y) & (y <= y1), dtype=np.bool_)


def _draw_tracks(
    ax: Any, tracks: Sequence[Track]
) -> tuple[list[Any], list[Label], NDArray[np.float64]]:
    """Draw the sweeps; return their legend handles, labels and the curves' cases (k_Y, k_R)."""
    handles: list[Any] = []
    labels: list[Label] = []
    points = [np.empty((0, 2))]
    for index, t in enumerate(tracks):
        colour, marker = sweep_style(index)
        seen = _in_view(ax, t.k_y, t.k_r)
        # Over all cases of the sweep, invalid ones (not drawn) counted as not stable.
        cases = t.cases or len(t.k_y)
        stable = t.stable_cases if t.cases else int(t.stable.sum())
        label = legend_text(f"{t.label}: {100 * stable / cases:.0f} % of {cases} stable")
        faces = np.where(t.stable[seen], "white", colour)
        if t.curve:
            # A curve lies under every cloud (zorder 4 < 4.6): a Monte Carlo cloud
            # is never hidden by a sweep's line drawn across it.
            ax.plot(t.k_y, t.k_r, color=colour, linewidth=1.2, zorder=4)
            ax.scatter(
                t.k_y[seen],
                t.k_r[seen],
                s=16,
                c=faces,
                marker=marker,
                edgecolors=colour,
                linewidths=0.7,
                zorder=4.2,
                clip_on=False,
                rasterized=True,
            )
            points.append(np.column_stack([t.k_y[seen], t.k_r[seen]]))
            labels += _crossings(ax, t)
            labels += _case_labels(ax, t, seen)
        else:
            size, alpha = _cloud_size(len(t.k_y))
            ax.scatter(
                t.k_y[seen],
                t.k_r[seen],
                s=size,
                c=faces,
                marker=marker,
                edgecolors=colour,
                linewidths=0.3,
                zorder=4.6,
                alpha=alpha,
                clip_on=False,
                rasterized=True,
            )
        handles.append(
            Line2D(
                [],
                [],
                color=colour,
                linewidth=1.2,
                linestyle="-" if t.curve else "none",
                marker=marker,
                markersize=5,
                markerfacecolor="white",
                markeredgecolor=colour,
                markeredgewidth=0.8,
                label=label,
            )
        )
    return handles, labels, np.concatenate(points).astype(np.float64)


#: Cases labelled along a curve at most (the ends included), and their least spacing.
CURVE_LABELS = 5
CURVE_LABEL_GAP_PT = 36.0
_CURVE_FONT = 7.0
_PRIMARY_FONT = 8.0
#: The case markers of a curve (s = 16 pt²) and their edge: a radius of 2.35 pt.
_CASE_RADIUS_PT = 2.35
_CROSSING_MARKER: dict[str, Any] = {
    "marker": "*",
    "markersize": 12,
    "markerfacecolor": "#EE7733",
    "markeredgecolor": "black",
    "markeredgewidth": 0.7,
}

_UNITS = {"km", "m", "m2", "kg", "deg", "rad", "s", "min", "N", "Nm", "Nms", "Hz", "km_s"}
_UNIT_TEXT = {"m2": "m²"}


def parameter_name(path: str) -> tuple[str, str]:
    """Return a parameter path's short name and unit, from its last key's unit suffix.

    Examples
    --------
    >>> parameter_name("spacecraft.components.boom.length_m")
    ('length', 'm')
    >>> parameter_name("spacecraft.inertia_kg_m2[2]")
    ('inertia[2]', 'kg m²')
    >>> parameter_name("orbit.eccentricity")
    ('eccentricity', '')
    >>> parameter_name("spacecraft.components.boom.mass_per_length_kg_m")
    ('mass per length', 'kg/m')
    """
    last = path.rsplit(".", 1)[-1]
    index = ""
    if last.endswith("]") and "[" in last:
        last, index = last[: last.index("[")], last[last.index("[") :]
    words = last.split("_")
    units: list[str] = []
    while len(words) > 1 and words[-1] in _UNITS:
        units.insert(0, words.pop())
    text = [_UNIT_TEXT.get(u, u) for u in units]
    if len(text) > 1 and text[-1] in ("s", "min"):  # a rate: rad_s, deg_s
        unit = " ".join(text[:-1]) + "/" + text[-1]
    elif text == ["kg", "m"]:  # per length (a boom's kg_m); kg m² is kg_m2
        unit = "kg/m"
    else:
        unit = " ".join(text)
    return " ".join(words) + index, unit


def _value_text(path: str, value: float, with_name: bool = True) -> str:
    name, unit = parameter_name(path)
    text = f"{value:.3g}" + (f" {unit}" if unit else "")
    return visible(f"{name} {text}" if with_name else text).replace("$", r"\$")


def spread_cases(points_px: NDArray[np.float64], count: int, gap_px: float) -> list[int]:
    """Return up to ``count`` indices along a curve, evenly spaced in arc length.

    Parameters
    ----------
    points_px : ndarray, shape (n, 2)
        The curve's points in display units, in case order.
    count : int
        Most indices returned; the two ends always come first.
    gap_px : float
        Least display distance between two chosen points: cases piled up where the
        curve stalls (a boom long enough that k_Y barely moves) get one label.

    Returns
    -------
    list of int
        Sorted indices into ``points_px``.
    """
    n = len(points_px)
    if n == 0:
        return []
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points_px, axis=0).T))])
    targets = np.linspace(0.0, arc[-1], max(count, 2))
    near = [int(np.argmin(np.abs(arc - a))) for a in targets]
    chosen: list[int] = []
    for i in [near[0], near[-1], *near[1:-1]]:
        if all(np.hypot(*(points_px[i] - points_px[j])) >= gap_px for j in chosen):
            chosen.append(i)
    return sorted(chosen[:count])


def _case_labels(ax: Any, t: Track, seen: NDArray[np.bool_]) -> list[Label]:
    # A few cases of a curve, named by the swept parameter's value.
    if t.parameter is None or t.values is None:
        return []
    keep = np.flatnonzero(seen & np.isfinite(t.values))
    if not len(keep):
        return []
    ax.apply_aspect()
    px = ax.transData.transform(np.column_stack([t.k_y[keep], t.k_r[keep]]))
    gap = CURVE_LABEL_GAP_PT * ax.figure.dpi / 72.0
    return [
        Label(
            float(t.k_y[i]),
            float(t.k_r[i]),
            _value_text(t.parameter, float(t.values[i])),
            fontsize=_CURVE_FONT,
            radius_pt=_CASE_RADIUS_PT,
        )
        for i in keep[spread_cases(px, CURVE_LABELS, gap)]
    ]


def crossing_point(t: Track, crossing: SweepCrossing) -> tuple[float, float] | None:
    """Return where a crossing is drawn: its own point, else on the curve between its cases.

    Between the bracketing cases ``n`` and ``n + 1`` the point is interpolated linearly
    in the swept parameter's value (the curve is drawn straight between cases), at the
    middle if the value is unknown; None if either case is not drawn (not a body).
    """
    if crossing.k_y is not None and crossing.k_r is not None:
        return crossing.k_y, crossing.k_r
    if t.case is None:
        return None
    lo, hi = np.flatnonzero(t.case == crossing.case), np.flatnonzero(t.case == crossing.case + 1)
    if not (len(lo) and len(hi)):
        return None
    a, b = int(lo[0]), int(hi[0])
    f = 0.5
    if t.values is not None and crossing.value is not None:
        v0, v1 = float(t.values[a]), float(t.values[b])
        if np.isfinite(v0) and np.isfinite(v1) and v1 != v0:
            f = float(np.clip((crossing.value - v0) / (v1 - v0), 0.0, 1.0))
    return (
        float(t.k_y[a] + f * (t.k_y[b] - t.k_y[a])),
        float(t.k_r[a] + f * (t.k_r[b] - t.k_r[a])),
    )


def _crossing_text(t: Track, crossing: SweepCrossing) -> str:
    if t.parameter is None or crossing.value is None:
        return "stable from here" if crossing.to_stable else "not stable from here"
    # Which side is stable, in the parameter's own direction (a sweep may run downwards).
    rising = True
    if t.values is not None and t.case is not None:
        lo = np.flatnonzero(t.case == crossing.case)
        hi = np.flatnonzero(t.case == crossing.case + 1)
        if len(lo) and len(hi):
            rising = bool(t.values[hi[0]] >= t.values[lo[0]])
    value = _value_text(t.parameter, crossing.value, with_name=False)
    return f"stable from {value}" if crossing.to_stable == rising else f"stable up to {value}"


def _crossings(ax: Any, t: Track) -> list[Label]:
    # Each stability crossing the sweep located: a star on the curve, labelled.
    labels = []
    for c in t.crossings:
        at = crossing_point(t, c)
        if at is None or not _in_view(ax, np.array([at[0]]), np.array([at[1]]))[0]:
            continue
        ax.plot(*at, linestyle="none", zorder=5.2, clip_on=False, **_CROSSING_MARKER)
        labels.append(
            Label(
                at[0],
                at[1],
                _crossing_text(t, c),
                fontsize=_CURVE_FONT + 0.5,
                radius_pt=_CROSSING_MARKER["markersize"] / 2,
            )
        )
    return labels


# Sweep cases: the legend's key to hollow (stable) and filled (not stable) cases.
_TRACK_STABLE: dict[str, Any] = {
    "marker": "o",
    "markersize": 4,
    "markerfacecolor": "white",
    "markeredgecolor": "black",
    "markeredgewidth": 0.5,
}
_TRACK_UNSTABLE: dict[str, Any] = {**_TRACK_STABLE, "markerfacecolor": "black"}

_STABLE_MARKER: dict[str, Any] = {
    "marker": "o",
    "markerfacecolor": "white",
    "markeredgecolor": "black",
    "markeredgewidth": 1.2,
}
_UNSTABLE_MARKER: dict[str, Any] = {
    "marker": "X",
    "color": "black",
    "markeredgecolor": "white",
    "markeredgewidth": 0.8,
}


def _draw_markers(ax: Any, markers: Sequence[Marker]) -> list[Label]:
    # Draw the spacecraft; return their labels (placed once every marker is drawn).
    labels: list[Label] = []
    # Spacecraft on one point with different verdicts (a body with and without its
    # damper) hide each other's marker: their labels then say the verdict, and a
    # cross is drawn over a circle.
    verdicts: dict[tuple[float, float], set[bool]] = {}
    for m in markers:
        verdicts.setdefault((m.k_y, m.k_r), set()).add(m.stable)
    for m in markers:
        if not _in_view(ax, np.array([m.k_y]), np.array([m.k_r]))[0]:
            continue
        size = 9 if m.primary else 6
        style = _STABLE_MARKER if m.stable else _UNSTABLE_MARKER
        ax.plot(
            m.k_y,
            m.k_r,
            markersize=size,
            linestyle="none",
            zorder=5 if m.stable else 5.1,
            clip_on=False,
            **style,
        )
        mixed = len(verdicts[m.k_y, m.k_r]) > 1
        verdict = (" (stable)" if m.stable else " (not stable)") if mixed else ""
        labels.append(
            Label(
                m.k_y,
                m.k_r,
                mathtext(m.label) + verdict,
                fontsize=_PRIMARY_FONT if m.primary else 6.5,
                radius_pt=size / 2 + float(style["markeredgewidth"]) / 2,
            )
        )
    labels.sort(key=lambda lab: lab.fontsize, reverse=True)  # stable: primary first
    return labels
