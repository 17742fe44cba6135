"""Hostile and odd input files: nesting, endless streams, FIFOs, devices, huge error lists.

Every one is a config error for that file (exit 2, the file named), never a traceback,
a hang or exhausted memory, and the other files of a batch keep their results.
Device nodes and FIFOs are made inside tmp_path; the system's /dev is never read.
"""

from __future__ import annotations

import errno
import json
import os
import stat
import threading
from collections.abc import Iterator
from pathlib import Path

import pytest
from helpers import CONFIGS, PSIAKI, cli, write

import ggstab.config.read as read
from ggstab.config import MAX_CONFIG_BYTES, case_from_dict, load_case, read_toml
from ggstab.config.read import has_spacecraft_table
from ggstab.errors import MAX_KEPT_ISSUES, MAX_LISTED_ISSUES, ConfigError, ConfigIssue
from ggstab.exitcodes import ExitStatus

DEEP_ARRAY = "name = " + "[" * 500 + "]" * 500 + "\n"  # ~1 kB; tomllib recurses per level
TOO_DEEP = "arrays and tables nested more than 32 levels deep; no config needs that"


def issues_of(path: str | Path) -> list[str]:
    with pytest.raises(ConfigError) as info:
        load_case(path)
    assert info.value.source == str(path)
    return [str(i) for i in info.value.issues]


# --- nesting ---------------------------------------------------------------------


