"""Stability regions of the k-plane: one table of codes, and the classifier.

Every output (the ``check`` verdict, raster maps, CSV, legends) takes region
codes, identifiers, labels and colours from :data:`REGIONS`, so they cannot drift
apart. Codes are stable identifiers of the file formats: never renumber them.

A point is classified from the closed-form conditions of
:mod:`ggstab.core.conditions`, never from computed roots (which carry round-off
of order 1e-12 at repeated roots).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ggstab.core.ratios import FloatArray

#: Half-width of the band around each condition's zero that counts as *on* the
#: boundary (critical). Ratios computed from moments given in floating point carry
#: ~1e-16 relative error, so exact degenerate bodies (a sphere, an axisymmetric
#: body, a dumbbell) land within it; no mass budget is known to 1e-9, so no real
#: design is moved by it. The same band widens the physical square to
#: ``|k| <= 1 + CRITICAL_ATOL`` so flat plates computed in floating point stay
#: physical.
CRITICAL_ATOL = 1e-9


class Region(IntEnum):
    """Region codes (``int8`` in rasters). The values are part of the file formats."""

    NONPHYSICAL = 0
    LAGRANGE = 1
    DEBRA_DELP = 2
    CRITICAL = 3
    UNSTABLE_PITCH = 4
    UNSTABLE_ROLL_YAW_DIVERGENT = 5
    UNSTABLE_PITCH_ROLL_YAW_DIVERGENT = 6
    UNSTABLE_ROLL_YAW_OSCILLATORY = 7
    UNSTABLE_PITCH_ROLL_YAW_OSCILLATORY = 8


# Failure-mode identifiers, in the order they are reported.
PITCH = "pitch"
ROLL_YAW_DIVERGENT = "roll-yaw-divergent"
ROLL_YAW_OSCILLATORY = "roll-yaw-oscillatory"


@dataclass(frozen=True)
class RegionInfo:
    """One row of the region table.

    Attributes
    ----------
    code : Region
        Integer code used in rasters and CSV.
    identifier : str
        Stable machine identifier (CSV ``region`` column, JSON ``region_detail``).
    verdict : str
        Coarse verdict: ``lagrange``, ``debra-delp``, ``critical``, ``unstable`` or
        ``nonphysical`` (JSON ``region``).
    label : str
        Human label for legends and reports.
    colour : str
        Hex colour (Okabe–Ito colour-blind-safe palette, grey for no body).
    failure_modes : tuple of str
        Which instabilities are present (empty unless unstable).
    short : str
        Compact label for narrow tables (RY = roll–yaw).
    """

    code: Region
    identifier: str
    verdict: str
    label: str
    colour: str
    failure_modes: tuple[str, ...]
    short: str

    @property
    def stable(self) -> bool:
        """Whether points of this region are linearly stable."""
        return self.verdict in ("lagrange", "debra-delp")


REGIONS: dict[Region, RegionInfo] = {
    info.code: info
    for info in (
        RegionInfo(
            Region.NONPHYSICAL,
            "nonphysical",
            "nonphysical",
            "no real body (|k| > 1)",
            "#E0E0E0",
            (),
            "no body",
        ),
        RegionInfo(
            Region.LAGRANGE, "lagrange", "lagrange", "Lagrange (stable)", "#009E73", (), "Lagrange"
        ),
        RegionInfo(
            Region.DEBRA_DELP,
            "debra-delp",
            "debra-delp",
            "DeBra–Delp (gyroscopically stable)",
            "#0072B2",
            (),
            "DeBra–Delp",
        ),
        RegionInfo(
            Region.CRITICAL,
            "critical",
            "critical",
            "critical (on a boundary)",
            "#000000",
            (),
            "critical",
        ),
        RegionInfo(
            Region.UNSTABLE_PITCH,
            "unstable-pitch",
            "unstable",
            "unstable: pitch",
            "#F0E442",
            (PITCH,),
            "pitch",
        ),
        RegionInfo(
            Region.UNSTABLE_ROLL_YAW_DIVERGENT,
            "unstable-roll-yaw-divergent",
            "unstable",
            "unstable: roll–yaw divergent",
            "#E69F00",
            (ROLL_YAW_DIVERGENT,),
            "RY div.",
        ),
        RegionInfo(
            Region.UNSTABLE_PITCH_ROLL_YAW_DIVERGENT,
            "unstable-pitch-roll-yaw-divergent",
            "unstable",
            "unstable: pitch + roll–yaw divergent",
            "#D55E00",
            (PITCH, ROLL_YAW_DIVERGENT),
            "pitch + RY div.",
        ),
        RegionInfo(
            Region.UNSTABLE_ROLL_YAW_OSCILLATORY,
            "unstable-roll-yaw-oscillatory",
            "unstable",
            "unstable: roll–yaw oscillatory",
            "#56B4E9",
            (ROLL_YAW_OSCILLATORY,),
            "RY osc.",
        ),
        RegionInfo(
            Region.UNSTABLE_PITCH_ROLL_YAW_OSCILLATORY,
            "unstable-pitch-roll-yaw-oscillatory",
            "unstable",
            "unstable: pitch + roll–yaw oscillatory",
            "#CC79A7",
            (PITCH, ROLL_YAW_OSCILLATORY),
            "pitch + RY osc.",
        ),
    )
}


def region_info(code: int) -> RegionInfo:
    """Return the table row for a region code.

    Parameters
    ----------
    code : int
        A :class:`Region` value.

    Returns
    -------
    RegionInfo
    """
    return REGIONS[Region(int(code))]


# Chunk of the flattened input classified at a time: the ~10 temporaries of a
# chunk stay in the L2 cache, so large grids run near memory bandwidth.
_CHUNK = 1 << 14


def classify(k_R: ArrayLike, k_Y: ArrayLike, *, atol: float = CRITICAL_ATOL) -> NDArray[np.int8]:
    """Classify points of the k-plane into :class:`Region` codes.

    Parameters
    ----------
    k_R, k_Y : array_like
        Roll–yaw inertia ratios (dimensionless), any broadcastable shapes.
    atol : float, optional
        Half-width of the critical band around each boundary (see
        :data:`CRITICAL_ATOL`). ``0`` classifies exact equality only as critical.

    Returns
    -------
    ndarray of int8
        Region codes, shape of the broadcast inputs.

    Notes
    -----
    With ``s(x)`` the sign of ``x`` outside ``[-atol, atol]`` and 0 inside:

    * nonphysical: ``|k_R| > 1 + atol`` or ``|k_Y| > 1 + atol`` (or ``nan``);
    * pitch divergent: ``s(k_Y - k_R) < 0`` (a real root ``+sqrt(-3 k_P)``);
    * roll–yaw divergent: ``b0 < 0``, or ``b1 < 0`` with ``b1**2 - 4 b0 >= 0``
      (a real positive lambda^2);
    * roll–yaw oscillatory: ``b1**2 - 4 b0 < 0`` (complex lambda^2, so a complex
      pair with positive real part);
    * critical: none of those, but a zero condition: ``k_Y = k_R``, ``b0 = 0``
      (``k_R = 0`` or ``k_Y = 0``, tested factor by factor), ``b1 = 0`` or a zero
      discriminant;
    * otherwise stable: Lagrange if ``k_R > 0``, DeBra–Delp if ``k_R < 0``.

    Examples
    --------
    >>> classify(k_R=0.75, k_Y=0.947)
    array(1, dtype=int8)
    >>> classify(k_R=[-0.5, 0.0], k_Y=[-0.02, 0.0]).tolist()
    [2, 3]
    """
    kr, ky = np.broadcast_arrays(
        np.asarray(k_R, dtype=np.float64), np.asarray(k_Y, dtype=np.float64)
    )
    out = np.empty(kr.shape, dtype=np.int8)
    with np.errstate(invalid="ignore", over="ignore"):  # inf/nan inputs are NONPHYSICAL
        _fill(out, kr, ky, atol)
    return out


def _fill(out: NDArray[np.int8], kr: FloatArray, ky: FloatArray, atol: float) -> None:
    # Work in blocks of about _CHUNK cells, slicing the leading axis so that
    # broadcast inputs (a grid's row and column vectors) are never materialized.
    if out.size <= _CHUNK or out.ndim == 0:
        out[...] = _classify_flat(kr, ky, atol)
        return
    per_index = out.size // out.shape[0]
    if per_index > _CHUNK:
        for i in range(out.shape[0]):
            _fill(out[i], kr[i], ky[i], atol)
        return
    step = _CHUNK // per_index
    for start in range(0, out.shape[0], step):
        block = slice(start, start + step)
        out[block] = _classify_flat(kr[block], ky[block], atol)


def _classify_flat(kr: FloatArray, ky: FloatArray, atol: float) -> NDArray[np.int8]:
    # Fast path: away from every boundary (|k_R|, |k_Y|, |k_Y - k_R| and |disc| all
    # > atol) the tolerant signs equal the plain signs, disc < 0 implies b0 > 0, and
    # b1's sign matters only where b0 > 0 and disc >= 0 (so |b1| > 0 there). Cells
    # near a boundary are redone by _classify_tolerant; tests check the two agree.
    pitch = ky - kr
    prod = kr * ky
    b1 = 3.0 * ky
    b1 += 1.0
    b1 += prod
    disc = b1 * b1
    disc -= 16.0 * prod
    disc_negative = disc < 0.0
    ry_divergent = b1 < 0.0
    ry_divergent &= ~disc_negative
    ry_divergent |= prod < 0.0
    # Unstable codes are 3 + pitch + 2 * (roll-yaw state: 1 divergent, 2 oscillatory).
    flags = (pitch < 0.0).view(np.int8) + 2 * ry_divergent.view(np.int8)
    flags += 4 * disc_negative.view(np.int8)
    code = np.where(flags > 0, flags + 3, np.where(kr > 0.0, np.int8(1), np.int8(2)))
    code = code.astype(np.int8, copy=False)

    abs_r, abs_y = np.abs(kr), np.abs(ky)
    # The floor keeps k_R k_Y from underflowing to a signless 0 outside `near`.
    near = np.minimum(abs_r, abs_y) <= max(atol, 1e-150)
    near |= np.abs(pitch) <= atol
    near |= np.abs(disc) <= atol
    if near.any():
        code[near] = _classify_tolerant(
            np.broadcast_to(kr, near.shape)[near], np.broadcast_to(ky, near.shape)[near], atol
        )
    limit = 1.0 + atol
    code[np.maximum(abs_r, abs_y) > limit] = Region.NONPHYSICAL
    code[np.isnan(pitch)] = Region.NONPHYSICAL
    return code


def _classify_tolerant(kr: FloatArray, ky: FloatArray, atol: float) -> NDArray[np.int8]:
    """Classify term by term as :func:`classify` defines it (the reference path)."""
    pitch = ky - kr
    b1 = 1.0 + 3.0 * ky + kr * ky
    disc = b1 * b1 - 16.0 * kr * ky

    b0_zero = (np.abs(kr) <= atol) | (np.abs(ky) <= atol)
    b0_negative = ~b0_zero & ((kr < 0.0) != (ky < 0.0))
    disc_negative = disc < -atol

    pitch_divergent = pitch < -atol
    ry_divergent = b0_negative | (~disc_negative & (b1 < -atol))
    ry_oscillatory = disc_negative & ~b0_negative
    unstable = pitch_divergent | ry_divergent | ry_oscillatory
    critical = ~unstable & (
        (np.abs(pitch) <= atol) | b0_zero | (np.abs(disc) <= atol) | (np.abs(b1) <= atol)
    )

    code = np.where(kr > 0.0, np.int8(Region.LAGRANGE), np.int8(Region.DEBRA_DELP))
    unstable_code = (3 + pitch_divergent + 2 * ry_divergent + 4 * ry_oscillatory).astype(np.int8)
    code = np.where(unstable, unstable_code, code)
    code[critical] = Region.CRITICAL
    limit = 1.0 + atol
    nonphysical = ~((np.abs(kr) <= limit) & (np.abs(ky) <= limit))
    code[nonphysical] = Region.NONPHYSICAL
    return code


def verdict(codes: ArrayLike) -> NDArray[np.str_]:
    """Map region codes to coarse verdict strings (``lagrange``, ``unstable``, ...).

    Parameters
    ----------
    codes : array_like of int
        Region codes.

    Returns
    -------
    ndarray of str
    """
    table = np.array([REGIONS[Region(c)].verdict for c in range(len(Region))])
    return table[np.asarray(codes, dtype=np.intp)]


def is_stable(codes: ArrayLike) -> NDArray[np.bool_]:
    """Return whether region codes are linearly stable (Lagrange or DeBra–Delp).

    Parameters
    ----------
    codes : array_like of int
        Region codes.

    Returns
    -------
    ndarray of bool
    """
    c = np.asarray(codes)
    return np.asarray((c == Region.LAGRANGE) | (c == Region.DEBRA_DELP), dtype=np.bool_)
