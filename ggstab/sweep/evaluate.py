"""Evaluate many variants of a base spacecraft at once: a thin adapter to the one assessment.

A chunk of cases is a dict of parameter arrays; the base config supplies every
other number. :func:`case_batch` makes it a :class:`~ggstab.assess.cases.CaseBatch`,
:func:`~ggstab.assess.cases.assess` gives the verdict ``check`` gives, and
:func:`evaluate` names its columns. Invalid variants (a non-positive size or
mass, moments breaking the triangle inequality, a non-positive-definite tensor, an
orbit below the surface, a negative damping, rings as heavy as the body about their
axis, a wheel momentum, a damping or a ring inertia outside the limits a config has)
are data, not errors: they get ``valid = False`` and region ``nonphysical``.

With a pitch wheel or a damping (in the base, or swept), the verdict is the damped
one, as ``check`` gives it (:func:`~ggstab.core.gyrostat.verdict.gyrostat_stability`:
stable, critical or unstable with the wheel and the rings, free ones included), and
``region_code`` stays the rigid body's region. With hysteresis rods or eddy dampers,
a mode of negative energy they make grow makes the case unstable, as in ``check``
(:mod:`ggstab.sweep.magnetic_columns`).
"""

from __future__ import annotations

import numpy as np

from ggstab.assess.cases import Assessment, CaseBatch, assess
from ggstab.core.gyrostat.settling import e_folding_orbits
from ggstab.core.orbit import circular_orbit
from ggstab.core.rigid.roots import MODES
from ggstab.core.stiffness import STIFFNESS_AXES
from ggstab.core.types import FloatArray
from ggstab.sweep.derived import derived_valid
from ggstab.sweep.spec import SweepSpec
from ggstab.sweep.variants import MassModel as MassModel
from ggstab.sweep.variants import eccentric as eccentric
from ggstab.sweep.variants import magnetic_variants
from ggstab.sweep.variants import mass_model as mass_model
from ggstab.sweep.variants import parameter_si as parameter_si


def _tensors(
    spec: SweepSpec, values: dict[str, np.ndarray], n: int
) -> tuple[FloatArray, np.ndarray]:
    """Return body-axis tensors (n, 3, 3) and a mask of variants with valid parts."""
    model = mass_model(spec, values, n)
    return model.tensor, model.valid


def _omega(
    spec: SweepSpec, values: dict[str, np.ndarray], n: int, e: FloatArray
) -> tuple[np.ndarray | None, np.ndarray]:
    """Return the orbit rate per case (or None without an orbit) and a validity mask."""
    omega, _, valid = orbit_rate_and_radius(spec, values, n, e)
    return omega, valid


def orbit_rate_and_radius(
    spec: SweepSpec, values: dict[str, np.ndarray], n: int, e: FloatArray
) -> tuple[np.ndarray | None, np.ndarray | None, np.ndarray]:
    """Return the orbit rate and radius (semi-major axis) per case, and a validity mask.

    None without an orbit. An eccentric orbit's size is its semi-major axis a, its rate
    the mean motion; its perigee a (1 − e) must clear the surface, as ``check`` requires.
    """
    orbit = spec.base.orbit
    if orbit is None:
        return None, None, np.ones(n, dtype=bool)
    if orbit.geometry is not None and orbit.geometry.tle is not None:
        # A two-line element set's orbit is as check resolved it (its mean motion, and
        # the semi-major axis of that), never moved by a sweep (paths refuse it).
        return np.full(n, orbit.omega_rad_s), np.full(n, orbit.radius_m), np.ones(n, dtype=bool)

    def get(quantity: str, base: float) -> FloatArray:
        col = parameter_si(values, spec, ("orbit", quantity))
        return np.full(n, base) if col is None else col

    radius = orbit.body_radius_m
    resolved = circular_orbit(
        get("mu", orbit.mu_m3_s2),
        orbit.size,
        get("size", orbit.size_value),
        None if radius is None else get("body_radius", radius),
    )
    valid = resolved.valid
    if radius is not None:
        body = get("body_radius", radius)
        with np.errstate(invalid="ignore"):
            valid = valid & (resolved.radius_m * (1.0 - e) > body)
    return resolved.omega_rad_s, resolved.radius_m, valid


