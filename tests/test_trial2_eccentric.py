"""Adversarial trial of eccentric orbits: defects found and pinned by a second trial."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import cli

from ggstab.exitcodes import ExitStatus


def _write(tmp_path: Path, name: str, inertia: str, orbit: str) -> Path:
    path = tmp_path / name
    path.write_text(f"[spacecraft]\ninertia_kg_m2 = [{inertia}]\n\n[orbit]\n{orbit}\n")
    return path


def test_a_motion_leaving_small_angles_early_is_fitted_not_an_internal_error(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # Started on the orbit frame at e = 0.3 (no forced libration is found), this body
    # leaves the small-angle window within a third of an orbit: thinned to 32 samples
    # an orbit, the growth fit had 10 samples where it needs 12 (exit 70).
    path = _write(
        tmp_path,
        "e03.toml",
        "95.0, 110.0, 20.0",
        "eccentricity = 0.3\nperigee_altitude_km = 600.0",
    )
    r = cli(
        capsys, "simulate", path, "--orbits", "10", "--angles-deg", "0", "0", "0", "-f", "json"
    )
    assert r.code == ExitStatus.UNSTABLE, r.err  # tumbling, as check (roll–yaw unstable) predicts
    record = json.loads(r.out)["results"][0]
    assert record["error"] is None and record["motion"] == "tumbling"


@pytest.mark.parametrize(
    ("args", "option"),
    [
        (["--plane", "eccentricity", "--k-y-range", "0", "1"], "--k-y-range"),
        (["--plane", "eccentricity", "--k-r-range", "0", "1"], "--k-r-range"),
        (["--eccentricity", "0.1", "--h-range", "0", "1"], "--h-range"),
    ],
)
def test_a_range_the_eccentric_chart_does_not_use_is_refused_not_ignored(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, args: list[str], option: str
) -> None:
    out = tmp_path / "chart.png"
    r = cli(capsys, "map", "-n", "3", "-o", out, *args)
    assert r.code == ExitStatus.USAGE and r.err.startswith(f"error: {option}: not with "), r.err
    assert not out.exists()


@pytest.mark.parametrize("forced", [None, 5.5])
def test_a_run_the_integrator_gave_up_on_does_not_report_a_nan_pitch(
    forced: float | None,
) -> None:
    # At e = 0.99 over 20 orbits the integrator stops at its step limit: the peaks are
    # NaN, and the explanation said "pitch reached nan°".
    from types import SimpleNamespace

    import numpy as np

    from ggstab.simulate.run import _forced

    s = SimpleNamespace(
        analysis=SimpleNamespace(eccentric=object()),
        max_abs_rad=np.full(3, np.nan),
        forced_libration_deg=forced,
        eccentricity=0.99,
    )
    text = _forced(s)  # type: ignore[arg-type]
    assert "nan" not in text and text.endswith("(check)." if forced else "at perigee.")
    s.max_abs_rad = np.array([0.0, 0.1, 0.0])
    assert _forced(s).endswith("pitch reached 5.73°.")  # type: ignore[arg-type]


def _eccentric(tmp_path: Path, name: str, inertia: str, e: float) -> Path:
    path = tmp_path / f"{name}.toml"
    path.write_text(
        f"[spacecraft]\ninertia_kg_m2 = {inertia}\n"
        f"[orbit]\neccentricity = {e}\nperigee_altitude_km = 600\n",
        encoding="utf-8",
    )
    return path


def test_a_band_edge_is_called_critical_not_parametric(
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


def test_a_band_edge_is_critical_in_json_and_markdown_too(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # The table's headline said CRITICAL while Markdown said UNSTABLE and the JSON had
    # no way to tell a band edge from a growing body.
    import json

    path = _eccentric(tmp_path, "edge", "[80.0, 100.0, 80.0]", 0.05)
    rec = json.loads(cli(capsys, "check", path, "--format", "json").out)["results"][0]
    assert rec["stable"] is False and rec["eccentric"]["critical"] is True
    markdown = cli(capsys, "check", path, "--format", "markdown").out
    assert "| CRITICAL |" in markdown and "UNSTABLE" not in markdown
    # The k_P = 1/12 band: parametrically unstable, not critical.
    growing = _eccentric(tmp_path, "growing", "[100.0, 120.0, 90.0]", 0.1)
    rec = json.loads(cli(capsys, "check", growing, "--format", "json").out)["results"][0]
    assert rec["eccentric"]["critical"] is False
