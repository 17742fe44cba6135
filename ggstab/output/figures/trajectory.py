"""The figure of ``ggstab simulate --plot``: each spacecraft's motion beside linear theory.

One block per spacecraft: yaw, pitch and roll (degrees) against time in orbits, three
panels sharing the time axis, the simulated (nonlinear) motion solid and the linear
prediction from the same start dashed, under a title with both verdicts and the
measured and predicted frequencies (or growth). Blocks fill a grid of at most
:data:`MAX_COLUMNS` columns and as few rows as that allows, balanced (5 spacecraft:
3 + 2, 9: 3 × 3); every block keeps its size in inches whatever the count, so more
spacecraft make a larger figure, never smaller text, up to :data:`MAX_SPACECRAFT`.

A panel's range is set by the nonlinear motion. The linear prediction shares it while
it stays within one more span of that motion; beyond, it is clipped at the panel edge,
and a diverging prediction (1e30 while the body tumbles through ±180°) is drawn only
until it leaves the panel, which tells when and how far it went; the legend says so.
Nothing outside an angle's domain is shown (±180° yaw and roll, ±90° pitch), and NaN or
infinite samples break a line. Yaw and roll wrap at ±180°: a tumbling line is drawn to
the edge and resumed at the other, never joined across the panel.

Long runs are thinned per line to the first, lowest, highest and last sample of each
of at most :data:`THIN_BINS` time bins (finer than a pixel, so the drawn line looks
the same): drawing time and file size stay bounded at 10⁵ samples and more. Lines are
not rasterized in SVG and PDF: thinned, they drew faster and smaller as vectors (nine
spacecraft of 10⁵ samples: a 0.3 MB PDF against 0.7 MB rasterized).

matplotlib is imported only by the functions that draw. Write the figure as the map
is written, e.g. through an :class:`~ggstab.output.io.commit.OutputSet`::

    fig = trajectory_figure(simulations, title=title)
    handle = outputs.open(path, binary=True)
    save(fig, handle, fmt, dpi)  # ggstab.output.figures.saving; fmt "png", "svg" or "pdf"
    stage(handle)
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ggstab.core.types import FloatArray
from ggstab.errors import UsageError
from ggstab.output.io.text import mathtext, visible

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ggstab.simulate.run import Simulation

#: Blocks per row at most (a row of four is about 18 inches wide).
MAX_COLUMNS = 4
#: Spacecraft one figure shows at most (six rows of four blocks).
MAX_SPACECRAFT = 24
#: A line of more samples than ``4 * THIN_BINS`` is thinned to four per bin.
THIN_BINS = 2000
DEFAULT_TITLE = "Attitude motion: nonlinear simulation and linear theory from the same start"
#: The default title when every run is in an elliptic orbit (no linear trajectory).
ELLIPTIC_TITLE = "Attitude motion in an elliptic orbit: nonlinear simulation"

NONLINEAR_COLOUR = "#0072B2"  # Okabe–Ito blue and vermillion: apart for every reader
LINEAR_COLOUR = "#D55E00"
#: Name, domain half-width (degrees) and whether it wraps, of each row of ``angles_rad``.
ANGLES = (("yaw", 180.0, True), ("pitch", 90.0, False), ("roll", 180.0, True))
#: Smallest half-height of a panel (degrees): an unexcited axis shows as a flat line.
MIN_HALF_RANGE_DEG = 1e-3

# Block geometry in inches: left margin (tick labels, axis label), panel width, right
# gap; title area, panel height, gap between panels, bottom margin (time axis).
_LEFT, _WIDTH, _RIGHT = 0.72, 3.6, 0.28
_TITLE, _HEIGHT, _GAP, _BOTTOM = 0.84, 0.95, 0.14, 0.48
_BLOCK_W = _LEFT + _WIDTH + _RIGHT
_BLOCK_H = _TITLE + 3 * _HEIGHT + 2 * _GAP + _BOTTOM


def grid_shape(n: int) -> tuple[int, int]:
    """Return ``(rows, columns)`` of blocks for ``n`` spacecraft.

    As few rows as :data:`MAX_COLUMNS` allows, then as few columns as fill them.

    Examples
    --------
    >>> [grid_shape(n) for n in (1, 3, 4, 5, 7, 9, 24)]
    [(1, 1), (1, 3), (1, 4), (2, 3), (2, 4), (3, 3), (6, 4)]
    """
    rows = -(-n // MAX_COLUMNS)
    return rows, -(-n // rows)


def trajectory_figure(simulations: Sequence[Simulation], *, title: str | None = None) -> Figure:
    """Draw every simulated spacecraft's angles beside their linear prediction.

    Parameters
    ----------
    simulations : sequence of Simulation
        From :func:`ggstab.simulate.run.simulate_cases`, drawn in this order (row by row).
    title : str, optional
        Figure title (default :data:`DEFAULT_TITLE`); it may hold ``$...$`` math.

    Returns
    -------
    matplotlib.figure.Figure
        With three axes per spacecraft (yaw, pitch, roll, top to bottom), in order.

    Raises
    ------
    UsageError
        More than :data:`MAX_SPACECRAFT` spacecraft.
    """
    from matplotlib.figure import Figure

    n = len(simulations)
    if n == 0:
        raise ValueError("no simulation to draw")
    if n > MAX_SPACECRAFT:
        raise UsageError(
            f"--plot draws at most {MAX_SPACECRAFT} spacecraft in one figure ({n} given): "
            "simulate fewer files at once"
        )
    rows, cols = grid_shape(n)
    width = cols * _BLOCK_W
    header = _header(simulations, title, width)
    height = header.height + rows * _BLOCK_H
    # A fixed layout in inches (not "constrained"): every block has the same room at
    # any count, and laying out dozens of axes costs nothing.
    fig = Figure(figsize=(width, height))
    clipped = tumbling = False
    for i, sim in enumerate(simulations):
        row, col = divmod(i, cols)
        left = col * _BLOCK_W + _LEFT
        top = height - header.height - row * _BLOCK_H - _TITLE
        axes: list[Axes] = []
        for j in range(3):
            bottom = top - (j + 1) * _HEIGHT - j * _GAP
            rect = (left / width, bottom / height, _WIDTH / width, _HEIGHT / height)
            axes.append(fig.add_axes(rect, sharex=axes[0] if axes else None))
        block_clipped, block_tumbling = _draw_block(axes, sim)
        clipped |= block_clipped
        tumbling |= block_tumbling
    # Elliptic orbits have no linear trajectory: no legend entry when none is drawn.
    linear = any(np.any(np.isfinite(sim.linear_rad)) for sim in simulations)
    _draw_header(fig, header, clipped=clipped, tumbling=tumbling, linear=linear)
    return fig


@dataclass(frozen=True)
class _Header:
    """The figure's header laid out for its width: lines of text, legend columns, height."""

    title: str
    start: str
    title_lines: int
    start_lines: int
    legend_columns: int
    legend_rows: int

    @property
    def height(self) -> float:
        """Inches from the top of the figure to the first block."""
        return (
            _PAD
            + self.title_lines * _LINE_TITLE
            + (_PAD + self.start_lines * _LINE_TEXT if self.start_lines else 0.0)
            + _PAD
            + self.legend_rows * _LINE_LEGEND
            + _PAD
        )


