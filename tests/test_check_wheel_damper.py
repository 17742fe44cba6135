"""Issue 9 at the config and ``check`` edge: [wheel], [[damper]], the damped verdict."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import cli, write

from ggstab.assess.analysis import analyze
from ggstab.config.load import load_case
from ggstab.errors import ConfigError
from ggstab.output.check.records import analysis_record

REPO = Path(__file__).resolve().parents[1]
CONFIGS = REPO / "configs"
BODY = "[spacecraft]\ninertia_kg_m2 = [150.0, 99.0, 102.0]\n"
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


def _issues(tmp_path: Path, text: str) -> list[str]:
    with pytest.raises(ConfigError) as info:
        load_case(write(tmp_path, "c.toml", text))
    return [str(i) for i in info.value.issues]


def _json(capsys: pytest.CaptureFixture[str], path: Path) -> tuple[int, dict]:
    r = cli(capsys, "check", path, "-f", "json")
    return r.code, json.loads(r.out)["results"][0]


# --- schema -------------------------------------------------------------------------


def test_schema_errors_are_all_reported_at_once(tmp_path: Path) -> None:
    text = (
        BODY
        + ORBIT
        + '[wheel]\nmomentum_N_m_s = "1"\nspin = 2\n'
        + _ring("b4", -1.0, -0.1, "colour = 1\n")
        + '[[damper]]\nkind = "viscous-fluid"\naxis = "b1"\ninertia_kg_m2 = 1.0\n'
        + "damping_N_m_s = 0.0\n"
    )
    issues = _issues(tmp_path, text)
    joined = "\n".join(issues)
    assert 'wheel.momentum_N_m_s: expected a number (N m s), got "1" (a string)' in issues
    assert any(i.startswith("wheel.spin: unknown key") for i in issues)
    assert any(i.startswith("damper[0].axis: expected one of 'b1', 'b2' or 'b3'") for i in issues)
    assert "damper[0].inertia_kg_m2: expected a number > 0 (kg m^2), got -1.0" in issues
    assert "damper[0].damping_N_m_s: expected a number >= 0 (N m s), got -0.1" in issues
    assert any(i.startswith("damper[0].colour: unknown key") for i in issues)
    assert "damper[1].kind: expected one of 'ring', got \"viscous-fluid\"" in joined


def test_missing_keys(tmp_path: Path) -> None:
    issues = _issues(tmp_path, BODY + ORBIT + "[wheel]\n[[damper]]\naxis = 'b1'\n")
    assert "wheel.momentum_N_m_s: required key is missing" in issues
    assert "damper[0].kind: required key is missing" in issues
    assert "damper[0].inertia_kg_m2: required key is missing" in issues


def test_ring_inertia_must_be_smaller_than_the_body_moment(tmp_path: Path) -> None:
    issues = _issues(tmp_path, BODY + ORBIT + _ring("b2", 99.0))
    assert len(issues) == 1
    assert issues[0].startswith("damper[0].inertia_kg_m2: damper[0].inertia_kg_m2 = 99")
    assert "moment about b2, 99 kg m^2" in issues[0]
    assert "included in the body's tensor" in issues[0]
    # Two rings on one axis count together.
    issues = _issues(tmp_path, BODY + ORBIT + _ring("b1", 80.0) + _ring("b1", 80.0))
    assert len(issues) == 1 and issues[0].startswith("damper: the rings about b1 ([0], [1])")


def test_wheel_or_damping_without_orbit_is_an_error(tmp_path: Path) -> None:
    issues = _issues(tmp_path, BODY + "[wheel]\nmomentum_N_m_s = 0.1\n" + _ring())
    assert len(issues) == 2
    assert issues[0].startswith("wheel.momentum_N_m_s: 0.1 N m s needs an [orbit]")
    assert issues[1].startswith("damper[0].damping_N_m_s: 0.005 N m s needs an [orbit]")
    # Zero momentum and damping need no orbit.
    load_case(write(tmp_path, "z.toml", BODY + "[wheel]\nmomentum_N_m_s = 0.0\n" + _ring(c=0.0)))


def test_duplicate_damper_names(tmp_path: Path) -> None:
    named = _ring(extra='name = "r"\n')
    issues = _issues(tmp_path, BODY + ORBIT + named + named)
    assert issues == [
        'damper: name "r" is used by dampers [0], [1]; names must be unique '
        "(sweeps address dampers by name)"
    ]


def test_damper_axes_follow_the_attitude(tmp_path: Path) -> None:
    text = (
        BODY
        + ORBIT
        + '[attitude]\nalong_track = "b3"\norbit_normal = "b1"\nradial = "b2"\n'
        + _ring("b1")
    )
    sc = load_case(write(tmp_path, "a.toml", text)).spacecraft
    assert sc.dampers[0].axis == 0 and sc.flight_damper_axes() == (1,)


# --- the shipped examples -----------------------------------------------------------


def test_damped_debra_delp_is_unstable(capsys: pytest.CaptureFixture[str]) -> None:
    code, rec = _json(capsys, CONFIGS / "debra-delp-damped.toml")
    assert code == 1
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
    assert code == 0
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
    assert r.code == 1
    assert "UNSTABLE" in r.out and "damper states" in r.out
    assert "e-fold in 20" in r.out and "negative" in r.out


def test_undamped_debra_delp_is_gyroscopic(capsys: pytest.CaptureFixture[str]) -> None:
    code, rec = _json(capsys, CONFIGS / "debra-delp.toml")
    assert code == 0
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
