"""The linearized attitude motion about the orbit-frame equilibrium, as a first-order system.

With angles in the order of the 3-2-1 set as reported, ``x = (ψ, θ, φ, ψ', θ', φ')``
(yaw, pitch, roll and their rates; τ = Ω t, so rates are over Ω), the inertia-form
equations of the README's Conventions divided by the moment of each axis give

    ψ'' = (1 − k_R) φ' − k_R ψ
    θ'' = −3 k_P θ
    φ'' = −(1 − k_Y) ψ' − 4 k_Y φ

since (I1 + I3 − I2)/I3 = 1 − k_R and (I1 + I3 − I2)/I1 = 1 − k_Y (Schaub and
Junkins, *Analytical Mechanics of Space Systems*, §4.7; Hughes, *Spacecraft Attitude
Dynamics*, §9.3). Its eigenvalues are the characteristic roots over Ω.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ggstab.core.types import FloatArray

#: Order of the linear state: 3-2-1 angles (as reported), then their rates.
LINEAR_STATE = ("yaw", "pitch", "roll", "yaw_rate", "pitch_rate", "roll_rate")


def linear_system(k_R: ArrayLike, k_Y: ArrayLike, k_P: ArrayLike) -> FloatArray:
    """Return the state matrix A of ``x' = A x`` (τ = Ω t), shape ``(..., 6, 6)``.

    Parameters
    ----------
    k_R, k_Y, k_P : array_like
        Inertia ratios of the attitude flown (broadcast together). k_P is passed
        separately because the ratios k_R, k_Y alone do not fix it at the corner
        (1, 1) of the plane (flat plates normal to the orbit normal).

    Returns
    -------
    ndarray, shape (..., 6, 6)

    Examples
    --------
    >>> import numpy as np
    >>> a = linear_system(0.75, 95 / 95 - 90 / 95, 0.5)
    >>> a.shape
    (6, 6)
    """
    kr, ky, kp = np.broadcast_arrays(*(np.asarray(k, dtype=np.float64) for k in (k_R, k_Y, k_P)))
    a = np.zeros((*kr.shape, 6, 6))
    for i in range(3):
        a[..., i, i + 3] = 1.0
    a[..., 3, 0] = -kr
    a[..., 3, 5] = 1.0 - kr
    a[..., 4, 1] = -3.0 * kp
    a[..., 5, 2] = -4.0 * ky
    a[..., 5, 3] = -(1.0 - ky)
    return a
