"""``simulate_batch``: the nonlinear model integrated for a batch of bodies, case by case.

Known motions: Psiaki bounded and linear at small amplitude, a pitch-unstable body
tumbling, DeBra–Delp wide but bounded, planar pitch, and a case independent of its batch.
"""

from __future__ import annotations

import math

import numpy as np

from ggstab.simulate.batch import sample_times, simulate_batch

TWO_PI = 2.0 * math.pi
# Test bodies (I1, I2, I3) on (roll, pitch, yaw): no zero and no equal pair.
PSIAKI = (95.0, 110.0, 20.0)  # Lagrange; Psiaki's published example (docs/theory.md)
DEBRA_DELP = [(150.0, 99.0, 102.0), (120.0, 98.0, 110.0)]
PITCH_UNSTABLE = (40.0, 82.0, 70.0)  # I1 < I3; roll-yaw stable


def _ratios(moments):
    i1, i2, i3 = moments
    return (i2 - i1) / i3, (i2 - i3) / i1, (i1 - i3) / i2


def _batch(bodies, angles_deg, rates, orbits=3.0, samples=31, rtol=1e-10):
    moments = np.array(bodies, dtype=float)
    ratios = tuple(np.array(r) for r in zip(*(_ratios(m) for m in bodies), strict=True))
    n = len(bodies)
    tau = sample_times(np.full(n, orbits * TWO_PI / (samples - 1)), samples)
    return simulate_batch(
        moments,
        ratios,
        np.zeros(n, dtype=bool),
        np.radians(np.asarray(angles_deg, dtype=float)),
        np.asarray(rates, dtype=float),
        tau,
        rtol,
    )


def test_batch_psiaki_from_one_degree_is_bounded_and_linear():
    # Psiaki from 1° and from 0.5° in all three angles: bounded, and the difference
    # from linear theory is second order (a quarter at half the start).
    start = np.array([[1.0, 0.5], [1.0, 0.5], [1.0, 0.5]])
    r = _batch([PSIAKI, PSIAKI], start, np.zeros((3, 2)))
    assert r.success.all() and r.bounded.all()
    np.testing.assert_allclose(r.angles_rad[0], np.radians(start), atol=1e-15)
    np.testing.assert_allclose(r.linear_rad[0], np.radians(start), atol=1e-15)
    np.testing.assert_allclose(r.rates_over_omega[0], 0.0, atol=1e-15)
    error = np.max(np.abs(r.angles_rad - r.linear_rad), axis=(0, 1))
    a = np.radians(start[0])
    assert np.all(error < 12.0 * a**2)
    assert 3.5 < error[0] / error[1] < 4.5
    assert np.all(r.max_abs_rad <= 1.2 * r.envelope_rad)
    assert np.all(r.jacobi_relative_drift < 1e-8)


def test_batch_linear_prediction_starts_with_the_angle_rates_of_the_motion():
    # From 10° with rates 0.1-0.2 Ω the 3-2-1 angle rates differ from ω_B/O by ~0.03:
    # the linear prediction must start with the motion's angle rates, not the body rates.
    h = 1e-4
    start = np.array([[10.0], [-8.0], [12.0]])
    r = _batch([PSIAKI], start, [[0.1], [-0.2], [0.15]], orbits=2 * h / TWO_PI, samples=3)

    def initial_rate(x):  # second-order one-sided difference, error O(h²)
        return (-3.0 * x[0] + 4.0 * x[1] - x[2]) / (2.0 * h)

    np.testing.assert_allclose(initial_rate(r.linear_rad), initial_rate(r.angles_rad), atol=1e-6)
    np.testing.assert_allclose(r.linear_rad[0], np.radians(start), atol=1e-15)


def test_batch_pitch_unstable_body_tumbles():
    r = _batch([PITCH_UNSTABLE], [[0.0], [1.0], [0.0]], np.zeros((3, 1)), orbits=2.0)
    assert r.success[0]
    assert not r.bounded[0]
    assert np.max(r.rotation_rad) > math.pi / 2
    # It left along pitch: a planar start stays planar (yaw and roll read 0, or π
    # together once pitch passes 90°).
    np.testing.assert_array_equal(r.rates_over_omega[:, [0, 2]], 0.0)
    assert np.max(np.abs(np.sin(r.angles_rad[:, [0, 2]]))) <= 1e-15


def test_batch_debra_delp_swings_wide_but_is_bounded():
    # From 1° in roll and yaw the linear transient of (150, 99, 102) reaches several
    # times its start; that is the body's own envelope, not a divergence.
    r = _batch([DEBRA_DELP[0]], [[1.0], [0.0], [1.0]], np.zeros((3, 1)), orbits=4.0, samples=81)
    assert r.success[0] and r.bounded[0]
    assert np.max(r.envelope_rad) > math.radians(3.0)
    assert np.max(r.max_abs_rad) > math.radians(3.0)
    assert np.max(r.rotation_rad) <= r.limit_rad[0]
    assert np.all(r.max_abs_rad[[0, 2]] <= 1.2 * r.envelope_rad[[0, 2]])
    assert r.jacobi_relative_drift[0] < 1e-8


def test_batch_pitch_only_start_never_leaves_the_plane():
    r = _batch(
        [PSIAKI, DEBRA_DELP[0]], [[0.0, 0.0], [5.0, 5.0], [0.0, 0.0]], [[0, 0], [0.2, 0.2], [0, 0]]
    )
    assert r.bounded.all()
    np.testing.assert_array_equal(r.max_abs_rad[[0, 2]], 0.0)
    assert np.all(r.max_abs_rad[1] > math.radians(5.0))


def test_batch_case_does_not_depend_on_its_batch():
    alone = _batch([PSIAKI], [[1.0], [1.0], [1.0]], np.zeros((3, 1)))
    together = _batch(
        [PITCH_UNSTABLE, PSIAKI, DEBRA_DELP[0]],
        [[0.0, 1.0, 1.0], [1.0, 1.0, 0.0], [0.0, 1.0, 1.0]],
        np.zeros((3, 3)),
    )
    np.testing.assert_array_equal(together.angles_rad[:, :, 1], alone.angles_rad[:, :, 0])
    np.testing.assert_array_equal(together.envelope_rad[:, 1], alone.envelope_rad[:, 0])
    np.testing.assert_array_equal(together.limit_rad[1], alone.limit_rad[0])
    assert together.bounded[1] == alone.bounded[0]
