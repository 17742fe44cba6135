"""Simulate the valid cases of a chunk as one batch, beside their linear verdict.

Each valid case starts from the spec's ``[simulation]`` angles and rates (or its own
swept values of them) and runs through :func:`ggstab.simulate.batch.simulate_batch`
with the principal moments, ratios and region the linear evaluation found. The
integrator steps every case on its own, so a case's row does not depend on the
chunk it ran in. Cases that are not bodies are not simulated: their cells are empty;
nor are cases whose start is not a libration problem (:func:`~ggstab.simulate.run.librating`:
90° or more from the equilibrium, a rate, a wheel nutation or a ring relaxation above
100 Ω), which
``ggstab simulate`` refuses.

A base with a pitch wheel or ring dampers simulates them too (each case's own, when
swept), judged against the damped linear verdict of its row (``stable``); the rings
start at rest relative to the body.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ggstab.core.gyrostat.verdict import ring_rate_over_omega
from ggstab.core.motion.equations import RingDampers
from ggstab.core.rigid.regions import Region
from ggstab.sweep.evaluate import parameter_si, wheel_and_rings
from ggstab.sweep.spec import SweepSpec

#: The angle columns, in the order of the batch's (yaw, pitch, roll).
ANGLE_COLUMNS = ("sim_max_yaw_deg", "sim_max_pitch_deg", "sim_max_roll_deg")
#: Every column a simulated sweep adds to its rows, in order.
COLUMNS = (
    "sim_bounded",
    "sim_agrees_with_linear",
    *ANGLE_COLUMNS,
    "sim_max_rotation_deg",
    "sim_jacobi_relative_drift",
)


def simulate_chunk(
    spec: SweepSpec,
    values: dict[str, np.ndarray],
    cols: dict[str, np.ndarray],
    progress: Callable[[float], None] | None = None,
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

    Returns
    -------
    dict of ndarray
        :data:`COLUMNS`. ``sim_bounded`` and ``sim_agrees_with_linear`` are masked
        boolean arrays: masked (an empty cell) for a case that is not a body, and
        ``sim_agrees_with_linear`` also where linear theory is critical and so makes
        no prediction, and both where the integrator stopped on the case's step budget
        (:mod:`ggstab.simulate.budget`) before the motion left its limit: a resource
        limit, not a verdict. The angles (largest |yaw|, |pitch|, |roll| and rotation from
        the equilibrium over the run, degrees) and the Jacobi drift are NaN where
        not simulated (and NaN too where the integrator gave no trajectory).
    """
    # Imported here: a sweep without [simulation] never loads the integrator.
    from ggstab.simulate.batch import agrees_with_linear, sample_times, simulate_batch
    from ggstab.simulate.budget import step_budget, step_estimate
    from ggstab.simulate.run import librating, nutation_over_omega

    sim = spec.simulation
    assert sim is not None
    valid = np.asarray(cols["valid"], dtype=bool)
    n = valid.size
    out: dict[str, np.ndarray] = {
        "sim_bounded": _unknown(n),
        "sim_agrees_with_linear": _unknown(n),
        **{name: np.full(n, np.nan) for name in COLUMNS[2:]},
    }
    run = np.flatnonzero(valid)
    omega = cols.get("omega_rad_s")
    angles = _start(spec, values, "angles", sim.settings.angles_rad, run)
    rates = _start(spec, values, "rates", sim.settings.rates_rad_s, run)
    if omega is not None:
        rates = rates / omega[run]
    else:  # load refuses non-zero rates without an orbit
        assert not np.any(rates)
    moments = np.stack([cols[f"I{i}_kg_m2"][run] for i in (1, 2, 3)], axis=1)
    wheel: np.ndarray | None = None
    rings: tuple[np.ndarray, np.ndarray] | None = None
    sc = spec.base.spacecraft
    if (
        sc.wheel_momentum_N_m_s != 0.0
        or sc.dampers
        or any(p.path.target[0] in ("wheel", "damper") for p in spec.parameters)
    ):
        h, j, c = wheel_and_rings(spec, values, n)
        # Over Ω; without an orbit the config and the paths allow only h = c = 0.
        per_omega = np.zeros(run.size) if omega is None else 1.0 / omega[run]
        wheel, rings = h[run] * per_omega, (j[:, run], c[:, run] * per_omega)
    # What simulate refuses is not simulated here either: its cells stay empty.
    ring_rates = None if rings is None else ring_rate_over_omega(rings[1], rings[0])
    keep = librating(angles, rates, 0.0 if wheel is None else wheel, moments, ring_rates)
    run, angles, rates, moments = run[keep], angles[:, keep], rates[:, keep], moments[keep]
    if not run.size:
        return out
    dampers = None
    if wheel is not None:
        wheel = wheel[keep]
    if rings is not None and sc.dampers:
        axes = np.array(sc.flight_damper_axes())
        dampers = RingDampers(axes, rings[0][:, keep], rings[1][:, keep])
    codes = cols["region_code"][run]
    # Each case's step budget from its own speed (so a row does not depend on its chunk).
    speed = np.sqrt(np.sum(np.square(rates), axis=0))
    if wheel is not None:
        speed = np.fmax(speed, nutation_over_omega(wheel, moments.T))
    if ring_rates is not None and np.size(ring_rates):
        speed = np.fmax(speed, np.max(ring_rates[:, keep], axis=0))
    budget = step_budget(step_estimate(sim.settings.orbits, sim.settings.rtol, speed))
    result = simulate_batch(
        moments=moments,
        ratios=(cols["k_R"][run], cols["k_Y"][run], cols["k_P"][run]),
        critical=codes == Region.CRITICAL,
        angles_rad=angles,
        rates_over_omega=rates,
        tau=sample_times(np.full(run.size, sim.spacing_over_omega), sim.n_samples),
        rtol=sim.settings.rtol,
        progress=progress,
        wheel_over_omega=wheel,
        dampers=dampers,
        max_steps=budget,
    )
    bounded = np.asarray(result.bounded, dtype=bool)
    # A case stopped on its step budget has no verdict: its cells stay empty.
    decided = ~np.asarray(result.undecided, dtype=bool)
    out["sim_bounded"][run[decided]] = bounded[decided]
    agrees, predicted = agrees_with_linear(
        bounded,
        np.asarray(cols["stable"], dtype=bool)[run],
        codes == Region.CRITICAL,
        result.envelope_rad,
    )
    out["sim_agrees_with_linear"][run[predicted & decided]] = agrees[predicted & decided]
    with np.errstate(invalid="ignore"):
        for k, name in enumerate(ANGLE_COLUMNS):
            out[name][run] = np.degrees(result.max_abs_rad[k])
        out["sim_max_rotation_deg"][run] = np.degrees(np.max(result.rotation_rad, axis=0))
    out["sim_jacobi_relative_drift"][run] = result.jacobi_relative_drift
    return out


def _unknown(n: int) -> np.ndarray:
    """Return n booleans with no value yet (masked: empty cells until set)."""
    return np.ma.MaskedArray(np.zeros(n, dtype=bool), mask=np.ones(n, dtype=bool))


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
