"""Dotted paths into a base config: which numbers a sweep may vary.

Paths name a number of the base spacecraft config by its TOML key, components by name
or index: ``spacecraft.inertia_kg_m2[0]``, ``spacecraft.inertia_tensor_kg_m2[0][1]``
(an off-diagonal entry sets both symmetric entries),
``spacecraft.components.boom.length_m``, ``spacecraft.components[2].position_m[2]``,
``orbit.altitude_km``; a boom's (``shape = "boom"``)
``spacecraft.components.<name>.length_m`` (its rod and tip follow),
``.mass_per_length_kg_m``, ``.tip_mass_kg``, ``.root_m[0]`` to ``.root_m[2]`` and
``.direction[0]`` to ``.direction[2]`` (the unit vector the config resolved; each case's
direction is normalized again, a zero vector is an invalid case); the pitch wheel's
``wheel.momentum_N_m_s`` (with an orbit, even
when the base has no ``[wheel]``: its momentum is then 0); a ring damper's
``damper.<name>.damping_N_m_s`` or ``damper[0].inertia_kg_m2`` (by name, or by index
in the file's ``[[damper]]`` order, whatever their kind; unnamed dampers are
``damper-1``, ``damper-2``, ... by that order, as the config's messages number them);
a hysteresis rod's ``damper.<name>.volume_m3``, ``.count`` (whole numbers),
``.coercivity_A_m``, ``.remanence_T``, ``.saturation_T`` (a material's numbers are the
table's), ``.axis[0]`` to ``.axis[2]`` (the unit vector the config resolved; each
case's axis is normalized again, a zero vector is an invalid case) and, when the base
gives them, ``.length_m`` and ``.diameter_m`` (the volume follows, π d² L / 4); an
eddy-current damper's ``damper.<name>.coefficient``; and, in
a spec with a ``[simulation]`` table, the start of the simulation:
``simulation.angles_deg[1]``, ``simulation.rates_deg_s[0]``. With disturbances or
magnetic dampers in the base, also where the orbit lies (``orbit.inclination_deg``,
``orbit.raan_deg``, ``orbit.arg_perigee_deg``, ``orbit.mean_anomaly_deg``: the field
along it); with disturbances (the pointing budget), also the dipole
(``magnetic.dipole_A_m2[2]``), solar activity (``environment.f107``, ``environment.f107a``,
``environment.ap``) and a constant density the base gives (``environment.density_kg_m3``),
the simple forms' numbers (``aero.drag_coefficient``, ``aero.reference_area_m2``,
``aero.center_of_pressure_m[0]``, ``srp.reflectivity_coefficient``, ...) and a rod's or
a boom's ``diameter_m`` (its surface); with a ``[design]`` table in the base, each design
variable, ``design.<name>`` (any real value: what ``[design.set]`` derives from it moves
with it, :mod:`ggstab.sweep.derived`). Paths are resolved against
the validated base (:class:`~ggstab.domain.Case`) and simulation, and each knows its
factor to SI: sweep values stay in the key's unit (as the user wrote them) until a
chunk is evaluated.
"""

from __future__ import annotations

import difflib
import math
import re
from dataclasses import dataclass
from typing import Any, Protocol

from ggstab.config.schema import KM, KM3, MAX_ROD_COUNT, ORBIT_SIZE_KEYS, SHAPE_MODELS

# The limits a config sets, for the evaluation of swept values (a ring's inertia in
# POSITIVE_RANGE; a wheel momentum or a damping of magnitude at most SIGNED_MAX): past
# them the roots are rounding noise, and check refuses such a config.
from ggstab.config.schema import POSITIVE_RANGE as POSITIVE_RANGE
from ggstab.config.schema import SIGNED_MAX as SIGNED_MAX
from ggstab.config.spacecraft import damper_name
from ggstab.core.body.boom import Boom
from ggstab.domain import Case, EddyDamper, HysteresisRod, RingDamper


