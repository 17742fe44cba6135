"""The disturbance tables and the orbit geometry they need, checked and made domain objects.

``[aero]``, ``[srp]``, ``[magnetic]``, ``[[surface]]`` and ``[environment]``, with
``[orbit]``'s inclination and epoch.

A config names a disturbance source with any of the first four tables; ``check`` then
gives the pointing budget. The torques need to know where the orbit is (its
inclination and an epoch: the sun, the atmosphere and the field are taken along it), and
the environment models are the Earth's, so both are required here, each missing key
reported with every other problem of the file.
"""

from __future__ import annotations

import datetime as dt
import math

import numpy as np

from ggstab.config.magnetic_dampers import magnetic_damper_indices
from ggstab.config.orbit import parsed_tle
from ggstab.config.schema import AeroModel, ConfigModel, SrpModel, SurfaceModel
from ggstab.core.disturbance.surfaces import (
    Surfaces,
    concatenate_surfaces,
    make_surfaces,
    surfaces_from_components,
)
from ggstab.domain import Disturbances, Environment, ForceAtPoint, OrbitGeometry, Spacecraft
from ggstab.errors import ConfigIssue

#: The tables that name a disturbance source.
SOURCE_TABLES = ("aero", "srp", "magnetic", "surface")
#: The years the geomagnetic model covers (IGRF-14: 1900 to 2030).
FIELD_YEARS = (1900, 2030)


def names_disturbances(model: ConfigModel) -> bool:
    """Whether the config names any disturbance source."""
    return any(getattr(model, t) is not None for t in SOURCE_TABLES)


def _users(model: ConfigModel) -> tuple[str, str, list[int]]:
    """Return who needs the orbit's geometry, the models they use, and the magnetic dampers.

    The disturbance torques (by their tables) and the hysteresis rods and eddy-current
    dampers (by their ``[[damper]]`` index): both need where the orbit is, and the rods
    the geomagnetic field along it.
    """
    named = ", ".join(
        f"[{t}]" if t != "surface" else "[[surface]]"
        for t in SOURCE_TABLES
        if getattr(model, t) is not None
    )
    magnetic = magnetic_damper_indices(model)
    dampers = ", ".join(f"damper[{n}]" for n in magnetic)
    who = [f"the disturbance torques ({named})"] if named else []
    models = (
        [f"the disturbance models ({named}: NRLMSIS, IGRF, the sun's direction)"] if named else []
    )
    if magnetic:
        who.append(f"the magnetic dampers ({dampers}: the field along the orbit drives them)")
        models.append(f"the geomagnetic field of the magnetic dampers ({dampers}: IGRF)")
    return " and ".join(who), " and ".join(models), magnetic


def disturbance_issues(model: ConfigModel) -> list[ConfigIssue]:
    """Return what keeps the disturbance tables and magnetic dampers from being evaluated."""
    issues: list[ConfigIssue] = []
    who, models, magnetic = _users(model)
    if not who:
        if model.environment is not None:
            issues.append(
                ConfigIssue(
                    "environment",
                    "[environment] is used only by the disturbance torques and the magnetic "
                    "dampers: add [aero], [srp], [magnetic], [[surface]] or a [[damper]] of "
                    'kind = "hysteresis" or "eddy", or remove it',
                )
            )
        return issues
    orbit = model.orbit
    if orbit is None:
        return [
            ConfigIssue(
                "orbit",
                f"required table is missing: {who} need the orbit, with inclination_deg and epoch",
            )
        ]
    if orbit.mu_km3_s2 is not None or (orbit.body is not None and orbit.body.lower() != "earth"):
        issues.append(
            ConfigIssue(
                "orbit.mu_km3_s2" if orbit.mu_km3_s2 is not None else "orbit.body",
                f"{models} are the Earth's; remove them for another central body"
                + (
                    " (the Earth is the default body: remove mu_km3_s2)"
                    if orbit.mu_km3_s2 is not None
                    else ""
                ),
            )
        )
    for key in ("inclination_deg", "epoch"):
        if orbit.tle is None and getattr(orbit, key) is None:
            issues.append(
                ConfigIssue(
                    f"orbit.{key}",
                    f"required key is missing: {who} need where the orbit is"
                    + (" (e.g. epoch = 2026-06-21T12:00:00Z)" if key == "epoch" else ""),
                )
            )
    env = model.environment
    field = "igrf" if env is None else env.field_model
    tle = parsed_tle(orbit)
    epoch = (
        (None if orbit.epoch is None else orbit.epoch.astimezone(dt.UTC))
        if tle is None
        else tle.epoch.astype("datetime64[us]").item()
    )
    if (model.magnetic is not None or magnetic) and epoch is not None:
        year = epoch.year
        low, high = FIELD_YEARS
        if not low <= year <= high:
            issues.append(
                ConfigIssue(
                    "orbit.epoch" if tle is None else "orbit.tle",
                    f"{_stamp(epoch)} is outside the geomagnetic model's years "
                    f'({low} to {high}, IGRF-14; field_model = "{field}" is built from it)',
                )
            )
    issues += _form_issues(model)
    return issues


