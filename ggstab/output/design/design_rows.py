"""Every sampled candidate of a design search as CSV, one row each.

The columns are :attr:`~ggstab.design.result.DesignResult.candidates` in their order
(the variables by path, the objectives by name, ``slack_<requirement>`` per
requirement, ``feasible`` and ``on_front``) after a ``candidate`` index; numbers at
full precision and NaN as an empty cell, as the sweep's rows are written
(:class:`~ggstab.output.io.rows.CsvRows`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ggstab.design.result import DesignResult
from ggstab.output.io.atomic import TextSink
from ggstab.output.io.rows import CsvRows


def candidate_table(result: DesignResult) -> dict[str, Any]:
    """Return the candidates as equal-length columns, ``candidate`` (0, 1, ...) first."""
    columns = result.candidates
    n = len(next(iter(columns.values()))) if columns else 0
    return {"candidate": np.arange(n), **{k: np.asarray(v) for k, v in columns.items()}}


def write_candidates(result: DesignResult, handle: TextSink) -> None:
    """Write every candidate as CSV (a header line, then one row per candidate).

    Parameters
    ----------
    result : DesignResult
    handle : text file
        Opened with ``newline=""``.
    """
    CsvRows(handle).write_table(candidate_table(result))
