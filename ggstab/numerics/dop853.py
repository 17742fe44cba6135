"""Adaptive Dormand–Prince 8(5,3) integration of a batch of independent ODE cases, compiled.

The method is Hairer's DOP853 (Hairer, Nørsett and Wanner, *Solving Ordinary
Differential Equations I*, 2nd ed., Springer, 1993, sec. II.10): 12 stages, the first
same as last, an error estimate combining the 5th- and 3rd-order embedded estimators,
and a 7th-order continuous extension from 3 extra stages. Samples at ``t_eval`` come
from that extension, so they never shorten a step; the step sequence of a case does not
depend on its sample times. The coefficients are Hairer's published tableau, kept with
its citation in :mod:`ggstab.numerics.dop853_tableau` (and checked against the order
conditions by the tests). Step-size control is Hairer's (and scipy's): ``h_new = h ·
clip(0.9 err^(−1/8), 0.2, 10)``, no growth on the step after a rejection, a step reaching
within 1 % of the end stretched to end there, and his initial step (HINIT).

Why not ``scipy.integrate.solve_ivp(method="DOP853")`` on the stacked batch state? It
takes one step size for the whole stack and measures the error as an RMS over all
components, so one case's accuracy is diluted by the others and its trajectory depends
on which cases share its batch. Here every case has its own time, step size, error
estimate, accept/reject decision and initial step.

Why compiled? A step is 12 right-hand-side calls of a few dozen flops each; in numpy, at
batch size 1, every one of those costs microseconds of call overhead. The stepper and the
system's right-hand side (its ``kernel``) are compiled together by numba
(:mod:`ggstab.numerics.compiled`) into one loop per case, and the cases of a batch are
shared among threads (the compiled code releases the GIL).

Determinism. A case is integrated by itself, start to end, by the same compiled code in
whatever batch, chunk or thread it lands: its samples are the same bits alone or among
any others. The arithmetic is IEEE double in the order written (no ``fastmath``): a stage
is ``y + h*(a_i0*k_0 + a_i1*k_1 + ...)`` summed term by term in ascending stage order over
the nonzero coefficients; the error norm adds a case's components in order;
``err**(-1/8)`` is three correctly rounded square roots.

A system is a compiled kernel ``kernel(t, y, p, dydt)`` (writing dy/dt of one case, state
``y`` and parameter row ``p``, into ``dydt``) with a parameter table, one row per case
(:class:`System`).
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from enum import IntEnum
from typing import Any, Final, Protocol

import numpy as np
from numpy.typing import NDArray

from ggstab.numerics import compiled
from ggstab.numerics import dop853_tableau as tableau
from ggstab.numerics.arrays import BoolArray, FloatArray

IntArray = NDArray[np.intp]

__all__ = ["Solution", "Status", "System", "evaluate", "integrate"]


class System(Protocol):
    """An ODE system over a batch of independent cases: y' = f(t, y; p)."""

    @property
    def kernel(self) -> Callable[..., None]:
        """The compiled right-hand side of one case (:func:`ggstab.numerics.compiled.kernel`).

        Called as ``kernel(t, y, p, dydt)`` with ``t`` a float, ``y`` the case's state
        ``(n,)``, ``p`` its row of :attr:`parameters`; it writes dy/dt into ``dydt``
        ``(n,)`` (never aliasing ``y``) and must depend on these arguments only.
        """
        ...

    @property
    def parameters(self) -> FloatArray:
        """``(B, P)`` float64: each case's parameters, one row per case."""
        ...


#: Step attempts (accepted and rejected) a case may take unless the caller says otherwise.
DEFAULT_MAX_STEPS = 100_000


class Status(IntEnum):
    """Outcome of one case (:attr:`Solution.status`)."""

    SUCCESS = 0
    STEP_UNDERFLOW = 1
    NONFINITE = 2
    MAX_STEPS = 3

    @property
    def message(self) -> str:
        """A sentence saying what happened."""
        return _MESSAGES[self]


