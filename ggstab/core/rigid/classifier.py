"""The region classifier: closed-form inequalities, vectorized near memory bandwidth.

A point is classified from the conditions of :mod:`ggstab.core.rigid.conditions`, never
from computed roots (which carry round-off of order 1e-12 at repeated roots).
:func:`_classify_tolerant` is the definition, term by term; :func:`classify` runs a
fast path that gives the same answer (tested) and defers to the definition for
cells that may lie within ``atol`` of a boundary.
"""

from __future__ import annotations

import math
import os
import threading
from collections.abc import Iterator
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ggstab.core.rigid.ratios import is_physical
from ggstab.core.rigid.regions import Region
from ggstab.core.types import FloatArray

#: Half-width of the band around each condition's zero that counts as *on* the
#: boundary (critical). Ratios computed from moments given in floating point carry
#: ~1e-16 relative error, so exact degenerate bodies (a sphere, an axisymmetric
#: body, a dumbbell) land within it; no mass budget is known to 1e-9, so no real
#: design is moved by it. The same band widens the physical square to
#: ``|k| <= 1 + CRITICAL_ATOL`` so flat plates computed in floating point stay
#: physical.
CRITICAL_ATOL = 1e-9

# Cells per block: a block's work buffers (512 k cells: five float32 and six
# one-byte arrays, 13.6 MB) stay in the 32 MB L3 cache for two threads, which
# measured fastest on this machine (1.6x faster than 128 k-cell blocks).
_CHUNK = 1 << 19
# Inputs at least this large are split across threads (numpy releases the GIL).
_THREADED = 1 << 21
# The fast path computes in float32. Its round-off for a real body (inputs
# rounded, then a few operations) is at most about 2e-5 in disc and 3e-7 in pitch,
# and k_R k_Y keeps its sign unless it underflows (measured maxima over 4e6 random
# points: 5.2e-6, 1.2e-7). A cell is handed to the float64 definition when any of
# |disc|, |pitch|, |k_R k_Y| is within atol plus these margins of zero, so every
# cell the fast path keeps has all signs exact and is farther than atol from every
# boundary (|k_R| <= atol or |k_Y| <= atol implies |k_R k_Y| <= atol).
_DISC_MARGIN = 1e-4
_PITCH_MARGIN = 2e-6
_B0_MARGIN = 1e-6
# float32 bound safely inside the physical square (|k| <= 1 + atol is tested in
# float64 only for blocks reaching beyond it).
_INSIDE = np.float32(1.0 - 1e-6)


