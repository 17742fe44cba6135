"""ONE builder of simulation inputs, for ``simulate`` and for sweeps with ``[simulation]``.

From an assessed batch (:func:`ggstab.assess.cases.assess`) and each case's start,
:func:`simulation_inputs` builds what :func:`~ggstab.simulate.batch.simulate_batch`
takes: the principal moments and ratios as flown, the linear verdict (the
assessment's, so ``simulate`` judges a motion against the verdict ``check`` gives),
the start relative to the equilibrium (in an elliptic orbit, to the forced pitch
libration), the wheel and the rings over Ω, and the elliptic terms.

The start limits are one vectorized rule, :func:`start_defects`: a start that is not a
problem simulate takes (non-finite angles, a rate, a wheel nutation or a ring
relaxation above :data:`MAX_RATE_OVER_OMEGA`) is refused by ``simulate`` with a
message built from its code, and left unsimulated by a sweep. Any attitude is a start:
up to 180° from upright (an inverted start librates about the inverted equilibrium),
|pitch| = 90° included (the quaternion the state carries is not singular there).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ggstab.assess.cases import Assessment, CaseBatch
from ggstab.core.gyrostat.verdict import ring_rate_over_omega
from ggstab.core.motion.equations import RingDampers
from ggstab.core.rigid.regions import Region
from ggstab.core.types import BoolArray, FloatArray

#: Largest initial rate relative to the orbit frame (over Ω): about 120°/s in low orbit,
#: far beyond deployment tip-off rates (a few °/s, i.e. 30 to 100 Ω). The integrator's
#: steps grow with the rate, and the step estimate (:mod:`ggstab.simulate.budget`)
#: refuses a run that would take too many; this bound only keeps a spin of thousands
#: of turns per orbit from being taken for an attitude problem. The same bound holds
#: for a wheel's nutation and a ring's relaxation.
MAX_RATE_OVER_OMEGA = 2000.0


class StartDefect(IntEnum):
    """Why a start is not a libration problem simulate takes (0: it is)."""

    NONE = 0
    #: The start angles are not finite numbers.
    ANGLE = 1
    #: The initial rate exceeds :data:`MAX_RATE_OVER_OMEGA` times Ω.
    RATE = 2
    #: The wheel makes the body nutate faster than that.
    NUTATION = 3
    #: A ring relaxes faster than that.
    RING = 4


def nutation_over_omega(wheel_over_omega: ArrayLike, moments: ArrayLike) -> FloatArray:
    """Return a wheel's nutation rate over Ω, about ``|h| / sqrt(I1 I3)``.

    ``moments`` has the principal moments (I1, I2, I3) on its first axis.
    """
    m = np.asarray(moments, dtype=np.float64)
    h = np.abs(np.asarray(wheel_over_omega, dtype=np.float64))
    return np.asarray(h / np.sqrt(m[0] * m[2]), dtype=np.float64)


def start_defects(
    angles_rad: FloatArray,
    rates_over_omega: FloatArray,
    wheel_over_omega: FloatArray | float = 0.0,
    moments: FloatArray | None = None,
    ring_rates: FloatArray | None = None,
) -> NDArray[np.int8]:
    """Return each start's first :class:`StartDefect`, vectorized over cases.

    Parameters
    ----------
    angles_rad, rates_over_omega : ndarray, shape (3, B)
        Initial (yaw, pitch, roll) and ω_B/O over Ω.
    wheel_over_omega : ndarray, shape (B,) or float
        h/Ω (unit of the moments).
    moments : ndarray, shape (B, 3), optional
        Principal moments on (o1, o2, o3); needed with a wheel.
    ring_rates : ndarray, shape (n, B), optional
        Each ring's relaxation rate c/(J Ω) (:func:`ring_rate_over_omega`).

    Returns
    -------
    ndarray of int8, shape (B,)
    """
    angles = np.asarray(angles_rad, dtype=np.float64)
    n = angles.shape[-1]
    code = np.zeros(n, dtype=np.int8)
    with np.errstate(invalid="ignore", divide="ignore"):
        angle_ok = np.all(np.isfinite(angles), axis=0)
        speed = np.sqrt(np.sum(np.square(rates_over_omega), axis=0))
        rate_ok = speed <= MAX_RATE_OVER_OMEGA
        h = np.asarray(wheel_over_omega, dtype=np.float64)
        nutation_ok = np.ones(n, dtype=bool)
        if moments is not None and np.any(h != 0.0):
            nutation_ok = nutation_over_omega(h, np.asarray(moments).T) <= MAX_RATE_OVER_OMEGA
        ring_ok = np.ones(n, dtype=bool)
        if ring_rates is not None and np.size(ring_rates):
            ring_ok = np.all(np.asarray(ring_rates) <= MAX_RATE_OVER_OMEGA, axis=0)
    for defect, ok in (
        (StartDefect.RING, ring_ok),
        (StartDefect.NUTATION, nutation_ok),
        (StartDefect.RATE, rate_ok),
        (StartDefect.ANGLE, angle_ok),
    ):  # the last assigned is the first defect
        code[~np.asarray(ok, dtype=bool)] = defect
    return code


@dataclass(frozen=True)
class SimulationInputs:
    """What :func:`~ggstab.simulate.batch.simulate_batch` takes for B cases.

    Attributes
    ----------
    moments : ndarray, shape (B, 3)
        Principal moments on (o1, o2, o3) as flown.
    ratios : tuple of ndarray
        ``(k_R, k_Y, k_P)``.
    critical : ndarray of bool
        Linear theory is critical (the rigid region).
    linear_stable : ndarray of bool
        The assessment's verdict of each case (wheel, rings, orbit included).
    angles_rad, rates_over_omega : ndarray, shape (3, B)
        The start; the rates relative to O over Ω, the forced libration's pitch rate
        at perigee included in an elliptic orbit.
    wheel_over_omega : ndarray, shape (B,), or None
        h/Ω, None for a batch without a wheel.
    dampers : RingDampers or None
        On the flight axes, c over Ω.
    eccentricity, forced_amplitude_rad, forced_pitch_rate : ndarray or None
        The elliptic terms (None for circular orbits only).
    defects : ndarray of int8, shape (B,)
        :func:`start_defects` of each start.
    """

    moments: FloatArray
    ratios: tuple[FloatArray, FloatArray, FloatArray]
    critical: BoolArray
    linear_stable: BoolArray
    angles_rad: FloatArray
    rates_over_omega: FloatArray
    wheel_over_omega: FloatArray | None
    dampers: RingDampers | None
    eccentricity: FloatArray | None
    forced_amplitude_rad: FloatArray | None
    forced_pitch_rate: FloatArray | None
    defects: NDArray[np.int8]

    @property
    def n(self) -> int:
        """Number of cases."""
        return int(self.moments.shape[0])

    @property
    def gyrostat(self) -> bool:
        """A wheel or rings are simulated."""
        return self.wheel_over_omega is not None or self.dampers is not None

    def take(self, index: ArrayLike) -> SimulationInputs:
        """Return the inputs of the cases at positions ``index``."""
        i = np.asarray(index)

        def pick(x: FloatArray | None) -> FloatArray | None:
            return None if x is None else np.asarray(x)[i]

        return SimulationInputs(
            moments=self.moments[i],
            ratios=(self.ratios[0][i], self.ratios[1][i], self.ratios[2][i]),
            critical=self.critical[i],
            linear_stable=self.linear_stable[i],
            angles_rad=self.angles_rad[:, i],
            rates_over_omega=self.rates_over_omega[:, i],
            wheel_over_omega=pick(self.wheel_over_omega),
            dampers=None if self.dampers is None else self.dampers.subset(i),
            eccentricity=pick(self.eccentricity),
            forced_amplitude_rad=pick(self.forced_amplitude_rad),
            forced_pitch_rate=pick(self.forced_pitch_rate),
            defects=self.defects[i],
        )

    def batch_arguments(self) -> dict[str, Any]:
        """Return the keyword arguments of :func:`~ggstab.simulate.batch.simulate_batch`."""
        out: dict[str, Any] = {
            "moments": self.moments,
            "ratios": self.ratios,
            "critical": self.critical,
            "angles_rad": self.angles_rad,
            "rates_over_omega": self.rates_over_omega,
            "wheel_over_omega": self.wheel_over_omega,
            "dampers": self.dampers,
        }
        if self.gyrostat:
            out["linear_stable"] = self.linear_stable
        if self.eccentricity is not None:
            out["eccentricity"] = self.eccentricity
            out["forced_amplitude_rad"] = self.forced_amplitude_rad
            out["forced_pitch_rate"] = self.forced_pitch_rate
        return out


def simulation_inputs(
    batch: CaseBatch,
    assessment: Assessment,
    rows: ArrayLike,
    angles_rad: FloatArray,
    rates_rad_s: FloatArray,
    *,
    gyrostat: bool | None = None,
) -> SimulationInputs:
    """Build the simulation inputs of the cases ``rows`` of an assessed batch.

    Parameters
    ----------
    batch : CaseBatch
    assessment : Assessment
        ``assess(batch)``.
    rows : array_like of int, shape (B,)
        The cases to simulate (valid ones).
    angles_rad, rates_rad_s : ndarray, shape (3, B)
        Each case's start: 3-2-1 angles (yaw, pitch, roll) from the equilibrium and
        ω_B/O (rad/s; zero without an orbit).
    gyrostat : bool, optional
        Simulate the wheel and rings (default: where the batch has a wheel momentum or
        rings).

    Returns
    -------
    SimulationInputs
    """
    run = np.asarray(rows, dtype=np.intp).reshape(-1)
    a = assessment
    omega = None if a.omega_rad_s is None else np.asarray(batch.omega_rad_s)[run]
    rates = np.array(rates_rad_s, dtype=np.float64)
    if omega is not None:
        rates = rates / omega
    moments = a.moments[run]
    n_rings = len(batch.ring_axes)
    if gyrostat is None:
        gyrostat = bool(n_rings) or bool(np.any(batch.wheel_N_m_s[run] != 0.0))
    wheel = dampers = None
    ring_rates = None
    if gyrostat:
        per_omega = np.zeros(run.size) if omega is None else 1.0 / omega
        wheel = batch.wheel_N_m_s[run] * per_omega
        if n_rings:
            j = np.asarray(batch.ring_inertia_kg_m2)[:, run]
            c = np.asarray(batch.ring_damping_N_m_s)[:, run] * per_omega
            dampers = RingDampers(np.array(batch.flight_ring_axes), j, c)
            ring_rates = ring_rate_over_omega(c, j)
    defects = start_defects(
        angles_rad, rates, 0.0 if wheel is None else wheel, moments, ring_rates
    )
    eccentricity = amplitude = forced = None
    e = np.asarray(batch.eccentricity, dtype=np.float64)[run]
    if np.any(e > 0.0) and a.eccentric is not None:
        from ggstab.core.kepler import orbit_state

        ecc = a.eccentric
        known = ecc.known[run] & (e > 0.0)
        perigee_rate = np.asarray(orbit_state(np.zeros(run.size), e)[2], dtype=np.float64)
        eccentricity = e
        amplitude = np.where(known, np.radians(ecc.pitch_periodic_amplitude_deg[run]), 0.0)
        forced = np.where(known, ecc.pitch_periodic_rate0[run] * perigee_rate, 0.0)
        rates = rates.copy()
        rates[1] = rates[1] + forced
    return SimulationInputs(
        moments=moments,
        ratios=(a.k_R[run], a.k_Y[run], a.k_P[run]),
        critical=a.region[run] == Region.CRITICAL,
        linear_stable=a.stable[run],
        angles_rad=np.asarray(angles_rad, dtype=np.float64),
        rates_over_omega=rates,
        wheel_over_omega=wheel,
        dampers=dampers,
        eccentricity=eccentricity,
        forced_amplitude_rad=amplitude,
        forced_pitch_rate=forced,
        defects=defects,
    )
