r"""Grid maps with a wheel: tiles proven uniform by interval bounds, classified once.

A map's grid is a column of k_R values by a row of k_Y values. The grid is cut
into tiles of :data:`TILE_ROWS` × :data:`TILE_COLS` cells; over the box a tile's cell
centres span, :func:`enclosures` bounds the scaled conditions of
:mod:`~ggstab.core.gyrostat.wheel_cells` (``k_Y − k_R``, ``Â``, ``Ĉ``, ``Δ̂``) by
interval arithmetic:

* ``k_Y − k_R``, ``Â = H + 4 k_Y − (4 + H) k_R k_Y`` and
  ``Ĉ = H + k_R − (1 + H) k_R k_Y`` are bilinear, so their ranges are their values
  at the box's corners (exact);
* ``Δ̂`` is bounded twice and the tighter bound kept: by evaluating it in interval
  arithmetic, and by the mean value theorem about the box's centre with interval
  bounds of its two partial derivatives (the centred form, whose overestimate
  shrinks with the square of the tile).

A tile whose every bound stays clear of its critical band, inside the open square,
has one code (``b1``'s sign follows, as in the cell path): it is the definition's
code at one of its cells. A tile wholly outside the square is nonphysical. Every
other tile (about 5 % of a 4096² map, along the boundaries) is classified cell by
cell (:func:`~ggstab.core.gyrostat.wheel_cells.classify_block`). The codes equal the
definition's cell for cell (tested).

Interval arithmetic and the centred (mean value) form: R. E. Moore, R. B. Kearfott
and M. J. Cloud, *Introduction to Interval Analysis*, SIAM 2009, §§4–6.
"""

from __future__ import annotations

from typing import cast

import numpy as np
from numpy.typing import NDArray

from ggstab.core.gyrostat.wheel_cells import CHUNK, Residue, Stages, classify_block, resolve
from ggstab.core.rigid.classifier import _INSIDE
from ggstab.core.types import FloatArray

#: Tile shape in cells: measured fastest of 16–64 by 16–64 on 4096² maps (smaller
#: tiles leave fewer cells to the cell path but cost more calls).
TILE_ROWS, TILE_COLS = 32, 32
#: Relative allowance for the float64 round-off of the bounds and of the
#: definition (about 1e-15 of the magnitudes involved).
_SLACK = 1e-12


class Interval:
    """Closed intervals ``[lo, hi]``, elementwise over arrays of boxes."""

    __slots__ = ("hi", "lo")

    def __init__(self, lo: FloatArray, hi: FloatArray) -> None:
        self.lo, self.hi = lo, hi

    def __add__(self, o: Interval | float) -> Interval:
        if isinstance(o, Interval):
            return Interval(self.lo + o.lo, self.hi + o.hi)
        return Interval(self.lo + o, self.hi + o)

    __radd__ = __add__

    def __neg__(self) -> Interval:
        return Interval(-self.hi, -self.lo)

    def __sub__(self, o: Interval | float) -> Interval:
        return self + (-o)

    def __rsub__(self, o: float) -> Interval:
        return -self + o

    def __mul__(self, o: Interval | float) -> Interval:
        if not isinstance(o, Interval):
            a, b = self.lo * o, self.hi * o
            return Interval(np.minimum(a, b), np.maximum(a, b))
        p = (self.lo * o.lo, self.lo * o.hi, self.hi * o.lo, self.hi * o.hi)
        return Interval(
            np.minimum(np.minimum(p[0], p[1]), np.minimum(p[2], p[3])),
            np.maximum(np.maximum(p[0], p[1]), np.maximum(p[2], p[3])),
        )

    __rmul__ = __mul__

    def squared(self) -> Interval:
        """Return the range of x² (not x · x, which lets the two factors differ)."""
        a, b = self.lo * self.lo, self.hi * self.hi
        spans_zero = (self.lo <= 0.0) & (self.hi >= 0.0)
        return Interval(np.where(spans_zero, 0.0, np.minimum(a, b)), np.maximum(a, b))

    def magnitude(self) -> FloatArray:
        """Return the largest |x| in the interval."""
        return cast(FloatArray, np.maximum(np.abs(self.lo), np.abs(self.hi)))

    def clear_of(self, band: FloatArray | float) -> NDArray[np.bool_]:
        """Whether no x in the interval has ``|x| <= band`` (false for nan)."""
        return np.asarray((self.lo > band) | (self.hi < -band), dtype=np.bool_)


def _corners(f, k_r: Interval, k_y: Interval) -> Interval:  # type: ignore[no-untyped-def]
    # The range of a function bilinear in (k_R, k_Y) over boxes.
    values = [f(r, y) for r in (k_r.lo, k_r.hi) for y in (k_y.lo, k_y.hi)]
    return Interval(np.minimum.reduce(values), np.maximum.reduce(values))


