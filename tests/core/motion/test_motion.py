"""The nonlinear attitude core (``ggstab.core.motion``) against independent references.

References, none of them the formula under test restated:

* rotations written here as products of elementary rotations, and scipy's
  ``Rotation`` to turn a direction cosine matrix back into Euler parameters;
* finite differences along known rotation histories (constant body rate: the
  exponential of a skew matrix);
* the oracle (``tests/oracle.py``): Euler's equations with 3-2-1 angle kinematics,
  written from first principles in SI time, its complex-step Jacobian and its Jacobi
  integral;
* trajectories integrated here with ``scipy.integrate.solve_ivp`` (not the project's
  batch integrator), Psiaki's published roots, and least-squares fits of sinusoids.

Units: our model runs in orbit-rate units (τ = Ω t, rates over Ω); the oracle runs in
seconds with any Ω. Angles are (yaw ψ, pitch θ, roll φ) in our arrays and
(φ, θ, ψ) in the oracle's state.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from oracle import (
    dcm_body_from_orbit,
    jacobian,
    linearized_eigenvalues,
    matched,
    rhs_real,
)
from oracle import jacobi_integral as oracle_jacobi
from oracle import rhs as oracle_rhs
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from ggstab.core.motion.attitude import (
    dcm_from_quaternion,
    euler321_from_quaternion,
    euler321_rates,
    principal_angle,
    quaternion_from_euler321,
)
from ggstab.core.motion.equations import (
    AttitudeModel,
    initial_state,
    jacobi_integral,
    relative_rates,
)
from ggstab.core.motion.linear import linear_system
from ggstab.simulate.linear import envelope, linear_response, modal_envelope

TWO_PI = 2.0 * math.pi
LEO_OMEGA = 0.0011  # rad/s, a LEO-like orbit rate for the oracle in seconds

# Test bodies (I1, I2, I3) on (roll, pitch, yaw): no zero and no equal pair.
PSIAKI = (95.0, 110.0, 20.0)  # Lagrange; Psiaki's published example (docs/theory.md)
LAGRANGE = [PSIAKI, (300.0, 410.0, 170.0), (200.0, 250.0, 100.0)]
DEBRA_DELP = [(150.0, 99.0, 102.0), (120.0, 98.0, 110.0)]
PITCH_UNSTABLE = (40.0, 82.0, 70.0)  # I1 < I3; roll-yaw stable
ROLL_YAW_DIVERGENT = (130.0, 115.0, 50.0)  # b0 < 0; pitch stable
ROLL_YAW_OSCILLATORY = (180.0, 76.0, 130.0)  # b1^2 < 4 b0; pitch stable
BOTH_UNSTABLE = (50.0, 120.0, 140.0)  # pitch and roll-yaw divergent
STABLE = [*LAGRANGE, *DEBRA_DELP]
BODIES = [*STABLE, PITCH_UNSTABLE, ROLL_YAW_DIVERGENT, ROLL_YAW_OSCILLATORY, BOTH_UNSTABLE]

# Tight solve_ivp tolerances for reference trajectories: DOP853 then keeps angles to
# a few 1e-12 over a few orbits (two independent models agree that closely), far below
# every comparison made with them.
RTOL = 1e-12
ATOL = 1e-13


def _ratios(moments):
    i1, i2, i3 = moments
    return (i2 - i1) / i3, (i2 - i3) / i1, (i1 - i3) / i2


def _solve(model, y0, tau):
    """States (7, K) of a one-case model at times tau, by solve_ivp (DOP853, tight)."""
    sol = solve_ivp(
        lambda t, y: model.rhs(np.array([t]), y[:, None])[:, 0],
        (tau[0], tau[-1]),
        y0,
        method="DOP853",
        rtol=RTOL,
        atol=ATOL,
        t_eval=tau,
    )
    assert sol.success
    return sol.y


# --- independent rotations ---------------------------------------------------------


def _r1(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def _r2(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def _r3(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def _dcm321(yaw, pitch, roll):
    """C_BO = R1(roll) R2(pitch) R3(yaw): frame rotations, B components from O's."""
    return _r1(roll) @ _r2(pitch) @ _r3(yaw)


def _angles_from_dcm(c):
    """3-2-1 angles (yaw, pitch, roll) read off a DCM, for |pitch| < 90°."""
    return np.array(
        [math.atan2(c[0, 1], c[0, 0]), -math.asin(c[0, 2]), math.atan2(c[1, 2], c[2, 2])]
    )


def _quaternion_from_dcm(c):
    """Euler parameters (scalar first) of C_BO, by scipy.

    scipy's matrices are active (they turn vectors), C_BO is the passive matrix of the
    same rotation: the two are transposes of each other.
    """
    x, y, z, w = Rotation.from_matrix(np.asarray(c).T).as_quat()
    return math.copysign(1.0, w) * np.array([w, x, y, z])  # q and −q: q0 >= 0 chosen


def _skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _exp_skew(v):
    """exp([v×]) by Rodrigues' formula: a rotation by |v| about v."""
    angle = float(np.linalg.norm(v))
    if angle == 0.0:
        return np.eye(3)
    k = _skew(np.asarray(v) / angle)
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


# --- strategies ----------------------------------------------------------------------

