"""The optimum's config file: the base as the user wrote it, with the optimum's values.

``ggstab design --write-config FILE`` writes the base config's TOML data again with
each design variable's value at its key, so ``check`` and ``simulate`` read the
optimum: a component's number by the component's name (its place in
``[[spacecraft.components]]``), a damper's by its name (or ``damper-N``, its place in
``[[damper]]``), an off-diagonal product of inertia at both of its symmetric entries,
``design.<name>`` in ``[design.variables]``, and every ``[design.set]`` target the
variables derive recomputed from its expression, so the file stays consistent (its
numbers equal their relations at its variables' values). Everything else is the
user's, key for key; a header comment says where the file came from. TOML is written
by tomli_w, whose strings escape what a name holds.

A variable whose number the base does not write at its key (an orbit's size given as
``period_min`` sized as ``orbit.altitude_km``, an axis written as ``"b1"``, a rod's
volume derived from its length and diameter) cannot be written there without changing
what the user wrote: :func:`unwritable` names each, so the command refuses
``--write-config`` before the search runs.
"""

from __future__ import annotations

import copy
import math
import os
import re
from collections.abc import Callable, Iterator
from typing import Any

from ggstab.config.read import read_toml
from ggstab.config.spacecraft import component_name, damper_name
from ggstab.design.problem import DesignProblem
from ggstab.errors import UsageError
from ggstab.numerics.expression import Expression
from ggstab.output.io.text import visible
from ggstab.sweep.paths import resolve

#: A key, or an index in brackets, of a path's remainder after a named table.
_TOKEN = re.compile(r"\.?([A-Za-z_][A-Za-z0-9_-]*)|\[(\d+)\]")

#: Where a number lives in the TOML data: the container and its key or index.
Slot = tuple[Any, str | int]


class Unwritable(UsageError):
    """A path whose number the base does not write where the path names it."""


def base_document(problem: DesignProblem) -> dict[str, Any]:
    """Return the base config's TOML data as the user wrote it.

    The base's file, or the spec's inline ``[base]`` table (the base's source is then
    the spec itself).

    Raises
    ------
    ConfigError
        When the file cannot be read (it was read a moment ago to load the problem).
    """
    data = read_toml(problem.spec.base.source)
    if "spacecraft" not in data and isinstance(data.get("base"), dict):
        return data["base"]  # type: ignore[no-any-return]
    return data


def _tokens(text: str) -> list[str | int]:
    out: list[str | int] = []
    pos = 0
    for m in _TOKEN.finditer(text):
        if m.start() != pos:
            raise Unwritable(f"{text!r} is not a key path")
        out.append(m.group(1) if m.group(1) is not None else int(m.group(2)))
        pos = m.end()
    if pos != len(text):
        raise Unwritable(f"{text!r} is not a key path")
    return out


def _named(
    items: Any, text: str, prefix: str, default: Callable[[int, str | None], str], what: str
) -> tuple[dict[str, Any], str]:
    """Return the table of ``items`` whose name ``text`` names after ``prefix``, and the rest."""
    if not isinstance(items, list):
        raise Unwritable(f"the base has no {what} list")
    best: tuple[int, dict[str, Any], str] | None = None
    for i, item in enumerate(items):
        if not isinstance(item, dict):
            continue
        name = default(i, item.get("name") if isinstance(item.get("name"), str) else None)
        head = prefix + name
        follows = text.startswith(head) and text[len(head) : len(head) + 1] in (".", "[")
        if follows and (best is None or len(name) > best[0]):  # "boom", "boom tip": longer
            best = (len(name), item, text[len(head) :])
    if best is None:
        raise Unwritable(f"the base has no {what} this path names")
    return best[1], best[2]


