"""Process exit codes: an interface that CI pipelines gate on."""

from enum import IntEnum


class ExitStatus(IntEnum):
    """Exit codes of every ggstab command.

    Mapped from outcomes and exceptions in one place, :func:`ggstab.cli.run`.
    """

    #: Everything checked is stable, or the requested output was written.
    OK = 0
    #: Ran, and at least one configuration is unstable or critical (or a
    #: requirement was not met).
    UNSTABLE = 1
    #: Usage, config or I/O error (Typer's usage errors are 2 too).
    USAGE = 2
    #: Unexpected internal error (``EX_SOFTWARE``): a bug in ggstab.
    INTERNAL = 70