def classify(
    k_R: ArrayLike, k_Y: ArrayLike, *, k_P: ArrayLike | None = None, atol: float = CRITICAL_ATOL
) -> NDArray[np.int8]:
    """Classify points of the k-plane into :class:`~ggstab.core.rigid.regions.Region` codes.

    Parameters
    ----------
    k_R, k_Y : array_like
        Roll–yaw inertia ratios (dimensionless), any broadcastable shapes.
    k_P : array_like, optional
        Pitch ratio ``(I1 - I3) / I2``. Give it when the moments are known: the
        pitch condition is then ``k_P > 0`` itself. Without it the pitch condition
        is ``k_Y - k_R > 0``, equivalent inside the open square but undetermined at
        the corner ``k_R = k_Y = 1``, where every flat plate with its normal on the
        orbit normal (``I2 = I1 + I3``) lands whatever ``I1 - I3`` is.
    atol : float, optional
        Half-width of the critical band around each boundary (see
        :data:`CRITICAL_ATOL`). ``0`` classifies exact equality only as critical.

    Returns
    -------
    ndarray of int8
        Region codes, shape of the broadcast inputs.

    Raises
    ------
    ValueError
        If ``atol`` is negative or nan.

    Notes
    -----
    With ``s(x)`` the sign of ``x`` outside ``[-atol, atol]`` and 0 inside, and
    ``p = k_P`` if given, else ``k_Y - k_R``:

    * nonphysical: ``|k_R| > 1 + atol`` or ``|k_Y| > 1 + atol`` (or ``nan``);
    * pitch divergent: ``s(p) < 0`` (a real root ``+sqrt(-3 k_P)``);
    * roll–yaw divergent: ``b0 < 0``, or ``b1 < 0`` with ``b1**2 - 4 b0 >= 0``
      (a real positive lambda^2);
    * roll–yaw oscillatory: ``b1**2 - 4 b0 < 0`` (complex lambda^2, so a complex
      pair with positive real part);
    * critical: none of those, but a zero condition: ``p = 0``, ``b0 = 0``
      (``k_R = 0`` or ``k_Y = 0``, tested factor by factor), ``b1 = 0`` or a zero
      discriminant;
    * otherwise stable: Lagrange if ``k_R > 0``, DeBra–Delp if ``k_R < 0``.

    Examples
    --------
    >>> classify(k_R=0.75, k_Y=0.947)
    array(1, dtype=int8)
    >>> classify(k_R=[-0.5, 0.0], k_Y=[-0.02, 0.0]).tolist()
    [2, 3]
    >>> classify(k_R=1.0, k_Y=1.0, k_P=0.5)  # the plate I = (3, 4, 1)
    array(1, dtype=int8)
    """
    check_atol(atol)
    given = [k_R, k_Y] if k_P is None else [k_R, k_Y, k_P]
    arrays = list(np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in given)))
    out = np.empty(arrays[0].shape, dtype=np.int8)
    blocks = list(_blocks(out, arrays))
    if out.size < _THREADED or (os.cpu_count() or 1) < 2:
        for block in blocks:
            _classify_block(block, atol)
    else:
        from concurrent.futures import ThreadPoolExecutor  # only for large inputs

        with ThreadPoolExecutor(min(os.cpu_count() or 1, 8)) as pool:
            list(pool.map(lambda block: _classify_block(block, atol), blocks))
    return out


Block = tuple[NDArray[np.int8], list[FloatArray]]