_MESSAGES: Final = {
    Status.SUCCESS: "reached the end of t_eval",
    Status.STEP_UNDERFLOW: "the step size fell below 10 ulp of t (error test kept failing)",
    Status.NONFINITE: "the state or its derivative became non-finite",
    Status.MAX_STEPS: "exceeded max_steps step attempts",
}
_RUNNING: Final = -1


@dataclass(frozen=True)
class Solution:
    """Trajectories of a batch of cases sampled at ``t_eval``.

    Attributes
    ----------
    y : FloatArray
        ``(K, n, B)`` state at each sample time; ``y[0]`` is ``y0`` exactly, and
        samples after a case failed are NaN. A view whose case axis is the slowest in
        memory (``y[:, :, b]`` is contiguous).
    success : BoolArray
        ``(B,)`` the case reached ``t_eval[-1]``.
    status : IntArray
        ``(B,)`` a :class:`Status` code.
    t_final : FloatArray
        ``(B,)`` time of the last accepted step (``t_eval[-1]`` on success).
    n_steps : IntArray
        ``(B,)`` accepted steps.
    n_rejected : IntArray
        ``(B,)`` rejected step attempts.
    """

    y: FloatArray
    success: BoolArray
    status: IntArray
    t_final: FloatArray
    n_steps: IntArray
    n_rejected: IntArray

    def message(self, case: int) -> str:
        """Return what happened to ``case``, in words."""
        return Status(int(self.status[case])).message


SAFETY: Final = 0.9
MIN_FACTOR: Final = 0.2
MAX_FACTOR: Final = 10.0
# A step reaching within 1% of the end is stretched to end there (Hairer).
_STRETCH: Final = 1.01
#: Seconds between calls of the progress callback (at most; at least one round of steps).
PROGRESS_INTERVAL = 0.1
#: Step attempts a case takes per round between progress reports (tests may lower it:
#: it changes when the cases pause, never what they compute).
ROUND_STEPS = 4096
_TINY: Final = float(np.finfo(np.float64).tiny)


# --- The tableau ----------------------------------------------------------------------
#
# All linear combinations of the stage derivatives k_0..k_15 are rows of one matrix,
# each evaluated as sum_j coef[row, j] * k_j over the nonzero coefficients, j ascending:
# rows 0..10 the inputs of stages 1..11, 11 the solution weights B, 12 and 13 the two
# error estimators (5th order, and the 8th-order solution less the 3rd-order one), 14..16
# the inputs of the extension's stages 13..15, and 17..20 the rows D of the extension.


def _row(pairs: tuple[tuple[int, float], ...]) -> FloatArray:
    v = np.zeros(tableau.N_STAGES_EXTENDED)
    for j, coef in pairs:
        v[j] = coef
    return v


def _combination_rows() -> FloatArray:
    a = [_row(tableau.A.get(i, ())) for i in range(tableau.N_STAGES_EXTENDED)]
    b = a[tableau.N_STAGES]  # the solution weights: stage 12 is f(t + h, y_new)
    e3 = b - _row(tableau.BH)
    d = [_row(r) for r in tableau.D]
    return np.vstack([*a[1:12], b, _row(tableau.ER), e3, a[13], a[14], a[15], *d])


_ROWS: Final = _combination_rows()
_ROW_B: Final = 11
_ROW_E5: Final = 12
_ROW_E3: Final = 13
_ROW_EXTRA: Final = 14  # rows 14, 15, 16: inputs of stages 13, 14, 15
_ROW_D: Final = 17  # rows 17..20
# The nonzero columns of each row, ascending (every row starts with its k_0 term).
_NONZERO: Final = np.array(
    [[*np.flatnonzero(r), *[-1] * (len(r) - np.count_nonzero(r))] for r in _ROWS], dtype=np.int64
)
_COUNT: Final = np.count_nonzero(_ROWS, axis=1).astype(np.int64)
assert np.all(_ROWS[:, 0] != 0.0)
_C: Final = np.asarray(tableau.C, dtype=np.float64)


