"""stable_with_drag: the verdict with drag's stiffness, as ``check --aero`` gives it."""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from helpers import REPO

from ggstab.api import analyze, load
from ggstab.design.load import load_problem
from ggstab.design.search import search
from ggstab.errors import ConfigError

BASE = (REPO / "configs" / "cubesat-3u-design.toml").read_text(encoding="utf-8")
LENGTH = "spacecraft.components.boom.length_m"
SPEC = f"""
[problem]
base = "base.toml"
minimize = ["mass_kg"]
sampler = "grid"
samples = 4

[[problem.variables]]
path = "{LENGTH}"
low = 0.3
high = 2.0

[requirement]
stable_with_drag = true
"""


def test_each_candidate_is_judged_as_check_aero_judges_it(
    write: Callable[[str, str], Path],
) -> None:
    write("base.toml", BASE)
    result = search(load_problem(write("spec.toml", SPEC)))
    lengths = result.candidates[LENGTH]
    found = result.candidates["value_stable_with_drag"]
    for length, share in zip(lengths, found, strict=True):
        text = re.sub(r"length_m = 1\.0\b", f"length_m = {float(length)!r}", BASE, count=1)
        # check's own verdict with drag's stiffness (computed with or without --aero;
        # --aero adds its margin, which takes check ten seconds a case).
        a = analyze(load(text))
        assert a.aero is not None
        expected = a.stable and bool(a.aero.stable[0])
        assert share == (1.0 if expected else 0.0), length
    # The undamped 3U: drag's off-diagonal coupling destabilizes the nearly free yaw, on
    # every boom here (check says so of the shipped example's optimum).
    assert not np.any(found)
    assert not result.feasible and result.binding == ("stable_with_drag",)


RINGS = """
[[damper]]
kind = "ring"
name = "roll-ring"
axis = "b1"
inertia_kg_m2 = 0.002
damping_N_m_s = 4e-6

[[damper]]
kind = "ring"
name = "yaw-ring"
axis = "b3"
inertia_kg_m2 = 0.002
damping_N_m_s = 4e-6
"""


def test_with_rings_drag_binds_below_an_altitude_as_check_says(
    write: Callable[[str, str], Path],
) -> None:
    # Damped in roll and yaw, the 3U holds against drag's coupling where the air is thin
    # enough: the verdict changes along the altitude, candidate by candidate as check's.
    base = BASE + RINGS
    write("base.toml", base)
    spec = SPEC.replace(LENGTH, "orbit.altitude_km").replace("low = 0.3", "low = 500.0")
    spec = spec.replace("high = 2.0", "high = 900.0").replace("samples = 4", "samples = 5")
    result = search(load_problem(write("spec.toml", spec)))
    altitudes = result.candidates["orbit.altitude_km"]
    found = result.candidates["value_stable_with_drag"]
    expected = []
    for altitude in altitudes:
        text = base.replace("altitude_km = 550.0", f"altitude_km = {float(altitude)!r}", 1)
        a = analyze(load(text))
        assert a.aero is not None
        expected.append(1.0 if a.stable and bool(a.aero.stable[0]) else 0.0)
    assert found.tolist() == expected
    assert 0.0 in expected and 1.0 in expected  # both sides of the altitude
    assert result.feasible and result.optimum is not None


def test_it_needs_drag(write: Callable[[str, str], Path]) -> None:
    no_drag = BASE.replace("[aero]", "[unused_aero]", 1)
    no_drag = re.sub(r"\[unused_aero\][^\[]*", "", no_drag)
    write("base.toml", no_drag)
    with pytest.raises(ConfigError) as info:
        load_problem(write("spec.toml", SPEC))
    (issue,) = [i for i in info.value.issues if i.key == "requirement.stable_with_drag"]
    assert "needs drag" in issue.message
