"""The pointing budget of a sweep's chunk: the budget ``check`` gives, per case, as columns.

When the base config names disturbances, every chunk's valid cases go through
:func:`~ggstab.assess.pointing_budget.pointing_budget` with the chunk's own assessment
(the function and the verdict ``check`` uses): the orbit (its size, eccentricity and
elements), the dipole, the solar activity, a constant density, the simple forms and the
mass model's surfaces follow the swept numbers. The environment is evaluated once per
distinct orbit and solar activity (a sweep of the dipole or of a size evaluates the
field once).

Columns are named as ``check``'s CSV names them
(:data:`~ggstab.output.check.formats.BUDGET_COLUMNS`), in degrees, and
``pointing_worst_case_deg``, the largest of the three axes' worst cases: what
``check --brief`` says the spacecraft "points within", and what
``[requirement] max_pointing_error_deg`` is judged on. A case with no budget (invalid or
not stable: no steady error exists) has NaN; an axis of zero stiffness (its mean torque
makes it drift) has inf.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from ggstab.assess.cases import Assessment, CaseBatch
from ggstab.assess.pointing_budget import BudgetInputs, FormArrays, pointing_budget
from ggstab.core.disturbance.surfaces import Surfaces, surfaces_from_components
from ggstab.core.stiffness import STIFFNESS_AXES
from ggstab.core.types import FloatArray
from ggstab.domain import ForceAtPoint
from ggstab.sweep.spec import SweepSpec
from ggstab.sweep.variants import MassModel, eccentric, parameter_si

#: Kinds of per-axis total, as check's CSV names them (``pointing_{kind}_{axis}_deg``).
TOTALS = ("static", "periodic", "total", "total_rss", "combined")
#: The budget's attribute of each kind.
_TOTAL_FIELD = {
    "static": "static_rad",
    "periodic": "periodic_rad",
    "total": "worst_rad",
    "total_rss": "rss_rad",
    "combined": "combined_rad",
}
#: The column the requirement ``max_pointing_error_deg`` is judged on.
WORST_COLUMN = "pointing_worst_case_deg"


#: The verdict with drag's stiffness (``budget_columns(..., aero=True)``).
AERO_COLUMNS = ("aero_stable", "aero_growth_over_omega")


def has_budget(spec: SweepSpec) -> bool:
    """Whether the sweep's rows carry the pointing budget (the base names disturbances)."""
    base = spec.base
    return base.disturbances is not None and base.orbit is not None


def budget_sources(spec: SweepSpec) -> tuple[str, ...]:
    """Return the budget's sources: the base's, and the eccentricity when eccentric."""
    dist = spec.base.disturbances
    assert dist is not None
    return (*dist.sources, *(("eccentricity",) if eccentric(spec) else ()))


def budget_column_names(spec: SweepSpec) -> tuple[str, ...]:
    """Return the budget's columns of this sweep, in order."""
    names = [f"pointing_{kind}_{axis}_deg" for kind in TOTALS for axis in STIFFNESS_AXES]
    names += ["pointing_cone_deg", WORST_COLUMN]
    for source in budget_sources(spec):
        names.append(f"{source}_torque_max_N_m")
        names += [f"{source}_peak_{axis}_deg" for axis in STIFFNESS_AXES]
    return tuple(names)


