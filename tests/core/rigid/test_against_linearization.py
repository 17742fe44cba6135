"""The closed-form roots and regions against a numerical linearization of the full model.

The oracle (``tests/oracle.py``) integrates nothing from the core: it linearizes the
nonlinear Euler + 3-2-1 kinematics equations by complex step and takes eigenvalues.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from oracle import (
    equilibrium_state,
    jacobi_integral,
    jacobian,
    linearized_eigenvalues,
    linearized_modes,
    matched,
    rhs,
    rhs_real,
)
from scipy.integrate import solve_ivp

from ggstab.core.rigid.classifier import classify
from ggstab.core.rigid.margin import stability_margin
from ggstab.core.rigid.ratios import k_pitch, k_ratios
from ggstab.core.rigid.regions import REGIONS, Region
from ggstab.core.rigid.roots import characteristic_roots

# Complex-step Jacobians are exact to rounding and the test roots are distinct and
# well separated, so eigvals is accurate to a few ulps of the largest root; 1e-10
# relative leaves four orders of headroom and still catches any wrong coefficient
# (a wrong factor in b1 or b0 moves roots by >1e-2).
EIG_RTOL = 1e-10
# Absolute floor, in units of Omega: real parts that are exactly 0 come out as
# ~1e-19 * Omega from eigvals.
EIG_ATOL_OVER_OMEGA = 1e-10
# Central differences carry O(h^2) ~ 1e-10 truncation and O(eps/h) ~ 1e-11 rounding:
# their Jacobian only has to agree with the complex-step one to ~1e-8.
CENTRAL_RTOL = 1e-7
# A rate over Omega below this is "zero" for the oracle: rounding in eigvals of a
# 6x6 with O(1) entries is ~1e-15, near-boundary (margin >= 1e-3) growth rates are
# >= ~1e-3, so 1e-8 separates them with margin both ways.
GROWTH_TOL = 1e-8
# Hypothesis keeps only points this far (in k units) from every boundary.
MIN_MARGIN = 1e-3
# ... and, for root-by-root comparison, roots at least this far apart (relative).
SEPARATION = 1e-3

OMEGAS = (1.0, 0.0011)  # a unit rate and a LEO-like rate (rad/s)

# (label, (I1, I2, I3) roll/pitch/yaw moments, expected region). All moments
# distinct and non-zero; the (k_Y, k_R) of each is in the comment, worked out by
# hand from I1 : I2 : I3 = (1 - k_R) : (1 - k_R k_Y) : (1 - k_Y).
CASES = [
    # (0.8, 0.647): I2 > I1 > I3.
    ("lagrange", (300.0, 410.0, 170.0), Region.LAGRANGE),
    # Psiaki's body, (0.947, 0.75).
    ("lagrange-psiaki", (95.0, 110.0, 20.0), Region.LAGRANGE),
    # (-0.02, -0.5): thin sliver next to the k_Y = 0 axis.
    ("debra-delp-axis", (150.0, 99.0, 102.0), Region.DEBRA_DELP),
    # (-0.1, -0.2): between the discriminant arc (k_R = -0.336) and the diagonal.
    ("debra-delp-arc", (120.0, 98.0, 110.0), Region.DEBRA_DELP),
    # (0.3, 0.6): roll-yaw fine, I1 < I3.
    ("pitch", (40.0, 82.0, 70.0), Region.UNSTABLE_PITCH),
    # (0.5, -0.3): b0 < 0, pitch fine.
    ("roll-yaw-divergent", (130.0, 115.0, 50.0), Region.UNSTABLE_ROLL_YAW_DIVERGENT),
    # (-0.4, 0.5): b0 < 0 and I1 < I3.
    ("pitch+divergent-b0", (50.0, 120.0, 140.0), Region.UNSTABLE_PITCH_ROLL_YAW_DIVERGENT),
    # (-0.9, -0.01): b0 > 0 but b1 < 0 with b1^2 > 4 b0: two real lambda^2 > 0.
    ("pitch+divergent-b1", (101.0, 99.1, 190.0), Region.UNSTABLE_PITCH_ROLL_YAW_DIVERGENT),
    # (-0.3, -0.8): b1^2 < 4 b0, pitch fine.
    ("roll-yaw-oscillatory", (180.0, 76.0, 130.0), Region.UNSTABLE_ROLL_YAW_OSCILLATORY),
    # (-0.8, -0.3): b1^2 < 4 b0 and I1 < I3.
    ("pitch+oscillatory", (130.0, 76.0, 180.0), Region.UNSTABLE_PITCH_ROLL_YAW_OSCILLATORY),
]
CASE_IDS = [c[0] for c in CASES]


def _core_roots(moments: tuple[float, float, float], omega: float) -> np.ndarray:
    return characteristic_roots(*k_ratios(*moments), k_P=k_pitch(*moments)) * omega


@pytest.mark.parametrize("omega", OMEGAS)
@pytest.mark.parametrize(("label", "moments", "region"), CASES, ids=CASE_IDS)
def test_equilibrium_is_an_equilibrium(label, moments, region, omega):
    f = rhs(equilibrium_state(omega), moments, omega)
    # Every term vanishes identically at the equilibrium (cross products of parallel
    # vectors, zero relative rate), so only rounding can remain.
    np.testing.assert_allclose(f, 0.0, rtol=0, atol=1e-15 * omega)


@pytest.mark.parametrize(("label", "moments", "region"), CASES, ids=CASE_IDS)
def test_complex_step_agrees_with_central_differences(label, moments, region):
    omega = 0.0011
    cs = jacobian(moments, omega)
    cd = jacobian(moments, omega, method="central")
    scale = np.abs(cs).max()
    np.testing.assert_allclose(cd, cs, rtol=CENTRAL_RTOL, atol=CENTRAL_RTOL * scale)


@pytest.mark.parametrize(
    ("label", "moments", "region"),
    [CASES[0], CASES[2], CASES[5]],
    ids=[CASES[0][0], CASES[2][0], CASES[5][0]],
)
def test_oracle_conserves_the_jacobi_integral(label, moments, region):
    # Self-check of the oracle: torque and kinematics must agree with the energy-like
    # integral of the rotating frame. Start 0.1 rad / 0.1 Omega off equilibrium.
    omega = 1.0
    x0 = equilibrium_state(omega) + np.array([0.1, -0.08, 0.05, 0.02, -0.03, 0.04])
    sol = solve_ivp(
        lambda t, x: rhs_real(x, moments, omega),
        (0.0, 4.0 * np.pi),
        x0,
        method="DOP853",
        rtol=1e-11,
        atol=1e-12,
        dense_output=False,
    )
    assert sol.success
    e = np.array([jacobi_integral(x, moments, omega) for x in sol.y.T])
    # DOP853 at rtol 1e-11 over two orbits keeps E to ~1e-11 of the moment scale; a
    # wrong torque sign or kinematic term changes E at O(0.1 * moment scale) here.
    np.testing.assert_allclose(e, e[0], rtol=0, atol=1e-8 * max(moments))


@pytest.mark.parametrize("omega", OMEGAS)
@pytest.mark.parametrize(("label", "moments", "region"), CASES, ids=CASE_IDS)
def test_roots_match_oracle(label, moments, region, omega):
    expected = linearized_eigenvalues(moments, omega)
    got = matched(expected, _core_roots(moments, omega))
    np.testing.assert_allclose(got, expected, rtol=EIG_RTOL, atol=EIG_ATOL_OVER_OMEGA * omega)


def _oracle_failure_modes(moments: tuple[float, float, float]) -> set[str]:
    values, is_pitch = linearized_modes(moments, 1.0)
    modes = set()
    for lam, pitch in zip(values, is_pitch, strict=True):
        if lam.real <= GROWTH_TOL:
            continue
        if pitch:
            modes.add("pitch")
        elif abs(lam.imag) <= GROWTH_TOL:
            modes.add("roll-yaw-divergent")
        else:
            modes.add("roll-yaw-oscillatory")
    return modes


@pytest.mark.parametrize(("label", "moments", "region"), CASES, ids=CASE_IDS)
def test_classification_matches_oracle(label, moments, region):
    code = Region(int(classify(*k_ratios(*moments))))
    assert code == region
    # Failure modes read off the oracle's eigenvalues and eigenvectors, not from
    # the closed-form conditions.
    assert set(REGIONS[code].failure_modes) == _oracle_failure_modes(moments)
    max_re = linearized_eigenvalues(moments, 1.0).real.max()
    if REGIONS[code].stable:
        assert max_re < GROWTH_TOL
        i1, i2, i3 = moments
        # docs/theory.md, Conventions: Lagrange iff I2 > I1 > I3; DeBra-Delp iff I1 > I3 > I2.
        lagrange = i2 > i1 > i3
        assert (code == Region.LAGRANGE) == lagrange
        assert (code == Region.DEBRA_DELP) == (i1 > i3 > i2)
    else:
        assert max_re > GROWTH_TOL


def _triangle(m: tuple[float, float, float]) -> bool:
    a, b, c = m
    return a < b + c and b < a + c and c < a + b


moment = st.floats(min_value=1.0, max_value=1000.0, allow_nan=False, allow_infinity=False)
valid_moments = st.tuples(moment, moment, moment).filter(_triangle)


@given(moments=valid_moments, omega=st.sampled_from(OMEGAS))
def test_classify_sign_agrees_with_oracle(moments, omega):
    k_R, k_Y = k_ratios(*moments)
    margin = float(stability_margin(k_R, k_Y))
    assume(abs(margin) >= MIN_MARGIN)
    code = int(classify(k_R, k_Y))
    max_re = linearized_eigenvalues(moments, omega).real.max() / omega
    if REGIONS[Region(code)].stable:
        assert max_re < GROWTH_TOL
    else:
        assert max_re > GROWTH_TOL


@given(moments=valid_moments)
def test_roots_match_oracle_everywhere(moments):
    # Away from repeated roots eigenvalues are well conditioned, so the comparison
    # holds to nearly the accuracy of the fixed cases.
    k_R, k_Y = k_ratios(*moments)
    assume(abs(float(stability_margin(k_R, k_Y))) >= MIN_MARGIN)
    expected = linearized_eigenvalues(moments, 1.0)
    # Unstable points far from every stable region can still sit on a repeated
    # root (the discriminant curve continues into the pitch-unstable part of the
    # third quadrant; k_R = 0 with k_Y < 0 has a double zero). There eigenvalues
    # are only sqrt(eps)-accurate, so keep roots separated by 1e-3 of the largest.
    gaps = np.abs(expected[:, None] - expected[None, :]) + np.diag(np.full(6, np.inf))
    assume(gaps.min() >= SEPARATION * np.abs(expected).max())
    got = matched(expected, characteristic_roots(k_R, k_Y))
    # Relative to the largest root: a mode close to a boundary has a small root
    # whose absolute error is set by the O(1) entries of the Jacobian.
    scale = np.abs(expected).max()
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9 * scale)


# Flat plates with the normal on the orbit normal: I2 = I1 + I3 exactly. Every such
# plate has (k_R, k_Y) = (1, 1), whatever I1 and I3 are, because
# k_Y - k_R = (I1 - I3)(I1 + I3 - I2) / (I1 I3) vanishes on the plate; pitch
# stiffness 3 Omega^2 (I1 - I3) does not. Their stability follows I1 vs I3.
FLAT_PLATES = [
    # I2 > I1 > I3: Lagrange. Oracle: +-sqrt(1.5) i (pitch), +-i, +-2i, distinct.
    ((3.0, 4.0, 1.0), Region.LAGRANGE),
    # I1 < I3: pitch divergent, +-sqrt(1.5) real; roll-yaw still +-i, +-2i.
    ((1.0, 4.0, 3.0), Region.UNSTABLE_PITCH),
]


@pytest.mark.parametrize(("moments", "region"), FLAT_PLATES, ids=["lagrange", "pitch"])
def test_flat_plate_normal_to_orbit_matches_oracle(moments, region):
    expected = linearized_eigenvalues(moments, 1.0)
    # The ratios alone land on the corner (1, 1) and cannot decide pitch: critical.
    assert classify(*k_ratios(*moments)) == Region.CRITICAL
    assert classify(*k_ratios(*moments), k_P=k_pitch(*moments)) == region
    assert set(REGIONS[region].failure_modes) == _oracle_failure_modes(moments)
    got = matched(expected, _core_roots(moments, 1.0))
    np.testing.assert_allclose(got, expected, rtol=EIG_RTOL, atol=EIG_ATOL_OVER_OMEGA)
