"""Published and exact reference numbers (docs/theory.md, Conventions), checked in the core."""

from __future__ import annotations

import math

import numpy as np
import pytest
from oracle import linearized_eigenvalues, matched
from scipy.integrate import quad
from scipy.optimize import brentq

from ggstab.config.schema import ORBIT_SIZE_KEYS
from ggstab.core.orbit import (
    BODIES,
    circular_orbit,
    orbit_rate,
    radius_for_rate,
    rate_from_period,
)
from ggstab.core.rigid.classifier import classify
from ggstab.core.rigid.conditions import conditions, discriminant_curve_k_R
from ggstab.core.rigid.geometry import (
    DEBRA_DELP_DIAGONAL_VERTEX,
    DEBRA_DELP_EDGE_VERTEX,
)
from ggstab.core.rigid.ratios import k_ratios
from ggstab.core.rigid.regions import Region
from ggstab.core.rigid.roots import characteristic_roots, mode_roots, mode_summary

EPS = np.finfo(np.float64).eps

# --------------------------------------------------------------------------- Psiaki

PSIAKI_MOMENTS = (95.0, 110.0, 20.0)  # roll, pitch, yaw (kg m^2)
PSIAKI_OMEGA = 0.001  # rad/s
# Published eigenvalues (imaginary parts, rad/s): pitch, then the two roll-yaw.
PSIAKI_PITCH = 0.001430193883868
PSIAKI_ROLL_YAW = (0.000864158930789, 0.001950861584348)
# The published values carry 12 significant digits: rounding alone is up to
# 5e-16 / 8.6e-4 = 5.8e-13 relative, so 1e-12 is the tightest honest tolerance.
PSIAKI_RTOL = 1e-12


def test_psiaki_example_is_lagrange():
    assert classify(*k_ratios(*PSIAKI_MOMENTS)) == Region.LAGRANGE


def test_psiaki_mode_frequencies():
    m = mode_roots(*k_ratios(*PSIAKI_MOMENTS)) * PSIAKI_OMEGA
    # Stable: every root on the imaginary axis exactly (closed form, no round-off
    # in the real part for a negative real lambda^2).
    np.testing.assert_array_equal(m.real, 0.0)
    np.testing.assert_allclose(m.imag[0], PSIAKI_PITCH, rtol=PSIAKI_RTOL, atol=0)
    np.testing.assert_allclose(np.sort(m.imag[1:]), PSIAKI_ROLL_YAW, rtol=PSIAKI_RTOL, atol=0)


def test_psiaki_all_six_roots_and_oracle():
    published = np.array([1j, -1j]) * np.array(
        [[PSIAKI_PITCH], [PSIAKI_ROLL_YAW[0]], [PSIAKI_ROLL_YAW[1]]]
    )
    published = published.ravel()
    got = characteristic_roots(*k_ratios(*PSIAKI_MOMENTS)) * PSIAKI_OMEGA
    np.testing.assert_allclose(matched(published, got), published, rtol=PSIAKI_RTOL, atol=0)
    # The nonlinear oracle reproduces the published numbers too (real parts are
    # eigvals round-off ~1e-19 rad/s, hence the tiny atol).
    oracle = linearized_eigenvalues(PSIAKI_MOMENTS, PSIAKI_OMEGA)
    np.testing.assert_allclose(
        matched(published, oracle), published, rtol=PSIAKI_RTOL, atol=1e-15 * PSIAKI_OMEGA
    )


# ------------------------------------------------------------- DeBra-Delp vertices

DIAGONAL_VERTEX = (3.0 * math.sqrt(5.0) - 7.0) / 2.0  # docs/theory.md, Conventions, k_Y = k_R
EDGE_VERTEX = math.sqrt(6.0) - 2.5  # docs/theory.md, Conventions, k_Y at k_R = -1
# A condition function evaluated at an exact root in double precision: the terms are
# O(1) (b1^2 ~ 0.34, 16 k_R k_Y ~ 0.34 here), so rounding leaves a few eps of them.
ZERO_ATOL = 32 * EPS
# brentq's xtol: root positions compared to this.
ROOT_XTOL = 1e-15


def _disc_on_diagonal(k: float) -> float:
    return float(conditions(k, k).discriminant)


def _disc_on_edge(k_y: float) -> float:
    return float(conditions(-1.0, k_y).discriminant)


