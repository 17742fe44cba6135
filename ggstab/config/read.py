"""Read input files with bounds, and TOML files into a mapping, refusing what no config can be.

Every input is read through :func:`open_input`, which never trusts a reported size
(``/dev/zero`` and pipes report 0) and never blocks forever on a FIFO nobody writes
to; callers read at most their limit plus one byte. The rules for paths that inputs and
outputs share (:func:`is_stream`, :func:`row_format`) are here, on the input side, so
that readers need nothing of the output layer.
"""

from __future__ import annotations

import ast
import contextlib
import io
import json
import os
import re
import select
import stat
import tomllib
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

from ggstab.errors import ConfigError, ConfigIssue, UsageError

#: Config files larger than this are refused before parsing (TOML parsing of
#: hostile input can take much memory and time; real configs are a few kB).
MAX_CONFIG_BYTES = 1 << 20
#: Deepest nesting of arrays and tables accepted in a config (a sweep spec with an
#: inline base nests 5 deep: base.spacecraft.components[0].position_m). tomllib
#: parses nested arrays and inline tables recursively and raises RecursionError
#: somewhere past a few hundred levels; anything that deep is refused with this limit.
MAX_NESTING = 32
#: How long to wait for a process to open a FIFO for writing, in seconds.
FIFO_WRITER_WAIT_S = 30.0
_CHUNK = 1 << 16


class _Fd(io.RawIOBase):
    """An open file descriptor as a raw stream, with bytes already read served first."""

    def __init__(self, fd: int, prefix: bytes = b"") -> None:
        super().__init__()
        self._fd = fd
        self._prefix = prefix

    def readable(self) -> bool:
        return True

    def readinto(self, buffer: Any) -> int:
        if self._prefix:
            n = min(len(buffer), len(self._prefix))
            buffer[:n] = self._prefix[:n]
            self._prefix = self._prefix[n:]
            return n
        return os.readv(self._fd, [buffer])

    def close(self) -> None:
        if not self.closed:
            os.close(self._fd)
        super().close()


def _refuse(source: str, message: str) -> ConfigError:
    return ConfigError(source, [ConfigIssue("", message)])


@contextlib.contextmanager
def open_input(
    source: str, expected: str = "a file"
) -> Iterator[tuple[IO[bytes], os.stat_result]]:
    """Open an input file (regular file, FIFO, pipe, device) for bounded reading.

    The file is opened without blocking (a FIFO's open would wait for a writer),
    then read blocking. A FIFO that no process opens for writing within
    :data:`FIFO_WRITER_WAIT_S` seconds is refused rather than waited on forever.
    Nothing is read here: the caller reads at most its limit.

    Parameters
    ----------
    source : str
        The path as the user gave it.
    expected : str, optional
        What the file should be, for messages (``"a TOML file"``).

    Yields
    ------
    (binary file, os.stat_result)
        The open file and its status (``st_size`` is meaningful for regular files only).

    Raises
    ------
    ConfigError
        For an empty path, a missing file, a directory, an unreadable file or a FIFO
        without a writer.
    """
    if not source:
        raise _refuse('""', f"empty path, expected {expected}")
    # Non-blocking open: opening a FIFO would otherwise wait for a writer (POSIX only).
    nonblock = getattr(os, "O_NONBLOCK", 0)
    flags = os.O_RDONLY | nonblock | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_CLOEXEC", 0)
    flags |= getattr(os, "O_BINARY", 0)
    try:
        fd = os.open(source, flags)
    except FileNotFoundError:
        # Only a name after "--" reaches here with a leading "-" (before it, it is an
        # option): say so, for a hook whose options were put after its "--".
        hint = " (a file name: options go before '--')" if source.startswith("-") else ""
        raise _refuse(source, f"no such file{hint}") from None
    except IsADirectoryError:
        raise _refuse(source, f"is a directory, expected {expected}") from None
    except OSError as exc:
        raise _refuse(source, f"cannot read: {exc.strerror}") from None
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise _refuse(source, f"is a directory, expected {expected}")
        prefix = _await_writer(source, fd) if stat.S_ISFIFO(info.st_mode) else b""
        if nonblock:
            os.set_blocking(fd, True)
    except BaseException as exc:
        os.close(fd)
        if isinstance(exc, OSError):
            raise _refuse(source, f"cannot read: {exc.strerror}") from None
        raise
    with io.BufferedReader(_Fd(fd, prefix), _CHUNK) as handle:  # closes fd
        try:
            yield handle, info
        except OSError as exc:
            raise _refuse(source, f"cannot read: {exc.strerror}") from None