# --- Compiled pieces that do not call the system (shared by every system) -------------


@compiled.kernel
def _combine(rows: Any, nonzero: Any, count: Any, i: int, k: Any, out: Any) -> None:
    """``out = sum_j rows[i, j] * k[j]`` over row ``i``'s nonzero ``j``, ascending."""
    j0 = nonzero[i, 0]
    c0 = rows[i, j0]
    for c in range(out.shape[0]):
        out[c] = c0 * k[j0, c]
    for m in range(1, count[i]):
        j = nonzero[i, m]
        cj = rows[i, j]
        for c in range(out.shape[0]):
            out[c] = out[c] + cj * k[j, c]


@compiled.kernel
def _stage_input(s: Any, h: float, y: Any, out: Any) -> None:
    """``out = s*h + y``."""
    for c in range(out.shape[0]):
        out[c] = s[c] * h + y[c]


@compiled.kernel
def _eighth_root(x: float) -> float:
    """``x**(1/8)`` from correctly rounded square roots."""
    return math.sqrt(math.sqrt(math.sqrt(x)))


@compiled.kernel
def _fmin(a: float, b: float) -> float:
    """Return the smaller, ignoring a NaN (numpy's ``fmin``)."""
    if a != a:
        return b
    if b != b:
        return a
    return a if a <= b else b


@compiled.kernel
def _fmax(a: float, b: float) -> float:
    """Return the larger, ignoring a NaN (numpy's ``fmax``)."""
    if a != a:
        return b
    if b != b:
        return a
    return a if a >= b else b


@compiled.kernel
def _rms(x: Any, scale: Any) -> float:
    """``sqrt(sum((x/scale)**2) / n)``, the components added in order."""
    total = 0.0
    for c in range(x.shape[0]):
        v = x[c] / scale[c]
        total = total + v * v
    return math.sqrt(total / x.shape[0])


# --- Templates, compiled once per system with its kernel bound as ``rhs`` --------------


def rhs(t: float, y: Any, p: Any, out: Any) -> None:  # pragma: no cover - replaced
    """Stand in for the templates' global ``rhs``, which :func:`_compiled` binds to a kernel."""
    raise NotImplementedError


def _start_template(
    cases: Any,
    y_all: Any,
    f_all: Any,
    t_all: Any,
    h_all: Any,
    span_all: Any,
    status_all: Any,
    params: Any,
    rtol: float,
    atol: float,
) -> None:
    """f(t0, y0) and Hairer's initial step (HINIT) of ``cases``; a non-finite start fails."""
    n = y_all.shape[1]
    scale = np.empty(n)
    work = np.empty(n)
    f1 = np.empty(n)
    for b in cases:
        y, f, p = y_all[b], f_all[b], params[b]
        t0, span = t_all[b], span_all[b]
        rhs(t0, y, p, f)
        finite = True
        for c in range(n):
            if not (math.isfinite(y[c]) and math.isfinite(f[c])):
                finite = False
        if not finite:
            status_all[b] = 2  # Status.NONFINITE
            continue
        for c in range(n):
            scale[c] = abs(y[c]) * rtol + atol
        d0 = _rms(y, scale)
        d1 = _rms(f, scale)
        h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
        h0 = _fmin(h0, span)
        for c in range(n):
            work[c] = h0 * f[c] + y[c]
        rhs(t0 + h0, work, p, f1)
        for c in range(n):
            work[c] = f1[c] - f[c]
        d2 = _rms(work, scale) / h0
        dmax = _fmax(d1, d2)  # a non-finite f1 leaves d1: the first step will tell
        h1 = _fmax(1e-6, h0 * 1e-3) if dmax <= 1e-15 else _eighth_root(0.01 / dmax)
        h_all[b] = _fmin(_fmin(100.0 * h0, h1), span)


