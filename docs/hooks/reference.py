"""The config and sweep spec references, generated from the pydantic schema.

Every key of every table is a row: its type, unit (from the key's suffix, the project's
convention), the constraints the schema checks, its default and its description (the
``Field(description=...)`` beside the validation). Rules that span several keys (exactly
one orbit size, the triangle inequality, a distribution's parameters) are checked in
:mod:`ggstab.config.spacecraft`, :mod:`ggstab.config.orbit` and :mod:`ggstab.sweep.load`,
and said in the descriptions and the pages' prose.

Used by the mkdocs hook (``docs/hooks/ggstab_docs.py``) and by the test that every field
is documented (``tests/docs/test_reference.py``); it imports no mkdocs.
"""

from __future__ import annotations

import datetime
import types
import typing
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import annotated_types as at
from pydantic import BaseModel
from pydantic.fields import FieldInfo
from pydantic.functional_validators import AfterValidator, BeforeValidator

from ggstab.config import schema as config_schema
from ggstab.sweep import schema as spec_schema

#: Units by key suffix, longest first (``rates_deg_s`` is deg/s, not s).
UNITS = (
    ("_kg_m2", "kg m²"),
    ("_kg_m", "kg/m"),
    ("_km3_s2", "km³/s²"),
    ("_rev_per_day", "rev/day"),
    ("_N_m_s", "N m s"),
    ("_A_m", "A/m"),
    ("_m3", "m³"),
    ("_T", "T"),
    ("_deg_s", "deg/s"),
    ("_deg", "deg"),
    ("_min", "min"),
    ("_kg", "kg"),
    ("_km", "km"),
    ("_m", "m"),
    ("_s", "s"),
)


def _num(x: float) -> str:
    return f"{x:g}".replace("e+", "e")


def _range(low: float, high: float) -> str:
    return f"from {_num(low)} to {_num(high)}"


#: What each custom validator of the schema checks, in words. A validator missing here
#: stops the build: a new rule must be documented.
VALIDATORS: dict[Callable[..., Any], str] = {
    config_schema._positive_range: _range(*config_schema.POSITIVE_RANGE),
    config_schema._not_tiny: f"0 or of magnitude at least {_num(config_schema.SIGNED_MIN)}",
    config_schema._integer_one: "the integer 1",
    config_schema._epoch: "an offset date-time, e.g. `2026-06-21T12:00:00Z`",
    config_schema._rod_axis: "a body axis (`b1` to `-b3`) or 3 finite numbers, not all 0",
    config_schema._boom_direction: "a body axis (`b1`, `+b1` to `-b3`) or 3 finite numbers, "
    "not all 0",
    spec_schema._rtol_range: _range(*spec_schema.RTOL_RANGE),
}


#: The heading of a file's top-level keys in :func:`sections`.
TOP = "Top level"


@dataclass(frozen=True)
class Row:
    """One key of a table."""

    key: str
    type: str
    unit: str
    allowed: str
    default: str
    description: str


@dataclass(frozen=True)
class Section:
    """One table of the file: its heading, a sentence, and its keys."""

    heading: str
    intro: str
    rows: tuple[Row, ...]


def _strip_none(annotation: Any) -> Any:
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        if len(args) == 1:
            return args[0]
    return annotation


def _split(annotation: Any) -> tuple[Any, list[Any]]:
    """Return the bare type and the constraints of one level of an annotation."""
    meta: list[Any] = []
    annotation = _strip_none(annotation)
    while typing.get_origin(annotation) is typing.Annotated:
        annotation, *extra = typing.get_args(annotation)
        for item in extra:
            meta.extend(item.metadata if isinstance(item, FieldInfo) else [item])
        annotation = _strip_none(annotation)
    return annotation, meta


def _constraints(meta: list[Any]) -> list[str]:
    out = []
    bounds = {type(m): m for m in meta}
    ge, le = bounds.get(at.Ge), bounds.get(at.Le)
    positive_range = any(
        isinstance(m, AfterValidator) and m.func is config_schema._positive_range for m in meta
    )
    for m in meta:
        if isinstance(m, at.Gt) and not positive_range:  # the range says it
            out.append(f"> {_num(m.gt)}")
        elif isinstance(m, at.Lt):
            out.append(f"< {_num(m.lt)}")
        elif isinstance(m, (AfterValidator, BeforeValidator)):
            if m.func not in VALIDATORS:
                raise ValueError(f"validator {m.func.__qualname__} is not described in VALIDATORS")
            out.append(VALIDATORS[m.func])
        elif isinstance(m, at.MinLen) and m.min_length == 1 and not isinstance(m, at.MaxLen):
            out.append("not empty")
    if ge is not None and le is not None:
        if ge.ge == -le.le:
            out.insert(0, f"magnitude at most {_num(le.le)}")
        else:
            out.insert(0, f"from {_num(ge.ge)} to {_num(le.le)}")
    elif ge is not None:
        out.insert(0, f">= {_num(ge.ge)}")
    elif le is not None:
        out.insert(0, f"<= {_num(le.le)}")
    return out