angle = st.floats(min_value=-math.radians(80.0), max_value=math.radians(80.0))
angles3 = st.tuples(angle, angle, angle)
rate = st.floats(min_value=-2.0, max_value=2.0)
rates3 = st.tuples(rate, rate, rate)
# Principal moments of a real body: I1 = b + c, I2 = a + c, I3 = a + b from the
# second moments a, b, c of its mass along the three axes (all positive), so the
# triangle inequality holds strictly and no moment is zero.
second_moment = st.floats(min_value=0.02, max_value=1.0)
physical_moments = st.builds(
    lambda a, b, c, scale: (scale * (b + c), scale * (a + c), scale * (a + b)),
    second_moment,
    second_moment,
    second_moment,
    st.floats(min_value=1e-2, max_value=1e4),
)
omega_s = st.sampled_from([1.0, LEO_OMEGA])


# --- 1. Attitude ---------------------------------------------------------------------


@given(angles=angles3)
def test_dcm_of_the_321_quaternion_is_the_product_of_elementary_rotations(angles):
    yaw, pitch, roll = angles
    q = quaternion_from_euler321(yaw, pitch, roll)
    np.testing.assert_allclose(dcm_from_quaternion(q), _dcm321(yaw, pitch, roll), atol=1e-14)
    np.testing.assert_allclose(
        dcm_from_quaternion(q), dcm_body_from_orbit(roll, pitch, yaw).real, atol=1e-14
    )
    assert math.isclose(float(np.sum(q * q)), 1.0, abs_tol=1e-15)
    # Within ±80° every half angle is within ±40°: q0 >= c^3 - s^3 > 0.
    assert q[0] > 0.0


@given(angles=st.tuples(*(st.floats(-math.pi / 2, math.pi / 2),) * 3))
def test_q0_is_non_negative_within_90_degrees(angles):
    assert quaternion_from_euler321(*angles)[0] >= -1e-16


def test_q0_can_be_negative_beyond_90_degrees():
    # Not every angle in (−π, π) gives q0 >= 0 (the bound above needs ±90°); either
    # sign is the same attitude.
    angles = np.radians([179.0, 60.0, -179.0])
    q = quaternion_from_euler321(*angles)
    assert q[0] < -0.49
    np.testing.assert_allclose(dcm_from_quaternion(q), _dcm321(*angles), atol=1e-14)


def test_single_axis_rotations_put_the_orbit_axes_where_geometry_says():
    # Yaw by +ψ about o3: b1 = cos ψ o1 + sin ψ o2, so o1 = (cos ψ, −sin ψ, 0) in B.
    psi = 0.3
    c = dcm_from_quaternion(quaternion_from_euler321(psi, 0.0, 0.0))
    np.testing.assert_allclose(c[:, 0], [math.cos(psi), -math.sin(psi), 0.0], atol=1e-15)
    # Pitch by +θ about o2: b1 = cos θ o1 − sin θ o3, so o3 = (−sin θ, 0, cos θ) in B.
    theta = -0.4
    c = dcm_from_quaternion(quaternion_from_euler321(0.0, theta, 0.0))
    np.testing.assert_allclose(c[:, 2], [-math.sin(theta), 0.0, math.cos(theta)], atol=1e-15)
    # Roll by +φ about o1: b2 = cos φ o2 + sin φ o3, so o2 = (0, cos φ, −sin φ) in B.
    phi = 0.7
    c = dcm_from_quaternion(quaternion_from_euler321(0.0, 0.0, phi))
    np.testing.assert_allclose(c[:, 1], [0.0, math.cos(phi), -math.sin(phi)], atol=1e-15)


@given(angles=angles3)
def test_angles_round_trip_through_the_quaternion(angles):
    q = quaternion_from_euler321(*angles)
    np.testing.assert_allclose(euler321_from_quaternion(q), angles, atol=1e-13)
    # And against scipy's quaternion of the independently built DCM.
    np.testing.assert_allclose(q, _quaternion_from_dcm(_dcm321(*angles)), atol=1e-14)


def test_angles_are_vectorized_over_a_batch():
    rng = np.random.default_rng(7)
    angles = rng.uniform(-1.3, 1.3, size=(3, 4, 5))
    q = quaternion_from_euler321(*angles)
    assert q.shape == (4, 4, 5)
    assert dcm_from_quaternion(q).shape == (3, 3, 4, 5)
    np.testing.assert_allclose(euler321_from_quaternion(q), angles, atol=1e-13)
    i, j = 2, 3
    np.testing.assert_allclose(
        dcm_from_quaternion(q)[:, :, i, j], _dcm321(*angles[:, i, j]), atol=1e-14
    )


