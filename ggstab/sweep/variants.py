"""A chunk's variants of the base spacecraft: swept numbers in SI, and its mass model.

Shared by the evaluation of a chunk (:mod:`ggstab.sweep.evaluate`) and its pointing
budget (:mod:`ggstab.sweep.pointing_columns`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ggstab.core.body.boom import Boom, unit_direction
from ggstab.core.body.shapes import Component, body_properties
from ggstab.core.magnetic.hysteresis import MAX_PEAK_PERMEABILITY, peak_permeability
from ggstab.core.types import FloatArray
from ggstab.sweep.spec import SweepSpec


def parameter_si(
    values: dict[str, np.ndarray], spec: SweepSpec, target: tuple[Any, ...]
) -> np.ndarray | None:
    """Return a swept or derived number's values in SI, or None when nothing sets ``target``."""
    for path in spec.paths:
        if path.target == target:
            return np.asarray(values[path.text], dtype=np.float64) * path.to_si
    return None


@dataclass(frozen=True)
class MassModel:
    """A chunk's mass model: tensors, the validity of its parts, and the parts themselves.

    Attributes
    ----------
    tensor : ndarray, shape (n, 3, 3)
    valid : ndarray of bool, shape (n,)
    parts : tuple of Component
        The components with a leading case axis (empty without a mass model).
    center_of_mass_m : ndarray, shape (n, 3), or None
    swept : bool
        Whether a component's number varies (its surfaces move with it).
    mass_kg : ndarray, shape (n,), or None
        The total mass of each case (None without a mass model: moments alone have none).
    """

    tensor: FloatArray
    valid: np.ndarray
    parts: tuple[Component, ...] = ()
    center_of_mass_m: FloatArray | None = None
    swept: bool = False
    mass_kg: FloatArray | None = None


def mass_model(spec: SweepSpec, values: dict[str, np.ndarray], n: int) -> MassModel:
    """Return a chunk's tensors and, for a mass model, its components and centre of mass."""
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
        return MassModel(tensor, valid)
    parts: list[Component] = []
    swept = False
    for index, comp in enumerate(sc.components):
        if isinstance(comp, Boom):
            boom, ok, moved = boom_variants(spec, values, n, index, comp)
            valid &= ok
            swept |= moved
            parts.extend(boom.parts())
            continue
        fields = {
            "mass_kg": np.full(n, comp.mass_kg, dtype=np.float64),
            "position_m": np.tile(comp.position_m, (n, 1)),
            "orientation_deg": np.tile(comp.orientation_deg, (n, 1)),
            "dims": np.tile(comp.dims, (n, 1)),
        }
        diameter = comp.diameter_m
        for path in spec.paths:
            kind, *where = path.target
            if kind == "component" and where[0] == index:
                swept = True
                col = np.asarray(values[path.text], dtype=np.float64) * path.to_si
                if where[1] == "mass_kg":
                    fields["mass_kg"] = col
                elif where[1] == "diameter_m":
                    diameter = col
                    valid &= col > 0.0
                else:
                    fields[where[1]][:, where[2]] = col
        valid &= fields["mass_kg"] > 0.0
        if fields["dims"].size:
            valid &= np.all(fields["dims"] > 0.0, axis=-1)
        parts.append(Component(comp.shape, **fields, name=comp.name, diameter_m=diameter))
    total, com, tensor = body_properties(parts)
    return MassModel(tensor, valid, tuple(parts), com, swept, np.asarray(total, dtype=np.float64))


def boom_variants(
    spec: SweepSpec, values: dict[str, np.ndarray], n: int, index: int, boom: Boom
) -> tuple[Boom, np.ndarray, bool]:
    """Return a chunk's variants of the base's boom ``index`` (its swept numbers in SI).

    Returns
    -------
    boom : Boom
        Batch shape ``(n,)``; a case whose numbers make no boom (:meth:`Boom.valid`, or a
        swept ``diameter_m`` <= 0) keeps the base's, so its parts stay finite.
    valid : ndarray of bool, shape (n,)
        Where the swept numbers make a boom.
    swept : bool
        Whether any of its numbers varies (its rod's surface moves with it).
    """
    swept = False

    def column(attr: str, base: FloatArray | float, k: int = 0) -> FloatArray:
        nonlocal swept
        col = parameter_si(values, spec, ("component", index, attr, k))
        swept |= col is not None
        return np.full(n, float(base)) if col is None else col

    def vector(attr: str) -> FloatArray:
        base = getattr(boom, attr)
        return np.stack([column(attr, base[k], k) for k in range(3)], axis=-1)

    case = Boom(
        root_m=vector("root_m"),
        direction=vector("direction"),
        length_m=column("length_m", boom.length_m),
        mass_per_length_kg_m=column("mass_per_length_kg_m", boom.mass_per_length_kg_m),
        tip_mass_kg=column("tip_mass_kg", boom.tip_mass_kg),
        name=boom.name,
    )
    valid = case.valid()
    diameter = boom.diameter_m
    if boom.diameter_m is not None:
        diameter = column("diameter_m", boom.diameter_m)
        with np.errstate(invalid="ignore"):
            valid &= diameter > 0.0
        diameter = np.where(valid, diameter, boom.diameter_m)

    def kept(x: FloatArray, base: FloatArray) -> FloatArray:
        mask = valid if x.ndim == 1 else valid[:, None]
        return np.asarray(np.where(mask, x, base), dtype=np.float64)

    case = Boom(
        root_m=kept(case.root_m, boom.root_m),
        direction=kept(case.direction, boom.direction),
        length_m=kept(case.length_m, boom.length_m),
        mass_per_length_kg_m=kept(case.mass_per_length_kg_m, boom.mass_per_length_kg_m),
        tip_mass_kg=kept(case.tip_mass_kg, boom.tip_mass_kg),
        name=boom.name,
        diameter_m=diameter,
    )
    return case, valid, swept


