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
    DPI,
    MAX_NAME,
    MAX_SPACECRAFT,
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


@pytest.fixture(scope="module")
def damped() -> Simulation:
    """A body with a ring damper: its title carries the rigid region beside the verdict."""
    return simulate_cases([load_case(CONFIGS / "debra-delp-damped.toml")], SHORT)[0]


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


def test_four_panels_per_spacecraft_in_a_balanced_grid(sims: list[Simulation]) -> None:
    fig = trajectory_figure(sims)
    assert len(fig.axes) == 4 * len(sims)
    assert [ax.get_ylabel() for ax in fig.axes[:4]] == [
        "yaw (°)",
        "pitch (°)",
        "roll (°)",
        "yaw axis\ncone (°)",
    ]
    # A block's panels share the time axis; only the bottom one labels it.
    assert fig.axes[0].get_shared_x_axes().joined(fig.axes[0], fig.axes[3])
    assert [ax.get_xlabel() for ax in fig.axes[:4]] == ["", "", "", "time (orbits)"]
    assert len(trajectory_figure(sims[:1]).axes) == 4
    # Nine spacecraft: 3 × 3 blocks of the same size as one alone.
    nine = trajectory_figure([sims[0]] * 9)
    assert len(nine.axes) == 36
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


def test_only_an_absurd_name_is_shortened(sims: list[Simulation]) -> None:
    sim = sims[0]
    long = replace(sim.case, spacecraft=replace(sim.case.spacecraft, name="x" * 200))
    name, *_ = title_lines(replace(sim, analysis=replace(sim.analysis, case=long)))
    assert len(name) <= MAX_NAME and name.endswith("…")


