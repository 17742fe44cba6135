"""Run a sweep chunk by chunk: generate cases, evaluate, simulate, summarize, stream rows out."""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

import numpy as np

from ggstab.errors import UsageError
from ggstab.sweep.evaluate import evaluate
from ggstab.sweep.sampling import case_values
from ggstab.sweep.simulation import simulate_chunk
from ggstab.sweep.spec import SweepSpec
from ggstab.sweep.summary import Summary

#: Cases evaluated per chunk unless --chunk-size says otherwise; memory grows
#: with the chunk (about 2 kB per case at peak), never with the case count.
DEFAULT_CHUNK = 100_000


def chunk_cases(spec: SweepSpec, requested: int | None = None) -> int:
    """Return the cases per chunk: ``requested``, or the default for this spec.

    A simulated chunk keeps every sample of every case (about 280 bytes each), so its
    cases times the samples per case may not exceed
    :data:`~ggstab.simulate.run.MAX_SAMPLE_POINTS`: the default is as many cases as
    fit (at most :data:`DEFAULT_CHUNK`), and a larger request is refused before
    anything is allocated.

    Raises
    ------
    UsageError
        For a simulated chunk larger than that.
    """
    if requested is not None and requested < 1:
        raise UsageError(f"chunk size {requested}: expected at least 1 case")
    if spec.simulation is None:
        return DEFAULT_CHUNK if requested is None else requested
    from ggstab.simulate.run import MAX_SAMPLE_POINTS

    samples = spec.simulation.n_samples
    most = max(1, MAX_SAMPLE_POINTS // samples)
    default = min(DEFAULT_CHUNK, most)
    if requested is None:
        return default
    if requested > most:
        raise UsageError(
            f"--chunk-size {requested}: a simulated chunk keeps all {samples} samples of "
            f"each case (about 280 bytes each), and {requested} cases would be "
            f"{requested * samples} samples, more than {MAX_SAMPLE_POINTS}; use "
            f"--chunk-size {most} or less (without it, chunks of {default})"
        )
    return requested


class RowSink(Protocol):
    """Receives each chunk's rows."""

    def write(
        self, start: int, values: dict[str, np.ndarray], cols: dict[str, np.ndarray]
    ) -> None:
        """Write the rows of cases ``start, start + 1, ...``."""


def run_sweep(
    spec: SweepSpec,
    chunk_size: int | None = None,
    sink: RowSink | None = None,
    progress: Callable[[float], None] | None = None,
) -> Summary:
    """Evaluate (and, with a ``[simulation]``, simulate) every case of a sweep.

    Parameters
    ----------
    spec : SweepSpec
    chunk_size : int, optional
        Cases per chunk (results do not depend on it); default and limit from
        :func:`chunk_cases`.
    sink : RowSink, optional
        Where rows go.
    progress : callable, optional
        Called with the number of cases done since the last call: after each chunk,
        and during a chunk's simulation as it proceeds.

    Returns
    -------
    Summary
        With crossings of a one-dimensional sweep located by bisection (on the
        linear verdict: nothing is simulated while bisecting).

    Raises
    ------
    UsageError
        From :func:`chunk_cases`.
    """
    chunk_size = chunk_cases(spec, chunk_size)
    summary = Summary(spec)
    n = spec.n_cases
    for start in range(0, n, chunk_size):
        stop = min(start + chunk_size, n)
        values = case_values(spec, start, stop)
        cols = evaluate(spec, values)
        reported = _Reported(stop - start, progress)
        if spec.simulation is not None:
            cols.update(simulate_chunk(spec, values, cols, reported.fraction))
        summary.add(start, values, cols)
        if sink is not None:
            sink.write(start, values, cols)
        reported.fraction(1.0)

    def value_at(i: int) -> dict[str, float]:
        return {k: float(v[0]) for k, v in case_values(spec, i, i + 1).items()}

    def region_at(point: dict[str, float]) -> int:
        cols = evaluate(spec, {k: np.array([v]) for k, v in point.items()})
        return int(cols[summary.code_column][0])

    summary.locate(value_at, region_at)
    return summary


class _Reported:
    """Turns a chunk's fraction done into increments of cases for a progress callback."""

    def __init__(self, cases: int, progress: Callable[[float], None] | None) -> None:
        self.cases = cases
        self.progress = progress
        self.done = 0.0

    def fraction(self, fraction: float) -> None:
        if self.progress is None:
            return
        now = min(max(fraction, 0.0), 1.0) * self.cases
        if now > self.done:
            self.progress(now - self.done)
            self.done = now
