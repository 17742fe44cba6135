"""Turn pydantic validation errors into messages: dotted key, value found, expectation."""

from __future__ import annotations

import datetime
import difflib
import json
import math
import typing
from collections.abc import Sequence
from typing import Any

from pydantic import BaseModel

from ggstab.config.schema import COMPONENT_MODELS, DAMPER_MODELS, ConfigModel
from ggstab.errors import ConfigIssue

#: The tagged tables: the tag's key and the table model of each tag, by the array's key.
TAGGED: dict[str, tuple[str, dict[str, Any]]] = {
    "components": ("shape", COMPONENT_MODELS),
    "damper": ("kind", DAMPER_MODELS),
}


def _tag_model(loc: Sequence[int | str], n: int) -> type[BaseModel] | None:
    """Return the model named by ``loc[n]`` when it is a tag after an array index, else None."""
    if n < 2 or not isinstance(loc[n - 1], int) or not isinstance(loc[n - 2], str):
        return None
    tagged = TAGGED.get(str(loc[n - 2]))
    if tagged is None:
        return None
    model = tagged[1].get(str(loc[n]))
    return model if isinstance(model, type) and issubclass(model, BaseModel) else None


def _strip_tags(loc: Sequence[int | str]) -> tuple[int | str, ...]:
    # pydantic puts a table's tag in the path: components[1].rod.size_m, damper[0].eddy.
    return tuple(p for n, p in enumerate(loc) if _tag_model(loc, n) is None)


def _dotted(loc: Sequence[int | str]) -> str:
    out = ""
    for part in _strip_tags(loc):
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _number_text(v: int | float) -> str:
    """Write a TOML number as TOML does: ``nan``, ``inf``, ``-inf``, or its repr."""
    if isinstance(v, float) and not math.isfinite(v):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
    return repr(v)


def _show(value: Any) -> str:
    """Render a value as the user wrote it in TOML, with its kind when that helps."""
    if isinstance(value, bool):
        return f"{str(value).lower()} (a boolean)"
    if isinstance(value, str):
        if len(value) <= MAX_SHOWN:
            return f"{quoted(value)} (a string)"
        return f"{quoted(value)} (a string of {len(value)} characters)"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        # A short array of numbers is shown, as written: "[nan, 0, 0]" says what is wrong
        # with an axis or a position where "an array of 3" does not.
        if 0 < len(value) <= 4 and all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in value
        ):
            return _clip("[" + ", ".join(_number_text(v) for v in value) + "]")
        return f"an array of {len(value)}"
    # TOML's four date and time kinds, in the ISO form TOML itself uses.
    if isinstance(value, datetime.datetime):
        kind = "a local date-time" if value.tzinfo is None else "a date-time"
        return f"{value.isoformat()} ({kind})"
    if isinstance(value, datetime.date):
        return f"{value.isoformat()} (a date)"
    if isinstance(value, datetime.time):
        return f"{value.isoformat()} (a time)"
    if isinstance(value, int) and abs(value) >= 10**40:
        digits = len(str(abs(value)))
        return f"{str(value)[:12]}... (an integer of {digits} digits)"
    return _clip(repr(value))


#: Longest text of a value quoted in a message (a message must stay readable).
MAX_SHOWN = 80


def quoted(text: str, limit: int | None = MAX_SHOWN) -> str:
    r"""Return user text for a message: JSON-quoted (controls escaped), cut after ``limit``.

    Examples
    --------
    >>> quoted("Sat\x1b"), quoted("abcdef", 3)
    ('"Sat\\u001b"', '"abc..."')
    """
    if limit is None or len(text) <= limit:
        return json.dumps(text, ensure_ascii=False)
    return json.dumps(text[:limit], ensure_ascii=False)[:-1] + '..."'


def _clip(text: str) -> str:
    if len(text) <= MAX_SHOWN:
        return text
    return f"{text[:MAX_SHOWN]}... ({len(text)} characters)"


def number(x: float) -> str:
    """Write a number for a message exactly: the shortest text that reads back as it.

    A refused value must show why it is refused: ``0.9900001`` against a limit of
    0.99 printed as ``%g`` was "got 0.99". Whole numbers lose their ``.0`` and
    exponents their ``+`` and leading zeros.

    Examples
    --------
    >>> number(0.9900001), number(1e30), number(-1e-7), number(2.0), number(0.1 + 0.2)
    ('0.9900001', '1e30', '-1e-7', '2', '0.30000000000000004')
    """
    x = float(x)
    if x.is_integer() and abs(x) < 1e16:
        return str(int(x))
    mantissa, _, exponent = repr(x).partition("e")  # repr: the shortest exact text
    return f"{mantissa}e{int(exponent)}" if exponent else mantissa


