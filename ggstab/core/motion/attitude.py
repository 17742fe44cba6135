"""Attitude of the body frame B relative to the orbit frame O: Euler parameters and angles.

Conventions (docs/theory.md, Conventions; Schaub and Junkins, *Analytical Mechanics of Space
Systems*, 4th ed., ch. 3):

* Euler parameters (a quaternion, scalar first) ``q = (q0, q1, q2, q3)`` of B relative
  to O. Arrays put the component axis first (shape ``(4, ...)``), as Skyfield does
  for vectors, so ``q[0]`` is a contiguous row of a batch.
* ``C_BO`` maps O components to B components (Schaub eq. 3.98)::

      C_BO = (q0² − e·e) 1 + 2 e eᵀ − 2 q0 [e×],   e = (q1, q2, q3)

  Functions divide by ``|q|²``, so a quaternion the integrator has let drift off unit
  length still gives a rotation matrix (its direction is what carries the attitude).
* Reported angles are 3-2-1 Euler angles of B relative to O: ``C_BO = R1(roll)
  R2(pitch) R3(yaw)``, yaw ψ about o3 first, then pitch θ, then roll φ. Pitch lies in
  [−90°, 90°]; it is singular at ±90° (gimbal lock), which the quaternion is not.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ggstab.core.types import FloatArray


def quaternion_from_euler321(yaw: ArrayLike, pitch: ArrayLike, roll: ArrayLike) -> FloatArray:
    """Return the Euler parameters of B relative to O for 3-2-1 angles (rad).

    Parameters
    ----------
    yaw, pitch, roll : array_like
        ψ about o3, then θ about the new 2 axis, then φ about the new 1 axis (rad);
        broadcast together.

    Returns
    -------
    ndarray, shape (4, ...)
        Unit quaternion ``(q0, q1, q2, q3)``, with ``q0 >= 0`` when every angle is
        within ±90° (each half angle within ±45°, so the cosine product outweighs the
        sine product). Beyond, ``q0`` can be negative (yaw 179°, pitch 60°, roll −179°
        give ``q0 ≈ −0.5``); ``q`` and ``−q`` are the same attitude.

    Notes
    -----
    The product of the three elementary rotations ``R1(φ) R2(θ) R3(ψ)`` written in
    Euler parameters (Schaub and Junkins, Table 3.2, 3-2-1 set).

    Examples
    --------
    >>> quaternion_from_euler321(0.0, 0.0, 0.0)
    array([1., 0., 0., 0.])
    """
    h_psi, h_theta, h_phi = (0.5 * np.asarray(a, dtype=np.float64) for a in (yaw, pitch, roll))
    c_psi, s_psi = np.cos(h_psi), np.sin(h_psi)
    c_theta, s_theta = np.cos(h_theta), np.sin(h_theta)
    c_phi, s_phi = np.cos(h_phi), np.sin(h_phi)
    return np.stack(
        np.broadcast_arrays(
            c_phi * c_theta * c_psi + s_phi * s_theta * s_psi,
            s_phi * c_theta * c_psi - c_phi * s_theta * s_psi,
            c_phi * s_theta * c_psi + s_phi * c_theta * s_psi,
            c_phi * c_theta * s_psi - s_phi * s_theta * c_psi,
        )
    )


def dcm_from_quaternion(q: ArrayLike) -> FloatArray:
    """Return ``C_BO`` for Euler parameters ``q`` of B relative to O.

    Parameters
    ----------
    q : array_like, shape (4, ...)
        Euler parameters, not necessarily of unit length.

    Returns
    -------
    ndarray, shape (3, 3, ...)
        ``C[i, j]`` is the B-component i of orbit axis o_(j+1): column j is o_(j+1) in
        body components (Schaub eq. 3.98 divided by ``|q|²``).
    """
    q0, q1, q2, q3 = np.asarray(q, dtype=np.float64)
    inv_n = 1.0 / (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    c = np.empty((3, 3, *np.shape(inv_n)))
    c[0, 0] = (q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3) * inv_n
    c[0, 1] = 2.0 * (q1 * q2 + q0 * q3) * inv_n
    c[0, 2] = 2.0 * (q1 * q3 - q0 * q2) * inv_n
    c[1, 0] = 2.0 * (q1 * q2 - q0 * q3) * inv_n
    c[1, 1] = (q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3) * inv_n
    c[1, 2] = 2.0 * (q2 * q3 + q0 * q1) * inv_n
    c[2, 0] = 2.0 * (q1 * q3 + q0 * q2) * inv_n
    c[2, 1] = 2.0 * (q2 * q3 - q0 * q1) * inv_n
    c[2, 2] = (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) * inv_n
    return c


def euler321_from_quaternion(q: ArrayLike) -> FloatArray:
    """Return the 3-2-1 angles (yaw, pitch, roll) (rad) of Euler parameters ``q``.

    Parameters
    ----------
    q : array_like, shape (4, ...)
        Euler parameters of B relative to O (any length).

    Returns
    -------
    ndarray, shape (3, ...)
        Yaw ψ and roll φ in (−π, π], pitch θ in [−π/2, π/2]:
        ``ψ = atan2(C12, C11)``, ``θ = −asin(C13)``, ``φ = atan2(C23, C33)``.

    Examples
    --------
    >>> import numpy as np
    >>> angles = np.radians([10.0, -20.0, 30.0])
    >>> bool(np.allclose(euler321_from_quaternion(quaternion_from_euler321(*angles)), angles))
    True
    """
    return euler321_from_dcm(dcm_from_quaternion(q))


def euler321_from_dcm(c: FloatArray) -> FloatArray:
    """Return the 3-2-1 angles (yaw, pitch, roll) (rad) of rotation matrices ``C_BO``.

    Parameters
    ----------
    c : ndarray, shape (3, 3, ...)

    Returns
    -------
    ndarray, shape (3, ...)
        As :func:`euler321_from_quaternion`.
    """
    # The clip keeps asin defined where rounding puts |C13| a hair above 1.
    return np.stack(
        [
            np.arctan2(c[0, 1], c[0, 0]),
            -np.arcsin(np.clip(c[0, 2], -1.0, 1.0)),
            np.arctan2(c[1, 2], c[2, 2]),
        ]
    )


def principal_angle(q: ArrayLike) -> FloatArray:
    """Return the principal rotation angle (rad, in [0, π]) of ``q``: how far B is from O.

    One number for "how far from the equilibrium attitude", defined at any attitude
    (unlike Euler angles): ``Φ = 2 atan2(|e|, |q0|)``; for small angles it is the
    length of the angle vector, ``Φ ≈ sqrt(φ² + θ² + ψ²)``.
    """
    q0, q1, q2, q3 = np.asarray(q, dtype=np.float64)
    return np.asarray(2.0 * np.arctan2(np.sqrt(q1 * q1 + q2 * q2 + q3 * q3), np.abs(q0)))


def euler321_rates(angles: ArrayLike, rates_bo: ArrayLike) -> FloatArray:
    """Return the 3-2-1 angle rates (yaw', pitch', roll') for a body rate relative to O.

    Parameters
    ----------
    angles : array_like, shape (3, ...)
        (yaw ψ, pitch θ, roll φ) (rad).
    rates_bo : array_like, shape (3, ...)
        ω_B/O in body components (p, q, r), in any rate unit.

    Returns
    -------
    ndarray, shape (3, ...)
        (ψ', θ', φ') in the same rate unit (Schaub eq. 3.57 for the 3-2-1 set):
        ``φ' = p + (q sin φ + r cos φ) tan θ``, ``θ' = q cos φ − r sin φ``,
        ``ψ' = (q sin φ + r cos φ) / cos θ``. Singular at θ = ±90°.
    """
    _, theta, phi = np.asarray(angles, dtype=np.float64)
    p, q, r = np.asarray(rates_bo, dtype=np.float64)
    s, c = np.sin(phi), np.cos(phi)
    out_of_plane = q * s + r * c
    return np.stack(
        [out_of_plane / np.cos(theta), q * c - r * s, p + out_of_plane * np.tan(theta)]
    )
