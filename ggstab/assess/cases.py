"""ONE vectorized assessment of N cases: the verdict every command gives.

``check``, ``sweep``, map markers and ``simulate``'s linear prediction all read it.

:func:`assess` takes a :class:`CaseBatch` (arrays of body tensors, the attitude, the
orbit rate and eccentricity, the wheel and the rings of N cases) and returns an
:class:`Assessment`, a frozen set of columns, in this order:

principal axes -> attitude -> ratios -> conditions -> margin -> modes -> wheel and
dampers -> eccentric.

``check`` is a batch of one (:func:`ggstab.assess.analysis.analyze` reads row 0 and
adds the prose); a sweep builds one batch per chunk. Every case of a batch is computed
elementwise (the RK4 Floquet integrations in lock-step, LAPACK per matrix), so a case's
row is the same bits whatever batch it is in.

The rules (docs/theory.md, Conventions; Hughes, *Spacecraft Attitude Dynamics*, 1986, §9.3):

- a body that is not a rigid body (:func:`~ggstab.core.body.physical.is_rigid_body`),
  an orbit that is not usable, rings that do not fit or are locked, and a wheel or
  damping beyond the config's limits (:mod:`ggstab.core.limits`) make a case invalid:
  region ``nonphysical``, no numbers;
- without a wheel and without a damping the verdict is the rigid body's region
  (:func:`~ggstab.core.rigid.classifier.classify`);
- with them it is the largest real part of the roots of the full linear system
  (:func:`~ggstab.core.gyrostat.verdict.gyrostat_growth`): stable when ``<= 0``;
- in an eccentric orbit (e > 0) it is the Floquet verdict
  (:func:`ggstab.assess.eccentric.eccentric_columns`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ggstab.assess.eccentric import EccentricColumns, eccentric_columns
from ggstab.core.body.physical import is_rigid_body
from ggstab.core.body.tensor import principal_axes
from ggstab.core.gyrostat.margin import gyrostat_margin
from ggstab.core.gyrostat.modes import RING_MODE, system_modes
from ggstab.core.gyrostat.settling import ModeDecay, mode_decay
from ggstab.core.gyrostat.verdict import (
    GROWTH_TOLERANCE,
    Stability,
    gyrostat_stability,
    snap_growth,
)
from ggstab.core.limits import eccentricity_valid, rigid_if_eccentric, rings_valid, wheel_valid
from ggstab.core.motion.equations import RingDampers
from ggstab.core.motion.linear import linear_system_from_moments
from ggstab.core.rigid.classifier import CRITICAL_ATOL, classify, condition_signs
from ggstab.core.rigid.conditions import conditions
from ggstab.core.rigid.margin import stability_margin
from ggstab.core.rigid.orientation import orientation_table, recommend
from ggstab.core.rigid.ratios import k_pitch, k_ratios
from ggstab.core.rigid.regions import Region, is_stable
from ggstab.core.rigid.roots import mode_roots
from ggstab.core.stiffness import gravity_gradient_stiffness, neutral_axes
from ggstab.core.types import BoolArray, ComplexArray, FloatArray
from ggstab.domain import Case

#: Codes of :attr:`Assessment.system_failure` (0: none).
FAIL_PITCH = 1
FAIL_ROLL_YAW_OSCILLATORY = 2
FAIL_ROLL_YAW_DIVERGENT = 3
FAILURES = (FAIL_PITCH, FAIL_ROLL_YAW_OSCILLATORY, FAIL_ROLL_YAW_DIVERGENT)


@dataclass(frozen=True)
class CaseBatch:
    """N cases to assess: what a validated config (or a sweep chunk) says, as arrays.

    Attributes
    ----------
    tensor_kg_m2 : ndarray, shape (N, 3, 3)
        Inertia tensor in body axes b1, b2, b3 (rings included).
    principal : bool
        The tensors are principal moments, used exactly as given (no eigen-decomposition).
    attitude : tuple of int
        Body axis flown along (along-track, orbit normal, radial).
    omega_rad_s : ndarray, shape (N,), or None
        Orbit rate (mean motion when eccentric); None without an orbit.
    eccentricity : ndarray, shape (N,)
        0 for a circular orbit (or none).
    wheel_N_m_s : ndarray, shape (N,)
        Pitch-wheel momentum along the axis flown on the orbit normal.
    ring_axes : tuple of int
        Body axis of each ring damper.
    ring_inertia_kg_m2, ring_damping_N_m_s : ndarray, shape (n_rings, N)
        Each ring's axial inertia and viscous coefficient, per case.
    valid : ndarray of bool, shape (N,)
        What the builder already knows to be invalid (a non-positive part, an orbit that
        does not resolve) is False.
    """

    tensor_kg_m2: FloatArray
    principal: bool
    attitude: tuple[int, int, int]
    omega_rad_s: FloatArray | None
    eccentricity: FloatArray
    wheel_N_m_s: FloatArray
    ring_axes: tuple[int, ...]
    ring_inertia_kg_m2: FloatArray
    ring_damping_N_m_s: FloatArray
    valid: BoolArray

    @property
    def n(self) -> int:
        """Number of cases."""
        return int(self.tensor_kg_m2.shape[0])

    @property
    def flight_ring_axes(self) -> tuple[int, ...]:
        """Each ring's flight axis (0, 1, 2 for o1, o2, o3)."""
        return tuple(self.attitude.index(a) for a in self.ring_axes)

    @classmethod
    def from_case(cls, case: Case) -> CaseBatch:
        """Return the batch of one of a validated config."""
        sc = case.spacecraft
        orbit = case.orbit
        rings = sc.dampers
        return cls(
            tensor_kg_m2=np.asarray(sc.inertia_tensor_kg_m2, dtype=np.float64)[None],
            principal=sc.principal,
            attitude=sc.attitude,
            omega_rad_s=None if orbit is None else np.array([orbit.omega_rad_s]),
            eccentricity=np.array([0.0 if orbit is None else orbit.eccentricity]),
            wheel_N_m_s=np.array([sc.wheel_momentum_N_m_s], dtype=np.float64),
            ring_axes=tuple(d.axis for d in rings),
            ring_inertia_kg_m2=np.array([[d.inertia_kg_m2] for d in rings]).reshape(-1, 1),
            ring_damping_N_m_s=np.array([[d.damping_N_m_s] for d in rings]).reshape(-1, 1),
            valid=np.ones(1, dtype=bool),
        )


