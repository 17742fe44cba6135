"""Outputs committed together: a set of files is complete together or not written.

Each file of the set is written through :func:`ggstab.output.io.atomic.atomic_open` into
its temporary file, and the temporary files are renamed into place only when the
whole set has been written: if anything fails before (building a summary, a full
disk), every temporary file is removed and the previous files are untouched.

The contents are flushed and synced while staging, so what is left for the commit
itself is one rename per file in its own directory (a failure there, after another
file was renamed, is the one case this cannot undo).
"""

from __future__ import annotations

import contextlib
import os
import stat
from pathlib import Path
from types import TracebackType
from typing import IO, Any

from ggstab.errors import OutputError
from ggstab.output.io.atomic import atomic_open


class OutputSet:
    """Files written together, committed when the ``with`` block ends without error.

    ``open`` a file and write it (then :func:`stage` it), or ``write_text`` a whole one;
    nothing appears at any of the paths before the block ends, and if it ends with an
    exception nothing new appears at all.
    """

    def __init__(self) -> None:
        self._stack = contextlib.ExitStack()

    def __enter__(self) -> OutputSet:
        self._stack.__enter__()
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> bool:
        # Unwinding with an exception discards every temporary file; without one it
        # renames them all into place.
        return bool(self._stack.__exit__(kind, exc, tb))

    def open(self, path: str | Path, *, binary: bool = False) -> IO[Any]:
        """Open one file of the set; it appears at ``path`` only on commit.

        Parameters
        ----------
        path : str or Path
            Destination.
        binary : bool, optional
            Binary mode; otherwise UTF-8 text with no newline translation.

        Returns
        -------
        file object
        """
        return self._stack.enter_context(atomic_open(path, binary=binary))

    def write_text(self, path: str | Path, text: str) -> None:
        """Stage a whole text file of the set (written and synced now, renamed on commit).

        Parameters
        ----------
        path : str or Path
            Destination.
        text : str
            Content.
        """
        handle = self.open(path)
        try:
            handle.write(text)
            stage(handle)
        except OSError as exc:
            raise OutputError(f"{path}: write failed: {exc.strerror or exc}") from None


def stage(handle: IO[Any]) -> None:
    """Flush a staged file (and sync it when it is a regular file).

    Errors such as a full disk then show while the set can still be discarded, not
    during the renames of the commit.
    """
    handle.flush()
    fd = handle.fileno()
    if stat.S_ISREG(os.fstat(fd).st_mode):
        os.fsync(fd)
