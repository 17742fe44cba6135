"""Read a baseline: an earlier ``--format json`` output of the same command, validated.

The comparison with the current results is :mod:`ggstab.output.ci.compare`; what it
does:

``check``: bodies are matched by source path, then (for those left) by spacecraft
name; each current record gains a ``baseline`` entry (verdict, margin and mode
frequencies before and after), and bodies of the baseline that are gone are listed
as vanished. ``sweep``: the stable fraction, the lower end of its 95 % interval, the
worst-case margin and the boundary crossings before and after.

With a largest allowed margin drop, a drop of more than it, a verdict that got
worse (or, for a sweep, a stable fraction or interval end that fell by more than
it, or a crossing that appeared) is a failure, listed in ``failures`` with the body,
the old and new values and the change.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ggstab.config.messages import number, quoted
from ggstab.config.read import DuplicateJSONKey, parse_json, read_bounded
from ggstab.errors import ConfigError, ConfigIssue

#: Schema of ``check --format json`` (written by :mod:`ggstab.output.check.records`);
#: bump on breaking changes.
CHECK_SCHEMA = "ggstab.check/1"
#: Schema of ``sweep --format json`` (written by :mod:`ggstab.output.sweep.sweep_json`);
#: bump on breaking changes. 2: the simulated motion is classified (librating,
#: yaw-free, flipped, tumbling), and the 2×-envelope ``bounded_*`` keys are gone.
SWEEP_SCHEMA = "ggstab.sweep/2"
#: Earlier schemas a baseline may still be in: what a comparison reads of them (the
#: linear counts, fraction, crossings and margins) did not change.
COMPARABLE = {SWEEP_SCHEMA: ("ggstab.sweep/1",)}
#: A JSON object of a ggstab document.
Record = dict[str, Any]

#: Largest baseline file read (a check of thousands of files is a few MB).
MAX_BASELINE_BYTES = 64 << 20


def _commands() -> dict[str, str]:
    """Return the command whose JSON output each schema is."""
    commands = {CHECK_SCHEMA: "check", SWEEP_SCHEMA: "sweep"}
    for schema, earlier in COMPARABLE.items():
        commands.update(dict.fromkeys(earlier, commands[schema]))
    return commands


@dataclass(frozen=True)
class Baseline:
    """A baseline document, validated: its path and its records (one for a sweep)."""

    path: str
    schema: str
    records: list[Record]


def _issue(path: str, key: str, message: str) -> ConfigError:
    return ConfigError(path, [ConfigIssue(key, message)])


def _kind(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int | float):
        return "a number" if _finite(value) else "a number beyond the range of a float"
    if isinstance(value, str):
        return "a string"
    return "an array" if isinstance(value, list) else "an object"


def _finite(value: Any) -> bool:
    """Whether a JSON value is a number a float holds: not 1e999, not a 400-digit integer."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:
        return False


# What each checked key of a record must be: a predicate and its description.
_NUMBER = (lambda v: v is None or _finite(v), "a number or null")
_TEXT = (lambda v: v is None or isinstance(v, str), "a string or null")
_FLAG = (lambda v: v is None or isinstance(v, bool), "true, false or null")
_LIST = (lambda v: v is None or isinstance(v, list), "an array or null")
_OBJECT = (lambda v: v is None or isinstance(v, dict), "an object or null")
_CHECK_KEYS = {
    "name": _TEXT,
    "error": _TEXT,
    "stable": _FLAG,
    "region": _TEXT,
    "region_detail": _TEXT,
    "stability": _TEXT,
    "margin": _NUMBER,
    "modes": _LIST,
}
_SWEEP_KEYS = {
    "name": _TEXT,
    "cases": _NUMBER,
    "stable_fraction": _NUMBER,
    "stable_fraction_ci95": _LIST,
    "worst_case": _OBJECT,
    "crossings": _LIST,
    "requirement": _OBJECT,
}


def _check_keys(path: str, where: str, record: dict[str, Any], keys: dict[str, Any]) -> None:
    for key, (ok, expected) in keys.items():
        value = record.get(key)
        if not ok(value):
            at = f"{where}.{key}" if where else key
            raise _issue(path, at, f"expected {expected}, got {_kind(value)}")


def _check_modes(path: str, where: str, modes: list[Any]) -> None:
    for n, mode in enumerate(modes):
        if not isinstance(mode, dict) or not isinstance(mode.get("name"), str):
            raise _issue(path, f"{where}.modes[{n}]", "expected an object with a string name")
        if not _NUMBER[0](mode.get("frequency_over_omega")):
            raise _issue(
                path, f"{where}.modes[{n}].frequency_over_omega", f"expected {_NUMBER[1]}"
            )


def _fraction(path: str, key: str, value: Any) -> None:
    """Refuse a fraction outside [0, 1] (a number already: checked by type first)."""
    if value is not None and not 0.0 <= float(value) <= 1.0:
        raise _issue(path, key, f"expected a fraction from 0 to 1, got {number(float(value))}")


