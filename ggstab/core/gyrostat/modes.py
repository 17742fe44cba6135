r"""The roots and modes of a gyrostat as configured: its wheel and ring dampers included.

The linear system is :func:`~ggstab.core.motion.linear.linear_system_from_moments`
(state ``(ψ, θ, φ, ψ', θ', φ', ρ_1, ..., ρ_n)``, τ = Ω t, I the moments rings
included, ``Ĩ_i = I_i − Σ_{a_k = i} J_k`` the platform, h the wheel momentum over Ω).
It splits exactly into two systems: **pitch** (θ and the rings on b2) and **roll–yaw**
(φ, ψ and the rings on b1 and b3); a ring on b2 does not reach roll–yaw at linear order,
nor a ring on b1 or b3 pitch.

**A free ring** (c = 0) conserves its absolute axial momentum: its equation
``J (a·ω' + ρ') = −c ρ`` gives ``p = ρ + δω_a = const`` (over Ω). In the coordinates
``(x, p)`` the state matrix is block triangular, ``[[A_r, B], [0, 0]]``, so each free
ring has one root exactly 0 (the conserved p; simple: p constant is a neutral motion)
and the other roots are those of ``A_r``, the system on ``p = 0`` where
``ρ = −δω_a``: the ring stands still in inertial space while the platform turns.
Substituted into the moment equations this is a body whose platform has ``Ĩ`` about
the ring's axis, with the ring's momentum as a gyroscopic term about that axis
(Hughes, *Spacecraft Attitude Dynamics*, Wiley 1986, ch. 9, the gyrostat with a rotor
of constant absolute spin; the rotor here spins at ``a·ω`` of the equilibrium). For
roll–yaw with free rings (total ``J1``, ``J3`` on b1, b3) and no damped ring:

.. math:: M = \operatorname{diag}(Ĩ_1, Ĩ_3),\quad g = Ĩ_1 + Ĩ_3 - I_2 - h,\quad
          K = \operatorname{diag}\bigl(4 (I_2 - I_3) + h + J_3,\; I_2 - I_1 + h + J_1\bigr)

in ``M q'' + G q' + K q = 0`` (the gravity gradient acts on the whole inertia, the
rings' included; a free ring removes its axial inertia from M and from the
gyroscopic coupling, and so adds it to the stiffness). Pitch with free rings on b2 is
``Ĩ2 θ'' + 3 (I1 − I3) θ = 0``. So an undamped gyrostat (every ring free, any wheel)
has closed-form roots, the biquadratic

.. math:: λ^4 + b_1 λ^2 + b_0 = 0,\quad A = \frac{K_{11}}{4 Ĩ_1},\quad C = \frac{K_{33}}{Ĩ_3},
          \quad b_0 = 4 A C,\quad b_1 = 4A + C + \frac{g^2}{Ĩ_1 Ĩ_3},

with no rounding at its zero or repeated roots; without rings on b1 and b3 these are
exactly :func:`~ggstab.core.gyrostat.wheel.wheel_conditions` (``H = h / I2``), and with
no wheel either exactly the rigid body's conditions. This is also the limit c → 0⁺:
the state matrix is continuous in c and at c = 0 its roots are these and the free
rings' zeros, so the verdict is continuous there.

**A damped ring** (c > 0) keeps its state; a system with one has no closed form and its
roots are LAPACK's (``eig`` of the subsystem, free rings removed as above). Its
static stiffness is ``K`` with the damped rings locked (at rest, c ρ = 0 forces ρ = 0):
``A`` and ``C`` above with only the free rings' J added.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ggstab.core.gyrostat.wheel import wheel_conditions
from ggstab.core.motion.equations import RingDampers
from ggstab.core.rigid.ratios import k_pitch, k_ratios
from ggstab.core.rigid.roots import biquadratic_lambda_squared
from ggstab.core.types import ComplexArray, FloatArray

#: Mode names of :attr:`SystemModes.names` codes 0..3.
MODE_NAMES = ("pitch", "roll-yaw-1", "roll-yaw-2", "ring")
PITCH_MODE, ROLL_YAW_1, ROLL_YAW_2, RING_MODE = 0, 1, 2, 3


class SystemModes(NamedTuple):
    """Every root of a gyrostat's linear system, over Ω, each with the mode it belongs to.

    Attributes
    ----------
    roots : ndarray of complex, shape (..., 6 + n)
        In the order ``[pitch, pitch, roll-yaw-1, roll-yaw-1, roll-yaw-2, roll-yaw-2,
        ring, ...]``. Within a mode the root of larger real part comes first (on the
        imaginary axis the one with Im >= 0), so without damping this is
        :func:`~ggstab.core.rigid.roots.characteristic_roots`' ``[p, −p, r1, −r1, r2,
        −r2]``; the n ring roots follow, largest real part first (0 for a free ring).
    names : ndarray of int8, shape (..., 6 + n)
        The mode of each root, an index into :data:`MODE_NAMES`.
    frequency : ndarray, shape (..., 6 + n)
        ``|Im λ|`` over Ω.
    growth : ndarray, shape (..., 6 + n)
        ``Re λ`` over Ω.
    """

    roots: ComplexArray
    names: NDArray[np.int8]
    frequency: FloatArray
    growth: FloatArray

    @property
    def max_growth(self) -> FloatArray:
        """The largest real part over Ω, shape (...) (NaN where not a body)."""
        return np.asarray(np.max(self.growth, axis=-1), dtype=np.float64)


class SystemConditions(NamedTuple):
    """Closed-form condition values of a gyrostat (see the module notes).

    Attributes
    ----------
    pitch : ndarray
        ``k_P = (I1 − I3) / I2`` (the sign of the pitch stiffness, rings or not).
    roll_stiffness, yaw_stiffness : ndarray
        ``A = K11 / (4 Ĩ1)`` and ``C = K33 / Ĩ3`` of the static stiffness (free rings'
        J added, damped rings locked).
    b1, b0, discriminant : ndarray
        Of the roll–yaw biquadratic; NaN where a damped ring acts on roll or yaw.
    roll_yaw_damped, pitch_damped : ndarray of bool
        Whether a ring of positive damping is on b1 or b3, or on b2.
    locked_roll_stiffness, locked_yaw_stiffness : ndarray
        ``A`` and ``C`` with every ring locked (no ring's J added): K of the energy
        that any added dissipation leaves, so ``A, C > 0`` and ``k_P > 0`` make the
        body damping-robust (Kelvin–Tait–Chetaev). Equal to A and C without free rings.
    """

    pitch: FloatArray
    roll_stiffness: FloatArray
    yaw_stiffness: FloatArray
    b1: FloatArray
    b0: FloatArray
    discriminant: FloatArray
    roll_yaw_damped: NDArray[np.bool_]
    pitch_damped: NDArray[np.bool_]
    locked_roll_stiffness: FloatArray
    locked_yaw_stiffness: FloatArray


class _Batch(NamedTuple):
    shape: tuple[int, ...]
    moments: FloatArray  # (N, 3)
    h: FloatArray  # (N,)
    axis: NDArray[np.int64]  # (n,)
    inertia: FloatArray  # (n, N)
    damping: FloatArray  # (n, N), over Ω
    valid: NDArray[np.bool_]  # (N,)


def _batch(moments: ArrayLike, wheel_momentum: ArrayLike, dampers: RingDampers | None) -> _Batch:
    m = np.asarray(moments, dtype=np.float64)
    h = np.asarray(wheel_momentum, dtype=np.float64)
    n = 0 if dampers is None else dampers.n_rings
    ring_shape: tuple[int, ...] = ()
    if dampers is not None and dampers.inertia.shape[1] != 1:
        ring_shape = (dampers.inertia.shape[1],)
    shape = np.broadcast_shapes(m.shape[:-1], h.shape, ring_shape)
    size = int(np.prod(shape))
    mm = np.broadcast_to(m, (*shape, 3)).reshape(size, 3)
    hh = np.broadcast_to(h, shape).reshape(size)
    if dampers is None:
        axis = np.zeros(0, dtype=np.int64)
        j = c = np.zeros((0, size))
    else:
        axis = dampers.axis
        lead = (1,) * max(len(shape) - 1, 0)

        def per_case(v: FloatArray) -> FloatArray:
            # (n, B) -> (n, N): B = 1 for every case, else B is the batch's last axis.
            v = v.reshape(n, *lead, v.shape[1]) if shape else v.reshape(n)
            return np.broadcast_to(v, (n, *shape)).reshape(n, size)

        j, c = per_case(dampers.inertia), per_case(dampers.damping)
    with np.errstate(invalid="ignore"):
        valid = np.all(np.isfinite(mm), axis=-1) & np.isfinite(hh) & np.all(mm > 0.0, axis=-1)
        for a in range(3):
            valid &= mm[:, a] - j[axis == a].sum(axis=0) > 0.0
    return _Batch(shape, mm, hh, axis, np.asarray(j, np.float64), np.asarray(c, np.float64), valid)


def _totals(b: _Batch) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
    """Per axis (3, N): all rings' J, the free rings' J, and whether a damped ring is on it."""
    size = b.moments.shape[0]
    j_all, j_free = np.zeros((3, size)), np.zeros((3, size))
    damped = np.zeros((3, size), dtype=bool)
    for k, a in enumerate(b.axis.tolist()):
        free = b.damping[k] == 0.0
        j_all[a] += b.inertia[k]
        j_free[a] += np.where(free, b.inertia[k], 0.0)
        damped[a] |= ~free
    return j_all, j_free, damped


def _conditions(b: _Batch) -> SystemConditions:
    i1, i2, i3 = b.moments[:, 0], b.moments[:, 1], b.moments[:, 2]
    j_all, j_free, damped = _totals(b)
    ry_damped = damped[0] | damped[2]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        red1, red3 = i1 - j_all[0], i3 - j_all[2]
        k11 = 4.0 * (i2 - i3) + b.h + j_free[2]
        k33 = i2 - i1 + b.h + j_free[0]
        a = k11 / (4.0 * red1)
        c = k33 / red3
        g = red1 + red3 - i2 - b.h
        b1 = 4.0 * a + c + g * g / (red1 * red3)
        b0 = 4.0 * a * c
        no_rings = (j_all[0] == 0.0) & (j_all[2] == 0.0)
        disc = b1 * b1 - 4.0 * b0
        if np.any(no_rings):
            # Without rings on b1 and b3: the wheel map's own conditions, so that the
            # verdict and the map agree cell for cell (and the rigid ones at h = 0).
            # The plane's form is 0/0 at the corner k_R = k_Y = 1 with a wheel (a flat
            # plate, I2 = I1 + I3, whose moments the ratios do not fix): there the
            # moments' form above stands.
            kr, ky = k_ratios(i1[no_rings], i2[no_rings], i3[no_rings])
            w = wheel_conditions(kr, ky, b.h[no_rings] / i2[no_rings])
            keep = np.all(np.isfinite(np.stack(w)), axis=0)
            plane = np.flatnonzero(no_rings)[keep]
            for target, value in zip((a, c, b1, b0, disc), w, strict=True):
                target[plane] = value[keep]
        nan = np.where(ry_damped, np.nan, 1.0)
        kp = k_pitch(i1, i2, i3)
        a_locked = a - j_free[2] / (4.0 * red1)
        c_locked = c - j_free[0] / red3
    bad = ~b.valid
    p, a, c, b1, b0, disc, a_locked, c_locked = (
        np.where(bad, np.nan, x)
        for x in (kp, a, c, b1 * nan, b0 * nan, disc * nan, a_locked, c_locked)
    )
    return SystemConditions(p, a, c, b1, b0, disc, ry_damped, damped[1], a_locked, c_locked)


def system_conditions(
    moments: ArrayLike, wheel_momentum: ArrayLike = 0.0, dampers: RingDampers | None = None
) -> SystemConditions:
    """Return the closed-form condition values of gyrostats (the module notes' A, C, b1, b0).

    Parameters
    ----------
    moments, wheel_momentum, dampers
        As for :func:`system_modes`.

    Returns
    -------
    SystemConditions
        Each of the batch shape.

    Examples
    --------
    The issue's body with a free 60 kg m² ring on yaw: the free ring adds its J to the
    roll stiffness, and ``A C < 0`` (a real root):

    >>> d = RingDampers([2], [60.0], [0.0])
    >>> c = system_conditions([150.0, 99.0, 102.0], 0.0, d)
    >>> float(c.roll_stiffness), round(float(c.yaw_stiffness), 6)
    (0.08, -1.214286)
    """
    b = _batch(moments, wheel_momentum, dampers)
    return SystemConditions._make(np.asarray(x).reshape(b.shape) for x in _conditions(b))


def _principal_root(lam2: ComplexArray) -> ComplexArray:
    # Re >= 0, and +i sqrt|x| on the negative real axis (clear a −0.0 imaginary part).
    return np.asarray(np.sqrt(lam2.real + 1j * (lam2.imag + 0.0)), dtype=np.complex128)


def _pair(lam2: ComplexArray) -> ComplexArray:
    r = _principal_root(lam2)
    return np.stack([r, -r], axis=-1)


def _order(values: ComplexArray) -> ComplexArray:
    # Largest real part first, then Im >= 0 first (along the last axis).
    idx = np.lexsort((-values.imag, -values.real), axis=-1)
    return np.take_along_axis(values, idx, axis=-1)


def _pitch_matrix(
    b: _Batch, cases: NDArray[np.intp], rings: list[int], red2: FloatArray
) -> FloatArray:
    i1, i3 = b.moments[cases, 0], b.moments[cases, 2]
    s = 2 + len(rings)
    a = np.zeros((cases.size, s, s))
    a[:, 0, 1] = 1.0
    w2 = np.zeros((cases.size, s))
    w2[:, 0] = -3.0 * (i1 - i3)
    for r, k in enumerate(rings):
        w2[:, 2 + r] = b.damping[k, cases]
    w2 /= red2[cases, None]
    a[:, 1, :] = w2
    for r, k in enumerate(rings):
        a[:, 2 + r, :] = -w2
        a[:, 2 + r, 2 + r] -= b.damping[k, cases] / b.inertia[k, cases]
    return a


def _roll_yaw_matrix(
    b: _Batch,
    cases: NDArray[np.intp],
    rings: list[int],
    red: tuple[FloatArray, FloatArray],
    j_free: FloatArray,
) -> FloatArray:
    # State (ψ, φ, ψ', φ', ρ_r...): δω1 = φ' + ψ, δω3 = ψ' − φ (the module notes).
    i1, i2, i3 = (b.moments[cases, i] for i in range(3))
    h = b.h[cases]
    s = 4 + len(rings)
    dw1, dw3 = np.zeros(s), np.zeros(s)
    dw1[[3, 0]] = 1.0
    dw3[2], dw3[1] = 1.0, -1.0
    w1 = (i2 - i3 + h + j_free[2, cases])[:, None] * dw3
    w1[:, 1] -= 3.0 * (i2 - i3)
    w3 = (i1 - i2 - h - j_free[0, cases])[:, None] * dw1
    for r, k in enumerate(rings):
        jk, ck = b.inertia[k, cases], b.damping[k, cases]
        if b.axis[k] == 0:
            w1[:, 4 + r] += ck
            w3[:, 4 + r] += jk
        else:
            w1[:, 4 + r] -= jk
            w3[:, 4 + r] += ck
    w1 /= red[0][cases, None]
    w3 /= red[1][cases, None]
    a = np.zeros((cases.size, s, s))
    a[:, 0, 2] = 1.0
    a[:, 1, 3] = 1.0
    a[:, 2, :] = w3
    a[:, 2, 3] += 1.0
    a[:, 3, :] = w1
    a[:, 3, 2] -= 1.0
    for r, k in enumerate(rings):
        a[:, 4 + r, :] = -(w1 if b.axis[k] == 0 else w3)
        a[:, 4 + r, 4 + r] -= b.damping[k, cases] / b.inertia[k, cases]
    return a


def _labelled(a: FloatArray, body: int, coupling: FloatArray) -> tuple[ComplexArray, ComplexArray]:
    """Roots of a damped subsystem: (body roots (G, body), ring roots (G, s − body)).

    A root belongs to a ring when its ring states' participation is among the largest:
    the participation of state k in mode i is ``|w_ik v_ki|`` (left and right
    eigenvectors, ``W = V⁻¹``), independent of how each state is scaled (Pérez-Arriaga,
    Verghese and Schweppe, IEEE Trans. PAS 101, 1982). It depends on the coordinates: a
    ring slow against the body (``c/J <= 1``, over Ω) barely follows the body's motion,
    so its state is its absolute rate ``p = ρ + δω_a`` (``coupling`` holds the rows of
    ``δω_a`` added, zero for a fast ring, whose state is its relative spin ρ).
    """
    values, vectors = np.linalg.eig(a)
    vectors = vectors + coupling @ vectors
    try:
        left = np.linalg.inv(vectors)
    except np.linalg.LinAlgError:  # a defective matrix: label by eigenvalue order only
        left = np.zeros_like(vectors)
    part = np.abs(left * np.swapaxes(vectors, -1, -2))  # (G, mode i, state k)
    total = part.sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        ring = np.where(total > 0.0, part[..., body:].sum(axis=-1) / total, 0.0)
    idx = np.argsort(ring, axis=-1, kind="stable")
    values = np.take_along_axis(values, idx, axis=-1)
    # A conjugate pair is one mode: where the cut splits one, its other member joins
    # the body and the body's most ring-like real root goes to the rings (the body's
    # other roots are an odd count, so one of them is real).
    last, first = values[:, body - 1], values[:, body]
    split = (last.imag != 0.0) & (np.abs(last - first.conj()) <= 1e-12 * np.abs(last))
    for g in np.flatnonzero(split):
        real = np.flatnonzero(values[g, : body - 1].imag == 0.0)
        if real.size:
            k = int(real[-1])
            values[g, k:body], values[g, body] = values[g, k + 1 : body + 1], values[g, k]
    return values[:, :body], values[:, body:]


def _coupling(b: _Batch, cases: NDArray[np.intp], rings: list[int], body: int) -> FloatArray:
    # Rows adding δω_a to the state of each slow ring (see _labelled).
    s = body + len(rings)
    e = np.zeros((cases.size, s, s))
    for r, k in enumerate(rings):
        slow = b.damping[k, cases] <= b.inertia[k, cases]
        if body == 2:
            columns = [(1, 1.0)]  # δω2 = θ'
        elif b.axis[k] == 0:
            columns = [(3, 1.0), (0, 1.0)]  # δω1 = φ' + ψ
        else:
            columns = [(2, 1.0), (1, -1.0)]  # δω3 = ψ' − φ
        for col, value in columns:
            e[:, body + r, col] = np.where(slow, value, 0.0)
    return e


class _Damped(NamedTuple):
    """One damped subsystem of some cases: its state matrices, and which are finite."""

    sub: str  # "pitch" or "roll-yaw"
    body: int  # its body roots: 2 for pitch, 4 for roll-yaw
    cases: NDArray[np.intp]
    rings: list[int]  # its damped rings, one damping pattern for all of ``cases``
    a: FloatArray  # (len(cases), m, m)
    finite: NDArray[np.bool_]  # (len(cases),)


def _damped_subsystems(
    b: _Batch, ok: NDArray[np.bool_], red: FloatArray, j_free: FloatArray
) -> Iterator[_Damped]:
    """Yield the state matrices of each subsystem with a damped ring, one group per pattern.

    Cases are grouped by which of the subsystem's rings are damped (bit r for ring r),
    found by counting rather than sorting: the order of the groups changes no case's
    matrix, and ``eigvals`` of a stack is that of each matrix alone.
    """
    n = b.axis.size
    axes = b.axis.tolist()
    for sub, axis_set, body in (("pitch", (1,), 2), ("roll-yaw", (0, 2), 4)):
        mine = [k for k in range(n) if axes[k] in axis_set]
        if not mine:
            continue
        mask = b.damping[mine] > 0.0  # (len(mine), N): which of them are damped
        run = ok & mask.any(axis=0)
        if not np.any(run):
            continue
        cases_all = np.flatnonzero(run)
        bits = (mask[:, run].astype(np.int64) << np.arange(len(mine))[:, None]).sum(axis=0)
        patterns = np.flatnonzero(np.bincount(bits)).tolist()
        for pattern in patterns:
            cases = cases_all if len(patterns) == 1 else cases_all[bits == pattern]
            rings = [k for r, k in enumerate(mine) if pattern >> r & 1]
            with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
                if sub == "pitch":
                    a = _pitch_matrix(b, cases, rings, red[:, 1])
                else:
                    a = _roll_yaw_matrix(b, cases, rings, (red[:, 0], red[:, 2]), j_free)
            yield _Damped(sub, body, cases, rings, a, np.all(np.isfinite(a), axis=(-1, -2)))


def system_modes(
    moments: ArrayLike,
    wheel_momentum: ArrayLike = 0.0,
    dampers: RingDampers | None = None,
    *,
    labelled: bool = True,
) -> SystemModes:
    """Return every root of gyrostats' linear systems, over Ω, labelled by mode.

    Parameters
    ----------
    moments : array_like, shape (..., 3)
        Principal moments (I1, I2, I3) on (o1, o2, o3), rings included.
    wheel_momentum : array_like
        h/Ω (unit of the moments), broadcast against the batch shape.
    dampers : RingDampers, optional
        Rings (J and c/Ω, shape (n, B)), as
        :func:`~ggstab.core.motion.linear.linear_system_from_moments` takes them:
        B = 1 applies to every case, else B broadcasts against the batch's last axis.

    labelled : bool
        False skips the eigenvectors that label a damped subsystem's roots: the roots
        are then right but the body's and rings' roots of a damped subsystem are not
        told apart (enough for :attr:`SystemModes.max_growth`, and faster).

    Returns
    -------
    SystemModes
        Of shape (..., 6 + n); NaN where the moments are not a body (not finite, not
        positive, or rings as heavy as the body about their axis).

    Notes
    -----
    Pitch and roll–yaw are solved apart (they decouple exactly). Without a damped ring
    on a subsystem its roots are the closed form of the module notes (a free ring's
    root is exactly 0). With one, they are ``eig`` of the subsystem with the free rings
    removed (their zero roots are exact and known, so they are not computed); the roots
    whose ring states participate most are the rings', the others the body's, and the
    four roll–yaw roots go to roll-yaw-1 and roll-yaw-2 by ascending frequency (then
    descending |Re|), which is the closed form's naming (roll-yaw-1 the ``+√Δ``
    branch) on the imaginary axis.

    Examples
    --------
    The issue's body with a free 60 kg m² ring on yaw: a real root of 0.6545 Ω.

    >>> d = RingDampers([2], [60.0], [0.0])
    >>> s = system_modes([150.0, 99.0, 102.0], 0.0, d)
    >>> round(float(s.max_growth), 4), [MODE_NAMES[i] for i in s.names[[0, 2, 4, 6]]]
    (0.6545, ['pitch', 'roll-yaw-1', 'roll-yaw-2', 'ring'])
    """
    b = _batch(moments, wheel_momentum, dampers)
    n = b.axis.size
    size = b.moments.shape[0]
    cond = _conditions(b)
    j_all, j_free, _ = _totals(b)
    red = b.moments - j_all.T  # (N, 3) the platform
    roots = np.full((size, 6 + n), np.nan + 0j, dtype=np.complex128)
    ok = b.valid
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        # Closed forms: undamped pitch and roll–yaw.
        p_cf = ok & ~cond.pitch_damped
        lam2 = (-3.0 * ((b.moments[:, 0] - b.moments[:, 2]) / red[:, 1])).astype(np.complex128)
        roots[p_cf, 0:2] = _pair(lam2[p_cf])
        ry_cf = ok & ~cond.roll_yaw_damped
        plus, minus = biquadratic_lambda_squared(
            cond.b1[ry_cf], cond.b0[ry_cf], cond.discriminant[ry_cf]
        )
        roots[ry_cf, 2:4] = _pair(plus)
        roots[ry_cf, 4:6] = _pair(minus)
    ring_roots = np.zeros((size, n), dtype=np.complex128)  # a free ring's root is 0
    ring_roots[~ok] = np.nan
    for sub, body, cases, rings, a, finite in _damped_subsystems(b, ok, red, j_free):
        cases, a = cases[finite], a[finite]
        if cases.size:
            if labelled:
                body_roots, own = _labelled(a, body, _coupling(b, cases, rings, body))
            else:
                values = np.asarray(np.linalg.eigvals(a), dtype=np.complex128)
                body_roots, own = values[:, :body], values[:, body:]
            ring_roots[cases[:, None], np.array(rings)[None, :]] = own
            if sub == "pitch":
                roots[cases, 0:2] = _order(body_roots)
            else:
                key = np.lexsort((-np.abs(body_roots.real), np.abs(body_roots.imag)), axis=-1)
                body_roots = np.take_along_axis(body_roots, key, axis=-1)
                roots[cases, 2:4] = _order(body_roots[:, :2])
                roots[cases, 4:6] = _order(body_roots[:, 2:])
    roots[:, 6:] = _order(ring_roots)
    roots[~ok] = np.nan
    names = np.broadcast_to(
        np.array([0, 0, 1, 1, 2, 2] + [RING_MODE] * n, dtype=np.int8), (*b.shape, 6 + n)
    )
    r = roots.reshape(*b.shape, 6 + n)
    return SystemModes(r, names, np.abs(r.imag), np.asarray(r.real, dtype=np.float64))


def max_growth(
    moments: ArrayLike, wheel_momentum: ArrayLike = 0.0, dampers: RingDampers | None = None
) -> FloatArray:
    """Return ``system_modes(...).max_growth``, the largest real part over Ω, more cheaply.

    The same roots, computed the same way (the closed forms, and ``eigvals`` of the same
    matrices where a ring is damped), but only their largest real part is kept: no
    labels, no ordering. A root pair ``±r`` of a closed form contributes ``|Re r|``,
    and a free ring its exact 0. Equal to :func:`system_modes`' (up to the sign of a
    zero); NaN where the moments are not a body.

    Examples
    --------
    >>> d = RingDampers([2], [60.0], [0.0])
    >>> round(float(max_growth([150.0, 99.0, 102.0], 0.0, d)), 4)
    0.6545
    """
    return lazy_growth(moments, wheel_momentum, dampers)[0]


def lazy_growth(
    moments: ArrayLike,
    wheel_momentum: ArrayLike = 0.0,
    dampers: RingDampers | None = None,
    needed: Callable[[SystemConditions], NDArray[np.bool_]] | None = None,
) -> tuple[FloatArray, SystemConditions]:
    """Return :func:`max_growth` where ``needed`` says so, and the conditions.

    ``needed`` maps the conditions (:func:`system_conditions`') to the bodies whose
    damped subsystems' roots are wanted (all by default); elsewhere the growth is that
    of the closed-form roots alone (and NaN exactly where :func:`max_growth`'s is): the
    verdict (:func:`~ggstab.core.gyrostat.verdict.gyrostat_codes`) skips the
    ``eigvals`` of bodies that the closed forms already decide.
    """
    b = _batch(moments, wheel_momentum, dampers)
    n = b.axis.size
    cond = _conditions(b)
    need = b.valid if needed is None else b.valid & np.asarray(needed(cond))
    j_all, j_free, _ = _totals(b)
    red = b.moments - j_all.T  # (N, 3) the platform
    ok = b.valid
    growth = np.where(ok, -np.inf, np.nan)
    if n:
        # A free ring's root is exactly 0.
        growth[ok & np.any(b.damping == 0.0, axis=0)] = 0.0
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        p_cf = ok & ~cond.pitch_damped
        lam2 = (-3.0 * ((b.moments[:, 0] - b.moments[:, 2]) / red[:, 1])).astype(np.complex128)
        growth[p_cf] = np.maximum(growth[p_cf], np.abs(_principal_root(lam2[p_cf]).real))
        ry_cf = ok & ~cond.roll_yaw_damped
        plus, minus = biquadratic_lambda_squared(
            cond.b1[ry_cf], cond.b0[ry_cf], cond.discriminant[ry_cf]
        )
        growth[ry_cf] = np.maximum(
            growth[ry_cf],
            np.maximum(np.abs(_principal_root(plus).real), np.abs(_principal_root(minus).real)),
        )
    for damped in _damped_subsystems(b, ok, red, j_free):
        cases, a, finite = damped.cases, damped.a, damped.finite
        growth[cases[~finite]] = np.nan  # system_modes leaves their roots NaN
        keep = finite & need[cases]
        cases, a = cases[keep], a[keep]
        if cases.size:
            values = np.asarray(np.linalg.eigvals(a), dtype=np.complex128)
            growth[cases] = np.maximum(growth[cases], values.real.max(axis=-1))
    shaped = SystemConditions._make(np.asarray(x).reshape(b.shape) for x in cond)
    return np.asarray(growth.reshape(b.shape), dtype=np.float64), shaped
