"""Read a sweep's rows (CSV or Parquet) for ``map --overlay``, refusing malformed files.

Every malformed row is reported (file, line or row, column, value found, what was
expected), up to :data:`~ggstab.errors.MAX_KEPT_ISSUES`; reading is bounded in
bytes, line length and rows, whatever the file reports its size to be.
"""

from __future__ import annotations

import csv
import json
import math
import os
import re
import stat
from array import array
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

import numpy as np

from ggstab.config.messages import quoted
from ggstab.config.read import (
    DuplicateJSONKey,
    open_input,
    parse_json,
    read_bounded,
    require_pyarrow,
    row_format,
)
from ggstab.core.gyrostat.verdict import Stability
from ggstab.core.rigid.regions import REGIONS
from ggstab.errors import MAX_KEPT_ISSUES, ConfigError, ConfigIssue, UsageError

#: Most rows (cases) an overlay may have: a million dots is already a solid cloud.
MAX_OVERLAY_ROWS = 1_000_000
#: Largest rows file read, in bytes (a million rows of a wide sweep fit easily).
MAX_OVERLAY_BYTES = 1 << 30
#: Longest line of a rows CSV, in bytes (a header of hundreds of parameter paths fits).
MAX_LINE_BYTES = 1 << 20
#: Largest JSON sidecar read (``PATH.json``); a larger one is refused.
MAX_SIDECAR_BYTES = 1 << 20
#: Crossings a sidecar may list (a sweep locates at most one per pair of cases).
MAX_SIDECAR_CROSSINGS = 10_000
#: The columns an overlay needs.
NEEDED = ("k_Y", "k_R", "stable")
_EXPECTED = "expected rows written by ggstab sweep --out"
_NOT_UTF8 = re.compile("[\udc80-\udcff]")  # bytes that were not UTF-8 (surrogateescape)


@dataclass(frozen=True)
class SweepCrossing:
    """A change of stability the sweep located between cases ``case`` and ``case + 1``.

    Attributes
    ----------
    case : int
        The lower of the two bracketing cases (sidecar ``between_cases[0]``).
    value : float or None
        The swept (first) parameter's value at the crossing, found by bisection, if
        the sidecar's ``at`` names it.
    to_stable : bool
        Whether the later case is the stable one.
    k_y, k_r : float or None
        The crossing's point, if the sidecar gives it (else interpolated when drawn).
    """

    case: int
    value: float | None
    to_stable: bool
    k_y: float | None = None
    k_r: float | None = None


@dataclass(frozen=True)
class _Meta:
    """What the sidecar says about the sweep."""

    name: str
    one_dimensional: bool = False
    parameter: str | None = None
    crossings: tuple[SweepCrossing, ...] = ()


@dataclass(frozen=True)
class Overlay:
    """A sweep's rows as ``map --overlay`` draws them.

    ``case`` and ``values`` (the swept parameter's value, NaN where the rows lack its
    column) are per drawn case; ``parameter`` is the swept (first) parameter's path
    and ``crossings`` the stability crossings, both from the sidecar.
    """

    k_y: np.ndarray
    k_r: np.ndarray
    stable: np.ndarray
    name: str
    one_dimensional: bool
    cases: int
    stable_cases: int
    case: np.ndarray | None = None
    values: np.ndarray | None = None
    parameter: str | None = None
    crossings: tuple[SweepCrossing, ...] = ()


