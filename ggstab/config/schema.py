"""The TOML config schema, as strict pydantic models (types, ranges, unknown keys).

Physics checks that span several keys (triangle inequality, symmetry, orbit above
the surface) live in :mod:`ggstab.config.load`, so every problem in a file is
reported in one pass. Keys carry their units; values are converted to SI once,
when the domain objects are built.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

# Numbers are bounded so that squares and products of them stay finite in float64
# (no real mass property or orbit comes near 1e30 in SI-derived units).
PositiveFinite = Annotated[float, Field(gt=0.0, le=1e30, allow_inf_nan=False)]
Finite = Annotated[float, Field(ge=-1e30, le=1e30, allow_inf_nan=False)]
Row3 = Annotated[list[Finite], Field(min_length=3, max_length=3)]
BodyAxis = Literal["b1", "b2", "b3"]


class _Strict(BaseModel):
    # strict: a quoted "100" is an error, not silently 100.0; extra: typos are errors.
    model_config = ConfigDict(strict=True, extra="forbid", frozen=True)


Vector3 = Annotated[list[Finite], Field(min_length=3, max_length=3)]
Positive3 = Annotated[list[PositiveFinite], Field(min_length=3, max_length=3)]
Positive2 = Annotated[list[PositiveFinite], Field(min_length=2, max_length=2)]


class _Component(_Strict):
    """Keys every component has: a name, a mass, a centre and an orientation."""

    name: str | None = None
    mass_kg: PositiveFinite
    position_m: Vector3 = [0.0, 0.0, 0.0]
    orientation_deg: Vector3 = [0.0, 0.0, 0.0]


class PointComponent(_Component):
    """A point mass."""

    shape: Literal["point"]


class BoxComponent(_Component):
    """A solid box; ``size_m`` are its edges along its local x, y, z."""

    shape: Literal["box"]
    size_m: Positive3


class CylinderComponent(_Component):
    """A solid cylinder; its axis is the local z."""

    shape: Literal["cylinder"]
    radius_m: PositiveFinite
    length_m: PositiveFinite


class RodComponent(_Component):
    """A thin rod (a boom) along its local z."""

    shape: Literal["rod"]
    length_m: PositiveFinite


class PlateComponent(_Component):
    """A thin rectangular plate; ``size_m`` are its edges along local x, y (normal z)."""

    shape: Literal["plate"]
    size_m: Positive2


Component = Annotated[
    PointComponent | BoxComponent | CylinderComponent | RodComponent | PlateComponent,
    Field(discriminator="shape"),
]


#: Component table model of each shape name.
SHAPE_MODELS: dict[str, type[_Component]] = {
    "point": PointComponent,
    "box": BoxComponent,
    "cylinder": CylinderComponent,
    "rod": RodComponent,
    "plate": PlateComponent,
}


class SpacecraftModel(_Strict):
    """``[spacecraft]``: name and mass properties in body axes b1, b2, b3."""

    name: Annotated[str, Field(min_length=1)] | None = None
    inertia_kg_m2: Positive3 | None = None
    inertia_tensor_kg_m2: Annotated[list[Row3], Field(min_length=3, max_length=3)] | None = None
    components: Annotated[list[Component], Field(min_length=1)] | None = None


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
