"""ggstab: gravity-gradient attitude stability of spacecraft in circular and eccentric orbits.

A rigid body, a body with a constant-momentum pitch wheel or with ring dampers; linear
verdicts from closed forms and Floquet theory, and nonlinear simulation.

The public API for notebooks and scripts::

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

__all__ = [
    "REGIONS",
    "Grid",
    "Region",
    "__version__",
    "characteristic_roots",
    "classify",
    "conditions",
    "k_pitch",
    "k_ratios",
    "mode_summary",
    "moments_from_ratios",
    "rasterize",
    "stability_margin",
]

if TYPE_CHECKING:
    from ggstab.core.plane import Grid, rasterize
    from ggstab.core.rigid.classifier import classify
    from ggstab.core.rigid.conditions import conditions
    from ggstab.core.rigid.margin import stability_margin
    from ggstab.core.rigid.ratios import k_pitch, k_ratios, moments_from_ratios
    from ggstab.core.rigid.regions import REGIONS, Region
    from ggstab.core.rigid.roots import characteristic_roots, mode_summary


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'ggstab' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_EXPORTS])