@given(
    quaternion=st.tuples(*(st.floats(min_value=-1.0, max_value=1.0),) * 4),
    scale=st.floats(min_value=1e-3, max_value=1e3),
    sign=st.sampled_from([1.0, -1.0]),
)
def test_non_unit_quaternions_give_the_same_rotation(quaternion, scale, sign):
    q = np.array(quaternion)
    assume(np.linalg.norm(q) > 0.1)
    unit = q / np.linalg.norm(q)
    scaled = sign * scale * q
    c = dcm_from_quaternion(unit)
    np.testing.assert_allclose(dcm_from_quaternion(scaled), c, atol=1e-14)
    # A proper rotation, and scipy's matrix of the same quaternion (transposed).
    np.testing.assert_allclose(c @ c.T, np.eye(3), atol=1e-14)
    assert math.isclose(float(np.linalg.det(c)), 1.0, abs_tol=1e-14)
    np.testing.assert_allclose(
        c, Rotation.from_quat([*unit[1:], unit[0]]).as_matrix().T, atol=1e-14
    )
    assert math.isclose(
        float(principal_angle(scaled)), float(principal_angle(unit)), abs_tol=1e-14
    )
    assume(abs(c[0, 2]) < 0.99)  # away from gimbal lock, angles are well conditioned
    # Equal as angles: modulo 2π (yaw and roll near ±π may come out as π or −π).
    difference = euler321_from_quaternion(scaled) - euler321_from_quaternion(unit)
    np.testing.assert_allclose(np.angle(np.exp(1j * difference)), 0.0, atol=1e-12)


@given(quaternion=st.tuples(*(st.floats(min_value=-1.0, max_value=1.0),) * 4))
def test_principal_angle_is_the_rotation_angle_of_the_dcm(quaternion):
    q = np.array(quaternion)
    assume(np.linalg.norm(q) > 0.1)
    c = dcm_from_quaternion(q)
    # cos Φ = (tr C − 1)/2 and sin Φ = |vee(Cᵀ − C)|/2: the angle from the matrix alone,
    # well conditioned at every angle when taken together by atan2.
    cos_phi = (np.trace(c) - 1.0) / 2.0
    sin_phi = np.linalg.norm([c[1, 2] - c[2, 1], c[2, 0] - c[0, 2], c[0, 1] - c[1, 0]]) / 2.0
    expected = math.atan2(sin_phi, cos_phi)
    got = float(principal_angle(q))
    assert 0.0 <= got <= math.pi
    assert math.isclose(got, expected, abs_tol=1e-12)
    assert math.isclose(math.cos(got), cos_phi, abs_tol=1e-13)


def test_principal_angle_of_a_known_rotation():
    # 50° about an arbitrary axis, built with scipy's rotation vector.
    axis = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
    c = Rotation.from_rotvec(math.radians(50.0) * axis).as_matrix().T
    q = _quaternion_from_dcm(c)
    assert math.isclose(float(principal_angle(q)), math.radians(50.0), rel_tol=1e-13)
    assert math.isclose(float(principal_angle(-q)), math.radians(50.0), rel_tol=1e-13)
    # Small angles: Φ = |(φ, θ, ψ)| to first order (the angles are not the components
    # of the rotation vector, so they differ at second order).
    small = np.array([2e-4, -1e-4, 3e-4])
    phi = float(principal_angle(quaternion_from_euler321(*small)))
    assert abs(phi - float(np.linalg.norm(small))) < float(np.sum(small**2))


@given(angles=st.tuples(*(st.floats(min_value=-1.0, max_value=1.0),) * 3), w=rates3)
def test_euler321_rates_are_finite_differences_along_a_constant_rate_history(angles, w):
    # A body turning at constant ω_B/O = w (body components) has C(t) = exp(−t[w×]) C0
    # (Ċ = −[w×] C; Rodrigues' formula). Its angles, read off C(t), differenced in t,
    # are the angle rates.
    w = np.array(w)
    c0 = _dcm321(*angles)
    h = 1e-5

    def angles_at(t):
        return _angles_from_dcm(_exp_skew(-t * w) @ c0)

    fd = (angles_at(h) - angles_at(-h)) / (2.0 * h)
    # The 3-2-1 rates grow like 1/cos θ: |θ| <= 1 rad keeps them O(1).
    np.testing.assert_allclose(euler321_rates(np.array(angles), w), fd, atol=1e-8)


def test_euler321_rates_are_vectorized():
    rng = np.random.default_rng(3)
    angles = rng.uniform(-1.0, 1.0, size=(3, 6))
    w = rng.uniform(-1.0, 1.0, size=(3, 6))
    out = euler321_rates(angles, w)
    assert out.shape == (3, 6)
    for j in range(6):
        np.testing.assert_array_equal(out[:, j], euler321_rates(angles[:, j], w[:, j]))


# --- 2. Equations of motion against the oracle ---------------------------------------


def _our_state(angles, w_over_omega):
    """State (7, 1) of our model: quaternion of the angles, ω_B/N over Ω."""
    q = quaternion_from_euler321(*angles)
    return np.concatenate([q, np.asarray(w_over_omega, dtype=float)])[:, None]


def _oracle_state(angles, w_over_omega, omega):
    yaw, pitch, roll = angles
    return np.array([roll, pitch, yaw, *(omega * np.asarray(w_over_omega))])


def _angle_rates_by_chain_rule(q, q_dot, h=1e-6):
    """d(yaw, pitch, roll)/dτ from q' by central differences of the angle map."""
    return (euler321_from_quaternion(q + h * q_dot) - euler321_from_quaternion(q - h * q_dot)) / (
        2.0 * h
    )