def _advance_template(
    cases: Any,
    quota: int,
    y_all: Any,
    f_all: Any,
    t_all: Any,
    h_all: Any,
    cap_all: Any,
    bad_all: Any,
    next_all: Any,
    attempts_all: Any,
    rejected_all: Any,
    status_all: Any,
    tend_all: Any,
    budget_all: Any,
    t_eval: Any,
    params: Any,
    rtol: float,
    atol: float,
    out: Any,
    rows: Any,
    nonzero: Any,
    count: Any,
    nodes: Any,
) -> None:
    """Take up to ``quota`` step attempts for each running case of ``cases``.

    A case's whole state between calls is its entries of the ``*_all`` arrays, so a case
    paused and resumed computes exactly what it computes in one go.
    """
    n = y_all.shape[1]
    n_samples = out.shape[1]
    k = np.empty((16, n))
    acc = np.empty(n)
    ys = np.empty(n)
    ynew = np.empty(n)
    dense = np.empty((7, n))
    tc = np.empty(16)
    shared = t_eval.shape[0] == 1
    for b in cases:
        if status_all[b] != -1:
            continue
        y, f, p = y_all[b], f_all[b], params[b]
        times = t_eval[0] if shared else t_eval[b]
        t, h, tend = t_all[b], h_all[b], tend_all[b]
        cap, bad = cap_all[b], bad_all[b]
        nxt, attempts, rejected = next_all[b], attempts_all[b], rejected_all[b]
        budget = budget_all[b]
        next_t = times[nxt] if nxt < n_samples else np.inf
        status = -1
        for _ in range(quota):
            if attempts >= budget:
                status = 3  # Status.MAX_STEPS
                break
            rem = tend - t
            last = h * 1.01 >= rem  # a final step, stretched or shortened to end on tend
            # Hairer's test: the step no longer moves t by a tenth of itself (h below
            # about 5 ulp of t), on a step that is not the final one.
            if (0.1 * h + t == t) and not last:
                status = 2 if bad else 1  # NONFINITE, STEP_UNDERFLOW
                break
            hs = rem if last else h
            tnew = tend if last else t + hs
            attempts += 1
            for j in range(16):
                tc[j] = nodes[j] * hs + t
            for c in range(n):
                k[0, c] = f[c]
            for i in range(1, 12):
                _combine(rows, nonzero, count, i - 1, k, acc)
                _stage_input(acc, hs, y, ys)
                rhs(tc[i], ys, p, k[i])
            _combine(rows, nonzero, count, 11, k, acc)
            _stage_input(acc, hs, y, ynew)
            fnew = k[12]
            rhs(tnew, ynew, p, fnew)

            # Error: Hairer's combination of the 5th- and 3rd-order estimators, each
            # scaled by atol + rtol*max(|y|, |y_new|), over this case's own components;
            # + 0*(y_new + f_new) makes it NaN when either is non-finite.
            _combine(rows, nonzero, count, 12, k, acc)
            _combine(rows, nonzero, count, 13, k, ys)
            err5 = 0.0
            err3 = 0.0
            for c in range(n):
                a = abs(y[c])
                an = abs(ynew[c])
                sc = (a if a >= an else an) * rtol + atol
                e5 = acc[c] / sc
                e3 = ys[c] / sc
                err5 = err5 + (e5 * e5 + (ynew[c] + fnew[c]) * 0.0)
                err3 = err3 + e3 * e3
            den = err3 * 0.01 + err5
            if not den >= _TINY and den == den:
                den = _TINY
            err = err5 * hs / math.sqrt(den * n)
            ok = err < 1.0
            factor = _fmax(SAFETY / _eighth_root(err), MIN_FACTOR)
            if factor > cap:
                factor = cap
            hnew = factor * hs

            if ok:
                if next_t <= tnew:
                    # The continuous extension (Hairer's CONTD8): its three extra stages,
                    # then y + s*(F0 + s1*(F1 + s*(F2 + s1*(F3 + s*(F4 + s1*(F5 +
                    # s*F6)))))) with s = (t_s - t)/h, s1 = 1 - s.
                    for r in range(3):
                        _combine(rows, nonzero, count, 14 + r, k, acc)
                        _stage_input(acc, hs, y, ys)
                        rhs(tc[13 + r], ys, p, k[13 + r])
                    for c in range(n):
                        dense[0, c] = ynew[c] - y[c]
                        dense[1, c] = k[0, c] * hs - dense[0, c]
                        dense[2, c] = (dense[0, c] - fnew[c] * hs) - dense[1, c]
                    for r in range(4):
                        _combine(rows, nonzero, count, 17 + r, k, acc)
                        for c in range(n):
                            dense[3 + r, c] = acc[c] * hs
                    while next_t <= tnew:
                        s = (next_t - t) / hs
                        s1 = 1.0 - s
                        for c in range(n):
                            if next_t == tnew:
                                v = ynew[c]  # a sample on the step's end is y_new itself
                            else:
                                v = dense[6, c] * s
                                v = (v + dense[5, c]) * s1
                                v = (v + dense[4, c]) * s
                                v = (v + dense[3, c]) * s1
                                v = (v + dense[2, c]) * s
                                v = (v + dense[1, c]) * s1
                                v = (v + dense[0, c]) * s
                                v = v + y[c]
                            out[b, nxt, c] = v
                        nxt += 1
                        next_t = times[nxt] if nxt < n_samples else np.inf
                for c in range(n):
                    y[c] = ynew[c]
                    f[c] = fnew[c]
                t = tnew
                h = hnew
                cap = MAX_FACTOR
                bad = False
                if last:
                    status = 0  # Status.SUCCESS
                    break
            else:
                h = hnew
                rejected += 1
                cap = 1.0
                bad = not math.isfinite(err)
        t_all[b], h_all[b], cap_all[b], bad_all[b] = t, h, cap, bad
        next_all[b], attempts_all[b], rejected_all[b] = nxt, attempts, rejected
        status_all[b] = status


