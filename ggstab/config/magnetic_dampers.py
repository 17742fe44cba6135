"""``[[damper]]`` hysteresis rods and eddy-current dampers: checked and made domain objects.

A rod's size is ``volume_m3`` or ``length_m`` with ``diameter_m``; its loop a material
of the table (:mod:`ggstab.core.magnetic.materials`) or its three numbers. These rules
span several keys, so they are checked here (with every other problem of the file) and
not by the schema. The field that drives the rods is the orbit's: what that needs of
``[orbit]`` is checked with the disturbances' needs
(:func:`ggstab.config.disturbances.disturbance_issues`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

from ggstab.config.messages import number, quoted
from ggstab.config.schema import (
    ConfigModel,
    EddyDamperModel,
    HysteresisDamperModel,
)
from ggstab.config.spacecraft import body_axis_vector
from ggstab.core.magnetic.hysteresis import MAX_PEAK_PERMEABILITY, peak_permeability
from ggstab.core.magnetic.materials import MATERIALS, find_material
from ggstab.domain import (
    EddyDamper,
    Environment,
    HysteresisRod,
    MagneticDampers,
)
from ggstab.errors import ConfigIssue

#: The keys of a loop given by its numbers, all three together.
LOOP_KEYS = ("coercivity_A_m", "remanence_T", "saturation_T")
#: How far a rod's length over diameter may be from that of the table's apparent values
#: before a warning: the apparent loop of a rod changes with its slenderness
#: (demagnetization), so values measured on another shape describe another rod.
SLENDERNESS_FACTOR = 2.0


def magnetic_damper_indices(model: ConfigModel) -> list[int]:
    """Return the file indices of the hysteresis and eddy-current ``[[damper]]`` tables."""
    return [
        n
        for n, d in enumerate(model.damper or [])
        if isinstance(d, (HysteresisDamperModel, EddyDamperModel))
    ]


def rod_issues(n: int, rod: HysteresisDamperModel) -> list[ConfigIssue]:
    """Return what is wrong with the n-th ``[[damper]]``, a hysteresis rod, beyond the schema.

    Its own checks, so that they are reported with the file's other problems even when
    another table fails the schema (:func:`ggstab.config.load.case_from_dict`).
    """
    key = f"damper[{n}]"
    issues: list[ConfigIssue] = []
    sized = [k for k in ("length_m", "diameter_m") if getattr(rod, k) is not None]
    if rod.volume_m3 is not None and sized:
        issues.append(
            ConfigIssue(
                f"{key}.volume_m3",
                f"give volume_m3, or length_m and diameter_m, not both (got volume_m3 and "
                f"{' and '.join(sized)})",
            )
        )
    elif rod.volume_m3 is None and len(sized) == 1:
        missing = "diameter_m" if sized[0] == "length_m" else "length_m"
        issues.append(
            ConfigIssue(
                f"{key}.{missing}",
                f"required key is missing: {sized[0]} gives the rod's size with {missing} "
                "(volume π d² L / 4), or give volume_m3 instead",
            )
        )
    elif rod.volume_m3 is None and not sized:
        issues.append(
            ConfigIssue(
                f"{key}.volume_m3",
                "required key is missing: give one rod's volume_m3, or its length_m and "
                "diameter_m",
            )
        )
    loop = [k for k in LOOP_KEYS if getattr(rod, k) is not None]
    if rod.material is not None and loop:
        issues.append(
            ConfigIssue(
                f"{key}.material",
                f"give material or the loop's {', '.join(LOOP_KEYS)}, not both (got "
                f"material and {', '.join(loop)})",
            )
        )
    elif rod.material is not None:
        material = find_material(rod.material)
        if material is None:
            known = ", ".join(m.name for m in MATERIALS.values())
            issues.append(
                ConfigIssue(
                    f"{key}.material",
                    f"unknown material {quoted(rod.material)}; expected one of ggstab's "
                    f"table: {known} (any case), or give {', '.join(LOOP_KEYS)}",
                )
            )
        else:
            which = rod.values or "apparent"
            if material.values(which) is None:
                other = "bulk" if which == "apparent" else "apparent"
                alternative = (
                    f'values = "{other}" or ' if material.values(other) is not None else ""
                )
                issues.append(
                    ConfigIssue(
                        f"{key}.values",
                        f'"{which}": the table has no published {which} values for '
                        f"{material.name} (none could be traced to a source); give "
                        f"{alternative}the loop's {', '.join(LOOP_KEYS)}",
                    )
                )
    else:
        if rod.values is not None:
            issues.append(
                ConfigIssue(
                    f"{key}.values",
                    f'"{rod.values}" chooses among a material\'s values: give material, or '
                    "remove values",
                )
            )
        if not loop:
            issues.append(
                ConfigIssue(
                    f"{key}.material",
                    f"required key is missing: give material (one of "
                    f"{', '.join(m.name for m in MATERIALS.values())}) or the loop's "
                    f"{', '.join(LOOP_KEYS)}",
                )
            )
        elif len(loop) < len(LOOP_KEYS):
            absent = [k for k in LOOP_KEYS if k not in loop]
            issues.append(
                ConfigIssue(
                    f"{key}.{absent[0]}",
                    f"required key is missing: the loop needs {', '.join(LOOP_KEYS)} "
                    f"together; got only {', '.join(loop)}",
                )
            )
        else:
            br, bs = rod.remanence_T, rod.saturation_T
            assert br is not None
            assert bs is not None
            if not br < bs:
                issues.append(
                    ConfigIssue(
                        f"{key}.remanence_T",
                        f"{number(br)} T is not less than saturation_T = {number(bs)} T; "
                        "expected 0 < remanence < saturation (at B_r = B_s the loop is a "
                        "step: its constant tan(π B_r / 2 B_s) / H_c is infinite)",
                    )
                )
            elif rod.coercivity_A_m is not None and rod.coercivity_A_m > 0.0 and br > 0.0:
                mu = float(peak_permeability(rod.coercivity_A_m, br, bs))
                if not mu <= MAX_PEAK_PERMEABILITY:
                    issues.append(
                        ConfigIssue(
                            f"{key}.coercivity_A_m",
                            f"the loop (coercivity {number(rod.coercivity_A_m)} A/m, "
                            f"remanence {number(br)} T, saturation {number(bs)} T) is "
                            "steeper than any soft-magnetic alloy's: its peak relative "
                            f"permeability (2/π) k B_s / μ0 is {_power(mu)}, above "
                            f"{_power(MAX_PEAK_PERMEABILITY)} (Supermalloy reaches about "
                            "1e6); "
                            "expected a larger coercivity or a remanence further below "
                            "saturation",
                        )
                    )
    return issues


def magnetic_damper_issues(model: ConfigModel) -> list[ConfigIssue]:
    """Return every problem of the config's hysteresis rods beyond the schema."""
    issues: list[ConfigIssue] = []
    for n, d in enumerate(model.damper or []):
        if isinstance(d, HysteresisDamperModel):
            issues += rod_issues(n, d)
    return issues