def _blocks(
    out: NDArray[np.int8], arrays: list[FloatArray], chunk: int = _CHUNK
) -> Iterator[Block]:
    # Slice the leading axis into blocks of about ``chunk`` cells, so that broadcast
    # inputs (a grid's row and column vectors) are never materialized; no empty block.
    if out.size == 0:
        return
    if out.ndim == 0:
        yield out.reshape(1), [a.reshape(1) for a in arrays]
        return
    per_index = out.size // max(out.shape[0], 1)
    if out.ndim > 1 and per_index > chunk:
        for i in range(out.shape[0]):
            yield from _blocks(out[i], [a[i] for a in arrays], chunk)
        return
    step = max(chunk // max(per_index, 1), 1)
    for start in range(0, out.shape[0], step):
        yield out[start : start + step], [a[start : start + step] for a in arrays]


def inside_square(k_r: NDArray[np.float32], k_y: NDArray[np.float32]) -> bool:
    """Whether every value lies within ``±_INSIDE`` (false if any is nan).

    The fast paths test exact physicality only for blocks reaching beyond.
    ``np.minimum`` keeps a nan that Python's ``min`` would drop.
    """
    lo = np.minimum(k_r.min(), k_y.min())
    hi = np.maximum(k_r.max(), k_y.max())
    return bool(lo >= -_INSIDE and hi <= _INSIDE)


def check_atol(atol: float) -> None:
    """Refuse a critical band that is not a half-width (negative or nan)."""
    if not atol >= 0.0:
        raise ValueError(f"atol is the critical band's half-width, >= 0; got {atol!r}")


_local = threading.local()


def thread_buffers(
    key: str,
    shape: tuple[int, ...],
    floats: int,
    bools: int,
    int8s: int = 0,
    dtype: type[np.floating[Any]] = np.float32,
) -> tuple[list[NDArray[np.floating[Any]]], list[NDArray[np.bool_]], list[NDArray[np.int8]]]:
    """Per-thread float, bool and int8 work buffers of a fast path, reused across calls.

    ``key`` names the fast path (each keeps its own set); the buffers grow to the
    largest block seen (and ``_CHUNK`` cells at least) and are views of ``shape``.
    The floats are ``dtype`` (float32 unless given).
    """
    size = math.prod(shape)
    store: dict[str, Any] = _local.__dict__.setdefault("buffers", {})
    have = store.get(key)
    if have is None or have[0] < size:
        n = max(size, _CHUNK)
        have = (
            n,
            [np.empty(n, dtype=dtype) for _ in range(floats)],
            [np.empty(n, dtype=np.bool_) for _ in range(bools)],
            [np.empty(n, dtype=np.int8) for _ in range(int8s)],
        )
        store[key] = have
    _, f, b, i = have
    return (
        [x[:size].reshape(shape) for x in f],
        [x[:size].reshape(shape) for x in b],
        [x[:size].reshape(shape) for x in i],
    )


def _classify_block(block: Block, atol: float) -> None:
    # Fast path, in float32 (half the memory traffic): away from every boundary
    # the tolerant signs equal the plain signs, disc < 0 implies b0 > 0, and b1's
    # sign matters only where b0 > 0 and disc >= 0, where b1**2 >= 16 k_R k_Y >
    # 16e-6 keeps it far from 0. Cells near a boundary (see _DISC_MARGIN) are
    # redone by the float64 definition. Every step writes into reused buffers;
    # errstate is per thread, so it is set here.
    out, (kr64, ky64, *kp) = block
    floats, bools, (small,) = thread_buffers("rigid", out.shape, 5, 5, 1)
    (kr, ky, pitch, prod, work), (osc, div, flag, other, near) = floats, bools
    with np.errstate(invalid="ignore", over="ignore", under="ignore"):
        np.copyto(kr, kr64, casting="same_kind")
        np.copyto(ky, ky64, casting="same_kind")
        if kp:
            np.copyto(pitch, kp[0], casting="same_kind")
        else:
            np.subtract(ky, kr, out=pitch)
        np.less(pitch, 0.0, out=flag)
        # Unstable codes are 3 + pitch + 2 divergent + 4 oscillatory: collect the
        # flags in `out`, starting with pitch.
        np.copyto(out, flag.view(np.int8))
        np.multiply(kr, ky, out=prod)
        # Bands as squares, |x| <= m as x**2 <= m**2: np.square is a cheaper pass
        # than np.abs (float32 rounding moves m by 3e-8 of itself, far inside the
        # margins).
        np.square(pitch, out=pitch)
        if kp:  # a given k_P may be nan: only a negated comparison catches it
            np.greater(pitch, _squared(atol + _PITCH_MARGIN), out=near)
            np.logical_not(near, out=near)
        else:  # k_Y − k_R is nan only where k_R or k_Y is, nonphysical below
            np.less_equal(pitch, _squared(atol + _PITCH_MARGIN), out=near)
        np.multiply(ky, np.float32(3.0), out=work)
        work += np.float32(1.0)
        work += prod  # b1
        np.less(work, 0.0, out=div)
        np.square(work, out=work)
        np.less(prod, 0.0, out=other)
        np.square(prod, out=pitch)
        np.less_equal(pitch, _squared(atol + _B0_MARGIN), out=flag)
        near |= flag
        prod *= np.float32(16.0)  # 4 b0
        work -= prod  # disc = b1**2 - 4 b0
        np.less(work, 0.0, out=osc)
        np.greater(div, osc, out=div)  # b1 < 0 and disc >= 0
        div |= other  # roll-yaw divergent: also b0 < 0
        out += div.view(np.int8)
        out += div.view(np.int8)
        # x 4 by multiplication: numpy's int8 left_shift has no SIMD loop (12x slower).
        np.multiply(osc.view(np.int8), np.int8(4), out=small)
        out += small
        # No flag: stable, 1 (Lagrange, k_R > 0) or 2 (DeBra–Delp) = 3 - (2 - [k_R < 0]).
        np.equal(out, 0, out=flag)
        np.less(kr, 0.0, out=other)
        np.subtract(2, other.view(np.int8), out=small)
        small *= flag.view(np.int8)
        out += 3
        out -= small

        np.square(work, out=work)
        np.less_equal(work, _squared(atol + _DISC_MARGIN), out=flag)
        flag |= near
        if flag.any():
            near_kp = np.broadcast_to(kp[0], out.shape)[flag] if kp else None
            out[flag] = _classify_tolerant(
                np.broadcast_to(kr64, out.shape)[flag],
                np.broadcast_to(ky64, out.shape)[flag],
                atol,
                pitch=near_kp,
            )
        # Most inputs lie well inside the physical square: check the block's range
        # (cheaply, in float32) before testing cells exactly, in float64.
        if not inside_square(kr, ky):
            out[~np.broadcast_to(is_physical(kr64, ky64, atol), out.shape)] = Region.NONPHYSICAL


def _squared(band: float) -> np.float32:
    # A band's float32 square, rounded up (inf for a band beyond float32: all near).
    with np.errstate(over="ignore"):
        return np.float32(np.nextafter(np.float32(band) * np.float32(band), np.float32(np.inf)))


class ConditionSigns(NamedTuple):
    """Sign of each stability condition, with the critical band as zero.

    Each field is an int8 array of -1, 0 or +1: the sign of the condition value
    outside ``[-atol, atol]``, 0 inside it. ``b0``'s sign is taken factor by factor
    (0 when ``|k_R| <= atol`` or ``|k_Y| <= atol``), so a small product of two clearly
    nonzero ratios is not mistaken for a boundary.
    """

    pitch: NDArray[np.int8]
    b0: NDArray[np.int8]
    b1: NDArray[np.int8]
    discriminant: NDArray[np.int8]


def _sign(x: FloatArray, atol: float) -> NDArray[np.int8]:
    return np.asarray((x > atol).astype(np.int8) - (x < -atol).astype(np.int8), dtype=np.int8)


def condition_signs(
    k_R: ArrayLike, k_Y: ArrayLike, *, k_P: ArrayLike | None = None, atol: float = CRITICAL_ATOL
) -> ConditionSigns:
    """Return the tolerant sign of each condition: what :func:`classify` decides from.

    Parameters
    ----------
    k_R, k_Y : array_like
        Roll–yaw inertia ratios (dimensionless).
    k_P : array_like, optional
        Pitch ratio; without it the pitch condition is ``k_Y - k_R``.
    atol : float, optional
        Half-width of the critical band.

    Returns
    -------
    ConditionSigns

    Examples
    --------
    >>> [int(s) for s in condition_signs(0.0, 0.5)]
    [1, 0, 1, 1]
    """
    given = [k_R, k_Y] if k_P is None else [k_R, k_Y, k_P]
    kr, ky, *kp = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in given))
    with np.errstate(invalid="ignore", over="ignore", under="ignore"):
        p = ky - kr if not kp else kp[0]
        b1 = 1.0 + 3.0 * ky + kr * ky
        disc = b1 * b1 - 16.0 * kr * ky
        b0 = _sign(kr, atol) * _sign(ky, atol)
    return ConditionSigns(_sign(p, atol), b0.astype(np.int8), _sign(b1, atol), _sign(disc, atol))


