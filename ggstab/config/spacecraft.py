"""``[spacecraft]`` and ``[attitude]``: mass properties checked and made a domain object.

The rule of which moments a real body has is the core's
(:mod:`ggstab.core.body.physical`); this module only words its verdicts for a file.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ggstab.config.messages import number
from ggstab.config.schema import (
    BOOM_DIRECTION_NAMES,
    MAX_RING_DAMPERS,
    BoomComponent,
    ConfigModel,
    RingDamperModel,
    SpacecraftModel,
)
from ggstab.core.body.boom import Boom, expand, unit_direction
from ggstab.core.body.physical import (
    MIN_MOMENT_RATIO,
    SYMMETRY_RTOL,
    TRIANGLE_RTOL,
    BodyDefect,
    body_defect,
)
from ggstab.core.body.shapes import Component, body_properties
from ggstab.core.gyrostat.verdict import (
    MAX_RING_RATE_OVER_OMEGA,
    ring_rate_over_omega,
    rings_fit,
)
from ggstab.core.limits import ring_locked
from ggstab.core.types import FloatArray
from ggstab.domain import BODY_AXES, ORBIT_AXES, RingDamper, Spacecraft
from ggstab.errors import ConfigIssue

_MASS_KEYS = ("inertia_kg_m2", "inertia_tensor_kg_m2", "components")


def _fmt(values: Sequence[float]) -> str:
    # 12 significant digits: enough to show any violation beyond the 1e-9 slack.
    return "[" + ", ".join(f"{v:.12g}" for v in values) + "]"


def moment_issue(key: str, moments: Sequence[float], what: str) -> ConfigIssue | None:
    """Word the first rule that principal moments break, or return None.

    Parameters
    ----------
    key : str
        Dotted key for the message.
    moments : sequence of float
        The three principal moments.
    what : str
        What they are, e.g. ``moments`` or ``the components' principal moments``.

    Returns
    -------
    ConfigIssue or None
    """
    m = [float(v) for v in moments]
    defect = BodyDefect(int(body_defect(m)))
    if defect is BodyDefect.NONE:
        return None
    if defect is BodyDefect.NOT_FINITE:
        return ConfigIssue(key, f"{what} {_fmt(m)} are not finite numbers")
    if defect is BodyDefect.NOT_POSITIVE:
        return ConfigIssue(
            key,
            f"not positive definite: {what} {_fmt(m)}; every principal moment of a real "
            "body is > 0 (a point mass, or masses on one line, has a zero moment)",
        )
    if defect is BodyDefect.TOO_THIN:
        return ConfigIssue(
            key,
            f"{what} {_fmt(m)}: the smallest is {min(m) / max(m):.3g} of the largest; "
            f"every principal moment must exceed {MIN_MOMENT_RATIO:g} of the largest "
            "(a smaller one cannot be told from round-off: the body is a line of mass, "
            "with no attitude equilibrium about it)",
        )
    i = int(np.argmax(m))
    j, k = (i + 1) % 3, (i + 2) % 3
    excess = m[i] - (m[j] + m[k])
    # Enough significant digits to show the excess (12, more for a near-flat plate).
    digits = min(17, max(12, math.ceil(math.log10(m[i] / excess)) + 3))

    def show(v: float) -> str:
        return f"{v:.{digits}g}"

    return ConfigIssue(
        key,
        f"{what} {_fmt(m)} violate the triangle inequality: {show(m[i])} > "
        f"{show(m[j])} + {show(m[k])} = {show(m[j] + m[k])} (by {excess:.3g}, more "
        f"than the {TRIANGLE_RTOL:g} of the smallest moment allowed for round-off); no rigid "
        "body has these moments (each must be at most the sum of the other two)",
    )


def tensor_issues(t: FloatArray, key: str, what: str = "") -> list[ConfigIssue]:
    """Check a 3x3 tensor: symmetric, and principal moments of a real body.

    Parameters
    ----------
    t : ndarray, shape (3, 3)
    key : str
        Dotted key for messages.
    what : str, optional
        Whose moments, for messages (e.g. "the components' ").

    Returns
    -------
    list of ConfigIssue
    """
    scale = float(np.abs(t).max())
    issues = [
        ConfigIssue(
            key, f"not symmetric: [{i}][{j}] = {t[i, j]:.12g} but [{j}][{i}] = {t[j, i]:.12g}"
        )
        for i, j in ((0, 1), (0, 2), (1, 2))
        if abs(t[i, j] - t[j, i]) > SYMMETRY_RTOL * scale
    ]
    if issues:
        return issues
    eig = np.linalg.eigvalsh((t + t.T) / 2.0)
    issue = moment_issue(key, eig.tolist(), f"{what}principal moments")
    return [issue] if issue else []


def component_name(index: int, name: str | None) -> str:
    """Return a component's name, defaulting to ``component-N`` (1-based)."""
    return name if name is not None else f"component-{index + 1}"


