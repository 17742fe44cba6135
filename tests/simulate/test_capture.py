"""Capture search: scan the whole range, then refine every transition.

Boundedness is not monotone in the initial angle, so a search that tries the ends of
[0°, 89°] and bisects between them can report "bounded up to 89°" for a body that
tumbles from 15°. The algorithm is checked against bounded sets given exactly
(several intervals, a narrow one, undecided runs), and on Psiaki's body, whose pitch
capture set is not an interval, against direct simulations of the reported ends.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from helpers import PSIAKI, cli, write

from ggstab.simulate.capture import (
    BOUNDED,
    MAX_ANGLE_DEG,
    NOT_BOUNDED,
    RESOLUTION_DEG,
    UNDECIDED,
    search,
)

# A bounded set of three intervals; the middle one is narrower than two scan steps.
INTERVALS = [(0.0, 14.03), (27.31, 28.77), (72.5, MAX_ANGLE_DEG)]


def _inside(a: np.ndarray) -> np.ndarray:
    hit = np.zeros(a.shape, dtype=bool)
    for lo, hi in INTERVALS:
        hit |= (a >= lo) & (a <= hi)
    return np.where(hit, BOUNDED, NOT_BOUNDED)


def test_every_interval_of_a_bounded_set_is_found_to_the_resolution() -> None:
    (c,) = search(1, lambda angles: [_inside(a) for a in angles])
    assert len(c.bounded_intervals_deg) == len(INTERVALS)
    for (lo, hi), (true_lo, true_hi) in zip(c.bounded_intervals_deg, INTERVALS, strict=True):
        # Each end is a bounded sample within the resolution inside the true end.
        assert true_lo <= lo <= true_lo + RESOLUTION_DEG
        assert true_hi - RESOLUTION_DEG <= hi <= true_hi
    # The first transition from 0°, not "bounded up to 89°" because 89° is bounded.
    assert c.bounded_deg == c.bounded_intervals_deg[0][1]
    assert c.unbounded_deg is not None
    assert 14.03 < c.unbounded_deg <= c.bounded_deg + RESOLUTION_DEG
    assert c.undecided_deg == ()


def test_a_transition_that_splits_inside_its_bracket_is_followed_in_each_part() -> None:
    # Not bounded on (29.9, 30.05) and [30.3, 40]: the scan sees one transition between
    # its points 29.67° and 30.57°; refining it finds three, each refined on its own.
    def trials(angles: list[np.ndarray]) -> list[np.ndarray]:
        def hole(a: np.ndarray) -> np.ndarray:
            return ((a > 29.9) & (a < 30.05)) | ((a >= 30.3) & (a <= 40.0))

        return [np.where(hole(a), NOT_BOUNDED, BOUNDED) for a in angles]

    (c,) = search(1, trials)
    (lo0, hi0), (lo1, hi1), (lo2, hi2) = c.bounded_intervals_deg
    assert lo0 == 0.0 and 29.9 - RESOLUTION_DEG <= hi0 <= 29.9
    assert 30.05 <= lo1 <= 30.05 + RESOLUTION_DEG and 30.3 - RESOLUTION_DEG <= hi1 < 30.3
    assert 40.0 < lo2 <= 40.0 + RESOLUTION_DEG and hi2 == MAX_ANGLE_DEG
    assert c.unbounded_deg is not None and 29.9 < c.unbounded_deg < 30.05


def test_searches_run_together_but_do_not_mix() -> None:
    calls: list[int] = []

    def trials(angles: list[np.ndarray]) -> list[np.ndarray]:
        calls.append(len(angles))
        return [_inside(angles[0]), np.full(angles[1].size, BOUNDED)]

    a, b = search(2, trials)
    assert len(a.bounded_intervals_deg) == 3
    assert b.bounded_intervals_deg == ((0.0, MAX_ANGLE_DEG),) and b.unbounded_deg is None
    assert set(calls) == {2}  # one call per round with both searches


def test_an_undecided_run_is_no_verdict() -> None:
    # The step budget stopped the runs from 40° on: not bounded, not tumbling either.
    def trials(angles: list[np.ndarray]) -> list[np.ndarray]:
        return [np.where(a >= 40.0, UNDECIDED, BOUNDED) for a in angles]

    (c,) = search(1, trials)
    assert c.bounded_deg is not None and 40.0 - RESOLUTION_DEG <= c.bounded_deg < 40.0
    assert c.unbounded_deg is None  # not "not bounded from 40°"
    assert c.undecided_deg and min(c.undecided_deg) >= 40.0
    assert c.bounded_intervals_deg == ((0.0, c.bounded_deg),)


def _bounded_from(capsys: pytest.CaptureFixture[str], path: Path, pitch: float) -> bool:
    r = cli(capsys, "simulate", path, "--angles-deg", "1", repr(pitch), "1", "-f", "json")
    result = json.loads(r.out)["results"][0]
    assert result["motion"] in ("bounded", "growing", "tumbling"), result
    return bool(result["bounded"])


@pytest.mark.slow
def test_psiaki_pitch_capture_is_not_an_interval(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # Psiaki's body tumbles from about 15° of pitch (a combination resonance of its
    # roll-yaw and pitch frequencies: docs/commands/simulate.md, Capture) and is bounded
    # again at 89°: trying 0° and 89° first and stopping said "bounded up to 89°".
    path = write(tmp_path, "psiaki.toml", PSIAKI)
    r = cli(capsys, "simulate", path, "--capture", "pitch", "-f", "json")
    (c,) = json.loads(r.out)["results"][0]["capture"]
    assert c["axis"] == "pitch"
    assert 10.0 < c["bounded_deg"] < 20.0
    assert 0.0 < c["unbounded_deg"] - c["bounded_deg"] <= RESOLUTION_DEG + 1e-9
    intervals = c["bounded_intervals_deg"]
    assert len(intervals) >= 2
    assert intervals[0] == [0.0, c["bounded_deg"]]
    assert intervals[-1][1] == MAX_ANGLE_DEG  # bounded again at 89°
    assert c["undecided_deg"] == []
    # The reported ends against direct runs from them.
    assert _bounded_from(capsys, path, c["bounded_deg"])
    assert not _bounded_from(capsys, path, c["unbounded_deg"])
    assert _bounded_from(capsys, path, MAX_ANGLE_DEG)
    lo, hi = intervals[1]
    assert _bounded_from(capsys, path, lo) and _bounded_from(capsys, path, hi)
    assert math.isfinite(lo) and lo > c["unbounded_deg"]


def test_the_table_gives_the_bounded_set_beside_the_first_transition() -> None:
    from rich.console import Console

    from ggstab.output.simulate.simulation_report import render_capture
    from ggstab.simulate.capture import Capture

    console = Console(record=True, width=200)
    found = [
        Capture("pitch", 13.98, 14.08, 196, ((0.0, 13.98), (16.38, 16.38), (26.97, 89.0))),
        Capture("roll", 40.0, None, 120, ((0.0, 40.0),), (40.1, 41.0)),
    ]
    render_capture(found, console)
    text = console.export_text()
    assert "0–13.98, 16.38, 26.97–89" in text
    assert "not decided (step budget)" in text and "40.1°" in text
