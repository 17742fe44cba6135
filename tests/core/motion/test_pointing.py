"""Pointing and the motion classes (``ggstab.core.motion.pointing``) against references.

References, none of them the formula under test restated:

* rotations built here from scipy's ``Rotation`` (axis-angle and quaternions), the
  twist angle read off the quaternion that made the matrix (not off the matrix);
* the geometry of signed permutation matrices (enumerated here independently);
* synthetic runs whose class is known by construction (a steady yaw spin, a pitch
  flip followed by a hold, a steady tumble).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from ggstab.core.motion.pointing import (
    EQUILIBRIA,
    HELD_TAU,
    MIRRORS,
    MOTION_NAMES,
    PITCH_MIRROR,
    UPRIGHT,
    Motion,
    can_hold,
    classify_motion,
    equilibrium_name,
    hemisphere_cosines,
    holding_equilibrium,
    nearest_equilibrium,
    pointing_angles,
    same_linear_theory,
    start_equilibrium,
    vertical_axis,
)


def dcm(rotation: Rotation) -> np.ndarray:
    """[BO] of a body turned from O by the active rotation ``rotation`` (in O axes).

    The body axes in O components are the columns of the active matrix; [BO] has
    them as rows.
    """
    return np.asarray(rotation.as_matrix()).T


def test_motion_names_follow_the_codes() -> None:
    assert [MOTION_NAMES[m] for m in Motion] == [
        "librating",
        "yaw-free",
        "flipped",
        "tumbling",
        "undecided",
    ]


class TestPointingAngles:
    def test_against_elementary_rotations(self) -> None:
        # 20° about o2 (pitch) tilts the yaw axis by 20° and leaves the normal; 20°
        # about o3 (yaw) turns about the vertical only; 20° about o1 tilts both.
        for axis, expected in (("y", (20.0, 0.0, 0.0)), ("z", (0.0, 20.0, 20.0))):
            c = dcm(Rotation.from_euler(axis, 20.0, degrees=True))
            got = np.degrees(pointing_angles(c))
            assert np.abs(got) == pytest.approx(expected, abs=1e-12)
        c = dcm(Rotation.from_euler("x", 20.0, degrees=True))
        cone, normal, rotation = np.degrees(pointing_angles(c))
        assert (cone, normal, rotation) == pytest.approx((20.0, 20.0, 0.0), abs=1e-12)

    @settings(max_examples=200, deadline=None)
    @given(
        st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(
            lambda v: float(np.linalg.norm(v)) > 0.1
        ),
        st.floats(-math.pi, math.pi),
    )
    def test_cone_invariant_and_twist_shifted_under_rotation_about_the_vertical(
        self, quaternion: list[float], alpha: float
    ) -> None:
        r = Rotation.from_quat(quaternion)  # scalar last
        turned = Rotation.from_euler("z", alpha) * r  # then turned about o3
        cone, _, twist = pointing_angles(dcm(r))
        cone2, _, twist2 = pointing_angles(dcm(turned))
        assert cone2 == pytest.approx(cone, abs=1e-9)
        if cone < math.pi - 1e-3:  # the twist is undefined with the axis on the nadir
            shift = math.remainder(float(twist2 - twist - alpha), 2.0 * math.pi)
            assert shift == pytest.approx(0.0, abs=1e-7)

    @settings(max_examples=200, deadline=None)
    @given(
        st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(
            lambda v: float(np.linalg.norm(v)) > 0.1
        )
    )
    def test_against_the_swing_twist_decomposition(self, quaternion: list[float]) -> None:
        r = Rotation.from_quat(quaternion)
        _, _, z, w = r.as_quat()
        cone, normal, twist = pointing_angles(dcm(r))
        # The body's yaw axis in O components is the active rotation of e3.
        b3 = r.apply([0.0, 0.0, 1.0])
        b2 = r.apply([0.0, 1.0, 0.0])
        assert cone == pytest.approx(math.acos(np.clip(b3[2], -1, 1)), abs=1e-7)
        assert normal == pytest.approx(math.acos(np.clip(b2[1], -1, 1)), abs=1e-7)
        if abs(w) + abs(z) > 1e-3:
            # Twist about z of the active rotation: 2 atan2(q_z, q_w) (a passive 3-2-1
            # yaw ψ is the active turn +ψ about o3).
            expected = math.remainder(2.0 * math.atan2(z, w), 2.0 * math.pi)
            assert math.remainder(float(twist) - expected, 2 * math.pi) == pytest.approx(
                0.0, abs=1e-7
            )

    def test_measured_from_the_starting_equilibrium(self) -> None:
        # 170° of pitch: 10° from the inverted equilibrium (180° about the pitch axis).
        c = dcm(Rotation.from_euler("y", 170.0, degrees=True))
        assert np.degrees(pointing_angles(c)[0]) == pytest.approx(170.0)
        assert int(nearest_equilibrium(c)) == PITCH_MIRROR
        assert np.degrees(pointing_angles(c, PITCH_MIRROR)[0]) == pytest.approx(10.0)

    def test_broadcasts_over_samples_and_cases(self) -> None:
        angles = np.radians(np.arange(12.0).reshape(3, 4))  # (K, B)
        c = np.stack([dcm(Rotation.from_euler("y", a)) for a in angles.ravel()], axis=-1)
        c = c.reshape(3, 3, 3, 4)
        cone, _, _ = pointing_angles(c, np.zeros(4, dtype=int))
        assert cone == pytest.approx(angles, abs=1e-12)
        assert hemisphere_cosines(c).shape == (3, 3, 4)


class TestEquilibria:
    def test_the_signed_permutations_of_determinant_one(self) -> None:
        expected = set()
        for perm in itertools.permutations(range(3)):
            for signs in itertools.product((1, -1), repeat=3):
                m = np.zeros((3, 3), dtype=int)
                m[range(3), perm] = signs
                if round(np.linalg.det(m)) == 1:
                    expected.add(m.tobytes())
        got = {np.asarray(e, dtype=int).tobytes() for e in EQUILIBRIA}
        assert len(expected) == 24 and got == expected and len(EQUILIBRIA) == 24
        assert np.array_equal(EQUILIBRIA[UPRIGHT], np.eye(3))
        # The mirrors: the identity and 180° about each principal axis.
        for k, about in zip(MIRRORS[1:], "xyz", strict=True):
            assert np.allclose(EQUILIBRIA[k], dcm(Rotation.from_euler(about, 180, degrees=True)))

    def test_nearest_is_each_equilibrium_itself_and_survives_small_turns(self) -> None:
        c = np.moveaxis(EQUILIBRIA, 0, -1)
        assert nearest_equilibrium(c).tolist() == list(range(24))
        rng = np.random.default_rng(4)
        small = Rotation.from_rotvec(rng.normal(size=(24, 3)) * 0.2)
        for k in range(24):
            assert int(nearest_equilibrium(small[k].as_matrix().T @ EQUILIBRIA[k])) == k

    def test_ties_go_to_upright(self) -> None:
        # 45° of pitch is as far from upright as from the roll axis on the vertical.
        c = dcm(Rotation.from_euler("y", 45.0, degrees=True))
        assert int(nearest_equilibrium(c)) == UPRIGHT
        # 90° of pitch is an equilibrium itself (roll axis on the vertical).
        c = dcm(Rotation.from_euler("y", 90.0, degrees=True))
        axis, sign = vertical_axis(nearest_equilibrium(c))
        assert (int(axis), float(sign)) == (0, -1.0) or (int(axis), float(sign)) == (0, 1.0)
        assert "roll axis" in equilibrium_name(int(nearest_equilibrium(c)))

    def test_the_starts_share_upright_dynamics_only_about_its_mirrors(self) -> None:
        index = np.arange(24)
        assert np.flatnonzero(same_linear_theory(index, True)).tolist() == list(MIRRORS)
        # A pitch wheel keeps only the 180° pitch mirror (the others reverse it).
        assert np.flatnonzero(same_linear_theory(index, False)).tolist() == [0, PITCH_MIRROR]
        # 46° of yaw is nearer the quarter turn than upright, but is measured from upright.
        c = dcm(Rotation.from_euler("z", 46.0, degrees=True))[..., None]
        assert nearest_equilibrium(c).tolist() != [UPRIGHT]
        assert start_equilibrium(c, np.array([True])).tolist() == [UPRIGHT]
        # 130° of pitch: from the inverted mirror (50° away), not the quarter turn (40°).
        c = dcm(Rotation.from_euler("y", 130.0, degrees=True))[..., None]
        assert start_equilibrium(c, np.array([True])).tolist() == [PITCH_MIRROR]
        # 170° of yaw with a wheel: the yaw mirror is not a start; upright is nearer
        # than the pitch mirror (180° away).
        c = dcm(Rotation.from_euler("z", 170.0, degrees=True))[..., None]
        assert start_equilibrium(c, np.array([False])).tolist() == [UPRIGHT]
        assert start_equilibrium(c, np.array([True])).tolist() == [3]

    def test_names(self) -> None:
        assert equilibrium_name(UPRIGHT) == "upright"
        assert equilibrium_name(PITCH_MIRROR) == "inverted (180° about the pitch axis)"
        names = [equilibrium_name(k) for k in range(24)]
        assert len(set(names)) == 24
        # A name that says which axis is on the zenith says it right.
        for k, name in enumerate(names):
            axis, sign = vertical_axis(k)
            flown = ("roll", "pitch", "yaw")[int(axis)]
            if flown != "yaw":
                where = "zenith" if sign > 0 else "nadir"
                assert name.startswith(f"{flown} axis on the {where}")
            else:
                assert ("inverted" in name) == (sign < 0)


def _run(
    rotations: list[Rotation], tau: np.ndarray, start: int = UPRIGHT
) -> tuple[np.ndarray, ...]:
    """Inputs of classify_motion for one case along given attitudes."""
    c = np.stack([dcm(r) for r in rotations], axis=-1)[..., None]  # (3, 3, K, 1)
    zenith = np.moveaxis(c[:, 2], 0, 1)  # (K, 3, 1)
    cos = hemisphere_cosines(c, np.array([start]))
    horizontal = np.all(cos[:2] > 0.0, axis=(0, 1))
    return tau[:, None], zenith, np.array([start]), horizontal, c[:, :, -1]


def _classify(rotations, tau, start=UPRIGHT, success=True, budget=False):
    args = _run(rotations, tau, start)
    return classify_motion(*args, np.array([success]), np.array([budget]))


class TestClassification:
    tau = np.linspace(0.0, 6.0 * math.pi, 301)  # three orbits

    def test_librating(self) -> None:
        rs = [Rotation.from_euler("yx", [0.3 * math.sin(t), 0.2 * math.cos(t)]) for t in self.tau]
        out = _classify(rs, self.tau)
        assert out.motion.tolist() == [Motion.LIBRATING]
        assert out.capture_tau.tolist() == [0.0] and out.upright.tolist() == [True]
        assert out.equilibrium.tolist() == [UPRIGHT]

    def test_yaw_free_spin_about_a_tilted_vertical(self) -> None:
        # A steady yaw spin with the boom tilted 15°: the vertical axis is held.
        rs = [
            Rotation.from_euler("y", 15, degrees=True) * Rotation.from_euler("z", 2.5 * t)
            for t in self.tau
        ]
        out = _classify(rs, self.tau)
        assert out.motion.tolist() == [Motion.YAW_FREE]
        assert out.capture_tau.tolist() == [0.0]

    def test_flipped_then_held_inverted(self) -> None:
        # Pitch turns over in the first orbit, then librates 10° about 180° for two.
        pitch = np.where(self.tau < 2 * math.pi, self.tau / 2, math.pi + 0.17 * np.sin(self.tau))
        rs = [Rotation.from_euler("y", p) for p in pitch]
        out = _classify(rs, self.tau)
        assert out.motion.tolist() == [Motion.FLIPPED]
        assert out.equilibrium.tolist() == [PITCH_MIRROR]
        assert out.upright.tolist() == [False]
        # It entered the nadir hemisphere for good at pitch 90° (τ = π), and arrived
        # in the inverted cell (the yaw axis nearest the nadir) at 135°, τ = 1.5π.
        assert float(out.capture_tau[0]) == pytest.approx(1.5 * math.pi, abs=1.01 * self.tau[1])

    def test_a_hold_shorter_than_one_orbit_is_tumbling(self) -> None:
        # The same flip in a one-orbit run: held only half an orbit.
        tau = np.linspace(0.0, 2 * math.pi, 101)
        rs = [Rotation.from_euler("y", min(t, math.pi)) for t in tau]
        assert _classify(rs, tau).motion.tolist() == [Motion.TUMBLING]
        # ... and in a run where the hold lasts exactly one orbit, flipped.
        tau = np.linspace(0.0, 3 * math.pi, 151)
        rs = [Rotation.from_euler("y", min(2 * t, math.pi)) for t in tau]
        held = _classify(rs, tau)
        assert held.motion.tolist() == [Motion.FLIPPED]
        assert float(tau[-1] - held.capture_tau[0]) >= HELD_TAU * (1 - 1e-9)

    def test_steady_tumble(self) -> None:
        rs = [Rotation.from_euler("y", 1.7 * t) for t in self.tau]
        out = _classify(rs, self.tau)
        assert out.motion.tolist() == [Motion.TUMBLING]
        assert np.isnan(out.capture_tau).all()

    def test_cone_of_exactly_90_degrees_leaves_the_hemisphere(self) -> None:
        # Touching the horizon is not staying above it (a strict hemisphere): one
        # sample with the yaw axis exactly horizontal (b3 · o3 = 0, pitch 90°).
        tau = np.linspace(0.0, 12.0 * math.pi, 601)  # six orbits
        pitch = 0.5 * math.pi * np.sin(tau / 6.0) ** 2
        top = int(np.argmin(np.abs(tau - 3.0 * math.pi)))
        pitch[top] = 0.5 * math.pi - 1e-6
        pitch[np.abs(tau - 9.0 * math.pi) < 0.1] = 0.5 * math.pi - 1e-6
        rs = [Rotation.from_euler("y", p) for p in pitch]
        below = _classify(rs, tau)
        assert below.motion.tolist() == [Motion.LIBRATING]
        args = list(_run(rs, tau))
        args[1] = args[1].copy()
        args[1][top, :, 0] = (1.0, 0.0, 0.0)  # o3 = b1: the yaw axis on the horizon
        out = classify_motion(*args, np.array([True]), np.array([False]))
        # It left its hemisphere there; back in it, and the axis nearest the zenith
        # again from pitch 45° (τ = 4.5π), with 3.75 orbits to go: recaptured upright.
        assert out.motion.tolist() == [Motion.FLIPPED]
        assert out.equilibrium.tolist() == [UPRIGHT]
        back = top + int(np.argmax(pitch[top:] < 0.25 * math.pi))
        assert float(out.capture_tau[0]) == pytest.approx(tau[back])
        assert float(out.capture_tau[0]) == pytest.approx(4.5 * math.pi, abs=tau[1])

    def test_at_rest_at_the_equilibrium(self) -> None:
        rs = [Rotation.identity() for _ in self.tau]
        out = _classify(rs, self.tau)
        assert out.motion.tolist() == [Motion.LIBRATING]

    def test_undecided_is_never_a_physical_class(self) -> None:
        # Stopped on the budget while held: undecided; after leaving: the samples decide.
        rs = [Rotation.from_euler("y", 0.1 * math.sin(t)) for t in self.tau]
        args = list(_run(rs, self.tau))
        args[1] = args[1].copy()
        args[1][200:] = np.nan
        out = classify_motion(*args, np.array([False]), np.array([True]))
        assert out.motion.tolist() == [Motion.UNDECIDED]
        assert np.isnan(out.capture_tau).all()
        failed = classify_motion(*args, np.array([False]), np.array([False]))
        assert failed.motion.tolist() == [Motion.TUMBLING]
        tumble = [Rotation.from_euler("y", 1.7 * t) for t in self.tau]
        args = list(_run(tumble, self.tau))
        args[1] = args[1].copy()
        args[1][200:] = np.nan
        out = classify_motion(*args, np.array([False]), np.array([True]))
        assert out.motion.tolist() == [Motion.TUMBLING]

    def test_librating_about_the_inverted_equilibrium(self) -> None:
        rs = [Rotation.from_euler("y", math.pi - 0.17 * math.cos(t)) for t in self.tau]
        out = _classify(rs, self.tau, start=PITCH_MIRROR)
        assert out.motion.tolist() == [Motion.LIBRATING]
        assert out.equilibrium.tolist() == [PITCH_MIRROR]
        assert out.upright.tolist() == [False]

    def test_vectorized_over_cases(self) -> None:
        runs = [
            [Rotation.from_euler("y", 0.1 * math.sin(t)) for t in self.tau],
            [Rotation.from_euler("z", 2.5 * t) for t in self.tau],
            [Rotation.from_euler("y", 1.7 * t) for t in self.tau],
        ]
        parts = [_run(rs, self.tau) for rs in runs]
        tau = np.concatenate([p[0] for p in parts], axis=1)
        zenith = np.concatenate([p[1] for p in parts], axis=2)
        horizontal = np.concatenate([p[3] for p in parts])
        final = np.concatenate([p[4] for p in parts], axis=-1)
        out = classify_motion(
            tau,
            zenith,
            np.zeros(3, dtype=int),
            horizontal,
            final,
            np.ones(3, bool),
            np.zeros(3, bool),
        )
        assert out.motion.tolist() == [Motion.LIBRATING, Motion.YAW_FREE, Motion.TUMBLING]


def _arranged(moments: tuple[float, float, float]) -> int:
    """Return the index of the equilibrium putting ``moments`` (b1, b2, b3) in order
    (largest on the normal, smallest on the vertical): the Lagrange arrangement."""
    m = np.asarray(moments)
    order = np.argsort(m)  # smallest, middle, largest body axes
    want = {order[0]: 2, order[2]: 1, order[1]: 0}  # body axis -> orbit axis
    for k, e in enumerate(EQUILIBRIA):
        if all(abs(e[b, o]) == 1.0 for b, o in want.items()):
            return k
    raise AssertionError("no such equilibrium")


@pytest.mark.parametrize(
    ("moments", "damped", "wheel", "upright", "lagrange"),
    [
        # Psiaki (Lagrange as flown): upright holds, and so does its Lagrange self.
        ((95.0, 110.0, 20.0), False, False, True, True),
        # A pitch-unstable body (I1 < I3): upright cannot hold it; a quarter turn can.
        ((40.0, 82.0, 70.0), False, False, False, True),
        # DeBra–Delp: stable upright only gyroscopically, which damping destroys.
        ((150.0, 99.0, 102.0), False, False, True, True),
        ((150.0, 99.0, 102.0), True, False, False, True),
    ],
)
def test_an_equilibrium_holds_a_body_where_its_arrangement_is_stable(
    moments: tuple[float, float, float], damped: bool, wheel: bool, upright: bool, lagrange: bool
) -> None:
    m = np.array([moments])
    holds = [
        bool(can_hold(np.array([k]), m, np.array([damped]), np.array([wheel]))[0])
        for k in (UPRIGHT, _arranged(moments))
    ]
    assert holds == [upright, lagrange]
    # The largest moment on the vertical is never held (pitch and roll–yaw diverge).
    largest_up = [k for k, e in enumerate(EQUILIBRIA) if abs(e[int(np.argmax(moments)), 2]) == 1.0]
    assert not np.any(
        can_hold(
            np.array(largest_up),
            np.repeat(m, len(largest_up), 0),
            np.full(len(largest_up), damped),
            np.zeros(len(largest_up), bool),
        )
    )


def test_with_a_wheel_only_equilibria_keeping_it_on_the_normal_hold() -> None:
    # Psiaki's Lagrange arrangement with b2 off the normal is no equilibrium of a
    # gyrostat (the wheel's momentum would turn): only upright and its mirrors count.
    m = np.array([[95.0, 110.0, 20.0]])
    every = np.arange(len(EQUILIBRIA))
    held = can_hold(
        every, np.repeat(m, every.size, 0), np.zeros(every.size, bool), np.ones(every.size, bool)
    )
    assert set(np.flatnonzero(held)) <= {k for k, e in enumerate(EQUILIBRIA) if abs(e[1, 1]) == 1}
    assert held[UPRIGHT] and held[PITCH_MIRROR]


def test_a_flip_is_held_about_the_stable_arrangement_of_its_vertical_axis() -> None:
    # A pitch-unstable body (40, 82, 70) with its roll axis (40) held on the nadir swings
    # wide: its last sample is nearest the arrangement with the yaw axis (70) on the
    # normal, which roll-yaw diverges; the one with the pitch axis (82) on the normal is
    # Lagrange and holds it. With the largest moment up, no arrangement holds.
    m = np.array([[40.0, 82.0, 70.0]])
    no = np.zeros(1, dtype=bool)
    unstable = next(
        k
        for k, e in enumerate(EQUILIBRIA)
        if e[0, 2] == -1.0 and e[2, 1] == 1.0 and e[1, 0] == -1.0
    )
    assert not can_hold(np.array([unstable]), m, no, no)[0]
    final = EQUILIBRIA[unstable][:, :, None]
    held, holds = holding_equilibrium(np.array([unstable]), final, m, no, no)
    assert holds[0] and held[0] != unstable
    e = EQUILIBRIA[held[0]]
    assert e[0, 2] == -1.0 and abs(e[1, 1]) == 1.0 and can_hold(held, m, no, no)[0]
    up = next(k for k, e in enumerate(EQUILIBRIA) if e[1, 2] == 1.0)
    _, holds = holding_equilibrium(np.array([up]), EQUILIBRIA[up][:, :, None], m, no, no)
    assert not holds[0]
