"""Streaming summary of a sweep: counts, stable fraction, worst case, crossings.

Memory is bounded by the chunk (but for a simulated sweep's capture times): each
chunk is folded into the counts, the worst case so far and, for one-dimensional
sweeps, the list of boundary crossings (found between consecutive cases and then
located by bisection on the parameter).
A simulated sweep also counts the cases of each motion class, those ending upright
and inverted, and disagreements with linear theory; keeps the largest angles, the case
whose axis on the local vertical strayed furthest, and the capture times (one float
per simulated case that captured: 8 bytes each, so a simulated sweep's summary grows
with its simulated cases, which cost far more in integration than in memory).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, fields

import numpy as np

from ggstab.core.gyrostat.verdict import Stability
from ggstab.core.motion.pointing import MOTION_NAMES, Motion
from ggstab.core.rigid.regions import REGIONS, Region
from ggstab.numerics.proportion import wilson_interval
from ggstab.sweep.derived import derived_point
from ggstab.sweep.evaluate import eccentric, gyrostat
from ggstab.sweep.simulation import ANGLE_COLUMNS, POINTING_COLUMNS
from ggstab.sweep.spec import SweepSpec

#: Bisection steps when locating a crossing (the interval shrinks by 2**-60).
BISECTION_STEPS = 60
#: Most region changes looked for between two consecutive cases.
MAX_SUB_CROSSINGS = 8
#: A critical stretch narrower than this fraction of a step is the band of width
#: ~atol around a boundary, not a region: it is folded into the crossing.
CRITICAL_BAND_T = 1e-6


@dataclass(frozen=True)
class WorstCase:
    """The case with the smallest stability margin so far.

    With a wheel or a damping: the largest damped growth (the rigid margin does not
    see them).
    """

    case: int
    values: dict[str, float]
    margin: float
    code: int
    growth_over_omega: float | None = None
    stability: int | None = None


@dataclass(frozen=True)
class LargestMotion:
    """The simulated case whose axis on the local vertical strayed furthest so far."""

    case: int
    values: dict[str, float]
    cone_deg: float
    motion: str


@dataclass(frozen=True)
class LargestPointing:
    """The case whose pointing budget's worst axis is the largest so far."""

    case: int
    values: dict[str, float]
    pointing_deg: float


@dataclass(frozen=True)
class SlowestSettling:
    """The simulated case whose magnetic settling took longest so far (inf: not by the end)."""

    case: int
    values: dict[str, float]
    days: float


@dataclass(frozen=True)
class StableInterval:
    """A stretch of the abscissa over which a one-dimensional sweep is stable."""

    path: str
    low: float
    high: float
    code: int


@dataclass
class Crossing:
    """A change of region between consecutive cases of a one-dimensional sweep."""

    case: int
    from_code: int
    to_code: int
    at: dict[str, float] = field(default_factory=dict)


def _merge_critical_bands(
    found: list[tuple[float, Crossing]], band: int = Region.CRITICAL
) -> list[Crossing]:
    """Fold the ``band`` code's sliver around a boundary (width ~atol) into one crossing.

    Rigid bodies: the critical band; with a wheel or rings, the critical band of the
    gyrostat's verdict (a stiffness within the tolerance of zero).
    """
    out: list[tuple[float, Crossing]] = []
    for t, c in found:
        if out and out[-1][1].to_code == band and t - out[-1][0] < CRITICAL_BAND_T:
            prev = out[-1][1]
            out[-1] = (t, Crossing(prev.case, prev.from_code, c.to_code, prev.at))
        else:
            out.append((t, c))
    return [c for _, c in out]


