"""Shared test helpers: write configs, run the CLI in-process."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest

from ggstab.cli import run

#: The tests' folder and the repository root, for test modules at any depth below.
TESTS = Path(__file__).resolve().parent
REPO = TESTS.parent
CONFIGS = REPO / "configs"
#: Reference rasters of the region map.
GOLDEN = TESTS / "golden"

PSIAKI = """
[spacecraft]
name = "Psiaki"
inertia_kg_m2 = [95.0, 110.0, 20.0]
[orbit]
period_min = 104.71975511965977
"""

# A 3U CubeSat with a 2 m boom and tip mass along b3: roll and pitch moments nearly
# equal (yaw stiffness Ω²(I2 − I1) = 6e-9 N m/rad at 550 km), the yaw moment small.
BOOM_3U = """
[spacecraft]
name = "3U, 2 m boom"
inertia_kg_m2 = [0.900, 0.905, 0.012]
[orbit]
altitude_km = 550.0
"""

PITCH_UNSTABLE = """
[spacecraft]
name = "pitchy"
inertia_kg_m2 = [40.0, 82.0, 70.0]
"""

# A box bus and a rod boom along b3 (the sweeps' base: a boom-length study).
ROD_BASE = """
[spacecraft]
name = "rod study"
[[spacecraft.components]]
name = "bus"
shape = "box"
mass_kg = 20.0
size_m = [1.2, 1.0, 0.8]
[[spacecraft.components]]
name = "boom"
shape = "rod"
mass_kg = 1.0
length_m = 1.0
"""


@dataclass
class Result:
    code: int
    out: str
    err: str


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def cli(capsys: pytest.CaptureFixture[str], *args: str | Path) -> Result:
    code = run([str(a) for a in args])
    captured = capsys.readouterr()
    return Result(code, captured.out, captured.err)


# Quoted keys: one holding a dot, one holding brackets, one a newline and a command.
HOSTILE_KEYS = (
    "[spacecraft]\n"
    "inertia_kg_m2 = [100.0, 90.0, 50.0]\n"
    '"a.b" = 1\n'
    '"x\\n::error::forged%0A,y" = 2\n'
    '"[0]" = 3\n'
)
