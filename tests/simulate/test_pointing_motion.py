"""The motion classes and pointing of ``simulate`` against a separately written model.

The reference integrates the rigid body in the INERTIAL frame (scipy's ``solve_ivp``,
not the project's DOP853): a quaternion of the body relative to inertial space and
Euler's equations with the gravity-gradient torque, the orbit frame turning at Ω
about the orbit normal, written here from Schaub and Junkins (eqs. 3.100, 4.34) and
nothing of ggstab. Its cone is the angle between the body's yaw axis and the zenith.
Other references: the planar pitch separatrix (θ'² = 3 k_P Ω² at θ = 0) and the
exact symmetry of the four mirror equilibria of a rigid body.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from helpers import BOOM_3U, PITCH_UNSTABLE, PSIAKI, write
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from ggstab.config import load_case
from ggstab.core.motion.attitude import (
    dcm_from_quaternion,
    euler321_from_dcm,
    quaternion_from_euler321,
)
from ggstab.core.motion.pointing import EQUILIBRIA, MIRRORS, Motion
from ggstab.domain import SimulationSettings
from ggstab.simulate.batch import sample_times, simulate_batch
from ggstab.simulate.budget import MAX_ESTIMATED_STEPS
from ggstab.simulate.run import Simulation, plan, simulate

AXISYMMETRIC = """
[spacecraft]
name = "axisymmetric"
inertia_kg_m2 = [100.0, 100.0, 40.0]
[orbit]
period_min = 104.71975511965977
"""


def _c(angles_deg: tuple[float, float, float]) -> np.ndarray:
    """[BO] = R1(roll) R2(pitch) R3(yaw), written out (passive elementary rotations)."""
    yaw, pitch, roll = np.radians(angles_deg)

    def r1(a: float) -> np.ndarray:
        return np.array([[1, 0, 0], [0, math.cos(a), math.sin(a)], [0, -math.sin(a), math.cos(a)]])

    def r2(a: float) -> np.ndarray:
        return np.array([[math.cos(a), 0, -math.sin(a)], [0, 1, 0], [math.sin(a), 0, math.cos(a)]])

    def r3(a: float) -> np.ndarray:
        return np.array([[math.cos(a), math.sin(a), 0], [-math.sin(a), math.cos(a), 0], [0, 0, 1]])

    return r1(roll) @ r2(pitch) @ r3(yaw)


def _orbit_axes(tau: float) -> np.ndarray:
    """Columns o1, o2, o3 in inertial components at τ = Ω t (o2 = z, o3 radial)."""
    c, s = math.cos(tau), math.sin(tau)
    return np.array([[-s, 0.0, c], [c, 0.0, s], [0.0, 1.0, 0.0]])


def inertial_cone(
    moments: tuple[float, float, float],
    angles_deg: tuple[float, float, float],
    rates_over_omega: tuple[float, float, float],
    tau: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Return the cone of b3 from the zenith (rad) and [BO] along τ, integrated inertially.

    State: quaternion (scalar first) of the active rotation R taking body components
    to inertial ones (b_i = R e_i), and ω_B/N in body components over Ω.
    """
    inertia = np.array(moments, dtype=float)
    c0 = _c(angles_deg)
    r0 = _orbit_axes(0.0) @ c0.T  # b_i = Σ_j C[i, j] o_j
    w, x, y, z = _quaternion(r0)
    omega = np.array(rates_over_omega, dtype=float) + c0[:, 1]  # + Ω o2 in body axes

    def rhs(t: float, s: np.ndarray) -> np.ndarray:
        q, wb = s[:4], s[4:]
        q = q / np.linalg.norm(q)
        r = _rotation(q)
        zenith = r.T @ _orbit_axes(t)[:, 2]
        torque = 3.0 * np.cross(zenith, inertia * zenith)
        dw = (torque - np.cross(wb, inertia * wb)) / inertia
        q0, qv = q[0], q[1:]
        dq = 0.5 * np.concatenate([[-qv @ wb], q0 * wb + np.cross(qv, wb)])
        return np.concatenate([dq, dw])

    sol = solve_ivp(
        rhs,
        (0.0, float(tau[-1])),
        np.concatenate([[w, x, y, z], omega]),
        method="DOP853",
        t_eval=tau,
        rtol=1e-12,
        atol=1e-12,
    )
    assert sol.success
    cones, dcms = [], []
    for t, s in zip(sol.t, sol.y.T, strict=True):
        c = _rotation(s[:4] / np.linalg.norm(s[:4])).T @ _orbit_axes(t)  # C[i, j] = b_i·o_j
        dcms.append(c)
        cones.append(math.acos(max(-1.0, min(1.0, c[2, 2]))))
    return np.array(cones), np.array(dcms)