@given(moments=physical_moments, angles=angles3, w=rates3, omega=omega_s)
def test_rhs_matches_the_oracle(moments, angles, w, omega):
    model = AttitudeModel.from_principal([moments])
    y = _our_state(angles, w)
    ours = model.rhs(np.zeros(1), y)[:, 0]
    # Oracle in seconds: d/dt = Ω d/dτ, ω = Ω (ω/Ω), so ω' (rad/s²) = Ω² (ω/Ω)'.
    ref = oracle_rhs(_oracle_state(angles, w, omega), moments, omega).real
    np.testing.assert_allclose(ours[4:], ref[3:] / omega**2, rtol=1e-11, atol=1e-11)
    yaw_rate, pitch_rate, roll_rate = ref[2] / omega, ref[1] / omega, ref[0] / omega
    np.testing.assert_allclose(
        _angle_rates_by_chain_rule(y[:4, 0], ours[:4]),
        [yaw_rate, pitch_rate, roll_rate],
        rtol=1e-7,
        atol=1e-7,
    )
    # The quaternion derivative is orthogonal to q: unit length is kept.
    assert abs(float(ours[:4] @ y[:4, 0])) < 1e-14


@given(moments=physical_moments, angles=angles3, w=rates3, scale=st.floats(0.1, 10.0))
def test_rhs_of_a_non_unit_quaternion(moments, angles, w, scale):
    # The attitude is the quaternion's direction: ω' is unchanged and q' scales with q.
    model = AttitudeModel.from_principal([moments])
    y = _our_state(angles, w)
    scaled = y.copy()
    scaled[:4] *= scale
    f, g = model.rhs(np.zeros(1), y), model.rhs(np.zeros(1), scaled)
    np.testing.assert_allclose(g[4:], f[4:], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(g[:4], scale * f[:4], rtol=1e-12, atol=1e-12 * scale)


@pytest.mark.parametrize("omega", [1.0, LEO_OMEGA])
@pytest.mark.parametrize("moments", [PSIAKI, DEBRA_DELP[1], ROLL_YAW_DIVERGENT])
def test_trajectory_matches_the_oracle_trajectory(moments, omega):
    # The oracle integrated in seconds and our model in τ = Ω t, from 20° with rates
    # 0.1-0.3 Ω, over two orbits: the same attitude at the same instants.
    angles, w = np.array([0.3, -0.25, 0.35]), np.array([0.2, 1.1, -0.3])
    tau = np.linspace(0.0, 2 * TWO_PI, 41)
    sol = solve_ivp(
        lambda _, x: rhs_real(x, moments, omega),
        (0.0, tau[-1] / omega),
        _oracle_state(angles, w, omega),
        method="DOP853",
        rtol=RTOL,
        atol=ATOL * omega,
        t_eval=tau / omega,
    )
    assert sol.success
    y = _solve(AttitudeModel.from_principal([moments]), _our_state(angles, w)[:, 0], tau)
    ours = euler321_from_quaternion(y[:4])
    np.testing.assert_allclose(ours, sol.y[[2, 1, 0]], atol=1e-10)
    np.testing.assert_allclose(y[4:], sol.y[3:] / omega, atol=1e-10)
    assert np.max(np.abs(ours - ours[:, :1])) > 0.1  # it moved


def test_rhs_is_vectorized_over_the_batch():
    # A batch gives each column what the column alone gives, whatever its neighbours.
    rng = np.random.default_rng(11)
    moments = np.array(BODIES)
    model = AttitudeModel.from_principal(moments)
    y = initial_state(
        rng.uniform(-1.0, 1.0, (3, len(BODIES))), rng.uniform(-1, 1, (3, len(BODIES)))
    )
    f = model.rhs(np.zeros(len(BODIES)), y)
    assert f.shape == (7, len(BODIES))
    for b in range(len(BODIES)):
        np.testing.assert_array_equal(f[:, b], model.subset([b]).rhs(np.zeros(1), y[:, [b]])[:, 0])


def test_initial_state_and_relative_rates_are_inverse():
    rng = np.random.default_rng(5)
    angles = rng.uniform(-1.2, 1.2, (3, 8))
    rates = rng.uniform(-2.0, 2.0, (3, 8))
    y = initial_state(angles, rates)
    np.testing.assert_allclose(relative_rates(y), rates, atol=1e-15)
    for b in range(8):
        # ω_B/N = ω_B/O + Ω o2, o2 the second column of the independently built DCM.
        np.testing.assert_allclose(
            y[4:, b], rates[:, b] + _dcm321(*angles[:, b])[:, 1], atol=1e-15
        )


# --- 3. Full tensors -----------------------------------------------------------------

# The principal frame P sits at this rotation from the body frame B: R = C_BP.
MISALIGNMENT = np.radians([25.0, -35.0, 50.0])  # 3-2-1 angles of P relative to B
R_BP = _dcm321(*MISALIGNMENT).T  # C_BP = C_PB^T


def _full_start(angles_p, w_p):
    """The same physical state seen from B: C_BO = C_BP C_PO, ω_B = C_BP ω_P."""
    c_bo = R_BP @ _dcm321(*angles_p)
    return np.concatenate([_quaternion_from_dcm(c_bo), R_BP @ np.asarray(w_p)])


@given(moments=physical_moments, angles=angles3, w=rates3)
def test_full_tensor_rhs_is_the_rotated_diagonal_rhs(moments, angles, w):
    diagonal = AttitudeModel.from_principal([moments])
    full = AttitudeModel((R_BP @ np.diag(moments) @ R_BP.T)[:, :, None])
    f_p = diagonal.rhs(np.zeros(1), _our_state(angles, w))[:, 0]
    y_b = _full_start(angles, w)
    f_b = full.rhs(np.zeros(1), y_b[:, None])[:, 0]
    np.testing.assert_allclose(f_b[4:], R_BP @ f_p[4:], rtol=1e-9, atol=1e-9)
    # C_BO' = C_BP C_PO': differentiate each DCM along its quaternion derivative.
    h = 1e-6
    q_p = _our_state(angles, w)[:4, 0]
    dc_p = (dcm_from_quaternion(q_p + h * f_p[:4]) - dcm_from_quaternion(q_p - h * f_p[:4])) / (
        2 * h
    )
    dc_b = (
        dcm_from_quaternion(y_b[:4] + h * f_b[:4]) - dcm_from_quaternion(y_b[:4] - h * f_b[:4])
    ) / (2 * h)
    np.testing.assert_allclose(dc_b, R_BP @ dc_p, atol=1e-7)


def test_full_tensor_body_moves_like_its_principal_body():
    # A DeBra-Delp body 8° off its equilibrium with small rates, over two orbits: the
    # orbit-frame attitude of the principal frame is the same whichever frame the
    # tensor is given in.
    moments = DEBRA_DELP[0]
    angles_p = np.radians([8.0, -5.0, 6.0])
    w_p = np.array([0.05, 1.02, -0.03])  # ω_B/N over Ω, principal components
    tau = np.linspace(0.0, 2 * TWO_PI, 41)
    y_p = _solve(AttitudeModel.from_principal([moments]), _our_state(angles_p, w_p)[:, 0], tau)
    full = AttitudeModel((R_BP @ np.diag(moments) @ R_BP.T)[:, :, None])
    y_b = _solve(full, _full_start(angles_p, w_p), tau)
    c_po = dcm_from_quaternion(y_p[:4])  # (3, 3, K)
    c_bo = dcm_from_quaternion(y_b[:4])
    np.testing.assert_allclose(np.einsum("ji,jkn->ikn", R_BP, c_bo), c_po, atol=1e-10)
    np.testing.assert_allclose(R_BP.T @ y_b[4:], y_p[4:], atol=1e-10)
    # The motion is not trivial: it swings beyond its start (12.8° from 11.4°).
    assert np.max(principal_angle(y_p[:4])) > math.radians(12.0)


def test_full_tensor_equilibrium_is_the_principal_attitude():
    # With a full tensor, the equilibrium has the principal axes on the orbit axes:
    # C_BO = C_BP, ω_B/N = Ω o2 in B components.
    full = AttitudeModel((R_BP @ np.diag(PSIAKI) @ R_BP.T)[:, :, None])
    y = np.concatenate([_quaternion_from_dcm(R_BP), R_BP[:, 1]])[:, None]
    np.testing.assert_allclose(full.rhs(np.zeros(1), y), 0.0, atol=1e-13)


# --- 4. Linear system ----------------------------------------------------------------


def _oracle_in_linear_state(moments, omega):
    """The oracle's Jacobian in our linear state (ψ, θ, φ, ψ', θ', φ'), τ units.

    At the equilibrium the 3-2-1 angle rates are the components (r, q, p) of ω_B/O, and
    to first order δω_B/O = δω − Ω δ(C_BO e2); the derivative of C_BO e2 by the
    angles comes from the oracle's DCM by complex step.
    """
    j = jacobian(moments, omega)
    dn = np.empty((3, 3))  # d(C_BO e2)/d(φ, θ, ψ)
    for k in range(3):
        a = np.zeros(3, dtype=complex)
        a[k] = 1e-30j
        dn[:, k] = dcm_body_from_orbit(*a)[:, 1].imag / 1e-30
    t = np.zeros((6, 6))
    for row, oracle_angle in enumerate((2, 1, 0)):  # ψ, θ, φ
        t[row, oracle_angle] = 1.0
    for row, component in zip((3, 4, 5), (2, 1, 0), strict=True):  # ψ' = r, θ' = q, φ' = p
        t[row, 3 + component] = 1.0 / omega  # rates over Ω
        t[row, :3] = -dn[component]
    # Cross-check of the transformation: the oracle's own kinematics, linearized,
    # say the same (its rows for φ', θ', ψ' in τ units).
    np.testing.assert_allclose(t[3:], j[[2, 1, 0]] / omega, atol=1e-12 / omega)
    return t, t @ j @ np.linalg.inv(t) / omega


@pytest.mark.parametrize("omega", [1.0, LEO_OMEGA])
@pytest.mark.parametrize("moments", BODIES)
def test_linear_system_is_the_oracle_jacobian_entry_by_entry(moments, omega):
    _, expected = _oracle_in_linear_state(moments, omega)
    np.testing.assert_allclose(linear_system(*_ratios(moments)), expected, atol=1e-10)


@pytest.mark.parametrize("moments", BODIES)
def test_linear_modes_are_the_oracle_modes(moments):
    # Every eigenpair (λ, v) of the oracle maps to one of ours: A (T v) = (λ/Ω) T v.
    t, _ = _oracle_in_linear_state(moments, 1.0)
    values, vectors = np.linalg.eig(jacobian(moments, 1.0))
    a = linear_system(*_ratios(moments))
    for lam, v in zip(values, vectors.T, strict=True):
        u = t @ v
        np.testing.assert_allclose(a @ u, lam * u, atol=1e-12 * np.linalg.norm(u))


def test_coupling_signs_are_seen_that_eigenvalues_hide():
    # Flipping both gyroscopic couplings keeps the characteristic polynomial (only their
    # product enters), so eigenvalues alone cannot tell; the entry-wise comparison can.
    a = linear_system(*_ratios(PSIAKI))
    flipped = a.copy()
    flipped[3, 5], flipped[5, 3] = -a[3, 5], -a[5, 3]
    ev = np.linalg.eigvals(a)
    np.testing.assert_allclose(matched(ev, np.linalg.eigvals(flipped)), ev, atol=1e-12)
    _, expected = _oracle_in_linear_state(PSIAKI, 1.0)
    assert np.max(np.abs(flipped - expected)) > 0.1
    assert np.max(np.abs(a - expected)) < 1e-12


@pytest.mark.parametrize("omega", [1.0, LEO_OMEGA])
@pytest.mark.parametrize("moments", BODIES)
def test_linear_eigenvalues_match_the_oracle(moments, omega):
    expected = linearized_eigenvalues(moments, omega) / omega
    got = matched(expected, np.linalg.eigvals(linear_system(*_ratios(moments))))
    np.testing.assert_allclose(got, expected, rtol=1e-10, atol=1e-10)


@given(moments=physical_moments)
def test_linear_eigenvalues_match_the_oracle_for_any_body(moments):
    expected = linearized_eigenvalues(moments, 1.0)
    # Repeated roots are ill-conditioned (errors ~ sqrt(eps)); compare separated ones.
    gaps = np.abs(expected[:, None] - expected[None, :]) + np.eye(6)
    assume(gaps.min() > 1e-3)
    got = matched(expected, np.linalg.eigvals(linear_system(*_ratios(moments))))
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9)


