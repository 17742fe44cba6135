"""The TOML config schema, as strict pydantic models (types, ranges, unknown keys).

Physics checks that span several keys (triangle inequality, symmetry, orbit above
the surface) live in :mod:`ggstab.config.spacecraft` and :mod:`ggstab.config.orbit`,
so every problem in a file is reported in one pass. Keys carry their units; values
are converted to SI once, when the domain objects are built.
"""

from __future__ import annotations

import datetime as dt
import math
import typing
from typing import Annotated, ClassVar, Literal

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field
from pydantic_core import PydanticCustomError

from ggstab.core.eccentric.steps import MAX_ECCENTRICITY
from ggstab.core.limits import POSITIVE_RANGE as POSITIVE_RANGE  # the core's limits
from ggstab.core.limits import SIGNED_MAX as SIGNED_MAX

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


NonNegativeFinite = Annotated[
    float,
    Field(ge=0.0, le=SIGNED_MAX, allow_inf_nan=False),
    AfterValidator(_not_tiny),
]


def _direction(value: object, names: tuple[str, ...], kind: str, expected: str) -> object:
    # One message for either form (a union would report a failure for each member).
    if isinstance(value, str):
        if value in names:
            return value
    elif (
        isinstance(value, list)
        and len(value) == 3
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
    ):
        numbers = [float(v) for v in value]
        if not all(math.isfinite(v) and abs(v) <= SIGNED_MAX for v in numbers):
            raise PydanticCustomError(
                kind,
                f"expected a direction of 3 finite numbers of magnitude at most {SIGNED_MAX:g}",
            )
        if any(v != 0.0 and abs(v) < SIGNED_MIN for v in numbers):
            raise PydanticCustomError(
                kind, f"expected components 0 or of magnitude at least {SIGNED_MIN:g}"
            )
        if not any(numbers):
            raise PydanticCustomError(kind, "expected a direction (a non-zero vector)")
        return numbers
    raise PydanticCustomError(kind, expected)


#: A boom's direction by name: a body axis, signed or not (``"b3"`` is ``"+b3"``).
BOOM_DIRECTION_NAMES = tuple(f"{s}b{k}" for s in ("", "+", "-") for k in (1, 2, 3))


def _boom_direction(value: object) -> object:
    return _direction(
        value,
        BOOM_DIRECTION_NAMES,
        "boom_direction",
        'expected a body axis ("b3", "+b3", "-b3", any of b1, b2, b3) or a direction '
        "[x, y, z] in body axes",
    )


class _Component(_Strict):
    """Keys every component has: a name, a mass, a centre and an orientation."""

    #: The keys holding the shape's dimensions, in the order of the core's
    #: :attr:`~ggstab.core.body.shapes.Shape.dimensions` (``size_m[1]``: an entry).
    DIMENSION_KEYS: ClassVar[tuple[str, ...]] = ()

    name: Name | None = Field(
        None,
        description="The component's name, unique in the spacecraft (sweep paths use it); "
        "default component-N",
    )
    mass_kg: PositiveFinite = Field(description="The component's mass")
    position_m: Vector3 = Field(
        [0.0, 0.0, 0.0], description="Its centre of mass in body axes b1, b2, b3"
    )
    orientation_deg: Vector3 = Field(
        [0.0, 0.0, 0.0],
        description="3-2-1 Euler angles (yaw about z, pitch about y, roll about x) of its "
        "local frame from the body axes",
    )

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

    shape: Literal["point"] = Field(description="A point mass: no dimensions")


class BoxComponent(_Component):
    """A solid box; ``size_m`` are its edges along its local x, y, z."""

    DIMENSION_KEYS = ("size_m[0]", "size_m[1]", "size_m[2]")
    shape: Literal["box"] = Field(description="A solid box")
    size_m: Positive3 = Field(description="Edges along its local x, y, z")


