"""The Python façade (ggstab.api): the commands' verdicts, the project's exceptions.

Checked against the commands themselves on the shipped configs: a notebook must see
what ``check``, ``simulate`` and ``sweep`` report.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers import CONFIGS, REPO, cli

import ggstab
from ggstab.errors import ConfigError, UsageError
from ggstab.simulate.run import SimulationError


@pytest.mark.parametrize("name", sorted(p.name for p in CONFIGS.glob("*.toml")))
def test_analyze_gives_checks_verdict(capsys: pytest.CaptureFixture[str], name: str) -> None:
    path = CONFIGS / name
    a = ggstab.analyze(path)
    (record,) = json.loads(cli(capsys, "check", path, "-f", "json").out)["results"]
    assert a.region.identifier == record["region_detail"]
    assert a.stable == record["stable"] and a.stability == record["stability"]
    assert a.margin == pytest.approx(record["margin"], abs=1e-12)


def test_load_takes_a_path_or_toml_text() -> None:
    path = CONFIGS / "psiaki.toml"
    from_path = ggstab.load(path)
    from_text = ggstab.load(path.read_text(encoding="utf-8"))
    assert from_text.spacecraft.name == from_path.spacecraft.name
    assert np.array_equal(
        from_text.spacecraft.inertia_tensor_kg_m2, from_path.spacecraft.inertia_tensor_kg_m2
    )
    assert from_text.orbit == from_path.orbit
    assert from_text.source == "<string>" and from_path.source == str(path)
    assert ggstab.load(str(path)).source == from_path.source
    # analyze and run_simulation take a loaded case as well as a path.
    assert ggstab.analyze(from_text).region == ggstab.analyze(path).region


def test_bad_input_raises_the_projects_errors() -> None:
    with pytest.raises(ConfigError) as info:
        ggstab.load('[spacecraft]\ninertia_kg_m2 = [1.0, "x", 2.0]\nmass = 3\n')
    assert len(info.value.issues) >= 2  # every problem at once
    with pytest.raises(ConfigError, match=r"no-such\.toml"):
        ggstab.analyze(CONFIGS / "no-such.toml")
    with pytest.raises(ConfigError, match="invalid TOML"):
        ggstab.load("[spacecraft\n")
    with pytest.raises(UsageError, match="angles_deg"):
        ggstab.run_simulation(CONFIGS / "psiaki.toml", angles_deg=(0.0, 195.0, 0.0))
    with pytest.raises(UsageError, match="nothing to simulate"):
        ggstab.run_simulation(CONFIGS / "psiaki.toml", angles_deg=(0.0, 0.0, 0.0))
    with pytest.raises(UsageError, match="rtol"):
        ggstab.run_simulation(CONFIGS / "psiaki.toml", rtol=1.0)
    with pytest.raises(SimulationError, match="integrator steps"):
        ggstab.run_simulation(
            CONFIGS / "psiaki.toml",
            orbits=1e5,
            rates_deg_s=(0.5, 0.5, 0.5),
            rtol=1e-14,
            samples_per_orbit=2,
        )


def test_run_simulation_gives_simulates_verdict(capsys: pytest.CaptureFixture[str]) -> None:
    path = CONFIGS / "cubesat-boom.toml"
    s = ggstab.run_simulation(path, orbits=2, angles_deg=(2.0, 1.0, 0.5), samples_per_orbit=40)
    r = cli(
        capsys, "simulate", path, "--orbits", "2", "--angles-deg", "2", "1", "0.5",
        "--samples-per-orbit", "40", "-f", "json",
    )  # fmt: skip
    (record,) = json.loads(r.out)["results"]
    assert s.motion == record["motion"] and s.agrees_with_linear == record["agrees_with_linear"]
    assert s.n_steps == record["integrator_steps"]
    assert np.degrees(float(s.rotation_rad.max())) == pytest.approx(
        record["max_rotation_from_start_deg"]
    )
    assert ggstab.api.simulate is ggstab.run_simulation


def test_run_sweep_gives_the_rows_and_summary_sweep_writes(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    spec = CONFIGS / "sweeps" / "boom-length.toml"
    result = ggstab.run_sweep(spec)
    out = tmp_path / "rows.csv"
    r = cli(capsys, "sweep", spec, "-q", "-f", "json", "-o", out)
    summary = json.loads(r.out)
    assert result.summary["cases"] == summary["cases"] == len(result)
    assert result.summary["stable_fraction"] == summary["stable_fraction"]
    assert result.summary["crossings"] == summary["crossings"]
    import csv

    with out.open(encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert list(result.rows) == list(rows[0])  # the same columns, in order
    assert [str(v).lower() for v in result.rows["stable"]] == [row["stable"] for row in rows]
    assert result.rows["region"].tolist() == [row["region"] for row in rows]


def test_the_facade_loads_lazily() -> None:
    # ggstab --version must import no numpy; importing ggstab neither.
    probe = (
        "import sys, ggstab; assert 'numpy' not in sys.modules; "
        "ggstab.load; assert 'ggstab.api' in sys.modules; print('ok')"
    )
    r = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=False, cwd=REPO
    )
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stderr
    assert set(ggstab.__all__) >= {"load", "analyze", "run_simulation", "run_sweep"}
