"""Saving figures reproducibly, the one way every figure of ggstab is written.

No dates or library versions go into the files, SVG ids are salted with a constant and
text stays text, so the same figure gives the same bytes; a glyph the font lacks is
drawn as a box without a warning, and a ``$...$`` title matplotlib cannot parse is a
usage error. matplotlib itself is imported only when a figure is saved.
"""

from __future__ import annotations

import warnings
from typing import IO, TYPE_CHECKING, Any

from ggstab.errors import UsageError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

# No dates or library versions in the files: the same figure gives the same bytes.
_METADATA: dict[str, dict[str, Any]] = {
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": "ggstab"},
    "pdf": {"CreationDate": None, "ModDate": None, "Creator": "ggstab", "Producer": None},
}


# zlib level 2 instead of PIL's 6: a fifth of the map's drawing time for files about
# 15 % larger (flat colour areas and lines on white compress well at any level).
_SAVE: dict[str, dict[str, Any]] = {
    "png": {"pil_kwargs": {"compress_level": 2}},
    "svg": {},
    "pdf": {},
}


def save(fig: Figure, handle: IO[bytes], fmt: str, dpi: int) -> None:
    """Save a figure reproducibly: no software/date metadata, fixed SVG ids.

    Parameters
    ----------
    fig : Figure
    handle : binary file
    fmt : {"png", "svg", "pdf"}
    dpi : int
        Resolution of raster output (and of the embedded raster in vector files).
    """
    import matplotlib

    with (
        matplotlib.rc_context({"svg.hashsalt": "ggstab", "svg.fonttype": "none"}),
        warnings.catch_warnings(),
    ):
        # A name's emoji or CJK the font lacks is drawn as a box, not a warning.
        warnings.filterwarnings("ignore", message="Glyph .* missing from font")
        try:
            fig.savefig(handle, format=fmt, dpi=dpi, metadata=_METADATA[fmt], **_SAVE[fmt])
        except ValueError as exc:  # matplotlib's mathtext parser, e.g. a title "$x^$"
            first = next((line.strip() for line in str(exc).splitlines() if line.strip()), "")
            raise UsageError(
                f"the figure cannot be drawn: {first} (check the $...$ math in the title)"
            ) from None
