"""Nonlinear simulation: cost per simulated orbit, batch throughput, accuracy.

Prints, on this machine:

* one spacecraft (Psiaki's body, 1° on each angle, 20 orbits): seconds per simulated
  orbit, integration alone and the whole ``simulate`` path, beside Basilisk's figure
  (about 0.031 s per orbit, RK4 at a 2 s step, on a 2-core machine);
* the same with scipy's ``solve_ivp(DOP853)``, one case, and on a stacked batch of 100
  (one shared step and one RMS norm for all: why ggstab steps each case on its own);
* batches of 1, 10² and 10⁴ spacecraft × 20 orbits: cost per spacecraft-orbit, and the
  10⁴ batch's wall time through ``simulate_batch`` in sweep-sized chunks (target: a
  minute on this 2-core machine);
* accuracy at the default tolerance: measured frequencies at 0.1° against linear theory
  (target 1e-4 relative) and the Jacobi integral's drift over 100 orbits (target 1e-9).

Run: ``python benchmarks/bench_simulate.py [--batch N]`` (the largest batch, default 10⁴).
"""

from __future__ import annotations

import argparse
import os

import recording

# As the CLI does (ggstab.cli.run): small linear algebra, one BLAS thread.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import math
import time
from pathlib import Path

import numpy as np

from ggstab.config import load_case
from ggstab.core.motion.equations import AttitudeModel, initial_state
from ggstab.domain import SimulationSettings
from ggstab.numerics.dop853 import integrate
from ggstab.simulate.batch import sample_times, simulate_batch
from ggstab.simulate.run import MAX_SAMPLE_POINTS, simulate_cases

CONFIGS = Path(__file__).resolve().parent.parent / "configs"
PSIAKI = np.array([95.0, 110.0, 20.0])
RTOL = SimulationSettings().rtol
ORBITS = 20
SAMPLES = 100
BASILISK_S_PER_ORBIT = 0.031


def _bodies(n: int, seed: int = 1) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return PSIAKI * (1.0 + 0.02 * rng.standard_normal((n, 3)))


def _start(n: int) -> np.ndarray:
    return initial_state(np.radians(np.ones((3, n))), np.zeros((3, n)))


def _tau(n: int) -> np.ndarray:
    return sample_times(np.full(n, 2 * math.pi / SAMPLES), ORBITS * SAMPLES + 1)


def _best(f: object, repeat: int = 3) -> float:
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()  # type: ignore[operator]
        best = min(best, time.perf_counter() - t0)
    return best


def one_spacecraft() -> None:
    model = AttitudeModel.from_principal(PSIAKI[None, :])
    y0, tau = _start(1), _tau(1)
    t = _best(lambda: integrate(model, y0, tau, rtol=RTOL, atol=RTOL))
    steps = int(integrate(model, y0, tau, rtol=RTOL, atol=RTOL).n_steps[0])
    case = load_case(CONFIGS / "psiaki.toml")
    whole = _best(lambda: simulate_cases([case], SimulationSettings()))
    print(f"one spacecraft, {ORBITS} orbits, rtol {RTOL:g}: {steps / ORBITS:.1f} steps per orbit")
    print(
        f"  integration {t / ORBITS * 1e3:.1f} ms per orbit; whole simulate path "
        f"(angles, linear prediction, measurements) {whole / ORBITS * 1e3:.1f} ms per orbit; "
        f"Basilisk {BASILISK_S_PER_ORBIT * 1e3:.0f} ms per orbit "
        f"({BASILISK_S_PER_ORBIT / t * ORBITS:.1f}x)"
    )


def against_scipy() -> None:
    from scipy.integrate import solve_ivp

    for n in (1, 100):
        model = AttitudeModel.from_principal(_bodies(n))
        y0, tau = _start(n), _tau(n)

        def f(t: float, y: np.ndarray, n: int = n, model: AttitudeModel = model) -> np.ndarray:
            return model.rhs(np.full(n, t), y.reshape(7, n)).ravel()

        def stacked(f: object = f, y0: np.ndarray = y0, tau: np.ndarray = tau) -> object:
            return solve_ivp(
                f,  # type: ignore[arg-type]
                (0.0, tau[-1, 0]),
                y0.ravel(),
                method="DOP853",
                rtol=RTOL,
                atol=RTOL,
                t_eval=tau[:, 0],
            )

        t_scipy = _best(stacked, repeat=1)
        steps = len(stacked().t)  # type: ignore[attr-defined]
        t_ours = _best(lambda m=model, y=y0, s=tau: integrate(m, y, s, rtol=RTOL, atol=RTOL), 1)
        print(
            f"scipy solve_ivp(DOP853), {n} stacked: {t_scipy / (n * ORBITS) * 1e3:.3f} ms per "
            f"spacecraft-orbit (one shared step, {steps} output points); ggstab "
            f"{t_ours / (n * ORBITS) * 1e3:.3f} ms, each case its own step"
        )


def batches(largest: int) -> None:
    for n in (1, 100, largest):
        model = AttitudeModel.from_principal(_bodies(n))
        y0, tau = _start(n), _tau(n)
        t = _best(lambda m=model, y=y0, s=tau: integrate(m, y, s, rtol=RTOL, atol=RTOL), 1)
        print(
            f"batch of {n:>6}: integration {t:7.2f} s, "
            f"{t / (n * ORBITS) * 1e3:.4f} ms per spacecraft-orbit"
        )
    n = largest
    bodies = _bodies(n)
    i1, i2, i3 = bodies.T
    chunk = MAX_SAMPLE_POINTS // (ORBITS * SAMPLES + 1)
    t0 = time.perf_counter()
    for start in range(0, n, chunk):
        b = bodies[start : start + chunk]
        m = len(b)
        sl = slice(start, start + m)
        simulate_batch(
            b,
            ((i2[sl] - i1[sl]) / i3[sl], (i2[sl] - i3[sl]) / i1[sl], (i1[sl] - i3[sl]) / i2[sl]),
            np.zeros(m, dtype=bool),
            np.radians(np.ones((3, m))),
            np.zeros((3, m)),
            _tau(m),
            RTOL,
        )
    total = time.perf_counter() - t0
    print(
        f"{n} spacecraft x {ORBITS} orbits through simulate_batch in chunks of {chunk}: "
        f"{total:.1f} s (target: within {60 * n / 10_000:g} s, 60 s per 10^4)"
    )


def accuracy() -> None:
    names = ("psiaki", "debra-delp", "cubesat-boom", "full-tensor")
    cases = [load_case(CONFIGS / f"{n}.toml") for n in names]
    small = SimulationSettings(angles_rad=(math.radians(0.1),) * 3)
    worst = 0.0
    for s in simulate_cases(cases, small):
        assert s.frequencies_over_omega is not None
        pitch, (f1, f2) = s.frequencies_over_omega
        lp, (l1, l2) = s.linear_frequencies_over_omega
        worst = max(worst, *(abs(a / b - 1.0) for a, b in ((pitch, lp), (f1, l1), (f2, l2))))
    print(
        f"0.1° start, {ORBITS} orbits: frequencies within {worst:.1e} of linear theory "
        "(target 1e-4)"
    )
    drift = max(
        s.jacobi_relative_drift for s in simulate_cases(cases, SimulationSettings(orbits=100))
    )
    print(f"100 orbits at rtol {RTOL:g}: largest Jacobi drift {drift:.1e} (target 1e-9)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batch", type=int, default=10_000, help="the largest batch")
    largest = parser.parse_args().batch
    one_spacecraft()
    against_scipy()
    batches(largest)
    accuracy()


if __name__ == "__main__":
    recording.run(main, __file__)
