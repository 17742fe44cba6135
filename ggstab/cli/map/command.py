"""``ggstab map --out FILE``: the options, checked, and handed to the chart asked for.

The charts are one module each: :mod:`.k_plane` (the (k_Y, k_R) region map and its
CSV), :mod:`.wheel_plane` (``--plane wheel``) and :mod:`.eccentric_charts`
(``--plane eccentricity`` and ``--eccentricity E``); each imports its work when it
runs, so ``--help`` loads none of it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ggstab.cli.map.defaults import (
    E_RANGE,
    ECCENTRIC_RESOLUTION,
    FULL_RANGE,
    MAX_RESOLUTION,
    MAX_WHEEL_RATIO,
    RESOLUTION,
    WHEEL_RANGE,
    MapFormat,
    PitchAbout,
    Plane,
)
from ggstab.errors import UsageError
from ggstab.exitcodes import Outcome


def map_command(
    ctx: typer.Context,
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
            help=f"Cells per axis \\[default: 1001; {ECCENTRIC_RESOLUTION} for the "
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

    from ggstab.cli.options import on_command_line, refuse_unused

    err = Console(stderr=True, highlight=False)

    import math

    if not math.isfinite(wheel_ratio) or abs(wheel_ratio) > MAX_WHEEL_RATIO:
        raise UsageError(
            f"--wheel-momentum-ratio: expected a finite H within ±{MAX_WHEEL_RATIO:g}, "
            f"got {wheel_ratio}"
        )
    kind = _format(out, fmt)
    # An option that does nothing in the map asked for is refused, not ignored: given on
    # the command line (even at its default value) or away from its default.
    typed = on_command_line(ctx)

    def given(name: str, differs: bool) -> bool:
        return differs or name in typed

    if kind is MapFormat.csv:
        refuse_unused(
            {"--title": given("title", title is not None), "--dpi": given("dpi", dpi != 200)},
            "a CSV map is cells, not a figure",
        )
    eccentric_only = {
        "--about": given("about", about is not PitchAbout.periodic),
        "--k-p-range": given("k_p_range", k_p_range != FULL_RANGE),
        "--e-range": given("e_range", e_range != E_RANGE),
    }
    if plane is not Plane.eccentricity and any(eccentric_only.values()):
        used = ", ".join(k for k, v in eccentric_only.items() if v)
        raise UsageError(f"{used}: only with --plane eccentricity")
    if plane is Plane.eccentricity or eccentricity != 0.0:
        from ggstab.cli.map.eccentric_charts import EccentricRequest, eccentric_map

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
                    "--wheel-momentum-ratio": given("wheel_ratio", wheel_ratio != 0.0),
                    "--damping-robust": given("damping_robust", damping_robust),
                    "--plane": plane is Plane.wheel,
                    # The (k_P, e) chart has its own ranges: a k-plane zoom was ignored.
                    "--k-y-range": plane is Plane.eccentricity
                    and given("k_y_range", k_y_range != FULL_RANGE),
                    "--k-r-range": plane is Plane.eccentricity
                    and given("k_r_range", k_r_range != FULL_RANGE),
                    "--h-range": given("h_range", h_range != WHEEL_RANGE),
                },
            ),
            err,
        )
    if plane is Plane.wheel:
        refuse_unused(
            {
                "--wheel-momentum-ratio": given("wheel_ratio", wheel_ratio != 0.0),
                "--resolution": given("resolution", resolution is not None),
                "--k-y-range": given("k_y_range", k_y_range != FULL_RANGE),
                "--k-r-range": given("k_r_range", k_r_range != FULL_RANGE),
                "--damping-robust": given("damping_robust", damping_robust),
            },
            "--plane wheel charts H over --h-range and marks each interval stiffness or "
            "gyroscopic",
        )
    else:
        refuse_unused(
            {"--h-range": given("h_range", h_range != WHEEL_RANGE)}, "only with --plane wheel"
        )
    if plane is Plane.wheel:
        from ggstab.cli.map.wheel_plane import wheel_plane

        return wheel_plane(out, kind, spacecraft, overlay, orientations, h_range, title, dpi)
    from ggstab.cli.map.k_plane import KPlaneRequest, k_plane_map

    request = KPlaneRequest(
        out=out,
        kind=kind,
        spacecraft=spacecraft or [],
        overlay=overlay or [],
        orientations=orientations,
        resolution=RESOLUTION if resolution is None else resolution,
        k_y_range=(k_y_range[0], k_y_range[1]),
        k_r_range=(k_r_range[0], k_r_range[1]),
        wheel_ratio=wheel_ratio,
        damping_robust=damping_robust,
        title=title,
        dpi=dpi,
        quiet=quiet,
    )
    return k_plane_map(request, err)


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
