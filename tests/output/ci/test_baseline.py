"""--baseline and --max-margin-drop: check body by body, sweeps by fraction and crossings."""

from __future__ import annotations

import csv
import io
import json
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from helpers import PITCH_UNSTABLE, PSIAKI, cli, write

from ggstab.exitcodes import ExitStatus


def body(name: str, moments: str) -> str:
    return f'[spacecraft]\nname = "{name}"\ninertia_kg_m2 = [{moments}]\n'


# Psiaki's body (margin 0.1396) and two nearby designs.
PSIAKI_BODY = "95.0, 110.0, 20.0"
SLIGHTLY_WORSE = "95.0, 110.2, 20.0"  # margin 0.1340: a drop of 0.0056
MUCH_WORSE = "95.0, 111.0, 20.0"  # margin 0.1116: a drop of 0.0279


def baseline_of(capsys: pytest.CaptureFixture[str], tmp_path: Path, *files: Path) -> Path:
    r = cli(capsys, "check", "-f", "json", *files)
    path = tmp_path / "baseline.json"
    path.write_text(r.out, encoding="utf-8")
    return path


def compared(capsys: pytest.CaptureFixture[str], *args: str | Path) -> tuple[int, dict]:
    r = cli(capsys, "check", "-f", "json", *args)
    return r.code, json.loads(r.out)


