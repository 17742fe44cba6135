"""``ggstab simulate FILE...``: the nonlinear motion beside the linear verdict."""

from __future__ import annotations

import math
from enum import StrEnum
from typing import TYPE_CHECKING, Annotated

import typer

from ggstab.errors import UsageError
from ggstab.exitcodes import Outcome

if TYPE_CHECKING:
    from rich.console import Console

    from ggstab.domain import SimulationSettings
    from ggstab.output.check.records import Record
    from ggstab.simulate.capture import Capture, CaptureSet
    from ggstab.simulate.run import Plan, Simulation

#: Longest run accepted (orbits); the sample limit bounds memory separately.
MAX_ORBITS = 100_000.0
#: Resolution of a PNG trajectory figure.
PLOT_DPI = 150


class SimulateFormat(StrEnum):
    """Formats of the report on stdout."""

    table = "table"
    json = "json"
    markdown = "markdown"


class CaptureAxis(StrEnum):
    """Axes of a capture search."""

    yaw = "yaw"
    pitch = "pitch"
    roll = "roll"
    all = "all"


def simulate_command(
    ctx: typer.Context,
    files: Annotated[
        list[str],  # not Path: Path("") would become "." (a directory)
        typer.Argument(
            metavar="FILE...",
            help="Spacecraft config files (TOML). Each is reported even if another fails.",
            show_default=False,
        ),
    ],
    orbits: Annotated[
        float, typer.Option("--orbits", metavar="N", help="Length of the run in orbits.")
    ] = 20.0,
    angles_deg: Annotated[
        tuple[float, float, float],
        typer.Option(
            "--angles-deg",
            metavar="YAW PITCH ROLL",
            help="Initial 3-2-1 angles of the principal axes as flown relative to the orbit "
            "frame (deg), each within ±180° (a start nearer a mirror equilibrium, e.g. "
            "inverted, is measured from it).",
        ),
    ] = (1.0, 1.0, 1.0),
    rates_deg_s: Annotated[
        tuple[float, float, float],
        typer.Option(
            "--rates-deg-s",
            metavar="W1 W2 W3",
            help="Initial rate relative to the orbit frame, in the principal axes as "
            "flown (deg/s).",
        ),
    ] = (0.0, 0.0, 0.0),
    samples_per_orbit: Annotated[
        int | None,
        typer.Option(
            "--samples-per-orbit",
            metavar="N",
            min=2,
            help="Output samples per orbit (default: 20 a period of the fastest linear "
            "mode, at least 100).",
        ),
    ] = None,
    sample_s: Annotated[
        float | None,
        typer.Option("--sample-s", metavar="S", help="Output sample interval (s), instead."),
    ] = None,
    out: Annotated[
        str | None,
        typer.Option(
            "--out",
            "-o",
            metavar="PATH",
            help="Trajectory rows: .csv, .parquet, or - for CSV on stdout.",
        ),
    ] = None,
    plot: Annotated[
        str | None,
        typer.Option("--plot", metavar="PATH", help="Trajectory figure: .png, .svg or .pdf."),
    ] = None,
    plot_loops: Annotated[
        str | None,
        typer.Option(
            "--plot-loops",
            metavar="PATH",
            help="With hysteresis rods or eddy dampers: each rod's B–H loops (first, middle "
            "and last orbit) and the cone's measured settling: .png, .svg or .pdf.",
        ),
    ] = None,
    fmt: Annotated[
        SimulateFormat,
        typer.Option("--format", "-f", help="Report on stdout: table, json or markdown."),
    ] = SimulateFormat.table,
    junit: Annotated[
        str | None,
        typer.Option(
            "--junit",
            metavar="PATH",
            help="Also write JUnit XML: one test case per file; a flipped or tumbling "
            "motion fails.",
        ),
    ] = None,
    rtol: Annotated[
        float,
        typer.Option("--rtol", metavar="R", help="Integration tolerance (1e-14 to 1e-3)."),
    ] = 1e-10,
    capture_axis: Annotated[
        CaptureAxis | None,
        typer.Option(
            "--capture",
            help="Also find the initial angles on this axis (0 to 180°) that end librating "
            "upright, and those that end held (librating or yaw-free, upright or inverted).",
        ),
    ] = None,
    disturbances: Annotated[
        bool,
        typer.Option(
            "--disturbances",
            metavar="",
            help="Simulate under the disturbance torques the config names (drag, solar "
            "pressure, magnetic dipole: the pointing budget's), and report the steady "
            "pointing beside the linear budget.",
        ),
    ] = False,
    settle_from: Annotated[
        float,
        typer.Option(
            "--settle-from",
            metavar="DEG",
            help="With hysteresis rods or eddy dampers: the measured settling starts when the "
            "cone of the vertical axis stays within this (degrees).",
        ),
    ] = 40.0,
    settle_to: Annotated[
        float,
        typer.Option(
            "--settle-to",
            metavar="DEG",
            help="... and ends when it stays within this to the end of the run (degrees, "
            "below --settle-from).",
        ),
    ] = 10.0,
    exit_zero: Annotated[
        bool,
        typer.Option(
            "--exit-zero",
            metavar="",
            help="Exit 0 even when a motion flipped or tumbled (errors exit 2).",
        ),
    ] = False,
    quiet: Annotated[
        bool, typer.Option("--quiet", "-q", metavar="", help="No progress bar.")
    ] = False,
) -> Outcome:
    """Simulate the nonlinear attitude motion and compare it with linear theory.

    Exit 0 if every motion is librating or yaw-free (held about its starting
    equilibrium), 1 if any flipped or tumbled, 2 if a file could not be read or
    simulated, or a run stopped on its integrator step budget undecided (the others
    are still reported), 70 on an internal error. Agreement with linear theory is
    reported, not judged.
    """
    from rich.console import Console

    from ggstab.cli.options import consistent, on_command_line, refuse_unused
    from ggstab.config import load_case
    from ggstab.domain import SimulationSettings
    from ggstab.errors import ConfigError
    from ggstab.output.io.atomic import guard_outputs
    from ggstab.output.io.rows import row_format
    from ggstab.output.io.text import rich_text
    from ggstab.output.simulate.simulation_records import simulation_error_record
    from ggstab.simulate.run import SimulationError, plan

    refuse_unused(
        {"--format": out == "-" and fmt is SimulateFormat.table and "fmt" in on_command_line(ctx)},
        "--out - puts the rows on stdout, without a report (write it with --junit)",
    )
    settings = SimulationSettings(
        orbits=_checked("--orbits", orbits, low=0.0, high=MAX_ORBITS, open_low=True),
        angles_rad=_angles(angles_deg),
        rates_rad_s=tuple(  # type: ignore[arg-type]
            math.radians(_checked("--rates-deg-s", w, low=-1e6, high=1e6)) for w in rates_deg_s
        ),
        # None and None: the fastest mode of each spacecraft sets it (simulate.resolution).
        samples_per_orbit=None if sample_s is not None else samples_per_orbit,
        sample_s=None
        if sample_s is None
        else _checked("--sample-s", sample_s, low=0.0, high=1e12, open_low=True),
        rtol=_checked("--rtol", rtol, low=1e-14, high=1e-3),
        settle_from_deg=_checked("--settle-from", settle_from, low=0.0, high=180.0, open_low=True),
        settle_to_deg=_checked("--settle-to", settle_to, low=0.0, high=180.0, open_low=True),
    )
    if not settle_from > settle_to:
        raise UsageError(
            f"--settle-from {settle_from!r} must be larger than --settle-to {settle_to!r}: the "
            "settling is the time the cone takes to come from within one to within the other"
        )
    if sample_s is not None and samples_per_orbit is not None:
        raise UsageError("give --sample-s or --samples-per-orbit, not both")
    if out is not None and out != "-":
        try:
            row_format(out)
        except UsageError as exc:
            raise UsageError(f"--out {exc}") from None
    plot_kind = _plot_kind(plot, len(files)) if plot is not None else None
    loops_kind = _figure_kind("--plot-loops", plot_loops) if plot_loops is not None else None
    if out == "-" and fmt is not SimulateFormat.table:
        raise UsageError("--out - puts rows on stdout: write the report with --junit or a file")
    guard_outputs(
        {
            "--out": None if out == "-" else out,
            "--plot": plot,
            "--plot-loops": plot_loops,
            "--junit": junit,
        },
        list(files),
    )

    err = Console(stderr=True, highlight=False)
    records: list[Record | None] = []
    plans: list[Plan] = []
    failed = False
    for path in files:
        try:
            plans.append(plan(consistent(load_case(path)), settings, disturbances=disturbances))
            records.append(None)
            if plans[-1].sampling_warning is not None:  # kept as given: said, not changed
                warning = rich_text(f"warning: {plans[-1].sampling_warning}", "yellow")
                err.print(warning, soft_wrap=True)
        except ConfigError as exc:
            failed = True
            err.print(rich_text(f"error: {exc}", "red", keep="\n"), soft_wrap=True)
            details = [{"key": i.key, "message": i.message} for i in exc.issues]
            records.append(simulation_error_record(str(path), str(exc), details))
        except SimulationError as exc:  # one line: a path's line break is escaped
            failed = True
            err.print(rich_text(f"error: {exc}", "red"), soft_wrap=True)
            records.append(simulation_error_record(str(path), str(exc)))

    # Under the disturbances a start at rest is the natural one: the torques move it.
    forced = any(p.eccentricity > 0.0 or p.disturbance is not None for p in plans)
    if plans and not forced and _at_rest(settings):
        raise UsageError(
            "--angles-deg and --rates-deg-s are all zero: a start at the equilibrium stays "
            "there, so there is nothing to simulate (in an elliptic orbit it is the forced "
            "libration, under --disturbances the torques' response)"
        )
    if (
        plot_loops is not None
        and plans
        and not any(p.analysis.case.magnetic_dampers is not None for p in plans)
    ):
        raise UsageError(
            f"--plot-loops {plot_loops}: no file has hysteresis rods or eddy dampers "
            '([[damper]] kind = "hysteresis" or "eddy"): there is no loop to draw'
        )
    sims, captures = _run(plans, settings, capture_axis, err, quiet)
    done = iter(zip(sims, captures, strict=True))
    from ggstab.output.simulate.simulation_records import simulation_record

    final: list[Record] = []
    for r in records:
        if r is not None:
            final.append(r)
            continue
        sim, found = next(done)
        record = simulation_record(sim)
        if found is not None:
            record["capture"] = [_capture_record(c) for c in found]
        final.append(record)

    _write(final, sims, captures, fmt, out, (plot, plot_kind), (plot_loops, loops_kind), junit)
    # A run stopped on its step budget has no verdict: a resource limit, not physics.
    for s in sims:
        if not s.decided:
            failed = True
            err.print(
                rich_text(
                    f"error: {s.case.source}: not decided (step budget): the integrator "
                    f"stopped after {s.n_steps} steps, this run's budget; simulate fewer "
                    "orbits or loosen --rtol",
                    "red",
                ),
                soft_wrap=True,
            )
    if failed:
        return Outcome.BAD_INPUT
    if not exit_zero and any(not s.passed for s in sims):
        return Outcome.FINDING
    return Outcome.DONE


