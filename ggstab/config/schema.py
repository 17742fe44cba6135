"""The TOML config schema, as strict pydantic models (types, ranges, unknown keys).

Physics checks that span several keys (triangle inequality, symmetry, orbit above
the surface) live in :mod:`ggstab.config.load`, so every problem in a file is
reported in one pass. Keys carry their units; values are converted to SI once,
when the domain objects are built.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

PositiveFinite = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
Finite = Annotated[float, Field(allow_inf_nan=False)]
Row3 = Annotated[list[Finite], Field(min_length=3, max_length=3)]
BodyAxis = Literal["b1", "b2", "b3"]


class _Strict(BaseModel):
    # strict: a quoted "100" is an error, not silently 100.0; extra: typos are errors.
    model_config = ConfigDict(strict=True, extra="forbid", frozen=True)


class SpacecraftModel(_Strict):
    """``[spacecraft]``: name and mass properties in body axes b1, b2, b3."""

    name: str | None = None
    inertia_kg_m2: Annotated[list[PositiveFinite], Field(min_length=3, max_length=3)] | None = None
    inertia_tensor_kg_m2: Annotated[list[Row3], Field(min_length=3, max_length=3)] | None = None


class AttitudeModel(_Strict):
    """``[attitude]``: which body axis is flown along each orbit axis."""

    along_track: BodyAxis = "b1"
    orbit_normal: BodyAxis = "b2"
    radial: BodyAxis = "b3"


class OrbitModel(_Strict):
    """``[orbit]``: a circular orbit; exactly one of the size keys."""

    body: str | None = None
    mu_km3_s2: PositiveFinite | None = None
    body_radius_km: PositiveFinite | None = None
    altitude_km: Finite | None = None
    radius_km: PositiveFinite | None = None
    period_min: PositiveFinite | None = None
    mean_motion_rev_per_day: PositiveFinite | None = None


class ConfigModel(_Strict):
    """A whole spacecraft config file."""

    schema_version: Literal[1] = 1
    spacecraft: SpacecraftModel
    attitude: AttitudeModel = AttitudeModel()
    orbit: OrbitModel | None = None


#: Keys of ``[orbit]`` that fix the orbit's size; exactly one must be given.
ORBIT_SIZE_KEYS = ("altitude_km", "radius_km", "period_min", "mean_motion_rev_per_day")