def surface_issues(
    n: int, surface: SurfaceModel, specular: float = 0.0, diffuse: float = 0.0
) -> list[ConfigIssue]:
    """Return what is wrong with the n-th ``[[surface]]``, given ``[srp]``'s defaults.

    Its own checks, so that they are reported with the file's other problems even when
    another table fails the schema (:func:`ggstab.config.load.case_from_dict`).
    """
    issues = []
    if not any(surface.normal):
        issues.append(ConfigIssue(f"surface[{n}].normal", "expected a direction, got [0, 0, 0]"))
    spec = surface.specular if surface.specular is not None else specular
    diff = surface.diffuse if surface.diffuse is not None else diffuse
    if spec + diff > 1.0:
        issues.append(
            ConfigIssue(
                f"surface[{n}].specular",
                f"specular {spec:g} + diffuse {diff:g} reflect more than the light that "
                "falls (at most 1 together)",
            )
        )
    return issues


def _srp(model: ConfigModel, key: str) -> float:
    """Return ``[srp]``'s specular or diffuse share for the surfaces (0 by default)."""
    value = None if model.srp is None else getattr(model.srp, key)
    return 0.0 if value is None else float(value)


def _stamp(epoch: dt.datetime) -> str:
    return epoch.isoformat() if epoch.tzinfo is not None else epoch.isoformat() + "Z"


def _form_issues(model: ConfigModel) -> list[ConfigIssue]:
    issues: list[ConfigIssue] = []
    has_surfaces = bool(model.surface) or bool(model.spacecraft.components)
    for table, coefficient in (("aero", "drag_coefficient"), ("srp", "reflectivity_coefficient")):
        t = getattr(model, table)
        if t is None:
            continue
        simple = (coefficient, "reference_area_m2", "center_of_pressure_m")
        given = [k for k in simple if getattr(t, k) is not None]
        if given and len(given) < 3:
            missing = [k for k in simple if k not in given]
            issues.append(
                ConfigIssue(
                    f"{table}.{missing[0]}",
                    f"the simple form needs {', '.join(simple)} together; got only "
                    f"{', '.join(given)}",
                )
            )
        elif not given and not has_surfaces:
            issues.append(
                ConfigIssue(
                    table,
                    f"nothing for the {'drag' if table == 'aero' else 'sunlight'} to act on: "
                    f"give {', '.join(simple)} (the simple form), [[surface]] tables, or a "
                    "mass model whose components give the surfaces",
                )
            )
    for n, surface in enumerate(model.surface or []):
        issues += surface_issues(n, surface, _srp(model, "specular"), _srp(model, "diffuse"))
    if model.srp is not None and _srp(model, "specular") + _srp(model, "diffuse") > 1.0:
        issues.append(
            ConfigIssue(
                "srp.specular",
                f"specular {_srp(model, 'specular'):g} + diffuse {_srp(model, 'diffuse'):g} "
                "reflect more than the light that falls (at most 1 together)",
            )
        )
    for table, coefficient, surface_keys in (
        ("aero", "drag_coefficient", ("accommodation",)),
        ("srp", "reflectivity_coefficient", ("specular", "diffuse")),
    ):
        t = getattr(model, table)
        if t is None or getattr(t, coefficient) is None:
            continue
        for key in surface_keys:
            if getattr(t, key) is not None:
                issues.append(
                    ConfigIssue(
                        f"{table}.{key}",
                        f"{key} is for the surfaces, and {coefficient} gives the simple form "
                        "instead: give one or the other",
                    )
                )
    return issues


def build_geometry(model: ConfigModel) -> OrbitGeometry | None:
    """Return the orbit's geometry when the config gives its inclination and epoch."""
    orbit = model.orbit
    if orbit is None:
        return None
    tle = parsed_tle(orbit)
    if tle is not None:
        return OrbitGeometry(
            inclination_rad=tle.inclination,
            raan_rad=tle.raan,
            arg_perigee_rad=tle.arg_perigee,
            mean_anomaly_rad=tle.mean_anomaly,
            epoch=tle.epoch,
            tle=tle,
        )
    if orbit.inclination_deg is None or orbit.epoch is None:
        return None
    utc = orbit.epoch.astimezone(dt.UTC).replace(tzinfo=None)
    return OrbitGeometry(
        inclination_rad=math.radians(orbit.inclination_deg),
        raan_rad=math.radians(orbit.raan_deg or 0.0),
        arg_perigee_rad=math.radians(orbit.arg_perigee_deg or 0.0),
        mean_anomaly_rad=math.radians(orbit.mean_anomaly_deg or 0.0),
        epoch=np.datetime64(utc, "ns"),
    )