def _checked(
    option: str, value: float, *, low: float, high: float, open_low: bool = False
) -> float:
    ok = math.isfinite(value) and (value > low if open_low else value >= low) and value <= high
    if not ok:
        bound = f"{'>' if open_low else '>='} {low:g} and <= {high:g}"
        raise UsageError(f"{option}: got {value!r}, expected a finite number {bound}")
    return value


def _angles(angles_deg: tuple[float, float, float]) -> tuple[float, float, float]:
    # Any attitude is a start: R1(roll) R2(pitch) R3(yaw) is a rotation for every angle
    # (|pitch| = 90° too: the state is a quaternion); beyond 90° from upright the body
    # starts nearer another equilibrium, which the run is measured from.
    yaw, pitch, roll = (_checked("--angles-deg", a, low=-180.0, high=180.0) for a in angles_deg)
    return math.radians(yaw), math.radians(pitch), math.radians(roll)


def _at_rest(settings: SimulationSettings) -> bool:
    return not any(settings.angles_rad) and not any(settings.rates_rad_s)


def _figure_kind(option: str, path: str) -> str:
    from pathlib import Path

    kind = Path(path).suffix.lower().lstrip(".")
    if kind not in ("png", "svg", "pdf"):
        raise UsageError(f"{option} {path}: the figure is written as .png, .svg or .pdf")
    return kind


