r"""A deployable gravity-gradient boom: a thin rod from a root along a direction, and a tip mass.

A boom of deployed length ``L`` and mass per length ``λ`` starts at its root ``r_0`` (body
axes) and points along the unit vector ``d``. It is two components of
:mod:`ggstab.core.body.shapes`:

* the rod: mass ``m_r = λ L``, centre ``r_0 + (L/2) d``, a thin rod along ``d``, whose
  tensor about its centre is ``(m_r L² / 12)(E − d dᵀ)`` (Meriam and Kraige,
  *Engineering Mechanics: Dynamics*, appendix B; a thin rod's tensor does not depend on
  the roll about its own axis);
* the tip: a point mass ``m_t >= 0`` at ``r_0 + L d`` (``m_t = 0``: no tip mass).

About the root, by the parallel-axis theorem, the boom's tensor is

.. math:: I_{root} = \left( \frac{\lambda L^3}{3} + m_t L^2 \right) (E - d d^T),

which is how the moments across a boom grow with its length. The rod's local frame is
turned by 3-2-1 angles (:func:`~ggstab.core.body.shapes.rotation_321`) that carry its
local z onto ``d`` (:func:`axis_orientation_deg`), so the composite tensor, the surfaces
(a rod of ``diameter_m``) and everything downstream take the boom's parts as they take any
component. Every function broadcasts over a leading batch shape: a sweep's cases carry
their own lengths, tips and directions.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ggstab.core.body.shapes import Component
from ggstab.core.types import BoolArray, FloatArray


def unit_direction(direction: ArrayLike) -> FloatArray:
    """Return ``direction`` scaled to unit length, NaN where it has none.

    Parameters
    ----------
    direction : array_like, shape ``(..., 3)``
        Any non-zero vector (its length is ignored).

    Returns
    -------
    ndarray, shape ``(..., 3)``
        ``v / |v|``, computed as ``w / |w|`` with ``w = v / max|v_i|`` so components near
        1e30 keep a finite norm; all NaN for a zero or non-finite vector.

    Examples
    --------
    >>> unit_direction([[0.0, 3.0, 4.0], [0.0, 0.0, 0.0]]).tolist()
    [[0.0, 0.6, 0.8], [nan, nan, nan]]
    """
    v = np.asarray(direction, dtype=np.float64)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        scale = np.max(np.abs(v), axis=-1, keepdims=True)
        w = v / scale
        unit = w / np.linalg.norm(w, axis=-1, keepdims=True)
    bad = ~(scale[..., 0] > 0.0) | ~np.all(np.isfinite(unit), axis=-1)
    return np.asarray(np.where(bad[..., None], np.nan, unit), dtype=np.float64)


def axis_orientation_deg(direction: ArrayLike) -> FloatArray:
    """Return 3-2-1 angles whose local z axis is the unit vector ``direction``.

    With yaw 0, :func:`~ggstab.core.body.shapes.rotation_321` puts local z at
    ``(cos φ sin θ, −sin φ, cos φ cos θ)`` in body axes, so ``θ = atan2(d_1, d_3)`` and
    ``φ = atan2(−d_2, sqrt(d_1² + d_3²))``.

    Parameters
    ----------
    direction : array_like, shape ``(..., 3)``
        Unit vectors in body axes.

    Returns
    -------
    ndarray, shape ``(..., 3)``
        (yaw, pitch, roll) in degrees; ``[0, 0, 0]`` for +b3, ``[0, 90, 0]`` for +b1,
        ``[0, 0, -90]`` for +b2, as a rod's ``orientation_deg`` (docs/config.md).

    Examples
    --------
    >>> axis_orientation_deg([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]).tolist()
    [[0.0, 90.0, 0.0], [0.0, 0.0, -90.0], [0.0, 0.0, 0.0]]
    """
    d = np.asarray(direction, dtype=np.float64)
    pitch = np.arctan2(d[..., 0], d[..., 2])
    roll = np.arctan2(-d[..., 1], np.hypot(d[..., 0], d[..., 2]))
    # + 0.0: no -0 angles (an axis along +b3 is [0, 0, 0], as a config writes it).
    return np.stack([np.zeros_like(pitch), np.degrees(pitch) + 0.0, np.degrees(roll) + 0.0], -1)


@dataclass(frozen=True)
class Boom:
    """A boom: a thin rod from a root along a direction, with a tip mass at its end.

    Possibly a batch of variants (leading shape ``...``): a sweep varies the length and
    the rod and tip move with it.

    Attributes
    ----------
    root_m : ndarray, shape ``(..., 3)``
        Where the boom starts, body axes (m).
    direction : ndarray, shape ``(..., 3)``
        Which way it points, body axes (normalized by :meth:`parts`; its length is
        ignored).
    length_m : ndarray, shape ``(...)``
        Deployed length L (m), > 0.
    mass_per_length_kg_m : ndarray, shape ``(...)``
        λ (kg/m), > 0: the rod's mass is λ L.
    tip_mass_kg : ndarray, shape ``(...)``
        The point mass at the end (kg), >= 0; 0 is no tip mass.
    name : str
        The boom's name (reports, sweep paths).
    diameter_m : float, ndarray of shape ``(...)``, or None
        The rod's outer diameter for the disturbance torques (a rod component's
        ``diameter_m``); None gives it no surface.
    """

    root_m: FloatArray
    direction: FloatArray
    length_m: FloatArray
    mass_per_length_kg_m: FloatArray
    tip_mass_kg: FloatArray
    name: str = ""
    diameter_m: FloatArray | float | None = None

    def unit(self) -> FloatArray:
        """Return the unit direction (NaN where the direction is zero)."""
        return unit_direction(self.direction)

    def valid(self) -> BoolArray:
        """Return where the numbers make a boom: L > 0, λ > 0, m_t >= 0, a direction.

        A config refuses anything else; a sweep's case with other values is invalid.
        """
        length = np.asarray(self.length_m, dtype=np.float64)
        per = np.asarray(self.mass_per_length_kg_m, dtype=np.float64)
        tip = np.asarray(self.tip_mass_kg, dtype=np.float64)
        with np.errstate(invalid="ignore"):
            ok = (length > 0.0) & (per > 0.0) & (tip >= 0.0)
            ok = ok & np.isfinite(length) & np.isfinite(per) & np.isfinite(tip)
            ok = ok & np.all(np.isfinite(self.unit()), axis=-1)
            ok = ok & np.all(np.isfinite(np.asarray(self.root_m, dtype=np.float64)), axis=-1)
        return np.asarray(ok, dtype=np.bool_)

    def parts(self) -> tuple[Component, Component]:
        """Return the rod and the tip as core components (module docstring).

        Returns
        -------
        rod, tip : Component
            The rod (``shape = "rod"``, named as the boom) and the tip point mass
            (``"<name> tip"``), with the boom's batch shape.
        """
        d = self.unit()
        length = np.asarray(self.length_m, dtype=np.float64)
        root = np.asarray(self.root_m, dtype=np.float64)
        rod = Component(
            "rod",
            np.asarray(self.mass_per_length_kg_m, dtype=np.float64) * length,
            root + (0.5 * length)[..., None] * d,
            axis_orientation_deg(d),
            length[..., None],
            self.name,
            diameter_m=self.diameter_m,
        )
        tip = Component(
            "point",
            np.asarray(self.tip_mass_kg, dtype=np.float64),
            root + length[..., None] * d,
            np.zeros(d.shape),
            np.zeros((*length.shape, 0)),
            f"{self.name} tip",
        )
        return rod, tip


def expand(items: Sequence[Component | Boom]) -> tuple[Component, ...]:
    """Return a mass model's core components, each boom as its rod and tip, in order."""
    out: list[Component] = []
    for item in items:
        out.extend(item.parts() if isinstance(item, Boom) else (item,))
    return tuple(out)
