"""Sweeps of the pitch wheel and the ring dampers: paths, the damped verdict, simulation."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
import pytest
from helpers import REPO, cli, write

from ggstab.config.load import load_case
from ggstab.domain import SimulationSettings
from ggstab.errors import ConfigError
from ggstab.exitcodes import ExitStatus
from ggstab.output.io.rows import CsvRows
from ggstab.output.sweep.sweep_json import summary_record
from ggstab.simulate.run import simulate_cases
from ggstab.sweep.load import load_spec
from ggstab.sweep.run import run_sweep

DAMPED = (REPO / "configs" / "debra-delp-damped.toml").read_text(encoding="utf-8")
# The shipped body: I = (150, 99, 102) kg m^2 flown as given, at 800 km.
I1, I2, I3 = 150.0, 99.0, 102.0


def _spec(tmp_path: Path, parameters: str, extra: str = "", base: str = DAMPED) -> Path:
    write(tmp_path, "base.toml", base)
    return write(
        tmp_path,
        "spec.toml",
        f'[sweep]\nbase = "base.toml"\nmode = "grid"\n{parameters}\n{extra}',
    )


def _param(path: str, values: str) -> str:
    return f'[[sweep.parameters]]\npath = "{path}"\n{values}\n'


def _rows(spec: Path, chunk: int | None = None) -> str:
    buffer = io.StringIO()
    run_sweep(load_spec(spec), chunk_size=chunk, sink=CsvRows(buffer))
    return buffer.getvalue()


def _check(tmp_path: Path, text: str) -> dict[str, object]:
    from ggstab.assess.analysis import analyze
    from ggstab.output.check.records import analysis_record

    return analysis_record(analyze(load_case(str(write(tmp_path, "one.toml", text)))))


def test_the_crossing_of_a_wheel_sweep_is_where_the_yaw_stiffness_vanishes(
    tmp_path: Path,
) -> None:
    spec = _spec(
        tmp_path, _param("wheel.momentum_N_m_s", "range = { start = 0.0, stop = 0.5, num = 11 }")
    )
    loaded = load_spec(spec)
    omega = loaded.base.orbit.omega_rad_s  # type: ignore[union-attr]
    s = summary_record(run_sweep(loaded))
    assert s["crossings_of"] == "stability"
    # K33 = I2 − I1 + h/Ω passes through zero at h = (I1 − I2) Ω (K11 is positive there):
    # below, det K < 0 and a root is real and positive; above, K is positive definite.
    (crossing,) = s["crossings"]
    assert (crossing["from"], crossing["to"]) == ("unstable", "damping_robust")
    assert crossing["at"]["wheel.momentum_N_m_s"] == pytest.approx((I1 - I2) * omega, rel=1e-9)
    (interval,) = s["stable_intervals"]
    assert interval["stability"] == "damping_robust" and interval["to"] == 0.5
    assert s["worst_case"]["stability"] == "unstable"
    assert s["worst_case"]["growth_over_omega"] > 0.0


def test_each_row_gives_the_verdict_check_gives_the_same_config(tmp_path: Path) -> None:
    values = [0.0, 0.03, 0.06, 0.3]
    spec = _spec(tmp_path, _param("wheel.momentum_N_m_s", f"values = {values}"))
    rows = list(csv_rows(_rows(spec)))
    for h, row in zip(values, rows, strict=True):
        record = _check(tmp_path, DAMPED + f"\n[wheel]\nmomentum_N_m_s = {h!r}\n")
        assert (row["stable"] == "true") == record["stable"]
        assert (row["damping_robust"] == "true") == record["damping_robust"]
        assert row["stability"] == record["stability"]
        assert float(row["growth_over_omega"]) == pytest.approx(
            record["growth_over_omega"], rel=1e-9, abs=1e-12
        )


def test_a_swept_damping_reaches_the_verdict_and_zero_damping_is_the_rigid_one(
    tmp_path: Path,
) -> None:
    # By index: the path is the damper's name in the rows.
    spec = _spec(tmp_path, _param("damper[0].damping_N_m_s", "values = [0.0, 0.005]"))
    free, damped = csv_rows(_rows(spec))
    assert "damper.yaw-ring.damping_N_m_s" in free
    # c = 0: a free ring; the rigid DeBra–Delp body is stable, gyroscopically only.
    assert (free["stable"], free["stability"], free["growth_over_omega"]) == (
        "true",
        "gyroscopic",
        "0",
    )
    shipped = _check(tmp_path, DAMPED)
    assert damped["stable"] == "false"
    assert float(damped["growth_over_omega"]) == pytest.approx(
        shipped["growth_over_omega"], rel=1e-12
    )


@pytest.mark.slow
def test_rows_are_identical_for_any_chunk_size(tmp_path: Path) -> None:
    # 4 x 4 = 16 cases, on both sides of the wheel's threshold (h = 0.053 N m s) and with
    # an invalid ring (102 kg m^2): chunks of 1, and of 5 with a last chunk of one case.
    spec = _spec(
        tmp_path,
        _param("wheel.momentum_N_m_s", "range = { start = -0.2, stop = 0.3, num = 4 }")
        + _param("damper.yaw-ring.inertia_kg_m2", "values = [1.0, 5.0, 101.0, 102.0]"),
    )
    rows = _rows(spec)
    assert _rows(spec, chunk=1) == rows == _rows(spec, chunk=5)


@pytest.mark.slow
def test_invalid_variants_are_data_not_errors(tmp_path: Path) -> None:
    # A ring of 102 kg m^2 about b3 leaves the platform nothing of I3 = 102: not a body.
    spec = _spec(tmp_path, _param("damper.yaw-ring.inertia_kg_m2", "values = [101.0, 102.0]"))
    ok, heavy = csv_rows(_rows(spec))
    assert (ok["valid"], heavy["valid"]) == ("true", "false")
    assert (heavy["stable"], heavy["stability"], heavy["growth_over_omega"]) == (
        "false",
        "nonphysical",
        "",
    )
    # Monte Carlo may draw a negative damping: that case is invalid, the others are not.
    mc = _spec(
        tmp_path,
        '[[sweep.parameters]]\npath = "damper.yaw-ring.damping_N_m_s"\n'
        'distribution = "normal"\nmean = 0.001\nstd = 0.002\n',
    )
    text = mc.read_text(encoding="utf-8")
    # 40 draws (each a damped gyrostat's margin search, the sweep's dearest case): about
    # 12 negative and 28 not, each row's valid flag checked against its own draw.
    text = text.replace('mode = "grid"', 'mode = "monte-carlo"\nsamples = 40\nseed = 3')
    mc.write_text(text, encoding="utf-8")
    rows = list(csv_rows(_rows(mc)))
    negative = [float(r["damper.yaw-ring.damping_N_m_s"]) < 0.0 for r in rows]
    assert 0 < sum(negative) < len(rows)
    for r, neg in zip(rows, negative, strict=True):
        assert (r["valid"] == "false") == neg


@pytest.mark.parametrize(
    ("parameter", "base", "message"),
    [
        (_param("damper.yaw-ring.damping_N_m_s", "values = [-0.1, 0.1]"), DAMPED, ">= 0"),
        (_param("damper.yaw-ring.inertia_kg_m2", "values = [0.0, 1.0]"), DAMPED, "> 0"),
        (
            _param("wheel.momentum_N_m_s", "values = [0.0, 1.0]"),
            "[spacecraft]\ninertia_kg_m2 = [150.0, 99.0, 102.0]\n",
            "[orbit]",
        ),
        (_param("damper.no-such.damping_N_m_s", "values = [0.0]"), DAMPED, "did you mean"),
    ],
)
def test_bad_wheel_and_damper_parameters(
    tmp_path: Path, parameter: str, base: str, message: str
) -> None:
    with pytest.raises(ConfigError) as info:
        load_spec(_spec(tmp_path, parameter, base=base))
    assert any(message in i.message for i in info.value.issues), info.value.issues


@pytest.mark.slow
def test_a_simulated_wheel_sweep_agrees_with_simulate_of_the_same_config(
    tmp_path: Path,
) -> None:
    sim = "[simulation]\norbits = 30\nangles_deg = [2.0, 1.0, 2.0]\n"
    spec = _spec(tmp_path, _param("wheel.momentum_N_m_s", "values = [0.0, 0.2]"), sim)
    rows = list(csv_rows(_rows(spec)))
    settings = SimulationSettings(
        orbits=30.0,
        angles_rad=tuple(np.radians([2.0, 1.0, 2.0]).tolist()),  # type: ignore[arg-type]
    )
    for h, row in zip((0.0, 0.2), rows, strict=True):
        case = load_case(
            str(write(tmp_path, "one.toml", DAMPED + f"\n[wheel]\nmomentum_N_m_s = {h}\n"))
        )
        (alone,) = simulate_cases([case], settings)
        assert row["sim_motion"] == alone.motion
        assert row["sim_agrees_with_linear"] == str(alone.agrees_with_linear).lower()
        assert float(row["sim_max_cone_deg"]) == pytest.approx(
            alone.pointing.max_cone_deg, rel=1e-6
        )
    # Without the wheel the damped body diverges (linear theory: unstable): from 2° its
    # cone grows past 20° in 30 orbits, not yet out of its hemispheres, so it still
    # librates and disagrees with linear theory; with the wheel it stays within 3°.
    off, on = (float(r["sim_max_cone_deg"]) for r in rows)
    assert off > 20.0 > 3.0 > on
    assert [r["sim_agrees_with_linear"] for r in rows] == ["false", "true"]


def test_cli_sweep_of_the_damper_exits_1_when_unstable_cases_fail_a_requirement(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    spec = _spec(
        tmp_path,
        _param("wheel.momentum_N_m_s", "values = [0.0, 0.2]"),
        "[requirement]\nall_stable = true\n",
    )
    r = cli(capsys, "sweep", spec, "--format", "json")
    assert r.code == ExitStatus.UNSTABLE
    assert json.loads(r.out)["stable_cases"] == 1


def csv_rows(text: str) -> list[dict[str, str]]:
    import csv

    return list(csv.DictReader(io.StringIO(text)))


@pytest.mark.slow
def test_the_shipped_wheel_rescue_spec(capsys: pytest.CaptureFixture[str]) -> None:
    spec = REPO / "configs" / "sweeps" / "wheel-rescue.toml"
    r = cli(capsys, "sweep", spec, "--format", "json")
    assert r.code == ExitStatus.UNSTABLE  # its requirement: every case stable
    s = json.loads(r.out)
    assert s["stability_counts"] == {
        "unstable": 11,
        "gyroscopic": 0,
        "damping_robust": 30,
        "nonphysical": 0,
        "critical": 0,
    }
    assert s["counts"]["debra-delp"] == 41  # the rigid body's region, unchanged
    (crossing,) = s["crossings"]
    assert crossing["at"]["wheel.momentum_N_m_s"] == pytest.approx(0.0529446, rel=1e-6)
    md = cli(capsys, "sweep", spec, "--format", "markdown").out
    assert "| damped verdict | cases |" in md and "| damping_robust | 30 |" in md


def test_a_rigid_sweep_keeps_its_summary_keys(capsys: pytest.CaptureFixture[str]) -> None:
    s = json.loads(
        cli(capsys, "sweep", REPO / "configs/sweeps/boom-length.toml", "-f", "json").out
    )
    assert s["crossings_of"] == "region" and s["stability_counts"] is None
    assert all("region" in iv and "stability" not in iv for iv in s["stable_intervals"])
    assert "stability" not in s["worst_case"]


def test_a_baseline_of_a_damped_sweep_compares_the_damped_verdict(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    old = _spec(tmp_path, _param("wheel.momentum_N_m_s", "values = [0.1, 0.2]"))
    summary = tmp_path / "old.json"
    assert cli(capsys, "sweep", old, "-q", "--summary", summary).code == ExitStatus.OK
    new = _spec(tmp_path, _param("wheel.momentum_N_m_s", "values = [0.0, 0.2]"))
    r = cli(capsys, "sweep", new, "-f", "json", "--baseline", summary, "--max-margin-drop", "0.1")
    assert r.code == ExitStatus.UNSTABLE
    b = json.loads(r.out)["baseline"]
    assert b["stable_fraction"]["change"] == -0.5
    # The worst case is the fastest-growing one: its rigid margin is not compared.
    assert b["worst_margin"] == {"from": None, "to": None, "change": None}
    assert any("stable fraction fell" in f for f in b["failures"])


# A ring whose name is not a bare key: sweep paths name it as written.
NAMED_RING = """
[spacecraft]
inertia_kg_m2 = [150.0, 99.0, 102.0]

