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
from numpy.typing import ArrayLike, NDArray

from ggstab.core.eccentric import (
    forced_amplitude_first_order,
    linear_pitch,
    periodic_pitch,
    roll_yaw_floquet,
    steps_for,
)
from ggstab.core.eccentric.pitch import TRACE_TOL
from ggstab.core.eccentric.roll_yaw import MULTIPLIER_TOL
from ggstab.core.types import BoolArray, FloatArray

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


@dataclass(frozen=True)
class EccentricColumns:
    """The Floquet verdicts of N cases, as columns (the fields of :class:`EccentricVerdict`).

    Rows not assessed (a circular orbit, or not a body) hold NaN and False.
    """

    eccentricity: FloatArray
    pitch_forced_amplitude_deg: FloatArray
    pitch_periodic_amplitude_deg: FloatArray
    pitch_linear_trace: FloatArray
    pitch_linear_stable: BoolArray
    pitch_periodic_trace: FloatArray
    pitch_periodic_stable: BoolArray
    periodic_found: BoolArray
    periodic_unique: BoolArray
    roll_yaw_multipliers: np.ndarray
    roll_yaw_max_multiplier_abs: FloatArray
    roll_yaw_stable: BoolArray
    resonance: BoolArray
    pitch_periodic_rate0: FloatArray
    assessed: BoolArray

    @property
    def known(self) -> BoolArray:
        """The periodic libration was found and is unique."""
        return np.asarray(self.periodic_found & self.periodic_unique, dtype=np.bool_)

    @property
    def stable(self) -> BoolArray:
        """Pitch stable about a unique periodic libration, and roll–yaw stable."""
        return np.asarray(
            self.assessed & self.known & self.pitch_periodic_stable & self.roll_yaw_stable,
            dtype=np.bool_,
        )

    @property
    def critical(self) -> BoolArray:
        """Not stable, but only at a band edge (:attr:`EccentricVerdict.critical`)."""
        tr = self.pitch_periodic_trace
        with np.errstate(invalid="ignore"):
            pitch = self.pitch_periodic_stable | (np.abs(np.abs(tr) - 2.0) <= TRACE_TOL)
            ry = self.roll_yaw_stable | (
                np.abs(self.roll_yaw_max_multiplier_abs - 1.0) <= MULTIPLIER_TOL
            )
        return np.asarray(~self.stable & self.known & pitch & ry, dtype=np.bool_)

    @property
    def growth_over_omega(self) -> FloatArray:
        """Largest Floquet exponent over n (:attr:`EccentricVerdict.growth_over_omega`)."""
        largest = np.maximum(self.roll_yaw_max_multiplier_abs, 1.0)
        tr = np.where(self.known, self.pitch_periodic_trace, 0.0)
        with np.errstate(invalid="ignore"):
            beyond = np.abs(tr) > 2.0
            pitch = 0.5 * (np.abs(tr) + np.sqrt(np.where(beyond, tr * tr - 4.0, 0.0)))
            largest = np.where(beyond, np.maximum(largest, pitch), largest)
            growth = np.log(largest) / (2.0 * math.pi)
        growth = np.where(self.stable, 0.0, growth)
        return np.asarray(np.where(self.assessed, growth, np.nan), dtype=np.float64)

    def row(self, i: int) -> EccentricVerdict:
        """Return case ``i``'s verdict."""
        known = bool(self.known[i])
        return EccentricVerdict(
            eccentricity=float(self.eccentricity[i]),
            pitch_forced_amplitude_deg=float(self.pitch_forced_amplitude_deg[i]),
            pitch_periodic_amplitude_deg=(
                float(self.pitch_periodic_amplitude_deg[i]) if known else None
            ),
            pitch_linear_trace=float(self.pitch_linear_trace[i]),
            pitch_linear_stable=bool(self.pitch_linear_stable[i]),
            pitch_periodic_trace=float(self.pitch_periodic_trace[i]) if known else None,
            pitch_periodic_stable=bool(self.pitch_periodic_stable[i]) if known else None,
            periodic_found=bool(self.periodic_found[i]),
            periodic_unique=bool(self.periodic_unique[i]),
            roll_yaw_multipliers=np.asarray(self.roll_yaw_multipliers[i]),
            roll_yaw_max_multiplier_abs=float(self.roll_yaw_max_multiplier_abs[i]),
            roll_yaw_stable=bool(self.roll_yaw_stable[i]),
            resonance=bool(self.resonance[i]),
            pitch_periodic_rate0=float(self.pitch_periodic_rate0[i]) if known else None,
        )


