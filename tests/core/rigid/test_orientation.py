"""The axis assignment to fly: each assignment's region and margin, the recommended one."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ggstab.core.rigid.classifier import classify
from ggstab.core.rigid.orientation import PERMUTATIONS, orientation_table, recommend
from ggstab.core.rigid.ratios import k_ratios
from ggstab.core.rigid.regions import Region

moment = st.floats(min_value=1.0, max_value=1000.0)
# Distinct moments, and not a near-flat plate: k_Y - k_R = (I1 - I3)(I1 + I3 - I2) /
# (I1 I3), so the classifier's 1e-9 critical band around the pitch diagonal is a
# band of relative width ~1e-9 / (relative plate defect) in I1 - I3. Gaps and
# triangle slack of 1e-4 keep every condition >= ~1e-8, outside the band (see the
# flat-plate tests for what happens inside it).
REL_GAP = 1e-4
distinct_bodies = st.tuples(moment, moment, moment).filter(
    lambda m: (
        sum(m) - 2.0 * max(m) > REL_GAP * max(m)
        and min(abs(m[0] - m[1]), abs(m[1] - m[2]), abs(m[0] - m[2])) > REL_GAP * max(m)
    )
)

PSIAKI = (95.0, 110.0, 20.0)


# Shuttle-like: long axis b1 (smallest moment), b2 and b3 large and close.
SHUTTLE = (1.3e6, 9.0e6, 9.4e6)


def _lagrange_assignment(moments) -> tuple[int, int, int]:
    # The Conventions of docs/theory.md: Lagrange needs I2 > I1 > I3: largest moment on pitch
    # (orbit normal), intermediate on roll (along-track), smallest on yaw (radial).
    smallest, middle, largest = (int(i) for i in np.argsort(moments))
    return (middle, largest, smallest)


def test_psiaki_identity_is_lagrange_and_recommended():
    k_R, k_Y, codes, margins = orientation_table(PSIAKI)
    assert PERMUTATIONS[0] == (0, 1, 2)
    assert codes[0] == Region.LAGRANGE
    assert recommend(codes, margins) == 0
    assert _lagrange_assignment(PSIAKI) == (0, 1, 2)
    # The table's ratios for the identity are the body's own.
    np.testing.assert_allclose([k_R[0], k_Y[0]], k_ratios(*PSIAKI), rtol=1e-15, atol=0)


def test_shuttle_like_body_flies_largest_on_pitch():
    _, _, codes, margins = orientation_table(SHUTTLE)
    best = int(recommend(codes, margins))
    # b3 (9.4e6) on pitch, b2 (9.0e6) on roll, b1 (1.3e6, the long axis) on yaw:
    # the long axis points along the local vertical.
    assert PERMUTATIONS[best] == (1, 2, 0) == _lagrange_assignment(SHUTTLE)
    assert codes[best] == Region.LAGRANGE
    assert np.sum(codes == Region.LAGRANGE) == 1
    i1, i2, i3 = (SHUTTLE[i] for i in PERMUTATIONS[best])
    assert i2 > i1 > i3


def test_lagrange_beats_a_debra_delp_assignment():
    body = (150.0, 99.0, 102.0)  # as given: (k_Y, k_R) = (-0.02, -0.5), DeBra-Delp
    _, _, codes, margins = orientation_table(body)
    assert codes[0] == Region.DEBRA_DELP
    best = int(recommend(codes, margins))
    assert PERMUTATIONS[best] == _lagrange_assignment(body) == (2, 0, 1)
    assert codes[best] == Region.LAGRANGE


@pytest.mark.parametrize(
    "body", [(5.0, 5.0, 5.0), (100.0, 100.0, 50.0), (100.0, 100.0, 150.0), (100.0, 50.0, 100.0)]
)
def test_degenerate_bodies_have_no_stable_assignment(body):
    # Lagrange needs I2 > I1 > I3 and DeBra-Delp I1 > I3 > I2, both strict: with two
    # equal moments every otherwise-stable assignment sits on a boundary (a zero
    # pitch stiffness or a zero k_R), so is critical, not stable.
    _, _, codes, margins = orientation_table(body)
    assert not np.any((codes == Region.LAGRANGE) | (codes == Region.DEBRA_DELP))
    assert np.any(codes == Region.CRITICAL)
    assert recommend(codes, margins) == -1


def test_recommend_on_synthetic_tables():
    L, D, C, U = (
        int(Region.LAGRANGE),
        int(Region.DEBRA_DELP),
        int(Region.CRITICAL),
        int(Region.UNSTABLE_PITCH),
    )
    # Lagrange wins over a DeBra-Delp with a larger margin.
    assert recommend([D, U, L, U, U, U], [0.9, -0.1, 0.01, -0.1, -0.2, -0.3]) == 2
    # Among DeBra-Delp assignments, the largest margin.
    assert recommend([D, U, D, U, C, U], [0.01, -0.1, 0.03, -0.1, 0.0, -0.3]) == 2
    # Nothing stable: -1, even with critical ones.
    assert recommend([C, U, U, C, U, U], [0.0, -0.1, -0.2, 0.0, -0.2, -0.3]) == -1
    batched = recommend([[D, U, L, U, U, U], [C] * 6], [[0.1] * 6, [0.0] * 6])
    assert batched.shape == (2,)
    assert batched.tolist() == [2, -1]


def test_orientation_table_batched():
    bodies = np.array([PSIAKI, SHUTTLE, (5.0, 5.0, 5.0)])
    k_R, k_Y, codes, margins = orientation_table(bodies)
    assert k_R.shape == k_Y.shape == codes.shape == margins.shape == (3, 6)
    assert recommend(codes, margins).tolist() == [0, 3, -1]
    for n, body in enumerate(bodies):
        for j, perm in enumerate(PERMUTATIONS):
            kr, ky = k_ratios(*(body[i] for i in perm))
            assert codes[n, j] == classify(kr, ky)


@given(m=distinct_bodies)
def test_every_distinct_body_has_exactly_one_lagrange_assignment(m):
    _, _, codes, margins = orientation_table(m)
    assert np.sum(codes == Region.LAGRANGE) == 1
    best = int(recommend(codes, margins))
    assert codes[best] == Region.LAGRANGE
    assert PERMUTATIONS[best] == _lagrange_assignment(m)


def test_flat_plate_flies_normal_on_the_orbit_normal():
    # A flat plate (I2 = I1 + I3, a real body on the closed square) with its normal
    # on the orbit normal and the larger in-plane moment along-track satisfies
    # I2 > I1 > I3 strictly: Lagrange by docs/theory.md, Conventions, and the nonlinear oracle's
    # linearization has distinct imaginary roots +-1.2247i, +-i, +-2i
    # (test_against_linearization). Its identity assignment should be recommended.
    body = (3.0, 4.0, 1.0)
    _, _, codes, margins = orientation_table(body)
    assert _lagrange_assignment(body) == (0, 1, 2)
    assert codes[0] == Region.LAGRANGE
    assert recommend(codes, margins) == 0
