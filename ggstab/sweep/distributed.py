"""Run a sweep's chunks on a Dask cluster: a local one, or one already running.

Dask (``pip install 'ggstab[dask]'``) is imported here only, and only when a
cluster is asked for. Every chunk is a task running
:func:`~ggstab.sweep.chunks.run_chunk`, the function the serial run calls; results
come back in case order, so rows and summary are those of the serial run. A worker
lost mid-run is Dask's to handle: it reruns that worker's tasks elsewhere, and as a
chunk's cases depend only on the spec and their indices, the rows are unchanged.
"""

from __future__ import annotations

import contextlib
import logging
import os
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from ggstab.errors import GgstabError, UsageError
from ggstab.sweep.chunks import ChunkResult, run_chunk
from ggstab.sweep.spec import SweepSpec

#: Seconds to wait for a scheduler to answer: to connect, and again for its handshake
#: and identity (Dask bounds only the connection: a peer that accepts TCP and never
#: answers would hold the client forever).
CONNECT_TIMEOUT_S = 10
#: Seconds to wait for a first worker to join a scheduler that has none.
WORKER_TIMEOUT_S = 60
#: Chunks in flight or waiting to be written, per worker: enough to keep every worker
#: busy while the head chunk finishes, few enough to bound the memory of the rows.
WINDOW_PER_WORKER = 2

#: A local cluster has at most this many worker processes per usable CPU.
LOCAL_WORKERS_PER_CPU = 4

INSTALL_HINT = "running on a Dask cluster needs dask and distributed: pip install 'ggstab[dask]'"


class ClusterError(GgstabError):
    """A Dask cluster that could not be reached or started, or lost every try of a task."""


def parse_scheduler(text: str) -> tuple[str, int | None]:
    """Split a scheduler given as ``local``, ``local:N`` or an address.

    Parameters
    ----------
    text : str

    Returns
    -------
    (str, int or None)
        ``("local", N)`` (N defaults to the CPUs this process may use) or
        ``(address, None)``.

    Raises
    ------
    UsageError
        For ``local:`` with anything but a positive whole number, or more than
        :data:`LOCAL_WORKERS_PER_CPU` workers per usable CPU, or an empty text.
    """
    cpus = (
        len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    )
    if text == "local":
        return "local", cpus
    if text.startswith("local:"):
        count = text.removeprefix("local:")
        # ASCII digits only: '²'.isdigit() is true, but int('²') fails.
        if not (count.isascii() and count.isdigit()) or int(count) < 1:
            raise UsageError("expected local:N with N a number of worker processes (1 or more)")
        # Each worker is a process on this machine: a typo must not start thousands.
        most = LOCAL_WORKERS_PER_CPU * cpus
        if int(count) > most:
            raise UsageError(
                f"expected at most {most} local worker processes "
                f"({LOCAL_WORKERS_PER_CPU} per CPU, {cpus} CPUs here)"
            )
        return "local", int(count)
    if not text.strip():
        raise UsageError("expected a scheduler address (tcp://host:port), local or local:N")
    return text, None


def _local_config() -> contextlib.AbstractContextManager[Any]:
    """Dask settings for the workers of a local cluster (a value in the environment wins).

    Dask's nannies start workers with ``MALLOC_TRIM_THRESHOLD_=65536``, which also
    fixes glibc's mmap threshold: every large temporary array of a chunk is then
    mapped afresh, 20-40 % slower. Its sampling profiler (every 10 ms) is off too, and
    each worker's simulations run on one thread (``GGSTAB_THREADS=1``).
    """
    import dask.config

    return dask.config.set(
        {
            "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
            # One worker process per core is the parallelism: the compiled integrator
            # must not also spread each worker's cases over every core.
            "distributed.nanny.pre-spawn-environ.GGSTAB_THREADS": "1",
            "distributed.worker.profile.enabled": False,
        }
    )


def _distributed() -> Any:
    try:
        import distributed
    except ImportError:
        raise UsageError(INSTALL_HINT) from None
    return distributed


