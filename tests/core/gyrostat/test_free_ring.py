"""A frictionless ring is not the rigid body: it spins freely (PHYSICS.md, dampers).

Checked against the nonlinear model (its complex-step Jacobian, and its integration by
scipy), against the limit c → 0⁺, and at ``check``'s and a sweep's edge.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from helpers import cli, write
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from ggstab.core.gyrostat.modes import MODE_NAMES, RING_MODE, system_modes
from ggstab.core.gyrostat.verdict import Stability, gyrostat_growth, gyrostat_stability
from ggstab.core.motion.equations import AttitudeModel, RingDampers
from ggstab.core.motion.linear import linear_system_from_moments
from ggstab.core.rigid.ratios import k_pitch, k_ratios
from ggstab.core.rigid.roots import characteristic_roots
from ggstab.exitcodes import ExitStatus

# The issue's body: the DeBra–Delp body with a 60 kg m² frictionless ring on yaw.
BODY = [150.0, 99.0, 102.0]
FREE_YAW = RingDampers([2], [60.0], [0.0])
ISSUE_TOML = (
    "[spacecraft]\ninertia_kg_m2 = [150.0, 99.0, 102.0]\n[orbit]\naltitude_km = 800.0\n"
    '[[damper]]\nkind = "ring"\naxis = "b3"\ninertia_kg_m2 = 60.0\ndamping_N_m_s = 0.0\n'
)


def _model(moments, h, dampers):
    return AttitudeModel.from_principal([moments], wheel_momentum=[h], dampers=dampers)


def _jacobian_roots(moments, h, dampers):
    """Roots of the nonlinear model's own complex-step Jacobian at the equilibrium.

    In the model's state (Euler parameters, ω/Ω, ρ): the Euler-parameter norm adds one
    exact zero root, which the comparison drops with the rings' zeros.
    """
    model = _model(moments, h, dampers)
    n = model.n_rings
    y0 = np.concatenate([[1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0], np.zeros(n)])
    jac = np.empty((7 + n, 7 + n))
    for k in range(7 + n):
        y = y0.astype(complex)
        y[k] += 1e-30j
        jac[:, k] = model.rhs(np.zeros(1), y[:, None])[:, 0].imag / 1e-30
    return np.linalg.eigvals(jac)


CASES = [
    (BODY, 0.0, ([2], [60.0], [0.0])),
    (BODY, 0.0, ([0], [40.0], [0.0])),
    ([95.0, 110.0, 20.0], 0.0, ([0, 2, 1], [30.0, 8.0, 20.0], [0.0, 0.0, 0.0])),
    ([95.0, 110.0, 20.0], 7.0, ([0, 2], [30.0, 8.0], [0.0, 2.0])),  # one free, one damped
    (BODY, -20.0, ([2, 2, 1], [20.0, 30.0, 10.0], [0.0, 5.0, 0.0])),
]


@pytest.mark.parametrize(("moments", "h", "rings"), CASES)
def test_roots_with_free_rings_are_the_nonlinear_models(moments, h, rings):
    dampers = RingDampers(rings[0], np.array(rings[1])[:, None], np.array(rings[2])[:, None])
    modes = system_modes(moments, h, dampers)
    free = int(np.sum(np.asarray(rings[2]) == 0.0))
    roots = modes.roots
    # A free ring's root is exactly zero and labelled as the ring's, not rounded.
    ring_roots = roots[modes.names == RING_MODE]
    assert np.count_nonzero(ring_roots == 0.0) >= free
    reference = _jacobian_roots(moments, h, dampers)
    big = np.abs(reference) > 1e-6
    body = roots[np.abs(roots) > 1e-6]
    assert body.size == np.count_nonzero(big)
    for r in reference[big]:
        assert np.min(np.abs(body - r)) < 1e-7 * max(1.0, abs(r))


def _growth_by_integration(moments, dampers, tau_end=30.0):
    """Growth rate of the nonlinear model's motion from a tiny start, fitted in log scale."""
    model = _model(moments, 0.0, dampers)
    n = model.n_rings
    y0 = np.concatenate([[1.0, 1e-9, 1e-9, 1e-9, 0.0, 1.0, 0.0], np.zeros(n)])
    y0[:4] /= np.linalg.norm(y0[:4])

    def f(t, y):
        return model.rhs(np.array([t]), y[:, None])[:, 0]

    tau = np.linspace(0.0, tau_end, 601)
    sol = solve_ivp(f, (0.0, tau_end), y0, t_eval=tau, method="DOP853", rtol=1e-11, atol=1e-15)
    assert sol.success
    size = np.linalg.norm(sol.y[1:4], axis=0)
    # The linear regime, after the start's transient, before the angles are large.
    window = (size > 1e-7) & (size < 1e-3)
    slope = np.polyfit(tau[window], np.log(size[window]), 1)[0]
    return slope, size


def test_the_issue_body_grows_at_its_free_ring_root_in_the_nonlinear_model():
    growth = float(gyrostat_growth(BODY, 0.0, FREE_YAW))
    assert growth == pytest.approx(0.6545, abs=1e-4)
    # Its locked (rigid) twin is stable: the rigid verdict was the wrong one.
    assert np.max(characteristic_roots(*k_ratios(*BODY), k_P=k_pitch(*BODY)).real) == 0.0
    slope, size = _growth_by_integration(BODY, FREE_YAW)
    assert slope == pytest.approx(growth, rel=0.02)
    assert size[-1] > 1e4 * size[0]  # it leaves the equilibrium


