"""The nonlinear attitude equations of motion, compiled: the right-hand side of one case.

The model is :mod:`ggstab.core.motion.equations`' (its docstring derives every term):
Euler's equations with the gravity-gradient torque, a constant-momentum pitch wheel and
viscous ring dampers, in a circular or an elliptic orbit, and the kinematics of the Euler
parameters relative to the orbit frame, in orbit-rate units. This module is that model
as a compiled kernel (:func:`ggstab.numerics.compiled.kernel`) for the integrator
(:mod:`ggstab.numerics.dop853`), reading each case's constants from its row of
:attr:`ggstab.core.motion.equations.AttitudeModel.parameters` (layout below).

Terms that a case does not have (no wheel, no eccentricity, absent rings) are skipped,
not added as zeros, so the rigid body in a circular orbit is computed by exactly the
arithmetic of the equations as written, and every added term is one more term of the same
expressions.

Parameter row of a case (``P = 14 + 4 n`` for ``n`` rings):

* ``0:6`` the inertia tensor ``(I11, I22, I33, I12, I13, I23)``;
* ``6:12`` the same entries of the inverse of the mass matrix ``I − Σ J a aᵀ``;
* ``12`` the wheel's momentum h/Ω along b2 (0: no wheel);
* ``13`` the orbit's eccentricity (0: circular; time is then the mean anomaly from perigee);
* ``14 + 4k …`` ring k: its axis (0, 1, 2 for b1, b2, b3), axial inertia J, damping c/Ω
  and c/J.
"""

from __future__ import annotations

import math
from typing import Any, Final

from ggstab.numerics.compiled import kernel

#: Entries of a case's parameter row before those of its rings, and per ring.
FIXED_PARAMETERS: Final = 14
RING_PARAMETERS: Final = 4
#: Newton iterations of Kepler's equation at most (as :mod:`ggstab.core.kepler`).
_KEPLER_ITERATIONS: Final = 50


@kernel
def orbit_factors(mean_anomaly: float, e: float) -> tuple[float, float]:
    """Return ``(a/r, ν̇/n)`` at mean anomaly ``M`` of an orbit of eccentricity ``e > 0``.

    Kepler's equation ``E − e sin E = M`` by Newton's method from Vallado's start
    ``E0 = M ± e`` on M reduced to [−π, π) (Vallado, *Fundamentals of Astrodynamics and
    Applications*, 4th ed., algorithm 2), then ``a/r = 1/(1 − e cos E)`` and
    ``ν̇/n = √(1 − e²) (a/r)²``: :func:`ggstab.core.kepler.orbit_state` for one case.
    """
    turns = math.floor((mean_anomaly + math.pi) / (2.0 * math.pi))
    reduced = mean_anomaly - 2.0 * math.pi * turns
    sign = 1.0 if reduced > 0.0 else (-1.0 if reduced < 0.0 else 0.0)
    eccentric = reduced + e * sign
    for _ in range(_KEPLER_ITERATIONS):
        f = eccentric - e * math.sin(eccentric) - reduced
        step = f / (1.0 - e * math.cos(eccentric))
        eccentric = eccentric - step
        if not abs(step) > 4e-16 * (1.0 + abs(eccentric)):
            break
    big_e = eccentric + 2.0 * math.pi * turns
    a_over_r = 1.0 / (1.0 - e * math.cos(big_e))
    return a_over_r, math.sqrt(1.0 - e * e) * a_over_r * a_over_r


