"""Hostile baselines: numbers JSON holds but a float cannot, values of the wrong kind."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import PSIAKI, cli, write

from ggstab.exitcodes import ExitStatus

WHEEL_SWEEP = """
[sweep]
name = "wheel"
mode = "grid"
base = "base.toml"

[[sweep.parameters]]
path = "wheel.momentum_N_m_s"
range = { start = 0.0, stop = 0.2, num = 9 }
"""

DAMPED = """
[spacecraft]
inertia_kg_m2 = [150.0, 99.0, 102.0]

[orbit]
altitude_km = 800.0

[[damper]]
kind = "ring"
axis = "b3"
inertia_kg_m2 = 5.0
damping_N_m_s = 0.005
"""


@pytest.mark.parametrize("value", [10**400, "inf"], ids=["huge-int", "inf"])
def test_check_baseline_number_too_large_for_a_float(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, value: object
) -> None:
    f = write(tmp_path, "sat.toml", PSIAKI)
    doc = json.loads(cli(capsys, "check", "-f", "json", f).out)
    doc["results"][0]["margin"] = 10**400 if value == 10**400 else 1e999
    base = tmp_path / "base.json"
    base.write_text(json.dumps(doc).replace("Infinity", "1e999"), encoding="utf-8")
    r = cli(capsys, "check", f, "--baseline", base, "--max-margin-drop", "0.01")
    assert r.code == ExitStatus.USAGE
    assert "results[0].margin" in r.err and "base.json" in r.err


@pytest.mark.parametrize(
    "at", ["abc", [1.0], 10**400, True], ids=["text", "array", "huge-int", "bool"]
)
def test_sweep_baseline_crossing_value_not_a_number(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, at: object
) -> None:
    write(tmp_path, "base.toml", DAMPED)
    spec = write(tmp_path, "spec.toml", WHEEL_SWEEP)
    summary = tmp_path / "summary.json"
    cli(capsys, "sweep", spec, "-q", "--summary", summary)
    doc = json.loads(summary.read_text(encoding="utf-8"))
    assert doc["crossings"]
    doc["crossings"][0]["at"] = {"wheel.momentum_N_m_s": at}
    base = tmp_path / "old.json"
    base.write_text(json.dumps(doc), encoding="utf-8")
    for fmt in ("github", "json", "markdown"):
        r = cli(capsys, "sweep", spec, "-q", "-f", fmt, "--baseline", base)
        assert r.code == ExitStatus.USAGE, (fmt, r.err)
        assert "crossings[0].at.wheel.momentum_N_m_s" in r.err and "old.json" in r.err


def test_sweep_baseline_fraction_too_large_for_a_float(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    write(tmp_path, "base.toml", DAMPED)
    spec = write(tmp_path, "spec.toml", WHEEL_SWEEP)
    summary = tmp_path / "summary.json"
    cli(capsys, "sweep", spec, "-q", "--summary", summary)
    doc = json.loads(summary.read_text(encoding="utf-8"))
    doc["stable_fraction"] = 10**400
    base = tmp_path / "old.json"
    base.write_text(json.dumps(doc), encoding="utf-8")
    r = cli(capsys, "sweep", spec, "-q", "--baseline", base)
    assert r.code == ExitStatus.USAGE and "stable_fraction" in r.err


def test_a_crossing_along_another_parameter_is_not_the_same_crossing(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    write(tmp_path, "base.toml", DAMPED)
    spec = write(tmp_path, "spec.toml", WHEEL_SWEEP)
    summary = tmp_path / "summary.json"
    cli(capsys, "sweep", spec, "-q", "--summary", summary)
    doc = json.loads(summary.read_text(encoding="utf-8"))
    [crossing] = doc["crossings"]
    crossing["at"] = {"orbit.altitude_km": 500.0}  # the baseline swept something else
    base = tmp_path / "old.json"
    base.write_text(json.dumps(doc), encoding="utf-8")
    r = cli(capsys, "sweep", spec, "-q", "-f", "json", "--baseline", base)
    statuses = [c["status"] for c in json.loads(r.out)["baseline"]["crossings"]]
    assert statuses == ["new", "vanished"]