def _await_writer(source: str, fd: int) -> bytes:
    """Wait (bounded) until a FIFO opened without blocking has a writer; return bytes read.

    A read returns nothing both before any writer has opened the FIFO and after the
    last writer closed it. Linux reports POLLHUP only once a writer has been seen, so
    poll waits for either data or a writer that came and went.
    """
    poller = select.poll()
    poller.register(fd, select.POLLIN)
    if poller.poll(int(FIFO_WRITER_WAIT_S * 1000)):
        return b""
    try:
        data = os.read(fd, _CHUNK)
    except BlockingIOError:
        return b""  # a writer is connected but silent: wait for it, as cat would
    if not data:
        raise _refuse(
            source,
            f"is a FIFO and no process opened it for writing within {FIFO_WRITER_WAIT_S:g} s",
        )
    return data


def read_bounded(
    source: str, limit: int, kind: str = "config files", expected: str = "a file"
) -> bytes:
    """Read a whole input file of at most ``limit`` bytes.

    Parameters
    ----------
    source : str
        The path as the user gave it.
    limit : int
        Largest size accepted, in bytes; at most ``limit + 1`` bytes are ever read.
    kind : str, optional
        What the file is, for the message (``"config files"``).
    expected : str, optional
        As for :func:`open_input`.

    Returns
    -------
    bytes

    Raises
    ------
    ConfigError
        If the file cannot be opened (see :func:`open_input`) or is larger than ``limit``.
    """
    with open_input(source, expected) as (handle, info):
        if stat.S_ISREG(info.st_mode) and info.st_size > limit:
            raise _refuse(
                source, f"file is {info.st_size} bytes; {kind} are limited to {limit} bytes"
            )
        data = handle.read(limit + 1)  # a regular file may grow, a device never ends
    if len(data) > limit:
        raise _refuse(source, f"more than {limit} bytes; {kind} are limited to {limit} bytes")
    return data


def read_toml(source: str) -> dict[str, Any]:
    """Read a TOML file (at most :data:`MAX_CONFIG_BYTES`), or raise ConfigError.

    Parameters
    ----------
    source : str
        The path as the user gave it.

    Returns
    -------
    dict
        The parsed document, nested at most :data:`MAX_NESTING` levels deep.

    Raises
    ------
    ConfigError
        For an unreadable or oversized file, text that is not UTF-8, invalid TOML or
        absurd nesting.
    """
    raw = read_bounded(source, MAX_CONFIG_BYTES, expected="a TOML file")
    try:
        text = raw.decode("utf-8-sig")  # tolerate a byte-order mark
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        column = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise _refuse(
            source,
            f"not UTF-8 text (at line {line}, column {column}, byte {exc.start}); "
            "TOML files must be UTF-8",
        ) from None
    return parse_toml(text, source)


class DuplicateJSONKey(ValueError):
    """A JSON object gives a key twice (``json`` would keep the last value silently)."""

    def __init__(self, key: str) -> None:
        super().__init__(key)
        self.key = key


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    # object_pairs_hook: a key given twice would silently mean its last value.
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise DuplicateJSONKey(key)
        out[key] = value
    return out


def _reject_constant(name: str) -> float:
    raise ValueError(f"{name} is not JSON (ggstab never writes it)")


def parse_json(text: str) -> Any:
    """Parse strict JSON, the form ggstab writes: no NaN or Infinity, no key twice.

    The input readers (baselines, sweep summaries beside overlaid rows) share this
    and word its errors for their file.

    Raises
    ------
    DuplicateJSONKey
        For an object that gives one key twice.
    ValueError
        For text that is not JSON (``json.JSONDecodeError``), a NaN or Infinity, or a
        number too long to convert.
    RecursionError
        For absurd nesting.
    """
    return json.loads(text, parse_constant=_reject_constant, object_pairs_hook=_unique_keys)


