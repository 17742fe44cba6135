"""Evaluate many variants of a base spacecraft at once (vectorized over cases).

A chunk of cases is a dict of parameter arrays; the base config supplies every
other number. Invalid variants (a non-positive size or mass, moments breaking the
triangle inequality, a non-positive-definite tensor, an orbit below the surface, a
negative damping, rings as heavy as the body about their axis, a wheel momentum, a
damping or a ring inertia outside the limits a config has) are data, not errors:
they get ``valid = False`` and region ``nonphysical``.

With a pitch wheel or a damping (in the base, or swept), the verdict is the damped
one, as ``check`` gives it (:func:`~ggstab.core.gyrostat.verdict.gyrostat_stability`:
stable, critical or unstable with the wheel and the rings, free ones included), and
``region_code`` stays the rigid body's region.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ggstab.core.body.physical import is_rigid_body
from ggstab.core.body.shapes import Component, body_properties
from ggstab.core.body.tensor import principal_axes
from ggstab.core.gyrostat.verdict import (
    MAX_RING_RATE_OVER_OMEGA,
    Stability,
    gyrostat_stability,
    ring_rate_over_omega,
    rings_fit,
)
from ggstab.core.motion.equations import RingDampers
from ggstab.core.orbit import circular_orbit
from ggstab.core.rigid.classifier import classify
from ggstab.core.rigid.margin import stability_margin
from ggstab.core.rigid.ratios import k_pitch, k_ratios
from ggstab.core.rigid.regions import Region, is_stable
from ggstab.core.rigid.roots import MODES, mode_summary
from ggstab.core.types import FloatArray
from ggstab.sweep.paths import POSITIVE_RANGE, SIGNED_MAX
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


def gyrostat(spec: SweepSpec) -> bool:
    """Whether a wheel momentum or a ring acts in the sweep (in the base, or swept).

    A ring of zero damping is not the rigid body (it spins freely), as in ``check``.
    """
    sc = spec.base.spacecraft
    swept = any(p.path.target[0] == "wheel" for p in spec.parameters)
    return swept or bool(sc.dampers) or sc.wheel_momentum_N_m_s != 0.0


def wheel_and_rings(
    spec: SweepSpec, values: dict[str, np.ndarray], n: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return each case's wheel momentum (N m s, shape (n,)), and ring inertias and dampings.

    The rings' arrays have shape (number of dampers, n), in ``[[damper]]`` order.
    """
    sc = spec.base.spacecraft
    wheel = parameter_si(values, spec, ("wheel", "momentum"))
    inertia = np.empty((len(sc.dampers), n))
    damping = np.empty((len(sc.dampers), n))
    for k, d in enumerate(sc.dampers):
        j = parameter_si(values, spec, ("damper", k, "inertia"))
        c = parameter_si(values, spec, ("damper", k, "damping"))
        inertia[k] = d.inertia_kg_m2 if j is None else j
        damping[k] = d.damping_N_m_s if c is None else c
    return (np.full(n, sc.wheel_momentum_N_m_s) if wheel is None else wheel), inertia, damping


def _rings_valid(spec: SweepSpec, tensor: FloatArray, inertia: FloatArray) -> np.ndarray:
    """Cases whose rings are positive, and lighter than the body about each ring's axis."""
    low, high = POSITIVE_RANGE  # check's bounds on a ring's inertia
    valid = np.asarray(np.all((inertia >= low) & (inertia <= high), axis=0), dtype=bool)
    axes = [d.axis for d in spec.base.spacecraft.dampers]
    if axes:
        moments = np.moveaxis(np.diagonal(tensor, axis1=1, axis2=2), -1, 0)
        valid &= np.all(rings_fit(axes, inertia, moments), axis=0)
    return valid


def _damped(
    spec: SweepSpec,
    body: FloatArray,
    omega: FloatArray,
    gyro: tuple[FloatArray, FloatArray, FloatArray],
    valid: np.ndarray,
) -> tuple[FloatArray, np.ndarray]:
    """Return the damped growth over Ω and the Stability code of the cases.

    NaN and :attr:`Stability.NONPHYSICAL` for invalid cases (not bodies, or no valid rings).
    """
    sc = spec.base.spacecraft
    wheel, ring_inertia, ring_damping = (x[..., valid] for x in gyro)
    run = np.flatnonzero(valid)
    moments = np.stack([body[run, i] for i in sc.attitude], axis=-1)  # on (o1, o2, o3)
    h = wheel / omega[run]
    dampers = None
    if sc.dampers:
        axes = np.array(sc.flight_damper_axes())
        dampers = RingDampers(axes, ring_inertia, ring_damping / omega[run])
    growth = np.full(valid.size, np.nan)
    code = np.full(valid.size, int(Stability.NONPHYSICAL), dtype=np.int8)
    if run.size:
        growth[run], code[run] = gyrostat_stability(moments, h, dampers)
    return growth, code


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
        (the rigid body's) and ``omega_rad_s`` when the orbit is known. With a wheel or
        a ring (:func:`gyrostat`) also ``growth_over_omega`` (the largest real part
        of all roots over Ω, the rings' included), ``damping_robust`` and
        ``stability_code`` (:class:`~ggstab.core.gyrostat.verdict.Stability`); ``stable``
        is then the damped verdict.
    """
    n = len(next(iter(values.values())))
    tensor, valid = _tensors(spec, values, n)
    gyro = wheel_and_rings(spec, values, n)
    wheel, ring_inertia, ring_damping = gyro
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        valid &= np.all(np.isfinite(tensor), axis=(-1, -2))
        valid &= _rings_valid(spec, tensor, ring_inertia)
        # check's bounds: past them the roots are rounding noise, not a verdict
        valid &= np.abs(wheel) <= SIGNED_MAX
        valid &= np.all((ring_damping >= 0.0) & (ring_damping <= SIGNED_MAX), axis=0)
        safe = np.where(valid[:, None, None], tensor, np.eye(3))
        body = principal_axes(safe, diagonal=spec.base.spacecraft.principal).moments
        valid &= is_rigid_body(body)  # the rule check applies, from the core
        body[~valid] = np.nan  # no moments for a variant that is not a body
        i1, i2, i3 = (body[:, i] for i in spec.base.spacecraft.attitude)
        omega, orbit_ok = _omega(spec, values, n)
        valid &= orbit_ok
        if omega is not None and ring_damping.size:  # a locked ring, as check refuses
            rate = ring_rate_over_omega(ring_damping / omega, ring_inertia)
            valid &= np.all(rate <= MAX_RING_RATE_OVER_OMEGA, axis=0)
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
    if gyrostat(spec):
        assert omega is not None  # a wheel or a damping needs an orbit (config, paths)
        growth, code = _damped(spec, body, omega, gyro, valid)
        cols["growth_over_omega"] = growth
        cols["damping_robust"] = code == Stability.DAMPING_ROBUST
        cols["stability_code"] = code
        cols["stable"] = valid & (
            (code == Stability.DAMPING_ROBUST) | (code == Stability.GYROSCOPIC)
        )
    if omega is not None:
        cols["omega_rad_s"] = np.where(valid, omega, np.nan)
        for m, name in enumerate(MODES):
            f = modes.frequency[:, m] * cols["omega_rad_s"]
            with np.errstate(divide="ignore", invalid="ignore"):
                cols[f"{name.replace('-', '_')}_period_s"] = np.where(f > 0, 2 * np.pi / f, np.nan)
    return cols
