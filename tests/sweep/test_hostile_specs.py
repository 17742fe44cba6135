"""`ggstab sweep` against hostile or careless specs: exit 2 with a clear message, never 70.

Also: outputs are committed together, and ranges never exist whole (memory follows the
chunk, and the case count is known before any array is built).
"""

from __future__ import annotations

import json
import math
import os
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
from helpers import REPO, ROD_BASE, cli, write

from ggstab.errors import ConfigError, OutputError
from ggstab.exitcodes import ExitStatus
from ggstab.sweep.load import load_spec

# Principal moments with no zero and no equal pair.
BASE = """
[spacecraft]
inertia_kg_m2 = [104.0, 110.0, 70.0]
"""


MC_HEAD = """
[sweep]
base = "base.toml"
mode = "monte-carlo"
samples = {samples}
seed = 1
[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[0]"
"""


def spec_file(tmp_path: Path, body: str, base: str = BASE) -> Path:
    write(tmp_path, "base.toml", base)
    return write(tmp_path, "spec.toml", body)


def issues_of(path: Path) -> list[str]:
    with pytest.raises(ConfigError) as info:
        load_spec(path)
    return [str(i) for i in info.value.issues]


def mc_issues(tmp_path: Path, param: str, samples: int = 10) -> list[str]:
    return issues_of(spec_file(tmp_path, MC_HEAD.format(samples=samples) + param))


# --- defect 6: truncnormal bounds, non-finite numbers in JSON, outputs together ---------


