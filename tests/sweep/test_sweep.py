"""`ggstab sweep`: specs, reproducibility, statistics, crossings, exit codes, bad input."""

from __future__ import annotations

import csv
import gc
import importlib.util
import io
import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from helpers import REPO, ROD_BASE, cli, write

from ggstab.errors import ConfigError
from ggstab.exitcodes import ExitStatus
from ggstab.output.sweep.sweep_json import summary_record
from ggstab.sweep.load import load_spec
from ggstab.sweep.run import run_sweep

# The critical band of 1e-9 in a condition moves a crossing by up to ~1e-8 in these
# parameters (the condition's slope is ~0.1 per unit of the parameter).
CROSSING_ATOL = 5e-8

# A bus box (edges 1.2, 1.0, 0.8 m along b1, b2, b3; 20 kg) and a 1 kg rod along b3
# through the centre of mass. The rod adds L^2/12 to I1 and I2 and nothing to I3:
#   I1 = 20/12 (1.0 + 0.64) + L^2/12 = 2.7333 + L^2/12
#   I2 = 20/12 (1.44 + 0.64) + L^2/12 = 3.4667 + L^2/12
#   I3 = 20/12 (1.44 + 1.0)           = 4.0667
# I2 > I1 always. Pitch needs I1 > I3: L^2 > 16, L > 4 exactly. k_Y > 0 needs
# I2 > I3: L^2 > 7.2. So: pitch + roll-yaw divergent below sqrt(7.2), pitch only up
# to 4, Lagrange above (first quadrant: only the pitch diagonal is active).


def rod_spec(tmp_path: Path, extra: str = "", num: int = 30) -> Path:
    write(tmp_path, "base.toml", ROD_BASE)
    return write(
        tmp_path,
        "spec.toml",
        f"""
[sweep]
base = "base.toml"
[[sweep.parameters]]
path = "spacecraft.components.boom.length_m"
range = {{ start = 1.0, stop = 8.0, num = {num} }}
{extra}
""",
    )


MC_SPEC = """
[sweep]
mode = "monte-carlo"
samples = {samples}
seed = {seed}
[base.spacecraft]
inertia_kg_m2 = [104.0, 110.0, 70.0]
[base.orbit]
altitude_km = 700.0
[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[0]"
distribution = "normal"
rel_std = 0.05
[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[1]"
distribution = "truncnormal"
rel_std = 0.05
low = 100.0
high = 120.0
[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[2]"
distribution = "uniform"
rel_half_width = 0.05
"""


def test_crossings_match_the_hand_solution(tmp_path: Path) -> None:
    summary = summary_record(run_sweep(load_spec(rod_spec(tmp_path))))
    crossings = [
        (c["from"], c["to"], c["at"]["spacecraft.components.boom.length_m"])
        for c in summary["crossings"]
    ]
    assert [c[:2] for c in crossings] == [
        ("unstable-pitch-roll-yaw-divergent", "unstable-pitch"),
        ("unstable-pitch", "lagrange"),
    ]
    # Bisection runs to 2**-60 of the step; what it finds is the edge of the critical
    # band (|condition| <= 1e-9), which lies within ~1e-8 of the exact crossing here.
    assert crossings[0][2] == pytest.approx(math.sqrt(7.2), abs=CROSSING_ATOL)
    assert crossings[1][2] == pytest.approx(4.0, abs=CROSSING_ATOL)
    assert summary["stable_intervals"] == [
        {
            "path": "spacecraft.components.boom.length_m",
            "from": pytest.approx(4.0, abs=CROSSING_ATOL),
            "to": 8.0,
            "region": "lagrange",
        }
    ]
    assert summary["cases"] == 30 and summary["invalid_cases"] == 0


def test_a_case_exactly_on_the_boundary_is_critical(tmp_path: Path) -> None:
    # num = 15: L = 1.0, 1.5, ..., 8.0 includes L = 4 exactly (I1 = I3: k_P = 0).
    summary = summary_record(run_sweep(load_spec(rod_spec(tmp_path, num=15))))
    assert summary["counts"]["critical"] == 1
    regions = [(c["from"], c["to"]) for c in summary["crossings"]]
    assert ("unstable-pitch", "critical") in regions and ("critical", "lagrange") in regions


