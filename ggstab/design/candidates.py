"""Evaluate design candidates: objectives and every requirement's value and slack.

Each of n candidates (a row of variable values) is evaluated at the same m draws of
the uncertainties (common random numbers: :func:`draws`, seeded by the problem), as
n × m cases of the problem's sweep: the values by path text, with what the base's
design variables derive (:func:`~ggstab.sweep.derived.with_derived`), through the one
assessment (:func:`~ggstab.sweep.evaluate.evaluate_chunk`). Only the candidates that
meet every requirement judged on the linear columns are simulated
(:func:`~ggstab.sweep.simulation.simulate_chunk`), and only when a requirement or an
objective needs the motion (capture, measured settling).

Requirements hold at the problem's confidence c: a per-case number must satisfy its
limit on at least ⌈c m⌉ of the m draws, so its value is that order statistic of the
draws (the ⌈c m⌉-th largest for a minimum, the ⌈c m⌉-th smallest for a maximum); a
case without the number (invalid, not stable) fails it. Stability is the fraction of
the draws stable, at least c. Capture is the lower end of the Wilson interval of the
upright fraction at confidence c (:func:`~ggstab.numerics.proportion.wilson_interval`).
Objectives are taken the same way, in their own bad direction (a minimized mass at the
upper order statistic); capture's objective is the upright fraction itself.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ggstab.design.load import capture_z
from ggstab.design.problem import DesignProblem
from ggstab.numerics.proportion import wilson_interval
from ggstab.sweep.derived import with_derived
from ggstab.sweep.evaluate import evaluate_chunk
from ggstab.sweep.run import BUDGET_CHUNK, DEFAULT_CHUNK
from ggstab.sweep.sampling import draw
from ggstab.sweep.variants import mass_model

#: The libration modes' frequency columns.
FREQUENCY_COLUMNS = (
    "pitch_frequency_over_omega",
    "roll_yaw_1_frequency_over_omega",
    "roll_yaw_2_frequency_over_omega",
)


@dataclass(frozen=True)
class Check:
    """One requirement a problem sets.

    Attributes
    ----------
    name : str
        Its key (``stable`` for the stability every design needs).
    sense : {"min", "max"}
        Whether the value must be at least (``min``) or at most the limit.
    limit : float
    unit : str
    continuous : bool
        Whether its slack moves continuously with the variables (the polish may use it
        as a constraint).
    simulated : bool
        Judged on the simulated motion.
    """

    name: str
    sense: str
    limit: float
    unit: str
    continuous: bool
    simulated: bool


def checks(problem: DesignProblem) -> tuple[Check, ...]:
    """Return the requirements the problem sets, ``stable`` first, in the spec's order."""
    r = problem.requirement
    out = [Check("stable", "min", r.confidence, "", False, False)]
    if r.min_margin is not None:
        out.append(Check("min_margin", "min", r.min_margin, "", True, False))
    if r.max_pointing_error_deg is not None:
        out.append(
            Check("max_pointing_error_deg", "max", r.max_pointing_error_deg, "deg", True, False)
        )
    if r.stable_with_drag:
        out.append(Check("stable_with_drag", "min", r.confidence, "", False, False))
    if r.min_upright_fraction is not None:
        out.append(Check("min_upright_fraction", "min", r.min_upright_fraction, "", False, True))
    if r.max_settling_days is not None:
        out.append(Check("max_settling_days", "max", r.max_settling_days, "days", False, True))
    if r.min_pitch_frequency_over_omega is not None:
        out.append(
            Check(
                "min_pitch_frequency_over_omega",
                "min",
                r.min_pitch_frequency_over_omega,
                "Ω",
                True,
                False,
            )
        )
    if r.min_harmonic_gap is not None:
        out.append(Check("min_harmonic_gap", "min", r.min_harmonic_gap, "Ω", True, False))
    if r.flexible_modes_hz:
        out.append(Check("min_flexible_ratio", "min", r.min_flexible_ratio, "", True, False))
    return tuple(out)