def _classify_tolerant(
    kr: FloatArray, ky: FloatArray, atol: float, pitch: FloatArray | None = None
) -> NDArray[np.int8]:
    """Classify term by term as :func:`classify` defines it (the reference path)."""
    s = condition_signs(kr, ky, k_P=pitch, atol=atol)
    pitch_divergent = s.pitch < 0
    b0_negative = s.b0 < 0
    disc_negative = s.discriminant < 0
    ry_divergent = b0_negative | (~disc_negative & (s.b1 < 0))
    ry_oscillatory = disc_negative & ~b0_negative
    unstable = pitch_divergent | ry_divergent | ry_oscillatory
    critical = ~unstable & ((s.pitch == 0) | (s.b0 == 0) | (s.discriminant == 0) | (s.b1 == 0))
    code = np.where(kr > 0.0, np.int8(Region.LAGRANGE), np.int8(Region.DEBRA_DELP))
    unstable_code = 3 + pitch_divergent + 2 * ry_divergent + 4 * ry_oscillatory
    code = np.where(unstable, unstable_code.astype(np.int8), code)
    code[critical] = Region.CRITICAL
    code[~is_physical(kr, ky, atol)] = Region.NONPHYSICAL
    return code


#: Cells below which :func:`classify_grid` classifies every cell (its set-up, a few
#: dozen small array operations, costs about as much).
_GRID_MIN = 1 << 16
#: Relative allowance, in :func:`classify_grid`, for the float64 round-off of the
#: definition's conditions and of the windows' edges (about 1e-15 of the magnitudes
#: involved: a thousandfold margin).
_SLACK = 1e-12