def _container(data: dict[str, Any], text: str) -> tuple[Any, list[str | int], str]:
    """Return where a path's keys start (the document or a named table) and the keys."""
    if text.startswith("spacecraft.components."):
        spacecraft = data.get("spacecraft", {})
        table, rest = _named(
            spacecraft.get("components") if isinstance(spacecraft, dict) else None,
            text,
            "spacecraft.components.",
            component_name,
            "component in [[spacecraft.components]]",
        )
        return table, _tokens(rest), "[[spacecraft.components]] " + repr(table.get("name"))
    if text.startswith("damper."):
        table, rest = _named(data.get("damper"), text, "damper.", damper_name, "[[damper]]")
        return table, _tokens(rest), "[[damper]] " + repr(table.get("name"))
    return data, _tokens(text), "the base"


def _is_number(x: Any) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool)


def _walk(start: Any, keys: list[str | int], where: str, text: str) -> Slot:
    node = start
    for n, key in enumerate(keys):
        last = n == len(keys) - 1
        if isinstance(key, int):
            if not isinstance(node, list) or key >= len(node):
                raise Unwritable(f"{where} writes no entry [{key}] here")
            if last:
                if not _is_number(node[key]):
                    raise Unwritable(f"{where} writes {node[key]!r} there, not a number")
                return node, key
            node = node[key]
            continue
        if not isinstance(node, dict) or key not in node:
            given = [k for k in node if _is_number(node[k])] if isinstance(node, dict) else []
            also = f" (it gives {', '.join(given)})" if given else ""
            raise Unwritable(f"{where} writes no key {key}{also}")
        if last:
            if not _is_number(node[key]):
                raise Unwritable(
                    f"{where} writes {key} as {node[key]!r}, not a number (write it as "
                    "the number or vector the path sizes)"
                )
            return node, key
        if isinstance(keys[n + 1], int) and not isinstance(node[key], list):
            raise Unwritable(
                f"{where} writes {key} as {node[key]!r}, not a list of numbers (write it "
                "as the vector the path sizes)"
            )
        node = node[key]
    raise Unwritable(f"{text!r} names a table, not a number")


def slots(data: dict[str, Any], text: str) -> list[Slot]:
    """Return where a path's number is written in the base's TOML data.

    Parameters
    ----------
    data : dict
        The base's TOML data.
    text : str
        A path's canonical text (:attr:`~ggstab.sweep.paths.NumericPath.text`).

    Returns
    -------
    list of (container, key or index)
        One slot, or two for an off-diagonal product of inertia (both symmetric
        entries). A pitch wheel's momentum in a base without ``[wheel]`` adds the table
        to ``data`` (at 0, the base's momentum).

    Raises
    ------
    Unwritable
        Saying what the base writes instead.
    """
    if text.startswith("simulation."):
        raise Unwritable(
            "the start of the simulation is the design spec's [simulation], not the config's"
        )
    if text.startswith("design."):
        name = text.removeprefix("design.")
        variables = data.get("design", {}).get("variables", {})
        if not isinstance(variables, dict) or name not in variables:
            raise Unwritable(f"the base's [design.variables] has no {name}")
        return [(variables, name)]
    if text == "wheel.momentum_N_m_s" and "wheel" not in data:
        # A base without a wheel flies none (momentum 0): the optimum's is a [wheel] table.
        data["wheel"] = {"momentum_N_m_s": 0.0}
    start, keys, where = _container(data, text)
    found = [_walk(start, keys, where, text)]
    m = re.fullmatch(r"spacecraft\.inertia_tensor_kg_m2\[(\d)\]\[(\d)\]", text)
    if m and m.group(1) != m.group(2):
        found.append(_walk(start, [*keys[:2], int(m.group(2)), int(m.group(1))], where, text))
    return found


def _relations(problem: DesignProblem) -> Iterator[tuple[str, Expression]]:
    """Yield the base's ``[design.set]`` relations: canonical target text and expression."""
    base = problem.spec.base
    if base.design is None:
        return
    for relation in base.design.relations:
        try:  # the target as the user wrote it, components by index or by name
            target = resolve(base, relation.target).text
        except ValueError:  # the loaders resolved it already; keep its text for the message
            target = relation.target
        yield target, relation.expression


