"""The optimum's config: the base as written with the optimum's values, loadable by check."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import numpy as np
import pytest
from design_results import BASE, LENGTH, TIP, problem

from ggstab.config.load import load_case
from ggstab.output.design.optimum_config import (
    base_document,
    header,
    optimum_config_text,
    slots,
    unwritable,
)
from ggstab.sweep.derived import with_derived
from ggstab.sweep.variants import mass_model


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "optimum.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_the_written_config_has_the_evaluated_optimums_tensor(tmp_path: Path) -> None:
    p = problem(tmp_path)
    values = {TIP: 0.3125, LENGTH: 1.0625}
    text = optimum_config_text(p, base_document(p), values)
    case = load_case(_write(tmp_path, text))
    columns = with_derived(p.spec, {k: np.array([v]) for k, v in values.items()})
    evaluated = mass_model(p.spec, columns, 1).tensor[0]
    np.testing.assert_allclose(case.spacecraft.inertia_tensor_kg_m2, evaluated, rtol=1e-12)
    # And against the base edited by hand (a separate route to the same file).
    by_hand = BASE.replace("mass_kg = 0.2", "mass_kg = 0.3125").replace(
        "length_m = 0.5", "length_m = 1.0625"
    )
    hand = tmp_path / "hand.toml"
    hand.write_text(by_hand, encoding="utf-8")
    np.testing.assert_allclose(
        case.spacecraft.inertia_tensor_kg_m2,
        load_case(hand).spacecraft.inertia_tensor_kg_m2,
        rtol=1e-15,
    )


def test_everything_else_is_as_the_base_wrote_it(tmp_path: Path) -> None:
    p = problem(tmp_path)
    data = base_document(p)
    text = optimum_config_text(p, data, {TIP: 0.25, LENGTH: 0.75})
    written = tomllib.loads(text)
    expected = tomllib.loads(BASE)
    expected["spacecraft"]["components"][2]["mass_kg"] = 0.25
    expected["spacecraft"]["components"][1]["length_m"] = 0.75
    assert written == expected
    assert data == tomllib.loads(BASE)  # the base's data is not changed


def test_the_header_names_the_design_and_its_values(tmp_path: Path) -> None:
    p = problem(tmp_path, name="sizing\n[spacecraft]\nname = 'injected'")
    text = optimum_config_text(p, base_document(p), {TIP: 0.25, LENGTH: 0.75})
    head = text.split("\n\n", 1)[0].splitlines()
    assert all(line.startswith("#") for line in head)
    assert "sizing\\n[spacecraft]" in head[0]  # a name's line break is shown, not obeyed
    assert f"#   {TIP} = 0.25" in head
    assert tomllib.loads(text)["spacecraft"]["name"] == "3U boom"


def test_an_inline_base_is_read_from_the_spec(tmp_path: Path) -> None:
    p = problem(tmp_path)
    inline = tmp_path / "inline.toml"
    inline.write_text(
        '[sweep]\nname = "x"\nmode = "zip"\n'
        + BASE.replace("[spacecraft]", "[base.spacecraft]")
        .replace("[[spacecraft.", "[[base.spacecraft.")
        .replace("[orbit]", "[base.orbit]"),
        encoding="utf-8",
    )
    from dataclasses import replace

    from ggstab.config.load import case_from_dict

    base = case_from_dict(tomllib.loads(BASE), str(inline))
    p = replace(p, spec=replace(p.spec, base=base), source=str(inline))
    assert base_document(p) == tomllib.loads(BASE)
    # The header names the spec's [base] table, not the spec as if it were a config.
    assert "from its base table [base] of the spec:" in header(p, {})


@pytest.mark.parametrize(
    ("text", "found"),
    [
        ("spacecraft.components.panel +x.mass_kg", ("panel +x", "mass_kg")),
        ("spacecraft.components.panel +x long.position_m[2]", ("panel +x long", 2)),
        ("spacecraft.components.component-4.mass_kg", (None, "mass_kg")),
        ("damper.damper-2.damping_N_m_s", (None, "damping_N_m_s")),
        ("damper.roll.inertia_kg_m2", ("roll", "inertia_kg_m2")),
    ],
)
def test_tables_are_found_by_name_or_default_name(text: str, found: tuple[object, ...]) -> None:
    data = tomllib.loads(
        """
