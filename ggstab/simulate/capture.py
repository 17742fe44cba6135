"""Capture analysis: the initial angles on an axis from which the motion stays bounded.

A deployment or separation leaves the spacecraft some angle from the equilibrium;
how large may it be? Boundedness is not monotone in the initial angle: near a
separatrix, or where a large libration's amplitude-dependent frequency meets a
resonance, the motion can tumble from one angle and stay bounded from a larger one
(Psiaki's body tumbles from about 15° of pitch and is bounded again from about 27°;
docs/commands/simulate.md, Capture). So the search does not bisect one bracket:

1. **Scan.** :data:`SCAN_POINTS` angles evenly over [0°, :data:`MAX_ANGLE_DEG`] are
   simulated as one vectorized batch (with the other angles and the rates as started).
2. **Refine.** Every pair of neighbouring angles with different outcomes is a
   transition; each round simulates :data:`POINTS_PER_ROUND` angles inside every
   transition wider than :data:`RESOLUTION_DEG`, all in one batch, and the new
   neighbours with different outcomes are the next round's transitions (so a
   transition that splits into several is followed in each part).

The result is the bounded set as intervals of sampled angles, each end within
:data:`RESOLUTION_DEG` of the sampled angle beyond it, and the first transition from
0°, which is the capture angle simulate reports. Features of the bounded set
narrower than the scan's spacing (0.9°) can be missed: a scan is a sample, not a proof.

A run the integrator stopped on its step budget decides nothing (a resource limit,
not physics): its angle is listed as undecided, and it breaks the bounded intervals
and the first transition without counting as not bounded. From 90° on any axis the
body is nearer another equilibrium than this one, so the search stops at 89°.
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
#: Transitions are refined until their bracket is at most this wide (deg).
RESOLUTION_DEG = 0.1
#: Angles of the first scan, evenly over [0°, MAX_ANGLE_DEG] (89/99 ≈ 0.9° apart: one
#: refinement round of POINTS_PER_ROUND brings a transition to 0.0999°).
SCAN_POINTS = 100
#: Angles simulated inside each transition per refinement round.
POINTS_PER_ROUND = 8

#: Outcomes of one trial run.
BOUNDED, NOT_BOUNDED, UNDECIDED = 1, 0, -1

#: Simulates trials: for each search, the angles (deg) to try; returns an outcome code
#: (:data:`BOUNDED`, :data:`NOT_BOUNDED`, :data:`UNDECIDED`) per angle.
Trials = Callable[[Sequence[np.ndarray]], list[np.ndarray]]


@dataclass(frozen=True)
class Capture:
    """Result of one capture search.

    Attributes
    ----------
    axis : str
        ``yaw``, ``pitch`` or ``roll``.
    bounded_deg : float or None
        First transition from 0°: the largest angle found bounded with every sampled
        angle below it bounded too (None if 0° is not bounded).
    unbounded_deg : float or None
        The sampled angle just above ``bounded_deg``, found not bounded (None if every
        angle up to :data:`MAX_ANGLE_DEG` stayed bounded, or if that run was
        undecided).
    simulations : int
        Runs simulated.
    bounded_intervals_deg : tuple of (float, float)
        The bounded set: maximal runs of sampled angles that stayed bounded, as
        (first, last) angle, ascending. An end other than 0° or
        :data:`MAX_ANGLE_DEG` is within :data:`RESOLUTION_DEG` of a sampled angle
        that is not bounded (or undecided).
    undecided_deg : tuple of float
        Angles whose runs stopped on the integrator's step budget (no verdict).
    """

    axis: str
    bounded_deg: float | None
    unbounded_deg: float | None
    simulations: int
    bounded_intervals_deg: tuple[tuple[float, float], ...] = ()
    undecided_deg: tuple[float, ...] = ()


def capture(
    plans: Sequence[Plan],
    settings: SimulationSettings,
    axes: Sequence[str],
    progress: Callable[[float], None] | None = None,
) -> list[list[Capture]]:
    """Search the bounded initial angles of each planned spacecraft on each axis.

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

    def trials(angles: Sequence[np.ndarray]) -> list[np.ndarray]:
        return _outcomes(searches, angles, settings.rtol)

    found = search(len(searches), trials, progress)
    out = [
        replace(c, axis=CAPTURE_AXES[axis]) for c, (_, axis) in zip(found, searches, strict=True)
    ]
    return [out[i * len(axes) : (i + 1) * len(axes)] for i in range(len(plans))]


