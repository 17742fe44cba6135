"""What check says of stiffness, neutral axes and settling, in the designer's terms.

The wheel momentum advised for a neutral body is the wheel analysis' own interval
(:func:`~ggstab.core.gyrostat.wheel.stable_intervals`), and a wheel inside it does
make the body stable; the settling of a damped body is in every format, with its
number even when it is a million orbits.
"""

from __future__ import annotations

import csv
import io
import json
import math

import pytest
from helpers import CONFIGS, cli, write

from ggstab.assess.analysis import WHEEL_SEARCH, analyze
from ggstab.config import load_case
from ggstab.core.gyrostat.wheel import stable_intervals
from ggstab.core.rigid.regions import Region
from ggstab.exitcodes import ExitStatus

ORBIT = "[orbit]\naltitude_km = 500.0\n"


def _body(moments: list[float], extra: str = "") -> str:
    return f'[spacecraft]\nname = "b"\ninertia_kg_m2 = {moments}\n{ORBIT}{extra}'


def _analysis(tmp_path, text: str, **kwargs):
    return analyze(load_case(write(tmp_path, "b.toml", text)), **kwargs)


def test_an_axisymmetric_body_says_yaw_is_neutral_and_what_stiffens_it(tmp_path) -> None:
    a = _analysis(tmp_path, _body([100.0, 100.0, 40.0]))
    assert not a.stable and a.region.code == Region.CRITICAL  # critical is not stable
    assert a.neutral_axes == ("yaw",)
    k = a.stiffness_N_m_per_rad
    assert k is not None and k[0] > 0.0 and k[1] > 0.0 and k[2] == 0.0
    # The wheel analysis' stiffness-stable intervals, as h/Ω.
    expected = [
        (iv.low * 100.0, None if iv.clipped_high else iv.high * 100.0)
        for iv in stable_intervals((100.0, 100.0, 40.0), WHEEL_SEARCH)
        if iv.code == Region.LAGRANGE
    ]
    assert list(a.stiffening_wheel) == expected == [(0.0, None)]
    text = a.explanation
    assert "Yaw is neutral" in text and "local vertical (b3)" in text
    assert "Roll and pitch are stiff" in text and f"{k[0]:.3g}" in text
    assert "any positive momentum h along +o2" in text and "make I2 > I1" in text


@pytest.mark.parametrize(("h", "stable"), [(1e-3, True), (-1e-3, False)])
def test_the_advised_wheel_does_make_the_axisymmetric_body_stable(tmp_path, h, stable) -> None:
    a = _analysis(tmp_path, _body([100.0, 100.0, 40.0], f"[wheel]\nmomentum_N_m_s = {h}\n"))
    assert a.stable is stable
    if stable:
        assert a.damping_robust  # stiffness-stable: K positive definite
        k = a.stiffness_N_m_per_rad
        assert k is not None
        assert k[2] == pytest.approx(h * a.case.orbit.omega_rad_s)  # yaw gains hΩ


def test_a_body_with_equal_roll_and_yaw_moments_says_pitch_is_neutral(tmp_path) -> None:
    a = _analysis(tmp_path, _body([100.0, 120.0, 100.0]))
    assert a.neutral_axes == ("pitch",) and not a.stable
    assert a.stiffening_wheel == ()
    assert "Pitch is neutral" in a.explanation
    assert "make I1 > I3" in a.explanation and "a wheel does not change pitch" in a.explanation


def test_a_roll_neutral_body_gets_the_wheel_interval_and_it_works(tmp_path) -> None:
    a = _analysis(tmp_path, _body([60.0, 40.0, 40.0]))
    assert "roll" in a.neutral_axes
    assert a.stiffening_wheel, a.explanation
    low, high = a.stiffening_wheel[0]
    inside = low + 0.5 * ((high if high is not None else low + 20.0) - low)
    omega = a.case.orbit.omega_rad_s
    w = _analysis(
        tmp_path, _body([60.0, 40.0, 40.0], f"[wheel]\nmomentum_N_m_s = {inside * omega}\n")
    )
    assert w.stable and w.damping_robust


