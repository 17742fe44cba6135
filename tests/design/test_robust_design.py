"""Robust design: requirements over common draws of a deployment shortfall, at a confidence."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
from design.bases import TIP_Z, shortest_tip_height

from ggstab.design.candidates import draws
from ggstab.design.load import load_problem
from ggstab.design.search import search

SPEC = f"""
[problem]
base = "base.toml"
minimize = ["{TIP_Z}"]
samples = 16
seed = 7
uncertainty_samples = 16

[[problem.variables]]
path = "{TIP_Z}"
low = 0.2
high = 2.0

[[problem.uncertainties]]
path = "{TIP_Z}"
error = "relative"            # the boom deploys short by up to 10 %
distribution = "uniform"
low = -0.1
high = 0.0

[requirement]
min_pitch_frequency_over_omega = 1.65
confidence = 0.9
"""


def test_a_shortfall_makes_the_boom_longer_by_what_the_draws_need(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    bus_and_tip(tip_kg=0.5)
    problem = load_problem(write("spec.toml", SPEC))
    result = search(problem)
    nominal = shortest_tip_height(1.65, 0.5)
    assert result.optimum is not None
    z = result.optimum.variables[TIP_Z]
    assert nominal < z <= nominal / 0.9
    # Each draw d deploys z (1 + d), which meets the frequency when z (1 + d) >= z*
    # (the closed form): at least ceil(0.9 * 16) = 15 of the 16 draws must, and a boom
    # a little shorter would leave fewer.
    (shortfall,) = draws(problem).values()
    assert np.all((shortfall >= -0.1) & (shortfall <= 0.0))
    need = math.ceil(0.9 * 16)
    assert np.count_nonzero(z * (1 + shortfall) >= nominal * (1 - 1e-7)) >= need
    assert np.count_nonzero(z * (1 - 1e-5) * (1 + shortfall) >= nominal) < need
    assert result.evaluations % 16 == 0  # every candidate at all 16 draws
    assert "16 draws" in result.method


def test_the_same_draws_for_every_candidate(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    bus_and_tip(tip_kg=0.5)
    problem = load_problem(write("spec.toml", SPEC))
    first, again = draws(problem), draws(problem)
    assert np.array_equal(first[TIP_Z], again[TIP_Z])
    other = load_problem(write("other.toml", SPEC.replace("seed = 7", "seed = 8")))
    assert not np.array_equal(draws(other)[TIP_Z], first[TIP_Z])
