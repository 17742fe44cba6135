"""--format github, the job summary and --min-margin, for check and sweep."""

from __future__ import annotations

import csv
import io
import json
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from helpers import HOSTILE_KEYS, PITCH_UNSTABLE, PSIAKI, REPO, ROD_BASE, cli, write

from ggstab.errors import OutputError
from ggstab.exitcodes import ExitStatus
from ggstab.output.ci.github import (
    append_step_summary,
    command,
    escape_data,
    escape_property,
    workspace_path,
)

CONFIGS = REPO / "configs"


def parse(out: str) -> list[tuple[str, dict[str, str], str]]:
    """Split workflow commands into (level, properties, message), as the runner does."""
    found = []
    for line in out.splitlines():
        assert line.startswith("::"), line
        head, _, message = line[2:].partition("::")
        level, _, props = head.partition(" ")
        found.append((level, dict(p.split("=", 1) for p in props.split(",") if p), message))
    return found


def unescape(text: str) -> str:
    for code, char in (("%0D", "\r"), ("%0A", "\n"), ("%3A", ":"), ("%2C", ","), ("%25", "%")):
        text = text.replace(code, char)
    return text


def test_escaping_of_data_and_properties() -> None:
    assert escape_data("a%b\r\nc: d, e") == "a%25b%0D%0Ac: d, e"
    assert escape_property("a%b\r\nc: d, e") == "a%25b%0D%0Ac%3A d%2C e"
    # %25 first: a literal "%0A" in the text stays literal
    assert escape_data("%0A") == "%250A"
    line = command("error", "50%\nnext", file="we:ird,dir/a%.toml", line=3, title="t: x, y")
    assert line == ("::error file=we%3Aird%2Cdir/a%25.toml,line=3,title=t%3A x%2C y::50%25%0Anext")
    assert "\n" not in line and "\r" not in line


