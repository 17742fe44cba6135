"""`ggstab map --overlay ROWS`: the rows reader accepts what sweep writes, refuses the rest.

Every malformed row is named by file, line (or Parquet row) and column, with exit 2;
reading is bounded whatever the file is (device, FIFO, huge file).
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import stat
import threading
from pathlib import Path

import pytest
from helpers import cli, write

import ggstab.config.overlay as overlay
from ggstab.config.overlay import SweepCrossing, read_overlay
from ggstab.errors import MAX_LISTED_ISSUES, ConfigError
from ggstab.exitcodes import ExitStatus

# Principal moments I1, I2, I3 = 95, 110, I3 with I3 swept; I3 = 500 is no body
# (500 > 95 + 110) and its row has empty k cells.
BASE = "[spacecraft]\ninertia_kg_m2 = [95.0, 110.0, 20.0]\n"
SPEC = """
[sweep]
base = "base.toml"
mode = "zip"
[[sweep.parameters]]
path = "spacecraft.inertia_kg_m2[2]"
values = [20.0, 30.0, 500.0, 40.0, 150.0]
"""


@pytest.fixture
def rows_csv(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> Path:
    write(tmp_path, "base.toml", BASE)
    out = tmp_path / "rows.csv"
    assert (
        cli(capsys, "sweep", write(tmp_path, "spec.toml", SPEC), "-q", "-o", out).code
        == ExitStatus.OK
    )
    (tmp_path / "rows.csv.json").unlink()  # tests write their own variants without it
    return out


def table(path: Path) -> list[list[str]]:
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.reader(f))


def save(path: Path, rows: list[list[str]], quote_all: bool = False, end: str = "\n") -> Path:
    buffer = io.StringIO()
    quoting = csv.QUOTE_ALL if quote_all else csv.QUOTE_MINIMAL
    csv.writer(buffer, lineterminator="\n", quoting=quoting).writerows(rows)
    text = buffer.getvalue()
    path.write_text(text[:-1] + end, encoding="utf-8")
    return path


def problems(path: Path) -> list[str]:
    with pytest.raises(ConfigError) as info:
        read_overlay(str(path))
    assert info.value.source == str(path)
    return [str(i) for i in info.value.issues]


def test_sweep_rows_are_read(rows_csv: Path, tmp_path: Path) -> None:
    o = read_overlay(str(rows_csv))
    # I3 = 20, 30, 40 are Lagrange-stable; 150 is a body but pitch-unstable; 500 is none.
    assert (o.cases, o.stable_cases, len(o.k_y)) == (5, 3, 4)
    assert o.stable.tolist() == [True, True, True, False]
    assert o.k_r.tolist() == [0.75, 0.5, 0.375, 0.1]  # (I2 - I1) / I3
    # Column names quoted by an RFC 4180 writer read the same.
    quoted = save(tmp_path / "quoted.csv", table(rows_csv), quote_all=True)
    q = read_overlay(str(quoted))
    assert (q.k_y.tolist(), q.k_r.tolist(), q.stable.tolist()) == (
        o.k_y.tolist(),
        o.k_r.tolist(),
        o.stable.tolist(),
    )


def test_every_malformed_row_is_named(
    capsys: pytest.CaptureFixture[str], rows_csv: Path, tmp_path: Path
) -> None:
    rows = table(rows_csv)
    header = rows[0]
    k_r, k_y, stable = (header.index(c) + 1 for c in ("k_R", "k_Y", "stable"))
    rows[1][k_r - 1] = "abc"
    rows[2][stable - 1] = "maybe"
    rows[3] = rows[3][:-2]  # ragged
    rows[4][k_y - 1] = "inf"
    rows[5] = rows[5][:4]  # truncated: no line end either
    bad = save(tmp_path / "bad.csv", rows, end="")
    assert problems(bad) == [
        f'line 2, column {k_r} (k_R): expected a number, got "abc"',
        f'line 3, column {stable} (stable): expected true or false, got "maybe"',
        f"line 4: expected {len(header)} columns as in the header, got {len(header) - 2}",
        f"line 5, column {k_y} (k_Y): expected a finite number, got inf",
        "line 6: the last line has no line end: the file looks truncated (ggstab sweep "
        "ends every row with one)",
    ]
    png = tmp_path / "m.png"
    r = cli(capsys, "map", "-o", png, "-n", "20", "--overlay", bad)
    assert r.code == ExitStatus.USAGE
    assert r.err.startswith(f"error: {bad}: 5 problems\n")
    assert not png.exists()


def test_non_utf8_and_other_bad_cells(rows_csv: Path, tmp_path: Path) -> None:
    text = rows_csv.read_bytes()
    lines = text.split(b"\n")
    header = lines[0].decode().split(",")
    k_y = header.index("k_Y") + 1
    cells = lines[1].split(b",")
    cells[k_y - 1] = b"caf\xe9"
    lines[1] = b",".join(cells)
    cells = lines[2].split(b",")
    cells[header.index("k_R")] = b"1.5"  # no rigid body has |k| > 1
    cells[header.index("valid")] = b"yes"
    lines[2] = b",".join(cells)
    lines.insert(3, b"")  # an empty line
    path = tmp_path / "bytes.csv"
    path.write_bytes(b"\n".join(lines))
    assert problems(path) == [
        f"line 2, column {k_y} (k_Y): not UTF-8 text",
        f"line 3, column {header.index('k_R') + 1} (k_R): expected a number from -1 to 1, got 1.5",
        f'line 3, column {header.index("valid") + 1} (valid): expected true or false, got "yes"',
        f"line 4: expected {len(header)} columns as in the header, got 0 (an empty line)",
    ]


def test_a_valid_case_needs_its_k_values(rows_csv: Path, tmp_path: Path) -> None:
    rows = table(rows_csv)
    k_r = rows[0].index("k_R")
    rows[1][k_r] = ""
    assert problems(save(tmp_path / "e.csv", rows)) == [
        f"line 2, column {k_r + 1} (k_R): expected a number for a valid case, got nothing"
    ]


def test_missing_columns_empty_files_and_header_only(tmp_path: Path) -> None:
    assert problems(write(tmp_path, "a.csv", "a,b\n1,2\n")) == [
        "no column k_Y, k_R, stable; expected rows written by ggstab sweep --out"
    ]
    assert problems(write(tmp_path, "e.csv", "")) == [
        "empty file; expected rows written by ggstab sweep --out"
    ]
    assert problems(write(tmp_path, "h.csv", "k_Y,k_R,stable\n")) == ["no valid cases to draw"]
    assert problems(write(tmp_path, "q.csv", 'k_Y,k_R,stable\n"0.5"x,0.1,true\n')) == [
        "line 2: malformed CSV (',' expected after '\"')"
    ]


def test_huge_files_list_the_first_problems(tmp_path: Path) -> None:
    n = 5000
    path = write(tmp_path, "many.csv", "k_Y,k_R,stable\n" + "x,0.5,true\n" * n)
    with pytest.raises(ConfigError) as info:
        read_overlay(str(path))
    text = str(info.value).splitlines()
    assert text[0] == f"{path}: {n} problems"
    assert text[1] == '  line 2, column 1 (k_Y): expected a number, got "x"'
    assert text[-1] == f"  ... and {n - MAX_LISTED_ISSUES} more problems"


def test_row_and_line_limits(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(overlay, "MAX_OVERLAY_ROWS", 10)
    path = write(tmp_path, "r.csv", "k_Y,k_R,stable\n" + "0.5,0.5,true\n" * 11)
    assert problems(path) == [
        "more than 10 rows; an overlay draws at most 10 cases (sweep fewer, or sample the rows)"
    ]
    monkeypatch.setattr(overlay, "MAX_LINE_BYTES", 100)
    long = write(tmp_path, "l.csv", "k_Y,k_R,stable\n" + "0" * 101 + "\n")
    assert problems(long) == [
        "line 2 is longer than 100 bytes; expected rows written by ggstab sweep --out"
    ]


def test_endless_device_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "zero.csv"
    try:
        os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(1, 5))  # /dev/zero's numbers
        path.open("rb").close()
    except PermissionError:
        pytest.skip("cannot make or open a device node here")
    assert problems(path) == [
        f"line 1 is longer than {overlay.MAX_LINE_BYTES} bytes; expected rows written by "
        "ggstab sweep --out"
    ]


def test_endless_fifo_of_valid_rows_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(overlay, "MAX_OVERLAY_ROWS", 1000)
    path = tmp_path / "endless.csv"
    os.mkfifo(path)

    def feed() -> None:
        fd = os.open(path, os.O_WRONLY)  # blocks until the reader opens
        try:
            os.write(fd, b"k_Y,k_R,stable\n")
            while True:
                os.write(fd, b"0.5,0.25,true\n" * 1000)
        except BrokenPipeError:
            pass  # the reader stopped at its limit
        finally:
            os.close(fd)

    thread = threading.Thread(target=feed, daemon=True)
    thread.start()
    assert problems(path) == [
        "more than 1000 rows; an overlay draws at most 1000 cases (sweep fewer, or sample "
        "the rows)"
    ]
    thread.join(timeout=10)
    assert not thread.is_alive()


SIDECAR = {
    "name": "I3 study",
    "mode": "zip",
    "parameters": [{"path": "spacecraft.inertia_kg_m2[2]"}],
    "crossings_of": "region",
    "crossings": [
        {
            "between_cases": [3, 4],
            "from": "lagrange",
            "to": "unstable-pitch",
            "at": {"spacecraft.inertia_kg_m2[2]": 95.0},
        },
        # A change of failure mode only: not a stability crossing, not drawn.
        {
            "between_cases": [0, 1],
            "from": "unstable-pitch",
            "to": "unstable-pitch-roll-yaw-divergent",
            "at": {},
        },
    ],
}


def test_the_sidecar_gives_the_swept_values_and_the_stability_crossings(
    rows_csv: Path,
) -> None:
    Path(f"{rows_csv}.json").write_text(json.dumps(SIDECAR))
    o = read_overlay(str(rows_csv))
    assert (o.name, o.one_dimensional, o.parameter) == (
        "I3 study",
        True,
        "spacecraft.inertia_kg_m2[2]",
    )
    assert o.case is not None and o.values is not None
    assert o.case.tolist() == [0, 1, 3, 4]  # case 2 (I3 = 500) is no body
    assert o.values.tolist() == [20.0, 30.0, 40.0, 150.0]
    assert o.crossings == (SweepCrossing(3, 95.0, to_stable=False),)


def test_without_a_sidecar_the_rows_alone_are_drawn(rows_csv: Path) -> None:
    o = read_overlay(str(rows_csv))
    assert (o.name, o.one_dimensional, o.parameter, o.crossings) == ("rows", False, None, ())


def sidecar_problems(rows_csv: Path, data: str | bytes) -> list[str]:
    side = Path(f"{rows_csv}.json")
    side.write_bytes(data if isinstance(data, bytes) else data.encode())
    with pytest.raises(ConfigError) as info:
        read_overlay(str(rows_csv))
    assert info.value.source == str(side)
    return [str(i) for i in info.value.issues]


def test_a_hostile_sidecar_is_refused_naming_it(rows_csv: Path) -> None:
    expected = "expected the JSON summary written by ggstab sweep --out"
    assert sidecar_problems(rows_csv, '{"name": "a", "name": "b"}') == [
        f'key "name" appears twice; {expected}'
    ]
    (bad,) = sidecar_problems(rows_csv, '{"cases": NaN}')
    assert bad.startswith("not valid JSON (NaN is not JSON")
    (bad,) = sidecar_problems(rows_csv, "{")
    assert bad.startswith("not valid JSON (")
    assert sidecar_problems(rows_csv, "[" * 100_000) == [f"nested too deeply; {expected}"]
    assert sidecar_problems(rows_csv, b'{"name": "caf\xe9"}') == [
        f"byte 13: not UTF-8 text; {expected}"
    ]
    assert sidecar_problems(rows_csv, "[]") == [f"expected a JSON object; {expected}"]
    (huge,) = sidecar_problems(rows_csv, " " * (overlay.MAX_SIDECAR_BYTES + 1))
    assert "sidecars are limited to" in huge
    wrong = {
        "name": 5,
        "mode": "zip",
        "parameters": [{"path": "spacecraft.inertia_kg_m2[2]"}],
        "crossings": [
            {"between_cases": [3, 5], "from": "lagrange", "to": "unstable-pitch", "at": {}},
            {"between_cases": [3, 4], "from": "stable", "to": "unstable-pitch", "at": []},
            {"between_cases": [3, 4], "from": "lagrange", "to": "unstable-pitch", "k_Y": 2},
        ],
    }
    assert sidecar_problems(rows_csv, json.dumps(wrong)) == [
        "name: expected a string, got 5",
        "crossings[0].between_cases: expected two consecutive case numbers [n, n + 1], got [3, 5]",
        "crossings[1].from: expected a region identifier (nonphysical, lagrange, debra-delp, "
        "critical, unstable-pitch, unstable-roll-yaw-divergent, "
        "unstable-pitch-roll-yaw-divergent, unstable-roll-yaw-oscillatory, "
        'unstable-pitch-roll-yaw-oscillatory), got "stable"',
        "crossings[1].at: expected an object of parameter values (numbers), got []",
        "crossings[2].k_Y: expected a number from -1 to 1, got 2",
    ]


def test_a_hostile_sidecar_is_an_exit_2_error(
    capsys: pytest.CaptureFixture[str], rows_csv: Path, tmp_path: Path
) -> None:
    Path(f"{rows_csv}.json").write_text('{"mode": "zip", "mode": "grid"}')
    png = tmp_path / "m.png"
    r = cli(capsys, "map", "-o", png, "-n", "20", "--overlay", rows_csv)
    assert r.code == ExitStatus.USAGE
    assert f"{rows_csv}.json" in r.err and "appears twice" in r.err
    assert "Traceback" not in r.err
    assert not png.exists()


def test_a_sidecar_that_is_not_a_file_is_refused_not_waited_on(
    rows_csv: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr("ggstab.config.read.FIFO_WRITER_WAIT_S", 0.2)
    side = Path(f"{rows_csv}.json")
    os.mkfifo(side)  # nobody writes it
    with pytest.raises(ConfigError) as info:
        read_overlay(str(rows_csv))
    assert info.value.source == str(side)


# --- Parquet ----------------------------------------------------------------------


@pytest.fixture
def pa() -> object:
    return pytest.importorskip("pyarrow")


def parquet(path: Path, columns: dict[str, list[object]], types: dict[str, str]) -> Path:
    import pyarrow as pa
    import pyarrow.parquet as pq

    pq.write_table(
        pa.table({k: pa.array(v, type=getattr(pa, types[k])()) for k, v in columns.items()}),
        path,
    )
    return path


TYPES = {"k_Y": "float64", "k_R": "float64", "stable": "bool_", "valid": "bool_"}


def test_parquet_rows_from_sweep(
    pa: object, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    write(tmp_path, "base.toml", BASE)
    out = tmp_path / "rows.parquet"
    assert (
        cli(capsys, "sweep", write(tmp_path, "spec.toml", SPEC), "-q", "-o", out).code
        == ExitStatus.OK
    )
    o = read_overlay(str(out))
    assert (o.cases, o.stable_cases, o.k_r.tolist()) == (5, 3, [0.75, 0.5, 0.375, 0.1])
    assert o.one_dimensional  # a zip sweep, from the sidecar


def test_parquet_checks_nulls_types_and_values(pa: object, tmp_path: Path) -> None:
    good = parquet(
        tmp_path / "g.parquet",
        {"k_Y": [0.5, None, math.nan], "k_R": [0.25, None, math.nan], "stable": [True] * 3},
        TYPES,
    )
    o = read_overlay(str(good))
    assert (o.cases, len(o.k_y)) == (3, 1)  # null and NaN: not a body, not drawn
    bad = parquet(
        tmp_path / "b.parquet",
        {
            "k_Y": [0.5, math.inf, 0.1],
            "k_R": [2.0, 0.1, None],
            "stable": [True, None, False],
            "valid": [True, True, True],
        },
        TYPES,
    )
    assert problems(bad) == [
        "row 1, column k_R: expected a number from -1 to 1, got 2.0",
        "row 2, column k_Y: expected a finite number, got inf",
        "row 2, column stable: expected true or false, got null",
        "row 3, column k_R: expected a number for a valid case, got nothing",
    ]
    strings = parquet(
        tmp_path / "s.parquet",
        {"k_Y": ["0.5"], "k_R": [0.1], "stable": ["true"]},
        {"k_Y": "string", "k_R": "float64", "stable": "string"},
    )
    assert problems(strings) == [
        "column k_Y: expected numbers, got string",
        "column stable: expected booleans, got string",
    ]
    missing = parquet(tmp_path / "m.parquet", {"k_Y": [0.5]}, TYPES)
    assert problems(missing) == [
        "no column k_R, stable; expected rows written by ggstab sweep --out"
    ]
    garbage = tmp_path / "x.parquet"
    garbage.write_bytes(b"k_Y,k_R,stable\n")
    (message,) = problems(garbage)
    assert message.startswith("not a readable Parquet file (")
    fifo = tmp_path / "f.parquet"
    os.mkfifo(fifo)
    assert problems(fifo) == ["not a regular file; Parquet rows must be one"]


def test_non_utf8_in_a_column_not_drawn_is_still_an_error(rows_csv: Path, tmp_path: Path) -> None:
    lines = rows_csv.read_bytes().split(b"\n")
    header = lines[0].decode().split(",")
    region = header.index('"region"') if '"region"' in header else header.index("region")
    cells = lines[1].split(b",")
    cells[region] = b'"lagr\xffange"'
    lines[1] = b",".join(cells)
    path = tmp_path / "bytes.csv"
    path.write_bytes(b"\n".join(lines))
    assert problems(path) == [f"line 2, column {region + 1} (region): not UTF-8 text"]
