"""The limits of every input, as vectorized masks: one rule for ``check`` and ``sweep``.

A config is refused (with a message naming the key) exactly where a sweep's case is
invalid (``valid = False``, region ``nonphysical``): :mod:`ggstab.config` words the
cases these masks reject, and :func:`ggstab.assess.cases.assess` applies them to every
batch. The body's own rule (positive moments, the triangle inequality) is
:mod:`ggstab.core.body.physical`; the orbit's (above the surface, finite rate) is
:func:`ggstab.core.orbit.circular_orbit`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ggstab.core.eccentric.steps import MAX_ECCENTRICITY
from ggstab.core.gyrostat.verdict import MAX_RING_RATE_OVER_OMEGA, ring_rate_over_omega, rings_fit
from ggstab.core.types import BoolArray

#: Bounds of positive quantities (moments, masses, sizes, orbit values, mu, a ring's
#: inertia): squares and products of them stay finite and normal in float64, and no
#: real mass property or orbit comes near either end in SI-derived units.
POSITIVE_RANGE = (1e-30, 1e30)
#: Largest magnitude of a signed number (tensor entries, positions, angles, altitude,
#: a wheel momentum, a damping): past it the roots are rounding noise.
SIGNED_MAX = 1e30


def wheel_valid(momentum: ArrayLike) -> BoolArray:
    """Whether wheel momenta are within the limits a config has: finite, ``|h| <= SIGNED_MAX``."""
    h = np.asarray(momentum, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        return np.asarray(np.isfinite(h) & (np.abs(h) <= SIGNED_MAX), dtype=np.bool_)


def ring_inertia_valid(inertia: ArrayLike) -> BoolArray:
    """Whether each ring's axial inertia is in :data:`POSITIVE_RANGE` (elementwise)."""
    j = np.asarray(inertia, dtype=np.float64)
    low, high = POSITIVE_RANGE
    with np.errstate(invalid="ignore"):
        return np.asarray((j >= low) & (j <= high), dtype=np.bool_)


def ring_damping_valid(damping: ArrayLike) -> BoolArray:
    """Whether each ring's damping is in ``[0, SIGNED_MAX]`` (elementwise)."""
    c = np.asarray(damping, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        return np.asarray((c >= 0.0) & (c <= SIGNED_MAX), dtype=np.bool_)


def ring_locked(damping: ArrayLike, inertia: ArrayLike, omega_rad_s: ArrayLike) -> BoolArray:
    """Whether each ring relaxes faster than :data:`MAX_RING_RATE_OVER_OMEGA` times Ω.

    ``c / (J Ω)`` beyond it: the ring is locked to the body and damps nothing, and the
    slow roots lose their accuracy (elementwise; ``omega_rad_s`` broadcasts).
    """
    c = np.asarray(damping, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        rate = ring_rate_over_omega(c / np.asarray(omega_rad_s, dtype=np.float64), inertia)
    return np.asarray(rate > MAX_RING_RATE_OVER_OMEGA, dtype=np.bool_)


def rings_valid(
    axes: tuple[int, ...],
    inertia: ArrayLike,
    damping: ArrayLike,
    moments: ArrayLike,
    omega_rad_s: ArrayLike | None,
) -> BoolArray:
    """Whether the rings of each case are what a config accepts.

    Parameters
    ----------
    axes : tuple of int
        Body axis of each ring.
    inertia, damping : array_like, shape (n_rings, N)
        Axial inertia (kg m²) and viscous coefficient (N m s).
    moments : array_like, shape (3, N)
        The body's moment about each body axis (the tensor's diagonal).
    omega_rad_s : array_like, shape (N,), or None
        Orbit rate (None without an orbit: no ring can then be locked).

    Returns
    -------
    ndarray of bool, shape (N,)
        Every inertia and damping in range, the rings lighter than the body about each
        axis (:func:`~ggstab.core.gyrostat.verdict.rings_fit`), and none locked.
    """
    j = np.asarray(inertia, dtype=np.float64)
    c = np.asarray(damping, dtype=np.float64)
    m = np.asarray(moments, dtype=np.float64)
    n = m.shape[-1]
    ok = np.ones(n, dtype=bool)
    if not axes:
        return ok
    ok &= np.all(ring_inertia_valid(j) & ring_damping_valid(c), axis=0)
    with np.errstate(invalid="ignore"):
        ok &= np.all(rings_fit(list(axes), j, m), axis=0)
    if omega_rad_s is not None:
        ok &= ~np.any(ring_locked(c, j, omega_rad_s), axis=0)
    return np.asarray(ok, dtype=np.bool_)


def eccentricity_ellipse(e: ArrayLike) -> BoolArray:
    """Whether eccentricities are those of an ellipse (or a circle): ``0 <= e < 1``."""
    x = np.asarray(e, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        return np.asarray((x >= 0.0) & (x < 1.0), dtype=np.bool_)


def eccentricity_valid(e: ArrayLike) -> BoolArray:
    """Whether eccentricities are in ``[0, MAX_ECCENTRICITY]``, the Floquet analysis's range."""
    x = np.asarray(e, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        return np.asarray(eccentricity_ellipse(x) & (x <= MAX_ECCENTRICITY), dtype=np.bool_)


def rigid_if_eccentric(e: ArrayLike, wheel: ArrayLike, damping: ArrayLike) -> BoolArray:
    """Whether each case is a rigid body where its orbit is eccentric.

    The eccentric-orbit Floquet analysis is the rigid body's: a wheel momentum or a
    damping in an orbit of e > 0 would silently get the rigid verdict, so it is refused.

    Parameters
    ----------
    e, wheel : array_like, shape (N,)
        Eccentricity and wheel momentum.
    damping : array_like, shape (n_rings, N)
        Each ring's damping.
    """
    x = np.asarray(e, dtype=np.float64)
    h = np.asarray(wheel, dtype=np.float64)
    c = np.asarray(damping, dtype=np.float64).reshape(-1, x.size)
    augmented = (h != 0.0) | (c.shape[0] > 0)  # any ring: a free one is not rigid
    with np.errstate(invalid="ignore"):
        return np.asarray(~((x > 0.0) & augmented), dtype=np.bool_)
