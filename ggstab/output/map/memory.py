"""Memory a region-map figure needs, and the memory this process may still use.

A figure of ``n_y × n_r`` cells holds one byte of region code per cell and draws at
most :data:`~ggstab.output.figures.region_map.MAX_DRAWN` cells per axis, each costing
:data:`IMAGE_BYTES_PER_CELL` in matplotlib's buffers; the estimate is checked against
the free memory (``MemAvailable`` of ``/proc/meminfo``) and any address-space limit
(``ulimit -v``) before anything is allocated, so that a too-fine map is refused rather
than killed.
"""

from __future__ import annotations

#: Peak memory per drawn cell (matplotlib's float copies and resampling buffers;
#: measured 66 bytes), with a margin. At most MAX_DRAWN cells per axis are drawn.
IMAGE_BYTES_PER_CELL = 80
#: Memory of the interpreter, numpy and matplotlib before any cell (measured ~100 MB).
IMAGE_BASE_BYTES = 300_000_000
#: Share of the available memory a figure may plan to use.
USABLE_SHARE = 0.8


def _proc_kb(path: str, field: str) -> int | None:
    try:
        with open(path, encoding="ascii") as info:
            for line in info:
                if line.startswith(field):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


def available_bytes() -> int | None:
    """Memory this process may still use: free memory, and any address-space limit."""
    import resource  # POSIX; imported when a figure is about to be drawn

    have = _proc_kb("/proc/meminfo", "MemAvailable:")
    soft, _ = resource.getrlimit(resource.RLIMIT_AS)  # e.g. `ulimit -v`
    used = _proc_kb("/proc/self/status", "VmSize:")
    if soft != resource.RLIM_INFINITY and used is not None:
        # The base (interpreter, numpy, matplotlib) is already mapped: what is left
        # under the limit is for the cells, plus that base.
        left = soft - used + IMAGE_BASE_BYTES
        have = left if have is None else min(have, left)
    return have


def figure_bytes(n_y: int, n_r: int, max_drawn: int) -> int:
    """Return the estimated peak memory (bytes) of a figure of ``n_y × n_r`` cells."""
    drawn = min(n_y, max_drawn) * min(n_r, max_drawn)
    return IMAGE_BASE_BYTES + n_y * n_r + drawn * IMAGE_BYTES_PER_CELL


def shortfall(n_y: int, n_r: int, max_drawn: int) -> tuple[int, int] | None:
    """Return ``(needed, available)`` bytes if the figure would not fit, else None."""
    need = figure_bytes(n_y, n_r, max_drawn)
    have = available_bytes()
    if have is not None and need > USABLE_SHARE * have:
        return need, have
    return None
