"""Integrator step budgets: estimated from the run, refused up front, never a verdict.

A run that needs more steps than a fixed budget used to stop there and be called
"tumbling" (Psiaki's body over 5000 orbits: 1060 s, then "tumbling"). The budget now
scales with each case's own estimate, a run estimated beyond the limit is refused
before it starts (exit 2, with the estimate and the limit), and a case the integrator
stops on its budget is "not decided (step budget)". The estimate is checked against
the steps the integrator actually takes.
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from helpers import CONFIGS, PITCH_UNSTABLE, PSIAKI, cli, write
from odes import Oscillators

from ggstab.config.load import load_case
from ggstab.domain import SimulationSettings
from ggstab.exitcodes import ExitStatus
from ggstab.numerics.dop853 import Status, integrate
from ggstab.simulate import budget
from ggstab.simulate.budget import BUDGET_FACTOR, MAX_ESTIMATED_STEPS, step_estimate
from ggstab.simulate.run import plan, simulate


@pytest.mark.parametrize(
    ("config", "start_deg", "rates_over_omega", "rtol"),
    [
        ("psiaki.toml", 1.0, 0.0, 1e-10),
        ("psiaki.toml", 60.0, 0.0, 1e-10),  # tumbles
        ("shuttle.toml", 1.0, 0.0, 1e-10),
        ("cubesat-boom.toml", 1.0, 0.0, 1e-6),
        ("debra-delp-wheel.toml", 30.0, 0.0, 1e-10),
        ("eccentric-leo.toml", 1.0, 0.0, 1e-10),
        ("psiaki.toml", 1.0, 60.0, 1e-13),  # a fast spin
    ],
)
def test_the_estimate_bounds_the_steps_taken(
    config: str, start_deg: float, rates_over_omega: float, rtol: float
) -> None:
    case = load_case(CONFIGS / config)
    omega = case.orbit.omega_rad_s if case.orbit is not None else 1.0
    rate = rates_over_omega * omega / math.sqrt(3.0)
    settings = SimulationSettings(
        orbits=2.0,
        angles_rad=(math.radians(start_deg),) * 3,
        rates_rad_s=(rate, rate, rate),
        rtol=rtol,
    )
    p = plan(case, settings)
    (s,) = simulate([p], settings)
    assert s.integrator_status is Status.SUCCESS
    # Not below what it took, nor wildly above it (then the refusal would be wrong).
    assert s.n_steps <= p.estimated_steps <= 6.0 * s.n_steps
    assert p.max_steps >= BUDGET_FACTOR * p.estimated_steps


def test_the_budget_scales_with_the_run() -> None:
    # The reported run: Psiaki's body, 5000 orbits, 2 samples per orbit, took 106 503
    # steps; the fixed budget was 100 000.
    settings = SimulationSettings(orbits=5000.0, samples_per_orbit=2)
    p = plan(load_case(CONFIGS / "psiaki.toml"), settings)
    assert p.max_steps >= 4 * 106_503
    short = plan(load_case(CONFIGS / "psiaki.toml"), SimulationSettings(orbits=50))
    assert short.max_steps * 100 == pytest.approx(p.max_steps, rel=1e-4)


def test_a_run_beyond_the_limit_is_refused_before_it_starts(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = write(tmp_path, "psiaki.toml", PSIAKI)
    orbits = 50_000  # about 2.7e6 steps estimated
    assert float(step_estimate(orbits, 1e-10)) > MAX_ESTIMATED_STEPS
    r = cli(capsys, "simulate", path, "--orbits", str(orbits), "--samples-per-orbit", "2")
    assert r.code == ExitStatus.USAGE
    assert "2.67e+06 integrator steps" in r.err and f"{MAX_ESTIMATED_STEPS:,}" in r.err
    assert "psiaki.toml" in r.err and "Traceback" not in r.err


@pytest.fixture
def tiny_budget(monkeypatch: pytest.MonkeyPatch) -> None:
    # A budget far below what any run needs: every case stops on it.
    monkeypatch.setattr(budget, "BUDGET_FACTOR", 0.02)
    monkeypatch.setattr(budget, "MIN_BUDGET", 5)


@pytest.mark.usefixtures("tiny_budget")
def test_a_run_stopped_on_its_budget_is_not_decided(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = write(tmp_path, "psiaki.toml", PSIAKI)
    junit = tmp_path / "j.xml"
    r = cli(capsys, "simulate", path, "--orbits", "4", "-f", "json", "--junit", junit)
    assert r.code == ExitStatus.USAGE  # a resource limit: not "unstable found"
    (result,) = json.loads(r.out)["results"]
    assert result["motion"] == "undecided" and result["bounded"] is None
    assert result["agrees_with_linear"] is None and result["integrated"] is False
    assert result["explanation"].startswith("Not decided (step budget)")
    assert "umbling" not in result["explanation"]
    assert "not decided (step budget)" in r.err
    assert 'type="StepBudget"' in junit.read_text(encoding="utf-8")
    r = cli(capsys, "simulate", path, "--orbits", "4")
    assert "NOT DECIDED (STEP BUDGET)" in r.out and "TUMBLING" not in r.out
    r = cli(capsys, "simulate", path, "--orbits", "4", "-f", "markdown")
    assert "not decided (step budget)" in r.out


@pytest.mark.usefixtures("tiny_budget")
def test_a_sweep_case_stopped_on_its_budget_has_empty_cells(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    write(tmp_path, "base.toml", PSIAKI)
    spec = write(
        tmp_path,
        "spec.toml",
        '[sweep]\nbase = "base.toml"\n[[sweep.parameters]]\n'
        'path = "spacecraft.inertia_kg_m2[2]"\nvalues = [20.0, 25.0]\n'
        "[simulation]\norbits = 2\nsamples_per_orbit = 20\n",
    )
    out = tmp_path / "rows.csv"
    cli(capsys, "sweep", spec, "-o", out)
    with out.open(encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert [r["valid"] for r in rows] == ["true", "true"]
    assert [r["sim_motion"] for r in rows] == ["undecided", "undecided"]  # not "tumbling"
    assert [r["sim_upright"] for r in rows] == ["", ""]
    assert [r["sim_agrees_with_linear"] for r in rows] == ["", ""]


def test_a_departure_found_before_the_budget_is_still_decided(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    # A pitch-unstable body passes 90° within 3 orbits and is held about the pitch
    # axis's quarter turn (its smallest moment on the vertical); a budget that stops it
    # at 6 orbits keeps a decided verdict: it had left upright.
    case = load_case(write(tmp_path, "pitchy.toml", PITCH_UNSTABLE))
    settings = SimulationSettings(orbits=12.0)
    (free,) = simulate([plan(case, settings)], settings)
    assert free.motion == "flipped" and free.integrated and not free.passed
    first = int(np.argmax(free.rotation_rad > math.pi / 2))
    assert free.tau[first] < 2.0 * math.pi * 3.0
    p = plan(case, settings)
    p = replace(p, max_steps=free.n_steps // 2)
    (stopped,) = simulate([p], settings)
    assert stopped.integrator_status is Status.MAX_STEPS
    assert stopped.motion in ("flipped", "tumbling") and stopped.decided


def test_each_case_stops_on_its_own_budget() -> None:
    # Two oscillators with budgets 10 and 10 000: the second's samples are those it
    # gives alone, so a case's result does not depend on its batch.
    t = np.linspace(0.0, 50.0, 11)
    y0 = np.array([[1.0, 1.0], [0.0, 0.0]])
    both = integrate(
        Oscillators(np.array([1.0, 2.0])),
        y0,
        t,
        rtol=1e-9,
        atol=1e-9,
        max_steps=np.array([10, 10_000]),
    )
    alone = integrate(Oscillators(np.array([2.0])), y0[:, 1:], t, rtol=1e-9, atol=1e-9)
    assert both.status.tolist() == [Status.MAX_STEPS, Status.SUCCESS]
    assert both.n_steps[0] + both.n_rejected[0] == 10
    assert np.array_equal(both.y[:, :, 1], alone.y[:, :, 0])
    with pytest.raises(ValueError, match="max_steps"):
        integrate(
            Oscillators(np.array([1.0, 2.0])),
            y0,
            t,
            rtol=1e-9,
            atol=1e-9,
            max_steps=np.array([10, 0]),
        )
