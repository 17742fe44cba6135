"""Design variables in a sweep: ``design.<name>`` moves every number ``[design.set]`` derives.

Authorities: the same study written by hand as a zip of the derived numbers (what a
coupled study took before design variables), and the crossings of a rod's length
solved by hand (tests/sweep/test_sweep.py) reached through a nonlinear relation.
"""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers import CONFIGS, REPO, ROD_BASE, write

from ggstab.errors import ConfigError
from ggstab.output.sweep.sweep_json import summary_record
from ggstab.sweep.chunks import compute
from ggstab.sweep.load import load_spec
from ggstab.sweep.paths import resolve
from ggstab.sweep.run import run_sweep
from ggstab.sweep.sampling import case_values

SHORTFALL = CONFIGS / "cubesat-3u-shortfall.toml"
BOOM = "spacecraft.components.boom"
TIP = "spacecraft.components.tip"
#: The columns a coupled study and its hand-zipped twin must agree on.
VERDICT = ("valid", "I1_kg_m2", "I2_kg_m2", "I3_kg_m2", "margin", "stable", "region_code")


def _spec(tmp_path: Path, body: str, base: Path = SHORTFALL, name: str = "s.toml") -> Path:
    return write(tmp_path, name, f'[sweep]\nbase = "{base.as_posix()}"\n{body}')


#: The same spacecraft with its boom placed by hand: a rod (0.05 kg/m, centred half-way up)
#: and a point tip at its end, the numbers a zip of four paths must move together.
ROD_AND_TIP = """
[spacecraft]
name = "3U with a 2 m boom, as a design"

[[spacecraft.components]]
name = "bus"
shape = "box"
mass_kg = 4.0
size_m = [0.10, 0.10, 0.34]

[[spacecraft.components]]
name = "panel +x"
shape = "plate"
mass_kg = 0.15
size_m = [0.30, 0.34]
orientation_deg = [0.0, 0.0, 90.0]
position_m = [0.20, 0.0, 0.0]

[[spacecraft.components]]
name = "panel -x"
shape = "plate"
mass_kg = 0.15
size_m = [0.30, 0.34]
orientation_deg = [0.0, 0.0, 90.0]
position_m = [-0.20, 0.0, 0.0]

[[spacecraft.components]]
name = "boom"
shape = "rod"
mass_kg = 0.10                   # 0.05 kg/m over the deployed length
length_m = 2.0
position_m = [0.0, 0.0, 1.17]    # centre: bus top (0.17) + length / 2

[[spacecraft.components]]
name = "tip"
shape = "point"
mass_kg = 0.20
position_m = [0.0, 0.0, 2.17]    # bus top + length

[orbit]
altitude_km = 550.0
"""


def test_the_shipped_monte_carlo_equals_the_hand_zipped_sweep(tmp_path: Path) -> None:
    spec = load_spec(REPO / "configs" / "sweeps" / "3u-boom-shortfall.toml")
    n = 500
    values, cols = compute(spec, 0, n)
    s = values["design.shortfall"]
    assert s.min() >= 0.0 and s.max() <= 0.3 and s.std() > 0.05  # the draws spread
    deployed = 2.0 * (1.0 - s)
    np.testing.assert_allclose(values[f"{BOOM}.length_m"], deployed, rtol=1e-15)
    # The same cases by hand: the rod's length, mass and centre and the tip written
    # out and swept together (what a coupled study took before design variables).
    columns = {
        f"{BOOM}.length_m": deployed,
        f"{BOOM}.mass_kg": 0.05 * deployed,
        f"{BOOM}.position_m[2]": 0.17 + deployed / 2.0,
        f"{TIP}.position_m[2]": 0.17 + deployed,
    }
    listed = "".join(
        f'[[sweep.parameters]]\npath = "{k}"\nvalues = [{", ".join(repr(float(x)) for x in v)}]\n'
        for k, v in columns.items()
    )
    plain = write(tmp_path, "rod-and-tip.toml", ROD_AND_TIP)
    zipped = load_spec(_spec(tmp_path, f'mode = "zip"\n{listed}', plain, "zip.toml"))
    _, hand = compute(zipped, 0, n)
    for name in VERDICT:
        np.testing.assert_allclose(cols[name], hand[name], rtol=1e-12, err_msg=name)
    assert cols["valid"].all() and cols["stable"].all()
    # A shorter boom is less stiff: the roll inertia falls with the shortfall.
    order = np.argsort(s)
    assert np.all(np.diff(cols["I1_kg_m2"][order]) <= 0.0)


def test_a_grid_of_two_variables_moves_the_number_they_derive(tmp_path: Path) -> None:
    spec = load_spec(
        _spec(
            tmp_path,
            '[[sweep.parameters]]\npath = "design.length"\nvalues = [1.0, 2.0, 4.0]\n'
            '[[sweep.parameters]]\npath = "design.shortfall"\nvalues = [0.0, 0.5, 0.75]\n',
        )
    )
    values, cols = compute(spec, 0, spec.n_cases)
    length, shortfall = values["design.length"], values["design.shortfall"]
    np.testing.assert_array_equal(values[f"{BOOM}.length_m"], length * (1 - shortfall))
    # Equal deployed lengths are the same spacecraft: (1, 0), (2, 0.5) and (4, 0.75).
    same = np.flatnonzero(values[f"{BOOM}.length_m"] == 1.0)
    assert same.tolist() == [0, 4, 8]
    assert len(set(cols["I1_kg_m2"][same].tolist())) == 1
    assert cols["I1_kg_m2"][1] != cols["I1_kg_m2"][0]  # 0.5 m is not 1 m


