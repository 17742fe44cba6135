"""Design results built by hand, for the tests of ggstab design's outputs.

The outputs (report, JSON, CSV, the Pareto picture, the optimum's config) are tested
against DesignResult objects whose every number the test knows, independently of the
search that makes them in a run.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ggstab.design.problem import DesignProblem, DesignRequirement, Objective, Variable
from ggstab.design.result import ACTIVE_RTOL, Design, DesignResult, Slack
from ggstab.sweep.load import load_spec

#: A 3U bus, a rod boom above its top face and a tip mass at the boom's end.
BASE = """
[spacecraft]
name = "3U boom"
[[spacecraft.components]]
name = "bus"
shape = "box"
mass_kg = 4.0
size_m = [0.12, 0.10, 0.34]
[[spacecraft.components]]
name = "boom"
shape = "rod"
mass_kg = 0.05
length_m = 0.5
position_m = [0.0, 0.0, 0.42]
[[spacecraft.components]]
name = "tip"
shape = "point"
mass_kg = 0.2
position_m = [0.0, 0.0, 0.67]
[orbit]
altitude_km = 550.0
"""

TIP = "spacecraft.components.tip.mass_kg"
LENGTH = "spacecraft.components.boom.length_m"


def spec_file(tmp_path: Path, base: str = BASE, paths: tuple[str, ...] = (TIP, LENGTH)) -> Path:
    """Write a base and a sweep spec over ``paths`` (at 1, a placeholder) beside it."""
    (tmp_path / "base.toml").write_text(base, encoding="utf-8")
    text = '[sweep]\nname = "3U boom sizing"\nbase = "base.toml"\nmode = "zip"\n'
    for p in paths:
        text += f'[[sweep.parameters]]\npath = "{p}"\nvalues = [1.0]\n'
    path = tmp_path / "spec.toml"
    path.write_text(text, encoding="utf-8")
    return path


def problem(
    tmp_path: Path,
    objectives: tuple[str, ...] = ("mass_kg", LENGTH),
    base: str = BASE,
    paths: tuple[str, ...] = (TIP, LENGTH),
    bounds: tuple[tuple[float, float], ...] = ((0.05, 0.5), (0.1, 1.5)),
    name: str = "3U boom sizing",
) -> DesignProblem:
    """Return a problem over the tip mass and boom length (or ``paths``) of ``base``."""
    spec = load_spec(spec_file(tmp_path, base, paths))
    by_text = {p.path.text: p.path for p in spec.parameters}
    variables = tuple(
        Variable(by_text[p], lo, hi) for p, (lo, hi) in zip(paths, bounds, strict=True)
    )
    labels = {"mass_kg": "total mass (kg)", LENGTH: "boom length (m)", "margin": "margin"}
    objs = tuple(
        Objective(o, "max" if o == "margin" else "min", labels.get(o, o)) for o in objectives
    )
    return DesignProblem(
        source=str(tmp_path / "design.toml"),
        name=name,
        spec=spec,
        variables=variables,
        objectives=objs,
        requirement=DesignRequirement(min_margin=0.5),
        samples=64,
    )


def _model(tip: np.ndarray, length: np.ndarray) -> dict[str, np.ndarray]:
    # Made-up but monotone numbers: mass grows with both, the margin with m L^2.
    mass = 4.0 + 0.1 * length + tip
    margin = tip * length**2 / (tip * length**2 + 0.02)
    return {"mass_kg": mass, LENGTH: length, "margin": margin}


def _slacks(margin: float) -> tuple[Slack, ...]:
    s = margin - 0.5
    return (
        Slack("stable", 0.0, margin, margin, False, ""),
        Slack("min_margin", 0.5, margin, s, abs(s) <= ACTIVE_RTOL * 0.5, ""),
    )


def _design(p: DesignProblem, values: dict[str, float], cols: dict[str, float]) -> Design:
    objectives = {o.name: cols[o.name] for o in p.objectives}
    return Design(dict(values), objectives, _slacks(cols["margin"]))


def result(
    tmp_path: Path,
    objectives: tuple[str, ...] = ("mass_kg", LENGTH),
    *,
    feasible: bool = True,
    n: int = 64,
    name: str = "3U boom sizing",
    method: str = "sweep-and-filter of 64 Sobol candidates",
) -> DesignResult:
    """Return a result of ``n`` candidates over the tip mass and the boom length.

    With ``feasible=False`` the requirement is raised out of reach (no candidate meets
    it) and ``min_margin`` is named as binding.
    """
    p = problem(tmp_path, objectives, name=name)
    rng = np.random.default_rng(7)
    tip = rng.uniform(0.05, 0.5, n)
    length = rng.uniform(0.1, 1.5, n)
    cols = _model(tip, length)
    ok = cols["margin"] >= (0.5 if feasible else 2.0)
    minimize = [np.where(o.sense == "min", 1.0, -1.0) * cols[o.name] for o in p.objectives]
    front_mask = np.zeros(n, dtype=bool)
    if len(objectives) > 1:
        f = np.stack(minimize, axis=1)
        for i in np.flatnonzero(ok):
            dominated = np.all(f[ok] <= f[i], axis=1) & np.any(f[ok] < f[i], axis=1)
            front_mask[i] = not dominated.any()
    candidates: dict[str, np.ndarray] = {TIP: tip, LENGTH: length}
    candidates |= {o.name: cols[o.name] for o in p.objectives}
    limit = 0.5 if feasible else 2.0
    candidates |= {"slack_stable": cols["margin"], "slack_min_margin": cols["margin"] - limit}
    candidates |= {"feasible": ok, "on_front": front_mask}

    def design(i: int) -> Design:
        values = {TIP: float(tip[i]), LENGTH: float(length[i])}
        d = _design(p, values, {k: float(v[i]) for k, v in cols.items()})
        if not feasible:  # the requirement out of reach: every design violates it
            m = float(cols["margin"][i])
            unmet = Slack("min_margin", 2.0, m, m - 2.0, False, "")
            d = Design(d.variables, d.objectives, (d.slacks[0], unmet))
        return d

    first = minimize[0]
    front = tuple(design(i) for i in np.flatnonzero(front_mask)[np.argsort(first[front_mask])])
    best = None if not ok.any() else design(int(np.flatnonzero(ok)[np.argmin(first[ok])]))
    return DesignResult(
        problem=p,
        optimum=best,
        front=front,
        candidates=candidates,
        binding=() if feasible else ("min_margin",),
        evaluations=n,
        simulated=0,
        method=method,
    )
