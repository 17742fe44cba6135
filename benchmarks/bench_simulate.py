"""Nonlinear simulation: whole commands against their references, cost per step, accuracy.

Prints, on this machine, each figure beside its reference (issue 21's targets):

* one spacecraft (Psiaki's body, 1° on each angle), 100 orbits: the whole
  ``ggstab simulate configs/psiaki.toml --orbits 100`` process against Basilisk's
  integration alone of the same run (RK4 at a 2 s step: ``basilisk_reference.py``, run
  with ``--basilisk-python PYTHON``, an interpreter that has ``pip install bsk``; without
  one the reference is the figure recorded last), interleaved, best of 3 (target ≤ 0.3×);
* ``ggstab simulate configs/*.toml``, the shipped examples, whole process (target ≤ 5 s);
* a sweep of 10⁴ spacecraft × 20 orbits with ``[simulation]`` (50 samples per orbit:
  ``configs/sweeps/mc-deployment-error.toml`` with more samples and orbits), whole process,
  serially with the default threads and with one (target ≤ 10 s);
* the compiled integrator's cost per step attempt on one thread, with samples and without,
  and batches of 1, 10² and 10⁴ spacecraft × 20 orbits on one thread and on all cores;
* accuracy at the default tolerance: measured frequencies at 0.1° against linear theory
  (target 1e-4 relative) and the Jacobi integral's drift over 100 orbits (target 1e-9).

Every whole-command time includes the interpreter's start, the imports and numba's loading
of the cached machine code (the first run after installing compiles it, ~10-20 s, once;
this script runs each command once untimed first).

Run: ``python benchmarks/bench_simulate.py [--basilisk-python PYTHON] [--batch N]``.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile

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
from ggstab.numerics.compiled import threads
from ggstab.numerics.dop853 import integrate
from ggstab.simulate.batch import sample_times
from ggstab.simulate.run import simulate_cases

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ROOT / "configs"
BASILISK_SCRIPT = Path(__file__).resolve().parent / "basilisk_reference.py"
PSIAKI = np.array([95.0, 110.0, 20.0])
RTOL = SimulationSettings().rtol
ORBITS = 20
SAMPLES = 50
#: Basilisk's integration of the 100-orbit run, recorded here on 2026-12-24 (bsk 2.12.1):
#: the reference when no Basilisk interpreter is given.
BASILISK_RECORDED_S = 6.18


def _ggstab(*args: str) -> list[str]:
    return [sys.executable, "-m", "ggstab", *args]


def _wall(command: list[str], **kw: object) -> float:
    t = time.perf_counter()
    subprocess.run(command, check=False, capture_output=True, cwd=ROOT, **kw)  # type: ignore[call-overload]
    return time.perf_counter() - t


def _seconds(f: object) -> float:
    t = time.perf_counter()
    f()  # type: ignore[operator]
    return time.perf_counter() - t


def _basilisk(python: str | None, orbits: float) -> float | None:
    if python is None:
        return None
    out = subprocess.run(
        [python, str(BASILISK_SCRIPT), "--orbits", str(orbits), "--repeat", "1"],
        check=True,
        capture_output=True,
        text=True,
    )
    return float(out.stdout.strip().splitlines()[-1])


def _verdict(value: float, target: float, below: bool = True) -> str:
    met = value <= target if below else value >= target
    return "meets" if met else "MISSES"


def one_spacecraft(basilisk_python: str | None) -> None:
    command = _ggstab("simulate", "configs/psiaki.toml", "--orbits", "100")
    short = _ggstab("simulate", "configs/psiaki.toml", "--orbits", "1")
    _wall(command)  # compile or load the cache once
    ours: list[float] = []
    fixed: list[float] = []
    theirs: list[float] = []
    for _ in range(3):  # interleaved: other load on the machine falls on both
        ours.append(_wall(command))
        fixed.append(_wall(short))
        b = _basilisk(basilisk_python, 100.0)
        if b is not None:
            theirs.append(b)
    reference = min(theirs) if theirs else BASILISK_RECORDED_S
    source = "measured now" if theirs else "recorded, no --basilisk-python given"
    ratio = min(ours) / reference
    model, y0 = AttitudeModel.from_principal(PSIAKI[None, :]), _start(1)
    tau = sample_times(np.full(1, 2 * math.pi / 100), 100 * 100 + 1)
    integrate(model, y0, tau, rtol=RTOL, atol=RTOL)
    alone = min(
        _seconds(lambda: integrate(model, y0, tau, rtol=RTOL, atol=RTOL)) for _ in range(5)
    )
    print(
        f"one spacecraft, 100 orbits: ggstab simulate, whole process {min(ours):.2f} s; "
        f"Basilisk's integration alone (RK4, 2 s step) {reference:.2f} s ({source}); "
        f"ratio {ratio:.2f} (target <= 0.3: {_verdict(ratio, 0.3)})"
    )
    print(
        f"  its floor: the same command for 1 orbit (start-up, imports, numba loading its "
        f"cached code, the fits of a short record) {min(fixed):.2f} s, "
        f"{min(fixed) / reference:.2f}x Basilisk's 100 orbits; ggstab's integration of the "
        f"100 orbits alone {1e3 * alone:.1f} ms, {alone / reference:.4f}x"
    )


def shipped_examples() -> None:
    files = sorted(str(p.relative_to(ROOT)) for p in CONFIGS.glob("*.toml"))
    command = _ggstab("simulate", *files)
    _wall(command)
    best = min(_wall(command) for _ in range(3))
    print(
        f"ggstab simulate configs/*.toml ({len(files)} files), whole process: {best:.2f} s "
        f"(target <= 5 s: {_verdict(best, 5.0)})"
    )


def simulated_sweep(cases: int) -> None:
    text = (CONFIGS / "sweeps" / "mc-deployment-error.toml").read_text(encoding="utf-8")
    text = text.replace("samples = 300", f"samples = {cases}").replace(
        "orbits = 5", f"orbits = {ORBITS}"
    )
    assert f"samples = {cases}" in text
    assert f"orbits = {ORBITS}" in text
    with tempfile.TemporaryDirectory() as folder:
        spec = Path(folder) / "simulated.toml"
        spec.write_text(text, encoding="utf-8")
        command = _ggstab("sweep", str(spec))
        _wall(command)
        for label, env in (
            (f"{threads()} threads (default)", None),
            ("1 thread", {**os.environ, "GGSTAB_THREADS": "1"}),
        ):
            best = min(_wall(command, env=env) for _ in range(2))
            target = 10.0 * cases / 10_000
            print(
                f"sweep of {cases} spacecraft x {ORBITS} orbits with [simulation] "
                f"({SAMPLES} samples per orbit), whole process, {label}: {best:.2f} s"
                + (f" (target <= {target:g} s: {_verdict(best, target)})" if env is None else "")
            )


def _bodies(n: int, seed: int = 1) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.asarray(PSIAKI * (1.0 + 0.02 * rng.standard_normal((n, 3))))


def _start(n: int) -> np.ndarray:
    return initial_state(np.radians(np.ones((3, n))), np.zeros((3, n)))


def _tau(n: int, per_orbit: int = SAMPLES) -> np.ndarray:
    return sample_times(np.full(n, 2 * math.pi / per_orbit), ORBITS * per_orbit + 1)


def step_cost() -> None:
    n = 1000
    model, y0 = AttitudeModel.from_principal(_bodies(n)), _start(n)
    for per_orbit, label in ((SAMPLES, f"{SAMPLES} samples per orbit"), (1, "no samples")):
        tau = _tau(n, per_orbit)
        integrate(model, y0, tau, rtol=RTOL, atol=RTOL, threads=1)
        best = math.inf
        for _ in range(3):
            t = time.process_time()
            s = integrate(model, y0, tau, rtol=RTOL, atol=RTOL, threads=1)
            best = min(best, time.process_time() - t)
        attempts = int(s.n_steps.sum() + s.n_rejected.sum())
        print(
            f"compiled DOP853, one thread, {label}: {1e6 * best / attempts:.2f} us CPU per "
            f"step attempt ({attempts / (n * ORBITS):.1f} steps per orbit)"
        )


def batches(largest: int) -> None:
    for n in (1, 100, largest):
        model, y0, tau = AttitudeModel.from_principal(_bodies(n)), _start(n), _tau(n)
        figures = []
        for count in (1, threads()):
            t = time.perf_counter()
            integrate(model, y0, tau, rtol=RTOL, atol=RTOL, threads=count)
            wall = time.perf_counter() - t
            figures.append(f"{count} thread{'s' * (count > 1)} {wall:7.3f} s")
        print(f"batch of {n:>6} x {ORBITS} orbits: integration " + ", ".join(figures))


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
    parser.add_argument(
        "--basilisk-python",
        default=os.environ.get("BASILISK_PYTHON"),
        help="a Python with Basilisk (pip install bsk) for the reference figure",
    )
    parser.add_argument("--batch", type=int, default=10_000, help="the largest batch and sweep")
    args = parser.parse_args()
    print(f"CPUs available: {threads()}; load average {os.getloadavg()[0]:.1f}")
    one_spacecraft(args.basilisk_python)
    shipped_examples()
    simulated_sweep(args.batch)
    step_cost()
    batches(args.batch)
    accuracy()


if __name__ == "__main__":
    recording.run(main, __file__)