def test_unswept_variables_derive_the_numbers_as_written(tmp_path: Path) -> None:
    spec = load_spec(
        _spec(
            tmp_path, f'[[sweep.parameters]]\npath = "{BOOM}.tip_mass_kg"\nvalues = [0.1, 0.3]\n'
        )
    )
    values = case_values(spec, 0, 2)
    np.testing.assert_array_equal(values[f"{BOOM}.length_m"], [2.0, 2.0])
    assert [p.text for p in spec.paths] == [f"{BOOM}.tip_mass_kg", f"{BOOM}.length_m"]


def test_a_design_variable_is_a_path_of_any_real_value() -> None:
    from ggstab.config import load_case

    base = load_case(SHORTFALL)
    path = resolve(base, "design.shortfall")
    assert (path.target, path.base_value, path.positive, path.bounds) == (
        ("design", "shortfall"),
        0.0,
        False,
        None,
    )
    with pytest.raises(ValueError, match=re.escape('did you mean "design.shortfall"')):
        resolve(base, "design.shortfal")


ROD_DESIGN = ROD_BASE + '[design.variables]\na = 1.0\n[design.set]\n"{target}" = "{text}"\n'


def test_crossings_are_located_with_the_derived_numbers_between_cases(tmp_path: Path) -> None:
    # L = a^2: the rod's crossings at L = sqrt(7.2) and L = 4 (solved by hand in
    # test_sweep.py) are at a = 7.2^(1/4) and a = 2; interpolating L linearly between
    # two cases, instead of deriving it from a, would put them elsewhere.
    write(tmp_path, "base.toml", ROD_DESIGN.format(target=f"{BOOM}.length_m", text="a**2"))
    spec = write(
        tmp_path,
        "spec.toml",
        '[sweep]\nbase = "base.toml"\n[[sweep.parameters]]\npath = "design.a"\n'
        "range = { start = 1.0, stop = 2.8, num = 7 }\n",
    )
    summary = summary_record(run_sweep(load_spec(spec)))
    at = [c["at"] for c in summary["crossings"]]
    assert len(at) == 2
    assert at[0]["design.a"] == pytest.approx(7.2**0.25, abs=5e-8)
    assert at[1]["design.a"] == pytest.approx(2.0, abs=5e-8)
    for point in at:
        assert point[f"{BOOM}.length_m"] == point["design.a"] ** 2


def test_a_derived_number_the_config_would_refuse_is_an_invalid_case(tmp_path: Path) -> None:
    write(
        tmp_path,
        "base.toml",
        ROD_DESIGN.format(target=f"{BOOM}.mass_kg", text="sqrt(a) * (a - 0.5) * 2"),
    )
    spec = load_spec(
        write(
            tmp_path,
            "spec.toml",
            '[sweep]\nbase = "base.toml"\n[[sweep.parameters]]\npath = "design.a"\n'
            "values = [-1.0, 0.25, 0.5, 1.0, 1e308]\n",
        )
    )
    values, cols = compute(spec, 0, 5)
    mass = values[f"{BOOM}.mass_kg"]
    assert math.isnan(mass[0]) and mass[1] < 0 and mass[2] == 0 and math.isnan(mass[4])
    assert cols["valid"].tolist() == [False, False, False, True, False]
    assert cols["region_code"][0] == cols["region_code"][1]  # nonphysical, as refused


def test_a_derived_ring_damping_of_the_wrong_sign_is_invalid(tmp_path: Path) -> None:
    base = (
        "[spacecraft]\ninertia_kg_m2 = [95.0, 110.0, 20.0]\n[orbit]\naltitude_km = 500\n"
        '[[damper]]\nkind = "ring"\naxis = "b2"\ninertia_kg_m2 = 0.1\ndamping_N_m_s = 0.01\n'
        '[design.variables]\nc = 0.01\n[design.set]\n"damper[0].damping_N_m_s" = "c"\n'
    )
    write(tmp_path, "base.toml", base)
    spec = load_spec(
        write(
            tmp_path,
            "spec.toml",
            '[sweep]\nbase = "base.toml"\n[[sweep.parameters]]\npath = "design.c"\n'
            "values = [-0.01, 0.0, 0.02]\n",
        )
    )
    _, cols = compute(spec, 0, 3)
    assert cols["valid"].tolist() == [False, True, True]


def _load_issues(path: Path) -> tuple[str, list[str]]:
    with pytest.raises(ConfigError) as info:
        load_spec(path)
    return info.value.source, [str(i) for i in info.value.issues]


