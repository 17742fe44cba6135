"""The TOML config schema, as strict pydantic models (types, ranges, unknown keys).

Physics checks that span several keys (triangle inequality, symmetry, orbit above
the surface) live in :mod:`ggstab.config.spacecraft` and :mod:`ggstab.config.orbit`,
so every problem in a file is reported in one pass. Keys carry their units; values
are converted to SI once, when the domain objects are built.
"""

from __future__ import annotations

import math
import typing
from typing import Annotated, ClassVar, Literal

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field
from pydantic_core import PydanticCustomError

#: Bounds of positive quantities (moments, masses, sizes, orbit values, mu): squares
#: and products of them stay finite and normal in float64, and no real mass property
#: or orbit comes near either end in SI-derived units.
POSITIVE_RANGE = (1e-30, 1e30)
#: Largest magnitude of a signed number (tensor entries, positions, angles, altitude).
SIGNED_MAX = 1e30
#: Smallest nonzero magnitude of a signed number: below it (subnormal numbers start
#: at 2.2e-308) a value has lost precision, and nothing physical is that small.
SIGNED_MIN = 1e-300


def _positive_range(value: float) -> float:
    # Runs after gt=0, so 0 and negatives keep their "> 0" message.
    low, high = POSITIVE_RANGE
    if not low <= value <= high:
        raise PydanticCustomError(
            "positive_range",
            "expected a number from {low:g} to {high:g}",
            {"low": low, "high": high},
        )
    return value


def _not_tiny(value: float) -> float:
    if value != 0.0 and abs(value) < SIGNED_MIN:
        raise PydanticCustomError(
            "tiny_number",
            "expected 0 or a number of magnitude at least {low:g}",
            {"low": SIGNED_MIN},
        )
    return value


def _integer_one(value: object) -> object:
    # Literal[1] alone accepts 1.0 and true (they compare equal to 1).
    if type(value) is not int or value != 1:
        raise PydanticCustomError("schema_version", "expected the integer 1")
    return value


PositiveFinite = Annotated[
    float, Field(gt=0.0, allow_inf_nan=False), AfterValidator(_positive_range)
]
Finite = Annotated[
    float,
    Field(ge=-SIGNED_MAX, le=SIGNED_MAX, allow_inf_nan=False),
    AfterValidator(_not_tiny),
]
#: ``schema_version``: the integer 1 (not 1.0, not true).
SchemaVersion = Annotated[Literal[1], BeforeValidator(_integer_one)]
#: A name given by the user: a non-empty string.
Name = Annotated[str, Field(min_length=1)]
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

    #: The keys holding the shape's dimensions, in the order of the core's
    #: :attr:`~ggstab.core.body.shapes.Shape.dimensions` (``size_m[1]``: an entry).
    DIMENSION_KEYS: ClassVar[tuple[str, ...]] = ()

    name: Name | None = None
    mass_kg: PositiveFinite
    position_m: Vector3 = [0.0, 0.0, 0.0]
    orientation_deg: Vector3 = [0.0, 0.0, 0.0]

    def dimensions(self) -> list[float]:
        """Return the dimension values in the core's order."""
        out = []
        for key in self.DIMENSION_KEYS:
            name, _, index = key.partition("[")
            value = getattr(self, name)
            out.append(float(value[int(index[:-1])] if index else value))
        return out


class PointComponent(_Component):
    """A point mass."""

    shape: Literal["point"]


class BoxComponent(_Component):
    """A solid box; ``size_m`` are its edges along its local x, y, z."""

    DIMENSION_KEYS = ("size_m[0]", "size_m[1]", "size_m[2]")
    shape: Literal["box"]
    size_m: Positive3


class CylinderComponent(_Component):
    """A solid cylinder; its axis is the local z."""

    DIMENSION_KEYS = ("radius_m", "length_m")
    shape: Literal["cylinder"]
    radius_m: PositiveFinite
    length_m: PositiveFinite


class RodComponent(_Component):
    """A thin rod (a boom) along its local z."""

    DIMENSION_KEYS = ("length_m",)
    shape: Literal["rod"]
    length_m: PositiveFinite


class PlateComponent(_Component):
    """A thin rectangular plate; ``size_m`` are its edges along local x, y (normal z)."""

    DIMENSION_KEYS = ("size_m[0]", "size_m[1]")
    shape: Literal["plate"]
    size_m: Positive2


