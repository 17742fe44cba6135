"""The TOML locator: key path -> line, for annotations on the responsible line."""

from __future__ import annotations

import os
import re
import tomllib
from pathlib import Path

import pytest
from helpers import HOSTILE_KEYS, cli, write
from hypothesis import given
from hypothesis import strategies as st

from ggstab.config.locate import KeyLines, key_lines, locate_file, parse_key
from ggstab.config.read import MAX_NESTING, has_spacecraft_table
from ggstab.errors import ConfigIssue
from ggstab.exitcodes import ExitStatus

COMPONENTS = """\
# a bus and a boom
[spacecraft]
name = "two parts"

[[spacecraft.components]]
name = "bus"
shape = "box"
mass_kg = 20.0
size_m = [1.2, 1.0, 0.8]

[[spacecraft.components]]
name = "boom"
shape = "rod"
mass_kg = 1.0
length_m = 1.0
position_m = [
  0.0,
  0.0,
  0.9,
]
"""

TENSOR = """\
[spacecraft]
inertia_tensor_kg_m2 = [
    [ 96.2,  -3.1,   4.4],
    [ -3.1, 109.5,   1.2],
    [  4.4,   1.2,  21.7],
]
[orbit]
altitude_km = 550.0
"""


def test_inertia_table_and_orbit() -> None:
    kl = key_lines('[spacecraft]\nname = "a"\ninertia_kg_m2 = [95.0, 110.0, 20.0]\n[orbit]\n')
    assert kl.line(("spacecraft",)) == 1
    assert kl.line(("spacecraft", "inertia_kg_m2")) == 3
    assert kl.line(("spacecraft", "inertia_kg_m2", 2)) == 3  # entries on the key's line
    assert kl.line(("orbit",)) == 4
    assert kl.line(("orbit", "altitude_km")) == 4  # absent key: its table's line
    assert kl.line(("wheel",)) is None


def test_tensor_rows_and_entries() -> None:
    kl = key_lines(TENSOR)
    assert kl.line(("spacecraft", "inertia_tensor_kg_m2")) == 2
    assert [kl.line(("spacecraft", "inertia_tensor_kg_m2", i)) for i in range(3)] == [3, 4, 5]
    assert kl.line(("spacecraft", "inertia_tensor_kg_m2", 2, 1)) == 5
    assert kl.line(("orbit", "altitude_km")) == 8


def test_components_array_of_tables() -> None:
    kl = key_lines(COMPONENTS)
    assert kl.line(("spacecraft", "components", 0)) == 5
    assert kl.line(("spacecraft", "components", 1)) == 11
    assert kl.line(("spacecraft", "components", 0, "size_m", 1)) == 9
    assert kl.line(("spacecraft", "components", 1, "mass_kg")) == 14
    assert kl.line(("spacecraft", "components", 1, "position_m", 2)) == 19
    # an issue key as messages write it
    assert kl.line(parse_key("spacecraft.components[1].length_m")) == 15


def test_inline_components_dotted_and_quoted_keys() -> None:
    text = (
        "[spacecraft]\n"
        'components = [\n  { shape = "point", mass_kg = 1.0 },\n'
        '  { shape = "rod", "mass_kg" = 2.0, length_m = 1.0 },\n]\n'
        "orbit.altitude_km = 500.0\n"
        "'odd key' = \"a [bracket] # not a comment\"\n"
        'notes = """\nmulti\n[not.a.table]\n"""\n'
        "[[damper]]\nkind = 'ring'\n[[damper]]\nkind = 'ring'\naxis = \"b3\"\n"
    )
    assert tomllib.loads(text)  # the fixture is valid TOML
    kl = key_lines(text)
    assert kl.line(("spacecraft", "components", 0)) == 3
    assert kl.line(("spacecraft", "components", 1, "mass_kg")) == 4
    assert kl.line(("spacecraft", "orbit", "altitude_km")) == 6
    assert kl.line(("spacecraft", "odd key")) == 7
    assert ("not", "a", "table") not in kl.lines  # inside a string
    assert kl.line(("damper", 1, "axis")) == 16
    assert kl.line(("damper", 0)) == 12


