"""Eccentric orbits in configs and ``check``: validation, reports, and e = 0 unchanged."""

from __future__ import annotations

import csv
import io
import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from helpers import CONFIGS, PSIAKI, cli, write

from ggstab.exitcodes import ExitStatus

MU = 398600.4418e9
R_EARTH = 6378.1363e3

ECCENTRIC_KEYS = [
    "eccentricity",
    "pitch_forced_amplitude_deg",
    "pitch_periodic_amplitude_deg",
    "pitch_linear_trace",
    "pitch_linear_stable",
    "pitch_periodic_trace",
    "pitch_periodic_stable",
    "roll_yaw_max_multiplier_abs",
    "roll_yaw_stable",
    "critical",
]


def config(orbit: str, moments: str = "[95.0, 110.0, 20.0]", extra: str = "") -> str:
    return f'[spacecraft]\nname = "e"\ninertia_kg_m2 = {moments}\n{extra}[orbit]\n{orbit}\n'


def check_json(capsys: pytest.CaptureFixture[str], path: Path) -> tuple[int, dict]:  # type: ignore[type-arg]
    r = cli(capsys, "check", path, "-f", "json")
    return r.code, json.loads(r.out)["results"][0]


def test_perigee_altitude_gives_the_semi_major_axis_and_mean_motion(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = write(tmp_path, "e.toml", config("eccentricity = 0.1\nperigee_altitude_km = 500"))
    code, rec = check_json(capsys, path)
    assert code == ExitStatus.OK
    a = (R_EARTH + 500e3) / 0.9
    orbit = rec["orbit"]
    assert orbit["semi_major_axis_m"] == pytest.approx(a, rel=1e-15)
    assert orbit["radius_m"] == orbit["semi_major_axis_m"]
    assert orbit["omega_rad_s"] == pytest.approx(math.sqrt(MU / a**3), rel=1e-15)
    assert orbit["mean_motion_rad_s"] == orbit["omega_rad_s"]
    assert orbit["perigee_altitude_m"] == pytest.approx(500e3, rel=1e-12)
    assert list(rec["eccentric"]) == ECCENTRIC_KEYS
    ecc = rec["eccentric"]
    assert ecc["eccentricity"] == 0.1
    assert ecc["pitch_forced_amplitude_deg"] == pytest.approx(
        math.degrees(0.2 / abs(3 * 15 / 22 - 1))
    )
    assert ecc["pitch_periodic_stable"] is True and ecc["roll_yaw_stable"] is True
    assert rec["stable"] is True
    assert any("mean motion" in c for c in rec["cautions"])


def test_semi_major_axis_with_zero_eccentricity_is_the_circular_orbit(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    circ = write(tmp_path, "c.toml", config("radius_km = 7000"))
    ecc0 = write(tmp_path, "e.toml", config("eccentricity = 0\nsemi_major_axis_km = 7000"))
    _, a = check_json(capsys, circ)
    _, b = check_json(capsys, ecc0)
    assert "eccentric" not in b and "eccentricity" not in b["orbit"]
    for rec in (a, b):
        rec.pop("source")
    assert a == b


def test_shipped_circular_configs_have_no_eccentric_keys(
    capsys: pytest.CaptureFixture[str],
) -> None:
    files = [f for f in sorted(CONFIGS.glob("*.toml")) if not f.stem.startswith("eccentric")]
    r = cli(capsys, "check", *files, "-f", "json")
    for rec in json.loads(r.out)["results"]:
        assert "eccentric" not in rec
        assert rec["orbit"] is None or "eccentricity" not in rec["orbit"]


def test_every_orbit_problem_is_reported_at_once(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = write(
        tmp_path,
        "bad.toml",
        config(
            "eccentricity = 1.2\naltitude_km = 500\nsemi_major_axis_km = 8000\n"
            "perigee_altitude_km = 300"
        ),
    )
    r = cli(capsys, "check", path)
    assert r.code == ExitStatus.USAGE
    assert "bad.toml" in r.err and "Traceback" not in r.err
    assert "orbit.eccentricity" in r.err and "got 1.2" in r.err and "[0, 1)" in r.err
    assert "orbit.altitude_km" in r.err
    assert "exactly one of semi_major_axis_km, perigee_altitude_km" in r.err


@pytest.mark.parametrize(
    ("orbit", "key", "words"),
    [
        (
            "eccentricity = 0.5\nsemi_major_axis_km = 8000",
            "semi_major_axis_km",
            "below the surface",
        ),
        ("eccentricity = 0.2\nperigee_altitude_km = -10", "perigee_altitude_km", "got -10"),
        ("eccentricity = -0.1\nsemi_major_axis_km = 8000", "eccentricity", "got -0.1"),
        ("eccentricity = 0.995\nsemi_major_axis_km = 80000", "eccentricity", "at most 0.99"),
        ("eccentricity = 0.1", "orbit", "got none"),
        ("semi_major_axis_km = 8000", "semi_major_axis_km", "add eccentricity"),
        ("eccentricity = 0.1\nradius_km = 8000", "radius_km", "sizes a circular orbit"),
        (
            "mu_km3_s2 = 1000.0\neccentricity = 0.1\nperigee_altitude_km = 100",
            "perigee_altitude_km",
            "needs the body's radius",
        ),
        ('eccentricity = "0.1"\nsemi_major_axis_km = 8000', "eccentricity", "number"),
    ],
)
def test_bad_eccentric_orbits_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, orbit: str, key: str, words: str
) -> None:
    path = write(tmp_path, "bad.toml", config(orbit))
    r = cli(capsys, "check", path)
    assert r.code == ExitStatus.USAGE, r.err
    assert f"orbit.{key}" in r.err or (key == "orbit" and "orbit:" in r.err)
    assert words in r.err and "Traceback" not in r.err


def test_custom_body_without_radius_accepts_a_semi_major_axis(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = write(
        tmp_path,
        "c.toml",
        config("mu_km3_s2 = 398600.4418\neccentricity = 0.05\nsemi_major_axis_km = 7000"),
    )
    code, rec = check_json(capsys, path)
    assert code == ExitStatus.OK and rec["orbit"]["perigee_altitude_m"] is None


def test_eccentric_orbit_refuses_a_wheel(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = write(
        tmp_path,
        "w.toml",
        config(
            "eccentricity = 0.1\nperigee_altitude_km = 500",
            extra="[wheel]\nmomentum_N_m_s = 1.0\n",
        ),
    )
    r = cli(capsys, "check", path)
    assert r.code == ExitStatus.USAGE and "rigid body only" in r.err


def test_near_resonance_says_resonance(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    # k_P = (I1 − I3)/I2 = 1/3 + 0.005 with I1 = 80, I2 = 100
    i2 = 100.0
    i3 = 80.0 - i2 * (1 / 3 + 0.005)
    path = write(
        tmp_path,
        "r.toml",
        config("eccentricity = 0.05\nperigee_altitude_km = 700", moments=f"[80.0, {i2}, {i3}]"),
    )
    _, rec = check_json(capsys, path)
    assert "esonance" in rec["explanation"]
    assert any("resonance" in c for c in rec["cautions"])
    r = cli(capsys, "check", path)
    assert "resonance" in r.out


def test_no_periodic_solution_is_said_and_not_stable(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # k_P = 0.6, e = 0.2: the forced libration does not exist (see test_eccentric_core).
    # I1 = 100, I2 = 100, I3 = 40 gives k_P = 0.6 and k_R = 0, so choose I2 = 110:
    # k_P = 60/110 = 0.545..., also without a forced libration at e = 0.2.
    path = write(
        tmp_path,
        "n.toml",
        config("eccentricity = 0.2\nperigee_altitude_km = 700", moments="[100.0, 110.0, 40.0]"),
    )
    code, rec = check_json(capsys, path)
    assert code == ExitStatus.UNSTABLE
    ecc = rec["eccentric"]
    assert ecc["pitch_periodic_stable"] is None and ecc["pitch_periodic_amplitude_deg"] is None
    assert rec["stable"] is False
    assert "pitch-no-periodic-solution" in rec["failure_modes"]
    assert "No forced periodic pitch libration" in rec["explanation"]


def test_parametric_pitch_band_is_unstable_although_circular_is_lagrange(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # k_P = 1/12 (the main band) with e = 0.05: I1 = 100, I2 = 120, I3 = 90.
    path = write(
        tmp_path,
        "b.toml",
        config("eccentricity = 0.05\nperigee_altitude_km = 700", moments="[100.0, 120.0, 90.0]"),
    )
    code, rec = check_json(capsys, path)
    assert rec["region"] == "lagrange"
    assert rec["eccentric"]["pitch_linear_stable"] is False
    assert rec["eccentric"]["pitch_periodic_stable"] is False
    assert abs(rec["eccentric"]["pitch_periodic_trace"]) > 2
    assert rec["stable"] is False and code == ExitStatus.UNSTABLE
    assert "pitch-periodic" in rec["failure_modes"]


def test_table_csv_markdown_junit_show_the_eccentric_verdict(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    ecc = write(
        tmp_path,
        "b.toml",
        config("eccentricity = 0.05\nperigee_altitude_km = 700", moments="[100.0, 120.0, 90.0]"),
    )
    circ = write(tmp_path, "p.toml", PSIAKI)
    table = cli(capsys, "check", ecc)
    assert "Eccentric orbit (e = 0.05)" in table.out and "UNSTABLE" in table.out
    assert "mean motion n" in table.out
    rows = list(csv.DictReader(io.StringIO(cli(capsys, "check", ecc, circ, "-f", "csv").out)))
    assert rows[0]["eccentricity"] == "0.05" and rows[0]["pitch_periodic_stable"] == "false"
    assert rows[0]["stable"] == "false"
    assert rows[1]["eccentricity"] == "" and rows[1]["stable"] == "true"
    md = cli(capsys, "check", ecc, "-f", "markdown").out
    assert "| UNSTABLE |" in md and "e = 0.05" in md
    junit = tmp_path / "j.xml"
    cli(capsys, "check", ecc, "--junit", junit)
    failure = ET.parse(junit).getroot().find(".//failure")
    assert failure is not None and failure.get("type") == "eccentric-orbit"


def test_sweep_refuses_an_eccentric_base(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    write(tmp_path, "base.toml", config("eccentricity = 0.1\nperigee_altitude_km = 500"))
    spec = write(
        tmp_path,
        "s.toml",
        '[sweep]\nbase = "base.toml"\n[[sweep.parameters]]\n'
        'path = "spacecraft.inertia_kg_m2[0]"\nrange = { start = 90, stop = 100, num = 3 }\n',
    )
    r = cli(capsys, "sweep", spec, "--out", tmp_path / "rows.csv")
    assert r.code == ExitStatus.USAGE and "eccentric" in r.err
    assert not (tmp_path / "rows.csv").exists()


def _eccentric(tmp_path: Path, name: str, inertia: str, e: float) -> Path:
    path = tmp_path / f"{name}.toml"
    path.write_text(
        f"[spacecraft]\ninertia_kg_m2 = {inertia}\n"
        f"[orbit]\neccentricity = {e}\nperigee_altitude_km = 600\n",
        encoding="utf-8",
    )
    return path


def test_a_pitch_band_edge_is_critical_not_parametric(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # k_P = 0: the pitch monodromy is a Jordan block with trace 2 (a linear drift).
    r = cli(capsys, "check", _eccentric(tmp_path, "edge", "[50.0, 100.0, 50.0]", 0.05))
    assert r.code == ExitStatus.UNSTABLE
    text = " ".join(r.out.split())
    assert "pitch is critical (a band edge" in text and "parametric" not in text
    # Roll–yaw unstable too here (k_R = k_Y = 1): the headline stays UNSTABLE. With
    # I = (80, 100, 80) roll–yaw is stable and the headline says CRITICAL.
    assert "UNSTABLE in an eccentric orbit" in text
    r = cli(capsys, "check", _eccentric(tmp_path, "edge", "[80.0, 100.0, 80.0]", 0.05))
    headline = r.out.splitlines()[1]
    assert r.code == ExitStatus.UNSTABLE and headline.startswith("CRITICAL  in an eccentric orbit")


def test_a_pitch_band_edge_is_critical_in_json_and_markdown(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # The table's headline said CRITICAL while Markdown said UNSTABLE and the JSON had
    # no way to tell a band edge from a growing body.
    path = _eccentric(tmp_path, "edge", "[80.0, 100.0, 80.0]", 0.05)
    rec = json.loads(cli(capsys, "check", path, "--format", "json").out)["results"][0]
    assert rec["stable"] is False and rec["eccentric"]["critical"] is True
    markdown = cli(capsys, "check", path, "--format", "markdown").out
    assert "| CRITICAL |" in markdown and "UNSTABLE" not in markdown
    # The k_P = 1/12 band: parametrically unstable, not critical.
    growing = _eccentric(tmp_path, "growing", "[100.0, 120.0, 90.0]", 0.1)
    rec = json.loads(cli(capsys, "check", growing, "--format", "json").out)["results"][0]
    assert rec["eccentric"]["critical"] is False