def check_steps(e: ArrayLike) -> NDArray[np.int64]:
    """Return each case's RK4 steps per orbit: :data:`CHECK_STEPS_FACTOR` times a chart's."""
    x = np.asarray(e, dtype=np.float64).reshape(-1)
    return np.array([CHECK_STEPS_FACTOR * steps_for(float(v)) for v in x], dtype=np.int64)


def eccentric_columns(
    k_R: ArrayLike, k_Y: ArrayLike, k_P: ArrayLike, e: ArrayLike, where: ArrayLike
) -> EccentricColumns:
    """Return the Floquet verdicts of the cases ``where`` is True, batched.

    Each case is integrated with its own step count (:func:`check_steps`); cases of
    one step count are one batch. Every operation is elementwise over the batch, so a
    case's verdict does not depend on the cases beside it.

    Parameters
    ----------
    k_R, k_Y, k_P : array_like, shape (N,)
        Inertia ratios of the configured attitudes.
    e : array_like, shape (N,)
        Eccentricities (in (0, MAX_ECCENTRICITY] where assessed).
    where : array_like of bool, shape (N,)
        The cases to assess.

    Returns
    -------
    EccentricColumns
    """
    kr, ky, kp, ecc = (np.asarray(x, dtype=np.float64).reshape(-1) for x in (k_R, k_Y, k_P, e))
    run = np.asarray(where, dtype=bool).reshape(-1)
    n = kr.size
    nan = np.full(n, np.nan)
    cols: dict[str, np.ndarray] = {
        "pitch_forced_amplitude_deg": nan.copy(),
        "pitch_periodic_amplitude_deg": nan.copy(),
        "pitch_linear_trace": nan.copy(),
        "pitch_linear_stable": np.zeros(n, dtype=bool),
        "pitch_periodic_trace": nan.copy(),
        "pitch_periodic_stable": np.zeros(n, dtype=bool),
        "periodic_found": np.zeros(n, dtype=bool),
        "periodic_unique": np.zeros(n, dtype=bool),
        "roll_yaw_multipliers": np.full((n, 4), np.nan + 0j),
        "roll_yaw_max_multiplier_abs": nan.copy(),
        "roll_yaw_stable": np.zeros(n, dtype=bool),
        "resonance": np.zeros(n, dtype=bool),
        "pitch_periodic_rate0": nan.copy(),
    }
    todo = np.flatnonzero(run)
    steps = check_steps(ecc[todo]) if todo.size else np.zeros(0, dtype=np.int64)
    for count in np.unique(steps):
        idx = todo[steps == count]
        k, y, p, x = kr[idx], ky[idx], kp[idx], ecc[idx]
        lin = linear_pitch(p, x, int(count))
        per = periodic_pitch(p, x, int(count))
        ry = roll_yaw_floquet(k, y, x, int(count))
        first = np.degrees(forced_amplitude_first_order(p, x))
        known = per.found & per.unique
        cols["pitch_forced_amplitude_deg"][idx] = first
        cols["pitch_periodic_amplitude_deg"][idx] = np.where(
            known, np.degrees(per.amplitude_rad), np.nan
        )
        cols["pitch_linear_trace"][idx] = lin.trace
        cols["pitch_linear_stable"][idx] = lin.stable
        cols["pitch_periodic_trace"][idx] = np.where(known, per.trace, np.nan)
        cols["pitch_periodic_stable"][idx] = known & per.stable
        cols["periodic_found"][idx] = per.found
        cols["periodic_unique"][idx] = per.unique
        cols["roll_yaw_multipliers"][idx] = ry.multipliers
        cols["roll_yaw_max_multiplier_abs"][idx] = ry.max_abs
        cols["roll_yaw_stable"][idx] = ry.stable
        cols["resonance"][idx] = (np.abs(p - 1.0 / 3.0) < RESONANCE_WINDOW) & (
            first > RESONANCE_AMPLITUDE_DEG
        )
        cols["pitch_periodic_rate0"][idx] = np.where(known, per.rate0, np.nan)
    return EccentricColumns(eccentricity=np.where(run, ecc, np.nan), assessed=run, **cols)


def eccentric_verdict(k_R: float, k_Y: float, k_P: float, e: float) -> EccentricVerdict:
    """Return the Floquet verdict of one configured attitude in an eccentric orbit.

    The batch of one of :func:`eccentric_columns`.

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
    return eccentric_columns([k_R], [k_Y], [k_P], [e], [True]).row(0)