@dataclass(frozen=True)
class Evaluation:
    """What n candidates achieve.

    Attributes
    ----------
    x : ndarray, shape (n, d)
        The candidates' variable values, in the keys' units.
    objectives : dict of str to ndarray
        Each objective's value per candidate, by name (NaN where not known: a capture
        of a candidate not simulated).
    values, slacks : dict of str to ndarray
        Each requirement's value at the confidence and its slack (>= 0 met), by
        :attr:`Check.name`; NaN for a simulated requirement of a candidate not
        simulated (it failed a linear one).
    simulated : ndarray of bool, shape (n,)
        Which candidates were simulated.
    valid : ndarray of bool, shape (n,)
        Which candidates are bodies on every draw (no number a config refuses, as a
        length <= 0 or beyond its range; a sweep's invalid case): an invalid one is no
        design, whatever its requirements' values say.
    cases : int
        Cases the assessment evaluated: n × m, or n when the draws move the
        simulation's start only (each candidate is assessed once).
    runs : int
        Of these, the ones simulated.
    """

    x: np.ndarray
    objectives: dict[str, np.ndarray]
    values: dict[str, np.ndarray]
    slacks: dict[str, np.ndarray]
    simulated: np.ndarray
    valid: np.ndarray
    cases: int
    runs: int

    @property
    def feasible(self) -> np.ndarray:
        """Which candidates meet every requirement."""
        met = np.ones(self.x.shape[0], dtype=bool)
        for s in self.slacks.values():
            met &= s >= 0.0
        return met


def draws(problem: DesignProblem) -> dict[str, np.ndarray]:
    """Return the uncertainties' m draws, by path text: the same for every candidate.

    One stream, ``SeedSequence(seed)``, drawn in the spec's order, so a problem's draws
    depend on its seed and its uncertainties only.
    """
    m = problem.uncertainty_samples
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(problem.seed)))
    return {u.path.text: draw(u.distribution, rng, m) for u in problem.uncertainties}


def case_values(
    problem: DesignProblem, x: np.ndarray, errors: dict[str, np.ndarray]
) -> dict[str, np.ndarray]:
    """Return the n × m cases' values by path text (candidate-major), before derivation.

    A variable's value repeats over its candidate's m draws; an uncertainty's path
    holds ``nominal * (1 + draw)`` (relative) or ``nominal + draw``, the nominal being
    the candidate's variable value, else the base's.
    """
    n = x.shape[0]
    m = problem.uncertainty_samples
    values = {v.path.text: np.repeat(x[:, k], m) for k, v in enumerate(problem.variables)}
    for u in problem.uncertainties:
        nominal = values.get(u.path.text, np.full(n * m, u.path.base_value))
        e = np.tile(errors[u.path.text], n)
        values[u.path.text] = nominal * (1.0 + e) if u.relative else nominal + e
    return values


def at_confidence(per_case: np.ndarray, sense: str, confidence: float, m: int) -> np.ndarray:
    """Return per candidate the value held on at least ⌈c m⌉ of its m draws.

    Parameters
    ----------
    per_case : ndarray, shape (n * m,)
        Candidate-major; NaN where a case has no value (it fails).
    sense : {"min", "max"}
        ``min``: the ⌈c m⌉-th largest (the value at least that many draws reach);
        ``max``: the ⌈c m⌉-th smallest.
    confidence : float
    m : int

    Returns
    -------
    ndarray, shape (n,)
        ±inf where fewer than ⌈c m⌉ draws have a value.
    """
    # The tolerance keeps c m = 19.000000000000004 (0.95 × 20) at 19 draws, not 20.
    k = max(1, math.ceil(confidence * m - 1e-9))
    bad = -np.inf if sense == "min" else np.inf
    v = np.where(np.isnan(per_case), bad, per_case).reshape(-1, m)
    ordered = np.sort(v, axis=1)
    return ordered[:, m - k] if sense == "min" else ordered[:, k - 1]