# Header text sizes (points) and line heights (inches); a character is taken to be
# 0.6 em wide on average (DejaVu Sans), to wrap lines before they overflow the figure.
_SIZE_TITLE, _SIZE_TEXT = 11.0, 8.0
_LINE_TITLE, _LINE_TEXT, _LINE_LEGEND, _PAD = 0.2, 0.15, 0.2, 0.1
_EM = 0.6
_MARGIN = 0.12  # left edge of the header text (inches)
_LINEAR_LABEL = "linear theory, same start"
_LINEAR_CLIPPED = " (shown while on scale)"
_LEGEND_LABELS = (
    "nonlinear (simulated)",
    _LINEAR_LABEL + _LINEAR_CLIPPED,
    "leaves the linear envelope",
)


def _header(simulations: Sequence[Simulation], title: str | None, width: float) -> _Header:
    room = (width - 2 * _MARGIN) * 72.0  # points
    if title is None:
        # The default title wraps to the width; a given one may hold $...$ math, which
        # a line break must not split, so it is kept on one line.
        elliptic = all(not np.any(np.isfinite(s.linear_rad)) for s in simulations)
        default = ELLIPTIC_TITLE if elliptic else DEFAULT_TITLE
        title = "\n".join(textwrap.wrap(default, int(room / (_EM * _SIZE_TITLE))))
    else:
        title = visible(title)
    start = "\n".join(textwrap.wrap(_start_text(simulations), int(room / (_EM * _SIZE_TEXT))))
    # One row when the longest labels fit side by side, else one entry a row.
    entry = (2.6 + 0.8 + 1.5) * _SIZE_TEXT  # handle, its pad, column spacing (points)
    row = sum(entry + len(label) * _EM * _SIZE_TEXT for label in _LEGEND_LABELS)
    entries = 3 if any(_tumble_orbit(s) is not None for s in simulations) else 2
    columns = entries if row <= room else 1
    return _Header(
        title=title,
        start=start,
        title_lines=title.count("\n") + 1,
        start_lines=start.count("\n") + 1 if start else 0,
        legend_columns=columns,
        legend_rows=-(-entries // columns),
    )


def _draw_header(
    fig: Figure, header: _Header, *, clipped: bool, tumbling: bool, linear: bool = True
) -> None:
    from matplotlib.lines import Line2D

    width, height = fig.get_size_inches()
    x0 = _MARGIN / width
    top = _PAD
    fig.text(x0, 1 - top / height, header.title, fontsize=_SIZE_TITLE, ha="left", va="top")
    top += header.title_lines * _LINE_TITLE + _PAD
    if header.start:
        fig.text(
            x0,
            1 - top / height,
            header.start,
            fontsize=_SIZE_TEXT,
            color="0.25",
            ha="left",
            va="top",
        )
        top += header.start_lines * _LINE_TEXT + _PAD
    label = _LINEAR_LABEL + (_LINEAR_CLIPPED if clipped else "")
    handles: list[Any] = [
        Line2D([], [], color=NONLINEAR_COLOUR, linewidth=1.1, label=_LEGEND_LABELS[0]),
    ]
    if linear:
        handles.append(
            Line2D([], [], color=LINEAR_COLOUR, linewidth=1.1, linestyle="--", label=label)
        )
    if tumbling:
        handles.append(
            Line2D([], [], color="0.35", linewidth=0.8, linestyle=":", label=_LEGEND_LABELS[2])
        )
    fig.legend(
        handles=handles,
        loc="upper left",
        bbox_to_anchor=(x0, 1 - top / height),
        ncol=header.legend_columns,
        fontsize=_SIZE_TEXT,
        frameon=False,
        handlelength=2.6,
        columnspacing=1.5,
        borderaxespad=0.0,
        borderpad=0.0,
    )


def _start_text(simulations: Sequence[Simulation]) -> str:
    """Return the common start and length of the runs, or "" if they differ."""
    settings = simulations[0].settings
    if any(s.settings != settings for s in simulations[1:]):
        return ""
    angles = ", ".join(
        f"{name} {math.degrees(a):.3g}°"
        for (name, _, _), a in zip(ANGLES, settings.angles_rad, strict=True)
    )
    rates = ", ".join(f"{math.degrees(r):.3g}" for r in settings.rates_rad_s)
    elliptic = [s.forced_libration_deg is not None for s in simulations]
    origin = (
        "At perigee, from the forced pitch libration"
        if all(elliptic)
        else "From the equilibrium (in an elliptic orbit: at perigee, from the forced "
        "pitch libration)"
        if any(elliptic)
        else "Start from the equilibrium"
    )
    return (
        f"{origin}: {angles}; body rates relative to the orbit frame "
        f"({rates}) °/s; {settings.orbits:g} orbits."
    )


def _draw_block(axes: list[Axes], sim: Simulation) -> tuple[bool, bool]:
    """Draw one spacecraft's panels; return (a linear line was clipped, tumbling marked)."""
    orbits = sim.orbits
    # Degrees of a diverging prediction overflow: infinities are handled as non-finite.
    with np.errstate(over="ignore", invalid="ignore"):
        nonlinear = np.degrees(sim.angles_rad)
        linear = np.degrees(sim.linear_rad)
    exit_orbit = _tumble_orbit(sim)
    clipped = False
    # An elliptic orbit has no linear trajectory (the motion is forced): none is drawn.
    has_linear = bool(np.any(np.isfinite(linear)))
    for ax, (name, domain, wraps), y_n, y_l in zip(axes, ANGLES, nonlinear, linear, strict=True):
        lo, hi, off_scale = _limits(y_n, y_l if has_linear else y_n, domain)
        drawn = [_nonlinear_line(orbits, y_n, wraps)]
        ax.plot(*drawn[0], color=NONLINEAR_COLOUR, linewidth=1.0, zorder=2)
        if not has_linear:
            off_scale = False
            _axis_style(ax, name, lo, hi, exit_orbit)
            continue
        # Clipped one panel height beyond the edges: the line leaves the panel where the
        # prediction does, the clipped stretch is out of sight, and no huge value
        # reaches matplotlib's transforms.
        reach = hi - lo
        shown = np.where(np.isfinite(y_l), np.clip(y_l, lo - reach, hi + reach), np.nan)
        leaves = int(np.flatnonzero(~((y_l >= lo) & (y_l <= hi)))[0]) if off_scale else 0
        if off_scale and sim.linear_growth_over_omega > 0.0:
            # A diverging prediction is drawn until it leaves: after that it only
            # crosses the panel in ever steeper strokes (an oscillatory divergence).
            shown[leaves + 1 :] = np.nan
        drawn.append(_thin(orbits, shown))
        ax.plot(*drawn[1], color=LINEAR_COLOUR, linewidth=1.0, linestyle="--", zorder=3)
        if off_scale:
            clipped = True
            text = _off_scale_text(y_l, float(orbits[leaves]))
            _note(ax, text, drawn, (float(orbits[-1]), lo, hi))
        _axis_style(ax, name, lo, hi, exit_orbit)
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=False)
    axes[-1].set_xlim(0.0, float(orbits[-1]))
    axes[-1].set_xlabel("time (orbits)", fontsize=8.5)
    _draw_title(axes[0], sim)
    return clipped, exit_orbit is not None


