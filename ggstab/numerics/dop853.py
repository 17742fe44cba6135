"""Adaptive Dormand–Prince 8(5,3) integration of a batch of independent ODE cases.

Why not ``scipy.integrate.solve_ivp(method="DOP853")`` on the stacked batch state?
It takes one step size for the whole stack and measures the error as an RMS over all
components, so (a) one case's error enters the norm with weight 1/sqrt(N) and its
accuracy is diluted, and (b) a case's trajectory depends on which other cases share its
batch. Results here must be bit-identical whatever batch (chunk) a case is computed in,
so that batches can be distributed and rows compared byte for byte. Hence every case
has its own time, step size, error estimate, accept/reject decision and initial step,
and all cases advance together in vectorized numpy operations.

The method is Hairer's DOP853 (Hairer, Nørsett and Wanner, *Solving Ordinary
Differential Equations I*, 2nd ed., Springer, 1993, sec. II.10): 12 stages, the first
same as last, an error estimate combining the 5th- and 3rd-order embedded estimators,
and a 7th-order continuous extension from 3 extra stages. Samples at ``t_eval`` come
from that extension, so they never shorten a step; the step sequence of a case does not
depend on its sample times. The coefficients are Hairer's published tableau, kept with
its citation in :mod:`ggstab.numerics.dop853_tableau` (and checked against the order
conditions by the tests).

Determinism. Every operation is elementwise along the case axis, so column ``b`` of
every array depends on case ``b`` only:

* no cross-case reduction, and no BLAS (``@``, ``dot``, ``einsum``): a BLAS kernel may
  sum in another order, or fuse multiply-adds differently, depending on the array
  shape. A stage is ``y + h*(a_i0*k_0 + a_i1*k_1 + ...)`` summed term by term in
  ascending stage order over the nonzero coefficients only, whatever the batch size.
* sums over a case's own components add strictly in order (``np.add.accumulate``, or
  one ``np.add`` per component for large batches); ``np.sum`` is pairwise, and its
  order changes with the memory layout.
* ``err**(-1/8)`` is taken as three square roots (correctly rounded everywhere) rather
  than ``np.power``, whose SIMD and scalar paths may differ in the last bit.
* what is chosen from the batch size (stage sums by column for small batches, by row
  for large ones; dense-output stages for all cases or only those with a sample; how
  often the active set is compressed) changes which arrays the operations apply to,
  never the floating-point operations applied to a case.

The system's ``rhs`` must honour the same contract: column ``b`` of its result depends
on ``t[b]`` and ``y[:, b]`` alone, computed the same way whatever the batch.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import IntEnum
from typing import Final, Protocol

import numpy as np
from numpy.typing import NDArray

from ggstab.numerics import dop853_tableau as tableau
from ggstab.numerics.arrays import BoolArray, FloatArray

IntArray = NDArray[np.intp]

__all__ = ["Solution", "Status", "System", "integrate"]


class System(Protocol):
    """An ODE system over a batch of independent cases: y' = f(t, y)."""

    def rhs(self, t: FloatArray, y: FloatArray) -> FloatArray:
        """Return dy/dt, shape ``(n, B)``, at times ``t`` ``(B,)`` and states ``y`` ``(n, B)``.

        Column ``b`` is case ``b`` and must depend on ``t[b]`` and ``y[:, b]`` only.
        The result must be a new array: the integrator keeps the results of earlier
        calls while it takes a step, and reuses the buffer it passes as ``y``.
        """
        ...

    def subset(self, index: IntArray) -> System:
        """Return the same system restricted to cases ``index``.

        ``index`` holds positions into this system's cases, in the order wanted. It is
        called when finished cases are dropped (a few dozen times per run at most)
        and, for large batches, on steps where only some cases have a sample, so it
        should be cheap: index the per-case parameters, copy nothing else.
        """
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


