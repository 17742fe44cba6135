r"""How fast ring dampers settle a gyrostat: each mode's decay, the slowest, the best damping.

Every root λ of the linear system (:func:`~ggstab.core.gyrostat.modes.system_modes`,
τ = Ω t) is a motion ``e^{λ τ}``: a mode whose roots have ``Re λ < 0`` decays by e in
``1 / (−Re λ)`` (over Ω), i.e. ``1 / (2π (−Re λ/Ω))`` orbits. A mode's decay rate is that of
its slowest root (the largest real part). An amplitude falls from A0 to A1 in
``ln(A0/A1)`` e-folds of the slowest mode (linear theory: a small-amplitude result).

Which modes count: pitch, roll-yaw-1 and roll-yaw-2 (the attitude), and the spin of
each *damped* ring (its own, mostly real, root: it settles too, and near the best
damping it mixes with a body mode). A frictionless ring's root is exactly 0 and is not
a motion that settles: it is the ring's conserved absolute momentum (free rings, the
module notes of :mod:`~ggstab.core.gyrostat.modes`), so it is left out. A body mode no
damper reaches (pitch with only roll or yaw rings: the two subsystems decouple at
linear order) has ``Re λ = 0`` and never settles.

**The best damping** of a ring about a Lagrange body is interior: with c → 0 the ring
barely couples (it is a free ring, c = 0, and the decay → 0), with c → ∞ it is locked to
the body and dissipates nothing (decay → 0 again). :func:`optimal_damping` scans
``log c`` and refines the best bracket by golden section, maximizing the slowest decay
rate of the subsystem the ring acts on (pitch for a ring on the pitch axis, roll–yaw for
one on the roll or yaw axis); the classic optimum of a nutation damper (Hughes,
*Spacecraft Attitude Dynamics*, Wiley 1986, ch. 9; Kaplan, *Modern Spacecraft
Dynamics and Control*, 1976, §5.4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ggstab.core.gyrostat.modes import PITCH_MODE, RING_MODE, ROLL_YAW_1, ROLL_YAW_2, system_modes
from ggstab.core.gyrostat.verdict import GROWTH_TOLERANCE, MAX_RING_RATE_OVER_OMEGA
from ggstab.core.motion.equations import RingDampers
from ggstab.core.types import FloatArray

#: The attitude modes, in the order of :attr:`ModeDecay.body`.
BODY_MODES = (PITCH_MODE, ROLL_YAW_1, ROLL_YAW_2)
#: Range of ``c / (J Ω)`` :func:`optimal_damping` scans (log-spaced), within the ring
#: rate a config accepts (:data:`~ggstab.core.gyrostat.verdict.MAX_RING_RATE_OVER_OMEGA`).
SCAN_RATE = (1e-4, 1e4)
#: Points of the scan, and golden-section steps of the refinement (the bracket shrinks
#: by 0.618 a step: 60 steps take two grid cells to round-off in log c).
SCAN_POINTS = 161
GOLDEN_STEPS = 60


@dataclass(frozen=True)
class ModeDecay:
    """Decay rates ``−Re λ / Ω`` of the modes of gyrostats.

    Attributes
    ----------
    body : ndarray, shape (..., 3)
        Of pitch, roll-yaw-1 and roll-yaw-2: ``−max Re λ`` of each mode's roots (0 for a
        mode no damper reaches; negative when it grows).
    ring : ndarray, shape (..., n)
        ``−Re λ`` of each ring root, largest real part first as
        :func:`~ggstab.core.gyrostat.modes.system_modes` orders them; NaN for a root
        exactly 0 (a frictionless ring's conserved momentum, not a motion that settles).
    """

    body: FloatArray
    ring: FloatArray

    @property
    def slowest(self) -> FloatArray:
        """The smallest decay rate of all counted modes, shape (...)."""
        both = np.concatenate([self.body, self.ring], axis=-1)
        with np.errstate(invalid="ignore"):
            return np.asarray(np.nanmin(np.where(np.isnan(both), np.inf, both), axis=-1))

    @property
    def slowest_mode(self) -> NDArray[np.intp]:
        """Index of the slowest mode: 0..2 the body modes, 3 + k the k-th ring root."""
        both = np.concatenate([self.body, self.ring], axis=-1)
        return np.asarray(np.argmin(np.where(np.isnan(both), np.inf, both), axis=-1))


def mode_decay(roots: ArrayLike, names: ArrayLike) -> ModeDecay:
    """Return the decay rate of each mode from a system's labelled roots.

    Parameters
    ----------
    roots : array_like of complex, shape (..., 6 + n)
        Roots over Ω (:attr:`~ggstab.core.gyrostat.modes.SystemModes.roots`, in any order).
    names : array_like of int, shape (..., 6 + n)
        The mode of each root (:data:`~ggstab.core.gyrostat.modes.MODE_NAMES` codes).

    Returns
    -------
    ModeDecay

    Examples
    --------
    A pitch pair on the axis, a damped roll–yaw mode and a free ring:

    >>> r = [1j, -1j, -0.01 + 0.8j, -0.01 - 0.8j, -0.2 + 2j, -0.2 - 2j, 0j]
    >>> d = mode_decay(r, [0, 0, 1, 1, 2, 2, 3])
    >>> d.body.tolist(), d.ring.tolist(), float(d.slowest)
    ([0.0, 0.01, 0.2], [nan], 0.0)
    """
    r = np.asarray(roots, dtype=np.complex128)
    m = np.asarray(names)
    re = r.real
    body = np.stack(
        [-np.max(np.where(m == code, re, -np.inf), axis=-1) for code in BODY_MODES], axis=-1
    )
    ring_re = np.where(m == RING_MODE, re, -np.inf)
    n = int(np.max(np.sum(m == RING_MODE, axis=-1), initial=0))
    # The ring roots in their order (they are the last n of system_modes' roots).
    ring = -np.sort(ring_re, axis=-1)[..., ::-1][..., :n]
    ring_roots = np.take_along_axis(
        r, np.argsort(-ring_re, axis=-1, kind="stable")[..., :n], axis=-1
    )
    ring = np.where(ring_roots == 0.0, np.nan, ring)
    # + 0.0: a mode on the axis decays at 0, not -0.
    return ModeDecay(np.asarray(body + 0.0, dtype=np.float64), np.asarray(ring, dtype=np.float64))


def e_folding_orbits(decay_over_omega: ArrayLike) -> FloatArray:
    """Return orbits per e-fold of decay, ``1 / (2π decay)``; inf where nothing decays.

    A decay within :data:`~ggstab.core.gyrostat.verdict.GROWTH_TOLERANCE` of zero is
    none (the verdict's own snap: an e-fold in more than 1.6e8 orbits).

    >>> e_folding_orbits([1 / (2 * 3.141592653589793), 0.0]).tolist()
    [1.0, inf]
    """
    d = np.asarray(decay_over_omega, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.asarray(
            np.where(d > GROWTH_TOLERANCE, 1.0 / (2.0 * math.pi * d), np.inf), dtype=np.float64
        )


def settling_orbits(decay_over_omega: ArrayLike, start: float, end: float) -> FloatArray:
    """Return the orbits for an amplitude to fall from ``start`` to ``end`` (any unit).

    ``ln(start / end)`` e-folds of the mode's decay (:func:`e_folding_orbits`).

    >>> round(float(settling_orbits(0.01, 10.0, 1.0)), 4)
    36.6468
    """
    if not (start > end > 0.0):
        raise ValueError(f"settling needs start > end > 0, got {start!r} and {end!r}")
    return np.asarray(e_folding_orbits(decay_over_omega) * math.log(start / end))


def _subsystem(dampers: RingDampers, ring: int) -> RingDampers:
    """Return the rings of the subsystem ring ``ring`` acts on: pitch, or roll–yaw."""
    axes = dampers.axis.tolist()
    pitch = axes[ring] == 1
    keep = [k for k, a in enumerate(axes) if (a == 1) == pitch]
    return RingDampers(dampers.axis[keep], dampers.inertia[keep], dampers.damping[keep])


def subsystem_decay(
    moments: ArrayLike,
    wheel_momentum: float,
    dampers: RingDampers,
    ring: int,
    damping_over_omega: ArrayLike,
) -> FloatArray:
    """Return the slowest decay rate of ring ``ring``'s subsystem for each damping given.

    Parameters
    ----------
    moments : array_like, shape (3,)
        Principal moments on (o1, o2, o3), rings included (one body).
    wheel_momentum : float
        h/Ω.
    dampers : RingDampers
        The rings of the body (B = 1), ``axis`` on the flight axes.
    ring : int
        Which ring's damping varies (the others keep theirs).
    damping_over_omega : array_like, shape (G,)
        Values of that ring's c/Ω.

    Returns
    -------
    ndarray, shape (G,)
        The smallest ``−Re λ/Ω`` over the subsystem's body modes and damped rings
        (:class:`ModeDecay`); the other subsystem decouples at linear order and is
        left out.
    """
    c = np.asarray(damping_over_omega, dtype=np.float64).reshape(-1)
    sub = _subsystem(dampers, ring)
    pitch = int(dampers.axis[ring]) == 1
    k = [i for i, a in enumerate(dampers.axis.tolist()) if (a == 1) == pitch].index(ring)
    inertia = np.repeat(sub.inertia[:, :1], c.size, axis=1)
    damping = np.repeat(sub.damping[:, :1], c.size, axis=1)
    damping[k] = c
    s = system_modes(
        np.broadcast_to(np.asarray(moments, dtype=np.float64), (c.size, 3)),
        wheel_momentum,
        RingDampers(sub.axis, inertia, damping),
    )
    d = mode_decay(s.roots, s.names)
    body = d.body[:, :1] if pitch else d.body[:, 1:]
    both = np.concatenate([body, d.ring], axis=-1)
    return np.asarray(np.min(np.where(np.isnan(both), np.inf, both), axis=-1))


def ring_decay_by_subsystem(
    moments: ArrayLike, wheel_momentum: float, dampers: RingDampers
) -> list[tuple[list[int], FloatArray]]:
    """Return, per subsystem with a damped ring, its damped rings and their roots' decay.

    The ring roots of :func:`~ggstab.core.gyrostat.modes.system_modes` are ordered by
    real part, not by ring; solving each subsystem with its own rings alone (the other
    decouples exactly at linear order, so the roots are the same) tells which rings a
    ring root can belong to: a subsystem with one damped ring names its root.

    Parameters
    ----------
    moments, wheel_momentum, dampers
        One body, as for :func:`subsystem_decay`.

    Returns
    -------
    list of (list of int, ndarray)
        The indices of the damped rings of the pitch, then the roll–yaw subsystem (those
        that have one), and the decay rates of that subsystem's damped ring roots,
        slowest first.
    """
    axes = dampers.axis.tolist()
    out: list[tuple[list[int], FloatArray]] = []
    for pitch in (True, False):
        mine = [k for k, a in enumerate(axes) if (a == 1) == pitch]
        damped = [k for k in mine if float(dampers.damping[k, 0]) > 0.0]
        if not damped:
            continue
        sub = _subsystem(dampers, mine[0])
        s = system_modes(np.asarray(moments, dtype=np.float64), wheel_momentum, sub)
        ring = mode_decay(s.roots, s.names).ring
        ring = np.sort(ring[np.isfinite(ring)])
        out.append((damped, np.asarray(ring, dtype=np.float64)))
    return out


class OptimalDamping(NamedTuple):
    """The damping of one ring that settles its subsystem fastest.

    Attributes
    ----------
    damping_over_omega : float
        c*/Ω (kg m²).
    decay_over_omega : float
        The subsystem's slowest decay rate at c* (over Ω).
    interior : bool
        Whether c* is inside the scanned range (not at an end of it).
    """

    damping_over_omega: float
    decay_over_omega: float
    interior: bool


def optimal_damping(
    moments: ArrayLike, wheel_momentum: float, dampers: RingDampers, ring: int
) -> OptimalDamping:
    """Return the damping of ring ``ring`` that maximizes its subsystem's slowest decay.

    A vectorized scan of ``c / (J Ω)`` over :data:`SCAN_RATE` (log-spaced,
    :data:`SCAN_POINTS`), then golden-section refinement in log c of the bracket around
    the best point (:data:`GOLDEN_STEPS`). The objective is :func:`subsystem_decay`;
    the other rings keep their damping.

    Parameters
    ----------
    moments, wheel_momentum, dampers, ring
        As for :func:`subsystem_decay`.

    Returns
    -------
    OptimalDamping
    """
    j = float(dampers.inertia[ring, 0])
    low, high = (math.log(j * r) for r in SCAN_RATE)
    assert SCAN_RATE[1] <= MAX_RING_RATE_OVER_OMEGA

    def objective(log_c: FloatArray) -> FloatArray:
        return subsystem_decay(moments, wheel_momentum, dampers, ring, np.exp(log_c))

    grid = np.linspace(low, high, SCAN_POINTS)
    values = objective(grid)
    values = np.where(np.isfinite(values), values, -np.inf)
    best = int(np.argmax(values))
    a, b = grid[max(best - 1, 0)], grid[min(best + 1, SCAN_POINTS - 1)]
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    x1, x2 = b - ratio * (b - a), a + ratio * (b - a)
    f1, f2 = (float(v) for v in objective(np.array([x1, x2])))
    for _ in range(GOLDEN_STEPS):
        if f1 >= f2:
            b, x2, f2 = x2, x1, f1
            x1 = b - ratio * (b - a)
            f1 = float(objective(np.array([x1]))[0])
        else:
            a, x1, f1 = x1, x2, f2
            x2 = a + ratio * (b - a)
            f2 = float(objective(np.array([x2]))[0])
    x, f = (x1, f1) if f1 >= f2 else (x2, f2)
    if values[best] > f:  # the scan's point is better than the refined one (a kink)
        x, f = float(grid[best]), float(values[best])
    return OptimalDamping(math.exp(x), f, 0 < best < SCAN_POINTS - 1)
