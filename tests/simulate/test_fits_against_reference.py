"""The shipped examples' measured frequencies and growth rates, against reference fits.

The reference numbers were measured by the fits as they were before the tone
refinement became :func:`ggstab.numerics.projection.refine` (scipy's MINPACK
Levenberg–Marquardt with the Golub–Pereyra Jacobian, ggstab at commit d67a2f2) on
the default ``simulate`` run of each file. A refinement that converges converges to
the same minimum, so they agree to far better than the 1e-6 asked here; NaN stays
NaN (a damped or wheeled libration is not a sum of steady tones). The integrator's
rounding moves the samples by about its tolerance, far below that.
"""

from __future__ import annotations

import math

import pytest
from helpers import REPO

from ggstab.config import load_case
from ggstab.domain import SimulationSettings
from ggstab.simulate.run import simulate_cases

NAN = math.nan
#: file: (pitch, (roll–yaw 1, roll–yaw 2), growth rate or None), all over Omega.
REFERENCE = {
    "psiaki": (1.429903421893539, (0.8635873797296152, 1.9505564104483306), None),
    "cubesat-boom": (1.5635307505397524, (0.6153414982392869, 1.926686801994469), None),
    "debra-delp": (1.2083392443080712, (0.20942920491775036, 0.9484087334827271), None),
    "full-tensor": (1.4226885919579173, (0.8158843539534694, 1.932577496801091), None),
    # Ring dampers: the libration decays; the refined growth fit's rate.
    "debra-delp-damped": (NAN, (NAN, NAN), 0.007987099854774294),
    "roll-yaw-divergent": (NAN, (NAN, NAN), 0.48004576538445975),
}


def _close(got: float | None, want: float | None) -> bool:
    if want is None or got is None:
        return got is want
    if math.isnan(want):
        return math.isnan(got)
    return abs(got / want - 1.0) <= 1e-6


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(REFERENCE))
def test_against_the_reference_fits(name: str) -> None:
    (s,) = simulate_cases([load_case(REPO / "configs" / f"{name}.toml")], SimulationSettings())
    pitch, (f1, f2), growth = REFERENCE[name]
    got = s.frequencies_over_omega
    if got is None:
        got = (NAN, (NAN, NAN))
    assert _close(got[0], pitch), (got, pitch)
    assert _close(got[1][0], f1) and _close(got[1][1], f2), (got, (f1, f2))
    assert _close(s.growth_over_omega, growth), (s.growth_over_omega, growth)
