"""Shared test helpers: write configs, run the CLI in-process."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest

from ggstab.cli import run

PSIAKI = """
[spacecraft]
name = "Psiaki"
inertia_kg_m2 = [95.0, 110.0, 20.0]
[orbit]
period_min = 104.71975511965977
"""

PITCH_UNSTABLE = """
[spacecraft]
name = "pitchy"
inertia_kg_m2 = [40.0, 82.0, 70.0]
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
