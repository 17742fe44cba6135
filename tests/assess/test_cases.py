"""The one assessment: a case's row does not depend on its batch, and sweeps take every
input check takes (eccentric bases and a swept eccentricity among them)."""

from __future__ import annotations

from dataclasses import fields, replace
from pathlib import Path

import numpy as np
import pytest
from helpers import write

from ggstab.assess.analysis import analyze
from ggstab.assess.cases import Assessment, CaseBatch, assess
from ggstab.assess.eccentric import EccentricColumns
from ggstab.config import load_case
from ggstab.core.gyrostat.verdict import Stability
from ggstab.core.rigid.regions import Region
from ggstab.sweep.evaluate import evaluate
from ggstab.sweep.load import load_spec


def _bits(x: object) -> bytes:
    return np.ascontiguousarray(np.asarray(x)).tobytes()


def _row(a: Assessment | EccentricColumns, i: int) -> dict[str, bytes]:
    out: dict[str, bytes] = {}
    for f in fields(a):
        v = getattr(a, f.name)
        if v is None or isinstance(v, bool):
            continue
        if isinstance(v, EccentricColumns):
            out.update({f"eccentric.{k}": b for k, b in _row(v, i).items()})
        elif hasattr(v, "__dataclass_fields__"):
            out.update({f"{f.name}.{g.name}": _bits(getattr(v, g.name)[i]) for g in fields(v)})
        else:
            out[f.name] = _bits(np.asarray(v)[i])
    return out


def _batch(rng: np.random.Generator, n: int, e: np.ndarray, rings: bool = True) -> CaseBatch:
    abc = rng.uniform(0.5, 500.0, (n, 3))
    moments = np.stack([abc[:, 1] + abc[:, 2], abc[:, 0] + abc[:, 2], abc[:, 0] + abc[:, 1]], -1)
    tensor = np.zeros((n, 3, 3))
    tensor[:, [0, 1, 2], [0, 1, 2]] = moments
    rigid = e > 0.0
    wheel = np.where(rigid, 0.0, rng.choice([0.0, 1e-4, -3e-5], n))
    return CaseBatch(
        tensor_kg_m2=tensor,
        principal=True,
        attitude=(0, 1, 2),
        omega_rad_s=np.full(n, 1.0e-3),
        eccentricity=e,
        wheel_N_m_s=wheel,
        ring_axes=(2,) if rings else (),
        ring_inertia_kg_m2=(0.05 * moments[:, 2])[None] if rings else np.zeros((0, n)),
        ring_damping_N_m_s=(
            np.where(rigid, 0.0, rng.choice([0.0, 2e-6, 1e-5], n))[None]
            if rings
            else np.zeros((0, n))
        ),
        valid=np.ones(n, dtype=bool),
    )


def _one(batch: CaseBatch, i: int) -> CaseBatch:
    def take(x: np.ndarray | None, axis: int = 0) -> np.ndarray | None:
        return None if x is None else np.take(x, [i], axis=axis)

    return replace(
        batch,
        tensor_kg_m2=take(batch.tensor_kg_m2),
        omega_rad_s=take(batch.omega_rad_s),
        eccentricity=take(batch.eccentricity),
        wheel_N_m_s=take(batch.wheel_N_m_s),
        ring_inertia_kg_m2=take(batch.ring_inertia_kg_m2, 1),
        ring_damping_N_m_s=take(batch.ring_damping_N_m_s, 1),
        valid=take(batch.valid),
    )


@pytest.mark.parametrize("rings", [True, False])
def test_a_cases_row_is_the_same_bits_alone_and_in_a_batch(rings: bool) -> None:
    """Every column of every case, wheel, rings and eccentric orbits included."""
    rng = np.random.default_rng(18)
    e = np.array([0.0, 0.0, 0.0, 0.0, 0.03, 0.2, 0.0, 0.6, 0.0, 0.0])
    if rings:  # an eccentric orbit takes no ring (its analysis is the rigid body's)
        e = np.zeros(e.size)
    batch = _batch(rng, e.size, e, rings)
    together = assess(batch, orientations=True)
    assert together.valid.all()
    assert rings or together.eccentric is not None
    assert np.any(together.augmented) and (rings or np.any(~together.augmented))
    for i in range(batch.n):
        alone = assess(_one(batch, i), orientations=True)
        mine, theirs = _row(together, i), _row(alone, 0)
        if alone.eccentric is None:  # a circular case alone has no eccentric columns
            mine = {k: v for k, v in mine.items() if not k.startswith("eccentric.")}
        if not alone.augmented[0]:  # a rigid case alone has no system roots
            mine.pop("system_roots", None)
            mine.pop("system_root_modes", None)
        assert mine == theirs, i


