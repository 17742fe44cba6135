"""The design spec schema (TOML), as strict pydantic models: types and unknown keys.

::

    schema_version = 1
    [problem]
    name = "3U boom sizing"
    base = "../cubesat-3u-design.toml"   # relative to the spec, or an inline [base]
    minimize = ["mass_kg"]               # objective names, or a variable's path
    sampler = "sobol"                    # or "grid"
    samples = 512                        # sobol: candidates; grid: points per variable

    [[problem.variables]]
    path = "spacecraft.components.boom.length_m"
    low = 0.1
    high = 1.5

    [[problem.uncertainties]]
    path = "spacecraft.components.boom.length_m"
    error = "relative"
    distribution = "uniform"
    low = -0.1
    high = 0.0

    [requirement]
    min_pitch_frequency_over_omega = 1.2
    max_pointing_error_deg = 6.0

Rules that span keys (paths against the base, bounds, what the base must have for a
requirement, the work's size) are checked in :mod:`ggstab.design.load`.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from ggstab.config.schema import SchemaVersion
from ggstab.sweep.schema import SimulationModel

Finite = Annotated[float, Field(allow_inf_nan=False)]
#: A fraction in [0, 1].
Fraction = Annotated[float, Field(ge=0.0, le=1.0, allow_inf_nan=False)]
#: A positive finite number.
Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]


#: Most draws per candidate: the same draws serve every candidate, evaluated a
#: candidate's draws at a time.
MAX_DRAWS = 100_000
#: Most design variables (a Sobol sequence has more dimensions; a box of more is not a
#: design a sampled search answers). These limits are checked in ggstab.design.load.
MAX_VARIABLES = 32
#: Most objectives of each sense.
MAX_OBJECTIVES = 8
#: Most uncertainties, and most flexible modes.
MAX_UNCERTAINTIES = 64


class _Strict(BaseModel):
    model_config = ConfigDict(strict=True, extra="forbid", frozen=True)


class VariableModel(_Strict):
    """One ``[[problem.variables]]`` entry: a number of the base and its box."""

    path: str = Field(
        description="The number of the base config the design chooses (any sweep path, "
        "e.g. spacecraft.components.boom.length_m or design.<name>)"
    )
    low: Finite = Field(description="Smallest value searched, in the key's unit")
    high: Finite = Field(description="Largest value searched (more than low)")


class UncertaintyModel(_Strict):
    """One ``[[problem.uncertainties]]`` entry: an error drawn around every candidate."""

    path: str = Field(description="The number it perturbs (any sweep path)")
    error: Literal["relative", "absolute"] = Field(
        "relative",
        description="relative: value = nominal * (1 + draw); absolute: value = nominal + draw",
    )
    distribution: Literal["normal", "uniform", "truncnormal"] = Field(
        description="What the draw comes from"
    )
    mean: Finite | None = Field(None, description="normal, truncnormal: the mean; default 0")
    std: Finite | None = Field(None, description="normal, truncnormal: standard deviation")
    low: Finite | None = Field(
        None, description="uniform: lower end; truncnormal: lower bound (default open)"
    )
    high: Finite | None = Field(
        None, description="uniform: upper end; truncnormal: upper bound (default open)"
    )


class ProblemTable(_Strict):
    """``[problem]``: what may change, what is wanted, how the box is searched."""

    name: str | None = Field(None, description="Shown in reports; default the file's name")
    base: str | None = Field(
        None,
        description="The base spacecraft config, relative to this spec (or an inline [base] "
        "table instead)",
    )
    minimize: list[str] = Field(
        [],
        description="Objectives to minimize: mass_kg, pointing_deg, settling_days, capture, "
        "margin, or a variable's path (its own value)",
    )
    maximize: list[str] = Field([], description="Objectives to maximize (the same names)")
    sampler: Literal["sobol", "grid"] = Field(
        "sobol",
        description="How the box is sampled: scrambled Sobol points, or an even grid",
    )
    samples: Annotated[int, Field(ge=1)] = Field(
        1024,
        description="sobol: candidates (a power of 2 balances best); grid: points per variable",
    )
    seed: Annotated[int, Field(ge=0)] = Field(
        0, description="Seeds the Sobol scrambling and the uncertainties' draws"
    )
    uncertainty_samples: Annotated[int, Field(ge=1, le=MAX_DRAWS)] = Field(
        32,
        description="Draws per candidate with uncertainties (the same draws for every "
        "candidate); 1 without uncertainties",
    )
    variables: Annotated[list[VariableModel], Field(min_length=1)] = Field(
        description="The numbers the design chooses, [[problem.variables]] tables"
    )
    uncertainties: list[UncertaintyModel] = Field(
        [], description="Errors drawn around every candidate, [[problem.uncertainties]]"
    )


class DesignRequirementModel(_Strict):
    """``[requirement]``: what every design must meet (each at ``confidence``)."""

    min_margin: Finite | None = Field(
        None,
        description="The stability margin (signed distance in the k-plane to the region's "
        "edge) at least this; every design must be stable in any case",
    )
    max_pointing_error_deg: (
        Annotated[float, Field(ge=0.0, le=180.0, allow_inf_nan=False)] | None
    ) = Field(
        None,
        description="The pointing budget's worst axis at most this, in degrees (needs "
        "disturbances in the base)",
    )
    stable_with_drag: bool | None = Field(
        None,
        description="Stable also with drag's stiffness about the equilibrium, as check "
        "--aero judges it (needs drag in the base: [aero] or [[surface]])",
    )
    min_upright_fraction: Fraction | None = Field(
        None,
        description="Capture: the lower bound (at confidence) of the fraction of the "
        "simulated starts that end upright at least this (needs [simulation] and "
        "uncertainties, e.g. on simulation.angles_deg)",
    )
    max_settling_days: Positive | None = Field(
        None,
        description="The measured magnetic settling at most this many days (needs "
        "[simulation] and hysteresis rods or eddy dampers in the base)",
    )
    min_pitch_frequency_over_omega: Positive | None = Field(
        None, description="The pitch libration frequency over the orbit rate at least this"
    )
    min_harmonic_gap: Annotated[float, Field(gt=0.0, lt=0.5, allow_inf_nan=False)] | None = Field(
        None,
        description="Every libration frequency at least this far from each multiple of the "
        "orbit rate, in units of the orbit rate (below 0.5)",
    )
    flexible_modes_hz: list[Positive] = Field(
        [], description="Flexible modes of the structure (Hz), kept above the libration"
    )
    min_flexible_ratio: Annotated[float, Field(ge=1.0, allow_inf_nan=False)] = Field(
        10.0,
        description="Each flexible mode at least this many times the highest libration frequency",
    )
    confidence: Annotated[float, Field(gt=0.0, lt=1.0, allow_inf_nan=False)] = Field(
        0.95,
        description="The fraction of the uncertainty draws each requirement must hold on "
        "(capture: the confidence of the upright fraction's lower bound)",
    )


class DesignSpecModel(_Strict):
    """A whole design spec file."""

    schema_version: SchemaVersion = Field(1, description="The file format's version")
    problem: ProblemTable = Field(description="What may change, what is wanted")
    base: dict[str, Any] | None = Field(
        None,
        description="Instead of problem.base: the base spacecraft inline, a whole config's "
        "tables under [base]",
    )
    requirement: DesignRequirementModel = Field(
        DesignRequirementModel(), description="What every design must meet"
    )
    simulation: SimulationModel | None = Field(
        None,
        description="Simulate the candidates that meet the other requirements from this "
        "start (capture and measured settling)",
    )