# The physics reference's decimals of the two vertices (7 decimals: each stands for
# the interval of half a unit in the last place about it).
PHYSICS_MD_DIAGONAL = -0.1458980
PHYSICS_MD_EDGE = -0.0505103
HALF_ULP_7 = 5e-8


def test_physics_md_decimals_of_vertices():
    # The core's boundary, not the test's own constants: its discriminant changes sign,
    # and its classifier changes region, inside each decimal's rounding interval, and
    # the vertices the core's geometry draws round to the same decimals.
    lo, hi = PHYSICS_MD_DIAGONAL - HALF_ULP_7, PHYSICS_MD_DIAGONAL + HALF_ULP_7
    assert _disc_on_diagonal(hi) > 0.0 > _disc_on_diagonal(lo)
    assert classify(lo, lo) != classify(hi, hi)
    lo, hi = PHYSICS_MD_EDGE - HALF_ULP_7, PHYSICS_MD_EDGE + HALF_ULP_7
    assert _disc_on_edge(hi) > 0.0 > _disc_on_edge(lo)
    assert classify(-1.0 + 1e-12, lo) != classify(-1.0 + 1e-12, hi)
    assert round(DEBRA_DELP_DIAGONAL_VERTEX, 7) == PHYSICS_MD_DIAGONAL
    assert round(DEBRA_DELP_EDGE_VERTEX, 7) == PHYSICS_MD_EDGE


def test_diagonal_vertex_is_a_zero_of_the_discriminant():
    c = conditions(DIAGONAL_VERTEX, DIAGONAL_VERTEX)
    np.testing.assert_allclose(c.discriminant, 0.0, rtol=0, atol=ZERO_ATOL)
    assert c.pitch == 0.0  # on the diagonal by construction
    assert c.b1 > 0.0  # the stable branch
    assert c.b0 > 0.0
    # A genuine sign change (a simple root), found by bracketing on the core's
    # condition function: stable side towards the origin.
    assert (
        _disc_on_diagonal(DIAGONAL_VERTEX + 1e-6) > 0.0 > _disc_on_diagonal(DIAGONAL_VERTEX - 1e-6)
    )
    root = brentq(_disc_on_diagonal, -0.5, -0.01, xtol=ROOT_XTOL)
    np.testing.assert_allclose(root, DIAGONAL_VERTEX, rtol=0, atol=1e-14)
    np.testing.assert_allclose(DEBRA_DELP_DIAGONAL_VERTEX, root, rtol=0, atol=1e-14)


def test_edge_vertex_is_a_zero_of_the_discriminant():
    c = conditions(-1.0, EDGE_VERTEX)
    np.testing.assert_allclose(c.discriminant, 0.0, rtol=0, atol=ZERO_ATOL)
    assert c.b1 > 0.0
    assert c.b0 > 0.0
    assert c.pitch > 0.0
    assert _disc_on_edge(EDGE_VERTEX + 1e-6) > 0.0 > _disc_on_edge(EDGE_VERTEX - 1e-6)
    root = brentq(_disc_on_edge, -0.3, -0.001, xtol=ROOT_XTOL)
    np.testing.assert_allclose(root, EDGE_VERTEX, rtol=0, atol=1e-14)
    np.testing.assert_allclose(DEBRA_DELP_EDGE_VERTEX, root, rtol=0, atol=1e-14)


def test_origin_vertex_is_where_pitch_and_b0_vanish():
    c = conditions(0.0, 0.0)
    assert c.pitch == 0.0
    assert c.b0 == 0.0
    assert c.b1 == 1.0


# ------------------------------------------------------------ discriminant curve

# The b1 > 0 branch exists for -1/3 < k_Y < 0 (beyond, 2 - sqrt(3 (1 - k_Y)) < 0
# and the formula gives the b1 < 0 branch instead; at -1/3 the curve reaches
# k_R = 0, where b1 = b0 = 0). Near -1/3 the formula's 2 - sqrt(...) cancels
# (relative error ~ eps / (2 - sqrt(...))), so the check stops at -0.3, where that
# factor is 0.025; the DeBra-Delp arc itself is at -0.146 .. -0.051 (factor >= 0.15).
CURVE_K_Y = np.concatenate(
    [np.linspace(DIAGONAL_VERTEX, EDGE_VERTEX, 201), np.linspace(-0.3, -0.01, 101)]
)