def _lengths(meta: list[Any]) -> tuple[int | None, int | None]:
    low = next((m.min_length for m in meta if isinstance(m, at.MinLen)), None)
    high = next((m.max_length for m in meta if isinstance(m, at.MaxLen)), None)
    return low, high


_SCALARS = {
    float: "number",
    int: "integer",
    str: "string",
    bool: "boolean",
    datetime.datetime: "date-time (UTC offset)",
}


def _models(annotation: Any) -> list[type[BaseModel]]:
    """Return the models an annotation holds (a table, an array of tables, a union)."""
    bare, _ = _split(annotation)
    if typing.get_origin(bare) is list:
        return _models(typing.get_args(bare)[0])
    if typing.get_origin(bare) in (typing.Union, types.UnionType):
        return [m for a in typing.get_args(bare) for m in _models(a)]
    if isinstance(bare, type) and issubclass(bare, BaseModel):
        return [bare]
    return []


def _describe(annotation: Any) -> tuple[str, list[str]]:
    """Return an annotation's type in words and the constraints on its values."""
    bare, meta = _split(annotation)
    origin = typing.get_origin(bare)
    if origin is typing.Literal:
        values = typing.get_args(bare)
        kind = _SCALARS[type(values[0])]
        if len(values) == 1:
            return kind, [*_constraints(meta)] or [f"`{values[0]!r}`".replace("'", '"')]
        listed = ", ".join(f'`"{v}"`' for v in values)
        return kind, [f"one of {listed}", *_constraints(meta)]
    if origin is list:
        low, high = _lengths(meta)
        inner, allowed = _describe(typing.get_args(bare)[0])
        fixed = low is not None and low == high
        if inner in _SCALARS.values():
            kind = f"{low} {inner}s" if fixed else f"array of {inner}s"
        else:  # rows of a matrix
            kind = f"{low} × {inner}" if fixed else f"array of ({inner})"
        length = []
        if low is not None and low != high and low > 1:
            length.append(f"at least {low}")
        if high is not None and low != high:
            length.append(f"at most {high}")
        if low == 1 and high is None:
            length.append("not empty")
        return kind, [*length, *(a if a.startswith("each ") else f"each {a}" for a in allowed)]
    if origin in (typing.Union, types.UnionType):
        members = typing.get_args(bare)
        if not any(_models(m) for m in members):  # a value of one of several types
            kinds = [_describe(m)[0] for m in members]
            return " or ".join(kinds), _constraints(meta)
        return "table", _constraints(meta)
    if origin is dict:
        return "table", _constraints(meta)
    if isinstance(bare, type) and issubclass(bare, BaseModel):
        return "table", _constraints(meta)
    if bare in _SCALARS:
        constraints = _constraints(meta)
        return _SCALARS[bare], constraints
    raise ValueError(f"no words for the type {bare!r}")


def _unit(key: str) -> str:
    return next((unit for suffix, unit in UNITS if key.endswith(suffix)), "")


def _default(field: FieldInfo) -> str:
    if field.is_required():
        return "required"
    value = field.get_default(call_default_factory=True)
    if value is None:
        return ""
    if isinstance(value, BaseModel):
        return "its defaults"
    if isinstance(value, str):
        return f'`"{value}"`'
    if isinstance(value, float):
        return f"`{value:g}`"
    if isinstance(value, list):
        return "`[" + ", ".join(f"{v:g}" for v in value) + "]`"
    return f"`{value!r}`"


def _row(model: type[BaseModel], key: str, field: FieldInfo) -> Row:
    if not field.description:
        raise ValueError(f"{model.__name__}.{key} has no Field(description=...)")
    annotation = (
        field.annotation
        if not field.metadata
        else typing.Annotated[field.annotation, *field.metadata]
    )
    kind, allowed = _describe(annotation)
    if _models(field.annotation):
        kind = "array of tables" if kind.startswith("array") else "table"
    return Row(key, kind, _unit(key), "; ".join(allowed), _default(field), field.description)


def _first_line(model: type[BaseModel]) -> str:
    doc = (model.__doc__ or "").strip().split("\n\n")[0]
    return " ".join(doc.split()).replace("``", "`")