class SimulationStart(Protocol):
    """The start of a sweep's ``[simulation]`` (a :class:`~ggstab.sweep.spec.SweepSimulation`).

    Only the start is needed here, and naming the spec's class would close an import
    circle (the spec's parameters are paths of this module).
    """

    @property
    def angles_deg(self) -> tuple[float, float, float]:
        """Start angles as written, degrees."""
        ...

    @property
    def rates_deg_s(self) -> tuple[float, float, float]:
        """Start rates as written, degrees per second."""
        ...


_TOKEN = re.compile(r"([A-Za-z_][A-Za-z0-9_-]*)|\[(\d+)\]")
#: Factor from degrees (and deg/s) to radians (rad/s): ``math.radians`` to the bit.
DEG = math.pi / 180.0
#: Keys of ``[simulation]`` that are one per sweep: why, and what to do instead.
_SAMPLES = "with the same number of samples for every case"
_FIXED_SIMULATION_KEYS = {
    "orbits": (_SAMPLES, "number of orbits"),
    "samples_per_orbit": (_SAMPLES, "sample interval"),
    "sample_s": (_SAMPLES, "sample interval"),
    "rtol": ("at one tolerance", "tolerance"),
}


@dataclass(frozen=True)
class NumericPath:
    """A resolved path.

    Attributes
    ----------
    text : str
        Canonical dotted text (components by name).
    target : tuple
        What it sets: ``("moment", i)``, ``("tensor", i, j)``,
        ``("component", index, attribute, k)`` (for a boom, attribute ``length_m``,
        ``mass_per_length_kg_m``, ``tip_mass_kg``, ``root_m``, ``direction`` or
        ``diameter_m``), ``("orbit", quantity)`` with
        quantity ``size``, ``mu`` or ``body_radius``, ``("wheel", "momentum")``,
        ``("damper", index, "inertia" | "damping")`` (index among the rings),
        ``("rod", index, quantity)`` (index among the rods; quantity ``volume``,
        ``length``, ``diameter``, ``count``, ``coercivity``, ``remanence`` or
        ``saturation``), ``("rod", index, "axis", k)``, ``("eddy", index,
        "coefficient")``, ``("simulation", start, i)``
        with start ``angles`` (rad in SI) or ``rates`` (rad/s in SI, ω_B/O); for the
        pointing budget ``("geometry", element)`` (rad in SI), ``("dipole", k)``,
        ``("environment", name)`` and ``(table, "coefficient" | "area" | "center", k)``
        with table ``aero`` or ``srp``; ``("design", name)`` for a design variable.
    base_value : float
        Its value in the base config, in the key's unit.
    positive : bool
        Whether valid values must be > 0.
    to_si : float
        Factor from the key's unit to SI.
    nonnegative : bool
        Whether valid values must be >= 0 (a damping: 0 is a free ring).
    bounds : tuple of float, or None
        The closed range a config accepts, in the key's unit (solar indices, a
        reflectivity coefficient, an inclination), and > 0 as well when ``positive``: a
        swept value outside it makes the case invalid (a grid value outside it is refused
        when the spec is loaded).
    integer : bool
        Whether only whole numbers are values (a rod count): others are refused when
        the spec is loaded, and a distribution is (its draws are not whole).
    """

    text: str
    target: tuple[Any, ...]
    base_value: float
    positive: bool
    to_si: float = 1.0
    nonnegative: bool = False
    bounds: tuple[float, float] | None = None
    integer: bool = False


