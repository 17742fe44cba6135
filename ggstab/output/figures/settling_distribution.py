"""The figure of ``ggstab sweep --plot-settling``: a settling Monte Carlo at a glance.

A sweep whose base flies hysteresis rods or eddy dampers under a ``[simulation]``
measures, per case, the time the cone of the vertical axis takes from within
``settle_from_deg`` (Y) to within ``settle_to_deg`` (X), each held for an orbit before
the run's end (``sim_settle_days``, :mod:`ggstab.sweep.simulation`), and the largest cone
over the last orbit (``sim_final_cone_deg``). Two panels:

- The empirical distribution of the settling time over all N cases, a step of 1/N at
  each case's time: F(t) = #{cases settled within t} / N. Cases that were not within X
  by the run's end (``inf``) and cases with no settling (not simulated, or the body left
  its starting equilibrium: NaN) are in N but never step, so the curve stops below 1 by
  their share, and the gap is labelled with their counts: the distribution is
  right-censored at the run's end, not renormalized over the cases that settled (which
  would flatter the design). ``[requirement] max_settling_days`` is drawn as a vertical
  line, with the fraction of cases meeting it (settled within it, equal passes, as the
  requirement judges) and its 95 % Wilson interval: the requirement holds only when every
  case meets it, and a Monte Carlo's share says how likely a build is to.
- The final pointing against the settling time, one point per case: cases that settled
  within the requirement, later, and (at the right edge, past the run's end) those never
  within X, so a designer sees whether slow settlers also point worse. The end threshold
  X is drawn across: a final cone close under it means the forced libration's peak sits
  near the threshold, and that case's settling time jumps by orbits with small changes
  (the time is the end of its last excursion beyond X). Spearman's rank correlation over
  the settled cases puts a number on the trend.

matplotlib is imported only by the function that draws.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ggstab.core.types import FloatArray
from ggstab.numerics.proportion import wilson_interval
from ggstab.output.io.text import mathtext, visible
from ggstab.sweep.simulation import SETTLE_DAYS

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ggstab.sweep.run import RowSink
    from ggstab.sweep.spec import SweepSpec

#: The column of the final pointing drawn against the settling time.
FINAL_CONE = "sim_final_cone_deg"
DPI = 150.0
#: Okabe–Ito blue, orange, vermillion and bluish green.
MET_COLOUR = "#0072B2"
LATE_COLOUR = "#E69F00"
NEVER_COLOUR = "#D55E00"
REQUIRED_COLOUR = "#CC79A7"
CDF_COLOUR = "#0072B2"
#: Space past the run's end (fraction of the run) where the unsettled cases are drawn.
_BEYOND = 0.08


@dataclass(frozen=True)
class SettlingCases:
    """The settling of a sweep's cases and what it was measured against.

    Attributes
    ----------
    name : str
        The spec's name (user text: escaped when drawn).
    settle_days : ndarray, shape (N,)
        Per case: the settling time (days), ``inf`` when not within ``to_deg`` by the
        run's end, NaN when there is none (not simulated, or the motion left its
        starting equilibrium).
    final_cone_deg : ndarray, shape (N,)
        Per case: the largest cone over the last orbit (NaN when not simulated).
    from_deg, to_deg : float
        The thresholds Y and X of ``[simulation] settle_from_deg`` and ``settle_to_deg``.
    run_orbits : float
        The run's length, ``[simulation] orbits``.
    run_days : float or None
        The run's length in days, None when the sweep varies the orbit (each case's
        run then lasts its own number of days).
    max_settling_days : float or None
        ``[requirement] max_settling_days``.
    """

    name: str
    settle_days: FloatArray
    final_cone_deg: FloatArray
    from_deg: float
    to_deg: float
    run_orbits: float
    run_days: float | None
    max_settling_days: float | None

    @property
    def n(self) -> int:
        """Cases."""
        return int(self.settle_days.size)


@dataclass(frozen=True)
class SettlingCounts:
    """How a sweep's cases settled.

    Attributes
    ----------
    n : int
        Cases.
    settled : int
        Within ``to_deg`` by the run's end (a finite settling time).
    not_within : int
        Not within ``to_deg`` by the run's end.
    not_measured : int
        No settling: not simulated, or the motion left its starting equilibrium.
    meeting : int or None
        Settled within ``max_settling_days`` (equal passes); None without it.
    """

    n: int
    settled: int
    not_within: int
    not_measured: int
    meeting: int | None


def settling_counts(settle_days: FloatArray, max_days: float | None) -> SettlingCounts:
    """Count the cases that settled, that did not by the run's end, that have no settling.

    Parameters
    ----------
    settle_days : ndarray
        Per case, as :attr:`SettlingCases.settle_days`.
    max_days : float or None
        The requirement: a case meets it when it settled within it (``<=``).
    """
    days = np.asarray(settle_days, dtype=np.float64)
    finite = np.isfinite(days)
    return SettlingCounts(
        n=int(days.size),
        settled=int(finite.sum()),
        not_within=int(np.isposinf(days).sum()),
        not_measured=int(np.isnan(days).sum()),
        meeting=None if max_days is None else int((finite & (days <= max_days)).sum()),
    )


def settling_cdf(settle_days: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Return the steps of the empirical distribution of the settling time over all cases.

    ``F(t) = #{cases with a settling time <= t} / N``, N counting every case: the
    unsettled and unmeasured ones never step, so F ends at ``settled / N``.

    Returns
    -------
    (ndarray, ndarray)
        The settled cases' times, sorted, and F just after each (``k / N``, k = 1 ...);
        equal times give one step each, to the same height after the last of them.
    """
    days = np.asarray(settle_days, dtype=np.float64)
    times = np.sort(days[np.isfinite(days)])
    n = max(days.size, 1)
    # F after a time counts every case settled at it: the last of equal times' rank.
    heights = np.searchsorted(times, times, side="right") / n
    return times, np.asarray(heights, dtype=np.float64)