class CylinderComponent(_Component):
    """A solid cylinder; its axis is the local z."""

    DIMENSION_KEYS = ("radius_m", "length_m")
    shape: Literal["cylinder"] = Field(description="A solid cylinder, axis along local z")
    radius_m: PositiveFinite = Field(description="Radius")
    length_m: PositiveFinite = Field(description="Length along its local z")


class RodComponent(_Component):
    """A thin rod (a boom) along its local z."""

    DIMENSION_KEYS = ("length_m",)
    shape: Literal["rod"] = Field(description="A thin rod (a boom) along local z")
    length_m: PositiveFinite = Field(description="Length along its local z")
    diameter_m: PositiveFinite | None = Field(
        None,
        description="Its diameter, for the drag and sunlight it catches (a cylinder's "
        "surface); its inertia stays a thin rod's. Without it the rod has no surface",
    )


class PlateComponent(_Component):
    """A thin rectangular plate; ``size_m`` are its edges along local x, y (normal z)."""

    DIMENSION_KEYS = ("size_m[0]", "size_m[1]")
    shape: Literal["plate"] = Field(description="A thin rectangular plate, normal local z")
    size_m: Positive2 = Field(description="Edges along its local x, y")


#: ``[[spacecraft.components]]`` keys a boom does not take, and what it takes instead.
BOOM_INSTEAD = {
    "mass_kg": "a boom takes no mass_kg: its mass is mass_per_length_kg_m × length_m, plus "
    "tip_mass_kg",
    "position_m": "a boom takes no position_m: it starts at root_m and reaches along "
    "direction for length_m",
    "orientation_deg": "a boom takes no orientation_deg: it points along direction",
}


class BoomComponent(_Strict):
    """A deployable boom: a thin rod from ``root_m`` along ``direction``, and a tip mass.

    Its rod (mass ``mass_per_length_kg_m × length_m``, centred at half its length) and its
    tip (a point mass at its end) follow its length: a sweep of ``length_m`` moves both.
    """

    #: The keys of other shapes it refuses, each with what a boom takes instead.
    INSTEAD: ClassVar[dict[str, str]] = BOOM_INSTEAD

    name: Name | None = Field(
        None,
        description="The boom's name, unique in the spacecraft (sweep paths use it); "
        "default component-N",
    )
    shape: Literal["boom"] = Field(
        description="A deployable boom: a thin rod with a tip mass at its end"
    )
    root_m: Vector3 = Field(
        [0.0, 0.0, 0.0], description="Where the boom starts (its root), body axes b1, b2, b3"
    )
    direction: Annotated[str | list[float], BeforeValidator(_boom_direction)] = Field(
        description='Which way it points: a body axis ("b3", "+b3", "-b3", ...) or a vector '
        "[x, y, z] in body axes (its length is ignored)"
    )
    length_m: PositiveFinite = Field(description="Deployed length, from the root to the tip")
    mass_per_length_kg_m: PositiveFinite = Field(
        description="The rod's mass per length (its mass is this times length_m)"
    )
    tip_mass_kg: NonNegativeFinite = Field(
        0.0, description="A point mass at the boom's end; 0 is no tip mass"
    )
    diameter_m: PositiveFinite | None = Field(
        None,
        description="The rod's diameter, for the drag and sunlight it catches (as a rod's); "
        "its inertia stays a thin rod's. Without it the boom has no surface",
    )


_ComponentUnion = (
    PointComponent
    | BoxComponent
    | CylinderComponent
    | RodComponent
    | PlateComponent
    | BoomComponent
)
Component = Annotated[_ComponentUnion, Field(discriminator="shape")]


def _shape_name(model: type[BaseModel]) -> str:
    return str(typing.get_args(model.model_fields["shape"].annotation)[0])


#: The keys every component has, checked alone when its shape is unknown.
CommonComponent = _Component

