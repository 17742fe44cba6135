"""The measurement fits of ``ggstab simulate`` on the shipped examples: their cost.

After the integration, ``simulate`` measures each spacecraft's libration frequencies
(:func:`ggstab.numerics.tones.tones`: spectral peaks refined jointly by variable
projection) and, for an unstable or damped one, its growth rate
(:func:`ggstab.numerics.growth.growth_rate`: matrix pencil, then variable projection).
This prints, for each file in ``configs/`` with the default ``simulate`` run (one
process, as ``ggstab simulate configs/*.toml``): the fits made, their wall and CPU
time (the CPU time is less disturbed by a shared machine's load), the whole run's,
and the fits' total against the target of issue 21 (the whole
``simulate configs/*.toml`` within 5 s, so the fits well under 3 s). At commit
d67a2f2 (scipy's MINPACK refinements) the fits took 53 s of the 57 s run: a damped or
wheeled libration is no sum of steady tones, and the tone refinement crawled for up
to 1550 evaluations along the valley of a cancelling pair before reporting NaN.

Run: ``python benchmarks/bench_fits.py``.
"""

from __future__ import annotations

import os

import recording

# As the CLI does (ggstab.cli.run): small linear algebra, one BLAS thread.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import ggstab.simulate.run as run
from ggstab.config import load_case
from ggstab.domain import SimulationSettings

CONFIGS = Path(__file__).resolve().parent.parent / "configs"
#: Issue 21: the fits of all the shipped examples together (seconds).
TARGET_S = 2.0
#: At commit d67a2f2, on this machine, unloaded: the fits' share of the 57 s run.
BEFORE_S = 53.0


def _timed(f: Callable[..., Any], spent: list[tuple[float, float]]) -> Callable[..., Any]:
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            return f(*args, **kwargs)
        finally:
            spent.append((time.perf_counter() - t0, time.process_time() - c0))

    return wrapper


def main() -> None:
    tones_spent: list[tuple[float, float]] = []
    growth_spent: list[tuple[float, float]] = []
    run.tones = _timed(run.tones, tones_spent)  # type: ignore[assignment]
    run.growth_rate = _timed(run.growth_rate, growth_spent)  # type: ignore[assignment]
    settings = SimulationSettings()
    total_fits = total_cpu = total_run = 0.0
    print(
        f"{'file':<24} {'tone fits':>9} {'growth fits':>11} {'fits (s)':>9} "
        f"{'fits CPU (s)':>12} {'run (s)':>8}"
    )
    for path in sorted(CONFIGS.glob("*.toml")):
        tones_spent.clear()
        growth_spent.clear()
        t0 = time.perf_counter()
        run.simulate_cases([load_case(path)], settings)
        whole = time.perf_counter() - t0
        fits = sum(w for w, _ in tones_spent + growth_spent)
        cpu = sum(c for _, c in tones_spent + growth_spent)
        total_fits += fits
        total_cpu += cpu
        total_run += whole
        print(
            f"{path.stem:<24} {len(tones_spent):>9} {len(growth_spent):>11} "
            f"{fits:>9.2f} {cpu:>12.2f} {whole:>8.2f}"
        )
    print(
        f"all fits: {total_fits:.2f} s ({total_cpu:.2f} s of CPU) of {total_run:.1f} s "
        f"simulated (target: within {TARGET_S:g} s; d67a2f2: {BEFORE_S:g} s)"
    )


if __name__ == "__main__":
    recording.run(main, __file__)