def test_a_wheel_in_an_eccentric_orbit_is_invalid_as_check_refuses_it() -> None:
    batch = _batch(np.random.default_rng(1), 2, np.zeros(2), rings=False)
    batch = replace(batch, eccentricity=np.array([0.1, 0.1]), wheel_N_m_s=np.array([0.0, 1e-3]))
    a = assess(batch)
    assert a.valid.tolist() == [True, False]
    # Any ring, a free one too, is refused in an eccentric orbit (check refuses it).
    ringed = _batch(np.random.default_rng(1), 1, np.zeros(1))
    ringed = replace(ringed, eccentricity=np.array([0.1]), wheel_N_m_s=np.zeros(1))
    ringed = replace(ringed, ring_damping_N_m_s=np.zeros((1, 1)))
    assert assess(ringed).valid.tolist() == [False]
    assert int(a.stability[1]) == Stability.NONPHYSICAL


# k_P = 1/12: the pitch band of the eccentric example (configs/eccentric-band.toml).
ECCENTRIC_BASE = """
[spacecraft]
name = "band"
inertia_kg_m2 = [100.0, 120.0, 90.0]
[orbit]
eccentricity = {e}
semi_major_axis_km = 7500.0
"""


def test_sweep_over_an_eccentric_base_is_checks_verdict(tmp_path: Path) -> None:
    """A sweep of e (an eccentric base) gives, case by case, the bits check gives."""
    values = [0.0, 0.01, 0.02, 0.05, 0.12]
    base = write(tmp_path, "base.toml", ECCENTRIC_BASE.format(e=0.05))
    spec = load_spec(
        write(
            tmp_path,
            "s.toml",
            f'[sweep]\nbase = "{base.name}"\nmode = "grid"\n'
            f'[[sweep.parameters]]\npath = "orbit.eccentricity"\nvalues = {values}\n',
        )
    )
    cols = evaluate(spec, {"orbit.eccentricity": np.array(values)})
    assert cols["valid"].all()
    for i, e in enumerate(values):
        a = analyze(load_case(write(tmp_path, f"c{i}.toml", ECCENTRIC_BASE.format(e=e))))
        assert a.stable == bool(cols["stable"][i]), e
        assert _bits(a.growth_over_omega) == _bits(cols["growth_over_omega"][i]), e
        assert a.stability == Stability(int(cols["stability_code"][i])).identifier
        v = a.eccentric
        if e == 0.0:
            assert v is None and np.isnan(cols["pitch_linear_trace"][i])
            continue
        assert v is not None
        assert _bits(v.pitch_linear_trace) == _bits(cols["pitch_linear_trace"][i])
        assert _bits(v.roll_yaw_max_multiplier_abs) == _bits(
            cols["roll_yaw_max_multiplier_abs"][i]
        )
        assert v.roll_yaw_stable == bool(cols["roll_yaw_stable"][i])
    # The eccentric verdict differs from the circular region somewhere in this range.
    assert int(cols["region_code"][0]) == Region.LAGRANGE
    assert cols["stable"].tolist() != [True] * len(values)


def test_sweeping_the_semi_major_axis_of_an_eccentric_base(tmp_path: Path) -> None:
    base = write(tmp_path, "base.toml", ECCENTRIC_BASE.format(e=0.1))
    spec = load_spec(
        write(
            tmp_path,
            "s.toml",
            f'[sweep]\nbase = "{base.name}"\nmode = "grid"\n'
            '[[sweep.parameters]]\npath = "orbit.semi_major_axis_km"\n'
            "values = [7000.0, 7500.0]\n",
        )
    )
    cols = evaluate(spec, {"orbit.semi_major_axis_km": np.array([7000.0, 7500.0])})
    # a (1 - e) = 6300 km is below the Earth's surface; 6750 km is above it.
    assert cols["valid"].tolist() == [False, True]
    a = analyze(load_case(base))
    assert _bits(a.growth_over_omega) == _bits(cols["growth_over_omega"][1])


