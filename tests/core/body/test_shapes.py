"""Shape inertias against numerical integration over the shape, and composition identities."""

from __future__ import annotations

import numpy as np
import pytest

from ggstab.core.body.shapes import (
    Component,
    body_properties,
    box_inertia,
    composite,
    cylinder_inertia,
    plate_inertia,
    rod_inertia,
    rotation_321,
)

# The midpoint rule on N cells underestimates the integral of x^2 over an interval by
# exactly a fraction 1/N^2 (2.4e-4 for N = 64); allow twice that.
QUADRATURE_RTOL = 5e-4


def tensor_of_points(points: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """I = sum w (|r|^2 E - r r^T) about the weighted centroid: the definition."""
    centre = (weights[:, None] * points).sum(0) / weights.sum()
    d = points - centre
    r2 = (d * d).sum(1)
    return (
        weights[:, None, None] * (r2[:, None, None] * np.eye(3) - d[:, :, None] * d[:, None, :])
    ).sum(0)


def midpoints(lo: float, hi: float, n: int) -> np.ndarray:
    return lo + (np.arange(n) + 0.5) * (hi - lo) / n


def test_box_against_quadrature() -> None:
    m, a, b, c = 3.7, 0.3, 0.7, 1.3  # [kg], [m]
    n = 64
    x, y, z = np.meshgrid(
        midpoints(-a / 2, a / 2, n),
        midpoints(-b / 2, b / 2, n),
        midpoints(-c / 2, c / 2, n),
        indexing="ij",
    )
    pts = np.stack([x.ravel(), y.ravel(), z.ravel()], 1)
    want = tensor_of_points(pts, np.full(len(pts), m / len(pts)))
    np.testing.assert_allclose(box_inertia(m, a, b, c), want, rtol=QUADRATURE_RTOL, atol=1e-12)


def test_cylinder_against_quadrature() -> None:
    m, r, h = 2.3, 0.4, 1.1
    n = 64
    rr, th, z = np.meshgrid(
        midpoints(0, r, n),
        midpoints(0, 2 * np.pi, 4 * n),
        midpoints(-h / 2, h / 2, n),
        indexing="ij",
    )
    pts = np.stack([(rr * np.cos(th)).ravel(), (rr * np.sin(th)).ravel(), z.ravel()], 1)
    w = rr.ravel()  # the area element r dr dtheta
    want = tensor_of_points(pts, m * w / w.sum())
    np.testing.assert_allclose(cylinder_inertia(m, r, h), want, rtol=QUADRATURE_RTOL, atol=1e-12)


def test_rod_and_plate_against_point_sums() -> None:
    m, length = 0.2, 3.0
    z = midpoints(-length / 2, length / 2, 20_000)
    pts = np.stack([np.zeros_like(z), np.zeros_like(z), z], 1)
    np.testing.assert_allclose(
        rod_inertia(m, length),
        tensor_of_points(pts, np.full(len(z), m / len(z))),
        rtol=1e-8,
        atol=1e-15,
    )
    a, b = 0.6, 1.7
    x, y = np.meshgrid(midpoints(-a / 2, a / 2, 400), midpoints(-b / 2, b / 2, 400))
    pts = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], 1)
    np.testing.assert_allclose(
        plate_inertia(m, a, b),
        tensor_of_points(pts, np.full(len(pts), m / len(pts))),
        rtol=QUADRATURE_RTOL,
        atol=1e-15,
    )


def test_limits_between_shapes() -> None:
    # A thin cylinder is a rod; a thin box is a plate.
    np.testing.assert_allclose(
        cylinder_inertia(2.0, 1e-6, 3.0), rod_inertia(2.0, 3.0), rtol=1e-9, atol=1e-11
    )
    np.testing.assert_allclose(
        box_inertia(2.0, 0.5, 0.8, 1e-7), plate_inertia(2.0, 0.5, 0.8), rtol=1e-9, atol=1e-13
    )