def settling_quantile(settle_days: FloatArray, q: float) -> float:
    """Return the q-quantile of the settling time over all cases (inf past the settled ones).

    The smallest settling time t with ``F(t) >= q`` (the empirical distribution's inverse,
    every case counted); ``inf`` when fewer than a share q of the cases settled.
    """
    times, heights = settling_cdf(settle_days)
    reached = np.nonzero(heights >= q - 1e-12)[0]
    return float(times[reached[0]]) if reached.size else math.inf


def spearman(x: FloatArray, y: FloatArray) -> float:
    """Return Spearman's rank correlation of paired samples (NaN below 3 pairs).

    Pearson's correlation of the ranks, ties given their mean rank (C. Spearman, *Amer. J.
    Psychol.* 15, 72–101, 1904).
    """
    if x.size < 3:
        return math.nan
    from scipy.stats import rankdata

    rx, ry = rankdata(x), rankdata(y)
    if np.ptp(rx) == 0.0 or np.ptp(ry) == 0.0:
        return math.nan
    return float(np.corrcoef(rx, ry)[0, 1])


class SettlingRows:
    """Keeps a sweep's settling columns as its chunks of rows go by (a ``RowSink``).

    Parameters
    ----------
    then : RowSink, optional
        Where the rows go on to (a rows file, stdout), unchanged.
    """

    def __init__(self, then: RowSink | None = None) -> None:
        self.then = then
        self.days: list[FloatArray] = []
        self.cones: list[FloatArray] = []

    def write(
        self, start: int, values: dict[str, np.ndarray], cols: dict[str, np.ndarray]
    ) -> None:
        """Keep the chunk's settling and final cone, then pass the rows on."""
        for name, into in ((SETTLE_DAYS, self.days), (FINAL_CONE, self.cones)):
            into.append(np.asarray(np.ma.filled(cols[name], np.nan), dtype=np.float64))
        if self.then is not None:
            self.then.write(start, values, cols)

    def cases(self, spec: SweepSpec) -> SettlingCases:
        """Return the cases kept, with the spec's thresholds, run and requirement."""
        sim = spec.simulation
        assert sim is not None
        assert spec.base.orbit is not None
        settings = sim.settings
        orbit_varies = any(path.target[0] == "orbit" for path in spec.paths)
        return SettlingCases(
            name=spec.name,
            settle_days=_joined(self.days),
            final_cone_deg=_joined(self.cones),
            from_deg=settings.settle_from_deg,
            to_deg=settings.settle_to_deg,
            run_orbits=settings.orbits,
            run_days=None
            if orbit_varies
            else settings.orbits * spec.base.orbit.period_s / 86400.0,
            max_settling_days=spec.requirement.max_settling_days,
        )


def _joined(parts: Sequence[FloatArray]) -> FloatArray:
    return np.concatenate(parts) if parts else np.zeros(0)