def sections(root: type[BaseModel]) -> list[Section]:
    """Return the tables of a file whose top level is ``root``, in reading order."""
    out: list[Section] = []

    def walk(model: type[BaseModel], heading: str, keys: list[str] | None = None) -> None:
        fields = model.model_fields
        names = list(fields) if keys is None else keys
        out.append(
            Section(
                heading,
                _first_line(model) if keys is None else "",
                tuple(_row(model, k, fields[k]) for k in names),
            )
        )
        for name in names:
            field = fields[name]
            members = _models(field.annotation)
            if not members:
                continue
            bare, _ = _split(field.annotation)
            many = typing.get_origin(bare) is list
            path = name if heading == TOP else f"{heading.strip('`[]')}.{name}"
            table = f"`[[{path}]]`" if many else f"`[{path}]`"
            if len(members) == 1:
                walk(members[0], table)
                continue
            discriminator = _discriminator(field.annotation)
            # The kinds built on the first one's base share its keys (a component's
            # mass, position, orientation); a kind apart (a boom) lists all its own.
            alike = [m for m in members if issubclass(m, members[0].__mro__[1])]
            common = [
                k
                for k in members[0].model_fields
                if k != discriminator and all(k in m.model_fields for m in alike)
            ]
            apart = [_tag(m, discriminator) for m in members if m not in alike]
            walk_common(members[0], table, common, discriminator, apart)
            for m in members:
                own = [k for k in m.model_fields if k not in common or m not in alike]
                walk(m, f'{table} with {discriminator} = "{_tag(m, discriminator)}"', own)
                out[-1] = Section(out[-1].heading, _first_line(m), out[-1].rows)

    def walk_common(
        model: type[BaseModel],
        table: str,
        common: list[str],
        discriminator: str,
        apart: list[str],
    ) -> None:
        walk(model, table, common)
        but = "".join(f' but {discriminator} = "{a}"' for a in apart)
        own = " (whose section lists all its keys)" if apart else ""
        out[-1] = Section(
            table,
            f"Keys of every kind of table here{but}{own}; `{discriminator}` says which, and "
            "the sections below give each kind's own keys.",
            out[-1].rows,
        )

    walk(root, TOP)
    return out


def _tag(model: type[BaseModel], discriminator: str) -> str:
    """Return the value of a tagged table's ``discriminator`` (``box``, ``ring``)."""
    return str(typing.get_args(model.model_fields[discriminator].annotation)[0])


def _discriminator(annotation: Any) -> str:
    bare, _ = _split(annotation)
    if typing.get_origin(bare) is list:
        bare = typing.get_args(bare)[0]
    for item in typing.get_args(bare)[1:] if typing.get_origin(bare) is typing.Annotated else []:
        if isinstance(item, FieldInfo) and isinstance(item.discriminator, str):
            return item.discriminator
    raise ValueError(f"a union of tables without a discriminator: {annotation!r}")


def _cell(text: str) -> str:
    return text.replace("|", "\\|") or "—"


def markdown(root: type[BaseModel], top: str, level: int = 3) -> str:
    """Return the reference of a file's tables as Markdown, a heading per table.

    ``top`` is the heading of the file's top-level keys.
    """
    lines: list[str] = []
    for section in sections(root):
        heading = top if section.heading == TOP else section.heading
        lines += [f"{'#' * level} {heading}", ""]
        if section.intro:
            lines += [section.intro, ""]
        lines += [
            "| Key | Type | Unit | Allowed | Default | Description |",
            "|---|---|---|---|---|---|",
        ]
        lines += [
            "| "
            + " | ".join(
                [f"`{r.key}`", *map(_cell, (r.type, r.unit, r.allowed, r.default, r.description))]
            )
            + " |"
            for r in section.rows
        ]
        lines.append("")
    return "\n".join(lines)


def config_reference() -> str:
    """Return the spacecraft config file's reference."""
    return markdown(config_schema.ConfigModel, "Top level of a config")


def spec_reference() -> str:
    """Return the sweep spec file's reference."""
    return markdown(spec_schema.SpecModel, "Top level of a sweep spec")


def schema_models() -> Iterator[type[BaseModel]]:
    """Yield every model with keys defined in the two schema modules (for the tests)."""
    seen: set[type[BaseModel]] = set()
    for module in (config_schema, spec_schema):
        for value in vars(module).values():
            if (
                isinstance(value, type)
                and issubclass(value, BaseModel)
                and value.__module__ == module.__name__
                and value.model_fields
                and value not in seen
            ):
                seen.add(value)
                yield value


if __name__ == "__main__":
    print(config_reference())
    print(spec_reference())
