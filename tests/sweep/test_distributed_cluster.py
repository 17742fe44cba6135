"""Sweeps on a real Dask cluster: a distributed.LocalCluster, scheduler and worker
processes on 127.0.0.1, gives the serial run's rows byte for byte, also when a worker
is killed mid-run; failures and Ctrl-C leave nothing behind.

One cluster of two single-threaded workers serves the module (it starts in about a
second); the CLI tests start their own, as users do.
"""

from __future__ import annotations

import io
import json
import os
import signal
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from helpers import REPO, cli, write

from ggstab.exitcodes import ExitStatus
from ggstab.output.io.rows import CsvRows, ParquetRows
from ggstab.output.sweep.sweep_json import summary_record
from ggstab.sweep.chunks import CaseFailed
from ggstab.sweep.load import load_spec
from ggstab.sweep.run import cluster_chunk, run_sweep
from ggstab.sweep.spec import SweepSpec
from ggstab.sweep.summary import Summary

distributed = pytest.importorskip("distributed")

# Under pytest-xdist (--dist loadgroup) the module runs on one worker: one cluster, not
# one per worker competing for the same cores.
pytestmark = [pytest.mark.xdist_group("dask-cluster"), pytest.mark.slow]

from ggstab.sweep.distributed import DaskExecutor, dask_executor  # noqa: E402

SHIPPED = sorted(REPO.glob("configs/sweeps/*.toml"))


@pytest.fixture(scope="module")
def cluster() -> Iterator[DaskExecutor]:
    with dask_executor("local:2") as executor:
        yield executor


def record(summary: Summary) -> dict[str, object]:
    return json.loads(json.dumps(summary_record(summary)))  # type: ignore[no-any-return]


def csv_rows(
    spec: SweepSpec, chunk: int | None = None, executor: DaskExecutor | None = None
) -> tuple[str, dict[str, object]]:
    buffer = io.StringIO()
    summary = run_sweep(spec, chunk, CsvRows(buffer), executor=executor)
    return buffer.getvalue(), record(summary)


def _threads_on_worker() -> int:
    from ggstab.numerics.compiled import threads

    return threads()


def test_each_local_worker_simulates_on_one_thread(cluster: DaskExecutor) -> None:
    """The worker processes are the parallelism: each integrates its cases on one core."""
    per_worker = cluster.client.run(_threads_on_worker)
    assert sorted(per_worker.values()) == [1, 1]


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_shipped_specs_give_the_serial_rows_byte_for_byte(
    cluster: DaskExecutor, path: Path
) -> None:
    spec = load_spec(path)
    serial, summary = csv_rows(spec)
    assert serial.count("\n") == spec.n_cases + 1
    # The cluster's own chunking, and an odd one that cuts through everything (many
    # tasks, on both workers).
    for chunk in (cluster_chunk(spec, cluster.workers), 29 if spec.simulation else 997):
        rows, merged = csv_rows(spec, chunk, cluster)
        assert rows == serial, chunk
        assert merged == summary, chunk


def test_rows_do_not_depend_on_chunks_across_random_blocks(
    cluster: DaskExecutor, tmp_path: Path
) -> None:
    # 140,000 draws span three random-number blocks of 65,536; tasks of 50,001 cases
    # begin and end inside blocks, and land on either worker.
    text = (REPO / "configs/sweeps/mc-inertia-5pct.toml").read_text()
    text = text.replace("samples = 20000", "samples = 140000")
    spec = load_spec(write(tmp_path, "mc.toml", text))
    serial, summary = csv_rows(spec)
    rows, merged = csv_rows(spec, 50_001, cluster)
    assert rows == serial and merged == summary


def test_parquet_from_the_cluster_is_the_serial_file(
    cluster: DaskExecutor, tmp_path: Path
) -> None:
    pytest.importorskip("pyarrow")
    spec = load_spec(REPO / "configs/sweeps/mc-inertia-5pct.toml")
    files = []
    for name, executor in (("serial.parquet", None), ("dask.parquet", cluster)):
        with open(tmp_path / name, "wb") as handle:
            rows = ParquetRows(handle)
            run_sweep(spec, 4000, rows, executor=executor)
            rows.close()
        files.append((tmp_path / name).read_bytes())
    assert files[0] == files[1]


