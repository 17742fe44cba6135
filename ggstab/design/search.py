"""Search a design problem's box: sample, filter, and polish a single optimum.

The box is sampled with scrambled Sobol points (:class:`scipy.stats.qmc.Sobol`, seeded
by the problem) or an even grid (both ends included, the last variable fastest), and
every candidate is evaluated (:func:`~ggstab.design.candidates.evaluate_candidates`).

- Several objectives: the Pareto front is the exact non-dominated subset of the
  feasible sampled candidates (sweep-and-filter: exact for the samples, as fine as the
  sampling between them). A candidate dominates another when it is no worse in every
  objective and better in one.
- One objective: the best feasible sample is polished with
  :func:`scipy.optimize.minimize` (``method="SLSQP"``; D. Kraft, *A software package
  for sequential quadratic programming*, DFVLR-FB 88-28, 1988) in the unit box, the
  continuous requirements' slacks (each over its limit's size) as inequality
  constraints. Stability and the simulated requirements are not differentiated: they
  are checked at the polished point. A polished point that misses a requirement is
  walked back toward the sample (bisection on the segment) to the last point that
  meets them all; the sample is kept when the polish finds nothing better.
- Nothing feasible: the binding requirements are named, those no sampled candidate
  meets alone or, when each is met by some, the fewest whose removal leaves a
  candidate meeting the rest (removed greedily, each time the one that frees the
  most candidates).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

from ggstab.design.candidates import Check, Evaluation, checks, draws, evaluate_candidates
from ggstab.design.load import candidate_count
from ggstab.design.problem import DesignProblem
from ggstab.design.result import ACTIVE_RTOL, Design, DesignResult, Slack

#: The binding "requirement" when no sampled candidate is a body (every one has a
#: number a config refuses): the box must be narrowed.
INVALID = "valid"
#: How a single objective's sample is polished, in words (the report's method).
POLISH = (
    "polished by SLSQP (scipy.optimize.minimize) in the box, the continuous requirements "
    "as constraints"
)
#: Objectives read from simulated motion: not differentiated, so not polished.
SIMULATED_OBJECTIVES = ("capture", "settling_days")
#: The polish's iterations at most (SLSQP's ``maxiter``).
POLISH_ITERATIONS = 100
#: Its objective's tolerance (SLSQP's ``ftol``), on the objective over its size.
POLISH_FTOL = 1e-12
#: Bisection steps from a polished point that misses a requirement back to the sample:
#: the last one that meets them all is within 2**-48 of the segment's length.
BISECTION_STEPS = 48
#: The constraint value SLSQP sees where a slack has no value (an invalid or unstable
#: case): far outside, in units of the limit's size.
OUTSIDE = -1e3


def sample_box(problem: DesignProblem) -> np.ndarray:
    """Return the sampled candidates' variable values, shape (n, d), in the keys' units."""
    lo = np.array([v.low for v in problem.variables])
    hi = np.array([v.high for v in problem.variables])
    d = lo.size
    if problem.sampler == "grid":
        axes = [np.linspace(v.low, v.high, problem.samples) for v in problem.variables]
        mesh = np.meshgrid(*axes, indexing="ij")  # the last variable fastest
        return np.stack([g.ravel() for g in mesh], axis=1)
    from scipy.stats import qmc

    # seed=, not rng= (scipy 1.15+): the oldest scipy the package accepts is 1.11.
    sobol = qmc.Sobol(d, scramble=True, seed=np.random.default_rng(problem.seed))
    with warnings.catch_warnings():
        # A count that is not a power of 2 loses some balance, not correctness.
        warnings.filterwarnings("ignore", message=".*balance properties.*")
        u = sobol.random(problem.samples)
    return np.asarray(lo + u * (hi - lo))


def search(
    problem: DesignProblem, progress: Callable[[float], None] | None = None
) -> DesignResult:
    """Search a design problem.

    Parameters
    ----------
    problem : DesignProblem
    progress : callable, optional
        Called with the fraction of the sampled candidates evaluated (0 to 1; the
        polish follows).

    Returns
    -------
    DesignResult
    """
    x = sample_box(problem)
    errors = draws(problem)
    ev = evaluate_candidates(problem, x, errors=errors, progress=progress)
    wanted = checks(problem)
    feasible = ev.feasible
    objective = _minimized(problem, ev)
    cases, runs = ev.cases, ev.runs
    optimum: Design | None = None
    front: tuple[Design, ...] = ()
    on_front = np.zeros(x.shape[0], dtype=bool)
    note = ""
    if feasible.any():
        if len(problem.objectives) == 1:
            # A feasible candidate without the objective's number is no optimum.
            scores = np.where(np.isnan(objective[:, 0]), np.inf, objective[:, 0])
            best = int(np.flatnonzero(feasible)[np.argmin(scores[feasible])])
            sample = _design(problem, ev, best, wanted)
            optimum, extra_cases, extra_runs, note = _polish(problem, ev, best, sample, errors)
            cases += extra_cases
            runs += extra_runs
        else:
            idx = np.flatnonzero(feasible)
            keep = idx[non_dominated(objective[idx])]
            keep = keep[np.lexsort(objective[keep].T[::-1])]
            on_front[keep] = True
            front = tuple(_design(problem, ev, int(i), wanted) for i in keep)
            optimum = front[0]
    binding = () if feasible.any() else binding_requirements(ev)
    if not ev.valid.any():
        # No candidate is a body at all: the box, not a requirement, is what binds.
        binding = (INVALID,)
    candidates: dict[str, np.ndarray] = {
        v.path.text: x[:, k] for k, v in enumerate(problem.variables)
    }
    for o in problem.objectives:
        candidates.setdefault(o.name, ev.objectives[o.name])
    for name, s in ev.slacks.items():
        candidates[f"value_{name}"] = ev.values[name]
        candidates[f"slack_{name}"] = s
    candidates["valid"] = ev.valid
    candidates["feasible"] = feasible
    candidates["on_front"] = on_front
    return DesignResult(
        problem=problem,
        optimum=optimum,
        front=front,
        candidates=candidates,
        binding=binding,
        evaluations=cases,
        simulated=runs,
        method=_method(problem, ev, note),
    )


def non_dominated(objectives: np.ndarray) -> np.ndarray:
    """Return the indices of the rows no other row dominates (all objectives minimized).

    Row a dominates row b when ``a <= b`` in every column and ``a < b`` in one. The rows
    are visited in lexicographic order, in which no row dominates one before it, so a
    row is on the front exactly when no front member found so far dominates it
    (domination is transitive). Equal rows are all kept.

    Parameters
    ----------
    objectives : ndarray, shape (n, k)

    Returns
    -------
    ndarray of int
        Ascending.
    """
    f = np.asarray(objectives, dtype=np.float64)
    order = np.lexsort(f.T[::-1])
    members: list[int] = []
    block = np.empty((0, f.shape[1]))
    for i in order:
        row = f[i]
        if block.size and np.any(np.all(block <= row, axis=1) & np.any(block < row, axis=1)):
            continue
        members.append(int(i))
        block = f[members]
    return np.sort(np.asarray(members, dtype=np.intp))


def binding_requirements(ev: Evaluation) -> tuple[str, ...]:
    """Return the requirements that bind when no candidate meets them all.

    Those no candidate meets alone (among the candidates it was judged for: a
    simulated requirement only for the simulated ones); when each is met by some, the
    fewest found by removing, one at a time, the requirement whose removal leaves the
    most candidates meeting the rest.
    """
    met = {k: np.asarray(s >= 0.0) for k, s in ev.slacks.items()}
    known = {k: ~np.isnan(s) for k, s in ev.slacks.items()}
    never = tuple(k for k in met if known[k].any() and not met[k].any())
    if never:
        return never
    left = dict(met)
    removed: list[str] = []
    while left:
        counts = {}
        for k in left:
            rest = [v for j, v in left.items() if j != k]
            ok = np.logical_and.reduce(rest) if rest else np.ones_like(left[k])
            counts[k] = int(np.count_nonzero(ok))
        pick = max(counts, key=lambda k: (counts[k], -int(np.count_nonzero(left[k]))))
        removed.append(pick)
        del left[pick]
        if counts[pick] > 0:
            break
    return tuple(removed)


def _minimized(problem: DesignProblem, ev: Evaluation) -> np.ndarray:
    """Return the objectives as columns to minimize (a maximized one negated)."""
    cols = []
    for o in problem.objectives:
        v = np.asarray(ev.objectives[o.name], dtype=np.float64)
        cols.append(v if o.sense == "min" else -v)
    return np.stack(cols, axis=1)


def _design(problem: DesignProblem, ev: Evaluation, i: int, wanted: tuple[Check, ...]) -> Design:
    """Return candidate ``i`` of an evaluation as a Design."""
    slacks = []
    for ch in wanted:
        s = float(ev.slacks[ch.name][i])
        size = abs(ch.limit) if ch.limit != 0.0 else 1.0
        active = bool(0.0 <= s <= ACTIVE_RTOL * size)
        slacks.append(Slack(ch.name, ch.limit, float(ev.values[ch.name][i]), s, active, ch.unit))
    return Design(
        variables={v.path.text: float(ev.x[i, k]) for k, v in enumerate(problem.variables)},
        objectives={o.name: float(ev.objectives[o.name][i]) for o in problem.objectives},
        slacks=tuple(slacks),
    )


def _polish(
    problem: DesignProblem,
    ev: Evaluation,
    best: int,
    sample: Design,
    errors: dict[str, np.ndarray],
) -> tuple[Design, int, int, str]:
    """Polish the best feasible sample with SLSQP; return the design, cases, runs, a note."""
    from scipy.optimize import minimize

    if problem.objectives[0].name in SIMULATED_OBJECTIVES:
        return sample, 0, 0, "kept, not polished: its objective is judged on simulated motion"
    lo = np.array([v.low for v in problem.variables])
    hi = np.array([v.high for v in problem.variables])
    span = hi - lo
    wanted = checks(problem)
    cont = [ch for ch in wanted if ch.continuous]
    sense = 1.0 if problem.objectives[0].sense == "min" else -1.0
    name = problem.objectives[0].name
    f0 = float(ev.objectives[name][best])
    scale = abs(f0) if f0 != 0.0 and math.isfinite(f0) else 1.0
    cache: dict[bytes, Evaluation] = {}
    spent = [0, 0]

    def at(u: np.ndarray, simulate: bool = False) -> Evaluation:
        u = np.clip(np.asarray(u, dtype=np.float64), 0.0, 1.0)
        key = u.tobytes() + bytes([simulate])
        if key not in cache:
            found = evaluate_candidates(problem, lo + u * span, simulate=simulate, errors=errors)
            spent[0] += found.cases
            spent[1] += found.runs
            cache[key] = found
        return cache[key]

    def fun(u: np.ndarray) -> float:
        v = float(at(u).objectives[name][0])
        return sense * v / scale if math.isfinite(v) else math.inf

    def constraint(ch: Check) -> Callable[[np.ndarray], float]:
        size = abs(ch.limit) if ch.limit != 0.0 else 1.0

        def g(u: np.ndarray) -> float:
            s = float(at(u).slacks[ch.name][0]) / size
            return s if math.isfinite(s) else OUTSIDE

        return g

    u0 = (ev.x[best] - lo) / span
    options: Any = {"maxiter": POLISH_ITERATIONS, "ftol": POLISH_FTOL}
    # SLSQP's inequality constraints: g(u) >= 0 (typed loosely: the stubs want a TypedDict).
    constraints: Any = [{"type": "ineq", "fun": constraint(ch)} for ch in cont]
    with np.errstate(all="ignore"), warnings.catch_warnings():
        # SLSQP's own messages (a bound met exactly, a line search ended) are in its result.
        warnings.simplefilter("ignore", RuntimeWarning)
        res = minimize(
            fun,
            u0,
            method="SLSQP",
            bounds=[(0.0, 1.0)] * u0.size,
            constraints=constraints,
            options=options,
        )
    u1 = np.clip(np.asarray(res.x, dtype=np.float64), 0.0, 1.0)

    linear = [ch.name for ch in wanted if not ch.simulated]

    def ok(u: np.ndarray) -> bool:
        """Whether the point meets every requirement judged without simulating."""
        found = at(u)
        return all(bool(found.slacks[k][0] >= 0.0) for k in linear)

    if not ok(u1):
        # Walk back toward the sample: the last point of the segment meeting them all.
        good, bad = 0.0, 1.0
        for _ in range(BISECTION_STEPS):
            mid = 0.5 * (good + bad)
            if ok(u0 + mid * (u1 - u0)):
                good = mid
            else:
                bad = mid
        u1 = np.clip(u0 + good * (u1 - u0), 0.0, 1.0)
        walked = True
    else:
        walked = False
    final = at(u1, problem.spec.simulation is not None)
    v1 = float(final.objectives[name][0])
    better = bool(final.feasible[0]) and math.isfinite(v1) and sense * v1 < sense * f0
    if not better:
        return sample, spent[0], spent[1], f"kept: {POLISH} found nothing better"
    how = f"{POLISH}, then walked back toward the sample to meet every requirement"
    return _design(problem, final, 0, wanted), spent[0], spent[1], how if walked else POLISH


def _method(problem: DesignProblem, ev: Evaluation, note: str) -> str:
    """Return how the answer was found, in words."""
    d = len(problem.variables)
    n = candidate_count(problem.sampler, problem.samples, d)
    box = f"the box of {d} variable{'s' if d > 1 else ''}"
    if problem.sampler == "grid":
        text = (
            f"{n} candidates on an even grid of {problem.samples} points per variable over {box}"
        )
    else:
        text = f"{n} scrambled Sobol points (seed {problem.seed}) over {box}"
    m = problem.uncertainty_samples
    c = problem.requirement.confidence
    if problem.uncertainties:
        k = len(problem.uncertainties)
        text += (
            f", each at the same {m} draws of {k} uncertaint{'ies' if k > 1 else 'y'} "
            f"(requirements held on at least {c:g} of them)"
        )
        if all(u.path.target[0] == "simulation" for u in problem.uncertainties):
            text += ", which move the simulation's start only: each candidate assessed once"
    if problem.spec.simulation is not None:
        text += f"; {int(ev.simulated.sum())} candidates meeting the linear requirements simulated"
    if len(problem.objectives) > 1:
        text += (
            "; the Pareto front is the exact non-dominated subset of the feasible samples "
            "(sweep-and-filter)"
        )
    elif note:
        text += f"; the best feasible sample {note}"
    return text
