"""Compiled kernels (numba): where their machine code is cached, and how many threads run them.

The simulation's hot loop (a right-hand side called 12 times a step, a few hundred thousand
steps a run) costs numpy's per-call overhead many times over its arithmetic, so it is
compiled with numba (``nopython``, no ``fastmath``: IEEE arithmetic in the written order,
so a compiled function computes what its Python source says, bit for bit).

Compiling takes seconds; numba caches the machine code on disk. Numba would put that
cache in the package's own ``__pycache__`` (inside the install) when it is writable; here
it goes to the user's cache folder instead, never into the install or the working
directory: ``$NUMBA_CACHE_DIR`` if the user set it, else ``$XDG_CACHE_HOME/ggstab/numba``
(``~/.cache/ggstab/numba``). Numba keys a cached function by its own source file only, not
by the files of the functions it calls or of the kernel it was specialized for; so the
folder is named after a digest of every source file that compiled code here can reach
(the packages ``ggstab.numerics`` and ``ggstab.core``) and of the kernel's own file: a
change to any of them compiles afresh instead of loading stale code. If the folder cannot
be written, nothing is cached (compiling in every process) and nothing is written
elsewhere.

:func:`specialize` builds one compiled function per right-hand side from a template
whose ``rhs`` is a global, because numba can cache neither a function that receives a
compiled function as an argument nor a closure over one.
"""

from __future__ import annotations

import functools
import hashlib
import os
import types
from collections.abc import Callable
from pathlib import Path
from typing import Any, Final, TypeVar

import numba

F = TypeVar("F", bound=Callable[..., Any])

_PACKAGE: Final = Path(__file__).resolve().parent.parent  # ggstab/
#: The packages whose source compiled code can reach (jitted functions live only there).
_COMPILED_PACKAGES: Final = ("numerics", "core")


@functools.cache
def _sources_digest() -> str:
    digest = hashlib.sha256(numba.__version__.encode())
    for package in _COMPILED_PACKAGES:
        for path in sorted((_PACKAGE / package).rglob("*.py")):
            digest.update(path.relative_to(_PACKAGE).as_posix().encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()


def _base_folder() -> Path:
    explicit = os.environ.get("NUMBA_CACHE_DIR")
    if explicit:
        return Path(explicit)
    xdg = os.environ.get("XDG_CACHE_HOME")
    root = Path(xdg) if xdg and Path(xdg).is_absolute() else Path.home() / ".cache"
    return root / "ggstab" / "numba"


@functools.cache
def _folder(extra_sources: tuple[str, ...]) -> str | None:
    """Return the cache folder for code reaching ``extra_sources`` too, or None if unwritable."""
    digest = hashlib.sha256(_sources_digest().encode())
    for source in extra_sources:
        try:
            digest.update(Path(source).read_bytes())
        except OSError:
            return None
    folder = _base_folder() / digest.hexdigest()[:20]
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / f".probe-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError:
        return None
    return str(folder)


def _locked(method: Callable[..., Any], lock: Path) -> Callable[..., Any]:
    """Return ``method`` run under an exclusive lock on the file ``lock`` (POSIX ``flock``)."""
    try:
        import fcntl
    except ImportError:  # not POSIX: as numba itself
        return method

    @functools.wraps(method)
    def run(*args: Any, **kwargs: Any) -> Any:
        with open(lock, "ab") as handle:
            fcntl.flock(handle, fcntl.LOCK_EX)
            try:
                return method(*args, **kwargs)
            finally:
                fcntl.flock(handle, fcntl.LOCK_UN)

    return run


def _compile(function: F, extra_sources: tuple[str, ...]) -> F:
    folder = _folder(extra_sources)
    options: dict[str, Any] = {"nogil": True, "error_model": "numpy"}
    if folder is None:
        return numba.njit(**options)(function)  # type: ignore[no-any-return]
    # Numba's cache locator reads CACHE_DIR when the function is decorated, once.
    config: Any = numba.config
    saved = config.CACHE_DIR
    config.CACHE_DIR = folder
    try:
        dispatcher = numba.njit(cache=True, **options)(function)
    finally:
        config.CACHE_DIR = saved
    # Numba's cache index of a function lists its compiled signatures, each with a data
    # file numbered in the order saved; saving reads the index, adds an entry and writes
    # it back. Two processes saving two signatures of one function at once (pytest's
    # workers, two sweeps) can then leave an index naming the other's data file, and a
    # later process loads the wrong machine code. Saving and loading under one lock per
    # folder makes each read-modify-write whole.
    cache_file = getattr(getattr(dispatcher, "_cache", None), "_cache_file", None)
    if cache_file is not None:
        lock = Path(folder) / ".lock"
        for name in ("save", "load"):
            setattr(cache_file, name, _locked(getattr(cache_file, name), lock))
    return dispatcher  # type: ignore[no-any-return]


def kernel(function: F) -> F:
    """Compile ``function`` (nopython, releasing the GIL), caching its code as described above.

    ``error_model="numpy"``: a division by zero gives inf or NaN as in numpy, never an
    exception, so a failing case is data (the integrator's status), as in the numpy code.
    """
    return _compile(function, ())


def specialize(template: F, name: str, **globals_: Any) -> F:
    """Compile a copy of ``template`` whose globals ``globals_`` are bound (e.g. its ``rhs``).

    ``name`` distinguishes the copies in the cache (say, the module and name of the
    kernel bound); the source of every bound function's module enters the cache key.
    """
    namespace = dict(template.__globals__)
    namespace.update(globals_)
    copy: Any = types.FunctionType(template.__code__, namespace, template.__name__)
    copy.__qualname__ = f"{template.__qualname__}[{name}]"
    copy.__defaults__ = template.__defaults__
    extra = [
        getattr(value, "py_func", value).__code__.co_filename
        for value in globals_.values()
        if hasattr(getattr(value, "py_func", value), "__code__")
    ]
    compiled: F = _compile(copy, tuple(sorted(set(extra))))
    return compiled


#: ``$GGSTAB_THREADS`` is capped at this many threads per usable core (a typo of 100000
#: must not start a thread per case).
MAX_THREADS_PER_CORE = 4


def _cores() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def threads() -> int:
    """Return how many threads compiled batches use: ``$GGSTAB_THREADS``, else the usable cores.

    A value that is not a positive whole number of at most nine digits is ignored; one above
    :data:`MAX_THREADS_PER_CORE` threads per usable core is capped there.
    """
    cores = _cores()
    explicit = os.environ.get("GGSTAB_THREADS", "").strip()
    if explicit.isascii() and explicit.isdigit() and len(explicit) <= 9 and int(explicit) > 0:
        return min(int(explicit), MAX_THREADS_PER_CORE * cores)
    return cores