def _scaled_disc(k_r: FloatArray, k_y: FloatArray, h: float) -> FloatArray:
    # Δ̂ at points, as in wheel_cells' module notes.
    a = h + k_y * (4.0 - (4.0 + h) * k_r)
    c = h + k_r * (1.0 - (1.0 + h) * k_y)
    b1 = (1.0 - k_r) * ((1.0 + 3.0 * k_y) * (1.0 - k_y) - 3.0 * k_y * c) + a * c
    return b1 * b1 - 4.0 * (1.0 - k_r) * (1.0 - k_y) * a * c


def enclosures(
    r_lo: FloatArray, r_hi: FloatArray, y_lo: FloatArray, y_hi: FloatArray, h: float
) -> dict[str, Interval]:
    """Bound the scaled conditions over boxes ``[r_lo, r_hi] × [y_lo, y_hi]``.

    Parameters
    ----------
    r_lo, r_hi, y_lo, y_hi : ndarray
        Corners of the boxes in (k_R, k_Y), broadcast together; inside the open
        square (``w = 1 − k_R`` and ``w' = 1 − k_Y`` positive).
    h : float
        Wheel momentum ratio H.

    Returns
    -------
    dict of Interval
        ``pitch`` (k_Y − k_R), ``roll`` (Â), ``yaw`` (Ĉ), ``b1`` (b̂1, in interval
        arithmetic), ``disc`` (Δ̂): each contains the condition's values over the
        box, up to float64 round-off.
    """
    kr, ky = Interval(r_lo, r_hi), Interval(y_lo, y_hi)
    with np.errstate(all="ignore"):  # a huge H overflows: the tile is then not clear
        pitch = ky - kr
        roll = _corners(lambda r, y: h + y * (4.0 - (4.0 + h) * r), kr, ky)
        yaw = _corners(lambda r, y: h + r * (1.0 - (1.0 + h) * y), kr, ky)
        w, w2 = 1.0 - kr, 1.0 - ky
        # z = (1 + 3 k_Y)(1 − k_Y) = 1 + 2 k_Y − 3 k_Y², greatest (4/3) at k_Y = 1/3.
        z_ends = [1.0 + 2.0 * y - 3.0 * y * y for y in (ky.lo, ky.hi)]
        vertex = (ky.lo <= 1.0 / 3.0) & (ky.hi >= 1.0 / 3.0)
        z = Interval(np.minimum(*z_ends), np.where(vertex, 4.0 / 3.0, np.maximum(*z_ends)))
        prod = roll * yaw
        inner = z - (3.0 * ky) * yaw
        b1 = w * inner + prod
        natural = b1.squared() - 4.0 * (w * w2) * prod
        # Partial derivatives over the box, then the centred form.
        roll_r, roll_y = -(4.0 + h) * ky, 4.0 - (4.0 + h) * kr
        yaw_r, yaw_y = 1.0 - (1.0 + h) * ky, -(1.0 + h) * kr
        prod_r, prod_y = roll_r * yaw + roll * yaw_r, roll_y * yaw + roll * yaw_y
        b1_r = -inner + w * ((-3.0 * ky) * yaw_r) + prod_r
        b1_y = w * ((2.0 - 6.0 * ky) - 3.0 * yaw - (3.0 * ky) * yaw_y) + prod_y
        ww = w * w2
        disc_r = (2.0 * b1) * b1_r - 4.0 * (-(w2 * prod) + ww * prod_r)
        disc_y = (2.0 * b1) * b1_y - 4.0 * (-(w * prod) + ww * prod_y)
        # The centre is rounded: the half-widths are measured from it.
        r_c, y_c = 0.5 * (r_lo + r_hi), 0.5 * (y_lo + y_hi)
        half_r = np.maximum(r_hi - r_c, r_c - r_lo)
        half_y = np.maximum(y_hi - y_c, y_c - y_lo)
        centre = _scaled_disc(r_c, y_c, h)
        spread = disc_r.magnitude() * half_r + disc_y.magnitude() * half_y
        disc = Interval(
            np.maximum(natural.lo, centre - spread), np.minimum(natural.hi, centre + spread)
        )
    return {"pitch": pitch, "roll": roll, "yaw": yaw, "b1": b1, "disc": disc}


