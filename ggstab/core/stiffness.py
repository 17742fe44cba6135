r"""The gravity-gradient stiffness of each axis about the equilibrium, in N m/rad.

About the relative equilibrium (principal axes on the orbit axes, a pitch wheel of
momentum h along +o2) the linear equations are ``I2 θ'' + K_θ θ = 0`` and
``M q'' + G q' + K q = 0`` for q = (φ, ψ) (docs/theory.md; Hughes, *Spacecraft
Attitude Dynamics*, Wiley 1986, §9.3 and ch. 9 for the gyrostat), with the stiffnesses

.. math:: K_\phi = 4 Ω^2 (I_2 - I_3) + h Ω + J_3 Ω^2,\qquad
          K_\theta = 3 Ω^2 (I_1 - I_3),\qquad
          K_\psi = Ω^2 (I_2 - I_1) + h Ω + J_1 Ω^2

(roll, pitch, yaw; N m/rad). ``J_1``, ``J_3`` are the axial inertias of the
*frictionless* rings on the roll and yaw axes: a free ring keeps its absolute spin, so
it removes its axial inertia from the platform and adds it to the stiffness
(:mod:`ggstab.core.gyrostat.modes`); a damped ring is locked at rest (c ρ = 0) and
adds nothing. A ring on the pitch axis changes pitch's inertia, not its stiffness.

Roll and yaw are coupled through rates only (G), never in statics, so a constant body
torque τ about an axis gives the static error ``τ / K`` about that axis, and the
torque that holds an error α is ``K α``. A zero stiffness is a neutral axis: a rate
error about it drifts without bound (a critical body, not a stable one).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ggstab.core.types import FloatArray

#: Axes of :class:`Stiffness`, in its order.
STIFFNESS_AXES = ("roll", "pitch", "yaw")
#: Each axis's stiffness divided by ``Ω²`` times this multiple of its own moment is the
#: plane's dimensionless stiffness (roll ``A = K_φ / (4 Ω² I1)``, pitch ``k_P`` with I2,
#: yaw ``C = K_ψ / (Ω² I3)``): what the classifier's critical tolerance is measured in.
_NORMALIZER = ((4.0, 0), (3.0, 1), (1.0, 2))


class Stiffness(NamedTuple):
    """Gravity-gradient stiffness of each axis (N m/rad, or over Ω² in kg m²).

    Attributes
    ----------
    roll, pitch, yaw : ndarray
        ``K_φ``, ``K_θ``, ``K_ψ`` of the module notes.
    """

    roll: FloatArray
    pitch: FloatArray
    yaw: FloatArray

    def stacked(self) -> FloatArray:
        """Return ``(..., 3)`` in the order roll, pitch, yaw."""
        return np.stack([self.roll, self.pitch, self.yaw], axis=-1)


def gravity_gradient_stiffness(
    moments: ArrayLike,
    omega_rad_s: ArrayLike,
    wheel_N_m_s: ArrayLike = 0.0,
    free_ring_inertia: ArrayLike = 0.0,
) -> Stiffness:
    """Return the stiffness of roll, pitch and yaw about the equilibrium.

    Parameters
    ----------
    moments : array_like, shape (..., 3)
        Principal moments (I1, I2, I3) on (o1, o2, o3), kg m², rings included.
    omega_rad_s : array_like
        Orbit rate Ω (rad/s); 1 gives the stiffness over Ω² (kg m²).
    wheel_N_m_s : array_like, optional
        Pitch-wheel momentum h along +o2 (N m s; over Ω when ``omega_rad_s`` is 1).
    free_ring_inertia : array_like, shape (..., 3), optional
        Total axial inertia of the frictionless rings on each flight axis (o1, o2, o3).

    Returns
    -------
    Stiffness
        Broadcast over the inputs. ``K_φ = 4Ω²(I2 − I3) + hΩ + J3Ω²``,
        ``K_θ = 3Ω²(I1 − I3)``, ``K_ψ = Ω²(I2 − I1) + hΩ + J1Ω²``.

    Examples
    --------
    Psiaki's body (95, 110, 20) kg m² at Ω = 0.001 rad/s:

    >>> k = gravity_gradient_stiffness([95.0, 110.0, 20.0], 1e-3)
    >>> [float(f"{float(v):.6g}") for v in k]
    [0.00036, 0.000225, 1.5e-05]
    """
    m = np.asarray(moments, dtype=np.float64)
    w = np.asarray(omega_rad_s, dtype=np.float64)
    h = np.asarray(wheel_N_m_s, dtype=np.float64)
    j = np.broadcast_to(np.asarray(free_ring_inertia, dtype=np.float64), (*m.shape[:-1], 3))
    i1, i2, i3 = m[..., 0], m[..., 1], m[..., 2]
    w2 = w * w
    with np.errstate(invalid="ignore", over="ignore"):
        roll = 4.0 * w2 * (i2 - i3) + h * w + j[..., 2] * w2
        pitch = 3.0 * w2 * (i1 - i3)
        yaw = w2 * (i2 - i1) + h * w + j[..., 0] * w2
    return Stiffness(*(np.asarray(x, dtype=np.float64) for x in (roll, pitch, yaw)))


def torque_for_error(stiffness: ArrayLike, error_rad: float = math.pi / 180.0) -> FloatArray:
    """Return the constant body torque (N m) that holds a static error about each axis.

    Roll and yaw decouple in statics, so the static error under a torque τ about one
    axis is ``τ / K`` about that axis; the torque for an error α is ``K α``.

    Parameters
    ----------
    stiffness : array_like
        N m/rad (e.g. :meth:`Stiffness.stacked`).
    error_rad : float, optional
        The static error (default 1°).

    Returns
    -------
    ndarray
        N m; zero about a neutral axis, negative about an unstable one (no static
        equilibrium holds there).

    Examples
    --------
    >>> round(float(torque_for_error(1.5e-05)), 12)
    2.61799e-07
    """
    return np.asarray(np.asarray(stiffness, dtype=np.float64) * error_rad, dtype=np.float64)


def neutral_axes(stiffness: Stiffness, moments: ArrayLike, atol: float) -> NDArray[np.bool_]:
    """Return which axes have zero stiffness within a tolerance, shape (..., 3).

    The tolerance is on the plane's dimensionless stiffness of each axis (``K_φ`` over
    ``4Ω² I1``, ``K_θ`` over ``3Ω² I2``, ``K_ψ`` over ``Ω² I3``; stiffness over Ω² when
    the moments are), the unit the classifier's critical band is measured in, so an
    axis is neutral exactly where the verdict is critical because of it.

    Parameters
    ----------
    stiffness : Stiffness
        Over Ω² (kg m²): :func:`gravity_gradient_stiffness` with Ω = 1 and h over Ω.
    moments : array_like, shape (..., 3)
    atol : float
        E.g. :data:`~ggstab.core.rigid.classifier.CRITICAL_ATOL`.

    Examples
    --------
    An axisymmetric body (I1 = I2): yaw is neutral.

    >>> m = [100.0, 100.0, 40.0]
    >>> neutral_axes(gravity_gradient_stiffness(m, 1.0), m, 1e-9).tolist()
    [False, False, True]
    """
    m = np.asarray(moments, dtype=np.float64)
    k = stiffness.stacked()
    with np.errstate(invalid="ignore", divide="ignore"):
        scaled = np.stack(
            [k[..., n] / (factor * m[..., axis]) for n, (factor, axis) in enumerate(_NORMALIZER)],
            axis=-1,
        )
    return np.asarray(np.abs(scaled) <= atol, dtype=np.bool_)
