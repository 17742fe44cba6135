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
HEAVY = (
    "numpy", "pydantic", "matplotlib", "scipy", "numba", "ggstab.config.load", "ggstab.sweep",
    "pandas", "pymsis", "ppigrf", "sgp4",
)  # fmt: skip


def loaded_after(code: str, modules: tuple[str, ...] = HEAVY) -> set[str]:
    """Return which of ``modules`` a fresh interpreter has imported after ``code``."""
    probe = (
        f"import sys\n{code}\n"
        f"print('LOADED', *sorted(m for m in {modules!r} if m in sys.modules), file=sys.stderr)"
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
    # A command's help: its defaults pass Typer's coercion unchanged (ggstab.cli.coercion),
    # so not even pydantic is imported for them.
    for command in ("check", "map", "sweep", "simulate", "design"):
        assert loaded_after(RUN + f"run([{command!r}, '--help'])") == set(), command


def test_one_file_check_does_not_load_matplotlib_or_scipy() -> None:
    expected = {"numpy", "pydantic", "ggstab.config.load"}
    assert loaded_after(RUN + "run(['check', 'configs/psiaki.toml'])") == expected
    assert loaded_after(RUN + "run(['check', 'configs/psiaki.toml', '-f', 'json'])") == expected


def test_a_command_loads_neither_the_other_commands_nor_typers_pydantic_coercion() -> None:
    """run() builds the app with the one command named; --help and --version none at all."""
    others = (
        "ggstab.cli.check",
        "ggstab.cli.map",
        "ggstab.cli.sweep",
        "ggstab.cli.simulate",
        "ggstab.cli.design_command",
    )
    modules = (*others, "typer._adapters")
    check = RUN + "run(['check', 'configs/psiaki.toml'])"
    assert loaded_after(check, modules) == {"ggstab.cli.check"}
    out = "os.path.join(tempfile.mkdtemp(), 'm.png')"
    default_map = RUN + f"import tempfile, os\nrun(['map', '-q', '-o', {out}])"
    assert loaded_after(default_map, modules) == {"ggstab.cli.map"}
    assert loaded_after(RUN + "run(['--version'])", modules) == set()
    # A value typed on the command line still goes through Typer's coercion.
    typed = RUN + "run(['check', 'configs/psiaki.toml', '--min-margin', '0.01'])"
    assert loaded_after(typed, modules) == {"ggstab.cli.check", "typer._adapters"}


def test_check_and_help_load_no_design_engine() -> None:
    """The design engine and its optimizer are for ggstab design alone."""
    modules = ("ggstab.design.load", "ggstab.design.search", "scipy.optimize", "tomli_w")
    assert loaded_after(RUN + "run(['check', 'configs/psiaki.toml'])", modules) == set()
    assert loaded_after(RUN + "run(['--help'])", modules) == set()
    assert loaded_after(RUN + "run(['design', '--help'])", modules) == set()


def test_a_check_without_disturbances_loads_none_of_their_models() -> None:
    """The budget's assembly, the environment's wrappers and the TLE reader are for
    configs that name a disturbance source (and a TLE)."""
    modules = (
        "ggstab.assess.pointing_budget",
        "ggstab.environment.tle",
        "ggstab.environment.solar_activity",
        "ggstab.environment.atmosphere",
        "ggstab.environment.geomagnetic",
    )
    assert loaded_after(RUN + "run(['check', 'configs/psiaki.toml'])", modules) == set()
    disturbed = RUN + "run(['check', 'configs/cubesat-3u-budget.toml'])"
    assert loaded_after(disturbed, modules) == set(modules) - {"ggstab.environment.tle"}


def test_a_check_without_magnetic_dampers_loads_none_of_their_damping() -> None:
    """The rods' equivalent damping is for configs with rods or eddy dampers only."""
    modules = ("ggstab.assess.magnetic_damping", "ggstab.core.magnetic.equivalent")
    for config in ("configs/psiaki.toml", "configs/cubesat-3u-budget.toml"):
        assert loaded_after(RUN + f"run(['check', '{config}'])", modules) == set()


def test_a_config_without_design_loads_no_expression_language() -> None:
    """The [design] table's checks and the expression language are for configs that have one."""
    modules = ("ggstab.config.design", "ggstab.numerics.expression")
    assert loaded_after(RUN + "run(['check', 'configs/psiaki.toml'])", modules) == set()
    design = "configs/cubesat-3u-shortfall.toml"
    assert loaded_after(RUN + f"run(['check', {design!r}])", modules) == set(modules)


def test_a_plain_check_loads_no_ci_writers() -> None:
    """The JUnit XML writer is for --junit, the GitHub glue for -f github or Actions."""
    modules = ("ggstab.output.ci.junit", "ggstab.output.ci.github", "xml.etree.ElementTree")
    code = RUN + "import os\nos.environ.pop('GITHUB_STEP_SUMMARY', None)\n"
    assert loaded_after(code + "run(['check', 'configs/psiaki.toml'])", modules) == set()
    junit = "os.path.join(tempfile.mkdtemp(), 'j.xml')"
    with_junit = f"import tempfile\nrun(['check', 'configs/psiaki.toml', '--junit', {junit}])"
    assert "ggstab.output.ci.junit" in loaded_after(code + with_junit, modules)


def test_a_sweep_without_truncnormal_loads_no_scipy() -> None:
    out = "os.path.join(tempfile.mkdtemp(), 'rows.csv')"
    for spec in ("configs/sweeps/boom-length.toml", "configs/sweeps/mc-inertia-5pct.toml"):
        code = RUN + f"import tempfile, os\nrun(['sweep', {spec!r}, '--out', {out}, '-q'])"
        assert "scipy" not in loaded_after(code), spec


def test_only_simulations_load_numba() -> None:
    """The compiled integrator is the simulation's: a linear sweep starts without numba."""
    out = "os.path.join(tempfile.mkdtemp(), 'rows.csv')"
    spec = "configs/sweeps/boom-length.toml"
    linear = f"import tempfile, os\nrun(['sweep', {spec!r}, '--out', {out}, '-q'])"
    assert "numba" not in loaded_after(RUN + linear)
    simulated = "run(['simulate', 'configs/psiaki.toml', '--orbits', '1', '-f', 'json'])"
    assert "numba" in loaded_after(RUN + simulated)


def test_default_map_does_not_load_configs_sweeps_or_scipy() -> None:
    out = "os.path.join(tempfile.mkdtemp(), 'm.png')"
    code = RUN + f"import tempfile, os\nrun(['map', '-q', '-o', {out}])"
    # No pydantic: nothing is validated, and Typer's coercion is skipped for a file name
    # and the defaults (ggstab.cli.coercion).
    assert loaded_after(code) == {"numpy", "matplotlib"}


def test_the_environment_imports_its_libraries_only_when_called() -> None:
    """pymsis, ppigrf (and its pandas) and sgp4 load inside the functions that use them."""
    libraries = ("pandas", "pymsis", "ppigrf", "sgp4")
    modules = "atmosphere", "geomagnetic", "solar_activity", "tle"
    code = "\n".join(f"import ggstab.environment.{m}" for m in modules)
    assert loaded_after(code, libraries) == set()
    field = code + "\nimport numpy as np\nfrom ggstab.environment.geomagnetic import field_ecef_T"
    field += "\nfield_ecef_T(np.datetime64('2020-01-01'), np.array([7e6, 0, 0]))"
    assert loaded_after(field, libraries) == {"pandas", "ppigrf"}


def test_public_api_is_light() -> None:
    assert loaded_after("import ggstab") == set()
    assert loaded_after("import ggstab; ggstab.classify(k_R=0.5, k_Y=0.7)") == {"numpy"}


def _import_graph() -> dict[str, set[str]]:
    """Every ggstab module and the ggstab modules it imports (lazy and typing-only too)."""
    import grimp

    graph = grimp.build_graph("ggstab")
    return {m: set(graph.find_modules_directly_imported_by(m)) for m in graph.modules}


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan, iteratively)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph[child]))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return found


