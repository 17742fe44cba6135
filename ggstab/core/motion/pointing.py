"""Pointing of a spacecraft about the gravity-gradient equilibria, and what a run did.

Conventions (docs/theory.md, Conventions): ``C = [BO]``, ``C[i, j] = b_i · o_j``, with
o1 along-track, o2 the orbit normal and o3 the zenith; arrays put the matrix axes
first (shape ``(3, 3, ...)``). Runs are in the principal axes as flown, so the attitude
to fly (the upright equilibrium) is ``C = 1`` and b1, b2, b3 are the roll, pitch and
yaw axes as flown.

The equilibria
--------------
A rigid body in a circular orbit is in relative equilibrium exactly where its principal
axes lie along the orbit axes (Hughes, *Spacecraft Attitude Dynamics*, Wiley 1986,
sec. 9.2): ``C`` is a signed permutation matrix of determinant +1, 24 attitudes
(:data:`EQUILIBRIA`). The gravity-gradient torque ``3Ω² r̂ × (I r̂)`` and the orbit-rate
terms are even in each axis' sign, so the four with the flown axes on their own orbit
axes (the identity and 180° about each principal axis: :data:`MIRRORS`) have identical
dynamics: an inverted start librates about the inverted equilibrium exactly as an
upright one does (the inertia tensor is unchanged by flipping two principal axes;
Hughes, sec. 9.2, and docs/commands/simulate.md, "Starts and tip-off rates"). A pitch
wheel breaks this symmetry except for the 180° pitch mirror, which keeps the wheel
along +o2 (:func:`same_linear_theory`).

Pointing relative to an equilibrium ``E``
------------------------------------------
``D = Eᵀ C`` is the attitude relative to ``E`` (``D = 1`` at ``E``). The body axis that
``E`` puts on the zenith is then measured by ``D33``, the one on the orbit normal by
``D22``:

    cone = arccos(D33) = atan2(√(D13² + D23²), D33),
    normal = arccos(D22) = atan2(√(D12² + D32²), D22),
    rotation about the vertical = atan2(D12 − D21, D11 + D22)

The last is the twist angle of the swing–twist decomposition about o3: with Euler
parameters ``(q0, q)`` of ``D``, ``D12 − D21 = 4 q0 q3`` and ``D11 + D22 = 2(q0² − q3²)``
(Schaub and Junkins, *Analytical Mechanics of Space Systems*, eq. 3.98), so the angle
is ``2 atan2(q3, q0)`` wrapped to (−π, π]: the rotation left after the shortest turn that
brings the vertical axis back onto the zenith. For a pure yaw it is the yaw angle.

What a run did (:func:`classify_motion`)
----------------------------------------
An axis "stays in its hemisphere" while the cosine of its angle from where the
starting equilibrium puts it stays strictly positive (90° exactly is out):

* ``librating``: all three axes of the starting equilibrium stayed in their
  hemispheres over the whole run.
* ``yaw-free``: the vertical axis stayed in its hemisphere, but the body turned about
  it beyond 90° (a spin or drift about the boom).
* ``flipped``: the vertical axis left its hemisphere, and one body axis stayed in the
  zenith hemisphere to the end, for at least one orbit (:data:`HELD_TAU`, τ span 2π)
  and a quarter of the run (:data:`HELD_FRACTION`) after it became the axis nearest
  the zenith: the body is held about another equilibrium (or was recaptured), one
  that can hold it (:func:`can_hold`: near an unstable one it only lingers, tumbling).
* ``tumbling``: none of these, or the integration failed.
* ``undecided``: the integrator stopped on its step budget before the vertical axis
  left its hemisphere: a resource limit, never a physical class.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ggstab.core.types import BoolArray, FloatArray


class Motion(IntEnum):
    """What a run did, relative to its starting equilibrium (:func:`classify_motion`)."""

    LIBRATING = 0
    YAW_FREE = 1
    FLIPPED = 2
    TUMBLING = 3
    UNDECIDED = 4


#: The values written in JSON and CSV, indexed by :class:`Motion`.
MOTION_NAMES = ("librating", "yaw-free", "flipped", "tumbling", "undecided")

#: A final stretch held about one vertical axis must last this long in τ = Ω t (one
#: orbit) to count as held: shorter, a slow tumble passing near an equilibrium would be
#: taken for a capture.
HELD_TAU = 2.0 * math.pi
#: ... and at least this share of the run: a chaotic tumble can linger a few orbits with
#: one axis up (a roll–yaw oscillatory body held one for 2.6 of 20 orbits), while a body
#: captured without damping stays captured.
HELD_FRACTION = 0.25
#: Rounding allowed on the held span (a run of exactly one orbit is one orbit).
_SPAN_TOLERANCE = 1e-9
#: Traces within this of the largest are a tie (broken towards the first equilibrium).
_TIE = 1e-12

#: Flown axis names of b1, b2, b3.
AXIS_NAMES = ("roll", "pitch", "yaw")


def _equilibria() -> NDArray[np.float64]:
    # The four mirrors first (identity, then 180° about roll, pitch, yaw), then the
    # other 20 in a fixed order: a tie in distance goes to the earlier one.
    mirrors = [np.diag(d) for d in ((1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1))]
    others = []
    for perm in itertools.permutations(range(3)):
        if perm == (0, 1, 2):
            continue
        for signs in itertools.product((1, -1), repeat=3):
            m = np.zeros((3, 3))
            for row, col in enumerate(perm):
                m[row, col] = signs[row]
            if np.linalg.det(m) > 0.0:
                others.append(m)
    return np.array([*mirrors, *others], dtype=np.float64)


#: The 24 gravity-gradient equilibria ``C = E`` (shape (24, 3, 3)), upright first.
EQUILIBRIA: NDArray[np.float64] = _equilibria()
#: Indices of the upright equilibrium and its three mirrors (identical rigid dynamics).
MIRRORS = (0, 1, 2, 3)
#: Index of the upright equilibrium (``C = 1``).
UPRIGHT = 0
#: Index of the 180° pitch mirror, the one a pitch wheel keeps equivalent.
PITCH_MIRROR = 2


def equilibrium_matrix(index: ArrayLike) -> FloatArray:
    """Return ``E`` of each equilibrium index with the matrix axes first: (3, 3, ...)."""
    return np.moveaxis(EQUILIBRIA[np.asarray(index, dtype=np.intp)], (-2, -1), (0, 1))


def same_linear_theory(index: ArrayLike, rigid: ArrayLike) -> BoolArray:
    """Return whether the dynamics about an equilibrium are upright's, exactly.

    About a mirror ``E`` (diagonal, two signs flipped) the frame ``Eᵀ``-turned from the
    body is a body frame too, with the same diagonal inertia: the body's motion
    relative to ``E`` obeys the very equations of its motion relative to upright
    (gravity gradient, orbit rate, an elliptic orbit's forcing), and a ring damper on
    a flipped axis only has its relative spin's sign flipped. A pitch wheel's
    momentum ``h b2`` is reversed in that frame by the roll and yaw mirrors (not by the
    pitch mirror, which keeps b2): with a wheel only upright and the 180° pitch mirror
    share upright's dynamics. The other 20 equilibria put other principal moments on
    the orbit axes: other dynamics (Hughes, *Spacecraft Attitude Dynamics*, sec. 9.2:
    the stability of each of the 24 is that of its own moments on the orbit axes).

    Parameters
    ----------
    index : array_like of int
        Equilibrium indices.
    rigid : array_like of bool
        The body has no pitch wheel (zero momentum); broadcast against ``index``.
    """
    index = np.asarray(index, dtype=np.intp)
    mirror = np.isin(index, MIRRORS)
    upright_or_pitch = (index == UPRIGHT) | (index == PITCH_MIRROR)
    return np.asarray(upright_or_pitch | (mirror & np.asarray(rigid, dtype=bool)), dtype=bool)


def start_equilibrium(c: ArrayLike, rigid: ArrayLike) -> NDArray[np.intp]:
    """Return the equilibrium a run starting at ``c`` (shape (3, 3, B)) is measured from.

    The nearest of those whose dynamics are the flown ones (:func:`same_linear_theory`:
    upright and its mirrors, upright and the 180° pitch mirror with a pitch wheel). The
    other 20 put other principal axes on the orbit axes: a body started near one of
    them is far from any attitude it librates about as flown, and measuring from it
    would call a 46° libration about upright a departure.

    Parameters
    ----------
    c : array_like, shape (3, 3, B)
    rigid : array_like of bool, shape (B,)
        No pitch wheel.
    """
    rigid = np.asarray(rigid, dtype=bool)
    index = np.arange(len(EQUILIBRIA)).reshape((-1,) + (1,) * rigid.ndim)
    return nearest_equilibrium(c, same_linear_theory(index, rigid))


def principal_angle_from_dcm(d: ArrayLike) -> FloatArray:
    """Return the principal rotation angle (rad, [0, π]) of rotation matrices ``d``.

    ``atan2(|vee(D − Dᵀ)| / 2, (tr D − 1) / 2)`` (Schaub and Junkins, eqs. 3.33–3.34:
    sin Φ and cos Φ from the skew and symmetric parts), accurate at every angle.
    """
    d = np.asarray(d, dtype=np.float64)
    sin = 0.5 * np.sqrt(
        (d[1, 2] - d[2, 1]) ** 2 + (d[2, 0] - d[0, 2]) ** 2 + (d[0, 1] - d[1, 0]) ** 2
    )
    cos = 0.5 * (d[0, 0] + d[1, 1] + d[2, 2] - 1.0)
    return np.asarray(np.arctan2(sin, cos))


def relative_attitude(c: ArrayLike, equilibrium: ArrayLike = UPRIGHT) -> FloatArray:
    """Return ``D = Eᵀ C``, the attitude relative to an equilibrium.

    Parameters
    ----------
    c : array_like, shape (3, 3, ...)
        ``[BO]``.
    equilibrium : array_like of int
        Index into :data:`EQUILIBRIA`, broadcast against the trailing axes of ``c``
        (e.g. shape (B,) for ``c`` of shape (3, 3, K, B)).

    Returns
    -------
    ndarray, shape (3, 3, ...)
        ``D[j, l] = Σ_k E[k, j] C[k, l]``: the identity at the equilibrium.
    """
    c = np.asarray(c, dtype=np.float64)
    e = equilibrium_matrix(equilibrium)
    return np.asarray(np.einsum("kj...,kl...->jl...", e, c))


def pointing_angles(
    c: ArrayLike, equilibrium: ArrayLike = UPRIGHT
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return the cone, the normal angle and the rotation about the vertical (rad).

    Parameters
    ----------
    c : array_like, shape (3, 3, ...)
        ``[BO]``.
    equilibrium : array_like of int
        The equilibrium the angles are measured from (see :func:`relative_attitude`).

    Returns
    -------
    cone, normal, rotation : ndarray, shape (...)
        ``arccos(D33)`` in [0, π]: the angle of the body axis the equilibrium puts on
        the zenith from the zenith (a boom's pointing error); ``arccos(D22)`` in
        [0, π]: the axis it puts on the orbit normal from the normal; and
        ``atan2(D12 − D21, D11 + D22)`` in (−π, π]: the twist about the vertical
        (module docstring).

    Examples
    --------
    A 30° yaw turns about the vertical: the cone is zero.

    >>> import numpy as np
    >>> from ggstab.core.motion.attitude import dcm_from_quaternion, quaternion_from_euler321
    >>> c = dcm_from_quaternion(quaternion_from_euler321(np.radians(30.0), 0.0, 0.0))
    >>> [round(float(np.degrees(a)), 6) for a in pointing_angles(c)]
    [0.0, 30.0, 30.0]
    """
    d = relative_attitude(c, equilibrium)
    # arccos(x) loses half the digits near 0 (1e-8 rad at x = 1): the same angle from
    # the column's other components, atan2(sin, cos), keeps them all.
    cone = np.arctan2(np.hypot(d[0, 2], d[1, 2]), d[2, 2])
    normal = np.arctan2(np.hypot(d[0, 1], d[2, 1]), d[1, 1])
    rotation = np.arctan2(d[0, 1] - d[1, 0], d[0, 0] + d[1, 1])
    return np.asarray(cone), np.asarray(normal), np.asarray(rotation)


def hemisphere_cosines(c: ArrayLike, equilibrium: ArrayLike = UPRIGHT) -> FloatArray:
    """Return the cosine of each equilibrium axis' angle from where it belongs.

    Returns
    -------
    ndarray, shape (3, ...)
        ``(D11, D22, D33)`` of :func:`relative_attitude`: along-track, normal and
        vertical; an axis is in its hemisphere while its cosine is positive.
    """
    d = relative_attitude(c, equilibrium)
    return np.stack([d[0, 0], d[1, 1], d[2, 2]])


def nearest_equilibrium(c: ArrayLike, among: ArrayLike | None = None) -> NDArray[np.intp]:
    """Return the index of the equilibrium nearest each attitude in rotation angle.

    The rotation from ``E`` to ``C`` has angle ``arccos((tr(Eᵀ C) − 1) / 2)``
    (Schaub and Junkins, eq. 3.33), smallest where the trace is largest; traces within
    1e-12 of the largest are a tie, broken towards the earlier index (upright first,
    then its mirrors).

    Parameters
    ----------
    c : array_like, shape (3, 3, ...)
    among : array_like of bool, shape (24, ...), optional
        The equilibria to choose from (broadcast against the trailing axes of ``c``;
        default all). A start is measured from the nearest with the flown dynamics
        (:func:`same_linear_theory`), where a body started 46° from upright still
        librates about upright, not about the quarter-turned equilibrium nearer it.

    Returns
    -------
    ndarray of int, shape (...)
    """
    c = np.asarray(c, dtype=np.float64)
    trace = np.einsum("ekj,kj...->e...", EQUILIBRIA, c)
    if among is not None:
        trace = np.where(np.asarray(among, dtype=bool), trace, -np.inf)
    best = np.max(trace, axis=0)
    return np.asarray(np.argmax(trace >= best - _TIE, axis=0), dtype=np.intp)


def vertical_axis(index: ArrayLike) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
    """Return the body axis (0, 1, 2) an equilibrium puts on the vertical, and its sign.

    Sign +1: on the zenith; −1: on the nadir.
    """
    column = EQUILIBRIA[np.asarray(index, dtype=np.intp)][..., :, 2]
    axis = np.argmax(np.abs(column), axis=-1)
    sign = np.take_along_axis(column, axis[..., None], axis=-1)[..., 0]
    return np.asarray(axis, dtype=np.intp), np.asarray(sign, dtype=np.float64)


def equilibrium_name(index: int) -> str:
    """Return a designer's name of an equilibrium, in the flown axes.

    Examples
    --------
    >>> [equilibrium_name(k) for k in MIRRORS]
    ['upright', 'inverted (180° about the roll axis)', 'inverted (180° about the pitch axis)', 'yawed 180°']
    >>> equilibrium_name(9), equilibrium_name(16)
    ('yawed 90° (roll axis along the orbit normal)', 'roll axis on the zenith, yaw axis along the orbit normal')
    """  # noqa: E501
    if index == UPRIGHT:
        return "upright"
    if index in MIRRORS:
        about = AXIS_NAMES[int(np.argmax(np.diag(EQUILIBRIA[index]) > 0.0))]
        if about == "yaw":
            return "yawed 180°"
        return f"inverted (180° about the {about} axis)"
    e = EQUILIBRIA[index]
    up, normal = int(np.argmax(np.abs(e[:, 2]))), int(np.argmax(np.abs(e[:, 1])))
    along = (
        f"{AXIS_NAMES[normal]} axis {'along' if e[normal, 1] > 0 else 'against'} the orbit normal"
    )
    if AXIS_NAMES[up] == "yaw":  # a quarter turn about the vertical of upright or inverted
        if e[up, 2] < 0.0:
            return f"inverted ({along})"
        return f"yawed {'90' if e[0, 1] > 0 else '−90'}° ({along})"
    return f"{AXIS_NAMES[up]} axis on the {'zenith' if e[up, 2] > 0 else 'nadir'}, {along}"


def can_hold(
    index: ArrayLike, moments: ArrayLike, damped: ArrayLike, wheel: ArrayLike
) -> BoolArray:
    """Return whether an equilibrium can hold a body: a flip may end about it.

    An equilibrium puts the principal moments on the orbit axes in its own order; the
    body stays near it only where that arrangement is linearly stable (Lagrange, or
    DeBra–Delp without dissipation: Kelvin–Tait–Chetaev, docs/theory.md). Near any other
    a body only lingers, as a slow pass through a saddle does. With a pitch wheel only
    the equilibria that keep its axis on the orbit normal are equilibria at all.

    Parameters
    ----------
    index : array_like of int, shape (B,)
        Equilibria (:data:`EQUILIBRIA`).
    moments : array_like, shape (B, 3)
        Principal moments on (o1, o2, o3) as flown (b1, b2, b3).
    damped : array_like of bool, shape (B,)
        The body has a ring of non-zero damping.
    wheel : array_like of bool, shape (B,)
        The body has a pitch wheel of non-zero momentum.
    """
    from ggstab.core.rigid.classifier import classify
    from ggstab.core.rigid.regions import Region, is_stable

    e = EQUILIBRIA[np.asarray(index, dtype=np.intp)]  # (B, 3 body, 3 orbit)
    moments = np.asarray(moments, dtype=np.float64)
    on = np.argmax(np.abs(e), axis=1)  # the body axis on each orbit axis: (B, 3)
    j = np.take_along_axis(moments, on, axis=1)
    j1, j2, j3 = j[:, 0], j[:, 1], j[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        region = classify((j2 - j1) / j3, (j2 - j3) / j1, k_P=(j1 - j3) / j2)
    stable = is_stable(region) & ~(np.asarray(damped, dtype=bool) & (region != Region.LAGRANGE))
    return np.asarray(stable & (~np.asarray(wheel, dtype=bool) | (on[:, 1] == 1)), dtype=bool)


def holding_equilibrium(
    index: ArrayLike,
    final_c: ArrayLike,
    moments: ArrayLike,
    damped: ArrayLike,
    wheel: ArrayLike,
) -> tuple[NDArray[np.intp], BoolArray]:
    """Return the equilibrium that holds a body about its held vertical axis, if any.

    A flip is judged by the body axis that held the zenith hemisphere; the equilibrium
    nearest the last sample may be an unstable one the large libration passes near (a
    rigid body keeps its energy: it swings wide about the stable arrangement). Of the
    four equilibria with the same axis on the zenith (the choice of the normal axis and
    its sign), those that :func:`can_hold` the body are candidates; the nearest of them
    to the last attitude is the one it is held about.

    Parameters
    ----------
    index : array_like of int, shape (B,)
        The equilibrium nearest the last sample (:class:`MotionClass`).
    final_c : array_like, shape (3, 3, B)
        ``[BO]`` at the last sample reached.
    moments, damped, wheel : array_like
        As :func:`can_hold`.

    Returns
    -------
    index : ndarray of int, shape (B,)
        The holding equilibrium (``index`` itself where none holds).
    holds : ndarray of bool, shape (B,)
        Some equilibrium with that vertical axis can hold the body.
    """
    index = np.asarray(index, dtype=np.intp)
    final_c = np.asarray(final_c, dtype=np.float64)
    vertical = EQUILIBRIA[index][:, :, 2]  # (B, 3): the body axis on the zenith, signed
    best = index.copy()
    best_trace = np.full(index.shape, -np.inf)
    for k, e in enumerate(EQUILIBRIA):
        same = np.all(e[:, 2][None, :] == vertical, axis=1)
        ok = same & can_hold(np.full(index.shape, k), moments, damped, wheel)
        trace = np.einsum("ij,ij...->...", e, final_c)
        better = ok & (trace > best_trace)
        best = np.where(better, k, best)
        best_trace = np.where(better, trace, best_trace)
    return np.asarray(best, dtype=np.intp), np.asarray(np.isfinite(best_trace), dtype=bool)


@dataclass(frozen=True)
class MotionClass:
    """What each of B runs did (:func:`classify_motion`).

    Attributes
    ----------
    motion : ndarray of int8, shape (B,)
        :class:`Motion` codes.
    equilibrium : ndarray of int, shape (B,)
        Index into :data:`EQUILIBRIA` of the equilibrium it ends about: the start's
        when it kept its vertical axis (librating, yaw-free, undecided), the nearest
        with the held axis on the zenith when flipped, else the nearest the last
        attitude reached.
    upright : ndarray of bool, shape (B,)
        At the last attitude reached, the yaw axis as flown (the one the attitude to
        fly puts on the zenith) points into the zenith hemisphere: ``C33 > 0``.
    capture_tau : ndarray, shape (B,)
        When flipped, τ at which the axis it ends held about, within its final held
        stretch, first became the axis nearest the zenith (the body arrived in the cell
        it stays in); 0 when librating or yaw-free (it never left), NaN when tumbling
        or undecided.
    """

    motion: NDArray[np.int8]
    equilibrium: NDArray[np.intp]
    upright: BoolArray
    capture_tau: FloatArray


def classify_motion(
    tau: ArrayLike,
    zenith: ArrayLike,
    start: ArrayLike,
    horizontal_held: ArrayLike,
    final_c: ArrayLike,
    success: ArrayLike,
    budget: ArrayLike,
) -> MotionClass:
    """Classify whole runs: librating, yaw-free, flipped, tumbling or undecided.

    Parameters
    ----------
    tau : array_like, shape (K, B)
        Sample times τ = Ω t, increasing.
    zenith : array_like, shape (K, 3, B)
        o3 in body components (column 3 of ``C``) at each sample; NaN after the
        integrator stopped.
    start : array_like of int, shape (B,)
        The starting equilibrium: :func:`nearest_equilibrium` of the start among those
        with the flown dynamics (:func:`start_equilibrium`).
    horizontal_held : array_like of bool, shape (B,)
        The starting equilibrium's along-track and normal axes stayed in their
        hemispheres at every sample (:func:`hemisphere_cosines` rows 0 and 1 positive).
    final_c : array_like, shape (3, 3, B)
        ``[BO]`` at the last sample reached.
    success : array_like of bool, shape (B,)
        The integrator reached the end of the run.
    budget : array_like of bool, shape (B,)
        It stopped on its step budget (else, if not ``success``, it failed).

    Returns
    -------
    MotionClass

    Notes
    -----
    The vertical axis of the start is ``s0 b_i0`` (:func:`vertical_axis`); it holds
    while ``s0 · zenith[i0] > 0``. A run that lost it is ``flipped`` when some signed
    body axis ``s b_i`` (the one held longest; ties go to the one nearest the zenith
    at the end) had ``s · zenith[i] > 0`` at every sample of a final stretch, and
    from the first sample of that stretch where it was the axis nearest the zenith
    (its arrival, the capture time) to the end spans at least :data:`HELD_TAU` (one
    orbit) and :data:`HELD_FRACTION` of the run reached: the body is held about that
    axis. Its equilibrium is the nearest of the
    four that put that axis on the zenith. A run shorter than one orbit after it lost
    its vertical axis is therefore ``tumbling``: it cannot show a hold. A run that kept
    its vertical axis ends about its starting equilibrium.
    """
    tau = np.asarray(tau, dtype=np.float64)
    zenith = np.asarray(zenith, dtype=np.float64)
    start = np.asarray(start, dtype=np.intp)
    horizontal_held = np.asarray(horizontal_held, dtype=bool)
    final_c = np.asarray(final_c, dtype=np.float64)
    success = np.asarray(success, dtype=bool)
    budget = np.asarray(budget, dtype=bool)
    from ggstab.core.motion.samples import classify_pass, share

    n_samples, _, n_cases = zenith.shape
    cases = np.arange(n_cases)
    tau = np.ascontiguousarray(np.broadcast_to(tau, (n_samples, n_cases)))
    zenith = np.ascontiguousarray(zenith)
    axis0, sign0 = vertical_axis(start)
    axis0 = np.ascontiguousarray(axis0, dtype=np.int64)
    sign0 = np.ascontiguousarray(sign0, dtype=np.float64)
    index = np.zeros((3, n_cases), dtype=np.int64)
    flags = np.zeros((3, n_cases), dtype=bool)

    def work(b0: int, b1: int) -> None:
        # Per case, compiled: the rule of the Notes above, one case's samples at a time.
        classify_pass(
            b0, b1, tau, zenith, axis0, sign0, HELD_TAU, HELD_FRACTION, _SPAN_TOLERANCE,
            index, flags,
        )  # fmt: skip

    share(n_cases, work)
    best, captured = index[1], index[2]
    vertical_held, holds = flags[0], flags[2]

    failed = ~success & ~budget
    motion = np.full(n_cases, Motion.TUMBLING, dtype=np.int8)
    motion[vertical_held & ~horizontal_held] = Motion.YAW_FREE
    motion[vertical_held & horizontal_held] = Motion.LIBRATING
    motion[~vertical_held & holds] = Motion.FLIPPED
    motion[failed] = Motion.TUMBLING
    motion[budget & vertical_held] = Motion.UNDECIDED

    capture = np.full(n_cases, np.nan)
    kept = (motion == Motion.LIBRATING) | (motion == Motion.YAW_FREE)
    capture[kept] = 0.0
    flipped = motion == Motion.FLIPPED
    capture[flipped] = tau[captured, cases][flipped]
    final = np.where(np.isfinite(final_c), final_c, 0.0)
    # The equilibrium it ends about: the start's while it kept its vertical axis;
    # after a flip, the nearest of the four with the held axis on the zenith.
    equilibrium = nearest_equilibrium(final)
    equilibrium[vertical_held] = start[vertical_held]
    if np.any(flipped):
        axis, sign = vertical_axis(np.arange(len(EQUILIBRIA)))
        code = axis + 3 * (sign < 0.0)  # the signed axis each equilibrium puts up
        trace = np.einsum("ekj,kjb->eb", EQUILIBRIA, final)
        trace = np.where(code[:, None] == best[None, :], trace, -np.inf)
        top = np.max(trace, axis=0)
        equilibrium[flipped] = np.argmax(trace >= top - _TIE, axis=0)[flipped]
    return MotionClass(
        motion=motion,
        equilibrium=equilibrium,
        upright=np.asarray(final[2, 2] > 0.0, dtype=bool),
        capture_tau=capture,
    )
