"""Loading a design spec: every problem at once, needs the base lacks, the work bounded."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest
from design.bases import BUS_AND_TIP, TIP_KG, TIP_Z

from ggstab.design.load import MAX_CANDIDATES, MAX_EVALUATIONS, MAX_SIMULATED, load_problem
from ggstab.errors import ConfigError

VARIABLE = f"""
[[problem.variables]]
path = "{TIP_Z}"
low = 0.2
high = 2.0
"""


def problems(path: Path, **kwargs: bool) -> dict[str, str]:
    with pytest.raises(ConfigError) as info:
        load_problem(path, **kwargs)
    found: dict[str, str] = {}
    for i in info.value.issues:
        found[i.key] = f"{found[i.key]}; {i.message}" if i.key in found else i.message
    return found


def test_a_valid_spec_becomes_frozen_domain_objects(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    bus_and_tip()
    spec = write(
        "spec.toml",
        f"""
[problem]
base = "base.toml"
minimize = ["mass_kg", "spacecraft.components[1].position_m[2]"]
samples = 8
{VARIABLE}
[[problem.variables]]
path = "{TIP_KG}"
low = 0.1
high = 1.0

[[problem.uncertainties]]
path = "{TIP_KG}"
distribution = "normal"
std = 0.05

[requirement]
min_margin = 0.05
""",
    )
    p = load_problem(spec)
    assert p.name == "spec" and p.sampler == "sobol" and p.samples == 8
    assert [v.path.text for v in p.variables] == [TIP_Z, TIP_KG]
    assert [(o.name, o.sense) for o in p.objectives] == [("mass_kg", "min"), (TIP_Z, "min")]
    assert p.objectives[0].label == "total mass (kg)"
    (u,) = p.uncertainties
    assert u.relative and u.distribution.kind == "normal" and u.distribution.mean == 0.0
    assert p.uncertainty_samples == 32  # the default, with an uncertainty
    assert [q.path.text for q in p.spec.parameters] == [TIP_Z, TIP_KG]
    assert p.requirement.min_margin == 0.05 and p.requirement.confidence == 0.95
    assert p.spec.simulation is None


def test_every_problem_at_once_with_its_key(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    bus_and_tip()
    spec = write(
        "spec.toml",
        """
[problem]
base = "base.toml"
minimize = ["weight"]

[[problem.variables]]
path = "spacecraft.components.tip.mass"
low = 1.0
high = 0.1

[[problem.variables]]
path = "spacecraft.components.tip.position_m[2]"
low = 2.0
high = 1.0

[[problem.uncertainties]]
path = "spacecraft.components.tip.mass_kg"
distribution = "normal"
std = 0.1
low = -0.5

[requirement]
max_pointing_error_deg = 6.0
min_upright_fraction = 0.5
""",
    )
    found = problems(spec)
    assert 'unknown path "spacecraft.components.tip.mass"' in found["problem.variables[0].path"]
    assert "did you mean" in found["problem.variables[0].path"]
    assert "expected low < high" in found["problem.variables[0]"]  # beside the path's
    assert "expected low < high" in found["problem.variables[1]"]
    assert "normal does not take low" in found["problem.uncertainties[0].low"]
    assert 'unknown objective "weight"' in found["problem.minimize[0]"]
    assert "needs a pointing budget" in found["requirement.max_pointing_error_deg"]
    assert "needs a [simulation] table" in found["requirement.min_upright_fraction"]


def test_schema_errors_name_their_keys(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    bus_and_tip()
    spec = write(
        "spec.toml",
        f"""
[problem]
base = "base.toml"
minimize = ["mass_kg"]
samples = "many"
sampler = "random"
{VARIABLE}
[requirement]
min_margin = 0.1
max_cone_deg = 5
confidence = 1.5
""",
    )
    found = problems(spec)
    assert {"problem.samples", "problem.sampler", "requirement.max_cone_deg"} <= set(found)
    # In the tool's words, not the validation library's ("Input should be less than 1").
    assert found["requirement.confidence"] == "expected a number < 1, got 1.5"


def test_not_a_design_spec(bus_and_tip: Callable[..., Path]) -> None:
    base = bus_and_tip()
    (message,) = problems(base).values()
    assert "this is a spacecraft config, not a design spec" in message


def test_an_inline_base_names_its_keys_under_base(write: Callable[[str, str], Path]) -> None:
    inline = BUS_AND_TIP.format(tip_kg=-1.0, tip_m=0.5).replace("[spacecraft", "[base.spacecraft")
    inline = inline.replace("[orbit]", "[base.orbit]")
    spec = write("spec.toml", f'[problem]\nminimize = ["mass_kg"]\n{VARIABLE}\n{inline}')
    assert any(key.startswith("base.spacecraft") for key in problems(spec))


def test_requirements_the_base_cannot_judge_are_refused(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    bus_and_tip()
    spec = write(
        "spec.toml",
        f"""
[problem]
base = "base.toml"
minimize = ["settling_days"]
{VARIABLE}
[simulation]
orbits = 2