def sweepable(case: Case, simulation: SimulationStart | None = None) -> dict[str, NumericPath]:
    """Return every path a sweep may vary in a validated base, by canonical text."""
    out: dict[str, NumericPath] = {}

    def add(
        text: str,
        target: tuple[Any, ...],
        value: Any,
        positive: bool,
        si: float = 1.0,
        nonnegative: bool = False,
        bounds: tuple[float, float] | None = None,
        integer: bool = False,
    ) -> None:
        out[text] = NumericPath(
            text, target, float(value), positive, si, nonnegative, bounds, integer
        )

    sc = case.spacecraft
    t = sc.inertia_tensor_kg_m2
    if sc.principal:
        for i in range(3):
            add(f"spacecraft.inertia_kg_m2[{i}]", ("moment", i), t[i, i], True)
    elif not sc.components:
        for i in range(3):
            for j in range(i, 3):
                add(
                    f"spacecraft.inertia_tensor_kg_m2[{i}][{j}]", ("tensor", i, j), t[i, j], i == j
                )
    for n, comp in enumerate(sc.components):
        stem = f"spacecraft.components.{comp.name}"
        if isinstance(comp, Boom):
            _boom_paths(stem, n, comp, case.disturbances is not None, add)
            continue
        add(f"{stem}.mass_kg", ("component", n, "mass_kg", 0), comp.mass_kg, True)
        for attr in ("position_m", "orientation_deg"):
            vec = getattr(comp, attr)
            for k in range(3):
                add(f"{stem}.{attr}[{k}]", ("component", n, attr, k), vec[k], False)
        for k, key in enumerate(SHAPE_MODELS[comp.shape].DIMENSION_KEYS):
            add(f"{stem}.{key}", ("component", n, "dims", k), comp.dims[k], True)
        if comp.diameter_m is not None and case.disturbances is not None:
            # A rod's outer surface: the drag and sunlight it catches (not its inertia).
            add(f"{stem}.diameter_m", ("component", n, "diameter_m", 0), comp.diameter_m, True)
    orbit = case.orbit
    if orbit is not None and not _propagated(case):
        key, factor = next((k, f) for k, (q, f) in ORBIT_SIZE_KEYS.items() if q == orbit.size)
        if orbit.eccentricity > 0.0:
            key = "semi_major_axis_km"  # an eccentric orbit's size, as check resolves it
        add(f"orbit.{key}", ("orbit", "size"), orbit.size_value / factor, True, factor)
        if orbit.eccentricity > 0.0 or orbit.size == "radius_m":
            # The semi-major axis stays as resolved (a perigee altitude becomes a).
            add("orbit.eccentricity", ("orbit", "eccentricity"), orbit.eccentricity, False)
        if orbit.body is None:
            add("orbit.mu_km3_s2", ("orbit", "mu"), orbit.mu_m3_s2 / KM3, True, KM3)
            if orbit.body_radius_m is not None:
                add(
                    "orbit.body_radius_km",
                    ("orbit", "body_radius"),
                    orbit.body_radius_m / KM,
                    True,
                    KM,
                )
    if case.disturbances is not None:
        _disturbance_paths(case, add)
    if orbit is not None:
        # The wheel and the dampings act through h/Ω and c/Ω: without an orbit they are 0.
        add("wheel.momentum_N_m_s", ("wheel", "momentum"), sc.wheel_momentum_N_m_s, False)
    for n, d in enumerate(sc.dampers):
        stem = f"damper.{file_damper_name(n, d)}"
        add(f"{stem}.inertia_kg_m2", ("damper", n, "inertia"), d.inertia_kg_m2, True)
        if orbit is not None:
            add(
                f"{stem}.damping_N_m_s",
                ("damper", n, "damping"),
                d.damping_N_m_s,
                False,
                nonnegative=True,
            )
    if case.magnetic_dampers is not None:
        if case.disturbances is None:
            _geometry_paths(case, add)  # the field along the orbit drives them
        _magnetic_paths(case, add)
    if case.design is not None:
        # A design variable moves what [design.set] derives from it (sweep.derived).
        for name, value in case.design.variables:
            add(f"design.{name}", ("design", name), value, False)
    if simulation is not None:
        for start, vec in (("angles", simulation.angles_deg), ("rates", simulation.rates_deg_s)):
            key = "angles_deg" if start == "angles" else "rates_deg_s"
            for i in range(3):
                add(f"simulation.{key}[{i}]", ("simulation", start, i), vec[i], False, DEG)
    return out


