"""Rasterize the k-plane: region codes and condition values on a grid of cells.

The grid follows the textbook picture (docs/commands/map.md): k_Y horizontal
(columns), k_R vertical (rows, increasing upward when drawn with ``origin="lower"``). Each cell is
classified at its centre by the closed-form classifier, so a raster is exactly
reproducible and cells never blend.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ggstab.core.gyrostat.wheel import classify_wheel, wheel_conditions, wheel_max_real
from ggstab.core.rigid.classifier import classify, classify_grid
from ggstab.core.rigid.conditions import Conditions, conditions
from ggstab.core.rigid.roots import mode_roots
from ggstab.core.types import FloatArray

#: The physical square: every real body has |k_R|, |k_Y| <= 1.
FULL_RANGE = (-1.0, 1.0)
#: Grids may extend beyond the square (to show the non-physical band), but not to
#: magnitudes where the condition polynomials overflow.
MAX_ABS_K = 1e6
#: Narrowest range a grid may span: below it cell centres lose their digits.
MIN_SPAN = 1e-9


class GridRangeError(ValueError):
    """A grid range that cannot be used; :attr:`axis` names which (``k_Y`` or ``k_R``)."""

    def __init__(self, axis: str, message: str) -> None:
        super().__init__(message)
        self.axis = axis


@dataclass(frozen=True)
class Grid:
    """A rectangular grid of cells over part of the (k_Y, k_R) plane.

    Attributes
    ----------
    k_y_range, k_r_range : (float, float)
        Lower and upper edges of the grid along k_Y (horizontal) and k_R (vertical).
    n_y, n_r : int
        Number of cells along k_Y and k_R.
    """

    k_y_range: tuple[float, float] = FULL_RANGE
    k_r_range: tuple[float, float] = FULL_RANGE
    n_y: int = 1001
    n_r: int = 1001

    def __post_init__(self) -> None:
        for name, (lo, hi) in (("k_Y", self.k_y_range), ("k_R", self.k_r_range)):
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise GridRangeError(
                    name, f"{name} range must be finite with low < high, got {lo}, {hi}"
                )
            if hi - lo < MIN_SPAN:
                raise GridRangeError(
                    name, f"{name} range must span at least {MIN_SPAN:g}, got {lo}, {hi}"
                )
            if max(abs(lo), abs(hi)) > MAX_ABS_K:
                raise GridRangeError(
                    name,
                    f"{name} range must lie within ±{MAX_ABS_K:g} (real bodies have "
                    f"|k| <= 1), got {lo}, {hi}",
                )
        if self.n_y < 1 or self.n_r < 1:
            raise ValueError(f"grid needs at least one cell per axis, got {self.n_y}x{self.n_r}")

    @classmethod
    def square(
        cls,
        resolution: int,
        k_y_range: tuple[float, float] = FULL_RANGE,
        k_r_range: tuple[float, float] = FULL_RANGE,
    ) -> Grid:
        """Return a grid with ``resolution`` cells along each axis."""
        return cls(k_y_range, k_r_range, resolution, resolution)

    @property
    def shape(self) -> tuple[int, int]:
        """Raster shape ``(n_r, n_y)``: rows are k_R, columns are k_Y."""
        return (self.n_r, self.n_y)

    @property
    def cell_width(self) -> tuple[float, float]:
        """Cell size along (k_Y, k_R)."""
        return (
            (self.k_y_range[1] - self.k_y_range[0]) / self.n_y,
            (self.k_r_range[1] - self.k_r_range[0]) / self.n_r,
        )

    @property
    def k_y(self) -> FloatArray:
        """k_Y at the cell centres (length ``n_y``)."""
        lo, hi = self.k_y_range
        return lo + (np.arange(self.n_y, dtype=np.float64) + 0.5) * ((hi - lo) / self.n_y)

    @property
    def k_r(self) -> FloatArray:
        """k_R at the cell centres (length ``n_r``)."""
        lo, hi = self.k_r_range
        return lo + (np.arange(self.n_r, dtype=np.float64) + 0.5) * ((hi - lo) / self.n_r)

    def cell_of(self, k_y: float, k_r: float) -> tuple[int, int] | None:
        """Return the ``(row, column)`` of the cell containing a point, or None outside."""
        dy, dr = self.cell_width
        col = math.floor((k_y - self.k_y_range[0]) / dy)
        row = math.floor((k_r - self.k_r_range[0]) / dr)
        if 0 <= col < self.n_y and 0 <= row < self.n_r:
            return row, col
        return None


def rasterize(grid: Grid, wheel_ratio: float = 0.0) -> NDArray[np.int8]:
    """Classify every cell centre of a grid.

    Parameters
    ----------
    grid : Grid
    wheel_ratio : float, optional
        Pitch wheel momentum ratio ``H = h / (I2 Omega)`` of every cell's body
        (:func:`~ggstab.core.gyrostat.wheel.classify_wheel`); 0, the rigid classifier.

    Returns
    -------
    ndarray of int8, shape ``grid.shape``
        Region codes; row ``i`` is ``k_R = grid.k_r[i]``, column ``j`` is
        ``k_Y = grid.k_y[j]``.

    Examples
    --------
    >>> rasterize(Grid.square(4)).tolist()
    [[7, 7, 5, 5], [8, 7, 5, 5], [6, 6, 3, 1], [6, 6, 4, 3]]
    """
    if wheel_ratio != 0.0:
        return classify_wheel(grid.k_r[:, None], grid.k_y[None, :], wheel_ratio)
    return classify_grid(grid.k_r, grid.k_y)


def raster_rows(
    grid: Grid, rows: slice, wheel_ratio: float = 0.0
) -> tuple[FloatArray, FloatArray, NDArray[np.int8], Conditions, FloatArray]:
    """Return the cells of some grid rows, flattened, with their condition values.

    Used to write long-format tables in chunks, with memory bounded by the chunk.

    Parameters
    ----------
    grid : Grid
    rows : slice
        Rows (k_R indices) to evaluate.
    wheel_ratio : float, optional
        Pitch wheel momentum ratio H; with a wheel the conditions and roots are the
        wheel's (:mod:`ggstab.core.gyrostat.wheel`).

    Returns
    -------
    k_y, k_r : ndarray
        Cell-centre coordinates, row-major (k_Y varies fastest).
    codes : ndarray of int8
        Region codes.
    conds : Conditions
        ``pitch``, ``b1``, ``b0`` and ``discriminant`` at each cell.
    max_real : ndarray
        Largest real part of the six roots over Omega (0 for a stable cell;
        ``nan`` outside the physical square).
    """
    k_r = grid.k_r[rows]
    ky_2d, kr_2d = np.meshgrid(grid.k_y, k_r)
    ky, kr = ky_2d.reshape(-1), kr_2d.reshape(-1)
    if wheel_ratio != 0.0:
        codes = classify_wheel(kr, ky, wheel_ratio)
        w = wheel_conditions(kr, ky, wheel_ratio)
        max_real = wheel_max_real(kr, ky, wheel_ratio)
        max_real[codes == 0] = np.nan
        return ky, kr, codes, Conditions(ky - kr, w.b1, w.b0, w.discriminant), max_real
    codes = classify(kr, ky)
    with np.errstate(invalid="ignore", divide="ignore"):
        max_real = np.abs(mode_roots(kr, ky).real).max(axis=-1)
    max_real[codes == 0] = np.nan
    return ky, kr, codes, conditions(kr, ky), max_real