def read_overlay(path: str) -> Overlay:
    """Read a sweep's rows for ``ggstab map --overlay``.

    Parameters
    ----------
    path : str
        A rows file written by ``ggstab sweep --out`` (CSV or Parquet), with its
        JSON sidecar (``PATH.json``) if present. At most :data:`MAX_OVERLAY_ROWS`
        rows and :data:`MAX_OVERLAY_BYTES` bytes.

    Returns
    -------
    Overlay
        Valid cases in case order; ``one_dimensional`` (draw a curve) for a zip sweep
        or a grid of one parameter, the swept parameter and the stability crossings,
        from the sidecar; counts over all cases.

    Raises
    ------
    ConfigError
        If the file cannot be read, lacks the k_Y, k_R and stable columns, has any
        malformed row (every one is reported) or no valid case; or if its sidecar
        exists but is not a sweep summary (too large, not strict JSON, a duplicate key,
        a value of the wrong type: every problem is reported, naming the sidecar).
    UsageError
        If the extension is neither .csv nor .parquet, or Parquet needs pyarrow.
    """
    if path == "":
        raise _refuse('""', "empty path, expected a rows file")
    meta = _sidecar(path)
    rows = _Rows(path, meta.parameter)
    try:
        kind = row_format(path)
    except UsageError:
        raise _refuse(
            path, "expected a .csv or .parquet rows file written by ggstab sweep --out"
        ) from None
    if kind == "parquet":
        _read_parquet(path, rows)
    else:
        _read_csv(path, rows)
    if rows.issues or rows.omitted:
        raise ConfigError(path, rows.issues, rows.omitted)
    if not rows.k_y:
        raise _refuse(path, "no valid cases to draw")
    return Overlay(
        np.array(rows.k_y, dtype=float),
        np.array(rows.k_r, dtype=float),
        np.array(rows.stable, dtype=bool),
        meta.name,
        meta.one_dimensional,
        rows.cases,
        rows.stable_cases,
        case=np.array(rows.case_no, dtype=np.int64),
        values=np.array(rows.values, dtype=float),
        parameter=meta.parameter,
        crossings=meta.crossings,
    )


def _refuse(path: str, message: str) -> ConfigError:
    return ConfigError(path, [ConfigIssue("", message)])