[orbit]
altitude_km = 800.0

[[damper]]
kind = "ring"
name = "{name}"
axis = "b3"
inertia_kg_m2 = 5.0
damping_N_m_s = 0.005
"""


NAMED_RING_SPEC = """
[sweep]
name = "s"
base = "base.toml"
mode = "zip"

[[sweep.parameters]]
path = "damper.{name}.damping_N_m_s"
values = [0.001, 0.01]
"""


@pytest.mark.parametrize("name", [" sp ", "yaw ring ", "a.b", "x[0]", "1st"])
def test_a_damper_is_swept_by_its_name_as_written(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, name: str
) -> None:
    write(tmp_path, "base.toml", NAMED_RING.format(name=name))
    spec = write(tmp_path, "spec.toml", NAMED_RING_SPEC.format(name=name))
    r = cli(capsys, "sweep", spec, "-q", "-f", "json")
    assert r.code == ExitStatus.OK, r.err
    assert json.loads(r.out)["parameters"][0]["path"] == f"damper.{name}.damping_N_m_s"


@pytest.mark.parametrize(
    ("path", "value"),
    [
        ("wheel.momentum_N_m_s", 1e31),
        ("wheel.momentum_N_m_s", -1e31),
        ("damper[0].damping_N_m_s", 1e31),
        ("damper[0].inertia_kg_m2", 1e-31),
    ],
)
def test_swept_values_check_refuses_are_invalid_cases(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, path: str, value: float
) -> None:
    # Beyond the config's limits the roots are numerical noise (a wheel of 1e31 N m s
    # was "unstable" at 1.2 Ω); check refuses such a config, a sweep marks the case.
    write(tmp_path, "base.toml", NAMED_RING.format(name="r"))
    spec = NAMED_RING_SPEC.replace("damper.{name}.damping_N_m_s", path).replace(
        "[0.001, 0.01]", f"[0.001, {value!r}]"
    )
    rows = tmp_path / "rows.csv"
    r = cli(capsys, "sweep", write(tmp_path, "spec.toml", spec), "-q", "-o", rows)
    assert r.code == ExitStatus.OK, r.err
    lines = rows.read_text(encoding="utf-8").splitlines()
    valid = lines[0].split(",").index("valid")
    assert [line.split(",")[valid] for line in lines[1:]] == ["true", "false"]
