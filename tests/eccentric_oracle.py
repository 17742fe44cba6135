"""Independent references for eccentric orbits: scipy integrations of the equations.

The pitch equation in true anomaly, (1 + e cos ν) θ'' − 2 e sin ν (θ' + 1) + 3 k_P sin θ cos θ
= 0, and the full nonlinear Euler equations in a Kepler orbit (μ = a = 1), written here
from first principles, not from the core's Hill form or Floquet code. Shared by the tests
of the eccentric core and of the eccentric map.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ggstab.core.rigid.ratios import moments_from_ratios

TIGHT = {"rtol": 1e-12, "atol": 1e-13, "method": "DOP853"}


def pitch_flow(k: float, e: float, x0: np.ndarray, nu_end: float) -> np.ndarray:
    """Return (θ, dθ/dν) at ν = ``nu_end`` of the nonlinear pitch equation from ``x0`` at ν = 0."""

    def f(nu: float, y: np.ndarray) -> np.ndarray:
        rho = 1 + e * math.cos(nu)
        acc = (2 * e * math.sin(nu) * (y[1] + 1) - 3 * k * math.sin(y[0]) * math.cos(y[0])) / rho
        return np.array([y[1], acc])

    sol = solve_ivp(f, (0, nu_end), x0, dense_output=True, **TIGHT)  # type: ignore[call-overload]
    return np.asarray(sol.y[:, -1])


def euler_rhs(x: np.ndarray, moments: np.ndarray, e: float) -> np.ndarray:
    """Nonlinear attitude in an elliptic orbit (μ = a = 1), state (φ, θ, ψ, ω, ν)."""
    phi, theta, psi = x[0], x[1], x[2]
    w = x[3:6]
    nu = x[6]
    p = 1 - e * e
    rho = 1 + e * np.cos(nu)
    nu_dot = rho**2 / p**1.5
    grav = rho**3 / p**3  # μ / r³

    def r1(a: complex) -> np.ndarray:
        c, s = np.cos(a), np.sin(a)
        return np.array([[1, 0, 0], [0, c, s], [0, -s, c]])

    def r2(a: complex) -> np.ndarray:
        c, s = np.cos(a), np.sin(a)
        return np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]])

    def r3(a: complex) -> np.ndarray:
        c, s = np.cos(a), np.sin(a)
        return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])

    c_bo = r1(phi) @ r2(theta) @ r3(psi)
    r_hat = c_bo[:, 2]
    torque = 3 * grav * np.cross(r_hat, moments * r_hat)
    w_dot = (-np.cross(w, moments * w) + torque) / moments
    q_, r_ = (w - nu_dot * c_bo[:, 1])[1:]
    p_ = (w - nu_dot * c_bo[:, 1])[0]
    sp, cp = np.sin(phi), np.cos(phi)
    return np.concatenate(
        [
            [p_ + (q_ * sp + r_ * cp) * np.tan(theta), q_ * cp - r_ * sp],
            [(q_ * sp + r_ * cp) / np.cos(theta)],
            w_dot,
            [nu_dot],
        ]
    )


def roll_yaw_multipliers(kr: float, ky: float, e: float) -> np.ndarray:
    """Return the roll–yaw Floquet multipliers of :func:`euler_rhs`, linearized by complex step."""
    moments = moments_from_ratios(kr, ky)
    idx = [0, 2, 3, 5]  # roll, yaw, ω1, ω3

    def jac(nu: float) -> np.ndarray:
        x0 = np.zeros(7, dtype=complex)
        x0[4] = (1 + e * math.cos(nu)) ** 2 / (1 - e * e) ** 1.5
        x0[6] = nu
        out = np.empty((4, 4))
        for col, j in enumerate(idx):
            dx = np.zeros(7, dtype=complex)
            dx[j] = 1e-30j
            out[:, col] = euler_rhs(x0 + dx, moments, e)[idx].imag / 1e-30
        return out

    def f(_t: float, y: np.ndarray) -> np.ndarray:
        nu = y[0]
        phi = y[1:].reshape(4, 4)
        nu_dot = (1 + e * math.cos(nu)) ** 2 / (1 - e * e) ** 1.5
        return np.concatenate([[nu_dot], (jac(nu) @ phi).ravel()])

    y0 = np.concatenate([[0.0], np.eye(4).ravel()])
    sol = solve_ivp(f, (0, 2 * np.pi), y0, **TIGHT)  # type: ignore[call-overload]
    assert sol.y[0, -1] == pytest.approx(2 * np.pi, abs=1e-9)  # one orbit, perigee to perigee
    return np.asarray(np.linalg.eigvals(sol.y[1:, -1].reshape(4, 4)))