@pytest.mark.parametrize("h", [0.0, 2e-3])
def test_the_analysis_reports_the_systems_modes_and_the_rigid_ones_beside(
    tmp_path: Path, h: float
) -> None:
    text = (
        "[spacecraft]\ninertia_kg_m2 = [10.0, 8.0, 9.5]\n[orbit]\naltitude_km = 700.0\n"
        f"[wheel]\nmomentum_N_m_s = {h}\n"
    )
    a = analyze(load_case(write(tmp_path, "w.toml", text)))
    rigid = [m.frequency_over_omega for m in a.rigid_modes]
    system = [m.frequency_over_omega for m in a.modes]
    assert system[0] == rigid[0]  # a pitch wheel leaves pitch alone
    if h == 0.0:
        assert system == rigid
    else:
        assert system[1:] != rigid[1:]
        # The system's modes are roots of the system (a real part within the growth
        # tolerance of the axis is put on it), and no mode is the rigid body's.
        for m in a.modes:
            assert np.min(np.abs(a.roots_over_omega - m.root_over_omega)) <= 1e-9
        # Independently: the wheel's roll–yaw roots solve det(λ² M + λ G + K) = 0.
        i1, i2, i3 = a.moments_kg_m2
        hw = a.wheel_over_omega
        g, k1, k3 = i1 + i3 - i2 - hw, 4.0 * (i2 - i3) + hw, i2 - i1 + hw
        for m in a.modes[1:]:
            lam = m.root_over_omega
            det = (lam**2 * i1 + k1) * (lam**2 * i3 + k3) + (lam * g) ** 2
            assert abs(det) <= 1e-9 * (i1 * i3)


WHEEL_DAMPER = """
[spacecraft]
name = "wheel and ring"
inertia_kg_m2 = [150.0, 99.0, 102.0]
[orbit]
altitude_km = 800.0
[wheel]
momentum_N_m_s = {h}
[[damper]]
kind = "ring"
axis = "b3"
inertia_kg_m2 = 5.0
damping_N_m_s = 0.005
"""


@pytest.mark.parametrize(
    "text",
    [WHEEL_DAMPER.format(h=0.0), WHEEL_DAMPER.format(h=0.1), ECCENTRIC_BASE.format(e=0.02)],
    ids=["damped", "wheel-and-damper", "eccentric"],
)
def test_check_sweep_and_simulate_give_one_verdict(tmp_path: Path, text: str) -> None:
    """The same bits from check, from a sweep's row (with [simulation]) and from simulate."""
    from ggstab.domain import SimulationSettings
    from ggstab.simulate.run import plan, simulate
    from ggstab.sweep.chunks import compute

    base = write(tmp_path, "base.toml", text)
    case = load_case(base)
    a = analyze(case)
    settings = SimulationSettings(orbits=0.5, samples_per_orbit=40)
    (sim,) = simulate([plan(case, settings)], settings)
    spec = load_spec(
        write(
            tmp_path,
            "s.toml",
            f'[sweep]\nbase = "{base.name}"\nmode = "zip"\n'
            '[[sweep.parameters]]\npath = "spacecraft.inertia_kg_m2[0]"\n'
            f"values = [{float(a.moments_kg_m2[0])!r}]\n"
            "[simulation]\norbits = 0.5\nsamples_per_orbit = 40\n",
        )
    )
    _, cols = compute(spec, 0, 1)
    assert a.stable == bool(cols["stable"][0]) == sim.linear_stable
    assert _bits(a.growth_over_omega) == _bits(cols["growth_over_omega"][0])
    assert a.stability == Stability(int(cols["stability_code"][0])).identifier
    if a.eccentric is not None:
        assert _bits(sim.linear_growth_over_omega) == _bits(a.growth_over_omega)
    # The sweep simulated the case from the same inputs simulate built.
    assert not np.ma.is_masked(cols["sim_motion"][0])
    assert cols["sim_motion"][0] == sim.motion
    np.testing.assert_array_equal(cols["sim_max_pitch_deg"][0], np.degrees(sim.max_abs_rad[1]))


@pytest.mark.parametrize("e", [-0.1, 0.0, 0.5, 0.99, 0.9900001, 1.0])
def test_config_refuses_an_eccentricity_exactly_where_the_core_mask_does(
    tmp_path: Path, e: float
) -> None:
    from ggstab.core.limits import eccentricity_valid
    from ggstab.errors import ConfigError

    text = f"[spacecraft]\ninertia_kg_m2 = [95.0, 110.0, 20.0]\n[orbit]\neccentricity = {e!r}\n"
    text += "semi_major_axis_km = 1e9\n"  # far out: the perigee is never the problem
    path = write(tmp_path, "e.toml", text)
    keys: list[str] = []
    try:
        load_case(path)
    except ConfigError as exc:
        keys = [i.key for i in exc.issues]
    assert (not keys) == bool(eccentricity_valid(e))
    assert set(keys) <= {"orbit.eccentricity"}


