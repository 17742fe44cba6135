"""Every example on a page is run and its shown output compared: README, CONTRIBUTING, docs/.

The format (also in docs/development.md):

* ```` ```console ````: lines starting with ``$ `` are commands, the lines after each
  (up to the next ``$ ``) the output it prints, stdout and stderr together as on a
  terminal. A line that is just ``...`` matches any run of lines (none included);
  ``...`` inside a line matches any text in that line; trailing spaces and trailing
  blank lines are ignored; no output lines means no output. A command ending in ``\\``
  continues on the next line. The last command's exit code must be 0, or N if the
  block's first line is ``# exit N``; earlier commands must exit 0. Each block runs
  in a fresh temporary folder holding a copy of ``configs/`` (and the page's
  ``# file:`` TOML blocks, below), with COLUMNS=100 and no colour: write outputs with
  relative names. ``ggstab ...`` runs in-process (fast; ``*`` patterns are expanded
  as the shell would); a command with shell syntax (``|``, ``>``, ``&&``, ``;``,
  ``$(``) or another program runs in ``bash``, with ``ggstab`` on the PATH.
* ```` ```pycon ````: a doctest (``>>>`` and ``...`` prompts), ELLIPSIS and
  NORMALIZE_WHITESPACE on, fresh globals per block, in the same kind of folder.
* ```` ```toml ````: a config or, with a ``[sweep]`` table, a sweep spec (with a
  ``[problem]`` table, a design spec), loaded by ggstab's loader: it must be valid.
  Comment lines at its top may say ``# fragment`` (a partial table shown for
  explanation: not loaded), ``# invalid`` (must be refused by the loader) or
  ``# file: NAME`` (also written as NAME into the folder of every
  console and pycon block after it on the same page). It is loaded from NAME, or else
  from ``configs/sweeps/example.toml`` for a sweep spec and
  ``configs/designs/example.toml`` for a design spec (a relative ``base`` is found as
  from a shipped spec: ``"../cubesat-boom.toml"``) and ``example.toml`` for a config.
* Other fences (``bash``, ``text``, ``yaml``, ...) are not run.

Each example is a test with the id ``page:line`` (the line of its opening fence). The
harness checks itself on ``passing-examples.md`` and ``failing-examples.md`` beside
this file (a harness that cannot fail is a defect).
"""

from __future__ import annotations

import contextlib
import difflib
import doctest
import glob
import io
import os
import re
import shlex
import shutil
import subprocess
import sys
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from helpers import REPO, TESTS

from ggstab.cli import run

HERE = TESTS / "docs"
FENCE = re.compile(r"^(?P<indent>[ \t]*)(?P<fence>`{3,}|~{3,})[ \t]*\{?\.?(?P<lang>[\w+-]*)")
EXIT = re.compile(r"#\s*exit\s+(\d+)\s*$")
SHELL = re.compile(r"[|<>;&`]|\$\(")
RUN = {"console", "pycon", "toml"}
#: Where a TOML block without ``# file:`` is written: a spec beside the shipped ones
#: (so ``base = "../cubesat-boom.toml"`` is found), a config at the top.
SPEC_FILE = "configs/sweeps/example.toml"
DESIGN_FILE = "configs/designs/example.toml"
CONFIG_FILE = "example.toml"


@dataclass
class Block:
    """A fenced block of a page."""

    page: Path
    line: int  # of the opening fence, 1-based
    lang: str
    text: str
    #: The page's ``# file:`` TOML blocks before this one: name -> text.
    files: dict[str, str] = field(default_factory=dict)

    @property
    def id(self) -> str:
        """``page:line``, the page relative to the repository when it is in it."""
        page = self.page.relative_to(REPO) if self.page.is_relative_to(REPO) else self.page
        return f"{page.as_posix()}:{self.line}"


