"""Capture analysis: the initial angles on an axis from which the attitude is held.

A deployment or separation leaves the spacecraft some angle from the equilibrium;
how large may it be? Each trial run ends in a motion class
(:class:`~ggstab.core.motion.pointing.Motion`), and two sets of start angles are
reported per axis:

* **librating upright**: the run ends ``librating`` with the axis the attitude to fly
  puts on the zenith still on the zenith side (``upright``): the attitude is held about
  the upright equilibrium (or its 180° yaw mirror, which points the same way), the
  outcome a deployment wants;
* **held**: the run ends ``librating`` or ``yaw-free`` about the equilibrium it started
  nearest, whichever that is: a start beyond 90° is nearer an inverted equilibrium,
  which is as stable as the upright one, and librating about it counts as held but not
  upright. Runs that end ``flipped`` or ``tumbling`` are neither.

Neither set is monotone in the initial angle: near a separatrix, or where a large
libration's amplitude-dependent frequency meets a resonance, the motion can tumble
from one angle and be held from a larger one (Psiaki's body tumbles from about 15° of
pitch and is held again from about 27°; docs/commands/simulate.md, Capture). So the
search does not bisect one bracket:

1. **Scan.** :data:`SCAN_POINTS` angles evenly over [0°, :data:`MAX_ANGLE_DEG`] are
   simulated as one vectorized batch (with the other angles and the rates as started).
2. **Refine.** Every pair of neighbouring angles whose outcomes differ (librating
   upright, held otherwise, neither, undecided) is a transition; each round simulates
   :data:`POINTS_PER_ROUND` angles inside every transition wider than
   :data:`RESOLUTION_DEG`, all in one batch, and the new neighbours that differ are the
   next round's transitions (so a transition that splits into several is followed in
   each part).

Each set is reported as intervals of sampled angles, each end within
:data:`RESOLUTION_DEG` of the sampled angle beyond it, and with its first transition
from 0° (the capture angle). Features narrower than the scan's spacing (1°) can be
missed: a scan is a sample, not a proof.

A run the integrator stopped on its step budget decides nothing (a resource limit,
not physics): its angle is listed as undecided, and it breaks the intervals and the
first transitions without counting as not held.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from ggstab.core.motion.pointing import MOTION_NAMES, Motion
from ggstab.domain import SimulationSettings
from ggstab.simulate.run import Plan, run_batch

#: Axes a capture search can run on, in the order of the 3-2-1 angles.
CAPTURE_AXES = ("yaw", "pitch", "roll")
#: Upper end of the search (deg): a start of 180° is an inverted equilibrium itself.
MAX_ANGLE_DEG = 180.0
#: Transitions are refined until their bracket is at most this wide (deg).
RESOLUTION_DEG = 0.1
#: Angles of the first scan, evenly over [0°, MAX_ANGLE_DEG] (1° apart: one refinement
#: round of POINTS_PER_ROUND brings a transition to 1/9°, a second to 1/81°).
SCAN_POINTS = 181
#: Angles simulated inside each transition per refinement round.
POINTS_PER_ROUND = 8

#: Outcome categories of one trial (what the refinement follows).
LIBRATING_UPRIGHT, HELD, NOT_HELD, UNDECIDED = 2, 1, 0, -1

#: Simulates trials: for each search, the angles (deg) to try; returns the outcome of
#: each (:func:`outcome`: its motion class and whether it ended upright).
Trials = Callable[[Sequence[np.ndarray]], list[np.ndarray]]


def outcome(motion: np.ndarray, upright: np.ndarray) -> np.ndarray:
    """Return trial outcomes: the :class:`Motion` code, plus 5 if the run ended upright.

    Examples
    --------
    >>> outcome(np.array([Motion.LIBRATING, Motion.TUMBLING]), np.array([True, False]))
    array([5, 3], dtype=int8)
    """
    motion = np.asarray(motion, dtype=np.int8)
    return np.asarray(motion + len(Motion) * np.asarray(upright, dtype=np.int8), dtype=np.int8)


def category(outcomes: np.ndarray) -> np.ndarray:
    """Return the category of each outcome: librating upright, held, neither, undecided."""
    motion = np.asarray(outcomes) % len(Motion)
    upright = np.asarray(outcomes) >= len(Motion)
    held = (motion == Motion.LIBRATING) | (motion == Motion.YAW_FREE)
    return np.select(
        [motion == Motion.UNDECIDED, (motion == Motion.LIBRATING) & upright, held],
        [UNDECIDED, LIBRATING_UPRIGHT, HELD],
        NOT_HELD,
    ).astype(np.int8)


@dataclass(frozen=True)
class CaptureSet:
    """The start angles of one capture search that end one way (a set of angles).

    Attributes
    ----------
    up_to_deg : float or None
        First transition from 0°: the largest sampled angle in the set with every
        sampled angle below it in the set too (None if 0° is not in it).
    beyond_deg : float or None
        The sampled angle just above ``up_to_deg`` (or 0° when 0° is not in the set),
        decided and not in the set (None if every angle up to :data:`MAX_ANGLE_DEG` is
        in it, or if that run was undecided).
    beyond_motion : str or None
        That run's motion class (a :data:`~ggstab.core.motion.pointing.MOTION_NAMES`
        value, with " (inverted)" when it ended about an equilibrium on the nadir side).
    intervals_deg : tuple of (float, float)
        The set: maximal runs of sampled angles in it, as (first, last) angle,
        ascending. An end other than 0° or :data:`MAX_ANGLE_DEG` is within
        :data:`RESOLUTION_DEG` of a sampled angle not in it (or undecided).
    """

    up_to_deg: float | None
    beyond_deg: float | None
    beyond_motion: str | None
    intervals_deg: tuple[tuple[float, float], ...]


@dataclass(frozen=True)
class Capture:
    """Result of one capture search: the starts ending librating upright, and held.

    Attributes
    ----------
    axis : str
        ``yaw``, ``pitch`` or ``roll``.
    librating : CaptureSet
        Starts that end ``librating`` and upright.
    held : CaptureSet
        Starts that end ``librating`` or ``yaw-free`` about the equilibrium they
        started nearest (upright or inverted).
    simulations : int
        Runs simulated.
    undecided_deg : tuple of float
        Angles whose runs stopped on the integrator's step budget (no verdict).
    """

    axis: str
    librating: CaptureSet
    held: CaptureSet
    simulations: int
    undecided_deg: tuple[float, ...] = ()


def capture(
    plans: Sequence[Plan],
    settings: SimulationSettings,
    axes: Sequence[str],
    progress: Callable[[float], None] | None = None,
) -> list[list[Capture]]:
    """Search the initial angles that end held (and librating upright) on each axis.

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
    Held on [0°, 20°] and [40°, 60°] (librating upright on the first, yaw-free on the
    second), tumbling elsewhere:

    >>> import numpy as np
    >>> def trial(a):
    ...     motion = np.select([a <= 20.0, (a >= 40.0) & (a <= 60.0)], [0, 1], 3)
    ...     return outcome(motion, np.ones(a.shape, dtype=bool))
    >>> (c,) = search(1, lambda angles: [trial(a) for a in angles])
    >>> c.librating.up_to_deg <= 20.0 < c.librating.beyond_deg <= 20.0 + RESOLUTION_DEG
    True
    >>> [(round(lo), round(hi)) for lo, hi in c.held.intervals_deg]
    [(0, 20), (40, 60)]
    >>> c.librating.beyond_motion, c.held.beyond_motion
    ('tumbling', 'tumbling')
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
            kind = category(c)
            edges = np.flatnonzero((kind[1:] != kind[:-1]) & (np.diff(a) > RESOLUTION_DEG))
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
    kind = category(codes)
    return Capture(
        axis="",
        librating=_set(angles, codes, kind == LIBRATING_UPRIGHT, kind),
        held=_set(angles, codes, kind >= HELD, kind),
        simulations=int(angles.size),
        undecided_deg=tuple(float(a) for a in angles[kind == UNDECIDED]),
    )


