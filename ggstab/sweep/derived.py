"""The numbers a case derives from its design variables (``[design]`` in the base).

A base config's ``[design.variables]`` names numbers of the design, and its
``[design.set]`` says how other numbers of the file follow them: each relation's
target is a sweep path (:mod:`ggstab.sweep.paths`), its expression
(:mod:`ggstab.numerics.expression`) gives the target's value in its key's unit. The
config as written is the design at its variables' values, so the loader
(:func:`derived_paths`) requires every target's number to equal its expression there
(relative :data:`CONSISTENCY_RTOL`) and never changes a number the user gave.

Every producer of a chunk's values (:func:`ggstab.sweep.sampling.case_values`, the
candidates of :mod:`ggstab.design`) passes them through :func:`with_derived` before
they are evaluated, so a relation is applied in one place: from each case's variable
values (``design.<name>`` when swept, else the base's), every target's values.
"""

from __future__ import annotations

import numpy as np

from ggstab.config.messages import number, quoted
from ggstab.domain import Case
from ggstab.errors import ConfigError, ConfigIssue
from ggstab.sweep.paths import NumericPath, resolve
from ggstab.sweep.spec import Derived, SweepSpec

#: How closely a target's number as written must equal its expression at the base's
#: variables (relative): a decimal written to ten significant figures passes.
CONSISTENCY_RTOL = 1e-9


def with_derived(spec: SweepSpec, values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Return a chunk's values with every number its design variables derive added.

    Parameters
    ----------
    spec : SweepSpec
    values : dict
        Path text -> values (the key's unit), all of one length.

    Returns
    -------
    dict
        ``values`` and, for each relation of the base's ``[design]``, its target path's
        values (computed again when ``values`` already holds them: a point between two
        cases has its own); the same mapping when the base derives nothing. Where an
        expression gives inf or NaN the value is NaN, and the case invalid
        (:func:`derived_valid`).
    """
    design = spec.base.design
    if not spec.derived or design is None:
        return values
    n = len(next(iter(values.values()))) if values else 1
    variables = {
        name: np.asarray(values.get(f"design.{name}", value), dtype=np.float64)
        for name, value in design.variables
    }
    out = dict(values)
    for d in spec.derived:
        column = np.array(np.broadcast_to(d.expression.evaluate(variables), (n,)), np.float64)
        # No number at all: NaN (an empty cell), never an infinity for the physics to
        # multiply by zero.
        column[~np.isfinite(column)] = np.nan
        out[d.path.text] = column
    return out


def derived_point(spec: SweepSpec, point: dict[str, float]) -> dict[str, float]:
    """Return one case's values (numbers) with its derived numbers computed again."""
    arrays = with_derived(spec, {k: np.array([v], dtype=np.float64) for k, v in point.items()})
    return {k: float(v[0]) for k, v in arrays.items()}


def derived_valid(path: NumericPath, column: np.ndarray) -> np.ndarray:
    """Return where a derived number is one its key accepts.

    Finite, and > 0 (``positive``), >= 0 (``nonnegative``) or whole (``integer``) where
    the path requires it; the bounds of a path are checked with every swept number's.
    """
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(column)
        if path.positive:
            ok &= column > 0.0
        if path.nonnegative:
            ok &= column >= 0.0
        if path.integer:
            ok &= np.floor(column) == column
    return np.asarray(ok, dtype=bool)


def derived_paths(base: Case, prefix: str = "") -> tuple[Derived, ...]:
    """Resolve a base's ``[design.set]`` and check its numbers as written against it.

    Parameters
    ----------
    base : Case
        A validated config, its ``design`` compiled (:mod:`ggstab.config.design`).
    prefix : str, optional
        Before every key: ``"base."`` for a base given inline in a spec.

    Returns
    -------
    tuple of Derived
        Empty without a ``[design]`` table.

    Raises
    ------
    ConfigError
        For the base's file (``base.source``), every problem at once: a target that
        is not a number a sweep may vary in this base, names a design variable, or
        names a number another relation sets; and a number as written that its
        expression does not give at the variables' values (with the value to write).
    """
    design = base.design
    if design is None:
        return ()
    # Imported here: the keys' spelling belongs to the config's [design] table.
    from ggstab.config.design import design_key

    values = design.values
    shown = ", ".join(f"{name} = {number(v)}" for name, v in design.variables) or "no variable"
    issues: list[ConfigIssue] = []
    out: list[Derived] = []
    seen: dict[str, str] = {}
    for relation in design.relations:
        key = prefix + design_key("set", relation.target)
        try:
            path = resolve(base, relation.target)
        except ValueError as exc:
            issues.append(ConfigIssue(key, f"{exc} ([design.set] sets numbers of this file)"))
            continue
        if path.target[0] == "design":
            issues.append(
                ConfigIssue(
                    key,
                    f"{path.text} is a design variable: [design.set] derives numbers of the "
                    "file from the variables, not variables from each other",
                )
            )
            continue
        if path.text in seen:
            issues.append(
                ConfigIssue(key, f"{path.text} is set already by {quoted(seen[path.text])}")
            )
            continue
        seen[path.text] = relation.target
        text = relation.expression.text
        value = float(relation.expression.evaluate(values))
        written = path.base_value
        if not np.isfinite(value):
            issues.append(
                ConfigIssue(key, f"{quoted(text)} is {number(value)} at {shown}: no number")
            )
            continue
        if abs(value - written) > CONSISTENCY_RTOL * max(abs(value), abs(written)):
            issues.append(
                ConfigIssue(
                    key,
                    f"{path.text} is {number(written)} as written, but {quoted(text)} gives "
                    f"{number(value)} at {shown}: write {number(value)} there (the file as "
                    "written is the design at its variables' values), or change the variables "
                    "or the expression",
                )
            )
            continue
        out.append(Derived(path, relation.expression))
    if issues:
        raise ConfigError(base.source, issues)
    return tuple(out)


def consistent(case: Case) -> Case:
    """Return a loaded config once its ``[design.set]`` holds for its numbers as written.

    ``check`` and ``simulate`` read a config's numbers as written; a relation that does
    not give them (or names no number a sweep could move) is refused there too, as the
    sweep and design loaders refuse it (:func:`derived_paths`), so no command reads a
    design its own ``[design]`` contradicts.

    Raises
    ------
    ConfigError
        For the config's file, every problem at once.
    """
    derived_paths(case)
    return case
