"""A pitch wheel and ring dampers (the physics core) against independent references.

References, none of them the formula under test restated:

* the complex-step Jacobian of :meth:`AttitudeModel.rhs` (the nonlinear model) at the
  equilibrium, carried into the linear state by central differences of the tested
  rotation functions (3-2-1 angles, quaternions, angle rates);
* the roll–yaw equations in the physics form ``M q'' + (G + D) q' + K q = 0`` written
  out here from the issue, and their quadratic pencil's roots;
* trajectories integrated with ``scipy.integrate.solve_ivp`` and the Jacobi integral's
  derivative along the rhs by central differences.

Units: orbit-rate units (τ = Ω t); wheel momentum h/Ω, damping c/Ω and ring spins ρ/Ω.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from oracle import matched
from scipy.integrate import solve_ivp

from ggstab.core.motion.attitude import (
    dcm_from_quaternion,
    euler321_from_quaternion,
    euler321_rates,
    quaternion_from_euler321,
)
from ggstab.core.motion.equations import (
    AttitudeModel,
    RingDampers,
    initial_state,
    jacobi_integral,
)
from ggstab.core.motion.linear import (
    krein_modes,
    linear_system,
    linear_system_from_moments,
    roll_yaw_matrices,
)
from ggstab.numerics.dop853 import integrate

DEBRA_DELP = (150.0, 99.0, 102.0)
LAGRANGE = (95.0, 110.0, 20.0)
BODIES = [DEBRA_DELP, LAGRANGE, (300.0, 410.0, 170.0), (130.0, 115.0, 50.0)]

# Ring sets: (axes, J, c). "all" has one ring on each axis and a second on roll.
RINGS = {
    "none": None,
    "roll": ([0], [5.0], [1.0]),
    "yaw": ([2], [3.0], [0.7]),
    "pitch": ([1], [4.0], [0.5]),
    "all": ([0, 1, 2, 0], [5.0, 4.0, 3.0, 2.0], [1.0, 0.5, 0.7, 0.0]),
}

# Roll-yaw indices of the linear state (ψ, θ, φ, ψ', θ', φ', ρ...).
ROLL_YAW = [0, 2, 3, 5]


def _dampers(spec):
    if spec is None:
        return None
    axes, j, c = spec
    return RingDampers(axes, np.array(j)[:, None], np.array(c)[:, None])


def _ratios(moments):
    i1, i2, i3 = moments
    return (i2 - i1) / i3, (i2 - i3) / i1, (i1 - i3) / i2


def _to_model_state(x):
    """Model state (7 + n,) of linear state x (6 + n,): angles, ω_B/O = angle rates (first
    order at the equilibrium, the issue's convention), then ρ."""
    yaw, pitch, roll, dyaw, dpitch, droll = x[:6]
    q = quaternion_from_euler321(np.array([yaw]), np.array([pitch]), np.array([roll]))
    normal = dcm_from_quaternion(q)[:, 1]
    w = np.array([[droll], [dpitch], [dyaw]]) + normal
    return np.concatenate([q[:, 0], w[:, 0], x[6:]])


def _to_linear_state(y):
    """Linear state of a model state: 3-2-1 angles, their exact rates, ρ."""
    q = y[:4, None]
    angles = euler321_from_quaternion(q)
    rates_bo = y[4:7, None] - dcm_from_quaternion(q)[:, 1]
    rates = euler321_rates(angles, rates_bo)
    return np.concatenate([angles[:, 0], rates[:, 0], y[7:]])


def _central(f, x0, step=1e-6):
    cols = []
    for k in range(x0.size):
        e = np.zeros_like(x0)
        e[k] = step
        cols.append((f(x0 + e) - f(x0 - e)) / (2 * step))
    return np.stack(cols, axis=1)


def _model_jacobian_in_linear_state(moments, h, spec):
    dampers = _dampers(spec)
    model = AttitudeModel.from_principal([moments], wheel_momentum=[h], dampers=dampers)
    n = model.n_rings
    y0 = np.concatenate([[1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0], np.zeros(n)])
    # Complex-step Jacobian of the nonlinear rhs at the equilibrium.
    jac = np.empty((7 + n, 7 + n))
    for k in range(7 + n):
        y = y0.astype(complex)
        y[k] += 1e-30j
        jac[:, k] = model.rhs(np.zeros(1), y[:, None])[:, 0].imag / 1e-30
    x0 = np.zeros(6 + n)
    into = _central(_to_model_state, x0)  # (7 + n, 6 + n)
    back = _central(_to_linear_state, y0)  # (6 + n, 7 + n)
    np.testing.assert_allclose(back @ into, np.eye(6 + n), atol=1e-9)
    return back @ jac @ into


# --- the linear system is the linearized model -------------------------------------


@pytest.mark.parametrize("spec", list(RINGS), ids=list(RINGS))
@pytest.mark.parametrize("h", [0.0, 20.0, -35.0, 60.0])
@pytest.mark.parametrize("moments", BODIES)
def test_linear_system_is_the_jacobian_of_the_model(moments, h, spec):
    expected = _model_jacobian_in_linear_state(moments, h, RINGS[spec])
    a = linear_system_from_moments(moments, h, _dampers(RINGS[spec]))
    scale = max(1.0, np.max(np.abs(expected)))
    np.testing.assert_allclose(a, expected, atol=1e-8 * scale)
    values = np.linalg.eigvals(a)
    reference = np.linalg.eigvals(expected)
    np.testing.assert_allclose(matched(reference, values), reference, atol=1e-6 * scale)


def test_without_wheel_and_rings_the_linear_system_is_todays_exactly():
    for moments in BODIES:
        today = linear_system(*_ratios(moments))
        np.testing.assert_array_equal(linear_system_from_moments(moments), today)
        np.testing.assert_array_equal(linear_system_from_moments(moments, 0.0), today)
    # Batched moments and wheel momenta broadcast together.
    a = linear_system_from_moments(np.array(BODIES), np.array([0.0, 0.0, 0.0, 0.0]))
    assert a.shape == (len(BODIES), 6, 6)
    np.testing.assert_array_equal(a[1], linear_system(*_ratios(BODIES[1])))


def test_without_wheel_and_rings_the_rhs_is_bit_identical():
    rng = np.random.default_rng(9)
    moments = np.array(BODIES)
    base = AttitudeModel.from_principal(moments)
    y = rng.normal(size=(7, len(BODIES)))
    t = np.zeros(len(BODIES))
    today = base.rhs(t, y)
    # A zero wheel takes the gyrostat path and adds exact zeros.
    zero_wheel = AttitudeModel.from_principal(moments, wheel_momentum=np.zeros(len(BODIES)))
    np.testing.assert_array_equal(zero_wheel.rhs(t, y), today)
    # Absent rings (J = c = 0) leave the body's rows exactly as they were; the ring's
    # spin relative to the body then just follows −a·ω'.
    absent = RingDampers([0, 2], np.zeros((2, len(BODIES))), np.zeros((2, len(BODIES))))
    model = AttitudeModel.from_principal(moments, np.zeros(len(BODIES)), absent)
    f = model.rhs(t, np.concatenate([y, rng.normal(size=(2, len(BODIES)))]))
    np.testing.assert_array_equal(f[:7], today)
    np.testing.assert_array_equal(f[7:], -today[[4, 6]])


def test_wheel_and_rings_are_kept_by_subset_and_cases_are_independent():
    rng = np.random.default_rng(3)
    moments = np.array(BODIES)
    b = len(BODIES)
    dampers = RingDampers([0, 2], rng.uniform(1, 5, (2, b)), rng.uniform(0, 2, (2, b)))
    model = AttitudeModel.from_principal(moments, rng.uniform(-50, 50, b), dampers)
    assert model.state_size == 9
    y = rng.normal(size=(9, b))
    full = model.rhs(np.zeros(b), y)
    index = np.array([2, 0])
    part = model.subset(index)
    np.testing.assert_array_equal(part.rhs(np.zeros(2), y[:, index]), full[:, index])
    for k in range(b):
        solo = model.subset(np.array([k]))
        np.testing.assert_array_equal(solo.rhs(np.zeros(1), y[:, [k]])[:, 0], full[:, k])
    assert full is not y and not np.shares_memory(full, y)


# --- the physics form of the wheel's roll-yaw motion ---------------------------------


def _pencil(moments, h, damping=None):
    """M, G + D, K of the issue's roll–yaw form, q = (φ, ψ), written out here."""
    i1, i2, i3 = moments
    g = (i1 + i3 - i2) - h
    m = np.diag([i1, i3])
    gd = np.array([[0.0, g], [-g, 0.0]]) + (np.zeros((2, 2)) if damping is None else damping)
    k = np.diag([4.0 * (i2 - i3) + h, (i2 - i1) + h])
    return m, gd, k


def _pencil_roots(m, gd, k):
    inv = np.linalg.inv(m)
    companion = np.block([[np.zeros((2, 2)), np.eye(2)], [-inv @ k, -inv @ gd]])
    return np.linalg.eigvals(companion)


@pytest.mark.parametrize("h", [0.0, 15.0, -40.0, 52.0, 300.0])
@pytest.mark.parametrize("moments", BODIES)
def test_wheel_roll_yaw_roots_are_the_roots_of_the_physics_pencil(moments, h):
    a = linear_system_from_moments(moments, h)
    values = np.linalg.eigvals(a[np.ix_(ROLL_YAW, ROLL_YAW)])
    m, g, k = _pencil(moments, h)
    reference = _pencil_roots(m, g, k)
    np.testing.assert_allclose(matched(reference, values), reference, atol=1e-10)
    # The characteristic quartic det(λ² M + λ G + K) of the same form.
    quartic = [m[0, 0] * m[1, 1], 0.0, m[0, 0] * k[1, 1] + m[1, 1] * k[0, 0] + g[0, 1] ** 2]
    quartic += [0.0, k[0, 0] * k[1, 1]]
    roots = np.roots(quartic)
    np.testing.assert_allclose(matched(reference, roots), reference, atol=1e-6)
    # The pitch row and column are untouched by a constant pitch wheel.
    today = linear_system(*_ratios(moments))
    np.testing.assert_array_equal(a[[1, 4]], today[[1, 4]])
    np.testing.assert_array_equal(a[:, [1, 4]], today[:, [1, 4]])
    # roll_yaw_matrices is the same form.
    for ours, theirs in zip(roll_yaw_matrices(moments, h), (m, g, k), strict=True):
        np.testing.assert_array_equal(ours, theirs)


def test_a_pitch_ring_does_nothing_to_roll_yaw_at_linear_order():
    for moments in BODIES:
        a = linear_system_from_moments(moments, 10.0, _dampers(RINGS["pitch"]))
        wheel_only = linear_system_from_moments(moments, 10.0)
        # The same to rounding (the ring path computes the rows another way).
        block = np.ix_(ROLL_YAW, ROLL_YAW)
        np.testing.assert_allclose(a[block], wheel_only[block], rtol=1e-15, atol=1e-17)
        # No coupling either way between roll-yaw and (pitch, ring).
        others = [1, 4, 6]
        assert not np.any(a[np.ix_(ROLL_YAW, others)]) and not np.any(a[np.ix_(others, ROLL_YAW)])
        # And a pitch-stable body's pitch is damped by it.
        if moments[0] > moments[2]:
            pitch = np.linalg.eigvals(a[np.ix_(others, others)])
            assert np.max(pitch.real) < 0.0


# --- Krein signs and the first-order effect of damping -------------------------------


def test_debra_delp_has_a_negative_energy_mode_and_lagrange_has_none():
    dd = krein_modes(DEBRA_DELP)
    assert dd.frequency.size == 2 and sorted(dd.energy_sign.tolist()) == [-1, 1]
    lagrange = krein_modes(LAGRANGE)
    assert lagrange.frequency.size == 2 and lagrange.energy_sign.tolist() == [1, 1]
    # The frequencies are the undamped pencil's.
    for moments, modes in ((DEBRA_DELP, dd), (LAGRANGE, lagrange)):
        roots = _pencil_roots(*_pencil(moments, 0.0))
        np.testing.assert_allclose(modes.frequency, np.sort(roots.imag[roots.imag > 0]))
        np.testing.assert_array_equal(modes.growth, 0.0)


@pytest.mark.parametrize("h", [0.0, 30.0])
@pytest.mark.parametrize("moments", [DEBRA_DELP, LAGRANGE])
def test_first_order_growth_approaches_the_exact_roots_as_damping_vanishes(moments, h):
    shape = np.array([[1.0, 0.2], [0.2, 0.5]])  # positive definite
    errors = []
    for c in (1e-1, 1e-2, 1e-3):
        d = c * shape
        modes = krein_modes(moments, h, d)
        if h == 0.0 and moments == DEBRA_DELP:
            # The negative-energy mode grows and the other decays.
            assert np.all((modes.growth > 0) == (modes.energy_sign < 0))
        roots = _pencil_roots(*_pencil(moments, h, d))
        exact = np.array([roots[np.argmin(np.abs(roots - 1j * w))].real for w in modes.frequency])
        assert np.all(np.sign(exact) == np.sign(modes.growth))
        errors.append(np.max(np.abs(exact - modes.growth) / np.abs(exact)))
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 1e-3


# --- Kelvin-Tait-Chetaev: gyroscopic stability does not survive damping ----------------


def _roll_yaw_ring_roots(moments, h, axis, j=5.0, c=1.0):
    a = linear_system_from_moments(moments, h, RingDampers([axis], [[j]], [[c]]))
    block = [*ROLL_YAW, 6]
    others = [1, 4]
    # Pitch is decoupled from roll, yaw and a roll or yaw ring.
    assert not np.any(a[np.ix_(block, others)]) and not np.any(a[np.ix_(others, block)])
    return np.linalg.eigvals(a[np.ix_(block, block)])


@pytest.mark.parametrize("axis", [0, 2], ids=["roll ring", "yaw ring"])
def test_ring_damper_destabilizes_debra_delp_and_stabilizes_lagrange(axis):
    # Both are stable undamped (all roots on the imaginary axis).
    for moments in (DEBRA_DELP, LAGRANGE):
        undamped = _roll_yaw_ring_roots(moments, 0.0, axis, c=0.0)
        assert np.max(np.abs(undamped.real)) < 1e-9
    assert np.max(_roll_yaw_ring_roots(DEBRA_DELP, 0.0, axis).real) > 1e-4
    assert np.max(_roll_yaw_ring_roots(LAGRANGE, 0.0, axis).real) < -1e-5


def test_a_wheel_makes_debra_delp_stiffness_positive_definite_and_the_ring_then_damps_it():
    i1, i2, i3 = DEBRA_DELP
    # K = diag(4 (I2 − I3) + h, I2 − I1 + h) > 0  ⇔  h > max(4 (I3 − I2), I1 − I2) = 51.
    threshold = max(4.0 * (i3 - i2), i1 - i2)
    assert threshold == 51.0
    for h, definite in ((threshold - 1.0, False), (threshold + 1.0, True), (200.0, True)):
        _, _, k = roll_yaw_matrices(DEBRA_DELP, h)
        assert bool(np.all(np.linalg.eigvalsh(k) > 0.0)) == definite
        modes = krein_modes(DEBRA_DELP, h)
        if definite:
            assert modes.energy_sign.tolist() == [1, 1]
            for axis in (0, 2):
                assert np.max(_roll_yaw_ring_roots(DEBRA_DELP, h, axis).real) < 0.0
        else:
            # K has one negative eigenvalue (odd index): a real root > 0 with no damping
            # at all, whatever the gyroscopic coupling.
            a = linear_system_from_moments(DEBRA_DELP, h)
            roots = np.linalg.eigvals(a[np.ix_(ROLL_YAW, ROLL_YAW)])
            growing = roots[roots.real > 1e-3]
            assert growing.size == 1 and abs(growing[0].imag) < 1e-12


# --- the Jacobi integral with a wheel and rings ----------------------------------------


def _gyrostat(c, h=20.0):
    dampers = RingDampers([0, 2, 1], [[5.0], [3.0], [2.0]], [[c], [0.5 * c], [2.0 * c]])
    model = AttitudeModel.from_principal([DEBRA_DELP], wheel_momentum=[h], dampers=dampers)
    y0 = initial_state(
        np.radians([[15.0], [10.0], [-12.0]]), [[0.1], [0.3], [-0.2]], [[0.5], [-0.3], [0.2]]
    )
    return model, y0[:, 0]


def _trajectory(model, y0, tau):
    sol = solve_ivp(
        lambda t, y: model.rhs(np.array([t]), y[:, None])[:, 0],
        (tau[0], tau[-1]),
        y0,
        method="DOP853",
        rtol=1e-12,
        atol=1e-13,
        t_eval=tau,
    )
    assert sol.success
    return sol.y


def _energy(model, y):
    return jacobi_integral(
        model.inertia[:, :, 0],
        y,
        wheel_momentum=model.wheel_momentum,
        dampers=model.dampers,
    )


def test_jacobi_integral_is_conserved_without_damping():
    model, y0 = _gyrostat(0.0)
    tau = np.linspace(0.0, 4 * math.pi, 201)
    y = _trajectory(model, y0, tau)
    e = _energy(model, y)
    np.testing.assert_allclose(e, e[0], atol=1e-9 * max(DEBRA_DELP))
    # The motion is far from trivial: the rings spin and the body swings.
    assert np.ptp(y[7]) > 0.1 and np.ptp(y[1]) > 0.05
    # Each added term is needed: without the wheel's term (or the rings') it drifts.
    without_wheel = jacobi_integral(model.inertia[:, :, 0], y, dampers=model.dampers)
    without_rings = jacobi_integral(model.inertia[:, :, 0], y, wheel_momentum=20.0)
    assert np.ptp(without_wheel) > 1e-3 and np.ptp(without_rings) > 1e-3


def test_jacobi_integral_decreases_monotonically_with_damping():
    model, y0 = _gyrostat(0.5)
    tau = np.linspace(0.0, 4 * math.pi, 401)
    y = _trajectory(model, y0, tau)
    e = _energy(model, y)
    assert np.all(np.diff(e) < 1e-10 * max(DEBRA_DELP))
    assert e[-1] < e[0] - 1.0


def test_jacobi_integral_dissipates_at_the_rayleigh_rate():
    # dE/dτ along the rhs, by central differences, is −Σ (c/Ω)(ρ/Ω)² at any state.
    rng = np.random.default_rng(11)
    model, _ = _gyrostat(0.5, h=-37.0)
    for _ in range(5):
        angles = rng.uniform(-1.0, 1.0, (3, 1))
        y = initial_state(angles, rng.normal(size=(3, 1)), rng.normal(size=(3, 1)))[:, 0]
        f = model.rhs(np.zeros(1), y[:, None])[:, 0]
        step = 1e-6
        rate = (_energy(model, y + step * f) - _energy(model, y - step * f)) / (2 * step)
        damping = model.dampers.damping[:, 0]
        np.testing.assert_allclose(rate, -np.sum(damping * y[7:] ** 2), atol=1e-6)


def test_ring_dampers_reject_bad_parameters():
    with pytest.raises(ValueError, match="axes"):
        RingDampers([3], [[1.0]], [[0.0]])
    with pytest.raises(ValueError, match="negative"):
        RingDampers([0], [[1.0]], [[-1.0]])
    with pytest.raises(ValueError, match="zero inertia"):
        RingDampers([0], [[0.0]], [[1.0]])
    with pytest.raises(ValueError, match="shape"):
        RingDampers([0, 1], [[1.0]], [[0.0]])


def test_batch_integrator_runs_the_gyrostat_independently_of_its_batch():
    # The project's integrator (which drops cases through subset) on mixed wheels and
    # rings: each case is bit-identical alone and in the batch, and matches solve_ivp.
    rng = np.random.default_rng(5)
    moments = np.array(BODIES)
    b = len(BODIES)
    dampers = RingDampers([0, 2], rng.uniform(1, 5, (2, b)), rng.uniform(0, 1, (2, b)))
    model = AttitudeModel.from_principal(moments, rng.uniform(-50, 50, b), dampers)
    y0 = initial_state(
        rng.uniform(-0.3, 0.3, (3, b)), rng.uniform(-0.2, 0.2, (3, b)), rng.normal(size=(2, b))
    )
    tau = np.linspace(0.0, 2 * math.pi, 21)
    batch = integrate(model, y0, tau, rtol=1e-11, atol=1e-12)
    assert np.all(batch.success)
    for k in range(b):
        solo = integrate(model.subset(np.array([k])), y0[:, [k]], tau, rtol=1e-11, atol=1e-12)
        np.testing.assert_array_equal(solo.y[:, :, 0], batch.y[:, :, k])
        one = model.subset(np.array([k]))
        reference = _trajectory(one, y0[:, k], tau)
        np.testing.assert_allclose(batch.y[:, :, k], reference.T, atol=1e-8)


@pytest.mark.parametrize(
    "moments",
    [
        DEBRA_DELP,
        LAGRANGE,
        (130.0, 115.0, 50.0),  # roll–yaw divergent: one pair real, left out
        (40.0, 82.0, 70.0),  # pitch unstable, roll–yaw oscillatory in pairs
    ],
)
def test_each_krein_mode_is_named_as_the_closed_form_names_it(moments):
    """roll-yaw-1 is the biquadratic's +√Δ branch (core.rigid.roots), -2 the other."""
    from ggstab.core.rigid.ratios import k_ratios
    from ggstab.core.rigid.roots import mode_roots

    k_r, k_y = k_ratios(*moments)
    named = mode_roots(k_r, k_y)  # pitch, roll-yaw-1, roll-yaw-2
    modes = krein_modes(moments)
    assert modes.frequency.size >= 1
    for f, m in zip(modes.frequency, modes.mode, strict=True):
        root = named[int(m)]
        assert root.real == pytest.approx(0.0, abs=1e-9)
        assert f == pytest.approx(abs(root.imag), rel=1e-9)


@pytest.mark.parametrize("h", [96.3271, -40.0, 300.0])
def test_each_krein_mode_with_a_wheel_is_named_as_the_system_modes(h):
    from ggstab.core.gyrostat.modes import MODE_NAMES, ROLL_YAW_1, system_modes

    modes = krein_modes(DEBRA_DELP, h)
    system = system_modes(DEBRA_DELP, h)
    assert modes.frequency.size >= 1
    for f, m in zip(modes.frequency, modes.mode, strict=True):
        [at] = [n for n in range(6) if system.names[n] == m and system.roots[n].imag > 0]
        assert MODE_NAMES[int(system.names[at])] == f"roll-yaw-{m}"
        assert system.names[at] in (ROLL_YAW_1, ROLL_YAW_1 + 1)
        assert f == pytest.approx(system.frequency[at], rel=1e-9)