@given(moments=physical_moments)
def test_linear_system_is_the_oracle_jacobian_for_any_body(moments):
    _, expected = _oracle_in_linear_state(moments, 1.0)
    np.testing.assert_allclose(linear_system(*_ratios(moments)), expected, atol=1e-12)


def test_psiaki_published_roots():
    omega = 0.001
    published = np.array([0.000864158930789, 0.001430193883868, 0.001950861584348], dtype=complex)
    expected = np.concatenate([1j * published, -1j * published])
    a = linear_system(*_ratios(PSIAKI))
    values, vectors = np.linalg.eig(a)
    got = matched(expected, values * omega)
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-18)
    # The 0.00143 pair is the pitch mode: its eigenvectors live in (θ, θ') alone.
    for lam, v in zip(values, vectors.T, strict=True):
        pitch = np.linalg.norm(v[[1, 4]]) / np.linalg.norm(v)
        is_pitch = math.isclose(abs(lam.imag) * omega, 0.001430193883868, rel_tol=1e-9)
        assert math.isclose(pitch, 1.0 if is_pitch else 0.0, abs_tol=1e-12)


@pytest.mark.parametrize(
    "moments",
    [PSIAKI, DEBRA_DELP[0], PITCH_UNSTABLE, ROLL_YAW_OSCILLATORY, (1.0, 1.0, 1.0)],
    ids=["lagrange", "debra-delp", "pitch-unstable", "roll-yaw-oscillatory", "sphere"],
)
def test_linear_response_is_the_solution_of_the_linear_system(moments):
    # Against solve_ivp on x' = A x (the sphere is critical: zero roots, drift).
    a = linear_system(*_ratios(moments))
    x0 = np.array([0.01, -0.02, 0.015, 0.003, 0.01, -0.004])
    tau = np.linspace(0.0, 2 * TWO_PI, 33)
    got = linear_response(a[None], x0[:, None], tau[:, None])[:, :, 0]
    sol = solve_ivp(
        lambda t, x: a @ x, (0, tau[-1]), x0, method="DOP853", rtol=1e-12, atol=1e-15, t_eval=tau
    )
    scale = np.max(np.abs(sol.y))
    np.testing.assert_allclose(got, sol.y.T, rtol=0, atol=1e-10 * scale)


