"""``map --plane eccentricity`` and ``map --eccentricity``: files, values, refusals."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest
from eccentric_oracle import pitch_flow, roll_yaw_multipliers
from helpers import cli

from ggstab.core.eccentric import PlaneCode, eccentric_plane, pitch_chart
from ggstab.core.eccentric.chart import centres
from ggstab.exitcodes import ExitStatus

COLUMNS = [
    "k_P",
    "eccentricity",
    "linear_trace",
    "linear_stable",
    "periodic_trace",
    "periodic_stable",
    "periodic_amplitude_deg",
]


@pytest.fixture(scope="module")
def chart_rows(tmp_path_factory: pytest.TempPathFactory) -> tuple[list[dict[str, str]], dict]:  # type: ignore[type-arg]
    out = tmp_path_factory.mktemp("map") / "chart.csv"
    from ggstab.cli import run

    assert (
        run(["map", "--plane", "eccentricity", "-n", "12", "-o", str(out), "-q"]) == ExitStatus.OK
    )
    with out.open(newline="") as f:
        reader = csv.DictReader(f)
        assert reader.fieldnames == COLUMNS
        rows = list(reader)
    sidecar = json.loads(Path(f"{out}.json").read_text())
    return rows, sidecar


def test_chart_csv_has_one_row_per_cell_in_order(chart_rows: tuple[list, dict]) -> None:  # type: ignore[type-arg]
    rows, sidecar = chart_rows
    assert len(rows) == 144 and sidecar["grid"]["cells"] == 144
    assert list(sidecar["columns"]) == COLUMNS
    k = [float(r["k_P"]) for r in rows[:12]]
    np.testing.assert_allclose(k, centres(-1, 1, 12))
    assert {r["eccentricity"] for r in rows[:12]} == {rows[0]["eccentricity"]}
    np.testing.assert_allclose(
        sorted({float(r["eccentricity"]) for r in rows}), centres(0, 0.5, 12)
    )


def test_chart_csv_values_against_scipy(chart_rows: tuple[list, dict]) -> None:  # type: ignore[type-arg]
    rows, _ = chart_rows
    checked = 0
    for r in rows[::29]:
        k, e = float(r["k_P"]), float(r["eccentricity"])

        # linear trace: scipy's flow of the linear equation about θ = 0
        def lin(nu: float, y: np.ndarray, k: float = k, e: float = e) -> np.ndarray:
            rho = 1 + e * math.cos(nu)
            return np.array([y[1], (2 * e * math.sin(nu) * y[1] - 3 * k * y[0]) / rho])

        from scipy.integrate import solve_ivp

        cols = [
            solve_ivp(lin, (0, 2 * np.pi), y0, rtol=1e-12, atol=1e-13, method="DOP853").y[:, -1]
            for y0 in ([1.0, 0.0], [0.0, 1.0])
        ]
        trace = cols[0][0] + cols[1][1]
        assert float(r["linear_trace"]) == pytest.approx(trace, rel=1e-6, abs=1e-6)
        assert r["linear_stable"] == ("true" if abs(trace) <= 2 else "false")
        if r["periodic_trace"]:
            assert (
                r["periodic_stable"] in ("true", "false")
                and float(r["periodic_amplitude_deg"]) >= 0
            )
            checked += 1
        else:
            assert r["periodic_stable"] == "" and r["periodic_amplitude_deg"] == ""
    assert checked >= 2


@pytest.mark.parametrize(("k", "e"), [(0.7, 0.1), (0.09, 0.2), (0.9, 0.3), (0.2, 0.15)])
def test_chart_periodic_cells_against_scipy(k: float, e: float) -> None:
    ch = pitch_chart(np.array([k]), np.array([e]))
    assert bool(ch.known[0, 0])
    amp = float(ch.amplitude_rad[0, 0])
    # the periodic libration: scipy from θ(0) = 0 with the amplitude's rate
    from ggstab.core.eccentric import periodic_pitch

    p = float(periodic_pitch(k, e, ch.steps).rate0)
    x = pitch_flow(k, e, np.array([0.0, p]), 2 * np.pi)
    np.testing.assert_allclose(x, [0.0, p], atol=1e-7)
    h = 1e-6
    m = np.stack(
        [
            (
                pitch_flow(k, e, np.array([h, p]), 2 * np.pi)
                - pitch_flow(k, e, np.array([-h, p]), 2 * np.pi)
            )
            / (2 * h),
            (
                pitch_flow(k, e, np.array([0, p + h]), 2 * np.pi)
                - pitch_flow(k, e, np.array([0, p - h]), 2 * np.pi)
            )
            / (2 * h),
        ],
        axis=1,
    )
    assert float(ch.periodic_trace[0, 0]) == pytest.approx(np.trace(m), rel=1e-5, abs=1e-5)
    assert bool(ch.periodic_stable[0, 0]) == (abs(np.trace(m)) <= 2)
    assert amp > 0


@pytest.mark.parametrize(
    ("ky", "kr"), [(0.8, 0.5), (0.9, 0.3), (-0.05, -0.8), (0.6, 0.25), (0.4, 0.1)]
)
def test_plane_roll_yaw_cells_against_the_nonlinear_equations(ky: float, kr: float) -> None:
    e = 0.1
    code = int(eccentric_plane(np.array([ky]), np.array([kr]), e)[0, 0])
    ry_unstable = np.abs(roll_yaw_multipliers(kr, ky, e)).max() > 1 + 1e-5
    roll_yaw_codes = {
        PlaneCode.ROLL_YAW,
        PlaneCode.PITCH_AND_ROLL_YAW,
        PlaneCode.NO_LIBRATION_AND_ROLL_YAW,
    }
    assert (code in roll_yaw_codes) == ry_unstable


def test_plane_nonphysical_cells_are_not_integrated() -> None:
    codes = eccentric_plane(np.array([0.5, 0.999999]), np.array([1.5, 0.2]), 0.1)
    assert codes[1, 0] == PlaneCode.NONPHYSICAL or codes[0, 0] == PlaneCode.NONPHYSICAL


@pytest.mark.parametrize("about", ["periodic", "zero"])
def test_chart_figures_are_written(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, about: str
) -> None:
    out = tmp_path / "c.png"
    r = cli(
        capsys,
        "map",
        "--plane",
        "eccentricity",
        "--about",
        about,
        "-n",
        "10",
        "--k-p-range",
        "0",
        "0.2",
        "--e-range",
        "0",
        "0.1",
        "-o",
        out,
    )
    assert r.code == ExitStatus.OK, r.err
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plane_figure_is_written(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "p.svg"
    r = cli(capsys, "map", "--eccentricity", "0.05", "-n", "8", "-o", out)
    assert r.code == ExitStatus.OK, r.err
    assert b"<svg" in out.read_bytes()[:500]


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (("--plane", "eccentricity", "--e-range", "0", "1.2"), "--e-range"),
        (("--plane", "eccentricity", "--k-p-range", "0.5", "0.2"), "--k-p-range"),
        (("--plane", "eccentricity", "--k-p-range", "nan", "0.2"), "--k-p-range"),
        (("--plane", "eccentricity", "--eccentricity", "0.1"), "--e-range"),
        (("--plane", "eccentricity", "-s", "x.toml"), "--spacecraft"),
        (("--plane", "eccentricity", "-n", "5000"), "at most"),
        (("--eccentricity", "1.0"), "--eccentricity"),
        (("--eccentricity", "-0.1"), "--eccentricity"),
        (("--eccentricity", "0.1", "--wheel-momentum-ratio", "1"), "--wheel-momentum-ratio"),
        (("--e-range", "0", "0.2"), "only with --plane eccentricity"),
        (("--about", "zero"), "only with --plane eccentricity"),
    ],
)
def test_bad_eccentric_map_options_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, args: tuple[str, ...], words: str
) -> None:
    out = tmp_path / "m.png"
    r = cli(capsys, "map", *args, "-o", out)
    assert r.code == ExitStatus.USAGE, r.err
    assert words in r.err and "Traceback" not in r.err
    assert not out.exists()


def test_eccentricity_csv_for_the_plane_is_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    r = cli(capsys, "map", "--eccentricity", "0.1", "-o", tmp_path / "m.csv")
    assert r.code == ExitStatus.USAGE and "figure" in r.err


def test_chart_csv_to_stdout(capsys: pytest.CaptureFixture[str]) -> None:
    r = cli(capsys, "map", "--plane", "eccentricity", "-n", "3", "-o", "-")
    assert r.code == ExitStatus.OK
    lines = r.out.splitlines()
    assert lines[0] == ",".join(COLUMNS) and len(lines) == 10


@pytest.mark.parametrize(
    ("args", "option"),
    [
        (["--plane", "eccentricity", "--k-y-range", "0", "1"], "--k-y-range"),
        (["--plane", "eccentricity", "--k-r-range", "0", "1"], "--k-r-range"),
        (["--eccentricity", "0.1", "--h-range", "0", "1"], "--h-range"),
    ],
)
def test_a_range_the_eccentric_chart_does_not_use_is_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, args: list[str], option: str
) -> None:
    out = tmp_path / "chart.png"
    r = cli(capsys, "map", "-n", "3", "-o", out, *args)
    assert r.code == ExitStatus.USAGE and r.err.startswith(f"error: {option}: not with "), r.err
    assert not out.exists()
