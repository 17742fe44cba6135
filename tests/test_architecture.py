"""Layering and start-up cost: the import contracts hold, the light paths stay light."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from helpers import REPO

PACKAGE = REPO / "ggstab"


def test_import_contracts_are_kept() -> None:
    """The layers and core-purity contracts of pyproject.toml, checked by import-linter."""
    done = subprocess.run(
        [Path(sys.executable).with_name("lint-imports"), "--no-cache"],
        capture_output=True,
        text=True,
        check=False,
        cwd=PACKAGE.parent,
    )
    assert done.returncode == os.EX_OK, done.stdout + done.stderr
    assert "0 broken" in done.stdout


# ggstab.config.load is the validation of configs; its small readers (config.read) are not heavy.
HEAVY = ("numpy", "pydantic", "matplotlib", "scipy", "ggstab.config.load", "ggstab.sweep")


def loaded_after(code: str) -> set[str]:
    """Return which of :data:`HEAVY` a fresh interpreter has imported after ``code``."""
    probe = (
        f"import sys\n{code}\n"
        f"print('LOADED', *sorted(m for m in {HEAVY!r} if m in sys.modules), file=sys.stderr)"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe],
        capture_output=True,
        text=True,
        check=False,
        cwd=PACKAGE.parent,
    )
    last = done.stderr.splitlines()[-1].split()
    assert last[0] == "LOADED", done.stderr
    return set(last[1:])


RUN = "from ggstab.cli import run\n"


def test_version_and_help_import_neither_numpy_nor_pydantic() -> None:
    for args in (["--version"], ["--help"]):
        assert loaded_after(RUN + f"run({args!r})") == set(), args
    # A command's help: Typer itself coerces option defaults with pydantic, but no
    # physics, validation model or plotting is imported.
    for command in ("check", "map", "sweep"):
        assert loaded_after(RUN + f"run([{command!r}, '--help'])") <= {"pydantic"}, command


def test_one_file_check_does_not_load_matplotlib_or_scipy() -> None:
    expected = {"numpy", "pydantic", "ggstab.config.load"}
    assert loaded_after(RUN + "run(['check', 'configs/psiaki.toml'])") == expected
    assert loaded_after(RUN + "run(['check', 'configs/psiaki.toml', '-f', 'json'])") == expected


def test_default_map_does_not_load_configs_sweeps_or_scipy() -> None:
    out = "os.path.join(tempfile.mkdtemp(), 'm.png')"
    code = RUN + f"import tempfile, os\nrun(['map', '-q', '-o', {out}])"
    # pydantic comes with Typer's own option coercion.
    assert loaded_after(code) == {"numpy", "matplotlib", "pydantic"}


def test_public_api_is_light() -> None:
    assert loaded_after("import ggstab") == set()
    assert loaded_after("import ggstab; ggstab.classify(k_R=0.5, k_Y=0.7)") == {"numpy"}