def build_disturbances(model: ConfigModel, spacecraft: Spacecraft) -> Disturbances | None:
    """Return the domain disturbances of a config without issues (None if it names none)."""
    if not names_disturbances(model):
        return None
    aero, srp = model.aero, model.srp
    named_surfaces = model.surface is not None
    aero_form = _form(aero, "drag_coefficient")
    srp_form = _form(srp, "reflectivity_coefficient")
    # [[surface]] alone names both drag and sunlight on them.
    aero_surfaces = aero_form is None and (aero is not None or (named_surfaces and srp is None))
    srp_surfaces = srp_form is None and (srp is not None or (named_surfaces and aero is None))
    surfaces = None
    if aero_surfaces or srp_surfaces:
        surfaces = _surfaces(model, spacecraft)
    dipole = (
        None if model.magnetic is None else np.array(model.magnetic.dipole_A_m2, dtype=np.float64)
    )
    return Disturbances(
        aero=aero_form,
        aero_surfaces=aero_surfaces,
        srp=srp_form,
        srp_surfaces=srp_surfaces,
        surfaces=surfaces,
        dipole_A_m2=dipole,
        environment=build_environment(model),
    )


def build_environment(model: ConfigModel) -> Environment:
    """Return ``[environment]`` as a domain object, its presets' levels filled in.

    One for the disturbance torques and the magnetic dampers alike.
    """
    from ggstab.environment.solar_activity import SOLAR_ACTIVITY

    env = model.environment
    preset = SOLAR_ACTIVITY["mean" if env is None else env.solar]
    return Environment(
        solar="mean" if env is None else env.solar,
        f107=preset.f107 if env is None or env.f107 is None else env.f107,
        f107a=preset.f107a if env is None or env.f107a is None else env.f107a,
        ap=preset.ap if env is None or env.ap is None else env.ap,
        density_kg_m3=None if env is None else env.density_kg_m3,
        atmosphere_model="msis2.1" if env is None else env.atmosphere_model,
        field_model="igrf" if env is None else env.field_model,
        given=()
        if env is None
        else tuple(k for k in ("f107", "f107a", "ap") if getattr(env, k) is not None),
    )


def _form(table: AeroModel | SrpModel | None, coefficient: str) -> ForceAtPoint | None:
    value = None if table is None else getattr(table, coefficient)
    if table is None or value is None:
        return None
    # disturbance_issues has refused a simple form that lacks either.
    assert table.reference_area_m2 is not None
    assert table.center_of_pressure_m is not None
    return ForceAtPoint(
        coefficient=float(value),
        reference_area_m2=float(table.reference_area_m2),
        center_of_pressure_m=np.array(table.center_of_pressure_m, dtype=np.float64),
    )


def _surfaces(model: ConfigModel, spacecraft: Spacecraft) -> Surfaces:
    """Return the components' faces and the listed ones, centres from the centre of mass."""
    accommodation = (
        1.0 if model.aero is None or model.aero.accommodation is None else model.aero.accommodation
    )
    specular = _srp(model, "specular")
    diffuse = _srp(model, "diffuse")
    com = (
        np.zeros(3)
        if spacecraft.center_of_mass_m is None
        else np.asarray(spacecraft.center_of_mass_m, dtype=np.float64)
    )
    parts: list[Surfaces] = []
    if spacecraft.components:
        parts.append(
            surfaces_from_components(
                spacecraft.parts,
                com,
                accommodation=accommodation,
                specular=specular,
                diffuse=diffuse,
            )
        )
    listed = model.surface or []
    if listed:
        parts.append(_listed(listed, com, accommodation, specular, diffuse))
    return concatenate_surfaces(parts)


def _listed(
    listed: list[SurfaceModel],
    com: np.ndarray,
    accommodation: float,
    specular: float,
    diffuse: float,
) -> Surfaces:
    def pick(values: list[float | None], default: float) -> np.ndarray:
        return np.array([default if v is None else v for v in values], dtype=np.float64)

    return make_surfaces(
        area_m2=np.array([s.area_m2 for s in listed], dtype=np.float64),
        normal=np.array([s.normal for s in listed], dtype=np.float64),
        center_m=np.array([s.center_m for s in listed], dtype=np.float64) - com,
        accommodation=pick([s.accommodation for s in listed], accommodation),
        specular=pick([s.specular for s in listed], specular),
        diffuse=pick([s.diffuse for s in listed], diffuse),
    )
