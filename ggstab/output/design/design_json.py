"""A design search's answer as a JSON record (schema ``ggstab.design/1``).

Built here from a :class:`~ggstab.design.result.DesignResult`; the rich report reads
the same record, so what a person sees and what a pipeline reads cannot drift apart.
Every float in it is finite: NaN and infinities (a requirement no draw could judge, a
one-sided ``truncnormal``) are ``null``, as in the sweep's record.
"""

from __future__ import annotations

import dataclasses
import json
import math
from typing import Any

import numpy as np

from ggstab.design.problem import DesignProblem
from ggstab.design.result import Design, DesignResult, Slack
from ggstab.output.io.text import json_text
from ggstab.sweep.spec import Distribution

#: The record's schema: the command, and the version of its layout.
SCHEMA = "ggstab.design/1"


def _json_safe(obj: Any) -> Any:
    """Replace any non-finite float by None and numpy scalars by Python ones."""
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {str(k): _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_json_safe(v) for v in obj]
    return obj


def slack_record(s: Slack) -> dict[str, Any]:
    """Return one requirement's slack: name, limit, value, slack, unit, met, active."""
    return {
        "name": s.name,
        "limit": s.limit,
        "value": s.value,
        "slack": s.slack,
        "unit": s.unit,
        "met": s.met,
        "active": s.active,
    }


def closest_record(result: DesignResult) -> list[dict[str, Any]]:
    """Return, when nothing is feasible, how near each requirement the candidates came.

    Per requirement: the largest slack any sampled candidate reached (judged alone, the
    others aside), the value there, the limit, and that candidate's variables: what to
    change, and by how much, to make the requirement reachable.
    """
    from ggstab.design.candidates import checks

    columns = result.candidates
    paths = [v.path.text for v in result.problem.variables]
    out = []
    for ch in checks(result.problem):
        slack, value = columns.get(f"slack_{ch.name}"), columns.get(f"value_{ch.name}")
        if slack is None or value is None:
            continue
        slack = np.asarray(slack, dtype=np.float64)
        finite = np.isfinite(slack)
        if not finite.any():
            out.append({"name": ch.name, "limit": ch.limit, "unit": ch.unit, "best": None})
            continue
        i = int(np.flatnonzero(finite)[np.argmax(slack[finite])])
        out.append(
            {
                "name": ch.name,
                "limit": ch.limit,
                "unit": ch.unit,
                "best": {
                    "value": float(value[i]),
                    "slack": float(slack[i]),
                    "variables": {p: float(columns[p][i]) for p in paths},
                },
            }
        )
    return out


def design_record(d: Design) -> dict[str, Any]:
    """Return one design: its variables, objectives, slacks, feasibility and active set."""
    return {
        "variables": dict(d.variables),
        "objectives": dict(d.objectives),
        "feasible": d.feasible,
        "active": list(d.active),
        "slacks": [slack_record(s) for s in d.slacks],
    }


def _distribution(d: Distribution) -> dict[str, Any]:
    if d.kind == "uniform":
        return {"kind": d.kind, "low": d.low, "high": d.high}
    entry: dict[str, Any] = {"kind": d.kind, "mean": d.mean, "std": d.std}
    if d.kind == "truncnormal":
        entry.update(low=d.low, high=d.high)  # an open bound is null
    return entry


def _problem(p: DesignProblem) -> dict[str, Any]:
    requirement = dataclasses.asdict(p.requirement)
    requirement["flexible_modes_hz"] = list(p.requirement.flexible_modes_hz)
    return {
        "variables": [
            {"path": v.path.text, "low": v.low, "high": v.high, "base_value": v.path.base_value}
            for v in p.variables
        ],
        "objectives": [{"name": o.name, "sense": o.sense, "label": o.label} for o in p.objectives],
        "requirement": requirement,
        "uncertainties": [
            {
                "path": u.path.text,
                "error": "relative" if u.relative else "absolute",
                "distribution": _distribution(u.distribution),
            }
            for u in p.uncertainties
        ],
        "sampler": p.sampler,
        "samples": p.samples,
        "uncertainty_samples": p.uncertainty_samples,
        "seed": p.seed,
        "simulation": p.spec.simulation is not None,
    }


def _count(column: np.ndarray | None) -> int | None:
    return None if column is None else int(np.count_nonzero(np.asarray(column, dtype=bool)))


def design_result_record(result: DesignResult) -> dict[str, Any]:
    """Return a design search's answer as a JSON-ready record.

    Parameters
    ----------
    result : DesignResult

    Returns
    -------
    dict
        ``schema``, ``ggstab_version``, ``name``, ``source`` and ``base`` (the files),
        ``feasible`` (exit 0 when true, else 1), ``method`` (in words), ``problem``
        (the variables with their bounds, the objectives, the requirement as given,
        the uncertainties, the sampling), ``optimum`` (a design, or null:
        ``variables`` by path, ``objectives`` by name, ``feasible``, ``active``, and
        ``slacks``, each with ``name``, ``limit``, ``value``, ``slack``, ``unit``,
        ``met`` and ``active``), ``front`` (the designs of the Pareto front, in the
        first objective's order), ``binding`` (the requirements that bind when nothing
        is feasible; ``valid`` when no candidate is a body), ``closest`` (nothing
        feasible: :func:`closest_record`; else empty), ``candidates`` (counts:
        ``sampled``, ``invalid`` (not bodies: a number a config refuses), ``feasible``,
        ``on_front``), ``evaluations`` and ``simulated``; no NaN or infinity (null).
    """
    p = result.problem
    columns = result.candidates
    sampled = len(next(iter(columns.values()))) if columns else 0
    from ggstab import __version__

    record = {
        "schema": SCHEMA,
        "ggstab_version": __version__,
        "name": p.name,
        "source": p.source,
        "base": p.spec.base.source,
        "feasible": result.feasible,
        "method": result.method,
        "problem": _problem(p),
        "optimum": None if result.optimum is None else design_record(result.optimum),
        "front": [design_record(d) for d in result.front],
        "binding": list(result.binding),
        "closest": [] if result.feasible else closest_record(result),
        "candidates": {
            "sampled": sampled,
            "invalid": (
                None
                if "valid" not in columns
                else sampled - int(np.count_nonzero(columns["valid"]))
            ),
            "feasible": _count(columns.get("feasible")),
            "on_front": _count(columns.get("on_front")),
        },
        "evaluations": result.evaluations,
        "simulated": result.simulated,
    }
    return _json_safe(record)  # type: ignore[no-any-return]


def design_text(record: dict[str, Any]) -> str:
    """Return a design record as one JSON document (strict: no NaN or infinity).

    Parameters
    ----------
    record : dict
        From :func:`design_result_record`.

    Returns
    -------
    str
        Indented JSON, non-ASCII kept (controls escaped), with a final newline.
    """
    return json_text(json.dumps(record, indent=2, allow_nan=False, ensure_ascii=False)) + "\n"