def test_the_base_must_be_the_design_at_its_variables(tmp_path: Path) -> None:
    text = SHORTFALL.read_text().replace("shortfall = 0.0 ", "shortfall = 0.05")
    base = write(tmp_path, "base.toml", text)
    source, issues = _load_issues(
        _spec(tmp_path, '[[sweep.parameters]]\npath = "design.length"\nvalues = [1, 2]\n', base)
    )
    assert source == str(base)
    assert issues[0] == (
        f'design.set."{BOOM}.length_m": {BOOM}.length_m is 2 as written, but "length * (1 - '
        'shortfall)" gives 1.9 at length = 2, shortfall = 0.05: write 1.9 there (the file as '
        "written is the design at its variables' values), or change the variables or the "
        "expression"
    )
    assert len(issues) == 1


def test_targets_must_be_numbers_a_sweep_may_vary_once(tmp_path: Path) -> None:
    text = SHORTFALL.read_text() + (
        '"spacecraft.components[3].length_m" = "length"\n'
        '"design.length" = "2"\n'
        '"orbit.inclination_deg" = "97"\n'
        '"spacecraft.components.boom.lenght_m" = "2"\n'
        '"spacecraft.components.bus.mass_kg" = "4 + 0 * exp(1000) * shortfall"\n'
    )
    base = write(tmp_path, "base.toml", text)
    _, issues = _load_issues(
        _spec(tmp_path, '[[sweep.parameters]]\npath = "design.length"\nvalues = [1, 2]\n', base)
    )
    assert issues == [
        f'design.set."spacecraft.components[3].length_m": {BOOM}.length_m is set already by '
        f'"{BOOM}.length_m"',
        'design.set."design.length": design.length is a design variable: [design.set] derives '
        "numbers of the file from the variables, not variables from each other",
        'design.set."orbit.inclination_deg": "orbit.inclination_deg" is a number of the '
        "pointing budget, but the base names no disturbance ([aero], [srp], [magnetic] or "
        "[[surface]]): nothing would use it ([design.set] sets numbers of this file)",
        issues[3],
        'design.set."spacecraft.components.bus.mass_kg": "4 + 0 * exp(1000) * shortfall" is nan '
        "at length = 2, shortfall = 0: no number",
    ]
    assert issues[3].startswith(
        'design.set."spacecraft.components.boom.lenght_m": unknown path '
        f'"{BOOM}.lenght_m"; did you mean "{BOOM}.length_m"?'
    )


def test_a_swept_target_is_refused_naming_the_variables(tmp_path: Path) -> None:
    _, issues = _load_issues(
        _spec(tmp_path, f'[[sweep.parameters]]\npath = "{BOOM}.length_m"\nvalues = [1, 2]\n')
    )
    assert issues == [
        f"sweep.parameters[0].path: {BOOM}.length_m is set by [design.set] from "
        '"length * (1 - shortfall)"; vary the variable (design.length or design.shortfall)'
    ]


def test_an_inline_base_names_its_design_keys_under_base(tmp_path: Path) -> None:
    spec = write(
        tmp_path,
        "s.toml",
        '[sweep]\n[[sweep.parameters]]\npath = "design.x"\nvalues = [1, 2]\n'
        "[base.spacecraft]\ninertia_kg_m2 = [95.0, 110.0, 20.0]\n"
        "[base.design.variables]\nx = 1.0\n"
        '[base.design.set]\n"spacecraft.inertia_kg_m2[2]" = "20 * x + 1"\n',
    )
    source, issues = _load_issues(spec)
    assert source == str(spec)
    assert issues[0].startswith(
        'base.design.set."spacecraft.inertia_kg_m2[2]": spacecraft.inertia_kg_m2[2] is 20 as '
        'written, but "20 * x + 1" gives 21 at x = 1: write 21 there'
    )


def test_the_json_summary_names_the_derived_numbers() -> None:
    spec = load_spec(REPO / "configs" / "sweeps" / "3u-boom-shortfall.toml")
    record = summary_record(run_sweep(spec))
    assert record["derived"] == [
        {"path": f"{BOOM}.length_m", "base_value": 2.0, "expression": "length * (1 - shortfall)"}
    ]
    assert set(record["worst_case"]["values"]) == {"design.shortfall", f"{BOOM}.length_m"}


def test_the_digest_of_a_spec_with_relations_is_the_same_in_every_process() -> None:
    # An expression's variables are a set, whose order follows str hashing: the digest
    # must not (provenance.spec_digest sorts them).
    code = (
        "from ggstab.sweep.load import load_spec\n"
        "from ggstab.sweep.provenance import spec_digest\n"
        "print(spec_digest(load_spec('configs/sweeps/3u-boom-shortfall.toml')))"
    )
    digests = {
        subprocess.run(
            [sys.executable, "-c", code],
            capture_output=True,
            text=True,
            check=True,
            cwd=REPO,
            env={**os.environ, "PYTHONHASHSEED": seed, "PYTHONPATH": str(REPO)},
        ).stdout
        for seed in ("1", "5")  # two orders of {"length", "shortfall"}
    }
    assert len(digests) == 1
