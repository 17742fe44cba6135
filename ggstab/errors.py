"""Errors reported to the user (exit code 2), never as a traceback."""

from __future__ import annotations

from dataclasses import dataclass


class GgstabError(Exception):
    """Base of errors caused by input or environment, not by a bug."""


@dataclass(frozen=True)
class ConfigIssue:
    """One problem in a config file.

    Attributes
    ----------
    key : str
        Dotted path of the key (``spacecraft.inertia_kg_m2[2]``), or ``""`` for the
        whole file.
    message : str
        What was expected and what was found, e.g.
        ``expected a number > 0 (kg m^2), got -20.0``.
    """

    key: str
    message: str

    def __str__(self) -> str:
        return f"{self.key}: {self.message}" if self.key else self.message


class ConfigError(GgstabError):
    """A config file that cannot be used; carries every issue found in it.

    Parameters
    ----------
    source : str
        The file path as the user gave it.
    issues : list of ConfigIssue
        All problems found (reported together).
    """

    def __init__(self, source: str, issues: list[ConfigIssue]) -> None:
        self.source = source
        self.issues = issues
        super().__init__(str(self))

    def __str__(self) -> str:
        if len(self.issues) == 1:
            return f"{self.source}: {self.issues[0]}"
        lines = [f"{self.source}: {len(self.issues)} problems"]
        lines += [f"  {issue}" for issue in self.issues]
        return "\n".join(lines)


class OutputError(GgstabError):
    """An output file or stream that could not be written."""


class UsageError(GgstabError):
    """Command-line arguments that are individually valid but do not fit together."""