#: Component table model of each core shape name (the names are the core's).
SHAPE_MODELS: dict[str, type[_Component]] = {
    _shape_name(m): m for m in typing.get_args(_ComponentUnion) if issubclass(m, _Component)
}
#: Every ``[[spacecraft.components]]`` table model by its ``shape``: the core's shapes
#: and a boom (which is made of two of them).
COMPONENT_MODELS: dict[str, type[_Strict]] = {
    _shape_name(m): m for m in typing.get_args(_ComponentUnion)
}


class SpacecraftModel(_Strict):
    """``[spacecraft]``: name and mass properties in body axes b1, b2, b3."""

    name: Name | None = Field(None, description="Shown in reports; default the file name")
    inertia_kg_m2: Positive3 | None = Field(
        None,
        description="Principal moments about b1, b2, b3; each at most the sum of the other "
        "two (triangle inequality)",
    )
    inertia_tensor_kg_m2: Annotated[list[Row3], Field(min_length=3, max_length=3)] | None = Field(
        None,
        description="Instead: the full tensor in body axes (products of inertia with their "
        "sign); symmetric, positive definite",
    )
    components: Annotated[list[Component], Field(min_length=1)] | None = Field(
        None,
        description="Instead: a mass model, [[spacecraft.components]] tables (below)",
    )


class AttitudeModel(_Strict):
    """``[attitude]``: which body axis is flown along each orbit axis."""

    along_track: BodyAxis = Field("b1", description="Body axis along the velocity (roll axis)")
    orbit_normal: BodyAxis = Field("b2", description="Body axis on the orbit normal (pitch axis)")
    radial: BodyAxis = Field("b3", description="Body axis along the zenith (yaw axis)")


#: The years an epoch may be in.
EPOCH_YEARS = (1900, 2100)


def _epoch(value: object) -> object:
    # tomllib gives an offset date-time as an aware datetime, a local one as a naive
    # datetime and a bare date as a date: only the first names an instant.
    if isinstance(value, dt.datetime):
        if value.tzinfo is None or value.utcoffset() is None:
            raise PydanticCustomError(
                "epoch_zone",
                "expected a date-time with its UTC offset, e.g. 2026-06-21T12:00:00Z "
                "(add Z for UTC)",
            )
        low, high = EPOCH_YEARS
        try:
            year = value.astimezone(dt.UTC).year
        except OverflowError:  # 0001-01-01T00:00+01:00 is in year 0 in UTC
            year = 0
        if not low <= year <= high:
            raise PydanticCustomError(
                "epoch_year",
                "expected a year from {low} to {high} (the geomagnetic model starts in 1900, "
                "the sun's low-precision formula holds for a century or two about 2000)",
                {"low": low, "high": high},
            )
        return value
    raise PydanticCustomError(
        "epoch_type",
        "expected a TOML date-time in UTC, e.g. 2026-06-21T12:00:00Z (unquoted)",
    )


#: ``[orbit] epoch``: an instant (an offset date-time), kept as the user wrote it.
Epoch = Annotated[dt.datetime, BeforeValidator(_epoch)]
#: The longest line a TLE may have (69 characters; slack for trailing spaces).
MAX_TLE_LINE = 80
TleLines = Annotated[
    list[Annotated[str, Field(max_length=MAX_TLE_LINE)]], Field(min_length=2, max_length=2)
]
#: An angle from 0 to 180 degrees (an inclination).
Angle180 = Annotated[float, Field(ge=0.0, le=180.0, allow_inf_nan=False)]
#: A fraction from 0 to 1 (a reflectivity, an accommodation coefficient).
Fraction = Annotated[float, Field(ge=0.0, le=1.0, allow_inf_nan=False)]


