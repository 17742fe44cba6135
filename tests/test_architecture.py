"""Layering and start-up cost: the core stays pure numpy, the check path stays light."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "ggstab"
FORBIDDEN_IN_CORE = {"typer", "rich", "matplotlib", "pydantic", "scipy"}
FORBIDDEN_IN_CORE |= {"ggstab.cli", "ggstab.config", "ggstab.output", "ggstab.plot"}


def imported_modules(path: Path) -> set[str]:
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


@pytest.mark.parametrize("path", sorted((PACKAGE / "core").glob("*.py")), ids=lambda p: p.name)
def test_core_imports_only_numpy_and_stdlib(path: Path) -> None:
    """Mirrors the import-linter contract in pyproject.toml, so plain pytest enforces it too."""
    bad = {
        m
        for m in imported_modules(path)
        if any(m == f or m.startswith(f + ".") for f in FORBIDDEN_IN_CORE)
    }
    assert not bad, f"{path.name} imports {sorted(bad)}"


def loaded_after(code: str) -> set[str]:
    probe = (
        f"import sys\n{code}\n"
        "print('LOADED', *sorted(m for m in ('matplotlib', 'scipy') if m in sys.modules),\n"
        "      file=sys.stderr)"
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


def test_help_and_one_file_check_do_not_load_matplotlib_or_scipy() -> None:
    run = "from ggstab.cli import run\n"
    assert loaded_after(run + "run(['--help'])") == set()
    assert loaded_after(run + "run(['check', 'configs/psiaki.toml'])") == set()
    assert loaded_after(run + "run(['check', 'configs/psiaki.toml', '-f', 'json'])") == set()


def test_public_api_is_light() -> None:
    assert loaded_after("import ggstab; ggstab.classify(k_R=0.5, k_Y=0.7)") == set()
