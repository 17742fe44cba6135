"""``ggstab map --out FILE``: rasterize the stability regions of the k-plane."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ggstab.errors import GgstabError, InputErrors, UsageError
from ggstab.exitcodes import Outcome

if TYPE_CHECKING:  # the work is imported when the command runs, not for --help
    from rich.console import Console

    from ggstab.core.plane import Grid
    from ggstab.output.figures.region_map import Marker, Track

#: The physical square |k| <= 1 (the core's FULL_RANGE), the default view.
FULL_RANGE = (-1.0, 1.0)

#: Largest --resolution accepted (cells per axis); beyond it a PNG gains nothing.
MAX_RESOLUTION = 20000
#: Peak memory per drawn cell (matplotlib's float copies and resampling buffers;
#: measured 66 bytes), with a margin. At most MAX_DRAWN cells per axis are drawn.
IMAGE_BYTES_PER_CELL = 80
#: Memory of the interpreter, numpy and matplotlib before any cell (measured ~100 MB).
IMAGE_BASE_BYTES = 300_000_000


#: Largest |--wheel-momentum-ratio| accepted (a wheel of 1e6 I2 Omega is no design).
MAX_WHEEL_RATIO = 1e6
#: Default range of the wheel momentum ratio H = h / (I2 Omega) of ``--plane wheel``.
WHEEL_RANGE = (-3.0, 3.0)


class Plane(StrEnum):
    """What ``map`` draws: the k-plane, a wheel chart, or the (k_P, e) pitch chart."""

    k = "k"
    wheel = "wheel"
    eccentricity = "eccentricity"


class PitchAbout(StrEnum):
    """Which pitch verdict colours the (k_P, e) chart."""

    periodic = "periodic"
    zero = "zero"


#: Default cells per axis of the eccentric-orbit charts (a Floquet integration per
#: cell: about 1000 cells per second on one core).
ECCENTRIC_RESOLUTION = 161
#: Largest cells per axis of the eccentric-orbit charts (4 million cells, about an hour).
MAX_ECCENTRIC_RESOLUTION = 2001
#: Default eccentricity range of the (k_P, e) chart.
E_RANGE = (0.0, 0.5)


class MapFormat(StrEnum):
    """Output formats of ``map``."""

    png = "png"
    svg = "svg"
    pdf = "pdf"
    csv = "csv"


def map_command(
    out: Annotated[
        str,
        typer.Option(
            "--out",
            "-o",
            metavar="PATH",
            help="Output file; the format follows the extension (.png, .svg, .pdf, "
            ".csv). '-' writes CSV to stdout.",
            show_default=False,
        ),
    ],
    fmt: Annotated[
        MapFormat | None,
        typer.Option("--format", "-f", help="Override the format implied by the extension."),
    ] = None,
    resolution: Annotated[
        int | None,
        typer.Option(
            "--resolution",
            "-n",
            metavar="N",
            help=f"Cells per axis [default: 1001; {ECCENTRIC_RESOLUTION} for the "
            "eccentric-orbit charts].",
            min=2,
            max=MAX_RESOLUTION,
            show_default=False,
        ),
    ] = None,
    k_y_range: Annotated[
        tuple[float, float],
        typer.Option(
            "--k-y-range",
            help="Horizontal range LOW HIGH (zoom), e.g. --k-y-range -0.2 0.02.",
            metavar="LOW HIGH",
        ),
    ] = FULL_RANGE,
    k_r_range: Annotated[
        tuple[float, float],
        typer.Option("--k-r-range", help="Vertical range LOW HIGH (zoom).", metavar="LOW HIGH"),
    ] = FULL_RANGE,
    title: Annotated[
        str | None, typer.Option("--title", metavar="TEXT", help="Figure title.")
    ] = None,
    dpi: Annotated[
        int,
        typer.Option(
            "--dpi", metavar="N", help="Raster resolution of the figure.", min=20, max=1200
        ),
    ] = 200,
    spacecraft: Annotated[
        list[str] | None,  # not Path: Path("") would become "." (a directory)
        typer.Option(
            "--spacecraft",
            "-s",
            metavar="PATH",
            help="Overlay a spacecraft config (TOML, as for check); repeatable.",
        ),
    ] = None,
    overlay: Annotated[
        list[str] | None,
        typer.Option(
            "--overlay",
            metavar="PATH",
            help="Overlay a sweep's rows (ggstab sweep --out): a curve "
            "for a 1-D sweep, a cloud otherwise; repeatable.",
        ),
    ] = None,
    orientations: Annotated[
        bool,
        typer.Option(
            "--orientations",
            metavar="",
            help="With --spacecraft, also mark the other five axis "
            "assignments of each spacecraft.",
        ),
    ] = False,
    wheel_ratio: Annotated[
        float,
        typer.Option(
            "--wheel-momentum-ratio",
            metavar="H",
            help="Classify every cell with a pitch wheel of momentum H·I2·Ω "
            "(+ along the orbit normal).",
        ),
    ] = 0.0,
    damping_robust: Annotated[
        bool,
        typer.Option(
            "--damping-robust",
            metavar="",
            help="Mark the cells stable only gyroscopically (K not positive definite): "
            "dissipation destroys their stability.",
        ),
    ] = False,
    plane: Annotated[
        Plane,
        typer.Option(
            "--plane",
            help="k: the (k_Y, k_R) plane; wheel: one --spacecraft against its "
            "wheel momentum, with the stable intervals printed.",
        ),
    ] = Plane.k,
    h_range: Annotated[
        tuple[float, float],
        typer.Option(
            "--h-range",
            metavar="LOW HIGH",
            help="With --plane wheel: range of H = h/(I2 Ω) drawn and searched.",
        ),
    ] = WHEEL_RANGE,
    eccentricity: Annotated[
        float,
        typer.Option(
            "--eccentricity",
            metavar="E",
            help="Classify the (k_Y, k_R) plane in an orbit of eccentricity E (Floquet: "
            "pitch about its forced libration, roll–yaw); a figure.",
        ),
    ] = 0.0,
    about: Annotated[
        PitchAbout,
        typer.Option(
            "--about",
            help="With --plane eccentricity: colour by pitch stability about the forced "
            "periodic libration (what the spacecraft does) or about θ = 0 (linear).",
        ),
    ] = PitchAbout.periodic,
    k_p_range: Annotated[
        tuple[float, float],
        typer.Option(
            "--k-p-range", metavar="LOW HIGH", help="With --plane eccentricity: k_P range."
        ),
    ] = FULL_RANGE,
    e_range: Annotated[
        tuple[float, float],
        typer.Option(
            "--e-range",
            metavar="LOW HIGH",
            help="With --plane eccentricity: eccentricity range.",
        ),
    ] = E_RANGE,
    quiet: Annotated[
        bool, typer.Option("--quiet", "-q", metavar="", help="No progress or summary.")
    ] = False,
) -> Outcome:
    """Draw the stability regions of the (k_Y, k_R) plane to PNG, SVG, PDF or CSV.

    Cells are classified at their centres by the closed-form conditions.
    Boundaries are drawn from their exact closed forms; files are written atomically.
    """
    from rich.console import Console

    from ggstab.core.plane import Grid, GridRangeError
    from ggstab.output.io.atomic import guard_outputs, is_stream

    err = Console(stderr=True, highlight=False)

    import math

    if not math.isfinite(wheel_ratio) or abs(wheel_ratio) > MAX_WHEEL_RATIO:
        raise UsageError(
            f"--wheel-momentum-ratio: expected a finite H within ±{MAX_WHEEL_RATIO:g}, "
            f"got {wheel_ratio}"
        )
    kind = _format(out, fmt)
    eccentric_only = {
        "--about": about is not PitchAbout.periodic,
        "--k-p-range": k_p_range != FULL_RANGE,
        "--e-range": e_range != E_RANGE,
    }
    if plane is not Plane.eccentricity and any(eccentric_only.values()):
        used = ", ".join(k for k, v in eccentric_only.items() if v)
        raise UsageError(f"{used}: only with --plane eccentricity")
    if plane is Plane.eccentricity or eccentricity != 0.0:
        from ggstab.cli.map_eccentric import EccentricRequest, eccentric_map

        return eccentric_map(
            EccentricRequest(
                out=out,
                kind=kind.value,
                chart=plane is Plane.eccentricity,
                eccentricity=eccentricity,
                resolution=resolution,
                about_periodic=about is PitchAbout.periodic,
                k_p_range=k_p_range,
                e_range=e_range,
                k_y_range=k_y_range,
                k_r_range=k_r_range,
                title=title,
                dpi=dpi,
                quiet=quiet,
                others={
                    "--spacecraft": bool(spacecraft),
                    "--overlay": bool(overlay),
                    "--orientations": orientations,
                    "--wheel-momentum-ratio": wheel_ratio != 0.0,
                    "--damping-robust": damping_robust,
                    "--plane": plane is Plane.wheel,
                    # The (k_P, e) chart has its own ranges: a k-plane zoom was ignored.
                    "--k-y-range": plane is Plane.eccentricity and k_y_range != FULL_RANGE,
                    "--k-r-range": plane is Plane.eccentricity and k_r_range != FULL_RANGE,
                    "--h-range": h_range != WHEEL_RANGE,
                },
            ),
            err,
        )
    resolution = 1001 if resolution is None else resolution
    if plane is Plane.wheel:
        return _wheel_plane(out, kind, spacecraft, overlay, orientations, h_range, title, dpi)
    sidecar = kind is MapFormat.csv and not is_stream(out)
    guard_outputs(
        {"--out": out, "sidecar": f"{out}.json" if sidecar else None},
        [*(spacecraft or []), *(overlay or []), *(f"{o}.json" for o in overlay or [])],
    )
    try:
        grid = Grid.square(resolution, (k_y_range[0], k_y_range[1]), (k_r_range[0], k_r_range[1]))
    except GridRangeError as exc:
        bad = "--k-y-range" if exc.axis == "k_Y" else "--k-r-range"
        raise UsageError(f"{bad}: {exc}") from None
    if overlay and wheel_ratio != 0.0:
        raise UsageError(
            "--overlay draws a sweep's verdicts, which are without a wheel; "
            "not with --wheel-momentum-ratio"
        )
    if orientations and not spacecraft:
        raise UsageError(
            "--orientations marks the axis assignments of --spacecraft files; give at least one"
        )
    # Every overlay file is read, and all their problems reported, before anything
    # is drawn or written.
    problems: list[GgstabError] = []
    markers = _markers(spacecraft or [], orientations, problems, wheel_ratio)
    tracks = _tracks(overlay or [], problems)
    if problems:
        raise problems[0] if len(problems) == 1 else InputErrors(problems)
    if kind is MapFormat.csv and (markers or tracks):
        raise UsageError("--spacecraft and --overlay draw on figures; a CSV map has no overlay")

    if kind is MapFormat.csv:
        _write_csv(out, grid, err, quiet, wheel_ratio, damping_robust)
    else:
        _check_memory(grid, kind)
        _write_figure(out, kind, grid, title, dpi, markers, tracks, wheel_ratio, damping_robust)
    if not quiet and out != "-":
        from ggstab.output.io.text import rich_text

        err.print(rich_text(f"wrote {out} ({kind.value}, {grid.n_y} × {grid.n_r} cells)"))
    return Outcome.DONE


def _format(out: str, fmt: MapFormat | None) -> MapFormat:
    if out == "-":
        if fmt not in (None, MapFormat.csv):
            raise UsageError(f"--out -: standard output takes CSV only, not {fmt}")
        return MapFormat.csv
    if out == "":
        raise UsageError("--out: empty path, expected a file path")
    if Path(out).is_dir():
        raise UsageError(f"--out {out}: is a directory, expected a file path")
    if fmt is not None:
        return fmt
    suffix = Path(out).suffix.lower().lstrip(".")
    try:
        return MapFormat(suffix)
    except ValueError:
        raise UsageError(
            f"--out {out}: cannot tell the format from the extension "
            f"'{Path(out).suffix}'; use .png, .svg, .pdf or .csv, or --format"
        ) from None


def _proc_kb(path: str, field: str) -> int | None:
    try:
        with open(path, encoding="ascii") as info:
            for line in info:
                if line.startswith(field):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


def _available_bytes() -> int | None:
    """Memory this process may still use: free memory, and any address-space limit."""
    import resource

    have = _proc_kb("/proc/meminfo", "MemAvailable:")
    soft, _ = resource.getrlimit(resource.RLIMIT_AS)  # e.g. `ulimit -v`
    used = _proc_kb("/proc/self/status", "VmSize:")
    if soft != resource.RLIM_INFINITY and used is not None:
        # The base (interpreter, numpy, matplotlib) is already mapped: what is left
        # under the limit is for the cells, plus that base.
        left = soft - used + IMAGE_BASE_BYTES
        have = left if have is None else min(have, left)
    return have


def _check_memory(grid: Grid, kind: MapFormat) -> None:
    from ggstab.output.figures.region_map import MAX_DRAWN

    drawn = min(grid.n_y, MAX_DRAWN) * min(grid.n_r, MAX_DRAWN)
    need = IMAGE_BASE_BYTES + grid.n_y * grid.n_r + drawn * IMAGE_BYTES_PER_CELL
    have = _available_bytes()
    if have is not None and need > 0.8 * have:
        raise UsageError(
            f"--resolution {grid.n_y}: a {kind.value} of {grid.n_y} × {grid.n_r} "
            f"cells needs about {need / 1e9:.1f} GB of memory, and "
            f"{have / 1e9:.1f} GB is available; lower --resolution"
        )


def _markers(
    files: list[str], orientations: bool, problems: list[GgstabError], wheel_ratio: float = 0.0
) -> list[Marker]:
    if not files:
        return []
    from ggstab.assess.analysis import analyze
    from ggstab.config import load_case
    from ggstab.core.gyrostat.wheel import classify_wheel, is_stable
    from ggstab.output.figures.region_map import Marker

    def stable(k_y: float, k_r: float, k_p: float | None, rigid: bool) -> bool:
        # On a wheel map a point is judged with the map's wheel (the cell's body is
        # the point's body: k_R and k_Y fix I1 : I2 : I3).
        if wheel_ratio == 0.0:
            return rigid
        return bool(is_stable(classify_wheel(k_r, k_y, wheel_ratio, k_P=k_p)))

    markers: list[Marker] = []
    for path in files:
        try:
            a = analyze(load_case(path))
        except GgstabError as exc:
            problems.append(exc)
            continue
        markers.append(
            Marker(a.k_Y, a.k_R, a.case.spacecraft.name, stable(a.k_Y, a.k_R, a.k_P, a.stable))
        )
        if orientations:
            markers += [
                Marker(
                    o.k_Y,
                    o.k_R,
                    f"{a.case.spacecraft.name}: " + " ".join(f"b{i + 1}" for i in o.axes),
                    stable(o.k_Y, o.k_R, None, o.region.stable),
                    primary=False,
                )
                for o in a.orientations
                if not o.configured
            ]
    return markers


def _tracks(paths: list[str], problems: list[GgstabError]) -> list[Track]:
    if not paths:
        return []
    from ggstab.config.overlay import read_overlay
    from ggstab.output.figures.region_map import Track

    tracks = []
    for path in paths:
        try:
            o = read_overlay(path)
        except GgstabError as exc:
            problems.append(exc)
            continue
        tracks.append(
            Track(
                o.k_y,
                o.k_r,
                o.stable,
                o.name,
                curve=o.one_dimensional,
                cases=o.cases,
                stable_cases=o.stable_cases,
            )
        )
    return tracks


def _write_figure(
    out: str,
    kind: MapFormat,
    grid: Grid,
    title: str | None,
    dpi: int,
    markers: list[Marker],
    tracks: list[Track],
    wheel_ratio: float = 0.0,
    damping_robust: bool = False,
) -> None:
    from ggstab.core.plane import rasterize
    from ggstab.output.figures.region_map import region_map, save
    from ggstab.output.io.atomic import atomic_open

    fig = region_map(
        grid,
        rasterize(grid, wheel_ratio),
        title=title,
        markers=markers,
        tracks=tracks,
        wheel_ratio=wheel_ratio,
        damping_robust=damping_robust,
    )
    with atomic_open(out, binary=True) as handle:
        save(fig, handle, kind.value, dpi)


def _write_csv(
    out: str,
    grid: Grid,
    err: Console,
    quiet: bool,
    wheel_ratio: float = 0.0,
    damping_robust: bool = False,
) -> None:
    from rich.progress import Progress

    from ggstab import __version__
    from ggstab.output.io.atomic import ChunkedStdout, is_stream, stdout_guard
    from ggstab.output.io.commit import OutputSet, stage
    from ggstab.output.map.raster_csv import sidecar_text, write_csv

    with Progress(console=err, transient=True, disable=quiet or not err.is_terminal) as bar:
        task = bar.add_task("classifying and writing cells", total=grid.n_r)

        def advance(rows: int) -> None:
            bar.advance(task, rows)

        if out == "-":
            with stdout_guard():
                write_csv(ChunkedStdout(), grid, advance, wheel_ratio, damping_robust)
            return
        # The CSV and its sidecar are complete together or not written; a device or
        # FIFO (/dev/null, a pipe) takes the CSV but has no "beside" for a sidecar.
        with OutputSet() as outputs:
            handle = outputs.open(out)
            write_csv(handle, grid, advance, wheel_ratio, damping_robust)
            stage(handle)
            if not is_stream(out):
                outputs.write_text(
                    f"{out}.json", sidecar_text(grid, __version__, wheel_ratio, damping_robust)
                )


def _wheel_plane(
    out: str,
    kind: MapFormat,
    spacecraft: list[str] | None,
    overlay: list[str] | None,
    orientations: bool,
    h_range: tuple[float, float],
    title: str | None,
    dpi: int,
) -> Outcome:
    import math

    from ggstab.output.io.atomic import guard_outputs

    if kind is MapFormat.csv:
        raise UsageError("--plane wheel draws a chart: --out must be .png, .svg or .pdf")
    if overlay or orientations:
        raise UsageError("--plane wheel takes one --spacecraft, not --overlay or --orientations")
    if not spacecraft or len(spacecraft) != 1:
        raise UsageError("--plane wheel charts one spacecraft: give exactly one --spacecraft")
    lo, hi = h_range
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi) or max(-lo, hi) > MAX_WHEEL_RATIO:
        raise UsageError(
            f"--h-range: expected finite LOW < HIGH within ±{MAX_WHEEL_RATIO:g}, got {lo}, {hi}"
        )
    guard_outputs({"--out": out}, list[str | Path](spacecraft))

    from ggstab.assess.analysis import analyze
    from ggstab.config import load_case
    from ggstab.core.gyrostat.wheel import stable_intervals
    from ggstab.output.figures.region_map import save
    from ggstab.output.figures.wheel_chart import wheel_chart
    from ggstab.output.io.atomic import atomic_open

    a = analyze(load_case(spacecraft[0]))
    moments = a.moments_kg_m2
    omega = a.omega_rad_s
    scale = float(moments[1]) * omega if omega else None  # h = H I2 Omega (N m s)
    wheel = a.case.spacecraft.wheel_momentum_N_m_s
    configured = wheel / scale if scale else (0.0 if wheel == 0.0 else None)
    intervals = stable_intervals(moments, (lo, hi))
    fig = wheel_chart(
        moments,
        intervals,
        (lo, hi),
        name=a.case.spacecraft.name,
        scale=scale,
        configured_H=configured,
        title=title,
    )
    with atomic_open(out, binary=True) as handle:
        save(fig, handle, kind.value, dpi)
    _print_intervals(a.case.spacecraft.name, intervals, scale, (lo, hi))
    return Outcome.DONE


def _print_intervals(
    name: str, intervals: list[Any], scale: float | None, h_range: tuple[float, float]
) -> None:
    from rich.console import Console
    from rich.table import Table

    from ggstab.core.rigid.regions import Region
    from ggstab.output.io.text import rich_text

    table = Table(
        title=rich_text(
            f"{name}: stable pitch wheel momentum, H = h/(I2 Ω) in "
            f"[{h_range[0]:g}, {h_range[1]:g}]"
        ),
        caption="Ends are critical (open intervals); (edge): the range searched ends there. "
        "stiffness: K positive definite; gyroscopic: stable, but K is not positive "
        "definite, so dissipation destroys it.",
        title_justify="left",
        caption_justify="left",
    )
    if scale:
        table.add_column("h from (N m s)", justify="right")
        table.add_column("h to (N m s)", justify="right")
    table.add_column("H from", justify="right")
    table.add_column("H to", justify="right")
    table.add_column("stability")

    def end(value: float, clipped: bool, k: float) -> str:
        return f"{value * k:.6g}" + (" (edge)" if clipped else "")

    for i in intervals:
        kind = "stiffness" if i.code == Region.LAGRANGE else "gyroscopic"
        row = (
            [end(i.low, i.clipped_low, scale), end(i.high, i.clipped_high, scale)] if scale else []
        )
        row += [end(i.low, i.clipped_low, 1.0), end(i.high, i.clipped_high, 1.0)]
        table.add_row(*row, kind)
    out = Console(highlight=False, soft_wrap=True)
    if intervals:
        out.print(table)
    else:
        out.print(rich_text(f"{name}: no stable wheel momentum in the range"))
