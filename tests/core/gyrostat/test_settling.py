"""How ring dampers settle a body: decay rates, the slowest mode, the best damping.

Checked against a linear system assembled here from Euler's equations with the ring's
state (not the package's state matrix), against a nonlinear damped simulation's
measured decay at small amplitude, and against the limits c → 0⁺ (the free ring,
PHYSICS.md: continuous with c = 0 when the ring state is kept) and c → ∞ (the ring
locked: no decay), with the optimum interior.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ggstab.core.gyrostat.modes import system_modes
from ggstab.core.gyrostat.settling import (
    e_folding_orbits,
    mode_decay,
    optimal_damping,
    settling_orbits,
    subsystem_decay,
)
from ggstab.core.motion.equations import RingDampers

LAGRANGE = np.array([95.0, 110.0, 20.0])  # Psiaki's body, rings included


def _independent_roots(moments, h, axis, j, c):
    """Roots over Ω of the linearized motion with one ring, assembled from first principles.

    τ = Ω t; rates, h and c over Ω. The body rate is ω = (φ' + ψ, 1 + θ', ψ' − φ) and
    r̂ = (−θ, φ, 1) to first order; Euler's equation I ω' + J ρ' a + ω × H = 3 r̂ × I r̂
    with H = I ω + J ρ a + h b2, and the ring J (a·ω' + ρ') = −c ρ. Written as
    E x' = A x, x = (φ, ψ, φ', ψ', ρ) for a ring on b1 or b3, (θ, θ', ρ) on b2.
    """
    i1, i2, i3 = moments
    if axis == 1:  # pitch: I2 θ'' + J ρ' = −3 (I1 − I3) θ;  J (θ'' + ρ') = −c ρ
        e = np.array([[1.0, 0, 0], [0, i2, j], [0, j, j]])
        a = np.array([[0.0, 1, 0], [-3 * (i1 - i3), 0, 0], [0, 0, -c]])
        return np.linalg.eigvals(np.linalg.solve(e, a))
    e = np.zeros((5, 5))
    a = np.zeros((5, 5))
    e[0, 0] = e[1, 1] = 1.0
    a[0, 2] = a[1, 3] = 1.0
    # roll: I1 (φ'' + ψ') + J ρ' [a = b1] + (I3 − I2 − h)(ψ' − φ) + J ρ [a = b3]
    #       = 3 (I3 − I2) φ
    e[2, 2] = i1
    a[2, 3] = -i1 - (i3 - i2 - h)
    a[2, 0] = (i3 - i2 - h) + 3 * (i3 - i2)
    # yaw: I3 (ψ'' − φ') + J ρ' [a = b3] + (I2 + h − I1)(φ' + ψ) − J ρ [a = b1] = 0
    e[3, 3] = i3
    a[3, 2] = i3 - (i2 + h - i1)
    a[3, 1] = -(i2 + h - i1)
    if axis == 2:
        a[2, 4] = -j
        e[3, 4] = j
        # ring: J (ψ'' − φ' + ρ') = −c ρ
        e[4, 3], e[4, 4] = j, j
        a[4, 2], a[4, 4] = j, -c
    else:
        e[2, 4] = j
        a[3, 4] = j
        # ring: J (φ'' + ψ' + ρ') = −c ρ
        e[4, 2], e[4, 4] = j, j
        a[4, 3], a[4, 4] = -j, -c
    return np.linalg.eigvals(np.linalg.solve(e, a))


CASES = [
    (LAGRANGE, 0.0, 2, 2.0, 1.5),
    (LAGRANGE, 0.0, 0, 3.0, 0.4),
    (LAGRANGE, 0.0, 1, 2.0, 2.5),
    (np.array([150.0, 99.0, 102.0]), 96.3, 2, 5.0, 4.8),  # configs/debra-delp-wheel.toml
    (LAGRANGE, -10.0, 2, 1.0, 30.0),
]


@pytest.mark.parametrize(("moments", "h", "axis", "j", "c"), CASES)
def test_against_an_independent_linear_system_with_the_ring_state(moments, h, axis, j, c):
    s = system_modes(moments, h, RingDampers([axis], [j], [c]))
    theirs = _independent_roots(moments, h, axis, j, c)
    # The subsystem the ring is in: its roots match one for one.
    ours = s.roots[[0, 1, 6]] if axis == 1 else s.roots[[2, 3, 4, 5, 6]]
    np.testing.assert_allclose(
        np.sort_complex(ours), np.sort_complex(theirs), rtol=1e-9, atol=1e-12
    )
    # The slowest decay of the subsystem is the largest real part of those roots.
    decay = subsystem_decay(moments, h, RingDampers([axis], [j], [c]), 0, [c])
    assert float(decay[0]) == pytest.approx(-float(np.max(theirs.real)), rel=1e-9)


def test_mode_decay_names_each_mode_and_drops_a_free_ring() -> None:
    d = RingDampers([2, 0], [2.0, 1.0], [1.5, 0.0])  # a damped yaw ring, a free roll ring
    s = system_modes(LAGRANGE, 0.0, d)
    decay = mode_decay(s.roots, s.names)
    assert decay.body[0] == 0.0  # pitch: no damper reaches it
    assert np.all(decay.body[1:] > 0.0)
    assert np.sum(np.isnan(decay.ring)) == 1  # the free ring's conserved momentum
    assert float(decay.slowest) == 0.0 and int(decay.slowest_mode) == 0
    assert math.isinf(float(e_folding_orbits(decay.slowest)))


def test_settling_is_e_folds_times_the_log_of_the_amplitude_ratio() -> None:
    d = 0.01
    assert float(settling_orbits(d, 10.0, 1.0)) == pytest.approx(
        math.log(10.0) / (2 * math.pi * d)
    )
    with pytest.raises(ValueError, match="start > end"):
        settling_orbits(d, 1.0, 10.0)


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_the_limits_no_damping_and_a_locked_ring_settle_nothing(axis) -> None:
    j = 2.0
    rings = RingDampers([axis], [j], [1.0])
    best = optimal_damping(LAGRANGE, 0.0, rings, 0)
    assert best.interior
    # c → 0⁺: continuous with the free ring (c = 0), whose body modes do not decay.
    tiny = subsystem_decay(LAGRANGE, 0.0, rings, 0, [1e-9 * j, 1e-8 * j])
    assert 0.0 < tiny[0] < tiny[1] < 1e-3 * best.decay_over_omega
    free = system_modes(LAGRANGE, 0.0, RingDampers([axis], [j], [0.0]))
    near = system_modes(LAGRANGE, 0.0, RingDampers([axis], [j], [1e-9 * j]))
    body = [0, 1] if axis == 1 else [2, 3, 4, 5]
    np.testing.assert_allclose(near.roots[body], free.roots[body], atol=1e-8)
    # c → ∞: the ring is locked to the body and dissipates nothing.
    locked = subsystem_decay(LAGRANGE, 0.0, rings, 0, [1e5 * j, 1e6 * j])
    assert locked[1] < locked[0] < 1e-3 * best.decay_over_omega
    # The optimum beats its neighbours by a hair, and every scanned damping.
    c = best.damping_over_omega
    around = subsystem_decay(LAGRANGE, 0.0, rings, 0, [c / 1.02, c * 1.02])
    assert np.all(around <= best.decay_over_omega + 1e-12)
    scan = subsystem_decay(LAGRANGE, 0.0, rings, 0, np.geomspace(1e-4 * j, 1e4 * j, 400))
    assert np.max(scan) <= best.decay_over_omega + 1e-9


def test_the_other_subsystem_rings_do_not_change_a_rings_optimum() -> None:
    # Pitch and roll–yaw decouple at linear order: a damped pitch ring leaves the yaw
    # ring's best damping alone.
    alone = optimal_damping(LAGRANGE, 0.0, RingDampers([2], [2.0], [1.0]), 0)
    both = optimal_damping(LAGRANGE, 0.0, RingDampers([2, 1], [2.0, 2.0], [1.0, 3.0]), 0)
    assert both.damping_over_omega == pytest.approx(alone.damping_over_omega, rel=1e-9)
    assert both.decay_over_omega == pytest.approx(alone.decay_over_omega, rel=1e-9)


PITCH_RING_TOML = """
[spacecraft]
name = "Lagrange with a pitch ring"
inertia_kg_m2 = [95.0, 110.0, 20.0]
[orbit]
altitude_km = 600.0
[[damper]]
kind = "ring"
name = "pitch-ring"
axis = "b2"
inertia_kg_m2 = 2.0
damping_N_m_s = 0.0027
"""


def test_against_the_decay_of_a_nonlinear_damped_simulation(tmp_path) -> None:
    """A 0.5° pitch libration with a pitch ring: its peaks fall as exp(−d τ)."""
    from helpers import write

    from ggstab.assess.analysis import analyze
    from ggstab.config import load_case
    from ggstab.domain import SimulationSettings
    from ggstab.simulate.run import plan, simulate

    case = load_case(write(tmp_path, "ring.toml", PITCH_RING_TOML))
    settling = analyze(case).settling
    assert settling is not None
    (pitch,) = (m for m in settling.modes if m.name == "pitch")
    settings = SimulationSettings(
        orbits=12.0, angles_rad=(0.0, math.radians(0.5), 0.0), samples_per_orbit=200
    )
    (run,) = simulate([plan(case, settings)], settings)
    theta = run.angles_rad[1]
    tau = run.tau
    peak = (theta[1:-1] > theta[:-2]) & (theta[1:-1] >= theta[2:]) & (theta[1:-1] > 0.0)
    t, a = tau[1:-1][peak], theta[1:-1][peak]
    later = t > 2.0 * math.pi  # after the ring's own fast transient (e-fold 0.17 orbit)
    slope = np.polyfit(t[later], np.log(a[later]), 1)[0]
    assert -slope == pytest.approx(pitch.decay_over_omega, rel=2e-3)
    assert settling.slowest_e_folding_orbits >= pitch.e_folding_orbits


def test_ring_roots_by_subsystem_are_the_whole_systems_ring_roots() -> None:
    from ggstab.core.gyrostat.settling import ring_decay_by_subsystem

    rings = RingDampers([2, 1, 0], [2.0, 2.0, 1.0], [1.5, 2.5, 0.0])  # the roll ring is free
    whole = mode_decay(*system_modes(LAGRANGE, 0.0, rings)[:2]).ring
    parts = ring_decay_by_subsystem(LAGRANGE, 0.0, rings)
    assert [which for which, _ in parts] == [[1], [0]]  # pitch's ring, then the yaw ring
    together = np.sort(np.concatenate([values for _, values in parts]))
    np.testing.assert_allclose(together, np.sort(whole[np.isfinite(whole)]), rtol=1e-12)
