"""Load a design spec (TOML), reporting every problem at once.

The format is :mod:`ggstab.design.schema`'s. The base is loaded as a sweep's is
(:func:`~ggstab.sweep.load.spec_base`, the same function), the
``[simulation]`` table too (:func:`~ggstab.sweep.load.spec_simulation`), and every path
is a sweep path resolved against the base (:func:`~ggstab.sweep.paths.resolve`). A spec
that needs what its base lacks is refused (pointing without disturbances, capture or
settling without ``[simulation]``, settling without magnetic dampers, a total mass
without a mass model), and so is one whose work is too large: the cases evaluated and
the runs simulated are counted from the spec before anything is allocated.
"""

from __future__ import annotations

import math
from pathlib import Path
from statistics import NormalDist

import numpy as np
from pydantic import ValidationError

from ggstab.config import read_toml
from ggstab.config.messages import issues_from_pydantic, number, quoted
from ggstab.design.problem import (
    OBJECTIVES,
    DesignProblem,
    DesignRequirement,
    Objective,
    Uncertainty,
    Variable,
)
from ggstab.design.schema import (
    MAX_OBJECTIVES,
    MAX_UNCERTAINTIES,
    MAX_VARIABLES,
    DesignSpecModel,
    UncertaintyModel,
    VariableModel,
)
from ggstab.domain import Case
from ggstab.errors import ConfigError, ConfigIssue
from ggstab.sweep.derived import derived_paths
from ggstab.sweep.load import rate_samples_per_orbit, spec_base, spec_simulation
from ggstab.sweep.paths import NumericPath, resolve
from ggstab.sweep.spec import (
    Derived,
    Distribution,
    Parameter,
    Requirement,
    SweepSimulation,
    SweepSpec,
    ValueList,
)

#: Most cases the one assessment evaluates over the sampled candidates (candidates times
#: draws) without ``force``: the sweep's limit (:data:`~ggstab.sweep.spec.MAX_CASES`).
MAX_EVALUATIONS = 10_000_000
#: Most simulated runs (candidates times draws that could need one) without ``force``.
MAX_SIMULATED = 20_000
#: Most candidates sampled, even with ``force``: every one is kept for the report (a row
#: of the CSV, about 20 numbers), so the result stays within a few hundred MB.
MAX_CANDIDATES = 1_000_000
#: Standard deviations a normal draw's window is taken to span (for the sampling of a
#: simulated start rate), as a sweep takes it.
NORMAL_SIGMAS = 4.0


