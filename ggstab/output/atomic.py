"""Atomic file writes: an output file is either complete or not there at all."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

from ggstab.errors import OutputError


@contextlib.contextmanager
def atomic_open(path: str | Path, *, binary: bool = False) -> Iterator[IO[Any]]:
    """Open a temporary file beside ``path``; rename it over ``path`` on success.

    If the body raises (or the process dies), the temporary file is removed and
    ``path`` is untouched: readers never see a half-written output.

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
        If the directory does not exist or is not writable, or writing fails.
    """
    dest = Path(path)
    directory = dest.parent
    if dest.is_dir():
        raise OutputError(f"{dest}: is a directory, expected a file path")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{dest.name}.", suffix=".tmp", dir=directory)
    except FileNotFoundError:
        raise OutputError(f"{dest}: directory {directory} does not exist") from None
    except OSError as exc:
        raise OutputError(f"{dest}: cannot write in {directory}: {exc.strerror}") from None
    try:
        handle = (
            os.fdopen(fd, "wb") if binary else os.fdopen(fd, "w", encoding="utf-8", newline="")
        )
        with handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        # mkstemp creates 0600; give the result the permissions a plain open() would.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, dest)
    except OSError as exc:
        _discard(tmp)
        raise OutputError(f"{dest}: write failed: {exc.strerror or exc}") from None
    except BaseException:
        _discard(tmp)
        raise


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