def budget_columns(
    spec: SweepSpec,
    values: dict[str, np.ndarray],
    batch: CaseBatch,
    model: MassModel,
    radius_m: FloatArray,
    assessment: Assessment,
    *,
    aero: bool = False,
) -> dict[str, np.ndarray]:
    """Return the budget's columns of a chunk (:func:`budget_column_names`).

    Parameters
    ----------
    spec : SweepSpec
    values : dict
        The chunk's parameter values, in the keys' units.
    batch, model : CaseBatch, MassModel
        The chunk's cases (:func:`ggstab.sweep.evaluate.chunk_inputs`).
    radius_m : ndarray, shape (n,)
        Each case's orbit radius (the semi-major axis when eccentric).
    assessment : Assessment
        The chunk's verdict, the one its other columns come from.
    aero : bool, optional
        Also the verdict with drag's stiffness, as ``check --aero`` gives it
        (:func:`~ggstab.assess.pointing_budget.aero_verdict`): :data:`AERO_COLUMNS`,
        ``aero_stable`` (False where there is no budget) and ``aero_growth_over_omega``.
    """
    n = batch.n
    cols = {name: np.full(n, np.nan) for name in budget_column_names(spec)}
    if aero:
        cols[AERO_COLUMNS[0]] = np.zeros(n, dtype=bool)
        cols[AERO_COLUMNS[1]] = np.full(n, np.nan)
    rows = np.flatnonzero(batch.valid)
    if rows.size == 0:
        return cols
    every = rows.size == n
    one = assessment if every else _rows(assessment, rows, n)
    inputs = budget_inputs(spec, values, model, radius_m, batch.eccentricity, rows)
    budget = pointing_budget(
        inputs,
        one,
        batch.tensor_kg_m2[rows],
        batch.principal,
        batch.attitude,
        batch.flight_ring_axes,
        batch.ring_inertia_kg_m2[:, rows],
        batch.ring_damping_N_m_s[:, rows],
        drag_stiffness=aero,
    )
    if aero:
        from ggstab.assess.pointing_budget import aero_verdict

        verdict = aero_verdict(
            budget,
            one,
            batch.flight_ring_axes,
            batch.ring_inertia_kg_m2[:, rows],
            batch.ring_damping_N_m_s[:, rows],
            margins=False,
        )
        if verdict is not None:  # None: no drag, nothing to add
            cols[AERO_COLUMNS[0]][rows] = verdict.stable
            cols[AERO_COLUMNS[1]][rows] = verdict.growth_over_omega
    for kind in TOTALS:
        rad = getattr(budget, _TOTAL_FIELD[kind])
        for k, axis in enumerate(STIFFNESS_AXES):
            cols[f"pointing_{kind}_{axis}_deg"][rows] = np.degrees(rad[:, k])
    cols["pointing_cone_deg"][rows] = np.degrees(budget.cone_rad)
    # The worst axis of the worst case: NaN if any axis has none (unstable), inf if one
    # drifts (neutral), as check says "no pointing budget" or "unbounded".
    worst = np.degrees(budget.worst_rad)
    cols[WORST_COLUMN][rows] = np.where(np.any(np.isnan(worst), axis=-1), np.nan, worst.max(-1))
    for source, src in budget.sources.items():
        cols[f"{source}_torque_max_N_m"][rows] = src.torque_max_N_m
        for k, axis in enumerate(STIFFNESS_AXES):
            cols[f"{source}_peak_{axis}_deg"][rows] = np.degrees(src.peak_rad[:, k])
    return cols


def _rows(assessment: Assessment, rows: np.ndarray, n: int) -> Assessment:
    """Return the assessment of the chosen rows (every per-case array indexed)."""

    def take(x: Any) -> Any:
        if isinstance(x, np.ndarray) and x.ndim >= 1 and x.shape[0] == n:
            return x[rows]
        if dataclasses.is_dataclass(x) and not isinstance(x, type):
            return dataclasses.replace(
                x, **{f.name: take(getattr(x, f.name)) for f in dataclasses.fields(x)}
            )
        return x

    result: Assessment = take(assessment)
    return result