def components(sc: SpacecraftModel) -> tuple[Component | Boom, ...]:
    """Convert validated component tables to core components and booms (SI)."""
    out: list[Component | Boom] = []
    for n, m in enumerate(sc.components or []):
        if isinstance(m, BoomComponent):
            out.append(boom(m, component_name(n, m.name)))
            continue
        out.append(
            Component(
                m.shape,
                np.asarray(m.mass_kg, dtype=np.float64),
                np.array(m.position_m, dtype=np.float64),
                np.array(m.orientation_deg, dtype=np.float64),
                np.array(m.dimensions(), dtype=np.float64),
                component_name(n, m.name),
                diameter_m=getattr(m, "diameter_m", None),
            )
        )
    return tuple(out)


def body_axis_vector(axis: str | Sequence[float]) -> FloatArray:
    """Return a validated axis as a unit vector in body axes.

    A body axis by name (``b3``, ``+b3``, ``-b3``), or any non-zero vector, normalized by
    the core's :func:`~ggstab.core.body.boom.unit_direction` (a boom's direction, a
    hysteresis rod's axis).
    """
    if isinstance(axis, str):
        unit = np.zeros(3)
        unit[BODY_AXES.index(axis.lstrip("+-"))] = -1.0 if axis.startswith("-") else 1.0
        return unit
    return unit_direction(np.array(axis, dtype=np.float64))


def boom(m: BoomComponent, name: str) -> Boom:
    """Return a validated boom table as a core :class:`Boom`, its direction a unit vector."""
    if isinstance(m.direction, str):
        assert m.direction in BOOM_DIRECTION_NAMES
    direction = body_axis_vector(m.direction)
    return Boom(
        root_m=np.array(m.root_m, dtype=np.float64),
        direction=direction,
        length_m=np.asarray(m.length_m, dtype=np.float64),
        mass_per_length_kg_m=np.asarray(m.mass_per_length_kg_m, dtype=np.float64),
        tip_mass_kg=np.asarray(m.tip_mass_kg, dtype=np.float64),
        name=name,
        diameter_m=m.diameter_m,
    )


def mass_issues(sc: SpacecraftModel) -> list[ConfigIssue]:
    """Return every problem with the mass properties of a validated ``[spacecraft]``."""
    given = [k for k in _MASS_KEYS if getattr(sc, k) is not None]
    if not given:
        return [
            ConfigIssue(
                "spacecraft",
                "missing mass properties: give inertia_kg_m2 (principal moments about b1, b2, "
                "b3), inertia_tensor_kg_m2 (full 3x3 tensor) or [[spacecraft.components]] "
                "(a mass model)",
            )
        ]
    if len(given) > 1:
        return [
            ConfigIssue(
                "spacecraft",
                f"give one of {', '.join(_MASS_KEYS[:-1])} or {_MASS_KEYS[-1]}, "
                f"not {' and '.join(given)}",
            )
        ]
    if sc.inertia_kg_m2 is not None:
        issue = moment_issue("spacecraft.inertia_kg_m2", sc.inertia_kg_m2, "moments")
        return [issue] if issue else []
    if sc.components is not None:
        return _component_issues(sc)
    return tensor_issues(
        np.array(sc.inertia_tensor_kg_m2, dtype=np.float64), "spacecraft.inertia_tensor_kg_m2"
    )


def _component_issues(sc: SpacecraftModel) -> list[ConfigIssue]:
    parts = components(sc)
    names = [c.name for c in parts]
    issues = []
    for name in sorted({n for n in names if names.count(n) > 1}):
        where = ", ".join(f"[{i}]" for i, n in enumerate(names) if n == name)
        issues.append(
            ConfigIssue(
                "spacecraft.components",
                f'name "{name}" is used by components {where}; names must be unique '
                "(sweeps address components by name)",
            )
        )
    if issues:
        return issues
    _, _, tensor = body_properties(expand(parts))
    return tensor_issues(tensor, "spacecraft.components", "the components' ")