def test_a_worker_killed_mid_run_does_not_change_the_rows(cluster: DaskExecutor) -> None:
    spec = load_spec(REPO / "configs/sweeps/mc-deployment-error.toml")
    serial, summary = csv_rows(spec)
    pids = list(cluster.client.run(os.getpid).values())
    killed: list[int] = []

    def kill_one(cases: float) -> None:  # called as each task's result arrives
        if not killed:
            # SIGKILL: the worker dies with its running task and the results it holds;
            # its nanny starts a new one, and Dask reruns what was lost.
            os.kill(pids[0], signal.SIGKILL)
            killed.append(pids[0])

    buffer = io.StringIO()
    merged = run_sweep(spec, 10, CsvRows(buffer), kill_one, executor=cluster)
    assert killed and buffer.getvalue() == serial and record(merged) == summary
    cluster.client.wait_for_workers(2, timeout=30)
    assert pids[0] not in cluster.client.run(os.getpid).values()


def _fail_on_workers(value: float) -> None:
    """Run on each worker: make evaluation raise for a chunk holding ``value``."""
    import ggstab.sweep.chunks as chunks

    real = getattr(chunks, "_real_evaluate", chunks.evaluate)
    chunks._real_evaluate = real  # type: ignore[attr-defined]

    def evaluate(spec: SweepSpec, values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        if np.any(values["spacecraft.inertia_kg_m2[0]"] == value):
            raise ValueError("boom")
        return real(spec, values)  # type: ignore[no-any-return]

    chunks.evaluate = evaluate  # type: ignore[assignment]


def _restore_on_workers() -> None:
    import ggstab.sweep.chunks as chunks

    chunks.evaluate = getattr(chunks, "_real_evaluate", chunks.evaluate)


def test_a_case_failing_on_a_worker_is_named(cluster: DaskExecutor) -> None:
    import cloudpickle

    from ggstab.sweep.sampling import case_values

    spec = load_spec(REPO / "configs/sweeps/mc-inertia-5pct.toml")
    bad = {k: float(v[0]) for k, v in case_values(spec, 12_345, 12_346).items()}
    # This module is not importable on the workers: send the functions by value.
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    try:
        cluster.client.run(_fail_on_workers, bad["spacecraft.inertia_kg_m2[0]"])
        with pytest.raises(CaseFailed) as info:
            run_sweep(spec, 1000, executor=cluster)
    finally:
        cluster.client.run(_restore_on_workers)
        cloudpickle.unregister_pickle_by_value(sys.modules[__name__])
    assert info.value.case == 12_345 and info.value.values == bad
    assert info.value.cause == "ValueError: boom"


def test_cli_local_cluster_gives_the_serial_outputs(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    spec = REPO / "configs/sweeps/mc-deployment-error.toml"
    serial = cli(capsys, "sweep", spec, "-o", tmp_path / "serial.csv", "-f", "json")
    r = cli(capsys, "sweep", spec, "-o", tmp_path / "dask.csv", "-f", "json",
            "--scheduler", "local:2", "--chunk-size", "60")  # fmt: skip
    # Its five "tumbling" cases were librations beyond twice the linear envelope: all
    # cases hold their attitude now, and the requirement is met.
    assert r.code == serial.code == ExitStatus.OK
    assert (tmp_path / "dask.csv").read_bytes() == (tmp_path / "serial.csv").read_bytes()
    assert r.err.startswith("Dask dashboard: http://127.0.0.1:")
    ran, want = json.loads(r.out), json.loads(serial.out)
    assert ran["provenance"]["scheduler"] == "local:2" and ran["provenance"]["workers"] == 2
    assert ran["provenance"]["chunking"] == {"cases_per_chunk": 60, "chunks": 5}
    for key in ("scheduler", "workers", "chunking"):
        del ran["provenance"][key], want["provenance"][key]
    assert ran == want
    sidecar = json.loads((tmp_path / "dask.csv.json").read_text())
    assert sidecar["provenance"]["scheduler"] == "local:2"
    quiet = cli(capsys, "sweep", spec, "-q", "--scheduler", "local:1", "--only", "3")
    assert quiet.code in (ExitStatus.OK, ExitStatus.UNSTABLE) and quiet.err == ""


def test_ctrl_c_during_a_cluster_run_leaves_no_files(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = write(
        tmp_path,
        "spec.toml",
        (REPO / "configs/sweeps/mc-inertia-5pct.toml").read_text(),
    )
    real = Summary.merge
    merges: list[int] = []

    def interrupted(self: Summary, later: Summary) -> None:
        merges.append(later.n)
        if len(merges) == 2:  # the first chunk's rows are already in the temporary file
            raise KeyboardInterrupt
        real(self, later)

    monkeypatch.setattr(Summary, "merge", interrupted)
    r = cli(capsys, "sweep", spec, "-o", tmp_path / "rows.csv", "--junit", tmp_path / "j.xml",
            "--scheduler", "local:2", "--chunk-size", "2000", "-q")  # fmt: skip
    assert r.code == ExitStatus.INTERRUPTED and r.err.strip() == "interrupted"
    assert merges == [2000, 2000]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["spec.toml"]


def test_an_unreachable_scheduler_is_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import socket

    import ggstab.sweep.distributed as dist

    monkeypatch.setattr(dist, "CONNECT_TIMEOUT_S", 1)
    with socket.socket() as s:  # a port that nothing listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    spec = REPO / "configs/sweeps/boom-length.toml"
    out = tmp_path / "rows.csv"
    address = f"tcp://127.0.0.1:{port}"
    r = cli(capsys, "sweep", spec, "--scheduler", address, "-o", out)
    assert r.code == ExitStatus.USAGE and "Traceback" not in r.err
    assert r.err.startswith(f"error: --scheduler {address}: cannot reach the scheduler: ")
    r = cli(capsys, "sweep", spec, "--scheduler", "no port here", "-o", out)
    assert r.code == ExitStatus.USAGE and "cannot reach the scheduler" in r.err
    assert not out.exists()


def test_ctrl_c_in_a_terminal_stops_cluster_and_workers_quietly(tmp_path: Path) -> None:
    # The terminal's SIGINT reaches the whole process group: the sweep, and the local
    # cluster's worker processes, which leave it to the sweep (no traceback from each).
    import subprocess
    import time

    text = (REPO / "configs/sweeps/mc-deployment-error.toml").read_text()
    spec = write(tmp_path, "spec.toml", text.replace("samples = 300", "samples = 3000"))
    out = tmp_path / "rows.csv"
    command = "from ggstab.cli import main; main()"
    args = ["sweep", str(spec), "-o", str(out), "--scheduler", "local:2", "--chunk-size", "20"]
    with subprocess.Popen(
        [sys.executable, "-c", command, *args],
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, as a terminal's job
    ) as proc:
        assert proc.stderr is not None
        try:
            first = proc.stderr.readline()
            assert first.startswith("Dask dashboard: "), first
            time.sleep(1.5)  # a few tasks done, rows in the temporary file
            os.killpg(proc.pid, signal.SIGINT)
            rest = proc.stderr.read()
            code = proc.wait(timeout=30)
        finally:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGKILL)
    assert code == ExitStatus.INTERRUPTED and rest.strip() == "interrupted", rest
    assert sorted(p.name for p in tmp_path.iterdir()) == ["spec.toml"]


def test_cli_on_an_existing_scheduler_leaves_it_running(
    capsys: pytest.CaptureFixture[str], cluster: DaskExecutor, tmp_path: Path
) -> None:
    address = cluster.client.scheduler.address  # the module's cluster, as a remote one
    spec = REPO / "configs/sweeps/boom-length.toml"
    serial = cli(capsys, "sweep", spec, "-o", tmp_path / "serial.csv", "-q")
    r = cli(capsys, "sweep", spec, "-o", tmp_path / "remote.csv", "-q",
            "--scheduler", address, "--chunk-size", "7")  # fmt: skip
    assert r.code == serial.code == ExitStatus.OK and r.err == ""
    assert (tmp_path / "remote.csv").read_bytes() == (tmp_path / "serial.csv").read_bytes()
    provenance = json.loads((tmp_path / "remote.csv.json").read_text())["provenance"]
    assert provenance["scheduler"] == address and provenance["workers"] == 2
    assert provenance["chunking"] == {"cases_per_chunk": 7, "chunks": 9}
    assert len(cluster.client.scheduler_info()["workers"]) == 2  # still up