def significant(x: float, digits: int = 4) -> str:
    """Write a number for people: rounded to ``digits`` significant figures, then :func:`number`.

    One rule for the numbers people read: the same text as :func:`number` (no ``+``
    or leading zeros in an exponent, no ``.0``), of the value rounded, so
    ``1.2e6`` is ``1200000``, never ``1.2e+06``, and a computed ``0.08666666666666667``
    is ``0.08667``. Machine outputs (JSON, CSV) keep the full value.

    Examples
    --------
    >>> significant(1.2e6), significant(0.08666666666666667), significant(8.7)
    ('1200000', '0.08667', '8.7')
    >>> significant(1.23456e-7), significant(2e30), significant(-0.0), significant(123456.7)
    ('1.235e-7', '2e30', '0', '123500')
    """
    x = float(x) + 0.0  # no -0
    return number(float(f"{x:.{digits}g}")) if x == x and abs(x) != float("inf") else str(x)


def _bound(x: float) -> str:
    """Write a bound as one would type it: 1e30, 1e-30, 0, 1."""
    return number(x)


def _model_at(loc: Sequence[int | str], root: type[BaseModel]) -> type[BaseModel] | None:
    model: type[BaseModel] | None = root
    for n, part in enumerate(loc):
        if isinstance(part, int):
            continue
        tagged = _tag_model(loc, n)
        if tagged is not None:
            model = tagged
            continue
        if model is None or part not in model.model_fields:
            return None
        model = _find_model(model.model_fields[part].annotation)
    return model


def _find_model(annotation: Any) -> type[BaseModel] | None:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = _find_model(arg)
        if found is not None:
            return found
    return None


def issues_from_pydantic(
    errors: Sequence[Any], root: type[BaseModel] = ConfigModel
) -> list[ConfigIssue]:
    """Turn pydantic's errors into messages; the keys allowed in a table are listed once.

    Parameters
    ----------
    errors : sequence of dict
        ``ValidationError.errors()``.
    root : type of BaseModel, optional
        The model that was validated (for the keys allowed at a location).

    Returns
    -------
    list of ConfigIssue
        In pydantic's order; only the first unknown key of each table carries the
        "allowed here" list (a file of thousands of typos would repeat it thousands
        of times).
    """
    listed: set[tuple[int | str, ...]] = set()
    issues = []
    for err in errors:
        parent = tuple(err["loc"])[:-1]
        issues.append(
            issue_from_pydantic(
                err, root, list_allowed=err["type"] != "extra_forbidden" or parent not in listed
            )
        )
        if err["type"] == "extra_forbidden":
            listed.add(parent)
    return issues


