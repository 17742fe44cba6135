"""The sweep summary as a JSON record (schema ``ggstab.sweep/2``).

Built here, in the output layer, from the statistics of :mod:`ggstab.sweep.summary`:
the record is also what the table, Markdown and JUnit renderings read. Every float in
it is finite: an infinite bound (a one-sided ``truncnormal``) is ``null``.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from ggstab.config.baseline import SWEEP_SCHEMA as SCHEMA
from ggstab.core.gyrostat.verdict import Stability
from ggstab.core.motion.pointing import MOTION_NAMES
from ggstab.core.rigid.regions import region_info
from ggstab.numerics.proportion import wilson_interval
from ggstab.output.io.text import json_text
from ggstab.sweep.provenance import Provenance
from ggstab.sweep.simulation import ANGLE_COLUMNS, POINTING_COLUMNS
from ggstab.sweep.spec import Distribution, Parameter, SweepSimulation
from ggstab.sweep.summary import Summary


def _identifier(code: int) -> str:
    return region_info(code).identifier


def _finite(x: float) -> float | None:
    """Return ``x``, or None for an infinite (or NaN) value, which JSON cannot hold."""
    return x if math.isfinite(x) else None


def _distribution(d: Distribution) -> dict[str, Any]:
    if d.kind == "uniform":
        return {"kind": d.kind, "low": d.low, "high": d.high}
    entry: dict[str, Any] = {"kind": d.kind, "mean": d.mean, "std": d.std}
    if d.kind == "truncnormal":
        entry.update(low=d.low, high=d.high)  # an open bound is null (_json_safe)
    return entry


def _parameter(p: Parameter) -> dict[str, Any]:
    entry: dict[str, Any] = {"path": p.path.text, "base_value": p.path.base_value}
    if p.values is not None:
        entry["values"] = {"count": p.values.size, "min": p.values.min(), "max": p.values.max()}
    if p.distribution is not None:
        entry["distribution"] = _distribution(p.distribution)
    return entry


def _gates(summary: Summary) -> list[dict[str, Any]]:
    """Return each part of the requirement that is set, judged: what, value, threshold, met."""
    r = summary.spec.requirement
    gates: list[dict[str, Any]] = []
    judged_on, value, threshold = summary.judged()
    if judged_on is not None and value is not None and threshold is not None:
        if r.all_stable:  # counted exactly, as the summary judges it
            key, met = "all_stable", summary.stable == summary.n
        else:
            key, met = "min_stable_fraction", value >= threshold
        gates.append(_gate(key, met, judged_on, value, threshold))
    if r.all_bounded:
        judged = "held_cases" if r.allow_yaw_free else "librating_cases"
        gates.append(_gate("all_bounded", summary.bounded_met(), judged, summary.held, summary.n))
    if r.max_cone_deg is not None:
        gates.append(
            _gate(
                "max_cone_deg",
                summary.cone_met(),
                "max_cone_deg",
                summary.max_deg.get("sim_max_cone_deg"),
                r.max_cone_deg,
                cases_within=summary.cone_within,
                cases=summary.n,
            )
        )
    judged_on, value, threshold = summary.upright_judged()
    if judged_on is not None and threshold is not None:
        gates.append(
            _gate("min_upright_fraction", summary.upright_met(), judged_on, value, threshold)
        )
    if r.max_pointing_error_deg is not None:
        largest = summary.largest_pointing
        gates.append(
            _gate(
                "max_pointing_error_deg",
                summary.pointing_met(),
                "pointing_worst_case_deg",
                None if largest is None else largest.pointing_deg,
                r.max_pointing_error_deg,
                cases_within=summary.pointing_within,
                cases=summary.n,
                cases_with_budget=summary.budgeted,
            )
        )
    if r.max_settling_days is not None:
        slowest = summary.slowest_settling
        gates.append(
            _gate(
                "max_settling_days",
                summary.settling_met(),
                "sim_settle_days",
                None if slowest is None else slowest.days,
                r.max_settling_days,
                cases_within=summary.settling_within,
                cases=summary.n,
                cases_settled=summary.settled,
                simulated_cases=summary.simulated,
            )
        )
    return gates


def _gate(
    key: str, met: bool | None, judged_on: str, value: float | None, threshold: float, **more: Any
) -> dict[str, Any]:
    return {
        "key": key,
        "met": met,
        "judged_on": judged_on,
        "judged_value": value,
        "threshold": threshold,
        **more,
    }


def _requirement(summary: Summary) -> dict[str, Any]:
    judged_on, judged_value, threshold = summary.judged()
    return {
        "description": summary.spec.requirement.describe(),
        "met": summary.requirement_met(),
        "threshold": threshold,
        "judged_on": judged_on,
        "judged_value": judged_value,
        "bounded_met": summary.bounded_met(),
        "cone_met": summary.cone_met(),
        "upright_met": summary.upright_met(),
        "allow_yaw_free": summary.spec.requirement.allow_yaw_free,
        # With a pointing budget only: a sweep without disturbances keeps its record.
        **(
            {"pointing_met": summary.pointing_met()}
            if summary.spec.base.disturbances is not None
            else {}
        ),
        # With magnetic dampers and a [simulation] only, likewise.
        **({"settling_met": summary.settling_met()} if _settling(summary) else {}),
        "gates": _gates(summary),
    }


def _settings(sim: SweepSimulation) -> dict[str, Any]:
    s = sim.settings
    return {
        "orbits": s.orbits,
        "angles_deg": list(sim.angles_deg),
        "rates_deg_s": list(sim.rates_deg_s),
        "samples_per_orbit": s.samples_per_orbit,
        "sample_s": s.sample_s,
        "samples_per_case": sim.n_samples,
        "rtol": s.rtol,
    }


def _share(count: int, n: int) -> dict[str, Any]:
    """Return a count with its fraction of ``n`` cases and that fraction's 95 % interval."""
    return {
        "cases": count,
        "fraction": count / n if n else 0.0,
        "ci95": list(wilson_interval(count, n)),
    }


