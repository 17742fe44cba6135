"""``ggstab design``: its report, its files (complete together or absent), its exit codes."""

from __future__ import annotations

import csv
import io
import json
import tomllib
from pathlib import Path

import numpy as np
import pytest
from design_results import BASE, LENGTH, TIP
from helpers import REPO, cli, write

from ggstab.config.load import load_case
from ggstab.design.load import load_problem
from ggstab.exitcodes import ExitStatus
from ggstab.sweep.derived import with_derived
from ggstab.sweep.variants import mass_model

#: The lightest tip and boom that make the pitch libration at least 1.6 Ω (the bus
#: alone is near 1.0: its I1 - I3 over I2 is small).
SPEC = f"""
[problem]
name = "3U pitch stiffness"
base = "base.toml"
minimize = ["mass_kg", "{LENGTH}"]
samples = 64
[[problem.variables]]
path = "{TIP}"
low = 0.05
high = 0.5
[[problem.variables]]
path = "{LENGTH}"
low = 0.1
high = 1.5
[requirement]
min_pitch_frequency_over_omega = {{frequency}}
"""


def spec(tmp_path: Path, frequency: float = 1.6, text: str = SPEC) -> Path:
    write(tmp_path, "base.toml", BASE)
    return write(tmp_path, "design.toml", text.format(frequency=frequency))