def test_the_issue_body_is_unstable_in_check(tmp_path: Path, capsys) -> None:
    path = write(tmp_path, "free.toml", ISSUE_TOML)
    r = cli(capsys, "check", path, "-f", "json")
    assert r.code == ExitStatus.UNSTABLE
    rec = json.loads(r.out)["results"][0]
    assert rec["stable"] is False and rec["stability"] == "unstable"
    assert rec["growth_over_omega"] == pytest.approx(0.6545, abs=1e-4)


# --- c = 0 is the limit c → 0⁺ -----------------------------------------------------

_moment = st.floats(10.0, 200.0)


@st.composite
def _bodies(draw):
    i1, i2, i3 = draw(_moment), draw(_moment), draw(_moment)
    if max(i1, i2, i3) >= (i1 + i2 + i3) - max(i1, i2, i3):
        i3 = 0.5 * (i1 + i2)  # keep the triangle inequality
    axis = draw(st.integers(0, 2))
    j = draw(st.floats(0.05, 0.9)) * (i1, i2, i3)[axis]
    h = draw(st.sampled_from([0.0, 0.0, draw(st.floats(-100.0, 100.0))]))
    return [i1, i2, i3], h, axis, j


@settings(max_examples=150, deadline=None)
@given(_bodies())
def test_a_frictionless_ring_is_the_limit_of_a_vanishing_damping(case):
    moments, h, axis, j = case
    free = gyrostat_growth(moments, h, RingDampers([axis], [j], [0.0]))
    tiny = gyrostat_growth(moments, h, RingDampers([axis], [j], [1e-9 * j]))
    # Roots move by O(c), or O(√c) at a repeated root: 1e-9 J moves them < 1e-4.
    assert abs(float(free) - float(tiny)) < 1e-4
    if float(free) > 1e-3:
        assert gyrostat_stability(moments, h, RingDampers([axis], [j], [1e-9 * j]))[1] == (
            Stability.UNSTABLE
        )


def test_a_free_ring_on_pitch_lowers_the_pitch_frequency_by_its_inertia():
    # Ĩ2 θ'' + 3 (I1 − I3) θ = 0: the free ring stays still in inertial space.
    modes = system_modes([95.0, 110.0, 20.0], 0.0, RingDampers([1], [50.0], [0.0]))
    pitch = modes.roots[0]
    assert pitch == pytest.approx(1j * np.sqrt(3.0 * 75.0 / 60.0), abs=1e-15)
    assert [MODE_NAMES[i] for i in modes.names] == [
        "pitch",
        "pitch",
        "roll-yaw-1",
        "roll-yaw-1",
        "roll-yaw-2",
        "roll-yaw-2",
        "ring",
    ]


def test_without_rings_and_wheel_the_roots_are_the_rigid_bodys_bit_for_bit():
    for moments in ([95.0, 110.0, 20.0], BODY, [10.0, 8.0, 9.5], [120.0, 100.0, 80.0]):
        rigid = characteristic_roots(*k_ratios(*moments), k_P=k_pitch(*moments))
        np.testing.assert_array_equal(system_modes(moments).roots, rigid)


def test_a_damping_sweep_has_no_crossing_at_vanishing_damping(tmp_path: Path) -> None:
    from ggstab.output.sweep.sweep_json import summary_record
    from ggstab.sweep.load import load_spec
    from ggstab.sweep.run import run_sweep

    write(tmp_path, "base.toml", ISSUE_TOML)
    spec = write(
        tmp_path,
        "spec.toml",
        '[sweep]\nbase = "base.toml"\nmode = "grid"\n[[sweep.parameters]]\n'
        'path = "damper[0].damping_N_m_s"\nvalues = [0.0, 1e-12, 1e-9, 1e-6]\n',
    )
    s = summary_record(run_sweep(load_spec(spec)))
    assert s["crossings"] == []
    assert s["stable_fraction"] == 0.0


@pytest.mark.parametrize("h", [1.0, -100.0, 25.0])
@pytest.mark.parametrize("moments", [[10.0, 30.0, 20.0], [1.0, 2.0, 1.0], [20.0, 30.0, 10.0]])
def test_a_flat_plate_on_the_orbit_normal_with_a_wheel_has_the_state_matrix_roots(moments, h):
    # I2 = I1 + I3 puts the plate on the plane's corner k_R = k_Y = 1, where the plane's
    # wheel conditions are 0/0: the verdict must come from the moments, and agree with
    # LAPACK's roots of the state matrix (written separately in core.motion.linear).
    lapack = float(np.max(np.linalg.eigvals(linear_system_from_moments(moments, h)).real))
    assert float(gyrostat_growth(moments, h)) == pytest.approx(lapack, abs=1e-6)
    ring = RingDampers([1], [0.5 * moments[1]], [0.0])
    assert np.isfinite(gyrostat_growth(moments, h, ring))
