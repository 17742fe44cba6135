"""The shipped glue: the pre-commit hook and the composite GitHub Action, run as their tools do."""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
import yaml
from helpers import PITCH_UNSTABLE, PSIAKI, REPO, write

from ggstab.exitcodes import ExitStatus

BIN = Path(sys.executable).parent  # the ggstab console script of this environment
#: pre-commit's own exit code when any hook fails (the hook's code is in its output).
PRE_COMMIT_HOOK_FAILED = 1


def _env(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("GITHUB_")}
    env["PATH"] = f"{BIN}{os.pathsep}{env.get('PATH', '')}"
    env.update(extra)
    return env


# --- pre-commit --------------------------------------------------------------------------


def _hook() -> dict[str, Any]:
    from pre_commit.clientlib import load_manifest

    [hook] = load_manifest(str(REPO / ".pre-commit-hooks.yaml"))  # pre-commit's own checks
    return dict(hook)


def _selected(hook: dict[str, Any], root: Path, names: list[str]) -> list[str]:
    """The files pre-commit hands the hook: files/exclude regexes and type tags."""
    from identify.identify import tags_from_path

    out = []
    for name in names:
        if not re.search(hook["files"], name) or re.search(hook["exclude"], name):
            continue
        tags = tags_from_path(str(root / name))
        if set(hook["types"]) <= tags and (not hook["types_or"] or tags & set(hook["types_or"])):
            out.append(name)
    return out


def _project(tmp_path: Path) -> Path:
    proj = tmp_path / "proj"
    proj.mkdir()
    write(proj, "good.toml", PSIAKI)
    write(proj, "pyproject.toml", '[project]\nname = "mission"\n')
    write(proj, "sweep.toml", '[sweep]\nname = "s"\nbase = "good.toml"\n')
    write(proj, "notes.md", "[spacecraft]\n")
    return proj


def test_hook_entry_as_pre_commit_runs_it(tmp_path: Path) -> None:
    hook = _hook()
    assert hook["id"] == "ggstab-check" and hook["language"] == "python"
    proj = _project(tmp_path)
    files = _selected(hook, proj, sorted(p.name for p in proj.iterdir()))
    assert files == ["good.toml", "pyproject.toml", "sweep.toml"]  # every TOML, as pre-commit

    def run(names: list[str]) -> subprocess.CompletedProcess[str]:
        argv = [*shlex.split(hook["entry"]), *hook["args"], *names]
        return subprocess.run(
            argv, cwd=proj, env=_env(), capture_output=True, text=True, check=False
        )

    r = run(files)
    assert r.returncode == ExitStatus.OK, r.stdout + r.stderr  # only good.toml is checked
    # A line per file that passes, nothing more.
    assert r.stdout == "good.toml: stable (lagrange), margin +0.1396\n" and r.stderr == ""
    write(proj, "bad.toml", PITCH_UNSTABLE)
    r = run([*files, "bad.toml"])
    assert r.returncode == ExitStatus.UNSTABLE
    lines = r.stdout.splitlines()
    assert lines[0] == "good.toml: stable (lagrange), margin +0.1396"
    assert lines[1].startswith("bad.toml: UNSTABLE (unstable-pitch), margin -")
    # The full report of the failing file only.
    assert lines[3].startswith("pitchy — bad.toml") and "Fly instead:" in r.stdout
    assert "Psiaki" not in r.stdout
    write(proj, "broken.toml", "[spacecraft]\ninertia_kg_m2 = [1.0,\n")
    r = run(["broken.toml", "pyproject.toml"])
    assert r.returncode == ExitStatus.USAGE and "broken.toml" in r.stderr
    assert r.stdout == "broken.toml: ERROR\n"
    assert run(["pyproject.toml"]).returncode == ExitStatus.OK  # nothing to check


def test_hook_checks_a_config_whose_table_is_misspelt(tmp_path: Path) -> None:
    # [Spacecraft] was skipped as "not a spacecraft config": the hook passed unchecked.
    hook = _hook()
    proj = _project(tmp_path)
    write(proj, "capital.toml", PSIAKI.replace("[spacecraft]", "[Spacecraft]"))
    write(proj, "typo.toml", PSIAKI.replace("[spacecraft]", "[spacecarft]"))
    files = _selected(hook, proj, sorted(p.name for p in proj.iterdir()))
    argv = [*shlex.split(hook["entry"]), *hook["args"], *files]
    r = subprocess.run(argv, cwd=proj, env=_env(), capture_output=True, text=True, check=False)
    assert r.returncode == 2, r.stdout + r.stderr
    err = r.stderr.replace("\n", " ")
    assert "capital.toml" in err and "Spacecraft: unknown key; did you mean [spacecraft]?" in err
    assert "spacecarft: unknown key; did you mean [spacecraft]?" in err
    assert "good.toml" in r.stdout and "pyproject" not in r.stdout + r.stderr  # still skipped