def load_problem(path: str | Path, *, force: bool = False) -> DesignProblem:
    """Read and validate a design spec, reporting every problem at once.

    Parameters
    ----------
    path : str or Path
        The spec (TOML, with a ``[problem]`` table).
    force : bool, optional
        Allow more than :data:`MAX_EVALUATIONS` cases or :data:`MAX_SIMULATED` runs.

    Returns
    -------
    DesignProblem

    Raises
    ------
    ConfigError
        For the spec (keys named as dotted paths, ``problem.variables[0].low``), or for
        its base config (named by its own path).
    """
    source = str(path)
    data = read_toml(source)
    if "problem" not in data and ("spacecraft" in data or "sweep" in data):
        what = "a sweep spec" if "sweep" in data else "a spacecraft config"
        raise ConfigError(
            source,
            [
                ConfigIssue(
                    "",
                    f"this is {what}, not a design spec: a design spec has a [problem] table "
                    "naming its base config (see the docs: commands/design)",
                )
            ],
        )
    try:
        model = DesignSpecModel.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(
            source, issues_from_pydantic(exc.errors(include_url=False), DesignSpecModel)
        ) from None
    table = model.problem
    # Counted before anything is resolved: each path costs a look-up in the base.
    counts = _counts(model)
    if counts:
        raise ConfigError(source, counts)
    base = spec_base(source, "problem.base", model.problem.base, model.base)
    # The base's [design.set] relations, checked against the base (its own file's keys).
    derived = derived_paths(base, "base." if model.problem.base is None else "")

    issues: list[ConfigIssue] = []
    simulation: SweepSimulation | None = None
    if model.simulation is not None:
        simulation, sim_issues = spec_simulation(model.simulation, base)
        issues += sim_issues
    variables = []
    for n, v in enumerate(table.variables):
        var, found = _variable(v, base, simulation, derived, f"problem.variables[{n}]")
        issues += found
        if var is not None:
            variables.append(var)
    uncertainties = []
    for n, u in enumerate(table.uncertainties):
        key = f"problem.uncertainties[{n}]"
        unc, found = _uncertainty(u, base, simulation, derived, key)
        issues += found
        varied = {v.path.text for v in variables}
        if (
            unc is not None
            and unc.relative
            and unc.path.text not in varied
            and unc.path.base_value == 0.0
        ):
            # nominal * (1 + draw) of a nominal 0 is 0 on every draw: no error at all.
            issues.append(
                ConfigIssue(
                    f"{key}.error",
                    f"a relative error of {unc.path.text}, which is 0 in the base, is 0 on "
                    'every draw (value = nominal * (1 + draw)); give error = "absolute"',
                )
            )
            continue
        if unc is not None:
            uncertainties.append(unc)
    issues += _duplicates("problem.variables", [v.path.text for v in variables])
    issues += _duplicates("problem.uncertainties", [u.path.text for u in uncertainties])
    objectives, found = _objectives(model, base, variables)
    issues += found
    requirement = _requirement(model)
    m = table.uncertainty_samples if uncertainties else 1
    if not uncertainties and "uncertainty_samples" in table.model_fields_set:
        issues.append(
            ConfigIssue(
                "problem.uncertainty_samples",
                f"uncertainty_samples = {table.uncertainty_samples} draws the uncertainties, "
                "but there are none: add [[problem.uncertainties]] or remove it",
            )
        )
    issues += _needs(model, base, requirement, objectives, m)
    if table.sampler == "grid" and table.samples < 2:
        issues.append(
            ConfigIssue(
                "problem.samples",
                f"a grid needs at least 2 points per variable (both ends), got {table.samples}",
            )
        )
    if not issues:
        issues += _work(table.sampler, table.samples, len(variables), m, model, objectives, force)
    if simulation is not None and model.simulation is not None and not issues:
        # The sampling follows the fastest start rate a case can have, as a sweep's.
        faster = rate_samples_per_orbit(
            model.simulation, base, _extremes(variables, uncertainties)
        )
        if faster is not None:
            simulation, sim_issues = spec_simulation(model.simulation, base, faster)
            issues += sim_issues
    if issues:
        raise ConfigError(source, issues)
    parameters = _extremes(variables, uncertainties)
    spec = SweepSpec(
        source=source,
        name=table.name or Path(source).stem,
        mode="grid",
        base=base,
        parameters=tuple(parameters),
        samples=0,
        seed=table.seed,
        requirement=Requirement(),
        simulation=simulation,
        derived=derived,
    )
    return DesignProblem(
        source=source,
        name=spec.name,
        spec=spec,
        variables=tuple(variables),
        objectives=tuple(objectives),
        requirement=requirement,
        uncertainties=tuple(uncertainties),
        samples=table.samples,
        sampler=table.sampler,
        uncertainty_samples=m,
        seed=table.seed,
    )


def _counts(model: DesignSpecModel) -> list[ConfigIssue]:
    """Refuse more variables, uncertainties, objectives or modes than a design takes."""
    table, r = model.problem, model.requirement
    limits = (
        ("problem.variables", len(table.variables), MAX_VARIABLES, "variables"),
        ("problem.uncertainties", len(table.uncertainties), MAX_UNCERTAINTIES, "uncertainties"),
        ("problem.minimize", len(table.minimize), MAX_OBJECTIVES, "objectives to minimize"),
        ("problem.maximize", len(table.maximize), MAX_OBJECTIVES, "objectives to maximize"),
        ("requirement.flexible_modes_hz", len(r.flexible_modes_hz), MAX_UNCERTAINTIES, "modes"),
    )
    return [
        ConfigIssue(key, f"{got} {what}; a design takes at most {most}")
        for key, got, most, what in limits
        if got > most
    ]


def candidate_count(sampler: str, samples: int, dimensions: int) -> int:
    """Return the candidates a search samples: ``samples``, or ``samples ** d`` on a grid."""
    return samples if sampler == "sobol" else samples**dimensions


