"""Independent oracle: the rigid body's nonlinear attitude motion in a circular orbit.

Nothing here imports ``ggstab``. The nine direction cosines ``C = [BO]`` (``C[i, j] =
b_i · o_j``; o1 along-track, o2 orbit normal, o3 zenith) and ω = ω_B/N in body
components are integrated with scipy's DOP853, in τ = Ω t (Ω = 1):

    dC/dτ = −[ω_BO ×] C,   ω_BO = ω − C (0, 1, 0)
    I dω/dτ = (I ω) × ω + 3 r̂ × (I r̂),   r̂ = C (0, 0, 1)

(Euler's equations with the gravity-gradient torque, PHYSICS.md "Nonlinear model"),
from ``C = R1(roll) R2(pitch) R3(yaw)`` (3-2-1 angles) and a rate relative to the
orbit frame. No quaternions, no classification code: a test reads the cosines.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp


def _rot(axis: int, a: float) -> NDArray[np.float64]:
    c, s = np.cos(a), np.sin(a)
    if axis == 1:
        return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])
    if axis == 2:
        return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def cosines(
    moments: tuple[float, float, float],
    angles_deg: tuple[float, float, float],
    rates_over_omega: tuple[float, float, float] = (0.0, 0.0, 0.0),
    orbits: float = 2.0,
    samples_per_orbit: int = 20,
) -> NDArray[np.float64]:
    """Return ``C`` at ``orbits * samples_per_orbit + 1`` evenly spaced samples.

    Parameters
    ----------
    moments : (I1, I2, I3)
        Principal moments on the roll, pitch and yaw axes as flown.
    angles_deg : (yaw, pitch, roll)
        The 3-2-1 start from the orbit frame.
    rates_over_omega : tuple of float
        ω_B/O at the start, body components, over Ω.

    Returns
    -------
    ndarray, shape (3, 3, K)
    """
    inertia = np.asarray(moments, dtype=np.float64)
    yaw, pitch, roll = np.radians(angles_deg)
    c0 = _rot(1, roll) @ _rot(2, pitch) @ _rot(3, yaw)

    def rhs(_: float, y: NDArray[np.float64]) -> NDArray[np.float64]:
        c, w = y[:9].reshape(3, 3), y[9:]
        wx, wy, wz = w - c[:, 1]
        skew = np.array([[0.0, -wz, wy], [wz, 0.0, -wx], [-wy, wx, 0.0]])
        r = c[:, 2]
        dw = (np.cross(inertia * w, w) + 3.0 * np.cross(r, inertia * r)) / inertia
        return np.concatenate([(-skew @ c).ravel(), dw])

    tau = np.linspace(0.0, orbits * 2.0 * np.pi, round(orbits * samples_per_orbit) + 1)
    y0 = np.concatenate([c0.ravel(), np.asarray(rates_over_omega) + c0[:, 1]])
    sol = solve_ivp(rhs, (0.0, tau[-1]), y0, "DOP853", t_eval=tau, rtol=1e-11, atol=1e-12)
    assert sol.success, sol.message
    return np.asarray(sol.y[:9].reshape(3, 3, -1))