def test_user_text_cannot_break_out_of_a_command(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    name = "evil\r\n::error::forged, 100%: \x1b[31m"
    sub = tmp_path / "a,b:c%"
    sub.mkdir()
    f = write(sub, "x.toml", PITCH_UNSTABLE.replace('"pitchy"', json.dumps(name)))
    r = cli(capsys, "check", "-f", "github", f)
    assert r.code == ExitStatus.UNSTABLE
    [(level, props, message)] = parse(r.out)  # one command: nothing forged
    assert level == "error"
    assert unescape(props["file"]) == str(f)
    assert props["line"] == "4"
    assert "\x1b" not in r.out and "\\x1b" in r.out
    # a CR is shown as an escape (as everywhere), a newline stays (as %0A)
    assert unescape(message).startswith("evil\\r\n::error::forged, 100%: \\x1b[31m")


def test_levels_per_verdict(capsys: pytest.CaptureFixture[str]) -> None:
    files = [
        "psiaki.toml",
        "debra-delp.toml",
        "pitch-unstable.toml",
        "axisymmetric-critical.toml",
        "debra-delp-damped.toml",
    ]
    r = cli(capsys, "check", "-f", "github", *[CONFIGS / f for f in files])
    assert r.code == ExitStatus.UNSTABLE
    by_file = {Path(unescape(p["file"])).name: (lvl, p) for lvl, p, _ in parse(r.out)}
    assert "psiaki.toml" not in by_file  # plain stable: nothing
    assert by_file["debra-delp.toml"][0] == "warning"  # gyroscopic only
    assert by_file["pitch-unstable.toml"][0] == "error"
    assert by_file["axisymmetric-critical.toml"][0] == "error"
    # stable by its inertia, unstable with its damper: the [[damper]] line
    assert by_file["debra-delp-damped.toml"] == ("error", by_file["debra-delp-damped.toml"][1])
    assert by_file["debra-delp-damped.toml"][1]["line"] == "12"


def test_workspace_paths_are_relative(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (tmp_path / "sub").mkdir()
    f = write(tmp_path, "sub/p.toml", PITCH_UNSTABLE)
    monkeypatch.setenv("GITHUB_WORKSPACE", str(tmp_path))
    r = cli(capsys, "check", "-f", "github", f.resolve())
    assert parse(r.out)[0][1]["file"] == "sub/p.toml"
    assert workspace_path("/elsewhere/a.toml", str(tmp_path)) == "/elsewhere/a.toml"
    assert workspace_path("rel/a.toml", str(tmp_path)) == "rel/a.toml"


def test_many_issues_are_capped(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    keys = "".join(f"typo{n} = 1\n" for n in range(30))
    f = write(tmp_path, "t.toml", "[spacecraft]\ninertia_kg_m2 = [3.0, 4.0, 5.0]\n" + keys)
    r = cli(capsys, "check", "-f", "github", f)
    assert r.code == ExitStatus.USAGE
    found = parse(r.out)
    assert len(found) <= 11
    assert "more problems" in unescape(found[-1][2])


# --- --min-margin ----------------------------------------------------------------------


def test_min_margin_in_every_format(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    f = write(tmp_path, "p.toml", PSIAKI)  # margin 0.1396
    assert cli(capsys, "check", "--min-margin", "0.1", f).code == ExitStatus.OK
    r = cli(capsys, "check", "--min-margin", "0.2", "-f", "json", f)
    assert r.code == ExitStatus.UNSTABLE
    doc = json.loads(r.out)
    assert doc["min_margin"] == 0.2
    assert doc["results"][0]["below_min_margin"] is True
    assert doc["results"][0]["stable"] is True  # the verdict keeps its meaning
    r = cli(capsys, "check", "--min-margin", "0.2", "-f", "github", f)
    [(level, props, message)] = parse(r.out)
    assert (level, props["line"]) == ("error", "4")
    assert "0.1396" in message and "0.2" in message
    r = cli(capsys, "check", "--min-margin", "0.2", "-f", "csv", f)
    row = next(csv.DictReader(io.StringIO(r.out)))
    assert (row["min_margin"], row["below_min_margin"]) == ("0.2", "true")
    r = cli(capsys, "check", "--min-margin", "0.2", "-f", "markdown", f)
    assert "MARGIN BELOW 0.2" in r.out
    r = cli(capsys, "check", "--min-margin", "0.2", f)
    assert "FAILED" in r.out and "below the required 0.2" in r.out
    junit = tmp_path / "j.xml"
    assert (
        cli(capsys, "check", "--min-margin", "0.2", "--junit", junit, f).code
        == ExitStatus.UNSTABLE
    )
    failure = ET.parse(junit).getroot().find(".//failure")
    assert failure is not None and failure.get("type") == "min-margin"
    # --exit-zero: reported, not failed
    assert cli(capsys, "check", "--min-margin", "0.2", "--exit-zero", f).code == ExitStatus.OK


def test_min_margin_leaves_unstable_and_errors_alone(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    u = write(tmp_path, "u.toml", PITCH_UNSTABLE)
    bad = write(tmp_path, "bad.toml", "[spacecraft]\n")
    r = cli(capsys, "check", "--min-margin", "0.2", "-f", "json", u, bad)
    assert r.code == ExitStatus.USAGE
    assert [x["below_min_margin"] for x in json.loads(r.out)["results"]] == [None, None]
    assert cli(capsys, "check", "--min-margin", "-1", u).code == ExitStatus.USAGE  # not a margin


def test_without_the_options_json_is_unchanged(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    f = write(tmp_path, "p.toml", PSIAKI)
    doc = json.loads(cli(capsys, "check", "-f", "json", f).out)
    assert set(doc) == {"schema", "results"}
    assert "below_min_margin" not in doc["results"][0] and "baseline" not in doc["results"][0]


# --- job summary -----------------------------------------------------------------------


def test_summary_appended_when_set(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    f = write(tmp_path, "p|x.toml", PSIAKI)
    summary = tmp_path / "summary.md"
    summary.write_text("# earlier step\n", encoding="utf-8")
    monkeypatch.setenv("GITHUB_STEP_SUMMARY", str(summary))
    r = cli(capsys, "check", "-f", "json", f)
    assert r.code == ExitStatus.OK
    json.loads(r.out)  # stdout keeps its format
    text = summary.read_text(encoding="utf-8")
    assert text.startswith("# earlier step\n")
    assert "| File | Spacecraft |" in text and "p\\|x.toml" in text  # escaped Markdown
    cli(capsys, "check", f)
    assert summary.read_text(encoding="utf-8").count("## ggstab check") == 2


def test_no_summary_when_unset(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("GITHUB_STEP_SUMMARY", "")
    assert cli(capsys, "check", write(tmp_path, "p.toml", PSIAKI)).code == ExitStatus.OK
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.toml"]
    assert append_step_summary("x", {}) is None


def test_summary_that_cannot_be_written_warns(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    monkeypatch.setenv("GITHUB_STEP_SUMMARY", str(fifo))
    r = cli(capsys, "check", write(tmp_path, "u.toml", PITCH_UNSTABLE))
    assert r.code == ExitStatus.UNSTABLE  # the verdict stands
    assert "GITHUB_STEP_SUMMARY" in r.err and "not a regular file" in r.err
    monkeypatch.setenv("GITHUB_STEP_SUMMARY", str(tmp_path / "no" / "dir.md"))
    r = cli(capsys, "check", write(tmp_path, "p.toml", PSIAKI))
    assert r.code == ExitStatus.OK and "cannot append" in r.err


def test_summary_is_never_half_appended(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    summary = tmp_path / "s.md"
    summary.write_bytes(b"before\n")
    real_write = os.write
    calls = []

    def short_then_fail(fd: int, data: bytes | memoryview) -> int:
        calls.append(len(data))
        if len(calls) == 1:
            return real_write(fd, bytes(data[:5]))  # a short write
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "write", short_then_fail)
    with pytest.raises(OutputError, match="No space left"):
        append_step_summary("a long report\n", {"GITHUB_STEP_SUMMARY": str(summary)})
    monkeypatch.setattr(os, "write", real_write)
    assert summary.read_bytes() == b"before\n"
    assert len(calls) == 2


# --- sweep -----------------------------------------------------------------------------

SPEC = """\
[sweep]
name = "boom"
base = "base.toml"

[[sweep.parameters]]
path = "spacecraft.components.boom.length_m"
values = [0.1, 0.5, 1.0, 3.0, 6.0]

[requirement]
min_stable_fraction = 0.9
"""


def test_sweep_annotations_and_summary(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    write(tmp_path, "base.toml", ROD_BASE)
    spec = write(tmp_path, "spec.toml", SPEC)
    summary = tmp_path / "summary.md"
    monkeypatch.setenv("GITHUB_STEP_SUMMARY", str(summary))
    r = cli(capsys, "sweep", spec, "-q", "-f", "github")
    assert r.code == ExitStatus.UNSTABLE
    [(level, props, message)] = parse(r.out)
    assert (level, props["line"]) == ("error", "10")  # min_stable_fraction
    assert "not met" in unescape(message)
    assert "### ggstab sweep: boom" in summary.read_text(encoding="utf-8")
    r = cli(capsys, "sweep", spec, "-q", "-f", "github", "--min-stable-fraction", "0.1")
    assert (r.code, r.out) == (ExitStatus.OK, "")


def test_sweep_spec_errors_are_annotated(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    write(tmp_path, "base.toml", ROD_BASE.replace("mass_kg = 1.0", "mass_kg = -1.0"))
    spec = write(tmp_path, "spec.toml", SPEC.replace("values =", "valuez ="))
    r = cli(capsys, "sweep", spec, "-q", "-f", "github")
    assert r.code == ExitStatus.USAGE
    found = parse(r.out)
    assert found and all(level == "error" for level, _, _ in found)
    assert {p.get("line") for _, p, _ in found} == {"7"}  # the misspelt key
    spec = write(tmp_path, "spec.toml", SPEC)
    r = cli(capsys, "sweep", spec, "-q", "-f", "github")
    assert r.code == ExitStatus.USAGE
    [(_, props, _)] = parse(r.out)
    assert unescape(props["file"]).endswith("base.toml") and props["line"] == "12"  # its mass_kg


def test_help_shows_the_new_options(capsys: pytest.CaptureFixture[str]) -> None:
    r = cli(capsys, "check", "--help")
    text = " ".join(r.out.replace("│", " ").split())
    assert "--min-margin" in text and "--baseline" in text and "github" in text
    assert "no [spacecraft] table" in text  # not eaten as markup
    r = cli(capsys, "sweep", "--help")
    assert "--max-margin-drop" in r.out and "github" in r.out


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