def _resolved(
    text: str,
    base: Case,
    simulation: SweepSimulation | None,
    derived: tuple[Derived, ...],
    key: str,
) -> tuple[NumericPath | None, list[ConfigIssue]]:
    try:
        numeric = resolve(base, text, simulation)
    except ValueError as exc:
        return None, [ConfigIssue(f"{key}.path", str(exc))]
    setter = next((d for d in derived if d.path.target == numeric.target), None)
    if setter is not None:
        # Its value is the relation's of the variables: set anything else and the two
        # would disagree (with_derived writes the relation's over it).
        names = " or ".join(f"design.{v}" for v in sorted(setter.expression.names))
        instead = f"use the variable ({names})" if names else "it reads no variable"
        return None, [
            ConfigIssue(
                f"{key}.path",
                f"{numeric.text} is set by [design.set] from "
                f"{quoted(setter.expression.text)}; {instead}",
            )
        ]
    if numeric.integer:
        return None, [
            ConfigIssue(
                f"{key}.path",
                f"{numeric.text} takes whole numbers only, and a design searches continuous "
                "numbers: run one design per value",
            )
        ]
    if numeric.target[:2] == ("simulation", "rates") and base.orbit is None:
        return None, [
            ConfigIssue(
                f"{key}.path",
                f"{numeric.text}: initial rates in deg/s need the orbit rate, but the base has "
                "no [orbit] table (add one, e.g. [orbit] altitude_km = 700)",
            )
        ]
    return numeric, []


def _variable(
    v: VariableModel,
    base: Case,
    simulation: SweepSimulation | None,
    derived: tuple[Derived, ...],
    key: str,
) -> tuple[Variable | None, list[ConfigIssue]]:
    numeric, issues = _resolved(v.path, base, simulation, derived, key)
    if not v.low < v.high:
        # Said beside an unknown path: the box is wrong whatever the path.
        return None, [
            *issues,
            ConfigIssue(
                key,
                f"expected low < high, got low = {number(v.low)} and high = {number(v.high)}",
            ),
        ]
    if numeric is None:
        return None, issues
    if not math.isfinite(v.high - v.low):
        return None, [
            ConfigIssue(
                key,
                f"low = {number(v.low)} to high = {number(v.high)} spans more than the "
                "largest float; narrow the box",
            )
        ]
    if numeric.positive and not v.low > 0.0:
        return None, [
            ConfigIssue(f"{key}.low", f"{numeric.text} must be > 0, got {number(v.low)}")
        ]
    if numeric.nonnegative and v.low < 0.0:
        return None, [
            ConfigIssue(f"{key}.low", f"{numeric.text} must be >= 0, got {number(v.low)}")
        ]
    if numeric.bounds is not None:
        low, high = numeric.bounds
        if v.low < low or v.high > high:
            end, given = ("low", v.low) if v.low < low else ("high", v.high)
            return None, [
                ConfigIssue(
                    f"{key}.{end}",
                    f"{numeric.text} must be from {number(low)} to {number(high)}, got "
                    f"{number(given)}",
                )
            ]
    return Variable(numeric, float(v.low), float(v.high)), []


