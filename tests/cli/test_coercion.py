"""ggstab.cli.coercion against Typer's own coercion: the same value or the same error.

The shortcut returns a value itself only where Typer's pydantic coercion would return
it unchanged; for every parameter of every command, and for the values a command line
or a default can bring, both give the same (type included), or both refuse it alike.
"""

from __future__ import annotations

import enum
from typing import Any

import pytest
import typer
import typer.core
from typer._coercion import build_runtime_param

from ggstab.cli import make_app
from ggstab.cli.coercion import Coercion

GROUP = typer.main.get_command(make_app())
assert isinstance(GROUP, typer.core.TyperGroup)
PARAMS = [
    (name, param)
    for name, command in [("ggstab", GROUP), *GROUP.commands.items()]
    for param in command.get_params(typer.Context(command))
    if isinstance(param, typer.core._TyperParameter)
]


def candidates(param: Any) -> list[Any]:
    """Values a parameter's coercion may see: None, its default, typed text, near misses."""
    annotation = param.type_descriptor.annotation
    info = param.type_descriptor.parameter_info
    values: list[Any] = [None, param.default, "", "x", "1", "0.5", "-3", True, 1, 1.0, 0, -1.5]
    values += [("1", "2"), (1.0, 2.0), (1, 2.0), (1.0, 2.0, 3.0), (), ["a"], ("a", "b")]
    values += [(0.0, 0.0, 0.0), ("a", 1)]
    for bound in (info.min, info.max):
        if bound is not None:
            values += [bound, bound - 1, bound + 1, float(bound), float(bound) - 0.5]
    if isinstance(annotation, type) and issubclass(annotation, enum.Enum):
        values += [*annotation, *(m.value for m in annotation), "NOPE"]
    return values


def outcome(coercion: Any, param: Any, value: Any) -> tuple[str, Any]:
    ctx = typer.Context(typer.core.TyperCommand("t"))
    try:
        done = coercion.coerce(value, param=param, ctx=ctx)
    except typer.BadParameter as exc:
        return ("refused", exc.format_message())
    return ("value", (type(done), done))


@pytest.mark.parametrize(("command", "param"), PARAMS, ids=[f"{c}-{p.name}" for c, p in PARAMS])
def test_against_typers_coercion(command: str, param: Any) -> None:
    ours, theirs = Coercion(param), build_runtime_param(param.type_descriptor)
    for value in candidates(param):
        assert outcome(ours, param, value) == outcome(theirs, param, value), (command, value)


def test_every_command_is_covered() -> None:
    assert {c for c, _ in PARAMS} == {"ggstab", "check", "map", "sweep", "simulate", "design"}
    # The shortcut's cases all occur: str, list[str], int, float, tuples and choices.
    kinds = {repr(p.type_descriptor.annotation) for _, p in PARAMS}
    assert {"<class 'str'>", "list[str]", "<class 'int'>", "<class 'float'>"} <= kinds
    assert "tuple[float, float]" in kinds


def test_the_commands_parameters_use_it() -> None:
    """Every parameter Click parses (the help option too) coerces through the shortcut."""
    for command in [GROUP, *GROUP.commands.values()]:
        for param in command.get_params(typer.Context(command)):
            assert isinstance(param._runtime_param, Coercion), (command.name, param.name)