@dataclass(frozen=True)
class Orientations:
    """All six axis assignments of each case.

    From :func:`~ggstab.core.rigid.orientation.orientation_table`; ``best`` is
    :func:`~ggstab.core.rigid.orientation.recommend`'s pick (-1: none).
    """

    k_R: FloatArray
    k_Y: FloatArray
    codes: np.ndarray
    margins: FloatArray
    best: np.ndarray


@dataclass(frozen=True)
class Assessment:
    """The verdict of N cases, as columns (row i is case i).

    Attributes
    ----------
    valid : ndarray of bool, shape (N,)
    body_moments : ndarray, shape (N, 3)
        Principal moments of b1, b2, b3 (NaN for an invalid case).
    misalignment_deg : ndarray, shape (N, 3)
        Angle of each principal axis from its body axis.
    moments : ndarray, shape (N, 3)
        Principal moments on (o1, o2, o3) as flown.
    k_R, k_Y, k_P : ndarray, shape (N,)
    region : ndarray of int8, shape (N,)
        The rigid body's :class:`~ggstab.core.rigid.regions.Region` (circular orbit).
    b0, b1, discriminant : ndarray, shape (N,)
        The roll–yaw condition values.
    signs : ndarray of int8, shape (N, 4)
        Tolerant signs of (pitch, b0, b1, discriminant), what the classifier decides from.
    margin : ndarray, shape (N,)
        Signed k-plane distance to the nearest stability boundary.
    rigid_mode_roots : ndarray of complex, shape (N, 3)
        The rigid body's root of each mode over Ω (Re >= 0); :attr:`rigid_roots` all six.
    augmented : ndarray of bool, shape (N,)
        A wheel momentum or a damping acts (the verdict is the system's).
    wheel_over_omega : ndarray, shape (N,)
        h/Ω (kg m²), 0 without an orbit.
    system_roots : ndarray of complex, shape (N, 6 + n_rings), or None
        Roots over Ω of the spacecraft as configured (wheel and rings included),
        ordered by decreasing real part, in the augmented rows (the rigid body's, and a
        zero per ring, in the others); None when no case is augmented.
    mode_roots : ndarray of complex, shape (N, 3)
        One root per mode (pitch, roll–yaw-1, roll–yaw-2) of the system as configured.
    system_root_modes : ndarray of int8, shape (N, 6 + n_rings), or None
        The mode of each of :attr:`system_roots`, an index into
        :data:`~ggstab.core.gyrostat.modes.MODE_NAMES` (pitch, roll-yaw-1,
        roll-yaw-2, ring); None with them.
    growth : ndarray, shape (N,)
        Largest real part of the verdict's roots over Ω (the Floquet exponent in an
        eccentric orbit), snapped to 0 within the growth tolerance; NaN when invalid.
    damping_robust : ndarray of bool, shape (N,)
    stable : ndarray of bool, shape (N,)
    stability : ndarray of int8, shape (N,)
        :class:`~ggstab.core.gyrostat.verdict.Stability` codes.
    system_failure : ndarray of int8, shape (N, 3)
        Codes :data:`FAILURES` of the growing modes of an augmented system, in the
        order of their fastest root, then 0.
    eccentric : EccentricColumns or None
        The Floquet verdict of the cases with e > 0 (rows of the others are NaN/False).
    orientations : Orientations or None
        All six assignments, when asked for.
    stiffness_over_omega2 : ndarray, shape (N, 3)
        Gravity-gradient stiffness of roll, pitch and yaw about the equilibrium over Ω²
        (kg m²; :func:`~ggstab.core.stiffness.gravity_gradient_stiffness`, the wheel and
        the free rings included); :attr:`stiffness_N_m_per_rad` in SI.
    neutral : ndarray of bool, shape (N, 3)
        Axes (roll, pitch, yaw) whose stiffness is zero within the critical tolerance
        (:func:`~ggstab.core.stiffness.neutral_axes`).
    decay : ModeDecay
        Decay rate over Ω of each mode of the system as configured
        (:func:`~ggstab.core.gyrostat.settling.mode_decay` of :attr:`system_roots`, or of
        the rigid roots without them).
    """

    valid: BoolArray
    body_moments: FloatArray
    misalignment_deg: FloatArray
    moments: FloatArray
    k_R: FloatArray
    k_Y: FloatArray
    k_P: FloatArray
    region: np.ndarray
    b0: FloatArray
    b1: FloatArray
    discriminant: FloatArray
    signs: np.ndarray
    margin: FloatArray
    rigid_mode_roots: ComplexArray
    augmented: BoolArray
    wheel_over_omega: FloatArray
    system_roots: ComplexArray | None
    mode_roots: ComplexArray
    growth: FloatArray
    damping_robust: BoolArray
    stable: BoolArray
    stability: np.ndarray
    system_failure: np.ndarray
    eccentric: EccentricColumns | None
    orientations: Orientations | None
    omega_rad_s: FloatArray | None
    rigid_margin: FloatArray
    system_root_modes: np.ndarray | None = None
    stiffness_over_omega2: FloatArray | None = None
    neutral: BoolArray | None = None
    decay: ModeDecay | None = None

    @property
    def stiffness_N_m_per_rad(self) -> FloatArray | None:
        """Stiffness of roll, pitch and yaw (N m/rad), shape (N, 3); None without an orbit."""
        k, omega = self.stiffness_over_omega2, self.omega_rad_s
        if k is None or omega is None:
            return None
        return np.asarray(k * (omega * omega)[:, None], dtype=np.float64)

    @property
    def rigid_roots(self) -> ComplexArray:
        """The rigid body's six characteristic roots over Ω, shape (N, 6)."""
        return _pairs(self.rigid_mode_roots)

    @property
    def rigid_growth(self) -> FloatArray:
        """The rigid body's largest real root part over Ω (>= 0)."""
        return _rigid_growth(self.rigid_mode_roots)

    @property
    def mode_frequency(self) -> FloatArray:
        """``|Im λ|`` of each mode over Ω, shape (N, 3)."""
        return np.asarray(np.abs(self.mode_roots.imag), dtype=np.float64)

    @property
    def mode_growth(self) -> FloatArray:
        """``Re λ`` of each mode over Ω, shape (N, 3) (>= 0 for the rigid body)."""
        return np.asarray(self.mode_roots.real, dtype=np.float64)