_ComponentUnion = PointComponent | BoxComponent | CylinderComponent | RodComponent | PlateComponent
Component = Annotated[_ComponentUnion, Field(discriminator="shape")]


def _shape_name(model: type[_Component]) -> str:
    return str(typing.get_args(model.model_fields["shape"].annotation)[0])


#: The keys every component has, checked alone when its shape is unknown.
CommonComponent = _Component

#: Component table model of each shape name (the names are the core's).
SHAPE_MODELS: dict[str, type[_Component]] = {
    _shape_name(m): m for m in typing.get_args(_ComponentUnion)
}


class SpacecraftModel(_Strict):
    """``[spacecraft]``: name and mass properties in body axes b1, b2, b3."""

    name: Name | None = None
    inertia_kg_m2: Positive3 | None = None
    inertia_tensor_kg_m2: Annotated[list[Row3], Field(min_length=3, max_length=3)] | None = None
    components: Annotated[list[Component], Field(min_length=1)] | None = None


class AttitudeModel(_Strict):
    """``[attitude]``: which body axis is flown along each orbit axis."""

    along_track: BodyAxis = "b1"
    orbit_normal: BodyAxis = "b2"
    radial: BodyAxis = "b3"


class OrbitModel(_Strict):
    """``[orbit]``: a circular orbit (one size key) or an eccentric one.

    An eccentric orbit gives ``eccentricity`` with exactly one of
    :data:`ECCENTRIC_SIZE_KEYS` instead of a circular size key.
    """

    body: str | None = None
    mu_km3_s2: PositiveFinite | None = None
    body_radius_km: PositiveFinite | None = None
    altitude_km: Finite | None = None
    radius_km: PositiveFinite | None = None
    period_min: PositiveFinite | None = None
    mean_motion_rev_per_day: PositiveFinite | None = None
    eccentricity: Finite | None = None
    semi_major_axis_km: PositiveFinite | None = None
    perigee_altitude_km: Finite | None = None


class WheelModel(_Strict):
    """``[wheel]``: a constant-momentum wheel on the body axis flown on the orbit normal."""

    #: Momentum along the orbit normal, positive along the orbital angular momentum.
    momentum_N_m_s: Finite


NonNegativeFinite = Annotated[
    float,
    Field(ge=0.0, le=SIGNED_MAX, allow_inf_nan=False),
    AfterValidator(_not_tiny),
]


class RingDamperModel(_Strict):
    """``[[damper]]`` with ``kind = "ring"``: a ring about a body axis, viscously coupled."""

    kind: Literal["ring"]
    name: Name | None = None
    axis: BodyAxis
    inertia_kg_m2: PositiveFinite
    damping_N_m_s: NonNegativeFinite


#: Most ``[[damper]]`` tables a config may have. A spacecraft flies one to three ring
#: dampers (one per axis at most, e.g. DeBra and Delp's yaw ring); every ring adds
#: two states to the linear system, whose roots cost the cube of its size, and a row
#: to every report, so a file of thousands (5000 rings: 135 s and 1.6 GB) is refused
#: before any of that work.
MAX_RING_DAMPERS = 16


class ConfigModel(_Strict):
    """A whole spacecraft config file."""

    schema_version: SchemaVersion = 1
    spacecraft: SpacecraftModel
    attitude: AttitudeModel = AttitudeModel()
    orbit: OrbitModel | None = None
    wheel: WheelModel | None = None
    damper: Annotated[list[RingDamperModel], Field(max_length=MAX_RING_DAMPERS)] | None = None


#: Keys of ``[orbit]`` that fix the orbit's size (exactly one must be given), each
#: with the SI quantity it gives (:data:`~ggstab.core.orbit.ORBIT_SIZES`) and the
#: factor from its unit to SI: the one place where orbit units are converted.
ORBIT_SIZE_KEYS: dict[str, tuple[str, float]] = {
    "altitude_km": ("altitude_m", 1e3),
    "radius_km": ("radius_m", 1e3),
    "period_min": ("period_s", 60.0),
    "mean_motion_rev_per_day": ("mean_motion_rad_s", 2.0 * math.pi / 86400.0),
}
#: Keys of ``[orbit]`` that fix an eccentric orbit's size (exactly one, with
#: ``eccentricity``): the semi-major axis, or the perigee altitude above the body's radius.
ECCENTRIC_SIZE_KEYS = ("semi_major_axis_km", "perigee_altitude_km")
#: Factor from km (and km^3/s^2 for mu: 1e9) to SI.
KM = 1e3
KM3 = 1e9
