"""Outputs stay safe: special files, user text in every format, CSV quoting, the map."""

from __future__ import annotations

import csv
import html
import io
import json
import os
import stat
import subprocess
import sys
import threading
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from helpers import PSIAKI, ROD_BASE, cli, write
from hypothesis import given
from hypothesis import strategies as st
from markdown_it import MarkdownIt

from ggstab.core.plane import Grid, rasterize
from ggstab.errors import OutputError
from ggstab.exitcodes import ExitStatus
from ggstab.output.ci.junit import TestCase as JUnitCase
from ggstab.output.ci.junit import junit_xml
from ggstab.output.figures.region_map import Marker, Track, region_map, save
from ggstab.output.io.atomic import atomic_open, write_text
from ggstab.output.io.rows import CsvRows, format_floats
from ggstab.output.io.text import markdown, mathtext, visible, xml_text
from ggstab.output.map.raster_csv import write_csv

ESC_NAME = "Sat\x1b[31mRED\x1b[0m\x07\x7f\x9b"


def config(tmp_path: Path, name: str, file: str = "sat.toml") -> Path:
    (tmp_path / file).parent.mkdir(parents=True, exist_ok=True)  # "dd[/]x.toml": a folder
    text = PSIAKI.replace('name = "Psiaki"', f"name = {toml_string(name)}")
    return write(tmp_path, file, text)


def toml_string(text: str) -> str:
    return (
        '"'
        + "".join(c if c.isalnum() or c in " []/$*|_:" else f"\\u{ord(c):04x}" for c in text)
        + '"'
    )


def sweep_spec(tmp_path: Path, name: str = "study", num: int = 5, boom: str = "boom") -> Path:
    write(tmp_path, "base.toml", ROD_BASE.replace('name = "boom"', f"name = {toml_string(boom)}"))
    return write(
        tmp_path,
        "spec.toml",
        f"""
[sweep]
name = {toml_string(name)}
base = "base.toml"
[[sweep.parameters]]
path = "spacecraft.components[1].length_m"
range = {{ start = 1.0, stop = 8.0, num = {num} }}
""",
    )


# --- 1. Output targets that are not regular files -------------------------------------


def char_device(tmp_path: Path, name: str, minor: int) -> Path:
    path = tmp_path / name
    os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(1, minor))
    return path


def is_char_device(path: Path) -> bool:
    return stat.S_ISCHR(os.lstat(path).st_mode)


def test_character_device_is_written_through(tmp_path: Path) -> None:
    null = char_device(tmp_path, "null", 3)
    write_text(null, "report\n")
    with atomic_open(null, binary=True) as handle:
        handle.write(b"\x89PNG")
    assert is_char_device(null)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["null"]  # no temporary left


def test_full_device_is_an_output_error(tmp_path: Path) -> None:
    full = char_device(tmp_path, "full", 7)
    with pytest.raises(OutputError, match="full: write failed: No space left"):
        write_text(full, "report\n")
    assert is_char_device(full)


