"""Bases the design tests search over, and the closed form of the shortest boom."""

import math

#: A 3U-like bus (4 kg, edges 0.12 x 0.10 x 0.34 m along b1, b2, b3) and a tip mass on a
#: massless boom along b3: I2 > I1 > I3 (Lagrange) at every tip height.
BUS_AND_TIP = """
[spacecraft]
name = "bus and tip"

[[spacecraft.components]]
name = "bus"
shape = "box"
mass_kg = 4.0
size_m = [0.12, 0.10, 0.34]

[[spacecraft.components]]
name = "tip"
shape = "point"
mass_kg = {tip_kg}
position_m = [0.0, 0.0, {tip_m}]

[orbit]
altitude_km = 550.0
"""

TIP_Z = "spacecraft.components.tip.position_m[2]"
TIP_KG = "spacecraft.components.tip.mass_kg"


M_BUS, A, B, C = 4.0, 0.12, 0.10, 0.34


def shortest_tip_height(f: float, m_tip: float) -> float:
    """Return z* (see test_against_closed_form): the shortest boom for pitch f."""
    b1 = M_BUS * (B**2 + C**2) / 12
    b2 = M_BUS * (A**2 + C**2) / 12
    b3 = M_BUS * (A**2 + B**2) / 12
    mu = M_BUS * m_tip / (M_BUS + m_tip)
    return math.sqrt((f * f * b2 - 3 * (b1 - b3)) / (mu * (3 - f * f)))


BOOM_BASE = """
[spacecraft]
name = "bus and boom"

[[spacecraft.components]]
name = "bus"
shape = "box"
mass_kg = 4.0
size_m = [0.12, 0.10, 0.34]

[[spacecraft.components]]
name = "boom"
shape = "boom"
root_m = [0.0, 0.0, 0.17]
direction = "+b3"
length_m = 1.0
mass_per_length_kg_m = 0.08
tip_mass_kg = 0.3

[orbit]
altitude_km = 550.0
"""
BOOM_L = "spacecraft.components.boom.length_m"


def boom_moments(length: float, lam: float = 0.08, tip: float = 0.3) -> tuple[float, ...]:
    """I1, I2, I3 of the bus, a thin rod of λL from the bus top and its tip, by hand."""
    top = C / 2
    masses = [M_BUS, lam * length, tip]
    heights = [0.0, top + length / 2, top + length]
    total = sum(masses)
    zc = sum(m * z for m, z in zip(masses, heights, strict=True)) / total
    spread = sum(m * (z - zc) ** 2 for m, z in zip(masses, heights, strict=True))
    rod = lam * length**3 / 12  # about its own centre, across it
    i1 = M_BUS * (B**2 + C**2) / 12 + rod + spread
    i2 = M_BUS * (A**2 + C**2) / 12 + rod + spread
    i3 = M_BUS * (A**2 + B**2) / 12
    return i1, i2, i3
