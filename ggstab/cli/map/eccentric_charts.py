"""``map --plane eccentricity`` and ``map --eccentricity E``: eccentric-orbit charts."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ggstab.cli.map.defaults import ECCENTRIC_RESOLUTION, MAX_ECCENTRIC_RESOLUTION
from ggstab.errors import UsageError
from ggstab.exitcodes import Outcome

if TYPE_CHECKING:
    from rich.console import Console


@dataclass(frozen=True)
class EccentricRequest:
    """What the ``map`` options asked for, for an eccentric-orbit chart."""

    out: str
    kind: str  # png | svg | pdf | csv
    chart: bool  # True: the (k_P, e) chart; False: the k-plane at one eccentricity
    eccentricity: float
    resolution: int | None
    about_periodic: bool
    k_p_range: tuple[float, float]
    e_range: tuple[float, float]
    k_y_range: tuple[float, float]
    k_r_range: tuple[float, float]
    title: str | None
    dpi: int
    quiet: bool
    others: dict[str, bool]  # options that do not apply here, and whether given


def _range(option: str, value: tuple[float, float], lo: float, hi: float) -> tuple[float, float]:
    from ggstab.config.messages import number

    a, b = value
    if not (math.isfinite(a) and math.isfinite(b) and lo <= a < b <= hi):
        raise UsageError(
            f"{option}: expected LOW < HIGH within [{number(lo)}, {number(hi)}], "
            f"got {number(a)}, {number(b)}"
        )
    return a, b


def eccentric_map(req: EccentricRequest, err: Console) -> Outcome:
    """Validate, compute and write an eccentric-orbit chart.

    Raises
    ------
    UsageError
        An option that does not apply, a range or eccentricity out of bounds, a
        resolution beyond :data:`~ggstab.cli.map.defaults.MAX_ECCENTRIC_RESOLUTION`.
    """
    from ggstab.config.messages import number
    from ggstab.core.eccentric.steps import MAX_ECCENTRICITY

    what = "--plane eccentricity" if req.chart else "--eccentricity"
    given = [k for k, v in req.others.items() if v]
    if given:
        raise UsageError(f"{', '.join(given)}: not with {what}")
    if req.chart and req.eccentricity != 0.0:
        raise UsageError("--eccentricity: not with --plane eccentricity (use --e-range)")
    if not req.chart and not (0.0 < req.eccentricity <= MAX_ECCENTRICITY):
        raise UsageError(
            f"--eccentricity: expected 0 < E <= {number(MAX_ECCENTRICITY)}, "
            f"got {number(req.eccentricity)}"
        )
    n = ECCENTRIC_RESOLUTION if req.resolution is None else req.resolution
    if n > MAX_ECCENTRIC_RESOLUTION:
        raise UsageError(
            f"--resolution {n}: the eccentric-orbit charts integrate every cell over an "
            f"orbit; at most {MAX_ECCENTRIC_RESOLUTION} per axis"
        )
    from ggstab.output.io.atomic import guard_outputs, is_stream

    sidecar = req.kind == "csv" and not is_stream(req.out)
    guard_outputs({"--out": req.out, "sidecar": f"{req.out}.json" if sidecar else None}, [])
    if req.chart:
        k_p = _range("--k-p-range", req.k_p_range, -1.0, 1.0)
        e = _range("--e-range", req.e_range, 0.0, MAX_ECCENTRICITY)
        _pitch_chart(req, n, k_p, e, err)
    else:
        if req.kind == "csv":
            raise UsageError("--eccentricity draws a figure: --out must be .png, .svg or .pdf")
        k_y = _range("--k-y-range", req.k_y_range, -1.0, 1.0)
        k_r = _range("--k-r-range", req.k_r_range, -1.0, 1.0)
        _plane(req, n, k_y, k_r, err)
    if not req.quiet and req.out != "-":
        from ggstab.output.io.text import rich_text

        err.print(rich_text(f"wrote {req.out} ({req.kind}, {n} × {n} cells)"))
    return Outcome.DONE


def _pitch_chart(
    req: EccentricRequest,
    n: int,
    k_p: tuple[float, float],
    e: tuple[float, float],
    err: Console,
) -> None:
    from rich.progress import Progress

    from ggstab.core.eccentric import pitch_chart
    from ggstab.core.eccentric.chart import centres

    csv = req.kind == "csv"
    periodic = req.about_periodic or csv  # the CSV has both kinds
    with Progress(console=err, transient=True, disable=req.quiet or not err.is_terminal) as bar:
        task = bar.add_task("Floquet over the (k_P, e) grid", total=n * n)
        chart = pitch_chart(
            centres(*k_p, n),
            centres(*e, n),
            periodic=periodic,
            progress=lambda done: bar.advance(task, done),
        )
    if csv:
        from ggstab import __version__
        from ggstab.output.io.atomic import ChunkedStdout, is_stream, stdout_guard
        from ggstab.output.io.commit import OutputSet, stage
        from ggstab.output.map.eccentric_csv import chart_sidecar_text, write_chart_csv

        if req.out == "-":
            with stdout_guard():
                write_chart_csv(ChunkedStdout(), chart)
            return
        with OutputSet() as outputs:
            handle = outputs.open(req.out)
            write_chart_csv(handle, chart)
            stage(handle)
            if not is_stream(req.out):
                outputs.write_text(f"{req.out}.json", chart_sidecar_text(chart, __version__))
        return
    from ggstab.output.figures.eccentric_chart import pitch_chart_figure
    from ggstab.output.figures.saving import save
    from ggstab.output.io.atomic import atomic_open

    fig = pitch_chart_figure(
        chart, about="periodic" if req.about_periodic else "zero", title=req.title
    )
    with atomic_open(req.out, binary=True) as handle:
        save(fig, handle, req.kind, req.dpi)


def _plane(
    req: EccentricRequest,
    n: int,
    k_y: tuple[float, float],
    k_r: tuple[float, float],
    err: Console,
) -> None:
    from rich.progress import Progress

    from ggstab.core.eccentric import eccentric_plane
    from ggstab.core.eccentric.chart import centres
    from ggstab.output.figures.eccentric_chart import eccentric_plane_figure
    from ggstab.output.figures.saving import save
    from ggstab.output.io.atomic import atomic_open

    ky, kr = centres(*k_y, n), centres(*k_r, n)
    with Progress(console=err, transient=True, disable=req.quiet or not err.is_terminal) as bar:
        task = bar.add_task(f"Floquet over the k-plane at e = {req.eccentricity:g}", total=n * n)
        codes = eccentric_plane(
            ky, kr, req.eccentricity, progress=lambda done: bar.advance(task, done)
        )
    fig = eccentric_plane_figure(
        ky, kr, codes, req.eccentricity, k_y_range=k_y, k_r_range=k_r, title=req.title
    )
    with atomic_open(req.out, binary=True) as handle:
        save(fig, handle, req.kind, req.dpi)