def blocks(page: Path) -> list[Block]:
    """Return the fenced blocks of a Markdown page, with the files each may read."""
    lines = page.read_text(encoding="utf-8").splitlines()
    found: list[Block] = []
    files: dict[str, str] = {}
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        indent, fence, lang = m["indent"], m["fence"], m["lang"].lower()
        body: list[str] = []
        j = i + 1
        closing = re.compile(rf"^[ \t]*{re.escape(fence[0])}{{{len(fence)},}}[ \t]*$")
        while j < len(lines) and not closing.match(lines[j]):
            line = lines[j]
            body.append(line[len(indent) :] if line.startswith(indent) else line.lstrip())
            j += 1
        block = Block(page, i + 1, lang, "\n".join(body) + "\n", dict(files))
        found.append(block)
        if lang == "toml" and (name := _markers(block.text).get("file")):
            files[name] = block.text
        i = j + 1
    return found


def _markers(text: str) -> dict[str, str]:
    """Return a TOML block's leading ``# fragment``, ``# invalid``, ``# file: NAME``."""
    out = {}
    for line in text.splitlines():
        m = re.match(r"#\s*(fragment|invalid|file:\s*(\S+))\s*$", line.strip())
        if not m:
            break
        if m[2]:
            out["file"] = m[2]
        else:
            out[m[1]] = m[1]
    return out


def pages() -> list[Path]:
    """Return the pages whose examples are tested."""
    found = [REPO / "README.md", REPO / "CONTRIBUTING.md", *sorted((REPO / "docs").rglob("*.md"))]
    return [p for p in found if p.is_file()]


def examples(paths: list[Path]) -> list[Block]:
    """Return the blocks that are run, of the given pages."""
    return [b for p in paths for b in blocks(p) if b.lang in RUN]


# ---------------------------------------------------------------- comparing output


def _pattern(expected: list[str]) -> re.Pattern[str]:
    parts = []
    for line in expected:
        if line.strip() == "...":
            parts.append(r"(?:[^\n]*\n)*?")
        else:
            parts.append(".*?".join(map(re.escape, line.split("..."))) + r"\n")
    return re.compile("".join(parts))


def _tidy(lines: list[str]) -> list[str]:
    lines = [line.rstrip() for line in lines]
    while lines and not lines[-1]:
        lines.pop()
    return lines


def matches(expected: list[str], actual: str) -> bool:
    """Whether output matches the lines shown (``...`` rules in the module docstring)."""
    want = _tidy(expected)
    got = _tidy(actual.splitlines())
    text = "".join(f"{line}\n" for line in got)
    return _pattern(want).fullmatch(text) is not None


# ---------------------------------------------------------------- running


@dataclass
class Command:
    """One ``$`` command of a console block and the output shown for it."""

    line: int
    text: str
    expected: list[str]


def commands(block: Block) -> tuple[list[Command], int]:
    """Return a console block's commands and the exit code expected of the last."""
    lines = block.text.splitlines()
    code = 0
    out: list[Command] = []
    k = 0
    if lines and (m := EXIT.fullmatch(lines[0].strip())):
        code, k = int(m[1]), 1
    while k < len(lines):
        line = lines[k]
        if line.startswith("$ "):
            text, start = line[2:], k
            while text.endswith("\\") and k + 1 < len(lines):
                k += 1
                text = text[:-1].rstrip() + " " + lines[k].strip()
            out.append(Command(block.line + 1 + start, text.strip(), []))
        elif out:
            out[-1].expected.append(line)
        elif line.strip():
            raise ValueError(
                f"{block.id}: text before the first '$ ' command: {line!r} "
                "(only '# exit N' may come first)"
            )
        k += 1
    if not out:
        raise ValueError(f"{block.id}: a console block without a '$ ' command")
    return out, code


def _folder(tmp: Path, block: Block) -> Path:
    cwd = tmp / "cwd"
    shutil.copytree(REPO / "configs", cwd / "configs")
    for name, text in block.files.items():
        path = cwd / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return cwd


