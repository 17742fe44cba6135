"""Record a benchmark's printed output for the docs' benchmarks page.

Every ``benchmarks/bench_*.py`` ends with ``recording.run(main, __file__)``. Run as
usual it only prints; with ``--record`` it also writes what it printed to
``docs/benchmarks/<script>.txt`` under a header naming the script (with a digest of
its source, so a recording made by an older version of the script is detected by
``tests/docs/test_benchmarks.py``), its arguments, the machine, the date and the
load average before and after, since the machine may be shared. Other arguments are
the script's own (a smaller size for a quick recording, when the defaults take more
than a few minutes on a shared machine): the header lists them as not the defaults.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import os
import platform
import sys
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RECORDINGS = ROOT / "docs" / "benchmarks"
#: The first line of every recording; its number changes when the header's layout does.
HEADER = "ggstab benchmark recording, format 1"


def digest(script: Path) -> str:
    """Return the SHA-256 of a script's source (the version that made a recording)."""
    return hashlib.sha256(script.read_bytes()).hexdigest()


def recording_path(script: Path) -> Path:
    """Return where the recording of ``script`` is written."""
    return RECORDINGS / f"{script.stem}.txt"


def _cpu() -> str:
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    return platform.processor() or platform.machine()


def _load() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "unknown"


class _Tee(io.TextIOBase):
    def __init__(self, *streams: io.TextIOBase) -> None:
        self.streams = streams

    def write(self, text: str) -> int:
        for stream in self.streams:
            stream.write(text)
        return len(text)

    def flush(self) -> None:
        for stream in self.streams:
            stream.flush()


def run(main: Callable[[], object], script_file: str) -> None:
    """Run a benchmark's ``main``; with ``--record`` among the arguments, record it."""
    if "--record" not in sys.argv[1:]:
        main()
        return
    sys.argv.remove("--record")
    script = Path(script_file).resolve()
    import numpy as np

    import ggstab

    buffer = io.StringIO()
    load_before = _load()
    started = datetime.now(UTC)
    t = time.perf_counter()
    with contextlib.redirect_stdout(_Tee(sys.stdout, buffer)):  # type: ignore[arg-type]
        main()
    wall = time.perf_counter() - t
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    given = " ".join(sys.argv[1:])
    arguments = f"{given} (not the defaults)" if given else "(defaults)"
    header = [
        HEADER,
        f"script: {script.name}",
        f"script sha256: {digest(script)}",
        f"arguments: {arguments}",
        f"date: {started:%Y-%m-%d %H:%M} UTC",
        f"machine: {_cpu()}, {cpus} CPUs available, {platform.system()} {platform.machine()}",
        f"software: Python {platform.python_version()}, numpy {np.__version__}, "
        f"ggstab {ggstab.__version__}",
        f"load average (1, 5, 15 min): {load_before} before, {_load()} after",
        f"wall time: {wall:.0f} s",
    ]
    out = recording_path(script)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(header) + "\n\n" + buffer.getvalue(), encoding="utf-8")
    print(f"recorded in {out.relative_to(ROOT)}", file=sys.stderr)