def _evaluate_template(t: Any, y: Any, params: Any, out: Any) -> None:
    """``out[:, b] = f(t[b], y[:, b])`` for every case ``b``."""
    n, cases = y.shape
    yb = np.empty(n, dtype=y.dtype)
    fb = np.empty(n, dtype=y.dtype)
    for b in range(cases):
        for c in range(n):
            yb[c] = y[c, b]
        rhs(t[b], yb, params[b], fb)
        for c in range(n):
            out[c, b] = fb[c]


_lock = threading.Lock()
_drivers: dict[Any, tuple[Any, Any, Any]] = {}


def _compiled(kernel: Any) -> tuple[Any, Any, Any]:
    """Return the start, advance and evaluate functions compiled with ``kernel`` as rhs."""
    with _lock:
        drivers = _drivers.get(kernel)
        if drivers is None:
            py = getattr(kernel, "py_func", kernel)
            name = f"{py.__module__}.{py.__qualname__}"
            drivers = tuple(  # type: ignore[assignment]
                compiled.specialize(template, name, rhs=kernel)
                for template in (_start_template, _advance_template, _evaluate_template)
            )
            _drivers[kernel] = drivers  # type: ignore[assignment]
    return drivers  # type: ignore[return-value]


def _parameters(system: System, b: int) -> FloatArray:
    p = np.ascontiguousarray(system.parameters, dtype=np.float64)
    if p.ndim != 2 or p.shape[0] != b:
        raise ValueError(f"System.parameters must have shape ({b}, P); got {p.shape}")
    return p


