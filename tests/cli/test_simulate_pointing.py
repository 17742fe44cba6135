"""``ggstab simulate``'s pointing outputs: one set of numbers in JSON, CSV, Markdown, JUnit.

The JSON's pointing summary is checked against the CSV's per-sample cone (the largest,
the RMS, the last value and the largest over the last orbit recomputed here), and the
exit code and JUnit verdict against the motion class: flipped and tumbling fail, a
yaw-free boom passes.
"""

from __future__ import annotations

import csv
import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from helpers import BOOM_3U, PITCH_UNSTABLE, PSIAKI, cli, write

from ggstab.exitcodes import ExitStatus


def test_json_pointing_is_the_csv_cone_summarized(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = write(tmp_path, "psiaki.toml", PSIAKI)
    out = tmp_path / "t.csv"
    args = ("--orbits", "3", "--angles-deg", "5", "20", "5", "--samples-per-orbit", "60")
    r = cli(capsys, "simulate", path, *args, "-f", "json", "-o", out, "-q")
    assert r.code == ExitStatus.OK, r.err
    result = json.loads(r.out)["results"][0]
    assert result["motion"] == "librating" and result["equilibrium"] == "upright"
    assert result["upright"] is True and result["capture_orbits"] == 0.0
    with out.open(encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    cone = [float(row["cone_deg"]) for row in rows]
    orbits = [float(row["t_orbits"]) for row in rows]
    p = result["pointing"]
    assert p["max_cone_deg"] == pytest.approx(max(cone), rel=1e-12)
    rms = math.sqrt(sum(c * c for c in cone) / len(cone))
    assert p["rms_cone_deg"] == pytest.approx(rms, rel=1e-12)
    assert p["final_cone_deg"] == pytest.approx(cone[-1], rel=1e-12)
    last = max(c for c, t in zip(cone, orbits, strict=True) if t >= orbits[-1] - 1.0 - 1e-9)
    assert p["last_orbit_max_cone_deg"] == pytest.approx(last, rel=1e-12)
    turn = max(abs(float(row["vertical_rotation_deg"])) for row in rows)
    assert p["max_rotation_deg"] == pytest.approx(turn, rel=1e-12)
    # 20° of pitch: the cone is at least the start's tilt of the yaw axis.
    assert cone[0] == pytest.approx(
        math.degrees(math.acos(math.cos(math.radians(20)) * math.cos(math.radians(5))))
    )


def test_exit_code_and_junit_follow_the_motion_class(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    boom = write(tmp_path, "boom.toml", BOOM_3U)
    pitchy = write(tmp_path, "pitchy.toml", PITCH_UNSTABLE)
    junit = tmp_path / "j.xml"
    # The boom holds, the yaw spins: yaw-free passes (exit 0); linear theory is
    # outside its small angles and is not judged.
    r = cli(
        capsys, "simulate", boom, "--orbits", "3", "--angles-deg", "0", "10", "10",
        "--rates-deg-s", "0", "0", "0.3", "--junit", junit, "-q",
    )  # fmt: skip
    assert r.code == ExitStatus.OK, r.out
    assert "YAW-FREE" in r.out and "pointing held" in r.out
    assert ET.parse(junit).getroot().get("failures") == "0"
    # The pitch-unstable body flips to a quarter turn: exit 1, a JUnit failure naming it.
    r = cli(capsys, "simulate", pitchy, "--orbits", "6", "--junit", junit, "-q")
    assert r.code == ExitStatus.UNSTABLE
    case = ET.parse(junit).getroot().find(".//testcase")
    assert case is not None
    failure = case.find("failure")
    assert failure is not None and failure.get("type") == "Flipped"
    assert "flipped to roll axis on the" in (failure.get("message") or "")
    md = cli(capsys, "simulate", pitchy, "--orbits", "6", "-f", "markdown", "-q").out
    assert "| flipped to roll axis on the " in md