def parse_toml(text: str, source: str) -> dict[str, Any]:
    """Parse TOML text with the checks of :func:`read_toml` (size, nesting, messages).

    Parameters
    ----------
    text : str
        The document.
    source : str
        What to call it in messages (a path, or e.g. ``<string>``).

    Returns
    -------
    dict

    Raises
    ------
    ConfigError
        For text longer than :data:`MAX_CONFIG_BYTES` (UTF-8), invalid TOML or absurd
        nesting.
    """
    if len(text) > MAX_CONFIG_BYTES or len(text.encode("utf-8")) > MAX_CONFIG_BYTES:
        raise _refuse(source, f"more than {MAX_CONFIG_BYTES} bytes; no config needs that")
    deep_line = _deep_line(text)
    if deep_line is not None:
        raise _refuse(source, f"line {deep_line}: {_too_deep()}")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise _refuse(source, f"invalid TOML: {_toml_message(str(exc), text)}") from None
    except RecursionError:
        # tomllib recurses once per nested array or inline table.
        raise _refuse(source, _too_deep()) from None
    except ValueError:
        # The one other ValueError of tomllib: int() of a literal of more than 4300 digits.
        raise _refuse(
            source, "invalid TOML: an integer of thousands of digits (TOML integers are 64-bit)"
        ) from None
    deep = _too_deep_at(data)
    if deep is not None:
        raise ConfigError(source, [ConfigIssue(deep, _too_deep())])
    return data


def _too_deep() -> str:
    return f"arrays and tables nested more than {MAX_NESTING} levels deep; no config needs that"


# TOML's strings and comments (matched whole, to skip them), brackets, separators, dots.
_TOKENS = re.compile(
    r'"""(?:[^\\]|\\.)*?"""(?:"{1,2})?'  # up to two quotes before the closing three
    r"|'''.*?'''(?:'{1,2})?"
    r'|"(?:[^"\\\n]|\\.)*"'
    r"|'[^'\n]*'"
    r"|#[^\n]*"
    r"|[\[{\]}=,\n.]",
    re.S,
)


def _deep_line(text: str) -> int | None:
    """Return the line where arrays, tables or a dotted key nest too deep, if any.

    tomllib needs a recursion level per nested array or inline table, and time
    quadratic in the parts of a dotted key (seconds for 1e5 parts): both are refused
    before parsing. Outside strings and comments a value holds at most one dot
    (``1.5``, ``07:32:00.5``), so the dots between two separators count key parts.
    """
    depth = dots = 0
    line = 1
    for m in _TOKENS.finditer(text):
        token = m.group()
        if token in ("[", "{"):
            depth += 1
            dots = 0
        elif token in ("]", "}"):
            depth = max(depth - 1, 0)
            dots = 0
        elif token == ".":
            dots += 1
        else:
            dots = 0
            line += token.count("\n")
        if depth > MAX_NESTING or dots >= MAX_NESTING:
            return line
    return None


def _too_deep_at(data: dict[str, Any]) -> str | None:
    """Return the top-level key under which nesting exceeds :data:`MAX_NESTING`, if any."""
    stack: list[tuple[Any, int, str]] = [(v, 1, k) for k, v in data.items()]
    while stack:  # iterative: the data may be deeper than Python's recursion limit
        value, depth, top = stack.pop()
        if not isinstance(value, dict | list):
            continue
        if depth > MAX_NESTING:
            return top
        children = value.values() if isinstance(value, dict) else value
        stack += [(c, depth + 1, top) for c in children]
    return None


_TWICE = re.compile(r"Cannot declare (\(.*\)) twice(?P<at> \(at .*\))$", re.S)
_FROZEN = re.compile(r"Cannot mutate immutable namespace (\(.*\))(?P<at> \(at .*\))$", re.S)
_REDEFINE = re.compile(r"Cannot redefine namespace (\(.*\))(?P<at> \(at .*\))$", re.S)
_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")


def _toml_key(parts: str) -> str:
    """Write tomllib's key tuple (its repr) as a TOML dotted key."""
    try:
        keys = ast.literal_eval(parts)
    except (ValueError, SyntaxError):
        return parts
    if not isinstance(keys, tuple):
        return parts
    return ".".join(
        k if _BARE_KEY.fullmatch(k) else '"' + k.replace("\\", "\\\\").replace('"', '\\"') + '"'
        for k in map(str, keys)
    )