def _uncertainty(
    u: UncertaintyModel,
    base: Case,
    simulation: SweepSimulation | None,
    derived: tuple[Derived, ...],
    key: str,
) -> tuple[Uncertainty | None, list[ConfigIssue]]:
    numeric, issues = _resolved(u.path, base, simulation, derived, key)
    kind = u.distribution
    takes = {
        "normal": ("mean", "std"),
        "uniform": ("low", "high"),
        "truncnormal": ("mean", "std", "low", "high"),
    }[kind]
    said = {
        "normal": "std (and mean, default 0)",
        "uniform": "low and high",
        "truncnormal": "std, low and/or high (and mean, default 0)",
    }[kind]
    for k in ("mean", "std", "low", "high"):
        if getattr(u, k) is not None and k not in takes:
            issues.append(ConfigIssue(f"{key}.{k}", f"{kind} does not take {k}; it takes {said}"))
    if kind == "uniform":
        if u.low is None or u.high is None:
            issues.append(ConfigIssue(key, "uniform needs low and high"))
        elif not u.low < u.high:
            issues.append(
                ConfigIssue(
                    key, f"uniform needs low < high, got {number(u.low)} and {number(u.high)}"
                )
            )
        elif not math.isfinite(u.high - u.low):
            issues.append(ConfigIssue(key, "uniform spans more than the largest float"))
        dist = Distribution("uniform", low=u.low or 0.0, high=u.high or 0.0)
    else:
        mean = u.mean if u.mean is not None else 0.0
        if u.std is None:
            issues.append(ConfigIssue(key, f"{kind} needs std"))
        elif not u.std > 0.0:
            issues.append(ConfigIssue(f"{key}.std", f"expected a spread > 0, got {number(u.std)}"))
        low = u.low if u.low is not None else -math.inf
        high = u.high if u.high is not None else math.inf
        if kind == "truncnormal":
            if u.low is None and u.high is None:
                issues.append(
                    ConfigIssue(
                        key,
                        "truncnormal needs low, high or both (without bounds it is "
                        'distribution = "normal")',
                    )
                )
            elif not low < high:
                issues.append(
                    ConfigIssue(
                        key, f"truncnormal needs low < high, got {number(low)} and {number(high)}"
                    )
                )
        dist = Distribution(kind, mean=mean, std=u.std or 0.0, low=low, high=high)
        if kind == "truncnormal" and not issues:
            from ggstab.sweep.sampling import window_probability

            if not window_probability(dist) > 1e-12:
                issues.append(
                    ConfigIssue(
                        key,
                        f"truncnormal window [{number(low)}, {number(high)}] has probability "
                        f"{window_probability(dist):.3g} under normal(mean = {number(mean)}, "
                        f"std = {number(dist.std)}); check the bounds",
                    )
                )
    if u.error == "relative" and kind != "normal" and dist.low <= -1.0 and not issues:
        issues.append(
            ConfigIssue(
                f"{key}.low",
                f"a relative error of {number(dist.low)} or less leaves nothing of the nominal "
                "value (value = nominal * (1 + draw)); give low > -1",
            )
        )
    if issues or numeric is None:
        return None, issues
    return Uncertainty(numeric, u.error == "relative", dist), []


def _duplicates(key: str, paths: list[str]) -> list[ConfigIssue]:
    return [
        ConfigIssue(key, f"path {dup} is given more than once")
        for dup in sorted({t for t in paths if paths.count(t) > 1})
    ]


def _objectives(
    model: DesignSpecModel, base: Case, variables: list[Variable]
) -> tuple[list[Objective], list[ConfigIssue]]:
    """Return the objectives, checked against the names and the variables' paths."""
    table = model.problem
    issues: list[ConfigIssue] = []
    by_text = {v.path.text: v for v in variables}
    objectives: list[Objective] = []
    seen: set[str] = set()
    for sense, names in (("min", table.minimize), ("max", table.maximize)):
        key = "problem.minimize" if sense == "min" else "problem.maximize"
        for n, name in enumerate(names):
            if name in OBJECTIVES:
                text, label = name, OBJECTIVES[name]
            else:
                try:
                    text = resolve(base, name).text
                except ValueError:
                    text = name
                if text not in by_text:
                    issues.append(
                        ConfigIssue(
                            f"{key}[{n}]",
                            f"unknown objective {quoted(name)}: expected one of "
                            f"{', '.join(OBJECTIVES)}, or a design variable's path "
                            f"({', '.join(by_text) or 'none valid'})",
                        )
                    )
                    continue
                label = text
            if text in seen:
                issues.append(ConfigIssue(f"{key}[{n}]", f"objective {text} is given twice"))
                continue
            seen.add(text)
            objectives.append(Objective(text, sense, label))  # type: ignore[arg-type]
    if not table.minimize and not table.maximize:
        issues.append(
            ConfigIssue(
                "problem.minimize",
                'no objective: give minimize (or maximize), e.g. minimize = ["mass_kg"]',
            )
        )
    return objectives, issues


def _requirement(model: DesignSpecModel) -> DesignRequirement:
    r = model.requirement
    return DesignRequirement(
        min_margin=r.min_margin,
        max_pointing_error_deg=r.max_pointing_error_deg,
        stable_with_drag=bool(r.stable_with_drag),
        min_upright_fraction=r.min_upright_fraction,
        max_settling_days=r.max_settling_days,
        min_pitch_frequency_over_omega=r.min_pitch_frequency_over_omega,
        min_harmonic_gap=r.min_harmonic_gap,
        flexible_modes_hz=tuple(r.flexible_modes_hz),
        min_flexible_ratio=r.min_flexible_ratio,
        confidence=r.confidence,
    )