def term_scales(
    r_lo: FloatArray, r_hi: FloatArray, y_lo: FloatArray, y_hi: FloatArray, h: float
) -> dict[str, FloatArray]:
    """Bound the magnitudes of the terms each scaled condition sums, over boxes.

    Float64 round-off in evaluating a condition is a few units of round-off of these
    (not of the condition itself, whose terms can cancel: ``Â = H + k_Y (4 − (4 + H)
    k_R)`` is small near (−1, −1) for a large H).

    Returns
    -------
    dict of ndarray
        ``roll``, ``yaw`` and ``disc``.
    """
    big_h = abs(h)
    with np.errstate(all="ignore"):
        kr = np.maximum(np.abs(r_lo), np.abs(r_hi))
        ky = np.maximum(np.abs(y_lo), np.abs(y_hi))
        w, w2 = 1.0 + kr, 1.0 + ky
        roll = big_h + ky * (4.0 + (4.0 + big_h) * kr)
        yaw = big_h + kr * (1.0 + (1.0 + big_h) * ky)
        b1 = w * ((1.0 + 3.0 * ky) * w2 + 3.0 * ky * yaw) + roll * yaw
        disc = b1 * b1 + 4.0 * w * w2 * roll * yaw
    return {"roll": roll, "yaw": yaw, "disc": disc}


def uniform_tiles(
    r_lo: FloatArray, r_hi: FloatArray, y_lo: FloatArray, y_hi: FloatArray, h: float, atol: float
) -> NDArray[np.bool_]:
    """Whether each box has one code: every condition clear of its band, or nonphysical.

    The bands are those of the unscaled conditions (``atol``) times the scale
    factors' largest values (``4w ≤ 8``, ``w' ≤ 2``, ``(w w')² ≤ 16``), plus
    :data:`_SLACK` of the magnitudes of the terms involved (:func:`term_scales`).
    """
    e = enclosures(r_lo, r_hi, y_lo, y_hi, h)
    m = term_scales(r_lo, r_hi, y_lo, y_hi, h)
    with np.errstate(all="ignore"):
        inside = (r_lo >= -_INSIDE) & (r_hi <= _INSIDE) & (y_lo >= -_INSIDE) & (y_hi <= _INSIDE)
        clear = (
            inside
            & e["pitch"].clear_of(2.0 * atol + _SLACK)
            & e["roll"].clear_of(8.001 * atol + _SLACK * (1.0 + m["roll"]))
            & e["yaw"].clear_of(2.001 * atol + _SLACK * (1.0 + m["yaw"]))
            & e["disc"].clear_of(16.01 * atol + _SLACK * (1.0 + m["disc"]))
        )
        limit = 1.0 + atol  # ratios.is_physical's square
        outside = (r_lo > limit) | (r_hi < -limit) | (y_lo > limit) | (y_hi < -limit)
    return np.asarray(clear | outside, dtype=np.bool_)


def _spans(v: FloatArray, size: int) -> tuple[FloatArray, FloatArray, NDArray[np.intp]]:
    # Least and greatest of each run of ``size`` values, and the runs' starts.
    starts = np.arange(0, v.size, size)
    return np.minimum.reduceat(v, starts), np.maximum.reduceat(v, starts), starts


def classify_grid(k_r: FloatArray, k_y: FloatArray, sb: Stages) -> NDArray[np.int8]:
    """Classify the grid ``k_r[:, None] × k_y[None, :]`` (1-d float64 vectors).

    Returns
    -------
    ndarray of int8, shape ``(k_r.size, k_y.size)``
        The codes of :func:`~ggstab.core.gyrostat.wheel.classify_wheel`.
    """
    h, atol = sb.h, sb.atol
    out = np.empty((k_r.size, k_y.size), dtype=np.int8)
    r_lo, r_hi, row_starts = _spans(k_r, TILE_ROWS)
    y_lo, y_hi, col_starts = _spans(k_y, TILE_COLS)
    uniform = uniform_tiles(r_lo[:, None], r_hi[:, None], y_lo[None, :], y_hi[None, :], h, atol)
    ti, tj = np.nonzero(uniform)
    tile_code = np.zeros(uniform.shape, dtype=np.int8)
    tile_code[ti, tj] = sb.definition(k_r[row_starts[ti]], k_y[col_starts[tj]], h, atol)
    tile_of_col = np.arange(k_y.size) // TILE_COLS
    pending: list[tuple[slice, NDArray[np.intp], NDArray[np.int8]]] = []
    residues: list[Residue | None] = []
    for i, start in enumerate(row_starts):
        rows = slice(int(start), int(start) + TILE_ROWS)
        out[rows] = tile_code[i, tile_of_col]
        strip = np.flatnonzero(~uniform[i, tile_of_col])
        n_rows = out[rows].shape[0]
        step = max(CHUNK // n_rows, 1)  # a block's buffers stay a block's size
        for c0 in range(0, strip.size, step):
            cols = strip[c0 : c0 + step]
            block = np.empty((n_rows, cols.size), dtype=np.int8)
            residues.append(classify_block((block, [k_r[rows, None], k_y[None, cols]]), sb))
            pending.append((rows, cols, block))
    resolve(residues, sb)
    for rows, cols, block in pending:
        out[rows, cols] = block
    return out
