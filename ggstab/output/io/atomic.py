"""Atomic file writes: an output file is either complete or not there at all."""

from __future__ import annotations

import contextlib
import errno
import os
import stat
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any, Protocol

from ggstab.config.read import is_stream as is_stream
from ggstab.errors import OutputError


@contextlib.contextmanager
def atomic_open(path: str | Path, *, binary: bool = False) -> Iterator[IO[Any]]:
    """Open a temporary file beside ``path``; rename it over ``path`` on success.

    If the body raises (or the process dies), the temporary file is removed and
    ``path`` is untouched: readers never see a half-written output.

    A symbolic link is followed to its final target, which is replaced (the link
    stays a link). An existing file keeps its permission bits (and, where allowed,
    its owner); a new one gets ``0666 & ~umask`` as from ``open()``. A character
    device or FIFO (``/dev/null``, ``/dev/stdout``, a named pipe) is written
    through: it cannot be renamed over, and what a reader has read cannot be
    taken back, so there the write is not atomic.

    Parameters
    ----------
    path : str or Path
        Destination.
    binary : bool, optional
        Binary mode; otherwise UTF-8 text with no newline translation.

    Yields
    ------
    file object

    Raises
    ------
    OutputError
        If the directory does not exist or is not writable, the path is a directory
        or another kind of special file, or writing fails.
    """
    if str(path) == "":
        raise OutputError('"": empty path, expected a file path')
    dest = Path(path)
    try:
        st: os.stat_result | None = os.stat(dest)  # follows links
    except FileNotFoundError:
        st = None  # a new file, or a dangling link whose target is created
    except OSError as exc:
        raise OutputError(f"{dest}: cannot write: {exc.strerror or exc}") from None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise OutputError(f"{dest}: is a directory, expected a file path")
    if st is not None and (stat.S_ISCHR(st.st_mode) or stat.S_ISFIFO(st.st_mode)):
        with _write_through(dest, binary) as handle:
            yield handle
        return
    if st is not None and not stat.S_ISREG(st.st_mode):
        raise OutputError(
            f"{dest}: is neither a regular file, a character device nor a FIFO; "
            "expected a file path"
        )
    # Replace the link's target, not the link: the temporary file goes beside it.
    target = Path(os.path.realpath(dest)) if dest.is_symlink() else dest
    directory = target.parent
    try:
        fd, tmp = tempfile.mkstemp(
            prefix=_temporary_prefix(target.name), suffix=".tmp", dir=directory
        )
    except OSError as exc:
        if not directory.is_dir():
            raise OutputError(f"{dest}: directory {directory} does not exist") from None
        raise OutputError(f"{dest}: cannot write in {directory}: {exc.strerror}") from None
    try:
        handle = (
            os.fdopen(fd, "wb") if binary else os.fdopen(fd, "w", encoding="utf-8", newline="")
        )
        with handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        _copy_permissions(tmp, st)
        os.replace(tmp, target)
    except OSError as exc:
        _discard(tmp)
        raise OutputError(f"{dest}: write failed: {exc.strerror or exc}") from None
    except BaseException:
        _discard(tmp)
        raise


#: Longest file name in bytes (POSIX NAME_MAX on Linux, macOS and the BSDs).
NAME_MAX = 255
#: Bytes of a temporary name that are not the target's: ".", ".", mkstemp's 8 random
#: characters, ".tmp".
_TEMPORARY_EXTRA = 1 + 1 + 8 + len(".tmp")


def _temporary_prefix(name: str) -> str:
    """Return mkstemp's prefix for a temporary file beside ``name``, within NAME_MAX.

    ``.NAME.XXXXXXXX.tmp`` is 14 bytes longer than the target: a legal name of 242
    bytes or more would give an illegal temporary name (ENAMETOOLONG). The target's
    name is cut, at a character, to fit; the temporary name needs only to be unique
    (mkstemp's part) and recognisable.
    """
    budget = NAME_MAX - _TEMPORARY_EXTRA
    kept, size = [], 0
    for char in name:
        width = len(os.fsencode(char))
        if size + width > budget:
            break
        kept.append(char)
        size += width
    return "." + "".join(kept) + "."


def _copy_permissions(tmp: str, st: os.stat_result | None) -> None:
    if st is None:
        # mkstemp creates 0600; give a new file the permissions a plain open() would.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        return
    # Replacing a file must not change who may read it: keep its owner (when we may
    # give it away, e.g. as root) and its mode, set after chown (which clears setuid).
    with contextlib.suppress(OSError):
        os.chown(tmp, st.st_uid, st.st_gid)
    os.chmod(tmp, stat.S_IMODE(st.st_mode))


@contextlib.contextmanager
def _write_through(dest: Path, binary: bool) -> Iterator[IO[Any]]:
    fd = _open_for_writing(dest)
    handle = os.fdopen(fd, "wb") if binary else os.fdopen(fd, "w", encoding="utf-8", newline="")
    try:
        with handle:
            yield handle
            handle.flush()  # ENOSPC (/dev/full), EPIPE (reader gone) surface here
    except OSError as exc:
        raise OutputError(f"{dest}: write failed: {exc.strerror or exc}") from None


#: How long a FIFO output may wait for a reader to open it (s).
FIFO_READER_WAIT_S = 30.0