@dataclass
class Summary:
    """Accumulates chunks of evaluated cases."""

    spec: SweepSpec
    n: int = 0
    valid: int = 0
    stable: int = 0
    counts: np.ndarray = field(default_factory=lambda: np.zeros(len(Region), dtype=np.int64))
    #: Cases per :class:`Stability` (the damped verdict; counted with a wheel or a damping).
    stability_counts: np.ndarray = field(
        default_factory=lambda: np.zeros(len(Stability), dtype=np.int64)
    )
    worst: WorstCase | None = None
    crossings: list[Crossing] = field(default_factory=list)
    first: dict[str, float] | None = None
    last: dict[str, float] | None = None
    first_code: int | None = None
    _prev_code: int | None = None
    _worst_badness: float = -math.inf
    #: Simulated sweeps: cases simulated, per motion class (indexed by
    #: :class:`~ggstab.core.motion.pointing.Motion`), ending upright and inverted
    #: (about an equilibrium, the starting vertical axis on the zenith or nadir side),
    #: with a linear prediction (not critical), and those that disagree with it.
    simulated: int = 0
    motion_counts: np.ndarray = field(
        default_factory=lambda: np.zeros(len(MOTION_NAMES), dtype=np.int64)
    )
    upright: int = 0
    inverted: int = 0
    compared: int = 0
    disagreements: int = 0
    #: Cases whose largest cone is within ``requirement.max_cone_deg`` (when set).
    cone_within: int = 0
    #: With a pointing budget: cases that have one (stable and valid), those within
    #: ``requirement.max_pointing_error_deg`` (when set), and the largest worst case
    #: (degrees; inf when an axis drifts) with its case.
    budgeted: int = 0
    pointing_within: int = 0
    largest_pointing: LargestPointing | None = None
    #: With magnetic dampers: cases whose settling was measured (held about the starting
    #: equilibrium and within the end threshold by the run's end), those within
    #: ``requirement.max_settling_days`` (when set), and the slowest (inf: held but not
    #: within the end threshold by the run's end).
    settled: int = 0
    settling_within: int = 0
    slowest_settling: SlowestSettling | None = None
    #: Largest of each angle column (degrees) so far.
    max_deg: dict[str, float] = field(default_factory=dict)
    largest: LargestMotion | None = None
    #: Orbits to capture of each case that captured, in case order.
    captures: np.ndarray = field(default_factory=lambda: np.empty(0))

    @property
    def gyrostat(self) -> bool:
        """A wheel, a damping, an eccentric orbit or magnetic dampers.

        Crossings then follow the stability class (the verdict with them), not the
        rigid body's region.
        """
        magnetic = self.spec.base.magnetic_dampers is not None
        return gyrostat(self.spec) or eccentric(self.spec) or magnetic

    @property
    def code_column(self) -> str:
        """The column whose changes are crossings: ``stability_code`` or ``region_code``."""
        return "stability_code" if self.gyrostat else "region_code"

    def code_name(self, code: int) -> str:
        """Return the identifier of a crossing's or an interval's code."""
        return Stability(code).identifier if self.gyrostat else REGIONS[Region(code)].identifier

    def add(self, start: int, values: dict[str, np.ndarray], cols: dict[str, np.ndarray]) -> None:
        """Fold in the cases ``start, start + 1, ...`` of one chunk."""
        if self.spec.simulation is not None:
            self._add_simulated(start, values, cols)
        if _WORST_POINTING in cols:
            self._add_pointing(start, values, cols[_WORST_POINTING])
        if _SETTLE_DAYS in cols:
            self._add_settling(start, values, cols[_SETTLE_DAYS])
        size = len(cols["region_code"])
        self.n += size
        self.valid += int(np.count_nonzero(cols["valid"]))
        self.stable += int(np.count_nonzero(cols["stable"]))
        self.counts += np.bincount(cols["region_code"].astype(np.intp), minlength=len(Region))
        codes = cols[self.code_column]
        if self.gyrostat:
            self.stability_counts += np.bincount(codes.astype(np.intp), minlength=len(Stability))
        # Worst: the smallest margin; with a wheel or a damping the largest growth.
        growth = cols.get("growth_over_omega")
        badness = np.where(cols["valid"], -cols["margin"] if growth is None else growth, -np.inf)
        if size and np.isfinite(badness).any():
            i = int(np.argmax(badness))  # the first of equals: chunking cannot change it
            if self.worst is None or badness[i] > self._worst_badness:
                self._worst_badness = float(badness[i])
                self.worst = WorstCase(
                    start + i,
                    {k: float(v[i]) for k, v in values.items()},
                    float(cols["margin"][i]),
                    int(cols["region_code"][i]),
                    None if growth is None else float(growth[i]),
                    None if growth is None else int(codes[i]),
                )
        if not self.spec.one_dimensional or not size:
            return
        if self.first is None:
            self.first = {k: float(v[0]) for k, v in values.items()}
            self.first_code = int(codes[0])
        self.last = {k: float(v[-1]) for k, v in values.items()}
        seq = codes if self._prev_code is None else np.concatenate([[self._prev_code], codes])
        offset = start if self._prev_code is None else start - 1
        for j in np.flatnonzero(seq[1:] != seq[:-1]):
            self.crossings.append(Crossing(offset + int(j), int(seq[j]), int(seq[j + 1])))
        self._prev_code = int(codes[-1])

    def merge(self, later: Summary) -> None:
        """Fold in the summary of the cases that follow this one's (the next chunk).

        ``a.merge(b)``, with ``b`` the summary of the cases right after ``a``'s, leaves
        ``a`` exactly as if ``b``'s chunks had been added to it: chunks summarized on
        different workers, merged in case order, give the serial summary. A crossing
        between the last case of ``a`` and the first of ``b`` is found here.

        Raises
        ------
        TypeError
            If :class:`Summary` has a field this method does not know how to merge
            (a new statistic needs its rule here, or merged sweeps would drop it).
        """
        unknown = {f.name for f in fields(self)} - _MERGED
        if unknown:
            raise TypeError(f"Summary.merge has no rule for {sorted(unknown)}")
        if later.n == 0:
            return
        start = self.n  # chunks are contiguous from the sweep's first case
        self.n += later.n
        self.valid += later.valid
        self.stable += later.stable
        self.counts = self.counts + later.counts
        self.stability_counts = self.stability_counts + later.stability_counts
        # Strictly worse only: of equals the earlier case stays, as in one pass.
        if later.worst is not None and (
            self.worst is None or later._worst_badness > self._worst_badness
        ):
            self._worst_badness, self.worst = later._worst_badness, later.worst
        self.simulated += later.simulated
        self.motion_counts = self.motion_counts + later.motion_counts
        self.upright += later.upright
        self.inverted += later.inverted
        self.compared += later.compared
        self.disagreements += later.disagreements
        self.cone_within += later.cone_within
        self.budgeted += later.budgeted
        self.pointing_within += later.pointing_within
        self.settled += later.settled
        self.settling_within += later.settling_within
        if later.slowest_settling is not None and (
            self.slowest_settling is None
            or later.slowest_settling.days > self.slowest_settling.days
        ):
            self.slowest_settling = later.slowest_settling
        if later.largest_pointing is not None and (
            self.largest_pointing is None
            or later.largest_pointing.pointing_deg > self.largest_pointing.pointing_deg
        ):
            self.largest_pointing = later.largest_pointing
        for name, deg in later.max_deg.items():
            self.max_deg[name] = max(self.max_deg.get(name, -math.inf), deg)
        if later.largest is not None and (
            self.largest is None or later.largest.cone_deg > self.largest.cone_deg
        ):
            self.largest = later.largest
        self.captures = np.concatenate([self.captures, later.captures])
        if later.first is None:  # not one-dimensional: no crossings to join
            return
        if self.first is None:
            self.first, self.first_code = later.first, later.first_code
        elif self._prev_code != later.first_code:
            assert self._prev_code is not None
            assert later.first_code is not None
            self.crossings.append(Crossing(start - 1, self._prev_code, later.first_code))
        self.crossings += later.crossings
        self.last, self._prev_code = later.last, later._prev_code

    def _add_pointing(self, start: int, values: dict[str, np.ndarray], worst: np.ndarray) -> None:
        budgeted = ~np.isnan(worst)
        self.budgeted += int(np.count_nonzero(budgeted))
        limit = self.spec.requirement.max_pointing_error_deg
        if limit is not None:
            with np.errstate(invalid="ignore"):
                self.pointing_within += int(np.count_nonzero(worst <= limit))  # NaN fails
        if np.any(budgeted):
            ranked = np.where(budgeted, worst, -np.inf)
            i = int(np.argmax(ranked))  # the first of equals: chunking cannot change it
            if self.largest_pointing is None or ranked[i] > self.largest_pointing.pointing_deg:
                self.largest_pointing = LargestPointing(
                    start + i, {k: float(v[i]) for k, v in values.items()}, float(ranked[i])
                )

    def _add_settling(self, start: int, values: dict[str, np.ndarray], days: np.ndarray) -> None:
        days = np.asarray(days, dtype=np.float64)
        self.settled += int(np.count_nonzero(np.isfinite(days)))
        limit = self.spec.requirement.max_settling_days
        if limit is not None:
            with np.errstate(invalid="ignore"):
                self.settling_within += int(np.count_nonzero(days <= limit))  # NaN, inf fail
        ranked = np.where(np.isnan(days), -np.inf, days)  # inf (not settled) ranks first
        if ranked.size and np.any(ranked > -np.inf):
            i = int(np.argmax(ranked))  # the first of equals: chunking cannot change it
            if self.slowest_settling is None or ranked[i] > self.slowest_settling.days:
                self.slowest_settling = SlowestSettling(
                    start + i, {k: float(v[i]) for k, v in values.items()}, float(ranked[i])
                )

    def _add_simulated(
        self, start: int, values: dict[str, np.ndarray], cols: dict[str, np.ndarray]
    ) -> None:
        motion = cols["sim_motion"]
        simulated = ~np.ma.getmaskarray(motion)
        self.simulated += int(np.count_nonzero(simulated))
        codes = np.searchsorted(_SORTED_NAMES, np.ma.getdata(motion)[simulated])
        self.motion_counts += np.bincount(_NAME_CODES[codes], minlength=len(MOTION_NAMES))
        upright = cols["sim_upright"]
        self.upright += int(np.count_nonzero(np.ma.filled(upright, False)))
        self.inverted += int(np.count_nonzero(~np.ma.filled(upright, True)))
        agrees = cols["sim_agrees_with_linear"]
        self.compared += int(np.count_nonzero(~np.ma.getmaskarray(agrees)))
        self.disagreements += int(np.count_nonzero(~np.ma.filled(agrees, True)))
        for name in (*POINTING_COLUMNS, *ANGLE_COLUMNS):
            col = cols[name]
            finite = col[np.isfinite(col)]
            if finite.size:
                self.max_deg[name] = max(self.max_deg.get(name, -math.inf), float(finite.max()))
        cone = cols["sim_max_cone_deg"]
        decided = simulated & (np.ma.getdata(motion) != MOTION_NAMES[Motion.UNDECIDED])
        limit = self.spec.requirement.max_cone_deg
        if limit is not None:
            with np.errstate(invalid="ignore"):
                self.cone_within += int(np.count_nonzero(decided & (cone <= limit)))
        cone = np.where(np.isfinite(cone), cone, -np.inf)
        if cone.size and np.isfinite(cone).any():
            i = int(np.argmax(cone))  # the first of equals: chunking cannot change it
            if self.largest is None or cone[i] > self.largest.cone_deg:
                self.largest = LargestMotion(
                    start + i,
                    {k: float(v[i]) for k, v in values.items()},
                    float(cone[i]),
                    str(motion[i]),
                )
        capture = np.asarray(cols["sim_capture_orbits"], dtype=np.float64)
        self.captures = np.concatenate([self.captures, capture[np.isfinite(capture)]])

    def locate(
        self,
        value_at: Callable[[int], dict[str, float]],
        region_at: Callable[[dict[str, float]], int],
    ) -> None:
        """Locate each crossing by bisection between its two cases.

        Two consecutive cases may lie several regions apart (a coarse step can jump
        over a thin region): each change of region on the way is found in turn and
        reported as a crossing of its own.

        Parameters
        ----------
        value_at : callable
            Case index -> parameter values.
        region_at : callable
            Parameter values -> region code.
        """
        located: list[Crossing] = []
        for c in self.crossings:
            a, b = value_at(c.case), value_at(c.case + 1)

            def point(
                t: float, a: dict[str, float] = a, b: dict[str, float] = b
            ) -> dict[str, float]:
                # Derived numbers follow the variables between the cases too.
                return derived_point(self.spec, {k: _between(a[k], b[k], t) for k in a})

            start, code, found = 0.0, c.from_code, []
            for _ in range(MAX_SUB_CROSSINGS):
                lo, hi = start, 1.0
                for _ in range(BISECTION_STEPS):
                    mid = (lo + hi) / 2.0
                    if region_at(point(mid)) == code:
                        lo = mid
                    else:
                        hi = mid
                after = c.to_code if hi >= 1.0 else region_at(point(hi))
                found.append((hi, Crossing(c.case, code, after, point((lo + hi) / 2.0))))
                if after == c.to_code:
                    break
                start, code = hi, after
            band = Stability.CRITICAL if self.gyrostat else Region.CRITICAL
            located += _merge_critical_bands(found, band)
        self.crossings = located

    @property
    def stable_fraction(self) -> float:
        """Stable cases over all cases (invalid ones count as not stable)."""
        return self.stable / self.n if self.n else 0.0

    @property
    def held(self) -> int:
        """Cases that held their attitude: librating, and yaw-free unless not allowed."""
        count = int(self.motion_counts[Motion.LIBRATING])
        if self.spec.requirement.allow_yaw_free:
            count += int(self.motion_counts[Motion.YAW_FREE])
        return count

    def stable_intervals(self) -> list[StableInterval]:
        """Intervals of the abscissa over which a one-dimensional sweep is stable.

        Each names its region (``lagrange`` or ``debra-delp``: the two never touch, so
        an interval lies in one), or with a wheel or a damping its
        :class:`~ggstab.core.gyrostat.verdict.Stability`, and runs from its lower to its
        upper end.
        """
        axis = self.spec.abscissa
        if axis is None or self.first is None or self.last is None:
            return []
        path = axis.path.text
        if self.gyrostat:
            stable = {int(Stability.GYROSCOPIC), int(Stability.DAMPING_ROBUST)}
        else:
            stable = {int(c) for c, info in REGIONS.items() if info.stable}
        intervals: list[StableInterval] = []
        start, region = (
            (self.first[path], self.first_code) if self.first_code in stable else (None, None)
        )

        def close(end: float) -> None:
            assert start is not None
            assert region is not None
            lo, hi = sorted((start, end))
            intervals.append(StableInterval(path, lo, hi, region))

        for c in self.crossings:
            into, out_of = c.to_code in stable, c.from_code in stable
            if out_of and start is not None:
                close(c.at[path])
                start = region = None
            if into:
                start, region = c.at[path], c.to_code
        if start is not None:
            close(self.last[path])
        return intervals

    def requirement_met(self) -> bool | None:
        """Whether the requirement holds (None when there is none).

        ``min_stable_fraction`` is judged on the stable fraction for grid and zip
        sweeps, and on the lower end of its 95 % Wilson interval for Monte Carlo,
        so a small sample cannot pass by luck; ``min_upright_fraction`` likewise. Every
        part set (the linear one, ``all_bounded``, ``max_cone_deg``,
        ``min_upright_fraction``, ``max_pointing_error_deg``, ``max_settling_days``)
        must hold.
        """
        if self.spec.requirement.all_stable:
            linear: bool | None = self.stable == self.n  # counted exactly, not as a fraction
        else:
            _, value, threshold = self.judged()
            linear = None if value is None or threshold is None else value >= threshold
        parts = [
            linear,
            self.bounded_met(),
            self.cone_met(),
            self.upright_met(),
            self.pointing_met(),
            self.settling_met(),
        ]
        judged = [p for p in parts if p is not None]
        return all(judged) if judged else None

    def bounded_met(self) -> bool | None:
        """Whether every case was simulated and held (None unless ``all_bounded``).

        Held: ``librating``, or ``yaw-free`` unless ``allow_yaw_free`` is false; a case
        not simulated, flipped, tumbling or undecided fails.
        """
        if not self.spec.requirement.all_bounded:
            return None
        return self.held == self.n  # counted exactly: one tumbling case fails

    def cone_met(self) -> bool | None:
        """Whether every case was simulated with its largest cone at most ``max_cone_deg``.

        None unless ``max_cone_deg`` is set. Equal to the limit passes; a case not
        simulated or undecided fails (its cone over the run is not known).
        """
        if self.spec.requirement.max_cone_deg is None:
            return None
        return self.cone_within == self.n

    def pointing_met(self) -> bool | None:
        """Whether every case's pointing budget is within ``max_pointing_error_deg``.

        None unless it is set. Equal to the limit passes; a case without a budget
        (invalid, or not stable: no steady error exists) or with an unbounded axis fails.
        """
        if self.spec.requirement.max_pointing_error_deg is None:
            return None
        return self.pointing_within == self.n

    def settling_met(self) -> bool | None:
        """Whether every case settled within ``max_settling_days`` (None unless it is set).

        Equal to the limit passes; a case not simulated, not held about its starting
        equilibrium or not within the end threshold by the run's end fails.
        """
        if self.spec.requirement.max_settling_days is None:
            return None
        return self.settling_within == self.n

    def upright_met(self) -> bool | None:
        """Whether the upright fraction meets ``min_upright_fraction`` (None unless set)."""
        _, value, threshold = self.upright_judged()
        return None if value is None or threshold is None else value >= threshold

    def upright_judged(self) -> tuple[str | None, float | None, float | None]:
        """Return what ``min_upright_fraction`` is judged on, its value, and the threshold.

        Cases ending upright over all cases (one not simulated counts as not upright);
        for Monte Carlo, the lower end of its 95 % Wilson interval. ``(None, None,
        None)`` without the requirement.
        """
        minimum = self.spec.requirement.min_upright_fraction
        if minimum is None:
            return None, None, None
        if self.spec.mode == "monte-carlo":
            lower = wilson_interval(self.upright, self.n)[0]
            return "upright_fraction_ci95_lower", lower, minimum
        return "upright_fraction", self.upright / self.n if self.n else 0.0, minimum

    def judged(self) -> tuple[str | None, float | None, float | None]:
        """Return what the linear requirement is judged on, its value, and the threshold.

        ``(None, None, None)`` without one (the simulation's gates are
        :meth:`bounded_met`, :meth:`cone_met` and :meth:`upright_met`).
        """
        r = self.spec.requirement
        if r.all_stable:
            return "stable_fraction", self.stable_fraction, 1.0
        if r.min_stable_fraction is None:
            return None, None, None
        if self.spec.mode == "monte-carlo":
            lower = wilson_interval(self.stable, self.n)[0]
            return "stable_fraction_ci95_lower", lower, r.min_stable_fraction
        return "stable_fraction", self.stable_fraction, r.min_stable_fraction


