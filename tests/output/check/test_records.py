"""check's JSON record: every root with the wheel and dampers, and every Krein mode, named."""

from __future__ import annotations

import pytest
from helpers import CONFIGS

from ggstab.assess.analysis import analyze
from ggstab.config import load_case
from ggstab.core.gyrostat.modes import MODE_NAMES, system_modes
from ggstab.core.motion.equations import RingDampers
from ggstab.output.check.records import analysis_record


@pytest.mark.parametrize("config", ["debra-delp-wheel.toml", "debra-delp-damped.toml"])
def test_every_root_with_the_dampers_has_its_mode(config: str) -> None:
    a = analyze(load_case(str(CONFIGS / config)))
    r = analysis_record(a)
    roots = [complex(*pair) for pair in r["roots_with_dampers_over_omega"]]
    modes = r["roots_with_dampers_modes"]
    assert len(modes) == len(roots) == 6 + len(a.case.spacecraft.dampers)
    # Against the core's own layout (pitch, pitch, roll-yaw-1 x2, roll-yaw-2 x2, rings),
    # matched root by root.
    sc = a.case.spacecraft
    d = sc.dampers[0]
    flight = sc.flight_damper_axes()[0]
    omega = a.omega_rad_s
    assert omega is not None
    core = system_modes(
        a.moments_kg_m2,
        a.wheel_over_omega,
        RingDampers([flight], [d.inertia_kg_m2], [d.damping_N_m_s / omega]),
    )
    for root, mode in zip(roots, modes, strict=True):
        near = min(range(core.roots.size), key=lambda n: abs(core.roots[n] - root))
        assert abs(core.roots[near] - root) < 1e-9
        assert MODE_NAMES[int(core.names[near])] == mode


def test_every_krein_mode_is_named() -> None:
    r = analysis_record(analyze(load_case(str(CONFIGS / "debra-delp-damped.toml"))))
    assert [(k["mode"], k["energy_sign"]) for k in r["krein"]] == [
        ("roll-yaw-1", -1),
        ("roll-yaw-2", 1),
    ]
