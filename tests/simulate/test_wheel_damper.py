"""``simulate`` with a pitch wheel and ring dampers: growth, decay and energy.

Cases are built from the domain dataclasses directly (not from config files). The
references are the linear system of the core
(:func:`~ggstab.core.motion.linear.linear_system_from_moments`, itself tested against
the nonlinear model's Jacobian in ``tests/core/motion/test_wheel_damper.py``) and the
rigid-body path
of :func:`~ggstab.simulate.batch.simulate_batch`, which must not change.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from ggstab.core.motion.equations import RingDampers
from ggstab.core.motion.linear import linear_system_from_moments
from ggstab.core.orbit import BODIES, circular_orbit
from ggstab.domain import Case, Orbit, RingDamper, SimulationSettings, Spacecraft
from ggstab.output.figures.trajectory import title_lines
from ggstab.output.simulate.simulation_records import simulation_record
from ggstab.simulate.batch import simulate_batch
from ggstab.simulate.run import SimulationError, plan, run_batch, simulate, simulate_cases

DEBRA_DELP = (150.0, 99.0, 102.0)
LAGRANGE = (95.0, 110.0, 20.0)
#: A yaw ring (b3 flown radial) that makes the DeBra–Delp body grow at about 0.008 Ω.
YAW_RING = (2, 5.0, 5.0)  # axis, J (kg m²), c/Ω (kg m²)
#: A roll ring that makes the Lagrange body's roll–yaw decay at about 0.011 Ω.
ROLL_RING = (0, 5.0, 2.0)
#: Above max(4 (I3 − I2), I1 − I2) = 51 kg m²: with it the damped DeBra–Delp body decays.
WHEEL_OVER_OMEGA = 150.0
#: The start: 0.1° of roll and yaw, none in pitch (which no roll or yaw ring damps).
START = (math.radians(0.1), 0.0, math.radians(0.1))


def _orbit(altitude_m: float = 800e3) -> Orbit:
    earth = BODIES["earth"]
    o = circular_orbit(earth.mu_m3_s2, "altitude_m", altitude_m, earth.radius_m)
    return Orbit(
        omega_rad_s=float(o.omega_rad_s),
        radius_m=float(o.radius_m),
        mu_m3_s2=earth.mu_m3_s2,
        size="altitude_m",
        size_value=altitude_m,
        body="earth",
        body_radius_m=earth.radius_m,
    )


def _case(
    moments: tuple[float, float, float],
    ring: tuple[int, float, float] | None = None,
    wheel_over_omega: float = 0.0,
    orbit: Orbit | None = None,
) -> Case:
    orbit = _orbit() if orbit is None else orbit
    omega = orbit.omega_rad_s
    dampers = () if ring is None else (RingDamper(ring[0], ring[1], ring[2] * omega, "ring"),)
    craft = Spacecraft(
        name="gyrostat",
        inertia_tensor_kg_m2=np.diag(np.asarray(moments, dtype=np.float64)),
        wheel_momentum_N_m_s=wheel_over_omega * omega,
        dampers=dampers,
    )
    return Case(source="test.toml", spacecraft=craft, orbit=orbit)


def _settings(
    orbits: float = 50.0, angles: tuple[float, float, float] = START
) -> SimulationSettings:
    return SimulationSettings(orbits=orbits, angles_rad=angles, samples_per_orbit=40, rtol=1e-10)


def _linear_growth(moments, ring, wheel_over_omega: float) -> float:
    """Largest Re λ of the roll–yaw subsystem (with the ring), from the core alone."""
    axis, j, c = ring
    a = linear_system_from_moments(
        np.array([moments]), np.array([wheel_over_omega]), RingDampers([axis], [[j]], [[c]])
    )[0]
    keep = [0, 2, 3, 5, 6]
    return float(np.max(np.linalg.eigvals(a[np.ix_(keep, keep)]).real))


@pytest.mark.slow  # the growth fit of a 2000-sample record: 10-25 s
def test_a_damped_debra_delp_body_grows_at_the_linear_rate() -> None:
    linear = _linear_growth(DEBRA_DELP, YAW_RING, 0.0)
    assert linear > 0.005
    (sim,) = simulate_cases([_case(DEBRA_DELP, YAW_RING)], _settings())
    # Still within its hemispheres after the run (librating), but beyond the linear
    # envelope's start and growing at the linear rate: the explanation says so.
    assert sim.integrated and not sim.bounded and sim.motion == "librating"
    assert sim.gyrostat and sim.linear_stable is False
    assert sim.agrees_with_linear is False
    assert "still growing at the end of the run" in sim.explanation
    assert sim.linear_growth_over_omega == pytest.approx(linear, rel=1e-9)
    assert sim.growth_over_omega == pytest.approx(linear, rel=0.03)
    # It visibly grew: the last orbit's roll–yaw is several times the first's.
    per_orbit = 40
    first = np.max(np.abs(sim.angles_rad[[0, 2], :per_orbit]))
    last = np.max(np.abs(sim.angles_rad[[0, 2], -per_orbit:]))
    assert last > 5.0 * first
    assert math.isnan(sim.jacobi_relative_drift)  # damped: nothing conserved to check
    assert "Measured growth rate" in sim.explanation


@pytest.mark.slow  # the growth fit of a 2000-sample record: 10-25 s
def test_a_pitch_wheel_above_the_threshold_makes_it_decay() -> None:
    i1, i2, i3 = DEBRA_DELP
    threshold = max(4 * (i3 - i2), i1 - i2)
    assert threshold < WHEEL_OVER_OMEGA
    linear = _linear_growth(DEBRA_DELP, YAW_RING, WHEEL_OVER_OMEGA)
    assert linear < -0.005
    (sim,) = simulate_cases([_case(DEBRA_DELP, YAW_RING, WHEEL_OVER_OMEGA)], _settings())
    assert sim.bounded and sim.linear_stable and sim.agrees_with_linear is True
    assert sim.growth_over_omega is not None
    assert sim.growth_over_omega < 0.0
    assert sim.growth_over_omega == pytest.approx(linear, rel=0.05)
    assert sim.linear_growth_over_omega == pytest.approx(linear, rel=1e-9)
    record = simulation_record(sim)
    assert record["growth_over_omega"] == pytest.approx(sim.growth_over_omega)
    assert record["linear_growth_over_omega"] == pytest.approx(linear, rel=1e-9)
    assert record["jacobi_relative_drift"] is None
    assert "decay" in sim.explanation
    assert "growth σ/Ω measured" in title_lines(sim)[-1]


def test_a_damped_lagrange_body_decays() -> None:
    linear = _linear_growth(LAGRANGE, ROLL_RING, 0.0)
    assert linear < -0.005
    (sim,) = simulate_cases([_case(LAGRANGE, ROLL_RING)], _settings())
    assert sim.bounded and sim.agrees_with_linear is True
    per_orbit = 40
    first = np.max(np.abs(sim.angles_rad[[0, 2], :per_orbit]))
    last = np.max(np.abs(sim.angles_rad[[0, 2], -per_orbit:]))
    assert last < 0.2 * first
    assert sim.growth_over_omega == pytest.approx(linear, rel=0.05)


def test_pitch_excited_keeps_the_undamped_pitch_mode_in_the_rate() -> None:
    # A roll ring does not damp pitch: with pitch moved too, the largest rate is 0.
    angles = (math.radians(0.1),) * 3
    (sim,) = simulate_cases([_case(LAGRANGE, ROLL_RING)], _settings(orbits=20, angles=angles))
    assert sim.bounded
    assert abs(sim.linear_growth_over_omega) < 1e-9
    assert sim.growth_over_omega is not None and abs(sim.growth_over_omega) < 1e-3


@pytest.mark.slow  # the growth fit of a 2000-sample record: 10-25 s
def test_without_wheel_or_dampers_the_simulation_is_bit_for_bit_the_rigid_one() -> None:
    settings = _settings(orbits=5, angles=(0.01, 0.02, 0.015))
    rigid = _case(DEBRA_DELP)
    (sim,) = simulate_cases([rigid], settings)
    assert not sim.gyrostat
    assert sim.gyrostat_linear_growth_over_omega is None
    p = plan(rigid, settings)
    # Today's call of the batch, without the new arguments.
    direct = run_batch([replace(p, wheel_over_omega=0.0)], p.n_samples, settings.rtol)
    np.testing.assert_array_equal(sim.angles_rad, direct.angles_rad[:, :, 0].T)
    np.testing.assert_array_equal(sim.linear_rad, direct.linear_rad[:, :, 0].T)
    np.testing.assert_array_equal(sim.envelope_rad, direct.envelope_rad[:, 0])
    assert sim.jacobi_relative_drift == direct.jacobi_relative_drift[0]
    a = p.analysis
    old = simulate_batch(
        moments=np.array([a.moments_kg_m2]),
        ratios=(np.array([a.k_R]), np.array([a.k_Y]), np.array([a.k_P])),
        critical=np.array([False]),
        angles_rad=p.angles[:, None],
        rates_over_omega=p.rates_over_omega[:, None],
        tau=direct.tau,
        rtol=settings.rtol,
    )
    np.testing.assert_array_equal(old.angles_rad, direct.angles_rad)
    assert old.linear_growth_over_omega is None
    # Beside gyrostats in the same run, the rigid body is still simulated on its own.
    mixed = simulate_cases(
        [_case(DEBRA_DELP, YAW_RING), rigid, _case(LAGRANGE, wheel_over_omega=5.0)], settings
    )
    np.testing.assert_array_equal(mixed[1].angles_rad, sim.angles_rad)
    assert mixed[1].explanation == sim.explanation
    assert simulation_record(mixed[1]) == simulation_record(sim)


def test_a_wheel_alone_conserves_the_jacobi_integral() -> None:
    (sim,) = simulate_cases(
        [_case(DEBRA_DELP, wheel_over_omega=WHEEL_OVER_OMEGA)],
        _settings(orbits=10, angles=(0.02, 0.02, 0.02)),
    )
    assert sim.gyrostat and sim.bounded and sim.linear_stable
    assert sim.jacobi_relative_drift < 1e-8
    # Undamped: the rates are about zero, and agree with the (zero) linear growth.
    assert abs(sim.linear_growth_over_omega) < 1e-9
    assert sim.growth_over_omega is not None and abs(sim.growth_over_omega) < 1e-3


def test_a_wheel_or_damping_without_an_orbit_is_a_clear_error() -> None:
    for case in (_case(DEBRA_DELP, wheel_over_omega=10.0), _case(DEBRA_DELP, YAW_RING)):
        bare = replace(case, orbit=None)
        with pytest.raises(SimulationError, match=r"\[orbit\]"):
            plan(bare, SimulationSettings(orbits=1))


def test_a_ring_heavier_than_its_axis_is_refused() -> None:
    with pytest.raises(SimulationError, match="o3"):
        plan(_case(DEBRA_DELP, (2, 200.0, 1.0)), SimulationSettings(orbits=1))


@pytest.mark.slow  # the growth fit of a 2000-sample record: 10-25 s
def test_dampers_on_several_axes_batch_by_axes() -> None:
    settings = _settings(orbits=2)
    cases = [_case(DEBRA_DELP, YAW_RING), _case(LAGRANGE, ROLL_RING), _case(DEBRA_DELP, YAW_RING)]
    sims = simulate([plan(c, settings) for c in cases], settings)
    alone = simulate_cases([cases[1]], settings)[0]
    np.testing.assert_array_equal(sims[1].angles_rad, alone.angles_rad)
    np.testing.assert_array_equal(sims[0].angles_rad, sims[2].angles_rad)
