"""Start-up cost of the commands people run most, beside the references they are held to.

Each figure is the median wall time of several runs of a fresh process, interleaved
with its reference so that machine load affects both alike:

* ``ggstab --version`` and ``ggstab --help`` against a bare ``python -c pass`` plus a
  minimal Typer app doing the same (target: at most 1.5x), and neither may import
  numpy or pydantic;
* a one-file ``ggstab check`` against ``python -c "import numpy"`` (target: at most 3x);
* the default ``ggstab map`` PNG against importing matplotlib's Figure API and Agg
  backend, the least a figure needs (target: at most 1.5x).

Every process runs with bytecode caches, as an installed package has them (pip compiles
on install): written for every module by a first, untimed run into a temporary folder
(``PYTHONPYCACHEPREFIX``), not beside the sources, with ``PYTHONDONTWRITEBYTECODE``
dropped from the environment the commands inherit. Without caches each run compiled
ggstab's sources again, while numpy and matplotlib read the caches of their install.

Then where the time of ``check`` and ``map`` goes, in one process: the reference's
imports, ggstab's CLI, the command's first run, and the same run again warm (the work
itself, which start-up cannot cut), and so the least ratio that cutting start-up alone
could reach: what is left past a target, and why.

Run: ``python benchmarks/bench_startup.py [runs]``.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import recording

ROOT = Path(__file__).resolve().parents[1]
GGSTAB = [
    sys.executable,
    "-c",
    "import sys; from ggstab.cli import main; sys.argv[0] = 'ggstab'; main()",
]
TYPER_APP = """
import typer
app = typer.Typer(rich_markup_mode="rich")
def show_version(value: bool) -> None:
    if value:
        print("app 0")
        raise typer.Exit()
@app.callback()
def main(
    version: bool = typer.Option(False, "--version", is_eager=True, callback=show_version),
) -> None:
    '''A minimal Typer app.'''
@app.command()
def check(path: str) -> None:
    '''A command.'''
app()
"""


#: The commands' environment: bytecode cached (see the module docstring), in ENV_CACHE.
ENV: dict[str, str] = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def wall(cmd: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(
        cmd,
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        check=False,
        env=ENV,
    )
    return time.perf_counter() - start


def compare(
    label: str, cmd: list[str], ref_label: str, ref: list[str], target: float, runs: int
) -> None:
    ours, theirs = [], []
    wall(ref), wall(cmd)  # untimed: writes the bytecode caches
    for _ in range(runs):
        theirs.append(wall(ref))
        ours.append(wall(cmd))
    a, b = statistics.median(ours), statistics.median(theirs)
    verdict = "meets" if a <= target * b else "MISSES"
    print(
        f"{label:34s} {a * 1e3:7.1f} ms   {ref_label:30s} {b * 1e3:7.1f} ms   "
        f"ratio {a / b:4.2f} (target <= {target:g}: {verdict})"
    )


PHASES = """
import contextlib, io, sys, time
t0 = time.perf_counter()
exec(sys.argv[1])
t1 = time.perf_counter()
from ggstab.cli import run
t2 = time.perf_counter()
with contextlib.redirect_stdout(io.StringIO()):
    run(sys.argv[2:])
    t3 = time.perf_counter()
    run(sys.argv[2:])
t4 = time.perf_counter()
print(t1 - t0, t2 - t1, t3 - t2, t4 - t3)
"""


def left(label: str, floor: str, args: list[str], runs: int) -> None:
    """Print where a command's time goes past its reference, in one process.

    The reference's imports, then ggstab's CLI (Typer, the command), then the command's
    first run (the rest of its imports, first-use set-up such as fonts and matplotlib's
    math parser, and the work), and the same run again, warm: the work itself, which
    start-up cannot cut.
    """
    phases = []
    for _ in range(runs):
        done = subprocess.run(
            [sys.executable, "-c", PHASES, floor, *args],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=False,
            env=ENV,
        )
        phases.append([float(x) * 1e3 for x in done.stdout.split()])
    ref, cli, first, warm = (statistics.median(p[i] for p in phases) for i in range(4))
    print(
        f"  {label}: reference's imports {ref:.0f} ms, + CLI {cli:.0f} ms, "
        f"+ first run {first:.0f} ms (of which the work, run again warm: {warm:.0f} ms)"
    )
    # With no start-up cost at all the command would still take the reference's
    # imports and its work: the least ratio any start-up work can reach.
    print(f"    least ratio with no start-up cost at all: {(ref + warm) / ref:.2f}")


def loaded(args: list[str]) -> list[str]:
    probe = (
        "import sys\nfrom ggstab.cli import run\n"
        f"run({args!r})\n"
        "print('LOADED', *(m for m in ('numpy', 'pydantic', 'rich', 'matplotlib', 'scipy') "
        "if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
        env=ENV,
    )
    last = [line for line in out.stdout.splitlines() if line.startswith("LOADED")]
    return [" ".join(last[-1].split()[1:])] if last else ["(probe failed)"]


def main() -> None:
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 11
    py = sys.executable
    with tempfile.TemporaryDirectory() as tmp:
        ENV["PYTHONPYCACHEPREFIX"] = os.path.join(tmp, "pycache")
        app = os.path.join(tmp, "app.py")
        Path(app).write_text(TYPER_APP, encoding="utf-8")
        png = os.path.join(tmp, "regions.png")
        print(f"median of {runs} runs each, interleaved with the reference")
        compare(
            "ggstab --version",
            [*GGSTAB, "--version"],
            "typer app --version",
            [py, app, "--version"],
            1.5,
            runs,
        )
        compare(
            "ggstab --help",
            [*GGSTAB, "--help"],
            "typer app --help",
            [py, app, "--help"],
            1.5,
            runs,
        )
        compare(
            "ggstab check configs/psiaki.toml",
            [*GGSTAB, "check", "configs/psiaki.toml"],
            'python -c "import numpy"',
            [py, "-c", "import numpy"],
            3.0,
            runs,
        )
        figure_floor = (
            "from matplotlib.figure import Figure; import matplotlib.backends.backend_agg"
        )
        compare(
            "ggstab map --out regions.png",
            [*GGSTAB, "map", "--out", png, "-q"],
            "import Figure API + Agg",
            [py, "-c", figure_floor],
            1.5,
            runs,
        )
        print("where the time goes, in one process (median of 5; imports in this order):")
        left("check", "import numpy", ["check", "configs/psiaki.toml"], 5)
        left("map", figure_floor, ["map", "--out", png, "-q"], 5)
        bare = statistics.median(wall([py, "-c", "pass"]) for _ in range(runs))
        print(f"(bare interpreter: python -c pass {bare * 1e3:.1f} ms)")
        none = "(none of numpy, pydantic, rich, matplotlib, scipy)"
        for args in (["--version"], ["--help"], ["check", "configs/psiaki.toml"]):
            print(f"modules loaded by ggstab {' '.join(args)}: {loaded(args)[0] or none}")


if __name__ == "__main__":
    recording.run(main, __file__)
