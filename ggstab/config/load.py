"""Load a spacecraft config from TOML, reporting every problem at once.

Each problem names the dotted key, the value found and what was expected; a file
with any problem raises one :class:`~ggstab.errors.ConfigError` carrying them all.
"""

from __future__ import annotations

import contextlib
import dataclasses
import warnings
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from ggstab.config.disturbances import (
    build_disturbances,
    build_environment,
    build_geometry,
    disturbance_issues,
    surface_issues,
)
from ggstab.config.magnetic_dampers import (
    build_magnetic_dampers,
    magnetic_damper_issues,
    rod_issues,
    slenderness_warnings,
)
from ggstab.config.messages import issues_from_pydantic
from ggstab.config.orbit import build_orbit, eccentric_rigid_issues
from ggstab.config.read import read_toml
from ggstab.config.schema import (
    COMPONENT_MODELS,
    CommonComponent,
    ConfigModel,
    HysteresisDamperModel,
    OrbitModel,
    SpacecraftModel,
    SrpModel,
    SurfaceModel,
)
from ggstab.config.spacecraft import (
    attitude_issues,
    build_spacecraft,
    locked_ring_issues,
    mass_issues,
    ring_dampers,
    wheel_damper_issues,
)
from ggstab.domain import Case
from ggstab.errors import ConfigError, ConfigIssue, ConfigWarning


def load_case(path: str | Path) -> Case:
    """Read, validate and convert one config file.

    Parameters
    ----------
    path : str or Path
        The TOML file.

    Returns
    -------
    Case

    Raises
    ------
    ConfigError
        With every problem found: unreadable file, bad TOML, unknown or missing
        keys, wrong types, impossible bodies or orbits.
    """
    source = str(path)
    data = read_toml(source)
    if "sweep" in data and "spacecraft" not in data:
        raise ConfigError(
            source,
            [
                ConfigIssue(
                    "",
                    "this is a sweep spec, not a spacecraft config: run it with ggstab sweep "
                    "(a config has a [spacecraft] table)",
                )
            ],
        )
    if "problem" in data and "spacecraft" not in data:
        raise ConfigError(
            source,
            [
                ConfigIssue(
                    "",
                    "this is a design spec, not a spacecraft config: run it with ggstab "
                    "design (a config has a [spacecraft] table)",
                )
            ],
        )
    return case_from_dict(data, source, default_name=Path(source).stem)


def case_from_dict(data: dict[str, Any], source: str, default_name: str = "spacecraft") -> Case:
    """Validate an already-parsed config mapping and convert it to a :class:`Case`.

    Parameters
    ----------
    data : dict
        The parsed TOML document.
    source : str
        Where it came from, for messages.
    default_name : str, optional
        Spacecraft name when the config gives none.

    Returns
    -------
    Case

    Raises
    ------
    ConfigError
    """
    try:
        model = ConfigModel.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors(include_url=False)
        design_issues = []
        if "design" in data:
            from ggstab.config.design import partial_issues, quoted_keys

            errors = quoted_keys(list(errors))
            design_issues = partial_issues(data["design"])
        issues = issues_from_pydantic(errors)
        # Still run the physics checks of the tables that did validate.
        issues += _untagged_component_issues(data) + _partial_physics_issues(data)
        issues += design_issues
        raise ConfigError(source, _dedupe(issues)) from None
    # A TLE's eccentricity enters the verdict of a rigid body only (config/orbit.py).
    rigid = not ring_dampers(model) and (model.wheel is None or model.wheel.momentum_N_m_s == 0.0)
    orbit, issues = build_orbit(model.orbit, rigid=rigid)
    mass = mass_issues(model.spacecraft)
    issues = mass + attitude_issues(model) + issues + wheel_damper_issues(model, not mass)
    issues += eccentric_rigid_issues(model) + disturbance_issues(model)
    issues += magnetic_damper_issues(model)
    if orbit is not None:
        issues += locked_ring_issues(model, orbit.omega_rad_s)
    design = None
    if model.design is not None:
        # Imported here: a config without [design] never loads the expression language.
        from ggstab.config.design import build_design

        design, design_issues = build_design(model.design)
        issues += design_issues
    if issues:
        raise ConfigError(source, issues)
    for warning in slenderness_warnings(model):
        # Shown as "warning: ..." by the CLI (ggstab.cli.run); an API caller gets a
        # Python warning. The values are used as given.
        warnings.warn(ConfigWarning(f"{source}: {warning}"), stacklevel=2)
    spacecraft = build_spacecraft(model, default_name)
    if orbit is not None:
        orbit = dataclasses.replace(orbit, geometry=build_geometry(model))
    return Case(
        source=source,
        spacecraft=spacecraft,
        orbit=orbit,
        disturbances=build_disturbances(model, spacecraft),
        magnetic_dampers=build_magnetic_dampers(model, build_environment),
        design=design,
    )


