"""Nonlinear attitude equations of motion of a batch of rigid spacecraft in circular orbits.

Model (README, Conventions and "Simulation"; Schaub and Junkins, *Analytical Mechanics
of Space Systems*, 4th ed., eqs. 4.34 and 3.104; Hughes, *Spacecraft Attitude
Dynamics*, ch. 8):

* Euler's equations ``I ω' = −ω × I ω + L`` for ω = ω_B/N in body components, with
  the gravity-gradient torque of a point-mass central body
  ``L = 3 μ/R³ · r̂ × (I r̂)``, r̂ = o3 (radial) in body components.
* Kinematics of the Euler parameters q of B relative to the orbit frame O:
  ``q' = ½ B(q) ω_B/O`` with ``ω_B/O = ω_B/N − Ω o2`` (o2 the orbit normal in body
  components); the orbit frame turns at ω_O/N = Ω o2 (circular orbit).

Everything is in orbit-rate units: time τ = Ω t and rates over Ω, so a circular orbit
needs no constants at all (μ/R³ = Ω² becomes 1) and one batch can mix orbits. The
inertia tensor may be in any unit: only I⁻¹ times quantities linear in I appear.

State, component axis first, shape ``(7, B)`` for a batch of B spacecraft:
``(q0, q1, q2, q3, ω1/Ω, ω2/Ω, ω3/Ω)``. Later terms (a wheel's momentum in the
angular momentum, damper states appended to the state, an eccentric orbit's varying
Ω(τ) and μ/r³) enter as added terms of :meth:`AttitudeModel.rhs`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ggstab.core.motion.attitude import dcm_from_quaternion, quaternion_from_euler321
from ggstab.core.types import FloatArray

#: Length of the state vector: 4 Euler parameters and 3 body rates.
STATE_SIZE = 7


def _symmetric_parts(t: FloatArray) -> tuple[FloatArray, ...]:
    # (t11, t22, t33, t12, t13, t23) as contiguous rows: each product below is then a
    # single elementwise numpy call on a batch row.
    return tuple(
        np.ascontiguousarray(t[i, j]) for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))
    )


@dataclass(frozen=True)
class AttitudeModel:
    """Rigid spacecraft in circular orbits, one per batch column.

    Parameters
    ----------
    inertia : ndarray, shape (3, 3, B)
        Symmetric inertia tensor of each spacecraft in its body frame B (any unit).
        Diagonal when B is the principal frame flown on (o1, o2, o3).

    Notes
    -----
    Implements the ``System`` protocol of :mod:`ggstab.simulate.integrate`
    (``rhs`` and ``subset``) without depending on it.
    """

    inertia: FloatArray
    _parts: tuple[FloatArray, ...] = field(init=False, repr=False, compare=False)
    _inverse_parts: tuple[FloatArray, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        inertia = np.asarray(self.inertia, dtype=np.float64)
        if inertia.ndim != 3 or inertia.shape[:2] != (3, 3):
            raise ValueError(f"inertia must have shape (3, 3, B), got {inertia.shape}")
        inverse = np.asarray(
            np.moveaxis(np.linalg.inv(np.moveaxis(inertia, -1, 0)), 0, -1), dtype=np.float64
        )
        object.__setattr__(self, "inertia", inertia)
        object.__setattr__(self, "_parts", _symmetric_parts(inertia))
        object.__setattr__(self, "_inverse_parts", _symmetric_parts(inverse))

    @classmethod
    def from_principal(cls, moments: ArrayLike) -> AttitudeModel:
        """Return the model of bodies given by principal moments ``(..., 3)`` on (o1, o2, o3)."""
        m = np.atleast_2d(np.asarray(moments, dtype=np.float64))
        tensor = np.zeros((3, 3, m.shape[0]))
        for i in range(3):
            tensor[i, i] = m[:, i]
        return cls(tensor)

    @property
    def n_cases(self) -> int:
        """Number of spacecraft in the batch."""
        return int(self.inertia.shape[2])

    def subset(self, index: ArrayLike) -> AttitudeModel:
        """Return the model of the cases at positions ``index`` (in order)."""
        return AttitudeModel(self.inertia[:, :, np.asarray(index)])

    def rhs(self, t: FloatArray, y: FloatArray) -> FloatArray:
        """Return dy/dτ for states ``y`` (shape (7, B)) at orbit-rate times ``t``.

        Parameters
        ----------
        t : ndarray, shape (B,)
            τ = Ω t (unused by the circular orbit; part of the integrator's protocol).
        y : ndarray, shape (7, B)
            ``(q0, q1, q2, q3, ω1/Ω, ω2/Ω, ω3/Ω)``.

        Returns
        -------
        ndarray, shape (7, B)
            ``q' = ½ B(q) (ω − n̂)`` and ``ω' = I⁻¹ (I ω × ω + 3 r̂ × I r̂)``, with
            n̂ = o2 and r̂ = o3 in body components (columns 2 and 3 of C_BO over |q|²).
        """
        q0, q1, q2, q3, w1, w2, w3 = y
        a11, a22, a33, a12, a13, a23 = self._parts
        b11, b22, b33, b12, b13, b23 = self._inverse_parts
        inv_n = 1.0 / (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
        # Orbit normal n̂ and radial r̂ in body components (columns 2 and 3 of C_BO).
        n1 = 2.0 * (q1 * q2 + q0 * q3) * inv_n
        n2 = (q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3) * inv_n
        n3 = 2.0 * (q2 * q3 - q0 * q1) * inv_n
        r1 = 2.0 * (q1 * q3 - q0 * q2) * inv_n
        r2 = 2.0 * (q2 * q3 + q0 * q1) * inv_n
        r3 = (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) * inv_n
        # Angular momentum H = I ω and I r̂.
        h1 = a11 * w1 + a12 * w2 + a13 * w3
        h2 = a12 * w1 + a22 * w2 + a23 * w3
        h3 = a13 * w1 + a23 * w2 + a33 * w3
        g1 = a11 * r1 + a12 * r2 + a13 * r3
        g2 = a12 * r1 + a22 * r2 + a23 * r3
        g3 = a13 * r1 + a23 * r2 + a33 * r3
        # Torque-free gyroscopic term H × ω plus the gravity gradient 3 r̂ × I r̂.
        m1 = h2 * w3 - h3 * w2 + 3.0 * (r2 * g3 - r3 * g2)
        m2 = h3 * w1 - h1 * w3 + 3.0 * (r3 * g1 - r1 * g3)
        m3 = h1 * w2 - h2 * w1 + 3.0 * (r1 * g2 - r2 * g1)
        # Rate relative to the orbit frame: ω_B/O = ω_B/N − n̂ (Ω = 1).
        p = w1 - n1
        s = w2 - n2
        r = w3 - n3
        return np.stack(
            [
                -0.5 * (q1 * p + q2 * s + q3 * r),
                0.5 * (q0 * p - q3 * s + q2 * r),
                0.5 * (q3 * p + q0 * s - q1 * r),
                0.5 * (q1 * s - q2 * p + q0 * r),
                b11 * m1 + b12 * m2 + b13 * m3,
                b12 * m1 + b22 * m2 + b23 * m3,
                b13 * m1 + b23 * m2 + b33 * m3,
            ]
        )


def initial_state(angles: ArrayLike, rates_bo: ArrayLike) -> FloatArray:
    """Return states ``(7, B)`` for 3-2-1 angles and body rates relative to O.

    Parameters
    ----------
    angles : array_like, shape (3, B)
        (yaw, pitch, roll) of B relative to O (rad), from the equilibrium B = O.
    rates_bo : array_like, shape (3, B)
        ω_B/O in body components, over Ω.

    Returns
    -------
    ndarray, shape (7, B)
        Unit quaternion and ``ω_B/N / Ω = ω_B/O / Ω + n̂`` (n̂ = o2 in body components).
    """
    yaw, pitch, roll = np.asarray(angles, dtype=np.float64)
    q = quaternion_from_euler321(yaw, pitch, roll)
    normal = dcm_from_quaternion(q)[:, 1]
    return np.concatenate([q, np.asarray(rates_bo, dtype=np.float64) + normal])


def relative_rates(y: FloatArray, dcm: FloatArray | None = None) -> FloatArray:
    """Return ω_B/O / Ω (shape (3, ...)) from states ``(7, ...)``: ω_B/N / Ω − n̂.

    ``dcm`` is ``C_BO`` of the same states, when the caller has it already.
    """
    y = np.asarray(y, dtype=np.float64)
    c = dcm_from_quaternion(y[:4]) if dcm is None else dcm
    return np.asarray(y[4:7] - c[:, 1])


def jacobi_integral(
    inertia: FloatArray, y: FloatArray, dcm: FloatArray | None = None
) -> FloatArray:
    """Return the Jacobi integral of states ``y`` (shape (7, ...)), in units of Ω² I.

    ``E = ½ ω_BOᵀ I ω_BO − ½ n̂ᵀ I n̂ + (3/2) r̂ᵀ I r̂`` (n̂ orbit normal, r̂ radial, both in
    body components; ω_B/O the rate relative to the orbit frame, over Ω). It is
    T₂ − T₀ + V of the Lagrangian in the rotating orbit frame, conserved by the exact
    circular-orbit rigid-body motion (Hughes, *Spacecraft Attitude Dynamics*, §9.3), so
    its drift measures the integration error.

    Parameters
    ----------
    inertia : ndarray, shape (3, 3) or (3, 3, B)
        The tensor of the model (body frame).
    y : ndarray, shape (7, ...)
        States; a trailing batch axis must match the tensor's.
    dcm : ndarray, shape (3, 3, ...), optional
        ``C_BO`` of the same states, when the caller has it already.
    """
    y = np.asarray(y, dtype=np.float64)
    c = dcm_from_quaternion(y[:4]) if dcm is None else dcm
    normal, radial = c[:, 1], c[:, 2]
    w = y[4:7] - normal
    tensor = np.asarray(inertia, dtype=np.float64)

    def quadratic(v: FloatArray) -> FloatArray:
        # Term by term in a fixed order: a case's value must not depend on its batch.
        out = np.zeros(v.shape[1:])
        for i in range(3):
            for j in range(3):
                out += v[i] * tensor[i, j] * v[j]
        return out

    return np.asarray(0.5 * quadratic(w) - 0.5 * quadratic(normal) + 1.5 * quadratic(radial))
