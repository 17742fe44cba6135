"""The ``ggstab`` command line: parse, call, format. No physics here.

Commands return an :class:`~ggstab.exitcodes.Outcome`; :func:`run` is the one place
where outcomes and exceptions become exit codes.
"""

from __future__ import annotations

import functools
import importlib
import os
import signal
import sys
import traceback
import warnings
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ggstab.errors import ConfigWarning, GgstabError
from ggstab.exitcodes import OUTCOME_STATUS, ExitStatus, Outcome

if TYPE_CHECKING:
    app: typer.Typer


def _version(value: bool) -> None:
    if value:
        from ggstab import __version__

        typer.echo(f"ggstab {__version__}")
        raise typer.Exit()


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


#: The commands, in the order --help lists them: name -> (module, function).
COMMANDS = {
    "check": ("ggstab.cli.check", "check"),
    "map": ("ggstab.cli.map", "map_command"),
    "sweep": ("ggstab.cli.sweep", "sweep_command"),
    "simulate": ("ggstab.cli.simulate", "simulate_command"),
    "design": ("ggstab.cli.design_command", "design_command"),
}


def make_app(commands: Sequence[str] = tuple(COMMANDS)) -> typer.Typer:
    """Return the ``ggstab`` Typer app with ``commands`` (default: all of them).

    :func:`run` builds the app with the one command the arguments name, so a
    ``check`` neither imports the other commands nor has Typer read their parameters
    (``--help`` and an unknown command get them all).
    """
    from ggstab.cli.coercion import Command, Group

    app = typer.Typer(
        name="ggstab",
        cls=Group,
        no_args_is_help=True,
        pretty_exceptions_enable=False,
        rich_markup_mode="rich",
        context_settings={"help_option_names": ["-h", "--help"]},
    )
    app.callback()(_main)
    for name in commands:
        module, function = COMMANDS[name]
        command = getattr(importlib.import_module(module), function)
        app.command(name, no_args_is_help=True, cls=Command)(command)
    return app


def _command_named(args: Sequence[str]) -> list[str]:
    """Return the command ``args`` start with, or all of them.

    All after a global option (``--help`` lists every command), none after
    ``--version``, which prints and exits before a command is looked up.
    """
    if not args or args[0] == "--version":
        return [] if args else list(COMMANDS)
    return [args[0]] if args[0] in COMMANDS else list(COMMANDS)


def __getattr__(name: str) -> Any:
    # ``app``: every command, built on first use (PEP 562), for Typer's tools and tests.
    if name == "app":
        value = globals()["app"] = make_app()
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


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
        app = make_app(_command_named(args))
        with warnings.catch_warnings():
            # A config used as given but doubtful is said once per file, as "warning:".
            warnings.simplefilter("always", ConfigWarning)
            shown = warnings.showwarning
            warnings.showwarning = functools.partial(_show_warning, shown)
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


def _show_warning(
    fallback: Callable[..., None],
    message: Warning | str,
    category: type[Warning],
    *args: Any,
    **kwargs: Any,
) -> None:
    if not issubclass(category, ConfigWarning):
        fallback(message, category, *args, **kwargs)
        return
    from rich.console import Console

    from ggstab.output.io.text import rich_text

    Console(stderr=True, highlight=False).print(
        rich_text(f"warning: {message}", "yellow"), soft_wrap=True
    )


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
