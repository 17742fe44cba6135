"""The sampling of a run: the fastest linear mode sets the default; given numbers are kept.

The wheel's nutation is checked against the eigenvalues of the roll–yaw equations
``M q'' + G q' + K q = 0`` (Hughes, *Spacecraft Attitude Dynamics*, 1986, ch. 9) written
here as a first-order system and solved by ``numpy.linalg.eigvals``, not through the
biquadratic of :mod:`ggstab.core.gyrostat.modes`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from ggstab.config import load_case
from ggstab.domain import SimulationSettings
from ggstab.simulate import run
from ggstab.simulate.resolution import (
    FLOOR_SAMPLES_PER_ORBIT,
    SAMPLES_PER_PERIOD,
    FastestMode,
    default_samples_per_orbit,
    fastest_mode,
    needed_samples_per_orbit,
    samples_per_period,
)
from ggstab.simulate.run import plan
from tests.helpers import CONFIGS, cli, write

MOMENTS = (150.0, 99.0, 102.0)  # DeBra–Delp (configs/debra-delp.toml)
WHEEL_OVER_OMEGA = 2340.0  # kg m²: nutation near 18.7 Ω
FAST_WHEEL = """\
[spacecraft]
name = "DeBra-Delp with a large pitch wheel"
inertia_kg_m2 = [150.0, 99.0, 102.0]

[orbit]
altitude_km = 800.0