def test_a_critical_body_keeps_exit_1_and_names_the_axis(capsys, tmp_path) -> None:
    f = write(tmp_path, "axi.toml", _body([100.0, 100.0, 40.0]))
    r = cli(capsys, "check", f, "-f", "json")
    assert r.code == ExitStatus.UNSTABLE
    (rec,) = json.loads(r.out)["results"]
    assert rec["neutral_axes"] == ["yaw"]
    assert rec["stiffness_N_m_per_rad"]["yaw"] == 0.0
    assert rec["stiffening_wheel_over_omega_kg_m2"] == [[0.0, None]]
    assert rec["torque_for_1deg_N_m"]["roll"] == pytest.approx(
        rec["stiffness_N_m_per_rad"]["roll"] * math.pi / 180.0
    )
    brief = cli(capsys, "check", f, "--brief")
    assert brief.out.splitlines()[0].endswith("; yaw neutral")


def test_the_boom_cubesat_stiffness_in_json_and_csv(capsys) -> None:
    boom = CONFIGS / "cubesat-boom.toml"
    rec = json.loads(cli(capsys, "check", boom, "-f", "json").out)["results"][0]
    assert 1e-8 < rec["stiffness_N_m_per_rad"]["yaw"] < 1e-7
    (row,) = csv.DictReader(io.StringIO(cli(capsys, "check", boom, "-f", "csv").out))
    assert float(row["stiffness_yaw_N_m_per_rad"]) == rec["stiffness_N_m_per_rad"]["yaw"]
    assert float(row["torque_for_1deg_pitch_N_m"]) == rec["torque_for_1deg_N_m"]["pitch"]
    assert row["neutral_axes"] == "" and row["settle_orbits"] == ""


def test_a_yaw_ring_never_settles_pitch_and_says_how_slow_roll_yaw_is(capsys) -> None:
    wheel = CONFIGS / "debra-delp-wheel.toml"
    a = analyze(load_case(wheel))
    s = a.settling
    assert s is not None and s.slowest == "pitch" and math.isinf(s.settle_orbits)
    damped = s.slowest_damped
    assert damped is not None and damped.name == "roll-yaw-2"
    assert "never settles" in a.explanation and "roll-yaw-2" in a.explanation
    rec = json.loads(cli(capsys, "check", wheel, "-f", "json").out)["results"][0]["settling"]
    assert rec["settle_orbits"] is None and rec["slowest_mode"] == "pitch"
    assert rec["slowest_damped_settle_orbits"] == pytest.approx(
        math.log(10.0) * damped.e_folding_orbits
    )
    (best,) = rec["optimal_damping"]
    assert best["damper"] == "yaw-ring" and best["interior"]
    assert best["optimal_e_folding_orbits"] <= best["e_folding_orbits"]


SLOW = """
[[damper]]
kind = "ring"
name = "yaw-ring"
axis = "b3"
inertia_kg_m2 = 2.0
damping_N_m_s = 3e-8
[[damper]]
kind = "ring"
name = "pitch-ring"
axis = "b2"
inertia_kg_m2 = 2.0
damping_N_m_s = 3e-8
"""


def test_a_million_orbit_settling_is_said_with_its_number(capsys, tmp_path) -> None:
    f = write(tmp_path, "slow.toml", _body([95.0, 110.0, 20.0], SLOW))
    a = analyze(load_case(f))
    s = a.settling
    assert s is not None and s.slowest_e_folding_orbits > 1e6
    assert not math.isinf(s.settle_orbits)
    assert "decays by e in" in a.explanation and "orbits" in a.explanation
    table = cli(capsys, "check", f).out
    assert "Settling with the dampers" in table and "Slowest mode:" in table
    assert "Damping that settles fastest" in table
    line = cli(capsys, "check", f, "--brief").out
    assert "settles 10° → 1° in" in line


