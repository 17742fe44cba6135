"""Speed and memory of sweeps.

Prints the time to evaluate 10^6 Monte Carlo cases (``--cases``) of a principal-inertia body, of a
five-component mass model (bus, boom, tip mass, two solar panels) and of a body with
a pitch wheel and a ring damper (the damped verdict: batched eigenvalues), then the
time that writing rows adds (CSV through pyarrow's writer and through the numpy
fallback, Parquet) and its ratio to the evaluation beside the 2x target, and the
peak memory at two chunk sizes (it follows the chunk, not the case count).
Run: ``python benchmarks/bench_sweep.py``.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from importlib.util import find_spec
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


def timed(spec_text: str, n: int, rows: str, chunk: int = 100_000) -> float:
    """Seconds to run the sweep, writing rows: none, csv (pyarrow), csv-numpy, parquet."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "spec.toml"
        path.write_text(spec_text.format(n=n))
        spec = load_spec(path)
        t0 = time.perf_counter()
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
                run_sweep(spec, chunk, CsvRows(handle, use_pyarrow=rows == "csv"))
        return time.perf_counter() - t0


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


#: The issue's target: writing the rows costs at most twice the evaluation.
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
    arrow = find_spec("pyarrow") is not None
    print(f"{n:.0e} Monte Carlo cases (2-core machine); rows cost = time with rows - without")
    for label, text, cases in (
        ("principal moments (3 parameters)", PRINCIPAL, n),
        ("5-component mass model (6 parameters)", MASS_MODEL, n),
        (
            f"wheel and ring damper (damped verdict, 2 parameters; {n_damped:.0e} cases)",
            DAMPED,
            n_damped,
        ),
    ):
        t = timed(text, cases, "none")
        print(f"  {label}: {t:5.2f} s evaluated")
        for rows, name in (
            *((("csv", "CSV rows (pyarrow writer)"),) if arrow else ()),
            ("csv-numpy", "CSV rows (numpy fallback)"),
            *((("parquet", "Parquet rows"),) if arrow else ()),
        ):
            cost = timed(text, cases, rows) - t
            print(
                f"    {name:27s} {cost:6.2f} s to write, {cost / t:5.2f}x the evaluation "
                f"(target <= {TARGET_RATIO:g}x)"
            )
    for chunk in (10_000, 100_000):
        print(
            f"  peak memory, mass model, chunk {chunk:>7,}: "
            f"{peak_rss_mb(MASS_MODEL, n, chunk):6.0f} MB "
            f"({peak_rss_mb(MASS_MODEL, n // 10, chunk):4.0f} MB for {n // 10:.0e} cases)"
        )


if __name__ == "__main__":
    recording.run(main, __file__)
