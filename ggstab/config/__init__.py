"""Config files and every other input: TOML in, validated SI domain objects out (the input edge).

The names below load on first use (PEP 562), so that a light command importing one
reader (:mod:`ggstab.config.read`, say, for :func:`~ggstab.config.read.is_stream`) does
not load the validation models of :mod:`ggstab.config.load`.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ggstab.config.load import case_from_dict, load_case
    from ggstab.config.read import MAX_CONFIG_BYTES, read_toml

__all__ = ["MAX_CONFIG_BYTES", "case_from_dict", "load_case", "read_toml"]

_HOME = {
    "MAX_CONFIG_BYTES": "ggstab.config.read",
    "read_toml": "ggstab.config.read",
    "case_from_dict": "ggstab.config.load",
    "load_case": "ggstab.config.load",
}


def __getattr__(name: str) -> Any:
    """Import an exported name from its module when it is first asked for."""
    if name not in _HOME:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(_HOME[name]), name)