@dataclass(frozen=True)
class Solution:
    """Trajectories of a batch of cases sampled at ``t_eval``.

    Attributes
    ----------
    y : FloatArray
        ``(K, n, B)`` state at each sample time; ``y[0]`` is ``y0`` exactly, and
        samples after a case failed are NaN.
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


# Step-size control (Hairer's DOP853 and scipy use the same form; these are scipy's
# factors): h_new = h * clip(SAFETY * err**(-1/8), MIN_FACTOR, MAX_FACTOR), and no
# growth on the step accepted right after a rejection.
SAFETY: Final = 0.9
MIN_FACTOR: Final = 0.2
MAX_FACTOR: Final = 10.0
# A step reaching within 1% of the end is stretched to end there (Hairer).
_STRETCH: Final = 1.01

# Tuning knobs: module attributes, so that the tests can force every path. None of
# them changes a result, only which arrays the same operations are applied to.
#: Compress the active set when at most this fraction of its columns is still running.
COMPRESS_BELOW = 0.75
#: Below this many state elements (n * running cases) numpy's per-call overhead
#: dominates and the stage sums go by column (every row of the tableau advances as each
#: stage arrives, dense-output rows included: few calls). From it on they go by row
#: (each row summed when needed, in one cache-resident buffer), and the dense-output
#: stages are computed only for the cases with a sample when those are at most half.
#: Sums over a case's components follow the same switch (one accumulate call, or one
#: call per component).
BY_ROW_ELEMENTS = 512
#: Seconds between calls of the progress callback.
PROGRESS_INTERVAL = 0.1


# --- The tableau ----------------------------------------------------------------------
#
# All linear combinations of the stage derivatives k_0..k_15 are rows of one matrix,
# each evaluated as sum_j coef[row, j] * k_j over the nonzero coefficients, j ascending.
# "Main" rows are needed on every step: stages 1..11, the solution weights B and the
# two error estimators (5th and 3rd order). "Dense" rows only for sampling: stages
# 13..15 and the four rows D of the continuous extension. k_12 = f(t + h, y_new) is
# the first stage of the next step. The dense rows are ordered so that each column's
# nonzero coefficients form as few contiguous runs as possible (fewer numpy calls).

_N_EXT: Final = 16
_C: Final[FloatArray] = np.asarray(tableau.C, dtype=np.float64)
_C_COLUMN: Final = _C[:, None].copy()


def _row(pairs: tuple[tuple[int, float], ...]) -> FloatArray:
    v = np.zeros(_N_EXT)
    for j, coef in pairs:
        v[j] = coef
    return v


def _combination_rows() -> FloatArray:
    a = [_row(tableau.A.get(i, ())) for i in range(_N_EXT)]
    b = a[tableau.N_STAGES]  # the solution weights: stage 12 is f(t + h, y_new)
    e3 = b - _row(tableau.BH)  # 8th-order solution less the embedded 3rd-order one
    d = [_row(r) for r in tableau.D]
    main = [*a[1:12], b, _row(tableau.ER), e3]
    dense = [a[13], a[14], d[0], d[1], d[2], d[3], a[15]]
    return np.vstack(main + dense)


_ROWS: Final = _combination_rows()
# Rows 0..10: stages 1..11; 11: B; 12, 13: E5, E3; then the dense rows.
_ROW_B: Final = 11
_ROWS_E: Final = slice(12, 14)
_DENSE: Final = 14  # first dense row
_DENSE_STAGE: Final = ((0, 13), (1, 14), (6, 15))  # (dense row, stage) of stages 13..15
_DENSE_D: Final = slice(2, 6)
# Every combination starts with its k_0 term (relied on by _Combiner.begin).
assert np.all(_ROWS[:, 0] != 0.0)
_TINY: Final = float(np.finfo(np.float64).tiny)


def _runs(rows: FloatArray, col: int) -> list[tuple[int, int]]:
    """Return the contiguous runs ``[lo, hi)`` of rows with a nonzero in ``col``."""
    runs: list[tuple[int, int]] = []
    lo = -1
    for i, nonzero in enumerate([*(rows[:, col] != 0.0), False]):
        if nonzero and lo < 0:
            lo = i
        elif not nonzero and lo >= 0:
            runs.append((lo, i))
            lo = -1
    return runs


_Bound = tuple[FloatArray, FloatArray, FloatArray]  # coefficients, product buffer, rows


class _Combiner:
    """The sums ``sum_j rows[i, j] * k_j`` over nonzero coefficients, ``j`` ascending.

    Each starts as ``rows[i, 0] * k_0`` and adds one product at a time. Two evaluation
    orders perform exactly these operations on every element: *by column*, every row
    advances as each ``k_j`` arrives (two numpy calls per run of consecutive rows:
    for small batches, where calls cost more than arithmetic), or *by row*, each row is
    summed when it is asked for, in place, so that one row's partial sum stays in the
    cache (for large batches, where advancing 20 rows per stage spills it).
    """

    def __init__(self, rows: FloatArray, n: int, m: int, by_row: bool) -> None:
        self.by_row = by_row
        self.acc = np.empty((len(rows), n, m))
        self.row = list(self.acc)
        self.ks: list[FloatArray] = []
        if by_row:
            self.terms = [[(int(j), float(r[j])) for j in np.flatnonzero(r)] for r in rows]
            self.tmp = np.empty((n, m))
        else:
            self.coef0 = rows[:, 0].reshape(-1, 1, 1).copy()
            runs = [_runs(rows, j) for j in range(_N_EXT)]
            prod = np.empty((max(hi - lo for r in runs[1:] for lo, hi in r), n, m))
            self.cols: list[list[_Bound]] = [
                [
                    (rows[lo:hi, j].reshape(-1, 1, 1).copy(), prod[: hi - lo], self.acc[lo:hi])
                    for lo, hi in runs[j]
                ]
                for j in range(_N_EXT)
            ]

    def begin(self, k0: FloatArray) -> None:
        """Start the sums with stage 0."""
        self.ks = [k0]
        if not self.by_row:
            np.multiply(self.coef0, k0, out=self.acc)

    def add(self, k: FloatArray) -> None:
        """Take the next stage."""
        if not self.by_row:
            for coef, prod, acc in self.cols[len(self.ks)]:
                np.multiply(coef, k, out=prod)
                np.add(acc, prod, out=acc)
        self.ks.append(k)

    def sum(self, i: int) -> FloatArray:
        """Return row ``i``; all stages it uses must have been added."""
        out = self.row[i]
        if not self.by_row:
            return out
        ks, terms, tmp = self.ks, self.terms[i], self.tmp
        j0, c0 = terms[0]
        np.multiply(ks[j0], c0, out=out)
        for j, c in terms[1:]:
            np.multiply(ks[j], c, out=tmp)
            np.add(out, tmp, out=out)
        return out


def _stage_input(s: FloatArray, hh: FloatArray, y: FloatArray, out: FloatArray) -> FloatArray:
    """Return ``y + h*s`` in ``out``."""
    np.multiply(s, hh, out=out)
    np.add(out, y, out=out)
    return out


def _dense_coefficients(
    comb: _Combiner,
    first: int,
    system: System,
    y: FloatArray,
    ynew: FloatArray,
    fnew: FloatArray,
    hh: FloatArray,
    t_extra: Sequence[FloatArray],
    ys: FloatArray,
    F: FloatArray,
) -> FloatArray:
    """Return in ``F`` (7, n, m) the coefficients of DOP853's continuous extension.

    ``comb`` holds stages 0..11 of the step; its dense rows start at ``first``. The
    extension (Hairer's CONTD8) is ``y + s*(F0 + s1*(F1 + s*(F2 + s1*(F3 + s*(F4 +
    s1*(F5 + s*F6))))))`` with ``s = (t - t_old)/h`` and ``s1 = 1 - s``. ``hh`` is the
    step broadcast to the shape of ``y``.
    """
    comb.add(fnew)
    for (row, _), t in zip(_DENSE_STAGE, t_extra, strict=True):
        comb.add(system.rhs(t, _stage_input(comb.sum(first + row), hh, y, ys)))
    np.subtract(ynew, y, out=F[0])
    np.multiply(comb.ks[0], hh, out=F[1])
    np.subtract(F[1], F[0], out=F[1])
    np.multiply(fnew, hh, out=F[2])
    np.subtract(F[0], F[2], out=F[2])
    np.subtract(F[2], F[1], out=F[2])
    for r in range(_DENSE_D.start, _DENSE_D.stop):
        comb.sum(first + r)  # by column, already there
    np.multiply(comb.acc[first + _DENSE_D.start : first + _DENSE_D.stop], hh, out=F[3:])
    return F


class _Workspace:
    """Preallocated buffers for stepping ``m`` cases with ``n`` components."""

    def __init__(self, n: int, m: int) -> None:
        self.by_row = n * m >= BY_ROW_ELEMENTS
        self.comb = _Combiner(_ROWS, n, m, self.by_row)
        self.hh = np.empty((n, m))  # the step, broadcast
        self.ys = np.empty((n, m))
        self.ynew = np.empty((n, m))
        self.scale = np.empty((n, m))
        self.w = np.empty((n, m))
        self.e = np.empty((2, n, m))
        self.esum = np.empty((2, n, m))
        self.tc = np.empty((_N_EXT, m))
        self.t_stage = list(self.tc)
        self.F = np.empty((7, n, m))


def _accumulated_last(x: FloatArray, out: FloatArray) -> FloatArray:
    """Return the sums of ``x`` over axis -2, added strictly in order (see module doc).

    One ``np.add.accumulate`` call; it iterates slowly over a large batch, where
    :func:`_summed_rows` does the same additions faster.
    """
    np.add.accumulate(x, axis=-2, out=out)
    return out[..., -1, :]


def _summed_rows(x: FloatArray, out: FloatArray) -> FloatArray:
    """Return what :func:`_accumulated_last` returns, one row at a time."""
    s = out[..., 0, :]
    np.copyto(s, x[..., 0, :])
    for i in range(1, x.shape[-2]):
        np.add(s, x[..., i, :], out=s)
    return s


def _eighth_root(x: FloatArray) -> FloatArray:
    """Return ``x**(1/8)`` from correctly rounded square roots."""
    r: FloatArray = np.sqrt(np.sqrt(np.sqrt(x)))
    return r


class _Run:
    """One call of :func:`integrate`: the active cases, their state, and the output."""

    def __init__(
        self,
        system: System,
        y0: FloatArray,
        t_eval: FloatArray,
        rtol: float,
        atol: float,
        max_steps: IntArray,
        progress: Callable[[float], None] | None,
    ) -> None:
        n, b = y0.shape
        self.n, self.rtol, self.atol = n, rtol, atol
        self.budget = max_steps  # (b,): each case's own, so its result is the batch's
        self.next_budget = int(max_steps.min())  # the smallest budget still running
        self.progress = progress
        self.shared = t_eval.ndim == 1
        pad = np.full((1, *t_eval.shape[1:]), np.inf)
        self.t_pad: FloatArray = np.concatenate([t_eval, pad])  # +inf past the last sample
        self.out = np.full((t_eval.shape[0], n, b), np.nan)
        self.out[0] = y0
        self.status = np.full(b, -1, dtype=np.intp)
        self.t_final = np.full(b, np.nan)
        self.n_steps = np.zeros(b, dtype=np.intp)
        self.n_rejected = np.zeros(b, dtype=np.intp)
        self.attempts = 0  # every running case attempts one step per iteration

        t0 = np.broadcast_to(t_eval[0], (b,)).copy()
        tend = np.broadcast_to(t_eval[-1], (b,)).copy()
        span = tend - t0
        self.total_span = float(np.sum(span))
        self.span_removed = 0.0
        self.reported = 0.0
        self.next_report = time.monotonic() + PROGRESS_INTERVAL

        f0 = system.rhs(t0, y0)
        if not isinstance(f0, np.ndarray) or f0.shape != y0.shape or f0.dtype != np.float64:
            raise ValueError(
                f"System.rhs must return a float64 array of shape {y0.shape}; got "
                f"{getattr(f0, 'dtype', type(f0).__name__)} {getattr(f0, 'shape', '')}"
            )
        if np.may_share_memory(f0, y0):
            raise ValueError("System.rhs must return a new array, not a view of y")
        good = np.isfinite(y0).all(axis=0) & np.isfinite(f0).all(axis=0)
        gid = np.flatnonzero(good)
        bad = np.flatnonzero(~good)
        self.status[bad] = Status.NONFINITE
        self.t_final[bad] = t0[bad]
        self.span_removed = float(np.sum(span[bad]))
        if bad.size:
            system = system.subset(gid)
            y0, f0 = y0[:, gid], f0[:, gid]
            t0, tend, span = t0[gid], tend[gid], span[gid]

        m = gid.size
        self.system = system
        self.m = m
        self.gid = gid
        self.y = y0.copy()
        self.f = f0
        self.t = t0
        self.t0 = t0.copy()
        self.tend = tend
        self.span = span
        self.alive = np.ones(m, dtype=bool)
        self.n_alive = m
        self.n_rej = np.zeros(m, dtype=np.intp)
        self.cap = np.full(m, MAX_FACTOR)
        self.capped = False
        self.bad = np.zeros(m, dtype=bool)  # the last attempt failed on a non-finite value
        self.nxt = np.ones(m, dtype=np.intp)  # index of each case's next sample
        self.next_ts = self._sample_times(self.nxt, gid)
        self.h: FloatArray = self._initial_step() if m else np.zeros(0)
        self.ws = _Workspace(n, m)

    # --- helpers ---------------------------------------------------------------------

    def _sample_times(self, k: IntArray, gid: IntArray) -> FloatArray:
        ts: FloatArray = self.t_pad[k] if self.shared else self.t_pad[k, gid]
        return ts

    def _rms(self, x: FloatArray) -> FloatArray:
        r: FloatArray = np.sqrt(_accumulated_last(x * x, np.empty_like(x)) / self.n)
        return r

    def _initial_step(self) -> FloatArray:
        """Hairer's initial step selection (HINIT), per case."""
        y0, f0, t0 = self.y, self.f, self.t
        scale = np.abs(y0) * self.rtol + self.atol
        d0 = self._rms(y0 / scale)
        d1 = self._rms(f0 / scale)
        h0 = np.where((d0 < 1e-5) | (d1 < 1e-5), 1e-6, 0.01 * d0 / d1)
        h0 = np.fmin(h0, self.span)
        f1 = self.system.rhs(t0 + h0, h0 * f0 + y0)
        d2 = self._rms((f1 - f0) / scale) / h0
        dmax = np.fmax(d1, d2)  # a non-finite f1 leaves d1: the first step will tell
        h1 = np.where(dmax <= 1e-15, np.fmax(1e-6, h0 * 1e-3), _eighth_root(0.01 / dmax))
        h: FloatArray = np.fmin(np.fmin(100.0 * h0, h1), self.span)
        return h

    def _finish(self, slots: IntArray, code: int | IntArray) -> None:
        """Take ``slots`` out of the running: record their outcome, freeze them."""
        g = self.gid[slots]
        self.status[g] = code
        self.t_final[g] = self.t[slots]
        self.n_steps[g] = self.attempts - self.n_rej[slots]
        self.n_rejected[g] = self.n_rej[slots]
        self.alive[slots] = False
        self.n_alive -= slots.size
        # A frozen column keeps taking zero steps at its own time (tend = t, h = 0):
        # finite, harmless, and it never samples or finishes again.
        self.tend[slots] = self.t[slots]
        self.h[slots] = 0.0

    def _compress(self) -> None:
        """Keep only the running cases (their columns, in order)."""
        keep = np.flatnonzero(self.alive)
        self.span_removed += float(np.sum(self.span[~self.alive]))
        self.system = self.system.subset(keep)
        for name in ("y", "f"):
            setattr(self, name, getattr(self, name)[:, keep])
        for name in (
            "gid", "t", "t0", "tend", "span", "h", "alive", "n_rej", "cap", "bad", "nxt",
            "next_ts",
        ):  # fmt: skip
            setattr(self, name, getattr(self, name)[keep])
        self.m = keep.size
        self.ws = _Workspace(self.n, self.m)

    def _report(self) -> None:
        assert self.progress is not None
        done = np.where(self.alive, self.t - self.t0, self.span)
        fraction = (self.span_removed + float(np.sum(done))) / self.total_span
        self.reported = min(1.0, max(self.reported, fraction))
        self.progress(self.reported)

    # --- the step --------------------------------------------------------------------

    def run(self) -> None:
        """Step all running cases until each has finished or failed."""
        while self.n_alive:
            if self.attempts >= self.next_budget:
                budgets = self.budget[self.gid]
                self._finish(
                    np.flatnonzero(self.alive & (budgets <= self.attempts)), Status.MAX_STEPS
                )
                if not self.n_alive:
                    break
                self.next_budget = int(budgets[self.alive].min())
            self._step()
            if self.progress is not None and time.monotonic() >= self.next_report:
                self._report()
                self.next_report = time.monotonic() + PROGRESS_INTERVAL
            if 0 < self.n_alive <= COMPRESS_BELOW * self.m:
                self._compress()
        if self.progress is not None:
            self.progress(1.0)

    def _step(self) -> None:
        """Attempt one step for every active column; accept, reject, sample, finish."""
        t, h, tend, y, f = self.t, self.h, self.tend, self.y, self.f
        rem = tend - t
        last = h * _STRETCH >= rem  # a final step, stretched or shortened to end on tend
        # Hairer's test: the step no longer moves t by a tenth of itself (h below about
        # 5 ulp of t), on a step that is not the final one.
        underflow = (0.1 * h + t == t) > last
        if np.count_nonzero(underflow):
            slots = np.flatnonzero(underflow)
            codes = np.where(self.bad[slots], Status.NONFINITE, Status.STEP_UNDERFLOW)
            self._finish(slots, codes)
            if not self.n_alive:
                return
            rem = tend - t
            last = h * _STRETCH >= rem
        hs = np.where(last, rem, h)
        tnew = t + hs
        np.copyto(tnew, tend, where=last)
        self.attempts += 1

        # Stages 1..11 (k_0 = f is the last stage of the previous step).
        ws, rhs = self.ws, self.system.rhs
        comb, hh, ys, t_stage = ws.comb, ws.hh, ws.ys, ws.t_stage
        hh[...] = hs
        np.multiply(_C_COLUMN, hs, out=ws.tc)
        np.add(ws.tc, t, out=ws.tc)
        comb.begin(f)
        by_column, sums = not comb.by_row, comb.row
        for i in range(1, 12):
            np.multiply(sums[i - 1] if by_column else comb.sum(i - 1), hh, out=ys)
            np.add(ys, y, out=ys)  # y + h*sum: the input of stage i
            comb.add(rhs(t_stage[i], ys))
        ynew = _stage_input(comb.sum(_ROW_B), hh, y, ws.ynew)
        fnew = rhs(tnew, ynew)

        # Error: Hairer's combination of the 5th- and 3rd-order estimators, each scaled
        # by atol + rtol*max(|y|, |y_new|), over this case's own components.
        scale, w, e = ws.scale, ws.w, ws.e
        np.abs(y, out=scale)
        np.abs(ynew, out=w)
        np.maximum(scale, w, out=scale)
        np.multiply(scale, self.rtol, out=scale)
        np.add(scale, self.atol, out=scale)
        comb.sum(_ROWS_E.start)
        comb.sum(_ROWS_E.start + 1)
        np.divide(comb.acc[_ROWS_E], scale, out=e)
        np.multiply(e, e, out=e)
        # + 0*(y_new + f_new): NaN when either is non-finite (or their sum overflows),
        # a zero that changes nothing otherwise.
        np.add(ynew, fnew, out=w)
        np.multiply(w, 0.0, out=w)
        np.add(e[0], w, out=e[0])
        err5, err3 = (_summed_rows if ws.by_row else _accumulated_last)(e, ws.esum)
        den = np.maximum(err3 * 0.01 + err5, _TINY)  # both zero: err = 0; NaN stays NaN
        err = err5 * hs / np.sqrt(den * self.n)
        ok = err < 1.0
        factor = np.fmax(SAFETY / _eighth_root(err), MIN_FACTOR)  # NaN: MIN_FACTOR
        np.minimum(factor, self.cap, out=factor)
        hnew = np.multiply(factor, hs, out=factor)

        if np.count_nonzero(ok) == self.m:
            has = self.next_ts <= tnew
            if np.count_nonzero(has):
                self._sample(has, fnew, ynew, hs, tnew)
            self.y, ws.ynew = ynew, y
            self.f, self.t, self.h = fnew, tnew, hnew
            if self.capped:
                self.cap.fill(MAX_FACTOR)
                self.bad.fill(False)
                self.capped = False
        else:
            has = ok & (self.next_ts <= tnew)
            if np.count_nonzero(has):
                self._sample(has, fnew, ynew, hs, tnew)
            self.y = np.where(ok, ynew, y)
            self.f = np.where(ok, fnew, f)
            self.t = np.where(ok, tnew, t)
            self.h = hnew
            self.n_rej += ~ok
            self.cap = np.where(ok, MAX_FACTOR, 1.0)
            self.bad = ~np.isfinite(err)
            self.capped = True  # some case was rejected: cap and bad need a reset later
        if np.count_nonzero(last):
            done = last & ok
            if self.n_alive < self.m:
                done &= self.alive
            if np.count_nonzero(done):
                self._finish(np.flatnonzero(done), Status.SUCCESS)

    # --- samples ---------------------------------------------------------------------

    def _sample(
        self, has: BoolArray, fnew: FloatArray, ynew: FloatArray, hs: FloatArray, tnew: FloatArray
    ) -> None:
        """Write the samples inside the accepted steps of the columns ``has``."""
        p = np.flatnonzero(has)
        c, m, n = p.size, self.m, self.n
        y, ws = self.y, self.ws
        all_columns = not ws.by_row or 2 * c > m
        if all_columns:  # dense output for every column
            F = _dense_coefficients(
                ws.comb, _DENSE, self.system, y, ynew, fnew, ws.hh, ws.t_stage[13:], ws.ys, ws.F
            )
        else:  # only for the columns with samples
            comb = _Combiner(_ROWS[_DENSE:], n, c, n * c >= BY_ROW_ELEMENTS)
            ks = ws.comb.ks
            comb.begin(ks[0][:, p])
            for kj in ks[1:12]:
                comb.add(kj[:, p])
            y, ynew = y[:, p], ynew[:, p]
            F = _dense_coefficients(
                comb,
                0,
                self.system.subset(p),
                y,
                ynew,
                fnew[:, p],
                ws.hh[:, p],
                list(ws.tc[13:, p]),
                np.empty((n, c)),
                np.empty((7, n, c)),
            )

        # The samples in (t, tnew] of each column: indices start..end-1.
        gid, tn, start = (
            (self.gid, tnew, self.nxt) if c == m else (self.gid[p], tnew[p], self.nxt[p])
        )
        if self.shared:
            end: IntArray = np.searchsorted(self.t_pad, tn, side="right")
        else:
            end = start + 1
            while True:
                more = self.t_pad[end, gid] <= tn
                if not np.count_nonzero(more):
                    break
                end += more
        count = end - start
        total = int(count.sum())
        # Per sample: its column among the m running ones (tcol) and in F (fcol);
        # None where the samples are exactly those columns, in order.
        if total == c:
            k = start
            tcol = None if c == m else p
            fcol = tcol if all_columns else None
        else:  # several samples in some steps: one entry per (column, sample)
            rep = np.repeat(np.arange(c), count)
            k = np.arange(total) - np.repeat(np.cumsum(count) - count, count) + start[rep]
            gid, tn = gid[rep], tn[rep]
            tcol = p[rep]
            fcol = tcol if all_columns else rep
        ts = self._sample_times(k, gid)
        t_old, h = (self.t, hs) if tcol is None else (self.t[tcol], hs[tcol])
        if fcol is not None:
            F, y, ynew = F[:, :, fcol], y[:, fcol], ynew[:, fcol]
        s = (ts - t_old) / h
        s1 = 1.0 - s
        v = F[6] * s
        for Fi, x in ((F[5], s1), (F[4], s), (F[3], s1), (F[2], s), (F[1], s1), (F[0], s)):
            np.add(v, Fi, out=v)
            np.multiply(v, x, out=v)
        np.add(v, y, out=v)
        np.copyto(v, ynew, where=ts == tn)  # a sample on the step's end is y_new itself
        self.out[k, :, gid] = v.T
        if c == m:
            self.nxt, self.next_ts = end, self._sample_times(end, self.gid)
        else:
            self.nxt[p] = end
            self.next_ts[p] = self._sample_times(end, self.gid[p])

    def solution(self) -> Solution:
        """Return the result."""
        return Solution(
            y=self.out,
            success=self.status == Status.SUCCESS,
            status=self.status,
            t_final=self.t_final,
            n_steps=self.n_steps,
            n_rejected=self.n_rejected,
        )


