"""Capture judged on simulated starts: only candidates meeting the linear requirements fly."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
from design.bases import TIP_Z, shortest_tip_height

from ggstab.design.load import load_problem
from ggstab.design.search import search

SPEC = f"""
[problem]
base = "base.toml"
minimize = ["{TIP_Z}"]
maximize = ["capture"]
samples = 4
uncertainty_samples = 4

[[problem.variables]]
path = "{TIP_Z}"
low = 0.2
high = 2.0

[[problem.uncertainties]]
path = "simulation.angles_deg[1]"
error = "absolute"
distribution = "uniform"
low = -20.0
high = 20.0

[simulation]
orbits = 2
angles_deg = [0.0, 10.0, 5.0]

[requirement]
min_pitch_frequency_over_omega = 1.7
min_upright_fraction = 0.3
"""


def test_capture_of_the_candidates_meeting_the_linear_requirements(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    bus_and_tip()
    result = search(load_problem(write("spec.toml", SPEC)))
    c = result.candidates
    cheap = c["slack_min_pitch_frequency_over_omega"] >= 0
    assert cheap.any() and not cheap.all()
    # Four starts each, every one upright (a small libration): the lower end of the
    # Wilson interval of 4 of 4 is 4 / (4 + z²) at z = 1.96 (95 %).
    z = 1.959963984540054
    assert np.allclose(c["value_min_upright_fraction"][cheap], 4 / (4 + z * z), rtol=1e-12)
    assert np.all(c["capture"][cheap] == 1.0)
    assert np.all(np.isnan(c["slack_min_upright_fraction"][~cheap]))
    assert np.array_equal(c["feasible"], cheap)
    assert result.simulated == 4 * int(cheap.sum())
    assert result.evaluations == 4  # the draws move the start only: assessed once each
    assert f"{int(cheap.sum())} candidates meeting the linear requirements simulated" in (
        result.method
    )


def test_draws_of_the_start_alone_assess_each_candidate_once(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    # An error of 1e-300 relative leaves the tip mass as it is (1 + 1e-300 rounds to 1)
    # but is not a start: it makes every draw be assessed. The linear numbers, and the
    # starts simulated (the extra stream is drawn after the start's), are the same.
    bus_and_tip()
    once = search(load_problem(write("once.toml", SPEC)))
    extra = SPEC.replace(
        "[simulation]",
        """[[problem.uncertainties]]
path = "spacecraft.components.tip.mass_kg"
error = "relative"
distribution = "uniform"
low = -1e-300
high = 1e-300

[simulation]""",
    )
    every = search(load_problem(write("every.toml", extra)))
    assert (once.evaluations, every.evaluations) == (4, 16)
    assert once.simulated == every.simulated
    assert set(once.candidates) == set(every.candidates)
    for name, column in once.candidates.items():
        np.testing.assert_array_equal(column, every.candidates[name], err_msg=name)


def test_a_polished_optimum_is_simulated_at_its_end(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    # One objective: the polish follows the linear requirement to its closed form, and
    # the capture is checked there, by simulating the polished point's four starts.
    bus_and_tip(tip_kg=0.5)
    result = search(load_problem(write("spec.toml", SPEC.replace('maximize = ["capture"]', ""))))
    assert result.optimum is not None
    z = result.optimum.variables[TIP_Z]
    assert np.isclose(z, shortest_tip_height(1.7, 0.5), rtol=1e-6)
    assert result.optimum.active == ("min_pitch_frequency_over_omega",)
    capture = next(s for s in result.optimum.slacks if s.name == "min_upright_fraction")
    assert capture.met
    sampled = 4 * int((result.candidates["slack_min_pitch_frequency_over_omega"] >= 0).sum())
    assert result.simulated == sampled + 4
    assert "polished by SLSQP" in result.method