def assess(batch: CaseBatch, *, orientations: bool = False, margins: bool = True) -> Assessment:
    """Assess N cases at once.

    Parameters
    ----------
    batch : CaseBatch
    orientations : bool, optional
        Also classify all six axis assignments of each case (``check``'s table).
    margins : bool, optional
        Measure the margin of cases with a wheel or rings (:func:`_system_margin`, a
        march over the k-plane, by far the dearest column). False leaves it NaN for
        them: for a caller that needs the verdict alone, such as a crossing's bisection.

    Returns
    -------
    Assessment
    """
    n = batch.n
    valid = np.array(batch.valid, dtype=bool)
    tensor = np.asarray(batch.tensor_kg_m2, dtype=np.float64)
    omega = batch.omega_rad_s
    wheel = np.asarray(batch.wheel_N_m_s, dtype=np.float64)
    j = np.asarray(batch.ring_inertia_kg_m2, dtype=np.float64).reshape(len(batch.ring_axes), n)
    c = np.asarray(batch.ring_damping_N_m_s, dtype=np.float64).reshape(len(batch.ring_axes), n)
    e = np.asarray(batch.eccentricity, dtype=np.float64)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        # principal axes
        valid &= np.all(np.isfinite(tensor), axis=(-1, -2))
        valid &= rings_valid(batch.ring_axes, j, c, np.diagonal(tensor, axis1=1, axis2=2).T, omega)
        valid &= wheel_valid(wheel)
        valid &= eccentricity_valid(e)
        valid &= rigid_if_eccentric(e, wheel, c)
        if omega is not None:
            valid &= np.isfinite(omega) & (omega > 0.0)
        safe = np.where(valid[:, None, None], tensor, np.eye(3))
        principal = principal_axes(safe, diagonal=batch.principal)
        body = np.array(principal.moments, dtype=np.float64)
        valid &= is_rigid_body(body)
        body[~valid] = np.nan
        misalignment = np.asarray(principal.misalignment_deg, dtype=np.float64)
        # attitude -> ratios
        idx = list(batch.attitude)
        moments = body[:, idx]
        i1, i2, i3 = moments[:, 0], moments[:, 1], moments[:, 2]
        k_R, k_Y = k_ratios(i1, i2, i3)
        k_P = k_pitch(i1, i2, i3)
        for arr in (k_R, k_Y, k_P):
            arr[~valid] = np.nan
        # conditions -> region -> margin
        region = classify(k_R, k_Y, k_P=k_P)
        region[~valid] = Region.NONPHYSICAL
        cond = conditions(k_R, k_Y)
        s = condition_signs(k_R, k_Y, k_P=k_P)
        signs = np.stack([s.pitch, s.b0, s.b1, s.discriminant], axis=-1).astype(np.int8)
        margin = _margin(k_R, k_Y, k_P)
        # modes of the rigid body
        rigid_modes = mode_roots(k_R, k_Y, k_P=k_P)
        # wheel and dampers
        scale = np.zeros(n) if omega is None else 1.0 / omega
        h = wheel * scale
        damping = c * scale
        # A ring of zero damping is not the rigid body: it spins freely.
        augmented = (wheel != 0.0) | (len(batch.ring_axes) > 0)
        physical = region != Region.NONPHYSICAL
        # The rigid body's class (robust or gyroscopic) by the gyrostat's closed forms.
        code = np.asarray(gyrostat_stability(moments, 0.0, None, valid=physical)[1], dtype=np.int8)
        rigid_margin = margin.copy()
        rigid_growth = _rigid_growth(rigid_modes)
        growth = np.where(physical, rigid_growth, np.nan)
        system_roots = root_modes = None
        modes = rigid_modes
        failure = np.zeros((n, 3), dtype=np.int8)
        run = np.flatnonzero(augmented & valid)
        if run.size:
            system_roots = _pad(_pairs(rigid_modes), len(batch.ring_axes))
            root_modes = np.tile(  # _pad's order: the rigid pairs, then a zero per ring
                np.array([0, 0, 1, 1, 2, 2] + [RING_MODE] * len(batch.ring_axes), np.int8),
                (n, 1),
            )
            modes = rigid_modes.copy()
            dampers = None
            if batch.ring_axes:
                dampers = RingDampers(np.array(batch.flight_ring_axes), j[:, run], damping[:, run])
            growth[run], code[run] = _system_growth(moments[run], h[run], dampers)
            margin[run] = (
                _system_margin(k_R[run], k_Y[run], moments[run], h[run], dampers)
                if margins
                else np.nan
            )
            roots, names, mode, fail = _system_modes(moments[run], h[run], dampers)
            system_roots[run] = roots
            root_modes[run] = names
            modes[run] = mode
            failure[run] = fail
        # stiffness per axis, the wheel and the free rings included
        free = np.zeros((n, 3))
        for k, axis in enumerate(batch.flight_ring_axes):
            free[:, axis] += np.where(c[k] == 0.0, j[k], 0.0)
        stiff = gravity_gradient_stiffness(moments, 1.0, h, free)
        stiffness = np.where(valid[:, None], stiff.stacked(), np.nan)
        neutral = neutral_axes(stiff, moments, CRITICAL_ATOL) & valid[:, None]
        if system_roots is None or root_modes is None:  # the rigid body's pairs
            decay = mode_decay(_pairs(rigid_modes), np.array([0, 0, 1, 1, 2, 2]))
        else:
            decay = mode_decay(system_roots, root_modes)
        growth = np.asarray(snap_growth(growth), dtype=np.float64)
        failure[~(growth > 0.0)] = 0  # what grows is named only where the verdict grows
        robust = code == Stability.DAMPING_ROBUST
        held = (code == Stability.GYROSCOPIC) | robust
        stable = np.where(augmented, physical & held, is_stable(region))
        # eccentric
        eccentric = None
        elliptic = valid & (e > 0.0) & physical
        if np.any(e > 0.0):
            eccentric = eccentric_columns(k_R, k_Y, k_P, e, elliptic)
            stable = np.where(elliptic, physical & eccentric.stable, stable)
            growth = np.where(elliptic, eccentric.growth_over_omega, growth)
    stable = np.asarray(stable & valid, dtype=bool)
    stability = np.where(
        stable,
        np.where(robust, Stability.DAMPING_ROBUST, Stability.GYROSCOPIC),
        Stability.UNSTABLE,
    )
    critical = augmented & (code == Stability.CRITICAL) & ~(valid & (e > 0.0))
    stability = np.where(critical & ~stable, Stability.CRITICAL, stability)
    stability = np.where(valid, stability, Stability.NONPHYSICAL).astype(np.int8)
    table = None
    if orientations:
        o_kr, o_ky, o_codes, o_margins = orientation_table(body)
        table = Orientations(o_kr, o_ky, o_codes, o_margins, recommend(o_codes, o_margins))
    return Assessment(
        valid=valid,
        body_moments=body,
        misalignment_deg=misalignment,
        moments=moments,
        k_R=k_R,
        k_Y=k_Y,
        k_P=k_P,
        region=region,
        b0=np.asarray(cond.b0, dtype=np.float64),
        b1=np.asarray(cond.b1, dtype=np.float64),
        discriminant=np.asarray(cond.discriminant, dtype=np.float64),
        signs=signs,
        margin=margin,
        rigid_mode_roots=rigid_modes,
        augmented=np.asarray(augmented, dtype=bool),
        wheel_over_omega=h,
        system_roots=system_roots,
        mode_roots=modes,
        growth=growth,
        damping_robust=np.asarray(robust, dtype=bool),
        stable=stable,
        stability=stability,
        system_failure=failure,
        eccentric=eccentric,
        orientations=table,
        omega_rad_s=None if omega is None else np.where(valid, omega, np.nan),
        rigid_margin=rigid_margin,
        system_root_modes=root_modes,
        stiffness_over_omega2=stiffness,
        neutral=neutral,
        decay=decay,
    )


