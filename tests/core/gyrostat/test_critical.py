"""A gyrostat exactly on a boundary of its stable set is critical, not stable.

Equality on a condition (a zero stiffness K11 = 0, K33 = 0 or k_P = 0; a zero or
repeated root with its Jordan block) is critical (PHYSICS.md), and the verdict agrees
with the wheel map's classifier cell for cell on those boundaries.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from helpers import cli, write
from hypothesis import given, settings
from hypothesis import strategies as st

from ggstab.core.gyrostat.verdict import Stability, gyrostat_stability
from ggstab.core.gyrostat.wheel import classify_wheel
from ggstab.core.motion.equations import RingDampers
from ggstab.core.rigid.ratios import k_ratios
from ggstab.core.rigid.regions import Region
from ggstab.exitcodes import ExitStatus

BODY = [150.0, 99.0, 102.0]
# Ω = 0.001 rad/s exactly enough: K33 = I2 − I1 + h/Ω is zero at h/Ω = 51 kg m², and
# K11 = 4 (I2 − I3) + h/Ω at h/Ω = 12 kg m².
PERIOD_MIN = 2.0 * math.pi / 0.001 / 60.0


def _config(h_over_omega: float, extra: str = "") -> str:
    return (
        f"[spacecraft]\ninertia_kg_m2 = {BODY}\n[orbit]\nperiod_min = {PERIOD_MIN!r}\n"
        f"[wheel]\nmomentum_N_m_s = {h_over_omega * 0.001!r}\n{extra}"
    )


@pytest.mark.parametrize("h", [51.0, 12.0], ids=["K33=0", "K11=0"])
def test_a_wheel_on_a_stiffness_boundary_is_critical_in_check(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], h: float
) -> None:
    r = cli(capsys, "check", write(tmp_path, "c.toml", _config(h)), "-f", "json")
    assert r.code == ExitStatus.UNSTABLE
    rec = json.loads(r.out)["results"][0]
    assert rec["stable"] is False and rec["stability"] == "critical"
    text = cli(capsys, "check", tmp_path / "c.toml")
    assert text.code == ExitStatus.UNSTABLE and "CRITICAL" in text.out
    md = cli(capsys, "check", tmp_path / "c.toml", "-f", "markdown")
    assert md.code == ExitStatus.UNSTABLE and "| CRITICAL |" in md.out


@pytest.mark.parametrize("h", [51.0, 12.0])
def test_stiffness_zero_is_critical_and_either_side_is_not(h: float) -> None:
    codes = [int(gyrostat_stability(BODY, x)[1]) for x in (h - 1e-3, h, h + 1e-3)]
    assert codes[1] == Stability.CRITICAL
    assert Stability.CRITICAL not in (codes[0], codes[2])


def test_critical_with_damped_and_free_rings() -> None:
    # K33 = 0 with a damped ring on roll: a zero root of the static stiffness.
    damped = RingDampers([0], [5.0], [1.0])
    assert gyrostat_stability(BODY, 51.0, damped)[1] == Stability.CRITICAL
    # A free 12 kg m² ring on yaw adds its J to K11 = 4 (I2 − I3) = −12: zero.
    free = RingDampers([2], [12.0], [0.0])
    assert gyrostat_stability(BODY, 0.0, free)[1] == Stability.CRITICAL
    # k_P = 0 (I1 = I3) with a damped ring on pitch.
    pitch = RingDampers([1], [5.0], [1.0])
    assert gyrostat_stability([100.0, 120.0, 100.0], 30.0, pitch)[1] == Stability.CRITICAL


def _plane_body(k_R: np.ndarray, k_Y: np.ndarray) -> np.ndarray:
    m = 1.0 - k_R * k_Y
    return np.stack([(1.0 - k_R) / m, np.ones_like(m), (1.0 - k_Y) / m], axis=-1)


#: Region code of the wheel map -> the gyrostat verdict's.
_SAME = {
    int(Region.LAGRANGE): int(Stability.DAMPING_ROBUST),
    int(Region.DEBRA_DELP): int(Stability.GYROSCOPIC),
    int(Region.CRITICAL): int(Stability.CRITICAL),
    int(Region.NONPHYSICAL): int(Stability.NONPHYSICAL),
}


def _agree(k_R: np.ndarray, k_Y: np.ndarray, H: float) -> tuple[np.ndarray, np.ndarray]:
    cells = classify_wheel(k_R, k_Y, H)
    _, verdict = gyrostat_stability(_plane_body(k_R, k_Y), H, valid=cells != Region.NONPHYSICAL)
    expected = np.array([_SAME.get(int(c), int(Stability.UNSTABLE)) for c in cells.ravel()])
    return expected.reshape(cells.shape), verdict


@settings(max_examples=200, deadline=None)
@given(st.floats(-0.95, 0.95), st.floats(-3.0, 3.0), st.booleans())
def test_cells_exactly_on_a_stiffness_boundary_agree_with_the_wheel_map(k_Y, H, roll):
    k_Y, H = np.float64(k_Y), np.float64(H)
    # On A = 0: k_R = (4 k_Y + H) / (k_Y (4 + H)); on C = 0: k_R = −H / (1 − k_Y (1 + H)).
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        k_R = (4 * k_Y + H) / (k_Y * (4 + H)) if roll else -H / (1 - k_Y * (1 + H))
    if not (np.isfinite(k_R) and abs(k_R) < 0.999):
        return
    expected, verdict = _agree(np.array([k_R]), np.array([k_Y]), H)
    assert verdict.tolist() == expected.tolist()
    if expected[0] != Stability.NONPHYSICAL:
        assert expected[0] in (Stability.CRITICAL, Stability.UNSTABLE)


@pytest.mark.parametrize("H", [0.0, 51.0 / 99.0, 12.0 / 99.0, -0.4, 1.5])
def test_a_grid_of_the_wheel_map_gets_the_verdict_of_check(H: float) -> None:
    k = np.linspace(-0.99, 0.99, 121)
    k_R, k_Y = np.meshgrid(k, k, indexing="ij")
    expected, verdict = _agree(k_R, k_Y, H)
    np.testing.assert_array_equal(verdict, expected)


@pytest.mark.parametrize("h", [51.0, 12.0])
def test_the_issue_cells_are_critical_in_the_wheel_map_too(h: float) -> None:
    k_R, k_Y = k_ratios(*BODY)
    assert classify_wheel(k_R, k_Y, h / BODY[1]) == Region.CRITICAL
