"""Per-step cost of ggstab.numerics.dop853 itself, with the right-hand side excluded.

The system has n = 7 components per case (the size of an attitude state: quaternion
and rate): three rotating pairs and one decaying component, a 2-call numpy rhs. Its
calls are counted, its cost per call is timed alone on arrays of the same shape, and
that is subtracted; the rest, divided by the iterations, is the integrator's overhead
per step attempt. Two sampling
regimes: the two ends only, and about one sample per step. For B = 1, scipy's
``solve_ivp(method="DOP853")`` on the same case is timed the same way for comparison.
Run: ``python benchmarks/bench_integrate.py``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import recording
from scipy.integrate import solve_ivp

from ggstab.numerics.dop853 import integrate

N = 7
SWAP = np.array([1, 0, 3, 2, 5, 4, 6])


class Rotations:
    def __init__(self, w: np.ndarray, clock: list[float]) -> None:
        self.w = w  # (n, B): d/dt (x, v) = (w v, -w x); last row: -w y
        self.clock = clock

    def rhs(self, t: np.ndarray, y: np.ndarray) -> np.ndarray:
        self.clock[1] += 1
        return np.multiply(y[SWAP], self.w)

    def subset(self, index: np.ndarray) -> Rotations:
        return Rotations(self.w[:, index], self.clock)


def rates(b: int, rng: np.random.Generator) -> np.ndarray:
    omega = rng.uniform(1.0, 1.2, (3, b)) * np.array([[1.0], [2.0], [3.0]])
    w = np.empty((N, b))
    w[0:6:2], w[1:6:2] = omega, -omega
    w[6] = -0.5
    return w


def rhs_cost(w: np.ndarray, y: np.ndarray) -> float:
    """Return the best time of one rhs call on arrays of this shape."""
    system = Rotations(w, [0.0, 0])
    t = np.zeros(y.shape[1])
    number = max(1, 20_000 // y.shape[1])
    best = np.inf
    for _ in range(7):
        start = time.perf_counter()
        for _ in range(number):
            system.rhs(t, y)
        best = min(best, (time.perf_counter() - start) / number)
    return best


def measure(b: int, samples: int, rtol: float, repeats: int) -> tuple[float, float, int]:
    """Return (integrator s/iteration, rhs s/call, iterations), best of ``repeats``."""
    rng = np.random.default_rng(1)
    w = rates(b, rng)
    y0 = rng.uniform(-1.0, 1.0, (N, b))
    t = np.linspace(0.0, 60.0, samples)
    rhs = rhs_cost(w, y0)
    best = (np.inf, rhs, 0)
    for _ in range(repeats):
        clock = [0.0, 0]
        start = time.perf_counter()
        sol = integrate(Rotations(w, clock), y0, t, rtol=rtol, atol=rtol)
        total = time.perf_counter() - start
        iterations = int((sol.n_steps + sol.n_rejected).max())
        # Calls on shrinking active sets cost at most the full-batch time: an upper
        # bound on the rhs, so a lower bound on the integrator's own time.
        own = (total - clock[1] * rhs) / iterations
        best = min(best, (own, rhs, iterations))
    return best


def scipy_step(samples: int, rtol: float) -> tuple[float, float]:
    """Return (scipy's own s/step, rhs s/call) for one case."""
    w = rates(1, np.random.default_rng(1))[:, 0]
    y0 = np.random.default_rng(1).uniform(-1.0, 1.0, (N, 1))[:, 0]
    calls = [0]

    def f(t: float, y: np.ndarray) -> np.ndarray:
        calls[0] += 1
        return np.multiply(y[SWAP], w)

    rhs = rhs_cost(w[:, None], y0[:, None])
    start = time.perf_counter()
    sol = solve_ivp(
        f, (0.0, 60.0), y0, method="DOP853", rtol=rtol, atol=rtol,
        t_eval=np.linspace(0.0, 60.0, samples),
    )  # fmt: skip
    total = time.perf_counter() - start
    steps = int(sol.nfev - 1) // 12  # attempts: 12 evaluations each (FSAL) + 2 initial
    return (total - calls[0] * rhs) / steps, rhs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rtol", type=float, default=1e-9)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print(f"integrator overhead per step attempt, rhs excluded (n = {N}, rtol = {args.rtol:g})")
    print(
        f"{'B':>6} {'samples':>8} {'steps':>6} {'own/step':>10} {'per case':>10} {'rhs/call':>9}"
    )
    for b in (1, 100, 10_000):
        for label, samples in (("ends", 2), ("~1/step", 0)):
            iterations = measure(b, 2, args.rtol, 1)[2]
            k = 2 if samples == 2 else iterations
            own, rhs, iterations = measure(b, k, args.rtol, args.repeats)
            print(
                f"{b:>6} {label:>8} {iterations:>6} {own * 1e6:>8.1f}us "
                f"{own / b * 1e9:>8.1f}ns {rhs * 1e6:>7.1f}us"
            )
    for label, samples in (("ends", 2), ("~1/step", 0)):
        k = 2 if samples == 2 else measure(1, 2, args.rtol, 1)[2]
        own, rhs = scipy_step(k, args.rtol)
        print(f"scipy solve_ivp DOP853, B = 1, {label}: {own * 1e6:.1f} us/step (rhs excluded)")


if __name__ == "__main__":
    recording.run(main, __file__)
