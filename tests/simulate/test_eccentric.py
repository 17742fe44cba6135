"""simulate in elliptic orbits: the forced libration check finds, and its Floquet verdict."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import REPO, cli, write

from ggstab.exitcodes import ExitStatus

LEO = REPO / "configs" / "eccentric-leo.toml"
BAND = REPO / "configs" / "eccentric-band.toml"


def _record(capsys: pytest.CaptureFixture[str], *args: str | Path) -> tuple[int, dict]:
    r = cli(capsys, "simulate", *args, "--format", "json")
    return r.code, json.loads(r.out)["results"][0]


def test_a_start_on_the_forced_libration_reproduces_checks_amplitude(
    capsys: pytest.CaptureFixture[str],
) -> None:
    periodic = json.loads(cli(capsys, "check", LEO, "--format", "json").out)["results"][0]
    amplitude = periodic["eccentric"]["pitch_periodic_amplitude_deg"]
    code, r = _record(
        capsys, LEO, "--angles-deg", "0", "0", "0", "--orbits", "2", "--samples-per-orbit", "2000"
    )
    assert code == ExitStatus.OK and r["bounded"] and r["agrees_with_linear"]
    # Sampled 2000 times an orbit, the peak is found to (2π/2000)²/8 of the amplitude.
    assert r["max_abs_deg"]["pitch"] == pytest.approx(amplitude, rel=1e-5)
    assert r["max_abs_deg"]["yaw"] == 0.0 and r["max_abs_deg"]["roll"] == 0.0
    assert r["eccentric"] == {
        "eccentricity": 0.05,
        "pitch_periodic_amplitude_deg": amplitude,
        "start_relative_to": "forced_libration",
    }
    assert r["jacobi_relative_drift"] is None  # the orbit is not steady
    assert r["frequencies_over_omega"] is None  # forced, not a free libration


@pytest.mark.slow
def test_a_body_in_the_parametric_band_grows_as_floquet_says(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # Circular-stable (Lagrange), but k_P = 1/12 at e = 0.02 is in the main band.
    code, r = _record(capsys, BAND, "--orbits", "120")
    # It grows from the 1° start as Floquet says, then nonlinear detuning stops it at
    # 20°: physically it librates (exit 0), which disagrees with linear theory's
    # small-angle verdict and says why.
    assert code == ExitStatus.OK
    assert r["motion"] == "librating" and r["agrees_with_linear"] is False
    assert 10.0 < r["pointing"]["max_cone_deg"] < 45.0
    assert "the motion did grow" in r["explanation"] and "and no more" in r["explanation"]
    assert r["linear"]["region"] == "lagrange" and r["linear"]["stable"] is False
    # The Floquet exponent, and a measured rate of the same order (nonlinear detuning
    # slows the growth as the amplitude rises).
    assert r["linear_growth_over_omega"] == pytest.approx(0.00747, rel=0.01)
    assert (
        0.3 * r["linear_growth_over_omega"]
        < r["growth_over_omega"]
        < r["linear_growth_over_omega"] * 1.2
    )
    # Over a short run the same body looks bounded: linear theory says how long to wait.
    code, short = _record(capsys, BAND, "--orbits", "10")
    assert short["bounded"] and short["agrees_with_linear"] is False
    assert "orbits to see it grow tenfold" in short["explanation"]


def test_a_circular_config_has_no_eccentric_record_and_a_zero_start_is_still_refused(
    capsys: pytest.CaptureFixture[str],
) -> None:
    psiaki = REPO / "configs" / "psiaki.toml"
    code, r = _record(capsys, psiaki, "--orbits", "1")
    assert code == ExitStatus.OK and r["eccentric"] is None
    refused = cli(capsys, "simulate", psiaki, "--angles-deg", "0", "0", "0")
    assert refused.code == ExitStatus.USAGE and "nothing to simulate" in refused.err


def _linear_lines(fig: object) -> list[object]:
    """Return the dashed linear-theory lines drawn in a figure's panels."""
    from matplotlib.colors import same_color

    from ggstab.output.figures.trajectory import LINEAR_COLOUR

    return [
        line
        for ax in fig.axes  # type: ignore[attr-defined]
        for line in ax.get_lines()
        if same_color(line.get_color(), LINEAR_COLOUR) and line.get_linestyle() == "--"
    ]