# --- 5. Small amplitude --------------------------------------------------------------


def _nonlinear_angles(moments, angles, rates_bo, tau):
    model = AttitudeModel.from_principal([moments])
    y0 = initial_state(np.asarray(angles)[:, None], np.asarray(rates_bo)[:, None])[:, 0]
    y = _solve(model, y0, tau)
    return euler321_from_quaternion(y[:4]), y


def _linear_angles(moments, angles, rates_bo, tau):
    a = linear_system(*_ratios(moments))[None]
    x0 = np.concatenate([angles, euler321_rates(angles, rates_bo)])[:, None]
    return linear_response(a, x0, tau[:, None])[:, :3, 0].T


@pytest.mark.parametrize("moments", [PSIAKI, LAGRANGE[1], DEBRA_DELP[0]])
def test_small_motion_is_linear_to_second_order(moments):
    # From 0.01° (and 0.02°) with rates of the same order over three orbits: the
    # nonlinear angles differ from linear theory by O(a²) (a relative error O(a)), so
    # doubling the start quadruples the difference.
    tau = np.linspace(0.0, 3 * TWO_PI, 151)
    errors = []
    for amplitude in (math.radians(0.01), math.radians(0.02)):
        angles = amplitude * np.array([1.0, -0.7, 0.5])
        rates = amplitude * np.array([0.3, 0.2, -0.4])
        nonlinear, _ = _nonlinear_angles(moments, angles, rates, tau)
        linear = _linear_angles(moments, angles, rates, tau)
        assert np.max(np.abs(linear)) > amplitude  # the motion is not trivially small
        errors.append(np.max(np.abs(nonlinear - linear)))
        assert errors[-1] < 30.0 * amplitude**2
    assert 3.9 < errors[1] / errors[0] < 4.1