def budget_inputs(
    spec: SweepSpec,
    values: dict[str, np.ndarray],
    model: MassModel,
    radius_m: FloatArray,
    eccentricity: FloatArray,
    rows: np.ndarray,
) -> BudgetInputs:
    """Return the budget's inputs of the chosen rows of a chunk, swept numbers in SI."""
    base = spec.base
    orbit, dist = base.orbit, base.disturbances
    assert orbit is not None
    assert orbit.geometry is not None
    assert dist is not None
    g = orbit.geometry
    m = rows.size

    def column(target: tuple[Any, ...], value: float) -> FloatArray:
        col = parameter_si(values, spec, target)
        return np.full(m, value) if col is None else np.asarray(col[rows], dtype=np.float64)

    env = dist.environment
    dipole = None
    if dist.dipole_A_m2 is not None:
        dipole = np.stack([column(("dipole", k), dist.dipole_A_m2[k]) for k in range(3)], -1)
    density = None
    swept_density = parameter_si(values, spec, ("environment", "density")) is not None
    if env.density_kg_m3 is not None and swept_density:
        density = column(("environment", "density"), env.density_kg_m3)
    return BudgetInputs(
        semi_major_axis_m=np.asarray(radius_m[rows], dtype=np.float64),
        eccentricity=np.asarray(eccentricity[rows], dtype=np.float64),
        mu_m3_s2=orbit.mu_m3_s2,
        inclination_rad=column(("geometry", "inclination"), g.inclination_rad),
        raan_rad=column(("geometry", "raan"), g.raan_rad),
        arg_perigee_rad=column(("geometry", "arg_perigee"), g.arg_perigee_rad),
        mean_anomaly_rad=column(("geometry", "mean_anomaly"), g.mean_anomaly_rad),
        epoch=g.epoch,
        disturbances=dist,
        dipole_A_m2=dipole,
        f107=column(("environment", "f107"), env.f107),
        f107a=column(("environment", "f107a"), env.f107a),
        ap=column(("environment", "ap"), env.ap),
        tle=g.tle,
        surfaces=_surfaces(spec, model, rows),
        aero=_form(spec, values, "aero", dist.aero, rows),
        srp=_form(spec, values, "srp", dist.srp, rows),
        density_kg_m3=density,
    )


def _form(
    spec: SweepSpec,
    values: dict[str, np.ndarray],
    table: str,
    form: ForceAtPoint | None,
    rows: np.ndarray,
) -> FormArrays | None:
    """Return a simple form per case when one of its numbers is swept (else None)."""
    if form is None or not any(path.target[0] == table for path in spec.paths):
        return None
    m = rows.size

    def column(quantity: str, k: int, value: float) -> FloatArray:
        col = parameter_si(values, spec, (table, quantity, k))
        return np.full(m, value) if col is None else np.asarray(col[rows], dtype=np.float64)

    center = np.stack(
        [column("center", k, form.center_of_pressure_m[k]) for k in range(3)], axis=-1
    )
    return FormArrays(
        column("coefficient", 0, form.coefficient),
        column("area", 0, form.reference_area_m2),
        center,
    )


def _surfaces(spec: SweepSpec, model: MassModel, rows: np.ndarray) -> Surfaces | None:
    """Return each case's faces when a swept component moves them (else None: the base's).

    The components' faces follow their sizes, positions and orientations; every face's
    centre is taken from the case's centre of mass (a listed ``[[surface]]`` stays where
    the config puts it in body axes); each face keeps the base's coefficients.
    """
    dist = spec.base.disturbances
    assert dist is not None
    base = dist.surfaces
    if base is None or not model.swept or model.center_of_mass_m is None:
        return None
    sc = spec.base.spacecraft
    assert sc.center_of_mass_m is not None
    com = model.center_of_mass_m[rows]
    parts = [
        dataclasses.replace(
            c,
            mass_kg=c.mass_kg[rows],
            position_m=c.position_m[rows],
            orientation_deg=c.orientation_deg[rows],
            dims=c.dims[rows],
            diameter_m=(
                c.diameter_m[rows] if isinstance(c.diameter_m, np.ndarray) else c.diameter_m
            ),
        )
        for c in model.parts
    ]
    own = surfaces_from_components(parts, com)
    s = own.area_m2.shape[-1]
    m = rows.size
    shift = (np.asarray(sc.center_of_mass_m, dtype=np.float64) - com)[:, None, :]
    listed_center = base.center_m[s:][None] + shift

    listed_area = np.broadcast_to(base.area_m2[s:], (m, base.area_m2.shape[-1] - s))
    area = np.concatenate([own.area_m2, listed_area], axis=1)
    listed_normal = np.broadcast_to(base.normal[s:], (m, *base.normal[s:].shape))
    normal = np.concatenate([own.normal, listed_normal], axis=1)
    center = np.concatenate([own.center_m, listed_center], axis=1)

    def coefficient(x: FloatArray) -> FloatArray:
        return np.array(np.broadcast_to(x, (m, x.shape[-1])))

    return Surfaces(
        area_m2=area,
        normal=normal,
        center_m=center,
        accommodation=coefficient(base.accommodation),
        specular=coefficient(base.specular),
        diffuse=coefficient(base.diffuse),
    )
