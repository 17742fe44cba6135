"""Adversarial trial of eccentric orbits: defects found and pinned by a second trial."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import cli


def _write(tmp_path: Path, name: str, inertia: str, orbit: str) -> Path:
    path = tmp_path / name
    path.write_text(f"[spacecraft]\ninertia_kg_m2 = [{inertia}]\n\n[orbit]\n{orbit}\n")
    return path


def test_a_motion_leaving_small_angles_early_is_fitted_not_an_internal_error(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # Started on the orbit frame at e = 0.3 (no forced libration is found), this body
    # leaves the small-angle window within a third of an orbit: thinned to 32 samples
    # an orbit, the growth fit had 10 samples where it needs 12 (exit 70).
    path = _write(
        tmp_path,
        "e03.toml",
        "95.0, 110.0, 20.0",
        "eccentricity = 0.3\nperigee_altitude_km = 600.0",
    )
    r = cli(
        capsys, "simulate", path, "--orbits", "10", "--angles-deg", "0", "0", "0", "-f", "json"
    )
    assert r.code == 1, r.err  # tumbling, as check (roll–yaw unstable) predicts
    record = json.loads(r.out)["results"][0]
    assert record["error"] is None and record["motion"] == "tumbling"
