"""The stiffness per axis, against models that are not its formula (PHYSICS.md, stiffness).

- the static error under a small constant body torque, found by a root-finder of the
  full nonlinear equilibrium (gravity-gradient torque 3Ω² r̂ × (I r̂), the orbit-frame
  gyroscopic term ω × H with the wheel's and a free ring's momentum) written here;
- the Hessian of the Jacobi integral (the project's conservation check of the
  simulator) at the equilibrium, by finite differences;
- a 2 m boom CubeSat: yaw stiffness of order 1e-8 N m/rad (the issue's number).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ggstab.core.motion.attitude import quaternion_from_euler321
from ggstab.core.motion.equations import RingDampers, jacobi_integral
from ggstab.core.rigid.classifier import CRITICAL_ATOL
from ggstab.core.stiffness import gravity_gradient_stiffness, neutral_axes, torque_for_error

OMEGA = 1.1e-3  # rad/s, a low Earth orbit


def _rot(axis: int, angle: float) -> np.ndarray:
    """The passive rotation about a body axis (frame B from O), as [BO] composes them."""
    c, s = math.cos(angle), math.sin(angle)
    m = np.eye(3)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m[i, i] = m[j, j] = c
    m[i, j], m[j, i] = s, -s
    return m


def _dcm(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """[BO] = R1(roll) R2(pitch) R3(yaw) (PHYSICS.md, frames)."""
    return _rot(0, roll) @ _rot(1, pitch) @ _rot(2, yaw)


def _residual(angles, moments, torque, h, ring_axis, ring_j):
    """Net body torque (N m) on a body at rest in the orbit frame at ``angles``.

    At relative rest ω = Ω n̂ is constant in the body, so Euler's equation is
    0 = −ω × H + 3Ω² r̂ × (I r̂) + τ, with H = I ω + h b2 (the wheel, fixed in the
    body) + J ρ a for a free ring whose absolute axial rate stays 0: ρ = −a·ω.
    """
    inertia = np.diag(moments)
    c = _dcm(*angles)
    n_hat, r_hat = c[:, 1], c[:, 2]
    w = OMEGA * n_hat
    momentum = inertia @ w + h * np.array([0.0, 1.0, 0.0])
    if ring_j:
        a = np.eye(3)[ring_axis]
        momentum = momentum - ring_j * (a @ w) * a
    gravity = 3.0 * OMEGA**2 * np.cross(r_hat, inertia @ r_hat)
    return -np.cross(w, momentum) + gravity + torque


def _static_error(moments, torque, h=0.0, ring_axis=0, ring_j=0.0):
    """Newton's method with a finite-difference Jacobian, from the equilibrium."""
    x = np.zeros(3)
    for _ in range(30):
        f = _residual(x, moments, torque, h, ring_axis, ring_j)
        jac = np.empty((3, 3))
        for k in range(3):
            dx = np.zeros(3)
            dx[k] = 1e-7
            jac[:, k] = (_residual(x + dx, moments, torque, h, ring_axis, ring_j) - f) / 1e-7
        step = np.linalg.solve(jac, -f)
        x = x + step
        if np.max(np.abs(step)) < 1e-15:
            break
    return x  # (roll, pitch, yaw)


BODIES = [
    ([95.0, 110.0, 20.0], 0.0),  # Psiaki's Lagrange body
    ([0.6154, 0.6487, 0.0867], 0.0),  # the boom CubeSat of configs/cubesat-boom.toml
    ([150.0, 99.0, 102.0], 0.1),  # DeBra–Delp with a stiffening wheel
    ([95.0, 110.0, 20.0], -2e-3),
]


@pytest.mark.parametrize(("moments", "h"), BODIES)
@pytest.mark.parametrize("axis", [0, 1, 2])
def test_against_the_static_error_of_the_nonlinear_equilibrium(moments, h, axis) -> None:
    k = gravity_gradient_stiffness(moments, OMEGA, h).stacked()
    if k[axis] <= 0.0:
        pytest.skip("no static equilibrium about an unstiff axis")
    # A torque giving about 1e-4 rad: small, so second-order terms are 1e-4 relative.
    torque = np.zeros(3)
    torque[axis] = 1e-4 * k[axis]
    error = _static_error(moments, torque, h)
    assert error[axis] == pytest.approx(torque[axis] / k[axis], rel=1e-3)
    others = [i for i in range(3) if i != axis]
    assert np.all(np.abs(error[others]) < 1e-3 * abs(error[axis]))  # decoupled in statics


@pytest.mark.parametrize(("ring_axis", "stiffened"), [(2, 0), (0, 2)])
def test_a_free_ring_adds_its_inertia_to_the_other_axis_stiffness(ring_axis, stiffened) -> None:
    moments, j = [95.0, 110.0, 20.0], 5.0
    free = np.zeros(3)
    free[ring_axis] = j
    k = gravity_gradient_stiffness(moments, OMEGA, 0.0, free).stacked()
    rigid = gravity_gradient_stiffness(moments, OMEGA).stacked()
    assert k[stiffened] - rigid[stiffened] == pytest.approx(j * OMEGA**2)
    torque = np.zeros(3)
    torque[stiffened] = 1e-4 * k[stiffened]
    error = _static_error(moments, torque, 0.0, ring_axis, j)
    assert error[stiffened] == pytest.approx(1e-4, rel=1e-3)