def attitude_issues(model: ConfigModel) -> list[ConfigIssue]:
    """Return the problems of ``[attitude]``: each body axis on exactly one orbit axis."""
    att = model.attitude
    chosen = {axis: getattr(att, axis) for axis in ORBIT_AXES}
    issues = []
    for body_axis in BODY_AXES:
        used = [axis for axis, b in chosen.items() if b == body_axis]
        if len(used) > 1:
            defaulted = [a for a in used if a not in att.model_fields_set]
            note = (
                f" ({' and '.join(defaulted)} by default: give all three axes)"
                if defaulted
                else ""
            )
            issues.append(
                ConfigIssue(
                    "attitude",
                    f"{body_axis} is on both {' and '.join(used)}{note}; each body axis goes "
                    "on exactly one orbit axis",
                )
            )
    return issues


def _body_tensor(sc: SpacecraftModel) -> FloatArray:
    if sc.inertia_kg_m2 is not None:
        return np.diag(np.array(sc.inertia_kg_m2, dtype=np.float64))
    if sc.components:
        return np.asarray(body_properties(expand(components(sc)))[2], dtype=np.float64)
    t = np.array(sc.inertia_tensor_kg_m2, dtype=np.float64)
    return np.asarray((t + t.T) / 2.0)


def damper_name(index: int, name: str | None) -> str:
    """Return a damper's name, defaulting to ``damper-N`` (1-based)."""
    return name if name is not None else f"damper-{index + 1}"


def ring_dampers(model: ConfigModel) -> list[tuple[int, RingDamperModel]]:
    """Return the ``kind = "ring"`` tables with their index among all ``[[damper]]`` tables.

    The index is the file's (``damper[3]`` in a message is the fourth table); the rods
    and eddy-current dampers are :mod:`ggstab.config.magnetic_dampers`'.
    """
    return [(n, d) for n, d in enumerate(model.damper or []) if isinstance(d, RingDamperModel)]


def locked_ring_issues(model: ConfigModel, omega_rad_s: float | None) -> list[ConfigIssue]:
    """Return the rings damped so hard that they are locked to the body.

    The rule is the core's :func:`~ggstab.core.limits.ring_locked` (the mask sweeps
    apply); this words the rings it finds.
    """
    rings = ring_dampers(model)
    if omega_rad_s is None or not rings:
        return []
    damping = np.array([d.damping_N_m_s for _, d in rings], dtype=np.float64)
    inertia = np.array([d.inertia_kg_m2 for _, d in rings], dtype=np.float64)
    locked = ring_locked(damping, inertia, omega_rad_s)
    issues = []
    for k, (n, d) in enumerate(rings):
        rate = float(ring_rate_over_omega(d.damping_N_m_s / omega_rad_s, d.inertia_kg_m2))
        if locked[k]:
            most = MAX_RING_RATE_OVER_OMEGA * d.inertia_kg_m2 * omega_rad_s
            issues.append(
                ConfigIssue(
                    f"damper[{n}].damping_N_m_s",
                    f"{number(d.damping_N_m_s)} N m s makes the ring relax at c/(J Ω) = "
                    f"{rate:.3g} times the orbit rate; expected at most "
                    f"{MAX_RING_RATE_OVER_OMEGA:g} ({most:.3g} N m s here): a ring this "
                    "stiff is locked to the body and damps nothing (leave it out)",
                )
            )
    return issues


