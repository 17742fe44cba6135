"""The simulation's gates of a sweep requirement: max_cone_deg, min_upright_fraction,
all_bounded with allow_yaw_free; their edges (equal passes) and their errors.

Each gate is judged on counts the rows show, so the tests read the rows and set the
threshold exactly at (and just beyond) what they hold.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import numpy as np
import pytest
from attitude_oracle import cosines
from helpers import PSIAKI, cli, write

from ggstab.errors import ConfigError
from ggstab.exitcodes import ExitStatus
from ggstab.numerics.proportion import wilson_interval
from ggstab.output.io.rows import CsvRows
from ggstab.output.sweep.sweep_json import summary_record
from ggstab.sweep.load import load_spec
from ggstab.sweep.run import run_sweep

SIM = "[simulation]\norbits = 2\nsamples_per_orbit = 20\n"


def _spec(tmp_path: Path, body: str) -> Path:
    write(tmp_path, "base.toml", PSIAKI)
    return write(tmp_path, "spec.toml", body)


def _zip(path: str, values: str, requirement: str, extra: str = "") -> str:
    return (
        f'[sweep]\nbase = "base.toml"\nmode = "zip"\n[[sweep.parameters]]\npath = "{path}"\n'
        f"values = {values}\n{extra}{SIM}[requirement]\n{requirement}\n"
    )


def _rows(path: Path) -> list[dict[str, str]]:
    buffer = io.StringIO()
    run_sweep(load_spec(path), None, CsvRows(buffer))
    return list(csv.DictReader(io.StringIO(buffer.getvalue())))


def _judged(capsys: pytest.CaptureFixture[str], path: Path) -> tuple[int, dict[str, object]]:
    r = cli(capsys, "sweep", path, "-f", "json")
    return r.code, json.loads(r.out)["requirement"]


def test_a_cone_exactly_at_max_cone_deg_passes(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    body = _zip("simulation.angles_deg[1]", "[1.0, 3.0]", "max_cone_deg = 180")
    cones = [float(r["sim_max_cone_deg"]) for r in _rows(_spec(tmp_path, body))]
    largest = max(cones)
    assert 3.0 < largest < 10.0  # 3° of pitch and 1° of roll: a cone of about 3.2°
    at = _spec(tmp_path, body.replace("max_cone_deg = 180", f"max_cone_deg = {largest!r}"))
    code, req = _judged(capsys, at)
    assert code == ExitStatus.OK and req["met"] is True and req["cone_met"] is True
    (gate,) = req["gates"]  # type: ignore[misc]
    assert gate["judged_value"] == largest and gate["cases_within"] == 2
    below = float(np.nextafter(largest, 0.0))
    code, req = _judged(capsys, _spec(tmp_path, body.replace("180", repr(below))))
    assert code == ExitStatus.UNSTABLE and req["met"] is False and req["cone_met"] is False
    text = cli(capsys, "sweep", _spec(tmp_path, body.replace("180", repr(below)))).out
    assert "not met: cone: 1 of 2 cases beyond" in text


def test_an_upright_fraction_exactly_at_the_minimum_passes(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # Three pitch starts near upright, one 178° off: it librates about the inverted
    # equilibrium (as stable as upright), held but not upright: 3 of 4 end upright.
    body = _zip(
        "simulation.angles_deg[1]", "[1.0, 2.0, 3.0, 178.0]", "min_upright_fraction = 0.75"
    )
    rows = _rows(_spec(tmp_path, body))
    assert [r["sim_upright"] for r in rows] == ["true", "true", "true", "false"]
    assert rows[3]["sim_motion"] == "librating"
    code, req = _judged(capsys, _spec(tmp_path, body))
    assert code == ExitStatus.OK and req["upright_met"] is True
    (gate,) = req["gates"]  # type: ignore[misc]
    assert (gate["judged_on"], gate["judged_value"]) == ("upright_fraction", 0.75)
    above = repr(float(np.nextafter(0.75, 1.0)))
    code, req = _judged(capsys, _spec(tmp_path, body.replace("0.75", above)))
    assert code == ExitStatus.UNSTABLE and req["upright_met"] is False


def test_a_monte_carlo_upright_fraction_is_judged_on_its_lower_wilson_bound(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    body = (
        '[sweep]\nbase = "base.toml"\nmode = "monte-carlo"\nsamples = 6\nseed = 3\n'
        '[[sweep.parameters]]\npath = "simulation.angles_deg[1]"\n'
        'distribution = "uniform"\nlow = 0.0\nhigh = 10.0\n'
        f"{SIM}[requirement]\nmin_upright_fraction = 0.6\n"
    )
    path = _spec(tmp_path, body)
    assert all(r["sim_upright"] == "true" for r in _rows(path))  # 6 of 6 upright ...
    code, req = _judged(capsys, path)
    (gate,) = req["gates"]  # type: ignore[misc]
    # ... but 6 cases only bound the fraction from below by 0.61: just enough.
    assert gate["judged_on"] == "upright_fraction_ci95_lower"
    assert gate["judged_value"] == pytest.approx(wilson_interval(6, 6)[0], abs=1e-15)
    assert code == ExitStatus.OK and 0.6 < gate["judged_value"] < 0.62  # type: ignore[operator]
    code, _ = _judged(capsys, _spec(tmp_path, body.replace("0.6\n", "0.65\n")))
    assert code == ExitStatus.UNSTABLE


def test_yaw_free_holds_the_attitude_unless_not_allowed(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # A spin of 0.2°/s (3.5 Ω) about the yaw axis: the yaw axis stays up (a cone of
    # about 25°) while the body turns about it: yaw-free.
    body = _zip("simulation.rates_deg_s[2]", "[0.2]", "all_bounded = true")
    (row,) = _rows(_spec(tmp_path, body))
    assert row["sim_motion"] == "yaw-free" and row["sim_upright"] == "true"
    code, req = _judged(capsys, _spec(tmp_path, body))
    assert code == ExitStatus.OK and req["bounded_met"] is True
    strict = _spec(
        tmp_path, body.replace("all_bounded = true", "all_bounded = true\nallow_yaw_free = false")
    )
    code, req = _judged(capsys, strict)
    assert code == ExitStatus.UNSTABLE and req["bounded_met"] is False
    assert req["description"] == "every case held (librating)"
    r = cli(capsys, "sweep", strict)
    assert "not met: held (librating): 0 of 1 case" in r.out


def test_gates_of_the_simulation_need_a_simulation_table(tmp_path: Path) -> None:
    body = (
        '[sweep]\nbase = "base.toml"\n[[sweep.parameters]]\n'
        'path = "spacecraft.inertia_kg_m2[0]"\nvalues = [95.0]\n'
        "[requirement]\nmax_cone_deg = 15\nmin_upright_fraction = 0.9\nallow_yaw_free = false\n"
    )
    with pytest.raises(ConfigError) as info:
        load_spec(_spec(tmp_path, body))
    assert [str(i) for i in info.value.issues] == [
        "requirement.max_cone_deg: max_cone_deg = 15 needs a [simulation] table: without one "
        "no case is simulated",
        "requirement.min_upright_fraction: min_upright_fraction = 0.9 needs a [simulation] "
        "table: without one no case is simulated",
        "requirement.allow_yaw_free: allow_yaw_free = false qualifies all_bounded, which is "
        "not set: add all_bounded = true (or remove allow_yaw_free)",
    ]


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("max_cone_deg", "-1.0", "expected a number >= 0 (deg), got -1.0"),
        ("max_cone_deg", "181.0", "expected a number <= 180 (deg), got 181.0"),
        ("min_upright_fraction", "1.5", "expected a number <= 1, got 1.5"),
    ],
)
def test_gate_values_out_of_range_are_refused(
    tmp_path: Path, key: str, value: str, message: str
) -> None:
    body = _zip("simulation.angles_deg[1]", "[1.0]", f"{key} = {value}")
    with pytest.raises(ConfigError) as info:
        load_spec(_spec(tmp_path, body))
    (issue,) = info.value.issues
    assert issue.key == f"requirement.{key}" and message in issue.message


@pytest.mark.slow
def test_monte_carlo_shares_against_an_independent_classification(tmp_path: Path) -> None:
    # Deployment errors of Psiaki's body (Ω = 0.001 rad/s exactly), all starts within
    # 45° of upright so that upright is the equilibrium nearest every start. Each case
    # is integrated again by the oracle (direction cosines, scipy) and classified from
    # its cosines: librating while C11, C22, C33 > 0 at every sample; yaw-free while
    # only C33 > 0 throughout; upright when C33 > 0 at the last sample.
    body = (
        '[sweep]\nbase = "base.toml"\nmode = "monte-carlo"\nsamples = 12\nseed = 7\n'
        '[[sweep.parameters]]\npath = "simulation.angles_deg[1]"\n'
        'distribution = "truncnormal"\nstd = 10.0\nlow = -30.0\nhigh = 30.0\n'
        '[[sweep.parameters]]\npath = "simulation.angles_deg[2]"\n'
        'distribution = "truncnormal"\nstd = 10.0\nlow = -30.0\nhigh = 30.0\n'
        '[[sweep.parameters]]\npath = "simulation.rates_deg_s[2]"\n'
        'distribution = "normal"\nstd = 0.1\n'
        f"{SIM}"
    )
    path = _spec(tmp_path, body)
    rows = _rows(path)
    record = summary_record(run_sweep(load_spec(path)))
    counts = {"librating": 0, "yaw-free": 0}
    upright = 0
    for r in rows:
        angles = (1.0, float(r["simulation.angles_deg[1]"]), float(r["simulation.angles_deg[2]"]))
        rate = np.radians(float(r["simulation.rates_deg_s[2]"])) / 1e-3  # over Ω
        c = cosines((95.0, 110.0, 20.0), angles, (0.0, 0.0, rate), 2.0, 20)
        low = np.array([c[0, 0].min(), c[1, 1].min(), c[2, 2].min()])
        assert np.all(np.abs(low) > 1e-6)  # no case sits on a hemisphere's edge
        motion = "librating" if np.all(low > 0) else "yaw-free" if low[2] > 0 else "other"
        if motion == "other":
            assert r["sim_motion"] in ("flipped", "tumbling")
        else:
            assert r["sim_motion"] == motion
            counts[motion] += 1
            upright += bool(c[2, 2, -1] > 0.0)
            cone = np.degrees(np.arccos(np.clip(c[2, 2], -1.0, 1.0))).max()
            assert float(r["sim_max_cone_deg"]) == pytest.approx(cone, abs=1e-6)
    assert counts["librating"] and counts["yaw-free"]  # both classes are in the test
    sim = record["simulation"]
    for name, k in counts.items():
        assert sim["motion"][name]["cases"] == k
        assert sim["motion"][name]["ci95"] == list(wilson_interval(k, 12))
    assert sim["upright"]["cases"] == upright


def test_ci_outputs_name_the_gate_not_met(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    body = _zip(
        "simulation.angles_deg[1]", "[1.0, 3.0]", "min_upright_fraction = 0.5\nmax_cone_deg = 2"
    )
    path = _spec(tmp_path, body)
    r = cli(capsys, "sweep", path, "-f", "github")
    assert r.code == ExitStatus.UNSTABLE
    # The annotation points at the key of the gate that failed, with its numbers.
    line = body.splitlines().index("max_cone_deg = 2") + 1
    assert f"line={line}," in r.out and "(max cone deg 3.16" in r.out
    junit = tmp_path / "j.xml"
    cli(capsys, "sweep", path, "--junit", junit)
    text = junit.read_text(encoding="utf-8")
    assert 'message="cone: 1 of 2 cases beyond 2° or not simulated (largest 3.16' in text


@pytest.mark.slow
def test_the_shipped_boom_deployment_summary_is_its_rows(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    from helpers import REPO

    rows_path, summary_path = tmp_path / "rows.csv", tmp_path / "summary.json"
    spec = REPO / "configs/sweeps/boom-deployment.toml"
    r = cli(capsys, "sweep", spec, "-o", rows_path, "--summary", summary_path)
    with rows_path.open(encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    record = json.loads(summary_path.read_text(encoding="utf-8"))
    sim, n = record["simulation"], len(rows)
    assert n == 200 and sim["simulated_cases"] == n  # every start is simulated
    for name, share in sim["motion"].items():
        k = sum(row["sim_motion"] == name for row in rows)
        assert (share["cases"], share["ci95"]) == (k, list(wilson_interval(k, n)))
    upright = sum(row["sim_upright"] == "true" for row in rows)
    assert sim["upright"]["cases"] == upright
    captured = [float(row["sim_capture_orbits"]) for row in rows if row["sim_capture_orbits"]]
    cap = sim["capture"]
    assert cap["captured_cases"] == len(captured) and max(captured) > 0.0  # some flipped
    assert cap["median_orbits"] == float(np.median(captured))
    assert cap["p90_orbits"] == float(np.percentile(captured, 90.0))
    # The gates, from the rows: the upright fraction's lower bound, every cone.
    req = record["requirement"]
    lower = wilson_interval(upright, n)[0]
    assert req["upright_met"] is (lower >= 0.9)
    within = sum(float(row["sim_max_cone_deg"]) <= 60.0 for row in rows)
    assert req["cone_met"] is (within == n)
    assert r.code == (ExitStatus.OK if req["met"] else ExitStatus.UNSTABLE)
