"""Tables of rows (sweep cases, trajectory samples), streamed to CSV or Parquet."""

from __future__ import annotations

import contextlib
import csv
import functools
import itertools
import os
from collections.abc import Callable
from typing import IO, Any

import numpy as np

from ggstab.config.read import require_pyarrow as require_pyarrow
from ggstab.config.read import row_format as row_format
from ggstab.core.gyrostat.verdict import Stability
from ggstab.core.rigid.regions import REGIONS, Region
from ggstab.errors import UsageError
from ggstab.output.io.atomic import TextSink
from ggstab.output.io.text import csv_text

_IDENTIFIERS = np.array([REGIONS[Region(c)].identifier for c in range(len(Region))])
_STABILITY = np.array([Stability(c).identifier for c in range(len(Stability))])


def _numpy_labels(identifiers: np.ndarray, codes: np.ndarray) -> Any:
    return identifiers[codes.astype(np.intp)]


def row_table(
    start: int,
    values: dict[str, np.ndarray],
    cols: dict[str, np.ndarray],
    labels: Callable[[np.ndarray, np.ndarray], Any] = _numpy_labels,
) -> dict[str, Any]:
    """Return a chunk of sweep rows as named columns, as every row format writes them.

    ``case`` (from ``start``), the parameter values, the evaluated columns, and beside
    ``region_code`` and ``stability_code`` their identifiers, ``labels(identifiers,
    codes)`` (by default a numpy array of str; the pyarrow CSV writer takes them in
    C++, without a numpy array of 10^5 fixed-width strings per chunk).
    """
    n = len(cols["region_code"])
    table: dict[str, Any] = {"case": np.arange(start, start + n), **values}
    for name, col in cols.items():
        table[name] = col
        if name == "region_code":
            table["region"] = labels(_IDENTIFIERS, col)
        elif name == "stability_code":
            table["stability"] = labels(_STABILITY, col)
    return table


class CsvRows:
    """Write rows as CSV (RFC 4180 quoting, LF line ends), one chunk at a time.

    Numbers are written at full precision, as the shortest text that reads back
    as the same double: plain decimals from 1e-6 up to 1e10 (``2``, ``0.000015``),
    exponents outside (``1e-7``, ``1.2345678901e+10``), never ``-0``; an empty cell
    for NaN (an invalid case); ``true``/``false``, or an empty cell where a boolean
    column is a masked array (no value: a case that was not simulated); region
    identifiers in quotes; the header quoted only where a name needs it.

    pyarrow (a dependency) formats the cells in C++, a long chunk on every core
    (the fast path); where a pyarrow build formats numbers otherwise (a probe checks
    at first use) numpy and Python's shortest ``repr`` produce the same bytes.

    Parameters
    ----------
    handle : text file
        Destination (opened with ``newline=""``).
    use_pyarrow : bool, optional
        Force (True) or refuse (False) the pyarrow writer; default: use it when it
        is installed and formats numbers as expected.
    """

    def __init__(self, handle: TextSink, *, use_pyarrow: bool | None = None) -> None:
        self.handle = handle
        self.header = False
        self.arrow = _arrow_csv() if use_pyarrow is not False else None
        if use_pyarrow and self.arrow is None:
            raise UsageError("the pyarrow CSV writer is not available")

    def write(
        self, start: int, values: dict[str, np.ndarray], cols: dict[str, np.ndarray]
    ) -> None:
        """Write one chunk of sweep cases (the header before the first)."""
        self.write_table(
            row_table(start, values, cols, _arrow_labels if self.arrow else _numpy_labels)
        )

    def write_table(self, table: dict[str, Any]) -> None:
        """Write rows given as equal-length columns (the header before the first)."""
        if not self.header:
            csv.writer(self.handle, lineterminator="\n").writerow(map(csv_text, table))
            self.header = True
        if self.arrow is not None:
            parts = _arrow_rows(self.arrow, list(table.values()))
            binary = getattr(self.handle, "buffer", None)
            if binary is None:
                self.handle.write(b"".join(map(bytes, parts)).decode("utf-8"))
                return
            self.handle.flush()  # a text file: hand the bytes to its binary layer
            for data in parts:
                binary.write(data)
            return
        formatted = [_format_column(col) for col in table.values()]
        if formatted[0]:
            self.handle.write("\n".join(map(",".join, zip(*formatted, strict=True))) + "\n")


