"""The tests mirror the package: a folder per (sub)package, files named after concepts.

A test module sits in the folder of the module it mainly exercises (``tests/core/rigid/``
for ``ggstab/core/rigid/``); authorities are named ``test_against_<authority>.py``. A
test is named after what it checks, never after the trial or review that found a bug.
The one folder that mirrors no package is ``tests/docs/``: it tests the documentation
(``docs/``, whose folder it mirrors, and the README and CONTRIBUTING pages).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from helpers import REPO, TESTS

PACKAGE = REPO / "ggstab"
#: Folders of test data, not of test modules.
DATA = {"golden"}
#: Folders testing a folder of the repository that is not a package (the docs site).
NOT_PACKAGES = {"docs"}


def _test_folders() -> list[Path]:
    found = []
    for path in sorted(TESTS.rglob("*")):
        parts = path.relative_to(TESTS).parts
        hidden = any(part.startswith((".", "__")) for part in parts)  # caches
        if path.is_dir() and parts[0] not in DATA and not hidden:
            found.append(path)
    return found


def test_the_test_tree_is_found() -> None:
    # Guards the checks below against passing on an empty list.
    assert {"core", "config", "sweep"} <= {p.name for p in _test_folders()}


@pytest.mark.parametrize("folder", _test_folders(), ids=lambda p: str(p.relative_to(TESTS)))
def test_every_test_folder_is_a_package_of_ggstab(folder: Path) -> None:
    relative = folder.relative_to(TESTS)
    if relative.parts[0] in NOT_PACKAGES:
        assert (REPO / relative).is_dir(), f"{folder} mirrors no folder {REPO / relative}"
        return
    mirrored = PACKAGE / relative
    assert (mirrored / "__init__.py").is_file(), f"{folder} mirrors no package {mirrored}"


@pytest.mark.parametrize("folder", _test_folders(), ids=lambda p: str(p.relative_to(TESTS)))
def test_every_test_folder_is_a_package_of_tests(folder: Path) -> None:
    # pytest's default import mode names a test module by its package path, so two
    # folders can each hold test_wheel_damper.py only if every folder is a package.
    assert (folder / "__init__.py").is_file()


def test_data_folders_hold_no_tests() -> None:
    for name in DATA:
        assert not list((TESTS / name).rglob("*.py")), name


def test_test_names_say_what_they_check_not_what_found_a_bug() -> None:
    modules = list(TESTS.rglob("test_*.py"))
    assert TESTS / "test_layout.py" in modules  # the glob looks where the tests are
    assert [m for m in modules if "trial" in m.stem] == []
    named = [
        f"{m.relative_to(TESTS)}: {line.strip()}"
        for m in modules
        for line in m.read_text(encoding="utf-8").splitlines()
        if re.match(r"\s*def test_\w*trial", line)
    ]
    assert named == []