[spacecraft]
[[spacecraft.components]]
name = "panel +x"
mass_kg = 1.0
[[spacecraft.components]]
name = "panel +x long"
mass_kg = 2.0
position_m = [0.0, 0.0, 3.0]
[[spacecraft.components]]
name = "bus"
mass_kg = 3.0
[[spacecraft.components]]
mass_kg = 4.0
[[damper]]
name = "roll"
inertia_kg_m2 = 0.1
[[damper]]
damping_N_m_s = 1e-6
"""
    )
    ((container, key),) = slots(data, text)
    name, last = found
    assert key == last
    if isinstance(key, int):
        assert container == [0.0, 0.0, 3.0]
    else:
        assert container.get("name") == name


def test_an_off_diagonal_product_of_inertia_is_written_at_both_entries() -> None:
    data = {
        "spacecraft": {"inertia_tensor_kg_m2": [[3.0, 0.1, 0.0], [0.1, 4.0, 0.0], [0, 0, 2.0]]}
    }
    found = slots(data, "spacecraft.inertia_tensor_kg_m2[0][1]")
    assert [(c, k) for c, k in found] == [
        (data["spacecraft"]["inertia_tensor_kg_m2"][0], 1),
        (data["spacecraft"]["inertia_tensor_kg_m2"][1], 0),
    ]


def test_a_wheel_the_base_lacks_is_added_at_the_optimums_momentum() -> None:
    data: dict[str, object] = {"spacecraft": {}}
    ((container, key),) = slots(data, "wheel.momentum_N_m_s")
    assert data["wheel"] is container and key == "momentum_N_m_s"


@pytest.mark.parametrize(
    ("data", "text", "needle"),
    [
        (
            {"orbit": {"period_min": 95.0}},
            "orbit.altitude_km",
            "no key altitude_km (it gives period_min)",
        ),
        (
            {"damper": [{"name": "r", "axis": "b1"}]},
            "damper.r.axis[0]",
            "axis as 'b1', not a list of numbers",
        ),
        ({"spacecraft": {}}, "simulation.angles_deg[0]", "the design spec's [simulation]"),
        ({"spacecraft": {}}, "design.shortfall", "[design.variables] has no shortfall"),
        (
            {"spacecraft": {"components": []}},
            "spacecraft.components.boom.length_m",
            "no component",
        ),
    ],
)
def test_a_key_the_base_writes_otherwise_is_refused_saying_what_it_writes(
    data: dict[str, object], text: str, needle: str
) -> None:
    from ggstab.output.design.optimum_config import Unwritable

    with pytest.raises(Unwritable, match=re.escape(needle)):
        slots(data, text)


def test_unwritable_names_every_variable_at_once(tmp_path: Path) -> None:
    p = problem(tmp_path)
    data = base_document(p)
    del data["spacecraft"]["components"][1]["length_m"]
    del data["spacecraft"]["components"][2]["mass_kg"]
    found = unwritable(p, data)
    assert [f.split(":")[0] for f in found] == [TIP, LENGTH]
    assert unwritable(p, base_document(p)) == []


DESIGNED = (
    BASE
    + """
[design.variables]
shortfall = 0.0
[design.set]
"spacecraft.components[2].mass_kg" = "0.2 * (1 + shortfall)"
"""
)


def test_derived_numbers_follow_the_optimums_design_variables(tmp_path: Path) -> None:
    from dataclasses import replace

    from ggstab.design.problem import Variable
    from ggstab.sweep.paths import NumericPath

    p = problem(tmp_path, base=DESIGNED, paths=(LENGTH,), bounds=((0.1, 1.5),))
    shortfall = NumericPath("design.shortfall", ("design", "shortfall"), 0.0, False)
    p = replace(p, variables=(*p.variables, Variable(shortfall, -0.2, 0.0)))
    data = base_document(p)
    assert unwritable(p, data) == []
    text = optimum_config_text(p, data, {LENGTH: 0.8, "design.shortfall": -0.125})
    written = tomllib.loads(text)
    assert written["design"]["variables"] == {"shortfall": -0.125}
    assert written["design"]["set"] == tomllib.loads(DESIGNED)["design"]["set"]
    tip = written["spacecraft"]["components"][2]
    assert tip["name"] == "tip" and tip["mass_kg"] == 0.2 * (1 - 0.125)
    assert load_case(_write(tmp_path, text)).design is not None


def test_arrays_of_numbers_stay_on_one_line_and_everything_reads_back() -> None:
    from ggstab.output.design.optimum_config import _inline_arrays

    data = {
        "spacecraft": {
            "name": 'odd "[\n    1,\n]" name',
            "inertia_tensor_kg_m2": [[3.0, -0.1, 0.0], [-0.1, 4.0, 1e-05], [0.0, 1e-05, 2.0]],
            "axes": ["b1", "b2"],
        },
        "orbit": {"epoch": tomllib.loads("t = 2026-06-21T12:00:00Z")["t"], "inf": float("inf")},
        "list": [float("-inf"), 1, -2],
    }
    import tomli_w

    text = _inline_arrays(tomli_w.dumps(data))
    assert tomllib.loads(text) == data
    assert "[3.0, -0.1, 0.0]," in text and "list = [-inf, 1, -2]" in text
    assert 'axes = [\n    "b1",' in text  # strings are left as tomli_w writes them