def _capture(summary: Summary) -> dict[str, Any]:
    orbits = summary.captures
    if not orbits.size:
        return {"captured_cases": 0, "median_orbits": None, "p90_orbits": None, "max_orbits": None}
    median, p90 = np.percentile(orbits, [50.0, 90.0])
    return {
        "captured_cases": int(orbits.size),
        "median_orbits": float(median),
        "p90_orbits": float(p90),
        "max_orbits": float(orbits.max()),
    }


def _simulation(summary: Summary) -> dict[str, Any] | None:
    sim = summary.spec.simulation
    if sim is None:
        return None
    largest = summary.largest
    n = summary.n
    return {
        "settings": _settings(sim),
        "simulated_cases": summary.simulated,
        # Valid cases whose start is not a libration (as simulate refuses them).
        "not_simulated_cases": summary.valid - summary.simulated,
        "motion": {
            name: _share(int(count), n)
            for name, count in zip(MOTION_NAMES, summary.motion_counts, strict=True)
        },
        "upright": _share(summary.upright, n),
        "inverted": _share(summary.inverted, n),
        "held_cases": summary.held,
        "capture": _capture(summary),
        "compared_cases": summary.compared,
        "disagreements": summary.disagreements,
        "max_angles_deg": {
            name.removeprefix("sim_max_").removesuffix("_deg"): summary.max_deg.get(name)
            for name in (*POINTING_COLUMNS, *ANGLE_COLUMNS)
            if name.startswith("sim_max_")
        },
        "largest_cone_case": (
            None
            if largest is None
            else {
                "case": largest.case,
                "values": dict(largest.values),
                "cone_deg": largest.cone_deg,
                "motion": largest.motion,
            }
        ),
    }


def _settling(summary: Summary) -> bool:
    """Whether the rows carry the measured settling (magnetic dampers, simulated)."""
    return summary.spec.simulation is not None and summary.spec.base.magnetic_dampers is not None


def _settling_record(summary: Summary) -> dict[str, Any]:
    """Return the measured settling's statistics (magnetic dampers, simulated)."""
    sim = summary.spec.simulation
    assert sim is not None
    slowest = summary.slowest_settling
    return {
        "from_deg": sim.settings.settle_from_deg,
        "to_deg": sim.settings.settle_to_deg,
        "settled_cases": summary.settled,
        "not_settled_cases": summary.n - summary.settled,
        "slowest_days": None if slowest is None else slowest.days,
        "slowest_case": (
            None if slowest is None else {"case": slowest.case, "values": dict(slowest.values)}
        ),
    }


def _pointing(summary: Summary) -> dict[str, Any]:
    """Return the pointing budget's statistics (a base that names disturbances)."""
    largest = summary.largest_pointing
    return {
        "cases_with_budget": summary.budgeted,
        "cases_without_budget": summary.n - summary.budgeted,
        "largest_worst_case_deg": None if largest is None else largest.pointing_deg,
        "largest_case": (
            None if largest is None else {"case": largest.case, "values": dict(largest.values)}
        ),
    }


def _json_safe(obj: Any) -> Any:
    """Replace any non-finite float by None, so the record is always valid JSON."""
    if isinstance(obj, float):
        return _finite(obj)
    if isinstance(obj, dict):
        return {k: _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_json_safe(v) for v in obj]
    return obj


def _provenance(p: Provenance) -> dict[str, Any]:
    return {
        "spec_sha256": p.spec_sha256,
        "seed": p.seed,
        "ggstab_version": p.version,
        "chunking": {"cases_per_chunk": p.cases_per_chunk, "chunks": p.chunks},
        "scheduler": p.scheduler,
        "workers": p.workers,
        "only_case": p.only,
    }


