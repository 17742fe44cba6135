"""The trajectory figure of ``simulate --plot``: files, hostile names, divergence, layout."""

from __future__ import annotations

import io
import math
import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from helpers import CONFIGS
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.typing import NDArray

from ggstab.config import load_case
from ggstab.domain import SimulationSettings
from ggstab.errors import UsageError
from ggstab.output.figures import trajectory
from ggstab.output.figures.saving import save
from ggstab.output.figures.trajectory import (
    MAX_SPACECRAFT,
    THIN_BINS,
    grid_shape,
    title_lines,
    trajectory_figure,
)
from ggstab.simulate.run import Simulation, simulate_cases

SHORT = SimulationSettings(orbits=2, samples_per_orbit=50)
HOSTILE = "$x^$ a_b two\nlines <script>x</script> \\alpha"


@pytest.fixture(scope="module")
def sims() -> list[Simulation]:
    """A stable body, a gyroscopically stable one and a tumbling one (short runs)."""
    names = ("psiaki", "debra-delp", "roll-yaw-oscillatory")
    return simulate_cases([load_case(CONFIGS / f"{n}.toml") for n in names], SHORT)


def saved(fig: Figure, fmt: str) -> bytes:
    out = io.BytesIO()
    save(fig, out, fmt, 60)
    return out.getvalue()


def ydata(ax: Axes, line: int) -> NDArray[np.float64]:
    return np.asarray(ax.lines[line].get_ydata(), dtype=np.float64)


def svg_texts(data: bytes) -> list[str]:
    root = ET.fromstring(data)
    return ["".join(e.itertext()) for e in root.iter() if e.tag.endswith("text")]


def test_png_svg_and_pdf_files_are_valid(sims: list[Simulation]) -> None:
    fig = trajectory_figure(sims)
    assert saved(fig, "png").startswith(b"\x89PNG\r\n\x1a\n")
    svg = saved(fig, "svg")
    assert ET.fromstring(svg).tag.endswith("svg")
    assert "Psiaki example" in svg_texts(svg)  # text kept as text
    pdf = saved(fig, "pdf")
    assert pdf.startswith(b"%PDF-") and pdf.rstrip().endswith(b"%%EOF")


def test_three_panels_per_spacecraft_in_a_balanced_grid(sims: list[Simulation]) -> None:
    fig = trajectory_figure(sims)
    assert len(fig.axes) == 3 * len(sims)
    assert [ax.get_ylabel() for ax in fig.axes[:3]] == ["yaw (°)", "pitch (°)", "roll (°)"]
    # A block's panels share the time axis; only the bottom one labels it.
    assert fig.axes[0].get_shared_x_axes().joined(fig.axes[0], fig.axes[2])
    assert [ax.get_xlabel() for ax in fig.axes[:3]] == ["", "", "time (orbits)"]
    assert len(trajectory_figure(sims[:1]).axes) == 3
    # Nine spacecraft: 3 × 3 blocks of the same size as one alone.
    nine = trajectory_figure([sims[0]] * 9)
    assert len(nine.axes) == 27
    one = trajectory_figure(sims[:1])
    assert nine.get_figwidth() == pytest.approx(3 * one.get_figwidth())
    assert grid_shape(9) == (3, 3) and grid_shape(MAX_SPACECRAFT) == (6, 4)


def test_too_many_spacecraft_is_a_usage_error(sims: list[Simulation]) -> None:
    with pytest.raises(UsageError, match=f"at most {MAX_SPACECRAFT}"):
        trajectory_figure([sims[0]] * (MAX_SPACECRAFT + 1))


def test_hostile_names_and_paths_are_shown_literally(
    sims: list[Simulation], tmp_path: Path
) -> None:
    folder = tmp_path / "run_$1"
    folder.mkdir()
    config = folder / "my_sat.toml"
    config.write_text((CONFIGS / "psiaki.toml").read_text(encoding="utf-8"), encoding="utf-8")
    case = load_case(config)
    case = replace(case, spacecraft=replace(case.spacecraft, name=HOSTILE))
    sim = simulate_cases([case], SHORT)[0]
    fig = trajectory_figure([sim, sims[2]], title="Runs of $\\alpha$ sat")  # math on purpose
    svg = saved(fig, "svg")
    texts = svg_texts(svg)
    # The dollars, underscores and backslash are shown; the line break as \n; the
    # markup is text (escaped in the file), never an element.
    assert "$x^$ a_b two\\nlines <script>x</script> \\alpha" in texts
    assert any(t.endswith("run_$1/my_sat.toml") for t in texts)
    assert b"<script" not in svg and b"&lt;script&gt;" in svg
    assert not any(e.tag.endswith("script") for e in ET.fromstring(svg).iter())
    saved(fig, "png")
    saved(fig, "pdf")


def test_a_long_name_is_shortened(sims: list[Simulation]) -> None:
    sim = sims[0]
    long = replace(sim.case, spacecraft=replace(sim.case.spacecraft, name="x" * 200))
    name, *_ = title_lines(replace(sim, analysis=replace(sim.analysis, case=long)))
    assert len(name) <= 48 and name.endswith("…")