# --- the core's pieces, one call site each --------------------------------------------


def _margin(k_R: FloatArray, k_Y: FloatArray, k_P: FloatArray) -> FloatArray:
    """Return the signed margin: the rigid body's k-plane distance to its nearest boundary."""
    return np.asarray(stability_margin(k_R, k_Y, k_P=k_P), dtype=np.float64)


def _system_margin(
    k_R: FloatArray,
    k_Y: FloatArray,
    moments: FloatArray,
    h: FloatArray,
    dampers: RingDampers | None,
) -> FloatArray:
    """Return the k-plane margin at the same wheel ratio and dampers (the wheel map's set).

    With rings the margin is a ray march of about 75 ms a body, and a Monte Carlo of the
    start alone repeats one body in every row: each distinct body (its ratios, wheel,
    pitch moment and rings) is marched once, and its margin given to every row of it.
    """
    i2 = moments[:, 1]
    if dampers is None or k_R.size < 2:
        return np.asarray(gyrostat_margin(k_R, k_Y, h / i2, dampers, i2), dtype=np.float64)
    rings = [
        np.broadcast_to(x, (x.shape[0], k_R.size)) for x in (dampers.inertia, dampers.damping)
    ]
    key = np.column_stack([k_R, k_Y, h, i2, *(r.T for r in rings)])
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    distinct = RingDampers(dampers.axis, rings[0][:, first], rings[1][:, first])
    margin = gyrostat_margin(k_R[first], k_Y[first], h[first] / i2[first], distinct, i2[first])
    return np.asarray(margin, dtype=np.float64)[inverse.reshape(-1)]


