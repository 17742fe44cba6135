"""``ggstab check FILE...``: the stability verdict of each spacecraft config."""

from __future__ import annotations

from enum import StrEnum
from typing import TYPE_CHECKING, Annotated

import typer

from ggstab.errors import UsageError
from ggstab.exitcodes import Outcome

if TYPE_CHECKING:  # the work is imported when the command runs, not for --help
    from rich.console import Console

    from ggstab.assess.analysis import Analysis
    from ggstab.output.check.records import Record
    from ggstab.output.ci.gates import CheckReport


class CheckFormat(StrEnum):
    """Output formats of ``check``."""

    table = "table"
    json = "json"
    csv = "csv"
    markdown = "markdown"
    github = "github"


def check(
    files: Annotated[
        list[str],  # not Path: Path("") would become "." (a directory)
        typer.Argument(
            metavar="FILE...",
            help="Spacecraft config files (TOML). Each is reported even if another fails.",
            show_default=False,
        ),
    ],
    fmt: Annotated[
        CheckFormat,
        typer.Option(
            "--format",
            "-f",
            help="table: rich report; json: one document; csv: one row per "
            "file; markdown: a table for CI job summaries; github: GitHub Actions "
            "annotations on the TOML lines responsible.",
        ),
    ] = CheckFormat.table,
    output: Annotated[
        str | None,  # not Path: Typer would turn "" into "." (a directory)
        typer.Option(
            "--output",
            "-o",
            metavar="PATH",
            help="Write the report to this file (atomically) instead of stdout ('-': stdout).",
        ),
    ] = None,
    junit: Annotated[
        str | None,  # not Path: Typer would turn "" into "." (a directory)
        typer.Option(
            "--junit",
            metavar="PATH",
            help="Also write JUnit XML: one test case per file; unstable or critical "
            "fails, an unreadable file errors.",
        ),
    ] = None,
    min_margin: Annotated[
        float | None,
        typer.Option(
            "--min-margin",
            metavar="X",
            min=0.0,
            help="Fail (exit 1) a body that is stable but closer than X to a stability "
            "boundary (the margin, a distance in the k-plane).",
            show_default=False,
        ),
    ] = None,
    baseline: Annotated[
        str | None,
        typer.Option(
            "--baseline",
            metavar="PREVIOUS.json",
            help="Compare with an earlier --format json output of check: bodies matched "
            "by source path, then name; changes shown in every format.",
            show_default=False,
        ),
    ] = None,
    max_margin_drop: Annotated[
        float | None,
        typer.Option(
            "--max-margin-drop",
            metavar="X",
            min=0.0,
            help="With --baseline: fail (exit 1) when a margin fell by more than X or a "
            "verdict got worse.",
            show_default=False,
        ),
    ] = None,
    only_spacecraft: Annotated[
        bool,
        typer.Option(
            "--only-spacecraft",
            metavar="",
            help="Skip the files that have no \\[spacecraft] table (for hooks given every "
            "changed TOML file); a near miss such as \\[Spacecraft] is checked and fails.",
        ),
    ] = False,
    exit_zero: Annotated[
        bool,
        typer.Option(
            "--exit-zero",
            metavar="",
            help="Exit 0 even when a spacecraft is unstable (errors still exit 2).",
        ),
    ] = False,
    settle_from: Annotated[
        float,
        typer.Option(
            "--settle-from",
            metavar="DEG",
            help="With ring dampers: the libration amplitude the settling time starts from "
            "(degrees).",
        ),
    ] = 10.0,
    settle_to: Annotated[
        float,
        typer.Option(
            "--settle-to",
            metavar="DEG",
            help="With ring dampers: the amplitude the settling time ends at (degrees, "
            "below --settle-from).",
        ),
    ] = 1.0,
    aero: Annotated[
        bool,
        typer.Option(
            "--aero",
            metavar="",
            help="With \\[aero]: include drag's stiffness (about the equilibrium, averaged over "
            "the orbit) in the verdict and its margin; exit 1 if it makes the body unstable.",
        ),
    ] = False,
    brief: Annotated[
        bool,
        typer.Option(
            "--brief",
            metavar="",
            help="One line per file (FILE: verdict, margin), then the full report of each "
            "file that fails (for hooks); table format only. Exit codes are unchanged.",
        ),
    ] = False,
) -> Outcome:
    """Check the gravity-gradient stability of spacecraft configs.

    Exit 0 if all are stable, 1 if any is unstable or critical (or fails
    --min-margin or --max-margin-drop), 2 if any file could not be read or
    validated (the others are still reported).
    """
    from rich.console import Console

    from ggstab.assess.analysis import analyze
    from ggstab.cli.options import consistent
    from ggstab.config import load_case
    from ggstab.errors import ConfigError
    from ggstab.output.check.formats import to_junit
    from ggstab.output.check.records import analysis_record, error_record
    from ggstab.output.ci.gates import check_report
    from ggstab.output.ci.gates import failed as gate_failed
    from ggstab.output.io.atomic import guard_outputs, write_stdout
    from ggstab.output.io.commit import OutputSet
    from ggstab.output.io.text import rich_text

    if output == "-":  # as for map and sweep: standard output
        output = None
    if max_margin_drop is not None and baseline is None:
        raise UsageError("--max-margin-drop compares with a baseline: give --baseline")
    _check_settle(settle_from, settle_to)
    if brief and fmt is not CheckFormat.table:
        raise UsageError(f"--brief shortens the table report: not with --format {fmt.value}")
    guard_outputs(
        {"--output": output, "--junit": junit},
        [*files, *([baseline] if baseline is not None else [])],
    )
    previous = None
    if baseline is not None:
        from ggstab.config.baseline import CHECK_SCHEMA, read_baseline

        previous = read_baseline(baseline, CHECK_SCHEMA)
    if only_spacecraft:
        from ggstab.config.read import has_spacecraft_table

        files = [f for f in files if has_spacecraft_table(f)]
    err = Console(stderr=True, highlight=False)
    records: list[Record] = []
    analyses: list[Analysis] = []
    failed = False
    for path in files:
        try:
            analysis = analyze(
                consistent(load_case(path)),
                settle_from_deg=settle_from,
                settle_to_deg=settle_to,
                aero=aero,
            )
        except ConfigError as exc:
            failed = True
            err.print(rich_text(f"error: {exc}", "red", keep="\n"), soft_wrap=True)
            records.append(
                error_record(
                    str(path), str(exc), [{"key": i.key, "message": i.message} for i in exc.issues]
                )
            )
            continue
        analyses.append(analysis)
        records.append(analysis_record(analysis))
    report = check_report(records, min_margin, previous, max_margin_drop)
    if aero:
        for a in analyses:
            if a.aero is None:
                err.print(
                    rich_text(
                        f"warning: {a.case.source}: --aero adds drag's stiffness, and this "
                        "config names no drag ([aero]): its verdict is unchanged",
                        "yellow",
                    ),
                    soft_wrap=True,
                )

    # Every output, stdout included, is complete together or not written: the files are
    # staged, then stdout is written and flushed, then the files are committed; a full
    # disk or a reader closing stdout early (| head) leaves none of them.
    with OutputSet() as outputs:
        if output is not None:
            outputs.write_text(output, _format(fmt, report, analyses, to_file=True, brief=brief))
        if junit is not None:
            outputs.write_text(junit, to_junit(report.records))
        if output is None:
            text = _format(fmt, report, analyses, to_file=False, brief=brief)
            if text:
                write_stdout(text)
    _step_summary(report, err)

    if failed:
        return Outcome.BAD_INPUT
    if not exit_zero and (any(not a.holds for a in analyses) or gate_failed(report.records)):
        return Outcome.FINDING
    return Outcome.DONE