class OrbitModel(_Strict):
    """``[orbit]``: a circular orbit (one size key) or an eccentric one.

    An eccentric orbit gives ``eccentricity`` with exactly one of
    :data:`ECCENTRIC_SIZE_KEYS` instead of a circular size key.
    """

    body: str | None = Field(
        None, description="Central body: earth (the default), moon or mars, any case"
    )
    mu_km3_s2: PositiveFinite | None = Field(
        None, description="Instead of body: a custom body's gravitational parameter"
    )
    body_radius_km: PositiveFinite | None = Field(
        None, description="The custom body's radius (needed with an altitude)"
    )
    altitude_km: Finite | None = Field(
        None, description="Circular orbit: height above the body's reference radius"
    )
    radius_km: PositiveFinite | None = Field(
        None, description="Circular orbit: radius from the body's centre"
    )
    period_min: PositiveFinite | None = Field(None, description="Circular orbit: period")
    mean_motion_rev_per_day: PositiveFinite | None = Field(
        None, description="Circular orbit: mean motion (TLE units)"
    )
    eccentricity: Finite | None = Field(
        None,
        description=f"An eccentric orbit: from 0 (circular) to {MAX_ECCENTRICITY:g}, with one "
        "of the two keys below",
    )
    semi_major_axis_km: PositiveFinite | None = Field(
        None, description="Eccentric orbit: semi-major axis"
    )
    perigee_altitude_km: Finite | None = Field(
        None, description="Eccentric orbit: perigee height above the body's reference radius"
    )
    inclination_deg: Angle180 | None = Field(
        None,
        description="The orbit plane's inclination to the equator (needed by the "
        "disturbance torques, with epoch)",
    )
    raan_deg: Finite | None = Field(
        None, description="Right ascension of the ascending node (default 0)"
    )
    arg_perigee_deg: Finite | None = Field(
        None, description="Argument of perigee, from the ascending node (default 0)"
    )
    mean_anomaly_deg: Finite | None = Field(
        None,
        description="Mean anomaly at the epoch, from perigee (default 0; on a circular "
        "orbit, the angle from the ascending node)",
    )
    epoch: Epoch | None = Field(
        None,
        description="The date and time the orbit's angles hold at, a TOML date-time in UTC "
        "(2026-06-21T12:00:00Z); the sun, the atmosphere and the field are taken from it",
    )
    tle: TleLines | None = Field(
        None,
        description="Instead of the size, angles and epoch: a two-line element set "
        "[line1, line2], propagated by SGP4 for the disturbances; the attitude verdict "
        "takes a circular orbit of its mean motion",
    )


class WheelModel(_Strict):
    """``[wheel]``: a constant-momentum wheel on the body axis flown on the orbit normal."""

    momentum_N_m_s: Finite = Field(
        description="Constant momentum along the orbit normal, positive along the orbital "
        "angular momentum"
    )


#: Every damper's ``name``: the same key, so one row of the reference.
DAMPER_NAME = (
    "Shown in reports; unique among the [[damper]] tables (sweep paths use it); default damper-N"
)


class RingDamperModel(_Strict):
    """``[[damper]]`` with ``kind = "ring"``: a ring about a body axis, viscously coupled."""

    kind: Literal["ring"] = Field(description="The damper's kind: a viscous ring")
    name: Name | None = Field(None, description=DAMPER_NAME)
    axis: BodyAxis = Field(description="Body axis the ring turns about")
    inertia_kg_m2: PositiveFinite = Field(
        description="Axial moment of the ring, already included in the body's inertia"
    )
    damping_N_m_s: NonNegativeFinite = Field(
        description="Viscous coefficient c: torque -c times the ring's spin relative to the body"
    )


#: A rod's axis by name: a body axis, or its opposite (the sign does not change a
#: rod's torque, but a config may say which way the rod points).
ROD_AXIS_NAMES = ("b1", "b2", "b3", "-b1", "-b2", "-b3")


def _rod_axis(value: object) -> object:
    return _direction(
        value,
        ROD_AXIS_NAMES,
        "rod_axis",
        "expected a body axis (b1, b2, b3, -b1, -b2 or -b3) or a direction [x, y, z] in body axes",
    )


