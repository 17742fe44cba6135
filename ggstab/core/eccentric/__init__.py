"""Attitude stability in an eccentric (Keplerian elliptic) orbit, true anomaly ν as the variable.

Modules, one concept each: :mod:`.steps` (RK4 steps per orbit for :func:`ggstab.numerics.rk4.rk4`),
:mod:`.pitch` (planar pitch: the linear equation about θ = 0, its Hill form and the
first-order forced libration), :mod:`.periodic` (the forced 2π-periodic pitch
libration by shooting and its variational Floquet verdict), :mod:`.roll_yaw`
(linear roll–yaw with periodic coefficients), :mod:`.chart` (whole grids). Every
function takes arrays of parameters and integrates the whole batch at once.
"""

from ggstab.core.eccentric.chart import PitchChart, PlaneCode, eccentric_plane, pitch_chart
from ggstab.core.eccentric.periodic import PeriodicPitch, libration_path, periodic_pitch
from ggstab.core.eccentric.pitch import (
    LinearPitch,
    forced_amplitude_first_order,
    linear_pitch,
)
from ggstab.core.eccentric.roll_yaw import RollYaw, roll_yaw_floquet
from ggstab.core.eccentric.steps import steps_for

__all__ = [
    "LinearPitch",
    "PeriodicPitch",
    "PitchChart",
    "PlaneCode",
    "RollYaw",
    "eccentric_plane",
    "forced_amplitude_first_order",
    "libration_path",
    "linear_pitch",
    "periodic_pitch",
    "pitch_chart",
    "roll_yaw_floquet",
    "steps_for",
]
