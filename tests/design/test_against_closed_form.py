"""The single-objective optimum against closed forms: the shortest boom for a pitch stiffness.

A bus (box, mass M_b, edges a, b, c along b1, b2, b3, centred at the origin) and a tip
mass m on a massless boom at height z along b3. About the centre of mass the tip and
bus add the reduced mass μ z², μ = M_b m / (M_b + m), to the roll and pitch moments:

    I1 = M_b (b² + c²) / 12 + μ z²,  I2 = M_b (a² + c²) / 12 + μ z²,  I3 = M_b (a² + b²) / 12.

Pitch librates at ω_p / Ω = sqrt(3 (I1 − I3) / I2) (PHYSICS.md), so ω_p / Ω >= f needs
μ z² (3 − f²) >= f² B2 − 3 (B1 − B3), B_k the bus's moments: the shortest boom is

    z* = sqrt((f² B2 − 3 (B1 − B3)) / (μ (3 − f²))).

With a boom of mass λ per length from the bus top h = c/2 (``shape = "boom"``), its rod
(λL at h + L/2, λL³/12 about its centre) and tip (at h + L) follow its length L, and the
shortest boom solves 3 (I1(L) − I3) = f² I2(L), the moments summed by hand.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
from design.bases import BOOM_BASE, BOOM_L, TIP_Z, boom_moments, shortest_tip_height

from ggstab.design.candidates import evaluate_candidates
from ggstab.design.load import load_problem
from ggstab.design.result import ACTIVE_RTOL
from ggstab.design.search import search


def spec(base: Path, f: float, *, sampler: str = "sobol", samples: int = 16) -> str:
    return f"""
[problem]
base = "{base.name}"
minimize = ["{TIP_Z}"]
sampler = "{sampler}"
samples = {samples}

[[problem.variables]]
path = "{TIP_Z}"
low = 0.2
high = 2.0

[requirement]
min_pitch_frequency_over_omega = {f!r}
"""


def test_shortest_boom_for_a_pitch_frequency_is_the_closed_form(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    base = bus_and_tip(tip_kg=0.5)
    result = search(load_problem(write("spec.toml", spec(base, 1.65))))
    expected = shortest_tip_height(1.65, 0.5)
    assert result.feasible and result.optimum is not None
    z = result.optimum.variables[TIP_Z]
    assert math.isclose(z, expected, rel_tol=1e-6), (z, expected)
    assert result.optimum.objectives[TIP_Z] == z
    (pitch,) = (s for s in result.optimum.slacks if s.name == "min_pitch_frequency_over_omega")
    assert pitch.met and pitch.active, pitch
    assert result.optimum.active == ("min_pitch_frequency_over_omega",)
    assert "SLSQP" in result.method and "polished" in result.method
    # The sampled candidates: feasible exactly where the closed form says (away from z*).
    zs = result.candidates[TIP_Z]
    assert np.array_equal(result.candidates["feasible"], zs >= expected)
    assert result.evaluations > zs.size  # the polish's cases are counted


def test_a_bound_at_the_optimum(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    # A stiffness the bus nearly has alone: the shortest boom the box allows meets it.
    base = bus_and_tip(tip_kg=0.5)
    assert shortest_tip_height(1.55, 0.5) < 0.2
    result = search(load_problem(write("spec.toml", spec(base, 1.55))))
    assert result.optimum is not None
    assert result.optimum.variables[TIP_Z] == 0.2
    assert result.optimum.active == ()
    assert all(s.slack > 0 for s in result.optimum.slacks)


def test_equality_at_the_limit_is_met(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    # The limit set to exactly what a grid point achieves: slack 0 meets it.
    base = bus_and_tip(tip_kg=0.5)
    grid = np.linspace(0.2, 2.0, 10)
    first = load_problem(write("spec.toml", spec(base, 1.6, sampler="grid", samples=10)))
    achieved = evaluate_candidates(first, grid[3:4, None]).values[
        "min_pitch_frequency_over_omega"
    ][0]
    problem = load_problem(
        write("spec.toml", spec(base, float(achieved), sampler="grid", samples=10))
    )
    result = search(problem)
    slack = result.candidates["slack_min_pitch_frequency_over_omega"]
    assert slack[3] == 0.0
    assert list(result.candidates["feasible"]) == [False] * 3 + [True] * 7
    assert result.optimum is not None
    (pitch,) = (s for s in result.optimum.slacks if s.name == "min_pitch_frequency_over_omega")
    assert pitch.met and pitch.active and 0.0 <= pitch.slack <= ACTIVE_RTOL * achieved
    assert math.isclose(result.optimum.variables[TIP_Z], grid[3], rel_tol=1e-9)


def test_shortest_boom_with_its_rod_and_tip_is_the_closed_form(
    write: Callable[[str, str], Path],
) -> None:
    # The boom's rod and tip follow its length: 3 (I1 − I3) = f² I2 solved for L.
    from scipy.optimize import brentq

    write("base.toml", BOOM_BASE)
    text = spec(Path("base.toml"), 1.65).replace(TIP_Z, BOOM_L)
    result = search(load_problem(write("spec.toml", text)))

    def excess(length: float) -> float:
        i1, i2, i3 = boom_moments(length)
        return 3 * (i1 - i3) - 1.65**2 * i2

    expected = brentq(excess, 0.2, 2.0, xtol=1e-14)
    assert result.optimum is not None
    assert math.isclose(result.optimum.variables[BOOM_L], expected, rel_tol=1e-6)
    assert result.optimum.active == ("min_pitch_frequency_over_omega",)


def test_least_pitch_moment_for_a_stability_margin(write: Callable[[str, str], Path]) -> None:
    # Moments alone: I1 = 100, I3 = 20 and the pitch moment I2 chosen. In the Lagrange
    # triangle the margin is the distance to its nearer stability edge, the axis k_R = 0
    # or the diagonal k_R = k_Y: min(k_R, (k_Y − k_R) / √2) (core/rigid/margin.py). Near
    # I2 = 102, k_R = (I2 − I1) / I3 = 0.1 is the nearer, so a margin of 0.1 needs
    # I2 >= I1 + 0.1 I3 = 102.
    write("base.toml", "[spacecraft]\ninertia_kg_m2 = [100.0, 110.0, 20.0]\n")
    text = """
[problem]
base = "base.toml"
minimize = ["spacecraft.inertia_kg_m2[1]"]
samples = 16

[[problem.variables]]
path = "spacecraft.inertia_kg_m2[1]"
low = 100.5
high = 115.0

[requirement]
min_margin = 0.1
"""
    result = search(load_problem(write("spec.toml", text)))
    assert result.optimum is not None
    i2 = result.optimum.variables["spacecraft.inertia_kg_m2[1]"]
    assert math.isclose(i2, 102.0, rel_tol=1e-9)
    k_r, k_y = (i2 - 100) / 20, (i2 - 20) / 100
    assert (k_y - k_r) / math.sqrt(2) > 0.1
    assert result.optimum.active == ("min_margin",)