def _boom_paths(stem: str, n: int, boom: Boom, surfaces: bool, add: Any) -> None:
    """Add a boom's numbers: its length, mass per length, tip mass, root and direction.

    Each with the range a config accepts: a swept value outside it (L <= 0, λ <= 0, a
    negative tip mass) is an invalid case; a grid value outside it is refused at load.
    """
    add(
        f"{stem}.length_m",
        ("component", n, "length_m", 0),
        boom.length_m,
        True,
        bounds=POSITIVE_RANGE,
    )
    add(
        f"{stem}.mass_per_length_kg_m",
        ("component", n, "mass_per_length_kg_m", 0),
        boom.mass_per_length_kg_m,
        True,
        bounds=POSITIVE_RANGE,
    )
    add(
        f"{stem}.tip_mass_kg",
        ("component", n, "tip_mass_kg", 0),
        boom.tip_mass_kg,
        False,
        nonnegative=True,
        bounds=(0.0, SIGNED_MAX),
    )
    for attr in ("root_m", "direction"):
        vec = getattr(boom, attr)
        for k in range(3):
            add(f"{stem}.{attr}[{k}]", ("component", n, attr, k), vec[k], False)
    if boom.diameter_m is not None and surfaces:
        # The rod's outer surface: the drag and sunlight it catches (not its inertia).
        add(f"{stem}.diameter_m", ("component", n, "diameter_m", 0), boom.diameter_m, True)


def file_damper_name(position: int, d: RingDamper | HysteresisRod | EddyDamper) -> str:
    """Return a damper's name: its own, or ``damper-N`` by its place in the file.

    ``position`` (its place among the dampers of its kind) stands in for a damper not
    built from a file (no ``index``).
    """
    return damper_name(position if d.index is None else d.index, d.name)


def _all_dampers(case: Case) -> list[RingDamper | HysteresisRod | EddyDamper]:
    """Return every damper of the base, in the file's ``[[damper]]`` order."""
    dampers: list[RingDamper | HysteresisRod | EddyDamper] = list(case.spacecraft.dampers)
    if case.magnetic_dampers is not None:
        dampers += [*case.magnetic_dampers.rods, *case.magnetic_dampers.eddy]
    order = [d.index if d.index is not None else n for n, d in enumerate(dampers)]
    return [d for _, d in sorted(zip(order, dampers, strict=True), key=lambda t: t[0])]


#: A rod's loop keys: the target's quantity and the domain attribute.
ROD_LOOP_KEYS = (
    ("coercivity_A_m", "coercivity"),
    ("remanence_T", "remanence"),
    ("saturation_T", "saturation"),
)


def _magnetic_paths(case: Case, add: Any) -> None:
    """Add the numbers of the hysteresis rods and eddy-current dampers a sweep may vary.

    Each with the range a config accepts (``bounds``): a swept value outside it is an
    invalid case, as the config would refuse it.
    """
    dampers = case.magnetic_dampers
    assert dampers is not None
    nonnegative = (0.0, SIGNED_MAX)
    for k, rod in enumerate(dampers.rods):
        stem = f"damper.{file_damper_name(k, rod)}"
        add(
            f"{stem}.volume_m3",
            ("rod", k, "volume"),
            rod.volume_m3,
            False,
            nonnegative=True,
            bounds=nonnegative,
        )
        for key, quantity in (("length_m", "length"), ("diameter_m", "diameter")):
            given = getattr(rod, key)
            if given is not None:
                add(f"{stem}.{key}", ("rod", k, quantity), given, True, bounds=POSITIVE_RANGE)
        add(
            f"{stem}.count",
            ("rod", k, "count"),
            rod.count,
            False,
            bounds=(1.0, float(MAX_ROD_COUNT)),
            integer=True,
        )
        for key, quantity in ROD_LOOP_KEYS:
            add(
                f"{stem}.{key}",
                ("rod", k, quantity),
                getattr(rod, key),
                True,
                bounds=POSITIVE_RANGE,
            )
        for i in range(3):
            add(f"{stem}.axis[{i}]", ("rod", k, "axis", i), rod.axis[i], False)
    for k, eddy in enumerate(dampers.eddy):
        add(
            f"damper.{file_damper_name(k, eddy)}.coefficient",
            ("eddy", k, "coefficient"),
            eddy.coefficient,
            False,
            nonnegative=True,
            bounds=nonnegative,
        )