class DaskExecutor:
    """Runs chunks as tasks of a Dask ``distributed.Client``; yields them in case order.

    Parameters
    ----------
    client : distributed.Client
    scheduler : str
        How the cluster was named (``local:N`` or its address), for provenance.
    """

    def __init__(self, client: Any, scheduler: str) -> None:
        self.client = client
        self.scheduler = scheduler
        self.workers = max(1, len(client.scheduler_info()["workers"]))
        #: The dashboard's address (None when the scheduler serves none).
        self.dashboard: str | None = client.dashboard_link or None

    def results(
        self,
        spec: SweepSpec,
        chunks: Sequence[tuple[int, int]],
        rows: bool,
        progress: Callable[[float], None] | None,
    ) -> Iterator[ChunkResult]:
        """Submit the chunks (a bounded window at a time); yield results in case order.

        ``progress`` gets each chunk's cases as its task finishes, in any order.

        Raises
        ------
        CaseFailed
            From the worker, naming the case that failed.
        ClusterError
            When a chunk's workers died every time Dask tried it.
        """
        distributed = _distributed()
        todo = iter(chunks)
        order: deque[int] = deque()  # chunks submitted and not yet yielded, by start
        finished: dict[int, ChunkResult] = {}
        running = distributed.as_completed()
        live: set[Any] = set()

        def submit() -> None:
            # Workers may join as the run goes (an adaptive or queued cluster): the
            # window follows the count the client knows now.
            workers = len(self.client.scheduler_info()["workers"])
            while len(order) < WINDOW_PER_WORKER * max(1, workers, self.workers):
                chunk = next(todo, None)
                if chunk is None:
                    return
                future = self.client.submit(run_chunk, spec, *chunk, rows, pure=False)
                live.add(future)
                running.add(future)
                order.append(chunk[0])

        submit()
        try:
            for future in running:
                try:
                    result: ChunkResult = future.result()
                except distributed.KilledWorker as exc:
                    raise ClusterError(
                        f"the workers running a chunk of cases died each time it was tried "
                        f"({exc}); out of memory? try smaller chunks"
                    ) from None
                live.discard(future)
                future.release()
                if progress is not None:
                    progress(result.stop - result.start)
                finished[result.start] = result
                while order and order[0] in finished:
                    yield finished.pop(order.popleft())
                    submit()
        finally:  # an error or Ctrl-C: nothing of ours keeps running on the cluster
            with contextlib.suppress(Exception):
                self.client.cancel(list(live))


@contextlib.contextmanager
def dask_executor(scheduler: str) -> Iterator[DaskExecutor]:
    """Connect to (or start) a Dask cluster for the duration of a sweep.

    Parameters
    ----------
    scheduler : str
        ``local[:N]`` starts a ``distributed.LocalCluster`` of N single-threaded
        worker processes on 127.0.0.1 (closed on leaving); anything else is the
        address of a running scheduler (``tcp://host:8786``), which stays up.

    Yields
    ------
    DaskExecutor

    Raises
    ------
    UsageError
        Without dask installed (saying how to install it), or for a malformed ``local:N``.
    ClusterError
        When the scheduler cannot be reached, has no worker, or the cluster cannot start.
    """
    address, count = parse_scheduler(scheduler)
    distributed = _distributed()
    with contextlib.ExitStack() as stack:
        try:
            if count is not None:
                stack.enter_context(_local_config())
                cluster = stack.enter_context(
                    distributed.LocalCluster(
                        n_workers=count,
                        threads_per_worker=1,  # ggstab's arrays are one core's work
                        processes=True,
                        host="127.0.0.1",
                        dashboard_address="127.0.0.1:0",  # any free port; printed
                        # Ctrl-C is the sweep's to handle, not each worker's.
                        preload=["ggstab.sweep.worker"],
                        # Dask's warnings of a worker lost (and rerun) or of tasks
                        # cancelled on Ctrl-C, or its heartbeats cut short by closing, are
                        # its business: what went wrong reaches the sweep as an exception.
                        silence_logs=logging.CRITICAL,
                    )
                )
                client = stack.enter_context(distributed.Client(cluster))
                label = f"local:{count}"
            else:
                probe_scheduler(address, CONNECT_TIMEOUT_S)
                client = stack.enter_context(
                    distributed.Client(address, timeout=f"{CONNECT_TIMEOUT_S}s")
                )
                label = address
        except ClusterError:
            raise
        except (OSError, TimeoutError, ValueError, RuntimeError) as exc:
            what = "start a local Dask cluster" if count is not None else "reach the scheduler"
            raise ClusterError(f"cannot {what}: {type(exc).__name__}: {exc}") from None
        except Exception as exc:
            if count is not None:
                raise
            # What a peer sends is data: a frame Dask cannot take is the peer's fault.
            raise ClusterError(
                f"cannot reach the scheduler: it answered, but not as a Dask scheduler "
                f"({type(exc).__name__}: {exc})"
            ) from None
        try:
            client.wait_for_workers(1, timeout=WORKER_TIMEOUT_S)
        except TimeoutError:
            raise ClusterError(
                f"the scheduler has no worker (none joined in {WORKER_TIMEOUT_S} s)"
            ) from None
        check_workers(client)
        yield DaskExecutor(client, label)


