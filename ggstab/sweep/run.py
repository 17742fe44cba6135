"""Run a sweep chunk by chunk: generate cases, evaluate, summarize, stream rows out."""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

import numpy as np

from ggstab.sweep.evaluate import evaluate
from ggstab.sweep.sampling import case_values
from ggstab.sweep.spec import SweepSpec
from ggstab.sweep.summary import Summary

#: Cases evaluated per chunk unless --chunk-size says otherwise; memory grows
#: with the chunk (about 2 kB per case at peak), never with the case count.
DEFAULT_CHUNK = 100_000


class RowSink(Protocol):
    """Receives each chunk's rows."""

    def write(
        self, start: int, values: dict[str, np.ndarray], cols: dict[str, np.ndarray]
    ) -> None:
        """Write the rows of cases ``start, start + 1, ...``."""


def run_sweep(
    spec: SweepSpec,
    chunk_size: int = DEFAULT_CHUNK,
    sink: RowSink | None = None,
    progress: Callable[[int], None] | None = None,
) -> Summary:
    """Evaluate every case of a sweep.

    Parameters
    ----------
    spec : SweepSpec
    chunk_size : int, optional
        Cases per chunk (results do not depend on it).
    sink : RowSink, optional
        Where rows go.
    progress : callable, optional
        Called with the number of cases done after each chunk.

    Returns
    -------
    Summary
        With crossings of a one-dimensional sweep located by bisection.
    """
    summary = Summary(spec)
    n = spec.n_cases
    for start in range(0, n, chunk_size):
        stop = min(start + chunk_size, n)
        values = case_values(spec, start, stop)
        cols = evaluate(spec, values)
        summary.add(start, values, cols)
        if sink is not None:
            sink.write(start, values, cols)
        if progress is not None:
            progress(stop - start)

    def value_at(i: int) -> dict[str, float]:
        return {k: float(v[0]) for k, v in case_values(spec, i, i + 1).items()}

    def region_at(point: dict[str, float]) -> int:
        cols = evaluate(spec, {k: np.array([v]) for k, v in point.items()})
        return int(cols["region_code"][0])

    summary.locate(value_at, region_at)
    return summary
