"""``map --plane wheel`` charts the wheel alone: it refuses rings and an eccentric orbit.

The chart's stable intervals are the wheel's closed forms for a body without rings in a
circular orbit; rings (damped or free) move the stable set, and a wheel in an eccentric
orbit is refused by ``check`` (the eccentric analysis is the rigid body's).
"""

from __future__ import annotations

from pathlib import Path

import pytest
from helpers import cli, write

from ggstab.exitcodes import ExitStatus

BODY = '[spacecraft]\nname = "x"\ninertia_kg_m2 = [150.0, 99.0, 102.0]\n'
CIRCULAR = "[orbit]\naltitude_km = 800.0\n"
ELLIPTIC = "[orbit]\nperigee_altitude_km = 800.0\naltitude_km = 2000.0\n"


def _ring(c: float) -> str:
    return f'[[damper]]\nkind = "ring"\naxis = "b3"\ninertia_kg_m2 = 5.0\ndamping_N_m_s = {c}\n'


@pytest.mark.parametrize("c", [0.005, 0.0], ids=["damped", "free"])
def test_the_wheel_chart_refuses_rings(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], c: float
) -> None:
    path = write(tmp_path, "s.toml", BODY + CIRCULAR + _ring(c))
    out = tmp_path / "c.png"
    r = cli(capsys, "map", "--plane", "wheel", "-s", path, "-o", out)
    assert r.code == ExitStatus.USAGE
    assert "[[damper]]" in r.err and "ggstab check" in r.err
    assert not out.exists()


def test_the_wheel_chart_refuses_an_eccentric_orbit(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = BODY + "[orbit]\nsemi_major_axis_km = 8000.0\neccentricity = 0.05\n"
    path = write(tmp_path, "s.toml", text)
    out = tmp_path / "c.png"
    r = cli(capsys, "map", "--plane", "wheel", "-s", path, "-o", out)
    assert r.code == ExitStatus.USAGE
    assert "eccentricity = 0.05" in r.err and "circular" in r.err
    assert not out.exists()


def test_an_eccentric_orbit_refuses_a_free_ring_as_it_refuses_a_wheel(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # A free ring is not the rigid body, and the eccentric analysis is the rigid body's.
    text = BODY + "[orbit]\nsemi_major_axis_km = 8000.0\neccentricity = 0.05\n" + _ring(0.0)
    r = cli(capsys, "check", write(tmp_path, "s.toml", text))
    assert r.code == ExitStatus.USAGE
    assert "orbit.eccentricity" in r.err and "[[damper]] ring" in r.err
