"""Design variables of the base (``[design]``): the search moves what they derive.

The bus-and-boom of test_against_closed_form with its deployed length written as a
relation, ``length * (1 - shortfall)``: the design chooses the nominal length and a
shortfall drawn per case shortens the deployed boom, its rod and tip following.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from design.bases import BOOM_BASE, BOOM_L, boom_moments
from scipy.optimize import brentq

from ggstab.design.candidates import draws
from ggstab.design.load import load_problem
from ggstab.design.search import search
from ggstab.errors import ConfigError

BASE = (
    BOOM_BASE
    + """
[design.variables]
length = 1.0
shortfall = 0.0

[design.set]
"spacecraft.components.boom.length_m" = "length * (1 - shortfall)"
"""
)

SPEC = """
[problem]
base = "base.toml"
minimize = ["design.length"]
samples = 16
uncertainty_samples = 20

[[problem.variables]]
path = "design.length"
low = 0.2
high = 2.0

[[problem.uncertainties]]
path = "design.shortfall"
error = "absolute"
distribution = "uniform"
low = 0.0
high = 0.1

[requirement]
min_pitch_frequency_over_omega = 1.65
"""


def shortest_boom(f: float) -> float:
    """The deployed length with 3 (I1 − I3) = f² I2, from the moments summed by hand."""

    def excess(length: float) -> float:
        i1, i2, i3 = boom_moments(length)
        return 3 * (i1 - i3) - f * f * i2

    return float(brentq(excess, 0.2, 2.0, xtol=1e-14))


def test_a_shortfall_through_the_relation_lengthens_the_nominal_boom(
    write: Callable[[str, str], Path],
) -> None:
    write("base.toml", BASE)
    problem = load_problem(write("spec.toml", SPEC))
    assert [d.path.text for d in problem.spec.derived] == [BOOM_L]
    result = search(problem)
    assert result.optimum is not None
    nominal = result.optimum.variables["design.length"]
    needed = shortest_boom(1.65)
    (shortfall,) = draws(problem).values()
    # 19 of the 20 deployed lengths reach the closed form's; a little shorter, fewer do.
    deployed = nominal * (1 - shortfall)
    assert np.count_nonzero(deployed >= needed * (1 - 1e-7)) >= 19
    assert np.count_nonzero(deployed * (1 - 1e-5) >= needed) < 19
    assert needed < nominal <= needed / 0.9 * (1 + 1e-9)


def test_a_number_a_relation_sets_is_not_a_variable(write: Callable[[str, str], Path]) -> None:
    write("base.toml", BASE)
    text = SPEC.replace('path = "design.length"', f'path = "{BOOM_L}"').replace(
        'path = "design.shortfall"', f'path = "{BOOM_L}"'
    )
    with pytest.raises(ConfigError) as info:
        load_problem(write("spec.toml", text))
    found = {i.key: i.message for i in info.value.issues}
    for key in ("problem.variables[0].path", "problem.uncertainties[0].path"):
        assert found[key].startswith(f"{BOOM_L} is set by [design.set] from ")
        assert "use the variable (design.length or design.shortfall)" in found[key]
