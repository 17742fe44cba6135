"""Compiled kernels: where their machine code is cached (never in the install), and threads."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import REPO

from ggstab.numerics import compiled

PACKAGE = REPO / "ggstab"


def _cache_files(root: Path) -> list[Path]:
    return [p for p in root.rglob("*") if p.suffix in (".nbi", ".nbc")]


def _simulate(env: dict[str, str], cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "ggstab", "simulate", str(REPO / "configs/psiaki.toml"),
         "--orbits", "1", "--format", "json"],
        env={**env, "PYTHONPATH": str(REPO)},
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )  # fmt: skip


def _environment(**changes: str | None) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "XDG_CACHE_HOME")}
    for key, value in changes.items():
        if value is not None:
            env[key] = value
    return env


@pytest.mark.slow
def test_the_cache_is_in_the_users_cache_folder_not_the_install(tmp_path: Path) -> None:
    before = set(_cache_files(PACKAGE))
    run = _simulate(_environment(XDG_CACHE_HOME=str(tmp_path / "cache")), tmp_path)
    assert run.returncode == 0, run.stderr
    cached = _cache_files(tmp_path / "cache" / "ggstab" / "numba")
    assert any("attitude_rhs" in p.name for p in cached)
    assert set(_cache_files(PACKAGE)) == before  # nothing written into the package
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cache"]  # nor the working dir


KERNEL = """
from ggstab.numerics.compiled import kernel

@kernel
def twice(x):
    return 2.0 * x

assert twice(1.5) == 3.0
"""


def _compile_a_kernel(folder: Path, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    """Compile (and cache, if it can) a small kernel in a module of its own, ``folder``."""
    script = folder / "module_with_a_kernel.py"
    script.write_text(KERNEL, encoding="utf-8")
    return subprocess.run(
        [sys.executable, "-W", "error", str(script)],
        env={**env, "PYTHONPATH": str(REPO), "PYTHONDONTWRITEBYTECODE": "1"},
        cwd=folder,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )


def test_a_kernel_is_cached_in_the_cache_folder_only(tmp_path: Path) -> None:
    code = tmp_path / "code"
    code.mkdir()
    run = _compile_a_kernel(code, _environment(XDG_CACHE_HOME=str(tmp_path / "cache")))
    assert run.returncode == 0, run.stderr
    assert any("twice" in p.name for p in _cache_files(tmp_path / "cache" / "ggstab" / "numba"))
    assert _cache_files(code) == []  # not beside the module (numba's own default)


def test_an_unwritable_cache_folder_compiles_without_caching(tmp_path: Path) -> None:
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("a file where the cache folder would go\n")
    code = tmp_path / "code"
    code.mkdir()
    run = _compile_a_kernel(code, _environment(XDG_CACHE_HOME=str(blocker)))
    assert run.returncode == 0, run.stderr  # and no warning (-W error)
    assert _cache_files(tmp_path) == []
    assert sorted(p.name for p in code.iterdir()) == ["module_with_a_kernel.py"]


def test_numba_cache_dir_is_honoured(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "numba"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert compiled._base_folder() == tmp_path / "numba"
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    assert compiled._base_folder() == tmp_path / "xdg" / "ggstab" / "numba"
    monkeypatch.setenv("XDG_CACHE_HOME", "relative/path")  # not absolute: ignored (XDG spec)
    assert compiled._base_folder() == Path.home() / ".cache" / "ggstab" / "numba"


def test_the_folder_changes_with_the_kernels_source(tmp_path: Path) -> None:
    """Numba keys a cached function by its own file only: a kernel's file enters the name."""
    source = tmp_path / "kernel.py"
    source.write_text("x = 1\n")
    first = compiled._folder((str(source),))
    source.write_text("x = 2\n")
    compiled._folder.cache_clear()
    second = compiled._folder((str(source),))
    assert first is not None and second is not None and first != second
    assert compiled._folder(()) not in (first, second)
    assert compiled._folder((str(tmp_path / "missing.py"),)) is None  # not cached


def test_threads(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("GGSTAB_THREADS", "3")
    assert compiled.threads() == 3
    cores = len(os.sched_getaffinity(0))
    monkeypatch.setenv("GGSTAB_THREADS", "100000")  # a typo: not a thread per case
    assert compiled.threads() == compiled.MAX_THREADS_PER_CORE * cores
    for value in ("0", "-2", "many", "", "9" * 5000, "²"):
        monkeypatch.setenv("GGSTAB_THREADS", value)
        assert compiled.threads() == cores


def test_the_cache_is_saved_and_loaded_under_a_lock() -> None:
    """Numba's save reads, extends and rewrites the index: whole, under one lock per folder."""
    from ggstab.core.motion.kernel import attitude_rhs

    cache_file = getattr(attitude_rhs._cache, "_cache_file", None)
    if cache_file is None:
        pytest.skip("no writable cache folder here: nothing is cached")
    for name in ("save", "load"):
        assert getattr(getattr(cache_file, name), "__wrapped__", None) is not None, name
