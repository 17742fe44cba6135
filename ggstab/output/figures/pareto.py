"""The picture of a design search: its candidates, the Pareto front and the optimum.

:func:`pareto_figure` draws a :class:`~ggstab.design.result.DesignResult` by the number
of its objectives:

- two: every sampled candidate in the plane of the objectives, the feasible ones solid
  and the infeasible ones faint, coloured by the one requirement they miss (grey:
  several), the front as the boundary of what it attains (a step line through its
  designs: the region beyond it in both objectives is dominated), and the optimum (the
  front's best in the first objective) starred;
- more than two: the same for each pair of objectives, a lower-triangular matrix of
  panels (a projection of the front is no longer a step line, so its designs are
  marked, not joined);
- one: the objective against the first design variable, feasible candidates solid,
  and, with one variable, the intervals of the variable where the sampled candidates
  are feasible shaded (with several variables a projection has no such intervals).

Axis labels are the objectives' labels (with their units) and say which way is better.
matplotlib is imported only by the function that draws.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ggstab.design.problem import OBJECTIVES
from ggstab.design.result import DesignResult
from ggstab.output.figures.region_map import parameter_name
from ggstab.output.io.text import mathtext, shortened, visible

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ggstab.design.problem import Objective

DPI = 150.0
#: Longest name in a title before it is shortened with "…".
TITLE_CHARS = 60
#: Longest title (name and counts) on one line of the 8-inch figure at 11 pt bold.
TITLE_LINE = 72
#: Okabe–Ito blue (feasible), grey (infeasible), vermillion (front), and the optimum's.
FEASIBLE_COLOUR = "#0072B2"
INFEASIBLE_COLOUR = "0.6"
FRONT_COLOUR = "#D55E00"
OPTIMUM_COLOUR = "#E69F00"
SHADE_COLOUR = "#009E73"


def path_label(path: str) -> str:
    """Return a path as an axis says it: ``boom length (m)`` for ``...boom.length_m``.

    The component (or damper, or design variable) it belongs to stays in the words: a
    bare ``length`` would not say whose.
    """
    name, unit = parameter_name(path)
    parts = path.split(".")
    if len(parts) >= 4 and parts[:2] == ["spacecraft", "components"]:
        name = f"{parts[2]} {name}"
    elif len(parts) >= 3 and parts[0] == "damper":
        name = f"{parts[1]} {name}"
    return f"{name} ({unit})" if unit else name


def _label(o: Objective, *, short: bool = False) -> str:
    # A panel of the matrix is narrow: "(min)" says there what "(lower is better)" says.
    if short:
        better = "min" if o.sense == "min" else "max"
    else:
        better = "lower is better" if o.sense == "min" else "higher is better"
    # A named objective's label carries its unit; a variable's path is said in words.
    label = o.label if o.name in OBJECTIVES else path_label(o.name)
    return f"{mathtext(label)} ({better})"


def _column(result: DesignResult, name: str) -> np.ndarray:
    return np.asarray(result.candidates[name], dtype=np.float64)


def _flags(result: DesignResult) -> np.ndarray:
    return np.asarray(result.candidates["feasible"], dtype=bool)


def _title(result: DesignResult) -> str:
    p = result.problem
    n = len(_flags(result))
    feasible = int(_flags(result).sum())
    name = mathtext(shortened(visible(p.name), TITLE_CHARS))
    what = f"{n} candidate{'s' if n != 1 else ''}, {feasible} feasible"
    if len(p.objectives) > 1:
        what += f", {len(result.front)} on the front"
    if not result.feasible and result.binding:
        what += f"; binding: {mathtext(', '.join(result.binding))}"
    # A long title takes two lines rather than running off the figure's edge.
    return f"{name} — {what}" if len(name) + len(what) <= TITLE_LINE else f"{name}\n{what}"


#: Faint colours of the infeasible candidates by the one requirement they miss, in the
#: order first seen (Okabe–Ito reddish purple, bluish green, yellow, and a brown: none a
#: blue like the feasible ones'); grey for several (or one past the palette).
MISS_COLOURS = ("#CC79A7", "#009E73", "#E0C000", "#8C564B")


def misses(result: DesignResult) -> list[str | None]:
    """Return, per candidate, the one requirement it misses, ``""`` for several, None if feasible.

    A requirement is missed where its slack (``slack_<name>``) is negative; a slack not
    judged (NaN: a simulated requirement of a candidate not simulated) is not a miss.
    """
    names = [k.removeprefix("slack_") for k in result.candidates if k.startswith("slack_")]
    ok = _flags(result)
    out: list[str | None] = []
    with np.errstate(invalid="ignore"):
        missed = {
            n: np.asarray(result.candidates[f"slack_{n}"], dtype=np.float64) < 0.0 for n in names
        }
    for i in range(len(ok)):
        if ok[i]:
            out.append(None)
            continue
        which = [n for n in names if missed[n][i]]
        out.append(which[0] if len(which) == 1 else "")
    return out


def _scatter(
    ax: Axes, x: np.ndarray, y: np.ndarray, ok: np.ndarray, missed: list[str | None]
) -> None:
    finite = np.isfinite(x) & np.isfinite(y)
    labels = np.array(["" if m is None else m for m in missed], dtype=object)
    order = list(dict.fromkeys(m for m in missed if m))  # the requirements, as first seen
    colours = {name: MISS_COLOURS[k] for k, name in enumerate(order) if k < len(MISS_COLOURS)}
    for name in [*order, ""]:
        group = finite & ~ok & (labels == name)
        if name in order and name not in colours:
            continue  # past the palette: drawn grey with the several
        if name == "":
            group = finite & ~ok & np.array([lab == "" or lab not in colours for lab in labels])
        if not group.any():
            continue
        what = f"misses {mathtext(name)}" if name else "misses several"
        ax.scatter(
            x[group], y[group], s=10, color=colours.get(name, INFEASIBLE_COLOUR),
            alpha=0.55 if name in colours else 0.35, lw=0,
            label=f"{what} ({int(group.sum())})", zorder=2,
        )  # fmt: skip
    good = finite & ok
    ax.scatter(
        x[good], y[good], s=14, color=FEASIBLE_COLOUR, alpha=0.8, lw=0,
        label=f"feasible ({int(good.sum())})", zorder=3,
    )  # fmt: skip


def _optimum(ax: Axes, x: float, y: float) -> None:
    ax.scatter(
        [x], [y], marker="*", s=220, color=OPTIMUM_COLOUR, edgecolor="black", lw=0.8,
        label="optimum", zorder=6,
    )  # fmt: skip


def _pair(ax: Axes, result: DesignResult, i: int, j: int, *, step: bool, legend: bool) -> None:
    """Draw objective ``i`` (x) against ``j`` (y)."""
    p = result.problem
    ox, oy = p.objectives[i], p.objectives[j]
    _scatter(
        ax, _column(result, ox.name), _column(result, oy.name), _flags(result), misses(result)
    )
    if result.front:
        fx = np.array([d.objectives[ox.name] for d in result.front])
        fy = np.array([d.objectives[oy.name] for d in result.front])
        if step:
            order = np.argsort(fx, kind="stable")
            # The attained boundary: from each design along x to the next one's value,
            # then to its y (for a maximized x the step is taken before moving along x).
            ax.step(
                fx[order], fy[order], where="post" if ox.sense == "min" else "pre",
                color=FRONT_COLOUR, lw=1.4, zorder=4,
            )  # fmt: skip
        ax.plot(
            fx, fy, ls="none", marker="o", ms=5, mfc="white", mec=FRONT_COLOUR, mew=1.4,
            label=f"Pareto front ({len(result.front)})", zorder=5,
        )  # fmt: skip
    if result.optimum is not None:
        _optimum(ax, result.optimum.objectives[ox.name], result.optimum.objectives[oy.name])
    ax.set_xlabel(_label(ox, short=not step))
    ax.set_ylabel(_label(oy, short=not step))
    ax.grid(True, lw=0.4, alpha=0.5)
    if legend:
        ax.legend(loc="best", fontsize=8, framealpha=0.9)


def _feasible_runs(x: np.ndarray, ok: np.ndarray) -> list[tuple[float, float]]:
    """Return the intervals of ``x`` (sorted) over which consecutive candidates are feasible.

    Each interval runs from its first feasible candidate to its last one.
    """
    order = np.argsort(x, kind="stable")
    xs, flags = x[order], ok[order]
    runs, start = [], None
    for k, flag in enumerate(flags.tolist()):
        if flag and start is None:
            start = k
        if not flag and start is not None:
            runs.append((float(xs[start]), float(xs[k - 1])))
            start = None
    if start is not None:
        runs.append((float(xs[start]), float(xs[-1])))
    return runs


def _single(ax: Axes, result: DesignResult) -> None:
    p = result.problem
    o, v = p.objectives[0], p.variables[0]
    x = _column(result, v.path.text)
    y = _column(result, o.name)
    ok = _flags(result)
    if len(p.variables) == 1:
        finite = np.isfinite(x)
        xs, oks = x[finite], ok[finite]
        if result.optimum is not None:
            # The polished optimum is feasible too, often past the last feasible sample
            # (on the requirement's edge): the shading reaches it.
            xs = np.append(xs, result.optimum.variables[v.path.text])
            oks = np.append(oks, True)
        for k, (lo, hi) in enumerate(_feasible_runs(xs, oks)):
            ax.axvspan(
                lo, hi, color=SHADE_COLOUR, alpha=0.12, lw=0, zorder=0,
                label="feasible interval" if k == 0 else None,
            )  # fmt: skip
    _scatter(ax, x, y, ok, misses(result))
    if result.optimum is not None:
        _optimum(ax, result.optimum.variables[v.path.text], result.optimum.objectives[o.name])
    ax.set_xlabel(mathtext(path_label(v.path.text)))
    ax.set_ylabel(_label(o))
    pad = 0.02 * (v.high - v.low)  # the bounds in view, a marker on one whole
    ax.set_xlim(v.low - pad, v.high + pad)
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.legend(loc="best", fontsize=8, framealpha=0.9)


def pareto_figure(result: DesignResult, *, dpi: float = DPI) -> Figure:
    """Draw a design search's candidates, its front and its optimum.

    Parameters
    ----------
    result : DesignResult
        Its ``candidates`` must hold each objective's column and ``feasible``.
    dpi : float
        Resolution the figure will be saved at.

    Returns
    -------
    matplotlib.figure.Figure
        One panel for one or two objectives; for k > 2 a (k − 1) × (k − 1) lower
        triangle of panels, objective c against objective r + 1 in row r, column c.
    """
    from matplotlib.figure import Figure

    k = len(result.problem.objectives)
    if k <= 2:
        fig = Figure(figsize=(8.0, 5.5), dpi=dpi, layout="constrained")
        ax = fig.subplots()
        if k == 1:
            _single(ax, result)
        else:
            _pair(ax, result, 0, 1, step=True, legend=True)
    else:
        size = 3.2 * (k - 1)
        fig = Figure(figsize=(size + 1.0, size), dpi=dpi, layout="constrained")
        axes = fig.subplots(k - 1, k - 1, squeeze=False)
        for r in range(k - 1):
            for c in range(k - 1):
                if c > r:
                    axes[r][c].axis("off")  # the empty triangle: the legend's place
                    continue
                _pair(axes[r][c], result, c, r + 1, step=False, legend=False)
        # The legend in the empty corner, where it covers no candidate.
        handles, labels = axes[0][0].get_legend_handles_labels()
        axes[0][k - 2].legend(handles, labels, loc="upper right", fontsize=9, framealpha=0.9)
    fig.suptitle(_title(result), x=0.01, ha="left", fontsize=11, fontweight="bold")
    return fig
