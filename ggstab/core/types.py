"""Array types shared by the core (numpy only): those of :mod:`ggstab.numerics.arrays`."""

from __future__ import annotations

from ggstab.numerics.arrays import BoolArray, ComplexArray, FloatArray

__all__ = ["BoolArray", "ComplexArray", "FloatArray"]