def _set(
    angles: np.ndarray, codes: np.ndarray, inside: np.ndarray, kind: np.ndarray
) -> CaptureSet:
    # Maximal runs of samples in the set: starts where a run begins, ends where it stops.
    padded = np.concatenate([[False], inside, [False]])
    starts = np.flatnonzero(padded[1:-1] & ~padded[:-2])
    ends = np.flatnonzero(padded[1:-1] & ~padded[2:])
    intervals = tuple(
        (float(angles[s]), float(angles[e])) for s, e in zip(starts, ends, strict=True)
    )
    first: float | None = None
    after = 0  # the sample just past the first run (0 when 0° is not in the set)
    if inside[0]:
        first = float(angles[int(ends[0])])
        after = int(ends[0]) + 1
    beyond = motion = None
    if after < angles.size and kind[after] != UNDECIDED:
        beyond = float(angles[after])
        code = int(codes[after])
        motion = MOTION_NAMES[code % len(Motion)]
        if code < len(Motion) and code != Motion.TUMBLING:  # ends about an equilibrium
            motion += " (inverted)"
    return CaptureSet(first, beyond, motion, intervals)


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
        out[members] = outcome(batch.motion, batch.upright)
    split = np.cumsum([len(t) for t in trials])[:-1]
    return list(np.split(out, split))
