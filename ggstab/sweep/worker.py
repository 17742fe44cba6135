"""What ggstab runs in Dask worker processes besides chunks: set-up and a version check.

:func:`dask_setup` makes this a Dask "preload" module for a local cluster's workers.

Ctrl-C in a terminal reaches every process of its group, the local cluster's workers
too; the sweep's own process answers it (cancels, closes the cluster, removes partial
files), so the workers ignore it rather than each print a traceback. Dask runs
:func:`dask_setup` in every worker it starts, restarted ones included.
"""

from __future__ import annotations

import signal
import threading


def dask_setup(worker: object) -> None:
    """Ignore SIGINT in this worker process (its cluster's owner handles Ctrl-C)."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def versions() -> dict[str, str]:
    """Return the versions that decide a chunk's numbers: ggstab, numpy, scipy."""
    import numpy
    import scipy

    from ggstab import __version__

    return {"ggstab": __version__, "numpy": numpy.__version__, "scipy": scipy.__version__}