def _check_settle(start: float, end: float) -> None:
    """Refuse settling amplitudes that are not in (0°, 90°) and decreasing.

    The settling time is linear theory's (the slowest mode's e-folds): an amplitude of
    90° or more is past the hemisphere of the equilibrium, no libration at all.
    """
    import math

    for name, value in (("--settle-from", start), ("--settle-to", end)):
        if not (math.isfinite(value) and 0.0 < value < 90.0):
            raise UsageError(
                f"{name} {value!r}: expected a libration amplitude in degrees, more than 0 "
                "and less than 90"
            )
    if not start > end:
        raise UsageError(
            f"--settle-from {start!r} must be larger than --settle-to {end!r}: the settling "
            "time is how long the amplitude takes to fall from one to the other"
        )


def _step_summary(report: CheckReport, err: Console) -> None:
    """Append the Markdown report to $GITHUB_STEP_SUMMARY when it is set."""
    import os

    if not os.environ.get("GITHUB_STEP_SUMMARY"):  # not on GitHub Actions: nothing to build
        return
    from ggstab.errors import OutputError
    from ggstab.output.ci.github import append_step_summary
    from ggstab.output.io.text import rich_text

    try:
        append_step_summary("## ggstab check\n\n" + report.markdown())
    except OutputError as exc:  # the verdicts and exit code stand; the summary page lacks it
        err.print(rich_text(f"warning: {exc}", "yellow"), soft_wrap=True)


def _format(
    fmt: CheckFormat,
    report: CheckReport,
    analyses: list[Analysis],
    to_file: bool,
    brief: bool = False,
) -> str:
    import io
    import os

    from rich.console import Console

    from ggstab.output.check.formats import to_csv, to_json
    from ggstab.output.io.atomic import stdout_closed, stdout_guard

    records, comparison = report.records, report.comparison
    if fmt is CheckFormat.json:
        return to_json(records, extra=report.document_keys())
    if fmt is CheckFormat.csv:
        return to_csv(records, None if comparison is None else comparison.vanished)
    if fmt is CheckFormat.markdown:
        return report.markdown()
    if fmt is CheckFormat.github:
        from ggstab.config.locate import locate_file
        from ggstab.output.ci.github import check_annotations

        return check_annotations(
            records,
            locate_file,
            comparison=comparison,
            workspace=os.environ.get("GITHUB_WORKSPACE"),
        )
    if not to_file:
        console = Console()
        console.on_broken_pipe = stdout_closed  # type: ignore[method-assign]
        with stdout_guard():
            _table(report, analyses, console, brief)
        return ""
    buffer = io.StringIO()
    console = Console(file=buffer, width=120, no_color=True, force_terminal=False)
    _table(report, analyses, console, brief)
    return "".join(line.rstrip() + "\n" for line in buffer.getvalue().splitlines())


def _table(report: CheckReport, analyses: list[Analysis], console: Console, brief: bool) -> None:
    """Print the table report: every file's, or with ``brief`` a line each and the failures'."""
    from ggstab.output.check.formats import to_line
    from ggstab.output.check.report import render
    from ggstab.output.ci.gates import fails, render_gates
    from ggstab.output.io.text import rich_text

    records = report.records
    # The analyses are the records that are not errors, in order.
    read = [r for r in records if r["error"] is None]
    if not brief:
        for a in analyses:
            render(a, console)
    else:
        for r in records:
            console.print(rich_text(to_line(r)), soft_wrap=True)
        failing = [a for a, r in zip(analyses, read, strict=True) if fails(r)]
        if failing:
            console.print()
        for a in failing:
            render(a, console)
    render_gates(records, report.comparison, console)
