"""Simulate the valid cases of a chunk as one batch, beside their linear verdict.

Each valid case starts from the spec's ``[simulation]`` angles and rates (or its own
swept values of them) and runs through :func:`ggstab.simulate.batch.simulate_batch`
with the inputs the one builder gives
(:func:`~ggstab.simulate.inputs.simulation_inputs`, the same as ``simulate``'s): the
principal moments, ratios and verdict of the chunk's assessment, the wheel, the rings
and, in an elliptic orbit, the start relative to the forced pitch libration. The
integrator steps every case on its own, so a case's row does not depend on the
chunk it ran in. Cases that are not bodies are not simulated: their cells are empty;
nor are cases whose start ``ggstab simulate`` refuses
(:func:`~ggstab.simulate.inputs.start_defects`: a rate, a wheel nutation or a ring
relaxation above :data:`~ggstab.simulate.inputs.MAX_RATE_OVER_OMEGA` times Ω). Any
attitude is a start, up to 180° from upright: each case's motion is classified from
the equilibrium nearest its start (:mod:`ggstab.core.motion.pointing`).

A base with a pitch wheel or ring dampers simulates them too (each case's own, when
swept), judged against the damped linear verdict of its row (``stable``); the rings
start at rest relative to the body.

A base with hysteresis rods or eddy-current dampers flies them too (each case's own
numbers, :func:`~ggstab.sweep.variants.magnetic_variants`; the rods start on their
loop's centre line at the starting field, as ``simulate`` starts them), driven by the
field along each case's orbit: the environment table
(:func:`~ggstab.simulate.disturbed.environment_table`) is evaluated once per distinct
orbit of the chunk and shared by its cases. Its rows then carry
:data:`MAGNETIC_COLUMNS`: the measured settling
(:func:`~ggstab.core.motion.settling_time.measured_settling` of the cone of the
vertical axis, from ``[simulation] settle_from_deg`` to within ``settle_to_deg``, each
held for :data:`~ggstab.simulate.magnetic_settling.HOLD_ORBITS` before the run's end, as
``simulate`` measures it) in orbits and days, and the final pointing, the largest cone
over the last orbit.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from ggstab.assess.cases import Assessment, CaseBatch
from ggstab.core.gyrostat.verdict import ring_rate_over_omega
from ggstab.core.motion.pointing import MOTION_NAMES, Motion, equilibrium_name
from ggstab.sweep.evaluate import evaluate_chunk, orbit_rate_and_radius, parameter_si
from ggstab.sweep.spec import SweepSpec
from ggstab.sweep.variants import magnetic_variants

if TYPE_CHECKING:
    from ggstab.core.motion.magnetic_term import MagneticDamping

#: The angle columns, in the order of the batch's (yaw, pitch, roll).
ANGLE_COLUMNS = ("sim_max_yaw_deg", "sim_max_pitch_deg", "sim_max_roll_deg")
#: The pointing columns (degrees), each from the batch's field of the same name in rad.
POINTING_COLUMNS = {
    "sim_max_cone_deg": "max_cone_rad",
    "sim_rms_cone_deg": "rms_cone_rad",
    "sim_max_normal_deg": "max_normal_rad",
    "sim_max_rotation_deg": "max_rotation_rad",
}
#: Every column a simulated sweep adds to its rows, in order.
COLUMNS = (
    "sim_motion",
    "sim_equilibrium",
    "sim_upright",
    *POINTING_COLUMNS,
    "sim_capture_orbits",
    "sim_agrees_with_linear",
    *ANGLE_COLUMNS,
    "sim_jacobi_relative_drift",
)
#: The column ``[requirement] max_settling_days`` is judged on.
SETTLE_DAYS = "sim_settle_days"
#: The columns a base with magnetic dampers adds, after :data:`COLUMNS`.
MAGNETIC_COLUMNS = ("sim_settle_orbits", SETTLE_DAYS, "sim_final_cone_deg")
#: Seconds in a day.
DAY_S = 86400.0
#: The columns of text (motion class, equilibrium name) and of flags.
TEXT_COLUMNS = ("sim_motion", "sim_equilibrium")
FLAG_COLUMNS = ("sim_upright", "sim_agrees_with_linear")


def simulate_chunk(
    spec: SweepSpec,
    values: dict[str, np.ndarray],
    cols: dict[str, np.ndarray],
    progress: Callable[[float], None] | None = None,
    batch: CaseBatch | None = None,
    assessment: Assessment | None = None,
) -> dict[str, np.ndarray]:
    """Simulate the valid cases of one evaluated chunk in one batch.

    Parameters
    ----------
    spec : SweepSpec
        With a ``simulation``.
    values : dict
        The chunk's parameter values (key units).
    cols : dict
        Its linear columns, from :func:`~ggstab.sweep.evaluate.evaluate`.
    progress : callable, optional
        Called with the fraction of the batch done.
    batch, assessment : CaseBatch and Assessment, optional
        The chunk's batch and its assessment (from
        :func:`~ggstab.sweep.evaluate.evaluate_chunk`; assessed again when not given).

    Returns
    -------
    dict of ndarray
        :data:`COLUMNS`, with an empty cell (masked, or NaN for numbers) for a case
        not simulated (not a body, or a start ``simulate`` refuses). ``sim_motion`` is
        the motion class (:data:`~ggstab.core.motion.pointing.MOTION_NAMES`);
        ``sim_equilibrium`` (its name) and ``sim_upright`` say what it ends about, and
        are empty for a motion that ends about none (``tumbling``, ``undecided``: the
        integrator stopped on its step budget, :mod:`ggstab.simulate.budget`, a
        resource limit, not a verdict). The pointing columns are the largest (and RMS)
        cone of the axis on the local vertical, the largest angle of the axis on the
        orbit normal and the largest rotation about the vertical over the run, from
        the starting equilibrium, degrees; ``sim_capture_orbits`` the orbits until it
        was held for good about the equilibrium it ends about (0 when it never left,
        NaN for ``tumbling`` and ``undecided``). ``sim_agrees_with_linear`` is a
        diagnostic (the run is ``librating`` exactly where linear theory says stable),
        empty where linear theory makes no prediction (critical, a start beyond small
        angles, an equilibrium whose linear theory is not upright's) or the case is
        undecided. The Euler angles (largest |yaw|, |pitch|, |roll|) and the Jacobi
        drift are NaN where not simulated or without a trajectory. With magnetic
        dampers also :data:`MAGNETIC_COLUMNS` (:func:`settling_columns`).
    """
    # Imported here: a sweep without [simulation] never loads the integrator.
    from ggstab.simulate.batch import agrees_with_linear, sample_times, simulate_batch
    from ggstab.simulate.budget import DISTURBED_FACTOR, step_budget, step_estimate
    from ggstab.simulate.inputs import StartDefect, nutation_over_omega, simulation_inputs

    sim = spec.simulation
    assert sim is not None
    if batch is None or assessment is None:
        # The inputs alone: not the rods' damping again (the columns have their verdict).
        batch, assessment, _ = evaluate_chunk(spec, values, budget=False, magnetic=False)
    valid = np.asarray(cols["valid"], dtype=bool)
    n = valid.size
    magnetic = spec.base.magnetic_dampers is not None
    out: dict[str, np.ndarray] = {
        name: _unknown(n, "U" if name in TEXT_COLUMNS else bool)
        if name in (*TEXT_COLUMNS, *FLAG_COLUMNS)
        else np.full(n, np.nan)
        for name in (*COLUMNS, *(MAGNETIC_COLUMNS if magnetic else ()))
    }
    run = np.flatnonzero(valid)
    angles = _start(spec, values, "angles", sim.settings.angles_rad, run)
    rates = _start(spec, values, "rates", sim.settings.rates_rad_s, run)
    if assessment.omega_rad_s is None:  # load refuses non-zero rates without an orbit
        assert not np.any(rates)
    sc = spec.base.spacecraft
    gyrostat = (
        sc.wheel_momentum_N_m_s != 0.0
        or bool(sc.dampers)
        or any(path.target[0] in ("wheel", "damper") for path in spec.paths)
    )
    inputs = simulation_inputs(batch, assessment, run, angles, rates, gyrostat=gyrostat)
    # What simulate refuses is not simulated here either: its cells stay empty.
    keep = np.flatnonzero(inputs.defects == StartDefect.NONE)
    run, inputs = run[keep], inputs.take(keep)
    if not run.size:
        return out
    # Each case's step budget from its own speed (so a row does not depend on its chunk).
    speed = np.sqrt(np.sum(np.square(inputs.rates_over_omega), axis=0))
    if inputs.wheel_over_omega is not None:
        speed = np.fmax(speed, nutation_over_omega(inputs.wheel_over_omega, inputs.moments.T))
    if inputs.dampers is not None:
        rings = ring_rate_over_omega(inputs.dampers.damping, inputs.dampers.inertia)
        speed = np.fmax(speed, np.max(rings, axis=0))
    estimate = step_estimate(sim.settings.orbits, sim.settings.rtol, speed)
    if magnetic:
        # As simulate budgets a damped run: the forced motion's speed is not known before.
        estimate = estimate * DISTURBED_FACTOR
    budget = step_budget(estimate)
    # Only with magnetic dampers: a sweep without them calls the batch as it always did.
    extra: dict[str, Any] = {}
    if magnetic:
        extra["magnetic"] = magnetic_dampings(spec, values, batch, run)
    result = simulate_batch(
        tau=sample_times(np.full(run.size, sim.spacing_over_omega), sim.n_samples),
        rtol=sim.settings.rtol,
        progress=progress,
        **inputs.batch_arguments(),
        max_steps=budget,
        # The rows read the extremes and summaries only; the settling reads the cone
        # of every sample (within the chunk's memory bound, which counts them).
        keep_samples=magnetic,
        **extra,
    )
    motion = np.asarray(result.motion, dtype=np.intp)
    decided = motion != Motion.UNDECIDED
    ends = decided & (motion != Motion.TUMBLING)  # about an equilibrium
    out["sim_motion"] = _text(out["sim_motion"], run, np.asarray(MOTION_NAMES)[motion])
    names = np.asarray([equilibrium_name(int(k)) for k in result.equilibrium], dtype=str)
    out["sim_equilibrium"] = _text(out["sim_equilibrium"], run[ends], names[ends])
    out["sim_upright"][run[ends]] = np.asarray(result.upright, dtype=bool)[ends]
    agrees, predicted = agrees_with_linear(
        motion == Motion.LIBRATING,
        inputs.linear_stable,
        inputs.critical,
        result.envelope_rad,
    )
    out["sim_agrees_with_linear"][run[predicted & decided]] = agrees[predicted & decided]
    with np.errstate(invalid="ignore"):
        for name, field in POINTING_COLUMNS.items():
            out[name][run] = np.degrees(getattr(result, field))
        out["sim_capture_orbits"][run] = np.asarray(result.capture_tau) / (2.0 * np.pi)
        for k, name in enumerate(ANGLE_COLUMNS):
            out[name][run] = np.degrees(result.max_abs_rad[k])
    out["sim_jacobi_relative_drift"][run] = result.jacobi_relative_drift
    if magnetic:
        omega = assessment.omega_rad_s
        assert omega is not None  # rods need the orbit (config)
        held = np.isin(motion, (Motion.LIBRATING, Motion.YAW_FREE))
        found = settling_columns(
            result.tau[:, 0],
            result.cone_rad,
            held,
            result.last_orbit_max_cone_rad,
            omega[run],
            spec,
        )
        for name, col in found.items():
            out[name][run] = col
    return out


def settling_columns(
    tau: np.ndarray,
    cone_rad: np.ndarray,
    held: np.ndarray,
    last_orbit_cone_rad: np.ndarray,
    omega_rad_s: np.ndarray,
    spec: SweepSpec,
) -> dict[str, np.ndarray]:
    """Return :data:`MAGNETIC_COLUMNS` of simulated cases, as ``simulate`` measures them.

    Parameters
    ----------
    tau : ndarray, shape (K,)
        The sample times (τ = Ω t, the same for every case).
    cone_rad : ndarray, shape (K, B)
        The cone of the starting equilibrium's vertical axis per sample.
    held : ndarray of bool, shape (B,)
        The motion stayed about the starting equilibrium (``librating`` or
        ``yaw-free``): only then is there a settling about it.
    last_orbit_cone_rad : ndarray, shape (B,)
        The largest cone over the last orbit.
    omega_rad_s : ndarray, shape (B,)
        The orbit rate, for days.
    spec : SweepSpec

    Returns
    -------
    dict of ndarray
        ``sim_settle_orbits``: from the time the cone stays within ``settle_from_deg``
        to the time it stays within ``settle_to_deg``, each held for
        :data:`~ggstab.simulate.magnetic_settling.HOLD_ORBITS` before the run's end; inf when
        not within ``settle_to_deg`` by the run's end (run longer), NaN when the motion
        left its starting equilibrium. ``sim_settle_days`` the same in days (one orbit
        is 2π/Ω). ``sim_final_cone_deg``: the largest cone over the last orbit, what the
        axis points within at the run's end.
    """
    from ggstab.core.motion.settling_time import measured_settling
    from ggstab.simulate.magnetic_settling import HOLD_ORBITS

    sim = spec.simulation
    assert sim is not None
    found = measured_settling(
        np.asarray(tau, dtype=np.float64) / (2.0 * np.pi),
        np.degrees(np.asarray(cone_rad, dtype=np.float64).T),
        sim.settings.settle_from_deg,
        sim.settings.settle_to_deg,
        hold=HOLD_ORBITS,
    )
    orbits = np.where(held, found.duration, np.nan)
    period_days = 2.0 * np.pi / np.asarray(omega_rad_s, dtype=np.float64) / DAY_S
    return {
        "sim_settle_orbits": orbits,
        SETTLE_DAYS: orbits * period_days,
        "sim_final_cone_deg": np.degrees(np.asarray(last_orbit_cone_rad, dtype=np.float64)),
    }


def magnetic_dampings(
    spec: SweepSpec, values: dict[str, np.ndarray], batch: CaseBatch, run: np.ndarray
) -> tuple[MagneticDamping, ...]:
    """Return the rods and eddy dampers of the cases ``run``, in their flown principal axes.

    Each case's own numbers (:func:`~ggstab.sweep.variants.magnetic_variants`), its rod
    axes turned as ``simulate`` turns them (the budget's
    :func:`~ggstab.assess.pointing_budget.flight_rotation` of its own tensor), and the
    field along its orbit: one environment table per distinct orbit (its size, rate,
    eccentricity, μ and elements), shared by the cases on it, over the run and the
    spline's reach (:func:`~ggstab.simulate.disturbed.environment_table`, of the orbit
    alone: a simulated sweep flies without the disturbance torques).
    """
    from ggstab.assess.pointing_budget import flight_rotation
    from ggstab.core.motion.magnetic_term import MagneticDamping
    from ggstab.simulate.disturbed import environment_table

    sim = spec.simulation
    assert sim is not None
    base = spec.base
    orbit = base.orbit
    assert orbit is not None
    assert orbit.geometry is not None
    n = batch.n
    rods = magnetic_variants(spec, values, n)
    omega, radius, _ = orbit_rate_and_radius(spec, values, n, batch.eccentricity)
    assert omega is not None
    assert radius is not None
    geometry = orbit.geometry

    def column(target: tuple[str, str], value: float) -> np.ndarray:
        col = parameter_si(values, spec, target)
        return np.full(n, value) if col is None else np.asarray(col, dtype=np.float64)

    mu = column(("orbit", "mu"), orbit.mu_m3_s2)
    elements = [
        column(("geometry", name), getattr(geometry, f"{name}_rad"))
        for name in ("inclination", "raan", "arg_perigee", "mean_anomaly")
    ]
    keys = np.stack([omega, radius, batch.eccentricity, mu, *elements], axis=-1)[run]
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    alone = dataclasses.replace(base, disturbances=None)
    tables = []
    for i in run[first]:
        case = dataclasses.replace(
            alone,
            orbit=dataclasses.replace(
                orbit,
                omega_rad_s=float(omega[i]),
                radius_m=float(radius[i]),
                eccentricity=float(batch.eccentricity[i]),
                mu_m3_s2=float(mu[i]),
                geometry=dataclasses.replace(
                    geometry,
                    inclination_rad=float(elements[0][i]),
                    raan_rad=float(elements[1][i]),
                    arg_perigee_rad=float(elements[2][i]),
                    mean_anomaly_rad=float(elements[3][i]),
                ),
            ),
        )
        tables.append(environment_table(case, sim.settings.orbits))
    turn = flight_rotation(batch.tensor_kg_m2[run], batch.principal, batch.attitude)
    out = []
    for b, i in enumerate(run):
        out.append(
            MagneticDamping(
                omega_rad_s=float(omega[i]),
                environment=tables[int(np.ravel(inverse)[b])],
                rod_axes=rods.axis[:, i, :] @ turn[b].T,
                coercivity_A_m=rods.coercivity_A_m[:, i],
                remanence_T=rods.remanence_T[:, i],
                saturation_T=rods.saturation_T[:, i],
                volume_m3=rods.volume_m3[:, i],
                eddy_coefficient=float(rods.eddy_coefficient[i]),
            )
        )
    return tuple(out)


def _text(column: np.ndarray, at: np.ndarray, text: np.ndarray) -> np.ndarray:
    """Return a masked text column with ``text`` set (unmasked) at rows ``at``.

    Built anew: a masked array of strings keeps its first item size, so a longer
    name written into it would be cut.
    """
    data = np.asarray(np.ma.getdata(column), dtype=str)
    width = max(data.dtype.itemsize, np.asarray(text, dtype=str).dtype.itemsize) // 4
    data = data.astype(f"<U{max(width, 1)}")
    data[at] = text
    mask = np.ma.getmaskarray(column).copy()
    mask[at] = False
    return np.ma.MaskedArray(data, mask=mask)


def _unknown(n: int, dtype: type | str = bool) -> np.ndarray:
    """Return n flags (or strings) with no value yet (masked: empty cells until set)."""
    return np.ma.MaskedArray(np.zeros(n, dtype=dtype), mask=np.ones(n, dtype=bool))


def _start(
    spec: SweepSpec,
    values: dict[str, np.ndarray],
    start: str,
    base: tuple[float, float, float],
    run: np.ndarray,
) -> np.ndarray:
    """Return initial angles (rad) or rates (rad/s) of the cases ``run``, shape (3, B)."""
    out = np.empty((3, run.size))
    for i in range(3):
        col = parameter_si(values, spec, ("simulation", start, i))
        out[i] = base[i] if col is None else col[run]
    return out