def test_hook_file_names_are_never_options(tmp_path: Path) -> None:
    # A file named like an option was one: the hook wrote its report over victim.toml.
    hook = _hook()
    proj = _project(tmp_path)
    victim = write(proj, "victim.toml", PSIAKI)
    before = victim.read_bytes()
    write(proj, "--output=victim.toml", PITCH_UNSTABLE)
    write(proj, "--junit=j.xml.toml", '[project]\nname = "x"\n')
    files = _selected(hook, proj, sorted(p.name for p in proj.iterdir()))
    assert "--output=victim.toml" in files and "--junit=j.xml.toml" in files
    argv = [*shlex.split(hook["entry"]), *hook["args"], *files]  # as pre-commit builds it
    r = subprocess.run(argv, cwd=proj, env=_env(), capture_output=True, text=True, check=False)
    assert r.returncode == 1, r.stdout + r.stderr  # the unstable body in "--output=..."
    assert "--output=victim.toml" in r.stdout and "j.xml" not in r.stdout
    assert victim.read_bytes() == before
    assert not (proj / "j.xml.toml").exists() and not (proj / "j.xml").exists()
    # Options put in args land after the entry's "--": refused loudly, not run as options.
    r = subprocess.run(
        [*shlex.split(hook["entry"]), "--min-margin", "0.05", "good.toml"],
        cwd=proj,
        env=_env(),
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 2 and "--min-margin: no such file (a file name: options go" in r.stderr


@pytest.mark.skipif(shutil.which("git") is None, reason="pre-commit needs git")
def test_pre_commit_runs_the_hook_definition_offline(tmp_path: Path) -> None:
    """pre-commit itself runs the shipped hook definition on a project, offline.

    The manifest's hook (id, entry, args, file types, everything pre-commit reads) is
    configured as a ``local`` repository with ``language: system``, so pre-commit
    selects the files, builds the command line and judges the exit code as it does for
    users, but installs nothing: the ``ggstab`` it runs is this environment's (its
    directory first on PATH). ``language: python`` would pip-install ggstab from the
    package index into a fresh environment, and no test reaches the network.
    """
    hook = {k: v for k, v in _hook().items() if v not in (None, [], "")}
    hook["language"] = "system"
    proj = _project(tmp_path)
    config = {"repos": [{"repo": "local", "hooks": [hook]}]}
    write(proj, ".pre-commit-config.yaml", yaml.safe_dump(config, sort_keys=False))
    git = ["git", "-c", "user.name=t", "-c", "user.email=t@example.com"]
    subprocess.run([*git, "init", "-q"], cwd=proj, check=True)
    write(proj, "bad.toml", PITCH_UNSTABLE)
    subprocess.run([*git, "add", "."], cwd=proj, check=True)
    env = _env(PRE_COMMIT_HOME=str(tmp_path / "cache"), PRE_COMMIT_COLOR="never")

    def run(*files: str) -> subprocess.CompletedProcess[str]:
        argv = [sys.executable, "-m", "pre_commit", "run", hook["id"], "--files", *files]
        return subprocess.run(
            argv, cwd=proj, env=env, capture_output=True, text=True, check=False, timeout=300
        )

    # The unstable config fails the hook; the TOML files without [spacecraft] are
    # handed to it and skipped; a file that is not TOML is not handed to it at all.
    r = run("good.toml", "pyproject.toml", "sweep.toml", "notes.md", "bad.toml")
    assert r.returncode == PRE_COMMIT_HOOK_FAILED, r.stdout + r.stderr
    assert re.search(r"ggstab check .*Failed", r.stdout)
    assert f"exit code: {ExitStatus.UNSTABLE:d}" in r.stdout
    assert "bad.toml" in r.stdout and "good.toml" in r.stdout
    assert "pyproject" not in r.stdout.split("Failed", 1)[1]
    assert "notes.md" not in r.stdout
    r = run("good.toml", "pyproject.toml")
    assert r.returncode == 0 and "Passed" in r.stdout, r.stdout + r.stderr  # pre-commit's 0
    assert not list((tmp_path / "cache").glob("**/py_env-*"))  # nothing was installed


# --- the GitHub Action -------------------------------------------------------------------

_EXPR = re.compile(r"\$\{\{\s*([\w.-]+)\s*\}\}")


def _action() -> dict[str, Any]:
    with open(REPO / "action.yml", encoding="utf-8") as handle:
        action: dict[str, Any] = yaml.safe_load(handle)
    return action


def _run_action(
    tmp_path: Path, cwd: Path, inputs: dict[str, str], **env: str
) -> list[subprocess.CompletedProcess[str]]:
    """Run the action's steps as the runner would: bash, env expressions substituted.

    ``actions/setup-python`` is the runner's; the pip install is recorded by a stand-in
    ``python`` (this environment has ggstab already).
    """
    action = _action()
    values = {f"inputs.{k}": v.get("default", "") for k, v in action["inputs"].items()}
    values.update({f"inputs.{k}": v for k, v in inputs.items()})
    values["github.action_path"] = str(REPO)
    shim = tmp_path / "shim"
    shim.mkdir(exist_ok=True)
    fake = shim / "python"
    fake.write_text(f'#!/bin/sh\necho "$@" >> {shlex.quote(str(tmp_path / "pip.log"))}\n')
    fake.chmod(0o755)
    results = []
    for step in action["runs"]["steps"]:
        if "uses" in step:
            continue
        step_env = {k: _EXPR.sub(lambda m: values[m[1]], str(v)) for k, v in step["env"].items()}
        path = f"{shim}{os.pathsep}" if "pip install" in step["run"] else ""
        full = _env(GITHUB_ACTION_PATH=str(REPO), **step_env, **env)
        full["PATH"] = path + full["PATH"]
        r = subprocess.run(
            ["bash", "--noprofile", "--norc", "-e", "-o", "pipefail", "-c", step["run"]],
            cwd=cwd,
            env=full,
            capture_output=True,
            text=True,
            check=False,
        )
        results.append(r)
        if r.returncode:
            break
    return results


def test_action_definition() -> None:
    action = _action()
    assert action["runs"]["using"] == "composite"
    steps = action["runs"]["steps"]
    assert steps[0]["uses"].startswith("actions/setup-python@")
    for step in steps[1:]:
        assert step["shell"] == "bash"
        assert "${{" not in step["run"]  # inputs reach scripts as env, never as code
    assert {"files", "format", "baseline", "min-margin", "command"} <= set(action["inputs"])


@pytest.mark.skipif(shutil.which("bash") is None, reason="composite steps run in bash")
def test_action_check_with_baseline_and_summary(tmp_path: Path) -> None:
    proj = tmp_path / "repo"
    (proj / "configs" / "deep").mkdir(parents=True)
    write(proj, "configs/a b.toml", PSIAKI)
    write(proj, "configs/deep/u.toml", PITCH_UNSTABLE)
    summary = tmp_path / "summary.md"
    summary.touch()
    env = {"GITHUB_STEP_SUMMARY": str(summary), "GITHUB_WORKSPACE": str(proj)}

    install, run = _run_action(
        tmp_path,
        proj,
        {"files": "configs/*.toml", "json": "out.json", "baseline": "missing.json"},
        **env,
    )
    assert install.returncode == os.EX_OK  # the step that installs ggstab
    assert (tmp_path / "pip.log").read_text().split()[-1] == str(REPO)  # this checkout
    assert run.returncode == ExitStatus.OK, run.stdout + run.stderr
    assert "::warning title=ggstab action::baseline missing.json not found" in run.stdout
    assert (proj / "out.json").is_file()
    assert summary.read_text().count("## ggstab check") == 1  # the JSON run adds none

    _, run = _run_action(
        tmp_path,
        proj,
        {
            "files": "configs/**/*.toml",
            "baseline": "out.json",
            "max-margin-drop": "0.01",
            "min-margin": "0.2",
        },
        **env,
    )
    assert run.returncode == ExitStatus.UNSTABLE
    lines = run.stdout.splitlines()
    assert any(x.startswith("::error file=configs/deep/u.toml,line=4") for x in lines)
    assert any("margin below 0.2" in x for x in lines)  # a b.toml, margin 0.14
    # ** reached configs/deep, which the first run's configs/*.toml did not
    [notice] = [x for x in lines if x.startswith("::notice")]
    assert "configs/deep/u.toml" in notice and ": new (unstable" in notice
    assert "Changes since the baseline" in summary.read_text()


@pytest.mark.skipif(shutil.which("bash") is None, reason="composite steps run in bash")
def test_action_refuses_bad_inputs(tmp_path: Path) -> None:
    proj = tmp_path / "repo"
    proj.mkdir()
    write(proj, "spec.toml", '[sweep]\nname = "s"\n')
    _, run = _run_action(tmp_path, proj, {"files": "nothing/*.toml"})
    assert run.returncode == ExitStatus.USAGE and "no file matches nothing/*.toml" in run.stdout
    _, run = _run_action(tmp_path, proj, {"files": "spec.toml", "command": "map"})
    assert run.returncode == ExitStatus.USAGE and "check or sweep" in run.stdout
    _, run = _run_action(tmp_path, proj, {"files": "spec.toml spec.toml", "command": "sweep"})
    assert run.returncode == ExitStatus.USAGE and "one spec" in run.stdout
    _, run = _run_action(tmp_path, proj, {"files": "$(touch pwned) ;x", "command": "check"})
    assert not (proj / "pwned").exists() and run.returncode == ExitStatus.USAGE
    # An input's text is data in the step's own workflow commands: no second command.
    _, run = _run_action(tmp_path, proj, {"files": "no*%0A::error::forged"})
    assert run.returncode == ExitStatus.USAGE
    assert run.stdout == "::error title=ggstab action::no file matches no*%250A::error::forged\n"
    _, run = _run_action(tmp_path, proj, {"files": "spec.toml", "baseline": "b%0A::x.json"})
    assert run.stdout.startswith("::warning title=ggstab action::baseline b%250A::x.json not")
    # A JSON output on the baseline would be refused by ggstab, and the step must say so
    # rather than pass with no next baseline written.
    write(proj, "out.json", "{}")
    inputs = {"files": "spec.toml", "baseline": "out.json", "json": "./out.json"}
    _, run = _run_action(tmp_path, proj, inputs)
    assert run.returncode == ExitStatus.USAGE and "names an input or the baseline" in run.stdout


@pytest.mark.skipif(shutil.which("bash") is None, reason="composite steps run in bash")
def test_action_file_names_are_never_options(tmp_path: Path) -> None:
    proj = tmp_path / "repo"
    proj.mkdir()
    victim = write(proj, "victim.toml", PSIAKI)
    before = victim.read_bytes()
    write(proj, "--output=victim.toml", PSIAKI)
    _, run = _run_action(tmp_path, proj, {"files": "*.toml", "format": "table"})
    assert run.returncode == 0, run.stdout + run.stderr
    assert "--output=victim.toml" in run.stdout and victim.read_bytes() == before
    _, run = _run_action(tmp_path, proj, {"files": "*.toml", "json": "out.json"})
    assert run.returncode == 0, run.stdout + run.stderr
    assert victim.read_bytes() == before
    assert "--output=victim.toml" in (proj / "out.json").read_text()
    spec = '[sweep]\nname = "s"\nbase = "victim.toml"\n[[sweep.parameters]]\n'
    spec += 'path = "spacecraft.inertia_kg_m2[1]"\nvalues = [100.0]\n'
    write(proj, "--summary=victim.toml", spec)
    _, run = _run_action(
        tmp_path, proj, {"files": "--summary=victim.toml", "command": "sweep", "format": "json"}
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert victim.read_bytes() == before


@pytest.mark.skipif(shutil.which("bash") is None, reason="composite steps run in bash")
def test_action_sweep(tmp_path: Path) -> None:
    proj = tmp_path / "repo"
    proj.mkdir()
    spec = (
        '[sweep]\nname = "pitch"\n[base.spacecraft]\ninertia_kg_m2 = [95.0, 110.0, 20.0]\n'
        '[[sweep.parameters]]\npath = "spacecraft.inertia_kg_m2[1]"\n'
        "values = [80.0, 100.0, 110.0]\n[requirement]\nall_stable = true\n"
    )
    write(proj, "spec.toml", spec)
    _, run = _run_action(
        tmp_path, proj, {"files": "spec.toml", "command": "sweep", "json": "s.json"}
    )
    assert run.returncode == ExitStatus.UNSTABLE
    assert run.stdout.startswith("::error file=spec.toml,line=9,")  # all_stable
    assert (proj / "s.json").is_file()
