"""Measured magnetic settling as a requirement and an objective (the shipped 3U with rods)."""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from ggstab.design.load import load_problem
from ggstab.design.search import search

ROOT = Path(__file__).resolve().parents[2]

SPEC = """
[problem]
base = "rods.toml"
minimize = ["settling_days"]
samples = 2

[[problem.variables]]
path = "damper.rods-b1.length_m"
low = 0.05
high = 0.15

[simulation]
orbits = 10
angles_deg = [0.0, 40.0, 10.0]
samples_per_orbit = 40
settle_from_deg = {start}
settle_to_deg = {end}

[requirement]
max_settling_days = 100
"""


@pytest.fixture
def rods(tmp_path: Path) -> None:
    shutil.copy(ROOT / "configs" / "cubesat-3u-rods.toml", tmp_path / "rods.toml")


@pytest.mark.usefixtures("rods")
def test_a_start_inside_the_end_threshold_has_settled_at_once(
    write: Callable[[str, str], Path],
) -> None:
    # The cone starts near 41 degrees, inside 45: settled from the first sample.
    result = search(load_problem(write("spec.toml", SPEC.format(start=60.0, end=45.0))))
    assert result.feasible and result.optimum is not None
    assert result.optimum.objectives["settling_days"] == 0.0
    assert np.all(result.candidates["value_max_settling_days"] == 0.0)
    assert result.simulated == 2
    assert "not polished" in result.method


@pytest.mark.usefixtures("rods")
def test_a_run_too_short_to_settle_fails_and_binds(write: Callable[[str, str], Path]) -> None:
    # From 40 to 15 degrees takes these rods about a week (configs/sweeps/
    # 3u-rods-settling.toml), some 100 orbits: not within 10.
    result = search(load_problem(write("spec.toml", SPEC.format(start=40.0, end=15.0))))
    assert not result.feasible
    assert result.binding == ("max_settling_days",)
    assert np.all(np.isinf(result.candidates["value_max_settling_days"]))
    assert np.all(result.candidates["slack_max_settling_days"] < 0)