#: ``[[damper]] axis`` of a rod: a signed body-axis name or a non-zero 3-vector.
RodAxis = Annotated[str | list[float], BeforeValidator(_rod_axis)]
#: Most rods of one ``[[damper]]`` table (``count``): rods side by side act as one rod
#: of their total volume, so the count only scales it; a CubeSat flies a few per axis,
#: and a count beyond this is a typo, not a design.
MAX_ROD_COUNT = 1000


class HysteresisDamperModel(_Strict):
    """``[[damper]]`` with ``kind = "hysteresis"``: soft-magnetic rods along one direction.

    The size is ``volume_m3``, or ``length_m`` with ``diameter_m``; the loop is a
    ``material`` of the table (its ``values``), or all three of ``coercivity_A_m``,
    ``remanence_T`` and ``saturation_T``. The rods need the field along the orbit:
    ``[orbit]`` with its inclination and epoch (or a TLE).
    """

    kind: Literal["hysteresis"] = Field(
        description="Soft-magnetic hysteresis rods (the Flatley-Henretty loop model)"
    )
    name: Name | None = Field(None, description=DAMPER_NAME)
    axis: RodAxis = Field(
        description='The rods\' direction in body axes: "b1", "b2", "b3" (or "-b1", ...), '
        "or a vector [x, y, z] (its length is ignored)"
    )
    volume_m3: NonNegativeFinite | None = Field(
        None,
        description="Volume of one rod (m^3); 0 is a rod that does nothing. Or give "
        "length_m and diameter_m",
    )
    length_m: PositiveFinite | None = Field(
        None, description="Instead of volume_m3: one rod's length, with diameter_m"
    )
    diameter_m: PositiveFinite | None = Field(
        None, description="Instead of volume_m3: one rod's diameter (volume π d² L / 4)"
    )
    count: Annotated[int, Field(ge=1, le=MAX_ROD_COUNT)] = Field(
        1, description="Identical rods side by side along the axis; they act as one rod"
    )
    material: Name | None = Field(
        None,
        description="An alloy of ggstab's table (HyMu-80), any case; or give the three "
        "loop values",
    )
    values: Literal["apparent", "bulk"] | None = Field(
        None,
        description='With material: the loop in a rod ("apparent", the default) or the '
        'alloy\'s own ("bulk")',
    )
    coercivity_A_m: PositiveFinite | None = Field(
        None, description="Instead of material: the loop's coercivity H_c (A/m)"
    )
    remanence_T: PositiveFinite | None = Field(
        None, description="Instead of material: its remanence B_r (T), less than saturation_T"
    )
    saturation_T: PositiveFinite | None = Field(
        None, description="Instead of material: its saturation flux density B_s (T)"
    )


class EddyDamperModel(_Strict):
    """``[[damper]]`` with ``kind = "eddy"``: a conducting body damped by eddy currents.

    Its torque is k B × Ḃ, with Ḃ the field's rate in body axes (−k |B|² ω⊥ for a field
    fixed in space); it needs the field along the orbit, as the rods do.
    """

    kind: Literal["eddy"] = Field(description="An eddy-current damper")
    name: Name | None = Field(None, description=DAMPER_NAME)
    coefficient: NonNegativeFinite = Field(
        description="k (N m s/T^2): the torque k B × Ḃ, Ḃ the field's rate in body axes"
    )


_DamperUnion = RingDamperModel | HysteresisDamperModel | EddyDamperModel
Damper = Annotated[_DamperUnion, Field(discriminator="kind")]

#: Damper table model of each kind.
DAMPER_MODELS: dict[str, type[_Strict]] = {
    str(typing.get_args(m.model_fields["kind"].annotation)[0]): m
    for m in typing.get_args(_DamperUnion)
}


SOLAR_PRESETS = ("low", "mean", "high")