def _rotation(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _quaternion(r: np.ndarray) -> tuple[float, float, float, float]:
    # Shepperd's method, the largest of the four squares first.
    t = np.trace(r)
    squares = [1 + t, 1 + 2 * r[0, 0] - t, 1 + 2 * r[1, 1] - t, 1 + 2 * r[2, 2] - t]
    k = int(np.argmax(squares))
    v = math.sqrt(squares[k]) / 2
    if k == 0:
        q = (
            v,
            (r[2, 1] - r[1, 2]) / (4 * v),
            (r[0, 2] - r[2, 0]) / (4 * v),
            (r[1, 0] - r[0, 1]) / (4 * v),
        )
    elif k == 1:
        q = (
            (r[2, 1] - r[1, 2]) / (4 * v),
            v,
            (r[0, 1] + r[1, 0]) / (4 * v),
            (r[0, 2] + r[2, 0]) / (4 * v),
        )
    elif k == 2:
        q = (
            (r[0, 2] - r[2, 0]) / (4 * v),
            (r[0, 1] + r[1, 0]) / (4 * v),
            v,
            (r[1, 2] + r[2, 1]) / (4 * v),
        )
    else:
        q = (
            (r[1, 0] - r[0, 1]) / (4 * v),
            (r[0, 2] + r[2, 0]) / (4 * v),
            (r[1, 2] + r[2, 1]) / (4 * v),
            v,
        )
    return q


def _run(
    tmp_path: Path,
    text: str,
    angles_deg: tuple[float, float, float],
    rates_deg_s: tuple[float, float, float] = (0.0, 0.0, 0.0),
    orbits: float = 3.0,
) -> Simulation:
    s = SimulationSettings(
        orbits=orbits,
        angles_rad=tuple(math.radians(a) for a in angles_deg),  # type: ignore[arg-type]
        rates_rad_s=tuple(math.radians(w) for w in rates_deg_s),  # type: ignore[arg-type]
        rtol=1e-11,
    )
    case = load_case(write(tmp_path, "craft.toml", text))
    (sim,) = simulate([plan(case, s)], s)
    return sim


def test_a_boom_cubesat_with_a_yaw_runaway_is_yaw_free_against_an_inertial_integrator(
    tmp_path: Path,
) -> None:
    # Tip-off: 10° of roll and pitch and 0.3°/s about the boom (about 5 Ω). The boom
    # stays up; the yaw stiffness cannot hold the spin.
    sim = _run(tmp_path, BOOM_3U, (0.0, 10.0, 10.0), (0.0, 0.0, 0.3), orbits=4.0)
    assert sim.motion == "yaw-free" and sim.passed and sim.upright
    assert sim.capture_orbits == 0.0 and sim.equilibrium == "upright"
    omega = sim.omega_rad_s
    assert omega is not None
    rates = tuple(math.radians(w) / omega for w in (0.0, 0.0, 0.3))
    cone, dcm = inertial_cone((0.900, 0.905, 0.012), (0.0, 10.0, 10.0), rates, sim.tau)
    np.testing.assert_allclose(sim.cone_rad, cone, atol=2e-6)
    assert sim.pointing.max_cone_deg == pytest.approx(math.degrees(cone.max()), abs=1e-4)
    assert sim.pointing.max_cone_deg < 90.0
    # The reference's yaw axis stayed up and its along-track axis turned over.
    assert dcm[:, 2, 2].min() > 0.0 and dcm[:, 0, 0].min() < 0.0
    turns = np.unwrap(np.arctan2(dcm[:, 0, 1] - dcm[:, 1, 0], dcm[:, 0, 0] + dcm[:, 1, 1]))
    assert sim.explanation.startswith("Yaw-free: the yaw axis stayed within ")
    net = abs(turns[-1] - turns[0]) / (2 * math.pi)
    assert f"{net:.3g} turns in 4 orbits" in sim.explanation


@pytest.mark.parametrize(("spin", "held"), [(0.2, True), (8.0, False)])
def test_an_axisymmetric_body_spun_about_the_vertical(
    tmp_path: Path, spin: float, held: bool
) -> None:
    # Ω = 0.001 rad/s. A spin s about the symmetry axis on the vertical is a gyroscope
    # the orbit frame must turn: the linear roll equation I1 φ'' + (I1 + I3 − I2) Ω ψ'
    # + 4Ω² (I2 − I3) φ = 0 (docs/theory.md) balances ψ' = s at the roll tilt
    # φ* = −I3 s / (4 Ω (I2 − I3)) (I1 = I2), 1.9° at s = 0.2 Ω: held, the body
    # librating about that tilt, yaw free. At 8 Ω the tilt would be 76°, far beyond
    # the stiffness: the spin axis stays nearly fixed in inertial space while the
    # vertical turns under it.
    rate = math.degrees(spin * 0.001)
    sim = _run(tmp_path, AXISYMMETRIC, (0.0, 0.0, 0.0), (0.0, 0.0, rate), orbits=2.0)
    cone, _ = inertial_cone((100.0, 100.0, 40.0), (0.0, 0.0, 0.0), (0.0, 0.0, spin), sim.tau)
    np.testing.assert_allclose(sim.cone_rad, cone, atol=1e-6)
    if held:
        assert sim.motion == "yaw-free" and sim.passed
        # Started at 0 about the tilt φ*: the cone swings between 0 and about 2|φ*|.
        tilt = 40.0 * spin / (4.0 * 60.0)
        assert tilt < math.radians(sim.pointing.max_cone_deg) < 2.1 * tilt
    else:
        assert sim.motion in ("tumbling", "flipped") and sim.pointing.max_cone_deg > 170.0
    assert sim.agrees_with_linear is None  # axisymmetric: linear theory is critical


def test_an_inverted_start_librates_about_the_inverted_equilibrium(tmp_path: Path) -> None:
    sim = _run(tmp_path, PSIAKI, (0.0, 170.0, 0.0))
    assert sim.motion == "librating" and sim.passed
    assert sim.equilibrium == sim.start_equilibrium == "inverted (180° about the pitch axis)"
    assert not sim.upright
    # Planar pitch from rest: the libration's amplitude is the start's 10°.
    assert sim.pointing.max_cone_deg == pytest.approx(10.0, abs=1e-6)
    cone, _ = inertial_cone((95.0, 110.0, 20.0), (0.0, 170.0, 0.0), (0, 0, 0), sim.tau)
    np.testing.assert_allclose(sim.cone_rad, math.pi - cone, atol=1e-6)  # b3 from the nadir
    # Linear theory about the mirror is upright's (a rigid body): it predicts, and agrees.
    assert sim.agrees_with_linear is True


@pytest.mark.parametrize(("factor", "held"), [(0.97, True), (1.03, False)])
def test_the_pitch_separatrix_divides_libration_from_going_over(
    tmp_path: Path, factor: float, held: bool
) -> None:
    # Planar pitch from θ = 0: θ'²/2 = (3/2) k_P Ω² sin²θ at the top; the body goes
    # over exactly when θ'(0) > sqrt(3 k_P) Ω (k_P = 75/110 for Psiaki's body).
    omega = 2 * math.pi / (104.71975511965977 * 60)
    rate = factor * math.sqrt(3 * 75.0 / 110.0) * omega
    sim = _run(tmp_path, PSIAKI, (0.0, 0.0, 0.0), (0.0, math.degrees(rate), 0.0), orbits=4.0)
    if held:
        assert sim.motion == "librating" and 60.0 < sim.pointing.max_cone_deg < 90.0
    else:
        assert sim.motion in ("flipped", "tumbling") and not sim.passed
        assert sim.pointing.max_cone_deg > 170.0


def test_a_pitch_unstable_body_flips_and_a_one_orbit_run_cannot_show_the_hold(
    tmp_path: Path,
) -> None:
    # It leaves upright within the first orbit (pitch divergence) and settles about the
    # quarter turn with its smallest moment (the roll axis, 40) on the vertical.
    long = _run(tmp_path, PITCH_UNSTABLE, (1.0, 1.0, 1.0), orbits=6.0)
    assert long.motion == "flipped" and long.equilibrium.startswith("roll axis on the")
    assert long.capture_orbits is not None and 0.0 < long.capture_orbits < 1.5
    short = _run(tmp_path, PITCH_UNSTABLE, (1.0, 1.0, 1.0), orbits=1.0)
    assert short.motion == "tumbling" and short.capture_orbits is None


def test_at_rest_at_the_equilibrium_it_librates_with_no_cone() -> None:
    tau = sample_times(np.full(1, 2 * math.pi / 50), 101)
    r = simulate_batch(
        np.array([[95.0, 110.0, 20.0]]),
        (np.array([15 / 20]), np.array([90 / 95]), np.array([75 / 110])),
        np.zeros(1, dtype=bool),
        np.zeros((3, 1)),
        np.zeros((3, 1)),
        tau,
        1e-10,
    )
    assert r.motion.tolist() == [Motion.LIBRATING]
    assert r.max_cone_rad.tolist() == [0.0] and r.capture_tau.tolist() == [0.0]


def test_a_tip_off_of_several_degrees_per_second_is_planned_to_follow_the_spin(
    tmp_path: Path,
) -> None:
    # 5°/s about each axis in LEO is about 140 Ω: taken (not refused), sampled 20 times
    # a turn of the start's rotation, and within the step limit for 20 orbits.
    s = SimulationSettings(
        orbits=20.0, angles_rad=(0.1, 0.1, 0.1), rates_rad_s=(math.radians(5.0),) * 3
    )
    p = plan(load_case(write(tmp_path, "craft.toml", BOOM_3U)), s)
    omega = p.analysis.omega_rad_s
    assert omega is not None
    speed = math.radians(5.0 * math.sqrt(3.0)) / omega
    assert 130.0 < speed < 150.0
    assert 2 * math.pi / p.spacing >= 20 * speed
    assert p.estimated_steps < MAX_ESTIMATED_STEPS


@pytest.mark.slow
def test_a_tip_off_of_several_degrees_per_second_runs_to_a_verdict(tmp_path: Path) -> None:
    sim = _run(tmp_path, BOOM_3U, (10.0, 10.0, 10.0), (5.0, 5.0, 5.0), orbits=1.0)
    assert sim.decided and sim.integrated


@settings(max_examples=6, deadline=None)
@given(
    st.tuples(st.floats(-60, 60), st.floats(-60, 60), st.floats(-60, 60)),
    st.tuples(st.floats(-2, 2), st.floats(-2, 2), st.floats(-2, 2)),
)
def test_the_four_mirrors_of_a_rigid_body_move_alike(
    angles_deg: tuple[float, float, float], rates: tuple[float, float, float]
) -> None:
    # The same start relative to each mirror E: [BO] = E C, ω = E ω.
    c = _c(angles_deg)
    starts, spins = [], []
    for k in MIRRORS:
        e = EQUILIBRIA[k]
        starts.append(euler321_from_dcm((e @ c)[:, :, None])[:, 0])
        spins.append(e @ np.array(rates))
    moments = np.array([[95.0, 110.0, 20.0]] * 4)
    tau = sample_times(np.full(4, 2 * math.pi / 40), 81)
    r = simulate_batch(
        moments,
        (np.full(4, 15 / 20), np.full(4, 90 / 95), np.full(4, 75 / 110)),
        np.zeros(4, dtype=bool),
        np.stack(starts, axis=1),
        np.stack(spins, axis=1),
        tau,
        1e-11,
    )
    # Each start is the same attitude relative to its mirror, and moves alike: the same
    # class and the same cone (the starting equilibria are the mirrors composed with
    # the one nearest the first start, a group).
    q = quaternion_from_euler321(*np.stack(starts, axis=1))
    e = np.moveaxis(EQUILIBRIA[list(MIRRORS)], 0, -1)
    d = np.einsum("kjb,klb->jlb", e, dcm_from_quaternion(q))
    np.testing.assert_allclose(d, c[:, :, None].repeat(4, axis=2), atol=1e-12)
    assert len(set(r.motion.tolist())) == 1
    np.testing.assert_allclose(r.cone_rad, r.cone_rad[:, :1].repeat(4, axis=1), atol=1e-6)


def test_a_start_at_90_degrees_of_pitch_is_simulated(tmp_path: Path) -> None:
    # 3-2-1 angles are singular there, the quaternion is not: the start is the
    # equilibrium with the roll axis on the vertical, exactly (at rest: it stays).
    sim = _run(tmp_path, PSIAKI, (0.0, 90.0, 0.0), orbits=1.0)
    assert sim.integrated and sim.decided
    assert math.degrees(float(sim.cone_rad[0])) == pytest.approx(90.0, abs=1e-9)
    assert math.isfinite(sim.jacobi_relative_drift) and sim.jacobi_relative_drift < 1e-8


@pytest.mark.parametrize(("stops", "said"), [(2.0, True), (7.5, False)])
def test_a_spin_the_dampers_took_out_is_said_to_stop(
    tmp_path: Path, stops: float, said: bool
) -> None:
    # A twist that turns 3 times until `stops` orbits and then swings ±1° about one
    # heading: the turning stopped, said only when at least a quarter of the run (and
    # an orbit) is left after it.
    from dataclasses import replace

    from ggstab.simulate.run import _turns

    sim = _run(tmp_path, PSIAKI, (1.0, 1.0, 1.0), orbits=1.0)
    orbits = np.linspace(0.0, 8.0, 1601)
    heading = 3.0 * 2.0 * math.pi
    twist = np.where(
        orbits < stops,
        heading * orbits / stops,
        heading + math.radians(1.0) * np.sin(2.0 * math.pi * 3.0 * orbits),
    )
    wrapped = np.angle(np.exp(1j * twist))
    sim = replace(
        sim,
        tau=2.0 * math.pi * orbits,
        vertical_rotation_rad=wrapped,
        settings=replace(sim.settings, orbits=8.0),
    )
    text = _turns(sim)
    assert text.startswith("3 turns in 8 orbits (net)")
    if said:
        # Stopped from when the twist came within 90° of its final heading for good.
        import re

        within = stops * (1.0 - 0.25 / 3.0)
        found = re.search(r"the turning stopped after ([0-9.]+) orbits", text)
        assert found is not None
        assert float(found.group(1)) == pytest.approx(within, abs=0.01)
        assert "swung through 2° about one heading" in text
    else:
        assert "stopped" not in text


def test_a_slow_pass_near_an_unstable_equilibrium_is_not_a_capture(tmp_path: Path) -> None:
    # The 6U boom started with its largest moment (pitch) on the vertical lingers near
    # that saddle for orbits, then swings through upright towards the opposite one:
    # near an unstable equilibrium nothing is held. At rtol 1e-10 (the default) the run
    # ends lingering there (tumbling); at 1e-11 it ends about the roll mirror, which
    # can hold it (flipped). It is never held about the saddle.
    from helpers import CONFIGS

    from ggstab.core.motion.pointing import MIRRORS, equilibrium_name

    text = (CONFIGS / "cubesat-boom.toml").read_text(encoding="utf-8")
    case = load_case(write(tmp_path, "boom.toml", text))
    mirrors = {equilibrium_name(k) for k in MIRRORS}
    for rtol, motion in ((1e-10, "tumbling"), (1e-11, "flipped")):
        s = SimulationSettings(orbits=5.0, angles_rad=(math.pi / 2, 0.0, math.pi / 2), rtol=rtol)
        (sim,) = simulate([plan(case, s)], s)
        assert sim.motion == motion and not sim.passed
        assert sim.motion == "tumbling" or sim.equilibrium in mirrors