def test_subtable_of_the_last_array_entry() -> None:
    kl = key_lines("[[a]]\nx = 1\n[[a]]\n[a.b]\ny = 2\n")
    assert kl.line(("a", 1, "b", "y")) == 5
    assert kl.line(("a", 0, "x")) == 2


def test_issue_positions() -> None:
    kl = key_lines(COMPONENTS)
    assert kl.issue_position(ConfigIssue("spacecraft.components[0].mass_kg", "bad")) == (8, None)
    syntax = ConfigIssue("", "invalid TOML: Expected '=' after a key (at line 4, column 7)")
    assert KeyLines().issue_position(syntax) == (4, 7)
    assert KeyLines().issue_position(ConfigIssue("", "line 9: nested too deep")) == (9, None)
    assert KeyLines().issue_position(ConfigIssue("", "no such file")) == (None, None)


def test_parse_key() -> None:
    assert parse_key("damper[0].axis") == ("damper", 0, "axis")
    assert parse_key("") == ()


def test_locate_file_reads_only_regular_files(tmp_path: Path) -> None:
    f = write(tmp_path, "a.toml", COMPONENTS)
    assert locate_file(str(f)).line(("spacecraft", "components", 1)) == 11
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    assert locate_file(str(fifo)) == KeyLines()  # no second read, no wait for a writer
    assert locate_file(str(tmp_path / "missing.toml")) == KeyLines()
    assert locate_file(str(tmp_path)) == KeyLines()


@given(st.text(alphabet=st.sampled_from(list("[]{}=,.\"'#\n ab1\\")), max_size=200))
def test_never_raises_on_any_text(text: str) -> None:
    kl = key_lines(text)
    assert all(line >= 1 for line in kl.lines.values())


def test_deep_nesting_is_cut_short() -> None:
    kl = key_lines("x = " + "[" * 5000 + "]" * 5000 + "\n")
    assert kl.line(("x",)) == 1


def _annotations(out: str) -> list[tuple[str, dict[str, str], str]]:
    found = []
    for line in out.splitlines():
        assert line.startswith("::"), line
        head, _, message = line[2:].partition("::")
        level, _, props = head.partition(" ")
        found.append((level, dict(p.split("=", 1) for p in props.split(",") if p), message))
    return found