def _jacobi(angles, moments, h, ring_axis=None, ring_j=0.0):
    """The Jacobi integral at rest relative to the orbit frame (over Ω²)."""
    roll, pitch, yaw = angles
    q = quaternion_from_euler321(yaw, pitch, roll)
    c = _dcm(roll, pitch, yaw)
    y = np.concatenate([q, c[:, 1]])  # ω_B/N = Ω n̂: at rest in the orbit frame
    dampers = None
    if ring_axis is not None:  # a free ring at zero absolute rate: ρ = −a·n̂
        y = np.concatenate([y, [-c[ring_axis, 1]]])
        dampers = RingDampers([ring_axis], [ring_j], [0.0])
    e = jacobi_integral(np.diag(moments), y, wheel_momentum=h / OMEGA, dampers=dampers)
    return float(np.asarray(e).reshape(-1)[0])


@pytest.mark.parametrize(("moments", "h"), BODIES)
def test_against_the_hessian_of_the_jacobi_integral(moments, h) -> None:
    step = 1e-4
    hessian = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            e_i, e_j = np.eye(3)[i] * step, np.eye(3)[j] * step
            hessian[i, j] = (
                _jacobi(e_i + e_j, moments, h)
                - _jacobi(e_i - e_j, moments, h)
                - _jacobi(-e_i + e_j, moments, h)
                + _jacobi(-e_i - e_j, moments, h)
            ) / (4 * step * step)
    k = gravity_gradient_stiffness(moments, 1.0, h / OMEGA).stacked()
    scale = max(abs(x) for x in moments)
    np.testing.assert_allclose(np.diag(hessian), k, atol=1e-6 * scale)
    assert np.max(np.abs(hessian - np.diag(np.diag(hessian)))) < 1e-6 * scale


def test_a_free_ring_in_the_jacobi_integral() -> None:
    moments, j = [95.0, 110.0, 20.0], 5.0
    step = 1e-4
    for ring_axis, stiffened in ((2, 0), (0, 2)):
        e = np.eye(3)[stiffened] * step
        second = (
            _jacobi(e, moments, 0.0, ring_axis, j)
            - 2 * _jacobi(np.zeros(3), moments, 0.0, ring_axis, j)
            + _jacobi(-e, moments, 0.0, ring_axis, j)
        ) / step**2
        free = np.zeros(3)
        free[ring_axis] = j
        k = gravity_gradient_stiffness(moments, 1.0, 0.0, free).stacked()
        assert second == pytest.approx(k[stiffened], rel=1e-5)


def test_the_boom_cubesat_yaw_is_about_1e_8_N_m_per_rad() -> None:
    # configs/cubesat-boom.toml's moments at 550 km (Ω = 1.0948e-3 rad/s).
    k = gravity_gradient_stiffness([0.6154, 0.6487, 0.08667], 1.09482e-3)
    assert 1e-8 < float(k.yaw) < 1e-7
    assert float(k.roll) > 50 * float(k.yaw)


def test_torque_for_one_degree_is_stiffness_times_one_degree() -> None:
    assert float(torque_for_error(2.0)) == pytest.approx(2.0 * math.pi / 180.0)
    # Against the root-finder: the torque for 1° gives 1° (to second order, 1e-2 rel).
    moments = [95.0, 110.0, 20.0]
    k = gravity_gradient_stiffness(moments, OMEGA).stacked()
    error = _static_error(moments, np.array([0.0, 0.0, float(torque_for_error(k[2]))]))
    assert math.degrees(error[2]) == pytest.approx(1.0, rel=1e-3)


@pytest.mark.parametrize(
    ("moments", "h", "neutral"),
    [
        ([100.0, 100.0, 40.0], 0.0, [False, False, True]),  # axisymmetric: yaw
        ([100.0, 120.0, 100.0], 0.0, [False, True, False]),  # I1 = I3: pitch
        ([100.0, 40.0, 40.0], 0.0, [True, False, False]),  # I2 = I3: roll
        ([150.0, 99.0, 102.0], 51.0, [False, False, True]),  # the wheel cancels yaw
        ([100.0, 100.0, 100.0], 0.0, [True, True, True]),  # a sphere
        ([95.0, 110.0, 20.0], 0.0, [False, False, False]),
    ],
)
def test_neutral_axes_are_the_zero_stiffnesses(moments, h, neutral) -> None:
    k = gravity_gradient_stiffness(moments, 1.0, h)
    assert neutral_axes(k, moments, CRITICAL_ATOL).tolist() == neutral


@settings(max_examples=60, deadline=None)
@given(st.floats(1.0, 100.0), st.floats(1.0, 100.0), st.floats(1.0, 100.0), st.floats(-50.0, 50.0))
def test_stiffness_broadcasts_and_scales_with_omega_squared(a, b, c, h) -> None:
    moments = np.array([[b + c, a + c, a + b], [a + b, b + c, a + c]])
    one = gravity_gradient_stiffness(moments, 1.0, h).stacked()
    si = gravity_gradient_stiffness(moments, OMEGA, h * OMEGA).stacked()
    np.testing.assert_allclose(si, one * OMEGA**2, rtol=1e-12, atol=1e-30)
    for row in range(2):
        alone = gravity_gradient_stiffness(moments[row], 1.0, h).stacked()
        np.testing.assert_array_equal(one[row], alone)