def _open_for_writing(dest: Path) -> int:
    """Open a device or FIFO for writing; a FIFO nobody reads within the wait is an error.

    No O_CREAT: this is the device or FIFO that was there a moment ago, or nothing.
    A plain blocking open of a FIFO would wait for a reader forever.
    """
    deadline = time.monotonic() + FIFO_READER_WAIT_S
    while True:
        try:
            fd = os.open(dest, os.O_WRONLY | os.O_NONBLOCK)
            break
        except OSError as exc:
            if exc.errno != errno.ENXIO:  # ENXIO: a FIFO with no reader yet
                raise OutputError(f"{dest}: cannot write: {exc.strerror or exc}") from None
            if time.monotonic() > deadline:
                raise OutputError(
                    f"{dest}: a FIFO that no process read within {FIFO_READER_WAIT_S:g} s"
                ) from None
            time.sleep(0.05)
    os.set_blocking(fd, True)
    return fd


def _discard(tmp: str) -> None:
    with contextlib.suppress(FileNotFoundError):
        os.unlink(tmp)


def write_text(path: str | Path, text: str) -> None:
    """Write text to ``path`` atomically (UTF-8).

    Parameters
    ----------
    path : str or Path
        Destination.
    text : str
        Content.
    """
    with atomic_open(path) as handle:
        handle.write(text)


def guard_outputs(
    outputs: dict[str, str | Path | None],
    inputs: list[str | Path],
    stdout_ok: tuple[str, ...] = ("--out", "--output"),
) -> None:
    """Refuse outputs that would overwrite an input or each other.

    Parameters
    ----------
    outputs : dict
        Option name -> output path (None for none; ``-`` for stdout).
    inputs : list
        Files the command reads.
    stdout_ok : tuple of str, optional
        The options that may be ``-`` (standard output); for the others ``-`` is
        refused rather than written as a file named ``-``.

    Raises
    ------
    UsageError
        Naming the option and the file.
    """
    from ggstab.errors import UsageError

    seen: dict[str, str] = {}
    read = {os.path.realpath(p): str(p) for p in inputs}
    for option, path in outputs.items():
        if path is None:
            continue
        if str(path) == "-":
            if option in stdout_ok:
                continue
            raise UsageError(f"{option} -: this output goes to a file; give a path")
        if str(path) == "":
            raise UsageError(f"{option}: empty path, expected a file path")
        real = os.path.realpath(path)
        if real in read:
            raise UsageError(f"{option} {path} is also an input file; refusing to overwrite it")
        if real in seen:
            raise UsageError(f"{option} {path} is also the {seen[real]} file; give two paths")
        seen[real] = option
        parent = Path(real).parent
        if not parent.is_dir():
            link = " (where the link points)" if os.path.islink(path) else ""
            raise UsageError(f"{option} {path}: directory {parent}{link} does not exist")


@contextlib.contextmanager
def stdout_guard() -> Iterator[None]:
    """Turn a closed or failing standard output into an :class:`OutputError`.

    A reader that stops early (``ggstab map -o - | head``) closes the pipe: the
    output is incomplete, which is an I/O error (exit 2), not a finding (exit 1).
    """
    if sys.stdout is None:  # started with stdout closed (>&-)
        raise OutputError("standard output is closed; nothing could be written")
    try:
        yield
        sys.stdout.flush()
    except BrokenPipeError:
        stdout_closed()
    except OSError as exc:
        raise OutputError(f"cannot write to standard output: {exc.strerror or exc}") from None


#: Characters per write to standard output. One huge write() into a pipe whose
#: reader has gone can end without an error (the kernel reports a partial write);
#: bounded writes, each flushed, always see the closed pipe.
STDOUT_CHUNK = 1 << 16


class TextSink(Protocol):
    """Where text output goes: an open text file, or :class:`ChunkedStdout`."""

    def write(self, text: str, /) -> int:
        """Write text."""

    def flush(self) -> None:
        """Flush buffered text."""


class ChunkedStdout:
    """A text sink that writes to ``sys.stdout`` in flushed chunks of :data:`STDOUT_CHUNK`."""

    def write(self, text: str) -> int:
        """Write ``text`` (all of it, or raise)."""
        for start in range(0, len(text), STDOUT_CHUNK):
            sys.stdout.write(text[start : start + STDOUT_CHUNK])
            sys.stdout.flush()
        return len(text)

    def flush(self) -> None:
        """Flush standard output."""
        sys.stdout.flush()


def write_stdout(text: str) -> None:
    """Write ``text`` to standard output as it is (no ANSI stripping), or raise OutputError.

    Machine formats (JSON, CSV, Markdown) are data: unlike ``typer.echo`` this never
    rewrites them, and a reader that stops early is an error (exit 2).
    """
    with stdout_guard():
        ChunkedStdout().write(text)


def stdout_closed() -> None:
    """Raise the error for a reader that closed standard output early.

    Also the ``on_broken_pipe`` of rich consoles on stdout, whose own handler would
    exit 1 (the "unstable" code).
    """
    # Point stdout at devnull so the interpreter's final flush stays quiet.
    with contextlib.suppress(OSError, ValueError, AttributeError):
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    raise OutputError("standard output was closed before all output was written")
