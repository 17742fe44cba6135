"""Property tests of the core: ratios, roots, classification, margin, broadcasting."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from oracle import matched

from ggstab.core.rigid.classifier import classify
from ggstab.core.rigid.conditions import conditions
from ggstab.core.rigid.margin import stability_margin
from ggstab.core.rigid.ratios import (
    is_physical,
    k_pitch,
    k_pitch_from_ratios,
    k_ratios,
    moments_from_ratios,
)
from ggstab.core.rigid.regions import REGIONS, Region
from ggstab.core.rigid.roots import characteristic_roots, mode_roots

EPS = np.finfo(np.float64).eps

# ----------------------------------------------------------------- strategies


def _triangle(m: tuple[float, float, float]) -> bool:
    a, b, c = m
    return a < b + c and b < a + c and c < a + b


moment = st.floats(min_value=1.0, max_value=1000.0, allow_nan=False, allow_infinity=False)
valid_moments = st.tuples(moment, moment, moment).filter(_triangle)
# Bodies that do not exist: one moment exceeds the sum of the other two by 1%.
impossible_moments = st.tuples(moment, moment, moment).filter(
    lambda m: max(m) > 1.01 * (sum(m) - max(m))
)
unit = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False)
wide = st.floats(min_value=-1.5, max_value=1.5, allow_nan=False)
# (k_Y, k_R) points concentrated on the DeBra-Delp sliver and its surroundings, so
# the discriminant arc is exercised often.
near_dd = st.tuples(
    st.floats(min_value=-0.25, max_value=0.05), st.floats(min_value=-1.0, max_value=0.05)
)
plane = st.tuples(unit, unit)
k_point = st.one_of(plane, near_dd)
# The corners (1, 1) and (-1, -1) have I2 = 0: k_P = 0/0 is nan by design
# (k_pitch_from_ratios); root properties are tested off them.
root_point = k_point.filter(lambda p: p[0] * p[1] != 1.0)

# Hypothesis keeps only points this far (in k units) from every boundary when a
# property holds only strictly inside a region.
MIN_MARGIN = 1e-3
# A real part below this (over Omega) is round-off: roots are closed-form, with
# ~1e-16 error, and a point >= MIN_MARGIN from every boundary that is unstable grows
# at >= ~1e-3 (pitch: sqrt(3 k_P); roll-yaw: sqrt of a condition >= ~1e-3).
REAL_PART_TOL = 1e-9


def _ratio_atol(m: tuple[float, float, float]) -> float:
    # k = (a - b) / c: each of a - b and the division round once, so the absolute
    # error is a few eps * (|a| + |b|) / c; bound it over both ratios.
    return 8.0 * EPS * sum(m) / min(m)


# ------------------------------------------------------------------ ratios


@given(m=valid_moments, scale=st.floats(min_value=1e-3, max_value=1e3))
def test_ratios_are_scale_invariant(m, scale):
    k_R, k_Y = k_ratios(*m)
    s_R, s_Y = k_ratios(*(scale * x for x in m))
    atol = _ratio_atol(m) * 2.0  # rounding of the scaled moments adds one more eps each
    np.testing.assert_allclose(s_R, k_R, rtol=0, atol=atol)
    np.testing.assert_allclose(s_Y, k_Y, rtol=0, atol=atol)
    np.testing.assert_allclose(k_pitch(*(scale * x for x in m)), k_pitch(*m), rtol=0, atol=atol)


@given(m=valid_moments, power=st.integers(min_value=-20, max_value=20))
def test_ratios_are_exactly_invariant_under_power_of_two_scaling(m, power):
    # Multiplying by 2**p is exact in binary floating point: bitwise equal ratios.
    s = 2.0**power
    assert k_ratios(*(s * x for x in m)) == k_ratios(*m)
    assert k_pitch(*(s * x for x in m)) == k_pitch(*m)


@given(m=valid_moments)
def test_real_bodies_have_ratios_in_the_unit_square(m):
    k_R, k_Y = k_ratios(*m)
    assert abs(k_R) <= 1.0
    assert abs(k_Y) <= 1.0
    assert abs(k_pitch(*m)) <= 1.0
    assert is_physical(k_R, k_Y)
    assert classify(k_R, k_Y) != Region.NONPHYSICAL
    assert not np.isnan(stability_margin(k_R, k_Y))


@given(m=impossible_moments)
def test_impossible_bodies_are_nonphysical(m):
    # docs/theory.md: a body violating the triangle inequality does not exist. If
    # I1 > I2 + I3 then |k_R| > 1; if I3 > I1 + I2 then |k_Y| > 1; if I2 > I1 + I3
    # both: the square |k| <= 1 catches every such body.
    k_R, k_Y = k_ratios(*m)
    assert max(abs(k_R), abs(k_Y)) > 1.0
    assert not is_physical(k_R, k_Y)
    assert classify(k_R, k_Y) == Region.NONPHYSICAL
    assert math.isnan(stability_margin(k_R, k_Y))


@given(
    k_R=st.floats(min_value=-0.999, max_value=0.999),
    k_Y=st.floats(min_value=-0.999, max_value=0.999),
)
def test_moments_from_ratios_round_trip(k_R, k_Y):
    m = moments_from_ratios(k_R, k_Y)
    assert m.shape == (3,)
    assert np.all(m > 0.0)
    np.testing.assert_allclose(m.sum(), 1.0, rtol=4 * EPS, atol=0)
    assert _triangle(tuple(m))
    back_R, back_Y = k_ratios(*m)
    # Differences like I2 - I1 = k_R (1 - k_Y) / sum lose up to eps / (1 - |k|):
    # with |k| <= 0.999 that is <= ~1e-12.
    atol = 16.0 * EPS / (1.0 - max(abs(k_R), abs(k_Y)))
    np.testing.assert_allclose(back_R, k_R, rtol=0, atol=atol)
    np.testing.assert_allclose(back_Y, k_Y, rtol=0, atol=atol)


@given(m=valid_moments)
def test_moments_from_ratios_recovers_the_body_up_to_scale(m):
    k_R, k_Y = k_ratios(*m)
    got = moments_from_ratios(k_R, k_Y)
    expected = np.array(m) / sum(m)
    # The ratios' rounding passes into (1 - k_R, 1 - k_R k_Y, 1 - k_Y) with a factor
    # <= 2 and the normalization divides by their sum 3 - k_R - k_Y - k_R k_Y.
    total = 3.0 - k_R - k_Y - k_R * k_Y
    np.testing.assert_allclose(got, expected, rtol=0, atol=4.0 * _ratio_atol(m) / total)


@given(m=valid_moments)
def test_k_pitch_identity(m):
    # k_P = (I1 - I3) / I2 from the moments must equal (k_Y - k_R) / (1 - k_R k_Y)
    # from the ratios (docs/theory.md, Conventions). 1 - k_R k_Y >= ~1/1000 here, so the ratio form
    # amplifies the ratios' rounding by at most ~that.
    k_R, k_Y = k_ratios(*m)
    atol = 4.0 * _ratio_atol(m) / (1.0 - k_R * k_Y)
    np.testing.assert_allclose(k_pitch_from_ratios(k_R, k_Y), k_pitch(*m), rtol=0, atol=atol)


# ------------------------------------------------------------------- roots


@given(p=root_point)
def test_roots_come_in_plus_minus_pairs(p):
    k_Y, k_R = p
    roots = characteristic_roots(k_R, k_Y)
    assert roots.shape == (6,)
    np.testing.assert_allclose(matched(roots, -roots), roots, rtol=1e-12, atol=1e-15)
    # The representative of each pair has Re >= 0 (and Im >= 0 on the imaginary axis).
    m = mode_roots(k_R, k_Y)
    assert np.all(m.real >= 0.0)
    assert np.all((m.real > 0.0) | (m.imag >= 0.0))


def _check_root_signs(k_R: float, k_Y: float) -> None:
    assume(abs(float(stability_margin(k_R, k_Y))) >= MIN_MARGIN)
    code = Region(int(classify(k_R, k_Y)))
    roots = characteristic_roots(k_R, k_Y)
    if REGIONS[code].stable:
        np.testing.assert_allclose(roots.real, 0.0, rtol=0, atol=REAL_PART_TOL)
        # ... and distinct: six different frequencies.
        gaps = np.abs(roots[:, None] - roots[None, :]) + np.diag(np.full(6, np.inf))
        assert gaps.min() > 0.0
    else:
        assert roots.real.max() > REAL_PART_TOL


@given(p=root_point)
def test_stable_points_have_imaginary_roots_and_unstable_grow(p):
    _check_root_signs(p[1], p[0])


@given(m=valid_moments)
def test_root_signs_for_bodies(m):
    _check_root_signs(*k_ratios(*m))


# ------------------------------------------------------------ broadcasting

SHAPES = [(), (7,), (3, 4)]


@pytest.mark.parametrize("shape", SHAPES)
def test_broadcasting_same_shapes(shape):
    rng = np.random.default_rng(1)
    k_R = rng.uniform(-1, 1, shape)
    k_Y = rng.uniform(-1, 1, shape)
    assert classify(k_R, k_Y).shape == shape
    assert classify(k_R, k_Y).dtype == np.int8
    assert stability_margin(k_R, k_Y).shape == shape
    assert characteristic_roots(k_R, k_Y).shape == (*shape, 6)
    assert mode_roots(k_R, k_Y).shape == (*shape, 3)
    for field in conditions(k_R, k_Y):
        assert np.shape(field) == shape
    # Element by element the same as scalar calls.
    flat_R, flat_Y = np.ravel(k_R), np.ravel(k_Y)
    codes = np.ravel(classify(k_R, k_Y))
    margins = np.ravel(stability_margin(k_R, k_Y))
    roots = characteristic_roots(k_R, k_Y).reshape(-1, 6)
    for i in range(flat_R.size):
        assert codes[i] == classify(flat_R[i], flat_Y[i])
        np.testing.assert_array_equal(margins[i], stability_margin(flat_R[i], flat_Y[i]))
        np.testing.assert_array_equal(roots[i], characteristic_roots(flat_R[i], flat_Y[i]))


def test_broadcasting_mixed_shapes():
    k_R = np.linspace(-1, 1, 5)[:, None]
    k_Y = np.linspace(-1, 1, 4)
    assert classify(k_R, k_Y).shape == (5, 4)
    assert stability_margin(k_R, k_Y).shape == (5, 4)
    assert characteristic_roots(k_R, k_Y).shape == (5, 4, 6)
    assert all(np.shape(f) == (5, 4) for f in conditions(k_R, k_Y))
    assert classify(0.5, k_Y).shape == (4,)
    assert stability_margin(k_R, 0.5).shape == (5, 1)
    assert characteristic_roots([0.1, 0.2], 0.5).shape == (2, 6)


# -------------------------------------------------------- critical boundaries

DIAGONAL_VERTEX = (3.0 * math.sqrt(5.0) - 7.0) / 2.0  # docs/theory.md, Conventions
EDGE_VERTEX = math.sqrt(6.0) - 2.5

ON_BOUNDARY = (
    # (k_R, k_Y): the stability boundaries of the two regions, exactly.
    [(0.0, y) for y in np.linspace(0.0, 1.0, 11)]  # Lagrange: k_R = 0
    + [(k, k) for k in np.linspace(0.0, 1.0, 11)]  # Lagrange: pitch diagonal
    + [(r, 0.0) for r in np.linspace(-1.0, 0.0, 11)]  # DeBra-Delp: k_Y = 0
    + [(k, k) for k in (-0.14, -0.1, -0.05, -0.01, -1e-300)]  # DeBra-Delp diagonal
)


@pytest.mark.parametrize(("k_R", "k_Y"), ON_BOUNDARY)
def test_exact_boundary_is_critical_with_atol_zero(k_R, k_Y):
    assert classify(k_R, k_Y, atol=0.0) == Region.CRITICAL
    assert classify(k_R, k_Y) == Region.CRITICAL
    assert stability_margin(k_R, k_Y, atol=0.0) == 0.0


@pytest.mark.parametrize(
    ("k_R", "k_Y", "inside", "outside"),
    [
        # A 1e-12 step off a boundary: stable / unstable with atol = 0, critical with
        # the default band (CRITICAL_ATOL = 1e-9).
        (1e-12, 0.5, Region.LAGRANGE, None),
        (-1e-12, 0.5, None, Region.UNSTABLE_ROLL_YAW_DIVERGENT),
        (0.5 - 1e-12, 0.5, Region.LAGRANGE, None),
        (0.5 + 1e-12, 0.5, None, Region.UNSTABLE_PITCH),
        (-0.5, -1e-12, Region.DEBRA_DELP, None),
        (-0.5, 1e-12, None, Region.UNSTABLE_ROLL_YAW_DIVERGENT),
        (-0.1 - 1e-12, -0.1, Region.DEBRA_DELP, None),
        (-0.1 + 1e-12, -0.1, None, Region.UNSTABLE_PITCH),
    ],
)
def test_near_boundary_atol_zero_versus_default(k_R, k_Y, inside, outside):
    expected = inside if inside is not None else outside
    assert classify(k_R, k_Y, atol=0.0) == expected
    assert classify(k_R, k_Y) == Region.CRITICAL


@pytest.mark.parametrize(
    ("k_R", "k_Y", "expected"),
    [
        # On an axis or the diagonal but another condition fails: unstable wins.
        (0.0, -0.2, Region.UNSTABLE_PITCH),  # b0 = 0 but k_Y < k_R
        # b0 = 0 and b1 = -0.5 < 0: lambda^2 = 0.5 > 0 as well as pitch.
        (0.0, -0.5, Region.UNSTABLE_PITCH_ROLL_YAW_DIVERGENT),
        (0.5, 0.0, Region.UNSTABLE_PITCH),  # b0 = 0 but k_Y < k_R
        (-0.5, -0.5, Region.UNSTABLE_ROLL_YAW_OSCILLATORY),  # pitch 0, b1^2 < 4 b0
        (-0.9, -0.9, Region.UNSTABLE_ROLL_YAW_OSCILLATORY),
    ],
)
def test_zero_condition_with_a_violated_one_is_unstable(k_R, k_Y, expected):
    assert classify(k_R, k_Y, atol=0.0) == expected
    assert classify(k_R, k_Y) == expected


def test_nonphysical_points():
    assert classify(1.5, 0.0) == Region.NONPHYSICAL
    assert classify(0.0, -1.0 - 1e-6) == Region.NONPHYSICAL
    assert classify(np.nan, 0.5) == Region.NONPHYSICAL
    # The closed square is physical (flat plates and rods).
    assert classify(-1.0, -0.03) == Region.DEBRA_DELP
    assert classify(0.5, 1.0) == Region.LAGRANGE


# ------------------------------------------------------------------ margin


@given(p=st.tuples(wide, wide))
def test_margin_sign_follows_the_region(p):
    k_Y, k_R = p
    code = Region(int(classify(k_R, k_Y)))
    margin = float(stability_margin(k_R, k_Y))
    if code == Region.NONPHYSICAL:
        assert math.isnan(margin)
    elif code == Region.CRITICAL:
        assert margin == 0.0
    elif REGIONS[code].stable:
        assert margin > 0.0
    else:
        assert margin < 0.0


@given(k=unit, which=st.sampled_from(["lagrange-axis", "lagrange-diag", "dd-axis", "dd-diag"]))
def test_margin_is_zero_on_the_boundary(k, which):
    if which == "lagrange-axis":
        k_R, k_Y = 0.0, abs(k)
    elif which == "lagrange-diag":
        k_R = k_Y = abs(k)
    elif which == "dd-axis":
        k_R, k_Y = -abs(k), 0.0
    else:
        k_R = k_Y = -abs(k) * abs(DIAGONAL_VERTEX)
    assert stability_margin(k_R, k_Y) == 0.0


# Brute-force distance to the region boundaries, written from the vertex and
# curve description (not from ggstab.core.rigid.geometry): each piece is sampled densely
# and every sampled local minimum is polished by golden-section search.


def _arc(t):
    return (2.0 - np.sqrt(3.0 * (1.0 - t))) ** 2 / t


# (region, counts as a stability boundary?, parametrization t -> (k_Y, k_R), t range)
PIECES = [
    (Region.LAGRANGE, True, lambda t: (t, t), (0.0, 1.0)),
    (Region.LAGRANGE, True, lambda t: (t, 0.0 * t), (0.0, 1.0)),
    (Region.LAGRANGE, False, lambda t: (1.0 + 0.0 * t, t), (0.0, 1.0)),
    (Region.DEBRA_DELP, True, lambda t: (t, t), (DIAGONAL_VERTEX, 0.0)),
    (Region.DEBRA_DELP, True, lambda t: (0.0 * t, t), (-1.0, 0.0)),
    (Region.DEBRA_DELP, False, lambda t: (t, -1.0 + 0.0 * t), (EDGE_VERTEX, 0.0)),
    (Region.DEBRA_DELP, True, lambda t: (t, _arc(t)), (DIAGONAL_VERTEX, EDGE_VERTEX)),
]
SAMPLES = 2001
GOLDEN_STEPS = 80  # bracket shrinks by 0.618**80 ~ 2e-17: to the last ulp of t
# Golden section locates the nearest parameter to a few ulps; pieces have speed
# |d(point)/dt| <= ~6 and the distance is at worst V-shaped (a point on a piece),
# so the distance is found to ~1e-15; 1e-12 leaves room for the core's Newton
# iterations on the arc.
BRUTE_ATOL = 1e-12
_INVPHI = (math.sqrt(5.0) - 1.0) / 2.0


def _golden(f, lo: float, hi: float) -> float:
    a, b = lo, hi
    c, d = b - _INVPHI * (b - a), a + _INVPHI * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(GOLDEN_STEPS):
        if fc <= fd:
            b, d, fd = d, c, fc
            c = b - _INVPHI * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + _INVPHI * (b - a)
            fd = f(d)
    return min(fc, fd, f(lo), f(hi))


def _piece_distance(x: float, y: float, param, t_range) -> float:
    t = np.linspace(*t_range, SAMPLES)
    px, py = param(t)
    d2 = (px - x) ** 2 + (py - y) ** 2
    best = float(np.sqrt(d2.min()))
    padded = np.concatenate([[np.inf], d2, [np.inf]])
    local = np.flatnonzero((padded[1:-1] <= padded[:-2]) & (padded[1:-1] <= padded[2:]))

    def dist(s: float) -> float:
        qx, qy = param(np.float64(s))
        return float(np.hypot(qx - x, qy - y))

    for i in local:
        lo, hi = t[max(i - 1, 0)], t[min(i + 1, SAMPLES - 1)]
        best = min(best, _golden(dist, lo, hi))
    return best


def brute_margin(k_R: float, k_Y: float) -> float:
    code = Region(int(classify(k_R, k_Y)))
    if code == Region.NONPHYSICAL:
        return math.nan
    if code == Region.CRITICAL:
        return 0.0
    if REGIONS[code].stable:
        pieces = [p for p in PIECES if p[0] == code and p[1]]
        sign = 1.0
    else:
        pieces = PIECES  # distance to the closure of both stable regions
        sign = -1.0
    return sign * min(_piece_distance(k_Y, k_R, p[2], p[3]) for p in pieces)


@given(p=k_point)
def test_margin_equals_brute_force_distance(p):
    k_Y, k_R = p
    np.testing.assert_allclose(
        stability_margin(k_R, k_Y), brute_margin(k_R, k_Y), rtol=0, atol=BRUTE_ATOL
    )


@given(m=valid_moments)
def test_margin_equals_brute_force_distance_for_bodies(m):
    k_R, k_Y = (float(v) for v in k_ratios(*m))
    np.testing.assert_allclose(
        stability_margin(k_R, k_Y), brute_margin(k_R, k_Y), rtol=0, atol=BRUTE_ATOL
    )


STABILITY_PIECES = [p for p in PIECES if p[1]]
tiny = st.floats(min_value=-1e-9, max_value=1e-9)


@given(piece=st.sampled_from(STABILITY_PIECES), frac=st.floats(min_value=0.0, max_value=1.0))
def test_stability_boundary_points_are_critical(piece, frac):
    _, _, param, (lo, hi) = piece
    k_Y, k_R = (float(v) for v in param(np.float64(lo + frac * (hi - lo))))
    assert classify(k_R, k_Y) == Region.CRITICAL
    assert stability_margin(k_R, k_Y) == 0.0


@given(
    piece=st.sampled_from(PIECES), frac=st.floats(min_value=0.0, max_value=1.0), dx=tiny, dy=tiny
)
def test_critical_points_lie_on_a_boundary(piece, frac, dx, dy):
    _, _, param, (lo, hi) = piece
    x, y = param(np.float64(lo + frac * (hi - lo)))
    k_Y, k_R = float(x) + dx, float(y) + dy
    if classify(k_R, k_Y) == Region.CRITICAL:
        # The critical band is 1e-9 on conditions with O(1) gradients.
        assert min(_piece_distance(k_Y, k_R, q[2], q[3]) for q in PIECES) <= 1e-8
    else:
        assert stability_margin(k_R, k_Y) != 0.0


def test_margin_where_the_arc_distance_has_two_local_minima():
    # Pitch + roll-yaw oscillatory point far from DeBra-Delp. Seen from here the
    # distance along the discriminant arc has two nearly equal local minima: the
    # diagonal-vertex end (0.7707616402647507) and an interior point near
    # k_Y = -0.115 (0.7707582298325032, found by brute force; any point of the
    # closure is an upper bound on the true distance). The margin must be the
    # smaller one.
    k_Y, k_R = -0.87, -0.41
    expected = brute_margin(k_R, k_Y)
    np.testing.assert_allclose(expected, -0.7707582298325032, rtol=0, atol=1e-12)
    np.testing.assert_allclose(stability_margin(k_R, k_Y), expected, rtol=0, atol=BRUTE_ATOL)


def test_margin_brute_force_on_a_dense_grid():
    # Deterministic sweep (hypothesis may miss corners): a 41 x 41 grid of the square
    # plus a 21 x 21 grid over the DeBra-Delp sliver.
    pts = [(y, r) for y in np.linspace(-1, 1, 41) for r in np.linspace(-1, 1, 41)]
    pts += [(y, r) for y in np.linspace(-0.2, 0.02, 21) for r in np.linspace(-1, 0.02, 21)]
    k_Y = np.array([p[0] for p in pts])
    k_R = np.array([p[1] for p in pts])
    got = stability_margin(k_R, k_Y)
    expected = np.array([brute_margin(r, y) for y, r in pts])
    np.testing.assert_allclose(got, expected, rtol=0, atol=BRUTE_ATOL)


# Hand-computed margins, (k_Y, k_R) as on the slide.
HAND_MARGINS = [
    # Lagrange: axis k_R = 0 at 0.2; diagonal at 0.7 / sqrt 2 = 0.495.
    ((0.9, 0.2), 0.2),
    # Pitch-unstable: nearest stable point (0.4, 0.4) on the diagonal, 0.2 / sqrt 2.
    ((0.3, 0.5), -0.2 / math.sqrt(2.0)),
    # Lagrange: diagonal at 0.1 / sqrt 2 beats the axis at 0.4.
    ((0.5, 0.4), 0.1 / math.sqrt(2.0)),
    # Lagrange next to the rod edge k_Y = 1 (0.01 away): the edge is not a stability
    # boundary, so the diagonal at 0.49 / sqrt 2 decides.
    ((0.99, 0.5), 0.49 / math.sqrt(2.0)),
    ((1.0, 0.5), 0.5 / math.sqrt(2.0)),
    # DeBra-Delp: axis k_Y = 0 at 0.02; the diagonal vertex and the arc are farther.
    ((-0.02, -0.5), 0.02),
    # Second quadrant: the nearest stable point is the origin, sqrt(0.5) away.
    ((-0.5, 0.5), -math.sqrt(0.5)),
    # Fourth quadrant, b0 < 0: Lagrange axis (0.5, 0) is 0.3 away, DeBra-Delp 0.5.
    ((0.5, -0.3), -0.3),
    # Next to the corner (0, -1) of DeBra-Delp: 0.01 away along k_R = -1.
    ((0.01, -1.0), -0.01),
    ((0.0, 0.0), 0.0),
]


@pytest.mark.parametrize(("point", "expected"), HAND_MARGINS)
def test_hand_computed_margins(point, expected):
    k_Y, k_R = point
    # Segment distances are a projection and a hypot: a few ulps.
    np.testing.assert_allclose(stability_margin(k_R, k_Y), expected, rtol=1e-14, atol=1e-15)


def test_margin_is_nan_for_nonphysical_points():
    m = stability_margin([1.2, 0.0, np.nan, -1.0 - 1e-6], [0.0, 1.5, 0.5, 0.5])
    assert np.all(np.isnan(m))
