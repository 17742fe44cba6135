"""A ring damped so hard it is locked to the body: refused where it would mislead."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import pytest
from helpers import REPO, cli, write

from ggstab.exitcodes import ExitStatus
from ggstab.output.io.rows import CsvRows
from ggstab.sweep.load import load_spec
from ggstab.sweep.run import run_sweep

DAMPED = (REPO / "configs" / "debra-delp-damped.toml").read_text(encoding="utf-8")
# 800 km: Ω = 1.0381e-3 rad/s; the yaw ring has J = 5 kg m², so c/(J Ω) = 1e6 at
# c = 5190 N m s (check's limit) and 100 at c = 0.519 N m s (simulate's).


def _with_damping(c: float) -> str:
    return DAMPED.replace("damping_N_m_s = 0.005", f"damping_N_m_s = {c!r}")


def test_check_refuses_a_locked_ring_and_says_how_much_is_allowed(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    r = cli(capsys, "check", write(tmp_path, "a.toml", _with_damping(1e20)))
    assert r.code == ExitStatus.USAGE
    assert "damper[0].damping_N_m_s" in r.err and "locked to the body" in r.err
    assert "5.19e+03 N m s here" in r.err
    # Just under the limit is a verdict (the ring relaxes 9.6e5 times faster than Ω).
    assert cli(capsys, "check", write(tmp_path, "b.toml", _with_damping(5000.0))).code in (
        ExitStatus.OK,
        ExitStatus.UNSTABLE,
    )


def test_a_sweep_marks_locked_rings_invalid(tmp_path: Path) -> None:
    write(tmp_path, "base.toml", DAMPED)
    spec = write(
        tmp_path,
        "s.toml",
        '[sweep]\nbase = "base.toml"\n[[sweep.parameters]]\n'
        'path = "damper.yaw-ring.damping_N_m_s"\nvalues = [0.005, 5000.0, 6000.0, 1e20]\n',
    )
    buffer = io.StringIO()
    run_sweep(load_spec(spec), sink=CsvRows(buffer))
    valid = [r["valid"] for r in csv.DictReader(io.StringIO(buffer.getvalue()))]
    assert valid == ["true", "true", "false", "false"]


def test_simulate_refuses_a_ring_stiff_for_the_integrator(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # c/(J Ω) = 3850: a verdict for check, but a stiff problem for an explicit integrator
    # (simulate takes up to 2000 Ω, the bound of its start rates too).
    path = write(tmp_path, "stiff.toml", _with_damping(20.0))
    r = cli(capsys, "simulate", path, "--orbits", "1")
    assert r.code == ExitStatus.USAGE and "'yaw-ring' relaxes at c/(J Ω) = 3.85e+03" in r.err
    assert cli(capsys, "check", path).code in (ExitStatus.OK, ExitStatus.UNSTABLE)
    # A simulated sweep leaves such cases unsimulated instead of running them for minutes.
    write(tmp_path, "base.toml", DAMPED)
    spec = write(
        tmp_path,
        "s.toml",
        '[sweep]\nbase = "base.toml"\n[[sweep.parameters]]\n'
        'path = "damper.yaw-ring.damping_N_m_s"\nvalues = [0.005, 20.0]\n'
        "[simulation]\norbits = 1\n",
    )
    buffer = io.StringIO()
    run_sweep(load_spec(spec), sink=CsvRows(buffer))
    rows = list(csv.DictReader(io.StringIO(buffer.getvalue())))
    assert [r["sim_motion"] != "" for r in rows] == [True, False]