def simulated_needs(requirement: DesignRequirement, objectives: list[Objective]) -> bool:
    """Whether a requirement or objective is judged on simulated motion."""
    names = {o.name for o in objectives}
    return (
        requirement.min_upright_fraction is not None
        or requirement.max_settling_days is not None
        or bool(names & {"capture", "settling_days"})
    )


def capture_z(confidence: float) -> float:
    """Return the normal quantile of the two-sided interval at ``confidence``.

    ``Φ⁻¹((1 + c) / 2)``: at 0.95 the 1.96 of a sweep's upright fraction (its lower 95 %
    bound, :data:`~ggstab.numerics.proportion.Z95`).
    """
    return NormalDist().inv_cdf((1.0 + confidence) / 2.0)


def _needs(
    model: DesignSpecModel,
    base: Case,
    r: DesignRequirement,
    objectives: list[Objective],
    m: int,
) -> list[ConfigIssue]:
    """Refuse requirements and objectives the base (or the spec) cannot judge."""
    issues = []
    names = {o.name for o in objectives}
    simulated = model.simulation is not None
    if r.max_pointing_error_deg is not None and base.disturbances is None:
        issues.append(
            ConfigIssue(
                "requirement.max_pointing_error_deg",
                f"max_pointing_error_deg = {number(r.max_pointing_error_deg)} needs a pointing "
                "budget: the base names no disturbance ([aero], [srp], [magnetic] or "
                "[[surface]])",
            )
        )
    if r.stable_with_drag and (base.disturbances is None or not base.disturbances.has_aero):
        issues.append(
            ConfigIssue(
                "requirement.stable_with_drag",
                "stable_with_drag = true needs drag: the base names no [aero] table or "
                "[[surface]] drag meets",
            )
        )
    if "pointing_deg" in names and base.disturbances is None:
        issues.append(
            ConfigIssue(
                _objective_key(model, "pointing_deg"),
                "objective pointing_deg needs a pointing budget: the base names no disturbance "
                "([aero], [srp], [magnetic] or [[surface]])",
            )
        )
    if "mass_kg" in names and not base.spacecraft.components:
        issues.append(
            ConfigIssue(
                _objective_key(model, "mass_kg"),
                "objective mass_kg needs a mass model: the base gives its moments of inertia "
                "alone ([[spacecraft.components]] give the mass)",
            )
        )
    wants = []
    if r.min_upright_fraction is not None:
        wants.append(("requirement.min_upright_fraction", "min_upright_fraction"))
    if r.max_settling_days is not None:
        wants.append(("requirement.max_settling_days", "max_settling_days"))
    wants += [
        (_objective_key(model, n), f"objective {n}")
        for n in ("capture", "settling_days")
        if n in names
    ]
    if not simulated:
        issues += [
            ConfigIssue(
                key, f"{what} is judged on simulated motion and needs a [simulation] table"
            )
            for key, what in wants
        ]
    elif not wants:
        issues.append(
            ConfigIssue(
                "simulation",
                "nothing is judged on simulated motion: [simulation] serves "
                "min_upright_fraction, max_settling_days and the objectives capture and "
                "settling_days; remove it",
            )
        )
    settling = r.max_settling_days is not None or "settling_days" in names
    if settling and base.magnetic_dampers is None:
        issues.append(
            ConfigIssue(
                "requirement.max_settling_days"
                if r.max_settling_days is not None
                else _objective_key(model, "settling_days"),
                "settling is the measured settling of magnetic damping, but the base has no "
                '[[damper]] kind = "hysteresis" or "eddy"',
            )
        )
    if r.flexible_modes_hz and base.orbit is None:
        issues.append(
            ConfigIssue(
                "requirement.flexible_modes_hz",
                "flexible modes in Hz are compared with the libration frequencies, which need "
                "the orbit rate: the base has no [orbit] table",
            )
        )
    if "min_flexible_ratio" in model.requirement.model_fields_set and not r.flexible_modes_hz:
        issues.append(
            ConfigIssue(
                "requirement.min_flexible_ratio",
                "min_flexible_ratio qualifies flexible_modes_hz, which is not given",
            )
        )
    f = r.min_upright_fraction
    if f is not None and f > 0.0 and simulated:
        z = capture_z(r.confidence)
        # Every draw upright gives the largest lower bound there is, m / (m + z²).
        best = m / (m + z * z)
        if best < f:
            need = math.ceil(f * z * z / (1.0 - f)) if f < 1.0 else None
            how = (
                f"give [[problem.uncertainties]] (e.g. on simulation.angles_deg) and "
                f"uncertainty_samples >= {need}"
                if need is not None
                else "a lower bound never reaches 1: lower min_upright_fraction"
            )
            issues.append(
                ConfigIssue(
                    "requirement.min_upright_fraction",
                    f"min_upright_fraction = {number(f)} cannot be shown with {m} simulated "
                    f"start{'s' if m > 1 else ''} per candidate: even all upright, the lower "
                    f"bound at confidence {number(r.confidence)} is {best:.3g}; {how}",
                )
            )
    return issues