def _plot_kind(path: str, n_files: int) -> str:
    from ggstab.output.figures.trajectory import MAX_SPACECRAFT

    kind = _figure_kind("--plot", path)
    if n_files > MAX_SPACECRAFT:
        raise UsageError(
            f"--plot draws at most {MAX_SPACECRAFT} spacecraft, got {n_files} files: "
            "plot fewer at once"
        )
    return kind


def _run(
    plans: list[Plan],
    settings: SimulationSettings,
    capture_axis: CaptureAxis | None,
    err: Console,
    quiet: bool,
) -> tuple[list[Simulation], list[list[Capture] | None]]:
    from rich.progress import BarColumn, Progress, TimeRemainingColumn

    from ggstab.simulate.capture import CAPTURE_AXES, capture
    from ggstab.simulate.run import simulate

    if not plans:
        return [], []
    with Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        TimeRemainingColumn(),
        console=err,
        transient=True,
        disable=quiet or not err.is_terminal,
    ) as bar:
        task = bar.add_task("simulating", total=1.0)
        sims = simulate(plans, settings, lambda f: bar.update(task, completed=f))
        captures: list[list[Capture] | None] = [None] * len(plans)
        if capture_axis is not None:
            axes = CAPTURE_AXES if capture_axis is CaptureAxis.all else (capture_axis.value,)
            search = bar.add_task(f"capture search ({', '.join(axes)})", total=1.0)
            captures = list(
                capture(plans, settings, axes, lambda f: bar.update(search, completed=f))
            )
    return sims, captures


