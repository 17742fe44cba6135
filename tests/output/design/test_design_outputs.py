"""The design record (JSON), the report read from it and the candidates' CSV."""

from __future__ import annotations

import csv
import io
import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from design_results import LENGTH, TIP, result
from rich.console import Console

from ggstab.design.result import Design, Slack
from ggstab.output.design.design_json import SCHEMA, design_result_record, design_text
from ggstab.output.design.design_report import render_design, verdict_line
from ggstab.output.design.design_rows import write_candidates


def _report(record: dict[str, object]) -> str:
    console = Console(width=100, record=True, file=io.StringIO(), color_system=None)
    render_design(record, console)  # type: ignore[arg-type]
    return console.export_text()


def test_the_record_holds_the_optimum_with_every_slack(tmp_path: Path) -> None:
    r = result(tmp_path)
    record = json.loads(design_text(design_result_record(r)))
    assert record["schema"] == SCHEMA
    assert record["feasible"] is True and record["binding"] == []
    assert r.optimum is not None
    assert record["optimum"]["variables"] == r.optimum.variables
    assert record["optimum"]["objectives"] == r.optimum.objectives
    assert [s["name"] for s in record["optimum"]["slacks"]] == ["stable", "min_margin"]
    s = record["optimum"]["slacks"][1]
    assert s["slack"] == pytest.approx(s["value"] - s["limit"])
    assert s["met"] is True
    assert len(record["front"]) == len(r.front) == int(r.candidates["on_front"].sum())
    assert record["candidates"] == {
        "sampled": 64,
        "invalid": None,  # a hand-made result: no validity column, so no count
        "feasible": int(r.candidates["feasible"].sum()),
        "on_front": len(r.front),
    }
    assert [v["path"] for v in record["problem"]["variables"]] == [TIP, LENGTH]
    assert record["problem"]["requirement"]["min_margin"] == 0.5


def test_no_design_feasible_is_null_with_the_binding_named(tmp_path: Path) -> None:
    record = design_result_record(result(tmp_path, feasible=False))
    assert record["feasible"] is False and record["optimum"] is None
    assert record["front"] == [] and record["binding"] == ["min_margin"]
    assert verdict_line(record).startswith("NOT FEASIBLE") and "min_margin" in verdict_line(record)


def test_nan_and_infinity_are_null(tmp_path: Path) -> None:
    r = result(tmp_path)
    assert r.optimum is not None
    odd = Slack("max_pointing_error_deg", 6.0, float("nan"), float("-inf"), False, "deg")
    r = replace(r, optimum=Design(r.optimum.variables, r.optimum.objectives, (odd,)))
    text = design_text(design_result_record(r))
    (s,) = json.loads(text)["optimum"]["slacks"]
    assert s["value"] is None and s["slack"] is None and s["limit"] == 6.0
    assert "NaN" not in text and "Infinity" not in text


def test_user_text_is_data_in_json_and_report(tmp_path: Path) -> None:
    hostile = "[bold red]sat[/] :rocket: \x1b[31m\u202e"
    record = design_result_record(result(tmp_path, name=hostile, method="m\x9b"))
    text = design_text(record)
    assert "\x1b" not in text and "\u202e" not in text and "\x9b" not in text
    assert json.loads(text)["name"] == hostile
    shown = _report(record)
    assert "[bold red]sat[/] :rocket: \\x1b[31m\\u202e" in shown
    assert "m\\x9b" in shown


def test_the_report_shows_the_optimum_its_slacks_and_the_active_ones(tmp_path: Path) -> None:
    r = result(tmp_path)
    assert r.optimum is not None
    active = Slack("min_margin", 0.5, 0.50001, 0.00001, True, "")
    r = replace(r, optimum=replace(r.optimum, slacks=(r.optimum.slacks[0], active)))
    shown = _report(design_result_record(r))
    assert TIP in shown and LENGTH in shown
    assert "met, active" in shown
    assert f"Pareto front ({len(r.front)} designs)" in shown
    assert shown.rstrip().endswith(
        "FEASIBLE: the optimum meets every requirement; active: min_margin"
    )


def test_a_long_front_is_shown_spread_along_it_with_both_ends(tmp_path: Path) -> None:
    r = result(tmp_path, n=2000)
    assert len(r.front) > 10
    shown = _report(design_result_record(r))
    assert f"{len(r.front)} designs, 10 of them shown" in shown
    first, last = r.front[0].objectives["mass_kg"], r.front[-1].objectives["mass_kg"]
    assert f"{first:.6g}" in shown and f"{last:.6g}" in shown


def test_the_csv_holds_every_candidate_as_read_back(tmp_path: Path) -> None:
    r = result(tmp_path)
    r.candidates["mass_kg"][3] = np.nan  # a candidate the assessment could not judge
    buffer = io.StringIO(newline="")
    write_candidates(r, buffer)
    rows = list(csv.DictReader(io.StringIO(buffer.getvalue())))
    assert len(rows) == 64
    assert list(rows[0]) == ["candidate", *r.candidates]
    assert [int(row["candidate"]) for row in rows] == list(range(64))
    assert rows[3]["mass_kg"] == ""
    got = np.array([float(row[LENGTH]) for row in rows])
    np.testing.assert_array_equal(got, r.candidates[LENGTH])  # full precision
    assert [row["feasible"] == "true" for row in rows] == r.candidates["feasible"].tolist()


def test_a_variable_on_its_bound_is_marked(tmp_path: Path) -> None:
    r = result(tmp_path, ("mass_kg",))
    assert r.optimum is not None
    at_bounds = {TIP: 0.05 + 1e-9, LENGTH: 1.5}
    r = replace(r, optimum=replace(r.optimum, variables=at_bounds))
    shown = _report(design_result_record(r))
    tip = next(line for line in shown.splitlines() if line.strip().startswith(TIP))
    length = next(line for line in shown.splitlines() if line.strip().startswith(LENGTH))
    assert tip.rstrip().endswith("at low") and length.rstrip().endswith("at high")
    inside = replace(r, optimum=replace(r.optimum, variables={TIP: 0.2, LENGTH: 1.0}))
    assert "at low" not in _report(design_result_record(inside))