def test_deep_toml_is_a_config_error_and_the_batch_survives(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    deep = write(tmp_path, "deep.toml", DEEP_ARRAY)
    good = write(tmp_path, "good.toml", PSIAKI)
    r = cli(capsys, "check", deep, good, "-f", "json")
    assert r.code == ExitStatus.USAGE
    assert f"error: {deep}: line 1: {TOO_DEEP}" in r.err
    results = json.loads(r.out)["results"]
    assert [x["source"] for x in results] == [str(deep), str(good)]
    assert results[0]["error"] == f"{deep}: line 1: {TOO_DEEP}"
    assert results[1]["stable"] is True


def test_deep_toml_in_map_and_sweep(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    deep = write(tmp_path, "deep.toml", DEEP_ARRAY)
    r = cli(capsys, "map", "-o", tmp_path / "m.png", "-n", "20", "-s", deep)
    assert r.code == ExitStatus.USAGE and f"{deep}: line 1: {TOO_DEEP}" in r.err
    assert not (tmp_path / "m.png").exists()
    # The spec itself, then a spec whose base is too deep.
    r = cli(capsys, "sweep", deep)
    assert r.code == ExitStatus.USAGE and f"{deep}: line 1: {TOO_DEEP}" in r.err
    spec = write(
        tmp_path,
        "spec.toml",
        '[sweep]\nbase = "deep.toml"\n[[sweep.parameters]]\npath = "spacecraft.inertia_kg_m2[0]"\n'
        "values = [1.0]\n",
    )
    r = cli(capsys, "sweep", spec)
    assert r.code == ExitStatus.USAGE and f"{deep}: line 1: {TOO_DEEP}" in r.err


@pytest.mark.parametrize(
    ("text", "line"),
    [
        ("\n\nx = " + "{a = " * 300 + "1" + "}" * 300, 3),  # inline tables: recursive in tomllib
        ("#\n[" + ".".join(["a"] * 100_000) + "]\n", 2),  # dotted keys: quadratic in tomllib
        ("[spacecraft]\ninertia_kg_m2 = " + "[" * 33 + "]" * 33 + "\n", 2),
    ],
)
def test_absurd_nesting_is_refused_before_parsing(tmp_path: Path, text: str, line: int) -> None:
    assert issues_of(write(tmp_path, "n.toml", text)) == [f"line {line}: {TOO_DEEP}"]


def test_nesting_limit_counts_tables_and_arrays_together(tmp_path: Path) -> None:
    ok = "x = " + "[" * 32 + "]" * 32 + '\n[a]\nb = "' + ".".join(["a"] * 100) + '"\n'
    assert read_toml(str(write(tmp_path, "ok.toml", ok)))["a"]["b"].count(".") == 99
    header = "[" + ".".join(["a"] * 20) + "]\n"  # 20 levels of tables ...
    deep = header + "x = " + "[" * 20 + "]" * 20 + "\n"  # ... and 20 of arrays in them
    assert issues_of(write(tmp_path, "deep.toml", deep)) == [f"a: {TOO_DEEP}"]


def test_validation_of_deep_data_does_not_recurse() -> None:
    """Data deeper than Python's recursion limit (not from TOML) still gets a clean error."""
    deep: object = 1.0
    for _ in range(20_000):
        deep = [deep]
    nested: object = {}
    for _ in range(20_000):
        nested = {"x": nested}
    with pytest.raises(ConfigError) as info:
        case_from_dict({"spacecraft": {"inertia_kg_m2": deep, "x": nested}}, "d.toml")
    assert [str(i) for i in info.value.issues] == [
        "spacecraft.inertia_kg_m2[0]: expected a number (kg m^2), got an array of 1",
        "spacecraft.x: unknown key (allowed here: name, inertia_kg_m2, inertia_tensor_kg_m2, "
        "components)",
    ]


def test_integer_of_thousands_of_digits(tmp_path: Path) -> None:
    """tomllib raises a plain ValueError (Python's int-from-string digit limit)."""
    path = write(tmp_path, "i.toml", "schema_version = 1" + "0" * 5000 + "\n")
    assert issues_of(path) == [
        "invalid TOML: an integer of thousands of digits (TOML integers are 64-bit)"
    ]


# --- bounded reading: devices, FIFOs, pipes ---------------------------------------


@pytest.fixture
def zero_device(tmp_path: Path) -> Path:
    """A character device with /dev/zero's numbers, made in tmp_path (needs root)."""
    path = tmp_path / "zero"
    try:
        os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(1, 5))
        with open(path, "rb") as f:
            f.read(1)
    except PermissionError:
        pytest.skip("cannot make or open a device node here (not root, or a nodev mount)")
    return path


def test_endless_char_device_is_refused_after_the_limit(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, zero_device: Path
) -> None:
    good = write(tmp_path, "good.toml", PSIAKI)
    r = cli(capsys, "check", zero_device, good, "-f", "csv")
    assert r.code == ExitStatus.USAGE
    assert (
        f"{zero_device}: more than {MAX_CONFIG_BYTES} bytes; config files are limited to "
        f"{MAX_CONFIG_BYTES} bytes"
    ) in r.err
    assert "\ngood.toml,Psiaki,," in r.out.replace(str(tmp_path) + "/", "")


class EndlessWriter:
    """Writes ``chunk`` to a file descriptor until the reader closes its end."""

    def __init__(self, open_fd: object, chunk: bytes) -> None:
        self.written = 0
        self.error: BaseException | None = None
        self.thread = threading.Thread(target=self._run, args=(open_fd, chunk), daemon=True)
        self.thread.start()

    def _run(self, open_fd: object, chunk: bytes) -> None:
        fd = open_fd() if callable(open_fd) else open_fd
        try:
            while True:
                self.written += os.write(fd, chunk)
        except BrokenPipeError:
            pass  # the reader has read its limit and closed
        except BaseException as exc:  # pragma: no cover - reported by the test
            self.error = exc
        finally:
            os.close(fd)


@pytest.fixture
def endless_fifo(tmp_path: Path) -> Iterator[tuple[Path, EndlessWriter]]:
    path = tmp_path / "endless.toml"
    os.mkfifo(path)
    writer = EndlessWriter(lambda: os.open(path, os.O_WRONLY), b"# comment\n" * 6554)
    yield path, writer
    if writer.thread.is_alive():  # the reader never opened it: release the writer
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
        os.close(fd)
    writer.thread.join(timeout=10)
    assert not writer.thread.is_alive() and writer.error is None


def test_endless_fifo_is_refused_after_the_limit(
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    endless_fifo: tuple[Path, EndlessWriter],
) -> None:
    path, writer = endless_fifo
    good = write(tmp_path, "good.toml", PSIAKI)
    r = cli(capsys, "check", path, good, "-f", "csv")
    assert r.code == ExitStatus.USAGE
    assert f"{path}: more than {MAX_CONFIG_BYTES} bytes" in r.err
    assert "good.toml,Psiaki,," in r.out
    writer.thread.join(timeout=10)
    # The reader stopped at limit + 1 bytes; the pipe buffer holds at most 1 MiB more.
    assert writer.written <= 3 * MAX_CONFIG_BYTES


def test_endless_pipe_like_stdin_is_refused(tmp_path: Path) -> None:
    """``yes | ggstab check /dev/stdin``: a pipe, reached here through /proc/self/fd."""
    r, w = os.pipe()
    writer = EndlessWriter(w, b"y\n" * 4096)
    try:
        with pytest.raises(ConfigError, match=f"more than {MAX_CONFIG_BYTES} bytes"):
            read_toml(f"/proc/self/fd/{r}")
    finally:
        os.close(r)
    writer.thread.join(timeout=10)
    assert not writer.thread.is_alive() and writer.error is None


def test_fifo_with_a_writer_is_read(tmp_path: Path) -> None:
    path = tmp_path / "c.toml"
    os.mkfifo(path)

    def feed() -> None:
        with open(path, "w", encoding="utf-8") as f:  # blocks until the reader opens
            f.write(PSIAKI)

    thread = threading.Thread(target=feed, daemon=True)
    thread.start()
    assert load_case(path).spacecraft.name == "Psiaki"
    thread.join(timeout=10)


def test_fifo_without_a_writer_does_not_hang(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(read, "FIFO_WRITER_WAIT_S", 0.05)
    path = tmp_path / "lonely.toml"
    os.mkfifo(path)
    assert issues_of(path) == ["is a FIFO and no process opened it for writing within 0.05 s"]


def test_regular_file_over_the_limit_and_other_file_kinds(tmp_path: Path) -> None:
    big = tmp_path / "big.toml"
    big.write_bytes(b"#" * (MAX_CONFIG_BYTES + 1))
    assert issues_of(big) == [
        f"file is {MAX_CONFIG_BYTES + 1} bytes; config files are limited to "
        f"{MAX_CONFIG_BYTES} bytes"
    ]
    exact = tmp_path / "exact.toml"
    exact.write_bytes(PSIAKI.encode() + b"#" * (MAX_CONFIG_BYTES - len(PSIAKI)))
    assert load_case(exact).spacecraft.name == "Psiaki"
    assert issues_of(tmp_path) == ["is a directory, expected a TOML file"]
    assert issues_of(tmp_path / "missing.toml") == ["no such file"]
    with pytest.raises(ConfigError) as info:
        load_case("")
    assert str(info.value) == '"": empty path, expected a TOML file'


def test_unreadable_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(path: str, flags: int) -> int:
        raise PermissionError(errno.EACCES, "Permission denied")

    monkeypatch.setattr(read.os, "open", refuse)  # we run as root: chmod would not stop us
    assert issues_of(tmp_path / "c.toml") == ["cannot read: Permission denied"]


# --- messages: dates, duplicate tables, tiny numbers, versions, names -------------


def test_dates_and_times_are_shown_as_toml_writes_them(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        "d.toml",
        "[spacecraft]\nname = 2026-01-01\n"
        "inertia_kg_m2 = [1979-05-27T07:32:00Z, 1979-05-27T07:32:00.5, 07:32:00]\n",
    )
    assert issues_of(path) == [
        "spacecraft.name: expected a string, got 2026-01-01 (a date)",
        "spacecraft.inertia_kg_m2[0]: expected a number (kg m^2), got "
        "1979-05-27T07:32:00+00:00 (a date-time)",
        "spacecraft.inertia_kg_m2[1]: expected a number (kg m^2), got "
        "1979-05-27T07:32:00.500000 (a local date-time)",
        "spacecraft.inertia_kg_m2[2]: expected a number (kg m^2), got 07:32:00 (a time)",
    ]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "[spacecraft]\nname = 'a'\n[orbit]\n[spacecraft]\n",
            "invalid TOML: table [spacecraft] is defined twice (at line 4, column 12)",
        ),
        (
            '["my sat".x]\n["my sat".x]\n',
            'invalid TOML: table ["my sat".x] is defined twice (at line 2, column 12)',
        ),
        (
            "[spacecraft]\nname = 'a'\nname = 'b'\n",
            "invalid TOML: key name is already defined (at line 3, column 11)",
        ),
        (
            "orbit = {altitude_km = 500}\n[orbit.x]\n",
            "invalid TOML: table [orbit.x] is defined twice (at line 2, column 9)",
        ),
        (
            "orbit = {altitude_km = 500}\norbit.body = 'moon'\n",
            "invalid TOML: orbit is already defined as a value or inline table and cannot be "
            "extended (at line 2, column 20)",
        ),
    ],
)
def test_duplicate_tables_and_keys_read_well(tmp_path: Path, text: str, message: str) -> None:
    assert issues_of(write(tmp_path, "t.toml", text)) == [message]


