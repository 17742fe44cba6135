"""Draw the eccentric-orbit charts of the README with ``ggstab map``.

Run from the repository root: ``python docs/scripts/make_eccentric.py``. Writes

* ``docs/images/eccentric-chart.png``: the (k_P, e) pitch chart about the forced periodic
  libration, k_P in [-1, 1], e in [0, 0.5], with the libration amplitude as contours;
* ``docs/images/eccentric-band.png``: a zoom on the main parametric band near k_P = 1/12,
  about θ = 0 (linear), k_P in [0, 0.2], e in [0, 0.2], with the first-order edges
  1/12 ∓ e/8;
* ``docs/images/eccentric-plane.png``: the (k_Y, k_R) plane at e = 0.1 with the circular
  orbit's boundaries.

Each is one command (what a user would type); the resolutions keep the whole script
to a few minutes on two cores.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

IMAGES = Path(__file__).resolve().parent.parent / "images"

RUNS = [
    ["--plane", "eccentricity", "-n", "201", "-o", IMAGES / "eccentric-chart.png"],
    [
        "--plane", "eccentricity", "--about", "zero", "--k-p-range", "0", "0.2",
        "--e-range", "0", "0.2", "-n", "161", "-o", IMAGES / "eccentric-band.png",
    ],
    ["--eccentricity", "0.1", "-n", "161", "-o", IMAGES / "eccentric-plane.png"],
]  # fmt: skip


def main() -> None:
    """Run the three maps."""
    for args in RUNS:
        cmd = [sys.executable, "-m", "ggstab", "map", *map(str, args), "--dpi", "150"]
        subprocess.run(cmd, check=True)


if __name__ == "__main__":
    main()