class AeroModel(_Strict):
    """``[aero]``: aerodynamic torque, a simple form or the spacecraft's surfaces.

    With ``drag_coefficient`` (and the area and centre of pressure) the drag is one force
    at the centre of pressure; without it every surface (from the components and the
    ``[[surface]]`` tables) meets the flow as a free-molecular flat plate.
    """

    drag_coefficient: PositiveFinite | None = Field(
        None, description="Simple form: C_D (2.2 is usual in free-molecular flow)"
    )
    reference_area_m2: PositiveFinite | None = Field(
        None, description="Simple form: the area C_D refers to"
    )
    center_of_pressure_m: Vector3 | None = Field(
        None, description="Simple form: where the drag acts, body axes, from the centre of mass"
    )
    accommodation: Fraction | None = Field(
        None,
        description="Surfaces: the share of molecules re-emitted diffusely (1, the default) "
        "rather than reflected specularly (0), for surfaces that do not give their own",
    )


class SrpModel(_Strict):
    """``[srp]``: solar radiation pressure, a simple form or the spacecraft's surfaces."""

    reflectivity_coefficient: (
        Annotated[float, Field(ge=1.0, le=2.0, allow_inf_nan=False)] | None
    ) = Field(
        None,
        description="Simple form: C_R from 1 (absorbing) to 2 (a mirror facing the sun)",
    )
    reference_area_m2: PositiveFinite | None = Field(
        None, description="Simple form: the area the sunlight falls on"
    )
    center_of_pressure_m: Vector3 | None = Field(
        None,
        description="Simple form: where the pressure acts, body axes, from the centre of mass",
    )
    specular: Fraction | None = Field(
        None, description="Surfaces: share of sunlight reflected as by a mirror (default 0)"
    )
    diffuse: Fraction | None = Field(
        None, description="Surfaces: share reflected diffusely (default 0; the rest is absorbed)"
    )


class SurfaceModel(_Strict):
    """``[[surface]]``: one flat face that meets the flow and the sunlight."""

    name: Name | None = Field(None, description="Shown in reports")
    area_m2: PositiveFinite = Field(description="The face's area")
    normal: Vector3 = Field(description="Its outward normal in body axes (its length is ignored)")
    center_m: Vector3 = Field(
        description="Its centre in body axes, from the same origin as the components' "
        "position_m (the centre of mass when the config gives the inertia)"
    )
    accommodation: Fraction | None = Field(None, description="Default [aero].accommodation")
    specular: Fraction | None = Field(None, description="Default [srp].specular")
    diffuse: Fraction | None = Field(None, description="Default [srp].diffuse")


class MagneticModel(_Strict):
    """``[magnetic]``: the spacecraft's magnetic dipole (residual or permanent)."""

    dipole_A_m2: Vector3 = Field(description="The dipole moment in body axes")


class EnvironmentModel(_Strict):
    """``[environment]``: solar activity and the models along the orbit."""

    solar: Literal["low", "mean", "high"] = Field(
        "mean", description="Solar and geomagnetic activity preset (published levels)"
    )
    f107: Annotated[float, Field(gt=0.0, le=1000.0, allow_inf_nan=False)] | None = Field(
        None, description="Daily F10.7 solar flux (sfu), instead of the preset's"
    )
    f107a: Annotated[float, Field(gt=0.0, le=1000.0, allow_inf_nan=False)] | None = Field(
        None, description="81-day mean F10.7 (sfu), instead of the preset's"
    )
    ap: Annotated[float, Field(ge=0.0, le=400.0, allow_inf_nan=False)] | None = Field(
        None, description="Daily geomagnetic Ap index, instead of the preset's"
    )
    density_kg_m3: Annotated[float, Field(ge=0.0, le=1.0, allow_inf_nan=False)] | None = Field(
        None, description="A constant air density instead of the atmosphere model"
    )
    atmosphere_model: Literal["msis2.1", "msis2.0", "nrlmsise00"] = Field(
        "msis2.1", description="NRLMSIS version (through pymsis)"
    )
    field_model: Literal["igrf", "dipole"] = Field(
        "igrf", description="Geomagnetic field: IGRF-14, or its centred dipole"
    )


