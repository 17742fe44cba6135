"""Speed and memory of sweeps.

Prints the time of a whole sweep (load, sample, evaluate) of 10^6 Monte Carlo cases
(``--cases``) of a principal-inertia body, of a five-component mass model (bus, boom,
tip mass, two solar panels) and of a body with a pitch wheel and a ring damper (the
damped verdict: batched eigenvalues), without rows; then the same sweep writing rows
and its ratio to the sweep without, beside issue 21's target (<= 2x on the default
install): CSV as the CLI writes it (pyarrow's writer, a dependency of the default
install; each chunk written while the next is evaluated), CSV through the numpy
fallback (for reference) and Parquet, with the CPU times beside (the ratio on a
machine with no free core: the floor); and the peak memory at two chunk sizes (it
follows the chunk, not the case count).
Run: ``python benchmarks/bench_sweep.py``.
"""

from __future__ import annotations

import argparse
import io
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import recording

from ggstab.output.io.rows import CsvRows, ParquetRows
from ggstab.sweep.load import load_spec
from ggstab.sweep.run import run_sweep

PRINCIPAL = """
[sweep]
mode = "monte-carlo"
samples = {n}
seed = 1
[base.spacecraft]
inertia_kg_m2 = [104.0, 110.0, 70.0]
""" + "".join(
    f"""
[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[{i}]"
distribution = "normal"
rel_std = 0.05
"""
    for i in range(3)
)

MASS_MODEL = (
    """
[sweep]
mode = "monte-carlo"
samples = {n}
seed = 1
[base.orbit]
altitude_km = 550.0
[base.spacecraft]
[[base.spacecraft.components]]
name = "bus"
shape = "box"
mass_kg = 8.0
size_m = [0.3, 0.2, 0.1]
[[base.spacecraft.components]]
name = "boom"
shape = "rod"
mass_kg = 0.2
length_m = 1.0
position_m = [0.0, 0.0, 0.55]
[[base.spacecraft.components]]
name = "tip"
shape = "point"
mass_kg = 0.5
position_m = [0.0, 0.0, 1.05]
[[base.spacecraft.components]]
name = "panel-1"
shape = "plate"
mass_kg = 0.4
size_m = [0.3, 0.2]
position_m = [0.0, 0.2, 0.0]
orientation_deg = [0.0, 0.0, 90.0]
[[base.spacecraft.components]]
name = "panel-2"
shape = "plate"
mass_kg = 0.4
size_m = [0.3, 0.2]
position_m = [0.0, -0.2, 0.0]
orientation_deg = [0.0, 0.0, 90.0]
"""
    + "".join(
        f"""
[[sweep.parameters]]
path = "spacecraft.components.{name}.mass_kg"
distribution = "normal"
rel_std = 0.05
"""
        for name in ("bus", "boom", "tip", "panel-1", "panel-2")
    )
    + """
[[sweep.parameters]]
path = "spacecraft.components.boom.length_m"
distribution = "uniform"
rel_half_width = 0.02
"""
)

#: The damped DeBra–Delp body of configs/debra-delp-damped.toml with an uncertain pitch
#: wheel and ring damping: each case's damped verdict is an 8 x 8 eigenvalue solve.
DAMPED = """
[sweep]
mode = "monte-carlo"
samples = {n}
seed = 1
[base.spacecraft]
inertia_kg_m2 = [150.0, 99.0, 102.0]
[base.orbit]
altitude_km = 800.0
[[base.damper]]
kind = "ring"
name = "yaw-ring"
axis = "b3"
inertia_kg_m2 = 5.0
damping_N_m_s = 0.005
[base.wheel]
momentum_N_m_s = 0.1
[[sweep.parameters]]
path = "wheel.momentum_N_m_s"
distribution = "normal"
rel_std = 0.3
[[sweep.parameters]]
path = "damper.yaw-ring.damping_N_m_s"
distribution = "uniform"
low = 0.0
high = 0.01
"""


