"""``map`` of the (k_Y, k_R) plane: the region map, its CSV, markers and overlays."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from ggstab.cli.map.defaults import MapFormat
from ggstab.errors import GgstabError, InputErrors, UsageError
from ggstab.exitcodes import Outcome

if TYPE_CHECKING:
    from rich.console import Console

    from ggstab.core.plane import Grid
    from ggstab.output.figures.region_map import Marker, Track


@dataclass(frozen=True)
class KPlaneRequest:
    """What the ``map`` options asked for, for the k-plane."""

    out: str
    kind: MapFormat
    spacecraft: list[str]
    overlay: list[str]
    orientations: bool
    resolution: int
    k_y_range: tuple[float, float]
    k_r_range: tuple[float, float]
    wheel_ratio: float
    damping_robust: bool
    title: str | None
    dpi: int
    quiet: bool


def k_plane_map(req: KPlaneRequest, err: Console) -> Outcome:
    """Validate, classify and write the k-plane map (a figure or the CSV and its sidecar).

    Raises
    ------
    UsageError
        A range outside the plane, options that do not go together, a figure too
        large for the memory available.
    InputErrors
        Every unreadable ``--spacecraft`` or ``--overlay`` file, all at once.
    """
    from ggstab.core.plane import Grid, GridRangeError
    from ggstab.output.io.atomic import guard_outputs, is_stream

    out, kind = req.out, req.kind
    sidecar = kind is MapFormat.csv and not is_stream(out)
    guard_outputs(
        {"--out": out, "sidecar": f"{out}.json" if sidecar else None},
        [*req.spacecraft, *req.overlay, *(f"{o}.json" for o in req.overlay)],
    )
    try:
        grid = Grid.square(req.resolution, req.k_y_range, req.k_r_range)
    except GridRangeError as exc:
        bad = "--k-y-range" if exc.axis == "k_Y" else "--k-r-range"
        raise UsageError(f"{bad}: {exc}") from None
    if req.overlay and req.wheel_ratio != 0.0:
        raise UsageError(
            "--overlay draws a sweep's verdicts, which are without a wheel; "
            "not with --wheel-momentum-ratio"
        )
    if req.orientations and not req.spacecraft:
        raise UsageError(
            "--orientations marks the axis assignments of --spacecraft files; give at least one"
        )
    # Every overlay file is read, and all their problems reported, before anything
    # is drawn or written.
    problems: list[GgstabError] = []
    markers = _markers(req.spacecraft, req.orientations, problems, req.wheel_ratio)
    tracks = _tracks(req.overlay, problems)
    if problems:
        raise problems[0] if len(problems) == 1 else InputErrors(problems)
    if kind is MapFormat.csv and (markers or tracks):
        raise UsageError("--spacecraft and --overlay draw on figures; a CSV map has no overlay")

    if kind is MapFormat.csv:
        _write_csv(out, grid, err, req.quiet, req.wheel_ratio, req.damping_robust)
    else:
        _check_memory(grid, kind)
        _write_figure(req, grid, markers, tracks)
    if not req.quiet and out != "-":
        from ggstab.output.io.text import rich_text

        err.print(rich_text(f"wrote {out} ({kind.value}, {grid.n_y} × {grid.n_r} cells)"))
    return Outcome.DONE


def _check_memory(grid: Grid, kind: MapFormat) -> None:
    from ggstab.output.figures.region_map import MAX_DRAWN
    from ggstab.output.map.memory import shortfall

    short = shortfall(grid.n_y, grid.n_r, MAX_DRAWN)
    if short is not None:
        need, have = short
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
    from ggstab.assess.analysis import Analysis, analyze
    from ggstab.assess.markers import points
    from ggstab.config import load_case
    from ggstab.output.figures.region_map import Marker

    analyses: list[Analysis] = []
    for path in files:
        try:
            analyses.append(analyze(load_case(path)))
        except GgstabError as exc:
            problems.append(exc)
    return [
        Marker(p.k_Y, p.k_R, p.label, p.stable, primary=p.primary)
        for p in points(analyses, orientations, wheel_ratio)
    ]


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
                parameter=o.parameter,
                values=o.values,
                case=o.case,
                crossings=o.crossings,
            )
        )
    return tracks


def _write_figure(
    req: KPlaneRequest, grid: Grid, markers: list[Marker], tracks: list[Track]
) -> None:
    from ggstab.core.plane import rasterize
    from ggstab.output.figures.region_map import region_map, save
    from ggstab.output.io.atomic import atomic_open

    fig = region_map(
        grid,
        rasterize(grid, req.wheel_ratio),
        title=req.title,
        markers=markers,
        tracks=tracks,
        wheel_ratio=req.wheel_ratio,
        damping_robust=req.damping_robust,
    )
    with atomic_open(req.out, binary=True) as handle:
        save(fig, handle, req.kind.value, req.dpi)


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