def _texts_inside(fig: Figure) -> list[str]:
    """Draw ``fig``; assert every text lies inside it and a block's title inside its block."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.text import Text

    canvas = FigureCanvasAgg(fig)
    canvas.draw()  # type: ignore[no-untyped-call]
    renderer = canvas.get_renderer()  # type: ignore[no-untyped-call]
    width, height = fig.bbox.width, fig.bbox.height
    cols = grid_shape(len(fig.axes) // 4)[1]
    shown = []
    for text in fig.findobj(Text):
        if not text.get_visible() or not text.get_text():
            continue
        box = text.get_window_extent(renderer)
        assert box.x0 >= -0.5 and box.y0 >= -0.5, text.get_text()
        assert box.x1 <= width + 0.5 and box.y1 <= height + 0.5, text.get_text()
        shown.append(text.get_text())
    for i, ax in enumerate(fig.axes[::4]):
        right = (i % cols + 1) * width / cols  # the block's right edge
        for t in ax.texts:  # the title lines and notes
            assert t.get_window_extent(renderer).x1 <= right + 0.5, t.get_text()
    return shown


def test_every_text_lies_inside_the_figure_and_titles_are_whole(
    sims: list[Simulation], damped: Simulation
) -> None:
    # The damped body's verdict was cut to "...rigid: DeBra–Delp (gyrosc…".
    for fig in (trajectory_figure([damped]), trajectory_figure([damped, *sims])):
        shown = " ".join(_texts_inside(fig))
        assert "…" not in shown
        words = shown.split()
        assert all(w in words for w in f"linear theory: {damped.linear_label}".split())
    title = "A long given title with $\\alpha$ math that must wrap inside one block " * 2
    _texts_inside(trajectory_figure([damped], title=title))
    long = replace(damped.case, spacecraft=replace(damped.case.spacecraft, name="wide " * 30))
    _texts_inside(
        trajectory_figure([replace(damped, analysis=replace(damped.analysis, case=long))])
    )


def test_titles_give_both_verdicts_and_the_numbers(sims: list[Simulation]) -> None:
    stable, _, tumbling = (title_lines(s) for s in sims)
    assert stable[2] == "linear theory: Lagrange (stable)"
    assert stable[3].startswith("simulated: librating, max cone ")
    assert stable[3].endswith("°; agrees with linear theory")
    assert stable[4].startswith("ω/Ω measured (linear): pitch ")
    assert tumbling[2] == "linear theory: unstable: roll–yaw oscillatory"
    # The roll–yaw oscillatory body leaves upright: it tumbles, or is held elsewhere.
    assert tumbling[3].startswith(("simulated: tumbling, max cone ", "simulated: flipped to "))
    assert ", leaves the linear envelope at orbit " in tumbling[3]
    assert tumbling[4].startswith("growth σ/Ω measured ") and "(linear 0.595)" in tumbling[4]
    # A frequency that could not be measured is a dash, not "nan".
    unmeasured = replace(sims[0], frequencies_over_omega=(math.nan, (math.nan, 0.9)))
    assert title_lines(unmeasured)[4].startswith(
        "ω/Ω measured (linear): pitch – (1.43), roll–yaw – ("
    )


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


def _spinning(sim: Simulation, k: int, orbits: float) -> tuple[Simulation, NDArray[np.float64]]:
    """``sim`` with yaw spinning at 3Ω (wrapped), a slow pitch wobble, a spike in roll."""
    tau = np.linspace(0.0, 2 * math.pi * orbits, k)
    yaw = np.radians(180.0 - (180.0 - np.degrees(3.0 * tau)) % 360.0)
    pitch = 0.3 * np.sin(0.7 * tau)
    roll = np.zeros(k)
    roll[k // 3] = 0.5
    angles = np.stack([yaw, pitch, roll])
    long = replace(
        sim,
        tau=tau,
        angles_rad=angles,
        linear_rad=np.exp(0.05 * tau) * 1e-3 * np.ones((3, 1)),
        rotation_rad=np.full(k, 3.0),
        cone_rad=np.abs(pitch),
        vertical_rotation_rad=yaw,
    )
    return long, angles


def test_a_tumbling_yaw_is_drawn_unwrapped_and_says_so(sims: list[Simulation]) -> None:
    spin, _ = _spinning(sims[2], 4001, 2.0)
    fig = trajectory_figure([spin])
    yaw = ydata(fig.axes[0], 0)
    # Continuous through the turns: 3 turns an orbit for 2 orbits, 2160° in all.
    assert np.all(np.abs(np.diff(yaw)) < 180.0)
    assert yaw[-1] - yaw[0] == pytest.approx(2160.0, abs=1.0)
    assert fig.axes[0].get_ylabel() == "yaw (°, unwrapped)"
    # Angles that never cross ±180° stay as they are, and say nothing.
    assert [ax.get_ylabel() for ax in fig.axes[1:3]] == ["pitch (°)", "roll (°)"]
    assert trajectory_figure(sims[:1]).axes[0].get_ylabel() == "yaw (°)"


@pytest.mark.parametrize("dpi", [90.0, DPI])
def test_long_runs_keep_two_points_a_pixel_column_and_their_extremes(
    sims: list[Simulation], dpi: float
) -> None:
    k = 400_007  # 10⁴ samples an orbit over 40 orbits: hundreds a pixel column
    long, angles = _spinning(sims[2], k, 40.0)
    fig = trajectory_figure([long], dpi=dpi)
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig).draw()  # type: ignore[no-untyped-call]
    _, pitch, roll = np.degrees(angles)
    truth = (np.degrees(np.unwrap(angles[0])), pitch, roll)  # yaw is drawn unwrapped
    for ax, row in zip(fig.axes[:3], truth, strict=True):
        for line in ax.lines[:2]:
            xy = np.column_stack([line.get_xdata(), line.get_ydata()]).astype(np.float64)
            # Pixel columns as the figure draws them: at most two points in each.
            px = np.floor(ax.transData.transform(np.nan_to_num(xy))[:, 0])
            assert np.unique(px, return_counts=True)[1].max() <= 2
            assert len(xy) <= 2 * ax.bbox.width + 4
        ys = ydata(ax, 0)
        # The envelope keeps the true extremes exactly: the wobble's peaks, the
        # one-sample spike, the spin's last turn.
        assert (ys.min(), ys.max()) == pytest.approx((row.min(), row.max()), abs=1e-9)
    assert saved(fig, "svg")


def test_thinning_keeps_every_sample_of_a_short_line() -> None:
    x = np.linspace(0.0, 1.0, 50)
    y = np.sin(7 * x)
    xs, ys = trajectory._thin(x, y, (10.0, 540.0))  # 50 samples over 540 columns
    np.testing.assert_array_equal(xs, x)
    np.testing.assert_array_equal(ys, y)
    y[20:25] = np.nan  # a gap over whole columns stays a gap
    assert np.isnan(trajectory._thin(x, y, (0.0, 20.0))[1]).any()


def test_vector_files_are_reproducible(sims: list[Simulation]) -> None:
    # Two figures drawn apart: no date, no library version, no random SVG id differs.
    tumbling = sims[2:]
    for fmt in ("svg", "pdf"):
        first = saved(trajectory_figure(tumbling), fmt)
        assert first == saved(trajectory_figure(tumbling), fmt), fmt


def test_no_linear_curve_where_linear_theory_predicts_nothing(sims: list[Simulation]) -> None:
    # A start whose linear envelope reaches 90° is outside linear theory: the report
    # says it makes no prediction, and the figure draws only the simulated motion.
    small = sims[0]
    assert float(np.linalg.norm(small.envelope_rad)) < math.pi / 2
    far = replace(small, envelope_rad=np.array([1.0, 1.0, 1.0]))
    drawn = trajectory_figure([small])
    alone = trajectory_figure([far])
    dashed = [ln for ax in drawn.axes[:3] for ln in ax.lines if ln.get_linestyle() == "--"]
    assert len(dashed) == 3
    assert not [ln for ax in alone.axes for ln in ax.lines if ln.get_linestyle() == "--"]
    texts = [t.get_text() for t in alone.legends[0].get_texts()]
    assert not any(t.startswith("linear theory") for t in texts)
    assert alone.texts[0].get_text() == trajectory.NO_LINEAR_TITLE
