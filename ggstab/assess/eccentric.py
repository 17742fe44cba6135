"""What ``check`` says about a spacecraft in an eccentric orbit (e > 0).

The circular-orbit analysis (:mod:`ggstab.assess.analysis`) stays as it is; in an
eccentric orbit the verdict is the Floquet one of :mod:`ggstab.core.eccentric`:
pitch about its forced periodic libration, and linear roll–yaw with periodic
coefficients, each over one orbit (monodromy). Time is in units of the mean motion
n = sqrt(mu / a^3), which replaces the circular orbit rate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ggstab.core.eccentric import (
    forced_amplitude_first_order,
    linear_pitch,
    periodic_pitch,
    roll_yaw_floquet,
    steps_for,
)
from ggstab.core.eccentric.pitch import TRACE_TOL
from ggstab.core.eccentric.roll_yaw import MULTIPLIER_TOL

#: Steps per orbit of the single-case integrations: twice a chart's, since one
#: case costs nothing (traces then agree with a converged reference to ~1e-10).
CHECK_STEPS_FACTOR = 2
#: Near the pitch resonance k_P = 1/3 (pitch frequency equal to the orbit rate) and
#: a first-order libration above this many degrees, the report says "resonance".
RESONANCE_AMPLITUDE_DEG = 10.0
#: ... when k_P is within this of 1/3 (farther, a large first-order amplitude comes
#: from a large e, not from the resonance denominator).
RESONANCE_WINDOW = 1.0 / 6.0

#: Failure-mode identifiers of the eccentric verdict.
PITCH_PERIODIC = "pitch-periodic"
PITCH_NO_PERIODIC = "pitch-no-periodic-solution"
ROLL_YAW_FLOQUET = "roll-yaw-floquet"


@dataclass(frozen=True)
class EccentricVerdict:
    """Floquet results of one spacecraft in an eccentric orbit.

    Attributes
    ----------
    eccentricity : float
    pitch_forced_amplitude_deg : float
        First-order forced libration 2e/|3k_P − 1| (deg); ``inf`` at k_P = 1/3.
    pitch_periodic_amplitude_deg : float or None
        Amplitude of the forced 2π-periodic libration found by shooting (deg), or
        None when it was not found or not unique.
    pitch_linear_trace, pitch_linear_stable : float, bool
        Monodromy trace and verdict of the linear pitch equation about θ = 0.
    pitch_periodic_trace, pitch_periodic_stable : float or None, bool or None
        The same for the variational equation about the periodic libration (None
        when not found or not unique).
    periodic_found, periodic_unique : bool
        Whether the shooting converged, and whether its starts agreed.
    roll_yaw_multipliers : ndarray of complex, shape (4,)
        Floquet multipliers of linear roll–yaw over one orbit.
    roll_yaw_max_multiplier_abs : float
    roll_yaw_stable : bool
    resonance : bool
        k_P is near the pitch resonance 1/3 with a large first-order libration.
    pitch_periodic_rate0 : float or None
        θ'(0) = dθ/dν of the periodic libration at perigee, where θ(0) = 0 (rad per
        rad of true anomaly), or None when it was not found or not unique: the start
        ``simulate`` takes the deviation from.
    """

    eccentricity: float
    pitch_forced_amplitude_deg: float
    pitch_periodic_amplitude_deg: float | None
    pitch_linear_trace: float
    pitch_linear_stable: bool
    pitch_periodic_trace: float | None
    pitch_periodic_stable: bool | None
    periodic_found: bool
    periodic_unique: bool
    roll_yaw_multipliers: np.ndarray
    roll_yaw_max_multiplier_abs: float
    roll_yaw_stable: bool
    resonance: bool
    pitch_periodic_rate0: float | None = None

    @property
    def growth_over_omega(self) -> float:
        """Largest Floquet exponent over the mean motion: ln |μ| / 2π, 0 when stable.

        μ is the largest multiplier of pitch about its periodic libration
        (``(|tr| + √(tr² − 4)) / 2`` beyond the band edge) and of roll–yaw; one orbit
        is 2π in τ = n t, so a departure grows as e^(growth · n t). 0 where the
        libration is not found (no exponent is known).
        """
        largest = max(self.roll_yaw_max_multiplier_abs, 1.0)
        tr = self.pitch_periodic_trace
        if tr is not None and abs(tr) > 2.0:
            largest = max(largest, 0.5 * (abs(tr) + math.sqrt(tr * tr - 4.0)))
        return 0.0 if self.stable else math.log(largest) / (2.0 * math.pi)

    @property
    def critical(self) -> bool:
        """Not stable, but only at a band edge: no Floquet multiplier beyond |μ| = 1.

        |trace| = 2 for pitch (a Jordan block: a departure drifts linearly), or
        roll–yaw's largest |μ| = 1 with a double multiplier. Not stable, as equality is
        on the circular boundaries, but nothing grows exponentially either.
        """
        tr = self.pitch_periodic_trace
        if self.stable or tr is None:
            return False
        pitch = bool(self.pitch_periodic_stable) or abs(abs(tr) - 2.0) <= TRACE_TOL
        ry = self.roll_yaw_stable or abs(self.roll_yaw_max_multiplier_abs - 1.0) <= MULTIPLIER_TOL
        return pitch and ry

    @property
    def stable(self) -> bool:
        """Pitch stable about a unique periodic libration, and roll–yaw stable."""
        return bool(self.pitch_periodic_stable) and self.roll_yaw_stable

    @property
    def failure_modes(self) -> tuple[str, ...]:
        """What fails: the periodic pitch verdict (or its absence), roll–yaw."""
        out = []
        if self.pitch_periodic_stable is None:
            out.append(PITCH_NO_PERIODIC)
        elif not self.pitch_periodic_stable:
            out.append(PITCH_PERIODIC)
        if not self.roll_yaw_stable:
            out.append(ROLL_YAW_FLOQUET)
        return tuple(out)

    def explanation(self) -> str:
        """Return a sentence or two on the eccentric-orbit verdict."""
        e = self.eccentricity
        parts = []
        if self.resonance:
            parts.append(
                "Pitch resonance: k_P is near 1/3, where the pitch frequency equals the "
                "orbit rate, and the orbit's eccentricity drives the libration at resonance "
                f"(first-order amplitude {_deg(self.pitch_forced_amplitude_deg)})."
            )
        if not self.periodic_found:
            parts.append(
                "No forced periodic pitch libration continuing the circular-orbit "
                "equilibrium was found: the pitch motion is not a small periodic libration."
            )
        elif not self.periodic_unique:
            parts.append(
                "The forced periodic pitch libration is not unique (the shooting reached "
                "different solutions from different starts): no verdict is given for it."
            )
        else:
            assert self.pitch_periodic_amplitude_deg is not None
            tr = self.pitch_periodic_trace
            edge = tr is not None and abs(abs(tr) - 2.0) <= TRACE_TOL
            verdict = (
                "stable"
                if self.pitch_periodic_stable
                else "critical (a band edge, |trace| = 2: a departure drifts, not stable)"
                if edge
                else "unstable (parametric)"
            )
            parts.append(
                f"In an orbit of eccentricity {e:g} pitch librates with amplitude "
                f"{self.pitch_periodic_amplitude_deg:.3g}° (periodic solution; first order "
                f"{_deg(self.pitch_forced_amplitude_deg)}); about it pitch is {verdict}, "
                f"monodromy trace {self.pitch_periodic_trace:.6g}."
            )
        ry = "stable" if self.roll_yaw_stable else "unstable"
        parts.append(
            f"Roll–yaw is {ry} over one orbit (largest |Floquet multiplier| "
            f"{self.roll_yaw_max_multiplier_abs:.6g})."
        )
        return " ".join(parts)


def _deg(value: float) -> str:
    return "unbounded" if not math.isfinite(value) else f"{value:.3g}°"


def eccentric_verdict(k_R: float, k_Y: float, k_P: float, e: float) -> EccentricVerdict:
    """Return the Floquet verdict of one configured attitude in an eccentric orbit.

    Parameters
    ----------
    k_R, k_Y, k_P : float
        Inertia ratios of the configured attitude.
    e : float
        Eccentricity, in (0, MAX_ECCENTRICITY].

    Returns
    -------
    EccentricVerdict
    """
    steps = CHECK_STEPS_FACTOR * steps_for(e)
    lin = linear_pitch(k_P, e, steps)
    per = periodic_pitch(k_P, e, steps)
    ry = roll_yaw_floquet(k_R, k_Y, e, steps)
    first = float(np.degrees(forced_amplitude_first_order(k_P, e)))
    found, unique = bool(per.found), bool(per.unique)
    known = found and unique
    return EccentricVerdict(
        eccentricity=e,
        pitch_forced_amplitude_deg=first,
        pitch_periodic_amplitude_deg=float(np.degrees(per.amplitude_rad)) if known else None,
        pitch_linear_trace=float(lin.trace),
        pitch_linear_stable=bool(lin.stable),
        pitch_periodic_trace=float(per.trace) if known else None,
        pitch_periodic_stable=bool(per.stable) if known else None,
        periodic_found=found,
        periodic_unique=unique,
        roll_yaw_multipliers=np.asarray(ry.multipliers),
        roll_yaw_max_multiplier_abs=float(ry.max_abs),
        roll_yaw_stable=bool(ry.stable),
        resonance=abs(k_P - 1.0 / 3.0) < RESONANCE_WINDOW and first > RESONANCE_AMPLITUDE_DEG,
        pitch_periodic_rate0=float(per.rate0) if known else None,
    )
