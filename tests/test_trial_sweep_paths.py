"""Sweep paths of dampers and components whose names are not bare keys."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import cli, write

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
    assert r.code == 0, r.err
    assert json.loads(r.out)["parameters"][0]["path"] == f"damper.{name}.damping_N_m_s"
