"""Every command's --help shows its text as written and says what ggstab does.

Typer renders help with Rich markup: an unescaped ``[simulation]`` or ``ggstab[dask]``
was a style tag and vanished, and a "[default: ...]" written in the text left
"Cells per axis ." behind. The help is rendered as a user sees it (a subprocess, a
terminal wide enough that no text wraps) and compared with the text in the source.
"""

from __future__ import annotations

import inspect
import os
import re
import subprocess
import sys

import pytest
import typer

from ggstab.cli import app

COMMANDS = ["", "check", "map", "sweep", "simulate", "design"]

# One worker renders the help once (five subprocesses) for the whole module.
pytestmark = pytest.mark.xdist_group("help")


def _rendered(command: str) -> str:
    env = {**os.environ, "COLUMNS": "2000", "TERMINAL_WIDTH": "2000", "NO_COLOR": "1"}
    args = [sys.executable, "-m", "ggstab", *([command] if command else []), "--help"]
    done = subprocess.run(args, capture_output=True, text=True, check=True, env=env, timeout=120)
    return done.stdout


def _flat(text: str) -> str:
    """Text without box drawing, with runs of white space as one space."""
    return " ".join(re.sub(r"[│╭╮╰╯─]", " ", text).split())


def _written(text: str) -> str:
    """What the source asks to be shown: Rich's escapes undone, indentation removed."""
    return _flat(inspect.cleandoc(text).replace("\\[", "["))


def _helps(command: str) -> list[str]:
    group = typer.main.get_command(app)
    cmd = group.commands[command] if command else group  # type: ignore[attr-defined]
    texts = [cmd.help or ""]
    texts += [getattr(p, "help", None) or "" for p in cmd.params]
    return [t for t in texts if t]


@pytest.fixture(scope="module")
def rendered() -> dict[str, str]:
    return {command: _rendered(command) for command in COMMANDS}


@pytest.mark.parametrize("command", COMMANDS)
def test_help_shows_the_text_as_written(command: str, rendered: dict[str, str]) -> None:
    shown = _flat(rendered[command])
    for text in _helps(command):
        assert _written(text) in shown, (command, text)
    # Bracketed words survive (the markup would have eaten them).
    for text in _helps(command):
        for word in re.findall(r"\[[^\]]+\]", _written(text)):
            assert word in shown, (command, word)


@pytest.mark.parametrize("command", COMMANDS)
def test_no_option_help_ends_in_a_dangling_full_stop(
    command: str, rendered: dict[str, str]
) -> None:
    for line in rendered[command].splitlines():
        assert not re.search(r"\s\.(\s|│|$)", line), (command, line)


def test_help_claims_no_limits_that_are_gone(rendered: dict[str, str]) -> None:
    # Eccentric orbits, pitch wheels and ring dampers are analysed: the help must not
    # say "rigid" or "circular orbits only".
    for command, text in rendered.items():
        lowered = _flat(text).lower()
        assert "circular orbits only" not in lowered, command
        assert "rigid" not in lowered, command
        assert "in circular orbits." not in lowered, command
    top = _flat(rendered[""])
    assert "circular and eccentric orbits, wheels, dampers" in top


@pytest.mark.parametrize(
    "args",
    [
        ["--help"],
        ["--help", "map"],
        ["-h", "check"],
        ["check", "--help"],
        ["simulate", "--orbits", "x", "configs/psiaki.toml"],
        ["chek", "configs/psiaki.toml"],
        ["--bogus", "check"],
        ["--version", "check"],
        [],
    ],
)
def test_the_app_run_builds_says_what_the_whole_app_says(
    args: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    """run() registers only the command named: help, usage errors and exit codes are alike."""
    from ggstab import cli

    built = cli.make_app
    whole = cli.run(args), capsys.readouterr()
    try:
        cli.make_app = lambda commands=(): built()  # type: ignore[assignment,misc]
        assert (cli.run(args), capsys.readouterr()) == whole
    finally:
        cli.make_app = built  # type: ignore[misc]