def test_the_report_names_the_optimum_and_its_slacks(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    r = cli(capsys, "design", spec(tmp_path))
    assert r.code == ExitStatus.OK, r.err
    assert r.err == ""  # no progress bar where stderr is not a terminal
    assert "min_pitch_frequency_over_omega" in r.out and TIP in r.out
    assert "FEASIBLE: the optimum meets every requirement" in r.out


def test_json_and_every_file_are_written_together(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    files = {name: tmp_path / name for name in ("c.csv", "p.png", "opt.toml", "s.json")}
    r = cli(
        capsys, "design", spec(tmp_path), "-f", "json", "--csv", files["c.csv"],
        "--plot", files["p.png"], "--write-config", files["opt.toml"],
        "--summary", files["s.json"],
    )  # fmt: skip
    assert r.code == ExitStatus.OK, r.err
    record = json.loads(r.out)
    assert record["schema"] == "ggstab.design/1" and record["feasible"] is True
    assert json.loads(files["s.json"].read_text()) == record
    rows = list(csv.DictReader(io.StringIO(files["c.csv"].read_text())))
    assert len(rows) == record["candidates"]["sampled"]
    assert files["p.png"].read_bytes().startswith(b"\x89PNG")
    # The optimum's config carries its values and loads as check reads it.
    optimum = record["optimum"]["variables"]
    written = tomllib.loads(files["opt.toml"].read_text())
    components = {c["name"]: c for c in written["spacecraft"]["components"]}
    assert components["tip"]["mass_kg"] == optimum[TIP]
    assert components["boom"]["length_m"] == optimum[LENGTH]
    # Its tensor is the one the search evaluated for the optimum.
    problem = load_problem(tmp_path / "design.toml")
    values = with_derived(problem.spec, {k: np.array([v]) for k, v in optimum.items()})
    evaluated = mass_model(problem.spec, values, 1).tensor[0]
    case = load_case(files["opt.toml"])
    np.testing.assert_allclose(case.spacecraft.inertia_tensor_kg_m2, evaluated, rtol=1e-12)
    assert files["opt.toml"].read_text().startswith("# The optimum of the design")


def test_no_feasible_design_exits_1_naming_the_binding_requirement(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    config, table = tmp_path / "opt.toml", tmp_path / "c.csv"
    r = cli(
        capsys, "design", spec(tmp_path, frequency=50.0), "--write-config", config,
        "--csv", table,
    )  # fmt: skip
    assert r.code == ExitStatus.UNSTABLE, r.err
    assert "NOT FEASIBLE" in r.out and "min_pitch_frequency_over_omega" in r.out
    assert "not written, no design meets the requirements" in r.err
    assert not config.exists() and table.exists()


@pytest.mark.parametrize(
    ("option", "name", "needle"),
    [
        ("--csv", "design.toml", "is also an input file"),
        ("--write-config", "base.toml", "is also an input file"),
        ("--plot", "p.gif", ".png, .svg or .pdf"),
        ("--write-config", "-", "this output goes to a file"),
    ],
)
def test_outputs_that_would_overwrite_or_cannot_be_are_refused_before_the_search(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, option: str, name: str, needle: str
) -> None:
    path = spec(tmp_path)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    r = cli(capsys, "design", path, option, name if name == "-" else tmp_path / name)
    assert r.code == ExitStatus.USAGE
    assert needle in r.err and "Traceback" not in r.err
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


def test_a_bad_spec_is_a_config_error_without_traceback(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = spec(tmp_path, text=SPEC.replace("samples = 64", "samples = -1"))
    r = cli(capsys, "design", path, "--csv", tmp_path / "c.csv")
    assert r.code == ExitStatus.USAGE
    assert "problem.samples" in r.err and "Traceback" not in r.err
    assert not (tmp_path / "c.csv").exists()


def test_a_failure_while_writing_leaves_no_file(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import ggstab.output.figures.pareto as pareto

    def broken(*args: object, **kwargs: object) -> None:
        raise RuntimeError("drawing failed")

    monkeypatch.setattr(pareto, "pareto_figure", broken)
    files = [tmp_path / "c.csv", tmp_path / "s.json", tmp_path / "p.png"]
    r = cli(
        capsys, "design", spec(tmp_path), "--csv", files[0], "--summary", files[1],
        "--plot", files[2],
    )  # fmt: skip
    assert r.code == ExitStatus.INTERNAL
    assert not any(f.exists() for f in files)
    assert r.out == ""


def test_write_config_is_refused_when_the_base_writes_a_variable_otherwise(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # The rods' axis is written "b1": a design of its components has no number to set.
    rods = (REPO / "configs" / "cubesat-3u-rods.toml").as_posix()
    text = f"""
[problem]
base = "{rods}"
minimize = ["mass_kg"]
sampler = "grid"
samples = 2
[[problem.variables]]
path = "damper.rods-b1.axis[2]"
low = 0.0
high = 0.1
[[problem.variables]]
path = "damper.rods-b2.length_m"
low = 0.05
high = 0.1
"""
    path = write(tmp_path, "rods.toml", text)
    config = tmp_path / "o.toml"
    r = cli(capsys, "design", path, "--write-config", config, "--csv", tmp_path / "c.csv")
    assert r.code == ExitStatus.USAGE, r.err
    assert "damper.rods-b1.axis[2]: [[damper]] 'rods-b1' writes axis as 'b1'" in r.err
    assert "rods-b2" not in r.err  # its length is written as a number: it can be set
    assert not config.exists() and not (tmp_path / "c.csv").exists()
    # Without --write-config the same design runs.
    assert cli(capsys, "design", path, "-q").code in (ExitStatus.OK, ExitStatus.UNSTABLE)


def test_progress_goes_to_a_terminals_stderr_unless_quiet(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("TTY_COMPATIBLE", "1")  # rich: stderr is a terminal
    path = spec(tmp_path)
    shown = cli(capsys, "design", path, "-f", "json")
    assert shown.code == ExitStatus.OK
    assert "evaluating candidates" in shown.err
    json.loads(shown.out)  # stdout holds the report alone
    quiet = cli(capsys, "design", path, "-f", "json", "-q")
    assert "evaluating candidates" not in quiet.err


def test_a_design_variable_is_written_with_what_it_derives(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # The nominal length of configs/cubesat-3u-shortfall.toml derives the deployed one.
    base = (REPO / "configs" / "cubesat-3u-shortfall.toml").as_posix()
    text = f"""
[problem]
base = "{base}"
minimize = ["design.length"]
samples = 16
[[problem.variables]]
path = "design.length"
low = 0.3
high = 2.5
[requirement]
min_pitch_frequency_over_omega = 1.6
"""
    path = write(tmp_path, "nominal.toml", text)
    config = tmp_path / "optimum.toml"
    r = cli(capsys, "design", path, "-f", "json", "--write-config", config)
    assert r.code == ExitStatus.OK, r.err
    length = json.loads(r.out)["optimum"]["variables"]["design.length"]
    written = tomllib.loads(config.read_text())
    assert written["design"]["variables"] == {"length": length, "shortfall": 0.0}
    boom = next(c for c in written["spacecraft"]["components"] if c["name"] == "boom")
    assert boom["length_m"] == length * (1 - 0.0)  # recomputed from its relation
    # The written file is a consistent base (its numbers equal their relations) with
    # the tensor the search evaluated for the optimum.
    problem = load_problem(path)
    values = with_derived(problem.spec, {"design.length": np.array([length])})
    evaluated = mass_model(problem.spec, values, 1).tensor[0]
    case = load_case(config)
    np.testing.assert_allclose(case.spacecraft.inertia_tensor_kg_m2, evaluated, rtol=1e-12)
    again = write(tmp_path, "again.toml", text.replace(base, config.as_posix()))
    assert load_problem(again).spec.base.design is not None
