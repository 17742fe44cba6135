"""The margin with a wheel or dampers: the k-plane distance to the stable set they leave.

Checked against a brute-force nearest cell over a fine grid of the classified plane,
against closed-form curves of the wheel conditions, at the boundary itself, against the
rigid margin at H = 0, and at ``check``'s edge (``--min-margin``).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from helpers import cli, write
from scipy.optimize import minimize_scalar

from ggstab.core.gyrostat.margin import gyrostat_margin
from ggstab.core.gyrostat.verdict import Stability, gyrostat_stability
from ggstab.core.gyrostat.wheel import classify_wheel
from ggstab.core.motion.equations import RingDampers
from ggstab.core.rigid.margin import stability_margin
from ggstab.core.rigid.regions import Region
from ggstab.exitcodes import ExitStatus

GRID = np.linspace(-0.9995, 0.9995, 1000)  # cell centres 0.002 apart
SPACING = GRID[1] - GRID[0]


def _brute(
    k_R: float, k_Y: float, stable: np.ndarray, physical: np.ndarray
) -> tuple[float, float]:
    """Distances to the nearest cell centres not stable (physical) and stable."""
    ky, kr = np.meshgrid(GRID, GRID)  # rows k_R, columns k_Y
    d = np.hypot(kr - k_R, ky - k_Y)
    return float(np.min(d[physical & ~stable])), float(np.min(d[stable]))


def _wheel_plane(H: float) -> tuple[np.ndarray, np.ndarray]:
    codes = classify_wheel(GRID[:, None], GRID[None, :], H)
    stable = (codes == Region.LAGRANGE) | (codes == Region.DEBRA_DELP)
    return stable, codes != Region.NONPHYSICAL


@pytest.mark.parametrize("H", [0.0, 0.3, -0.2, 2.0])
def test_against_the_nearest_cell_of_the_classified_wheel_plane(H: float) -> None:
    stable, physical = _wheel_plane(H)
    rng = np.random.default_rng(7)
    k_R, k_Y = rng.uniform(-0.95, 0.95, 12), rng.uniform(-0.95, 0.95, 12)
    margin = gyrostat_margin(k_R, k_Y, H)
    inside = np.isin(classify_wheel(k_R, k_Y, H), (Region.LAGRANGE, Region.DEBRA_DELP))
    for m, kr, ky, s in zip(margin, k_R, k_Y, inside, strict=True):
        to_unstable, to_stable = _brute(kr, ky, stable, physical)
        expected = to_unstable if s else -to_stable
        # The grid's nearest cell centre is within half a cell diagonal of the boundary.
        assert m == pytest.approx(expected, abs=SPACING), (kr, ky)


def test_with_dampers_against_the_nearest_cell_of_the_classified_plane() -> None:
    # A damped 20 kg m² roll ring on a 100 kg m² pitch moment, and a wheel.
    i2, H = 100.0, 0.2
    rings = RingDampers([0], [20.0], [3.0])
    grid = np.linspace(-0.995, 0.995, 200)
    kr, ky = np.meshgrid(grid, grid, indexing="ij")
    m = 1.0 - kr * ky
    moments = i2 * np.stack([(1 - kr) / m, np.ones_like(m), (1 - ky) / m], axis=-1)
    _, code = gyrostat_stability(moments.reshape(-1, 3), H * i2, rings)
    code = code.reshape(kr.shape)
    stable = (code == Stability.GYROSCOPIC) | (code == Stability.DAMPING_ROBUST)
    physical = code != Stability.NONPHYSICAL
    points = [(0.3, 0.8), (-0.5, -0.02), (0.1, 0.5), (0.6, 0.2)]
    got = gyrostat_margin([p[0] for p in points], [p[1] for p in points], H, rings, i2)
    for g, (r, y) in zip(got, points, strict=True):
        d = np.hypot(kr - r, ky - y)
        _, here = gyrostat_stability(
            i2 * np.array([(1 - r) / (1 - r * y), 1.0, (1 - y) / (1 - r * y)]), H * i2, rings
        )
        inside = int(here) in (Stability.GYROSCOPIC, Stability.DAMPING_ROBUST)
        expected = np.min(d[physical & ~stable]) if inside else -np.min(d[stable])
        assert g == pytest.approx(expected, abs=grid[1] - grid[0]), (r, y)


def test_a_pitch_ring_leaves_the_wheel_margin_unchanged() -> None:
    # A ring on b2 does not reach roll–yaw, always fits (I2 is the configured one), and
    # a damped pitch with k_P > 0 stays stable: the stable set is the wheel map's.
    points = ([0.2, 0.5, -0.5, 0.4], [0.9, 0.7, -0.02, 0.1])
    alone = gyrostat_margin(*points, 0.3)
    ring = gyrostat_margin(*points, 0.3, RingDampers([1], [30.0], [2.0]), 100.0)
    np.testing.assert_allclose(ring, alone, atol=1e-9)


def _distance_to_curve(k_R: float, k_Y: float, curve, lo: float, hi: float) -> float:
    xs = np.linspace(lo, hi, 20001)
    i = int(np.argmin(np.hypot(xs - k_Y, curve(xs) - k_R)))
    res = minimize_scalar(
        lambda x: np.hypot(x - k_Y, curve(x) - k_R),
        bounds=(xs[max(i - 1, 0)], xs[min(i + 1, xs.size - 1)]),
        method="bounded",
        options={"xatol": 1e-13},
    )
    return float(res.fun)


def test_the_distance_to_the_yaw_stiffness_curve_in_closed_form() -> None:
    # Near k_R = 0 with a small wheel the nearest boundary is C = k_R + H/j3 = 0, i.e.
    # k_R = −H / (1 − k_Y (1 + H)) (the wheel conditions solved for k_R).
    H = 0.01
    k_R, k_Y = 0.0, 0.5
    expected = _distance_to_curve(k_R, k_Y, lambda x: -H / (1.0 - x * (1.0 + H)), -0.9, 0.9)
    assert gyrostat_margin(k_R, k_Y, H) == pytest.approx(expected, abs=2e-9)
    # A stable point nearer the pitch diagonal than any roll–yaw curve: (k_Y − k_R)/√2.
    assert float(gyrostat_margin(0.55, 0.6, 0.01)) == pytest.approx(0.05 / np.sqrt(2), abs=2e-9)


def test_on_the_boundary_the_margin_is_zero_and_signs_follow_the_side() -> None:
    H = 0.25
    k_Y = 0.25
    k_R = -H / (1 - k_Y * (1 + H))  # on C = 0
    assert float(gyrostat_margin(k_R, k_Y, H)) == 0.0
    assert float(gyrostat_margin(k_R + 1e-3, k_Y, H)) > 0.0
    assert float(gyrostat_margin(k_R - 1e-3, k_Y, H)) < 0.0
    assert float(gyrostat_margin(0.3, 0.3, H)) == 0.0  # the pitch diagonal
    assert np.isnan(gyrostat_margin(0.5, 1.5, H))  # not a body


def test_at_zero_wheel_it_is_the_rigid_margin() -> None:
    rng = np.random.default_rng(3)
    k_R, k_Y = rng.uniform(-0.99, 0.99, 60), rng.uniform(-0.99, 0.99, 60)
    np.testing.assert_allclose(
        gyrostat_margin(k_R, k_Y, 0.0), stability_margin(k_R, k_Y), atol=5e-5
    )
    # Vertices of the rigid regions: exactly on the boundary.
    assert float(gyrostat_margin(0.0, 0.0, 0.0)) == 0.0
    v = (3 * 5**0.5 - 7) / 2
    assert float(gyrostat_margin(v, v, 0.0)) == 0.0


def test_an_axisymmetric_bus_with_a_small_wheel_passes_a_margin_gate(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # I1 = I2 > I3 (a boom on the radial axis): rigid, k_R = 0 (critical, margin 0). A
    # 1 mN m s wheel makes K33 = h/Ω > 0: stiffness-stable. With H ≈ 15 the nearest
    # boundary is the pitch diagonal, at (k_Y − k_R)/√2 = (2/3)/√2.
    text = (
        '[spacecraft]\nname = "bus"\ninertia_kg_m2 = [0.06, 0.06, 0.02]\n'
        "[orbit]\naltitude_km = 500.0\n[wheel]\nmomentum_N_m_s = 0.001\n"
    )
    path = write(tmp_path, "bus.toml", text)
    r = cli(capsys, "check", path, "--min-margin", "0.05", "-f", "json")
    assert r.code == ExitStatus.OK
    rec = json.loads(r.out)["results"][0]
    assert rec["stability"] == "damping_robust"
    assert rec["margin"] == pytest.approx((2.0 / 3.0) / np.sqrt(2.0), abs=1e-9)
    assert rec["below_min_margin"] is False