def _toml_message(text: str, document: str = "") -> str:
    """Reword tomllib's messages that show Python reprs; keep '(at line L, column C)'."""
    if m := _TWICE.match(text):
        return f"table [{_toml_key(m[1])}] is defined twice{m['at']}"
    if m := _FROZEN.match(text):
        return (
            f"{_toml_key(m[1])} is already defined as a value or inline table and cannot "
            f"be extended{m['at']}"
        )
    if m := _REDEFINE.match(text):
        return (
            f"{_toml_key(m[1])} is already defined as a table; a dotted key cannot "
            f"add to it{m['at']}"
        )
    if text.startswith("Cannot overwrite a value"):
        at = text[len("Cannot overwrite a value") :]
        line = re.search(r"at line (\d+)", at)
        lines = document.splitlines()
        if line and 0 < int(line[1]) <= len(lines) and "=" in lines[int(line[1]) - 1]:
            key = lines[int(line[1]) - 1].split("=", 1)[0].strip()[:80]
            return f"key {key} is already defined{at}"
        return "key is already defined" + at
    return text


# A [spacecraft] table header, an array-of-tables header or a dotted key under it.
_SPACECRAFT = re.compile(
    r"""^[ \t]*(?:\[\[?[ \t]*(?:spacecraft|"spacecraft"|'spacecraft')[ \t]*[\].]"""
    r"""|(?:spacecraft|"spacecraft"|'spacecraft')[ \t]*[.=])""",
    re.M | re.IGNORECASE,  # [Spacecraft] is a near miss: kept, so check names it
)


def has_spacecraft_table(source: str) -> bool:
    """Whether a file is a spacecraft config: a TOML document with a ``spacecraft`` table.

    For hooks handed every changed ``*.toml`` (``pyproject.toml``, sweep specs): those
    without the table are skipped. A file that cannot be told apart is kept, so that
    checking it reports the problem: one that cannot be read, is too large or is not a
    regular file, TOML that does not parse but has a ``[spacecraft]`` line, or a
    top-level table that is a near miss of it (``[Spacecraft]``, ``[spacecarft]``:
    checking it says "did you mean [spacecraft]?").

    Parameters
    ----------
    source : str
        The path as the user gave it.

    Returns
    -------
    bool
    """
    try:
        info = os.stat(source)
        if not stat.S_ISREG(info.st_mode) or info.st_size > MAX_CONFIG_BYTES:
            return True
        with open(source, "rb") as handle:
            text = handle.read(MAX_CONFIG_BYTES + 1).decode("utf-8-sig", errors="replace")
    except (OSError, ValueError):
        return True
    if _deep_line(text) is not None:  # refused by check before parsing; parsing could take minutes
        return True
    try:
        return any(is_near_spacecraft(key) for key in tomllib.loads(text))
    except (tomllib.TOMLDecodeError, RecursionError, ValueError):
        return _SPACECRAFT.search(text) is not None


def is_near_spacecraft(key: str) -> bool:
    """Whether a top-level key is ``spacecraft`` or a near miss of it (``Spacecraft``).

    A hook skipping the files without a spacecraft table must not skip a config whose
    table is misspelt: it would pass unchecked. Such a file is checked, and the check
    reports the unknown table with "did you mean [spacecraft]?".
    """
    import difflib

    return difflib.SequenceMatcher(None, key.casefold(), "spacecraft").ratio() >= 0.8


def is_stream(path: str | Path) -> bool:
    """Return whether ``path`` is ``-`` or (after links) a character device or FIFO.

    Such outputs are written through, not atomically, and get no sidecar file: a
    sidecar beside ``/dev/null`` would be a new file in ``/dev``.
    """
    if str(path) == "-":
        return True
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return False
    return stat.S_ISCHR(mode) or stat.S_ISFIFO(mode)


def require_pyarrow() -> tuple[Any, Any]:
    """Import pyarrow (a dependency, but an install may lack it), or say how to install it."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        message = "Parquet needs pyarrow, a dependency of ggstab: pip install pyarrow"
        raise UsageError(message) from None
    return pa, pq


def row_format(path: str) -> str:
    """Return ``csv`` or ``parquet`` from a rows path's extension.

    ``-`` (stdout), a character device or a FIFO without a ``.parquet`` extension
    take CSV, the streaming format.

    Raises
    ------
    UsageError
        For any other extension.
    """
    suffix = Path(path).suffix.lower()
    if suffix in (".parquet", ".pq"):
        return "parquet"
    if suffix == ".csv" or is_stream(path):
        return "csv"
    raise UsageError(f"{path}: rows are written as .csv or .parquet (or - for CSV on stdout)")