def test_discriminant_curve_zeros_the_discriminant():
    k_r = discriminant_curve_k_R(CURVE_K_Y)
    c = conditions(k_r, CURVE_K_Y)
    # Rounding relative to the size of the two cancelling terms, plus the formula's
    # own cancellation: u = 2 - sqrt(3 (1 - k_Y)) carries ~2 eps absolute error, so
    # k_R = u^2 / k_Y has ~4 eps / u relative error, and the discriminant moves by at
    # most ~2x that relative to its terms.
    scale = c.b1**2 + 4.0 * np.abs(c.b0)
    u = 2.0 - np.sqrt(3.0 * (1.0 - CURVE_K_Y))
    tol = ZERO_ATOL + 8.0 * EPS / u
    assert np.all(np.abs(c.discriminant / scale) <= tol)
    # On the arc proper the factor is >= 0.15: the plain bound holds there.
    np.testing.assert_allclose(c.discriminant[:201] / scale[:201], 0.0, rtol=0, atol=ZERO_ATOL)
    assert np.all(c.b1 > 0.0)
    assert np.all(k_r < 0.0)


def test_discriminant_curve_passes_through_the_vertices():
    np.testing.assert_allclose(
        discriminant_curve_k_R(DIAGONAL_VERTEX), DIAGONAL_VERTEX, rtol=0, atol=1e-14
    )
    np.testing.assert_allclose(discriminant_curve_k_R(EDGE_VERTEX), -1.0, rtol=0, atol=1e-14)


def test_discriminant_curve_separates_stable_from_oscillatory():
    k_y = np.linspace(DIAGONAL_VERTEX + 1e-3, EDGE_VERTEX - 1e-3, 50)
    k_r = discriminant_curve_k_R(k_y)
    assert np.all(classify(k_r + 1e-4, k_y) == Region.DEBRA_DELP)
    assert np.all(classify(k_r - 1e-4, k_y) == Region.UNSTABLE_ROLL_YAW_OSCILLATORY)
    assert np.all(classify(k_r, k_y) == Region.CRITICAL)


# ------------------------------------------------------------------ region areas

DEBRA_DELP_AREA_PUBLISHED = 0.079465  # docs/theory.md, Conventions, 6 decimals: +-5e-7


def _curve(k_y: float) -> float:
    # the arc of docs/theory.md, written out here (not the core's function).
    return (2.0 - math.sqrt(3.0 * (1.0 - k_y))) ** 2 / k_y


def test_debra_delp_area_by_quadrature():
    # Strip integral over k_Y: from the arc (then the edge k_R = -1) up to the diagonal.
    upper_arc, _ = quad(lambda x: x - _curve(x), DIAGONAL_VERTEX, EDGE_VERTEX, epsabs=1e-13)
    upper_edge, _ = quad(lambda x: x + 1.0, EDGE_VERTEX, 0.0, epsabs=1e-13)
    np.testing.assert_allclose(
        upper_arc + upper_edge, DEBRA_DELP_AREA_PUBLISHED, rtol=0, atol=5e-7
    )


def _area_bounds(region: Region, x_range, y_range, n: int) -> tuple[float, float]:
    """Lower/upper bounds on a region's area from classify on an (n+1)^2 node grid.

    A cell with all four corners inside is counted in the lower bound, one with any
    corner inside in the upper bound: the gap is the area of the cells the
    boundary crosses (~ perimeter * cell size), a resolution-justified tolerance.
    """
    x = np.linspace(*x_range, n + 1)
    y = np.linspace(*y_range, n + 1)
    inside = classify(y[:, None], x[None, :]) == region  # rows k_R, columns k_Y
    corners = np.stack([inside[:-1, :-1], inside[1:, :-1], inside[:-1, 1:], inside[1:, 1:]])
    cell = (x[1] - x[0]) * (y[1] - y[0])
    return float(corners.all(axis=0).sum() * cell), float(corners.any(axis=0).sum() * cell)


def test_lagrange_area():
    lo, hi = _area_bounds(Region.LAGRANGE, (0.0, 1.0), (0.0, 1.0), 1000)
    assert lo <= 0.5 <= hi
    assert hi - lo < 5e-3  # ~ perimeter 3.4 * cell 1e-3 (only the diagonal and the axis)


