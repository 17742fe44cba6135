"""No design meets the requirements: which requirement binds (exit 1's reason)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from design.bases import BUS_AND_TIP, TIP_KG, TIP_Z

from ggstab.design.load import load_problem
from ggstab.design.search import INVALID, search
from ggstab.output.design.design_json import closest_record


def spec(requirement: str) -> str:
    return f"""
[problem]
base = "base.toml"
minimize = ["mass_kg"]
sampler = "grid"
samples = 12

[[problem.variables]]
path = "{TIP_Z}"
low = 0.01
high = 3.0

[requirement]
{requirement}
"""


def test_a_requirement_no_candidate_meets_binds(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    # Pitch librates below sqrt(3) Ω for every body (k_P < 1): 1.74 is out of reach.
    bus_and_tip()
    result = search(
        load_problem(write("spec.toml", spec("min_pitch_frequency_over_omega = 1.74")))
    )
    assert not result.feasible and result.optimum is None and result.front == ()
    assert result.binding == ("min_pitch_frequency_over_omega",)
    assert not result.candidates["feasible"].any()
    assert np.all(result.candidates["slack_min_pitch_frequency_over_omega"] < 0)
    assert np.all(result.candidates["slack_stable"] >= 0)
    # How near it came, and where: the stiffest pitch is the highest tip (k_P grows
    # with it), the grid's top, 3 m, short of 1.74 Ω.
    closest = {c["name"]: c for c in closest_record(result)}
    best = closest["min_pitch_frequency_over_omega"]["best"]
    assert best["variables"] == {TIP_Z: 3.0}
    assert best["value"] == np.max(result.candidates["value_min_pitch_frequency_over_omega"])
    assert best["value"] < 1.74 and best["slack"] == pytest.approx(best["value"] - 1.74)


def test_requirements_met_apart_but_not_together_name_the_one_to_drop(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    # A long boom stiffens pitch but brings roll-yaw toward 2 Ω (the dumbbell's): the
    # gap from the harmonics wants it short.
    bus_and_tip()
    both = "min_pitch_frequency_over_omega = 1.7\nmin_harmonic_gap = 0.08"
    result = search(load_problem(write("spec.toml", spec(both))))
    pitch = result.candidates["slack_min_pitch_frequency_over_omega"] >= 0
    gap = result.candidates["slack_min_harmonic_gap"] >= 0
    assert pitch.any() and gap.any() and not (pitch & gap).any()
    assert not result.feasible
    (binding,) = result.binding
    assert binding in ("min_pitch_frequency_over_omega", "min_harmonic_gap")
    # Removing it frees the most candidates: the other requirement's.
    freed = gap if binding == "min_pitch_frequency_over_omega" else pitch
    kept = pitch if binding == "min_pitch_frequency_over_omega" else gap
    assert freed.sum() >= kept.sum()
    alone = (
        "min_harmonic_gap = 0.08"
        if binding != "min_harmonic_gap"
        else "min_pitch_frequency_over_omega = 1.7"
    )
    assert search(load_problem(write("spec.toml", spec(alone)))).feasible


def _tip_mass_design(write: Callable[[str, str], Path], low: float, high: float) -> Path:
    """A spec whose variable derives the tip mass: its box is not a config's range."""
    write(
        "base.toml",
        BUS_AND_TIP.format(tip_kg=0.5, tip_m=1.0)
        + '\n[design.variables]\nm = 0.5\n\n[design.set]\n"'
        + TIP_KG
        + '" = "m"\n',
    )
    return write(
        "spec.toml",
        f"""
[problem]
base = "base.toml"
minimize = ["mass_kg"]
sampler = "grid"
samples = 5

[[problem.variables]]
path = "design.m"
low = {low}
high = {high}
""",
    )


def test_a_candidate_that_is_no_body_is_invalid_not_unstable(
    write: Callable[[str, str], Path],
) -> None:
    # Tip masses -1, -0.5, 0, 0.5, 1: a component's mass is > 0, so the first three are
    # no body at all (a config refuses them), whatever their requirements' values say.
    result = search(load_problem(_tip_mass_design(write, -1.0, 1.0)))
    valid = result.candidates["valid"]
    assert valid.tolist() == [False, False, False, True, True]
    assert not result.candidates["feasible"][~valid].any()
    assert result.feasible and result.optimum is not None
    # The lightest body: the polish walks the tip mass from the sample 0.5 toward 0,
    # the bus alone being Lagrange; never into the invalid side.
    assert 0.0 < result.optimum.variables["design.m"] <= 0.5


def test_a_box_with_no_body_binds_itself(write: Callable[[str, str], Path]) -> None:
    result = search(load_problem(_tip_mass_design(write, -2.0, -1.0)))
    assert not result.candidates["valid"].any()
    assert not result.feasible and result.binding == (INVALID,)