def wheel_damper_issues(model: ConfigModel, mass_ok: bool) -> list[ConfigIssue]:
    """Return the problems of ``[wheel]`` and ``[[damper]]`` beyond the schema.

    A ring's inertia is part of the body's tensor, so the rings about one body axis must
    have less inertia together than the body about that axis (what is left is the
    platform the rings turn against). The verdict depends on h/Ω and c/Ω, so a nonzero
    wheel momentum or damping needs an ``[orbit]``.
    """
    issues: list[ConfigIssue] = []
    rings = ring_dampers(model)
    # Names are unique among all [[damper]] tables, whatever their kind.
    names = [damper_name(n, d.name) for n, d in enumerate(model.damper or [])]
    for name in sorted({n for n in names if names.count(n) > 1}):
        where = ", ".join(f"[{i}]" for i, n in enumerate(names) if n == name)
        issues.append(
            ConfigIssue(
                "damper",
                f'name "{name}" is used by dampers {where}; names must be unique '
                "(sweeps address dampers by name)",
            )
        )
    if len(rings) > MAX_RING_DAMPERS:
        issues.append(
            ConfigIssue(
                "damper",
                f'expected at most {MAX_RING_DAMPERS} kind = "ring" dampers (ggstab\'s limit: '
                "each adds two states to the linear system; a spacecraft flies a few), got "
                f"{len(rings)}",
            )
        )
        return issues
    if model.orbit is None:
        if model.wheel is not None and model.wheel.momentum_N_m_s != 0.0:
            issues.append(
                ConfigIssue(
                    "wheel.momentum_N_m_s",
                    f"{model.wheel.momentum_N_m_s:.12g} N m s needs an [orbit]: the verdict "
                    "depends on the wheel momentum over the orbit rate, h/Ω (give 0 or an "
                    "[orbit] table)",
                )
            )
        for n, d in rings:
            if d.damping_N_m_s != 0.0:
                issues.append(
                    ConfigIssue(
                        f"damper[{n}].damping_N_m_s",
                        f"{d.damping_N_m_s:.12g} N m s needs an [orbit]: the verdict depends "
                        "on the damping over the orbit rate, c/Ω (give 0 or an [orbit] table)",
                    )
                )
    if not mass_ok or not rings:
        return issues
    tensor = _body_tensor(model.spacecraft)
    axes = [BODY_AXES.index(d.axis) for _, d in rings]
    fit = rings_fit(axes, [d.inertia_kg_m2 for _, d in rings], np.diagonal(tensor))
    for k, axis_name in enumerate(BODY_AXES):
        if not fit[k]:
            on = [n for n, d in rings if d.axis == axis_name]
            total = sum(d.inertia_kg_m2 for n, d in rings if d.axis == axis_name)
            moment = float(tensor[k, k])
            which = (
                f"damper[{on[0]}].inertia_kg_m2 = {total:.12g}"
                if len(on) == 1
                else f"the rings about {axis_name} ({', '.join(f'[{n}]' for n in on)}) "
                f"total {total:.12g}"
            )
            issues.append(
                ConfigIssue(
                    f"damper[{on[0]}].inertia_kg_m2" if len(on) == 1 else "damper",
                    f"{which} kg m^2 is not smaller than the body's moment about "
                    f"{axis_name}, {moment:.12g} kg m^2; expected less: the ring's inertia "
                    "is included in the body's tensor, and the rest of the body (the platform "
                    "the ring turns against) must keep a positive moment",
                )
            )
    return issues


def build_spacecraft(model: ConfigModel, default_name: str) -> Spacecraft:
    """Return the domain spacecraft of a config with no mass or attitude issues."""
    sc = model.spacecraft
    mass: float | None = None
    com: FloatArray | None = None
    parts = components(sc)
    if sc.inertia_kg_m2 is not None:
        tensor = np.diag(np.array(sc.inertia_kg_m2, dtype=np.float64))
    elif parts:
        total, center, tensor = body_properties(expand(parts))
        mass, com = float(total), np.asarray(center, dtype=np.float64)
    else:
        t = np.array(sc.inertia_tensor_kg_m2, dtype=np.float64)
        tensor = (t + t.T) / 2.0
    att = model.attitude
    attitude = tuple(BODY_AXES.index(getattr(att, axis)) for axis in ORBIT_AXES)
    return Spacecraft(
        name=sc.name if sc.name is not None else default_name,
        inertia_tensor_kg_m2=tensor,
        attitude=attitude,  # type: ignore[arg-type]
        principal=sc.inertia_kg_m2 is not None,
        components=parts,
        mass_kg=mass,
        center_of_mass_m=com,
        wheel_momentum_N_m_s=0.0 if model.wheel is None else model.wheel.momentum_N_m_s,
        dampers=tuple(
            RingDamper(
                axis=BODY_AXES.index(d.axis),
                inertia_kg_m2=d.inertia_kg_m2,
                damping_N_m_s=d.damping_N_m_s,
                name=d.name,
                index=n,
            )
            for n, d in ring_dampers(model)
        ),
    )
