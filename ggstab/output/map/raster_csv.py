"""The map's tidy CSV (one row per cell) and its JSON sidecar.

Columns: ``k_Y, k_R`` (cell centre, full precision), ``region_code, region``, then
``b1, b0, discriminant`` (the roll–yaw condition values) and
``max_real_root_over_omega`` (largest real part of the six roots over Omega: 0 when
stable, the growth rate when not; empty where no real body exists), to 10
significant digits. Rows run with k_Y fastest, k_R from low to high.

With a pitch wheel (``--wheel-momentum-ratio H``) the codes, condition values and
roots are the wheel's (:mod:`ggstab.core.gyrostat.wheel`) and the sidecar records H;
with ``--damping-robust`` a last column ``gyroscopic_only`` is 1 where the cell is
stable only gyroscopically (dissipation destroys it), else 0.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from typing import Any

from ggstab.core.gyrostat.wheel import gyroscopic_only
from ggstab.core.plane import Grid, raster_rows
from ggstab.core.rigid.classifier import CRITICAL_ATOL
from ggstab.core.rigid.regions import REGIONS
from ggstab.output.io.atomic import TextSink

MAP_SCHEMA = "ggstab.map/1"
CSV_COLUMNS = (
    "k_Y",
    "k_R",
    "region_code",
    "region",
    "b1",
    "b0",
    "discriminant",
    "max_real_root_over_omega",
)
#: Rows of the grid formatted per chunk: bounds memory to a few MB per 1000 columns.
CHUNK_ROWS = 64


def columns(damping_robust: bool = False) -> tuple[str, ...]:
    """Return the CSV's columns (``gyroscopic_only`` last with ``--damping-robust``)."""
    return (*CSV_COLUMNS, "gyroscopic_only") if damping_robust else CSV_COLUMNS


def write_csv(
    handle: TextSink,
    grid: Grid,
    progress: Callable[[int], None] | None = None,
    wheel_ratio: float = 0.0,
    damping_robust: bool = False,
) -> None:
    """Write the long-format CSV of a grid in row chunks.

    Parameters
    ----------
    handle : text file
        Destination (opened with ``newline=""``).
    grid : Grid
    progress : callable, optional
        Called with the number of grid rows done after each chunk.
    wheel_ratio : float, optional
        Pitch wheel momentum ratio H of every cell's body.
    damping_robust : bool, optional
        Add the ``gyroscopic_only`` column.
    """
    handle.write(",".join(columns(damping_robust)) + "\n")
    tags = [f"{int(code)},{info.identifier}," for code, info in REGIONS.items()]
    k_y = [repr(v) for v in (grid.k_y + 0.0).tolist()]
    fmt = "%s%s%.10g,%.10g,%.10g,%s\n"

    for start in range(0, grid.n_r, CHUNK_ROWS):
        rows = slice(start, min(start + CHUNK_ROWS, grid.n_r))
        _, _, codes, conds, max_real = raster_rows(grid, rows, wheel_ratio)
        coords = [f"{y},{r}," for r in map(repr, (grid.k_r[rows] + 0.0).tolist()) for y in k_y]
        # "+ 0.0" turns -0.0 (e.g. b0 = 4 k_R k_Y on the k_R = 0 row) into 0: no "-0".
        growth = ["" if math.isnan(v) else f"{v:.10g}" for v in (max_real + 0.0).tolist()]
        if damping_robust:
            flags = gyroscopic_only(codes).tolist()
            growth = [f"{g},{int(f)}" for g, f in zip(growth, flags, strict=True)]
        handle.write(
            "".join(
                map(
                    fmt.__mod__,
                    zip(
                        coords,
                        [tags[c] for c in codes.tolist()],
                        (conds.b1 + 0.0).tolist(),
                        (conds.b0 + 0.0).tolist(),
                        (conds.discriminant + 0.0).tolist(),
                        growth,
                        strict=True,
                    ),
                )
            )
        )
        if progress is not None:
            progress(rows.stop - rows.start)


