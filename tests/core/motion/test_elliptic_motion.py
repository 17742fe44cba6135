"""Kepler's equation and the attitude equations in an elliptic orbit, against oracles."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from ggstab.core.kepler import eccentric_anomaly, orbit_state
from ggstab.core.motion.attitude import euler321_from_quaternion
from ggstab.core.motion.equations import AttitudeModel, initial_state
from ggstab.numerics.dop853 import integrate

# No zero and no equal pair; k_P = (I1 − I3)/I2 = 0.68 and 0.6.
MOMENTS = np.array([[95.0, 110.0, 20.0], [120.0, 100.0, 60.0]])


@settings(max_examples=200, deadline=None)
@given(st.floats(-50.0, 50.0), st.floats(0.0, 0.99))
def test_kepler_solution_is_the_root_a_bracketing_solver_finds(m: float, e: float) -> None:
    # E − e sin E − M is increasing, and its root lies within e of M.
    root = brentq(lambda x: x - e * np.sin(x) - m, m - e - 1e-9, m + e + 1e-9, xtol=1e-15)
    assert float(eccentric_anomaly(m, e)) == pytest.approx(root, abs=1e-12)


def test_orbit_state_against_the_conic_and_the_areal_velocity() -> None:
    e = 0.3
    m = np.linspace(-7.0, 13.0, 2001)
    nu, a_over_r, rate = orbit_state(m, e)
    # The conic r/a = (1 − e²)/(1 + e cos ν), and Kepler's second law r² ν̇ = n a² √(1 − e²).
    np.testing.assert_allclose(1.0 / a_over_r, (1 - e * e) / (1 + e * np.cos(nu)), rtol=1e-13)
    np.testing.assert_allclose(rate / a_over_r**2, np.sqrt(1 - e * e), rtol=1e-13)
    # ν is continuous, gains 2π a revolution, and its rate is dν/dM (finite differences).
    np.testing.assert_allclose(np.gradient(nu, m)[1:-1], rate[1:-1], rtol=2e-4)
    assert np.all(np.diff(nu) > 0.0)
    assert orbit_state(2 * np.pi, e)[0] == pytest.approx(2 * np.pi, abs=1e-13)


def test_a_circular_orbit_is_exactly_the_mean_anomaly() -> None:
    m = np.linspace(-3.0, 40.0, 101)
    nu, a_over_r, rate = orbit_state(m, 0.0)
    np.testing.assert_array_equal(nu, m)
    assert np.all(a_over_r == 1.0) and np.all(rate == 1.0)


def _pitch(e: np.ndarray, tau: np.ndarray, theta0: float = 0.0) -> np.ndarray:
    model = AttitudeModel.from_principal(MOMENTS, eccentricity=e)
    angles = np.zeros((3, 2))
    angles[1] = theta0
    y0 = initial_state(angles, np.zeros((3, 2)), orbit_rate=model.orbit_rate(np.zeros(2)))
    sol = integrate(model, y0, tau, rtol=1e-12, atol=1e-12)
    return euler321_from_quaternion(np.moveaxis(sol.y[:, :4], 1, 0))


def test_planar_pitch_matches_the_true_anomaly_equation_integrated_separately() -> None:
    # The oracle: (1 + e cos ν) θ'' − 2 e sin ν (θ' + 1) + 3 k_P sin θ cos θ = 0 in ν
    # (Modi and Brereton 1969), integrated by scipy, sampled at the ν of each τ.
    e = np.array([0.05, 0.1])
    k_p = (MOMENTS[:, 0] - MOMENTS[:, 2]) / MOMENTS[:, 1]
    tau = np.linspace(0.0, 4 * np.pi, 401)[:, None] * np.ones((1, 2))
    angles = _pitch(e, tau, theta0=0.05)
    for b in range(2):
        nu = orbit_state(tau[:, b], e[b])[0]

        def f(v: float, x: np.ndarray, b: int = b) -> list[float]:
            forcing = 2 * e[b] * np.sin(v) * (x[1] + 1) - 3 * k_p[b] * np.sin(x[0]) * np.cos(x[0])
            return [x[1], forcing / (1 + e[b] * np.cos(v))]

        # θ' = dθ/dν = (dθ/dτ) / (ν̇/n): zero at the start, as the model's ω_B/O = 0.
        ref = solve_ivp(
            f, (0, nu[-1]), [0.05, 0.0], t_eval=nu, rtol=1e-12, atol=1e-12, method="DOP853"
        )
        np.testing.assert_allclose(angles[1][:, b], ref.y[0], atol=1e-9)
        assert np.max(np.abs(ref.y[0])) > 0.1  # the forcing is visible
        # Roll and yaw are not excited by the orbit: they stay exactly zero.
        assert np.all(angles[0][:, b] == 0.0) and np.all(angles[2][:, b] == 0.0)


def test_zero_eccentricity_is_the_circular_model_bit_for_bit() -> None:
    rng = np.random.default_rng(5)
    y = rng.normal(size=(7, 2))
    t = np.array([0.3, 2.0])
    circular = AttitudeModel.from_principal(MOMENTS)
    zero = AttitudeModel.from_principal(MOMENTS, eccentricity=np.zeros(2))
    np.testing.assert_array_equal(zero.rhs(t, y), circular.rhs(t, y))
    np.testing.assert_array_equal(zero.subset([1]).rhs(t[1:], y[:, 1:]), circular.rhs(t, y)[:, 1:])


def test_impossible_eccentricities_are_refused() -> None:
    for e in (1.0, -0.1, np.nan):
        with pytest.raises(ValueError, match="eccentricity"):
            AttitudeModel.from_principal(MOMENTS, eccentricity=np.full(2, e))


def _periodic_rate(k_p: float, e: float) -> tuple[float, float]:
    """The odd forced periodic pitch libration by shooting with scipy: θ'(0) and amplitude."""

    def flow(v: float, x: np.ndarray) -> list[float]:
        forcing = 2 * e * np.sin(v) * (x[1] + 1) - 3 * k_p * np.sin(x[0]) * np.cos(x[0])
        return [x[1], forcing / (1 + e * np.cos(v))]

    def at_pi(p: float) -> float:
        return float(solve_ivp(flow, (0, np.pi), [0.0, p], rtol=1e-12, atol=1e-13).y[0, -1])

    first = 2 * e / (3 * k_p - 1)  # first-order θ = first · sin ν
    p = brentq(at_pi, 0.5 * first, 1.5 * first, xtol=1e-14)
    nu = np.linspace(0, 2 * np.pi, 4001)
    orbit = solve_ivp(flow, (0, 2 * np.pi), [0.0, p], t_eval=nu, rtol=1e-12, atol=1e-13)
    return p, float(np.max(np.abs(orbit.y[0])))