def slenderness_warnings(model: ConfigModel) -> list[ConfigIssue]:
    """Return a warning for each rod whose shape is far from its apparent values' rod.

    A rod of a table material with ``values = "apparent"`` and its length and diameter
    given, whose L/D differs from the rod the values are for by more than
    :data:`SLENDERNESS_FACTOR` either way. Values the user gave are used as given.
    """
    warnings: list[ConfigIssue] = []
    for n, d in enumerate(model.damper or []):
        if not isinstance(d, HysteresisDamperModel) or d.material is None:
            continue
        if (d.values or "apparent") != "apparent" or d.length_m is None or d.diameter_m is None:
            continue
        material = find_material(d.material)
        if material is None or material.apparent is None:
            continue
        table = material.apparent.slenderness
        ratio = d.length_m / d.diameter_m
        if ratio > SLENDERNESS_FACTOR * table or ratio * SLENDERNESS_FACTOR < table:
            warnings.append(
                ConfigIssue(
                    f"damper[{n}]",
                    f"the rod's length over diameter is {ratio:.4g}, and {material.name}'s "
                    f"apparent values are for a rod of L/D = {table:.4g} "
                    f"({number(material.apparent.length_m * 1e3)} mm by "
                    f"{number(material.apparent.diameter_m * 1e3)} mm): a rod's apparent loop "
                    "changes with its shape, so these values may not hold for this rod (give "
                    "its own coercivity_A_m, remanence_T and saturation_T if known)",
                )
            )
    return warnings


def _rod(rod: HysteresisDamperModel, index: int | None = None) -> HysteresisRod:
    if rod.volume_m3 is not None:
        volume = float(rod.volume_m3)
    else:
        assert rod.length_m is not None
        assert rod.diameter_m is not None
        volume = math.pi * rod.diameter_m**2 * rod.length_m / 4.0
    material = None if rod.material is None else find_material(rod.material)
    if material is not None:
        values = rod.values or "apparent"
        loop = material.values(values)
        assert loop is not None  # refused by rod_issues
        hc, br, bs = loop.coercivity_A_m, loop.remanence_T, loop.saturation_T
    else:
        values = None
        assert rod.coercivity_A_m is not None
        assert rod.remanence_T is not None
        assert rod.saturation_T is not None
        hc, br, bs = rod.coercivity_A_m, rod.remanence_T, rod.saturation_T
    return HysteresisRod(
        axis=body_axis_vector(rod.axis),
        volume_m3=volume,
        coercivity_A_m=float(hc),
        remanence_T=float(br),
        saturation_T=float(bs),
        count=rod.count,
        material=None if material is None else material.name,
        values=values,
        length_m=rod.length_m,
        diameter_m=rod.diameter_m,
        name=rod.name,
        index=index,
    )


def build_magnetic_dampers(
    model: ConfigModel, environment: Callable[[ConfigModel], Environment]
) -> MagneticDampers | None:
    """Return the rods and eddy dampers of a config without issues (None without any).

    ``environment`` builds the ``[environment]`` they fly in; it is called only when
    there are magnetic dampers, so a config without them loads none of the
    environment's modules (check's start-up).
    """
    dampers = model.damper or []
    rods = tuple(_rod(d, n) for n, d in enumerate(dampers) if isinstance(d, HysteresisDamperModel))
    eddy = tuple(
        EddyDamper(coefficient=float(d.coefficient), name=d.name, index=n)
        for n, d in enumerate(dampers)
        if isinstance(d, EddyDamperModel)
    )
    if not rods and not eddy:
        return None
    return MagneticDampers(rods=rods, eddy=eddy, environment=environment(model))


def _power(x: float) -> str:
    """``3.25e12``: a large ratio in three figures, without the exponent's ``+`` and zeros."""
    mantissa, _, exponent = f"{x:.3g}".partition("e")
    return f"{mantissa}e{int(exponent)}" if exponent else mantissa