def test_the_figure_of_an_elliptic_run_has_no_linear_line(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    from ggstab.config import load_case
    from ggstab.domain import SimulationSettings
    from ggstab.output.figures.trajectory import trajectory_figure
    from ggstab.simulate.run import simulate_cases

    settings = SimulationSettings(orbits=5.0)
    (band,) = simulate_cases([load_case(str(BAND))], settings)
    assert not _linear_lines(trajectory_figure([band]))
    # The same look finds the line where there is one: a circular orbit's run.
    (circular,) = simulate_cases([load_case(str(REPO / "configs" / "psiaki.toml"))], settings)
    assert len(_linear_lines(trajectory_figure([circular]))) == 3  # yaw, pitch, roll
    out = tmp_path / "band.png"
    r = cli(capsys, "simulate", BAND, "--orbits", "5", "--plot", out, "-q")
    assert r.code in (ExitStatus.OK, ExitStatus.UNSTABLE) and out.stat().st_size > 10_000


def test_the_elliptic_figure_says_what_it_draws() -> None:
    from ggstab.config import load_case
    from ggstab.domain import SimulationSettings
    from ggstab.output.figures.trajectory import ELLIPTIC_TITLE, trajectory_figure
    from ggstab.simulate.run import simulate_cases

    settings = SimulationSettings(orbits=2.0)
    (elliptic,) = simulate_cases([load_case(str(LEO))], settings)
    fig = trajectory_figure([elliptic])
    texts = " ".join(t.get_text() for t in fig.texts).replace("\n", " ")
    assert ELLIPTIC_TITLE in texts and "At perigee, from the forced pitch libration" in texts
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert not any("linear theory" in label for label in labels)
    (circular,) = simulate_cases([load_case(str(REPO / "configs" / "psiaki.toml"))], settings)
    mixed = trajectory_figure([elliptic, circular])
    labels = [t.get_text() for t in mixed.legends[0].get_texts()]
    assert any("linear theory" in label for label in labels)


def test_a_motion_leaving_small_angles_within_an_orbit_is_still_measured(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # Started on the orbit frame at e = 0.3 (no forced libration is found), this body
    # leaves the small-angle window within a third of an orbit: thinned to 32 samples
    # an orbit, the growth fit had 10 samples where it needs 12 (exit 70).
    path = write(
        tmp_path,
        "e03.toml",
        "[spacecraft]\ninertia_kg_m2 = [95.0, 110.0, 20.0]\n\n"
        "[orbit]\neccentricity = 0.3\nperigee_altitude_km = 600.0\n",
    )
    r = cli(
        capsys, "simulate", path, "--orbits", "10", "--angles-deg", "0", "0", "0", "-f", "json"
    )
    assert r.code == ExitStatus.UNSTABLE, r.err  # tumbling, as check (roll–yaw unstable) predicts
    record = json.loads(r.out)["results"][0]
    assert record["error"] is None and record["motion"] == "tumbling"


@pytest.mark.parametrize("forced", [None, 5.5])
def test_the_forced_libration_of_an_unfinished_run_names_no_nan_pitch(
    forced: float | None,
) -> None:
    # At e = 0.99 over 20 orbits the integrator stops at its step limit: the peaks are
    # NaN, and the explanation said "pitch reached nan°".
    from types import SimpleNamespace

    import numpy as np

    from ggstab.simulate.run import _forced

    s = SimpleNamespace(
        analysis=SimpleNamespace(eccentric=object()),
        max_abs_rad=np.full(3, np.nan),
        forced_libration_deg=forced,
        eccentricity=0.99,
    )
    text = _forced(s)  # type: ignore[arg-type]
    assert "nan" not in text and text.endswith("(check)." if forced else "at perigee.")
    s.max_abs_rad = np.array([0.0, 0.1, 0.0])
    assert _forced(s).endswith("pitch reached 5.73°.")  # type: ignore[arg-type]
