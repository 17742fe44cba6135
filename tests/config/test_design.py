"""A config's ``[design]`` table: variables, relations, and every problem at once."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers import write

from ggstab.config import load_case
from ggstab.config.schema import MAX_DESIGN_RELATIONS, MAX_DESIGN_VARIABLES
from ggstab.errors import ConfigError

BOOM = """
[spacecraft]
name = "boom"
[[spacecraft.components]]
name = "bus"
shape = "box"
mass_kg = 4.0
size_m = [0.1, 0.1, 0.3]
[[spacecraft.components]]
name = "tip"
shape = "point"
mass_kg = 0.4
position_m = [0.0, 0.0, 1.15]
"""


def issues_of(tmp_path: Path, text: str) -> list[str]:
    path = write(tmp_path, "c.toml", text)
    with pytest.raises(ConfigError) as info:
        load_case(path)
    assert info.value.source == str(path)
    return [str(issue) for issue in info.value.issues]


def test_variables_and_compiled_relations_in_the_file_order(tmp_path: Path) -> None:
    case = load_case(
        write(
            tmp_path,
            "c.toml",
            BOOM
            + """
[design.variables]
shortfall = 0.0
tip = 0.4
[design.set]
"spacecraft.components.tip.position_m[2]" = "0.15 + 1.0 * (1 + shortfall)"
"spacecraft.components.tip.mass_kg" = "tip"
""",
        )
    )
    design = case.design
    assert design is not None
    assert design.variables == (("shortfall", 0.0), ("tip", 0.4))
    assert design.values == {"shortfall": 0.0, "tip": 0.4}
    assert [r.target for r in design.relations] == [
        "spacecraft.components.tip.position_m[2]",
        "spacecraft.components.tip.mass_kg",
    ]
    first = design.relations[0].expression
    assert first.names == {"shortfall"}
    np.testing.assert_allclose(first.evaluate({"shortfall": np.array([0.0, -0.1])}), [1.15, 1.05])
    # The numbers as written: the config is the design at its variables' values.
    assert case.spacecraft.components[1].position_m[2] == 1.15


def test_without_design_there_is_none(tmp_path: Path) -> None:
    assert load_case(write(tmp_path, "c.toml", BOOM)).design is None


def test_every_problem_of_the_table_at_once_keyed_as_toml(tmp_path: Path) -> None:
    issues = issues_of(
        tmp_path,
        BOOM
        + """
[design.variables]
shortfall = 0.0
sqrt = 1
pi = 2
"2x" = 3
lambda = 4
[design.set]
"spacecraft.components.tip.mass_kg" = "0.4 * (1 + shortfal)"
"spacecraft.components.tip.position_m[2]" = "__import__('os').system('true')"
"spacecraft.components.bus.mass_kg" = "4 +"
"spacecraft.components.bus.size_m[0]" = 0.1
"" = "1"
""",
    )
    assert issues == [
        'design.set."spacecraft.components.bus.size_m[0]": expected a string, got 0.1',
        "design.variables.sqrt: sqrt is a function of the expression language; choose another "
        "name",
        "design.variables.pi: pi is a constant of the expression language; choose another name",
        'design.variables.2x: "2x" is not a name: use ASCII letters, digits and _, not starting '
        "with a digit (e.g. shortfall, tip_mass)",
        "design.variables.lambda: lambda is a Python keyword, which an expression cannot name; "
        "choose another name",
        'design.set."spacecraft.components.tip.mass_kg": unknown variable shortfal; did you '
        "mean shortfall? (the variables: shortfall, sqrt, pi, 2x, lambda)",
        'design.set."spacecraft.components.tip.position_m[2]": "__import__(\'os\').system'
        "('true')\": a call of attribute access (a.b) at column 1: call a function by its bare "
        "name, e.g. sqrt(x)",
        'design.set."spacecraft.components.bus.mass_kg": "4 +": not an expression: invalid syntax',
        'design.set."": empty path: give the number\'s sweep path',
    ]


def test_design_problems_come_with_the_other_tables(tmp_path: Path) -> None:
    # A valid [design] checked as a whole beside another table's errors, and a bad one
    # reported beside them too.
    text = BOOM.replace("mass_kg = 4.0", "mass_kg = -4.0")
    issues = issues_of(tmp_path, text + '[design.set]\n"x" = "y"\n')
    assert any(i.startswith("spacecraft.components[0].mass_kg") for i in issues), issues
    assert (
        "design.set.x: unknown variable y (the variables: none: add them to [design.variables])"
        in issues
    )


def test_an_expression_of_no_variable_is_accepted(tmp_path: Path) -> None:
    case = load_case(write(tmp_path, "c.toml", BOOM + '[design.set]\n"x" = "2 * pi"\n'))
    assert case.design is not None and case.design.relations[0].expression.names == set()


def test_the_limits_are_counted_before_anything_is_compiled(tmp_path: Path) -> None:
    many = "\n".join(f"v{n} = {n}" for n in range(MAX_DESIGN_VARIABLES + 1))
    issues = issues_of(tmp_path, BOOM + f"[design.variables]\n{many}\n")
    assert issues[0].startswith("design.variables: ")
    assert str(MAX_DESIGN_VARIABLES) in issues[0]
    lines = "\n".join(f'"p{n}" = "1"' for n in range(MAX_DESIGN_RELATIONS + 1))
    issues = issues_of(tmp_path, BOOM + f"[design.set]\n{lines}\n")
    assert issues[0].startswith("design.set: ") and str(MAX_DESIGN_RELATIONS) in issues[0]
    long = "1" + " + 1" * 300
    issues = issues_of(tmp_path, BOOM + f'[design.set]\n"x" = "{long}"\n')
    assert issues == [
        f'design.set.x: "{long[:80]}...": 1201 characters; an expression may have at most 1000'
    ]


@pytest.mark.parametrize("value", ["inf", "nan", "true", '"0.1"', "1e31"])
def test_a_variable_is_a_finite_number(tmp_path: Path, value: str) -> None:
    issues = issues_of(tmp_path, BOOM + f"[design.variables]\nshortfall = {value}\n")
    assert len(issues) == 1 and issues[0].startswith("design.variables.shortfall: "), issues


def test_relations_are_read_by_the_documented_grammar(tmp_path: Path) -> None:
    # A flat sum as long as a designer writes it is one level, not 40 (docs/config.md).
    forty = " + ".join(["length / 40"] * 40)
    case = load_case(
        write(
            tmp_path,
            "c.toml",
            BOOM + f'[design.variables]\nlength = 1.0\n[design.set]\n"x" = "{forty}"\n',
        )
    )
    assert case.design is not None
    value = case.design.relations[0].expression.evaluate({"length": 2.0})
    np.testing.assert_allclose(value, 2.0, rtol=1e-15)
    # Python's spellings outside the grammar are refused, each where it is.
    issues = issues_of(
        tmp_path,
        BOOM
        + """
[design.variables]
length = 1.0
[design.set]
"a" = "0x10 * length"
"b" = "1_000 * length"
"c" = "length  # m"
""",
    )
    assert issues == [
        'design.set.a: "0x10 * length": a hexadecimal number 0x10 at column 1: write it in '
        "decimal, 16",
        'design.set.b: "1_000 * length": a number with underscores 1_000 at column 1: write it '
        "without them, 1000",
        'design.set.c: "length  # m": a comment (#) at column 9: an expression has none; a TOML '
        "comment may follow the string",
    ]
