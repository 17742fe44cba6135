"""Exact geometry of the two stable regions in the (k_Y, k_R) plane.

Coordinates are ``(x, y) = (k_Y, k_R)``: k_Y horizontal, k_R vertical, as on the
classic picture. Vertices are the exact algebraic values of docs/theory.md, Conventions.

Lagrange: ``0 < k_R < k_Y < 1``, the triangle (0, 0), (1, 0), (1, 1) of area 1/2.

DeBra–Delp: bounded by the diagonal ``k_R = k_Y``, the axis ``k_Y = 0``, the edge
``k_R = -1`` and the discriminant curve ``k_R = (2 - sqrt(3 (1 - k_Y)))**2 / k_Y``;
vertices (0, 0), ((3 sqrt 5 - 7)/2, (3 sqrt 5 - 7)/2), (sqrt 6 - 5/2, -1), (0, -1).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ggstab.core.rigid.conditions import discriminant_curve_k_R
from ggstab.core.types import FloatArray

#: The diagonal meets the discriminant curve at k_Y = k_R = (3 sqrt 5 - 7) / 2:
#: on the diagonal ``b1 = 1 + 3k + k**2`` and ``b1 = 4|k|`` give ``k**2 + 7k + 1 = 0``.
DEBRA_DELP_DIAGONAL_VERTEX = (3.0 * math.sqrt(5.0) - 7.0) / 2.0
#: The curve meets the edge ``k_R = -1`` at k_Y = sqrt 6 - 5/2: with ``k_R = -1``,
#: ``b1 = 1 + 2 k_Y`` and ``b1**2 = -16 k_Y`` give ``4 k_Y**2 + 20 k_Y + 1 = 0``.
DEBRA_DELP_EDGE_VERTEX = math.sqrt(6.0) - 2.5

DEBRA_DELP_VERTICES = (
    (0.0, 0.0),
    (DEBRA_DELP_DIAGONAL_VERTEX, DEBRA_DELP_DIAGONAL_VERTEX),
    (DEBRA_DELP_EDGE_VERTEX, -1.0),
    (0.0, -1.0),
)

Segment = tuple[tuple[float, float], tuple[float, float]]

# Boundary pieces, as (stability boundary?, segment). Physical edges (|k| = 1)
# bound a region but cannot be crossed by any real body.
LAGRANGE_SEGMENTS: tuple[tuple[bool, Segment], ...] = (
    (True, ((0.0, 0.0), (1.0, 1.0))),  # pitch: k_R = k_Y
    (True, ((0.0, 0.0), (1.0, 0.0))),  # roll-yaw: k_R = 0
    (False, ((1.0, 0.0), (1.0, 1.0))),  # edge k_Y = 1
)
DEBRA_DELP_SEGMENTS: tuple[tuple[bool, Segment], ...] = (
    (True, ((0.0, 0.0), DEBRA_DELP_VERTICES[1])),  # pitch: k_R = k_Y
    (True, ((0.0, -1.0), (0.0, 0.0))),  # roll-yaw: k_Y = 0
    (False, (DEBRA_DELP_VERTICES[2], (0.0, -1.0))),  # edge k_R = -1
)
#: k_Y interval of the discriminant curve's arc on the DeBra–Delp boundary.
CURVE_K_Y = (DEBRA_DELP_DIAGONAL_VERTEX, DEBRA_DELP_EDGE_VERTEX)


def distance_to_segment(x: ArrayLike, y: ArrayLike, segment: Segment) -> FloatArray:
    """Return the Euclidean distance from points to a line segment.

    Parameters
    ----------
    x, y : array_like
        Point coordinates (k_Y, k_R).
    segment : ((x0, y0), (x1, y1))
        End points.

    Returns
    -------
    ndarray
    """
    (x0, y0), (x1, y1) = segment
    dx, dy = x1 - x0, y1 - y0
    px = np.asarray(x, dtype=np.float64) - x0
    py = np.asarray(y, dtype=np.float64) - y0
    t = np.clip((px * dx + py * dy) / (dx * dx + dy * dy), 0.0, 1.0)
    return np.hypot(px - t * dx, py - t * dy)


def _curve_derivatives(t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    # f = u**2 / t with u = 2 - s, s = sqrt(3 (1 - t)); u' = 3 / (2 s), u'' = 9 / (4 s**3).
    s = np.sqrt(3.0 * (1.0 - t))
    u, du, d2u = 2.0 - s, 1.5 / s, 2.25 / s**3
    f = u * u / t
    df = 2.0 * u * du / t - u * u / t**2
    d2f = 2.0 * (du * du + u * d2u) / t - 4.0 * u * du / t**2 + 2.0 * u * u / t**3
    return f, df, d2f


_CURVE_SAMPLES = np.linspace(CURVE_K_Y[0], CURVE_K_Y[1], 33)


def distance_to_curve(x: ArrayLike, y: ArrayLike) -> FloatArray:
    """Return the distance from points to the DeBra–Delp discriminant arc.

    The arc is ``k_R = (2 - sqrt(3 (1 - k_Y)))**2 / k_Y`` for k_Y in
    :data:`CURVE_K_Y`. The squared distance along the arc can have two local minima
    (one at an end), so both of the two best local minima among 33 samples are
    refined by Newton's method on the stationarity condition
    ``(t - x) + (f(t) - y) f'(t) = 0`` with analytic derivatives, clipped to the
    arc, and the nearer result is kept.

    Parameters
    ----------
    x, y : array_like
        Point coordinates (k_Y, k_R).

    Returns
    -------
    ndarray
    """
    px = np.asarray(x, dtype=np.float64)
    py = np.asarray(y, dtype=np.float64)
    px, py = np.broadcast_arrays(px, py)
    samples_y = discriminant_curve_k_R(_CURVE_SAMPLES)
    d2 = (px[..., None] - _CURVE_SAMPLES) ** 2 + (py[..., None] - samples_y) ** 2
    # Local minima of the sampled distance (ends compared with their one neighbour).
    padded = np.concatenate([d2[..., :1] + 1.0, d2, d2[..., -1:] + 1.0], axis=-1)
    local = (d2 <= padded[..., :-2]) & (d2 <= padded[..., 2:])
    ranked = np.argsort(np.where(local, d2, np.inf), axis=-1)[..., :2]
    best = np.full(px.shape, np.inf)
    for start in (ranked[..., 0], ranked[..., 1]):
        best = np.minimum(best, _newton_distance(px, py, _CURVE_SAMPLES[start]))
    return np.asarray(best, dtype=np.float64)


def _newton_distance(px: FloatArray, py: FloatArray, t: FloatArray) -> FloatArray:
    lo, hi = CURVE_K_Y
    for _ in range(8):
        f, df, d2f = _curve_derivatives(t)
        h = (t - px) + (f - py) * df
        dh = 1.0 + df * df + (f - py) * d2f
        # Fall back to a Gauss–Newton step where the distance is not locally convex.
        dh = np.where(dh > 0.0, dh, 1.0 + df * df)
        t = np.clip(t - h / dh, lo, hi)
    f, _, _ = _curve_derivatives(t)
    return np.asarray(np.hypot(px - t, py - f), dtype=np.float64)


#: k_Y where the discriminant curve leaves the physical square through k_R = -1 on
#: its right (sqrt 6 - 5/2) and through k_Y = -1 on its left (at k_R = -(2 - sqrt 6)**2).
DISCRIMINANT_K_Y = (-1.0, DEBRA_DELP_EDGE_VERTEX)


def boundary_curves(
    k_y_range: tuple[float, float], k_r_range: tuple[float, float], samples: int = 4001
) -> list[tuple[str, FloatArray, FloatArray]]:
    """Return the exact boundary curves of the regions, sampled within a view.

    Drawn from their closed forms, not traced from a raster, so they are crisp at
    any zoom: the pitch diagonal ``k_R = k_Y``, the axes ``k_R = 0`` and ``k_Y = 0``
    (``b0 = 0``) and the discriminant zero set ``k_R = (2 - sqrt(3 (1 - k_Y)))**2 / k_Y``
    for k_Y in :data:`DISCRIMINANT_K_Y` (its only other point in the square is the
    tangency (k_Y, k_R) = (1/4, 1) on the top edge).

    Parameters
    ----------
    k_y_range, k_r_range : (float, float)
        The view.
    samples : int, optional
        Points per curve within the view.

    Returns
    -------
    list of (name, k_y, k_r)
        Polylines (``nan`` where a curve leaves the view, so plots break the line).
    """
    (x0, x1), (y0, y1) = k_y_range, k_r_range
    lo, hi = max(x0, -1.0), min(x1, 1.0)
    curves: list[tuple[str, FloatArray, FloatArray]] = []
    if lo < hi:
        x = np.linspace(lo, hi, samples)
        curves.append(("pitch: k_R = k_Y", x, x.copy()))
        curves.append(("b0 = 0: k_R = 0", x, np.zeros_like(x)))
    if max(y0, -1.0) < min(y1, 1.0) and x0 <= 0.0 <= x1:
        y = np.linspace(max(y0, -1.0), min(y1, 1.0), samples)
        curves.append(("b0 = 0: k_Y = 0", np.zeros_like(y), y))
    dlo, dhi = max(x0, DISCRIMINANT_K_Y[0]), min(x1, DISCRIMINANT_K_Y[1])
    if dlo < dhi:
        x = np.linspace(dlo, dhi, samples)
        curves.append(("b1² = 4 b0", x, discriminant_curve_k_R(x)))
    out = []
    for name, xs, ys in curves:
        inside = (xs >= x0) & (xs <= x1) & (ys >= y0) & (ys <= y1)
        if inside.any():
            out.append((name, np.where(inside, xs, np.nan), np.where(inside, ys, np.nan)))
    return out