def settling_figure(cases: SettlingCases, *, dpi: float = DPI) -> Figure:
    """Draw the distribution of the settling time and the final pointing against it.

    Parameters
    ----------
    cases : SettlingCases
    dpi : float
        Resolution the figure will be saved at.

    Returns
    -------
    matplotlib.figure.Figure
        The distribution (left) and the final cone against the settling time (right).
    """
    from matplotlib.figure import Figure

    counts = settling_counts(cases.settle_days, cases.max_settling_days)
    fig = Figure(figsize=(12.0, 5.0), dpi=dpi, layout="constrained")
    left, right = fig.subplots(1, 2, width_ratios=[1.0, 1.0])
    end = _axis_end(cases)
    _draw_distribution(left, cases, counts, end)
    _draw_pointing(right, cases, counts, end)
    run = _run_words(cases)
    fig.suptitle(
        f"{mathtext(visible(cases.name))} — {counts.n} case{'s' if counts.n != 1 else ''}: "
        f"settling from {cases.from_deg:g}° to within {cases.to_deg:g}° over a run of {run}",
        x=0.01,
        ha="left",
        fontsize=11,
        fontweight="bold",
    )
    return fig


def _run_words(cases: SettlingCases) -> str:
    orbits = f"{cases.run_orbits:g} orbits"
    return orbits if cases.run_days is None else f"{cases.run_days:.3g} days ({orbits})"


def _axis_end(cases: SettlingCases) -> float:
    """Return the run's end on the time axis (days): the run, or the slowest case."""
    if cases.run_days is not None:
        return cases.run_days
    finite = cases.settle_days[np.isfinite(cases.settle_days)]
    return float(finite.max()) * 1.02 if finite.size and finite.max() > 0.0 else 1.0


def _time_label(cases: SettlingCases) -> str:
    return f"days from {cases.from_deg:g}° to within {cases.to_deg:g}°"


def _draw_distribution(ax: Axes, cases: SettlingCases, counts: SettlingCounts, end: float) -> None:
    times, heights = settling_cdf(cases.settle_days)
    # The steps from F = 0 at t = 0, held at the settled share to the run's end.
    x = np.concatenate([[0.0], times, [end]])
    y = 100.0 * np.concatenate([[0.0], heights, [heights[-1] if heights.size else 0.0]])
    (line,) = ax.step(x, y, where="post", color=CDF_COLOUR, lw=1.6, label="settled within t")
    ax.axhline(100.0, color="0.55", lw=0.7, ls=":", zorder=0)
    _run_end(ax, end)
    settled_pct = 100.0 * counts.settled / max(counts.n, 1)
    handles: list[Any] = [line]
    if counts.not_within + counts.not_measured:
        # The gap to 100 %, at the run's end: the cases the curve never counts.
        (gap,) = ax.plot(
            [end, end], [settled_pct, 100.0], color=NEVER_COLOUR, lw=4.0, solid_capstyle="butt"
        )
        words = []
        if counts.not_within:
            words.append(
                f"{counts.not_within} not within {cases.to_deg:g}° by the run's end, "
                f"{_run_words(cases)}"
            )
        if counts.not_measured:
            words.append(
                f"{counts.not_measured} with no settling (not simulated, or left the "
                "starting equilibrium)"
            )
        gap.set_label("\n".join(words))
        handles.append(gap)
    median = settling_quantile(cases.settle_days, 0.5)
    p90 = settling_quantile(cases.settle_days, 0.9)
    notes = [f"median {_days(median, cases)}, 90th percentile {_days(p90, cases)}"]
    limit = cases.max_settling_days
    if limit is not None and counts.meeting is not None:
        low, high = wilson_interval(counts.meeting, counts.n) if counts.n else (0.0, 1.0)
        ax.axvline(limit, color=REQUIRED_COLOUR, lw=1.3, ls="--", zorder=1)
        share = 100.0 * counts.meeting / max(counts.n, 1)
        ax.plot([limit], [share], "o", color=REQUIRED_COLOUR, ms=5, zorder=3)
        ax.annotate(
            f"required ≤ {limit:g} days:\n{counts.meeting} of {counts.n} meet it "
            f"({share:.0f} %;\n95 % interval {100 * low:.0f}–{100 * high:.0f} %)",
            xy=(limit, share),
            xytext=(8, -6),
            textcoords="offset points",
            ha="left",
            va="top",
            fontsize=8,
            color="0.15",
            bbox={"boxstyle": "round,pad=0.25", "facecolor": "white", "alpha": 0.9, "lw": 0},
        )
        verdict = "met" if counts.meeting == counts.n else "NOT met (every case must meet it)"
        notes.append(f"requirement: {verdict}")
    ax.set_title("\n".join(notes), fontsize=8.5, loc="left")
    ax.set_xlim(0.0, end * (1.0 + _BEYOND))
    ax.set_ylim(0.0, 104.0)
    ax.set_xlabel(_time_label(cases), fontsize=9)
    ax.set_ylabel("cases settled within that time (% of all cases)", fontsize=9)
    ax.tick_params(labelsize=8)
    ax.grid(True, color="0.9", lw=0.5)
    ax.legend(
        handles=handles,
        fontsize=7.5,
        loc="lower right",
        frameon=True,
        framealpha=0.9,
        edgecolor="none",
    )


