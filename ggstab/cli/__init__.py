"""The ``ggstab`` command line: parse, call, format. No physics here.

Commands return an :class:`~ggstab.exitcodes.Outcome`; :func:`run` is the one place
where outcomes and exceptions become exit codes.
"""

from __future__ import annotations

import os
import signal
import sys
import traceback
from collections.abc import Sequence
from typing import Annotated

import typer

from ggstab.errors import GgstabError
from ggstab.exitcodes import OUTCOME_STATUS, ExitStatus, Outcome

app = typer.Typer(
    name="ggstab",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode="rich",
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _version(value: bool) -> None:
    if value:
        from ggstab import __version__

        typer.echo(f"ggstab {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool,
        typer.Option(
            "--version",
            metavar="",
            is_eager=True,
            callback=_version,
            help="Print the version and exit.",
        ),
    ] = False,
    show_traceback: Annotated[
        bool,
        typer.Option(
            "--traceback",
            metavar="",
            help="On an error, print the Python traceback (for bug reports).",
        ),
    ] = False,
) -> None:
    """Gravity-gradient attitude stability: circular and eccentric orbits, wheels, dampers.

    Exit codes: 0 all stable (or output written), 1 unstable or critical found,
    2 usage, config or I/O error, 70 internal error, 130 interrupted.
    """


def _register() -> None:
    from ggstab.cli.check import check
    from ggstab.cli.map import map_command
    from ggstab.cli.simulate import simulate_command
    from ggstab.cli.sweep import sweep_command

    app.command("check", no_args_is_help=True)(check)
    app.command("map", no_args_is_help=True)(map_command)
    app.command("sweep", no_args_is_help=True)(sweep_command)
    app.command("simulate", no_args_is_help=True)(simulate_command)


_register()


def run(argv: Sequence[str] | None = None) -> int:
    """Run the CLI on ``argv`` and return the exit code; never raises.

    The one place where outcomes and exceptions become exit codes.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name (default ``sys.argv[1:]``).

    Returns
    -------
    int
        An :class:`~ggstab.exitcodes.ExitStatus` value.
    """
    args = list(sys.argv[1:] if argv is None else argv)
    # Config validation must not depend on which third-party pydantic plugins happen
    # to be installed (and scanning every package's metadata for them costs ~25 ms).
    os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")
    # ggstab's linear algebra is many small problems (6x6 eigenproblems, least squares
    # over a few columns), where OpenBLAS threads only contend: on a loaded 2-core
    # machine they made a simulation 5x slower. Read when numpy first loads (here,
    # later than this line); a value the user set wins.
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    # --traceback is a global flag; accept it after the command too (before any "--").
    end = args.index("--") if "--" in args else len(args)
    show_traceback = "--traceback" in args[:end]
    args = [a for a in args[:end] if a != "--traceback"] + args[end:]
    try:
        result = app(args=args, prog_name="ggstab", standalone_mode=False)
    except typer.Abort:
        _error("interrupted")
        return ExitStatus.INTERRUPTED
    except GgstabError as exc:
        _error(f"error: {exc}")
        return ExitStatus.USAGE
    except typer.TyperException as exc:  # usage errors: bad options, missing arguments
        from typer import rich_utils

        rich_utils.rich_format_error(exc)  # type: ignore[arg-type]
        return ExitStatus.USAGE
    except KeyboardInterrupt:
        _error("interrupted")
        return ExitStatus.INTERRUPTED
    except MemoryError:  # the machine, not a bug: sizes are checked where they can be
        _error("error: not enough memory for this run (lower the sizes asked for)")
        return ExitStatus.USAGE
    except Exception as exc:
        if show_traceback:
            traceback.print_exc()
        _error(
            f"internal error: {type(exc).__name__}: {exc}\n"
            "This is a bug in ggstab: please report it with the output of "
            "the same command run with ggstab --traceback."
        )
        return ExitStatus.INTERNAL
    if isinstance(result, Outcome):
        return OUTCOME_STATUS[result]
    if isinstance(result, int):  # typer.Exit: --help, --version; 130 from Ctrl-C in Typer
        if result == ExitStatus.INTERRUPTED:
            _error("interrupted")
        return result
    return ExitStatus.OK


def _error(message: str) -> None:
    from rich.console import Console

    from ggstab.output.io.text import rich_text

    # A Text is printed literally (no markup, no :emoji:), controls escaped.
    Console(stderr=True, highlight=False).print(
        rich_text(message, "red", keep="\n"), soft_wrap=True
    )


def _terminate(signum: int, frame: object) -> None:
    # SIGTERM unwinds like Ctrl-C, so atomic writes remove their temporary files.
    raise KeyboardInterrupt


def main() -> None:
    """Console-script entry point."""
    signal.signal(signal.SIGTERM, _terminate)
    sys.exit(run())