def _fitted_amplitudes(signal, tau, frequencies):
    """Amplitudes of sinusoids at the given frequencies fitted to a signal (lstsq)."""
    basis = np.concatenate(
        [np.cos(np.outer(tau, frequencies)), np.sin(np.outer(tau, frequencies))], axis=1
    )
    coef, *_ = np.linalg.lstsq(basis, signal, rcond=None)
    n = len(frequencies)
    return np.hypot(coef[:n], coef[n:])


@pytest.mark.parametrize("moments", [PSIAKI, DEBRA_DELP[0], DEBRA_DELP[1]])
def test_modal_envelope_of_a_stable_body(moments):
    a = linear_system(*_ratios(moments))
    x0 = np.array([0.01, 0.008, -0.006, 0.004, -0.002, 0.005])
    env = modal_envelope(a[None], x0[:, None])[:, 0]
    # The envelope is the sum of the amplitudes of the modes in each angle: fit
    # sinusoids at the oracle's frequencies to a linear run (solve_ivp) and add them.
    frequencies = np.unique(np.round(np.abs(linearized_eigenvalues(moments, 1.0).imag), 12))
    assert len(frequencies) == 3
    tau = np.linspace(0.0, 20 * TWO_PI, 2001)
    sol = solve_ivp(
        lambda t, x: a @ x, (0, tau[-1]), x0, method="DOP853", rtol=1e-12, atol=1e-15, t_eval=tau
    )
    for j in range(3):
        np.testing.assert_allclose(
            env[j], _fitted_amplitudes(sol.y[j], tau, frequencies).sum(), rtol=1e-7
        )
    # It bounds the linear motion at all times and is approached over a long run
    # (incommensurate modes come into phase).
    long_tau = np.linspace(0.0, 400 * TWO_PI, 400 * 64 + 1)
    response = linear_response(a[None], x0[:, None], long_tau[:, None])[:, :3, 0]
    peak = np.max(np.abs(response), axis=0)
    assert np.all(peak <= env * (1.0 + 1e-9))
    assert np.all(peak >= 0.97 * env)
    # The envelope is a property of the start and the body, not of the batch.
    batch = modal_envelope(np.stack([linear_system(*_ratios(PSIAKI)), a]), np.stack([x0, x0], 1))
    np.testing.assert_array_equal(batch[:, 1], env)


def test_envelope_at_a_critical_point_is_the_run_maximum():
    # A sphere (k = 0) is critical: pitch has a double zero root (it drifts, θ = θ'0 τ)
    # and roll-yaw a zero pair. Its envelope is the run's largest angle, drift
    # included; a regular case in the same batch keeps its modal envelope.
    a = np.stack([linear_system(0.0, 0.0, 0.0), linear_system(*_ratios(PSIAKI))])
    x0 = np.array([[0.01, 0.0, 0.0, 0.002, 0.001, 0.0]] * 2).T
    tau = np.repeat(np.linspace(0.0, 10.0, 101)[:, None], 2, axis=1)
    response = linear_response(a, x0, tau)
    env = envelope(a, x0, response, np.array([True, False]))
    np.testing.assert_allclose(response[:, 1, 0], 0.001 * tau[:, 0], atol=1e-15)
    np.testing.assert_array_equal(env[:, 0], np.max(np.abs(response[:, :3, 0]), axis=0))
    assert env[1, 0] == pytest.approx(0.01, abs=1e-15)
    np.testing.assert_array_equal(env[:, 1], modal_envelope(a[1:], x0[:, 1:])[:, 0])


@pytest.mark.parametrize(
    ("moments", "start"),
    [
        (PITCH_UNSTABLE, (0.0, 1.0, 0.0)),  # pitch: one growing root
        (ROLL_YAW_DIVERGENT, (1.0, 0.0, -0.6)),  # roll-yaw: one growing root
    ],
    ids=["pitch", "roll-yaw-divergent"],
)
def test_small_unstable_motion_grows_at_the_largest_real_root(moments, start):
    growth = float(linearized_eigenvalues(moments, 1.0).real.max())
    a0 = 1e-8
    # Fit ln Φ after the other modes have faded (e^{−8}) and before Φ reaches 1e-3.
    t1, t2 = 8.0 / growth, math.log(1e-3 / a0) / growth
    tau = np.linspace(t1, t2, 60)
    _, y = _nonlinear_angles(moments, a0 * np.array(start), np.zeros(3), np.r_[0.0, tau])
    rotation = principal_angle(y[:4, 1:])
    slope = np.polyfit(tau, np.log(rotation), 1)[0]
    assert math.isclose(slope, growth, rel_tol=2e-3)


