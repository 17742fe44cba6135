"""Draw the k-plane pictures of the docs with ``ggstab map`` (and the sweeps they overlay).

Run from the repository root: ``python docs/scripts/make_maps.py``. Writes, into
``docs/images/``,

* ``regions.png``: the default map (``ggstab map --out regions.png``);
* ``debra-delp-zoom.png``: the zoom on the DeBra–Delp sliver with its example;
* ``shipped-configs.png``: every shipped config (``configs/*.toml``) on the map;
* ``sweeps.png``: the boom-length sweep and the 5 % inertia Monte Carlo overlaid;
* ``wheel-map.png``: the k-plane with a pitch wheel of 0.5 I2 Ω, damping-robust;
* ``wheel-chart.png``: the DeBra–Delp example against its wheel momentum.

Each picture is one command, what a user would type; the two sweeps run first into a
temporary folder.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

DOCS = Path(__file__).resolve().parent.parent
ROOT = DOCS.parent
OUT = DOCS / "images"
CONFIGS = ROOT / "configs"


def ggstab(*args: object) -> None:
    """Run one ggstab command quietly, failing on an error."""
    cmd = [sys.executable, "-m", "ggstab", *map(str, args)]
    # A sweep whose requirement is not met exits 1: its rows are still written.
    done = subprocess.run(cmd, check=False, cwd=ROOT, stdout=subprocess.DEVNULL)
    if done.returncode not in (0, 1):
        raise SystemExit(f"{' '.join(cmd)}: exit {done.returncode}")


def main() -> None:
    """Run the sweeps, then the maps."""
    shipped = [a for path in sorted(CONFIGS.glob("*.toml")) for a in ("-s", path)]
    with tempfile.TemporaryDirectory() as tmp:
        boom, mc = Path(tmp) / "boom.csv", Path(tmp) / "mc.csv"
        ggstab("sweep", CONFIGS / "sweeps" / "boom-length.toml", "-o", boom, "-q")
        ggstab("sweep", CONFIGS / "sweeps" / "mc-inertia-5pct.toml", "-o", mc, "-q")
        runs: list[list[object]] = [
            ["--out", OUT / "regions.png"],
            [
                "--out", OUT / "debra-delp-zoom.png", "--k-y-range", "-0.2", "0.02",
                "--k-r-range", "-1", "0.02", "-s", CONFIGS / "debra-delp.toml",
            ],
            ["-o", OUT / "shipped-configs.png", "--title", "Shipped example configs", *shipped],
            ["-o", OUT / "sweeps.png", "--overlay", boom, "--overlay", mc],
            [
                "-o", OUT / "wheel-map.png", "--wheel-momentum-ratio", "0.5",
                "--damping-robust", "-s", CONFIGS / "debra-delp.toml", "--dpi", "110",
            ],
            [
                "-s", CONFIGS / "debra-delp.toml", "--plane", "wheel",
                "-o", OUT / "wheel-chart.png", "--dpi", "110",
            ],
        ]  # fmt: skip
        for args in runs:
            ggstab("map", *args, "-q")


if __name__ == "__main__":
    main()
