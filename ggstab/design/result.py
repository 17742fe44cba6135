"""What a design search found: the optimum or the Pareto front, with every slack.

Built by :mod:`ggstab.design.search`; formatted by :mod:`ggstab.output.design` (table,
JSON, CSV, the Pareto picture and the optimum's config file).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ggstab.design.problem import DesignProblem


@dataclass(frozen=True)
class Slack:
    """How far one design is inside (or outside) one requirement.

    Attributes
    ----------
    name : str
        The requirement's key (``min_margin``, ``max_pointing_error_deg``, ...;
        ``stable`` for the stability every design needs).
    limit : float
        The required value, in :attr:`unit`.
    value : float
        What the design achieves (at the requirement's confidence), in :attr:`unit`.
    slack : float
        Signed distance inside the requirement, in :attr:`unit`: >= 0 met, < 0 violated
        (``value - limit`` for a minimum, ``limit - value`` for a maximum).
    active : bool
        Binding: met within :data:`ACTIVE_RTOL` of the limit (the optimum sits on it).
    unit : str
    """

    name: str
    limit: float
    value: float
    slack: float
    active: bool
    unit: str

    @property
    def met(self) -> bool:
        """Whether the requirement holds."""
        return bool(self.slack >= 0.0)


#: A requirement is active (binding) at a design whose slack is within this fraction
#: of the limit's magnitude (or of 1 for a zero limit).
ACTIVE_RTOL = 1e-3


@dataclass(frozen=True)
class Design:
    """One evaluated candidate.

    Attributes
    ----------
    variables : dict of str to float
        Each design variable's value, by path text, in the key's unit.
    objectives : dict of str to float
        Each objective's value, by :attr:`~ggstab.design.problem.Objective.name`.
    slacks : tuple of Slack
        One per requirement set, ``stable`` first.
    """

    variables: dict[str, float]
    objectives: dict[str, float]
    slacks: tuple[Slack, ...]

    @property
    def feasible(self) -> bool:
        """Whether every requirement holds."""
        return all(s.met for s in self.slacks)

    @property
    def active(self) -> tuple[str, ...]:
        """The requirements it sits on."""
        return tuple(s.name for s in self.slacks if s.active)


@dataclass(frozen=True)
class DesignResult:
    """A design search's answer.

    Attributes
    ----------
    problem : DesignProblem
    optimum : Design or None
        The best feasible design of a single objective (polished); for several
        objectives the front's member best in the first objective. None when no
        design meets the requirements.
    front : tuple of Design
        Several objectives: the feasible designs no other feasible one dominates,
        sorted by the first objective (empty for one objective).
    candidates : dict of str to ndarray
        Every sampled candidate as columns (one row each): the variables by path text,
        the objectives by name (an objective that is a variable's path is that
        variable's column), ``value_<requirement>`` and ``slack_<requirement>`` per
        requirement (``stable`` first), ``feasible`` and ``on_front``; what the CSV
        holds. A value is NaN where it was not judged (a simulated requirement of a
        candidate that failed a linear one) and ±inf where fewer draws than the
        confidence needs had a number (an unstable case has no pointing).
    binding : tuple of str
        When no design is feasible: the requirements that bind (none of the sampled
        candidates meets them, or dropping them would make some feasible); else empty.
    evaluations : int
        Cases the one assessment evaluated (candidates times draws, polish included).
    simulated : int
        Of these, the ones simulated (capture, measured settling).
    method : str
        How the answer was found, in words (for the report).
    """

    problem: DesignProblem
    optimum: Design | None
    front: tuple[Design, ...]
    candidates: dict[str, np.ndarray]
    binding: tuple[str, ...]
    evaluations: int
    simulated: int
    method: str

    @property
    def feasible(self) -> bool:
        """Whether some design meets every requirement (exit 0; else 1)."""
        return self.optimum is not None
