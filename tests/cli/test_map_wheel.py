"""`ggstab map` with a pitch wheel: wheel codes in CSV, figures, the wheel chart, usage errors."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest
from helpers import CONFIGS, cli

from ggstab.core.gyrostat.wheel import (
    classify_wheel,
    gyroscopic_only,
)
from ggstab.core.plane import Grid
from ggstab.exitcodes import ExitStatus

DEBRA = CONFIGS / "debra-delp.toml"


def test_wheel_csv_has_the_wheel_codes_sidecar_and_gyroscopic_column(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "w.csv"
    r = cli(
        capsys,
        "map",
        "-o",
        out,
        "-n",
        "41",
        "--wheel-momentum-ratio",
        "0.5",
        "--damping-robust",
        "-q",
    )
    assert r.code == ExitStatus.OK, r.err
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    assert len(rows) == 41 * 41
    grid = Grid.square(41)
    codes = classify_wheel(grid.k_r[:, None], grid.k_y[None, :], 0.5).ravel()
    assert [int(r["region_code"]) for r in rows] == codes.tolist()
    assert [int(r["gyroscopic_only"]) for r in rows] == gyroscopic_only(codes).astype(int).tolist()
    assert any(r["gyroscopic_only"] == "1" for r in rows)
    meta = json.loads((tmp_path / "w.csv.json").read_text())
    assert meta["wheel"]["wheel_momentum_ratio"] == 0.5
    assert "gyroscopic_only" in meta["columns"]


def test_rigid_csv_is_unchanged_by_the_wheel_options(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    assert cli(capsys, "map", "-o", a, "-n", "31", "-q").code == ExitStatus.OK
    assert (
        cli(capsys, "map", "-o", b, "-n", "31", "-q", "--wheel-momentum-ratio", "0").code
        == ExitStatus.OK
    )
    assert a.read_text() == b.read_text()
    assert "gyroscopic_only" not in a.read_text().splitlines()[0]


def test_wheel_map_figure(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "w.svg"
    r = cli(
        capsys,
        "map",
        "-o",
        out,
        "-n",
        "64",
        "--wheel-momentum-ratio",
        "-1.5",
        "--damping-robust",
        "-s",
        DEBRA,
    )
    assert r.code == ExitStatus.OK, r.err
    text = out.read_text()
    assert "pitch wheel H = h/(I₂Ω) = -1.5" in text
    assert "destroyed by dissipation" in text


def test_wheel_chart_prints_the_intervals(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "c.svg"
    r = cli(capsys, "map", "--plane", "wheel", "-s", DEBRA, "-o", out, "-q")
    assert r.code == ExitStatus.OK, r.err
    assert "-0.521229" in r.out and "0.121212" in r.out and "0.515152" in r.out
    assert "h from (N m s)" in r.out  # the config has an orbit
    assert "stability against wheel momentum" in out.read_text()
    r = cli(capsys, "map", "--plane", "wheel", "-s", DEBRA, "-o", out, "--h-range", "0.2", "0.4")
    assert r.code == ExitStatus.OK and "no stable wheel momentum" in r.out


def test_wheel_chart_without_an_orbit_is_in_H(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    config = tmp_path / "s.toml"
    config.write_text('[spacecraft]\nname = "x"\ninertia_kg_m2 = [150.0, 99.0, 102.0]\n')
    r = cli(capsys, "map", "--plane", "wheel", "-s", config, "-o", tmp_path / "c.png")
    assert r.code == ExitStatus.OK, r.err
    assert "N m s" not in r.out and "H from" in r.out


@pytest.mark.parametrize(
    "args",
    [
        ["--plane", "wheel", "-o", "c.png"],
        ["--plane", "wheel", "-o", "c.csv", "-s", str(DEBRA)],
        ["--plane", "wheel", "-o", "c.png", "-s", str(DEBRA), "-s", str(DEBRA)],
        ["--plane", "wheel", "-o", "c.png", "-s", str(DEBRA), "--h-range", "1", "1"],
        ["-o", "m.png", "--wheel-momentum-ratio", "nan"],
        ["-o", "m.png", "--wheel-momentum-ratio", "1", "--overlay", "rows.csv"],
    ],
)
def test_wheel_usage_errors(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    args: list[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.chdir(tmp_path)
    r = cli(capsys, "map", *args)
    assert r.code == ExitStatus.USAGE, (r.code, r.err)
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize(
    ("args", "message"),
    [
        # --h-range only steers --plane wheel; the k-plane ignored it, even at its default.
        (["-o", "m.png", "--h-range", "-1", "1"], "--h-range: does nothing here; only with "),
        (["-o", "m.png", "--h-range", "-3", "3"], "--h-range: does nothing here; only with "),
        # The wheel chart spans H itself: a single H (even 0), a grid or a zoom did nothing.
        (["--plane", "wheel", "-o", "c.png", "-s", str(DEBRA), "--wheel-momentum-ratio", "0.5"],
         "--wheel-momentum-ratio: does nothing here; --plane wheel charts H over --h-range"),
        (["--plane", "wheel", "-o", "c.png", "-s", str(DEBRA), "--wheel-momentum-ratio", "0"],
         "--wheel-momentum-ratio: does nothing here"),
        (["--plane", "wheel", "-o", "c.png", "-s", str(DEBRA), "-n", "50", "--k-y-range",
          "-1", "0", "--k-r-range", "-1", "0", "--damping-robust"],
         "--resolution, --k-y-range, --k-r-range, --damping-robust: do nothing here"),
        # A CSV map has no figure to title or to rasterize at a dpi.
        (["-o", "m.csv", "--title", "T", "--dpi", "200"], "--title, --dpi: do nothing here; a"),
        (["--plane", "eccentricity", "-n", "3", "-o", "m.csv", "--dpi", "100"], "--dpi: does"),
    ],
)  # fmt: skip
def test_options_that_would_do_nothing_are_refused(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    args: list[str],
    message: str,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.chdir(tmp_path)
    r = cli(capsys, "map", *args)
    assert r.code == ExitStatus.USAGE, (r.code, r.err)
    assert r.err.replace("\n", " ").startswith(f"error: {message}"), r.err
    assert not list(tmp_path.iterdir())