def _capture_record(c: Capture) -> Record:
    from ggstab.output.check.records import num

    def one(found: CaptureSet) -> Record:
        return {
            "up_to_deg": num(found.up_to_deg),
            "beyond_deg": num(found.beyond_deg),
            "beyond_motion": found.beyond_motion,
            "intervals_deg": [[num(lo), num(hi)] for lo, hi in found.intervals_deg],
        }

    return {
        "axis": c.axis,
        "librating_upright": one(c.librating),
        "held": one(c.held),
        "undecided_deg": [num(a) for a in c.undecided_deg],
        "simulations": c.simulations,
    }


def _write(
    records: list[Record],
    sims: list[Simulation],
    captures: list[list[Capture] | None],
    fmt: SimulateFormat,
    out: str | None,
    plot_to: tuple[str | None, str | None],
    loops_to: tuple[str | None, str | None],
    junit: str | None,
) -> None:
    from ggstab.output.io.atomic import ChunkedStdout, stdout_guard, write_stdout
    from ggstab.output.io.commit import OutputSet, stage
    from ggstab.output.io.rows import CsvRows, ParquetRows, row_format
    from ggstab.output.simulate.simulation_records import (
        simulations_json,
        simulations_junit,
        simulations_markdown,
    )
    from ggstab.output.simulate.trajectory_rows import rod_count, trajectory_table

    plot, plot_kind = plot_to
    several = len(sims) > 1
    rods = max((rod_count(s) for s in sims), default=0)  # one header for every file
    # Every output, stdout included, is complete together or not written: the files
    # (rows, figure, JUnit) are staged, then stdout is written and flushed, then the
    # files are committed; a full disk or a closed pipe on stdout leaves none of them.
    with OutputSet() as outputs:
        if out is not None and out != "-":
            if row_format(out) == "csv":
                handle = outputs.open(out)
                rows = CsvRows(handle)
                for s in sims:
                    rows.write_table(trajectory_table(s, source=several, for_csv=True, rods=rods))
                stage(handle)
            else:
                binary = outputs.open(out, binary=True)
                parquet = ParquetRows(binary)
                try:
                    for s in sims:
                        parquet.write_table(
                            trajectory_table(s, source=several, for_csv=False, rods=rods)
                        )
                except BaseException:
                    parquet.abandon()
                    raise
                parquet.close()
                stage(binary)
        if plot is not None and plot_kind is not None and sims:
            from ggstab.output.figures.saving import save
            from ggstab.output.figures.trajectory import trajectory_figure

            handle = outputs.open(plot, binary=True)
            save(trajectory_figure(sims, dpi=PLOT_DPI), handle, plot_kind, PLOT_DPI)
            stage(handle)
        loops, loops_kind = loops_to
        if loops is not None and loops_kind is not None and sims:
            from ggstab.output.figures.rod_loops import rod_loops_figure
            from ggstab.output.figures.saving import save

            handle = outputs.open(loops, binary=True)
            save(rod_loops_figure(sims, dpi=PLOT_DPI), handle, loops_kind, PLOT_DPI)
            stage(handle)
        if junit is not None:
            outputs.write_text(junit, simulations_junit(records))
        if out == "-":
            with stdout_guard():
                rows = CsvRows(ChunkedStdout())
                for s in sims:
                    rows.write_table(trajectory_table(s, source=several, for_csv=True, rods=rods))
        elif fmt is SimulateFormat.json:
            write_stdout(simulations_json(records))
        elif fmt is SimulateFormat.markdown:
            write_stdout(simulations_markdown(records))
        else:
            _table(sims, captures)


def _table(sims: list[Simulation], captures: list[list[Capture] | None]) -> None:
    from rich.console import Console

    from ggstab.output.io.atomic import stdout_closed, stdout_guard
    from ggstab.output.simulate.simulation_report import render_capture, render_simulation

    with stdout_guard():
        console = Console()
        console.on_broken_pipe = stdout_closed  # type: ignore[method-assign]
        for s, found in zip(sims, captures, strict=True):
            render_simulation(s, console)
            if found is not None:
                render_capture(found, console)