def unwritable(problem: DesignProblem, data: dict[str, Any]) -> list[str]:
    """Return why each design variable (or derived target) cannot be written, if any.

    Returns
    -------
    list of str
        ``"<path>: <why>"``, one per path; empty when the optimum can be written.
    """
    problems = []
    data = copy.deepcopy(data)  # slots() may add a [wheel] table
    texts = [v.path.text for v in problem.variables]
    texts += [target for target, _ in _relations(problem) if target not in texts]
    for text in texts:
        try:
            slots(data, text)
        except Unwritable as exc:
            problems.append(f"{text}: {exc}")
    return problems


def _value(x: float, integer: bool) -> float | int:
    return round(x) if integer else float(x)


def optimum_document(
    problem: DesignProblem, data: dict[str, Any], values: dict[str, float]
) -> dict[str, Any]:
    """Return a copy of the base's TOML data with ``values`` at their keys.

    Parameters
    ----------
    problem : DesignProblem
    data : dict
        The base's TOML data (not changed).
    values : dict of str to float
        Each design variable's value by path text, in the key's unit.

    Returns
    -------
    dict
        The data with each variable written (whole numbers as integers) and every
        ``[design.set]`` target recomputed from the document's design variables.

    Raises
    ------
    Unwritable
        For a path :func:`unwritable` would have named.
    """
    out = copy.deepcopy(data)
    integer = {v.path.text: v.path.integer for v in problem.variables}
    for text, value in values.items():
        for container, key in slots(out, text):
            container[key] = _value(value, integer.get(text, False))
    relations = list(_relations(problem))
    if relations:
        variables = out.get("design", {}).get("variables", {})
        scope = {name: float(v) for name, v in variables.items()}
        for target, expression in relations:
            derived = float(expression.evaluate(scope))
            if not math.isfinite(derived):
                raise Unwritable(f"{target}: its relation gives {derived} at the optimum")
            for container, key in slots(out, target):
                container[key] = derived
    return out


#: A multi-line array of numbers as tomli_w writes it (one item a line, a trailing
#: comma). Its strings never span lines (no multi-line strings are written), so a line
#: break here is the document's own.
_NUMBER_ARRAY = re.compile(r"\[\n((?:[ ]+[-+0-9.eE_infa]+,\n)+)[ ]*\]")


def _inline_arrays(text: str) -> str:
    """Return tomli_w's text with each array of numbers on one line, as a user writes it."""

    def join(m: re.Match[str]) -> str:
        items = [line.strip().rstrip(",") for line in m.group(1).splitlines()]
        return "[" + ", ".join(items) + "]"

    return _NUMBER_ARRAY.sub(join, text)


def _where(problem: DesignProblem, base: str) -> str:
    """Return where the base is: its file, or the spec's inline ``[base]``."""
    if os.path.normpath(base) == os.path.normpath(problem.source):
        return "table [base] of the spec"
    return visible(os.path.normpath(base))


def header(problem: DesignProblem, values: dict[str, float]) -> str:
    """Return the comment lines that open the optimum's config (user text made visible)."""
    base = problem.spec.base.source
    lines = [
        f'# The optimum of the design "{visible(problem.name)}" ({visible(problem.source)}),',
        f"# written by ggstab design from its base {_where(problem, base)}:",
        "# the design variables' values below, every other number as the base wrote it",
        "# (its comments are not carried over).",
    ]
    lines += [f"#   {visible(text)} = {value:.10g}" for text, value in values.items()]
    return "\n".join(lines) + "\n\n"


def optimum_config_text(
    problem: DesignProblem, data: dict[str, Any], values: dict[str, float]
) -> str:
    """Return the optimum's config as TOML text: the header, then the document.

    Parameters
    ----------
    problem : DesignProblem
    data : dict
        The base's TOML data (:func:`base_document`).
    values : dict of str to float
        The optimum's variables (:attr:`~ggstab.design.result.Design.variables`).

    Returns
    -------
    str
    """
    import tomli_w

    document = tomli_w.dumps(optimum_document(problem, data, values))
    return header(problem, values) + _inline_arrays(document)
