"""``ggstab design SPEC``: the lightest (or best) design that meets the requirements."""

from __future__ import annotations

from enum import StrEnum
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ggstab.errors import UsageError
from ggstab.exitcodes import Outcome

if TYPE_CHECKING:
    from rich.console import Console
    from rich.progress import Progress

    from ggstab.design.problem import DesignProblem
    from ggstab.design.result import DesignResult
    from ggstab.output.io.commit import OutputSet


class DesignFormat(StrEnum):
    """Formats of the report on stdout."""

    table = "table"
    json = "json"


def design_command(
    spec_path: Annotated[
        # str, not Path: Typer would turn "" into Path("."), a directory.
        str, typer.Argument(metavar="SPEC", help="Design spec (TOML).", show_default=False)
    ],
    fmt: Annotated[
        DesignFormat,
        typer.Option("--format", "-f", help="Report on stdout: table or json."),
    ] = DesignFormat.table,
    summary_path: Annotated[
        str | None,  # not Path: Typer would turn "" into "." (a directory)
        typer.Option("--summary", metavar="PATH", help="Also write the JSON report to this file."),
    ] = None,
    csv_path: Annotated[
        str | None,
        typer.Option(
            "--csv",
            metavar="PATH",
            help="Every sampled candidate as CSV: its variables, objectives, each "
            "requirement's slack, feasible and on_front.",
            show_default=False,
        ),
    ] = None,
    plot: Annotated[
        str | None,
        typer.Option(
            "--plot",
            metavar="PATH",
            help="Picture of the candidates, the Pareto front and the optimum (.png, .svg "
            "or .pdf); one objective: against the first variable.",
            show_default=False,
        ),
    ] = None,
    write_config: Annotated[
        str | None,
        typer.Option(
            "--write-config",
            metavar="PATH",
            help="The optimum's config for check and simulate: the base as written, with "
            "the optimum's values at their keys (not written when no design is feasible).",
            show_default=False,
        ),
    ] = None,
    force: Annotated[
        bool,
        typer.Option(
            "--force",
            metavar="",
            help="Run more than the 10,000,000 evaluated cases or 20,000 simulated runs "
            "the limits allow.",
        ),
    ] = False,
    quiet: Annotated[
        bool, typer.Option("--quiet", "-q", metavar="", help="No progress bar.")
    ] = False,
) -> Outcome:
    """Size a design: minimize or trade off objectives subject to requirements.

    Exit 0: a design meets every requirement; 1: none does (the binding ones named); 2: bad input.
    """
    from rich.console import Console

    from ggstab.design.load import load_problem
    from ggstab.output.io.commit import OutputSet

    kind = _figure_kind(plot) if plot is not None else None
    problem = load_problem(spec_path, force=force)
    data = _prepare(problem, spec_path, summary_path, csv_path, plot, write_config)
    err = Console(stderr=True, highlight=False)
    with _progress(err, quiet) as bar:
        task = bar.add_task("evaluating candidates", total=1.0)

        def advance(fraction: float) -> None:
            bar.update(task, completed=fraction)

        result = _search(problem, advance)
    from ggstab.output.design.design_json import design_result_record, design_text

    record = design_result_record(result)
    text = design_text(record)
    # Every output, stdout included, is complete together or not written: the files
    # are staged and committed only after stdout has been written and flushed.
    with OutputSet() as outputs:
        if summary_path is not None:
            outputs.write_text(summary_path, text)
        if csv_path is not None:
            _write_csv(outputs, csv_path, result)
        if plot is not None and kind is not None:
            _write_plot(outputs, plot, kind, result)
        if write_config is not None and data is not None and result.optimum is not None:
            from ggstab.output.design.optimum_config import optimum_config_text

            outputs.write_text(
                write_config, optimum_config_text(problem, data, result.optimum.variables)
            )
        _write_report(record, text, fmt)
    if write_config is not None and result.optimum is None:
        _notice(f"--write-config {write_config}: not written, no design meets the requirements")
    return Outcome.DONE if result.feasible else Outcome.FINDING


