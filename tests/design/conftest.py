"""Design specs written for a test: a small bus-and-tip base and a spec over it."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest
from design.bases import BUS_AND_TIP


@pytest.fixture
def write(tmp_path: Path) -> Callable[[str, str], Path]:
    """Write a file under the test's directory and return its path."""

    def _write(name: str, text: str) -> Path:
        path = tmp_path / name
        path.write_text(text, encoding="utf-8")
        return path

    return _write


@pytest.fixture
def bus_and_tip(write: Callable[[str, str], Path]) -> Callable[..., Path]:
    """Write the bus-and-tip base (tip mass and height as given) as base.toml."""

    def _base(tip_kg: float = 0.5, tip_m: float = 0.5) -> Path:
        return write("base.toml", BUS_AND_TIP.format(tip_kg=tip_kg, tip_m=tip_m))

    return _base
