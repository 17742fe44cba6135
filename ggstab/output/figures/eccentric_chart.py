"""Eccentric-orbit stability charts with matplotlib's Figure API (no pyplot).

:func:`pitch_chart_figure` draws the (k_P, e) chart of planar pitch (Brereton and
Modi; Zlatoustov et al.): cells coloured by the Floquet verdict about θ = 0 or about
the forced periodic libration, the libration amplitude as labelled contours, and
the first-order references (band edges 1/12 ∓ e/8, the resonance k_P = 1/3).
:func:`eccentric_plane_figure` draws the (k_Y, k_R) plane at one eccentricity with
the circular orbit's exact boundaries on top, so the shrinking of the Lagrange and
DeBra–Delp regions shows. Cells are drawn with ``imshow(interpolation="nearest")``
from a colour table: one verdict is one colour.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.colors import to_rgba_array
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import MaxNLocator
from numpy.typing import NDArray

from ggstab.core.eccentric import PitchChart, PlaneCode
from ggstab.core.rigid.geometry import boundary_curves
from ggstab.output.io.text import visible

#: Amplitude contours (degrees) of the forced libration.
AMPLITUDE_LEVELS_DEG = (0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 45.0, 60.0)

_STABLE = "#b8dfb0"
_UNSTABLE = "#e8756b"
_UNKNOWN = "#d4d4d4"
_NONPHYSICAL = "#f4f4f4"

PITCH_CONVENTION = (
    "Planar pitch in true anomaly ν: (1 + e cos ν) θ'' − 2e sin ν (θ' + 1) "
    "+ 3 k_P sin θ cos θ = 0, k_P = (I1 − I3)/I2.\n"
    "Floquet over one orbit: unstable where |trace of the monodromy| > 2. "
    "Cells at their centres; contours: the forced libration's amplitude."
)

PLANE_CONVENTION = (
    "Each cell is the body I1 : I2 : I3 = (1 − k_R) : (1 − k_R k_Y) : (1 − k_Y). Pitch about its "
    "forced periodic libration,\nroll–yaw by the Floquet multipliers of the linear "
    "periodic-coefficient equations (docs: commands/map). Black: circular-orbit boundaries."
)

_PLANE_COLOURS = {
    PlaneCode.NONPHYSICAL: (_NONPHYSICAL, "no real body"),
    PlaneCode.STABLE: ("#7cc47a", "stable (pitch and roll–yaw)"),
    PlaneCode.PITCH: ("#f2a65a", "pitch unstable about its libration"),
    PlaneCode.PITCH_NO_LIBRATION: ("#bdbdbd", "no unique forced pitch libration"),
    PlaneCode.ROLL_YAW: ("#e8756b", "roll–yaw unstable"),
    PlaneCode.PITCH_AND_ROLL_YAW: ("#b2413a", "pitch and roll–yaw unstable"),
    PlaneCode.NO_LIBRATION_AND_ROLL_YAW: ("#8c6d6a", "no libration; roll–yaw unstable"),
}


def _lut(colours: list[str]) -> NDArray[np.uint8]:
    return np.asarray(np.round(to_rgba_array(colours) * 255).astype(np.uint8), dtype=np.uint8)


def _locators(ax: Any) -> None:
    ax.xaxis.set_major_locator(MaxNLocator(nbins=8, steps=[1, 2, 2.5, 5, 10]))
    ax.yaxis.set_major_locator(MaxNLocator(nbins=8, steps=[1, 2, 2.5, 5, 10]))


def pitch_chart_figure(
    chart: PitchChart,
    *,
    about: str = "periodic",
    title: str | None = None,
    figsize: tuple[float, float] = (10.0, 6.2),
) -> Figure:
    """Draw the (k_P, e) pitch stability chart.

    Parameters
    ----------
    chart : PitchChart
        The evaluated grid.
    about : {"periodic", "zero"}
        Which verdict colours the cells: about the forced periodic libration (what
        the spacecraft does), or the linear equation about θ = 0.
    title : str, optional
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    k, e = chart.k_P, chart.e
    dk = (k[-1] - k[0]) / max(k.size - 1, 1) if k.size > 1 else 1e-3
    de = (e[-1] - e[0]) / max(e.size - 1, 1) if e.size > 1 else 1e-3
    x0, x1 = k[0] - dk / 2, k[-1] + dk / 2
    y0, y1 = e[0] - de / 2, e[-1] + de / 2
    if about == "periodic":
        code = np.where(~chart.known, 2, np.where(chart.periodic_stable, 0, 1))
    else:
        code = np.where(chart.linear_stable, 0, 1)
    fig = Figure(figsize=figsize)
    fig.subplots_adjust(left=0.085, right=0.68, bottom=0.15, top=0.93)
    ax = fig.add_subplot()
    ax.imshow(
        _lut([_STABLE, _UNSTABLE, _UNKNOWN])[code],
        origin="lower",
        extent=(x0, x1, y0, y1),
        interpolation="nearest",
        aspect="auto",
    )
    # Amplitude contours: the periodic libration where known; the first-order
    # formula where it is not computed (the linear chart).
    if about == "periodic" and np.any(chart.known):
        amp = np.degrees(np.where(chart.known, chart.amplitude_rad, np.nan))
        style: Any = "solid"
        amp_label = "libration amplitude, periodic solution"
    else:
        kk, ee = np.meshgrid(k, e)
        with np.errstate(divide="ignore"):
            amp = np.degrees(2.0 * ee / np.abs(3.0 * kk - 1.0))
        style = "dashed"
        amp_label = "amplitude, first order 2e/|3k_P − 1|"
    # No libration contours where k_P < 0: there the orbit is unstable whatever e
    # (the circular orbit's pitch condition k_P > 0), so an amplitude is no design
    # figure, and its lines would read as if that region held stable librations.
    amp = np.where(k[np.newaxis, :] < 0.0, np.nan, amp)
    drawn = amp[~np.isnan(amp)]
    levels = [v for v in AMPLITUDE_LEVELS_DEG if drawn.size and drawn.min() < v < drawn.max()]
    handles: list[Any] = [
        Patch(facecolor=_STABLE, edgecolor="0.3", linewidth=0.5, label="stable (|trace| ≤ 2)"),
        Patch(facecolor=_UNSTABLE, edgecolor="0.3", linewidth=0.5, label="unstable (|trace| > 2)"),
    ]
    if about == "periodic":
        handles.append(
            Patch(
                facecolor=_UNKNOWN,
                edgecolor="0.3",
                linewidth=0.5,
                label="no unique forced libration",
            )
        )
    if levels and k.size > 1 and e.size > 1:
        cs = ax.contour(k, e, amp, levels=levels, colors="0.15", linewidths=0.7, linestyles=style)
        ax.clabel(cs, fmt="%g°", fontsize=7, inline=True)
        handles.append(
            Line2D([], [], color="0.15", linewidth=0.7, linestyle=style, label=amp_label)
        )
    # First-order references.
    ev = np.linspace(max(y0, 0.0), y1, 50)
    if x0 < 1 / 3 < x1:
        ax.axvline(1 / 3, color="#2b5d9c", linewidth=0.9, linestyle=":")
        handles.append(
            Line2D(
                [], [], color="#2b5d9c", linewidth=0.9, linestyle=":", label="resonance k_P = 1/3"
            )
        )
    edge: Any = {"color": "#6a3d9a", "linewidth": 0.8, "linestyle": (0, (4, 2))}
    ax.plot(1 / 12 - ev / 8, ev, **edge)
    ax.plot(1 / 12 + ev / 8, ev, **edge)
    handles.append(Line2D([], [], label="first-order band edges 1/12 ∓ e/8", **edge))
    if x0 < 0.0 < x1:
        ax.axvline(0.0, color="black", linewidth=0.9)
        handles.append(
            Line2D([], [], color="black", linewidth=0.9, label="k_P = 0 (circular boundary)")
        )
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    _locators(ax)
    ax.set_xlabel(r"$k_P = (I_1 - I_3)\,/\,I_2$  (pitch stiffness ratio)")
    ax.set_ylabel("orbit eccentricity e")
    kind = "about the forced periodic libration" if about == "periodic" else "about θ = 0 (linear)"
    ax.set_title(
        visible(title) if title is not None else f"Pitch stability in an eccentric orbit, {kind}",
        fontsize=11,
    )
    fig.legend(
        handles=handles,
        loc="upper left",
        bbox_to_anchor=(0.69, 0.93),
        fontsize=8,
        frameon=False,
        alignment="left",
    )
    fig.text(0.09, 0.012, PITCH_CONVENTION, fontsize=7.5, color="0.25", ha="left", va="bottom")
    return fig


