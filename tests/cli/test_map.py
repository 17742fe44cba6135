"""`ggstab map`: files and formats, CSV round trips, overlays, memory, bad input."""

from __future__ import annotations

import csv
import io
import json
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from helpers import PITCH_UNSTABLE, PSIAKI, cli, write

from ggstab import REGIONS, Region
from ggstab.core.plane import Grid, rasterize
from ggstab.core.rigid.conditions import conditions
from ggstab.errors import UsageError
from ggstab.exitcodes import ExitStatus


def test_default_png(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    r = cli(capsys, "map", "--out", "regions.png")
    assert r.code == ExitStatus.OK
    data = (tmp_path / "regions.png").read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n")
    from matplotlib.image import imread

    image = imread(tmp_path / "regions.png")
    assert image.shape[0] > 1000 and image.shape[1] > 1500  # 10 x 6.6 in at 200 dpi
    assert "wrote regions.png (png, 1001 × 1001 cells)" in r.err
    # Reproducible bytes: no dates or versions in the file.
    assert cli(capsys, "map", "--out", "again.png").code == ExitStatus.OK
    assert (tmp_path / "again.png").read_bytes() == data


@pytest.mark.parametrize("suffix", ["svg", "pdf"])
def test_vector_formats(capsys: pytest.CaptureFixture[str], tmp_path: Path, suffix: str) -> None:
    out = tmp_path / f"m.{suffix}"
    assert cli(capsys, "map", "-o", out, "-n", "101", "--title", "Test map").code == ExitStatus.OK
    data = out.read_bytes()
    if suffix == "svg":
        root = ET.fromstring(data)
        assert root.tag.endswith("svg")
        assert b"Test map" in data  # text kept as text (svg.fonttype none)
    else:
        assert data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF")


def test_format_option_overrides_extension(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "map.dat"
    assert cli(capsys, "map", "-o", out, "--format", "svg", "-n", "20").code == ExitStatus.OK
    assert ET.fromstring(out.read_bytes()).tag.endswith("svg")


def test_csv_round_trip_and_sidecar(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "r.csv"
    ranges = ("--k-y-range", "-1.2", "1", "--k-r-range", "-1", "0.5")
    assert cli(capsys, "map", "-o", out, "-n", "37", *ranges).code == ExitStatus.OK
    grid = Grid.square(37, (-1.2, 1.0), (-1.0, 0.5))
    with out.open(newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == [
        "k_Y",
        "k_R",
        "region_code",
        "region",
        "b1",
        "b0",
        "discriminant",
        "max_real_root_over_omega",
    ]
    assert len(rows) == 37 * 37
    codes = np.array([int(r["region_code"]) for r in rows]).reshape(grid.shape)
    np.testing.assert_array_equal(codes, rasterize(grid))
    k_y = np.array([float(r["k_Y"]) for r in rows]).reshape(grid.shape)
    k_r = np.array([float(r["k_R"]) for r in rows]).reshape(grid.shape)
    np.testing.assert_array_equal(k_y[0], grid.k_y)  # exact: written with repr
    np.testing.assert_array_equal(k_r[:, 0], grid.k_r)
    assert all(r["region"] == REGIONS[Region(int(r["region_code"]))].identifier for r in rows)
    c = conditions(k_r, k_y)
    b1 = np.array([float(r["b1"]) for r in rows]).reshape(grid.shape)
    np.testing.assert_allclose(b1, c.b1, rtol=1e-9, atol=1e-12)  # 10 significant digits
    growth = [r["max_real_root_over_omega"] for r in rows]
    nonphysical = [r for r, g in zip(rows, growth, strict=True) if g == ""]
    assert nonphysical and all(r["region"] == "nonphysical" for r in nonphysical)
    assert all(
        float(r["max_real_root_over_omega"]) == 0.0
        for r in rows
        if r["region"] in ("lagrange", "debra-delp")
    )
    side = json.loads((tmp_path / "r.csv.json").read_text())
    assert side["schema"] == "ggstab.map/1"
    assert side["grid"]["n_y"] == 37 and side["grid"]["k_y_range"] == [-1.2, 1.0]
    assert side["convention"]["k_R"] == "(I2 - I1) / I3"
    assert [reg["identifier"] for reg in side["regions"]][:3] == [
        "nonphysical",
        "lagrange",
        "debra-delp",
    ]


def test_csv_to_stdout(capsys: pytest.CaptureFixture[str]) -> None:
    r = cli(capsys, "map", "--out", "-", "-n", "4")
    assert r.code == ExitStatus.OK
    rows = list(csv.DictReader(io.StringIO(r.out)))
    assert [int(x["region_code"]) for x in rows] == rasterize(Grid.square(4)).reshape(-1).tolist()
    assert r.err == ""


def test_overlays_land_on_their_cells(tmp_path: Path) -> None:
    from ggstab.assess.analysis import analyze
    from ggstab.cli.map.k_plane import _markers
    from ggstab.config import load_case
    from ggstab.output.figures.region_map import region_map

    files = [write(tmp_path, "a.toml", PSIAKI), write(tmp_path, "p.toml", PITCH_UNSTABLE)]
    markers = _markers(files, orientations=True, problems=[])
    assert len(markers) == 2 * 6
    grid = Grid.square(401)
    codes = rasterize(grid)
    for path in files:
        a = analyze(load_case(path))
        cell = grid.cell_of(a.k_Y, a.k_R)
        assert cell is not None
        assert codes[cell] == a.region.code  # the marker sits on a cell of its own region
    fig = region_map(grid, codes, markers=markers)
    plotted = {
        (float(line.get_xdata()[0]), float(line.get_ydata()[0]))
        for line in fig.axes[0].lines
        if len(line.get_xdata()) == 1
    }
    assert (0.9473684210526315, 0.75) in plotted  # Psiaki: (k_Y, k_R) = (90/95, 15/20)
    assert {(m.k_y, m.k_r) for m in markers} == plotted
    stable = {m.label: m.stable for m in markers}
    assert stable["Psiaki"] is True and stable["pitchy"] is False
    # Lagrange: largest (b2 = 82) on the normal, middle (b3 = 70) along-track, b1 radial.
    assert stable["pitchy: b3 b2 b1"] is True


def test_overlay_from_the_command_line(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "o.png"
    r = cli(
        capsys,
        "map",
        "-o",
        out,
        "-n",
        "51",
        "-s",
        write(tmp_path, "a.toml", PSIAKI),
        "--orientations",
    )
    assert r.code == ExitStatus.OK and out.exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--k-y-range", "0.5", "0.5"), "--k-y-range: k_Y range must be finite with low < high"),
        (("--k-r-range", "1", "-1"), "--k-r-range: k_R range must be finite with low < high"),
        (("--k-y-range", "nan", "1"), "--k-y-range: k_Y range must be finite"),
        (("-n", "1"), "Invalid value for '--resolution'"),
        (("-n", "100000"), "Invalid value for '--resolution'"),
        (("--format", "jpg"), "Invalid value for '--format'"),
    ],
)
def test_bad_options_exit_2_and_write_nothing(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, args: tuple[str, ...], message: str
) -> None:
    out = tmp_path / "m.png"
    r = cli(capsys, "map", "-o", out, *args)
    assert r.code == ExitStatus.USAGE
    assert message in " ".join(r.err.split()), r.err
    assert list(tmp_path.iterdir()) == []


def test_unknown_extension_and_stdout_formats(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    r = cli(capsys, "map", "-o", tmp_path / "m.jpeg")
    assert r.code == ExitStatus.USAGE
    assert "cannot tell the format from the extension '.jpeg'" in r.err
    r = cli(capsys, "map", "-o", "-", "--format", "png")
    assert r.code == ExitStatus.USAGE and "standard output takes CSV only" in r.err


def test_grid_too_large_for_memory(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from ggstab.cli.map import k_plane
    from ggstab.cli.map.defaults import MAX_RESOLUTION, MapFormat
    from ggstab.output.map import memory

    monkeypatch.setattr(memory, "available_bytes", lambda: 100_000_000)
    r = cli(capsys, "map", "-o", tmp_path / "m.png", "-n", "5000")
    assert r.code == ExitStatus.USAGE
    # 0.3 GB base + 5000^2 bytes of codes + 4096^2 drawn cells x 80 bytes = 1.7 GB
    assert "needs about 1.7 GB of memory, and 0.1 GB is available" in r.err
    assert list(tmp_path.iterdir()) == []
    # The largest resolution fits this machine (24 GB): only MAX_DRAWN^2 cells are drawn.
    monkeypatch.setattr(memory, "available_bytes", lambda: 24_000_000_000)
    k_plane._check_memory(Grid.square(MAX_RESOLUTION), MapFormat.png)


def test_unwritable_destination(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    r = cli(capsys, "map", "-o", tmp_path / "missing" / "m.png", "-n", "10")
    assert r.code == ExitStatus.USAGE and "does not exist" in r.err
    r = cli(capsys, "map", "-o", tmp_path, "--format", "png", "-n", "10")
    assert r.code == ExitStatus.USAGE and "is a directory" in r.err


def test_bad_overlay_config_writes_nothing(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    bad = write(tmp_path, "bad.toml", "[spacecraft]\ninertia_kg_m2 = [1.0, 2.0]\n")
    out = tmp_path / "m.png"
    r = cli(capsys, "map", "-o", out, "-s", bad)
    assert r.code == ExitStatus.USAGE
    assert "spacecraft.inertia_kg_m2: expected an array of 3 values, got 2" in r.err
    assert not out.exists()


def test_failed_write_leaves_previous_file_intact(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import ggstab.output.figures.region_map

    out = tmp_path / "m.png"
    out.write_bytes(b"previous")

    def broken_save(fig: object, handle: io.BufferedWriter, fmt: str, dpi: int) -> None:
        handle.write(b"half a PNG")
        raise KeyboardInterrupt

    monkeypatch.setattr(ggstab.output.figures.region_map, "save", broken_save)
    r = cli(capsys, "map", "-o", out, "-n", "10")
    assert r.code == ExitStatus.INTERRUPTED
    assert out.read_bytes() == b"previous"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.png"]  # no temporary left


def test_cli_default_view_is_the_core_square() -> None:
    """The CLI keeps its default as a literal (help must not import numpy): it is the core's."""
    from ggstab.cli.map.defaults import FULL_RANGE as CLI_RANGE
    from ggstab.core.plane import FULL_RANGE

    assert CLI_RANGE == FULL_RANGE


def test_an_address_space_limit_counts_as_memory(monkeypatch: pytest.MonkeyPatch) -> None:
    """`ulimit -v` bounds what the map may allocate, whatever the machine has free."""
    import resource

    from ggstab.cli.map import k_plane
    from ggstab.cli.map.defaults import MapFormat
    from ggstab.output.map import memory

    monkeypatch.setattr(
        resource, "getrlimit", lambda which: (1_000_000_000, resource.RLIM_INFINITY)
    )
    have = memory.available_bytes()
    assert have is not None and have <= 1_000_000_000 + memory.IMAGE_BASE_BYTES
    with pytest.raises(UsageError, match=r"needs about 2\.0 GB of memory"):
        k_plane._check_memory(Grid.square(20000), MapFormat.png)


def test_running_out_of_memory_anywhere_is_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def starved(case: object, **options: object) -> None:
        raise MemoryError

    monkeypatch.setattr("ggstab.assess.analysis.analyze", starved)
    r = cli(capsys, "check", write(tmp_path, "a.toml", PSIAKI))
    assert r.code == ExitStatus.USAGE
    assert "not enough memory" in r.err and "internal error" not in r.err


def test_every_bad_overlay_file_is_reported_at_once(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    good = write(tmp_path, "good.toml", PSIAKI)
    bad = write(tmp_path, "bad.toml", "[spacecraft]\ninertia_kg_m2 = [1.0, 2.0]\n")
    out = tmp_path / "m.png"
    r = cli(capsys, "map", "-o", out, "-s", good, "-s", bad, "-s", tmp_path / "gone.toml",
            "--overlay", tmp_path / "gone.csv")  # fmt: skip
    assert r.code == ExitStatus.USAGE
    lines = [line for line in r.err.splitlines() if line.startswith("error: ")]
    assert len(lines) == 3, r.err
    for source, line in zip(
        (bad, tmp_path / "gone.toml", tmp_path / "gone.csv"), lines, strict=True
    ):
        assert line.startswith(f"error: {source}: "), r.err
    assert not out.exists()


def test_bad_title_math_is_a_usage_error(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "m.png"
    r = cli(capsys, "map", "-o", out, "-n", "11", "--title", "$x^$", "-q")
    assert r.code == ExitStatus.USAGE
    assert "the figure cannot be drawn" in r.err and "math in the title" in r.err
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_tiny_spans_emoji_titles_and_empty_overlays(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    r = cli(capsys, "map", "-o", tmp_path / "a.svg", "--k-r-range", "-1e-320", "1e-320")
    assert r.code == ExitStatus.USAGE and "k_R range must span at least 1e-09" in r.err
    r = cli(capsys, "map", "-o", tmp_path / "b.png", "--overlay", "")
    assert r.code == ExitStatus.USAGE and 'error: "": empty path, expected a rows file' in r.err
    # A glyph the font lacks is drawn as a box; no warning reaches stderr (or pytest).
    r = cli(capsys, "map", "-o", tmp_path / "c.png", "-n", "11", "--title", "\U0001f680 rocket")
    assert r.code == ExitStatus.OK and "Warning" not in r.err
