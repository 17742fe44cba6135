r"""Closed-form stability with a constant pitch wheel (a gyrostat), vectorized.

A wheel of momentum ``h`` along the orbit normal (positive along +o2) leaves pitch
alone and changes the roll–yaw equations ``M q'' + G q' + K q = 0``, q = (φ, ψ),
τ = Ω t (:func:`ggstab.core.motion.linear.roll_yaw_matrices`):

.. math:: M = \operatorname{diag}(I_1, I_3),\quad
          G = \begin{pmatrix} 0 & g \\ -g & 0 \end{pmatrix},\quad
          g = I_1 + I_3 - I_2 - h,\quad
          K = \operatorname{diag}\bigl(4 (I_2 - I_3) + h,\; I_2 - I_1 + h\bigr),

with h over Ω. Its characteristic equation is

.. math:: \det(M\lambda^2 + G\lambda + K)
          = I_1 I_3 \lambda^4 + (I_1 K_{33} + I_3 K_{11} + g^2)\lambda^2 + K_{11} K_{33} = 0.

Normalized by I2, with ``H = h / (I2 Ω)`` and the plane's body
``I1 : I2 : I3 = (1 − k_R) : (1 − k_R k_Y) : (1 − k_Y)`` (so ``j_1 = I1/I2``,
``j_3 = I3/I2``), write ``u = H / j_1``, ``v = H / j_3``:

.. math:: A = \frac{K_{11}}{4 I_1} = k_Y + \frac{u}{4},\qquad
          C = \frac{K_{33}}{I_3} = k_R + v,

.. math:: b_0 = 4 A C,\qquad
          b_1 = 4A + C + (1 - k_Y - u)(1 - k_R - v),\qquad
          \Delta = b_1^2 - 4 b_0.

Stable (all roots distinct on the imaginary axis) iff ``b0 > 0``, ``b1 > 0`` and
``Δ > 0`` (strict; equality is critical), and pitch as without the wheel. At
``H = 0`` these are exactly the rigid conditions (``A = k_Y``, ``C = k_R``,
``b1 = 1 + 3 k_Y + k_R k_Y``). A stable cell is *stiffness-stable* (K positive
definite, coded :attr:`Region.LAGRANGE`) when ``A, C > 0``, and *gyroscopically
stable only* (coded :attr:`Region.DEBRA_DELP`) when ``A, C < 0``: there a mode has
negative energy and any roll or yaw dissipation destroys the stability
(Kelvin–Tait–Chetaev), see :func:`gyroscopic_only`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ggstab.core.gyrostat.wheel_cells import classify_cells, stages
from ggstab.core.gyrostat.wheel_tiles import classify_grid
from ggstab.core.rigid.classifier import CRITICAL_ATOL, check_atol
from ggstab.core.rigid.ratios import is_physical
from ggstab.core.rigid.regions import Region
from ggstab.core.types import FloatArray


class WheelConditions(NamedTuple):
    """Condition values of the roll–yaw equations with a wheel (over Ω² and Ω⁴).

    Attributes
    ----------
    roll_stiffness : ndarray
        ``A = K11 / (4 I1) = k_Y + H / (4 j_1)``.
    yaw_stiffness : ndarray
        ``C = K33 / I3 = k_R + H / j_3``.
    b1, b0, discriminant : ndarray
        Coefficients of ``λ⁴ + b1 λ² + b0`` and ``b1² − 4 b0``.
    """

    roll_stiffness: FloatArray
    yaw_stiffness: FloatArray
    b1: FloatArray
    b0: FloatArray
    discriminant: FloatArray


def _over(h: FloatArray, j: FloatArray) -> FloatArray:
    # H / j with 0 where H = 0 (also at j = 0, the edge of the square).
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(h == 0.0, 0.0, h / j)


def wheel_conditions(k_R: ArrayLike, k_Y: ArrayLike, H: ArrayLike) -> WheelConditions:
    """Evaluate the roll–yaw condition values with a pitch wheel.

    Parameters
    ----------
    k_R, k_Y : array_like
        Inertia ratios of the plane (dimensionless).
    H : array_like
        Wheel momentum ratio ``h / (I2 Ω)``, positive along the orbit normal.
        All three broadcast together.

    Returns
    -------
    WheelConditions

    Examples
    --------
    >>> c = wheel_conditions(0.75, 0.9, 0.0)
    >>> [round(float(v), 4) for v in c]
    [0.9, 0.75, 4.375, 2.7, 8.3406]
    """
    kr, ky, h = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in (k_R, k_Y, H)))
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        m = 1.0 - kr * ky
        u = _over(h, (1.0 - kr) / m)
        v = _over(h, (1.0 - ky) / m)
        a = ky + 0.25 * u
        c = kr + v
        # 4A + C + (1 − k_Y − u)(1 − k_R − v), expanded so that H = 0 gives the rigid
        # b1 bit for bit.
        b1 = 1.0 + 3.0 * ky + kr * ky + (u * kr + v * ky + u * v)
        b0 = 4.0 * a * c
        disc = b1 * b1 - 4.0 * b0
    return WheelConditions(a, c, b1, b0, disc)


def _sign(x: FloatArray, atol: float) -> NDArray[np.int8]:
    return np.asarray((x > atol).astype(np.int8) - (x < -atol).astype(np.int8), dtype=np.int8)


def classify_wheel(
    k_R: ArrayLike,
    k_Y: ArrayLike,
    H: ArrayLike,
    *,
    k_P: ArrayLike | None = None,
    atol: float = CRITICAL_ATOL,
) -> NDArray[np.int8]:
    """Classify points of the k-plane with a pitch wheel into Region codes.

    Parameters
    ----------
    k_R, k_Y : array_like
        Inertia ratios (dimensionless).
    H : array_like
        Wheel momentum ratio ``h / (I2 Ω)``; broadcast with k_R and k_Y.
    k_P : array_like, optional
        Pitch ratio ``(I1 − I3)/I2``; without it pitch is decided by ``k_Y − k_R``.
    atol : float, optional
        Half-width of the critical band, as for
        :func:`~ggstab.core.rigid.classifier.classify`.

    Returns
    -------
    ndarray of int8
        Region codes. The rules are those of ``classify`` with the module's
        conditions: ``b0``'s sign is taken factor by factor (``A``, ``C``); a stable
        cell is :attr:`Region.LAGRANGE` if ``A, C > 0`` (K positive definite) and
        :attr:`Region.DEBRA_DELP` if ``A, C < 0`` (gyroscopic only). At ``H = 0``
        this equals ``classify`` cell for cell.

    Raises
    ------
    ValueError
        If ``atol`` is negative or nan.

    Notes
    -----
    :func:`_definition` is the rule term by term, in float64. For a scalar H and no
    k_P the same codes come faster (tested equal): a grid (a column of k_R by a row
    of k_Y, what a map classifies) by tiles proven uniform by interval bounds
    (:mod:`~ggstab.core.gyrostat.wheel_tiles`), any other cells by scaled conditions in
    float32 with proven round-off bands (:mod:`~ggstab.core.gyrostat.wheel_cells`);
    whatever neither can prove is left to the definition.

    Examples
    --------
    >>> classify_wheel(-0.5, -0.02, [0.0, 2.0]).tolist()
    [2, 1]
    """
    check_atol(atol)
    h = np.asarray(H, dtype=np.float64)
    if h.ndim != 0 or k_P is not None:
        return _definition(k_R, k_Y, h, k_P=k_P, atol=atol)
    sb = stages(float(h), atol, _rule)
    if not sb.provable:  # H nan or so vast that no round-off bound is finite
        return _definition(k_R, k_Y, h, atol=atol)
    kr, ky = np.broadcast_arrays(np.asarray(k_R, np.float64), np.asarray(k_Y, np.float64))
    if kr.ndim == 2 and kr.size >= _GRID_CELLS and kr.strides[1] == 0 and ky.strides[0] == 0:
        return classify_grid(kr[:, 0], ky[0, :], sb)
    return classify_cells(kr, ky, sb)


#: Grids at least this large are classified by tiles (below it the cell path is as fast).
_GRID_CELLS = 1 << 16


def _rule(k_R: FloatArray, k_Y: FloatArray, h: float, atol: float) -> NDArray[np.int8]:
    return _definition(k_R, k_Y, np.float64(h), atol=atol)


def _definition(
    k_R: ArrayLike,
    k_Y: ArrayLike,
    H: ArrayLike,
    *,
    k_P: ArrayLike | None = None,
    atol: float = CRITICAL_ATOL,
) -> NDArray[np.int8]:
    """Classify term by term as :func:`classify_wheel` defines it (the reference path)."""
    kr, ky, h = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in (k_R, k_Y, H)))
    c = wheel_conditions(kr, ky, h)
    with np.errstate(invalid="ignore"):
        p = ky - kr if k_P is None else np.broadcast_to(np.asarray(k_P, np.float64), kr.shape)
    s_p = _sign(p, atol)
    s_a, s_c = _sign(c.roll_stiffness, atol), _sign(c.yaw_stiffness, atol)
    s_b0 = s_a * s_c
    s_b1, s_d = _sign(c.b1, atol), _sign(c.discriminant, atol)
    pitch_divergent = s_p < 0
    b0_negative = s_b0 < 0
    disc_negative = s_d < 0
    ry_divergent = b0_negative | (~disc_negative & (s_b1 < 0))
    ry_oscillatory = disc_negative & ~b0_negative
    unstable = pitch_divergent | ry_divergent | ry_oscillatory
    critical = ~unstable & ((s_p == 0) | (s_b0 == 0) | (s_d == 0) | (s_b1 == 0))
    code = np.where(s_c > 0, np.int8(Region.LAGRANGE), np.int8(Region.DEBRA_DELP))
    unstable_code = (3 + pitch_divergent + 2 * ry_divergent + 4 * ry_oscillatory).astype(np.int8)
    code = np.where(unstable, unstable_code, code).astype(np.int8)
    code[critical] = Region.CRITICAL
    code[~is_physical(kr, ky, atol)] = Region.NONPHYSICAL
    return code


def gyroscopic_only(codes: ArrayLike) -> NDArray[np.bool_]:
    """Cells stable only gyroscopically: stable, but K not positive definite.

    With both stiffnesses negative (``A, C < 0``) the undamped motion is stable but
    one roll–yaw mode has negative energy; a ring damper on roll or yaw (any
    dissipation reaching q) makes it grow. Such cells are :attr:`Region.DEBRA_DELP`
    in :func:`classify_wheel`'s codes.

    Parameters
    ----------
    codes : array_like of int8
        Codes from :func:`classify_wheel`.

    Returns
    -------
    ndarray of bool
    """
    return np.asarray(np.asarray(codes) == Region.DEBRA_DELP, dtype=np.bool_)


def is_stable(codes: ArrayLike) -> NDArray[np.bool_]:
    """Whether codes are stable (:attr:`Region.LAGRANGE` or :attr:`Region.DEBRA_DELP`)."""
    c = np.asarray(codes)
    return np.asarray((c == Region.LAGRANGE) | (c == Region.DEBRA_DELP), dtype=np.bool_)


def wheel_max_real(
    k_R: ArrayLike, k_Y: ArrayLike, H: ArrayLike, k_P: ArrayLike | None = None
) -> FloatArray:
    r"""Largest real part over Ω of the six roots with a wheel, from the closed form.

    Roll–yaw: ``λ² = (−b1 ± √Δ)/2``; pitch: ``λ² = −3 k_P`` (``k_P`` from the plane's
    body when not given). No root finding: the biquadratic is solved in closed form.

    Parameters
    ----------
    k_R, k_Y, H : array_like
        Broadcast together.
    k_P : array_like, optional

    Returns
    -------
    ndarray
        0 on the imaginary axis, the growth rate otherwise.
    """
    kr, ky, h = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in (k_R, k_Y, H)))
    c = wheel_conditions(kr, ky, h)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        if k_P is None:
            k_P = (ky - kr) / (1.0 - kr * ky)  # (I1 − I3)/I2 of the plane's body
        root_disc = np.sqrt(c.discriminant.astype(np.complex128))
        lam = [np.sqrt((-c.b1 + s * root_disc) / 2.0) for s in (1.0, -1.0)]
        pitch = np.sqrt(np.maximum(-3.0 * np.asarray(k_P, dtype=np.float64), 0.0))
        ry = np.maximum(np.abs(lam[0].real), np.abs(lam[1].real))
        return np.asarray(np.maximum(ry, pitch), dtype=np.float64)


class StableInterval(NamedTuple):
    """An interval of wheel momentum ratio H over which one body is stable.

    Attributes
    ----------
    low, high : float
        Ends (H = h / (I2 Ω)); open: the ends themselves are critical, unless an end
        is the edge of the range searched (``clipped_low`` / ``clipped_high``).
    code : Region
        :attr:`Region.LAGRANGE` (K positive definite) or :attr:`Region.DEBRA_DELP`
        (gyroscopic only: destroyed by dissipation).
    clipped_low, clipped_high : bool
        Whether the interval continues past the range searched.
    """

    low: float
    high: float
    code: Region
    clipped_low: bool
    clipped_high: bool


def wheel_breakpoints(moments: ArrayLike) -> FloatArray:
    """Return every real H at which a roll–yaw condition of one body is zero, ascending.

    In H the conditions are polynomials (``A``, ``C`` linear, ``b1`` quadratic,
    ``Δ`` quartic; see the module notes), so the classification is constant between
    consecutive roots: no sampling decides an interval end.

    Parameters
    ----------
    moments : array_like, shape (3,)
        Principal moments (I1, I2, I3) on (o1, o2, o3).

    Returns
    -------
    ndarray
    """
    from numpy.polynomial import Polynomial as P

    i1, i2, i3 = (float(x) for x in np.asarray(moments, dtype=np.float64))
    kr, ky = (i2 - i1) / i3, (i2 - i3) / i1
    u, v = P([0.0, i2 / i1]), P([0.0, i2 / i3])
    a, c = ky + 0.25 * u, kr + v
    b1 = (1.0 + 3.0 * ky + kr * ky) + kr * u + ky * v + u * v
    disc = b1 * b1 - 16.0 * a * c
    roots: list[float] = []
    for poly in (a, c, b1, disc):
        # numpy's stubs type Polynomial.roots() loosely (object_); the roots are complex
        for r in np.asarray(poly.trim().roots(), dtype=np.complex128).tolist():
            if abs(r.imag) <= 1e-9 * max(1.0, abs(r.real)):
                roots.append(r.real)
    return np.unique(np.asarray(roots, dtype=np.float64))


def stable_intervals(
    moments: ArrayLike, H_range: tuple[float, float] = (-3.0, 3.0)
) -> list[StableInterval]:
    """Return the intervals of wheel momentum ratio H in a range where a body is stable.

    Parameters
    ----------
    moments : array_like, shape (3,)
        Principal moments (I1, I2, I3) on (o1, o2, o3).
    H_range : (float, float)
        Range of ``H = h / (I2 Ω)`` searched.

    Returns
    -------
    list of StableInterval
        Ascending; empty if pitch is unstable (the wheel does not change pitch).

    Examples
    --------
    >>> [(round(i.low, 4), round(i.high, 4), int(i.code)) for i in
    ...  stable_intervals((95.0, 110.0, 20.0))]
    [(-0.1364, 3.0, 1)]
    """
    m = np.asarray(moments, dtype=np.float64)
    i1, i2, i3 = (float(x) for x in m)
    lo, hi = H_range
    cuts = wheel_breakpoints(m)
    edges = np.concatenate([[lo], cuts[(cuts > lo) & (cuts < hi)], [hi]])
    mids = 0.5 * (edges[:-1] + edges[1:])
    codes = classify_wheel(
        (i2 - i1) / i3, (i2 - i3) / i1, mids, k_P=(i1 - i3) / i2, atol=0.0
    ).tolist()
    out: list[StableInterval] = []
    for k, code in enumerate(codes):
        if code not in (Region.LAGRANGE, Region.DEBRA_DELP):
            continue
        a, b = float(edges[k]), float(edges[k + 1])
        if out and out[-1].code == code and out[-1].high == a:  # a root of b1 only
            out[-1] = out[-1]._replace(high=b, clipped_high=k == len(codes) - 1)
            continue
        out.append(StableInterval(a, b, Region(code), k == 0, k == len(codes) - 1))
    return out
