"""Speed of the map: classification near memory bandwidth, and whole-command wall times.

Prints:

* classification of a 4096 x 4096 grid (materialized k_R and k_Y arrays) beside a
  plain ``numpy.add`` of the same two arrays (the memory-bandwidth floor), measured
  in alternating rounds, with its thread pool and without (what it costs when the
  other core is busy), and the same grid from its row and column vectors
  (``rasterize``, what ``map`` does: runs between closed-form windows);
* the same with a pitch wheel: ``rasterize(grid, H)``, what
  ``map --wheel-momentum-ratio H`` does (target: the rigid map's ratio to the floor),
  for several H; and ``classify_wheel`` on the materialized arrays (the cell path,
  which scattered points take; for reference);
* wall time of ``ggstab map --out regions.png`` on defaults, interpreter start
  included (target: about 1.5 s on the project's 2-core machine);
* wall time of a 1001 x 1001 CSV (target: a couple of seconds).

Run: ``python benchmarks/bench_map.py``.
"""

from __future__ import annotations

import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import recording

import ggstab.core.rigid.classifier as classifier
from ggstab import classify
from ggstab.core.gyrostat.wheel import classify_wheel
from ggstab.core.plane import Grid, rasterize

GGSTAB = [sys.executable, "-m", "ggstab"]


def best(repeats: int, fn, *args):  # type: ignore[no-untyped-def]
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(*args)
        times.append(time.perf_counter() - t0)
    return min(times)


def wall(args: list[str], repeats: int = 3) -> float:
    def run() -> None:
        subprocess.run([*GGSTAB, *args], check=True, capture_output=True)

    return best(repeats, run)


def one_thread(k_r: np.ndarray, k_y: np.ndarray) -> np.ndarray:
    """``classify`` with its thread pool off (every block on this thread)."""
    threaded = classifier._THREADED
    classifier._THREADED = 1 << 62
    try:
        return classify(k_r, k_y)
    finally:
        classifier._THREADED = threaded


def main() -> None:
    n = 4096
    grid = Grid.square(n)
    k_r = np.repeat(grid.k_r, n).reshape(n, n)
    k_y = np.tile(grid.k_y, n).reshape(n, n)
    # Side by side: the floor and the two classifications alternate, round after
    # round, and each keeps its best, so a burst of load on the shared machine
    # cannot favour one of them.
    t_add = t_classify = t_single = t_raster = math.inf
    for _ in range(7):
        t_add = min(t_add, best(1, np.add, k_r, k_y))
        t_classify = min(t_classify, best(1, classify, k_r, k_y))
        t_single = min(t_single, best(1, one_thread, k_r, k_y))
        t_raster = min(t_raster, best(1, rasterize, grid))
    print(f"{n} x {n} grid ({n * n / 1e6:.1f} M cells), best of 7 alternating rounds")
    print(f"  numpy.add(k_R, k_Y)   floor     {t_add * 1e3:7.1f} ms   (one thread)")
    print(
        f"  classify(k_R, k_Y)              {t_classify * 1e3:7.1f} ms   "
        f"{t_classify / t_add:4.2f} x floor (target <= 3)"
    )
    print(
        f"  classify(k_R, k_Y), one thread  {t_single * 1e3:7.1f} ms   "
        f"{t_single / t_add:4.2f} x floor (its cost when the other core is busy)"
    )
    print(
        f"  rasterize(grid) (row/col vecs)  {t_raster * 1e3:7.1f} ms   "
        f"{t_raster / t_add:4.2f} x floor (target <= 2)"
    )
    for big_h in (0.5, 0.05, -1.5, 3.0):
        t_wheel_raster = best(5, rasterize, grid, big_h)
        print(
            f"  rasterize(grid, {big_h:5})          {t_wheel_raster * 1e3:7.1f} ms   "
            f"{t_wheel_raster / t_add:4.2f} x floor (target <= rasterize(grid)'s)"
        )
    t_wheel = best(5, classify_wheel, k_r, k_y, 0.5)
    print(
        f"  classify_wheel(k_R, k_Y, 0.5)   {t_wheel * 1e3:7.1f} ms   "
        f"{t_wheel / t_add:4.2f} x floor (cell path, for reference)"
    )
    with tempfile.TemporaryDirectory() as tmp:
        png = str(Path(tmp) / "regions.png")
        csv = str(Path(tmp) / "regions.csv")
        t_png = wall(["map", "--out", png])
        t_csv = wall(["map", "--out", csv])
        t_wheel_png = wall(["map", "--out", png, "--wheel-momentum-ratio", "0.5"])
        size = Path(csv).stat().st_size
    t_start = wall(["--version"])
    print("whole commands, wall time incl. interpreter start (best of 3)")
    print(f"  ggstab --version                         {t_start:6.2f} s")
    print(f"  ggstab map --out regions.png (defaults)  {t_png:6.2f} s   (target ~1.5 s)")
    print(f"  ggstab map --out regions.png --wheel-mom... 0.5 {t_wheel_png:6.2f} s")
    print(
        f"  ggstab map --out regions.csv (1001^2)    {t_csv:6.2f} s   "
        f"({size / 1e6:.0f} MB; target a couple of seconds)"
    )


if __name__ == "__main__":
    recording.run(main, __file__)
