"""A sweep, validated: a base spacecraft, the parameters to vary, and a requirement.

Frozen domain objects built by :mod:`ggstab.sweep.load`; evaluation reads these only.
The spec file's format is in :mod:`ggstab.sweep.schema` and docs/commands/sweep.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ggstab.domain import Case, SimulationSettings
from ggstab.sweep.paths import NumericPath

if TYPE_CHECKING:  # compiled only for a base with a [design] table
    from ggstab.numerics.expression import Expression

#: Largest number of cases run without --force.
MAX_CASES = 10_000_000
#: Most cases a sweep may have at all: case indices are int64 (the rows' ``case`` column).
MAX_INDEX = 2**63 - 1


@dataclass(frozen=True)
class ValueList:
    """Grid values given one by one (``values = [...]``), in the key's unit."""

    array: np.ndarray

    def __post_init__(self) -> None:
        self.array.setflags(write=False)

    @property
    def size(self) -> int:
        """Number of values."""
        return int(self.array.size)

    def at(self, index: np.ndarray) -> np.ndarray:
        """Return the values at integer positions ``index``."""
        return np.asarray(self.array[index], dtype=np.float64)

    def min(self) -> float:
        """Smallest value."""
        return float(self.array.min())

    def max(self) -> float:
        """Largest value."""
        return float(self.array.max())

    def monotonic(self) -> bool | None:
        """Whether the values are strictly monotonic (None: fewer than two, or all equal)."""
        v = self.array
        if v.size < 2 or np.all(v == v[0]):
            return None
        steps = np.diff(v)
        return bool(np.all(steps > 0) or np.all(steps < 0))


@dataclass(frozen=True)
class ValueRange:
    """``range = {start, stop, num, scale}``, kept lazy: values exist only per chunk.

    :meth:`at` gives exactly what ``numpy.linspace`` (``numpy.geomspace`` for a log
    scale) would hold at those positions, without ever building the whole array, so a
    range of 10**9 values costs the memory of the chunk being evaluated.
    """

    start: float
    stop: float
    num: int
    scale: str = "linear"

    @property
    def size(self) -> int:
        """Number of values."""
        return self.num

    def at(self, index: np.ndarray) -> np.ndarray:
        """Return the values at integer positions ``index`` (``0 <= index < num``)."""
        index = np.asarray(index)
        if self.scale == "log":
            lo, hi = np.log10(np.float64(self.start)), np.log10(np.float64(self.stop))
            values = np.asarray(np.power(10.0, _linspace_at(lo, hi, self.num, index)))
            values[index == 0] = self.start  # as geomspace: the ends exactly as given
        else:
            values = _linspace_at(np.float64(self.start), np.float64(self.stop), self.num, index)
        if self.num > 1:
            values[index == self.num - 1] = self.stop
        return values

    def min(self) -> float:
        """Smallest value (``start``: ranges are never reversed)."""
        return self.start

    def max(self) -> float:
        """Largest value (``stop``)."""
        return self.stop

    def monotonic(self) -> bool | None:
        """Return True: a range of two or more values rises (None for a single value)."""
        return True if self.num > 1 else None


def _linspace_at(start: np.float64, stop: np.float64, num: int, index: np.ndarray) -> np.ndarray:
    """``numpy.linspace(start, stop, num)[index]``, computed the way numpy computes it."""
    y = index.astype(np.float64)
    delta = np.subtract(stop, start)
    div = num - 1
    if div > 0:
        step = delta / div
        # numpy's special case for subnormal steps (gh-5437)
        y = y / div * delta if step == 0 else y * step
    else:
        y = y * delta
    y += start
    return np.asarray(y, dtype=np.float64)


#: A grid parameter's values.
Values = ValueList | ValueRange


@dataclass(frozen=True)
class Distribution:
    """A Monte Carlo distribution with absolute parameters.

    ``low``/``high`` bound ``uniform`` and ``truncnormal``; a ``truncnormal`` bound
    not given is infinite (a one-sided window).
    """

    kind: str
    mean: float = 0.0
    std: float = 0.0
    low: float = -math.inf
    high: float = math.inf


@dataclass(frozen=True)
class Parameter:
    """A varied parameter: its path and either grid values or a distribution."""

    path: NumericPath
    values: Values | None = None
    distribution: Distribution | None = None


@dataclass(frozen=True)
class Derived:
    """A number the base's ``[design.set]`` derives from its design variables.

    Attributes
    ----------
    path : NumericPath
        The number it sets (resolved in the base).
    expression : Expression
        Of the design variables (``design.<name>``), in the path's key's unit.
    """

    path: NumericPath
    expression: Expression


