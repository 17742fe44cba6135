"""The benchmarks page shows recordings each benchmark script made of its own output."""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path
from types import ModuleType

import pytest
from helpers import REPO

BENCHMARKS = REPO / "benchmarks"
SCRIPTS = sorted(BENCHMARKS.glob("bench_*.py"))


def _recording_module() -> ModuleType:
    spec = importlib.util.spec_from_file_location("recording", BENCHMARKS / "recording.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["recording"] = module
    spec.loader.exec_module(module)
    return module


recording = _recording_module()

HEADER_LINES = [
    re.escape(recording.HEADER),
    r"script: (?P<script>bench_\w+\.py)",
    r"script sha256: (?P<sha>[0-9a-f]{64})",
    r"arguments: (\(defaults\)|.+ \(not the defaults\))",
    r"date: \d{4}-\d\d-\d\d \d\d:\d\d UTC",
    r"machine: .+, \d+ CPUs available, .+",
    r"software: Python .+, numpy .+, ggstab .+",
    r"load average \(1, 5, 15 min\): .+ before, .+ after",
    r"wall time: \d+ s",
]


def _check(text: str, script: Path) -> None:
    lines = text.splitlines()
    assert len(lines) > len(HEADER_LINES)
    fields: dict[str, str] = {}
    for pattern, line in zip(HEADER_LINES, lines, strict=False):
        m = re.fullmatch(pattern, line)
        assert m is not None, (pattern, line)
        fields.update({k: v for k, v in m.groupdict().items() if v})
    assert fields["script"] == script.name
    assert fields["sha"] == recording.digest(script), (
        f"{script.name} changed since it was recorded: run python benchmarks/{script.name} "
        "--record"
    )
    assert lines[len(HEADER_LINES)] == ""
    assert any(line.strip() for line in lines[len(HEADER_LINES) + 1 :]), "nothing recorded"


def test_the_scripts_are_found() -> None:
    assert len(SCRIPTS) >= 7


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.name)
def test_every_script_records_through_the_helper(script: Path) -> None:
    assert "recording.run(main, __file__)" in script.read_text(encoding="utf-8")


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.name)
def test_every_script_has_a_recording_by_its_current_version(script: Path) -> None:
    path = recording.recording_path(script)
    assert path.is_file(), f"no recording: run python benchmarks/{script.name} --record"
    _check(path.read_text(encoding="utf-8"), script)


def test_the_helper_records_what_the_script_prints(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "bench_fake.py"
    script.write_text("print('x')\n", encoding="utf-8")
    monkeypatch.setattr(recording, "RECORDINGS", tmp_path / "out")
    monkeypatch.setattr(recording, "ROOT", tmp_path)

    monkeypatch.setattr(sys, "argv", [str(script), "--small"])
    recording.run(lambda: print("figure 1.0 s"), str(script))
    assert not (tmp_path / "out").exists()  # without --record: only printed

    monkeypatch.setattr(sys, "argv", [str(script), "--record", "--small"])
    recording.run(lambda: print("figure 1.0 s\n  second line"), str(script))
    text = (tmp_path / "out" / "bench_fake.txt").read_text(encoding="utf-8")
    _check(text, script)
    assert "arguments: --small (not the defaults)\n" in text
    assert text.endswith("\n\nfigure 1.0 s\n  second line\n")
    assert capsys.readouterr().out.count("figure 1.0 s") == 2  # still printed
    assert sys.argv == [str(script), "--small"]  # the script's parser never sees --record

    script.write_text("print('y')\n", encoding="utf-8")  # the script changes
    with pytest.raises(AssertionError, match="changed since it was recorded"):
        _check(text, script)