def _objective_key(model: DesignSpecModel, name: str) -> str:
    """Return the key an objective was given at (``problem.minimize[0]``)."""
    for key in ("minimize", "maximize"):
        names = getattr(model.problem, key)
        if name in names:
            return f"problem.{key}[{names.index(name)}]"
    return "problem"


def _work(
    sampler: str,
    samples: int,
    d: int,
    m: int,
    model: DesignSpecModel,
    objectives: list[Objective],
    force: bool,
) -> list[ConfigIssue]:
    """Refuse a search larger than the limits, counted before anything exists."""
    candidates = candidate_count(sampler, samples, d)
    cases = candidates * m
    how = "fewer samples" if sampler == "sobol" else f"fewer points per variable ({d} variables)"
    if candidates > MAX_CANDIDATES:
        return [
            ConfigIssue(
                "problem.samples",
                f"{candidates} candidates; a design keeps every candidate for its report, "
                f"at most {MAX_CANDIDATES:,} (even with --force): use {how}",
            )
        ]
    issues = []
    if cases > MAX_EVALUATIONS and not force:
        issues.append(
            ConfigIssue(
                "problem.samples",
                f"{candidates} candidates times {m} draws is {cases} cases; the limit is "
                f"{MAX_EVALUATIONS:,} without --force: use {how} or fewer "
                "uncertainty_samples",
            )
        )
    requirement = _requirement(model)
    if simulated_needs(requirement, objectives) and cases > MAX_SIMULATED and not force:
        issues.append(
            ConfigIssue(
                "problem.samples",
                f"up to {cases} simulated runs ({candidates} candidates times {m} draws, "
                "for those that meet the other requirements); the limit is "
                f"{MAX_SIMULATED:,} without --force: use {how} or fewer uncertainty_samples",
            )
        )
    return issues


def _extremes(variables: list[Variable], uncertainties: list[Uncertainty]) -> list[Parameter]:
    """Return every path the search sets, its values the extremes a case can have.

    The variables' first, then the uncertainties' not among them. The values are the
    box's ends, widened by the draws' windows (a normal's over :data:`NORMAL_SIGMAS`
    standard deviations): what the simulation's sampling of a start rate must cover.
    """
    ends: dict[str, tuple[NumericPath, float, float]] = {
        v.path.text: (v.path, v.low, v.high) for v in variables
    }
    for u in uncertainties:
        path, lo, hi = ends.get(u.path.text, (u.path, u.path.base_value, u.path.base_value))
        d = u.distribution
        dlo, dhi = d.low, d.high
        if d.kind != "uniform":
            dlo = max(dlo, d.mean - NORMAL_SIGMAS * d.std)
            dhi = min(dhi, d.mean + NORMAL_SIGMAS * d.std)
        if u.relative:
            corners = [a * (1.0 + b) for a in (lo, hi) for b in (dlo, dhi)]
        else:
            corners = [a + b for a in (lo, hi) for b in (dlo, dhi)]
        ends[u.path.text] = (path, min(corners), max(corners))
    return [
        Parameter(path, values=ValueList(np.array([lo, hi], dtype=np.float64)))
        for path, lo, hi in ends.values()
    ]