@dataclass(frozen=True)
class Requirement:
    """What a sweep must meet: a linear part and gates on the simulated motion.

    The linear part (``all_stable``, ``min_stable_fraction``) and each simulation gate
    (``all_bounded``, ``max_cone_deg``, ``min_upright_fraction``; they need a
    ``[simulation]``) are independent: every one set must hold.

    Attributes
    ----------
    all_stable : bool
        Every case linearly stable.
    min_stable_fraction : float or None
        At least this fraction stable.
    all_bounded : bool
        Every case simulated and holding its attitude: its motion ``librating``, or
        ``yaw-free`` when ``allow_yaw_free``.
    max_cone_deg : float or None
        Every case simulated with its largest cone angle (the axis on the local
        vertical from the local vertical) at most this, in degrees.
    min_upright_fraction : float or None
        At least this fraction of the cases ending upright.
    max_pointing_error_deg : float or None
        Every case's pointing budget within this, in degrees: its worst axis, the
        largest of the roll, pitch and yaw worst cases (``pointing_worst_case_deg``,
        what ``check --brief`` says the spacecraft points within). A case without a
        budget (invalid or not stable) fails; one with a neutral axis (unbounded) too.
    allow_yaw_free : bool
        Whether ``yaw-free`` holds the attitude for ``all_bounded`` (default True: the
        vertical axis, a boom's pointing, is held).
    max_settling_days : float or None
        Every case simulated, held about its starting equilibrium, and its measured
        magnetic settling (``sim_settle_days``) at most this; a case not within the end
        threshold by the run's end (or not held, or not simulated) fails.
    """

    all_stable: bool = False
    min_stable_fraction: float | None = None
    all_bounded: bool = False
    max_cone_deg: float | None = None
    min_upright_fraction: float | None = None
    allow_yaw_free: bool = True
    max_pointing_error_deg: float | None = None
    max_settling_days: float | None = None

    @property
    def linear(self) -> bool:
        """Whether a linear requirement is set."""
        return self.all_stable or self.min_stable_fraction is not None

    @property
    def simulated(self) -> bool:
        """Whether a gate on the simulated motion is set."""
        return (
            self.all_bounded
            or self.max_cone_deg is not None
            or self.min_upright_fraction is not None
            or self.max_settling_days is not None
        )

    @property
    def active(self) -> bool:
        """Whether anything is required."""
        return self.linear or self.simulated or self.max_pointing_error_deg is not None

    def describe(self) -> str:
        """Return the requirement in words."""
        parts = []
        if self.all_stable:
            parts.append("every case stable")
        elif self.min_stable_fraction is not None:
            parts.append(f"stable fraction >= {self.min_stable_fraction:g}")
        if self.all_bounded:
            held = "librating or yaw-free" if self.allow_yaw_free else "librating"
            parts.append(f"every case held ({held})")
        if self.max_cone_deg is not None:
            parts.append(f"cone <= {self.max_cone_deg:g}°")
        if self.min_upright_fraction is not None:
            parts.append(f"upright fraction >= {self.min_upright_fraction:g}")
        if self.max_pointing_error_deg is not None:
            parts.append(f"pointing <= {self.max_pointing_error_deg:g}° (worst case)")
        if self.max_settling_days is not None:
            parts.append(f"settling <= {self.max_settling_days:g} days")
        return " and ".join(parts) or "none set"


@dataclass(frozen=True)
class SweepSimulation:
    """A sweep's ``[simulation]``: every valid case is also simulated from this start.

    Attributes
    ----------
    settings : SimulationSettings
        The run in SI units: the start of every case that does not sweep it.
    angles_deg, rates_deg_s : tuple of float
        The same start as written in the spec: the base values of the ``simulation.``
        paths and what the summary echoes (degrees do not survive a round trip
        through radians exactly: 3 becomes 3.0000000000000004).
    spacing_over_omega : float
        Time between samples, in τ = Ω t (the same for every case).
    n_samples : int
        Samples per case, the start included: the same for every case, so a chunk is
        one batch.
    """

    settings: SimulationSettings
    angles_deg: tuple[float, float, float]
    rates_deg_s: tuple[float, float, float]
    spacing_over_omega: float
    n_samples: int


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep."""

    source: str
    name: str
    mode: str
    base: Case
    parameters: tuple[Parameter, ...]
    samples: int
    seed: int
    requirement: Requirement
    simulation: SweepSimulation | None = None
    derived: tuple[Derived, ...] = ()

    @property
    def paths(self) -> tuple[NumericPath, ...]:
        """Every number a chunk's values set: the parameters', then the derived ones.

        What every consumer of the values reads (a derived number moves the spacecraft as
        a swept one does); a chunk's values hold each by its text
        (:func:`~ggstab.sweep.sampling.case_values`).
        """
        return tuple(p.path for p in self.parameters) + tuple(d.path for d in self.derived)

    @property
    def n_cases(self) -> int:
        """Number of cases the sweep runs."""
        if self.mode == "monte-carlo":
            return self.samples
        sizes = [p.values.size for p in self.parameters if p.values is not None]
        return math.prod(sizes) if self.mode == "grid" else sizes[0]

    @property
    def one_dimensional(self) -> bool:
        """Whether cases lie along one line (crossings and intervals are meaningful)."""
        return self.mode == "zip" or (self.mode == "grid" and len(self.parameters) == 1)

    @property
    def abscissa(self) -> Parameter | None:
        """The parameter a one-dimensional sweep is reported along: the first that varies.

        None when the sweep is not one-dimensional, nothing varies, or the values are not
        monotonic (intervals along an unordered list would mean nothing).
        """
        if not self.one_dimensional:
            return None
        for p in self.parameters:
            if p.values is None:
                continue
            ordered = p.values.monotonic()
            if ordered is None:  # a single value, or all equal: it does not vary
                continue
            return p if ordered else None
        return None
