"""Sweeping a ``shape = "boom"`` component: its rod and tip follow its length.

The moments are checked against the composite written out here: a bus box at the origin
and a boom from the origin up b3 of length L (rod λL centred at L/2, tip m_t at L). About
the root the boom adds m_t L² + λ L³ / 3 across itself; about the composite centre of
mass z_c = (λ L² / 2 + m_t L) / M, the transverse moments lose M z_c².
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from helpers import CONFIGS, REPO, cli, write
from scipy.optimize import brentq

from ggstab.errors import ConfigError
from ggstab.exitcodes import ExitStatus
from ggstab.sweep.evaluate import evaluate
from ggstab.sweep.load import load_spec
from ggstab.sweep.sampling import case_values

M_BUS, (A, B, C) = 20.0, (1.2, 1.0, 0.8)
PER, TIP = 0.5, 2.0
BASE = f"""
[spacecraft]
name = "boom study"
[[spacecraft.components]]
name = "bus"
shape = "box"
mass_kg = {M_BUS}
size_m = [{A}, {B}, {C}]
[[spacecraft.components]]
name = "boom"
shape = "boom"
direction = "b3"
length_m = 1.0
mass_per_length_kg_m = {PER}
tip_mass_kg = {TIP}
"""
LENGTH = "spacecraft.components.boom.length_m"


def moments(length: np.ndarray, per: float = PER, tip: float = TIP) -> np.ndarray:
    """I1, I2, I3 of the bus and the boom of length L, by hand (module docstring)."""
    rod = per * length
    total = M_BUS + rod + tip
    z = (rod * length / 2 + tip * length) / total
    across = tip * length**2 + per * length**3 / 3 - total * z**2
    return np.stack(
        [
            M_BUS / 12 * (B * B + C * C) + across,
            M_BUS / 12 * (A * A + C * C) + across,
            np.full_like(length, M_BUS / 12 * (A * A + B * B)),
        ],
        axis=-1,
    )


def spec_of(tmp_path: Path, parameters: str, base: str = BASE, head: str = "") -> Path:
    write(tmp_path, "base.toml", base)
    return write(tmp_path, "spec.toml", f'[sweep]\nbase = "base.toml"\n{head}{parameters}')


def param(path: str, body: str) -> str:
    return f'[[sweep.parameters]]\npath = "{path}"\n{body}\n'


def columns(spec_path: Path) -> dict[str, np.ndarray]:
    spec = load_spec(spec_path)
    return evaluate(spec, case_values(spec, 0, spec.n_cases), budget=False)


def got_moments(cols: dict[str, np.ndarray]) -> np.ndarray:
    return np.stack([cols[f"I{k}_kg_m2"] for k in (1, 2, 3)], axis=-1)


def test_a_length_sweep_moves_the_rod_and_the_tip(tmp_path: Path) -> None:
    lengths = np.array([0.2, 0.7, 1.0, 3.0, 6.5])
    values = f"values = [{', '.join(map(str, lengths))}]"
    cols = columns(spec_of(tmp_path, param(LENGTH, values)))
    np.testing.assert_allclose(got_moments(cols), moments(lengths), rtol=1e-13)
    assert cols["valid"].all()


def test_a_monte_carlo_of_length_moves_each_case(tmp_path: Path) -> None:
    head = 'mode = "monte-carlo"\nsamples = 200\nseed = 7\n'
    spec = load_spec(
        spec_of(tmp_path, param(LENGTH, "distribution = 'normal'\nstd = 0.8"), head=head)
    )
    values = case_values(spec, 0, spec.n_cases)
    cols = evaluate(spec, values, budget=False)
    drawn = values[LENGTH]
    assert drawn.min() < 0.0 < 1.0 < drawn.max()  # some draws are no boom at all
    ok = drawn > 0.0
    assert (cols["valid"] == ok).all()  # L <= 0 is an invalid case, not an error
    np.testing.assert_allclose(got_moments(cols)[ok], moments(drawn[ok]), rtol=1e-12)
    assert np.isnan(cols["I1_kg_m2"][~ok]).all()


def test_the_tip_and_the_mass_per_length_sweep_with_their_edges(tmp_path: Path) -> None:
    tips = np.array([0.0, 1e-30, 0.5, 4.0])
    cols = columns(
        spec_of(
            tmp_path, param("spacecraft.components.boom.tip_mass_kg", f"values = {tips.tolist()}")
        )
    )
    want = np.stack([moments(np.array(1.0), tip=t) for t in tips])
    np.testing.assert_allclose(got_moments(cols), want, rtol=1e-13)
    path = "spacecraft.components.boom.mass_per_length_kg_m"
    cols = columns(spec_of(tmp_path, param(path, "values = [0.1, 2.0]")))
    want = np.stack([moments(np.array(1.0), per=p) for p in (0.1, 2.0)])
    np.testing.assert_allclose(got_moments(cols), want, rtol=1e-13)


@pytest.mark.parametrize(
    ("path", "values", "message"),
    [
        (LENGTH, "[1.0, 0.0]", f"{LENGTH} must be > 0, but the values reach 0"),
        (
            "spacecraft.components.boom.mass_per_length_kg_m",
            "[-1.0]",
            "spacecraft.components.boom.mass_per_length_kg_m must be > 0, but the values reach -1",
        ),
        (
            "spacecraft.components.boom.tip_mass_kg",
            "[0.0, -0.5]",
            "spacecraft.components.boom.tip_mass_kg must be >= 0, but the values reach -0.5",
        ),
    ],
)
def test_grid_values_that_make_no_boom_are_refused_at_load(
    tmp_path: Path, path: str, values: str, message: str
) -> None:
    with pytest.raises(ConfigError) as info:
        load_spec(spec_of(tmp_path, param(path, f"values = {values}")))
    assert [i.message for i in info.value.issues] == [message]


def test_drawn_values_that_make_no_boom_are_invalid_cases(tmp_path: Path) -> None:
    head = 'mode = "monte-carlo"\nsamples = 100\nseed = 3\n'
    for path in ("tip_mass_kg", "mass_per_length_kg_m"):
        full = f"spacecraft.components.boom.{path}"
        spec = load_spec(
            spec_of(
                tmp_path,
                param(full, "distribution = 'uniform'\nlow = -1.0\nhigh = 1.0"),
                head=head,
            )
        )
        values = case_values(spec, 0, spec.n_cases)
        cols = evaluate(spec, values, budget=False)
        drawn = values[full]
        ok = drawn >= 0.0 if path == "tip_mass_kg" else drawn > 0.0
        assert 0 < ok.sum() < ok.size and (cols["valid"] == ok).all()


def test_a_direction_sweep_turns_the_boom_and_a_zero_direction_is_invalid(tmp_path: Path) -> None:
    # Zip b3 -> [1, 0, 1] (normalized per case) -> b1 -> 0: the boom along b1 puts its
    # moments on I2 and I3 instead of I1 and I2.
    stem = "spacecraft.components.boom.direction"
    text = param(f"{stem}[0]", "values = [0.0, 1.0, 1.0, 0.0]") + param(
        f"{stem}[2]", "values = [1.0, 1.0, 0.0, 0.0]"
    )
    cols = columns(spec_of(tmp_path, text, head='mode = "zip"\n'))
    assert cols["valid"].tolist() == [True, True, True, False]
    up = moments(np.array(1.0))
    bus = M_BUS / 12 * np.array([B * B + C * C, A * A + C * C, A * A + B * B])
    along = bus + (up - bus)[[2, 1, 0]]  # what the boom adds across b3, now across b1
    np.testing.assert_allclose(got_moments(cols)[0], up, rtol=1e-13)
    np.testing.assert_allclose(got_moments(cols)[2], along, rtol=1e-13)
    # Oblique: the moments of the tensor are a rotation's, the trace is the same.
    trace = got_moments(cols)[:3].sum(axis=-1)
    np.testing.assert_allclose(trace, up.sum(), rtol=1e-13)


def test_moving_the_root_moves_the_rod_and_the_tip_together(tmp_path: Path) -> None:
    # Two bodies a distance h apart have μ h² across the line between them (μ = m1 m2 / M,
    # the two-body parallel-axis theorem): the root moved up by s takes h to h + s.
    path = "spacecraft.components.boom.root_m[2]"
    cols = columns(spec_of(tmp_path, param(path, "values = [0.0, 0.4]")))
    boom = PER * 1.0 + TIP
    h = (PER * 1.0 * 0.5 + TIP * 1.0) / boom  # the boom's own centre above its root
    mu = M_BUS * boom / (M_BUS + boom)
    gain = mu * ((h + 0.4) ** 2 - h**2)
    np.testing.assert_allclose(
        got_moments(cols)[1] - got_moments(cols)[0], [gain, gain, 0.0], rtol=1e-12, atol=1e-13
    )


def test_a_boom_diameter_is_a_path_with_disturbances_only(tmp_path: Path) -> None:
    base = BASE + "diameter_m = 0.01\n"
    with pytest.raises(ConfigError, match="unknown path"):
        load_spec(
            spec_of(
                tmp_path, param("spacecraft.components.boom.diameter_m", "values = [0.02]"), base
            )
        )


def test_the_pointing_budget_follows_a_swept_boom(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # configs/cubesat-3u-budget.toml with its rod and tip as one boom: a sweep of the
    # length and diameter gives the budget that check gives the config written that way.
    text = (CONFIGS / "cubesat-3u-budget.toml").read_text(encoding="utf-8")
    start = text.index('[[spacecraft.components]]\nname = "boom"')
    end = text.index("[orbit]")
    table = (
        '[[spacecraft.components]]\nname = "boom"\nshape = "boom"\nroot_m = [0.0, 0.0, 0.17]\n'
        'direction = "+b3"\nlength_m = {length}\nmass_per_length_kg_m = 0.05\n'
        "tip_mass_kg = 0.2\ndiameter_m = {diameter}\n\n"
    )
    written = text[:start] + table.format(length=1.5, diameter=0.02) + text[end:]
    budget = json.loads(
        cli(capsys, "check", write(tmp_path, "short.toml", written), "--format", "json").out
    )["results"][0]["pointing_budget"]
    base = text[:start] + table.format(length=2.0, diameter=0.012) + text[end:]
    spec = load_spec(
        spec_of(
            tmp_path,
            param(LENGTH, "values = [1.5]")
            + param("spacecraft.components.boom.diameter_m", "values = [0.02]"),
            base,
        )
    )
    cols = evaluate(spec, case_values(spec, 0, spec.n_cases))
    for axis in ("roll", "pitch", "yaw"):
        assert cols[f"pointing_total_{axis}_deg"][0] == pytest.approx(
            budget["total_deg"][axis], rel=1e-12
        )


def test_the_shipped_boom_length_study_crosses_where_the_pitch_moments_meet(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # configs/cubesat-boom.toml: an 8 kg box bus (0.3, 0.2, 0.1 m), a boom from 0.05 m up
    # b3 of 0.2 kg/m with a 0.5 kg tip. Pitch is stable once I1 > I3, written out here.
    def i1_minus_i3(length: float) -> float:
        rod, tip, root = 0.2 * length, 0.5, 0.05
        total = 8.0 + rod + tip
        z = (rod * (root + length / 2) + tip * (root + length)) / total
        i1 = 8.0 / 12 * (0.2**2 + 0.1**2) + 8.0 * z**2
        i1 += (
            rod * length**2 / 12
            + rod * (root + length / 2 - z) ** 2
            + tip * (root + length - z) ** 2
        )
        return i1 - 8.0 / 12 * (0.3**2 + 0.2**2)

    r = cli(capsys, "sweep", REPO / "configs/sweeps/boom-length.toml", "-f", "json")
    s = json.loads(r.out)
    assert r.code == ExitStatus.OK
    assert s["stable_intervals"][0]["from"] == pytest.approx(
        brentq(i1_minus_i3, 0.05, 3.0), abs=5e-8
    )


def test_lengths_at_the_limits_a_config_accepts(tmp_path: Path) -> None:
    # 1e-30 m is the shortest length a config takes: the boom is its tip on the root. Past
    # 1e30 m a grid is refused at load, as the config would refuse the number.
    cols = columns(spec_of(tmp_path, param(LENGTH, "values = [1e-30]")))
    np.testing.assert_allclose(got_moments(cols), moments(np.array([1e-30])), rtol=1e-15)
    assert cols["valid"].all()
    with pytest.raises(ConfigError) as info:
        load_spec(spec_of(tmp_path, param(LENGTH, "values = [1.0, 2e30]")))
    assert [i.message for i in info.value.issues] == [
        f"{LENGTH} must be from 1e-30 to 1e30, but the values reach 2e30"
    ]
