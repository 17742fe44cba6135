"""A published 3U gravity-gradient design recovered in order of magnitude.

E. Bender, *An Analysis of Stabilizing 3U CubeSats Using Gravity Gradient Techniques and
a Low Power Reaction Wheel*, senior project, California Polytechnic State University,
San Luis Obispo, June 2011 (abstract): with 33 cm booms and 400 g tip masses a 3U
CubeSat sees at most 6 degrees of angular displacement in yaw and pitch. Its orbit and
disturbances are not restated here; this base is the shipped 3U's (a 4 kg bus with two
deployed panels, configs/cubesat-3u-budget.toml) with a boom of 50 g/m from the bus top
along the vertical carrying a 400 g tip, drag and sunlight on its faces at 650 km (no
residual dipole). Given the paper's requirement, pointing within 6 degrees,
the shortest boom must come out within a factor of 10 of 33 cm.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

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
name = "boom"
shape = "boom"
root_m = [0.0, 0.0, 0.17]
direction = "+b3"
length_m = 0.33
mass_per_length_kg_m = 0.05
tip_mass_kg = 0.40

[orbit]
altitude_km = 650.0
inclination_deg = 98.0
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

BOOM = "spacecraft.components.boom.length_m"

SPEC = f"""
[problem]
name = "3U boom for 6 degrees"
base = "base.toml"
minimize = ["{BOOM}"]
samples = 16

[[problem.variables]]
path = "{BOOM}"
low = 0.03
high = 4.0

[requirement]
max_pointing_error_deg = 6.0
"""

PUBLISHED_BOOM_M = 0.33


def test_the_shortest_boom_for_six_degrees_is_of_the_published_order(
    write: Callable[[str, str], Path],
) -> None:
    write("base.toml", BASE)
    result = search(load_problem(write("spec.toml", SPEC)))
    assert result.optimum is not None
    boom = result.optimum.variables[BOOM]
    assert PUBLISHED_BOOM_M / 10 < boom < PUBLISHED_BOOM_M * 10, boom
    (pointing,) = (s for s in result.optimum.slacks if s.name == "max_pointing_error_deg")
    assert pointing.met and pointing.active and pointing.unit == "deg"
    # Shorter booms in the sample point worse than 6 degrees.
    shorter = result.candidates[BOOM] < boom
    assert shorter.any()
    assert (result.candidates["value_max_pointing_error_deg"][shorter] > 6.0).all()