def test_check_writes_through_devices(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    good = config(tmp_path, "good")
    null, other = char_device(tmp_path, "null", 3), char_device(tmp_path, "null2", 3)
    r = cli(capsys, "check", good, "-o", null, "--junit", other)
    assert r.code == ExitStatus.OK, r.err
    assert is_char_device(null) and is_char_device(other)
    r = cli(capsys, "check", good, "-o", char_device(tmp_path, "full", 7))
    assert r.code == ExitStatus.USAGE and "No space left" in r.err


def test_map_and_sweep_write_through_devices(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    null = char_device(tmp_path, "null", 3)
    r = cli(capsys, "map", "-o", null, "-f", "png", "-n", "20", "-q")
    assert r.code == ExitStatus.OK, r.err
    spec = sweep_spec(tmp_path)
    junit = char_device(tmp_path, "null2", 3)
    r = cli(capsys, "sweep", spec, "--summary", null, "--junit", junit, "-q")
    assert r.code == ExitStatus.OK, r.err
    assert is_char_device(null) and is_char_device(junit)
    r = cli(capsys, "sweep", spec, "--junit", char_device(tmp_path, "full", 7), "-q")
    assert r.code == ExitStatus.USAGE and "No space left" in r.err


def test_rows_and_map_csv_to_a_device_get_no_sidecar_beside_it(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """A sidecar beside /dev/null would be a new file in /dev: devices take CSV alone."""
    null = char_device(tmp_path, "null", 3)
    r = cli(capsys, "map", "-o", null, "-f", "csv", "-n", "20", "-q")
    assert r.code == ExitStatus.OK, r.err
    r = cli(capsys, "sweep", sweep_spec(tmp_path), "-o", null, "-q")  # no extension: CSV
    assert r.code == ExitStatus.OK, r.err
    assert not [p for p in tmp_path.iterdir() if p.name.startswith("null") and p.name != "null"]


def test_a_failed_second_output_leaves_neither(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """check -o and --junit, map CSV and sidecar: complete together or not written."""
    good = config(tmp_path, "good")
    full = char_device(tmp_path, "full", 7)
    r = cli(capsys, "check", good, "-o", tmp_path / "report.json", "-f", "json", "--junit", full)
    assert r.code == ExitStatus.USAGE and "No space left" in r.err
    assert not (tmp_path / "report.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["full", "sat.toml"]


def _run_to_full_stdout(tmp_path: Path, *args: str | Path) -> subprocess.CompletedProcess[str]:
    """Run ggstab with standard output on a full device (ENOSPC on every write)."""
    full = tmp_path / "full"
    if not full.exists():
        char_device(tmp_path, "full", 7)  # /dev/full's numbers, made here
    with open(full, "w") as stdout:
        return subprocess.run(
            [sys.executable, "-m", "ggstab", *map(str, args)],
            stdout=stdout,
            stderr=subprocess.PIPE,
            text=True,
            check=False,
            timeout=300,
        )


def test_a_failed_stdout_leaves_no_output_file(tmp_path: Path) -> None:
    """stdout is one of the outputs: when it fails, no file of the set is committed.

    ``simulate -o - --junit j.xml > /dev/full`` exited 2 but left j.xml and the plot.
    """
    good = config(tmp_path, "good")
    out = tmp_path / "out"
    out.mkdir()
    runs = {
        "simulate rows": ("simulate", good, "--orbits", "2", "-o", "-",
                          "--junit", out / "j.xml", "--plot", out / "p.png"),
        "simulate json": ("simulate", good, "--orbits", "2", "-f", "json",
                          "--junit", out / "j.xml", "-o", out / "rows.csv"),
        "check table": ("check", good, "--junit", out / "j.xml"),
        "check json": ("check", good, "-f", "json", "--junit", out / "j.xml"),
        "sweep": ("sweep", sweep_spec(tmp_path), "-f", "json", "-o", out / "rows.csv",
                  "--summary", out / "s.json", "--junit", out / "j.xml"),
        "map wheel": ("map", "--plane", "wheel", "--spacecraft", good, "--out", out / "w.png"),
        "sweep error": ("sweep", write(tmp_path, "bad.toml", "[sweep]\nname = 1\n"),
                        "-f", "github", "--junit", out / "j.xml"),
    }  # fmt: skip
    before = {p.name for p in tmp_path.iterdir()} | {"full"}
    for what, args in runs.items():
        r = _run_to_full_stdout(tmp_path, *args)
        assert r.returncode == ExitStatus.USAGE, (what, r.stderr)
        assert "No space left" in r.stderr and "Traceback" not in r.stderr, what
        assert list(out.iterdir()) == [], what  # nothing committed, no temporary file
    assert {p.name for p in tmp_path.iterdir()} == before


def test_fifo_is_written_through(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    received: list[bytes] = []

    def read() -> None:
        with open(fifo, "rb") as f:
            received.append(f.read())

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    try:
        write_text(fifo, "report ✓\n")
    finally:
        reader.join(timeout=10)
        if reader.is_alive():  # nothing opened the FIFO: release the reader
            os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
    assert received == ["report ✓\n".encode()]
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_symlink_target_is_replaced_and_link_kept(tmp_path: Path) -> None:
    (tmp_path / "real").mkdir()
    target = tmp_path / "real" / "report.txt"
    target.write_text("old")
    link = tmp_path / "link.txt"
    link.symlink_to(target)
    chain = tmp_path / "chain.txt"
    chain.symlink_to(link)
    write_text(chain, "new")
    assert chain.is_symlink() and link.is_symlink()
    assert target.read_text() == "new" and not target.is_symlink()
    assert sorted(p.name for p in (tmp_path / "real").iterdir()) == ["report.txt"]
    dangling = tmp_path / "dangling.txt"
    dangling.symlink_to(tmp_path / "real" / "created.txt")
    write_text(dangling, "made")
    assert dangling.is_symlink() and (tmp_path / "real" / "created.txt").read_text() == "made"


@pytest.mark.parametrize("name", ["r" * 245 + ".json", "é" * 122 + "x.json", "a" * 255])
def test_a_legal_long_output_name_is_written(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, name: str
) -> None:
    # The temporary file ".NAME.XXXXXXXX.tmp" is 14 bytes longer than NAME: for a
    # legal 250-byte name it was illegal (ENAMETOOLONG) and the write failed.
    assert len(os.fsencode(name)) in (250, 255)
    target = tmp_path / name
    with atomic_open(target) as handle:
        handle.write("x")
    assert target.read_text() == "x"
    target.unlink()
    r = cli(capsys, "check", config(tmp_path, "good"), "-f", "json", "-o", target)
    assert r.code == ExitStatus.OK, r.err
    assert json.loads(target.read_text())
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([name, "sat.toml"])


def test_existing_mode_is_kept_and_new_files_follow_umask(tmp_path: Path) -> None:
    existing = tmp_path / "private.xml"
    existing.write_text("old")
    existing.chmod(0o640)
    write_text(existing, "new")
    assert stat.S_IMODE(existing.stat().st_mode) == 0o640 and existing.read_text() == "new"
    old = os.umask(0o027)
    try:
        write_text(tmp_path / "fresh.xml", "x")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "fresh.xml").stat().st_mode) == 0o640


# --- 3. Names and paths are text, never markup ----------------------------------------


def test_visible_escapes_controls_only() -> None:
    assert visible("Sat\x1b[2J\x00\x7f\x85\u202e\ud800") == (
        "Sat\\x1b[2J\\x00\\x7f\\x85\\u202e\\ud800"
    )
    assert visible("a\tb\nc") == "a\\tb\\nc"
    assert visible("a\tb\nc", keep="\n") == "a\\tb\nc"
    assert visible("Sat [v2] ✓ é 日本") == "Sat [v2] ✓ é 日本"


@pytest.mark.parametrize("name", ["Sat [/]", "Sat [v2]", "Sat [bold]x[/bold] :rocket:"])
def test_check_table_shows_names_literally(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch, name: str
) -> None:
    config(tmp_path, name, "dd[/]x.toml")
    monkeypatch.chdir(tmp_path)  # a short path: the title rule fits the console
    r = cli(capsys, "check", "dd[/]x.toml")
    assert r.code == ExitStatus.OK, r.err
    assert name in r.out and "dd[/]x.toml" in r.out


def test_check_table_escapes_control_characters(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    r = cli(capsys, "check", config(tmp_path, ESC_NAME))
    assert r.code == ExitStatus.OK, r.err
    assert "Sat\\x1b[31mRED\\x1b[0m\\x07\\x7f\\x9b" in r.out
    assert not any(c in r.out for c in "\x1b\x07\x7f\x9b")


def test_stderr_messages_are_literal(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    (tmp_path / "bad[").mkdir()
    bad = write(tmp_path, "bad[/]x\x1b.toml", "[spacecraft]\ninertia_kg_m2 = [1.0, 2.0]\n")
    r = cli(capsys, "check", bad)
    assert r.code == ExitStatus.USAGE
    assert "bad[/]x\\x1b.toml" in r.err and "\x1b" not in r.err
    out = tmp_path / "map[v2].png"
    r = cli(capsys, "map", "-o", out, "-n", "20")
    assert r.code == ExitStatus.OK and f"wrote {out}" in r.err.replace("\n", "")


def test_sweep_table_shows_names_literally(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    spec = sweep_spec(tmp_path, name="Sweep [/] [v2] \x1b[31m")
    r = cli(capsys, "sweep", spec, "-q")
    assert r.code == ExitStatus.OK, r.err
    assert "Sweep [/] [v2] \\x1b[31m" in r.out and "\x1b" not in r.out


def render_inline(text: str) -> str:
    return str(MarkdownIt("commonmark").renderInline(text))


@given(st.text(st.characters(blacklist_categories=("Cs",)), max_size=30))
def test_markdown_escape_renders_literally(text: str) -> None:
    shown = visible(text)
    rendered = render_inline(f"x{markdown(text)}x")  # x..x: no leading/trailing spaces
    assert html.unescape(rendered) == f"x{shown}x"


def test_markdown_table_cells_hold_names(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    name = "Sat *v2* | `x` _y_ [l](u) <b> $m$ # ~s~"
    r = cli(capsys, "check", config(tmp_path, name, "a|b.toml"), "-f", "markdown")
    assert r.code == ExitStatus.OK
    html_table = MarkdownIt("commonmark").enable("table").render(r.out)
    cells = ET.fromstring(f"<r>{html_table}</r>").findall(".//tbody/tr/td")
    assert len(cells) == 10  # the last two: mass and centre of mass
    assert str(cells[0].text).endswith("/a|b.toml") and cells[1].text == name


def test_sweep_markdown_escapes_the_name(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    r = cli(capsys, "sweep", sweep_spec(tmp_path, name="*bold* [x]"), "-f", "markdown", "-q")
    assert r.code == ExitStatus.OK
    assert r.out.startswith("### ggstab sweep: \\*bold\\* \\[x\\]\n")


def test_mathtext_escapes_dollars() -> None:
    assert mathtext("$x^$ and \x1b") == "\\$x^\\$ and \\x1b"


def test_map_labels_with_dollars_are_drawn(tmp_path: Path) -> None:
    grid = Grid.square(30)
    fig = region_map(
        grid,
        rasterize(grid),
        markers=[Marker(0.5, 0.2, "cost $x^$ sat", True)],
        tracks=[Track(np.array([0.1]), np.array([0.05]), np.array([True]), "$run$^", False)],
    )
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert "cost \\$x^\\$ sat" in texts
    save(fig, io.BytesIO(), "png", 40)  # raised "check $...$ math in --title" before


def test_map_cli_with_dollar_names(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    sat = config(tmp_path, "cost $x^$")
    r = cli(capsys, "map", "-o", tmp_path / "m.png", "-n", "20", "-s", sat, "-q")
    assert r.code == ExitStatus.OK, r.err


# --- 4. JUnit is valid XML 1.0 --------------------------------------------------------


def test_check_junit_with_control_characters_parses(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    junit = tmp_path / "r.xml"
    r = cli(capsys, "check", config(tmp_path, ESC_NAME), "-f", "json", "--junit", junit)
    assert r.code == ExitStatus.OK
    case = ET.parse(junit).getroot().find("testsuite/testcase")
    assert case is not None and "Sat\\x1b[31mRED" in str(case.get("name"))


@given(st.text(st.characters(blacklist_categories=()), max_size=40))
def test_junit_is_valid_xml_for_any_text(text: str) -> None:
    doc = junit_xml(text, [JUnitCase(text, "failure", text, text, text, text)])
    root = ET.fromstring(doc.encode("utf-8"))
    case = root.find("testsuite/testcase")
    assert case is not None and case.get("name") == xml_text(text)
    failure = case.find("failure")
    assert failure is not None and failure.get("message") == xml_text(text)
    assert (failure.text or "") == xml_text(text)


# --- 9. Sweep rows CSV ----------------------------------------------------------------

HOSTILE = ["spacecraft.components.boom, tip.length_m", 'a "quoted" name', "line\nbreak"]


def chunk(n: int = 7) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    rng = np.random.default_rng(3)
    values = {name: rng.normal(size=n) * 10.0 ** rng.integers(-9, 17, n) for name in HOSTILE}
    values[HOSTILE[0]][:4] = [1.0, -0.0, 0.1, 1e-5]
    res = rng.normal(size=n) / 3
    res[:3] = [np.nan, -0.0, 2.0]
    cols = {
        "valid": ~np.isnan(res),
        "k_R": res,
        "region_code": np.arange(n, dtype=np.int8) % 9,
        "stable": rng.random(n) < 0.5,
        "margin": res * 1e12,
    }
    return values, cols


def rows_text(use_pyarrow: bool | None, chunks: int = 2) -> str:
    buffer = io.StringIO()
    sink = CsvRows(buffer, use_pyarrow=use_pyarrow)
    values, cols = chunk()
    for i in range(chunks):
        sink.write(7 * i, values, cols)
    return buffer.getvalue()


def test_csv_rows_quote_hostile_names_and_round_trip() -> None:
    text = rows_text(False)
    rows = list(csv.reader(io.StringIO(text, newline="")))
    header = rows[0]
    assert header[1:4] == HOSTILE
    assert len(header) == 10 and all(len(r) == len(header) for r in rows)
    values, cols = chunk()
    for i, row in enumerate(rows[1:8]):
        cell = dict(zip(header, row, strict=True))
        assert cell["case"] == str(i)
        for name in HOSTILE:
            assert float(cell[name]) == values[name][i]  # full precision
        assert cell["stable"] == ("true" if cols["stable"][i] else "false")
        k_r = cols["k_R"][i]
        assert cell["k_R"] == "" if np.isnan(k_r) else float(cell["k_R"]) == k_r
    assert "-0" not in [c for r in rows for c in r]
    assert rows[3][header.index("k_R")] == "2"


def test_pyarrow_and_fallback_write_the_same_bytes() -> None:
    pytest.importorskip("pyarrow")
    assert rows_text(True) == rows_text(False)


def test_pyarrow_rows_cut_across_threads_keep_their_order(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    pytest.importorskip("pyarrow")
    import ggstab.output.io.rows as rows

    monkeypatch.setattr(rows.os, "cpu_count", lambda: 3)
    monkeypatch.setattr(rows, "_PART_ROWS", 2)  # 7 rows: three parts of 2, 2 and 3
    assert len(rows._arrow_rows(rows._arrow_csv(), [np.arange(7)])) == 3
    assert rows_text(True) == rows_text(False)


@given(st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=1, max_size=20))
def test_float_text_matches_pyarrow_and_reads_back(xs: list[float]) -> None:
    x = np.array(xs)
    text = format_floats(x)
    for value, cell in zip(xs, text, strict=True):
        if np.isnan(value):
            assert cell == ""
        else:
            assert float(cell) == value and cell != "-0"
    pa = pytest.importorskip("pyarrow")
    import pyarrow.csv as pacsv

    sink = pa.BufferOutputStream()
    table = pa.table({"x": pa.array(x + 0.0, mask=np.isnan(x))})
    pacsv.write_csv(table, sink, write_options=pacsv.WriteOptions(include_header=False))
    assert sink.getvalue().to_pybytes().decode().splitlines() == text


def test_sweep_cli_rows_with_a_comma_in_a_component_name(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    spec = sweep_spec(tmp_path, boom="boom, tip")
    out = tmp_path / "rows.csv"
    r = cli(capsys, "sweep", spec, "-o", out, "-q")
    assert r.code == ExitStatus.OK, r.err
    rows = list(csv.reader(io.StringIO(out.read_text(), newline="")))
    assert "spacecraft.components.boom, tip.length_m" in rows[0]
    assert len(rows) == 6 and {len(r) for r in rows} == {len(rows[0])}


# --- 12. Map CSV, legend, aspect, region labels, plural, closed stdout ----------------


def test_map_csv_has_no_negative_zero() -> None:
    buffer = io.StringIO()
    write_csv(buffer, Grid.square(3))
    cells = [c for line in buffer.getvalue().splitlines() for c in line.split(",")]
    assert "0" in cells and not [c for c in cells if c in ("-0", "-0.0")]


def legend_texts(fig: object) -> list[str]:
    return [t.get_text() for t in fig.legends[0].get_texts()]  # type: ignore[attr-defined]


def test_track_legend_says_which_dots_are_stable() -> None:
    grid = Grid.square(30)
    track = Track(
        np.array([0.1, 0.2]), np.array([0.05, 0.3]), np.array([True, False]), "mc", False
    )
    texts = legend_texts(region_map(grid, rasterize(grid), tracks=[track]))
    assert "sweep case: stable" in texts and "sweep case: not stable" in texts
    assert "sweep case: stable" not in legend_texts(region_map(grid, rasterize(grid)))


def test_stretched_zoom_says_it_is_not_to_scale() -> None:
    grid = Grid.square(30, (-0.2, 0.02), (-1.0, 0.02))
    fig = region_map(grid, rasterize(grid))
    texts = [*fig.texts, *fig.axes[0].texts]
    notes = [t.get_text() for t in texts if "not to scale" in t.get_text()]
    assert len(notes) == 1 and notes[0].startswith("axes not to scale: k_Y stretched ")
    square = Grid.square(30)
    plain = region_map(square, rasterize(square))
    texts = [t.get_text() for t in [*plain.texts, *plain.axes[0].texts]]
    assert not [t for t in texts if "not to scale" in t]


@pytest.mark.parametrize(("n", "labelled"), [(2, False), (3, False), (101, True)])
def test_region_labels_only_where_the_region_is_drawn(n: int, labelled: bool) -> None:
    grid = Grid.square(n)
    texts = [t.get_text() for t in region_map(grid, rasterize(grid)).axes[0].texts]
    assert ("Lagrange" in texts) is labelled
    assert ("DeBra–Delp" in texts) is labelled


def test_one_case_is_singular(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    r = cli(capsys, "sweep", sweep_spec(tmp_path, num=1), "-q")
    assert r.code == ExitStatus.OK and "1 case (0 invalid)" in r.out


def test_closed_stdout_writes_no_junit(tmp_path: Path) -> None:
    good = config(tmp_path, "good")
    junit = tmp_path / "r.xml"
    read_end, write_end = os.pipe()
    os.close(read_end)  # the reader is gone before ggstab writes: every write is EPIPE
    try:
        done = subprocess.run(
            [sys.executable, "-m", "ggstab", "check", str(good), "--junit", str(junit)],
            stdout=write_end,
            stderr=subprocess.PIPE,
            text=True,
            check=False,
            timeout=120,
        )
    finally:
        os.close(write_end)
    assert done.returncode == ExitStatus.USAGE, done.stderr
    assert "standard output was closed" in done.stderr
    assert not junit.exists()  # the outputs are complete together, stdout included


def _ggstab(*args: str | Path, **kwargs: object) -> subprocess.Popen[bytes]:
    return subprocess.Popen(  # type: ignore[call-overload, no-any-return]
        [sys.executable, "-m", "ggstab", *map(str, args)], stderr=subprocess.PIPE, **kwargs
    )


def test_a_closed_stdout_is_an_io_error_not_a_bug(tmp_path: Path) -> None:
    good = config(tmp_path, "good")
    for fmt in ("json", "table"):
        # The child starts with file descriptor 1 closed (as after `>&-`).
        p = _ggstab("check", good, "-f", fmt, preexec_fn=lambda: os.close(1))
        _, err = p.communicate(timeout=60)
        assert p.returncode == ExitStatus.USAGE, err
        assert b"standard output is closed" in err and b"Traceback" not in err


def test_a_reader_that_stops_early_is_detected_in_every_format(tmp_path: Path) -> None:
    """Output larger than a pipe's buffer, its reader gone after 10 bytes: exit 2."""
    files = [config(tmp_path, "good")] * 300
    for fmt in ("json", "table"):
        p = _ggstab("check", *files, "-f", fmt, stdout=subprocess.PIPE)
        assert p.stdout is not None
        p.stdout.read(10)
        p.stdout.close()
        _, err = p.communicate(timeout=120)
        assert p.returncode == ExitStatus.USAGE, (fmt, err)
        assert b"closed before all output was written" in err


def test_fifo_nobody_reads_is_an_error_not_a_hang(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import ggstab.output.io.atomic as atomic

    monkeypatch.setattr(atomic, "FIFO_READER_WAIT_S", 0.2)
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(OutputError, match=r"a FIFO that no process read within 0\.2 s"):
        write_text(fifo, "report\n")
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_csv_cells_with_carriage_returns_and_escapes_keep_their_records(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """A bare CR is not quoted by a CSV writer: it would split the record."""
    bell = config(tmp_path, "bell\a\b\r", "bell.toml")
    esc = config(tmp_path, ESC_NAME, "esc.toml")
    r = cli(capsys, "check", bell, esc, "-f", "csv")
    rows = list(csv.reader(io.StringIO(r.out)))
    assert len(rows) == 3 and len({len(row) for row in rows}) == 1
    assert rows[1][1] == "bell\\x07\\x08\\r"
    assert "\x1b" not in r.out and "\r" not in r.out


def test_markdown_leaves_no_github_shortcodes_links_or_mentions(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    name = ":rocket: http://evil.example/x @octocat"
    r = cli(capsys, "check", config(tmp_path, name), "-f", "markdown")
    assert "\\:rocket\\:" in r.out and "http\\://" in r.out and "\\@octocat" in r.out


def test_a_title_with_control_characters_is_drawn_escaped(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """No raw ESC reaches a figure (or matplotlib's missing-glyph warning on stderr)."""
    r = cli(capsys, "map", "-o", tmp_path / "t.svg", "--title", "a\x1b[31m $x$", "-n", "21", "-q")
    assert r.code == ExitStatus.OK, r.err
    assert "\x1b" not in r.err
    svg = (tmp_path / "t.svg").read_text(encoding="utf-8")
    assert "a\\x1b[31m" in svg


def test_json_never_carries_raw_c1_or_bidi_controls(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    name = "Sat\u009b31m\u202eevil\u2028\u0085"
    r = cli(capsys, "check", config(tmp_path, name), "-f", "json")
    assert r.code == ExitStatus.OK
    assert not any(c in r.out for c in "\u009b\u202e\u2028\u0085")
    assert json.loads(r.out)["results"][0]["name"] == name  # the same text, escaped


@pytest.mark.parametrize("option", ["--junit", "--summary"])
def test_a_file_output_given_as_dash_is_refused_not_named_dash(
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    option: str,
) -> None:
    monkeypatch.chdir(tmp_path)
    args = (
        ("check", config(tmp_path, "good"))
        if option == "--junit"
        else ("sweep", sweep_spec(tmp_path))
    )
    r = cli(capsys, *args, option, "-")
    assert r.code == ExitStatus.USAGE
    assert f"{option} -: this output goes to a file; give a path" in r.err
    assert not (tmp_path / "-").exists()
