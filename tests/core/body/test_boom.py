"""A boom (a thin rod and a tip mass that follow its length) against hand-placed parts,
a separately written parallel-axis sum, a rod of many point masses, and its edges."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ggstab.core.body.boom import Boom, axis_orientation_deg, expand, unit_direction
from ggstab.core.body.shapes import Component, body_properties, rotation_321

E = np.eye(3)


def _boom(
    length: float | np.ndarray = 1.0,
    *,
    root: tuple[float, float, float] = (0.0, 0.0, 0.05),
    direction: tuple[float, float, float] = (0.0, 0.0, 1.0),
    per: float = 0.2,
    tip: float = 0.5,
) -> Boom:
    length = np.asarray(length, dtype=np.float64)
    shape = length.shape
    return Boom(
        root_m=np.broadcast_to(np.array(root, dtype=np.float64), (*shape, 3)),
        direction=np.broadcast_to(np.array(direction, dtype=np.float64), (*shape, 3)),
        length_m=length,
        mass_per_length_kg_m=np.full(shape, per),
        tip_mass_kg=np.full(shape, tip),
        name="boom",
    )


BUS = Component("box", np.asarray(8.0), np.zeros(3), np.zeros(3), np.array([0.3, 0.2, 0.1]))


def _points_tensor(points: np.ndarray, masses: np.ndarray) -> tuple[float, np.ndarray]:
    """Tensor of point masses about their own centre of mass: sum m (|r|² E − r rᵀ)."""
    com = (masses[:, None] * points).sum(0) / masses.sum()
    r = points - com
    t = sum(m * (v @ v * E - np.outer(v, v)) for m, v in zip(masses, r, strict=True))
    return float(masses.sum()), np.asarray(t)


def test_against_the_hand_placed_rod_and_tip_of_cubesat_boom() -> None:
    # configs/cubesat-boom.toml before it had booms: a 0.2 kg rod centred at 0.55 m and
    # a 0.5 kg tip at 1.05 m on an 8 kg bus.
    rod = Component("rod", np.asarray(0.2), np.array([0, 0, 0.55]), np.zeros(3), np.array([1.0]))
    tip = Component("point", np.asarray(0.5), np.array([0, 0, 1.05]), np.zeros(3), np.zeros(0))
    want = body_properties([BUS, rod, tip])
    got = body_properties(expand([BUS, _boom()]))
    for w, g in zip(want, got, strict=True):
        np.testing.assert_allclose(g, w, rtol=1e-12, atol=1e-15)


def test_against_a_separately_written_parallel_axis_sum_for_an_oblique_boom() -> None:
    # Every term written out here: the box's diagonal, the rod's (m L²/12)(E − d dᵀ) about
    # its centre, and m (|r|² E − r rᵀ) for each part's offset from the composite centre.
    d = np.array([1.0, -2.0, 2.0]) / 3.0
    root, length, per, tip = np.array([0.1, -0.3, 0.2]), 0.8, 0.35, 0.25
    boom = _boom(length, root=(0.1, -0.3, 0.2), direction=(3.0, -6.0, 6.0), per=per, tip=tip)
    m_bus, (a, b, c) = 8.0, (0.3, 0.2, 0.1)
    m_rod = per * length
    centres = [np.zeros(3), root + length / 2 * d, root + length * d]
    masses = [m_bus, m_rod, tip]
    total = sum(masses)
    com = sum(m * r for m, r in zip(masses, centres, strict=True)) / total
    own = [
        m_bus / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b]),
        m_rod * length**2 / 12 * (E - np.outer(d, d)),
        np.zeros((3, 3)),
    ]
    want = sum(
        i + m * ((r - com) @ (r - com) * E - np.outer(r - com, r - com))
        for i, m, r in zip(own, masses, centres, strict=True)
    )
    got_total, got_com, got = body_properties(expand([BUS, boom]))
    assert got_total == pytest.approx(total, rel=1e-15)
    np.testing.assert_allclose(got_com, com, rtol=1e-13, atol=1e-16)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-15)


_coordinate = st.floats(-2.0, 2.0, allow_subnormal=False)
_vector = st.tuples(_coordinate, _coordinate, _coordinate).filter(
    lambda v: float(np.linalg.norm(v)) > 1e-3
)


@given(
    root=st.tuples(_coordinate, _coordinate, _coordinate),
    direction=_vector,
    length=st.floats(1e-3, 10.0),
    per=st.floats(1e-3, 5.0),
    tip=st.floats(0.0, 5.0),
)
def test_against_the_parallel_axis_sum_about_the_root_for_any_boom(
    root: tuple[float, float, float],
    direction: tuple[float, float, float],
    length: float,
    per: float,
    tip: float,
) -> None:
    # About its root a boom is (λ L³/3 + m_t L²)(E − d dᵀ), wherever the root and
    # whichever way it points: the composite's tensor moved back to the root must be it.
    d = np.asarray(direction) / np.linalg.norm(direction)
    boom = _boom(length, root=root, direction=direction, per=per, tip=tip)
    total, com, tensor = body_properties(boom.parts())
    r = com - np.asarray(root)
    about_root = tensor + total * (r @ r * E - np.outer(r, r))
    want = (per * length**3 / 3 + tip * length**2) * (E - np.outer(d, d))
    np.testing.assert_allclose(about_root, want, rtol=1e-9, atol=1e-11 * abs(want).max())


def test_against_a_rod_of_many_point_masses() -> None:
    # The rod as N equal points at the midpoints of N segments: its transverse moment is
    # short by λ L³ / (12 N²), so N = 2000 agrees to ~2e-8 of it.
    d = unit_direction([0.3, 0.9, -0.4])
    root, length, per, tip, n = np.array([0.05, 0.0, -0.1]), 1.3, 0.4, 0.3, 2000
    s = (np.arange(n) + 0.5) / n * length
    points = np.vstack([root + s[:, None] * d, root + length * d])
    masses = np.append(np.full(n, per * length / n), tip)
    want_total, want = _points_tensor(points, masses)
    boom = _boom(length, root=tuple(root), direction=tuple(d), per=per, tip=tip)
    got_total, _, got = body_properties(boom.parts())
    assert got_total == pytest.approx(want_total, rel=1e-14)
    np.testing.assert_allclose(got, want, rtol=1e-7, atol=1e-7 * np.abs(want).max())


def test_moments_across_a_boom_grow_as_tip_l2_plus_lambda_l3_over_3_about_its_root() -> None:
    # One call for a batch of lengths; about the root the transverse moments are
    # m_t L² + λ L³ / 3 and the axial one is 0 (the parallel-axis theorem by hand).
    lengths = np.array([0.1, 0.5, 1.0, 2.5])
    per, tip = 0.2, 0.5
    boom = _boom(lengths, root=(0.0, 0.0, 0.0), per=per, tip=tip)
    total, com, tensor = body_properties(boom.parts())
    shift = total[:, None, None] * (
        np.einsum("ni,ni->n", com, com)[:, None, None] * E - com[:, :, None] * com[:, None, :]
    )
    about_root = tensor + shift
    across = tip * lengths**2 + per * lengths**3 / 3
    np.testing.assert_allclose(about_root[:, 0, 0], across, rtol=1e-13)
    np.testing.assert_allclose(about_root[:, 1, 1], across, rtol=1e-13)
    np.testing.assert_allclose(about_root[:, 2, 2], 0.0, atol=1e-15)
    np.testing.assert_allclose(total, per * lengths + tip, rtol=1e-15)
    for k, length in enumerate(lengths):  # each case as if alone
        alone = body_properties(_boom(length, root=(0.0, 0.0, 0.0), per=per, tip=tip).parts())
        np.testing.assert_array_equal(alone[2], tensor[k])


def test_a_zero_tip_is_the_rod_alone() -> None:
    boom = _boom(1.2, tip=0.0)
    rod = Component("rod", np.asarray(0.24), np.array([0, 0, 0.65]), np.zeros(3), np.array([1.2]))
    with_tip = body_properties(expand([BUS, boom]))
    alone = body_properties([BUS, rod])
    for w, g in zip(alone, with_tip, strict=True):
        np.testing.assert_allclose(g, w, rtol=1e-14, atol=1e-16)
    assert bool(boom.valid())


@pytest.mark.parametrize(
    "direction",
    [
        (1.0, 0.0, 0.0),
        (-1.0, 0.0, 0.0),
        (0.0, 1.0, 0.0),
        (0.0, -1.0, 0.0),
        (0.0, 0.0, 1.0),
        (0.0, 0.0, -1.0),
        (0.6, 0.0, -0.8),
        (1.0, -2.0, 2.0),
    ],
)
def test_the_rod_axis_is_the_direction_with_its_sign(
    direction: tuple[float, float, float],
) -> None:
    d = unit_direction(direction)
    angles = axis_orientation_deg(d)
    c = rotation_321(angles[0], angles[1], angles[2])
    np.testing.assert_allclose(c[2], d, atol=1e-15)  # local z in body axes: row 2 of C
    rod, tip = _boom(2.0, root=(0.1, 0.2, 0.3), direction=direction).parts()
    np.testing.assert_allclose(tip.position_m, np.array([0.1, 0.2, 0.3]) + 2.0 * d, atol=1e-15)
    np.testing.assert_allclose(rod.position_m, np.array([0.1, 0.2, 0.3]) + d, atol=1e-15)


def test_a_boom_pointed_down_mirrors_the_boom_pointed_up() -> None:
    # The bus is symmetric about its centre: flipping the boom through it flips the centre
    # of mass and leaves the tensor (a flip of z changes only the xz and yz products, 0 here).
    up = body_properties(expand([BUS, _boom(root=(0.0, 0.0, 0.05))]))
    down = body_properties(expand([BUS, _boom(root=(0.0, 0.0, -0.05), direction=(0, 0, -1))]))
    assert up[0] == down[0]
    np.testing.assert_allclose(down[1], -up[1], atol=1e-16)
    np.testing.assert_allclose(down[2], up[2], rtol=1e-14, atol=1e-17)


def test_the_axis_names_give_the_rod_angles_docs_config_uses() -> None:
    # docs/config.md: a rod along b1 is orientation_deg = [0, 90, 0], along b2 [0, 0, -90].
    got = axis_orientation_deg(np.eye(3))
    np.testing.assert_array_equal(got, [[0.0, 90.0, 0.0], [0.0, 0.0, -90.0], [0.0, 0.0, 0.0]])


def test_a_direction_is_normalized_and_a_zero_one_has_none() -> None:
    got = unit_direction([[0.0, 3e30, 4e30], [0.0, 0.0, 0.0], [np.inf, 0.0, 0.0], [0, 0, 2.0]])
    np.testing.assert_allclose(got[0], [0.0, 0.6, 0.8], rtol=1e-15)
    assert np.isnan(got[1]).all() and np.isnan(got[2]).all()
    np.testing.assert_array_equal(got[3], [0.0, 0.0, 1.0])


def test_valid_is_where_the_numbers_make_a_boom() -> None:
    lengths = np.array([1.0, 0.0, -1.0, 1.0, 1.0, 1.0, 1e-30])
    boom = Boom(
        root_m=np.zeros((7, 3)),
        direction=np.array([[0, 0, 1.0]] * 5 + [[0, 0, 0.0]] + [[0, 1.0, 0]]),
        length_m=lengths,
        mass_per_length_kg_m=np.array([0.2, 0.2, 0.2, 0.0, 0.2, 0.2, 0.2]),
        tip_mass_kg=np.array([0.0, 0.5, 0.5, 0.5, -1e-9, 0.5, 0.5]),
    )
    assert boom.valid().tolist() == [True, False, False, False, False, False, True]
