"""How densely ``simulate`` samples a run: the fastest linear mode sets the default.

A mode of frequency ω = f Ω has f periods per orbit. Sampled at s per orbit it gets
s / f samples per period: below 2 (the Nyquist rate) it aliases to a slower tone,
and a little above it its peaks and shape are lost (a sine sampled n times a period
shows its peak within 1 − cos(π / n): 5 % at n = 10, 1.2 % at n = 20). One rule,
:func:`needed_samples_per_orbit`: a run resolves a mode with at least
:data:`SAMPLES_PER_PERIOD` samples per period (ten times the Nyquist rate).

The default (:func:`default_samples_per_orbit`) is that for the fastest mode of the
linear system as simulated (:func:`~ggstab.core.gyrostat.modes.system_modes`: wheel
and rings included), and never fewer than :data:`FLOOR_SAMPLES_PER_ORBIT`, the
previous fixed default: a rigid body's modes are slower than about 2.3 Ω, so its runs
are sampled as before. A pitch wheel's nutation is about h / √(I1 I3) (Hughes,
*Spacecraft Attitude Dynamics*, Wiley 1986, ch. 9): DeBra–Delp's body with h/Ω =
2340 kg m² nutates at 18.7 Ω and is sampled at 375 per orbit, where the old 100 gave
5.3 samples per period. The default is capped so that one run keeps within the sample
limit (then :attr:`Sampling.capped`, and the command warns); numbers the user gave are
never changed, only warned about (:func:`sampling_warning`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ggstab.core.gyrostat.modes import MODE_NAMES, system_modes
from ggstab.core.motion.equations import RingDampers

#: Samples per period of the fastest mode a run resolves it with (Nyquist is 2).
SAMPLES_PER_PERIOD = 20
#: The default never samples fewer per orbit (the fixed default before modes chose it).
FLOOR_SAMPLES_PER_ORBIT = 100

#: The name of the "mode" a fast start rate sets: a tip-off spin of ω turns the body
#: ω/Ω times per orbit radian, and the samples must follow it as they follow a mode.
START_RATE = "start rate"

_READABLE = {"pitch": "pitch", "roll-yaw-1": "roll–yaw", "roll-yaw-2": "roll–yaw", "ring": "ring"}


@dataclass(frozen=True)
class FastestMode:
    """The fastest oscillating mode of a linear system: its name and frequency over Ω.

    ``name`` is "pitch", "roll–yaw" (with a pitch wheel: "the wheel's nutation" is said
    beside it) or "ring"; ``frequency_over_omega`` is 0 for a system at rest (no
    oscillating mode, e.g. a torque-free sphere).
    """

    name: str
    frequency_over_omega: float
    wheel: bool = False

    @property
    def label(self) -> str:
        """The mode in words, e.g. "roll–yaw mode (the wheel's nutation) at 18.7 Ω"."""
        if self.name == START_RATE:
            return f"start's rotation at {self.frequency_over_omega:.3g} Ω"
        nutation = " (the wheel's nutation)" if self.wheel and self.name == "roll–yaw" else ""
        return f"{self.name} mode{nutation} at {self.frequency_over_omega:.3g} Ω"


def fastest_mode(
    moments: ArrayLike, wheel_over_omega: float = 0.0, dampers: RingDampers | None = None
) -> FastestMode:
    """Return one body's fastest mode, from the roots of its linear system.

    Parameters
    ----------
    moments : array_like, shape (3,)
        Principal moments (I1, I2, I3) on (o1, o2, o3), rings included.
    wheel_over_omega : float
        h/Ω (unit of the moments).
    dampers : RingDampers, optional
        The rings, as :func:`~ggstab.core.gyrostat.modes.system_modes` takes them.

    Returns
    -------
    FastestMode
        Largest ``|Im λ| / Ω`` over every root (NaN roots, of no body, are skipped).

    Examples
    --------
    >>> fastest_mode([150.0, 99.0, 102.0], 2340.0).label
    "roll–yaw mode (the wheel's nutation) at 18.7 Ω"
    """
    modes = system_modes(np.asarray(moments, dtype=np.float64), wheel_over_omega, dampers)
    frequency = np.asarray(modes.frequency, dtype=np.float64).reshape(-1)
    names = np.asarray(modes.names).reshape(-1)
    finite = np.isfinite(frequency)
    if not np.any(finite):
        return FastestMode("pitch", 0.0)
    k = int(np.argmax(np.where(finite, frequency, -np.inf)))
    name = _READABLE[MODE_NAMES[int(names[k])]]
    return FastestMode(name, float(frequency[k]), wheel=wheel_over_omega != 0.0)


def fastest_motion(mode: FastestMode, start_rate_over_omega: float) -> FastestMode:
    """Return the faster of a linear mode and the start's rotation rate (over Ω).

    A body started with a tip-off rate far above its libration frequencies turns at
    about that rate (the Jacobi integral keeps a fast spin's energy): its hemisphere
    crossings, and the turns counted about the vertical, need the samples to follow
    it. Slower start rates leave the linear mode in charge.

    Examples
    --------
    >>> fastest_motion(FastestMode("pitch", 1.43), 110.0).label
    "start's rotation at 110 Ω"
    """
    if start_rate_over_omega > mode.frequency_over_omega:
        return FastestMode(START_RATE, float(start_rate_over_omega))
    return mode


def needed_samples_per_orbit(frequency_over_omega: float) -> int:
    """Return the samples per orbit that resolve a mode: :data:`SAMPLES_PER_PERIOD` a period.

    Examples
    --------
    >>> needed_samples_per_orbit(18.7), needed_samples_per_orbit(1.95)
    (374, 39)
    """
    return max(1, math.ceil(SAMPLES_PER_PERIOD * frequency_over_omega - 1e-9))


@dataclass(frozen=True)
class Sampling:
    """The default sampling of one run: samples per orbit, and whether the cap bound it."""

    samples_per_orbit: int
    needed: int
    capped: bool


def default_samples_per_orbit(
    mode: FastestMode, orbits: float, max_samples: int | None = None
) -> Sampling:
    """Return the default samples per orbit of a run: the fastest mode resolved.

    ``max(FLOOR_SAMPLES_PER_ORBIT, needed_samples_per_orbit(f))``; when that would make
    the run longer than ``max_samples`` samples it is lowered to fit (``capped``), but
    never below :data:`FLOOR_SAMPLES_PER_ORBIT` (a run too long even at the floor is
    refused by the sample limit, as it always was).

    Examples
    --------
    >>> default_samples_per_orbit(FastestMode("roll–yaw", 18.7, True), 20.0)
    Sampling(samples_per_orbit=374, needed=374, capped=False)
    >>> default_samples_per_orbit(FastestMode("roll–yaw", 18.7, True), 10000.0, 2_000_000)
    Sampling(samples_per_orbit=199, needed=374, capped=True)
    """
    needed = needed_samples_per_orbit(mode.frequency_over_omega)
    want = max(FLOOR_SAMPLES_PER_ORBIT, needed)
    if max_samples is not None and round(orbits * want) + 1 > max_samples:
        fits = math.floor((max_samples - 1) / orbits)
        # round() in the sample count may add one: step down until the run fits.
        while fits > FLOOR_SAMPLES_PER_ORBIT and round(orbits * fits) + 1 > max_samples:
            fits -= 1
        chosen = max(FLOOR_SAMPLES_PER_ORBIT, fits)
        return Sampling(chosen, needed, capped=chosen < needed)
    return Sampling(want, needed, capped=False)


def samples_per_period(spacing_tau: float, mode: FastestMode) -> float:
    """Return how many samples ``spacing_tau`` apart (in τ = Ω t) fall in one period."""
    if mode.frequency_over_omega <= 0.0:
        return math.inf
    return 2.0 * math.pi / (spacing_tau * mode.frequency_over_omega)


def sampling_warning(
    source: str, mode: FastestMode, spacing_tau: float, *, given: str, capped: bool = False
) -> str | None:
    """Return a one-line warning when a run under-resolves its fastest mode, else None.

    Parameters
    ----------
    source : str
        The config (named in the line).
    mode : FastestMode
    spacing_tau : float
        The run's sample spacing in τ = Ω t.
    given : str
        The sampling in words, e.g. "100 samples per orbit", "a sample every 60 s".
    capped : bool
        The sampling is the default, capped by the sample limit.

    Examples
    --------
    >>> m = FastestMode("roll–yaw", 18.7, True)
    >>> print(sampling_warning("w.toml", m, 2 * math.pi / 100, given="100 samples per orbit"))
    w.toml: 100 samples per orbit give the roll–yaw mode (the wheel's nutation) at 18.7 Ω 5.35 samples per period (20 resolve it, 2 is the Nyquist rate): give at least 374 samples per orbit
    """  # noqa: E501
    per_period = samples_per_period(spacing_tau, mode)
    if per_period >= SAMPLES_PER_PERIOD:
        return None
    needed = needed_samples_per_orbit(mode.frequency_over_omega)
    verb = "gives" if given.startswith("a ") or given.startswith("the ") else "give"
    advice = (
        f"{needed} per orbit would, but the run would exceed the sample limit: run fewer orbits"
        if capped
        else f"give at least {needed} samples per orbit"
    )
    return (
        f"{source}: {given} {verb} the {mode.label} {per_period:.3g} samples per period "
        f"({SAMPLES_PER_PERIOD} resolve it, 2 is the Nyquist rate): {advice}"
    )
