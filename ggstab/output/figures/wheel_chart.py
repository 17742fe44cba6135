"""Stability of one spacecraft against its pitch wheel's momentum (``map --plane wheel``).

x is the wheel momentum (h in N m s when the orbit is known, else H = h / (I2 Ω)), y the
largest growth rate of the six characteristic roots over Ω (closed form). The stable
intervals (exact, from :func:`~ggstab.core.gyrostat.wheel.stable_intervals`) are shaded:
green where K is positive definite, blue and hatched where the stability is
gyroscopic only (destroyed by dissipation); their ends are marked and labelled.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from numpy.typing import ArrayLike

from ggstab.core.gyrostat.wheel import StableInterval, wheel_max_real
from ggstab.core.rigid.regions import REGIONS, Region
from ggstab.output.io.text import mathtext, visible

#: Samples of the growth-rate curve (the interval ends are added exactly).
SAMPLES = 2001


def wheel_chart(
    moments: ArrayLike,
    intervals: Sequence[StableInterval],
    H_range: tuple[float, float],
    *,
    name: str,
    scale: float | None = None,
    configured_H: float | None = 0.0,
    title: str | None = None,
    figsize: tuple[float, float] = (9.4, 5.2),
) -> Figure:
    """Draw growth rate against wheel momentum with the stable intervals shaded.

    Parameters
    ----------
    moments : array_like, shape (3,)
        Principal moments (I1, I2, I3) on (o1, o2, o3).
    intervals : sequence of StableInterval
        The stable intervals in H (from ``stable_intervals``).
    H_range : (float, float)
        Range of H drawn.
    name : str
        Spacecraft name (shown literally).
    scale : float, optional
        ``I2 Ω`` in N m s: the x axis is then h = H · scale, with H on the top axis.
    configured_H : float or None, optional
        The wheel momentum ratio as configured, marked by a line (None: not marked,
        e.g. a wheel given in N m s without an orbit to convert it).
    title : str, optional
    figsize : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    m = np.asarray(moments, dtype=np.float64)
    i1, i2, i3 = (float(x) for x in m)
    lo, hi = H_range
    ends = [e for i in intervals for e in (i.low, i.high)]
    big_h = np.unique(np.concatenate([np.linspace(lo, hi, SAMPLES), ends]))
    growth = wheel_max_real((i2 - i1) / i3, (i2 - i3) / i1, big_h, k_P=(i1 - i3) / i2)
    k = 1.0 if scale is None else scale
    x = big_h * k

    fig = Figure(figsize=figsize)
    fig.subplots_adjust(left=0.09, right=0.72, bottom=0.19, top=0.80)
    ax = fig.add_subplot()
    gyro = REGIONS[Region.DEBRA_DELP].colour
    stiff = REGIONS[Region.LAGRANGE].colour
    top = max(float(np.nanmax(growth)) * 1.12, 0.05)
    for i in intervals:
        weak = i.code == Region.DEBRA_DELP
        ax.axvspan(
            i.low * k,
            i.high * k,
            facecolor=gyro if weak else stiff,
            alpha=0.28,
            hatch="////" if weak else None,
            edgecolor=gyro if weak else "none",
            linewidth=0,
        )
        for end, clipped, side in (
            (i.low, i.clipped_low, "left"),
            (i.high, i.clipped_high, "right"),
        ):
            if clipped:
                continue
            ax.axvline(end * k, color="0.2", linewidth=0.7, linestyle="--")
            ax.text(
                end * k,
                top * 0.98,
                f" {end * k:.4g} ",
                rotation=90,
                ha="right" if side == "left" else "left",
                va="top",
                fontsize=7.5,
                color="0.15",
            )
    ax.plot(x, growth, color="black", linewidth=1.1)
    if configured_H is not None:
        ax.axvline(configured_H * k, color="#D55E00", linewidth=1.4)
    ax.set_xlim(lo * k, hi * k)
    ax.set_ylim(0.0, top)
    ax.set_ylabel("largest growth rate Re λ / Ω")
    if scale is None:
        ax.set_xlabel("wheel momentum ratio H = h / (I₂ Ω)")
    else:
        ax.set_xlabel("pitch wheel momentum h (N m s, + along the orbit normal)")

        def to_ratio(v: Any) -> Any:
            return np.asarray(v, dtype=np.float64) / k

        def to_momentum(v: Any) -> Any:
            return np.asarray(v, dtype=np.float64) * k

        top_axis = ax.secondary_xaxis("top", functions=(to_ratio, to_momentum))
        top_axis.set_xlabel("H = h / (I₂ Ω)", fontsize=9)
    ax.grid(True, color="0.85", linewidth=0.5)
    ax.set_title(
        visible(title)
        if title is not None
        else f"{mathtext(name)}: stability against wheel momentum",
        fontsize=11,
    )
    handles = [
        Patch(facecolor=stiff, alpha=0.28, label="stable (K positive definite)"),
        Patch(
            facecolor=gyro,
            alpha=0.28,
            hatch="////",
            edgecolor=gyro,
            label="stable, gyroscopic only:\ndestroyed by dissipation",
        ),
        Line2D([], [], color="black", linewidth=1.1, label="largest growth rate"),
        Line2D(
            [], [], color="0.2", linewidth=0.7, linestyle="--", label="interval end (critical)"
        ),
    ]
    if configured_H is not None:
        handles.append(Line2D([], [], color="#D55E00", linewidth=1.4, label="as configured"))
    fig.legend(
        handles=handles, loc="upper left", bbox_to_anchor=(0.73, 0.80), fontsize=8, frameon=False
    )
    fig.text(
        0.09,
        0.012,
        f"I1, I2, I3 = {i1:.6g}, {i2:.6g}, {i3:.6g} (roll, pitch, yaw axes). The wheel "
        "leaves pitch alone; roll–yaw: det(Mλ² + Gλ + K) = 0 with\n"
        "g = I1 + I3 − I2 − h, K = diag(4(I2 − I3) + h, I2 − I1 + h) (h over Ω). "
        "Interval ends are exact roots of the closed-form conditions.",
        fontsize=7.5,
        color="0.25",
        ha="left",
        va="bottom",
    )
    return fig
