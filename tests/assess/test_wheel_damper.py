"""``check`` of a body with a pitch wheel and ring dampers: the damped verdict, the reports."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import REPO, cli, write

from ggstab.assess.analysis import analyze
from ggstab.config.load import load_case
from ggstab.exitcodes import ExitStatus
from ggstab.output.check.records import analysis_record

CONFIGS = REPO / "configs"
ORBIT = "[orbit]\naltitude_km = 800.0\n"
NEW_KEYS = {
    "stability",
    "damping_robust",
    "growth_over_omega",
    "growth_rate_per_s",
    "e_folding_orbits",
    "roots_with_dampers_over_omega",
    "krein",
    "wheel",
    "dampers",
}


def _ring(axis: str = "b3", j: object = 5.0, c: object = 0.005, extra: str = "") -> str:
    return (
        f'[[damper]]\nkind = "ring"\naxis = "{axis}"\ninertia_kg_m2 = {j}\n'
        f"damping_N_m_s = {c}\n{extra}"
    )


def _json(capsys: pytest.CaptureFixture[str], path: Path) -> tuple[int, dict]:
    r = cli(capsys, "check", path, "-f", "json")
    return r.code, json.loads(r.out)["results"][0]


# --- the shipped examples -----------------------------------------------------------


def test_damped_debra_delp_is_unstable(capsys: pytest.CaptureFixture[str]) -> None:
    code, rec = _json(capsys, CONFIGS / "debra-delp-damped.toml")
    assert code == ExitStatus.UNSTABLE
    assert rec["stable"] is False and rec["stability"] == "unstable"
    assert rec["damping_robust"] is False
    assert rec["region"] == "debra-delp"  # the rigid body's region keeps its meaning
    assert rec["failure_modes"] == ["roll-yaw-oscillatory"]
    assert rec["growth_over_omega"] > 0.0
    assert 5.0 < rec["e_folding_orbits"] < 50.0  # visible within tens of orbits
    assert len(rec["roots_with_dampers_over_omega"]) == 7
    assert max(r[0] for r in rec["roots_with_dampers_over_omega"]) == rec["growth_over_omega"]
    # The slow roll-yaw mode has negative energy: that is the one the damper drives.
    signs = [m["energy_sign"] for m in rec["krein"]]
    assert signs == [-1, 1]


def test_wheel_makes_debra_delp_damping_robust(capsys: pytest.CaptureFixture[str]) -> None:
    code, rec = _json(capsys, CONFIGS / "debra-delp-wheel.toml")
    assert code == ExitStatus.OK
    assert rec["stable"] is True and rec["stability"] == "damping_robust"
    assert rec["damping_robust"] is True
    assert rec["growth_over_omega"] == 0.0  # pitch is undamped (a yaw ring): Re λ = 0
    assert rec["e_folding_orbits"] is None
    assert [m["energy_sign"] for m in rec["krein"]] == [1, 1]
    omega = rec["omega_rad_s"]
    assert rec["wheel"]["momentum_over_omega_kg_m2"] == pytest.approx(0.1 / omega)
    roll_yaw = [r for r in rec["roots_with_dampers_over_omega"] if abs(abs(r[1]) - 1.206) > 1e-3]
    assert all(r[0] < 0.0 for r in roll_yaw)  # the damper damps roll and yaw


def test_report_shows_roots_growth_and_krein(capsys: pytest.CaptureFixture[str]) -> None:
    r = cli(capsys, "check", CONFIGS / "debra-delp-damped.toml")
    assert r.code == ExitStatus.UNSTABLE
    assert "UNSTABLE" in r.out and "All roots λ with the damper's state" in r.out
    assert "e-fold in 20" in r.out and "negative" in r.out


def test_undamped_debra_delp_is_gyroscopic(capsys: pytest.CaptureFixture[str]) -> None:
    code, rec = _json(capsys, CONFIGS / "debra-delp.toml")
    assert code == ExitStatus.OK
    assert rec["stability"] == "gyroscopic" and rec["damping_robust"] is False
    assert rec["growth_over_omega"] == 0.0
    assert [m["energy_sign"] for m in rec["krein"]] == [-1, 1]
    assert any("dissipation" in c for c in rec["cautions"])


def test_lagrange_with_a_pitch_ring_damps_pitch_only(tmp_path: Path) -> None:
    text = "[spacecraft]\ninertia_kg_m2 = [95.0, 110.0, 20.0]\n" + ORBIT + _ring("b2", 4.0, 0.01)
    a = analyze(load_case(write(tmp_path, "l.toml", text)))
    assert a.stable and a.damping_robust and a.growth_over_omega == 0.0
    roots = a.damped_roots_over_omega
    assert roots is not None and len(roots) == 7


def test_every_shipped_config_has_the_new_keys(capsys: pytest.CaptureFixture[str]) -> None:
    for path in sorted(CONFIGS.glob("*.toml")):
        _, rec = _json(capsys, path)
        assert rec.keys() >= NEW_KEYS, path


# --- h = 0 is the body without the tables (a free ring is not: test_gyrostat_free_ring)


@pytest.mark.parametrize("config", ["debra-delp.toml", "psiaki.toml", "pitch-unstable.toml"])
def test_zero_wheel_changes_nothing(tmp_path: Path, config: str) -> None:
    base = (CONFIGS / config).read_text(encoding="utf-8")
    plain = analysis_record(analyze(load_case(write(tmp_path, "c.toml", base))))
    zero = analysis_record(
        analyze(load_case(write(tmp_path, "c.toml", base + "\n[wheel]\nmomentum_N_m_s = 0.0\n")))
    )
    for key in plain.keys() - {"wheel"}:
        assert zero[key] == plain[key], key
