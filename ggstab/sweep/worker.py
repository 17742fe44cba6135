"""Set-up of the worker processes of a local Dask cluster (a Dask "preload" module).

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