def _check_sweep(path: str, record: dict[str, Any]) -> None:
    cases = record.get("cases")
    if cases is not None and not (float(cases).is_integer() and cases >= 0):
        raise _issue(path, "cases", f"expected a whole number >= 0, got {number(float(cases))}")
    _fraction(path, "stable_fraction", record.get("stable_fraction"))
    ci = record.get("stable_fraction_ci95")
    if ci is not None and (len(ci) != 2 or not all(_NUMBER[0](v) for v in ci)):
        raise _issue(path, "stable_fraction_ci95", "expected null or two numbers")
    if ci is not None:
        for n, end in enumerate(ci):
            _fraction(path, f"stable_fraction_ci95[{n}]", end)
        if None not in ci and not ci[0] <= ci[1]:
            raise _issue(
                path,
                "stable_fraction_ci95",
                f"expected LOW <= HIGH, got {number(float(ci[0]))}, {number(float(ci[1]))}",
            )
    worst = record.get("worst_case")
    if worst is not None and not _NUMBER[0](worst.get("margin")):
        got = _kind(worst.get("margin"))
        raise _issue(path, "worst_case.margin", f"expected {_NUMBER[1]}, got {got}")
    for n, c in enumerate(record.get("crossings") or []):
        if not (
            isinstance(c, dict)
            and isinstance(c.get("from"), str)
            and isinstance(c.get("to"), str)
            and isinstance(c.get("at"), dict)
        ):
            raise _issue(path, f"crossings[{n}]", "expected an object with from, to and at")
        for key, value in c["at"].items():
            if not _NUMBER[0](value):
                raise _issue(
                    path,
                    f"crossings[{n}].at.{key}",
                    f"expected {_NUMBER[1]}, got {_kind(value)}",
                )


def read_baseline(path: str, schema: str) -> Baseline:
    """Read and validate a baseline file: a JSON document of schema ``schema``.

    Parameters
    ----------
    path : str
        The file, as given (read with the bounds of every input: a FIFO without a
        writer or a file over :data:`MAX_BASELINE_BYTES` is refused).
    schema : str
        The schema the current run writes (``ggstab.check/1``, ``ggstab.sweep/2``); a
        document in one of its :data:`COMPARABLE` earlier schemas is read too.

    Returns
    -------
    Baseline

    Raises
    ------
    ConfigError
        For an unreadable or oversized file, text that is not JSON, a document of
        another schema (another command, or another ggstab schema version) or
        records whose keys have the wrong types.
    """
    raw = read_bounded(path, MAX_BASELINE_BYTES, kind="baseline files", expected="a JSON file")
    try:
        document = parse_json(raw.decode("utf-8-sig"))
    except DuplicateJSONKey as exc:
        raise _issue(
            path,
            exc.key,
            "the key appears twice in one JSON object; expected each once (which value "
            "was meant?)",
        ) from None
    except UnicodeDecodeError as exc:
        raise _issue(
            path, "", f"not UTF-8 text (byte {exc.start}); expected a JSON file"
        ) from None
    except ValueError as exc:  # json.JSONDecodeError, a NaN, a number too long
        raise _issue(path, "", f"not a JSON document: {exc}") from None
    except RecursionError:
        raise _issue(path, "", "not a JSON document: nested too deep") from None
    commands = _commands()
    command = commands[schema]
    if not isinstance(document, dict) or not isinstance(document.get("schema"), str):
        raise _issue(
            path,
            "",
            f"not a ggstab document (no schema key); expected the --format json output "
            f"of ggstab {command} ({schema})",
        )
    found = document["schema"]
    if found != schema and found not in COMPARABLE.get(schema, ()):
        other = commands.get(found)
        expected = (
            f"this ggstab compares with {schema}, the --format json output of ggstab {command}"
        )
        if other is not None:
            message = f"{quoted(found)} is the output of ggstab {other}; {expected}"
        elif found.split("/")[0] == schema.split("/")[0]:
            message = (
                f"{quoted(found)} is another ggstab schema version; {expected}: write the "
                "baseline again with this version"
            )
        else:
            message = f"{quoted(found)} is not a ggstab schema; {expected}"
        raise _issue(path, "schema", message)
    if command == "sweep":
        _check_keys(path, "", document, _SWEEP_KEYS)
        if document.get("stable_fraction") is None:
            raise _issue(path, "stable_fraction", "expected a number, got null")
        _check_sweep(path, document)
        return Baseline(path, schema, [document])
    results = document.get("results")
    if not isinstance(results, list):
        raise _issue(path, "results", f"expected an array, got {_kind(results)}")
    for n, record in enumerate(results):
        where = f"results[{n}]"
        if not isinstance(record, dict) or not isinstance(record.get("source"), str):
            raise _issue(path, where, "expected an object with a string source")
        _check_keys(path, where, record, _CHECK_KEYS)
        if record.get("error") is None and not isinstance(record.get("stable"), bool):
            raise _issue(
                path, f"{where}.stable", "expected true or false in a result without an error"
            )
        _check_modes(path, where, record.get("modes") or [])
    return Baseline(path, schema, results)
