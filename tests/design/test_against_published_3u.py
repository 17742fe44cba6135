"""A published 3U gravity-gradient design recovered in order of magnitude.

E. Bender, *An Analysis of Stabilizing 3U CubeSats Using Gravity Gradient Techniques and
a Low Power Reaction Wheel*, senior project, California Polytechnic State University,
San Luis Obispo, June 2011 (abstract): with 33 cm booms and 400 g tip masses a 3U
CubeSat sees at most 6 degrees of angular displacement in yaw and pitch. Its orbit and
disturbances are not restated here; this base is the shipped 3U's (a 4 kg bus with two
deployed panels, configs/cubesat-3u-budget.toml) with a 400 g tip on a massless boom
from the bus top (z = 0.17 m) along the vertical, drag and sunlight on its faces at
600 km (no residual dipole). Given the paper's requirement, pointing within 6 degrees,
the shortest boom must come out within a factor of 10 of 33 cm.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from design.bases import TIP_Z

from ggstab.design.load import load_problem
from ggstab.design.search import search

BASE = """
[spacecraft]
name = "3U, 400 g tip"

[[spacecraft.components]]
name = "bus"
shape = "box"
mass_kg = 4.0
size_m = [0.10, 0.10, 0.34]

[[spacecraft.components]]
name = "panel +x"
shape = "plate"
mass_kg = 0.15
size_m = [0.30, 0.34]
orientation_deg = [0.0, 0.0, 90.0]
position_m = [0.20, 0.0, 0.0]

[[spacecraft.components]]
name = "panel -x"
shape = "plate"
mass_kg = 0.15
size_m = [0.30, 0.34]
orientation_deg = [0.0, 0.0, 90.0]
position_m = [-0.20, 0.0, 0.0]

[[spacecraft.components]]
name = "tip"
shape = "point"
mass_kg = 0.40
position_m = [0.0, 0.0, 0.50]

[orbit]
altitude_km = 600.0
inclination_deg = 97.8
raan_deg = 0.0
epoch = 2026-06-21T12:00:00Z

[aero]
accommodation = 1.0

[srp]
specular = 0.1
diffuse = 0.1

[environment]
solar = "mean"
"""

SPEC = f"""
[problem]
name = "3U boom for 6 degrees"
base = "base.toml"
minimize = ["{TIP_Z}"]
samples = 16

[[problem.variables]]
path = "{TIP_Z}"
low = 0.2
high = 4.0

[requirement]
max_pointing_error_deg = 6.0
"""

BUS_TOP_M = 0.17
PUBLISHED_BOOM_M = 0.33


def test_the_shortest_boom_for_six_degrees_is_of_the_published_order(
    write: Callable[[str, str], Path],
) -> None:
    write("base.toml", BASE)
    result = search(load_problem(write("spec.toml", SPEC)))
    assert result.optimum is not None
    boom = result.optimum.variables[TIP_Z] - BUS_TOP_M
    assert PUBLISHED_BOOM_M / 10 < boom < PUBLISHED_BOOM_M * 10, boom
    (pointing,) = (s for s in result.optimum.slacks if s.name == "max_pointing_error_deg")
    assert pointing.met and pointing.active and pointing.unit == "deg"
    # Shorter booms in the sample point worse than 6 degrees.
    shorter = result.candidates[TIP_Z] < result.optimum.variables[TIP_Z]
    assert shorter.any()
    assert (result.candidates["value_max_pointing_error_deg"][shorter] > 6.0).all()