def test_annotation_lines_of_config_errors(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    bad_component = write(
        tmp_path, "parts.toml", COMPONENTS.replace("mass_kg = 1.0", "mass_kg = -1.0")
    )
    bad_tensor = write(tmp_path, "tensor.toml", TENSOR.replace("109.5", '"109.5"'))
    syntax = write(tmp_path, "syntax.toml", '[spacecraft]\nname = "x"\ninertia_kg_m2 = [1, 2\n')
    value = write(tmp_path, "value.toml", "[spacecraft]\n\nname = \n")
    unknown = write(
        tmp_path, "unknown.toml", "[spacecraft]\ninertia_kg_m2 = [3.0, 4.0, 5.0]\n\nmas = 1\n"
    )
    r = cli(capsys, "check", "-f", "github", bad_component, bad_tensor, syntax, value, unknown)
    assert r.code == ExitStatus.USAGE
    found = {(a[1]["file"], a[1].get("line")) for a in _annotations(r.out) if a[0] == "error"}
    assert (str(bad_component), "14") in found  # mass_kg of the second component
    assert (str(bad_tensor), "4") in found  # the tensor row holding the string
    assert (str(syntax), "3") in found  # an unclosed array: "at end of document"
    assert (str(value), "3") in found  # tomllib's position of the missing value
    assert "col=8" in r.out
    assert (str(unknown), "4") in found  # the unknown key


def test_annotation_lines_of_verdicts(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    parts = write(tmp_path, "parts.toml", COMPONENTS.replace("length_m = 1.0", "length_m = 0.01"))
    tensor = write(tmp_path, "tensor.toml", TENSOR.replace("21.7", "150.0"))
    table = write(
        tmp_path, "table.toml", "# pitch\n\n[spacecraft]\ninertia_kg_m2 = [40.0, 82.0, 70.0]\n"
    )
    r = cli(capsys, "check", "-f", "github", parts, tensor, table)
    assert r.code == ExitStatus.UNSTABLE
    lines = {a[1]["file"]: a[1].get("line") for a in _annotations(r.out)}
    assert lines == {str(parts): "5", str(tensor): "2", str(table): "4"}


def test_has_spacecraft_table(tmp_path: Path) -> None:
    assert has_spacecraft_table(str(write(tmp_path, "a.toml", COMPONENTS)))
    assert not has_spacecraft_table(str(write(tmp_path, "p.toml", '[project]\nname = "x"\n')))
    # broken TOML that is a config: kept, so that checking it reports the problem
    assert has_spacecraft_table(str(write(tmp_path, "b.toml", "[spacecraft]\nname = \n")))
    assert not has_spacecraft_table(str(write(tmp_path, "c.toml", 'x = "[spacecraft]\n')))
    assert has_spacecraft_table(str(tmp_path / "missing.toml"))  # reported as missing


def test_quoted_key_with_dots_or_brackets_is_on_its_own_line() -> None:
    lines = key_lines(HOSTILE_KEYS)
    assert lines.issue_position(ConfigIssue("spacecraft.a.b", "unknown key")) == (3, None)
    assert lines.issue_position(ConfigIssue("spacecraft.[0]", "unknown key")) == (5, None)
    key = "spacecraft.x\n::error::forged%0A,y"
    assert lines.issue_position(ConfigIssue(key, "unknown key")) == (4, None)


def test_quoted_keys_are_annotated_on_their_own_lines(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    f = write(tmp_path, "k.toml", HOSTILE_KEYS)
    r = cli(capsys, "check", "-f", "github", f)
    assert r.code == ExitStatus.USAGE
    found = re.findall(r"^::error file=[^,]*,line=(\d+),", r.out, flags=re.M)
    assert found == ["3", "4", "5"]
    assert len(r.out.splitlines()) == 3


def test_a_sweep_base_above_the_spec_is_annotated_at_its_repository_path(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # As the shipped configs/sweeps/*.toml name "../x.toml": the diff has no ".." parts.
    (tmp_path / "configs" / "sweeps").mkdir(parents=True)
    write(tmp_path, "configs/bad.toml", "[spacecraft]\ninertia_kg_m2 = [\n  150.0,\n  -99.0,\n]\n")
    spec = (
        '[sweep]\nname = "s"\nbase = "../bad.toml"\n[[sweep.parameters]]\n'
        'path = "spacecraft.inertia_kg_m2[0]"\nvalues = [1.0]\n'
    )
    write(tmp_path, "configs/sweeps/s.toml", spec)
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("GITHUB_WORKSPACE", raising=False)
    r = cli(capsys, "sweep", "configs/sweeps/s.toml", "-f", "github")
    assert r.code == ExitStatus.USAGE
    assert "::error file=configs/bad.toml,line=4," in r.out
    # run from a working directory below the workspace: still the repository's path
    monkeypatch.setenv("GITHUB_WORKSPACE", str(tmp_path))
    monkeypatch.chdir(tmp_path / "configs")
    r = cli(capsys, "sweep", "sweeps/s.toml", "-f", "github")
    assert "::error file=configs/bad.toml,line=4," in r.out


@pytest.mark.parametrize(
    "name", ['"""a"""""', '"""a""""', "'''it's ''''", "'''x'''''"], ids=["b2", "b1", "l1", "l2"]
)
def test_a_multiline_string_ending_in_quotes_does_not_hide_the_keys_after_it(name: str) -> None:
    # TOML lets one or two quotes sit before the closing delimiter.
    lines = key_lines(f"[spacecraft]\nname = {name}\ninertia_kg_m2 = [100.0, 90.0, 50.0]\n")
    assert lines.line(("spacecraft", "inertia_kg_m2")) == 3


# tomllib takes time quadratic in the parts of a dotted key: minutes at 1e5 parts.
LONG_KEY = "a" + ".a" * 2000 + " = 1\n"


def test_key_lines_do_not_build_a_path_per_part_of_a_long_key() -> None:
    # A path per prefix of a key of n parts is n^2/2 entries: memory and minutes at 3e5.
    lines = key_lines("[spacecraft]\n" + LONG_KEY)
    assert max((len(p) for p in lines.lines), default=0) <= MAX_NESTING + 1
    lines = key_lines("[" + LONG_KEY.split(" ")[0] + "]\nx = 1\n")
    assert max((len(p) for p in lines.lines), default=0) <= MAX_NESTING + 1