#: Most ``[[surface]]`` tables a config may have (a detailed panel model has hundreds).
MAX_SURFACES = 1000


#: Most ring dampers a config may have. A spacecraft flies one to three ring
#: dampers (one per axis at most, e.g. DeBra and Delp's yaw ring); every ring adds
#: two states to the linear system, whose roots cost the cube of its size, and a row
#: to every report, so a file of thousands (5000 rings: 135 s and 1.6 GB) is refused
#: before any of that work (:data:`MAX_DAMPERS` first, then this in
#: :func:`ggstab.config.spacecraft.wheel_damper_issues`).
MAX_RING_DAMPERS = 16
#: Most ``[[damper]]`` tables of any kind. Rods are cheap (one state each in the
#: simulation, none in the linear system) and a CubeSat flies a few per axis, but each
#: is a row of every report and a loop on the rods' picture: 64 is far beyond any
#: design and keeps a hostile file of thousands from being read into objects.
MAX_DAMPERS = 64


#: Most ``[design.variables]`` a config may have, and most ``[design.set]`` relations.
MAX_DESIGN_VARIABLES = 64
MAX_DESIGN_RELATIONS = 256


class DesignModel(_Strict):
    """``[design]``: design variables and the numbers that follow them.

    The config as written is the design at its variables' values: ``check`` and
    ``simulate`` read the numbers as written; a sweep (or a design search) that moves a
    variable (``design.<name>``) moves every number ``[design.set]`` derives from it.
    Names and expressions are checked by :mod:`ggstab.config.design`.
    """

    variables: Annotated[dict[str, Finite], Field(max_length=MAX_DESIGN_VARIABLES)] = Field(
        default_factory=dict,
        description="Each design variable's name (an identifier) and its value in this design; "
        f"at most {MAX_DESIGN_VARIABLES}",
    )
    set: Annotated[dict[str, str], Field(max_length=MAX_DESIGN_RELATIONS)] = Field(
        default_factory=dict,
        description="A number of this file by its sweep path (quoted) = an expression of the "
        "variables (a string) giving its value in the key's unit; the number as written must "
        f"equal it at the variables' values; at most {MAX_DESIGN_RELATIONS}",
    )


class ConfigModel(_Strict):
    """A whole spacecraft config file."""

    schema_version: SchemaVersion = Field(1, description="The file format's version")
    spacecraft: SpacecraftModel = Field(description="The spacecraft's mass properties")
    attitude: AttitudeModel = Field(
        AttitudeModel(), description="Which body axis is flown along each orbit axis"
    )
    orbit: OrbitModel | None = Field(
        None, description="The orbit; without it, results are in units of the orbit rate"
    )
    wheel: WheelModel | None = Field(None, description="A constant-momentum pitch wheel")
    damper: Annotated[list[Damper], Field(max_length=MAX_DAMPERS)] | None = Field(
        None, description="Dampers (rings, hysteresis rods, eddy currents), [[damper]] tables"
    )
    aero: AeroModel | None = Field(None, description="Aerodynamic torque (a disturbance source)")
    srp: SrpModel | None = Field(
        None, description="Solar radiation pressure (a disturbance source)"
    )
    magnetic: MagneticModel | None = Field(
        None, description="A magnetic dipole on board (a disturbance source)"
    )
    surface: Annotated[list[SurfaceModel], Field(max_length=MAX_SURFACES)] | None = Field(
        None, description="Flat faces for drag and sunlight, [[surface]] tables"
    )
    environment: EnvironmentModel | None = Field(
        None, description="Solar activity and environment models for the disturbance torques"
    )
    design: DesignModel | None = Field(
        None, description="Design variables and the numbers derived from them"
    )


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
