"""One rule for one body: check and sweep agree, moments are never altered, one body test.

Regression tests for moments that were averaged (near-equal moments reported as
critical), slender tensors refused with a contradictory message while the same
principal moments were accepted, and small config defects (an empty body name
becoming Earth, too few digits in the triangle-inequality message, --traceback after
the command, tested with the CLI's other exit-code tests).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers import PSIAKI, write
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from ggstab.assess import analyze
from ggstab.config import load_case
from ggstab.core.gyrostat.verdict import Stability
from ggstab.core.rigid.regions import Region
from ggstab.errors import ConfigError
from ggstab.sweep.evaluate import evaluate
from ggstab.sweep.load import load_spec


def principal_config(moments: list[float], attitude: tuple[str, str, str] = ("b1", "b2", "b3")):
    along, normal, radial = attitude
    return (
        "[spacecraft]\n"
        f"inertia_kg_m2 = [{', '.join(repr(float(m)) for m in moments)}]\n"
        f'[attitude]\nalong_track = "{along}"\norbit_normal = "{normal}"\nradial = "{radial}"\n'
    )


def tensor_config(tensor: np.ndarray) -> str:
    rows = ", ".join("[" + ", ".join(repr(float(v)) for v in row) + "]" for row in tensor)
    return f"[spacecraft]\ninertia_tensor_kg_m2 = [{rows}]\n"


@pytest.mark.parametrize(
    ("moments", "k_R"),
    [
        ([1.0, 1.0000000005, 1e-6], 5.0e-4),  # a rod: its verdict hangs on I2 - I1
        ([1.0, 1.000000000999, 0.5], 1.998e-9),  # just outside the 1e-9 critical band
    ],
)
def test_near_equal_moments_are_used_exactly_as_given(
    tmp_path: Path, moments: list[float], k_R: float
) -> None:
    for text in (principal_config(moments), tensor_config(np.diag(moments))):
        a = analyze(load_case(write(tmp_path, "rod.toml", text)))
        assert a.moments_kg_m2.tolist() == moments
        assert a.k_R == pytest.approx(k_R, rel=1e-6)
        assert a.region.code == Region.LAGRANGE
        assert all(m.growth_rate_over_omega == 0.0 for m in a.modes)
        assert min(m.frequency_over_omega for m in a.modes) > 0.0


def test_rotated_tensor_keeps_its_near_equal_moments(tmp_path: Path) -> None:
    moments = np.array([1.0, 1.0000000005, 1e-6])
    c, s = np.cos(0.3), np.sin(0.3)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])  # about b3: b1, b2 mix
    a = analyze(
        load_case(write(tmp_path, "rod.toml", tensor_config(rot @ np.diag(moments) @ rot.T)))
    )
    # Eigenvalues carry round-off of ~1e-16 of the largest moment, not 5e-10.
    np.testing.assert_allclose(np.sort(a.moments_kg_m2), np.sort(moments), rtol=0, atol=1e-14)
    assert a.region.code == Region.LAGRANGE


def test_slender_bodies_follow_one_rule_whatever_the_form(tmp_path: Path) -> None:
    principal = [100.0, 1e-10, 100.0]
    forms = {
        "inertia_kg_m2": principal_config(principal),
        "inertia_tensor_kg_m2": tensor_config(np.diag([1e-10, 100.0, 100.0])),
    }
    for key, text in forms.items():
        with pytest.raises(ConfigError) as info:
            load_case(write(tmp_path, "thin.toml", text))
        (issue,) = info.value.issues
        assert issue.key == f"spacecraft.{key}"
        assert "the smallest is 1e-12 of the largest" in issue.message
        assert "must exceed 1e-12 of the largest" in issue.message
        assert "not positive definite" not in issue.message
    # Just above the floor, both forms are accepted.
    for text in (
        principal_config([100.0, 2e-10, 100.0]),
        tensor_config(np.diag([2e-10, 100, 100])),
    ):
        load_case(write(tmp_path, "thin.toml", text))


def test_sweep_applies_the_same_body_rule(tmp_path: Path) -> None:
    base = write(tmp_path, "base.toml", principal_config([100.0, 50.0, 100.0]))
    spec = write(
        tmp_path,
        "s.toml",
        f'[sweep]\nbase = "{base.name}"\nmode = "zip"\n'
        '[[sweep.parameters]]\npath = "spacecraft.inertia_kg_m2[1]"\n'
        "values = [1e-10, 2e-10, 50.0]\n",
    )
    values = np.array([1e-10, 2e-10, 50.0])
    cols = evaluate(load_spec(spec), {"spacecraft.inertia_kg_m2[1]": values})
    assert cols["valid"].tolist() == [False, True, True]


# --- check and sweep: one function, so one row for one case -------------------------

# I1 = b + c, I2 = a + c, I3 = a + b with a, b, c the second moments of the mass
# along each axis (> 0): every such triple is a real body, and only those are.
second_moments = st.lists(st.floats(0.5, 500.0), min_size=3, max_size=3)
attitudes = st.permutations(["b1", "b2", "b3"])


def body(abc: list[float]) -> list[float]:
    a, b, c = abc
    m = [b + c, a + c, a + b]
    assume(len(set(m)) == 3)
    return m


def _bits(x: object) -> bytes:
    """The bytes of a value: equal bits, not merely equal numbers (-0.0 != 0.0 here)."""
    return np.ascontiguousarray(np.asarray(x)).tobytes()


def _compare(a, cols) -> None:  # type: ignore[no-untyped-def]
    """Check's analysis and the sweep's one row hold the same bits for every number."""
    assert cols["valid"][0]
    assert _bits(a.moments_kg_m2) == _bits([cols[f"I{n}_kg_m2"][0] for n in (1, 2, 3)])
    for name in ("k_R", "k_Y", "k_P", "margin"):
        assert _bits(getattr(a, name)) == _bits(cols[name][0]), name
    assert int(a.region.code) == int(cols["region_code"][0])
    assert a.stable == bool(cols["stable"][0])
    for m in a.modes:
        stem = m.name.replace("-", "_")
        assert _bits(m.frequency_over_omega) == _bits(cols[f"{stem}_frequency_over_omega"][0])
    if "growth_over_omega" in cols:
        assert _bits(a.growth_over_omega) == _bits(cols["growth_over_omega"][0])
        assert a.stability == Stability(int(cols["stability_code"][0])).identifier
        assert a.damping_robust == bool(cols["damping_robust"][0])


def _one_case_sweep(tmp_path: Path, config: str, path: str):  # type: ignore[no-untyped-def]
    base = write(tmp_path, "base.toml", config)
    spec = load_spec(
        write(
            tmp_path,
            "s.toml",
            f'[sweep]\nbase = "{base.name}"\nmode = "zip"\n'
            f'[[sweep.parameters]]\npath = "{path}"\nvalues = [0.5]\n',
        )
    )
    (param,) = spec.parameters
    # The base value itself, as the one case: the sweep's body is the config's body.
    return analyze(load_case(base)), evaluate(
        spec, {param.path.text: np.array([param.path.base_value])}
    )


@given(abc=second_moments, att=attitudes)
def test_check_and_sweep_agree_on_principal_moments(tmp_path_factory, abc, att) -> None:  # type: ignore[no-untyped-def]
    m = body(abc)
    tmp = tmp_path_factory.mktemp("p")
    a, cols = _one_case_sweep(tmp, principal_config(m, tuple(att)), "spacecraft.inertia_kg_m2[0]")
    _compare(a, cols)


@given(
    abc=second_moments,
    angles=st.lists(st.integers(-3000, 3000).map(lambda i: i / 1000), min_size=3, max_size=3),
)
def test_check_and_sweep_agree_on_full_tensors(tmp_path_factory, abc, angles) -> None:  # type: ignore[no-untyped-def]
    m = body(abc)
    a1, a2, a3 = angles
    rx = np.array([[1, 0, 0], [0, np.cos(a1), -np.sin(a1)], [0, np.sin(a1), np.cos(a1)]])
    ry = np.array([[np.cos(a2), 0, np.sin(a2)], [0, 1, 0], [-np.sin(a2), 0, np.cos(a2)]])
    rz = np.array([[np.cos(a3), -np.sin(a3), 0], [np.sin(a3), np.cos(a3), 0], [0, 0, 1]])
    r = rz @ ry @ rx
    t = r @ np.diag(m) @ r.T
    t = (t + t.T) / 2.0
    tmp = tmp_path_factory.mktemp("t")
    a, cols = _one_case_sweep(tmp, tensor_config(t), "spacecraft.inertia_tensor_kg_m2[0][0]")
    _compare(a, cols)


@pytest.mark.slow
# 30 examples, not the profile's 100 (200 in CI): each builds a damped gyrostat's margin
# twice (check and sweep), about 0.4 s; 30 still draw most of the 16 wheel-ring pairs.
@settings(max_examples=30)
@given(
    abc=second_moments,
    att=attitudes,
    h=st.sampled_from([0.0, 0.001, -0.02, 0.05]),
    ring=st.sampled_from([None, ("b1", 0.0), ("b3", 0.002), ("b2", 0.01)]),
)
def test_check_and_sweep_agree_with_a_wheel_and_dampers(  # type: ignore[no-untyped-def]
    tmp_path_factory, abc, att, h, ring
) -> None:
    m = body(abc)
    text = principal_config(m, tuple(att)) + "[orbit]\naltitude_km = 700.0\n"
    text += f"[wheel]\nmomentum_N_m_s = {h!r}\n"
    if ring is not None:
        axis, c = ring
        j = 0.05 * m[["b1", "b2", "b3"].index(axis)]
        text += (
            f'[[damper]]\nkind = "ring"\naxis = "{axis}"\ninertia_kg_m2 = {j!r}\n'
            f"damping_N_m_s = {c!r}\n"
        )
    a, cols = _one_case_sweep(tmp_path_factory.mktemp("w"), text, "wheel.momentum_N_m_s")
    _compare(a, cols)


# --- small config defects ----------------------------------------------------------


def test_empty_central_body_name_is_an_error_not_earth(tmp_path: Path) -> None:
    text = PSIAKI.replace("period_min = 104.71975511965977", 'body = ""\naltitude_km = 500')
    with pytest.raises(ConfigError) as info:
        load_case(write(tmp_path, "c.toml", text))
    (issue,) = info.value.issues
    assert issue.key == "orbit.body"
    assert issue.message.startswith('unknown central body ""; expected one of earth, moon, mars')


def test_triangle_message_shows_the_digits_that_matter(tmp_path: Path) -> None:
    with pytest.raises(ConfigError) as info:
        load_case(write(tmp_path, "c.toml", principal_config([5.000001, 2.0, 3.0])))
    assert "5.000001 > 2 + 3 = 5 (by 1e-06," in info.value.issues[0].message


def test_accepted_flat_plates_are_never_nonphysical(tmp_path: Path) -> None:
    """The slack on the triangle inequality stays inside the classifier's square."""
    # 95 + 20 = 115: a plate, then beyond the slack (5e-10 x 20 = 1e-8) and inside it.
    with pytest.raises(ConfigError) as info:
        load_case(write(tmp_path, "c.toml", principal_config([95.0, 115.0000000575, 20.0])))
    assert "115.0000000575 > 20 + 95 = 115 (by 5.75e-08" in info.value.issues[0].message
    for moments in ([95.0, 115.0, 20.0], [95.0, 115.000000005, 20.0], [1.0, 1.0, 2.0]):
        a = analyze(load_case(write(tmp_path, "c.toml", principal_config(moments))))
        assert all(o.region.code != Region.NONPHYSICAL for o in a.orientations), moments


@given(abc=second_moments, scale=st.sampled_from([1e-20, 1e-3, 1.0, 1e6, 1e20]))
def test_every_mass_distribution_is_a_body(abc: list[float], scale: float) -> None:
    """Moments built from positive second moments of mass are always accepted, at any scale."""
    from ggstab.core.body.physical import BodyDefect, body_defect

    a, b, c = (v * scale for v in abc)
    assert body_defect([b + c, a + c, a + b]) == BodyDefect.NONE


@given(abc=second_moments, excess=st.floats(1e-6, 10.0))
def test_no_mass_distribution_breaks_the_triangle(abc: list[float], excess: float) -> None:
    """A moment exceeding the other two by a relative 1e-6 or more is refused."""
    from ggstab.core.body.physical import BodyDefect, body_defect

    i1, i2 = abc[0] + abc[1], abc[1] + abc[2]
    assert body_defect([i1, i2, (i1 + i2) * (1.0 + excess)]) == BodyDefect.TRIANGLE
