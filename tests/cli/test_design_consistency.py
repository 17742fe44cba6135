"""check and simulate refuse a config whose [design] contradicts its numbers as written.

The sweep and design loaders refuse such a config (tests/sweep/test_derived.py); the
commands that read the numbers as written refuse it too, so no command runs a design its
own [design] table says is another.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from helpers import REPO, cli, write

from ggstab.api import load
from ggstab.errors import ConfigError
from ggstab.exitcodes import ExitStatus

SHIPPED = (REPO / "configs" / "cubesat-3u-shortfall.toml").read_text(encoding="utf-8")


def contradicted(tmp_path: Path) -> Path:
    """The shipped shortfall design with its boom written 1.9 m while length gives 2 m."""
    text = SHIPPED.replace("length_m = 2.0", "length_m = 1.9", 1)
    assert text != SHIPPED
    return write(tmp_path, "contradicted.toml", text)


@pytest.mark.parametrize("command", [["check"], ["simulate", "--orbits", "1"]])
def test_a_contradicted_design_is_refused_beside_a_good_file(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, command: list[str]
) -> None:
    bad = contradicted(tmp_path)
    good = REPO / "configs" / "cubesat-3u-shortfall.toml"
    r = cli(capsys, *command, bad, good)
    assert r.code == ExitStatus.USAGE
    assert "spacecraft.components.boom.length_m is 1.9 as written" in r.err
    assert "write 2 there" in r.err
    assert "Traceback" not in r.err
    assert "3U with a 2 m boom, as a design" in r.out  # the good file is still reported


def test_the_shipped_design_checks_as_written(capsys: pytest.CaptureFixture[str]) -> None:
    r = cli(capsys, "check", REPO / "configs" / "cubesat-3u-shortfall.toml", "--brief")
    assert r.code == ExitStatus.OK, r.err


def test_the_library_load_refuses_it_too(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="write 2 there"):
        load(contradicted(tmp_path))
