"""Speed of the eccentric-orbit Floquet charts, in cells per second.

Prints, for a grid of cells integrated together (one batched RK4 integration per
chunk of cells, never a loop of solves):

* the linear pitch monodromy about θ = 0 (the cheap chart: ``map --plane
  eccentricity --about zero`` computes only this);
* the forced periodic libration by shooting plus its variational monodromy (what
  ``--about periodic`` and the CSV add);
* linear roll–yaw (4×4 monodromy), what ``map --eccentricity E`` adds per cell;
* the step count used, and its convergence (traces at twice the steps).

Run: ``python benchmarks/bench_eccentric.py``.
"""

from __future__ import annotations

import time

import numpy as np
import recording

from ggstab.core.eccentric import linear_pitch, periodic_pitch, roll_yaw_floquet, steps_for
from ggstab.core.eccentric.chart import centres


def rate(label: str, cells: int, fn) -> None:  # type: ignore[no-untyped-def]
    t0 = time.perf_counter()
    fn()
    dt = time.perf_counter() - t0
    print(f"{label:<46} {cells:>7} cells  {dt:7.2f} s  {cells / dt:9.0f} cells/s")


def main() -> None:
    k, e = np.meshgrid(centres(-1, 1, 161), centres(0, 0.5, 81))
    n = steps_for(0.5)
    print(f"(k_P, e) grid 161 x 81 over e in [0, 0.5]: {n} RK4 steps per orbit")
    rate("pitch about θ = 0 (linear monodromy)", k.size, lambda: linear_pitch(k, e))
    rate("pitch periodic libration + variational", k.size, lambda: periodic_pitch(k, e))
    kr, ky = np.meshgrid(centres(-1, 1, 101), centres(-1, 1, 101))
    rate("roll–yaw monodromy at e = 0.1", kr.size, lambda: roll_yaw_floquet(kr, ky, 0.1))
    sample = np.array([-0.5, 0.07, 0.2, 0.6, 0.9])
    for ecc in (0.1, 0.5, 0.9):
        m = steps_for(ecc)
        a = linear_pitch(sample, ecc, m).trace
        b = linear_pitch(sample, ecc, 2 * m).trace
        rel = np.max(np.abs(a - b) / np.maximum(1.0, np.abs(b)))
        print(f"e = {ecc}: {m} steps; at twice the steps traces change by {rel:.1e} (relative)")


if __name__ == "__main__":
    recording.run(main, __file__)