def _system_growth(
    moments: FloatArray, h: FloatArray, dampers: RingDampers | None
) -> tuple[FloatArray, np.ndarray]:
    """Return the growth over Ω and the Stability code of the system with its wheel and rings."""
    growth, code = gyrostat_stability(moments, h, dampers)
    return np.asarray(growth, dtype=np.float64), np.asarray(code, dtype=np.int8)


def _rigid_growth(modes: ComplexArray) -> FloatArray:
    """Return the largest ``|Re λ|`` of the rigid modes (their roots come in ± pairs)."""
    return np.asarray(np.abs(modes.real).max(axis=-1), dtype=np.float64)


def _pairs(modes: ComplexArray) -> ComplexArray:
    """Return ``[p, -p, r1, -r1, r2, -r2]``: the roots as ``characteristic_roots`` orders them."""
    m = modes
    return np.stack([m[..., 0], -m[..., 0], m[..., 1], -m[..., 1], m[..., 2], -m[..., 2]], axis=-1)


def _pad(roots: ComplexArray, rings: int) -> ComplexArray:
    """Return the rigid roots with one root per ring appended: its zero (a free ring)."""
    out = np.zeros((*roots.shape[:-1], roots.shape[-1] + rings), dtype=np.complex128)
    out[..., : roots.shape[-1]] = roots
    return out


