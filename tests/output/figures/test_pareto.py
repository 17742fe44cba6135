"""The design search's picture: the front's attained step, the optimum, the panels."""

from __future__ import annotations

import io
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from design_results import LENGTH, TIP, result

from ggstab.output.figures.pareto import (
    FRONT_COLOUR,
    INFEASIBLE_COLOUR,
    MISS_COLOURS,
    _feasible_runs,
    misses,
    pareto_figure,
    path_label,
)
from ggstab.output.figures.saving import save


def _front_line(ax: object) -> tuple[np.ndarray, str]:
    from matplotlib.colors import to_hex

    (line,) = [
        ln
        for ln in ax.get_lines()  # type: ignore[attr-defined]
        if ln.get_linestyle() != "None" and to_hex(ln.get_color()) == FRONT_COLOUR.lower()
    ]
    return np.asarray(line.get_xydata()), line.get_drawstyle()


def test_two_objectives_draw_the_front_as_its_attained_step(tmp_path: Path) -> None:
    r = result(tmp_path, n=200)
    fig = pareto_figure(r)
    (ax,) = fig.axes
    xy, style = _front_line(ax)
    mass = np.array([d.objectives["mass_kg"] for d in r.front])
    length = np.array([d.objectives[LENGTH] for d in r.front])
    order = np.argsort(mass)
    # Each design's level held to the next design's mass, then down to its level.
    np.testing.assert_array_equal(xy, np.column_stack([mass[order], length[order]]))
    assert style == "steps-post"
    # The step bounds what the front attains: no feasible candidate lies below it.
    ok = r.candidates["feasible"]
    for m, ell in zip(r.candidates["mass_kg"][ok], r.candidates[LENGTH][ok], strict=True):
        attained = length[mass <= m]
        assert attained.size == 0 or ell >= attained.min()
    assert "lower is better" in ax.get_xlabel() and "total mass (kg)" in ax.get_xlabel()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    n_ok = int(ok.sum())
    assert labels == [
        f"misses min_margin ({200 - n_ok})",
        f"feasible ({n_ok})",
        f"Pareto front ({len(r.front)})",
        "optimum",
    ]


def test_the_optimum_is_starred_where_it_is(tmp_path: Path) -> None:
    r = result(tmp_path)
    (ax,) = pareto_figure(r).axes
    assert r.optimum is not None
    star = ax.collections[-1]
    np.testing.assert_array_equal(
        star.get_offsets()[0], [r.optimum.objectives["mass_kg"], r.optimum.objectives[LENGTH]]
    )


def test_infeasible_candidates_are_faint(tmp_path: Path) -> None:
    from matplotlib.colors import to_rgba

    r = result(tmp_path, feasible=False)
    fig = pareto_figure(r)
    (ax,) = fig.axes
    faint = ax.collections[0]
    assert len(faint.get_offsets()) == 64
    assert tuple(faint.get_facecolor()[0][:3]) == to_rgba(MISS_COLOURS[0])[:3]
    assert faint.get_alpha() < 0.6
    assert "binding: min_margin" in fig.get_suptitle()


def test_three_objectives_make_a_lower_triangle_of_pairs(tmp_path: Path) -> None:
    r = result(tmp_path, ("mass_kg", LENGTH, "margin"))
    fig = pareto_figure(r)
    shown = [ax for ax in fig.axes if ax.axison]
    (corner,) = [ax for ax in fig.axes if not ax.axison]
    assert len(fig.axes) == 4 and len(shown) == 3
    # The legend sits in the empty corner, over no candidate.
    assert corner.get_legend() is not None
    assert all(ax.get_legend() is None for ax in shown)
    pairs = {(ax.get_xlabel().split(" (")[0], ax.get_ylabel().split(" (")[0]) for ax in shown}
    assert pairs == {
        ("total mass", "boom length"),
        ("total mass", "margin"),
        ("boom length", "margin"),
    }
    assert shown[1].get_ylabel().endswith("(max)")  # a narrow panel: (max), not a phrase


def test_one_objective_is_drawn_against_the_first_variable(tmp_path: Path) -> None:
    r = result(tmp_path, ("mass_kg",))
    (ax,) = pareto_figure(r).axes
    assert ax.get_xlabel() == "tip mass (kg)"  # the path in words, whose mass it is kept
    low, high = ax.get_xlim()
    assert low < 0.05 and high > 0.5  # the bounds and a marker on them in view


def test_with_one_variable_the_feasible_intervals_are_shaded(tmp_path: Path) -> None:
    r = result(tmp_path, ("mass_kg",))
    p = replace(r.problem, variables=r.problem.variables[:1])
    x = np.array([0.1, 0.2, 0.3, 0.4, 0.45])
    ok = np.array([True, True, False, True, True])
    columns = {TIP: x, "mass_kg": 4 + x, "feasible": ok, "on_front": ~ok}
    r = replace(r, problem=p, candidates=columns, optimum=None)
    (ax,) = pareto_figure(r).axes
    spans = [patch.get_x() for patch in ax.patches]
    widths = [patch.get_width() for patch in ax.patches]
    assert spans == pytest.approx([0.1, 0.4]) and widths == pytest.approx([0.1, 0.05])