def test_crossing_against_principal_moments_solved_by_hand(tmp_path: Path) -> None:
    # I = (100, 110, x): pitch needs k_Y > k_R, i.e. (110 - x)/100 > 10/x, i.e.
    # x^2 - 110 x + 1000 < 0, x in (10, 100). Below x = 10 no body exists (110 > 100 + x).
    spec = write(
        tmp_path,
        "s.toml",
        """
[sweep]
[base.spacecraft]
inertia_kg_m2 = [100.0, 110.0, 50.0]
[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[2]"
values = [5.0, 7.5, 20.0, 60.0, 99.0, 101.0, 150.0]
""",
    )
    summary = summary_record(run_sweep(load_spec(spec)))
    (interval,) = summary["stable_intervals"]
    assert interval["from"] == pytest.approx(10.0, rel=1e-8)  # triangle-inequality slack
    # k_P = (100 - x)/110 reaches the critical band 1e-9 at x = 100 - 1.1e-7.
    assert interval["to"] == pytest.approx(100.0, abs=2e-7)
    assert summary["counts"]["nonphysical"] == 2 and summary["invalid_cases"] == 2


def test_rows_are_identical_for_any_chunk_size(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, "mc.toml", MC_SPEC.format(samples=70_000, seed=7)))
    outputs = []
    for chunk in (997, 65_536, 100_000):
        buffer = io.StringIO()
        from ggstab.output.io.rows import CsvRows

        run_sweep(spec, chunk_size=chunk, sink=CsvRows(buffer))
        outputs.append(buffer.getvalue())
    assert outputs[0] == outputs[1] == outputs[2]
    other = load_spec(write(tmp_path, "mc2.toml", MC_SPEC.format(samples=70_000, seed=8)))
    buffer = io.StringIO()
    from ggstab.output.io.rows import CsvRows

    run_sweep(other, sink=CsvRows(buffer))
    assert buffer.getvalue() != outputs[0]


def test_rows_are_written_behind_the_evaluation_in_case_order(tmp_path: Path) -> None:
    import threading

    spec = load_spec(write(tmp_path, "mc.toml", MC_SPEC.format(samples=5_000, seed=7)))

    class Recorder:
        def __init__(self) -> None:
            self.starts: list[int] = []
            self.threads: set[str] = set()

        def write(self, start: int, values: dict, cols: dict) -> None:
            self.starts.append(start)
            self.threads.add(threading.current_thread().name)

    sink = Recorder()
    run_sweep(spec, chunk_size=1000, sink=sink)
    assert sink.starts == [0, 1000, 2000, 3000, 4000]  # all written before it returns
    assert len(sink.threads) == 1 and threading.current_thread().name not in sink.threads

    class Full:
        def write(self, start: int, values: dict, cols: dict) -> None:
            if start == 2000:
                raise OSError("No space left on device")

    with pytest.raises(OSError, match="No space left"):
        run_sweep(spec, chunk_size=1000, sink=Full())


def test_monte_carlo_draws_follow_their_distributions(tmp_path: Path) -> None:
    from ggstab.sweep.sampling import case_values

    spec = load_spec(write(tmp_path, "mc.toml", MC_SPEC.format(samples=200_000, seed=1)))
    v = case_values(spec, 0, spec.n_cases)
    normal = v["spacecraft.inertia_kg_m2[0]"]
    trunc = v["spacecraft.inertia_kg_m2[1]"]
    uniform = v["spacecraft.inertia_kg_m2[2]"]
    # Standard errors at n = 2e5: mean 5.2/sqrt(n) = 0.012, std ~ 0.008.
    assert normal.mean() == pytest.approx(104.0, abs=0.06)
    assert normal.std() == pytest.approx(5.2, abs=0.05)
    assert trunc.min() >= 100.0 and trunc.max() <= 120.0
    assert uniform.min() >= 66.5 and uniform.max() <= 73.5
    assert uniform.mean() == pytest.approx(70.0, abs=0.03)


