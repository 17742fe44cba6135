"""Capture analysis: the largest initial angle on an axis from which the motion stays bounded.

A deployment or separation leaves the spacecraft some angle from the equilibrium;
how large may it be? The search simulates a spacecraft from growing initial angles
on one axis (the other angles and the rates as in the start given) and narrows the
first step from bounded to tumbling by multisection: each round simulates
:data:`POINTS_PER_ROUND` angles inside the current bracket as one vectorized batch,
so a search of 0.1° over [0°, 89°] takes four rounds.

Boundedness need not be monotone in the initial angle (near a separatrix the motion
can be chaotic): the result is the first transition found from 0° (README, "Capture
analysis"). From 90° on any axis the body is nearer another equilibrium than this one,
so the search stops at 89°.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from ggstab.domain import SimulationSettings
from ggstab.simulate.run import Plan, run_batch

#: Axes a capture search can run on, in the order of the 3-2-1 angles.
CAPTURE_AXES = ("yaw", "pitch", "roll")
#: Upper end of the search (deg): a start 90° or more from the equilibrium is nearer
#: another one.
MAX_ANGLE_DEG = 89.0
#: The search stops when the bracket is narrower than this (deg).
RESOLUTION_DEG = 0.1
#: Angles simulated together in each round.
POINTS_PER_ROUND = 8


@dataclass(frozen=True)
class Capture:
    """Result of one capture search.

    Attributes
    ----------
    axis : str
        ``yaw``, ``pitch`` or ``roll``.
    bounded_deg : float or None
        Largest initial angle found bounded (None if even 0° tumbles).
    unbounded_deg : float or None
        Smallest initial angle found not bounded above it (None if every angle up to
        :data:`MAX_ANGLE_DEG` stayed bounded).
    simulations : int
        Runs simulated.
    """

    axis: str
    bounded_deg: float | None
    unbounded_deg: float | None
    simulations: int


def capture(
    plans: Sequence[Plan],
    settings: SimulationSettings,
    axes: Sequence[str],
    progress: Callable[[float], None] | None = None,
) -> list[list[Capture]]:
    """Search the capture angle of each planned spacecraft on each axis.

    Parameters
    ----------
    plans : sequence of Plan
        Spacecraft and their start (from :func:`ggstab.simulate.run.plan`).
    settings : SimulationSettings
        The run each trial lasts.
    axes : sequence of str
        Axes from :data:`CAPTURE_AXES`.
    progress : callable, optional
        Called with the fraction of the search done (by rounds).

    Returns
    -------
    list of list of Capture
        ``result[i][j]`` for plan i and axis j.
    """
    searches = [(p, CAPTURE_AXES.index(a)) for p in plans for a in axes]
    n = len(searches)
    rounds = math.ceil(math.log(MAX_ANGLE_DEG / RESOLUTION_DEG) / math.log(POINTS_PER_ROUND + 1))
    ends = _bounded(searches, [np.array([0.0, MAX_ANGLE_DEG])] * n, settings.rtol)
    start_bounded = np.array([e[0] for e in ends])
    end_tumbles = np.array([not e[1] for e in ends])
    lo, hi = np.zeros(n), np.full(n, MAX_ANGLE_DEG)
    count = np.full(n, 2)
    for r in range(rounds):
        if progress is not None:
            progress(r / (rounds + 1))
        active = np.nonzero(start_bounded & end_tumbles & (hi - lo > RESOLUTION_DEG))[0]
        if active.size == 0:
            break
        trials = [np.linspace(lo[i], hi[i], POINTS_PER_ROUND + 2)[1:-1] for i in active]
        for i, angles, ok in zip(
            active,
            trials,
            _bounded([searches[i] for i in active], trials, settings.rtol),
            strict=True,
        ):
            count[i] += len(angles)
            tumbling = np.nonzero(~ok)[0]
            if tumbling.size == 0:
                lo[i] = angles[-1]
                continue
            j = int(tumbling[0])
            hi[i] = angles[j]
            if j > 0:
                lo[i] = angles[j - 1]
    if progress is not None:
        progress(1.0)
    out = [
        Capture(
            axis=CAPTURE_AXES[axis],
            bounded_deg=(
                (float(lo[i]) if end_tumbles[i] else MAX_ANGLE_DEG) if start_bounded[i] else None
            ),
            unbounded_deg=(float(hi[i]) if end_tumbles[i] else None) if start_bounded[i] else 0.0,
            simulations=int(count[i]),
        )
        for i, (_, axis) in enumerate(searches)
    ]
    return [out[i * len(axes) : (i + 1) * len(axes)] for i in range(len(plans))]


def _bounded(
    searches: Sequence[tuple[Plan, int]], trials: Sequence[np.ndarray], rtol: float
) -> list[np.ndarray]:
    # Every trial of every search in one batch per sample count.
    runs = []
    for (p, axis), angles in zip(searches, trials, strict=True):
        for angle in angles:
            start = p.angles.copy()
            start[axis] = math.radians(angle)
            runs.append(replace(p, angles=start))
    by_samples: dict[int, list[int]] = {}
    for k, run in enumerate(runs):
        by_samples.setdefault(run.n_samples, []).append(k)
    ok = np.empty(len(runs), dtype=bool)
    for n_samples, members in by_samples.items():
        ok[members] = run_batch([runs[k] for k in members], n_samples, rtol).bounded
    split = np.cumsum([len(t) for t in trials])[:-1]
    return list(np.split(ok, split))
