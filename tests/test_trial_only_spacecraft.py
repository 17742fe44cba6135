"""Hostile files given to the CI paths (--only-spacecraft, --format github): bounded work."""

from __future__ import annotations

from pathlib import Path

import pytest
from helpers import write

from ggstab.config import read
from ggstab.config.locate import key_lines
from ggstab.config.read import MAX_NESTING, has_spacecraft_table

# tomllib takes time quadratic in the parts of a dotted key: minutes at 1e5 parts.
LONG_KEY = "a" + ".a" * 2000 + " = 1\n"


def test_only_spacecraft_does_not_parse_a_key_check_refuses(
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


def test_key_lines_do_not_build_a_path_per_part_of_a_long_key() -> None:
    # A path per prefix of a key of n parts is n^2/2 entries: memory and minutes at 3e5.
    lines = key_lines("[spacecraft]\n" + LONG_KEY)
    assert max((len(p) for p in lines.lines), default=0) <= MAX_NESTING + 1
    lines = key_lines("[" + LONG_KEY.split(" ")[0] + "]\nx = 1\n")
    assert max((len(p) for p in lines.lines), default=0) <= MAX_NESTING + 1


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