def _nonlinear_line(x: FloatArray, deg: FloatArray, wraps: bool) -> tuple[FloatArray, FloatArray]:
    """Return the points to draw of a nonlinear angle: thinned, broken at its wraps."""
    if not wraps:
        return _thin(x, deg)
    if deg.size > 4 * THIN_BINS:
        # Thinned as the continuous angle, so no bin's lowest and highest are the
        # two sides of a wrap (a bar across the panel), then wrapped again.
        x, deg = _thin(x, _unwrapped(deg))
        deg = _wrapped(deg)
    return _broken_at_wraps(x, deg)


def _note(
    ax: Axes,
    text: str,
    drawn: list[tuple[FloatArray, FloatArray]],
    view: tuple[float, float, float],
) -> None:
    """Write a note in the panel's upper or lower right, whichever fewer lines cross."""
    x_end, lo, hi = view

    def crowd(upper: bool) -> int:
        count = 0
        for xs, ys in drawn:
            v = (ys - lo) / (hi - lo)
            count += int(
                np.count_nonzero((xs > 0.4 * x_end) & ((v > 0.8) if upper else (v < 0.2)))
            )
        return count

    top = crowd(upper=True) <= crowd(upper=False)
    ax.text(
        0.99,
        0.96 if top else 0.04,
        text,
        transform=ax.transAxes,
        ha="right",
        va="top" if top else "bottom",
        fontsize=7,
        color=LINEAR_COLOUR,
        zorder=5,
        bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "alpha": 0.8, "linewidth": 0},
    )