def search(
    n: int, trials: Trials, progress: Callable[[float], None] | None = None
) -> list[Capture]:
    """Scan and refine ``n`` searches over [0°, :data:`MAX_ANGLE_DEG`] together.

    Parameters
    ----------
    n : int
        Number of searches.
    trials : callable
        Given one array of angles (deg) per search, returns their outcomes (see
        :data:`Trials`); called once per round with every search's angles.
    progress : callable, optional
        Called with the fraction of the rounds done.

    Returns
    -------
    list of Capture
        One per search, with ``axis`` empty (the caller names it).

    Examples
    --------
    A bounded set of two intervals, [0°, 20°] and [40°, 60°]:

    >>> import numpy as np
    >>> inside = lambda a: ((a <= 20.0) | ((a >= 40.0) & (a <= 60.0))).astype(int)
    >>> (c,) = search(1, lambda angles: [inside(a) for a in angles])
    >>> c.bounded_deg <= 20.0 < c.unbounded_deg <= c.bounded_deg + RESOLUTION_DEG
    True
    >>> [(round(lo), round(hi)) for lo, hi in c.bounded_intervals_deg]
    [(0, 20), (40, 60)]
    """
    rounds = math.ceil(
        math.log(MAX_ANGLE_DEG / (SCAN_POINTS - 1) / RESOLUTION_DEG)
        / math.log(POINTS_PER_ROUND + 1)
    )
    angles = [np.linspace(0.0, MAX_ANGLE_DEG, SCAN_POINTS) for _ in range(n)]
    codes = trials(angles)
    for r in range(rounds):
        if progress is not None:
            progress((r + 1) / (rounds + 1))
        # Every transition still wider than the resolution, in every search, at once.
        new: list[np.ndarray] = []
        for a, c in zip(angles, codes, strict=True):
            edges = np.flatnonzero((c[1:] != c[:-1]) & (np.diff(a) > RESOLUTION_DEG))
            inner = [np.linspace(a[k], a[k + 1], POINTS_PER_ROUND + 2)[1:-1] for k in edges]
            new.append(np.concatenate(inner) if inner else np.empty(0))
        if not any(t.size for t in new):
            break
        for i, (t, c) in enumerate(zip(new, trials(new), strict=True)):
            merged = np.concatenate([angles[i], t])
            order = np.argsort(merged, kind="stable")
            angles[i], codes[i] = merged[order], np.concatenate([codes[i], c])[order]
    if progress is not None:
        progress(1.0)
    return [_result(a, np.asarray(c)) for a, c in zip(angles, codes, strict=True)]


def _result(angles: np.ndarray, codes: np.ndarray) -> Capture:
    bounded = codes == BOUNDED
    # Maximal runs of bounded samples: starts where a run begins, ends where it stops.
    padded = np.concatenate([[False], bounded, [False]])
    starts = np.flatnonzero(padded[1:-1] & ~padded[:-2])
    ends = np.flatnonzero(padded[1:-1] & ~padded[2:])
    intervals = tuple(
        (float(angles[s]), float(angles[e])) for s, e in zip(starts, ends, strict=True)
    )
    first: float | None = None
    beyond: float | None = None
    if bounded[0]:
        last = int(ends[0])
        first = float(angles[last])
        if last + 1 < angles.size and codes[last + 1] == NOT_BOUNDED:
            beyond = float(angles[last + 1])
    elif codes[0] == NOT_BOUNDED:
        beyond = 0.0
    return Capture(
        axis="",
        bounded_deg=first,
        unbounded_deg=beyond,
        simulations=int(angles.size),
        bounded_intervals_deg=intervals,
        undecided_deg=tuple(float(a) for a in angles[codes == UNDECIDED]),
    )


def _outcomes(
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
    out = np.empty(len(runs), dtype=np.int8)
    for n_samples, members in by_samples.items():
        batch = run_batch([runs[k] for k in members], n_samples, rtol)
        out[members] = np.where(
            batch.undecided, UNDECIDED, np.where(batch.bounded, BOUNDED, NOT_BOUNDED)
        )
    split = np.cumsum([len(t) for t in trials])[:-1]
    return list(np.split(out, split))