def _dedupe(issues: list[ConfigIssue]) -> list[ConfigIssue]:
    seen: dict[tuple[str, str], ConfigIssue] = {}
    for issue in issues:
        seen.setdefault((issue.key, issue.message), issue)
    return list(seen.values())


def _partial_physics_issues(data: dict[str, Any]) -> list[ConfigIssue]:
    """Physics checks on the tables that validated although another did not."""
    issues: list[ConfigIssue] = []
    sc_data, orbit_data = data.get("spacecraft"), data.get("orbit")
    if isinstance(sc_data, dict):
        with contextlib.suppress(ValidationError):
            issues += mass_issues(SpacecraftModel.model_validate(_known(sc_data, SpacecraftModel)))
    if isinstance(orbit_data, dict):
        with contextlib.suppress(ValidationError):
            issues += build_orbit(OrbitModel.model_validate(_known(orbit_data, OrbitModel)))[1]
    surfaces = data.get("surface")
    if isinstance(surfaces, list):
        # [srp]'s defaults when it validated; its own errors are the schema's
        srp = data.get("srp")
        defaults = (0.0, 0.0)
        if isinstance(srp, dict):
            with contextlib.suppress(ValidationError):
                model = SrpModel.model_validate(_known(srp, SrpModel))
                defaults = (model.specular or 0.0, model.diffuse or 0.0)
        for n, table in enumerate(surfaces):
            if isinstance(table, dict):
                with contextlib.suppress(ValidationError):
                    surface = SurfaceModel.model_validate(_known(table, SurfaceModel))
                    issues += surface_issues(n, surface, *defaults)
    dampers = data.get("damper")
    if isinstance(dampers, list):
        for n, table in enumerate(dampers):
            if isinstance(table, dict) and table.get("kind") == "hysteresis":
                with contextlib.suppress(ValidationError):
                    known = _known(table, HysteresisDamperModel)
                    issues += rod_issues(n, HysteresisDamperModel.model_validate(known))
    return issues


def _untagged_component_issues(data: dict[str, Any]) -> list[ConfigIssue]:
    """Check the keys every component has, in components whose shape is unknown.

    pydantic stops at a bad ``shape`` tag; the mass, position and orientation of such
    a component are still checked, so all its problems are reported at once.
    """
    sc = data.get("spacecraft")
    parts = sc.get("components") if isinstance(sc, dict) else None
    if not isinstance(parts, list):
        return []
    issues: list[ConfigIssue] = []
    for n, part in enumerate(parts):
        if not isinstance(part, dict) or part.get("shape") in COMPONENT_MODELS:
            continue
        try:
            CommonComponent.model_validate(_known(part, CommonComponent))
        except ValidationError as exc:
            for issue in issues_from_pydantic(exc.errors(include_url=False), CommonComponent):
                key = f"spacecraft.components[{n}]" + (f".{issue.key}" if issue.key else "")
                issues.append(ConfigIssue(key, issue.message))
    return issues


def _known(table: dict[str, Any], model: type[BaseModel]) -> dict[str, Any]:
    """Drop unknown keys (already reported) so the physics checks can still run."""
    return {k: v for k, v in table.items() if k in model.model_fields}