def evaluate(system: System, t: FloatArray, y: FloatArray) -> FloatArray:
    """Return dy/dt ``(n, B)`` of the system's cases at times ``t`` ``(B,)``, states ``y``.

    The compiled kernel the integrator steps with, over a batch: for tests and for
    comparison with other integrators. A complex ``y`` is evaluated in complex arithmetic
    (the kernel compiled for it), for complex-step derivatives.
    """
    y = np.ascontiguousarray(y, dtype=np.complex128 if np.iscomplexobj(y) else np.float64)
    if y.ndim != 2:
        raise ValueError(f"y must have shape (n, B); got {y.shape}")
    t = np.ascontiguousarray(np.broadcast_to(np.asarray(t, dtype=np.float64), y.shape[1:]))
    out = np.empty_like(y)
    _compiled(system.kernel)[2](t, y, _parameters(system, y.shape[1]), out)
    return out


_pool: ThreadPoolExecutor | None = None
_pool_size = 0


def _executor(size: int) -> ThreadPoolExecutor:
    global _pool, _pool_size
    with _lock:
        if _pool is None or _pool_size != size:
            if _pool is not None:
                _pool.shutdown(wait=False)
            _pool = ThreadPoolExecutor(max_workers=size, thread_name_prefix="ggstab-dop853")
            _pool_size = size
        return _pool


