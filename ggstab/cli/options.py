"""Options that would do nothing are refused, not ignored: the commands' shared test."""

from __future__ import annotations

from typing import TYPE_CHECKING

import typer

from ggstab.errors import UsageError

if TYPE_CHECKING:
    from ggstab.domain import Case


def on_command_line(ctx: typer.Context) -> set[str]:
    """Return the parameters (Python names) given on the command line, defaults or not.

    An option typed at its default value (``--h-range -3 3``) is given as much as any
    other: whether it does anything must not depend on the value.
    """
    return {
        name
        for name in ctx.params
        if getattr(ctx.get_parameter_source(name), "name", None) in ("COMMANDLINE", "ENVIRONMENT")
    }


def refuse_unused(options: dict[str, bool], why: str) -> None:
    """Refuse the options that are given (True) but would do nothing, all named at once.

    Raises
    ------
    UsageError
        ``"--a, --b: do nothing here; <why>"``.
    """
    used = [option for option, given in options.items() if given]
    if used:
        verb = "does" if len(used) == 1 else "do"
        raise UsageError(f"{', '.join(used)}: {verb} nothing here; {why}")


def consistent(case: Case) -> Case:
    """Return a loaded config once its ``[design]`` holds as written (check, simulate).

    :func:`ggstab.sweep.derived.consistent`, imported only for a config with a
    ``[design]`` table (the sweep's paths resolve its targets).
    """
    if case.design is None:
        return case
    from ggstab.sweep.derived import consistent as checked

    return checked(case)
