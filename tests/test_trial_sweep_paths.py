"""Sweep paths of dampers and components whose names are not bare keys."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import cli, write

from ggstab.exitcodes import ExitStatus

BASE = """
[spacecraft]
inertia_kg_m2 = [150.0, 99.0, 102.0]

[orbit]
altitude_km = 800.0

[[damper]]
kind = "ring"
name = "{name}"
axis = "b3"
inertia_kg_m2 = 5.0
damping_N_m_s = 0.005
"""

SPEC = """
[sweep]
name = "s"
base = "base.toml"
mode = "zip"

[[sweep.parameters]]
path = "damper.{name}.damping_N_m_s"
values = [0.001, 0.01]
"""


@pytest.mark.parametrize("name", [" sp ", "yaw ring ", "a.b", "x[0]", "1st"])
def test_a_damper_is_swept_by_its_name_as_written(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, name: str
) -> None:
    write(tmp_path, "base.toml", BASE.format(name=name))
    spec = write(tmp_path, "spec.toml", SPEC.format(name=name))
    r = cli(capsys, "sweep", spec, "-q", "-f", "json")
    assert r.code == ExitStatus.OK, r.err
    assert json.loads(r.out)["parameters"][0]["path"] == f"damper.{name}.damping_N_m_s"


@pytest.mark.parametrize(
    ("path", "value"),
    [
        ("wheel.momentum_N_m_s", 1e31),
        ("wheel.momentum_N_m_s", -1e31),
        ("damper[0].damping_N_m_s", 1e31),
        ("damper[0].inertia_kg_m2", 1e-31),
    ],
)
def test_values_check_refuses_are_invalid_cases(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, path: str, value: float
) -> None:
    # Beyond the config's limits the roots are numerical noise (a wheel of 1e31 N m s
    # was "unstable" at 1.2 Ω); check refuses such a config, a sweep marks the case.
    write(tmp_path, "base.toml", BASE.format(name="r"))
    spec = SPEC.replace("damper.{name}.damping_N_m_s", path).replace(
        "[0.001, 0.01]", f"[0.001, {value!r}]"
    )
    rows = tmp_path / "rows.csv"
    r = cli(capsys, "sweep", write(tmp_path, "spec.toml", spec), "-q", "-o", rows)
    assert r.code == ExitStatus.OK, r.err
    lines = rows.read_text(encoding="utf-8").splitlines()
    valid = lines[0].split(",").index("valid")
    assert [line.split(",")[valid] for line in lines[1:]] == ["true", "false"]
