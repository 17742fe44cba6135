"""Frequency requirements' values against the libration frequencies written out here.

For the bus and tip (design/bases.py: the moments in closed form), the ratios
k_R = (I2 − I1)/I3, k_Y = (I2 − I3)/I1, k_P = (I1 − I3)/I2 give pitch sqrt(3 k_P) Ω and
roll–yaw ω² = Ω² (b1 ∓ sqrt(b1² − 4 b0)) / 2 with b1 = 1 + 3 k_Y + k_R k_Y,
b0 = 4 k_R k_Y (PHYSICS.md); Ω = sqrt(μ / R³) on the circular orbit at 550 km.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
from design.bases import M_BUS, TIP_Z, A, B, C

from ggstab.design.candidates import evaluate_candidates
from ggstab.design.load import load_problem

MU = 398600.4418e9
RADIUS = (6378.1363 + 550.0) * 1e3
TIP_KG = 0.5


def frequencies_over_omega(z: float) -> list[float]:
    mu = M_BUS * TIP_KG / (M_BUS + TIP_KG)
    i1 = M_BUS * (B**2 + C**2) / 12 + mu * z * z
    i2 = M_BUS * (A**2 + C**2) / 12 + mu * z * z
    i3 = M_BUS * (A**2 + B**2) / 12
    k_r, k_y, k_p = (i2 - i1) / i3, (i2 - i3) / i1, (i1 - i3) / i2
    b1, b0 = 1 + 3 * k_y + k_r * k_y, 4 * k_r * k_y
    root = math.sqrt(b1 * b1 - 4 * b0)
    return [math.sqrt(3 * k_p), math.sqrt((b1 - root) / 2), math.sqrt((b1 + root) / 2)]


def test_harmonic_gap_and_flexible_ratio(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    bus_and_tip(tip_kg=TIP_KG)
    spec = write(
        "spec.toml",
        f"""
[problem]
base = "base.toml"
minimize = ["mass_kg"]

[[problem.variables]]
path = "{TIP_Z}"
low = 0.05
high = 3.0

[requirement]
min_harmonic_gap = 0.05
flexible_modes_hz = [0.02, 0.5]
min_flexible_ratio = 8
""",
    )
    z = np.array([0.05, 0.3, 1.0, 3.0])
    ev = evaluate_candidates(load_problem(spec), z[:, None])
    omega = math.sqrt(MU / RADIUS**3)
    for k, zk in enumerate(z):
        f = frequencies_over_omega(float(zk))
        gap = min(abs(x - max(round(x), 1)) for x in f)
        ratio = 0.02 / (max(f) * omega / (2 * math.pi))  # the lowest mode over the highest
        assert math.isclose(ev.values["min_harmonic_gap"][k], gap, rel_tol=1e-9, abs_tol=1e-12)
        assert math.isclose(ev.values["min_flexible_ratio"][k], ratio, rel_tol=1e-9)
        assert math.isclose(ev.slacks["min_flexible_ratio"][k], ratio - 8, rel_tol=1e-9)
        assert math.isclose(ev.slacks["min_harmonic_gap"][k], gap - 0.05, rel_tol=1e-7)
    assert list(ev.values) == ["stable", "min_harmonic_gap", "min_flexible_ratio"]