def sidecar(
    grid: Grid, version: str, wheel_ratio: float = 0.0, damping_robust: bool = False
) -> dict[str, Any]:
    """Return the JSON sidecar describing a map CSV: grid, convention, columns, regions.

    Parameters
    ----------
    grid : Grid
    version : str
        ggstab version that wrote the file.
    wheel_ratio : float, optional
        Pitch wheel momentum ratio H the cells were classified with.
    damping_robust : bool, optional
        Whether the CSV has the ``gyroscopic_only`` column.

    Returns
    -------
    dict
    """
    cols = {
        "k_Y": "cell-centre k_Y",
        "k_R": "cell-centre k_R",
        "region_code": "integer region code (see regions)",
        "region": "region identifier",
        "b1": "b1 (10 significant digits)",
        "b0": "b0 (10 significant digits)",
        "discriminant": "b1^2 - 4 b0 (10 significant digits)",
        "max_real_root_over_omega": "largest real part of the six characteristic roots "
        "over the orbit rate; empty where no real body exists",
    }
    if damping_robust:
        cols["gyroscopic_only"] = (
            "1 where the cell is stable but K is not positive definite (gyroscopic "
            "stability only: any roll or yaw dissipation destroys it), else 0"
        )
    out = {
        "schema": MAP_SCHEMA,
        "ggstab_version": version,
        "grid": {
            "k_y_range": list(grid.k_y_range),
            "k_r_range": list(grid.k_r_range),
            "n_y": grid.n_y,
            "n_r": grid.n_r,
            "cells": grid.n_y * grid.n_r,
            "sampling": "cell centres; rows ordered k_R ascending, k_Y fastest",
        },
        "convention": {
            "k_R": "(I2 - I1) / I3",
            "k_Y": "(I2 - I3) / I1",
            "I1, I2, I3": "principal moments about the along-track (roll), orbit-normal "
            "(pitch) and radial (yaw) axes",
            "b1": "1 + 3 k_Y + k_R k_Y",
            "b0": "4 k_R k_Y",
            "discriminant": "b1^2 - 4 b0",
            "stable": "k_Y > k_R and b0 > 0 and b1 > 0 and discriminant > 0 (all strict)",
            "critical_atol": CRITICAL_ATOL,
            "source": "Schaub and Junkins, Analytical Mechanics of Space Systems; "
            "see the ggstab docs: theory, Conventions",
        },
        "columns": cols,
        "regions": [
            {
                "code": int(code),
                "identifier": info.identifier,
                "label": info.label,
                "verdict": info.verdict,
                "stable": info.stable,
                "colour": info.colour,
            }
            for code, info in REGIONS.items()
        ],
    }
    out["wheel"] = {
        "wheel_momentum_ratio": wheel_ratio,
        "H": "h / (I2 Omega): pitch wheel momentum along the orbit normal over I2 times "
        "the orbit rate; each cell is the body I1 : I2 : I3 = (1 - k_R) : (1 - k_R k_Y) "
        ": (1 - k_Y)",
        "b1": "(I1 K33 + I3 K11 + g^2) / (I1 I3), g = I1 + I3 - I2 - h, "
        "K = diag(4 (I2 - I3) + h, I2 - I1 + h), h over Omega",
        "b0": "K11 K33 / (I1 I3)",
        "lagrange": "with a wheel: stable with K positive definite",
        "debra-delp": "with a wheel: stable, gyroscopic only (K not positive definite)",
    }
    return out


def sidecar_text(
    grid: Grid, version: str, wheel_ratio: float = 0.0, damping_robust: bool = False
) -> str:
    """Return the sidecar as JSON text."""
    text = json.dumps(
        sidecar(grid, version, wheel_ratio, damping_robust), indent=2, ensure_ascii=False
    )
    return text + "\n"