def test_summary_statistics(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, "mc.toml", MC_SPEC.format(samples=5000, seed=3)))
    from ggstab.output.io.rows import CsvRows

    buffer = io.StringIO()
    s = summary_record(run_sweep(spec, chunk_size=777, sink=CsvRows(buffer)))
    rows = list(csv.DictReader(io.StringIO(buffer.getvalue())))
    stable = sum(r["stable"] == "true" for r in rows)
    assert s["stable_cases"] == stable and s["cases"] == len(rows) == 5000
    assert sum(s["counts"].values()) == 5000
    assert s["stable_fraction"] == stable / 5000
    from scipy.stats import binomtest

    ci = binomtest(stable, 5000).proportion_ci(confidence_level=0.95, method="wilson")
    assert s["stable_fraction_ci95"] == pytest.approx([ci.low, ci.high], abs=1e-12)
    margins = [float(r["margin"]) for r in rows if r["margin"]]
    assert s["worst_case"]["margin"] == pytest.approx(min(margins), rel=1e-9)
    worst = rows[s["worst_case"]["case"]]
    assert float(worst["margin"]) == pytest.approx(min(margins), rel=1e-9)
    assert s["crossings"] == [] and s["stable_intervals"] == []


def test_grid_is_full_factorial_last_fastest(tmp_path: Path) -> None:
    spec = load_spec(
        write(
            tmp_path,
            "g.toml",
            """
[sweep]
mode = "grid"
[base.spacecraft]
inertia_kg_m2 = [95.0, 110.0, 20.0]
[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[0]"
values = [90.0, 95.0]
[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[2]"
values = [20.0, 21.0, 22.0]
""",
        )
    )
    from ggstab.sweep.sampling import case_values

    v = case_values(spec, 0, spec.n_cases)
    assert spec.n_cases == 6 and not spec.one_dimensional
    assert v["spacecraft.inertia_kg_m2[0]"].tolist() == [90, 90, 90, 95, 95, 95]
    assert v["spacecraft.inertia_kg_m2[2]"].tolist() == [20, 21, 22, 20, 21, 22]


def test_sweep_cli_outputs_and_exit_codes(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    spec = rod_spec(tmp_path, "[requirement]\nmin_stable_fraction = 0.5\n")
    out = tmp_path / "rows.csv"
    junit = tmp_path / "j.xml"
    r = cli(capsys, "sweep", spec, "-o", out, "--junit", junit, "-f", "json")
    assert r.code == ExitStatus.OK  # 17 of 30 stable > 0.5
    summary = json.loads(r.out)
    assert summary["schema"] == "ggstab.sweep/2" and summary["requirement"]["met"] is True
    assert json.loads((tmp_path / "rows.csv.json").read_text()) == summary
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    assert len(rows) == 30
    assert rows[0]["spacecraft.components.boom.length_m"] == "1"  # shortest round-trip text
    assert {
        "case",
        "valid",
        "k_R",
        "k_Y",
        "k_P",
        "region_code",
        "region",
        "stable",
        "margin",
        "pitch_frequency_over_omega",
    } <= set(rows[0])
    suite = ET.parse(junit).getroot().find("testsuite")
    assert suite is not None and suite.get("failures") == "0"
    # Requirements from the command line override the spec.
    r = cli(capsys, "sweep", spec, "--require-all-stable", "--junit", junit)
    assert r.code == ExitStatus.UNSTABLE and "NOT MET" in r.out
    suite = ET.parse(junit).getroot().find("testsuite")
    assert suite is not None and suite.get("failures") == "1"
    r = cli(capsys, "sweep", spec, "-f", "markdown", "--min-stable-fraction", "0.9")
    assert r.code == ExitStatus.UNSTABLE and r.out.startswith("### ggstab sweep")
    assert r"stable for spacecraft.components.boom.length\_m from 4 to 8" in r.out


def test_monte_carlo_requirement_uses_the_lower_confidence_bound(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    spec = write(tmp_path, "mc.toml", MC_SPEC.format(samples=400, seed=5))
    s = json.loads(cli(capsys, "sweep", spec, "-f", "json").out)
    frac, (lo, _) = s["stable_fraction"], s["stable_fraction_ci95"]
    threshold = (frac + lo) / 2  # above the lower bound, below the point estimate
    r = cli(capsys, "sweep", spec, "--min-stable-fraction", f"{threshold}", "-f", "json")
    assert r.code == ExitStatus.UNSTABLE and json.loads(r.out)["requirement"]["met"] is False


def test_rows_to_stdout_and_parquet(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    spec = rod_spec(tmp_path)
    r = cli(capsys, "sweep", spec, "-o", "-")
    assert r.code == ExitStatus.OK and len(list(csv.DictReader(io.StringIO(r.out)))) == 30
    pq = pytest.importorskip("pyarrow.parquet")
    out = tmp_path / "rows.parquet"
    assert cli(capsys, "sweep", spec, "-o", out, "--chunk-size", "10").code == ExitStatus.OK
    table = pq.read_table(out).to_pydict()
    assert table["case"] == list(range(30))
    assert table["region"][-1] == "lagrange"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        # With the rows on stdout no summary is printed: a table format asked for did nothing.
        (("-o", "-", "-f", "table"), "--format: does nothing here; --out - puts the rows"),
        # --only runs one case in a chunk of its own: a chunk size did nothing.
        (("--only", "3", "--chunk-size", "10"), "--chunk-size: does nothing here; --only"),
    ],
)
def test_options_that_would_do_nothing_are_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, args: tuple[str, ...], message: str
) -> None:
    r = cli(capsys, "sweep", rod_spec(tmp_path), *args)
    assert r.code == ExitStatus.USAGE and r.out == ""
    assert r.err.replace("\n", " ").startswith(f"error: {message}"), r.err


