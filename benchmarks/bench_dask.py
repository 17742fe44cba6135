"""Sweeps on a Dask cluster against the serial run.

Runs 10^7 linear Monte Carlo cases (``configs/sweeps/mc-inertia-5pct.toml`` with more
samples) and 10^4 simulations (``configs/sweeps/mc-deployment-error.toml``, 20 orbits
each) serially and on a ``distributed.LocalCluster`` of 2 single-threaded worker
processes, each with its default chunking and without writing rows (the workers send
back their chunks' summaries only). The serial simulations run on one thread
(``GGSTAB_THREADS=1``), as each worker does, so that the speed-up is the cluster's; the
serial run on every core's threads is printed beside it. Prints the times, the speed-up,
the cluster's start-up time and its overhead per task,

    overhead per task = (workers * cluster time - serial time) / tasks,

the extra core-seconds each task cost over the serial run (scheduling, transfer,
contention: with fewer free cores than workers it counts the waiting too). The
overhead is also measured directly, as one task's round trip on an idle cluster
minus the same chunk run in this process (medians of 5, interleaved). The workers' imports, on
their first tasks, are timed apart. Checks that both runs give the same summary.
The load average is printed first: other processes on the cores lower the speed-up.

Run: ``python benchmarks/bench_dask.py`` (``--small`` for 10^6 cases and 10^3
simulations; ``--workers N``). Needs ``pip install 'ggstab[dask]'``. On a machine
with fewer free cores than workers the speed-up is correspondingly lower.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import recording

# As the CLI does: ggstab's small linear-algebra problems gain nothing from BLAS threads.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
# This process simulates on one thread, as each worker does (timed() says otherwise once).
os.environ["GGSTAB_THREADS"] = "1"

from ggstab.output.sweep.sweep_json import summary_record
from ggstab.sweep.chunks import run_chunk
from ggstab.sweep.distributed import dask_executor
from ggstab.sweep.load import load_spec
from ggstab.sweep.run import chunk_cases, cluster_chunk, plan_chunks, run_sweep
from ggstab.sweep.spec import SweepSpec

REPO = Path(__file__).resolve().parents[1]


def _twenty_orbits() -> SweepSpec:
    """``mc-deployment-error.toml`` simulated for 20 orbits instead of 5 (issue 21's run)."""
    text = (REPO / "configs/sweeps/mc-deployment-error.toml").read_text(encoding="utf-8")
    assert "\norbits = 5\n" in text
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "deployment-20-orbits.toml"
        path.write_text(text.replace("\norbits = 5\n", "\norbits = 20\n"), encoding="utf-8")
        return load_spec(path)


def timed(
    spec: SweepSpec, chunk: int, executor: object = None, threads: str = "1"
) -> tuple[float, str]:
    saved = os.environ.get("GGSTAB_THREADS")
    os.environ["GGSTAB_THREADS"] = threads
    try:
        t = time.perf_counter()
        summary = run_sweep(spec, chunk, executor=executor)  # type: ignore[arg-type]
        return time.perf_counter() - t, json.dumps(summary_record(summary))
    finally:
        if saved is None:
            del os.environ["GGSTAB_THREADS"]
        else:
            os.environ["GGSTAB_THREADS"] = saved


def best_of(f: object, k: int = 3) -> float:
    times = []
    for _ in range(k):
        t = time.perf_counter()
        f()  # type: ignore[operator]
        times.append(time.perf_counter() - t)
    return min(times)


def task_overhead(label: str, spec: SweepSpec, chunk: int, executor: object) -> None:
    client = executor.client  # type: ignore[attr-defined]
    # Interleaved, so that other load on the machine falls on both alike; medians.
    here, there = [], []
    for _ in range(5):
        t = time.perf_counter()
        run_chunk(spec, 0, chunk, False)
        here.append(time.perf_counter() - t)
        t = time.perf_counter()
        client.submit(run_chunk, spec, 0, chunk, False, pure=False).result()
        there.append(time.perf_counter() - t)
    here_s, there_s = statistics.median(here), statistics.median(there)
    workers = executor.workers  # type: ignore[attr-defined]

    def at_once() -> None:
        futures = [
            client.submit(run_chunk, spec, 0, chunk, False, pure=False) for _ in range(workers)
        ]
        client.gather(futures)

    together = best_of(at_once)
    print(
        f"{label}: one task of {chunk} cases {there_s:.3f} s on the cluster, {here_s:.3f} s "
        f"in this process (medians of 5, interleaved): overhead "
        f"{1e3 * (there_s - here_s):+.1f} ms per task ({100 * (there_s / here_s - 1):+.1f} %); "
        f"{workers} tasks at once took {together / min(there):.2f}x one "
        "(1.00: the cores are free)"
    )


def compare(label: str, spec: SweepSpec, workers: int, executor: object) -> None:
    serial_chunk = chunk_cases(spec)
    task_chunk = cluster_chunk(spec, workers)
    tasks = len(plan_chunks(spec, task_chunk))
    serial, want = timed(spec, serial_chunk)
    ran, got = timed(spec, task_chunk, executor)
    assert got == want, "the cluster's summary differs from the serial one"
    overhead = (workers * ran - serial) / tasks
    target = " (target >= 1.8x: " + ("meets)" if serial / ran >= 1.8 else "MISSES)")
    print(
        f"{label}: serial {serial:7.2f} s ({serial_chunk} cases per chunk, one thread); "
        f"{workers} workers {ran:7.2f} s ({tasks} tasks of {task_chunk}); "
        f"speed-up {serial / ran:4.2f}x{target if spec.simulation else ''}; overhead "
        f"{1e3 * overhead:+8.1f} ms per task ({1e6 * overhead / task_chunk:+.3f} us per case)"
    )
    if spec.simulation:
        threaded, same = timed(spec, serial_chunk, threads=str(workers))
        assert same == want, "the threaded serial summary differs"
        print(
            f"{label}: serial on {workers} threads {threaded:7.2f} s "
            f"({serial / threaded:4.2f}x one thread; the cluster {threaded / ran:4.2f}x it)"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--small", action="store_true", help="10^6 cases, 10^3 simulations")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    cases, sims = (10**6, 10**3) if args.small else (10**7, 10**4)
    linear = replace(load_spec(REPO / "configs/sweeps/mc-inertia-5pct.toml"), samples=cases)
    simulated = replace(_twenty_orbits(), samples=sims)
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"CPUs available: {len(os.sched_getaffinity(0))}; load average {load}")
    t = time.perf_counter()
    with dask_executor(f"local:{args.workers}") as executor:
        started = time.perf_counter() - t
        print(f"local cluster of {args.workers} workers started in {started:.2f} s")
        # Each worker imports ggstab (numpy, scipy, the integrator) on its first task:
        # a one-off cost, timed apart from the runs.
        t = time.perf_counter()
        for spec in (linear, simulated):
            tiny = replace(spec, samples=2 * executor.workers)
            run_sweep(tiny, 1, executor=executor)
        print(f"workers' first tasks (imports) took {time.perf_counter() - t:.2f} s")
        for label, spec in (("linear", linear), ("simulated", simulated)):
            task_overhead(label, spec, cluster_chunk(spec, executor.workers), executor)
        compare(f"{cases:.0e} Monte Carlo cases", linear, executor.workers, executor)
        compare(f"{sims:.0e} simulations (20 orbits)", simulated, executor.workers, executor)


if __name__ == "__main__":
    recording.run(main, __file__)
