"""Principal axes of full inertia tensors: known rotations, repeated moments, batches."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from ggstab.core.body.tensor import principal_axes

# eigh is backward stable: eigenvalues to a few eps * |T|, eigenvectors to
# eps * |T| / gap. Test moments are >= 10% apart, so 1e-12 on unit vectors and
# 1e-13 relative on moments leave ample room.
AXES_ATOL = 1e-12
MOMENT_RTOL = 1e-13
# arccos is ill-conditioned at 1: an axis aligned to 1e-16 in cosine reads as up to
# sqrt(2e-16) rad ~ 1e-6 degrees. Where the angle is not 0, 1e-9 degrees.
ANGLE_ATOL_AT_ZERO_DEG = 2e-6
ANGLE_ATOL_DEG = 1e-9


def _rot(axis: int, deg: float) -> np.ndarray:
    """Active rotation matrix by ``deg`` about body axis ``axis`` (columns: rotated axes)."""
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    i, j = [k for k in range(3) if k != axis]
    r = np.eye(3)
    r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
    return r


def _tensor(rotation: np.ndarray, moments) -> np.ndarray:
    # Principal axis k (moment moments[k]) is column k of the rotation.
    return rotation @ np.diag(moments) @ rotation.T


def _check_decomposition(tensor: np.ndarray, p) -> None:
    axes = p.axes
    np.testing.assert_allclose(axes.T @ axes, np.eye(3), rtol=0, atol=AXES_ATOL)
    np.testing.assert_allclose(np.linalg.det(axes), 1.0, rtol=0, atol=AXES_ATOL)
    scale = np.abs(tensor).max()
    np.testing.assert_allclose(tensor @ axes, axes * p.moments, rtol=0, atol=1e-12 * scale)
    assert np.all(np.diagonal(axes) >= 0.0)
    assert np.all((p.misalignment_deg >= 0.0) & (p.misalignment_deg <= 90.0))


# ---------------------------------------------------------------- known rotations

MOMENTS = np.array([120.0, 95.0, 60.0])


def test_diagonal_tensor_is_its_own_principal_frame():
    p = principal_axes(np.diag(MOMENTS))
    np.testing.assert_array_equal(p.moments, MOMENTS)
    np.testing.assert_array_equal(p.axes, np.eye(3))
    np.testing.assert_array_equal(p.misalignment_deg, 0.0)


@pytest.mark.parametrize("axis", [0, 1, 2])
@pytest.mark.parametrize("deg", [5.0, -17.0, 30.0])
def test_single_axis_rotation(axis, deg):
    r = _rot(axis, deg)
    t = _tensor(r, MOMENTS)
    p = principal_axes(t)
    _check_decomposition(t, p)
    np.testing.assert_allclose(p.moments, MOMENTS, rtol=MOMENT_RTOL, atol=0)
    np.testing.assert_allclose(p.axes, r, rtol=0, atol=AXES_ATOL)
    # The two axes in the rotation plane are off by |deg|, the rotation axis by 0.
    expected = np.full(3, abs(deg))
    expected[axis] = 0.0
    np.testing.assert_allclose(p.misalignment_deg, expected, rtol=0, atol=ANGLE_ATOL_AT_ZERO_DEG)


def test_general_rotation():
    r = _rot(2, 12.0) @ _rot(1, -7.0) @ _rot(0, 9.0)  # a 3-2-1 sequence
    assert np.isclose(np.linalg.det(r), 1.0)
    t = _tensor(r, MOMENTS)
    p = principal_axes(t)
    _check_decomposition(t, p)
    np.testing.assert_allclose(p.moments, MOMENTS, rtol=MOMENT_RTOL, atol=0)
    np.testing.assert_allclose(p.axes, r, rtol=0, atol=AXES_ATOL)
    # Misalignment of b_i is the angle between e_i and column i of r: arccos r_ii.
    np.testing.assert_allclose(
        p.misalignment_deg, np.degrees(np.arccos(np.diagonal(r))), rtol=0, atol=ANGLE_ATOL_DEG
    )


def test_moments_follow_their_axes_to_the_nearest_body_axis():
    # Rotate 95 degrees about b3: the principal axis of moments[0] now lies 5 degrees
    # from b2 and that of moments[1] 5 degrees from -b1. The moments must move with
    # their axes: b1 gets 95, b2 gets 120.
    r = _rot(2, 95.0)
    t = _tensor(r, MOMENTS)
    p = principal_axes(t)
    _check_decomposition(t, p)
    np.testing.assert_allclose(p.moments, [95.0, 120.0, 60.0], rtol=MOMENT_RTOL, atol=0)
    np.testing.assert_allclose(
        p.misalignment_deg, [5.0, 5.0, 0.0], rtol=0, atol=ANGLE_ATOL_AT_ZERO_DEG
    )
    # Columns: b1's principal axis is -(column 1 of r) (sign made positive along b1).
    np.testing.assert_allclose(p.axes[:, 0], -r[:, 1], rtol=0, atol=AXES_ATOL)
    np.testing.assert_allclose(p.axes[:, 1], r[:, 0], rtol=0, atol=AXES_ATOL)
    np.testing.assert_allclose(p.axes[:, 2], r[:, 2], rtol=0, atol=AXES_ATOL)


def test_improper_rotation_gives_a_right_handed_frame():
    # R diag R^T is unchanged by flipping a column of R: a reflection builds the
    # same tensor, and the returned frame must still be right-handed.
    r = _rot(0, 20.0) @ np.diag([1.0, 1.0, -1.0])
    assert np.isclose(np.linalg.det(r), -1.0)
    t = _tensor(r, MOMENTS)
    p = principal_axes(t)
    _check_decomposition(t, p)
    np.testing.assert_allclose(p.moments, MOMENTS, rtol=MOMENT_RTOL, atol=0)


# ----------------------------------------------------------- repeated moments


def test_axisymmetric_tensor_with_products():
    # The b1-b2 block [[100, 10], [10, 100]] has eigenvalues 90 along (1, -1)/sqrt 2
    # and 110 along (1, 1)/sqrt 2; b3 carries another 110. The 110 eigenspace is
    # span{(1, 1, 0)/sqrt 2, b3}: b3 itself is in it (misalignment 0), leaving
    # (1, 1, 0)/sqrt 2 and the 90 axis (1, -1, 0)/sqrt 2 for b1 and b2, both 45
    # degrees off. Which of b1, b2 gets 90 is a tie (swapping b1 and b2 maps the
    # tensor to itself).
    t = np.array([[100.0, 10.0, 0.0], [10.0, 100.0, 0.0], [0.0, 0.0, 110.0]])
    np.testing.assert_allclose(np.linalg.eigvalsh(t), [90.0, 110.0, 110.0], rtol=1e-14)
    p = principal_axes(t)
    _check_decomposition(t, p)
    np.testing.assert_allclose(sorted(p.moments[:2]), [90.0, 110.0], rtol=MOMENT_RTOL, atol=0)
    np.testing.assert_allclose(p.moments[2], 110.0, rtol=MOMENT_RTOL, atol=0)
    np.testing.assert_allclose(
        p.misalignment_deg, [45.0, 45.0, 0.0], rtol=0, atol=ANGLE_ATOL_AT_ZERO_DEG
    )
    np.testing.assert_allclose(p.axes[:, 2], [0.0, 0.0, 1.0], rtol=0, atol=AXES_ATOL)
    s = 1.0 / math.sqrt(2.0)
    ninety = int(np.argmin(p.moments[:2]))
    np.testing.assert_allclose(np.abs(p.axes[:, ninety]), [s, s, 0.0], rtol=0, atol=AXES_ATOL)
    np.testing.assert_allclose(p.axes[0, ninety] * p.axes[1, ninety], -0.5, rtol=0, atol=AXES_ATOL)


def test_rotation_about_the_symmetry_axis_changes_nothing():
    # diag(100, 100, 110) is invariant under rotations about b3: the body axes are
    # principal, and the eigenspace choice must return them (misalignment 0).
    r = _rot(2, 30.0)
    t = _tensor(r, [100.0, 100.0, 110.0])
    p = principal_axes(t)
    _check_decomposition(t, p)
    np.testing.assert_allclose(p.moments, [100.0, 100.0, 110.0], rtol=MOMENT_RTOL, atol=0)
    np.testing.assert_allclose(p.axes, np.eye(3), rtol=0, atol=1e-9)
    np.testing.assert_allclose(p.misalignment_deg, 0.0, rtol=0, atol=ANGLE_ATOL_AT_ZERO_DEG)


def test_tilted_symmetry_axis():
    # Tilt the symmetry axis of diag(100, 100, 110) by 10 degrees about b1: it becomes
    # (0, -sin 10, cos 10), 10 degrees from b3. The 100 eigenspace is
    # span{b1, (0, cos 10, sin 10)}: b1 lies in it (0 degrees), and the nearest
    # unit vector to b2 orthogonal to b1 is (0, cos 10, sin 10) (10 degrees).
    r = _rot(0, 10.0)
    t = _tensor(r, [100.0, 100.0, 110.0])
    p = principal_axes(t)
    _check_decomposition(t, p)
    np.testing.assert_allclose(p.moments, [100.0, 100.0, 110.0], rtol=MOMENT_RTOL, atol=0)
    np.testing.assert_allclose(p.axes, r, rtol=0, atol=1e-9)
    np.testing.assert_allclose(
        p.misalignment_deg, [0.0, 10.0, 10.0], rtol=0, atol=ANGLE_ATOL_AT_ZERO_DEG
    )


def test_sphere_tensor():
    p = principal_axes(np.diag([5.0, 5.0, 5.0]))
    np.testing.assert_allclose(p.moments, 5.0, rtol=MOMENT_RTOL, atol=0)
    np.testing.assert_allclose(p.axes, np.eye(3), rtol=0, atol=AXES_ATOL)
    np.testing.assert_allclose(p.misalignment_deg, 0.0, rtol=0, atol=ANGLE_ATOL_AT_ZERO_DEG)


# ------------------------------------------------------------------ batched


def test_batched_input():
    rots = Rotation.random(8, random_state=3).as_matrix()
    rng = np.random.default_rng(4)
    moments = rng.uniform(50.0, 150.0, (8, 3))
    tensors = np.einsum("nij,nj,nkj->nik", rots, moments, rots)
    p = principal_axes(tensors)
    assert p.moments.shape == (8, 3)
    assert p.axes.shape == (8, 3, 3)
    assert p.misalignment_deg.shape == (8, 3)
    for n in range(8):
        one = principal_axes(tensors[n])
        np.testing.assert_allclose(p.moments[n], one.moments, rtol=MOMENT_RTOL, atol=0)
        np.testing.assert_allclose(p.axes[n], one.axes, rtol=0, atol=AXES_ATOL)
        np.testing.assert_allclose(
            p.misalignment_deg[n], one.misalignment_deg, rtol=0, atol=ANGLE_ATOL_AT_ZERO_DEG
        )
        _check_decomposition(tensors[n], one)
        np.testing.assert_allclose(
            np.sort(one.moments), np.sort(moments[n]), rtol=MOMENT_RTOL, atol=0
        )
    # Nested batch dimensions too.
    assert principal_axes(tensors.reshape(2, 4, 3, 3)).axes.shape == (2, 4, 3, 3)


quaternion = st.tuples(*[st.floats(min_value=-1.0, max_value=1.0)] * 4).filter(
    lambda q: math.sqrt(sum(x * x for x in q)) > 0.1
)
spread_moments = st.tuples(*[st.floats(min_value=10.0, max_value=1000.0)] * 3).filter(
    lambda m: min(abs(m[0] - m[1]), abs(m[1] - m[2]), abs(m[0] - m[2])) > 0.1 * max(m)
)


@given(q=quaternion, m=spread_moments)
def test_any_rotation_gives_a_right_handed_eigenframe(q, m):
    r = Rotation.from_quat(q).as_matrix()
    t = _tensor(r, m)
    p = principal_axes(t)
    _check_decomposition(t, p)
    np.testing.assert_allclose(np.sort(p.moments), np.sort(m), rtol=MOMENT_RTOL, atol=0)
    # The returned axes are the rotation's columns up to order and sign.
    np.testing.assert_allclose(np.abs(r.T @ p.axes).max(axis=0), 1.0, rtol=0, atol=1e-9)


@given(angles=st.tuples(*[st.floats(min_value=-25.0, max_value=25.0)] * 3), m=spread_moments)
def test_small_rotations_are_recovered_exactly(angles, m):
    # Up to 25 degrees about each axis keeps every principal axis nearest its own
    # body axis (|cos| > cos of the total tilt > 1/sqrt 2), so the assignment is known.
    r = _rot(2, angles[0]) @ _rot(1, angles[1]) @ _rot(0, angles[2])
    assume(np.all(np.diagonal(r) > 0.75))
    t = _tensor(r, m)
    p = principal_axes(t)
    np.testing.assert_allclose(p.moments, m, rtol=MOMENT_RTOL, atol=0)
    np.testing.assert_allclose(p.axes, r, rtol=0, atol=1e-11)
    np.testing.assert_allclose(
        p.misalignment_deg,
        np.degrees(np.arccos(np.diagonal(r))),
        rtol=0,
        atol=ANGLE_ATOL_AT_ZERO_DEG,
    )