def integrate(
    system: System,
    y0: FloatArray,
    t_eval: FloatArray,
    *,
    rtol: float,
    atol: float,
    max_steps: int | IntArray = DEFAULT_MAX_STEPS,
    progress: Callable[[float], None] | None = None,
) -> Solution:
    """Integrate a batch of independent cases with per-case adaptive DOP853.

    Parameters
    ----------
    system : System
        The right-hand side over the batch, and how to restrict it to some cases.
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
        all, or ``(B,)`` each case's own (a case stops on its own budget, whatever
        the others', so its result does not depend on its batch).
    progress : callable, optional
        Called about every :data:`PROGRESS_INTERVAL` seconds with the fraction of the
        total time span done (over all cases), non-decreasing, and with 1.0 at the end.

    Returns
    -------
    Solution
        Samples and per-case outcome. A case whose step size underflows, whose state
        or derivative becomes non-finite, or that exceeds ``max_steps`` is marked
        failed with NaN samples from then on; the other cases are not affected.

    Raises
    ------
    ValueError
        For inputs of the wrong shape or value, or an ``rhs`` that returns an array of
        the wrong shape or type (checked on its first call).

    Notes
    -----
    Floating-point warnings are silenced while integrating (a failing case is data,
    reported in :attr:`Solution.status`); that includes those of ``system.rhs``.
    """
    y0 = np.array(y0, dtype=np.float64)
    t_eval = np.array(t_eval, dtype=np.float64)
    if y0.ndim != 2 or y0.shape[0] == 0:
        raise ValueError(f"y0 must have shape (n, B) with n >= 1; got {y0.shape}")
    b = y0.shape[1]
    if t_eval.ndim not in (1, 2) or t_eval.shape[0] == 0:
        raise ValueError(f"t_eval must have shape (K,) or (K, B) with K >= 1; got {t_eval.shape}")
    if t_eval.ndim == 2 and t_eval.shape[1] != b:
        raise ValueError(f"t_eval has {t_eval.shape[1]} columns for {b} cases")
    if not np.all(np.isfinite(t_eval)) or not np.all(np.diff(t_eval, axis=0) > 0.0):
        raise ValueError("t_eval must be finite and strictly increasing along axis 0")
    if not (np.isfinite(rtol) and rtol >= 0.0 and np.isfinite(atol) and atol > 0.0):
        raise ValueError(f"need rtol >= 0 and atol > 0, both finite; got {rtol=}, {atol=}")
    budget = np.broadcast_to(np.asarray(max_steps), (b,)).astype(np.intp)
    if budget.shape != (b,) or (b and int(budget.min()) < 1):
        raise ValueError(
            f"max_steps must be at least 1 for each of the {b} cases; got {max_steps}"
        )
    if b == 0 or t_eval.shape[0] == 1:
        out = np.repeat(y0[None], t_eval.shape[0], axis=0)
        t_end = np.broadcast_to(t_eval[-1], (b,)).copy()
        zeros = np.zeros(b, dtype=np.intp)
        if progress is not None:
            progress(1.0)
        return Solution(out, np.ones(b, dtype=bool), zeros.copy(), t_end, zeros, zeros.copy())
    with np.errstate(all="ignore"):
        run = _Run(system, y0, t_eval, float(rtol), float(atol), budget, progress)
        run.run()
    return run.solution()