#: The column the pointing requirement is judged on
#: (:data:`ggstab.sweep.pointing_columns.WORST_COLUMN`, named here to keep the budget unloaded).
_WORST_POINTING = "pointing_worst_case_deg"
#: The column ``max_settling_days`` is judged on (:data:`ggstab.sweep.simulation.SETTLE_DAYS`).
_SETTLE_DAYS = "sim_settle_days"

#: Motion names sorted, and the code of each (to count a text column without a loop).
_SORTED_NAMES = np.sort(np.asarray(MOTION_NAMES))
_NAME_CODES = np.asarray([MOTION_NAMES.index(str(n)) for n in _SORTED_NAMES], dtype=np.intp)

#: The fields :meth:`Summary.merge` combines.
_MERGED = frozenset(
    {
        "spec",
        "n",
        "valid",
        "stable",
        "counts",
        "stability_counts",
        "_worst_badness",
        "worst",
        "crossings",
        "first",
        "last",
        "first_code",
        "_prev_code",
        "simulated",
        "motion_counts",
        "upright",
        "inverted",
        "compared",
        "disagreements",
        "cone_within",
        "budgeted",
        "pointing_within",
        "largest_pointing",
        "settled",
        "settling_within",
        "slowest_settling",
        "max_deg",
        "largest",
        "captures",
    }
)


def _between(a: float, b: float, t: float) -> float:
    """Return the point a fraction ``t`` of the way from ``a`` to ``b``.

    ``a + t (b - a)`` keeps the ends exact; when ``b - a`` overflows (ends near the
    float limit, opposite signs) the convex form, which cannot, is used instead.
    """
    step = b - a
    return a + t * step if math.isfinite(step) else (1.0 - t) * a + t * b