def timed(spec_text: str, n: int, rows: str, chunk: int = 100_000) -> tuple[float, float]:
    """Wall and CPU seconds of the sweep, writing rows: none, csv (default), csv-numpy, parquet."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "spec.toml"
        path.write_text(spec_text.format(n=n))
        t0, c0 = time.perf_counter(), time.process_time()
        spec = load_spec(path)
        if rows == "parquet":
            with open(Path(tmp) / "rows.parquet", "wb") as handle:
                sink = ParquetRows(handle)
                run_sweep(spec, chunk, sink)
                sink.close()
        elif rows == "none":
            run_sweep(spec, chunk)
        else:
            # A real file, opened as the CLI opens it (text over a binary buffer).
            with open(Path(tmp) / "rows.csv", "w", encoding="utf-8", newline="") as handle:
                sink = CsvRows(handle, use_pyarrow=None if rows == "csv" else False)
                run_sweep(spec, chunk, sink)
        return time.perf_counter() - t0, time.process_time() - c0


def side_by_side(spec_text: str, n: int, kinds: list[str], rounds: int) -> dict[str, tuple]:
    """Best wall and CPU time of each kind of run, the kinds alternating round by round
    (so a burst of load on the shared machine cannot favour one of them)."""
    best = {kind: (math.inf, math.inf) for kind in kinds}
    for _ in range(rounds):
        for kind in kinds:
            wall, cpu = timed(spec_text, n, kind)
            best[kind] = (min(best[kind][0], wall), min(best[kind][1], cpu))
    return best


def peak_rss_mb(spec_text: str, n: int, chunk: int) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "spec.toml"
        path.write_text(spec_text.format(n=n))
        # VmHWM, not ru_maxrss: Linux carries ru_maxrss over from the forking parent.
        probe = (
            "from ggstab.sweep.run import run_sweep\n"
            "from ggstab.sweep.load import load_spec\n"
            f"run_sweep(load_spec({str(path)!r}), {chunk})\n"
            "print(next(l.split()[1] for l in open('/proc/self/status') "
            "if l.startswith('VmHWM')))"
        )
        out = subprocess.run(
            [sys.executable, "-c", probe], capture_output=True, text=True, check=True
        )
        return int(out.stdout.strip()) / 1024


#: Issue 21's target: a sweep writing CSV rows takes at most twice the sweep without.
TARGET_RATIO = 2.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=1_000_000, help="Monte Carlo cases")
    # A damped case took about 70 ms of CPU when this was written (1000 cases of DAMPED:
    # 67 s; its margin is a march over the k-plane): 10^6 of them take hours, so a quick
    # run gives the damped body fewer.
    parser.add_argument("--damped-cases", type=int, help="cases of the damped body (--cases)")
    args = parser.parse_args()
    n = args.cases
    n_damped = args.damped_cases or n
    default = "pyarrow writer" if CsvRows(io.StringIO()).arrow else "numpy fallback"
    print(
        f"{n:.0e} Monte Carlo cases (2-core machine), whole sweep in one process; "
        "ratio = with rows / without"
    )
    print(f"  CSV rows as the CLI writes them on the default install: the {default}")
    print("  best of 3 alternating rounds (1 for the damped body and the fallback);")
    print("  CPU: process time, what the ratio becomes when no core is free (the floor)")
    for label, text, cases, rounds in (
        ("principal moments (3 parameters)", PRINCIPAL, n, 3),
        ("5-component mass model (6 parameters)", MASS_MODEL, n, 3),
        (
            f"wheel and ring damper (damped verdict, 2 parameters; {n_damped:.0e} cases)",
            DAMPED,
            n_damped,
            1,
        ),
    ):
        best = side_by_side(text, cases, ["none", "csv", "parquet"], rounds)
        best.update(side_by_side(text, cases, ["csv-numpy"], 1))
        t, cpu = best["none"]
        print(f"  {label}:")
        print(f"    without rows                 {t:6.2f} s  (CPU {cpu:6.2f} s)")
        for rows, name, target in (
            ("csv", "CSV rows (default install)", f"(target <= {TARGET_RATIO:g}x)"),
            ("csv-numpy", "CSV rows (numpy fallback)", "(for reference)"),
            ("parquet", "Parquet rows", ""),
        ):
            wall, c = best[rows]
            print(
                f"    {name:28s} {wall:6.2f} s  {wall / t:5.2f}x  (CPU {c:6.2f} s "
                f"{c / cpu:5.2f}x) {target}".rstrip()
            )
    for chunk in (10_000, 100_000):
        print(
            f"  peak memory, mass model, chunk {chunk:>7,}: "
            f"{peak_rss_mb(MASS_MODEL, n, chunk):6.0f} MB "
            f"({peak_rss_mb(MASS_MODEL, n // 10, chunk):4.0f} MB for {n // 10:.0e} cases)"
        )


if __name__ == "__main__":
    recording.run(main, __file__)