def test_rotation_matches_rotating_the_points() -> None:
    m, a, b, c = 1.9, 0.2, 0.5, 1.1
    yaw, pitch, roll = 23.0, -41.0, 67.0  # [deg]
    n = 64
    x, y, z = np.meshgrid(
        midpoints(-a / 2, a / 2, n),
        midpoints(-b / 2, b / 2, n),
        midpoints(-c / 2, c / 2, n),
        indexing="ij",
    )
    local = np.stack([x.ravel(), y.ravel(), z.ravel()], 1)
    cmat = rotation_321(yaw, pitch, roll)  # body -> local, so body = C^T local
    body_pts = local @ cmat  # row vectors: (C^T p)^T = p^T C
    want = tensor_of_points(body_pts, np.full(len(local), m / len(local)))
    comp = Component(
        "box", np.asarray(m), np.zeros(3), np.array([yaw, pitch, roll]), np.array([a, b, c])
    )
    _, _, got = body_properties([comp])
    np.testing.assert_allclose(got, want, rtol=QUADRATURE_RTOL, atol=1e-12)
    assert np.allclose(cmat @ cmat.T, np.eye(3)) and np.isclose(np.linalg.det(cmat), 1.0)


def test_rod_orientation_examples_from_the_readme() -> None:
    # pitch 90 deg puts a rod along b1; roll -90 deg along b2.
    for angles, axis in (([0, 90, 0], 0), ([0, 0, -90], 1), ([0, 0, 0], 2)):
        comp = Component(
            "rod", np.asarray(1.0), np.zeros(3), np.array(angles, float), np.array([2.0])
        )
        _, _, t = body_properties([comp])
        np.testing.assert_allclose(t[axis, axis], 0.0, atol=1e-15)
        others = [i for i in range(3) if i != axis]
        np.testing.assert_allclose(np.diag(t)[others], 4.0 / 12.0, rtol=1e-12)


def test_two_half_boxes_make_the_whole_box() -> None:
    """Composition identity: the parallel-axis theorem reassembles a split box."""
    m, a, b, c = 6.0, 0.4, 0.9, 1.4
    halves = [
        Component(
            "box",
            np.asarray(m / 2),
            np.array([0.3, -0.2, 0.1 + s * c / 4]),
            np.zeros(3),
            np.array([a, b, c / 2]),
        )
        for s in (-1, 1)
    ]
    total, com, tensor = body_properties(halves)
    assert total == pytest.approx(m)
    np.testing.assert_allclose(com, [0.3, -0.2, 0.1], atol=1e-15)
    np.testing.assert_allclose(tensor, box_inertia(m, a, b, c), rtol=1e-13, atol=1e-15)


def test_point_masses_parallel_axis() -> None:
    # Two 1 kg points at z = 0 and z = 2: CoM at z = 1, I_x = I_y = 2 * 1 * 1^2.
    pts = [
        Component("point", np.asarray(1.0), np.array([0.0, 0.0, z]), np.zeros(3), np.zeros(0))
        for z in (0.0, 2.0)
    ]
    total, com, tensor = body_properties(pts)
    assert total == 2.0
    np.testing.assert_allclose(com, [0, 0, 1])
    np.testing.assert_allclose(tensor, np.diag([2.0, 2.0, 0.0]), atol=1e-15)


def test_batched_composite_equals_one_by_one() -> None:
    rng = np.random.default_rng(3)
    n = 50
    masses = [rng.uniform(0.5, 2.0, n), rng.uniform(0.5, 2.0, n)]
    positions = [rng.normal(size=(n, 3)), rng.normal(size=(n, 3))]
    locals_ = [box_inertia(masses[0], 0.3, 0.4, 0.5), rod_inertia(masses[1], 2.0)]
    rotations = [rotation_321(*rng.uniform(-180, 180, (3, n))) for _ in range(2)]
    total, com, tensor = composite(masses, positions, locals_, rotations)
    assert tensor.shape == (n, 3, 3) and com.shape == (n, 3) and total.shape == (n,)
    for i in (0, 17, 49):
        _, c1, t1 = composite(
            [m[i] for m in masses],
            [p[i] for p in positions],
            [t[i] for t in locals_],
            [r[i] for r in rotations],
        )
        np.testing.assert_allclose(t1, tensor[i], rtol=1e-13, atol=1e-14)
        np.testing.assert_allclose(c1, com[i], rtol=1e-13, atol=1e-14)


def test_config_schema_has_one_table_per_core_shape() -> None:
    """The shape table lives in the core; the config only maps its TOML keys onto it."""
    from ggstab.config.schema import SHAPE_MODELS
    from ggstab.core.body.shapes import SHAPES

    assert list(SHAPE_MODELS) == list(SHAPES)
    for name, model in SHAPE_MODELS.items():
        assert len(model.DIMENSION_KEYS) == len(SHAPES[name].dimensions), name
