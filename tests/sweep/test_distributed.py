"""Sweeps beyond one process, without a cluster: merging chunk summaries, --only, failed
cases, provenance, --scheduler's errors, and ggstab without Dask installed.

The cluster itself is exercised in test_distributed_cluster.py.
"""

from __future__ import annotations

import dataclasses
import io
import json
import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from helpers import REPO, ROD_BASE, cli, write

from ggstab.errors import UsageError
from ggstab.exitcodes import ExitStatus
from ggstab.output.io.rows import CsvRows
from ggstab.output.sweep.sweep_json import summary_record
from ggstab.sweep import summary as summary_module
from ggstab.sweep.chunks import CaseFailed, run_chunk
from ggstab.sweep.distributed import INSTALL_HINT, parse_scheduler
from ggstab.sweep.load import load_spec
from ggstab.sweep.provenance import spec_digest
from ggstab.sweep.run import (
    CLUSTER_CHUNK,
    MIN_SIMULATED_TASK,
    TASKS_PER_WORKER,
    chunk_cases,
    cluster_chunk,
    plan_chunks,
    run_sweep,
)
from ggstab.sweep.sampling import RNG_BLOCK, case_values
from ggstab.sweep.spec import SweepSpec
from ggstab.sweep.summary import Summary

ROD_SPEC = """
[sweep]
base = "base.toml"
[[sweep.parameters]]
path = "spacecraft.components.boom.length_m"
range = { start = 1.0, stop = 8.0, num = 40 }
"""

MC_SPEC = """
[sweep]
mode = "monte-carlo"
samples = 3000
seed = 11
[base.spacecraft]
inertia_kg_m2 = [104.0, 110.0, 70.0]
[base.orbit]
altitude_km = 700.0
[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[0]"
distribution = "normal"
rel_std = 0.05
[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[2]"
distribution = "uniform"
rel_half_width = 0.05
"""

SIM_SPEC = """
[sweep]
mode = "monte-carlo"
samples = 12
seed = 5
[base.spacecraft]
inertia_kg_m2 = [80.0, 100.0, 50.0]
[base.orbit]
altitude_km = 700.0
[simulation]
orbits = 1
samples_per_orbit = 20
angles_deg = [0.0, 0.0, 0.0]
[[sweep.parameters]]
path = "simulation.angles_deg[1]"
distribution = "normal"
std = 20.0
[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[2]"
distribution = "uniform"
low = 30.0
high = 120.0
"""


def rod(tmp_path: Path) -> Path:
    write(tmp_path, "base.toml", ROD_BASE)
    return write(tmp_path, "spec.toml", ROD_SPEC)


def added_serially(spec: SweepSpec, chunk: int) -> Summary:
    """The summary as one Summary.add per chunk builds it (before chunks were merged)."""
    s = Summary(spec)
    for start, stop in plan_chunks(spec, chunk):
        r = run_chunk(spec, start, stop, rows=True)
        assert r.values is not None
        assert r.cols is not None
        s.add(start, r.values, r.cols)
    return s


def merged(spec: SweepSpec, chunk: int) -> Summary:
    s = Summary(spec)
    for start, stop in plan_chunks(spec, chunk):
        s.merge(run_chunk(spec, start, stop, rows=False).summary)
    return s


def assert_same_summary(a: Summary, b: Summary) -> None:
    for f in dataclasses.fields(Summary):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            np.testing.assert_array_equal(x, y)
        else:
            assert x == y, f.name