def _off_scale_text(linear_deg: FloatArray, leaves: float) -> str:
    finite = linear_deg[np.isfinite(linear_deg)]
    reach = (
        "overflows"
        if finite.size < linear_deg.size
        else f"up to {float(np.max(np.abs(finite))):.2g}°"
    )
    return f"linear theory off scale from orbit {leaves:.3g} ({reach})"


def _axis_style(ax: Axes, name: str, lo: float, hi: float, exit_orbit: float | None) -> None:
    """Mark the exit from the envelope, and set the panel's range, ticks and labels."""
    from matplotlib.ticker import MaxNLocator, MultipleLocator

    if exit_orbit is not None:
        ax.axvline(exit_orbit, color="0.35", linewidth=0.8, linestyle=":", zorder=1)
    ax.set_ylim(lo, hi)
    if hi - lo >= 150:
        ax.yaxis.set_major_locator(MultipleLocator(90 if hi - lo > 200 else 45))
    else:
        ax.yaxis.set_major_locator(MaxNLocator(nbins=4, steps=[1, 2, 2.5, 5, 10]))
    ax.set_ylabel(f"{name} (°)", fontsize=8.5)
    ax.tick_params(labelsize=7.5)
    ax.grid(True, color="0.88", linewidth=0.5)


def _limits(nonlinear: FloatArray, linear: FloatArray, domain: float) -> tuple[float, float, bool]:
    """Return the panel range (degrees) and whether the linear line leaves it.

    The range is the nonlinear motion's, widened to the linear prediction's when that
    stays within one more span of it (and is finite throughout); padded by 6 %, never
    below :data:`MIN_HALF_RANGE_DEG` about its middle nor beyond ±``domain``.
    """
    n_finite = nonlinear[np.isfinite(nonlinear)]
    l_finite = linear[np.isfinite(linear)]
    base = n_finite if n_finite.size else l_finite
    lo, hi = (float(base.min()), float(base.max())) if base.size else (0.0, 0.0)
    lo, hi = max(lo, -domain), min(hi, domain)
    span = max(hi - lo, 2 * MIN_HALF_RANGE_DEG)
    if l_finite.size == linear.size and l_finite.size:
        l_lo, l_hi = float(l_finite.min()), float(l_finite.max())
        if l_lo >= lo - span and l_hi <= hi + span:
            lo, hi = min(lo, l_lo), max(hi, l_hi)
    middle = (lo + hi) / 2
    half = max((hi - lo) / 2 * 1.06, MIN_HALF_RANGE_DEG)
    lo, hi = max(middle - half, -domain), min(middle + half, domain)
    off_scale = l_finite.size < linear.size or bool(
        l_finite.size and (l_finite.min() < lo or l_finite.max() > hi)
    )
    return lo, hi, off_scale