def test_the_shading_reaches_a_polished_optimum_beyond_the_feasible_samples(
    tmp_path: Path,
) -> None:
    # The polish walks from the sample 0.4 to the requirement's edge at 0.33, between the
    # infeasible 0.3 and the feasible 0.4: the feasible interval starts there, not at 0.4.
    r = result(tmp_path, ("mass_kg",))
    assert r.optimum is not None
    p = replace(r.problem, variables=r.problem.variables[:1])
    x = np.array([0.1, 0.2, 0.3, 0.4, 0.45])
    ok = np.array([False, False, False, True, True])
    columns = {TIP: x, "mass_kg": 4 + x, "feasible": ok, "on_front": ~ok}
    optimum = replace(r.optimum, variables={TIP: 0.33}, objectives={"mass_kg": 4.33})
    r = replace(r, problem=p, candidates=columns, optimum=optimum)
    (ax,) = pareto_figure(r).axes
    (span,) = ax.patches
    assert (span.get_x(), span.get_width()) == pytest.approx((0.33, 0.12))


@pytest.mark.parametrize(
    ("x", "ok", "runs"),
    [
        ([3.0, 1.0, 2.0], [True, True, True], [(1.0, 3.0)]),
        ([3.0, 1.0, 2.0], [True, True, False], [(1.0, 1.0), (3.0, 3.0)]),
        ([1.0, 2.0], [False, False], []),
        ([], [], []),
    ],
)
def test_feasible_runs(x: list[float], ok: list[bool], runs: list[tuple[float, float]]) -> None:
    assert _feasible_runs(np.array(x), np.array(ok, dtype=bool)) == runs


def test_a_long_or_mathy_name_is_shortened_and_shown_literally(tmp_path: Path) -> None:
    r = result(tmp_path, name="cost $5 " + "x" * 100)
    fig = pareto_figure(r)
    title = fig.get_suptitle()
    assert title.startswith(r"cost \$5 ") and "…" in title
    save(fig, io.BytesIO(), "png", 50)  # drawable: the $ is not math


def test_a_maximized_x_steps_before_moving_along_it(tmp_path: Path) -> None:
    r = result(tmp_path, ("margin", LENGTH), n=200)
    (ax,) = pareto_figure(r).axes
    xy, style = _front_line(ax)
    assert style == "steps-pre"
    margin, length = xy[:, 0], xy[:, 1]
    # Between two designs the attained length at a margin x is the next design's:
    # every feasible candidate lies on or above it (a longer boom for that margin).
    ok = r.candidates["feasible"]
    for m, ell in zip(r.candidates["margin"][ok], r.candidates[LENGTH][ok], strict=True):
        attained = length[margin >= m]
        assert attained.size == 0 or ell >= attained.min()
    assert "higher is better" in ax.get_xlabel()


def test_infeasible_candidates_are_grouped_by_the_requirement_they_miss(tmp_path: Path) -> None:
    from matplotlib.colors import to_rgba

    r = result(tmp_path)
    n = len(r.candidates["feasible"])
    ok = np.zeros(n, dtype=bool)
    ok[0] = True
    odd = np.arange(n) % 2 == 1
    margin = np.full(n, -1.0)  # every infeasible one misses the margin,
    stable = np.where(odd, 1.0, -1.0)  # the even ones stability too
    margin[0] = stable[0] = 1.0
    pointing = np.full(n, np.nan)  # not judged: never a miss
    candidates = {**r.candidates, "feasible": ok, "slack_stable": stable}
    candidates |= {"slack_min_margin": margin, "slack_max_pointing_error_deg": pointing}
    r = replace(r, candidates=candidates)
    assert misses(r)[:4] == [None, "min_margin", "", "min_margin"]
    n_odd, n_even = int(odd.sum()), int((~odd).sum()) - 1
    (ax,) = pareto_figure(r).axes
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend[:2] == [f"misses min_margin ({n_odd})", f"misses several ({n_even})"]
    several = ax.collections[1]
    assert tuple(several.get_facecolor()[0][:3]) == to_rgba(INFEASIBLE_COLOUR)[:3]


def test_a_path_is_labelled_in_words_with_its_owner_and_unit() -> None:
    assert path_label("spacecraft.components.boom.length_m") == "boom length (m)"
    assert path_label("spacecraft.components.boom.mass_per_length_kg_m") == (
        "boom mass per length (kg/m)"
    )
    assert path_label("damper.rod-x.count") == "rod-x count"
    assert path_label("design.shortfall") == "shortfall"
    assert path_label("orbit.altitude_km") == "altitude (km)"