[wheel]
momentum_N_m_s = {h}
"""


def _roll_yaw_frequencies(moments: tuple[float, float, float], h: float) -> np.ndarray:
    """|Im λ| of roll–yaw with a pitch wheel, from eig of the first-order system."""
    i1, i2, i3 = moments
    m = np.diag([i1, i3])
    g = i1 + i3 - i2 - h
    gyro = np.array([[0.0, -g], [g, 0.0]])
    k = np.diag([4.0 * (i2 - i3) + h, i2 - i1 + h])
    inv = np.linalg.inv(m)
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-inv @ k, -inv @ gyro]])
    return np.sort(np.abs(np.linalg.eigvals(a).imag))


@pytest.fixture
def fast_wheel(tmp_path: Path) -> Path:
    from ggstab.core.orbit import BODIES, circular_orbit

    earth = BODIES["earth"]
    omega = float(circular_orbit(earth.mu_m3_s2, "altitude_m", 800e3, earth.radius_m).omega_rad_s)
    return write(tmp_path, "fast-wheel.toml", FAST_WHEEL.format(h=WHEEL_OVER_OMEGA * omega))


def test_fastest_mode_is_the_nutation_against_eig_of_roll_yaw() -> None:
    mode = fastest_mode(MOMENTS, WHEEL_OVER_OMEGA)
    expected = float(_roll_yaw_frequencies(MOMENTS, WHEEL_OVER_OMEGA)[-1])
    assert mode.frequency_over_omega == pytest.approx(expected, rel=1e-9)
    assert mode.name == "roll–yaw" and "nutation" in mode.label
    # The gyroscopic limit h / sqrt(I1 I3) (Hughes ch. 9), within the stiffness' share.
    assert expected == pytest.approx(WHEEL_OVER_OMEGA / math.sqrt(150.0 * 102.0), rel=0.02)


def test_fastest_mode_of_a_rigid_body_is_its_fastest_libration() -> None:
    # Psiaki's body (95, 110, 20): roll–yaw at 1.95 Ω is its fastest (configs/psiaki.toml).
    mode = fastest_mode((95.0, 110.0, 20.0))
    assert mode.frequency_over_omega == pytest.approx(
        float(_roll_yaw_frequencies((95.0, 110.0, 20.0), 0.0)[-1]), rel=1e-9
    )
    assert not mode.wheel and "nutation" not in mode.label


def test_a_sphere_moves_at_the_orbit_rate_and_takes_the_floor() -> None:
    # No torque: held still in inertial space, it turns at -Ω in the orbit frame.
    mode = fastest_mode((10.0, 10.0, 10.0))
    assert mode.frequency_over_omega == pytest.approx(1.0, rel=1e-12)
    assert default_samples_per_orbit(mode, 20.0).samples_per_orbit == FLOOR_SAMPLES_PER_ORBIT
    rest = default_samples_per_orbit(FastestMode("pitch", 0.0), 20.0)
    assert rest.samples_per_orbit == FLOOR_SAMPLES_PER_ORBIT and not rest.capped


@pytest.mark.parametrize("frequency", [0.0, 1.0, 4.99, 5.0, 5.01, 18.7, 100.0])
def test_the_default_resolves_the_fastest_mode_and_keeps_the_floor(frequency: float) -> None:
    s = default_samples_per_orbit(FastestMode("roll–yaw", frequency), 20.0)
    assert s.samples_per_orbit >= FLOOR_SAMPLES_PER_ORBIT and not s.capped
    assert s.samples_per_orbit / max(frequency, 1e-300) >= SAMPLES_PER_PERIOD
    # Not more than needed: one sample fewer per orbit would under-resolve (above the floor).
    if s.samples_per_orbit > FLOOR_SAMPLES_PER_ORBIT:
        assert (s.samples_per_orbit - 1) / frequency < SAMPLES_PER_PERIOD


def test_the_cap_keeps_the_run_within_the_sample_limit_and_says_so() -> None:
    mode = FastestMode("roll–yaw", 18.7, wheel=True)
    s = default_samples_per_orbit(mode, 10_000.0, 2_000_000)
    assert s.capped and round(10_000.0 * s.samples_per_orbit) + 1 <= 2_000_000
    assert round(10_000.0 * (s.samples_per_orbit + 1)) + 1 > 2_000_000
    # Never below the floor: a run too long even there is refused, as it always was.
    assert default_samples_per_orbit(mode, 1e6, 2_000_000).samples_per_orbit == 100


def test_the_default_samples_a_wheels_nutation_beyond_nyquist(fast_wheel: Path) -> None:
    p = plan(load_case(fast_wheel), SimulationSettings(orbits=3.0))
    mode = fastest_mode(MOMENTS, WHEEL_OVER_OMEGA)
    # Nyquist with a tenfold margin: 20 samples a period, where 100 per orbit gave 5.35.
    assert samples_per_period(p.spacing, mode) >= SAMPLES_PER_PERIOD
    assert math.pi / p.spacing >= 10.0 * mode.frequency_over_omega
    assert p.sampling_warning is None


def test_a_given_sampling_is_kept_and_warned_about_when_too_coarse(fast_wheel: Path) -> None:
    case = load_case(fast_wheel)
    needed = needed_samples_per_orbit(fastest_mode(MOMENTS, WHEEL_OVER_OMEGA).frequency_over_omega)
    coarse = plan(case, SimulationSettings(orbits=3.0, samples_per_orbit=100))
    assert coarse.n_samples == 301  # the user's number, unchanged
    assert coarse.sampling_warning is not None
    assert "18.7 Ω" in coarse.sampling_warning
    assert f"at least {needed} samples per orbit" in coarse.sampling_warning
    assert "\n" not in coarse.sampling_warning
    fine = plan(case, SimulationSettings(orbits=3.0, samples_per_orbit=needed))
    assert fine.sampling_warning is None and fine.n_samples == 3 * needed + 1
    under = plan(case, SimulationSettings(orbits=3.0, samples_per_orbit=needed - 1))
    assert under.sampling_warning is not None
    every = plan(case, SimulationSettings(orbits=3.0, samples_per_orbit=None, sample_s=60.0))
    assert every.sampling_warning is not None and "every 60 s" in every.sampling_warning


def test_a_capped_default_is_warned_about(
    fast_wheel: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(run, "MAX_SAMPLE_POINTS", 1000)
    p = plan(load_case(fast_wheel), SimulationSettings(orbits=5.0))
    assert p.n_samples <= 1000
    assert p.sampling_warning is not None and "sample limit" in p.sampling_warning


@pytest.mark.parametrize("path", sorted(CONFIGS.glob("*.toml")), ids=lambda p: p.stem)
def test_shipped_configs_without_a_fast_mode_are_sampled_as_before(path: Path) -> None:
    # 100 per orbit already resolved every shipped body: their runs are unchanged.
    case = load_case(path)
    auto = plan(case, SimulationSettings(orbits=4.0))
    old = plan(case, SimulationSettings(orbits=4.0, samples_per_orbit=100))
    assert (auto.spacing, auto.n_samples) == (old.spacing, old.n_samples)
    assert auto.sampling_warning is None and old.sampling_warning is None


def test_cli_warns_once_on_stderr_for_a_coarse_given_sampling(
    capsys: pytest.CaptureFixture[str], fast_wheel: Path
) -> None:
    args = ("simulate", fast_wheel, "--orbits", "0.5", "-q", "-f", "json")
    r = cli(capsys, *args, "--samples-per-orbit", "100")
    lines = [line for line in r.err.splitlines() if line.startswith("warning:")]
    assert len(lines) == 1 and "18.7 Ω" in lines[0] and "samples per orbit" in lines[0], r.err
    quiet = cli(capsys, *args)
    assert "warning" not in quiet.err, quiet.err


def test_the_api_keeps_a_coarse_sampling_and_warns(fast_wheel: Path) -> None:
    import ggstab

    with pytest.warns(UserWarning, match="18.7 Ω"):
        s = ggstab.run_simulation(fast_wheel, orbits=0.5, samples_per_orbit=100)
    assert s.tau.size == 51  # as given