def integrate(
    system: System,
    y0: FloatArray,
    t_eval: FloatArray,
    *,
    rtol: float,
    atol: float,
    max_steps: int | IntArray = DEFAULT_MAX_STEPS,
    progress: Callable[[float], None] | None = None,
    threads: int | None = None,
) -> Solution:
    """Integrate a batch of independent cases with per-case adaptive DOP853.

    Parameters
    ----------
    system : System
        The compiled right-hand side and each case's parameters.
    y0 : FloatArray
        ``(n, B)`` initial states, one column per case.
    t_eval : FloatArray
        ``(K,)`` sample times shared by all cases, or ``(K, B)`` per case; strictly
        increasing along axis 0. Each case integrates from ``t_eval[0]`` to
        ``t_eval[-1]``; the samples come from the 7th-order continuous extension and
        do not affect the steps taken.
    rtol, atol : float
        Relative and absolute tolerance of each component (``atol > 0``).
    max_steps : int or IntArray
        Maximum number of step attempts (accepted plus rejected) per case: one for
        all, or ``(B,)`` each case's own.
    progress : callable, optional
        Called about every :data:`PROGRESS_INTERVAL` seconds with the fraction of the
        total time span done (over all cases), non-decreasing, and with 1.0 at the end.
    threads : int, optional
        Threads sharing the cases (default :func:`ggstab.numerics.compiled.threads`).
        The results do not depend on it.

    Returns
    -------
    Solution
        Samples and per-case outcome. A case whose step size underflows, whose state
        or derivative becomes non-finite, or that exceeds ``max_steps`` is marked
        failed with NaN samples from then on; the other cases are not affected.

    Raises
    ------
    ValueError
        For inputs of the wrong shape or value.
    """
    y0 = np.array(y0, dtype=np.float64)
    t_eval = np.array(t_eval, dtype=np.float64)
    if y0.ndim != 2 or y0.shape[0] == 0:
        raise ValueError(f"y0 must have shape (n, B) with n >= 1; got {y0.shape}")
    n, b = y0.shape
    if t_eval.ndim not in (1, 2) or t_eval.shape[0] == 0:
        raise ValueError(f"t_eval must have shape (K,) or (K, B) with K >= 1; got {t_eval.shape}")
    if t_eval.ndim == 2 and t_eval.shape[1] != b:
        raise ValueError(f"t_eval has {t_eval.shape[1]} columns for {b} cases")
    if not np.all(np.isfinite(t_eval)) or not np.all(np.diff(t_eval, axis=0) > 0.0):
        raise ValueError("t_eval must be finite and strictly increasing along axis 0")
    if not (np.isfinite(rtol) and rtol >= 0.0 and np.isfinite(atol) and atol > 0.0):
        raise ValueError(f"need rtol >= 0 and atol > 0, both finite; got {rtol=}, {atol=}")
    budget = np.broadcast_to(np.asarray(max_steps), (b,)).astype(np.int64)
    if budget.shape != (b,) or (b and int(budget.min()) < 1):
        raise ValueError(
            f"max_steps must be at least 1 for each of the {b} cases; got {max_steps}"
        )
    params = _parameters(system, b)
    k = t_eval.shape[0]
    if b == 0 or k == 1:
        out = np.repeat(y0[None], k, axis=0)
        t_end = np.broadcast_to(t_eval[-1], (b,)).copy()
        zeros = np.zeros(b, dtype=np.intp)
        if progress is not None:
            progress(1.0)
        return Solution(out, np.ones(b, dtype=bool), zeros.copy(), t_end, zeros, zeros.copy())
    start, advance, _ = _compiled(system.kernel)
    # Sample times one row per case (or one shared row), contiguous per case.
    times = np.ascontiguousarray(t_eval[None, :] if t_eval.ndim == 1 else t_eval.T)
    t0 = np.ascontiguousarray(np.broadcast_to(t_eval[0], (b,)))
    tend = np.ascontiguousarray(np.broadcast_to(t_eval[-1], (b,)))
    span = tend - t0
    y = np.ascontiguousarray(y0.T)
    f = np.empty_like(y)
    t = t0.copy()
    h = np.zeros(b)
    cap = np.full(b, MAX_FACTOR)
    bad = np.zeros(b, dtype=np.bool_)
    nxt = np.ones(b, dtype=np.int64)
    attempts = np.zeros(b, dtype=np.int64)
    rejected = np.zeros(b, dtype=np.int64)
    status = np.full(b, _RUNNING, dtype=np.int64)
    # Each case's samples contiguous (one cache line per sample, not one per component);
    # Solution.y is the (K, n, B) view of it, not a copy (10^4 cases x 1001 samples
    # would be half a gigabyte copied).
    out = np.full((b, k, n), np.nan)
    out[:, 0, :] = y0.T
    every = np.arange(b, dtype=np.int64)
    start(every, y, f, t, h, span, status, params, float(rtol), float(atol))

    size = min(threads or compiled.threads(), b)
    pool = _executor(size) if size > 1 else None
    total = float(np.sum(span))
    reported = 0.0
    next_report = time.monotonic() + PROGRESS_INTERVAL
    running = np.flatnonzero(status == _RUNNING)
    while running.size:
        # Many more chunks than threads: cases finish at different times.
        chunks = np.array_split(running, min(running.size, 8 * size)) if pool else [running]

        def work(cases: IntArray) -> None:
            advance(
                cases, ROUND_STEPS, y, f, t, h, cap, bad, nxt, attempts, rejected, status,
                tend, budget, times, params, float(rtol), float(atol), out,
                _ROWS, _NONZERO, _COUNT, _C,
            )  # fmt: skip

        if pool is None:
            work(running)
        else:
            for future in [pool.submit(work, c) for c in chunks]:
                future.result()
        running = running[status[running] == _RUNNING]
        if progress is not None and time.monotonic() >= next_report:
            done = float(np.sum(np.where(status == _RUNNING, t - t0, span)))
            reported = min(1.0, max(reported, done / total if total > 0 else 1.0))
            progress(reported)
            next_report = time.monotonic() + PROGRESS_INTERVAL
    if progress is not None:
        progress(1.0)
    ok = status == Status.SUCCESS
    # A failed case ends at its last accepted step (its start, if that was not finite).
    t_final = np.where(ok, tend, t)
    status_out = status.astype(np.intp)
    return Solution(
        y=out.transpose(1, 2, 0),  # a view: each case's samples stay contiguous
        success=ok,
        status=status_out,
        t_final=np.asarray(t_final, dtype=np.float64),
        n_steps=(attempts - rejected).astype(np.intp),
        n_rejected=rejected.astype(np.intp),
    )
