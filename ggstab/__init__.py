"""ggstab: gravity-gradient attitude stability: circular and eccentric orbits, wheels, dampers.

The public API for notebooks and scripts, a façade over the commands
(:mod:`ggstab.api`)::

    import ggstab
    case = ggstab.load("configs/psiaki.toml")      # a path, or TOML text
    verdict = ggstab.analyze(case)                  # what ggstab check reports
    motion = ggstab.run_simulation(case, orbits=5)  # what ggstab simulate reports
    result = ggstab.run_sweep("configs/sweeps/boom-length.toml")  # rows and summary

(``ggstab.simulate`` and ``ggstab.sweep`` are the subpackages; their façade functions
are also ``ggstab.api.simulate`` and ``ggstab.api.sweep``.) And the physics core's
vectorized functions::

    from ggstab import classify, k_ratios, Region
    codes = classify(k_R=k_R_grid, k_Y=k_Y_grid)

Names load on first use (PEP 562), so ``ggstab --version`` and ``--help`` import
no numpy; importing a name loads numpy only, and plotting and the CLI load on demand.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

#: The version, in one place (the build reads it from here).
__version__ = "0.1.0"

_EXPORTS = {
    "load": "ggstab.api",
    "analyze": "ggstab.api",
    "run_simulation": "ggstab.api",
    "run_sweep": "ggstab.api",
    "SweepResult": "ggstab.api",
    "classify": "ggstab.core.rigid.classifier",
    "conditions": "ggstab.core.rigid.conditions",
    "stability_margin": "ggstab.core.rigid.margin",
    "Grid": "ggstab.core.plane",
    "rasterize": "ggstab.core.plane",
    "k_pitch": "ggstab.core.rigid.ratios",
    "k_ratios": "ggstab.core.rigid.ratios",
    "moments_from_ratios": "ggstab.core.rigid.ratios",
    "REGIONS": "ggstab.core.rigid.regions",
    "Region": "ggstab.core.rigid.regions",
    "characteristic_roots": "ggstab.core.rigid.roots",
    "mode_summary": "ggstab.core.rigid.roots",
}

#: Façade names that differ from their name in ggstab.api.
_RENAMED = {"run_simulation": "simulate", "run_sweep": "sweep"}

__all__ = [
    "REGIONS",
    "Grid",
    "Region",
    "SweepResult",
    "__version__",
    "analyze",
    "characteristic_roots",
    "classify",
    "conditions",
    "k_pitch",
    "k_ratios",
    "load",
    "mode_summary",
    "moments_from_ratios",
    "rasterize",
    "run_simulation",
    "run_sweep",
    "stability_margin",
]

if TYPE_CHECKING:
    from ggstab.api import SweepResult, analyze, load
    from ggstab.api import simulate as run_simulation
    from ggstab.api import sweep as run_sweep
    from ggstab.core.plane import Grid, rasterize
    from ggstab.core.rigid.classifier import classify
    from ggstab.core.rigid.conditions import conditions
    from ggstab.core.rigid.margin import stability_margin
    from ggstab.core.rigid.ratios import k_pitch, k_ratios, moments_from_ratios
    from ggstab.core.rigid.regions import REGIONS, Region
    from ggstab.core.rigid.roots import characteristic_roots, mode_summary


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), _RENAMED.get(name, name))
        globals()[name] = value
        return value
    raise AttributeError(f"module 'ggstab' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_EXPORTS])