def _draw_pointing(ax: Axes, cases: SettlingCases, counts: SettlingCounts, end: float) -> None:
    days, cone = cases.settle_days, cases.final_cone_deg
    limit = cases.max_settling_days
    finite = np.isfinite(days)
    met = finite & (days <= limit) if limit is not None else finite
    late = finite & ~met
    never = np.isposinf(days)
    beyond = end * (1.0 + 0.5 * _BEYOND)
    within = "settled" if limit is None else f"settled within {limit:g} days"
    later = "" if limit is None else f"settled later than {limit:g} days"
    never_label = f"never within {cases.to_deg:g}° (drawn past the run's end)"
    groups: list[tuple[Any, FloatArray, str, str, str]] = [
        (met, days, MET_COLOUR, "o", within),
        (late, days, LATE_COLOUR, "o", later),
        (never, np.full(days.shape, beyond), NEVER_COLOUR, "X", never_label),
    ]
    for mask, x, colour, marker, label in groups:
        if mask.any():
            ax.scatter(
                x[mask],
                cone[mask],
                s=18 if marker == "o" else 34,
                color=colour,
                marker=marker,
                alpha=0.8,
                lw=0.3,
                edgecolors="white",
                label=f"{label} ({int(mask.sum())})",
                zorder=3,
            )
    if limit is not None:
        ax.axvline(limit, color=REQUIRED_COLOUR, lw=1.3, ls="--", zorder=1)
    ax.axhline(cases.to_deg, color="0.35", lw=0.8, ls="--", zorder=1)
    side = ax.secondary_yaxis("right")
    side.set_yticks([cases.to_deg], labels=[f"to {cases.to_deg:g}°"])
    side.tick_params(labelsize=7.5, length=2)
    shown = cone[(finite | never) & np.isfinite(cone)]
    top = max(float(shown.max()) if shown.size else 0.0, cases.to_deg)
    ax.set_ylim(0.0, 1.12 * top)
    ax.set_xlim(0.0, end * (1.0 + _BEYOND))
    _run_end(ax, end)
    rho = spearman(days[finite], cone[finite])
    trend = (
        f"rank correlation (Spearman) over the {counts.settled} settled: ρ = {rho:+.2f}"
        "\n(ρ > 0: the slower settlers also point worse)"
        if math.isfinite(rho)
        else "too few settled cases for a rank correlation"
    )
    ax.set_title(
        f"final pointing against settling, one point per case\n{trend}", fontsize=8.5, loc="left"
    )
    ax.set_xlabel(_time_label(cases), fontsize=9)
    ax.set_ylabel("largest cone over the last orbit (°)", fontsize=9)
    ax.tick_params(labelsize=8)
    ax.grid(True, color="0.9", lw=0.5)
    ax.legend(fontsize=7.5, loc="lower right", frameon=True, framealpha=0.9, edgecolor="none")


def _run_end(ax: Axes, end: float) -> None:
    """Draw the run's end: a dotted line, and the band past it shaded and named."""
    ax.axvline(end, color="0.4", lw=0.8, ls=":", zorder=1)
    ax.axvspan(end, end * (1.0 + _BEYOND), color="0.94", lw=0, zorder=0)
    ax.text(
        end * (1.0 + 0.5 * _BEYOND),
        0.5,
        "past the run's end",
        transform=ax.get_xaxis_transform(),
        rotation=90,
        ha="center",
        va="center",
        fontsize=7,
        color="0.3",
    )


def _days(value: float, cases: SettlingCases) -> str:
    if math.isfinite(value):
        return f"{value:.3g} days"
    return f"beyond the run ({_run_words(cases)})"