def gyrostat(spec: SweepSpec) -> bool:
    """Whether a wheel momentum or a ring acts in the sweep (in the base, or swept).

    A ring of zero damping is not the rigid body (it spins freely), as in ``check``.
    """
    sc = spec.base.spacecraft
    swept = any(path.target[0] == "wheel" for path in spec.paths)
    return swept or bool(sc.dampers) or sc.wheel_momentum_N_m_s != 0.0


def wheel_and_rings(
    spec: SweepSpec, values: dict[str, np.ndarray], n: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return each case's wheel momentum (N m s, shape (n,)), and ring inertias and dampings.

    The rings' arrays have shape (number of dampers, n), in ``[[damper]]`` order.
    """
    sc = spec.base.spacecraft
    wheel = parameter_si(values, spec, ("wheel", "momentum"))
    inertia = np.empty((len(sc.dampers), n))
    damping = np.empty((len(sc.dampers), n))
    for k, d in enumerate(sc.dampers):
        j = parameter_si(values, spec, ("damper", k, "inertia"))
        c = parameter_si(values, spec, ("damper", k, "damping"))
        inertia[k] = d.inertia_kg_m2 if j is None else j
        damping[k] = d.damping_N_m_s if c is None else c
    return (np.full(n, sc.wheel_momentum_N_m_s) if wheel is None else wheel), inertia, damping


def case_batch(spec: SweepSpec, values: dict[str, np.ndarray]) -> CaseBatch:
    """Return a chunk's cases as the batch :func:`~ggstab.assess.cases.assess` takes."""
    return chunk_inputs(spec, values)[0]


def chunk_inputs(
    spec: SweepSpec, values: dict[str, np.ndarray]
) -> tuple[CaseBatch, MassModel, FloatArray | None]:
    """Return a chunk's batch, its mass model and its orbit radius per case (m, or None).

    With a pointing budget (:func:`~ggstab.sweep.pointing_columns.has_budget`) a case whose
    budget number lies outside the range a config accepts is invalid too.
    """
    n = len(next(iter(values.values())))
    sc = spec.base.spacecraft
    model = mass_model(spec, values, n)
    wheel, ring_inertia, ring_damping = wheel_and_rings(spec, values, n)
    e = _eccentricity(spec, values, n)
    omega, radius, orbit_ok = orbit_rate_and_radius(spec, values, n, e)
    valid = model.valid & orbit_ok
    if spec.base.magnetic_dampers is not None:
        # Rods' numbers a config accepts only together (B_r < B_s, a non-zero axis).
        valid &= magnetic_variants(spec, values, n).valid
    for path in spec.paths:
        if path.bounds is not None:
            low, high = path.bounds
            column = np.asarray(values[path.text], dtype=np.float64)
            # Closed, as a config's range is (1e-30 m is a length); positive: > 0 too.
            above = (column >= low) & ((column > 0.0) if path.positive else True)
            valid &= above & (column <= high)
    for d in spec.derived:
        # A derived number the config would refuse (inf or NaN, or out of its key's
        # sign or kind) makes an invalid case, as a swept one out of range does.
        valid &= derived_valid(d.path, np.asarray(values[d.path.text], dtype=np.float64))
    batch = CaseBatch(
        tensor_kg_m2=model.tensor,
        principal=sc.principal,
        attitude=sc.attitude,
        omega_rad_s=omega,
        eccentricity=e,
        wheel_N_m_s=wheel,
        ring_axes=tuple(d.axis for d in sc.dampers),
        ring_inertia_kg_m2=ring_inertia,
        ring_damping_N_m_s=ring_damping,
        valid=valid,
    )
    return batch, model, radius


def _eccentricity(spec: SweepSpec, values: dict[str, np.ndarray], n: int) -> FloatArray:
    orbit = spec.base.orbit
    col = parameter_si(values, spec, ("orbit", "eccentricity"))
    if col is not None:
        return np.asarray(col, dtype=np.float64)
    return np.full(n, 0.0 if orbit is None else orbit.eccentricity)


#: Columns of the eccentric-orbit verdict, from :class:`~ggstab.assess.eccentric.EccentricColumns`.
ECCENTRIC_COLUMNS = (
    "eccentricity",
    "pitch_forced_amplitude_deg",
    "pitch_periodic_amplitude_deg",
    "pitch_linear_trace",
    "pitch_periodic_trace",
    "pitch_periodic_stable",
    "roll_yaw_max_multiplier_abs",
    "roll_yaw_stable",
)


def evaluate(
    spec: SweepSpec, values: dict[str, np.ndarray], *, margins: bool = True, budget: bool = True
) -> dict[str, np.ndarray]:
    """Analyse a chunk of cases: :func:`~ggstab.assess.cases.assess` of its batch, as columns.

    Parameters
    ----------
    spec : SweepSpec
    values : dict
        Parameter path -> values, all of one length n.
    margins : bool, optional
        As :func:`~ggstab.assess.cases.assess` takes it (False: no ``margin`` for cases
        with a wheel or rings, NaN instead).
    budget : bool, optional
        False leaves out the pointing budget's columns (:mod:`ggstab.sweep.pointing_columns`),
        e.g. while a crossing of the verdict is located.

    Returns
    -------
    dict of ndarray
        Columns ``valid``, ``I1_kg_m2``..``I3_kg_m2`` (on roll, pitch, yaw), ``k_R``,
        ``k_Y``, ``k_P``, ``region_code`` (the rigid body's, circular orbit),
        ``stable`` (the verdict ``check`` gives), ``margin``, the frequency (and, with
        an orbit, the period) of each mode of the spacecraft as configured,
        ``max_growth_rate_over_omega`` (the rigid body's) and, when the orbit is known,
        ``omega_rad_s`` and the gravity-gradient stiffness of each axis about the
        equilibrium, ``stiffness_roll_N_m_per_rad``, ``stiffness_pitch_N_m_per_rad``,
        ``stiffness_yaw_N_m_per_rad`` (:mod:`ggstab.core.stiffness`, the wheel and free
        rings included). With a wheel or a damping (:func:`gyrostat`), an eccentric
        orbit (:func:`eccentric`) or magnetic dampers also ``growth_over_omega`` (the
        largest real part of all roots over Ω, the rings' included; the Floquet
        exponent when e > 0), ``damping_robust`` and ``stability_code``
        (:class:`~ggstab.core.gyrostat.verdict.Stability`); with a wheel or a damping
        ``slowest_decay_over_omega`` and ``slowest_e_folding_orbits``, the slowest mode's
        decay (:mod:`ggstab.core.gyrostat.settling`; inf orbits where a mode does not
        decay); with an eccentric orbit the :data:`ECCENTRIC_COLUMNS` too. With
        hysteresis rods or eddy dampers, their verdict as ``check`` gives it, folded into
        ``stable``, ``stability_code`` and ``growth_over_omega``, and the mode they
        destabilize (:mod:`ggstab.sweep.magnetic_columns`). When the base names
        disturbances, the pointing budget's columns
        (:func:`~ggstab.sweep.pointing_columns.budget_columns`).
    """
    return evaluate_chunk(spec, values, margins=margins, budget=budget)[2]


def evaluate_chunk(
    spec: SweepSpec,
    values: dict[str, np.ndarray],
    *,
    margins: bool = True,
    budget: bool = True,
    magnetic: bool = True,
    aero: bool = False,
) -> tuple[CaseBatch, Assessment, dict[str, np.ndarray]]:
    """Return a chunk's batch, its assessment and :func:`evaluate`'s columns of it.

    ``aero=True`` adds the verdict with drag's stiffness to the budget's columns
    (:data:`~ggstab.sweep.pointing_columns.AERO_COLUMNS`, as ``check --aero``).
    ``magnetic=False`` leaves out the magnetic dampers' verdict and columns
    (:mod:`ggstab.sweep.magnetic_columns`, about 0.16 s a case it can change): for a
    caller that reads the batch and the assessment alone.
    """
    batch, model, radius = chunk_inputs(spec, values)
    a = assess(batch, margins=margins)
    valid = a.valid
    i1, i2, i3 = (a.moments[:, k] for k in range(3))
    cols: dict[str, np.ndarray] = {
        "valid": valid,
        "I1_kg_m2": i1,
        "I2_kg_m2": i2,
        "I3_kg_m2": i3,
        "k_R": a.k_R,
        "k_Y": a.k_Y,
        "k_P": a.k_P,
        "region_code": a.region,
        "stable": a.stable,
        "margin": a.margin,
    }
    frequency = a.mode_frequency
    for m, name in enumerate(MODES):
        cols[f"{name.replace('-', '_')}_frequency_over_omega"] = frequency[:, m]
    cols["max_growth_rate_over_omega"] = a.rigid_growth
    has_magnetic = spec.base.magnetic_dampers is not None
    if gyrostat(spec) or eccentric(spec) or has_magnetic:
        cols["growth_over_omega"] = a.growth
        cols["damping_robust"] = a.damping_robust
        cols["stability_code"] = a.stability
    if a.eccentric is not None or eccentric(spec):
        ecc = a.eccentric
        for name in ECCENTRIC_COLUMNS:
            if ecc is None:
                flag = name.endswith("stable")
                cols[name] = np.zeros(batch.n, dtype=bool) if flag else np.full(batch.n, np.nan)
            else:
                cols[name] = np.asarray(getattr(ecc, name))
        if ecc is not None:
            cols["eccentricity"] = np.where(valid, batch.eccentricity, np.nan)
    if gyrostat(spec):
        # The slowest mode's decay (−Re λ/Ω; 0 where a mode no damper reaches) and its
        # e-fold time (inf: it never settles; NaN when invalid).
        slowest = np.where(valid, a.decay.slowest if a.decay is not None else np.nan, np.nan)
        cols["slowest_decay_over_omega"] = slowest
        cols["slowest_e_folding_orbits"] = np.where(valid, e_folding_orbits(slowest), np.nan)
    if a.omega_rad_s is not None:
        cols["omega_rad_s"] = a.omega_rad_s
        for m, name in enumerate(MODES):
            f = frequency[:, m] * a.omega_rad_s
            with np.errstate(divide="ignore", invalid="ignore"):
                cols[f"{name.replace('-', '_')}_period_s"] = np.where(f > 0, 2 * np.pi / f, np.nan)
        stiffness = a.stiffness_N_m_per_rad
        assert stiffness is not None
        for n, axis in enumerate(STIFFNESS_AXES):
            cols[f"stiffness_{axis}_N_m_per_rad"] = stiffness[:, n]
    if magnetic and has_magnetic:
        # Imported here: a sweep without magnetic dampers never loads their damping.
        from ggstab.sweep.magnetic_columns import fold_verdict, magnetic_columns

        assert radius is not None  # rods need the orbit (config)
        found = magnetic_columns(spec, values, batch, a, radius)
        fold_verdict(cols, found)
        cols.update(found)
    if budget and spec.base.disturbances is not None and radius is not None:
        # Imported here: a sweep without disturbances never loads their models.
        from ggstab.sweep.pointing_columns import budget_columns

        cols.update(budget_columns(spec, values, batch, model, radius, a, aero=aero))
    return batch, a, cols