def issue_from_pydantic(
    err: Any, root: type[BaseModel] = ConfigModel, list_allowed: bool = True
) -> ConfigIssue:
    """Turn one pydantic error into a message naming key, value and expectation.

    ``root`` is the model that was validated (for the keys allowed at a location);
    ``list_allowed`` adds those keys to an unknown key's message.
    """
    loc = tuple(err["loc"])
    key = _dotted(loc)
    kind = err["type"]
    value = err.get("input")
    ctx = err.get("ctx", {})
    unit = _unit_of(loc)
    if kind == "extra_forbidden":
        parent = _model_at(loc[:-1], root)
        allowed = list(parent.model_fields) if parent else []
        # Case-insensitive: [Spacecraft] is [spacecraft] typed with a capital.
        folded = {name.casefold(): name for name in allowed}
        near = difflib.get_close_matches(str(loc[-1]).casefold(), list(folded), n=1, cutoff=0.6)
        hint = [folded[near[0]]] if near else []
        msg = "unknown key"
        instead = getattr(parent, "INSTEAD", {}).get(str(loc[-1]))
        if instead:  # a key of the other shapes: say what this one takes
            msg = instead
        elif hint:
            # A table for a table is named as it is written: [spacecraft].
            field = parent.model_fields[hint[0]] if parent else None
            table = isinstance(value, dict) and field and _find_model(field.annotation)
            where = ".".join(str(p) for p in _strip_tags(loc[:-1]) if isinstance(p, str))
            name = f"{where}.{hint[0]}" if where else hint[0]
            msg += f"; did you mean [{name}]?" if table else f"; did you mean '{hint[0]}'?"
        if allowed and list_allowed:
            msg += f" (allowed here: {', '.join(allowed)})"
        return ConfigIssue(key, msg)
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        array = next((str(p) for p in reversed(loc) if isinstance(p, str)), "")
        tag_key, models = TAGGED.get(array, TAGGED["components"])
        shapes = ", ".join(models)
        if kind == "union_tag_not_found":
            return ConfigIssue(
                f"{key}.{tag_key}", f"required key is missing; expected one of {shapes}"
            )
        tag = str(ctx.get("tag", ""))
        hint = difflib.get_close_matches(tag, list(models), n=1, cutoff=0.5)
        return ConfigIssue(
            f"{key}.{tag_key}",
            f"expected one of {shapes}, got {quoted(tag)}"
            + (f" (did you mean '{hint[0]}'?)" if hint else ""),
        )
    if kind in ("rod_axis", "boom_direction"):
        return ConfigIssue(key, f"{err['msg']}, got {_show(value)}")
    if kind == "missing":
        parent = _model_at(loc[:-1], root)
        field = parent.model_fields.get(str(loc[-1])) if parent else None
        is_table = field is not None and _find_model(field.annotation) is not None
        return ConfigIssue(key, f"required {'table' if is_table else 'key'} is missing")
    if kind in ("int_type", "int_from_float", "int_parsing"):
        return ConfigIssue(key, f"expected a whole number, got {_show(value)}")
    if kind in ("float_type", "float_parsing"):
        if isinstance(value, int) and not isinstance(value, bool):  # too large for a float
            return ConfigIssue(key, f"expected a number <= 1e30{unit}, got {_show(value)}")
        return ConfigIssue(key, f"expected a number{unit}, got {_show(value)}")
    if kind == "finite_number":
        return ConfigIssue(key, f"expected a finite number{unit}, got {value!r}")
    if kind in ("less_than_equal", "greater_than_equal"):
        bound = ctx.get("le", ctx.get("ge"))
        sign = "<=" if kind == "less_than_equal" else ">="
        return ConfigIssue(
            key, f"expected a number {sign} {_bound(bound)}{unit}, got {_show(value)}"
        )
    if kind == "positive_range":
        return ConfigIssue(
            key,
            f"expected a number from {_bound(ctx['low'])} to {_bound(ctx['high'])}{unit}, "
            f"got {_show(value)}",
        )
    if kind == "tiny_number":
        return ConfigIssue(
            key,
            f"expected 0 or a number of magnitude at least {_bound(ctx['low'])}{unit}, "
            f"got {_show(value)} (too small to keep its precision)",
        )
    if kind == "schema_version":
        return ConfigIssue(key, f"expected the integer 1, got {_show(value)}")
    if kind == "string_too_short":
        return ConfigIssue(key, "expected a non-empty string")
    if kind == "greater_than":
        return ConfigIssue(
            key, f"expected a number > {_bound(ctx.get('gt', 0))}{unit}, got {_show(value)}"
        )
    if kind == "less_than":
        return ConfigIssue(
            key, f"expected a number < {_bound(ctx.get('lt', 0))}{unit}, got {_show(value)}"
        )
    if kind == "too_long" and loc == ("damper",):
        return ConfigIssue(
            key,
            f"expected at most {ctx.get('max_length')} [[damper]] tables (ggstab's limit; "
            f"a spacecraft flies a few), got {ctx.get('actual_length', '?')}",
        )
    if kind == "too_long" and loc == ("surface",):
        return ConfigIssue(
            key,
            f"expected at most {ctx.get('max_length')} [[surface]] tables (ggstab's limit), "
            f"got {ctx.get('actual_length', '?')}",
        )
    if kind in ("too_short", "too_long"):
        want = ctx.get("min_length") if kind == "too_short" else ctx.get("max_length")
        got = ctx.get("actual_length", "?")
        if kind == "too_short" and want == 1:
            return ConfigIssue(key, f"expected at least 1 entry, got {got}")
        return ConfigIssue(
            key,
            f"expected an array of {want} values, got {got}",
        )
    if kind == "list_type":
        return ConfigIssue(key, f"expected an array{unit}, got {_show(value)}")
    if kind in ("bool_type", "bool_parsing"):
        return ConfigIssue(key, f"expected true or false, got {_show(value)}")
    if kind == "string_type":
        return ConfigIssue(key, f"expected a string, got {_show(value)}")
    if kind in ("model_type", "dict_type", "model_attributes_type"):
        return ConfigIssue(key, f"expected a table, got {_show(value)}")
    if kind == "literal_error":
        return ConfigIssue(key, f"expected one of {ctx.get('expected', '?')}, got {_show(value)}")
    return ConfigIssue(key, f"{err['msg']}, got {_show(value)}")


def _unit_of(loc: Sequence[int | str]) -> str:
    for part in reversed(loc):
        if isinstance(part, str):
            for suffix, unit in (
                ("_N_m_s", "N m s"),
                ("_A_m", "A/m"),
                ("_m3", "m^3"),
                ("_T", "T"),
                ("_deg_s", "deg/s"),
                ("_kg_m2", "kg m^2"),
                ("_kg_m", "kg/m"),
                ("_kg", "kg"),
                ("_deg", "deg"),
                ("_km3_s2", "km^3/s^2"),
                ("_km", "km"),
                ("_m", "m"),
                ("_min", "min"),
                ("_rev_per_day", "rev/day"),
                ("_s", "s"),
            ):
                if part.endswith(suffix):
                    return f" ({unit})"
            return ""
    return ""