#: Where the orbit lies: the key, the geometry's attribute (radians), the config's range.
GEOMETRY_KEYS = (
    ("inclination_deg", "inclination", (0.0, 180.0)),
    ("raan_deg", "raan", None),
    ("arg_perigee_deg", "arg_perigee", None),
    ("mean_anomaly_deg", "mean_anomaly", None),
)
#: Solar activity and a constant density: the key, the target, the config's range, and
#: whether its lower end is excluded (a flux of 0 is no sun the models know).
ENVIRONMENT_KEYS = (
    ("f107", "f107", (0.0, 1000.0), True),
    ("f107a", "f107a", (0.0, 1000.0), True),
    ("ap", "ap", (0.0, 400.0), False),
    ("density_kg_m3", "density", (0.0, 1.0), False),
)
#: The simple forms' coefficient key and its range (C_D > 0; C_R from 1 to 2).
FORM_COEFFICIENTS = {
    "aero": ("drag_coefficient", None),
    "srp": ("reflectivity_coefficient", (1.0, 2.0)),
}


def _propagated(case: Case) -> bool:
    """Whether the budget's orbit is a two-line element set's SGP4 propagation.

    Its size and elements are then the element set's, which a sweep cannot move: the
    torques (and the field that drives magnetic dampers) would stay on the propagated
    orbit while the verdict moved.
    """
    orbit = case.orbit
    geometry = None if orbit is None else orbit.geometry
    along = case.disturbances is not None or case.magnetic_dampers is not None
    return along and geometry is not None and geometry.tle is not None


def _geometry_paths(case: Case, add: Any) -> None:
    """Add where the orbit lies (the field along it, the torques), unless propagated."""
    orbit = case.orbit
    geometry = None if orbit is None else orbit.geometry
    if geometry is not None and not _propagated(case):
        for key, name, bounds in GEOMETRY_KEYS:
            rad = getattr(geometry, f"{name}_rad")
            add(f"orbit.{key}", ("geometry", name), math.degrees(rad), False, DEG, bounds=bounds)


def _disturbance_paths(case: Case, add: Any) -> None:
    """Add the numbers of the pointing budget a sweep may vary (the base names them)."""
    dist = case.disturbances
    assert dist is not None
    _geometry_paths(case, add)
    if dist.dipole_A_m2 is not None:
        for k in range(3):
            add(f"magnetic.dipole_A_m2[{k}]", ("dipole", k), dist.dipole_A_m2[k], False)
    env = dist.environment
    for key, name, bounds, positive in ENVIRONMENT_KEYS:
        value = getattr(env, key)
        if value is not None:  # a density only when the base gives one
            add(f"environment.{key}", ("environment", name), value, positive, bounds=bounds)
    for table, form in (("aero", dist.aero), ("srp", dist.srp)):
        if form is None:
            continue
        key, limits = FORM_COEFFICIENTS[table]
        add(f"{table}.{key}", (table, "coefficient", 0), form.coefficient, True, bounds=limits)
        add(f"{table}.reference_area_m2", (table, "area", 0), form.reference_area_m2, True)
        for k in range(3):
            add(
                f"{table}.center_of_pressure_m[{k}]",
                (table, "center", k),
                form.center_of_pressure_m[k],
                False,
            )


def _canonical(case: Case, text: str) -> str:
    tokens = [m.group(1) or int(m.group(2)) for m in _TOKEN.finditer(text)]
    rebuilt = "".join(f"[{t}]" if isinstance(t, int) else f".{t}" for t in tokens).lstrip(".")
    if rebuilt != text.replace(" ", ""):
        return text  # not a well-formed path: reported as unknown
    # components[2] -> components.<name>
    comps = case.spacecraft.components
    m = re.match(r"spacecraft\.components\[(\d+)\](.*)", rebuilt)
    if m and int(m.group(1)) < len(comps):
        rebuilt = f"spacecraft.components.{comps[int(m.group(1))].name}{m.group(2)}"
    # damper[0] -> damper.<name>, numbered in the file's [[damper]] order
    dampers = _all_dampers(case)
    m = re.match(r"damper\[(\d+)\](.*)", rebuilt)
    if m and int(m.group(1)) < len(dampers):
        n = int(m.group(1))
        rebuilt = f"damper.{file_damper_name(n, dampers[n])}{m.group(2)}"
    # an off-diagonal below the diagonal names its symmetric twin
    t = re.fullmatch(r"spacecraft\.inertia_tensor_kg_m2\[(\d)\]\[(\d)\]", rebuilt)
    if t and int(t.group(1)) > int(t.group(2)):
        rebuilt = f"spacecraft.inertia_tensor_kg_m2[{t.group(2)}][{t.group(1)}]"
    return rebuilt


