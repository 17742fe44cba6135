"""The Pareto front against a brute-force filter of an independent grid sweep."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
from design.bases import TIP_KG, TIP_Z
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from ggstab.design.load import load_problem
from ggstab.design.search import non_dominated, search
from ggstab.sweep.chunks import compute
from ggstab.sweep.load import load_spec

N = 9


def brute_force_front(f: np.ndarray) -> set[int]:
    """Rows no other row dominates (<= in all, < in one), every pair compared."""
    out = set()
    for i in range(f.shape[0]):
        if not any(
            np.all(f[j] <= f[i]) and np.any(f[j] < f[i]) for j in range(f.shape[0]) if j != i
        ):
            out.add(i)
    return out


def test_front_is_the_non_dominated_set_of_a_grid_sweep(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    base = bus_and_tip()
    design = write(
        "design.toml",
        f"""
[problem]
base = "base.toml"
minimize = ["mass_kg", "{TIP_Z}"]
sampler = "grid"
samples = {N}

[[problem.variables]]
path = "{TIP_KG}"
low = 0.1
high = 1.3

[[problem.variables]]
path = "{TIP_Z}"
low = 0.2
high = 1.0

[requirement]
min_pitch_frequency_over_omega = 1.65
""",
    )
    result = search(load_problem(design))
    # The same grid as a sweep (the last parameter fastest, as the design's grid).
    sweep = write(
        "sweep.toml",
        f"""
[sweep]
base = "{base.name}"
mode = "grid"

[[sweep.parameters]]
path = "{TIP_KG}"
range = {{ start = 0.1, stop = 1.3, num = {N} }}

[[sweep.parameters]]
path = "{TIP_Z}"
range = {{ start = 0.2, stop = 1.0, num = {N} }}
""",
    )
    spec = load_spec(sweep)
    values, cols = compute(spec, 0, spec.n_cases)
    mass = 4.0 + values[TIP_KG]  # the bus and the tip: the boom is massless
    feasible = cols["stable"] & (cols["pitch_frequency_over_omega"] >= 1.65)
    assert 0 < feasible.sum() < feasible.size  # the requirement cuts the grid
    idx = np.flatnonzero(feasible)
    objectives = np.stack([mass[idx], values[TIP_Z][idx]], axis=1)
    expected = {
        (values[TIP_KG][i], values[TIP_Z][i]) for i in idx[sorted(brute_force_front(objectives))]
    }

    found = {(d.variables[TIP_KG], d.variables[TIP_Z]) for d in result.front}
    assert found == expected
    assert len(result.front) >= 3
    assert np.array_equal(result.candidates["feasible"], feasible)
    assert np.array_equal(
        np.flatnonzero(result.candidates["on_front"]),
        np.sort(idx[sorted(brute_force_front(objectives))]),
    )
    # No member dominates another; sorted by the first objective; the optimum its first.
    f = np.array([[d.objectives["mass_kg"], d.objectives[TIP_Z]] for d in result.front])
    assert brute_force_front(f) == set(range(len(f)))
    assert np.all(np.diff(f[:, 0]) >= 0)
    assert result.optimum == result.front[0]
    assert "non-dominated" in result.method


@given(
    arrays(
        np.float64,
        st.tuples(st.integers(1, 40), st.integers(1, 3)),
        elements=st.integers(0, 4).map(float),  # small integers: many ties
    )
)
def test_non_dominated_equals_brute_force(f: np.ndarray) -> None:
    assert set(non_dominated(f).tolist()) == brute_force_front(f)
