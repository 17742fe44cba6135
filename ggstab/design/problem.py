"""A design problem, validated: what may change, what is wanted, and what must hold.

Frozen domain objects built by :mod:`ggstab.design.load` from a design spec (TOML,
``[problem]``, ``[requirement]``, optional ``[simulation]``); the search
(:mod:`ggstab.design.search`) reads these only. Every number a candidate is judged on
comes from the one assessment through the sweep's evaluation of a chunk
(:func:`~ggstab.sweep.evaluate.evaluate_chunk`, and
:func:`~ggstab.sweep.simulation.simulate_chunk` for capture and measured settling):
:attr:`DesignProblem.spec` is the sweep that carries the base, the paths and the
simulation start.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ggstab.sweep.paths import NumericPath
from ggstab.sweep.spec import Distribution, SweepSpec

#: The named objectives a problem may minimize or maximize, with their labels. Any
#: design variable's path is an objective too (its own value, in the key's unit).
OBJECTIVES = {
    "mass_kg": "total mass (kg)",
    "pointing_deg": "pointing, worst axis (deg)",
    "settling_days": "settling time (days)",
    "capture": "capture probability",
    "margin": "stability margin",
}


@dataclass(frozen=True)
class Variable:
    """A design variable: a number of the base config and its bounds.

    Attributes
    ----------
    path : NumericPath
        What it sets (any sweep path, a ``design.<name>`` variable included).
    low, high : float
        The closed box, in the key's unit (``low < high``).
    """

    path: NumericPath
    low: float
    high: float


@dataclass(frozen=True)
class Objective:
    """A quantity to minimize or maximize.

    Attributes
    ----------
    name : str
        A key of :data:`OBJECTIVES`, or a design variable's path text.
    sense : {"min", "max"}
    label : str
        For tables and axes, with its unit.
    """

    name: str
    sense: Literal["min", "max"]
    label: str


@dataclass(frozen=True)
class Uncertainty:
    """An error drawn around each candidate (robust design, and capture's starts).

    A case's value is ``nominal * (1 + draw)`` (``relative``) or ``nominal + draw``;
    the nominal is the candidate's value of a design variable, else the base's.

    Attributes
    ----------
    path : NumericPath
    relative : bool
    distribution : Distribution
        Of the draw (absolute numbers: a fraction when relative).
    """

    path: NumericPath
    relative: bool
    distribution: Distribution


@dataclass(frozen=True)
class DesignRequirement:
    """What every design must meet; ``None`` (or empty) where not required.

    Per-case requirements are met at :attr:`confidence`: the quantile of the
    uncertainty draws at that confidence (the lower one for a minimum, the upper one
    for a maximum) must satisfy the limit; with no uncertainties, the nominal case.
    The capture requirement is on the lower bound of the upright fraction at the same
    confidence (:func:`~ggstab.numerics.proportion.wilson_interval`).

    Attributes
    ----------
    min_margin : float or None
        Stability margin (the signed k-plane distance, the ``margin`` column); every
        design must be stable in any case.
    max_pointing_error_deg : float or None
        The pointing budget's worst axis (needs disturbances in the base).
    stable_with_drag : bool
        Stable also with drag's stiffness, as ``check --aero`` judges it (needs drag):
        on at least :attr:`confidence` of the draws, as ``stable``.
    min_upright_fraction : float or None
        Capture: the fraction of the simulated starts that end upright (needs
        ``[simulation]``).
    max_settling_days : float or None
        Settling time (measured with magnetic dampers; needs ``[simulation]``).
    min_pitch_frequency_over_omega : float or None
        The pitch libration frequency over Ω at least this (stiff enough in pitch).
    min_harmonic_gap : float or None
        Every libration frequency at least this far from each multiple of the orbit
        rate, in units of Ω (|f/Ω − n| for n = 1, 2, ...).
    flexible_modes_hz : tuple of float
        Flexible modes the user gives (Hz).
    min_flexible_ratio : float
        Each flexible mode at least this many times the highest libration frequency.
    confidence : float
        In (0, 1).
    """

    min_margin: float | None = None
    max_pointing_error_deg: float | None = None
    stable_with_drag: bool = False
    min_upright_fraction: float | None = None
    max_settling_days: float | None = None
    min_pitch_frequency_over_omega: float | None = None
    min_harmonic_gap: float | None = None
    flexible_modes_hz: tuple[float, ...] = ()
    min_flexible_ratio: float = 10.0
    confidence: float = 0.95


@dataclass(frozen=True)
class DesignProblem:
    """A validated design problem.

    Attributes
    ----------
    source : str
        The spec file.
    name : str
    spec : SweepSpec
        The evaluation vehicle: the base, and as its parameters every path the search
        sets (the variables', then the uncertainties' not already among them); its
        ``simulation`` is the spec's ``[simulation]`` (None without). Not a sweep to
        run: each parameter's values are the two extremes a case can have (the box
        widened by the draws), which the simulation's sampling of a start rate covers.
    variables : tuple of Variable
    objectives : tuple of Objective
        One: a single optimum; several: a Pareto front.
    requirement : DesignRequirement
    uncertainties : tuple of Uncertainty
    samples : int
        Candidates sampled over the box (``sampler = "sobol"``), or points per
        variable (``"grid"``).
    sampler : {"sobol", "grid"}
    uncertainty_samples : int
        Draws per candidate (1, the nominal case, without uncertainties).
    seed : int
    """

    source: str
    name: str
    spec: SweepSpec
    variables: tuple[Variable, ...]
    objectives: tuple[Objective, ...]
    requirement: DesignRequirement
    uncertainties: tuple[Uncertainty, ...] = ()
    samples: int = 1024
    sampler: Literal["sobol", "grid"] = "sobol"
    uncertainty_samples: int = 1
    seed: int = 0
