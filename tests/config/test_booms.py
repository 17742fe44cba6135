"""``shape = "boom"`` components: one table for a rod and its tip mass, and its errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers import CONFIGS, write

from ggstab.config import load_case
from ggstab.core.body.boom import Boom
from ggstab.errors import ConfigError

BUS = """
[spacecraft]
name = "boom test"
[[spacecraft.components]]
name = "bus"
shape = "box"
mass_kg = 8.0
size_m = [0.30, 0.20, 0.10]
"""

# configs/cubesat-boom.toml as it was written before booms: the rod and the tip placed
# by hand at the bus top (0.05) + length / 2 and + length.
HAND_PLACED = (
    BUS
    + """
[[spacecraft.components]]
name = "boom"
shape = "rod"
mass_kg = 0.2
length_m = 1.0
position_m = [0.0, 0.0, 0.55]
[[spacecraft.components]]
name = "tip"
shape = "point"
mass_kg = 0.5
position_m = [0.0, 0.0, 1.05]
[orbit]
altitude_km = 550.0
"""
)


def boom(**keys: str) -> str:
    """Return a boom table with the given keys (TOML text values)."""
    return "[[spacecraft.components]]\n" + "".join(f"{k} = {v}\n" for k, v in keys.items())


def issues_of(tmp_path: Path, text: str) -> list[str]:
    with pytest.raises(ConfigError) as info:
        load_case(write(tmp_path, "c.toml", text))
    return [str(issue) for issue in info.value.issues]


def test_the_shipped_boom_is_the_hand_placed_rod_and_tip(tmp_path: Path) -> None:
    shipped = load_case(CONFIGS / "cubesat-boom.toml").spacecraft
    hand = load_case(write(tmp_path, "hand.toml", HAND_PLACED)).spacecraft
    np.testing.assert_array_equal(shipped.inertia_tensor_kg_m2, hand.inertia_tensor_kg_m2)
    assert shipped.mass_kg == hand.mass_kg
    np.testing.assert_array_equal(shipped.center_of_mass_m, hand.center_of_mass_m)
    # One item in the mass model, two core parts.
    assert [type(c).__name__ for c in shipped.components] == ["Component", "Boom"]
    assert [(p.shape, p.name) for p in shipped.parts] == [
        ("box", "bus"),
        ("rod", "boom"),
        ("point", "boom tip"),
    ]


@pytest.mark.parametrize(
    ("direction", "unit"),
    [
        ('"b3"', [0.0, 0.0, 1.0]),
        ('"+b3"', [0.0, 0.0, 1.0]),
        ('"-b3"', [0.0, 0.0, -1.0]),
        ('"-b1"', [-1.0, 0.0, 0.0]),
        ('"+b2"', [0.0, 1.0, 0.0]),
        ("[0, 3, 4]", [0.0, 0.6, 0.8]),
        ("[0, -0.6e30, 0.8e30]", [0.0, -0.6, 0.8]),
    ],
)
def test_a_direction_is_a_signed_axis_or_a_vector_made_unit(
    tmp_path: Path, direction: str, unit: list[float]
) -> None:
    text = BUS + boom(
        shape='"boom"', direction=direction, length_m="1.0", mass_per_length_kg_m="0.2"
    )
    (_, b) = load_case(write(tmp_path, "c.toml", text)).spacecraft.components
    assert isinstance(b, Boom)
    np.testing.assert_allclose(b.direction, unit, rtol=1e-15, atol=1e-16)
    rod, tip = b.parts()
    np.testing.assert_allclose(tip.position_m, unit, rtol=1e-15, atol=1e-16)  # root 0, L 1
    assert float(tip.mass_kg) == 0.0  # tip_mass_kg defaults to 0: no tip
    assert float(rod.mass_kg) == pytest.approx(0.2, rel=1e-15)
    assert b.name == "component-2"


def test_every_problem_of_a_boom_at_once(tmp_path: Path) -> None:
    text = BUS + boom(
        shape='"boom"',
        mass_kg="1.0",
        position_m="[0, 0, 1]",
        orientation_deg="[0, 90, 0]",
        direction="[0, 0, 0]",
        length_m="-1.0",
        mass_per_length_kg_m="0",
        tip_mass_kg="-0.1",
    )
    allowed = (
        " (allowed here: name, shape, root_m, direction, length_m, mass_per_length_kg_m, "
        "tip_mass_kg, diameter_m)"
    )
    assert issues_of(tmp_path, text) == [
        "spacecraft.components[1].direction: expected a direction (a non-zero vector), "
        "got [0, 0, 0]",
        "spacecraft.components[1].length_m: expected a number > 0 (m), got -1.0",
        "spacecraft.components[1].mass_per_length_kg_m: expected a number > 0 (kg/m), got 0",
        "spacecraft.components[1].tip_mass_kg: expected a number >= 0 (kg), got -0.1",
        "spacecraft.components[1].mass_kg: a boom takes no mass_kg: its mass is "
        "mass_per_length_kg_m × length_m, plus tip_mass_kg" + allowed,
        "spacecraft.components[1].position_m: a boom takes no position_m: it starts at "
        "root_m and reaches along direction for length_m",
        "spacecraft.components[1].orientation_deg: a boom takes no orientation_deg: it "
        "points along direction",
    ]


def test_a_boom_needs_its_direction_length_and_mass_per_length(tmp_path: Path) -> None:
    assert issues_of(tmp_path, BUS + boom(shape='"boom"', lenght_m="1.0")) == [
        "spacecraft.components[1].direction: required key is missing",
        "spacecraft.components[1].length_m: required key is missing",
        "spacecraft.components[1].mass_per_length_kg_m: required key is missing",
        "spacecraft.components[1].lenght_m: unknown key; did you mean 'length_m'? (allowed "
        "here: name, shape, root_m, direction, length_m, mass_per_length_kg_m, tip_mass_kg, "
        "diameter_m)",
    ]


@pytest.mark.parametrize("direction", ['"b4"', '"+-b3"', '"z"', "true", "[0, 1]"])
def test_a_direction_that_is_neither_form_is_refused(tmp_path: Path, direction: str) -> None:
    text = BUS + boom(shape='"boom"', direction=direction, length_m="1", mass_per_length_kg_m="1")
    (issue,) = issues_of(tmp_path, text)
    assert issue.startswith(
        'spacecraft.components[1].direction: expected a body axis ("b3", "+b3", "-b3", any '
        "of b1, b2, b3) or a direction [x, y, z] in body axes, got "
    )


def test_a_boom_alone_is_a_line_of_mass_and_is_refused(tmp_path: Path) -> None:
    text = "[spacecraft]\n" + boom(
        shape='"boom"', direction='"b3"', length_m="1", mass_per_length_kg_m="1", tip_mass_kg="1"
    )
    (issue,) = issues_of(tmp_path, text)
    assert issue.startswith("spacecraft.components: not positive definite")


def test_boom_names_are_unique_among_the_components(tmp_path: Path) -> None:
    text = BUS + boom(
        name='"bus"', shape='"boom"', direction='"b3"', length_m="1", mass_per_length_kg_m="1"
    )
    assert issues_of(tmp_path, text) == [
        'spacecraft.components: name "bus" is used by components [0], [1]; names must be '
        "unique (sweeps address components by name)"
    ]


def test_a_boom_diameter_gives_the_rod_surface_a_hand_placed_rod_has(tmp_path: Path) -> None:
    # configs/cubesat-3u-budget.toml places its 2 m rod (0.012 m wide) and tip by hand.
    hand_text = (CONFIGS / "cubesat-3u-budget.toml").read_text(encoding="utf-8")
    start = hand_text.index('[[spacecraft.components]]\nname = "boom"')
    end = hand_text.index("[orbit]")
    boom_text = (
        hand_text[:start]
        + boom(
            name='"boom"',
            shape='"boom"',
            root_m="[0.0, 0.0, 0.17]",
            direction='"+b3"',
            length_m="2.0",
            mass_per_length_kg_m="0.05",
            tip_mass_kg="0.20",
            diameter_m="0.012",
        )
        + "\n"
        + hand_text[end:]
    )
    hand = load_case(write(tmp_path, "hand.toml", hand_text))
    shipped = load_case(write(tmp_path, "boom.toml", boom_text))
    np.testing.assert_array_equal(
        shipped.spacecraft.inertia_tensor_kg_m2, hand.spacecraft.inertia_tensor_kg_m2
    )
    assert hand.disturbances is not None and shipped.disturbances is not None
    a, b = hand.disturbances.surfaces, shipped.disturbances.surfaces
    assert a is not None and b is not None
    assert a.area_m2.shape == b.area_m2.shape == (6 + 2 + 2 + 18,)  # box, plates, rod
    for x, y in zip(a, b, strict=True):
        np.testing.assert_allclose(y, x, rtol=1e-15, atol=1e-15)
