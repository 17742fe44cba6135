"""Typer's coercion of parameter values, skipped where a value is already what it asks for.

Typer (0.26 on) coerces every value but a flag's through a pydantic ``TypeAdapter``
that it builds for each parameter on first use, even for a value it passes unchanged
(a default we declared, ``None``, a file name, which is a ``str``): a one-file
``ggstab check`` paid ~20 ms for building a dozen adapters it had no use for, and
``ggstab map``, which needs no pydantic otherwise, ~150 ms more for importing it.

:class:`Command` (every command's Typer class) and :class:`Group` (the app's) give
each of their parameters a :class:`Coercion` that returns such a value itself, as
Typer's adapter would return it (``None`` as ``None``, or ``()`` for a parameter that
takes many values; a ``list`` of ``str`` for a ``list[str]``; a default of the
annotated type unchanged, if inside the parameter's ``min``/``max``), and hands every
other value (a number or a choice typed on the command line, a value out of range) to
Typer's own coercion, built when first needed: its parsing and its error messages are
Typer's.
``tests/cli/test_coercion.py`` holds the two to the same results.
"""

from __future__ import annotations

from enum import Enum
from typing import Any, get_args, get_origin

import typer.core

#: Typer's internals this relies on; absent (another Typer), Typer coerces everything.
_HOOKED = hasattr(typer.core, "_TyperParameter")


class _Unchanged:
    """The marker of a value that needs Typer's coercion."""


_TYPER = _Unchanged()


def _as_given(annotation: Any, value: Any, low: Any, high: Any) -> Any:
    """Return ``value`` as Typer would coerce it, or ``_TYPER`` if that takes Typer."""
    origin = get_origin(annotation)
    if origin is list:
        (item,) = get_args(annotation)
        if isinstance(value, list | tuple):
            items = [_as_given(item, v, low, high) for v in value]
            if not any(v is _TYPER for v in items):
                return items
        return _TYPER
    if origin is tuple:
        args = get_args(annotation)
        if isinstance(value, tuple) and Ellipsis not in args and len(value) == len(args):
            items = [_as_given(a, v, low, high) for a, v in zip(args, value, strict=True)]
            if not any(v is _TYPER for v in items):
                return tuple(items)
        return _TYPER
    if annotation is str:
        return value if type(value) is str else _TYPER
    if annotation is int or annotation is float:
        # Exactly the type (no bool for an int, no int for a float), inside the range.
        if type(value) is not annotation:
            return _TYPER
        inside = (low is None or value >= low) and (high is None or value <= high)
        return value if inside else _TYPER
    if isinstance(annotation, type) and issubclass(annotation, Enum):
        return value if isinstance(value, annotation) else _TYPER
    return _TYPER


class Coercion:
    """A parameter's coercion: the value itself where Typer's would return it unchanged.

    Parameters
    ----------
    param : typer.core._TyperParameter
        The parameter (its ``type_descriptor`` is Typer's reading of the annotation).
    """

    def __init__(self, param: Any) -> None:
        descriptor = param.type_descriptor
        info = descriptor.parameter_info
        plain = not (
            descriptor.is_file or descriptor.is_path or info.parser is not None or info.clamp
        )
        self._annotation = descriptor.annotation if plain else None
        self._range = (info.min, info.max)
        self._typer: Any = None

    def coerce(self, value: Any, param: Any, ctx: typer.Context) -> Any:
        """Return the coerced value (Typer's ``RuntimeParam.coerce``)."""
        if value is None:
            return () if param.multiple or param.nargs == -1 else None
        if self._annotation is not None:
            done = _as_given(self._annotation, value, *self._range)
            if done is not _TYPER:
                return done
        if self._typer is None:
            from typer._coercion import build_runtime_param

            self._typer = build_runtime_param(param.type_descriptor)
        return self._typer.coerce(value, param=param, ctx=ctx)


def _hook(params: list[Any]) -> None:
    if _HOOKED:
        for param in params:
            if (
                isinstance(param, typer.core._TyperParameter)
                and getattr(param, "_runtime_param", False) is None
            ):
                param._runtime_param = Coercion(param)  # type: ignore[assignment]


# The hook is where Click collects the parameters to parse: Typer adds the completion
# options, and Click the help option, after a command is made.


class Command(typer.core.TyperCommand):
    """A Typer command whose parameters coerce through :class:`Coercion`."""

    def get_params(self, ctx: Any) -> list[Any]:
        """Return the parameters (Click's), each with its :class:`Coercion`."""
        params = super().get_params(ctx)
        _hook(params)
        return params


class Group(typer.core.TyperGroup):
    """The Typer group (``ggstab`` and its global options) coercing like :class:`Command`."""

    def get_params(self, ctx: Any) -> list[Any]:
        """Return the parameters (Click's), each with its :class:`Coercion`."""
        params = super().get_params(ctx)
        _hook(params)
        return params