# --- 6. Conservation and symmetry ----------------------------------------------------


def _oracle_to_ours(x, omega):
    """Our state of an oracle state: scipy's quaternion of the oracle's DCM, ω over Ω."""
    q = _quaternion_from_dcm(dcm_body_from_orbit(*x[:3]).real)
    return np.concatenate([q, x[3:] / omega])


@pytest.mark.parametrize("omega", [1.0, LEO_OMEGA])
@pytest.mark.parametrize("moments", [PSIAKI, DEBRA_DELP[0], ROLL_YAW_OSCILLATORY])
def test_jacobi_integral_is_conserved_along_the_oracle_trajectory(moments, omega):
    # 20° off with rates 0.2 Ω for two orbits: the oracle alone moves the state.
    x0 = np.array([0.35, -0.25, 0.3, 0.2 * omega, 1.1 * omega, -0.15 * omega])
    t = np.linspace(0.0, 2 * TWO_PI / omega, 81)
    sol = solve_ivp(
        lambda _, x: rhs_real(x, moments, omega),
        (0.0, t[-1]),
        x0,
        method="DOP853",
        rtol=RTOL,
        atol=1e-13 * omega,
        t_eval=t,
    )
    assert sol.success
    states = np.array([_oracle_to_ours(x, omega) for x in sol.y.T]).T  # (7, K)
    e = jacobi_integral(np.diag(moments), states)
    np.testing.assert_allclose(e, e[0], atol=1e-9 * max(moments))
    # Its value is the oracle's integral in units of Ω²: the same quantity.
    ref = np.array([oracle_jacobi(x, moments, omega) for x in sol.y.T])
    np.testing.assert_allclose(omega**2 * e, ref, rtol=1e-11, atol=1e-12 * omega**2)
    # And the motion exchanges energy between its terms: a wrong weight would show.
    kinetic = 0.5 * np.einsum(
        "ik,i,ik->k", relative_rates(states), moments, relative_rates(states)
    )
    assert np.ptp(kinetic) > 1e-3 * max(moments)


@pytest.mark.parametrize("full", [False, True], ids=["principal", "full-tensor"])
def test_jacobi_integral_is_conserved_along_our_trajectory(full):
    moments = ROLL_YAW_OSCILLATORY  # unstable: the motion wanders far from equilibrium
    tensor = R_BP @ np.diag(moments) @ R_BP.T if full else np.diag(moments)
    model = AttitudeModel(tensor[:, :, None])
    angles, w = np.radians([15.0, 10.0, -12.0]), np.array([0.1, 0.9, -0.2])
    y0 = _full_start(angles, w) if full else _our_state(angles, w)[:, 0]
    tau = np.linspace(0.0, 2 * TWO_PI, 41)
    y = _solve(model, y0, tau)
    e = jacobi_integral(tensor, y)
    np.testing.assert_allclose(e, e[0], atol=1e-9 * max(moments))
    assert np.max(principal_angle(y[:4])) > math.radians(45.0)
    # Batch form: a (3, 3, B) tensor with states (7, K, B).
    stacked = jacobi_integral(tensor[:, :, None], y[:, :, None])[:, 0]
    np.testing.assert_allclose(stacked, e, rtol=1e-15)


@pytest.mark.parametrize("moments", [PSIAKI, PITCH_UNSTABLE, DEBRA_DELP[0]])
def test_pure_pitch_stays_planar(moments):
    # Pitch 30° and a pitch rate: roll and yaw have no torque and no coupling.
    tau = np.linspace(0.0, 2 * TWO_PI, 41)
    angles, y = _nonlinear_angles(moments, [0.0, math.radians(30.0), 0.0], [0.0, 0.4, 0.0], tau)
    # q1, q3, ω1, ω3 are exact zeros: every term of their derivatives is.
    np.testing.assert_array_equal(y[[1, 3, 4, 6]], 0.0)
    # Yaw and roll are 0, or both π once a tumbling pitch passes 90° (the 3-2-1 set
    # keeps pitch within ±90°): the same planar attitude.
    assert np.max(np.abs(np.sin(angles[[0, 2]]))) <= 1e-15
    np.testing.assert_array_equal(np.abs(angles[0]), np.abs(angles[2]))
    assert np.max(np.abs(angles[1])) > math.radians(30.0)


@given(moments=physical_moments)
def test_equilibrium_is_an_exact_fixed_point(moments):
    model = AttitudeModel.from_principal([moments])
    y = initial_state(np.zeros((3, 1)), np.zeros((3, 1)))
    np.testing.assert_array_equal(y[:, 0], [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0])
    f = model.rhs(np.zeros(1), y)
    np.testing.assert_array_equal(f, np.zeros((7, 1)))
    assert float(jacobi_integral(model.inertia, y)[0]) == 1.5 * moments[2] - 0.5 * moments[1]
