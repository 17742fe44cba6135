"""Where a sweep's numbers came from: what was run, by which ggstab, in which chunks, where.

The digest is of the validated sweep as run (parameters, base spacecraft and orbit,
requirement, simulation settings), not of the file's bytes: comments, layout, file
paths and names (labels for reports, defaulting to the file's name) do not change it;
a changed number does, and so does a requirement set on the command line.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
from dataclasses import dataclass
from enum import Enum
from typing import Any

import numpy as np

from ggstab.sweep.spec import SweepSpec


@dataclass(frozen=True)
class Provenance:
    """How a sweep was run (the JSON summary's ``provenance``).

    Attributes
    ----------
    spec_sha256 : str
        :func:`spec_digest` of the sweep as run.
    seed : int or None
        The Monte Carlo seed (None for grid and zip sweeps).
    version : str
        ggstab's version.
    cases_per_chunk : int
        Chunk size (rows do not depend on it).
    chunks : int
        Chunks run.
    scheduler : str
        ``serial``, ``local:N`` or the address of the Dask scheduler.
    workers : int
        Worker processes (1 when serial).
    only : int or None
        The one case run, when the sweep was restricted to it.
    """

    spec_sha256: str
    seed: int | None
    version: str
    cases_per_chunk: int
    chunks: int
    scheduler: str
    workers: int
    only: int | None = None


#: Fields that say where a file was or what to call a thing, not what is computed.
_LABELS = frozenset({"source", "name"})


def spec_digest(spec: SweepSpec) -> str:
    """Return the SHA-256 (hex) of a sweep's content, independent of file paths and names.

    Floats enter by their exact bits (``float.hex``), arrays by dtype, shape and
    bytes, so two specs share a digest exactly when they run the same cases.

    Parameters
    ----------
    spec : SweepSpec

    Returns
    -------
    str
        64 hex digits.
    """
    h = hashlib.sha256()
    _feed(h, spec)
    return h.hexdigest()


def _feed(h: Any, obj: Any) -> None:
    """Feed an unambiguous, type-tagged encoding of ``obj`` to the hash."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        h.update(f"<{type(obj).__name__}".encode())
        for f in dataclasses.fields(obj):
            if f.name in _LABELS:
                continue
            h.update(f"|{f.name}=".encode())
            _feed(h, getattr(obj, f.name))
        h.update(b">")
    elif isinstance(obj, np.ndarray):
        h.update(f"a{obj.dtype.str}{obj.shape}".encode())
        h.update(np.ascontiguousarray(obj).tobytes())
    elif isinstance(obj, bool | None):
        h.update(f"b{obj}".encode())
    elif isinstance(obj, Enum):
        h.update(f"e{type(obj).__name__}.{obj.name}".encode())
    elif isinstance(obj, int):
        h.update(f"i{obj};".encode())
    elif isinstance(obj, float):
        h.update(f"f{obj.hex() if math.isfinite(obj) else repr(obj)};".encode())
    elif isinstance(obj, str):
        data = obj.encode("utf-8", "surrogatepass")
        h.update(f"s{len(data)}:".encode() + data)
    elif isinstance(obj, tuple | list):
        h.update(f"t{len(obj)}(".encode())
        for item in obj:
            _feed(h, item)
        h.update(b")")
    elif isinstance(obj, set | frozenset):
        # Sorted: a set's order follows str hashing, which differs from run to run.
        h.update(f"u{len(obj)}(".encode())
        for item in sorted(obj, key=repr):
            _feed(h, item)
        h.update(b")")
    elif isinstance(obj, dict):
        h.update(f"d{len(obj)}(".encode())
        for key in sorted(obj, key=repr):
            _feed(h, key)
            _feed(h, obj[key])
        h.update(b")")
    else:  # a type added to the spec later: its repr, tagged with its name
        h.update(f"r{type(obj).__name__}:{obj!r};".encode())