def _system_modes(
    moments: FloatArray, h: FloatArray, dampers: RingDampers | None
) -> tuple[ComplexArray, np.ndarray, ComplexArray, np.ndarray]:
    """Return the system's roots, the mode of each, one root per mode, and the failing modes' bits.

    Each root is labelled by where its eigenvector lives: pitch (θ, θ'), roll–yaw
    (ψ, φ and their rates) or a ring spin. The two roll–yaw modes are the pairs of
    lower and higher |Im λ|; each mode's root is its pair's of largest real part.
    """
    a = linear_system_from_moments(moments, h, dampers)
    finite = np.all(np.isfinite(a), axis=(-1, -2))
    size = a.shape[-1]
    values = np.full((a.shape[0], size), np.nan + 0j)
    vectors = np.full((a.shape[0], size, size), np.nan + 0j)
    if np.any(finite):
        values[finite], vectors[finite] = np.linalg.eig(a[finite])
    weight = np.abs(vectors) ** 2  # (B, state, root)
    pitch = weight[:, [1, 4], :].sum(axis=1)
    roll_yaw = weight[:, [0, 2, 3, 5], :].sum(axis=1)
    ring = weight[:, 6:, :].sum(axis=1)
    kind = np.where((pitch >= roll_yaw) & (pitch >= ring), 0, np.where(roll_yaw >= ring, 1, 2))
    # Roots by decreasing real part (then imaginary part), as reported.
    order = np.lexsort((-values.imag, -values.real), axis=-1)
    roots = np.take_along_axis(values, order, axis=-1)
    # The reported roots are the core's (system_modes): its growth is theirs.
    core = system_modes(moments, h, dampers)
    own = np.asarray(core.roots, dtype=np.complex128).reshape(roots.shape)
    by_real = np.lexsort((-own.imag, -own.real), axis=-1)
    reported = np.take_along_axis(own, by_real, axis=-1)
    names = np.take_along_axis(
        np.broadcast_to(np.asarray(core.names), own.shape), by_real, axis=-1
    ).astype(np.int8)
    # Modes: sort by (kind, |Im|, -Re); rows with two pitch and four roll–yaw roots
    # then hold pitch in 0:2, roll–yaw-1 in 2:4, roll–yaw-2 in 4:6.
    by_mode = np.lexsort((-values.real, np.abs(values.imag), kind), axis=-1)
    sorted_values = np.take_along_axis(values, by_mode, axis=-1)
    sorted_kind = np.take_along_axis(kind, by_mode, axis=-1)
    regular = np.all(sorted_kind[:, :6] == np.array([0, 0, 1, 1, 1, 1]), axis=-1)
    mode = np.full((a.shape[0], 3), np.nan + 0j)
    for m in range(3):
        pair = sorted_values[:, 2 * m : 2 * m + 2]
        first = pair[:, 0]  # largest real part of the pair; of a conjugate pair, Im >= 0
        mode[:, m] = np.where(first.imag < 0.0, np.conj(first), first)
    mode[~regular] = np.nan
    # A root within the growth tolerance of the imaginary axis is on it (as the verdict).
    mode = np.where(np.abs(mode.real) <= GROWTH_TOLERANCE, 1j * mode.imag, mode)
    # Failing modes, as check has always named them: each growing root (by decreasing
    # real part) is pitch where its eigenvector is more pitch than roll–yaw, else
    # roll–yaw, oscillatory when it has an imaginary part.
    vec = np.take_along_axis(weight, order[:, None, :], axis=-1)
    in_pitch = vec[:, [1, 4], :].sum(axis=1) >= vec[:, [0, 2, 3, 5], :].sum(axis=1)
    code = np.where(
        in_pitch,
        FAIL_PITCH,
        np.where(
            np.abs(roots.imag) > GROWTH_TOLERANCE,
            FAIL_ROLL_YAW_OSCILLATORY,
            FAIL_ROLL_YAW_DIVERGENT,
        ),
    )
    code = np.where(roots.real > GROWTH_TOLERANCE, code, 0)
    first = np.stack(
        [
            np.where(np.any(code == k, axis=-1), np.argmax(code == k, axis=-1), size)
            for k in FAILURES
        ],
        axis=-1,
    )
    rank = np.argsort(first, axis=-1, kind="stable")
    fail = np.where(
        np.take_along_axis(first, rank, axis=-1) < size, np.array(FAILURES)[rank], 0
    ).astype(np.int8)
    return reported, names, mode, fail
