"""check's machine and summary formats: CSV and Markdown carry what JSON carries."""

from __future__ import annotations

import csv
import io

from helpers import CONFIGS

from ggstab.assess.analysis import analyze
from ggstab.config import load_case
from ggstab.output.check.formats import CSV_COLUMNS, to_csv, to_markdown
from ggstab.output.check.records import Record, analysis_record

MASS_COLUMNS = ("mass_kg", "center_of_mass_b1_m", "center_of_mass_b2_m", "center_of_mass_b3_m")


def _record(name: str) -> Record:
    return analysis_record(analyze(load_case(str(CONFIGS / name))))


def test_csv_has_the_mass_and_centre_of_mass_of_a_mass_model() -> None:
    boom, shuttle = _record("cubesat-boom.toml"), _record("shuttle.toml")
    assert set(MASS_COLUMNS) <= set(CSV_COLUMNS)
    rows = list(csv.DictReader(io.StringIO(to_csv([boom, shuttle]))))
    # The JSON record's numbers, to the last bit.
    assert float(rows[0]["mass_kg"]) == boom["mass_kg"] == 8.7
    com = [float(rows[0][f"center_of_mass_{b}_m"]) for b in ("b1", "b2", "b3")]
    assert com == boom["center_of_mass_m"]
    assert rows[0]["center_of_mass_b3_m"] == repr(boom["center_of_mass_m"][2])
    # Given by its inertia: no mass model, empty cells.
    assert [rows[1][c] for c in MASS_COLUMNS] == ["", "", "", ""]
    # The eccentric columns still come from the eccentric record, not from the mass.
    assert [rows[0][c] for c in ("eccentricity", "roll_yaw_max_multiplier_abs")] == ["", ""]


def test_eccentric_csv_columns_are_the_eccentric_records() -> None:
    rows = list(csv.DictReader(io.StringIO(to_csv([_record("eccentric-leo.toml")]))))
    rec = _record("eccentric-leo.toml")["eccentric"]
    assert float(rows[0]["eccentricity"]) == rec["eccentricity"] > 0.0
    assert float(rows[0]["roll_yaw_max_multiplier_abs"]) == rec["roll_yaw_max_multiplier_abs"]


def test_markdown_has_the_mass_and_centre_of_mass_of_a_mass_model() -> None:
    lines = to_markdown([_record("cubesat-boom.toml"), _record("shuttle.toml")]).splitlines()
    assert lines[0].endswith("| Mass (kg) | Centre of mass (m) |")
    assert all(line.count("|") == lines[0].count("|") for line in lines)
    assert lines[2].endswith("| 8.7 | (0, 0, 0.07299) |")
    assert lines[3].endswith("|  |  |")