def _search(problem: DesignProblem, advance: Any) -> DesignResult:
    from ggstab.design.search import search

    try:
        return search(problem, progress=advance)
    except MemoryError:
        raise UsageError(
            f"{problem.source}: not enough memory for {problem.samples} candidates of "
            f"{problem.uncertainty_samples} draws; lower samples or uncertainty_samples"
        ) from None


def _prepare(
    problem: DesignProblem,
    spec_path: str,
    summary_path: str | None,
    csv_path: str | None,
    plot: str | None,
    write_config: str | None,
) -> dict[str, Any] | None:
    """Guard the outputs and, for --write-config, check every variable can be written.

    Returns the base's TOML data for --write-config (None without it). Every check that
    can fail on the user's input is made here, before the search runs.
    """
    from ggstab.output.io.atomic import guard_outputs

    base = problem.spec.base.source
    guard_outputs(
        {
            "--summary": summary_path,
            "--csv": csv_path,
            "--plot": plot,
            "--write-config": write_config,
        },
        [spec_path, *([base] if base != str(spec_path) else [])],
        stdout_ok=(),
    )
    if write_config is None:
        return None
    from ggstab.output.design.optimum_config import base_document, unwritable

    data = base_document(problem)
    problems = unwritable(problem, data)
    if problems:
        raise UsageError(
            f"--write-config {write_config}: the optimum cannot be written into the base "
            f"{base} as it is written:\n  " + "\n  ".join(problems)
        )
    return data


def _figure_kind(path: str) -> str:
    """Return ``png``, ``svg`` or ``pdf`` from --plot's extension."""
    from pathlib import Path

    kind = Path(path).suffix.lower().lstrip(".")
    if kind not in ("png", "svg", "pdf"):
        raise UsageError(f"--plot {path}: the figure is written as .png, .svg or .pdf")
    return kind


def _progress(err: Console, quiet: bool) -> Progress:
    """Make the progress bar on stderr: off with --quiet or when stderr is not a terminal."""
    from rich.progress import BarColumn, Progress, TaskProgressColumn, TimeRemainingColumn

    return Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        TaskProgressColumn(),
        TimeRemainingColumn(),
        console=err,
        transient=True,
        disable=quiet or not err.is_terminal,
    )


def _write_csv(outputs: OutputSet, path: str, result: DesignResult) -> None:
    from ggstab.output.design.design_rows import write_candidates
    from ggstab.output.io.commit import stage

    handle = outputs.open(path)
    write_candidates(result, handle)
    stage(handle)


def _write_plot(outputs: OutputSet, path: str, kind: str, result: DesignResult) -> None:
    from ggstab.output.figures.pareto import DPI, pareto_figure
    from ggstab.output.figures.saving import save
    from ggstab.output.io.commit import stage

    handle = outputs.open(path, binary=True)
    save(pareto_figure(result, dpi=DPI), handle, kind, int(DPI))
    stage(handle)


def _write_report(record: dict[str, Any], text: str, fmt: DesignFormat) -> None:
    """Write the report to stdout as JSON (``text``) or as a table."""
    from ggstab.output.io.atomic import stdout_closed, stdout_guard, write_stdout

    if fmt is DesignFormat.json:
        write_stdout(text)
        return
    from rich.console import Console

    from ggstab.output.design.design_report import render_design

    with stdout_guard():
        console = Console()
        console.on_broken_pipe = stdout_closed  # type: ignore[method-assign]
        render_design(record, console)


def _notice(text: str) -> None:
    """Print a note on stderr, in yellow."""
    from rich.console import Console

    from ggstab.output.io.text import rich_text

    Console(stderr=True, highlight=False).print(rich_text(text, "yellow"), soft_wrap=True)