def classify_grid(
    k_r: ArrayLike, k_y: ArrayLike, *, atol: float = CRITICAL_ATOL
) -> NDArray[np.int8]:
    """Classify the grid ``k_r[:, None] × k_y[None, :]``: :func:`classify`'s codes, in runs.

    Parameters
    ----------
    k_r : array_like, 1-d
        k_R of the rows.
    k_y : array_like, 1-d
        k_Y of the columns, increasing (else every cell is classified).
    atol : float, optional
        Half-width of the critical band (see :data:`CRITICAL_ATOL`).

    Returns
    -------
    ndarray of int8, shape ``(k_r.size, k_y.size)``
        ``classify(k_r[:, None], k_y[None, :], atol=atol)``, cell for cell (tested).

    Notes
    -----
    Along a row (``k_R`` fixed) each condition of :func:`classify` is a polynomial
    in ``y = k_Y`` of degree at most two, with ``c = 3 + k_R``:

    * ``p = y - k_R``, ``y`` itself (``b0``'s factor) and the square's edges
      ``|y| = 1 + atol``;
    * ``b1 = 1 + c y``;
    * ``b1**2 - 4 b0 = q(y) = c**2 y**2 + (2 c - 16 k_R) y + 1``, with vertex
      ``v = -B / (2 A)`` and least value ``q_min = 1 - B**2 / (4 A)``: ``|q| <= d``
      holds only where ``(y - v)**2`` lies between ``(-d - q_min) / A`` and
      ``(d - q_min) / A`` (two windows).

    Each is within ``d`` (its critical band plus a bound on the definition's
    float64 round-off, :data:`_SLACK` of its terms' magnitudes) of zero only on the
    windows found so in closed form. Outside them every sign the definition takes
    is fixed, so a run of cells between windows has one code: :func:`classify`'s at
    its first cell (its last cell is classified too, and a run whose ends disagree
    is classified cell by cell). The windows' cells, widened by a cell each side,
    are classified cell by cell. A 4096² map costs a few passes of one byte per
    cell instead of :func:`classify`'s thirty over every cell.
    """
    check_atol(atol)
    kr = np.asarray(k_r, dtype=np.float64).reshape(-1)
    ky = np.asarray(k_y, dtype=np.float64).reshape(-1)
    n_r, n_y = kr.size, ky.size
    with np.errstate(invalid="ignore", over="ignore"):
        ordered = bool(np.all(ky[1:] > ky[:-1]))
    if n_r * n_y < _GRID_MIN or not ordered:
        return classify(kr[:, None], ky[None, :], atol=atol)
    lo, hi = _windows(kr, float(max(abs(ky[0]), abs(ky[-1]))), atol)
    # Cells of each window, widened by one cell each side; a nan edge (a nan k_R,
    # or a degenerate polynomial) makes its row one window.
    bad = np.isnan(lo).any(axis=1) | np.isnan(hi).any(axis=1)
    first = np.clip(np.searchsorted(ky, lo, side="left") - 1, 0, n_y)
    last = np.clip(np.searchsorted(ky, hi, side="right") + 1, 0, n_y)
    last = np.maximum(last, first)
    first[bad, 0], last[bad, 0] = 0, n_y
    # Runs between consecutive window edges: each lies wholly inside or outside
    # every window.
    edges = np.sort(np.concatenate([first, last], axis=1), axis=1)
    edges = np.concatenate(
        [np.zeros((n_r, 1), np.intp), edges, np.full((n_r, 1), n_y, np.intp)], axis=1
    )
    start, length = edges[:, :-1], np.diff(edges, axis=1)
    near = ((first[:, None, :] <= start[:, :, None]) & (start[:, :, None] < last[:, None, :])).any(
        axis=2
    ) & (length > 0)
    rows = np.broadcast_to(np.arange(n_r)[:, None], start.shape)
    clear = ~near & (length > 0)
    ends = classify(
        np.concatenate([kr[rows[clear]]] * 2),
        np.concatenate([ky[start[clear]], ky[start[clear] + length[clear] - 1]]),
        atol=atol,
    )
    head, tail = np.split(ends, 2)
    near[clear] = head != tail
    code = np.zeros(start.shape, dtype=np.int8)
    code[clear] = head
    runs = length[near]
    if runs.sum() > n_r * n_y // 4:  # mostly near a boundary: no gain from runs
        return classify(kr[:, None], ky[None, :], atol=atol)
    out = np.repeat(code.reshape(-1), length.reshape(-1)).reshape(n_r, n_y)
    # Every cell of the windows (and of any disagreeing run): by classify itself.
    flat_start = rows[near] * n_y + start[near]
    cells = np.repeat(flat_start - (np.cumsum(runs) - runs), runs) + np.arange(runs.sum())
    r_of, y_of = np.divmod(cells, n_y)
    out.reshape(-1)[cells] = classify(kr[r_of], ky[y_of], atol=atol)
    return out