def _format_column(col: np.ndarray) -> list[str]:
    if np.ma.isMaskedArray(col):  # a column with missing values: empty cells there
        out = _format_column(np.ma.getdata(col))
        for i in np.flatnonzero(np.ma.getmaskarray(col)).tolist():
            out[i] = ""
        return out
    if col.dtype == bool:
        return np.where(col, "true", "false").tolist()  # type: ignore[no-any-return]
    if col.dtype.kind in "iu":
        return list(map(str, col.tolist()))
    if col.dtype.kind == "U":
        quoted = {v: '"' + v.replace('"', '""') + '"' for v in set(col.tolist())}
        return list(map(quoted.__getitem__, col.tolist()))
    return format_floats(col)


def format_floats(col: np.ndarray) -> list[str]:
    """Return the CSV text of float cells: shortest round trip, pyarrow's layout.

    Parameters
    ----------
    col : ndarray of float

    Returns
    -------
    list of str
        Empty for NaN; ``0`` for ±0; decimal for 1e-6 <= |x| < 1e10 without a
        trailing ``.0``, else ``d.ddde±N`` with no padding of the exponent.

    Examples
    --------
    >>> format_floats(np.array([2.0, -0.0, 1.5e-5, 1e-7, 12345678901.0, np.nan]))
    ['2', '0', '0.000015', '1e-7', '1.2345678901e+10', '']
    """
    x = np.asarray(col, dtype=np.float64) + 0.0  # -0.0 + 0.0 is +0.0
    # repr is the shortest text that reads back exactly; in 1e-4 <= |x| < 1e10 it is
    # already pyarrow's layout but for the ".0" of whole numbers (never at the end
    # of an exponent form, so removing it everywhere is safe).
    out = list(map(_drop_point_zero, map(repr, x.tolist())))
    a = np.abs(x)
    with np.errstate(invalid="ignore"):
        other = np.isfinite(x) & (a != 0) & ((a < 1e-4) | (a >= 1e10))
    for i in np.flatnonzero(other).tolist():
        out[i] = _shortest(out[i])
    for i in np.flatnonzero(np.isnan(x)).tolist():
        out[i] = ""
    return out


def _drop_point_zero(text: str) -> str:
    return text.removesuffix(".0")


def _shortest(text: str) -> str:
    # Relayout Python's shortest repr (same digits as pyarrow's double-conversion)
    # as double-conversion's ToShortest with decimals for exponents in [-6, 10).
    mantissa, _, exp = text.partition("e")
    sign = "-" if mantissa.startswith("-") else ""
    whole, _, frac = mantissa.lstrip("-").partition(".")
    digits = whole + frac
    e = int(exp or 0) + len(whole) - 1
    significant = digits.lstrip("0")
    e -= len(digits) - len(significant)
    significant = significant.rstrip("0")
    if -6 <= e < 10:
        if e >= 0:
            head, tail = significant[: e + 1].ljust(e + 1, "0"), significant[e + 1 :]
        else:
            head, tail = "0", "0" * (-e - 1) + significant
        return sign + head + ("." + tail if tail else "")
    point = "." + significant[1:] if len(significant) > 1 else ""
    return f"{sign}{significant[0]}{point}e{'+' if e >= 0 else '-'}{abs(e)}"


#: Values whose text differs between layouts: pyarrow's writer is used only if it
#: writes all of them as :func:`format_floats` does (pyarrow versions may differ).
_PROBE = np.array(
    [
        *(10.0**k for k in range(-9, 18)),
        *(-1.5 * 10.0**k for k in range(-9, 18)),
        0.1,
        1 / 3,
        2.0,
        -0.0,
        123456789012.0,
        9999999999.999998,
        5e-324,
        1.7976931348623157e308,
        np.inf,
        -np.inf,
        np.nan,
    ]
)