@pytest.mark.parametrize("which", ["rod", "mc", "sim"])
def test_merged_chunk_summaries_are_the_serial_summary(tmp_path: Path, which: str) -> None:
    path = {
        "rod": lambda: rod(tmp_path),
        "mc": lambda: write(tmp_path, "mc.toml", MC_SPEC.replace("3000", "300")),
        "sim": lambda: write(tmp_path, "sim.toml", SIM_SPEC),
    }[which]()
    spec = load_spec(path)
    whole = added_serially(spec, spec.n_cases)
    if which == "rod":  # the chunk boundaries fall on, before and after the crossings
        assert len(whole.crossings) == 2
    if which == "sim":
        assert whole.simulated == 12 and 0 < whole.held < 12
        # Librating, yaw-free and flipped runs capture; tumbling ones do not.
        assert whole.captures.size == whole.motion_counts[:3].sum()
    for chunk in {"rod": (1, 3, 7), "mc": (7, 64, 299), "sim": (1, 5)}[which]:
        assert_same_summary(merged(spec, chunk), whole)
        assert_same_summary(added_serially(spec, chunk), whole)


def test_merge_refuses_a_statistic_it_has_no_rule_for(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # A field added to Summary without a merge rule would be dropped by every
    # distributed (and chunked) sweep: merge says so instead.
    monkeypatch.setattr(summary_module, "_MERGED", summary_module._MERGED - {"largest"})
    spec = load_spec(rod(tmp_path))
    with pytest.raises(TypeError, match=r"no rule for \['largest'\]"):
        Summary(spec).merge(Summary(spec))


def test_case_values_depend_on_seed_and_index_only(tmp_path: Path) -> None:
    # Monte Carlo draws come in fixed blocks: any chunking, any start, the same values.
    spec = load_spec(write(tmp_path, "mc.toml", MC_SPEC.replace("3000", "140000")))
    whole = case_values(spec, 0, spec.n_cases)
    for start, stop in ((0, 1), (RNG_BLOCK - 1, RNG_BLOCK + 1), (70_001, 139_999)):
        part = case_values(spec, start, stop)
        for k, v in whole.items():
            np.testing.assert_array_equal(part[k], v[start:stop])


def rows(spec: SweepSpec, chunk: int | None = None, only: int | None = None) -> str:
    buffer = io.StringIO()
    run_sweep(spec, chunk, CsvRows(buffer), only=only)
    return buffer.getvalue()


def test_only_gives_that_case_row_of_the_full_run(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    spec = load_spec(write(tmp_path, "mc.toml", MC_SPEC))
    header, *lines = rows(spec).splitlines()
    for index in (0, 1234, 2999):
        assert rows(spec, only=index).splitlines() == [header, lines[index]]
    out = tmp_path / "one.csv"
    r = cli(capsys, "sweep", tmp_path / "mc.toml", "--only", "17", "-o", out, "-f", "json")
    assert r.code in (ExitStatus.OK, ExitStatus.UNSTABLE)
    assert out.read_text().splitlines() == [header, lines[17]]
    record = json.loads(r.out)
    assert record["cases"] == 1 and record["provenance"]["only_case"] == 17


@pytest.mark.parametrize(
    ("index", "expected"), [("3000", "0 to 2999"), ("-1", "greater than or equal to 0")]
)
def test_only_outside_the_sweep_is_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, index: str, expected: str
) -> None:
    r = cli(capsys, "sweep", write(tmp_path, "mc.toml", MC_SPEC), "--only", index)
    assert r.code == ExitStatus.USAGE and "Traceback" not in r.err
    assert expected in " ".join(r.err.replace("│", " ").split()) and "--only" in r.err


def failing_at(monkeypatch: pytest.MonkeyPatch, spec: SweepSpec, index: int) -> dict[str, float]:
    """Make evaluation raise for any chunk holding case ``index``; return its values."""
    import ggstab.sweep.chunks as chunks

    bad = {k: float(v[0]) for k, v in case_values(spec, index, index + 1).items()}
    key, value = next(iter(bad.items()))
    real = chunks.evaluate

    def evaluate(spec: SweepSpec, values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        if np.any(values[key] == value):
            raise ValueError("boom")
        return real(spec, values)

    monkeypatch.setattr(chunks, "evaluate", evaluate)
    return bad


def test_a_failed_case_is_named_with_its_inputs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = load_spec(write(tmp_path, "mc.toml", MC_SPEC))
    bad = failing_at(monkeypatch, spec, 1234)
    with pytest.raises(CaseFailed) as info:
        run_sweep(spec, 1000)
    assert info.value.case == 1234 and info.value.values == bad
    assert info.value.cause == "ValueError: boom"
    assert str(info.value).startswith("case 1234 (spacecraft.inertia_kg_m2[0] = ")


def test_a_failed_case_is_exit_70_with_how_to_rerun_it_and_no_files(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = write(tmp_path, "mc.toml", MC_SPEC)
    failing_at(monkeypatch, load_spec(path), 2500)
    out = tmp_path / "rows.csv"
    r = cli(capsys, "sweep", path, "-o", out, "--junit", tmp_path / "j.xml")
    assert r.code == ExitStatus.INTERNAL and "Traceback" not in r.err
    assert "case 2500 (spacecraft.inertia_kg_m2[0] = " in r.err
    assert f"rerun it alone with ggstab sweep {path} --only 2500" in r.err.replace("\n", "")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mc.toml"]
    r = cli(capsys, "sweep", path, "--only", "2500")
    assert r.code == ExitStatus.INTERNAL and "case 2500" in r.err


def test_provenance_is_added_and_the_other_keys_keep_their_values(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    from ggstab import __version__

    path = write(tmp_path, "mc.toml", MC_SPEC)
    spec = load_spec(path)
    r = cli(capsys, "sweep", path, "-f", "json", "--chunk-size", "1000")
    record = json.loads(r.out)
    assert record["provenance"] == {
        "spec_sha256": spec_digest(spec),
        "seed": 11,
        "ggstab_version": __version__,
        "chunking": {"cases_per_chunk": 1000, "chunks": 3},
        "scheduler": "serial",
        "workers": 1,
        "only_case": None,
    }
    del record["provenance"]
    assert record == json.loads(json.dumps(summary_record(run_sweep(spec))))
    grid = cli(capsys, "sweep", rod(tmp_path), "-f", "json")
    assert json.loads(grid.out)["provenance"]["seed"] is None


def test_spec_digest_follows_the_content_not_the_file(tmp_path: Path) -> None:
    a = write(tmp_path, "a.toml", MC_SPEC)
    (tmp_path / "sub").mkdir()
    b = write(tmp_path / "sub", "b.toml", "# a comment\n" + MC_SPEC.replace(" = ", "="))
    c = write(tmp_path, "c.toml", MC_SPEC.replace("rel_std = 0.05", "rel_std = 0.0500001"))
    d = write(tmp_path, "d.toml", MC_SPEC.replace("seed = 11", "seed = 12"))
    digests = [spec_digest(load_spec(p)) for p in (a, b, c, d)]
    assert digests[0] == digests[1]
    assert len(set(digests)) == 3 and all(len(x) == 64 for x in digests)
    for p in REPO.glob("configs/sweeps/*.toml"):  # every shipped spec's types are known
        assert len(spec_digest(load_spec(p))) == 64


def test_cluster_chunks_do_enough_work_per_task(tmp_path: Path) -> None:
    linear = load_spec(write(tmp_path, "mc.toml", MC_SPEC.replace("3000", "10000000")))
    assert cluster_chunk(linear, 2) == CLUSTER_CHUNK == 4 * RNG_BLOCK
    assert cluster_chunk(linear, 2, 500) == 500
    assert cluster_chunk(load_spec(write(tmp_path, "small.toml", MC_SPEC)), 2) == 3000
    sim = load_spec(REPO / "configs/sweeps/mc-deployment-error.toml")
    assert cluster_chunk(sim, 2) == 300  # fewer cases than a task's least: one task
    sim = replace(sim, samples=10_000)
    assert cluster_chunk(sim, 2) == 10_000 // (2 * TASKS_PER_WORKER) == 1250
    assert cluster_chunk(sim, 1000) == MIN_SIMULATED_TASK
    assert cluster_chunk(sim, 2, 7) == 7
    many = SIM_SPEC.replace("samples = 12", "samples = 1000000")
    big = load_spec(write(tmp_path, "big.toml", many))
    assert cluster_chunk(big, 1) == chunk_cases(big)  # never above the memory limit


@pytest.mark.parametrize(
    ("text", "expected"),
    [("local:3", ("local", 3)), ("tcp://10.1.2.3:8786", ("tcp://10.1.2.3:8786", None))],
)
def test_parse_scheduler(text: str, expected: tuple[str, int | None]) -> None:
    assert parse_scheduler(text) == expected
    assert parse_scheduler("local")[0] == "local"
    assert parse_scheduler("local")[1] >= 1  # type: ignore[operator]


@pytest.mark.parametrize("text", ["local:0", "local:x", "local:", "local:-2", " "])
def test_a_malformed_scheduler_is_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, text: str
) -> None:
    r = cli(capsys, "sweep", rod(tmp_path), "--scheduler", text)
    assert r.code == ExitStatus.USAGE and "Traceback" not in r.err
    assert r.err.startswith(f"error: --scheduler {text}: expected ")


def test_without_dask_the_scheduler_option_says_how_to_install_it(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed fails
    path = rod(tmp_path)
    out = tmp_path / "rows.csv"
    r = cli(capsys, "sweep", path, "--scheduler", "local:2", "-o", out)
    assert r.code == ExitStatus.USAGE
    assert r.err.strip().replace("\n", " ") == f"error: --scheduler local:2: {INSTALL_HINT}"
    assert not out.exists()
    assert cli(capsys, "sweep", path, "-o", out).code == ExitStatus.OK  # works without


def test_cli_start_up_and_a_serial_sweep_do_not_import_dask(tmp_path: Path) -> None:
    path = rod(tmp_path)
    probe = (
        "import sys\nfrom ggstab.cli import run\n"
        f"code = run(['sweep', {str(path)!r}, '-q', '-f', 'json'])\n"
        "print('LOADED', code, *sorted(m for m in ('dask', 'distributed') if m in sys.modules),"
        " file=sys.stderr)"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=False, cwd=REPO
    )
    assert done.stderr.splitlines()[-1] == f"LOADED {ExitStatus.OK:d}", done.stderr


class FakeClient:
    """Answers client.run(versions) as workers with other packages would."""

    def __init__(self, answer: object) -> None:
        self.answer = answer

    def run(self, function: object) -> object:
        if isinstance(self.answer, Exception):
            raise self.answer
        return self.answer


def test_workers_with_other_versions_are_refused() -> None:
    from ggstab.sweep.distributed import ClusterError, check_workers
    from ggstab.sweep.worker import versions

    here = versions()
    check_workers(FakeClient({"tcp://a:1": here, "tcp://b:1": dict(here)}))
    other = {**here, "numpy": "1.0.0"}
    with pytest.raises(ClusterError, match=r"worker tcp://b:1 runs numpy 1\.0\.0 \(here "):
        check_workers(FakeClient({"tcp://a:1": here, "tcp://b:1": other}))
    missing = ModuleNotFoundError("No module named 'ggstab'")
    with pytest.raises(ClusterError, match=r"the workers cannot run ggstab .*install ggstab"):
        check_workers(FakeClient(missing))


def test_a_local_count_of_non_ascii_digits_is_a_usage_error() -> None:
    # '²'.isdigit() is True but int('²') raises ValueError: that was exit 70.
    with pytest.raises(UsageError, match="local:N"):
        parse_scheduler("local:²")


def test_local_workers_are_capped_at_four_per_cpu_before_any_process_starts() -> None:
    # local:100000 started a hundred thousand worker processes on a 2-core machine and
    # hung; a typo must not fork-bomb the machine.
    cpus = len(os.sched_getaffinity(0))
    with pytest.raises(UsageError, match="at most"):
        parse_scheduler("local:100000")
    assert parse_scheduler(f"local:{4 * cpus}") == ("local", 4 * cpus)
    with pytest.raises(UsageError, match="at most"):
        parse_scheduler(f"local:{4 * cpus + 1}")


class HostilePeer:
    """A TCP server on 127.0.0.1 that accepts and then stays silent, or sends one frame.

    It serves on a thread of its own and stops by itself: when the ``with`` block
    ends, or after ``lifetime`` seconds, whichever comes first.
    """

    def __init__(self, payload: bytes | None = None, lifetime: float = 30.0) -> None:
        import socket
        import threading

        self.payload = payload
        self.lifetime = lifetime
        self.server = socket.create_server(("127.0.0.1", 0))
        self.server.settimeout(0.2)
        self.address = f"tcp://127.0.0.1:{self.server.getsockname()[1]}"
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._serve, daemon=True)

    def _serve(self) -> None:
        import time

        held = []
        end = time.monotonic() + self.lifetime
        while not self.stop.is_set() and time.monotonic() < end:
            try:
                conn, _ = self.server.accept()
            except TimeoutError:
                continue
            held.append(conn)
            if self.payload is not None:
                conn.sendall(self.payload)
        for conn in held:
            conn.close()
        self.server.close()

    def __enter__(self) -> HostilePeer:
        self.thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop.set()
        self.thread.join(timeout=5)


def _dask_frame(message: object) -> bytes:
    """One message framed as Dask's TCP comm sends it (a length, then its frames)."""
    import struct

    from distributed.protocol.core import dumps
    from distributed.protocol.utils import pack_frames

    body = pack_frames(dumps(message))
    return struct.pack("Q", len(body)) + body


def test_a_scheduler_that_never_answers_is_exit_2_after_the_timeout(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import time

    pytest.importorskip("distributed")
    import ggstab.sweep.distributed as dist

    monkeypatch.setattr(dist, "CONNECT_TIMEOUT_S", 1)
    out = tmp_path / "rows.csv"
    with HostilePeer() as peer:  # accepts TCP, never sends Dask's handshake
        began = time.monotonic()
        r = cli(capsys, "sweep", rod(tmp_path), "--scheduler", peer.address, "-o", out)
        took = time.monotonic() - began
    assert r.code == ExitStatus.USAGE, r.err
    assert r.err.startswith(f"error: --scheduler {peer.address}: cannot reach the scheduler: ")
    assert "no answer in 1 s" in r.err and "Traceback" not in r.err
    assert took < 10  # the timeout, not the peer's lifetime of 30 s
    assert not out.exists()


@pytest.mark.parametrize("message", [5, "hello", [1, 2], {"op": "nonsense"}])
def test_a_malformed_frame_from_the_scheduler_is_exit_2(
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    message: object,
) -> None:
    pytest.importorskip("distributed")
    import ggstab.sweep.distributed as dist

    monkeypatch.setattr(dist, "CONNECT_TIMEOUT_S", 1)
    with HostilePeer(_dask_frame(message)) as peer:  # a well-framed handshake of junk
        r = cli(capsys, "sweep", rod(tmp_path), "--scheduler", peer.address)
    assert r.code == ExitStatus.USAGE, r.err  # was 70: TypeError from Dask's handshake
    assert r.err.startswith(f"error: --scheduler {peer.address}: cannot reach the scheduler")
    assert "internal error" not in r.err and "Traceback" not in r.err


def test_a_real_scheduler_passes_the_probe() -> None:
    pytest.importorskip("distributed")
    from distributed import LocalCluster

    from ggstab.sweep.distributed import probe_scheduler

    with LocalCluster(
        n_workers=0, processes=False, protocol="tcp", host="127.0.0.1", dashboard_address=None
    ) as cluster:
        probe_scheduler(cluster.scheduler_address, 5)
