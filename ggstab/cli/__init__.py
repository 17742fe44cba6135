"""The ``ggstab`` command line: parse, call, format. No physics here.

:func:`run` is the one place where outcomes and exceptions become exit codes
(:class:`~ggstab.exitcodes.ExitStatus`).
"""

from __future__ import annotations

import signal
import sys
import traceback
from collections.abc import Sequence
from typing import Annotated

import typer

from ggstab.errors import GgstabError
from ggstab.exitcodes import ExitStatus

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
    """Gravity-gradient attitude stability of rigid spacecraft in circular orbits.

    Exit codes: 0 all stable (or output written), 1 unstable or critical found,
    2 usage, config or I/O error, 70 internal error.
    """


def _register() -> None:
    from ggstab.cli.check import check
    from ggstab.cli.map import map_command
    from ggstab.cli.sweep import sweep_command

    app.command("check", no_args_is_help=True)(check)
    app.command("map", no_args_is_help=True)(map_command)
    app.command("sweep", no_args_is_help=True)(sweep_command)


_register()


def run(argv: Sequence[str] | None = None) -> int:
    """Run the CLI on ``argv`` and return the exit code; never raises.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name (default ``sys.argv[1:]``).

    Returns
    -------
    int
        An :class:`~ggstab.exitcodes.ExitStatus` value (or Typer's usage code 2).
    """
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        app(args=args, prog_name="ggstab")
    except SystemExit as exc:  # typer.Exit and usage errors end here in standalone mode
        code = exc.code
        return code if isinstance(code, int) else (0 if code is None else ExitStatus.USAGE)
    except GgstabError as exc:
        _error(f"error: {exc}")
        return ExitStatus.USAGE
    except KeyboardInterrupt:
        _error("interrupted")
        return 130
    except Exception as exc:
        if "--traceback" in args:
            traceback.print_exc()
        _error(
            f"internal error: {type(exc).__name__}: {exc}\n"
            "This is a bug in ggstab: please report it with the output of "
            "the same command run with --traceback."
        )
        return ExitStatus.INTERNAL
    return ExitStatus.OK


def _error(message: str) -> None:
    from rich.console import Console

    Console(stderr=True, highlight=False).print(message, style="red", markup=False, soft_wrap=True)


def _terminate(signum: int, frame: object) -> None:
    # SIGTERM unwinds like Ctrl-C, so atomic writes remove their temporary files.
    raise KeyboardInterrupt


def main() -> None:
    """Console-script entry point."""
    signal.signal(signal.SIGTERM, _terminate)
    sys.exit(run())