def evaluate_candidates(
    problem: DesignProblem,
    x: np.ndarray,
    *,
    simulate: bool = True,
    errors: dict[str, np.ndarray] | None = None,
    progress: Callable[[float], None] | None = None,
) -> Evaluation:
    """Evaluate candidates: objectives, requirement values and slacks.

    Parameters
    ----------
    problem : DesignProblem
    x : ndarray, shape (n, d)
        Variable values (keys' units), one candidate a row, in the problem's order.
    simulate : bool, optional
        False leaves the simulated requirements and objectives NaN (the polish's
        steps, whose simulated requirements are checked at its end).
    errors : dict, optional
        The draws (:func:`draws`; computed when not given).
    progress : callable, optional
        Called with the fraction of the candidates done.

    Returns
    -------
    Evaluation
    """
    x = np.asarray(x, dtype=np.float64).reshape(-1, len(problem.variables))
    n = x.shape[0]
    m = problem.uncertainty_samples
    spec = problem.spec
    errors = draws(problem) if errors is None else errors
    c = problem.requirement.confidence
    wanted = checks(problem)
    names = {o.name for o in problem.objectives}
    need_margin = problem.requirement.min_margin is not None or "margin" in names
    need_aero = problem.requirement.stable_with_drag
    need_budget = (
        problem.requirement.max_pointing_error_deg is not None
        or "pointing_deg" in names
        or need_aero
    )
    need_sim = simulate and spec.simulation is not None
    # A sweep's chunk sizes: memory grows with the cases of a chunk (a pointing budget's
    # are about 0.3 MB each), never with the candidates.
    linear = BUDGET_CHUNK if spec.base.disturbances is not None else DEFAULT_CHUNK
    # Draws of the simulation's start alone leave every linear number unchanged: each
    # candidate is assessed once and its numbers stand for all its m draws.
    starts_only = all(u.path.target[0] == "simulation" for u in problem.uncertainties)
    per_linear = 1 if starts_only else m
    per_chunk = max(1, linear // per_linear)
    rows: dict[str, list[np.ndarray]] = {}
    for start in range(0, n, per_chunk):
        part = x[start : start + per_chunk]
        if starts_only:
            nominal = {v.path.text: part[:, k] for k, v in enumerate(problem.variables)}
            values = with_derived(spec, nominal)
        else:
            values = with_derived(spec, case_values(problem, part, errors))
        # A box beyond what a config accepts (a derived length of 1e308) overflows in
        # the mass model: such a case is invalid, said as such, not a warning.
        with np.errstate(over="ignore", invalid="ignore"):
            _, _, cols = evaluate_chunk(
                spec, values, margins=need_margin, budget=need_budget, aero=need_aero
            )
            found = _per_case(problem, values, cols, part.shape[0] * per_linear, need_budget)
        for key, col in found.items():
            rows.setdefault(key, []).append(np.repeat(col, m // per_linear))
        if progress is not None:
            progress(min(1.0, (start + part.shape[0]) / max(n, 1)) * (0.5 if need_sim else 1.0))
    case = {k: np.concatenate(v) for k, v in rows.items()}
    values_at: dict[str, np.ndarray] = {}
    for ch in wanted:
        if ch.simulated:
            continue
        if ch.name in ("stable", "stable_with_drag"):
            # The share of the draws stable (with drag's stiffness): met at c.
            values_at[ch.name] = case[ch.name].reshape(n, m).mean(axis=1)
        else:
            values_at[ch.name] = at_confidence(case[ch.name], ch.sense, c, m)
    slacks = {ch.name: _slack(ch, values_at[ch.name]) for ch in wanted if not ch.simulated}
    objectives: dict[str, np.ndarray] = {}
    by_text = {v.path.text: k for k, v in enumerate(problem.variables)}
    for o in problem.objectives:
        if o.name in by_text:
            objectives[o.name] = x[:, by_text[o.name]].copy()
        elif o.name in ("mass_kg", "pointing_deg", "margin"):
            column = {"mass_kg": "mass_kg", "pointing_deg": "max_pointing_error_deg"}.get(
                o.name, "min_margin"
            )
            # A minimized objective at its bad end: the upper order statistic.
            objectives[o.name] = at_confidence(
                case[column], "max" if o.sense == "min" else "min", c, m
            )
        else:
            objectives[o.name] = np.full(n, np.nan)
    simulated = np.zeros(n, dtype=bool)
    runs = 0
    sim_checks = [ch for ch in wanted if ch.simulated]
    if spec.simulation is not None:
        for ch in sim_checks:
            values_at[ch.name] = np.full(n, np.nan)
            slacks[ch.name] = np.full(n, np.nan)
    if need_sim:
        cheap = np.ones(n, dtype=bool)
        for ch in wanted:
            if not ch.simulated:
                cheap &= slacks[ch.name] >= 0.0
        simulated = cheap
        runs = _simulate(problem, x, errors, case, simulated, values_at, objectives, progress)
        for ch in sim_checks:
            slacks[ch.name] = np.where(simulated, _slack(ch, values_at[ch.name]), np.nan)
    if progress is not None:
        progress(1.0)
    order = [ch.name for ch in wanted]
    return Evaluation(
        x=x,
        objectives=objectives,
        values={k: values_at[k] for k in order},
        slacks={k: slacks[k] for k in order},
        simulated=simulated,
        valid=np.asarray(case["valid"].reshape(n, m).all(axis=1), dtype=bool),
        cases=n * per_linear,
        runs=runs,
    )


def _slack(ch: Check, value: np.ndarray) -> np.ndarray:
    """Return the signed distance inside the limit (``value - limit`` for a minimum)."""
    with np.errstate(invalid="ignore"):
        return np.asarray(value - ch.limit if ch.sense == "min" else ch.limit - value)


def _per_case(
    problem: DesignProblem,
    values: dict[str, np.ndarray],
    cols: dict[str, np.ndarray],
    rows: int,
    budget: bool,
) -> dict[str, np.ndarray]:
    """Return a chunk's per-case numbers the requirements and objectives read."""
    r = problem.requirement
    valid = np.asarray(cols["valid"], dtype=bool)
    out = {"valid": valid, "stable": valid & np.asarray(cols["stable"], dtype=bool)}
    out["min_margin"] = np.where(valid, np.asarray(cols["margin"], dtype=np.float64), np.nan)
    freq = np.stack([np.asarray(cols[k], dtype=np.float64) for k in FREQUENCY_COLUMNS])
    freq = np.where(valid, freq, np.nan)
    out["min_pitch_frequency_over_omega"] = freq[0]
    # |f - n| for the nearest multiple n >= 1 of the orbit rate, the worst mode's.
    nearest = np.maximum(np.round(freq), 1.0)
    out["min_harmonic_gap"] = np.min(np.abs(freq - nearest), axis=0)
    if r.flexible_modes_hz:
        omega = np.asarray(cols["omega_rad_s"], dtype=np.float64)
        highest_hz = np.max(freq, axis=0) * omega / (2.0 * np.pi)
        with np.errstate(divide="ignore", invalid="ignore"):
            out["min_flexible_ratio"] = min(r.flexible_modes_hz) / highest_hz
    if budget:
        from ggstab.sweep.pointing_columns import WORST_COLUMN

        # No budget (not stable, invalid) is no value: it fails.
        out["max_pointing_error_deg"] = np.asarray(cols[WORST_COLUMN], dtype=np.float64)
    if r.stable_with_drag:
        from ggstab.sweep.pointing_columns import AERO_COLUMNS

        # Stable with drag's stiffness too (check --aero); no budget is not stable.
        out["stable_with_drag"] = out["stable"] & np.asarray(cols[AERO_COLUMNS[0]], dtype=bool)
    if any(o.name == "mass_kg" for o in problem.objectives):
        mass = mass_model(problem.spec, values, rows).mass_kg
        assert mass is not None  # load requires a mass model for this objective
        out["mass_kg"] = np.where(valid, mass, np.nan)
    return out


def _simulate(
    problem: DesignProblem,
    x: np.ndarray,
    errors: dict[str, np.ndarray],
    case: dict[str, np.ndarray],
    chosen: np.ndarray,
    values_at: dict[str, np.ndarray],
    objectives: dict[str, np.ndarray],
    progress: Callable[[float], None] | None,
) -> int:
    """Simulate the chosen candidates' draws; fill the simulated values. Return the runs."""
    from ggstab.sweep.run import chunk_cases
    from ggstab.sweep.simulation import SETTLE_DAYS, simulate_chunk

    spec = problem.spec
    m = problem.uncertainty_samples
    c = problem.requirement.confidence
    idx = np.flatnonzero(chosen)
    if not idx.size:
        return 0
    per_chunk = max(1, chunk_cases(spec) // m)
    runs = 0
    upright = np.zeros((idx.size, m), dtype=bool)
    settle = np.full((idx.size, m), np.nan)
    for start in range(0, idx.size, per_chunk):
        part = idx[start : start + per_chunk]
        values = with_derived(spec, case_values(problem, x[part], errors))
        # The linear evaluation's bodies: the cases simulate_chunk runs.
        valid = case["valid"].reshape(-1, m)[part].ravel()
        runs += int(np.count_nonzero(valid))
        found = simulate_chunk(spec, values, {"valid": valid})
        # An empty cell (not simulated, or ending about no equilibrium) is not upright.
        up = np.ma.filled(found["sim_upright"], False).astype(bool)
        upright[start : start + part.size] = up.reshape(-1, m)
        if SETTLE_DAYS in found:
            settle[start : start + part.size] = np.asarray(found[SETTLE_DAYS]).reshape(-1, m)
        if progress is not None:
            progress(0.5 + 0.5 * (start + part.size) / idx.size)
    count = upright.sum(axis=1)
    r = problem.requirement
    if r.min_upright_fraction is not None:
        z = capture_z(c)
        values_at["min_upright_fraction"][idx] = [wilson_interval(int(k), m, z)[0] for k in count]
    if r.max_settling_days is not None:
        values_at["max_settling_days"][idx] = at_confidence(settle.ravel(), "max", c, m)
    if "capture" in objectives:
        objectives["capture"][idx] = count / m
    if "settling_days" in objectives:
        sense = next(o.sense for o in problem.objectives if o.name == "settling_days")
        objectives["settling_days"][idx] = at_confidence(
            settle.ravel(), "max" if sense == "min" else "min", c, m
        )
    return runs