def probe_scheduler(address: str, timeout: float) -> None:
    """Refuse a scheduler address that does not answer as a Dask scheduler in time.

    Connects, reads Dask's handshake and asks for the scheduler's identity, all within
    ``timeout`` seconds, on a connection of its own that is closed afterwards.
    ``distributed.Client`` bounds only the TCP connection: a peer that accepts it and
    never sends the handshake would hold the client (and the sweep) forever.

    Parameters
    ----------
    address : str
        The scheduler's address (``tcp://host:port``).
    timeout : float
        Seconds for the whole exchange.

    Raises
    ------
    ClusterError
        When the exchange does not finish in time, the connection fails, or what comes
        back is not a Dask scheduler's answer.
    """
    import asyncio
    import concurrent.futures

    distributed = _distributed()

    async def exchange() -> object:
        comm = await distributed.comm.connect(address, timeout=timeout)
        try:
            await comm.write({"op": "identity", "reply": True})
            return await comm.read()
        finally:
            comm.abort()

    async def bounded() -> object:
        return await asyncio.wait_for(exchange(), timeout)

    # A loop of its own, in a thread of its own: the caller may be running a loop.
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        try:
            answer = pool.submit(asyncio.run, bounded()).result()
        except TimeoutError:
            raise ClusterError(
                f"cannot reach the scheduler: no answer in {timeout:g} s (is it a Dask "
                "scheduler's address?)"
            ) from None
        except Exception as exc:  # what a peer sends is data, not a bug of ggstab
            raise ClusterError(
                f"cannot reach the scheduler: {type(exc).__name__}: {exc}"
            ) from None
    if not (isinstance(answer, dict) and answer.get("type") == "Scheduler"):
        raise ClusterError(
            "cannot reach the scheduler: the peer answered, but not as a Dask scheduler"
        )


def check_workers(client: Any) -> None:
    """Refuse workers that cannot run ggstab, or run other versions of what decides the rows.

    A chunk's numbers are the serial run's only with the same ggstab, numpy and scipy.
    Workers that join later are not checked.

    Raises
    ------
    ClusterError
        Naming the first worker that differs, and how.
    """
    from ggstab.sweep.worker import versions

    here = versions()
    try:
        theirs = client.run(versions)
    except Exception as exc:  # e.g. ggstab not installed there: it cannot unpickle
        raise ClusterError(
            f"the workers cannot run ggstab ({type(exc).__name__}: {exc}); install "
            f"ggstab {here['ggstab']} where they run"
        ) from None
    for worker, found in sorted(theirs.items()):
        differ = [f"{k} {found.get(k)} (here {v})" for k, v in here.items() if found.get(k) != v]
        if differ:
            raise ClusterError(
                f"worker {worker} runs {', '.join(differ)}: its rows could differ from "
                "a run here; install the same versions on the workers"
            )