@pytest.mark.parametrize("c", [0.0, 0.0049, 0.0051, 1.0])
def test_config_refuses_a_locked_ring_exactly_where_a_sweep_case_is_invalid(
    tmp_path: Path, c: float
) -> None:
    """c/(J Ω) > 1e6 locks the ring: 0.005 N m s here (J = 5e-6 kg m², Ω ≈ 1e-3 rad/s)."""
    from ggstab.errors import ConfigError

    text = (
        "[spacecraft]\ninertia_kg_m2 = [150.0, 99.0, 102.0]\n"
        "[orbit]\nperiod_min = 104.71975511965977\n"  # Ω = 1e-3 rad/s
        '[[damper]]\nkind = "ring"\naxis = "b3"\ninertia_kg_m2 = 5e-6\n'
        f"damping_N_m_s = {c!r}\n"
    )
    try:
        load_case(write(tmp_path, "c.toml", text))
        accepted = True
    except ConfigError:
        accepted = False
    base = write(
        tmp_path, "base.toml", text.replace(f"damping_N_m_s = {c!r}", "damping_N_m_s = 0.0")
    )
    spec = load_spec(
        write(
            tmp_path,
            "s.toml",
            f'[sweep]\nbase = "{base.name}"\nmode = "zip"\n'
            f'[[sweep.parameters]]\npath = "damper[0].damping_N_m_s"\nvalues = [{c!r}]\n',
        )
    )
    cols = evaluate(spec, {"damper.damper-1.damping_N_m_s": np.array([c])})
    assert bool(cols["valid"][0]) == accepted == (c < 0.005)


def test_check_outputs_give_the_damped_bodys_own_numbers(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """A DeBra–Delp body that its yaw ring destabilizes: no output says the rigid verdict.

    The Markdown verdict said DEBRA-DELP and the CSV gave the rigid frequencies and a
    growth of 0 for a body whose own roots grow at 0.008 Ω.
    """
    import csv
    import io

    from helpers import cli

    path = Path(__file__).resolve().parents[2] / "configs" / "debra-delp-damped.toml"
    a = analyze(load_case(path))
    assert not a.stable and a.growth_over_omega > 0.007
    md = cli(capsys, "check", path, "-f", "markdown")
    row = md.out.splitlines()[2].split("|")
    assert row[3].strip() == "UNSTABLE"
    assert "unstable with the damper (rigid: debra-delp)" in row[4]
    out = cli(capsys, "check", path, "-f", "csv").out
    (record,) = list(csv.DictReader(io.StringIO(out)))
    assert record["stability"] == "unstable"
    assert float(record["growth_over_omega"]) == a.growth_over_omega
    assert float(record["max_growth_rate_over_omega"]) == max(
        m.growth_rate_over_omega for m in a.modes
    )
    assert float(record["max_growth_rate_over_omega"]) > 0.007  # the system's, not 0
    for m in a.modes:
        stem = m.name.replace("-", "_")
        assert float(record[f"{stem}_frequency_over_omega"]) == m.frequency_over_omega
    # The roll–yaw mode the ring moves: the system's frequency is not the rigid one.
    assert a.modes[1].frequency_over_omega != a.rigid_modes[1].frequency_over_omega


def test_a_body_repeated_in_a_batch_is_marched_once_with_the_same_margin(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A start-only Monte Carlo repeats one damped body: its margin is computed once."""
    import ggstab.assess.cases as cases

    rng = np.random.default_rng(20)
    batch = _batch(rng, 4, np.zeros(4), True)
    order = np.array([0, 1, 2, 3, 2, 0, 0, 3, 1, 2])
    repeated = replace(
        batch,
        tensor_kg_m2=batch.tensor_kg_m2[order],
        omega_rad_s=None if batch.omega_rad_s is None else batch.omega_rad_s[order],
        eccentricity=None if batch.eccentricity is None else batch.eccentricity[order],
        wheel_N_m_s=None if batch.wheel_N_m_s is None else batch.wheel_N_m_s[order],
        ring_inertia_kg_m2=batch.ring_inertia_kg_m2[:, order],
        ring_damping_N_m_s=batch.ring_damping_N_m_s[:, order],
        valid=batch.valid[order],
    )
    marched: list[int] = []
    march = cases.gyrostat_margin

    def counting(k_R: np.ndarray, *args: object, **kwargs: object) -> np.ndarray:
        marched.append(np.size(k_R))
        return march(k_R, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(cases, "gyrostat_margin", counting)
    once = assess(batch).margin
    marched.clear()
    again = assess(repeated).margin
    assert sum(marched) == 4  # the four distinct bodies, not the ten rows
    np.testing.assert_array_equal(again, once[order])
