"""check --format github on hostile keys: each annotation on its key's line, none forged."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from helpers import cli, write

from ggstab.config.locate import key_lines
from ggstab.errors import ConfigIssue
from ggstab.exitcodes import ExitStatus

# Quoted keys: one holding a dot, one holding brackets, one a newline and a command.
HOSTILE_KEYS = (
    "[spacecraft]\n"
    "inertia_kg_m2 = [100.0, 90.0, 50.0]\n"
    '"a.b" = 1\n'
    '"x\\n::error::forged%0A,y" = 2\n'
    '"[0]" = 3\n'
)


def test_quoted_key_with_dots_or_brackets_is_on_its_own_line() -> None:
    lines = key_lines(HOSTILE_KEYS)
    assert lines.issue_position(ConfigIssue("spacecraft.a.b", "unknown key")) == (3, None)
    assert lines.issue_position(ConfigIssue("spacecraft.[0]", "unknown key")) == (5, None)
    key = "spacecraft.x\n::error::forged%0A,y"
    assert lines.issue_position(ConfigIssue(key, "unknown key")) == (4, None)


def test_annotations_of_hostile_keys(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    f = write(tmp_path, "k.toml", HOSTILE_KEYS)
    r = cli(capsys, "check", "-f", "github", f)
    assert r.code == ExitStatus.USAGE
    found = re.findall(r"^::error file=[^,]*,line=(\d+),", r.out, flags=re.M)
    assert found == ["3", "4", "5"]
    assert len(r.out.splitlines()) == 3


@pytest.mark.parametrize("fmt", ["github", "table", "json"])
def test_a_key_cannot_forge_a_workflow_command_on_stderr(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, fmt: str
) -> None:
    # The runner reads workflow commands on stderr too: a key's newline must not start one.
    f = write(tmp_path, "k.toml", HOSTILE_KEYS)
    r = cli(capsys, "check", "-f", fmt, f)
    assert r.code == ExitStatus.USAGE
    assert not any(line.startswith("::") for line in r.err.splitlines()), r.err
    assert "x\\n::error::forged" in r.err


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


@pytest.mark.parametrize("command", ["simulate", "map", "sweep"])
def test_no_command_lets_a_key_forge_a_workflow_command_on_stderr(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, command: str
) -> None:
    config = tmp_path / "hk.toml"
    config.write_text(
        '[spacecraft]\ninertia_kg_m2 = [100.0, 90.0, 50.0]\n"x\\n::error::forged" = 2\n',
        encoding="utf-8",
    )
    if command == "simulate":
        args: list[str | Path] = ["simulate", config]
    elif command == "map":
        args = ["map", "-o", tmp_path / "m.png", "-s", config]
    else:
        spec = tmp_path / "s.toml"
        spec.write_text(
            '[sweep]\nbase = "hk.toml"\n[[sweep.parameters]]\n'
            'path = "spacecraft.inertia_kg_m2[0]"\nvalues = [100.0]\n',
            encoding="utf-8",
        )
        args = ["sweep", spec]
    r = cli(capsys, *args)
    assert r.code == ExitStatus.USAGE
    assert not any(line.lstrip().startswith("::") for line in r.err.splitlines()), r.err
    assert "forged" in r.err  # shown, escaped, not dropped