def _environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("COLUMNS", "100")
    monkeypatch.setenv("NO_COLOR", "1")
    monkeypatch.setenv("TERM", "dumb")
    for name in ("FORCE_COLOR", "TTY_COMPATIBLE", "TTY_INTERACTIVE", "LINES"):
        monkeypatch.delenv(name, raising=False)


def _in_process(words: list[str], cwd: Path) -> tuple[int, str]:
    args = []
    for word in words:
        expanded = sorted(glob.glob(word, root_dir=cwd)) if glob.has_magic(word) else []
        args += expanded or [word]
    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer), contextlib.redirect_stderr(buffer):
        code = run(args)
    return code, buffer.getvalue()


def _in_shell(text: str, cwd: Path, tmp: Path) -> tuple[int, str]:
    bin_dir = tmp / "bin"
    bin_dir.mkdir(exist_ok=True)
    wrapper = bin_dir / "ggstab"
    wrapper.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m ggstab "$@"\n', encoding="utf-8")
    wrapper.chmod(0o755)
    env = dict(os.environ)
    env["PATH"] = f"{bin_dir}{os.pathsep}{env.get('PATH', '')}"
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH")]))
    done = subprocess.run(
        ["bash", "-c", text],
        cwd=cwd,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        timeout=600,
        check=False,
    )
    return done.returncode, done.stdout