@functools.cache
def _arrow_csv() -> Any:
    try:
        import pyarrow.csv as pacsv
    except ImportError:
        return None
    probe = [
        np.array([True, False]),
        np.ma.MaskedArray([True, False, True], mask=[False, False, True]),
        np.array([-3, 7], dtype=np.int8),
        _IDENTIFIERS,
        _PROBE,
    ]
    expected = ["\n".join(_format_column(c)) + "\n" for c in probe]
    written = [_arrow_rows(pacsv, [c]) for c in probe]
    if [b"".join(map(bytes, parts)).decode("utf-8") for parts in written] != expected:
        return None
    return pacsv


def _arrow_labels(identifiers: np.ndarray, codes: np.ndarray) -> Any:
    import pyarrow as pa

    return pa.array(identifiers.tolist()).take(pa.array(codes.astype(np.intp)))


#: Rows per part when a chunk is formatted on several threads (pyarrow's writer
#: releases the GIL; one part per core, none smaller than this).
_PART_ROWS = 1 << 14


def _arrow_rows(pacsv: Any, columns: list[Any]) -> list[Any]:
    """Return the CSV lines of ``columns`` as pyarrow Buffers (UTF-8 bytes), in order.

    A long chunk is cut into one run of rows per core, formatted side by side:
    shortest round-trip floats cost ~100 ns each, the sweep's evaluation about as
    much per case, so one thread would double a sweep's time.
    """
    import pyarrow as pa

    arrays = []
    for c in columns:
        if isinstance(c, pa.Array):
            arrays.append(c)
        elif np.ma.isMaskedArray(c):  # missing values are nulls: empty cells
            arrays.append(pa.array(np.ma.getdata(c), mask=np.ma.getmaskarray(c)))
        elif c.dtype.kind == "f":
            nan = np.isnan(c)  # NaN is written as null: an empty cell
            arrays.append(pa.array(c + 0.0, mask=nan if nan.any() else None))
        else:
            arrays.append(pa.array(c))
    table = pa.Table.from_arrays(arrays, names=[f"c{i}" for i in range(len(arrays))])
    options = pacsv.WriteOptions(include_header=False)

    def lines(part: Any) -> Any:
        sink = pa.BufferOutputStream()
        pacsv.write_csv(part, sink, write_options=options)
        return sink.getvalue()

    n = table.num_rows
    threads = min(os.cpu_count() or 1, n // _PART_ROWS)
    if threads < 2:
        return [lines(table)]
    from concurrent.futures import ThreadPoolExecutor  # only for long chunks

    bounds = [n * i // threads for i in range(threads + 1)]
    parts = [table.slice(lo, hi - lo) for lo, hi in itertools.pairwise(bounds)]
    with ThreadPoolExecutor(threads) as pool:
        return list(pool.map(lines, parts))


class ParquetRows:
    """Write rows as Parquet (through pyarrow)."""

    def __init__(self, handle: IO[bytes]) -> None:
        self.pa, self.pq = require_pyarrow()
        self.handle = handle
        self.writer: Any = None

    def write(
        self, start: int, values: dict[str, np.ndarray], cols: dict[str, np.ndarray]
    ) -> None:
        """Write one chunk of sweep cases as a row group."""
        self.write_table(row_table(start, values, cols))

    def write_table(self, table: dict[str, np.ndarray]) -> None:
        """Write rows given as equal-length columns, as one row group (masked: nulls)."""
        batch = self.pa.table(table)
        if self.writer is None:
            self.writer = self.pq.ParquetWriter(self.handle, batch.schema)
        self.writer.write_table(batch)

    def close(self) -> None:
        """Finish the file."""
        if self.writer is not None:
            writer, self.writer = self.writer, None
            writer.close()

    def abandon(self) -> None:
        """Drop an unfinished file (after an error or Ctrl-C): no footer, no noise.

        The writer is closed while its file is still open, so pyarrow's finalizer has
        nothing left to write into a closed file (it printed a traceback).
        """
        if self.writer is not None:
            writer, self.writer = self.writer, None
            with contextlib.suppress(Exception):
                writer.close()
