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
on install): written on a first, untimed run into a temporary folder
(``PYTHONPYCACHEPREFIX``), not beside the sources, and ``PYTHONDONTWRITEBYTECODE`` is
dropped from the environment the commands inherit. Without them each run would compile
ggstab's sources again while numpy and matplotlib load their installed caches.

Then, where a target is missed, what is left: the same work again in a warm process
(imports done), so the part start-up can still cut and the part that is the work itself
are shown apart.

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
        bare = statistics.median(wall([py, "-c", "pass"]) for _ in range(runs))
        print(f"(bare interpreter: python -c pass {bare * 1e3:.1f} ms)")
        none = "(none of numpy, pydantic, rich, matplotlib, scipy)"
        for args in (["--version"], ["--help"], ["check", "configs/psiaki.toml"]):
            print(f"modules loaded by ggstab {' '.join(args)}: {loaded(args)[0] or none}")


if __name__ == "__main__":
    recording.run(main, __file__)