def test_tiny_numbers_are_refused(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        "t.toml",
        """
[[spacecraft.components]]
name = "a"
shape = "box"
mass_kg = 1e-31
size_m = [5e-324, 1.0, 0.0]
position_m = [1e-310, -1e-301, -1e-299]
orientation_deg = [-0.0, 1e-300, -2.5e-320]
[orbit]
mu_km3_s2 = 1e-40
body_radius_km = 6000.0
altitude_km = 1e-320
""",
    )
    tiny = "(too small to keep its precision)"
    assert issues_of(path) == [
        "spacecraft.components[0].mass_kg: expected a number from 1e-30 to 1e30 (kg), got 1e-31",
        "spacecraft.components[0].position_m[0]: expected 0 or a number of magnitude at "
        f"least 1e-300 (m), got 1e-310 {tiny}",
        "spacecraft.components[0].position_m[1]: expected 0 or a number of magnitude at "
        f"least 1e-300 (m), got -1e-301 {tiny}",
        "spacecraft.components[0].orientation_deg[2]: expected 0 or a number of magnitude at "
        f"least 1e-300 (deg), got -2.5e-320 {tiny}",
        "spacecraft.components[0].size_m[0]: expected a number from 1e-30 to 1e30 (m), got 5e-324",
        "spacecraft.components[0].size_m[2]: expected a number > 0 (m), got 0.0",
        "orbit.mu_km3_s2: expected a number from 1e-30 to 1e30 (km^3/s^2), got 1e-40",
        "orbit.altitude_km: expected 0 or a number of magnitude at least 1e-300 (km), "
        f"got 1e-320 {tiny}",
    ]
    tensor = write(
        tmp_path,
        "tensor.toml",
        "[spacecraft]\ninertia_tensor_kg_m2 = [[95.0, 5e-324, 0.0], [5e-324, 110.0, 0.0], "
        "[0.0, 0.0, 20.0]]\n",
    )
    assert issues_of(tensor)[0] == (
        "spacecraft.inertia_tensor_kg_m2[0][1]: expected 0 or a number of magnitude at least "
        "1e-300 (kg m^2), got 5e-324 (too small to keep its precision)"
    )
    for moments in ("[1e-30, 1.5e-30, 2e-30]", "[6e29, 8e29, 1e30]"):  # both ends included
        bounds = write(tmp_path, "b.toml", f"[spacecraft]\ninertia_kg_m2 = {moments}\n")
        assert load_case(bounds).spacecraft.name == "b"