@kernel
def attitude_rhs(t: float, y: Any, p: Any, out: Any) -> None:
    """Write dy/dτ of one spacecraft, state ``y`` ``(7 + n,)``, at orbit-rate time ``t``.

    ``q' = ½ B(q) (ω − (ν̇/n) n̂)`` and
    ``ω' = (I − Σ J a aᵀ)⁻¹ (H × ω + 3 (a/r)³ r̂ × I r̂ + Σ c ρ a)`` with
    ``H = I ω + h b2 + Σ J ρ a``, and each ring's ``ρ' = −(c/J) ρ − a·ω'``; n̂ = o2 and
    r̂ = o3 in body components (columns 2 and 3 of C_BO over |q|²). Schaub and Junkins,
    *Analytical Mechanics of Space Systems*, 4th ed., eqs. 4.34 and 3.104; Hughes,
    *Spacecraft Attitude Dynamics*, ch. 8 (the derivation is in
    :mod:`ggstab.core.motion.equations`).
    """
    q0, q1, q2, q3, w1, w2, w3 = y[0], y[1], y[2], y[3], y[4], y[5], y[6]
    a11, a22, a33, a12, a13, a23 = p[0], p[1], p[2], p[3], p[4], p[5]
    b11, b22, b33, b12, b13, b23 = p[6], p[7], p[8], p[9], p[10], p[11]
    wheel, e = p[12], p[13]
    n_rings = y.shape[0] - 7
    inv_n = 1.0 / (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    n1 = 2.0 * (q1 * q2 + q0 * q3) * inv_n
    n2 = (q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3) * inv_n
    n3 = 2.0 * (q2 * q3 - q0 * q1) * inv_n
    r1 = 2.0 * (q1 * q3 - q0 * q2) * inv_n
    r2 = 2.0 * (q2 * q3 + q0 * q1) * inv_n
    r3 = (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) * inv_n
    h1 = a11 * w1 + a12 * w2 + a13 * w3
    h2 = a12 * w1 + a22 * w2 + a23 * w3
    h3 = a13 * w1 + a23 * w2 + a33 * w3
    if wheel != 0.0:
        h2 = h2 + wheel
    # The rings' momenta and viscous torques, summed per axis in ring order.
    v1 = v2 = v3 = 0.0
    has1 = has2 = has3 = False
    for k in range(n_rings):
        base = 14 + 4 * k
        axis = int(p[base])
        rho = y[7 + k]
        momentum = p[base + 1] * rho
        torque = p[base + 2] * rho
        if axis == 0:
            h1 = h1 + momentum
            v1 = v1 + torque if has1 else torque
            has1 = True
        elif axis == 1:
            h2 = h2 + momentum
            v2 = v2 + torque if has2 else torque
            has2 = True
        else:
            h3 = h3 + momentum
            v3 = v3 + torque if has3 else torque
            has3 = True
    g1 = a11 * r1 + a12 * r2 + a13 * r3
    g2 = a12 * r1 + a22 * r2 + a23 * r3
    g3 = a13 * r1 + a23 * r2 + a33 * r3
    gravity = 3.0
    if e != 0.0:
        a_over_r, rate = orbit_factors(t, e)
        gravity = 3.0 * a_over_r * a_over_r * a_over_r
        n1, n2, n3 = rate * n1, rate * n2, rate * n3
    m1 = h2 * w3 - h3 * w2 + gravity * (r2 * g3 - r3 * g2)
    m2 = h3 * w1 - h1 * w3 + gravity * (r3 * g1 - r1 * g3)
    m3 = h1 * w2 - h2 * w1 + gravity * (r1 * g2 - r2 * g1)
    if has1:
        m1 = m1 + v1
    if has2:
        m2 = m2 + v2
    if has3:
        m3 = m3 + v3
    ps = w1 - n1
    s = w2 - n2
    r = w3 - n3
    dw1 = b11 * m1 + b12 * m2 + b13 * m3
    dw2 = b12 * m1 + b22 * m2 + b23 * m3
    dw3 = b13 * m1 + b23 * m2 + b33 * m3
    out[0] = -0.5 * (q1 * ps + q2 * s + q3 * r)
    out[1] = 0.5 * (q0 * ps - q3 * s + q2 * r)
    out[2] = 0.5 * (q3 * ps + q0 * s - q1 * r)
    out[3] = 0.5 * (q1 * s - q2 * ps + q0 * r)
    out[4] = dw1
    out[5] = dw2
    out[6] = dw3
    for k in range(n_rings):
        base = 14 + 4 * k
        axis = int(p[base])
        dw = dw1 if axis == 0 else (dw2 if axis == 1 else dw3)
        out[7 + k] = -p[base + 3] * y[7 + k] - dw