def eccentric(spec: SweepSpec) -> bool:
    """Whether an orbit of the sweep is eccentric (the base's, or a swept eccentricity)."""
    orbit = spec.base.orbit
    swept = any(path.target == ("orbit", "eccentricity") for path in spec.paths)
    return swept or (orbit is not None and orbit.eccentricity > 0.0)


@dataclass(frozen=True)
class MagneticVariants:
    """A chunk's hysteresis rods and eddy dampers, per case, in the config's body axes (SI).

    Attributes
    ----------
    axis : ndarray, shape (m, n, 3)
        Each rod's unit vector (the swept components normalized; NaN where zero).
    volume_m3 : ndarray, shape (m, n)
        All ``count`` rods' volume along each axis (``HysteresisRod.total_volume_m3``).
    coercivity_A_m, remanence_T, saturation_T : ndarray, shape (m, n)
    eddy_coefficient : ndarray, shape (n,)
        Σ k of the eddy dampers (their torques add).
    valid : ndarray of bool, shape (n,)
        Every rod's numbers as a config accepts them together: ``0 < B_r < B_s`` and a
        non-zero axis (each number's own range is its path's ``bounds``).
    """

    axis: FloatArray
    volume_m3: FloatArray
    coercivity_A_m: FloatArray
    remanence_T: FloatArray
    saturation_T: FloatArray
    eddy_coefficient: FloatArray
    valid: np.ndarray


def magnetic_variants(spec: SweepSpec, values: dict[str, np.ndarray], n: int) -> MagneticVariants:
    """Return each case's rods and eddy dampers, the base's with the swept numbers.

    A swept ``length_m`` or ``diameter_m`` sets the volume ``π d² L / 4`` with the
    other as the base gives it; a swept ``volume_m3`` sets it directly (a spec sweeps
    one or the other: :mod:`ggstab.sweep.load`). The axis is normalized per case.
    """
    dampers = spec.base.magnetic_dampers
    rods = () if dampers is None else dampers.rods
    m = len(rods)
    shape = (m, n)
    axis = np.empty((m, n, 3))
    volume, count = np.empty(shape), np.empty(shape)
    loop = {q: np.empty(shape) for q in ("coercivity", "remanence", "saturation")}
    valid = np.ones(n, dtype=bool)

    def column(target: tuple[Any, ...], base: float) -> FloatArray:
        col = parameter_si(values, spec, target)
        return np.full(n, base) if col is None else col

    for k, rod in enumerate(rods):
        for i in range(3):
            axis[k, :, i] = column(("rod", k, "axis", i), float(rod.axis[i]))
        # Normalized as the config normalizes it (NaN where zero: an invalid case).
        unit = unit_direction(axis[k])
        zero = ~np.all(np.isfinite(unit), axis=-1)
        axis[k] = unit
        valid &= ~zero
        volume[k] = column(("rod", k, "volume"), rod.volume_m3)
        if rod.length_m is not None and rod.diameter_m is not None:
            length = parameter_si(values, spec, ("rod", k, "length"))
            diameter = parameter_si(values, spec, ("rod", k, "diameter"))
            if length is not None or diameter is not None:
                ell = np.full(n, rod.length_m) if length is None else length
                d = np.full(n, rod.diameter_m) if diameter is None else diameter
                volume[k] = np.pi * d**2 * ell / 4.0
        count[k] = column(("rod", k, "count"), float(rod.count))
        for quantity in loop:
            loop[quantity][k] = column(
                ("rod", k, quantity), getattr(rod, f"{quantity}_{_UNIT[quantity]}")
            )
        with np.errstate(invalid="ignore"):
            valid &= loop["remanence"][k] < loop["saturation"][k]
            # No steeper loop than a config accepts (NaN where it is no loop at all).
            valid &= (
                peak_permeability(
                    loop["coercivity"][k], loop["remanence"][k], loop["saturation"][k]
                )
                <= MAX_PEAK_PERMEABILITY
            )
    eddy = np.zeros(n)
    for k, e in enumerate(() if dampers is None else dampers.eddy):
        eddy = eddy + column(("eddy", k, "coefficient"), e.coefficient)
    return MagneticVariants(
        axis=axis,
        volume_m3=count * volume,
        coercivity_A_m=loop["coercivity"],
        remanence_T=loop["remanence"],
        saturation_T=loop["saturation"],
        eddy_coefficient=eddy,
        valid=valid,
    )


#: The unit suffix of each loop quantity's attribute (``coercivity_A_m``, ...).
_UNIT = {"coercivity": "A_m", "remanence": "T", "saturation": "T"}
