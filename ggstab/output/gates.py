"""Requirements a CI run adds to check's verdicts: a minimum margin, a baseline."""

from __future__ import annotations

from collections.abc import Sequence

from rich.console import Console

from ggstab.output.baseline import CheckComparison, change_lines
from ggstab.output.records import Record
from ggstab.output.text import rich_text


def with_min_margin(records: Sequence[Record], minimum: float) -> list[Record]:
    """Return copies of check records judged against a minimum stability margin.

    Each copy gains ``min_margin`` (the minimum) and ``below_min_margin``: true for a
    stable body whose margin is below the minimum, false for one at or above it, None
    for a body that is not stable (it fails already) or could not be read.

    Parameters
    ----------
    records : sequence of dict
        Check records.
    minimum : float
        The smallest margin accepted (a distance in the (k_Y, k_R) plane).

    Returns
    -------
    list of dict

    Examples
    --------
    >>> [r["below_min_margin"] for r in with_min_margin(
    ...     [{"error": None, "stable": True, "margin": 0.02},
    ...      {"error": None, "stable": False, "margin": -0.1}], 0.05)]
    [True, None]
    """
    out = []
    for r in records:
        below = None
        if r.get("error") is None and r.get("stable") and r.get("margin") is not None:
            below = bool(r["margin"] < minimum)
        out.append({**r, "min_margin": minimum, "below_min_margin": below})
    return out


def failed(records: Sequence[Record]) -> bool:
    """Whether a stable body failed a requirement: a low margin or a worse baseline."""
    return any(
        r.get("below_min_margin") or (r.get("baseline") or {}).get("failures") for r in records
    )


def render_gates(
    records: Sequence[Record], comparison: CheckComparison | None, console: Console
) -> None:
    """Print, after the reports, the margins below the minimum and the baseline changes."""
    for r in records:
        if r.get("below_min_margin"):
            name = r["source"] if r.get("name") is None else f"{r['name']} ({r['source']})"
            console.print(
                rich_text(
                    f"FAILED: {name}: the margin {r['margin']:.4g} is below the required "
                    f"{r['min_margin']:g}",
                    "bold red",
                ),
                soft_wrap=True,
            )
    if comparison is None:
        return
    lines = change_lines(comparison)
    console.print(
        rich_text(f"Since the baseline {comparison.path}:", "bold")
        if lines
        else rich_text(f"No change since the baseline {comparison.path}.", "bold"),
        soft_wrap=True,
    )
    for line in lines:
        console.print(rich_text(f"  {line}"), soft_wrap=True)
    for failure in comparison.failures:
        console.print(rich_text(f"FAILED: {failure}", "bold red"), soft_wrap=True)