def resolve(case: Case, text: str, simulation: SimulationStart | None = None) -> NumericPath:
    """Resolve a path in a validated base.

    Parameters
    ----------
    case : Case
        The base spacecraft and orbit.
    text : str
        The dotted path.
    simulation : SimulationStart, optional
        The spec's ``[simulation]``, whose start may be swept.

    Returns
    -------
    NumericPath

    Raises
    ------
    ValueError
        With the valid paths suggested.
    """
    valid = sweepable(case, simulation)
    if text in valid:  # as written: a name may hold spaces the canonical form drops
        return valid[text]
    canonical = _canonical(case, text)
    if canonical in valid:
        return valid[canonical]
    table, _, key = canonical.partition(".")
    if table == "simulation":
        if key in _FIXED_SIMULATION_KEYS:
            why, each = _FIXED_SIMULATION_KEYS[key]
            raise ValueError(
                f'"{text}" cannot be swept: the cases of a chunk are simulated as one '
                f"batch, {why}; run one sweep per {each}"
            )
        if simulation is None and key.partition("[")[0] in ("angles_deg", "rates_deg_s"):
            raise ValueError(
                f'"{text}" needs a [simulation] table in the spec (the start every case is '
                "simulated from)"
            )
    if case.orbit is None and (
        canonical == "wheel.momentum_N_m_s"
        or (table == "damper" and canonical.endswith(".damping_N_m_s"))
    ):
        raise ValueError(
            f'"{text}" needs an [orbit] in the base: the verdict depends on it over the '
            "orbit rate (h/Ω, c/Ω)"
        )
    if table == "orbit" and _propagated(case):
        raise ValueError(
            f'"{text}" cannot be swept: the base\'s orbit is a two-line element set (tle), '
            "whose SGP4 propagation the disturbance torques and the field follow; give the "
            "orbit by its "
            "size, inclination_deg, raan_deg and epoch to sweep it"
        )
    budget_tables = ("magnetic", "environment", "aero", "srp")
    geometry_key = canonical in {f"orbit.{k}" for k, *_ in GEOMETRY_KEYS}
    budget_key = table in budget_tables or (geometry_key and case.magnetic_dampers is None)
    if budget_key and case.disturbances is None:
        raise ValueError(
            f'"{text}" is a number of the pointing budget, but the base names no disturbance '
            "([aero], [srp], [magnetic] or [[surface]]): nothing would use it"
        )
    optional = {"environment.density_kg_m3", *(f"magnetic.dipole_A_m2[{k}]" for k in range(3))}
    for t, (coefficient, _) in FORM_COEFFICIENTS.items():
        optional |= {f"{t}.{coefficient}", f"{t}.reference_area_m2"}
        optional |= {f"{t}.center_of_pressure_m[{k}]" for k in range(3)}
    if canonical in optional:
        raise ValueError(
            f'"{text}" is not in the base: a sweep varies the numbers the base gives (the '
            "simple form's drag_coefficient or reflectivity_coefficient, reference_area_m2 "
            "and center_of_pressure_m; [magnetic] dipole_A_m2; [environment] density_kg_m3)"
        )
    hint = difflib.get_close_matches(canonical, list(valid), n=1, cutoff=0.6)
    listed = ", ".join(list(valid)[:12]) + (", ..." if len(valid) > 12 else "")
    message = f'unknown path "{text}"'
    if hint:
        message += f'; did you mean "{hint[0]}"?'
    raise ValueError(f"{message} (numbers this base can vary: {listed})")