def test_overlay_on_the_map(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    rows = tmp_path / "rows.csv"
    assert cli(capsys, "sweep", rod_spec(tmp_path), "-o", rows).code == ExitStatus.OK
    mc = tmp_path / "mc.csv"
    write(tmp_path, "mc.toml", MC_SPEC.format(samples=300, seed=1))
    cli(capsys, "sweep", tmp_path / "mc.toml", "-o", mc)
    from ggstab.cli.map.k_plane import _tracks

    curve, cloud = _tracks([str(rows), str(mc)], [])
    assert curve.curve and not cloud.curve
    assert len(curve.k_y) == 30 and len(cloud.k_y) == 300
    assert (curve.cases, curve.stable_cases) == (30, 17)
    png = tmp_path / "m.png"
    assert (
        cli(capsys, "map", "-o", png, "-n", "50", "--overlay", rows, "--overlay", mc).code
        == ExitStatus.OK
    )
    assert png.read_bytes().startswith(b"\x89PNG")
    bad = write(tmp_path, "bad.csv", "a,b\n1,2\n")
    r = cli(capsys, "map", "-o", tmp_path / "x.png", "--overlay", bad)
    assert r.code == ExitStatus.USAGE and "no column k_Y, k_R, stable" in r.err


def spec_issues(tmp_path: Path, body: str, base: str = ROD_BASE) -> list[str]:
    write(tmp_path, "base.toml", base)
    path = write(tmp_path, "spec.toml", body)
    with pytest.raises(ConfigError) as info:
        load_spec(path)
    return [str(i) for i in info.value.issues]


def test_refused_spec_numbers_are_shown_exactly(tmp_path: Path) -> None:
    # low and high one part in 1e9 apart were "got 1 and 1" (%g keeps 6 digits).
    body = (
        '[sweep]\nmode = "monte-carlo"\nsamples = 10\nbase = "base.toml"\n'
        '[[sweep.parameters]]\npath = "spacecraft.components.boom.length_m"\n'
        'distribution = "uniform"\nlow = 1.000000002\nhigh = 1.000000001\n'
    )
    [issue] = spec_issues(tmp_path, body)
    assert issue == (
        "sweep.parameters[0]: uniform needs low < high, got 1.000000002 and 1.000000001"
    )


def test_bad_paths_suggest_valid_ones(tmp_path: Path) -> None:
    (issue,) = spec_issues(
        tmp_path,
        """
[sweep]
base = "base.toml"
[[sweep.parameters]]
path = "spacecraft.components.boom.lenght_m"
values = [1.0]
""",
    )
    assert issue.startswith(
        "sweep.parameters[0].path: unknown path "
        '"spacecraft.components.boom.lenght_m"; did you mean '
        '"spacecraft.components.boom.length_m"? (numbers this base can '
        "vary: spacecraft.components.bus.mass_kg, "
    )


@pytest.mark.parametrize(
    ("param", "message"),
    [
        ("values = []", "sweep.parameters[0].values: empty: give at least one value"),
        (
            "range = { start = 3.0, stop = 1.0, num = 5 }",
            "sweep.parameters[0].range: empty or reversed: start = 3, stop = 1; "
            "expected start < stop",
        ),
        (
            "range = { start = 1.0, stop = 3.0, num = 0 }",
            "sweep.parameters[0].range.num: expected at least 1, got 0",
        ),
        (
            'range = { start = 0.0, stop = 3.0, num = 4, scale = "log" }',
            "sweep.parameters[0].range.start: a log range needs start > 0, got 0",
        ),
        (
            "range = { start = -1.0, stop = 3.0, num = 5 }",
            "sweep.parameters[0]: spacecraft.components.boom.length_m must be > 0, but the values "
            "reach -1",
        ),
        (
            'values = [1.0]\ndistribution = "normal"',
            "sweep.parameters[0].distribution: grid parameters take values or a range; "
            'distributions need mode = "monte-carlo"',
        ),
        ("", "sweep.parameters[0]: give exactly one of values or range"),
        ('values = ["a"]', 'sweep.parameters[0].values[0]: expected a number, got "a" (a string)'),
    ],
)
def test_bad_grid_parameters(tmp_path: Path, param: str, message: str) -> None:
    issues = spec_issues(
        tmp_path,
        f"""
[sweep]
base = "base.toml"
[[sweep.parameters]]
path = "spacecraft.components.boom.length_m"
{param}
""",
    )
    assert issues == [message]


@pytest.mark.parametrize(
    ("param", "message"),
    [
        (
            'distribution = "normal"\nstd = -1.0',
            "sweep.parameters[0].std: expected a spread > 0, got -1",
        ),
        (
            'distribution = "normal"',
            "sweep.parameters[0]: normal needs exactly one of std or rel_std",
        ),
        (
            'distribution = "uniform"\nlow = 2.0\nhigh = 1.0',
            "sweep.parameters[0]: uniform needs low < high, got 2 and 1",
        ),
        (
            'distribution = "uniform"',
            "sweep.parameters[0]: uniform needs low and high, or rel_half_width",
        ),
        (
            'distribution = "normal"\nstd = 1.0\nlow = 0.0',
            "sweep.parameters[0].low: normal does not take low; it takes mean (default: the base "
            'value) and std or rel_std; for bounds use distribution = "truncnormal"',
        ),
        (
            'distribution = "truncnormal"\nstd = 1.0\nlow = 5.0\nhigh = 1.0',
            "sweep.parameters[0]: truncnormal needs low < high, got 5 and 1",
        ),
        (
            "values = [1.0]",
            "sweep.parameters[0].values: monte-carlo parameters take a "
            "distribution, not values or a range",
        ),
        (
            'distribution = "gauss"',
            "sweep.parameters[0].distribution: expected one of 'normal', "
            "'uniform' or 'truncnormal', got \"gauss\" (a string)",
        ),
    ],
)
def test_bad_distributions(tmp_path: Path, param: str, message: str) -> None:
    issues = spec_issues(
        tmp_path,
        f"""
[sweep]
base = "base.toml"
mode = "monte-carlo"
samples = 10
[[sweep.parameters]]
path = "spacecraft.components.bus.mass_kg"
{param}
""",
    )
    assert issues == [message]


def test_bad_spec_structure(tmp_path: Path) -> None:
    assert spec_issues(
        tmp_path,
        """
[sweep]
base = "base.toml"
mode = "monte-carlo"
[[sweep.parameters]]
path = "spacecraft.components.bus.mass_kg"
distribution = "normal"
rel_std = 0.1
""",
    ) == ["sweep.samples: monte-carlo needs samples >= 1, got None"]
    assert spec_issues(
        tmp_path,
        """
[sweep]
mode = "zip"
base = "base.toml"
[[sweep.parameters]]
path = "spacecraft.components.bus.mass_kg"
values = [1.0, 2.0]
[[sweep.parameters]]
path = "spacecraft.components.boom.length_m"
values = [1.0]
[[sweep.parameters]]
path = "spacecraft.components.boom.length_m"
values = [2.0]
""",
    ) == [
        "sweep.parameters: path spacecraft.components.boom.length_m is given more than once",
        "sweep.parameters: zip needs parameters of equal length, got "
        "spacecraft.components.bus.mass_kg: 2, spacecraft.components.boom.length_m: 1",
    ]
    assert spec_issues(
        tmp_path, "[sweep]\n[[sweep.parameters]]\npath = 'x'\nvalues = [1.0]\n"
    ) == [
        "sweep.base: give the base spacecraft either as sweep.base = "
        '"config.toml" or as an inline [base] table (not both)'
    ]
    assert spec_issues(tmp_path, "[sweep]\nbase = 'base.toml'\nparameters = []\n") == [
        "sweep.parameters: expected at least 1 entry, got 0"
    ]


def test_base_errors_name_their_file(tmp_path: Path) -> None:
    write(tmp_path, "base.toml", "[spacecraft]\ninertia_kg_m2 = [1.0, 2.0]\n")
    spec = write(
        tmp_path,
        "spec.toml",
        "[sweep]\nbase = 'base.toml'\n[[sweep.parameters]]\npath = 'x'\nvalues = [1.0]\n",
    )
    with pytest.raises(ConfigError) as info:
        load_spec(spec)
    assert info.value.source == str(tmp_path / "base.toml")
    inline = write(
        tmp_path,
        "inline.toml",
        "[sweep]\n[[sweep.parameters]]\npath = 'x'\n"
        "values = [1.0]\n[base.spacecraft]\n"
        "inertia_kg_m2 = [1.0, -2.0, 2.0]\n",
    )
    with pytest.raises(ConfigError) as info:
        load_spec(inline)
    assert [str(i) for i in info.value.issues] == [
        "base.spacecraft.inertia_kg_m2[1]: expected a number > 0 (kg m^2), got -2.0"
    ]


def test_case_limit_and_bad_input_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import ggstab.sweep.spec as spec_module

    spec = rod_spec(tmp_path)
    monkeypatch.setattr(spec_module, "MAX_CASES", 10)
    r = cli(capsys, "sweep", spec)
    assert r.code == ExitStatus.USAGE and "30 cases exceed the limit of 10" in r.err
    assert cli(capsys, "sweep", spec, "--force", "-f", "json").code == ExitStatus.OK
    monkeypatch.undo()
    r = cli(capsys, "sweep", tmp_path / "missing.toml")
    assert r.code == ExitStatus.USAGE and "no such file" in r.err
    r = cli(capsys, "sweep", spec, "-o", tmp_path / "rows.xlsx")
    assert r.code == ExitStatus.USAGE and "rows are written as .csv or .parquet" in r.err
    r = cli(capsys, "sweep", spec, "-o", spec)
    assert r.code == ExitStatus.USAGE and "is also an input file" in r.err


def test_failed_run_leaves_no_partial_rows(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import ggstab.sweep.chunks as run_module  # where chunks are evaluated

    real = run_module.evaluate
    calls = []

    def flaky(spec: object, values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        calls.append(len(next(iter(values.values()))))
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(spec, values)  # type: ignore[arg-type]

    monkeypatch.setattr(run_module, "evaluate", flaky)
    spec = rod_spec(tmp_path)
    has_pyarrow = importlib.util.find_spec("pyarrow") is not None
    for name in ("rows.csv", "rows.parquet") if has_pyarrow else ("rows.csv",):
        calls.clear()
        r = cli(capsys, "sweep", spec, "-o", tmp_path / name, "--chunk-size", "10")
        gc.collect()  # a Parquet writer left open would complain from its finalizer
        assert r.code == ExitStatus.INTERRUPTED and calls == [
            10,
            10,
        ]  # memory bounded by the chunk
        assert "Traceback" not in r.err and r.err.strip() == "interrupted"
        assert sorted(p.name for p in tmp_path.iterdir()) == ["base.toml", "spec.toml"]


def test_shipped_sweep_specs(capsys: pytest.CaptureFixture[str]) -> None:
    r = cli(capsys, "sweep", REPO / "configs/sweeps/boom-length.toml", "-f", "json")
    s = json.loads(r.out)
    assert r.code == ExitStatus.OK and s["stable_intervals"][0]["to"] == 3.0
    assert 0.2 < s["stable_intervals"][0]["from"] < 0.35
    r = cli(capsys, "sweep", REPO / "configs/sweeps/mc-inertia-5pct.toml", "-f", "json")
    s = json.loads(r.out)
    assert r.code == ExitStatus.UNSTABLE  # about 78 % stable against a 95 % requirement
    assert 0.75 < s["stable_fraction"] < 0.81


def test_sweep_of_orbit_and_tensor_entries(tmp_path: Path) -> None:
    spec = load_spec(
        write(
            tmp_path,
            "t.toml",
            """
[sweep]
[base.spacecraft]
inertia_tensor_kg_m2 = [[96.0, -3.0, 4.0], [-3.0, 110.0, 1.0], [4.0, 1.0, 22.0]]
[base.orbit]
altitude_km = 500.0
[[sweep.parameters]]
path = "spacecraft.inertia_tensor_kg_m2[1][0]"
values = [-3.0, 0.0, 3.0]
""",
        )
    )
    assert spec.parameters[0].path.text == "spacecraft.inertia_tensor_kg_m2[0][1]"
    s = summary_record(run_sweep(spec))
    assert s["stable_cases"] == 3
    alt = load_spec(
        write(
            tmp_path,
            "o.toml",
            """
[sweep]
[base.spacecraft]
inertia_kg_m2 = [95.0, 110.0, 20.0]
[base.orbit]
altitude_km = 500.0
[[sweep.parameters]]
path = "orbit.altitude_km"
values = [400.0, 800.0]
""",
        )
    )
    from ggstab.sweep.evaluate import evaluate

    cols = evaluate(alt, {"orbit.altitude_km": np.array([400.0, 800.0])})
    mu, r_earth = 398600.4418e9, 6378.1363e3  # [m^3/s^2], [m]
    np.testing.assert_allclose(
        cols["omega_rad_s"], np.sqrt(mu / (r_earth + np.array([4e5, 8e5])) ** 3), rtol=1e-14
    )


def test_intervals_need_ordered_values_and_name_their_region(tmp_path: Path) -> None:
    base = "[sweep]\n[base.spacecraft]\ninertia_kg_m2 = [100.0, 110.0, 50.0]\n"
    param = '[[sweep.parameters]]\npath = "spacecraft.inertia_kg_m2[2]"\n'
    unordered = write(tmp_path, "u.toml", base + param + "values = [120.0, 50.0, 105.0, 60.0]\n")
    s = summary_record(run_sweep(load_spec(unordered)))
    assert s["stable_intervals"] == []  # meaningless along an unordered list
    # still reported, case by case: 120 -> 50 crosses two boundaries (110 and 100)
    assert len(s["crossings"]) == 4
    descending = write(tmp_path, "d.toml", base + param + "values = [120.0, 60.0, 20.0, 5.0]\n")
    (iv,) = summary_record(run_sweep(load_spec(descending)))["stable_intervals"]
    assert iv["from"] == pytest.approx(10.0, rel=1e-7) and iv["to"] == pytest.approx(100.0)
    assert iv["region"] == "lagrange"


def test_monte_carlo_values_do_not_depend_on_the_sample_count(tmp_path: Path) -> None:
    from ggstab.sweep.sampling import case_values

    small = load_spec(write(tmp_path, "a.toml", MC_SPEC.format(samples=3, seed=9)))
    large = load_spec(write(tmp_path, "b.toml", MC_SPEC.format(samples=70_000, seed=9)))
    a, b = case_values(small, 0, 3), case_values(large, 0, 3)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])


def test_truncnormal_far_in_the_upper_tail(tmp_path: Path) -> None:
    from scipy.stats import truncnorm

    from ggstab.sweep.sampling import draw
    from ggstab.sweep.spec import Distribution

    rng = np.random.default_rng(0)
    d = Distribution("truncnormal", mean=0.1, std=0.01, low=0.185, high=0.2)  # 8.5-10 sigma
    x = draw(d, rng, 100_000)
    want = truncnorm.mean(8.5, 10.0, loc=0.1, scale=0.01)
    assert x.mean() == pytest.approx(want, abs=5e-5) and x.min() >= 0.185
    issues = spec_issues(
        tmp_path,
        """
[sweep]
base = "base.toml"
mode = "monte-carlo"
samples = 10
[[sweep.parameters]]
path = "spacecraft.components.bus.mass_kg"
distribution = "truncnormal"
std = 0.1
low = 30.0
high = 40.0
""",
    )
    assert issues == [
        "sweep.parameters[0]: truncnormal window [30, 40] has probability 0 "
        "under normal(mean = 20, std = 0.1); check the bounds"
    ]


def test_invalid_variants_have_no_moments(tmp_path: Path) -> None:
    spec = load_spec(rod_spec(tmp_path))
    from ggstab.sweep.evaluate import evaluate

    cols = evaluate(spec, {"spacecraft.components.boom.length_m": np.array([-1.0, 2.0])})
    assert cols["valid"].tolist() == [False, True]
    assert np.isnan(cols["I1_kg_m2"][0]) and np.isfinite(cols["I1_kg_m2"][1])


def test_spec_level_typos_and_a_config_given_as_spec(tmp_path: Path) -> None:
    issues = spec_issues(
        tmp_path,
        """
[sweep]
base = "base.toml"
mdoe = "grid"
[[sweep.parameters]]
path = "spacecraft.components.boom.length_m"
values = [1.0]
[requirment]
all_stable = true
""",
    )
    assert issues == [
        "sweep.mdoe: unknown key; did you mean 'mode'? (allowed here: name, base, mode, "
        "samples, seed, parameters)",
        "requirment: unknown key; did you mean [requirement]? (allowed here: "
        "schema_version, sweep, base, requirement, simulation)",
    ]
    write(tmp_path, "cfg.toml", ROD_BASE)
    with pytest.raises(ConfigError, match="this is a spacecraft config, not a sweep spec"):
        load_spec(tmp_path / "cfg.toml")
    assert spec_issues(
        tmp_path,
        "[sweep]\nbase = 'nothere.toml'\n[[sweep.parameters]]\npath = 'x'\nvalues = [1.0]\n",
    ) == [
        f'sweep.base: "nothere.toml" is not a file (looked for {tmp_path / "nothere.toml"}); '
        "the path is relative to the spec"
    ]
    assert spec_issues(
        tmp_path,
        "[sweep]\nbase = 'base.toml'\nmode = 'monte-carlo'\n"
        "samples = 1e9\n[[sweep.parameters]]\npath = 'x'\n"
        "distribution = 'normal'\nstd = 1.0\n",
    ) == ["sweep.samples: expected a whole number, got 1000000000.0"]


def test_bad_spec_still_writes_junit(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    spec = write(
        tmp_path,
        "bad.toml",
        "[sweep]\nbase = 'nothere.toml'\n[[sweep.parameters]]\npath = 'x'\nvalues = [1.0]\n",
    )
    junit = tmp_path / "j.xml"
    r = cli(capsys, "sweep", spec, "--junit", junit)
    assert r.code == ExitStatus.USAGE
    suite = ET.parse(junit).getroot().find("testsuite")
    assert suite is not None and suite.get("errors") == "1"
