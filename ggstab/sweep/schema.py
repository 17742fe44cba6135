"""The sweep spec schema (TOML), as strict pydantic models: types and unknown keys.

Rules that span keys (a distribution's parameters, equal zip lengths, the case
count) are checked in :mod:`ggstab.sweep.load`.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict, Field
from pydantic_core import PydanticCustomError

from ggstab.config.schema import PositiveFinite, SchemaVersion, Vector3

Finite = Annotated[float, Field(allow_inf_nan=False)]

#: Integration tolerances a simulated sweep accepts: tighter than 1e-14 is below the
#: rounding of the state, looser than 1e-3 no longer tells bounded from tumbling.
RTOL_RANGE = (1e-14, 1e-3)


def _rtol_range(value: float) -> float:
    low, high = RTOL_RANGE
    if not low <= value <= high:
        raise PydanticCustomError(
            "positive_range",
            "expected a number from {low:g} to {high:g}",
            {"low": low, "high": high},
        )
    return value


Tolerance = Annotated[float, Field(allow_inf_nan=False), AfterValidator(_rtol_range)]


class _Strict(BaseModel):
    model_config = ConfigDict(strict=True, extra="forbid", frozen=True)


class RangeModel(_Strict):
    """``range = {start, stop, num, scale}``: evenly spaced values, both ends included."""

    start: Finite
    stop: Finite
    num: int
    scale: Literal["linear", "log"] = "linear"


class ParameterModel(_Strict):
    """One ``[[sweep.parameters]]`` entry."""

    path: str
    values: list[Finite] | None = None
    range: RangeModel | None = None
    distribution: Literal["normal", "uniform", "truncnormal"] | None = None
    mean: Finite | None = None
    std: Finite | None = None
    rel_std: Finite | None = None
    low: Finite | None = None
    high: Finite | None = None
    rel_half_width: Finite | None = None


class SweepTable(_Strict):
    """``[sweep]``."""

    name: str | None = None
    base: str | None = None
    mode: Literal["grid", "zip", "monte-carlo"] = "grid"
    samples: int | None = None
    seed: int | None = None
    parameters: Annotated[list[ParameterModel], Field(min_length=1)]


class RequirementModel(_Strict):
    """``[requirement]``: what a CI run must meet."""

    all_stable: bool | None = None
    min_stable_fraction: Annotated[float, Field(ge=0.0, le=1.0)] | None = None
    all_bounded: bool | None = None


class SimulationModel(_Strict):
    """``[simulation]``: every valid case is also simulated, from this start.

    ``samples_per_orbit`` defaults to 100 when ``sample_s`` is not given (not both);
    the number of samples per case is limited in :mod:`ggstab.sweep.load`, which
    imports the simulation only for a spec that has this table.
    """

    orbits: PositiveFinite = 20.0
    angles_deg: Vector3 = [1.0, 1.0, 1.0]
    rates_deg_s: Vector3 = [0.0, 0.0, 0.0]
    samples_per_orbit: Annotated[int, Field(ge=1)] | None = None
    sample_s: PositiveFinite | None = None
    rtol: Tolerance = 1e-10


class SpecModel(_Strict):
    """A whole sweep spec file."""

    schema_version: SchemaVersion = 1
    sweep: SweepTable
    base: dict[str, Any] | None = None
    requirement: RequirementModel | None = None
    simulation: SimulationModel | None = None