def test_empty_component_name_is_refused(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        "c.toml",
        '[[spacecraft.components]]\nname = ""\nshape = "box"\nmass_kg = 1.0\n'
        "size_m = [1.0, 2.0, 3.0]\n",
    )
    assert issues_of(path) == ["spacecraft.components[0].name: expected a non-empty string"]


# --- thousands of problems --------------------------------------------------------


def test_thousands_of_unknown_keys_are_capped(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    n = 5000
    keys = "".join(f"k{i} = 1\n" for i in range(n))
    path = write(tmp_path, "many.toml", f"[spacecraft]\ninertia_kg_m2 = [2.0, 3.0, 4.0]\n{keys}")
    with pytest.raises(ConfigError) as info:
        load_case(path)
    exc = info.value
    assert exc.total == n and len(exc.issues) == MAX_KEPT_ISSUES
    lines = str(exc).splitlines()
    assert lines[0] == f"{path}: {n} problems"
    assert lines[1] == (
        "  spacecraft.k0: unknown key (allowed here: name, inertia_kg_m2, "
        "inertia_tensor_kg_m2, components)"
    )
    assert lines[2] == "  spacecraft.k1: unknown key"  # the allowed keys are listed once
    assert lines[-1] == f"  ... and {n - MAX_LISTED_ISSUES} more problems"
    assert len(lines) == MAX_LISTED_ISSUES + 2
    r = cli(capsys, "check", path, "-f", "json")
    assert r.code == ExitStatus.USAGE and len(r.err) < 2000
    (result,) = json.loads(r.out)["results"]
    assert len(result["error_details"]) == MAX_KEPT_ISSUES
    assert result["error"].endswith(f"... and {n - MAX_LISTED_ISSUES} more problems")
    assert len(r.out) < 100_000


def test_issues_omitted_by_the_caller_are_counted() -> None:
    exc = ConfigError("rows.csv", [ConfigIssue("line 2", "bad")] * 3, omitted=5)
    assert (exc.total, len(exc.issues)) == (8, 3)
    assert str(exc).splitlines()[0] == "rows.csv: 8 problems"
    assert str(exc).splitlines()[-1] == "  ... and 5 more problems"


def test_check_of_an_empty_path_says_so(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """Typer turned "" into Path("") == Path("."), reported as a directory."""
    r = cli(capsys, "check", "", write(tmp_path, "good.toml", PSIAKI))
    assert r.code == ExitStatus.USAGE
    assert r.err.startswith('error: "": empty path, expected a TOML file')
    assert "is a directory" not in r.err


def test_sweep_of_an_empty_path_says_so(capsys: pytest.CaptureFixture[str]) -> None:
    r = cli(capsys, "sweep", "")
    assert r.code == ExitStatus.USAGE
    assert r.err.startswith('error: "": empty path, expected a TOML file')


def test_sweep_spec_schema_version_is_the_integer_one(tmp_path: Path) -> None:
    from ggstab.errors import ConfigError
    from ggstab.sweep.load import load_spec

    spec = write(
        tmp_path,
        "s.toml",
        "schema_version = 1.0\n[sweep]\n[[sweep.parameters]]\npath = 'x'\nvalues = [1.0]\n"
        "[base.spacecraft]\ninertia_kg_m2 = [95.0, 110.0, 20.0]\n",
    )
    with pytest.raises(ConfigError) as info:
        load_spec(spec)
    assert "schema_version: expected the integer 1, got 1.0" in str(info.value)


def test_map_spacecraft_of_an_empty_path_says_so(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    r = cli(capsys, "map", "-o", tmp_path / "m.png", "-s", "")
    assert r.code == ExitStatus.USAGE
    assert r.err.startswith('error: "": empty path, expected a TOML file')
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("args", "option"),
    [
        (("check", "{good}", "-o", ""), "--output"),
        (("check", "{good}", "--junit", ""), "--junit"),
        (("map", "-o", ""), "--out"),
        (("sweep", "{spec}", "--summary", ""), "--summary"),
    ],
)
def test_an_empty_output_path_says_so(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, args: tuple[str, ...], option: str
) -> None:
    good = write(tmp_path, "good.toml", PSIAKI)
    spec = CONFIGS / "sweeps" / "boom-length.toml"
    r = cli(capsys, *(a.format(good=good, spec=spec) for a in args))
    assert r.code == ExitStatus.USAGE
    assert f"{option}: empty path, expected a file path" in r.err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["good.toml"]


def test_a_dangling_link_names_the_missing_directory(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    link = tmp_path / "report.txt"
    link.symlink_to("nowhere/x.txt")
    r = cli(capsys, "check", write(tmp_path, "good.toml", PSIAKI), "-o", link)
    assert r.code == ExitStatus.USAGE
    assert f"directory {tmp_path / 'nowhere'} (where the link points) does not exist" in r.err


def test_check_output_dash_is_standard_output(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    r = cli(capsys, "check", write(tmp_path, "good.toml", PSIAKI), "-o", "-", "-f", "json")
    assert r.code == ExitStatus.OK and r.out.startswith("{")
    assert not (tmp_path / "-").exists()


def test_huge_and_long_values_are_shown_short(tmp_path: Path) -> None:
    from ggstab.errors import ConfigError

    text = (
        f"[spacecraft]\ninertia_kg_m2 = [95.0, 110.0, 20.0]\n[orbit]\naltitude_km = {'9' * 400}\n"
    )
    with pytest.raises(ConfigError) as info:
        load_case(write(tmp_path, "c.toml", text))
    messages = {i.key: i.message for i in info.value.issues}
    assert messages["orbit.altitude_km"] == (
        "expected a number <= 1e30 (km), got 999999999999... (an integer of 400 digits)"
    )
    assert len(str(info.value)) < 400
    long_name = "x\\u001b" * 3000  # TOML escapes: 6000 characters once parsed
    with pytest.raises(ConfigError) as info:
        load_case(
            write(tmp_path, "c.toml", f'[spacecraft]\nname = 5\ninertia_kg_m2 = "{long_name}"\n')
        )
    (issue,) = [i for i in info.value.issues if i.key == "spacecraft.inertia_kg_m2"]
    assert "(a string of 6000 characters)" in issue.message, (
        issue.message and "\x1b" not in issue.message
    )


def test_a_sweep_spec_given_to_check_says_what_it_is(
    capsys: pytest.CaptureFixture[str],
) -> None:
    spec = CONFIGS / "sweeps" / "boom-length.toml"
    r = cli(capsys, "check", spec)
    assert r.code == ExitStatus.USAGE
    assert "this is a sweep spec, not a spacecraft config: run it with ggstab sweep" in r.err


@pytest.mark.parametrize("command", ["check", "simulate", "sweep"])
def test_a_design_spec_given_to_another_command_says_what_it_is(
    capsys: pytest.CaptureFixture[str], command: str
) -> None:
    r = cli(capsys, command, CONFIGS / "designs" / "3u-boom.toml")
    assert r.code == ExitStatus.USAGE
    assert "this is a design spec, not a" in r.err and "run it with ggstab design" in r.err


def test_non_utf8_is_located_by_line_and_column(tmp_path: Path) -> None:
    from ggstab.errors import ConfigError

    path = tmp_path / "c.toml"
    path.write_bytes(b'[spacecraft]\nname = "caf\xe9"\n')
    with pytest.raises(ConfigError, match=r"not UTF-8 text \(at line 2, column 12, byte 24\)"):
        load_case(path)


# tomllib takes time quadratic in the parts of a dotted key: minutes at 1e5 parts.
LONG_KEY = "a" + ".a" * 2000 + " = 1\n"


def test_only_spacecraft_keeps_a_long_dotted_key_without_parsing_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    f = write(tmp_path, "dots.toml", LONG_KEY)

    class NoParse:
        TOMLDecodeError = ValueError

        @staticmethod
        def loads(text: str) -> None:
            raise AssertionError("parsed a key check refuses before parsing")

    monkeypatch.setattr(read, "tomllib", NoParse)
    # kept, so that checking it reports why it is refused
    assert has_spacecraft_table(str(f)) is True


# --- counts ----------------------------------------------------------------------


def _rings(count: int) -> str:
    text = "[spacecraft]\ninertia_kg_m2 = [150.0, 99.0, 102.0]\n[orbit]\naltitude_km = 800.0\n"
    for n in range(count):
        text += (
            f'[[damper]]\nkind = "ring"\nname = "ring-{n}"\naxis = "b{n % 3 + 1}"\n'
            "inertia_kg_m2 = 0.01\ndamping_N_m_s = 0.005\n"
        )
    return text


def test_thousands_of_ring_dampers_are_refused_before_any_work(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    from ggstab.config.schema import MAX_RING_DAMPERS

    assert MAX_RING_DAMPERS == 16
    # 5000 rings (a 385 kB file) ran 135 s and took 1.6 GB: the roots of a 10006-state
    # system. Refused by count, with the file, the key, the count and the limit.
    many = write(tmp_path, "many.toml", _rings(5000))
    message = "damper: expected at most 64 [[damper]] tables (ggstab's limit; a spacecraft"
    [issue] = issues_of(many)
    assert issue.startswith(message) and issue.endswith("got 5000")
    # Rods are cheap, rings are not: at most 16 of the 64 tables may be rings.
    [issue] = issues_of(write(tmp_path, "seventeen.toml", _rings(17)))
    assert issue.startswith('damper: expected at most 16 kind = "ring" dampers')
    assert issue.endswith("got 17")
    load_case(write(tmp_path, "sixteen.toml", _rings(16)))  # the limit itself is allowed
    r = cli(capsys, "check", many, write(tmp_path, "ok.toml", PSIAKI))
    assert r.code == ExitStatus.USAGE and "Traceback" not in r.err
    assert f"{many}: {message}" in r.err.replace("\n", " ")
    assert "STABLE" in r.out  # the batch's other file (Psiaki) is still checked


# --- file names that look like options ------------------------------------------------


def test_names_after_a_double_dash_are_files_in_every_command(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # Tools hand ggstab file names after "--" (pre-commit, the GitHub Action): a name
    # like an option must be read as a file, never act as one.
    monkeypatch.chdir(tmp_path)
    victim = write(tmp_path, "victim.toml", PSIAKI)
    before = victim.read_bytes()
    write(tmp_path, "--output=victim.toml", PSIAKI)
    r = cli(capsys, "check", "-f", "json", "--", "--output=victim.toml")
    assert r.code == ExitStatus.OK, r.err
    assert json.loads(r.out)["results"][0]["source"] == "--output=victim.toml"
    r = cli(capsys, "simulate", "--orbits", "1", "-f", "json", "--", "--output=victim.toml")
    assert r.code == ExitStatus.OK, r.err
    spec = '[sweep]\nbase = "victim.toml"\n[[sweep.parameters]]\n'
    spec += 'path = "spacecraft.inertia_kg_m2[1]"\nvalues = [110.0]\n'
    write(tmp_path, "--summary=victim.toml", spec)
    r = cli(capsys, "sweep", "-q", "-f", "json", "--", "--summary=victim.toml")
    assert r.code == ExitStatus.OK, r.err
    assert victim.read_bytes() == before
    r = cli(capsys, "check", "--", "--traceback")  # not the global flag after "--"
    assert r.code == ExitStatus.USAGE
    assert "--traceback: no such file (a file name: options go before '--')" in r.err


@pytest.mark.parametrize(
    ("text", "kept"),
    [
        ("[Spacecraft]\ninertia_kg_m2 = [1.0, 2.0, 3.0]\n", True),
        ("[SPACECRAFT]\nname = 'x'\n", True),
        ("[spacecarft]\nname = 'x'\n", True),
        ("Spacecraft.name = 'x'\n", True),
        ("[Spacecraft]\nbroken = \n", True),  # not TOML: the line decides, in any case
        ('[project]\nname = "mission"\n', False),
        ('[sweep]\nname = "s"\n[base.spacecraft]\nname = "x"\n', False),
        ("[tool.ruff]\nline-length = 99\n", False),
    ],
)
def test_only_spacecraft_keeps_near_misses_of_the_table(
    tmp_path: Path, text: str, kept: bool
) -> None:
    assert has_spacecraft_table(str(write(tmp_path, "c.toml", text))) is kept