def test_settling_amplitudes_are_options(capsys, tmp_path) -> None:
    f = write(tmp_path, "slow.toml", _body([95.0, 110.0, 20.0], SLOW))
    r = cli(capsys, "check", f, "-f", "json", "--settle-from", "20", "--settle-to", "2")
    s = json.loads(r.out)["results"][0]["settling"]
    assert s["settle_from_deg"] == 20.0 and s["settle_to_deg"] == 2.0
    assert s["settle_orbits"] == pytest.approx(math.log(10.0) * s["slowest_e_folding_orbits"])


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--settle-from", "1", "--settle-to", "10"), "must be larger than --settle-to"),
        (("--settle-from", "nan"), "--settle-from nan: expected a libration amplitude"),
        (("--settle-to", "0"), "--settle-to 0.0: expected a libration amplitude"),
        (("--settle-from", "inf"), "--settle-from inf: expected a libration amplitude"),
        # 90° is the hemisphere's edge: no libration amplitude (linear theory's settling
        # time would count e-folds from where the body is not librating at all).
        (("--settle-from", "90"), "in degrees, more than 0 and less than 90"),
        (("--settle-from", "1000"), "--settle-from 1000.0: expected a libration amplitude"),
    ],
)
def test_bad_settling_amplitudes_exit_2(capsys, args, message) -> None:
    r = cli(capsys, "check", CONFIGS / "psiaki.toml", *args)
    assert r.code == ExitStatus.USAGE and message in r.err and r.out == ""


def test_a_sweeps_linear_columns_are_checks_numbers(tmp_path) -> None:
    """One rule: a sweep row's stiffness and slowest decay are check's, case for case."""
    import numpy as np

    from ggstab.core.gyrostat.settling import e_folding_orbits
    from ggstab.sweep.evaluate import evaluate
    from ggstab.sweep.load import load_spec

    base = write(tmp_path, "slow.toml", _body([95.0, 110.0, 20.0], SLOW))
    spec = load_spec(
        write(
            tmp_path,
            "s.toml",
            '[sweep]\nname = "s"\nbase = "slow.toml"\nmode = "grid"\n'
            '[[sweep.parameters]]\npath = "damper.yaw-ring.damping_N_m_s"\n'
            "values = [3e-8, 2e-3]\n",
        )
    )
    cols = evaluate(spec, {"damper.yaw-ring.damping_N_m_s": np.array([3e-8, 2e-3])})
    for n, c in enumerate((3e-8, 2e-3)):
        text = base.read_text().replace(
            "damping_N_m_s = 3e-8\n[[damper]]", f"damping_N_m_s = {c}\n[[damper]]"
        )
        a = _analysis(tmp_path, text)
        k = a.stiffness_N_m_per_rad
        assert k is not None and a.settling is not None
        for axis, value in zip(("roll", "pitch", "yaw"), k, strict=True):
            assert cols[f"stiffness_{axis}_N_m_per_rad"][n] == value
        slowest = min(m.decay_over_omega for m in a.settling.modes)
        assert cols["slowest_decay_over_omega"][n] == slowest
        assert cols["slowest_e_folding_orbits"][n] == float(e_folding_orbits(slowest))
        assert cols["slowest_e_folding_orbits"][n] == a.settling.slowest_e_folding_orbits


@pytest.mark.parametrize(
    ("config", "note", "torque_shown"),
    [("debra-delp.toml", "gyroscopic", True), ("shuttle.toml", "diverges", False)],
)
def test_a_negative_stiffness_is_gyroscopic_when_stable_and_diverges_when_not(
    capsys, config: str, note: str, torque_shown: bool
) -> None:
    # DeBra–Delp roll and yaw have K < 0 yet the body is stable: the gyroscopic coupling
    # holds the offset τ/K (of the torque's opposite sign), so the table gives the torque
    # as JSON does. An unstable body's negative axis holds no offset at all.
    r = cli(capsys, "check", CONFIGS / config)
    record = json.loads(cli(capsys, "check", CONFIGS / config, "-f", "json").out)["results"][0]
    k = record["stiffness_N_m_per_rad"]
    negative = [axis for axis in ("roll", "pitch", "yaw") if k[axis] < 0.0]
    assert negative
    for axis in negative:
        [line] = [ln for ln in r.out.splitlines() if ln.lstrip().startswith(f"{axis} (")]
        assert line.rstrip().endswith(note)
        torque = record["torque_for_1deg_N_m"][axis]
        assert torque == pytest.approx(k[axis] * math.pi / 180.0)
        cells = line.split()
        if torque_shown:
            assert float(cells[-2]) == pytest.approx(torque, rel=5e-3)
        else:
            assert cells[-2] == "—"