def _windows(kr: FloatArray, y_max: float, atol: float) -> tuple[FloatArray, FloatArray]:
    # The k_Y intervals [lo, hi] of each row (shape (n_r, 7)) where a condition may
    # lie within its critical band plus round-off of zero; an empty window is
    # [+inf, -inf]. See classify_grid's Notes.
    r = kr[:, None]
    a_r = np.abs(r)
    limit = 1.0 + atol
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        c = 3.0 + r
        b1_scale = 1.0 + 3.0 * y_max + a_r * y_max
        d_p = atol + _SLACK * (y_max + a_r)
        d_b1 = atol + _SLACK * b1_scale
        d_q = atol + _SLACK * (b1_scale * b1_scale + 16.0 * a_r * y_max)
        y0 = -1.0 / c
        w_b1 = d_b1 / np.abs(c) + _SLACK * np.abs(y0)
        big_a = c * c
        big_b = 2.0 * c - 16.0 * r
        v = -big_b / (2.0 * big_a)
        ratio = big_b * big_b / (4.0 * big_a)
        q_min = 1.0 - ratio
        err = _SLACK * (1.0 + ratio) / big_a  # of (±d - q_min) / A
        t_out = (d_q - q_min) / big_a + err
        t_in = (-d_q - q_min) / big_a - err
        s_out = np.sqrt(np.maximum(t_out, 0.0))
        s_in = np.sqrt(np.maximum(t_in, 0.0))
        pad = _SLACK * (np.abs(v) + s_out)
        empty = t_out < 0.0  # q > d everywhere on the row
        q_lo1 = np.where(empty, np.inf, v - s_out - pad)
        q_hi1 = np.where(empty, -np.inf, v - s_in + pad)
        q_lo2 = np.where(empty, np.inf, v + s_in - pad)
        q_hi2 = np.where(empty, -np.inf, v + s_out + pad)
        # c = 0 (k_R = -3, beyond the square): b1 and q lose a degree; the whole row.
        q_lo1[big_a == 0.0] = np.nan
        ones = np.ones_like(r)
        lo = np.concatenate(
            [r - d_p, -atol * ones, -limit * ones, limit * ones, y0 - w_b1, q_lo1, q_lo2],
            axis=1,
        )
        hi = np.concatenate(
            [r + d_p, atol * ones, -limit * ones, limit * ones, y0 + w_b1, q_hi1, q_hi2],
            axis=1,
        )
    return lo, hi
