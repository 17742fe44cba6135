r"""Orbits: circular ones from a size quantity, and the mean motion of eccentric ones.

A circular orbit's rate and radius follow from its altitude, radius, period or mean
motion; an eccentric orbit's mean motion from its semi-major axis, which a perigee
altitude and the eccentricity may fix.

SI inside: metres, seconds, radians. The orbit rate is

.. math:: \Omega = \sqrt{\mu / R^3}

(Kepler's third law for a circular orbit of radius R about a body of
gravitational parameter mu). Constants are those of docs/theory.md, Conventions.
:func:`circular_orbit` is the one resolver: ``check`` calls it for one orbit,
``sweep`` for a batch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ggstab.core.types import BoolArray, FloatArray

#: How a circular orbit's size is given, in SI: altitude above the central body's
#: reference radius (m), radius from its centre (m), period (s), mean motion (rad/s).
ORBIT_SIZES = ("altitude_m", "radius_m", "period_s", "mean_motion_rad_s")


@dataclass(frozen=True)
class CentralBody:
    """A central body: gravitational parameter and mean radius (SI)."""

    name: str
    mu_m3_s2: float
    radius_m: float


#: Built-in central bodies, keyed by lower-case name.
BODIES: dict[str, CentralBody] = {
    "earth": CentralBody("Earth", 398600.4418e9, 6378.1363e3),
    "moon": CentralBody("Moon", 4902.800066e9, 1737.4e3),
    "mars": CentralBody("Mars", 42828.37e9, 3396.19e3),
}


def orbit_rate(mu_m3_s2: ArrayLike, radius_m: ArrayLike) -> FloatArray:
    """Return the circular orbit rate ``Omega = sqrt(mu / R**3)`` (rad/s).

    Parameters
    ----------
    mu_m3_s2 : array_like
        Gravitational parameter (m^3/s^2).
    radius_m : array_like
        Orbit radius from the body's centre (m).

    Returns
    -------
    ndarray
        Orbit rate (rad/s).

    Examples
    --------
    >>> round(float(orbit_rate(398600.4418e9, 6378.1363e3 + 500e3)), 9)
    0.001106784
    """
    return np.sqrt(
        np.asarray(mu_m3_s2, dtype=np.float64) / np.asarray(radius_m, dtype=np.float64) ** 3
    )


def radius_for_rate(mu_m3_s2: ArrayLike, omega_rad_s: ArrayLike) -> FloatArray:
    """Return the circular orbit radius with rate Omega: ``(mu / Omega**2)**(1/3)`` (m).

    Parameters
    ----------
    mu_m3_s2 : array_like
        Gravitational parameter (m^3/s^2).
    omega_rad_s : array_like
        Orbit rate (rad/s).

    Returns
    -------
    ndarray
        Orbit radius (m).
    """
    return np.cbrt(
        np.asarray(mu_m3_s2, dtype=np.float64) / np.asarray(omega_rad_s, dtype=np.float64) ** 2
    )


def rate_from_period(period_s: ArrayLike) -> FloatArray:
    """Return the orbit rate ``2 pi / T`` (rad/s) for an orbital period T (s).

    Parameters
    ----------
    period_s : array_like
        Orbital period (s).

    Returns
    -------
    ndarray
    """
    return 2.0 * math.pi / np.asarray(period_s, dtype=np.float64)


class CircularOrbit(NamedTuple):
    """A batch of circular orbits.

    Attributes
    ----------
    omega_rad_s : ndarray
        Orbit rate (rad/s).
    radius_m : ndarray
        Orbit radius (m).
    valid : ndarray of bool
        Finite, positive rate and radius, and (where the body's radius is known) an
        orbit above the surface.
    """

    omega_rad_s: FloatArray
    radius_m: FloatArray
    valid: BoolArray


def circular_orbit(
    mu_m3_s2: ArrayLike, size: str, value: ArrayLike, body_radius_m: ArrayLike | None = None
) -> CircularOrbit:
    """Resolve circular orbits from one size quantity.

    Parameters
    ----------
    mu_m3_s2 : array_like
        Gravitational parameter (m^3/s^2).
    size : str
        One of :data:`ORBIT_SIZES`.
    value : array_like
        Its value(s), in SI.
    body_radius_m : array_like, optional
        The central body's reference radius (m): needed for an altitude, and used to
        reject orbits at or below the surface.

    Returns
    -------
    CircularOrbit

    Examples
    --------
    >>> o = circular_orbit(398600.4418e9, "altitude_m", 500e3, 6378.1363e3)
    >>> round(float(o.omega_rad_s), 9), bool(o.valid)
    (0.001106784, True)
    """
    if size not in ORBIT_SIZES:
        raise ValueError(f"size must be one of {ORBIT_SIZES}, got {size!r}")
    mu = np.asarray(mu_m3_s2, dtype=np.float64)
    v = np.asarray(value, dtype=np.float64)
    if size == "altitude_m" and body_radius_m is None:
        raise ValueError("an altitude needs the central body's radius")
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        if size in ("altitude_m", "radius_m"):
            radius = v + np.asarray(body_radius_m, dtype=np.float64) if size == "altitude_m" else v
            omega = orbit_rate(mu, radius)
        else:
            omega = rate_from_period(v) if size == "period_s" else v
            radius = radius_for_rate(mu, omega)
        valid = np.isfinite(omega) & (omega > 0.0) & np.isfinite(radius) & (radius > 0.0)
        if body_radius_m is not None:
            valid &= radius > np.asarray(body_radius_m, dtype=np.float64)
    return CircularOrbit(
        np.asarray(omega, dtype=np.float64), np.asarray(radius, dtype=np.float64), valid
    )


def semi_major_axis_from_perigee(
    perigee_radius_m: ArrayLike, eccentricity: ArrayLike
) -> FloatArray:
    """Return the semi-major axis ``a = r_p / (1 - e)`` (m) of a Keplerian ellipse.

    Parameters
    ----------
    perigee_radius_m : array_like
        Perigee radius from the body's centre (m).
    eccentricity : array_like
        Eccentricity in [0, 1).

    Returns
    -------
    ndarray

    Examples
    --------
    >>> float(semi_major_axis_from_perigee(7000e3, 0.3))
    10000000.0
    """
    rp = np.asarray(perigee_radius_m, dtype=np.float64)
    e = np.asarray(eccentricity, dtype=np.float64)
    return np.asarray(rp / (1.0 - e), dtype=np.float64)


def mean_motion(mu_m3_s2: ArrayLike, semi_major_axis_m: ArrayLike) -> FloatArray:
    """Return the mean motion ``n = sqrt(mu / a**3)`` (rad/s) of a Keplerian orbit.

    The orbit rate of a circular orbit of radius a; for an eccentric orbit the
    average of the true-anomaly rate, the unit of time in its attitude equations.

    Parameters
    ----------
    mu_m3_s2 : array_like
        Gravitational parameter (m^3/s^2).
    semi_major_axis_m : array_like
        Semi-major axis (m).

    Returns
    -------
    ndarray
    """
    return orbit_rate(mu_m3_s2, semi_major_axis_m)
