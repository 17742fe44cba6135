"""Eccentric-orbit Floquet core against independent references.

References: closed forms at e = 0 and the circular classifier; Mathieu's
first-order band edges; the Hill form u = (1 + e cos ν) θ integrated by scipy;
coexistence at k_P = 1/3; the linear forced response as e → 0; scipy integrations
of the nonlinear pitch equation; the full nonlinear Euler equations in a Kepler
orbit, linearized numerically, for roll–yaw.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from eccentric_oracle import TIGHT, pitch_flow, roll_yaw_multipliers
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from ggstab.core.eccentric import (
    forced_amplitude_first_order,
    linear_pitch,
    periodic_pitch,
    roll_yaw_floquet,
    steps_for,
)
from ggstab.core.rigid.classifier import classify, condition_signs
from ggstab.core.rigid.ratios import k_pitch_from_ratios
from ggstab.core.rigid.regions import Region, is_stable

# --- e = 0: the circular results ------------------------------------------------------


def test_circular_pitch_trace_is_the_closed_form() -> None:
    k = np.array([-0.7, -0.1, 0.05, 0.2, 1 / 3, 0.6, 0.95])
    trace = linear_pitch(k, 0.0).trace
    w = np.sqrt(3 * np.abs(k))
    expected = np.where(k > 0, 2 * np.cos(2 * np.pi * w), 2 * np.cosh(2 * np.pi * w))
    np.testing.assert_allclose(trace, expected, rtol=1e-7, atol=1e-7)
    assert list(linear_pitch(k, 0.0).stable) == list(k > 0)


def test_circular_periodic_solution_is_rest_with_the_linear_verdict() -> None:
    k = np.array([-0.4, 0.2, 0.7])
    r = periodic_pitch(k, 0.0)
    assert r.found.all() and r.unique.all()
    np.testing.assert_array_equal(r.amplitude_rad, 0.0)
    np.testing.assert_allclose(r.trace, linear_pitch(k, 0.0).trace, rtol=1e-12)


def test_circular_roll_yaw_matches_the_classifier() -> None:
    ky, kr = np.meshgrid(np.linspace(-0.97, 0.97, 27), np.linspace(-0.97, 0.97, 27))
    # Roll–yaw alone: the classifier's signs of b0, b1 and the discriminant; cells
    # within 2e-2 of a roll–yaw boundary are left out (there the verdict is critical).
    signs = condition_signs(kr, ky, atol=2e-2)
    roll_yaw = np.stack([signs.b0, signs.b1, signs.discriminant])
    sure = np.all(roll_yaw != 0, axis=0)
    expected = np.all(roll_yaw > 0, axis=0)
    got = roll_yaw_floquet(kr, ky, 0.0).stable
    assert sure.sum() > 500 and expected[sure].sum() > 100
    np.testing.assert_array_equal(got[sure], expected[sure])
    # and with pitch, the classifier's region verdict, away from every boundary
    codes = classify(kr, ky)
    wide = classify(kr, ky, atol=2e-2)
    clear = (wide != Region.CRITICAL) & (wide == codes) & sure
    pitch = linear_pitch(k_pitch_from_ratios(kr, ky), 0.0).stable
    np.testing.assert_array_equal((got & pitch)[clear], is_stable(codes)[clear])
    # on a roll–yaw boundary (b0 = 0: k_R = 0) the double multiplier is not stable
    assert not roll_yaw_floquet(0.0, 0.5, 0.0).stable


def test_circular_roll_yaw_multipliers_are_exponentials_of_the_roots() -> None:
    kr, ky = 0.75, 0.947368  # Lagrange
    b1, b0 = 1 + 3 * ky + kr * ky, 4 * kr * ky
    w2 = (b1 + np.array([-1, 1]) * math.sqrt(b1 * b1 - 4 * b0)) / 2
    expected = np.sort(np.concatenate([np.exp(2j * np.pi * np.sqrt(w2))] * 2).real)
    mult = roll_yaw_floquet(kr, ky, 0.0).multipliers
    np.testing.assert_allclose(np.sort(mult.real), np.sort(np.r_[expected]), atol=1e-7)


# --- pitch about θ = 0 ----------------------------------------------------------------


@pytest.mark.parametrize("e", [0.005, 0.01, 0.02])
def test_main_band_edges_are_one_twelfth_minus_and_plus_e_over_8(e: float) -> None:
    def excess(k: float) -> float:
        return float(abs(linear_pitch(k, e, 2000).trace) - 2.0)

    centre = 1 / 12
    assert excess(centre) > 0
    lower = brentq(excess, centre - 3 * e / 8, centre, xtol=1e-12)
    upper = brentq(excess, centre, centre + 3 * e / 8, xtol=1e-12)
    # Mathieu: δ = 3k_P, ε = (1 − 3k_P) e, edges δ = 1/4 ± ε/2 + O(ε²).
    assert lower == pytest.approx(centre - e / 8, abs=3 * e * e)
    assert upper == pytest.approx(centre + e / 8, abs=3 * e * e)


def _hill_trace(k: float, e: float) -> float:
    """Trace from u'' + [1 + (3k − 1)/(1 + e cos ν)] u = 0 (scipy, independent form)."""

    def f(nu: float, y: np.ndarray) -> np.ndarray:
        q = 1 + (3 * k - 1) / (1 + e * math.cos(nu))
        return np.array([y[1], -q * y[0], y[3], -q * y[2]])

    y = solve_ivp(f, (0, 2 * np.pi), [1, 0, 0, 1], **TIGHT).y[:, -1]  # type: ignore[call-overload]
    return float(y[0] + y[3])


@pytest.mark.parametrize(
    ("k", "e"), [(0.08, 0.1), (0.5, 0.3), (-0.3, 0.2), (0.9, 0.6), (0.3, 0.8)]
)
def test_hill_form_gives_the_same_trace(k: float, e: float) -> None:
    got = float(linear_pitch(k, e).trace)
    assert got == pytest.approx(_hill_trace(k, e), rel=1e-6, abs=1e-7)


@pytest.mark.parametrize("e", [0.0, 0.1, 0.4, 0.7, 0.9])
def test_coexistence_at_one_third_monodromy_is_identity(e: float) -> None:
    np.testing.assert_allclose(linear_pitch(1 / 3, e).monodromy, np.eye(2), atol=1e-8)


def test_step_count_is_converged() -> None:
    k = np.array([-0.8, 0.07, 0.2, 0.5, 0.9, 0.3])
    for e in (0.1, 0.5, 0.9):
        n = steps_for(e)
        coarse = linear_pitch(k, e, n).trace
        fine = linear_pitch(k, e, 2 * n).trace
        np.testing.assert_allclose(coarse, fine, rtol=1e-7, atol=1e-7)
        ry = roll_yaw_floquet(-0.5, -0.1, e, n).max_abs
        assert float(ry) == pytest.approx(float(roll_yaw_floquet(-0.5, -0.1, e, 2 * n).max_abs))


# --- the forced periodic libration ----------------------------------------------------


@pytest.mark.parametrize("k", [-0.5, 0.2, 0.8])
def test_forced_amplitude_tends_to_first_order(k: float) -> None:
    e = 1e-4
    r = periodic_pitch(k, e)
    first = forced_amplitude_first_order(k, e)
    assert float(r.amplitude_rad) == pytest.approx(float(first), rel=5e-3)
    # and the error shrinks like e
    e2 = 1e-5
    r2 = periodic_pitch(k, e2)
    err1 = abs(float(r.amplitude_rad) / float(first) - 1)
    err2 = abs(float(r2.amplitude_rad) / float(forced_amplitude_first_order(k, e2)) - 1)
    assert err2 < err1 / 5 + 1e-6


@pytest.mark.parametrize(("k", "e"), [(0.8, 0.1), (0.2, 0.05), (0.6, 0.05), (-0.3, 0.1)])
def test_periodic_solution_against_scipy(k: float, e: float) -> None:
    r = periodic_pitch(k, e)
    assert bool(r.found) and bool(r.unique)
    x0 = np.array([0.0, float(r.rate0)])
    # closes after one orbit
    np.testing.assert_allclose(pitch_flow(k, e, x0, 2 * np.pi), x0, atol=1e-7)
    # amplitude: scipy's densely sampled maximum
    nus = np.linspace(0, 2 * np.pi, 4001)

    def f(nu: float, y: np.ndarray) -> np.ndarray:
        rho = 1 + e * math.cos(nu)
        acc = (2 * e * math.sin(nu) * (y[1] + 1) - 1.5 * k * math.sin(2 * y[0])) / rho
        return np.array([y[1], acc])

    sol = solve_ivp(f, (0, 2 * np.pi), x0, t_eval=nus, **TIGHT)  # type: ignore[call-overload]
    assert float(r.amplitude_rad) == pytest.approx(np.abs(sol.y[0]).max(), rel=1e-6)
    # variational monodromy: central differences of scipy's flow map
    h = 1e-6
    cols = []
    for j in range(2):
        dx = np.zeros(2)
        dx[j] = h
        cols.append(
            (pitch_flow(k, e, x0 + dx, 2 * np.pi) - pitch_flow(k, e, x0 - dx, 2 * np.pi)) / (2 * h)
        )
    mono = np.stack(cols, axis=1)
    assert float(r.trace) == pytest.approx(float(np.trace(mono)), rel=1e-5, abs=1e-5)


def test_no_forced_libration_is_reported_not_found() -> None:
    # k_P = 0.6, e = 0.2: the odd solution from θ = 0 folds away (the libration
    # softens toward the resonance): θ(π; p) has no root near the linear one
    # (p_lin ≈ 0.38) for −0.3 <= p <= 1.5; a large libration (p ≈ −0.9) is another branch.
    k, e = 0.6, 0.2
    g = [pitch_flow(k, e, np.array([0.0, p]), np.pi)[0] for p in np.linspace(-0.3, 1.5, 61)]
    assert min(g) > 0  # scipy: no sign change
    r = periodic_pitch(k, e)
    assert not bool(r.found) and not bool(r.stable) and math.isnan(float(r.trace))


def test_near_resonance_not_unique_or_not_found() -> None:
    k = np.array([1 / 3 - 1e-3, 1 / 3 + 1e-3])
    r = periodic_pitch(k, 0.05)
    assert not np.any(r.found & r.unique & (r.amplitude_rad < 0.05))


# --- roll–yaw against the nonlinear Euler equations in a Kepler orbit ------------------


@pytest.mark.parametrize(
    ("kr", "ky", "e"),
    [(0.5, 0.8, 0.1), (-0.8, -0.05, 0.05), (0.3, 0.9, 0.3), (-0.3, 0.4, 0.2), (0.9, 0.95, 0.15)],
)
def test_roll_yaw_multipliers_match_the_nonlinear_equations(
    kr: float, ky: float, e: float
) -> None:
    expected = roll_yaw_multipliers(kr, ky, e)
    got = roll_yaw_floquet(kr, ky, e).multipliers
    # compare as sets (nearest partner)
    for m in expected:
        assert np.min(np.abs(got - m)) < 1e-6 * max(1.0, abs(m))
    assert float(roll_yaw_floquet(kr, ky, e).max_abs) == pytest.approx(
        np.abs(expected).max(), rel=1e-6
    )


# --- properties -----------------------------------------------------------------------

_k = st.floats(-1.0, 1.0)
_e = st.floats(0.0, 0.8)


@settings(max_examples=25, deadline=None)
@given(k=_k, e=_e)
def test_pitch_monodromy_has_unit_determinant(k: float, e: float) -> None:
    # Liouville: the trace of the system, 2e sin ν/(1 + e cos ν), integrates to 0.
    # The entries' relative error (~1e-8) is amplified by cancellation in ad − bc
    # when the monodromy is large (a strongly unstable cell): scale the tolerance.
    m = linear_pitch(k, e).monodromy
    scale = 1.0 + abs(m[0, 0] * m[1, 1]) + abs(m[0, 1] * m[1, 0])
    assert abs(float(np.linalg.det(m)) - 1.0) <= 1e-6 * scale


@settings(max_examples=15, deadline=None)
@given(k=st.floats(0.05, 1.0), e=st.floats(0.001, 0.3))
def test_periodic_variational_monodromy_has_unit_determinant(k: float, e: float) -> None:
    r = periodic_pitch(k, e)
    if bool(r.found):
        m = r.monodromy
        scale = 1.0 + abs(m[0, 0] * m[1, 1]) + abs(m[0, 1] * m[1, 0])
        assert abs(float(np.linalg.det(m)) - 1.0) <= 1e-6 * scale


@settings(max_examples=15, deadline=None)
@given(kr=st.floats(-0.95, 0.95), ky=st.floats(-0.95, 0.95), e=st.floats(0.0, 0.6))
def test_roll_yaw_monodromy_is_volume_preserving_with_reciprocal_multipliers(
    kr: float, ky: float, e: float
) -> None:
    r = roll_yaw_floquet(kr, ky, e)
    scale = float(np.prod(np.maximum(1.0, np.abs(r.multipliers))))
    assert abs(float(np.linalg.det(r.monodromy)) - 1.0) <= 1e-5 * scale
    # Hamiltonian: the characteristic polynomial is palindromic (λ ↔ 1/λ).
    c = np.poly(r.monodromy)
    np.testing.assert_allclose(c, c[::-1], rtol=1e-5, atol=1e-5 * np.abs(c).max())


def test_batch_equals_single_cells() -> None:
    k = np.array([[0.1, 0.5], [0.9, -0.2]])
    e = np.array([[0.1, 0.2], [0.3, 0.05]])
    batch = periodic_pitch(k, e)
    for i in range(2):
        for j in range(2):
            one = periodic_pitch(k[i, j], e[i, j], batch.steps)
            assert bool(one.found) == bool(batch.found[i, j])
            np.testing.assert_allclose(one.trace, batch.trace[i, j], rtol=1e-12, equal_nan=True)
    assert batch.found.sum() >= 3


def test_out_of_range_eccentricity_is_refused() -> None:
    with pytest.raises(ValueError, match="eccentricit"):
        linear_pitch(0.5, 0.995)
    with pytest.raises(ValueError, match="eccentricit"):
        roll_yaw_floquet(0.5, 0.8, -0.1)


def test_band_edge_is_critical_but_coexistence_is_stable() -> None:
    from ggstab.core.eccentric.pitch import pitch_stable

    jordan = np.array([[-1.0, 0.5], [0.0, -1.0]])  # trace −2, secular growth
    assert not bool(pitch_stable(-2.0, jordan))
    assert not bool(pitch_stable(2.0))  # without the matrix an edge is not stable
    assert bool(pitch_stable(2.0, np.eye(2)))
    assert bool(pitch_stable(-2.0 + 1e-9, -np.eye(2)))
    # coexistence at k_P = 1/3: the monodromy is I, and that is stable for every e
    assert linear_pitch(1 / 3, np.array([0.1, 0.5, 0.9])).stable.all()


def test_libration_path_against_scipy() -> None:
    from ggstab.core.eccentric import libration_path

    k, e = 0.8, 0.1
    r = periodic_pitch(k, e)
    nu, th, dth = libration_path(k, e, float(r.rate0), samples=9)
    np.testing.assert_allclose(nu, np.linspace(0, 2 * np.pi, 9))
    for j in (2, 5, 8):
        ref = pitch_flow(k, e, np.array([0.0, float(r.rate0)]), float(nu[j]))
        np.testing.assert_allclose([th[j], dth[j]], ref, atol=1e-8)
    assert np.abs(th).max() <= float(r.amplitude_rad) + 1e-9
