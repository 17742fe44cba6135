"""One chunk of a sweep, start to finish: the unit of work, wherever it runs.

:func:`run_chunk` is the one code path that evaluates cases: the serial run calls
it in this process, a Dask cluster calls it on its workers. It draws the chunk's
values (a function of the spec and the case indices only, see
:mod:`ggstab.sweep.sampling`), evaluates and simulates them, and folds them into a
:class:`~ggstab.sweep.summary.Summary` of the chunk, so the reduction happens where
the cases were computed; the rows come back only when someone writes them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ggstab.sweep.evaluate import evaluate
from ggstab.sweep.sampling import case_values
from ggstab.sweep.simulation import simulate_chunk
from ggstab.sweep.spec import SweepSpec
from ggstab.sweep.summary import Summary


@dataclass
class ChunkResult:
    """What one chunk sends back.

    Attributes
    ----------
    start, stop : int
        Its cases are ``start`` to ``stop - 1``.
    summary : Summary
        Its cases' statistics (merged in case order by the caller).
    values, cols : dict of ndarray or None
        Parameter values and result columns, when rows were asked for.
    """

    start: int
    stop: int
    summary: Summary
    values: dict[str, np.ndarray] | None = None
    cols: dict[str, np.ndarray] | None = None


class CaseFailed(Exception):
    """A case whose evaluation raised: a bug in ggstab, reported with what reproduces it.

    Not a :class:`~ggstab.errors.GgstabError`: no input should make a case fail, so
    the command line reports it as an internal error, naming the case.

    Parameters
    ----------
    case : int
        Its global index (rows' ``case`` column).
    values : dict
        Its parameter values, in the spec's units.
    cause : str
        The exception raised, as ``Type: message``.
    """

    def __init__(self, case: int, values: dict[str, float], cause: str) -> None:
        super().__init__(case, values, cause)  # args rebuild it when unpickled
        self.case = case
        self.values = values
        self.cause = cause
        #: How to rerun the case alone, filled in by whoever knows (the CLI).
        self.rerun: str | None = None

    def __str__(self) -> str:
        inputs = ", ".join(f"{k} = {v!r}" for k, v in self.values.items())
        text = f"case {self.case} ({inputs}) failed: {self.cause}"
        return text if self.rerun is None else f"{text}; rerun it alone with {self.rerun}"


def compute(
    spec: SweepSpec, start: int, stop: int, progress: Callable[[float], None] | None = None
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Return the values and columns of cases ``start`` to ``stop - 1``.

    Parameters
    ----------
    spec : SweepSpec
    start, stop : int
        Case indices.
    progress : callable, optional
        Called with the fraction of the chunk's simulation done.

    Returns
    -------
    (dict, dict)
        Parameter path -> values, and column name -> values.
    """
    values = case_values(spec, start, stop)
    cols = evaluate(spec, values)
    if spec.simulation is not None:
        # The simulation assesses the chunk again for its inputs: a fraction of the
        # cost of integrating it.
        cols.update(simulate_chunk(spec, values, cols, progress))
    return values, cols


def run_chunk(
    spec: SweepSpec,
    start: int,
    stop: int,
    rows: bool,
    progress: Callable[[float], None] | None = None,
) -> ChunkResult:
    """Evaluate (and simulate) one chunk and summarize it.

    Parameters
    ----------
    spec : SweepSpec
    start, stop : int
        Case indices.
    rows : bool
        Whether to send the values and columns back (for writing rows).
    progress : callable, optional
        Called with the fraction of the chunk done (in-process runs only).

    Returns
    -------
    ChunkResult

    Raises
    ------
    CaseFailed
        When evaluation raised: the first case that raises on its own is found (by
        halving the chunk) and named. A :class:`MemoryError` passes unchanged (the
        chunk was too large, not a case wrong).
    """
    try:
        values, cols = compute(spec, start, stop, progress)
    except (MemoryError, KeyboardInterrupt):
        raise
    except Exception as exc:
        raise failed_case(spec, start, stop, exc) from exc
    summary = Summary(spec)
    summary.add(start, values, cols)
    if not rows:
        return ChunkResult(start, stop, summary)
    return ChunkResult(start, stop, summary, values, cols)


def failed_case(spec: SweepSpec, start: int, stop: int, exc: Exception) -> CaseFailed:
    """Return the report of the first case of ``start:stop`` that fails on its own.

    Cases are independent, so a failing chunk holds a failing case: halving finds it
    in about log2(chunk) evaluations. If no part fails alone (the chunk failed as a
    whole), its first case is named, with the chunk's error.
    """
    cause = f"{type(exc).__name__}: {exc}"
    lo, hi = start, stop
    while hi - lo > 1:
        mid = (lo + hi) // 2
        for a, b in ((lo, mid), (mid, hi)):
            try:
                compute(spec, a, b)
            except (MemoryError, KeyboardInterrupt):
                raise
            except Exception as inner:
                lo, hi, cause = a, b, f"{type(inner).__name__}: {inner}"
                break
        else:
            break
    values = {k: float(v[0]) for k, v in case_values(spec, lo, lo + 1).items()}
    return CaseFailed(lo, values, cause)