def test_cycle_finder_finds_a_circle() -> None:
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}, "e": set()}
    assert _cycles(graph) == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_circles_inside_the_package() -> None:
    """No two modules import each other, even lazily or for typing (cli/map <-> map_eccentric,
    sweep/paths <-> sweep/spec were such circles)."""
    assert _cycles(_import_graph()) == []


def test_numerics_is_the_lowest_floor() -> None:
    """numerics imports nothing of ggstab; the physics core may use it (core/eccentric's RK4)."""
    graph = _import_graph()
    numerics = {m for m in graph if m.startswith("ggstab.numerics")}
    assert numerics >= {
        "ggstab.numerics.compiled",
        "ggstab.numerics.dop853",
        "ggstab.numerics.dop853_tableau",
        "ggstab.numerics.rk4",
        "ggstab.numerics.tones",
        "ggstab.numerics.growth",
    }
    for m in numerics:
        assert graph[m] <= numerics, (m, graph[m] - numerics)
    assert "ggstab.numerics.rk4" in graph["ggstab.core.eccentric.pitch"]


def test_no_module_imports_scipy_integrate() -> None:
    """DOP853 keeps its own cited table (numerics/dop853_tableau.py), not scipy's private one."""
    import ast

    offenders = []
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = (
                [a.name for a in node.names]
                if isinstance(node, ast.Import)
                else [node.module or ""]
                if isinstance(node, ast.ImportFrom)
                else []
            )
            if any(n == "scipy.integrate" or n.startswith("scipy.integrate.") for n in names):
                offenders.append(str(path.relative_to(PACKAGE)))
    assert offenders == []


#: Module names used twice in the package (config/load, sweep/load...), counted by the
#: architecture review; no new ones: a name should say which module it is.
#: core/rigid/margin.py and core/gyrostat/margin.py: the same concept on two floors of the
#: physics, as the agreed layout names them.
KNOWN_DUPLICATE_NAMES = {"linear.py", "load.py", "orbit.py", "run.py", "schema.py", "margin.py"}


def test_no_new_duplicate_module_names() -> None:
    names = [p.name for p in PACKAGE.rglob("*.py") if p.name != "__init__.py"]
    duplicates = {n for n in names if names.count(n) > 1}
    assert duplicates <= KNOWN_DUPLICATE_NAMES, duplicates - KNOWN_DUPLICATE_NAMES


def test_cli_holds_no_physics_or_resource_probing() -> None:
    """cli/ parses, calls and formats: no /proc, no resource limits, no numpy."""
    for path in (PACKAGE / "cli").rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        assert "/proc/" not in text and "import resource" not in text, path
        assert "import numpy" not in text, path
