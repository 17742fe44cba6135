"""``map --plane wheel``: the stable pitch-wheel momenta of one spacecraft, charted and listed."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ggstab.cli.map.defaults import MAX_WHEEL_RATIO, MapFormat
from ggstab.errors import UsageError
from ggstab.exitcodes import Outcome


def wheel_plane(
    out: str,
    kind: MapFormat,
    spacecraft: list[str] | None,
    overlay: list[str] | None,
    orientations: bool,
    h_range: tuple[float, float],
    title: str | None,
    dpi: int,
) -> Outcome:
    """Validate, compute and write the wheel chart of one spacecraft; print its intervals.

    Raises
    ------
    UsageError
        A CSV output, options that do not apply, not exactly one spacecraft, an
        H range that is not finite and increasing within ±MAX_WHEEL_RATIO.
    """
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
    from ggstab.assess.markers import wheel_axis
    from ggstab.config import load_case
    from ggstab.core.gyrostat.wheel import stable_intervals
    from ggstab.output.figures.region_map import save
    from ggstab.output.figures.wheel_chart import wheel_chart
    from ggstab.output.io.commit import OutputSet, stage

    case = load_case(spacecraft[0])
    _refuse_wheel_chart(spacecraft[0], case)
    a = analyze(case)
    axis = wheel_axis(a)  # h = H I2 Omega (N m s)
    intervals = stable_intervals(a.moments_kg_m2, (lo, hi))
    fig = wheel_chart(
        a.moments_kg_m2,
        intervals,
        (lo, hi),
        name=a.case.spacecraft.name,
        scale=axis.scale,
        configured_H=axis.configured,
        title=title,
    )
    # The chart and the table on stdout are complete together: the chart is committed
    # only once the table has been written and flushed.
    with OutputSet() as outputs:
        handle = outputs.open(out, binary=True)
        save(fig, handle, kind.value, dpi)
        stage(handle)
        _print_intervals(a.case.spacecraft.name, intervals, axis.scale, (lo, hi))
    return Outcome.DONE


def _refuse_wheel_chart(source: str, case: Any) -> None:
    """Refuse what the wheel chart cannot draw: rings, and an eccentric orbit.

    The chart's stable intervals are the wheel's closed forms for a body without rings
    in a circular orbit. Rings (damped or free: a free ring is not the rigid body) move
    the stable set, and ``check`` refuses a wheel in an eccentric orbit (its Floquet
    analysis is the rigid body's), so drawing either would silently be another body's.
    """
    sc = case.spacecraft
    if sc.dampers:
        n = len(sc.dampers)
        raise UsageError(
            f"--plane wheel: {source} has {n} [[damper]] ring{'s' if n > 1 else ''}; the "
            "wheel chart is the wheel's closed form for the body without rings, and rings "
            "(damped or free) change the stable set. Remove the [[damper]] tables to chart "
            "the wheel alone, or judge the configured wheel and rings with `ggstab check`"
        )
    orbit = case.orbit
    if orbit is not None and orbit.eccentricity > 0.0:
        raise UsageError(
            f"--plane wheel: {source} has orbit.eccentricity = {orbit.eccentricity!r}; the "
            "wheel chart is for circular orbits (check refuses a wheel in an eccentric "
            "orbit: that analysis is the rigid body's). Give eccentricity = 0"
        )


def _print_intervals(
    name: str, intervals: list[Any], scale: float | None, h_range: tuple[float, float]
) -> None:
    from rich.console import Console
    from rich.table import Table

    from ggstab.core.rigid.regions import Region
    from ggstab.output.io.atomic import stdout_closed, stdout_guard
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
    with stdout_guard():
        out = Console(highlight=False, soft_wrap=True)
        out.on_broken_pipe = stdout_closed  # type: ignore[method-assign]
        if intervals:
            out.print(table)
        else:
            out.print(rich_text(f"{name}: no stable wheel momentum in the range"))