def test_margin_drop_within_and_beyond(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    f = write(tmp_path, "sat.toml", body("sat", PSIAKI_BODY))
    base = baseline_of(capsys, tmp_path, f)
    code, doc = compared(capsys, f, "--baseline", base, "--max-margin-drop", "0.01")
    assert code == ExitStatus.OK
    assert doc["results"][0]["baseline"]["status"] == "unchanged"
    assert doc["baseline"] == {
        "file": str(base),
        "max_margin_drop": 0.01,
        "vanished": [],
        "failed": False,
    }

    write(tmp_path, "sat.toml", body("sat", SLIGHTLY_WORSE))
    code, doc = compared(capsys, f, "--baseline", base, "--max-margin-drop", "0.01")
    b = doc["results"][0]["baseline"]
    assert code == ExitStatus.OK and b["status"] == "changed" and b["failures"] == []
    assert -0.01 < b["margin"]["change"] < 0
    assert b["margin"]["from"] == pytest.approx(0.1395605489183975)
    assert any(fr["changed"] for fr in b["frequencies"])

    write(tmp_path, "sat.toml", body("sat", MUCH_WORSE))
    code, doc = compared(capsys, f, "--baseline", base, "--max-margin-drop", "0.01")
    b = doc["results"][0]["baseline"]
    assert code == ExitStatus.UNSTABLE and doc["baseline"]["failed"] is True
    [failure] = b["failures"]
    assert "sat" in failure and "0.1396" in failure and "0.1116" in failure
    assert "-0.0279" in failure and "0.01" in failure
    # without --max-margin-drop: reported, not failed
    code, doc = compared(capsys, f, "--baseline", base)
    assert code == ExitStatus.OK and doc["results"][0]["baseline"]["failures"] == []
    # the drop is exactly at the limit: allowed
    drop = -doc["results"][0]["baseline"]["margin"]["change"]
    code, _ = compared(capsys, f, "--baseline", base, "--max-margin-drop", repr(drop))
    assert code == ExitStatus.OK


def test_verdict_worsening_fails(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    f = write(tmp_path, "sat.toml", body("sat", PSIAKI_BODY))
    base = baseline_of(capsys, tmp_path, f)
    write(tmp_path, "sat.toml", body("sat", "150.0, 99.0, 102.0"))  # DeBra-Delp: gyroscopic
    code, doc = compared(capsys, f, "--baseline", base, "--max-margin-drop", "1")
    b = doc["results"][0]["baseline"]
    assert code == ExitStatus.UNSTABLE and b["verdict"] == {
        "from": "stable",
        "to": "stable (gyroscopic only)",
        "worse": True,
    }
    assert "verdict got worse: stable -> stable (gyroscopic only)" in b["failures"][0]
    # the other way round is an improvement, never a failure
    base2 = baseline_of(capsys, tmp_path, f)
    write(tmp_path, "sat.toml", body("sat", PSIAKI_BODY))
    code, doc = compared(capsys, f, "--baseline", base2, "--max-margin-drop", "0")
    assert code == ExitStatus.OK and doc["results"][0]["baseline"]["verdict"]["worse"] is False


def test_renamed_moved_new_and_vanished_bodies(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    a = write(tmp_path, "a.toml", body("alpha", PSIAKI_BODY))
    b = write(tmp_path, "b.toml", body("beta", PSIAKI_BODY))
    c = write(tmp_path, "c.toml", body("gamma", PSIAKI_BODY))
    base = baseline_of(capsys, tmp_path, a, b, c)
    write(tmp_path, "a.toml", body("alpha-2", PSIAKI_BODY))  # renamed in place
    (tmp_path / "moved").mkdir()
    moved = write(tmp_path, "moved/beta.toml", body("beta", PSIAKI_BODY))  # moved, same name
    new = write(tmp_path, "d.toml", body("delta", PSIAKI_BODY))
    code, doc = compared(capsys, a, moved, new, "--baseline", base, "--max-margin-drop", "0")
    assert code == ExitStatus.OK
    ra, rb, rd = (r["baseline"] for r in doc["results"])
    assert (ra["matched_by"], ra["name"], ra["status"]) == ("source", "alpha", "changed")
    assert (rb["matched_by"], rb["source"]) == ("name", str(b))
    assert rd["status"] == "new" and rd["source"] is None
    assert doc["baseline"]["vanished"] == [{"source": str(c), "name": "gamma"}]
    # every format says so
    md = cli(capsys, "check", "-f", "markdown", a, moved, new, "--baseline", base).out
    assert "vanished" in md and "new" in md and "was " in md
    table = cli(capsys, "check", a, moved, new, "--baseline", base).out
    assert "gamma" in table and "vanished" in table and "new" in table
    rows = list(
        csv.DictReader(
            io.StringIO(cli(capsys, "check", "-f", "csv", a, moved, new, "--baseline", base).out)
        )
    )
    assert [r["baseline_status"] for r in rows] == ["changed", "changed", "new", "vanished"]
    gh = cli(capsys, "check", "-f", "github", a, moved, new, "--baseline", base).out
    assert gh.count("::notice") == 4 and "vanished" in gh


def test_baseline_with_errors_in_it(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    f = write(tmp_path, "sat.toml", "[spacecraft]\ninertia_kg_m2 = [1.0, 2.0]\n")
    u = write(tmp_path, "u.toml", PITCH_UNSTABLE)
    base = baseline_of(capsys, tmp_path, f, u)
    write(tmp_path, "sat.toml", body("sat", PSIAKI_BODY))  # fixed
    code, doc = compared(capsys, f, u, "--baseline", base, "--max-margin-drop", "0")
    assert code == ExitStatus.UNSTABLE  # u is still unstable; the fixed file is no failure
    fixed, still = (r["baseline"] for r in doc["results"])
    assert fixed["verdict"] == {"from": "error", "to": "stable", "worse": False}
    assert fixed["margin"]["change"] is None and fixed["failures"] == []
    assert still["status"] == "unchanged" and still["failures"] == []
    # and a body that breaks: its error is the worse verdict
    base = baseline_of(capsys, tmp_path, f)
    write(tmp_path, "sat.toml", "[spacecraft]\n")
    code, doc = compared(capsys, f, "--baseline", base, "--max-margin-drop", "0")
    assert code == ExitStatus.USAGE
    assert doc["results"][0]["baseline"]["verdict"]["to"] == "error"


def test_junit_failure_for_a_worse_baseline(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    f = write(tmp_path, "sat.toml", body("sat", PSIAKI_BODY))
    base = baseline_of(capsys, tmp_path, f)
    write(tmp_path, "sat.toml", body("sat", MUCH_WORSE))
    junit = tmp_path / "j.xml"
    r = cli(capsys, "check", f, "--baseline", base, "--max-margin-drop", "0.01", "--junit", junit)
    assert r.code == ExitStatus.UNSTABLE and "FAILED" in r.out
    failure = ET.parse(junit).getroot().find(".//failure")
    assert failure is not None and failure.get("type") == "baseline"
    assert "margin fell" in (failure.get("message") or "")
    gh = cli(capsys, "check", "-f", "github", f, "--baseline", base, "--max-margin-drop", "0.01")
    assert gh.out.startswith("::error file=") and "line=3" in gh.out and "margin fell" in gh.out


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"{not json", "not a JSON document"),
        (b"[1, 2]", "not a ggstab document"),
        (b'{"schema": "ggstab.check/2", "results": []}', "another ggstab schema version"),
        (b'{"schema": "ggstab.sweep/1"}', "is the output of ggstab sweep"),
        (b'{"schema": "other/1"}', "not a ggstab schema"),
        (
            b'{"schema": "ggstab.check/1", "results": [{"source": "a", "margin": NaN}]}',
            "NaN is not JSON",
        ),
        (
            b'{"schema": "ggstab.check/1", "results": [{"source": "a", "margin": "0.1"}]}',
            "results[0].margin: expected a number or null, got a string",
        ),
        (b'{"schema": "ggstab.check/1", "results": {}}', "results: expected an array"),
        (
            b'{"schema": "ggstab.check/1", "results": [{"source": "a", "error": null}]}',
            "results[0].stable: expected true or false in a result without an error",
        ),
        (b"\xff\xfe", "not UTF-8"),
        # json keeps the last of two equal keys silently: which was meant is unknown.
        (
            b'{"schema": "ggstab.check/1", "results": [], "results": [{"source": "a"}]}',
            "results: the key appears twice in one JSON object",
        ),
        (
            b'{"schema": "ggstab.check/1", "results": [{"source": "a", "margin": 0.1, '
            b'"stable": true, "margin": -5}]}',
            "margin: the key appears twice in one JSON object",
        ),
    ],
)
def test_bad_baselines_are_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, content: bytes, message: str
) -> None:
    base = tmp_path / "base.json"
    base.write_bytes(content)
    f = write(tmp_path, "p.toml", PSIAKI)
    r = cli(capsys, "check", f, "--baseline", base)
    assert r.code == ExitStatus.USAGE
    assert str(base) in r.err and message in r.err and "Traceback" not in r.err
    assert r.out == ""  # refused before anything is checked


def test_huge_missing_and_fifo_baselines(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from ggstab.config import baseline, read

    f = write(tmp_path, "p.toml", PSIAKI)
    big = tmp_path / "big.json"
    big.write_bytes(b" " * 2000)
    monkeypatch.setattr(baseline, "MAX_BASELINE_BYTES", 1000)
    r = cli(capsys, "check", f, "--baseline", big)
    assert r.code == ExitStatus.USAGE and "baseline files are limited to 1000 bytes" in r.err
    r = cli(capsys, "check", f, "--baseline", tmp_path / "none.json")
    assert r.code == ExitStatus.USAGE and "no such file" in r.err
    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)
    monkeypatch.setattr(read, "FIFO_WRITER_WAIT_S", 0.05)
    r = cli(capsys, "check", f, "--baseline", fifo)
    assert r.code == ExitStatus.USAGE and "FIFO" in r.err


def test_usage(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    f = write(tmp_path, "p.toml", PSIAKI)
    r = cli(capsys, "check", f, "--max-margin-drop", "0.1")
    assert r.code == ExitStatus.USAGE and "--baseline" in r.err
    base = baseline_of(capsys, tmp_path, f)
    r = cli(capsys, "check", f, "--baseline", base, "-o", base)
    assert r.code == ExitStatus.USAGE and "input" in r.err  # never overwrite the baseline


# --- sweeps ----------------------------------------------------------------------------

# A grid over the pitch moment of Psiaki's body: Lagrange from I2 = 95 kg m^2 up.
SPEC = """\
[sweep]
name = "pitch moment"

[base.spacecraft]
inertia_kg_m2 = [95.0, 110.0, 20.0]

[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[1]"
range = {{ start = {start}, stop = 114.0, num = 30 }}
"""
MONTE_CARLO = """\
[sweep]
name = "pitch moment, Monte Carlo"
mode = "monte-carlo"
samples = 200
seed = 1

[base.spacecraft]
inertia_kg_m2 = [95.0, 110.0, 20.0]

[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[1]"
distribution = "uniform"
low = {low}
high = 114.0
"""


def sweep_json(
    capsys: pytest.CaptureFixture[str], spec: Path, *args: str | Path
) -> tuple[int, dict]:
    r = cli(capsys, "sweep", spec, "-q", "-f", "json", *args)
    return r.code, json.loads(r.out)


def test_sweep_baseline(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    spec = write(tmp_path, "spec.toml", SPEC.format(start=100.0))
    code, first = sweep_json(capsys, spec)
    assert code == ExitStatus.OK and first["crossings"] == []  # stable all along
    base = write(tmp_path, "base.json", json.dumps(first))
    code, same = sweep_json(capsys, spec, "--baseline", base, "--max-margin-drop", "0")
    b = same["baseline"]
    assert code == ExitStatus.OK and b["failures"] == [] and b["stable_fraction"]["change"] == 0.0
    # a wider range reaches unstable lengths: the fraction falls and a crossing appears
    write(tmp_path, "spec.toml", SPEC.format(start=80.0))
    code, now = sweep_json(capsys, spec, "--baseline", base, "--max-margin-drop", "0.01")
    b = now["baseline"]
    assert code == ExitStatus.UNSTABLE
    assert b["stable_fraction"]["from"] == 1.0 and b["stable_fraction"]["to"] < 1.0
    assert [c["status"] for c in b["crossings"]] == ["new"] * len(now["crossings"])
    text = "\n".join(b["failures"])
    assert "stable fraction fell from 1 to" in text and "a new crossing" in text
    assert "worst-case margin fell" in text
    # within a generous limit only the crossing fails
    code, now = sweep_json(capsys, spec, "--baseline", base, "--max-margin-drop", "1")
    assert code == ExitStatus.UNSTABLE and all(
        "crossing" in f for f in now["baseline"]["failures"]
    )
    # the other formats
    r = cli(capsys, "sweep", spec, "-q", "-f", "markdown", "--baseline", base)
    assert r.code == ExitStatus.OK and "Since the baseline" in r.out
    r = cli(
        capsys,
        "sweep",
        spec,
        "-q",
        "-f",
        "github",
        "--baseline",
        base,
        "--max-margin-drop",
        "0.01",
    )
    assert r.code == ExitStatus.UNSTABLE and r.out.count("::error") == len(b["failures"])
    assert all("line=1," in line for line in r.out.splitlines())  # the [sweep] table
    junit = tmp_path / "j.xml"
    cli(
        capsys,
        "sweep",
        spec,
        "-q",
        "--baseline",
        base,
        "--max-margin-drop",
        "0.01",
        "--junit",
        junit,
    )
    cases = ET.parse(junit).getroot().findall(".//testcase")
    assert len(cases) == 2 and cases[1].find("failure") is not None
    r = cli(capsys, "sweep", spec, "-q", "--baseline", base)
    assert r.code == ExitStatus.OK and "stable fraction: 1 ->" in r.out


def test_sweep_monte_carlo_interval(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    spec = write(tmp_path, "mc.toml", MONTE_CARLO.format(low=100.0))
    _, first = sweep_json(capsys, spec)
    base = write(tmp_path, "base.json", json.dumps(first))
    write(tmp_path, "mc.toml", MONTE_CARLO.format(low=80.0))
    code, now = sweep_json(capsys, spec, "--baseline", base, "--max-margin-drop", "0.01")
    b = now["baseline"]
    assert code == ExitStatus.UNSTABLE
    low = b["stable_fraction_ci95_lower"]
    assert low["from"] == first["stable_fraction_ci95"][0] and low["change"] < -0.01
    assert any("lower end of the stable fraction's 95 % interval" in f for f in b["failures"])


def test_sweep_refuses_a_check_baseline(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    spec = write(tmp_path, "spec.toml", SPEC.format(start=100.0))
    check = write(tmp_path, "check.json", cli(capsys, "check", "-f", "json", spec).out)
    r = cli(capsys, "sweep", spec, "-q", "--baseline", check)
    assert r.code == ExitStatus.USAGE and "is the output of ggstab check" in r.err
    r = cli(capsys, "sweep", spec, "-q", "--max-margin-drop", "0.1")
    assert r.code == ExitStatus.USAGE and "--baseline" in r.err


def test_matching_is_by_source_then_name_in_order() -> None:
    from ggstab.config.baseline import Baseline
    from ggstab.output.ci.compare import compare_check

    def rec(source: str, name: str | None, margin: float) -> dict[str, object]:
        return {
            "source": source,
            "name": name,
            "error": None,
            "stable": True,
            "margin": margin,
            "modes": [],
        }

    old = [rec("a", "x", 0.3), rec("a", "x", 0.2), rec("b", "y", 0.1), rec("c", None, 0.1)]
    new = [rec("a", "x", 0.3), rec("moved", "y", 0.1), rec("a", "x", 0.2), rec("d", None, 0.1)]
    c = compare_check(Baseline("base.json", "ggstab.check/1", old), new, 0.0)
    got = [(r["baseline"]["matched_by"], r["baseline"]["status"]) for r in c.records]
    assert got == [
        ("source", "unchanged"),
        ("name", "changed"),
        ("source", "unchanged"),
        (None, "new"),
    ]
    assert [v["source"] for v in c.vanished] == ["c"]
    assert c.failures == []


def test_sweep_baseline_needs_a_stable_fraction(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    spec = write(tmp_path, "spec.toml", SPEC.format(start=100.0))
    base = tmp_path / "b.json"
    base.write_text('{"schema": "ggstab.sweep/1", "stable_fraction": null}', encoding="utf-8")
    r = cli(capsys, "sweep", spec, "-q", "--baseline", base)
    assert r.code == ExitStatus.USAGE and "stable_fraction: expected a number, got null" in r.err
    base.write_text('{"schema": "ggstab.sweep/1", "stable_fraction": 1, "crossings": [1]}')
    r = cli(capsys, "sweep", spec, "-q", "--baseline", base)
    assert (
        r.code == ExitStatus.USAGE
        and "crossings[0]: expected an object with from, to and at" in r.err
    )


@pytest.mark.parametrize(
    ("document", "message"),
    [
        ('"stable_fraction": 2.0', "stable_fraction: expected a fraction from 0 to 1, got 2"),
        ('"stable_fraction": -1e-9', "stable_fraction: expected a fraction from 0 to 1, got -1e"),
        ('"stable_fraction": 0.5, "stable_fraction_ci95": [0.2, 1.5]',
         "stable_fraction_ci95[1]: expected a fraction from 0 to 1, got 1.5"),
        ('"stable_fraction": 0.5, "stable_fraction_ci95": [0.7, 0.3]',
         "stable_fraction_ci95: expected LOW <= HIGH, got 0.7, 0.3"),
        ('"stable_fraction": 0.5, "cases": 2.5', "cases: expected a whole number >= 0, got 2.5"),
        ('"stable_fraction": 0.5, "stable_fraction": 0.9',
         "stable_fraction: the key appears twice in one JSON object"),
    ],
)  # fmt: skip
def test_sweep_baseline_values_out_of_range_are_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, document: str, message: str
) -> None:
    spec = write(tmp_path, "spec.toml", SPEC.format(start=100.0))
    base = tmp_path / "b.json"
    base.write_text(f'{{"schema": "ggstab.sweep/1", {document}}}', encoding="utf-8")
    r = cli(capsys, "sweep", spec, "-q", "--baseline", base)
    assert r.code == ExitStatus.USAGE and r.out == ""
    assert r.err.replace("\n", " ").startswith(f"error: {base}: {message}"), r.err


def test_a_file_given_twice_in_the_baseline_has_not_vanished(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    a = write(tmp_path, "a.toml", body("alpha", PSIAKI_BODY))
    base = baseline_of(capsys, tmp_path, a, a)
    code, doc = compared(capsys, a, "--baseline", base, "--max-margin-drop", "0")
    assert code == ExitStatus.OK
    assert doc["results"][0]["baseline"]["status"] == "unchanged"
    assert doc["baseline"]["vanished"] == []


def test_sweep_github_annotates_a_moved_crossing_as_the_table_reports_it(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # The roll moment grows: the pitch moment where the body leaves the Lagrange region
    # (I2 = I1) moves with it, and -f github says so (it annotated only failures, so a
    # moved crossing left no trace in a pull request).
    spec = write(tmp_path, "spec.toml", SPEC.format(start=80.0))
    _, first = sweep_json(capsys, spec)
    assert first["crossings"]
    base = write(tmp_path, "base.json", json.dumps(first))
    write(tmp_path, "spec.toml", SPEC.format(start=80.0).replace("[95.0,", "[97.0,"))
    _, now = sweep_json(capsys, spec, "--baseline", base)
    assert [c["status"] for c in now["baseline"]["crossings"]] == ["moved"] * len(
        first["crossings"]
    )
    from ggstab.output.ci.compare import sweep_lines

    moved = [line for line in sweep_lines(now) if " moved: " in line]  # the table's lines
    assert moved
    table = cli(capsys, "sweep", spec, "-q", "--baseline", base)
    assert all(" ".join(line.split()) in " ".join(table.out.split()) for line in moved)
    r = cli(capsys, "sweep", spec, "-q", "-f", "github", "--baseline", base)
    assert r.code == ExitStatus.OK
    notices = [line for line in r.out.splitlines() if line.startswith("::notice")]
    assert len(notices) == len(moved)
    for text, notice in zip(moved, notices, strict=True):
        assert "crossing moved since the baseline" in notice
        assert notice.endswith("since the baseline: " + text)


# A wheel sweep of a damped body: one crossing.
WHEEL_SWEEP = """
[sweep]
name = "wheel"
mode = "grid"
base = "base.toml"

[[sweep.parameters]]
path = "wheel.momentum_N_m_s"
range = { start = 0.0, stop = 0.2, num = 9 }
"""


DAMPED = """
[spacecraft]
inertia_kg_m2 = [150.0, 99.0, 102.0]

[orbit]
altitude_km = 800.0

[[damper]]
kind = "ring"
axis = "b3"
inertia_kg_m2 = 5.0
damping_N_m_s = 0.005
"""


@pytest.mark.parametrize("value", [10**400, "inf"], ids=["huge-int", "inf"])
def test_a_check_baseline_number_beyond_a_float_is_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, value: object
) -> None:
    f = write(tmp_path, "sat.toml", PSIAKI)
    doc = json.loads(cli(capsys, "check", "-f", "json", f).out)
    doc["results"][0]["margin"] = 10**400 if value == 10**400 else 1e999
    base = tmp_path / "base.json"
    base.write_text(json.dumps(doc).replace("Infinity", "1e999"), encoding="utf-8")
    r = cli(capsys, "check", f, "--baseline", base, "--max-margin-drop", "0.01")
    assert r.code == ExitStatus.USAGE
    assert "results[0].margin" in r.err and "base.json" in r.err


@pytest.mark.parametrize(
    "at", ["abc", [1.0], 10**400, True], ids=["text", "array", "huge-int", "bool"]
)
def test_a_sweep_baseline_crossing_value_that_is_no_number_is_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, at: object
) -> None:
    write(tmp_path, "base.toml", DAMPED)
    spec = write(tmp_path, "spec.toml", WHEEL_SWEEP)
    summary = tmp_path / "summary.json"
    cli(capsys, "sweep", spec, "-q", "--summary", summary)
    doc = json.loads(summary.read_text(encoding="utf-8"))
    assert doc["crossings"]
    doc["crossings"][0]["at"] = {"wheel.momentum_N_m_s": at}
    base = tmp_path / "old.json"
    base.write_text(json.dumps(doc), encoding="utf-8")
    for fmt in ("github", "json", "markdown"):
        r = cli(capsys, "sweep", spec, "-q", "-f", fmt, "--baseline", base)
        assert r.code == ExitStatus.USAGE, (fmt, r.err)
        assert "crossings[0].at.wheel.momentum_N_m_s" in r.err and "old.json" in r.err


def test_a_sweep_baseline_fraction_beyond_a_float_is_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    write(tmp_path, "base.toml", DAMPED)
    spec = write(tmp_path, "spec.toml", WHEEL_SWEEP)
    summary = tmp_path / "summary.json"
    cli(capsys, "sweep", spec, "-q", "--summary", summary)
    doc = json.loads(summary.read_text(encoding="utf-8"))
    doc["stable_fraction"] = 10**400
    base = tmp_path / "old.json"
    base.write_text(json.dumps(doc), encoding="utf-8")
    r = cli(capsys, "sweep", spec, "-q", "--baseline", base)
    assert r.code == ExitStatus.USAGE and "stable_fraction" in r.err


def test_a_crossing_along_another_parameter_is_not_the_same_crossing(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    write(tmp_path, "base.toml", DAMPED)
    spec = write(tmp_path, "spec.toml", WHEEL_SWEEP)
    summary = tmp_path / "summary.json"
    cli(capsys, "sweep", spec, "-q", "--summary", summary)
    doc = json.loads(summary.read_text(encoding="utf-8"))
    [crossing] = doc["crossings"]
    crossing["at"] = {"orbit.altitude_km": 500.0}  # the baseline swept something else
    base = tmp_path / "old.json"
    base.write_text(json.dumps(doc), encoding="utf-8")
    r = cli(capsys, "sweep", spec, "-q", "-f", "json", "--baseline", base)
    statuses = [c["status"] for c in json.loads(r.out)["baseline"]["crossings"]]
    assert statuses == ["new", "vanished"]


def test_a_sweep_baseline_of_the_earlier_schema_is_still_compared(tmp_path: Path) -> None:
    # ggstab.sweep/2 changed only the simulated motion's keys: a /1 baseline's linear
    # counts, fraction, crossings and margins read the same, so it is not refused.
    from ggstab.config.baseline import COMPARABLE, SWEEP_SCHEMA, read_baseline
    from ggstab.errors import ConfigError

    assert COMPARABLE[SWEEP_SCHEMA] == ("ggstab.sweep/1",)
    current = tmp_path / "now.json"
    current.write_text(f'{{"schema": "{SWEEP_SCHEMA}", "stable_fraction": 1}}', "utf-8")
    earlier = tmp_path / "then.json"
    earlier.write_text('{"schema": "ggstab.sweep/1", "stable_fraction": 1}', "utf-8")
    then, now = (read_baseline(str(p), SWEEP_SCHEMA) for p in (earlier, current))
    assert [{**r, "schema": None} for r in then.records] == [
        {**r, "schema": None} for r in now.records
    ]
    older = tmp_path / "older.json"
    older.write_text('{"schema": "ggstab.sweep/0", "stable_fraction": 1}', "utf-8")
    with pytest.raises(ConfigError, match="another ggstab schema version"):
        read_baseline(str(older), SWEEP_SCHEMA)