def test_a_start_on_the_forced_libration_stays_on_it() -> None:
    from ggstab.simulate.batch import sample_times, simulate_batch

    e = np.array([0.05, 0.1])
    k_p = (MOMENTS[:, 0] - MOMENTS[:, 2]) / MOMENTS[:, 1]
    k_r = (MOMENTS[:, 1] - MOMENTS[:, 0]) / MOMENTS[:, 2]
    k_y = (MOMENTS[:, 1] - MOMENTS[:, 2]) / MOMENTS[:, 0]
    shots = [_periodic_rate(float(k), float(x)) for k, x in zip(k_p, e, strict=True)]
    amplitude = np.array([a for _, a in shots])
    # dθ/dτ = θ'(ν) · ν̇/n, with ν̇/n at perigee.
    rate0 = np.array([p for p, _ in shots]) * orbit_state(0.0, e)[2]
    rates = np.zeros((3, 2))
    rates[1] = rate0
    result = simulate_batch(
        moments=MOMENTS,
        ratios=(k_r, k_y, k_p),
        critical=np.zeros(2, dtype=bool),
        angles_rad=np.zeros((3, 2)),
        rates_over_omega=rates,
        tau=sample_times(np.full(2, 2 * np.pi / 4000), 12001),  # 3 orbits, peaks resolved
        rtol=1e-11,
        eccentricity=e,
        forced_amplitude_rad=amplitude,
        forced_pitch_rate=rate0,
    )
    np.testing.assert_allclose(result.max_abs_rad[1], amplitude, rtol=1e-6)
    assert np.all(result.max_abs_rad[[0, 2]] == 0.0)
    assert np.all(result.bounded)
    # The deviation from the forced libration is zero: the envelope is the forced one.
    np.testing.assert_allclose(result.envelope_rad[1], amplitude, rtol=1e-12)
    assert np.all(np.isnan(result.linear_rad)) and np.all(np.isnan(result.jacobi_relative_drift))
    # Relative rates come back out: pitch rate at perigee is the one started with.
    np.testing.assert_allclose(result.rates_over_omega[0, 1], rate0, rtol=1e-12)