def _sidecar(path: str) -> _Meta:
    """Return what the sweep's ``PATH.json`` summary says; defaults if there is none.

    The sidecar is input like the rows: bounded in size, strict JSON (no NaN, no
    duplicate key), each key of the expected type, or every problem is reported.
    """
    side = f"{path}.json"
    try:
        os.stat(side)
    except FileNotFoundError:
        return _Meta(Path(path).stem)  # rows alone are still drawn
    except OSError:
        pass  # read_bounded names the problem
    data = read_bounded(side, MAX_SIDECAR_BYTES, "sidecars", "a sweep summary (JSON)")
    try:
        meta = parse_json(data.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise _refuse(side, f"byte {exc.start}: not UTF-8 text; {_SUMMARY}") from None
    except DuplicateJSONKey as exc:
        raise _refuse(side, f"key {quoted(exc.key, 60)} appears twice; {_SUMMARY}") from None
    except ValueError as exc:
        raise _refuse(side, f"not valid JSON ({exc}); {_SUMMARY}") from None
    except RecursionError:
        raise _refuse(side, f"nested too deeply; {_SUMMARY}") from None
    return _Summary(side, meta).read(Path(path).stem)


_SUMMARY = "expected the JSON summary written by ggstab sweep --out"


def _shown(value: Any) -> str:
    # A string as quoted text, anything else as its JSON, cut short.
    if isinstance(value, str):
        return quoted(value, 40)
    text = json.dumps(value, ensure_ascii=False)
    return text if len(text) <= 40 else text[:40] + " …"


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


class _Summary:
    """Checks of a parsed sidecar, collecting every problem."""

    def __init__(self, side: str, meta: Any) -> None:
        self.side = side
        self.meta = meta
        self.issues: list[ConfigIssue] = []

    def bad(self, key: str, expected: str, value: Any) -> None:
        if len(self.issues) < MAX_KEPT_ISSUES:
            self.issues.append(ConfigIssue(key, f"expected {expected}, got {_shown(value)}"))

    def text(self, key: str, default: str | None = None) -> str | None:
        value = self.meta.get(key, default)
        if value is not None and not isinstance(value, str):
            self.bad(key, "a string", value)
            return default
        return value

    def read(self, stem: str) -> _Meta:
        meta = self.meta
        if not isinstance(meta, dict):
            raise _refuse(self.side, f"expected a JSON object; {_SUMMARY}")
        name = self.text("name", stem) or stem
        mode = self.text("mode")
        parameters = meta.get("parameters", [])
        paths: list[str] = []
        if not isinstance(parameters, list):
            self.bad("parameters", "a list of parameters", parameters)
        else:
            for i, p in enumerate(parameters[:MAX_SIDECAR_CROSSINGS]):
                path = p.get("path") if isinstance(p, dict) else None
                if not isinstance(path, str):
                    self.bad(f"parameters[{i}].path", "a parameter path (string)", path)
                else:
                    paths.append(path)
        one_d = mode == "zip" or (mode == "grid" and len(paths) == 1)
        parameter = paths[0] if one_d and paths else None
        kind = self.text("crossings_of", "region")
        if kind not in ("region", "stability"):
            self.bad("crossings_of", '"region" or "stability"', kind)
            kind = None
        crossings = self.crossings(meta.get("crossings", []), kind, parameter)
        if self.issues:
            raise ConfigError(self.side, self.issues)
        return _Meta(name, one_d, parameter, crossings if one_d else ())

    def crossings(
        self, items: Any, kind: str | None, parameter: str | None
    ) -> tuple[SweepCrossing, ...]:
        if not isinstance(items, list) or len(items) > MAX_SIDECAR_CROSSINGS:
            self.bad("crossings", f"a list of at most {MAX_SIDECAR_CROSSINGS} crossings", items)
            return ()
        out = []
        for i, c in enumerate(items):
            key = f"crossings[{i}]"
            if not isinstance(c, dict):
                self.bad(key, "an object", c)
                continue
            cases = c.get("between_cases")
            if not (
                isinstance(cases, list)
                and len(cases) == 2
                and all(isinstance(n, int) and not isinstance(n, bool) for n in cases)
                and cases[0] >= 0
                and cases[1] == cases[0] + 1
            ):
                self.bad(f"{key}.between_cases", "two consecutive case numbers [n, n + 1]", cases)
                cases = None
            stable = [self.stable(f"{key}.{end}", c.get(end), kind) for end in ("from", "to")]
            at = c.get("at", {})
            value = None
            if not isinstance(at, dict) or not all(_number(v) for v in at.values()):
                self.bad(f"{key}.at", "an object of parameter values (numbers)", at)
            elif parameter is not None and parameter in at:
                value = float(at[parameter])
            k = []
            for name in ("k_Y", "k_R"):
                v = c.get(name)
                if v is not None and not (_number(v) and -1.0 <= v <= 1.0):
                    self.bad(f"{key}.{name}", "a number from -1 to 1", v)
                    v = None
                k.append(None if v is None else float(v))
            if cases is None or None in stable:
                continue
            if stable[0] != stable[1]:  # a change of stability, not of failure mode
                out.append(SweepCrossing(cases[0], value, bool(stable[1]), *k))
        return tuple(out)

    def stable(self, key: str, name: Any, kind: str | None) -> bool | None:
        known = _STABLE.get(kind or "", {})
        if kind is None:
            return None
        if not isinstance(name, str) or name not in known:
            self.bad(key, f"a {kind} identifier ({', '.join(known)})", name)
            return None
        return known[name]


#: Whether each identifier a crossing may name is stable, by what crossings are of.
_STABLE = {
    "region": {info.identifier: info.stable for info in REGIONS.values()},
    "stability": {
        s.identifier: s in (Stability.GYROSCOPIC, Stability.DAMPING_ROBUST) for s in Stability
    },
}


class _Rows:
    """What the rows hold so far: the drawn cases, the counts, the problems."""

    def __init__(self, path: str, parameter: str | None = None) -> None:
        self.path = path
        # The swept parameter's column, read to label the curve (never a drawn column).
        self.parameter = None if parameter in (*NEEDED, "valid", "case") else parameter
        self.case_no: array[int] = array("q")
        self.values: array[float] = array("d")
        self.k_y: array[float] = array("d")
        self.k_r: array[float] = array("d")
        self.stable: array[int] = array("b")
        self.cases = 0
        self.stable_cases = 0
        self.issues: list[ConfigIssue] = []
        self.omitted = 0

    def problem(self, where: str, message: str) -> None:
        # Keep a bounded number: a file of a million bad rows must not take gigabytes.
        if len(self.issues) < MAX_KEPT_ISSUES:
            self.issues.append(ConfigIssue(where, message))
        else:
            self.omitted += 1

    def case(self) -> None:
        self.cases += 1
        if self.cases > MAX_OVERLAY_ROWS:
            raise _refuse(
                self.path,
                f"more than {MAX_OVERLAY_ROWS} rows; an overlay draws at most "
                f"{MAX_OVERLAY_ROWS} cases (sweep fewer, or sample the rows)",
            )

    def add(
        self,
        where: dict[str, str],
        k_y: float | None,
        k_r: float | None,
        stable: bool | None,
        valid: bool | None,
        case: int | None = None,
        value: float | None = None,
    ) -> None:
        """Check one case's parsed cells (None: empty or already reported) and keep it."""
        if stable:
            self.stable_cases += 1
        if valid is False or (k_y is None and k_r is None and valid is None):
            return  # not a body: no k values, not drawn
        if k_y is None or k_r is None or stable is None:
            for name, value in (("k_Y", k_y), ("k_R", k_r)):
                if value is None and name in where:
                    self.problem(where[name], "expected a number for a valid case, got nothing")
            return
        self.k_y.append(k_y)
        self.k_r.append(k_r)
        self.stable.append(stable)
        self.case_no.append(self.cases - 1 if case is None else case)
        self.values.append(math.nan if value is None else value)

    def columns(self, names: list[str]) -> list[str]:
        """Return the columns read: the drawn ones, the case number, the swept parameter."""
        extra = [n for n in ("case", self.parameter) if n is not None and n in names]
        return [c for c in (*NEEDED, "valid", *extra) if c in names]


def _ratio(rows: _Rows, where: str, value: float) -> float | None:
    if not math.isfinite(value):
        rows.problem(where, f"expected a finite number, got {value!r}")
        return None
    if not -1.0 <= value <= 1.0:
        # |k| <= 1 for every rigid body (triangle inequality), so this is no sweep's row.
        rows.problem(where, f"expected a number from -1 to 1, got {value!r}")
        return None
    return value


def _read_csv(path: str, rows: _Rows) -> None:
    with open_input(path, "a rows file (CSV)") as (handle, info):
        if stat.S_ISREG(info.st_mode) and info.st_size > MAX_OVERLAY_BYTES:
            raise _refuse(
                path,
                f"file is {info.st_size} bytes; rows files are limited to "
                f"{MAX_OVERLAY_BYTES} bytes",
            )
        lines = _Lines(path, handle)
        reader = csv.reader(lines, strict=True)
        try:
            header = next(reader, None)
        except csv.Error as exc:
            raise _refuse(path, f"line 1: malformed CSV ({exc}); {_EXPECTED}") from None
        if header is None:
            raise _refuse(path, f"empty file; {_EXPECTED}")
        for c, name in enumerate(header, 1):
            if _NOT_UTF8.search(name):
                raise _refuse(path, f"line 1, column {c}: not UTF-8 text")
        missing = [c for c in NEEDED if c not in header]
        if missing:
            raise _refuse(path, f"no column {', '.join(missing)}; {_EXPECTED}")
        index = {name: header.index(name) for name in rows.columns(header)}
        while True:
            try:
                row = next(reader)
            except StopIteration:
                break
            except csv.Error as exc:
                rows.case()
                rows.problem(f"line {reader.line_num}", f"malformed CSV ({exc})")
                continue
            rows.case()
            line = reader.line_num
            if lines.unterminated:
                rows.problem(
                    f"line {line}",
                    "the last line has no line end: the file looks truncated "
                    "(ggstab sweep ends every row with one)",
                )
                break
            if len(row) != len(header):
                rows.problem(
                    f"line {line}",
                    f"expected {len(header)} columns as in the header, got {len(row)}"
                    + (" (an empty line)" if not row else ""),
                )
                continue
            used = set(index.values())
            for c, cell in enumerate(row):  # the columns not drawn must be text too
                if c not in used and _NOT_UTF8.search(cell):
                    rows.problem(f"line {line}, column {c + 1} ({header[c]})", "not UTF-8 text")
            _csv_row(rows, line, row, index)


def _csv_row(rows: _Rows, line: int, row: list[str], index: dict[str, int]) -> None:
    where = {name: f"line {line}, column {i + 1} ({name})" for name, i in index.items()}
    parsed: dict[str, Any] = {}
    for name, i in index.items():
        cell = row[i]
        parsed[name] = None
        if _NOT_UTF8.search(cell):
            rows.problem(where[name], "not UTF-8 text")
        elif name in ("stable", "valid"):
            if cell in ("true", "false"):
                parsed[name] = cell == "true"
            else:
                rows.problem(where[name], f"expected true or false, got {quoted(cell, 40)}")
        elif name == "case":
            if cell.isascii() and cell.isdigit():
                parsed[name] = int(cell)
            else:
                rows.problem(where[name], f"expected a case number, got {quoted(cell, 40)}")
        elif name == rows.parameter:
            parsed[name] = _value(rows, where[name], cell)
        elif cell:
            try:
                value = float(cell)
            except ValueError:
                rows.problem(where[name], f"expected a number, got {quoted(cell, 40)}")
            else:
                parsed[name] = _ratio(rows, where[name], value)
    if any(
        parsed[n] is None and (n in ("stable", "valid", "case") or row[index[n]]) for n in index
    ):
        return  # a bad cell, already reported
    _add_parsed(rows, where, parsed)


def _value(rows: _Rows, where: str, cell: str) -> float | None:
    # The swept parameter's value: any finite number (empty: the sweep did not write it).
    if not cell:
        return None
    try:
        value = float(cell)
    except ValueError:
        rows.problem(where, f"expected a number, got {quoted(cell, 40)}")
        return None
    if not math.isfinite(value):
        rows.problem(where, f"expected a finite number, got {value!r}")
        return None
    return value


class _Lines:
    """The lines of a binary file as text, bounded in length and total bytes.

    Bytes that are not UTF-8 become surrogates (surrogateescape), so that the row and
    column holding them can be named.
    """

    def __init__(self, path: str, handle: IO[bytes]) -> None:
        self.path = path
        self.handle = handle
        self.total = 0
        self.count = 0
        self.unterminated = False

    def __iter__(self) -> Iterator[str]:
        return self

    def __next__(self) -> str:
        line = self.handle.readline(MAX_LINE_BYTES + 1)
        if not line:
            raise StopIteration
        self.count += 1
        self.total += len(line)
        if len(line) > MAX_LINE_BYTES:
            raise _refuse(
                self.path,
                f"line {self.count} is longer than {MAX_LINE_BYTES} bytes; {_EXPECTED}",
            )
        if self.total > MAX_OVERLAY_BYTES:
            raise _refuse(
                self.path, f"more than {MAX_OVERLAY_BYTES} bytes; rows files are limited to that"
            )
        self.unterminated = not line.endswith(b"\n")
        if self.count == 1 and line.startswith(b"\xef\xbb\xbf"):
            line = line[3:]  # a byte-order mark, as a spreadsheet may write
        return line.decode("utf-8", "surrogateescape")


def _read_parquet(path: str, rows: _Rows) -> None:
    pa, pq = require_pyarrow()
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise _refuse(path, "no such file") from None
    except OSError as exc:
        raise _refuse(path, f"cannot read: {exc.strerror}") from None
    if not stat.S_ISREG(info.st_mode):
        # Parquet is read from its end (the footer): only a regular file can be.
        raise _refuse(path, "not a regular file; Parquet rows must be one")
    if info.st_size > MAX_OVERLAY_BYTES:
        raise _refuse(
            path,
            f"file is {info.st_size} bytes; rows files are limited to {MAX_OVERLAY_BYTES} bytes",
        )
    try:
        with pq.ParquetFile(path) as parquet:
            table = _parquet_columns(path, pa, parquet, rows)
    except (pa.ArrowException, OSError, ValueError) as exc:
        raise _refuse(path, f"not a readable Parquet file ({exc})") from None
    if table is None:
        return
    columns = list(table)
    for n, cells in enumerate(zip(*table.values(), strict=True)):
        rows.case()
        _parquet_row(rows, n, dict(zip(columns, cells, strict=True)))


def _parquet_columns(path: str, pa: Any, parquet: Any, rows: _Rows) -> dict[str, list[Any]] | None:
    """Return the needed columns (and ``valid``) as lists, or None if a type is wrong."""
    schema = parquet.schema_arrow
    names = list(schema.names)
    missing = [c for c in NEEDED if c not in names]
    if missing:
        raise _refuse(path, f"no column {', '.join(missing)}; {_EXPECTED}")
    if parquet.metadata.num_rows > MAX_OVERLAY_ROWS:
        raise _refuse(
            path,
            f"{parquet.metadata.num_rows} rows; an overlay draws at most "
            f"{MAX_OVERLAY_ROWS} cases (sweep fewer, or sample the rows)",
        )
    columns = rows.columns(names)
    for name in columns:
        kind = schema.field(name).type
        numeric = pa.types.is_floating(kind) or pa.types.is_integer(kind)
        if name == "case":
            numeric = pa.types.is_integer(kind)
        if not (pa.types.is_boolean(kind) if name in ("stable", "valid") else numeric):
            want = "booleans" if name in ("stable", "valid") else "numbers"
            rows.problem(f"column {name}", f"expected {want}, got {kind}")
    if rows.issues:
        return None
    table: dict[str, list[Any]] = parquet.read(columns=columns).to_pydict()
    return table


def _parquet_row(rows: _Rows, n: int, cells: dict[str, Any]) -> None:
    where = {name: f"row {n + 1}, column {name}" for name in cells}
    parsed: dict[str, Any] = {}
    bad = False
    for name, cell in cells.items():
        parsed[name] = cell
        if name in ("stable", "valid"):
            if cell is None:
                rows.problem(where[name], "expected true or false, got null")
                bad = True
        elif name == "case":
            bad = bad or cell is None or cell < 0
            if bad:
                rows.problem(where[name], f"expected a case number, got {cell!r}")
        elif name == rows.parameter:
            parsed[name] = None if cell is None else _value(rows, where[name], repr(float(cell)))
            bad = bad or (cell is not None and parsed[name] is None)
        elif cell is not None and not math.isnan(cell):  # null and NaN: not a body
            parsed[name] = _ratio(rows, where[name], float(cell))
            bad = bad or parsed[name] is None
        else:
            parsed[name] = None
    if bad:
        return  # already reported
    _add_parsed(rows, where, parsed)


def _add_parsed(rows: _Rows, where: dict[str, str], parsed: dict[str, Any]) -> None:
    """Add one row whose cells parsed (the CSV and the Parquet reader share this)."""
    rows.add(
        where,
        parsed["k_Y"],
        parsed["k_R"],
        parsed["stable"],
        parsed.get("valid"),
        parsed.get("case"),
        parsed.get(rows.parameter or ""),
    )
