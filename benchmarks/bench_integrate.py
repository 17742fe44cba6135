"""Per-step cost of ggstab.simulate.integrate itself, with the right-hand side excluded.

The system has n = 7 components per case (the size of an attitude state: quaternion
and rate): three rotating pairs and one decaying component, a 2-call numpy rhs. Its
time is measured inside the run (a perf_counter pair per call) and subtracted; the rest,
divided by the iterations, is the integrator's overhead per step attempt. Two sampling
regimes: the two ends only, and about one sample per step. For B = 1, scipy's
``solve_ivp(method="DOP853")`` on the same case is timed the same way for comparison.
Run: ``python benchmarks/bench_integrate.py``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.integrate import solve_ivp

from ggstab.simulate.integrate import integrate

N = 7
SWAP = np.array([1, 0, 3, 2, 5, 4, 6])


class Rotations:
    def __init__(self, w: np.ndarray, clock: list[float]) -> None:
        self.w = w  # (n, B): d/dt (x, v) = (w v, -w x); last row: -w y
        self.clock = clock

    def rhs(self, t: np.ndarray, y: np.ndarray) -> np.ndarray:
        t0 = time.perf_counter()
        out = np.multiply(y[SWAP], self.w)
        self.clock[0] += time.perf_counter() - t0
        self.clock[1] += 1
        return out

    def subset(self, index: np.ndarray) -> Rotations:
        return Rotations(self.w[:, index], self.clock)


def rates(b: int, rng: np.random.Generator) -> np.ndarray:
    omega = rng.uniform(1.0, 1.2, (3, b)) * np.array([[1.0], [2.0], [3.0]])
    w = np.empty((N, b))
    w[0:6:2], w[1:6:2] = omega, -omega
    w[6] = -0.5
    return w


def measure(b: int, samples: int, rtol: float, repeats: int) -> tuple[float, float, int]:
    """Return (integrator s/iteration, rhs s/call, iterations), best of ``repeats``."""
    rng = np.random.default_rng(1)
    w = rates(b, rng)
    y0 = rng.uniform(-1.0, 1.0, (N, b))
    t = np.linspace(0.0, 60.0, samples)
    best = (np.inf, 0.0, 0)
    for _ in range(repeats):
        clock = [0.0, 0]
        start = time.perf_counter()
        sol = integrate(Rotations(w, clock), y0, t, rtol=rtol, atol=rtol)
        total = time.perf_counter() - start
        iterations = int((sol.n_steps + sol.n_rejected).max())
        own = (total - clock[0]) / iterations
        if own < best[0]:
            best = (own, clock[0] / clock[1], iterations)
    return best


def scipy_step(samples: int, rtol: float) -> tuple[float, float]:
    """Return (scipy's own s/step, rhs s/call) for one case."""
    w = rates(1, np.random.default_rng(1))[:, 0]
    y0 = np.random.default_rng(1).uniform(-1.0, 1.0, (N, 1))[:, 0]
    clock = [0.0, 0]

    def f(t: float, y: np.ndarray) -> np.ndarray:
        t0 = time.perf_counter()
        out = np.multiply(y[SWAP], w)
        clock[0] += time.perf_counter() - t0
        clock[1] += 1
        return out

    start = time.perf_counter()
    sol = solve_ivp(
        f, (0.0, 60.0), y0, method="DOP853", rtol=rtol, atol=rtol,
        t_eval=np.linspace(0.0, 60.0, samples),
    )  # fmt: skip
    total = time.perf_counter() - start
    steps = int(sol.nfev - 1) // 12  # attempts: 12 evaluations each (FSAL) + 2 initial
    return (total - clock[0]) / steps, clock[0] / clock[1]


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
    main()