def summary_record(summary: Summary, provenance: Provenance | None = None) -> dict[str, Any]:
    """Return a sweep's summary as a JSON-ready record.

    Parameters
    ----------
    summary : Summary
        A finished (located) sweep summary.
    provenance : Provenance, optional
        How it was run: adds ``provenance`` (``spec_sha256``, ``seed``,
        ``ggstab_version``, ``chunking`` with ``cases_per_chunk`` and ``chunks``,
        ``scheduler`` (``serial``, ``local:N`` or an address), ``workers``,
        ``only_case``).

    Returns
    -------
    dict
        Schema ``ggstab.sweep/2``: ``name``, ``source``, ``mode``, ``seed``,
        ``parameters``, ``derived`` (each number the base's ``[design.set]`` derives: its
        ``path``, ``base_value`` and ``expression``; empty without), ``cases``,
        ``valid_cases``, ``invalid_cases``, ``counts``,
        ``stable_cases``, ``stable_fraction``, ``stable_fraction_ci95``, ``worst_case``,
        ``stability_counts`` (cases per damped verdict with a wheel or a damping, else
        None), ``crossings_of`` (``region``, or ``stability`` with a wheel or a damping: what
        the crossings' ``from`` and ``to`` and the intervals name), ``crossings``,
        ``stable_intervals``, ``simulation`` (None without a ``[simulation]`` table:
        ``motion`` with each class's ``cases``, ``fraction`` of all cases and its
        Wilson ``ci95``, the same for ``upright`` and ``inverted``, ``held_cases``,
        ``capture`` with the median and 90th percentile of the orbits to capture),
        ``pointing_budget`` (only when the base names disturbances, as is
        ``requirement.pointing_met``:
        ``cases_with_budget``, ``cases_without_budget``, ``largest_worst_case_deg``
        (null when unbounded) and ``largest_case``), ``settling`` (only with magnetic
        dampers and a ``[simulation]``: ``from_deg``, ``to_deg``, ``settled_cases``,
        ``not_settled_cases`` (not held, not simulated, or not within ``to_deg`` by the
        run's end), ``slowest_days`` (null when a held case did not settle by the end)
        and ``slowest_case``) and ``requirement`` (with ``gates``:
        each part set, judged); no NaN or infinity.
    """
    spec = summary.spec
    mc = spec.mode == "monte-carlo"
    w = summary.worst
    record = {
        "schema": SCHEMA,
        "name": spec.name,
        "source": spec.source,
        "mode": spec.mode,
        "seed": spec.seed if mc else None,
        "parameters": [_parameter(p) for p in spec.parameters],
        "derived": [
            {"path": d.path.text, "base_value": d.path.base_value, "expression": d.expression.text}
            for d in spec.derived
        ],
        "cases": summary.n,
        "valid_cases": summary.valid,
        "invalid_cases": summary.n - summary.valid,
        "counts": {_identifier(c): int(k) for c, k in enumerate(summary.counts)},
        "stability_counts": (
            {Stability(c).identifier: int(k) for c, k in enumerate(summary.stability_counts)}
            if summary.gyrostat
            else None
        ),
        "stable_cases": summary.stable,
        "stable_fraction": summary.stable_fraction,
        "stable_fraction_ci95": (list(wilson_interval(summary.stable, summary.n)) if mc else None),
        "worst_case": (
            None
            if w is None
            else {
                "case": w.case,
                "values": dict(w.values),
                "margin": w.margin,
                "region": _identifier(w.code),
                **(
                    {}
                    if w.stability is None
                    else {
                        "stability": summary.code_name(w.stability),
                        "growth_over_omega": w.growth_over_omega,
                    }
                ),
            }
        ),
        "crossings_of": "stability" if summary.gyrostat else "region",
        "crossings": [
            {
                "between_cases": [c.case, c.case + 1],
                "from": summary.code_name(c.from_code),
                "to": summary.code_name(c.to_code),
                "at": dict(c.at),
            }
            for c in summary.crossings
        ],
        "stable_intervals": [
            {
                "path": iv.path,
                "from": iv.low,
                "to": iv.high,
                ("stability" if summary.gyrostat else "region"): summary.code_name(iv.code),
            }
            for iv in summary.stable_intervals()
        ],
        "simulation": _simulation(summary),
        **(
            {"pointing_budget": _pointing(summary)}
            if summary.spec.base.disturbances is not None
            else {}
        ),
        **({"settling": _settling_record(summary)} if _settling(summary) else {}),
        "requirement": _requirement(summary),
    }
    if provenance is not None:
        record["provenance"] = _provenance(provenance)
    return _json_safe(record)  # type: ignore[no-any-return]


def summary_text(record: dict[str, Any]) -> str:
    """Return a summary record as one JSON document (strict: no NaN or infinity).

    Parameters
    ----------
    record : dict
        From :func:`summary_record`.

    Returns
    -------
    str
        Indented JSON, non-ASCII kept, with a final newline.
    """
    return json_text(json.dumps(record, indent=2, allow_nan=False, ensure_ascii=False)) + "\n"
