"""CSV (and its JSON sidecar) of the (k_P, e) pitch chart: one row per cell."""

from __future__ import annotations

import json
import math
from typing import Any, Protocol

import numpy as np

from ggstab.core.eccentric import PitchChart
from ggstab.core.eccentric.pitch import TRACE_TOL

#: Identifier of the sidecar's format.
CHART_SCHEMA = "ggstab.map-eccentricity/1"
#: Columns, in order (issue 10).
CSV_COLUMNS = (
    "k_P",
    "eccentricity",
    "linear_trace",
    "linear_stable",
    "periodic_trace",
    "periodic_stable",
    "periodic_amplitude_deg",
)


class TextSink(Protocol):
    """Anything with ``write(str)``."""

    def write(self, text: str, /) -> Any:
        """Write text."""


def _num(v: float) -> str:
    return "" if not math.isfinite(v) else repr(float(v) + 0.0)


def write_chart_csv(handle: TextSink, chart: PitchChart, about_periodic: bool = True) -> None:
    """Write the chart's cells, rows e ascending and k_P fastest.

    Where the periodic libration was not found, was not unique, or was not computed
    (``about_periodic`` False), the three periodic cells are empty.
    """
    handle.write(",".join(CSV_COLUMNS) + "\n")
    k = [_num(v) for v in chart.k_P.tolist()]
    for i, e in enumerate(chart.e.tolist()):
        e_text = _num(e)
        lt = chart.linear_trace[i].tolist()
        ls = chart.linear_stable[i].tolist()
        pt = chart.periodic_trace[i].tolist()
        ps = chart.periodic_stable[i].tolist()
        known = chart.known[i].tolist()
        amp = np.degrees(chart.amplitude_rad[i]).tolist()
        lines = []
        for j, kp in enumerate(k):
            if about_periodic and known[j]:
                periodic = f"{_num(pt[j])},{str(ps[j]).lower()},{_num(amp[j])}"
            else:
                periodic = ",,"
            lines.append(f"{kp},{e_text},{_num(lt[j])},{str(ls[j]).lower()},{periodic}\n")
        handle.write("".join(lines))


def chart_sidecar_text(chart: PitchChart, version: str, about_periodic: bool = True) -> str:
    """Return the JSON sidecar describing a chart CSV."""
    doc = {
        "schema": CHART_SCHEMA,
        "ggstab_version": version,
        "grid": {
            "k_P": [float(chart.k_P[0]), float(chart.k_P[-1])],
            "eccentricity": [float(chart.e[0]), float(chart.e[-1])],
            "n_k_P": int(chart.k_P.size),
            "n_eccentricity": int(chart.e.size),
            "cells": int(chart.k_P.size * chart.e.size),
            "sampling": "cell centres (first and last given); rows ordered eccentricity "
            "ascending, k_P fastest",
            "rk4_steps_per_orbit": chart.steps,
        },
        "equation": "(1 + e cos nu) theta'' - 2 e sin nu (theta' + 1) + 3 k_P sin theta "
        "cos theta = 0, ' = d/d(true anomaly nu), k_P = (I1 - I3) / I2",
        "columns": {
            "k_P": "cell-centre k_P",
            "eccentricity": "cell-centre eccentricity",
            "linear_trace": "trace of the monodromy over one orbit of the linear equation "
            "about theta = 0",
            "linear_stable": f"|linear_trace| <= 2 + {TRACE_TOL:g}",
            "periodic_trace": "trace of the monodromy of the variational equation about the "
            "forced odd 2 pi-periodic libration (theta(0) = theta(pi) = 0); empty where it "
            "was not found, not unique, or not computed",
            "periodic_stable": "|periodic_trace| <= 2 + tolerance; empty where unknown",
            "periodic_amplitude_deg": "max |theta| of the periodic libration (deg); empty "
            "where unknown",
        },
        "periodic_computed": about_periodic,
    }
    return json.dumps(doc, indent=2, ensure_ascii=False) + "\n"