def test_titles_give_both_verdicts_and_the_numbers(sims: list[Simulation]) -> None:
    stable, _, tumbling = (title_lines(s) for s in sims)
    assert stable[2] == "linear theory: Lagrange (stable)"
    assert stable[3] == "simulated: bounded; agrees with linear theory"
    assert stable[4].startswith("ω/Ω (linear): pitch ")
    assert tumbling[2] == "linear theory: unstable: roll–yaw oscillatory"
    assert tumbling[3].startswith("simulated: tumbling from orbit ")
    assert tumbling[4].startswith("growth σ/Ω ") and "(linear 0.595)" in tumbling[4]
    # A frequency that could not be measured is a dash, not "nan".
    unmeasured = replace(sims[0], frequencies_over_omega=(math.nan, (math.nan, 0.9)))
    assert title_lines(unmeasured)[4].startswith("ω/Ω (linear): pitch – (1.43), roll–yaw – (")


def test_a_diverging_prediction_is_cut_at_the_panel_edge(sims: list[Simulation]) -> None:
    sim = sims[2]
    assert not sim.bounded and np.max(np.abs(sim.linear_rad)) > 10 * np.max(sim.max_abs_rad)
    fig = trajectory_figure([sim])
    texts = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "linear theory, same start (shown while on scale)" in texts
    assert "leaves the linear envelope" in texts
    for ax in fig.axes:
        lo, hi = ax.get_ylim()
        assert -180 <= lo < hi <= 180
        nonlinear, linear = ydata(ax, 0), ydata(ax, 1)
        # The range is the nonlinear motion's; the prediction stays within one panel
        # height of it, the rest is not drawn.
        finite = nonlinear[np.isfinite(nonlinear)]
        assert lo <= finite.min() and finite.max() <= hi
        assert np.all(np.abs(linear[np.isfinite(linear)]) <= max(abs(lo), abs(hi)) + (hi - lo))
    notes = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert any(n.startswith("linear theory off scale from orbit") for n in notes)


def test_overflow_nan_and_a_failed_integration_draw_without_warnings(
    sims: list[Simulation],
) -> None:
    sim = sims[2]
    k = sim.tau.size
    linear = sim.linear_rad.copy()
    linear[0, k // 2 :] = np.inf
    linear[1, k // 3 :] = 1e307  # overflows in degrees
    linear[2, -5:] = np.nan
    angles = sim.angles_rad.copy()
    angles[:, k // 2 :] = np.nan  # the integrator stopped halfway
    broken = replace(sim, angles_rad=angles, linear_rad=linear, integrated=False)
    blank = replace(sim, angles_rad=np.full_like(angles, np.nan), integrated=False)
    fig = trajectory_figure([broken, blank])
    for fmt in ("png", "svg", "pdf"):
        assert saved(fig, fmt)
    simulated = title_lines(broken)[3]
    assert simulated.startswith("simulated: integration failed at orbit 1 ")
    notes = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert any(n.endswith("(overflows)") for n in notes)


def test_tumbling_lines_break_at_the_wraps(sims: list[Simulation]) -> None:
    fig = trajectory_figure([sims[2]])
    for ax in (fig.axes[0], fig.axes[2]):  # yaw and roll wrap at ±180°
        ys = ydata(ax, 0)
        steps = np.abs(np.diff(ys))
        assert np.all(steps[np.isfinite(steps)] <= 180.0)
    x = np.array([0.0, 1.0, 2.0, 3.0])
    xs, ys = trajectory._broken_at_wraps(x, np.array([170.0, 178.0, -178.0, -170.0]))
    # Drawn to +180° where the continuous angle crosses it (halfway), resumed at -180°.
    assert xs.tolist() == [0.0, 1.0, 1.5, 1.5, 1.5, 2.0, 3.0]
    np.testing.assert_array_equal(ys, [170.0, 178.0, 180.0, np.nan, -180.0, -178.0, -170.0])


def test_long_runs_are_thinned_to_the_same_line(sims: list[Simulation]) -> None:
    k = 40 * THIN_BINS + 7
    tau = np.linspace(0.0, 2 * math.pi * 40, k)
    # Yaw spinning at 3Ω (wrapping 120 times), a slow pitch wobble, a spike in roll.
    yaw = np.radians(180.0 - (180.0 - np.degrees(3.0 * tau)) % 360.0)
    pitch = 0.3 * np.sin(0.7 * tau)
    roll = np.zeros(k)
    roll[k // 3] = 0.5
    angles = np.stack([yaw, pitch, roll])
    long = replace(
        sims[2],
        tau=tau,
        angles_rad=angles,
        linear_rad=np.exp(0.05 * tau) * 1e-3 * np.ones((3, 1)),
        rotation_rad=np.full(k, 3.0),
    )
    fig = trajectory_figure([long])
    for ax, row in zip(fig.axes, np.degrees(angles), strict=True):
        ys = ydata(ax, 0)
        assert ys.size <= 4 * THIN_BINS + 3 * 121  # four a bin, three a wrap
        assert ydata(ax, 1).size <= 4 * THIN_BINS
        finite = ys[np.isfinite(ys)]
        # The extremes are kept: the wobble's peaks, the one-sample spike, the wraps.
        assert (finite.min(), finite.max()) == pytest.approx((row.min(), row.max()), abs=0.01)
    assert saved(fig, "svg")


def test_vector_files_are_reproducible(sims: list[Simulation]) -> None:
    # Two figures drawn apart: no date, no library version, no random SVG id differs.
    tumbling = sims[2:]
    for fmt in ("svg", "pdf"):
        first = saved(trajectory_figure(tumbling), fmt)
        assert first == saved(trajectory_figure(tumbling), fmt), fmt
