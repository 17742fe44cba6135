"""Draw docs/images/simulate-damped.png: a damped DeBra–Delp body, without and with a pitch wheel.

Run from the repository root: ``python docs/scripts/make_simulate_damped.py``. The cases are
built from the domain dataclasses (no config file), as in
``tests/simulate/test_wheel_damper.py``: the body (150, 99, 102) kg m² at 800 km with a
yaw ring of J = 5 kg m², c = 5 Ω kg m²; with no wheel its libration grows, with a wheel of
150 Ω kg m² (above max(4 (I3 − I2), I1 − I2) Ω) it decays.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ggstab.core.orbit import BODIES, circular_orbit
from ggstab.domain import Case, Orbit, RingDamper, SimulationSettings, Spacecraft
from ggstab.output.figures.trajectory import trajectory_figure
from ggstab.simulate.run import simulate_cases


def main() -> None:
    """Simulate both cases and save the figure beside this script."""
    earth = BODIES["earth"]
    o = circular_orbit(earth.mu_m3_s2, "altitude_m", 800e3, earth.radius_m)
    orbit = Orbit(
        float(o.omega_rad_s), float(o.radius_m), earth.mu_m3_s2, "altitude_m", 800e3,
        "earth", earth.radius_m,
    )  # fmt: skip
    omega = orbit.omega_rad_s
    ring = (RingDamper(2, 5.0, 5.0 * omega, "yaw ring"),)
    cases = [
        Case(
            f"damped{label or ', no wheel'}",
            Spacecraft(
                f"DeBra–Delp, yaw ring{label}",
                np.diag([150.0, 99.0, 102.0]),
                wheel_momentum_N_m_s=h * omega,
                dampers=ring,
            ),
            orbit,
        )
        for label, h in (("", 0.0), (", pitch wheel 150 Ω kg m²", 150.0))
    ]
    settings = SimulationSettings(
        orbits=50.0, angles_rad=(math.radians(0.1), 0.0, math.radians(0.1)), samples_per_orbit=40
    )
    sims = simulate_cases(cases, settings)
    dpi = 90
    fig = trajectory_figure(
        sims, title="Ring damper on a DeBra–Delp body: grows; with a wheel: decays", dpi=dpi
    )
    out = Path(__file__).resolve().parent.parent / "images" / "simulate-damped.png"
    fig.savefig(out, dpi=dpi)
    print(out, [s.growth_over_omega for s in sims], [s.linear_growth_over_omega for s in sims])


if __name__ == "__main__":
    main()