def test_debra_delp_area_by_grid():
    # The region lies in -0.146 <= k_Y <= 0, -1 <= k_R <= 0; a tight box gives a
    # fine grid: cells 2e-4 x 1e-3.
    lo, hi = _area_bounds(Region.DEBRA_DELP, (-0.2, 0.0), (-1.0, 0.0), 1000)
    assert lo <= DEBRA_DELP_AREA_PUBLISHED <= hi
    assert hi - lo < 2e-3  # ~2.5% of the area: the bounds really constrain it
    # No DeBra-Delp point outside the box.
    kr, ky = np.meshgrid(np.linspace(-1, 1, 401), np.linspace(-1, 1, 401), indexing="ij")
    codes = classify(kr, ky)
    dd = codes == Region.DEBRA_DELP
    assert np.all((ky[dd] > -0.2) & (ky[dd] < 0.0) & (kr[dd] < 0.0))
    lag = codes == Region.LAGRANGE
    assert np.all((ky[lag] > 0.0) & (kr[lag] > 0.0))


# ---------------------------------------------------------- special bodies

# A near-degenerate moment entering a ratio shifts it by ~its size: the dumbbell
# with I3 = 1e-6 has k_Y = 1 - 1e-6, so frequencies shift by O(1e-6) relative.
DUMBBELL_EPS = 1e-6
DUMBBELL_RTOL = 2.0 * DUMBBELL_EPS


@pytest.mark.parametrize("moments", [(7.0, 7.0, 7.0), (1 / 3, 1 / 3, 1 / 3), (1e-3,) * 3])
def test_sphere_is_critical(moments):
    k_R, k_Y = k_ratios(*moments)
    assert classify(k_R, k_Y) == Region.CRITICAL
    # No torque and no stiffness: pitch and one roll-yaw pair are zero (drift). The
    # other roll-yaw pair is +-i Omega: an inertially fixed tilt seen from the
    # rotating orbit frame turns once per orbit (b1 = 1, b0 = 0).
    roots = characteristic_roots(k_R, k_Y)
    np.testing.assert_array_equal(roots, [0, 0, 0, 0, 1j, -1j])
    oracle = linearized_eigenvalues(moments, 1.0)
    np.testing.assert_allclose(matched(roots, oracle), roots, rtol=0, atol=1e-12)


def test_dumbbell_limit_is_critical_with_sqrt3_and_2():
    # Exact limit I3 -> 0 with I1 = I2: (k_R, k_Y) = (0, 1).
    assert classify(0.0, 1.0) == Region.CRITICAL
    f = mode_summary(0.0, 1.0).frequency
    np.testing.assert_allclose(f, [math.sqrt(3.0), 0.0, 2.0], rtol=1e-15, atol=1e-15)
    np.testing.assert_array_equal(mode_summary(0.0, 1.0).growth_rate, 0.0)


def test_dumbbell_body_is_critical_with_sqrt3_and_2():
    moments = (1.0, 1.0, DUMBBELL_EPS)
    k_R, k_Y = k_ratios(*moments)
    assert classify(k_R, k_Y) == Region.CRITICAL
    f = mode_summary(k_R, k_Y).frequency
    np.testing.assert_allclose(f[0], math.sqrt(3.0), rtol=DUMBBELL_RTOL, atol=0)
    np.testing.assert_allclose(f[2], 2.0, rtol=DUMBBELL_RTOL, atol=0)
    np.testing.assert_allclose(f[1], 0.0, rtol=0, atol=1e-15)  # yaw neutral
    # The nonlinear oracle sees the same: +-sqrt(3) i, +-2 i, and a double zero.
    ev = np.sort(np.abs(linearized_eigenvalues(moments, 1.0).imag))
    np.testing.assert_allclose(
        ev[2:], [math.sqrt(3.0)] * 2 + [2.0] * 2, rtol=DUMBBELL_RTOL, atol=0
    )
    np.testing.assert_allclose(ev[:2], 0.0, rtol=0, atol=1e-6)


# --------------------------------------------------------------------- orbits

MU_EARTH = 398600.4418e9  # m^3/s^2, docs/theory.md, Conventions
R_EARTH = 6378.1363e3  # m
# A few ulps of the result: sqrt, power and division each round once.
ORBIT_RTOL = 1e-14


