"""Capture search: scan the whole range, then refine every transition of either set.

Neither the starts that end librating upright nor those that end held form an interval
in general, so a search that tries the ends of [0°, 180°] and bisects between them can
report a wrong edge. The algorithm is checked against sets given exactly (several
intervals, a narrow one, undecided runs, two sets at once), and on Psiaki's body against
a separately written integrator (tests/attitude_oracle.py: scipy's DOP853 on the
direction cosines and Euler's equations) at angles each side of the reported edge.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import pytest
from attitude_oracle import cosines
from helpers import PSIAKI, cli, write

from ggstab.core.motion.pointing import Motion
from ggstab.simulate.capture import (
    HELD,
    LIBRATING_UPRIGHT,
    MAX_ANGLE_DEG,
    NOT_HELD,
    RESOLUTION_DEG,
    UNDECIDED,
    Trials,
    category,
    outcome,
    search,
)

# A set of three intervals; the middle one is narrower than two scan steps.
INTERVALS = [(0.0, 14.03), (27.31, 28.77), (172.5, MAX_ANGLE_DEG)]


def _trials(motion_of: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]) -> Trials:
    """Return trials whose outcome at each angle is ``motion_of(angles)``."""

    def trials(angles: Sequence[np.ndarray]) -> list[np.ndarray]:
        return [outcome(*motion_of(a)) for a in angles]

    return trials


def _inside(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    hit = np.zeros(a.shape, dtype=bool)
    for lo, hi in INTERVALS:
        hit |= (a >= lo) & (a <= hi)
    return np.where(hit, Motion.LIBRATING, Motion.TUMBLING), np.ones(a.shape, dtype=bool)


def test_outcomes_fall_in_the_categories_the_refinement_follows() -> None:
    motion = np.array([0, 0, 1, 1, 2, 3, 4, 4])
    upright = np.array([1, 0, 1, 0, 1, 1, 1, 0], dtype=bool)
    kinds = category(outcome(motion, upright))
    assert kinds.tolist() == [
        LIBRATING_UPRIGHT,  # librating, upright
        HELD,  # librating about an inverted equilibrium: held, not upright
        HELD,  # yaw-free: held
        HELD,
        NOT_HELD,  # flipped
        NOT_HELD,  # tumbling
        UNDECIDED,
        UNDECIDED,
    ]


def test_every_interval_of_a_set_is_found_to_the_resolution() -> None:
    (c,) = search(1, _trials(_inside))
    for found in (c.librating, c.held):  # librating upright everywhere it is held
        assert len(found.intervals_deg) == len(INTERVALS)
        for (lo, hi), (true_lo, true_hi) in zip(found.intervals_deg, INTERVALS, strict=True):
            # Each end is a sample in the set within the resolution inside the true end.
            assert true_lo <= lo <= true_lo + RESOLUTION_DEG
            assert true_hi - RESOLUTION_DEG <= hi <= true_hi
        # The first transition from 0°, not "up to 180°" because 180° is in the set.
        assert found.up_to_deg == found.intervals_deg[0][1]
        assert found.beyond_deg is not None and found.beyond_motion == "tumbling"
        assert 14.03 < found.beyond_deg <= found.up_to_deg + RESOLUTION_DEG
    assert c.undecided_deg == ()


def test_the_two_sets_are_searched_at_once_and_differ() -> None:
    # Librating upright to 20°, yaw-free (held) to 35°, flipped beyond; librating about
    # the inverted equilibrium from 150° (held, not upright).
    def motion_of(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        motion = np.select(
            [a <= 20.0, a <= 35.0, a < 150.0],
            [Motion.LIBRATING, Motion.YAW_FREE, Motion.FLIPPED],
            Motion.LIBRATING,
        )
        return motion, a < 30.0  # from 30° on it ends with the yaw axis down

    (c,) = search(1, _trials(motion_of))
    assert c.librating.up_to_deg is not None and c.librating.up_to_deg >= 20.0 - RESOLUTION_DEG
    assert c.librating.beyond_motion == "yaw-free"
    assert c.librating.intervals_deg == ((0.0, c.librating.up_to_deg),)
    assert c.held.up_to_deg is not None and 35.0 - RESOLUTION_DEG <= c.held.up_to_deg <= 35.0
    assert c.held.beyond_motion == "flipped (inverted)"  # it ended with the yaw axis down
    (lo0, hi0), (lo1, hi1) = c.held.intervals_deg
    assert (lo0, hi0) == (0.0, c.held.up_to_deg)
    assert 150.0 <= lo1 <= 150.0 + RESOLUTION_DEG and hi1 == MAX_ANGLE_DEG


def test_a_transition_that_splits_inside_its_bracket_is_followed_in_each_part() -> None:
    # Not held on (29.4, 29.55) and [29.8, 40]: the scan sees one transition between its
    # points 29° and 30°; refining it finds three, each refined on its own.
    def motion_of(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        hole = ((a > 29.4) & (a < 29.55)) | ((a >= 29.8) & (a <= 40.0))
        return np.where(hole, Motion.TUMBLING, Motion.LIBRATING), np.ones(a.shape, dtype=bool)

    (c,) = search(1, _trials(motion_of))
    (lo0, hi0), (lo1, hi1), (lo2, hi2) = c.held.intervals_deg
    assert lo0 == 0.0 and 29.4 - RESOLUTION_DEG <= hi0 <= 29.4
    assert 29.55 <= lo1 <= 29.55 + RESOLUTION_DEG and 29.8 - RESOLUTION_DEG <= hi1 < 29.8
    assert 40.0 < lo2 <= 40.0 + RESOLUTION_DEG and hi2 == MAX_ANGLE_DEG
    assert c.held.beyond_deg is not None and 29.4 < c.held.beyond_deg < 29.55


def test_searches_run_together_but_do_not_mix() -> None:
    calls: list[int] = []

    def trials(angles: Sequence[np.ndarray]) -> list[np.ndarray]:
        calls.append(len(angles))
        motion, upright = _inside(angles[0])
        return [outcome(motion, upright), outcome(np.zeros(angles[1].size), True)]

    a, b = search(2, trials)
    assert len(a.held.intervals_deg) == 3
    assert b.held.intervals_deg == ((0.0, MAX_ANGLE_DEG),) and b.held.beyond_deg is None
    assert set(calls) == {2}  # one call per round with both searches


def test_an_undecided_run_is_no_verdict() -> None:
    # The step budget stopped the runs from 40° on: not held, not tumbling either.
    def motion_of(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.where(a >= 40.0, Motion.UNDECIDED, Motion.LIBRATING), np.ones(a.shape, bool)

    (c,) = search(1, _trials(motion_of))
    up_to = c.librating.up_to_deg
    assert up_to is not None and 40.0 - RESOLUTION_DEG <= up_to < 40.0
    assert c.librating.beyond_deg is None  # not "not librating from 40°"
    assert c.undecided_deg and min(c.undecided_deg) >= 40.0
    assert c.librating.intervals_deg == ((0.0, up_to),)


def test_nothing_in_a_set_from_zero() -> None:
    def motion_of(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.full(a.shape, Motion.YAW_FREE), np.ones(a.shape, dtype=bool)

    (c,) = search(1, _trials(motion_of))
    assert c.librating.up_to_deg is None and c.librating.intervals_deg == ()
    assert (c.librating.beyond_deg, c.librating.beyond_motion) == (0.0, "yaw-free")
    assert c.held.intervals_deg == ((0.0, MAX_ANGLE_DEG),)


# --- against a separately written integrator -------------------------------------------


def _lowest_cosines(roll: float) -> np.ndarray:
    """Smallest C11, C22, C33 over 5 orbits (100 samples each) from 1° yaw and pitch."""
    c = cosines((95.0, 110.0, 20.0), (1.0, 1.0, roll), orbits=5.0, samples_per_orbit=100)
    return np.array([c[0, 0].min(), c[1, 1].min(), c[2, 2].min()])


@pytest.mark.slow
def test_psiaki_roll_capture_edge_against_an_independent_integrator(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # Psiaki's body (95, 110, 20) from 1° yaw and pitch: a large roll libration pumps
    # yaw until the horizontal axes leave their hemispheres (yaw-free), the yaw axis held.
    path = write(tmp_path, "psiaki.toml", PSIAKI)
    r = cli(capsys, "simulate", path, "--capture", "roll", "--orbits", "5", "-f", "json")
    (c,) = json.loads(r.out)["results"][0]["capture"]
    lib, held = c["librating_upright"], c["held"]
    edge, beyond = lib["up_to_deg"], lib["beyond_deg"]
    assert 10.0 < edge < 30.0 and 0.0 < beyond - edge <= RESOLUTION_DEG + 1e-9
    assert lib["intervals_deg"][0] == [0.0, edge] and lib["beyond_motion"] == "yaw-free"
    assert held["intervals_deg"][0][0] == 0.0 and held["up_to_deg"] > beyond
    # Inside the edge every axis stays in its hemisphere (librating upright) ...
    for roll in (edge - 1.0, edge):
        assert np.all(_lowest_cosines(roll) > 0.0), roll
    # ... beyond it a horizontal axis leaves, while the yaw axis stays up (yaw-free).
    for roll in (beyond, beyond + 0.3):
        low = _lowest_cosines(roll)
        assert min(low[0], low[1]) <= 0.0 < low[2], roll


def test_the_table_gives_both_sets_beside_the_first_transition() -> None:
    from rich.console import Console

    from ggstab.output.simulate.simulation_report import render_capture
    from ggstab.simulate.capture import Capture, CaptureSet

    console = Console(record=True, width=200)
    found = [
        Capture(
            "pitch",
            CaptureSet(13.98, 14.08, "yaw-free", ((0.0, 13.98), (16.38, 16.38))),
            CaptureSet(44.9, 45.0, "flipped", ((0.0, 44.9), (135.1, 180.0))),
            196,
        ),
        Capture(
            "roll",
            CaptureSet(40.0, None, None, ((0.0, 40.0),)),
            CaptureSet(40.0, None, None, ((0.0, 40.0),)),
            120,
            (40.1, 41.0),
        ),
    ]
    render_capture(found, console)
    text = console.export_text()
    assert "yaw-free from 14.08°" in text and "0–13.98, 16.38" in text
    assert "0–44.9, 135.1–180" in text
    assert "not decided (step budget)" in text and "40.1°" in text
