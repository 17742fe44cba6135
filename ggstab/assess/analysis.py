"""Everything ``ggstab check`` says about one spacecraft, assembled from the core.

:func:`analyze` turns a validated :class:`~ggstab.domain.Case` into an
:class:`Analysis`: ratios, conditions, verdict, roots, modes, margin, the six
orientations and the expert cautions. Formatting lives in :mod:`ggstab.output`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ggstab.assess.cases import (
    FAIL_PITCH,
    FAIL_ROLL_YAW_DIVERGENT,
    FAIL_ROLL_YAW_OSCILLATORY,
    Assessment,
    CaseBatch,
    assess,
)
from ggstab.assess.eccentric import EccentricVerdict
from ggstab.core.gyrostat.modes import MODE_NAMES
from ggstab.core.gyrostat.verdict import Stability
from ggstab.core.motion.linear import KreinModes, krein_modes
from ggstab.core.rigid.orientation import PERMUTATIONS
from ggstab.core.rigid.regions import (
    PITCH,
    ROLL_YAW_DIVERGENT,
    ROLL_YAW_OSCILLATORY,
    Region,
    RegionInfo,
    region_info,
)
from ggstab.core.rigid.roots import MODES
from ggstab.core.types import FloatArray
from ggstab.domain import BODY_AXES, Case

#: A stable design closer than this to a boundary (in k units) gets a caution:
#: inertia ratios from a mass budget are rarely better than a few per cent.
SMALL_MARGIN = 0.05
#: Principal axes further than this from the body axes get a caution.
MISALIGNMENT_CAUTION_DEG = 1.0
#: Below this altitude above the Earth, aerodynamic torque usually rivals the
#: gravity gradient (the Moon has no atmosphere; Mars's is thin at orbital heights).
LOW_ALTITUDE_M = 300e3
#: Stability classes of the configured attitude with its wheel and dampers.
DAMPING_ROBUST = Stability.DAMPING_ROBUST.identifier
GYROSCOPIC = Stability.GYROSCOPIC.identifier
UNSTABLE = Stability.UNSTABLE.identifier
CRITICAL = Stability.CRITICAL.identifier


@dataclass(frozen=True)
class Condition:
    """One stability condition, evaluated.

    Attributes
    ----------
    name : str
        ``pitch``, ``b0``, ``b1`` or ``discriminant``.
    expression : str
        The condition as a formula.
    value : float
        The condition function's value (stable needs it > 0).
    passed : bool
        Whether it holds strictly, outside the critical band.
    on_boundary : bool
        Whether it is zero within the critical band.
    """

    name: str
    expression: str
    value: float
    passed: bool
    on_boundary: bool


@dataclass(frozen=True)
class Mode:
    """One of the three linear modes, with root ``lambda`` (Re >= 0) over Omega."""

    name: str
    root_over_omega: complex

    @property
    def frequency_over_omega(self) -> float:
        """Angular frequency ``|Im lambda| / Omega``."""
        return abs(self.root_over_omega.imag)

    @property
    def growth_rate_over_omega(self) -> float:
        """Growth rate ``Re lambda / Omega`` (0 when the mode does not grow)."""
        return max(self.root_over_omega.real, 0.0)

    def period_s(self, omega_rad_s: float) -> float | None:
        """Libration period ``2 pi / omega`` (s), or None for a non-oscillating mode."""
        f = self.frequency_over_omega * omega_rad_s
        return 2.0 * math.pi / f if f > 0.0 else None

    def e_folding_time_s(self, omega_rad_s: float) -> float | None:
        """Time for an unstable mode to grow by e (s), or None for a stable mode."""
        g = self.growth_rate_over_omega * omega_rad_s
        return 1.0 / g if g > 0.0 else None


@dataclass(frozen=True)
class Orientation:
    """One assignment of body (principal) axes to the orbit axes."""

    axes: tuple[int, int, int]
    k_R: float
    k_Y: float
    region: RegionInfo
    margin: float
    configured: bool
    recommended: bool

    def describe(self) -> str:
        """Return e.g. ``b2 along-track, b1 orbit normal, b3 radial``."""
        a = [BODY_AXES[i] for i in self.axes]
        return f"{a[0]} along-track, {a[1]} orbit normal, {a[2]} radial"


@dataclass(frozen=True)
class Analysis:
    """The linear stability analysis of one spacecraft as configured."""

    case: Case
    moments_kg_m2: FloatArray
    misalignment_deg: FloatArray
    k_R: float
    k_Y: float
    k_P: float
    conditions: tuple[Condition, ...]
    region: RegionInfo
    margin: float
    roots_over_omega: np.ndarray
    modes: tuple[Mode, ...]
    orientations: tuple[Orientation, ...]
    explanation: str
    cautions: tuple[str, ...]
    wheel_over_omega: float = 0.0
    damped_roots_over_omega: np.ndarray | None = None
    growth_over_omega: float = 0.0
    damping_robust: bool = False
    krein: KreinModes | None = None
    damped_failure_modes: tuple[str, ...] = ()
    eccentric: EccentricVerdict | None = None
    rigid_roots_over_omega: np.ndarray | None = None
    rigid_modes: tuple[Mode, ...] = ()
    verdict_stable: bool | None = None
    verdict_augmented: bool | None = None
    #: :class:`~ggstab.core.gyrostat.verdict.Stability` code with the wheel and dampers.
    stability_code: int = int(Stability.NONPHYSICAL)
    #: With a wheel or rings ``margin`` is theirs (:func:`~ggstab.core.gyrostat.margin.
    #: gyrostat_margin`); this is the rigid body's, for comparison (None without them).
    rigid_margin: float | None = None
    #: The mode of each of ``damped_roots_over_omega``: pitch, roll-yaw-1, roll-yaw-2 or
    #: ring (:data:`~ggstab.core.gyrostat.modes.MODE_NAMES`); empty without them.
    damped_root_modes: tuple[str, ...] = ()

    @property
    def augmented(self) -> bool:
        """Whether a wheel momentum or a ring acts (the verdict is then the gyrostat's).

        A ring of zero damping is not the rigid body: it spins freely, and the platform
        no longer carries its axial inertia.
        """
        if self.verdict_augmented is not None:  # the batch's rule (assess.cases)
            return self.verdict_augmented
        sc = self.case.spacecraft
        return sc.wheel_momentum_N_m_s != 0.0 or bool(sc.dampers)

    @property
    def stable(self) -> bool:
        """Whether the configured attitude is linearly stable (with its wheel and dampers).

        In an eccentric orbit: the Floquet verdicts of pitch about its periodic
        libration and of roll–yaw (:class:`~ggstab.assess.eccentric.EccentricVerdict`).
        """
        if self.verdict_stable is not None:  # the batch's verdict (assess.cases)
            return self.verdict_stable
        if self.eccentric is not None:
            return self.region.code != Region.NONPHYSICAL and self.eccentric.stable
        if not self.augmented:
            return self.region.stable
        return self.region.code != Region.NONPHYSICAL and self.stability_code in (
            Stability.GYROSCOPIC,
            Stability.DAMPING_ROBUST,
        )

    @property
    def stability(self) -> str:
        """``damping_robust``, ``gyroscopic``, ``critical`` or ``unstable``.

        ``gyroscopic``: any dissipation destabilizes it; ``critical``: on a boundary of
        the stable set with the wheel and dampers (not stable).
        """
        if not self.stable:
            critical = self.eccentric is None and self.augmented
            return CRITICAL if critical and self.stability_code == Stability.CRITICAL else UNSTABLE
        return DAMPING_ROBUST if self.damping_robust else GYROSCOPIC

    @property
    def failure_modes(self) -> tuple[str, ...]:
        """The modes that fail: the rigid body's, or with a wheel or dampers the damped ones.

        In an eccentric orbit, the Floquet failures (``pitch-periodic``, ...).
        """
        if self.eccentric is not None:
            return self.eccentric.failure_modes
        return self.damped_failure_modes if self.augmented else tuple(self.region.failure_modes)

    @property
    def e_folding_orbits(self) -> float | None:
        """Orbits for the fastest-growing mode to grow by e, or None when nothing grows."""
        g = self.growth_over_omega
        return 1.0 / (2.0 * math.pi * g) if g > 0.0 else None

    @property
    def omega_rad_s(self) -> float | None:
        """Orbit rate (rad/s), if the orbit is known."""
        return self.case.orbit.omega_rad_s if self.case.orbit else None

    @property
    def recommended(self) -> Orientation | None:
        """The orientation to fly, or None when no assignment is stable."""
        return next((o for o in self.orientations if o.recommended), None)


def analyze(case: Case) -> Analysis:
    """Analyse a loaded config: row 0 of the batch of one, with the prose.

    Parameters
    ----------
    case : Case
        Validated spacecraft and optional orbit.

    Returns
    -------
    Analysis
    """
    return analysis_row(case, assess(CaseBatch.from_case(case), orientations=True), 0)


def analysis_row(case: Case, batch: Assessment, i: int) -> Analysis:
    """Return the :class:`Analysis` of row ``i`` of an assessment of ``case``'s batch.

    Parameters
    ----------
    case : Case
        The case that row ``i`` describes (for the prose).
    batch : Assessment
        With ``orientations`` (:func:`~ggstab.assess.cases.assess`).
    i : int
    """
    sc = case.spacecraft
    table = batch.orientations
    assert table is not None
    best = int(table.best[i])
    orientations = tuple(
        Orientation(
            axes=perm,
            k_R=float(table.k_R[i, n]),
            k_Y=float(table.k_Y[i, n]),
            region=region_info(int(table.codes[i, n])),
            margin=float(table.margins[i, n]),
            configured=perm == sc.attitude,
            recommended=n == best,
        )
        for n, perm in enumerate(PERMUTATIONS)
    )
    kr, ky, kp = float(batch.k_R[i]), float(batch.k_Y[i]), float(batch.k_P[i])
    info = region_info(int(batch.region[i]))
    conds = _conditions(batch, i)
    rigid_roots = np.asarray(batch.rigid_roots[i])
    augmented = bool(batch.augmented[i])
    system = batch.system_roots
    roots = np.asarray(system[i]) if augmented and system is not None else rigid_roots
    modes = tuple(Mode(name, complex(batch.mode_roots[i, n])) for n, name in enumerate(MODES))
    rigid_modes = tuple(Mode(name, complex(rigid_roots[2 * n])) for n, name in enumerate(MODES))
    h = float(batch.wheel_over_omega[i])
    physical = info.code != Region.NONPHYSICAL
    ecc = batch.eccentric
    eccentric = ecc.row(i) if ecc is not None and ecc.assessed[i] else None
    analysis = Analysis(
        case=case,
        moments_kg_m2=np.array(batch.moments[i]),
        misalignment_deg=np.array(batch.misalignment_deg[i, list(sc.attitude)]),
        k_R=kr,
        k_Y=ky,
        k_P=kp,
        conditions=conds,
        region=info,
        margin=float(batch.margin[i]),
        roots_over_omega=roots,
        modes=modes,
        orientations=orientations,
        explanation=_explain(info, conds),
        cautions=(),
        wheel_over_omega=h,
        damped_roots_over_omega=roots,
        growth_over_omega=float(batch.growth[i]),
        damping_robust=bool(batch.damping_robust[i]),
        krein=krein_modes(np.array(batch.moments[i]), h) if physical else None,
        damped_failure_modes=tuple(
            _FAILURE_NAMES[int(k)] for k in batch.system_failure[i] if int(k) != 0
        ),
        eccentric=eccentric,
        rigid_roots_over_omega=rigid_roots,
        rigid_modes=rigid_modes,
        verdict_stable=bool(batch.stable[i]),
        verdict_augmented=augmented,
        stability_code=int(batch.stability[i]),
        rigid_margin=float(batch.rigid_margin[i]) if augmented else None,
        damped_root_modes=(
            tuple(MODE_NAMES[int(k)] for k in batch.system_root_modes[i])
            if augmented and batch.system_root_modes is not None
            else ()
        ),
    )
    if analysis.augmented:
        analysis = replace(analysis, explanation=_explain_damped(analysis))
    if eccentric is not None:
        analysis = replace(analysis, explanation=eccentric.explanation())
    return _with_cautions(analysis)


#: Names of :data:`~ggstab.assess.cases.FAILURES` codes.
_FAILURE_NAMES = {
    FAIL_PITCH: PITCH,
    FAIL_ROLL_YAW_OSCILLATORY: ROLL_YAW_OSCILLATORY,
    FAIL_ROLL_YAW_DIVERGENT: ROLL_YAW_DIVERGENT,
}


def _explain_damped(a: Analysis) -> str:
    sc = a.case.spacecraft
    parts = []
    if sc.wheel_momentum_N_m_s != 0.0:
        parts.append(f"a pitch wheel of h/Ω = {a.wheel_over_omega:.6g} kg m²")
    if sc.dampers:
        parts.append(f"{len(sc.dampers)} ring damper{'s' if len(sc.dampers) > 1 else ''}")
    with_ = " and ".join(parts)
    if a.region.code == Region.NONPHYSICAL:
        return "No real body has these inertia ratios."
    if a.stability == CRITICAL:
        return (
            f"Critical with {with_}: the design sits on a boundary of the stable set (a "
            "stiffness of zero, or a zero or repeated root), so it is not stable: a rate "
            "error drifts and any change of inertia or wheel momentum decides the verdict."
        )
    if not a.stable:
        e = a.e_folding_orbits
        modes = ", ".join(a.failure_modes)
        negative = (
            " (a mode of negative energy, which dissipation makes grow)"
            if a.krein is not None
            and np.any(a.krein.energy_sign < 0)
            and any(d.damping_N_m_s > 0.0 for d in sc.dampers)
            else ""
        )
        fold = f", an e-fold in {e:.3g} orbits" if e is not None else ""
        return (
            f"Unstable with {with_}: {modes} grows{negative}, largest Re λ = "
            f"{a.growth_over_omega:.3g} Ω{fold}."
        )
    if a.damping_robust:
        tail = (
            "the dampers make it asymptotically stable."
            if a.growth_over_omega < 0.0
            else "dampers about the axes that move make it asymptotically stable."
        )
        return (
            f"Stable and damping-robust with {with_}: the stiffness K is positive definite "
            f"and pitch is stable, so dissipation cannot destabilize it; {tail}"
        )
    return (
        f"Stable, gyroscopically only, with {with_}: the stiffness K is not positive "
        "definite, so roll and yaw are held by gyroscopic coupling; any dissipation "
        "destabilizes it."
    )


def _conditions(batch: Assessment, i: int) -> tuple[Condition, ...]:
    # Values for the report; pass/boundary from the signs the classifier decides with.
    signs = batch.signs[i]
    rows = (
        ("pitch", "k_P = (I1 - I3)/I2 > 0", float(batch.k_P[i]), signs[0]),
        ("b0", "b0 = 4 k_R k_Y > 0", float(batch.b0[i]), signs[1]),
        ("b1", "b1 = 1 + 3 k_Y + k_R k_Y > 0", float(batch.b1[i]), signs[2]),
        ("discriminant", "b1^2 - 4 b0 > 0", float(batch.discriminant[i]), signs[3]),
    )
    return tuple(
        Condition(name, expression, value, int(sign) > 0, int(sign) == 0)
        for name, expression, value, sign in rows
    )


def _explain(info: RegionInfo, conds: tuple[Condition, ...]) -> str:
    if info.code == Region.LAGRANGE:
        return (
            "Stable (Lagrange): largest moment on the orbit normal and smallest on the "
            "local vertical (I2 > I1 > I3); gravity-gradient stiffness restores pitch, "
            "roll and yaw."
        )
    if info.code == Region.DEBRA_DELP:
        return (
            "Stable (DeBra–Delp): smallest moment on the orbit normal (I1 > I3 > I2); "
            "roll and yaw are held by gyroscopic coupling, not by stiffness."
        )
    if info.code == Region.NONPHYSICAL:
        return "No real body has these inertia ratios."
    if info.code == Region.CRITICAL:
        zero = ", ".join(c.name for c in conds if c.on_boundary)
        return (
            f"Critical: on a stability boundary ({zero} = 0); zero or repeated roots "
            "mean drift or secular growth, so linear theory cannot call it stable."
        )
    reasons = []
    if PITCH in info.failure_modes:
        reasons.append(
            "pitch diverges because I1 < I3 (the along-track moment must exceed the radial one)"
        )
    if ROLL_YAW_DIVERGENT in info.failure_modes:
        if not conds[1].passed and not conds[1].on_boundary:
            reasons.append("roll–yaw diverges because k_R and k_Y have opposite signs (b0 < 0)")
        else:
            reasons.append("roll–yaw diverges because b1 < 0")
    if ROLL_YAW_OSCILLATORY in info.failure_modes:
        reasons.append(
            "roll–yaw oscillation grows because b1^2 < 4 b0 (the two roll–yaw "
            "modes merge and flutter)"
        )
    return "Unstable: " + "; ".join(reasons) + "."


def _with_cautions(a: Analysis) -> Analysis:
    cautions = []
    if a.augmented and a.stable and not a.damping_robust:
        cautions.append(
            "Gyroscopic stability only: the stiffness K is not positive definite, so any "
            "energy dissipation (fuel slosh, flexible appendages, nutation dampers) destroys "
            "it (Kelvin–Tait–Chetaev); a negative-energy mode grows under damping. Raise the "
            "pitch wheel momentum until K is positive definite, or fly a Lagrange attitude."
        )
    elif not a.augmented and a.region.code == Region.DEBRA_DELP:
        cautions.append(
            "DeBra–Delp stability is gyroscopic: any energy dissipation (fuel slosh, "
            "flexible appendages, nutation dampers) destroys it (Kelvin–Tait–Chetaev). "
            "Prefer a Lagrange attitude for a passive design."
        )
    if a.eccentric is not None:
        cautions.append(
            "Eccentric orbit: times and rates are in units of the mean motion "
            "n = sqrt(μ/a³), which replaces the orbit rate Ω; the region, roots and "
            "orientation table are the circular orbit's of the same mean motion, the "
            "verdict is the Floquet one over an orbit. Roll–yaw is linearized about the "
            "nominal attitude: its coupling to the pitch libration is neglected."
        )
        if a.eccentric.resonance:
            cautions.append(
                "Pitch resonance (k_P near 1/3): the eccentricity forces pitch at its own "
                "frequency; the libration is large and the linear theory is not reliable."
            )
    if (a.stable if a.augmented else a.region.stable) and a.margin < SMALL_MARGIN:
        cautions.append(
            f"Small margin: the design is {a.margin if a.margin > 1e-12 else 0.0:.3g} "
            "from a stability boundary in the "
            f"k-plane (below {SMALL_MARGIN}); mass-property uncertainty could change the verdict."
        )
    worst = float(np.max(a.misalignment_deg))
    if a.case.spacecraft.full_tensor and worst > MISALIGNMENT_CAUTION_DEG:
        cautions.append(
            f"Principal axes are up to {worst:.1f}° from the body axes: the equilibrium "
            "aligns the principal axes, not the body axes, with the orbit frame."
        )
    orbit = a.case.orbit
    low = None if orbit is None else orbit.perigee_altitude_m  # the altitude when circular
    if orbit is not None and orbit.body == "Earth" and low is not None and low < LOW_ALTITUDE_M:
        where = "Altitude" if orbit.eccentricity == 0.0 else "Perigee altitude"
        cautions.append(
            f"{where} {low / 1e3:.0f} km: below about "
            f"{LOW_ALTITUDE_M / 1e3:.0f} km aerodynamic torque usually rivals the "
            "gravity-gradient torque, which this analysis ignores."
        )
    best = a.recommended
    if best is not None and not best.configured and best.margin < SMALL_MARGIN:
        cautions.append(
            f"The recommended attitude has a small margin too ({best.margin:.3g}, below "
            f"{SMALL_MARGIN}): it is the best stable assignment of this body, not a robust one."
        )
    if a.recommended is None:
        cautions.append(
            "No assignment of the principal axes is strictly stable: the body "
            "has repeated principal moments."
        )
    return replace(a, cautions=tuple(cautions))
