"""What ``map`` marks on its charts, judged from the assessment of each spacecraft.

A marker is a spacecraft's point on the (k_Y, k_R) plane and its verdict; with a wheel
map (``--wheel-momentum-ratio H``) every cell is classified with that wheel, so a point
is judged with the map's wheel too (k_R and k_Y fix I1 : I2 : I3, hence the cell's
body is the point's body), not with its own configuration. The wheel chart
(``--plane wheel``) draws the wheel momentum ratio H = h / (I2 Ω) (docs/commands/map.md, "Pitch
wheels and dampers"), whose scale to the momentum h is I2 Ω.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ggstab.assess.analysis import Analysis
from ggstab.core.gyrostat.wheel import classify_wheel, is_stable


@dataclass(frozen=True)
class Point:
    """A marker: where a spacecraft (or another axis assignment of it) sits, and its verdict."""

    k_Y: float
    k_R: float
    label: str
    stable: bool
    primary: bool = True


def _stable(k_y: float, k_r: float, k_p: float | None, own: bool, wheel_ratio: float) -> bool:
    if wheel_ratio == 0.0:
        return own
    return bool(is_stable(classify_wheel(k_r, k_y, wheel_ratio, k_P=k_p)))


def points(
    analyses: Sequence[Analysis], orientations: bool, wheel_ratio: float = 0.0
) -> list[Point]:
    """Return the markers of the spacecraft, and of their other axis assignments if asked.

    Parameters
    ----------
    analyses : sequence of Analysis
        One per spacecraft, in the order given.
    orientations : bool
        Also mark the five other assignments of each body's principal axes to the
        orbit axes (secondary markers).
    wheel_ratio : float, optional
        The map's wheel momentum ratio H; 0 marks each point with its own verdict.
    """
    out: list[Point] = []
    for a in analyses:
        name = a.case.spacecraft.name
        out.append(Point(a.k_Y, a.k_R, name, _stable(a.k_Y, a.k_R, a.k_P, a.stable, wheel_ratio)))
        if orientations:
            out += [
                Point(
                    o.k_Y,
                    o.k_R,
                    f"{name}: " + " ".join(f"b{i + 1}" for i in o.axes),
                    _stable(o.k_Y, o.k_R, None, o.region.stable, wheel_ratio),
                    primary=False,
                )
                for o in a.orientations
                if not o.configured
            ]
    return out


@dataclass(frozen=True)
class WheelAxis:
    """The H axis of a wheel chart in the spacecraft's own terms.

    Attributes
    ----------
    scale : float or None
        ``I2 Ω`` (N m s per unit of H): h = H · scale; None without an orbit rate.
    configured : float or None
        The configured wheel's H = h / (I2 Ω); 0 without a wheel, None if it has no
        ratio (a wheel but no orbit rate).
    """

    scale: float | None
    configured: float | None


def wheel_axis(a: Analysis) -> WheelAxis:
    """Return the scale from H to the wheel momentum h, and the configured wheel's H."""
    omega = a.omega_rad_s
    scale = float(a.moments_kg_m2[1]) * omega if omega else None
    wheel = a.case.spacecraft.wheel_momentum_N_m_s
    return WheelAxis(scale, wheel / scale if scale else (0.0 if wheel == 0.0 else None))