def test_builtin_bodies_match_physics_md():
    assert BODIES["earth"].mu_m3_s2 == MU_EARTH
    assert BODIES["earth"].radius_m == R_EARTH
    assert BODIES["moon"].mu_m3_s2 == 4902.800066e9
    assert BODIES["moon"].radius_m == 1737.4e3
    assert BODIES["mars"].mu_m3_s2 == 42828.37e9
    assert BODIES["mars"].radius_m == 3396.19e3


def test_orbit_rate_earth_500_km():
    r = R_EARTH + 500e3
    expected = math.sqrt(MU_EARTH / (r * r * r))
    got = float(orbit_rate(MU_EARTH, r))
    np.testing.assert_allclose(got, expected, rtol=ORBIT_RTOL, atol=0)
    # Independent number, computed offline: 1.1067836e-3 rad/s.
    np.testing.assert_allclose(got, 1.1067836e-3, rtol=1e-7, atol=0)
    # ISS-like period: ~94.6 min at 500 km.
    np.testing.assert_allclose(2.0 * math.pi / got / 60.0, 94.6, rtol=0, atol=0.05)


def test_geostationary_radius():
    # Sidereal day 86164.0905 s; the geostationary radius is 42164.17 km.
    r = float(radius_for_rate(MU_EARTH, rate_from_period(86164.0905)))
    np.testing.assert_allclose(r / 1e3, 42164.17, rtol=0, atol=0.01)


def test_rate_from_period():
    periods = np.array([5400.0, 5677.0, 86164.0905])
    rates = rate_from_period(periods)
    np.testing.assert_allclose(rates * periods, 2.0 * math.pi, rtol=ORBIT_RTOL, atol=0)


def test_mean_motion_unit():
    # TLE mean motion in rev/day: one rev/day is 2 pi / 86400 rad/s.
    quantity, factor = ORBIT_SIZE_KEYS["mean_motion_rev_per_day"]
    assert quantity == "mean_motion_rad_s"
    np.testing.assert_allclose(factor, 7.27220521664304e-5, rtol=ORBIT_RTOL, atol=0)


def test_circular_orbit_agrees_for_every_size_quantity():
    """One orbit given four ways resolves to one rate and radius; below ground is not valid."""
    earth = BODIES["earth"]
    altitude = np.array([300e3, 500e3, 2000e3, 35786e3])
    radius = earth.radius_m + altitude
    omega = np.sqrt(earth.mu_m3_s2 / radius**3)  # Kepler's third law, written out
    period = 2.0 * math.pi / omega
    for size, value in (
        ("altitude_m", altitude),
        ("radius_m", radius),
        ("period_s", period),
        ("mean_motion_rad_s", omega),
    ):
        o = circular_orbit(earth.mu_m3_s2, size, value, earth.radius_m)
        np.testing.assert_allclose(o.omega_rad_s, omega, rtol=ORBIT_RTOL, atol=0)
        np.testing.assert_allclose(o.radius_m, radius, rtol=ORBIT_RTOL, atol=0)
        assert o.valid.all()
    low = circular_orbit(earth.mu_m3_s2, "radius_m", [earth.radius_m, 6000e3], earth.radius_m)
    assert not low.valid.any()
    assert circular_orbit(earth.mu_m3_s2, "period_s", [0.0, -1.0, np.inf]).valid.tolist() == [
        False,
        False,
        False,
    ]


@pytest.mark.parametrize("body", sorted(BODIES))
def test_radius_rate_round_trip(body):
    mu = BODIES[body].mu_m3_s2
    radii = BODIES[body].radius_m + np.array([100e3, 500e3, 2000e3, 36000e3])
    rates = orbit_rate(mu, radii)
    np.testing.assert_allclose(radius_for_rate(mu, rates), radii, rtol=ORBIT_RTOL, atol=0)
    np.testing.assert_allclose(
        orbit_rate(mu, radius_for_rate(mu, rates)), rates, rtol=ORBIT_RTOL, atol=0
    )
    # Kepler's third law, the dimensionless way: Omega^2 R^3 / mu = 1.
    np.testing.assert_allclose(rates**2 * radii**3 / mu, 1.0, rtol=ORBIT_RTOL, atol=0)