def run_console(block: Block, tmp: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Run a console block; fail with the command, the exit codes and a diff."""
    cmds, last_code = commands(block)
    cwd = _folder(tmp, block)
    _environment(monkeypatch)
    monkeypatch.chdir(cwd)
    for n, cmd in enumerate(cmds):
        want_code = last_code if n == len(cmds) - 1 else 0
        words = shlex.split(cmd.text)
        if words[:1] == ["ggstab"] and not SHELL.search(cmd.text):
            code, output = _in_process(words[1:], cwd)
        else:
            code, output = _in_shell(cmd.text, cwd, tmp)
        problems = []
        if code != want_code:
            problems.append(f"exit code {code}, expected {want_code}")
        if not matches(cmd.expected, output):
            diff = difflib.unified_diff(
                _tidy(cmd.expected), _tidy(output.splitlines()), "shown", "printed", lineterm=""
            )
            problems.append("output differs (- shown, + printed):\n" + "\n".join(diff))
        if problems:
            pytest.fail(
                f"{block.id}: line {cmd.line}: $ {cmd.text}\n" + "\n".join(problems),
                pytrace=False,
            )


def run_pycon(block: Block, tmp: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Run a pycon block as a doctest; fail with doctest's report."""
    cwd = _folder(tmp, block)
    _environment(monkeypatch)
    monkeypatch.chdir(cwd)
    test = doctest.DocTestParser().get_doctest(
        block.text, {"__name__": "__example__"}, block.id, str(block.page), block.line
    )
    if not test.examples:
        pytest.fail(f"{block.id}: a pycon block without a '>>>' example", pytrace=False)
    report = io.StringIO()
    runner = doctest.DocTestRunner(
        optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE, verbose=False
    )
    runner.run(test, out=report.write, clear_globs=True)
    if runner.failures:
        pytest.fail(f"{block.id}: doctest failed\n{report.getvalue()}", pytrace=False)


def run_toml(block: Block, tmp: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Load a TOML block with ggstab's config or spec loader."""
    from ggstab.config.load import load_case
    from ggstab.design.load import load_problem
    from ggstab.errors import GgstabError
    from ggstab.sweep.load import load_spec

    marks = _markers(block.text)
    if "fragment" in marks:
        return
    cwd = _folder(tmp, block)
    monkeypatch.chdir(cwd)  # messages name the file as the page would
    data = tomllib.loads(block.text)
    kind = "sweep" if "sweep" in data else "problem" if "problem" in data else "config"
    default = {"sweep": SPEC_FILE, "problem": DESIGN_FILE, "config": CONFIG_FILE}[kind]
    path = Path(marks.get("file", default))
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(block.text, encoding="utf-8")
    loader = {"sweep": load_spec, "problem": load_problem, "config": load_case}[kind]
    refused = None
    try:
        loader(path)
    except GgstabError as exc:
        refused = str(exc)
    if refused is not None and "invalid" not in marks:
        pytest.fail(f"{block.id}: not a valid config or spec:\n{refused}", pytrace=False)
    if refused is None and "invalid" in marks:
        pytest.fail(f"{block.id}: marked '# invalid' but loads", pytrace=False)


def run_block(block: Block, tmp: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Run one example, whatever its kind."""
    if block.lang == "console":
        run_console(block, tmp, monkeypatch)
    elif block.lang == "pycon":
        run_pycon(block, tmp, monkeypatch)
    else:
        run_toml(block, tmp, monkeypatch)


# ---------------------------------------------------------------- the tests

EXAMPLES = examples(pages())


@pytest.mark.parametrize("block", EXAMPLES, ids=[b.id for b in EXAMPLES])
def test_example(block: Block, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    run_block(block, tmp_path, monkeypatch)


SELF = examples([HERE / "passing-examples.md"])
FAILING = examples([HERE / "failing-examples.md"])


@pytest.mark.parametrize("block", SELF, ids=[b.id for b in SELF])
def test_the_harness_passes_a_true_example(
    block: Block, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    run_block(block, tmp_path, monkeypatch)


@pytest.mark.parametrize("block", FAILING, ids=[b.id for b in FAILING])
def test_the_harness_fails_a_false_example(
    block: Block, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # Each block of failing-examples.md is preceded by the line "Fails with: TEXT", the
    # text its report must contain, so a failure for the wrong reason does not count.
    lines = block.page.read_text(encoding="utf-8").splitlines()
    reason = next(
        line.split("Fails with:", 1)[1].strip()
        for line in reversed(lines[: block.line - 1])
        if line.startswith("Fails with:")
    )
    with pytest.raises(pytest.fail.Exception) as failure:
        run_block(block, tmp_path, monkeypatch)
    assert reason in str(failure.value), str(failure.value)
    assert block.id in str(failure.value)


def test_the_harness_finds_every_kind_of_example() -> None:
    # Guards the parametrizations above against passing on empty lists.
    assert {b.lang for b in SELF} == RUN
    assert len(FAILING) >= 4
    assert any(b.page.name == "README.md" for b in EXAMPLES) or not (REPO / "README.md").exists()


@pytest.mark.parametrize(
    ("shown", "printed", "same"),
    [
        (["a", "b"], "a\nb\n", True),
        (["a", "b"], "a\nb  \n\n\n", True),  # trailing spaces and blank lines
        (["a"], "a\nb\n", False),  # an extra line
        (["a", "b"], "a\n", False),  # a missing line
        (["a", "...", "z"], "a\nz\n", True),  # ... matches no line
        (["a", "...", "z"], "a\nb\nc\nz\n", True),
        (["a", "...", "z"], "a\nb\nc\n", False),
        (["took ... s"], "took 1.23 s\n", True),
        (["took ... s"], "took 1.23 ms\n", False),
        (["took ... s"], "took 1\n2 s\n", False),  # ... in a line stays in the line
        ([], "", True),
        ([], "something\n", False),  # no output shown: none printed
        (["a.b (c) [d] *"], "a.b (c) [d] *\n", True),  # not a regular expression
        (["a.b"], "axb\n", False),
    ],
)
def test_output_matching(shown: list[str], printed: str, same: bool) -> None:
    assert matches(shown, printed) is same


def test_console_blocks_are_split_into_commands() -> None:
    block = Block(HERE / "x.md", 10, "console", "# exit 2\n$ ggstab a \\\n  b\nout\n$ ls\n")
    cmds, code = commands(block)
    assert code == 2
    assert [(c.line, c.text, c.expected) for c in cmds] == [
        (12, "ggstab a b", ["out"]),
        (15, "ls", []),
    ]
    with pytest.raises(ValueError, match="text before the first"):
        commands(Block(HERE / "x.md", 1, "console", "stray\n$ ls\n"))