def test_truncnormal_without_bounds_is_refused_and_writes_nothing(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    spec = spec_file(
        tmp_path,
        MC_HEAD.format(samples=10) + 'distribution = "truncnormal"\nrel_std = 0.05\n',
    )
    r = cli(capsys, "sweep", spec, "-o", tmp_path / "rows.csv", "--summary", tmp_path / "s.json")
    assert r.code == ExitStatus.USAGE, r.err
    assert (
        "sweep.parameters[0]: truncnormal needs low, high or both (without bounds it is "
        'distribution = "normal")'
    ) in r.err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["base.toml", "spec.toml"]


def test_one_sided_truncnormal_writes_its_open_bound_as_null(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    spec = spec_file(
        tmp_path,
        MC_HEAD.format(samples=500)
        + 'distribution = "truncnormal"\nrel_std = 0.05\nlow = 100.0\n',
    )
    rows = tmp_path / "rows.csv"
    r = cli(capsys, "sweep", spec, "-o", rows, "-f", "json")
    assert r.code == ExitStatus.OK, r.err
    summary = json.loads(r.out)
    assert summary["parameters"][0]["distribution"] == {
        "kind": "truncnormal",
        "mean": 104.0,
        "std": pytest.approx(5.2),
        "low": 100.0,
        "high": None,
    }
    assert json.loads((tmp_path / "rows.csv.json").read_text()) == summary
    drawn = [float(line.split(",")[1]) for line in rows.read_text().splitlines()[1:]]
    assert len(drawn) == 500 and min(drawn) >= 100.0 and all(map(math.isfinite, drawn))


def test_an_open_truncnormal_bound_never_draws_an_infinity() -> None:
    from ggstab.sweep.sampling import draw
    from ggstab.sweep.spec import Distribution

    class LowestDraw:
        """A generator whose uniform draws all land on the lower end of the interval."""

        def uniform(self, low: float, high: float, size: int) -> np.ndarray:
            return np.full(size, low)

    for d in (
        Distribution("truncnormal", mean=1.0, std=0.1, high=2.0),  # open below
        Distribution("truncnormal", mean=1.0, std=0.1, low=1.5),  # open above
    ):
        x = draw(d, LowestDraw(), 4)  # type: ignore[arg-type]
        assert np.all(np.isfinite(x)) and np.all((x >= d.low) & (x <= d.high))


def _failing_junit(summary: object) -> str:
    raise OutputError("j.xml: simulated failure while building the JUnit report")


def test_outputs_are_committed_together_or_not_at_all(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = spec_file(tmp_path, MC_HEAD.format(samples=50) + 'distribution = "normal"\nstd = 1.0\n')
    out = tmp_path / "out"
    out.mkdir()
    paths = [out / "rows.csv", out / "rows.csv.json", out / "s.json", out / "j.xml"]
    for p in paths:
        p.write_text(f"previous {p.name}\n")
    import ggstab.output.sweep.sweep_report as report

    monkeypatch.setattr(report, "summary_junit", _failing_junit)
    args = ("-o", paths[0], "--summary", paths[2], "--junit", paths[3])
    r = cli(capsys, "sweep", spec, *args)
    assert r.code == ExitStatus.USAGE and "simulated failure" in r.err
    assert [p.read_text() for p in paths] == [f"previous {p.name}\n" for p in paths]
    assert sorted(os.listdir(out)) == sorted(p.name for p in paths)  # no temporary left
    monkeypatch.undo()
    assert cli(capsys, "sweep", spec, *args).code == ExitStatus.OK
    assert json.loads(paths[1].read_text()) == json.loads(paths[2].read_text())
    assert paths[0].read_text().startswith("case,") and "<testsuite" in paths[3].read_text()


def test_a_failure_after_the_rows_leaves_no_rows(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = spec_file(tmp_path, MC_HEAD.format(samples=50) + 'distribution = "normal"\nstd = 1.0\n')
    from ggstab.sweep.summary import Summary

    def broken(self: object) -> list[object]:
        raise OutputError("simulated failure while building the summary")

    monkeypatch.setattr(Summary, "stable_intervals", broken)
    r = cli(capsys, "sweep", spec, "-o", tmp_path / "rows.csv", "--junit", tmp_path / "j.xml")
    assert r.code == ExitStatus.USAGE
    assert sorted(p.name for p in tmp_path.iterdir()) == ["base.toml", "spec.toml"]


def test_crossing_between_values_near_the_float_limit_is_valid_json(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # b - a overflows: the bisection point must still be finite.
    spec = spec_file(
        tmp_path,
        """
[sweep]
base = "base.toml"
mode = "zip"
[[sweep.parameters]]
path = "spacecraft.components.boom.length_m"
values = [1.0, 8.0]
[[sweep.parameters]]
path = "spacecraft.components.bus.orientation_deg[0]"
values = [-1.7e308, 1.7e308]
""",
        base=ROD_BASE,
    )
    r = cli(capsys, "sweep", spec, "-f", "json")
    assert r.code == ExitStatus.OK, r.err
    crossings = json.loads(r.out)["crossings"]
    assert crossings and all(
        isinstance(v, float) and math.isfinite(v) for c in crossings for v in c["at"].values()
    )


# --- defect 7: the case count before any array; memory follows the chunk ---------------

RANGE_SPEC = """
[sweep]
base = "base.toml"
[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[0]"
range = {{ start = 100.0, stop = 108.0, num = {num} }}
"""


@pytest.mark.parametrize("num", [10**12, 20_000_000])
def test_a_huge_range_is_counted_not_built(tmp_path: Path, num: int) -> None:
    spec_path = spec_file(tmp_path, RANGE_SPEC.format(num=num))
    load_spec(spec_path)  # warm caches (imports, pydantic) outside the measurement
    tracemalloc.start()
    try:
        spec = load_spec(spec_path)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert spec.n_cases == num
    assert peak < 2_000_000, f"loading allocated {peak} bytes"


def test_a_huge_range_is_refused_without_force(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    r = cli(capsys, "sweep", spec_file(tmp_path, RANGE_SPEC.format(num=10**12)))
    assert r.code == ExitStatus.USAGE
    assert "1000000000000 cases exceed the limit of 10000000; pass --force" in r.err


def test_memory_follows_the_chunk_for_a_billion_values(tmp_path: Path) -> None:
    from ggstab.sweep.sampling import case_values

    n = 10**9
    spec = load_spec(
        spec_file(
            tmp_path,
            f"""
[sweep]
base = "base.toml"
mode = "zip"
[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[0]"
range = {{ start = 100.0, stop = 108.0, num = {n} }}
[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[2]"
range = {{ start = 60.0, stop = 80.0, num = {n}, scale = "log" }}
""",
        )
    )
    tracemalloc.start()
    try:
        v = case_values(spec, n - 1000, n)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 200_000, f"a 1000-case chunk allocated {peak} bytes"
    assert v["spacecraft.inertia_kg_m2[0]"][-1] == 108.0
    assert v["spacecraft.inertia_kg_m2[2]"][-1] == 80.0
    assert np.all(np.diff(v["spacecraft.inertia_kg_m2[0]"]) > 0)


def test_a_grid_past_the_int64_index_is_indexed_from_the_spec(tmp_path: Path) -> None:
    from ggstab.sweep.sampling import case_values

    param = '[[sweep.parameters]]\npath = "spacecraft.inertia_kg_m2[{i}]"\n'
    rng = "range = {{ start = {a}, stop = {b}, num = 1000000 }}\n"
    body = '[sweep]\nbase = "base.toml"\n' + "".join(
        param.format(i=i) + rng.format(a=a, b=a + 1.0) for i, a in enumerate((100, 110, 70))
    )
    spec = load_spec(spec_file(tmp_path, body))
    assert spec.n_cases == 10**18
    last = case_values(spec, 10**18 - 2, 10**18)
    assert [v.tolist() for v in last.values()] == [
        [101.0, 101.0],
        [111.0, 111.0],
        [pytest.approx(71.0 - 1.0 / 999_999), 71.0],
    ]


@pytest.mark.parametrize(
    ("start", "stop", "num", "scale"),
    [
        (0.5, 8.0, 76, "linear"),
        (-3.0, 7.25, 1001, "linear"),
        (1.0, 1.0 + 2e-16, 7, "linear"),
        (0.0, 5e-324, 3, "linear"),  # numpy's subnormal-step branch
        (2.5, 2.5, 1, "linear"),
        (1e-3, 1e3, 1001, "log"),
        (0.3, 9.7, 37, "log"),
        (7.0, 7.0, 1, "log"),
    ],
)
def test_lazy_ranges_hold_exactly_what_numpy_would(
    start: float, stop: float, num: int, scale: str
) -> None:
    from ggstab.sweep.spec import ValueRange

    want = (np.geomspace if scale == "log" else np.linspace)(start, stop, num)
    got = ValueRange(start, stop, num, scale).at(np.arange(num))
    np.testing.assert_array_equal(got, want)
    # and any subset, in any order
    idx = np.array([num - 1, 0, num // 2])
    np.testing.assert_array_equal(ValueRange(start, stop, num, scale).at(idx), want[idx])


def test_running_out_of_memory_is_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import ggstab.sweep.chunks as run_module  # where chunks are evaluated

    def no_memory(spec: object, values: object) -> None:
        raise MemoryError

    monkeypatch.setattr(run_module, "evaluate", no_memory)
    r = cli(capsys, "sweep", spec_file(tmp_path, RANGE_SPEC.format(num=5)), "--chunk-size", "7")
    assert r.code == ExitStatus.USAGE
    assert "not enough memory for chunks of 7 cases; pass a smaller --chunk-size" in r.err


# --- defect 12: values reported as given; keys a distribution does not take -----------


def test_rel_std_is_reported_as_given(tmp_path: Path) -> None:
    assert mc_issues(tmp_path, 'distribution = "normal"\nrel_std = -0.05\n') == [
        "sweep.parameters[0].rel_std: expected a spread > 0, got -0.05"
    ]


@pytest.mark.parametrize(
    ("param", "message"),
    [
        (
            'distribution = "uniform"\nlow = 100.0\nhigh = 108.0\nstd = 1.0',
            "sweep.parameters[0].std: uniform does not take std; it takes low and high, "
            "or rel_half_width",
        ),
        (
            'distribution = "uniform"\nrel_half_width = 0.1\nmean = 3.0',
            "sweep.parameters[0].mean: uniform does not take mean; it takes low and high, "
            "or rel_half_width",
        ),
        (
            'distribution = "uniform"\nrel_half_width = 0.1\nrel_std = 0.1',
            "sweep.parameters[0].rel_std: uniform does not take rel_std; it takes low and "
            "high, or rel_half_width",
        ),
        (
            'distribution = "normal"\nstd = 1.0\nrel_half_width = 0.1',
            "sweep.parameters[0].rel_half_width: normal does not take rel_half_width; it "
            "takes mean (default: the base value) and std or rel_std",
        ),
        (
            'distribution = "normal"\nstd = 1.0\nhigh = 120.0',
            "sweep.parameters[0].high: normal does not take high; it takes mean (default: "
            'the base value) and std or rel_std; for bounds use distribution = "truncnormal"',
        ),
        (
            'distribution = "truncnormal"\nstd = 1.0\nlow = 90.0\nrel_half_width = 0.1',
            "sweep.parameters[0].rel_half_width: truncnormal does not take rel_half_width; "
            "it takes mean (default: the base value), std or rel_std, and low and/or high",
        ),
    ],
)
def test_keys_a_distribution_does_not_take_are_errors(
    tmp_path: Path, param: str, message: str
) -> None:
    assert mc_issues(tmp_path, param) == [message]


def test_every_stray_key_is_named(tmp_path: Path) -> None:
    assert mc_issues(
        tmp_path, 'distribution = "uniform"\nlow = 1.0\nhigh = 2.0\nmean = 3.0\nstd = 1.0\n'
    ) == [
        "sweep.parameters[0].mean: uniform does not take mean; it takes low and high, "
        "or rel_half_width",
        "sweep.parameters[0].std: uniform does not take std; it takes low and high, "
        "or rel_half_width",
    ]


# --- attacks: each is exit 2 with a clear message ------------------------------------


@pytest.mark.parametrize(
    ("param", "message"),
    [
        (
            'distribution = "uniform"\nlow = -1.7e308\nhigh = 1.7e308',
            "sweep.parameters[0]: uniform from -1.7e308 to 1.7e308 spans more than the "
            "largest float; narrow it",
        ),
        (
            'distribution = "uniform"\nrel_half_width = 1e308',
            "sweep.parameters[0].rel_half_width: rel_half_width = 1e308 of the base value "
            "104 gives too wide a window; give low and high",
        ),
        (
            'distribution = "normal"\nmean = 1e308\nrel_std = 10.0',
            "sweep.parameters[0].rel_std: rel_std = 10 of the mean 1e308 gives a spread of "
            "inf; give std",
        ),
        (
            'distribution = "normal"\nmean = 0.0\nrel_std = 0.1',
            "sweep.parameters[0].rel_std: rel_std = 0.1 of the mean 0 gives a spread of 0; "
            "give std",
        ),
        (
            'distribution = "normal"\nstd = nan',
            "sweep.parameters[0].std: expected a finite number, got nan",
        ),
    ],
)
def test_distribution_numbers_out_of_float_range(tmp_path: Path, param: str, message: str) -> None:
    assert mc_issues(tmp_path, param) == [message]


@pytest.mark.parametrize(
    ("head", "message"),
    [
        ("samples = 0", "sweep.samples: monte-carlo needs samples >= 1, got 0"),
        ("samples = -5", "sweep.samples: monte-carlo needs samples >= 1, got -5"),
        ("samples = 5\nseed = -1", "sweep.seed: expected >= 0, got -1"),
        (
            f"samples = {2**70}",
            f"sweep.samples: {2**70} cases; a sweep numbers its cases as 64-bit integers, "
            f"so it can have at most {2**63 - 1}",
        ),
    ],
)
def test_bad_samples_and_seeds(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, head: str, message: str
) -> None:
    body = (
        '[sweep]\nbase = "base.toml"\nmode = "monte-carlo"\n'
        + head
        + '\n[[sweep.parameters]]\npath = "spacecraft.inertia_kg_m2[0]"\n'
        'distribution = "normal"\nstd = 1.0\n'
    )
    spec = spec_file(tmp_path, body)
    r = cli(capsys, "sweep", spec, "--force")
    assert r.code == ExitStatus.USAGE and message in r.err


def test_a_seed_beyond_64_bits_is_used_as_given(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    seed = 2**100 + 7
    body = MC_HEAD.format(samples=20).replace("seed = 1", f"seed = {seed}")
    r = cli(
        capsys,
        "sweep",
        spec_file(tmp_path, body + 'distribution = "normal"\nstd = 1.0\n'),
        "-f",
        "json",
    )
    assert r.code == ExitStatus.OK and json.loads(r.out)["seed"] == seed


@pytest.mark.parametrize(
    ("param", "message"),
    [
        ("values = []", "sweep.parameters[0].values: empty: give at least one value"),
        (
            "values = [nan, 1.0]",
            "sweep.parameters[0].values[0]: expected a finite number, got nan",
        ),
        (
            'range = { start = 0.0, stop = 3.0, num = 4, scale = "log" }',
            "sweep.parameters[0].range.start: a log range needs start > 0, got 0",
        ),
        (
            'range = { start = -2.0, stop = 3.0, num = 4, scale = "log" }',
            "sweep.parameters[0].range.start: a log range needs start > 0, got -2",
        ),
        (
            "range = { start = -1.7e308, stop = 1.7e308, num = 3 }",
            "sweep.parameters[0].range: start = -1.7e308 to stop = 1.7e308 spans more than "
            "the largest float; narrow the range",
        ),
        (
            f"range = {{ start = 1.0, stop = 2.0, num = {10**23} }}",
            f"sweep.parameters: {10**23} cases; a sweep numbers its cases as 64-bit integers, "
            f"so it can have at most {2**63 - 1}",
        ),
    ],
)
def test_bad_grid_values(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, param: str, message: str
) -> None:
    body = (
        '[sweep]\nbase = "base.toml"\n[[sweep.parameters]]\npath = "spacecraft.inertia_kg_m2[1]"\n'
    )
    r = cli(capsys, "sweep", spec_file(tmp_path, body + param + "\n"), "--force")
    assert r.code == ExitStatus.USAGE and message in r.err


def _base_spec(tmp_path: Path, base: str) -> Path:
    return write(
        tmp_path,
        "spec.toml",
        f"[sweep]\nbase = {json.dumps(base)}\n[[sweep.parameters]]\n"
        'path = "spacecraft.inertia_kg_m2[0]"\nvalues = [100.0]\n',
    )


def test_base_that_cannot_be_a_config(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    (tmp_path / "adir").mkdir()
    os.mkfifo(tmp_path / "afifo")
    write(tmp_path, "other.toml", "[sweep]\nbase = 'spec.toml'\n")
    write(tmp_path, "design.toml", "[problem]\nbase = 'spec.toml'\n")
    cases = {
        "adir": f'"adir" is a directory (looked for {tmp_path / "adir"}); give the base config',
        "afifo": f'"afifo" is not a regular file (looked for {tmp_path / "afifo"})',
        "spec.toml": '"spec.toml" is this spec itself; give the spacecraft config',
        "./spec.toml": '"./spec.toml" is this spec itself',
        "other.toml": '"other.toml" is a sweep spec, not a spacecraft config',
        "design.toml": '"design.toml" is a design spec, not a spacecraft config',
        "a\u0000b.toml": '"a\\u0000b.toml" is not a file',
        "\u001b[31mred.toml": '"\\u001b[31mred.toml" is not a file',
    }
    for base, message in cases.items():
        r = cli(capsys, "sweep", _base_spec(tmp_path, base))
        assert r.code == ExitStatus.USAGE, (base, r.err)
        assert f"sweep.base: {message}" in r.err, (base, r.err)


def test_paths_with_odd_characters(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    write(tmp_path, "base.toml", BASE)
    for path in ("", "spacecraft.inertia_kg_m2[99999999999999999999]", "[bold]x[/]\n", "é.ü"):
        spec = write(
            tmp_path,
            "spec.toml",
            f'[sweep]\nbase = "base.toml"\n[[sweep.parameters]]\npath = {json.dumps(path)}\n'
            "values = [1.0]\n",
        )
        r = cli(capsys, "sweep", spec)
        assert r.code == ExitStatus.USAGE and "sweep.parameters[0].path: unknown path" in r.err


def test_sweep_internals_read_only_domain_objects() -> None:
    """Past load.py, the sweep reads spec.py's objects: no pydantic model, no raw mapping."""
    import ast

    package = REPO / "ggstab" / "sweep"
    for module in ("spec", "sampling", "evaluate", "simulation", "run", "summary"):
        tree = ast.parse((package / f"{module}.py").read_text())
        imported = {
            n.module if isinstance(n, ast.ImportFrom) else a.name
            for n in ast.walk(tree)
            if isinstance(n, ast.Import | ast.ImportFrom)
            for a in n.names
        }
        assert not {
            m for m in imported if m and ("pydantic" in m or m.endswith("schema") or "config" in m)
        }, module
    from ggstab.sweep.summary import Summary

    assert not hasattr(Summary, "as_dict")  # the JSON record is built in ggstab.output
