"""Defaults, limits and choices of ``ggstab map``'s options (literals: --help imports no numpy)."""

from __future__ import annotations

from enum import StrEnum

#: The physical square |k| <= 1 (the core's FULL_RANGE), the default view.
FULL_RANGE = (-1.0, 1.0)

#: Largest --resolution accepted (cells per axis); beyond it a PNG gains nothing.
MAX_RESOLUTION = 20000
#: Default cells per axis of the k-plane map.
RESOLUTION = 1001

#: Largest |--wheel-momentum-ratio| accepted (a wheel of 1e6 I2 Omega is no design).
MAX_WHEEL_RATIO = 1e6
#: Default range of the wheel momentum ratio H = h / (I2 Omega) of ``--plane wheel``.
WHEEL_RANGE = (-3.0, 3.0)

#: Default cells per axis of the eccentric-orbit charts (a Floquet integration per
#: cell: about 1000 cells per second on one core).
ECCENTRIC_RESOLUTION = 161
#: Largest cells per axis of the eccentric-orbit charts (4 million cells, about an hour).
MAX_ECCENTRIC_RESOLUTION = 2001
#: Default eccentricity range of the (k_P, e) chart.
E_RANGE = (0.0, 0.5)


class Plane(StrEnum):
    """What ``map`` draws: the k-plane, a wheel chart, or the (k_P, e) pitch chart."""

    k = "k"
    wheel = "wheel"
    eccentricity = "eccentricity"


class PitchAbout(StrEnum):
    """Which pitch verdict colours the (k_P, e) chart."""

    periodic = "periodic"
    zero = "zero"


class MapFormat(StrEnum):
    """Output formats of ``map``."""

    png = "png"
    svg = "svg"
    pdf = "pdf"
    csv = "csv"
