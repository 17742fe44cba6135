"""`ggstab check`: every format, every exit code, bad input among good input."""

from __future__ import annotations

import csv
import io
import json
import math
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from helpers import PITCH_UNSTABLE, PSIAKI, REPO, cli, write

from ggstab import __version__
from ggstab.exitcodes import ExitStatus

CONFIGS = REPO / "configs"
FIXED_KEYS = {
    "source",
    "name",
    "error",
    "principal_inertia_kg_m2",
    "k_R",
    "k_Y",
    "k_P",
    "stable",
    "region",
    "failure_modes",
    "roots_over_omega",
    "omega_rad_s",
}


def test_version_and_help(capsys: pytest.CaptureFixture[str]) -> None:
    r = cli(capsys, "--version")
    assert (r.code, r.out) == (ExitStatus.OK, f"ggstab {__version__}\n")
    r = cli(capsys, "--help")
    assert r.code == ExitStatus.OK
    assert "check" in r.out and "Exit codes" in r.out
    r = cli(capsys, "check", "--help")
    assert r.code == ExitStatus.OK and "--format" in r.out and "--junit" in r.out


def test_usage_errors_exit_2(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    f = write(tmp_path, "a.toml", PSIAKI)
    assert cli(capsys, "check", f, "--bogus").code == ExitStatus.USAGE
    assert cli(capsys, "check", f, "--format", "yaml").code == ExitStatus.USAGE
    assert cli(capsys, "frobnicate").code == ExitStatus.USAGE


def test_stable_table_report(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    r = cli(capsys, "check", write(tmp_path, "a.toml", PSIAKI))
    assert r.code == ExitStatus.OK
    for text in (
        "STABLE",
        "Lagrange",
        "Psiaki",
        "k_R",
        "+0.750000",
        "pitch",
        "roll-yaw-1",
        "All six axis assignments",
        "Fly as configured: b1 along-track, b2 orbit normal, b3 radial.",
        "1.430194",
        "104.72 min",
    ):
        assert text in r.out, text
    assert "Roll–yaw oscillatory modes (rigid body): energy (Krein) sign" in r.out
    assert "with the wheel" not in r.out  # Psiaki's body has none
    assert r.err == ""


def test_unstable_and_critical_exit_1(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    r = cli(capsys, "check", write(tmp_path, "p.toml", PITCH_UNSTABLE))
    assert r.code == ExitStatus.UNSTABLE
    assert "UNSTABLE" in r.out and "pitch diverges because I1 < I3" in r.out
    assert "Fly instead:" in r.out
    crit = write(tmp_path, "c.toml", "[spacecraft]\ninertia_kg_m2 = [100.0, 100.0, 40.0]\n")
    r = cli(capsys, "check", crit)
    assert r.code == ExitStatus.UNSTABLE
    assert "CRITICAL" in r.out and "b0 = 0" in r.out
    assert cli(capsys, "check", crit, "--exit-zero").code == ExitStatus.OK


def test_json_is_one_valid_document(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    good = write(tmp_path, "a.toml", PSIAKI)
    bad = write(tmp_path, "b.toml", "[spacecraft]\ninertia_kg_m2 = [1.0, -2.0, 2.0]\n")
    r = cli(capsys, "check", good, bad, "--format", "json")
    assert r.code == ExitStatus.USAGE
    doc = json.loads(r.out, parse_constant=lambda c: pytest.fail(f"invalid JSON constant {c}"))
    assert doc["schema"] == "ggstab.check/1"
    first, second = doc["results"]
    assert set(first) >= FIXED_KEYS and set(second) >= FIXED_KEYS
    assert first["error"] is None and first["stable"] is True and first["region"] == "lagrange"
    assert first["failure_modes"] == []
    assert len(first["roots_over_omega"]) == 6
    assert all(len(pair) == 2 for pair in first["roots_over_omega"])
    assert first["omega_rad_s"] == pytest.approx(1e-3, rel=1e-12)
    # Psiaki's published pitch eigenvalue [rad/s] (docs/theory.md, Conventions)
    assert first["roots_rad_s"][0][1] == pytest.approx(0.001430193883868, rel=1e-12)
    assert first["modes"][0]["period_s"] == pytest.approx(2 * math.pi / 0.001430193883868)
    assert first["recommended_orientation"]["orbit_normal"] == "b2"
    assert second["source"] == str(bad)
    assert second["error"].endswith("expected a number > 0 (kg m^2), got -2.0")
    assert second["error_details"] == [
        {
            "key": "spacecraft.inertia_kg_m2[1]",
            "message": "expected a number > 0 (kg m^2), got -2.0",
        }
    ]
    assert second["k_R"] is None and second["stable"] is None
    assert "error:" in r.err  # the human also sees it


def test_json_without_orbit_has_null_dimensional_values(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    r = cli(capsys, "check", write(tmp_path, "p.toml", PITCH_UNSTABLE), "-f", "json")
    rec = json.loads(r.out)["results"][0]
    assert rec["omega_rad_s"] is None and rec["roots_rad_s"] is None and rec["orbit"] is None
    assert rec["stable"] is False and rec["region"] == "unstable"
    assert rec["failure_modes"] == ["pitch"] and rec["region_detail"] == "unstable-pitch"
    assert rec["modes"][0]["period_s"] is None
    assert rec["modes"][0]["growth_rate_over_omega"] > 0
    assert rec["margin"] < 0


def test_every_shipped_config(capsys: pytest.CaptureFixture[str]) -> None:
    files = sorted(CONFIGS.glob("*.toml"))
    r = cli(capsys, "check", *files, "-f", "json")
    assert r.code == ExitStatus.UNSTABLE
    by_name = {Path(rec["source"]).stem: rec for rec in json.loads(r.out)["results"]}
    expected = {
        "psiaki": "lagrange",
        "full-tensor": "lagrange",
        "debra-delp": "debra-delp",
        "pitch-unstable": "unstable-pitch",
        "roll-yaw-divergent": "unstable-roll-yaw-divergent",
        "roll-yaw-oscillatory": "unstable-roll-yaw-oscillatory",
        "axisymmetric-critical": "critical",
        "shuttle": "unstable-pitch-roll-yaw-divergent",
    }
    assert {k: by_name[k]["region_detail"] for k in expected} == expected
    # The textbook Shuttle answer (docs/commands/check.md's example): cargo bay (b3) on the
    # orbit normal, wings (b2) along-track, nose (b1) radial.
    best = by_name["shuttle"]["recommended_orientation"]
    assert (best["along_track"], best["orbit_normal"], best["radial"]) == ("b2", "b3", "b1")
    assert any("Kelvin" in c for c in by_name["debra-delp"]["cautions"])
    assert any("from the body axes" in c for c in by_name["full-tensor"]["cautions"])
    boom = by_name["cubesat-boom"]
    assert boom["region"] == "lagrange" and boom["mass_kg"] == pytest.approx(8.7)
    # centre of mass: (0.2 * 0.55 + 0.5 * 1.05) / 8.7 along b3 [m]
    assert boom["center_of_mass_m"] == pytest.approx([0, 0, 0.635 / 8.7], abs=1e-15)


def test_csv_one_row_per_file(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    good = write(tmp_path, "a.toml", PSIAKI)
    missing = tmp_path / "nope.toml"
    r = cli(capsys, "check", good, missing, "--format", "csv")
    assert r.code == ExitStatus.USAGE
    rows = list(csv.DictReader(io.StringIO(r.out)))
    assert len(rows) == 2
    assert rows[0]["region"] == "lagrange" and rows[0]["stable"] == "true"
    assert float(rows[0]["k_R"]) == 0.75  # (110 - 95) / 20 exactly
    assert float(rows[0]["pitch_frequency_over_omega"]) == pytest.approx(1.430193883868)
    assert rows[0]["recommended_orbit_normal"] == "b2"
    assert rows[1]["source"] == str(missing) and rows[1]["error"].endswith("no such file")
    assert rows[1]["k_R"] == ""


def test_markdown_table(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    r = cli(
        capsys,
        "check",
        write(tmp_path, "a.toml", PSIAKI),
        write(tmp_path, "p.toml", PITCH_UNSTABLE),
        "-f",
        "markdown",
    )
    assert r.code == ExitStatus.UNSTABLE
    lines = r.out.splitlines()
    assert lines[0].startswith("| File | Spacecraft | Verdict |")
    assert len(lines) == 4
    assert "| stable | lagrange |" in lines[2]
    assert "| UNSTABLE | unstable-pitch |" in lines[3]


def test_junit(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "junit.xml"
    r = cli(
        capsys,
        "check",
        write(tmp_path, "a.toml", PSIAKI),
        write(tmp_path, "p.toml", PITCH_UNSTABLE),
        tmp_path / "missing.toml",
        "--junit",
        out,
        "-f",
        "json",
    )
    assert r.code == ExitStatus.USAGE
    root = ET.parse(out).getroot()
    suite = root.find("testsuite")
    assert suite is not None
    assert (suite.get("tests"), suite.get("failures"), suite.get("errors")) == ("3", "1", "1")
    cases = suite.findall("testcase")
    assert cases[0].find("failure") is None and cases[0].find("error") is None
    failure = cases[1].find("failure")
    assert failure is not None and failure.get("type") == "unstable"
    assert cases[2].find("error") is not None


def test_output_file_is_written_atomically(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "report.json"
    r = cli(capsys, "check", write(tmp_path, "a.toml", PSIAKI), "-f", "json", "-o", out)
    assert r.code == ExitStatus.OK and r.out == ""
    assert json.loads(out.read_text())["results"][0]["name"] == "Psiaki"
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []
    table = tmp_path / "report.txt"
    assert (
        cli(capsys, "check", write(tmp_path, "a.toml", PSIAKI), "-o", table).code == ExitStatus.OK
    )
    assert "STABLE" in table.read_text() and "\x1b[" not in table.read_text()


def test_unwritable_output_is_exit_2_without_traceback(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    r = cli(
        capsys,
        "check",
        write(tmp_path, "a.toml", PSIAKI),
        "-f",
        "json",
        "-o",
        tmp_path / "no" / "such" / "dir" / "x.json",
    )
    assert r.code == ExitStatus.USAGE
    assert "does not exist" in r.err and "Traceback" not in r.err


def test_internal_error_is_70_and_traceback_is_opt_in(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def boom(case: object, **settle: float) -> None:
        raise RuntimeError("simulated bug")

    monkeypatch.setattr("ggstab.assess.analysis.analyze", boom)
    f = write(tmp_path, "a.toml", PSIAKI)
    r = cli(capsys, "check", f)
    assert r.code == ExitStatus.INTERNAL
    assert "internal error: RuntimeError: simulated bug" in r.err and "Traceback" not in r.err
    assert "run with ggstab --traceback" in r.err
    # The flag is global, and accepted after the command too (where the hint's reader
    # is likely to put it).
    for args in (("--traceback", "check", f), ("check", f, "--traceback")):
        r = cli(capsys, *args)
        assert r.code == ExitStatus.INTERNAL and "Traceback" in r.err


def test_bad_config_never_prints_a_traceback(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    f = write(tmp_path, "bad.toml", "[spacecraft\n")
    r = cli(capsys, "check", f)
    assert r.code == ExitStatus.USAGE
    assert r.err.startswith(f"error: {f}: invalid TOML:") and "Traceback" not in r.err


def test_console_script_and_module_entry_points(tmp_path: Path) -> None:
    f = write(tmp_path, "a.toml", PSIAKI)
    for cmd in ([sys.executable, "-m", "ggstab"], [str(Path(sys.executable).parent / "ggstab")]):
        done = subprocess.run(
            [*cmd, "check", str(f), "-f", "json"], capture_output=True, text=True, check=False
        )
        assert done.returncode == ExitStatus.OK, done.stderr
        assert json.loads(done.stdout)["results"][0]["region"] == "lagrange"


# --- --brief: a line per file, the full report of each file that fails (the hook's) -----


def test_brief_prints_one_line_per_file_when_all_pass(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    a = write(tmp_path, "a.toml", PSIAKI)
    boom = CONFIGS / "cubesat-boom.toml"
    wheel = CONFIGS / "debra-delp-wheel.toml"
    r = cli(capsys, "check", "--brief", a, boom, wheel)
    assert r.code == ExitStatus.OK and r.err == ""
    assert r.out.splitlines() == [
        f"{a}: stable (lagrange), margin +0.1396",
        f"{boom}: stable (lagrange), margin +0.3739",
        # a yaw ring does not reach pitch: the line says it never settles
        f"{wheel}: stable (damping-robust, with the wheel and the damper), margin +0.1292"
        "; pitch never settles (undamped)",
    ]


def test_brief_gives_the_full_report_of_a_failing_file_only(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    good = write(tmp_path, "good.toml", PSIAKI)
    bad = write(tmp_path, "bad.toml", PITCH_UNSTABLE)
    full = cli(capsys, "check", bad).out
    r = cli(capsys, "check", "--brief", good, bad)
    assert r.code == ExitStatus.UNSTABLE
    lines = r.out.splitlines()
    assert lines[0] == f"{good}: stable (lagrange), margin +0.1396"
    assert lines[1].startswith(f"{bad}: UNSTABLE (unstable-pitch), margin -")
    assert r.out == "\n".join(lines[:2]) + "\n\n" + full  # bad.toml's report, as without it
    assert "Psiaki" not in r.out  # the passing file has its line only
    # A margin below --min-margin fails the file: its report is shown; exit 1 still.
    r = cli(capsys, "check", "--brief", good, "--min-margin", "0.2")
    assert r.code == ExitStatus.UNSTABLE
    assert r.out.splitlines()[0] == f"{good}: MARGIN BELOW 0.2 (lagrange), margin +0.1396"
    assert "Psiaki" in r.out and "FAILED:" in r.out


def test_brief_keeps_the_exit_codes_and_error_messages(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    good = write(tmp_path, "good.toml", PSIAKI)
    broken = write(tmp_path, "broken.toml", "[spacecraft\n")
    r = cli(capsys, "check", "--brief", good, broken)
    assert r.code == ExitStatus.USAGE
    assert r.out.splitlines() == [f"{good}: stable (lagrange), margin +0.1396", f"{broken}: ERROR"]
    assert r.err.startswith(f"error: {broken}: invalid TOML:")
    bad = write(tmp_path, "bad.toml", PITCH_UNSTABLE)
    assert cli(capsys, "check", "--brief", "--exit-zero", bad).code == ExitStatus.OK
    r = cli(capsys, "check", "--brief", "-f", "json", good)
    assert r.code == ExitStatus.USAGE and "--brief" in r.err and r.out == ""


def test_brief_prints_file_names_as_data(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    markup = write(tmp_path, "[bold red]x :smile:.toml", PSIAKI)
    broken = write(tmp_path, "a\nb\x1b[2J.toml", PITCH_UNSTABLE)
    r = cli(capsys, "check", "--brief", markup, broken)
    assert r.code == ExitStatus.UNSTABLE
    lines = r.out.splitlines()
    assert lines[0] == f"{markup}: stable (lagrange), margin +0.1396"
    escaped = str(broken).replace("\n", "\\n").replace("\x1b", "\\x1b")
    assert lines[1].startswith(f"{escaped}: UNSTABLE (unstable-pitch), margin -")
    assert "\x1b" not in r.out
    # The failing file's report follows, under its heading (cut to the 80 columns).
    assert lines[2] == "" and lines[3].startswith("pitchy — ")
    assert "UNSTABLE  unstable: pitch" in lines[4]


def test_the_required_margin_is_shown_as_given(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # Psiaki's margin 0.1396 is below 0.1500001, which ':g' wrote as 0.15: a reader
    # could not tell why a margin of 0.15 would fail.
    good = write(tmp_path, "good.toml", PSIAKI)
    args = ("check", good, "--min-margin", "0.1500001")
    table = cli(capsys, *args).out
    assert "below the required 0.1500001" in " ".join(table.split())
    assert "| MARGIN BELOW 0.1500001 |" in cli(capsys, *args, "-f", "markdown").out
    junit = tmp_path / "j.xml"
    assert cli(capsys, *args, "--junit", junit, "-f", "json").code == ExitStatus.UNSTABLE
    assert "the required 0.1500001" in junit.read_text()
    gh = cli(capsys, *args, "-f", "github").out
    assert "below the required 0.1500001" in gh and "0.15," not in gh
