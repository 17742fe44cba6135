"""Evaluate many variants of a base spacecraft at once (vectorized over cases).

A chunk of cases is a dict of parameter arrays; the base config supplies every
other number. Invalid variants (a non-positive size or mass, moments breaking the
triangle inequality, a non-positive-definite tensor, an orbit below the surface)
are data, not errors: they get ``valid = False`` and region ``nonphysical``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ggstab.core.body.physical import is_rigid_body
from ggstab.core.body.shapes import Component, body_properties
from ggstab.core.body.tensor import principal_axes
from ggstab.core.orbit import circular_orbit
from ggstab.core.rigid.classifier import classify
from ggstab.core.rigid.margin import stability_margin
from ggstab.core.rigid.ratios import k_pitch, k_ratios
from ggstab.core.rigid.regions import Region, is_stable
from ggstab.core.rigid.roots import MODES, mode_summary
from ggstab.core.types import FloatArray
from ggstab.sweep.spec import SweepSpec


def parameter_si(
    values: dict[str, np.ndarray], spec: SweepSpec, target: tuple[Any, ...]
) -> np.ndarray | None:
    """Return a parameter's values in SI, or None when no parameter sets ``target``."""
    for p in spec.parameters:
        if p.path.target == target:
            return np.asarray(values[p.path.text], dtype=np.float64) * p.path.to_si
    return None


def _tensors(
    spec: SweepSpec, values: dict[str, np.ndarray], n: int
) -> tuple[FloatArray, np.ndarray]:
    """Return body-axis tensors (n, 3, 3) and a mask of variants with valid parts."""
    sc = spec.base.spacecraft
    valid = np.ones(n, dtype=bool)
    if not sc.components:
        tensor = np.tile(sc.inertia_tensor_kg_m2, (n, 1, 1))
        for i in range(3):
            for j in range(i, 3):
                col = parameter_si(values, spec, ("tensor", i, j))
                if i == j and col is None:
                    col = parameter_si(values, spec, ("moment", i))
                if col is not None:
                    tensor[:, i, j] = tensor[:, j, i] = col
        return tensor, valid
    parts = []
    for index, comp in enumerate(sc.components):
        fields = {
            "mass_kg": np.full(n, comp.mass_kg, dtype=np.float64),
            "position_m": np.tile(comp.position_m, (n, 1)),
            "orientation_deg": np.tile(comp.orientation_deg, (n, 1)),
            "dims": np.tile(comp.dims, (n, 1)),
        }
        for p in spec.parameters:
            kind, *where = p.path.target
            if kind == "component" and where[0] == index:
                col = np.asarray(values[p.path.text], dtype=np.float64) * p.path.to_si
                if where[1] == "mass_kg":
                    fields["mass_kg"] = col
                else:
                    fields[where[1]][:, where[2]] = col
        valid &= fields["mass_kg"] > 0.0
        if fields["dims"].size:
            valid &= np.all(fields["dims"] > 0.0, axis=-1)
        parts.append(Component(comp.shape, **fields, name=comp.name))
    _, _, tensor = body_properties(parts)
    return tensor, valid


def _omega(
    spec: SweepSpec, values: dict[str, np.ndarray], n: int
) -> tuple[np.ndarray | None, np.ndarray]:
    """Return the orbit rate per case (or None without an orbit) and a validity mask."""
    orbit = spec.base.orbit
    if orbit is None:
        return None, np.ones(n, dtype=bool)

    def get(quantity: str, base: float) -> FloatArray:
        col = parameter_si(values, spec, ("orbit", quantity))
        return np.full(n, base) if col is None else col

    radius = orbit.body_radius_m
    resolved = circular_orbit(
        get("mu", orbit.mu_m3_s2),
        orbit.size,
        get("size", orbit.size_value),
        None if radius is None else get("body_radius", radius),
    )
    return resolved.omega_rad_s, resolved.valid


def evaluate(spec: SweepSpec, values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Analyse a chunk of cases.

    Parameters
    ----------
    spec : SweepSpec
    values : dict
        Parameter path -> values, all of one length n.

    Returns
    -------
    dict of ndarray
        Columns ``valid``, ``I1_kg_m2``..``I3_kg_m2`` (on roll, pitch, yaw), ``k_R``,
        ``k_Y``, ``k_P``, ``region_code``, ``stable``, ``margin``, the frequency
        (and, with an orbit, the period) of each mode, ``max_growth_rate_over_omega``
        and ``omega_rad_s`` when the orbit is known.
    """
    n = len(next(iter(values.values())))
    tensor, valid = _tensors(spec, values, n)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        valid &= np.all(np.isfinite(tensor), axis=(-1, -2))
        safe = np.where(valid[:, None, None], tensor, np.eye(3))
        body = principal_axes(safe, diagonal=spec.base.spacecraft.principal).moments
        valid &= is_rigid_body(body)  # the rule check applies, from the core
        body[~valid] = np.nan  # no moments for a variant that is not a body
        i1, i2, i3 = (body[:, i] for i in spec.base.spacecraft.attitude)
        omega, orbit_ok = _omega(spec, values, n)
        valid &= orbit_ok
        k_R, k_Y = k_ratios(i1, i2, i3)
        k_P = k_pitch(i1, i2, i3)
        nan = ~valid
        for arr in (k_R, k_Y, k_P):
            arr[nan] = np.nan
        codes = classify(k_R, k_Y, k_P=k_P)
        codes[nan] = Region.NONPHYSICAL
        margin = stability_margin(k_R, k_Y, k_P=k_P)
        modes = mode_summary(k_R, k_Y, k_P=k_P)
    cols: dict[str, np.ndarray] = {
        "valid": valid,
        "I1_kg_m2": i1,
        "I2_kg_m2": i2,
        "I3_kg_m2": i3,
        "k_R": k_R,
        "k_Y": k_Y,
        "k_P": k_P,
        "region_code": codes,
        "stable": is_stable(codes),
        "margin": margin,
    }
    for m, name in enumerate(MODES):
        cols[f"{name.replace('-', '_')}_frequency_over_omega"] = modes.frequency[:, m]
    cols["max_growth_rate_over_omega"] = modes.growth_rate.max(axis=-1)
    if omega is not None:
        cols["omega_rad_s"] = np.where(valid, omega, np.nan)
        for m, name in enumerate(MODES):
            f = modes.frequency[:, m] * cols["omega_rad_s"]
            with np.errstate(divide="ignore", invalid="ignore"):
                cols[f"{name.replace('-', '_')}_period_s"] = np.where(f > 0, 2 * np.pi / f, np.nan)
    return cols
