"""A config's ``[design]`` table: its variables, and the relations that derive numbers.

::

    [design.variables]
    shortfall = 0.0                       # a name and its value in this design

    [design.set]
    "spacecraft.components.tip.position_m[2]" = "0.05 + 1.0 * (1 + shortfall)"

Names are identifiers (ASCII letters, digits and ``_``, not starting with a digit),
neither a function nor constant of the expression language nor a Python keyword.
Each relation's expression (:mod:`ggstab.numerics.expression`) reads the variables
only. Whether a target is a number of the file, and whether the number as written
equals its expression at the variables' values, is checked where the paths are known
(:mod:`ggstab.sweep.derived`): ``check`` and ``simulate`` read the numbers as written.
Imported only for a config that has a ``[design]`` table.
"""

from __future__ import annotations

import difflib
import keyword
import re
from typing import Any

from ggstab.config.messages import quoted
from ggstab.config.schema import MAX_DESIGN_RELATIONS, MAX_DESIGN_VARIABLES, DesignModel
from ggstab.domain import DesignVariables, Relation
from ggstab.errors import ConfigIssue
from ggstab.numerics.expression import RESERVED, ExpressionError, parse

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")


def design_key(table: str, name: str) -> str:
    """Return the dotted key of ``[design.<table>]``'s entry, quoted as TOML needs it.

    >>> design_key("set", "spacecraft.components.tip.mass_kg")
    'design.set."spacecraft.components.tip.mass_kg"'
    """
    return f"design.{table}." + (name if _BARE_KEY.fullmatch(name) else quoted(name, None))


def build_design(model: DesignModel) -> tuple[DesignVariables, list[ConfigIssue]]:
    """Return a ``[design]`` table's domain object and every problem in it.

    Parameters
    ----------
    model : DesignModel

    Returns
    -------
    (DesignVariables, list of ConfigIssue)
        The object is meaningful only when there is no issue.
    """
    relations, issues = _checked(list(model.variables), model.set)
    variables = tuple((name, float(value)) for name, value in model.variables.items())
    return DesignVariables(variables, relations), issues


def partial_issues(table: object) -> list[ConfigIssue]:
    """Check the names and expressions of a ``[design]`` that did not validate as a whole.

    The schema's errors (a value of the wrong type, too many entries) are pydantic's;
    the rest of the table is still checked here, so every problem is reported at once.
    """
    if not isinstance(table, dict):
        return []
    variables, relations = table.get("variables"), table.get("set")
    names = list(variables)[:MAX_DESIGN_VARIABLES] if isinstance(variables, dict) else []
    texts = {}
    if isinstance(relations, dict):
        texts = {k: v for k, v in list(relations.items())[:MAX_DESIGN_RELATIONS] if type(v) is str}
    return _checked(names, texts)[1]


def quoted_keys(errors: list[Any]) -> list[Any]:
    """Return pydantic's errors with ``[design]`` entries' names quoted as TOML keys.

    A relation's name is a dotted path: ``design.set."spacecraft.components.tip.mass_kg"``
    names one key, where the unquoted text would name a table of tables.
    """
    out = []
    for err in errors:
        loc = tuple(err["loc"])
        if len(loc) > 2 and loc[0] == "design" and loc[1] in ("variables", "set"):
            name = str(loc[2])
            part = name if _BARE_KEY.fullmatch(name) else quoted(name, None)
            err = {**err, "loc": (*loc[:2], part, *loc[3:])}
        out.append(err)
    return out


def _checked(
    names: list[str], texts: dict[str, str]
) -> tuple[tuple[Relation, ...], list[ConfigIssue]]:
    """Return the relations compiled, and the problems of the names and the relations."""
    issues: list[ConfigIssue] = []
    for name in names:
        why = _name_problem(name)
        if why:
            issues.append(ConfigIssue(design_key("variables", name), why))
    relations = []
    for target, text in texts.items():
        key = design_key("set", target)
        if not target.strip():
            issues.append(ConfigIssue(key, "empty path: give the number's sweep path"))
            continue
        try:
            expression = parse(text)
        except ExpressionError as exc:
            issues.append(ConfigIssue(key, f"{quoted(text)}: {exc}"))
            continue
        for unknown in sorted(expression.names - set(names)):
            issues.append(ConfigIssue(key, _unknown(unknown, names)))
        relations.append(Relation(target, expression))
    return tuple(relations), issues


def _name_problem(name: str) -> str:
    if not _IDENTIFIER.fullmatch(name):
        return (
            f"{quoted(name)} is not a name: use ASCII letters, digits and _, not starting "
            "with a digit (e.g. shortfall, tip_mass)"
        )
    if name in RESERVED:
        what = "constant" if name == "pi" else "function"
        return f"{name} is a {what} of the expression language; choose another name"
    if keyword.iskeyword(name):
        return f"{name} is a Python keyword, which an expression cannot name; choose another name"
    return ""


def _unknown(name: str, names: list[str]) -> str:
    hint = difflib.get_close_matches(name, names, n=1, cutoff=0.6)
    did = f"; did you mean {hint[0]}?" if hint else ""
    listed = ", ".join(names) if names else "none: add them to [design.variables]"
    return f"unknown variable {name}{did} (the variables: {listed})"
