"""Validated, SI-unit domain objects: what a config file describes.

Built by :mod:`ggstab.config` after validation; frozen dataclasses of numbers and
arrays, so nothing past the input edge reads a validation model or a raw mapping.
Axis conventions are docs/theory.md, Conventions: orbit axes o1 along-track, o2 orbit
normal, o3 radial; body axes b1, b2, b3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

from ggstab.core.body.boom import Boom, expand
from ggstab.core.body.shapes import Component
from ggstab.core.disturbance.surfaces import Surfaces
from ggstab.core.types import FloatArray

if TYPE_CHECKING:  # the element set's reader is loaded only for a config that has one
    from ggstab.environment.tle import Tle
    from ggstab.numerics.expression import Expression  # likewise, for a [design] table

#: Orbit-axis names in frame order (o1, o2, o3) and the attitude angle about each.
ORBIT_AXES = ("along_track", "orbit_normal", "radial")
ORBIT_AXIS_ROLE = {"along_track": "roll", "orbit_normal": "pitch", "radial": "yaw"}
BODY_AXES = ("b1", "b2", "b3")


@dataclass(frozen=True)
class RingDamper:
    """A ring (wheel) damper: a rotor about a body axis, coupled by viscous friction.

    Attributes
    ----------
    axis : int
        Body axis index (0-based) of the ring: 0, 1, 2 for b1, b2, b3.
    inertia_kg_m2 : float
        Axial moment of inertia of the ring (already included in the body's tensor).
    damping_N_m_s : float
        Viscous coefficient c of the torque −c ρ on the ring's relative spin ρ.
    name : str or None
        Display name, if the config gave one.
    index : int or None
        Its position among all the file's ``[[damper]]`` tables, whatever their kind
        (``damper[index]`` in messages and sweep paths; its default name is
        ``damper-{index + 1}``); None when not built from a file.
    """

    axis: int
    inertia_kg_m2: float
    damping_N_m_s: float
    name: str | None = None
    index: int | None = None


@dataclass(frozen=True)
class Spacecraft:
    """A spacecraft's mass properties in its body axes (and its wheel and ring dampers).

    Attributes
    ----------
    name : str
        Display name.
    inertia_tensor_kg_m2 : ndarray, shape (3, 3)
        Symmetric inertia tensor in body axes b1, b2, b3 (diagonal when the config
        gave principal moments, whose values it holds exactly).
    attitude : tuple of int
        Body-axis index (0-based) flown along (along-track, orbit normal, radial);
        ``(0, 1, 2)`` flies b1 along-track, b2 on the orbit normal, b3 radial.
    principal : bool
        The config gave principal moments (``inertia_kg_m2``): they are used as
        given, with no eigen-decomposition.
    components : tuple of Component or Boom
        The mass model as the config gives it, when it gives one (empty otherwise): a
        boom stays one item (its length moves its rod and tip); :attr:`parts` is the
        list of core components it adds up to.
    mass_kg, center_of_mass_m : float and ndarray, or None
        Total mass and centre of mass in body axes, for a mass model.
    wheel_momentum_N_m_s : float
        Constant momentum of a wheel along the body axis flown on the orbit normal,
        positive along the orbital angular momentum (+o2); 0 without a wheel.
    dampers : tuple of RingDamper
        Ring dampers (empty without).
    """

    name: str
    inertia_tensor_kg_m2: FloatArray
    attitude: tuple[int, int, int] = (0, 1, 2)
    principal: bool = True
    components: tuple[Component | Boom, ...] = ()
    mass_kg: float | None = None
    center_of_mass_m: FloatArray | None = None
    wheel_momentum_N_m_s: float = 0.0
    dampers: tuple[RingDamper, ...] = ()

    @property
    def parts(self) -> tuple[Component, ...]:
        """Return the mass model's core components, each boom as its rod and tip."""
        return expand(self.components)

    @property
    def full_tensor(self) -> bool:
        """Whether the tensor may have products of inertia (a full tensor or a mass model)."""
        return not self.principal

    def flight_damper_axes(self) -> tuple[int, ...]:
        """Return each damper's flight axis (0, 1, 2 for o1, o2, o3) as flown.

        A ring about body axis b_k sits on the orbit axis that b_k is flown on. For a
        full tensor this takes the ring along the principal axis matched to b_k, off
        it by the principal-axis misalignment ``check`` reports.
        """
        return tuple(self.attitude.index(d.axis) for d in self.dampers)

    def gyrostat_over_omega(
        self, omega_rad_s: float | None
    ) -> tuple[float, tuple[int, ...], tuple[float, ...], tuple[float, ...]]:
        """Return the wheel and rings in orbit-rate units, as the core's models take them.

        Returns
        -------
        tuple
            ``(h/Ω, ring flight axes, ring inertias J (kg m²), ring dampings c/Ω)``;
            h/Ω and c/Ω in kg m². Without an orbit (``omega_rad_s`` None) they are 0:
            the config allows only zero momentum and damping there.
        """
        scale = 1.0 / omega_rad_s if omega_rad_s else 0.0
        return (
            self.wheel_momentum_N_m_s * scale,
            self.flight_damper_axes(),
            tuple(float(d.inertia_kg_m2) for d in self.dampers),
            tuple(float(d.damping_N_m_s) * scale for d in self.dampers),
        )

    def flight_tensor(self) -> FloatArray:
        """Return the tensor in flight axes: rows/columns reordered to (o1, o2, o3)."""
        idx = np.array(self.attitude)
        return np.asarray(self.inertia_tensor_kg_m2[np.ix_(idx, idx)], dtype=np.float64)


@dataclass(frozen=True)
class OrbitGeometry:
    """Where the orbit lies and where the spacecraft is on it at the epoch.

    Needed by the disturbance torques only (the attitude verdict depends on the orbit's
    size and eccentricity alone).

    Attributes
    ----------
    inclination_rad, raan_rad, arg_perigee_rad, mean_anomaly_rad : float
        Classical elements in the true-equator frame; the mean anomaly is at the epoch.
    epoch : numpy.datetime64
        The instant the elements hold at (UTC, nanoseconds).
    tle : Tle or None
        The two-line element set the elements are read from, when the config gave one:
        the disturbances' geometry is then its SGP4 propagation.
    """

    inclination_rad: float
    raan_rad: float
    arg_perigee_rad: float
    mean_anomaly_rad: float
    epoch: np.datetime64
    tle: Tle | None = None


@dataclass(frozen=True)
class Orbit:
    """A circular or eccentric (Keplerian) orbit, in SI units.

    Attributes
    ----------
    omega_rad_s : float
        Orbit rate Omega (rad/s); for an eccentric orbit the mean motion
        n = sqrt(mu / a**3), which replaces Omega wherever it is used.
    radius_m : float
        Orbit radius from the central body's centre (m); for an eccentric orbit the
        semi-major axis a.
    mu_m3_s2 : float
        Gravitational parameter of the central body (m^3/s^2).
    size : str
        The quantity that fixed the orbit's size, one of
        :data:`~ggstab.core.orbit.ORBIT_SIZES` (``altitude_m``, ...).
    size_value : float
        Its value (SI).
    body : str or None
        The built-in central body's name, or None for a custom ``mu``.
    body_radius_m : float or None
        The central body's reference radius (m), if known.
    eccentricity : float
        Orbit eccentricity e in [0, 1); 0 for a circular orbit.
    geometry : OrbitGeometry or None
        The orbit's orientation and epoch, when the config gave them.
    """

    omega_rad_s: float
    radius_m: float
    mu_m3_s2: float
    size: str
    size_value: float
    body: str | None = None
    body_radius_m: float | None = None
    eccentricity: float = 0.0
    geometry: OrbitGeometry | None = None

    @property
    def perigee_radius_m(self) -> float:
        """Perigee radius ``a (1 - e)`` (m); the radius for a circular orbit."""
        return self.radius_m * (1.0 - self.eccentricity)

    @property
    def apogee_radius_m(self) -> float:
        """Apogee radius ``a (1 + e)`` (m); the radius for a circular orbit."""
        return self.radius_m * (1.0 + self.eccentricity)

    @property
    def perigee_altitude_m(self) -> float | None:
        """Perigee altitude above the body's reference radius (m), if the radius is known."""
        return None if self.body_radius_m is None else self.perigee_radius_m - self.body_radius_m

    @property
    def altitude_m(self) -> float | None:
        """Altitude above the body's reference radius (m), if the radius is known."""
        return None if self.body_radius_m is None else self.radius_m - self.body_radius_m

    @property
    def period_s(self) -> float:
        """Orbital period ``2 pi / Omega`` (s)."""
        return 2.0 * math.pi / self.omega_rad_s


@dataclass(frozen=True)
class ForceAtPoint:
    """A simple-form force model: one coefficient, one area, one point of action.

    Attributes
    ----------
    coefficient : float
        C_D for drag, C_R for solar pressure.
    reference_area_m2 : float
    center_of_pressure_m : ndarray, shape (3,)
        Body axes, from the centre of mass.
    """

    coefficient: float
    reference_area_m2: float
    center_of_pressure_m: FloatArray


#: NRLMSIS versions (through pymsis) and geomagnetic field models.
AtmosphereModel = Literal["msis2.1", "msis2.0", "nrlmsise00"]
FieldModel = Literal["igrf", "dipole"]


@dataclass(frozen=True)
class Environment:
    """Solar activity and the models along the orbit.

    Attributes
    ----------
    solar : str
        The preset named (``low``, ``mean``, ``high``); ``f107``, ``f107a`` and ``ap``
        are its values unless the config overrode them.
    f107, f107a, ap : float
        Daily and 81-day F10.7 (sfu), daily Ap.
    density_kg_m3 : float or None
        A constant density instead of the atmosphere model.
    atmosphere_model : str
        ``msis2.1``, ``msis2.0`` or ``nrlmsise00``.
    field_model : str
        ``igrf`` or ``dipole``.
    given : tuple of str
        The indices (``f107``, ``f107a``, ``ap``) the config gave instead of the preset's.
    """

    solar: str
    f107: float
    f107a: float
    ap: float
    density_kg_m3: float | None = None
    atmosphere_model: AtmosphereModel = "msis2.1"
    field_model: FieldModel = "igrf"
    given: tuple[str, ...] = ()


@dataclass(frozen=True)
class Disturbances:
    """The disturbance sources a config names, in body axes about the centre of mass.

    Attributes
    ----------
    aero : ForceAtPoint or None
        The simple drag form; None with ``aero_surfaces`` (or without drag).
    aero_surfaces : bool
        Drag on every surface (free-molecular flat plates).
    srp : ForceAtPoint or None
        The simple solar-pressure form.
    srp_surfaces : bool
        Solar pressure on every surface.
    surfaces : Surfaces or None
        The flat faces (from the components and ``[[surface]]``), centres from the
        centre of mass.
    dipole_A_m2 : ndarray, shape (3,), or None
        The magnetic dipole on board.
    environment : Environment
    """

    aero: ForceAtPoint | None
    aero_surfaces: bool
    srp: ForceAtPoint | None
    srp_surfaces: bool
    surfaces: Surfaces | None
    dipole_A_m2: FloatArray | None
    environment: Environment

    @property
    def has_aero(self) -> bool:
        """Whether drag is a source."""
        return self.aero is not None or self.aero_surfaces

    @property
    def has_srp(self) -> bool:
        """Whether solar pressure is a source."""
        return self.srp is not None or self.srp_surfaces

    @property
    def sources(self) -> tuple[str, ...]:
        """The named sources, in the budget's order (``aero``, ``srp``, ``magnetic``)."""
        named = (self.has_aero, self.has_srp, self.dipole_A_m2 is not None)
        return tuple(s for s, on in zip(("aero", "srp", "magnetic"), named, strict=True) if on)


@dataclass(frozen=True)
class HysteresisRod:
    """A soft-magnetic hysteresis rod (or ``count`` identical rods side by side).

    The Flatley–Henretty model (:mod:`ggstab.core.magnetic.hysteresis`) with the
    material's loop constants; values as the config gave them, in SI units.

    Attributes
    ----------
    axis : ndarray, shape (3,)
        Unit vector along the rod, body axes (b1, b2, b3).
    volume_m3 : float
        Volume of one rod (m³): as given, or π d² L / 4 from ``length_m`` and
        ``diameter_m``.
    count : int
        Identical rods along the same axis; they act as one rod of ``count × volume``
        (their mutual demagnetization is not modelled).
    coercivity_A_m, remanence_T, saturation_T : float
        H_c (A/m), B_r and B_s (T) of the limiting loop, ``0 < B_r < B_s``.
    material : str or None
        The table's material (:mod:`ggstab.core.magnetic.materials`), or None when the
        config gave the three values.
    values : str or None
        Which of the material's values: ``apparent`` (in a rod) or ``bulk``; None
        without a material.
    length_m, diameter_m : float or None
        The rod's dimensions, when the config gave them.
    name : str or None
        Display name, if the config gave one.
    index : int or None
        Its position among the file's ``[[damper]]`` tables (:class:`RingDamper`).
    """

    axis: FloatArray
    volume_m3: float
    coercivity_A_m: float
    remanence_T: float
    saturation_T: float
    count: int = 1
    material: str | None = None
    values: str | None = None
    length_m: float | None = None
    diameter_m: float | None = None
    name: str | None = None
    index: int | None = None

    @property
    def total_volume_m3(self) -> float:
        """The volume of all ``count`` rods (m³)."""
        return self.count * self.volume_m3


@dataclass(frozen=True)
class EddyDamper:
    """A conducting body damped by eddy currents: ``τ = k B × Ḃ`` (Ḃ in body axes).

    Attributes
    ----------
    coefficient : float
        k >= 0 (N m s / T²). For a field fixed in inertial space ``Ḃ = −ω × B`` and the
        torque is ``−k B × (ω × B) = −k |B|² ω⊥``, the familiar form.
    name : str or None
        Display name, if the config gave one.
    index : int or None
        Its position among the file's ``[[damper]]`` tables (:class:`RingDamper`).
    """

    coefficient: float
    name: str | None = None
    index: int | None = None


@dataclass(frozen=True)
class MagneticDampers:
    """The magnetic dampers on board and the environment whose field drives them.

    Attributes
    ----------
    rods : tuple of HysteresisRod
    eddy : tuple of EddyDamper
    environment : Environment
        The field model (and solar activity) along the orbit, as for the disturbances.
    """

    rods: tuple[HysteresisRod, ...] = ()
    eddy: tuple[EddyDamper, ...] = ()
    environment: Environment = Environment(solar="mean", f107=140.0, f107a=140.0, ap=15.0)


@dataclass(frozen=True)
class Relation:
    """One ``[design.set]`` entry: a number of the config and the expression it follows.

    Attributes
    ----------
    target : str
        The number's path as written (a sweep path, resolved by :mod:`ggstab.sweep`).
    expression : Expression
        Of the design variables, giving the number in its key's unit.
    """

    target: str
    expression: Expression


@dataclass(frozen=True)
class DesignVariables:
    """A config's ``[design]``: its variables' values and the relations derived from them.

    The config as written is the design at these values (``check`` and ``simulate`` read
    its numbers as written); a relation says how a number moves when a variable moves.

    Attributes
    ----------
    variables : tuple of (str, float)
        Each variable's name and value, in the file's order.
    relations : tuple of Relation
        In the file's order.
    """

    variables: tuple[tuple[str, float], ...]
    relations: tuple[Relation, ...] = ()

    @property
    def values(self) -> dict[str, float]:
        """Each variable's value by name."""
        return dict(self.variables)


@dataclass(frozen=True)
class Case:
    """One loaded config: a spacecraft, optionally in a known orbit, and its disturbances.

    ``magnetic_dampers`` holds the hysteresis rods and eddy-current dampers (and the
    environment whose field drives them), None without; they need ``orbit`` to have
    its geometry. ``design`` holds the ``[design]`` variables and relations, None without.
    """

    source: str
    spacecraft: Spacecraft
    orbit: Orbit | None = None
    disturbances: Disturbances | None = None
    magnetic_dampers: MagneticDampers | None = None
    design: DesignVariables | None = None


@dataclass(frozen=True)
class SimulationSettings:
    """How to start and run a nonlinear simulation, in SI units.

    Attributes
    ----------
    orbits : float
        Length of the run in orbital periods.
    angles_rad : tuple of float
        Initial 3-2-1 Euler angles (yaw, pitch, roll) of the flown principal axes
        relative to the orbit frame (rad), from the equilibrium.
    rates_rad_s : tuple of float
        Initial body rate relative to the orbit frame, ω_B/O, in body components (rad/s).
    samples_per_orbit : int or None
        Output samples per orbit; or None when ``sample_s`` sets the interval. With
        both None (the default) the spacecraft's fastest linear mode sets it, at least
        100 (:func:`ggstab.simulate.resolution.default_samples_per_orbit`).
    sample_s : float or None
        Output sample interval (s), when set instead of ``samples_per_orbit``.
    rtol : float
        Relative (and absolute, in orbit-rate units) integration tolerance.
    settle_from_deg, settle_to_deg : float
        With magnetic dampers: the measured settling is from the time the cone of the
        vertical axis stays within ``settle_from_deg`` (Y) to the time it stays within
        ``settle_to_deg`` (X), ``Y > X > 0``
        (:func:`~ggstab.core.motion.settling_time.measured_settling`).
    """

    orbits: float = 20.0
    angles_rad: tuple[float, float, float] = (
        math.radians(1.0),
        math.radians(1.0),
        math.radians(1.0),
    )
    rates_rad_s: tuple[float, float, float] = (0.0, 0.0, 0.0)
    samples_per_orbit: int | None = None
    sample_s: float | None = None
    rtol: float = 1e-10
    settle_from_deg: float = 40.0
    settle_to_deg: float = 10.0