def eccentric_plane_figure(
    k_Y: NDArray[np.float64],
    k_R: NDArray[np.float64],
    codes: NDArray[np.int8],
    eccentricity: float,
    *,
    k_y_range: tuple[float, float],
    k_r_range: tuple[float, float],
    title: str | None = None,
    figsize: tuple[float, float] = (9.4, 6.6),
) -> Figure:
    """Draw the (k_Y, k_R) plane classified in an eccentric orbit.

    Parameters
    ----------
    k_Y, k_R : ndarray
        Cell centres (columns, rows).
    codes : ndarray of int8, shape ``(len(k_R), len(k_Y))``
        :class:`~ggstab.core.eccentric.PlaneCode` values.
    eccentricity : float
    k_y_range, k_r_range : (float, float)
        Edges of the grid.
    title : str, optional
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    (x0, x1), (y0, y1) = k_y_range, k_r_range
    fig = Figure(figsize=figsize)
    fig.subplots_adjust(left=0.095, right=0.665, bottom=0.12, top=0.93)
    ax = fig.add_subplot()
    order = sorted(_PLANE_COLOURS)
    lut = _lut([_PLANE_COLOURS[c][0] for c in order])
    span_ratio = (y1 - y0) / (x1 - x0)
    ax.imshow(
        lut[codes.astype(np.intp)],
        origin="lower",
        extent=(x0, x1, y0, y1),
        interpolation="nearest",
        aspect="equal" if 0.5 <= span_ratio <= 2 else "auto",
    )
    for _, xs, ys in boundary_curves(k_y_range, k_r_range):
        ax.plot(xs, ys, color="black", linewidth=0.9, solid_capstyle="butt")
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    _locators(ax)
    ax.set_xlabel(r"$k_Y = (I_2 - I_3)\,/\,I_1$  (roll stiffness ratio)")
    ax.set_ylabel(r"$k_R = (I_2 - I_1)\,/\,I_3$  (yaw stiffness ratio)")
    ax.set_title(
        visible(title)
        if title is not None
        else f"Gravity-gradient stability in an orbit of eccentricity e = {eccentricity:g}",
        fontsize=11,
    )
    present = set(np.unique(codes).tolist())
    handles: list[Any] = [
        Patch(
            facecolor=_PLANE_COLOURS[c][0],
            edgecolor="0.3",
            linewidth=0.5,
            label=_PLANE_COLOURS[c][1],
        )
        for c in order
        if int(c) in present
    ]
    handles.append(Line2D([], [], color="black", linewidth=0.9, label="circular-orbit boundaries"))
    fig.legend(
        handles=handles,
        loc="upper left",
        bbox_to_anchor=(0.675, 0.93),
        fontsize=8,
        frameon=False,
        alignment="left",
    )
    fig.text(0.095, 0.012, PLANE_CONVENTION, fontsize=7.5, color="0.25", ha="left", va="bottom")
    return fig
