"""Basilisk's integration of the run bench_simulate.py times: the reference figure.

Run by ``bench_simulate.py --basilisk-python PYTHON`` with an interpreter that has
Basilisk (``pip install bsk``; not a dependency of ggstab), in its own process: a rigid
spacecraft with Psiaki's principal moments (95, 110, 20 kg m²) in a circular 7000 km
orbit under Basilisk's ``GravityGradientEffector``, started 1° off the orbit frame on each
axis turning with it, integrated by its default fixed-step RK4 at a 2 s step (Basilisk's
own scenarios' practice) for the given number of orbits, nothing recorded. Prints the
integration's wall time (``ExecuteSimulation`` alone) in seconds, best of ``--repeat``.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from Basilisk.simulation import GravityGradientEffector, spacecraft
from Basilisk.utilities import (
    RigidBodyKinematics,
    SimulationBaseClass,
    macros,
    orbitalMotion,
    simIncludeGravBody,
)

STEP_S = 2.0
RADIUS_M = 7000e3


def run(orbits: float) -> float:
    sim = SimulationBaseClass.SimBaseClass()
    process = sim.CreateNewProcess("dynamics")
    process.addTask(sim.CreateNewTask("task", macros.sec2nano(STEP_S)))
    craft = spacecraft.Spacecraft()
    craft.ModelTag = "psiaki"
    craft.hub.mHub = 100.0
    craft.hub.IHubPntBc_B = [[95.0, 0.0, 0.0], [0.0, 110.0, 0.0], [0.0, 0.0, 20.0]]
    sim.AddModelToTask("task", craft)
    gravity = simIncludeGravBody.gravBodyFactory()
    earth = gravity.createEarth()
    earth.isCentralBody = True
    gravity.addBodiesTo(craft)
    effector = GravityGradientEffector.GravityGradientEffector()
    effector.ModelTag = "gravityGradient"
    effector.addPlanetName(earth.planetName)
    craft.addDynamicEffector(effector)
    sim.AddModelToTask("task", effector)

    mu = earth.mu
    elements = orbitalMotion.ClassicElements()
    elements.a, elements.e, elements.i = RADIUS_M, 0.0, 0.0
    elements.Omega = elements.omega = elements.f = 0.0
    r, v = orbitalMotion.elem2rv(mu, elements)
    rate = math.sqrt(mu / RADIUS_M**3)
    # The orbit frame: o3 to the centre, o2 against the orbit normal, o1 along track.
    o3 = -np.asarray(r) / np.linalg.norm(r)
    h = np.cross(r, v)
    o2 = -h / np.linalg.norm(h)
    o1 = np.cross(o2, o3)
    orbit_dcm = np.vstack([o1, o2, o3])  # [ON]
    tilt = RigidBodyKinematics.euler3212C(np.radians([1.0, 1.0, 1.0]))  # [BO], 3-2-1
    body_dcm = np.asarray(tilt) @ orbit_dcm
    craft.hub.r_CN_NInit = list(r)
    craft.hub.v_CN_NInit = list(v)
    craft.hub.sigma_BNInit = list(RigidBodyKinematics.C2MRP(body_dcm))
    craft.hub.omega_BN_BInit = list(body_dcm @ (-rate * o2))

    sim.InitializeSimulation()
    sim.ConfigureStopTime(macros.sec2nano(orbits * 2.0 * math.pi / rate))
    start = time.perf_counter()
    sim.ExecuteSimulation()
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--orbits", type=float, default=100.0)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    print(f"{min(run(args.orbits) for _ in range(args.repeat)):.6f}")


if __name__ == "__main__":
    main()