def _unwrapped(deg: FloatArray) -> FloatArray:
    """Return a wrapped angle (degrees) made continuous; a NaN interrupts nothing after it."""
    step = np.diff(deg)
    turns = np.where(np.abs(step) > 180.0, -np.round(step / 360.0), 0.0)
    shift = np.concatenate([[0.0], np.cumsum(np.nan_to_num(turns))])
    return np.asarray(deg + 360.0 * shift)


def _wrapped(deg: FloatArray) -> FloatArray:
    """Return angles (degrees) wrapped to (−180°, 180°], as the 3-2-1 angles are."""
    return np.asarray(180.0 - (180.0 - deg) % 360.0)


def _thin(x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Return the first, lowest, highest and last point of each of ``THIN_BINS`` bins.

    Kept in time order, these draw the same line as all the samples at any resolution
    coarser than a bin; a line of up to ``4 * THIN_BINS`` samples is returned whole.
    NaN samples are never the lowest or highest, and a bin of NaN alone stays NaN.
    """
    k = y.size
    if k <= 4 * THIN_BINS:
        return x, y
    per_bin = -(-k // THIN_BINS)
    bins = -(-k // per_bin)
    # The last bin is padded with the last sample (drawn twice: invisible).
    index = np.minimum(np.arange(bins * per_bin).reshape(bins, per_bin), k - 1)
    values = y[index]
    finite = np.isfinite(values)
    lowest = np.argmin(np.where(finite, values, np.inf), axis=1)
    highest = np.argmax(np.where(finite, values, -np.inf), axis=1)
    first = np.zeros(bins, dtype=np.intp)
    last = np.full(bins, per_bin - 1, dtype=np.intp)
    picks = np.sort(np.stack([first, lowest, highest, last], axis=1), axis=1)
    kept = np.take_along_axis(index, picks, axis=1).ravel()
    return x[kept], y[kept]


def _broken_at_wraps(x: FloatArray, deg: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Break a wrapped angle's line where it jumps by more than 180° between samples.

    The line is drawn to the edge it crosses (±180°, at the time of the crossing
    interpolated on the continuous angle), broken, and resumed from the other edge.
    """
    step = np.diff(deg)
    wraps = np.flatnonzero(np.abs(step) > 180.0)
    if wraps.size == 0:
        return x, deg
    through = step[wraps] - 360.0 * np.sign(step[wraps])  # the continuous change
    edge = np.where(through > 0, 180.0, -180.0)
    share = np.clip((edge - deg[wraps]) / through, 0.0, 1.0)
    at = x[wraps] + share * (x[wraps + 1] - x[wraps])
    n = deg.size + 3 * wraps.size
    out_x, out_y = np.empty(n), np.empty(n)
    # Sample j moves 3 places per wrap before it; each wrap adds edge, gap, other edge.
    moved = np.arange(deg.size) + 3 * np.searchsorted(wraps, np.arange(deg.size))
    out_x[moved], out_y[moved] = x, deg
    slots = wraps + 1 + 3 * np.arange(wraps.size)
    for offset, ys in enumerate((edge, np.full(wraps.size, np.nan), -edge)):
        out_x[slots + offset], out_y[slots + offset] = at, ys
    return out_x, out_y


def _tumble_orbit(sim: Simulation) -> float | None:
    """Return when the rotation first exceeded the bounded limit (orbits), if it did."""
    if sim.bounded:
        return None
    beyond = np.flatnonzero(sim.rotation_rad > sim.limit_rad)
    return float(sim.orbits[beyond[0]]) if beyond.size else None


def _failed_orbit(sim: Simulation) -> float | None:
    """Return the time of the first sample the integrator did not reach (orbits)."""
    if sim.integrated:
        return None
    missing = np.flatnonzero(~np.all(np.isfinite(sim.angles_rad), axis=0))
    return float(sim.orbits[missing[0]]) if missing.size else float(sim.orbits[-1])


def _shorten(text: str, limit: int, *, keep_end: bool = False) -> str:
    if len(text) <= limit:
        return text
    return "…" + text[-(limit - 1) :] if keep_end else text[: limit - 1] + "…"


def _number(value: float | None) -> str:
    return f"{value:.3g}" if value is not None and math.isfinite(value) else "–"


def title_lines(sim: Simulation) -> tuple[str, str, str, str, str]:
    """Return a block's title: name, source, linear verdict, simulated verdict, numbers.

    Plain text (the name and source are not yet escaped for mathtext).
    """
    failed = _failed_orbit(sim)
    exit_orbit = _tumble_orbit(sim)
    if failed is not None:
        motion = f"integration failed at orbit {failed:.3g} (tumbling)"
    elif sim.bounded:
        motion = "bounded"
    else:
        motion = sim.motion + (f" from orbit {exit_orbit:.3g}" if exit_orbit is not None else "")
    if sim.agrees_with_linear is None:
        agreement = "linear theory makes no prediction"
    elif sim.agrees_with_linear:
        agreement = "agrees with linear theory"
    else:
        agreement = "DISAGREES with linear theory"
    if sim.frequencies_over_omega is not None and not sim.gyrostat:
        (pitch, (ry1, ry2)), (lin_p, (lin1, lin2)) = (
            sim.frequencies_over_omega,
            sim.linear_frequencies_over_omega,
        )
        numbers = (
            f"ω/Ω (linear): pitch {_number(pitch)} ({_number(lin_p)}), roll–yaw "
            f"{_number(ry1)} ({_number(lin1)}), {_number(ry2)} ({_number(lin2)})"
        )
    else:
        # Also a wheel's or damper's body, bounded or not: its growth or decay rate is
        # the evidence (the rigid body's linear frequencies are not its own).
        numbers = (
            f"growth σ/Ω {_number(sim.growth_over_omega)} "
            f"(linear {_number(sim.linear_growth_over_omega)})"
        )
    return (
        _shorten(sim.case.spacecraft.name, 48),
        _shorten(str(sim.case.source), 64, keep_end=True),
        # A wheel's or damper's verdict comes with the rigid region's: keep it in its panel.
        _shorten(f"linear theory: {sim.linear_label}", 64)
        if sim.gyrostat
        else f"linear theory: {sim.linear_label}",
        f"simulated: {motion}; {agreement}",
        numbers,
    )


def _draw_title(ax: Axes, sim: Simulation) -> None:
    name, source, linear, simulated, numbers = title_lines(sim)
    disagrees = sim.agrees_with_linear is False
    lines: tuple[tuple[str, float, dict[str, Any]], ...] = (
        (mathtext(name), 9.0, {"fontweight": "bold"}),
        (mathtext(source), 7.0, {"color": "0.35"}),
        (linear, 7.5, {}),
        (simulated, 7.5, {"color": "#B00000" if disagrees else "black"}),
        (numbers, 7.5, {}),
    )
    # Bottom up from the panel's top edge, in points: the block keeps its look at any size.
    offset = 3.0
    for text, size, style in reversed(lines):
        ax.annotate(
            text,
            (0.0, 1.0),
            xycoords="axes fraction",
            xytext=(0.0, offset),
            textcoords="offset points",
            ha="left",
            va="bottom",
            fontsize=size,
            annotation_clip=False,
            **style,
        )
        offset += 1.3 * size