[requirement]
max_settling_days = 10
min_flexible_ratio = 5
""",
    )
    found = problems(spec)
    assert 'kind = "hysteresis" or "eddy"' in found["requirement.max_settling_days"]
    objective = write(
        "objective.toml",
        f'[problem]\nbase = "base.toml"\nmaximize = ["margin", "pointing_deg"]\n{VARIABLE}',
    )
    assert "needs a pointing budget" in problems(objective)["problem.maximize[1]"]
    assert "not given" in found["requirement.min_flexible_ratio"]


def test_a_simulation_nothing_needs_is_refused(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    bus_and_tip()
    spec = write(
        "spec.toml",
        f'[problem]\nbase = "base.toml"\nminimize = ["mass_kg"]\n{VARIABLE}\n[simulation]\n',
    )
    assert "nothing is judged on simulated motion" in problems(spec)["simulation"]


def test_capture_needs_enough_starts_to_show_its_fraction(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    bus_and_tip()
    spec = write(
        "spec.toml",
        f"""
[problem]
base = "base.toml"
minimize = ["mass_kg"]
uncertainty_samples = 4
{VARIABLE}
[[problem.uncertainties]]
path = "simulation.angles_deg[1]"
error = "absolute"
distribution = "uniform"
low = -30.0
high = 30.0

[simulation]
orbits = 2

[requirement]
min_upright_fraction = 0.9
""",
    )
    message = problems(spec)["requirement.min_upright_fraction"]
    # 4 / (4 + 1.96²) = 0.51 at best; 0.9 needs m >= 0.9 z² / 0.1 = 34.6.
    assert "lower bound at confidence 0.95 is 0.51" in message
    assert "uncertainty_samples >= 35" in message


def test_the_work_is_bounded_before_anything_is_allocated(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    bus_and_tip()
    draws = f"""
[[problem.uncertainties]]
path = "{TIP_KG}"
distribution = "normal"
std = 0.05
"""
    text = f'[problem]\nbase = "base.toml"\nminimize = ["mass_kg"]\n{VARIABLE}{draws}'
    spec = write("spec.toml", text.replace("[problem]", "[problem]\nsamples = 1000000"))
    message = problems(spec)["problem.samples"]
    assert "1000000 candidates times 32 draws is 32000000 cases" in message
    assert f"the limit is {MAX_EVALUATIONS:,} without --force" in message
    assert load_problem(spec, force=True).samples == 1000000  # loaded, nothing evaluated
    grid = text.replace("[problem]", '[problem]\nsampler = "grid"\nsamples = 1001')
    variables = VARIABLE + VARIABLE.replace(TIP_Z, "spacecraft.components.bus.mass_kg")
    huge = write("huge.toml", grid.replace(VARIABLE, variables))
    message = problems(huge, force=True)["problem.samples"]
    assert "1002001 candidates; a design keeps every candidate" in message
    assert f"at most {MAX_CANDIDATES:,} (even with --force)" in message


def test_simulated_runs_are_bounded(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    bus_and_tip()
    spec = write(
        "spec.toml",
        f"""
[problem]
base = "base.toml"
maximize = ["capture"]
samples = 4096
uncertainty_samples = 8
{VARIABLE}
[[problem.uncertainties]]
path = "simulation.angles_deg[1]"
error = "absolute"
distribution = "normal"
std = 20.0

[simulation]
orbits = 2
""",
    )
    message = problems(spec)["problem.samples"]
    assert "up to 32768 simulated runs" in message
    assert f"{MAX_SIMULATED:,} without --force" in message


def test_counts_are_limited_before_any_path_is_resolved(write: Callable[[str, str], Path]) -> None:
    # No base file at all: the counts are refused first, each with its limit.
    names = ", ".join(f'"x{k}"' for k in range(9))
    spec = write(
        "spec.toml",
        f'[problem]\nbase = "missing.toml"\nminimize = [{names}]\n' + VARIABLE * 33,
    )
    found = problems(spec)
    assert found["problem.minimize"] == "9 objectives to minimize; a design takes at most 8"
    assert found["problem.variables"] == "33 variables; a design takes at most 32"


def test_a_relative_error_of_a_zero_is_refused(
    bus_and_tip: Callable[..., Path], write: Callable[[str, str], Path]
) -> None:
    # The tip's x position is 0: 0 * (1 + draw) is 0 on every draw, no error at all.
    bus_and_tip()
    uncertain = (
        '\n[[problem.uncertainties]]\npath = "spacecraft.components.tip.position_m[0]"\n'
        'distribution = "normal"\nstd = 0.1\n'
    )
    spec = write(
        "spec.toml",
        f'[problem]\nbase = "base.toml"\nminimize = ["mass_kg"]\n{VARIABLE}{uncertain}',
    )
    found = problems(spec)["problem.uncertainties[0].error"]
    assert "which is 0 in the base, is 0 on every draw" in found
    assert 'give error = "absolute"' in found
    absolute = spec.read_text(encoding="utf-8").replace(
        "std = 0.1", 'std = 0.1\nerror = "absolute"'
    )
    spec.write_text(absolute, encoding="utf-8")
    assert load_problem(spec).uncertainties[0].relative is False
