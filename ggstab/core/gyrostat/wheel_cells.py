r"""The wheel classifier's fast path, cell by cell: scaled conditions, proven signs.

:func:`~ggstab.core.gyrostat.wheel.classify_wheel` defines the classification with a
pitch wheel term by term (its ``_definition``). This module gives the same codes
faster, in three stages:

1. every cell in float32, from the wheel conditions multiplied through by
   positive factors so that they stay bounded on the whole square (below);
2. the cells that stage 1 cannot prove again in float64, the same way;
3. the few cells left (within round-off of a boundary or of the critical band, on
   the square's edge, or not finite) by the definition.

With ``w = 1 − k_R``, ``w' = 1 − k_Y`` (both positive inside the square) and the
module notes of :mod:`~ggstab.core.gyrostat.wheel` (``A``, ``C``, ``b1``, ``Δ``):

.. math:: \hat A = 4 w A = H + k_Y \bigl(4 - (4 + H) k_R\bigr),\qquad
          \hat C = w' C = H + k_R \bigl(1 - (1 + H) k_Y\bigr),

.. math:: \hat b_1 = w w' b_1 = w \bigl[(1 + 3k_Y) w' - 3 k_Y \hat C\bigr] + \hat A \hat C,\qquad
          \hat\Delta = (w w')^2 \Delta = \hat b_1^2 - 4 w w' \hat A \hat C,

(from ``b1 = 1 + 3 k_Y (1 − C) + 4AC``, the module's ``b1`` rearranged; the tests
check each against :func:`~ggstab.core.gyrostat.wheel.wheel_conditions`). Every
coefficient is bounded by a few times ``1 + |H|`` on the square, so float32
round-off has an absolute bound (:func:`bands`, propagated operation by
operation). A cell is *proven* when ``|Â|``, ``|Ĉ|``, ``|Δ̂|`` and ``|k_Y − k_R|``
exceed twice their critical band (``atol`` times the scale factor's largest value:
``4w ≤ 8``, ``w' ≤ 2``, ``(w w')² ≤ 16``) plus a multiple of their round-off bound;
there every sign is the exact one and no condition lies in its critical band, so the
code is the definition's. ``b1``'s sign is needed only where ``b0 > 0`` and
``Δ > 0``, where ``b̂1² = Δ̂ + 4 w w' Â Ĉ > Δ̂`` keeps it clear of zero (the band on
``Δ̂`` includes ``b̂1``'s round-off squared). Each stage compares every scaled
condition with 1, the bands being folded into the coefficients.

Round-off follows the standard model ``fl(x ∘ y) = (x ∘ y)(1 + δ)``, ``|δ| <= u``
(N. J. Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., SIAM 2002,
§2.2).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ggstab.core.rigid.classifier import (
    _INSIDE,
    _THREADED,
    Block,
    _blocks,
    inside_square,
    thread_buffers,
)
from ggstab.core.rigid.ratios import is_physical
from ggstab.core.rigid.regions import Region
from ggstab.core.types import FloatArray

#: The definition: codes of cells given as 1-d float64 arrays (k_R, k_Y, H, atol).
Definition = Callable[[FloatArray, FloatArray, float, float], NDArray[np.int8]]

#: Unit round-offs of float32 and float64.
UNIT_32 = 2.0**-24
UNIT_64 = 2.0**-53
#: Cells per block of the materialized path: its work buffers (four float32 and
#: four bool arrays, 10 MB) are few enough that two threads rarely wait for the GIL
#: (measured fastest of 2**16 to 2**20 on the project's 2-core machine).
CHUNK = 1 << 19
#: Beyond this |H| the float32 coefficients could overflow: stage 1 is skipped.
_MAX_H_32 = 1e30


class Bands(NamedTuple):
    """Half-widths below which a scaled condition is not proven (stage's units).

    ``roll``, ``yaw`` and ``disc`` bound ``|Â|``, ``|Ĉ|`` and ``|Δ̂|``; ``pitch``
    bounds ``|k_Y − k_R|``.
    """

    roll: float
    yaw: float
    disc: float
    pitch: float


class _Bound:
    """``|true value| <= m`` and ``|computed − true| <= e`` for one step in precision ``u``."""

    __slots__ = ("e", "m", "u")

    def __init__(self, m: float, e: float, u: float) -> None:
        self.m, self.e, self.u = m, e, u

    def _other(self, o: _Bound | float) -> _Bound:
        return o if isinstance(o, _Bound) else _Bound(abs(o), 0.0, self.u)

    def __add__(self, o: _Bound | float) -> _Bound:  # also a difference: magnitudes add
        b = self._other(o)
        m, e = self.m + b.m, self.e + b.e
        return _Bound(m, e + self.u * (m + e), self.u)

    __radd__ = __sub__ = __rsub__ = __add__

    def __mul__(self, o: _Bound | float) -> _Bound:
        b = self._other(o)
        m = self.m * b.m
        e = self.e * b.m + b.e * self.m + self.e * b.e
        return _Bound(m, e + self.u * (m + e), self.u)

    __rmul__ = __mul__


def bands(h: float, atol: float, unit: float, safety: float) -> Bands:
    """Prove-or-defer half-widths of :func:`decide`'s conditions, in precision ``unit``.

    The bounds follow :func:`decide`'s operations one by one, for any cell with
    ``|k_R|, |k_Y| <= 1 + atol`` (others are nonphysical and overwritten); each
    coefficient is taken as rounded eight times (its own operations and the scale
    folded into it, at most seven). Each half-width is twice the critical band plus ``safety``
    times the round-off bound: 2 or more proves the sign and that the cell lies
    outside the band; in float64 it must also cover the definition's own round-off,
    which is of the same order.

    Parameters
    ----------
    h : float
        Wheel momentum ratio H.
    atol : float
        Half-width of the critical band of the unscaled conditions.
    unit : float
        Unit round-off of the precision (:data:`UNIT_32` or :data:`UNIT_64`).
    safety : float
        Multiple of the round-off bound, at least 2.

    Returns
    -------
    Bands
    """

    def coef(m: float) -> _Bound:
        return _Bound(m, 8.0 * unit * m, unit)

    k = coef(1.0 + 2.0 * atol)
    big_h = abs(h)
    roll = coef(4.0 + (4.0 + big_h) * k.m) * k + coef(big_h)  # Â
    c1 = coef(1.0 + (1.0 + big_h) * k.m)
    yaw = c1 * k + coef(big_h)  # Ĉ
    prod = roll * yaw
    w = coef(1.0 + k.m)
    t3 = coef(3.0 * k.m)
    b1 = w * coef((1.0 + t3.m) * w.m + big_h * t3.m) - (w * k) * (t3 * c1) + prod
    disc = b1 * b1 - (coef(4.0 * w.m) * w) * prod
    b1_band = safety * b1.e + 4.0 * atol  # b̂1² > Δ̂ > this² keeps b1's sign proven
    return Bands(
        roll=16.0 * atol + safety * roll.e,
        yaw=4.0 * atol + safety * yaw.e,
        disc=32.0 * atol + safety * disc.e + 2.0 * b1_band * b1_band,
        pitch=2.0 * atol + safety * 4.0 * unit * k.m,
    )


def decide(
    out: NDArray[np.int8],
    k_r: NDArray[np.floating],
    k_y: NDArray[np.floating],
    h: float,
    b: Bands,
    floats: list[NDArray[np.floating]],
    bools: list[NDArray[np.bool_]],
) -> NDArray[np.bool_]:
    """Write the codes of cells into ``out`` and return which cells are proven.

    ``k_r`` and ``k_y`` broadcast to ``out.shape`` (a grid block's column and row
    vectors, or whole arrays) in the working precision; ``floats`` (four) and
    ``bools`` (four) are work buffers of that shape and precision. Codes are those of
    :func:`~ggstab.core.gyrostat.wheel.classify_wheel` wherever the returned mask is
    true; elsewhere they are to be redone.
    """
    (x1, x2, x3, x4), (f1, f2, f3, f4) = floats, bools
    t = k_r.dtype.type
    one = t(1.0)
    s_a, s_c = 1.0 / b.roll, 1.0 / b.yaw  # scaled, each near test compares with 1
    np.less(k_y, k_r, out=out.view(np.bool_))  # pitch divergent: k_Y − k_R < 0
    np.multiply((t(4.0) - t(4.0 + h) * k_r) * t(s_a), k_y, out=x1)
    x1 += t(h * s_a)  # Â / band
    c1 = (one - t(1.0 + h) * k_y) * t(s_c)
    np.multiply(c1, k_r, out=x2)
    x2 += t(h * s_c)  # Ĉ / band
    np.multiply(x1, x2, out=x3)  # Â Ĉ / bands
    # x4: the least of |k_Y − k_R|, |Â|, |Ĉ| and (below) |Δ̂| over their bands.
    np.subtract(k_y * t(1.0 / b.pitch), k_r * t(1.0 / b.pitch), out=x4)
    np.abs(x4, out=x4)
    np.abs(x1, out=x1)
    np.minimum(x4, x1, out=x4)
    np.less_equal(x2, 0.0, out=f4)  # C <= 0
    np.abs(x2, out=x2)
    np.minimum(x4, x2, out=x4)
    # b̂1 = w ⊗ [(1 + 3 k_Y) w' − H 3 k_Y] − (w k_R) ⊗ (3 k_Y c1) + Â Ĉ, over bands.
    w = one - k_r
    t3 = t(3.0) * k_y
    np.multiply(w * t(s_a * s_c), (one + t3) * (one - k_y) - t(h) * t3, out=x1)
    np.multiply(w * k_r * t(s_a), t3 * c1, out=x2)
    x1 -= x2
    x1 += x3
    np.less(x1, 0.0, out=f2)  # b1 < 0
    # Δ̂ = b̂1² − 4 w w' Â Ĉ, over bands squared.
    np.multiply(w * t(4.0 * s_a * s_c), one - k_y, out=x2)
    x2 *= x3
    np.less(x3, 0.0, out=f1)  # b0 < 0
    x1 *= x1
    x1 -= x2
    np.less(x1, 0.0, out=f3)  # Δ < 0
    np.abs(x1, out=x1)
    x1 *= t(1.0 / (b.disc * s_a * s_a * s_c * s_c))
    np.minimum(x4, x1, out=x4)
    # Codes: unstable 3 + pitch + 2 divergent + 4 oscillatory (Δ < 0 excludes b0 < 0);
    # stable 1 (C > 0, stiffness-stable) or 2 (gyroscopic only).
    np.greater(f2, f3, out=f2)
    f2 |= f1  # roll–yaw divergent: b0 < 0, or b1 < 0 with Δ >= 0
    v2, v3, v4 = f2.view(np.int8), f3.view(np.int8), f4.view(np.int8)
    v3 += v3
    v3 += v2
    v3 += v3
    out += v3
    out += 3
    np.equal(out, 3, out=f1)
    v4 += 1
    np.copyto(out, v4, where=f1)
    np.greater(x4, 1.0, out=f1)  # proven (nan: not proven)
    return f1


class Residue(NamedTuple):
    """Cells of one block left to the definition: where to write and their ratios."""

    out: NDArray[np.int8]
    cells: NDArray[np.intp]
    k_r: FloatArray
    k_y: FloatArray


def _compact(a: FloatArray) -> FloatArray:
    # A broadcast view without its repeated axes: a grid block's column or row vector.
    return a[tuple(slice(0, 1) if s == 0 else slice(None) for s in a.strides)]


class Stages(NamedTuple):
    """One classification's H, band half-width, both stages' bands and the definition."""

    h: float
    atol: float
    single: Bands
    double: Bands
    definition: Definition

    @property
    def provable(self) -> bool:
        """Whether stage 2 can prove anything (its bands finite: H not nan or vast)."""
        return bool(np.all(np.isfinite(self.double)))


def stages(h: float, atol: float, definition: Definition) -> Stages:
    """Bands of stage 1 (float32, safety 2) and stage 2 (float64, safety 16)."""
    single, double = bands(h, atol, UNIT_32, 2.0), bands(h, atol, UNIT_64, 16.0)
    return Stages(h, atol, single, double, definition)


#: A block's leftover cells are handed to the definition at once from this many
#: (memory stays a block's); fewer wait for one call for the whole input.
_RESOLVE_NOW = 1 << 14


def classify_block(block: Block, sb: Stages) -> Residue | None:
    """Classify one block by stages 1 and 2; return the cells left to the definition.

    ``block`` is ``(out, [k_r, k_y])`` with float64 inputs broadcasting to ``out``
    (a grid block's vectors stay vectors). Nonphysical cells are written as
    :attr:`Region.NONPHYSICAL`. Leftovers of :data:`_RESOLVE_NOW` cells or more are
    resolved here.
    """
    h, atol = sb.h, sb.atol
    out, (kr64, ky64) = block
    kr_v, ky_v = _compact(kr64), _compact(ky64)
    with np.errstate(invalid="ignore", over="ignore", under="ignore", divide="ignore"):
        kr, ky = kr_v.astype(np.float32), ky_v.astype(np.float32)
        # In float32 (cheaper): a value rounded to _INSIDE still has w, w' > 0.
        inside = inside_square(kr, ky)
        if abs(h) <= _MAX_H_32:
            floats, bools, _ = thread_buffers("wheel", out.shape, 4, 4)
            proven = decide(out, kr, ky, h, sb.single, floats, bools)
        else:
            proven = np.zeros(out.shape, dtype=np.bool_)
        physical: NDArray[np.bool_] | None = None
        if not inside:
            # The scaling by w, w' degenerates on the edge k = 1; nonphysical cells
            # are written below.
            physical = np.broadcast_to(is_physical(kr64, ky64, atol), out.shape)
            proven &= (kr64 <= _INSIDE) & (ky64 <= _INSIDE)
            proven |= ~physical
        residue = None
        near = ~proven
        n_near = int(np.count_nonzero(near))
        if n_near > out.size // 4:
            # Most of the block (a small H near an edge, a wide critical band): stage 2
            # over the whole block, whose vectors stay vectors, beats gathering cells.
            floats64, bools64, _ = thread_buffers("wheel64", out.shape, 4, 4, dtype=np.float64)
            proven = decide(out, kr_v, ky_v, h, sb.double, floats64, bools64)
            proven &= (kr64 <= _INSIDE) & (ky64 <= _INSIDE)
            if physical is not None:
                proven |= ~physical
            if not proven.all():
                left = ~proven
                residue = Residue(
                    out,
                    np.flatnonzero(left),
                    np.broadcast_to(kr64, out.shape)[left],
                    np.broadcast_to(ky64, out.shape)[left],
                )
        elif n_near:
            k_r = np.broadcast_to(kr64, out.shape)[near]
            k_y = np.broadcast_to(ky64, out.shape)[near]
            codes = np.empty(n_near, dtype=np.int8)
            proven64 = decide(
                codes,
                k_r,
                k_y,
                h,
                sb.double,
                [np.empty(n_near) for _ in range(4)],
                [np.empty(n_near, dtype=np.bool_) for _ in range(4)],
            )
            proven64 &= (k_r <= _INSIDE) & (k_y <= _INSIDE)
            out[near] = codes
            if not proven64.all():
                again = ~proven64
                residue = Residue(out, np.flatnonzero(near)[again], k_r[again], k_y[again])
        if residue is not None and residue.cells.size >= _RESOLVE_NOW:
            resolve([residue], sb)
            residue = None
        if physical is not None:
            out[~physical] = Region.NONPHYSICAL
    return residue


def resolve(residues: list[Residue | None], sb: Stages) -> None:
    """Write the definition's codes for blocks' leftover cells, in one call."""
    left = [r for r in residues if r is not None]
    if not left:
        return
    codes = sb.definition(
        np.concatenate([r.k_r for r in left]), np.concatenate([r.k_y for r in left]), sb.h, sb.atol
    )
    start = 0
    for r in left:
        stop = start + r.cells.size
        np.put(r.out, r.cells, codes[start:stop])
        start = stop


def classify_cells(k_r: FloatArray, k_y: FloatArray, sb: Stages) -> NDArray[np.int8]:
    """Classify cells of any broadcastable shapes (float64) with a scalar wheel ratio.

    Blocks of :data:`CHUNK` cells; inputs of :data:`~ggstab.core.rigid.classifier._THREADED`
    cells or more are split across threads (numpy releases the GIL).
    """
    kr, ky = np.broadcast_arrays(k_r, k_y)
    out = np.empty(kr.shape, dtype=np.int8)
    blocks = list(_blocks(out, [kr, ky], CHUNK))
    if out.size < _THREADED or (os.cpu_count() or 1) < 2:
        residues = [classify_block(block, sb) for block in blocks]
    else:
        # Imported for a large map only: concurrent.futures loads logging, which a
        # one-file check has no use for.
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(min(os.cpu_count() or 1, 8)) as pool:
            residues = list(pool.map(lambda block: classify_block(block, sb), blocks))
    resolve(residues, sb)
    return out
